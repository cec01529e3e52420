// The flight software's attitude determination in the loop (docs/determination.md): the
// sensors of sim::Hardware read the truth, a multiplicative EKF (determination/mekf.hpp) turns
// their readings into an estimate of the attitude and rate, and the law acts on that estimate.
//
// One cycle at each flight-computer sample t_k (the period T of the sampled law):
//  1. the gyro is read (the true w_bi); without a gyro the flight software integrates Euler's
//     equations (eq. 3.34) over the last period for the rate from its own model: inertia,
//     gravity gradient (eq. 3.43) at the estimated attitude and the moment it applied times the
//     field it read (eq. 3.45), held over the period;
//  2. the filter propagates from t_(k-1) to t_k with the rate at t_(k-1) and its change over
//     the period by Euler's equations with the model's torque (second order in T, where holding
//     the reading would be first order; the gyro's noise enters once a period, as the filter's
//     white-noise model has it), with the two-sample coning term;
//  3. it updates with each vector measured at t_k: the magnetometer's field direction against
//     the reference field (the flight software's model, sim::Hardware::flight_field, where it
//     has one, else the true field: a perfect model), the coarse Sun sensors' direction (least
//     squares, control/sun_sensors.hpp) and the camera's Sun and nadir directions
//     (control/vector_camera.hpp) against the Sun's ephemeris and the known position; the Sun
//     sensors and camera see the Earth's shadow of the environment's model (environment.eclipses:
//     none without an environment section), and in umbra they report nothing and the filter
//     coasts on its propagation;
//  4. the law's measurement is formed from the estimate: q_bo = q_bi q_oi^-1 with the orbit
//     known (a GPS receiver's), w_bi the rate estimate, w_bo = w_bi - R_bo w_oi (eq. 3.29), the
//     field the magnetometer read, and the model's field in body axes by the estimated attitude.
// Gyro-less, the filter's bias states carry the error of the model's rate (a random walk of
// the density rate_walk_radps_rts): after each update that error is moved into the model's
// rate (w <- w - b, b <- 0), so the filter estimates attitude and rate from vectors alone.
// A vector's sigma for the filter is the sensor's own (the magnetometer's noise and LSB over
// |B|, the Sun sensors' least-squares sigma, the camera's) unless set, combined with the
// reference's error, and at least kMinVectorSigma_rad.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>

#include "magadcs/attitude/dynamics.hpp"
#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/control/controller.hpp"
#include "magadcs/control/gyro.hpp"
#include "magadcs/control/sun_sensors.hpp"
#include "magadcs/control/vector_camera.hpp"
#include "magadcs/determination/mekf.hpp"
#include "magadcs/env/sun.hpp"
#include "magadcs/sim/estimator_spec.hpp"
#include "magadcs/sim/parts/sun.hpp"
#include "magadcs/time/epoch.hpp"

namespace magadcs::sim {

// The smallest sigma the filter gives a vector [rad]: an ideal sensor's reading is exact, and
// the filter's gain stays finite.
inline constexpr double kMinVectorSigma_rad = 1e-7;
// The smallest angle random walk the filter assumes [rad/s^(1/2)]: the propagation's own error
// (a rate linear over each period) for an ideal gyro or rate model, so that the filter never
// trusts its propagation more than the vectors and keeps following them.
inline constexpr double kMinAngleRandomWalk_rad_rts = 1e-7;

// What the estimator adds to a history sample.
struct EstimateRecord {
  Quaternion q_bi_est;
  Eigen::Vector3d attitude_error_rad = Eigen::Vector3d::Zero();  // dtheta = 2 vec(q_true q_est^-1), body axes
  Eigen::Vector3d attitude_3sigma_rad = Eigen::Vector3d::Zero();  // 3 sqrt(diag P)
  Eigen::Vector3d rate_error_radps = Eigen::Vector3d::Zero();     // w_bi true - estimate
  Eigen::Vector3d bias_est_radps = Eigen::Vector3d::Zero();       // the gyro bias estimate (0 gyro-less)
  Eigen::Vector3d bias_error_radps = Eigen::Vector3d::Zero();     // true - estimate (gyro)
  Eigen::Vector3d bias_3sigma_radps = Eigen::Vector3d::Zero();    // 3 sqrt(diag P) of the bias (gyro) or rate
  double nees = 0.0;   // x^T P^-1 x of the six error states (chi-square, 6 dof, where consistent)
  int vectors = 0;     // the vectors of the last update
};

// The cycle's inputs: the truth at t_k (the simulator's state) and what the flight loop knows.
struct EstimatorInputs {
  double t_s = 0.0;
  Quaternion q_bi;                  // true attitude
  Eigen::Vector3d w_bi_radps;       // true rate
  Eigen::Vector3d r_eci_m, v_eci_mps;
  Eigen::Vector3d B_body_read_T;    // the magnetometer's reading
  Eigen::Vector3d B_ref_eci_T;      // the flight software's reference field at r
  std::optional<Eigen::Vector3d> B_model_eci_T;  // the flight model's field (for the law), if any
  double mu_m3ps2 = 3.986004418e14;
};

class FlightEstimator {
 public:
  // gyro, sun_sensors, camera: the sensors present (empty: none). magnetometer_sigma_T: the
  // magnetometer's white noise per axis and LSB combined [T] (0 for an ideal one). The Sun's
  // track is built over [epoch, epoch + duration] when a Sun sensor or camera is present.
  // shadow: the environment's model.
  FlightEstimator(const EstimatorSpec& spec, const std::optional<control::GyroSpec>& gyro,
                  const std::optional<control::SunSensorSpec>& sun_sensors,
                  const std::optional<control::VectorCameraSpec>& camera, double magnetometer_sigma_T,
                  const Inertia& inertia, const Epoch& epoch, double duration_s, parts::Shadow shadow, std::uint64_t seed);
  FlightEstimator(const FlightEstimator&) = delete;
  FlightEstimator& operator=(const FlightEstimator&) = delete;

  // One cycle (above) at in.t_s (after the last): the law's measurement from the estimate.
  control::Measurement cycle(const EstimatorInputs& in);
  // The moment the torquers apply from this cycle on (the law's command after the limits): the
  // gyro-less model's torque over the next period.
  void applied(const Eigen::Vector3d& m_Am2) { m_last_ = m_Am2; }
  // The estimate against the truth at the last cycle (formed when asked: the history's samples
  // are fewer than the cycles).
  [[nodiscard]] const EstimateRecord& record() const;
  [[nodiscard]] bool gyro_less() const { return !gyro_; }

 private:
  EstimatorSpec spec_;
  std::optional<control::Gyro> gyro_;
  std::optional<control::SunSensors> sun_sensors_;
  std::optional<control::VectorCamera> camera_;
  double mag_sigma_T_;
  Inertia inertia_;
  std::optional<env::SunTrack> sun_track_;
  parts::Shadow shadow_;
  std::optional<determination::Mekf> filter_;
  double t_last_ = 0.0;
  Eigen::Vector3d w_last_ = Eigen::Vector3d::Zero();  // the gyro's or the model's rate at t_(k-1)
  Eigen::Vector3d m_last_ = Eigen::Vector3d::Zero();  // the moment applied from t_(k-1)
  Eigen::Vector3d B_last_ = Eigen::Vector3d::Zero();  // the field read at t_(k-1)
  Eigen::Vector3d r_last_ = Eigen::Vector3d::Zero();  // the position at t_(k-1)
  // the last cycle's truth, for record()
  Quaternion q_true_;
  Eigen::Vector3d w_true_ = Eigen::Vector3d::Zero(), w_est_ = Eigen::Vector3d::Zero(), b_true_ = Eigen::Vector3d::Zero();
  int vectors_ = 0;
  mutable bool rec_valid_ = false;
  mutable EstimateRecord rec_;
};

}  // namespace magadcs::sim
