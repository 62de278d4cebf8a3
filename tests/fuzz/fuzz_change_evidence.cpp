// The server's change evidence file (<list>.evidence, map_update/change_evidence_file) as a restarted server
// reads it. Random bytes would stop at the magic; so the input is a damage to a valid file: the harness votes
// once with a small scene (a wall in the map, a box that is not), encodes it, and each input gives the length
// to cut the file to (4 bytes, little-endian, modulo the file size + 1; 0xFFFFFFFF keeps it whole) and then
// (offset: 2 bytes, value: 1 byte) patches. What the reader accepts is then listed and voted on again: a
// boat index or count the checks let through would read out of bounds here, under ASan.
#include <string>
#include <vector>

#include "server/map_update/change_evidence_file.hpp"
#include "shared/core/input_error.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using rivermap::map_update::ChangeEvidence;
using rivermap::map_update::ChangeEvidenceFile;

std::vector<Eigen::Vector3f> wall() {
  std::vector<Eigen::Vector3f> points;
  for (float x = -10.0f; x < 10.0f; x += 0.2f)
    for (float z = 0.0f; z < 3.0f; z += 0.2f) points.emplace_back(x, 8.0f, z);
  return points;
}

/// The wall and, in front of it, a box the map does not have, from a sensor at the origin.
std::vector<Eigen::Vector3f> scan() {
  std::vector<Eigen::Vector3f> points = wall();
  for (float x = -2.0f; x < 2.0f; x += 0.2f)
    for (float z = 0.0f; z < 1.5f; z += 0.2f) points.emplace_back(x, 5.0f, z);
  return points;
}

void vote(ChangeEvidence& evidence, const char* boat, double stamp_s) {
  const auto points = scan();
  evidence.observe({boat, stamp_s, Eigen::Isometry3d::Identity(), &points});
}

const std::string& reference() {
  static const std::string bytes = [] {
    ChangeEvidence evidence;
    evidence.addMapPoints(wall());
    vote(evidence, "boat-1", 1.7e9);
    vote(evidence, "boat-2", 1.7e9 + 86400.0);
    return ChangeEvidenceFile::encode(evidence, 3);
  }();
  return bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes = reference();
  rivermap::fuzz::cutAndPatch(bytes, data, size);
  ChangeEvidence evidence;
  evidence.addMapPoints(wall());
  try {
    if (ChangeEvidenceFile::decode(bytes, "fuzz.evidence", 3, evidence)) {
      volatile std::size_t listed = evidence.changes().size();
      (void)listed;
      vote(evidence, "boat-3", 1.7e9 + 2 * 86400.0);
      listed = evidence.changes().size();
    }
  } catch (const rivermap::InputError&) {
  }
  return 0;
}
