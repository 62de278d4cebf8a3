# Simulator tests: ray caster, LiDAR and GNSS models, boat motion, world, scenarios, pass generation.
rivermap_gtest(test_sim
  SOURCES ray_caster_test.cpp lidar_model_test.cpp gnss_model_test.cpp boat_motion_test.cpp world_test.cpp
          scenario_test.cpp pass_generator_test.cpp gnss_behaviour_test.cpp
  DEPS rivermap::sim)
