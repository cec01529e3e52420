// Fuzz harness: the coefficient loaders (field/loaders.hpp).
#include <Eigen/Core>
#include <istream>
#include <sstream>
#include <string>

#include "harnesses.hpp"
#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/field/model.hpp"

namespace magadcs::fuzz {

int coefficients(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  using Reader = field::ModelSpec (*)(std::istream&, const std::string&);
  static const Reader readers[] = {field::read_igrf_table, field::read_shc, field::read_cof};
  static const std::string source = "fuzz.cof";
  for (Reader read : readers) {
    std::istringstream in(text);
    field::ModelSpec spec;
    try {
      spec = read(in, source);
    } catch (const Error& e) {
      require_names_source(e.what(), source);
      continue;
    }
    try {
      const field::FieldModel m(std::move(spec));
      const double year = 0.5 * (m.valid_from_year() + m.valid_to_year());
      (void)m.ecef(year, Eigen::Vector3d(6778.0e3, 1000.0e3, -2000.0e3));
      (void)m.geodetic(m.valid_from_year(), {0.6, -1.4, 500.0e3});
    } catch (const Error& e) {
      require_names_source(e.what(), source);
    }
  }
  return 0;
}

}  // namespace magadcs::fuzz
