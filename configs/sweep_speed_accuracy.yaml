# The speed-accuracy ladder (docs/speed_accuracy.md; scripts/speed_accuracy.py runs it with
# --resume and writes docs/speed_accuracy.{csv,png,md}): scene A (docs/physics.md §5) at half width, dpp,
# Gamma = 0.25, 10 s, seeds 1-5 per setting (one packing each, prepared at the papers'
# stiffness; seeds 4 and 5 were added on 2026-12-18 because the front velocity of one run
# scatters by ~30%, so three seeds could not tell a 10% error from noise). Settings: the reference (softening 1), softening 1e-1, 1e-2, 1e-3, and around
# 1e-3 dt_factor 0.2, update_interval 10 steps (~tau; auto is 5) and grid_spacing 3 d, and
# dt_factor 0.2 with grid_spacing 3 together (`fidelity: explore`); around 1e-2 (`fast`)
# dt_factor 0.2 and grid_spacing 3.
# Cost here (1 thread, two workers side by side on the 2-core machine, 2026-12-18):
# reference 29-33 min a case, 1e-1 ~11 min, 1e-2 rungs 3-4.5 min, 1e-3 rungs 1.5-2.5 min;
# ~4.4 h of worker time for all 50.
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
  reference_s4: {contact.softening: 1.0, seed: 4}
  kn1e-1_s4: {contact.softening: 1.0e-1, seed: 4}
  kn1e-2_s4: {contact.softening: 1.0e-2, seed: 4}
  kn1e-3_s4: {contact.softening: 1.0e-3, seed: 4}
  kn1e-3_dt02_s4: {contact.softening: 1.0e-3, time.dt_factor: 0.2, seed: 4}
  kn1e-3_upd10_s4: {contact.softening: 1.0e-3, fluid.update_interval: 10, seed: 4}
  kn1e-3_grid3_s4: {contact.softening: 1.0e-3, fluid.grid_spacing: 3.0, seed: 4}
  kn1e-3_dt02_grid3_s4: {contact.softening: 1.0e-3, time.dt_factor: 0.2, fluid.grid_spacing: 3.0, seed: 4}
  kn1e-2_dt02_s4: {contact.softening: 1.0e-2, time.dt_factor: 0.2, seed: 4}
  kn1e-2_grid3_s4: {contact.softening: 1.0e-2, fluid.grid_spacing: 3.0, seed: 4}
  reference_s5: {contact.softening: 1.0, seed: 5}
  kn1e-1_s5: {contact.softening: 1.0e-1, seed: 5}
  kn1e-2_s5: {contact.softening: 1.0e-2, seed: 5}
  kn1e-3_s5: {contact.softening: 1.0e-3, seed: 5}
  kn1e-3_dt02_s5: {contact.softening: 1.0e-3, time.dt_factor: 0.2, seed: 5}
  kn1e-3_upd10_s5: {contact.softening: 1.0e-3, fluid.update_interval: 10, seed: 5}
  kn1e-3_grid3_s5: {contact.softening: 1.0e-3, fluid.grid_spacing: 3.0, seed: 5}
  kn1e-3_dt02_grid3_s5: {contact.softening: 1.0e-3, time.dt_factor: 0.2, fluid.grid_spacing: 3.0, seed: 5}
  kn1e-2_dt02_s5: {contact.softening: 1.0e-2, time.dt_factor: 0.2, seed: 5}
  kn1e-2_grid3_s5: {contact.softening: 1.0e-2, fluid.grid_spacing: 3.0, seed: 5}
