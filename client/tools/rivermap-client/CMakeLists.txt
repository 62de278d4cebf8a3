rivermap_program(rivermap-client SOURCES main.cpp DEPS rivermap::onboard rivermap::systemd CLI11::CLI11)
