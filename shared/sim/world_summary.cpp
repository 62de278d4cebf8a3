#include "shared/sim/world_summary.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

namespace rivermap::sim {

std::string describeWorld(const ScenarioConfig& scenario, const World& world) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof(line), "scenario %s (profile %s, seed %u, world seed %u): %zu reaches, %zu boxes\n",
                scenario.name.c_str(), scenario.profile.c_str(), scenario.seed, scenario.worldSeed(), world.reaches.size(),
                world.boxes.size());
  out += line;
  for (const auto& r : world.reaches) {
    const auto [lo, hi] = std::minmax_element(r.width_m.begin(), r.width_m.end());
    std::snprintf(line, sizeof(line), "  reach %-10s %7.1f m long, %4.1f-%4.1f m wide\n", r.name.c_str(),
                  r.centerline.length_m(), *lo, *hi);
    out += line;
    for (const auto& other : world.reaches) {  // where a branch leaves another reach
      double d = 0.0;
      const double s = other.centerline.project(r.centerline.pointAt(0.0), &d);
      if (&other == &r || d > 1.0) continue;
      std::snprintf(line, sizeof(line), "  junction   %-10s starts on %s at s %.1f m\n", r.name.c_str(), other.name.c_str(), s);
      out += line;
    }
  }
  for (const auto* spans : {&world.bridges, &world.expressways, &world.monotonous_banks})
    for (const auto& s : *spans) {
      std::snprintf(line, sizeof(line), "  %-12s on %-8s s %7.1f-%7.1f m (%5.1f m)\n", s.name.c_str(), s.reach.c_str(),
                    s.s_begin_m, s.s_end_m, s.s_end_m - s.s_begin_m);
      out += line;
    }
  std::map<std::string, int> counts;
  for (const auto& b : world.boxes) ++counts[std::string(toString(b.surface))];
  out += "  surfaces:";
  for (const auto& [name, count] : counts) out += " " + name + " " + std::to_string(count);
  out += "\n";
  return out;
}

}  // namespace rivermap::sim
