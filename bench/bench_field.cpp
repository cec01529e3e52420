// Time per geomagnetic-field evaluation: magadcs::field::FieldModel against GeographicLib's
// MagneticModel on identical coefficients, in the same run (docs/PERFORMANCE.md).
//
// Models, both at t = 2025.5:
//  - IGRF-14, degree 13: magadcs reads IAGA's igrf14coeffs.txt, GeographicLib its own conversion
//    of the same table (igrf14.wmm + igrf14.wmm.cof), both from MAGADCS_SHARED_DIR/data/igrf.
//  - WMM-2025, degree 12: magadcs's built-in model; GeographicLib has no WMM-2025 file here, so
//    one is written at start-up, in GeographicLib's WMMF-2 format, from the same coefficients
//    (builtin_model("wmm-2025").spec()), into a temporary directory.
// Before anything is timed, both libraries evaluate the same points (geodetic, ECEF with rates,
// and every point of the batch) and must agree to 1e-6 nT; otherwise every benchmark of that
// model is skipped with the discrepancy as its error. Missing reference data skips IGRF-14 the
// same way.
//
// Cases (per point; single-point benchmarks cycle through 4096 random LEO points):
//  single_geodetic   magadcs geodetic()        vs GeographicLib operator()(t, lat, lon, h, ...)
//  single_ecef       magadcs ecef()            vs GeographicLib FieldGeocentric()
//  single_ecef_rate  magadcs ecef_with_rate()  vs GeographicLib FieldGeocentric() (which always
//                    computes the secular rate as well, as operator() does internally)
//  batch_1e5         magadcs ecef_batch()      vs a loop of GeographicLib FieldGeocentric()
//                    (and, for reference, a loop of magadcs ecef())
// Points: 10^5 LEO positions, heights 300-1000 km above WGS84, latitude uniform over the sphere,
// longitude uniform, fixed seed. The WMM is stated to 850 km; magadcs evaluates it above that
// only when asked to extrapolate, so its WMM calls pass EvalOptions::extrapolate (GeographicLib
// does not check heights). The radius check runs either way.
#include <GeographicLib/Config.h>
#include <benchmark/benchmark.h>
#include <stdlib.h>  // mkdtemp
#include <GeographicLib/MagneticModel.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "magadcs/field/geodesy.hpp"
#include "magadcs/field/loaders.hpp"
#include "magadcs/field/model.hpp"

namespace {

namespace mf = magadcs::field;
namespace fs = std::filesystem;

constexpr double kYear = 2025.5;
constexpr std::size_t kBatch = 100000;
constexpr std::size_t kSingle = 4096;  // a power of two: the index wraps with a mask
constexpr double kTolerance_nT = 1e-6;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kSecondsPerModelYear = 365.25 * 86400.0;  // magadcs's rate unit, T/s

struct Points {
  std::vector<mf::Geodetic> geodetic;         // radians, for magadcs
  std::vector<double> lat_deg, lon_deg, h_m;  // the same points in degrees, for GeographicLib
  std::vector<Eigen::Vector3d> ecef;          // WGS84 ECEF [m]
};

Points make_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> sin_lat(-1.0, 1.0);
  std::uniform_real_distribution<double> lon(-180.0, 180.0);
  std::uniform_real_distribution<double> height(300e3, 1000e3);
  Points p;
  for (std::size_t i = 0; i < n; ++i) {
    const double lat_deg = std::asin(sin_lat(rng)) / kDeg;
    const double lon_deg = lon(rng);
    const double h = height(rng);
    p.lat_deg.push_back(lat_deg);
    p.lon_deg.push_back(lon_deg);
    p.h_m.push_back(h);
    p.geodetic.push_back({lat_deg * kDeg, lon_deg * kDeg, h});
    p.ecef.push_back(mf::geodetic_to_ecef(p.geodetic.back()));
  }
  return p;
}

const Points& single_points() {
  static const Points p = make_points(kSingle, 20250501);
  return p;
}
const Points& batch_points() {
  static const Points p = make_points(kBatch, 20250502);
  return p;
}

// One model in both libraries, checked to agree. error non-empty: skip its benchmarks.
struct ModelPair {
  std::string label;
  std::string error;
  std::optional<mf::FieldModel> mag;
  std::unique_ptr<GeographicLib::MagneticModel> geo;
  mf::EvalOptions opt;
  double max_diff_nT = 0.0;         // largest component difference over all checks (field)
  double max_rate_diff_nTyr = 0.0;  // and of the secular rate
};

// ---- GeographicLib's WMMF-2 format ----------------------------------------------------------
// NAME.wmm: text metadata. NAME.wmm.cof: the 8-character ID, then per coefficient set (main
// field, then secular variation) int32 N, int32 M and the doubles C (m = 0..M, n = m..N, the
// cosine terms g_n^m, m-major) and S (m = 1..M, n = m..N, h_n^m), all little-endian, in nT and
// nT/yr as in GeographicLib's own igrf14-2025 file.
void put_le(std::string& out, std::uint64_t bits, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xffu));
}

void put_set(std::string& out, const mf::CoefficientSet& s) {
  const int N = s.degree;
  put_le(out, static_cast<std::uint32_t>(N), 4);
  put_le(out, static_cast<std::uint32_t>(N), 4);
  for (int m = 0; m <= N; ++m) {
    for (int n = m; n <= N; ++n) {
      put_le(out, std::bit_cast<std::uint64_t>(n == 0 ? 0.0 : s.g_nm(n, m)), 8);
    }
  }
  for (int m = 1; m <= N; ++m) {
    for (int n = m; n <= N; ++n) put_le(out, std::bit_cast<std::uint64_t>(s.h_nm(n, m)), 8);
  }
}

void write_wmmf2(const mf::ModelSpec& spec, const fs::path& dir, const std::string& name,
                 const std::string& id8) {
  if (spec.epochs.size() != 1 || !spec.secular_variation) {
    throw std::runtime_error(spec.name + ": expected one epoch and a secular variation");
  }
  const mf::CoefficientSet& e = spec.epochs.front();
  char meta[1024];
  std::snprintf(meta, sizeof meta,
                "WMMF-2\n"
                "# Written by magadcs bench_field from magadcs::field::builtin_model(\"wmm-2025\")\n"
                "# (Schmidt semi-normalised g/h in nT, nT/yr)\n"
                "Name            %s\n"
                "Description     %s (magadcs built-in coefficients)\n"
                "Radius          %.17g\n"
                "NumModels       1\n"
                "NumConstants    0\n"
                "Epoch           %.17g\n"
                "DeltaEpoch      5\n"
                "MinTime         %.17g\n"
                "MaxTime         %.17g\n"
                "MinHeight       -1000\n"
                "MaxHeight       850000\n"
                "Normalization   schmidt\n"
                "Type            linear\n"
                "ByteOrder       little\n"
                "ID              %s\n",
                name.c_str(), spec.name.c_str(), spec.reference_radius_m, e.year, spec.valid_from_year,
                spec.valid_to_year, id8.c_str());
  std::string cof = id8;
  put_set(cof, e);
  put_set(cof, *spec.secular_variation);
  std::ofstream(dir / (name + ".wmm"), std::ios::binary) << meta;
  std::ofstream(dir / (name + ".wmm.cof"), std::ios::binary) << cof;
}

// ---- Agreement ------------------------------------------------------------------------------
void check_agreement(ModelPair& p) {
  const mf::FieldModel& mag = *p.mag;
  const GeographicLib::MagneticModel& geo = *p.geo;
  auto note = [&](double d, double& worst) { worst = std::max(worst, std::abs(d)); };
  // Geodetic and ECEF (with rate) at the first 256 single points and at a few heights down to
  // the ground.
  const Points& s = single_points();
  Points ground = make_points(32, 7);
  for (std::size_t i = 0; i < ground.h_m.size(); ++i) {
    ground.h_m[i] = ground.geodetic[i].height_m = 100.0 * static_cast<double>(i);
    ground.ecef[i] = mf::geodetic_to_ecef(ground.geodetic[i]);
  }
  for (const Points* pts : {&s, static_cast<const Points*>(&ground)}) {
    const std::size_t n = std::min<std::size_t>(256, pts->h_m.size());
    for (std::size_t i = 0; i < n; ++i) {
      const mf::MagneticElements m = mag.geodetic(kYear, pts->geodetic[i], p.opt);
      double bx = 0, by = 0, bz = 0;  // GeographicLib: east, north, up [nT]
      geo(kYear, pts->lat_deg[i], pts->lon_deg[i], pts->h_m[i], bx, by, bz);
      note(m.X_T * 1e9 - by, p.max_diff_nT);
      note(m.Y_T * 1e9 - bx, p.max_diff_nT);
      note(m.Z_T * 1e9 + bz, p.max_diff_nT);
      const Eigen::Vector3d& r = pts->ecef[i];
      const mf::FieldAndRate fr = mag.ecef_with_rate(kYear, r, p.opt);
      const Eigen::Vector3d b = mag.ecef(kYear, r, p.opt);
      double B[3], Bt[3];
      geo.FieldGeocentric(kYear, r.x(), r.y(), r.z(), B[0], B[1], B[2], Bt[0], Bt[1], Bt[2]);
      for (int k = 0; k < 3; ++k) {
        note(b[k] * 1e9 - B[k], p.max_diff_nT);
        note(fr.B_T[k] * 1e9 - B[k], p.max_diff_nT);
        note(fr.dBdt_Tps[k] * kSecondsPerModelYear * 1e9 - Bt[k], p.max_rate_diff_nTyr);
      }
    }
  }
  // Every point of the batch.
  const Points& b = batch_points();
  std::vector<Eigen::Vector3d> out(kBatch);
  mag.ecef_batch(kYear, b.ecef, out, p.opt);
  for (std::size_t i = 0; i < kBatch; ++i) {
    const Eigen::Vector3d& r = b.ecef[i];
    double B[3], Bt[3];
    geo.FieldGeocentric(kYear, r.x(), r.y(), r.z(), B[0], B[1], B[2], Bt[0], Bt[1], Bt[2]);
    for (int k = 0; k < 3; ++k) note(out[i][k] * 1e9 - B[k], p.max_diff_nT);
  }
  if (!(p.max_diff_nT < kTolerance_nT) || !(p.max_rate_diff_nTyr < kTolerance_nT)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "magadcs and GeographicLib disagree: max |dB| %.3g nT, max |dB/dt| %.3g nT/yr "
                  "(tolerance %.0e)",
                  p.max_diff_nT, p.max_rate_diff_nTyr, kTolerance_nT);
    p.error = buf;
  }
}

void finish_setup(ModelPair& p) {
  try {
    check_agreement(p);
  } catch (const std::exception& e) {
    p.error = std::string("agreement check failed: ") + e.what();
  }
}

ModelPair setup_igrf14() {
  ModelPair p;
  p.label = "IGRF-14";
  const fs::path dir = fs::path(MAGADCS_SHARED_DIR) / "data" / "igrf";
  const fs::path table = dir / "igrf14coeffs.txt";
  const fs::path geo_dir = dir / "geographiclib";
  for (const fs::path& f : {table, geo_dir / "igrf14.wmm", geo_dir / "igrf14.wmm.cof"}) {
    if (!fs::exists(f)) {
      p.error = "reference data absent: " + f.string() + " (set MAGADCS_SHARED_DIR)";
      return p;
    }
  }
  try {
    p.mag.emplace(mf::read_model_file(table.string()));
    p.geo = std::make_unique<GeographicLib::MagneticModel>("igrf14", geo_dir.string());
  } catch (const std::exception& e) {
    p.error = std::string("loading IGRF-14: ") + e.what();
    return p;
  }
  finish_setup(p);
  return p;
}

ModelPair setup_wmm2025(const fs::path& tmp) {
  ModelPair p;
  p.label = "WMM-2025";
  p.opt.extrapolate = true;  // LEO points above the WMM's stated 850 km (see the top)
  try {
    p.mag.emplace(mf::builtin_model("wmm-2025"));
    if (tmp.empty()) throw std::runtime_error("no temporary directory for the WMMF-2 file");
    write_wmmf2(p.mag->spec(), tmp, "wmm2025", "WMM2025M");
    p.geo = std::make_unique<GeographicLib::MagneticModel>("wmm2025", tmp.string());
  } catch (const std::exception& e) {
    p.error = std::string("setting up WMM-2025: ") + e.what();
    return p;
  }
  finish_setup(p);
  return p;
}

// ---- Benchmarks -----------------------------------------------------------------------------
void per_point(benchmark::State& st, std::size_t points) {
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(points));
  st.counters["t_point"] =
      benchmark::Counter(static_cast<double>(points),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

bool skip(benchmark::State& st, const ModelPair& p) {
  if (p.error.empty()) return false;
  st.SkipWithError(p.error.c_str());
  return true;
}

// The loop variable of Google Benchmark's `for (auto _ : state)` is never read, by design.
// NOLINTBEGIN(clang-analyzer-deadcode.DeadStores)
void mag_geodetic(benchmark::State& st, const ModelPair* p) {
  if (skip(st, *p)) return;
  const Points& pts = single_points();
  std::size_t i = 0;
  for (auto _ : st) {
    mf::MagneticElements e = p->mag->geodetic(kYear, pts.geodetic[i], p->opt);
    benchmark::DoNotOptimize(e);
    i = (i + 1) & (kSingle - 1);
  }
  per_point(st, 1);
}

void geo_geodetic(benchmark::State& st, const ModelPair* p) {
  if (skip(st, *p)) return;
  const Points& pts = single_points();
  std::size_t i = 0;
  for (auto _ : st) {
    double bx, by, bz;
    (*p->geo)(kYear, pts.lat_deg[i], pts.lon_deg[i], pts.h_m[i], bx, by, bz);
    benchmark::DoNotOptimize(bx);
    benchmark::DoNotOptimize(by);
    benchmark::DoNotOptimize(bz);
    i = (i + 1) & (kSingle - 1);
  }
  per_point(st, 1);
}

void mag_ecef(benchmark::State& st, const ModelPair* p) {
  if (skip(st, *p)) return;
  const Points& pts = single_points();
  std::size_t i = 0;
  for (auto _ : st) {
    Eigen::Vector3d b = p->mag->ecef(kYear, pts.ecef[i], p->opt);
    benchmark::DoNotOptimize(b);
    i = (i + 1) & (kSingle - 1);
  }
  per_point(st, 1);
}

void mag_ecef_rate(benchmark::State& st, const ModelPair* p) {
  if (skip(st, *p)) return;
  const Points& pts = single_points();
  std::size_t i = 0;
  for (auto _ : st) {
    mf::FieldAndRate b = p->mag->ecef_with_rate(kYear, pts.ecef[i], p->opt);
    benchmark::DoNotOptimize(b);
    i = (i + 1) & (kSingle - 1);
  }
  per_point(st, 1);
}

void geo_ecef(benchmark::State& st, const ModelPair* p) {
  if (skip(st, *p)) return;
  const Points& pts = single_points();
  std::size_t i = 0;
  for (auto _ : st) {
    const Eigen::Vector3d& r = pts.ecef[i];
    double bx, by, bz, bxt, byt, bzt;
    p->geo->FieldGeocentric(kYear, r.x(), r.y(), r.z(), bx, by, bz, bxt, byt, bzt);
    benchmark::DoNotOptimize(bx);
    benchmark::DoNotOptimize(by);
    benchmark::DoNotOptimize(bz);
    benchmark::DoNotOptimize(bxt);
    benchmark::DoNotOptimize(byt);
    benchmark::DoNotOptimize(bzt);
    i = (i + 1) & (kSingle - 1);
  }
  per_point(st, 1);
}

void mag_batch(benchmark::State& st, const ModelPair* p) {
  if (skip(st, *p)) return;
  const Points& pts = batch_points();
  std::vector<Eigen::Vector3d> out(kBatch);
  for (auto _ : st) {
    p->mag->ecef_batch(kYear, pts.ecef, out, p->opt);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  per_point(st, kBatch);
}

void mag_batch_loop(benchmark::State& st, const ModelPair* p) {
  if (skip(st, *p)) return;
  const Points& pts = batch_points();
  std::vector<Eigen::Vector3d> out(kBatch);
  for (auto _ : st) {
    for (std::size_t i = 0; i < kBatch; ++i) out[i] = p->mag->ecef(kYear, pts.ecef[i], p->opt);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  per_point(st, kBatch);
}

void geo_batch(benchmark::State& st, const ModelPair* p) {
  if (skip(st, *p)) return;
  const Points& pts = batch_points();
  std::vector<Eigen::Vector3d> out(kBatch);
  for (auto _ : st) {
    for (std::size_t i = 0; i < kBatch; ++i) {
      const Eigen::Vector3d& r = pts.ecef[i];
      double bxt, byt, bzt;
      p->geo->FieldGeocentric(kYear, r.x(), r.y(), r.z(), out[i].x(), out[i].y(), out[i].z(), bxt, byt, bzt);
      benchmark::DoNotOptimize(bxt);
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  per_point(st, kBatch);
}
// NOLINTEND(clang-analyzer-deadcode.DeadStores)

void register_model(const ModelPair& p) {
  using Fn = void (*)(benchmark::State&, const ModelPair*);
  struct Case {
    const char* name;
    Fn fn;
    benchmark::TimeUnit unit;
  };
  const Case cases[] = {
      {"single_geodetic/magadcs", mag_geodetic, benchmark::kNanosecond},
      {"single_geodetic/GeographicLib", geo_geodetic, benchmark::kNanosecond},
      {"single_ecef/magadcs", mag_ecef, benchmark::kNanosecond},
      {"single_ecef_rate/magadcs", mag_ecef_rate, benchmark::kNanosecond},
      {"single_ecef/GeographicLib", geo_ecef, benchmark::kNanosecond},
      {"batch_1e5/magadcs", mag_batch, benchmark::kMillisecond},
      {"batch_1e5/magadcs_ecef_loop", mag_batch_loop, benchmark::kMillisecond},
      {"batch_1e5/GeographicLib", geo_batch, benchmark::kMillisecond},
  };
  for (const Case& c : cases) {
    benchmark::RegisterBenchmark((p.label + "/" + c.name).c_str(), c.fn, &p)->Unit(c.unit);
  }
}

std::string describe(const ModelPair& p) {
  if (!p.error.empty()) return "skipped: " + p.error;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "degree %d; agreement with GeographicLib: max |dB| %.2e nT, max |dB/dt| %.2e nT/yr",
                p.mag->degree(), p.max_diff_nT, p.max_rate_diff_nTyr);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  fs::path tmp;
  {
    std::string templ = (fs::temp_directory_path() / "magadcs-bench-XXXXXX").string();
    if (mkdtemp(templ.data()) != nullptr) tmp = templ;
  }
  const ModelPair igrf = setup_igrf14();
  const ModelPair wmm = setup_wmm2025(tmp);
  for (const ModelPair* p : {&igrf, &wmm}) {
    benchmark::AddCustomContext(p->label, describe(*p));
  }
  benchmark::AddCustomContext("compiler", __VERSION__);
  benchmark::AddCustomContext("geographiclib", GEOGRAPHICLIB_VERSION_STRING);
  benchmark::AddCustomContext("year", "2025.5");

  register_model(igrf);
  register_model(wmm);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!tmp.empty()) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
  }
  return 0;
}
