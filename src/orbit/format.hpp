// Number formatting for the orbit layer's error messages (internal).
#pragma once

#include <sstream>
#include <string>

namespace magadcs::orbit::detail {

// All 17 significant digits, so that a rejected value reads back exactly.
inline std::string num(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

}  // namespace magadcs::orbit::detail
