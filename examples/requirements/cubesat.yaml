# Requirements for examples/cubesat_wmm2025.yaml (magadcs tune, docs/control.md): settle to
# 2 deg from the equilibrium within 3 orbits and stay there, at most 5 mA m^2 per axis (well
# inside the 0.2 A m^2 torquers), a mean coil power of at most 10 mW for coils of
# 50 W / (A m^2)^2 (R / (N A)^2 from `magadcs coil`), and a Floquet radius of at most 0.5.
settle: {within_orbits: 3, to_deg: 2}
peak_moment_Am2: 0.005
mean_power: {max_W: 0.01, W_per_Am2_squared: 50}
floquet_radius_max: 0.5
