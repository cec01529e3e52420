// The linearised equations (thesis sec. 5.1.3-5.1.6): F, G(t), G-bar. See linear_model.hpp.
#include "magadcs/design/linear_model.hpp"

#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <sstream>

#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/error.hpp"
#include "magadcs/orbit/orbital_frame.hpp"

namespace magadcs::control {
namespace {

constexpr double kSecondsPerYear = 365.25 * 86400.0;

void require(bool ok, const std::string& what) {
  if (!ok) throw Error("linear model: " + what);
}

orbit::KeplerOrbit reference_orbit(const sim::Scenario& sc) {
  orbit::Elements el;
  try {
    el = orbit::to_elements(sc.orbit0, sc.mu);
  } catch (const Error& e) {
    throw Error(std::string("linear model: the orbit has no period: ") + e.what());
  }
  if (!(el.e < 1.0)) {
    std::ostringstream os;
    os << "linear model: the orbit has no period (e = " << el.e << " >= 1); the averaged and periodic"
       << " models of sec. 5.1.5-5.1.6 need a closed orbit";
    throw Error(os.str());
  }
  return orbit::KeplerOrbit(el, sc.mu);
}

}  // namespace

ReferenceMotion::ReferenceMotion(const sim::Scenario& sc)
    : field_(sc.field),
      orbit_(reference_orbit(sc)),
      theta0_rad_(sc.field.theta_g0_rad ? *sc.field.theta_g0_rad : sc.epoch.gmst_rad()),
      year0_(sc.epoch.decimal_year()) {
  require(field_.dipole || field_.model, "the scenario has no field model");
}

Eigen::Vector3d ReferenceMotion::B_orbit_T(double t_s) const {
  const orbit::State s = orbit_.state(t_s);
  const double th = theta0_rad_ + field_.earth_rate_radps * t_s;  // eq. 3.19
  const double c = std::cos(th), sn = std::sin(th);
  const Eigen::Vector3d& r = s.r_eci_m;
  const Eigen::Vector3d r_e(c * r.x() + sn * r.y(), -sn * r.x() + c * r.y(), r.z());  // ECI -> ECEF
  const Eigen::Vector3d B_e = field_.dipole ? field_.dipole->ecef(r_e)
                                            : field_.model->ecef(year0_ + t_s / kSecondsPerYear, r_e, field_.options);
  const Eigen::Vector3d B_i(c * B_e.x() - sn * B_e.y(), sn * B_e.x() + c * B_e.y(), B_e.z());
  return orbit::R_oi(s) * B_i;
}

Mat6 linear_F(double I1, double I2, double I3, double wc) {
  const double s1 = (I2 - I3) / I1, s2 = (I3 - I1) / I2, s3 = (I1 - I2) / I3;  // eq. 5.19
  Mat6 F = Mat6::Zero();                                                        // eq. 5.18
  F.topRightCorner<3, 3>().setIdentity();
  F(3, 0) = -4.0 * wc * wc * s1;
  F(3, 5) = wc - wc * s1;
  F(4, 1) = 3.0 * wc * wc * s2;
  F(5, 2) = wc * wc * s3;
  F(5, 3) = -wc - wc * s3;
  return F;
}

LinearModel::LinearModel(const sim::Scenario& sc, const LinearModelOptions& opt)
    : opt_(opt), ref_(sc), eq_(sim::equilibrium(sc)), q_eb_(eq_.q_bo.conjugate()) {
  require(opt.orbits >= 1, "orbits must be >= 1 (got " + std::to_string(opt.orbits) + ")");
  require(std::isfinite(opt.t0_s), "t0_s is not finite");
  require(std::isfinite(opt.gbar_rtol) && opt.gbar_rtol > 0.0, "gbar_rtol must be positive");
  // the principal moments in e (attitude/equilibrium.hpp): the body of eq. 5.18 is e
  const Eigen::Vector3d& J = eq_.moments_kgm2;
  I_inv_ = J.cwiseInverse().asDiagonal();
  wc_ = ref_.orbital_rate_radps();
  F_ = linear_F(J[0], J[1], J[2], wc_);
  sigma_ = {(J[1] - J[2]) / J[0], (J[2] - J[0]) / J[1], (J[0] - J[1]) / J[2]};

  // G-bar (eq. 5.39): composite Gauss-Legendre (15 points per panel), panels doubled until
  // two estimates agree. The field is smooth along the orbit, so this converges fast; the
  // integrand is not exactly periodic (the Earth turns), so the trapezoidal rule's spectral
  // accuracy on periodic functions would not apply.
  using Rule = boost::math::quadrature::gauss<double, 15>;
  const double a = opt.t0_s, span = span_s();
  auto estimate = [&](int panels) {
    Mat63 sum = Mat63::Zero();
    const double h = span / panels;
    const auto& x = Rule::abscissa();
    const auto& w = Rule::weights();
    for (int p = 0; p < panels; ++p) {
      const double mid = a + (p + 0.5) * h, half = 0.5 * h;
      for (std::size_t k = 0; k < x.size(); ++k) {
        if (x[k] == 0.0) {
          sum += w[k] * half * G(mid);
          ++G_bar_evals_;
        } else {
          sum += w[k] * half * (G(mid - half * x[k]) + G(mid + half * x[k]));
          G_bar_evals_ += 2;
        }
      }
    }
    return Mat63(sum / span);
  };
  int panels = 4 * opt.orbits;
  Mat63 prev = estimate(panels);
  for (int it = 0;; ++it) {
    panels *= 2;
    const Mat63 next = estimate(panels);
    G_bar_err_ = (next - prev).cwiseAbs().maxCoeff();
    prev = next;
    if (G_bar_err_ <= opt.gbar_rtol * next.cwiseAbs().maxCoeff() || it == 8) break;
  }
  G_bar_ = prev;
}

Mat63 LinearModel::G_of_field(const Eigen::Vector3d& B) const {
  const double b = B.norm();
  if (!(b > 0.0) || !std::isfinite(b)) {
    std::ostringstream os;
    os << "linear model: the field is zero or not finite on the reference orbit (|B| = " << b
       << " T); the mapping of eq. 5.4 divides by |B|";
    throw Error(os.str());
  }
  const Eigen::Matrix3d BxBx = skew(B) * skew(B);
  double scale = (opt_.law == MomentLaw::mapping) ? 1.0 / b : 1.0 / (b * b);
  if (opt_.form == StateForm::quaternion) scale *= 0.5;  // thesis-errata item 4
  Mat63 G = Mat63::Zero();
  G.bottomRows<3>() = -scale * I_inv_ * BxBx;  // eq. 5.37
  return G;
}

Mat63 LinearModel::G(double t_s) const { return G_of_field(ref_.B_orbit_T(t_s)); }

InputMatrixFn LinearModel::input_fn() const {
  return [this](double t) { return G(t); };
}

Vec6 LinearModel::state_of(const Quaternion& q_bo_in, const Eigen::Vector3d& w_bo_in) const {
  // of the e frame: q_eo = q_eb q_bo, w_eo = R_eb w_bo
  const Quaternion q = eq_.is_identity() ? q_bo_in.normalized().canonical() : (q_eb_ * q_bo_in.normalized()).canonical();
  const Eigen::Vector3d w_bo = eq_.is_identity() ? w_bo_in : Eigen::Vector3d(eq_.R_be.transpose() * w_bo_in);
  Vec6 x;
  if (opt_.form == StateForm::quaternion) {
    x.head<3>() = q.vec();
    x.tail<3>() = quaternion_rate(q.coeffs(), w_bo).head<3>();  // eq. 3.42
  } else {
    x.head<3>() = euler123_from_matrix(q.matrix());
    x.tail<3>() = w_bo;  // eq. 5.14
  }
  return x;
}

void LinearModel::attitude_of(const Vec6& x, Quaternion& q_bo, Eigen::Vector3d& w_bo) const {
  if (opt_.form == StateForm::quaternion) {
    const Eigen::Vector3d v = x.head<3>();
    const double s2 = 1.0 - v.squaredNorm();
    q_bo = Quaternion(v.x(), v.y(), v.z(), s2 > 0.0 ? std::sqrt(s2) : 0.0).normalized();
    w_bo = 2.0 * x.tail<3>();  // eq. 5.28, small angles
  } else {
    q_bo = Quaternion::from_matrix(matrix_from_euler123(x.head<3>())).canonical();
    w_bo = x.tail<3>();
  }
  if (!eq_.is_identity()) {  // e -> body: q_bo = q_be q_eo, w_bo = R_be w_eo
    q_bo = (eq_.q_bo * q_bo).normalized();
    w_bo = eq_.R_be * w_bo;
  }
}

}  // namespace magadcs::control
