// Gauss coefficients of a spherical-harmonic model of the main geomagnetic field.
//
// Convention (thesis eq. 2.29-2.33; IGRF and WMM alike): Schmidt semi-normalised g_n^m, h_n^m,
// potential V = a sum_n (a/r)^(n+1) sum_m (g cos m phi + h sin m phi) P_n^m(cos theta), with a
// the reference radius (6371.2 km for IGRF and WMM). Files give nT and nT/yr; the containers
// here hold the same numbers in nT so that they compare with the files digit for digit.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace magadcs::field {

// Index of (n, m), 0 <= m <= n, in the triangular arrays below: n(n+1)/2 + m.
constexpr int coefficient_index(int n, int m) { return n * (n + 1) / 2 + m; }
constexpr int coefficient_count(int degree) { return (degree + 1) * (degree + 2) / 2; }

// One set of coefficients (one epoch, or one secular-variation set).
struct CoefficientSet {
  double year = 0.0;      // decimal year of the epoch (unused for secular variation)
  int degree = 0;         // n_max
  std::vector<double> g;  // [nT] or [nT/yr]; size coefficient_count(degree); g[0] unused (0)
  std::vector<double> h;  // h_n^0 are 0

  double g_nm(int n, int m) const { return n <= degree ? g[coefficient_index(n, m)] : 0.0; }
  double h_nm(int n, int m) const { return n <= degree ? h[coefficient_index(n, m)] : 0.0; }
  static CoefficientSet zeros(int degree, double year = 0.0);
};

// Everything a loader produces; FieldModel validates it and makes it evaluable.
struct ModelSpec {
  std::string name;    // e.g. "IGRF-14", "WMM-2025"
  std::string source;  // file path, or "built-in: ..."
  // Epochs in increasing order of year; coefficients are piecewise linear between them.
  std::vector<CoefficientSet> epochs;
  // Secular variation [nT/yr] applied after the last epoch (IGRF's SV column, WMM's gdot).
  std::optional<CoefficientSet> secular_variation;
  // The span the model is valid over [decimal years]. Outside it evaluation is an error
  // unless the caller asks to extrapolate.
  double valid_from_year = 0.0;
  double valid_to_year = 0.0;
  double reference_radius_m = 6371200.0;
  // The largest geocentric radius the model is stated for [m]. Beyond it, an error unless the
  // caller asks to extrapolate. The core radius (3485 km) is a hard lower limit for all models.
  double max_radius_m = 0.0;
};

}  // namespace magadcs::field
