// How good are the dipole and quadrupole truncations of the main field? (thesis sec. 2.3.3)
//
// For spherical shells r = k R_E, compares the truncated fields with the full model on 20000
// points spread evenly over each shell (a Fibonacci lattice): the largest and the RMS relative
// error in magnitude, | |B_trunc| - |B| | / |B|, and the largest angle between the two vectors.
// Prints a Markdown table (docs/field.md holds its output).
//
//   truncation_accuracy [MODEL] [YEAR]     default: thesis-b1 2000.0
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "magadcs/error.hpp"
#include "magadcs/field/dipole.hpp"
#include "magadcs/field/loaders.hpp"

using magadcs::field::DipoleField;
using magadcs::field::EvalOptions;
using magadcs::field::FieldModel;

int main(int argc, char** argv) try {
  const std::string name = argc > 1 ? argv[1] : "thesis-b1";
  const double year = argc > 2 ? std::stod(argv[2]) : 2000.0;
  const FieldModel model = magadcs::field::load_model(name);
  const EvalOptions full{0, true};  // shells beyond a model's stated radius are evaluated too
  const DipoleField axial = DipoleField::axial(model, year, full);
  const double re = model.reference_radius_m();
  const int npts = 20000;
  std::printf("Model %s at %.2f (degree %d); %d points per shell; errors relative to the full model.\n\n",
              model.name().c_str(), year, model.degree(), npts);
  std::printf("| r / R_E | quadrupole (deg 2): max / RMS magnitude, max direction | "
              "tilted dipole (deg 1): max / RMS magnitude, max direction | "
              "axial dipole: max / RMS magnitude, max direction |\n|---|---|---|---|\n");
  for (double k : {1.0, 1.2, 1.5, 2.0, 3.0, 4.0, 6.6}) {
    struct Acc {
      double max_mag = 0, sum2 = 0, max_ang = 0;
    } acc[3];
    for (int i = 0; i < npts; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / npts;
      const double lon = M_PI * (3.0 - std::sqrt(5.0)) * i;
      const double s = std::sqrt(1.0 - z * z);
      const Eigen::Vector3d r = k * re * Eigen::Vector3d(s * std::cos(lon), s * std::sin(lon), z);
      const Eigen::Vector3d b = model.ecef(year, r, full);
      const Eigen::Vector3d t[3] = {model.ecef(year, r, {2, true}), model.ecef(year, r, {1, true}), axial.ecef(r)};
      for (int j = 0; j < 3; ++j) {
        const double em = std::abs(t[j].norm() - b.norm()) / b.norm();
        const double ang = std::atan2(t[j].cross(b).norm(), t[j].dot(b)) * 180.0 / M_PI;
        acc[j].max_mag = std::max(acc[j].max_mag, em);
        acc[j].sum2 += em * em;
        acc[j].max_ang = std::max(acc[j].max_ang, ang);
      }
    }
    std::printf("| %.1f |", k);
    for (const auto& a : acc) {
      std::printf(" %.1f %% / %.1f %%, %.1f deg |", 100 * a.max_mag, 100 * std::sqrt(a.sum2 / npts), a.max_ang);
    }
    std::printf("\n");
  }
  return 0;
} catch (const magadcs::Error& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 2;
}
