#include "shared/nmea/nmea_log.hpp"

#include <cmath>
#include <fstream>

#include "shared/core/input_error.hpp"
#include "shared/nmea/nmea_decode.hpp"

namespace rivermap::nmea {

namespace {

constexpr double kSecondsPerDay = 86400.0;
// Times of day in one epoch come from the same receiver clock; only the number of decimals may differ.
constexpr double kSameTimeTolerance_s = 1e-6;
constexpr size_t kReadChunkBytes = 1 << 16;

enum PositionRank { kFromRmc = 1, kFromGns = 2, kFromGga = 3 };

void keepIfUnset(double& target, double value) {
  if (std::isnan(target)) target = value;
}

template <typename Data>
void takePosition(GnssFix& fix, const Data& data, std::string_view talker) {
  fix.latitude_deg = data.latitude_deg;
  fix.longitude_deg = data.longitude_deg;
  fix.kind = data.kind;
  fix.talker = std::string(talker);
}

template <typename Data>  // GGA or GNS
void takeSolution(GnssFix& fix, const Data& data, std::string_view talker) {
  takePosition(fix, data, talker);
  fix.altitude_msl_m = data.altitude_msl_m;
  fix.geoid_separation_m = data.geoid_separation_m;
  fix.satellites_used = data.satellites_used;
  fix.hdop = data.hdop;
  fix.dgps_age_s = data.dgps_age_s;
}

}  // namespace

void NmeaParser::feed(std::string_view line, std::vector<GnssFix>& completed) { feedLine(line, true, completed); }

void NmeaParser::feedBytes(std::string_view bytes, std::vector<GnssFix>& completed) {
  splitter_.push(bytes, split_lines_);
  feedSplitLines(completed);
}

void NmeaParser::feedSplitLines(std::vector<GnssFix>& completed) {
  for (const auto& line : split_lines_) feedLine(line, true, completed);
  split_lines_.clear();
  stats_.binary_frames = splitter_.binaryFrames();
  stats_.binary_bytes = splitter_.binaryBytes();
}

void NmeaParser::feedLine(std::string_view line, bool line_ended, std::vector<GnssFix>& completed) {
  ++stats_.lines;
  if (line.size() > kMaxLineLength)
    return skip(stats_.malformed, "longer than " + std::to_string(kMaxLineLength) + " characters: not NMEA");
  line = trimLineEnd(line);
  if (line.empty() || line.front() == '#') return;
  const LineSentences on_line = sentencesOnLine(line);
  if (on_line.sentences.empty()) return skip(stats_.malformed, "not an NMEA sentence");
  stats_.noise_bytes += on_line.noise.size();
  for (size_t i = 0; i < on_line.sentences.size(); ++i) {
    const bool last = i + 1 == on_line.sentences.size();
    feedSentence(on_line.sentences[i], line_ended && last, completed);
  }
}

void NmeaParser::feedSentence(std::string_view text, bool line_ended, std::vector<GnssFix>& completed) {
  if (!isPrintableAscii(text)) return skip(stats_.malformed, "a byte that is not printable ASCII");
  const ChecksumState checksum = checksumState(text);
  if (checksum == ChecksumState::kWrong) return skip(stats_.bad_checksum, "wrong checksum");
  const bool unchecked = checksum == ChecksumState::kAbsent;
  if (unchecked && !line_ended) return skip(stats_.cut_short, "no checksum and no line end: cut short");
  const auto sentence = splitSentence(text);
  if (!sentence) return skip(stats_.malformed, "no valid address");
  if (const size_t whole = wholeSentenceFieldCount(sentence->type); unchecked && sentence->fields.size() < whole)
    return skip(stats_.cut_short, std::string(sentence->type) + ": no checksum and " +
                                      std::to_string(sentence->fields.size()) + " of " + std::to_string(whole) +
                                      " fields: cut short");
  try {
    if (use(*sentence, completed) && unchecked) ++stats_.without_checksum;
  } catch (const InputError& error) {
    skip(stats_.malformed, error.what());
  }
}

bool NmeaParser::use(const Sentence& s, std::vector<GnssFix>& completed) {
  // Each sentence is decoded completely before it may complete an epoch, so a bad one changes nothing.
  if (s.type == "GGA") {
    const GgaData data = decodeGga(s.fields);
    Epoch& epoch = epochAt(data.time_of_day_s, completed);
    if (epoch.position_rank < kFromGga) takeSolution(epoch.fix, data, s.talker);
    epoch.position_rank = kFromGga;
  } else if (s.type == "GNS") {
    const GnsData data = decodeGns(s.fields);
    Epoch& epoch = epochAt(data.time_of_day_s, completed);
    if (epoch.position_rank < kFromGns) {
      takeSolution(epoch.fix, data, s.talker);
      epoch.position_rank = kFromGns;
    }
  } else if (s.type == "RMC") {
    const RmcData data = decodeRmc(s.fields);
    Epoch& epoch = epochAt(data.time_of_day_s, completed);
    if (epoch.position_rank < kFromRmc) {
      takePosition(epoch.fix, data, s.talker);
      epoch.position_rank = kFromRmc;
    }
    keepIfUnset(epoch.fix.speed_mps, data.speed_mps);
    keepIfUnset(epoch.fix.course_deg, data.course_deg);
    if (data.unix_day) epoch.unix_day = data.unix_day;
  } else if (s.type == "GST") {
    const GstData data = decodeGst(s.fields);
    GnssFix& fix = epochAt(data.time_of_day_s, completed).fix;
    keepIfUnset(fix.gst_rms_m, data.rms_m);
    keepIfUnset(fix.sigma_latitude_m, data.sigma_latitude_m);
    keepIfUnset(fix.sigma_longitude_m, data.sigma_longitude_m);
    keepIfUnset(fix.sigma_altitude_m, data.sigma_altitude_m);
  } else if (s.type == "HDT") {
    keepIfUnset(currentEpoch().fix.heading_deg, decodeHdt(s.fields).heading_deg);
  } else if (s.type == "ZDA") {
    const ZdaData data = decodeZda(s.fields);
    Epoch& epoch = epochAt(data.time_of_day_s, completed);
    if (data.unix_day) epoch.unix_day = data.unix_day;
  } else {
    ++stats_.unsupported;  // expected in any log, so not a problem worth listing
    return false;
  }
  ++stats_.sentences_used;
  return true;
}

NmeaParser::Epoch& NmeaParser::epochAt(double time_of_day_s, std::vector<GnssFix>& completed) {
  if (epoch_ && !std::isnan(epoch_->fix.time_of_day_s) &&
      std::abs(epoch_->fix.time_of_day_s - time_of_day_s) > kSameTimeTolerance_s)
    complete(completed);
  Epoch& epoch = currentEpoch();
  epoch.fix.time_of_day_s = time_of_day_s;  // an epoch opened by an HDT takes the first time it meets
  return epoch;
}

NmeaParser::Epoch& NmeaParser::currentEpoch() {
  if (!epoch_) epoch_ = Epoch{};  // not emplace(): clang cannot tell yet that the nested Epoch is default-constructible
  return *epoch_;
}

void NmeaParser::finish(std::vector<GnssFix>& completed) {
  const std::optional<std::string> unended = splitter_.finish(split_lines_);
  feedSplitLines(completed);
  if (unended) feedLine(*unended, false, completed);
  if (epoch_) complete(completed);
}

void NmeaParser::complete(std::vector<GnssFix>& completed) {
  Epoch epoch = std::move(*epoch_);
  epoch_.reset();
  if (std::isnan(epoch.fix.time_of_day_s)) return;  // only untimed sentences: nothing to place
  epoch.fix.stamp_s = stampOf(epoch);
  if (epoch.position_rank > 0) completed.push_back(std::move(epoch.fix));
}

double NmeaParser::stampOf(const Epoch& epoch) {
  const double time_of_day_s = epoch.fix.time_of_day_s;
  if (epoch.unix_day) {
    last_unix_day_ = epoch.unix_day;
  } else if (!last_unix_day_) {
    return GnssFix::kNaN;
  } else if (time_of_day_s + kSecondsPerDay / 2 < last_dated_time_of_day_s_) {
    ++*last_unix_day_;  // the clock went past midnight since the last date
  }
  last_dated_time_of_day_s_ = time_of_day_s;
  return static_cast<double>(*last_unix_day_) * kSecondsPerDay + time_of_day_s;
}

void NmeaParser::skip(size_t& counter, const std::string& why) {
  ++counter;
  if (problems_.size() < kMaxProblems) problems_.push_back("line " + std::to_string(stats_.lines) + ": " + why);
}

std::vector<GnssFix> readNmeaLog(const std::filesystem::path& path, NmeaParser& parser) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open for reading");
  std::vector<GnssFix> fixes;
  std::string chunk(kReadChunkBytes, '\0');
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    parser.feedBytes(std::string_view(chunk.data(), static_cast<size_t>(in.gcount())), fixes);
  }
  if (in.bad()) throw InputError(path.string() + ": read error");
  parser.finish(fixes);
  return fixes;
}

std::vector<GnssFix> readNmeaLog(const std::filesystem::path& path, NmeaStats* stats) {
  NmeaParser parser;
  auto fixes = readNmeaLog(path, parser);
  if (stats) *stats = parser.stats();
  return fixes;
}

}  // namespace rivermap::nmea
