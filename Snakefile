# landsafe: touchdown campaigns -> failure statistics -> site rasters -> HDA dispersion -> safety.
# The rules are thin; all logic lives in the `landsafe` package. See README.md.
from snakemake.utils import min_version

from landsafe.config import config_dict, load_config

min_version("9.0")


# A --configfile on the command line replaces the default case study rather than being merged
# into it (merging would, e.g., keep the default site's 5 x 5 km DTM in a CI run).
if not workflow.overwrite_configfiles:

    configfile: "config/config.yaml"


# Validate against the schema and fill every default before any job is scheduled: the only
# validation. Rules hand the jobs CONFIG's typed sections (`Section(CONFIG.terrain)`, a dict that
# carries its model: landsafe.schema.Section); `config` is its plain dict (provenance, targets).
CONFIG = load_config(config, base_dir=workflow.basedir)
config.clear()
config.update(config_dict(CONFIG))


include: "workflow/rules/common.smk"
include: "workflow/rules/touchdown.smk"
include: "workflow/rules/campaigns.smk"
include: "workflow/rules/statistics.smk"
include: "workflow/rules/terrain.smk"
include: "workflow/rules/dispersion.smk"
include: "workflow/rules/assessment.smk"
include: "workflow/rules/report.smk"


rule all:
    input:
        touchdown_targets(),
        campaigns_targets(),
        statistics_targets(),
        terrain_targets(),
        dispersion_targets(),
        assessment_targets(),
    default_target: True
