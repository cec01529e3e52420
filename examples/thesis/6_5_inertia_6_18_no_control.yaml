# The inertia of sec. 6.5 (eq. 6.18) without control
# Thesis (Makovec 2001) sec. 6.5. HokieSat orbit of sec. 6.1.1 at its epoch, on the thesis's own
# IGRF table (built-in thesis-b1, degree 10).
name: thesis-6.5-inertia-6.18-no-control
epoch: 1999-07-27T02:51:34.6
orbit:
  elements: {a_km: 6764.44, e: 9.877e-4, i_deg: 51.6, raan_deg: 356.9, argp_deg: 143.5, nu_deg: 216.6}
field:
  model: thesis-b1
spacecraft:
  inertia_kgm2: [1, 0.6, 1.4]        # eq. 6.18
attitude:
  # eq. 6.1: about 14 deg from nadir pointing. The thesis does not say the frame or units of the
  # rates (thesis-errata item 7); read as w_bi in rad/s here, body_orbit is the other reading.
  q_bo: [0.04963, 0.11436, 0.00138, 0.99220]
  w_radps: [3.1540e-3, 6.9167e-3, 1.2041e-3]
  w_frame: body_inertial
controller: {type: none}
integrator: {method: dopri5, rtol: 1.0e-10, atol: 1.0e-12}
duration_orbits: 5
output_step_s: 10
