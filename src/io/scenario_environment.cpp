// The scenario file's spacecraft.surface, orbit.tle and environment sections (docs/scenario.md).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "magadcs/error.hpp"
#include "magadcs/orbit/tle.hpp"
#include "scenario_sections.hpp"

namespace magadcs::io::detail {

// spacecraft.surface: a list of plates, or a box {size_m, com_offset_m, cd, specular, diffuse}.
std::vector<env::Plate> read_surface(const Reader& rd, const YAML::Node& n) {
  const std::string path = "spacecraft.surface";
  std::vector<env::Plate> plates;
  const auto optics = [&](const YAML::Node& m, const std::string& p, double& cd, double& spec, double& diff) {
    cd = rd.number_or(m, p, "cd", 2.2);
    spec = rd.number_or(m, p, "specular", 0.0);
    diff = rd.number_or(m, p, "diffuse", 0.0);
  };
  if (n.IsMap()) {
    rd.keys(n, path, {"box"});
    const YAML::Node b = rd.required(n, path, "box");
    const std::string bp = path + ".box";
    rd.keys(b, bp, {"size_m", "com_offset_m", "cd", "specular", "diffuse"});
    const Eigen::Vector3d size = rd.vec3(rd.required(b, bp, "size_m"), bp + ".size_m");
    for (int i = 0; i < 3; ++i)
      if (!(size[i] > 0.0)) rd.fail(b["size_m"], bp + ".size_m", "the box's sides must be positive");
    const Eigen::Vector3d off = b["com_offset_m"].IsDefined()
                                    ? rd.vec3(b["com_offset_m"], bp + ".com_offset_m")
                                    : Eigen::Vector3d::Zero();
    double cd = 0.0, spec = 0.0, diff = 0.0;
    optics(b, bp, cd, spec, diff);
    try {
      plates = env::box_plates(size.x(), size.y(), size.z(), off, cd, spec, diff);
      env::validate_plates(plates);
    } catch (const Error& e) {
      rd.fail(b, bp, e.what());
    }
    return plates;
  }
  if (!n.IsSequence() || n.size() == 0)
    rd.fail(n, path,
            "expected a list of plates {area_m2, normal, cp_m, cd, specular, diffuse} or {box: ...}");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node m = n[i];
    const std::string pp = path + "[" + std::to_string(i) + "]";
    rd.keys(m, pp, {"area_m2", "normal", "cp_m", "cd", "specular", "diffuse"});
    env::Plate pl;
    pl.area_m2 = rd.positive(rd.required(m, pp, "area_m2"), pp + ".area_m2");
    pl.normal_body = rd.vec3(rd.required(m, pp, "normal"), pp + ".normal");
    if (std::abs(pl.normal_body.norm() - 1.0) > 1e-9)
      rd.fail(m["normal"], pp + ".normal",
              "must be a unit vector (its norm is " + std::to_string(pl.normal_body.norm()) + ")");
    pl.cp_body_m = rd.vec3(rd.required(m, pp, "cp_m"), pp + ".cp_m");
    optics(m, pp, pl.cd, pl.specular, pl.diffuse);
    try {
      env::validate_plates(std::span<const env::Plate>(&pl, 1));
    } catch (const Error& e) {
      rd.fail(m, pp, e.what());
    }
    plates.push_back(pl);
  }
  return plates;
}

// orbit.tle: the two or three lines of a set (a YAML block scalar), or {file, catalog | name}
// for a TLE file or a CelesTrak OMM file (.csv, .json) that may hold many sets.
orbit::Tle read_tle(const Reader& rd, const YAML::Node& n, const std::string& base_dir) {
  const std::string path = "orbit.tle";
  std::vector<orbit::Tle> sets;
  if (n.IsScalar()) {
    // the block's first line is the one after the key (yaml-cpp marks the scalar's start)
    const int line = n.Mark().line + 1;
    sets = orbit::parse_tle_text(n.Scalar(), rd.source() + ":" + std::to_string(line) + ": " + path);
    if (sets.size() != 1) rd.fail(n, path, "expected one element set, found " + std::to_string(sets.size()));
    return sets.front();
  }
  rd.keys(n, path, {"file", "catalog", "name"});
  std::string file = rd.text(rd.required(n, path, "file"), path + ".file");
  const std::filesystem::path fp(file);
  if (fp.is_relative()) file = (std::filesystem::path(base_dir) / fp).string();
  if (std::filesystem::is_directory(file))
    rd.fail(n["file"], path + ".file", "'" + file + "' is a folder, not a file");
  const std::string ext = fp.extension().string();
  sets = ext == ".json"  ? orbit::parse_omm_json_file(file)
         : ext == ".csv" ? orbit::parse_omm_csv_file(file)
                         : orbit::parse_tle_file(file);
  std::vector<orbit::Tle> pick;
  if (n["catalog"].IsDefined()) {
    const double c = rd.number(n["catalog"], path + ".catalog");
    for (const auto& t : sets)
      if (t.catalog_number == c) pick.push_back(t);
  } else if (n["name"].IsDefined()) {
    const std::string want = rd.text(n["name"], path + ".name");
    for (const auto& t : sets)
      if (t.name == want) pick.push_back(t);
  } else {
    pick = sets;
  }
  if (pick.empty()) rd.fail(n, path, "no element set in '" + file + "' matches");
  if (pick.size() > 1)
    rd.fail(n, path,
            std::to_string(pick.size()) + " element sets in '" + file +
                "' match: choose one with catalog or name");
  return pick.front();
}

// environment: {atmosphere: {model, f107_sfu, cos_exponent, above_top}, srp, eclipses, sun_step_s}
sim::Environment read_environment(const Reader& rd, const YAML::Node& n) {
  sim::Environment env;
  rd.keys(n, "environment", {"atmosphere", "srp", "eclipses", "sun_step_s"});
  env.shadow = sim::ShadowModel::conical;  // with an environment section, eclipses are on unless said
  if (n["atmosphere"].IsDefined()) {
    const YAML::Node a = n["atmosphere"];
    rd.keys(a, "environment.atmosphere", {"model", "f107_sfu", "cos_exponent", "above_top"});
    const std::string m =
        rd.choice(rd.required(a, "environment.atmosphere", "model"), "environment.atmosphere.model",
                  {"none", "exponential", "harris-priester"});
    env.atmosphere = m == "none"          ? sim::AtmosphereModel::none
                     : m == "exponential" ? sim::AtmosphereModel::exponential
                                          : sim::AtmosphereModel::harris_priester;
    if (a["f107_sfu"].IsDefined()) {
      if (env.atmosphere != sim::AtmosphereModel::harris_priester)
        rd.fail(a["f107_sfu"], "environment.atmosphere.f107_sfu",
                "only the harris-priester model takes the solar flux");
      const double f = rd.number(a["f107_sfu"], "environment.atmosphere.f107_sfu");
      if (!(f >= env::HarrisPriester::kMinSolarFlux_sfu && f <= env::HarrisPriester::kMaxSolarFlux_sfu))
        rd.fail(a["f107_sfu"], "environment.atmosphere.f107_sfu",
                "must be in [65, 275] sfu (the fits' range)");
      env.f107_sfu = f;
    }
    if (a["cos_exponent"].IsDefined()) {
      env.hp_cos_exponent = rd.number(a["cos_exponent"], "environment.atmosphere.cos_exponent");
      if (!(env.hp_cos_exponent >= 1.0 && env.hp_cos_exponent <= 12.0))
        rd.fail(a["cos_exponent"], "environment.atmosphere.cos_exponent",
                "must be in [1, 12] (2 low inclination, 6 polar)");
    }
    if (a["above_top"].IsDefined()) {
      const std::string t =
          rd.choice(a["above_top"], "environment.atmosphere.above_top", {"error", "clamp", "zero"});
      env.above_top = t == "error"   ? env::AboveTop::error
                      : t == "clamp" ? env::AboveTop::clamp
                                     : env::AboveTop::zero;
    }
  }
  if (n["srp"].IsDefined()) env.srp = rd.boolean(n["srp"], "environment.srp");
  if (n["eclipses"].IsDefined()) {
    const std::string e =
        rd.choice(n["eclipses"], "environment.eclipses", {"none", "cylindrical", "conical"});
    env.shadow = e == "none"          ? sim::ShadowModel::none
                 : e == "cylindrical" ? sim::ShadowModel::cylindrical
                                      : sim::ShadowModel::conical;
  }
  if (n["sun_step_s"].IsDefined()) {
    env.sun_step_s = rd.positive(n["sun_step_s"], "environment.sun_step_s");
    if (env.sun_step_s > 86400.0)
      rd.fail(n["sun_step_s"], "environment.sun_step_s", "must be at most 86400 s");
  }
  return env;
}

}  // namespace magadcs::io::detail
