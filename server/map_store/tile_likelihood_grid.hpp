#pragma once
// The coarse-search structure of one map tile: a 2D likelihood grid of the tile's height-band points
// (255 exp(-d^2 / 2 sigma^2), d the distance to the nearest band point) and, for branch and bound, its
// max-grids: level h holds, for every window start c, the maximum over the 2^h x 2^h cells from c.
//
// Cells are global: the tile of size S is divided into 2^k cells per side (k chosen so that S / 2^k is
// nearest the wanted resolution), cell c spans [c, c+1) * S / 2^k from the map origin, so tile (ix, iy)
// owns cells [ix 2^k, (ix+1) 2^k). A tile's likelihood reaches `margin` cells into its neighbours, and a
// level-h window may straddle a border: the map's value is the maximum over the tiles that reach the cell
// or window (exp(-min d^2) = max exp(-d^2)), which TileSet takes. Each level of a tile therefore covers
// window starts [own_begin - margin - 2^h + 1, own_end + margin) and clips windows to its own data.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rivermap::map_store {

class BinaryWriter;
class BinaryReader;

struct LikelihoodGridConfig {
  double resolution_m = 0.2;  ///< wanted cell size; the actual one divides the tile into 2^k cells
  double sigma_m = 0.25;      ///< spread of the likelihood around each point
  int levels = 8;             ///< max-grid levels 0..levels-1 (level h: windows of 2^h cells)
};

class TileLikelihoodGrid {
 public:
  TileLikelihoodGrid() = default;
  /// `points_map`: the tile's points; only those with band_min_z <= z <= band_max_z enter the grid.
  TileLikelihoodGrid(const std::vector<Eigen::Vector3f>& points_map, std::int32_t tile_ix, std::int32_t tile_iy,
                     double tile_size_m, double band_min_z_m, double band_max_z_m, const LikelihoodGridConfig& config);

  /// Value (0..255) of the level-`level` window starting at global cell (cx, cy), clipped to this tile's data.
  std::uint8_t at(int level, std::int64_t cx, std::int64_t cy) const {
    const Level& l = levels_[static_cast<std::size_t>(level)];
    const std::int64_t x = cx - l.origin_x, y = cy - l.origin_y;
    if (x < 0 || y < 0 || x >= l.width || y >= l.width) return 0;
    return l.cells[static_cast<std::size_t>(y * l.width + x)];
  }

  /// The grid as stored with a tile (tile_search_file), and back; read() checks every level's size and
  /// throws InputError naming the field.
  void write(BinaryWriter& out) const;
  static TileLikelihoodGrid read(BinaryReader& in);

  int levels() const { return static_cast<int>(levels_.size()); }
  int cellsPerTileLog2() const { return k_; }
  double resolution_m() const { return resolution_m_; }
  int marginCells() const { return margin_; }
  std::size_t bandPoints() const { return band_points_; }
  std::size_t memoryBytes() const;

 private:
  struct Level {
    std::int64_t origin_x = 0, origin_y = 0, width = 0;  ///< global cell of cells[0]; square
    std::vector<std::uint8_t> cells;                     ///< row-major, y outer
  };
  int k_ = 0, margin_ = 0;
  double resolution_m_ = 0.0;
  std::size_t band_points_ = 0;
  std::vector<Level> levels_;
};

/// k such that tile_size_m / 2^k is nearest `resolution_m` (at least 1, at most 14).
int tileGridLog2(double tile_size_m, double resolution_m);

}  // namespace rivermap::map_store
