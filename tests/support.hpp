// Test helpers: where the reference data lives, and skipping with a visible message where it
// is absent (../shared is not part of the project).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace magadcs::test {

inline std::string shared_path(const std::string& rel) { return std::string(MAGADCS_SHARED_DIR) + "/" + rel; }
inline std::string geomagnetism_path(const std::string& rel) {
  return std::string(MAGADCS_GEOMAGNETISM_DIR) + "/" + rel;
}
inline std::string source_path(const std::string& rel) { return std::string(MAGADCS_SOURCE_DIR) + "/" + rel; }

inline std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace magadcs::test

// Skips the test, saying which file is missing, when a reference file is absent.
#define MAGADCS_REQUIRE_FILE(path)                                                           \
  do {                                                                                       \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "reference file absent: " << (path); \
  } while (0)
