// The attitude sensors of the plant (docs/determination.md): the gyro, the coarse Sun sensors and
// the Sun and horizon camera, each reading the truth at a flight-computer cycle and giving what
// the flight software's filter reads (control/attitude_estimator.hpp). The Sun sensors and camera
// see the Earth's shadow of the environment's model; in umbra they report nothing. Also what the
// history records of an estimate against the truth (EstimateRecord).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/control/attitude_estimator.hpp"
#include "magadcs/control/gyro.hpp"
#include "magadcs/control/sun_sensors.hpp"
#include "magadcs/control/vector_camera.hpp"
#include "magadcs/env/sun.hpp"
#include "magadcs/sim/parts/sun.hpp"
#include "magadcs/time/epoch.hpp"

namespace magadcs::sim {

// What the estimator adds to a history sample.
struct EstimateRecord {
  Quaternion q_bi_est;
  Eigen::Vector3d attitude_error_rad = Eigen::Vector3d::Zero();  // dtheta = 2 vec(q_true q_est^-1), body axes
  Eigen::Vector3d attitude_3sigma_rad = Eigen::Vector3d::Zero();  // 3 sqrt(diag P)
  Eigen::Vector3d rate_error_radps = Eigen::Vector3d::Zero();     // w_bi true - estimate
  Eigen::Vector3d bias_est_radps = Eigen::Vector3d::Zero();       // the gyro bias estimate (0 gyro-less)
  Eigen::Vector3d bias_error_radps = Eigen::Vector3d::Zero();     // true - estimate (gyro)
  Eigen::Vector3d bias_3sigma_radps = Eigen::Vector3d::Zero();    // 3 sqrt(diag P) of the bias (gyro) or rate
  double nees = 0.0;  // x^T P^-1 x of the six error states (chi-square, 6 dof, where consistent)
  int vectors = 0;    // the vectors of the last update
};

// The truth at a cycle, as the sensors see it.
struct SensedTruth {
  double t_s = 0.0;
  Quaternion q_bi;                                       // true attitude
  Eigen::Vector3d w_bi_radps = Eigen::Vector3d::Zero();  // true rate
  Eigen::Vector3d r_eci_m = Eigen::Vector3d::Zero();
};

class AttitudeSensors {
 public:
  // The sensors present (empty: none), the Sun's track over [epoch, epoch + duration] when a
  // Sun sensor or camera is present (nodes every sun_step_s), the shadow model, the run's seed.
  AttitudeSensors(const std::optional<control::GyroSpec>& gyro,
                  const std::optional<control::SunSensorSpec>& sun_sensors,
                  const std::optional<control::VectorCameraSpec>& camera, const Epoch& epoch,
                  double duration_s, double sun_step_s, parts::Shadow shadow, std::uint64_t seed);
  AttitudeSensors(const AttitudeSensors&) = delete;
  AttitudeSensors& operator=(const AttitudeSensors&) = delete;

  // Each sensor's reading of the truth at its cycle (into the readings' gyro, Sun sensor and
  // camera fields).
  void read(const SensedTruth& truth, control::AttitudeReadings& out);
  // The gyro's true bias at the last reading (zero without a gyro)
  [[nodiscard]] Eigen::Vector3d gyro_bias_radps() const;

 private:
  std::optional<control::Gyro> gyro_;
  std::optional<control::SunSensors> sun_sensors_;
  std::optional<control::VectorCamera> camera_;
  std::optional<env::SunTrack> sun_track_;
  parts::Shadow shadow_;
};

// The estimate after a cycle against the truth then: the errors, 3 sigma and NEES of the
// filter's six error states. gyro_bias: the gyro's true bias (with a gyro).
EstimateRecord estimate_record(const control::AttitudeEstimator& estimator, const Quaternion& q_bi_true,
                               const Eigen::Vector3d& w_bi_true_radps,
                               const Eigen::Vector3d& gyro_bias_radps);

}  // namespace magadcs::sim
