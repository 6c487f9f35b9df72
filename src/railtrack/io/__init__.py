"""Files in and out: model files, NetCDF runs, tables, atomic writes, markdown as HTML."""
