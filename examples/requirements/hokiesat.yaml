# Requirements for the HokieSat LQR of examples/thesis/6_3_gg_lqr.yaml (magadcs tune): settle to
# 1 deg within 4 orbits (the thesis's design takes about 4.5), at most 3 mA m^2 per axis, and a
# Floquet radius of at most 0.45 (the thesis's design has 0.55).
settle: {within_orbits: 4, to_deg: 1}
peak_moment_Am2: 0.003
floquet_radius_max: 0.45
