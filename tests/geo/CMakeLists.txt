# GeographicLib::Geodesic is used here as an independent reference (distances), never the projection code.
rivermap_gtest(test_geo
  SOURCES test_map_projection.cpp test_projection_json.cpp
  DEPS rivermap::geo GeographicLib::GeographicLib)
