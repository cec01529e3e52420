# A Monte Carlo campaign on HokieSat (thesis sec. 6.1, the LQR of sec. 6.3.2): one day per run on
# the tilted dipole of the thesis's field table, RK4 at 1 s, the controller designed once on this
# nominal scenario and flown on each run's dispersed truth (docs/campaign.md):
#   magadcs campaign examples/hokiesat_campaign.yaml -n 1000 -o out/hokiesat-campaign
# bench/bench_campaign.cpp times it (docs/PERFORMANCE.md, "Campaigns").
name: hokiesat-campaign
epoch: 1999-07-27T02:51:34.6
orbit:
  elements: {a_km: 6764.44, e: 9.877e-4, i_deg: 51.6, raan_deg: 356.9, argp_deg: 143.5, nu_deg: 216.6}
field:
  model: thesis-b1
  kind: tilted_dipole
spacecraft:
  inertia_kgm2: [1, 1.4, 0.6]
  residual_dipole_Am2: [0, 0, 0]
  max_moment_Am2: 0.9
attitude:
  q_bo: [0.04963, 0.11436, 0.00138, 0.99220]
  w_degps: [3.1540e-3, 6.9167e-3, 1.2041e-3]
  w_frame: body_orbit
controller:
  type: lqr
  law: mapping
  Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1]
  R: [1, 1, 1]
integrator: {method: rk4, step_s: 1}
duration_s: 86400
output_step_s: 60
settling: {angle_deg: 2.0, hold_s: 5400}
dispersions:
  seed: 2001
  spacecraft.inertia_kgm2: {moment_sd_rel: 0.05, axis_sd_deg: 1}   # 5 % moments, 1 deg axes
  spacecraft.residual_dipole_Am2: {normal: {sd: 0.001}}            # A m^2 per axis
  attitude.q_bo: {rotation_deg: 10}                                # the nominal turned by 10 deg
  attitude.w_degps: {normal: {sd: 0.01}}                           # deg/s per axis about the nominal
  epoch: {offset_s: {uniform: {lo: 0, hi: 86400}}}                 # any time of the day
  orbit.elements.nu_deg: {uniform: {lo: 0, hi: 360}}               # anywhere on the orbit
