// The capture law's gains. See capture.hpp.
#include "magadcs/design/capture.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "magadcs/design/design.hpp"
#include "magadcs/error.hpp"
#include "magadcs/orbit/elements.hpp"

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

namespace {
double radius(const sim::Scenario& sc, double n, double bandwidth, double damping, double period) {
  const CaptureGains g = scaled_pd_gains(sc.spacecraft.inertia, n, bandwidth, damping);
  DesignSpec spec;
  spec.kind = LawKind::pd;
  spec.law = MomentLaw::projection;
  spec.Kp = g.kp_Nm_per_rad * Eigen::Matrix3d::Identity();
  spec.Kd = g.kd_Nms_per_rad * Eigen::Matrix3d::Identity();
  spec.sample_period_s = period;
  return design(sc, spec).floquet.spectral_radius;
}
}  // namespace

CaptureChoice choose_scaled_pd(const sim::Scenario& sc, double sample_period_s) {
  const double a = orbit::to_elements(sc.orbit0, sc.mu).a_m;
  const double n = std::sqrt(sc.mu / (a * a * a));
  CaptureChoice best;
  best.spectral_radius = radius(sc, n, best.bandwidth, best.damping, sample_period_s);
  best.evaluated = 1;
  if (best.spectral_radius <= kCaptureRadius) return best;
  for (const double b : kCaptureBandwidths)
    for (const double z : kCaptureDampings) {
      if (b == kCaptureBandwidth && z == kCaptureDamping) continue;
      const double r = radius(sc, n, b, z, sample_period_s);
      ++best.evaluated;
      if (r < best.spectral_radius) best.bandwidth = b, best.damping = z, best.spectral_radius = r;
    }
  return best;
}

}  // namespace magadcs::control
