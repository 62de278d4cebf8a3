#include "shared/sim/world_builder.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "shared/core/input_error.hpp"

namespace rivermap::sim {

namespace {

constexpr double kWallThickness_m = 0.6;
constexpr double kWallFoot_m = 2.5;       // walls reach this far below the survey water level
constexpr double kWallSegment_m = 2.0;
constexpr double kStretch_m = 60.0;       // feature density is drawn per stretch of bank

class Builder {
 public:
  Builder(const ScenarioConfig& scenario)
      : config_(scenario.world), rng_(scenario.worldSeed() * 7919u + 17u), tops_rng_(scenario.worldSeed() * 104729u + 3u),
        water_m_(scenario.passes.empty() ? 0.0 : scenario.passes.front().water_level_m),
        pass_count_(static_cast<int>(scenario.passes.size())), passes_(scenario.passes) {}

  World build() {
    for (const auto& reach : config_.reaches) addReach(reach);
    for (const auto& span : config_.monotonous) {
      world_.monotonous_banks.push_back(span_of("monotonous", span.reach, span.s_begin_m, span.s_end_m));
      if (span.bare) world_.bare_banks.push_back(world_.monotonous_banks.back());
    }
    for (size_t i = 0; i < world_.reaches.size(); ++i) addWalls(i);
    for (const auto& bridge : config_.bridges) addBridge(bridge);
    for (const auto& expressway : config_.expressways) addExpressway(expressway);
    for (size_t i = 0; i < world_.reaches.size(); ++i)
      for (int side : {+1, -1}) {
        addBankFeatures(i, side);
        addBuildings(i, side);
        addBankTops(i, side);
      }
    return std::move(world_);
  }

 private:
  double uniform(const Range& r) { return std::uniform_real_distribution<double>(r[0], r[1])(rng_); }
  double uniform(double a, double b) { return uniform(Range{a, b}); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }

  const Reach& reachNamed(const std::string& name, const std::string& what) const {
    for (const auto& r : world_.reaches)
      if (r.name == name) return r;
    throw InputError("scenario: " + what + " refers to unknown reach '" + name + "'");
  }
  ReachSpan span_of(const std::string& name, const std::string& reach, double a, double b) const {
    const Reach& r = reachNamed(reach, name);
    if (a < 0.0 || b > r.centerline.length_m() + 1e-6)
      throw InputError("scenario: " + name + " span [" + std::to_string(a) + ", " + std::to_string(b) +
                       "] m lies outside reach '" + reach + "' (length " + std::to_string(r.centerline.length_m()) + " m)");
    return {name, reach, a, b};
  }

  void addReach(const ReachConfig& config) {
    std::vector<Eigen::Vector2d> control = config.control_points_m;
    if (!config.joins.empty()) {  // a branch starts on the centreline of the reach it joins
      const Polyline& main = reachNamed(config.joins, "reach '" + config.name + "'").centerline;
      control.front() = main.pointAt(main.project(control.front()));
    }
    Reach reach;
    reach.name = config.name;
    reach.centerline = Polyline::smoothThrough(control, 1.0);
    const double length = reach.centerline.length_m();
    const double mid = 0.5 * (config.width_m[0] + config.width_m[1]);
    const double amplitude = 0.5 * (config.width_m[1] - config.width_m[0]);
    const double wavelength1 = uniform(250.0, 500.0), wavelength2 = uniform(90.0, 160.0);
    const double phase1 = uniform(0.0, 2.0 * M_PI), phase2 = uniform(0.0, 2.0 * M_PI);
    const size_t samples = reach.centerline.points().size();
    for (size_t i = 0; i < samples; ++i) {
      const double s = length * static_cast<double>(i) / static_cast<double>(std::max<size_t>(1, samples - 1));
      reach.width_m.push_back(mid + amplitude * (0.65 * std::sin(2.0 * M_PI * s / wavelength1 + phase1) +
                                                 0.35 * std::sin(2.0 * M_PI * s / wavelength2 + phase2)));
    }
    wall_height_[config.name] = config.wall_height_m;
    world_.reaches.push_back(std::move(reach));
  }

  double wallTop_m(const Reach& reach, int side, double s) const {
    const Range h = wall_height_.at(reach.name);
    const double u = 0.5 + 0.5 * std::sin(s / 70.0 + (side > 0 ? 0.0 : 2.1) + static_cast<double>(reach.name.size()));
    return water_m_ + h[0] + u * (h[1] - h[0]);
  }

  // A point on the inner face of a bank and the direction into the river there.
  struct BankFrame {
    Eigen::Vector2d face, into_river, along;
    double heading_rad;
  };
  BankFrame bankAt(const Reach& reach, int side, double s) const {
    const Eigen::Vector2d n = reach.centerline.normalAt(s);
    return {reach.centerline.pointAt(s) + side * 0.5 * reach.widthAt(s) * n, -side * n,
            reach.centerline.tangentAt(s), reach.centerline.headingAt(s)};
  }

  bool insideOtherWater(size_t self, const Eigen::Vector2d& p, double margin_m) const {
    for (size_t i = 0; i < world_.reaches.size(); ++i) {
      if (i == self) continue;
      double d = 0.0;
      const double s = world_.reaches[i].centerline.project(p, &d);
      const double len = world_.reaches[i].centerline.length_m();
      if (s > 0.5 && s < len - 0.5 && d < 0.5 * world_.reaches[i].widthAt(s) + margin_m) return true;
    }
    return false;
  }

  void addBox(const Eigen::Vector2d& xy, double z_low, double z_high, double half_along, double half_across,
              double yaw, SurfaceClass surface, float reflectivity, PassMask passes = kAllPasses) {
    Box box;
    box.center_m = Eigen::Vector3d(xy.x(), xy.y(), 0.5 * (z_low + z_high));
    box.half_extents_m = Eigen::Vector3d(half_along, half_across, 0.5 * (z_high - z_low));
    box.yaw_rad = yaw;
    box.surface = surface;
    box.reflectivity = reflectivity;
    box.passes = passes;
    world_.boxes.push_back(box);
  }

  void addWalls(size_t index) {
    const Reach& reach = world_.reaches[index];
    const double length = reach.centerline.length_m();
    for (int side : {+1, -1})
      for (double s = 0.0; s < length; s += kWallSegment_m) {
        const double mid = std::min(s + 0.5 * kWallSegment_m, length);
        const BankFrame bank = bankAt(reach, side, mid);
        const Eigen::Vector2d center = bank.face - 0.5 * kWallThickness_m * bank.into_river;
        if (insideOtherWater(index, center, 0.3)) continue;  // the junction opens the wall
        // Segments overlap a little so that the outside of a bend has no gaps.
        addBox(center, water_m_ - kWallFoot_m, wallTop_m(reach, side, mid), 0.5 * kWallSegment_m + 0.08,
               0.5 * kWallThickness_m, bank.heading_rad, SurfaceClass::kWall, 0.35f);
      }
  }

  bool inSpans(const std::vector<ReachSpan>& spans, const std::string& reach, double s, double margin) const {
    for (const auto& span : spans)
      if (span.reach == reach && s > span.s_begin_m - margin && s < span.s_end_m + margin) return true;
    return false;
  }

  void addBankFeatures(size_t index, int side) {
    const Reach& reach = world_.reaches[index];
    const double length = reach.centerline.length_m();
    double spacing = 0.0, next_stretch = 0.0;
    for (double s = uniform(2.0, 10.0); s < length - 4.0;) {
      if (s >= next_stretch) {  // density varies along the bank: log-uniform spacing per stretch
        spacing = std::exp(uniform(std::log(config_.feature_spacing_m[0]), std::log(config_.feature_spacing_m[1])));
        next_stretch = s + kStretch_m;
      }
      const bool blocked = inSpans(world_.monotonous_banks, reach.name, s, 6.0) ||
                           inSpans(world_.bridges, reach.name, s, 3.0) ||
                           insideOtherWater(index, bankAt(reach, side, s).face, 3.0);
      if (!blocked) s += addFeature(reach, side, s);
      s += spacing * uniform(0.6, 1.4);
    }
  }

  // Adds one feature at arc length s; returns the length of bank it uses.
  double addFeature(const Reach& reach, int side, double s) {
    const BankFrame b = bankAt(reach, side, s);
    const double top = wallTop_m(reach, side, s), yaw = b.heading_rad;
    const auto at = [&](double along, double out) { return Eigen::Vector2d(b.face + along * b.along + out * b.into_river); };
    if (chance(config_.moored_boat_probability)) return addMooredBoat(b, yaw);
    const double kind = uniform(0.0, 1.0);
    if (kind < 0.22) {  // stairs down to the water: steps that protrude more near the bottom
      const int steps = static_cast<int>(uniform(4.0, 7.0));
      const double rise = (top - water_m_ + 0.3) / steps;
      for (int k = 0; k < steps; ++k)
        addBox(at(0.0, 0.5 * (steps - k) * 0.35), water_m_ - 0.3, water_m_ - 0.3 + (k + 1) * rise, 1.0,
               0.5 * (steps - k) * 0.35, yaw, SurfaceClass::kStairs, 0.4f);
      return 2.5;
    }
    if (kind < 0.45) {  // ladder: two rails and a few rungs
      for (double offset : {-0.22, 0.22})
        addBox(at(offset, 0.08), water_m_ - 0.5, top, 0.03, 0.05, yaw, SurfaceClass::kLadder, 0.6f);
      return 0.6;
    }
    if (kind < 0.65) {  // pipe along the wall, or a drain pipe down it
      const double z = water_m_ + uniform(0.6, top - water_m_ - 0.4);
      if (chance(0.5)) {
        const double half = uniform(1.5, 4.0);
        addBox(at(half, 0.25), z - 0.15, z + 0.15, half, 0.15, yaw, SurfaceClass::kPipe, 0.55f);
        return 2.0 * half;
      }
      addBox(at(0.0, 0.2), water_m_ - 0.2, top, 0.12, 0.12, yaw, SurfaceClass::kPipe, 0.55f);
      return 0.5;
    }
    if (kind < 0.75) {  // floating pier (pontoon)
      const double half = uniform(3.0, 5.0);
      addBox(at(half, 1.3), water_m_ - 0.25, water_m_ + 0.45, half, 1.3, yaw, SurfaceClass::kPier, 0.3f);
      return 2.0 * half;
    }
    // buttress (pilaster) standing proud of the wall
    const double out = uniform(0.2, 0.45);
    addBox(at(0.0, 0.5 * out), water_m_ - 0.5, top, 0.45, 0.5 * out, yaw, SurfaceClass::kWall, 0.35f);
    return 1.0;
  }

  double addMooredBoat(const BankFrame& b, double yaw) {
    const double half_length = uniform(4.0, 7.0), half_beam = uniform(1.2, 1.7);
    // Which passes see the boat where: moved boats get a second copy along the bank.
    PassMask here = 1u, moved = 0u;
    for (int p = 1; p < pass_count_; ++p) {
      if (const int as = sceneOf(p); as >= 0) {  // that pass's scene: no draw of its own
        here |= (here >> as & 1u) << p;
        moved |= (moved >> as & 1u) << p;
        continue;
      }
      const double draw = uniform(0.0, 1.0);
      const auto& pass = passes_[static_cast<size_t>(p)];
      if (draw < pass.moored_boats_removed_fraction) continue;
      if (draw < pass.moored_boats_removed_fraction + pass.moored_boats_moved_fraction) moved |= 1u << p;
      else here |= 1u << p;
    }
    const double shift = (chance(0.5) ? 1.0 : -1.0) * uniform(6.0, 14.0);
    for (const auto& [mask, along] : {std::pair{here, 0.0}, std::pair{moved, shift}}) {
      if (mask == 0u) continue;
      const Eigen::Vector2d hull = b.face + along * b.along + (0.5 + half_beam) * b.into_river;
      addBox(hull, water_m_ - 0.4, water_m_ + 0.8, half_length, half_beam, yaw, SurfaceClass::kMooredBoat, 0.5f, mask);
      addBox(hull - 0.2 * half_length * b.along, water_m_ + 0.8, water_m_ + 2.0, 0.4 * half_length, 0.8 * half_beam,
             yaw, SurfaceClass::kMooredBoat, 0.45f, mask);
    }
    return 2.0 * half_length + 1.0;
  }

  void addBuildings(size_t index, int side) {
    const Reach& reach = world_.reaches[index];
    const double length = reach.centerline.length_m();
    for (double s = uniform(0.0, 8.0); s < length;) {
      const double half_length = 0.5 * uniform(config_.building_length_m), half_depth = 0.5 * uniform(8.0, 20.0);
      const double mid = std::min(s + half_length, length);
      const BankFrame b = bankAt(reach, side, mid);
      const double setback = kWallThickness_m + uniform(config_.building_setback_m);
      const Eigen::Vector2d center = b.face - (setback + half_depth) * b.into_river;
      // Heights vary, with an occasional tower that blocks much of the sky.
      const double height = chance(0.15) ? uniform(config_.building_height_m[1] * 0.7, config_.building_height_m[1])
                                         : uniform(config_.building_height_m[0], config_.building_height_m[1] * 0.6);
      bool clear = world_.signedDistanceToWater_m(center) > half_depth + 1.0;
      for (double u : {-1.0, 1.0})
        for (double v : {-1.0, 1.0})
          clear = clear && world_.signedDistanceToWater_m(center + u * half_length * b.along + v * half_depth * b.into_river) > 1.0;
      // Behind a bare bank there is nothing (the draws above are made anyway: other spans keep their world).
      const bool behind_bare = inSpans(world_.bare_banks, reach.name, mid, half_length);
      if (clear && !behind_bare)
        addBox(center, wallTop_m(reach, side, mid), wallTop_m(reach, side, mid) + height, half_length, half_depth,
               b.heading_rad, SurfaceClass::kBuilding, 0.25f);
      s += 2.0 * half_length + uniform(config_.building_gap_m);
    }
  }

  // Trees, railings and people on the bank tops, from a random stream of their own: a world without them
  // keeps every other box where it was.
  void addBankTops(size_t index, int side) {
    const Reach& reach = world_.reaches[index];
    const double length = reach.centerline.length_m();
    const auto draw = [this](double a, double b) { return std::uniform_real_distribution<double>(a, b)(tops_rng_); };
    const auto free = [&](double s) {
      return !inSpans(world_.monotonous_banks, reach.name, s, 2.0) && !inSpans(world_.bridges, reach.name, s, 4.0) &&
             !insideOtherWater(index, bankAt(reach, side, s).face, 2.0);
    };
    for (double stretch = 0.0; stretch < length; stretch += kStretch_m) {
      const double end = std::min(stretch + kStretch_m, length);
      const bool railing = draw(0.0, 1.0) < config_.railing_stretch_probability;
      const bool trees = draw(0.0, 1.0) < config_.tree_stretch_probability;
      for (double s = stretch + 1.0; railing && s + 2.0 < length; s += 2.0)  // a section spans [s, s + 2]
        if (s < end && free(s) && free(s + 2.0)) addRailing(reach, side, s);
      for (double s = stretch + draw(2.0, 8.0); trees && s < end; s += draw(7.0, 16.0))
        if (free(s)) addTree(reach, side, s, draw);
      const double expected_people = config_.people_per_km * (end - stretch) / 1000.0;
      for (double u = draw(0.0, 1.0); u < expected_people; u += draw(0.5, 1.5)) {
        const double s = draw(stretch, end);
        if (free(s)) addPerson(reach, side, s, draw);
      }
    }
  }

  // A 2 m section of railing on the wall top: a post and the top rail.
  void addRailing(const Reach& reach, int side, double s) {
    const BankFrame b = bankAt(reach, side, s);
    const double top = wallTop_m(reach, side, s);
    const Eigen::Vector2d at = b.face - 0.15 * b.into_river;
    addBox(at, top, top + 1.0, 0.03, 0.03, b.heading_rad, SurfaceClass::kRailing, 0.5f);
    addBox(at + 1.0 * b.along, top + 0.95, top + 1.05, 1.02, 0.025, b.heading_rad, SurfaceClass::kRailing, 0.5f);
  }

  // A tree just behind the wall: a trunk and a canopy that overhangs the wall top.
  template <typename Draw>
  void addTree(const Reach& reach, int side, double s, Draw& draw) {
    const BankFrame b = bankAt(reach, side, s);
    const double top = wallTop_m(reach, side, s);
    const double back = draw(0.8, 2.5), half_crown = draw(1.5, 3.0), base = top + draw(2.0, 3.0);
    const Eigen::Vector2d at = b.face - back * b.into_river;
    addBox(at, top, base, 0.15, 0.15, b.heading_rad, SurfaceClass::kTreeTrunk, 0.3f);
    addBox(at, base, base + draw(3.0, 5.0), half_crown, half_crown, b.heading_rad, SurfaceClass::kFoliage, 0.35f);
  }

  // Someone on the bank top, there on some passes only.
  template <typename Draw>
  void addPerson(const Reach& reach, int side, double s, Draw& draw) {
    const BankFrame b = bankAt(reach, side, s);
    const double top = wallTop_m(reach, side, s);
    PassMask passes = 0u;
    for (int p = 0; p < pass_count_; ++p) {
      const int as = sceneOf(p);
      passes |= (as >= 0 ? (passes >> as & 1u) : draw(0.0, 1.0) < 0.5 ? 1u : 0u) << p;
    }
    if (passes == 0u) return;
    // One draw per statement: the order of a call's arguments is up to the compiler.
    const double back = draw(0.5, 3.0);
    const double height = draw(1.55, 1.85);
    const double turn = draw(0.0, 3.0);
    addBox(b.face - back * b.into_river, top, top + height, 0.25, 0.2, b.heading_rad + turn, SurfaceClass::kPerson, 0.4f,
           passes);
  }

  void addBridge(const BridgeConfig& config) {
    const std::string name = "bridge " + std::to_string(world_.bridges.size() + 1);
    const Reach& reach = reachNamed(config.reach, name);
    world_.bridges.push_back(span_of(name, config.reach, config.s_m - 0.5 * config.deck_width_m,
                                     config.s_m + 0.5 * config.deck_width_m));
    const Eigen::Vector2d center = reach.centerline.pointAt(config.s_m);
    const Eigen::Vector2d along = reach.centerline.tangentAt(config.s_m), across = reach.centerline.normalAt(config.s_m);
    const double yaw = reach.centerline.headingAt(config.s_m), width = reach.widthAt(config.s_m);
    const double underside = water_m_ + config.clearance_m, half_span = 0.5 * width + 8.0;
    addBox(center, underside, underside + 1.2, 0.5 * config.deck_width_m, half_span, yaw, SurfaceClass::kBridgeDeck, 0.3f);
    for (double edge : {-1.0, 1.0})  // parapets along both edges of the deck
      addBox(center + edge * (0.5 * config.deck_width_m - 0.2) * along, underside + 1.2, underside + 2.3, 0.2,
             half_span, yaw, SurfaceClass::kBridgeDeck, 0.4f);
    if (config.river_piers && width >= 24.0)
      for (double offset : {-0.3 * width, 0.3 * width})
        addBox(center + offset * across, water_m_ - kWallFoot_m, underside, 0.45 * config.deck_width_m, 0.6, yaw,
               SurfaceClass::kBridgePier, 0.35f);
  }

  void addExpressway(const ExpresswayConfig& config) {
    const Reach& reach = reachNamed(config.reach, "expressway");
    world_.expressways.push_back(span_of("expressway", config.reach, config.s_begin_m, config.s_end_m));
    const double underside = water_m_ + config.clearance_m;
    constexpr double kSegment_m = 8.0;
    for (double s = config.s_begin_m; s < config.s_end_m; s += kSegment_m) {
      const double mid = std::min(s + 0.5 * kSegment_m, config.s_end_m);
      addBox(reach.centerline.pointAt(mid), underside, underside + 1.8, 0.5 * kSegment_m + 0.3,
             0.5 * config.deck_width_m, reach.centerline.headingAt(mid), SurfaceClass::kExpresswayDeck, 0.3f);
    }
    for (double s = config.s_begin_m + 0.5 * config.pillar_spacing_m; s < config.s_end_m; s += config.pillar_spacing_m) {
      const Eigen::Vector2d center = reach.centerline.pointAt(s), across = reach.centerline.normalAt(s);
      const double yaw = reach.centerline.headingAt(s), half_width = 0.5 * reach.widthAt(s);
      for (double side : {-1.0, 1.0})
        addBox(center + side * (half_width - 2.0) * across, water_m_ - kWallFoot_m, underside, 0.8, 0.8, yaw,
               SurfaceClass::kExpresswayPillar, 0.35f);
      // The pier cap under the deck belongs to the deck: it takes the sky away like the deck does.
      addBox(center, underside - 1.4, underside, 0.9, half_width - 1.0, yaw, SurfaceClass::kExpresswayDeck, 0.35f);
    }
  }

  /// The index of the earlier pass whose scene pass p sees (PassConfig::scene_as), or -1: its own.
  int sceneOf(int p) const {
    const std::string& as = passes_[static_cast<size_t>(p)].scene_as;
    for (int q = 0; q < p && !as.empty(); ++q)
      if (passes_[static_cast<size_t>(q)].name == as) return q;
    return -1;
  }

  const WorldConfig& config_;
  std::mt19937_64 rng_;
  std::mt19937_64 tops_rng_;  ///< trees, railings, people
  double water_m_;
  int pass_count_;
  const std::vector<PassConfig>& passes_;
  std::map<std::string, Range> wall_height_;
  World world_;
};

}  // namespace

World buildWorld(const ScenarioConfig& scenario) { return Builder(scenario).build(); }

}  // namespace rivermap::sim
