// Faults on the wire: a simulated capture pass (two LiDARs, 3 s) played at twice real time over loopback with
// --drop, --lidar-silence, --clock-jump and --reorder, checked packet by packet against the capture files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "client/replay/fault_filter.hpp"
#include "shared/velodyne/velodyne_model.hpp"
#include "tests/replay/replay_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::replay {
namespace {

class replay_LiveFaults : public rivermap::test::TempDirTest {
 protected:
  test::LoopbackRun play(const FaultSettings& faults, double rate = 2.0) {
    PlaySettings settings;
    settings.rate = rate;
    return test::playPassToLoopback(test::generateTinyPass(path("sim"), 3.0), settings, faults);
  }
  static std::size_t count(const std::vector<test::Packet>& packets, MessageKind kind) {
    return static_cast<std::size_t>(
        std::count_if(packets.begin(), packets.end(), [&](const auto& p) { return p.kind == kind; }));
  }
  static double origin_s(const test::LoopbackRun& run) {
    return std::min(run.in_file[0].front().stamp_s, run.in_file[1].front().stamp_s);
  }
  static std::size_t lidar(const test::LoopbackRun& run, const std::string& name) {
    return static_cast<std::size_t>(std::find(run.names.begin(), run.names.end(), name) - run.names.begin());
  }
};

TEST_F(replay_LiveFaults, DropLosesAboutTheFractionOfDataPackets) {
  FaultSettings faults;
  faults.drop_fraction = 0.05;
  faults.seed = 7;
  const auto run = play(faults);
  std::size_t total = 0, arrived = 0, dropped = 0;
  for (std::size_t k = 0; k < run.names.size(); ++k) {
    total += count(run.in_file[k], MessageKind::kLidarData);
    arrived += count(run.received[k], MessageKind::kLidarData);
    dropped += run.report.streams[k].dropped;
    EXPECT_EQ(count(run.received[k], MessageKind::kLidarPosition), count(run.in_file[k], MessageKind::kLidarPosition));
    for (long match : test::matchByStamp(run.received[k], run.in_file[k], MessageKind::kLidarData)) ASSERT_GE(match, 0);
  }
  EXPECT_EQ(arrived + dropped, total);  // what was not dropped arrived, unchanged
  const double n = static_cast<double>(total), sigma = std::sqrt(n * 0.05 * 0.95);
  std::printf("[ drop 0.05 ] %zu of %zu data packets arrived: %.4f dropped (binomial sigma %.4f)\n", arrived, total,
              static_cast<double>(dropped) / n, sigma / n);
  EXPECT_GT(total, 5000u);
  EXPECT_NEAR(static_cast<double>(dropped), 0.05 * n, 4.5 * sigma);
}

TEST_F(replay_LiveFaults, LidarSilenceLeavesAGapOfItsLength) {
  FaultSettings faults;
  faults.silences.push_back({"vlp16", 1.0, 1.5});
  const double rate = 2.0;
  const auto run = play(faults, rate);
  const std::size_t k = lidar(run, "vlp16"), other = 1 - k;
  EXPECT_EQ(run.received[other].size(), run.in_file[other].size());  // the other LiDAR is not silenced
  const auto match = test::matchByStamp(run.received[k], run.in_file[k], MessageKind::kLidarData);
  std::vector<std::pair<double, double>> stamp_arrival;  // data packets, playback time of the stamp
  for (std::size_t i = 0, j = 0; i < run.received[k].size(); ++i)
    if (run.received[k][i].kind == MessageKind::kLidarData)
      stamp_arrival.emplace_back(run.in_file[k][static_cast<std::size_t>(match[j++])].stamp_s - origin_s(run),
                                 run.received[k][i].stamp_s);
  std::size_t widest = 0;
  for (std::size_t i = 1; i < stamp_arrival.size(); ++i)
    if (stamp_arrival[i].first - stamp_arrival[i - 1].first >
        stamp_arrival[widest + 1].first - stamp_arrival[widest].first)
      widest = i - 1;
  const double before_s = stamp_arrival[widest].first, after_s = stamp_arrival[widest + 1].first;
  const double arrival_gap_s = stamp_arrival[widest + 1].second - stamp_arrival[widest].second;
  const double period_s = 1.0 / velodyne::packetRate_hz(velodyne::VelodyneModel::kVlp16, false);
  std::printf(
      "[ silence vlp16 1.0 .. 1.5 s ] last packet before at %.4f s, first after at %.4f s; arrivals %.4f s apart "
      "at rate %g\n",
      before_s, after_s, arrival_gap_s, rate);
  EXPECT_LT(before_s, 1.0);
  EXPECT_GT(before_s, 1.0 - period_s - 1e-4);
  EXPECT_GE(after_s, 1.5);
  EXPECT_LT(after_s, 1.5 + period_s + 1e-4);
  EXPECT_NEAR(arrival_gap_s, (after_s - before_s) / rate, 0.005);
  EXPECT_EQ(run.report.streams[k].silenced + run.received[k].size(), run.in_file[k].size());
}

TEST_F(replay_LiveFaults, ClockJumpMovesTheStampsFromTheRightPacketOn) {
  FaultSettings faults;
  faults.clock_jumps.push_back({"vlp16", 1.0, -2.0});  // the pass starts on the hour: wraps to 59:59
  const auto run = play(faults);
  const std::size_t k = lidar(run, "vlp16");
  std::size_t jumped = 0, wrapped = 0;
  for (const MessageKind kind : {MessageKind::kLidarData, MessageKind::kLidarPosition}) {
    std::vector<const test::Packet*> got, want;
    for (const auto& p : run.received[k])
      if (p.kind == kind) got.push_back(&p);
    for (const auto& p : run.in_file[k])
      if (p.kind == kind) want.push_back(&p);
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
      const bool after = want[i]->stamp_s - origin_s(run) >= 1.0;
      const std::uint32_t expected = after ? jumpedStamp_us(test::stampUs(*want[i]), -2.0) : test::stampUs(*want[i]);
      ASSERT_EQ(test::stampUs(*got[i]), expected)
          << "packet " << i << " at " << want[i]->stamp_s - origin_s(run) << " s";
      jumped += after ? 1 : 0;
      wrapped += expected > 3500000000u ? 1 : 0;
    }
  }
  std::printf("[ clock jump vlp16 at 1.0 s by -2.0 s ] %zu packets re-stamped, %zu of them wrapped past the hour\n",
              jumped, wrapped);
  EXPECT_EQ(run.report.streams[k].clock_jumped, jumped);
  EXPECT_GT(wrapped, 0u);
  EXPECT_EQ(run.report.streams[1 - k].clock_jumped, 0u);
}

TEST_F(replay_LiveFaults, ReorderSwapsNeighboursAndLosesNothing) {
  FaultSettings faults;
  faults.reorder_probability = 0.02;
  faults.seed = 3;
  const auto run = play(faults);
  for (std::size_t k = 0; k < run.names.size(); ++k) {
    const auto match = test::matchByStamp(run.received[k], run.in_file[k], MessageKind::kLidarData);
    std::size_t inversions = 0;
    for (std::size_t i = 1; i < match.size(); ++i) inversions += match[i] < match[i - 1] ? 1 : 0;
    std::vector<long> sorted = match;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());  // no packet twice
    EXPECT_EQ(match.size(), count(run.in_file[k], MessageKind::kLidarData));
    EXPECT_EQ(inversions, run.report.streams[k].swapped);
    EXPECT_NEAR(static_cast<double>(inversions), 0.02 * static_cast<double>(match.size()),
                0.012 * static_cast<double>(match.size()));
  }
}

}  // namespace
}  // namespace rivermap::replay
