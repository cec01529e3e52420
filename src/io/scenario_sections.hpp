// The scenario reader's sections (src/io only), each in its own file: scenario_environment.cpp
// (spacecraft.surface, orbit.tle, environment), scenario_hardware.cpp (hardware),
// scenario_laws.cpp (controller, modes and the flight computer's period); scenario.cpp reads the
// rest and composes them. Every error "FILE:LINE: KEY.PATH: cause" (yaml_reader.hpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "magadcs/design/design.hpp"
#include "magadcs/env/surface.hpp"
#include "magadcs/io/scenario.hpp"
#include "magadcs/orbit/tle.hpp"
#include "magadcs/sim/scenario.hpp"
#include "yaml_reader.hpp"

namespace magadcs::io::detail {

// spacecraft.surface: a list of plates, or a box {size_m, com_offset_m, cd, specular, diffuse}.
std::vector<env::Plate> read_surface(const Reader& rd, const YAML::Node& n);
// orbit.tle: a TLE given inline, or a file and the set in it (by name or catalog number).
orbit::Tle read_tle(const Reader& rd, const YAML::Node& n, const std::string& base_dir);
// environment: atmosphere, solar radiation pressure, eclipses.
sim::Environment read_environment(const Reader& rd, const YAML::Node& n);

// hardware (sc: the scenario read so far, for the torquers' moment limits).
sim::Hardware read_hardware(const Reader& rd, const YAML::Node& n, const sim::Scenario& sc,
                            const std::string& base_dir);

// controller or modes.pointing: the linear law's section (an empty spec for none or B-dot).
control::DesignSpec read_controller(const Reader& rd, const YAML::Node& n,
                                    const std::string& P = "controller");
// The flight computer's laws (out.laws: controller, or modes) and its period, once the rest is
// read; the gyro's period is the flight computer's unless given.
void read_laws(const Reader& rd, const YAML::Node& root, ScenarioConfig& out);
// The periodic LQR's gain table over the design's orbits against design.cpp's limit.
void check_gain_table(const Reader& rd, const YAML::Node& root, const sim::Scenario& sc,
                      const control::DesignSpec& spec);

// Whether n is a mapping whose type is one of `types`.
bool has_type(const YAML::Node& n, std::initializer_list<const char*> types);
// The node and key path of the linear law (design, Floquet): modes.pointing with modes, else
// controller (an undefined node where neither is given).
std::pair<YAML::Node, std::string> law_node(const YAML::Node& root);
// node[key] where node may be undefined (yaml-cpp throws for a key of an undefined node).
YAML::Node child(const YAML::Node& node, const char* key);

// A number >= 0 (noise densities, windows, time constants), with the line of the key.
double non_negative(const Reader& rd, const YAML::Node& n, const std::string& path, const std::string& what);
// One number for the three axes, or [x, y, z].
Eigen::Vector3d per_axis(const Reader& rd, const YAML::Node& n, const std::string& path);
Eigen::Vector3d per_axis_non_negative(const Reader& rd, const YAML::Node& n, const std::string& path,
                                      const std::string& what);

}  // namespace magadcs::io::detail
