#pragma once
// rivermap-fleet's table: per boat, the corrections it got (from its corrections CSV) and its horizontal ATE
// per section kind against its pass's ground truth (written beside as <boat>.eval.json).
#include <cstdio>
#include <filesystem>
#include <string>

namespace rivermap::fleet {

void printHeader(std::FILE* out);
/// Scores `trajectory` against the pass and prints its row; false (and a row saying so) when it cannot.
bool printBoatRow(std::FILE* out, const std::string& boat, const std::filesystem::path& pass,
                  const std::filesystem::path& trajectory, const std::filesystem::path& eval_json);
void printFooter(std::FILE* out);

}  // namespace rivermap::fleet
