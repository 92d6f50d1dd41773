"""Benchmark of a case's sampling with the real simulator: prints wall time per touchdown.

    python -m landsafe.bench campaigns RLL-S20-C40-R-L --samples 6 --lander config/landers/rll.yaml
    python -m landsafe.bench campaigns RLL-S20-C40-R-L --samples 40 --warmup --proposal shell --lander ...

``--proposal`` picks the sampling proposal (default mixture, the config default; shell = the
thesis's uniform box with its Table 6-1 ranges), so the cost of their touchdowns can be compared;
the CPU seconds of the process are printed beside the wall time, for a shared host.

Prints figures only (no assertion): samples, status counts, seconds per sample, and the
projected single-core wall time of a case of the default ``sampling.n_samples``.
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
    parser.add_argument("--warmup", action="store_true", help="run 2 samples first, so that JIT time is not timed")
    args = parser.parse_args(argv)

    from landsafe.campaigns.aggregate import status_counts
    from landsafe.campaigns.config import SamplingConfig
    from landsafe.campaigns.shards import run_case_shard

    sampling = {"n_samples": args.samples, "shard_size": args.samples, "proposal": args.proposal}
    per_case = SamplingConfig().n_samples
    if args.warmup:
        run_case_shard(args.case, 0, args.seed, {**sampling, "n_samples": 2, "shard_size": 2}, args.lander)
    t0, c0 = time.perf_counter(), time.process_time()
    ds = run_case_shard(args.case, 0, args.seed, sampling, args.lander)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    per = wall / args.samples
    print(f"case {args.case} ({args.proposal}): {args.samples} samples in {wall:.1f} s wall, {cpu:.1f} s CPU "
          f"({per:.2f} s/sample wall, {cpu / args.samples:.3f} s/sample CPU{'' if args.warmup else ', JIT included'}"
          f"); status {status_counts(ds)}; {per_case} samples ~ {per_case * per / 60:.1f} min on one core")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
