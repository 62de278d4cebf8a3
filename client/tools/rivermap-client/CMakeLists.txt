rivermap_program(rivermap-client SOURCES main.cpp DEPS rivermap::onboard CLI11::CLI11)
