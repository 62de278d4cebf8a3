#pragma once
// rivermap-console started by a test or a benchmark: the port it listens on, read from the URL line it prints
// once it listens (it is started with --port 0).
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <thread>

#include "shared/core/child_process.hpp"

namespace rivermap::test {

/// The port from `log` (the console's output), waiting up to `timeout`; 0 when it exits or never says.
inline unsigned short waitForConsolePort(const std::filesystem::path& log, ChildProcess& console,
                                         std::chrono::seconds timeout = std::chrono::seconds(20)) {
  const std::regex url(R"(listening on http://127\.0\.0\.1:(\d+)/)");
  for (const auto until = std::chrono::steady_clock::now() + timeout; std::chrono::steady_clock::now() < until;) {
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::smatch match;
    if (std::regex_search(text, match, url)) return static_cast<unsigned short>(std::stoi(match[1]));
    if (!console.running()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return 0;
}

}  // namespace rivermap::test
