// The nonlinear simulator (thesis eq. 5.1-5.5, sec. 6.1).
//
// State: the inertial attitude q_bi (thesis quaternion), the body rate w_bi (body axes), and
// the orbit r, v (ECI), integrated together (OrbitPropagation::numerical), or the orbit in
// closed form (OrbitPropagation::kepler: two-body motion, sec. 3.1.1, exact at every stage
// time). The orbital frame comes from r, v at each evaluation (sec. 3.2.1), so
// q_bo = q_bi * q_oi^-1 and w_bo = w_bi - R_bi w_oi (eq. 3.29) hold on any orbit. Torques: gravity gradient with the true mu/r^3 (eq. 3.43), magnetic M x B
// (eq. 3.45) from the commanded moment after actuator limits plus the residual dipole.
// Integrators (Boost.Odeint): fixed-step RK4, adaptive Dormand-Prince 5(4) or
// Runge-Kutta-Fehlberg 7(8); the quaternion is renormalised after every step; output at a
// requested rate independent of the steps (steps end on output and sample times); an optional
// settling event stops the run.
// A run is a pure function of its inputs (no global state), so runs can go in parallel.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "magadcs/attitude/equilibrium.hpp"
#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/control/controller.hpp"
#include "magadcs/control/flight_computer.hpp"
#include "magadcs/orbit/tle.hpp"
#include "magadcs/sim/attitude_sensors.hpp"
#include "magadcs/sim/scenario.hpp"

namespace magadcs::sim {

struct Sample {
  double t_s = 0.0;
  Quaternion q_bo;
  Quaternion q_bi;
  Eigen::Vector3d euler123_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_bo_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_bi_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d B_body_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d B_orbit_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d M_cmd_Am2 = Eigen::Vector3d::Zero();      // commanded (before limits)
  Eigen::Vector3d M_applied_Am2 = Eigen::Vector3d::Zero();  // after limits, without the residual dipole
  Eigen::Vector3d torque_gg_Nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_mag_Nm = Eigen::Vector3d::Zero();       // of the applied moment and the residual dipole
  Eigen::Vector3d torque_residual_Nm = Eigen::Vector3d::Zero();  // the residual dipole's share of torque_mag_Nm
  Eigen::Vector3d torque_drag_Nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_srp_Nm = Eigen::Vector3d::Zero();
  double density_kgpm3 = 0.0;  // the atmosphere at the spacecraft (0 without drag)
  double sun_fraction = 1.0;   // of the Sun's disc seen: 1 in sunlight, 0 in umbra (1 without a shadow model)
  double pointing_error_rad = 0.0;  // rotation angle from the equilibrium (equilibrium(sc)) to q_bo
  double body_error_rad = 0.0;      // rotation angle of q_bo: the body axes from the orbital axes
  // the flight loop: the law's mode (an index into Summary::modes), the field it read at its
  // last sample (the magnetometer's reading; B_body_T for a continuous law), the torquers'
  // signed duty of the present control period (target / moment limit; 0 without limits) and
  // their power over the period (the on-window's power times its share of the period; 0
  // without coil resistances). With a sampled law M_applied_Am2 and torque_mag_Nm are those of
  // the period's target: the coils carry it in their on-window (docs/hardware_loop.md).
  int mode = 0;
  Eigen::Vector3d B_measured_body_T = Eigen::Vector3d::Zero();
  // that reading minus the true field at its instant (the sensor's error; B_measured_body_T -
  // B_body_T mixes it with the body's turn since the reading)
  Eigen::Vector3d B_measurement_error_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d duty = Eigen::Vector3d::Zero();
  double coil_power_W = 0.0;
  // the estimator's at its last cycle (Hardware::estimator; zeros before its first), else empty
  std::optional<EstimateRecord> estimate;
};

struct ModeChange {
  double t_s = 0.0;
  int from = 0, to = 0;  // indices into Summary::modes
};

struct Summary {
  double final_error_rad = 0.0;       // from the equilibrium (Sample::pointing_error_rad)
  double final_body_error_rad = 0.0;  // of the body axes from the orbital axes (Sample::body_error_rad)
  double final_rate_radps = 0.0;
  std::optional<double> settling_time_s;
  Eigen::Vector3d peak_moment_Am2 = Eigen::Vector3d::Zero();  // per axis, applied
  double peak_moment_norm_Am2 = 0.0;
  // over the output samples for a continuous law; for a sampled one exact from the coils' moment
  // (its zero-order hold, blanking, duty and L/R: the torquers' closed form over each interval)
  double rms_moment_norm_Am2 = 0.0;
  double moment_squared_integral = 0.0;  // int |M|^2 dt [A^2 m^4 s]
  double initial_kinetic_energy_J = 0.0;
  double final_kinetic_energy_J = 0.0;
  double final_time_s = 0.0;
  bool stopped_by_event = false;
  long steps = 0;
  long rhs_evaluations = 0;
  double wall_time_s = 0.0;
  // the law's modes (one for a law without a mode manager), its changes in time order, the time
  // spent in each, and the first change out of a mode manager's detumble (detumbled)
  std::vector<std::string> modes;
  std::vector<ModeChange> mode_changes;
  std::vector<double> time_in_mode_s;
  std::optional<double> detumble_time_s;
  // the flight software's estimate of the residual dipole at the end (hardware.dipole_estimator;
  // empty without one, or before it is observable) [A m^2, body axes]
  std::optional<Eigen::Vector3d> residual_dipole_estimate_Am2;
  // the coils' energy over the run (exact for a sampled law: the drive's closed form over each
  // interval; trapezoidal over the output samples for a continuous one), its mean power, and
  // the peak power [J, W]
  double coil_energy_J = 0.0;
  double mean_coil_power_W = 0.0;
  double peak_coil_power_W = 0.0;
};

struct Result {
  std::vector<Sample> history;  // empty where the samples went to a SampleSink
  Summary summary;
};

// Where a run's samples go as they are recorded, for a run too long to hold its history in
// memory (io::ResultsWriter streams them to history.csv). add() may throw; the run stops then.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void add(const Sample& s) = 0;
};

// The summary's figures that follow from the history alone (final time, error and rate; peak,
// RMS and integrated square of the applied moment; the coils' energy by trapezoids, their mean
// and peak power), gathered one sample at a time.
class HistoryStatistics {
 public:
  void add(const Sample& s);
  [[nodiscard]] long samples() const { return n_; }
  // Sets those figures of sum. Error when no sample was added.
  void finish(Summary& sum) const;

 private:
  long n_ = 0;
  double t_prev_ = 0.0, m2_prev_ = 0.0, sq_ = 0.0, p_prev_ = 0.0;
  Summary s_;
};

// The equilibrium the scenario's controller holds and its runs are judged against: the
// commanded one (q_bo_target, on the circular orbit of orbit0's mean motion) or the
// orbit-pointing one nearest the body axes. Throws Error for a target that is no equilibrium.
Equilibrium equilibrium(const Scenario& sc);

// The pointing errors of a sample at attitude q_bo: from the equilibrium, and of the body axes.
void set_pointing_errors(Sample& s, const Equilibrium& eq);

// Puts sc on the orbit of tle: OrbitPropagation::sgp4, and orbit0 its SGP4 state at sc.epoch in
// ECI. Throws Error when SGP4 cannot propagate the set to the epoch (decayed, e out of range).
void set_tle_orbit(Scenario& sc, const orbit::Tle& tle);

// Validates the scenario (throws Error naming the field) and runs it with the controller
// (cloned, so the caller's stays untouched). With a sink, each sample goes to it as it is
// recorded and Result::history stays empty: the run's memory does not grow with its length.
Result simulate(const Scenario& sc, const control::Controller& controller, SampleSink* sink = nullptr);

// What the flight computer of a sampled law (control/flight_computer.hpp) is given and commands
// at each cycle: a run's flight data, and the check that its commands follow from its readings
// alone (tests/sim/test_flight_computer.cpp). cycle() may throw; the run stops then.
class FlightObserver {
 public:
  virtual ~FlightObserver() = default;
  // in: the readings; command: the law's; applied: what the torquers were set to (after the
  // limits and the drive), which the flight computer is told (FlightComputer::applied)
  virtual void cycle(const control::FlightReadings& in, const Eigen::Vector3d& command_Am2,
                     const Eigen::Vector3d& applied_Am2) = 0;
};
// The flight computer simulate() builds for a sampled law on sc: the law (cloned and reset), the
// attitude filter of sc.hardware.estimator and the flight field model of
// sc.hardware.flight_field. Error for a continuous law.
control::FlightComputer make_flight_computer(const Scenario& sc, const control::Controller& law);

// simulate() with an observer of the flight computer's cycles (none for a continuous law).
Result simulate(const Scenario& sc, const control::Controller& controller, SampleSink* sink,
                FlightObserver* observer);

// The state the integrators advance: q_bi (4), w_bi (3, rad/s, body axes), r (3, m, ECI),
// v (3, m/s, ECI).
using StateVector = std::array<double, 13>;

// The state's rates at (t, x) as the integrators see them: the right-hand side of every run
// of sc with controller (continuous laws; a sampled law's command is its sample at (t, x)).
// With the orbit in closed form its r, v come from the closed form at t and their rates are 0.
// Validates sc as simulate() does.
StateVector state_derivative(const Scenario& sc, const control::Controller& controller, double t_s,
                             const StateVector& x);

// HistoryStatistics over r.history into r.summary, for any run that records Samples (the
// nonlinear simulator, the linear simulations of control/design.hpp). Needs a non-empty history.
void summarise_history(Result& r);

}  // namespace magadcs::sim
