#pragma once
// DDS settings live in deploy/dds/*.xml (Cyclone DDS configuration). A profile may name environment
// variables as ${NAME} or ${NAME:-default}; they are expanded here, before Cyclone reads the XML, so that
// one loopback profile serves every test with a discovery tag of its own (RIVERMAP_DDS_TAG).
#include <filesystem>
#include <string>

namespace rivermap::dds {

/// Expands ${NAME} and ${NAME:-default}. Throws InputError naming `source` and the variable when a
/// variable without default is unset, or a reference is not closed.
std::string expandEnvironment(const std::string& text, const std::string& source);

/// Reads and expands a profile file; throws InputError naming the file when it cannot be read or is not
/// a <CycloneDDS> document.
std::string loadProfile(const std::filesystem::path& path);

}  // namespace rivermap::dds
