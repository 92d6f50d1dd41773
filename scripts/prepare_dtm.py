"""Snakemake shim of rule prepare_dtm: ingest a user DTM (any GDAL raster) -> dem.tif (heights in m), quality.tif."""

from landsafe.terrain.stage import run_prepare_dtm

run_prepare_dtm(snakemake)  # noqa: F821 (injected by Snakemake)
