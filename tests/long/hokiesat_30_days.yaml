# The long run (issue "Hardening", Long runs): HokieSat under the LQR of thesis sec. 6.3.2
# (examples/thesis/6_3_gg_lqr.yaml) for 30 days with every disturbance on: a residual dipole,
# drag in the Harris-Priester atmosphere at high solar activity, solar radiation pressure and
# conical eclipses, on HokieSat's hexagonal prism (thesis sec. 6.1: 18 in across the corners,
# 13 in tall; hexagon axis along body z) with its centre of mass 1 cm off along x and 0.5 cm
# along z. tests/long/long_run_test.py runs it; duration_s is rewritten there for the 1-day run.
name: hokiesat-30-days-disturbed
epoch: 1999-07-27T02:51:34.6
orbit:
  elements: {a_km: 6764.44, e: 9.877e-4, i_deg: 51.6, raan_deg: 356.9, argp_deg: 143.5, nu_deg: 216.6}
field:
  model: thesis-b1
spacecraft:
  inertia_kgm2: [1, 1.4, 0.6]        # eq. 6.2
  residual_dipole_Am2: [0.002, -0.001, 0.001]
  surface:
    - {area_m2: 0.075484, normal: [0.8660254037844387, 0.4999999999999999, 0.0], cp_m: [0.16145, 0.0989867036525613, -0.005], cd: 2.2, specular: 0.1, diffuse: 0.2}
    - {area_m2: 0.075484, normal: [0.0, 1.0, 0.0], cp_m: [-0.01, 0.1979734073051227, -0.005], cd: 2.2, specular: 0.1, diffuse: 0.2}
    - {area_m2: 0.075484, normal: [-0.8660254037844387, 0.4999999999999999, 0.0], cp_m: [-0.18145, 0.0989867036525613, -0.005], cd: 2.2, specular: 0.1, diffuse: 0.2}
    - {area_m2: 0.075484, normal: [-0.8660254037844386, -0.5000000000000001, 0.0], cp_m: [-0.18145, -0.0989867036525614, -0.005], cd: 2.2, specular: 0.1, diffuse: 0.2}
    - {area_m2: 0.075484, normal: [0.0, -1.0, 0.0], cp_m: [-0.01, -0.1979734073051227, -0.005], cd: 2.2, specular: 0.1, diffuse: 0.2}
    - {area_m2: 0.075484, normal: [0.8660254037844384, -0.5000000000000004, 0.0], cp_m: [0.16145, -0.0989867036525614, -0.005], cd: 2.2, specular: 0.1, diffuse: 0.2}
    - {area_m2: 0.135770, normal: [0.0, 0.0, 1.0], cp_m: [-0.01, 0.0, 0.1601], cd: 2.2, specular: 0.1, diffuse: 0.2}
    - {area_m2: 0.135770, normal: [0.0, 0.0, -1.0], cp_m: [-0.01, 0.0, -0.1701], cd: 2.2, specular: 0.1, diffuse: 0.2}
environment:
  atmosphere: {model: harris-priester, f107_sfu: 200, cos_exponent: 2}
  srp: true
  eclipses: conical
attitude:
  q_bo: [0.04963, 0.11436, 0.00138, 0.99220]
  w_degps: [3.1540e-3, 6.9167e-3, 1.2041e-3]
  w_frame: body_orbit
controller:
  type: lqr
  law: mapping
  Q: [1.0e-3, 1.0e-3, 1.0e-3, 1, 1, 1]
  R: [1, 1, 1]
integrator: {method: rk4, step_s: 1.0}
duration_s: 2592000
output_step_s: 60
