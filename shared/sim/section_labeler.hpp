#pragma once
// Labels each LiDAR frame with the kind of section the boat is in: open sky / short cover / long cover (a
// deck straight above the antenna; covers shorter than `long_cover_min_m` of travel are short), and whether
// it runs along a monotonous bank.
#include <vector>

#include "shared/core/section_kind.hpp"
#include "shared/sim/boat_motion.hpp"
#include "shared/sim/gnss_model.hpp"
#include "shared/sim/world.hpp"

namespace rivermap::sim {

constexpr double kLongCoverMin_m = 100.0;

std::vector<SectionLabel> labelSections(const World& world, const BoatTrajectory& boat, const GnssModel& gnss,
                                        const Eigen::Isometry3d& T_body_antenna, const std::vector<double>& stamps_s);

}  // namespace rivermap::sim
