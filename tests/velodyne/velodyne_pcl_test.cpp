// The decoder against PCL's own VLPGrabber on the real VLP-16 captures: the same sweeps, the same points.
// VLPGrabber (pcl/io/vlp_grabber.h) replays the pcap in real time on its own threads and emits a sweep through
// its sweep_point_cloud_xyzi signal when the azimuth wraps, so only sweeps ended by a wrap come out; it uses the
// VLP-16's nominal vertical angles (which VLP16db.yaml repeats), no calibration file, one azimuth per firing
// sequence (block azimuth, + half the packet's block step for the second sequence, cut to whole 0.01 deg),
// Velodyne's own axes (x right, y front), drops zero distances, and keeps the firing order.
#include <gtest/gtest.h>
#include <pcl/io/vlp_grabber.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "shared/velodyne/velodyne_calibration.hpp"
#include "shared/velodyne/velodyne_capture.hpp"

namespace rivermap::velodyne {
namespace {

const std::string kVelodyneDir = std::string(RIVERMAP_REAL_DATA_DIR) + "/velodyne/";

struct PclSweeps {
  std::mutex mutex;
  std::vector<pcl::PointCloud<pcl::PointXYZI>> sweeps;
};

// Runs VLPGrabber on a capture until it has emitted `expected` sweeps (or 10 s pass).
std::vector<pcl::PointCloud<pcl::PointXYZI>> pclSweeps(const std::string& capture, size_t expected) {
  PclSweeps received;
  pcl::VLPGrabber grabber(capture);
  std::function<pcl::HDLGrabber::sig_cb_velodyne_hdl_sweep_point_cloud_xyzi> on_sweep =
      [&](const pcl::PointCloud<pcl::PointXYZI>::ConstPtr& cloud) {
        std::lock_guard<std::mutex> lock(received.mutex);
        received.sweeps.push_back(*cloud);
      };
  grabber.registerCallback(on_sweep);
  grabber.start();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(received.mutex);
      if (received.sweeps.size() >= expected || std::chrono::steady_clock::now() > deadline) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // nothing more may come
  grabber.stop();
  std::lock_guard<std::mutex> lock(received.mutex);
  return received.sweeps;
}

struct Deviation {
  double max_xyz_m = 0, max_range_m = 0, max_z_m = 0, max_azimuth_deg = 0;
  size_t compared = 0, within_1mm = 0, intensity_differs = 0;
};

// Our frame is x front, y left; PCL's is x right, y front: ours (x, y) = PCL's (y, -x).
Deviation compare(const io::LidarCloud& ours, const pcl::PointCloud<pcl::PointXYZI>& theirs) {
  Deviation d;
  for (size_t i = 0; i < ours.size() && i < theirs.size(); ++i) {
    const auto& a = ours[i];
    const auto& b = theirs.points[i];
    const double bx = b.y, by = -b.x, bz = b.z;
    const double dxyz = std::sqrt((a.x - bx) * (a.x - bx) + (a.y - by) * (a.y - by) + (a.z - bz) * (a.z - bz));
    const double range_a = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    const double range_b = std::sqrt(bx * bx + by * by + bz * bz);
    const double azimuth = std::remainder(std::atan2(a.y, a.x) - std::atan2(by, bx), 2 * M_PI) * 180.0 / M_PI;
    d.max_xyz_m = std::max(d.max_xyz_m, dxyz);
    d.max_range_m = std::max(d.max_range_m, std::abs(range_a - range_b));
    d.max_z_m = std::max(d.max_z_m, std::abs(double(a.z) - bz));
    d.max_azimuth_deg = std::max(d.max_azimuth_deg, std::abs(azimuth));
    d.within_1mm += dxyz < 1e-3;
    d.intensity_differs += a.intensity != b.intensity;
    ++d.compared;
  }
  return d;
}

const char* azimuthName(AzimuthModel azimuth) {
  switch (azimuth) {
    case AzimuthModel::kPerLaserTiming: return "per-laser";
    case AzimuthModel::kPerFiringSequence: return "per-sequence";
    case AzimuthModel::kPclCompatible: return "pcl";
  }
  return "?";
}

struct Case {
  std::string capture;
  AzimuthModel azimuth;
  double max_azimuth_deg;  ///< the bound on the azimuth difference alone
};

class velodyne_VelodynePcl : public ::testing::TestWithParam<Case> {};

// Same sweeps, same point count per sweep, same order, same intensities; every point at the same range and
// height within 1 mm (they depend on the distance, the calibration and the geometry, not on the azimuth model).
// The horizontal direction differs by the azimuth models only. With one azimuth per firing sequence, as
// VLPGrabber: its second-sequence azimuth cuts to 0.01 deg and uses the packet's first block step (which
// jitters by a few 0.01 deg) where we use the packet's mean step: bound 0.011 deg (measured: 0.0100). With per-laser timing, the
// last laser of a sequence fires 34.56 us after the first, 0.125 deg later at 10 Hz: bound 0.16 deg. With
// kPclCompatible (its first block step, cut to whole 0.01 deg, as VLPGrabber) every point within 1 mm in xyz.
TEST_P(velodyne_VelodynePcl, SameSweepsAndPointsAsVlpGrabber) {
  const Case c = GetParam();
  const std::string capture = kVelodyneDir + c.capture;
  const auto calibration = readVelodyneCalibration(kVelodyneDir + "params/VLP16db.yaml", VelodyneModel::kVlp16);
  DecoderSettings settings;
  settings.azimuth = c.azimuth;
  const auto ours = readVelodyneSweeps(capture, VelodyneModel::kVlp16, calibration, settings);
  const size_t wrapped = static_cast<size_t>(std::count_if(ours.begin(), ours.end(), [](const Sweep& s) { return s.ends_at_cut; }));
  ASSERT_GE(wrapped, 1u);
  const auto theirs = pclSweeps(capture, wrapped);
  ASSERT_EQ(theirs.size(), wrapped) << "VLPGrabber emits exactly the sweeps that end at the wrap";
  for (size_t s = 0; s < wrapped; ++s) {
    ASSERT_EQ(ours[s].cloud.size(), theirs[s].size()) << "sweep " << s;
    const Deviation d = compare(ours[s].cloud, theirs[s]);
    std::printf("[ %s %s sweep %zu ] %zu points; deviation from VLPGrabber: range %.1e m, z %.1e m, azimuth "
                "%.4f deg, xyz %.1e m (%.1f %% within 1 mm)\n",
                c.capture.c_str(), azimuthName(c.azimuth), s,
                d.compared, d.max_range_m, d.max_z_m, d.max_azimuth_deg, d.max_xyz_m,
                100.0 * static_cast<double>(d.within_1mm) / static_cast<double>(d.compared));
    EXPECT_EQ(d.intensity_differs, 0u);
    EXPECT_LT(d.max_range_m, 1e-3);
    EXPECT_LT(d.max_z_m, 1e-3);
    EXPECT_LE(d.max_azimuth_deg, c.max_azimuth_deg);
    if (c.azimuth == AzimuthModel::kPclCompatible) {
      EXPECT_EQ(d.within_1mm, d.compared) << "xyz " << d.max_xyz_m << " m";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RealCaptures, velodyne_VelodynePcl,
                         ::testing::Values(Case{"vlp16_example.pcap", AzimuthModel::kPerFiringSequence, 0.011},
                                           Case{"vlp16_b.pcap", AzimuthModel::kPerFiringSequence, 0.011},
                                           Case{"vlp16_example.pcap", AzimuthModel::kPerLaserTiming, 0.16},
                                           Case{"vlp16_b.pcap", AzimuthModel::kPerLaserTiming, 0.16},
                                           Case{"vlp16_example.pcap", AzimuthModel::kPclCompatible, 0.001},
                                           Case{"vlp16_b.pcap", AzimuthModel::kPclCompatible, 0.001}));

}  // namespace
}  // namespace rivermap::velodyne
