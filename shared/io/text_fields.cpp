#include "shared/io/text_fields.hpp"

#include <charconv>
#include <cmath>

#include "shared/core/input_error.hpp"

namespace rivermap::io {

std::vector<std::string_view> splitFields(std::string_view line, char separator) {
  std::vector<std::string_view> fields;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (separator == ' ') {
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
      if (j > i) fields.push_back(line.substr(i, j - i));
      i = j;
    }
    return fields;
  }
  size_t start = 0;
  for (size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == separator) {
      fields.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  }
  return fields;
}

double parseDouble(std::string_view field, const std::string& where, std::string_view name) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size() || !std::isfinite(value))
    throw InputError(where + ": field " + std::string(name) + ": '" + std::string(field) +
                     "' is not a finite number");
  return value;
}

long long parseInteger(std::string_view field, const std::string& where, std::string_view name) {
  long long value = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size())
    throw InputError(where + ": field " + std::string(name) + ": '" + std::string(field) + "' is not an integer");
  return value;
}

}  // namespace rivermap::io
