// magadcs._core: orbits (orbit/elements.hpp, kepler.hpp, orbital_frame.hpp, propagator.hpp,
// tle.hpp, sgp4.hpp, teme.hpp) and the attitude quaternion (attitude/quaternion.hpp). SI units,
// angles in radians; arrays of states are (N, 3) positions and velocities in ECI (or TEME where
// the name says so).
#include <cmath>
#include <vector>

#include "bind.hpp"
#include "magadcs/attitude/quaternion.hpp"
#include "magadcs/orbit/elements.hpp"
#include "magadcs/orbit/kepler.hpp"
#include "magadcs/orbit/orbital_frame.hpp"
#include "magadcs/orbit/propagator.hpp"
#include "magadcs/orbit/sgp4.hpp"
#include "magadcs/orbit/teme.hpp"
#include "magadcs/orbit/tle.hpp"

namespace magadcs::python {
namespace {

using orbit::Elements;
using orbit::State;

py::tuple state_tuple(const State& s) { return py::make_tuple(to_array(s.r_eci_m), to_array(s.v_eci_mps)); }

State state_from(const Array& r, const Array& v) {
  return {to_matrix<3, 1>(r, "r_eci_m"), to_matrix<3, 1>(v, "v_eci_mps")};
}

// States at many times as two (N, 3) arrays.
template <class F>
py::tuple states_at(std::span<const double> t, F&& state_at) {
  Array r = new_points(t.size());
  Array v = new_points(t.size());
  auto rr = rows(r);
  auto vv = rows(v);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const State s = state_at(t[i]);
    rr[i] = s.r_eci_m;
    vv[i] = s.v_eci_mps;
  }
  return py::make_tuple(r, v);
}

orbit::Sgp4Options sgp4_options(const std::string& gravity, const std::string& opsmode) {
  orbit::Sgp4Options o;
  if (gravity == "wgs72") o.gravity = orbit::Sgp4Gravity::wgs72;
  else if (gravity == "wgs72old") o.gravity = orbit::Sgp4Gravity::wgs72old;
  else if (gravity == "wgs84") o.gravity = orbit::Sgp4Gravity::wgs84;
  else throw Error("gravity '" + gravity + "': must be wgs72, wgs72old or wgs84");
  if (opsmode == "improved") o.opsmode = orbit::Sgp4OpsMode::improved;
  else if (opsmode == "afspc") o.opsmode = orbit::Sgp4OpsMode::afspc;
  else throw Error("opsmode '" + opsmode + "': must be improved or afspc");
  return o;
}

// Quaternions: (N, 4) arrays [q1 q2 q3 q4], scalar last, copied out one by one (an
// Eigen::Vector4d may be loaded with aligned instructions; numpy's rows need not be aligned).
class Quaternions {
 public:
  Quaternions(const Array& q, const char* name) : a_(q) {
    if (q.ndim() != 2 || q.shape(1) != 4)
      throw Error(std::string(name) + ": expected an array of shape (N, 4), got shape " + shape_text(q));
  }
  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(a_.shape(0)); }
  Eigen::Vector4d operator[](std::size_t i) const {
    const double* p = a_.data() + 4 * i;
    return {p[0], p[1], p[2], p[3]};
  }

 private:
  const Array& a_;
};
Quaternions quaternions(const Array& q, const char* name) { return {q, name}; }

Array matrices(std::size_t n) { return Array({static_cast<py::ssize_t>(n), py::ssize_t{3}, py::ssize_t{3}}); }
void put_matrix(Array& a, std::size_t i, const Eigen::Matrix3d& R) {
  double* o = a.mutable_data() + 9 * i;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) o[3 * r + c] = R(r, c);
}
Eigen::Matrix3d get_matrix(const Array& a, std::size_t i) {
  const double* p = a.data() + 9 * i;
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = p[3 * r + c];
  return R;
}
void check_matrices(const Array& a, const char* name) {
  if (a.ndim() != 3 || a.shape(1) != 3 || a.shape(2) != 3)
    throw Error(std::string(name) + ": expected an array of shape (N, 3, 3), got shape " + shape_text(a));
}
Array new_quaternions(std::size_t n) { return Array({static_cast<py::ssize_t>(n), py::ssize_t{4}}); }
void put_q(Array& a, std::size_t i, const Eigen::Vector4d& q) {
  for (int k = 0; k < 4; ++k) a.mutable_data()[4 * i + k] = q[k];
}

}  // namespace

// Two-line element sets and SGP4/SDP4, with the TEME rotations (orbit/tle.hpp, orbit/sgp4.hpp).
void bind_tle_sgp4(py::module_& m);

void bind_orbit(py::module_& m) {
  m.attr("MU_EARTH_M3PS2") = orbit::kMuEarth_m3ps2;
  m.attr("EARTH_EQUATORIAL_RADIUS_M") = orbit::kEarthEquatorialRadius_m;
  m.attr("J2") = orbit::kJ2;

  py::class_<Elements>(m, "Elements")
      .def(py::init([](double a_m, double e, double i_rad, double raan_rad, double argp_rad, double nu_rad) {
             return Elements{a_m, e, i_rad, raan_rad, argp_rad, nu_rad};
           }),
           py::arg("a_m"), py::arg("e"), py::arg("i_rad"), py::arg("raan_rad") = 0.0, py::arg("argp_rad") = 0.0,
           py::arg("nu_rad") = 0.0)
      .def_readwrite("a_m", &Elements::a_m)
      .def_readwrite("e", &Elements::e)
      .def_readwrite("i_rad", &Elements::i_rad)
      .def_readwrite("raan_rad", &Elements::raan_rad)
      .def_readwrite("argp_rad", &Elements::argp_rad)
      .def_readwrite("nu_rad", &Elements::nu_rad)
      .def("validate", [](const Elements& el) { orbit::validate(el); });

  m.def("to_state", [](const Elements& el, double mu) { return state_tuple(orbit::to_state(el, mu)); }, py::arg("elements"),
        py::arg("mu") = orbit::kMuEarth_m3ps2);
  m.def("to_elements", [](const Array& r, const Array& v, double mu) { return orbit::to_elements(state_from(r, v), mu); },
        py::arg("r_eci_m"), py::arg("v_eci_mps"), py::arg("mu") = orbit::kMuEarth_m3ps2);
  m.def("period_s", py::overload_cast<double, double>(&orbit::period_s), py::arg("a_m"),
        py::arg("mu") = orbit::kMuEarth_m3ps2);
  m.def("mean_motion_radps", &orbit::mean_motion_radps, py::arg("a_m"), py::arg("mu") = orbit::kMuEarth_m3ps2);
  m.def("solve_kepler", py::vectorize(&orbit::solve_kepler), py::arg("mean_anomaly_rad"), py::arg("e"));
  m.def("true_from_mean", py::vectorize(&orbit::true_from_mean), py::arg("M_rad"), py::arg("e"));
  m.def("mean_from_true", py::vectorize(&orbit::mean_from_true), py::arg("nu_rad"), py::arg("e"));
  m.def("true_from_eccentric", py::vectorize(&orbit::true_from_eccentric), py::arg("E_rad"), py::arg("e"));
  m.def("eccentric_from_true", py::vectorize(&orbit::eccentric_from_true), py::arg("nu_rad"), py::arg("e"));

  py::class_<orbit::KeplerOrbit>(m, "KeplerOrbit")
      .def(py::init<const Elements&, double>(), py::arg("elements"), py::arg("mu") = orbit::kMuEarth_m3ps2)
      .def("states",
           [](const orbit::KeplerOrbit& k, const Array& t_s) {
             return states_at(values(t_s, "t_s"), [&](double t) { return k.state(t); });
           },
           py::arg("t_s"))
      .def("true_anomaly", [](const orbit::KeplerOrbit& k, const Array& t_s) {
             const auto t = values(t_s, "t_s");
             Array out(static_cast<py::ssize_t>(t.size()));
             for (std::size_t i = 0; i < t.size(); ++i) out.mutable_data()[i] = k.true_anomaly(t[i]);
             return out;
           }, py::arg("t_s"))
      .def_property_readonly("period_s", &orbit::KeplerOrbit::period_s)
      .def_property_readonly("mean_motion_radps", &orbit::KeplerOrbit::mean_motion_radps)
      .def_property_readonly("mu", &orbit::KeplerOrbit::mu)
      .def_property_readonly("elements", &orbit::KeplerOrbit::elements);

  m.def("propagate",
        [](const Array& r, const Array& v, const Array& times_s, bool j2, double rtol, double atol_m,
           const std::string& integrator, double mu) {
          orbit::PropagatorOptions o;
          o.j2 = j2;
          o.rtol = rtol;
          o.atol_m = atol_m;
          o.mu = mu;
          if (integrator == "rkf78") o.integrator = orbit::Integrator::rkf78;
          else if (integrator == "dopri5") o.integrator = orbit::Integrator::dopri5;
          else throw Error("integrator '" + integrator + "': must be rkf78 or dopri5");
          const auto t = values(times_s, "times_s");
          std::vector<State> s;
          {
            py::gil_scoped_release nogil;
            s = orbit::propagate(state_from(r, v), std::vector<double>(t.begin(), t.end()), o);
          }
          std::size_t i = 0;
          return states_at(t, [&](double) { return s[i++]; });
        },
        py::arg("r_eci_m"), py::arg("v_eci_mps"), py::arg("times_s"), py::arg("j2") = false, py::arg("rtol") = 1e-12,
        py::arg("atol_m") = 1e-6, py::arg("integrator") = "rkf78", py::arg("mu") = orbit::kMuEarth_m3ps2);

  m.def("R_oi",
        [](const Array& r, const Array& v) {
          const auto rp = points(r, "r_eci_m");
          const auto vp = points(v, "v_eci_mps");
          if (rp.size() != vp.size()) throw Error("r_eci_m and v_eci_mps: different numbers of points");
          Array out = matrices(rp.size());
          for (std::size_t i = 0; i < rp.size(); ++i) put_matrix(out, i, orbit::R_oi({rp[i], vp[i]}));
          return out;
        },
        py::arg("r_eci_m"), py::arg("v_eci_mps"));
  m.def("R_oi_from_elements", [](double i, double raan, double u) { return to_array(orbit::R_oi_from_elements(i, raan, u)); },
        py::arg("i_rad"), py::arg("raan_rad"), py::arg("u_rad"));
  m.def("w_oi_o_radps",
        [](const Array& r, const Array& v) {
          const auto rp = points(r, "r_eci_m");
          const auto vp = points(v, "v_eci_mps");
          if (rp.size() != vp.size()) throw Error("r_eci_m and v_eci_mps: different numbers of points");
          Array out = new_points(rp.size());
          auto o = rows(out);
          for (std::size_t i = 0; i < rp.size(); ++i) o[i] = orbit::w_oi_o_radps({rp[i], vp[i]});
          return out;
        },
        py::arg("r_eci_m"), py::arg("v_eci_mps"));

  bind_tle_sgp4(m);
}

void bind_tle_sgp4(py::module_& m) {
  py::class_<orbit::Tle>(m, "Tle")
      .def_readonly("name", &orbit::Tle::name)
      .def_readonly("catalog_number", &orbit::Tle::catalog_number)
      .def_property_readonly("classification", [](const orbit::Tle& t) { return std::string(1, t.classification); })
      .def_readonly("international_designator", &orbit::Tle::international_designator)
      .def_readonly("epoch_year", &orbit::Tle::epoch_year)
      .def_readonly("epoch_day", &orbit::Tle::epoch_day)
      .def_readonly("epoch", &orbit::Tle::epoch)
      .def_readonly("ndot_over_2_radps2", &orbit::Tle::ndot_over_2_radps2)
      .def_readonly("nddot_over_6_radps3", &orbit::Tle::nddot_over_6_radps3)
      .def_readonly("bstar_per_er", &orbit::Tle::bstar_per_er)
      .def_readonly("ephemeris_type", &orbit::Tle::ephemeris_type)
      .def_readonly("element_set_number", &orbit::Tle::element_set_number)
      .def_readonly("inclination_rad", &orbit::Tle::inclination_rad)
      .def_readonly("raan_rad", &orbit::Tle::raan_rad)
      .def_readonly("eccentricity", &orbit::Tle::eccentricity)
      .def_readonly("arg_perigee_rad", &orbit::Tle::arg_perigee_rad)
      .def_readonly("mean_anomaly_rad", &orbit::Tle::mean_anomaly_rad)
      .def_readonly("mean_motion_radps", &orbit::Tle::mean_motion_radps)
      .def_readonly("revolution_number", &orbit::Tle::revolution_number);
  m.def("parse_tle",
        [](const std::string& l1, const std::string& l2, const std::string& source, bool verify_checksum) {
          orbit::TleParseOptions o;
          o.verify_checksum = verify_checksum;
          return orbit::parse_tle(l1, l2, source, 1, o);
        },
        py::arg("line1"), py::arg("line2"), py::arg("source") = "TLE", py::arg("verify_checksum") = true);
  m.def("parse_tle_text", [](const std::string& text, const std::string& source) { return orbit::parse_tle_text(text, source); },
        py::arg("text"), py::arg("source") = "TLE");
  m.def("parse_tle_file", [](const std::string& path) { return orbit::parse_tle_file(path); }, py::arg("path"));

  py::class_<orbit::Sgp4>(m, "Sgp4")
      .def(py::init([](const orbit::Tle& t, const std::string& gravity, const std::string& opsmode) {
             return orbit::Sgp4(t, sgp4_options(gravity, opsmode));
           }),
           py::arg("tle"), py::arg("gravity") = "wgs72", py::arg("opsmode") = "improved")
      // (N,) minutes since the epoch -> r_teme_m (N, 3), v_teme_mps (N, 3), error codes (N,)
      .def("propagate",
           [](const orbit::Sgp4& s, const Array& tsince_min) {
             const auto t = values(tsince_min, "tsince_min");
             Array r = new_points(t.size());
             Array v = new_points(t.size());
             py::array_t<int> err(static_cast<py::ssize_t>(t.size()));
             auto rr = rows(r);
             auto vv = rows(v);
             for (std::size_t i = 0; i < t.size(); ++i) {
               const orbit::Sgp4State st = s.propagate(t[i]);
               rr[i] = st.r_teme_m;
               vv[i] = st.v_teme_mps;
               err.mutable_data()[i] = static_cast<int>(st.error);
             }
             return py::make_tuple(r, v, err);
           },
           py::arg("tsince_min"))
      .def("minutes_since_epoch", &orbit::Sgp4::minutes_since_epoch, py::arg("t"))
      .def_property_readonly("deep_space", &orbit::Sgp4::deep_space)
      .def_property_readonly("epoch", &orbit::Sgp4::epoch)
      .def_property_readonly("tle", &orbit::Sgp4::tle);
  m.def("sgp4_error_message", [](int code) { return std::string(orbit::sgp4_error_message(static_cast<orbit::Sgp4Error>(code))); },
        py::arg("code"));
  m.def("teme_to_eci",
        [](const Array& r, const Array& v, const Epoch& t, double dut1_s) {
          return state_tuple(orbit::teme_to_eci(to_matrix<3, 1>(r, "r_teme_m"), to_matrix<3, 1>(v, "v_teme_mps"), t, dut1_s));
        },
        py::arg("r_teme_m"), py::arg("v_teme_mps"), py::arg("t_utc"), py::arg("dut1_s") = 0.0);
}

void bind_attitude(py::module_& m) {
  m.def("quaternion_matrix",
        [](const Array& q) {
          const auto qs = quaternions(q, "q");
          Array out = matrices(qs.size());
          for (std::size_t i = 0; i < qs.size(); ++i) put_matrix(out, i, Quaternion(qs[i]).matrix());
          return out;
        },
        py::arg("q"));
  m.def("quaternion_from_matrix",
        [](const Array& R) {
          check_matrices(R, "R");
          const auto n = static_cast<std::size_t>(R.shape(0));
          Array out = new_quaternions(n);
          for (std::size_t i = 0; i < n; ++i) put_q(out, i, Quaternion::from_matrix(get_matrix(R, i)).coeffs());
          return out;
        },
        py::arg("R"));
  m.def("to_scalar_first",
        [](const Array& q) {
          const auto qs = quaternions(q, "q");
          Array out = new_quaternions(qs.size());
          for (std::size_t i = 0; i < qs.size(); ++i) put_q(out, i, Quaternion(qs[i]).to_hamilton());
          return out;
        },
        py::arg("q"));
  m.def("from_scalar_first",
        [](const Array& wxyz) {
          const auto qs = quaternions(wxyz, "wxyz");
          Array out = new_quaternions(qs.size());
          for (std::size_t i = 0; i < qs.size(); ++i) put_q(out, i, Quaternion::from_hamilton(qs[i]).coeffs());
          return out;
        },
        py::arg("wxyz"));
  m.def("quaternion_multiply",
        [](const Array& a, const Array& b) {
          const auto qa = quaternions(a, "a");
          const auto qb = quaternions(b, "b");
          if (qa.size() != qb.size() && qa.size() != 1 && qb.size() != 1)
            throw Error("a and b: different numbers of quaternions");
          const std::size_t n = std::max(qa.size(), qb.size());
          Array out = new_quaternions(n);
          for (std::size_t i = 0; i < n; ++i)
            put_q(out, i, (Quaternion(qa[qa.size() == 1 ? 0 : i]) * Quaternion(qb[qb.size() == 1 ? 0 : i])).coeffs());
          return out;
        },
        py::arg("a"), py::arg("b"));
  m.def("quaternion_normalized",
        [](const Array& q) {
          const auto qs = quaternions(q, "q");
          Array out = new_quaternions(qs.size());
          for (std::size_t i = 0; i < qs.size(); ++i) put_q(out, i, Quaternion(qs[i]).normalized().coeffs());
          return out;
        },
        py::arg("q"));
  m.def("quaternion_angle_rad",
        [](const Array& q) {
          const auto qs = quaternions(q, "q");
          Array out(static_cast<py::ssize_t>(qs.size()));
          for (std::size_t i = 0; i < qs.size(); ++i) out.mutable_data()[i] = Quaternion(qs[i]).angle_rad();
          return out;
        },
        py::arg("q"));
  m.def("quaternion_from_axis_angle",
        [](const Array& axis, const Array& angle_rad) {
          const auto ax = points(axis, "axis");
          const auto an = values(angle_rad, "angle_rad");
          if (an.size() != ax.size() && an.size() != 1) throw Error("angle_rad: expected one value or one per axis");
          Array out = new_quaternions(ax.size());
          for (std::size_t i = 0; i < ax.size(); ++i)
            put_q(out, i, Quaternion::from_axis_angle(ax[i], an[an.size() == 1 ? 0 : i]).coeffs());
          return out;
        },
        py::arg("axis"), py::arg("angle_rad"));
  m.def("euler123_from_matrix",
        [](const Array& R) {
          check_matrices(R, "R");
          const auto n = static_cast<std::size_t>(R.shape(0));
          Array out = new_points(n);
          auto o = rows(out);
          for (std::size_t i = 0; i < n; ++i) o[i] = euler123_from_matrix(get_matrix(R, i));
          return out;
        },
        py::arg("R"));
  m.def("matrix_from_euler123",
        [](const Array& angles) {
          const auto a = points(angles, "phi_theta_psi_rad");
          Array out = matrices(a.size());
          for (std::size_t i = 0; i < a.size(); ++i) put_matrix(out, i, matrix_from_euler123(a[i]));
          return out;
        },
        py::arg("phi_theta_psi_rad"));
}

}  // namespace magadcs::python
