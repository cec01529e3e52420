# LQR of the inertia of sec. 6.5 (eq. 6.18) with the Nelder-Mead Q2 of sec. 6.5.2 (gains eq. 6.21)
# Thesis (Makovec 2001) sec. 6.5.2, figure 6.24. HokieSat orbit of sec. 6.1.1 at its epoch on the
# thesis's own IGRF table (built-in thesis-b1, degree 10), physical conventions.
# The case where one orbit of Floquet analysis misleads: the loop is stable over the first orbit
# (spectral radius 0.675) but grows over five (65.7), because the field does not repeat with the
# orbit; `magadcs design` warns. `orbits: 5` (G-bar over five orbits) gives a gain that holds
# (docs/thesis.md, 6.5.2).
name: thesis-6.5.2-i618-q2-lqr
epoch: 1999-07-27T02:51:34.6
orbit:
  elements: {a_km: 6764.44, e: 9.877e-4, i_deg: 51.6, raan_deg: 356.9, argp_deg: 143.5, nu_deg: 216.6}
field:
  model: thesis-b1
spacecraft:
  inertia_kgm2: [1, 0.6, 1.4]        # eq. 6.18
attitude:
  # eq. 6.1, rates read as w_bo in deg/s (thesis-errata item 7)
  q_bo: [0.04963, 0.11436, 0.00138, 0.99220]
  w_degps: [3.1540e-3, 6.9167e-3, 1.2041e-3]
  w_frame: body_orbit
controller:
  type: lqr
  law: mapping                       # eq. 5.4 with the sign of eq. 5.5 (thesis-errata item 2)
  Q: [0.0327, 1.7620, 1.1213, 1.5065, 0.8573, 1.1942]   # Q2 of sec. 6.5.2 (diagonal)
  R: [1, 1, 1]
integrator: {method: dopri5, rtol: 1.0e-10, atol: 1.0e-12}
duration_orbits: 20
output_step_s: 20
settling: {angle_deg: 1.0, hold_s: 5400}
