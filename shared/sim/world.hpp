#pragma once
// The simulated river world: reaches (centreline and width), and every solid surface as a yawed box.
// Boxes are the "true surfaces": the ray caster hits them, and a map can be scored against them later.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "shared/sim/polyline.hpp"

namespace rivermap::sim {

enum class SurfaceClass : std::uint8_t {
  kWall, kStairs, kPier, kLadder, kPipe, kMooredBoat, kBuilding,
  kBridgeDeck, kBridgePier, kExpresswayDeck, kExpresswayPillar,
  kFoliage, kTreeTrunk, kRailing, kPerson,
};
std::string_view toString(SurfaceClass surface);
bool parseSurfaceClass(std::string_view text, SurfaceClass& out);
/// Foliage lets part of the beams through its gaps (the LiDAR model passes them on to what is behind).
inline bool isFoliage(SurfaceClass s) { return s == SurfaceClass::kFoliage; }
/// Decks are what take the sky away from a GNSS antenna ("cover").
inline bool isDeck(SurfaceClass s) { return s == SurfaceClass::kBridgeDeck || s == SurfaceClass::kExpresswayDeck; }

/// Bit i set: present in pass i of the scenario (moored boats move between days).
using PassMask = std::uint32_t;
constexpr PassMask kAllPasses = 0xffffffffu;

struct Box {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Constant(0.5);  ///< along the box's own x, y, z
  double yaw_rad = 0.0;                                               ///< rotation about map z
  SurfaceClass surface = SurfaceClass::kWall;
  float reflectivity = 0.3f;  ///< 0..1, scales the simulated intensity
  PassMask passes = kAllPasses;
};

struct Reach {
  std::string name;
  Polyline centerline;
  std::vector<double> width_m;  ///< at each centreline sample
  double widthAt(double s_m) const;
};

/// An interval along a reach (monotonous banks, bridge and expressway footprints).
struct ReachSpan {
  std::string name;   ///< e.g. "bridge 2" or "expressway"
  std::string reach;
  double s_begin_m = 0.0, s_end_m = 0.0;
};

struct World {
  std::vector<Reach> reaches;
  std::vector<Box> boxes;
  std::vector<ReachSpan> monotonous_banks;  ///< both banks without any feature
  std::vector<ReachSpan> bare_banks;        ///< monotonous banks without buildings behind them either
  std::vector<ReachSpan> bridges;
  std::vector<ReachSpan> expressways;

  const Reach& reach(std::string_view name) const;  ///< throws std::out_of_range naming it
  /// Shortest distance from `p` (map xy) to open water of any reach, negative inside the water.
  double signedDistanceToWater_m(const Eigen::Vector2d& p) const;
};

/// Distance from a point to the surface of a box (0 on it; positive outside and inside alike).
double distanceToBoxSurface_m(const Box& box, const Eigen::Vector3d& p_map);

}  // namespace rivermap::sim
