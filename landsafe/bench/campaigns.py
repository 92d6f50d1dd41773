"""Benchmark of a case's sampling with the real simulator: prints wall time per touchdown.

    python -m landsafe.bench campaigns RLL-S20-C40-R-L --samples 6 --lander config/landers/rll.yaml
    python -m landsafe.bench campaigns RLL-S20-C40-R-L --samples 40 --proposal shell --lander ...

``--proposal`` picks the sampling proposal (default mixture, the config default; shell = the
thesis's uniform box with its Table 6-1 ranges), so the cost of their touchdowns can be compared.

Prints figures only (no assertion): samples, status counts, seconds per sample, and the
projected single-core wall time of a 300-sample case.
"""

from __future__ import annotations

import argparse
import time


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m landsafe.bench campaigns", description=__doc__)
    parser.add_argument("case", help="case id, e.g. RLL-S20-C40-R-L")
    parser.add_argument("--samples", type=int, default=6)
    parser.add_argument("--lander", required=True, help="lander spec YAML")
    parser.add_argument("--seed", type=int, default=20260101)
    parser.add_argument("--proposal", choices=("mixture", "gnc", "shell"), default="mixture",
                        help="sampling proposal (default: the config default, mixture)")
    parser.add_argument("--first", type=int, default=0, help="index of the first sample (skip warm-up samples)")
    args = parser.parse_args(argv)

    from landsafe.campaigns.aggregate import status_counts
    from landsafe.campaigns.shards import run_case_shard

    sampling = {"n_samples": args.first + args.samples, "shard_size": args.samples, "proposal": args.proposal}
    if args.first % args.samples:
        parser.error("--first must be a multiple of --samples (whole shards)")
    t0 = time.perf_counter()
    ds = run_case_shard(args.case, args.first // args.samples, args.seed, sampling, args.lander)
    wall = time.perf_counter() - t0
    per = wall / args.samples
    print(f"case {args.case} ({args.proposal}): {args.samples} samples in {wall:.1f} s ({per:.2f} s/sample, first includes JIT "
          f"warm-up); status {status_counts(ds)}; 300 samples ~ {300 * per / 60:.1f} min on one core")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
