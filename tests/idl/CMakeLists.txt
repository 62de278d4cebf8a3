rivermap_gtest(test_idl SOURCES test_idl_common.cpp DEPS rivermap::idl)
