#include "magadcs/sim/estimator.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>

#include "magadcs/env/shadow.hpp"
#include "magadcs/error.hpp"
#include "magadcs/orbit/orbital_frame.hpp"

namespace magadcs::sim {
namespace {

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw Error("hardware.estimator." + key + ": " + what);
}
void non_negative(double v, const std::string& key) {
  require(std::isfinite(v) && v >= 0.0, key, "must be a finite number >= 0, not " + format_number(v, 6));
}

// dq(e) q: q turned by the rotation vector e [rad] (body axes), exactly.
Quaternion turned(const Quaternion& q, const Eigen::Vector3d& e) {
  const double a = e.norm();
  if (a == 0.0) return q;
  return (Quaternion::from_axis_angle(e / a, a) * q).normalized();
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
  require(s.initial_error_rad.allFinite() && s.initial_error_rad.norm() <= std::numbers::pi, "initial_error_deg",
          "must be a finite rotation of at most 180 deg");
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
  if (s.gyro_angle_random_walk_rad_rts) non_negative(*s.gyro_angle_random_walk_rad_rts, "gyro_angle_random_walk");
  if (s.gyro_rate_random_walk_rad_s_rts) non_negative(*s.gyro_rate_random_walk_rad_s_rts, "gyro_rate_random_walk");
}

FlightEstimator::FlightEstimator(const EstimatorSpec& spec, const std::optional<control::GyroSpec>& gyro,
                                 const std::optional<control::SunSensorSpec>& sun_sensors,
                                 const std::optional<control::VectorCameraSpec>& camera, double magnetometer_sigma_T,
                                 const Inertia& inertia, const Epoch& epoch, double duration_s, parts::Shadow shadow,
                                 std::uint64_t seed)
    : spec_(spec), mag_sigma_T_(magnetometer_sigma_T), inertia_(inertia), shadow_(shadow) {
  validate(spec_);
  if (gyro) gyro_.emplace(*gyro, seed);
  if (sun_sensors) sun_sensors_.emplace(*sun_sensors, seed);
  if (camera) camera_.emplace(*camera, seed);
  if (sun_sensors || camera) sun_track_.emplace(epoch, duration_s + 60.0, 3600.0);
}

control::Measurement FlightEstimator::cycle(const EstimatorInputs& in) {
  const Eigen::Vector3d r_hat = in.r_eci_m.normalized();
  // the flight software's torque model over the last period, held from t_(k-1): the gravity
  // gradient at the estimated attitude and the position then, and the moment applied from then
  // on times the field read then
  const auto model_torque = [&]() -> Eigen::Vector3d {
    const double r = r_last_.norm();
    return gravity_gradient_torque(inertia_, filter_->q_br().matrix() * (-r_last_ / r), in.mu_m3ps2 / (r * r * r)) +
           magnetic_torque(m_last_, B_last_);
  };
  // 1. the rate at t_k: the gyro's reading, or the model's over the last period
  Eigen::Vector3d w_now;
  if (gyro_) {
    w_now = gyro_->read(in.t_s, in.w_bi_radps);
  } else if (filter_) {
    w_now = model_rate(inertia_, w_last_, model_torque(), in.t_s - t_last_);
  } else {
    w_now = in.w_bi_radps + spec_.initial_rate_error_radps;
  }

  // 2. the first estimate, or the propagation from t_(k-1)
  if (!filter_) {
    determination::Matrix6d P0 = determination::Matrix6d::Zero();
    P0.topLeftCorner<3, 3>().diagonal().setConstant(spec_.attitude_sigma0_rad * spec_.attitude_sigma0_rad);
    P0.bottomRightCorner<3, 3>().diagonal().setConstant(spec_.rate_sigma0_radps * spec_.rate_sigma0_radps);
    determination::GyroNoise noise;
    Eigen::Vector3d b0 = Eigen::Vector3d::Zero();
    if (gyro_) {
      noise.sigma_v = spec_.gyro_angle_random_walk_rad_rts.value_or(0.0);
      noise.sigma_u = spec_.gyro_rate_random_walk_rad_s_rts.value_or(0.0);
      b0 = spec_.initial_rate_error_radps;  // the first bias estimate
    } else {
      noise.sigma_v = spec_.rate_noise_rad_rts;
      noise.sigma_u = spec_.rate_walk_radps_rts;
    }
    noise.sigma_v = std::max(noise.sigma_v, kMinAngleRandomWalk_rad_rts);
    filter_.emplace(turned(in.q_bi, spec_.initial_error_rad), b0, P0, noise);
  } else {
    const double dt = in.t_s - t_last_;
    if (!(dt > 0.0)) throw Error("estimator: cycle at t = " + format_number(in.t_s, 10) + " s is not after the last");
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
        gyro_ ? Eigen::Vector3d(w0 + dt * angular_acceleration(inertia_, w0, model_torque())) : Eigen::Vector3d(w_now - b);
    filter_->propagate(0.5 * (w0 + w1) + (dt / 12.0) * w0.cross(w1) + b, dt);
  }

  // 3. the vectors measured at t_k
  int vectors = 0;
  auto update = [&](const Eigen::Vector3d& b, const Eigen::Vector3d& r, double sigma) {
    filter_->update({b, r, std::max(sigma, kMinVectorSigma_rad)});
    ++vectors;
  };
  const double B = in.B_body_read_T.norm();
  if (B > 0.0 && in.B_ref_eci_T.norm() > 0.0) {
    const double s_sensor = spec_.magnetometer_sigma_rad > 0.0 ? spec_.magnetometer_sigma_rad : mag_sigma_T_ / B;
    update(in.B_body_read_T, in.B_ref_eci_T,
           std::hypot(s_sensor, spec_.field_reference_sigma_rad));
  }
  if (sun_track_) {
    const Eigen::Vector3d r_sun = sun_track_->r_eci_m(in.t_s);
    const Eigen::Vector3d s_eci = (r_sun - in.r_eci_m).normalized();
    double f = 1.0;
    if (shadow_ != parts::Shadow::none && in.r_eci_m.dot(r_sun) < 0.0)  // as sim/parts/sun.hpp: no shadow on the Sun's side
      f = shadow_ == parts::Shadow::cylindrical ? env::shadow_fraction_cylindrical(in.r_eci_m, r_sun) : env::shadow_fraction_conical(in.r_eci_m, r_sun);
    const Eigen::Matrix3d R_bi_true = in.q_bi.matrix();
    const Eigen::Vector3d s_body = R_bi_true * s_eci;
    if (sun_sensors_) {
      const std::vector<double> y = sun_sensors_->read(s_body, f);
      if (const auto d = sun_sensors_->direction(y))
        update(d->s_body, s_eci, spec_.sun_sensor_sigma_rad > 0.0 ? spec_.sun_sensor_sigma_rad : d->sigma_rad);
    }
    if (camera_) {
      const control::CameraReading c = camera_->read(s_body, R_bi_true * (-r_hat), in.r_eci_m.norm(), f);
      const control::VectorCameraSpec& cs = camera_->spec();
      if (c.sun_body) update(*c.sun_body, s_eci, spec_.camera_sigma_rad > 0.0 ? spec_.camera_sigma_rad : cs.sun_sigma_rad);
      if (c.nadir_body)
        update(*c.nadir_body, -r_hat, spec_.camera_sigma_rad > 0.0 ? spec_.camera_sigma_rad : cs.nadir_sigma_rad);
    }
  }

  // gyro-less: the model's rate takes the filter's correction of it
  const Eigen::Vector3d w_est = w_now - filter_->bias_radps();
  if (!gyro_) {
    w_now = w_est;
    filter_->set_bias(Eigen::Vector3d::Zero());
  }
  t_last_ = in.t_s;
  w_last_ = w_now;
  B_last_ = in.B_body_read_T;
  r_last_ = in.r_eci_m;

  // the truth, for the record
  q_true_ = in.q_bi;
  w_true_ = in.w_bi_radps;
  w_est_ = w_est;
  b_true_ = gyro_ ? gyro_->bias_radps() : Eigen::Vector3d(w_now - in.w_bi_radps);
  vectors_ = vectors;
  rec_valid_ = false;
  const Quaternion q_est = filter_->q_br().canonical();

  // 4. the law's measurement from the estimate
  control::Measurement m;
  m.t_s = in.t_s;
  const orbit::State st{in.r_eci_m, in.v_eci_mps};
  const Eigen::Matrix3d R_oi = orbit::R_oi(st);
  const Quaternion q_bo = (q_est * Quaternion::from_matrix(R_oi).conjugate()).normalized();
  m.q_bo = q_bo.canonical();
  m.w_bi_radps = w_est;
  const Eigen::Vector3d w_oi_eci = in.r_eci_m.cross(in.v_eci_mps) / in.r_eci_m.squaredNorm();
  m.w_bo_radps = w_est - q_est.matrix() * w_oi_eci;
  m.B_body_T = in.B_body_read_T;
  if (in.B_model_eci_T) m.B_model_body_T = q_est.matrix() * *in.B_model_eci_T;
  return m;
}

const EstimateRecord& FlightEstimator::record() const {
  if (rec_valid_ || !filter_) return rec_;
  const Quaternion q_est = filter_->q_br().canonical();
  rec_.q_bi_est = q_est;
  rec_.vectors = vectors_;
  const Eigen::Matrix<double, 6, 1> x = determination::Mekf::error(q_true_, b_true_, q_est, filter_->bias_radps());
  const determination::Matrix6d& P = filter_->P();
  rec_.attitude_error_rad = x.head<3>();
  rec_.attitude_3sigma_rad = 3.0 * P.diagonal().head<3>().cwiseSqrt();
  rec_.bias_3sigma_radps = 3.0 * P.diagonal().tail<3>().cwiseSqrt();
  rec_.bias_est_radps = gyro_ ? filter_->bias_radps() : Eigen::Vector3d::Zero();
  rec_.bias_error_radps = gyro_ ? Eigen::Vector3d(x.tail<3>()) : Eigen::Vector3d::Zero();
  rec_.rate_error_radps = w_true_ - w_est_;
  rec_.nees = x.dot(P.ldlt().solve(x));
  rec_valid_ = true;
  return rec_;
}

}  // namespace magadcs::sim
