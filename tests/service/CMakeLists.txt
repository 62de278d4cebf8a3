# The shore service end to end: rivermap-server started by the tests as a separate process, boats in the
# test process, real DDS on loopback with a discovery tag per test. Suites are named service_*.
rivermap_gtest(test_service SOURCES service_test.cpp DEPS rivermap::link rivermap::io)
add_dependencies(test_service rivermap-server)
