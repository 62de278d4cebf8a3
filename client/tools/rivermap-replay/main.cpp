// rivermap-replay: plays a pass folder's recorded sensor streams as live ones, so that an onboard client reading
// live sensors cannot tell it from a boat. The plan goes to stderr, the summary to stdout; bad input exits 1
// with a message naming the file, field or option.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "client/replay/replay_report.hpp"
#include "client/replay/replay_session.hpp"
#include "shared/core/input_error.hpp"

namespace {

using namespace rivermap;
using namespace rivermap::replay;

constexpr const char* kDescription = R"(rivermap-replay: a pass folder's sensor streams, played live.

Each LiDAR kept as a Velodyne capture (manifest `capture`, rivermap-sim --lidar-format capture) is sent as UDP
datagrams, data and position packets, to --host on the manifest's ports (+ --port-offset), paced by the pcap
record stamps; --lidar plays a capture file of any recording (every 1206-byte datagram in it is data, every
512-byte one a position packet). The GNSS log's NMEA lines (each ended by CR LF) go at their own times of day
into a pseudo-terminal (--nmea-pty PATH: PATH becomes a symlink to its slave, a serial port for the client,
removed at exit) and/or over UDP (--nmea-udp). All streams are merged in time order, on absolute deadlines of
the monotonic clock, at --rate times real time.

Times: stream time is the recordings' own (UTC for a pass); playback time 0 is the earliest first stamp of all
streams plus --from. --duration, --lidar-silence, --gnss-silence and --clock-jump are in playback seconds.
Faults are drawn from --seed: the same seed gives the same faults. --loops N plays the streams N times, each
loop one span later (soak runs of a live client: an hour from a short pass).

Exit: 0 when everything was sent, 1 bad input, 2 some datagrams or lines could not be sent, 3 stopped by
SIGINT / SIGTERM (the summary is printed and the pty symlink removed in every case).

Examples:
  rivermap-replay out/tiny/survey --nmea-pty /tmp/gnss0 --start-after 2
  rivermap-replay out/tiny/survey --port-offset 10 --drop 0.05 --lidar-silence vlp16:30:35 --seed 3
  rivermap-replay --lidar vlp16=vlp16.pcap:2368 --rate 0.5
  rivermap-replay out/tiny/survey --nmea-pty /tmp/gnss0 --loops 23
)";

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

// Without SA_RESTART, so that a sleep is cut short at once.
void handleStopSignals() {
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

struct Specs {
  std::vector<std::string> lidars, lidar_silences, gnss_silences, clock_jumps;
  std::string nmea_udp;
  double gnss_latency_ms = 0.0;
};

void addOptions(CLI::App& app, ReplayConfig& c, Specs& s) {
  app.add_option("pass", c.pass, "pass folder (manifest.json); optional with --lidar / --nmea");
  app.add_option("--lidar", s.lidars,
                 "NAME=FILE.pcap:DATA_PORT[:POSITION_PORT] (default DATA_PORT+5940), once per capture");
  app.add_option("--skip-lidar", c.skip_lidars, "a LiDAR of the pass not to play (e.g. one kept as PCD sweeps)");
  app.add_option("--nmea", c.nmea_log, "NMEA log to play instead of the pass's gnss log");
  app.add_option("--nmea-pty", c.nmea_pty, "make PATH a symlink to a pty that gets the NMEA lines (a serial port)");
  app.add_option("--nmea-udp", s.nmea_udp, "HOST:PORT: also send each NMEA line as a UDP datagram");
  app.add_option("--gnss-latency-ms", s.gnss_latency_ms,
                 "send each NMEA line this long after its epoch's time, as a receiver does once it has computed the "
                 "epoch (50-150 ms on real receivers; 0: at the epoch's time)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--host", c.host, "where LiDAR packets go (IPv4 address or name; broadcast allowed)")
      ->capture_default_str();
  app.add_option("--port-offset", c.port_offset, "added to every LiDAR port (several boats on one machine)");
  app.add_option("--rate", c.play.rate, "times real time (4: four times faster)")->capture_default_str();
  app.add_option("--start-after", c.play.start_after_s, "wait this long before sending, for the client to come up [s]");
  app.add_option("--from", c.play.from_s, "skip the first seconds of stream time [s]");
  app.add_option("--duration", c.play.duration_s, "stop after this much stream time [s]");
  app.add_option("--loops", c.loops,
                 "play everything N times back to back on a clock that runs on (packet stamps and NMEA times moved; "
                 "the boat jumps back to the start)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--align-starts", c.play.align_starts, "start every stream at once (recordings on unrelated clocks)");
  app.add_option("--seed", c.faults.seed, "seed of the random faults")->capture_default_str();
  app.add_option("--drop", c.faults.drop_fraction, "drop this fraction of LiDAR data packets at random [0..1]");
  app.add_option("--reorder", c.faults.reorder_probability,
                 "swap a data packet with the next one with this probability");
  app.add_option("--lidar-silence", s.lidar_silences,
                 "NAME:FROM:TO: nothing from that LiDAR in [FROM, TO) [playback s]");
  app.add_option("--gnss-silence", s.gnss_silences, "FROM:TO: no NMEA line in [FROM, TO) [playback s]");
  app.add_option("--clock-jump", s.clock_jumps,
                 "NAME:AT:SECONDS: from AT on, that LiDAR's packet stamps (us past the hour) jump by SECONDS");
}

void applySpecs(const Specs& s, ReplayConfig& c) {
  for (const auto& spec : s.lidars) c.lidar_files.push_back(parseLidarFileSpec(spec));
  for (const auto& spec : s.lidar_silences) c.faults.silences.push_back(parseLidarSilence(spec));
  for (const auto& spec : s.gnss_silences) c.faults.silences.push_back(parseGnssSilence(spec));
  for (const auto& spec : s.clock_jumps) c.faults.clock_jumps.push_back(parseClockJump(spec));
  if (!s.nmea_udp.empty()) c.nmea_udp = parseHostPort(s.nmea_udp, "--nmea-udp");
  c.gnss_latency_s = s.gnss_latency_ms * 1e-3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "rivermap-replay");
  ReplayConfig config;
  Specs specs;
  bool quiet = false;
  addOptions(app, config, specs);
  app.add_flag("-q,--quiet", quiet, "no plan on stderr");
  CLI11_PARSE(app, argc, argv);
  handleStopSignals();
  try {
    applySpecs(specs, config);
    ReplaySession session(config);
    if (!quiet)
      for (const auto& line : session.plan()) std::fprintf(stderr, "rivermap-replay: %s\n", line.c_str());
    const PlayReport report = session.play(g_stop);
    writeReport(std::cout, report, config.play.rate, session.pty());
    return exitCodeOf(report);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-replay: error: %s\n", error.what());
    return 1;
  }
}
