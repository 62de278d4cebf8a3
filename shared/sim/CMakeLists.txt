# The simulated urban river: world, boat motion, Velodyne LiDARs, GNSS receiver, pass generation.
rivermap_library(sim
  SOURCES polyline.cpp world.cpp world_builder.cpp world_json.cpp scenario.cpp scenario_profile.cpp ray_caster.cpp
          boat_motion.cpp velodyne_beams.cpp lidar_model.cpp moving_vessels.cpp mounting_error.cpp simulated_capture.cpp gnss_errors.cpp
          gnss_model.cpp water_surface.cpp section_labeler.cpp pass_generator.cpp world_summary.cpp
  PUBLIC_DEPS rivermap::io rivermap::geo rivermap::nmea rivermap::velodyne rivermap::dataset Threads::Threads
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(rivermap_sim PRIVATE RIVERMAP_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
