#include "magadcs/env/surface.hpp"

#include <cmath>
#include <string>

#include "magadcs/error.hpp"

namespace magadcs::env {
namespace {

[[noreturn]] void bad(std::size_t i, const std::string& what) {
  throw Error("plate " + std::to_string(i) + ": " + what);
}

bool in01(double x) { return std::isfinite(x) && x >= 0.0 && x <= 1.0; }

}  // namespace

void validate_plates(std::span<const Plate> plates) {
  for (std::size_t i = 0; i < plates.size(); ++i) {
    const Plate& p = plates[i];
    if (!std::isfinite(p.area_m2) || p.area_m2 <= 0.0) {
      bad(i, "area_m2 = " + format_number(p.area_m2) + " must be finite and > 0");
    }
    if (!p.normal_body.allFinite()) bad(i, "normal_body is not finite");
    const double n = p.normal_body.norm();
    if (std::abs(n - 1.0) > 1e-9) {
      bad(i, "normal_body is not a unit vector (|n| = " + format_number(n, 17) + ", tolerance 1e-9)");
    }
    if (!p.cp_body_m.allFinite()) bad(i, "cp_body_m is not finite");
    if (!std::isfinite(p.cd) || p.cd < 0.0)
      bad(i, "cd = " + format_number(p.cd) + " must be finite and >= 0");
    if (!in01(p.specular)) bad(i, "specular = " + format_number(p.specular) + " is outside [0, 1]");
    if (!in01(p.diffuse)) bad(i, "diffuse = " + format_number(p.diffuse) + " is outside [0, 1]");
    if (p.specular + p.diffuse > 1.0 + 1e-12) {
      bad(i, "specular + diffuse = " + format_number(p.specular + p.diffuse) +
                 " is above 1 (absorption = 1 - specular - diffuse must be >= 0)");
    }
  }
}

Surface::Surface(std::span<const Plate> plates) : n_(plates.size()) {
  validate_plates(plates);
  lanes_.resize((plates.size() + 3) / 4);
  for (Lanes& l : lanes_) {
    for (Lane* x : {&l.nx, &l.ny, &l.nz, &l.cx, &l.cy, &l.cz, &l.tx, &l.ty, &l.tz, &l.cd_A, &l.absorbed_A,
                    &l.specular_2A, &l.diffuse_2A3}) {
      x->setZero();  // padding: n = 0, so cos = 0 and the lane adds 0
    }
  }
  for (std::size_t i = 0; i < plates.size(); ++i) {
    const Plate& p = plates[i];
    Lanes& l = lanes_[i / 4];
    const Eigen::Index j = static_cast<Eigen::Index>(i % 4);
    const Eigen::Vector3d t = p.cp_body_m.cross(p.normal_body);
    l.nx[j] = p.normal_body.x(), l.ny[j] = p.normal_body.y(), l.nz[j] = p.normal_body.z();
    l.cx[j] = p.cp_body_m.x(), l.cy[j] = p.cp_body_m.y(), l.cz[j] = p.cp_body_m.z();
    l.tx[j] = t.x(), l.ty[j] = t.y(), l.tz[j] = t.z();
    l.cd_A[j] = p.cd * p.area_m2;
    l.absorbed_A[j] = (1.0 - p.specular) * p.area_m2;
    l.specular_2A[j] = 2.0 * p.specular * p.area_m2;
    l.diffuse_2A3[j] = 2.0 * p.diffuse * p.area_m2 / 3.0;
  }
}

std::vector<Plate> box_plates(double lx_m, double ly_m, double lz_m, const Eigen::Vector3d& com_offset_body_m,
                              double cd, double specular, double diffuse) {
  const double L[3] = {lx_m, ly_m, lz_m};
  const char* names[3] = {"lx_m", "ly_m", "lz_m"};
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(L[k]) || L[k] <= 0.0) {
      throw Error(std::string("box_plates: ") + names[k] + " = " + format_number(L[k]) +
                  " must be finite and > 0");
    }
  }
  if (!com_offset_body_m.allFinite()) throw Error("box_plates: com_offset_body_m is not finite");
  std::vector<Plate> plates;
  plates.reserve(6);
  for (int axis = 0; axis < 3; ++axis) {
    const int j = (axis + 1) % 3;
    const int k = (axis + 2) % 3;
    for (double sign : {1.0, -1.0}) {
      Plate p;
      p.area_m2 = L[j] * L[k];
      p.normal_body = Eigen::Vector3d::Zero();
      p.normal_body[axis] = sign;
      p.cp_body_m = 0.5 * L[axis] * p.normal_body - com_offset_body_m;
      p.cd = cd;
      p.specular = specular;
      p.diffuse = diffuse;
      plates.push_back(p);
    }
  }
  validate_plates(plates);
  return plates;
}

}  // namespace magadcs::env
