# Rules of the dispersion stage (thesis 8.3, Annex A5): initial dispersion P0 (eq. 8.8), the HDA
# decision gates (eq. 8.9, A5 eq. 7), the encounter curves of Fig. 8-14 and Figs. 8-12/8-13.

from functools import partial

from landsafe.dispersion import targets as dispersion_files
from landsafe.terrain import targets as terrain_files


dispersion_targets = partial(dispersion_files.dispersion_targets, config)


rule dispersion:
    input:
        slope=results("terrain/{site}/slope.tif"),
        roughness=results("terrain/{site}/roughness.tif"),
        illumination=results("terrain/{site}/illumination.tif"),
        hillshade=results("terrain/{site}/hillshade.tif"),
    output:
        p0=results("dispersion/{site}/p0.tif"),
        p1=results("dispersion/{site}/p1.tif"),
        encounter=report(results("dispersion/{site}/encounter.csv"), caption="../report/encounter.rst",
                         category="5 Dispersion", labels={"site": "{site}", "figure": "encounter table"}),
        encounter_json=results("dispersion/{site}/encounter.json"),
        summary=results("dispersion/{site}/summary.json"),
        cells_png=report(results("dispersion/{site}/cells.png"), caption="../report/dispersion_maps.rst",
                         category="5 Dispersion", labels={"site": "{site}", "figure": "P0 and P1 maps"}),
        contours_png=report(results("dispersion/{site}/contours.png"), caption="../report/dispersion_contours.rst",
                            category="5 Dispersion", labels={"site": "{site}", "figure": "contours"}),
        encounter_png=report(results("dispersion/{site}/encounter.png"), caption="../report/encounter.rst",
                             category="5 Dispersion", labels={"site": "{site}", "figure": "encounter curves"}),
    params:
        dispersion=Section(CONFIG.dispersion),
        landing_zone=partial(terrain_files.landing_zone_params, CONFIG),
    log:
        "logs/dispersion/{site}.log",
    benchmark:
        "benchmarks/dispersion/{site}.tsv"
    resources:
        mem_mb=4000,
        runtime=30,
    threads: 1
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/dispersion.py"
