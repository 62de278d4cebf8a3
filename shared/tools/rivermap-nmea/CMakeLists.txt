# rivermap-nmea: decode an NMEA 0183 log into one CSV row per epoch.
rivermap_program(rivermap-nmea SOURCES main.cpp DEPS rivermap::nmea CLI11::CLI11)
