#pragma once
// The GNSS receiver on the boat. The solution kind follows the sky view at the antenna: a deck overhead gives
// no solution, a strongly blocked sky FLOAT or DGPS, open sky RTK FIX after a re-fix delay (and, from a cold
// start, only after cold_start_s). The errors are those of gnss_errors.hpp, plus a receiver-to-LiDAR clock
// offset (time_offset_s).
#include <Eigen/Core>
#include <vector>

#include "shared/geo/map_projection.hpp"
#include "shared/nmea/gnss_fix.hpp"
#include "shared/sim/boat_motion.hpp"
#include "shared/sim/gnss_errors.hpp"
#include "shared/sim/ray_caster.hpp"
#include "shared/sim/scenario.hpp"

namespace rivermap::sim {

/// What really happened at one epoch (for tests and evaluation; never seen by the positioning).
struct GnssEpochTruth {
  double stamp_s = 0.0;
  Eigen::Vector3d p_map_antenna = Eigen::Vector3d::Zero();  ///< true antenna position
  Eigen::Vector3d error_m = Eigen::Vector3d::Zero();        ///< reported minus true (map frame)
  int visible_satellites = 0;
  bool deck_overhead = false;
  bool wrong_fix = false;
  nmea::SolutionKind kind = nmea::SolutionKind::kNone;
};

class GnssModel {
 public:
  GnssModel(const GnssConfig& config, const RayCaster& caster, const geo::MapProjection& projection, unsigned seed);

  /// Every epoch of the pass, in time order (the noise is a process over time, so this runs once).
  void run(const BoatTrajectory& boat, std::vector<nmea::GnssFix>& fixes, std::vector<GnssEpochTruth>& truth);

  /// Whether a deck is straight above `p_map` (within 40 m): the test of "cover" used for labels too.
  bool deckOverhead(const Eigen::Vector3d& p_map) const;
  int visibleSatellites(const Eigen::Vector3d& p_map) const;

 private:
  nmea::GnssFix reportedFix(const BoatTrajectory& boat, const GnssEpochTruth& epoch, const GnssEpochError& error) const;

  GnssConfig config_;
  const RayCaster& caster_;
  const geo::MapProjection& projection_;
  unsigned seed_;
  std::vector<Eigen::Vector3d> satellite_directions_;  ///< unit, map frame
};

}  // namespace rivermap::sim
