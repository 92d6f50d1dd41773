# Rules of the statistics stage: weights, ECDFs, bounds and P_fail(slope) models (thesis 6.3, 8.2).
# The GNC dispersion enters here (params), never in a simulation rule (docs/statistics.md).

from functools import partial

from landsafe.campaigns import targets as campaigns_files
from landsafe.stats import targets as statistics_files


wildcard_constraints:
    group=statistics_files.group_pattern(config),


statistics_targets = partial(statistics_files.statistics_targets, config)


rule case_statistics:
    input:
        campaign=results("campaigns/{case}.nc"),
        lander=lambda wildcards: campaigns_files.case_lander_file(config, wildcards.case),
    output:
        json=results(statistics_files.CASE_STATISTICS),
        ecdf=report(results(statistics_files.CASE_ECDF), caption="../report/statistics_ecdf.rst",
                    category="3 Statistics", subcategory="{case}", labels={"case": "{case}", "figure": "ECDF"}),
        qq=report(results(statistics_files.CASE_QQ), caption="../report/statistics_qq.rst",
                  category="3 Statistics", subcategory="{case}", labels={"case": "{case}", "figure": "QQ"}),
    params:
        gnc=Section(CONFIG.gnc),
        statistics=Section(CONFIG.statistics),
    log:
        "logs/case_statistics/{case}.log",
    benchmark:
        "benchmarks/case_statistics/{case}.tsv"
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/case_statistics.py"


rule failure_models:
    input:
        unpack(lambda wildcards: statistics_files.group_statistics_files(config, wildcards.group)),
    output:
        json=results(statistics_files.FAILURE_MODEL),
        plot=report(results(statistics_files.GROUP_PFAIL), caption="../report/statistics_pfail.rst",
                    category="3 Statistics", subcategory="P_fail(slope)", labels={"group": "{group}"}),
    params:
        group=lambda wildcards: statistics_files.group_section(CONFIG, wildcards.group),
        gnc=Section(CONFIG.gnc),
        statistics=Section(CONFIG.statistics),
    log:
        "logs/failure_models/{group}.log",
    benchmark:
        "benchmarks/failure_models/{group}.tsv"
    resources:
        mem_mb=500,
        runtime=5,
    conda:
        "../../envs/landsafe.yaml"
    script:
        "../../scripts/failure_models.py"
