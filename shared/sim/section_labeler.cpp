#include "shared/sim/section_labeler.hpp"

#include <limits>

namespace rivermap::sim {

namespace {

bool alongMonotonousBank(const World& world, const Eigen::Vector2d& xy) {
  // The reach the boat is on is the one whose water it is deepest inside.
  const Reach* nearest = nullptr;
  double best = std::numeric_limits<double>::infinity(), s_on = 0.0;
  for (const auto& reach : world.reaches) {
    double d = 0.0;
    const double s = reach.centerline.project(xy, &d);
    if (d - 0.5 * reach.widthAt(s) < best) best = d - 0.5 * reach.widthAt(s), nearest = &reach, s_on = s;
  }
  if (!nearest) return false;
  for (const auto& span : world.monotonous_banks)
    if (span.reach == nearest->name && s_on >= span.s_begin_m && s_on <= span.s_end_m) return true;
  return false;
}

}  // namespace

std::vector<SectionLabel> labelSections(const World& world, const BoatTrajectory& boat, const GnssModel& gnss,
                                        const Eigen::Isometry3d& T_body_antenna, const std::vector<double>& stamps_s) {
  std::vector<SectionLabel> labels(stamps_s.size());
  std::vector<bool> covered(stamps_s.size());
  for (size_t i = 0; i < stamps_s.size(); ++i) {
    const Eigen::Isometry3d T_map_body = boat.T_map_body(stamps_s[i]);
    labels[i].stamp_s = stamps_s[i];
    covered[i] = gnss.deckOverhead(T_map_body * T_body_antenna.translation());
    labels[i].monotonous_wall = alongMonotonousBank(world, T_map_body.translation().head<2>());
  }
  // Each run of covered frames is short or long by the distance travelled under it.
  for (size_t begin = 0; begin < stamps_s.size();) {
    size_t end = begin;
    while (end < stamps_s.size() && covered[end] == covered[begin]) ++end;
    if (covered[begin]) {
      const double length = boat.travelled_m(stamps_s[end - 1]) - boat.travelled_m(stamps_s[begin]);
      for (size_t i = begin; i < end; ++i) labels[i].cover = length >= kLongCoverMin_m ? CoverKind::kLongCover : CoverKind::kShortCover;
    }
    begin = end;
  }
  return labels;
}

}  // namespace rivermap::sim
