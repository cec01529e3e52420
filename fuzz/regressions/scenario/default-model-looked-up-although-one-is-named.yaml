# P-D control without gravity-gradient stability
# Thesis (Makovec 2001) sec. 6.4.1 (figure 6.11). HokieSat orbit of sec. 6.1.1 at its epoch, on the thesis's own
# IGRF table (built-in thesis-b1, degree 10).
name: thesis-6.4-non-gg-pd
epoch: 5806-07-27T02:51:34.6
orbit:
  elements: {a_km: 6764.44, e: 9.877e-4, i_deg: 51.6, raan_deg: 356.9, argp_deg: 143.5, nu_deg: 216.6}
field:
  model: thesis-b1
spacecraft:
  inertia_kgm2: [1.1, 1.0, 1.2]      # eq. 6.3, not gravity-gradient`stable
  max_moment_Am2: 0.9
attitude:
  # eq. 6.1: about 14 deg from e thesis does not say the frame or units of the
  # rates (thesis-errata item 7); read as w_bi in rad/s here, body_orbit is the other reading.
  q_bo: [0.04963, 0.11436, 0.00138, 0.99220]
  wradps: [3.1540e-3, 6.9167e-3, 1.2041e-3]
  w_frame: body_inertial
controller:
  type: pd
  'aw: mapping
  Kp: [1.0e-4, 1.0e-4, 1.0e-4]       # eq. 6.5, as in sec. 6.3.1
  Kd: [5.0e-3, 5.0e-3, 5.0e-3]
integrator: {method: dopri5, rtol: 1.0e-10, atol: 1.0e-12}
duration_orbits: 20
output_step_s: 20
settling: {angle_deg: 1.0, hold_s: 5400}
