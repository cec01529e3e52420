// The nonlinear simulator against conservation laws and analytic solutions.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "magadcs/control/pd.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/geodesy.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/orbit/orbital_frame.hpp"
#include "magadcs/orbit/propagator.hpp"
#include "magadcs/sim/simulator.hpp"
#include "support.hpp"

namespace magadcs::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

Scenario base_scenario() {
  Scenario sc;
  sc.epoch = Epoch::parse("1999-07-27T02:51:34.6");
  sc.orbit0 = orbit::to_state({6764.44e3, 0.0, 51.6 * kDeg, 356.9 * kDeg, 0.0, 0.0});
  field::CoefficientSet c = field::builtin_model("thesis-b1").coefficients_at(2000.0);
  sc.field.dipole = field::DipoleField::tilted(c);
  sc.spacecraft.inertia = Inertia::diagonal(1.0, 1.4, 0.6);
  return sc;
}

// Torque-free motion (no gravity gradient, no control, no residual dipole) with a random full
// inertia: the inertial angular momentum R_bi^T I w and the kinetic energy are constants.
// Over 10 orbits with Runge-Kutta-Fehlberg 7(8) at rtol 1e-13: relative 1e-10 (the issue's
// bound), and |q| = 1 to 1e-12 after renormalisation.
TEST(Simulator, TorqueFreeInvariants) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Matrix3d Rp = Quaternion(u(rng), u(rng), u(rng), u(rng)).normalized().matrix();
  const Eigen::Matrix3d I = Rp * Eigen::Vector3d(2.0, 3.0, 4.0).asDiagonal() * Rp.transpose();
  Scenario sc = base_scenario();
  sc.spacecraft.inertia = Inertia(I);
  sc.gravity_gradient = false;
  sc.w0_radps = Eigen::Vector3d(0.05, -0.08, 0.03);
  sc.w0_frame = RateFrame::body_inertial;
  sc.q_bo0 = Quaternion(0.2, -0.1, 0.3, 0.9).normalized();
  sc.integrator.method = Integrator::rkf78;
  sc.integrator.rtol = 1e-13;
  sc.integrator.atol = 1e-15;
  sc.duration_s = 10 * orbit::period_s(6764.44e3);
  sc.output_step_s = 600.0;
  const Result r = simulate(sc, control::NoControl());
  ASSERT_GT(r.history.size(), 10u);
  const auto momentum = [&](const Sample& s) {
    return Eigen::Vector3d(s.q_bi.matrix().transpose() * I * s.w_bi_radps);
  };
  const auto energy = [&](const Sample& s) { return 0.5 * s.w_bi_radps.dot(I * s.w_bi_radps); };
  const Eigen::Vector3d H0 = momentum(r.history.front());
  const double T0 = energy(r.history.front());
  double worst_h = 0, worst_t = 0, worst_q = 0;
  for (const auto& s : r.history) {
    worst_h = std::max(worst_h, (momentum(s) - H0).norm() / H0.norm());
    worst_t = std::max(worst_t, std::abs(energy(s) - T0) / T0);
    worst_q = std::max(worst_q, std::abs(s.q_bi.norm() - 1.0));
  }
  EXPECT_LT(worst_h, 1e-10);
  EXPECT_LT(worst_t, 1e-10);
  EXPECT_LT(worst_q, 1e-12);
  std::cout << "[ measured ] torque-free, 10 orbits: |dH|/H " << worst_h << ", |dT|/T " << worst_t
            << ", | |q|-1 | " << worst_q << ", " << r.summary.steps << " steps\n";
}

// Small pitch librations of a gravity-gradient-stable body (I1 > I3, eq. 5.18 with
// sigma_2 = (I3 - I1)/I2 of eq. 5.19) oscillate at w_c sqrt(-3 sigma_2): within 0.5 %.
TEST(Simulator, PitchLibrationFrequency) {
  Scenario sc = base_scenario();
  sc.q_bo0 = Quaternion::from_axis_angle({0, 1, 0}, 0.01);
  sc.duration_s = 6 * orbit::period_s(6764.44e3);
  sc.output_step_s = 5.0;
  sc.integrator.method = Integrator::dopri5;
  const Result r = simulate(sc, control::NoControl());
  // zero crossings of the pitch angle, linearly interpolated
  std::vector<double> up;
  for (std::size_t i = 1; i < r.history.size(); ++i) {
    const double a = r.history[i - 1].euler123_rad.y(), b = r.history[i].euler123_rad.y();
    if (a < 0 && b >= 0)
      up.push_back(r.history[i - 1].t_s + (r.history[i].t_s - r.history[i - 1].t_s) * a / (a - b));
  }
  ASSERT_GE(up.size(), 3u);
  const double period = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
  const double wc = orbit::mean_motion_radps(6764.44e3);
  const double sigma2 = (0.6 - 1.0) / 1.4;
  const double want = 2 * M_PI / (wc * std::sqrt(-3 * sigma2));
  EXPECT_NEAR(period / want, 1.0, 0.005);
  std::cout << "[ measured ] pitch libration period " << period << " s, analytic " << want << " s\n";
}

// RK4 and the adaptive integrators agree on a controlled run (P-D law, mapping): one run is
// the same work whatever the integrator, to 1e-6 rad in attitude after two orbits.
TEST(Simulator, IntegratorsAgree) {
  Scenario sc = base_scenario();
  sc.q_bo0 = Quaternion(0.04963, 0.11436, 0.00138, 0.99220).normalized();  // eq. 6.1
  sc.w0_radps = Eigen::Vector3d(3.1540e-3, 6.9167e-3, 1.2041e-3) * 0.01;
  sc.duration_s = 2 * orbit::period_s(6764.44e3);
  sc.output_step_s = 100.0;
  const control::PdController pd(Eigen::Matrix3d::Identity() * 1.0, Eigen::Matrix3d::Identity() * 50.0,
                                 control::MomentLaw::mapping);
  Eigen::Vector4d q[3];
  int k = 0;
  for (Integrator m : {Integrator::rk4, Integrator::dopri5, Integrator::rkf78}) {
    sc.integrator.method = m;
    sc.integrator.step_s = 0.5;
    const Result r = simulate(sc, pd);
    q[k++] = r.history.back().q_bo.canonical().coeffs();
  }
  EXPECT_LT((q[0] - q[2]).norm(), 1e-6);
  EXPECT_LT((q[1] - q[2]).norm(), 1e-6);
}

// The P-D law asking for dB/dt (and ignoring it): the right-hand side then computes the field's
// rate along the orbit for it (RightHandSideIsTheThesisEquations checks that rate too).
class PdAskingForFieldRate final : public control::Controller {
 public:
  explicit PdAskingForFieldRate(const control::PdController& pd) : pd_(pd) {}
  [[nodiscard]] std::string name() const override { return "pd-plain"; }
  Eigen::Vector3d command(const control::Measurement& m) override { return pd_.command(m); }
  [[nodiscard]] bool needs_field_rate() const override { return true; }
  [[nodiscard]] std::unique_ptr<control::Controller> clone() const override {
    return std::make_unique<PdAskingForFieldRate>(*this);
  }

 private:
  control::PdController pd_;
};

// The composed right-hand side (src/sim/right_hand_side.hpp: parts in scalars) against the
// thesis's equations written here from the attitude, orbit and field layers' own Eigen
// functions: R_oi (sec. 3.2.1), q_bo from R_bo (eq. 3.26-3.27), w_bo (eq. 3.29) with J2's turn
// of the orbit plane, the field turned into ECEF and back (eq. 2.25-2.27), the P-D law and its
// limits, gravity gradient (eq. 3.43), M x B with the residual dipole (eq. 3.45), Euler's
// equations (eq. 3.34), the kinematics (eq. 3.42) and gravity with J2. At 300 random states of
// a full-inertia body on an elliptic J2 orbit, in an IGRF field and in the tilted dipole, for
// both moment laws, a law asking for dB/dt (which the reference builds by its own central
// difference) and a sampled law. The two sides round differently (scalars against Eigen
// products, a product of quaternions against Shepperd's method): relative 1e-12 bounds it
// (what is measured is printed); a slip of a sign, a transpose or a factor anywhere in the
// chain moves the rates by 1e-3 or more of their size.
TEST(Simulator, RightHandSideIsTheThesisEquations) {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix3d I;
  I << 1.0, 0.05, -0.02, 0.05, 1.4, 0.03, -0.02, 0.03, 0.6;
  Eigen::Matrix3d Kp, Kd;
  Kp << 0.5, 0.1, 0.0, -0.1, 0.6, 0.05, 0.0, 0.02, 0.4;
  Kd = 40.0 * Kp;
  const auto igrf = std::make_shared<field::FieldModel>(field::builtin_model("thesis-b1"));
  double worst_q = 0.0, worst_w = 0.0, worst_a = 0.0;
  int cases = 0;
  for (int k = 0; k < 300; ++k) {
    Scenario sc = base_scenario();
    sc.spacecraft.inertia = Inertia(I);
    sc.spacecraft.residual_dipole_Am2 = Eigen::Vector3d(2e-3, -1e-3, 5e-4);
    sc.spacecraft.limits.max_Am2 = Eigen::Vector3d(0.02, 0.03, 0.025);
    sc.j2 = (k % 2) == 0;
    sc.orbit0 = orbit::to_state({7200e3, 0.05, 63.0 * kDeg, 40.0 * kDeg, 70.0 * kDeg, 10.0 * kDeg});
    const bool dipole = (k % 3) == 0;
    if (!dipole) {
      sc.field.dipole.reset();
      sc.field.model = igrf;
      sc.field.options.degree = 8;
    }
    sc.field.theta_g0_rad = 0.3;
    const control::MomentLaw law = (k % 4) < 2 ? control::MomentLaw::mapping : control::MomentLaw::projection;
    const double gain = law == control::MomentLaw::projection ? 1e-5 : 2e-2;
    const int kind = k % 5;  // 0-2: the P-D law, 3: asking for dB/dt, 4: sampled
    const control::PdController pd(gain * Kp, gain * Kd, law, kind == 4 ? 10.0 : 0.0);
    const PdAskingForFieldRate pd_rate(control::PdController(gain * Kp, gain * Kd, law));
    const control::Controller& ctrl = kind == 3 ? static_cast<const control::Controller&>(pd_rate) : pd;
    // a random state near the orbit: r, v of the orbit at a random time perturbed, any attitude
    const double t = 3000.0 * (1.0 + u(rng));
    const orbit::State s0 = orbit::to_state({7200e3, 0.05, 63.0 * kDeg, 40.0 * kDeg, 70.0 * kDeg, 3.0 * u(rng)});
    const Eigen::Vector3d r = s0.r_eci_m + 1e4 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d v = s0.v_eci_mps + 10.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Quaternion q_bi = Quaternion(u(rng), u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d w_bi = 0.01 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    StateVector x{};
    for (int i = 0; i < 4; ++i) x[static_cast<std::size_t>(i)] = q_bi.coeffs()[i];
    for (int i = 0; i < 3; ++i) {
      x[static_cast<std::size_t>(4 + i)] = w_bi[i];
      x[static_cast<std::size_t>(7 + i)] = r[i];
      x[static_cast<std::size_t>(10 + i)] = v[i];
    }
    const StateVector dx = state_derivative(sc, ctrl, t, x);

    // the reference
    const orbit::State s{r, v};
    const Eigen::Matrix3d R_oi = orbit::R_oi(s);
    const Eigen::Matrix3d R_bi = q_bi.matrix();
    const Eigen::Matrix3d R_bo = R_bi * R_oi.transpose();
    const Quaternion q_bo = Quaternion::from_matrix(R_bo);
    const Eigen::Vector3d a_grav = orbit::gravity_accel_eci(r, sc.j2, sc.mu);
    const Eigen::Vector3d w_oi_o =
        orbit::w_oi_o_radps(s, sc.j2 ? Eigen::Vector3d(orbit::j2_accel_eci(r)) : Eigen::Vector3d::Zero());
    const Eigen::Vector3d w_bo = w_bi - R_bo * w_oi_o;
    const auto B_eci = [&](double tt, const Eigen::Vector3d& rr) {
      const double th = 0.3 + sc.field.earth_rate_radps * tt;
      const Eigen::Vector3d r_e = field::eci_to_ecef(rr, th);
      const Eigen::Vector3d B_e = dipole ? sc.field.dipole->ecef(r_e)
                                         : igrf->ecef(sc.epoch.decimal_year() + tt / (365.25 * 86400.0), r_e,
                                                      sc.field.options);
      return field::ecef_to_eci(B_e, th);
    };
    const Eigen::Vector3d B_b = R_bi * B_eci(t, r);
    control::Measurement m;
    m.t_s = t;
    m.q_bo = q_bo;
    m.w_bo_radps = w_bo;
    m.w_bi_radps = w_bi;
    m.B_body_T = B_b;
    m.dBdt_body_Tps = R_bi * ((B_eci(t + 0.5, r + 0.5 * v) - B_eci(t - 0.5, r - 0.5 * v)) / 1.0) - w_bi.cross(B_b);
    control::PdController law_copy(gain * Kp, gain * Kd, law);
    const Eigen::Vector3d M = control::apply_limits(law_copy.command(m), sc.spacecraft.limits);
    const Eigen::Vector3d g = gravity_gradient_torque(sc.spacecraft.inertia, R_bo.col(2), sc.mu / std::pow(r.norm(), 3)) +
                              magnetic_torque(M + sc.spacecraft.residual_dipole_Am2, B_b);
    const Eigen::Vector3d wd = angular_acceleration(sc.spacecraft.inertia, w_bi, g);
    const Eigen::Vector4d qd = quaternion_rate(q_bi.coeffs(), w_bi);

    double dq = 0.0, dw = 0.0, da = 0.0;
    for (int i = 0; i < 4; ++i) dq = std::max(dq, std::abs(dx[static_cast<std::size_t>(i)] - qd[i]));
    for (int i = 0; i < 3; ++i) {
      dw = std::max(dw, std::abs(dx[static_cast<std::size_t>(4 + i)] - wd[i]));
      da = std::max(da, std::abs(dx[static_cast<std::size_t>(10 + i)] - a_grav[i]));
      EXPECT_EQ(dx[static_cast<std::size_t>(7 + i)], v[i]);
    }
    dq /= qd.norm(), dw /= wd.norm(), da /= a_grav.norm();
    EXPECT_LT(dq, 1e-12) << "case " << k;
    EXPECT_LT(dw, 1e-12) << "case " << k;
    EXPECT_LT(da, 1e-12) << "case " << k;
    worst_q = std::max(worst_q, dq), worst_w = std::max(worst_w, dw), worst_a = std::max(worst_a, da);
    ++cases;
  }
  EXPECT_EQ(cases, 300);
  std::cout << "[ measured ] right-hand side against the thesis equations, 300 states: relative |dq/dt| "
            << worst_q << ", |dw/dt| " << worst_w << ", |dv/dt| " << worst_a << "\n";
}

TEST(Simulator, BadScenariosAreErrors) {
  const control::NoControl none;
  Scenario sc = base_scenario();
  sc.duration_s = 0.0;
  test::expect_error([&] { simulate(sc, none); }, "duration must be positive and finite");
  sc = base_scenario();
  sc.output_step_s = -1.0;
  test::expect_error([&] { simulate(sc, none); }, "output step must be positive and finite");
  sc = base_scenario();
  sc.integrator.step_s = 0.0;
  test::expect_error([&] { simulate(sc, none); }, "integrator step must be positive and finite");
  sc = base_scenario();
  sc.q_bo0 = Quaternion(0, 0, 0, 0);
  test::expect_error([&] { simulate(sc, none); }, "quaternion is zero");
  sc = base_scenario();
  sc.orbit0.r_eci_m = Eigen::Vector3d(6000e3, 0, 0);  // inside the Earth
  test::expect_error([&] { simulate(sc, none); }, {"perigee radius", "below the Earth's equatorial radius"});
  sc = base_scenario();
  sc.w0_radps = Eigen::Vector3d(NAN, 0, 0);
  test::expect_error([&] { simulate(sc, none); }, "initial angular velocity is not finite");
  sc = base_scenario();
  sc.field.dipole.reset();
  test::expect_error([&] { simulate(sc, none); }, "no field model");
}

// What passes as numbers but no spacecraft or run has, and more work than simulator.hpp's
// bounds: refused by validation, before the run, with a message that says what to change.
TEST(Simulator, MagnitudesAndWorkAreBounded) {
  const control::NoControl none;
  const auto refused = [&](const Scenario& sc, const std::string& want, const control::Controller& c) {
    test::expect_error([&] { (void)simulate(sc, c); }, want);
  };
  Scenario sc = base_scenario();
  sc.spacecraft.inertia = Inertia::diagonal(1e300, 1.4e300, 0.6e300);
  refused(sc, "inertia 1.4e+300 kg m^2 is outside 1e-9..1e12 kg m^2", none);
  sc.spacecraft.inertia = Inertia::diagonal(1e-300, 1.4e-300, 0.6e-300);
  refused(sc, "inertia 1.4e-300 kg m^2 is outside 1e-9..1e12 kg m^2", none);
  sc = base_scenario();
  sc.q_bo0 = Quaternion(1e200, 0, 0, 1e200);
  refused(sc, "initial quaternion q_bo has a component of 1e+200: give a unit quaternion", none);
  sc = base_scenario();
  sc.integrator.method = Integrator::rk4;
  sc.integrator.step_s = 1000.0;
  refused(sc, "an RK4 step of 1000 s cannot follow the orbit (period 5536", none);
  sc.integrator.step_s = 1e-7;
  refused(sc, "asks for 5.4e+10 steps, more than the limit of 1e9", none);
  sc = base_scenario();
  sc.duration_s = 1e9;
  sc.output_step_s = 1e-6;
  refused(sc, "asks for 1e+15 history samples, more than the limit of 1e7: lengthen output_step_s", none);
  sc = base_scenario();
  sc.duration_s = 1e12;
  sc.output_step_s = 1e6;
  refused(sc, "asks for at least 1.66667e+10 steps of at most 60 s", none);
  sc = base_scenario();
  const control::PdController sampled(Eigen::Matrix3d::Identity() * 1e-4, Eigen::Matrix3d::Identity() * 5e-3,
                                      control::MomentLaw::mapping, 1e-300);
  refused(sc, "at a sample period of 1e-300 s asks for 5.4e+303 controller samples (each ends an integrator step), more than the limit of 1e9",
          sampled);
  // a field model's range: the apogee of an orbit of e = 0.99, and a run past the model's span
  sc = base_scenario();
  sc.field.dipole.reset();
  sc.field.model = std::make_shared<field::FieldModel>(field::builtin_model("thesis-b1"));
  sc.orbit0 = orbit::to_state({700000e3, 0.99, 51.6 * kDeg, 0.0, 0.0, 0.0});
  refused(sc, "the apogee radius 1.393e+06 km (a 700000 km, e 0.99, perigee altitude 621.863 km) is beyond the range", none);
  sc.orbit0 = base_scenario().orbit0;
  sc.duration_s = 10 * 365.25 * 86400;
  sc.output_step_s = 3600;
  refused(sc, "the run ends in 2009.5", none);
}

}  // namespace
}  // namespace magadcs::sim

namespace magadcs::sim {
namespace {

// The problem stated in shared/peers/octave_sim.m (and scipy_sim.py): circular 380 km orbit at
// 51.6 deg, the thesis's tilted dipole (30115 nT, 169.54 deg, 108.43 deg) turning at
// 7.2921152e-5 rad/s from Greenwich angle 0, P-D mapping law Kp = 1e-4, Kd = 5e-3.
Scenario peer_problem() {
  Scenario sc;
  sc.epoch = Epoch::parse("2000-01-01T00:00:00");
  sc.spacecraft.inertia = Inertia::diagonal(1.0, 1.4, 0.6);
  sc.orbit0 = orbit::to_state({6378137.0 + 380e3, 0.0, 51.6 * kDeg, 0.0, 0.0, 0.0}, 3.986004418e14);
  sc.mu = 3.986004418e14;
  sc.field.dipole = field::DipoleField::from_parameters(30115e-9, 169.54 * kDeg, 108.43 * kDeg, 6371.2e3);
  sc.field.theta_g0_rad = 0.0;
  sc.field.earth_rate_radps = 7.2921152e-5;
  sc.q_bo0 = Quaternion::from_axis_angle({1, 1, 1}, 30 * kDeg);
  sc.w0_radps = Eigen::Vector3d(0.02, -0.02, 0.01);
  sc.w0_frame = RateFrame::body_orbit;
  sc.integrator.method = Integrator::rk4;
  sc.integrator.step_s = 1.0;
  sc.duration_s = 86400.0;
  sc.output_step_s = 86400.0;
  return sc;
}

// Against scipy's RK4 (h = 1 s) on the same problem over one day, as shared/peers/README.md
// prints it (Hamilton, scalar first, body -> inertial, not renormalised; renormalising does not
// change an RK4 trajectory since dq/dt is linear in q): 1e-8 in q and in w (rad/s), the issue's
// bound, which shows that it is the same computation.
TEST(Simulator, PeerProblemMatchesScipyRk4) {
  const control::PdController pd(Eigen::Matrix3d::Identity() * 1e-4, Eigen::Matrix3d::Identity() * 5e-3,
                                 control::MomentLaw::mapping);
  const Eigen::Vector4d peer_q(-0.750968115688, 0.198147174161, 0.407812035537, -0.480076983603);
  const Eigen::Vector3d peer_w(-1.770781989233e-03, -2.385015155011e-02, -2.030908760606e-02);
  const Quaternion q = Quaternion::from_hamilton(peer_q.normalized());
  // the orbit integrated with the attitude (magadcs's default) and in closed form (the peers')
  for (OrbitPropagation prop : {OrbitPropagation::numerical, OrbitPropagation::kepler}) {
    Scenario sc = peer_problem();
    sc.orbit_propagation = prop;
    const Result r = simulate(sc, pd);
    const Sample& s = r.history.back();
    ASSERT_NEAR(s.t_s, 86400.0, 1e-9);
    const double dq = std::min((s.q_bi.coeffs() - q.coeffs()).norm(), (s.q_bi.coeffs() + q.coeffs()).norm());
    const char* name = prop == OrbitPropagation::kepler ? "kepler" : "numerical";
    EXPECT_LT(dq, 1e-8) << name;
    EXPECT_LT((s.w_bi_radps - peer_w).norm(), 1e-8) << name;
    std::cout << "[ measured ] peer problem, RK4 1 s, one day, " << name << " orbit: |dq| " << dq << ", |dw| "
              << (s.w_bi_radps - peer_w).norm() << " rad/s, wall " << r.summary.wall_time_s << " s\n";
  }
}

// The closed-form orbit (OrbitPropagation::kepler) against the integrated one on three orbits:
// near-circular, e = 0.05 and e = 0.2 (perigee 7200 km), each with a full inertia, a residual
// dipole and the P-D law, with RK4 1 s (the fused step, whose orbital frame comes from the half
// angles of E; moment limits active) and Dormand-Prince at rtol 1e-12 (the plain right-hand
// side). The integrated orbit is accurate to a fraction of a millimetre here (RK4 at 1 s: local
// error ~ (n h)^5 r), which the attitude sees through the frame as |dr| / r < 1e-12. The two
// Dormand-Prince runs take different steps (the integrated one's error test includes r, v), each
// within its tolerance over one orbit: 1e-10; so that run has a smooth right-hand side: no
// limits (a clipped moment has a kink that steps of different lengths straddle differently:
// 1e-8 measured) and a body that stays away from the P-D law's switch at 180 deg (the sign of q4
// in eq. 5.40). A slip in the frame's quaternion (a
// sign of nu/2, the wrong axis) or in E is of order 1 and fails at once.
TEST(Simulator, KeplerOrbitMatchesTheIntegratedOne) {
  const struct {
    double a_m, e;
  } orbits[] = {{6764.44e3, 9.877e-4}, {7200e3, 0.05}, {9000e3, 0.2}};
  Eigen::Matrix3d I;
  I << 1.0, 0.05, -0.02, 0.05, 1.4, 0.03, -0.02, 0.03, 0.6;
  Eigen::Matrix3d Kp;
  Kp << 0.5, 0.1, 0.0, -0.1, 0.6, 0.05, 0.0, 0.02, 0.4;
  const control::PdController pd(1e-3 * Kp, 4e-2 * Kp, control::MomentLaw::mapping);
  for (const auto& o : orbits) {
    for (Integrator m : {Integrator::rk4, Integrator::dopri5}) {
      Scenario sc = base_scenario();
      sc.orbit0 = orbit::to_state({o.a_m, o.e, 63.0 * kDeg, 40.0 * kDeg, 70.0 * kDeg, 10.0 * kDeg});
      sc.spacecraft.inertia = Inertia(I);
      sc.spacecraft.residual_dipole_Am2 = Eigen::Vector3d(2e-5, -1e-5, 5e-6);
      if (m == Integrator::rk4) sc.spacecraft.limits.max_Am2 = Eigen::Vector3d(2e-4, 2e-4, 2e-4);
      sc.q_bo0 = Quaternion::from_axis_angle({1, -2, 0.5}, 20 * kDeg);
      sc.w0_radps = Eigen::Vector3d(2e-4, -1e-4, 1.5e-4);
      sc.duration_s = orbit::period_s(o.a_m);
      sc.output_step_s = sc.duration_s / 16;
      sc.integrator.method = m;
      sc.integrator.step_s = 1.0;
      sc.integrator.rtol = 1e-12;
      sc.integrator.atol = 1e-14;
      const Result num = simulate(sc, pd);
      sc.orbit_propagation = OrbitPropagation::kepler;
      const Result kep = simulate(sc, pd);
      ASSERT_EQ(num.history.size(), kep.history.size());
      double dq = 0.0, dw = 0.0, dB = 0.0, worst = 0.0, clipped = 0.0;
      for (std::size_t k = 0; k < num.history.size(); ++k) {
        const Sample& a = num.history[k];
        const Sample& b = kep.history[k];
        dq = std::max(dq, (a.q_bo.canonical().coeffs() - b.q_bo.canonical().coeffs()).norm());
        dw = std::max(dw, (a.w_bo_radps - b.w_bo_radps).norm());
        dB = std::max(dB, (a.B_orbit_T - b.B_orbit_T).norm() / a.B_orbit_T.norm());
        worst = std::max(worst, a.pointing_error_rad);
        clipped = std::max(clipped, (a.M_cmd_Am2 - a.M_applied_Am2).norm());
      }
      const double bound = m == Integrator::rk4 ? 1e-12 : 1e-10;
      EXPECT_LT(dq, bound) << "e " << o.e << " integrator " << static_cast<int>(m);
      EXPECT_LT(dw, bound * 1e-2) << "e " << o.e << " integrator " << static_cast<int>(m);  // rates ~1e-3 rad/s
      EXPECT_LT(dB, 1e-11) << "e " << o.e << " integrator " << static_cast<int>(m);
      EXPECT_LT(worst, 170 * kDeg);
      EXPECT_GT(num.history.back().pointing_error_rad, 1e-3);  // it moved: the comparison is not trivial
      std::cout << "[ measured ] kepler vs integrated orbit, e " << o.e << ", integrator " << static_cast<int>(m)
                << ": |dq_bo| " << dq << ", |dw_bo| " << dw << " rad/s, |dB_o|/|B| " << dB << ", clipped by "
                << clipped << " A m^2\n";
    }
  }
}

TEST(Simulator, KeplerOrbitRejectsJ2) {
  Scenario sc = base_scenario();
  sc.orbit_propagation = OrbitPropagation::kepler;
  sc.j2 = true;
  test::expect_error([&] { simulate(sc, control::NoControl()); }, "kepler");
}

}  // namespace
}  // namespace magadcs::sim
