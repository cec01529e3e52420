// The flight computer: the flight software as one unit, with a narrow interface (docs/hardware_loop.md,
// docs/determination.md). Sensor readings and its own models in; the torquers' moment command
// and its telemetry out; state of its own. It holds the law (a sampled Controller: P-D, LQR,
// periodic LQR, B-dot, or the mode manager over them), the attitude filter where there is one
// (attitude_estimator.hpp), the residual dipole's estimator where there is one
// (dipole_estimator.hpp), and the flight software's field model where there is one.
// It cannot see the plant: its headers include nothing of sim/, and all it is given is
// FlightReadings. The simulator alternates the plant and this (sim/simulator.cpp); it is the
// unit that the C export and a user's own flight code stand in for.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/control/attitude_estimator.hpp"
#include "magadcs/control/controller.hpp"
#include "magadcs/control/dipole_estimator.hpp"
#include "magadcs/field/model.hpp"

namespace magadcs::control {

// The flight software's own geomagnetic field model: a spherical-harmonic model (truncated to
// its degree), frozen at a year if one is set, evaluated at the position the flight software
// knows in the Earth-fixed frame of its own Earth rotation angle theta(t) = theta0 + rate t.
struct FlightFieldModel {
  std::shared_ptr<const field::FieldModel> model;
  field::EvalOptions options;
  std::optional<double> frozen_year;  // the decimal year its coefficients are evaluated at
  double epoch_year = 2000.0;         // the decimal year at t = 0
  double theta0_rad = 0.0;
  double earth_rate_radps = 7.2921158553e-5;
  // The field at r [m, ECI] at t [s from the epoch] [T, ECI].
  [[nodiscard]] Eigen::Vector3d eci_T(double t_s, const Eigen::Vector3d& r_eci_m) const;
};

// One cycle's readings.
struct FlightReadings {
  // the time, the orbit (a GPS receiver's), the magnetometer's reading, and the attitude
  // sensors' readings for the filter; B_ref_eci_T is the reference field of a flight software
  // without a model of its own (a perfect model's: the field at r)
  AttitudeReadings sensors;
  Eigen::Vector3d dBdt_body_Tps = Eigen::Vector3d::Zero();  // the field's rate, for a law that reads it
  // Without an attitude filter, the attitude and rates as an ideal attitude determination gives
  // them (with a filter these are not read)
  struct Attitude {
    Quaternion q_bo, q_bi;
    Eigen::Vector3d w_bo_radps = Eigen::Vector3d::Zero();
    Eigen::Vector3d w_bi_radps = Eigen::Vector3d::Zero();
  };
  std::optional<Attitude> attitude;
};

class FlightComputer {
 public:
  FlightComputer(std::unique_ptr<Controller> law, std::optional<FlightFieldModel> field,
                 std::optional<AttitudeEstimator> estimator, std::optional<DipoleEstimator> dipole = std::nullopt);

  // One cycle: the law's moment command [A m^2, body axes], before the moment limits; with a
  // dipole estimator that compensates, the estimate's cancellation added.
  Eigen::Vector3d cycle(const FlightReadings& in);
  // The moment the torquers were set to from this cycle on (after the limits and the drive's
  // quantisation): the gyro-less filter's model torque.
  void applied(const Eigen::Vector3d& m_Am2);

  [[nodiscard]] Controller& law() { return *law_; }
  [[nodiscard]] const Controller& law() const { return *law_; }
  [[nodiscard]] const AttitudeEstimator* estimator() const { return estimator_ ? &*estimator_ : nullptr; }
  [[nodiscard]] const DipoleEstimator* dipole_estimator() const { return dipole_ ? &*dipole_ : nullptr; }

 private:
  std::unique_ptr<Controller> law_;
  std::optional<FlightFieldModel> field_;
  std::optional<AttitudeEstimator> estimator_;
  std::optional<DipoleEstimator> dipole_;
};

}  // namespace magadcs::control
