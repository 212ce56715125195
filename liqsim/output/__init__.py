"""Result files (NetCDF), checkpoints and packings (HDF5)."""
