// How good are the dipole and quadrupole truncations of the main field? (thesis sec. 2.3.3)
//
// For spherical shells r = k R_E (1.06 R_E: 380 km, the HokieSat orbit), compares the truncated fields with
// the full model on 20000 points spread evenly over each shell: the largest and the RMS relative error in
// magnitude, and the largest angle between the two vectors. Prints a Markdown table (docs/field.md holds its
// output).
//
//   truncation_accuracy [MODEL] [YEAR]     default: thesis-b1 2000.0
#include <cmath>
#include <cstdio>
#include <string>

#include "magadcs/error.hpp"
#include "magadcs/field/accuracy.hpp"
#include "magadcs/field/dipole.hpp"
#include "magadcs/field/loaders.hpp"

namespace mf = magadcs::field;

int main(int argc, char** argv) try {
  const std::string name = argc > 1 ? argv[1] : "thesis-b1";
  const double year = argc > 2 ? std::stod(argv[2]) : 2000.0;
  const mf::FieldModel model = mf::load_model(name);
  const mf::EvalOptions full{0, true};  // shells beyond a model's stated radius are evaluated too
  const mf::DipoleField axial = mf::DipoleField::axial(model, year, full);
  auto truncated = [&](int n) {
    return [&model, year, n](const Eigen::Vector3d& r) { return model.ecef(year, r, {n, true}); };
  };
  auto reference = truncated(0);
  std::printf("Model %s at %.2f (degree %d); 20000 points per shell; errors relative to the full model.\n\n",
              model.name().c_str(), year, model.degree());
  std::printf(
      "| r / R_E | quadrupole (deg 2): max / RMS magnitude, max direction | "
      "tilted dipole (deg 1): max / RMS magnitude, max direction | "
      "axial dipole: max / RMS magnitude, max direction |\n|---|---|---|---|\n");
  for (double k : {1.0, 1.06, 1.2, 1.5, 2.0, 3.0, 4.0, 6.6}) {
    const double r = k * model.reference_radius_m();
    const mf::ShellError e[3] = {
        mf::shell_error(truncated(2), reference, r), mf::shell_error(truncated(1), reference, r),
        mf::shell_error([&](const Eigen::Vector3d& p) { return axial.ecef(p); }, reference, r)};
    std::printf("| %.2f |", k);
    for (const auto& x : e) {
      std::printf(" %.1f %% / %.1f %%, %.1f deg |", 100 * x.max_magnitude, 100 * x.rms_magnitude,
                  x.max_angle_rad * 180.0 / M_PI);
    }
    std::printf("\n");
  }
  return 0;
} catch (const magadcs::Error& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 2;
}
