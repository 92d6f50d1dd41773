"""Benchmark of the assessment stage: ``python -m landsafe.bench assessment [--size 2500]``.

Times the per-pixel failure maps (all five modes, composite, classes) on a random terrain of
``size`` x ``size`` pixels (default: the 5 x 5 km site at 2 m/px) and eq. 1.3 on a 1 x 1 km
landing zone of 5 m cells, and prints the figures. No timing is asserted anywhere.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from affine import Affine

from landsafe.assessment.failure_maps import MODES, TerrainLayers, classify, composite_map, failure_maps
from landsafe.assessment.safety import aggregate_to_cells, landing_safety

THESIS_MODELS = {  # Tables 8-4, 8-5, 8-6
    "instability": {"kind": "cdf", "family": "lognormal", "params": {"mu": 3.3158, "sigma": 0.2081}},
    "primary_stroke": {"kind": "trend", "a": 5.4e-5, "b": 0.2369},
    "secondary_compression": {"kind": "trend", "a": 1.5e-3, "b": 0.1618},
    "secondary_tension": {"kind": "trend", "a": 7.4e-3, "b": -0.1414},
    "ground_contact": {"kind": "clearance_normal", "mean": 0.523, "std": 0.0134},
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m landsafe.bench assessment", description=__doc__)
    ap.add_argument("--size", type=int, default=2500, help="DTM edge in pixels (2 m/px)")
    ap.add_argument("--zone-cells", type=int, default=200, help="landing-zone edge in 5 m cells")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    n = args.size
    t = TerrainLayers(rng.gamma(2.0, 3.0, (n, n)), rng.uniform(0.2, 2.0, (n, n)), rng.normal(0.0, 0.1, (n, n)),
                      rng.uniform(0.01, 0.1, (n, n)), rng.integers(5, 10, (n, n)).astype(float))
    t0 = time.perf_counter()
    maps = failure_maps(THESIS_MODELS, t)
    maps["any"] = composite_map(maps, list(MODES))
    classify(maps["any"], [0.005, 0.010])
    t_maps = time.perf_counter() - t0
    pix = Affine(2.0, 0.0, 0.0, 0.0, -2.0, 0.0)
    m = args.zone_cells
    off = (n * 2.0 - m * 5.0) / 2
    cell = Affine(5.0, 0.0, off, 0.0, -5.0, -off)
    p0 = rng.random((m, m))
    p0 /= p0.sum()
    t0 = time.perf_counter()
    for name in maps:
        cells = aggregate_to_cells(maps[name], pix, cell, (m, m))
        landing_safety(p0, cells)
        landing_safety(p0[::-1], cells)
    t_safety = time.perf_counter() - t0
    print(f"failure maps: {n}x{n} px = {n * n / 1e6:.2f} Mpx, 5 modes + composite + classes: "
          f"{t_maps:.2f} s ({n * n / 1e6 / t_maps:.2f} Mpx/s)")
    print(f"safety: 6 maps aggregated onto {m}x{m} cells, eq. 1.3 for P0 and P1: {t_safety:.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
