// Flat-plate drag and solar radiation pressure (env/surface.hpp) against closed forms written
// out here: one plate at several angles, the limiting optical cases, cubes and boxes with the
// projected-area formula, the torque of a centre-of-mass offset, and plate validation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "magadcs/env/surface.hpp"
#include "magadcs/error.hpp"
#include "support.hpp"

namespace magadcs::env {
namespace {

constexpr double kDeg = M_PI / 180.0;

// |a - b| <= tol * scale, componentwise, printed on failure.
void expect_vec_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol,
                     const std::string& what) {
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol) << what << ": " << a.transpose() << " vs " << b.transpose();
}

Plate plate_x(double area, const Eigen::Vector3d& cp, double cd = 2.2, double spec = 0.0, double diff = 0.0) {
  Plate p;
  p.area_m2 = area;
  p.normal_body = Eigen::Vector3d::UnitX();
  p.cp_body_m = cp;
  p.cd = cd;
  p.specular = spec;
  p.diffuse = diff;
  return p;
}

// One plate, normal +x, the flow at angle alpha from the normal in the x-y plane:
//   F = -1/2 rho cd A v^2 cos(alpha) (cos alpha, sin alpha, 0)   for cos alpha > 0, else 0,
//   T = cp x F, written out by components. Tolerance 1e-14 of |F| (a few ulp).
TEST(Surface, DragSinglePlateAtAngles) {
  const double rho = 3.7e-12;
  const double v = 7600.0;
  const double A = 0.3;
  const double cd = 2.4;
  const Eigen::Vector3d cp(0.1, -0.2, 0.05);
  const std::vector<Plate> plates = {plate_x(A, cp, cd)};
  for (double alpha_deg : {0.0, 10.0, 30.0, 45.0, 60.0, 80.0, 89.0, 91.0, 135.0, 180.0, -30.0}) {
    const double ca = std::cos(alpha_deg * kDeg);
    const double sa = std::sin(alpha_deg * kDeg);
    const Eigen::Vector3d v_rel(v * ca, v * sa, 0.0);
    const ForceTorque ft = drag_force_torque(plates, v_rel, rho);
    Eigen::Vector3d F(0, 0, 0);
    if (ca > 0.0) {
      const double k = -0.5 * rho * cd * A * v * v * ca;
      F = Eigen::Vector3d(k * ca, k * sa, 0.0);
    }
    const Eigen::Vector3d T(cp.y() * F.z() - cp.z() * F.y(), cp.z() * F.x() - cp.x() * F.z(),
                            cp.x() * F.y() - cp.y() * F.x());
    const double scale = 0.5 * rho * cd * A * v * v;
    expect_vec_near(ft.force_body_N, F, 1e-14 * scale, "F at " + std::to_string(alpha_deg));
    expect_vec_near(ft.torque_body_Nm, T, 1e-14 * scale, "T at " + std::to_string(alpha_deg));
  }
  // edge-on (cos = 0 exactly) and facing away: nothing; no flow: nothing
  EXPECT_EQ(drag_force_torque(plates, Eigen::Vector3d(0.0, v, 0.0), rho).force_body_N,
            Eigen::Vector3d::Zero());
  EXPECT_EQ(drag_force_torque(plates, Eigen::Vector3d(-v, 0.0, 0.0), rho).force_body_N,
            Eigen::Vector3d::Zero());
  EXPECT_EQ(drag_force_torque(plates, Eigen::Vector3d::Zero(), rho).torque_body_Nm, Eigen::Vector3d::Zero());
}

// One plate, the Sun at angle theta from the normal (x-y plane), specular 0.3, diffuse 0.2:
//   F = -P A cos(theta) [0.7 (cos, sin, 0) + 2 (0.3 cos + 0.2/3) (1, 0, 0)], T = cp x F,
// by components. And the three pure cases of the physics (M&G sec. 3.4.1): an absorber is
// pushed along -s with P A cos; a mirror along -n with 2 P A cos^2; a Lambertian diffuser along
// -(s + 2/3 n) with P A cos. Tolerance 1e-14 of P A.
TEST(Surface, SrpSinglePlateAtAngles) {
  const double P = 4.56e-6 * 0.97;
  const double A = 0.2;
  const Eigen::Vector3d cp(-0.05, 0.1, 0.2);
  const double scale = P * A;
  for (double theta_deg : {0.0, 20.0, 45.0, 70.0, 89.5, 90.5, 120.0, 180.0}) {
    const double c = std::cos(theta_deg * kDeg);
    const double s = std::sin(theta_deg * kDeg);
    const Eigen::Vector3d sun(c, s, 0.0);
    const ForceTorque ft = srp_force_torque(std::vector<Plate>{plate_x(A, cp, 2.2, 0.3, 0.2)}, sun, P);
    Eigen::Vector3d F(0, 0, 0);
    if (c > 0.0) F = -P * A * c * Eigen::Vector3d(0.7 * c + 2.0 * (0.3 * c + 0.2 / 3.0), 0.7 * s, 0.0);
    const Eigen::Vector3d T(cp.y() * F.z() - cp.z() * F.y(), cp.z() * F.x() - cp.x() * F.z(),
                            cp.x() * F.y() - cp.y() * F.x());
    expect_vec_near(ft.force_body_N, F, 1e-14 * scale, "F at " + std::to_string(theta_deg));
    expect_vec_near(ft.torque_body_Nm, T, 1e-14 * scale, "T at " + std::to_string(theta_deg));
    if (c <= 0.0) continue;
    const Eigen::Vector3d n = Eigen::Vector3d::UnitX();
    expect_vec_near(srp_force_torque(std::vector<Plate>{plate_x(A, cp, 2.2, 0.0, 0.0)}, sun, P).force_body_N,
                    -P * A * c * sun, 1e-14 * scale, "absorber");
    expect_vec_near(srp_force_torque(std::vector<Plate>{plate_x(A, cp, 2.2, 1.0, 0.0)}, sun, P).force_body_N,
                    -2.0 * P * A * c * c * n, 1e-14 * scale, "mirror");
    expect_vec_near(srp_force_torque(std::vector<Plate>{plate_x(A, cp, 2.2, 0.0, 1.0)}, sun, P).force_body_N,
                    -P * A * c * (sun + 2.0 / 3.0 * n), 1e-14 * scale, "diffuser");
  }
  // the Sun vector need not be unit; edge-on and behind contribute nothing; no pressure, nothing
  const std::vector<Plate> one = {plate_x(A, cp, 2.2, 0.3, 0.2)};
  const Eigen::Vector3d s45(std::sqrt(0.5), std::sqrt(0.5), 0.0);
  expect_vec_near(srp_force_torque(one, 1.5e11 * s45, P).force_body_N,
                  srp_force_torque(one, s45, P).force_body_N, 1e-14 * scale, "scaled Sun vector");
  EXPECT_EQ(srp_force_torque(one, Eigen::Vector3d(0.0, 1.0, 0.0), P).force_body_N, Eigen::Vector3d::Zero());
  EXPECT_EQ(srp_force_torque(one, Eigen::Vector3d(-1.0, 0.0, 0.0), P).force_body_N, Eigen::Vector3d::Zero());
  EXPECT_EQ(srp_force_torque(one, s45, 0.0).force_body_N, Eigen::Vector3d::Zero());
}

// A cube of edge L (face area A = L^2), CoM at the centre, random flow directions: the three
// faces the flow sees give F = -1/2 rho cd A_proj v^2 v_hat with A_proj = A (|vx|+|vy|+|vz|)/|v|,
// and no torque (to 1e-15 of |F| L: the cancellation of three cross products). With the CoM at d
// from the centre, the torque is -d x F (to 1e-14). A box lx x ly x lz: A_proj = (ly lz |vx| +
// lx lz |vy| + lx ly |vz|) / |v|. Tolerances: a few ulp of sums of three terms.
TEST(Surface, DragOnCubeAndBox) {
  const double L = 0.1;
  const double A = L * L;
  const double rho = 2.0e-11;
  const double cd = 2.2;
  const std::vector<Plate> cube = box_plates(L, L, L);
  ASSERT_EQ(cube.size(), 6u);
  const Eigen::Vector3d d(0.01, -0.02, 0.015);
  const std::vector<Plate> cube_off = box_plates(L, L, L, d);
  const double lx = 0.1, ly = 0.2, lz = 0.34;
  const std::vector<Plate> box = box_plates(lx, ly, lz);
  std::mt19937_64 rng(6);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    Eigen::Vector3d v(g(rng), g(rng), g(rng));
    if (k == 0) v = Eigen::Vector3d(1, 0, 0);
    if (k == 1) v = Eigen::Vector3d(0, 0, -1);
    v *= 7500.0 / v.norm();
    const double vn = v.norm();
    const Eigen::Vector3d vh = v / vn;
    const double A_proj = A * (std::abs(v.x()) + std::abs(v.y()) + std::abs(v.z())) / vn;
    const Eigen::Vector3d F = -0.5 * rho * cd * A_proj * vn * vn * vh;
    const ForceTorque ft = drag_force_torque(cube, v, rho);
    expect_vec_near(ft.force_body_N, F, 1e-14 * F.norm(), "cube F");
    expect_vec_near(ft.torque_body_Nm, Eigen::Vector3d::Zero(), 1e-15 * F.norm() * L, "cube T");
    const ForceTorque fo = drag_force_torque(cube_off, v, rho);
    expect_vec_near(fo.force_body_N, F, 1e-14 * F.norm(), "offset cube F");
    expect_vec_near(fo.torque_body_Nm, -d.cross(F), 1e-14 * F.norm() * L, "offset cube T");
    const double A_box =
        (ly * lz * std::abs(v.x()) + lx * lz * std::abs(v.y()) + lx * ly * std::abs(v.z())) / vn;
    const Eigen::Vector3d Fb = -0.5 * rho * cd * A_box * vn * vn * vh;
    expect_vec_near(drag_force_torque(box, v, rho).force_body_N, Fb, 1e-14 * Fb.norm(), "box F");
  }
}

// SRP on a black cube (specular = diffuse = 0): F = -P A_proj s, A_proj = A (|sx|+|sy|+|sz|) for
// unit s; torque zero about the centre and -d x F with the CoM offset d. A white diffuse cube
// adds the normal terms: F = -P A sum_faces cos_i (s + 2/3 n_i), and on the three lit faces
// cos_i n_i = (sx, 0, 0), (0, sy, 0), (0, 0, sz), so F = -P A (|sx| + |sy| + |sz| + 2/3) s.
TEST(Surface, SrpOnCube) {
  const double L = 0.1;
  const double A = L * L;
  const double P = solar_radiation_pressure_Npm2(1.01 * kAstronomicalUnit_m);
  const Eigen::Vector3d d(-0.01, 0.005, 0.02);
  const std::vector<Plate> black = box_plates(L, L, L);
  const std::vector<Plate> black_off = box_plates(L, L, L, d);
  const std::vector<Plate> white = box_plates(L, L, L, Eigen::Vector3d::Zero(), 2.2, 0.0, 1.0);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d s = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const double A_proj = A * (std::abs(s.x()) + std::abs(s.y()) + std::abs(s.z()));
    const Eigen::Vector3d F = -P * A_proj * s;
    const ForceTorque ft = srp_force_torque(black, s, P);
    expect_vec_near(ft.force_body_N, F, 1e-14 * F.norm(), "black F");
    expect_vec_near(ft.torque_body_Nm, Eigen::Vector3d::Zero(), 1e-15 * F.norm() * L, "black T");
    const ForceTorque fo = srp_force_torque(black_off, s, P);
    expect_vec_near(fo.torque_body_Nm, -d.cross(F), 1e-14 * F.norm() * L, "offset black T");
    const Eigen::Vector3d Fw = -P * A * (std::abs(s.x()) + std::abs(s.y()) + std::abs(s.z()) + 2.0 / 3.0) * s;
    expect_vec_near(srp_force_torque(white, s, P).force_body_N, Fw, 1e-14 * Fw.norm(), "white F");
  }
}

// P = 4.56e-6 N/m^2 at 1 AU, as the inverse square of the distance, times the shadow fraction.
TEST(Surface, SolarRadiationPressure) {
  EXPECT_DOUBLE_EQ(solar_radiation_pressure_Npm2(kAstronomicalUnit_m), 4.56e-6);
  EXPECT_DOUBLE_EQ(solar_radiation_pressure_Npm2(2.0 * kAstronomicalUnit_m), 4.56e-6 / 4.0);
  EXPECT_DOUBLE_EQ(solar_radiation_pressure_Npm2(kAstronomicalUnit_m, 0.25), 4.56e-6 / 4.0);
  EXPECT_EQ(solar_radiation_pressure_Npm2(kAstronomicalUnit_m, 0.0), 0.0);
}

TEST(Plate, ValidationNamesPlateAndField) {
  std::vector<Plate> ok = box_plates(0.1, 0.2, 0.3);
  EXPECT_NO_THROW(validate_plates(ok));
  auto with = [&](std::size_t i, const std::function<void(Plate&)>& f) {
    std::vector<Plate> p = ok;
    f(p[i]);
    return p;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  test::expect_error([&] { validate_plates(with(2, [](Plate& p) { p.area_m2 = 0.0; })); },
                     "plate 2: area_m2 = 0 must be finite and > 0");
  test::expect_error([&] { validate_plates(with(0, [](Plate& p) { p.area_m2 = -1.0; })); },
                     "plate 0: area_m2 = -1");
  test::expect_error([&] { validate_plates(with(1, [&](Plate& p) { p.area_m2 = nan; })); },
                     "plate 1: area_m2 = nan");
  test::expect_error(
      [&] { validate_plates(with(3, [](Plate& p) { p.normal_body = Eigen::Vector3d(1.0, 1.0, 0.0); })); },
      "plate 3: normal_body is not a unit vector (|n| = 1.41421356237309");
  test::expect_error([&] { validate_plates(with(4, [](Plate& p) { p.normal_body *= 1.0 + 2e-9; })); },
                     "plate 4: normal_body is not a unit vector");
  EXPECT_NO_THROW(validate_plates(with(4, [](Plate& p) { p.normal_body *= 1.0 + 5e-10; })));
  test::expect_error([&] { validate_plates(with(5, [&](Plate& p) { p.normal_body.x() = nan; })); },
                     "plate 5: normal_body is not finite");
  test::expect_error([&] { validate_plates(with(1, [&](Plate& p) { p.cp_body_m.z() = nan; })); },
                     "plate 1: cp_body_m is not finite");
  test::expect_error([&] { validate_plates(with(0, [](Plate& p) { p.cd = -0.1; })); },
                     "plate 0: cd = -0.1 must be finite and >= 0");
  test::expect_error([&] { validate_plates(with(1, [](Plate& p) { p.specular = 1.5; })); },
                     "plate 1: specular = 1.5 is outside [0, 1]");
  test::expect_error([&] { validate_plates(with(2, [](Plate& p) { p.diffuse = -0.1; })); },
                     "plate 2: diffuse = -0.1 is outside [0, 1]");
  test::expect_error(
      [&] {
        validate_plates(with(3, [](Plate& p) {
          p.specular = 0.7;
          p.diffuse = 0.5;
        }));
      },
      "plate 3: specular + diffuse = 1.2 is above 1");
  EXPECT_NO_THROW(validate_plates(with(3, [](Plate& p) {
    p.specular = 0.3;
    p.diffuse = 0.7;
  })));
  test::expect_error([] { (void)box_plates(0.1, 0.0, 0.1); }, "box_plates: ly_m = 0 must be finite and > 0");
  test::expect_error([] { (void)box_plates(0.1, 0.1, 0.1, Eigen::Vector3d::Zero(), 2.2, 0.6, 0.6); },
                     "plate 0: specular + diffuse = 1.2 is above 1");
}

// box_plates' layout: areas, outward normals, and centres of pressure at the face centres less
// the CoM offset.
TEST(Plate, BoxLayout) {
  const Eigen::Vector3d d(0.01, 0.02, -0.03);
  const std::vector<Plate> b = box_plates(0.1, 0.2, 0.3, d);
  double total = 0.0;
  for (const Plate& p : b) {
    total += p.area_m2;
    const int axis =
        p.normal_body.cwiseAbs().maxCoeff() > 0.5
            ? (std::abs(p.normal_body.x()) > 0.5 ? 0 : (std::abs(p.normal_body.y()) > 0.5 ? 1 : 2))
            : -1;
    ASSERT_GE(axis, 0);
    const double Ls[3] = {0.1, 0.2, 0.3};
    EXPECT_NEAR(p.area_m2, Ls[(axis + 1) % 3] * Ls[(axis + 2) % 3], 1e-15);
    expect_vec_near(p.cp_body_m, 0.5 * Ls[axis] * p.normal_body - d, 1e-15, "cp");
    EXPECT_EQ(p.cd, 2.2);
  }
  EXPECT_NEAR(total, 2.0 * (0.1 * 0.2 + 0.2 * 0.3 + 0.1 * 0.3), 1e-15);
}

}  // namespace
}  // namespace magadcs::env
