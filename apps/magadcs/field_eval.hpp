// magadcs field's evaluation and its CSV reader, apart from the command-line options
// (field_command.cpp) so that the fuzz harness of fuzz/ runs the same code.
//
// run_csv reads a header naming the columns (geodetic lat_deg,lon_deg,alt_km or geocentric
// r_km,colat_deg,lon_deg, and date or year), then one point a row; a bad row is reported on
// `err` as "error: SOURCE:LINE: cause" and the others go on. A bad header throws Error.
#pragma once
#include <cmath>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "magadcs/error.hpp"
#include "magadcs/field/geodesy.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/field/model.hpp"
#include "magadcs/time/epoch.hpp"

namespace magadcs::cli {

// The options of magadcs field.
struct FieldArgs {
  std::string model;
  int degree = 0;
  std::optional<double> lat_deg, lon_deg, alt_km, r_km, colat_deg, year;
  std::string date;
  std::string frame = "ned";
  std::string format = "csv";
  std::string input;
  std::string ellipsoid = "wgs84";
  bool extrapolate = false;
};

// One evaluation request, from flags or a CSV row.
struct Query {
  bool geodetic = true;
  double a = 0, b = 0, c = 0;  // lat, lon, alt_km  or  r_km, colat, lon
  std::optional<Epoch> epoch;  // from a date
  double year = 0;             // decimal year
};

class Evaluator {
  static constexpr double kDeg = M_PI / 180.0;
  static constexpr double kNT = 1e9;  // T -> nT

 public:
  explicit Evaluator(const FieldArgs& a) : args_(a) {
    if (a.frame != "ned" && a.frame != "ecef" && a.frame != "eci" && a.frame != "spherical") {
      throw Error("--frame '" + a.frame + "': must be ned, ecef, eci or spherical");
    }
    if (a.format != "csv" && a.format != "json")
      throw Error("--format '" + a.format + "': must be csv or json");
    if (a.ellipsoid == "wgs84")
      ell_ = field::Ellipsoid::wgs84();
    else if (a.ellipsoid == "igrf")
      ell_ = field::Ellipsoid::igrf_fortran();
    else
      throw Error("--ellipsoid '" + a.ellipsoid + "': must be wgs84 or igrf");
    if (a.degree < 0) throw Error("--degree " + std::to_string(a.degree) + ": must be >= 1");
    if (!a.model.empty()) model(a.model);  // fail early on a bad model
  }

  std::vector<std::string> output_columns() const {
    if (args_.frame == "ned") return {"X_nT", "Y_nT", "Z_nT", "H_nT", "F_nT", "I_deg", "D_deg"};
    if (args_.frame == "spherical") return {"Br_nT", "Btheta_nT", "Bphi_nT"};
    if (args_.frame == "ecef") return {"Bx_ecef_nT", "By_ecef_nT", "Bz_ecef_nT"};
    return {"Bx_eci_nT", "By_eci_nT", "Bz_eci_nT"};
  }

  // Values in the order of output_columns(); warnings go to `warn`.
  std::vector<double> evaluate(const Query& q, std::string& warn) {
    const std::string name = args_.model.empty() ? field::default_model_name(q.year) : args_.model;
    const field::FieldModel& m = model(name);
    field::EvalOptions opt{args_.degree, args_.extrapolate};
    if (opt.degree > m.degree()) {
      throw Error("--degree " + std::to_string(opt.degree) + " exceeds the degree " +
                  std::to_string(m.degree()) + " of model " + m.name());
    }
    Eigen::Vector3d r_ecef;
    field::Geocentric gc{};
    if (q.geodetic) {
      if (std::abs(q.a) > 90.0) throw Error("lat_deg " + format_number(q.a) + " is outside -90..90");
      r_ecef = field::geodetic_to_ecef({q.a * kDeg, q.b * kDeg, q.c * 1e3}, ell_);
      gc = field::ecef_to_geocentric(r_ecef);
    } else {
      if (q.b < 0.0 || q.b > 180.0) throw Error("colat_deg " + format_number(q.b) + " is outside 0..180");
      if (!(q.a > 0.0)) throw Error("r_km " + format_number(q.a) + " must be positive");
      gc = {q.a * 1e3, q.b * kDeg, q.c * kDeg};
      r_ecef = field::geocentric_to_ecef(gc);
    }
    if (args_.extrapolate) {
      if (!m.covers_year(q.year)) {
        warn += "year " + format_fixed(q.year, 4) + " is outside the valid span " +
                format_fixed(m.valid_from_year(), 4) + " to " + format_fixed(m.valid_to_year(), 4) + " of " +
                m.name() + ": extrapolated";
      }
      if (gc.r_m > m.max_radius_m()) {
        warn += std::string(warn.empty() ? "" : "; ") + "radius " + format_fixed(gc.r_m / 1e3, 1) +
                " km is beyond the range " + format_fixed(m.max_radius_m() / 1e3, 1) + " km of " + m.name() +
                ": extrapolated";
      }
    }
    if (args_.frame == "ned") {
      field::MagneticElements e{};
      if (q.geodetic) {
        e = m.geodetic(q.year, {q.a * kDeg, q.b * kDeg, q.c * 1e3}, opt, ell_);
      } else {  // local geocentric north/east/down, the official IGRF "geocentric" output
        const auto s = m.spherical(q.year, gc, opt);
        e = field::elements_from_ned(-s.theta_T, s.phi_T, -s.r_T);
      }
      return {e.X_T * kNT, e.Y_T * kNT,    e.Z_T * kNT,   e.H_T * kNT,
              e.F_T * kNT, e.I_rad / kDeg, e.D_rad / kDeg};
    }
    if (args_.frame == "spherical") {
      const auto s = m.spherical(q.year, gc, opt);
      return {s.r_T * kNT, s.theta_T * kNT, s.phi_T * kNT};
    }
    Eigen::Vector3d B = m.ecef(q.year, r_ecef, opt);
    if (args_.frame == "eci") {
      const Epoch ep = q.epoch ? *q.epoch : Epoch::from_decimal_year(q.year);
      B = field::ecef_to_eci(B, ep.gmst_rad());
    }
    return {B.x() * kNT, B.y() * kNT, B.z() * kNT};
  }

  // evaluate() with its values checked: a non-finite value (a coefficient near the largest
  // double overflows the sum) is an error, never printed as inf, nan or null.
  std::vector<double> evaluate_finite(const Query& q, std::string& warn) {
    std::vector<double> v = evaluate(q, warn);
    const auto cols = output_columns();
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) {
        const std::string name = args_.model.empty() ? field::default_model_name(q.year) : args_.model;
        throw Error(cols[i] + " is " + format_number(v[i]) + ": the field of model " + model(name).name() +
                    " overflows here (check its coefficients)");
      }
    }
    return v;
  }

 private:
  const field::FieldModel& model(const std::string& name) {
    auto it = models_.find(name);
    if (it == models_.end()) {
      it = models_.emplace(name, std::make_unique<field::FieldModel>(field::load_model(name))).first;
    }
    return *it->second;
  }

  const FieldArgs& args_;
  field::Ellipsoid ell_ = field::Ellipsoid::wgs84();
  std::map<std::string, std::unique_ptr<field::FieldModel>> models_;
};

// One point from the flags of `a`: a header and a row on `out`, warnings on `err`.
int run_single(const FieldArgs& a, Evaluator& ev, std::ostream& out, std::ostream& err);

// The points of the CSV text `in`; returns 1 if a row failed, 0 otherwise.
int run_csv(const FieldArgs& a, Evaluator& ev, std::istream& in, const std::string& source, std::ostream& out,
            std::ostream& err);

}  // namespace magadcs::cli
