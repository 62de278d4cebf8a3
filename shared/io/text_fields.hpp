#pragma once
// Small helpers for text formats: split a line into fields and parse numbers with errors that name the field.
#include <string>
#include <string_view>
#include <vector>

namespace rivermap::io {

/// Splits on `separator`; for ' ' runs of blanks and tabs count as one and empty fields are dropped.
std::vector<std::string_view> splitFields(std::string_view line, char separator);

/// Parses the whole field as a finite double; throws InputError "<where>: field <name>: ..." otherwise.
double parseDouble(std::string_view field, const std::string& where, std::string_view name);
long long parseInteger(std::string_view field, const std::string& where, std::string_view name);

}  // namespace rivermap::io
