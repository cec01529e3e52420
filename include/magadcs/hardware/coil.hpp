// Air-core torque-coil sizing (thesis Appendix A.4.1).
//
// A coil of N turns of area A_c carrying a current I has the magnetic moment
//   M = I N A_c                                                               (eq. A.1)
// and draws the power P = I^2 R (eq. A.2) through the wire's resistance
//   R = l_w rho / A_w,   l_w = N p_c                                          (eq. A.3, A.4)
// (rho the resistivity, A_w = pi d_w^2 / 4 the wire's cross-section, p_c the perimeter of one
// turn). Its mass is
//   m_c = (mass/length) N p_c                                                 (eq. A.5)
// Eliminating I and R: the turns that give the moment M at the power P are
//   N = 4 M^2 p_c rho / (P A_c^2 pi d_w^2)                                    (eq. A.6)
// size_coil takes the next whole number of turns (the moment at the power limit grows as
// sqrt(N), M = A_c sqrt(N P A_w / (p_c rho)), so rounding up keeps M >= the requirement) and
// reports the coil at the power limit: I = sqrt(P / R), V = sqrt(P R), M = I N A_c, and the
// smaller current and power that give exactly the required moment.
//
// Geometry: the shape is the coil's inner outline (the thesis's "inside major radius",
// "inner dimensions"), and eq. A.4-A.5 use its perimeter for every turn, as the thesis does.
// The winding is modelled as a square bundle of ceil(sqrt(N)) layers of ceil(sqrt(N)) turns
// (square packing, bare diameter d_w), wound outward from the outline; its mid-line (the outline
// offset outward by half the bundle depth) gives the mean turn perimeter and the mass with it,
// an estimate of what the thesis's inner-perimeter mass leaves out (thesis-errata item 8).
//
// Wires: thesis_wire() is Table A.1 as printed (its diameters and masses per length, the
// resistivity 1.70e-8 ohm m of sec. A.4.1); awg_wire() is any American Wire Gauge from the AWG
// formula (ASTM B258: d = 0.127 mm * 92^((36 - n) / 39)), bare annealed copper of the
// International Annealed Copper Standard (IACS, NBS Handbook 100, 1966: resistivity
// 1/58 ohm mm^2/m at 20 C, temperature coefficient 0.00393 /K at 20 C, density 8890 kg/m^3).
// Neither counts the insulation's mass or thickness.
//
// Units: SI throughout (m, m^2, kg, A, V, ohm, W, A m^2, K).
#pragma once

#include <string>
#include <vector>

namespace magadcs::hardware {

struct Wire {
  std::string name;                 // e.g. "Table A.1 gauge 24", "AWG 24 IACS copper at 293.15 K"
  int gauge = 0;                    // AWG number (0000 = -3, 000 = -2, 00 = -1)
  double diameter_m = 0;            // bare conductor diameter d_w
  double area_m2 = 0;               // conductor cross-section A_w = pi d_w^2 / 4 (as eq. A.6)
  double mass_per_length_kgpm = 0;  // bare copper mass per length [kg/m]
  double resistivity_ohm_m = 0;     // rho of eq. A.3
};

// Table A.1 of the thesis (its gauges 18, 24, 30, 36) with rho = 1.70e-8 ohm m (sec. A.4.1).
// Throws Error naming the gauge for any other.
Wire thesis_wire(int gauge);
// The gauges of Table A.1, ascending.
std::vector<int> thesis_gauges();
// Any AWG gauge -3 (0000) .. 56 of bare IACS annealed copper at temperature_K (200..450 K,
// where the linear temperature law is good to about 1 %). Throws Error naming the gauge or the
// temperature outside these ranges.
Wire awg_wire(int gauge, double temperature_K = 293.15);

enum class ShapeKind { polygon, rectangle, circle };

// The inner outline of one turn.
struct CoilShape {
  ShapeKind kind = ShapeKind::circle;
  int sides = 0;        // polygon: number of sides (>= 3)
  double radius_m = 0;  // polygon: circumradius (the polygon is inscribed in it); circle: radius
  double width_m = 0;   // rectangle
  double height_m = 0;  // rectangle

  static CoilShape polygon(int sides, double circumradius_m) {
    return {ShapeKind::polygon, sides, circumradius_m, 0, 0};
  }
  static CoilShape rectangle(double width_m, double height_m) {
    return {ShapeKind::rectangle, 0, 0, width_m, height_m};
  }
  static CoilShape circle(double radius_m) { return {ShapeKind::circle, 0, radius_m, 0, 0}; }
};

// Throws Error naming the field for non-finite or non-positive dimensions, or fewer than 3 sides.
void validate(const CoilShape& s);
// Enclosed area A_c: polygon (n/2) R^2 sin(2 pi / n), rectangle w h, circle pi r^2.
double area_m2(const CoilShape& s);
// Perimeter p_c: polygon 2 n R sin(pi / n), rectangle 2 (w + h), circle 2 pi r.
double perimeter_m(const CoilShape& s);
// Inradius (the largest circle inside the outline): polygon R cos(pi / n), rectangle
// min(w, h) / 2, circle r.
double inradius_m(const CoilShape& s);
// Perimeter of the outline offset outward by t >= 0: polygon p + 2 n t tan(pi / n),
// rectangle p + 8 t, circle p + 2 pi t (sharp corners kept, as a wound bundle does on a frame).
double offset_perimeter_m(const CoilShape& s, double t_m);

struct CoilOptions {
  // The winding depth available outside the inner outline [m]; 0 = no limit. When positive, a
  // winding bundle deeper than this is rejected ("the turns do not fit").
  double max_winding_depth_m = 0;
};

struct CoilDesign {
  double turns_exact = 0;     // eq. A.6 before rounding
  int turns = 0;              // whole turns, ceil(turns_exact)
  double area_m2 = 0;         // A_c
  double perimeter_m = 0;     // p_c (inner outline)
  double wire_length_m = 0;   // l_w = N p_c (eq. A.4)
  double resistance_ohm = 0;  // eq. A.3
  double mass_kg = 0;         // eq. A.5 on the inner perimeter (the thesis's figure)
  // At the power limit P (eq. A.2):
  double power_W = 0;     // P
  double current_A = 0;   // I = sqrt(P / R)
  double voltage_V = 0;   // V = I R
  double moment_Am2 = 0;  // M = I N A_c (eq. A.1) reached with whole turns, >= required
  // Exactly the required moment:
  double current_for_moment_A = 0;  // M_req / (N A_c)
  double power_for_moment_W = 0;    // I^2 R <= P
  // Winding bundle (square packing of the bare wire, see the header comment):
  double winding_depth_m = 0;         // ceil(sqrt(N)) d_w
  double mean_perimeter_m = 0;        // outline offset outward by winding_depth_m / 2
  double mass_mean_perimeter_kg = 0;  // (mass/length) N mean_perimeter_m
};

// The coil of eq. A.6 for a required moment [A m^2] at an available power [W]. Throws Error
// naming the input for: non-finite or non-positive moment or power; an invalid shape or wire;
// an outline whose inradius is not larger than the wire's diameter (not one turn fits); more
// than 1e7 turns (the coil is too small for the requirement); a winding deeper than
// options.max_winding_depth_m.
CoilDesign size_coil(double moment_Am2, double power_W, const CoilShape& shape, const Wire& wire,
                     const CoilOptions& options = {});

}  // namespace magadcs::hardware
