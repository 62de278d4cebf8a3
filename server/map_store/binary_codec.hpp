#pragma once
// A byte buffer written and read field by field, for the tiles' stored search structures (tile_search_file).
// Native byte order (the file's header carries a byte-order mark). The reader never reads past its end:
// every read names the field, and a short or oversized field throws InputError naming it and the source.
#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "shared/core/input_error.hpp"

namespace rivermap::map_store {

/// Types written as their bytes: trivially copyable ones and Eigen's fixed-size matrices (plain arrays).
template <typename T>
struct Bitwise : std::is_trivially_copyable<T> {};
template <typename S, int R, int C, int O, int MR, int MC>
struct Bitwise<Eigen::Matrix<S, R, C, O, MR, MC>> : std::bool_constant<(R > 0 && C > 0 && std::is_arithmetic_v<S>)> {};

class BinaryWriter {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(Bitwise<T>::value);
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(&value);
    bytes_.insert(bytes_.end(), bytes, bytes + sizeof(T));
  }
  /// A count (u64) and the elements.
  template <typename T>
  void putVector(const std::vector<T>& values) {
    static_assert(Bitwise<T>::value);
    put<std::uint64_t>(values.size());
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(values.data());
    bytes_.insert(bytes_.end(), bytes, bytes + values.size() * sizeof(T));
  }
  std::string_view bytes() const { return std::string_view(reinterpret_cast<const char*>(bytes_.data()), bytes_.size()); }

 private:
  std::vector<std::uint8_t> bytes_;
};

class BinaryReader {
 public:
  /// `source` names the data in errors (a file name).
  BinaryReader(std::string_view bytes, std::string source) : bytes_(bytes), source_(std::move(source)) {}

  template <typename T>
  T get(const char* field) {
    static_assert(Bitwise<T>::value);
    need(sizeof(T), field);
    T value;
    std::memcpy(static_cast<void*>(&value), bytes_.data() + at_, sizeof(T));  // Bitwise: its bytes are its value
    at_ += sizeof(T);
    return value;
  }
  /// A vector written by putVector, of at most max_count elements.
  template <typename T>
  std::vector<T> getVector(const char* field, std::uint64_t max_count) {
    const auto count = get<std::uint64_t>(field);
    if (count > max_count) fail(field, "holds " + std::to_string(count) + " elements, more than the " + std::to_string(max_count) + " allowed");
    need(count * sizeof(T), field);
    std::vector<T> values(static_cast<std::size_t>(count));  // count * sizeof(T) bytes are there: no huge allocation
    if (count) std::memcpy(static_cast<void*>(values.data()), bytes_.data() + at_, static_cast<std::size_t>(count) * sizeof(T));
    at_ += static_cast<std::size_t>(count) * sizeof(T);
    return values;
  }
  bool atEnd() const { return at_ == bytes_.size(); }
  [[noreturn]] void fail(const char* field, const std::string& what) const {
    throw InputError(source_ + ": field " + field + " " + what);
  }

 private:
  void need(std::uint64_t bytes, const char* field) const {
    if (bytes > bytes_.size() - at_)
      fail(field, "is cut short: " + std::to_string(bytes) + " bytes wanted at offset " + std::to_string(at_) + " of " +
                      std::to_string(bytes_.size()));
  }
  std::string_view bytes_;
  std::string source_;
  std::size_t at_ = 0;
};

}  // namespace rivermap::map_store
