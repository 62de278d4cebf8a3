// rivermap-replay as a program, on passes generated here: a pass kept as PCD sweeps is refused naming the
// LiDAR (and --skip-lidar leaves it out), a name it lacks is refused, SIGTERM ends a replay cleanly (exit 3,
// summary, pty symlink removed). The checks that need no generated pass are CTest CLI tests (CMakeLists.txt).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "shared/core/child_process.hpp"
#include "tests/replay/replay_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::replay {
namespace {

namespace fs = std::filesystem;
const std::string kReplay = std::string(RIVERMAP_BIN_DIR) + "/rivermap-replay";

struct ProgramRun {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr
};

ProgramRun runReplay(const std::string& arguments) {
  ProgramRun result;
  FILE* pipe = ::popen((kReplay + " " + arguments + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0;) result.output.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

class replay_Cli : public rivermap::test::TempDirTest {};

TEST_F(replay_Cli, PassWithoutCapturesIsRefusedNamingTheLidar) {
  const fs::path pass = test::generateTinyPass(path("sim"), 1.0, false);
  const ProgramRun refused = runReplay(pass.string());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_CONTAINS(refused.output, "rivermap-replay: error: " + pass.string() + ": LiDAR 'vlp32c'");
  EXPECT_CONTAINS(refused.output, "kept as PCD sweeps, not as a capture");
  EXPECT_CONTAINS(refused.output, "--skip-lidar vlp32c");
  const ProgramRun nothing = runReplay(pass.string() + " --skip-lidar vlp32c --skip-lidar vlp16");
  EXPECT_EQ(nothing.exit_code, 1);
  EXPECT_CONTAINS(nothing.output, "nothing to play");
  const ProgramRun unknown = runReplay(pass.string() + " --skip-lidar hdl64");
  EXPECT_CONTAINS(unknown.output, "--skip-lidar hdl64: the pass " + pass.string() + " has no LiDAR of that name");
  const ProgramRun gnss =
      runReplay(pass.string() + " --skip-lidar vlp32c --skip-lidar vlp16 --rate 8 --nmea-udp 127.0.0.1:47999");
  EXPECT_EQ(gnss.exit_code, 0) << gnss.output;
  EXPECT_CONTAINS(gnss.output, "gnss: sent 18 NMEA lines to udp 127.0.0.1:47999");  // 6 epochs in 1 s
}

TEST_F(replay_Cli, SigtermStopsCleanly) {
  const fs::path pass = test::generateTinyPass(path("sim"), 3.0);
  const fs::path log = path("replay.log"), link = path("gnss0");
  ChildProcess replay(
      {kReplay, pass.string(), "--port-offset", "41000", "--nmea-pty", link.string(), "--start-after", "0.2"}, {},
      log.string());
  ASSERT_TRUE(replay.started());
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  replay.signal(SIGTERM);
  EXPECT_EQ(replay.wait(std::chrono::milliseconds(2000)), 3);
  EXPECT_FALSE(fs::exists(fs::symlink_status(link)));
  std::stringstream output;
  output << std::ifstream(log).rdbuf();
  EXPECT_CONTAINS(output.str(), "rivermap-replay: stopped by a signal after 0.");
  EXPECT_CONTAINS(output.str(), "vlp32c: sent ");
}

}  // namespace
}  // namespace rivermap::replay
