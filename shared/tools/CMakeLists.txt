# Command-line programs: one folder each, a thin main.cpp over the libraries; binaries land in build/bin.
add_subdirectory(rivermap-nmea)
add_subdirectory(rivermap-eval)
add_subdirectory(rivermap-sim)
add_subdirectory(rivermap-fleet)
