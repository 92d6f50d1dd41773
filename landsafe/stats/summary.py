"""Markdown summary of per-case statistics (the layout of Table 6-3, for every failure mode).

    python -m landsafe.stats.summary results/statistics/LEM-4C-S*-F-R-L.json [--mode instability]

One row per case: slope, P (eq. 6.9), the eq. 6.10 bound, N, ESS, failed runs.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Mapping, Sequence
from pathlib import Path

from landsafe.campaigns.cases import parse_case
from landsafe.stats.case_statistics import FAILURE_MODES

__all__ = ["summary_rows", "markdown_table"]


def summary_rows(records: Sequence[Mapping], mode: str) -> list[dict]:
    """Rows (sorted by slope) of one failure mode over case records."""
    if mode not in FAILURE_MODES:
        raise ValueError(f"unknown failure mode {mode!r}; known: {sorted(FAILURE_MODES)}")
    rows = []
    for rec in records:
        m = rec["modes"][mode]
        rows.append({"case": rec["case"], "slope_deg": parse_case(rec["case"]).slope_deg,
                     "estimate": m.get("estimate"), "upper_bound": m.get("upper_bound"), "n": m.get("n"),
                     "ess": m.get("ess"), "failed": rec["status_counts"]["failed"]})
    return sorted(rows, key=lambda r: (r["case"].rsplit("-S", 1)[0], r["slope_deg"]))


def markdown_table(rows: Sequence[Mapping], mode: str) -> str:
    lines = [f"| slope [deg] | P_{mode} | P_{mode} {'bound'} | N | ESS | failed runs | case |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['slope_deg']} | {r['estimate']:.4f} | {r['upper_bound']:.4f} | {r['n']} | "
                     f"{r['ess']:.1f} | {r['failed']} | {r['case']} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m landsafe.stats.summary", description=__doc__)
    parser.add_argument("records", nargs="+", help="results/statistics/{case}.json files")
    parser.add_argument("--mode", default=None, help="one failure mode (default: all)")
    args = parser.parse_args(argv)
    records = [json.loads(Path(p).read_text()) for p in args.records]
    for mode in [args.mode] if args.mode else list(FAILURE_MODES):
        print(f"\n{mode}\n")
        print(markdown_table(summary_rows(records, mode), mode))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
