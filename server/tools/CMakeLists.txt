# Shore programs: one folder each, a thin main.cpp over the server libraries.
add_subdirectory(rivermap-map)
add_subdirectory(rivermap-relocalize)
add_subdirectory(rivermap-server)
add_subdirectory(rivermap-console)
