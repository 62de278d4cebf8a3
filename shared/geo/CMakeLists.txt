# Map projection: geodetic <-> map frame (local ENU, UTM, Japan Plane Rectangular), and its JSON form.
# GeographicLib stays private; nlohmann_json is public because projection_json.hpp includes it.
rivermap_library(geo
  SOURCES map_projection.cpp projection_json.cpp
  PUBLIC_DEPS rivermap::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS GeographicLib::GeographicLib)
