# Rules of the terrain stage: landing-site characterisation (thesis ch. 7, 8.1, 9.3; docs/terrain.md).
#
#   site DTM  -> results/terrain/{site}/dem.tif, quality.tif   (synthetic_site | prepare_dtm)
#   dem.tif   -> slope, slope_sigma, roughness, roughness_sigma, n_inliers .tif   (characterize_site)
#   rasters   -> statistics.csv (+ .json), plots/maps.png, plots/distributions.png (terrain_statistics)
#   dem.tif   -> illumination.tif (uint8), hillshade.tif            (illumination)

from functools import partial

from landsafe.terrain import targets as terrain_files

TERRAIN_RASTERS = terrain_files.TERRAIN_RASTERS
terrain_targets = partial(terrain_files.terrain_targets, config)


rule synthetic_site:
    output:
        dem=results("terrain/{site}/dem.tif"),
        quality=results("terrain/{site}/quality.tif"),
    params:
        site=partial(terrain_files.site_params, CONFIG),
    log:
        "logs/synthetic_site/{site}.log",
    benchmark:
        "benchmarks/synthetic_site/{site}.tsv"
    wildcard_constraints:
        site=terrain_files.site_constraint(config, "synthetic"),
    resources:
        mem_mb=2500,
        runtime=10,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/synthetic_site.py"


rule prepare_dtm:
    input:
        partial(terrain_files.user_site_files, config),
    output:
        dem=results("terrain/{site}/dem.tif"),
        quality=results("terrain/{site}/quality.tif"),
    params:
        site=partial(terrain_files.site_params, CONFIG),
    log:
        "logs/prepare_dtm/{site}.log",
    benchmark:
        "benchmarks/prepare_dtm/{site}.tsv"
    wildcard_constraints:
        site=terrain_files.site_constraint(config, "dtm"),
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/prepare_dtm.py"


rule characterize_site:
    input:
        dem=results("terrain/{site}/dem.tif"),
        lander=lambda wildcards: lander_file(config["terrain"]["lander"]),
    output:
        **{name: results(f"terrain/{{site}}/{name}.tif") for name in TERRAIN_RASTERS},
    params:
        terrain=Section(CONFIG.terrain),
    log:
        "logs/characterize_site/{site}.log",
    benchmark:
        "benchmarks/characterize_site/{site}.tsv"
    threads: config["terrain"]["threads"]
    resources:
        mem_mb=2000,
        runtime=20,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/characterize_site.py"


rule terrain_statistics:
    input:
        **{name: results(f"terrain/{{site}}/{name}.tif") for name in TERRAIN_RASTERS},
    output:
        table=report(results("terrain/{site}/statistics.csv"), caption="../report/terrain_statistics.rst",
                     category="4 Terrain", labels={"site": "{site}", "figure": "statistics table"}),
        table_json=results("terrain/{site}/statistics.json"),
        maps=report(results("terrain/{site}/plots/maps.png"), caption="../report/terrain_maps.rst",
                    category="4 Terrain", labels={"site": "{site}", "figure": "maps"}),
        distributions=report(results("terrain/{site}/plots/distributions.png"),
                             caption="../report/terrain_statistics.rst", category="4 Terrain",
                             labels={"site": "{site}", "figure": "distributions"}),
    params:
        site=partial(terrain_files.site_params, CONFIG),
        terrain=Section(CONFIG.terrain),
    log:
        "logs/terrain_statistics/{site}.log",
    benchmark:
        "benchmarks/terrain_statistics/{site}.tsv"
    resources:
        mem_mb=2500,
        runtime=10,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/terrain_statistics.py"


rule illumination:
    input:
        dem=results("terrain/{site}/dem.tif"),
        image=partial(terrain_files.user_illumination, config),
    output:
        illumination=results("terrain/{site}/illumination.tif"),
        hillshade=results("terrain/{site}/hillshade.tif"),
    params:
        site=partial(terrain_files.site_params, CONFIG),
    log:
        "logs/illumination/{site}.log",
    benchmark:
        "benchmarks/illumination/{site}.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/illumination.py"
