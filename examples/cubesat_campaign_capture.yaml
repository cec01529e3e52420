# The campaign of examples/cubesat_campaign.yaml (the same 3U, orbit and dispersions: 5 % moments,
# 1 deg axes, a residual dipole of 5e-4 A m^2 per axis, 10 deg from nadir, any time of day, any
# point of the orbit) flown with the laws of docs/control.md sections 7c-7e in place of the LQR:
# the capture mode's scaled P-D with integral action (T_i = 2 orbits) from the start, with the
# flight software's estimate of the residual dipole cancelled. Settling is judged at 5 deg held
# for 3000 s (issue 26's bar).
#   magadcs campaign examples/cubesat_campaign_capture.yaml -n 500 -o out/cubesat-capture
#   magadcs campaign report out/cubesat-capture
# Its 500 runs (docs/control.md, section 7e): 440 settle (88 %), 482 end within 5 deg, 369 within
# 2 deg (the LQR of the other example: 21 of its first 100 settle at this bar). Issue 26 asks for
# 99 %: not reached.
name: cubesat-3u-campaign-capture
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
hardware:
  dipole_estimator: {}                    # least squares from the first 5400 s under 1 deg/s
modes:
  sample_period_s: 1.0
  start: capture
  detumble: {law: normalised, gain: avanzini_giulietti}
  to_capture: {below_degps: 0.5, hold_s: 300}
  capture: {type: scaled_pd, integral_orbits: 2}
  to_pointing: {below_deg: 2, hold_s: 86400}   # no hand-over within the 15 orbits: capture points
  pointing: {type: pd, law: projection, Kp: [5.79e-7, 5.79e-7, 5.79e-7], Kd: [3.49e-4, 3.49e-4, 3.49e-4]}
  back_to_capture: {above_deg: 10}
  to_detumble: {above_degps: 2.0}
integrator: {method: rk4, step_s: 0.5}
duration_orbits: 15
output_step_s: 60
settling: {angle_deg: 5.0, hold_s: 3000}
dispersions:
  seed: 3
  spacecraft.inertia_kgm2: {moment_sd_rel: 0.05, axis_sd_deg: 1}     # 5 % moments, 1 deg axes
  spacecraft.residual_dipole_Am2: {normal: {sd: 0.0005}}             # A m^2 per axis about the nominal
  attitude.q_bo: {rotation_deg: 10}                                  # 10 deg from the nominal, any axis
  attitude.w_radps: {normal: {sd: 2.0e-4}}                           # about the nominal, per axis
  epoch: {offset_s: {uniform: {lo: 0, hi: 86400}}}                   # any time of the day
  orbit.elements.nu_deg: {uniform: {lo: 0, hi: 360}}                 # anywhere on the orbit
