# HokieSat's LQR (thesis sec. 6.3.2) acting on the attitude its flight software determines, not
# the truth: the sensor suite of thesis sec. 3.5 and App. A.3 and the multiplicative EKF of
# docs/determination.md, at the flight computer's 1 Hz. Compare with examples/thesis/6_3_gg_lqr.yaml
# (the same law on the true state).
#  - magnetometer: Honeywell HMC2003, +-2 G (200 000 nT) range; its noise and LSB as below
#  - Earth-and-Sun cameras: 67 deg field of view; one looks at the horizon ahead (70 deg from
#    nadir toward the velocity, where the limb crosses its view), one astern
#  - coarse Sun sensors: cosine detectors on the six faces (the solar panels)
#  - QRS11 rate gyros: +-10 deg/s range, with the bias, angle and rate random walks below
name: hokiesat-determination
epoch: 1999-07-27T02:51:34.6
orbit:
  elements: {a_km: 6764.44, e: 9.877e-4, i_deg: 51.6, raan_deg: 356.9, argp_deg: 143.5, nu_deg: 216.6}
field:
  model: thesis-b1
spacecraft:
  inertia_kgm2: [1, 1.4, 0.6]        # eq. 6.2
attitude:
  q_bo: [0.04963, 0.11436, 0.00138, 0.99220]   # eq. 6.1
  w_degps: [3.1540e-3, 6.9167e-3, 1.2041e-3]
  w_frame: body_orbit
controller:
  type: lqr
  law: mapping
  Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1]   # eq. 6.6
  R: [1, 1, 1]
  sample_period_s: 1
environment: {eclipses: conical}         # the Sun sensors and cameras are blind in umbra
hardware:
  magnetometer: {noise_nT_per_rtHz: 10, quantum_nT: 4, range_nT: 200000}
  camera: {boresight: [0.9397, 0, 0.3420], fov_deg: 67, sun_sigma_deg: 0.1, nadir_sigma_deg: 0.2}
  sun_sensors:
    noise_sigma: 0.01
    threshold: 0.05
    detectors:
      - {normal: [1, 0, 0]}
      - {normal: [-1, 0, 0]}
      - {normal: [0, 1, 0]}
      - {normal: [0, -1, 0]}
      - {normal: [0, 0, 1]}
      - {normal: [0, 0, -1]}
  gyro: {arw_deg_per_rth: 0.6, rrw_deg_per_h_per_rth: 2, bias_deg_per_h: [20, -15, 10], range_deg_per_s: 10}
  estimator:
    initial_error_deg: [3, -2, 4]
    attitude_sigma0_deg: 5
    bias_sigma0_deg_per_h: 30
seed: 1
integrator: {method: rk4, step_s: 1}
duration_orbits: 15
output_step_s: 20
settling: {angle_deg: 1.0, hold_s: 5400}
