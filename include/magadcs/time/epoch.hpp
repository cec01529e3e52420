// Time: UTC calendar epochs, Julian dates, decimal years and Greenwich sidereal time.
//
// An Epoch is an instant in UTC held as a two-part Julian date (ERFA's "quasi-JD" for UTC,
// so that a leap-second day is handled as ERFA handles it). Calendar conversion, the UTC ->
// TAI -> TT chain and sidereal time are ERFA's (Debian liberfa-dev, the C port of IAU SOFA).
//
// Decimal year, the time argument of the geomagnetic field models (IGRF, WMM):
//   year + (time since 1 January 0h UTC of that year) / (length of that year),
// the length being 365 or 366 days by the Gregorian leap-year rule, as in the WMM and IGRF
// software. So 2000-07-02 00:00 (day 183 of a 366-day year) is 2000 + 183/366.
#pragma once

#include <string>
#include <string_view>

namespace magadcs {

class Epoch {
 public:
  // 2000-01-01 12:00:00 UTC (not J2000.0, which is 12:00 TT).
  Epoch();

  // Gregorian calendar date and time of day in UTC. seconds may reach 60.x on a leap-second
  // day. Throws Error naming the offending field when the date does not exist.
  static Epoch from_utc(int year, int month, int day, int hour = 0, int minute = 0, double seconds = 0.0);
  // ISO 8601 UTC: "2025-03-01", "2025-03-01T12:30:00", "2025-03-01 12:30:00.5", optional "Z".
  static Epoch parse(std::string_view iso);
  // A decimal year as defined above; throws Error for non-finite values or years outside
  // -4000..10000.
  static Epoch from_decimal_year(double year);
  // A UTC Julian date, optionally in two parts (jd1 + jd2) for precision.
  static Epoch from_julian_date_utc(double jd1, double jd2 = 0.0);

  // The same calendar time `seconds` of SI time later (leap seconds not counted: it is the
  // UTC Julian date that advances by seconds / 86400).
  [[nodiscard]] Epoch plus_seconds(double seconds) const;

  [[nodiscard]] double julian_date_utc() const { return jd1_ + jd2_; }
  [[nodiscard]] double jd1() const { return jd1_; }
  [[nodiscard]] double jd2() const { return jd2_; }
  [[nodiscard]] double modified_julian_date_utc() const;
  // Julian date in Terrestrial Time (UTC -> TAI through ERFA's leap-second table -> TT).
  [[nodiscard]] double julian_date_tt() const;
  [[nodiscard]] double decimal_year() const;
  // "YYYY-MM-DDThh:mm:ss.sssZ"
  [[nodiscard]] std::string iso() const;

  // Greenwich mean sidereal time [rad, 0..2pi), IAU 2006 model (ERFA eraGmst06), with
  // UT1 = UTC + dut1_s (|DUT1| < 0.9 s; pass it for sub-arcsecond work).
  [[nodiscard]] double gmst_rad(double dut1_s = 0.0) const;
  // Greenwich mean sidereal time [rad], IAU 1982 model (ERFA eraGmst82), as tabulated by the
  // USNO almanac that the thesis cites (sec. 3.1.2).
  [[nodiscard]] double gmst82_rad(double dut1_s = 0.0) const;

  friend bool operator==(const Epoch& a, const Epoch& b) = default;

 private:
  Epoch(double jd1, double jd2) : jd1_(jd1), jd2_(jd2) {}
  double jd1_;
  double jd2_;
};

// Days in a Gregorian year (365 or 366).
int days_in_year(int year);

}  // namespace magadcs
