// The orbit-pointing equilibria of a rigid body (thesis sec. 5.1.2, generalised to a full inertia).
//
// A body at rest in the orbital frame of a circular orbit (w_bo = 0, so w_bi = R_bo w_oi with
// w_oi = -w_c o2, eq. 3.29) turns at the constant body rate w = -w_c o2_b. Euler's equations
// (eq. 3.34) with the gravity-gradient torque (eq. 3.43) then need the torque
//
//   g_hold = w x (I w) - 3 w_c^2 o3_b x (I o3_b) = w_c^2 (o2_b x I o2_b - 3 o3_b x I o3_b)
//
// to hold that attitude. It vanishes exactly when o2 and o3 (hence o1) are principal axes:
// the 24 orientations of the principal axes along the orbital axes are the equilibria (eq.
// 5.6-5.7 is the one with a diagonal inertia and the body axes on the orbital axes). A
// magnetorquer cannot supply a constant torque (never its component along B), so any other
// attitude cannot be held in the mean.
//
// The equilibrium frame e is the principal frame placed on the orbital frame: at equilibrium
// R_eo = 1, so the body attitude there is q_bo = q_be (R_be has the principal axes as columns,
// in body components). The linear model of sec. 5.1.3 is that of the principal moments in e
// (eq. 5.18 with I1, I2, I3 = moments_kgm2), and its state is the attitude of e relative to o.
#pragma once

#include <Eigen/Core>

#include "magadcs/attitude/dynamics.hpp"
#include "magadcs/attitude/quaternion.hpp"

namespace magadcs {

struct Equilibrium {
  Quaternion q_bo;                 // the equilibrium attitude = q_be (q4 >= 0)
  Eigen::Matrix3d R_be = Eigen::Matrix3d::Identity();  // = R_bo there; columns: e1, e2, e3 in body axes
  Eigen::Vector3d moments_kgm2 = Eigen::Vector3d::Ones();  // e_i^T I e_i (principal moments in e order)
  double offset_rad = 0.0;         // rotation angle between the e axes and the body axes
  [[nodiscard]] bool is_identity() const { return R_be == Eigen::Matrix3d::Identity(); }
};

// The torque [N m, body axes] that holds the body at rest at q_bo in the orbital frame of a
// circular orbit of rate w_c (formula above).
Eigen::Vector3d holding_torque(const Inertia& I, const Quaternion& q_bo, double wc_radps);

// The orbit-pointing equilibrium nearest the body axes: of the 24 assignments of the principal
// axes to the orbital axes (signs and order), the one whose rotation from the body axes is the
// smallest. A diagonal inertia gives the identity (the thesis's equilibrium). Where principal
// moments coincide (to 1e-12 relative) the principal axes of that subspace are taken nearest
// the body axes (polar factor of the projection), so the answer is unique and continuous.
Equilibrium orbit_pointing_equilibrium(const Inertia& I);

// The equilibrium at a commanded attitude q_bo_target: it must lie within tolerance_rad of one
// of the 24 principal equilibria (given to the digits of a scenario file), which is then used
// exactly. Throws Error otherwise, naming the holding torque it would need and the nearest
// equilibrium. `what` names the input in the message.
Equilibrium commanded_equilibrium(const Inertia& I, const Quaternion& q_bo_target, double wc_radps,
                                  double tolerance_rad = 1e-3, const std::string& what = "target attitude");

}  // namespace magadcs
