# Scene B's layer at one frequency (6.59 Hz, scene C's low-Sp event) across Gamma: where
# between s10 (Gamma 0.075, at rest over 20 s) and the Gamma = 0.10 scan's f6.59 (gives way
# within 0.5 s; configs/sweep_scene_b_g010.yaml) does the layer start to give way?
# A = Gamma g / (2 pi f)^2, X = A (1 - cos wt); each runs until its outcome shows. Read by
# scripts/reproduce_scene_b.py ("Gamma across the threshold at 6.59 Hz"); the layer and the
# papers' scene B and C are in docs/physics.md §5. Cost on one thread here, beside the main
# sweep's two workers: 30.3 min (g08125, 6 s) and 13.4 min (g0875, 3 s).
#   liqsim sweep configs/sweep_scene_b_f659.yaml --resume --workers 2
base: scene_b.yaml
out_dir: ../runs/scene_b_f659
cases:
  g08125: {fidelity: fast, shaking.0.amplitude: 4.649e-4, shaking.0.frequency: 6.59, shaking.0.duration: 6.0}  # Gamma 0.08125, softening 0.05
  g0875: {fidelity: fast, shaking.0.amplitude: 5.007e-4, shaking.0.frequency: 6.59, shaking.0.duration: 3.0}  # Gamma 0.0875, softening 0.05
