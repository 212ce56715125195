# Base spec of the speed-accuracy ladder (docs/speed_accuracy.md, issue: fidelity presets):
# scene A of docs/physics.md §5 (Ben-Zeev et al. 2020) at half its width (0.4 m x 0.28 m,
# ~1,100 grains), dpp, kappa0 = 6.1e-11 m², X = A sin(wt), A = 0.0431 cm, f = 12.006 Hz
# (Gamma = 0.25), 10 s: long enough for the compaction front to reach the surface. The
# sweep configs/sweep_speed_accuracy.yaml sets the fidelity knobs and the seed (the packing is
# prepared at the papers' stiffness whatever the run's). Cost: ~25 min here at full stiffness.
# The packing is sedimented at friction 0.3 (interior phi0 ~0.441, not the papers' 0.434):
# at the papers' phi0 this model's layer does not liquefy at Gamma = 0.25 and forms no front
# (docs/packing.md "What sets the compaction reserve"), and the ladder has to measure whole
# front passages.
name: scene-a-ladder
seed: 1
model: dem
grains:
  diameter: {distribution: truncated_normal, mean: 0.01, std: 0.01, min: 0.008, max: 0.012}
  density: 2640
layer:
  width: 0.4
  height: 0.28
  preparation: {shake_time: 0.53, gamma: 0.042, frequency: 12.0, relax_time: 0.13, softening: 1.0, dt_factor: 0.1, deposition_friction: 0.3}
contact: {kn: 1.0e+8, kt: 2.64e+8, damping: 2.16e+5, friction: 0.5}
fluid:
  mode: dpp
  density: 1000
  viscosity: 1.0e-3
  compressibility: 4.5e-10
  permeability: 6.1e-11
  water_level: top
shaking:
  - {waveform: sine, amplitude: 4.31e-4, frequency: 12.006, duration: 10.0}
# fidelity knobs (contact.softening, time.dt_factor 0.1, fluid.update_interval, fluid.grid_spacing
# 2 d) are left at the papers' defaults, so that `fidelity: fast | explore` can set them
output:
  path: scene_a_ladder.nc
  interval: 0.01
  bin_height: 2.0
