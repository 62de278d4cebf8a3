rivermap_program(rivermap-sim SOURCES main.cpp DEPS rivermap::sim CLI11::CLI11)
