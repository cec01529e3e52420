# A 1U CubeSat released from the ISS with a tip-off tumble of 10 deg/s per axis, detumbled
# through its flight hardware (docs/hardware_loop.md); it does not reach nadir pointing yet
# (below). B-dot on the magnetometer with the Avanzini-Giulietti gain, then the LQR pointing
# law, switched by the mode manager once the rate
# has stayed under 0.5 deg/s for 5 minutes. 0.05 A m^2 PWM-driven coils, a 1 Hz flight computer
# with a 0.1 s blanking window and a duty of 0.8. Drag (Harris-Priester at F10.7 = 150 sfu),
# solar radiation pressure and eclipses act at 420 km. A cube has no gravity-gradient stiffness,
# so the magnetic law alone must hold it: the LQR's weights are those whose loop is stable over
# the orbit (Floquet spectral radius 0.084 by magadcs design; the 3U's weights give 612 here),
# and it is weak against the drag at 420 km: the run detumbles in under an orbit but does not
# settle to 5 deg within 12 orbits (README, "Detumbling to nadir pointing through the flight
# hardware").
# Today (magadcs simulate, seed as below): B-dot detumbles it in 0.86 h; the LQR does not yet capture it: it ends
# 82.7 deg off after 12 orbits. modes.capture does not help here: at 420 km the drag torque of
# the 5 mm centre-of-mass offset is seven times what the capture law's stiffness gives at a
# radian (docs/control.md, section 7c). The example shows the detumble and the hand-over;
# pointing is the open work.
name: cubesat-1u-detumble
epoch: 2026-03-01T00:00:00
seed: 1
spacecraft:
  inertia_kgm2: [0.0018, 0.0017, 0.0016]
  residual_dipole_Am2: [0.0001, 0.0, -0.00005]
  max_moment_Am2: 0.05
  surface:
    box: {size_m: [0.1, 0.1, 0.1135], com_offset_m: [0.0, 0.0, 0.005], cd: 2.2, specular: 0.05, diffuse: 0.25}
orbit:
  elements: {a_km: 6798.137, e: 0.0005, i_deg: 51.6, raan_deg: 140.0, argp_deg: 0.0, nu_deg: 0.0}
  propagation: kepler
environment:
  atmosphere: {model: harris-priester, f107_sfu: 150, cos_exponent: 2}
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
    noise_nT_per_rtHz: 50
    bias_nT: [300, -200, 150]
    bias_walk_nT_per_rts: 0.5
    scale_factor: [0.002, -0.001, 0.0015]
    misalignment_deg: [0.5, -0.3, 0.4]
    quantum_nT: 13
    range_nT: 800000
    coil_coupling_nT_per_Am2: [[800, 50, 0], [30, 1200, 20], [0, 40, 600]]
  torquers:
    time_constant_s: 0.005
    pwm_levels: 255
    duty: 0.8
    blanking_s: 0.1
    drive: pwm
    resistance_ohm: 30
    turns_area_m2: 0.6             # N A_c: 0.05 A m^2 at 83 mA
modes:
  sample_period_s: 1.0
  rate: body_orbit
  detumble: {law: normalised, gain: avanzini_giulietti, filter_s: 1.0}
  pointing:
    type: lqr
    law: mapping
    Q: [1.0e-7, 1.0e-7, 1.0e-7, 1.0e-2, 1.0e-2, 1.0e-2]
  to_pointing: {below_degps: 0.5, hold_s: 300}
  to_detumble: {above_degps: 2.0}
integrator: {method: rk4, step_s: 1.0}
duration_orbits: 12
output_step_s: 10
settling: {angle_deg: 5.0, hold_s: 3000}
