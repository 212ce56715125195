# Scene B shaking cases s1-s20 of docs/physics.md §5 (Ben-Zeev et al. 2022): X = A (1 - cos wt)
# on the scene_b.yaml layer (dpp, kappa0 = 6.6e-11 m², 20 s each). Amplitudes in metres
# (the paper's table is in cm: 0.0431 cm = 4.31e-4 m).
# Reproduces: front velocity, Delta phi and settlement against seismic power Sp = e f over
# 0.19-27 J m^-3 s^-1; summary.csv is the calibration input of the front model
# (`front.calibration: ../runs/scene_b/summary.csv`, liqsim/front/calibration.py).
# Cost: 20 x ~5.4 h = ~108 h on this machine (cases share the cores: `--workers` only
# helps on more cores or with `--scheduler`); the packing is prepared once (~15 min).
#   liqsim sweep configs/sweep_scene_b.yaml --workers 2 [--resume]
base: scene_b.yaml
out_dir: ../runs/scene_b
cases:
  s1: {shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 5.38}
  s2: {shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 7.61}
  s3: {shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 9.32}
  s4: {shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 10.77}
  s5: {shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 12.04}
  s6: {shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 13.19}
  s7: {shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 2.41}
  s8: {shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.81}
  s9: {shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 3.81}
  s10: {shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 6.59}
  s11: {shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 8.51}
  s12: {shaking.0.amplitude: 2.15e-4, shaking.0.frequency: 7.61}
  s13: {shaking.0.amplitude: 2.15e-4, shaking.0.frequency: 10.77}
  s14: {shaking.0.amplitude: 2.15e-4, shaking.0.frequency: 13.19}
  s15: {shaking.0.amplitude: 8.62e-4, shaking.0.frequency: 6.59}
  s16: {shaking.0.amplitude: 8.62e-4, shaking.0.frequency: 5.38}
  s17: {shaking.0.amplitude: 8.62e-4, shaking.0.frequency: 3.81}
  s18: {shaking.0.amplitude: 8.62e-4, shaking.0.frequency: 2.68}
  s19: {shaking.0.amplitude: 2.15e-4, shaking.0.frequency: 5.38}
  s20: {shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 4.49}
