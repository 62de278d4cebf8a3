# Evaluation of estimated trajectories against ground truth: metrics (pure) and their outputs (table, JSON, PNG).
rivermap_library(eval
  SOURCES
    error_stats.cpp pose_interpolation.cpp trajectory_association.cpp alignment.cpp
    absolute_trajectory_error.cpp relative_pose_error.cpp evaluation.cpp
  PUBLIC_DEPS rivermap::core rivermap::io)
