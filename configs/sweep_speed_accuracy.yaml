# The speed-accuracy ladder (docs/speed_accuracy.md; scripts/speed_accuracy.py runs it with
# --resume and writes docs/speed_accuracy.{csv,png,md}): scene A (docs/physics.md §5) at half width, dpp,
# Gamma = 0.25, 10 s, seeds 1-3 per setting (one packing each, prepared at the papers'
# stiffness). Settings: the reference (softening 1), softening 1e-1, 1e-2, 1e-3, and around
# 1e-3 dt_factor 0.2, update_interval 10 steps (~tau; auto is 5) and grid_spacing 3 d, and
# dt_factor 0.2 with grid_spacing 3 together (`fidelity: explore`); around 1e-2 (`fast`)
# dt_factor 0.2 and grid_spacing 3.
# Cost here (1 thread, measured 2026-12-15 with other jobs on the machine): reference
# 24-29 min a case, 1e-1 ~8 min, 1e-2 rungs 2-3.5 min, 1e-3 rungs 1-1.5 min; 2.45 h for
# all 30.
base: scene_a_ladder.yaml
out_dir: ../runs/speed_accuracy
cases:
  reference_s1: {contact.softening: 1.0, seed: 1}
  kn1e-1_s1: {contact.softening: 1.0e-1, seed: 1}
  kn1e-2_s1: {contact.softening: 1.0e-2, seed: 1}
  kn1e-3_s1: {contact.softening: 1.0e-3, seed: 1}
  kn1e-3_dt02_s1: {contact.softening: 1.0e-3, time.dt_factor: 0.2, seed: 1}
  kn1e-3_upd10_s1: {contact.softening: 1.0e-3, fluid.update_interval: 10, seed: 1}
  kn1e-3_grid3_s1: {contact.softening: 1.0e-3, fluid.grid_spacing: 3.0, seed: 1}
  kn1e-3_dt02_grid3_s1: {contact.softening: 1.0e-3, time.dt_factor: 0.2, fluid.grid_spacing: 3.0, seed: 1}
  reference_s2: {contact.softening: 1.0, seed: 2}
  kn1e-1_s2: {contact.softening: 1.0e-1, seed: 2}
  kn1e-2_s2: {contact.softening: 1.0e-2, seed: 2}
  kn1e-3_s2: {contact.softening: 1.0e-3, seed: 2}
  kn1e-3_dt02_s2: {contact.softening: 1.0e-3, time.dt_factor: 0.2, seed: 2}
  kn1e-3_upd10_s2: {contact.softening: 1.0e-3, fluid.update_interval: 10, seed: 2}
  kn1e-3_grid3_s2: {contact.softening: 1.0e-3, fluid.grid_spacing: 3.0, seed: 2}
  kn1e-3_dt02_grid3_s2: {contact.softening: 1.0e-3, time.dt_factor: 0.2, fluid.grid_spacing: 3.0, seed: 2}
  reference_s3: {contact.softening: 1.0, seed: 3}
  kn1e-1_s3: {contact.softening: 1.0e-1, seed: 3}
  kn1e-2_s3: {contact.softening: 1.0e-2, seed: 3}
  kn1e-3_s3: {contact.softening: 1.0e-3, seed: 3}
  kn1e-3_dt02_s3: {contact.softening: 1.0e-3, time.dt_factor: 0.2, seed: 3}
  kn1e-3_upd10_s3: {contact.softening: 1.0e-3, fluid.update_interval: 10, seed: 3}
  kn1e-3_grid3_s3: {contact.softening: 1.0e-3, fluid.grid_spacing: 3.0, seed: 3}
  kn1e-3_dt02_grid3_s3: {contact.softening: 1.0e-3, time.dt_factor: 0.2, fluid.grid_spacing: 3.0, seed: 3}
  kn1e-2_dt02_s1: {contact.softening: 1.0e-2, time.dt_factor: 0.2, seed: 1}
  kn1e-2_grid3_s1: {contact.softening: 1.0e-2, fluid.grid_spacing: 3.0, seed: 1}
  kn1e-2_dt02_s2: {contact.softening: 1.0e-2, time.dt_factor: 0.2, seed: 2}
  kn1e-2_grid3_s2: {contact.softening: 1.0e-2, fluid.grid_spacing: 3.0, seed: 2}
  kn1e-2_dt02_s3: {contact.softening: 1.0e-2, time.dt_factor: 0.2, seed: 3}
  kn1e-2_grid3_s3: {contact.softening: 1.0e-2, fluid.grid_spacing: 3.0, seed: 3}
