// magadcs coil: size an air-core torque coil (thesis Appendix A.4.1, eq. A.1-A.6).
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "cli_util.hpp"
#include "commands.hpp"
#include "magadcs/error.hpp"
#include "magadcs/hardware/coil.hpp"

namespace magadcs::cli {
namespace {

constexpr double kInch_m = 0.0254;  // exact

struct CoilArgs {
  double moment_Am2 = 0.9;  // thesis sec. A.4.1
  double power_W = 0.25;    // thesis sec. A.4.1 (Table A.2)
  int gauge = 24;           // HokieSat's wire (sec. A.4.2)
  std::string wire = "thesis";
  double temperature_C = 20.0;
  std::string shape;
  int sides = 6;
  std::optional<double> radius_m, radius_in, width_m, width_in, height_m, height_in;
  double max_winding_depth_m = 0.0;
  bool json = false;
};

// One length from a metre or an inch option (not both); `base` names them for messages.
std::optional<double> length_m(const std::optional<double>& m, const std::optional<double>& in,
                               const std::string& base) {
  if (m && in) throw Error("give --" + base + "-m or --" + base + "-in, not both");
  if (m) {
    require_positive(*m, "--" + base + "-m");
    return *m;
  }
  if (in) {
    require_positive(*in, "--" + base + "-in");
    return *in * kInch_m;
  }
  return std::nullopt;
}

hardware::CoilShape make_shape(const CoilArgs& a) {
  const auto r = length_m(a.radius_m, a.radius_in, "radius");
  const auto w = length_m(a.width_m, a.width_in, "width");
  const auto h = length_m(a.height_m, a.height_in, "height");
  if (a.shape == "polygon") {
    if (a.sides < 3) throw Error("--sides " + std::to_string(a.sides) + ": a polygon needs at least 3");
    if (!r) throw Error("--shape polygon needs --radius-m (or --radius-in), the circumradius");
    return hardware::CoilShape::polygon(a.sides, *r);
  }
  if (a.shape == "rectangle") {
    if (!w || !h) throw Error("--shape rectangle needs --width-m and --height-m (or -in)");
    return hardware::CoilShape::rectangle(*w, *h);
  }
  if (a.shape == "circle") {
    if (!r) throw Error("--shape circle needs --radius-m (or --radius-in)");
    return hardware::CoilShape::circle(*r);
  }
  throw Error("--shape '" + a.shape + "': must be polygon, rectangle or circle");
}

int run_coil(const CoilArgs& a) {
  require_positive(a.moment_Am2, "--moment-Am2");
  require_positive(a.power_W, "--power-W");
  if (!std::isfinite(a.max_winding_depth_m) || a.max_winding_depth_m < 0.0)
    throw Error("--max-winding-depth-m " + fmt(a.max_winding_depth_m) + ": must be >= 0 (0 = no limit)");
  hardware::Wire wire;
  if (a.wire == "thesis") {
    try {
      wire = hardware::thesis_wire(a.gauge);
    } catch (const Error& e) {
      throw Error("--gauge " + std::to_string(a.gauge) + ": " + e.what() + " (--wire awg)");
    }
  } else if (a.wire == "awg") {
    if (!std::isfinite(a.temperature_C)) throw Error("--temperature-C: must be finite");
    try {
      wire = hardware::awg_wire(a.gauge, a.temperature_C + 273.15);
    } catch (const Error& e) {
      throw Error(std::string("--gauge/--temperature-C: ") + e.what());
    }
  } else {
    throw Error("--wire '" + a.wire + "': must be thesis or awg");
  }
  const hardware::CoilShape shape = make_shape(a);
  hardware::CoilOptions opt;
  opt.max_winding_depth_m = a.max_winding_depth_m;
  hardware::CoilDesign d;
  try {
    d = hardware::size_coil(a.moment_Am2, a.power_W, shape, wire, opt);
  } catch (const Error& e) {  // geometry against the wire: name the shape's options
    std::string dims = "--shape " + a.shape;
    if (a.shape == "polygon") dims += " --sides " + std::to_string(a.sides);
    if (a.shape == "rectangle")
      dims += " --width-m " + fmt(shape.width_m) + " --height-m " + fmt(shape.height_m);
    else
      dims += " --radius-m " + fmt(shape.radius_m);
    throw Error(dims + " --gauge " + std::to_string(a.gauge) + ": " + e.what());
  }

  std::string shape_name = a.shape;
  if (a.shape == "polygon") shape_name += std::to_string(a.sides);
  const std::pair<const char*, double> rows[] = {
      {"turns_exact", d.turns_exact},
      {"turns", d.turns},
      {"area_m2", d.area_m2},
      {"perimeter_m", d.perimeter_m},
      {"wire_length_m", d.wire_length_m},
      {"resistance_ohm", d.resistance_ohm},
      {"power_W", d.power_W},
      {"current_A", d.current_A},
      {"voltage_V", d.voltage_V},
      {"moment_Am2", d.moment_Am2},
      {"current_for_moment_A", d.current_for_moment_A},
      {"power_for_moment_W", d.power_for_moment_W},
      {"mass_kg", d.mass_kg},
      {"winding_depth_m", d.winding_depth_m},
      {"mean_perimeter_m", d.mean_perimeter_m},
      {"mass_mean_perimeter_kg", d.mass_mean_perimeter_kg},
  };
  if (a.json) {
    nlohmann::ordered_json j;
    j["shape"] = shape_name;
    j["wire"] = wire.name;
    j["wire_diameter_m"] = wire.diameter_m;
    j["required_moment_Am2"] = a.moment_Am2;
    for (const auto& [k, v] : rows) {
      if (std::string(k) == "turns")
        j[k] = d.turns;
      else
        j[k] = v;
    }
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::string head = "shape,wire,required_moment_Am2";
  std::string line = shape_name + "," + wire.name + "," + fmt(a.moment_Am2);
  for (const auto& [k, v] : rows) {
    head += std::string(",") + k;
    line += "," + fmt(v);
  }
  std::cout << head << "\n" << line << "\n";
  return 0;
}

}  // namespace

std::function<int()> add_coil_command(CLI::App& app) {
  auto a = std::make_shared<CoilArgs>();
  CLI::App* sub = app.add_subcommand("coil", "Size an air-core torque coil (thesis Appendix A, eq. A.1-A.6)");
  sub->add_option("--moment-Am2", a->moment_Am2, "Required magnetic moment [A m^2]")->capture_default_str();
  sub->add_option("--power-W", a->power_W, "Available power [W]")->capture_default_str();
  sub->add_option("--gauge", a->gauge, "Wire gauge (AWG number)")->capture_default_str();
  sub->add_option("--wire", a->wire,
                  "thesis: Table A.1 (gauges 18, 24, 30, 36; rho 1.70e-8 ohm m); awg: any gauge -3..56, "
                  "bare IACS annealed copper")
      ->capture_default_str();
  sub->add_option("--temperature-C", a->temperature_C, "Wire temperature for --wire awg [deg C]")
      ->capture_default_str();
  sub->add_option("--shape", a->shape, "polygon | rectangle | circle (the inner outline of a turn)")
      ->required();
  sub->add_option("--sides", a->sides, "Number of sides of --shape polygon")->capture_default_str();
  sub->add_option("--radius-m", a->radius_m, "Polygon circumradius or circle radius [m]");
  sub->add_option("--radius-in", a->radius_in, "The same in inches");
  sub->add_option("--width-m", a->width_m, "Rectangle width [m]");
  sub->add_option("--width-in", a->width_in, "The same in inches");
  sub->add_option("--height-m", a->height_m, "Rectangle height [m]");
  sub->add_option("--height-in", a->height_in, "The same in inches");
  sub->add_option("--max-winding-depth-m", a->max_winding_depth_m,
                  "Winding depth available outside the inner outline [m]; 0 = no limit")
      ->capture_default_str();
  sub->add_flag("--json", a->json, "Print JSON instead of a CSV table");
  sub->footer(
      "Turns from eq. A.6, rounded up to whole turns; resistance, current and voltage at the power\n"
      "limit (eq. A.2-A.4), the moment then reached (eq. A.1, >= the requirement), and the current\n"
      "and power for exactly the required moment; mass from eq. A.5 on the inner perimeter (as the\n"
      "thesis), and on the winding's mean perimeter (square-packed bundle). HokieSat (Table A.2):\n"
      "  magadcs coil --shape polygon --sides 6 --radius-in 5.69     (80 turns)\n"
      "  magadcs coil --shape rectangle --width-in 7 --height-in 9   (133 turns)\n"
      "Exit status 2 on bad input, with 'error: ...' naming the option.");
  return [a]() -> int { return run_coil(*a); };
}

}  // namespace magadcs::cli
