#include "shared/geo/projection_json.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>

#include "shared/core/input_error.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::geo {
namespace {

using test::errorOf;



ProjectionSpec tokyoJprcs() {
  ProjectionSpec s;
  s.kind = ProjectionKind::kJapanPlaneRectangular;
  s.zone = 9;
  s.origin = {35.681236123456789, 139.76712345678901, 40.123456789};
  s.geoid_separation_m = 36.7123;
  return s;
}

void expectSame(const ProjectionSpec& a, const ProjectionSpec& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.zone, b.zone);
  EXPECT_EQ(a.origin.latitude_deg, b.origin.latitude_deg);
  EXPECT_EQ(a.origin.longitude_deg, b.origin.longitude_deg);
  EXPECT_EQ(a.origin.height_ellipsoidal_m, b.origin.height_ellipsoidal_m);
  EXPECT_EQ(a.geoid_separation_m, b.geoid_separation_m);
}

TEST(ProjectionJson, RoundTripsEveryKindExactlyThroughText) {
  ProjectionSpec jprcs = tokyoJprcs(), utm = tokyoJprcs(), enu = tokyoJprcs();
  utm.kind = ProjectionKind::kUtm, utm.zone = 54;
  enu.kind = ProjectionKind::kLocalEnu, enu.zone = 0;
  for (const auto& s : {jprcs, utm, enu}) {
    const nlohmann::json json = nlohmann::json::parse(toJson(s).dump());
    EXPECT_EQ(json.at("kind"), toString(s.kind));
    expectSame(s, projectionSpecFromJson(json, "manifest.json"));
  }
}

TEST(ProjectionJson, LocalEnuNeedsNoZone) {
  const auto json = nlohmann::json::parse(R"({"kind": "local_enu", "geoid_separation_m": 0,
      "origin": {"latitude_deg": 1, "longitude_deg": 2, "height_ellipsoidal_m": 3}})");
  const ProjectionSpec s = projectionSpecFromJson(json, "scenario.json");
  EXPECT_EQ(s.kind, ProjectionKind::kLocalEnu);
  EXPECT_EQ(s.zone, 0);
  EXPECT_EQ(s.origin.height_ellipsoidal_m, 3.0);
}

TEST(ProjectionJson, MissingFieldsAreNamed) {
  const nlohmann::json good = toJson(tokyoJprcs());
  const auto without = [&](const std::string& pointer) {
    nlohmann::json json = good;
    const nlohmann::json::json_pointer p(pointer);
    json[p.parent_pointer()].erase(p.back());
    return errorOf([&] { projectionSpecFromJson(json, "map/manifest.json:projection"); });
  };
  for (const char* field : {"kind", "zone", "origin", "geoid_separation_m"}) {
    const std::string message = without(std::string("/") + field);
    EXPECT_CONTAINS(message, "map/manifest.json:projection");
    EXPECT_CONTAINS(message, std::string("field ") + field + ": missing");
  }
  for (const char* field : {"latitude_deg", "longitude_deg", "height_ellipsoidal_m"})
    EXPECT_CONTAINS(without(std::string("/origin/") + field), std::string("field origin.") + field + ": missing");
}

TEST(ProjectionJson, BadValuesAreNamed) {
  const auto with = [](const std::string& pointer, const nlohmann::json& value) {
    nlohmann::json json = toJson(tokyoJprcs());
    json[nlohmann::json::json_pointer(pointer)] = value;
    return errorOf([&] { projectionSpecFromJson(json, "m.json"); });
  };
  EXPECT_CONTAINS(with("/kind", "mercator"), "m.json: field kind: \"mercator\" is not");
  EXPECT_CONTAINS(with("/kind", 3), "field kind: 3 is not");
  EXPECT_CONTAINS(with("/zone", 9.5), "field zone: expected an integer, got 9.5");
  EXPECT_CONTAINS(with("/zone", "9"), "field zone: expected a number");
  EXPECT_CONTAINS(with("/zone", 20), "m.json: map projection: field zone: JPRCS zone 20 is not in 1..19");
  EXPECT_CONTAINS(with("/origin/latitude_deg", nullptr), "field origin.latitude_deg: expected a number, got null");
  EXPECT_CONTAINS(with("/origin/latitude_deg", 95), "field origin.latitude_deg: 95 is outside");
  EXPECT_CONTAINS(with("/origin", 1), "field origin.latitude_deg: the parent is not a JSON object");
  EXPECT_CONTAINS(errorOf([] { projectionSpecFromJson(nlohmann::json::array(), "a.json"); }),
                  "a.json: field kind: the parent is not a JSON object");
}

}  // namespace
}  // namespace rivermap::geo
