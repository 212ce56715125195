# Scene A Gamma-threshold study at the papers' stiffness (docs/reproduction/scene_a.md; Ben-Zeev
# et al. 2020, docs/physics.md §5): configs/sweep_scene_a_threshold.yaml's 48 cases (full width,
# hpp and dpp, Gamma in {0.06, 0.08, 0.10, 0.125, 0.15, 0.20, 0.25} at A = 0.0431 cm, seeds
# 1-3, 3 s; dpp at Gamma = 0.25 with A = 0.431 cm and with kappa0 = 3.1e-12 m²) with
# `contact.softening: 1.0`. The softening check (configs/sweep_scene_a_stiffness.yaml) accepts
# no softer setting for the two numbers of the threshold table (issue 11), so this is the
# study the report's threshold verdicts rest on once it has run; the packings are the 1e-2
# study's (prepared at the papers' stiffness either way, cached). The cases run so far start
# from packings prepared at commit 5aa5f61, before the tangential-spring fix (the packing cache
# key does not name the commit), on the AMD host of 2026-12-24 (another CPU's round-off makes
# another realisation of a seed): to extend the study from the same packings, prepare them with
# that commit first (`git worktree add ../pre-fix 5aa5f61`, then `liqsim prepare` there with
# `--set seed=N`); on 2026-12-24 that gave seed 1 again but seeds 2 and 3 as other
# realisations (docs/packing.md), from which the cases run since then start (the report tells
# packings apart by `packing_fingerprint`, grain count and φ0). Cases run before the
# tangential-spring fix are superseded (the report's threshold_kn1_prefix;
# configs/sweep_scene_a_springfix.yaml measures what the fix changes).
# Cost: 29-36 min a case on one thread beside another job (measured 2026-12-24), ~25 h in
# all; run over several sittings:
#   liqsim sweep configs/sweep_scene_a_threshold_kn1.yaml --workers 1 --resume
base: scene_a_threshold.yaml
out_dir: ../runs/scene_a_threshold_kn1
cases:
  dpp_g250_s1: {fluid.mode: dpp, shaking.0.frequency: 12.0057, seed: 1, contact.softening: 1.0}
  dpp_g250_large_s1: {fluid.mode: dpp, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.7965, seed: 1, contact.softening: 1.0}
  dpp_g250_k3e-12_s1: {fluid.mode: dpp, fluid.permeability: 3.1e-12, shaking.0.frequency: 12.0057, seed: 1, contact.softening: 1.0}
  dpp_g250_s2: {fluid.mode: dpp, shaking.0.frequency: 12.0057, seed: 2, contact.softening: 1.0}
  dpp_g250_s3: {fluid.mode: dpp, shaking.0.frequency: 12.0057, seed: 3, contact.softening: 1.0}
  dpp_g250_large_s2: {fluid.mode: dpp, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.7965, seed: 2, contact.softening: 1.0}
  dpp_g250_k3e-12_s2: {fluid.mode: dpp, fluid.permeability: 3.1e-12, shaking.0.frequency: 12.0057, seed: 2, contact.softening: 1.0}
  dpp_g250_large_s3: {fluid.mode: dpp, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.7965, seed: 3, contact.softening: 1.0}
  dpp_g250_k3e-12_s3: {fluid.mode: dpp, fluid.permeability: 3.1e-12, shaking.0.frequency: 12.0057, seed: 3, contact.softening: 1.0}
  dpp_g200_s1: {fluid.mode: dpp, shaking.0.frequency: 10.7382, seed: 1, contact.softening: 1.0}
  dpp_g200_s2: {fluid.mode: dpp, shaking.0.frequency: 10.7382, seed: 2, contact.softening: 1.0}
  dpp_g200_s3: {fluid.mode: dpp, shaking.0.frequency: 10.7382, seed: 3, contact.softening: 1.0}
  dpp_g150_s1: {fluid.mode: dpp, shaking.0.frequency: 9.2995, seed: 1, contact.softening: 1.0}
  dpp_g150_s2: {fluid.mode: dpp, shaking.0.frequency: 9.2995, seed: 2, contact.softening: 1.0}
  dpp_g150_s3: {fluid.mode: dpp, shaking.0.frequency: 9.2995, seed: 3, contact.softening: 1.0}
  dpp_g125_s1: {fluid.mode: dpp, shaking.0.frequency: 8.4893, seed: 1, contact.softening: 1.0}
  dpp_g125_s2: {fluid.mode: dpp, shaking.0.frequency: 8.4893, seed: 2, contact.softening: 1.0}
  dpp_g125_s3: {fluid.mode: dpp, shaking.0.frequency: 8.4893, seed: 3, contact.softening: 1.0}
  dpp_g100_s1: {fluid.mode: dpp, shaking.0.frequency: 7.5930, seed: 1, contact.softening: 1.0}
  dpp_g100_s2: {fluid.mode: dpp, shaking.0.frequency: 7.5930, seed: 2, contact.softening: 1.0}
  dpp_g100_s3: {fluid.mode: dpp, shaking.0.frequency: 7.5930, seed: 3, contact.softening: 1.0}
  dpp_g080_s1: {fluid.mode: dpp, shaking.0.frequency: 6.7914, seed: 1, contact.softening: 1.0}
  dpp_g080_s2: {fluid.mode: dpp, shaking.0.frequency: 6.7914, seed: 2, contact.softening: 1.0}
  dpp_g080_s3: {fluid.mode: dpp, shaking.0.frequency: 6.7914, seed: 3, contact.softening: 1.0}
  dpp_g060_s1: {fluid.mode: dpp, shaking.0.frequency: 5.8815, seed: 1, contact.softening: 1.0}
  dpp_g060_s2: {fluid.mode: dpp, shaking.0.frequency: 5.8815, seed: 2, contact.softening: 1.0}
  dpp_g060_s3: {fluid.mode: dpp, shaking.0.frequency: 5.8815, seed: 3, contact.softening: 1.0}
  hpp_g250_s1: {fluid.mode: hpp, shaking.0.frequency: 12.0057, seed: 1, contact.softening: 1.0}
  hpp_g250_s2: {fluid.mode: hpp, shaking.0.frequency: 12.0057, seed: 2, contact.softening: 1.0}
  hpp_g250_s3: {fluid.mode: hpp, shaking.0.frequency: 12.0057, seed: 3, contact.softening: 1.0}
  hpp_g200_s1: {fluid.mode: hpp, shaking.0.frequency: 10.7382, seed: 1, contact.softening: 1.0}
  hpp_g200_s2: {fluid.mode: hpp, shaking.0.frequency: 10.7382, seed: 2, contact.softening: 1.0}
  hpp_g200_s3: {fluid.mode: hpp, shaking.0.frequency: 10.7382, seed: 3, contact.softening: 1.0}
  hpp_g150_s1: {fluid.mode: hpp, shaking.0.frequency: 9.2995, seed: 1, contact.softening: 1.0}
  hpp_g150_s2: {fluid.mode: hpp, shaking.0.frequency: 9.2995, seed: 2, contact.softening: 1.0}
  hpp_g150_s3: {fluid.mode: hpp, shaking.0.frequency: 9.2995, seed: 3, contact.softening: 1.0}
  hpp_g125_s1: {fluid.mode: hpp, shaking.0.frequency: 8.4893, seed: 1, contact.softening: 1.0}
  hpp_g125_s2: {fluid.mode: hpp, shaking.0.frequency: 8.4893, seed: 2, contact.softening: 1.0}
  hpp_g125_s3: {fluid.mode: hpp, shaking.0.frequency: 8.4893, seed: 3, contact.softening: 1.0}
  hpp_g100_s1: {fluid.mode: hpp, shaking.0.frequency: 7.5930, seed: 1, contact.softening: 1.0}
  hpp_g100_s2: {fluid.mode: hpp, shaking.0.frequency: 7.5930, seed: 2, contact.softening: 1.0}
  hpp_g100_s3: {fluid.mode: hpp, shaking.0.frequency: 7.5930, seed: 3, contact.softening: 1.0}
  hpp_g080_s1: {fluid.mode: hpp, shaking.0.frequency: 6.7914, seed: 1, contact.softening: 1.0}
  hpp_g080_s2: {fluid.mode: hpp, shaking.0.frequency: 6.7914, seed: 2, contact.softening: 1.0}
  hpp_g080_s3: {fluid.mode: hpp, shaking.0.frequency: 6.7914, seed: 3, contact.softening: 1.0}
  hpp_g060_s1: {fluid.mode: hpp, shaking.0.frequency: 5.8815, seed: 1, contact.softening: 1.0}
  hpp_g060_s2: {fluid.mode: hpp, shaking.0.frequency: 5.8815, seed: 2, contact.softening: 1.0}
  hpp_g060_s3: {fluid.mode: hpp, shaking.0.frequency: 5.8815, seed: 3, contact.softening: 1.0}
