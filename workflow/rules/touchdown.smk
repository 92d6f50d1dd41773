# Rules of the touchdown stage: the LEM-4C drop-test validation (thesis ch. 4-5; docs/touchdown.md).
#
#   lander spec -> results/validation/lem4c/{drop_tests.csv, consistency.csv, test{n}.nc, test{n}.png}

from functools import partial

from landsafe.touchdown.validation import targets as touchdown_files

touchdown_targets = partial(touchdown_files.touchdown_targets, config)


rule validate_lem4c:
    input:
        lander=partial(touchdown_files.validation_lander, config),
    output:
        **touchdown_files.validation_files(config),
    params:
        validation=config["validation"],
        touchdown=config["touchdown"],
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
