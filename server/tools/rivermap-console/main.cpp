// rivermap-console: the shore operations console. A DDS participant that only reads the fleet's and the
// server's status topics, and serves the page, the JSON API and a WebSocket of live updates over HTTP.
// Stops cleanly on SIGTERM or SIGINT.
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "server/console/console_service.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dds/dds_profile.hpp"
#include "shared/systemd/notifier.hpp"

namespace {

namespace fs = std::filesystem;
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

struct Options {
  rivermap::console::ConsoleSettings console;
  std::string profile, token_file, map;
  int domain = 0;
};

void addOptions(CLI::App& app, Options& o) {
  auto& c = o.console;
  app.add_option("--map", o.map, "map folder (map.json, tiles/) to draw the tiles from and list their provenance");
  app.add_option("--dds-profile", o.profile, "Cyclone DDS profile (XML; ${VAR:-default} references are expanded)");
  app.add_option("--domain", o.domain, "DDS domain id")->capture_default_str();
  app.add_option("--security", o.console.security_folder,
                 "DDS Security identity folder (deploy/pki/rivermap-pki enrol ...; docs/security.md); needed by a profile\n"
                 "with <Security> such as deploy/dds/field.xml. Default: $RIVERMAP_SECURITY_DIR")
      ->envname("RIVERMAP_SECURITY_DIR");
  app.add_option("--listen", c.http.address, "address to listen on; anything but loopback needs --token-file")
      ->capture_default_str();
  app.add_option("--port", c.http.port, "TCP port (0: any free one; the URL line says which)")->capture_default_str();
  app.add_option("--token-file", o.token_file, "file whose first line is the access token every request must carry");
  app.add_option("--web-root", c.http.web_root,
                 "folder of the built page (default: <build>/console_web, or <prefix>/share/rivermap/console_web installed)");
  app.add_option("--server-silent", c.alerts.server_silent_s, "alert 'server gone' after this long without server status [s]")
      ->capture_default_str();
  app.add_option("--boat-silent", c.alerts.boat_silent_s, "alert 'boat lost' after this long without a sample of it [s]")
      ->capture_default_str();
  app.add_option("--correction-age", c.alerts.correction_max_age_s,
                 "alert when a boat on odometry has had no correction for this long [s]")->capture_default_str();
  app.add_option("--refused", c.alerts.refused_max, "alert when a boat refuses this many corrections ...")->capture_default_str();
  app.add_option("--refused-window", c.alerts.refused_window_s, "... within this window [s]")->capture_default_str();
  app.add_option("--trail", c.trail_s, "length of each boat's trail on the map [s]")->capture_default_str();
}

// The page beside the program: in the build tree (bin/../console_web) or where `cmake --install` puts it.
fs::path defaultWebRoot() {
  const fs::path prefix = fs::canonical("/proc/self/exe").parent_path().parent_path();
  for (const fs::path& candidate : {prefix / "console_web", prefix / "share/rivermap/console_web"})
    if (fs::exists(candidate / "index.html")) return candidate;
  return prefix / "console_web";
}

std::string readToken(const std::string& path) {
  std::ifstream in(path);
  std::string token;
  if (!in || !std::getline(in, token)) throw rivermap::InputError(path + ": cannot read the access token");
  while (!token.empty() && (token.back() == '\r' || token.back() == ' ')) token.pop_back();
  if (token.size() < 16) throw rivermap::InputError(path + ": the access token is shorter than 16 characters");
  return token;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rivermap-console: the shore operations console. Reads the fleet's and the server's status topics over\n"
      "DDS (it publishes nothing) and serves, over HTTP, a page with the river map, the boats, the fleet table,\n"
      "the server panel, the tile catalog and the alerts, updated live through a WebSocket, and a JSON API\n"
      "(/api/fleet, /api/server, /api/boats/<id>, /api/tiles, /api/alerts; docs/console.md). Listens on\n"
      "127.0.0.1 unless --listen says otherwise; another address needs --token-file. Prints the page's URL\n"
      "once it listens. Stops cleanly on SIGTERM / SIGINT."};
  Options o;
  addOptions(app, o);
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  try {
    auto& c = o.console;
    c.domain = o.domain;
    if (!o.profile.empty()) c.profile_xml = rivermap::dds::loadProfile(o.profile);
    if (!o.token_file.empty()) c.http.token = readToken(o.token_file);
    if (c.http.web_root.empty()) c.http.web_root = defaultWebRoot();
    if (!fs::exists(c.http.web_root / "index.html"))
      throw rivermap::InputError(c.http.web_root.string() + ": no index.html (the page is built by the CMake build; see --web-root)");
    c.map_folder = o.map;
    rivermap::console::ConsoleService console(c);
    const std::string host = c.http.address == "0.0.0.0" ? "127.0.0.1" : c.http.address;
    std::printf("rivermap-console: listening on http://%s:%u/%s\n", host.c_str(), console.port(),
                c.http.token.empty() ? "" : "?token=<the token>");
    std::fflush(stdout);
    rivermap::systemd::Notifier systemd;
    systemd.ready("console on port " + std::to_string(console.port()));
    console.run(g_stop, [&](double now_s) { systemd.alive(now_s); });
    systemd.stopping();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-console: %s\n", error.what());
    return 1;
  }
  return 0;
}
