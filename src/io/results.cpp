#include "magadcs/io/results.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>

#include "magadcs/error.hpp"
#include "magadcs/io/scenario.hpp"

namespace magadcs::io {
namespace {

constexpr double kRad2Deg = 180.0 / M_PI;

// Shortest round-trip form (std::to_chars): the text reads back as the same double.
// (format_round_trip's form, written in place: no string per number on the row's path)
void put(std::string& o, double v) {
  char buf[32];  // 24 characters at most: "-2.2250738585072014e-308"
  buf[0] = ',';
  const auto r = std::to_chars(buf + 1, buf + sizeof buf, v);
  o.append(buf, r.ptr);
}

constexpr std::size_t kBlockBytes = 64 * 1024;

}  // namespace

std::string history_csv_header(bool estimate) {
  std::string h =
      "t_s,q1_bo,q2_bo,q3_bo,q4_bo,roll_deg,pitch_deg,yaw_deg,"
      "w1_bo_radps,w2_bo_radps,w3_bo_radps,w1_bi_radps,w2_bi_radps,w3_bi_radps,"
      "B1_body_nT,B2_body_nT,B3_body_nT,B1_orbit_nT,B2_orbit_nT,B3_orbit_nT,"
      "M1_cmd_Am2,M2_cmd_Am2,M3_cmd_Am2,M1_Am2,M2_Am2,M3_Am2,"
      "g1_gg_Nm,g2_gg_Nm,g3_gg_Nm,g1_mag_Nm,g2_mag_Nm,g3_mag_Nm,pointing_error_deg,body_axes_error_deg,"
      "g1_residual_Nm,g2_residual_Nm,g3_residual_Nm,g1_drag_Nm,g2_drag_Nm,g3_drag_Nm,g1_srp_Nm,g2_srp_Nm,g3_srp_Nm,"
      "density_kgpm3,sun_fraction,mode,Bm1_body_nT,Bm2_body_nT,Bm3_body_nT,duty1,duty2,duty3,coil_power_W,"
      "dBm1_nT,dBm2_nT,dBm3_nT";
  if (estimate)
    h += ",q1_bi_est,q2_bi_est,q3_bi_est,q4_bi_est,att_err1_deg,att_err2_deg,att_err3_deg,"
         "att_3sig1_deg,att_3sig2_deg,att_3sig3_deg,rate_err1_degps,rate_err2_degps,rate_err3_degps,"
         "bias_est1_degph,bias_est2_degph,bias_est3_degph,bias_err1_degph,bias_err2_degph,bias_err3_degph,"
         "bias_3sig1_degph,bias_3sig2_degph,bias_3sig3_degph,nees,vectors";
  h += '\n';
  return h;
}

std::size_t history_columns(bool estimate) { return estimate ? 80 : 56; }

void history_values(const sim::Sample& s, double* out) {
  std::size_t c = 0;
  const auto put1 = [&](double v) { out[c++] = v; };
  const auto put3 = [&](const Eigen::Vector3d& v, double scale = 1.0) {
    for (int k = 0; k < 3; ++k) put1(v[k] * scale);
  };
  put1(s.t_s);
  for (int k = 0; k < 4; ++k) put1(s.q_bo.coeffs()[k]);
  put3(s.euler123_rad, kRad2Deg);
  put3(s.w_bo_radps);
  put3(s.w_bi_radps);
  put3(s.B_body_T, 1e9);
  put3(s.B_orbit_T, 1e9);
  put3(s.M_cmd_Am2);
  put3(s.M_applied_Am2);
  put3(s.torque_gg_Nm);
  put3(s.torque_mag_Nm);
  put1(s.pointing_error_rad * kRad2Deg);
  put1(s.body_error_rad * kRad2Deg);
  put3(s.torque_residual_Nm);
  put3(s.torque_drag_Nm);
  put3(s.torque_srp_Nm);
  put1(s.density_kgpm3);
  put1(s.sun_fraction);
  put1(static_cast<double>(s.mode));
  put3(s.B_measured_body_T, 1e9);
  put3(s.duty);
  put1(s.coil_power_W);
  put3(s.B_measurement_error_T, 1e9);
  if (const auto& e = s.estimate) {
    constexpr double kRadps2Degph = kRad2Deg * 3600.0;
    for (int k = 0; k < 4; ++k) put1(e->q_bi_est.coeffs()[k]);
    put3(e->attitude_error_rad, kRad2Deg);
    put3(e->attitude_3sigma_rad, kRad2Deg);
    put3(e->rate_error_radps, kRad2Deg);
    put3(e->bias_est_radps, kRadps2Degph);
    put3(e->bias_error_radps, kRadps2Degph);
    put3(e->bias_3sigma_radps, kRadps2Degph);
    put1(e->nees);
    put1(static_cast<double>(e->vectors));
  }
  if (c != history_columns(s.estimate.has_value()))
    throw Error("internal: a history row has " + std::to_string(c) + " values, its header " +
                std::to_string(history_columns(s.estimate.has_value())) + " columns");
}

void append_history_row(std::string& o, const sim::Sample& s) {
  double v[80];
  history_values(s, v);
  const std::size_t n = history_columns(s.estimate.has_value());
  o += format_round_trip(v[0]);
  for (std::size_t i = 1; i < n; ++i) put(o, v[i]);  // integers (mode, vectors) print without a point
  o += '\n';
}

void write_history_csv(std::ostream& o, const sim::Result& r) {
  o << history_csv_header(!r.history.empty() && r.history.front().estimate.has_value());
  std::string block;
  for (const auto& s : r.history) {
    append_history_row(block, s);
    if (block.size() >= kBlockBytes) o << block, block.clear();
  }
  o << block;
}

std::string summary_json(const sim::Scenario& sc, const sim::Result& r, const std::string& controller) {
  const sim::Summary& s = r.summary;
  nlohmann::ordered_json j;
  j["scenario"] = sc.name;
  j["epoch"] = sc.epoch.iso();
  j["controller"] = controller;
  j["duration_s"] = s.final_time_s;
  j["stopped_by_settling"] = s.stopped_by_event;
  // from the equilibrium the controller holds, and of the body axes from the orbital axes
  // (the same for a diagonal inertia; attitude/equilibrium.hpp)
  j["final_pointing_error_deg"] = s.final_error_rad * kRad2Deg;
  j["final_body_axes_error_deg"] = s.final_body_error_rad * kRad2Deg;
  {
    const Equilibrium eq = sim::equilibrium(sc);
    j["equilibrium_q_bo"] = {eq.q_bo.coeffs()[0], eq.q_bo.coeffs()[1], eq.q_bo.coeffs()[2], eq.q_bo.coeffs()[3]};
    j["equilibrium_offset_deg"] = eq.offset_rad * kRad2Deg;
  }
  j["final_rate_bo_degps"] = s.final_rate_radps * kRad2Deg;
  if (s.settling_time_s) {
    j["settling_time_s"] = *s.settling_time_s;
  } else {
    j["settling_time_s"] = nullptr;
  }
  j["settling_threshold_deg"] = sc.settling.angle_rad * kRad2Deg;
  j["peak_moment_Am2"] = {s.peak_moment_Am2.x(), s.peak_moment_Am2.y(), s.peak_moment_Am2.z()};
  j["peak_moment_norm_Am2"] = s.peak_moment_norm_Am2;
  j["rms_moment_norm_Am2"] = s.rms_moment_norm_Am2;
  j["moment_squared_integral_A2m4s"] = s.moment_squared_integral;
  j["kinetic_energy_initial_J"] = s.initial_kinetic_energy_J;
  j["kinetic_energy_final_J"] = s.final_kinetic_energy_J;
  // the flight loop: the law's modes and their changes, the coils' power
  j["modes"] = s.modes;
  {
    auto name = [&](int m) {
      return m >= 0 && static_cast<std::size_t>(m) < s.modes.size() ? s.modes[static_cast<std::size_t>(m)]
                                                                      : std::to_string(m);
    };
    nlohmann::ordered_json changes = nlohmann::ordered_json::array();
    for (const sim::ModeChange& c : s.mode_changes) changes.push_back({{"t_s", c.t_s}, {"from", name(c.from)}, {"to", name(c.to)}});
    j["mode_changes"] = changes;
    nlohmann::ordered_json tm = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < s.time_in_mode_s.size() && i < s.modes.size(); ++i) tm[s.modes[i]] = s.time_in_mode_s[i];
    j["time_in_mode_s"] = tm;
  }
  j["detumble_time_s"] = s.detumble_time_s ? nlohmann::ordered_json(*s.detumble_time_s) : nlohmann::ordered_json(nullptr);
  if (s.residual_dipole_estimate_Am2) {
    const Eigen::Vector3d& m = *s.residual_dipole_estimate_Am2;
    j["residual_dipole_estimate_Am2"] = {m.x(), m.y(), m.z()};
  }
  j["coil_energy_J"] = s.coil_energy_J;
  j["mean_coil_power_W"] = s.mean_coil_power_W;
  j["peak_coil_power_W"] = s.peak_coil_power_W;
  j["integrator_steps"] = s.steps;
  j["rhs_evaluations"] = s.rhs_evaluations;
  j["wall_time_s"] = s.wall_time_s;
  return j.dump(2);
}

void check_results_folder(const std::string& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) throw Error("output folder: empty name");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw Error(dir + ": exists and is not a folder");
  // the nearest existing ancestor must be a folder (the missing ones are created)
  fs::path p = fs::absolute(fs::path(dir), ec).lexically_normal();
  while (!p.empty() && !fs::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
  if (!fs::is_directory(p, ec)) throw Error(dir + ": " + p.string() + " is not a folder");
}

ResultsWriter::ResultsWriter(const std::string& dir, const sim::Scenario& sc) : dir_(dir) {
  namespace fs = std::filesystem;
  check_scenario_name(sc.name);  // it goes into summary.json: refused before any file is written
  check_results_folder(dir);
  std::error_code ec;
  // the folders this writer creates, deepest first: an unfinished run removes them again
  for (fs::path p = fs::absolute(fs::path(dir), ec).lexically_normal(); !p.empty() && !fs::exists(p, ec);
       p = p.parent_path()) {
    created_.push_back(p.string());
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (ec) {
    remove_created();
    throw Error(dir + ": cannot create the output folder: " + ec.message());
  }
  partial_ = (fs::path(dir) / "history.csv.partial").string();
  fd_ = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const std::string why = std::strerror(errno);
    remove_created();
    throw Error(partial_ + ": cannot write: " + why);
  }
  buf_ = history_csv_header(sc.hardware.estimator.has_value());
  buf_.reserve(2 * kBlockBytes);
  last_write_ = std::chrono::steady_clock::now();
  write_block();
}

ResultsWriter::~ResultsWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!finished_) {  // a run that did not finish leaves nothing behind
    ::unlink(partial_.c_str());
    remove_created();
  }
}

void ResultsWriter::remove_created() noexcept {
  std::error_code ec;
  for (const std::string& d : created_) std::filesystem::remove(d, ec);  // only if empty
}

void ResultsWriter::add(const sim::Sample& s) {
  append_history_row(buf_, s);
  ++rows_;
  // whole rows, in blocks of 64 KiB and at least once a second: a run killed on the way leaves
  // the rows written so far, each complete, in history.csv.partial
  if (buf_.size() >= kBlockBytes || std::chrono::steady_clock::now() - last_write_ > std::chrono::seconds(1))
    write_block();
}

void ResultsWriter::write_block() {
  const char* p = buf_.data();
  std::size_t n = buf_.size();
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw Error(partial_ + ": write failed: " + std::strerror(errno));
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  buf_.clear();
  last_write_ = std::chrono::steady_clock::now();
}

void ResultsWriter::finish(const sim::Scenario& sc, const sim::Result& r, const std::string& controller) {
  namespace fs = std::filesystem;
  if (finished_ || fd_ < 0) throw Error(dir_ + ": results already finished");
  const std::string summary = summary_json(sc, r, controller);
  write_block();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw Error(partial_ + ": write failed: " + std::strerror(errno));
  const fs::path summ = fs::path(dir_) / "summary.json";
  const fs::path summ_tmp = fs::path(dir_) / ".summary.json.tmp";
  std::error_code ec;
  {
    std::ofstream f(summ_tmp);
    if (f) f << summary << "\n";
    f.close();
    if (!f) {
      fs::remove(summ_tmp, ec);
      throw Error(summ_tmp.string() + ": cannot write");
    }
  }
  fs::rename(partial_, fs::path(dir_) / "history.csv", ec);
  if (!ec) fs::rename(summ_tmp, summ, ec);
  if (ec) {
    fs::remove(summ_tmp, ec);
    throw Error(dir_ + ": cannot move results into place: " + ec.message());
  }
  finished_ = true;
}

void write_results(const std::string& dir, const sim::Scenario& sc, const sim::Result& r,
                   const std::string& controller) {
  ResultsWriter w(dir, sc);
  for (const sim::Sample& s : r.history) w.add(s);
  w.finish(sc, r, controller);
}

}  // namespace magadcs::io
