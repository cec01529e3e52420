// TLE and OMM parsing: a published element set field by field, the format's rules (alpha-5,
// the two-digit year, trailing blanks), every rejected input with its message, 2- and 3-line
// texts and files, and OMM (CSV and JSON) against the same object's TLE.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "magadcs/error.hpp"
#include "magadcs/orbit/sgp4.hpp"
#include "magadcs/orbit/tle.hpp"
#include "support.hpp"

namespace magadcs::orbit {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kRevPerDay = 2.0 * M_PI / 86400.0;  // rev/day -> rad/s

// Asserts that `stmt` throws magadcs::Error with exactly the message `msg`.
#define EXPECT_ERROR_MESSAGE(stmt, msg) \
  EXPECT_EQ(test::expect_error([&] { stmt; }, std::string_view(msg)), (msg))

// Vanguard 1 as in Vallado et al., "Revisiting Spacetrack Report #3", AIAA 2006-6753 (the first
// element set of its verification file SGP4-VER.TLE).
const std::string kL1 = "1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753";
const std::string kL2 = "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667";

// Vanguard 1 from CelesTrak (celestrak.org/NORAD/elements/gp.php?CATNR=5, FORMAT=TLE and
// FORMAT=CSV, 2020-10-13), the example python3-sgp4's tests use for OMM.
const std::string kVanguardName = "VANGUARD 1";
const std::string kVanguardL1 = "1 00005U 58002B   20287.20333880 -.00000016  00000-0 -22483-4 0  9998";
const std::string kVanguardL2 = "2 00005  34.2443 225.5254 1845686 162.2516 205.2356 10.84869164218149";
const std::string kOmmHeader =
    "OBJECT_NAME,OBJECT_ID,EPOCH,MEAN_MOTION,ECCENTRICITY,INCLINATION,RA_OF_ASC_NODE,ARG_OF_PERICENTER,"
    "MEAN_ANOMALY,EPHEMERIS_TYPE,CLASSIFICATION_TYPE,NORAD_CAT_ID,ELEMENT_SET_NO,REV_AT_EPOCH,BSTAR,"
    "MEAN_MOTION_DOT,MEAN_MOTION_DDOT";
const std::string kVanguardCsvRow =
    "VANGUARD 1,1958-002B,2020-10-13T04:52:48.472320,10.84869164,.1845686,34.2443,225.5254,162.2516,205.2356,"
    "0,U,5,999,21814,-.22483E-4,-1.6E-7,0";
// the same record as CelesTrak's FORMAT=JSON writes it (numbers as JSON numbers)
const std::string kVanguardJson = R"([{"OBJECT_NAME":"VANGUARD 1","OBJECT_ID":"1958-002B",
  "EPOCH":"2020-10-13T04:52:48.472320","MEAN_MOTION":10.84869164,"ECCENTRICITY":0.1845686,
  "INCLINATION":34.2443,"RA_OF_ASC_NODE":225.5254,"ARG_OF_PERICENTER":162.2516,"MEAN_ANOMALY":205.2356,
  "EPHEMERIS_TYPE":0,"CLASSIFICATION_TYPE":"U","NORAD_CAT_ID":5,"ELEMENT_SET_NO":999,"REV_AT_EPOCH":21814,
  "BSTAR":-2.2483e-5,"MEAN_MOTION_DOT":-1.6e-7,"MEAN_MOTION_DDOT":0}])";

// `line` with columns c0.. replaced by `text` and the checksum recomputed.
std::string edit(std::string line, int c0, const std::string& text) {
  line.replace(static_cast<std::size_t>(c0 - 1), text.size(), text);
  line[68] = static_cast<char>('0' + tle_checksum(line));
  return line;
}

TEST(TleParse, VanguardFieldByField) {
  const Tle t = parse_tle(kL1, kL2);
  EXPECT_EQ(t.catalog_number, 5);
  EXPECT_EQ(t.classification, 'U');
  EXPECT_EQ(t.international_designator, "58002B");
  EXPECT_EQ(t.epoch_year, 2000);
  EXPECT_EQ(t.epoch_day, 179.78495062);
  // day 179.78495062 of 2000 = 27 June 18:50:19.733568 UTC
  EXPECT_EQ(t.epoch.iso(), "2000-06-27T18:50:19.734Z");
  EXPECT_NEAR((t.epoch.julian_date_utc() - 2451722.5) * 86400.0, 18.0 * 3600 + 50 * 60 + 19.733568, 1e-4);
  EXPECT_DOUBLE_EQ(t.ndot_over_2_radps2, 0.00000023 * kRevPerDay / 86400.0);
  EXPECT_EQ(t.nddot_over_6_radps3, 0.0);
  EXPECT_DOUBLE_EQ(t.bstar_per_er, 0.28098e-4);
  EXPECT_EQ(t.ephemeris_type, 0);
  EXPECT_EQ(t.element_set_number, 475);
  EXPECT_DOUBLE_EQ(t.inclination_rad, 34.2682 * kDeg);
  EXPECT_DOUBLE_EQ(t.raan_rad, 348.7242 * kDeg);
  EXPECT_EQ(t.eccentricity, 0.1859667);
  EXPECT_DOUBLE_EQ(t.arg_perigee_rad, 331.7664 * kDeg);
  EXPECT_DOUBLE_EQ(t.mean_anomaly_rad, 19.3264 * kDeg);
  EXPECT_DOUBLE_EQ(t.mean_motion_radps, 10.82419157 * kRevPerDay);
  EXPECT_EQ(t.revolution_number, 41366);
  EXPECT_TRUE(t.name.empty());
  EXPECT_EQ(tle_checksum(kL1), 3);
  EXPECT_EQ(tle_checksum(kL2), 7);
}

TEST(TleParse, ImpliedExponentFields) {
  // nddot/6 " 12345-3" = 0.12345e-3 rev/day^3, B* "-13525-3" = -0.13525e-3, " 00000+0" = 0
  const std::string l1 = edit(kL1, 45, " 12345-3 -13525-3");
  const Tle t = parse_tle(l1, kL2);
  EXPECT_DOUBLE_EQ(t.nddot_over_6_radps3, 0.12345e-3 * kRevPerDay / (86400.0 * 86400.0));
  EXPECT_DOUBLE_EQ(t.bstar_per_er, -0.13525e-3);
  EXPECT_EQ(parse_tle(edit(kL1, 54, " 00000+0"), kL2).bstar_per_er, 0.0);
  EXPECT_DOUBLE_EQ(parse_tle(edit(kL1, 54, " 13519-0"), kL2).bstar_per_er, 0.13519);
  EXPECT_DOUBLE_EQ(parse_tle(edit(kL1, 54, "+50000+1"), kL2).bstar_per_er, 5.0);
}

TEST(TleParse, EpochYearRule) {
  // Spacetrack Report #3: two digits, 57-99 -> 19xx, 00-56 -> 20xx
  EXPECT_EQ(parse_tle(edit(kL1, 19, "57"), kL2).epoch_year, 1957);
  EXPECT_EQ(parse_tle(edit(kL1, 19, "99"), kL2).epoch_year, 1999);
  EXPECT_EQ(parse_tle(edit(kL1, 19, "00"), kL2).epoch_year, 2000);
  EXPECT_EQ(parse_tle(edit(kL1, 19, "56"), kL2).epoch_year, 2056);
  const Tle t = parse_tle(edit(kL1, 19, "80001.50000000"), kL2);
  EXPECT_EQ(t.epoch.iso(), "1980-01-01T12:00:00.000Z");
  // the last instant of a leap year and of a common year
  EXPECT_EQ(parse_tle(edit(kL1, 19, "08366.99999999"), kL2).epoch_year, 2008);
  EXPECT_EQ(parse_tle(edit(kL1, 19, "07365.99999999"), kL2).epoch.iso().substr(0, 10), "2007-12-31");
}

TEST(TleParse, Alpha5CatalogNumbers) {
  // A = 10, H = 17, J = 18 (I is skipped), P = 23 (O is skipped), Z = 33
  struct Case {
    const char* field;
    int number;
  };
  for (const Case& c : {Case{"A0001", 100001}, Case{"H9999", 179999}, Case{"J0000", 180000},
                        Case{"P1234", 231234}, Case{"Z9999", 339999}}) {
    const Tle t = parse_tle(edit(kL1, 3, c.field), edit(kL2, 3, c.field));
    EXPECT_EQ(t.catalog_number, c.number) << c.field;
  }
  EXPECT_ERROR_MESSAGE(
      parse_tle(edit(kL1, 3, "I0001"), edit(kL2, 3, "I0001")),
      "TLE:1: catalog number (columns 3-7): alpha-5 does not use the letters I and O: \"I0001\"");
  TleParseOptions no_alpha5;
  no_alpha5.alpha5 = false;
  EXPECT_ERROR_MESSAGE(parse_tle(edit(kL1, 3, "A0001"), edit(kL2, 3, "A0001"), "TLE", 1, no_alpha5),
                       "TLE:1: catalog number (columns 3-7): not a number (alpha-5 catalog numbers are "
                       "disabled): \"A0001\"");
}

TEST(TleParse, TrailingWhitespaceAndCarriageReturn) {
  const Tle t = parse_tle(kL1 + "   \r", kL2 + "\t\r\n");
  EXPECT_EQ(t.catalog_number, 5);
  EXPECT_EQ(t.revolution_number, 41366);
}

TEST(TleParse, BlankOptionalFields) {
  // Spacetrack Report #3's own SDP4 example has no international designator, ephemeris type
  // or element set number; the checksum still covers the line.
  const std::string l1 = edit(kL1, 10, "        ");
  const Tle t = parse_tle(edit(edit(l1, 63, " "), 65, "    "), kL2);
  EXPECT_TRUE(t.international_designator.empty());
  EXPECT_EQ(t.ephemeris_type, 0);
  EXPECT_EQ(t.element_set_number, 0);
}

TEST(TleParse, ChecksumWrong) {
  std::string l1 = kL1;
  l1[68] = '4';
  EXPECT_ERROR_MESSAGE(
      parse_tle(l1, kL2, "vanguard.tle", 7),
      "vanguard.tle:7: checksum (column 69): the line gives 4, columns 1-68 sum to 3 (digits, "
      "'-' counts 1, modulo 10)");
  std::string l2 = kL2;
  l2[68] = '0';
  EXPECT_ERROR_MESSAGE(
      parse_tle(kL1, l2, "vanguard.tle", 7),
      "vanguard.tle:8: checksum (column 69): the line gives 0, columns 1-68 sum to 7 (digits, "
      "'-' counts 1, modulo 10)");
  // a minus sign counts 1: the same line with ndot negative sums to 4
  std::string neg = kL1;
  neg[33] = '-';
  EXPECT_EQ(tle_checksum(neg), 4);
  TleParseOptions off;
  off.verify_checksum = false;
  EXPECT_EQ(parse_tle(l1, kL2, "TLE", 1, off).catalog_number, 5);
}

TEST(TleParse, LineTooShortOrTooLong) {
  EXPECT_ERROR_MESSAGE(
      parse_tle(kL1.substr(0, 68), kL2),
      "TLE:1: line length (columns 1-69): 68 characters, a TLE line has 69: \"" + kL1.substr(0, 68) + "\"");
  EXPECT_ERROR_MESSAGE(
      parse_tle(kL1, kL2 + "     0.00      4320.0", "v.tle", 1),
      "v.tle:2: line length (columns 1-69): 90 characters, a TLE line has 69 (text after column "
      "69: \"     0.00      4320.0\"): \"" +
          kL2 + "     0.00      4320.0\"");
  EXPECT_ERROR_MESSAGE(parse_tle("", kL2),
                       "TLE:1: line length (columns 1-69): 0 characters, a TLE line has 69: \"\"");
}

TEST(TleParse, WrongLineNumber) {
  EXPECT_ERROR_MESSAGE(parse_tle(kL2, kL1, "iss.tle", 3),
                       "iss.tle:3: line number (column 1): expected '1', found '2'");
  EXPECT_ERROR_MESSAGE(parse_tle(kL1, kL1, "iss.tle", 3),
                       "iss.tle:4: line number (column 1): expected '2', found '1'");
}

TEST(TleParse, CatalogNumbersDiffer) {
  EXPECT_ERROR_MESSAGE(parse_tle(kL1, edit(kL2, 3, "00006")),
                       "TLE:2: catalog number (columns 3-7): \"00006\" differs from line 1's \"00005\"");
}

TEST(TleParse, NonNumericFields) {
  EXPECT_ERROR_MESSAGE(parse_tle(kL1, edit(kL2, 53, "15.5x      "), "iss.tle", 1),
                       "iss.tle:2: mean motion (columns 53-63): not a number: \"15.5x      \"");
  EXPECT_ERROR_MESSAGE(parse_tle(kL1, edit(kL2, 9, " 34.26x2")),
                       "TLE:2: inclination (columns 9-16): not a number: \" 34.26x2\"");
  EXPECT_ERROR_MESSAGE(
      parse_tle(kL1, edit(kL2, 18, "348.72.2")),
      "TLE:2: right ascension of the ascending node (columns 18-25): not a number: \"348.72.2\"");
  EXPECT_ERROR_MESSAGE(
      parse_tle(edit(kL1, 34, " .0000O023"), kL2),
      "TLE:1: first derivative of mean motion / 2 (columns 34-43): not a number: \" .0000O023\"");
  EXPECT_ERROR_MESSAGE(
      parse_tle(edit(kL1, 54, " 2809X-4"), kL2),
      "TLE:1: B* drag term (columns 54-61): not an implied-decimal number like \" 12345-3\" (= "
      "0.12345e-3): \" 2809X-4\"");
  EXPECT_ERROR_MESSAGE(
      parse_tle(edit(kL1, 45, " 0000-0 "), kL2),
      "TLE:1: second derivative of mean motion / 6 (columns 45-52): not an implied-decimal number "
      "like \" 12345-3\" (= 0.12345e-3): \" 0000-0 \"");
  EXPECT_ERROR_MESSAGE(parse_tle(kL1, edit(kL2, 64, "4136x")),
                       "TLE:2: revolution number (columns 64-68): not a whole number: \"4136x\"");
  EXPECT_ERROR_MESSAGE(parse_tle(edit(kL1, 3, "0000x"), kL2),
                       "TLE:1: catalog number (columns 3-7): not a number: \"0000x\"");
}

TEST(TleParse, EccentricityFieldBad) {
  EXPECT_ERROR_MESSAGE(
      parse_tle(kL1, edit(kL2, 27, ".185966")),
      "TLE:2: eccentricity (columns 27-33): expected 7 digits (the leading \"0.\" is implied): "
      "\".185966\"");
  EXPECT_ERROR_MESSAGE(
      parse_tle(kL1, edit(kL2, 27, "18596 7")),
      "TLE:2: eccentricity (columns 27-33): expected 7 digits (the leading \"0.\" is implied): "
      "\"18596 7\"");
  EXPECT_ERROR_MESSAGE(
      parse_tle(kL1, edit(kL2, 27, "-185966")),
      "TLE:2: eccentricity (columns 27-33): expected 7 digits (the leading \"0.\" is implied): "
      "\"-185966\"");
}

TEST(TleParse, EpochDayOutOfRange) {
  EXPECT_ERROR_MESSAGE(
      parse_tle(edit(kL1, 19, "00367.00000000"), kL2),
      "TLE:1: epoch day (columns 21-32): day of year outside 1 <= day < 367 (2000 has 366 days): "
      "\"367.00000000\"");
  EXPECT_ERROR_MESSAGE(
      parse_tle(edit(kL1, 19, "00000.00000000"), kL2),
      "TLE:1: epoch day (columns 21-32): day of year outside 1 <= day < 367 (2000 has 366 days): "
      "\"000.00000000\"");
  EXPECT_ERROR_MESSAGE(
      parse_tle(edit(kL1, 19, "01366.50000000"), kL2),
      "TLE:1: epoch day (columns 21-32): day of year outside 1 <= day < 366 (2001 has 365 days): "
      "\"366.50000000\"");
  EXPECT_ERROR_MESSAGE(parse_tle(edit(kL1, 19, "0O"), kL2),
                       "TLE:1: epoch year (columns 19-20): not a two-digit year: \"0O\"");
}

TEST(TleParse, RangesAndSeparators) {
  EXPECT_ERROR_MESSAGE(parse_tle(kL1, edit(kL2, 9, "180.0001")),
                       "TLE:2: inclination (columns 9-16): outside 0 .. 180 deg: \"180.0001\"");
  EXPECT_ERROR_MESSAGE(parse_tle(kL1, edit(kL2, 44, "360.0001")),
                       "TLE:2: mean anomaly (columns 44-51): outside 0 .. 360 deg: \"360.0001\"");
  EXPECT_ERROR_MESSAGE(parse_tle(kL1, edit(kL2, 53, " 0.00000000")),
                       "TLE:2: mean motion (columns 53-63): not positive: \" 0.00000000\"");
  EXPECT_ERROR_MESSAGE(parse_tle(edit(kL1, 9, "X"), kL2),
                       "TLE:1: separator (column 9): expected a blank, found 'X'");
  EXPECT_ERROR_MESSAGE(parse_tle(edit(kL1, 8, "X"), kL2),
                       "TLE:1: classification (column 8): expected U, C or S: \"X\"");
  EXPECT_ERROR_MESSAGE(
      parse_tle(edit(kL1, 10, "58002b  "), kL2),
      "TLE:1: international designator (columns 10-17): expected launch year (2 digits), launch "
      "number (3 digits) and piece (1-3 letters): \"58002b  \"");
  EXPECT_ERROR_MESSAGE(parse_tle(edit(kL1, 63, "x"), kL2),
                       "TLE:1: ephemeris type (column 63): not a digit: \"x\"");
}

TEST(TleText, TwoAndThreeLineSets) {
  const std::string text = "0 VANGUARD 1\r\n" + kVanguardL1 + "\r\n" + kVanguardL2 + "\r\n\r\n" + kL1 + "\n" +
                           kL2 + "\nISS (ZARYA)             \n" + edit(kL1, 3, "25544") + "\n" +
                           edit(kL2, 3, "25544") + "\n";
  const auto sets = parse_tle_text(text, "mixed.txt");
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[0].name, "VANGUARD 1");
  EXPECT_EQ(sets[0].epoch_year, 2020);
  EXPECT_TRUE(sets[1].name.empty());
  EXPECT_EQ(sets[1].epoch_year, 2000);
  EXPECT_EQ(sets[2].name, "ISS (ZARYA)");
  EXPECT_EQ(sets[2].catalog_number, 25544);
}

TEST(TleText, StructureErrors) {
  EXPECT_ERROR_MESSAGE(parse_tle_text("NAME\n" + kL1 + "\n", "a.tle"),
                       "a.tle:2: TLE line 1 is not followed by its line 2");
  EXPECT_ERROR_MESSAGE(parse_tle_text(kL2 + "\n", "a.tle"), "a.tle:1: TLE line 2 without a line 1 before it");
  EXPECT_ERROR_MESSAGE(parse_tle_text("NAME A\nNAME B\n" + kL1 + "\n" + kL2, "a.tle"),
                       "a.tle:2: expected TLE line 1 after the name line 1 (\"NAME A\"), found \"NAME B\"");
  EXPECT_ERROR_MESSAGE(parse_tle_text(kL1 + "\n" + kL2 + "\nNAME\n", "a.tle"),
                       "a.tle:3: name line \"NAME\" is not followed by a TLE");
  // errors inside a set carry the line number in the text
  EXPECT_ERROR_MESSAGE(
      parse_tle_text("\nNAME\n" + kL1 + "\n" + edit(kL2, 53, "15.5x      ") + "\n", "iss.tle"),
      "iss.tle:4: mean motion (columns 53-63): not a number: \"15.5x      \"");
  EXPECT_TRUE(parse_tle_text("\n  \n", "empty").empty());
}

TEST(TleText, Files) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "magadcs_test_tle";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "vanguard.tle").string();
  {
    std::ofstream f(path);
    f << kVanguardName << "\n" << kVanguardL1 << "\n" << kVanguardL2 << "\n";
  }
  const auto sets = parse_tle_file(path);
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(sets[0].name, "VANGUARD 1");
  {
    std::ofstream f(path);
    f << kVanguardName << "\n" << kVanguardL1 << "\n" << edit(kVanguardL2, 27, "184568x") << "\n";
  }
  EXPECT_ERROR_MESSAGE(parse_tle_file(path), path +
                                                 ":3: eccentricity (columns 27-33): expected 7 digits (the "
                                                 "leading \"0.\" is implied): \"184568x\"");
  EXPECT_ERROR_MESSAGE(parse_tle_file((dir / "absent.tle").string()),
                       "cannot open TLE file '" + (dir / "absent.tle").string() + "'");
  std::filesystem::remove_all(dir);
}

// The OMM record and the TLE of the same element set carry the same decimal digits: every
// field must come out identical (the same decimal text gives the same double).
void expect_same_as_vanguard_tle(const Tle& o) {
  const Tle t = parse_tle(kVanguardL1, kVanguardL2);
  EXPECT_EQ(o.name, kVanguardName);
  EXPECT_EQ(o.catalog_number, t.catalog_number);
  EXPECT_EQ(o.classification, t.classification);
  EXPECT_EQ(o.international_designator, t.international_designator);
  EXPECT_EQ(o.epoch_year, t.epoch_year);
  // the OMM epoch has microseconds: 0.20333880 day = 04:52:48.472320 exactly
  EXPECT_NEAR(o.epoch_day, t.epoch_day, 1e-12);
  EXPECT_NEAR(((o.epoch.jd1() - t.epoch.jd1()) + (o.epoch.jd2() - t.epoch.jd2())) * 86400.0, 0.0, 1e-6);
  EXPECT_EQ(o.mean_motion_radps, t.mean_motion_radps);
  EXPECT_EQ(o.eccentricity, t.eccentricity);
  EXPECT_EQ(o.inclination_rad, t.inclination_rad);
  EXPECT_EQ(o.raan_rad, t.raan_rad);
  EXPECT_EQ(o.arg_perigee_rad, t.arg_perigee_rad);
  EXPECT_EQ(o.mean_anomaly_rad, t.mean_anomaly_rad);
  EXPECT_EQ(o.ephemeris_type, t.ephemeris_type);
  EXPECT_EQ(o.element_set_number, t.element_set_number);
  EXPECT_EQ(o.revolution_number, t.revolution_number);
  EXPECT_EQ(o.bstar_per_er, t.bstar_per_er);
  EXPECT_EQ(o.ndot_over_2_radps2, t.ndot_over_2_radps2);
  EXPECT_EQ(o.nddot_over_6_radps3, t.nddot_over_6_radps3);
  // and SGP4 from either gives the same state (1e-6 m: the epochs differ by rounding only)
  const Sgp4 a(o);
  const Sgp4 b(t);
  for (double tmin : {0.0, 100.0, -1440.0}) {
    EXPECT_LT((a.propagate(tmin).r_teme_m - b.propagate(tmin).r_teme_m).norm(), 1e-6);
  }
}

TEST(OmmCsv, VanguardMatchesItsTle) {
  const auto recs = parse_omm_csv_text(kOmmHeader + "\n" + kVanguardCsvRow + "\n", "gp.csv");
  ASSERT_EQ(recs.size(), 1u);
  expect_same_as_vanguard_tle(recs[0]);
}

TEST(OmmCsv, QuotedFieldsAndColumnOrder) {
  // columns in another order (OBJECT_NAME last), an extra column, CRLF, a quoted name with a
  // comma and a doubled quote
  const std::string header =
      "EXTRA," + kOmmHeader.substr(std::string("OBJECT_NAME,").size()) + ",OBJECT_NAME";
  const std::string row =
      "x," + kVanguardCsvRow.substr(kVanguardName.size() + 1) + ",\"VANGUARD, \"\"1\"\"\"";
  const auto recs = parse_omm_csv_text(header + "\r\n" + row + "\r\n", "gp.csv");
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs[0].name, "VANGUARD, \"1\"");
  EXPECT_EQ(recs[0].catalog_number, 5);
}

TEST(OmmCsv, BadRecords) {
  const std::string no_bstar = [] {
    std::string h = kOmmHeader;
    h.replace(h.find("BSTAR"), 5, "BSTAX");
    return h;
  }();
  EXPECT_ERROR_MESSAGE(parse_omm_csv_text(no_bstar + "\n" + kVanguardCsvRow + "\n", "gp.csv"),
                       "gp.csv:1: header: missing key BSTAR");
  std::string bad = kVanguardCsvRow;
  bad.replace(bad.find("10.84869164"), 11, "10.8486916x");
  EXPECT_ERROR_MESSAGE(parse_omm_csv_text(kOmmHeader + "\n" + kVanguardCsvRow + "\n" + bad + "\n", "gp.csv"),
                       "gp.csv:3: MEAN_MOTION: not a number: \"10.8486916x\"");
  std::string ecc = kVanguardCsvRow;
  ecc.replace(ecc.find(".1845686"), 8, "1.845686");
  EXPECT_ERROR_MESSAGE(parse_omm_csv_text(kOmmHeader + "\n" + ecc + "\n", "gp.csv"),
                       "gp.csv:2: ECCENTRICITY: 1.845686 is outside 0 <= e < 1");
  std::string empty = kVanguardCsvRow;
  empty.replace(empty.find(",-.22483E-4,"), 12, ",,");
  EXPECT_ERROR_MESSAGE(parse_omm_csv_text(kOmmHeader + "\n" + empty + "\n", "gp.csv"),
                       "gp.csv:2: BSTAR: empty");
  EXPECT_ERROR_MESSAGE(parse_omm_csv_text(kOmmHeader + "\n" + kVanguardCsvRow + ",1\n", "gp.csv"),
                       "gp.csv:2: the row has 18 fields, the header 17");
  std::string epoch = kVanguardCsvRow;
  epoch.replace(epoch.find("2020-10-13"), 10, "2020-13-13");
  EXPECT_ERROR_MESSAGE(parse_omm_csv_text(kOmmHeader + "\n" + epoch + "\n", "gp.csv"),
                       "gp.csv:2: EPOCH: invalid UTC date 2020-13-13 04:52:48.472320: bad month");
  EXPECT_ERROR_MESSAGE(parse_omm_csv_text("", "gp.csv"),
                       "gp.csv: no header row (an OMM CSV starts with the column names)");
}

TEST(OmmJson, VanguardMatchesItsTle) {
  const auto recs = parse_omm_json_text(kVanguardJson, "gp.json");
  ASSERT_EQ(recs.size(), 1u);
  expect_same_as_vanguard_tle(recs[0]);
  // Space-Track writes every value as a string
  std::string strings = kVanguardJson;
  strings.replace(strings.find("10.84869164"), 11, "\"10.84869164\"");
  strings.replace(strings.find("\"NORAD_CAT_ID\":5"), 16, "\"NORAD_CAT_ID\":\"5\"");
  expect_same_as_vanguard_tle(parse_omm_json_text(strings, "gp.json").at(0));
}

TEST(OmmJson, BadRecords) {
  const std::string two = "[" + kVanguardJson.substr(1, kVanguardJson.size() - 2) + "," +
                          kVanguardJson.substr(1, kVanguardJson.size() - 2) + "]";
  ASSERT_EQ(parse_omm_json_text(two, "gp.json").size(), 2u);
  std::string missing = two;
  const std::size_t second = missing.rfind("\"BSTAR\":-2.2483e-5,");
  missing.erase(second, std::string("\"BSTAR\":-2.2483e-5,").size());
  EXPECT_ERROR_MESSAGE(parse_omm_json_text(missing, "gp.json"), "gp.json: element 1: BSTAR: missing");
  std::string nonnum = kVanguardJson;
  nonnum.replace(nonnum.find("0.1845686"), 9, "\"abc\"");
  EXPECT_ERROR_MESSAGE(parse_omm_json_text(nonnum, "gp.json"),
                       "gp.json: element 0: ECCENTRICITY: not a number: \"abc\"");
  std::string neg = kVanguardJson;
  neg.replace(neg.find("10.84869164"), 11, "-1");
  EXPECT_ERROR_MESSAGE(parse_omm_json_text(neg, "gp.json"),
                       "gp.json: element 0: MEAN_MOTION: -1 rev/day is not positive");
  std::string name = kVanguardJson;
  name.replace(name.find("\"VANGUARD 1\""), 12, "17");
  EXPECT_ERROR_MESSAGE(parse_omm_json_text(name, "gp.json"),
                       "gp.json: element 0: OBJECT_NAME: expected text, found the number 17");
  EXPECT_ERROR_MESSAGE(parse_omm_json_text("[1]", "gp.json"), "gp.json: element 0: not an object");
  EXPECT_ERROR_MESSAGE(parse_omm_json_text("42", "gp.json"), "gp.json: expected an array of OMM objects");
  test::expect_error([&] { parse_omm_json_text("[{", "gp.json"); },
                     {"gp.json: not valid JSON", "line 1, column 3"});
}

}  // namespace
}  // namespace magadcs::orbit
