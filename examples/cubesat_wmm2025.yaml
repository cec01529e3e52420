# A present-day 3U CubeSat in a 500 km sun-synchronous orbit on WMM-2025, after detumbling: LQR
# magnetic control from 16 deg and a slow residual rate, with 0.2 A m^2 magnetorquers sampled
# at 1 Hz. The inertia has products of inertia: its principal axes are turned 10.9 deg about z
# from the body axes, and the controller holds the principal axes on the orbital axes (the
# orbit-pointing equilibrium nearest the body axes, docs/control.md). The pointing error is
# reported from that equilibrium and, separately, of the body axes.
name: cubesat-3u-wmm2025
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
output_step_s: 30
settling: {angle_deg: 2.0, hold_s: 3000}
