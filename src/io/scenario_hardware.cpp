// The scenario file's hardware section: the magnetometer, the torquers' drive, the flight
// software's field model, and attitude determination (gyro, Sun sensors, camera, estimator)
// (docs/scenario.md, docs/hardware_loop.md, docs/determination.md).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "scenario_sections.hpp"

namespace magadcs::io::detail {

// A number >= 0 (noise densities, windows, time constants), with the line of the key.
double non_negative(const Reader& rd, const YAML::Node& n, const std::string& path, const std::string& what) {
  const double v = rd.number(n, path);
  if (!(v >= 0.0)) rd.fail(n, path, "must be >= 0 (" + what + "), not " + format_number(v, 6));
  return v;
}
// One number for the three axes, or [x, y, z].
Eigen::Vector3d per_axis(const Reader& rd, const YAML::Node& n, const std::string& path) {
  return n.IsScalar() ? Eigen::Vector3d::Constant(rd.number(n, path)) : rd.vec3(n, path);
}
Eigen::Vector3d per_axis_non_negative(const Reader& rd, const YAML::Node& n, const std::string& path,
                                      const std::string& what) {
  const Eigen::Vector3d v = per_axis(rd, n, path);
  if (!(v.array() >= 0.0).all()) rd.fail(n, path, "must be >= 0 on every axis (" + what + ")");
  return v;
}

namespace {

// hardware.gyro, .sun_sensors, .camera and .estimator: attitude determination in the loop
// (docs/scenario.md, docs/determination.md). The gyro's sample period is the flight computer's
// unless given (set once the controller is read).
// A part's own validation, its Error with the line of the part's key.
template <class F>
void checked(const Reader& rd, const YAML::Node& node, const std::string& P, F&& validate_spec) {
  try {
    validate_spec();
  } catch (const Error& e) {
    rd.fail(node, P, e.what());
  }
}

constexpr double kDegph = kDeg / 3600.0;  // deg/h -> rad/s

// hardware.gyro, .sun_sensors and .camera
void read_attitude_sensors(const Reader& rd, const YAML::Node& n, sim::Hardware& hw) {
  if (n["gyro"].IsDefined()) {
    const YAML::Node g = n["gyro"];
    const std::string P = "hardware.gyro";
    rd.keys(g, P,
            {"arw_deg_per_rth", "rrw_deg_per_h_per_rth", "bias_deg_per_h", "scale_factor", "misalignment_deg",
             "quantum_deg_per_s", "range_deg_per_s", "sample_period_s"});
    control::GyroSpec spec;
    // angle random walk deg/sqrt(h) -> rad/sqrt(s): / 60; rate random walk deg/h/sqrt(h) -> rad/s^(3/2)
    if (g["arw_deg_per_rth"].IsDefined())
      spec.angle_random_walk_rad_rts =
          non_negative(rd, g["arw_deg_per_rth"], P + ".arw_deg_per_rth", "an angle random walk") * kDeg /
          60.0;
    if (g["rrw_deg_per_h_per_rth"].IsDefined())
      spec.rate_random_walk_rad_s_rts =
          non_negative(rd, g["rrw_deg_per_h_per_rth"], P + ".rrw_deg_per_h_per_rth", "a rate random walk") *
          kDegph / 60.0;
    if (g["bias_deg_per_h"].IsDefined())
      spec.bias_radps = per_axis(rd, g["bias_deg_per_h"], P + ".bias_deg_per_h") * kDegph;
    if (g["scale_factor"].IsDefined())
      spec.scale_factor = per_axis(rd, g["scale_factor"], P + ".scale_factor");
    if (g["misalignment_deg"].IsDefined())
      spec.misalignment_rad = rd.vec3(g["misalignment_deg"], P + ".misalignment_deg") * kDeg;
    if (g["quantum_deg_per_s"].IsDefined())
      spec.quantum_radps =
          non_negative(rd, g["quantum_deg_per_s"], P + ".quantum_deg_per_s", "the LSB; 0: not quantised") *
          kDeg;
    if (g["range_deg_per_s"].IsDefined())
      spec.range_radps = rd.positive(g["range_deg_per_s"], P + ".range_deg_per_s") * kDeg;
    if (g["sample_period_s"].IsDefined())
      spec.sample_period_s = rd.positive(g["sample_period_s"], P + ".sample_period_s");
    if (spec.sample_period_s > 0.0) checked(rd, g, P, [&] { control::validate(spec); });
    hw.gyro = spec;
  }
  if (n["sun_sensors"].IsDefined()) {
    const YAML::Node c = n["sun_sensors"];
    const std::string P = "hardware.sun_sensors";
    rd.keys(c, P, {"detectors", "noise_sigma", "threshold"});
    control::SunSensorSpec spec;
    const YAML::Node d = rd.required(c, P, "detectors");
    if (!d.IsSequence() || d.size() == 0)
      rd.fail(d, P + ".detectors",
              "expected a list of detectors, each {normal: [x, y, z], fov_deg: 90, scale_error: 0}");
    for (std::size_t i = 0; i < d.size(); ++i) {
      const std::string Q = P + ".detectors[" + std::to_string(i) + "]";
      const YAML::Node di = d[i];
      rd.keys(di, Q, {"normal", "fov_deg", "scale_error"});
      control::SunDetector det;
      det.normal_body = rd.vec3(rd.required(di, Q, "normal"), Q + ".normal");
      if (!(det.normal_body.norm() > 0.0))
        rd.fail(di["normal"], Q + ".normal", "has zero length: a detector faces a direction");
      if (di["fov_deg"].IsDefined()) {
        const double f = rd.number(di["fov_deg"], Q + ".fov_deg");
        if (!(f > 0.0 && f <= 180.0))
          rd.fail(di["fov_deg"], Q + ".fov_deg",
                  "the full field of view must be in (0, 180] deg, not " + format_number(f, 6));
        det.fov_half_angle_rad = 0.5 * f * kDeg;
      }
      if (di["scale_error"].IsDefined()) det.scale_error = rd.number(di["scale_error"], Q + ".scale_error");
      spec.detectors.push_back(det);
    }
    if (c["noise_sigma"].IsDefined())
      spec.noise_sigma =
          non_negative(rd, c["noise_sigma"], P + ".noise_sigma", "per reading, of the full-Sun reading");
    // a detector counts as lit above the threshold: 3 sigma of the noise unless given, so that
    // the noise alone (in umbra, or a face turned away) lights none
    spec.threshold = 3.0 * spec.noise_sigma;
    if (c["threshold"].IsDefined())
      spec.threshold =
          non_negative(rd, c["threshold"], P + ".threshold", "a detector counts as lit above it");
    checked(rd, c, P, [&] { control::validate(spec); });
    hw.sun_sensors = spec;
  }
  if (n["camera"].IsDefined()) {
    const YAML::Node c = n["camera"];
    const std::string P = "hardware.camera";
    rd.keys(c, P, {"boresight", "fov_deg", "sun_sigma_deg", "nadir_sigma_deg"});
    control::VectorCameraSpec spec;
    if (c["boresight"].IsDefined()) {
      spec.boresight_body = rd.vec3(c["boresight"], P + ".boresight");
      if (!(spec.boresight_body.norm() > 0.0)) rd.fail(c["boresight"], P + ".boresight", "has zero length");
    }
    if (c["fov_deg"].IsDefined()) {
      const double f = rd.number(c["fov_deg"], P + ".fov_deg");
      if (!(f > 0.0 && f <= 180.0))
        rd.fail(
            c["fov_deg"], P + ".fov_deg",
            "the full field of view must be in (0, 180] deg (HokieSat's: 67), not " + format_number(f, 6));
      spec.fov_half_angle_rad = 0.5 * f * kDeg;
    }
    if (c["sun_sigma_deg"].IsDefined())
      spec.sun_sigma_rad =
          non_negative(rd, c["sun_sigma_deg"], P + ".sun_sigma_deg", "the Sun vector's noise") * kDeg;
    if (c["nadir_sigma_deg"].IsDefined())
      spec.nadir_sigma_rad =
          non_negative(rd, c["nadir_sigma_deg"], P + ".nadir_sigma_deg", "the nadir vector's noise") * kDeg;
    checked(rd, c, P, [&] { control::validate(spec); });
    hw.camera = spec;
  }
}

// hardware.estimator
void read_estimator(const Reader& rd, const YAML::Node& n, sim::Hardware& hw) {
  if (n["estimator"].IsDefined()) {
    const YAML::Node e = n["estimator"];
    const std::string P = "hardware.estimator";
    rd.keys(e, P,
            {"initial_error_deg", "attitude_sigma0_deg", "initial_bias_estimate_deg_per_h",
             "bias_sigma0_deg_per_h", "initial_rate_error_deg_per_s", "rate_sigma0_deg_per_s",
             "magnetometer_sigma_deg", "sun_sensor_sigma_deg", "camera_sigma_deg",
             "field_reference_sigma_deg", "gyro_arw_deg_per_rth", "gyro_rrw_deg_per_h_per_rth",
             "model_rate_walk_deg_per_s_per_rts", "model_rate_noise_deg_per_rts"});
    control::EstimatorSpec spec;
    const bool gyro = hw.gyro.has_value();
    // the keys of the other configuration are refused: a gyro's bias, or the gyro-less model's rate
    const auto only = [&](const char* key, bool ok, const std::string& why) {
      if (e[key].IsDefined() && !ok) rd.fail(e[key], P + "." + key, why);
    };
    const std::string no_gyro = "is for a filter with a gyro (hardware.gyro); this one is gyro-less";
    const std::string has_gyro = "is for the gyro-less filter; this one reads hardware.gyro";
    only("initial_bias_estimate_deg_per_h", gyro, no_gyro);
    only("bias_sigma0_deg_per_h", gyro, no_gyro);
    only("gyro_arw_deg_per_rth", gyro, no_gyro);
    only("gyro_rrw_deg_per_h_per_rth", gyro, no_gyro);
    only("initial_rate_error_deg_per_s", !gyro, has_gyro);
    only("rate_sigma0_deg_per_s", !gyro, has_gyro);
    only("model_rate_walk_deg_per_s_per_rts", !gyro, has_gyro);
    only("model_rate_noise_deg_per_rts", !gyro, has_gyro);
    if (e["initial_error_deg"].IsDefined())
      spec.initial_error_rad = rd.vec3(e["initial_error_deg"], P + ".initial_error_deg") * kDeg;
    if (e["attitude_sigma0_deg"].IsDefined())
      spec.attitude_sigma0_rad = rd.number(e["attitude_sigma0_deg"], P + ".attitude_sigma0_deg") * kDeg;
    if (gyro) {
      spec.rate_sigma0_radps = 10.0 * kDegph;  // a MEMS gyro's turn-on bias
      if (e["initial_bias_estimate_deg_per_h"].IsDefined())
        spec.initial_rate_error_radps =
            per_axis(rd, e["initial_bias_estimate_deg_per_h"], P + ".initial_bias_estimate_deg_per_h") *
            kDegph;
      if (e["bias_sigma0_deg_per_h"].IsDefined())
        spec.rate_sigma0_radps = rd.number(e["bias_sigma0_deg_per_h"], P + ".bias_sigma0_deg_per_h") * kDegph;
      // the filter's noise model: the gyro's own unless given
      spec.gyro_angle_random_walk_rad_rts = hw.gyro->angle_random_walk_rad_rts;
      spec.gyro_rate_random_walk_rad_s_rts = hw.gyro->rate_random_walk_rad_s_rts;
      if (e["gyro_arw_deg_per_rth"].IsDefined())
        spec.gyro_angle_random_walk_rad_rts =
            non_negative(rd, e["gyro_arw_deg_per_rth"], P + ".gyro_arw_deg_per_rth", "an angle random walk") *
            kDeg / 60.0;
      if (e["gyro_rrw_deg_per_h_per_rth"].IsDefined())
        spec.gyro_rate_random_walk_rad_s_rts =
            non_negative(rd, e["gyro_rrw_deg_per_h_per_rth"], P + ".gyro_rrw_deg_per_h_per_rth",
                         "a rate random walk") *
            kDegph / 60.0;
    } else {
      if (e["initial_rate_error_deg_per_s"].IsDefined())
        spec.initial_rate_error_radps =
            per_axis(rd, e["initial_rate_error_deg_per_s"], P + ".initial_rate_error_deg_per_s") * kDeg;
      if (e["rate_sigma0_deg_per_s"].IsDefined())
        spec.rate_sigma0_radps = rd.number(e["rate_sigma0_deg_per_s"], P + ".rate_sigma0_deg_per_s") * kDeg;
      if (e["model_rate_walk_deg_per_s_per_rts"].IsDefined())
        spec.rate_walk_radps_rts = non_negative(rd, e["model_rate_walk_deg_per_s_per_rts"],
                                                P + ".model_rate_walk_deg_per_s_per_rts", "a random walk") *
                                   kDeg;
      if (e["model_rate_noise_deg_per_rts"].IsDefined())
        spec.rate_noise_rad_rts = non_negative(rd, e["model_rate_noise_deg_per_rts"],
                                               P + ".model_rate_noise_deg_per_rts", "a noise density") *
                                  kDeg;
    }
    const auto sigma = [&](const char* key, double& out) {
      if (e[key].IsDefined()) out = non_negative(rd, e[key], P + "." + key, "0: the sensor's own") * kDeg;
    };
    sigma("magnetometer_sigma_deg", spec.magnetometer_sigma_rad);
    sigma("sun_sensor_sigma_deg", spec.sun_sensor_sigma_rad);
    sigma("camera_sigma_deg", spec.camera_sigma_rad);
    sigma("field_reference_sigma_deg", spec.field_reference_sigma_rad);
    if (!(spec.attitude_sigma0_rad > 0.0))
      rd.fail(e["attitude_sigma0_deg"], P + ".attitude_sigma0_deg",
              "must be > 0: the filter's first covariance must be positive definite");
    if (!(spec.rate_sigma0_radps > 0.0))
      rd.fail(gyro ? e["bias_sigma0_deg_per_h"] : e["rate_sigma0_deg_per_s"],
              P + (gyro ? ".bias_sigma0_deg_per_h" : ".rate_sigma0_deg_per_s"),
              "must be > 0: the filter's first covariance must be positive definite");
    checked(rd, e, P, [&] { control::validate(spec); });
    hw.estimator = spec;
  }
}

// hardware.dipole_estimator
void read_dipole_estimator(const Reader& rd, const YAML::Node& n, sim::Hardware& hw) {
  if (!n["dipole_estimator"].IsDefined()) return;
  const YAML::Node e = n["dipole_estimator"];
  const std::string P = "hardware.dipole_estimator";
  if (e.IsNull()) {
    hw.dipole_estimator = control::DipoleEstimatorSpec{};
    return;
  }
  rd.keys(e, P, {"time_constant_s", "max_rate_degps", "min_time_s", "compensate"});
  control::DipoleEstimatorSpec spec;
  if (e["time_constant_s"].IsDefined())
    spec.time_constant_s = non_negative(rd, e["time_constant_s"], P + ".time_constant_s", "a time constant");
  if (e["max_rate_degps"].IsDefined())
    spec.max_rate_radps = rd.positive(e["max_rate_degps"], P + ".max_rate_degps") * M_PI / 180.0;
  if (e["min_time_s"].IsDefined())
    spec.min_time_s = non_negative(rd, e["min_time_s"], P + ".min_time_s", "a time");
  if (e["compensate"].IsDefined()) spec.compensate = rd.boolean(e["compensate"], P + ".compensate");
  try {
    control::validate(spec);
  } catch (const Error& err) {
    rd.fail(e, P, err.what());
  }
  hw.dipole_estimator = spec;
}

void read_determination(const Reader& rd, const YAML::Node& n, sim::Hardware& hw) {
  read_attitude_sensors(rd, n, hw);
  read_estimator(rd, n, hw);
  read_dipole_estimator(rd, n, hw);
}

}  // namespace

// hardware: the magnetometer and the torquers' drive (docs/scenario.md, docs/hardware_loop.md)
sim::Hardware read_hardware(const Reader& rd, const YAML::Node& n, const sim::Scenario& sc,
                            const std::string& base_dir) {
  sim::Hardware hw;
  rd.keys(n, "hardware",
          {"magnetometer", "torquers", "flight_field", "gyro", "sun_sensors", "camera", "estimator",
           "dipole_estimator"});
  if (n["flight_field"].IsDefined()) {
    const YAML::Node f = n["flight_field"];
    const std::string P = "hardware.flight_field";
    rd.keys(f, P, {"model", "degree", "year"});
    sim::Hardware::FlightField ff;
    const std::string model = rd.text(rd.required(f, P, "model"), P + ".model");
    std::string path = model;
    if (model.find('/') != std::string::npos || model.find('.') != std::string::npos) {
      const std::filesystem::path p(model);
      if (p.is_relative()) path = (std::filesystem::path(base_dir) / p).string();
    }
    std::shared_ptr<field::FieldModel> m;
    try {
      m = std::make_shared<field::FieldModel>(field::load_model(path));
    } catch (const Error& e) {
      rd.fail(f["model"], P + ".model", e.what());
    }
    if (f["degree"].IsDefined()) {
      const double d = rd.number(f["degree"], P + ".degree");
      if (!(d >= 1 && d == std::floor(d) && d <= m->degree()))
        rd.fail(f["degree"], P + ".degree",
                "must be a whole number 1.." + std::to_string(m->degree()) + " (" + m->name() + ")");
      ff.options.degree = static_cast<int>(d);
    }
    if (f["year"].IsDefined())
      ff.frozen_year = rd.number(f["year"], P + ".year");  // in the model's span: sim/rules
    ff.model = std::move(m);
    hw.flight_field = std::move(ff);
  }
  constexpr double nT = 1e-9;
  if (n["magnetometer"].IsDefined()) {
    const YAML::Node m = n["magnetometer"];
    const std::string P = "hardware.magnetometer";
    rd.keys(m, P,
            {"noise_nT_per_rtHz", "sample_period_s", "bias_nT", "bias_walk_nT_per_rts", "scale_factor",
             "misalignment_deg", "quantum_nT", "range_nT", "coil_coupling_nT_per_Am2"});
    control::MagnetometerSpec spec;
    if (m["noise_nT_per_rtHz"].IsDefined())
      spec.noise_density_T_rtHz =
          non_negative(rd, m["noise_nT_per_rtHz"], P + ".noise_nT_per_rtHz", "a noise density") * nT;
    if (m["sample_period_s"].IsDefined())
      spec.sample_period_s =
          non_negative(rd, m["sample_period_s"], P + ".sample_period_s", "0: the flight computer's period");
    if (m["bias_nT"].IsDefined()) spec.bias_T = per_axis(rd, m["bias_nT"], P + ".bias_nT") * nT;
    if (m["bias_walk_nT_per_rts"].IsDefined())
      spec.bias_walk_T_rts = non_negative(rd, m["bias_walk_nT_per_rts"], P + ".bias_walk_nT_per_rts",
                                          "a random walk's density") *
                             nT;
    if (m["scale_factor"].IsDefined()) {
      spec.scale_factor = per_axis(rd, m["scale_factor"], P + ".scale_factor");
      if (!(spec.scale_factor.array() > -1.0).all())
        rd.fail(m["scale_factor"], P + ".scale_factor",
                "must be above -1 on every axis (the reading is (1 + s) B)");
    }
    if (m["misalignment_deg"].IsDefined()) {
      spec.misalignment_rad = rd.vec3(m["misalignment_deg"], P + ".misalignment_deg") * kDeg;
      if (!(spec.misalignment_rad.norm() <= 0.5))
        rd.fail(m["misalignment_deg"], P + ".misalignment_deg",
                "a misalignment is a small rotation: at most 28.6 deg in all");
    }
    if (m["quantum_nT"].IsDefined())
      spec.quantum_T = non_negative(rd, m["quantum_nT"], P + ".quantum_nT", "the LSB; 0: not quantised") * nT;
    // magnitudes no magnetometer has: they pass as numbers and end the run as a zero or infinite
    // field far from the key (a magnetometer's LSB is tens of nT, its noise nT/sqrt(Hz), its bias
    // and walk at most some thousand nT)
    const auto at_most = [&](const char* key, double v, double max, const std::string& unit) {
      if (v > max)
        rd.fail(m[key], P + "." + key,
                "is " + format_number(v, 6) + " " + unit + ", above the " + format_number(max, 6) + " " +
                    unit + " of any magnetometer");
    };
    at_most("noise_nT_per_rtHz", spec.noise_density_T_rtHz / nT, 1e5, "nT/sqrt(Hz)");
    at_most("bias_walk_nT_per_rts", spec.bias_walk_T_rts / nT, 1e5, "nT/sqrt(s)");
    at_most("quantum_nT", spec.quantum_T / nT, 1e4, "nT");
    if (m["bias_nT"].IsDefined()) at_most("bias_nT", spec.bias_T.cwiseAbs().maxCoeff() / nT, 1e6, "nT");
    if (m["scale_factor"].IsDefined())
      at_most("scale_factor", spec.scale_factor.cwiseAbs().maxCoeff(), 1.0, "(a fraction)");
    if (m["coil_coupling_nT_per_Am2"].IsDefined())
      at_most("coil_coupling_nT_per_Am2", spec.coil_coupling_T_per_Am2.cwiseAbs().maxCoeff() / nT, 1e6,
              "nT per A m^2");
    if (m["range_nT"].IsDefined()) spec.range_T = rd.positive(m["range_nT"], P + ".range_nT") * nT;
    if (m["coil_coupling_nT_per_Am2"].IsDefined()) {
      const YAML::Node c = m["coil_coupling_nT_per_Am2"];
      if (!c.IsSequence() || c.size() != 3 || !c[0].IsSequence())
        rd.fail(c, P + ".coil_coupling_nT_per_Am2",
                "expected a 3x3 matrix [[..],[..],[..]] (nT per A m^2 of each axis's moment)");
      spec.coil_coupling_T_per_Am2 = rd.mat3(c, P + ".coil_coupling_nT_per_Am2") * nT;
    }
    try {
      control::validate(spec);
    } catch (const Error& e) {
      rd.fail(m, P, e.what());
    }
    hw.magnetometer = spec;
  }
  if (n["torquers"].IsDefined()) {
    const YAML::Node t = n["torquers"];
    const std::string P = "hardware.torquers";
    rd.keys(
        t, P,
        {"time_constant_s", "pwm_levels", "quantisation", "duty", "blanking_s", "drive", "resistance_ohm",
         "turns_area_m2"});
    control::TorquerSpec spec;
    if (t["time_constant_s"].IsDefined())
      spec.time_constant_s =
          per_axis_non_negative(rd, t["time_constant_s"], P + ".time_constant_s", "L / R of a coil");
    if (t["pwm_levels"].IsDefined()) {
      const double l = rd.number(t["pwm_levels"], P + ".pwm_levels");
      if (!(l >= 0 && l <= (1 << 20) && l == std::floor(l)))
        rd.fail(t["pwm_levels"], P + ".pwm_levels", "must be a whole number 0..1048576 (0: not quantised)");
      spec.pwm_levels = static_cast<int>(l);
    }
    if (t["quantisation"].IsDefined()) {
      if (rd.choice(t["quantisation"], P + ".quantisation", {"nearest", "error_feedback"}) == "error_feedback")
        spec.quantisation = control::Quantisation::error_feedback;
      if (spec.pwm_levels == 0)
        rd.fail(t["quantisation"], P + ".quantisation",
                "quantises the PWM's duty steps: give hardware.torquers.pwm_levels (without it the moment is not "
                "quantised)");
    }
    if (t["duty"].IsDefined()) {
      spec.duty = rd.number(t["duty"], P + ".duty");
      if (!(spec.duty > 0.0 && spec.duty <= 1.0))
        rd.fail(t["duty"], P + ".duty",
                "must be in (0, 1] (the fraction of the period after blanking the coils may be on), not " +
                    format_number(spec.duty, 6));
    }
    if (t["blanking_s"].IsDefined())
      spec.blanking_s =
          non_negative(rd, t["blanking_s"], P + ".blanking_s", "the coils' off window for the magnetometer");
    if (t["drive"].IsDefined())
      spec.drive = rd.choice(t["drive"], P + ".drive", {"linear", "pwm"}) == "pwm"
                       ? control::DriveKind::pwm
                       : control::DriveKind::linear;
    if (t["resistance_ohm"].IsDefined())
      spec.resistance_ohm =
          per_axis_non_negative(rd, t["resistance_ohm"], P + ".resistance_ohm", "the coil's resistance");
    if (t["turns_area_m2"].IsDefined())
      spec.turns_area_m2 =
          per_axis_non_negative(rd, t["turns_area_m2"], P + ".turns_area_m2", "N A_c, the moment per ampere");
    try {
      control::validate(spec, sc.spacecraft.limits);
    } catch (const Error& e) {
      rd.fail(t, P, e.what());
    }
    hw.torquers = spec;
  }
  read_determination(rd, n, hw);
  return hw;
}

}  // namespace magadcs::io::detail
