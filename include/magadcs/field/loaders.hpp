// Coefficient files and the built-in models.
//
// Formats read (each parser checks every row and throws Error "FILE:LINE: cause"):
//  - IGRF table, as IAGA's igrf14coeffs.txt: "#" comments, a header line
//    "g/h n m 1900.0 ... 2025.0 2025-30" (epochs, then an optional secular-variation column
//    "YYYY-YY" in nT/yr valid to its second year), rows "g|h n m values...".
//  - SHC, as IAGA's IGRF14.shc: "#" comments, "nmin nmax ntimes order steps [tmin tmax]",
//    a line of ntimes epochs, rows "n m values..." with m < 0 for h_n^|m|; only piecewise-linear
//    models (spline order 2) are accepted.
//  - WMM .COF, as NOAA's WMM.COF: "epoch name date", rows "n m g h gdot hdot", ended by a line
//    of 9s; valid for 5 years from the epoch, heights to 850 km (the WMM's stated range).
// Built-in models:
//  - "thesis-b1": the thesis's Table B.1 (IGRF/DGRF 1900-2000, degree 10, SV 2000-2005),
//    transcribed into data/thesis_table_b1.txt and compiled in.
//  - "wmm-2025": WMM-2025 (degree 12, valid 2024-11-13 to 2029-11-13), compiled in at build
//    time from npm package geomagnetism@0.2.0 (data/wmm-2025.json).
//  - "igrf-14": IGRF-14 (IAGA 2024; IGRF/DGRF 1900-2025 every 5 years, degree 10 to 1995 and
//    13 from 2000, SV 2025-2030; valid 1900.0-2030.0): IAGA's table igrf14coeffs.txt, committed
//    byte for byte as data/igrf14coeffs.txt (provenance and SHA-256 in data/README.md, checked at
//    configure time) and compiled in.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "magadcs/field/coefficients.hpp"
#include "magadcs/field/model.hpp"

namespace magadcs::field {

// Radius beyond which the internal-field models are not stated valid: 7 Earth radii. The
// thesis (sec. 2.3.3) puts the limit of validity at about synchronous orbit (6.6 R_E); 7 R_E
// keeps geostationary orbits (6.62 R_E) in range.
inline constexpr double kInternalFieldMaxRadius_m = 7.0 * 6371.2e3;

ModelSpec read_igrf_table(std::istream& in, const std::string& source);
ModelSpec read_shc(std::istream& in, const std::string& source);
ModelSpec read_cof(std::istream& in, const std::string& source);

// Reads a coefficient file, telling the format from its content.
ModelSpec read_model_file(const std::string& path);

struct BuiltinInfo {
  std::string name;
  std::string description;
  double valid_from_year;
  double valid_to_year;
};
std::vector<BuiltinInfo> builtin_models();
FieldModel builtin_model(const std::string& name);  // throws Error listing the names

// A built-in name or a file path.
FieldModel load_model(const std::string& name_or_path);
// The built-in model magadcs uses when none is named: WMM-2025 in its span (2024-11-13 to
// 2029-11-13), IGRF-14 elsewhere in 1900.0-2030.0 (both ends included); otherwise an Error asking
// for a coefficient file. "thesis-b1" is never the default: scenarios of the thesis name it.
std::string default_model_name(double year);

}  // namespace magadcs::field
