// A scenario as plain configuration: the spacecraft, its orbit, the field, the environment, the
// flight hardware, the initial state, the integrator and the run (docs/scenario.md gives every
// key of the file that fills it). Values only: nothing here designs, simulates or reads a file.
// sim::simulate flies it (simulator.hpp); io::parse_scenario_config reads it from YAML.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "magadcs/attitude/dynamics.hpp"
#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/control/actuation.hpp"
#include "magadcs/control/dipole_estimator.hpp"
#include "magadcs/control/gyro.hpp"
#include "magadcs/control/magnetometer.hpp"
#include "magadcs/control/sun_sensors.hpp"
#include "magadcs/control/torquer_drive.hpp"
#include "magadcs/control/vector_camera.hpp"
#include "magadcs/env/atmosphere.hpp"
#include "magadcs/env/surface.hpp"
#include "magadcs/field/dipole.hpp"
#include "magadcs/field/model.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/orbit/tle.hpp"
#include "magadcs/control/attitude_estimator.hpp"
#include "magadcs/time/epoch.hpp"

namespace magadcs::sim {

struct Spacecraft {
  Inertia inertia = Inertia::diagonal(1.0, 1.0, 1.0);
  Eigen::Vector3d residual_dipole_Am2 = Eigen::Vector3d::Zero();
  control::MomentLimits limits;
  // The outer surface as flat plates (body axes, centres of pressure from the mass centre), for
  // drag and solar radiation pressure (env/surface.hpp); empty: neither acts.
  std::vector<env::Plate> plates;
};

// The space environment's torques beyond the thesis's (docs/environment.md): drag on the plates
// from an atmosphere co-rotating with the Earth, and solar radiation pressure with the Earth's
// shadow. Each is off unless asked for.
enum class AtmosphereModel { none, exponential, harris_priester };
enum class ShadowModel { none, cylindrical, conical };
struct Environment {
  AtmosphereModel atmosphere = AtmosphereModel::none;  // drag acts when a model is chosen
  // Harris-Priester: empty for Montenbruck & Gill's Table 3.8 (mean activity), else the fits
  // for this mean 10.7 cm solar flux [sfu, 65..275]
  std::optional<double> f107_sfu;
  double hp_cos_exponent = 2.0;  // the bulge's cosine exponent n: 2 low inclination .. 6 polar
  env::AboveTop above_top = env::AboveTop::error;  // above the model's top (1000 km)
  bool srp = false;                                // solar radiation pressure
  ShadowModel shadow = ShadowModel::none;          // eclipses (for SRP and the history)
  double sun_step_s = 3600.0;                      // nodes of the Sun's interpolated track
};

// The geomagnetic field along the orbit: a spherical-harmonic model (any degree) or a dipole.
struct FieldSource {
  std::shared_ptr<const field::FieldModel> model;  // used when dipole is empty
  field::EvalOptions options;
  std::optional<field::DipoleField> dipole;  // tilted or axial dipole, fixed in ECEF
  // A field fixed in inertial space [T, ECI], used when set (before dipole and model): a
  // Helmholtz cage's field on an air bearing, and the field of B-dot's analytic decay.
  std::optional<Eigen::Vector3d> uniform_eci_T;
  // Earth rotation angle theta_g(t) = theta_g0 + rate t (eq. 3.19); theta_g0 from the epoch
  // (ERFA GMST) unless set.
  std::optional<double> theta_g0_rad;
  double earth_rate_radps = 7.2921158553e-5;  // rate of GMST
};

// The flight hardware between the law and the body (docs/hardware_loop.md). An empty part is
// ideal: the law reads the true field, and its command (within the moment limits) is applied at
// once and held to the next sample. A part that is not ideal needs a sampled law (the flight
// computer's period is the controller's sample period).
struct Hardware {
  std::optional<control::MagnetometerSpec> magnetometer;
  std::optional<control::TorquerSpec> torquers;
  // The flight software's own field model, apart from the truth (sc.field): a spherical-harmonic
  // model truncated to its degree, and frozen at an epoch (an old epoch's coefficients) if one is
  // set. The pointing laws map their moment with it, in body axes by the attitude they are given
  // (control::Measurement::B_model_body_T); B-dot reads the magnetometer. Empty: none.
  struct FlightField {
    std::shared_ptr<const field::FieldModel> model;
    field::EvalOptions options;
    std::optional<double> frozen_year;  // the decimal year its coefficients are evaluated at
  };
  std::optional<FlightField> flight_field;
  // Attitude determination in the loop (control/attitude_estimator.hpp, docs/determination.md): with an
  // estimator the law acts on the filter's estimate from these sensors and the magnetometer;
  // without one it is given the true attitude and rate, and the sensors are not read.
  std::optional<control::GyroSpec> gyro;
  std::optional<control::SunSensorSpec> sun_sensors;
  std::optional<control::VectorCameraSpec> camera;
  std::optional<control::EstimatorSpec> estimator;
  // The flight software's estimate of the residual dipole, cancelled by the laws
  // (control/dipole_estimator.hpp). Empty: none.
  std::optional<control::DipoleEstimatorSpec> dipole_estimator;
};

enum class Integrator { rk4, dopri5, rkf78 };
struct IntegratorOptions {
  Integrator method = Integrator::dopri5;
  double step_s = 1.0;       // RK4 step; initial step of the adaptive methods
  double rtol = 1e-10;       // adaptive methods
  double atol = 1e-12;       // adaptive methods (on every state component in SI)
  double max_step_s = 60.0;  // adaptive methods
};

// How the orbit is followed: integrated with the attitude by the scenario's integrator (point
// mass, optionally J2), or in closed form from its elements (two-body motion, Kepler's equation
// solved at each stage time: exact, a quarter less time with RK4, J2 excluded).
// sgp4: the orbit of a two-line element set (Scenario::tle) by SGP4/SDP4, in closed form of time
// (orbit/sgp4.hpp; sim/parts/orbit.hpp: TleOrbit), J2 and the theory's other terms included.
enum class OrbitPropagation { numerical, kepler, sgp4 };

enum class RateFrame { body_orbit, body_inertial };  // how the initial rate is given (errata item 7)

struct Settling {
  double angle_rad = 0.0;  // pointing error threshold; 0 disables the event
  double rate_radps = std::numeric_limits<double>::infinity();  // |w_bo| threshold
  double hold_s = 0.0;                                          // both must hold this long
  bool stop = false;                                            // end the run when settled
};

struct Scenario {
  std::string name = "scenario";
  Epoch epoch;
  Spacecraft spacecraft;
  orbit::State orbit0;  // at the epoch
  bool j2 = false;
  OrbitPropagation orbit_propagation = OrbitPropagation::numerical;
  // OrbitPropagation::sgp4: the element set (orbit0 is then its state at the epoch, in ECI) and
  // the spacing of the SGP4 nodes the orbit is interpolated between [s].
  std::optional<orbit::Tle> tle;
  double tle_node_step_s = 30.0;
  double mu = orbit::kMuEarth_m3ps2;
  bool gravity_gradient = true;  // the gravity-gradient torque (off for torque-free checks)
  FieldSource field;
  Environment environment;
  Hardware hardware;
  // The run's seed: every random number of a run (the sensors' noise) comes from it alone, so a
  // run is a pure function of (scenario, seed).
  std::uint64_t seed = 0;
  Quaternion q_bo0;
  // The attitude the controller holds (body relative to orbital frame): empty for the
  // orbit-pointing equilibrium nearest the body axes (the principal axes on the orbital axes;
  // the identity for a diagonal inertia, eq. 5.6-5.7); else a commanded attitude, which must be
  // one of the principal equilibria to 1e-3 rad (attitude/equilibrium.hpp).
  std::optional<Quaternion> q_bo_target;
  Eigen::Vector3d w0_radps = Eigen::Vector3d::Zero();
  RateFrame w0_frame = RateFrame::body_orbit;
  IntegratorOptions integrator;
  double duration_s = 5400.0;
  double output_step_s = 10.0;
  Settling settling;
};

// The most work a scenario may ask for; simulate() refuses more before it starts, saying how
// much was asked (the scenario file's reader refuses it too, with the file and line):
// - integrator steps: duration / step_s with RK4, duration / max_step_s with the adaptive
//   methods, and duration / sample_period_s for a sampled controller (each sample ends a step):
//   at most 1e9 (some minutes of CPU at the speed of docs/PERFORMANCE.md);
// - history samples: duration / output_step_s, at most 1e7 (a Sample is about 300 bytes:
//   3 GB of memory and a history.csv of some GB at the limit).
inline constexpr double kMaxIntegratorSteps = 1e9;
inline constexpr double kMaxHistorySamples = 1e7;
// An RK4 step must resolve the orbit: at most the orbital period / 50 (at T/10 the integrated
// orbit falls into the Earth within a few orbits, and the field model is then blamed).
inline constexpr double kMinRk4StepsPerOrbit = 50.0;

}  // namespace magadcs::sim
