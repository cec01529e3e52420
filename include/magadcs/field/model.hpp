// A geomagnetic main-field model: a sequence of coefficient epochs, evaluable anywhere.
//
// Synthesis (thesis eq. 2.29-2.37): B = -grad V with V of eq. 2.29 and Schmidt semi-normalised
// associated Legendre functions. The implementation writes P_n^m(theta) = sin^m(theta)
// Q_n^m(cos theta) and runs the three-term recursion (eq. 2.36, normalised) on Q, so that
// neither the poles (B_phi of eq. 2.30 divides by sin theta) nor any degree need special cases;
// see docs/field.md.
//
// Time (decimal years, see magadcs/time/epoch.hpp): coefficients are linear between epochs;
// after the last epoch the secular variation applies until valid_to_year. Outside
// [valid_from_year, valid_to_year] evaluation throws magadcs::Error naming the span unless
// EvalOptions::extrapolate is set (then the nearest segment is continued linearly; the caller,
// e.g. the command-line tool, warns).
//
// Radius: below the core radius (3485 km) every model throws; above max_radius_m it throws
// unless extrapolate is set. Non-finite input throws.
//
// A FieldModel is immutable after construction and safe to evaluate from many threads; it is
// move-only since models are meant to be loaded once and shared by reference.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "magadcs/field/coefficients.hpp"
#include "magadcs/field/geodesy.hpp"

namespace magadcs::field {

inline constexpr double kCoreRadius_m = 3485.0e3;

struct EvalOptions {
  int degree = 0;            // truncate at this degree; 0 = the model's full degree
  bool extrapolate = false;  // allow time and radius outside the model's stated span
};

// The field together with its secular rate of change at a fixed point [T/s] (a Julian year
// of 365.25 days per model year). The change that a moving or turning spacecraft sees is
// added by the caller from its own motion.
struct FieldAndRate {
  Eigen::Vector3d B_T;
  Eigen::Vector3d dBdt_Tps;
};

class FieldModel {
 public:
  explicit FieldModel(ModelSpec spec);  // validates; throws Error naming spec.source
  FieldModel(FieldModel&&) noexcept = default;
  FieldModel& operator=(FieldModel&&) noexcept = default;
  FieldModel(const FieldModel&) = delete;
  FieldModel& operator=(const FieldModel&) = delete;
  ~FieldModel() = default;

  [[nodiscard]] const std::string& name() const { return spec_.name; }
  [[nodiscard]] const std::string& source() const { return spec_.source; }
  [[nodiscard]] int degree() const { return degree_; }
  [[nodiscard]] double valid_from_year() const { return spec_.valid_from_year; }
  [[nodiscard]] double valid_to_year() const { return spec_.valid_to_year; }
  [[nodiscard]] double reference_radius_m() const { return spec_.reference_radius_m; }
  [[nodiscard]] double max_radius_m() const { return spec_.max_radius_m; }
  [[nodiscard]] const ModelSpec& spec() const { return spec_; }

  [[nodiscard]] bool covers_year(double year) const;
  // Throws what evaluation would throw for this time and radius; does nothing otherwise.
  void check(double year, double r_m, const EvalOptions& opt = {}) const;

  // The coefficients [nT] in force at `year` (interpolated or extrapolated as above).
  [[nodiscard]] CoefficientSet coefficients_at(double year, const EvalOptions& opt = {}) const;

  // Geocentric spherical position -> local spherical components [T] (eq. 2.30).
  [[nodiscard]] SphericalField spherical(double year, const Geocentric& p, const EvalOptions& opt = {}) const;
  // ECEF position [m] -> field in ECEF components [T] (eq. 2.25-2.27 with alpha = phi).
  [[nodiscard]] Eigen::Vector3d ecef(double year, const Eigen::Vector3d& r_ecef_m,
                                     const EvalOptions& opt = {}) const;
  [[nodiscard]] FieldAndRate ecef_with_rate(double year, const Eigen::Vector3d& r_ecef_m,
                                            const EvalOptions& opt = {}) const;
  // ECI position [m] -> field in ECI components [T], given the Earth rotation angle.
  [[nodiscard]] Eigen::Vector3d eci(double year, const Eigen::Vector3d& r_eci_m, double theta_g_rad,
                                    const EvalOptions& opt = {}) const;
  // Geodetic position -> north/east/down and H F I D (eq. 2.13-2.23).
  [[nodiscard]] MagneticElements geodetic(double year, const Geodetic& p, const EvalOptions& opt = {},
                                          const Ellipsoid& e = Ellipsoid::wgs84()) const;

  // Many points at one time, vectorised across points. r and B must have equal sizes.
  // Throws Error naming the index of the first invalid point before writing any output.
  void ecef_batch(double year, std::span<const Eigen::Vector3d> r_ecef_m, std::span<Eigen::Vector3d> B_ecef_T,
                  const EvalOptions& opt = {}) const;

  // Coefficients of one time segment packed for synthesis: for each order m, for n = m..N,
  // the record {g, h, dg/dt, dh/dt} [T, T/yr] valid from t0 (internal).
  struct Segment {
    double t0_year = 0.0;
    std::vector<double> c;
  };

 private:
  const Segment& segment_for(double year, const EvalOptions& opt, double& tau) const;
  int degree_for(const EvalOptions& opt) const;
  void check_radius(double r_m, const EvalOptions& opt) const;
  // The checks and the synthesis shared by the single-point paths: b = (B_r, B_theta, B_phi),
  // db their yearly rates when not null, pt = (a/r, cos theta, sin theta, cos phi, sin phi).
  void synthesize_ecef(double year, const Eigen::Vector3d& r_ecef_m, const EvalOptions& opt, double b[3],
                       double* db, double pt[5]) const;

  ModelSpec spec_;
  int degree_ = 0;
  std::vector<Segment> segments_;
  std::vector<double> segment_start_;
  std::vector<double> rec_;  // recursion constants a_nm, b_nm, packed like the segments
  std::vector<double> cmm_;  // Q_m^m
  std::vector<int> offset_;  // first packed record of order m
};

}  // namespace magadcs::field
