# A small saturated layer (20 cm x 30 cm, ~600 grains, soft contacts k_n = 1e5 N/m)
# liquefying under drained conditions: dpp, Γ = 0.25 (A = 0.431 mm, 12 Hz), κ0 = 6.1e-11.
# Reproduces, qualitatively, docs/physics.md §5 A in dpp: P' reaches σ0, grains above the front
# settle at u_terminal, and a compaction front rises from the base (`liqsim analyze` finds
# t_i ≈ 1.7 s, t_f ≈ 3.5 s, front velocity ≈ 0.047 m/s; settling 1.02 u_terminal).
# Cost on the 2-core machine: about 1 minute (packing preparation included once).
name: front-demo-dpp
seed: 1
layer:
  width: 0.2
  height: 0.3
  # sedimented at the run's friction: a looser packing than the papers' phi0 = 0.434, which
  # compacts within the demo's seconds (docs/packing.md)
  preparation: {shake_time: 0.53, gamma: 0.12, frequency: 12.0, relax_time: 0.13,
                deposition_friction: 0.5}
contact: {kn: 1.0e5, kt: 2.64e5, restitution: 0.5, friction: 0.5}
fluid: {mode: dpp, permeability: 6.1e-11}
shaking:
  - {waveform: one_minus_cos, amplitude: 4.31e-4, frequency: 12.0, duration: 6.0}
output: {path: front_demo_dpp.nc, interval: 0.01}
