rivermap_program(rivermap-odometry SOURCES main.cpp DEPS rivermap::odometry rivermap::dataset CLI11::CLI11)
