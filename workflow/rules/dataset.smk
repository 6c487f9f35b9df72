# results/study.nc: the study's design, every run's maxima and the effects in one NetCDF file for xarray
# users (railtrack.io.study_netcdf; CF-1.8).


rule study_dataset:
    input:
        design="results/design/design.csv",
        responses="results/responses.csv",
        effects="results/effects.csv",
        code=package_files("io/study_netcdf.py", "io/netcdf.py"),
    output:
        "results/study.nc",
    log:
        "logs/study_dataset.log",
    conda:
        RAILTRACK_ENV
    params:
        factors=lambda w: plain(config["factors"]),
    script:
        "../scripts/study_dataset.py"
