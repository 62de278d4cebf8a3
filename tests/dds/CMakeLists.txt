rivermap_gtest(test_dds SOURCES dds_test.cpp DEPS rivermap::dds)
