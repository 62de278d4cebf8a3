#include "server/map_update/change_evidence.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace rivermap::map_update {
namespace {

constexpr double kSecondsPerDay = 86400.0;
constexpr std::uint32_t kMinPointsToFree = 3;

std::int64_t utcDay(double stamp_s) { return static_cast<std::int64_t>(std::floor(stamp_s / kSecondsPerDay)); }

/// Calls visit(key) for v and its 26 neighbours until it returns true; whether one did.
template <typename Visit>
bool anyInNeighbourhood(const Eigen::Vector3i& v, Visit&& visit) {
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (visit(packVoxel(v + Eigen::Vector3i(dx, dy, dz)))) return true;
  return false;
}

/// Groups `keys` into 26-connected components (each sorted; components in the order of their smallest key).
std::vector<std::vector<VoxelKey>> connectedGroups(const std::unordered_set<VoxelKey>& keys) {
  std::vector<VoxelKey> ordered(keys.begin(), keys.end());
  std::sort(ordered.begin(), ordered.end());
  std::unordered_set<VoxelKey> seen;
  std::vector<std::vector<VoxelKey>> groups;
  for (const VoxelKey start : ordered) {
    if (!seen.insert(start).second) continue;
    std::vector<VoxelKey> group{start};
    for (std::size_t next = 0; next < group.size(); ++next) {
      anyInNeighbourhood(unpackVoxel(group[next]), [&](VoxelKey neighbour) {
        if (keys.count(neighbour) && seen.insert(neighbour).second) group.push_back(neighbour);
        return false;  // every neighbour
      });
    }
    std::sort(group.begin(), group.end());
    groups.push_back(std::move(group));
  }
  return groups;
}

}  // namespace

const char* toString(ChangeKind kind) { return kind == ChangeKind::kAdded ? "added" : "removed"; }

ChangeEvidence::ChangeEvidence(const ChangeEvidenceConfig& config) : config_(config) {}

void ChangeEvidence::addMapPoints(const std::vector<Eigen::Vector3f>& points_map) {
  Eigen::Vector3i v;
  for (const auto& p : points_map)
    if (voxelOf(p.cast<double>(), config_.voxel_m, v)) map_[packVoxel(v)].add(p);
}

bool ChangeEvidence::nearMap(const Eigen::Vector3i& v) const {
  return anyInNeighbourhood(v, [this](VoxelKey key) { return map_.count(key) > 0; });
}

bool ChangeEvidence::hitNear(const Eigen::Vector3i& v) const {
  return anyInNeighbourhood(v, [this](VoxelKey key) {
    const auto found = scan_.find(key);
    return found != scan_.end() && found->second.hits > 0;
  });
}

std::uint32_t ChangeEvidence::boatIndex(const std::string& boat_id) {
  const auto [it, inserted] = boat_index_.emplace(boat_id, static_cast<std::uint32_t>(boat_names_.size()));
  if (inserted) boat_names_.push_back(boat_id);
  return it->second;
}

double ChangeEvidence::lowestVoteZ(const Eigen::Isometry3d& T_map_sensor, const std::vector<Eigen::Vector3f>& points_sensor) {
  water_z_m_.clear();
  const double sensor_z_m = T_map_sensor.translation().z();
  Eigen::Vector3i v;
  for (const auto& p : points_sensor) {
    const Eigen::Vector3d p_map = T_map_sensor * p.cast<double>();
    const double below_m = sensor_z_m - p_map.z();
    if (below_m < 0.5 || below_m > 6.0 || !voxelOf(p_map, config_.voxel_m, v) || nearMap(v)) continue;
    water_z_m_.push_back(p_map.z());
  }
  if (water_z_m_.size() < config_.min_water_returns) return config_.min_z_m;
  const auto tenth = water_z_m_.begin() + static_cast<std::ptrdiff_t>(water_z_m_.size() / 10);
  std::nth_element(water_z_m_.begin(), tenth, water_z_m_.end());
  return std::max(config_.min_z_m, *tenth + config_.water_clearance_m);
}

ObservationResult ChangeEvidence::observe(const ScanObservation& scan) {
  ObservationResult result;
  static const std::vector<Eigen::Vector3f> kNone;
  const auto& points_sensor = scan.points_sensor ? *scan.points_sensor : kNone;
  const double min_z_m = lowestVoteZ(scan.T_map_sensor, points_sensor);
  collectReturns(scan.T_map_sensor, points_sensor, min_z_m, result);
  if (result.returns == 0) {
    result.reason = "no finite return within " + std::to_string(config_.max_range_m) + " m in the height band";
    return result;
  }
  const double on_map_share = static_cast<double>(result.on_map) / static_cast<double>(result.returns);
  if (on_map_share < config_.min_on_map_share) {
    result.reason = "only " + std::to_string(static_cast<int>(100.0 * on_map_share)) +
                    " % of the returns on the map's surfaces: placed wrongly or not this map";
    return result;
  }
  castRays(scan.T_map_sensor.translation(), min_z_m);
  const std::int64_t day = utcDay(scan.stamp_s);
  if (day > newest_day_) forgetStalePending(newest_day_ = day);
  castVotes(boatIndex(scan.boat_id), day, scan.stamp_s, result);
  keepAddedReturns();
  result.used = true;
  return result;
}

// The scan's returns in the map: all of them for the rays, those in the height band as hits.
void ChangeEvidence::collectReturns(const Eigen::Isometry3d& T_map_sensor, const std::vector<Eigen::Vector3f>& points_sensor,
                                    double min_z_m, ObservationResult& result) {
  scan_.clear();
  returns_m_.clear();
  off_map_returns_.clear();
  Eigen::Vector3i v;
  for (const auto& p : points_sensor) {
    const double range_m = p.cast<double>().norm();
    if (!std::isfinite(range_m) || range_m > config_.max_range_m) continue;
    const Eigen::Vector3d p_map = T_map_sensor * p.cast<double>();
    if (!voxelOf(p_map, config_.voxel_m, v)) continue;
    returns_m_.push_back(p_map);  // every return's ray frees the band it crosses
    if (p_map.z() < min_z_m || p_map.z() > config_.max_z_m) continue;
    ++result.returns;
    const VoxelKey key = packVoxel(v);
    ScanCount& count = scan_[key];
    ++count.hits;
    if (nearMap(v)) {
      ++result.on_map;
      continue;
    }
    off_map_returns_.emplace_back(key, p_map.cast<float>());
    if (!seen_free_ || seen_free_(p_map)) ++count.new_hits;
    else ++result.unmapped;
  }
}

// One vote per voxel the scan hit or crossed: where it disagrees with the map, or the voxel is tracked.
void ChangeEvidence::castVotes(std::uint32_t boat, std::int64_t day, double stamp_s, ObservationResult& result) {
  for (const auto& [key, count] : scan_) {
    const bool map_occupied = map_.count(key) > 0;
    const bool tracked = tracked_.count(key) > 0;
    bool changed = false;
    if (count.hits > 0) {
      // Off the map, returns are new where the survey saw free space there (or where they were new before).
      changed = !map_occupied && (count.new_hits > 0 || tracked) && !nearMap(unpackVoxel(key));
    } else {
      // Seen free, unless a neighbour has returns: a voxel at a surface's edge is mostly air that rays graze.
      changed = map_occupied && !hitNear(unpackVoxel(key));
    }
    if (!changed && !tracked) continue;
    if (changed) ++(map_occupied ? result.voted_removed : result.voted_added);
    tracked_[key].map_occupied = map_occupied;
    vote(key, changed, boat, day, stamp_s);
  }
}

// The returns of tracked added voxels: the geometry a new tile version would take.
void ChangeEvidence::keepAddedReturns() {
  for (const auto& key_and_return : off_map_returns_) {
    const Eigen::Vector3f& p = key_and_return.second;  // a plain reference: C++17 lambdas cannot capture bindings
    const auto found = tracked_.find(key_and_return.first);
    if (found == tracked_.end()) continue;
    found->second.returns.add(p);
    auto& kept = found->second.points_m;
    if (kept.size() >= config_.points_per_voxel) continue;
    const float spacing2 = static_cast<float>(config_.kept_point_spacing_m * config_.kept_point_spacing_m);
    if (std::none_of(kept.begin(), kept.end(), [&](const Eigen::Vector3f& q) { return (q - p).squaredNorm() < spacing2; }))
      kept.push_back(p);
  }
}

// Rays from the sensor to each return's free end: the voxels they pass that the map holds, or that are tracked,
// are counted crossed (the others cannot change a vote).
void ChangeEvidence::castRays(const Eigen::Vector3d& origin_m, double min_z_m) {
  const std::size_t stride = std::max<std::size_t>(1, (returns_m_.size() + config_.max_rays - 1) / std::max<std::size_t>(1, config_.max_rays));
  for (std::size_t i = 0; i < returns_m_.size(); i += stride) {
    const Eigen::Vector3d ray = returns_m_[i] - origin_m;
    const double range_m = ray.norm();
    const double free_m = range_m - std::max(config_.free_end_margin_m, config_.free_end_margin_per_m * range_m);
    if (free_m <= 0.0) continue;
    const Eigen::Vector3d direction = ray / range_m;
    forEachVoxelBefore(origin_m, origin_m + direction * free_m, config_.voxel_m, [&](const Eigen::Vector3i& voxel) {
      const double z_m = (voxel.z() + 0.5) * config_.voxel_m;
      if (z_m < min_z_m || z_m > config_.max_z_m) return;
      const VoxelKey key = packVoxel(voxel);
      if (passesSurface(key, origin_m, direction, free_m)) ++scan_[key].crossings;
    });
  }
}

bool ChangeEvidence::passesSurface(VoxelKey key, const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction,
                                   double free_m) {
  if (const auto in_map = map_.find(key); in_map != map_.end())
    return passes(in_map->second, unpackVoxel(key), origin_m, direction, free_m);
  if (const auto tracked = tracked_.find(key); tracked != tracked_.end() && tracked->second.returns.count)
    return passes(tracked->second.returns, unpackVoxel(key), origin_m, direction, free_m);
  return false;  // neither the map's nor tracked: a crossing cannot change a vote
}

bool ChangeEvidence::passes(Surface& surface, const Eigen::Vector3i& voxel, const Eigen::Vector3d& origin_m,
                            const Eigen::Vector3d& direction, double free_m) const {
  if (!surface.fitted) surface.fit(config_.min_planarity);
  if (surface.count < kMinPointsToFree) return false;  // a point or two: where the surface is cannot be told
  if (!surface.planar) return (surface.centroid_m - origin_m).cross(direction).norm() <= config_.crossing_radius_m;
  const double along_normal = surface.normal.dot(direction);
  if (std::abs(along_normal) < 1e-6) return false;  // parallel to the surface: it never passes through it
  const double t_m = surface.normal.dot(surface.centroid_m - origin_m) / along_normal;
  const Eigen::Vector3d through_m = origin_m + t_m * direction;
  const Eigen::Vector3d lower_m = voxel.cast<double>() * config_.voxel_m;
  return t_m > 0.0 && t_m <= free_m && (through_m.array() >= lower_m.array()).all() && (through_m.array() < lower_m.array() + config_.voxel_m).all();
}

void ChangeEvidence::Surface::add(const Eigen::Vector3f& p) {
  const Eigen::Vector3d q = p.cast<double>();
  sum_m += q;
  sum_outer_m2 += q * q.transpose();
  ++count;
  fitted = false;
}

void ChangeEvidence::Surface::fit(double min_planarity) {
  fitted = true;
  centroid_m = sum_m / count;
  planar = false;
  if (count < 3) return;
  const Eigen::Matrix3d scatter = sum_outer_m2 / count - centroid_m * centroid_m.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  const Eigen::Vector3d values = eigen.eigenvalues();  // ascending
  planar = values(1) > 0.0 && 1.0 - values(0) / values(1) >= min_planarity;
  normal = eigen.eigenvectors().col(0);
}

void ChangeEvidence::vote(VoxelKey key, bool changed, std::uint32_t boat, std::int64_t day, double stamp_s) {
  auto& votes = tracked_[key].votes;
  auto it = std::find_if(votes.begin(), votes.end(), [&](const DayVote& v) { return v.boat == boat && v.day == day; });
  if (it == votes.end()) {
    if (votes.size() >= config_.max_votes_per_voxel) {
      const auto oldest = std::min_element(votes.begin(), votes.end(), [](const DayVote& a, const DayVote& b) { return a.day < b.day; });
      votes.erase(oldest);
    }
    votes.push_back({boat, day, 0, 0, stamp_s, stamp_s});
    it = votes.end() - 1;
  }
  if (!changed) {
    ++it->same;
    return;
  }
  if (it->changed == 0) it->first_changed_s = stamp_s;
  ++it->changed;
  it->first_changed_s = std::min(it->first_changed_s, stamp_s);
  it->last_changed_s = std::max(it->last_changed_s, stamp_s);
}

void ChangeEvidence::forgetStalePending(std::int64_t today) {
  for (auto it = tracked_.begin(); it != tracked_.end();) {
    std::int64_t last_changed_day = INT64_MIN;
    for (const auto& v : it->second.votes)
      if (v.changed > v.same) last_changed_day = std::max(last_changed_day, v.day);
    const bool stale = last_changed_day < today - config_.pending_expiry_days;
    it = stale && !verdictOf(it->second).persistent ? tracked_.erase(it) : std::next(it);
  }
}

// A (boat, day) votes for the change when most of its scans saw it.
ChangeEvidence::VoxelVerdict ChangeEvidence::verdictOf(const Tracked& tracked) const {
  if (tracked.votes.empty()) return {};
  std::set<std::uint32_t> boats;
  std::set<std::int64_t> days;
  std::int64_t latest_day = tracked.votes.front().day;
  for (const auto& v : tracked.votes) latest_day = std::max(latest_day, v.day);
  std::size_t agree = 0, latest = 0, latest_agree = 0;
  for (const auto& v : tracked.votes) {
    const bool saw_change = v.changed > v.same;
    agree += saw_change;
    if (saw_change) boats.insert(v.boat), days.insert(v.day);
    if (v.day == latest_day) ++latest, latest_agree += saw_change;
  }
  VoxelVerdict verdict;
  verdict.changed = agree > 0 && latest_agree > 0;
  const double share = static_cast<double>(agree) / static_cast<double>(tracked.votes.size());
  const double latest_share = static_cast<double>(latest_agree) / static_cast<double>(latest);
  verdict.persistent = boats.size() >= config_.min_boats && days.size() >= config_.min_days &&
                       share >= config_.min_agreement && latest_share >= config_.min_agreement;
  return verdict;
}

std::vector<MapChange> ChangeEvidence::changes() const {
  // Four classes of voxels: added or removed, persistent or pending; each class's connected groups.
  std::map<std::pair<bool, bool>, std::unordered_set<VoxelKey>> classes;  // (pending, removed)
  for (const auto& [key, tracked] : tracked_) {
    if (tracked.votes.empty()) continue;
    const VoxelVerdict verdict = verdictOf(tracked);
    if (verdict.changed) classes[{!verdict.persistent, tracked.map_occupied}].insert(key);
  }
  std::vector<MapChange> out;
  for (const auto& [which, keys] : classes)
    for (auto& group : connectedGroups(keys)) {
      if (group.size() < config_.min_change_voxels) continue;
      MapChange change;
      change.kind = which.second ? ChangeKind::kRemoved : ChangeKind::kAdded;
      change.persistent = !which.first;
      std::set<std::string> boats;
      std::set<std::int64_t> days;
      change.provenance.first_seen_s = INFINITY;
      change.provenance.last_seen_s = -INFINITY;
      change.min_m = Eigen::Vector3d::Constant(INFINITY);
      change.max_m = Eigen::Vector3d::Constant(-INFINITY);
      for (const VoxelKey key : group) {
        const Tracked& tracked = tracked_.at(key);
        for (const auto& v : tracked.votes) {
          change.provenance.voxel_votes_changed += v.changed;
          change.provenance.voxel_votes_same += v.same;
          if (v.changed <= v.same) continue;
          boats.insert(boat_names_[v.boat]);
          days.insert(v.day);
          change.provenance.first_seen_s = std::min(change.provenance.first_seen_s, v.first_changed_s);
          change.provenance.last_seen_s = std::max(change.provenance.last_seen_s, v.last_changed_s);
        }
        const Eigen::Vector3d corner = unpackVoxel(key).cast<double>() * config_.voxel_m;
        change.min_m = change.min_m.cwiseMin(corner);
        change.max_m = change.max_m.cwiseMax(corner + Eigen::Vector3d::Constant(config_.voxel_m));
        if (change.kind == ChangeKind::kAdded)
          change.points_m.insert(change.points_m.end(), tracked.points_m.begin(), tracked.points_m.end());
      }
      change.provenance.boats.assign(boats.begin(), boats.end());
      change.provenance.days.assign(days.begin(), days.end());
      change.voxels = std::move(group);
      out.push_back(std::move(change));
    }
  std::stable_sort(out.begin(), out.end(), [](const MapChange& a, const MapChange& b) { return a.persistent > b.persistent; });
  return out;
}

void ChangeEvidence::applied(const MapChange& change) {
  for (const VoxelKey key : change.voxels) {
    const auto tracked = tracked_.find(key);
    if (change.kind == ChangeKind::kAdded && tracked != tracked_.end() && tracked->second.returns.count)
      map_[key] = tracked->second.returns;
    if (change.kind == ChangeKind::kRemoved) map_.erase(key);
    if (tracked != tracked_.end()) tracked_.erase(tracked);
  }
}

}  // namespace rivermap::map_update
