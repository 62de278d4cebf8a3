#include "shared/sim/velodyne_beams.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "shared/core/input_error.hpp"

namespace rivermap::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kFiringInterval_s = 2.304e-6;  // between firings within a sequence (both models)

// VLP-32C, laser ids 0..31: vertical and rotational corrections of Velodyne's calibration (VeloView).
constexpr double kVlp32cElevation_deg[32] = {
    -25.0, -1.0, -1.667, -15.639, -11.31, 0.0, -0.667, -8.843, -7.254, 0.333, -0.333, -6.148, -5.333, 1.333, 0.667,
    -4.0, -4.667, 1.667, 1.0, -3.667, -3.333, 3.333, 2.333, -2.667, -3.0, 7.0, 4.667, -2.333, -2.0, 15.0, 10.333,
    -1.333};
constexpr double kVlp32cAzimuthOffset_deg[32] = {
    -1.4, 4.2, -1.4, 1.4, -1.4, 1.4, -4.2, 1.4, -1.4, 4.2, -1.4, 1.4, -4.2, 1.4, -4.2, 1.4,
    -1.4, 4.2, -1.4, 4.2, -4.2, 1.4, -1.4, 1.4, -1.4, 1.4, -1.4, 4.2, -4.2, 1.4, -1.4, 1.4};

void assignRings(std::vector<LaserBeam>& beams) {
  std::vector<size_t> order(beams.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return beams[a].elevation_rad < beams[b].elevation_rad; });
  for (size_t r = 0; r < order.size(); ++r) beams[order[r]].ring = static_cast<std::uint16_t>(r);
}

}  // namespace

std::vector<LaserBeam> velodyneBeams(const std::string& model) {
  std::vector<LaserBeam> beams;
  if (model == "VLP-32C") {
    for (int id = 0; id < 32; ++id)  // two lasers fire together, 16 firings per sequence
      beams.push_back({kVlp32cElevation_deg[id] * kDeg, kVlp32cAzimuthOffset_deg[id] * kDeg, (id / 2) * kFiringInterval_s, 0});
  } else if (model == "VLP-16") {
    for (int id = 0; id < 16; ++id) {  // ids alternate below and above the horizon: -15, 1, -13, 3, ...
      const double elevation_deg = (id % 2 == 0) ? -15.0 + id : id;
      beams.push_back({elevation_deg * kDeg, 0.0, id * kFiringInterval_s, 0});
    }
  } else {
    throw InputError("lidar model '" + model + "': unknown (VLP-32C or VLP-16)");
  }
  assignRings(beams);
  return beams;
}

}  // namespace rivermap::sim
