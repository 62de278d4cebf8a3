#pragma once
// The projection spec as JSON, as map manifests and scenario files carry it:
//   {"kind": "jprcs", "zone": 9, "origin": {"latitude_deg": 35.68, "longitude_deg": 139.77,
//    "height_ellipsoidal_m": 40.1}, "geoid_separation_m": 36.7}
// Kept apart from map_projection.hpp so that code which only projects does not pull in nlohmann/json.
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "shared/geo/map_projection.hpp"

namespace rivermap::geo {

nlohmann::json toJson(const ProjectionSpec& spec);

/// Every field is required except "zone" for local_enu. Throws InputError "<where>: field <name>: ..." for a
/// missing or mistyped field, and for a spec MapProjection would refuse (bad zone, origin out of range).
ProjectionSpec projectionSpecFromJson(const nlohmann::json& json, const std::string& where);

}  // namespace rivermap::geo
