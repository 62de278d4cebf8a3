#include "shared/dds/dds_profile.hpp"

#include <cstdlib>

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"

namespace rivermap::dds {

std::string expandEnvironment(const std::string& text, const std::string& source) {
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    if (text.compare(i, 2, "${") != 0) {
      out += text[i++];
      continue;
    }
    const std::size_t close = text.find('}', i + 2);
    if (close == std::string::npos) throw InputError(source + ": unclosed ${ at offset " + std::to_string(i));
    const std::string inner = text.substr(i + 2, close - i - 2);
    const std::size_t dash = inner.find(":-");
    const std::string name = inner.substr(0, dash);
    if (name.empty()) throw InputError(source + ": empty variable name at offset " + std::to_string(i));
    const char* value = std::getenv(name.c_str());
    if (value != nullptr && *value != '\0') {
      out += value;
    } else if (dash != std::string::npos) {
      out += inner.substr(dash + 2);
    } else {
      throw InputError(source + ": environment variable " + name + " is not set and has no default (${" + name +
                       ":-value})");
    }
    i = close + 1;
  }
  return out;
}

std::string loadProfile(const std::filesystem::path& path) {
  const std::string text = expandEnvironment(io::readFile(path), path.string());
  if (text.find("<CycloneDDS") == std::string::npos)
    throw InputError(path.string() + ": not a Cyclone DDS configuration (no <CycloneDDS> element)");
  return text;
}

}  // namespace rivermap::dds
