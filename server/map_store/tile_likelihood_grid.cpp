#include "server/map_store/tile_likelihood_grid.hpp"

#include "server/map_store/binary_codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace rivermap::map_store {

int tileGridLog2(double tile_size_m, double resolution_m) {
  const double k = std::round(std::log2(tile_size_m / resolution_m));
  return static_cast<int>(std::clamp(k, 1.0, 14.0));
}

TileLikelihoodGrid::TileLikelihoodGrid(const std::vector<Eigen::Vector3f>& points_map, std::int32_t tile_ix,
                                       std::int32_t tile_iy, double tile_size_m, double band_min_z_m, double band_max_z_m,
                                       const LikelihoodGridConfig& config)
    : k_(tileGridLog2(tile_size_m, config.resolution_m)) {
  const std::int64_t cells = std::int64_t{1} << k_;
  resolution_m_ = tile_size_m / static_cast<double>(cells);
  const double reach_m = 3.0 * config.sigma_m;  // exp(-4.5) * 255 < 3: nothing worth storing beyond
  margin_ = static_cast<int>(std::ceil(reach_m / resolution_m_));
  for (const auto& p : points_map) band_points_ += (p.z() >= band_min_z_m && p.z() <= band_max_z_m) ? 1 : 0;
  if (band_points_ == 0) return;

  Level base;
  base.origin_x = tile_ix * cells - margin_;
  base.origin_y = tile_iy * cells - margin_;
  base.width = cells + 2 * margin_;
  base.cells.assign(static_cast<std::size_t>(base.width * base.width), 0);
  const double inverse = 1.0 / resolution_m_, inverse_2s2 = 1.0 / (2.0 * config.sigma_m * config.sigma_m);
  const double reach2 = reach_m * reach_m;
  for (const auto& p : points_map) {
    if (p.z() < band_min_z_m || p.z() > band_max_z_m) continue;
    const double u = p.x() * inverse, v = p.y() * inverse;  // continuous global cell coordinates
    const auto cu = static_cast<std::int64_t>(std::floor(u)), cv = static_cast<std::int64_t>(std::floor(v));
    for (std::int64_t y = cv - margin_; y <= cv + margin_; ++y) {
      const std::int64_t ly = y - base.origin_y;
      if (ly < 0 || ly >= base.width) continue;
      const double dy = (static_cast<double>(y) + 0.5 - v) * resolution_m_;
      for (std::int64_t x = cu - margin_; x <= cu + margin_; ++x) {
        const std::int64_t lx = x - base.origin_x;
        if (lx < 0 || lx >= base.width) continue;
        const double dx = (static_cast<double>(x) + 0.5 - u) * resolution_m_;
        const double d2 = dx * dx + dy * dy;
        if (d2 > reach2) continue;
        const auto value = static_cast<std::uint8_t>(std::lround(255.0 * std::exp(-d2 * inverse_2s2)));
        std::uint8_t& cell = base.cells[static_cast<std::size_t>(ly * base.width + lx)];
        cell = std::max(cell, value);
      }
    }
  }
  levels_.push_back(std::move(base));

  // Level h from h-1: a window of 2^h is two windows of 2^(h-1), first along x, then along y.
  std::vector<std::uint8_t> rows;
  for (int h = 1; h < config.levels; ++h) {
    const Level& below = levels_.back();
    const std::int64_t step = std::int64_t{1} << (h - 1);
    Level level;
    level.origin_x = below.origin_x - step;
    level.origin_y = below.origin_y - step;
    level.width = below.width + step;
    const std::int64_t w = level.width, bw = below.width;
    const auto get = [&](std::int64_t bx, std::int64_t by) -> std::uint8_t {  // below's cell, 0 outside
      return (bx < 0 || by < 0 || bx >= bw || by >= bw) ? 0 : below.cells[static_cast<std::size_t>(by * bw + bx)];
    };
    rows.assign(static_cast<std::size_t>(w * bw), 0);  // x in the new range, y in below's range
    for (std::int64_t by = 0; by < bw; ++by)
      for (std::int64_t x = 0; x < w; ++x) {
        const std::int64_t bx = x - step;  // new x = below x + step (origin moved by -step)
        rows[static_cast<std::size_t>(by * w + x)] = std::max(get(bx, by), get(bx + step, by));
      }
    level.cells.assign(static_cast<std::size_t>(w * w), 0);
    const auto row = [&](std::int64_t x, std::int64_t by) -> std::uint8_t {
      return (by < 0 || by >= bw) ? 0 : rows[static_cast<std::size_t>(by * w + x)];
    };
    for (std::int64_t y = 0; y < w; ++y)
      for (std::int64_t x = 0; x < w; ++x)
        level.cells[static_cast<std::size_t>(y * w + x)] = std::max(row(x, y - step), row(x, y));
    levels_.push_back(std::move(level));
  }
}

std::size_t TileLikelihoodGrid::memoryBytes() const {
  std::size_t bytes = 0;
  for (const auto& l : levels_) bytes += l.cells.capacity();
  return bytes;
}

void TileLikelihoodGrid::write(BinaryWriter& out) const {
  out.put<std::int32_t>(k_), out.put<std::int32_t>(margin_), out.put(resolution_m_), out.put<std::uint64_t>(band_points_);
  out.put<std::uint32_t>(static_cast<std::uint32_t>(levels_.size()));
  for (const Level& level : levels_) {
    out.put(level.origin_x), out.put(level.origin_y), out.put(level.width);
    out.putVector(level.cells);
  }
}

TileLikelihoodGrid TileLikelihoodGrid::read(BinaryReader& in) {
  TileLikelihoodGrid grid;
  grid.k_ = in.get<std::int32_t>("grid.k");
  grid.margin_ = in.get<std::int32_t>("grid.margin");
  grid.resolution_m_ = in.get<double>("grid.resolution_m");
  grid.band_points_ = in.get<std::uint64_t>("grid.band_points");
  const auto levels = in.get<std::uint32_t>("grid.levels");
  if (grid.k_ < 0 || grid.k_ > 14 || grid.margin_ < 0 || grid.margin_ > (1 << 14) || levels > 24)
    in.fail("grid.k", "or its margin or level count is out of range");
  for (std::uint32_t h = 0; h < levels; ++h) {
    Level level;
    level.origin_x = in.get<std::int64_t>("grid.level.origin_x");
    level.origin_y = in.get<std::int64_t>("grid.level.origin_y");
    level.width = in.get<std::int64_t>("grid.level.width");
    if (level.width < 0 || level.width > (1 << 15)) in.fail("grid.level.width", "is out of range");
    constexpr std::int64_t kMaxCell = std::int64_t{1} << 40;  // no overflow in at()'s subtraction
    if (std::abs(level.origin_x) > kMaxCell || std::abs(level.origin_y) > kMaxCell) in.fail("grid.level.origin_x", "or origin_y is out of range");
    level.cells = in.getVector<std::uint8_t>("grid.level.cells", std::uint64_t{1} << 30);
    if (level.cells.size() != static_cast<std::size_t>(level.width * level.width)) in.fail("grid.level.cells", "do not fill width x width");
    grid.levels_.push_back(std::move(level));
  }
  return grid;
}

}  // namespace rivermap::map_store
