// What the simulated sensors share (magnetometer.hpp, gyro.hpp, sun_sensors.hpp,
// vector_camera.hpp): the axes of a sensor (scale factor and misalignment) and its saturation
// and quantisation. Their noise comes from the run's seed through magadcs/random.hpp.
#pragma once

#include <Eigen/Core>

#include "magadcs/random.hpp"

namespace magadcs::control {

// (1 + diag(s)) R_sb: a sensor's reading of a body vector x is this times x, with R_sb the
// rotation by the small rotation vector phi, mapping body components to the sensor's (as eq.
// 3.24), and s its scale factors.
Eigen::Matrix3d sensor_axes(const Eigen::Vector3d& scale_factor, const Eigen::Vector3d& misalignment_rad);

// Per axis: clipped to +-range, then rounded to a multiple of quantum (0: not quantised).
Eigen::Vector3d saturate_and_quantise(Eigen::Vector3d y, double range, double quantum);

}  // namespace magadcs::control
