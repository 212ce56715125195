# A saturated column (20 cm x 90 cm, ~1,830 grains, soft contacts k_n = 1e5 N/m) liquefying
# under drained conditions: dpp, Γ = 0.25 (A = 0.431 mm, 12 Hz), κ0 = 6.1e-11 m². Reproduces,
# qualitatively, docs/physics.md §5 A in dpp: P' reaches σ0, grains above the front settle at
# u_terminal, and a compaction front rises from the base at the drained theory's velocity.
# The column is three times scene A's height so that the front (~10 cm thick) is thin against
# the layer, as the theory assumes: on a 0.3 m layer the front is a third of the layer and the
# top sub-layers compact before it arrives, and the ratio averaged 1.13 over six realisations
# (0.90 over three at 0.8 m width). Here, 12 s: 1.05 over six (seeds 1-3, one and two
# threads; s.d. 0.19, 0.81-1.30: one 20 cm realisation measures Δφ to ~30 %). The default
# (seed 1, two threads): t_i ≈ 1.4 s, t_f ≈ 11.4 s, front 0.026 m/s, Δφ = 0.012, ratio 1.03
# (docs/verification.md).
# Cost on the idle 2-core machine: 2.8 min with the packing cached (158 s of time loop on two
# threads); its preparation adds about a minute the first time.
name: front-demo-dpp
seed: 1
layer:
  width: 0.2
  height: 0.9
  # sedimented at the run's friction: a looser packing than the papers' phi0 = 0.434, which
  # compacts within the demo's seconds (docs/packing.md)
  preparation: {shake_time: 0.53, gamma: 0.12, frequency: 12.0, relax_time: 0.13,
                deposition_friction: 0.5}
contact: {kn: 1.0e5, kt: 2.64e5, restitution: 0.5, friction: 0.5}
fluid: {mode: dpp, permeability: 6.1e-11}
shaking:
  - {waveform: one_minus_cos, amplitude: 4.31e-4, frequency: 12.0, duration: 12.0}
output: {path: front_demo_dpp.nc, interval: 0.01}
