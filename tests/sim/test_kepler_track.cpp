// The simulator's closed-form orbit (sim::KeplerTrack) against the orbit layer's own closed form
// (orbit::KeplerOrbit: Kepler's equation solved from scratch at each time, Danby's start and
// Halley's method) and its orbital frame from r and v (orbit::R_oi, sec. 3.2.1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "magadcs/error.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/orbit/kepler.hpp"
#include "magadcs/orbit/orbital_frame.hpp"
#include "magadcs/sim/kepler_track.hpp"
#include "support.hpp"

namespace magadcs::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Two orbits of RK4 half steps (h = 1 s: the track's warm start and, at e = 0, its turned half
// angle), then 200 random times over ten orbits (an adaptive integrator's, or a fresh start for
// each: the Newton start is far off and the track must still converge). Tolerances: both sides
// solve Kepler's equation to rounding (|dE| ~ 1e-15 per radian of E, and E reaches 4 pi and
// 40 pi here), which moves the position by a |dE| / (1 - e) at most near perigee; so
// 1e-13 a / (1 - e) in r, the same relative in v, and 1e-13 / (1 - e) in q_oi, whose reference
// goes through Shepperd's method on R_oi (rounding 1e-16).
TEST(KeplerTrack, MatchesTheOrbitLayersClosedForm) {
  for (double e : {0.0, 1e-8, 9.877e-4, 0.2, 0.7, 0.95}) {
    const double a = 6700e3 / (1.0 - e);  // perigee 6700 km
    const orbit::Elements el{a, e, 51.6 * kDeg, 356.9 * kDeg, 143.5 * kDeg, 216.6 * kDeg};
    const orbit::KeplerOrbit ref(el);
    const orbit::State s0 = ref.state(0.0);
    const double T = ref.period_s();
    for (double half_step : {0.5, kNaN}) {
      KeplerTrack track(s0, orbit::kMuEarth_m3ps2, half_step);
      std::vector<double> times;
      for (double t = 0.0; t <= 2 * T; t += 0.5) times.push_back(t);
      std::mt19937_64 rng(11);
      std::uniform_real_distribution<double> u(0.0, 10 * T);
      for (int k = 0; k < 200; ++k) times.push_back(u(rng));
      double dr = 0.0, dv = 0.0, dq = 0.0, dinv = 0.0, dunit = 0.0;
      for (double t : times) {
        const KeplerTrack::Point& p = track.at(t);
        const orbit::State s = ref.state(t);
        const Eigen::Vector3d r(p.r[0], p.r[1], p.r[2]), v(p.v[0], p.v[1], p.v[2]);
        const Eigen::Vector3d rhat(p.rhat[0], p.rhat[1], p.rhat[2]);
        dr = std::max(dr, (r - s.r_eci_m).norm());
        dv = std::max(dv, (v - s.v_eci_mps).norm() / s.v_eci_mps.norm());
        dinv = std::max(dinv, std::abs(p.inv_r * s.r_eci_m.norm() - 1.0));
        dunit = std::max(dunit, std::abs(rhat.norm() - 1.0));
        const Eigen::Vector4d q = Quaternion::from_matrix(orbit::R_oi(s)).coeffs();
        const Eigen::Vector4d qt(p.q_oi[0], p.q_oi[1], p.q_oi[2], p.q_oi[3]);
        dq = std::max(dq, std::min((q - qt).norm(), (q + qt).norm()));  // q and -q: one rotation
      }
      const double f = 1.0 / (1.0 - e);
      EXPECT_LT(dr, 1e-13 * a * f) << "e " << e;
      EXPECT_LT(dv, 1e-13 * f) << "e " << e;
      EXPECT_LT(dq, 1e-13 * f) << "e " << e;
      EXPECT_LT(dinv, 1e-13 * f) << "e " << e;
      EXPECT_LT(dunit, 4e-15) << "e " << e;  // a few roundings of products of unit quantities
      std::printf("[ measured ] KeplerTrack vs KeplerOrbit, e %g, %s: |dr| %.3g m, |dv|/v %.3g, |dq_oi| %.3g\n", e,
                  std::isnan(half_step) ? "fresh" : "half steps", dr, dv, dq);
    }
  }
}

TEST(KeplerTrack, BadStatesAreErrors) {
  const orbit::State good = orbit::to_state({7000e3, 0.01, 1.0, 0.0, 0.0, 0.0});
  const auto fails = [](const orbit::State& s, double mu, const char* message_part) {
    test::expect_error([&] { KeplerTrack(s, mu, 0.5); }, {"orbit state: ", message_part});
  };
  const auto fails_mu = [](const orbit::State& s, double mu, const char* message_part) {
    test::expect_error([&] { KeplerTrack(s, mu, 0.5); }, {"gravitational parameter", message_part});
  };
  fails({Eigen::Vector3d::Zero(), good.v_eci_mps}, orbit::kMuEarth_m3ps2, "r_eci_m is zero");
  fails({good.r_eci_m, Eigen::Vector3d(kNaN, 0, 0)}, orbit::kMuEarth_m3ps2,
        "v_eci_mps = (nan, 0, 0) m/s is not finite");
  fails({good.r_eci_m, 2.0 * good.v_eci_mps}, orbit::kMuEarth_m3ps2,
        "is not on an elliptic orbit");  // hyperbolic
  fails({good.r_eci_m, 0.1 * good.r_eci_m}, orbit::kMuEarth_m3ps2,
        "angular momentum r_eci_m x v_eci_mps is zero");  // radial: no plane
  fails_mu(good, 0.0, "mu = 0 is not positive");
  fails_mu(good, -1.0, "mu = -1 is not positive");
  fails_mu(good, kNaN, "mu = nan is not positive");
  EXPECT_NO_THROW(KeplerTrack(good, orbit::kMuEarth_m3ps2, 0.5));
}

}  // namespace
}  // namespace magadcs::sim
