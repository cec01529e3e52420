# A present-day 3U CubeSat in a 500 km sun-synchronous orbit on WMM-2025: P-D magnetic control
# from 10 deg and a gentle tumble, with 0.2 A m^2 magnetorquers sampled at 1 Hz.
name: cubesat-3u-wmm2025
epoch: 2026-03-01T00:00:00
spacecraft:
  inertia_kgm2: [[0.035, 0.0002, 0.0], [0.0002, 0.034, 0.0001], [0.0, 0.0001, 0.007]]
  residual_dipole_Am2: [0.002, 0.0, -0.001]
  max_moment_Am2: 0.2
orbit:
  elements: {a_km: 6878.137, e: 0.001, i_deg: 97.4, raan_deg: 45.0, argp_deg: 0.0, nu_deg: 0.0}
  j2: true
field:
  model: wmm-2025
attitude:
  q_bo: [0.0616, 0.0436, 0.0218, 0.9969]
  w_radps: [0.002, -0.001, 0.0015]
  w_frame: body_orbit
controller:
  type: pd
  law: projection
  Kp: [2.0e-6, 2.0e-6, 4.0e-7]       # N m / rad
  Kd: [4.0e-4, 4.0e-4, 8.0e-5]       # N m s / rad
  sample_period_s: 1.0
integrator: {method: rk4, step_s: 0.5}
duration_orbits: 15
output_step_s: 30
settling: {angle_deg: 2.0, hold_s: 3000}
