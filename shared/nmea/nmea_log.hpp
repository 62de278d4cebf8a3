#pragma once
// Reading NMEA 0183 logs into one GnssFix per epoch.
//
// Epochs: the sentences that carry the same UTC time of day (GGA, GNS, RMC, GST, ZDA) belong to one epoch; a
// sentence with another time completes it. HDT has no time and joins the epoch in progress. The position and
// kind come from GGA, else GNS, else RMC, whatever their order in the epoch. An epoch without any of these
// three (only GST, HDT or ZDA) gives no fix.
//
// Dates: RMC (ddmmyy) or ZDA give the date of their epoch, also for the sentences that came before them in it.
// Later epochs carry the last date forward, rolling over to the next day when the time of day jumps back by
// more than 12 h. Epochs before the first date have a NaN stamp_s.
//
// Skipped, never fatal: blank lines and '#' comment lines (gpsd test logs) are only counted in `lines`.
// A sentence without a checksum, or with a wrong one, counts as bad_checksum (gpsd accepts some sentences
// without one; we do not, since a line cut short cannot then be told from a whole one). Sentence types we do
// not use (GSV, GSA, VTG, GLL, proprietary $P..., AIS !AIVDM, ...) count as unsupported. A sentence with a
// field we cannot read, without a time, or a line that is no sentence at all counts as malformed.
//
// No fix: kind kNone always comes with a NaN position and altitude, also when the receiver repeats its last
// position in a no-fix sentence; so does a satellite solution (GGA/GNS quality 1..5) from 0 satellites.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "shared/nmea/gnss_fix.hpp"
#include "shared/nmea/nmea_sentence.hpp"

namespace rivermap::nmea {

struct NmeaStats {
  size_t lines = 0, sentences_used = 0, bad_checksum = 0, malformed = 0, unsupported = 0;
};

class NmeaParser {
 public:
  /// Longer lines are malformed without being looked at (NMEA allows 82 characters; Trimble writes ~90).
  static constexpr size_t kMaxLineLength = 1024;
  /// How many problem descriptions problems() keeps.
  static constexpr size_t kMaxProblems = 20;

  /// Feeds one line (with or without its line ending); appends the fix of an epoch this line completes.
  void feed(std::string_view line, std::vector<GnssFix>& completed);
  /// Completes the epoch in progress, if any.
  void finish(std::vector<GnssFix>& completed);

  const NmeaStats& stats() const { return stats_; }
  /// The first kMaxProblems lines skipped as malformed or for their checksum, as "line N: why".
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  struct Epoch {
    GnssFix fix;
    int position_rank = 0;  ///< 0 none, 1 RMC, 2 GNS, 3 GGA: the source of fix's position so far
    std::optional<std::int64_t> unix_day;
  };

  void use(const Sentence& sentence, std::vector<GnssFix>& completed);
  Epoch& epochAt(double time_of_day_s, std::vector<GnssFix>& completed);
  Epoch& currentEpoch();
  void complete(std::vector<GnssFix>& completed);
  double stampOf(const Epoch& epoch);
  void skip(size_t& counter, const std::string& why);

  NmeaStats stats_;
  std::optional<Epoch> epoch_;
  std::optional<std::int64_t> last_unix_day_;  ///< the date carried forward
  double last_dated_time_of_day_s_ = 0.0;      ///< time of day of the last stamped epoch, for day roll-over
  std::vector<std::string> problems_;
};

/// Reads a whole log. Throws InputError only when the file cannot be opened or read; every bad line is
/// counted in `stats` and skipped.
std::vector<GnssFix> readNmeaLog(const std::filesystem::path& path, NmeaStats* stats = nullptr);
/// The same with a caller's parser, whose stats() and problems() then describe the log.
std::vector<GnssFix> readNmeaLog(const std::filesystem::path& path, NmeaParser& parser);

}  // namespace rivermap::nmea
