// Small helpers shared by the subcommands: number formatting for messages and output, and the
// check of a positive option value.
#pragma once

#include <cmath>
#include <string>

#include "magadcs/error.hpp"

namespace magadcs::cli {

// x with 10 significant digits, as the messages and tables print numbers.
inline std::string fmt(double x) { return format_number(x); }

// Throws Error "OPTION X: must be finite" or "...: must be positive".
inline void require_positive(double x, const std::string& option) {
  if (!std::isfinite(x)) throw Error(option + " " + fmt(x) + ": must be finite");
  if (!(x > 0.0)) throw Error(option + " " + fmt(x) + ": must be positive");
}

}  // namespace magadcs::cli
