#include "shared/tools/rivermap-fleet/notify_listener.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>

namespace rivermap::fleet {

NotifyListener::NotifyListener(const std::string& name) : name_(name) {
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (fd_ < 0 || name.size() + 1 > sizeof(address.sun_path)) throw std::runtime_error("notify socket " + name + ": cannot be made");
  std::memcpy(address.sun_path + 1, name.data(), name.size());  // sun_path[0] == 0: the abstract namespace
  const auto length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), length) != 0) {
    ::close(fd_);
    throw std::runtime_error("notify socket " + name + ": " + std::strerror(errno));
  }
}

NotifyListener::~NotifyListener() {
  if (fd_ >= 0) ::close(fd_);
}

bool NotifyListener::ready() {
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::recv(fd_, buffer, sizeof(buffer) - 1, 0);
    if (n <= 0) break;
    buffer[n] = 0;
    // One datagram holds newline-separated assignments; READY=1 may be any of them.
    const std::string message(buffer, static_cast<std::size_t>(n));
    if (message.rfind("READY=1", 0) == 0 || message.find("\nREADY=1") != std::string::npos) ready_ = true;
  }
  return ready_;
}

}  // namespace rivermap::fleet
