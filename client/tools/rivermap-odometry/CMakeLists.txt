rivermap_program(rivermap-odometry SOURCES main.cpp DEPS rivermap::pipeline CLI11::CLI11)
