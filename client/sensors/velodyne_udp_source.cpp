#include "client/sensors/velodyne_udp_source.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace rivermap::sensors {

using velodyne::classifyDatagram;
using velodyne::kDataPacketSize;
namespace {

constexpr std::size_t kMaxDatagram = 65536;

double hostNow_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Binds a non-blocking UDP socket; returns it and the port actually bound.
int bindUdp(const std::string& address, std::uint16_t port, int buffer_bytes, std::uint16_t& bound_port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("UDP socket: ") + std::strerror(errno));
  const int yes = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));  // restart while the old socket lingers
  ::setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &yes, sizeof(yes));
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buffer_bytes, sizeof(buffer_bytes));
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(port);
  if (::inet_pton(AF_INET, address.c_str(), &local.sin_addr) != 1) {
    ::close(fd);
    throw std::runtime_error("UDP bind address '" + address + "' is not an IPv4 address");
  }
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw std::runtime_error("cannot bind UDP " + address + ":" + std::to_string(port) + ": " + why);
  }
  socklen_t length = sizeof(local);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &length);
  bound_port = ntohs(local.sin_port);
  return fd;
}

}  // namespace

VelodyneUdpSource::VelodyneUdpSource(const UdpSourceSettings& settings)
    : ports_(settings.ports), buffer_(kMaxDatagram) {
  data_fd_ = bindUdp(settings.bind_address, settings.ports.data, settings.receive_buffer_bytes, data_port_);
  try {
    position_fd_ = bindUdp(settings.bind_address, settings.ports.position, 1 << 16, position_port_);
  } catch (...) {
    ::close(data_fd_);
    throw;
  }
  ports_ = {data_port_, position_port_};
}

VelodyneUdpSource::~VelodyneUdpSource() {
  if (data_fd_ >= 0) ::close(data_fd_);
  if (position_fd_ >= 0) ::close(position_fd_);
}

bool VelodyneUdpSource::receiveFrom(int fd, VelodynePacket& out) {
  for (;;) {
    const ssize_t n = ::recv(fd, buffer_.data(), buffer_.size(), 0);
    if (n < 0) return false;  // EAGAIN: nothing (more) queued
    const std::uint16_t port = fd == data_fd_ ? ports_.data : ports_.position;
    if (!classifyDatagram(port, static_cast<std::size_t>(n), ports_, out.kind, stats_)) continue;
    out.host_stamp_s = hostNow_s();
    out.data = buffer_.data();
    out.size = static_cast<std::size_t>(n);
    return true;
  }
}

bool VelodyneUdpSource::next(VelodynePacket& out, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    if (receiveFrom(data_fd_, out) || receiveFrom(position_fd_, out)) return true;
    const double left_s = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left_s <= 0) return false;
    pollfd fds[2] = {{data_fd_, POLLIN, 0}, {position_fd_, POLLIN, 0}};
    const int ready = ::poll(fds, 2, static_cast<int>(std::ceil(left_s * 1000.0)));
    if (ready < 0 && errno != EINTR) return false;
  }
}

}  // namespace rivermap::sensors
