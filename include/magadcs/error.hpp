// The one exception type of magadcs.
//
// Every public entry point that rejects its input throws magadcs::Error with a message that
// names the input (field, file and line where there is one) and the cause. Only the command-line
// tool catches it.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace magadcs {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A number as error messages (and the command line's tables) print it: 10 significant digits
// by default; 17 reads back exactly.
inline std::string format_number(double x, int significant_digits = 10) {
  std::ostringstream s;
  s.precision(significant_digits);
  s << x;
  return s.str();
}

}  // namespace magadcs
