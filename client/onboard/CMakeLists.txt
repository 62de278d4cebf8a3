# The onboard runtime: one loop for a recorded pass replayed and for live sensors (sensor sources), the pose
# outputs (DDS BoatPose, NMEA 0183), the run logs, the boat's configuration.
rivermap_library(onboard
  SOURCES recorded_pass_source.cpp lidar_clock.cpp lidar_receiver.cpp gnss_receiver.cpp live_sensor_source.cpp
          run_logs.cpp event_log.cpp onboard_runtime.cpp onboard_runtime_shore.cpp boat_config.cpp nmea_pose_output.cpp
          service_recording.cpp
  PUBLIC_DEPS rivermap::pipeline rivermap::link rivermap::dataset rivermap::sensors rivermap::recording Threads::Threads
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json)
