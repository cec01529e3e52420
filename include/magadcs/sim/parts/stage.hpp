// What the parts of the simulator's right-hand side see at one integrator stage
// (docs/simulation.md, "The right-hand side, built from parts").
//
// A stage is evaluated in two halves. The orbit's half (OrbitStage) depends on t, r and v
// alone: the orbital frame, gravity, the field in ECI and whatever the environment parts need
// (the flow and the Sun). The attitude's half (BodyStage) adds q_bi and w_bi: the orbit's
// vectors turned into body axes. Each torque part reads the two and adds its torque; the rigid
// body turns the sum into the state's rates. The two halves are plain scalars: the fixed-step
// RK4 overlaps the orbit's next stage with the attitude's chain of operations.
#pragma once

namespace magadcs::sim::parts {

struct OrbitStage {
  double t_s;               // time since the epoch
  double r[3], v[3];        // ECI [m, m/s]
  double inv_r;             // 1 / |r| [1/m]
  double q_oi[4];           // the orbital frame (sec. 3.2.1) as a quaternion: R(q_oi) = R_oi
  double o2[3], o3[3];      // its axes o2 (minus the orbit normal) and o3 (nadir) in ECI
  double woy, woz;          // w_oi in orbital axes: (0, woy, woz) [rad/s]
  double mu_r3;             // mu / r^3 [1/s^2]
  double a[3];              // gravitational acceleration in ECI [m/s^2] (eq. 3.12, or with J2)
  double B[3], B2;          // the geomagnetic field in ECI [T] and |B|^2 [T^2]
  double dB[3];             // dB/dt along the orbit in ECI [T/s] (only for a law that asks)
  double rho;               // the air's density [kg/m^3]
  double flow[3], q_dyn;    // the flow: unit vector of the velocity relative to the co-rotating air, ECI;
                            // the dynamic pressure rho |v_rel|^2 / 2 [Pa]
  double sun[3];            // unit vector to the Sun in ECI
  double srp_Pa;            // solar radiation pressure at the spacecraft, shadow included [N/m^2]
  double sun_fraction;      // fraction of the Sun's disc seen (1 in sunlight, 0 in umbra)
};

// The attitude at a stage: R_bi from the stage quaternion q (not yet renormalised: eq. 3.24
// times |q|^2, with 1/|q|^2 beside it, so that the division runs beside the products), and the
// orbit's vectors in body axes.
struct BodyStage {
  double R[3][3];   // |q|^2 R_bi
  double n2;        // |q|^2
  double sc;        // 1 / |q|^2
  double w[3];      // w_bi, body axes [rad/s]
  double o2[3];     // o2 in body axes: column 2 of R_bo = R_bi R_oi^T
  double nadir[3];  // o3 in body axes: column 3 of R_bo
  double B[3];      // the field in body axes [T]

  // An ECI vector in body axes: R_bi v.
  [[gnu::always_inline]] void to_body(const double* v_eci, double* out) const {
    for (int i = 0; i < 3; ++i) out[i] = (R[i][0] * v_eci[0] + R[i][1] * v_eci[1] + R[i][2] * v_eci[2]) * sc;
  }
};

}  // namespace magadcs::sim::parts
