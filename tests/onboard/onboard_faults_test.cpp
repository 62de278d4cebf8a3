// The sensor faults of a live boat, one test each, on one faulted run (the onboard_live_faults fixture):
// rivermap-fleet --live sails the tiny survey through rivermap-replay, a real gpsd and the live client against
// the shore server, with the faults below, and records what the boat published over DDS. Each test reads
// the reported status from both the client's status log and the rivermap/boat_status samples, and the
// recovery from its trajectory. Times are playback seconds: UTC minus the pass's start.
//
//   whole run   5 % of the LiDAR data packets dropped, 2 % swapped with the next
//   20 - 24 s   the odometry LiDAR (vlp32c) silent
//   28 - 36 s   the GNSS silent
//   40 - 43 s   both LiDARs and the GNSS silent
//   47 s        vlp32c's clock jumps 2.5 s ahead
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "rivermap/status.h"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/eval/evaluation.hpp"
#include "shared/io/tum_trajectory.hpp"

namespace rivermap::onboard {
namespace {

namespace fs = std::filesystem;

struct Status {
  double t_s = 0.0;  ///< playback time of the newest data the boat had
  std::string mode;
  std::uint32_t faults = 0;
  std::size_t clock_jumps = 0;
  double packet_loss = 0.0;
};

std::vector<std::vector<std::string>> readCsv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string field; std::getline(ss, field, ',');) fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

const char* modeName(int mode) {
  static const char* kNames[] = {"outdoor", "indoor", "lost", "gnss_only", "initializing"};
  return mode >= 0 && mode < 5 ? kNames[mode] : "?";
}

class onboard_Faults : public ::testing::Test {
 protected:
  // A run that cannot be read fails every test (a failure in SetUpTestSuite would only skip them).
  static void SetUpTestSuite() {
    try {
      load();
    } catch (const std::exception& error) {
      load_error_ = error.what();
    }
  }
  void SetUp() override { ASSERT_TRUE(load_error_.empty()) << "the faulted run: " << load_error_; }
  static void load() {
    const char* onboard = std::getenv("RIVERMAP_ONBOARD_DIR");  // tests/onboard's build folder
    if (!onboard) throw std::runtime_error("RIVERMAP_ONBOARD_DIR not set (ctest sets it)");
    run_ = fs::path(onboard) / "faults";
    pass_ = std::make_unique<dataset::PassDataset>(dataset::PassDataset::open(fs::path(onboard) / "tiny_capture" / "survey"));
    const double start_s = pass_->manifest().start_stamp_s;
    // host_s,data_stamp_s,mode,faults,sweeps,placed,dropped,clock_jumps,lidar_age_s,gnss_age_s,packet_loss
    for (const auto& r : readCsv(run_ / "boat-1.tum.status.csv"))
      if (std::stod(r[1]) > 0.0)
        log_.push_back({std::stod(r[1]) - start_s, r[2], static_cast<std::uint32_t>(std::stoul(r[3])), std::stoul(r[7]), std::stod(r[10])});
    // received_host_s,stamp_s,mode,sensor_faults,gnss_quality,sweeps_processed,sweeps_dropped,clock_jumps,...,packet_loss_ratio
    for (const auto& r : readCsv(run_ / "boat-1.topic_status.csv"))
      topic_.push_back({std::stod(r[1]) - start_s, modeName(std::stoi(r[2])), static_cast<std::uint32_t>(std::stoul(r[3])),
                        std::stoul(r[7]), std::stod(r[10])});
    trajectory_ = io::readTum(run_ / "boat-1.tum");
    for (auto& pose : trajectory_) pose.stamp_s -= start_s;
    std::ifstream log(run_ / "boat-1.log");
    log_text_.assign(std::istreambuf_iterator<char>(log), {});
    if (log_.empty() || topic_.empty() || trajectory_.empty() || log_text_.empty())
      throw std::runtime_error("no statuses, poses or log in " + run_.string());
  }
  static void TearDownTestSuite() { pass_.reset(); }

  /// Every status of `rows` whose data time is in [from, to]; fails when there are fewer than `at_least`.
  static std::vector<Status> between(const std::vector<Status>& rows, double from_s, double to_s, std::size_t at_least = 2) {
    std::vector<Status> out;
    for (const auto& s : rows)
      if (s.t_s >= from_s && s.t_s <= to_s) out.push_back(s);
    EXPECT_GE(out.size(), at_least) << "statuses between " << from_s << " and " << to_s << " s";
    return out;
  }
  static std::size_t posesBetween(double from_s, double to_s) {
    std::size_t n = 0;
    for (const auto& pose : trajectory_) n += pose.stamp_s >= from_s && pose.stamp_s < to_s ? 1 : 0;
    return n;
  }
  /// Both reports, the log's and the topic's.
  template <typename Check>
  static void inBoth(double from_s, double to_s, Check check, std::size_t at_least = 2) {
    for (const auto* rows : {&log_, &topic_})
      for (const auto& s : between(*rows, from_s, to_s, at_least)) check(s, rows == &log_ ? "status log" : "boat_status topic");
  }

  static fs::path run_;
  static std::unique_ptr<dataset::PassDataset> pass_;
  static std::vector<Status> log_, topic_;
  static Trajectory trajectory_;
  static std::string log_text_, load_error_;
};

fs::path onboard_Faults::run_;
std::unique_ptr<dataset::PassDataset> onboard_Faults::pass_;
std::vector<Status> onboard_Faults::log_, onboard_Faults::topic_;
Trajectory onboard_Faults::trajectory_;
std::string onboard_Faults::log_text_, onboard_Faults::load_error_;

TEST_F(onboard_Faults, LidarSilentIsGnssOnlyThenTrackingResumes) {
  inBoth(21.0, 23.5, [](const Status& s, const char* where) {
    EXPECT_EQ(s.mode, "gnss_only") << where << " at " << s.t_s << " s";
    EXPECT_TRUE(s.faults & rivermap_msg_FAULT_LIDAR_SILENT) << where << " at " << s.t_s << " s";
  });
  // From 25.0 to 27.9 s: tracking again since 24.4 s, the GNSS silence from 28 s. Windows of 2.5 s or more:
  // a status a second by the host clock and the data time lagging it by 0-0.1 s put one or two into 2 s
  // (measured: one, in CI, between 25.5 and 27.5 s).
  inBoth(25.0, 27.9, [](const Status& s, const char* where) {
    EXPECT_EQ(s.mode, "outdoor") << where << " at " << s.t_s << " s";
    EXPECT_FALSE(s.faults & rivermap_msg_FAULT_LIDAR_SILENT) << where << " at " << s.t_s << " s";
  });
  EXPECT_EQ(posesBetween(20.2, 24.0), 0u) << "no sweep, no LiDAR pose";
  EXPECT_NE(log_text_.find("boat-1: gnss_only, faults lidar_silent"), std::string::npos) << "the journal line of the change";
  EXPECT_GE(posesBetween(24.5, 27.5), 28u) << "tracking again within half a second, without a restart";
}

TEST_F(onboard_Faults, GnssLostIsOdometryCorrectedByTheShore) {
  inBoth(29.5, 35.5, [](const Status& s, const char* where) {
    EXPECT_EQ(s.mode, "indoor") << where << " at " << s.t_s << " s";
    EXPECT_TRUE(s.faults & rivermap_msg_FAULT_GNSS_SILENT) << where << " at " << s.t_s << " s";
  });
  EXPECT_NE(log_text_.find("boat-1: indoor, faults gnss_silent"), std::string::npos) << "the journal line of the change";
  EXPECT_GE(posesBetween(28.5, 36.0), 70u) << "the odometry keeps placing sweeps";
  // request_id,scan_stamp_s,latency_ms,server_ms,status,verdict,...
  const double start_s = pass_->manifest().start_stamp_s;
  std::size_t applied = 0;
  for (const auto& r : readCsv(run_ / "boat-1.tum.corrections.csv"))
    applied += std::stod(r[1]) - start_s > 28.5 && std::stod(r[1]) - start_s < 36.0 && r[5] == "applied" ? 1 : 0;
  EXPECT_GE(applied, 2u) << "shore corrections applied while the GNSS was silent";
  inBoth(37.2, 39.85, [](const Status& s, const char* where) {  // outdoor from 36.7 s; 39.9 s is the last data before 40 s
    EXPECT_EQ(s.mode, "outdoor") << where << " at " << s.t_s << " s";
    EXPECT_FALSE(s.faults & rivermap_msg_FAULT_GNSS_SILENT) << where << " at " << s.t_s << " s";
  });
}

TEST_F(onboard_Faults, BothSilentIsLost) {
  // Nothing arrives, so the data time stands still at the last epoch or sweep before 40 s.
  const auto lost = [](const std::vector<Status>& rows) {
    std::vector<Status> out;
    for (const auto& s : rows)
      if (s.mode == "lost" && s.t_s < 46.0) out.push_back(s);
    return out;
  };
  for (const auto* rows : {&log_, &topic_}) {
    const auto statuses = lost(*rows);
    EXPECT_GE(statuses.size(), 2u) << (rows == &log_ ? "status log" : "boat_status topic") << ": LOST for 2 s or more";
    for (const auto& s : statuses) {
      EXPECT_NEAR(s.t_s, 39.9, 0.3);
      EXPECT_EQ(s.faults & (rivermap_msg_FAULT_LIDAR_SILENT | rivermap_msg_FAULT_GNSS_SILENT),
                rivermap_msg_FAULT_LIDAR_SILENT | rivermap_msg_FAULT_GNSS_SILENT);
    }
  }
  EXPECT_TRUE(std::regex_search(log_text_, std::regex(R"(boat-1: lost, faults lidar_silent,gnss_silent)"))) << log_text_;
  inBoth(44.0, 46.5, [](const Status& s, const char* where) { EXPECT_EQ(s.mode, "outdoor") << where << " at " << s.t_s << " s"; });
  EXPECT_GE(posesBetween(43.5, 46.5), 25u);
}

TEST_F(onboard_Faults, PacketLossAndReorderingKeepTracking) {
  const std::regex line(R"(vlp32c (\d+) sweeps \((\d+) dropped\), (\d+) packets \((\d+) lost, (\d+) out of order\))");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log_text_, m, line)) << log_text_;
  const double received = std::stod(m[3]), lost = std::stod(m[4]), reordered = std::stod(m[5]);
  EXPECT_NEAR(lost / (received + lost), 0.05, 0.01) << "5 % dropped by the replay, each counted once";
  EXPECT_GT(reordered, 0.01 * received);
  for (const auto& s : between(log_, 15.0, 19.5)) EXPECT_NEAR(s.packet_loss, 0.05, 0.01) << s.t_s;
  // Outside the silences every sweep is placed: 3 - 20, 24 - 40, 43 - 53 s at 10 Hz, less the restarts.
  EXPECT_GE(trajectory_.size(), 0.97 * (17 + 16 + 10) * 10);
  const auto report = eval::evaluate(pass_->lidarGroundTruth("vlp32c"), io::readTum(run_ / "boat-1.tum"), pass_->labels());
  // Measured 2026-12-20: 0.028 and 0.031 m over the faulted 50 s (rivermap-eval on faults/boat-1.tum).
  EXPECT_LT(report.sections.front().ate.horizontal_m.rmse, 0.05);
}

TEST_F(onboard_Faults, ClockJumpIsDetectedAndReported) {
  inBoth(44.0, 46.5, [](const Status& s, const char* where) {
    EXPECT_EQ(s.clock_jumps, 0u) << where << " at " << s.t_s << " s";
    EXPECT_FALSE(s.faults & rivermap_msg_FAULT_CLOCK_JUMP) << where;
  });
  inBoth(47.8, 52.8, [](const Status& s, const char* where) {
    EXPECT_EQ(s.clock_jumps, 1u) << where << " at " << s.t_s << " s";
    EXPECT_TRUE(s.faults & rivermap_msg_FAULT_CLOCK_JUMP) << where << " at " << s.t_s << " s";
  });
  EXPECT_TRUE(std::regex_search(log_text_, std::regex(R"(boat-1: \w+, faults [a-z_,]*clock_jump)"))) << log_text_;
  EXPECT_TRUE(std::regex_search(log_text_, std::regex(R"(vlp32c .*clock PPS-locked, 1 jumps)"))) << log_text_;
  EXPECT_TRUE(std::regex_search(log_text_, std::regex(R"(vlp16 .*clock PPS-locked, 0 jumps)"))) << log_text_;
  for (std::size_t i = 1; i < trajectory_.size(); ++i)
    ASSERT_GT(trajectory_[i].stamp_s, trajectory_[i - 1].stamp_s) << "the trajectory goes back in time at pose " << i;
  EXPECT_GE(posesBetween(47.5, 52.8), 48u) << "the jump is taken out: sweeps keep the GNSS epochs' timeline";
}

}  // namespace
}  // namespace rivermap::onboard
