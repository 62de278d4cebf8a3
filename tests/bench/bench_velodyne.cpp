// bench_velodyne: Velodyne decoding throughput on the real VLP-16 captures, against the sensor's own packet
// rate and against PCL's VLPGrabber on the same packets in the same process.
//   rivermap, in memory: packets already in RAM -> sweeps (the decoder alone, one thread)
//   rivermap, pcap file: libpcap reading + sorting + decoding -> sweeps (one thread)
//   PCL VLPGrabber:      its pcap reader thread + its decoding thread -> sweep callbacks
// The captures' data packets are repeated to --packets and written to one temporary pcap whose records all
// carry the same time: VLPGrabber sleeps for the gaps between record times (a real-time replay), so equal times
// make it run flat out. Allocator: glibc malloc with default settings (no tcmalloc/jemalloc, no mallopt).
#include <CLI/CLI.hpp>
#include <pcap/pcap.h>
#include <pcl/io/vlp_grabber.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "shared/velodyne/velodyne_capture.hpp"

namespace {

using namespace rivermap::velodyne;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

struct Frame {
  std::vector<std::uint8_t> bytes;  ///< the whole Ethernet frame
  std::size_t payload_offset = 0;
};

// The data-port frames of a capture, as recorded.
std::vector<Frame> dataFrames(const std::string& path) {
  char error[PCAP_ERRBUF_SIZE];
  pcap_t* pcap = pcap_open_offline(path.c_str(), error);
  if (!pcap) throw std::runtime_error(error);
  std::vector<Frame> frames;
  pcap_pkthdr* header = nullptr;
  const u_char* data = nullptr;
  while (pcap_next_ex(pcap, &header, &data) == 1) {
    if (header->caplen != 42 + kDataPacketSize) continue;  // Ethernet + IPv4 + UDP + 1206
    if (((data[36] << 8) | data[37]) != kDataPort) continue;
    frames.push_back({std::vector<std::uint8_t>(data, data + header->caplen), 42});
  }
  pcap_close(pcap);
  return frames;
}

void writeFlatCapture(const fs::path& path, const std::vector<Frame>& frames, std::size_t packets) {
  pcap_t* dead = pcap_open_dead(DLT_EN10MB, 65535);
  pcap_dumper_t* dumper = pcap_dump_open(dead, path.c_str());
  for (std::size_t i = 0; i < packets; ++i) {
    const Frame& f = frames[i % frames.size()];
    pcap_pkthdr header{};
    header.ts.tv_sec = 1500000000;
    header.caplen = header.len = static_cast<bpf_u_int32>(f.bytes.size());
    pcap_dump(reinterpret_cast<u_char*>(dumper), &header, f.bytes.data());
  }
  pcap_dump_close(dumper);
  pcap_close(dead);
}

struct Row {
  std::string name;
  std::size_t packets = 0, sweeps = 0, points = 0;
  double seconds = 0;
  double rate() const { return static_cast<double>(packets) / seconds; }
};

Row inMemory(const std::vector<Frame>& frames, std::size_t packets, const VelodyneCalibration& calibration) {
  VelodyneDecoder decoder(VelodyneModel::kVlp16, calibration);
  std::vector<Sweep> sweeps;
  Row row{"rivermap, in memory", packets};
  const auto start = Clock::now();
  for (std::size_t i = 0; i < packets; ++i) {
    const Frame& f = frames[i % frames.size()];
    decoder.addPacket(f.bytes.data() + f.payload_offset, kDataPacketSize, static_cast<double>(i) * 1.327e-3, sweeps);
    for (const auto& sweep : sweeps) row.points += sweep.cloud.size(), ++row.sweeps;
    sweeps.clear();
  }
  decoder.finish(sweeps);
  row.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return row;
}

Row fromPcap(const fs::path& capture, std::size_t packets, const VelodyneCalibration& calibration) {
  Row row{"rivermap, pcap file", packets};
  const auto start = Clock::now();
  CaptureOptions options;
  decodeVelodyneCapture(capture, VelodyneModel::kVlp16, calibration, options, [&](Sweep&& sweep) {
    row.points += sweep.cloud.size();
    ++row.sweeps;
  });
  row.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return row;
}

// VLPGrabber starts a sweep at every decrease of the azimuth, so the splices where the repeated captures
// restart count too: time from start() to its last sweep callback, once no more come (0.5 s of quiet). The
// packets after that last sweep (less than one turn) are not in the time, which flatters PCL slightly.
Row pclGrabber(const fs::path& capture, std::size_t packets) {
  Row row{"PCL VLPGrabber, pcap file", packets};
  std::atomic<std::size_t> sweeps{0}, points{0};
  std::atomic<Clock::rep> last_callback{0};
  pcl::VLPGrabber grabber(capture.string());
  std::function<pcl::HDLGrabber::sig_cb_velodyne_hdl_sweep_point_cloud_xyzi> on_sweep =
      [&](const pcl::PointCloud<pcl::PointXYZI>::ConstPtr& cloud) {
        points += cloud->size();
        ++sweeps;
        last_callback = Clock::now().time_since_epoch().count();
      };
  grabber.registerCallback(on_sweep);
  const auto start = Clock::now();
  grabber.start();
  for (std::size_t seen = 0;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    if (sweeps == seen && seen > 0) break;
    seen = sweeps;
    if (Clock::now() - start > std::chrono::seconds(120)) break;
  }
  grabber.stop();
  row.seconds = std::chrono::duration<double>(Clock::duration(last_callback.load()) - start.time_since_epoch()).count();
  row.sweeps = sweeps;
  row.points = points;
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("bench_velodyne: Velodyne decoder packets/s vs the VLP-16's packet rate and PCL's VLPGrabber");
  std::size_t packets = 30000;
  std::string data_dir = RIVERMAP_REAL_DATA_DIR;
  int runs = 3;
  app.add_option("--runs", runs, "runs of each decoder; the best time is shown")->check(CLI::PositiveNumber);
  app.add_option("--packets", packets, "data packets to decode (repeating the captures' 168)");
  app.add_option("--data", data_dir, "real-data folder (velodyne/vlp16_example.pcap, vlp16_b.pcap, params/)");
  CLI11_PARSE(app, argc, argv);
  try {
    const std::string velodyne = data_dir + "/velodyne/";
    auto frames = dataFrames(velodyne + "vlp16_example.pcap");
    const auto more = dataFrames(velodyne + "vlp16_b.pcap");
    frames.insert(frames.end(), more.begin(), more.end());
    const auto calibration = readVelodyneCalibration(velodyne + "params/VLP16db.yaml", VelodyneModel::kVlp16);
    const fs::path capture = fs::temp_directory_path() / ("bench_velodyne_" + std::to_string(::getpid()) + ".pcap");
    writeFlatCapture(capture, frames, packets);

    // Best of --runs for each: the machine may be busy with other work.
    Row memory, file, pcl;
    for (int run = 0; run < runs; ++run) {
      const Row m = inMemory(frames, packets, calibration), f = fromPcap(capture, packets, calibration), p = pclGrabber(capture, packets);
      if (run == 0 || m.seconds < memory.seconds) memory = m;
      if (run == 0 || f.seconds < file.seconds) file = f;
      if (run == 0 || p.seconds < pcl.seconds) pcl = p;
    }
    fs::remove(capture);

    const double single_hz = packetRate_hz(VelodyneModel::kVlp16, false), dual_hz = packetRate_hz(VelodyneModel::kVlp16, true);
    std::printf("Velodyne VLP-16 decoding, %zu data packets from vlp16_example.pcap + vlp16_b.pcap (repeated)\n", packets);
    std::printf("allocator: glibc malloc, default settings; rivermap on one thread, VLPGrabber on its two; best of %d\n\n", runs);
    std::printf("%-28s %9s %8s %10s %11s %12s %10s %9s\n", "decoder", "packets", "sweeps", "time [s]", "packets/s",
                "x single", "x dual", "vs PCL");
    std::printf("%-28s %9s %8s %10s %11s %12.0f %10.0f %9s\n", "(VLP-16 sends, packets/s)", "", "", "", "", single_hz,
                dual_hz, "");
    for (const Row* row : {&memory, &file, &pcl}) {
      std::printf("%-28s %9zu %8zu %10.4f %11.0f %12.1f %10.1f %8.2fx\n", row->name.c_str(), row->packets, row->sweeps,
                  row->seconds, row->rate(), row->rate() / single_hz, row->rate() / dual_hz, row->rate() / pcl.rate());
    }
    std::printf("\npoints: rivermap %zu (all sweeps), VLPGrabber %zu (its sweeps also split where the captures restart,"
                " and the last one is never emitted)\n", file.points, pcl.points);
    return memory.sweeps > 0 && pcl.sweeps > 0 && pcl.points <= file.points ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 1;
  }
}
