# Quickstart: a 30 cm wide, 12 cm high saturated layer (~400 grains) shaken at Γ = 0.25
# above the compaction threshold, with hydrostatic pore pressure (hpp). Soft contacts
# (k_n = 1e6 N/m, restitution 0.5) keep it to about a minute on two cores.
# Reproduces: shear and compaction above Γc (docs/physics.md §5 A, qualitatively).
name: quickstart
seed: 1
grains:
  diameter: {distribution: truncated_normal, mean: 0.01, std: 0.01, min: 0.008, max: 0.012}
  density: 2640
layer:
  width: 0.3
  height: 0.12
  # sedimented at the run's friction: a looser packing than the papers' phi0 = 0.434, which
  # compacts within the demo's seconds (docs/packing.md)
  preparation: {shake_time: 0.53, gamma: 0.042, frequency: 12.0, relax_time: 0.13,
                deposition_friction: 0.5}
contact: {kn: 1.0e6, kt: 2.64e6, restitution: 0.5, friction: 0.5}
fluid:
  mode: hpp
  permeability: 6.1e-11
shaking:
  - {waveform: one_minus_cos, amplitude: 4.31e-3, frequency: 3.81, duration: 3.0}
output:
  path: quickstart.nc
  interval: 0.01
