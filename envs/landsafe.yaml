# Conda environment for `snakemake --sdm conda`: the same pins as pyproject.toml.
name: landsafe
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - drake==1.51.1
      - snakemake==9.27.1
      - snakemake-executor-plugin-slurm==2.8.0
      - numpy==2.4.6
      - scipy==1.17.1
      - xarray==2026.9.0
      - netcdf4==1.7.5.1.post1
      - rasterio==1.4.4
      - rioxarray==0.19.0
      - pyproj==3.7.2
      - numba==0.68.1
      - matplotlib==3.11.2
      - pandas==3.1.2
      - pydantic==2.13.4
      - PyYAML==6.0.3
      - -e ..
