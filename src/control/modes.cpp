// The mode manager. See modes.hpp.
#include "magadcs/control/modes.hpp"

#include <cmath>
#include <numbers>

#include "magadcs/error.hpp"

namespace magadcs::control {

void validate(const ModeSwitching& s, bool capture) {
  const std::string rate_key = capture ? "modes.to_capture" : "modes.to_pointing";
  if (!(std::isfinite(s.to_pointing_below_radps) && s.to_pointing_below_radps > 0.0))
    throw Error(rate_key + ".below_degps: must be positive and finite");
  if (!(std::isfinite(s.to_detumble_above_radps) && s.to_detumble_above_radps > s.to_pointing_below_radps))
    throw Error(
        "modes.to_detumble.above_degps: must be finite and above " + rate_key +
        ".below_degps (the gap between the two is the hysteresis that keeps the modes from chattering)");
  if (!(std::isfinite(s.hold_s) && s.hold_s >= 0.0))
    throw Error(rate_key + ".hold_s: must be >= 0 and finite");
  if (!(std::isfinite(s.sample_period_s) && s.sample_period_s > 0.0))
    throw Error("modes.sample_period_s: the mode manager is a sampled law: its period must be positive");
  if (!capture) return;
  const double pi = std::numbers::pi;
  if (!(s.capture_to_pointing_below_rad > 0.0 && s.capture_to_pointing_below_rad < pi))
    throw Error("modes.to_pointing.below_deg: must be in (0, 180)");
  if (!(s.pointing_to_capture_above_rad > s.capture_to_pointing_below_rad &&
        s.pointing_to_capture_above_rad <= pi))
    throw Error(
        "modes.back_to_capture.above_deg: must be above modes.to_pointing.below_deg (the gap is the "
        "hysteresis between capture and pointing) and at most 180");
  if (!(std::isfinite(s.capture_hold_s) && s.capture_hold_s >= 0.0))
    throw Error("modes.to_pointing.hold_s: must be >= 0 and finite");
  if (!(std::isfinite(s.capture_below_radps) && s.capture_below_radps >= 0.0))
    throw Error("modes.to_pointing.below_degps: must be >= 0 and finite (0: no rate condition)");
  if (s.capture_below_radps > 0.0 && !(s.capture_below_radps < s.to_detumble_above_radps))
    throw Error("modes.to_pointing.below_degps: must be below modes.to_detumble.above_degps");
  if (s.max_changes < 0) throw Error("modes.max_mode_changes: must be >= 0");
}

ModeManager::ModeManager(std::unique_ptr<Controller> detumble_law, std::unique_ptr<Controller> pointing_law,
                         const ModeSwitching& switching, Mode initial)
    : detumble_(std::move(detumble_law)),
      pointing_(std::move(pointing_law)),
      sw_(switching),
      initial_(initial),
      mode_(initial) {
  if (!detumble_ || !pointing_) throw Error("modes: both the detumble and the pointing law are needed");
  if (initial == capture) throw Error("modes: a manager without a capture law cannot start in capture");
  validate(sw_);
}

ModeManager::ModeManager(std::unique_ptr<Controller> detumble_law, std::unique_ptr<Controller> capture_law,
                         std::unique_ptr<Controller> pointing_law, const ModeSwitching& switching,
                         Mode initial)
    : detumble_(std::move(detumble_law)),
      capture_(std::move(capture_law)),
      pointing_(std::move(pointing_law)),
      sw_(switching),
      initial_(initial),
      mode_(initial) {
  if (!detumble_ || !capture_ || !pointing_)
    throw Error("modes: the detumble, the capture and the pointing law are needed");
  validate(sw_, true);
}

ModeManager::ModeManager(const ModeManager& o)
    : Controller(o),
      detumble_(o.detumble_->clone()),
      capture_(o.capture_ ? o.capture_->clone() : nullptr),
      pointing_(o.pointing_->clone()),
      sw_(o.sw_),
      initial_(o.initial_),
      mode_(o.mode_),
      below_(o.below_),
      below_since_s_(o.below_since_s_),
      changes_(o.changes_) {}

std::string ModeManager::name() const {
  return "modes(" + detumble_->name() + ", " + (capture_ ? capture_->name() + ", " : std::string()) +
         pointing_->name() + ")";
}

void ModeManager::reset() {
  detumble_->reset();
  if (capture_) capture_->reset();
  pointing_->reset();
  mode_ = initial_;
  below_ = false;
  changes_ = 0;
}

bool ModeManager::held(bool met, double t_s, double hold_s) {
  if (!met) return below_ = false;
  if (!below_) below_ = true, below_since_s_ = t_s;
  return t_s - below_since_s_ >= hold_s;
}

void ModeManager::change_to(Mode m) {
  // a law with state of its own (an integral) starts afresh as it takes over; B-dot keeps its
  // filter warm
  if (m == capture) capture_->reset();
  if (m == pointing) pointing_->reset();
  mode_ = m;
  below_ = false;
  ++changes_;
}

Eigen::Vector3d ModeManager::command(const Measurement& m) {
  const double rate = (sw_.inertial_rate ? m.w_bi_radps : m.w_bo_radps).norm();
  if (!capture_) {
    if (mode_ == detumble) {
      if (held(rate < sw_.to_pointing_below_radps, m.t_s, sw_.hold_s)) mode_ = pointing, below_ = false;
    } else if (rate > sw_.to_detumble_above_radps) {
      mode_ = detumble;
      below_ = false;
    }
  } else if (mode_ != detumble && rate > sw_.to_detumble_above_radps) {
    if (!frozen())
      change_to(detumble);
    else if (mode_ == pointing)
      change_to(capture);  // held to capture: its P-D damps the rate as well
  } else if (mode_ == detumble) {
    if (held(rate < sw_.to_pointing_below_radps, m.t_s, sw_.hold_s)) change_to(capture);
  } else {
    // the attitude error to the pointing law's equilibrium (q_eo = q_eb q_bo)
    const double error = (sw_.target_q_bo.conjugate() * m.q_bo).angle_rad();
    if (mode_ == capture) {
      const bool met = !frozen() && error < sw_.capture_to_pointing_below_rad &&
                       (sw_.capture_below_radps == 0.0 || rate < sw_.capture_below_radps);
      if (held(met, m.t_s, sw_.capture_hold_s)) change_to(pointing);
    } else if (error > sw_.pointing_to_capture_above_rad) {
      change_to(capture);
    }
  }
  // every law sees every sample; the active one acts
  const Eigen::Vector3d m_detumble = detumble_->command(m);
  const Eigen::Vector3d m_capture = capture_ ? capture_->command(m) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d m_pointing = pointing_->command(m);
  return mode_ == detumble ? m_detumble : mode_ == capture ? m_capture : m_pointing;
}

}  // namespace magadcs::control
