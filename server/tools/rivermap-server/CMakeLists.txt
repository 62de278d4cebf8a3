rivermap_program(rivermap-server SOURCES main.cpp DEPS rivermap::service rivermap::systemd CLI11::CLI11)
