#include "client/replay/udp_sink.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "shared/core/input_error.hpp"

namespace rivermap::replay {
namespace {

std::uint32_t resolveIpv4(const std::string& host) {
  in_addr literal{};
  if (::inet_pton(AF_INET, host.c_str(), &literal) == 1) return literal.s_addr;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int status = ::getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (status != 0 || found == nullptr)
    throw InputError("host '" + host + "': no IPv4 address (" + ::gai_strerror(status) + ")");
  const std::uint32_t address = reinterpret_cast<const sockaddr_in*>(found->ai_addr)->sin_addr.s_addr;
  ::freeaddrinfo(found);
  return address;
}

}  // namespace

UdpSink::UdpSink(const UdpSinkSettings& settings) : address_(resolveIpv4(settings.host)), settings_(settings) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("UDP socket: ") + std::strerror(errno));
  const int yes = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_BROADCAST, &yes, sizeof(yes));
  ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &settings.send_buffer_bytes, sizeof(settings.send_buffer_bytes));
}

UdpSink::~UdpSink() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSink::send(const TimedMessage& message) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(settings_.port != 0 ? settings_.port : message.port);
  to.sin_addr.s_addr = address_;
  const ssize_t sent = ::sendto(fd_, message.data, message.size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  if (sent == static_cast<ssize_t>(message.size)) return true;
  last_error_ = sent < 0 ? std::strerror(errno) : "datagram cut short";
  return false;
}

std::string UdpSink::describe() const {
  if (!settings_.label.empty()) return settings_.label;
  return "udp " + settings_.host + (settings_.port != 0 ? ":" + std::to_string(settings_.port) : "");
}

}  // namespace rivermap::replay
