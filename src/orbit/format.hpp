// Number formatting for the orbit layer's error messages (internal).
#pragma once

#include <string>

#include "magadcs/error.hpp"

namespace magadcs::orbit::detail {

// All 17 significant digits, so that a rejected value reads back exactly.
inline std::string num(double x) { return format_number(x, 17); }

}  // namespace magadcs::orbit::detail
