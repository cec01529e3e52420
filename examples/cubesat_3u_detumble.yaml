# A 3U CubeSat from a tip-off tumble of 10 deg/s per axis to nadir pointing, through its flight
# hardware (docs/hardware_loop.md): B-dot detumbling on a noisy, biased magnetometer with the
# Avanzini-Giulietti gain, then LQR pointing, with a mode manager that switches once the rate
# has stayed under 0.5 deg/s for 5 minutes. The flight computer runs at 1 Hz: coils off for a
# 0.1 s blanking window, the magnetometer read, then the PWM duty applied for 80 % of the rest
# of the second. Drag (Harris-Priester, F10.7 = 150 sfu), solar radiation pressure, eclipses
# and a residual dipole act throughout, in a 600 km near-polar orbit.
# Today (magadcs simulate, seed as below): B-dot detumbles it in 2.9 h; the LQR does not yet capture it: it ends
# 25.6 deg off after 12 orbits (a capture law is missing: docs/hardware_loop.md
# section 8). The example shows the detumble and the hand-over; pointing is the open work.
name: cubesat-3u-detumble
epoch: 2026-03-01T00:00:00
seed: 2026
spacecraft:
  inertia_kgm2: [[0.035, 0.0002, 0.0], [0.0002, 0.034, 0.0001], [0.0, 0.0001, 0.007]]
  residual_dipole_Am2: [0.0002, 0.0, -0.0001]
  max_moment_Am2: 0.2
  surface:
    box: {size_m: [0.1, 0.1, 0.34], com_offset_m: [0.0, 0.0, 0.01], cd: 2.2, specular: 0.05, diffuse: 0.25}
orbit:
  elements: {a_km: 6978.137, e: 0.001, i_deg: 97.4, raan_deg: 45.0, argp_deg: 0.0, nu_deg: 0.0}
  propagation: kepler
environment:
  atmosphere: {model: harris-priester, f107_sfu: 150, cos_exponent: 6}
  srp: true
  eclipses: conical
field:
  model: wmm-2025
attitude:
  q_bo: [0.3, -0.5, 0.4, 0.7071]
  w_degps: [10, -10, 10]
  w_frame: body_inertial
hardware:
  magnetometer:
    noise_nT_per_rtHz: 50          # a MEMS magneto-resistive sensor
    bias_nT: [300, -200, 150]
    bias_walk_nT_per_rts: 0.5
    scale_factor: [0.002, -0.001, 0.0015]
    misalignment_deg: [0.5, -0.3, 0.4]
    quantum_nT: 13
    range_nT: 800000
    coil_coupling_nT_per_Am2: [[800, 50, 0], [30, 1200, 20], [0, 40, 600]]
  torquers:
    time_constant_s: 0.01
    pwm_levels: 255
    duty: 0.8
    blanking_s: 0.1
    drive: pwm
    resistance_ohm: 40
    turns_area_m2: 2.5             # N A_c: 0.2 A m^2 at 80 mA
modes:
  sample_period_s: 1.0
  rate: body_orbit
  detumble: {law: normalised, gain: avanzini_giulietti, filter_s: 1.0}
  pointing:
    type: lqr
    law: mapping
    Q: [3.0e-3, 3.0e-3, 3.0e-3, 1, 1, 1]
  to_pointing: {below_degps: 0.5, hold_s: 300}
  to_detumble: {above_degps: 2.0}
integrator: {method: rk4, step_s: 1.0}
duration_orbits: 12
output_step_s: 10
settling: {angle_deg: 5.0, hold_s: 3000}
