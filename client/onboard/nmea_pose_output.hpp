#pragma once
// The fused pose as NMEA 0183 for the autopilots and chart plotters that speak it: GGA (position and a
// quality that says what backs it), RMC (speed and course over ground), HDT (true heading), once per pose, to
// a UDP address (as many plotters listen, port 10110) and/or a serial port (4800 baud, NMEA's own rate).
// Quality: 4 (RTK fixed) outdoors; 5 (float) indoors while a shore correction is under 30 s old; 6 (dead
// reckoning) indoors otherwise; GNSS-only mode passes the receiver's own; lost or initializing sends nothing.
#include <netinet/in.h>

#include <string>

#include "client/onboard/boat_config.hpp"
#include "client/onboard/boat_pose.hpp"
#include "shared/geo/map_projection.hpp"

namespace rivermap::onboard {

class NmeaPoseOutput : public PoseOutput {
 public:
  /// Throws InputError naming the address or the port when it cannot be used.
  NmeaPoseOutput(const NmeaOutputSettings& settings, const geo::ProjectionSpec& projection);
  ~NmeaPoseOutput() override;
  NmeaPoseOutput(const NmeaPoseOutput&) = delete;
  NmeaPoseOutput& operator=(const NmeaPoseOutput&) = delete;

  void publish(const BoatPoseSample& pose) override;
  /// The three sentences of a pose, without line endings (GGA, RMC, HDT); empty when nothing is sent.
  std::vector<std::string> sentences(const BoatPoseSample& pose) const;
  std::size_t sent() const { return sent_; }
  std::size_t errors() const { return errors_; }

 private:
  NmeaOutputSettings settings_;
  geo::MapProjection projection_;
  int udp_fd_ = -1, serial_fd_ = -1;
  sockaddr_in udp_to_{};
  std::size_t sent_ = 0, errors_ = 0;
};

}  // namespace rivermap::onboard
