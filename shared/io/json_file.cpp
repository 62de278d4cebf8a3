#include "shared/io/json_file.hpp"

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"

namespace rivermap::io {

nlohmann::json parseJson(std::string_view text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& error) {  // parse_error, and out_of_range for a number overflow
    throw InputError(where + ": not valid JSON: " + error.what());
  }
}

nlohmann::json readJsonFile(const std::filesystem::path& path) { return parseJson(readFile(path), path.string()); }

}  // namespace rivermap::io
