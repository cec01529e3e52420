// magadcs field: the geomagnetic field at one point (flags) or at many (CSV on standard input).
// The options are here; the evaluation and the CSV reader are in field_eval.cpp.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "field_eval.hpp"
#include "magadcs/error.hpp"

namespace magadcs::cli {

std::function<int()> add_field_command(CLI::App& app) {
  auto args = std::make_shared<FieldArgs>();
  CLI::App* sub =
      app.add_subcommand("field", "Evaluate the geomagnetic main field (IGRF, WMM, any coefficient file)");
  sub->footer(
      "One point from flags, or many from CSV (standard input or --input) whose header names the\n"
      "columns: geodetic lat_deg,lon_deg,alt_km (WGS84) or geocentric r_km,colat_deg,lon_deg, and a\n"
      "time column date (UTC, ISO 8601) or year (decimal). Output: CSV with a header naming columns\n"
      "and units (input columns first), or JSON. A bad line gets 'error: SOURCE:LINE: ...' on stderr,\n"
      "the other lines go on, and the exit status is 1. Exit status 2: the run could not start.\n"
      "Frames: ned = north/east/down with H F I D (geodetic for geodetic input, local geocentric for\n"
      "geocentric input, as the official IGRF software); spherical = B_r, B_theta, B_phi;\n"
      "ecef; eci (rotated by Greenwich mean sidereal time of the date).");
  sub->add_option("--model", args->model,
                  "Built-in model (igrf-14: 1900-2030, wmm-2025: 2024-11-13 to 2029-11-13, thesis-b1: "
                  "1900-2005) or the path of an IGRF table, SHC or WMM .COF file. Default: wmm-2025 in its "
                  "span, igrf-14 elsewhere");
  sub->add_option("--degree", args->degree, "Truncate at this degree (1 = tilted dipole, 2 = quadrupole)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--lat", args->lat_deg, "Geodetic latitude [deg]");
  sub->add_option("--lon", args->lon_deg, "East longitude [deg]");
  sub->add_option("--alt-km", args->alt_km, "Height above the WGS84 ellipsoid [km]");
  sub->add_option("--r-km", args->r_km, "Geocentric radius [km]");
  sub->add_option("--colat", args->colat_deg, "Geocentric co-latitude [deg]");
  sub->add_option("--date", args->date, "UTC date, e.g. 2025-06-01T12:00:00");
  sub->add_option("--year", args->year, "Decimal year, e.g. 2025.5");
  sub->add_option("--frame", args->frame, "ned | spherical | ecef | eci")->capture_default_str();
  sub->add_option("--format", args->format, "csv | json")->capture_default_str();
  sub->add_option("--input", args->input, "CSV file to read instead of standard input");
  sub->add_option("--ellipsoid", args->ellipsoid,
                  "wgs84, or igrf (a^2 = 40680631.6 km^2, b^2 = 40408296.0 km^2, as the IGRF Fortran code)")
      ->capture_default_str();
  sub->add_flag("--extrapolate", args->extrapolate,
                "Allow dates and radii outside the model's valid span, with a warning");
  return [args]() -> int {
    Evaluator ev(*args);
    const bool point = args->lat_deg || args->lon_deg || args->alt_km || args->r_km || args->colat_deg;
    if (point) {
      if (!args->input.empty()) throw Error("give a point by flags or --input, not both");
      return run_single(*args, ev, std::cout, std::cerr);
    }
    if (!args->input.empty()) {
      if (std::filesystem::is_directory(args->input))
        throw Error(args->input + ": is a folder, not a CSV file");
      std::ifstream f(args->input);
      if (!f) throw Error(args->input + ": cannot open");
      return run_csv(*args, ev, f, args->input, std::cout, std::cerr);
    }
    return run_csv(*args, ev, std::cin, "stdin", std::cout, std::cerr);
  };
}

}  // namespace magadcs::cli
