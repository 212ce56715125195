# Scene A (docs/physics.md §5) from a looser packing (docs/reproduction/scene_a.md, "From a
# packing that liquefies"; docs/packing.md "What sets the compaction reserve"): the full 0.8 m x 0.28 m
# layer sedimented at friction 0.3 (interior phi0 ~0.441 instead of the papers' 0.434), the
# density from which this model's layer liquefies at Gamma = 0.25. Does it keep the papers'
# other results: a front at Gamma = 0.25 rising at the theory's speed (10 s), rigid response
# at Gamma = 0.10 in hpp and dpp, liquefaction at the large amplitude? Softening 1e-1 (dt 3.2x
# the papers'); the ladder (docs/speed_accuracy.md) measures what 1e-1 does to a front. Seed 1.
# Cost here (1 thread, other jobs running): 24 min for the 10 s case, 7-12 min for a 3 s one,
# 16 min for the 6 s one; 67 min in all.
base: scene_a_threshold.yaml
out_dir: ../runs/scene_a_reserve
cases:
  dpp_g250_s1: {fluid.mode: dpp, shaking.0.frequency: 12.0057, shaking.0.duration: 10.0, contact.softening: 0.1, layer.preparation.deposition_friction: 0.3, seed: 1}
  dpp_g100_s1: {fluid.mode: dpp, shaking.0.frequency: 7.5930, contact.softening: 0.1, layer.preparation.deposition_friction: 0.3, seed: 1}
  hpp_g100_s1: {fluid.mode: hpp, shaking.0.frequency: 7.5930, contact.softening: 0.1, layer.preparation.deposition_friction: 0.3, seed: 1}
  dpp_g250_large_s1: {fluid.mode: dpp, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.7965, shaking.0.duration: 6.0, contact.softening: 0.1, layer.preparation.deposition_friction: 0.3, seed: 1}
  hpp_g250_s1: {fluid.mode: hpp, shaking.0.frequency: 12.0057, contact.softening: 0.1, layer.preparation.deposition_friction: 0.3, seed: 1}
