# A small saturated layer (20 cm x 30 cm, ~600 grains, soft contacts k_n = 1e5 N/m)
# liquefying under drained conditions: dpp, Γ = 0.25 (A = 0.431 mm, 12 Hz), κ0 = 6.1e-11.
# Reproduces, qualitatively, docs/physics.md §5 A in dpp: P' reaches σ0, grains above the front
# settle at u_terminal, and a compaction front rises from the base. 12 s: the front's rise
# through the lower two thirds of the layer (`liqsim analyze` on two threads: t_i ≈ 2.1 s,
# t_f ≈ 7.0 s, front velocity ≈ 0.030 m/s, 1.30 × the drained theory's with this one
# realisation's Δφ = 0.013 ± 0.003). One 600-grain realisation measures Δφ, and with it the
# theory's velocity, to 20-40 %: over seeds 1-3 the ratio is 1.14 on two threads, 1.12 on one
# (docs/verification.md).
# Cost on the 2-core machine: 1-1.5 minutes (packing preparation included once).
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
  - {waveform: one_minus_cos, amplitude: 4.31e-4, frequency: 12.0, duration: 12.0}
output: {path: front_demo_dpp.nc, interval: 0.01}
