"""landsafe.stats: from weighted samples to failure probabilities (thesis 6.1, 6.3, 6.4, 8.2).

Modules: ``weights`` (eq. 6.8, 6.17), ``weighted_ecdf`` (eq. 6.9), ``exceedance`` (eq. 6.10),
``distribution_identification`` (eq. 6.18-6.20), ``probability_curve`` (Tables 6-4..6-6),
``trend`` (eq. 6.21), ``case_statistics`` (per-case record), ``failure_models`` (see docs/statistics.md),
``plots``, ``targets`` (file lists of the Snakemake rules). See docs/statistics.md.
"""
