// The flight hardware in the loop (docs/hardware_loop.md) against closed forms, analytic decay
// rates and invariances: the ideal hardware costs nothing, duty cycling's mean torque, the
// blanking window, B-dot's exponential decay, the Avanzini-Giulietti gain's optimum, the mode
// manager's hysteresis and the run's reproducibility from its seed.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "magadcs/control/bdot.hpp"
#include "magadcs/control/magnetometer.hpp"
#include "magadcs/control/modes.hpp"
#include "magadcs/control/pd.hpp"
#include "magadcs/control/torquer_drive.hpp"
#include "magadcs/design/detumble.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

Scenario hokiesat() {
  Scenario sc;
  sc.epoch = Epoch::parse("1999-07-27T02:51:34.6");
  sc.orbit0 = orbit::to_state({6764.44e3, 0.0, 51.6 * kDeg, 356.9 * kDeg, 0.0, 0.0});
  sc.field.dipole = field::DipoleField::tilted(field::builtin_model("thesis-b1").coefficients_at(2000.0));
  sc.spacecraft.inertia = Inertia::diagonal(1.0, 1.4, 0.6);
  sc.spacecraft.limits.max_Am2 = Eigen::Vector3d::Constant(1.0);
  sc.q_bo0 = Quaternion::from_axis_angle(Eigen::Vector3d(1, 2, 3).normalized(), 20 * kDeg);
  sc.w0_radps = {2e-4, -1e-4, 3e-4};
  sc.integrator.method = Integrator::rk4;
  sc.integrator.step_s = 1.0;
  sc.duration_s = 6000.0;
  sc.output_step_s = 10.0;
  return sc;
}

control::PdController pd(double period_s) {
  return control::PdController(0.3 * Eigen::Matrix3d::Identity(), 60.0 * Eigen::Matrix3d::Identity(),
                               control::MomentLaw::mapping, period_s);
}

// Hardware parts that are given but ideal: no noise, bias, scale, misalignment, coupling,
// quantisation or saturation; no time constant, PWM steps or blanking; duty 1.
Hardware ideal_hardware() {
  Hardware hw;
  hw.magnetometer = control::MagnetometerSpec{};
  control::TorquerSpec t;
  t.resistance_ohm = Eigen::Vector3d(20.0, 25.0, 30.0);
  t.turns_area_m2 = Eigen::Vector3d(2.0, 2.5, 3.0);
  hw.torquers = t;
  return hw;
}

double worst_difference(const Result& a, const Result& b) {
  EXPECT_EQ(a.history.size(), b.history.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < std::min(a.history.size(), b.history.size()); ++k) {
    const Sample &x = a.history[k], &y = b.history[k];
    worst = std::max({worst, (x.q_bi.coeffs() - y.q_bi.coeffs()).cwiseAbs().maxCoeff(),
                      (x.w_bi_radps - y.w_bi_radps).cwiseAbs().maxCoeff() * 1e3,
                      (x.M_applied_Am2 - y.M_applied_Am2).cwiseAbs().maxCoeff()});
  }
  return worst;
}

// Acceptance 1: the ideal hardware reproduces the runs without it, for a continuous law and for
// a sampled one (the zero-order hold at 1 s): 1e-10, the bound (the two take the same
// arithmetic, so they agree to the last bit in practice). The power column is R (M / N A)^2
// summed over the axes (eq. A.1-A.2), from the applied moment.
TEST(HardwareLoop, IdealHardwareCostsNothing) {
  for (const double period : {0.0, 1.0}) {
    Scenario sc = hokiesat();
    const Result plain = simulate(sc, pd(period));
    sc.hardware = ideal_hardware();
    const Result with = simulate(sc, pd(period));
    const double worst = worst_difference(plain, with);
    EXPECT_LE(worst, 1e-10) << "period " << period;
    const control::TorquerSpec& t = *sc.hardware.torquers;
    double worst_p = 0.0;
    for (const Sample& s : with.history) {
      double P = 0.0;
      for (int i = 0; i < 3; ++i) P += t.resistance_ohm[i] * std::pow(s.M_applied_Am2[i] / t.turns_area_m2[i], 2);
      worst_p = std::max(worst_p, std::abs(s.coil_power_W - P) / std::max(P, 1e-30));
      EXPECT_EQ(s.B_measured_body_T, s.B_body_T);  // the ideal magnetometer reads the truth
    }
    EXPECT_LT(worst_p, 1e-14);
    EXPECT_GT(with.summary.coil_energy_J, 0.0);
    std::cout << "[ measured ] ideal hardware, period " << period << " s: worst difference " << worst
              << ", power relative " << worst_p << "\n";
  }
}

// A sampled law that always asks for the same moment: the drive's pattern alone.
class ConstantMoment final : public control::Controller {
 public:
  ConstantMoment(const Eigen::Vector3d& m, double period) : m_(m), period_(period) {}
  [[nodiscard]] std::string name() const override { return "constant"; }
  Eigen::Vector3d command(const control::Measurement&) override { return m_; }
  [[nodiscard]] double sample_period_s() const override { return period_; }
  [[nodiscard]] std::unique_ptr<Controller> clone() const override { return std::make_unique<ConstantMoment>(*this); }

 private:
  Eigen::Vector3d m_;
  double period_;
};

// A body so heavy that it does not turn: the field in body axes stays what it was, and the
// angular momentum gained is the integral of M x B.
Scenario fixed_field_bench(const Eigen::Vector3d& B_eci_T) {
  Scenario sc = hokiesat();
  sc.gravity_gradient = false;
  sc.spacecraft.inertia = Inertia::diagonal(1e7, 1e7, 1e7);
  sc.spacecraft.limits = control::MomentLimits{};
  sc.field.uniform_eci_T = B_eci_T;
  sc.w0_radps.setZero();
  sc.w0_frame = RateFrame::body_inertial;
  return sc;
}

// The closed form of a coil's moment over intervals of constant target (the L-R circuit's
// step response), integrated: per interval of length L from m0 to target m*,
//   int m dt = m* L + (m0 - m*) tau (1 - e^(-L/tau)),  int m^2 dt = m*^2 L + 2 m* (m0 - m*) tau
//   (1 - e^(-L/tau)) + (m0 - m*)^2 tau/2 (1 - e^(-2L/tau)),  m(L) = m* + (m0 - m*) e^(-L/tau).
struct CoilIntegrals {
  double m = 0.0, m2 = 0.0, end = 0.0;
};
CoilIntegrals coil_over_periods(double target, double tau, double T, double tb, double duty, int periods) {
  CoilIntegrals c;
  const double on = duty * (T - tb);
  auto interval = [&](double L, double mstar) {
    const double d = c.end - mstar;
    const double e1 = tau > 0.0 ? -std::expm1(-L / tau) : 1.0, e2 = tau > 0.0 ? -std::expm1(-2.0 * L / tau) : 1.0;
    c.m += mstar * L + (tau > 0.0 ? d * tau * e1 : 0.0);
    c.m2 += mstar * mstar * L + (tau > 0.0 ? 2.0 * mstar * d * tau * e1 + d * d * 0.5 * tau * e2 : 0.0);
    c.end = tau > 0.0 ? mstar + d * std::exp(-L / tau) : mstar;
  };
  for (int k = 0; k < periods; ++k) {
    interval(tb, 0.0);
    interval(on, target);
    interval(T - tb - on, 0.0);
  }
  return c;
}

// Acceptance 2a: duty cycling. A constant command m through the drive (blanking 0.3 s of a 2 s
// period, duty 0.6, per-axis L/R of 50, 20 and 120 ms) in a fixed field B: the angular momentum
// gained over 10 periods is (int m dt) x B with the coil's closed form above, for RK4 (which
// applies each step's exact mean moment) and Dormand-Prince (which sees the moment at each
// stage); the coils' energy is R / (N A)^2 int m^2 dt. Tolerance 1e-9 relative: the body turns
// by 1e-10 rad over the run (|M x B| t^2 / 2 I), and the adaptive steps' error is 1e-12.
TEST(HardwareLoop, DutyCycleMeanTorqueMatchesClosedForm) {
  const Eigen::Vector3d B(2.1e-5, -3.4e-5, 1.2e-5), m(0.12, -0.07, 0.09), tau(0.05, 0.02, 0.12);
  const double T = 2.0, tb = 0.3, duty = 0.6;
  const int periods = 10;
  for (const Integrator method : {Integrator::rk4, Integrator::dopri5}) {
    Scenario sc = fixed_field_bench(B);
    control::TorquerSpec t;
    t.time_constant_s = tau, t.blanking_s = tb, t.duty = duty;
    t.resistance_ohm = Eigen::Vector3d(30.0, 40.0, 50.0), t.turns_area_m2 = Eigen::Vector3d(2.0, 2.5, 1.5);
    sc.hardware.torquers = t;
    sc.integrator.method = method;
    sc.integrator.rtol = 1e-12, sc.integrator.atol = 1e-24;  // the rates are 1e-13 rad/s
    sc.duration_s = periods * T;
    sc.output_step_s = sc.duration_s;
    const Result r = simulate(sc, ConstantMoment(m, T));
    const Sample& s0 = r.history.front();
    const Sample& s1 = r.history.back();
    Eigen::Vector3d int_m;
    double E = 0.0;
    for (int i = 0; i < 3; ++i) {
      const CoilIntegrals c = coil_over_periods(m[i], tau[i], T, tb, duty, periods);
      int_m[i] = c.m;
      E += t.resistance_ohm[i] / std::pow(t.turns_area_m2[i], 2) * c.m2;
    }
    const Eigen::Vector3d dh_want = int_m.cross(s0.B_body_T);
    const Eigen::Vector3d dh = 1e7 * (s1.w_bi_radps - s0.w_bi_radps);
    const double rel = (dh - dh_want).norm() / dh_want.norm();
    EXPECT_LT(rel, 1e-9) << (method == Integrator::rk4 ? "rk4" : "dopri5");
    EXPECT_NEAR(r.summary.coil_energy_J, E, 1e-12 * E);
    std::cout << "[ measured ] duty cycle, " << (method == Integrator::rk4 ? "rk4" : "dopri5")
              << ": mean torque relative error " << rel << ", energy " << r.summary.coil_energy_J << " J vs " << E
              << " J\n";
  }
}

// Acceptance 2b: the blanking window keeps the coils' own field out of the magnetometer. The
// coupling matrix puts C M = 1000 nT on the sensor for the commanded moment. Without blanking
// (duty 1) the reading at each sample is the truth plus C M of the previous period, 1000 nT
// off; with the coils off for 0.25 s (L/R 10 ms: e^-25 of the moment left) it is off by
// 1000 nT e^-25 = 1.4e-8 nT, well under the 1e-3 nT the test allows (rounding of a 3e4 nT field).
TEST(HardwareLoop, BlankingRemovesTheCoilField) {
  const Eigen::Vector3d B(1.5e-5, -2.5e-5, 0.8e-5), m(0.1, 0.0, 0.0);
  for (const double blanking : {0.0, 0.25}) {
    Scenario sc = fixed_field_bench(B);
    control::MagnetometerSpec mag;
    mag.coil_coupling_T_per_Am2 << 4e-6, 0, 0, 8e-6, 0, 0, 6e-6, 0, 0;  // x's coil couples into every axis
    mag.coil_coupling_T_per_Am2 *= 1e-6 / (mag.coil_coupling_T_per_Am2 * m).norm();  // scaled: |C m| = 1000 nT
    sc.hardware.magnetometer = mag;
    control::TorquerSpec t;
    t.time_constant_s = Eigen::Vector3d::Constant(0.01), t.blanking_s = blanking;
    sc.hardware.torquers = t;
    sc.duration_s = 20.0;
    sc.output_step_s = 1.0;
    const Result r = simulate(sc, ConstantMoment(m, 1.0));
    double worst = 0.0, least = 1e9;
    for (std::size_t k = 2; k < r.history.size(); ++k) {
      const Sample& s = r.history[k];
      const double err_nT = s.B_measurement_error_T.norm() * 1e9;
      EXPECT_NEAR((s.B_measured_body_T - s.B_body_T - s.B_measurement_error_T).norm(), 0.0, 1e-15);  // a body at rest
      worst = std::max(worst, err_nT), least = std::min(least, err_nT);
    }
    if (blanking == 0.0) {
      EXPECT_NEAR(least, 1000.0, 1e-3);
      EXPECT_NEAR(worst, 1000.0, 1e-3);
    } else {
      EXPECT_LT(worst, 1e-3);
    }
    std::cout << "[ measured ] blanking " << blanking << " s: magnetometer off by " << least << " .. " << worst
              << " nT\n";
  }
}

// Acceptance 3a: B-dot in a field fixed in inertial space, equal principal moments J: the
// classical law's torque -k |B|^2 (I - b b^T) w leaves the rate along B alone and takes the
// rate across it down as exp(-k |B|^2 t / J); the normalised law's -k_w (I - b b^T) w as
// exp(-k_w t / J). Continuous laws (the exact dB/dt) to 1e-6 relative (dopri5 at 1e-12); a law
// sampled at 0.2 s without filter to 1 % (the bound; its backward difference lags by
// half a sample).
TEST(HardwareLoop, BdotDecayMatchesTheAnalyticRate) {
  const double J = 0.02;
  const Eigen::Vector3d B(1.2e-5, -3.0e-5, 2.0e-5);
  struct Case {
    control::BdotLaw law;
    double gain, period, tol;
  };
  for (const Case& c : {Case{control::BdotLaw::classical, 2e4, 0.0, 1e-6}, Case{control::BdotLaw::normalised, 4e-5, 0.0, 1e-6},
                        Case{control::BdotLaw::classical, 2e4, 0.2, 1e-2}, Case{control::BdotLaw::normalised, 4e-5, 0.2, 1e-2}}) {
    Scenario sc = fixed_field_bench(B);
    sc.spacecraft.inertia = Inertia::diagonal(J, J, J);
    sc.spacecraft.limits = control::MomentLimits{};
    sc.q_bo0 = Quaternion::identity();
    sc.integrator.method = Integrator::dopri5;
    sc.integrator.rtol = 1e-12, sc.integrator.atol = 1e-15;
    sc.integrator.max_step_s = 0.2;
    // the initial rate: 0.02 rad/s across the field's direction in body axes, 0.01 along it
    const Result probe = [&] {
      Scenario p = sc;
      p.duration_s = 1.0, p.output_step_s = 1.0;
      return simulate(p, control::NoControl());
    }();
    const Eigen::Vector3d b = probe.history.front().B_body_T.normalized();
    const Eigen::Vector3d across = b.cross(Eigen::Vector3d::UnitX()).normalized();
    sc.w0_radps = 0.02 * across + 0.01 * b;
    sc.duration_s = 600.0;
    sc.output_step_s = 10.0;
    control::BdotSpec spec;
    spec.law = c.law, spec.gain = c.gain, spec.sample_period_s = c.period;
    const Result r = simulate(sc, control::BdotController(spec));
    const double sigma = c.law == control::BdotLaw::classical ? c.gain * B.squaredNorm() / J : c.gain / J;
    auto across_at = [](const Sample& s) {
      const Eigen::Vector3d bb = s.B_body_T.normalized();
      return (s.w_bi_radps - bb * bb.dot(s.w_bi_radps)).norm();
    };
    for (const Sample& s : r.history) {
      const Eigen::Vector3d bb = s.B_body_T.normalized();
      EXPECT_NEAR(bb.dot(s.w_bi_radps), 0.01, 1e-9) << "the rate along B is not touched";
    }
    // the decay rate between 100 s and 600 s (after the sampled law's first, empty, sample)
    const Sample& a = r.history[10];
    const Sample& z = r.history.back();
    const double rate = std::log(across_at(a) / across_at(z)) / (z.t_s - a.t_s);
    const double worst = std::abs(rate - sigma) / sigma;
    EXPECT_LT(worst, c.tol) << "law " << static_cast<int>(c.law) << " period " << c.period;
    std::cout << "[ measured ] B-dot " << (c.law == control::BdotLaw::classical ? "classical" : "normalised")
              << ", period " << c.period << " s: decay rate relative error " << worst << " (sigma " << sigma << " /s)\n";
  }
}

// A 1U CubeSat from a 10 deg/s-per-axis tip-off, B-dot normalised at 1 Hz with 0.05 A m^2 coils
// in a 500 km sun-synchronous orbit on the tilted dipole of IGRF's 2000 terms.
Scenario tipoff_1u() {
  Scenario sc;
  sc.epoch = Epoch::parse("2026-03-01T00:00:00");
  sc.orbit0 = orbit::to_state({6878.137e3, 0.001, 97.4 * kDeg, 45 * kDeg, 0.0, 0.0});
  sc.orbit_propagation = OrbitPropagation::kepler;
  sc.field.dipole = field::DipoleField::tilted(field::builtin_model("thesis-b1").coefficients_at(2000.0));
  sc.spacecraft.inertia = Inertia::diagonal(0.0018, 0.0017, 0.0016);
  sc.spacecraft.limits.max_Am2 = Eigen::Vector3d::Constant(0.05);
  sc.q_bo0 = Quaternion(0.3, -0.5, 0.4, 0.7071).normalized();
  sc.w0_radps = Eigen::Vector3d(10, -10, 10) * kDeg;
  sc.w0_frame = RateFrame::body_inertial;
  sc.integrator.method = Integrator::rk4;
  sc.integrator.step_s = 1.0;
  sc.duration_s = 20000.0;
  sc.output_step_s = 10.0;
  return sc;
}

double time_below(const Result& r, double w_radps) {
  for (const Sample& s : r.history)
    if (s.w_bi_radps.norm() < w_radps) return s.t_s;
  return std::numeric_limits<double>::infinity();
}

// Acceptance 3b: the gain of Avanzini & Giulietti (2012), k_w = 2 n (1 + sin xi_m) J_min,
// detumbles the tip-off faster than a gain 3x larger (the rate then follows the field line's
// turn instead of decaying) or 3x smaller: the time to 0.5 deg/s, measured. Also the detumble
// estimate (design/detumble.hpp) against the run at that gain: within a factor 2, the bound of
// an estimate that ignores saturation and the orbit rate.
TEST(HardwareLoop, AvanziniGiuliettiGainIsTheFastest) {
  Scenario sc = tipoff_1u();
  const control::BdotGain g = control::avanzini_giulietti_gain(sc);
  EXPECT_NEAR(g.J_min_kgm2, 0.0016, 1e-15);
  EXPECT_NEAR(g.mean_motion_radps, std::sqrt(orbit::kMuEarth_m3ps2 / std::pow(6878.137e3, 3)), 1e-15);
  // xi_m: the orbit's 97.4 deg within the dipole's tilt (about 10 deg) of the day
  EXPECT_NEAR(g.xi_m_rad / kDeg, 97.4, 11.0);
  double t[3];
  const double scale[3] = {1.0, 3.0, 1.0 / 3.0};
  for (int k = 0; k < 3; ++k) {
    control::BdotSpec spec;
    spec.law = control::BdotLaw::normalised, spec.gain = g.k_w_Nms * scale[k], spec.sample_period_s = 1.0;
    t[k] = time_below(simulate(sc, control::BdotController(spec)), 0.5 * kDeg);
  }
  EXPECT_LT(t[0], t[1]);
  EXPECT_LT(t[0], t[2]);
  control::BdotSpec spec;
  spec.law = control::BdotLaw::normalised, spec.gain = g.k_w_Nms;
  const control::DetumbleEstimate e = control::detumble_estimate(sc, spec, sc.w0_radps.norm(), 0.5 * kDeg);
  EXPECT_GT(e.time_s, t[0] / 2.0);
  EXPECT_LT(e.time_s, t[0] * 2.0);
  std::cout << "[ measured ] 1U tip-off to 0.5 deg/s: k_w = " << g.k_w_Nms << " N m s (xi_m " << g.xi_m_rad / kDeg
            << " deg): " << t[0] << " s; 3 k_w: " << t[1] << " s; k_w / 3: " << t[2] << " s; estimate " << e.time_s
            << " s\n";
}

// Acceptance 4: the mode manager. A rate that wanders across the pointing threshold (noise on
// it) changes nothing until it has stayed under it for the hold time, and a rate between the
// two thresholds never sends it back: one change each way for a rate that falls, hovers and
// rises; none for noise inside the band.
TEST(HardwareLoop, ModeManagerHysteresis) {
  class Rate final : public control::Controller {  // a stand-in law: its command is its input
   public:
    [[nodiscard]] std::string name() const override { return "probe"; }
    Eigen::Vector3d command(const control::Measurement& m) override { return m.w_bo_radps; }
    [[nodiscard]] std::unique_ptr<Controller> clone() const override { return std::make_unique<Rate>(*this); }
  };
  control::ModeSwitching sw;
  sw.to_pointing_below_radps = 0.5 * kDeg, sw.hold_s = 60.0, sw.to_detumble_above_radps = 2.0 * kDeg;
  sw.sample_period_s = 1.0;
  control::ModeManager mm(std::make_unique<Rate>(), std::make_unique<Rate>(), sw);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.2 * kDeg);
  int changes = 0, last = mm.mode();
  std::vector<std::pair<double, int>> log;
  std::vector<double> rates;  // one per second
  auto feed = [&](double t, double w_degps) {
    control::Measurement m;
    m.t_s = t;
    m.w_bo_radps = Eigen::Vector3d(w_degps * kDeg + noise(rng), 0.0, 0.0);
    rates.push_back(m.w_bo_radps.norm());
    m.w_bi_radps = m.w_bo_radps;
    m.B_body_T = Eigen::Vector3d(1e-5, 2e-5, 3e-5);
    (void)mm.command(m);
    if (mm.mode() != last) ++changes, last = mm.mode(), log.emplace_back(t, last);
  };
  double t = 0.0;
  for (; t < 600.0; t += 1.0) feed(t, 0.5);   // noise across the pointing threshold: under it at most a few s at a time
  EXPECT_EQ(changes, 0) << "switched on noise: the hold time must filter it";
  for (; t < 1200.0; t += 1.0) feed(t, 0.0);  // well under it (0.2 deg/s noise, 2.5 sigma: a stray sample resets the hold)
  ASSERT_EQ(changes, 1);
  EXPECT_EQ(last, control::ModeManager::pointing);
  // the rate was under the threshold for the whole hold before the change
  const auto k_change = static_cast<std::size_t>(log[0].first);
  for (std::size_t k = k_change - 60; k <= k_change; ++k) EXPECT_LT(rates[k], sw.to_pointing_below_radps) << k;
  for (; t < 3000.0; t += 1.0) feed(t, 1.25);  // inside the band: nothing
  EXPECT_EQ(changes, 1) << "chattered inside the hysteresis band";
  for (; t < 3100.0; t += 1.0) feed(t, 3.0);
  EXPECT_EQ(changes, 2);
  EXPECT_EQ(last, control::ModeManager::detumble);
  std::cout << "[ measured ] mode manager: to pointing at " << log[0].first << " s, back at " << log[1].first << " s\n";
}

Scenario noisy_loop() {
  Scenario sc = tipoff_1u();
  control::MagnetometerSpec mag;
  mag.noise_density_T_rtHz = 50e-9, mag.bias_T = Eigen::Vector3d(3e-7, -2e-7, 1e-7), mag.bias_walk_T_rts = 0.5e-9;
  mag.quantum_T = 13e-9;
  sc.hardware.magnetometer = mag;
  control::TorquerSpec t;
  t.time_constant_s = Eigen::Vector3d::Constant(0.01), t.pwm_levels = 255, t.duty = 0.8, t.blanking_s = 0.1;
  t.drive = control::DriveKind::pwm;
  t.resistance_ohm = Eigen::Vector3d::Constant(40.0), t.turns_area_m2 = Eigen::Vector3d::Constant(0.6);
  sc.hardware.torquers = t;
  sc.duration_s = 8000.0;
  return sc;
}

control::ModeManager manager(const Scenario& sc) {
  control::ModeSwitching sw;
  sw.to_pointing_below_radps = 0.5 * kDeg, sw.hold_s = 300.0, sw.to_detumble_above_radps = 2.0 * kDeg;
  sw.sample_period_s = 1.0;
  control::BdotSpec b;
  b.law = control::BdotLaw::normalised, b.gain = control::avanzini_giulietti_gain(sc).k_w_Nms, b.filter_s = 1.0;
  b.sample_period_s = 1.0;
  return control::ModeManager(std::make_unique<control::BdotController>(b), std::make_unique<control::PdController>(pd(1.0)), sw);
}

// Acceptance 4: a run with noise is a pure function of (scenario, seed): the same seed gives
// the same history bit for bit, another seed another one; the mode changes are reported and
// the time in each mode adds up to the run.
TEST(HardwareLoop, ReproducibleFromItsSeed) {
  Scenario sc = noisy_loop();
  sc.seed = 11;
  const Result a = simulate(sc, manager(sc));
  const Result b = simulate(sc, manager(sc));
  sc.seed = 12;
  const Result c = simulate(sc, manager(sc));
  ASSERT_EQ(a.history.size(), b.history.size());
  bool same = true, differs = false;
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    same = same && a.history[k].q_bi.coeffs() == b.history[k].q_bi.coeffs() &&
           a.history[k].B_measured_body_T == b.history[k].B_measured_body_T;
    differs = differs || a.history[k].B_measured_body_T != c.history[k].B_measured_body_T;
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(differs);
  ASSERT_FALSE(a.summary.mode_changes.empty());
  EXPECT_EQ(a.summary.modes, (std::vector<std::string>{"detumble", "pointing"}));
  ASSERT_TRUE(a.summary.detumble_time_s.has_value());
  EXPECT_EQ(*a.summary.detumble_time_s, a.summary.mode_changes.front().t_s);
  EXPECT_NEAR(a.summary.time_in_mode_s[0] + a.summary.time_in_mode_s[1], a.summary.final_time_s, 1e-9);
  // the samples' mode column follows the changes
  for (const Sample& s : a.history) {
    int want = 0;
    for (const ModeChange& ch : a.summary.mode_changes)
      if (ch.t_s <= s.t_s) want = ch.to;
    EXPECT_EQ(s.mode, want) << s.t_s;
  }
  // PWM power i^2 R: at most the three axes at full current, I_f^2 R each
  const double If = 0.05 / 0.6;
  EXPECT_LE(a.summary.peak_coil_power_W, 3 * If * If * 40.0 * (1 + 1e-12));
  EXPECT_GT(a.summary.mean_coil_power_W, 0.0);
  std::cout << "[ measured ] noisy 1U loop: detumbled at " << *a.summary.detumble_time_s << " s, mean coil power "
            << a.summary.mean_coil_power_W << " W, peak " << a.summary.peak_coil_power_W << " W\n";
}

// Acceptance 5 (API): the hardware's bad input, each with the field it names.
TEST(HardwareLoop, BadHardwareIsRefused) {
  Scenario sc = hokiesat();
  {
    Scenario s = sc;
    control::MagnetometerSpec m;
    m.noise_density_T_rtHz = -1e-9;
    s.hardware.magnetometer = m;
    test::expect_error([&] { simulate(s, pd(1.0)); }, {"magnetometer.noise_density", "must be >= 0"});
  }
  {
    Scenario s = sc;
    control::MagnetometerSpec m;
    m.bias_walk_T_rts = -1e-9;
    s.hardware.magnetometer = m;
    test::expect_error([&] { simulate(s, pd(1.0)); }, {"magnetometer.bias_walk", "must be >= 0"});
  }
  for (const double duty : {0.0, -0.5, 1.5}) {
    Scenario s = sc;
    control::TorquerSpec t;
    t.duty = duty;
    s.hardware.torquers = t;
    test::expect_error([&] { simulate(s, pd(1.0)); }, {"torquers.duty", "(0, 1]"});
  }
  {
    Scenario s = sc;
    control::TorquerSpec t;
    t.blanking_s = 1.0;
    s.hardware.torquers = t;
    test::expect_error([&] { simulate(s, pd(1.0)); }, {"blanking window of 1 s", "not shorter than", "period"});
  }
  {
    Scenario s = sc;  // a controller faster than the RK4 step
    test::expect_error([&] { simulate(s, pd(0.5)); }, {"sample period 0.5 s is shorter than the RK4 step (integrator.step_s) 1 s"});
  }
  {
    Scenario s = sc;  // noise needs a sampled flight computer
    control::MagnetometerSpec m;
    m.noise_density_T_rtHz = 1e-9;
    s.hardware.magnetometer = m;
    test::expect_error([&] { simulate(s, pd(0.0)); }, {"magnetometer that is not ideal", "controller.sample_period_s"});
  }
  {
    Scenario s = sc;  // PWM needs full scale
    s.spacecraft.limits = control::MomentLimits{};
    control::TorquerSpec t;
    t.pwm_levels = 100;
    s.hardware.torquers = t;
    test::expect_error([&] { simulate(s, pd(1.0)); }, {"torquers.pwm_levels", "max_moment_Am2"});
  }
  {
    control::BdotSpec b;
    b.gain = -1.0;
    test::expect_error([&] { control::BdotController c(b); }, {"bdot.gain", "positive"});
  }
  {
    control::ModeSwitching w;
    w.to_pointing_below_radps = 0.01, w.to_detumble_above_radps = 0.005, w.sample_period_s = 1.0;
    test::expect_error([&] { control::validate(w); }, {"to_detumble", "above"});
  }
}

// The magnetometer's measurement equation on a field at rest: 20 000 readings of noise density
// rho at 2 Hz have the standard deviation rho sqrt(1 / (2 T_s)) per axis (within 3 %: the
// sample's own relative spread is 1/sqrt(2 n) = 0.5 %), their mean is the bias (within 4 sigma
// of the mean's spread); a sensor turned by +0.01 rad about z sees x's field turned by -0.01 rad
// (cos, -sin); the scale factor multiplies; readings are whole LSBs and clip at the range.
TEST(HardwareLoop, MagnetometerMeasurementEquation) {
  const Eigen::Vector3d B(2e-5, -1e-5, 3e-5);
  control::MagnetometerSpec spec;
  spec.noise_density_T_rtHz = 40e-9, spec.bias_T = Eigen::Vector3d(300e-9, -200e-9, 100e-9);
  control::Magnetometer mag(spec, 0.5, 42);
  const double sigma = 40e-9 * std::sqrt(1.0 / (2.0 * 0.5));
  EXPECT_DOUBLE_EQ(mag.noise_sigma_T(), sigma);
  const int n = 20000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d e = mag.read(0.5 * k, B, Eigen::Vector3d::Zero()) - B - spec.bias_T;
    sum += e, sum2 += e.cwiseProduct(e);
  }
  const Eigen::Vector3d mean = sum / n;
  for (int i = 0; i < 3; ++i) {
    const double sd = std::sqrt(sum2[i] / n - mean[i] * mean[i]);
    EXPECT_NEAR(sd / sigma, 1.0, 0.03) << i;
    EXPECT_LT(std::abs(mean[i]), 4.0 * sigma / std::sqrt(double(n))) << i;
  }
  control::MagnetometerSpec turned;
  turned.misalignment_rad = Eigen::Vector3d(0.0, 0.0, 0.01);
  turned.scale_factor = Eigen::Vector3d(0.002, 0.0, 0.0);
  control::Magnetometer t(turned, 1.0, 1);
  const Eigen::Vector3d r = t.read(0.0, Eigen::Vector3d(3e-5, 0.0, 0.0), Eigen::Vector3d::Zero());
  EXPECT_NEAR(r.x(), 1.002 * 3e-5 * std::cos(0.01), 1e-20);
  EXPECT_NEAR(r.y(), -3e-5 * std::sin(0.01), 1e-20);
  control::MagnetometerSpec q;
  q.quantum_T = 13e-9, q.range_T = 2.5e-5;
  control::Magnetometer qm(q, 1.0, 1);
  const Eigen::Vector3d y = qm.read(0.0, Eigen::Vector3d(1.2345e-5, -4e-5, 7e-9), Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(y.x(), 13e-9 * std::nearbyint(1.2345e-5 / 13e-9));
  EXPECT_DOUBLE_EQ(y.y(), 13e-9 * std::nearbyint(-2.5e-5 / 13e-9));  // clipped at the range, then quantised
  EXPECT_DOUBLE_EQ(y.z(), 13e-9);
}

// The flight software's own field model (hardware.flight_field): the truth's own model in its
// place changes a sampled P-D run by rounding only (the same field, evaluated by the flight
// computer's formula instead of the simulator's part: 1e-9 on q after 6000 s); the model at
// degree 1 frozen at 1965 (a dipole 35 years old) changes the run, and B-dot ignores it.
TEST(HardwareLoop, FlightFieldModel) {
  Scenario sc = hokiesat();
  sc.field.dipole.reset();
  sc.field.model = std::make_shared<field::FieldModel>(field::builtin_model("thesis-b1"));
  const Result plain = simulate(sc, pd(1.0));
  Scenario with = sc;
  with.hardware.flight_field = Hardware::FlightField{sc.field.model, sc.field.options, std::nullopt};
  const Result same = simulate(with, pd(1.0));
  double worst = 0.0;
  for (std::size_t k = 0; k < plain.history.size(); ++k)
    worst = std::max(worst, (plain.history[k].q_bi.coeffs() - same.history[k].q_bi.coeffs()).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-9);
  Scenario old = sc;
  field::EvalOptions o;
  o.degree = 1;
  old.hardware.flight_field = Hardware::FlightField{sc.field.model, o, 1965.0};
  const Result differs = simulate(old, pd(1.0));
  const double d = (differs.history.back().q_bi.coeffs() - plain.history.back().q_bi.coeffs()).cwiseAbs().maxCoeff();
  EXPECT_GT(d, 1e-6);
  control::BdotSpec b;
  b.gain = 1e4, b.sample_period_s = 1.0;
  const Result bd0 = simulate(sc, control::BdotController(b)), bd1 = simulate(old, control::BdotController(b));
  EXPECT_EQ(bd0.history.back().q_bi.coeffs(), bd1.history.back().q_bi.coeffs());
  Scenario cont = with;
  test::expect_error([&] { simulate(cont, pd(0.0)); }, {"flight software's field model", "controller.sample_period_s"});
  std::cout << "[ measured ] flight field: the truth's model in its place: " << worst << "; degree 1 of 1965: " << d << "\n";
}

// The drive's closed forms against a numerical quadrature of its own moment m(t) (composite
// Simpson, 20 000 panels over each interval: 1e-12 relative for these smooth transients; 1e-7
// for the linear drive's |m| where it crosses zero, a kink Simpson's rule meets at O(h^2)), for
// both power figures and transients that cross zero (the closed form splits there): the mean
// moment, int |m|^2 dt, the energy and the moment at the end, on random switches.
TEST(HardwareLoop, DriveIntegralsMatchQuadrature) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const control::DriveKind kind : {control::DriveKind::pwm, control::DriveKind::linear}) {
    control::TorquerSpec t;
    t.drive = kind;
    t.time_constant_s = Eigen::Vector3d(0.02, 0.05, 0.2);
    t.resistance_ohm = Eigen::Vector3d(30.0, 40.0, 50.0), t.turns_area_m2 = Eigen::Vector3d(2.0, 2.5, 1.5);
    control::MomentLimits l;
    l.max_Am2 = Eigen::Vector3d::Constant(0.2);
    control::TorquerDrive d(t, l);
    double t0 = 0.0;
    for (int k = 0; k < 20; ++k) {
      d.switch_to(t0, Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng)));
      const double a = t0 + 0.1 * std::abs(u(rng)), b = a + 0.05 + 0.5 * std::abs(u(rng));
      const int n = 20000;
      const double h = (b - a) / n;
      Eigen::Vector3d q1 = Eigen::Vector3d::Zero();
      double q2 = 0.0, qe = 0.0;
      for (int j = 0; j <= n; ++j) {
        const double w = (j == 0 || j == n) ? 1.0 : (j % 2 ? 4.0 : 2.0);
        const Eigen::Vector3d m = d.moment(a + j * h);
        q1 += w * m, q2 += w * m.squaredNorm(), qe += w * d.power_W(m);
      }
      q1 *= h / 3, q2 *= h / 3, qe *= h / 3;
      const control::TorquerDrive::Interval in = d.integrate(a, b);
      EXPECT_LT((d.mean_moment(a, b) * (b - a) - q1).norm(), 1e-12 * q1.norm() + 1e-18) << k;
      EXPECT_LT((in.m1_integral - q1).norm(), 1e-12 * q1.norm() + 1e-18) << k;
      EXPECT_NEAR(in.m2_integral, q2, 1e-11 * q2) << k;
      EXPECT_NEAR(d.moment_squared_integral(a, b), q2, 1e-11 * q2) << k;
      const double tol_e = kind == control::DriveKind::pwm ? 1e-11 : 1e-7;
      EXPECT_NEAR(in.energy_J, qe, tol_e * qe) << k;
      EXPECT_NEAR(d.energy_J(a, b), qe, tol_e * qe) << k;
      EXPECT_LT((in.m_end - d.moment(b)).norm(), 1e-15) << k;  // rounding of a 0.2 A m^2 moment
      t0 = b;
    }
  }
}

// The drive's PWM quantisation: the target is the nearest of the levels' steps of full scale,
// and the duty column is target / full scale.
TEST(HardwareLoop, PwmQuantisesTheDuty) {
  control::TorquerSpec t;
  t.pwm_levels = 10;
  control::MomentLimits l;
  l.max_Am2 = Eigen::Vector3d(0.2, 0.1, 0.4);
  const control::TorquerDrive d(t, l);
  const Eigen::Vector3d q = d.target(Eigen::Vector3d(0.0349, -0.0551, 0.4));
  EXPECT_DOUBLE_EQ(q[0], 0.04);   // 0.1745 of full scale -> 0.2
  EXPECT_DOUBLE_EQ(q[1], -0.06);  // -0.551 -> -0.6
  EXPECT_DOUBLE_EQ(q[2], 0.4);
  const Eigen::Vector3d du = d.duty_of(q);
  EXPECT_DOUBLE_EQ(du[0], 0.2);
  EXPECT_DOUBLE_EQ(du[1], -0.6);
}

}  // namespace
}  // namespace magadcs::sim
