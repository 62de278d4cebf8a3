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
// Receiver quirks, as gpsd takes them (verified with gpsd 3.22 through gpsfake): a doubled start ("$$GPGGA") is
// one '$'. A '$' inside a line begins a new sentence, so a sentence cut short there does not spoil the next one.
// Text before a line's first sentence (line noise) is counted in noise_bytes. Raw receiver bytes given to
// feedBytes() may carry UBX and RTCM 3 frames between the sentences; they are skipped by their length and
// counted (receiver_stream_splitter.hpp).
//
// Checksums: a sentence with one must match it (else bad_checksum), and is then whole wherever it ends (gpsd
// also wants a line end after it). A sentence without one is used, as gpsd uses it, when a line end ended it
// and it has all the fields of its type (wholeSentenceFieldCount()); it is counted in without_checksum too.
// Else it counts as cut_short: without a checksum, a line cut short by a serial dropout or a killed logger can
// only be told by its missing end or fields. (gpsd asks fewer fields of some types, GGA only up to the geoid
// separation's unit and RMC up to the speed, and so takes a GGA cut in its DGPS age or an RMC cut in its
// course; we do not.)
//
// Skipped, never fatal: blank lines and '#' comment lines (gpsd test logs) are only counted in `lines`. Sentence
// types we do not use (GSV, GSA, VTG, GLL, proprietary $P..., AIS !AIVDM, ...) count as unsupported and leave
// the epoch alone. A sentence with a byte that is not printable ASCII (gpsd drops those too), a field we cannot
// read, without a time, or a line that holds no sentence at all counts as malformed.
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
#include "shared/nmea/receiver_stream_splitter.hpp"

namespace rivermap::nmea {

/// Counts per sentence, except `lines`; one line may hold several sentences (or a cut one and a whole one).
struct NmeaStats {
  size_t lines = 0, sentences_used = 0, bad_checksum = 0, malformed = 0, unsupported = 0;
  size_t without_checksum = 0;  ///< of sentences_used: taken without a checksum
  size_t cut_short = 0;         ///< sentences without a checksum that lack their end or fields
  size_t noise_bytes = 0;       ///< text before a line's first sentence
  size_t binary_frames = 0;     ///< UBX and RTCM 3 frames skipped (feedBytes() only)
  size_t binary_bytes = 0;      ///< the bytes of those frames
};

class NmeaParser {
 public:
  /// Longer lines are malformed without being looked at (NMEA allows 82 characters; Trimble writes ~90).
  static constexpr size_t kMaxLineLength = 1024;
  /// How many problem descriptions problems() keeps.
  static constexpr size_t kMaxProblems = 20;

  /// Feeds one whole line (with or without its line ending); appends the fix of an epoch it completes.
  void feed(std::string_view line, std::vector<GnssFix>& completed);
  /// Feeds raw receiver bytes (a serial port, a capture of one), cut anywhere: binary frames are skipped and the
  /// lines fed as by feed(). Do not mix with feed() on one parser: a line in progress would be split.
  void feedBytes(std::string_view bytes, std::vector<GnssFix>& completed);
  /// Ends the input: feeds the last line of feedBytes() that no line end ended, and completes the epoch in
  /// progress, if any.
  void finish(std::vector<GnssFix>& completed);

  const NmeaStats& stats() const { return stats_; }
  /// The first kMaxProblems sentences skipped as malformed, cut short or for their checksum, as "line N: why".
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  struct Epoch {
    GnssFix fix;
    int position_rank = 0;  ///< 0 none, 1 RMC, 2 GNS, 3 GGA: the source of fix's position so far
    std::optional<std::int64_t> unix_day;
  };

  void feedLine(std::string_view line, bool line_ended, std::vector<GnssFix>& completed);
  void feedSentence(std::string_view text, bool line_ended, std::vector<GnssFix>& completed);
  void feedSplitLines(std::vector<GnssFix>& completed);
  bool use(const Sentence& sentence, std::vector<GnssFix>& completed);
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
  ReceiverStreamSplitter splitter_{kMaxLineLength};
  std::vector<std::string> split_lines_;  ///< lines of feedBytes(), reused
};

/// Reads a whole log as raw receiver bytes (feedBytes()). Throws InputError only when the file cannot be opened
/// or read; every bad line is counted in `stats` and skipped.
std::vector<GnssFix> readNmeaLog(const std::filesystem::path& path, NmeaStats* stats = nullptr);
/// The same with a caller's parser, whose stats() and problems() then describe the log.
std::vector<GnssFix> readNmeaLog(const std::filesystem::path& path, NmeaParser& parser);

}  // namespace rivermap::nmea
