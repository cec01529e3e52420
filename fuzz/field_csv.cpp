// Fuzz harness: magadcs field's CSV reader (apps/magadcs/field_eval.hpp).
#include <memory>
#include <sstream>
#include <string>

#include "field_eval.hpp"
#include "harnesses.hpp"
#include "magadcs/error.hpp"

namespace magadcs::fuzz {

int field_csv(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // 32 option sets from the first byte, each with its evaluator kept (it caches the models)
  static const char* frames[] = {"ned", "spherical", "ecef", "eci"};
  static std::unique_ptr<cli::FieldArgs> args[32];
  static std::unique_ptr<cli::Evaluator> evaluators[32];
  const unsigned k = data[0] & 31u;
  if (!evaluators[k]) {
    args[k] = std::make_unique<cli::FieldArgs>();
    args[k]->frame = frames[k & 3u];
    args[k]->format = (k & 4u) ? "json" : "csv";
    args[k]->extrapolate = (k & 8u) != 0;
    args[k]->ellipsoid = (k & 16u) ? "igrf" : "wgs84";
    evaluators[k] = std::make_unique<cli::Evaluator>(*args[k]);
  }
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  std::ostringstream out, err;
  static const std::string source = "fuzz.csv";
  try {
    (void)cli::run_csv(*args[k], *evaluators[k], in, source, out, err);
  } catch (const Error& e) {
    require_names_source(e.what(), source);
  }
  return 0;
}

}  // namespace magadcs::fuzz
