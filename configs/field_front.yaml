# Field scale, drained compaction-front theory (`model: front`, docs/physics.md §4): a 5 m
# saturated layer of fine sand (d = 0.2 mm, kappa0 = 5e-11 m², phi0 = 0.40, delta_phi =
# 0.004) shaken for 30 s at 1 Hz (PGV 0.31 m/s). Runs in about a second, no grains.
# Expected (closed form): u_terminal = 4.83e-4 m/s, front velocity 0.0724 m/s, the front
# stalls at 2.17 m when the shaking stops, settlement u_terminal x 30 s = 14.5 mm
# (a full sweep would need 68.6 s and settle H delta_phi/(1 - phi_c) = 33.1 mm).
# See docs/front_model.md.
name: field-front
model: front
grains:
  diameter: {distribution: constant, mean: 2.0e-4}
  density: 2640
layer:
  width: 0.8                      # only scales the nominal grain counts and kinetic energy
  height: 5.0
fluid:
  mode: dpp
  density: 1000
  viscosity: 1.0e-3
  permeability: 5.0e-11           # kappa0
  water_level: top                # or a height in m below 5.0 for a water table
front:
  phi0: 0.40
  delta_phi: 0.004
  # calibration: ../runs/scene_b/summary.csv   # instead of delta_phi: fit delta_phi(Sp)
  z0: 0.0
  t_i: 0.0
  grid_points: 200                # 0.4 mm bins would be 12,500 sub-layers: 200 of 2.5 cm
shaking:
  - {waveform: one_minus_cos, amplitude: 0.05, frequency: 1.0, duration: 30.0}
output:
  path: field_front.nc
  interval: 0.05
