# Registration tests: degeneracy from hand-built normal equations and LMedS ICP on synthetic scenes (truth
# known by construction). Suites are named registration_*.
rivermap_gtest(test_registration
  SOURCES degeneracy_test.cpp icp_test.cpp water_plane_test.cpp
  DEPS rivermap::registration rivermap::io)
