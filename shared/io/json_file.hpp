#pragma once
// JSON input with errors that name the file: scenario, manifest and world files all read through here.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <string_view>

namespace rivermap::io {

/// Throws InputError "<where>: not valid JSON: ..." on a syntax error.
nlohmann::json parseJson(std::string_view text, const std::string& where);
/// Reads and parses a file; throws InputError naming it when it cannot be read or parsed.
nlohmann::json readJsonFile(const std::filesystem::path& path);

}  // namespace rivermap::io
