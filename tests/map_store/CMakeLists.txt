rivermap_gtest(test_map_store SOURCES tile_store_test.cpp tile_search_file_test.cpp tile_prefetcher_test.cpp DEPS rivermap::service rivermap::map_store rivermap::io)
