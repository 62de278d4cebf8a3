rivermap_program(rivermap-relocalize SOURCES main.cpp DEPS rivermap::relocalization rivermap::io CLI11::CLI11)
