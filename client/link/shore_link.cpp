#include "client/link/shore_link.hpp"

#include <chrono>
#include <cstring>

#include "shared/core/clocks.hpp"
#include "shared/dds/message_conversions.hpp"
#include "shared/dds/scan_codec.hpp"

namespace rivermap::link {

ShoreLink::ShoreLink(const ShoreLinkConfig& config)
    : config_(config),
      own_partition_(dds::boatPartition(config.boat_id)),
      participant_(config.domain_id, config.dds_profile_xml, config.security_folder),
      upload_writer_(participant_.createWriter(dds::Topic::kScanUpload, own_partition_)),
      correction_reader_(participant_.createReader(dds::Topic::kCorrection, own_partition_)),
      request_writer_(participant_.createWriter(dds::Topic::kTileRequest, own_partition_)),
      chunk_reader_(participant_.createReader(dds::Topic::kTileChunk, own_partition_)),
      catalog_reader_(participant_.createReader(dds::Topic::kTileCatalog, dds::kFleetPartition)),
      server_status_reader_(participant_.createReader(dds::Topic::kServerStatus, dds::kFleetPartition)),
      boat_status_writer_(participant_.createWriter(dds::Topic::kBoatStatus, own_partition_)),
      boat_pose_writer_(participant_.createWriter(dds::Topic::kBoatPose, own_partition_)) {}

ShoreLink::~ShoreLink() = default;

bool ShoreLink::upload(std::uint32_t request_id, double scan_stamp_s, const Eigen::Isometry3d& T_map_sensor_prior,
                       const Matrix6d& prior_covariance, const std::vector<Eigen::Vector3d>& points_sensor,
                       std::size_t* bytes) {
  dds::encodeScan(points_sensor, dds::kDefaultScanScale_m, xyz_q_);
  rivermap_msg_ScanUpload upload{};
  dds::copyBounded(upload.boat_id, config_.boat_id);
  upload.request_id = request_id;
  upload.scan_stamp = dds::toStamp(scan_stamp_s);
  dds::copyBounded(upload.frame_id, "map");
  dds::toMessage(T_map_sensor_prior, prior_covariance, upload.prior);
  upload.scale_m = dds::kDefaultScanScale_m;
  upload.xyz_q._buffer = xyz_q_.data();
  upload.xyz_q._length = upload.xyz_q._maximum = static_cast<std::uint32_t>(xyz_q_.size());
  // CDR: the fixed fields plus the sequence (a length and 2 bytes per value).
  if (bytes != nullptr) *bytes = sizeof(rivermap_msg_ScanUpload) - sizeof(upload.xyz_q) + 4 + 2 * xyz_q_.size();
  return dds_write(upload_writer_, &upload) == DDS_RETCODE_OK;
}

std::vector<ReceivedCorrection> ShoreLink::takeCorrections() {
  std::vector<ReceivedCorrection> out;
  constexpr int kBatch = 16;
  void* samples[kBatch] = {nullptr};
  dds_sample_info_t infos[kBatch];
  for (;;) {
    const int n = dds_take(correction_reader_, samples, infos, kBatch, kBatch);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& c = *static_cast<const rivermap_msg_Correction*>(samples[i]);
      if (config_.boat_id != c.boat_id) continue;
      ReceivedCorrection r;
      r.request_id = c.request_id;
      r.status = c.status;
      r.reason = c.reason;
      r.scan_stamp_s = dds::toSeconds(c.scan_stamp);
      r.T_map_sensor = dds::toIsometry(c.pose.pose);
      r.covariance = dds::toCovariance(c.pose);
      r.fitness_m = c.fitness_m;
      r.inlier_ratio = c.inlier_ratio;
      r.processing_ms = c.processing_ms;
      r.map_version = c.map_version;
      out.push_back(std::move(r));
    }
    dds_return_loan(correction_reader_, samples, n);
  }
  return out;
}

bool ShoreLink::requestTiles(std::uint32_t request_id, const Eigen::Vector2d& center_m, double radius_m,
                             const std::map<map::TileId, std::uint32_t>& held) {
  std::vector<rivermap_msg_TileVersion> versions;
  versions.reserve(held.size());
  for (const auto& [id, version] : held) versions.push_back({id.ix, id.iy, version});
  rivermap_msg_TileRequest request{};
  dds::copyBounded(request.boat_id, config_.boat_id);
  request.request_id = request_id;
  request.center_m[0] = center_m.x();
  request.center_m[1] = center_m.y();
  request.radius_m = radius_m;
  request.held._buffer = versions.data();
  request.held._length = request.held._maximum = static_cast<std::uint32_t>(versions.size());
  return dds_write(request_writer_, &request) == DDS_RETCODE_OK;
}

std::optional<TileCatalogInfo> ShoreLink::takeCatalog() {
  std::optional<TileCatalogInfo> newest;
  void* samples[1] = {nullptr};
  dds_sample_info_t info;
  while (dds_take(catalog_reader_, samples, &info, 1, 1) > 0) {
    if (info.valid_data) {
      const auto& c = *static_cast<const rivermap_msg_TileCatalog*>(samples[0]);
      TileCatalogInfo catalog;
      catalog.map_id = c.map_id;
      catalog.map_version = c.map_version;
      catalog.projection_json = c.projection;
      catalog.tile_size_m = c.tile_size_m;
      catalog.tiles.assign(c.tiles._buffer, c.tiles._buffer + c.tiles._length);
      newest = std::move(catalog);
    }
    dds_return_loan(catalog_reader_, samples, 1);
    samples[0] = nullptr;
  }
  return newest;
}

double ShoreLink::secondsSinceServerStatus() {
  void* samples[1] = {nullptr};
  dds_sample_info_t info;
  while (dds_take(server_status_reader_, samples, &info, 1, 1) > 0) {
    if (info.valid_data) last_server_status_s_ = steadySeconds();
    dds_return_loan(server_status_reader_, samples, 1);
    samples[0] = nullptr;
  }
  return last_server_status_s_ < 0.0 ? -1.0 : steadySeconds() - last_server_status_s_;
}

void ShoreLink::publishStatus(rivermap_msg_BoatStatus& status) {
  dds::copyBounded(status.boat_id, config_.boat_id);
  dds_write(boat_status_writer_, &status);
}

void ShoreLink::publishPose(rivermap_msg_BoatPose& pose) {
  dds::copyBounded(pose.boat_id, config_.boat_id);
  dds::copyBounded(pose.frame_id, "map");
  dds_write(boat_pose_writer_, &pose);
}

}  // namespace rivermap::link
