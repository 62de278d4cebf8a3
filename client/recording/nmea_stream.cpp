#include "client/recording/nmea_stream.hpp"

#include <exception>

namespace rivermap::recording {

NmeaStream::NmeaStream(std::string name, const RecorderSettings& settings, FolderBudget& budget)
    : StreamRecorder(StreamKind::kNmea, std::move(name), settings, budget) {}

NmeaStream::~NmeaStream() = default;  // an uncommitted writer removes its temporary file

void NmeaStream::add(double host_stamp_s, std::string_view line) noexcept {
  if (line.empty()) {
    reject("empty line");
    return;
  }
  const bool ended = line.back() == '\n';
  const std::uint64_t record_bytes = line.size() + (ended ? 0 : 1);
  if (!beginRecord(host_stamp_s, record_bytes)) return;
  try {
    writer_->write(line);
    if (!ended) writer_->write("\n");
  } catch (const std::exception& error) {
    fail(error.what(), true);
    return;
  }
  endRecord(record_bytes);
}

void NmeaStream::openWriter(const std::filesystem::path& path) { writer_ = std::make_unique<NmeaFileWriter>(path); }

void NmeaStream::commitWriter() {
  writer_->commit();
  writer_.reset();
}

}  // namespace rivermap::recording
