# Scene C of docs/physics.md §5 (Ben-Zeev et al. 2023, recurrent liquefaction): all nine
# (Sp1, Sp2) pairs of two shaking events on the scene_c.yaml schedule (event 1 until the
# front reaches mid-depth, capped at 30 s; 1 s rest; event 2 for 30 s), A = 0.0431 cm.
# Levels low/mid/high: f = 6.59/9.32/13.19 Hz, Sp = 1.39/3.92/11.1 J m^-3 s^-1. Case ids are
# <Sp1 level>_<Sp2 level>; shaking.0 is event 1, shaking.2 event 2 (shaking.1 is the rest).
# Reproduces: how a second event re-liquefies a layer the first left half compacted, and
# when it re-compacts from the base (Sp2 > Sp1).
# Cost: 9 x 14-16.5 h = ~125-150 h on this machine (cases share the cores); the packing is
# scene_b's, prepared once (~35 min).
#   liqsim sweep configs/sweep_scene_c.yaml --workers 2 [--resume]
base: scene_c.yaml
out_dir: ../runs/scene_c
cases:
  low_low: {shaking.0.frequency: 6.59, shaking.2.frequency: 6.59}
  low_mid: {shaking.0.frequency: 6.59, shaking.2.frequency: 9.32}
  low_high: {shaking.0.frequency: 6.59, shaking.2.frequency: 13.19}
  mid_low: {shaking.0.frequency: 9.32, shaking.2.frequency: 6.59}
  mid_mid: {shaking.0.frequency: 9.32, shaking.2.frequency: 9.32}
  mid_high: {shaking.0.frequency: 9.32, shaking.2.frequency: 13.19}
  high_low: {shaking.0.frequency: 13.19, shaking.2.frequency: 6.59}
  high_mid: {shaking.0.frequency: 13.19, shaking.2.frequency: 9.32}
  high_high: {shaking.0.frequency: 13.19, shaking.2.frequency: 13.19}
