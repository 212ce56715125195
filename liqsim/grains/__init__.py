"""Grains: state, size distribution, wall, DEM kernels, contact search, packing preparation."""
