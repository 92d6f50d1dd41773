"""Benchmarks that print figures: ``python -m landsafe.bench {touchdown,terrain,dispersion,validation,engines,
campaigns,assessment} [options]``.

Each stage's benchmark lives in ``landsafe/bench/<stage>.py`` as ``main(argv)``.
"""

from __future__ import annotations

import importlib
import sys

STAGES = ("touchdown", "terrain", "dispersion", "validation", "engines", "campaigns", "assessment")


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] not in STAGES:
        print(f"usage: python -m landsafe.bench {{{','.join(STAGES)}}} [options]", file=sys.stderr)
        return 2
    module = importlib.import_module(f"landsafe.bench.{argv[0]}")
    return int(module.main(argv[1:]) or 0)


if __name__ == "__main__":
    sys.exit(main())
