// Torque-coil sizing (thesis Appendix A.4.1) against the thesis's Table A.2, the AWG standard
// and the defining equations A.1-A.6.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "magadcs/error.hpp"
#include "magadcs/hardware/coil.hpp"
#include "support.hpp"

namespace {

using magadcs::Error;
using magadcs::hardware::awg_wire;
using magadcs::hardware::CoilOptions;
using magadcs::hardware::CoilShape;
using magadcs::hardware::size_coil;
using magadcs::hardware::thesis_wire;

constexpr double kInch_m = 0.0254;  // exact (international inch)
constexpr double kPi = std::numbers::pi;

// Thesis sec. A.4.1: a hexagon inscribed in a circle of radius 5.69 in, and a 7 x 9 in rectangle,
// 0.9 A m^2 at 0.25 W with 24-gauge wire.
const CoilShape kHexagon = CoilShape::polygon(6, 5.69 * kInch_m);
const CoilShape kRectangle = CoilShape::rectangle(7.0 * kInch_m, 9.0 * kInch_m);

TEST(CoilTableA2, HexagonalCoilTurnsAndMass) {
  const auto d = size_coil(0.9, 0.25, kHexagon, thesis_wire(24));
  EXPECT_EQ(d.turns, 80);  // Table A.2, printed
  // Table A.2 prints 0.128 kg. Eq. A.5 with Table A.1's 1.82 kg/km on the inner perimeter gives
  // about 1.4 % less (thesis-errata item 8): 2 % relative is the stated agreement.
  EXPECT_NEAR(d.mass_kg, 0.128, 0.02 * 0.128);
  EXPECT_LT(d.mass_kg, 0.128);  // the deficit is one-sided: the thesis's figure is the larger
  EXPECT_DOUBLE_EQ(d.power_W, 0.25);
}

TEST(CoilTableA2, RectangularCoilTurnsAndMass) {
  const auto d = size_coil(0.9, 0.25, kRectangle, thesis_wire(24));
  EXPECT_EQ(d.turns, 133);  // Table A.2, printed
  // Table A.2 prints 0.200 kg; about 1.6 % above eq. A.5 (as above, 2 % relative).
  EXPECT_NEAR(d.mass_kg, 0.200, 0.02 * 0.200);
  EXPECT_LT(d.mass_kg, 0.200);
}

TEST(CoilTableA2, HexagonGeometryByHand) {
  // A regular hexagon inscribed in radius R has side R: perimeter 6 R, area (3 sqrt(3) / 2) R^2.
  const double R = 5.69 * kInch_m;
  EXPECT_NEAR(magadcs::hardware::perimeter_m(kHexagon), 6.0 * R, 1e-15);  // rounding of sin(pi/6)
  EXPECT_NEAR(magadcs::hardware::area_m2(kHexagon), 1.5 * std::sqrt(3.0) * R * R, 1e-15);
  EXPECT_NEAR(magadcs::hardware::inradius_m(kHexagon), R * std::sqrt(3.0) / 2.0, 1e-15);
}

TEST(CoilDesign, SatisfiesTheDefiningEquations) {
  // Eq. A.1-A.4 must hold for the whole-turn design (rounding-level, relative 1e-12), the moment
  // reached at the power limit must be at least the requirement, and eq. A.6's exact N must give
  // exactly the required moment: M = A_c sqrt(N P A_w / (p_c rho)).
  const auto w = thesis_wire(24);
  for (const CoilShape& s : {kHexagon, kRectangle, CoilShape::circle(0.05), CoilShape::polygon(8, 0.1)}) {
    const auto d = size_coil(0.5, 0.3, s, w);
    EXPECT_NEAR(d.current_A * d.current_A * d.resistance_ohm, 0.3, 1e-12 * 0.3);  // eq. A.2
    EXPECT_NEAR(d.resistance_ohm, d.turns * d.perimeter_m * w.resistivity_ohm_m / w.area_m2,
                1e-12 * d.resistance_ohm);                                               // eq. A.3, A.4
    EXPECT_NEAR(d.moment_Am2, d.current_A * d.turns * d.area_m2, 1e-12 * d.moment_Am2);  // eq. A.1
    EXPECT_NEAR(d.voltage_V, d.current_A * d.resistance_ohm, 1e-12 * d.voltage_V);
    EXPECT_GE(d.moment_Am2, 0.5);
    EXPECT_GT(d.turns_exact, d.turns - 1.0);
    EXPECT_LE(d.turns_exact, d.turns);
    const double M_exact =
        d.area_m2 * std::sqrt(d.turns_exact * 0.3 * w.area_m2 / (d.perimeter_m * w.resistivity_ohm_m));
    EXPECT_NEAR(M_exact, 0.5, 1e-12);
    EXPECT_NEAR(d.current_for_moment_A * d.turns * d.area_m2, 0.5, 1e-12);
    EXPECT_LE(d.power_for_moment_W, 0.3 * (1 + 1e-12));
  }
}

TEST(CoilDesign, CircleByHand) {
  // Circle radius r: A = pi r^2, p = 2 pi r, so eq. A.6 is N = 8 M^2 rho / (P pi^2 r^3 d^2).
  magadcs::hardware::Wire w{"test", 0, 1e-3, kPi * 0.25e-6, 7e-3, 2e-8};
  const double r = 0.1;
  const double M = 1.0;
  const double P = 0.5;
  const double N = 8.0 * M * M * 2e-8 / (P * kPi * kPi * r * r * r * 1e-6);  // 32.42...
  const auto d = size_coil(M, P, CoilShape::circle(r), w);
  EXPECT_NEAR(d.turns_exact, N, 1e-12 * N);
  EXPECT_EQ(d.turns, static_cast<int>(std::ceil(N)));
  EXPECT_NEAR(d.mass_kg, 7e-3 * d.turns * 2.0 * kPi * r, 1e-13 * d.mass_kg);  // rounding
}

TEST(CoilDesign, AnExactWholeNumberIsNotRoundedUp) {
  // A requirement that makes eq. A.6 exactly whole must not be bumped to the next turn.
  magadcs::hardware::Wire w{"test", 0, 1e-3, kPi * 0.25e-6, 7e-3, 2e-8};
  const double r = 0.1;
  // N = 8 M^2 rho / (P pi^2 r^3 d^2) = 40 for M below
  const double M = std::sqrt(40.0 * 0.5 * kPi * kPi * r * r * r * 1e-6 / (8.0 * 2e-8));
  EXPECT_EQ(size_coil(M, 0.5, CoilShape::circle(r), w).turns, 40);
}

TEST(CoilWire, AwgDiametersAgreeWithTableA1) {
  // Table A.1's diameters are the AWG table's, tabulated in mils rounded to 0.1 mil and converted
  // (gauge 30: the formula's 10.025 mil is tabulated as 10.0 mil = 0.254 mm): agreement to half of
  // 0.1 mil, 0.00127 mm. Gauge 36 is 0.127 mm by definition of the formula (rounding only).
  for (const auto& [g, d_mm] : {std::pair{18, 1.024}, {24, 0.511}, {30, 0.254}}) {
    EXPECT_NEAR(awg_wire(g).diameter_m * 1e3, d_mm, 0.00127) << "gauge " << g;
  }
  EXPECT_NEAR(awg_wire(36).diameter_m * 1e3, 0.127, 1e-15);
}

TEST(CoilWire, TableA1MassIsBareIacsCopper) {
  // Table A.1's masses per length, printed to 0.01 kg/km, are bare copper of density 8890 kg/m^3:
  // agreement to half of the last printed digit (0.005 kg/km).
  for (const auto& [g, m] : {std::pair{18, 7.32}, {24, 1.82}, {30, 0.45}, {36, 0.11}}) {
    EXPECT_NEAR(awg_wire(g).mass_per_length_kgpm * 1e3, m, 0.005) << "gauge " << g;
    EXPECT_DOUBLE_EQ(thesis_wire(g).mass_per_length_kgpm * 1e3, m);  // the transcription
  }
}

TEST(CoilWire, AwgResistanceAgreesWithTheCopperWireTables) {
  // NBS Handbook 100 (Copper Wire Tables) gives AWG 24 at 20 C as 25.67 ohm per 1000 ft
  // = 84.22 ohm/km, and AWG 18 as 6.385 ohm per 1000 ft = 20.95 ohm/km: agreement to the
  // printed 4 digits (relative 1e-3).
  const auto w24 = awg_wire(24, 293.15);
  EXPECT_NEAR(w24.resistivity_ohm_m / w24.area_m2 * 1e3, 25.67 / 0.3048, 1e-3 * 84.22);
  const auto w18 = awg_wire(18, 293.15);
  EXPECT_NEAR(w18.resistivity_ohm_m / w18.area_m2 * 1e3, 6.385 / 0.3048, 1e-3 * 20.95);
  // The linear law: at 75 C the resistance is (1 + 0.00393 * 55) = 1.21615 times that at 20 C.
  EXPECT_NEAR(awg_wire(24, 348.15).resistivity_ohm_m / w24.resistivity_ohm_m, 1.21615, 1e-12);
}

TEST(CoilWire, AwgSizingIsCloseToTheThesis) {
  // IACS copper is 1.4 % more resistive than the thesis's 1.70e-8 ohm m, so eq. A.6 asks for about
  // 1.6 % more turns (80.4 -> 81 on the hexagon, 134.2 -> 135 on the rectangle); with the extra
  // whole turn the masses land within 1 % (relative) of the printed figures.
  const auto w = awg_wire(24);
  const auto hex = size_coil(0.9, 0.25, kHexagon, w);
  const auto rect = size_coil(0.9, 0.25, kRectangle, w);
  EXPECT_NEAR(hex.mass_kg, 0.128, 0.01 * 0.128);
  EXPECT_NEAR(rect.mass_kg, 0.200, 0.01 * 0.200);
  EXPECT_EQ(hex.turns, 81);
  EXPECT_EQ(rect.turns, 135);
}

TEST(CoilWinding, MeanPerimeterAndDepth) {
  // 80 turns in a square bundle: 9 x 9 positions of 0.511 mm, 4.599 mm deep; the hexagon's
  // outline offset outward by t has perimeter 6 R + 12 t tan(30 deg) = 6 R + 4 sqrt(3) t.
  const auto d = size_coil(0.9, 0.25, kHexagon, thesis_wire(24));
  EXPECT_NEAR(d.winding_depth_m, 9 * 0.511e-3, 1e-15);
  const double t = 0.5 * 9 * 0.511e-3;
  EXPECT_NEAR(d.mean_perimeter_m, 6 * 5.69 * kInch_m + 4 * std::sqrt(3.0) * t, 1e-14);
  EXPECT_GT(d.mass_mean_perimeter_kg, d.mass_kg);
  // Rectangle: offset perimeter 2 (w + h) + 8 t.
  const auto r = size_coil(0.9, 0.25, kRectangle, thesis_wire(24));
  EXPECT_NEAR(r.winding_depth_m, 12 * 0.511e-3, 1e-15);  // ceil(sqrt(133)) = 12
  EXPECT_NEAR(r.mean_perimeter_m, 32 * kInch_m + 8 * 6 * 0.511e-3, 1e-14);
}

TEST(CoilErrors, NonPositiveOrNonFiniteRequirement) {
  const auto w = thesis_wire(24);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  magadcs::test::expect_error([&] { (void)size_coil(0.0, 0.25, kHexagon, w); }, "moment_Am2");
  magadcs::test::expect_error([&] { (void)size_coil(-1.0, 0.25, kHexagon, w); }, "moment_Am2");
  magadcs::test::expect_error([&] { (void)size_coil(nan, 0.25, kHexagon, w); }, "moment_Am2");
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 0.0, kHexagon, w); }, "power_W");
  magadcs::test::expect_error([&] { (void)size_coil(0.9, -0.25, kHexagon, w); }, "power_W");
  magadcs::test::expect_error([&] { (void)size_coil(0.9, inf, kHexagon, w); }, "power_W");
  // finite but beyond what a coil's figures hold: an error, not inf in the result (magadcs coil
  // --power-W 1e308 printed inf with exit 0)
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 1e308, kHexagon, w); },
                              "power_W = 1e+308 gives current inf A");
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 0.25, CoilShape::circle(1e300), w); },
                              "area inf m^2 or perimeter 6.283185307e+300 m is beyond the range of doubles");
}

TEST(CoilErrors, UnknownGaugeAndTemperature) {
  magadcs::test::expect_error([] { (void)thesis_wire(22); }, "gauge 22 is not in thesis Table A.1");
  magadcs::test::expect_error([] { (void)awg_wire(57); }, "AWG gauge 57");
  magadcs::test::expect_error([] { (void)awg_wire(-4); }, "AWG gauge -4");
  magadcs::test::expect_error([] { (void)awg_wire(24, 100.0); }, "temperature_K");
  magadcs::test::expect_error([] { (void)awg_wire(24, std::numeric_limits<double>::quiet_NaN()); },
                              "temperature_K");
}

TEST(CoilErrors, BadShapes) {
  const auto w = thesis_wire(24);
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 0.25, CoilShape::polygon(2, 0.1), w); }, "sides");
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 0.25, CoilShape::polygon(6, 0.0), w); }, "radius_m");
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 0.25, CoilShape::rectangle(-0.1, 0.2), w); },
                              "width_m");
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 0.25, CoilShape::rectangle(0.1, 0.0), w); },
                              "height_m");
  magadcs::test::expect_error(
      [&] { (void)size_coil(0.9, 0.25, CoilShape::circle(std::numeric_limits<double>::infinity()), w); },
      "radius_m");
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 0.25, CoilShape::circle(std::nan("")), w); },
                              "radius_m");
}

TEST(CoilErrors, CoilTooSmallForTheWire) {
  const auto w18 = thesis_wire(18);  // 1.024 mm
  // A circle of radius 1 mm: narrower than the wire can turn in.
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 0.25, CoilShape::circle(1e-3), w18); },
                              "too small for the wire");
  // A 2 mm circle of 36-gauge wire for 0.9 A m^2: eq. A.6 asks for about 3.5e8 turns.
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 0.25, CoilShape::circle(2e-3), thesis_wire(36)); },
                              "more than 1e7");
  // HokieSat's hexagon with a 3 mm winding space: 80 turns need 4.6 mm.
  CoilOptions opt;
  opt.max_winding_depth_m = 3e-3;
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 0.25, kHexagon, thesis_wire(24), opt); },
                              "the turns do not fit");
  opt.max_winding_depth_m = 5e-3;
  EXPECT_EQ(size_coil(0.9, 0.25, kHexagon, thesis_wire(24), opt).turns, 80);
  opt.max_winding_depth_m = -1.0;
  magadcs::test::expect_error([&] { (void)size_coil(0.9, 0.25, kHexagon, thesis_wire(24), opt); },
                              "max_winding_depth_m");
}

}  // namespace
