// The consumer of tests/consumer: the field of a built-in model at one point, and the
// built-in HokieSat scenario's nonlinear simulation, through the installed library.
//   consumer LAT_DEG LON_DEG ALT_KM YEAR   prints "X Y Z" [nT] (NED, WMM-2025) and the run's
//                                          summary (JSON) on the next line
#include <charconv>
#include <cstdio>
#include <iostream>
#include <string>

#include "magadcs/error.hpp"
#include "magadcs/field/geodesy.hpp"
#include "magadcs/field/model.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/io/results.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/reproduce/thesis.hpp"
#include "magadcs/sim/simulator.hpp"
#include "magadcs/version.hpp"

namespace {
double number(const char* s) {
  double v = 0.0;
  const std::string t(s);
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size()) throw magadcs::Error(std::string("not a number: ") + s);
  return v;
}
std::string shortest(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}
}  // namespace

int main(int argc, char** argv) try {
  if (argc != 5) {
    std::cerr << "usage: consumer LAT_DEG LON_DEG ALT_KM YEAR\n";
    return 2;
  }
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const double lat = number(argv[1]) * kDeg, lon = number(argv[2]) * kDeg;
  const double alt_m = number(argv[3]) * 1e3, year = number(argv[4]);
  const magadcs::field::FieldModel wmm = magadcs::field::builtin_model("wmm-2025");
  const magadcs::field::MagneticElements B = wmm.geodetic(year, {lat, lon, alt_m});
  std::cout << shortest(B.X_T * 1e9) << " " << shortest(B.Y_T * 1e9) << " " << shortest(B.Z_T * 1e9) << "\n";

  magadcs::assemble::LoadedScenario ls =
      magadcs::assemble::parse_scenario(magadcs::reproduce::hokiesat_scenario_yaml(), "built-in hokiesat");
  ls.scenario.duration_s = 600.0;
  const magadcs::sim::Result r = magadcs::sim::simulate(ls.scenario, *ls.controller);
  std::cout << magadcs::io::summary_json(ls.scenario, r, ls.controller->name()) << "\n";
  std::cerr << "consumer: magadcs " << magadcs::kVersion << "\n";
  return 0;
} catch (const magadcs::Error& e) {
  std::cerr << "consumer: error: " << e.what() << "\n";
  return 2;
}
