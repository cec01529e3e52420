// Static attitude determination: Wahba's problem from two or more vector observations.
//
// Each observation pairs a unit vector measured in body axes, b_i, with the same direction in
// the reference frame, r_i (the Sun from ephemeris, the field from a model), and the 1-sigma
// angle of the measurement's error, sigma_i (thesis sec. 3.5, eq. 3.46: s_b = R^bi s_i).
// The attitude sought is the matrix A of eq. 3.24 (reference -> body) minimising Wahba's loss
//   L(A) = 1/2 sum_i a_i |b_i - A r_i|^2,   a_i = sigma_tot^2 / sigma_i^2,
//   1/sigma_tot^2 = sum_i 1/sigma_i^2   (so sum a_i = 1: Shuster & Oh 1981's weights).
// With q scalar-last (the thesis's convention, which is Shuster's), L = lambda_0 - q^T K q,
// lambda_0 = sum a_i, and Davenport's matrix
//   B = sum a_i b_i r_i^T,  S = B + B^T,  sigma = tr B,  z = sum a_i b_i x r_i,
//   K = [ S - sigma 1   z ;  z^T   sigma ],
// so the optimal q is K's eigenvector of its largest eigenvalue lambda_max.
//  - q_method: that eigenvector by Eigen's symmetric eigen-solver (Davenport's q-method, the
//    reference of the other two).
//  - quest: lambda_max by Newton-Raphson on K's characteristic equation from lambda_0, then
//    q from the Gibbs vector y = ((lambda_max + sigma) 1 - S)^-1 z (Shuster & Oh 1981); near a
//    rotation of 180 deg, where y is unbounded, the reference vectors are first turned by 180
//    deg about the axis that keeps the rotation farthest from 180 deg (their method of
//    sequential rotations) and the turn is composed back.
//  - triad: the first observation exactly, the second only for the rotation about it
//    (Black 1964); give the more accurate vector first.
// Covariance of the attitude error: the small rotation dtheta [rad] with
// A_true = (1 - [dtheta]x) A_est, in body axes (QUEST's measurement model: each b_i's error
// is perpendicular to it with variance sigma_i^2 per axis, to first order in sigma):
//  - quest, q_method: P = ( sum_i sigma_i^-2 (1 - b_i b_i^T) )^-1 (Shuster & Oh 1981);
//  - triad: P = sigma_1^2 1 + |b_1 x b_2|^-2 [ (sigma_2^2 - sigma_1^2) b_1 b_1^T
//                + sigma_1^2 (b_1.b_2) (b_1 b_2^T + b_2 b_1^T) ]  (Shuster 2004).
// Every function throws Error naming the observation for a zero or non-finite vector or a
// sigma that is not positive and finite, and when the vectors do not determine the attitude
// (fewer than two that are not parallel: kMinSeparation_rad).
#pragma once

#include <Eigen/Core>
#include <span>

#include "magadcs/attitude/quaternion.hpp"

namespace magadcs::determination {

// Two directions closer than this (or than this to opposite) count as parallel: the attitude
// about them is then undetermined to worse than sigma / 1e-6.
inline constexpr double kMinSeparation_rad = 1e-6;

struct VectorObservation {
  Eigen::Vector3d b_body;  // measured direction, body axes (normalised here)
  Eigen::Vector3d r_ref;   // the same direction in the reference frame (normalised here)
  double sigma_rad;        // 1-sigma angular error of b_body
};

struct AttitudeEstimate {
  Quaternion q_br;       // reference -> body (eq. 3.24), q4 >= 0
  Eigen::Matrix3d P_rad2;  // covariance of the attitude error, body axes [rad^2]
  double loss;           // Wahba's loss at the estimate, with the weights a_i above
};

// Two observations: the first is kept exactly.
AttitudeEstimate triad(const VectorObservation& first, const VectorObservation& second);
// Two or more observations.
AttitudeEstimate quest(std::span<const VectorObservation> obs);
AttitudeEstimate q_method(std::span<const VectorObservation> obs);

// The covariance of quest and q_method for these observations (Shuster & Oh 1981).
Eigen::Matrix3d wahba_covariance(std::span<const VectorObservation> obs);

}  // namespace magadcs::determination
