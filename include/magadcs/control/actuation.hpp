// Turning a control demand into a magnetic moment perpendicular to B, and actuator limits.
//
// A magnetic torque M x B has no component along B. Two ways of choosing M:
//  - projection of a desired torque (sec. 4.1.3): the attainable torque is the part of the
//    ideal torque g_i perpendicular to B, g = g_i - (g_i . B^) B^ (eq. 4.11-4.12), made by
//    M = (B x g) / |B|^2 (eq. 4.13), which is perpendicular to B;
//  - the mapping of a moment demand M~ (eq. 5.4, after Wisniewski): M = (B x M~) / |B|, so that
//    M x B = |B| (M~ - (M~ . B^) B^) and I^-1 g_m = G(t) M~ with G(t) of eq. 5.37. Eq. 5.4 as
//    printed, M = (M~ x B) / |B|, gives I^-1 g_m = -G M~, the opposite sign to eq. 5.5 and
//    5.37 (thesis-errata item 2); magadcs uses the sign that agrees with eq. 5.5 and 5.37.
// For a desired torque g, mapping M~ = g / |B| gives exactly the projection.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace magadcs::control {

enum class MomentLaw {
  projection,  // the law's output is a torque [N m], projected (eq. 4.11-4.13)
  mapping,     // the law's output is a moment demand M~ [A m^2], mapped (eq. 5.4 with eq. 5.5's sign)
};

// eq. 4.13 applied to the projected torque; throws Error when |B| is zero or not finite.
Eigen::Vector3d moment_from_torque(const Eigen::Vector3d& torque_Nm, const Eigen::Vector3d& B_T);
// eq. 5.4 (sign of eq. 5.5); throws Error when |B| is zero or not finite.
Eigen::Vector3d moment_from_mapping(const Eigen::Vector3d& M_tilde_Am2, const Eigen::Vector3d& B_T);

// The same two, inline, for a caller that already has |B|^2 (the simulator's right-hand side
// takes it from the field in ECI, off the attitude's chain of operations: a rotation keeps the
// norm). B2_T2 must be |B_T|^2 to rounding; the checks are those of the two above.
[[noreturn]] void throw_unusable_field(double B2_T2);
// a x b written out: GCC leaves Eigen's cross() out of line in the simulator's hot loop
[[gnu::always_inline]] inline Eigen::Vector3d cross_product(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return {a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(), a.x() * b.y() - a.y() * b.x()};
}
[[gnu::always_inline]] inline double checked_field_norm2(double B2_T2) {
  if (!std::isfinite(B2_T2) || !(B2_T2 > 0.0)) throw_unusable_field(B2_T2);
  return B2_T2;
}
[[gnu::always_inline]] inline Eigen::Vector3d moment_from_torque(const Eigen::Vector3d& g, const Eigen::Vector3d& B, double B2) {
  const double inv_b2 = 1.0 / checked_field_norm2(B2);  // a product, not a quotient, after the cross
  const Eigen::Vector3d g_att = g - (g.dot(B) * inv_b2) * B;  // eq. 4.11-4.12
  return cross_product(B, g_att) * inv_b2;                    // eq. 4.13
}
[[gnu::always_inline]] inline Eigen::Vector3d moment_from_mapping(const Eigen::Vector3d& Mt, const Eigen::Vector3d& B, double B2) {
  const double inv_b = 1.0 / std::sqrt(checked_field_norm2(B2));
  return cross_product(B, Mt) * inv_b;  // eq. 5.4 with the sign of eq. 5.5 (errata item 2)
}

// Magnetorquer limits per body axis [A m^2]; a non-positive or infinite limit means none.
struct MomentLimits {
  Eigen::Vector3d max_Am2 = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  bool keep_direction =
      false;  // scale the whole vector (keeps M perpendicular to B) instead of clipping each axis
};
Eigen::Vector3d apply_limits(const Eigen::Vector3d& M_Am2, const MomentLimits& limits);

}  // namespace magadcs::control
