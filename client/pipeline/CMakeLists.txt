# Compositions over the client libraries: a recorded pass through odometry and positioning.
rivermap_library(pipeline
  SOURCES pass_odometry.cpp
  PUBLIC_DEPS rivermap::odometry rivermap::positioning rivermap::dataset)
