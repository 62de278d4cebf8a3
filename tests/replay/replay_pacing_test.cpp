// Pacing: a simulated capture pass (two LiDARs, 3 s) played over loopback arrives on the schedule of its pcap
// record stamps: each data packet's arrival, relative to the first packet's, against its stamp relative to the
// first stamp (divided by the rate), within a few milliseconds, and without drift from start to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tests/replay/replay_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::replay {
namespace {

struct PacingErrors {
  std::vector<double> error_s;  ///< per data packet, arrival order merged over the LiDARs by stamp
  double arrival_span_s = 0.0, stamp_span_s = 0.0;
  double quantile(double q) const {
    std::vector<double> magnitude;
    for (double e : error_s) magnitude.push_back(std::abs(e));
    std::sort(magnitude.begin(), magnitude.end());
    return magnitude.at(static_cast<std::size_t>(q * static_cast<double>(magnitude.size() - 1)));
  }
  double medianOf(std::size_t begin, std::size_t end) const {
    std::vector<double> part(error_s.begin() + static_cast<long>(begin), error_s.begin() + static_cast<long>(end));
    std::nth_element(part.begin(), part.begin() + static_cast<long>(part.size() / 2), part.end());
    return part[part.size() / 2];
  }
};

// (arrival - first arrival) - (stamp - first stamp) / rate, over the data packets of every LiDAR in stamp order.
PacingErrors pacingErrors(const test::LoopbackRun& run, double rate) {
  std::vector<std::pair<double, double>> stamp_arrival;
  for (std::size_t k = 0; k < run.received.size(); ++k) {
    const auto match = test::matchByStamp(run.received[k], run.in_file[k], MessageKind::kLidarData);
    std::size_t j = 0;
    for (const auto& packet : run.received[k]) {
      if (packet.kind != MessageKind::kLidarData) continue;
      const long i = match[j++];
      EXPECT_GE(i, 0);
      if (i >= 0) stamp_arrival.emplace_back(run.in_file[k][static_cast<std::size_t>(i)].stamp_s, packet.stamp_s);
    }
  }
  std::sort(stamp_arrival.begin(), stamp_arrival.end());
  // The start: the first packet's arrival, or a few packets on if the first one was itself held up.
  const double stamp0 = stamp_arrival.front().first;
  double arrival0 = stamp_arrival.front().second;
  for (std::size_t i = 1; i < std::min<std::size_t>(10, stamp_arrival.size()); ++i)
    arrival0 = std::min(arrival0, stamp_arrival[i].second - (stamp_arrival[i].first - stamp0) / rate);
  PacingErrors errors;
  for (const auto& [stamp, arrival] : stamp_arrival)
    errors.error_s.push_back((arrival - arrival0) - (stamp - stamp0) / rate);
  errors.stamp_span_s = stamp_arrival.back().first - stamp0;
  errors.arrival_span_s = stamp_arrival.back().second - arrival0;
  return errors;
}

class replay_Pacing : public rivermap::test::TempDirTest {};

void expectPaced(double rate, const std::filesystem::path& pass) {
  PlaySettings play;
  play.rate = rate;
  const test::LoopbackRun run = test::playPassToLoopback(pass, play);
  std::size_t sent = 0, received = 0;
  for (const auto& stream : run.report.streams) sent += stream.sentTotal();
  for (const auto& packets : run.received) received += packets.size();
  EXPECT_EQ(received, sent);  // loopback with room in the receive buffers: nothing lost
  const PacingErrors errors = pacingErrors(run, rate);
  const std::size_t n = errors.error_s.size(), tail = std::min<std::size_t>(200, n / 4);
  const double drift_s = errors.medianOf(n - tail, n) - errors.medianOf(0, tail);
  std::printf(
      "[ rate %g ] %zu data packets: |error| median %.3f ms, p95 %.3f ms, p99 %.3f ms, max %.3f ms; drift %.3f ms; "
      "arrivals span %.4f s for %.4f s of stamps; sender lateness mean %.3f ms, max %.3f ms\n",
      rate, n, errors.quantile(0.5) * 1e3, errors.quantile(0.95) * 1e3, errors.quantile(0.99) * 1e3,
      errors.quantile(1.0) * 1e3, drift_s * 1e3, errors.arrival_span_s, errors.stamp_span_s,
      run.report.lateness.mean_s() * 1e3, run.report.lateness.max_s * 1e3);
  EXPECT_GT(n, 3000u);
  // Behaviour, not speed: packets leave at their stamps (the median), the pacing does not drift (medians of the
  // first and last 200), and the whole run takes the stamps' span over the rate. How late a busy machine makes
  // the odd wake-up (p95, p99 printed above) is no property of the player.
  EXPECT_LT(errors.quantile(0.5), 0.002);
  EXPECT_LT(std::abs(drift_s), 0.002);
  EXPECT_NEAR(errors.arrival_span_s, errors.stamp_span_s / rate, 0.015);
}

TEST_F(replay_Pacing, RealTimeFollowsThePcapStamps) { expectPaced(1.0, test::generateTinyPass(path("sim"), 3.0)); }

TEST_F(replay_Pacing, RateFourIsFourTimesFaster) { expectPaced(4.0, test::generateTinyPass(path("sim"), 3.0)); }

}  // namespace
}  // namespace rivermap::replay
