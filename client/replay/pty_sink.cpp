#include "client/replay/pty_sink.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "shared/core/input_error.hpp"

namespace rivermap::replay {
namespace fs = std::filesystem;
namespace {

// A master whose slave is raw (no echo, no CR/LF translation) and closed: a client opens it by name.
int openRawPty(fs::path& slave_path) {
  int master = -1, slave = -1;
  char name[PATH_MAX] = {};
  if (::openpty(&master, &slave, name, nullptr, nullptr) != 0)
    throw std::runtime_error(std::string("cannot open a pseudo-terminal: ") + std::strerror(errno));
  termios tty{};
  ::tcgetattr(slave, &tty);
  ::cfmakeraw(&tty);
  ::tcsetattr(slave, TCSANOW, &tty);
  ::close(slave);  // held open, it would keep lines for a reader that is not there
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  slave_path = name;
  return master;
}

void makeLink(const fs::path& link, const fs::path& target) {
  std::error_code error;
  const auto status = fs::symlink_status(link, error);
  if (fs::exists(status) && !fs::is_symlink(status))
    throw InputError("--nmea-pty " + link.string() + ": exists and is not a symlink; not replacing it");
  if (fs::is_symlink(status)) fs::remove(link, error);
  fs::create_symlink(target, link, error);
  if (error) throw InputError("--nmea-pty " + link.string() + ": cannot make the symlink: " + error.message());
}

}  // namespace

PtySink::PtySink(fs::path link) : link_(std::move(link)) {
  master_fd_ = openRawPty(slave_path_);
  try {
    makeLink(link_, slave_path_);
  } catch (...) {
    ::close(master_fd_);
    throw;
  }
}

PtySink::~PtySink() {
  std::error_code error;
  if (fs::is_symlink(fs::symlink_status(link_, error)) && fs::read_symlink(link_, error) == slave_path_)
    fs::remove(link_, error);
  ::close(master_fd_);
}

// The master polls as hung up while no one has the slave open.
bool PtySink::readerAttached() const {
  pollfd state{master_fd_, POLLOUT, 0};
  return ::poll(&state, 1, 0) >= 0 && (state.revents & POLLHUP) == 0;
}

bool PtySink::send(const TimedMessage& message) {
  if (!readerAttached()) return ++stats_.unread, true;
  const ssize_t n = ::write(master_fd_, message.data, message.size);
  if (n == static_cast<ssize_t>(message.size)) return ++stats_.written, true;
  if (n >= 0 || errno == EAGAIN) return ++stats_.overrun, true;
  return false;
}

std::string PtySink::describe() const { return "pty " + link_.string() + " -> " + slave_path_.string(); }

}  // namespace rivermap::replay
