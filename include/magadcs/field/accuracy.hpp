// How far a simpler field model is from a fuller one over a spherical shell (thesis sec. 2.3.3).
#pragma once

#include <functional>

#include <Eigen/Core>

#include "magadcs/field/model.hpp"

namespace magadcs::field {

struct ShellError {
  double max_magnitude;  // max over the shell of | |B_approx| - |B| | / |B|
  double rms_magnitude;  // RMS of the same
  double max_angle_rad;  // max angle between B_approx and B
};

// Compares approx(r) with reference(r) [T, ECEF] on `points` points spread evenly over the
// sphere of radius r_m (a Fibonacci lattice).
ShellError shell_error(const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& approx,
                       const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& reference, double r_m,
                       int points = 20000);

}  // namespace magadcs::field
