#include "magadcs/control/attitude_estimator.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>

#include "magadcs/error.hpp"
#include "magadcs/orbit/orbital_frame.hpp"

namespace magadcs::control {
namespace {

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw Error("hardware.estimator." + key + ": " + what);
}
void non_negative(double v, const std::string& key) {
  require(std::isfinite(v) && v >= 0.0, key, "must be a finite number >= 0, not " + format_number(v, 6));
}

// The rate of the flight software's model after dt: Euler's equations (eq. 3.34) with the torque
// g held, one classic Runge-Kutta step.
Eigen::Vector3d model_rate(const Inertia& I, const Eigen::Vector3d& w0, const Eigen::Vector3d& g, double dt) {
  const Eigen::Vector3d k1 = angular_acceleration(I, w0, g);
  const Eigen::Vector3d k2 = angular_acceleration(I, w0 + 0.5 * dt * k1, g);
  const Eigen::Vector3d k3 = angular_acceleration(I, w0 + 0.5 * dt * k2, g);
  const Eigen::Vector3d k4 = angular_acceleration(I, w0 + dt * k3, g);
  return w0 + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace

void validate(const EstimatorSpec& s) {
  require(s.initial_error_rad.allFinite() && s.initial_error_rad.norm() <= std::numbers::pi,
          "initial_error_deg", "must be a finite rotation of at most 180 deg");
  require(s.initial_rate_error_radps.allFinite(), "initial_rate_error_deg_per_s", "must be finite");
  require(std::isfinite(s.attitude_sigma0_rad) && s.attitude_sigma0_rad > 0.0, "attitude_sigma0_deg",
          "must be > 0: the first estimate's covariance must be positive definite, not " +
              format_number(s.attitude_sigma0_rad, 6) + " rad");
  require(std::isfinite(s.rate_sigma0_radps) && s.rate_sigma0_radps > 0.0, "rate_sigma0_deg_per_s",
          "must be > 0: the first estimate's covariance must be positive definite, not " +
              format_number(s.rate_sigma0_radps, 6) + " rad/s");
  non_negative(s.magnetometer_sigma_rad, "magnetometer_sigma_deg");
  non_negative(s.sun_sensor_sigma_rad, "sun_sensor_sigma_deg");
  non_negative(s.camera_sigma_rad, "camera_sigma_deg");
  non_negative(s.field_reference_sigma_rad, "field_reference_sigma_deg");
  non_negative(s.rate_walk_radps_rts, "rate_walk_deg_per_s_per_rts");
  non_negative(s.rate_noise_rad_rts, "rate_noise_deg_per_rts");
  if (s.gyro_angle_random_walk_rad_rts)
    non_negative(*s.gyro_angle_random_walk_rad_rts, "gyro_angle_random_walk");
  if (s.gyro_rate_random_walk_rad_s_rts)
    non_negative(*s.gyro_rate_random_walk_rad_s_rts, "gyro_rate_random_walk");
}

AttitudeEstimator::AttitudeEstimator(const EstimatorSpec& spec, const EstimatorModel& model)
    : spec_(spec), model_(model) {
  validate(spec_);
  // the least-squares direction from the detectors' currents needs their normals only (the
  // stream of the noise is the plant's)
  if (model_.sun_sensors) sun_sensors_.emplace(*model_.sun_sensors, 0);
  // the flight software's Sun ephemeris: ERFA's, tabulated hourly over the run
  if (model_.sun_sensors || model_.camera) sun_track_.emplace(model_.epoch, model_.duration_s + 60.0, 3600.0);
}

Measurement AttitudeEstimator::cycle(const AttitudeReadings& in, const std::optional<Eigen::Vector3d>& B_model_eci_T) {
  const Eigen::Vector3d r_hat = in.r_eci_m.normalized();
  // the flight software's torque model over the last period, held from t_(k-1): the gravity
  // gradient at the estimated attitude and the position then, and the moment applied from then
  // on times the field read then
  const auto model_torque = [&]() -> Eigen::Vector3d {
    const double r = r_last_.norm();
    return gravity_gradient_torque(model_.inertia, filter_->q_br().matrix() * (-r_last_ / r),
                                   model_.mu_m3ps2 / (r * r * r)) +
           magnetic_torque(m_last_, B_last_);
  };
  if (model_.gyro && !in.gyro_w_bi_radps)
    throw Error("estimator: no gyro reading at t = " + format_number(in.t_s, 10) + " s");
  if (!filter_ && !in.first) throw Error("estimator: the first cycle needs the first estimate");
  // 1. the rate at t_k: the gyro's reading, or the model's over the last period
  Eigen::Vector3d w_now;
  if (model_.gyro) {
    w_now = *in.gyro_w_bi_radps;
  } else if (filter_) {
    w_now = model_rate(model_.inertia, w_last_, model_torque(), in.t_s - t_last_);
  } else {
    w_now = in.first->w_bi_radps;
  }

  // 2. the first estimate, or the propagation from t_(k-1)
  if (!filter_) {
    determination::Matrix6d P0 = determination::Matrix6d::Zero();
    P0.topLeftCorner<3, 3>().diagonal().setConstant(spec_.attitude_sigma0_rad * spec_.attitude_sigma0_rad);
    P0.bottomRightCorner<3, 3>().diagonal().setConstant(spec_.rate_sigma0_radps * spec_.rate_sigma0_radps);
    determination::GyroNoise noise;
    Eigen::Vector3d b0 = Eigen::Vector3d::Zero();
    if (model_.gyro) {
      noise.sigma_v = spec_.gyro_angle_random_walk_rad_rts.value_or(0.0);
      noise.sigma_u = spec_.gyro_rate_random_walk_rad_s_rts.value_or(0.0);
      b0 = spec_.initial_rate_error_radps;  // the first bias estimate
    } else {
      noise.sigma_v = spec_.rate_noise_rad_rts;
      noise.sigma_u = spec_.rate_walk_radps_rts;
    }
    noise.sigma_v = std::max(noise.sigma_v, kMinAngleRandomWalk_rad_rts);
    filter_.emplace(in.first->q_bi, b0, P0, noise);
  } else {
    const double dt = in.t_s - t_last_;
    if (!(dt > 0.0))
      throw Error("estimator: cycle at t = " + format_number(in.t_s, 10) + " s is not after the last");
    // the rotation over the period for a rate linear in it, from w0 at its start to w1 at its
    // end: their mean plus the coning term (dt / 12) w0 x w1, of the bias-corrected rates (the
    // filter subtracts its bias again). With a gyro, w0 is its reading at t_(k-1) and w1 = w0 +
    // dt dw/dt by Euler's equations with the model's torque: the gyro's noise enters once a
    // period, as the filter's white-noise model has it (the trapezoid of two readings would
    // enter each twice at half weight: measured 94.7 % of the NEES in its band against 95.8 %).
    // Gyro-less, both are the model's rates.
    const Eigen::Vector3d& b = filter_->bias_radps();
    const Eigen::Vector3d w0 = w_last_ - b;
    const Eigen::Vector3d w1 =
        model_.gyro ? Eigen::Vector3d(w0 + dt * angular_acceleration(model_.inertia, w0, model_torque()))
                    : Eigen::Vector3d(w_now - b);
    filter_->propagate(0.5 * (w0 + w1) + (dt / 12.0) * w0.cross(w1) + b, dt);
  }

  // 3. the vectors measured at t_k
  int vectors = 0;
  auto update = [&](const Eigen::Vector3d& b, const Eigen::Vector3d& r, double sigma) {
    filter_->update({b, r, std::max(sigma, kMinVectorSigma_rad)});
    ++vectors;
  };
  const double B = in.B_body_T.norm();
  const Eigen::Vector3d& B_ref = B_model_eci_T ? *B_model_eci_T : in.B_ref_eci_T;
  if (B > 0.0 && B_ref.norm() > 0.0) {
    const double s_sensor =
        spec_.magnetometer_sigma_rad > 0.0 ? spec_.magnetometer_sigma_rad : model_.magnetometer_sigma_T / B;
    update(in.B_body_T, B_ref, std::hypot(s_sensor, spec_.field_reference_sigma_rad));
  }
  if (sun_track_) {
    const Eigen::Vector3d r_sun = sun_track_->r_eci_m(in.t_s);
    const Eigen::Vector3d s_eci = (r_sun - in.r_eci_m).normalized();
    if (sun_sensors_ && in.sun_sensor_currents) {
      if (const auto d = sun_sensors_->direction(*in.sun_sensor_currents))
        update(d->s_body, s_eci,
               spec_.sun_sensor_sigma_rad > 0.0 ? spec_.sun_sensor_sigma_rad : d->sigma_rad);
    }
    if (model_.camera && in.camera) {
      const CameraReading& c = *in.camera;
      const VectorCameraSpec& cs = *model_.camera;
      if (c.sun_body)
        update(*c.sun_body, s_eci, spec_.camera_sigma_rad > 0.0 ? spec_.camera_sigma_rad : cs.sun_sigma_rad);
      if (c.nadir_body)
        update(*c.nadir_body, -r_hat,
               spec_.camera_sigma_rad > 0.0 ? spec_.camera_sigma_rad : cs.nadir_sigma_rad);
    }
  }

  // gyro-less: the model's rate takes the filter's correction of it
  const Eigen::Vector3d w_est = w_now - filter_->bias_radps();
  if (!model_.gyro) {
    w_now = w_est;
    filter_->set_bias(Eigen::Vector3d::Zero());
  }
  t_last_ = in.t_s;
  w_last_ = w_now;
  B_last_ = in.B_body_T;
  r_last_ = in.r_eci_m;
  w_est_ = w_est;
  vectors_ = vectors;
  const Quaternion q_est = filter_->q_br().canonical();

  // 4. the law's measurement from the estimate
  Measurement m;
  m.t_s = in.t_s;
  const orbit::State st{in.r_eci_m, in.v_eci_mps};
  const Eigen::Matrix3d R_oi = orbit::R_oi(st);
  const Quaternion q_bo = (q_est * Quaternion::from_matrix(R_oi).conjugate()).normalized();
  m.q_bo = q_bo.canonical();
  m.w_bi_radps = w_est;
  const Eigen::Vector3d w_oi_eci = in.r_eci_m.cross(in.v_eci_mps) / in.r_eci_m.squaredNorm();
  m.w_bo_radps = w_est - q_est.matrix() * w_oi_eci;
  m.B_body_T = in.B_body_T;
  if (B_model_eci_T) m.B_model_body_T = q_est.matrix() * *B_model_eci_T;
  return m;
}

}  // namespace magadcs::control
