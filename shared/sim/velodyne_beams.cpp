#include "shared/sim/velodyne_beams.hpp"

#include "shared/core/input_error.hpp"
#include "shared/velodyne/velodyne_calibration.hpp"
#include "shared/velodyne/velodyne_model.hpp"

namespace rivermap::sim {

std::vector<LaserBeam> velodyneBeams(const std::string& model_name) {
  const auto model = velodyne::parseVelodyneModel(model_name);
  if (!model) throw InputError("lidar model '" + model_name + "': unknown (VLP-32C, VLP-16 or HDL-32E)");
  // The sensor's nominal calibration, as a decoder reads it back: the firing azimuth less rot_correction
  // (the ROS convention) is where a laser points, and the manual's timing says when it fires.
  std::vector<LaserBeam> beams;
  for (const auto& laser : velodyne::nominalCalibration(*model).lasers)
    beams.push_back({laser.vert_correction_rad, -laser.rot_correction_rad,
                     velodyne::firingOffset_s(*model, false, 0, laser.laser_id), laser.ring});
  return beams;
}

}  // namespace rivermap::sim
