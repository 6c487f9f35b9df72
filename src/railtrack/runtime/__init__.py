"""Process concerns: BLAS threads, progress lines, Snakemake locks."""
