// Coefficient files: every malformed input is an error naming the file and the line.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "magadcs/error.hpp"
#include "magadcs/field/loaders.hpp"
#include "support.hpp"

namespace magadcs::field {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// Expects read_model_file to throw an Error whose message holds `file:line` and `cause`.
void expect_error(const std::string& name, const std::string& text, int line, const std::string& cause) {
  const std::string path = write_temp(name, text);
  const std::string where = line > 0 ? path + ":" + std::to_string(line) + ":" : path + ":";
  SCOPED_TRACE(name);
  (void)test::expect_error([&] { (void)read_model_file(path); }, {where, cause});
}

const std::string kIgrfHead =
    "# test\n"
    "c/s deg ord IGRF IGRF SV\n"
    "g/h n m 2000.0 2005.0 2005-10\n";
const std::string kIgrfRows =
    "g 1 0 -29619.4 -29554.63 12\n"
    "g 1 1 -1728.2 -1669.05 9\n"
    "h 1 1 5186.1 5077.99 -20\n";

TEST(IgrfTable, ValidMinimalFile) {
  const FieldModel m(read_model_file(write_temp("ok.txt", kIgrfHead + kIgrfRows)));
  EXPECT_EQ(m.degree(), 1);
  EXPECT_DOUBLE_EQ(m.valid_to_year(), 2010.0);
  EXPECT_NEAR(m.coefficients_at(2007.0).g_nm(1, 0), -29554.63 + 24, 1e-9);
}

TEST(IgrfTable, MalformedFilesAreErrors) {
  expect_error("nonnum.txt",
               kIgrfHead + "g 1 0 -29619.4 abc 12\n" + kIgrfRows.substr(kIgrfRows.find('\n') + 1), 4,
               "'abc' is not a finite number");
  expect_error("trunc.txt", kIgrfHead + "g 1 0 -29619.4 -29554.63 12\ng 1 1 -1728.2\n", 5,
               "values, the header names 3");
  expect_error("missing.txt", kIgrfHead + "g 1 0 -29619.4 -29554.63 12\nh 1 1 5186.1 5077.99 -20\n", 0,
               "missing coefficient g n=1 m=1");
  expect_error("dup.txt", kIgrfHead + kIgrfRows + "g 1 1 -1728.2 -1669.05 9\n", 7,
               "given twice (first on line 5)");
  expect_error("badm.txt", kIgrfHead + kIgrfRows + "g 2 3 1 1 1\n", 7, "order m = 3");
  expect_error("h0.txt", kIgrfHead + kIgrfRows + "h 2 0 1 1 1\n", 7, "h coefficient with m = 0");
  expect_error("nohead.txt", "g 1 0 1 2 3\n", 1, "header line");
  expect_error("badepoch.txt", "g/h n m 2000.0 1995.0\n", 1, "does not follow");
  expect_error("empty.txt", "# nothing\n", 0, "holds no coefficients");
  expect_error("inf.txt", kIgrfHead + "g 1 0 inf -29554.63 12\n", 4, "not a finite number");
}

const std::string kShc =
    "# comment\n"
    "1 1 2 2 1 2000.0 2005.0\n"
    "  2000.0 2005.0\n"
    "1 0 -29619.4 -29554.63\n"
    "1 1 -1728.2 -1669.05\n"
    "1 -1 5186.1 5077.99\n";

TEST(Shc, ValidMinimalFile) {
  const FieldModel m(read_model_file(write_temp("ok.shc", kShc)));
  EXPECT_EQ(m.degree(), 1);
  EXPECT_NEAR(m.coefficients_at(2002.5).h_nm(1, 1), (5186.1 + 5077.99) / 2, 1e-9);
}

TEST(Shc, MalformedFilesAreErrors) {
  expect_error("trunc.shc", kShc.substr(0, kShc.rfind("1 -1")) + "1 -1 5186.1\n", 6,
               "row has 1 values, ntimes is 2");
  expect_error("nonnum.shc", kShc.substr(0, kShc.rfind("1 -1")) + "1 -1 5186.1 x\n", 6,
               "'x' is not a finite number");
  expect_error("missing.shc", kShc.substr(0, kShc.rfind("1 -1")), 0, "missing coefficient h n=1 m=1");
  expect_error("dup.shc", kShc + "1 1 -1728.2 -1669.05\n", 7, "given twice");
  expect_error("order.shc", "1 1 2 6 1\n2000 2005\n", 1, "spline order 6 is not supported");
  expect_error("times.shc", "1 1 3 2 1\n2000 2005\n", 2, "line of epochs has 2 values, ntimes is 3");
  expect_error("degree.shc", kShc + "2 0 1 1\n", 7, "outside nmin..nmax");
}

const std::string kCof =
    "    2025.0            WMM-2025     11/13/2024\n"
    "  1  0  -29351.8       0.0       12.0        0.0\n"
    "  1  1   -1410.8    4545.4        9.7      -21.5\n"
    "999999999999999999999999999999999999999999999999\n"
    "999999999999999999999999999999999999999999999999\n";

TEST(Cof, ValidMinimalFile) {
  const FieldModel m(read_model_file(write_temp("ok.cof", kCof)));
  EXPECT_EQ(m.name(), "WMM-2025");
  EXPECT_DOUBLE_EQ(m.valid_to_year(), 2030.0);
  EXPECT_NEAR(m.coefficients_at(2026.0).g_nm(1, 1), -1410.8 + 9.7, 1e-9);
}

TEST(Cof, MalformedFilesAreErrors) {
  expect_error("trunc.cof", kCof.substr(0, kCof.find("9999")), 0,
               "without the closing line of 9s (truncated?)");
  expect_error("short.cof", "2025.0 WMM-2025 x\n  1  0  -29351.8 0.0 12.0\n", 2, "found 5 fields");
  expect_error("nonnum.cof", "2025.0 WMM-2025 x\n  1  0  -29351.8 0.0 1e 0.0\n", 2,
               "'1e' is not a finite number");
  expect_error("missing.cof", "2025.0 WMM-2025 x\n  1  0  -29351.8 0.0 12.0 0.0\n9999999999\n", 0,
               "missing coefficient g n=1 m=1");
  expect_error("dup.cof", "2025.0 WMM-2025 x\n  1  0  -29351.8 0.0 12.0 0.0\n  1  0  -29351.8 0.0 12.0 0.0\n",
               3, "given twice");
  expect_error("h0.cof", "2025.0 WMM-2025 x\n  1  0  -29351.8 5.0 12.0 0.0\n", 2, "h and hdot must be 0");
}

// A WMM .COF written from the built-in WMM-2025 coefficients reads back to the same model.
TEST(Cof, RoundTripOfTheBuiltinWmm) {
  const FieldModel w = builtin_model("wmm-2025");
  const ModelSpec& s = w.spec();
  std::string text = "    2025.0            WMM-2025     11/13/2024\n";
  char buf[160];
  for (int n = 1; n <= 12; ++n) {
    for (int m = 0; m <= n; ++m) {
      std::snprintf(buf, sizeof buf, "%3d%3d%10.1f%10.1f%11.1f%11.1f\n", n, m, s.epochs[0].g_nm(n, m),
                    s.epochs[0].h_nm(n, m), s.secular_variation->g_nm(n, m), s.secular_variation->h_nm(n, m));
      text += buf;
    }
  }
  text += "999999999999999999999999999999999999999999999999\n";
  const FieldModel c(read_model_file(write_temp("WMM.COF", text)));
  const Eigen::Vector3d r(5e6, 2e6, 4e6);
  EXPECT_LT((c.ecef(2027.0, r) - w.ecef(2027.0, r)).norm(), 1e-18);
}

TEST(Files, UnreadableFileIsAnError) {
  test::expect_error([&] { (void)read_model_file("/nonexistent/igrf.txt"); },
                     "/nonexistent/igrf.txt: cannot open the coefficient file");
  test::expect_error([&] { (void)load_model("/nonexistent/igrf.txt"); },
                     "/nonexistent/igrf.txt: cannot open the coefficient file");
}

// A folder given as the model was "the file holds no coefficients" (a path) or an unknown
// built-in name (no '/' or '.'): it is called a folder.
TEST(Files, FolderIsNotACoefficientFile) {
  for (const std::string& dir : {testing::TempDir(), test::source_path("data")}) {
    test::expect_error([&] { (void)load_model(dir); }, dir + ": is a folder, not a coefficient file");
  }
}

// A UTF-8 byte-order mark before the first line (some editors write one) is not text: the
// file reads as without it, in each format.
TEST(Files, ByteOrderMarkIsSkipped) {
  const std::string bom = "\xEF\xBB\xBF";
  const FieldModel plain(read_model_file(write_temp("plain.txt", kIgrfHead + kIgrfRows)));
  for (const auto& [name, text] :
       {std::pair<std::string, std::string>{"bom.txt", bom + kIgrfHead + kIgrfRows},
        {"bom2.txt", bom + kIgrfHead.substr(kIgrfHead.find('\n') + 1) + kIgrfRows}}) {
    const FieldModel m(read_model_file(write_temp(name, text)));
    EXPECT_EQ(m.coefficients_at(2001.0).g, plain.coefficients_at(2001.0).g) << name;
  }
  const FieldModel cof(read_model_file(write_temp("bom.cof", bom + kCof)));
  EXPECT_EQ(cof.degree(), FieldModel(read_model_file(write_temp("plain.cof", kCof))).degree());
}

}  // namespace
}  // namespace magadcs::field
