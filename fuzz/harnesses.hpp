// The fuzz harnesses (docs/robustness.md, "Fuzzing"). Each takes any bytes and feeds them to one
// of magadcs's readers of other people's files. magadcs::Error is a correct outcome (the input was
// refused); so is a successful parse. Anything else is a finding: another exception escapes
// (libFuzzer reports it as a crash), the sanitizers stop the run, or the harness aborts because
// an Error does not name its source.
//
// The same functions are built two ways (fuzz/CMakeLists.txt): as libFuzzer targets
// (libfuzzer_main.cpp, MAGADCS_FUZZ=ON, clang) and into magadcs_fuzz_replay (replay_main.cpp),
// which the test suite runs over the stored corpora with any compiler.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace magadcs::fuzz {

using Harness = int (*)(const std::uint8_t* data, std::size_t size);

// The coefficient loaders: the input read as an IGRF table, as SHC and as a WMM .COF file;
// what loads is made a FieldModel and evaluated at one point of its span.
int coefficients(const std::uint8_t* data, std::size_t size);
// The scenario loader (io::parse_scenario): YAML text in, a LoadedScenario or an Error out.
int scenario(const std::uint8_t* data, std::size_t size);
// The requirements file of magadcs tune (io::parse_requirements).
int requirements(const std::uint8_t* data, std::size_t size);
// magadcs field's CSV reader and evaluator (apps/magadcs/field_eval.hpp); the first byte picks
// the options (frame, format, extrapolation, ellipsoid).
int field_csv(const std::uint8_t* data, std::size_t size);
// Element sets: the input read as TLE text (the first byte picks the checksum and alpha-5
// options), as OMM CSV and as OMM JSON; what parses is given to SGP4 and propagated.
int tle(const std::uint8_t* data, std::size_t size);

struct NamedHarness {
  std::string_view name;
  Harness run;
};
inline constexpr NamedHarness kHarnesses[] = {
    {"coefficients", coefficients}, {"scenario", scenario}, {"requirements", requirements},
    {"field_csv", field_csv},       {"tle", tle},
};

// Aborts (a finding) unless an Error's message starts with the source the harness named.
void require_names_source(const char* what, std::string_view source);

}  // namespace magadcs::fuzz
