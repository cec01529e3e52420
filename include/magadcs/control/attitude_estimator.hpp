// The flight software's attitude determination (docs/determination.md): a multiplicative EKF
// (determination/mekf.hpp) that turns the sensors' readings into an estimate of the attitude
// and rate, on which the law acts. It reads readings only (AttitudeReadings): the sensors that
// make them are the plant's (sim/attitude_sensors.hpp).
//
// One cycle at each flight-computer sample t_k (the period T of the sampled law):
//  1. the rate at t_k: the gyro's reading; without a gyro the flight software integrates
//     Euler's equations (eq. 3.34) over the last period for the rate from its own model:
//     inertia, gravity gradient (eq. 3.43) at the estimated attitude and the moment it applied
//     times the field it read (eq. 3.45), held over the period;
//  2. the filter propagates from t_(k-1) to t_k with the rate at t_(k-1) and its change over
//     the period by Euler's equations with the model's torque (second order in T, where holding
//     the reading would be first order; the gyro's noise enters once a period, as the filter's
//     white-noise model has it), with the two-sample coning term;
//  3. it updates with each vector measured at t_k: the magnetometer's field direction against
//     the reference field (the flight software's model where it has one, else the reference
//     the readings carry), the coarse Sun sensors' direction (least squares from their
//     currents, control/sun_sensors.hpp) and the camera's Sun and nadir directions
//     (control/vector_camera.hpp) against the flight software's Sun ephemeris and the known
//     position; a sensor that sees nothing (in umbra) gives nothing, and the filter coasts;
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
#include <optional>
#include <vector>

#include "magadcs/attitude/dynamics.hpp"
#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/control/controller.hpp"
#include "magadcs/control/sun_sensors.hpp"
#include "magadcs/control/vector_camera.hpp"
#include "magadcs/determination/mekf.hpp"
#include "magadcs/env/sun.hpp"
#include "magadcs/time/epoch.hpp"

namespace magadcs::control {

// The smallest sigma the filter gives a vector [rad]: an ideal sensor's reading is exact, and
// the filter's gain stays finite.
inline constexpr double kMinVectorSigma_rad = 1e-7;
// The smallest angle random walk the filter assumes [rad/s^(1/2)]: the propagation's own error
// (a rate linear over each period) for an ideal gyro or rate model, so that the filter never
// trusts its propagation more than the vectors and keeps following them.
inline constexpr double kMinAngleRandomWalk_rad_rts = 1e-7;

// The filter's configuration (scenario key hardware.estimator).
struct EstimatorSpec {
  // The first estimate: the true q_bi at t = 0 turned by this rotation vector [rad, body axes]
  // (q_est = dq(e) q_true), and its covariance's attitude block sigma per axis. (The turning is
  // the simulation's: the flight software is handed its first estimate, AttitudeReadings::first.)
  Eigen::Vector3d initial_error_rad = Eigen::Vector3d::Zero();
  double attitude_sigma0_rad = 0.1;
  // With a gyro: the first bias estimate and its sigma [rad/s]. Gyro-less: the first rate
  // estimate's error (the true w_bi plus this) and its sigma.
  Eigen::Vector3d initial_rate_error_radps = Eigen::Vector3d::Zero();
  double rate_sigma0_radps = 1e-4;
  // Vector sigmas the filter uses [rad], 0: the sensor's own.
  double magnetometer_sigma_rad = 0.0;
  double sun_sensor_sigma_rad = 0.0;
  double camera_sigma_rad = 0.0;
  // The reference field's error as an angle [rad]: the flight model against the truth.
  double field_reference_sigma_rad = 0.0;
  // The filter's gyro noise model [rad/s^(1/2), rad/s^(3/2)]: the gyro's own unless set.
  std::optional<double> gyro_angle_random_walk_rad_rts, gyro_rate_random_walk_rad_s_rts;
  // Gyro-less: the random walk of the model's rate error [rad/s^(3/2)] (unmodelled torque over
  // the inertia), and the white noise on the propagated rate [rad/s^(1/2)].
  double rate_walk_radps_rts = 1e-6;
  double rate_noise_rad_rts = 1e-6;
};

// Throws Error "hardware.estimator.KEY: ..." for a non-positive or non-finite sigma0, negative
// or non-finite sigmas and walks, an initial error above pi.
void validate(const EstimatorSpec& spec);

// What the flight software knows of its sensors and itself.
struct EstimatorModel {
  bool gyro = false;                         // a gyro is read (else the gyro-less filter)
  double magnetometer_sigma_T = 0.0;         // the magnetometer's white noise and LSB per axis (0: ideal)
  std::optional<SunSensorSpec> sun_sensors;  // their normals, for the least-squares direction
  std::optional<VectorCameraSpec> camera;    // its sigmas
  Inertia inertia = Inertia::diagonal(1.0, 1.0, 1.0);
  double mu_m3ps2 = 3.986004418e14;
  // The Sun ephemeris over [epoch, epoch + duration] (with a Sun sensor or camera)
  Epoch epoch;
  double duration_s = 0.0;
};

// A cycle's readings.
struct AttitudeReadings {
  double t_s = 0.0;
  Eigen::Vector3d r_eci_m = Eigen::Vector3d::Zero();  // the orbit known (a GPS receiver's)
  Eigen::Vector3d v_eci_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d B_body_T = Eigen::Vector3d::Zero();      // the magnetometer's reading
  Eigen::Vector3d B_ref_eci_T = Eigen::Vector3d::Zero();   // the reference field at r_eci_m
  std::optional<Eigen::Vector3d> gyro_w_bi_radps;          // the gyro's reading
  std::optional<std::vector<double>> sun_sensor_currents;  // the Sun sensors' (one per detector)
  std::optional<CameraReading> camera;                     // the camera's
  // The first estimate, handed over at the first cycle: q_bi and (gyro-less) w_bi
  struct First {
    Quaternion q_bi;
    Eigen::Vector3d w_bi_radps = Eigen::Vector3d::Zero();
  };
  std::optional<First> first;
};

class AttitudeEstimator {
 public:
  AttitudeEstimator(const EstimatorSpec& spec, const EstimatorModel& model);

  // One cycle (above) at in.t_s (after the last): the law's measurement from the estimate.
  // B_model_eci_T: the flight software's own field model at r_eci_m, where it has one; it is
  // then the reference of the magnetometer's update (in place of in.B_ref_eci_T) and the law's
  // mapping field (Measurement::B_model_body_T).
  Measurement cycle(const AttitudeReadings& in, const std::optional<Eigen::Vector3d>& B_model_eci_T = std::nullopt);
  // The moment the torquers apply from this cycle on: the gyro-less model's torque over the
  // next period.
  void applied(const Eigen::Vector3d& m_Am2) { m_last_ = m_Am2; }

  [[nodiscard]] bool started() const { return filter_.has_value(); }
  [[nodiscard]] bool gyro_less() const { return !model_.gyro; }
  // The filter's state after the last cycle (started() only)
  [[nodiscard]] const determination::Mekf& filter() const { return *filter_; }
  [[nodiscard]] const Eigen::Vector3d& rate_estimate_radps() const { return w_est_; }
  [[nodiscard]] int vectors() const { return vectors_; }  // of the last update

 private:
  EstimatorSpec spec_;
  EstimatorModel model_;
  std::optional<SunSensors> sun_sensors_;
  std::optional<env::SunTrack> sun_track_;
  std::optional<determination::Mekf> filter_;
  double t_last_ = 0.0;
  Eigen::Vector3d w_last_ = Eigen::Vector3d::Zero();  // the gyro's or the model's rate at t_(k-1)
  Eigen::Vector3d B_last_ = Eigen::Vector3d::Zero();  // the field read at t_(k-1)
  Eigen::Vector3d r_last_ = Eigen::Vector3d::Zero();  // the position at t_(k-1)
  Eigen::Vector3d m_last_ = Eigen::Vector3d::Zero();  // the moment applied from t_(k-1)
  Eigen::Vector3d w_est_ = Eigen::Vector3d::Zero();
  int vectors_ = 0;
};

}  // namespace magadcs::control
