"""Snakemake shim of rule `dispersion`: P0, HDA gates, P1, encounter curves and plots (8.3)."""

from landsafe.dispersion.config import DispersionConfig
from landsafe.dispersion.stage import build_dispersion
from landsafe.logs import setup_logging
from landsafe.provenance import provenance

sm = snakemake  # noqa: F821 (the snakemake object)
log = setup_logging(sm.log[0])
build_dispersion(sm.input, sm.output, DispersionConfig.model_validate(sm.params.dispersion), sm.params.landing_zone,
                 sm.wildcards.site, provenance(sm.config, site=sm.wildcards.site, stage="dispersion"), log)
