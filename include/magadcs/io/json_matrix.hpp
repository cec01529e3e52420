// Eigen matrices as JSON arrays of rows (nlohmann-json, Debian nlohmann-json3-dev), for the
// command line's and the report's JSON files. Header only: include it where nlohmann-json is.
#pragma once

#include <nlohmann/json.hpp>

namespace magadcs::io {

// [[m00, m01, ...], [m10, ...], ...]
template <class M>
nlohmann::json matrix_json(const M& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json r = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace magadcs::io
