# rivermap-map: build a tiled base map from survey passes, score it against the simulator's surfaces, describe it.
rivermap_program(rivermap-map SOURCES main.cpp DEPS rivermap::mapping rivermap::map_store rivermap::map CLI11::CLI11)
