# Positioning tests on the tiny survey pass (GNSS and truth only, no LiDAR) with a simulated odometry:
# the true relative motion corrupted by a known drift. Suites are named positioning_* for ctest -R positioning.
rivermap_gtest(test_positioning
  SOURCES observation_test.cpp heading_test.cpp offline_test.cpp seamless_test.cpp seamless_pipeline_test.cpp
          map_correction_test.cpp gnss_reanchoring_test.cpp gnss_seed_test.cpp fix_gate_test.cpp
  DEPS rivermap::positioning rivermap::sim rivermap::eval)
