// The hot path: once its streams have started, adding a datagram or a line allocates nothing (counted by
// replacing the global operator new in this test program). How fast it is belongs in a benchmark, not here.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "client/recording/recorder.hpp"
#include "tests/recording/recording_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* memory = std::malloc(size ? size : 1)) return memory;
  throw std::bad_alloc();
}
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }

namespace rivermap::recording {
namespace {

using namespace test;

class recording_hot_path : public rivermap::test::TempDirTest {};

TEST_F(recording_hot_path, AddingRecordsAllocatesNothingOnceTheStreamsHaveStarted) {
  RecorderSettings settings;
  settings.folder = path("rec");
  Recorder recorder(settings);
  const Datagram data = packet(0, kStart_s), position = packet(9, kStart_s);
  velodyne::UdpEndpoints data_ports, position_ports;
  position_ports.source_port = position_ports.destination_port = 8308;
  const std::string port = "port", starboard = "starboard", gnss = "gnss";
  const std::string_view line = "$GPRMC,010000.00,A,3541.4219,N,13947.9361,E,15.6,80.5,020424,,,R*63\r\n";
  const auto send = [&](int i) {
    const double stamp_s = kStart_s + i / 3000.0;  // 1500 packets/s per LiDAR
    for (const std::string* lidar : {&port, &starboard}) {
      const Datagram& d = i % 100 == 99 ? position : data;
      recorder.addLidarPacket(*lidar, stamp_s, i % 100 == 99 ? position_ports : data_ports, d.payload.data(),
                              d.payload.size());
    }
    if (i % 150 == 0) recorder.addNmea(gnss, stamp_s, line);  // 10 Hz
  };
  for (int i = 0; i < 200; ++i) send(i);  // starts the streams and grows their buffers
  const std::size_t before = g_allocations.load();
  for (int i = 200; i < 30000; ++i) send(i);  // 10 s of two LiDARs: no rotation
  EXPECT_EQ(g_allocations.load() - before, 0u);
  auto probe = std::make_unique<int>(1);  // the counter does count
  EXPECT_GT(g_allocations.load() - before, 0u);
  recorder.close();
  const RecorderStats stats = recorder.stats();
  ASSERT_EQ(stats.streams.size(), 3u);
  EXPECT_EQ(stats.streams[0].records, 30000u);
  EXPECT_EQ(stats.streams[0].files_closed, 1u);
  EXPECT_EQ(stats.streams[2].records, 200u);
  EXPECT_EQ(stats.budget.used_bytes, folderBytes(settings.folder));
}

}  // namespace
}  // namespace rivermap::recording
