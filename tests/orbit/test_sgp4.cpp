// SGP4/SDP4 against Vallado's verification set and python3-sgp4, its error codes and API, and
// the TEME rotations against Vallado's worked example and their defining properties.
//
// References:
//   - SGP4-VER.TLE and tcppver.out (Vallado, Crawford, Hujsak and Kelso, "Revisiting
//     Spacetrack Report #3", AIAA 2006-6753; the files as Debian's python3-sgp4 ships them),
//     read from the installed package; the test skips with a message where they are absent.
//   - python3-sgp4 (`from sgp4.api import Satrec, WGS72`), run through
//     tests/orbit/sgp4_reference.py for the error codes of the verification and for random
//     times on 20 of its element sets.
//
// Tolerances. Against tcppver.out: position 1e-6 km (the file prints 1e-8 km) and velocity
// 1e-9 km/s, which is the file's printed precision (%12.9f): the rounding of the printed
// value alone can be 5e-10 km/s, so the bound leaves 5e-10 km/s for the difference of the
// two programs. Against python3-sgp4 (full doubles): 1e-6 km and 1e-9 km/s. Both programs
// evaluate the same expressions in double precision; their differences come from the order of
// operations and the epoch's rounding (python3-sgp4 forms the epoch from a Julian date near
// 2.45e6, 5e-10 day steps) and are 1e-12 .. 1e-9 km (measured values are printed).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "magadcs/error.hpp"
#include "magadcs/field/geodesy.hpp"
#include "magadcs/orbit/sgp4.hpp"
#include "magadcs/orbit/teme.hpp"
#include "magadcs/orbit/tle.hpp"
#include "support.hpp"

namespace magadcs::orbit {
namespace {

constexpr double kPosTolKm = 1e-6;
constexpr double kVelTolKmps = 1e-9;
constexpr double kArcsec = M_PI / (180.0 * 3600.0);

std::string script() {
  return "/usr/bin/python3 '" + test::source_path("tests/orbit/sgp4_reference.py") + "'";
}

bool have_python_sgp4() { return std::system("/usr/bin/python3 -c 'import sgp4.api' >/dev/null 2>&1") == 0; }

#define MAGADCS_REQUIRE_PYTHON_SGP4()                                                            \
  do {                                                                                           \
    if (!have_python_sgp4())                                                                     \
      GTEST_SKIP() << "/usr/bin/python3 with the sgp4 package (Debian python3-sgp4) is missing"; \
  } while (0)

// The directory of the installed sgp4 package (SGP4-VER.TLE, tcppver.out).
std::string sgp4_package_dir() {
  int status = 0;
  std::string out = test::run_command(script() + " package-dir 2>/dev/null", &status);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  if (status != 0 || out.empty()) return "/usr/lib/python3/dist-packages/sgp4";
  return out;
}

nlohmann::json run_reference(const std::string& args) {
  int status = 0;
  const std::string out = test::run_command(script() + " " + args, &status);
  if (status != 0)
    throw Error("sgp4_reference.py " + args + " failed (status " + std::to_string(status) + ")");
  return nlohmann::json::parse(out);
}

// One element set of SGP4-VER.TLE with the start, stop and step (minutes) that follow
// column 69 of its line 2. The test harness cuts those columns off before parsing.
struct VerificationSet {
  Tle tle;
  double start = 0.0;
  double stop = 0.0;
  double step = 0.0;
  bool checksum_error = false;
};

std::vector<VerificationSet> read_verification_tles(const std::string& path,
                                                    std::vector<std::string>* checksum_msgs) {
  std::ifstream f(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(f, l);) lines.push_back(l);
  std::vector<VerificationSet> out;
  for (std::size_t k = 0; k + 1 < lines.size(); ++k) {
    if (lines[k].empty() || lines[k][0] != '1') continue;
    const std::string l1 = lines[k].substr(0, 69);
    const std::string l2 = lines[k + 1].substr(0, 69);
    VerificationSet v;
    if (std::sscanf(lines[k + 1].c_str() + 69, "%lf %lf %lf", &v.start, &v.stop, &v.step) != 3)
      throw Error(path + ":" + std::to_string(k + 2) + ": no start/stop/step after column 69");
    const int line_no = static_cast<int>(k + 1);
    try {
      v.tle = parse_tle(l1, l2, path, line_no);
    } catch (const Error& e) {
      // some verification cases carry wrong checksums on purpose (the file's own comments);
      // they are read with the check off, everything else must parse as is
      const std::string msg = e.what();
      if (msg.find("checksum (column 69)") == std::string::npos) throw;
      checksum_msgs->push_back(msg);
      TleParseOptions off;
      off.verify_checksum = false;
      v.tle = parse_tle(l1, l2, path, line_no, off);
      v.checksum_error = true;
    }
    out.push_back(v);
    ++k;
  }
  return out;
}

struct Row {
  double t_min;
  Eigen::Vector3d r_km;
  Eigen::Vector3d v_kmps;
};
struct Block {
  int satnum;
  std::vector<Row> rows;
};

std::vector<Block> read_tcppver(const std::string& path) {
  std::ifstream f(path);
  std::vector<Block> out;
  for (std::string l; std::getline(f, l);) {
    int num = 0;
    char xx[3] = {0, 0, 0};
    if (l.find("xx") != std::string::npos && std::sscanf(l.c_str(), "%d %2s", &num, xx) == 2) {
      out.push_back({num, {}});
      continue;
    }
    Row r{};
    if (std::sscanf(l.c_str(), "%lf %lf %lf %lf %lf %lf %lf", &r.t_min, &r.r_km.x(), &r.r_km.y(), &r.r_km.z(),
                    &r.v_kmps.x(), &r.v_kmps.y(), &r.v_kmps.z()) == 7) {
      if (out.empty()) throw Error(path + ": data before the first case");
      out.back().rows.push_back(r);
    }
  }
  return out;
}

// The times of Vallado's test driver (testcpp, as python3-sgp4's tests emulate it): 0, then
// start, start + step, ... while <= stop, and stop itself when the last step overshoots it.
std::vector<double> driver_times(double start, double stop, double step) {
  std::vector<double> ts{0.0};
  double t = start;
  while (t <= stop) {
    if (!(t == 0.0 && start == 0.0)) ts.push_back(t);
    t += step;
  }
  if (t - stop < step - 1e-6) ts.push_back(stop);
  return ts;
}

Sgp4Options no_throw() {
  Sgp4Options o;
  o.throw_on_init_error = false;
  return o;
}

// ---------------------------------------------------------------------------------------------
// Acceptance 1: every case and every time of tcppver.out

TEST(Sgp4Verification, EveryCaseAndTimeOfTcppver) {
  MAGADCS_REQUIRE_PYTHON_SGP4();
  const std::string dir = sgp4_package_dir();
  const std::string tle_path = dir + "/SGP4-VER.TLE";
  const std::string out_path = dir + "/tcppver.out";
  MAGADCS_REQUIRE_FILE(tle_path);
  MAGADCS_REQUIRE_FILE(out_path);

  std::vector<std::string> checksum_msgs;
  const auto sets = read_verification_tles(tle_path, &checksum_msgs);
  const auto blocks = read_tcppver(out_path);
  const nlohmann::json py = run_reference("verification");
  ASSERT_EQ(sets.size(), blocks.size());
  ASSERT_EQ(sets.size(), py.size());
  for (const auto& m : checksum_msgs)
    std::printf("[ note     ] %s (read with the checksum off)\n", m.c_str());
  // the file's comments say 33333 (both lines), 33334 and 33335 (line 1) carry bad checksums
  for (const auto& s : sets) {
    if (s.checksum_error) {
      EXPECT_TRUE(s.tle.catalog_number >= 33333 && s.tle.catalog_number <= 33335);
    }
  }

  double max_dr = 0.0;
  double max_dv = 0.0;
  std::string worst_r;
  std::string worst_v;
  int n_rows = 0;
  int n_error_cases = 0;
  const Block* previous = nullptr;
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const VerificationSet& s = sets[k];
    const Block& b = blocks[k];
    const nlohmann::json& ref = py[k];
    SCOPED_TRACE("catalog number " + std::to_string(s.tle.catalog_number));
    ASSERT_EQ(b.satnum, s.tle.catalog_number);
    ASSERT_EQ(ref.at("satnum").get<int>(), s.tle.catalog_number);
    ASSERT_FALSE(b.rows.empty());
    const Sgp4 sat(s.tle, no_throw());

    const int py_init = ref.at("init_error").get<int>();
    EXPECT_EQ(static_cast<int>(sat.init_error()), py_init);
    if (py_init != 0) {
      // The driver prints the vectors it last had: tcppver.out repeats the previous case's
      // last line at t = 0.
      ++n_error_cases;
      std::printf(
          "[ measured ] %5d: initialisation error %d (python3-sgp4 %d); tcppver.out repeats the previous "
          "case's last state\n",
          s.tle.catalog_number, static_cast<int>(sat.init_error()), py_init);
      ASSERT_EQ(b.rows.size(), 1u);
      ASSERT_NE(previous, nullptr);
      EXPECT_EQ(b.rows[0].r_km, previous->rows.back().r_km);
      EXPECT_TRUE(sat.propagate(0.0).r_teme_m.array().isNaN().all());
      previous = &b;
      continue;
    }

    // the times the driver runs, cut where python3-sgp4 (and the driver) stop at an error
    std::vector<double> times = driver_times(s.start, s.stop, s.step);
    double t_stop = std::numeric_limits<double>::quiet_NaN();
    int code_stop = 0;
    if (!ref.at("stop").is_null()) {
      t_stop = ref["stop"][0].get<double>();
      code_stop = ref["stop"][1].get<int>();
      const auto it =
          std::find_if(times.begin(), times.end(), [&](double t) { return std::fabs(t - t_stop) < 1e-6; });
      ASSERT_NE(it, times.end());
      times.erase(it, times.end());
    }
    ASSERT_EQ(b.rows.size(), times.size()) << "tcppver.out rows vs driver times";
    for (std::size_t j = 0; j < b.rows.size(); ++j) {
      const Row& row = b.rows[j];
      EXPECT_NEAR(row.t_min, times[j], 1e-6);
      const Sgp4State st = sat.propagate(row.t_min);
      EXPECT_EQ(st.error, Sgp4Error::ok) << "t = " << row.t_min;
      const double dr = (st.r_teme_m / 1e3 - row.r_km).norm();
      const double dv = (st.v_teme_mps / 1e3 - row.v_kmps).norm();
      EXPECT_LE(dr, kPosTolKm) << "t = " << row.t_min;
      EXPECT_LE(dv, kVelTolKmps) << "t = " << row.t_min;
      if (dr > max_dr) {
        max_dr = dr;
        worst_r = std::to_string(s.tle.catalog_number) + " at t = " + std::to_string(row.t_min);
      }
      if (dv > max_dv) {
        max_dv = dv;
        worst_v = std::to_string(s.tle.catalog_number) + " at t = " + std::to_string(row.t_min);
      }
      ++n_rows;
    }
    if (code_stop != 0) {
      ++n_error_cases;
      const Sgp4State st = sat.propagate(t_stop);
      EXPECT_EQ(static_cast<int>(st.error), code_stop) << "at t = " << t_stop;
      std::printf(
          "[ measured ] %5d: error %d at t = %.7f min (python3-sgp4 %d); tcppver.out stops at %.7f min\n",
          s.tle.catalog_number, static_cast<int>(st.error), t_stop, code_stop, b.rows.back().t_min);
    }
    previous = &b;
  }
  std::printf(
      "[ measured ] tcppver.out: %zu cases, %d times, %d ending in an error code: max |dr| = %.3g km (%s), "
      "max |dv| = %.3g km/s (%s)\n",
      sets.size(), n_rows, n_error_cases, max_dr, worst_r.c_str(), max_dv, worst_v.c_str());
}

// ---------------------------------------------------------------------------------------------
// Acceptance 2: 1000 random times on each of 20 element sets against python3-sgp4

// Drag can only shrink an orbit, and slowly; when the drag polynomials of the theory (tempa,
// templ: 1 - C1 t - D2 t^2 - ..., up to t^5) are extrapolated past their root, the mean
// semi-major axis collapses to zero or blows up. That happens to 29141 (SL-14 deb, B* =
// 0.135, decayed within 440 min of epoch) over most of the +-5 days: "orbits" out to 1e9 km
// with mean anomalies of 1e7 rad, or a satellite at 3000 km from the centre moving at 22000
// km/s, where the two programs agree only to the rounding of those numbers (measured 3.5e-8
// relative). A sample is inside the theory's domain when the osculating semi-major axis of
// python3-sgp4's state, 1 / (2/r - v^2/mu), lies within a factor of 2 of the epoch mean
// semi-major axis; inside it (decayed, code 6, samples included) the bounds are kPosTolKm and
// kVelTolKmps; outside it kBeyondRelTol relative, and the codes agree everywhere.
constexpr double kBeyondRelTol = 1e-6;

bool inside_domain(const Tle& t, const Eigen::Vector3d& r_km, const Eigen::Vector3d& v_kmps) {
  const double mu = 398600.8;  // WGS-72 [km^3/s^2]
  const double a0_km = std::cbrt(mu / (t.mean_motion_radps * t.mean_motion_radps));
  const double inv_a = 2.0 / r_km.norm() - v_kmps.squaredNorm() / mu;  // 1 / a [1/km]
  return inv_a > 0.0 && 1.0 / inv_a > 0.5 * a0_km && 1.0 / inv_a < 2.0 * a0_km;
}

struct Comparison {
  double max_dr_km = 0.0;
  double max_dv_kmps = 0.0;
  double max_rel_beyond = 0.0;  // relative, samples outside the theory's domain
  int samples = 0;
  int beyond = 0;
  std::map<int, int> codes;          // code -> count
  std::map<int, int> beyond_by_set;  // catalog number -> samples outside the domain
};

Comparison compare_with_python(const nlohmann::json& ref, const Sgp4Options& base) {
  Comparison c;
  for (const auto& rc : ref) {
    const int num = rc.at("satnum").get<int>();
    SCOPED_TRACE("catalog number " + std::to_string(num));
    const Tle tle = parse_tle(rc.at("line1").get<std::string>(), rc.at("line2").get<std::string>());
    Sgp4Options o = base;
    o.throw_on_init_error = false;
    const Sgp4 sat(tle, o);
    EXPECT_EQ(sat.init_error(), Sgp4Error::ok);
    for (const auto& smp : rc.at("samples")) {
      const double t = smp[0].get<double>();
      const int code = smp[1].get<int>();
      const Sgp4State st = sat.propagate(t);
      EXPECT_EQ(static_cast<int>(st.error), code) << "t = " << t;
      ++c.codes[code];
      ++c.samples;
      if (smp[2].is_null()) {
        EXPECT_TRUE(st.r_teme_m.array().isNaN().all()) << "t = " << t;
        continue;
      }
      const Eigen::Vector3d r(smp[2].get<double>(), smp[3].get<double>(), smp[4].get<double>());
      const Eigen::Vector3d v(smp[5].get<double>(), smp[6].get<double>(), smp[7].get<double>());
      const double dr = (st.r_teme_m / 1e3 - r).norm();
      const double dv = (st.v_teme_mps / 1e3 - v).norm();
      if (!inside_domain(tle, r, v)) {
        ++c.beyond;
        ++c.beyond_by_set[num];
        const double rel = std::max(dr / r.norm(), dv / v.norm());
        EXPECT_LE(rel, kBeyondRelTol) << "t = " << t << ", |r| = " << r.norm() << " km";
        c.max_rel_beyond = std::max(c.max_rel_beyond, rel);
        continue;
      }
      EXPECT_LE(dr, kPosTolKm) << "t = " << t;
      EXPECT_LE(dv, kVelTolKmps) << "t = " << t;
      c.max_dr_km = std::max(c.max_dr_km, dr);
      c.max_dv_kmps = std::max(c.max_dv_kmps, dv);
    }
  }
  return c;
}

std::string codes_text(const Comparison& c) {
  std::string s;
  for (const auto& [code, n] : c.codes) s += " code " + std::to_string(code) + ": " + std::to_string(n) + ";";
  char buf[160];
  std::snprintf(buf, sizeof buf,
                " %d samples outside the theory's domain (max relative difference %.3g):", c.beyond,
                c.max_rel_beyond);
  s += buf;
  for (const auto& [num, n] : c.beyond_by_set) s += " " + std::to_string(num) + " x " + std::to_string(n);
  return s;
}

TEST(Sgp4Python, ThousandRandomTimesOnTwentyElementSets) {
  MAGADCS_REQUIRE_PYTHON_SGP4();
  MAGADCS_REQUIRE_FILE(sgp4_package_dir() + "/SGP4-VER.TLE");
  const nlohmann::json ref = run_reference("random 20240601 1000 wgs72 i");
  ASSERT_EQ(ref.size(), 20u);
  const Comparison c = compare_with_python(ref, Sgp4Options{});
  EXPECT_EQ(c.samples, 20000);
  std::printf(
      "[ measured ] python3-sgp4 WGS72 'i', 20 sets x 1000 times in +-5 days: max |dr| = %.3g km, max |dv| = "
      "%.3g km/s;%s\n",
      c.max_dr_km, c.max_dv_kmps, codes_text(c).c_str());
}

TEST(Sgp4Python, Wgs84AndAfspcMode) {
  MAGADCS_REQUIRE_PYTHON_SGP4();
  MAGADCS_REQUIRE_FILE(sgp4_package_dir() + "/SGP4-VER.TLE");
  Sgp4Options wgs84;
  wgs84.gravity = Sgp4Gravity::wgs84;
  const Comparison a = compare_with_python(run_reference("random 7 100 wgs84 i"), wgs84);
  std::printf(
      "[ measured ] python3-sgp4 WGS84 'i', 20 sets x 100 times: max |dr| = %.3g km, max |dv| = %.3g "
      "km/s;%s\n",
      a.max_dr_km, a.max_dv_kmps, codes_text(a).c_str());
  Sgp4Options afspc;
  afspc.opsmode = Sgp4OpsMode::afspc;
  const Comparison b = compare_with_python(run_reference("random 8 100 wgs72 a"), afspc);
  std::printf(
      "[ measured ] python3-sgp4 WGS72 'a', 20 sets x 100 times: max |dr| = %.3g km, max |dv| = %.3g "
      "km/s;%s\n",
      b.max_dr_km, b.max_dv_kmps, codes_text(b).c_str());
}

// ---------------------------------------------------------------------------------------------
// API, error codes, speed

// Vanguard 1 (the first element set of SGP4-VER.TLE, AIAA 2006-6753).
const std::string kL1 = "1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753";
const std::string kL2 = "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667";

TEST(Sgp4Api, EpochAndUnits) {
  const Tle tle = parse_tle(kL1, kL2);
  const Sgp4 sat(tle);
  EXPECT_FALSE(sat.deep_space());
  EXPECT_EQ(sat.init_error(), Sgp4Error::ok);
  EXPECT_FALSE(sat.suborbital_at_epoch());
  // at(epoch + 90 min) is propagate(90): the minutes from the UTC Julian dates
  const Sgp4State a = sat.at(tle.epoch.plus_seconds(5400.0));
  const Sgp4State b = sat.propagate(90.0);
  EXPECT_NEAR(sat.minutes_since_epoch(tle.epoch.plus_seconds(5400.0)), 90.0, 1e-9);
  EXPECT_LT((a.r_teme_m - b.r_teme_m).norm(), 1e-4);  // 1e-9 min of a ~7 km/s motion
  // SI: |r| of Vanguard 1 lies between its perigee and apogee radii (about 7030 and 10240 km)
  for (double t = 0.0; t < 200.0; t += 7.0) {
    const double r = sat.propagate(t).r_teme_m.norm();
    EXPECT_GT(r, 6.9e6);
    EXPECT_LT(r, 1.04e7);
  }
  // The theory's velocity is its own expression, not the derivative of its position: the
  // short-period corrections to the node, inclination and argument of latitude enter the
  // position but not the velocity, so the two differ by O(J2 v) (python3-sgp4 gives the same
  // 1.02 m/s here at t = 50 min). A unit slip (km/s, er/min) would be off by km/s.
  const double h_min = 1e-3 / 60.0;
  const Eigen::Vector3d dr =
      (sat.propagate(50.0 + h_min).r_teme_m - sat.propagate(50.0 - h_min).r_teme_m) / (2.0 * h_min * 60.0);
  const double fd_mps = (dr - sat.propagate(50.0).v_teme_mps).norm();
  std::printf("[ measured ] |dr/dt (central difference) - v| at t = 50 min: %.3g m/s\n", fd_mps);
  EXPECT_LT(fd_mps, 5.0);
  // NaN time: NaN state, code 2
  const Sgp4State n = sat.propagate(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(n.error, Sgp4Error::mean_motion);
  EXPECT_TRUE(n.r_teme_m.array().isNaN().all());
}

TEST(Sgp4Api, InitialisationErrors) {
  Tle bad = parse_tle(kL1, kL2);
  bad.mean_motion_radps = -1e-3;
  const std::string init_msg =
      "Sgp4: element set of catalog number 5: initialisation error 2 (mean motion not positive)";
  EXPECT_EQ(test::expect_error([&] { const Sgp4 s(bad); }, std::string_view(init_msg)), init_msg);
  const Sgp4 quiet(bad, no_throw());
  EXPECT_EQ(quiet.init_error(), Sgp4Error::mean_motion);
  EXPECT_EQ(quiet.propagate(10.0).error, Sgp4Error::mean_motion);
  EXPECT_TRUE(quiet.propagate(10.0).r_teme_m.array().isNaN().all());

  Tle hyperbolic = parse_tle(kL1, kL2);
  hyperbolic.eccentricity = 1.2;
  EXPECT_EQ(Sgp4(hyperbolic, no_throw()).init_error(), Sgp4Error::mean_eccentricity);
  Tle inside = parse_tle(kL1, kL2);
  inside.eccentricity = 0.0;
  inside.mean_motion_radps = 18.5 * 2.0 * M_PI / 86400.0;  // a = 0.93 earth radii
  EXPECT_EQ(Sgp4(inside, no_throw()).init_error(), Sgp4Error::mean_eccentricity);
  Tle nan = parse_tle(kL1, kL2);
  nan.inclination_rad = std::numeric_limits<double>::quiet_NaN();
  test::expect_error([&] { Sgp4{nan}; }, {"element set 5", "non-finite element"});

  // a perigee below the surface at epoch is a warning, not an error (code 5 is retired)
  Tle low = parse_tle(kL1, kL2);
  low.eccentricity = 0.35;  // a = 8700 km, perigee 5660 km
  const Sgp4 sub(low, no_throw());
  EXPECT_TRUE(sub.suborbital_at_epoch());
  EXPECT_EQ(sub.init_error(), Sgp4Error::decayed);  // the radius at epoch is below 1 earth radius
  EXPECT_EQ(sgp4_error_message(Sgp4Error::decayed), "satellite decayed (radius below 1 earth radius)");
}

TEST(Sgp4Api, SpeedPerCall) {
  struct Case {
    const char* what;
    std::string l1, l2;
  };
  // a LEO with full drag terms (STR#3's SGP4 example), Vanguard, and deep space: Molniya
  // (12-hour resonance, integrated from epoch), an unresonant deep-space orbit and GEO
  const std::vector<Case> cases = {
      {"near-Earth (88888, STR#3 SGP4 example)",
       "1 88888U          80275.98708465  .00073094  13844-3  66816-4 0    87",
       "2 88888  72.8435 115.9689 0086731  52.6988 110.5714 16.05824518  1058"},
      {"near-Earth (Vanguard 1)", kL1, kL2},
      {"deep space, 12 h resonance (Molniya 2-14), |t| <= 1 day",
       "1 08195U 75081A   06176.33215444  .00000099  00000-0  11873-3 0   813",
       "2 08195  64.1586 279.0717 6877146 264.7651  20.2257  2.00491383225656"},
      {"deep space, no resonance (STR#3 SDP4 example)",
       "1 11801U          80230.29629788  .01431103  00000-0  14311-1      13",
       "2 11801  46.7916 230.4354 7318036  47.4722  10.4117  2.28537848    13"},
  };
  for (const Case& c : cases) {
    TleParseOptions o;
    const Sgp4 sat(parse_tle(c.l1, c.l2, "TLE", 1, o));
    const int n = 200000;
    double sink = 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; ++k) {
      const Sgp4State s = sat.propagate(-1440.0 + 2880.0 * k / n);
      sink += s.r_teme_m.x();
    }
    const auto t1 = std::chrono::steady_clock::now();
    const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / n;
    std::printf("[ measured ] %s: %.0f ns per propagate (checksum %.3g)\n", c.what, ns, sink);
    EXPECT_LT(ns, 1e5);  // loose: sanitizer and debug builds are much slower
  }
}

// ---------------------------------------------------------------------------------------------
// TEME rotations

// Vallado, Fundamentals of Astrodynamics and Applications, 4th ed. (2013), Example 3-15 and
// Table 3-6 (also Vallado's TEME test program exsgp4_teme): at 2004-04-06 07:51:28.386009 UTC,
// dUT1 = -0.4399619 s, LOD = 0.0015563 s,
//   r_teme = (5094.18016210, 6127.64465950, 6380.34453270) km,
//   v_teme = (-4.7461314870, 0.7858180410, 5.5319312880) km/s
// give in PEF (before polar motion)
//   r_pef = (-1033.47503130, 7901.30558560, 6380.34453270) km,
//   v_pef = (-3.2256327470, -2.8724425110, 5.5319312880) km/s
// and in GCRF (IAU-76/FK5 with the EOP nutation corrections ddpsi = -0.052195",
// ddeps = -0.003875")
//   r_gcrf = (5102.50895790, 6123.01140070, 6378.13692820) km,
//   v_gcrf = (-4.7432201570, 0.7905364970, 5.5337557270) km/s.
// Found through the test suite of SatelliteToolbox.jl (JuliaSpace/SatelliteToolbox.jl,
// test/transformations/teme/teme.jl), which quotes the example.
const Eigen::Vector3d kRTeme_km(5094.18016210, 6127.64465950, 6380.34453270);
const Eigen::Vector3d kVTeme_kmps(-4.7461314870, 0.7858180410, 5.5319312880);
Epoch example_3_15_epoch() { return Epoch::from_utc(2004, 4, 6, 7, 51, 28.386009); }

TEST(TemeFrames, ValladoExample3_15Pef) {
  const Eigen::Vector3d r_pef(-1033.47503130, 7901.30558560, 6380.34453270);
  const Eigen::Vector3d v_pef(-3.2256327470, -2.8724425110, 5.5319312880);
  // (a) The book forms JD_UT1 as one double, 2453101.5 + (07:51:28.386009 - 0.4399619 s) / 1 day,
  // and ERFA's eraGmst82 evaluates the same IAU-82 series: with that rounded UT1 (fed in as
  // UTC with dUT1 = 0) the result agrees to 6.4e-5 m and 8.2e-7 m/s, i.e. 8e-12 rad, the
  // rounding level of a sidereal time summed in seconds of 1e8 in one double. Bound 1e-4 m
  // and 1e-6 m/s (1e-7 km and 1e-9 km/s, the tolerance SatelliteToolbox.jl also holds).
  const double jd_ut1 = 2453101.5 + (7.0 * 3600.0 + 51.0 * 60.0 + 28.386009 - 0.4399619) / 86400.0;
  const EcefState a =
      teme_to_ecef(kRTeme_km * 1e3, kVTeme_kmps * 1e3, Epoch::from_julian_date_utc(jd_ut1), 0.0, 0.0015563);
  const double dra_m = (a.r_ecef_m - r_pef * 1e3).norm();
  const double dva_mps = (a.v_ecef_mps - v_pef * 1e3).norm();
  // (b) With the exact epoch (two-part Julian date, UT1 = UTC + dUT1): the single double's
  // rounding of UT1 (up to 2.3e-10 day = 20 microseconds, 1.5e-9 rad of rotation) moves the
  // book's r by up to 1.2 cm and v by 6e-6 m/s; bound 2 cm and 1e-5 m/s.
  const EcefState b =
      teme_to_ecef(kRTeme_km * 1e3, kVTeme_kmps * 1e3, example_3_15_epoch(), -0.4399619, 0.0015563);
  const double drb_m = (b.r_ecef_m - r_pef * 1e3).norm();
  const double dvb_mps = (b.v_ecef_mps - v_pef * 1e3).norm();
  std::printf(
      "[ measured ] Example 3-15 TEME -> PEF: book's JD_UT1 |dr| = %.3g m, |dv| = %.3g m/s; exact epoch "
      "|dr| = %.3g m, |dv| = %.3g m/s\n",
      dra_m, dva_mps, drb_m, dvb_mps);
  EXPECT_LT(dra_m, 1e-4);
  EXPECT_LT(dva_mps, 1e-6);
  EXPECT_LT(drb_m, 0.02);
  EXPECT_LT(dvb_mps, 1e-5);
}

TEST(TemeFrames, ValladoExample3_15Gcrf) {
  const GcrsState s = teme_to_gcrs(kRTeme_km * 1e3, kVTeme_kmps * 1e3, example_3_15_epoch());
  const Eigen::Vector3d r_gcrf(5102.50895790, 6123.01140070, 6378.13692820);
  const Eigen::Vector3d v_gcrf(-4.7432201570, 0.7905364970, 5.5337557270);
  const double dr_m = (s.r_gcrs_m - r_gcrf * 1e3).norm();
  const double dv_mps = (s.v_gcrs_mps - v_gcrf * 1e3).norm();
  const double angle_mas = dr_m / s.r_gcrs_m.norm() / kArcsec * 1e3;
  std::printf("[ measured ] Example 3-15 TEME -> GCRF: |dr| = %.3g m (%.2f mas), |dv| = %.3g m/s\n", dr_m,
              angle_mas, dv_mps);
  // The book reduces with IAU-76/FK5 plus the observed corrections of the pole (ddpsi,
  // ddeps), which bring it to the IERS celestial pole; ERFA's IAU 2006/2000A model with the
  // frame bias describes the same pole to about 1 mas (0.05 m at 10^4 km). Bound: 5 mas
  // (0.25 m) and 1e-4 m/s; an omitted equation of the equinoxes would be 2 km off, a
  // transposed precession 120 km.
  EXPECT_LT(angle_mas, 5.0);
  EXPECT_LT(dv_mps, 1e-4);
}

TEST(TemeFrames, EciIsEcefTurnedBackByGmst06) {
  // teme_to_ecef, then magadcs's ECEF -> ECI (field::ecef_to_eci by Epoch::gmst_rad, adding
  // back w_E x r for the velocity), is teme_to_eci: 1e-9 relative
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> days(0.0, 365.25 * 40.0);
  double worst_angle = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Epoch t = Epoch::from_utc(1990, 1, 1).plus_seconds(days(rng) * 86400.0);
    const Eigen::Vector3d r =
        Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * (6.6e6 + 3.6e7 * (u(rng) + 1) / 2);
    const Eigen::Vector3d v = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 7e3;
    const double dut1 = 0.8 * u(rng);
    const EcefState e = teme_to_ecef(r, v, t, dut1);
    const double th = t.gmst_rad(dut1);
    const Eigen::Vector3d w(0.0, 0.0, kTemeEarthRotationRate_radps);
    const Eigen::Vector3d r_eci = field::ecef_to_eci(e.r_ecef_m, th);
    const Eigen::Vector3d v_eci = field::ecef_to_eci(e.v_ecef_mps + w.cross(e.r_ecef_m), th);
    const State s = teme_to_eci(r, v, t, dut1);
    EXPECT_LT((s.r_eci_m - r_eci).norm(), 1e-9 * r.norm());
    EXPECT_LT((s.v_eci_mps - v_eci).norm(), 1e-9 * v.norm() + 1e-9 * r.norm() * kTemeEarthRotationRate_radps);
    // and ECI is TEME turned by gmst82 - gmst06 only (about z, by milliarcseconds)
    EXPECT_DOUBLE_EQ(s.r_eci_m.z(), r.z());
    worst_angle =
        std::max(worst_angle, std::acos(std::clamp(s.r_eci_m.normalized().dot(r.normalized()), -1.0, 1.0)));
    // the ECEF velocity is the rate of the ECEF position (central difference over +-0.5 s)
    if (k < 5) {
      const EcefState a = teme_to_ecef(r - 0.5 * v, v, t.plus_seconds(-0.5), dut1);
      const EcefState b = teme_to_ecef(r + 0.5 * v, v, t.plus_seconds(0.5), dut1);
      EXPECT_LT((b.r_ecef_m - a.r_ecef_m - e.v_ecef_mps).norm(), 1e-3);
    }
  }
  std::printf("[ measured ] ECI vs TEME, 1990-2030: largest angle %.3g mas (%.3g m at GEO)\n",
              worst_angle / kArcsec * 1e3, worst_angle * 4.2164e7);
  EXPECT_LT(worst_angle, 0.1 * kArcsec);
}

TEST(TemeFrames, GcrsDiffersByPrecessionSinceJ2000) {
  // The TEME z axis is the true pole of date. In GCRS it sits at the precession of the pole
  // since J2000, about +2004.19" per century towards +x (the CIP's X coordinate, IERS
  // Conventions 2010, eq. 5.16: X = -0.016617" + 2004.191898" T - 0.4297829" T^2 + ...),
  // plus the nutation in longitude (dpsi sin(eps), at most 17.2" x 0.398 = 6.9") and frame bias;
  // its y coordinate is Y = -0.026" T - 22.41" T^2 plus the nutation in obliquity (|deps| <= 9.2").
  // The TEME x axis (the mean equinox of date) lies 5028.80" per century (general precession
  // in longitude) west along the ecliptic of J2000: y = -5028.8" T cos(eps0), z = -5028.8" T
  // sin(eps0), give or take the nutation (at most 17.2" in longitude). A transposed or
  // sign-flipped rotation fails these by the whole precession.
  const double eps0 = 84381.406 * kArcsec;
  for (int year : {1980, 2000, 2004, 2013, 2026, 2050, 2080}) {
    const Epoch t = Epoch::from_utc(year, 7, 1);
    const double T = (t.julian_date_tt() - 2451545.0) / 36525.0;
    const Eigen::Matrix3d R = R_gcrs_teme(t);
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
    const Eigen::Vector3d z = teme_to_gcrs(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(), t).r_gcrs_m;
    const Eigen::Vector3d x = teme_to_gcrs(Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero(), t).r_gcrs_m;
    const double zx = z.x() / kArcsec;
    const double zy = z.y() / kArcsec;
    const double xy = x.y() / kArcsec;
    const double xz = x.z() / kArcsec;
    std::printf(
        "[ measured ] %d: TEME z in GCRS (%.2f\", %.2f\") (precession %.2f\"), TEME x (y %.2f\", z %.2f\") "
        "(precession %.2f\", %.2f\")\n",
        year, zx, zy, 2004.19 * T, xy, xz, -5028.8 * T * std::cos(eps0), -5028.8 * T * std::sin(eps0));
    EXPECT_NEAR(zx, 2004.19 * T - 0.43 * T * T, 7.2);
    EXPECT_NEAR(zy, -0.026 * T - 22.41 * T * T, 9.5);
    EXPECT_NEAR(xy, -5028.8 * T * std::cos(eps0), 17.5);
    EXPECT_NEAR(xz, -5028.8 * T * std::sin(eps0), 17.5);
  }
}

TEST(TemeFrames, RejectsNonFiniteInput) {
  const Eigen::Vector3d bad(1.0, std::numeric_limits<double>::quiet_NaN(), 0.0);
  const Epoch t = example_3_15_epoch();
  EXPECT_EQ(
      test::expect_error([&] { teme_to_ecef(bad, Eigen::Vector3d::Zero(), t); }, "r_teme_m = (1, nan, 0)"),
      "teme_to_ecef: r_teme_m = (1, nan, 0) is not finite");
  test::expect_error([&] { teme_to_eci(Eigen::Vector3d::Ones(), bad, t); },
                     {"teme_to_eci: v_teme_mps = (1, nan, 0)", "not finite"});
  test::expect_error([&] { teme_to_gcrs(bad, Eigen::Vector3d::Zero(), t); },
                     {"teme_to_gcrs: r_teme_m = (1, nan, 0)", "not finite"});
}

}  // namespace
}  // namespace magadcs::orbit
