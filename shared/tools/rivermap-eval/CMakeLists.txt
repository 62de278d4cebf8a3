# rivermap-eval: ATE/RPE of an estimated trajectory against ground truth, per river section.
rivermap_program(rivermap-eval SOURCES main.cpp DEPS rivermap::eval rivermap::io rivermap::nmea CLI11::CLI11)
