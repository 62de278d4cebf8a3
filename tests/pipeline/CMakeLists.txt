rivermap_gtest(test_pipeline SOURCES online_localizer_test.cpp starts_test.cpp odometry_start_test.cpp frame_log_test.cpp fast_capture_test.cpp DEPS rivermap::pipeline rivermap::sim)
