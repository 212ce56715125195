# Scene B's layer at one Gamma (0.10) across frequencies: does the frequency, at fixed Gamma,
# decide whether the layer liquefies? The main sweep has s7 (2.41 Hz, at rest over 20 s) and
# s16 (5.38 Hz, liquefied within 1 s); these cases fill the frequencies between and above,
# A = 0.10 g / (2 pi f)^2, X = A (1 - cos wt). Each runs until its outcome shows (6 s at
# 3.81 Hz, where the layer gives way slowly; 2 s where it gives way within one). Read by
# scripts/reproduce_scene_b.py ("Gamma = 0.10 across frequencies"); the layer and the
# papers' scene B are in docs/physics.md §5. Cost on one thread here, two runs sharing the
# machine: 16.6 min (3.81 Hz, 6 s), 9.2 min (4.49 Hz, 2 s), 9.8 min (6.59 Hz, 2 s).
#   liqsim sweep configs/sweep_scene_b_g010.yaml --resume --workers 2
base: scene_b.yaml
out_dir: ../runs/scene_b_g010
cases:
  f3.81: {fidelity: fast, shaking.0.amplitude: 1.712e-3, shaking.0.frequency: 3.81, shaking.0.duration: 6.0}  # softening 0.017
  f4.49: {fidelity: fast, shaking.0.amplitude: 1.232e-3, shaking.0.frequency: 4.49, shaking.0.duration: 2.0}  # softening 0.024
  f6.59: {fidelity: fast, shaking.0.amplitude: 5.72e-4, shaking.0.frequency: 6.59, shaking.0.duration: 2.0}  # softening 0.05
