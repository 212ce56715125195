# Packing check for scene A (docs/packing.md, "What sets the compaction reserve"; docs/physics.md
# §5): the same 0.2 m wide, 0.28 m high layer prepared five ways, each shaken in dpp at
# Gamma = 0.25 for 4 s at both amplitudes (A = 0.0431 cm, 12.006 Hz; A = 0.431 cm, 3.797 Hz),
# softening 1e-2 (and the shipped protocol at the papers' stiffness, `*_kn1`). Preparations:
# f01 = the shipped protocol (deposition friction 0.1 from the tight lattice), f02 / f03 =
# deposition friction 0.2 / 0.3, c05p2 / c05p4 = friction 0.5 at full stiffness from a
# dilute cloud (row pitch 2 / 4 largest diameters), c03p2 = friction 0.3 from a cloud;
# *_gm: the damping doubled (gamma on m rather than m_eff for equal grains, restitution ~0.25
# instead of ~0.39, docs/physics.md §2), in the preparation and the run; *_kt: tangential
# stiffness k_t = 2/7 k_n (a common DEM choice) instead of the papers' 2.64 k_n.
# *_h056 / *_h084: the shipped protocol on a layer 2 / 3 times scene A's height (does a
# taller layer at the papers' phi0 liquefy, as scene B's 1.44 m one does?).
# *_gt05: a tangential dashpot gamma_t = gamma/2 (LAMMPS's gran/hooke/history default; the
# papers state none), in the preparation and the run.
# *_hpp: f01_small and the two taller layers in hpp (no drainage limit): how fast does the
# column compact when nothing holds the grains back, against u_szC (docs/packing.md)?
# f01_small_sd1mm: grain diameters with a standard deviation of 1 mm instead of the papers'
# 1 cm (the same truncation to 0.8-1.2 cm): is the size distribution's width the cause?
# shake_*_hpp: densified by shaking instead: sedimented at the run's friction 0.5, then shaken
# dry at Gamma 0.042 (the papers' 0.53 s), 0.10-0.20 (2 s), 0.20 (8 s), 0.30 (5 s), 0.50 (3 s)
# with the preparation softened too (1e-2, to keep it cheap), then shaken in hpp: does a
# packing brought towards phi0 0.434 by shaking stay more compactable than a sedimented one?
# Cost: ~1 min a case here at softening 1e-2, ~8 min at full stiffness, ~1-4 min a packing.
base: scene_a_ladder.yaml
out_dir: ../runs/scene_a_packing_check
cases:
  f01_small: {layer.width: 0.2, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0e-2}
  f01_large: {layer.width: 0.2, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0e-2, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.7965}
  f02_small: {layer.width: 0.2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, layer.preparation.deposition_friction: 0.2}
  f02_large: {layer.width: 0.2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, layer.preparation.deposition_friction: 0.2, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.7965}
  f03_small: {layer.width: 0.2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, layer.preparation.deposition_friction: 0.3}
  f03_large: {layer.width: 0.2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, layer.preparation.deposition_friction: 0.3, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.7965}
  f01_small_kn1: {layer.width: 0.2, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0}
  f01_large_kn1: {layer.width: 0.2, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.7965}
  c05p2_small: {layer.width: 0.2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, layer.preparation.deposition_friction: 0.5, layer.preparation.deposition_kn: 1.0e+8, layer.preparation.row_pitch: 2.0}
  c05p2_large: {layer.width: 0.2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, layer.preparation.deposition_friction: 0.5, layer.preparation.deposition_kn: 1.0e+8, layer.preparation.row_pitch: 2.0, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.7965}
  c05p4_small: {layer.width: 0.2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, layer.preparation.deposition_friction: 0.5, layer.preparation.deposition_kn: 1.0e+8, layer.preparation.row_pitch: 4.0}
  c05p4_large: {layer.width: 0.2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, layer.preparation.deposition_friction: 0.5, layer.preparation.deposition_kn: 1.0e+8, layer.preparation.row_pitch: 4.0, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.7965}
  c03p2_small: {layer.width: 0.2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, layer.preparation.deposition_friction: 0.3, layer.preparation.deposition_kn: 1.0e+8, layer.preparation.row_pitch: 2.0}
  c03p2_large: {layer.width: 0.2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, layer.preparation.deposition_friction: 0.3, layer.preparation.deposition_kn: 1.0e+8, layer.preparation.row_pitch: 2.0, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.7965}
  f01_small_gm: {layer.width: 0.2, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0e-2, contact.damping: 4.32e+5}
  f03_small_gm: {layer.width: 0.2, layer.preparation.deposition_friction: 0.3, shaking.0.duration: 4.0, contact.softening: 1.0e-2, contact.damping: 4.32e+5}
  f01_small_kt: {layer.width: 0.2, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0e-2, contact.kt: 2.857e+7}
  f01_small_h056: {layer.width: 0.2, layer.height: 0.56, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0e-2}
  f01_small_h084: {layer.width: 0.2, layer.height: 0.84, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0e-2}
  f01_small_gt05: {layer.width: 0.2, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0e-2, contact.tangential_damping_ratio: 0.5}
  f01_small_hpp: {layer.width: 0.2, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0e-2, fluid.mode: hpp}
  f01_small_h056_hpp: {layer.width: 0.2, layer.height: 0.56, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0e-2, fluid.mode: hpp}
  f01_small_h084_hpp: {layer.width: 0.2, layer.height: 0.84, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0e-2, fluid.mode: hpp}
  f01_small_sd1mm: {layer.width: 0.2, layer.preparation.deposition_friction: 0.1, shaking.0.duration: 4.0, contact.softening: 1.0e-2, grains.diameter.std: 0.001}
  shake_g0042_hpp: {layer.width: 0.2, layer.preparation.deposition_friction: 0.5, layer.preparation.softening: 1.0e-2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, fluid.mode: hpp, layer.preparation.gamma: 0.042, layer.preparation.shake_time: 0.53}
  shake_g010_hpp: {layer.width: 0.2, layer.preparation.deposition_friction: 0.5, layer.preparation.softening: 1.0e-2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, fluid.mode: hpp, layer.preparation.gamma: 0.10, layer.preparation.shake_time: 2.0}
  shake_g015_hpp: {layer.width: 0.2, layer.preparation.deposition_friction: 0.5, layer.preparation.softening: 1.0e-2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, fluid.mode: hpp, layer.preparation.gamma: 0.15, layer.preparation.shake_time: 2.0}
  shake_g020_hpp: {layer.width: 0.2, layer.preparation.deposition_friction: 0.5, layer.preparation.softening: 1.0e-2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, fluid.mode: hpp, layer.preparation.gamma: 0.20, layer.preparation.shake_time: 2.0}
  shake_g020_t8_hpp: {layer.width: 0.2, layer.preparation.deposition_friction: 0.5, layer.preparation.softening: 1.0e-2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, fluid.mode: hpp, layer.preparation.gamma: 0.20, layer.preparation.shake_time: 8.0}
  shake_g030_hpp: {layer.width: 0.2, layer.preparation.deposition_friction: 0.5, layer.preparation.softening: 1.0e-2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, fluid.mode: hpp, layer.preparation.gamma: 0.30, layer.preparation.shake_time: 5.0}
  shake_g050_hpp: {layer.width: 0.2, layer.preparation.deposition_friction: 0.5, layer.preparation.softening: 1.0e-2, shaking.0.duration: 4.0, contact.softening: 1.0e-2, fluid.mode: hpp, layer.preparation.gamma: 0.50, layer.preparation.shake_time: 3.0}
