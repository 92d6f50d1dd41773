# Rules of the touchdown stage: the LEM-4C drop-test validation (thesis ch. 4-5; docs/touchdown.md).
#
#   lander spec -> results/validation/lem4c/{drop_tests.csv, consistency.csv, test{n}.nc, test{n}.png}
#   lander spec -> results/validation/lem4c/test{n}.html (Meshcat animations, rule animate_drop_tests)

from functools import partial
from pathlib import Path

from landsafe.touchdown.validation import targets as touchdown_files

touchdown_targets = partial(touchdown_files.touchdown_targets, config)
VALIDATION_FILES = touchdown_files.validation_files(config)


rule validate_lem4c:
    input:
        lander=partial(touchdown_files.validation_lander, config),
    output:
        drop_tests=report(VALIDATION_FILES["drop_tests"], caption="../report/validation_drop_tests.rst",
                          category="1 Validation", labels={"table": "drop tests"}),
        consistency=report(VALIDATION_FILES["consistency"], caption="../report/validation_consistency.rst",
                           category="1 Validation", labels={"table": "consistency"}),
        series=VALIDATION_FILES["series"],
        plots=[report(path, caption="../report/validation_timeseries.rst", category="1 Validation",
                      labels={"figure": Path(path).stem}) for path in VALIDATION_FILES["plots"]],
    params:
        validation=Section(CONFIG.validation),
        touchdown=Section(CONFIG.touchdown),
    log:
        "logs/validate_lem4c/validate_lem4c.log",
    benchmark:
        "benchmarks/validate_lem4c/validate_lem4c.tsv"
    resources:
        mem_mb=1500,
        runtime=15,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/validate_lem4c.py"


rule animate_drop_tests:
    input:
        lander=partial(touchdown_files.validation_lander, config),
    output:
        animations=VALIDATION_FILES["animations"],
    params:
        validation=Section(CONFIG.validation),
        touchdown=Section(CONFIG.touchdown),
    log:
        "logs/animate_drop_tests/animate_drop_tests.log",
    benchmark:
        "benchmarks/animate_drop_tests/animate_drop_tests.tsv"
    resources:
        mem_mb=1500,
        runtime=15,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/animate_drop_tests.py"
