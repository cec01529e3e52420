// Design for a scenario (thesis fig. 5.2): linear model -> gain -> Floquet -> linear runs.
#include "magadcs/design/design.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <sstream>

#include "magadcs/attitude/dynamics.hpp"
#include "magadcs/control/lqr.hpp"
#include "magadcs/control/pd.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/dipole.hpp"
#include "magadcs/orbit/orbital_frame.hpp"

namespace magadcs::control {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw Error("design: " + what);
}

Eigen::Matrix<std::complex<double>, 6, 1> eigenvalues(const Mat6& A) {
  Eigen::EigenSolver<Mat6> es(A, false);
  return es.eigenvalues();
}

}  // namespace

sim::Scenario apply_thesis_conventions(const sim::Scenario& sc) {
  if (!sc.field.model)
    throw Error("conventions: thesis needs a spherical-harmonic model to take the tilted dipole from");
  const double year = sc.epoch.decimal_year();
  const field::DipoleParameters p = field::DipoleField::tilted(*sc.field.model, year, sc.field.options).parameters();
  // thesis-errata items 1 and 6: the east longitude of eq. 2.42 taken as atan(h11 / g11),
  // without the quadrant correction (g11 < 0 puts the true longitude in the other half-plane).
  const double lon_slip = std::atan(p.m_hat_ecef.y() / p.m_hat_ecef.x());
  sim::Scenario out = sc;
  out.field.dipole = field::DipoleField::from_parameters(p.H0_T, p.coelevation_rad, lon_slip, 6371.2e3);
  return out;
}

double quaternion_gain_factor(StateForm form) {
  // theta = 2 q and theta-dot = w_bo = 2 q-dot to first order: gains on the Euler state act on
  // the quaternion state doubled
  return form == StateForm::quaternion ? 1.0 : 2.0;
}

Design design(const sim::Scenario& sc, const DesignSpec& spec) {
  require(spec.orbits >= 1, "orbits must be >= 1 (got " + std::to_string(spec.orbits) + ")");
  LinearModelOptions mo;
  mo.form = spec.form;
  mo.law = spec.law;
  mo.orbits = spec.orbits;
  Design d{.model = LinearModel(sc, mo),
           .K = Mat36::Zero(),
           .K_quaternion = Mat36::Zero(),
           .care = std::nullopt,
           .floquet = {},
           .A_lti = Mat6::Zero(),
           .lti_eigenvalues = {},
           .K_table = nullptr,
           .K_table_quaternion = nullptr,
           .periodic = nullptr};
  const double to_q = quaternion_gain_factor(spec.form);
  switch (spec.kind) {
    case LawKind::none:
      break;
    case LawKind::pd: {
      require(spec.Kp.allFinite() && spec.Kd.allFinite(), "P-D gains are not finite");
      // u = -(Kp theta + Kd w_bo) (eq. 5.40): on [theta; theta-dot] the gain is [Kp Kd], on
      // [q; q-dot] it is 2 [Kp Kd].
      Mat36 K;
      K << spec.Kp, spec.Kd;
      d.K_quaternion = 2.0 * K;
      d.K = d.K_quaternion / to_q;
      break;
    }
    case LawKind::lqr: {
      if (spec.K) {
        require(spec.K->allFinite(), "K is not finite");
        d.K_quaternion = *spec.K;
        d.K = *spec.K / to_q;
      } else {
        d.care = solve_care(d.model.F(), d.model.G_bar(), spec.Q, spec.R);  // eq. 5.43-5.44
        d.K = d.care->K;
        d.K_quaternion = to_q * d.K;
      }
      break;
    }
    case LawKind::periodic_lqr: {
      require(!spec.K, "a periodic LQR is designed from Q and R, not given gains K");
      require(std::isfinite(spec.gain_step_s) && spec.gain_step_s > 0.0, "gain_step_s must be positive");
      const LinearModel& m = d.model;
      // the gain table's nodes, each a field evaluation and 18 doubles: at most 1e6
      require(m.span_s() / spec.gain_step_s <= 1e6,
              "gain_step_s " + format_number(spec.gain_step_s, 6) + " s over the span " +
                  format_number(m.span_s(), 6) + " s asks for " +
                  format_number(std::ceil(m.span_s() / spec.gain_step_s), 6) +
                  " gain table nodes, more than the limit of 1e6: lengthen gain_step_s (10 s is usual)");
      // -P' = F^T P + P F - P G(t) R^-1 G(t)^T P + Q over the span (eq. 5.43 with S-dot kept)
      PeriodicRiccatiResult pr = solve_periodic_riccati([&m](double) { return Eigen::MatrixXd(m.F()); },
                                                        [&m](double t) { return Eigen::MatrixXd(m.G(t)); }, spec.Q,
                                                        spec.R, m.t0_s(), m.span_s());
      pr.B_fn = nullptr;  // it captured the model by reference; the Design may move
      const int n = std::max(8, static_cast<int>(std::ceil(m.span_s() / spec.gain_step_s)));
      const double h = m.span_s() / n;
      std::vector<GainTable::Gain> K(static_cast<std::size_t>(n) + 1);
      for (int k = 0; k <= n; ++k) {
        const double t = m.t0_s() + k * h;
        K[static_cast<std::size_t>(k)] = pr.K_at(t, Eigen::MatrixXd(m.G(t)));  // R^-1 G(t)^T P(t)
      }
      d.K_table = std::make_shared<GainTable>(m.t0_s(), h, std::move(K));
      d.K_table_quaternion = std::make_shared<GainTable>(d.K_table->scaled(to_q));
      d.K = d.K_table->mean();
      d.K_quaternion = to_q * d.K;
      d.periodic = std::make_shared<PeriodicRiccatiResult>(std::move(pr));
      break;
    }
  }
  d.A_lti = d.model.F() - d.model.G_bar() * d.K;
  d.lti_eigenvalues = eigenvalues(d.A_lti);
  if (spec.floquet_check) d.floquet = design_floquet(d, spec.floquet);
  return d;
}

FloquetResult design_floquet(const Design& d, const FloquetOptions& opt) {
  const LinearModel& m = d.model;
  if (!d.K_table) return floquet(m.F(), m.input_fn(), d.K, m.t0_s(), m.period_s(), opt);
  const GainTable& K = *d.K_table;
  const FloquetResultN r = floquet_general(
      [&](double t) { return Eigen::MatrixXd(m.F() - m.G(t) * K.at(t)); }, 6, m.t0_s(), m.period_s(), opt);
  FloquetResult out;
  out.monodromy = r.monodromy;
  out.multipliers = r.multipliers;
  out.eigenvectors = r.eigenvectors;
  out.spectral_radius = r.spectral_radius;
  out.stable = r.stable;
  out.span_s = r.span_s;
  out.trace_integral = r.trace_integral;
  out.liouville_rel_error = r.liouville_rel_error;
  out.steps = r.steps;
  out.step_s = r.step_s;
  out.error_estimate = r.error_estimate;
  return out;
}

std::optional<FloquetResult> multi_orbit_check(const Design& d, const DesignSpec& spec) {
  if (spec.floquet.periods != 1 || spec.kind == LawKind::none) return std::nullopt;
  FloquetOptions opt = spec.floquet;
  opt.periods = kCheckOrbits;
  return design_floquet(d, opt);
}

std::unique_ptr<Controller> make_controller(const DesignSpec& spec, const Mat36& K_quaternion,
                                            const Equilibrium& eq) {
  std::unique_ptr<Controller> c;
  switch (spec.kind) {
    case LawKind::none:
      return std::make_unique<NoControl>();  // zero in every frame
    case LawKind::pd:
      c = std::make_unique<PdController>(spec.Kp, spec.Kd, spec.law, spec.sample_period_s);
      break;
    case LawKind::lqr:
      c = std::make_unique<LqrController>(K_quaternion, spec.law, spec.sample_period_s);
      break;
    case LawKind::periodic_lqr:
      throw Error("make_controller: a periodic LQR needs its design's gain table (make_controller(spec, design))");
  }
  if (!c) return std::make_unique<NoControl>();
  return make_in_frame(std::move(c), eq.R_be);
}

std::unique_ptr<Controller> make_controller(const DesignSpec& spec, const Design& d) {
  if (spec.kind == LawKind::periodic_lqr) {
    if (!d.K_table_quaternion) throw Error("make_controller: the design has no gain table (not a periodic LQR)");
    return make_in_frame(std::make_unique<PeriodicLqrController>(d.K_table_quaternion, spec.law, spec.sample_period_s),
                         d.model.equilibrium().R_be);
  }
  return make_controller(spec, d.K_quaternion, d.model.equilibrium());
}

Mat36 gain_in_body_axes(const Mat36& K, const Eigen::Matrix3d& R_be) {
  Mat6 T = Mat6::Zero();
  T.topLeftCorner<3, 3>() = R_be.transpose();
  T.bottomRightCorner<3, 3>() = R_be.transpose();
  return R_be * K * T;
}

sim::Result simulate_linear(const sim::Scenario& sc, const Design& d, LinearKind kind) {
  namespace ode = boost::numeric::odeint;
  require(std::isfinite(sc.duration_s) && sc.duration_s > 0.0, "duration must be positive");
  require(std::isfinite(sc.output_step_s) && sc.output_step_s > 0.0, "output step must be positive");
  require(sc.duration_s / sc.output_step_s <= sim::kMaxHistorySamples,
          "duration " + format_number(sc.duration_s, 6) + " s at output step " +
              format_number(sc.output_step_s, 6) + " s asks for " +
              format_number(std::ceil(sc.duration_s / sc.output_step_s), 6) +
              " history samples, more than the limit of 1e7: lengthen the output step");
  const auto wall0 = std::chrono::steady_clock::now();
  const LinearModel& m = d.model;
  const ReferenceMotion& ref = m.reference();
  const Inertia& I = sc.spacecraft.inertia;
  const double wc = m.orbital_rate_radps();

  // Initial state: w_bo from w_bi if the scenario gives the inertial rate (eq. 3.29).
  const Quaternion q_bo0 = sc.q_bo0.normalized();
  Eigen::Vector3d w_bo0 = sc.w0_radps;
  if (sc.w0_frame == sim::RateFrame::body_inertial)
    w_bo0 -= q_bo0.matrix() * orbit::w_oi_o_radps(sc.orbit0);
  const Vec6 x0 = m.state_of(q_bo0, w_bo0);

  using X = std::array<double, 6>;
  long rhs = 0;
  auto sys = [&](const X& xa, X& dx, double t) {
    ++rhs;
    const Eigen::Map<const Vec6> x(xa.data());
    Eigen::Map<Vec6> out(dx.data());
    if (kind == LinearKind::lti)
      out = d.A_lti * x;
    else
      out = m.F() * x - m.G(t) * (d.K_at(t) * x);  // eq. 5.48
  };

  sim::Result res;
  sim::Summary& sum = res.summary;
  std::optional<double> settle_start;
  auto record = [&](double t, const X& xa) {
    const Eigen::Map<const Vec6> x(xa.data());
    sim::Sample s;
    s.t_s = t;
    m.attitude_of(x, s.q_bo, s.w_bo_radps);
    const orbit::State st = ref.orbit().state(t);
    const Eigen::Matrix3d R_oi = orbit::R_oi(st);
    const Eigen::Matrix3d R_bo = s.q_bo.matrix();
    s.q_bi = (s.q_bo * Quaternion::from_matrix(R_oi)).normalized();
    s.w_bi_radps = s.w_bo_radps + R_bo * orbit::w_oi_o_radps(st);
    s.euler123_rad = euler123_from_matrix(R_bo);
    s.B_orbit_T = ref.B_orbit_T(t);
    s.B_body_T = R_bo * s.B_orbit_T;
    // M~ = -K x (eq. 5.49) mapped with the reference field (eq. 5.50), as the linear model has it
    // (in e axes, where the reference field is B_orbit, then turned into body axes)
    const Eigen::Vector3d u = -(d.K_at(t) * x);
    const Eigen::Vector3d& B = s.B_orbit_T;
    s.M_cmd_Am2 = m.equilibrium().R_be *
                  (m.options().law == MomentLaw::mapping ? moment_from_mapping(u, B) : moment_from_torque(u, B));
    s.M_applied_Am2 = s.M_cmd_Am2;
    s.torque_mag_Nm = magnetic_torque(s.M_applied_Am2, m.equilibrium().R_be * B);  // the reference field
    s.torque_gg_Nm = gravity_gradient_torque(I, R_bo.col(2), wc * wc);
    sim::set_pointing_errors(s, m.equilibrium());
    res.history.push_back(s);
    if (sc.settling.angle_rad > 0.0) {
      if (s.pointing_error_rad < sc.settling.angle_rad && s.w_bo_radps.norm() < sc.settling.rate_radps) {
        if (!settle_start) settle_start = t;
        if (!sum.settling_time_s && t - *settle_start >= sc.settling.hold_s) sum.settling_time_s = *settle_start;
      } else {
        settle_start.reset();
        sum.settling_time_s.reset();
      }
    }
  };

  X x{};
  for (int i = 0; i < 6; ++i) x[static_cast<std::size_t>(i)] = x0[i];
  auto stepper = ode::make_dense_output(sc.integrator.atol, sc.integrator.rtol, ode::runge_kutta_dopri5<X>());
  stepper.initialize(x, 0.0, std::min(sc.integrator.step_s, sc.output_step_s));
  record(0.0, x);
  long k = 1;
  const double tend = sc.duration_s;
  while (true) {
    const double t_out = std::min(static_cast<double>(k) * sc.output_step_s, tend);
    while (stepper.current_time() < t_out) {
      stepper.do_step(std::ref(sys));
      ++sum.steps;
    }
    X xo{};
    stepper.calc_state(t_out, xo);
    record(t_out, xo);
    if (!std::isfinite(xo[0]))
      throw Error("linear simulation: the state is not finite at t = " + format_number(t_out) + " s");
    if (sc.settling.stop && sum.settling_time_s) {
      sum.stopped_by_event = true;
      break;
    }
    if (t_out >= tend) break;
    ++k;
  }

  sim::summarise_history(res);
  auto kinetic = [&](const sim::Sample& s) { return 0.5 * s.w_bi_radps.dot(I.matrix() * s.w_bi_radps); };
  sum.initial_kinetic_energy_J = kinetic(res.history.front());
  sum.final_kinetic_energy_J = kinetic(res.history.back());
  sum.rhs_evaluations = rhs;
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace magadcs::control
