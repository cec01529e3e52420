// magadcs._core: the time layer (Epoch) and the geomagnetic field (field/model.hpp,
// field/loaders.hpp, field/geodesy.hpp). Units at this edge: positions in metres, field in
// tesla, angles of the geodetic position in degrees (as `magadcs field` takes them, labelled
// _deg), every other angle in radians.
#include <cmath>
#include <memory>
#include <vector>

#include "bind.hpp"
#include "magadcs/field/geodesy.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/field/model.hpp"
#include "magadcs/time/epoch.hpp"

namespace magadcs::python {
namespace {

constexpr double kDeg = M_PI / 180.0;

using Model = std::shared_ptr<field::FieldModel>;

// The evaluation options, checked as `magadcs field` checks --degree.
field::EvalOptions options(const field::FieldModel& m, int degree, bool extrapolate) {
  if (degree < 0) throw Error("degree " + std::to_string(degree) + ": must be >= 1 (0: the model's full degree)");
  if (degree > m.degree())
    throw Error("degree " + std::to_string(degree) + " exceeds the degree " + std::to_string(m.degree()) +
                " of model " + m.name());
  return {degree, extrapolate};
}

field::Ellipsoid ellipsoid(const std::string& name) {
  if (name == "wgs84") return field::Ellipsoid::wgs84();
  if (name == "igrf") return field::Ellipsoid::igrf_fortran();
  throw Error("ellipsoid '" + name + "': must be wgs84 or igrf");
}

// The year of every point: one value for all, or one per point.
std::span<const double> years(const Array& year, std::size_t n) {
  if (year.ndim() == 0 || (year.ndim() == 1 && year.shape(0) == 1)) return {year.data(), 1};
  if (year.ndim() != 1 || static_cast<std::size_t>(year.shape(0)) != n)
    throw Error("year: expected one value or one per point (" + std::to_string(n) + "), got shape " +
                shape_text(year));
  return {year.data(), n};
}

bool all_equal(std::span<const double> y) {
  for (double v : y)
    if (!(v == y[0])) return false;
  return true;
}

// B in ECEF at r in ECEF: the batch kernel where the year is one value, point by point otherwise.
void ecef_into(const field::FieldModel& m, std::span<const double> yr, std::span<const Eigen::Vector3d> r,
               std::span<Eigen::Vector3d> B, const field::EvalOptions& opt) {
  if (r.empty()) return;
  if (yr.size() == 1 || all_equal(yr)) {
    m.ecef_batch(yr[0], r, B, opt);
    return;
  }
  for (std::size_t i = 0; i < r.size(); ++i) {
    try {
      B[i] = m.ecef(yr[i], r[i], opt);
    } catch (const Error& e) {
      throw Error("point " + std::to_string(i) + ": " + e.what());
    }
  }
}

Array ecef(const Model& m, const Array& r_ecef_m, const Array& year, int degree, bool extrapolate) {
  const auto opt = options(*m, degree, extrapolate);
  const auto r = points(r_ecef_m, "r_ecef_m");
  const auto yr = years(year, r.size());
  Array out = new_points(r.size());
  auto B = rows(out);
  {
    py::gil_scoped_release nogil;
    ecef_into(*m, yr, r, B, opt);
  }
  return out;
}

Array eci(const Model& m, const Array& r_eci_m, const Array& year, const Array& theta_g_rad, int degree,
          bool extrapolate) {
  const auto opt = options(*m, degree, extrapolate);
  const auto r = points(r_eci_m, "r_eci_m");
  const auto yr = years(year, r.size());
  if (!(theta_g_rad.ndim() == 0 || (theta_g_rad.ndim() == 1 && (theta_g_rad.shape(0) == 1 ||
                                                                 static_cast<std::size_t>(theta_g_rad.shape(0)) == r.size()))))
    throw Error("theta_g_rad: expected one value or one per point (" + std::to_string(r.size()) + "), got shape " +
                shape_text(theta_g_rad));
  const bool one_angle = theta_g_rad.size() == 1;
  const double* th = theta_g_rad.data();
  for (py::ssize_t i = 0; i < theta_g_rad.size(); ++i)
    if (!std::isfinite(th[i])) throw Error("Earth rotation angle is not finite");
  Array out = new_points(r.size());
  auto B = rows(out);
  {
    py::gil_scoped_release nogil;
    std::vector<Eigen::Vector3d> r_ecef(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) r_ecef[i] = field::eci_to_ecef(r[i], one_angle ? th[0] : th[i]);
    ecef_into(*m, yr, r_ecef, B, opt);
    for (std::size_t i = 0; i < r.size(); ++i) B[i] = field::ecef_to_eci(B[i], one_angle ? th[0] : th[i]);
  }
  return out;
}

// Geodetic north/east/down and H F I D, by FieldModel::geodetic as `magadcs field` evaluates a
// geodetic point: the columns X_T, Y_T, Z_T, H_T, F_T, I_rad, D_rad of an (N, 7) array.
Array ned(const Model& m, const Array& lat_deg, const Array& lon_deg, const Array& alt_m, const Array& year, int degree,
          bool extrapolate, const std::string& ellipsoid_name) {
  const auto opt = options(*m, degree, extrapolate);
  const field::Ellipsoid ell = ellipsoid(ellipsoid_name);
  const auto lat = values(lat_deg, "lat_deg");
  const auto lon = values(lon_deg, "lon_deg", lat_deg.shape(0));
  const auto alt = values(alt_m, "alt_m", lat_deg.shape(0));
  const auto yr = years(year, lat.size());
  for (std::size_t i = 0; i < lat.size(); ++i)
    if (std::abs(lat[i]) > 90.0 && std::isfinite(lat[i]))
      throw Error("point " + std::to_string(i) + ": lat_deg " + format_number(lat[i]) + " is outside -90..90");
  Array out({static_cast<py::ssize_t>(lat.size()), py::ssize_t{7}});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release nogil;
    for (std::size_t i = 0; i < lat.size(); ++i) {
      field::MagneticElements e{};
      try {
        e = m->geodetic(yr.size() == 1 ? yr[0] : yr[i], {lat[i] * kDeg, lon[i] * kDeg, alt[i]}, opt, ell);
      } catch (const Error& err) {
        throw Error("point " + std::to_string(i) + ": " + err.what());
      }
      double* row = o + 7 * i;
      row[0] = e.X_T, row[1] = e.Y_T, row[2] = e.Z_T, row[3] = e.H_T, row[4] = e.F_T, row[5] = e.I_rad,
      row[6] = e.D_rad;
    }
  }
  return out;
}

// Local geocentric spherical components (B_r, B_theta, B_phi) [T] as an (N, 3) array.
Array spherical(const Model& m, const Array& r_m, const Array& colat_deg, const Array& lon_deg, const Array& year,
                int degree, bool extrapolate) {
  const auto opt = options(*m, degree, extrapolate);
  const auto r = values(r_m, "r_m");
  const auto co = values(colat_deg, "colat_deg", r_m.shape(0));
  const auto lon = values(lon_deg, "lon_deg", r_m.shape(0));
  const auto yr = years(year, r.size());
  for (std::size_t i = 0; i < r.size(); ++i)
    if ((co[i] < 0.0 || co[i] > 180.0) && std::isfinite(co[i]))
      throw Error("point " + std::to_string(i) + ": colat_deg " + format_number(co[i]) + " is outside 0..180");
  Array out = new_points(r.size());
  auto B = rows(out);
  {
    py::gil_scoped_release nogil;
    for (std::size_t i = 0; i < r.size(); ++i) {
      try {
        const auto s = m->spherical(yr.size() == 1 ? yr[0] : yr[i], {r[i], co[i] * kDeg, lon[i] * kDeg}, opt);
        B[i] = {s.r_T, s.theta_T, s.phi_T};
      } catch (const Error& err) {
        throw Error("point " + std::to_string(i) + ": " + err.what());
      }
    }
  }
  return out;
}

Array geodetic_to_ecef(const Array& lat_deg, const Array& lon_deg, const Array& alt_m, const std::string& ell_name) {
  const field::Ellipsoid ell = ellipsoid(ell_name);
  const auto lat = values(lat_deg, "lat_deg");
  const auto lon = values(lon_deg, "lon_deg", lat_deg.shape(0));
  const auto alt = values(alt_m, "alt_m", lat_deg.shape(0));
  Array out = new_points(lat.size());
  auto r = rows(out);
  for (std::size_t i = 0; i < lat.size(); ++i) {
    if (std::abs(lat[i]) > 90.0 && std::isfinite(lat[i]))
      throw Error("point " + std::to_string(i) + ": lat_deg " + format_number(lat[i]) + " is outside -90..90");
    r[i] = field::geodetic_to_ecef({lat[i] * kDeg, lon[i] * kDeg, alt[i]}, ell);
  }
  return out;
}

Array rotate_z(const Array& v, const Array& theta_g_rad, bool to_eci) {
  const auto p = points(v, "v");
  const auto th = values(theta_g_rad, "theta_g_rad");
  if (th.size() != 1 && th.size() != p.size())
    throw Error("theta_g_rad: expected one value or one per point (" + std::to_string(p.size()) + ")");
  Array out = new_points(p.size());
  auto o = rows(out);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double t = th.size() == 1 ? th[0] : th[i];
    o[i] = to_eci ? field::ecef_to_eci(p[i], t) : field::eci_to_ecef(p[i], t);
  }
  return out;
}

}  // namespace

void bind_field(py::module_& m) {
  py::class_<Epoch>(m, "Epoch", "A UTC instant (time/epoch.hpp): a two-part Julian date through ERFA.")
      .def(py::init<>())
      .def_static("parse", &Epoch::parse, py::arg("iso"), "From ISO 8601 UTC text, e.g. 2026-06-01T12:00:00.")
      .def_static("from_utc", &Epoch::from_utc, py::arg("year"), py::arg("month"), py::arg("day"), py::arg("hour") = 0,
                  py::arg("minute") = 0, py::arg("seconds") = 0.0)
      .def_static("from_decimal_year", &Epoch::from_decimal_year, py::arg("year"))
      .def_static("from_julian_date_utc", &Epoch::from_julian_date_utc, py::arg("jd1"), py::arg("jd2") = 0.0)
      .def("plus_seconds", &Epoch::plus_seconds, py::arg("seconds"))
      .def_property_readonly("julian_date_utc", &Epoch::julian_date_utc)
      .def_property_readonly("modified_julian_date_utc", &Epoch::modified_julian_date_utc)
      .def_property_readonly("julian_date_tt", &Epoch::julian_date_tt)
      .def_property_readonly("decimal_year", &Epoch::decimal_year)
      .def("iso", &Epoch::iso)
      .def("gmst_rad", &Epoch::gmst_rad, py::arg("dut1_s") = 0.0, "Greenwich mean sidereal time (IAU 2006) [rad].")
      .def("gmst82_rad", &Epoch::gmst82_rad, py::arg("dut1_s") = 0.0)
      .def("__eq__", [](const Epoch& a, const Epoch& b) { return a == b; })
      .def("__repr__", [](const Epoch& e) { return "Epoch('" + e.iso() + "')"; });

  py::class_<field::FieldModel, Model>(m, "FieldModel")
      .def(py::init([](const std::string& name_or_path) { return Model(new field::FieldModel(field::load_model(name_or_path))); }),
           py::arg("name_or_path"))
      .def_property_readonly("name", &field::FieldModel::name)
      .def_property_readonly("source", &field::FieldModel::source)
      .def_property_readonly("degree", &field::FieldModel::degree)
      .def_property_readonly("valid_from_year", &field::FieldModel::valid_from_year)
      .def_property_readonly("valid_to_year", &field::FieldModel::valid_to_year)
      .def_property_readonly("reference_radius_m", &field::FieldModel::reference_radius_m)
      .def_property_readonly("max_radius_m", &field::FieldModel::max_radius_m)
      .def("covers_year", &field::FieldModel::covers_year, py::arg("year"))
      .def("ecef", &ecef, py::arg("r_ecef_m"), py::arg("year"), py::arg("degree") = 0, py::arg("extrapolate") = false)
      .def("eci", &eci, py::arg("r_eci_m"), py::arg("year"), py::arg("theta_g_rad"), py::arg("degree") = 0,
           py::arg("extrapolate") = false)
      .def("ned", &ned, py::arg("lat_deg"), py::arg("lon_deg"), py::arg("alt_m"), py::arg("year"), py::arg("degree") = 0,
           py::arg("extrapolate") = false, py::arg("ellipsoid") = "wgs84")
      .def("spherical", &spherical, py::arg("r_m"), py::arg("colat_deg"), py::arg("lon_deg"), py::arg("year"),
           py::arg("degree") = 0, py::arg("extrapolate") = false);

  m.def("builtin_models", [] {
    py::list out;
    for (const auto& b : field::builtin_models()) {
      py::dict d;
      d["name"] = b.name;
      d["description"] = b.description;
      d["valid_from_year"] = b.valid_from_year;
      d["valid_to_year"] = b.valid_to_year;
      out.append(d);
    }
    return out;
  });
  m.def("default_model_name", &field::default_model_name, py::arg("year"));
  m.def("geodetic_to_ecef", &geodetic_to_ecef, py::arg("lat_deg"), py::arg("lon_deg"), py::arg("alt_m"),
        py::arg("ellipsoid") = "wgs84");
  m.def("ecef_to_eci", [](const Array& v, const Array& th) { return rotate_z(v, th, true); }, py::arg("v_ecef"),
        py::arg("theta_g_rad"));
  m.def("eci_to_ecef", [](const Array& v, const Array& th) { return rotate_z(v, th, false); }, py::arg("v_eci"),
        py::arg("theta_g_rad"));
}

}  // namespace magadcs::python
