// Data compiled into the library at build time (see src/CMakeLists.txt).
#pragma once

namespace magadcs::field::builtin {

// data/thesis_table_b1.txt, verbatim.
extern const char* const kThesisTableB1;

// data/igrf14coeffs.txt, IAGA's IGRF-14 table verbatim (its SHA-256 checked at configure time).
extern const char* const kIgrf14Coeffs;

// From geomagnetism@0.2.0 data/wmm-2025.json: index n(n+1)/2 + m, nT and nT/yr.
struct WmmData {
  const char* name;
  double epoch_year;
  int degree;
  const char* start_date;  // ISO UTC
  const char* end_date;
  const double* g;
  const double* h;
  const double* gdot;
  const double* hdot;
  int count;
};
extern const WmmData kWmm2025;

}  // namespace magadcs::field::builtin
