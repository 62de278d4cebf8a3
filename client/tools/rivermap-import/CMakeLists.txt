# rivermap-import: Velodyne captures + a GNSS log -> a pass folder (docs/dataset-format.md, docs/sensors.md).
rivermap_program(rivermap-import SOURCES main.cpp DEPS rivermap::sensors CLI11::CLI11)
