#include "shared/io/lidar_pcd.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <utility>

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/text_fields.hpp"

namespace rivermap::io {

namespace {

// PCD binary data is the writer's memory layout; every platform we run on is little-endian.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "PCD binary I/O assumes a little-endian host");

// ---------------------------------------------------------------------------------------------- header

enum class Scalar : std::uint8_t { kF32, kF64, kU8, kU16, kU32, kU64, kI8, kI16, kI32, kI64 };
enum class DataKind { kAscii, kBinary, kBinaryCompressed };

struct PcdField {
  std::string_view name;
  char type = 'F';
  std::size_t size_bytes = 4;
  std::size_t count = 1;
  Scalar scalar = Scalar::kF32;
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::size_t points = 0;
  DataKind data = DataKind::kBinary;
  std::size_t data_offset_bytes = 0;  ///< first byte after the DATA line
};

/// The raw value lists of the header keywords, before they are checked against each other.
struct HeaderLines {
  std::vector<std::string_view> fields, sizes, types, counts;
  bool has_fields = false, has_sizes = false, has_types = false, has_counts = false;
  long long width = -1, height = 1, points = -1;
  std::string_view data;
  std::size_t data_offset_bytes = 0;
};

/// A keyword from a file that may be binary garbage, safe to put in a message.
std::string printable(std::string_view text) {
  std::string out(text.substr(0, 24));
  for (char& c : out)
    if (c < 0x20 || c > 0x7e) c = '?';
  return out;
}

std::size_t parseCount(std::string_view value, const std::string& where, std::string_view key) {
  const long long n = parseInteger(value, where, key);
  if (n < 0) throw InputError(where + ": field " + std::string(key) + ": '" + std::string(value) + "' is negative");
  return static_cast<std::size_t>(n);
}

long long singleInteger(const std::vector<std::string_view>& values, const std::string& where,
                        std::string_view key) {
  if (values.size() != 1)
    throw InputError(where + ": field " + std::string(key) + ": expected 1 value, got " +
                     std::to_string(values.size()));
  return static_cast<long long>(parseCount(values[0], where, key));
}

/// Splits the header into keyword lines up to and including DATA; checks only the syntax of each line.
HeaderLines scanHeader(std::string_view file, const std::string& where) {
  HeaderLines h;
  std::size_t pos = 0;
  while (pos < file.size()) {
    std::size_t end = file.find('\n', pos);
    if (end == std::string_view::npos) end = file.size();
    const std::string_view line = file.substr(pos, end - pos);
    pos = std::min(end + 1, file.size());
    auto values = splitFields(line, ' ');
    if (values.empty() || values.front().front() == '#') continue;
    const std::string_view key = values.front();
    values.erase(values.begin());
    if (key == "VERSION") {
      if (values.size() != 1 || (values[0] != "0.7" && values[0] != ".7" && values[0] != "0.6" && values[0] != ".6"))
        throw InputError(where + ": field VERSION: only PCD 0.6 and 0.7 are supported");
    } else if (key == "FIELDS") {
      h.fields = values, h.has_fields = true;
    } else if (key == "SIZE") {
      h.sizes = values, h.has_sizes = true;
    } else if (key == "TYPE") {
      h.types = values, h.has_types = true;
    } else if (key == "COUNT") {
      h.counts = values, h.has_counts = true;
    } else if (key == "WIDTH") {
      h.width = singleInteger(values, where, key);
    } else if (key == "HEIGHT") {
      h.height = singleInteger(values, where, key);
    } else if (key == "POINTS") {
      h.points = singleInteger(values, where, key);
    } else if (key == "VIEWPOINT") {
      // The sensor pose in the cloud's frame; our clouds are in the sensor frame, so it is only checked.
      if (values.size() != 7) throw InputError(where + ": field VIEWPOINT: expected 7 values");
      for (const auto value : values) parseDouble(value, where, key);
    } else if (key == "DATA") {
      if (values.size() != 1) throw InputError(where + ": field DATA: expected 1 value");
      h.data = values[0];
      h.data_offset_bytes = pos;
      return h;
    } else {
      throw InputError(where + ": unknown keyword '" + printable(key) + "' (not a PCD file?)");
    }
  }
  throw InputError(where + ": field DATA: missing (not a PCD file, or the header is cut off)");
}

Scalar scalarOf(char type, std::size_t size_bytes, std::string_view name, const std::string& where) {
  const std::string what = where + ": field TYPE/SIZE: field '" + std::string(name) + "' has ";
  if (type == 'F') {
    if (size_bytes == 4) return Scalar::kF32;
    if (size_bytes == 8) return Scalar::kF64;
  } else if (type == 'U' || type == 'I') {
    const bool u = type == 'U';
    switch (size_bytes) {
      case 1: return u ? Scalar::kU8 : Scalar::kI8;
      case 2: return u ? Scalar::kU16 : Scalar::kI16;
      case 4: return u ? Scalar::kU32 : Scalar::kI32;
      case 8: return u ? Scalar::kU64 : Scalar::kI64;
      default: break;
    }
  } else {
    throw InputError(what + "unknown TYPE '" + std::string(1, type) + "' (expected F, U or I)");
  }
  throw InputError(what + "TYPE " + std::string(1, type) + " with unsupported SIZE " + std::to_string(size_bytes));
}

void requireLength(const std::vector<std::string_view>& values, std::size_t n, const std::string& where,
                   std::string_view key) {
  if (values.size() != n)
    throw InputError(where + ": field " + std::string(key) + ": " + std::to_string(values.size()) +
                     " values for " + std::to_string(n) + " FIELDS");
}

std::vector<PcdField> fieldsOf(const HeaderLines& h, const std::string& where) {
  if (!h.has_fields || h.fields.empty()) throw InputError(where + ": field FIELDS: missing");
  if (!h.has_sizes) throw InputError(where + ": field SIZE: missing");
  if (!h.has_types) throw InputError(where + ": field TYPE: missing");
  const std::size_t n = h.fields.size();
  requireLength(h.sizes, n, where, "SIZE");
  requireLength(h.types, n, where, "TYPE");
  if (h.has_counts) requireLength(h.counts, n, where, "COUNT");
  std::vector<PcdField> fields(n);
  for (std::size_t i = 0; i < n; ++i) {
    PcdField& f = fields[i];
    f.name = h.fields[i];
    f.size_bytes = parseCount(h.sizes[i], where, "SIZE");
    if (h.types[i].size() != 1) throw InputError(where + ": field TYPE: '" + std::string(h.types[i]) + "' is not F, U or I");
    f.type = h.types[i][0];
    f.count = h.has_counts ? parseCount(h.counts[i], where, "COUNT") : 1;
    if (f.count == 0 || f.count > 1'000'000)
      throw InputError(where + ": field COUNT: '" + std::string(h.counts[i]) + "' for field '" +
                       std::string(f.name) + "' is out of range");
    f.scalar = scalarOf(f.type, f.size_bytes, f.name, where);
  }
  return fields;
}

PcdHeader parseHeader(std::string_view file, const std::string& where) {
  const HeaderLines h = scanHeader(file, where);
  PcdHeader header;
  header.fields = fieldsOf(h, where);
  if (h.width < 0) throw InputError(where + ": field WIDTH: missing");
  // Capped so that WIDTH * HEIGHT cannot overflow; 2^31 points is far beyond any sweep or map tile.
  constexpr long long kMaxPoints = 1LL << 31;
  if (h.width > kMaxPoints || h.height > kMaxPoints || h.width * h.height > kMaxPoints)
    throw InputError(where + ": field WIDTH: WIDTH * HEIGHT is more than 2^31 points");
  const long long points = h.points < 0 ? h.width * h.height : h.points;
  if (points != h.width * h.height)
    throw InputError(where + ": field POINTS: " + std::to_string(points) + " != WIDTH * HEIGHT = " +
                     std::to_string(h.width) + " * " + std::to_string(h.height));
  header.points = static_cast<std::size_t>(points);
  if (h.data == "ascii") header.data = DataKind::kAscii;
  else if (h.data == "binary") header.data = DataKind::kBinary;
  else if (h.data == "binary_compressed") header.data = DataKind::kBinaryCompressed;
  else throw InputError(where + ": field DATA: '" + printable(h.data) + "' is not ascii, binary or binary_compressed");
  header.data_offset_bytes = h.data_offset_bytes;
  return header;
}

// ------------------------------------------------------------------------------------------------- LZF

// LZF, the format of PCD's binary_compressed (liblzf's). A control byte c < 32 starts a run of c + 1 literal
// bytes; otherwise c >> 5 is the match length - 2 (7: plus the next byte) and the low 5 bits, with the next
// byte as low part, are the distance - 1 back into the output. Matches may overlap their own output.
void lzfDecompress(std::string_view in, char* out, std::size_t out_size, const std::string& where) {
  const auto fail = [&](const std::string& why) {
    throw InputError(where + ": field DATA: binary_compressed: " + why);
  };
  const auto* ip = reinterpret_cast<const unsigned char*>(in.data());
  const auto* const in_end = ip + in.size();
  std::size_t op = 0;
  while (ip < in_end) {
    const unsigned ctrl = *ip++;
    if (ctrl < 32) {
      const std::size_t run = ctrl + 1;
      if (static_cast<std::size_t>(in_end - ip) < run) fail("literal run past the end of the compressed data");
      if (out_size - op < run) fail("data decompresses to more than the declared size");
      std::memcpy(out + op, ip, run);
      ip += run;
      op += run;
      continue;
    }
    std::size_t length = ctrl >> 5;
    if (length == 7) {
      if (ip == in_end) fail("match length past the end of the compressed data");
      length += *ip++;
    }
    length += 2;
    if (ip == in_end) fail("match distance past the end of the compressed data");
    const std::size_t distance = ((ctrl & 0x1fu) << 8) + *ip++ + 1;
    if (distance > op) fail("back reference before the start of the data");
    if (out_size - op < length) fail("data decompresses to more than the declared size");
    for (std::size_t k = 0; k < length; ++k, ++op) out[op] = out[op - distance];  // byte-wise: may overlap
  }
  if (op != out_size)
    fail("decompressed to " + std::to_string(op) + " bytes, header says " + std::to_string(out_size));
}

// ----------------------------------------------------------------------------------------------- decode

/// Where one of our point's members comes from: byte layout for binary data, column for ASCII.
struct Source {
  bool present = false;
  Scalar scalar = Scalar::kF32;
  std::size_t first_byte = 0;    ///< binary: offset of point 0's value in the (decompressed) data
  std::size_t stride_bytes = 0;  ///< binary: bytes from one point's value to the next
  std::size_t column = 0;        ///< ascii: index of the value on the point's line
  double scale = 1.0;            ///< to our unit (integer times are nanoseconds)
  std::string_view name;
};

struct Sources {
  Source x, y, z, intensity, ring, t;
};

bool isInteger(Scalar s) { return s != Scalar::kF32 && s != Scalar::kF64; }

Source* slotFor(std::string_view name, Sources& s) {
  if (name == "x") return &s.x;
  if (name == "y") return &s.y;
  if (name == "z") return &s.z;
  if (name == "intensity") return &s.intensity;
  if (name == "ring") return &s.ring;
  if (name == "t" || name == "time" || name == "timestamp") return &s.t;
  return nullptr;
}

std::size_t pointBytes(const std::vector<PcdField>& fields) {
  std::size_t bytes = 0;
  for (const auto& f : fields) bytes += f.size_bytes * f.count;
  return bytes;
}

/// Maps our members onto the file's fields. Binary is point-major (one record per point); binary_compressed
/// is field-major (all points' values of a field, then the next field) before compression.
Sources sourcesOf(const PcdHeader& header, const std::string& where) {
  Sources sources;
  const std::size_t record_bytes = pointBytes(header.fields);
  std::size_t offset_bytes = 0, column = 0;
  for (const auto& f : header.fields) {
    Source* slot = slotFor(f.name, sources);
    if (slot && !slot->present) {  // the first of duplicate names wins
      slot->present = true;
      slot->scalar = f.scalar;
      slot->name = f.name;
      slot->column = column;
      const bool field_major = header.data == DataKind::kBinaryCompressed;
      slot->first_byte = field_major ? offset_bytes * header.points : offset_bytes;
      slot->stride_bytes = field_major ? f.size_bytes * f.count : record_bytes;
    }
    offset_bytes += f.size_bytes * f.count;
    column += f.count;
  }
  for (const auto& [axis, axis_name] : {std::pair{&sources.x, "x"}, {&sources.y, "y"}, {&sources.z, "z"}}) {
    if (axis->present) continue;
    std::string have;
    for (const auto& f : header.fields) have += " " + std::string(f.name);
    throw InputError(where + ": field FIELDS: no '" + axis_name + "' field (have:" + have + ")");
  }
  if (sources.t.present && isInteger(sources.t.scalar)) sources.t.scale = 1e-9;
  return sources;
}

template <class T>
double load(const char* p) {
  T value;
  std::memcpy(&value, p, sizeof value);
  return static_cast<double>(value);
}

double loadScalar(const char* p, Scalar s) {
  switch (s) {
    case Scalar::kF32: return load<float>(p);
    case Scalar::kF64: return load<double>(p);
    case Scalar::kU8: return load<std::uint8_t>(p);
    case Scalar::kU16: return load<std::uint16_t>(p);
    case Scalar::kU32: return load<std::uint32_t>(p);
    case Scalar::kU64: return load<std::uint64_t>(p);
    case Scalar::kI8: return load<std::int8_t>(p);
    case Scalar::kI16: return load<std::int16_t>(p);
    case Scalar::kI32: return load<std::int32_t>(p);
    case Scalar::kI64: return load<std::int64_t>(p);
  }
  return 0.0;
}

std::uint16_t toRing(double value) {
  if (!(value >= 0.0)) return 0;  // also NaN
  return static_cast<std::uint16_t>(std::min(value, 65535.0));
}

/// Fills `out` from the values of one point, `value(source)` giving each present member's number.
template <class ValueOf>
void assignPoint(const Sources& s, LidarPoint& p, ValueOf&& value) {
  p.x = static_cast<float>(value(s.x));
  p.y = static_cast<float>(value(s.y));
  p.z = static_cast<float>(value(s.z));
  p.intensity = s.intensity.present ? static_cast<float>(value(s.intensity)) : 0.0f;
  p.ring = s.ring.present ? toRing(value(s.ring)) : std::uint16_t{0};
  p.t = s.t.present ? static_cast<float>(value(s.t) * s.t.scale) : 0.0f;
}

void decodeBinary(const char* data, const Sources& s, LidarCloud& out) {
  for (std::size_t i = 0; i < out.size(); ++i)
    assignPoint(s, out[i], [&](const Source& src) { return loadScalar(data + src.first_byte + i * src.stride_bytes, src.scalar); });
}

void decodeAscii(std::string_view text, const PcdHeader& header, const Sources& s, LidarCloud& out,
                 const std::string& where) {
  std::size_t columns = 0;
  for (const auto& f : header.fields) columns += f.count;
  std::size_t pos = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::vector<std::string_view> values;
    while (values.empty() && pos < text.size()) {  // blank lines are not points
      std::size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      values = splitFields(text.substr(pos, end - pos), ' ');
      pos = end + 1;
    }
    const std::string at = where + ": point " + std::to_string(i);
    if (values.empty())
      throw InputError(where + ": expected " + std::to_string(out.size()) + " points of ascii data, file has " +
                       std::to_string(i));
    if (values.size() != columns)
      throw InputError(at + ": expected " + std::to_string(columns) + " values, line has " + std::to_string(values.size()));
    assignPoint(s, out[i], [&](const Source& src) {
      const std::string_view v = values[src.column];
      double number = 0.0;
      const auto [end, error] = std::from_chars(v.data(), v.data() + v.size(), number);
      if (error != std::errc() || end != v.data() + v.size())
        throw InputError(at + ": field " + std::string(src.name) + ": '" + std::string(v) + "' is not a number");
      return number;
    });
  }
}

std::string expectedBytes(std::size_t expected, std::size_t have, std::string_view what) {
  return "expected " + std::to_string(expected) + " bytes of " + std::string(what) + ", file has " +
         std::to_string(have);
}

/// The whole file, into a buffer kept per thread so that reading frame after frame does not reallocate.
std::string_view loadFile(const std::filesystem::path& path, std::string& buffer) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(path.string() + ": cannot open for reading");
  const std::streamoff size = in.tellg();
  in.seekg(0);
  buffer.resize(static_cast<std::size_t>(size));
  in.read(buffer.data(), size);
  if (in.gcount() != size) throw InputError(path.string() + ": read error");
  return buffer;
}

void decodeCompressed(std::string_view payload, const PcdHeader& header, const Sources& s, LidarCloud& out,
                      const std::string& where) {
  if (payload.size() < 8) throw InputError(where + ": " + expectedBytes(8, payload.size(), "compressed data sizes"));
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, payload.data(), 4);
  std::memcpy(&uncompressed, payload.data() + 4, 4);
  const std::size_t expected = header.points * pointBytes(header.fields);
  if (uncompressed != expected)
    throw InputError(where + ": field DATA: binary_compressed: uncompressed size " + std::to_string(uncompressed) +
                     " != POINTS * point size = " + std::to_string(expected));
  if (payload.size() - 8 < compressed)
    throw InputError(where + ": " + expectedBytes(compressed, payload.size() - 8, "compressed point data"));
  thread_local std::vector<char> plain;
  plain.resize(expected);
  lzfDecompress(payload.substr(8, compressed), plain.data(), expected, where);
  decodeBinary(plain.data(), s, out);
}

// A header may claim any number of points; the data after it bounds how many it can hold: a binary point
// takes its record size, an ascii one at least two bytes (a digit and a line end; the decoder then names the
// point that is short), and LZF expands at most 132-fold (a 2-byte back-reference copies up to 264 bytes).
void checkPayloadCanHold(const PcdHeader& header, std::string_view payload, const std::string& where) {
  const std::size_t record_bytes = pointBytes(header.fields);
  std::size_t at_most = 0;
  switch (header.data) {
    case DataKind::kAscii: at_most = payload.size() / 2; break;
    case DataKind::kBinary: {
      const std::size_t expected = header.points * record_bytes;
      if (payload.size() < expected) throw InputError(where + ": " + expectedBytes(expected, payload.size(), "point data"));
      return;
    }
    case DataKind::kBinaryCompressed: at_most = 132 * payload.size() / std::max<std::size_t>(1, record_bytes); break;
  }
  if (header.points > at_most)
    throw InputError(where + ": field POINTS: " + std::to_string(header.points) + " points, but the " +
                     std::to_string(payload.size()) + " bytes of data after the header hold at most " + std::to_string(at_most));
}

// ------------------------------------------------------------------------------------------------ write

std::string headerText(std::string_view fields, std::string_view sizes, std::string_view types,
                       std::string_view counts, std::size_t points) {
  const std::string n = std::to_string(points);
  std::string h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n";
  h += "FIELDS " + std::string(fields) + "\nSIZE " + std::string(sizes) + "\nTYPE " + std::string(types) +
       "\nCOUNT " + std::string(counts) + "\nWIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n +
       "\nDATA binary\n";
  return h;
}

template <class T>
char* store(char* p, T value) {
  std::memcpy(p, &value, sizeof value);
  return p + sizeof value;
}

void writeAtomically(const std::filesystem::path& path, const std::string& header, const std::vector<char>& data) {
  AtomicFile file(path);
  file.stream().write(header.data(), static_cast<std::streamsize>(header.size()));
  file.stream().write(data.data(), static_cast<std::streamsize>(data.size()));
  file.commit();
}

}  // namespace

void readLidarPcd(const std::filesystem::path& path, LidarCloud& out) {
  const std::string where = path.string();
  thread_local std::string buffer;
  const std::string_view file = loadFile(path, buffer);
  const PcdHeader header = parseHeader(file, where);
  const Sources sources = sourcesOf(header, where);
  const std::string_view payload = file.substr(header.data_offset_bytes);
  checkPayloadCanHold(header, payload, where);  // before the points are allocated: WIDTH may be anything
  out.clear();  // keeps the capacity
  out.resize(header.points);
  if (header.points == 0) return;
  switch (header.data) {
    case DataKind::kAscii: decodeAscii(payload, header, sources, out, where); return;
    case DataKind::kBinary: decodeBinary(payload.data(), sources, out); return;  // its size was checked above
    case DataKind::kBinaryCompressed: decodeCompressed(payload, header, sources, out, where); return;
  }
}

LidarCloud readLidarPcd(const std::filesystem::path& path) {
  LidarCloud cloud;
  readLidarPcd(path, cloud);
  return cloud;
}

void writeLidarPcd(const std::filesystem::path& path, const LidarCloud& cloud) {
  constexpr std::size_t kRecordBytes = 4 * 4 + 2 + 4;  // packed: PCD records have no padding
  std::vector<char> data(cloud.size() * kRecordBytes);
  char* p = data.data();
  for (const auto& point : cloud) {
    p = store(p, point.x), p = store(p, point.y), p = store(p, point.z);
    p = store(p, point.intensity), p = store(p, point.ring), p = store(p, point.t);
  }
  writeAtomically(path, headerText("x y z intensity ring t", "4 4 4 4 2 4", "F F F F U F", "1 1 1 1 1 1", cloud.size()),
                  data);
}

void writeXyzPcd(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& points) {
  std::vector<char> data(points.size() * 3 * sizeof(float));
  char* p = data.data();
  for (const auto& point : points) p = store(p, point.x()), p = store(p, point.y()), p = store(p, point.z());
  writeAtomically(path, headerText("x y z", "4 4 4", "F F F", "1 1 1", points.size()), data);
}

}  // namespace rivermap::io
