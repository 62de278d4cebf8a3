#pragma once
// The fused pose as the DDS topic rivermap/boat_pose (docs/dds-topics.md), for the autopilot and the console.
#include "client/link/shore_link.hpp"
#include "client/onboard/boat_pose.hpp"
#include "shared/dds/message_conversions.hpp"

namespace rivermap::onboard {

class DdsPoseOutput : public PoseOutput {
 public:
  explicit DdsPoseOutput(link::ShoreLink& link) : link_(link) {}
  void publish(const BoatPoseSample& pose) override {
    rivermap_msg_BoatPose message{};
    message.stamp = dds::toStamp(pose.stamp_s);
    dds::toMessage(pose.T_map_body, pose.covariance, message.pose);
    message.mode = static_cast<rivermap_msg_PositioningMode>(pose.mode);
    message.gnss_quality = static_cast<std::uint8_t>(pose.gnss_quality);
    message.last_correction_age_s = pose.last_correction_age_s;
    message.latency_ms = pose.latency_ms;
    link_.publishPose(message);
  }

 private:
  link::ShoreLink& link_;
};

}  // namespace rivermap::onboard
