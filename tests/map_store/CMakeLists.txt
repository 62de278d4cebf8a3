rivermap_gtest(test_map_store SOURCES tile_store_test.cpp DEPS rivermap::map_store rivermap::io)
