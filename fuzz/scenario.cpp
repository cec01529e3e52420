// Fuzz harness: the scenario loader (io/scenario.hpp).
#include <string>

#include "harnesses.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/error.hpp"

namespace magadcs::fuzz {

int scenario(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::string source = "fuzz.yaml";
  try {
    // relative paths (field.model, orbit.tle) resolve into a folder that does not exist
    (void)assemble::parse_scenario(text, source, "/nonexistent-magadcs-fuzz");
  } catch (const Error& e) {
    require_names_source(e.what(), source);
  }
  return 0;
}

int requirements(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::string source = "fuzz-requirements.yaml";
  try {
    (void)io::parse_requirements(text, source);
  } catch (const Error& e) {
    require_names_source(e.what(), source);
  }
  return 0;
}

}  // namespace magadcs::fuzz
