#include "server/service/service_region.hpp"

#include <cstdio>

#include "shared/core/input_error.hpp"
#include "shared/io/text_fields.hpp"

namespace rivermap::service {

ServiceRegion parseServiceRegion(const std::string& text, const std::string& what) {
  const auto fields = io::splitFields(text, ':');
  if (fields.size() != 4) throw InputError(what + " '" + text + "': expected X0:Y0:X1:Y1 in metres of the map frame, e.g. 0:-500:750:500");
  const char* names[4] = {"X0", "Y0", "X1", "Y1"};
  double v[4];
  for (int i = 0; i < 4; ++i) v[i] = io::parseDouble(fields[static_cast<std::size_t>(i)], what + " '" + text + "'", names[i]);
  ServiceRegion region;
  region.bounded = true;
  region.min_m = {v[0], v[1]};
  region.max_m = {v[2], v[3]};
  if (!(region.min_m.array() < region.max_m.array()).all()) throw InputError(what + " '" + text + "': X0 must be below X1 and Y0 below Y1");
  return region;
}

std::string describe(const ServiceRegion& region) {
  if (!region.bounded) return "the whole map";
  char text[128];
  std::snprintf(text, sizeof text, "x [%.1f, %.1f) y [%.1f, %.1f) m", region.min_m.x(), region.max_m.x(), region.min_m.y(), region.max_m.y());
  return text;
}

}  // namespace rivermap::service
