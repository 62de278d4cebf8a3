#pragma once
// A program started by another (rivermap-fleet starts the server and the boats; tests start the real
// rivermap-server), with extra environment and its output appended to a file; killed and reaped when the
// owner is done, and sent SIGTERM by the kernel when the owner dies without that, so that a failing run
// never leaves a process behind.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace rivermap {

class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::vector<std::pair<std::string, std::string>>& env,
               const std::string& output_file = "/dev/null") {
    const pid_t parent = ::getpid();
    std::fflush(nullptr);  // or the child would write the parent's unflushed output again
    pid_ = ::fork();
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // a parent that dies (a crash, a kill) takes its children with it
      if (::getppid() != parent) std::_Exit(127);  // it died before that took effect
      for (const auto& [name, value] : env) ::setenv(name.c_str(), value.c_str(), 1);
      if (FILE* out = std::freopen(output_file.c_str(), "a", stdout)) (void)out;
      if (FILE* err = std::freopen(output_file.c_str(), "a", stderr)) (void)err;
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      std::_Exit(127);
    }
  }
  ~ChildProcess() {
    if (running()) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  bool running() {
    if (pid_ <= 0 || exited_) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      status_ = status;
    }
    return !exited_;
  }
  void signal(int sig) {
    if (running()) ::kill(pid_, sig);
  }
  /// Waits for the exit; the exit code, 128 + signal when killed, -1 on timeout.
  int wait(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (running() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!exited_) return -1;
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

}  // namespace rivermap
