// The capture mode (docs/control.md, "Capture"): the three-mode manager's transitions, hysteresis
// and bound on changes, the scaled P-D's gains against the averaged loop they are designed for,
// and the duty's error-feedback quantisation against its mean.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "magadcs/control/modes.hpp"
#include "magadcs/control/torquer_drive.hpp"
#include "magadcs/design/capture.hpp"
#include "support.hpp"

namespace magadcs::control {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A stand-in law whose command names it: (id, 0, 0).
class Tag final : public Controller {
 public:
  explicit Tag(double id) : id_(id) {}
  [[nodiscard]] std::string name() const override { return "tag"; }
  Eigen::Vector3d command(const Measurement&) override { return {id_, 0.0, 0.0}; }
  [[nodiscard]] std::unique_ptr<Controller> clone() const override { return std::make_unique<Tag>(*this); }

 private:
  double id_;
};

ModeSwitching three_mode_switching() {
  ModeSwitching sw;
  sw.to_pointing_below_radps = 0.5 * kDeg, sw.hold_s = 60.0, sw.to_detumble_above_radps = 2.0 * kDeg;
  sw.sample_period_s = 1.0;
  sw.capture_to_pointing_below_rad = 10.0 * kDeg, sw.capture_hold_s = 100.0;
  sw.pointing_to_capture_above_rad = 30.0 * kDeg, sw.max_changes = 6;
  sw.target_q_bo = Quaternion::from_axis_angle(Eigen::Vector3d(0.0, 0.0, 1.0), 0.2);  // not the identity
  return sw;
}

// A manager and a feed of (rate, error to the target about a fixed axis) samples, one per second.
struct Fixture {
  ModeSwitching sw = three_mode_switching();
  ModeManager mm{std::make_unique<Tag>(0.0), std::make_unique<Tag>(2.0), std::make_unique<Tag>(1.0), sw};
  double t = 0.0;
  std::vector<std::pair<double, int>> changes;
  // returns the command's tag
  double feed(double rate_degps, double error_deg) {
    Measurement m;
    m.t_s = t;
    m.w_bo_radps = m.w_bi_radps = Eigen::Vector3d(0.0, rate_degps * kDeg, 0.0);
    m.q_bo = sw.target_q_bo *
             Quaternion::from_axis_angle(Eigen::Vector3d(1.0, 2.0, -0.5).normalized(), error_deg * kDeg);
    m.B_body_T = Eigen::Vector3d(1e-5, 2e-5, 3e-5);
    const int before = mm.mode();
    const double tag = mm.command(m)[0];
    if (mm.mode() != before) changes.emplace_back(t, mm.mode());
    t += 1.0;
    return tag;
  }
  void run(double seconds, double rate_degps, double error_deg) {
    for (const double end = t + seconds; t < end;) feed(rate_degps, error_deg);
  }
};

TEST(Capture, ModesFollowTheRateAndTheErrorWithHoldsAndHysteresis) {
  Fixture f;
  EXPECT_EQ(f.mm.mode_names(), (std::vector<std::string>{"detumble", "pointing", "capture"}));
  EXPECT_EQ(f.feed(5.0, 120.0), 0.0);  // detumble's law acts
  f.run(600.0, 5.0, 120.0);
  f.run(59.0, 0.3, 120.0);  // under the rate threshold, not yet for the hold time
  EXPECT_TRUE(f.changes.empty());
  f.run(2.0, 0.3, 120.0);
  ASSERT_EQ(f.changes.size(), 1u);
  EXPECT_EQ(f.changes[0].second, ModeManager::capture);
  EXPECT_EQ(f.feed(0.3, 120.0), 2.0);  // the capture law acts
  // inside the attitude band (10..30 deg) nothing changes; under 10 deg for less than the hold
  // (reset by one sample at 12 deg) nothing either
  f.run(500.0, 0.3, 20.0);
  f.run(90.0, 0.3, 9.0);
  f.feed(0.3, 12.0);
  f.run(90.0, 0.3, 9.0);
  EXPECT_EQ(f.changes.size(), 1u);
  f.run(20.0, 0.3, 9.0);
  ASSERT_EQ(f.changes.size(), 2u);
  EXPECT_EQ(f.changes[1].second, ModeManager::pointing);
  EXPECT_EQ(f.feed(0.3, 9.0), 1.0);
  f.run(1000.0, 1.5, 29.0);  // inside both bands: no chatter
  EXPECT_EQ(f.changes.size(), 2u);
  f.feed(0.3, 31.0);  // the error leaves the band: back to capture at once
  ASSERT_EQ(f.changes.size(), 3u);
  EXPECT_EQ(f.changes[2].second, ModeManager::capture);
  f.feed(2.5, 31.0);  // a rate above the detumble threshold: detumble from any mode
  ASSERT_EQ(f.changes.size(), 4u);
  EXPECT_EQ(f.changes[3].second, ModeManager::detumble);
  EXPECT_EQ(f.mm.changes(), 4);
  // the error is measured from the target, not from the orbital frame: the target itself is 0
  Fixture g;
  g.run(61.0, 0.1, 0.0);
  g.run(101.0, 0.1, 0.0);
  ASSERT_EQ(g.changes.size(), 2u);
  EXPECT_EQ(g.changes[1].second, ModeManager::pointing);
}

// Any sequence of rates and errors (random walks across every threshold) makes at most
// max_changes + 1 changes, and the manager ends in capture once the bound is reached.
TEST(Capture, ChangesAreBounded) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> rate(0.0, 3.0), error(0.0, 60.0);
  for (int trial = 0; trial < 20; ++trial) {
    Fixture f;
    f.mm.reset();
    for (int k = 0; k < 200; ++k) f.run(200.0, rate(rng), error(rng));
    EXPECT_LE(f.mm.changes(), f.sw.max_changes + 1) << "trial " << trial;
    if (f.mm.changes() >= f.sw.max_changes) {
      const int n = f.mm.changes();
      f.run(2000.0, 0.1, 1.0);  // pointing would be reached without the bound
      f.run(2000.0, 3.0, 90.0);
      EXPECT_LE(f.mm.changes(), n + 1);
      EXPECT_EQ(f.mm.mode(), ModeManager::capture) << "trial " << trial;
    }
  }
}

TEST(Capture, SwitchingIsValidated) {
  ModeSwitching sw = three_mode_switching();
  sw.pointing_to_capture_above_rad = sw.capture_to_pointing_below_rad;
  test::expect_error([&] { validate(sw, true); }, "modes.back_to_capture.above_deg");
  sw = three_mode_switching();
  sw.capture_to_pointing_below_rad = 0.0;
  test::expect_error([&] { validate(sw, true); }, "modes.to_pointing.below_deg");
  sw = three_mode_switching();
  sw.to_detumble_above_radps = 0.4 * kDeg;
  test::expect_error([&] { validate(sw, true); }, {"modes.to_detumble.above_degps", "modes.to_capture"});
  test::expect_error(
      [&] {
        ModeManager(std::make_unique<Tag>(0.0), std::make_unique<Tag>(1.0), three_mode_switching(),
                    ModeManager::capture);
      },
      "cannot start in capture");
}

// The gains against the averaged single-axis loop they are designed for: J x'' = -(2/3)(kp x +
// kd x') has the natural frequency w_n = bandwidth n and the damping zeta (the eigenvalues of its
// companion matrix, independent of the formula: |lambda|^2 = w_n^2, -Re(lambda) = zeta w_n for
// zeta <= 1; the product and the sum of the two real roots for zeta > 1). Rounding: 1e-12.
TEST(Capture, ScaledPdGainsGiveTheAveragedLoopItsFrequencyAndDamping) {
  const Inertia I(Eigen::Matrix3d{{0.035, 0.0002, 0.0}, {0.0002, 0.034, 0.0001}, {0.0, 0.0001, 0.007}});
  const double n = 1.08e-3;
  for (const double zeta : {0.7, 1.5}) {
    const CaptureGains g = scaled_pd_gains(I, n, 2.0, zeta);
    const double J = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I.matrix()).eigenvalues().maxCoeff();
    EXPECT_DOUBLE_EQ(g.J_max_kgm2, J);
    Eigen::Matrix2d A;
    A << 0.0, 1.0, -(2.0 / 3.0) * g.kp_Nm_per_rad / J, -(2.0 / 3.0) * g.kd_Nms_per_rad / J;
    const Eigen::Vector2cd l = A.eigenvalues();
    const double wn = 2.0 * n;
    EXPECT_NEAR(std::abs(l[0] * l[1]), wn * wn, 1e-12 * wn * wn);     // product of the roots
    EXPECT_NEAR(-(l[0] + l[1]).real(), 2.0 * zeta * wn, 1e-12 * wn);  // sum of the roots
  }
  test::expect_error([&] { (void)scaled_pd_gains(I, n, 0.0); }, "modes.capture.bandwidth");
  test::expect_error([&] { (void)scaled_pd_gains(I, n, 2.0, -1.0); }, "modes.capture.damping");
  test::expect_error([&] { (void)scaled_pd_gains(I, std::nan("")); }, "mean motion");
}

// Error feedback: the mean of the quantised moments over N cycles is the mean command to within
// a step / N (the carry stays within half a step); the nearest step loses a demand under half a
// step entirely (its mean is 0).
TEST(Capture, ErrorFeedbackKeepsTheMeanMomentThatRoundingLoses) {
  TorquerSpec spec;
  spec.pwm_levels = 255;
  MomentLimits lim;
  lim.max_Am2 = Eigen::Vector3d::Constant(0.2);
  const double step = 0.2 / 255;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Quantisation q : {Quantisation::nearest, Quantisation::error_feedback}) {
    spec.quantisation = q;
    TorquerDrive d(spec, lim);
    const Eigen::Vector3d small(0.4 * step, -0.3 * step, 0.1 * step);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), cmd_sum = Eigen::Vector3d::Zero();
    const int N = 5000;
    for (int k = 0; k < N; ++k) {
      const Eigen::Vector3d m = small + 0.02 * step * Eigen::Vector3d(u(rng), u(rng), u(rng));
      const Eigen::Vector3d t = d.quantise(m);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::remainder(t[i], step), 0.0, 1e-12) << "not a duty step";
      sum += t, cmd_sum += m;
    }
    if (q == Quantisation::nearest)
      EXPECT_EQ(sum.norm(), 0.0);
    else
      EXPECT_LT((sum - cmd_sum).cwiseAbs().maxCoeff(), step) << "a carry of more than a step";
  }
}

}  // namespace
}  // namespace magadcs::control
