#pragma once
// The boat's DDS link to the shore server: uploads scans with their prior, receives this boat's
// corrections, asks for tiles and receives their chunks and the catalog, publishes the boat's status.
// Nothing here blocks on the server: a server that is gone simply answers nothing until it is back
// (DDS rediscovers it), and the boat keeps sailing on its odometry meanwhile.
#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rivermap/relocalization.h"
#include "rivermap/status.h"
#include "rivermap/tiles.h"
#include "shared/dds/participant.hpp"
#include "shared/map/tile_id.hpp"

namespace rivermap::link {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct ShoreLinkConfig {
  std::string boat_id = "boat-1";
  dds_domainid_t domain_id = 0;
  std::string dds_profile_xml;  ///< expanded Cyclone configuration; empty: defaults
  std::filesystem::path security_folder;  ///< DDS Security identity (rivermap-pki enrol); empty: plain
};

struct ReceivedCorrection {
  std::uint32_t request_id = 0;
  rivermap_msg_CorrectionStatus status = rivermap_msg_CORRECTION_FAILED;
  std::string reason;
  double scan_stamp_s = 0.0;
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Identity();
  double fitness_m = 0.0, inlier_ratio = 0.0, processing_ms = 0.0;
  std::uint32_t map_version = 0;
};

struct TileCatalogInfo {
  std::string map_id;
  std::uint32_t map_version = 0;
  std::string projection_json;
  double tile_size_m = 0.0;
  std::vector<rivermap_msg_CatalogTile> tiles;
};

class ShoreLink {
 public:
  explicit ShoreLink(const ShoreLinkConfig& config);  ///< throws std::runtime_error from DDS
  ~ShoreLink();
  ShoreLink(const ShoreLink&) = delete;
  ShoreLink& operator=(const ShoreLink&) = delete;

  /// Sends one scan (sensor frame) with its prior; the points are quantized (dds/scan_codec). False when
  /// DDS refused the sample (e.g. beyond the bounds); `bytes` gets the serialized payload size.
  bool upload(std::uint32_t request_id, double scan_stamp_s, const Eigen::Isometry3d& T_map_sensor_prior,
              const Matrix6d& prior_covariance, const std::vector<Eigen::Vector3d>& points_sensor,
              std::size_t* bytes = nullptr);
  /// Corrections for this boat that arrived since the last call, oldest first.
  std::vector<ReceivedCorrection> takeCorrections();

  /// Asks for the tiles meeting the disc that are missing from, or newer than, `held`.
  bool requestTiles(std::uint32_t request_id, const Eigen::Vector2d& center_m, double radius_m,
                    const std::map<map::TileId, std::uint32_t>& held);
  /// Chunks for this boat that arrived since the last call; `consume` is called for each (the sample is
  /// only valid during the call).
  template <typename Consume>
  std::size_t takeChunks(Consume&& consume);
  /// The newest catalog, if one arrived since the last call.
  std::optional<TileCatalogInfo> takeCatalog();
  /// Seconds since the last server status arrived (steady clock); negative when none ever did.
  double secondsSinceServerStatus();

  void publishStatus(rivermap_msg_BoatStatus& status);
  /// The fused pose at sweep rate (rivermap/boat_pose); boat_id is filled in.
  void publishPose(rivermap_msg_BoatPose& pose);
  const std::string& boatId() const { return config_.boat_id; }

 private:
  ShoreLinkConfig config_;
  std::string own_partition_;  ///< "boat/<id>": all this boat publishes and the answers it reads
  dds::Participant participant_;
  dds_entity_t upload_writer_, correction_reader_, request_writer_, chunk_reader_, catalog_reader_,
      server_status_reader_, boat_status_writer_, boat_pose_writer_;
  std::vector<std::int16_t> xyz_q_;  ///< reused
  double last_server_status_s_ = -1.0;
};

template <typename Consume>
std::size_t ShoreLink::takeChunks(Consume&& consume) {
  constexpr int kBatch = 8;
  void* samples[kBatch] = {nullptr};
  dds_sample_info_t infos[kBatch];
  std::size_t taken = 0;
  for (;;) {
    const int n = dds_take(chunk_reader_, samples, infos, kBatch, kBatch);
    if (n <= 0) return taken;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& chunk = *static_cast<const rivermap_msg_TileChunk*>(samples[i]);
      if (config_.boat_id != chunk.boat_id) continue;
      consume(chunk);
      ++taken;
    }
    dds_return_loan(chunk_reader_, samples, n);
  }
}

}  // namespace rivermap::link
