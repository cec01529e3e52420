// The dispersions section of a scenario file and a campaign's dispersed runs
// (magadcs/io/dispersions.hpp). A run re-reads the scenario text, writes its draws into the
// document in place of the nominal values, and reads that document as any scenario: the
// reader's checks apply to every draw, and what the run simulates is what was recorded.
#include "magadcs/io/dispersions.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "magadcs/error.hpp"
#include "magadcs/random.hpp"
#include "yaml_reader.hpp"

namespace magadcs::io {
namespace {

using detail::kDeg;
using detail::Reader;

// The numeric keys of the truth model that a distribution may replace, with the default that
// stands for the nominal where the file leaves the key out (empty: the key must be in the file).
struct Dispersible {
  const char* key;
  std::vector<double> default_value;  // one number, or a list
};
const std::vector<Dispersible>& dispersible_keys() {
  static const std::vector<Dispersible> k = {
      {"spacecraft.residual_dipole_Am2", {0.0, 0.0, 0.0}},
      {"spacecraft.max_moment_Am2", {}},
      {"spacecraft.surface.box.size_m", {}},
      {"spacecraft.surface.box.com_offset_m", {}},
      {"spacecraft.surface.box.cd", {}},
      {"spacecraft.surface.box.specular", {}},
      {"spacecraft.surface.box.diffuse", {}},
      {"orbit.elements.a_km", {}},
      {"orbit.elements.e", {}},
      {"orbit.elements.i_deg", {}},
      {"orbit.elements.raan_deg", {0.0}},
      {"orbit.elements.argp_deg", {0.0}},
      {"orbit.elements.nu_deg", {0.0}},
      {"orbit.state.r_km", {}},
      {"orbit.state.v_kmps", {}},
      {"field.degree", {}},
      {"field.earth_rotation.angle_at_epoch_deg", {}},
      {"field.earth_rotation.rate_radps", {7.2921158553e-5}},
      {"attitude.w_radps", {0.0, 0.0, 0.0}},
      {"attitude.w_degps", {}},
      {"environment.atmosphere.f107_sfu", {}},
      {"environment.atmosphere.cos_exponent", {2.0}},
      {"environment.sun_step_s", {3600.0}},
      {"hardware.magnetometer.noise_nT_per_rtHz", {0.0}},
      {"hardware.magnetometer.sample_period_s", {}},
      {"hardware.magnetometer.bias_nT", {0.0, 0.0, 0.0}},
      {"hardware.magnetometer.bias_walk_nT_per_rts", {0.0}},
      {"hardware.magnetometer.scale_factor", {0.0, 0.0, 0.0}},
      {"hardware.magnetometer.misalignment_deg", {0.0, 0.0, 0.0}},
      {"hardware.magnetometer.quantum_nT", {0.0}},
      {"hardware.magnetometer.range_nT", {}},
      {"hardware.torquers.time_constant_s", {0.0, 0.0, 0.0}},
      {"hardware.torquers.pwm_levels", {}},
      {"hardware.torquers.duty", {1.0}},
      {"hardware.torquers.blanking_s", {0.0}},
      {"hardware.torquers.resistance_ohm", {}},
      {"hardware.torquers.turns_area_m2", {}},
      {"hardware.gyro.arw_deg_per_rth", {0.0}},
      {"hardware.gyro.rrw_deg_per_h_per_rth", {0.0}},
      {"hardware.gyro.bias_deg_per_h", {0.0, 0.0, 0.0}},
      {"hardware.gyro.scale_factor", {0.0, 0.0, 0.0}},
      {"hardware.gyro.misalignment_deg", {0.0, 0.0, 0.0}},
      {"hardware.gyro.quantum_deg_per_s", {0.0}},
      {"hardware.gyro.range_deg_per_s", {}},
      {"hardware.sun_sensors.noise_sigma", {0.0}},
      {"hardware.sun_sensors.threshold", {}},
      {"hardware.camera.boresight", {0.0, 0.0, 1.0}},
      {"hardware.camera.fov_deg", {67.0}},
      {"hardware.camera.sun_sigma_deg", {0.0}},
      {"hardware.camera.nadir_sigma_deg", {0.0}},
      // the filter's first error is a draw of the truth (its settings are the design's)
      {"hardware.estimator.initial_error_deg", {0.0, 0.0, 0.0}},
      {"hardware.estimator.initial_bias_estimate_deg_per_h", {}},
  };
  return k;
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s == prefix || s.rfind(prefix + ".", 0) == 0;
}

// Why a key of the scenario file is not dispersed (empty: it may be).
std::string not_dispersed(const std::string& key) {
  const bool first_error =
      key == "hardware.estimator.initial_error_deg" || key == "hardware.estimator.initial_bias_estimate_deg_per_h";
  for (const char* p : {"controller", "modes", "attitude.target_q_bo", "hardware.flight_field",
                        "hardware.estimator"}) {
    if (starts_with(key, p) && !first_error)
      return "is the controller's: the controller is designed once on the nominal scenario and flown on "
             "every "
             "dispersed truth, so its keys are not dispersed";
  }
  for (const char* p : {"integrator", "output_step_s", "duration_s", "duration_orbits", "settling",
                        "orbit.tle_node_step_s"}) {
    if (starts_with(key, p)) return "is a setting of the run, not of the truth model: it is not dispersed";
  }
  if (key == "seed")
    return "each run's sensor seed is drawn from the campaign's seed (dispersions.seed), not dispersed";
  for (const char* p :
       {"name", "conventions", "gravity_gradient", "field.model", "field.kind", "field.extrapolate",
        "orbit.j2", "orbit.propagation", "orbit.tle", "attitude.w_frame", "spacecraft.keep_moment_direction",
        "environment.atmosphere.model", "environment.atmosphere.above_top", "environment.srp",
        "environment.eclipses", "hardware.torquers.drive"}) {
    if (starts_with(key, p)) return "is not a number: only numeric keys are dispersed";
  }
  return "";
}

std::vector<std::string> split(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string p;
  while (std::getline(ss, p, '.')) parts.push_back(p);
  return parts;
}

// The node at a dotted path of maps (undefined where a part is missing). yaml-cpp's Node
// assignment would alias the nodes, so the walk rebinds with reset().
YAML::Node find(const YAML::Node& root, const std::string& key) {
  YAML::Node n;
  n.reset(root);
  for (const std::string& p : split(key)) {
    if (!n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node c = n[p];
    if (!c.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    n.reset(c);
  }
  return n;
}

// The node at a dotted path, the maps on the way created where missing.
YAML::Node make(YAML::Node root, const std::string& key) {
  YAML::Node n;
  n.reset(root);
  for (const std::string& p : split(key)) {
    YAML::Node c = n[p];
    n.reset(c);
  }
  return n;
}

std::uint64_t key_hash(const std::string& key) {  // FNV-1a, 64 bits: fixed on every platform
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : key) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// A parameter of a distribution: one number for every component, or a list of one per component.
std::optional<std::vector<double>> parameter(const Reader& rd, const YAML::Node& params,
                                             const std::string& path, const char* name, std::size_t n) {
  const YAML::Node p = params[name];
  if (!p.IsDefined()) return std::nullopt;
  const std::string at = path + "." + name;
  if (p.IsScalar()) return std::vector<double>(n, rd.number(p, at));
  if (!p.IsSequence() || p.size() != n)
    rd.fail(p, at,
            "expected a number, or a list of " + std::to_string(n) + " (one per component of the key)");
  std::vector<double> v(n);
  for (std::size_t j = 0; j < n; ++j) v[j] = rd.number(p[j], at + "[" + std::to_string(j) + "]");
  return v;
}

// {normal: {...}}, {uniform: {...}}, {truncated_normal: {...}} or {log_normal: {...}}, one per
// component; a missing mean (mu) is the nominal (its logarithm).
std::vector<control::Distribution> distributions(const Reader& rd, const YAML::Node& spec,
                                                 const std::string& path,
                                                 const std::vector<double>& nominal) {
  rd.keys(spec, path, {"normal", "uniform", "truncated_normal", "log_normal"});
  if (spec.size() != 1)
    rd.fail(spec, path, "give one distribution: normal, uniform, truncated_normal or log_normal");
  const std::string kind = spec.begin()->first.Scalar();
  const YAML::Node params = spec.begin()->second;
  const std::string at = path + "." + kind;
  const std::size_t n = nominal.size();
  auto need = [&](const char* name) {
    auto v = parameter(rd, params, at, name, n);
    if (!v) rd.fail(params, at + "." + name, "required key is missing");
    return *v;
  };
  std::vector<control::Distribution> out(n);
  using K = control::Distribution::Kind;
  if (kind == "normal" || kind == "truncated_normal") {
    if (kind == "normal")
      rd.keys(params, at, {"mean", "sd"});
    else
      rd.keys(params, at, {"mean", "sd", "lo", "hi"});
    const std::vector<double> mean = parameter(rd, params, at, "mean", n).value_or(nominal);
    const std::vector<double> sd = need("sd");
    std::vector<double> lo(n, 0.0), hi(n, 0.0);
    if (kind == "truncated_normal") lo = need("lo"), hi = need("hi");
    for (std::size_t j = 0; j < n; ++j) {
      out[j].kind = kind == "normal" ? K::normal : K::truncated_normal;
      out[j].a = mean[j];
      out[j].b = sd[j];
      if (kind == "truncated_normal") out[j].lo = lo[j], out[j].hi = hi[j];
    }
  } else if (kind == "uniform") {
    rd.keys(params, at, {"lo", "hi"});
    const std::vector<double> lo = need("lo"), hi = need("hi");
    for (std::size_t j = 0; j < n; ++j) out[j] = {K::uniform, lo[j], hi[j]};
  } else {
    rd.keys(params, at, {"mu", "sigma"});
    std::vector<double> mu(n);
    if (auto m = parameter(rd, params, at, "mu", n)) {
      mu = *m;
    } else {
      for (std::size_t j = 0; j < n; ++j) {
        if (!(nominal[j] > 0.0))
          rd.fail(params, at + ".mu",
                  "not given, and the nominal " + format_number(nominal[j]) +
                      " has no logarithm: give mu, the mean of the logarithm");
        mu[j] = std::log(nominal[j]);
      }
    }
    const std::vector<double> sigma = need("sigma");
    for (std::size_t j = 0; j < n; ++j) out[j] = {K::log_normal, mu[j], sigma[j]};
  }
  for (std::size_t j = 0; j < n; ++j) {
    try {
      control::validate(out[j], at + (n > 1 ? "[" + std::to_string(j) + "]" : ""));
    } catch (const Error& e) {
      throw Error(rd.source() + ":" + std::to_string(params.Mark().line + 1) + ": " + e.what());
    }
  }
  return out;
}

std::string list_of_keys() {
  std::string s = "epoch, attitude.q_bo, spacecraft.inertia_kgm2";
  for (const Dispersible& d : dispersible_keys()) s += std::string(", ") + d.key;
  return s;
}

}  // namespace

Dispersions detail::parse_dispersions(const YAML::Node& root, const std::string& source) {
  Dispersions out;
  const YAML::Node sec = root["dispersions"];
  if (!sec.IsDefined() || sec.IsNull()) return out;
  const Reader rd(source);
  if (!sec.IsMap()) rd.fail(sec, "dispersions", "expected a mapping of keys");
  for (const auto& kv : sec) {
    if (!kv.first.IsScalar()) rd.fail(kv.first, "dispersions", "a key must be a plain name");
    const std::string key = kv.first.Scalar();
    const std::string path = "dispersions." + key;
    const YAML::Node spec = kv.second;
    if (key == "seed") {
      const double v = rd.number(spec, path);
      if (!(v >= 0.0 && v == std::floor(v) && v < 9007199254740992.0))
        rd.fail(spec, path,
                "must be a whole number 0 .. 2^53 - 1 (the campaign's random numbers come from it)");
      out.seed = static_cast<std::uint64_t>(v);
      continue;
    }
    Dispersion d;
    d.key = key;
    d.line = kv.first.Mark().line + 1;
    if (const std::string why = not_dispersed(key); !why.empty()) rd.fail(kv.first, path, why);
    if (!spec.IsMap()) rd.fail(spec, path, "expected a mapping: a distribution such as {normal: {sd: 0.1}}");
    const YAML::Node nominal = find(root, key);
    if (key == "epoch") {
      d.form = Dispersion::Form::epoch_offset;
      rd.keys(spec, path, {"offset_s"});
      d.per_component = distributions(rd, rd.required(spec, path, "offset_s"), path + ".offset_s", {0.0});
    } else if (key == "attitude.q_bo") {
      d.form = Dispersion::Form::rotation;
      rd.keys(spec, path, {"rotation_deg"});
      d.rotation_rad = rd.number(rd.required(spec, path, "rotation_deg"), path + ".rotation_deg") * kDeg;
      if (d.rotation_rad < 0.0)
        rd.fail(spec["rotation_deg"], path + ".rotation_deg", "must be >= 0 (an angle)");
      d.absent = !nominal.IsDefined();
      if (!d.absent) (void)rd.vector(nominal, "attitude.q_bo", 4);
      d.is_list = true;
    } else if (key == "spacecraft.inertia_kgm2") {
      d.form = Dispersion::Form::inertia;
      rd.keys(spec, path, {"moment_sd_rel", "axis_sd_deg"});
      if (spec.size() == 0) rd.fail(spec, path, "give moment_sd_rel, axis_sd_deg or both");
      d.moment_sd_rel = rd.number_or(spec, path, "moment_sd_rel", 0.0);
      d.axis_sd_rad = rd.number_or(spec, path, "axis_sd_deg", 0.0) * kDeg;
      if (d.moment_sd_rel < 0.0)
        rd.fail(spec["moment_sd_rel"], path + ".moment_sd_rel", "must be >= 0 (a standard deviation)");
      if (d.axis_sd_rad < 0.0)
        rd.fail(spec["axis_sd_deg"], path + ".axis_sd_deg", "must be >= 0 (a standard deviation)");
      if (!nominal.IsDefined())
        rd.fail(kv.first, path, "not in the scenario file: give its nominal value there");
      d.is_list = true;
    } else {
      const Dispersible* known = nullptr;
      for (const Dispersible& k : dispersible_keys())
        if (key == k.key) known = &k;
      if (!known)
        rd.fail(kv.first, path,
                "unknown key: not a numeric key of the scenario's truth model (dispersible: " +
                    list_of_keys() + ")");
      std::vector<double> value;
      if (nominal.IsDefined()) {
        if (nominal.IsScalar()) {
          value = {rd.number(nominal, key)};
        } else if (nominal.IsSequence() && nominal.size() > 0 && nominal[0].IsScalar()) {
          d.is_list = true;
          for (std::size_t j = 0; j < nominal.size(); ++j)
            value.push_back(rd.number(nominal[j], key + "[" + std::to_string(j) + "]"));
        } else {
          rd.fail(nominal, key, "is dispersed (" + path + ") but is not a number or a list of numbers");
        }
      } else {
        if (known->default_value.empty())
          rd.fail(kv.first, path,
                  "not in the scenario file, and it has no default: give its nominal value there");
        d.absent = true;
        value = known->default_value;
        d.is_list = value.size() > 1;
      }
      d.per_component = distributions(rd, spec, path, value);
    }
    out.keys.push_back(std::move(d));
  }
  return out;
}

Dispersions parse_dispersions(const std::string& yaml_text, const std::string& source) {
  return detail::parse_dispersions(detail::parse_yaml(yaml_text, source, "scenario"), source);
}

std::uint64_t run_seed(std::uint64_t campaign_seed, std::uint64_t index) {
  return stream_seed(campaign_seed, index);
}

DispersedScenario disperse(const std::string& yaml_text, const std::string& source,
                           const std::string& base_dir, const Dispersions& dispersions,
                           std::uint64_t campaign_seed, std::uint64_t index, ParseOptions options) {
  YAML::Node root = detail::parse_yaml(yaml_text, source, "scenario");
  DispersedScenario out;
  out.run_seed = run_seed(campaign_seed, index);
  for (const Dispersion& d : dispersions.keys) {
    RandomStream rng(stream_seed(out.run_seed, key_hash(d.key)));
    switch (d.form) {
      case Dispersion::Form::epoch_offset: {
        options.epoch_offset_s = control::sample(d.per_component[0], rng);
        out.applied.push_back({"epoch.offset_s", options.epoch_offset_s});
        break;
      }
      case Dispersion::Form::rotation: {
        Eigen::Vector4d q(0.0, 0.0, 0.0, 1.0);
        YAML::Node n = find(root, d.key);
        if (n.IsDefined())
          for (int j = 0; j < 4; ++j) q[j] = n[static_cast<std::size_t>(j)].as<double>();
        // R(q) = R(q_nominal) R(dq) (quaternion.hpp's product)
        const Quaternion turned = Quaternion(q).normalized() * control::random_rotation(d.rotation_rad, rng);
        YAML::Node seq(YAML::NodeType::Sequence);
        for (int j = 0; j < 4; ++j) {
          const double v = turned.coeffs()[j];
          seq.push_back(format_round_trip(v));
          out.applied.push_back({d.key + "[" + std::to_string(j) + "]", v});
        }
        YAML::Node at = make(root, d.key);
        at = seq;
        break;
      }
      case Dispersion::Form::inertia: {
        const Reader rd(source);
        const Inertia nominal(rd.mat3(find(root, d.key), d.key), d.key);
        const Inertia J = control::perturb_inertia(nominal, d.moment_sd_rel, d.axis_sd_rad, rng);
        const Eigen::Matrix3d M = J.matrix();
        YAML::Node rows(YAML::NodeType::Sequence);
        for (int i = 0; i < 3; ++i) {
          YAML::Node row(YAML::NodeType::Sequence);
          for (int j = 0; j < 3; ++j) row.push_back(format_round_trip(M(i, j)));
          rows.push_back(row);
        }
        for (int i = 0; i < 3; ++i)
          for (int j = i; j < 3; ++j)
            out.applied.push_back(
                {d.key + "[" + std::to_string(i) + "][" + std::to_string(j) + "]", M(i, j)});
        YAML::Node at = make(root, d.key);
        at = rows;
        break;
      }
      case Dispersion::Form::distribution: {
        std::vector<double> v;
        for (const control::Distribution& c : d.per_component) v.push_back(control::sample(c, rng));
        YAML::Node at = make(root, d.key);
        if (!d.is_list) {
          at = format_round_trip(v[0]);
          out.applied.push_back({d.key, v[0]});
        } else if (d.absent) {
          YAML::Node seq(YAML::NodeType::Sequence);
          for (const double x : v) seq.push_back(format_round_trip(x));
          at = seq;
        } else {
          for (std::size_t j = 0; j < v.size(); ++j) at[j] = format_round_trip(v[j]);
        }
        if (d.is_list)
          for (std::size_t j = 0; j < v.size(); ++j)
            out.applied.push_back({d.key + "[" + std::to_string(j) + "]", v[j]});
        break;
      }
    }
  }
  try {
    out.config = detail::parse_scenario_root(root, source, base_dir, options);
  } catch (const Error& e) {
    out.failure = e.what();
    return out;
  }
  out.config.scenario.seed = stream_seed(out.run_seed, key_hash("seed")) >> 11;  // 53 bits
  return out;
}

}  // namespace magadcs::io
