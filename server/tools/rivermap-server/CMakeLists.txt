rivermap_program(rivermap-server SOURCES main.cpp DEPS rivermap::service CLI11::CLI11)
