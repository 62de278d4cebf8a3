// The console's parts without DDS or sockets: what the fleet view keeps of each topic, when alerts are raised
// and cleared, the access token check, the JSON views and the tiles' top views.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "server/console/access_token.hpp"
#include "server/console/alert_monitor.hpp"
#include "server/console/console_json.hpp"
#include "server/console/fleet_view.hpp"
#include "server/console/tile_top_view.hpp"

namespace rivermap::console {
namespace {

rivermap_msg_BoatPose pose(const char* boat, double x_m, double y_m, double yaw_rad, double var_x, double var_y) {
  rivermap_msg_BoatPose p{};
  std::strncpy(p.boat_id, boat, sizeof p.boat_id - 1);
  p.pose.pose.position_m[0] = x_m;
  p.pose.pose.position_m[1] = y_m;
  p.pose.pose.orientation_xyzw[2] = std::sin(yaw_rad / 2);
  p.pose.pose.orientation_xyzw[3] = std::cos(yaw_rad / 2);
  p.pose.covariance[0] = var_x;
  p.pose.covariance[7] = var_y;
  p.mode = rivermap_msg_MODE_INDOOR;
  p.gnss_quality = 5;
  return p;
}

rivermap_msg_BoatStatus status(const char* boat, rivermap_msg_PositioningMode mode, std::uint32_t refused = 0) {
  rivermap_msg_BoatStatus s{};
  std::strncpy(s.boat_id, boat, sizeof s.boat_id - 1);
  s.mode = mode;
  s.gnss_quality = 4;
  s.corrections_refused = refused;
  s.last_correction_age_s = 1.0;
  s.map_version = 3;
  return s;
}

rivermap_msg_ServerStatus server(std::uint64_t answered, std::uint32_t map_version = 3) {
  rivermap_msg_ServerStatus s{};
  std::strncpy(s.server_id, "shore", sizeof s.server_id - 1);
  s.requests_answered = answered;
  s.map_version = map_version;
  return s;
}

std::vector<AlertKind> activeKinds(const AlertMonitor& alerts) {
  std::vector<AlertKind> kinds;
  for (const auto& a : alerts.active()) kinds.push_back(a.kind);
  return kinds;
}

bool has(const std::vector<AlertKind>& kinds, AlertKind kind) { return std::find(kinds.begin(), kinds.end(), kind) != kinds.end(); }

TEST(ConsoleFleetView, PoseGivesHeadingAndTheHorizontalEllipse) {
  FleetView view;
  view.onBoatPose(pose("boat-1", 10.0, -4.0, 0.5, 0.01, 0.04), 100.0);
  const auto& p = *view.boats().at("boat-1").pose;
  EXPECT_NEAR(p.yaw_rad, 0.5, 1e-9);
  EXPECT_NEAR(p.sigma_major_m, 0.2, 1e-9);  // sqrt(0.04), along y
  EXPECT_NEAR(p.sigma_minor_m, 0.1, 1e-9);
  EXPECT_NEAR(std::abs(std::sin(p.ellipse_angle_rad)), 1.0, 1e-9);
  EXPECT_EQ(p.mode, DisplayMode::kFloat);
}

TEST(ConsoleFleetView, TrailKeepsOnePosePerSecondOverItsLength) {
  FleetView view(/*trail_s=*/10.0);
  for (int i = 0; i < 300; ++i) view.onBoatPose(pose("boat-1", 0.1 * i, 0.0, 0.0, 0.01, 0.01), 0.1 * i);
  const auto& trail = view.boats().at("boat-1").trail;
  EXPECT_GE(trail.size(), 10u);
  EXPECT_LE(trail.size(), 11u);
  EXPECT_GE(trail.front().host_s, 29.9 - 10.0 - 1e-9);
}

TEST(ConsoleFleetView, DropsPosesWithoutPositionOrBoatAndBoundsTheFleet) {
  FleetView view;
  view.onBoatPose(pose("boat-1", std::nan(""), 0.0, 0.0, 0.01, 0.01), 1.0);
  view.onBoatPose(pose("", 1.0, 0.0, 0.0, 0.01, 0.01), 1.0);
  EXPECT_FALSE(view.boats().at("boat-1").pose.has_value());
  EXPECT_EQ(view.boats().count(""), 0u);
  for (std::size_t i = 0; i < FleetView::kMaxBoats + 10; ++i)
    view.onBoatStatus(status(("b" + std::to_string(i)).c_str(), rivermap_msg_MODE_OUTDOOR), 2.0);
  EXPECT_EQ(view.boats().size(), FleetView::kMaxBoats);
  EXPECT_EQ(view.samplesDropped(), 2u + 11u);  // the NaN pose, the nameless one, and 11 boats past the bound
}

TEST(ConsoleFleetView, ModesAsTheConsoleColoursThem) {
  EXPECT_EQ(displayMode(rivermap_msg_MODE_OUTDOOR, 4), DisplayMode::kFix);
  EXPECT_EQ(displayMode(rivermap_msg_MODE_INDOOR, 5), DisplayMode::kFloat);
  EXPECT_EQ(displayMode(rivermap_msg_MODE_INDOOR, 1), DisplayMode::kOdometry);
  EXPECT_EQ(displayMode(rivermap_msg_MODE_INDOOR, 0), DisplayMode::kOdometry);
  EXPECT_EQ(displayMode(rivermap_msg_MODE_LOST, 0), DisplayMode::kLost);
  rivermap_msg_PositioningMode unknown;  // a mode a newer boat might send, as it would arrive off the wire
  const std::int32_t wire = 42;
  std::memcpy(&unknown, &wire, sizeof unknown);
  EXPECT_EQ(displayMode(unknown, 4), DisplayMode::kLost);
}

TEST(ConsoleFleetView, ServerRatesFromItsCounters) {
  FleetView view;
  view.onServerStatus(server(100), 10.0);
  auto second = server(120);
  second.requests_rejected = 4;
  second.requests_busy = 2;
  view.onServerStatus(second, 12.0);
  const auto& p = view.server().history.back();
  EXPECT_DOUBLE_EQ(p.answered_per_s, 10.0);
  EXPECT_DOUBLE_EQ(p.rejected_per_s, 2.0);
  EXPECT_DOUBLE_EQ(p.busy_per_s, 1.0);
  view.onServerStatus(server(3), 13.0);  // a restarted server counts from zero: no negative rate
  EXPECT_DOUBLE_EQ(view.server().history.back().answered_per_s, 0.0);
}

TEST(ConsoleFleetView, CorrectionLogKeepsTheNewest) {
  FleetView view;
  rivermap_msg_Correction c{};
  std::strncpy(c.boat_id, "boat-1", sizeof c.boat_id - 1);
  std::memset(c.reason, 'x', sizeof c.reason);  // no terminating zero: the view must not read past the field
  for (std::uint32_t i = 0; i < FleetView::kMaxCorrections + 5; ++i) {
    c.request_id = i;
    view.onCorrection(c, i);
  }
  const auto& log = view.boats().at("boat-1").corrections;
  ASSERT_EQ(log.size(), FleetView::kMaxCorrections);
  EXPECT_EQ(log.front().request_id, 5u);
  EXPECT_EQ(log.back().reason.size(), sizeof c.reason);
}

TEST(ConsoleAlerts, ServerGoneAfterItsSilenceAndClearedWhenItIsBack) {
  FleetView view;
  AlertMonitor alerts({}, 0.0);
  view.onServerStatus(server(0), 1.0);
  EXPECT_FALSE(alerts.evaluate(view, 3.4));  // 2.4 s of silence: within the 2.5 s allowed
  EXPECT_TRUE(alerts.active().empty());
  EXPECT_TRUE(alerts.evaluate(view, 3.6));
  ASSERT_EQ(activeKinds(alerts), std::vector<AlertKind>{AlertKind::kServerGone});
  EXPECT_DOUBLE_EQ(alerts.active()[0].raised_host_s, 3.6);
  EXPECT_FALSE(alerts.evaluate(view, 5.0));  // still gone: no new alert
  view.onServerStatus(server(0), 6.0);
  EXPECT_TRUE(alerts.evaluate(view, 6.0));
  EXPECT_TRUE(alerts.active().empty());
  ASSERT_EQ(alerts.log().size(), 1u);
  EXPECT_DOUBLE_EQ(alerts.log()[0].cleared_host_s, 6.0);
}

TEST(ConsoleAlerts, NoServerAtAllAfterTheStartupGrace) {
  FleetView view;
  AlertMonitor alerts({}, 100.0);
  alerts.evaluate(view, 104.0);
  EXPECT_TRUE(alerts.active().empty());
  alerts.evaluate(view, 105.5);
  EXPECT_EQ(activeKinds(alerts), std::vector<AlertKind>{AlertKind::kServerGone});
}

TEST(ConsoleAlerts, BoatLostWhenSilentOrWhenItSaysSo) {
  FleetView view;
  AlertMonitor alerts({}, 0.0);
  view.onServerStatus(server(0), 10.0);
  view.onBoatStatus(status("quiet", rivermap_msg_MODE_OUTDOOR), 4.0);
  view.onBoatStatus(status("blind", rivermap_msg_MODE_LOST), 10.0);
  view.onBoatStatus(status("fine", rivermap_msg_MODE_OUTDOOR), 10.0);
  alerts.evaluate(view, 10.0);
  std::vector<std::string> lost;
  for (const auto& a : alerts.active())
    if (a.kind == AlertKind::kBoatLost) lost.push_back(a.boat);
  std::sort(lost.begin(), lost.end());
  EXPECT_EQ(lost, (std::vector<std::string>{"blind", "quiet"}));
}

TEST(ConsoleAlerts, CorrectionsRefusedRepeatedlyWithinTheWindow) {
  FleetView view;
  AlertMonitor alerts({}, 0.0);
  view.onServerStatus(server(0), 100.0);
  view.onBoatStatus(status("boat-1", rivermap_msg_MODE_INDOOR, 5), 20.0);  // 5 refused long ago
  view.onBoatStatus(status("boat-1", rivermap_msg_MODE_INDOOR, 6), 70.0);
  view.onBoatStatus(status("boat-1", rivermap_msg_MODE_INDOOR, 7), 100.0);
  alerts.evaluate(view, 100.0);
  EXPECT_FALSE(has(activeKinds(alerts), AlertKind::kCorrectionsRefused));  // 2 in the last 60 s
  view.onBoatStatus(status("boat-1", rivermap_msg_MODE_INDOOR, 8), 100.5);
  alerts.evaluate(view, 100.5);
  EXPECT_TRUE(has(activeKinds(alerts), AlertKind::kCorrectionsRefused));  // 3 in the last 60 s
}

TEST(ConsoleAlerts, NoCorrectionOnOdometryAndOldMapVersion) {
  FleetView view;
  AlertMonitor alerts({}, 0.0);
  view.onServerStatus(server(0, /*map_version=*/4), 200.0);
  auto odometry = status("boat-1", rivermap_msg_MODE_INDOOR);
  odometry.last_correction_age_s = 59.0;
  view.onBoatStatus(odometry, 200.0);
  alerts.evaluate(view, 200.0);
  EXPECT_FALSE(has(activeKinds(alerts), AlertKind::kNoCorrection));
  EXPECT_TRUE(has(activeKinds(alerts), AlertKind::kOldMapVersion));  // holds 3, the server has 4
  alerts.evaluate(view, 201.5);  // the age grows with the time since the status
  EXPECT_TRUE(has(activeKinds(alerts), AlertKind::kNoCorrection));
  auto outdoor = status("boat-1", rivermap_msg_MODE_OUTDOOR);  // in FIX a boat needs no correction
  outdoor.last_correction_age_s = 500.0;
  outdoor.map_version = 4;
  view.onServerStatus(server(0, 4), 202.0);
  view.onBoatStatus(outdoor, 202.0);
  alerts.evaluate(view, 202.0);
  EXPECT_TRUE(alerts.active().empty());
}

TEST(ConsoleAccessToken, FromHeaderCookieOrQuery) {
  EXPECT_EQ(requestToken("Bearer abc123", "", ""), "abc123");
  EXPECT_EQ(requestToken("", "theme=dark; rivermap_token=s3cr%65t", ""), "s3cr%65t");  // cookies are not decoded
  EXPECT_EQ(requestToken("", "", "zoom=2&token=s3cr%65t"), "s3cret");
  EXPECT_FALSE(requestToken("Basic dXNlcg==", "other=1", "tokens=1").has_value());
  EXPECT_TRUE(tokenMatches("0123456789abcdef", "0123456789abcdef"));
  EXPECT_FALSE(tokenMatches("0123456789abcdef", "0123456789abcdeF"));
  EXPECT_FALSE(tokenMatches("0123456789abcdef", "0123456789abcde"));
  EXPECT_TRUE(isLoopbackAddress("127.0.0.1"));
  EXPECT_TRUE(isLoopbackAddress("::1"));
  EXPECT_FALSE(isLoopbackAddress("0.0.0.0"));
  EXPECT_FALSE(isLoopbackAddress("192.168.1.20"));
  EXPECT_EQ(decodeQueryValue("a%2Fb+c%zz"), "a/b c%zz");
}

TEST(ConsoleJson, BoatDetailAndLiveMessage) {
  FleetView view;
  AlertMonitor alerts({}, 0.0);
  view.onBoatPose(pose("boat-1", 3.0, 4.0, 0.0, 0.01, 0.01), 10.0);
  auto first = status("boat-1", rivermap_msg_MODE_OUTDOOR);
  first.last_correction_shift_m = -1.0;  // none yet
  view.onBoatStatus(first, 10.0);
  view.onBoatPose(pose("boat-2", 1.0, 1.0, 0.0, std::nan(""), 0.01), 12.0);
  const ClockMap clock{12.0, 1000.0};
  EXPECT_FALSE(boatJson(view, "boat-9", clock).has_value());
  const auto detail = *boatJson(view, "boat-1", clock);
  EXPECT_EQ(detail["mode"], "fix");
  EXPECT_DOUBLE_EQ(detail["pose"]["x_m"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(detail["age_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(detail["history"][0]["utc_s"].get<double>(), 1010.0);
  EXPECT_EQ(detail["map_version"], 3);
  EXPECT_TRUE(detail["last_correction"]["shift_m"].is_null());
  EXPECT_DOUBLE_EQ(detail["last_correction"]["age_s"].get<double>(), 1.0);
  const auto live = liveJson(view, alerts, clock, 11.0);  // only what changed after 11 s
  ASSERT_EQ(live["boats"].size(), 1u);
  EXPECT_EQ(live["boats"][0]["boat_id"], "boat-2");
  EXPECT_TRUE(live["boats"][0]["pose"]["sigma_major_m"].is_number());  // a NaN covariance gives zeros, not invalid JSON
  EXPECT_TRUE(nlohmann::json::parse(live.dump()).is_object());
}

// Reads a PNG back and returns the ARGB of one pixel.
std::uint32_t pixelOf(const std::string& png, int col, int row, int* size) {
  struct Reader {
    const std::string* data;
    std::size_t at;
  } reader{&png, 0};
  cairo_surface_t* surface = cairo_image_surface_create_from_png_stream(
      [](void* closure, unsigned char* out, unsigned int length) {
        auto* r = static_cast<Reader*>(closure);
        if (r->at + length > r->data->size()) return CAIRO_STATUS_READ_ERROR;
        std::memcpy(out, r->data->data() + r->at, length);
        r->at += length;
        return CAIRO_STATUS_SUCCESS;
      },
      &reader);
  EXPECT_EQ(cairo_surface_status(surface), CAIRO_STATUS_SUCCESS);
  *size = cairo_image_surface_get_width(surface);
  const auto* line = reinterpret_cast<const std::uint32_t*>(cairo_image_surface_get_data(surface) +
                                                           row * cairo_image_surface_get_stride(surface));
  const std::uint32_t value = line[col];
  cairo_surface_destroy(surface);
  return value;
}

TEST(ConsoleTopView, CellsWithPointsAreColouredByHeightTheRestTransparent) {
  // A 10 m tile at (50, 50) drawn at 0.5 m: a low point in the south-west cell, a high one in the north-east.
  std::vector<Eigen::Vector3f> points{{50.2f, 50.2f, 1.5f}, {59.8f, 59.8f, 2.5f}, {55.f, 55.f, std::nanf("")}, {80.f, 80.f, 2.f}};
  TopViewSettings settings;
  settings.cell_m = 0.5;
  settings.z_low_m = 1.5;
  settings.z_high_m = 2.5;
  const std::string png = renderTopViewPng(points, {50.0, 50.0}, 10.0, settings);
  int size = 0;
  const std::uint32_t south_west = pixelOf(png, 0, 19, &size);
  const std::uint32_t north_east = pixelOf(png, 19, 0, &size);
  const std::uint32_t empty = pixelOf(png, 10, 10, &size);
  EXPECT_EQ(size, 20);
  EXPECT_EQ(south_west >> 24, 0xffu);
  EXPECT_EQ(north_east >> 24, 0xffu);
  EXPECT_LT((south_west >> 16) & 0xff, (north_east >> 16) & 0xff);  // higher is redder
  EXPECT_EQ(empty, 0u);
}

}  // namespace
}  // namespace rivermap::console
