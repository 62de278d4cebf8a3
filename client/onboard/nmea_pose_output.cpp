#include "client/onboard/nmea_pose_output.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>

#include "client/positioning/pose_track.hpp"
#include "client/sensors/serial_port.hpp"
#include "shared/core/input_error.hpp"
#include "shared/nmea/nmea_writer.hpp"

namespace rivermap::onboard {

namespace {

constexpr double kCorrectionFresh_s = 30.0;
constexpr double kDeg = 180.0 / M_PI;

nmea::SolutionKind qualityOf(const BoatPoseSample& pose) {
  switch (pose.mode) {
    case BoatMode::kOutdoor: return nmea::SolutionKind::kRtkFixed;
    case BoatMode::kIndoor:
      return pose.last_correction_age_s >= 0.0 && pose.last_correction_age_s < kCorrectionFresh_s ? nmea::SolutionKind::kRtkFloat
                                                                                                   : nmea::SolutionKind::kDeadReckoning;
    case BoatMode::kGnssOnly: return static_cast<nmea::SolutionKind>(pose.gnss_quality);
    default: return nmea::SolutionKind::kNone;
  }
}

sockaddr_in udpAddress(const std::string& host_port) {
  const auto colon = host_port.rfind(':');
  sockaddr_in address{};
  address.sin_family = AF_INET;
  const std::string host = host_port.substr(0, colon == std::string::npos ? 0 : colon);
  const int port = colon == std::string::npos ? 0 : std::atoi(host_port.c_str() + colon + 1);
  if (colon == std::string::npos || port <= 0 || port > 65535 || ::inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1)
    throw InputError("NMEA output '" + host_port + "': expected IPV4:PORT, e.g. 192.168.1.50:10110");
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  return address;
}

}  // namespace

NmeaPoseOutput::NmeaPoseOutput(const NmeaOutputSettings& settings, const geo::ProjectionSpec& projection)
    : settings_(settings), projection_(projection) {
  if (!settings.udp.empty()) {
    udp_to_ = udpAddress(settings.udp);
    udp_fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    const int yes = 1;
    ::setsockopt(udp_fd_, SOL_SOCKET, SO_BROADCAST, &yes, sizeof(yes));
  }
  if (!settings.serial.empty()) {
    std::string why;
    serial_fd_ = ::open(settings.serial.c_str(), O_WRONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (serial_fd_ < 0) throw InputError("NMEA output " + settings.serial.string() + ": cannot open for writing");
    if (::isatty(serial_fd_) && !sensors::configureSerial(serial_fd_, settings.baud, why))
      throw InputError("NMEA output " + settings.serial.string() + ": " + why);
  }
}

NmeaPoseOutput::~NmeaPoseOutput() {
  if (udp_fd_ >= 0) ::close(udp_fd_);
  if (serial_fd_ >= 0) ::close(serial_fd_);
}

std::vector<std::string> NmeaPoseOutput::sentences(const BoatPoseSample& pose) const {
  const nmea::SolutionKind kind = qualityOf(pose);
  if (kind == nmea::SolutionKind::kNone) return {};
  const Eigen::Vector3d p = pose.T_map_body.translation();
  const geo::Geodetic g = projection_.toGeodetic(p);
  nmea::GnssFix fix;
  fix.stamp_s = pose.stamp_s;
  fix.talker = settings_.talker;
  fix.kind = kind;
  fix.latitude_deg = g.latitude_deg;
  fix.longitude_deg = g.longitude_deg;
  fix.geoid_separation_m = projection_.spec().geoid_separation_m;
  fix.altitude_msl_m = g.height_ellipsoidal_m - fix.geoid_separation_m;
  fix.satellites_used = 12;
  fix.hdop = 1.0;
  // Map yaw (counter-clockwise from grid east) to true heading (clockwise from true north).
  const double convergence_rad = projection_.gridConvergence_rad(p);
  const auto trueDeg = [&](double map_yaw_rad) {
    return std::fmod((M_PI / 2.0 - map_yaw_rad + convergence_rad) * kDeg + 720.0, 360.0);
  };
  fix.heading_deg = trueDeg(positioning::yawOf(pose.T_map_body.linear()));
  fix.speed_mps = pose.speed_mps;
  fix.course_deg = trueDeg(pose.course_rad);
  return {nmea::formatGga(fix), nmea::formatRmc(fix), nmea::formatHdt(fix)};
}

void NmeaPoseOutput::publish(const BoatPoseSample& pose) {
  for (const std::string& sentence : sentences(pose)) {
    const std::string line = sentence + "\r\n";
    if (udp_fd_ >= 0 && ::sendto(udp_fd_, line.data(), line.size(), 0, reinterpret_cast<const sockaddr*>(&udp_to_),
                                 sizeof(udp_to_)) < 0)
      ++errors_;
    if (serial_fd_ >= 0 && ::write(serial_fd_, line.data(), line.size()) < 0) ++errors_;  // a full port drops, never blocks
    ++sent_;
  }
}

}  // namespace rivermap::onboard
