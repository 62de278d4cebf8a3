// rivermap-nmea: decodes an NMEA 0183 log (GGA, GNS, RMC, GST, HDT, ZDA) into CSV, one row per epoch, and
// reports on stderr what it decoded and what it skipped.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "shared/io/atomic_file.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace {

using rivermap::nmea::GnssFix;
using rivermap::nmea::NmeaParser;

constexpr const char* kHeader =
    "stamp_s,time_of_day_s,lat_deg,lon_deg,alt_msl_m,alt_ellipsoidal_m,kind,satellites,hdop,sigma_lat_m,"
    "sigma_lon_m,sigma_alt_m";

std::string number(double value, int decimals) {
  if (!std::isfinite(value)) return "";
  char text[48];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::string csvRow(const GnssFix& fix) {
  return number(fix.stamp_s, 3) + "," + number(fix.time_of_day_s, 3) + "," + number(fix.latitude_deg, 9) + "," +
         number(fix.longitude_deg, 9) + "," + number(fix.altitude_msl_m, 4) + "," +
         number(fix.altitudeEllipsoidal_m(), 4) + "," + std::string(toString(fix.kind)) + "," +
         (fix.satellites_used >= 0 ? std::to_string(fix.satellites_used) : "") + "," + number(fix.hdop, 2) + "," +
         number(fix.sigma_latitude_m, 3) + "," + number(fix.sigma_longitude_m, 3) + "," +
         number(fix.sigma_altitude_m, 3) + "\n";
}

std::string summary(const std::string& path, const std::vector<GnssFix>& fixes, const NmeaParser& parser) {
  std::map<std::string, size_t> per_kind;
  for (const auto& fix : fixes) ++per_kind[std::string(toString(fix.kind))];
  std::ostringstream text;
  text << "rivermap-nmea: " << path << ": " << fixes.size() << " fixes (";
  const char* separator = "";
  for (const auto& [kind, count] : per_kind) {
    text << separator << kind << " " << count;
    separator = ", ";
  }
  const auto& stats = parser.stats();
  text << "); " << stats.lines << " lines, " << stats.sentences_used << " sentences used; skipped "
       << stats.bad_checksum << " bad checksum, " << stats.malformed << " malformed, " << stats.unsupported
       << " unsupported\n";
  return text.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Decodes an NMEA 0183 log into CSV, one row per epoch (the sentences that share a UTC time).\n"
      "Uses GGA, GNS, RMC (date, speed), GST (accuracy), HDT (heading) and ZDA (date) from any talker;\n"
      "skips and counts other sentences, bad checksums (also a missing one) and unreadable fields.\n"
      "Columns: " + std::string(kHeader) + "\n"
      "stamp_s is Unix UTC seconds, empty until a date (RMC or ZDA) is known; empty cells are absent values.\n"
      "A summary (fixes per solution kind, skipped sentences) goes to stderr.",
      "rivermap-nmea"};
  std::string log_path;
  std::string output_path;
  bool verbose = false;
  app.add_option("LOG", log_path, "NMEA 0183 log, one sentence per line")->required();
  app.add_option("-o,--output", output_path, "write the CSV to FILE (atomically) instead of stdout")
      ->option_text("FILE");
  app.add_flag("-v,--verbose", verbose, "also list the first skipped lines and why");
  CLI11_PARSE(app, argc, argv);

  try {
    NmeaParser parser;
    const auto fixes = rivermap::nmea::readNmeaLog(log_path, parser);
    std::string csv = std::string(kHeader) + "\n";
    for (const auto& fix : fixes) csv += csvRow(fix);
    if (output_path.empty()) {
      std::cout << csv << std::flush;
    } else {
      rivermap::io::writeFileAtomically(output_path, csv);
    }
    std::cerr << summary(log_path, fixes, parser);
    if (verbose)
      for (const auto& problem : parser.problems()) std::cerr << "  skipped " << problem << "\n";
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "rivermap-nmea: error: " << error.what() << "\n";
    return 1;
  }
}
