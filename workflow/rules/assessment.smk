# Rules of the assessment stage (thesis 8.2, 8.4): failure maps on the DTM grid, then the
# landing-safety table of eq. 1.3 with the P0/P1 dispersions.
#
# failure_maps reads the terrain rasters and failure models; safety reads the maps and the
# dispersions. A change to the GNC or HDA dispersion therefore reruns `safety` only.
# Both take the typed section `assessment` without `sites` (it only chooses the targets, so
# editing it reruns nothing); failure_maps also the site's landing zone.

from functools import partial

from landsafe.assessment import targets as assessment_files
from landsafe.terrain import targets as terrain_files

assessment_targets = partial(assessment_files.assessment_targets, config)


rule failure_maps:
    input:
        slope=results("terrain/{site}/slope.tif"),
        slope_sigma=results("terrain/{site}/slope_sigma.tif"),
        roughness=results("terrain/{site}/roughness.tif"),
        roughness_sigma=results("terrain/{site}/roughness_sigma.tif"),
        n_inliers=results("terrain/{site}/n_inliers.tif"),
        hillshade=results("terrain/{site}/hillshade.tif"),
        model_instability=assessment_files.failure_model_file(config, "instability"),
        model_ground_contact=assessment_files.failure_model_file(config, "ground_contact"),
        model_primary_stroke=assessment_files.failure_model_file(config, "primary_stroke"),
        model_secondary_compression=assessment_files.failure_model_file(config, "secondary_compression"),
        model_secondary_tension=assessment_files.failure_model_file(config, "secondary_tension"),
    output:
        instability=results("assessment/{site}/failure_instability.tif"),
        ground_contact=results("assessment/{site}/failure_ground_contact.tif"),
        primary_stroke=results("assessment/{site}/failure_primary_stroke.tif"),
        secondary_compression=results("assessment/{site}/failure_secondary_compression.tif"),
        secondary_tension=results("assessment/{site}/failure_secondary_tension.tif"),
        composite=results("assessment/{site}/composite.tif"),
        composite_upper=results("assessment/{site}/composite_upper.tif"),
        instability_upper=results("assessment/{site}/failure_instability_upper.tif"),
        ground_contact_upper=results("assessment/{site}/failure_ground_contact_upper.tif"),
        primary_stroke_upper=results("assessment/{site}/failure_primary_stroke_upper.tif"),
        secondary_compression_upper=results("assessment/{site}/failure_secondary_compression_upper.tif"),
        secondary_tension_upper=results("assessment/{site}/failure_secondary_tension_upper.tif"),
        classes=results("assessment/{site}/composite_classes.tif"),
        summary=results("assessment/{site}/failure_maps.json"),
        png=report(
            results("assessment/{site}/failure_maps.png"),
            caption="../report/failure_maps.rst",
            category="6 Assessment",
            subcategory="Failure maps (Fig. 8-9)",
            labels={"site": "{site}", "figure": "failure classes per mode and composite"},
        ),
    params:
        assessment=Section(CONFIG.assessment, exclude={"sites"}),
        landing_zone=partial(terrain_files.landing_zone_params, CONFIG),
    log:
        "logs/failure_maps/{site}.log",
    benchmark:
        "benchmarks/failure_maps/{site}.tsv"
    resources:
        mem_mb=4000,
        runtime=15,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/failure_maps.py"


rule safety:
    input:
        instability=results("assessment/{site}/failure_instability.tif"),
        ground_contact=results("assessment/{site}/failure_ground_contact.tif"),
        primary_stroke=results("assessment/{site}/failure_primary_stroke.tif"),
        secondary_compression=results("assessment/{site}/failure_secondary_compression.tif"),
        secondary_tension=results("assessment/{site}/failure_secondary_tension.tif"),
        composite=results("assessment/{site}/composite.tif"),
        composite_upper=results("assessment/{site}/composite_upper.tif"),
        instability_upper=results("assessment/{site}/failure_instability_upper.tif"),
        ground_contact_upper=results("assessment/{site}/failure_ground_contact_upper.tif"),
        primary_stroke_upper=results("assessment/{site}/failure_primary_stroke_upper.tif"),
        secondary_compression_upper=results("assessment/{site}/failure_secondary_compression_upper.tif"),
        secondary_tension_upper=results("assessment/{site}/failure_secondary_tension_upper.tif"),
        summary=results("assessment/{site}/failure_maps.json"),
        p0=results("dispersion/{site}/p0.tif"),
        p1=results("dispersion/{site}/p1.tif"),
    output:
        csv=report(
            results("assessment/{site}/safety.csv"),
            caption="../report/safety.rst",
            category="6 Assessment",
            subcategory="Safety (Table 8-8)",
            labels={"site": "{site}", "table": "P_safe per failure mode, without and with HDA"},
        ),
        json=results("assessment/{site}/safety.json"),
        md=results("assessment/{site}/safety.md"),
        png=report(
            results("assessment/{site}/contributions.png"),
            caption="../report/contributions.rst",
            category="6 Assessment",
            subcategory="Safety (Table 8-8)",
            labels={"site": "{site}", "figure": "P_land x P_fail per cell"},
        ),
    params:
        assessment=Section(CONFIG.assessment, exclude={"sites"}),
    log:
        "logs/safety/{site}.log",
    benchmark:
        "benchmarks/safety/{site}.tsv"
    resources:
        mem_mb=4000,
        runtime=10,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/safety.py"
