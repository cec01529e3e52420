// The scenario reader's parts that the dispersions' reader shares (src/io only): the checked
// accessors of a YAML document, every error "FILE:LINE: KEY.PATH: cause".
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "magadcs/error.hpp"
#include "magadcs/io/dispersions.hpp"
#include "magadcs/io/scenario.hpp"

namespace magadcs::io::detail {

constexpr double kDeg = M_PI / 180.0;

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& path, const std::string& what) const {
    throw Error(where(n, path) + ": " + what);
  }
  // "FILE:LINE: KEY.PATH" of a node (without the line where the node is not in the file)
  [[nodiscard]] std::string where(const YAML::Node& n, const std::string& path) const {
    const int line = n.IsDefined() ? n.Mark().line + 1 : 0;
    return source_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " + path;
  }

  // Checks that `n` is a map whose keys are all in `allowed`.
  void keys(const YAML::Node& n, const std::string& path, const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, path.empty() ? "(top level)" : path, "expected a mapping of keys");
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        fail(kv.first, path.empty() ? "(top level)" : path, "a key must be a plain name");
      const std::string k = kv.first.Scalar();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, join(path, k), "unknown key (allowed here: " + list + ")");
      }
    }
  }

  YAML::Node required(const YAML::Node& map, const std::string& path, const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) fail(map, join(path, key), "required key is missing");
    return n;
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, path, "'" + n.Scalar() + "' is not a number");
    }
    if (!std::isfinite(v)) fail(n, path, "must be finite");
    return v;
  }
  double positive(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (!(v > 0.0)) fail(n, path, "must be positive");
    return v;
  }
  double number_or(const YAML::Node& map, const std::string& path, const std::string& key,
                   double dflt) const {
    const YAML::Node n = map[key];
    return n.IsDefined() ? number(n, join(path, key)) : dflt;
  }
  bool boolean(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected true or false");
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, path, "'" + n.Scalar() + "' is not true or false");
    }
  }
  std::string text(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a string");
    return n.Scalar();
  }
  std::string choice(const YAML::Node& n, const std::string& path,
                     const std::set<std::string>& options) const {
    std::string s = text(n, path);
    if (!options.count(s)) {
      std::string list;
      for (const auto& o : options) list += (list.empty() ? "" : ", ") + o;
      fail(n, path, "'" + s + "' is not one of " + list);
    }
    return s;
  }
  Eigen::VectorXd vector(const YAML::Node& n, const std::string& path, int size) const {
    if (!n.IsSequence() || static_cast<int>(n.size()) != size) {
      fail(n, path, "expected a list of " + std::to_string(size) + " numbers");
    }
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i)
      v[i] = number(n[static_cast<std::size_t>(i)], path + "[" + std::to_string(i) + "]");
    return v;
  }
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& path) const { return vector(n, path, 3); }
  // A 3x3 matrix as [[..],[..],[..]], or its diagonal as [a, b, c].
  Eigen::Matrix3d mat3(const YAML::Node& n, const std::string& path) const {
    if (n.IsSequence() && n.size() == 3 && n[0].IsScalar()) return vec3(n, path).asDiagonal();
    if (!n.IsSequence() || n.size() != 3)
      fail(n, path, "expected a 3x3 matrix [[..],[..],[..]] or its diagonal [a, b, c]");
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i)
      m.row(i) = vec3(n[static_cast<std::size_t>(i)], path + "[" + std::to_string(i) + "]");
    return m;
  }
  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

// The document of a YAML file, every mapping's keys checked (plain names, each given once);
// `what` names the kind of file in the message for an empty one.
YAML::Node parse_yaml(const std::string& text, const std::string& source, const std::string& what);

// read_scenario on a document parse_yaml has read (a campaign's run edits it in between).
ScenarioConfig parse_scenario_root(const YAML::Node& root, const std::string& source,
                                   const std::string& base_dir, const ParseOptions& options);
// The dispersions section of a scenario document (root["dispersions"]).
Dispersions parse_dispersions(const YAML::Node& root, const std::string& source);

}  // namespace magadcs::io::detail
