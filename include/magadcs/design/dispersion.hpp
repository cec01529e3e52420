// Dispersions for Monte Carlo campaigns: the distributions a scenario's numbers are drawn from,
// random rotations of a given size for attitudes, and random inertias that stay physical.
// Every draw comes from a RandomStream (magadcs/random.hpp), so run i of a campaign is a
// function of the campaign's seed and i alone.
//
// Distributions, with the parameters a user gives:
//   normal(mean, sd)                 sd >= 0 (0: the mean itself)
//   uniform(lo, hi)                  lo <= hi, on [lo, hi)
//   truncated_normal(mean, sd, lo, hi)  the normal restricted to [lo, hi] (lo < hi), drawn by
//                                    inverting its CDF (exact also far in a tail, where
//                                    rejection would take forever)
//   log_normal(mu, sigma)            exp(N(mu, sigma)): mu, sigma of the logarithm
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

#include "magadcs/attitude/dynamics.hpp"
#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/random.hpp"

namespace magadcs::control {

struct Distribution {
  enum class Kind { normal, uniform, truncated_normal, log_normal };
  Kind kind = Kind::normal;
  double a = 0.0;  // mean, lo or mu
  double b = 0.0;  // sd, hi or sigma
  double lo = -std::numeric_limits<double>::infinity();  // truncated_normal only
  double hi = std::numeric_limits<double>::infinity();
};

// Throws Error "KEY: ..." naming the parameter: a standard deviation below zero, a uniform
// interval with lo > hi, a truncation interval that is empty or holds none of the normal's
// probability (beyond 37 standard deviations), non-finite parameters.
void validate(const Distribution& d, const std::string& key);
double sample(const Distribution& d, RandomStream& rng);

// A rotation by exactly angle_rad about an axis uniform on the sphere (an attitude dispersed
// "by a given size"): its quaternion, scalar last.
Quaternion random_rotation(double angle_rad, RandomStream& rng);

// A perturbed inertia: principal moments J_i (1 + moment_sd_rel N(0, 1)) and principal axes
// turned by a rotation of N(0, axis_sd_rad) size about a uniform axis; draws that are not
// physical (not positive definite, or breaking J1 + J2 >= J3) are drawn again, so the moments'
// distribution is thinned near the edge of what is physical. Throws Error after 1000
// rejections in a row (a dispersion too wide for the body), and for negative or non-finite
// spreads.
Inertia perturb_inertia(const Inertia& nominal, double moment_sd_rel, double axis_sd_rad, RandomStream& rng);

}  // namespace magadcs::control
