// The mode manager of the flight software (docs/hardware_loop.md, docs/control.md "Capture"):
//
// - two modes: detumble (B-dot) until the body rate has stayed under a threshold for a hold
//   time, then point (P-D, LQR, periodic LQR); back to detumble when the rate rises above a
//   second, higher threshold (hysteresis: a rate between the two changes nothing, so noise on a
//   rate near either threshold cannot chatter);
// - three modes, with a capture law: detumble -> capture on the rate as above; capture ->
//   pointing once the attitude error (to the pointing law's equilibrium) has stayed under an
//   angle for a hold time; pointing -> capture when the error rises above a second, larger angle;
//   any mode -> detumble above the rate threshold. Once max_changes changes are made the
//   manager is held to capture: it leaves pointing (error above the second angle) or detumble
//   (rate under the threshold) for capture as before, and leaves capture no more, so that it
//   makes at most max_changes + 1 changes in all.
//
// The manager is a sampled law: at each sample it feeds the measurement to every law (so that a
// B-dot's derivative filter is warm when it takes over), decides the mode from the rate and the
// attitude error of the measurement (the estimate, where there is an estimator) and returns the
// active law's command.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/control/controller.hpp"

namespace magadcs::control {

// The bound on mode changes of a scenario that gives none (modes.max_mode_changes): detumble ->
// capture -> pointing and two returns.
inline constexpr int kDefaultMaxModeChanges = 6;

struct ModeSwitching {
  double to_pointing_below_radps = 0.0;  // |w| below this ... (detumble -> capture, or pointing)
  double hold_s = 0.0;                   // ... for this long
  double to_detumble_above_radps = 0.0;  // |w| above this: detumble (> to_pointing_below_radps)
  bool inertial_rate = false;            // |w_bi| instead of |w_bo|
  double sample_period_s = 0.0;          // the manager's (and the laws') period, > 0
  // With a capture law only:
  double capture_to_pointing_below_rad = 0.0;  // attitude error below this ...
  double capture_hold_s = 0.0;                 // ... for this long: capture -> pointing
  double capture_below_radps = 0.0;            // and |w| below this (0: no rate condition)
  double pointing_to_capture_above_rad = 0.0;  // error above this: pointing -> capture (> the first)
  int max_changes = 0;                         // the bound on changes (0: none)
  Quaternion target_q_bo;                      // the attitude the error is measured from
};

// Throws Error naming the field (the scenario key): thresholds not positive and finite, the
// detumble threshold not above the pointing one, a negative hold time, a period not positive;
// with `capture`: an angle outside (0, 180] deg, the angle back to capture not above the angle
// to pointing, a negative hold time or bound.
void validate(const ModeSwitching& s, bool capture = false);

class ModeManager final : public Controller {
 public:
  enum Mode : int { detumble = 0, pointing = 1, capture = 2 };
  // Two modes: detumble and pointing.
  ModeManager(std::unique_ptr<Controller> detumble_law, std::unique_ptr<Controller> pointing_law,
              const ModeSwitching& switching, Mode initial = detumble);
  // Three modes: detumble, capture and pointing.
  ModeManager(std::unique_ptr<Controller> detumble_law, std::unique_ptr<Controller> capture_law,
              std::unique_ptr<Controller> pointing_law, const ModeSwitching& switching,
              Mode initial = detumble);
  ModeManager(const ModeManager& o);
  [[nodiscard]] std::string name() const override;
  Eigen::Vector3d command(const Measurement& m) override;
  [[nodiscard]] double sample_period_s() const override { return sw_.sample_period_s; }
  void reset() override;
  [[nodiscard]] std::unique_ptr<Controller> clone() const override {
    return std::make_unique<ModeManager>(*this);
  }
  // indexed by Mode
  [[nodiscard]] std::vector<std::string> mode_names() const override {
    if (capture_) return {"detumble", "pointing", "capture"};
    return {"detumble", "pointing"};
  }
  [[nodiscard]] int mode() const override { return mode_; }
  [[nodiscard]] const ModeSwitching& switching() const { return sw_; }
  [[nodiscard]] bool has_capture() const { return capture_ != nullptr; }
  // the law of a mode (capture: only where has_capture())
  [[nodiscard]] const Controller& law(Mode m) const {
    return m == detumble ? *detumble_ : m == capture ? *capture_ : *pointing_;
  }
  // the changes made since the start (or reset)
  [[nodiscard]] int changes() const { return changes_; }

 private:
  void change_to(Mode m);
  // the condition of a transition held since `since` for `hold_s` (false: not met now)
  bool held(bool met, double t_s, double hold_s);
  // max_changes reached: held to capture (once there, for good)
  [[nodiscard]] bool frozen() const { return sw_.max_changes > 0 && changes_ >= sw_.max_changes; }
  std::unique_ptr<Controller> detumble_, capture_, pointing_;
  ModeSwitching sw_;
  Mode initial_, mode_;
  bool below_ = false;
  double below_since_s_ = 0.0;
  int changes_ = 0;
};

}  // namespace magadcs::control
