// The map folder format (shared/map): tile ids, map.json round trip and its errors, Autoware's metadata, and
// the checksum check, on small maps written here.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "shared/io/atomic_file.hpp"
#include "shared/map/autoware_metadata.hpp"
#include "shared/map/map_folder.hpp"
#include "shared/map/sha256.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::map {
namespace {

using test::errorOf;

TEST(mapping_tile_id, TileOfIsAFloorDivisionWithHalfOpenSquares) {
  EXPECT_EQ(tileOf(0.0, 0.0, 50.0), (TileId{0, 0}));
  EXPECT_EQ(tileOf(49.999, 50.0, 50.0), (TileId{0, 1}));
  EXPECT_EQ(tileOf(-0.001, -50.0, 50.0), (TileId{-1, -1}));
  EXPECT_EQ(tileOf(-50.001, 120.0, 50.0), (TileId{-2, 2}));
  EXPECT_TRUE(tileContains({-2, 2}, 50.0, -100.0, 100.0));
  EXPECT_FALSE(tileContains({-2, 2}, 50.0, -50.0, 100.0));  // the upper edge belongs to the next tile
  EXPECT_EQ(tileLowerLeft_m({-3, 2}, 50.0), Eigen::Vector2d(-150.0, 100.0));
  EXPECT_CONTAINS(errorOf([] { tileOf(std::nan(""), 0.0, 50.0); }), "map x");
}

TEST(mapping_tile_id, StemsRoundTripAndRejectLookalikes) {
  for (const TileId id : {TileId{0, 0}, TileId{-3, 2}, TileId{12, -7}, TileId{-2147483647 - 1, 2147483647}}) {
    EXPECT_EQ(parseTileStem(tileStem(id)), id) << tileStem(id);
  }
  EXPECT_EQ(tileStem({-3, 2}), "tile_-3_2");
  for (const char* bad : {"tile_", "tile_1", "tile_1_", "tile__1", "tile_01_2", "tile_+1_2", "tile_1_2_3", "tile_-0_1",
                          "tiles_1_2", "tile_1_2.pcd", "tile_99999999999_0"})
    EXPECT_FALSE(parseTileStem(bad).has_value()) << bad;
}

TEST(mapping_sha256, KnownDigests) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_TRUE(isSha256Hex(sha256Hex("abc")));
  EXPECT_FALSE(isSha256Hex("BA7816BF8F01CFEA414140DE5DAE2223B00361A396177A9CB410FF61F20015AD"));
}

MapManifest sampleManifest() {
  MapManifest m;
  m.map_version = 7;
  m.built_utc = "2026-01-02T03:04:05Z";
  m.projection.kind = geo::ProjectionKind::kJapanPlaneRectangular;
  m.projection.zone = 9;
  m.projection.origin = {35.684, 139.774, 38.0};
  m.projection.geoid_separation_m = 36.7;
  m.tile_size_m = 50.0;
  m.voxel_size_m = 0.1;
  m.band = {1.5, 2.5, 1.5, 2.8};
  m.build.lidar = "vlp32c";
  m.build.min_range_m = 2.0;
  m.build.max_range_m = 80.0;
  m.build.min_points_per_voxel = 2;
  m.build.smoothing_radius_m = 0.15;
  m.build.octree_sweep_step = 4;
  m.build.octree_max_range_m = 40.0;
  m.build.octree_band_margin_m = 0.5;
  m.build.octree_free_margin_m = 0.4;
  m.build.octree_free_margin_per_m = 0.03;
  m.build.free_probability = 0.3;
  PassProvenance p;
  p.folder = "/data/survey";
  p.scenario = "tiny";
  p.pass = "survey";
  p.start_utc = "2023-05-12T03:00:00Z";
  p.water_level_m = 0.3;
  p.trajectory = "ground-truth";
  p.sweeps_total = 1602;
  p.sweeps_used = 1601;
  p.gnss = {800, 0.5, 0.25, 0.125, 0.125};
  m.passes.push_back(p);
  for (const TileId id : {TileId{-1, 0}, TileId{2, -3}}) {
    TileEntry t;
    t.id = id;
    t.pcd = tilePcdPath(id);
    t.bt = tileBtPath(id);
    t.points = 1234;
    t.version = 3;
    t.pcd_sha256 = sha256Hex("pcd " + tileStem(id));
    t.bt_sha256 = sha256Hex("bt " + tileStem(id));
    const Eigen::Vector2d low = tileLowerLeft_m(id, 50.0);
    t.bounds_min_m = Eigen::Vector3d(low.x() + 1.25, low.y() + 0.5, 1.5);
    t.bounds_max_m = Eigen::Vector3d(low.x() + 49.75, low.y() + 30.0, 2.5);
    m.tiles.push_back(t);
  }
  MapUpdateRecord update;  // a pontoon the fleet saw built
  update.map_version = 7;
  update.applied_utc = "2023-09-02T10:00:00.000Z";
  update.kind = "added";
  update.voxels = 42;
  update.points_added = 480;
  update.tiles = {{2, -3}};
  update.min_m = {101.0, -149.5, 1.5};
  update.max_m = {109.0, -147.0, 2.0};
  update.boats = {"boat-1", "boat-2", "boat-3"};
  update.days = {"2023-08-30", "2023-08-31"};
  update.first_seen_utc = "2023-08-30T09:12:00.000Z";
  update.last_seen_utc = "2023-08-31T17:40:00.000Z";
  update.votes_changed = 310;
  update.votes_same = 12;
  m.updates.push_back(update);
  return m;
}

class mapping_manifest : public test::TempDirTest {};

TEST_F(mapping_manifest, RoundTripKeepsEveryField) {
  const MapManifest m = sampleManifest();
  writeMapManifest(path("map.json"), m);
  const MapManifest r = readMapManifest(path("map.json"));
  EXPECT_EQ(r.map_version, 7);
  EXPECT_EQ(r.built_utc, m.built_utc);
  EXPECT_EQ(r.projection.kind, geo::ProjectionKind::kJapanPlaneRectangular);
  EXPECT_EQ(r.projection.zone, 9);
  EXPECT_EQ(r.projection.origin.latitude_deg, 35.684);
  EXPECT_EQ(r.projection.geoid_separation_m, 36.7);
  EXPECT_EQ(r.tile_size_m, 50.0);
  EXPECT_EQ(r.voxel_size_m, 0.1);
  EXPECT_EQ(r.band.map_z_max_m, 2.8);
  EXPECT_EQ(r.build.lidar, "vlp32c");
  EXPECT_EQ(r.build.smoothing_radius_m, 0.15);
  EXPECT_EQ(r.build.octree_sweep_step, 4);
  EXPECT_EQ(r.build.octree_free_margin_per_m, 0.03);
  EXPECT_EQ(r.build.free_probability, 0.3);
  ASSERT_EQ(r.passes.size(), 1u);
  EXPECT_EQ(r.passes[0].folder, "/data/survey");
  EXPECT_EQ(r.passes[0].water_level_m, 0.3);
  EXPECT_EQ(r.passes[0].sweeps_used, 1601u);
  EXPECT_EQ(r.passes[0].gnss.epochs, 800u);
  EXPECT_EQ(r.passes[0].gnss.float_, 0.25);
  ASSERT_EQ(r.tiles.size(), 2u);
  // Sorted by TileId: (2, -3) is south of (-1, 0).
  EXPECT_EQ(r.tiles[0].id, (TileId{2, -3}));
  EXPECT_EQ(r.tiles[1].pcd, "tiles/tile_-1_0.pcd");
  EXPECT_EQ(r.tiles[1].bt, "tiles/tile_-1_0.bt");
  EXPECT_EQ(r.tiles[1].version, 3);
  EXPECT_EQ(r.tiles[1].pcd_sha256, m.tiles[0].pcd_sha256);
  EXPECT_EQ(r.tiles[1].bounds_min_m, m.tiles[0].bounds_min_m);
  EXPECT_EQ(r.pointCount(), 2468u);
  EXPECT_NE(r.findTile({2, -3}), nullptr);
  EXPECT_EQ(r.findTile({0, 0}), nullptr);
  ASSERT_EQ(r.updates.size(), 1u);
  EXPECT_EQ(r.updates[0].kind, "added");
  EXPECT_EQ(r.updates[0].tiles, (std::vector<TileId>{{2, -3}}));
  EXPECT_EQ(r.updates[0].boats, m.updates[0].boats);
  EXPECT_EQ(r.updates[0].days, m.updates[0].days);
  EXPECT_EQ(r.updates[0].votes_same, 12u);
  EXPECT_EQ(r.updates[0].max_m, m.updates[0].max_m);
  EXPECT_EQ(r.updates[0].last_seen_utc, m.updates[0].last_seen_utc);
  // Written again, the file is the same byte for byte (keys sorted, tiles sorted).
  writeMapManifest(path("again.json"), r);
  EXPECT_EQ(io::readFile(path("map.json")), io::readFile(path("again.json")));
}

/// Writes the sample with one change made to its JSON and returns the reader's error.
std::string errorAfter(const std::function<void(nlohmann::json&)>& change, const std::filesystem::path& file) {
  writeMapManifest(file, sampleManifest());
  nlohmann::json j = nlohmann::json::parse(io::readFile(file));
  change(j);
  io::writeFileAtomically(file, j.dump(2));
  return errorOf([&] { readMapManifest(file); });
}

TEST_F(mapping_manifest, MalformedFieldsAreNamed) {
  const auto file = path("map.json");
  struct Case {
    std::function<void(nlohmann::json&)> change;
    std::string field;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json& j) { j["format"] = "rivermap-pass"; }, "field format"},
      {[](nlohmann::json& j) { j["format_version"] = 2; }, "field format_version: 2"},
      {[](nlohmann::json& j) { j.erase("map_version"); }, "field map_version: missing"},
      {[](nlohmann::json& j) { j["map_version"] = 0; }, "field map_version: out of range"},
      {[](nlohmann::json& j) { j["tile_size_m"] = 12.5; }, "field tile_size_m: must be a whole number"},
      {[](nlohmann::json& j) { j["voxel_size_m"] = "0.1"; }, "field voxel_size_m: expected a number"},
      {[](nlohmann::json& j) { j["projection"]["kind"] = "mercator"; }, "projection: field kind"},
      {[](nlohmann::json& j) { j["height_band"]["above_water_max_m"] = 1.0; }, "field height_band.above_water_max_m"},
      {[](nlohmann::json& j) { j["build"].erase("octree_sweep_step"); }, "field build.octree_sweep_step: missing"},
      {[](nlohmann::json& j) { j["build"]["free_probability"] = 1.5; }, "field build.free_probability: must be within"},
      {[](nlohmann::json& j) { j["passes"][0]["sweeps_used"] = 5000; }, "field passes[0].sweeps_used: out of range"},
      {[](nlohmann::json& j) { j["passes"][0]["gnss"]["none"] = 0.5; }, "field passes[0].gnss.none: the four fractions"},
      {[](nlohmann::json& j) { j["passes"][0].erase("trajectory"); }, "field passes[0].trajectory: missing"},
      {[](nlohmann::json& j) { j["tiles"][1]["pcd"] = "tiles/../x.pcd"; }, "field tiles[1].pcd: 'tiles/../x.pcd' is not 'tiles/tile_-1_0.pcd'"},
      {[](nlohmann::json& j) { j["tiles"][0]["bt_sha256"] = "abc"; }, "field tiles[0].bt_sha256"},
      {[](nlohmann::json& j) { j["tiles"][0]["version"] = -1; }, "field tiles[0].version: out of range"},
      {[](nlohmann::json& j) { j["tiles"][0]["ix"] = 1.5; }, "field tiles[0].ix: expected an integer"},
      {[](nlohmann::json& j) { j["tiles"][0]["points"] = 0; }, "field tiles[0].points: out of range"},
      {[](nlohmann::json& j) { j["tiles"][1]["bounds_max_m"] = {10.0, 20.0, 2.5}; }, "field tiles[1].bounds_min_m: bounds leave the tile"},
      {[](nlohmann::json& j) { j["tiles"][0]["bounds_min_m"] = {1.0, 2.0}; }, "field tiles[0].bounds_min_m: expected [x, y, z]"},
      {[](nlohmann::json& j) { j["tiles"][1] = j["tiles"][0]; }, "field tiles[1].ix: tile tile_2_-3 is listed twice"},
      {[](nlohmann::json& j) { j["updates"][0]["kind"] = "moved"; }, "field updates[0].kind: 'moved' is neither"},
      {[](nlohmann::json& j) { j["updates"][0]["map_version"] = 8; }, "field updates[0].map_version: 8 is above the map's 7"},
      {[](nlohmann::json& j) { j["updates"][0]["tiles"][0] = {2}; }, "field updates[0].tiles[0]: expected [ix, iy]"},
      {[](nlohmann::json& j) { j["updates"][0]["tiles"][0] = {4294967297LL, 1}; }, "field updates[0].tiles[0]: expected [ix, iy]"},
      {[](nlohmann::json& j) { j["updates"][0]["boats"][1] = 2; }, "field updates[0].boats[1]: expected a string"},
      {[](nlohmann::json& j) { j["updates"][0].erase("votes_same"); }, "field updates[0].votes_same: missing"},
  };
  for (const auto& c : cases) {
    const std::string error = errorAfter(c.change, file);
    EXPECT_CONTAINS(error, file.string());
    EXPECT_CONTAINS(error, c.field);
  }
  io::writeFileAtomically(file, "{\"format\": \"rivermap-map\",");
  EXPECT_CONTAINS(errorOf([&] { readMapManifest(file); }), "not valid JSON");
  EXPECT_CONTAINS(errorOf([&] { readMapManifest(path("nope.json")); }), "nope.json: cannot open");
}

TEST(mapping_autoware, MetadataHasFileNameKeysAndIntegerCorners) {
  EXPECT_EQ(autowareMetadataText({{-3, 2}, {0, -1}, {4, 0}}, 50.0),
            "# Autoware divided point cloud map metadata (rivermap map folder; the PCD files are in tiles/)\n"
            "x_resolution: 50.0\n"
            "y_resolution: 50.0\n"
            "tile_-3_2.pcd: [-150, 100]\n"
            "tile_0_-1.pcd: [0, -50]\n"
            "tile_4_0.pcd: [200, 0]\n");
  EXPECT_CONTAINS(errorOf([] { autowareMetadataText({}, 12.5); }), "whole number of metres");
}

class mapping_verify : public test::TempDirTest {};

TEST_F(mapping_verify, ChecksumMismatchAndMissingFilesAreNamed) {
  MapManifest m = sampleManifest();
  m.tiles.resize(1);
  TileEntry& t = m.tiles[0];
  io::writeFileAtomically(path(t.pcd), "pcd " + tileStem(t.id));
  io::writeFileAtomically(path(t.bt), "bt " + tileStem(t.id));
  EXPECT_EQ(errorOf([&] { verifyTile(path(""), t); }), "(no InputError)");
  io::writeFileAtomically(path(t.bt), "bt " + tileStem(t.id) + " ");
  const std::string error = errorOf([&] { verifyTile(path(""), t); });
  EXPECT_CONTAINS(error, t.bt);
  EXPECT_CONTAINS(error, "checksum mismatch");
  EXPECT_CONTAINS(error, t.bt_sha256);
  std::filesystem::remove(path(t.pcd));
  EXPECT_CONTAINS(errorOf([&] { verifyTile(path(""), t); }), t.pcd + ": missing");
}

}  // namespace
}  // namespace rivermap::map
