#include "magadcs/sim/simulator.hpp"

// GCC 12 warns -Wmaybe-uninitialized inside Boost.Odeint's stepper copy constructors (the
// controlled steppers copy default-constructed error steppers whose buffers are resized before
// use): a false positive in library code, silenced for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "magadcs/error.hpp"
#include "magadcs/control/flight_computer.hpp"
#include "magadcs/orbit/orbital_frame.hpp"
#include "magadcs/sim/rules.hpp"
#include "right_hand_side.hpp"

namespace magadcs::sim {
namespace {

namespace ode = boost::numeric::odeint;
using detail::RightHandSide;
using detail::StageRecord;
using detail::X;

Eigen::Vector3d w_of(const X& x) { return {x[4], x[5], x[6]}; }

void normalise(X& x) {
  const double n2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  const double n = std::sqrt(n2);
  if (!std::isfinite(n) || n == 0.0)
    throw Error("simulation diverged: the attitude quaternion is not finite");
  const double inv = n * (1.0 / n2);  // = 1 / n, square root and quotient side by side
  for (int i = 0; i < 4; ++i) x[static_cast<std::size_t>(i)] *= inv;
}

// dq(e) q: q turned by the rotation vector e [rad] (body axes), exactly.
Quaternion turned(const Quaternion& q, const Eigen::Vector3d& e) {
  const double a = e.norm();
  if (a == 0.0) return q;
  return (Quaternion::from_axis_angle(e / a, a) * q).normalized();
}

void require(bool ok, const std::string& what) {
  if (!ok) throw Error("scenario: " + what);
}

// What validate() adds to the finiteness checks: magnitudes no spacecraft has (they pass as
// numbers and fail later as "diverged"). The rules between keys (the work a run asks for, an RK4
// step against the orbit, the field model's range) are sim/rules.hpp's.
void check_magnitudes(const Scenario& sc) {
  const double I_max = sc.spacecraft.inertia.matrix().cwiseAbs().maxCoeff();
  require(I_max >= 1e-9 && I_max <= 1e12,
          "inertia " + format_number(I_max, 6) +
              " kg m^2 is outside 1e-9..1e12 kg m^2, the range of any spacecraft "
              "(check the unit: kg m^2)");
}

void validate(const Scenario& sc) {
  require(std::isfinite(sc.duration_s) && sc.duration_s > 0.0, "duration must be positive and finite");
  require(std::isfinite(sc.output_step_s) && sc.output_step_s > 0.0,
          "output step must be positive and finite");
  require(std::isfinite(sc.integrator.step_s) && sc.integrator.step_s > 0.0,
          "integrator step must be positive and finite");
  require(sc.integrator.rtol > 0.0 && sc.integrator.atol > 0.0, "integrator tolerances must be positive");
  require(sc.integrator.max_step_s > 0.0, "integrator max step must be positive");
  require(sc.w0_radps.allFinite(), "initial angular velocity is not finite");
  require(sc.spacecraft.residual_dipole_Am2.allFinite(), "residual dipole is not finite");
  require(sc.field.dipole || sc.field.model || sc.field.uniform_eci_T, "no field model");
  require(!sc.field.uniform_eci_T || sc.field.uniform_eci_T->allFinite(), "the uniform field is not finite");
  require(std::isfinite(sc.field.earth_rate_radps), "Earth rotation rate is not finite");
  const double q_max = sc.q_bo0.coeffs().cwiseAbs().maxCoeff();
  require(!(q_max > 1e6), "initial quaternion q_bo has a component of " + format_number(q_max, 6) +
                              ": give a unit quaternion (it is normalised; components up to 1e6)");
  (void)sc.q_bo0.normalized();  // throws for a zero or non-finite quaternion
  require(sc.mu > 0.0 && std::isfinite(sc.mu), "gravitational parameter must be positive");
  orbit::validate(sc.orbit0);
  if (sc.orbit_propagation == OrbitPropagation::sgp4) {
    require(sc.tle.has_value(), "orbit propagation sgp4 needs a two-line element set");
    require(!sc.j2, "orbit propagation sgp4 includes J2 itself (orbit.j2 must be false)");
    require(std::isfinite(sc.tle_node_step_s) && sc.tle_node_step_s > 0.0 && sc.tle_node_step_s <= 600.0,
            "the SGP4 node step must be in (0, 600] s");
  }
  // a bound orbit whose perigee clears the Earth (e < 1, a (1 - e) above the equatorial radius)
  orbit::validate(orbit::to_elements(sc.orbit0, sc.mu));
  const Environment& env = sc.environment;
  if (!sc.spacecraft.plates.empty()) env::validate_plates(sc.spacecraft.plates);
  require(std::isfinite(env.sun_step_s) && env.sun_step_s > 0.0 && env.sun_step_s <= 86400.0,
          "the Sun's track step must be in (0, 86400] s");
  require(std::isfinite(env.hp_cos_exponent) && env.hp_cos_exponent >= 1.0 && env.hp_cos_exponent <= 12.0,
          "the Harris-Priester cosine exponent must be in [1, 12] (2 low inclination, 6 polar)");
  check_magnitudes(sc);
}

// Each part of the flight hardware on its own (its ranges); the rules between the parts and the
// flight computer's period are sim/rules.hpp's.
void validate_parts(const Scenario& sc) {
  const Hardware& hw = sc.hardware;
  if (hw.magnetometer) control::validate(*hw.magnetometer);
  if (hw.torquers) control::validate(*hw.torquers, sc.spacecraft.limits);
  if (hw.flight_field)
    require(hw.flight_field->model != nullptr, "the flight software's field model (hardware.flight_field) is empty");
  if (hw.estimator) validate(*hw.estimator);
  if (hw.gyro) control::validate(*hw.gyro);
  if (hw.sun_sensors) control::validate(*hw.sun_sensors);
  if (hw.camera) control::validate(*hw.camera);
}

// The flight computer's cycle of a sampled law (control/torquer_drive.hpp): in each period
// [t_k, t_k + T) the coils go off at t_k (where they were on: duty 1 with a blanking window),
// the magnetometer is read and the command applied at t_k + t_b, and the coils go off at
// t_k + t_b + d (T - t_b) (duty below 1). Without blanking and at duty 1, one event per period:
// the sample of a zero-order hold.
class FlightCycle {
 public:
  enum Kind { off, read_and_apply };
  FlightCycle(double period_s, const control::TorquerSpec& t) : T_(period_s) {
    const double tb = t.blanking_s, on = t.duty * (period_s - tb);
    if (tb > 0.0 && t.duty == 1.0) events_[n_++] = {0.0, off};
    events_[n_++] = {tb, read_and_apply};
    if (t.duty < 1.0) events_[n_++] = {tb + on, off};
  }
  [[nodiscard]] double next_time() const { return static_cast<double>(k_) * T_ + events_[j_].offset_s; }
  [[nodiscard]] Kind next_kind() const { return events_[j_].kind; }
  void pop() {
    if (++j_ == n_) j_ = 0, ++k_;
  }

 private:
  struct Event {
    double offset_s;
    Kind kind;
  };
  double T_;
  Event events_[3]{};
  int n_ = 0, j_ = 0;
  long k_ = 0;
};

// The flight computer of a sampled law on sc (make_flight_computer), theta0 the Earth rotation
// angle at the epoch.
control::FlightComputer flight_computer(const Scenario& sc, std::unique_ptr<control::Controller> law, double theta0) {
  std::optional<control::AttitudeEstimator> estimator;
  if (const auto& es = sc.hardware.estimator) {
    control::EstimatorModel em;
    em.gyro = sc.hardware.gyro.has_value();
    // the magnetometer's white noise and its LSB's (uniform: q^2 / 12) per axis
    if (const auto& ms = sc.hardware.magnetometer; ms && !ms->ideal()) {
      const control::Magnetometer mag(*ms, law->sample_period_s(), sc.seed);
      em.magnetometer_sigma_T = std::hypot(mag.noise_sigma_T(), ms->quantum_T / std::sqrt(12.0));
    }
    em.sun_sensors = sc.hardware.sun_sensors;
    em.camera = sc.hardware.camera;
    em.inertia = sc.spacecraft.inertia;
    em.mu_m3ps2 = sc.mu;
    em.epoch = sc.epoch;
    em.duration_s = sc.duration_s;
    estimator.emplace(*es, em);
  }
  std::optional<control::FlightFieldModel> flight_field;
  if (const auto& ff = sc.hardware.flight_field)
    flight_field = control::FlightFieldModel{ff->model, ff->options, ff->frozen_year, sc.epoch.decimal_year(),
                                             theta0,    sc.field.earth_rate_radps};
  std::optional<control::DipoleEstimator> dipole;
  if (const auto& ds = sc.hardware.dipole_estimator) {
    control::DipoleEstimatorModel dm;
    dm.inertia = sc.spacecraft.inertia;
    dm.mu_m3ps2 = sc.mu;
    // the coils' mean moment over a period per unit of target: on for d (T - t_b) of T
    if (const auto& t = sc.hardware.torquers) {
      const double T = law->sample_period_s();
      dm.on_fraction = t->duty * (T - t->blanking_s) / T;
    }
    dipole.emplace(*ds, dm);
  }
  return control::FlightComputer(std::move(law), std::move(flight_field), std::move(estimator), std::move(dipole));
}

}  // namespace

control::FlightComputer make_flight_computer(const Scenario& sc, const control::Controller& law) {
  std::unique_ptr<control::Controller> c = law.clone();
  c->reset();
  if (!(c->sample_period_s() > 0.0)) throw Error("flight computer: the law is continuous (give it a sample period)");
  return flight_computer(sc, std::move(c), sc.field.theta_g0_rad ? *sc.field.theta_g0_rad : sc.epoch.gmst_rad());
}

Equilibrium equilibrium(const Scenario& sc) {
  if (!sc.q_bo_target) return orbit_pointing_equilibrium(sc.spacecraft.inertia);
  const double a = orbit::to_elements(sc.orbit0, sc.mu).a_m;
  return commanded_equilibrium(sc.spacecraft.inertia, *sc.q_bo_target, std::sqrt(sc.mu / (a * a * a)), 1e-3,
                               "target attitude q_bo");
}

void set_pointing_errors(Sample& s, const Equilibrium& eq) {
  s.body_error_rad = s.q_bo.angle_rad();
  // q_eo = q_eb q_bo (R_eo = R_eb R_bo): the attitude of the equilibrium frame's body
  s.pointing_error_rad = eq.is_identity() ? s.body_error_rad : (eq.q_bo.conjugate() * s.q_bo).angle_rad();
}

void set_tle_orbit(Scenario& sc, const orbit::Tle& tle) {
  sc.tle = tle;
  sc.orbit_propagation = OrbitPropagation::sgp4;
  sc.j2 = false;
  sc.orbit0 = parts::TleOrbit(tle, sc.epoch, sc.mu, sc.tle_node_step_s).exact(0.0);
}

namespace {
// A scenario on a TLE orbit carries orbit0 from it (set_tle_orbit); a caller that set the
// element set alone gets orbit0 here, so that the initial frame is the TLE's.
const Scenario& with_tle_state(const Scenario& sc, std::optional<Scenario>& copy) {
  if (sc.orbit_propagation != OrbitPropagation::sgp4 || !sc.tle) return sc;
  copy.emplace(sc);
  copy->orbit0 = parts::TleOrbit(*sc.tle, sc.epoch, sc.mu, sc.tle_node_step_s).exact(0.0);
  return *copy;
}
Result run(const Scenario& sc, const control::Controller& controller, SampleSink* sink, FlightObserver* observer);
}  // namespace

Result simulate(const Scenario& scenario, const control::Controller& controller, SampleSink* sink) {
  return simulate(scenario, controller, sink, nullptr);
}

Result simulate(const Scenario& scenario, const control::Controller& controller, SampleSink* sink,
                FlightObserver* observer) {
  std::optional<Scenario> copy;
  return run(with_tle_state(scenario, copy), controller, sink, observer);
}

namespace {
Result run(const Scenario& sc, const control::Controller& controller, SampleSink* sink, FlightObserver* observer) {
  validate(sc);
  const Equilibrium eq = equilibrium(sc);
  const auto wall0 = std::chrono::steady_clock::now();
  std::unique_ptr<control::Controller> ctrl = controller.clone();
  ctrl->reset();
  const double period = ctrl->sample_period_s();
  require(std::isfinite(period) && period >= 0.0, "controller sample period must be >= 0");
  validate_parts(sc);
  check_rules(sc, period);
  const double theta0 = sc.field.theta_g0_rad ? *sc.field.theta_g0_rad : sc.epoch.gmst_rad();
  RightHandSide plant(sc, *ctrl, theta0, sc.epoch.decimal_year());
  // the law (owned by the flight computer of a sampled law, below)
  control::Controller* const law = ctrl.get();

  // Initial state: q_bi = q_bo q_oi (R_bi = R_bo R_oi), w_bi from eq. 3.29 if w0 is w_bo.
  const Eigen::Vector3d r0 = sc.orbit0.r_eci_m, v0 = sc.orbit0.v_eci_mps;
  const Eigen::Matrix3d R_oi0 = orbit::R_oi(sc.orbit0);
  const Quaternion q_bo0 = sc.q_bo0.normalized();
  const Quaternion q_bi0 = (q_bo0 * Quaternion::from_matrix(R_oi0)).normalized();
  Eigen::Vector3d w_bi0 = sc.w0_radps;
  if (sc.w0_frame == RateFrame::body_orbit)
    w_bi0 += q_bo0.matrix() * R_oi0 * (r0.cross(v0) / r0.squaredNorm());
  X x{q_bi0.coeffs()[0],
      q_bi0.coeffs()[1],
      q_bi0.coeffs()[2],
      q_bi0.coeffs()[3],
      w_bi0.x(),
      w_bi0.y(),
      w_bi0.z(),
      r0.x(),
      r0.y(),
      r0.z(),
      v0.x(),
      v0.y(),
      v0.z()};

  Result res;
  Summary& sum = res.summary;
  const Inertia& I = sc.spacecraft.inertia;
  auto kinetic = [&](const X& s) {
    const Eigen::Vector3d w = w_of(s);
    return 0.5 * w.dot(I.matrix() * w);
  };
  sum.initial_kinetic_energy_J = kinetic(x);

  double t = 0.0;
  // the flight loop of a sampled law: its cycle, the torquers' drive (ideal when not given:
  // the command within the limits, held to the next sample) and the magnetometer
  const control::TorquerSpec torquers = sc.hardware.torquers.value_or(control::TorquerSpec{});
  std::optional<FlightCycle> cycle;
  std::optional<control::TorquerDrive> drive;
  std::optional<control::Magnetometer> magnetometer;
  // the flight computer of a sampled law (control/flight_computer.hpp): it owns the law, the
  // filter and the flight field model, and is given readings only; the plant's attitude sensors
  std::optional<control::FlightComputer> fc;
  std::optional<AttitudeSensors> attitude_sensors;
  if (!plant.continuous()) {
    cycle.emplace(period, torquers);
    drive.emplace(torquers, sc.spacecraft.limits);
    plant.use_drive(&*drive, drive->dynamic() && sc.integrator.method != Integrator::rk4);
    if (sc.hardware.magnetometer && !sc.hardware.magnetometer->ideal())
      magnetometer.emplace(*sc.hardware.magnetometer, period, sc.seed);
    fc.emplace(flight_computer(sc, std::move(ctrl), theta0));
    if (sc.hardware.estimator)
      attitude_sensors.emplace(sc.hardware.gyro, sc.hardware.sun_sensors, sc.hardware.camera, sc.epoch,
                               sc.duration_s, sc.environment.sun_step_s,
                               sc.environment.shadow == ShadowModel::conical       ? parts::Shadow::conical
                               : sc.environment.shadow == ShadowModel::cylindrical ? parts::Shadow::cylindrical
                                                                                   : parts::Shadow::none,
                               sc.seed);
  } else if (sc.hardware.torquers) {
    drive.emplace(torquers, sc.spacecraft.limits);  // for the power of a continuous law's moment
  }
  const bool limited = (sc.spacecraft.limits.max_Am2.array() > 0.0 && sc.spacecraft.limits.max_Am2.array().isFinite()).any();
  Eigen::Vector3d period_target = Eigen::Vector3d::Zero();  // the present period's target
  // the period's mean power, exact: its on-window and the coils' decay after it, from the drive's
  // closed form on a copy made at the period's start (computed only where a sample is recorded)
  std::optional<control::TorquerDrive> period_drive;
  double period_start = 0.0;
  auto period_power = [&]() {
    if (!period_drive) return 0.0;
    control::TorquerDrive d = *period_drive;
    const double t_off = period_start + torquers.duty * (period - torquers.blanking_s);
    double E = d.integrate(period_start, t_off).energy_J;
    d.switch_to(t_off, Eigen::Vector3d::Zero());
    E += d.integrate(t_off, period_start + period).energy_J;
    return E / period;
  };
  Eigen::Vector3d B_read = Eigen::Vector3d::Zero();  // the field the law read at its last sample
  Eigen::Vector3d B_read_error = Eigen::Vector3d::Zero();  // and its error
  sum.modes = law->mode_names();
  int mode = law->mode();
  // the coils' moment at the last interval's end (the drive's integrals give it), for the events
  // at that time: no second evaluation of the exponentials
  double m_end_t = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d m_end = Eigen::Vector3d::Zero();
  auto coil_moment_now = [&]() -> Eigen::Vector3d { return t == m_end_t ? m_end : drive->moment(t); };
  SensedTruth last_truth;  // at the last cycle, for the estimate's record
  control::FlightReadings readings;  // a cycle's
  auto handle_event = [&](FlightCycle::Kind kind) {
    if (kind == FlightCycle::off) {
      drive->switch_to(t, Eigen::Vector3d::Zero(), coil_moment_now());
      plant.hold_applied(Eigen::Vector3d::Zero());
      return;
    }
    // the plant's side: the truth at t_k and what the sensors make of it
    control::Measurement truth;
    plant.measurement(t, x, truth);
    const Quaternion q_bi = Quaternion(x[0], x[1], x[2], x[3]).normalized();
    // (one object for the run: each cycle sets what it reads)
    control::AttitudeReadings& rd = readings.sensors;
    rd.first.reset();
    rd.t_s = t;
    rd.r_eci_m = Eigen::Vector3d(x[7], x[8], x[9]);  // a GPS receiver's
    rd.v_eci_mps = Eigen::Vector3d(x[10], x[11], x[12]);
    const Eigen::Vector3d m_coils = coil_moment_now();
    rd.B_body_T = magnetometer ? magnetometer->read(t, truth.B_body_T, m_coils) : truth.B_body_T;
    B_read = rd.B_body_T;
    B_read_error = rd.B_body_T - truth.B_body_T;
    // a filter without a field model of its own compares the magnetometer with a perfect
    // model's field
    if (attitude_sensors && !sc.hardware.flight_field) rd.B_ref_eci_T = q_bi.matrix().transpose() * truth.B_body_T;
    readings.dBdt_body_Tps = truth.dBdt_body_Tps;
    if (attitude_sensors) {
      attitude_sensors->read({t, q_bi, truth.w_bi_radps, rd.r_eci_m}, rd);
      if (!fc->estimator()->started()) {
        // the first estimate handed to the flight software: the truth turned by the first error
        const control::EstimatorSpec& es = *sc.hardware.estimator;
        rd.first = control::AttitudeReadings::First{turned(q_bi, es.initial_error_rad),
                                                    truth.w_bi_radps + es.initial_rate_error_radps};
      }
      last_truth = {t, q_bi, truth.w_bi_radps, rd.r_eci_m};
    } else {
      readings.attitude = control::FlightReadings::Attitude{truth.q_bo, q_bi, truth.w_bo_radps, truth.w_bi_radps};
    }
    // the flight computer's side
    Eigen::Vector3d cmd;
    try {
      cmd = fc->cycle(readings);
    } catch (const Error& e) {  // say where in the run, and what the law read
      throw Error("the law's sample at t = " + format_number(t, 10) + " s (the field it read: " +
                  format_number(rd.B_body_T.norm() * 1e9, 6) + " nT" +
                  (magnetometer ? ", from the magnetometer, hardware.magnetometer" : "") + "): " + e.what());
    }
    drive->switch_to(t, drive->quantise(limited ? control::apply_limits(cmd, sc.spacecraft.limits) : cmd), m_coils);
    fc->applied(drive->target());
    if (observer != nullptr) observer->cycle(readings, cmd, drive->target());
    plant.set_command(cmd, drive->target());
    plant.hold_applied(drive->target());
    period_target = drive->target();
    if (drive->spec().has_power()) period_drive.emplace(*drive), period_start = t;  // its power: at a record
    if (law->mode() != mode) {
      sum.mode_changes.push_back({t, mode, law->mode()});
      // detumbled: the first change out of a mode manager's detumble (into pointing or capture)
      if (mode == 0 && sum.modes.size() >= 2 && sum.modes[0] == "detumble" && !sum.detumble_time_s)
        sum.detumble_time_s = t;
      mode = law->mode();
    }
  };
  auto events_due = [&]() {
    while (cycle && t >= cycle->next_time() - 1e-9 * std::max(1.0, std::abs(t))) {
      const FlightCycle::Kind kind = cycle->next_kind();
      cycle->pop();
      handle_event(kind);
    }
  };
  events_due();  // those at t = 0
  std::optional<double> settle_start;
  HistoryStatistics stats;
  auto record = [&](double tt) {
    StageRecord rec;
    plant.record(tt, x, rec);
    set_pointing_errors(rec.sample, eq);
    Sample& s = rec.sample;
    s.mode = mode;
    s.B_measured_body_T = cycle ? B_read : s.B_body_T;
    s.B_measurement_error_T = cycle ? B_read_error : Eigen::Vector3d::Zero();
    if (attitude_sensors)
      s.estimate = estimate_record(*fc->estimator(), last_truth.q_bi, last_truth.w_bi_radps,
                                   attitude_sensors->gyro_bias_radps());
    if (drive && cycle) {
      // the period's duty and its mean power
      s.duty = drive->duty_of(period_target);
      s.coil_power_W = period_power();
    } else if (drive) {
      s.coil_power_W = drive->power_W(s.M_applied_Am2);
    }
    stats.add(s);
    if (sink != nullptr)
      sink->add(s);
    else
      res.history.push_back(s);
    const double ok_angle = sc.settling.angle_rad;
    if (ok_angle > 0.0) {
      if (s.pointing_error_rad < ok_angle && s.w_bo_radps.norm() < sc.settling.rate_radps) {
        if (!settle_start) settle_start = tt;
        if (!sum.settling_time_s && tt - *settle_start >= sc.settling.hold_s)
          sum.settling_time_s = *settle_start;
      } else {
        settle_start.reset();
        sum.settling_time_s.reset();
      }
    }
  };
  if (sink == nullptr)
    res.history.reserve(static_cast<std::size_t>(std::min(sc.duration_s / sc.output_step_s, 1e6)) + 2);
  record(0.0);

  auto dopri = ode::make_controlled<ode::runge_kutta_dopri5<X>>(sc.integrator.atol, sc.integrator.rtol);
  auto rkf = ode::make_controlled<ode::runge_kutta_fehlberg78<X>>(sc.integrator.atol, sc.integrator.rtol);
  double dt_try = sc.integrator.step_s;
  const double tend = sc.duration_s;
  long out_k = 1;
  const double eps = 1e-9;
  // the coils' energy and peak power, exact over each interval between the cycle's events
  double energy = 0.0, peak_power = 0.0, m2_integral = 0.0;
  const bool mean_per_step = drive && drive->dynamic() && cycle && sc.integrator.method == Integrator::rk4;

  auto advance = [&](double t_stop) {
    const double t_start = t;
    // an interval between events that is one RK4 step (the usual case at a 1 s step): the
    // drive's integrals once, for the step's mean moment and for the energy below
    std::optional<control::TorquerDrive::Interval> whole;
    if (cycle && sc.integrator.method == Integrator::rk4 && t_stop - t <= sc.integrator.step_s) {
      whole = drive->integrate(t_start, t_stop);
      if (mean_per_step && t_stop > t) plant.hold_applied(whole->m1_integral / (t_stop - t));
    }
    while (t < t_stop - eps * std::max(1.0, std::abs(t_stop))) {
      const double room = t_stop - t;
      if (sc.integrator.method == Integrator::rk4) {
        const double h = std::min(sc.integrator.step_s, room);
        const double t_next = (h == room) ? t_stop : t + h;
        if (mean_per_step && !whole) plant.hold_applied(drive->mean_moment(t, t_next));
        plant.rk4_step(x, t, h);
        t = t_next;
        normalise(x);
        ++sum.steps;
        continue;
      }
      double dt = std::min({dt_try, room, sc.integrator.max_step_s});
      const bool limited_step = dt == room;
      ode::controlled_step_result r = sc.integrator.method == Integrator::dopri5
                                          ? dopri.try_step(std::ref(plant), x, t, dt)
                                          : rkf.try_step(std::ref(plant), x, t, dt);
      if (r == ode::success) {
        if (limited_step) t = t_stop;
        plant.sync_orbit(x, t);
        normalise(x);
        dopri.reset();  // the state was changed after the step: no first-same-as-last reuse
        ++sum.steps;
        if (!limited_step || dt > dt_try) dt_try = dt;
      } else {
        dt_try = dt;
        if (dt_try < 1e-10) throw Error("simulation: step size underflow at t = " + format_number(t) + " s");
      }
    }
    if (cycle) {
      const control::TorquerDrive::Interval in = whole ? *whole : drive->integrate(t_start, t_stop);
      m2_integral += in.m2_integral;
      m_end = in.m_end, m_end_t = t_stop;
      if (drive->spec().has_power()) {
        energy += in.energy_J;
        // |m| is monotone between the switches (a first-order response): the peak is at an end
        peak_power = std::max({peak_power, drive->power_W(drive->moment(t_start)), drive->power_W(in.m_end)});
      }
    }
  };

  while (t < tend - eps) {
    const double next_out = std::min(static_cast<double>(out_k) * sc.output_step_s, tend);
    const double next_event = cycle ? cycle->next_time() : std::numeric_limits<double>::infinity();
    const double t_stop = std::min(next_out, next_event);
    advance(t_stop);
    t = t_stop;
    if (cycle && t >= next_event - eps) {
      events_due();
      dopri.reset();
    }
    if (t >= next_out - eps) {
      record(t);
      ++out_k;
      if (sc.settling.stop && sum.settling_time_s) {
        sum.stopped_by_event = true;
        break;
      }
    }
  }

  stats.finish(sum);
  if (fc && fc->dipole_estimator()) sum.residual_dipole_estimate_Am2 = fc->dipole_estimator()->estimate();
  if (cycle) {  // exact where the drive's intervals are known
    // the moment's integrated square and RMS over the run from the coils' moment, not from the
    // history's period targets (which the coils carry only in their on-window)
    sum.moment_squared_integral = m2_integral;
    sum.rms_moment_norm_Am2 = sum.final_time_s > 0.0 ? std::sqrt(m2_integral / sum.final_time_s) : 0.0;
    sum.coil_energy_J = energy;
    sum.peak_coil_power_W = peak_power;
    sum.mean_coil_power_W = sum.final_time_s > 0.0 ? energy / sum.final_time_s : 0.0;
  }
  // the time in each mode from the changes (at the law's samples, exact)
  sum.time_in_mode_s.assign(sum.modes.size(), 0.0);
  {
    double t0 = 0.0;
    int m0 = sum.mode_changes.empty() ? mode : sum.mode_changes.front().from;
    for (const ModeChange& c : sum.mode_changes) {
      sum.time_in_mode_s[static_cast<std::size_t>(m0)] += c.t_s - t0;
      t0 = c.t_s, m0 = c.to;
    }
    sum.time_in_mode_s[static_cast<std::size_t>(m0)] += sum.final_time_s - t0;
  }
  sum.final_kinetic_energy_J = kinetic(x);
  sum.rhs_evaluations = plant.rhs_evaluations();
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}
}  // namespace

StateVector state_derivative(const Scenario& scenario, const control::Controller& controller, double t_s,
                             const StateVector& x) {
  std::optional<Scenario> copy;
  const Scenario& sc = with_tle_state(scenario, copy);
  validate(sc);
  std::unique_ptr<control::Controller> ctrl = controller.clone();
  ctrl->reset();
  validate_parts(sc);
  check_rules(sc, ctrl->sample_period_s());
  const double theta0 = sc.field.theta_g0_rad ? *sc.field.theta_g0_rad : sc.epoch.gmst_rad();
  RightHandSide f(sc, *ctrl, theta0, sc.epoch.decimal_year());
  if (!f.continuous()) f.sample(t_s, x);  // the law's command as an ideal flight loop applies it
  StateVector dx{};
  f(x, dx, t_s);
  return dx;
}

void HistoryStatistics::add(const Sample& s) {
  const Eigen::Vector3d& m = s.M_applied_Am2;
  const double m2 = m.squaredNorm();
  s_.peak_moment_Am2 = s_.peak_moment_Am2.cwiseMax(m.cwiseAbs());
  s_.peak_moment_norm_Am2 = std::max(s_.peak_moment_norm_Am2, std::sqrt(m2));
  sq_ += m2;
  if (n_ > 0) {  // trapezoids
    s_.moment_squared_integral += 0.5 * (s.t_s - t_prev_) * (m2 + m2_prev_);
    s_.coil_energy_J += 0.5 * (s.t_s - t_prev_) * (s.coil_power_W + p_prev_);
  }
  s_.peak_coil_power_W = std::max(s_.peak_coil_power_W, s.coil_power_W);
  t_prev_ = s.t_s, m2_prev_ = m2, p_prev_ = s.coil_power_W;
  s_.final_time_s = s.t_s;
  s_.final_error_rad = s.pointing_error_rad;
  s_.final_body_error_rad = s.body_error_rad;
  s_.final_rate_radps = s.w_bo_radps.norm();
  ++n_;
}

void HistoryStatistics::finish(Summary& sum) const {
  if (n_ == 0) throw Error("simulation summary: the run recorded no samples");
  sum.final_time_s = s_.final_time_s;
  sum.final_error_rad = s_.final_error_rad;
  sum.final_body_error_rad = s_.final_body_error_rad;
  sum.final_rate_radps = s_.final_rate_radps;
  sum.peak_moment_Am2 = s_.peak_moment_Am2;
  sum.peak_moment_norm_Am2 = s_.peak_moment_norm_Am2;
  sum.moment_squared_integral = s_.moment_squared_integral;
  sum.rms_moment_norm_Am2 = std::sqrt(sq_ / static_cast<double>(n_));
  sum.coil_energy_J = s_.coil_energy_J;
  sum.peak_coil_power_W = s_.peak_coil_power_W;
  sum.mean_coil_power_W = s_.final_time_s > 0.0 ? s_.coil_energy_J / s_.final_time_s : 0.0;
}

void summarise_history(Result& res) {
  HistoryStatistics stats;
  for (const Sample& s : res.history) stats.add(s);
  stats.finish(res.summary);
}

}  // namespace magadcs::sim
