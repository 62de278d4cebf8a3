# Unit tests of rivermap::eval on synthetic trajectories perturbed by known amounts, and CLI tests.
rivermap_gtest(test_eval
  SOURCES error_stats_test.cpp association_test.cpp evaluation_test.cpp outputs_test.cpp
  DEPS rivermap::eval)

# gtest_discover_tests names the cases Suite.Case; this one entry runs them all so "ctest -R eval" covers them.
add_test(NAME eval_unit_tests COMMAND test_eval)
