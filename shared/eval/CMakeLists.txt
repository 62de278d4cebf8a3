# Evaluation of estimated trajectories against ground truth: metrics (pure) and their outputs (table, JSON, PNG).
rivermap_library(eval
  SOURCES
    error_stats.cpp pose_interpolation.cpp trajectory_association.cpp alignment.cpp
    absolute_trajectory_error.cpp relative_pose_error.cpp evaluation.cpp
    report_table.cpp report_json.cpp plot_ticks.cpp error_colormap.cpp error_plot.cpp
  PUBLIC_DEPS rivermap::core rivermap::io rivermap::nmea nlohmann_json::nlohmann_json  # nmea: SolutionKind
  PRIVATE_DEPS PkgConfig::CAIRO)
