#pragma once
// Optional rigid alignment of the estimate onto ground truth before the errors are taken. Our estimates and
// GT share the map frame, so the default is none; kSe3 is for comparing with SLAM systems that start in their
// own frame, as conventional ATE does (least-squares rotation and translation of positions, no scale).
#include <optional>
#include <string_view>
#include <vector>

#include "shared/eval/trajectory_association.hpp"

namespace rivermap::eval {

enum class Alignment { kNone, kSe3 };

constexpr std::string_view toString(Alignment alignment) {
  return alignment == Alignment::kSe3 ? "se3" : "none";
}

inline std::optional<Alignment> parseAlignment(std::string_view text) {
  if (text == "none") return Alignment::kNone;
  if (text == "se3") return Alignment::kSe3;
  return std::nullopt;
}

/// The rigid transform T that minimises sum |p_gt - T p_est|^2 over the matches (Umeyama, no scale).
/// Identity for fewer than 3 matches, where the rotation is not determined.
Eigen::Isometry3d estimateSe3Alignment(const std::vector<MatchedPose>& matches);

/// Replaces every T_map_est by T_gt_est * T_map_est.
void applyAlignment(const Eigen::Isometry3d& T_gt_est, std::vector<MatchedPose>& matches);

}  // namespace rivermap::eval
