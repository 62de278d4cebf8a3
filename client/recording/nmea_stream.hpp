#pragma once
// A GNSS receiver's NMEA lines as a log file, each byte for byte with the line ending it came with ("\r\n"
// from receivers, "\n" from gpsd); a line without one gets "\n", so lines never run together. The file is the
// NMEA log rivermap-import reads; the host stamps only drive rotation and the file names.
#include <memory>
#include <string>
#include <string_view>

#include "client/recording/nmea_file_writer.hpp"
#include "client/recording/stream_recorder.hpp"

namespace rivermap::recording {

class NmeaStream final : public StreamRecorder {
 public:
  NmeaStream(std::string name, const RecorderSettings& settings, FolderBudget& budget);
  ~NmeaStream() override;

  /// One line received at `host_stamp_s` [UTC s]; an empty one is rejected. Never throws (see StreamRecorder).
  void add(double host_stamp_s, std::string_view line) noexcept;

 private:
  void openWriter(const std::filesystem::path& path) override;
  void commitWriter() override;
  void dropWriter() noexcept override { writer_.reset(); }
  std::uint64_t headerBytes() const override { return 0; }

  std::unique_ptr<NmeaFileWriter> writer_;
};

}  // namespace rivermap::recording
