// Fuzz harness: the TLE and OMM readers (orbit/tle.hpp) and SGP4 on what they accept.
#include <string_view>
#include <vector>

#include "harnesses.hpp"
#include "magadcs/error.hpp"
#include "magadcs/orbit/sgp4.hpp"
#include "magadcs/orbit/tle.hpp"

namespace magadcs::fuzz {
namespace {

void fly(const std::vector<orbit::Tle>& sets) {
  for (const auto& t : sets) {
    try {
      const orbit::Sgp4 s(t);
      (void)s.propagate(0.0);
      (void)s.propagate(1440.0);
    } catch (const Error&) {
      // Sgp4 names the element set by its catalog number, not by the text it came from
    }
  }
}

}  // namespace

int tle(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  orbit::TleParseOptions opt;
  opt.verify_checksum = (data[0] & 1u) == 0;
  opt.alpha5 = (data[0] & 2u) == 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  static constexpr std::string_view tle_source = "fuzz.tle";
  static constexpr std::string_view csv_source = "fuzz.csv";
  static constexpr std::string_view json_source = "fuzz.json";
  try {
    fly(orbit::parse_tle_text(text, tle_source, opt));
  } catch (const Error& e) {
    require_names_source(e.what(), tle_source);
  }
  try {
    fly(orbit::parse_omm_csv_text(text, csv_source));
  } catch (const Error& e) {
    require_names_source(e.what(), csv_source);
  }
  try {
    fly(orbit::parse_omm_json_text(text, json_source));
  } catch (const Error& e) {
    require_names_source(e.what(), json_source);
  }
  return 0;
}

}  // namespace magadcs::fuzz
