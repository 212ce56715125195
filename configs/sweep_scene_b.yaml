# Scene B shaking cases s1-s20 of docs/physics.md §5 (Ben-Zeev et al. 2022): X = A (1 - cos wt)
# on the scene_b.yaml layer (dpp, kappa0 = 6.6e-11 m², 20 s each). Amplitudes in metres
# (the paper's table is in cm: 0.0431 cm = 4.31e-4 m).
# Reproduces: front velocity, Delta phi and settlement against seismic power Sp = e f over
# 0.19-27 J m^-3 s^-1; summary.csv is the calibration input of the front model
# (`front.calibration: ../runs/scene_b/summary.csv`, liqsim/front/calibration.py).
# NOT VALID AT `fast` FROM ABOUT 8 Hz (2026-12-18): at softening 1e-2 this 1.44 m column's
# shear resonance is near 15 Hz, and shaken gently at 13.19 Hz its top moves 3.4 times the wall
# (docs/fidelity.md, "Softening lowers the layer's resonance"). The sweep was stopped after s1;
# the cases need softening >= ~0.2 (~2.4 h a case here). The file is kept as it ran.
# Every case runs at `fidelity: fast` (softening 1e-2; docs/fidelity.md, docs/speed_accuracy.md):
# Cost: at the papers' stiffness a case costs ~5.4 h here, the sweep ~108 h; at `fast` a case is
# ~4.5e10 grain-steps, ~20-40 min here (measured wall times in docs/reproduction/scene_b.md);
# the packing (the papers' protocol, phi0 = 0.433) is prepared once (~25 min, cached).
# Run one case at a time on both cores, over as many sittings as it takes:
#   liqsim sweep configs/sweep_scene_b.yaml --workers 1 --resume
base: scene_b.yaml
out_dir: ../runs/scene_b
cases:
  s1: {fidelity: fast, shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 5.38}
  s2: {fidelity: fast, shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 7.61}
  s3: {fidelity: fast, shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 9.32}
  s4: {fidelity: fast, shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 10.77}
  s5: {fidelity: fast, shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 12.04}
  s6: {fidelity: fast, shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 13.19}
  s7: {fidelity: fast, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 2.41}
  s8: {fidelity: fast, shaking.0.amplitude: 4.31e-3, shaking.0.frequency: 3.81}
  s9: {fidelity: fast, shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 3.81}
  s10: {fidelity: fast, shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 6.59}
  s11: {fidelity: fast, shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 8.51}
  s12: {fidelity: fast, shaking.0.amplitude: 2.15e-4, shaking.0.frequency: 7.61}
  s13: {fidelity: fast, shaking.0.amplitude: 2.15e-4, shaking.0.frequency: 10.77}
  s14: {fidelity: fast, shaking.0.amplitude: 2.15e-4, shaking.0.frequency: 13.19}
  s15: {fidelity: fast, shaking.0.amplitude: 8.62e-4, shaking.0.frequency: 6.59}
  s16: {fidelity: fast, shaking.0.amplitude: 8.62e-4, shaking.0.frequency: 5.38}
  s17: {fidelity: fast, shaking.0.amplitude: 8.62e-4, shaking.0.frequency: 3.81}
  s18: {fidelity: fast, shaking.0.amplitude: 8.62e-4, shaking.0.frequency: 2.68}
  s19: {fidelity: fast, shaking.0.amplitude: 2.15e-4, shaking.0.frequency: 5.38}
  s20: {fidelity: fast, shaking.0.amplitude: 4.31e-4, shaking.0.frequency: 4.49}
