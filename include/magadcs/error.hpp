// The one exception type of magadcs.
//
// Every public entry point that rejects its input throws magadcs::Error with a message that
// names the input (field, file and line where there is one) and the cause. Only the command-line
// tool catches it.
#pragma once

#include <stdexcept>
#include <string>

namespace magadcs {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace magadcs
