#include <gtest/gtest.h>

#include <cmath>

#include "magadcs/error.hpp"
#include "magadcs/time/epoch.hpp"
#include "support.hpp"

namespace magadcs {
namespace {

constexpr double kRad2Deg = 180.0 / M_PI;

// Thesis sec. 3.1.2 quotes the USNO Multiyear Interactive Computer Almanac: GMST at 0h UT1 of
// 2000-01-01 = 6h39m52.2707s (99.96779 deg) and of 2001-01-01 = 6h42m51.5354s (100.71473 deg).
// MICA tabulates the IAU 1982 expression, so eraGmst82 must give the printed seconds to their
// last digit: half a unit of 1e-4 s is 2.1e-7 deg. (UT1 = UTC here: dut1 = 0.)
TEST(Sidereal, ThesisValuesIau1982ToThePrintedSeconds) {
  const double tol_deg = 0.00005 / 3600.0 * 15.0;
  const double want2000 = (6.0 + 39.0 / 60.0 + 52.2707 / 3600.0) * 15.0;
  const double want2001 = (6.0 + 42.0 / 60.0 + 51.5354 / 3600.0) * 15.0;
  EXPECT_NEAR(Epoch::from_utc(2000, 1, 1).gmst82_rad() * kRad2Deg, want2000, tol_deg);
  EXPECT_NEAR(Epoch::from_utc(2001, 1, 1).gmst82_rad() * kRad2Deg, want2001, tol_deg);
  // and the degrees as printed, to half a unit of their fifth decimal
  EXPECT_NEAR(Epoch::from_utc(2000, 1, 1).gmst82_rad() * kRad2Deg, 99.96779, 0.000005);
  EXPECT_NEAR(Epoch::from_utc(2001, 1, 1).gmst82_rad() * kRad2Deg, 100.71473, 0.000005);
}

// The IAU 2006 model (the default) differs from the 1982 one by a few microdegrees near 2000:
// to 1e-5 deg of the thesis's printed degrees.
TEST(Sidereal, ThesisValuesIau2006) {
  EXPECT_NEAR(Epoch::from_utc(2000, 1, 1).gmst_rad() * kRad2Deg, 99.96779, 1e-5);
  EXPECT_NEAR(Epoch::from_utc(2001, 1, 1).gmst_rad() * kRad2Deg, 100.71473, 1e-5);
}

// DUT1 moves UT1 and so GMST by 15.04107 arcsec per second of time.
TEST(Sidereal, Dut1ShiftsAtTheSiderealRate) {
  const Epoch e = Epoch::from_utc(2010, 6, 1, 12);
  const double d = (e.gmst_rad(0.5) - e.gmst_rad(0.0)) * kRad2Deg * 3600.0;
  EXPECT_NEAR(d, 0.5 * 15.04107, 1e-4);
}

// Meeus, Astronomical Algorithms (2nd ed.), example 7.a: 1957 October 4.81 = JD 2436116.31;
// and J2000 epoch 2000-01-01 12h = JD 2451545.0. Tolerance 1e-9 day (86 us): representation only.
TEST(JulianDate, PublishedValues) {
  EXPECT_NEAR(Epoch::from_utc(1957, 10, 4, 19, 26, 24.0).julian_date_utc(), 2436116.31, 1e-9);
  EXPECT_NEAR(Epoch::from_utc(2000, 1, 1, 12).julian_date_utc(), 2451545.0, 1e-9);
  EXPECT_NEAR(Epoch::from_utc(2000, 1, 1, 12).modified_julian_date_utc(), 51544.5, 1e-9);
  // TT - UTC = 32.184 s + 32 leap seconds in 2000 (IERS Bulletin C).
  EXPECT_NEAR((Epoch::from_utc(2000, 1, 1, 12).julian_date_tt() - 2451545.0) * 86400.0, 64.184, 1e-4);
}

// Decimal year: fraction of the calendar year elapsed, 365 or 366 days.
TEST(DecimalYear, LeapYearsCounted) {
  EXPECT_DOUBLE_EQ(Epoch::from_utc(2001, 1, 1).decimal_year(), 2001.0);
  EXPECT_NEAR(Epoch::from_utc(2000, 7, 2).decimal_year(), 2000.0 + 183.0 / 366.0, 1e-12);
  EXPECT_NEAR(Epoch::from_utc(1999, 7, 2, 12).decimal_year(), 1999.0 + 182.5 / 365.0, 1e-12);
  EXPECT_NEAR(Epoch::from_utc(1900, 12, 31, 12).decimal_year(), 1900.0 + 364.5 / 365.0,
              1e-12);  // 1900 not leap
  EXPECT_NEAR(Epoch::from_utc(2000, 12, 31, 12).decimal_year(), 2000.0 + 365.5 / 366.0, 1e-12);  // 2000 leap
  EXPECT_EQ(days_in_year(1900), 365);
  EXPECT_EQ(days_in_year(2000), 366);
  EXPECT_EQ(days_in_year(2024), 366);
  EXPECT_EQ(days_in_year(2025), 365);
}

TEST(DecimalYear, RoundTrip) {
  for (double y : {1900.0, 1999.5709, 2000.999, 2024.8695, 2029.5}) {
    EXPECT_NEAR(Epoch::from_decimal_year(y).decimal_year(), y, 1e-11) << y;
  }
}

TEST(Epoch, ParseIso) {
  const Epoch a = Epoch::parse("1999-07-27T02:51:34.6");
  EXPECT_EQ(a.iso(), "1999-07-27T02:51:34.600Z");
  EXPECT_EQ(Epoch::parse("2025-03-01").iso(), "2025-03-01T00:00:00.000Z");
  EXPECT_EQ(Epoch::parse("2025-03-01 12:30Z").iso(), "2025-03-01T12:30:00.000Z");
  EXPECT_NEAR(Epoch::parse("2025-01-01T00:00:00").plus_seconds(86400.0 * 365).decimal_year(), 2026.0, 1e-12);
}

TEST(Epoch, BadInputIsAnError) {
  test::expect_error([&] { Epoch::parse("2025-13-01"); }, {"2025-13-01", "bad month"});
  test::expect_error([&] { Epoch::parse("2025-02-30"); }, {"2025-02-30", "bad day"});
  test::expect_error([&] { Epoch::parse("2025-02-01T25:00"); }, {"2025-02-01 25:00", "bad hour"});
  test::expect_error([&] { Epoch::parse("yesterday"); }, {"'yesterday'", "expected YYYY-MM-DD"});
  test::expect_error([&] { Epoch::parse("2025-02-01T10:00:00junk"); },
                     {"'2025-02-01T10:00:00junk'", "expected YYYY-MM-DD"});
  test::expect_error([&] { Epoch::from_decimal_year(std::nan("")); },
                     {"invalid decimal year nan", "must be finite"});
  test::expect_error([&] { Epoch::from_decimal_year(INFINITY); },
                     {"invalid decimal year inf", "must be finite"});
  test::expect_error([&] { Epoch::from_utc(2025, 1, 1, 0, 0, NAN); }, "seconds is not finite");
  test::expect_error([&] { Epoch::parse("2025-13-01"); }, {"2025-13-01", "month"});
}

// Times that do not exist are refused, not rolled over into the next minute or day; a real
// leap second (23:59:60.x at the end of 2016) is a time; seconds are ss[.sss], not a number in
// any form strtod reads.
TEST(Epoch, ImpossibleTimesAreRefused) {
  const auto refused = [](const char* iso, const std::string& want) {
    test::expect_error([&] { (void)Epoch::parse(iso); }, want);
  };
  refused("1999-07-27T12:00:99.5", "12:00:99.500000: bad seconds (0 to below 60");
  refused("1999-07-27T12:00:60", "bad seconds");  // not a leap-second day
  refused("1999-07-27T23:59:86400", "expected YYYY-MM-DD");
  refused("1999-07-27T00:00:1e3", "expected YYYY-MM-DD");
  refused("1999-07-27T00:00:1e1", "expected YYYY-MM-DD");
  refused("1999-07-27T00:00:0x10", "expected YYYY-MM-DD");
  refused("1999-07-27T00:00:5", "expected YYYY-MM-DD");
  refused("1999-07-27T00:00:05.", "expected YYYY-MM-DD");
  refused("1999-07-27T00:00:-1", "expected YYYY-MM-DD");
  refused("1999-07-27T00:60", "bad minute");
  refused("1999-07-27T24:00", "bad hour");
  EXPECT_EQ(Epoch::parse("2016-12-31T23:59:60.5").iso(), "2016-12-31T23:59:60.500Z");
  EXPECT_EQ(Epoch::parse("1999-07-27T00:00:59.999").iso(), "1999-07-27T00:00:59.999Z");
  test::expect_error([&] { (void)Epoch::from_utc(2025, 1, 1, 0, 0, 1e300); }, "00:00:1e+300: bad seconds");
  test::expect_error([&] { (void)Epoch::from_decimal_year(1e300); },
                     "invalid decimal year 1e+300: must be finite");
}

}  // namespace
}  // namespace magadcs
