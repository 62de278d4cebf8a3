#pragma once
// Loads the tiles a boat is about to need before its uploads ask for them (docs/service.md, "Prefetch"):
// each upload's prior (the boat's own estimate) and the one before give its velocity; the tiles within
// the scan's reach of the track ahead (lookahead_s at that velocity, along its course: the channel the
// boat is in) are loaded by a background thread, so that a request finds them in memory. The latest
// track of each boat replaces its earlier one; a failed load is left to the request path to report.
#include <Eigen/Core>
#include <condition_variable>
#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "server/map_store/tile_store.hpp"

namespace rivermap::service {

struct TilePrefetchConfig {
  double lookahead_s = 30.0;  ///< how far ahead along the course (0: prefetch off)
  double max_ahead_m = 250.0; ///< at most this far, whatever the speed
  double reach_m = 80.0;      ///< tiles within this of the track (the LiDAR's range: what a scan can meet)
  double max_gap_s = 20.0;    ///< two priors further apart in time give no velocity
};

struct TilePrefetchStats {
  std::size_t tracks = 0;      ///< tracks the thread has walked
  std::size_t tiles_asked = 0; ///< tiles along them (loaded or already in memory)
};

class TilePrefetcher {
 public:
  TilePrefetcher(map_store::TileStore& store, TilePrefetchConfig config);
  ~TilePrefetcher();
  TilePrefetcher(const TilePrefetcher&) = delete;
  TilePrefetcher& operator=(const TilePrefetcher&) = delete;

  /// A boat's prior (map x, y) at its scan stamp; cheap, never blocks on a load.
  void observe(const std::string& boat, double stamp_s, const Eigen::Vector2d& position_m);
  TilePrefetchStats stats() const;
  /// Nothing pending and no track being walked (for tests and the benchmark).
  bool idle() const;

 private:
  struct Seen {
    bool known = false;
    double stamp_s = 0.0;
    Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  };
  struct Track {
    Eigen::Vector2d from_m = Eigen::Vector2d::Zero(), to_m = Eigen::Vector2d::Zero();
  };
  void run();
  void walk(const Track& track);

  map_store::TileStore& store_;
  TilePrefetchConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::string, Seen> seen_;
  std::map<std::string, Track> pending_;  ///< the latest track per boat, not yet walked
  TilePrefetchStats stats_;
  bool stopping_ = false, walking_ = false;
  std::thread thread_;  // last: starts after everything it reads
};

}  // namespace rivermap::service
