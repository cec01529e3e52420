// The periodic Riccati differential equation by multiple shooting and doubling; see
// periodic_riccati.hpp for the problem, the sources and the automatic sizes.
//
// Hamiltonian system. If P(t) solves -P' = A^T P + P A - P S P + Q (S = B R^-1 B^T) and
// x' = (A - S P) x, then z = [x; lambda] with lambda = P x solves
//   z' = H(t) z,   H = [A, -S; -Q, -A^T]
// (lambda' = P' x + P (A - S P) x = -Q x - A^T P x). So the transition matrix Phi of H over an
// interval [t_a, t_b] maps the graph {[x; P(t_a) x]} onto {[x; P(t_b) x]}.
//
// Interval maps. Writing Phi = [F11 F12; F21 F22] and solving z_b = Phi z_a for (x_b, lambda_a)
// in terms of (x_a, lambda_b) (F22 is close to I on a short interval):
//   x_b      = E x_a - W lambda_b,     E = F11 - F12 F22^-1 F21,  W = -F12 F22^-1
//   lambda_a = Y x_a + E^T lambda_b,   Y = -F22^-1 F21,           E^T = F22^-1 (Phi symplectic)
// With lambda_b = P_b x_b: x_b = (I + W P_b)^-1 E x_a and
//   P_a = Y + E^T P_b (I + W P_b)^-1 E                                                   (2)
// the backward Riccati map of the interval. Y = P_a for P_b = 0 is the cost-to-go of the
// interval with zero terminal cost (>= 0) and W its Gramian of S under that optimal feedback
// (>= 0): for dt -> 0, E = I + A dt, W = S dt, Y = Q dt, and (2) becomes P_a = P_b - P' dt.
// I + W P_b has eigenvalues >= 1 (W P_b is similar to W^1/2 P_b W^1/2 >= 0), so (2) is always
// defined and the inverse is well conditioned relative to the sizes of W and P_b. RK4 is not
// symplectic: E is taken as the mean of F11 - F12 F22^-1 F21 and F22^-T (they agree to the
// integration error), and W, Y are symmetrised.
//
// Composition (interval 1 = [t_a, t_b], then 2 = [t_b, t_c]; eliminate x_b, lambda_b):
//   M = (I + W1 Y2)^-1
//   E = E2 M E1,   W = W2 + E2 M W1 E2^T,   Y = Y1 + E1^T Y2 M E1                         (3)
// (I - Y2 (I + W1 Y2)^-1 W1 = (I + Y2 W1)^-1 = M^T makes the lambda coefficient E^T again).
// The period map is the composition (3) of the N interval triples, and the doubling is (3) of
// the period map with itself: after j doublings (E_j, W_j, Y_j) is the map over 2^j periods,
// Y_j the cost-to-go over 2^j periods with zero terminal cost. It increases monotonically to
// the smallest periodic PSD solution P(t0), which is the stabilising one when (A, Q) is
// detectable; E_j -> 0 like the closed-loop monodromy to the power 2^j, so Y_j - P(t0) =
// O(rho^(2^(j+1))). Stop: ||Y_j+1 - Y_j||_F <= 1e-14 ||Y_j+1||_F (quadratic convergence: the
// remaining changes are then below rounding).
//
// Nodes: the backward sweep of (2) from P(t0 + T) = P(t0) through the intervals gives P(t_k);
// the sweep is stable (each map contracts errors by the closed-loop transition squared). The
// closed-loop transition of interval k is Psi_k = (I + W_k P_k+1)^-1 E_k, the monodromy the
// product of the Psi_k (entries decay, so the product is safe to form), its eigenvalues the
// multipliers. P_dot from (1) at the nodes; the interpolation check compares the Hermite cubic at
// each interval's midpoint with (2) applied over the interval's second half.
//
// Why this method: the doubling needs only n x n products and LU solves of I + W Y (no
// eigenvalue reordering, no product of transition matrices), converges quadratically even for
// multipliers near the unit circle (40 doublings reach rho^(2^40) for rho = 1 - 1e-10), and
// stays bounded where exp(|lambda| T) overflows. Backward iteration of (2) period by period
// (the "Riccati map" iteration) converges linearly at rho^2 per period: tens of periods for
// HokieSat's rho ~ 0.55, thousands near rho = 1; a periodic Schur method (SLICOT MB03VD/MB03WD
// and a periodic reordering) handles undetectable (A, Q) too but is far more code for no gain
// on the detectable problems of the thesis.
//
// Thread safety: no static mutable state.
#include "magadcs/design/periodic_riccati.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <utility>

#include "magadcs/error.hpp"

namespace magadcs::control {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

constexpr const char* kWho = "solve_periodic_riccati";
constexpr int kRateSamples = 128;       // samples of |H| for the automatic sizes
constexpr double kRateMargin = 1.1;     // added to the sampled maximum
constexpr double kStopRel = 1e-14;      // doubling stop, relative change of Y
constexpr double kStableMargin = 1e-9;  // spectral radius must be below 1 - this
constexpr double kPsdTol = 1e-8;        // lambda_min(P) >= -kPsdTol ||P||_2
constexpr double kDiagnoseTol = 1e-9;   // relative Gramian form below which a mode counts as lost
constexpr double kBisectFactor = 10.0;  // bisect where the midpoint check exceeds this times tolerance
constexpr int kMaxBisections = 20;      // levels of bisection below a shooting interval

std::string num(double v) { return format_number(v, 17); }
std::string num_c(std::complex<double> z) {
  return "(" + format_number(z.real(), 10) + ", " + format_number(z.imag(), 10) + "i)";
}

MatrixXd sym(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }

// The cubic Hermite interpolant on [ta, tb] with values Pa, Pb and derivatives Pda, Pdb, at t.
MatrixXd hermite(double ta, double tb, const MatrixXd& Pa, const MatrixXd& Pb, const MatrixXd& Pda,
                 const MatrixXd& Pdb, double t) {
  const double dt = tb - ta, th = (t - ta) / dt, th2 = th * th, th3 = th2 * th;
  return (2.0 * th3 - 3.0 * th2 + 1.0) * Pa + ((th3 - 2.0 * th2 + th) * dt) * Pda +
         (3.0 * th2 - 2.0 * th3) * Pb + ((th3 - th2) * dt) * Pdb;
}

struct Triple {
  MatrixXd E, W, Y;
};

Triple triple_of(const MatrixXd& Phi, Index n) {
  const MatrixXd F11 = Phi.topLeftCorner(n, n), F12 = Phi.topRightCorner(n, n);
  const MatrixXd F21 = Phi.bottomLeftCorner(n, n), F22 = Phi.bottomRightCorner(n, n);
  const MatrixXd F22inv = F22.partialPivLu().inverse();
  const MatrixXd G = F12 * F22inv;
  Triple t;
  t.W = sym(-G);
  t.Y = sym(-F22inv * F21);
  t.E = 0.5 * (F11 - G * F21 + F22inv.transpose());
  return t;
}

// (3): first over [t_a, t_b], then second over [t_b, t_c].
Triple compose(const Triple& a, const Triple& b) {
  const Index n = a.E.rows();
  const Eigen::PartialPivLU<MatrixXd> lu(MatrixXd::Identity(n, n) + a.W * b.Y);
  const MatrixXd ME = lu.solve(a.E);  // M E1
  const MatrixXd MW = lu.solve(a.W);  // M W1
  Triple c;
  c.E = b.E * ME;
  c.W = sym(b.W + b.E * MW * b.E.transpose());
  c.Y = sym(a.Y + a.E.transpose() * b.Y * ME);
  return c;
}

// (2): P at the start of the interval from P at its end; Psi the closed-loop transition.
MatrixXd riccati_map(const Triple& t, const MatrixXd& P_end, MatrixXd* Psi) {
  const Index n = t.E.rows();
  const MatrixXd Z = (MatrixXd::Identity(n, n) + t.W * P_end).partialPivLu().solve(t.E);
  if (Psi != nullptr) *Psi = Z;
  return sym(t.Y + t.E.transpose() * P_end * Z);
}

MatrixXd hamiltonian(const MatrixXd& A, const MatrixXd& S, const MatrixXd& Q) {
  const Index n = A.rows();
  MatrixXd H(2 * n, 2 * n);
  H << A, -S, -Q, -A.transpose();
  return H;
}

// One classical RK4 step of X' = H(t) X with H at t, t + h/2, t + h.
void rk4_step(MatrixXd& X, const MatrixXd& H0, const MatrixXd& Hh, const MatrixXd& H1, double h) {
  const MatrixXd k1 = H0 * X;
  const MatrixXd k2 = Hh * (X + 0.5 * h * k1);
  const MatrixXd k3 = Hh * (X + 0.5 * h * k2);
  const MatrixXd k4 = H1 * (X + h * k3);
  X += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// sqrt(||D^-1 M D||_1 ||D^-1 M D||_inf) for M >= 0 entrywise, D from Osborne's balancing.
double balanced_bound(const MatrixXd& M) {
  const Index n = M.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  for (int sweep = 0; sweep < 40; ++sweep) {
    bool changed = false;
    for (Index i = 0; i < n; ++i) {
      double r = 0.0, c = 0.0;
      for (Index j = 0; j < n; ++j) {
        if (j == i) continue;
        r += M(i, j) * d(j) / d(i);
        c += M(j, i) * d(i) / d(j);
      }
      if (r <= 0.0 || c <= 0.0) continue;
      const double f = std::clamp(std::sqrt(c / r), 1e-4, 1e4);
      if (std::abs(f - 1.0) > 1e-3) changed = true;
      d(i) /= f;
    }
    if (!changed) break;
  }
  MatrixXd Bal(n, n);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) Bal(i, j) = M(i, j) * d(j) / d(i);
  return std::sqrt(Bal.colwise().sum().maxCoeff() * Bal.rowwise().sum().maxCoeff());
}

// Evaluates A and B with the size and finiteness checks; counts the calls.
struct System {
  const std::function<MatrixXd(double)>& A;
  const std::function<MatrixXd(double)>& B;
  MatrixXd Q, R_inv;
  Index n, m;
  long calls = 0;

  void eval(double t, MatrixXd& A_t, MatrixXd& B_t) {
    A_t = A(t);
    B_t = B(t);
    ++calls;
    if (A_t.rows() != n || A_t.cols() != n)
      throw Error(std::string(kWho) + ": A(t) at t = " + num(t) + " s is " + std::to_string(A_t.rows()) +
                  " x " + std::to_string(A_t.cols()) + ", expected " + std::to_string(n) + " x " +
                  std::to_string(n) + " (the size of Q)");
    if (B_t.rows() != n || B_t.cols() != m)
      throw Error(std::string(kWho) + ": B(t) at t = " + num(t) + " s is " + std::to_string(B_t.rows()) +
                  " x " + std::to_string(B_t.cols()) + ", expected " + std::to_string(n) + " x " +
                  std::to_string(m) + " (rows of Q by rows of R)");
    if (!A_t.allFinite())
      throw Error(std::string(kWho) + ": A(t) has a non-finite entry at t = " + num(t) + " s");
    if (!B_t.allFinite())
      throw Error(std::string(kWho) + ": B(t) has a non-finite entry at t = " + num(t) + " s");
  }
  MatrixXd S_of(const MatrixXd& B_t) const { return sym(B_t * R_inv * B_t.transpose()); }
  MatrixXd H_at(double t, MatrixXd* A_out = nullptr, MatrixXd* B_out = nullptr) {
    MatrixXd A_t, B_t;
    eval(t, A_t, B_t);
    MatrixXd H = hamiltonian(A_t, S_of(B_t), Q);
    if (A_out != nullptr) *A_out = std::move(A_t);
    if (B_out != nullptr) *B_out = std::move(B_t);
    return H;
  }
};

void check_weight(const MatrixXd& M, const char* name, bool definite) {
  if (M.rows() < 1 || M.rows() != M.cols())
    throw Error(std::string(kWho) + ": " + name + " must be square and non-empty (got " +
                std::to_string(M.rows()) + " x " + std::to_string(M.cols()) + ")");
  if (!M.allFinite()) throw Error(std::string(kWho) + ": " + name + " has a non-finite entry");
  const double scale = M.cwiseAbs().maxCoeff();
  if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw Error(std::string(kWho) + ": " + name + " is not symmetric (max |" + name + " - " + name +
                "^T| = " + format_number((M - M.transpose()).cwiseAbs().maxCoeff()) + ")");
  const Eigen::VectorXd ev =
      Eigen::SelfAdjointEigenSolver<MatrixXd>(sym(M), Eigen::EigenvaluesOnly).eigenvalues();
  const double lo = ev.minCoeff(), hi = ev.cwiseAbs().maxCoeff();
  if (definite) {
    if (!(lo > static_cast<double>(M.rows()) * std::numeric_limits<double>::epsilon() * hi))
      throw Error(std::string(kWho) + ": " + name + " is not positive definite (smallest eigenvalue " +
                  format_number(lo) + ", largest " + format_number(hi) + ")");
  } else if (lo < -1e-12 * hi) {
    throw Error(std::string(kWho) + ": " + name + " is not positive semi-definite (smallest eigenvalue " +
                format_number(lo) + ", largest " + format_number(hi) + ")");
  }
}

// The cause when no stabilising solution was found: the open-loop monodromy M over the period
// and the Gramians W_c = int Phi(T, s) S Phi(T, s)^T ds, W_o = int Phi(s, 0)^T Q Phi(s, 0) ds, by
// RK4 on the same grid. An open-loop multiplier mu with |mu| >= 1 - kStableMargin is
// uncontrollable when w^H W_c w ~ 0 for its left eigenvector w, unobserved when v^H W_o v ~ 0
// for its right eigenvector v.
[[noreturn]] void diagnose(System& sys, double t0, double T, long steps, const std::string& found) {
  const Index n = sys.n;
  const double h = T / static_cast<double>(steps);
  MatrixXd X = MatrixXd::Identity(n, n), Wc = MatrixXd::Zero(n, n), Wo = MatrixXd::Zero(n, n);
  // y = [X, Wc, Wo]: X' = A X, Wc' = A Wc + Wc A^T + S, Wo' = X^T Q X
  auto rhs = [&](const MatrixXd& A_t, const MatrixXd& S_t, const MatrixXd& x, const MatrixXd& wc,
                 MatrixXd& dx, MatrixXd& dwc, MatrixXd& dwo) {
    dx = A_t * x;
    dwc = A_t * wc + wc * A_t.transpose() + S_t;
    dwo = x.transpose() * sys.Q * x;
  };
  MatrixXd A0, B0, Ah, Bh, A1, B1;
  sys.eval(t0, A0, B0);
  for (long j = 0; j < steps; ++j) {
    const double t = t0 + T * static_cast<double>(j) / static_cast<double>(steps);
    sys.eval(t + 0.5 * h, Ah, Bh);
    sys.eval(t0 + T * static_cast<double>(j + 1) / static_cast<double>(steps), A1, B1);
    const MatrixXd S0 = sys.S_of(B0), Sh = sys.S_of(Bh), S1 = sys.S_of(B1);
    MatrixXd x1, c1, o1, x2, c2, o2, x3, c3, o3, x4, c4, o4;
    rhs(A0, S0, X, Wc, x1, c1, o1);
    rhs(Ah, Sh, X + 0.5 * h * x1, Wc + 0.5 * h * c1, x2, c2, o2);
    rhs(Ah, Sh, X + 0.5 * h * x2, Wc + 0.5 * h * c2, x3, c3, o3);
    rhs(A1, S1, X + h * x3, Wc + h * c3, x4, c4, o4);
    X += h / 6.0 * (x1 + 2.0 * x2 + 2.0 * x3 + x4);
    Wc += h / 6.0 * (c1 + 2.0 * c2 + 2.0 * c3 + c4);
    Wo += h / 6.0 * (o1 + 2.0 * o2 + 2.0 * o3 + o4);
    A0 = A1;
    B0 = B1;
  }
  Wc = sym(Wc);
  Wo = sym(Wo);
  const double nc = Wc.norm(), no = Wo.norm();
  Eigen::EigenSolver<MatrixXd> right(X), left(MatrixXd(X.transpose()));
  const Eigen::VectorXcd& mu = right.eigenvalues();
  const Eigen::VectorXcd& mu_left = left.eigenvalues();
  for (int pass = 0; pass < 2; ++pass) {  // controllability first: it rules out any solution
    for (Index i = 0; i < n; ++i) {
      if (std::abs(mu(i)) < 1.0 - kStableMargin) continue;
      if (pass == 0) {
        Index jl = 0;
        (mu_left.array() - mu(i)).abs().minCoeff(&jl);
        const Eigen::VectorXcd w = left.eigenvectors().col(jl).normalized();
        const double c =
            nc > 0.0 ? std::abs((w.adjoint() * Wc.cast<std::complex<double>>() * w)(0)) / nc : 0.0;
        if (c <= kDiagnoseTol)
          throw Error(std::string(kWho) +
                      ": no periodic stabilising solution: (A, B) is not stabilisable: the "
                      "open-loop Floquet multiplier " +
                      num_c(mu(i)) + " (|mu| = " + format_number(std::abs(mu(i))) +
                      ") over [t0, t0 + period] is uncontrollable (w^H W_c w / ||W_c|| = " +
                      format_number(c) + " for its left eigenvector w)");
      } else {
        const Eigen::VectorXcd v = right.eigenvectors().col(i).normalized();
        const double o =
            no > 0.0 ? std::abs((v.adjoint() * Wo.cast<std::complex<double>>() * v)(0)) / no : 0.0;
        if (o <= kDiagnoseTol)
          throw Error(
              std::string(kWho) + ": (A, Q) is not detectable: the open-loop Floquet multiplier " +
              num_c(mu(i)) + " (|mu| = " + format_number(std::abs(mu(i))) +
              ") is not observed by Q (v^H W_o v / ||W_o|| = " + format_number(o) +
              "); on the unit circle there is no stabilising solution, outside it this solver (doubling "
              "from the zero terminal cost) does not find the mirrored one: weight that mode in Q");
      }
    }
  }
  throw Error(
      std::string(kWho) + ": no periodic stabilising solution found: " + found +
      "; no uncontrollable or unobserved open-loop multiplier on or outside the unit circle was found "
      "(to " +
      format_number(kDiagnoseTol) + " relative), cause not identified");
}

}  // namespace

PeriodicRiccatiResult solve_periodic_riccati(const std::function<MatrixXd(double)>& A,
                                             const std::function<MatrixXd(double)>& B, const MatrixXd& Q,
                                             const MatrixXd& R, double t0_s, double period_s,
                                             const PeriodicRiccatiOptions& opt) {
  // ---- input ----------------------------------------------------------------------------------
  if (!A) throw Error(std::string(kWho) + ": A is empty");
  if (!B) throw Error(std::string(kWho) + ": B is empty");
  check_weight(Q, "Q", false);
  check_weight(R, "R", true);
  if (!std::isfinite(t0_s)) throw Error(std::string(kWho) + ": t0_s is not finite (got " + num(t0_s) + ")");
  if (!std::isfinite(period_s) || period_s <= 0.0)
    throw Error(std::string(kWho) + ": period_s must be positive and finite (got " + num(period_s) + ")");
  if (opt.nodes < 0)
    throw Error(std::string(kWho) + ": options.nodes must be >= 0 (0: automatic; got " +
                std::to_string(opt.nodes) + ")");
  if (opt.substeps < 0)
    throw Error(std::string(kWho) + ": options.substeps must be >= 0 (0: automatic; got " +
                std::to_string(opt.substeps) + ")");
  if (!std::isfinite(opt.tolerance) || opt.tolerance <= 0.0 || opt.tolerance > 1e-3)
    throw Error(std::string(kWho) + ": options.tolerance must be in (0, 1e-3] (got " + num(opt.tolerance) +
                ")");
  if (opt.max_doublings < 1)
    throw Error(std::string(kWho) + ": options.max_doublings must be >= 1 (got " +
                std::to_string(opt.max_doublings) + ")");

  const Index n = Q.rows(), m = R.rows();
  const MatrixXd R_inv = sym(sym(R).llt().solve(MatrixXd::Identity(m, m)));
  System sys{A, B, sym(Q), R_inv, n, m};
  const double T = period_s;

  // ---- sizes ----------------------------------------------------------------------------------
  double a = 0.0;
  if (opt.nodes == 0 || opt.substeps == 0) {
    MatrixXd M, Md, prev;
    for (int i = 0; i <= kRateSamples; ++i) {
      const MatrixXd H = sys.H_at(t0_s + T * i / kRateSamples);
      if (i == 0) {
        M = H.cwiseAbs();
        Md = MatrixXd::Zero(H.rows(), H.cols());
      } else {
        M = M.cwiseMax(H.cwiseAbs());
        Md = Md.cwiseMax((H - prev).cwiseAbs() * (kRateSamples / T));
      }
      prev = H;
    }
    a = balanced_bound(kRateMargin * M);
    if (a > 0.0) a = std::max(a, balanced_bound(kRateMargin * Md) / a);
  }
  const double tol = opt.tolerance;
  long N = opt.nodes;
  if (N == 0) {
    N = 8;
    if (a > 0.0) {
      const double dt = std::min(std::pow(384.0 * tol, 0.25), 0.5) / a;
      N = std::max(8L, static_cast<long>(std::ceil(T / dt - 1e-9)));
    }
  }
  long s = opt.substeps;
  if (s == 0) {
    s = 2;
    if (a > 0.0) {
      const double h_max = std::pow(120.0 * tol / (T * a), 0.25) / a;
      s = std::max(2L, static_cast<long>(std::ceil(T / static_cast<double>(N) / h_max - 1e-9)));
    }
  }
  s += s % 2;
  if (!(static_cast<double>(N) * static_cast<double>(s) <= 1e8))
    throw Error(std::string(kWho) + ": " + std::to_string(N) + " intervals of " + std::to_string(s) +
                " RK4 steps exceed 1e8 steps (rate bound " + format_number(a) + " 1/s over " +
                format_number(T) + " s); raise options.tolerance or give options.nodes and options.substeps");
  const long steps = N * s;
  const double h = T / static_cast<double>(steps);
  auto grid = [&](long j) {  // t0 + j h / 2, exact at the ends
    return j == 2 * steps ? t0_s + T : t0_s + T * (static_cast<double>(j) / static_cast<double>(2 * steps));
  };

  PeriodicRiccatiResult r;
  r.t0_s = t0_s;
  r.period_s = T;
  r.intervals = static_cast<int>(N);
  r.substeps = static_cast<int>(s);
  r.step_s = h;
  r.rate_bound = a;
  {
    const double ha = h * a;
    r.integration_error_estimate = T * a * ha * ha * ha * ha / 120.0;
  }
  const auto Nz = static_cast<std::size_t>(N);
  r.t_s.resize(Nz + 1);
  std::vector<MatrixXd> A_node(Nz + 1), B_node(Nz + 1);

  // ---- shooting: the interval triples and the second-half triples --------------------------------
  std::vector<Triple> full(Nz), half(Nz);
  MatrixXd H0 = sys.H_at(grid(0), &A_node[0], &B_node[0]), Hh, H1;
  for (long k = 0; k < N; ++k) {
    const auto kz = static_cast<std::size_t>(k);
    r.t_s[kz] = grid(2 * k * s);
    MatrixXd X1 = MatrixXd::Identity(2 * n, 2 * n), X2 = X1;
    for (long j = 0; j < s; ++j) {
      const long g = 2 * (k * s + j);
      Hh = sys.H_at(grid(g + 1));
      const bool node = j + 1 == s;
      H1 = node ? sys.H_at(grid(g + 2), &A_node[kz + 1], &B_node[kz + 1]) : sys.H_at(grid(g + 2));
      rk4_step(j < s / 2 ? X1 : X2, H0, Hh, H1, h);
      H0 = std::move(H1);
    }
    full[kz] = triple_of(X2 * X1, n);
    half[kz] = triple_of(X2, n);
  }
  r.t_s[Nz] = t0_s + T;

  // ---- the period map and its doubling -------------------------------------------------------------
  Triple period = full[0];
  for (std::size_t k = 1; k < Nz; ++k) period = compose(period, full[k]);
  bool converged = false;
  int it = 0;
  std::string found;
  for (it = 1; it <= opt.max_doublings; ++it) {
    Triple next = compose(period, period);
    if (!next.Y.allFinite() || !next.E.allFinite() || !next.W.allFinite()) {
      found = "the doubling overflowed after " + std::to_string(it) + " iterations";
      break;
    }
    const double change = (next.Y - period.Y).norm(), size = next.Y.norm();
    period = std::move(next);
    if (change <= kStopRel * size) {
      converged = true;
      break;
    }
  }
  r.doublings = std::min(it, opt.max_doublings);
  if (!converged) {
    if (found.empty())
      found = "the doubling did not converge in " + std::to_string(opt.max_doublings) + " iterations";
    diagnose(sys, t0_s, T, steps, found);
  }

  // ---- nodes: the backward sweep --------------------------------------------------------------------
  r.P.resize(Nz + 1);
  r.P[Nz] = sym(period.Y);
  std::vector<MatrixXd> Psi(Nz);
  for (std::size_t k = Nz; k-- > 0;) r.P[k] = riccati_map(full[k], r.P[k + 1], &Psi[k]);
  const double p_norm = r.P[Nz].norm();
  r.residual = (r.P[0] - r.P[Nz]).norm() / (p_norm > 0.0 ? p_norm : 1.0);
  r.P[0] = r.P[Nz];
  MatrixXd mono = MatrixXd::Identity(n, n);
  for (std::size_t k = 0; k < Nz; ++k) mono = Psi[k] * mono;
  Eigen::VectorXcd mu = Eigen::EigenSolver<MatrixXd>(mono, false).eigenvalues();
  std::sort(
      mu.data(), mu.data() + mu.size(),
      [](const std::complex<double>& x, const std::complex<double>& y) { return std::abs(x) > std::abs(y); });
  r.multipliers = mu;
  r.spectral_radius = mu.size() > 0 ? std::abs(mu(0)) : 0.0;
  if (!(r.spectral_radius < 1.0 - kStableMargin) || !mono.allFinite())
    diagnose(sys, t0_s, T, steps,
             "the closed loop of the solution found has spectral radius " + format_number(r.spectral_radius));

  // ---- derivatives, gains, the interpolation check and bisection ----------------------------------
  struct Node {
    double t;
    MatrixXd P, P_dot, K;
  };
  r.min_eigenvalue_rel = std::numeric_limits<double>::infinity();
  auto make_node = [&](double t, const MatrixXd& P, const MatrixXd& At, const MatrixXd& Bt) {
    const MatrixXd PB = P * Bt;
    Node nd{t, P, -sym(At.transpose() * P + P * At - PB * R_inv * PB.transpose() + sys.Q),
            R_inv * PB.transpose()};
    const Eigen::VectorXd ev =
        Eigen::SelfAdjointEigenSolver<MatrixXd>(P, Eigen::EigenvaluesOnly).eigenvalues();
    const double big = ev.cwiseAbs().maxCoeff();
    r.min_eigenvalue_rel = std::min(r.min_eigenvalue_rel, big > 0.0 ? ev.minCoeff() / big : 0.0);
    return nd;
  };
  auto integrate = [&](double ta, double tb) {  // Phi over [ta, tb] with steps of at most h
    const long k = std::max(2L, static_cast<long>(std::ceil((tb - ta) / h - 1e-9)));
    const double hk = (tb - ta) / static_cast<double>(k);
    MatrixXd X = MatrixXd::Identity(2 * n, 2 * n);
    MatrixXd G0 = sys.H_at(ta);
    for (long j = 0; j < k; ++j) {
      const double t = ta + hk * static_cast<double>(j);
      const MatrixXd Gh = sys.H_at(t + 0.5 * hk);
      MatrixXd G1 = sys.H_at(j + 1 == k ? tb : t + hk);
      rk4_step(X, G0, Gh, G1, hk);
      G0 = std::move(G1);
    }
    return X;
  };
  const double interp_tol = kBisectFactor * tol;
  std::vector<Node> out;
  out.reserve(Nz + 1);
  // Checks [a, b] at its midpoint against the map of its second half (given for the shooting
  // intervals, integrated afresh below them); bisects while the check fails.
  std::function<void(const Node&, const Node&, const Triple*, int)> refine =
      [&](const Node& lo, const Node& hi, const Triple* second, int depth) {
        const double tm = 0.5 * (lo.t + hi.t);
        const MatrixXd P_m =
            riccati_map(second != nullptr ? *second : triple_of(integrate(tm, hi.t), n), hi.P, nullptr);
        const double size = P_m.norm();
        const double e = (hermite(lo.t, hi.t, lo.P, hi.P, lo.P_dot, hi.P_dot, tm) - P_m).norm() /
                         (size > 0.0 ? size : 1.0);
        if (e <= interp_tol || depth >= kMaxBisections) {
          r.interpolation_error = std::max(r.interpolation_error, e);
          return;
        }
        MatrixXd Am, Bm;
        sys.eval(tm, Am, Bm);
        const Node mid = make_node(tm, P_m, Am, Bm);
        ++r.bisections;
        refine(lo, mid, nullptr, depth + 1);
        out.push_back(mid);
        refine(mid, hi, nullptr, depth + 1);
      };
  out.push_back(make_node(r.t_s[0], r.P[0], A_node[0], B_node[0]));
  for (std::size_t k = 0; k < Nz; ++k) {
    const Node lo = out.back();
    const Node hi = make_node(r.t_s[k + 1], r.P[k + 1], A_node[k + 1], B_node[k + 1]);
    refine(lo, hi, &half[k], 0);
    out.push_back(hi);
  }
  if (r.min_eigenvalue_rel < -kPsdTol)
    throw Error(std::string(kWho) +
                ": the solution found is not positive semi-definite (lambda_min / ||P|| = " +
                format_number(r.min_eigenvalue_rel) +
                "): the integration is not accurate enough, lower "
                "options.tolerance");
  r.t_s.clear();
  r.P.clear();
  for (Node& nd : out) {
    r.t_s.push_back(nd.t);
    r.P.push_back(std::move(nd.P));
    r.P_dot.push_back(std::move(nd.P_dot));
    r.K.push_back(std::move(nd.K));
  }
  r.R_inv = R_inv;
  r.B_fn = B;
  r.evaluations = sys.calls;
  return r;
}

// ---- PeriodicRiccatiResult -----------------------------------------------------------------------

Eigen::MatrixXd PeriodicRiccatiResult::P_at(double t) const {
  if (P.size() < 2 || P_dot.size() != P.size() || t_s.size() != P.size() || !(period_s > 0.0))
    throw Error("PeriodicRiccatiResult::P_at: empty result");
  if (!std::isfinite(t)) throw Error("PeriodicRiccatiResult::P_at: t_s is not finite (got " + num(t) + ")");
  double tau = std::fmod(t - t0_s, period_s);
  if (tau < 0.0) tau += period_s;
  const double tt = t0_s + tau;
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), tt);
  const auto k = static_cast<std::size_t>(
      std::clamp<std::ptrdiff_t>(it - t_s.begin() - 1, 0, static_cast<std::ptrdiff_t>(t_s.size()) - 2));
  return hermite(t_s[k], t_s[k + 1], P[k], P[k + 1], P_dot[k], P_dot[k + 1],
                 std::clamp(tt, t_s[k], t_s[k + 1]));
}

Eigen::MatrixXd PeriodicRiccatiResult::K_at(double t, const Eigen::MatrixXd& B_t) const {
  const MatrixXd Pt = P_at(t);
  if (B_t.rows() != Pt.rows() || B_t.cols() != R_inv.rows())
    throw Error("PeriodicRiccatiResult::K_at: B(t) is " + std::to_string(B_t.rows()) + " x " +
                std::to_string(B_t.cols()) + ", expected " + std::to_string(Pt.rows()) + " x " +
                std::to_string(R_inv.rows()));
  return R_inv * B_t.transpose() * Pt;
}

Eigen::MatrixXd PeriodicRiccatiResult::K_at(double t) const {
  if (!B_fn) throw Error("PeriodicRiccatiResult::K_at: empty result (no B)");
  return K_at(t, B_fn(t));
}

}  // namespace magadcs::control
