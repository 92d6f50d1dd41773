# Report: `snakemake --report results/report.html` (self-contained HTML).
#
# The landing page is workflow/report/workflow.rst. Captions live in workflow/report/*.rst, one
# per kind of figure or table, each naming the thesis figure/table it corresponds to. Rule files
# mark their outputs with
#     report(results("...png"), caption="../report/<caption>.rst", category="<n> <Stage>",
#            subcategory="...", labels={"site": "{site}", ...})
# (caption paths are relative to the rule file). Categories are numbered in pipeline order:
# 1 Validation, 2 Campaigns, 3 Statistics, 4 Terrain, 5 Dispersion, 6 Assessment.


report: "../report/workflow.rst"
