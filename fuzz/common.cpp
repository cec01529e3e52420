#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "harnesses.hpp"

namespace magadcs::fuzz {

void require_names_source(const char* what, std::string_view source) {
  if (std::string_view(what).substr(0, source.size()) != source) {
    std::fprintf(stderr, "fuzz: an Error that does not name its source '%.*s': %s\n",
                 static_cast<int>(source.size()), source.data(), what);
    std::abort();
  }
}

}  // namespace magadcs::fuzz
