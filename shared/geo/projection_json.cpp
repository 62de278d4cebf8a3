#include "shared/geo/projection_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "shared/core/input_error.hpp"

namespace rivermap::geo {

namespace {

const nlohmann::json& member(const nlohmann::json& object, const char* key, const std::string& where,
                             const std::string& field) {
  if (!object.is_object()) throw InputError(where + ": field " + field + ": the parent is not a JSON object");
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(where + ": field " + field + ": missing");
  return *it;
}

double numberAt(const nlohmann::json& object, const char* key, const std::string& where, const std::string& field) {
  const nlohmann::json& value = member(object, key, where, field);
  if (!value.is_number()) throw InputError(where + ": field " + field + ": expected a number, got " + value.dump());
  return value.get<double>();
}

int integerAt(const nlohmann::json& object, const char* key, const std::string& where) {
  const double value = numberAt(object, key, where, key);
  if (value != std::floor(value) || std::abs(value) > 1e6)
    throw InputError(where + ": field " + std::string(key) + ": expected an integer, got " +
                     object.at(key).dump());
  return static_cast<int>(value);
}

ProjectionKind kindAt(const nlohmann::json& json, const std::string& where) {
  const nlohmann::json& value = member(json, "kind", where, "kind");
  const auto kind = value.is_string() ? parseProjectionKind(value.get<std::string>()) : std::nullopt;
  if (!kind)
    throw InputError(where + ": field kind: " + value.dump() + " is not \"local_enu\", \"utm\" or \"jprcs\"");
  return *kind;
}

}  // namespace

nlohmann::json toJson(const ProjectionSpec& spec) {
  return {{"kind", toString(spec.kind)},
          {"zone", spec.zone},
          {"origin",
           {{"latitude_deg", spec.origin.latitude_deg},
            {"longitude_deg", spec.origin.longitude_deg},
            {"height_ellipsoidal_m", spec.origin.height_ellipsoidal_m}}},
          {"geoid_separation_m", spec.geoid_separation_m}};
}

ProjectionSpec projectionSpecFromJson(const nlohmann::json& json, const std::string& where) {
  ProjectionSpec spec;
  spec.kind = kindAt(json, where);
  if (spec.kind != ProjectionKind::kLocalEnu || json.contains("zone")) spec.zone = integerAt(json, "zone", where);
  const nlohmann::json& origin = member(json, "origin", where, "origin");
  spec.origin.latitude_deg = numberAt(origin, "latitude_deg", where, "origin.latitude_deg");
  spec.origin.longitude_deg = numberAt(origin, "longitude_deg", where, "origin.longitude_deg");
  spec.origin.height_ellipsoidal_m = numberAt(origin, "height_ellipsoidal_m", where, "origin.height_ellipsoidal_m");
  spec.geoid_separation_m = numberAt(json, "geoid_separation_m", where, "geoid_separation_m");
  try {
    MapProjection{spec};  // the same checks as when the map is used, reported against this file
  } catch (const InputError& error) {
    throw InputError(where + ": " + error.what());
  }
  return spec;
}

}  // namespace rivermap::geo
