// The capture law's gains. See capture.hpp.
#include "magadcs/design/capture.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "magadcs/error.hpp"

namespace magadcs::control {

CaptureGains scaled_pd_gains(const Inertia& I, double mean_motion_radps, double bandwidth, double damping) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!positive(mean_motion_radps)) throw Error("capture gains: the mean motion must be positive and finite");
  if (!positive(bandwidth)) throw Error("modes.capture.bandwidth: must be positive and finite");
  if (!positive(damping)) throw Error("modes.capture.damping: must be positive and finite");
  constexpr double kMeanProjection = 2.0 / 3.0;  // the mean eigenvalue of I - b b^T over all b
  CaptureGains g;
  g.J_max_kgm2 = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I.matrix(), Eigen::EigenvaluesOnly)
                     .eigenvalues()
                     .maxCoeff();
  g.natural_frequency_radps = bandwidth * mean_motion_radps;
  const double wn = g.natural_frequency_radps;
  g.kp_Nm_per_rad = g.J_max_kgm2 * wn * wn / kMeanProjection;
  g.kd_Nms_per_rad = 2.0 * damping * wn * g.J_max_kgm2 / kMeanProjection;
  return g;
}

}  // namespace magadcs::control
