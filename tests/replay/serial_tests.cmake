# Read by ctest after the discovered gtest cases (TEST_INCLUDE_FILES): the pacing tests measure milliseconds,
# so they run alone even under ctest -j.
set_tests_properties(replay_Pacing.RealTimeFollowsThePcapStamps replay_Pacing.RateFourIsFourTimesFaster
  PROPERTIES RUN_SERIAL TRUE)
