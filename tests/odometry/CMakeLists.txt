# Odometry tests: preprocessing, degeneracy, LMedS ICP on synthetic scenes built in the tests (truth known by
# construction), and the pipeline on a 15 s tiny survey generated once per run. Suites are named odometry_*
# for ctest -R odometry; no test measures time.
rivermap_gtest(test_odometry
  SOURCES preprocess_test.cpp degeneracy_test.cpp icp_test.cpp pipeline_test.cpp
  DEPS rivermap::odometry rivermap::sim rivermap::dataset)
