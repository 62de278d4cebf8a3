#pragma once
// The world description file (world.json): every true surface as a yawed box with its class and the passes
// it is present in, the reaches, and the spans (bridges, expressway, monotonous banks). Maps are scored
// against it; docs/dataset-format.md describes the fields.
#include <filesystem>
#include <string>
#include <vector>

#include "shared/sim/world.hpp"

namespace rivermap::sim {

/// `pass_names[i]` names bit i of each box's pass mask.
void writeWorldJson(const std::filesystem::path& path, const World& world, const std::vector<std::string>& pass_names);
/// Throws InputError naming the file and field. `pass_names` receives the names of the mask bits.
World readWorldJson(const std::filesystem::path& path, std::vector<std::string>* pass_names = nullptr);

}  // namespace rivermap::sim
