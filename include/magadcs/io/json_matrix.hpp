// Eigen matrices as JSON arrays of rows (nlohmann-json, Debian nlohmann-json3-dev), for the
// command line's and the report's JSON files. Header only: include it where nlohmann-json is.
#pragma once

#include <Eigen/Core>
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

// The inverse: an array of equal rows of numbers as a matrix (nlohmann's type_error for
// anything else; .at() checks the bounds).
inline Eigen::MatrixXd matrix_from_json(const nlohmann::json& rows) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), rows.empty() ? 0 : static_cast<Eigen::Index>(rows.at(0).size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      m(i, j) = rows.at(static_cast<std::size_t>(i)).at(static_cast<std::size_t>(j)).get<double>();
  return m;
}

}  // namespace magadcs::io
