#include "shared/sim/world_json.hpp"

#include <nlohmann/json.hpp>

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/json_file.hpp"

namespace rivermap::sim {

namespace {

using nlohmann::json;

json spansToJson(const std::vector<ReachSpan>& spans) {
  json out = json::array();
  for (const auto& s : spans) out.push_back({{"name", s.name}, {"reach", s.reach}, {"s_begin_m", s.s_begin_m}, {"s_end_m", s.s_end_m}});
  return out;
}

std::vector<ReachSpan> spansFromJson(const json& j, const std::string& where) {
  std::vector<ReachSpan> spans;
  for (const auto& s : j) {
    try {
      spans.push_back({s.at("name").get<std::string>(), s.at("reach").get<std::string>(), s.at("s_begin_m").get<double>(),
                       s.at("s_end_m").get<double>()});
    } catch (const json::exception& e) {
      throw InputError(where + ": " + e.what());
    }
  }
  return spans;
}

double round4(double v) { return std::round(v * 1e4) / 1e4; }

}  // namespace

void writeWorldJson(const std::filesystem::path& path, const World& world, const std::vector<std::string>& pass_names) {
  json boxes = json::array();
  for (const auto& b : world.boxes) {
    json passes = json::array();
    for (size_t i = 0; i < pass_names.size(); ++i)
      if (b.passes & (PassMask{1} << i)) passes.push_back(pass_names[i]);
    boxes.push_back({{"class", toString(b.surface)},
                     {"center_m", {round4(b.center_m.x()), round4(b.center_m.y()), round4(b.center_m.z())}},
                     {"half_extents_m", {round4(b.half_extents_m.x()), round4(b.half_extents_m.y()), round4(b.half_extents_m.z())}},
                     {"yaw_rad", b.yaw_rad},
                     {"reflectivity", b.reflectivity},
                     {"passes", passes}});
  }
  json reaches = json::array();
  for (const auto& r : world.reaches) {
    json points = json::array();
    for (const auto& p : r.centerline.points()) points.push_back({round4(p.x()), round4(p.y())});
    json widths = json::array();
    for (double w : r.width_m) widths.push_back(round4(w));
    reaches.push_back({{"name", r.name}, {"centerline_m", points}, {"width_m", widths}});
  }
  const json root = {{"format", "rivermap-world"}, {"format_version", 1}, {"passes", pass_names},
                     {"reaches", reaches}, {"bridges", spansToJson(world.bridges)},
                     {"expressways", spansToJson(world.expressways)},
                     {"monotonous_banks", spansToJson(world.monotonous_banks)},
                     {"bare_banks", spansToJson(world.bare_banks)}, {"boxes", boxes}};
  io::writeFileAtomically(path, root.dump() + "\n");
}

World readWorldJson(const std::filesystem::path& path, std::vector<std::string>* pass_names) {
  const std::string where = path.string();
  const json root = io::readJsonFile(path);
  if (!root.is_object() || root.value("format", "") != "rivermap-world") throw InputError(where + ": field 'format' is not 'rivermap-world'");
  World world;
  try {
    const auto names = root.at("passes").get<std::vector<std::string>>();
    if (pass_names) *pass_names = names;
    for (const auto& r : root.at("reaches")) {
      Reach reach;
      reach.name = r.at("name").get<std::string>();
      std::vector<Eigen::Vector2d> points;
      for (const auto& p : r.at("centerline_m")) points.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
      reach.centerline = Polyline(points);
      reach.width_m = r.at("width_m").get<std::vector<double>>();
      world.reaches.push_back(std::move(reach));
    }
    for (size_t i = 0; i < root.at("boxes").size(); ++i) {
      const json& b = root.at("boxes")[i];
      Box box;
      const std::string surface = b.at("class").get<std::string>();
      if (!parseSurfaceClass(surface, box.surface))
        throw InputError(where + ": boxes[" + std::to_string(i) + "].class: unknown '" + surface + "'");
      for (int a = 0; a < 3; ++a) {
        box.center_m[a] = b.at("center_m").at(static_cast<size_t>(a)).get<double>();
        box.half_extents_m[a] = b.at("half_extents_m").at(static_cast<size_t>(a)).get<double>();
      }
      box.yaw_rad = b.at("yaw_rad").get<double>();
      box.reflectivity = b.at("reflectivity").get<float>();
      box.passes = 0;
      for (const auto& p : b.at("passes"))
        for (size_t k = 0; k < names.size(); ++k)
          if (names[k] == p.get<std::string>()) box.passes |= PassMask{1} << k;
      world.boxes.push_back(box);
    }
    world.bridges = spansFromJson(root.at("bridges"), where + ": bridges");
    world.expressways = spansFromJson(root.at("expressways"), where + ": expressways");
    world.monotonous_banks = spansFromJson(root.at("monotonous_banks"), where + ": monotonous_banks");
    if (root.contains("bare_banks")) world.bare_banks = spansFromJson(root.at("bare_banks"), where + ": bare_banks");
  } catch (const json::exception& e) {
    throw InputError(where + ": " + e.what());
  }
  return world;
}

}  // namespace rivermap::sim
