#!/bin/sh
# Mutation check (docs/robustness.md, "Mutation check"): for each layer, a deliberate slip in the
# library's source (a sign, a transpose, a factor of 2, an off-by-one in an index) is made, the
# tests are rebuilt and run, the tests that fail are recorded, and the slip is reverted.
#
#   tools/mutation_check.sh [SOURCE_DIR [BUILD_DIR [ID...]]]
#
# SOURCE_DIR (default: this checkout) must be configured in BUILD_DIR (default:
# SOURCE_DIR/build/mut) with -DMAGADCS_BUILD_TESTS=ON (-DMAGADCS_LTO=OFF keeps each rebuild to
# one translation unit and a plain link). Each slip is an exact text replacement that must match
# once; the file is restored from a copy afterwards (and checked against git where SOURCE_DIR is
# a git checkout), also when the script is interrupted. Prints one line per slip:
#   ID | layer | file:function | slip | tests that failed (or NOT CAUGHT)
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
src=${1:-$here}; build=${2:-$src/build/mut}; shift 2 2>/dev/null || shift $#
only="$*"
py=/usr/bin/python3
log=$build/mutation_logs; mkdir -p "$log"

# ID @ layer @ file @ function @ slip @ old text @ new text @ gtest filter (or -) @ ctest regex (cli cases, or -)
table() {
cat <<'TABLE'
T1@time@src/time/epoch.cpp@days_in_year@leap-year rule inverted for centuries (% 100 != 0 -> == 0)@year % 100 != 0@year % 100 == 0@DecimalYear*:Epoch*:Sidereal*:JulianDate*:WmmReference*:FieldModel*:Sun*@-
F2@field@src/field/geodesy.cpp@geodetic_to_ecef@the (1 - e^2) factor of z dropped (a sphere's z)@(N * b2 / a2 + p.height_m) * sl@(N + p.height_m) * sl@FieldModel*:WmmReference*:IgrfReference*:GmtPeer*:IndependentPolynomialReference*:Atmosphere*:Surface*@-
O1@orbit@src/orbit/orbital_frame.cpp@R_oi@sign: o2 = +h/h (the orbit normal, not its negative)@const Eigen::Vector3d o2 = -p.h / p.hn;@const Eigen::Vector3d o2 = p.h / p.hn;@OrbitalFrame*:OrbitElements*:KeplerOrbit*:Propagator*:Equilibrium*:LinearModel*:ScipyReference*@-
E1@env@src/env/sun.cpp@sun_position_eci_m@transpose: GCRS -> of-date precession applied backwards@return pmat06(t) * sun_gcrs(t).r_m;@return pmat06(t).transpose() * sun_gcrs(t).r_m;@Sun*:Shadow*:Disturbances*:Plate*@-
A1@attitude@src/attitude/dynamics.cpp@angular_acceleration@sign of the gyroscopic term of the first Euler equation@return {((d.y() - d.z()) * w.y() * w.z() + g.x()) * inv.x(),@return {((d.z() - d.y()) * w.y() * w.z() + g.x()) * inv.x(),@Dynamics*:Inertia*:Equilibrium*:ScipyReference*:Simulator*@-
C1@control@src/control/lqr.cpp@quaternion_state@factor 2 on the rate state (x = [q; 2 q-dot], thesis-errata item 4)@x.tail<3>() = quaternion_rate(q, w_bo).head<3>();@x.tail<3>() = 2.0 * quaternion_rate(q, w_bo).head<3>();@Actuation*:PdLaw*:SampledControl*:LinearModel*:PeriodicLqr*:ThesisCases.LqrGravityGradient@-
D1@design@src/design/linear_model.cpp@LinearModel (input matrix scale)@factor 2: the 1/2 of the quaternion form (thesis-errata item 4) dropped@if (opt_.form == StateForm::quaternion) scale *= 0.5;@if (opt_.form == StateForm::quaternion) scale *= 1.0;@LinearModel*:FullInertia*:ThesisCases.CompatibilityGainsMatchPrinted@-
S1@sim@include/magadcs/sim/parts/gravity_gradient.hpp@GravityGradient::add_torque@factor: 2 mu/r^3 instead of 3 (eq. 3.43)@const double k = 3.0 * o.mu_r3;@const double k = 2.0 * o.mu_r3;@Simulator*:ScipyReference*:Disturbances*@-
H1@hardware@src/hardware/coil.cpp@size_coil@factor 2 in the turns of eq. A.6@d.turns_exact = 4.0 * moment_Am2@d.turns_exact = 2.0 * moment_Am2@Coil*@cli.coil_table_a2
I2@io@src/io/results.cpp@history_csv@index: the quaternion columns rotated by one (q2 q3 q4 q1)@for (int i = 0; i < 4; ++i) put(o, q[i]);@for (int i = 0; i < 4; ++i) put(o, q[(i + 1) % 4]);@Results*:Scenario*@cli.simulate
L2@cli@apps/magadcs/field_eval.hpp@Evaluator::evaluate (ECI frame)@sign: ECEF -> ECI by -GMST@B = field::ecef_to_eci(B, ep.gmst_rad());@B = field::ecef_to_eci(B, -ep.gmst_rad());@-@cli\.(single_point|json|frames|bad_line)
T2@time@src/time/epoch.cpp@Epoch::plus_seconds@factor 2: seconds / 43200 days@jd2_ + seconds / 86400.0}@jd2_ + seconds / 43200.0}@Epoch*:DecimalYear*:JulianDate*:Sidereal*:Sun*:Sgp4*:TleOrbit*:KeplerTrack*:Simulator*@-
F1@field@src/field/model.cpp@FieldModel (Legendre recursion coefficients)@off-by-one: (n-1)(n-1) -> n(n-1) in the second recursion factor@std::sqrt(double((n - 1) * (n - 1) - m * m)) / d@std::sqrt(double(n * (n - 1) - m * m)) / d@FieldModel*:WmmReference*:IgrfReference*:GmtPeer*:IndependentPolynomialReference*:ThesisTable*:Truncation*:Builtins*@-
O2@orbit@src/orbit/elements.cpp@to_state@sign: r = p / (1 - e cos nu)@const double r = p / (1.0 + el.e * std::cos(el.nu_rad));@const double r = p / (1.0 - el.e * std::cos(el.nu_rad));@OrbitElements*:OrbitBadInput*:KeplerOrbit*:KeplerSolver*:Propagator*:KeplerTrack*@-
E2@env@src/env/atmosphere.cpp@HarrisPriester::density_kgpm3@factor 2: cos^n(psi/2) weight taken as cos^(2n)@w = std::pow(c2, 0.5 * options_.cos_exponent);@w = std::pow(c2, options_.cos_exponent);@Atmosphere*:Disturbances*@-
A2@attitude@src/attitude/quaternion.cpp@operator*(Quaternion, Quaternion)@sign: + a x b (the product in the other order)@const Eigen::Vector3d v = a.scalar() * bv + b.scalar() * av - av.cross(bv);@const Eigen::Vector3d v = a.scalar() * bv + b.scalar() * av + av.cross(bv);@Quaternion*:Euler123*:Dynamics*:Equilibrium*:FullInertia*:Simulator*@-
C2@control@src/control/periodic_lqr.cpp@GainTable::at@off-by-one: the second Catmull-Rom tangent from node i+1, not i+2@const Gain m2 = 0.5 * (node(i + 2) - p1);@const Gain m2 = 0.5 * (node(i + 1) - p1);@GainTable*:PeriodicLqr*@-
D2@design@src/design/floquet.cpp@floquet@index: the spectral radius from the last multiplier, not the first (largest)@r.spectral_radius = std::abs(r.multipliers(0));@r.spectral_radius = std::abs(r.multipliers(5));@Floquet*@-
S2@sim@include/magadcs/sim/parts/rigid_body.hpp@quaternion kinematics (eq. 3.42)@sign of one term of dq2/dt@d[1] = 0.5 * (q3 * w1 + q4 * w2 - q1 * w3);@d[1] = 0.5 * (q3 * w1 + q4 * w2 + q1 * w3);@Simulator*:ScipyReference*@-
H2@hardware@src/hardware/analysis.cpp@slew@factor 2: peak rate alpha t instead of alpha t / 2@s.peak_rate_radps = s.accel_radps2 * 0.5 * s.time_s;@s.peak_rate_radps = s.accel_radps2 * s.time_s;@SlewTime*:GgStability*:PitchField*@cli.slew
I1@io@src/io/scenario.cpp@parse_scenario (orbit.elements)@unit: raan_deg taken as radians@"raan_deg", 0.0) * kDeg,@"raan_deg", 0.0),@Scenario*:TleOrbit*:Results*@-
R1@reproduce@src/reproduce/thesis.cpp@thesis_cases (case 6.3.1)@factor 10: the P-D rate gain of eq. 6.5, Kd = 5e-3 -> 5e-4@c.Kd = 5e-3 * Eigen::Matrix3d::Identity();@c.Kd = 5e-4 * Eigen::Matrix3d::Identity();@ThesisCases*:Thesis*@-
L1@cli@apps/magadcs/field_eval.hpp@Evaluator::evaluate (geocentric NED)@sign: X = +B_theta@e = field::elements_from_ned(-s.theta_T, s.phi_T, -s.r_T);@e = field::elements_from_ned(s.theta_T, s.phi_T, -s.r_T);@-@cli\.(single_point|json|frames|bad_line)
TABLE
}

# The source is restored with its own time stamp and, where the slip's file is a translation unit,
# its object from before the slip is put back (newer than the library it goes into, so that the
# next build relinks without recompiling); a header is restored and touched, and its includers
# recompile. Without either, the build would keep the slip: the copy is older than the object
# compiled from it.
object_of() {  # the object file of a source of the library or of the command line
  case $1 in
    src/*.cpp) echo "$build/src/CMakeFiles/magadcs.dir/${1#src/}.o" ;;
    apps/magadcs/*.cpp) echo "$build/apps/magadcs/CMakeFiles/magadcs_cli.dir/${1#apps/magadcs/}.o" ;;
  esac
}
restore() {
  if [ -n "${cur:-}" ] && [ -f "$cur.mutation-orig" ]; then
    mv "$cur.mutation-orig" "$cur"
    if [ -n "${obj:-}" ] && [ -f "$obj.mutation-orig" ]; then mv "$obj.mutation-orig" "$obj" && touch "$obj"; else touch "$cur"; fi
  fi
  cur=; obj=
}

# The tests that fail without any slip (a reference file absent, say) are not counted as catches.
failing() {  # failing FILTER CLI_REGEX LOGNAME: the names of the failing gtest tests and cli cases
  if [ "$1" != - ]; then
    nice -n 15 "$build/tests/magadcs_tests" --gtest_filter="$1" --gtest_brief=1 >"$log/$3.gtest" 2>&1 </dev/null
    grc=$?
    names=$(grep '^\[  FAILED  \] [A-Za-z0-9_]*\.[A-Za-z0-9_/]*' "$log/$3.gtest" | sed 's/^\[  FAILED  \] \([^ ,]*\).*/\1/' | sort -u)
    [ -n "$names" ] || [ $grc = 0 ] || names="(the-test-binary-exited-$grc)"
    echo "$names"
  fi
  if [ "$2" != - ]; then
    nice -n 15 ctest --test-dir "$build" -R "^$2\$" -j2 >"$log/$3.ctest" 2>&1 </dev/null
    grep -o '[0-9]* - cli\.[a-z_0-9]* (Failed)' "$log/$3.ctest" | sed 's/.* - \(cli\.[a-z_0-9]*\).*/\1/'
  fi
}
trap 'restore; exit 130' INT TERM
trap restore EXIT

table >"$log/table"
nice -n 15 cmake --build "$build" --target magadcs_tests magadcs_cli -j2 >"$log/baseline.build" 2>&1 </dev/null ||
  { echo "the unmutated build fails: $log/baseline.build" >&2; exit 1; }
all_filters=$(cut -d@ -f8 "$log/table" | grep -v -x -- - | tr '\n' ':')
all_cli=$(cut -d@ -f9 "$log/table" | grep -v -x -- - | tr '\n' '|')
failing "${all_filters%:}" "(${all_cli%|})" baseline | grep . >"$log/baseline"
echo "baseline (failing without a slip, not counted): $(tr '\n' ' ' <"$log/baseline")"
while IFS='@' read -r id layer file func slip old new filter cli; do
  [ -z "$only" ] || case " $only " in *" $id "*) ;; *) continue ;; esac
  cur=$src/$file
  cp -p "$cur" "$cur.mutation-orig"
  obj=$(object_of "$file")
  if [ -n "$obj" ] && [ -f "$obj" ]; then cp -p "$obj" "$obj.mutation-orig"; else obj=; fi
  if ! $py - "$cur" "$old" "$new" <<'PY'
import sys
path, old, new = sys.argv[1:4]
s = open(path).read()
if s.count(old) != 1:
    sys.exit(f"{path}: the text to replace occurs {s.count(old)} times: {old}")
open(path, "w").write(s.replace(old, new))
PY
  then restore; echo "$id | $layer | $file:$func | $slip | SETUP FAILED"; continue; fi
  caught=
  targets=
  [ "$filter" = - ] || targets="magadcs_tests"
  [ "$cli" = - ] || targets="$targets magadcs_cli"
  if ! nice -n 15 cmake --build "$build" --target $targets -j2 >"$log/$id.build" 2>&1 </dev/null; then
    caught="(does not compile)"
  else
    caught=$(failing "$filter" "$cli" "$id" | grep -v -x -F -f "$log/baseline" | tr '\n' ' ')
  fi
  restore
  if [ -d "$src/.git" ] || git -C "$src" rev-parse --git-dir >/dev/null 2>&1; then
    git -C "$src" diff --quiet -- "$file" || { echo "$id: $file differs from git after the revert" >&2; exit 1; }
  fi
  echo "$id | $layer | $file:$func | $slip | ${caught:-NOT CAUGHT}"
done <"$log/table"
# leave the build matching the unmutated source
nice -n 15 cmake --build "$build" --target magadcs_tests magadcs_cli -j2 >"$log/final.build" 2>&1 ||
  echo "the final rebuild failed: $log/final.build" >&2
