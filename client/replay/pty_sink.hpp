#pragma once
// NMEA lines into a pseudo-terminal, so that a client opens it as the receiver's serial port: the pty's slave
// (raw, as a serial line) is reached through a symlink at a path of the caller's choice, removed again on
// destruction. As on a real serial line, what is sent while no one has the port open is lost (counted as
// unread), and a reader that falls a whole buffer behind loses lines (counted as overrun).
#include <cstddef>
#include <filesystem>
#include <string>

#include "client/replay/timed_message.hpp"

namespace rivermap::replay {

struct PtySinkStats {
  std::size_t written = 0;  ///< lines written while a reader had the port open
  std::size_t unread = 0;   ///< lines sent while no one had the port open
  std::size_t overrun = 0;  ///< lines that did not fit the reader's full buffer
};

class PtySink : public MessageSink {
 public:
  /// Creates the pty and the symlink `link` to its slave (replacing an older symlink). Throws InputError naming
  /// `link` when it exists and is no symlink or cannot be made; std::runtime_error when no pty can be opened.
  explicit PtySink(std::filesystem::path link);
  ~PtySink() override;
  PtySink(const PtySink&) = delete;
  PtySink& operator=(const PtySink&) = delete;

  /// Only a failing write of an open port is a failure; no reader and overruns are counted, as a line loses them.
  bool send(const TimedMessage& message) override;
  std::string describe() const override;
  const std::filesystem::path& slavePath() const { return slave_path_; }
  const PtySinkStats& stats() const { return stats_; }

 private:
  bool readerAttached() const;

  std::filesystem::path link_, slave_path_;
  int master_fd_ = -1;
  PtySinkStats stats_;
};

}  // namespace rivermap::replay
