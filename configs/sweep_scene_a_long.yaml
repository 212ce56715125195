# Scene A over the papers' ~10 s of shaking (Ben-Zeev et al. 2020; docs/physics.md §5) from the
# papers' packing (phi0 0.434, the threshold study's packings, prepared at full stiffness):
# does the compaction that the 3 s threshold study measures at Gamma >= 0.20 (~0.3%, still
# linear in time at the end of the 3 s) carry on past the 1% line over 10 s, while Gamma = 0.10
# stays rigid? Softening 1e-1 (dt 3.2x the papers'); docs/reproduction/scene_a.md compares each
# case's first 3 s with the same case at the papers' stiffness from the same packing
# (configs/sweep_scene_a_threshold_kn1.yaml). Seed 1, and seed 2 at Gamma = 0.25.
# Cost here (AMD host, 1 thread beside two full-stiffness runs, 2026-12-24): 12-18 min a case,
# ~1.7 h for the seven.
base: scene_a_threshold.yaml
out_dir: ../runs/scene_a_long
cases:
  hpp_g250_s1: {fluid.mode: hpp, shaking.0.frequency: 12.0057, shaking.0.duration: 10.0, contact.softening: 0.1, seed: 1}
  dpp_g250_s1: {fluid.mode: dpp, shaking.0.frequency: 12.0057, shaking.0.duration: 10.0, contact.softening: 0.1, seed: 1}
  hpp_g100_s1: {fluid.mode: hpp, shaking.0.frequency: 7.5930, shaking.0.duration: 10.0, contact.softening: 0.1, seed: 1}
  hpp_g200_s1: {fluid.mode: hpp, shaking.0.frequency: 10.7382, shaking.0.duration: 10.0, contact.softening: 0.1, seed: 1}
  hpp_g250_s2: {fluid.mode: hpp, shaking.0.frequency: 12.0057, shaking.0.duration: 10.0, contact.softening: 0.1, seed: 2}
  dpp_g250_s2: {fluid.mode: dpp, shaking.0.frequency: 12.0057, shaking.0.duration: 10.0, contact.softening: 0.1, seed: 2}
  dpp_g100_s1: {fluid.mode: dpp, shaking.0.frequency: 7.5930, shaking.0.duration: 10.0, contact.softening: 0.1, seed: 1}
