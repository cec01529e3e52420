# A 3U CubeSat from a tip-off tumble of 10 deg/s per axis to nadir pointing, through its flight
# hardware (docs/hardware_loop.md): B-dot detumbling on a noisy, biased magnetometer with the
# Avanzini-Giulietti gain; once the rate has stayed under 0.5 deg/s for 5 minutes, capture by
# Lovera & Astolfi's scaled P-D (designed by magadcs at twice the mean motion: docs/control.md,
# "Capture") from whatever attitude detumbling left; once within 10 deg for 10 minutes, pointing
# by a stiffer P-D (the same formula at three times the mean motion, damping 1). The flight
# computer runs at 1 Hz: coils off for a 0.1 s blanking window, the magnetometer read, then the
# PWM duty (255 steps, error feedback: docs/hardware_loop.md) applied for 80 % of the rest of
# the second. Drag (Harris-Priester, F10.7 = 150 sfu), solar radiation pressure, eclipses and a
# residual dipole act throughout, in a 600 km near-polar orbit.
# magadcs simulate (seed as below): detumbled in 2.9 h (10 440 s), captured, pointing from
# 7.6 h on, 4.2 deg off after 12 orbits (2 mode changes). Seeds 1-16: 16 within 5 deg at the
# end (4.1 to 4.3 deg), each with 2 mode changes (tests/sim/test_capture_examples.cpp). Not yet
# settled: over the last two orbits the error swings between 0.8 and 10 deg with the drag and
# SRP torques (docs/control.md, section 7c).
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
    quantisation: error_feedback
    drive: pwm
    resistance_ohm: 40
    turns_area_m2: 2.5             # N A_c: 0.2 A m^2 at 80 mA
modes:
  sample_period_s: 1.0
  rate: body_orbit
  detumble: {law: normalised, gain: avanzini_giulietti, filter_s: 1.0}
  to_capture: {below_degps: 0.5, hold_s: 300}
  capture: {type: scaled_pd}         # bandwidth 2 n, damping 1.5 (docs/control.md)
  to_pointing: {below_deg: 10, hold_s: 600}
  pointing:
    type: pd
    law: projection
    Kp: [5.54e-7, 5.54e-7, 5.54e-7]  # N m/rad: J_max (3 n)^2 / (2/3)
    Kd: [3.41e-4, 3.41e-4, 3.41e-4]  # N m s/rad: 2 (1.0) (3 n) J_max / (2/3)
  back_to_capture: {above_deg: 30}
  to_detumble: {above_degps: 2.0}
integrator: {method: rk4, step_s: 1.0}
duration_orbits: 12
output_step_s: 10
settling: {angle_deg: 5.0, hold_s: 3000}
