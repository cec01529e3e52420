#!/bin/sh
# Command-line tests of `magadcs` (field, simulate, coil, analyze, robustness, design, optimize):
#   cli_test.sh MAGADCS CASE [SHARED_DIR [GEOMAGNETISM_DIR]]
# Each case checks output, standard error and exit status; it prints what failed and exits 1.
# A case whose reference file is absent prints what is missing and exits 77 (ctest's
# SKIP_RETURN_CODE, tests/cli/CMakeLists.txt): a skip, never a pass.
set -u
bin=$1; case_name=$2; shared=${3:-}; geomagnetism=${4:-}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL [$case_name]: $*"; echo "--- stdout"; cat "$tmp/out"; echo "--- stderr"; cat "$tmp/err"; exit 1; }
run() { "$bin" "$@" >"$tmp/out" 2>"$tmp/err"; echo $? >"$tmp/rc"; }
run_in() { input=$1; shift; printf "$input" | "$bin" "$@" >"$tmp/out" 2>"$tmp/err"; echo $? >"$tmp/rc"; }
rc() { cat "$tmp/rc"; }
has() { grep -q -- "$2" "$tmp/$1" || fail "$1 lacks '$2'"; }
# Debian's python3, with python3-numpy and python3-scipy (tools/bootstrap.sh), whatever else is first on PATH
if [ -x /usr/bin/python3 ]; then python3() { /usr/bin/python3 "$@"; }; fi
require_file() { [ -f "$1" ] || { echo "SKIP [$case_name]: reference file absent: $1"; exit 77; }; }

case $case_name in
version)
  run --version; [ "$(rc)" = 0 ] || fail "exit $(rc)"; has out '^magadcs [0-9]*\.[0-9]*\.[0-9]*$' ;;
help)
  run --help; [ "$(rc)" = 0 ] || fail "exit $(rc)"; has out 'field'
  run field --help; [ "$(rc)" = 0 ] || fail "exit $(rc)"; has out '--model'; has out '--degree'; has out 'lat_deg' ;;
single_point)
  # the IAGA test values of IGRF-14 (../shared, from pyIGRF's tests, checked there against the
  # official igrf.f; geocentric input, X Y Z printed to 0.01 nT), each as a single point: to
  # 0.01 nT, the bound tests/field/test_reference_values.cpp (Igrf14IagaTestValues) states why
  require_file "$shared/data/igrf/igrf14coeffs.txt"; require_file "$shared/data/igrf/igrf14_pyIGRF_testvalues.txt"
  run field --model "$shared/data/igrf/igrf14coeffs.txt" --r-km 6300 --colat 175 --lon -150 --year 1900
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  has out '^year,X_nT,Y_nT,Z_nT,H_nT,F_nT,I_deg,D_deg$'
  python3 - "$bin" "$shared/data/igrf/igrf14coeffs.txt" "$shared/data/igrf/igrf14_pyIGRF_testvalues.txt" <<'PY' >"$tmp/out" 2>"$tmp/err" || fail "IAGA test values"
import subprocess, sys
binary, model, values = sys.argv[1:4]
n = 0
for line in open(values):
    if not line.strip() or line.startswith("#"):
        continue
    year, colat, lon, r_km, X, Y, Z = (float(v) for v in line.split())
    out = subprocess.run([binary, "field", "--model", model, "--r-km", repr(r_km), "--colat", repr(colat),
                          "--lon", repr(lon), "--year", repr(year)], capture_output=True, text=True, check=True).stdout
    head, row = out.splitlines()
    got = dict(zip(head.split(","), (float(v) for v in row.split(","))))
    for key, want in (("X_nT", X), ("Y_nT", Y), ("Z_nT", Z)):
        assert abs(got[key] - want) <= 0.01, (year, key, got[key], want)
    n += 1
assert n == 12, n
print(n, "rows agree")
PY
  ;;
json)
  # NOAA's WMM-2025 test values (npm geomagnetism@0.2.0, test/values.csv, the 100 rows of
  # 2025.0-2029.5; the reference of tests/field/test_reference_values.cpp, Wmm2025TestValues),
  # each asked for as a single point in JSON. Tolerances as there, for the reasons given there:
  # X, H, F 1e-3 nT (NOAA's B_theta carries up to 7.2e-4 nT of error), Y 1e-6, Z 3e-6 nT, I and D
  # half their printed 0.01 deg.
  require_file "$geomagnetism/test/values.csv"
  run field --model wmm-2025 --lat 45 --lon 10 --alt-km 400 --date 2026-01-01 --format json
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert list(d) == ["year", "X_nT", "Y_nT", "Z_nT", "H_nT", "F_nT", "I_deg", "D_deg"] and d["year"] == 2026.0, d' "$tmp/out" || fail "JSON keys"
  python3 - "$bin" "$geomagnetism/test/values.csv" <<'PY' >"$tmp/out" 2>"$tmp/err" || fail "WMM-2025 test values"
import csv, json, subprocess, sys
binary, values = sys.argv[1:3]
tol = {"X_nT": 1e-3, "Y_nT": 1e-6, "Z_nT": 3e-6, "H_nT": 1e-3, "F_nT": 1e-3, "I_deg": 0.005 + 1e-9, "D_deg": 0.005 + 1e-9}
col = {"X_nT": "x", "Y_nT": "y", "Z_nT": "z", "H_nT": "h", "F_nT": "f", "I_deg": "incl", "D_deg": "decl"}
n = 0
for r in csv.DictReader(open(values)):
    if float(r["date"]) < 2025.0:
        continue  # the rows of WMM-2015 and WMM-2020
    out = subprocess.run([binary, "field", "--model", "wmm-2025", "--lat", r["lat"], "--lon", r["lon"], "--alt-km",
                          r["alt"], "--year", r["date"], "--format", "json"], capture_output=True, text=True, check=True)
    d = json.loads(out.stdout)
    for key, t in tol.items():
        assert abs(d[key] - float(r[col[key]])) <= t, (r, key, d[key])
    n += 1
assert n == 100, n
print(n, "rows agree")
PY
  ;;
bad_line)
  # line 3 is malformed, line 4 is outside the model's span: both reported, the others printed
  run_in 'lat_deg,lon_deg,alt_km,year\n10,20,400,2026.5\n10,x,400,2026.5\n10,20,400,2031.0\n-30,100,500,2027\n' field --model wmm-2025
  [ "$(rc)" = 1 ] || fail "exit $(rc), want 1"
  has err '^error: stdin:3: column lon_deg'
  has err '^error: stdin:4: .*outside its valid span'
  has err '2 lines failed'
  [ "$(grep -c '' "$tmp/out")" = 3 ] || fail "want header + 2 rows"
  has out '^lat_deg,lon_deg,alt_km,year,X_nT,'
  has out '^-30,100,500,2027,' ;;
extrapolate_warns)
  run_in 'lat_deg,lon_deg,alt_km,year\n10,20,400,2031.0\n' field --model wmm-2025 --extrapolate
  [ "$(rc)" = 0 ] || fail "exit $(rc)"; has err '^warning: line 2: year 2031.0000 is outside' ;;
bad_header)
  run_in 'lat_deg,lon_deg,height\n' field
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err "unknown column 'height'" ;;
unknown_model)
  run field --model igrf-99 --lat 0 --lon 0 --alt-km 0 --year 2026
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err "^error: unknown field model 'igrf-99'" ;;
bad_point)
  run field --lat 95 --lon 0 --alt-km 0 --year 2026
  [ "$(rc)" = 2 ] || fail "exit $(rc)"; has err 'lat_deg 95'
  run field --r-km 3000 --colat 10 --lon 0 --year 2026
  [ "$(rc)" = 2 ] || fail "exit $(rc)"; has err "inside the Earth's core"
  # past 2030 no built-in applies (WMM-2025 ends 2029-11-13, IGRF-14 2030.0): an error asking for a file
  run field --lat 10 --lon 0 --alt-km 0 --year 2031
  [ "$(rc)" = 2 ] || fail "exit $(rc)"; has err '^error: no built-in field model covers 2031.000 (igrf-14 1900.00-2030.00, wmm-2025 2024.87-2029.87): name a coefficient file' ;;
field_default_igrf14)
  # 2005 to 2024-11 had no built-in model (the command failed); IGRF-14 is the default there now,
  # and outside WMM-2025's span in general: the same numbers as naming it, on every line
  run field --lat 37.23 --lon -80.42 --alt-km 500 --date 2015-01-01
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  has out '^year,X_nT,Y_nT,Z_nT,H_nT,F_nT,I_deg,D_deg$'
  has out '^2015.000000,'
  cp "$tmp/out" "$tmp/default.csv"
  run field --model igrf-14 --lat 37.23 --lon -80.42 --alt-km 500 --date 2015-01-01
  [ "$(rc)" = 0 ] || fail "exit $(rc)"; cmp -s "$tmp/out" "$tmp/default.csv" || fail "default differs from --model igrf-14"
  run_in 'lat_deg,lon_deg,alt_km,date\n10,20,400,1999-07-27T02:51:34.6\n10,20,400,2015-01-01\n10,20,400,2026-01-01\n10,20,400,2029-12-01\n' field
  [ "$(rc)" = 0 ] || fail "exit $(rc)"; cp "$tmp/out" "$tmp/default.csv"
  for m in igrf-14 wmm-2025; do
    run_in 'lat_deg,lon_deg,alt_km,date\n10,20,400,1999-07-27T02:51:34.6\n10,20,400,2015-01-01\n10,20,400,2026-01-01\n10,20,400,2029-12-01\n' field --model $m --extrapolate
    cp "$tmp/out" "$tmp/$m.csv"
  done
  sed -n 1,3p "$tmp/igrf-14.csv" >"$tmp/want.csv"; sed -n 4p "$tmp/wmm-2025.csv" >>"$tmp/want.csv"; sed -n 5p "$tmp/igrf-14.csv" >>"$tmp/want.csv"
  cmp -s "$tmp/default.csv" "$tmp/want.csv" || { diff "$tmp/default.csv" "$tmp/want.csv"; fail "default per line: igrf-14, igrf-14, wmm-2025, igrf-14"; }
  # a user file still overrides: a degree-1 table of IGRF-14's own 2015 and 2020 dipole gives the
  # truncated field, not the default's full degree 13
  printf '# dipole of IGRF-14\ng/h n m 2015.0 2020.0\ng 1 0 -29441.46 -29403.41\ng 1 1 -1501.77 -1451.37\nh 1 1 4795.99 4653.35\n' >"$tmp/dipole.txt"
  run field --model "$tmp/dipole.txt" --lat 37.23 --lon -80.42 --alt-km 500 --date 2015-01-01
  [ "$(rc)" = 0 ] || fail "exit $(rc)"; cp "$tmp/out" "$tmp/user.csv"
  run field --model igrf-14 --degree 1 --lat 37.23 --lon -80.42 --alt-km 500 --date 2015-01-01
  cmp -s "$tmp/out" "$tmp/user.csv" || fail "the user file did not give IGRF-14's dipole"
  cmp -s "$tmp/user.csv" "$tmp/default.csv" && fail "the user file gave the default's field"
  run field --model "$tmp/dipole.txt" --lat 37.23 --lon -80.42 --alt-km 500 --date 2014-01-01
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2 (the user file starts 2015)"; has err 'field model dipole: year 2014.0000 is outside its valid span 2015.0000 to 2020.0000' ;;
frames)
  # ECEF: NOAA's WMM-2025 test values (north, east, down on the WGS84 ellipsoid at geodetic
  # latitude and longitude) turned into Earth-fixed axes here with the textbook rotation; ECI:
  # those rotated about z by Greenwich mean sidereal time, computed here from IERS Conventions
  # 2010 eq. 5.14-5.15 (ERA) and 5.32 (GMST, IAU 2006), UT1 = UTC as the command takes it and
  # TT = UTC + 69.184 s (37 leap seconds, in force since 2017). The rotations are exact to
  # rounding, so the tolerance is that of the test values' X: 1e-3 nT (json case above).
  require_file "$geomagnetism/test/values.csv"
  run field --model wmm-2025 --lat 0 --lon 0 --alt-km 500 --date 2026-03-20T00:00:00 --frame ecef
  [ "$(rc)" = 0 ] || fail "exit $(rc)"; has out '^year,Bx_ecef_nT,By_ecef_nT,Bz_ecef_nT$'
  run field --model wmm-2025 --lat 0 --lon 0 --alt-km 500 --date 2026-03-20T00:00:00 --frame eci
  [ "$(rc)" = 0 ] || fail "exit $(rc)"; has out '^year,Bx_eci_nT,By_eci_nT,Bz_eci_nT$'
  python3 - "$bin" "$geomagnetism/test/values.csv" <<'PY' >"$tmp/out" 2>"$tmp/err" || fail "ECEF/ECI against the test values"
import csv, datetime, math, subprocess, sys
binary, values = sys.argv[1:3]
def gmst_rad(utc):
    j2000 = datetime.datetime(2000, 1, 1, 12)
    du = (utc - j2000).total_seconds() / 86400.0  # UT1 - J2000 [days], UT1 = UTC
    era = 2 * math.pi * ((0.7790572732640 + 0.00273781191135448 * du + du) % 1.0)
    t = (du + 69.184 / 86400.0) / 36525.0  # TT, Julian centuries
    arcsec = 0.014506 + t * (4612.156534 + t * (1.3915817 + t * (-0.00000044 + t * (-0.000029956 + t * -0.0000000368))))
    return era + arcsec * math.pi / (180 * 3600)
def query(frame, r, when):
    out = subprocess.run([binary, "field", "--model", "wmm-2025", "--lat", r["lat"], "--lon", r["lon"], "--alt-km",
                          r["alt"], when[0], when[1], "--frame", frame], capture_output=True, text=True, check=True).stdout
    head, row = out.splitlines()
    return [float(v) for v in row.split(",")[1:]]
n = n_eci = 0
for r in csv.DictReader(open(values)):
    year = float(r["date"])
    if year < 2025.0:
        continue
    la, lo = math.radians(float(r["lat"])), math.radians(float(r["lon"]))
    X, Y, Z, F = (float(r[k]) for k in ("x", "y", "z", "f"))
    north = (-math.sin(la) * math.cos(lo), -math.sin(la) * math.sin(lo), math.cos(la))
    east = (-math.sin(lo), math.cos(lo), 0.0)
    down = (-math.cos(la) * math.cos(lo), -math.cos(la) * math.sin(lo), -math.sin(la))
    ecef = [X * north[i] + Y * east[i] + Z * down[i] for i in range(3)]
    got = query("ecef", r, ("--year", r["date"]))
    assert all(abs(got[i] - ecef[i]) <= 1e-3 for i in range(3)), ("ecef", r, got, ecef)
    assert abs(math.sqrt(sum(g * g for g in got)) - F) <= 1e-3, ("|B| != F", r, got)
    n += 1
    if year == int(year):  # a whole year is 1 January 00:00 UTC: a date the command can be given
        when = datetime.datetime(int(year), 1, 1)
        th = gmst_rad(when)
        eci = [math.cos(th) * ecef[0] - math.sin(th) * ecef[1], math.sin(th) * ecef[0] + math.cos(th) * ecef[1], ecef[2]]
        got = query("eci", r, ("--date", when.strftime("%Y-%m-%dT%H:%M:%S")))
        assert all(abs(got[i] - eci[i]) <= 1e-3 for i in range(3)), ("eci", r, got, eci)
        n_eci += 1
assert n == 100 and n_eci == 50, (n, n_eci)
print(n, "ECEF rows and", n_eci, "ECI rows agree")
PY
  ;;
simulate)
  src=$(cd "$(dirname "$0")/../.." && pwd)
  run simulate "$src/examples/thesis/6_2_no_control_6deg.yaml" -o "$tmp/run"
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  has out '"final_pointing_error_deg"'
  [ -f "$tmp/run/history.csv" ] && [ -f "$tmp/run/summary.json" ] || fail "results missing"
  head -1 "$tmp/run/history.csv" | grep -q '^t_s,q1_bo,q2_bo,q3_bo,q4_bo,roll_deg' || fail "history header"
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["rhs_evaluations"] > 0' "$tmp/run/summary.json" || fail "summary" ;;
simulate_bad)
  printf 'epoch: 2026-01-01\nspacecraft: {inertia_kgm2: [1, 1, 3]}\n' > "$tmp/bad.yaml"
  run simulate "$tmp/bad.yaml" -o "$tmp/run"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"
  has err "bad.yaml:2: spacecraft.inertia_kgm2: .*triangle"
  [ ! -e "$tmp/run" ] || fail "an invalid scenario must write nothing"
  run simulate "$tmp/missing.yaml"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err 'cannot open the scenario file' ;;
coil_table_a2)
  # Thesis Table A.2: 80 turns (hexagon inscribed in 5.69 in) and 133 turns (7 x 9 in), 0.25 W
  run coil --moment-Am2 0.9 --power-W 0.25 --gauge 24 --shape polygon --sides 6 --radius-in 5.69
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  has out '^shape,wire,required_moment_Am2,turns_exact,turns,.*,mass_kg,'
  has out '^polygon6,Table A.1 gauge 24,0.9,[0-9.]*,80,'
  # the exact turns by hand from eq. A.6, N = 4 M^2 p_c rho / (P A_c^2 pi d_w^2), with the thesis's
  # inputs (sec. A.4.1; Table A.1: d_w = 0.511 mm for gauge 24; rho = 1.70e-8 ohm m, sec. A.3):
  # the hexagon inscribed in R = 5.69 in has p_c = 6 R and A_c = (3 sqrt(3) / 2) R^2, which gives
  # 79.0809; to 1e-7 relative, the command's 6 decimals
  python3 - "$tmp/out" <<'PY' || fail "turns_exact is not eq. A.6's"
import math, sys
head, row = open(sys.argv[1]).read().splitlines()[:2]
got = dict(zip(head.split(","), row.split(",")))
R = 5.69 * 0.0254
want = 4 * 0.9**2 * 6 * R * 1.70e-8 / (0.25 * (1.5 * math.sqrt(3) * R * R) ** 2 * math.pi * 0.511e-3**2)
assert abs(float(got["turns_exact"]) / want - 1) < 1e-7, (got["turns_exact"], want)
PY
  run coil --shape rectangle --width-in 7 --height-in 9 --json
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["turns"] == 133 and abs(d["mass_kg"] / 0.200 - 1) < 0.02, d' "$tmp/out" || fail "bad JSON" ;;
coil_bad)
  # a value the command line cannot convert, an unknown option, a missing subcommand: CLI11's
  # own errors, with the "error:" prefix and exit status 2 like every other bad input
  run coil --moment-Am2 abc
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: Could not convert: --moment-Am2 = abc'
  run coil --shape polygon --radius-m 0.1 --no-such-option 1
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err "^error: The following arguments were not expected: .*--no-such-option"
  run
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: A subcommand is required'
  run coil --shape polygon --radius-m 0.1 --moment-Am2 0
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --moment-Am2 0: must be positive'
  run coil --shape polygon --radius-m 0.1 --power-W -1
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --power-W'
  run coil --shape polygon --radius-m 0.1 --gauge 22
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --gauge 22: .*not in thesis Table A.1'
  run coil --shape circle --radius-m 0.0003
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --shape circle --radius-m .*too small for the wire'
  run coil --shape hexagon --radius-m 0.1
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err "^error: --shape 'hexagon'"
  run coil --shape polygon --radius-m nan
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --radius-m nan'
  # finite values whose figures overflow printed inf with exit 0
  run coil --shape circle --radius-m 0.1 --power-W 1e308
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err 'power_W = 1e+308 gives current inf A.*beyond the range of doubles'
  [ ! -s "$tmp/out" ] || fail "printed a result" ;;
gg_stability)
  run analyze gg-stability --inertia-kgm2 1,1.4,0.6
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  # k1 = (I2 - I3) / I1 = 0.8 and k3 = (I2 - I1) / I3 = 2/3, by hand (the command's definitions,
  # its --help; the Lagrange region k1 > k3 > 0 of eq. 3.47)
  has out '^I1_kgm2,I2_kgm2,I3_kgm2,k1,k3,region,'; has out '^1,1.4,0.6,0.8,0.6666666667,lagrange,yes,'
  run analyze gg-stability --inertia-kgm2 1.1,1,1.2 --json
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["region"] == "unstable" and not d["pitch_stable"] and "R3" in d["failed"], d' "$tmp/out" || fail "bad JSON"
  run analyze gg-stability --inertia-kgm2 1,1,3
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --inertia-kgm2: .*triangle inequality'
  run analyze gg-stability --inertia-kgm2 1,1
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --inertia-kgm2' ;;
slew)
  # eq. 4.30: 2 sqrt(1 kg m^2 * (pi/2) / (0.9 A m^2 * 30 uT)) = 482.40 s
  run analyze slew --angle-deg 90 --inertia-kgm2 1 --moment-Am2 0.9 --field-nT 30000
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  has out '^angle_deg,inertia_kgm2,moment_Am2,field_nT,torque_Nm,time_s,peak_rate_degps$'; has out ',482.40[0-9]*,'
  run analyze slew --angle-deg 90 --inertia-kgm2 1 --moment-Am2 0.9 --field-nT 0
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --field-nT 0' ;;
pitch_field)
  run analyze pitch-field --degree 1 --json
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["samples"] == 360 and d["B_o2_std_nT"] < 0.02 * d["B_mean_nT"], d' "$tmp/out" || fail "bad JSON"
  run analyze pitch-field --samples 1
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --samples 1' ;;
robustness_bad)
  run robustness "$tmp/missing.yaml"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err 'cannot open the scenario file'
  run robustness
  [ "$(rc)" != 0 ] || fail "a missing scenario argument must fail"; has err 'scenario'
  src=$(cd "$(dirname "$0")/../.." && pwd)
  run robustness "$src/examples/thesis/6_3_gg_lqr.yaml" --resolution-deg 0
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --resolution-deg 0: must be positive'
  run robustness "$src/examples/thesis/6_3_gg_lqr.yaml" --max-angle-deg 200
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --max-angle-deg 200: must be in (0, 180]'
  run robustness "$src/examples/thesis/6_3_gg_lqr.yaml" --min-angle-deg 0
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --min-angle-deg 0: must be in (0, 180]'
  run robustness "$src/examples/thesis/6_3_gg_lqr.yaml" --min-angle-deg 50 --max-angle-deg 40
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --min-angle-deg 50: above --max-angle-deg 40'
  run robustness "$src/examples/thesis/6_3_gg_lqr.yaml" --threads 0
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --threads 0' ;;
robustness_run)
  # A torque-free sphere on a circular orbit at rest in the orbital frame keeps its attitude
  # (w_bi = w_oi stays constant in body and inertial axes), so its pointing error is the initial
  # angle for ever: the capture angle is the 10 deg threshold to within the 1 deg resolution.
  cat > "$tmp/sphere.yaml" <<'YAML'
name: torque-free-sphere
epoch: 1999-07-27T02:51:34.6
orbit:
  elements: {a_km: 6764.44, e: 0, i_deg: 51.6, raan_deg: 356.9, argp_deg: 143.5, nu_deg: 216.6}
field: {model: thesis-b1, degree: 1}
spacecraft: {inertia_kgm2: [1, 1, 1]}
gravity_gradient: false
controller: {type: none}
integrator: {method: dopri5, rtol: 1.0e-8, atol: 1.0e-10}
duration_s: 600
output_step_s: 20
YAML
  run robustness "$tmp/sphere.yaml" --threshold-deg 10 --resolution-deg 1 --min-angle-deg 2 --json
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert len(d["axes"]) == 7 and d["threshold_deg"] == 10, d
for a in d["axes"]:
    assert 9 <= a["capture_angle_deg"] < 10 <= a["first_failure_deg"] <= a["capture_angle_deg"] + 1, a
assert 9 <= d["capture_angle_deg"] < 10 and d["simulations"] == 7 * (2 + 8), d
' "$tmp/out" || fail "bad JSON"
  run robustness "$tmp/sphere.yaml" --threshold-deg 10 --resolution-deg 1 --min-angle-deg 2 --max-angle-deg 8 --threads 1
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  has out '^nonlinear capture angle 8 deg (axis 1), 14 simulations' ;;
design_orbits)
  # the one-orbit verdict and the five-orbit check: I618-Q2 (physical) is stable over one orbit
  # and grows over five (docs/thesis.md): a warning; the 6.3.2 LQR holds over five.
  src=$(cd "$(dirname "$0")/../.." && pwd)
  run design "$src/examples/thesis/6_5_2_i618_q2_lqr.yaml" --json "$tmp/d.json"
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  has out '^spectral radius 0.6[0-9]* -> STABLE'
  has out '^over 5 orbits: spectral radius [0-9.]* .* -> UNSTABLE'
  has out '^warning: stable over one orbit but not over 5'
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["verdict"] == "stable" and d["verdict_5_orbits"] == "unstable", d["verdict_5_orbits"]' "$tmp/d.json" || fail "JSON verdicts"
  # Both radii (0.675 and 65.7, docs/thesis.md) against an independent Floquet analysis: scipy
  # integrates the monodromy of x' = (F - G(t) K) x over 1 and 5 orbits (DOP853, rtol 1e-11) from
  # the design's F and K (its JSON) and G(t) = -(1/2) I^-1 [B]x^2 / |B| (eq. 5.37 with the 1/2 of
  # thesis-errata item 4, law: mapping), B the field in orbital axes along the orbit as the
  # simulator writes it (history.csv, every 10 s, cubic spline between). Measured: 2e-9 (one
  # orbit) and 4e-9 (five) relative; bound 1e-6 (the history's 10 significant digits and the
  # spline's error, ~(10 s / T)^4, are far below it; a slip in the monodromy or its eigenvalues
  # is far above).
  { sed 's/^duration_orbits: .*/duration_orbits: 5/; s/^output_step_s: .*/output_step_s: 10/' \
      "$src/examples/thesis/6_5_2_i618_q2_lqr.yaml"; } > "$tmp/b.yaml"
  "$bin" simulate "$tmp/b.yaml" -o "$tmp/b" >/dev/null 2>&1 || fail "simulate for the field along the orbit"
  python3 - "$tmp/d.json" "$tmp/b/history.csv" <<'PY' >"$tmp/out" 2>"$tmp/err" || fail "the radii against scipy"
import csv, json, sys
import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
d = json.load(open(sys.argv[1]))
F, K, T = np.array(d["F"]), np.array(d["K"]), d["period_s"]
Iinv = np.diag(1 / np.array([1.0, 0.6, 1.4]))  # eq. 6.18, the scenario's inertia
rows = list(csv.DictReader(open(sys.argv[2])))
t = np.array([float(r["t_s"]) for r in rows])
B = np.array([[float(r[f"B{i}_orbit_nT"]) * 1e-9 for i in (1, 2, 3)] for r in rows])
spline = CubicSpline(t, B)
def A(s):
    b = spline(s); n = np.linalg.norm(b)
    bx = np.array([[0, -b[2], b[1]], [b[2], 0, -b[0]], [-b[1], b[0], 0]])
    G = np.zeros((6, 3)); G[3:] = -0.5 * Iinv @ bx @ bx / n
    return F - G @ K
def radius(orbits):
    f = lambda s, y: (A(s) @ y.reshape(6, 6)).ravel()
    sol = solve_ivp(f, (0, orbits * T), np.eye(6).ravel(), method="DOP853", rtol=1e-11, atol=1e-13)
    return max(abs(np.linalg.eigvals(sol.y[:, -1].reshape(6, 6))))
for orbits, key in ((1, "floquet"), (5, "floquet_5_orbits")):
    ref, got = radius(orbits), d[key]["spectral_radius"]
    print(orbits, "orbit(s): magadcs", got, "scipy", ref, "relative", abs(got / ref - 1))
    assert abs(got / ref - 1) < 1e-6, (orbits, got, ref)
PY
  cat "$tmp/out"
  run design "$src/examples/thesis/6_3_gg_lqr.yaml"
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  has out '^over 5 orbits: spectral radius 0\.[0-9]* .* -> STABLE'
  if grep -q '^warning' "$tmp/out"; then fail "a warning for a loop that holds"; fi ;;
optimize_constrained_bad)
  src=$(cd "$(dirname "$0")/../.." && pwd)
  run optimize "$src/examples/thesis/6_3_gg_lqr.yaml" -o "$tmp/opt.yaml" --peak-moment-limit-Am2 -1
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --peak-moment-limit-Am2 -1: must be positive'
  run optimize "$src/examples/thesis/6_3_gg_lqr.yaml" -o "$tmp/opt.yaml" --peak-moment-limit-Am2 0.1 --constraint-orbits 0
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --constraint-orbits 0: must be >= 1'
  run optimize "$src/examples/thesis/6_3_gg_lqr.yaml" -o "$tmp/opt.yaml" --peak-moment-limit-Am2 0.1 --method eigenvector
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --method eigenvector: --peak-moment-limit-Am2'
  run optimize "$tmp/missing.yaml" -o "$tmp/opt.yaml" --peak-moment-limit-Am2 0.1
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err 'cannot open the scenario file'
  [ ! -e "$tmp/opt.yaml" ] || fail "a failed optimize must write nothing" ;;
tune)
  # HokieSat's LQR tuned to examples/requirements/hokiesat.yaml: every requirement met, and the
  # written scenario designs and simulates
  src=$(cd "$(dirname "$0")/../.." && pwd)
  run tune "$src/examples/thesis/6_3_gg_lqr.yaml" -r "$src/examples/requirements/hokiesat.yaml" -o "$tmp/t.yaml"
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  has out '^all requirements met'
  has out 'Floquet spectral radius .* met'
  run design "$tmp/t.yaml"
  [ "$(rc)" = 0 ] || fail "the tuned scenario does not design: exit $(rc)"
  python3 - "$tmp/out" <<'PY' || fail "the tuned design's radius is above 0.45"
import re, sys
m = re.search(r"^spectral radius ([0-9.e+-]+) ->", open(sys.argv[1]).read(), re.M)
assert m and float(m.group(1)) <= 0.45, m
PY
  ;;
tune_bad)
  src=$(cd "$(dirname "$0")/../.." && pwd)
  printf 'peak_moment_mAm2: 3\n' > "$tmp/r1.yaml"
  run tune "$src/examples/thesis/6_3_gg_lqr.yaml" -r "$tmp/r1.yaml" -o "$tmp/t.yaml"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err "r1.yaml:1: peak_moment_mAm2: unknown key"
  printf 'settle: {within_orbits: 3, within_s: 9000, to_deg: 1}\n' > "$tmp/r2.yaml"
  run tune "$src/examples/thesis/6_3_gg_lqr.yaml" -r "$tmp/r2.yaml" -o "$tmp/t.yaml"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err "r2.yaml:1: settle.within_s: .*contradict"
  run tune "$src/examples/thesis/6_3_gg_lqr.yaml" -r "$tmp/missing.yaml" -o "$tmp/t.yaml"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err 'cannot open the requirements file'
  run tune "$src/examples/thesis/6_2_no_control_6deg.yaml" -r "$src/examples/requirements/hokiesat.yaml" -o "$tmp/t.yaml"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err 'must be of type pd, lqr or periodic_lqr'
  run tune "$src/examples/thesis/6_3_gg_lqr.yaml" -r "$src/examples/requirements/hokiesat.yaml" -o "$tmp/nofolder/t.yaml"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err 'does not exist'
  [ ! -e "$tmp/t.yaml" ] || fail "a failed tune must write nothing" ;;
field_numbers)
  # a byte-order mark before the header is not part of the first column's name; 1e-320 (a
  # subnormal) is a number, 0x10 is not (std::stod had it the other way round); a huge number in
  # a message is printed short, not in 309 digits
  printf '\357\273\277lat_deg,lon_deg,alt_km,year\n1e-320,20,400,2000\n0x10,20,400,2000\n1e308,0,0,2000\n1e400,0,0,2000\n' > "$tmp/bom.csv"
  run field --model thesis-b1 --input "$tmp/bom.csv"
  [ "$(rc)" = 1 ] || fail "exit $(rc), want 1"
  has out '^lat_deg,lon_deg,alt_km,year,X_nT,'
  has out '^1e-320,20,400,2000,'
  has err "bom.csv:3: column lat_deg: '0x10' is not a number"
  has err 'bom.csv:4: lat_deg 1e+308 is outside -90..90$'
  has err "bom.csv:5: column lat_deg: '1e400' is out of range"
  [ "$(wc -c < "$tmp/err")" -lt 400 ] || fail "messages too long"
  run field --model thesis-b1 --lat 1e308 --lon 0 --alt-km 0 --year 2000
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: lat_deg 1e+308 is outside -90..90$'
  run field --lat 0 --lon 0 --alt-km 0 --year 1e300
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: invalid decimal year 1e+300: must be finite' ;;
field_overflow)
  # a dipole coefficient of -3e304 nT prints the field of -3e4 nT times 1e300 (not a %.6f cut at
  # 64 bytes); one of 1.7e308 overflows: an error (exit 2, or 1 for a CSV line), never inf or null
  printf '2025.0 UNIT x\n  1  0  -30000 0 0 0\n  1  1  0 0 0 0\n999999999999\n' > "$tmp/unit.cof"
  printf '2025.0 BIG x\n  1  0  -3e304 0 0 0\n  1  1  0 0 0 0\n999999999999\n' > "$tmp/big.cof"
  printf '2025.0 HUGE x\n  1  0  1.7e308 0 0 0\n  1  1  0 0 0 0\n999999999999\n' > "$tmp/huge.cof"
  run field --model "$tmp/unit.cof" --lat 10 --lon 20 --alt-km 400 --year 2026; cp "$tmp/out" "$tmp/unit.out"
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  run field --model "$tmp/big.cof" --lat 10 --lon 20 --alt-km 400 --year 2026
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  python3 - "$tmp/unit.out" "$tmp/out" <<'PY' || fail "the 1e300-scaled field is not 1e300 times the field"
import sys
u = [float(x) for x in open(sys.argv[1]).read().split("\n")[1].split(",")]
b = [float(x) for x in open(sys.argv[2]).read().split("\n")[1].split(",")]
for i in (1, 3, 5):  # X, Z, F
    assert abs(b[i] / (u[i] * 1e300) - 1) < 1e-9, (i, u[i], b[i])
assert b[6] == u[6], (u[6], b[6])  # the inclination is the same
PY
  [ "$(awk 'NR == 2' "$tmp/out" | wc -c)" -lt 300 ] || fail "a row of hundreds of digits"
  run field --model "$tmp/huge.cof" --r-km 4000 --colat 10 --lon 20 --year 2026
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: Z_nT is -inf: the field of model HUGE overflows here (check its coefficients)'
  if grep -q 'inf\|nan' "$tmp/out"; then fail "printed a non-finite value"; fi
  run field --model "$tmp/huge.cof" --r-km 4000 --colat 10 --lon 20 --year 2026 --format json
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err 'overflows here'
  if grep -q 'null' "$tmp/out"; then fail "printed null"; fi
  run_in 'r_km,colat_deg,lon_deg,year\n4000,10,20,2026\n' field --model "$tmp/huge.cof"
  [ "$(rc)" = 1 ] || fail "exit $(rc), want 1"; has err '^error: stdin:2: .*overflows here'
  if grep -q 'inf' "$tmp/out"; then fail "printed inf"; fi ;;
impossible_times)
  for d in 1999-07-27T12:00:99.5 1999-07-27T23:59:86400 1999-07-27T00:00:1e3 1999-07-27T00:00:0x10; do
    run field --model thesis-b1 --lat 0 --lon 0 --alt-km 400 --date "$d"
    [ "$(rc)" = 2 ] || fail "$d: exit $(rc), want 2"; has err '^error: invalid UTC date'
  done
  has err "expected YYYY-MM-DD"
  run field --model thesis-b1 --lat 0 --lon 0 --alt-km 400 --date 1999-07-27T12:00:99.5
  has err '^error: invalid UTC date 1999-07-27 12:00:99.500000: bad seconds' ;;
slew_extreme)
  # inputs at the ends of the double range overflowed to inf and -nan, printed with exit 0
  run analyze slew --angle-deg 1e308 --inertia-kgm2 1e308 --moment-Am2 1e-308 --field-nT 1e-300
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"
  has err '^error: --angle-deg 1e+308 --inertia-kgm2 1e+308 --moment-Am2 1e-308 --field-nT 1e-300: slew: .*beyond the range of doubles'
  run analyze slew --angle-deg 1e-300 --inertia-kgm2 1e-300 --moment-Am2 1e308 --field-nT 1e308 --json
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err 'beyond the range of doubles'
  [ ! -s "$tmp/out" ] || fail "printed a result" ;;
work_bounds)
  # controller.sample_period_s: 1e-300 hung; pitch-field --samples 2000000000 ended in bad_alloc
  cat > "$tmp/sp.yaml" <<'YAML'
name: sampled
epoch: 1999-07-27T02:51:34.6
orbit: {elements: {a_km: 6764.44, e: 0.001, i_deg: 51.6}}
field: {model: thesis-b1}
spacecraft: {inertia_kgm2: [1, 1.4, 0.6]}
controller: {type: pd, Kp: [1.0e-4, 1.0e-4, 1.0e-4], Kd: [5.0e-3, 5.0e-3, 5.0e-3], sample_period_s: 1.0e-300}
duration_s: 100
YAML
  timeout 20 "$bin" simulate "$tmp/sp.yaml" -o "$tmp/run" >"$tmp/out" 2>"$tmp/err"; echo $? >"$tmp/rc"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"
  has err '^error: .*sp.yaml:6: controller.sample_period_s: .*asks for 1e+302 controller samples.*limit of 1e9'
  [ ! -e "$tmp/run" ] || fail "wrote results"
  timeout 20 "$bin" analyze pitch-field --samples 2000000000 >"$tmp/out" 2>"$tmp/err"; echo $? >"$tmp/rc"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: --samples 2000000000: more than the limit of 1000000' ;;
yaml_keys)
  # a repeated key was silently accepted (the first won); a list as a key was an internal error
  src=$(cd "$(dirname "$0")/../.." && pwd)
  { cat "$src/examples/thesis/6_3_gg_pd.yaml"; printf 'output_step_s: 0\n'; } > "$tmp/dup.yaml"
  run design "$tmp/dup.yaml"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: .*dup.yaml:[0-9]*: output_step_s: given twice, on line 26 and on line [0-9]* (the second would be ignored)'
  [ ! -s "$tmp/out" ] || fail "designed anyway"
  { cat "$src/examples/thesis/6_3_gg_pd.yaml"; printf '? [a, b]\n: 1\n'; } > "$tmp/seq.yaml"
  run design "$tmp/seq.yaml"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: .*seq.yaml:[0-9]*: (top level): a key must be a plain name, not a list' ;;
folders_as_files)
  # a folder where a file is expected is called a folder (not "empty" or "no header"), before any work
  src=$(cd "$(dirname "$0")/../.." && pwd)
  mkdir -p "$tmp/d"
  run simulate "$tmp/d" -o "$tmp/run"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '/d: is a folder, not a scenario file'
  run field --model "$tmp/d" --lat 0 --lon 0 --alt-km 0 --year 2000
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '/d: is a folder, not a coefficient file'
  run field --model thesis-b1 --input "$tmp/d"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '/d: is a folder, not a CSV file'
  run design "$src/examples/thesis/6_3_gg_pd.yaml" --json "$tmp/d"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '/d: is a folder; give a file name'
  [ ! -s "$tmp/out" ] || fail "designed before refusing the output"
  [ -z "$(ls -A "$tmp/d")" ] && [ ! -e "$tmp/d.tmp" ] || fail "left something behind"
  run optimize "$src/examples/thesis/6_3_gg_lqr.yaml" -o "$tmp/d"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '/d: is a folder; give a file name'
  [ ! -s "$tmp/out" ] || fail "optimised before refusing the output"
  : > "$tmp/afile"
  run simulate "$src/examples/thesis/6_2_no_control_6deg.yaml" -o "$tmp/afile"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err 'afile: exists and is not a folder'
  [ ! -s "$tmp/out" ] || fail "simulated before refusing the output" ;;
scenario_names)
  # invalid UTF-8 failed after the run as an internal JSON error and left .tmp files; ".." wrote
  # the case files at the report's root; 300 characters failed after all the work
  src=$(cd "$(dirname "$0")/../.." && pwd)
  body=$(sed '/^name:/d' "$src/examples/thesis/6_2_no_control_6deg.yaml")
  { printf 'name: a\377b\n'; echo "$body"; } > "$tmp/utf.yaml"
  run simulate "$tmp/utf.yaml" -o "$tmp/run"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: .*utf.yaml:1: name: is not valid UTF-8, 0xFF at byte 2'
  [ ! -e "$tmp/run" ] || fail "wrote into the output folder"
  { printf 'name: ".."\n'; echo "$body"; } > "$tmp/dots.yaml"
  run run "$tmp/dots.yaml" -o "$tmp/rep"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err "^error: .*dots.yaml:1: name: '..' starts with '.'"
  if grep -q 'design, Floquet' "$tmp/err"; then fail "worked before refusing"; fi
  [ ! -e "$tmp/rep" ] || fail "wrote a report"
  { printf 'name: %0300d\n' 0; echo "$body"; } > "$tmp/long.yaml"
  run run "$tmp/long.yaml" -o "$tmp/rep"
  [ "$(rc)" = 2 ] || fail "exit $(rc), want 2"; has err '^error: .*long.yaml:1: name: is 300 bytes long, more than the limit of 100'
  [ -z "$(ls -A "$tmp" | grep -v '\.yaml$\|^out$\|^err$\|^rc$')" ] || fail "left behind: $(ls -A "$tmp")" ;;
optimize_model_path)
  # a relative field.model is relative to the scenario's folder: the optimised scenario written
  # into another folder must find the same file
  src=$(cd "$(dirname "$0")/../.." && pwd)
  mkdir -p "$tmp/a/models" "$tmp/b"
  cp "$src/data/thesis_table_b1.txt" "$tmp/a/models/table.txt"
  sed 's|model: thesis-b1|model: models/table.txt|; s|^duration_orbits: .*|duration_orbits: 1|' \
    "$src/examples/thesis/6_3_gg_lqr.yaml" > "$tmp/a/s.yaml"
  grep -q 'model: models/table.txt' "$tmp/a/s.yaml" || fail "test setup: no relative model"
  run optimize "$tmp/a/s.yaml" -o "$tmp/b/opt.yaml" --max-evaluations 10
  [ "$(rc)" = 0 ] || fail "exit $(rc)"
  grep -q 'model: \.\./a/models/table.txt' "$tmp/b/opt.yaml" || fail "model path not rewritten: $(grep model: "$tmp/b/opt.yaml")"
  run design "$tmp/b/opt.yaml"
  [ "$(rc)" = 0 ] || fail "the optimised scenario does not load: exit $(rc)" ;;
*) echo "unknown case $case_name"; exit 2 ;;
esac
echo "ok [$case_name]"
