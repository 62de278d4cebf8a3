#include "server/mapping/occupancy_tiles.hpp"

#include <fcntl.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "shared/core/input_error.hpp"

namespace rivermap::mapping {

namespace {

constexpr int kBits = 21;  // per axis in a packed voxel: +-2^20 voxels (+-210 km at 0.2 m)
constexpr std::int64_t kOffset = std::int64_t{1} << (kBits - 1);
constexpr std::uint64_t kAxisMask = (std::uint64_t{1} << kBits) - 1;
constexpr std::int64_t kKeyCentre = 32768;  // OctoMap's key of the cell whose lower corner is the tree origin

struct Voxel {
  std::int64_t x = 0, y = 0, z = 0;
  bool operator==(const Voxel& o) const { return x == o.x && y == o.y && z == o.z; }
};

std::uint64_t pack(const Voxel& v) {
  return (static_cast<std::uint64_t>(v.x + kOffset) & kAxisMask) |
         ((static_cast<std::uint64_t>(v.y + kOffset) & kAxisMask) << kBits) |
         ((static_cast<std::uint64_t>(v.z + kOffset) & kAxisMask) << (2 * kBits));
}

std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  return x ^ (x >> 33);
}

std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

/// The voxels one sweep touches, as bits over the sweep's bounding box (a few 100 kB, so it stays in cache;
/// a hash set of the same voxels was the build's bottleneck). Marks are cleared word by word after the sweep.
class SweepMarks {
 public:
  void reset(const Voxel& low, const Voxel& high) {
    for (const auto word : touched_) bits_[word] = 0;
    touched_.clear();
    items_.clear();
    low_ = low;
    nx_ = high.x - low.x + 1, ny_ = high.y - low.y + 1;
    const auto cells = static_cast<std::size_t>(nx_ * ny_ * (high.z - low.z + 1));
    if (bits_.size() < cells / 64 + 1) bits_.assign(cells / 64 + 1, 0);
  }
  /// True when v was not marked yet in this sweep. v must lie in the box given to reset().
  bool mark(const Voxel& v) {
    const auto cell = static_cast<std::size_t>(((v.z - low_.z) * ny_ + (v.y - low_.y)) * nx_ + (v.x - low_.x));
    std::uint64_t& word = bits_[cell >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (cell & 63);
    if (word & bit) return false;
    if (word == 0) touched_.push_back(cell >> 6);
    word |= bit;
    items_.push_back(v);
    return true;
  }
  bool marked(const Voxel& v) const {
    const auto cell = static_cast<std::size_t>(((v.z - low_.z) * ny_ + (v.y - low_.y)) * nx_ + (v.x - low_.x));
    return (bits_[cell >> 6] >> (cell & 63)) & 1u;
  }
  const std::vector<Voxel>& items() const { return items_; }  ///< in marking order (deterministic)

 private:
  Voxel low_;
  std::int64_t nx_ = 0, ny_ = 0;
  std::vector<std::uint64_t> bits_;
  std::vector<std::size_t> touched_;
  std::vector<Voxel> items_;
};

/// Packed voxel -> its OctoMap leaf. Insertion is lazy and nothing is pruned until the trees are written, so a
/// leaf once made stays where it is: repeated updates of a voxel (most of them) skip the two descents from the
/// root that OcTree::updateNode makes (search, then update).
class NodeCache {
 public:
  NodeCache() : keys_(1 << 16, kEmpty), nodes_(1 << 16, nullptr) {}
  octomap::OcTreeNode* find(std::uint64_t key) const {
    const std::size_t slot = slotOf(key);
    return keys_[slot] == key ? nodes_[slot] : nullptr;
  }
  void insert(std::uint64_t key, octomap::OcTreeNode* node) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    const std::size_t slot = slotOf(key);
    if (keys_[slot] != key) ++size_;
    keys_[slot] = key;
    nodes_[slot] = node;
  }
  void clear() {
    keys_.assign(keys_.size(), kEmpty);
    size_ = 0;
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::size_t slotOf(std::uint64_t key) const {
    const std::size_t mask = keys_.size() - 1;
    std::size_t slot = mix(key) & mask;
    while (keys_[slot] != kEmpty && keys_[slot] != key) slot = (slot + 1) & mask;
    return slot;
  }
  void grow() {
    std::vector<std::uint64_t> keys(2 * keys_.size(), kEmpty);
    std::vector<octomap::OcTreeNode*> nodes(keys.size(), nullptr);
    keys.swap(keys_), nodes.swap(nodes_);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] == kEmpty) continue;
      const std::size_t slot = slotOf(keys[i]);
      keys_[slot] = keys[i];
      nodes_[slot] = nodes[i];
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<octomap::OcTreeNode*> nodes_;
  std::size_t size_ = 0;
};

/// OctoMap's Debian build prints a debug line for every tree it writes; this keeps stderr for our progress.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 2), ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) ::dup2(saved_, 2), ::close(saved_);
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

std::uint64_t tileKey(map::TileId t) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(t.ix)) << 32) | static_cast<std::uint32_t>(t.iy);
}

}  // namespace

struct OccupancyTiles::Impl {
  double resolution_m, inverse_resolution, free_margin_m, free_margin_per_m;
  std::int64_t voxels_per_tile;
  std::unordered_map<std::uint64_t, std::unique_ptr<octomap::OcTree>> trees;
  SweepMarks hit, crossed;
  NodeCache nodes;
  octomap::OcTree rules{0.1};  ///< only for its (default) hit / miss / clamping parameters, shared by every tree
  bool written = false;        ///< a tree was written (pruned): the node cache is no longer valid

  Voxel voxelOf(const Eigen::Vector3d& p) const {
    const auto index = [&](double v) {
      const double i = std::floor(v * inverse_resolution);
      if (!(std::abs(i) < static_cast<double>(kOffset)))
        throw InputError("occupancy: point at " + std::to_string(v) + " m is beyond the +-2^20 voxels of the grid");
      return static_cast<std::int64_t>(i);
    };
    return {index(p.x()), index(p.y()), index(p.z())};
  }
  map::TileId tileOf(const Voxel& v) const {
    return {static_cast<std::int32_t>(floorDiv(v.x, voxels_per_tile)), static_cast<std::int32_t>(floorDiv(v.y, voxels_per_tile))};
  }
  /// The tile's tree and the voxel's key in it; nullopt when z leaves the 16-bit key range (+-6.5 km at 0.2 m).
  std::optional<octomap::OcTreeKey> keyOf(const Voxel& v, map::TileId tile) const {
    const std::int64_t kx = v.x - static_cast<std::int64_t>(tile.ix) * voxels_per_tile + kKeyCentre;
    const std::int64_t ky = v.y - static_cast<std::int64_t>(tile.iy) * voxels_per_tile + kKeyCentre;
    const std::int64_t kz = v.z + kKeyCentre;
    if (kz < 0 || kz > 65535) return std::nullopt;
    return octomap::OcTreeKey(static_cast<octomap::key_type>(kx), static_cast<octomap::key_type>(ky),
                              static_cast<octomap::key_type>(kz));
  }
  void update(const Voxel& v, bool occupied) {
    const std::uint64_t packed = pack(v);
    if (octomap::OcTreeNode* node = nodes.find(packed)) {
      occupied ? rules.integrateHit(node) : rules.integrateMiss(node);
      return;
    }
    const map::TileId tile = tileOf(v);
    const auto key = keyOf(v, tile);
    if (!key) return;
    nodes.insert(packed, this->tree(tile).updateNode(*key, occupied, true));
  }
  /// The box of every voxel a ray can enter: that of the origins and endpoints.
  void resetMarks(const std::vector<Eigen::Vector3d>& origins, const std::vector<Eigen::Vector3d>& endpoints) {
    Voxel low = voxelOf(endpoints.front()), high = low;
    const auto extend = [&](const Eigen::Vector3d& p) {
      const Voxel v = voxelOf(p);
      low = {std::min(low.x, v.x), std::min(low.y, v.y), std::min(low.z, v.z)};
      high = {std::max(high.x, v.x), std::max(high.y, v.y), std::max(high.z, v.z)};
    };
    for (const auto& p : endpoints) extend(p);
    for (const auto& p : origins) extend(p);
    hit.reset(low, high);
    crossed.reset(low, high);
  }
  octomap::OcTree& tree(map::TileId tile) {
    auto& slot = trees[tileKey(tile)];
    if (!slot) slot = std::make_unique<octomap::OcTree>(resolution_m);
    return *slot;
  }

  /// Amanatides & Woo voxel traversal from o to e, adding every voxel entered before the end voxel and before
  /// free_len_m along the ray to `crossed`.
  void castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& e, const Voxel& end) {
    const Eigen::Vector3d d = e - o;
    const double length = d.norm();
    const double free_length = length - std::max(free_margin_m, free_margin_per_m * length);
    if (free_length <= 0.0) return;
    const Eigen::Vector3d u = d / length;
    Voxel v = voxelOf(o);
    std::int64_t step[3];
    double t_max[3], t_delta[3];
    const std::int64_t index[3] = {v.x, v.y, v.z};
    for (int a = 0; a < 3; ++a) {
      step[a] = u[a] > 0 ? 1 : (u[a] < 0 ? -1 : 0);
      if (step[a] == 0) {
        t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
        continue;
      }
      const double boundary = static_cast<double>(index[a] + (step[a] > 0 ? 1 : 0)) * resolution_m;
      t_max[a] = (boundary - o[a]) / u[a];
      t_delta[a] = resolution_m / std::abs(u[a]);
    }
    double t_entry = 0.0;
    // Bounded by the voxels a segment of this length can enter, against rounding at exact boundaries.
    for (std::int64_t steps = 3 * static_cast<std::int64_t>(length * inverse_resolution) + 3;
         steps > 0 && t_entry < free_length && !(v == end); --steps) {
      crossed.mark(v);
      const int a = t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
      t_entry = t_max[a];
      t_max[a] += t_delta[a];
      (a == 0 ? v.x : a == 1 ? v.y : v.z) += step[a];
    }
  }
};

OccupancyTiles::OccupancyTiles(double resolution_m, double tile_size_m, double free_margin_m, double free_margin_per_m)
    : impl_(std::make_unique<Impl>()) {
  impl_->resolution_m = resolution_m;
  impl_->inverse_resolution = 1.0 / resolution_m;
  impl_->free_margin_m = free_margin_m;
  impl_->free_margin_per_m = free_margin_per_m;
  impl_->voxels_per_tile = std::llround(tile_size_m / resolution_m);
}

OccupancyTiles::~OccupancyTiles() = default;

void OccupancyTiles::insertSweep(const std::vector<Eigen::Vector3d>& origins, const std::vector<Eigen::Vector3d>& endpoints) {
  Impl& s = *impl_;
  if (s.written) throw std::logic_error("OccupancyTiles: insertSweep after binaryTile");
  if (endpoints.empty()) return;
  s.resetMarks(origins, endpoints);
  for (std::size_t i = 0; i < endpoints.size(); ++i) {
    const Voxel end = s.voxelOf(endpoints[i]);
    if (!s.hit.mark(end)) continue;  // one ray per endpoint voxel, as OctoMap's discretized insertion
    s.castRay(origins[i], endpoints[i], end);
    ++stats_.rays;
  }
  for (const Voxel& v : s.crossed.items()) {
    if (s.hit.marked(v)) continue;
    s.update(v, false);
    ++stats_.miss_updates;
  }
  for (const Voxel& v : s.hit.items()) {
    s.update(v, true);
    ++stats_.hit_updates;
  }
  ++stats_.sweeps;
}

void OccupancyTiles::insertHits(const std::vector<Eigen::Vector3d>& endpoints) {
  Impl& s = *impl_;
  if (s.written) throw std::logic_error("OccupancyTiles: insertHits after binaryTile");
  if (endpoints.empty()) return;
  s.resetMarks({}, endpoints);
  for (const auto& p : endpoints) {
    const Voxel v = s.voxelOf(p);
    if (!s.hit.mark(v)) continue;
    s.update(v, true);
    ++stats_.hit_updates;
  }
}

void OccupancyTiles::finish() {
  stats_.trees = impl_->trees.size();
  stats_.leaves = stats_.memory_bytes = 0;
  for (auto& [key, tree] : impl_->trees) {
    tree->updateInnerOccupancy();
    stats_.leaves += tree->getNumLeafNodes();
    stats_.memory_bytes += tree->memoryUsage();
  }
}

std::optional<double> OccupancyTiles::occupancy(const Eigen::Vector3d& p_map) const {
  const Impl& s = *impl_;
  if (s.written) throw std::logic_error("OccupancyTiles: occupancy() after binaryTile");
  const octomap::OcTreeNode* node = s.nodes.find(pack(s.voxelOf(p_map)));
  if (!node) return std::nullopt;
  return node->getOccupancy();
}

bool OccupancyTiles::seenFree(const Eigen::Vector3d& p_map, double free_probability) const {
  const auto own = occupancy(p_map);
  if (!own || *own >= free_probability) return false;
  const Impl& s = *impl_;
  const Voxel low = s.voxelOf(p_map - Eigen::Vector3d::Constant(0.5 * s.resolution_m));
  for (std::int64_t dz = 0; dz <= 1; ++dz)
    for (std::int64_t dy = 0; dy <= 1; ++dy)
      for (std::int64_t dx = 0; dx <= 1; ++dx) {
        const octomap::OcTreeNode* node = s.nodes.find(pack({low.x + dx, low.y + dy, low.z + dz}));
        if (node && node->getOccupancy() >= 0.5) return false;
      }
  return true;
}

std::string OccupancyTiles::binaryTile(map::TileId tile) {
  impl_->written = true;
  impl_->nodes.clear();
  const QuietStderr quiet;
  std::ostringstream out;
  const auto it = impl_->trees.find(tileKey(tile));
  if (it == impl_->trees.end()) {
    octomap::OcTree empty(impl_->resolution_m);
    empty.writeBinary(out);
  } else {
    it->second->writeBinary(out);
  }
  return out.str();
}

}  // namespace rivermap::mapping
