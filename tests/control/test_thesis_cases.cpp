// The thesis's design cases (sec. 6.3-6.6) under its own conventions (thesis-errata item 6):
// the printed gains are the independent reference. Every printed entry above 0.05 in
// magnitude must match to 2 % (issue acceptance; the printed values have 4-6 significant
// digits, so rounding is far below that, and 2 % is what separates the conventions: with the
// quadrant-correct dipole or IGRF the entries differ by 25-40 %).
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "magadcs/design/design.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/reproduce/thesis.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The HokieSat orbit and epoch of sec. 6.1.1 on the thesis's own field table (Appendix B).
sim::Scenario hokiesat(const Eigen::Vector3d& inertia) {
  sim::Scenario sc;
  sc.epoch = Epoch::parse("1999-07-27T02:51:34.6");
  sc.orbit0 = orbit::to_state({6764.44e3, 9.877e-4, 51.6 * kDeg, 356.9 * kDeg, 143.5 * kDeg, 216.6 * kDeg});
  sc.field.model = std::make_shared<field::FieldModel>(field::builtin_model("thesis-b1"));
  sc.spacecraft.inertia = Inertia::diagonal(inertia.x(), inertia.y(), inertia.z());
  return sc;
}

struct Case {
  std::string eq;      // the equation of the printed gain, "6.7"
  std::string source;  // the design line of the data file: equations, section, pages
  Eigen::Vector3d inertia;
  Mat6 Q;
  Mat36 K_printed;
};

Design design_lqr(const sim::Scenario& sc, const Mat6& Q, Conventions conv) {
  DesignSpec spec;
  spec.kind = LawKind::lqr;
  spec.Q = Q;
  spec.conventions = conv;
  return design(conv == Conventions::thesis ? apply_thesis_conventions(sc) : sc, spec);
}

// The printed designs (eq. 6.7, 6.9, 6.14, 6.17, 6.21: gain, inertia and Q), transcribed once
// from the thesis text in tests/control/thesis_printed_gains.txt (not from the library's case
// list, src/reproduce/thesis.cpp, so that a slip there cannot move this reference with it).
const std::string kGainsFile = test::source_path("tests/control/thesis_printed_gains.txt");

const std::vector<Case>& cases() {
  static const std::vector<Case> c = [] {
    std::vector<Case> v;
    std::ifstream f(kGainsFile);
    std::string line;
    int k_rows = 0;
    auto numbers = [](std::istringstream& in, int n) {
      std::vector<double> x(static_cast<std::size_t>(n));
      for (double& d : x) in >> d;
      if (!in || !(in >> std::ws).eof()) throw std::runtime_error("want " + std::to_string(n) + " numbers");
      return x;
    };
    while (std::getline(f, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream in(line);
      std::string key;
      in >> key;
      if (key == "design") {
        const std::size_t at = line.find("K=eq.") + 5;
        v.push_back({line.substr(at, line.find(' ', at) - at), line, {}, Mat6::Zero(), Mat36::Zero()});
        k_rows = 0;
      } else if (key == "inertia_kgm2") {
        const auto x = numbers(in, 3);
        v.back().inertia = Eigen::Vector3d(x[0], x[1], x[2]);
      } else if (key == "Q_diag") {
        const auto x = numbers(in, 6);
        for (int i = 0; i < 6; ++i) v.back().Q(i, i) = x[static_cast<std::size_t>(i)];
      } else if (key == "K") {
        const auto x = numbers(in, 6);
        for (int j = 0; j < 6; ++j) v.back().K_printed(k_rows, j) = x[static_cast<std::size_t>(j)];
        ++k_rows;
      } else {
        throw std::runtime_error(kGainsFile + ": unknown line: " + line);
      }
    }
    return v;
  }();
  return c;
}

// The transcription itself, checked against the thesis text where ../shared is present: every
// number of the data file is the number printed in the equation its design line names.
TEST(ThesisCases, PrintedGainsFileMatchesThesisText) {
  const std::string path = test::shared_path("seed/000_7b322ef49d7db6b5.txt");
  MAGADCS_REQUIRE_FILE(path);
  const std::string text = test::read_text(path);
  // the entries of the matrix printed as "\begin{bmatrix} ... \end{bmatrix} \quad (EQ)$$"
  auto printed = [&](const std::string& eq) {
    const std::string tail = "\\end{bmatrix} \\quad (" + eq + ")$$";
    const std::size_t end = text.find(tail);
    std::vector<double> x;
    if (end == std::string::npos) return x;
    const std::size_t begin = text.rfind("\\begin{bmatrix}", end);
    std::string body = text.substr(begin + 15, end - begin - 15);
    for (char& ch : body)
      if (ch == '&' || ch == '\\') ch = ' ';
    std::istringstream in(body);
    for (double d; in >> d;) x.push_back(d);
    return x;
  };
  ASSERT_EQ(cases().size(), 5u);
  for (const Case& c : cases()) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(c.source, m, std::regex("K=eq\\.(\\S+) I=eq\\.(\\S+) Q=eq\\.(\\S+)")))
        << c.source;
    const auto K = printed(m[1]), I = printed(m[2]), Q = printed(m[3]);
    ASSERT_EQ(K.size(), 18u) << c.source;
    ASSERT_EQ(I.size(), 9u) << c.source;
    ASSERT_EQ(Q.size(), 36u) << c.source;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 6; ++j)
        EXPECT_EQ(c.K_printed(i, j), K[static_cast<std::size_t>(6 * i + j)]) << c.source;
    for (int i = 0; i < 3; ++i) EXPECT_EQ(c.inertia[i], I[static_cast<std::size_t>(4 * i)]) << c.source;
    for (int i = 0; i < 6; ++i) EXPECT_EQ(c.Q(i, i), Q[static_cast<std::size_t>(7 * i)]) << c.source;
  }
}

TEST(ThesisCases, CompatibilityGainsMatchPrinted) {
  ASSERT_EQ(cases().size(), 5u);
  for (const Case& c : cases()) {
    const Design d = design_lqr(hokiesat(c.inertia), c.Q, Conventions::thesis);
    double worst = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 6; ++j) {
        const double p = c.K_printed(i, j);
        if (std::abs(p) <= 0.05) continue;
        const double rel = std::abs(d.K(i, j) - p) / std::abs(p);
        worst = std::max(worst, rel);
        EXPECT_LT(rel, 0.02) << "eq. " << c.eq << " K(" << i + 1 << "," << j + 1 << "): magadcs " << d.K(i, j)
                             << ", printed " << p;
      }
    std::cout << "eq. " << c.eq << ": worst relative difference " << worst << "\n";
  }
}

// The library's case list (src/reproduce/thesis.cpp, what `magadcs reproduce` compares against)
// carries the same printed gains, inertias and weights as the transcription: exactly, since both
// are the printed decimals.
TEST(ThesisCases, CaseListCarriesThePrintedGains) {
  ASSERT_EQ(cases().size(), 5u);
  for (const Case& c : cases()) {
    int found = 0;
    for (const auto& t : reproduce::thesis_cases()) {
      if (t.K_equation != c.eq) continue;
      ++found;
      ASSERT_TRUE(t.K_printed.has_value()) << c.source;
      EXPECT_EQ(*t.K_printed, c.K_printed) << c.source;
      EXPECT_EQ(t.inertia_kgm2, c.inertia) << c.source;
      EXPECT_EQ(t.Q, c.Q) << c.source;
    }
    EXPECT_EQ(found, 1) << c.source;
  }
}

// The same designs with correct physics (the thesis's IGRF table itself, not the slipped
// dipole) differ from the printed gains by tens of percent: the conventions matter, and the
// test above could fail.
TEST(ThesisCases, PhysicalDesignDiffersFromPrinted) {
  const Case& c = cases().front();
  const Design d = design_lqr(hokiesat(c.inertia), c.Q, Conventions::physical);
  double worst = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 6; ++j)
      if (std::abs(c.K_printed(i, j)) > 1.0)
        worst = std::max(worst, std::abs(d.K(i, j) - c.K_printed(i, j)) / std::abs(c.K_printed(i, j)));
  std::cout << "eq. 6.7 with IGRF: worst relative difference " << worst << "\n";
  EXPECT_GT(worst, 0.1);
}

}  // namespace
}  // namespace magadcs::control

// ---- The cases of sec. 6.2-6.6 as magadcs finds them (physical conventions, initial rates read
// as w_bo in deg/s, thesis-errata item 7; 20 orbits unless the case says otherwise). What each
// asserts is the verdict magadcs reaches and the physics that must go with it: a Floquet radius
// below 1 where the periodic linear loop converges, above 1 where it diverges, exactly 1 with no
// control (the monodromy of an undamped conservative linear system is symplectic); settling
// inside the run for converging cases; the optimised Q (eq. 6.13, 6.16) better than its start
// (eq. 6.12, 6.15). docs/thesis.md compares each with the thesis's verdict.

#include "magadcs/reproduce/thesis.hpp"

namespace magadcs::reproduce {
namespace {

using control::Conventions;

CaseRun physical(const std::string& id) {
  RunOptions o;
  o.lti = false;
  return run_case(thesis_case(id), Conventions::physical, RateReading::w_bo_degps, o);
}

void expect_verdicts(const CaseRun& r, Verdict ltv, Verdict nl) {
  ASSERT_TRUE(r.ltv && r.nonlinear && r.design);
  EXPECT_EQ(to_string(r.ltv->verdict), to_string(ltv)) << r.id;
  EXPECT_EQ(to_string(r.nonlinear->verdict), to_string(nl)) << r.id;
  if (ltv == Verdict::converges) {
    EXPECT_LT(r.design->floquet.spectral_radius, 1.0) << r.id;
  }
  if (ltv == Verdict::converges || nl == Verdict::converges) {
    EXPECT_TRUE(r.nonlinear->result.summary.settling_time_s.has_value()) << r.id;
  }
}

double max_q_diff(const CaseRun& r) {
  double d = 0.0;
  for (std::size_t k = 0; k < r.nonlinear->result.history.size(); ++k)
    d = std::max(d, (r.nonlinear->result.history[k].q_bo.canonical().vec() -
                     r.ltv->result.history[k].q_bo.canonical().vec()).norm());
  return d;
}

// Sec. 6.2 (figures 6.1-6.2): no control, the gravity-gradient-stable body librates (neither
// damps nor runs away); the monodromy's multipliers lie on the unit circle (to 1e-9); the linear
// and nonlinear histories part, less at 6 deg than at 14 deg (the thesis's observation).
TEST(ThesisCases, NoControlLibrates) {
  const CaseRun r14 = physical("6.2-none-14deg"), r6 = physical("6.2-none-6deg");
  for (const CaseRun* r : {&r14, &r6}) {
    expect_verdicts(*r, Verdict::oscillates, Verdict::oscillates);
    EXPECT_NEAR(r->design->floquet.spectral_radius, 1.0, 1e-9);
    EXPECT_EQ(r->nonlinear->result.summary.peak_moment_norm_Am2, 0.0);
  }
  const double d14 = max_q_diff(r14), d6 = max_q_diff(r6);
  std::cout << "sec. 6.2: max |q_lin - q_nl| 14 deg " << d14 << ", 6 deg " << d6 << "\n";
  EXPECT_LT(d6, 0.5 * d14);
}

// Sec. 6.3.1 / 6.4.1: the P-D law of eq. 5.40 (a torque, projected by eq. 4.13) with the gains of
// eq. 6.5. The non-gravity-gradient body is unstable in the periodic loop (Floquet radius far
// above 1) and in the nonlinear one, as the thesis finds for the nonlinear; the gravity-gradient
// body neither settles nor runs away within 20 orbits on the IGRF table, and does settle under
// the thesis's conventions, which reproduces the thesis's verdict.
TEST(ThesisCases, PdGravityGradientAndNot) {
  const CaseRun gg = physical("6.3.1-pd-gg");
  expect_verdicts(gg, Verdict::oscillates, Verdict::oscillates);
  EXPECT_LT(gg.design->floquet.spectral_radius, 1.0);
  RunOptions o;
  o.lti = false;
  const CaseRun ggt = run_case(thesis_case("6.3.1-pd-gg"), Conventions::thesis, RateReading::w_bo_degps, o);
  expect_verdicts(ggt, Verdict::converges, Verdict::converges);
  EXPECT_TRUE(ggt.agrees_with_thesis) << ggt.note;
  const CaseRun ngg = physical("6.4.1-pd-non-gg");
  expect_verdicts(ngg, Verdict::diverges, Verdict::diverges);
  EXPECT_GT(ngg.design->floquet.spectral_radius, 100.0);
  // the averaged (time-invariant) loop is stable all the same: the averaging fails here
  for (int i = 0; i < 6; ++i) EXPECT_LT(ngg.design->lti_eigenvalues[i].real(), 0.0);
}

// Sec. 6.3.2 (eq. 6.6-6.7, figures 6.5-6.8): stable multipliers, both loops converge, and the
// moment stays far below HokieSat's 0.9 A m^2.
TEST(ThesisCases, LqrGravityGradient) {
  const CaseRun r = physical("6.3.2-lqr-gg");
  expect_verdicts(r, Verdict::converges, Verdict::converges);
  EXPECT_LT(r.design->floquet.spectral_radius, 0.7);
  EXPECT_LT(r.nonlinear->result.summary.peak_moment_norm_Am2, 0.9);
  EXPECT_TRUE(r.agrees_with_thesis) << r.note;
}

// Sec. 6.4.2 (eq. 6.8-6.11): case 1 converges as in the thesis. Case 2 converges too, where the
// thesis's nonlinear run oscillates without damping (docs/thesis.md discusses why).
TEST(ThesisCases, LqrNonGravityGradientCases) {
  const CaseRun c1 = physical("6.4.2-lqr-case1"), c2 = physical("6.4.2-lqr-case2");
  expect_verdicts(c1, Verdict::converges, Verdict::converges);
  EXPECT_TRUE(c1.agrees_with_thesis) << c1.note;
  expect_verdicts(c2, Verdict::converges, Verdict::converges);
  EXPECT_FALSE(c2.agrees_with_thesis);
}

// Sec. 6.5 (eq. 6.12-6.17): the optimised Q2 of each body has a smaller Floquet radius than its
// start Q1, and both loops converge.
TEST(ThesisCases, OptimisedQBeatsItsStart) {
  const CaseRun gg1 = physical("6.3.2-lqr-gg"), gg2 = physical("6.5.1-opt-gg");
  const CaseRun n1 = physical("6.4.2-lqr-case2"), n2 = physical("6.5.2-opt-non-gg");
  expect_verdicts(gg2, Verdict::converges, Verdict::converges);
  expect_verdicts(n2, Verdict::converges, Verdict::converges);
  EXPECT_LT(gg2.design->floquet.spectral_radius, gg1.design->floquet.spectral_radius);
  EXPECT_LT(n2.design->floquet.spectral_radius, n1.design->floquet.spectral_radius);
  // faster in the nonlinear loop too for the gravity-gradient body (figure 6.18 against 6.7)
  EXPECT_LT(*gg2.nonlinear->result.summary.settling_time_s, *gg1.nonlinear->result.summary.settling_time_s);
  // and with more moment (figure 6.19 against 6.8)
  EXPECT_GT(gg2.nonlinear->result.summary.peak_moment_norm_Am2, gg1.nonlinear->result.summary.peak_moment_norm_Am2);
}

// Sec. 6.5.2, inertia diag(1, 0.6, 1.4) (eq. 6.18-6.23): Q = identity is unstable (multipliers
// outside the circle), Q3 of the eigenvector method converges; the Nelder-Mead Q2 diverges here
// on the IGRF table although its one-orbit Floquet radius is below 1 (the field is not periodic),
// and converges under the thesis's conventions.
TEST(ThesisCases, Inertia618) {
  const CaseRun q1 = physical("6.5.2-I618-Q1"), q2 = physical("6.5.2-I618-Q2"), q3 = physical("6.5.2-I618-Q3");
  expect_verdicts(q1, Verdict::diverges, Verdict::diverges);
  EXPECT_GT(q1.design->floquet.spectral_radius, 1.0);
  EXPECT_TRUE(q1.agrees_with_thesis) << q1.note;
  expect_verdicts(q3, Verdict::converges, Verdict::converges);
  EXPECT_TRUE(q3.agrees_with_thesis) << q3.note;
  ASSERT_TRUE(q2.ltv && q2.nonlinear);
  EXPECT_EQ(to_string(q2.nonlinear->verdict), "diverges");
  EXPECT_EQ(to_string(q2.ltv->verdict), "diverges");
}

// Sec. 6.6 (eq. 6.24-6.28, figures 6.26-6.27): the inverted body is recovered.
TEST(ThesisCases, InvertedSpacecraftRecovers) {
  const CaseRun r = physical("6.6-inverted");
  expect_verdicts(r, Verdict::converges, Verdict::converges);
  EXPECT_GT(r.nonlinear->result.history.front().pointing_error_rad, 178.0 * M_PI / 180.0);
  EXPECT_TRUE(r.agrees_with_thesis) << r.note;
}

}  // namespace
}  // namespace magadcs::reproduce

namespace magadcs::reproduce {
namespace {

// Errata item 9: the six-day oscillation of the moment in figure 6.9 (sec. 6.3.2). The physical
// model gives no such period: once the attitude has converged, the persistent moment (forced by
// the eccentricity) repeats every day. What gives a six-day envelope is a plot of samples taken
// about once per orbit: a step 30 s longer than the orbital period T sees the pattern within
// the orbit drift by 30 s per orbit, and its twice-per-orbit part comes round every
// T^2 / (2 * 30 s) = 5.9 days (docs/thesis.md). Both halves are asserted.
struct Series {
  std::vector<double> t, m;  // time [s] and |M| [A m^2] after the first day
};

Series moment_series(double days, double output_step_s) {
  const ThesisCase& c = thesis_case("6.3.2-lqr-gg");
  sim::Scenario sc = case_scenario(c, control::Conventions::physical, RateReading::w_bo_degps);
  sc.duration_s = days * 86400.0;
  sc.output_step_s = output_step_s;
  control::DesignSpec spec = case_spec(c, control::Conventions::physical);
  spec.floquet_check = false;
  const control::Design d = control::design(sc, spec);
  const sim::Result r = sim::simulate(sc, *control::make_controller(spec, d));
  Series s;
  for (const sim::Sample& x : r.history)
    if (x.t_s >= 86400.0) s.t.push_back(x.t_s), s.m.push_back(x.M_applied_Am2.norm());
  return s;
}

// The period [s] in [lo, hi] of the sinusoid (with a constant) that fits the series best by
// least squares, on a grid of 0.01 day; and its fitted amplitude.
std::pair<double, double> dominant_period(const Series& s, double lo, double hi) {
  double best_p = 0.0, best_a = -1.0;
  for (double p = lo; p <= hi; p += 0.01 * 86400.0) {
    Eigen::MatrixXd A(static_cast<Eigen::Index>(s.t.size()), 3);
    Eigen::VectorXd y(static_cast<Eigen::Index>(s.t.size()));
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      A(i, 0) = 1.0, A(i, 1) = std::cos(2 * M_PI * s.t[k] / p), A(i, 2) = std::sin(2 * M_PI * s.t[k] / p);
      y(i) = s.m[k];
    }
    const Eigen::Vector3d x = A.colPivHouseholderQr().solve(y);
    const double a = std::hypot(x(1), x(2));
    if (a > best_a) best_a = a, best_p = p;
  }
  return {best_p, best_a};
}

TEST(ThesisCases, SixDayMomentEnvelopeIsSampling) {
  // 1. Sampled finely (60 s, within the 10-300 s that resolve the orbit's pattern), the daily
  //    maximum of |M| is flat: measured 1.1 % peak to peak over days 2-7; bound 3 %. A six-day
  //    envelope like figure 6.9's would be of order 100 %.
  const Series fine = moment_series(7.0, 60.0);
  std::vector<double> daily(6, 0.0);
  for (std::size_t k = 0; k < fine.t.size(); ++k) {
    const auto day = static_cast<std::size_t>(fine.t[k] / 86400.0) - 1;
    if (day < daily.size()) daily[day] = std::max(daily[day], fine.m[k]);
  }
  const auto [lo, hi] = std::minmax_element(daily.begin(), daily.end());
  double mean = 0.0;
  for (double v : daily) mean += v / static_cast<double>(daily.size());
  EXPECT_GT(mean, 5e-5);  // the persistent moment exists (1.3e-4 A m^2)
  EXPECT_LT((*hi - *lo) / mean, 0.03);
  std::cout << "[ measured ] 6.3.2 LQR, daily max |M| days 2-7: mean " << mean << " A m^2, peak to peak "
            << 100 * (*hi - *lo) / mean << " %\n";

  // 2. Sampled once every T + 30 s over 25 days: a sinusoid of 5.5-6.5 days dominates the
  //    samples (the fit over 2-12 days picks it; measured 5.9-6.0 days), with an amplitude of more
  //    than 25 % of the mean (measured about 60 %).
  const double T = orbit::period_s(6764.44e3);
  const Series coarse = moment_series(25.0, T + 30.0);
  double cmean = 0.0;
  for (double v : coarse.m) cmean += v / static_cast<double>(coarse.m.size());
  const auto [p, a] = dominant_period(coarse, 2 * 86400.0, 12 * 86400.0);
  EXPECT_GT(p / 86400.0, 5.5);
  EXPECT_LT(p / 86400.0, 6.5);
  EXPECT_GT(a / cmean, 0.25);
  std::cout << "[ measured ] |M| sampled every T + 30 s: dominant period " << p / 86400.0 << " days, amplitude "
            << 100 * a / cmean << " % of the mean\n";
}

}  // namespace
}  // namespace magadcs::reproduce
