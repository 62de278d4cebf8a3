# rivermap-fleet: the server and N simulated boats on loopback in one command, scored per section kind.
rivermap_program(rivermap-fleet SOURCES main.cpp DEPS rivermap::dataset rivermap::eval rivermap::io CLI11::CLI11)
target_compile_definitions(rivermap-fleet PRIVATE RIVERMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
