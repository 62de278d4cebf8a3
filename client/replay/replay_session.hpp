#pragma once
// One run of rivermap-replay: a pass folder's captures and GNSS log (or capture files and a log named on the
// command line) opened as streams, with their sinks (UDP to the LiDAR ports, a pty and/or UDP for the NMEA
// lines), played once by a StreamPlayer. Sinks live as long as the session: the pty's symlink goes with it.
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "client/replay/fault_settings.hpp"
#include "client/replay/looped_stream.hpp"
#include "client/replay/pty_sink.hpp"
#include "client/replay/replay_options.hpp"
#include "client/replay/replay_sources.hpp"
#include "client/replay/stream_player.hpp"

namespace rivermap::replay {

struct ReplayConfig {
  std::filesystem::path pass;            ///< pass folder; empty: only lidar_files and nmea_log
  std::vector<LidarSource> lidar_files;  ///< --lidar, beside the pass's captures
  std::vector<std::string> skip_lidars;  ///< LiDARs of the pass not played
  std::filesystem::path nmea_log;        ///< instead of the pass's log; "" = the pass's
  std::string host = "127.0.0.1";        ///< where LiDAR packets go
  int port_offset = 0;                   ///< added to every LiDAR port
  std::filesystem::path nmea_pty;        ///< symlink to a pty that gets the NMEA lines; "" = none
  std::optional<HostPort> nmea_udp;      ///< UDP destination of the NMEA lines
  double gnss_latency_s = 0.0;           ///< the NMEA lines go out this long after their epoch
  PlaySettings play;
  FaultSettings faults;
  std::size_t loops = 1;                 ///< play everything this many times on a clock that runs on
};

class ReplaySession {
 public:
  /// Opens every input and sink. Throws InputError naming the file, field or option that is wrong.
  explicit ReplaySession(const ReplayConfig& config);
  ~ReplaySession();

  /// One line per stream: what is played, from where, to where.
  const std::vector<std::string>& plan() const { return plan_; }
  /// Plays once (StreamPlayer::play).
  PlayReport play(const std::atomic<bool>& stop) { return player_->play(stop); }
  /// The pty sink, when there is one (its slave path, what readers missed).
  const PtySink* pty() const { return pty_; }

 private:
  /// Between a loop's last message and the next loop's first (then rounded up to a whole second) [s].
  static constexpr double kLoopGap_s = 0.2;
  void addLidars(std::vector<LidarSource> lidars, const ReplayConfig& config, std::vector<PlayedStream>& streams,
                 std::vector<LoopedStream::Opener>& openers);
  void addGnss(const std::filesystem::path& log, const ReplayConfig& config, std::vector<PlayedStream>& streams,
               std::vector<LoopedStream::Opener>& openers);
  void openStreams(std::size_t loops, std::vector<PlayedStream>& streams, const std::vector<LoopedStream::Opener>& openers);

  std::vector<std::unique_ptr<MessageSink>> sinks_;  ///< before player_: destroyed after it
  PtySink* pty_ = nullptr;
  std::vector<std::string> plan_;
  std::unique_ptr<StreamPlayer> player_;
};

}  // namespace rivermap::replay
