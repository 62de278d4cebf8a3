# Compositions over the client libraries: a recorded pass through odometry and positioning, offline
# (pass_odometry) or one sweep at a time with shore corrections (online_localizer).
rivermap_library(pipeline
  SOURCES odometry_start.cpp pass_odometry.cpp online_localizer.cpp frame_log.cpp pass_water_level.cpp
  PUBLIC_DEPS rivermap::odometry rivermap::positioning rivermap::dataset)
