#pragma once
// Whether two map frames are the same: a map folder holds one frame, and every pass and every rebuild must
// be in it. Compared exactly (the values come from JSON written by the same code).
#include <string>

#include "shared/geo/map_projection.hpp"

namespace rivermap::mapping {

bool sameProjection(const geo::ProjectionSpec& a, const geo::ProjectionSpec& b);
/// e.g. "local_enu origin 35.684000 N 139.774000 E h 38.000 m, N 36.700 m"
std::string describeProjection(const geo::ProjectionSpec& spec);

}  // namespace rivermap::mapping
