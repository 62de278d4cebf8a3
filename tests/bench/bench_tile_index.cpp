// The fine stage's nearest-point search: TileSet::nearest over a map folder's tiles, with and without the
// voxels' octant order (PointIndexConfig::octants) and for the query order the relocalizer used to give
// (the fine points shuffled by the subsample) against the Z order it gives now, with PCL's
// KdTreeFLANN on the same points (every tile's stored points in one tree) as the baseline. The queries are
// the fine points of navigation scans at their true pose, each moved by a few centimetres, asked --passes
// times per scan with the whole scan moved by up to a centimetre each time: what the ICP iterations and the
// valley profile ask near convergence (they query the same points some 100 times per request). The variants take turns scan by scan (this VM's speed drifts by tens of per
// cent over a minute), and each figure is the total time over all scans. Prints a table.
// Allocator: glibc malloc with M_MMAP_THRESHOLD 256 MiB and M_TRIM_THRESHOLD 512 MiB (as the programs).
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <random>

#include "server/relocalization/in_memory_tiles.hpp"
#include "server/relocalization/relocalizer.hpp"
#include "server/relocalization/tile_set.hpp"
#include "tests/support/relocalization_data.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Variant {
  std::string name;
  bool octants = true;
  bool shuffled = false;
  std::unique_ptr<rivermap::relocalization::InMemoryTiles> tiles;
  rivermap::relocalization::TileSet set;
  double seconds = 0.0, checksum = 0.0;
  std::size_t queries = 0, found = 0;
};

// Points of every tile (as the index stores them) in one PCL cloud.
pcl::PointCloud<pcl::PointXYZ>::Ptr cloudOf(const std::vector<Eigen::Vector3f>& points) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return cloud;
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  CLI::App app{"bench_tile_index: the relocalizer's nearest-point search over a map's tiles, with and without the voxels' octant "
               "order, shuffled against Z-ordered queries, with PCL's KdTreeFLANN as the baseline. One thread."};
  std::string map_dir = "out/demo/map", navigation_dir = "out/demo/navigation", lidar = "vlp32c";
  std::size_t every = 24, max_scans = 100000, passes = 10;
  double offset_m = 0.03;
  app.add_option("--map", map_dir, "map folder (rivermap-map)")->capture_default_str();
  app.add_option("--navigation", navigation_dir, "pass whose scans give the queries (ground truth for their poses)")->capture_default_str();
  app.add_option("--lidar", lidar, "LiDAR of the pass")->capture_default_str();
  app.add_option("--every", every, "every n-th sweep")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--max-scans", max_scans, "at most this many scans")->capture_default_str();
  app.add_option("--passes", passes, "queries of each scan's points, each pass moved by up to 1 cm")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--offset", offset_m, "sigma of the random offset of each query from the true pose [m]")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const rivermap::dataset::PassDataset pass = rivermap::dataset::PassDataset::open(navigation_dir);
    rivermap::test::UploadedScans scans(pass, lidar);
    const rivermap::relocalization::RelocalizerConfig reloc;
    rivermap::relocalization::ScanSelector selector(reloc.scan);

    std::vector<Variant> variants;
    for (const bool octants : {false, true})
      for (const bool shuffled : {true, false}) {
        Variant v;
        v.name = std::string("rivermap, ") + (octants ? "octants" : "whole voxels") + ", " + (shuffled ? "shuffled" : "Z order");
        v.octants = octants, v.shuffled = shuffled;
        variants.push_back(std::move(v));
      }
    std::vector<Eigen::Vector3f> all_points;
    double build_s[2] = {};
    for (auto& v : variants) {
      rivermap::map_store::MapTileConfig config;
      config.points.octants = v.octants;
      rivermap::relocalization::TileLoadStats load;
      v.tiles = std::make_unique<rivermap::relocalization::InMemoryTiles>(
          rivermap::relocalization::InMemoryTiles::fromMapFolder(map_dir, config, &load));
      build_s[v.octants ? 1 : 0] = load.build_s;
      std::vector<std::shared_ptr<const rivermap::map_store::MapTile>> tiles;
      for (const auto& [id, tile] : v.tiles->tiles()) tiles.push_back(tile);
      v.set.assign(tiles);
      if (all_points.empty())
        for (const auto& tile : tiles)
          for (std::size_t i = 0; i < tile->points().pointCount(); ++i) all_points.push_back(tile->points().point(i));
    }
    const auto tree_start = Clock::now();
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(cloudOf(all_points));
    const double tree_build_s = std::chrono::duration<double>(Clock::now() - tree_start).count();
    double tree_s = 0.0, tree_checksum = 0.0;
    std::size_t tree_queries = 0;

    std::mt19937_64 rng(2026);
    std::normal_distribution<double> noise(0.0, offset_m);
    const auto& frames = pass.frames(lidar);
    std::size_t scan_count = 0;
    std::vector<Eigen::Vector3d> queries, shuffled;
    rivermap::registration::MapNeighbor neighbor;
    std::vector<int> index(1);
    std::vector<float> d2(1);
    for (std::size_t i = 0; i < frames.size() && scan_count < max_scans; i += every, ++scan_count) {
      const Eigen::Isometry3d& T = scans.truth()[i].T_map_frame;
      const auto& geometry = variants.front().tiles->geometry();
      selector.select(scans.scan(i), T, geometry.band_min_z_m, geometry.band_max_z_m);
      queries.clear();
      for (std::size_t pass_index = 0; pass_index < passes; ++pass_index) {
        const Eigen::Vector3d shift = 0.01 * Eigen::Vector3d::Random();
        for (const auto& p : selector.fine()) queries.push_back(T * p + shift + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
      }
      shuffled = queries;  // each pass shuffled in itself
      const std::size_t per_pass = selector.fine().size();
      for (std::size_t k = 0; k + per_pass <= shuffled.size() && per_pass > 0; k += per_pass)
        std::shuffle(shuffled.begin() + static_cast<std::ptrdiff_t>(k), shuffled.begin() + static_cast<std::ptrdiff_t>(k + per_pass), rng);
      for (auto& v : variants) {
        const auto& q = v.shuffled ? shuffled : queries;
        const auto start = Clock::now();
        for (const auto& p : q)
          if (v.set.nearest(p, neighbor)) ++v.found, v.checksum += neighbor.distance_m;
        v.seconds += std::chrono::duration<double>(Clock::now() - start).count();
        v.queries += q.size();
      }
      const auto start = Clock::now();
      for (std::size_t k = 0; k < shuffled.size(); k += passes) {  // the tree on one pass only (it is slow)
        const auto& p = shuffled[k];
        if (tree.nearestKSearch(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())), 1, index,
                                d2) == 1)
          tree_checksum += std::sqrt(static_cast<double>(d2[0]));
        ++tree_queries;
      }
      tree_s += std::chrono::duration<double>(Clock::now() - start).count();
    }
    std::printf("bench_tile_index  map %s: %zu tiles, %zu stored points; queries: the fine points of %zu scans of %s (every %zu-th), "
                "%.0f mm offsets\n",
                map_dir.c_str(), variants.front().tiles->tiles().size(), all_points.size(), scan_count, navigation_dir.c_str(), every,
                offset_m * 1000.0);
    std::printf("allocator: glibc, M_MMAP_THRESHOLD=256MiB M_TRIM_THRESHOLD=512MiB; one thread; variants interleaved scan by scan\n");
    std::printf("build: tiles %.2f / %.2f s (whole voxels / octants), PCL KdTreeFLANN %.2f s\n\n", build_s[0], build_s[1], tree_build_s);
    std::printf("%-40s %10s %10s %12s %14s\n", "search", "queries", "ns/query", "vs PCL kd", "mean dist mm");
    const double tree_ns = 1e9 * tree_s / static_cast<double>(std::max<std::size_t>(1, tree_queries));
    std::printf("%-40s %10zu %10.1f %12.2f %14.2f\n", "PCL KdTreeFLANN (baseline), shuffled", tree_queries, tree_ns, 1.0,
                1000.0 * tree_checksum / static_cast<double>(std::max<std::size_t>(1, tree_queries)));
    for (const auto& v : variants) {
      const double ns = 1e9 * v.seconds / static_cast<double>(std::max<std::size_t>(1, v.queries));
      std::printf("%-40s %10zu %10.1f %12.2f %14.2f\n", v.name.c_str(), v.queries, ns, ns / tree_ns,
                  1000.0 * v.checksum / static_cast<double>(std::max<std::size_t>(1, v.found)));
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_tile_index: %s\n", e.what());
    return 1;
  }
}
