# GNSS/SLAM positioning: GNSS observations in the map frame, the initial pose from a GNSS baseline, the paper's
# offline trajectory (short covers interpolated, long covers as traverses), a least-squares adjustment of a
# whole pass, wrong-FIX rejection (offline, and the online gate), the online seamless estimator and shore corrections applied by scan time.
# Pure library code, no I/O.
rivermap_library(positioning
  SOURCES pose_track.cpp gnss_observation.cpp heading_from_baseline.cpp wrong_fix_rejection.cpp
          offline_trajectory.cpp least_squares_adjustment.cpp seamless_estimator.cpp gnss_seed.cpp
          map_correction.cpp gnss_reanchoring.cpp fix_gate.cpp match_edge_covariance.cpp
  PUBLIC_DEPS rivermap::core rivermap::nmea rivermap::geo)
