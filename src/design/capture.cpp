// The capture law's gains. See capture.hpp.
#include "magadcs/design/capture.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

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

CaptureGains scaled_pd_gains(const sim::Scenario& sc, double bandwidth, double damping) {
  return scaled_pd_gains(sc.spacecraft.inertia,
                         orbit::mean_motion_radps(orbit::to_elements(sc.orbit0, sc.mu).a_m, sc.mu), bandwidth, damping);
}

DesignSpec scaled_pd_spec(const CaptureGains& g, double sample_period_s) {
  DesignSpec spec;
  spec.kind = LawKind::pd;
  spec.law = MomentLaw::projection;
  spec.Kp = g.kp_Nm_per_rad * Eigen::Matrix3d::Identity();
  spec.Kd = g.kd_Nms_per_rad * Eigen::Matrix3d::Identity();
  spec.sample_period_s = sample_period_s;
  return spec;
}

namespace {
double radius(const sim::Scenario& sc, double bandwidth, double damping, double period) {
  return design(sc, scaled_pd_spec(scaled_pd_gains(sc, bandwidth, damping), period)).floquet.spectral_radius;
}
}  // namespace

CaptureChoice choose_scaled_pd(const sim::Scenario& sc, double sample_period_s) {
  CaptureChoice best;
  best.spectral_radius = radius(sc, best.bandwidth, best.damping, sample_period_s);
  best.evaluated = 1;
  if (best.spectral_radius <= kCaptureRadius) return best;
  for (const double b : kCaptureBandwidths)
    for (const double z : kCaptureDampings) {
      if (b == kCaptureBandwidth && z == kCaptureDamping) continue;
      const double r = radius(sc, b, z, sample_period_s);
      ++best.evaluated;
      if (r < best.spectral_radius) best.bandwidth = b, best.damping = z, best.spectral_radius = r;
    }
  return best;
}

}  // namespace magadcs::control
