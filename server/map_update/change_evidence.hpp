#pragma once
// Evidence that the river has changed since its map was built, voxel by voxel, from the fleet's verified scans
// (docs/service.md, "Map updates"). Each scan, placed in the map by the server's verified answer, votes once
// per voxel within the height limits: occupied where it has returns, free where its rays pass through the
// surface the map has in the voxel before their ends and no return lies in the voxel or next to it (a voxel at
// a surface's edge is mostly air that rays graze). A vote that disagrees with the map (returns where the map
// has nothing near and its survey saw free space, rays through what the map holds) starts tracking the voxel;
// from then on each of its votes is counted, per boat and UTC day, agreeing or not.
//
// A voxel has changed persistently once min_boats boats on min_days days saw the change, at least
// min_agreement of all (boat, day) votes and of the latest day's saw it. So one boat's pass never changes the
// map, a boat moored for one day stays pending however many boats pass it, and a change that is undone (the
// boat comes back) is dropped by the votes that follow. Connected changed voxels form one change. Pending
// evidence that no scan renews for pending_expiry_days is forgotten (the edges of a change undone, which the
// later scans happen not to see).
#include <Eigen/Geometry>
#include <climits>
#include <cmath>
#include <functional>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "server/map_update/voxel_key.hpp"

namespace rivermap::map_update {

struct ChangeEvidenceConfig {
  double voxel_m = 0.5;
  double max_range_m = 60.0;          ///< returns farther away neither vote nor cast rays
  // Votes only within [min_z_m, max_z_m] (map z) and at least water_clearance_m above the scan's water: the
  // water's returns, whose height changes with the tide, would look like new surfaces. The water is the 10th
  // percentile of the scan's returns off the map surfaces 0.5-6 m below the sensor, when there are at least
  // min_water_returns of them; else min_z_m alone bounds it (the server: the map's water plus the clearance).
  double min_z_m = -INFINITY, max_z_m = INFINITY;
  double water_clearance_m = 0.3;
  std::size_t min_water_returns = 20;
  // A ray marks nothing free within max(free_end_margin_m, free_end_margin_per_m * range) of its return: at
  // grazing incidence it runs inside the surface's own voxels for a while before it ends (as the map builder's).
  double free_end_margin_m = 0.75;
  double free_end_margin_per_m = 0.075;
  // A ray frees a voxel only where it passes through the voxel's surface (the plane of its points), inside the
  // voxel: a voxel holding a roof's top or a wall's face is mostly air, which rays above the roof or along the
  // wall cross without passing the surface. Points that are no plane (an edge, a bush): the ray must pass within
  // crossing_radius_m of their centroid.
  double crossing_radius_m = 0.15;
  double min_planarity = 0.7;  ///< 1 - smallest / middle eigenvalue of the points' scatter: a plane at or above this
  std::size_t max_rays = 2000;        ///< returns that cast their ray, evenly spread (all returns vote occupied)
  std::size_t min_boats = 3;
  std::size_t min_days = 2;
  double min_agreement = 0.8;         ///< share of (boat, day) votes that saw the change, overall and on the latest day
  std::size_t min_change_voxels = 4;  ///< fewer connected changed voxels are noise, not a change
  double min_on_map_share = 0.6;      ///< a scan with fewer of its returns on the map's surfaces is misplaced: ignored
  // Returns kept per added voxel, at least kept_point_spacing_m apart: the points the new tile version gets
  // (25: a 0.5 m voxel's face at the map's 0.1 m voxels).
  std::size_t points_per_voxel = 25;
  double kept_point_spacing_m = 0.1;
  std::size_t max_votes_per_voxel = 256;  ///< more (boat, day) votes: the oldest day's are forgotten
  int pending_expiry_days = 7;  ///< a voxel not persistent and seen changed on none of the last this many days is forgotten
};

/// One verified scan: the points as uploaded (sensor frame) and the pose the server answered with.
struct ScanObservation {
  std::string boat_id;
  double stamp_s = 0.0;  ///< UTC; its day is the day the scan votes for
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
  const std::vector<Eigen::Vector3f>* points_sensor = nullptr;
};

struct ObservationResult {
  bool used = false;
  std::string reason;            ///< why a scan was not used
  std::size_t returns = 0;       ///< finite, within range and the height band
  std::size_t on_map = 0;        ///< of them on (or next to) the map's surfaces
  std::size_t voted_added = 0;   ///< voxels this scan saw occupied where the map has nothing
  std::size_t voted_removed = 0; ///< voxels the map holds that this scan saw free
  std::size_t unmapped = 0;      ///< returns off the map where its survey saw nothing: no vote
};

enum class ChangeKind { kAdded, kRemoved };
const char* toString(ChangeKind kind);

/// Who saw a change, when, and how much.
struct ChangeProvenance {
  std::vector<std::string> boats;  ///< that saw it (sorted)
  std::vector<std::int64_t> days;  ///< UTC days (since 1970-01-01) on which a boat saw it (sorted)
  std::size_t voxel_votes_changed = 0;  ///< scan votes of its voxels that saw the change
  std::size_t voxel_votes_same = 0;     ///< scan votes of its voxels that saw the map as it is
  double first_seen_s = 0.0, last_seen_s = 0.0;  ///< UTC of the first and last scan that saw it
};

/// Connected changed voxels of one kind.
struct MapChange {
  ChangeKind kind = ChangeKind::kAdded;
  bool persistent = false;  ///< false: pending (not yet enough boats, days or agreement)
  std::vector<VoxelKey> voxels;  ///< sorted
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero(), max_m = Eigen::Vector3d::Zero();  ///< the voxels' box
  ChangeProvenance provenance;
  std::vector<Eigen::Vector3f> points_m;  ///< added: the returns kept in its voxels (map frame)
};

class ChangeEvidence {
 public:
  explicit ChangeEvidence(const ChangeEvidenceConfig& config = {});

  const ChangeEvidenceConfig& config() const { return config_; }
  /// The map's surfaces (map frame): every tile's points, once, before the scans that see them.
  void addMapPoints(const std::vector<Eigen::Vector3f>& points_map);
  /// Where the map's survey saw free space (map_free_space). With it, a return off the map's surfaces votes
  /// "added" only where the survey saw free space (else it is unmapped, not new); without, everywhere.
  void setSeenFree(std::function<bool(const Eigen::Vector3d& p_map)> seen_free) { seen_free_ = std::move(seen_free); }
  /// One scan's votes.
  ObservationResult observe(const ScanObservation& scan);
  /// Persistent changes first, then pending ones; each in the order of their first voxel.
  std::vector<MapChange> changes() const;
  /// The map now holds `change` (a new tile version): its voxels become the map's, their evidence is spent.
  void applied(const MapChange& change);

  std::size_t trackedVoxels() const { return tracked_.size(); }
  std::size_t mapVoxels() const { return map_.size(); }

 private:
  friend struct ChangeEvidenceFile;  // reads and writes the votes
  struct DayVote {
    std::uint32_t boat = 0;
    std::int64_t day = 0;
    std::uint32_t changed = 0, same = 0;  ///< scans
    double first_changed_s = 0.0, last_changed_s = 0.0;
  };
  struct Surface {  ///< the points in a voxel: their moments, and the plane fitted to them when asked
    Eigen::Vector3d sum_m = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sum_outer_m2 = Eigen::Matrix3d::Zero();
    std::uint32_t count = 0;
    bool fitted = false, planar = false;
    Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();
    void add(const Eigen::Vector3f& p);
    void fit(double min_planarity);
  };
  struct Tracked {
    bool map_occupied = false;  ///< removed candidate (else added)
    std::vector<DayVote> votes;
    std::vector<Eigen::Vector3f> points_m;  ///< added: the first returns
    Surface returns;                         ///< added: all returns
  };
  struct ScanCount {
    std::uint32_t hits = 0, crossings = 0;
    std::uint32_t new_hits = 0;  ///< returns off the map where its survey saw free space
  };
  struct VoxelVerdict {
    bool changed = false, persistent = false;
  };

  bool nearMap(const Eigen::Vector3i& v) const;
  /// The lowest map z this scan votes at (its water plus the clearance, or min_z_m).
  double lowestVoteZ(const Eigen::Isometry3d& T_map_sensor, const std::vector<Eigen::Vector3f>& points_sensor);
  bool hitNear(const Eigen::Vector3i& v) const;  ///< this scan has returns in v or a neighbour
  /// Whether the ray from origin along unit `direction`, within free_m of it, passes through the voxel's surface.
  bool passesSurface(VoxelKey key, const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double free_m);
  bool passes(Surface& surface, const Eigen::Vector3i& voxel, const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction,
              double free_m) const;
  void collectReturns(const Eigen::Isometry3d& T_map_sensor, const std::vector<Eigen::Vector3f>& points_sensor, double min_z_m,
                      ObservationResult& result);
  void castRays(const Eigen::Vector3d& origin_m, double min_z_m);
  void castVotes(std::uint32_t boat, std::int64_t day, double stamp_s, ObservationResult& result);
  void keepAddedReturns();
  void vote(VoxelKey key, bool changed, std::uint32_t boat, std::int64_t day, double stamp_s);
  VoxelVerdict verdictOf(const Tracked& tracked) const;
  std::uint32_t boatIndex(const std::string& boat_id);
  void forgetStalePending(std::int64_t today);

  ChangeEvidenceConfig config_;
  std::unordered_map<VoxelKey, Surface> map_;
  std::unordered_map<VoxelKey, Tracked> tracked_;
  std::vector<std::string> boat_names_;
  std::unordered_map<std::string, std::uint32_t> boat_index_;
  std::function<bool(const Eigen::Vector3d&)> seen_free_;
  std::int64_t newest_day_ = INT64_MIN;  ///< of the scans used
  // Per-scan scratch, kept between scans so that a scan allocates nothing once they have grown.
  std::unordered_map<VoxelKey, ScanCount> scan_;
  std::vector<Eigen::Vector3d> returns_m_;
  std::vector<double> water_z_m_;
  std::vector<std::pair<VoxelKey, Eigen::Vector3f>> off_map_returns_;
};

}  // namespace rivermap::map_update
