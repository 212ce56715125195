# Scene A of docs/physics.md §5 (Ben-Zeev et al. 2020): hpp and dpp, Gamma = 0.10 and 0.25, both
# amplitudes (A = 0.0431 cm "small" and 0.431 cm "large"; f from Gamma = A w^2 / g), X = A
# sin(wt), kappa0 = 6.1e-11 m², 10 s each. The *_small cases are the four scene_a_*.yaml
# configs. Reproduces: no compaction below Gamma_c ~ 0.155, compaction above it; in dpp the
# initial compaction rate depends on kappa0, not on A, f or Gamma (compare *_small with
# *_large).
# Cost: 4 x ~49 min (hpp) + 4 x ~63 min (dpp) = ~7.5 h on this machine (cases share the
# cores); one packing for all eight (~4 min, cached).
#   liqsim sweep configs/sweep_scene_a.yaml --workers 2 [--resume]
base: scene_a_dpp_g025.yaml
out_dir: ../runs/scene_a
cases:
  hpp_g010_small: {name: scene-a-hpp-g010-small, fluid.mode: hpp, shaking.0.amplitude: 4.31e-4,
    shaking.0.frequency: 7.593}
  hpp_g010_large: {name: scene-a-hpp-g010-large, fluid.mode: hpp, shaking.0.amplitude: 4.31e-3,
    shaking.0.frequency: 2.401}
  hpp_g025_small: {name: scene-a-hpp-g025-small, fluid.mode: hpp, shaking.0.amplitude: 4.31e-4,
    shaking.0.frequency: 12.006}
  hpp_g025_large: {name: scene-a-hpp-g025-large, fluid.mode: hpp, shaking.0.amplitude: 4.31e-3,
    shaking.0.frequency: 3.797}
  dpp_g010_small: {name: scene-a-dpp-g010-small, fluid.mode: dpp, shaking.0.amplitude: 4.31e-4,
    shaking.0.frequency: 7.593}
  dpp_g010_large: {name: scene-a-dpp-g010-large, fluid.mode: dpp, shaking.0.amplitude: 4.31e-3,
    shaking.0.frequency: 2.401}
  dpp_g025_small: {name: scene-a-dpp-g025-small, fluid.mode: dpp, shaking.0.amplitude: 4.31e-4,
    shaking.0.frequency: 12.006}
  dpp_g025_large: {name: scene-a-dpp-g025-large, fluid.mode: dpp, shaking.0.amplitude: 4.31e-3,
    shaking.0.frequency: 3.797}
