#pragma once
// The change evidence on disk, so that it outlives a restart of the server: the changes need votes from
// several days, and a server restarts more often than that. Binary, native byte order (a byte-order mark in
// the header), written atomically beside the change list (`<list>.evidence`). The map's points are not in
// it (they are read from the tiles again); the map version is, and evidence of another version is not used.
#include <filesystem>
#include <string>

#include "server/map_update/change_evidence.hpp"

namespace rivermap::map_update {

struct ChangeEvidenceFile {
  /// The evidence's votes, tracked voxels and boats, for `map_version`.
  static std::string encode(const ChangeEvidence& evidence, long long map_version);
  /// Restores what encode wrote into `evidence` (which holds no votes yet); false, leaving it untouched, when
  /// the file is of another map version. Throws InputError naming `source` and the field for anything else
  /// that does not fit (another format, a voxel size other than the evidence's, a cut-short file).
  static bool decode(const std::string& bytes, const std::string& source, long long map_version, ChangeEvidence& evidence);
};

}  // namespace rivermap::map_update
