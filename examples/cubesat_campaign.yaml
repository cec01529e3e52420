# A Monte Carlo campaign on the 3U CubeSat of examples/cubesat_wmm2025.yaml (LQR at 1 Hz on
# WMM-2025, 500 km sun-synchronous, 0.2 A m^2 torquers): the controller designed once on this
# nominal and flown on each run's dispersed truth for 15 orbits (docs/campaign.md, the worked
# campaign):
#   magadcs campaign examples/cubesat_campaign.yaml -n 500 -o out/cubesat
#   magadcs campaign report out/cubesat
name: cubesat-3u-campaign
epoch: 2026-03-01T00:00:00
spacecraft:
  inertia_kgm2: [[0.035, 0.0002, 0.0], [0.0002, 0.034, 0.0001], [0.0, 0.0001, 0.007]]
  residual_dipole_Am2: [0.0002, 0.0, -0.0001]   # a magnetically clean build
  max_moment_Am2: 0.2
orbit:
  elements: {a_km: 6878.137, e: 0.001, i_deg: 97.4, raan_deg: 45.0, argp_deg: 0.0, nu_deg: 0.0}
  j2: true
field:
  model: wmm-2025
attitude:
  q_bo: [0.0616, 0.0436, 0.0218, 0.9969]
  w_radps: [0.0002, -0.0001, 0.00015]
  w_frame: body_orbit
controller:
  type: lqr
  law: mapping
  Q: [3.0e-3, 3.0e-3, 3.0e-3, 1, 1, 1]   # on roll, pitch, yaw of the principal axes and their rates
  sample_period_s: 1.0
integrator: {method: rk4, step_s: 0.5}
duration_orbits: 15
output_step_s: 60
settling: {angle_deg: 2.0, hold_s: 3000}
dispersions:
  seed: 3
  spacecraft.inertia_kgm2: {moment_sd_rel: 0.05, axis_sd_deg: 1}     # 5 % moments, 1 deg axes
  spacecraft.residual_dipole_Am2: {normal: {sd: 0.0005}}             # A m^2 per axis about the nominal
  attitude.q_bo: {rotation_deg: 10}                                  # 10 deg from the nominal, any axis
  attitude.w_radps: {normal: {sd: 2.0e-4}}                           # about the nominal, per axis
  epoch: {offset_s: {uniform: {lo: 0, hi: 86400}}}                   # any time of the day
  orbit.elements.nu_deg: {uniform: {lo: 0, hi: 360}}                 # anywhere on the orbit
