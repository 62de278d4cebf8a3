rivermap_program(rivermap-client SOURCES main.cpp DEPS rivermap::pipeline rivermap::link CLI11::CLI11)
