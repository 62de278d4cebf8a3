// The project's text and JSON files that come from outside: TUM trajectories, section label CSVs, pass
// manifests (manifest.json) and map manifests (map.json). The first byte chooses the reader.
#include "shared/core/input_error.hpp"
#include "shared/dataset/pass_manifest.hpp"
#include "shared/io/section_labels_csv.hpp"
#include "shared/io/tum_trajectory.hpp"
#include "shared/map/map_manifest.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  rivermap::fuzz::MemoryFile file(data + 1, size - 1);
  try {
    switch (data[0] % 4) {
      case 0: (void)rivermap::io::readTum(file.path()); break;
      case 1: (void)rivermap::io::readSectionLabels(file.path()); break;
      case 2: (void)rivermap::dataset::readManifest(file.path()); break;
      default: (void)rivermap::map::readMapManifest(file.path()); break;
    }
  } catch (const rivermap::InputError&) {
  }
  return 0;
}
