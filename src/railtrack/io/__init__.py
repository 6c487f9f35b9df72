"""Files in and out: model files, NetCDF runs, atomic writes."""
