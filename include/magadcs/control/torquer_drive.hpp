// The torquers' drive electronics (docs/hardware_loop.md): how a commanded moment becomes the
// moment the coils carry.
//
// The flight computer runs a cycle of period T (the controller's sample period). At t_k = k T
// the coils are switched off for the blanking window t_b, so that their field has decayed when
// the magnetometer is read at t_k + t_b; the law's command (after the moment limits, quantised
// to the PWM's duty steps) is then applied for the duty fraction d of the rest of the period,
// d (T - t_b), and the coils are off until t_(k+1). With t_b = 0 and d = 1 this is the
// zero-order hold of a sampled law.
//
// Each coil is a series L-R circuit: its current, and so its moment, moves toward the target
// exponentially with the time constant tau = L / R,
//   m(t) = m* + (m(t_s) - m*) exp(-(t - t_s) / tau)        after a switch at t_s to target m*,
// continuous through the switches (tau = 0: a step). A PWM drive switches the coil between
// the supply and a freewheeling path at a rate far above 1 / tau, so the coil's current is its
// mean, the duty times the full current I_f = m_max / (N A): the duty, and so the moment, is
// quantised to 1 / levels of full scale.
//
// Power drawn from the supply (the drive's own losses left out):
// - pwm: the coil's dissipation P = i^2 R (eq. A.2, i = m / (N A), eq. A.1): with freewheeling
//   the supply gives V I only in the on-time, V = I_f R, duty delta = i / I_f: delta V i = i^2 R;
// - linear: a linear current regulator from the supply V = I_f R draws V |i| = |i| I_f R, the
//   coil's i^2 R and the regulator's loss (V - i R) |i| together.
#pragma once

#include <Eigen/Core>

#include "magadcs/control/actuation.hpp"

namespace magadcs::control {

enum class DriveKind { linear, pwm };
// How a moment becomes a whole number of duty steps: the nearest step, or the nearest step of
// the moment plus the residual the earlier cycles left (error feedback: a first-order
// sigma-delta modulator, so that over cycles the mean moment is the mean command, not the
// command rounded; a demand under half a step is not lost in a dead zone).
enum class Quantisation { nearest, error_feedback };

struct TorquerSpec {
  Eigen::Vector3d time_constant_s = Eigen::Vector3d::Zero();  // tau = L / R per axis; 0: a step
  int pwm_levels = 0;        // the duty's steps over full scale (e.g. 255); 0: not quantised
  double duty = 1.0;         // d: fraction of T - t_b the coils may be on, (0, 1]
  double blanking_s = 0.0;   // t_b: coils off at the start of each period
  DriveKind drive = DriveKind::pwm;
  Quantisation quantisation = Quantisation::nearest;  // with pwm_levels > 0
  Eigen::Vector3d resistance_ohm = Eigen::Vector3d::Zero();  // R per axis; 0: no power figure
  Eigen::Vector3d turns_area_m2 = Eigen::Vector3d::Zero();   // N A_c per axis [A m^2 per A]

  // No time constant, no quantisation, no blanking, duty 1: the command is applied as it is.
  [[nodiscard]] bool ideal() const {
    return time_constant_s.isZero(0.0) && pwm_levels == 0 && duty == 1.0 && blanking_s == 0.0;
  }
  [[nodiscard]] bool has_power() const { return (resistance_ohm.array() > 0.0).any(); }
};

// Throws Error naming the field: a negative or non-finite time constant or blanking window, a
// duty outside (0, 1], levels below 0 or above 2^20, a negative resistance or N A, a resistance
// without N A, PWM levels or a linear drive with resistances without a finite moment limit on
// every axis (the full scale). The blanking window against the flight computer's period is a
// rule of the scenario (sim/rules.hpp).
void validate(const TorquerSpec& spec, const MomentLimits& limits);

class TorquerDrive {
 public:
  TorquerDrive(const TorquerSpec& spec, const MomentLimits& limits);

  // The target for a moment already within the limits: quantised to the PWM's duty steps
  // (the nearest step; no residual is kept).
  [[nodiscard]] Eigen::Vector3d target(const Eigen::Vector3d& m_limited_Am2) const;
  // The same as the cycle's quantisation: with Quantisation::error_feedback the residual of the
  // earlier cycles is added first and the new residual kept (within half a step per axis).
  Eigen::Vector3d quantise(const Eigen::Vector3d& m_limited_Am2);
  // From t on the coils head for target (the moment stays continuous through the switch).
  void switch_to(double t_s, const Eigen::Vector3d& target_Am2);
  // The same where the moment at t is known (moment(t), e.g. an Interval's m_end).
  void switch_to(double t_s, const Eigen::Vector3d& target_Am2, const Eigen::Vector3d& m_now_Am2) {
    m_switch_ = m_now_Am2, t_switch_ = t_s, target_ = target_Am2;
  }
  [[nodiscard]] const Eigen::Vector3d& target() const { return target_; }
  // The coils' moment at t (not before the last switch).
  [[nodiscard]] Eigen::Vector3d moment(double t_s) const;
  // Its mean over [t0, t1] (both after the last switch), exact: what an RK4 step applies, so
  // that a transient much shorter than the step keeps its impulse.
  [[nodiscard]] Eigen::Vector3d mean_moment(double t0_s, double t1_s) const;
  // The energy the coils draw over [t0, t1] (after the last switch) [J], exact.
  [[nodiscard]] double energy_J(double t0_s, double t1_s) const;
  // int |m|^2 dt over [t0, t1] (after the last switch) [A^2 m^4 s], exact.
  [[nodiscard]] double moment_squared_integral(double t0_s, double t1_s) const;
  // The three above over [t0, t1] at once, with the moment at t1: two transcendental functions
  // per axis in a transient (exp(-a/tau) and expm1(-(b - a)/tau) give every integral), none after
  // it (the simulator's flight cycle calls this once per interval between its events).
  struct Interval {
    Eigen::Vector3d m1_integral = Eigen::Vector3d::Zero();  // int m dt [A m^2 s]
    double m2_integral = 0.0;  // int |m|^2 dt [A^2 m^4 s]
    double energy_J = 0.0;
    Eigen::Vector3d m_end = Eigen::Vector3d::Zero();
  };
  [[nodiscard]] Interval integrate(double t0_s, double t1_s) const;
  // The power at the moment m [W].
  [[nodiscard]] double power_W(const Eigen::Vector3d& m_Am2) const;
  // The signed duty of a target per axis (target / m_max; 0 without a limit).
  [[nodiscard]] Eigen::Vector3d duty_of(const Eigen::Vector3d& target_Am2) const;
  [[nodiscard]] bool dynamic() const { return dynamic_; }  // some tau > 0
  [[nodiscard]] const TorquerSpec& spec() const { return spec_; }

 private:
  [[nodiscard]] double linear_energy_split(int i, double a, double b) const;
  TorquerSpec spec_;
  Eigen::Vector3d max_;  // full scale per axis (the limits; infinity where none)
  bool dynamic_;
  double t_switch_ = 0.0;
  Eigen::Vector3d m_switch_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d residual_ = Eigen::Vector3d::Zero();  // error feedback's carry [A m^2]
};

}  // namespace magadcs::control
