"""Snakemake shim of rule characterize_site: slope, roughness and sigmas of a site (thesis 7.2) -> five GeoTIFFs."""

from landsafe.terrain.stage import run_characterize_site

run_characterize_site(snakemake)  # noqa: F821 (injected by Snakemake)
