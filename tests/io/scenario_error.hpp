// Test helper: "this scenario text is refused with this message", the message checked for the
// FILE:LINE: key it names and for its cause (the scenario loader's error format, docs/scenario.md).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "magadcs/error.hpp"
#include "magadcs/assemble/assemble.hpp"
#include "magadcs/io/scenario.hpp"
#include "support.hpp"

namespace magadcs::test {

// Parses text as the file "s.yaml" and expects an Error naming s.yaml:LINE: KEY and CAUSE.
inline void expect_scenario_error(const std::string& text, int line, const std::string& key,
                                  const std::string& cause,
                                  const std::source_location where = std::source_location::current()) {
  const std::string at = "s.yaml:" + std::to_string(line) + ": " + key;
  (void)expect_error([&] { (void)assemble::parse_scenario(text, "s.yaml"); }, {at, cause}, where);
}

}  // namespace magadcs::test
