rivermap_program(rivermap-register SOURCES main.cpp DEPS rivermap::odometry CLI11::CLI11)
