# The 3U CubeSat of examples/cubesat_wmm2025.yaml (LQR at 1 Hz on WMM-2025, 500 km
# sun-synchronous) flying on its own attitude estimate, from the sensors such a CubeSat carries:
#  - a three-axis magnetoresistive magnetometer (a few nT/sqrt(Hz), 10 nT LSB, +-100 000 nT)
#  - coarse Sun sensors: photodiodes on the six faces (2 % noise)
#  - MEMS rate gyros (0.3 deg/sqrt(h), a 50 deg/h turn-on bias, +-250 deg/s)
# and the multiplicative EKF of docs/determination.md. Eclipses (conical) blind the Sun sensors.
name: cubesat-3u-determination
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
environment: {eclipses: conical}
hardware:
  magnetometer: {noise_nT_per_rtHz: 5, quantum_nT: 10, range_nT: 100000}
  sun_sensors:
    noise_sigma: 0.02
    detectors:
      - {normal: [1, 0, 0]}
      - {normal: [-1, 0, 0]}
      - {normal: [0, 1, 0]}
      - {normal: [0, -1, 0]}
      - {normal: [0, 0, 1]}
      - {normal: [0, 0, -1]}
  gyro: {arw_deg_per_rth: 0.3, rrw_deg_per_h_per_rth: 5, bias_deg_per_h: [50, -30, 40], range_deg_per_s: 250}
  estimator:
    initial_error_deg: [5, -5, 3]
    attitude_sigma0_deg: 10
    bias_sigma0_deg_per_h: 100
seed: 3
