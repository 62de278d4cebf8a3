#pragma once
// A way of relocalizing a scan: a request in, a result out (relocalization_types.hpp). The Relocalizer
// (coarse search, LMedS ICP, valley profile, refusal) is one; a second method (say, NDT over the same tiles)
// implements the same interface, so the server and the benchmark can run either on the same requests.
#include "server/relocalization/relocalization_types.hpp"

namespace rivermap::relocalization {

class RelocalizationMethod {
 public:
  virtual ~RelocalizationMethod() = default;

  /// A short name for logs and benchmark tables ("rivermap").
  virtual const char* name() const = 0;
  /// Never throws for bad scans or priors: they come back failed with a reason (a tile source's InputError
  /// may propagate). Not thread-safe: one method object per thread.
  virtual RelocalizationResult relocalize(const RelocalizationRequest& request) = 0;
};

}  // namespace rivermap::relocalization
