# DDS Security over loopback (docs/security.md): a PKI made by deploy/pki/rivermap-pki, rivermap-server with its
# identity, and each other participant as a security_peer process of its own (Cyclone's access control holds
# one identity per process and domain). Suites are named security_*.
add_executable(security_peer security_peer.cpp)
rivermap_target_defaults(security_peer)
set_target_properties(security_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
target_link_libraries(security_peer PRIVATE rivermap::link rivermap::dds CLI11::CLI11)
rivermap_gtest(test_security SOURCES security_test.cpp DEPS rivermap::dds rivermap::map rivermap::io)
add_dependencies(test_security rivermap-server security_peer)

# The whole loop secure: rivermap-fleet --secure makes a PKI and starts the server, two boats, the console and
# its topic recorder each with an identity of its own. Measured 2026-12-21: 15 of 15 answers ok per boat, ATE
# 1.6 and 2.2 cm overall (the plain fleet's gate, 4 cm, applies).
set(_tiny "${PROJECT_BINARY_DIR}/tests/odometry/regression_tiny")
set(_security "${PROJECT_BINARY_DIR}/tests/security")
add_test(NAME security_fleet_tiny_secure
  COMMAND rivermap-fleet --map "${PROJECT_BINARY_DIR}/tests/service/tiny_map_gt" --out "${_security}/fleet" --secure
          --rate 2 --every 20 --frames 300 --console 0 --boat "boat-1=${_tiny}/navigation" --boat "boat-2=${_tiny}/survey")
set_tests_properties(security_fleet_tiny_secure PROPERTIES FIXTURES_REQUIRED service_tiny_map_gt
  FIXTURES_SETUP security_fleet TIMEOUT 300 RUN_SERIAL TRUE)
foreach(boat boat-1 boat-2)
  add_test(NAME security_fleet_${boat}_ate
    COMMAND ${CMAKE_COMMAND} -DREPORT=${_security}/fleet/${boat}.eval.json "-DCHECKS=all:horizontal:0.04"
            -P "${PROJECT_SOURCE_DIR}/tests/odometry/check_ate.cmake")
  set_tests_properties(security_fleet_${boat}_ate PROPERTIES FIXTURES_REQUIRED security_fleet)
endforeach()
