rivermap_gtest(test_idl SOURCES test_idl_common.cpp test_idl_service.cpp DEPS rivermap::idl)
