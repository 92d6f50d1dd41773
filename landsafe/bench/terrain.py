"""Benchmark of the slope/roughness filter: ``python -m landsafe.bench terrain [options]``.

Generates the default synthetic site (5 x 5 km at 2 m/px = 6.25 Mpx, ``SyntheticSiteConfig()``)
and times ``characterize`` (all five outputs, eq. 7.1-7.13), numba compilation excluded (warmed
up on a small raster first); prints Mpx/s per footprint and thread count. The default footprints
give n = 3 (the RLL's 5.6 m at 2 m/px, on the whole site), n = 7 and n = 15 (on a crop of the
site). One thread: the CPU-time figure is the single-core speed (the honest figure on a shared
machine). Several threads: the CPU time sums over the threads, so its figure shows the overhead
of the split (equal to one thread's when there is none); the speed-up is the ratio of wall
times, which needs free cores to mean anything; "cpu path" is the CPU time along the critical
path (the busiest thread's kernel time plus the serial rest) and "speed-up cpu" its ratio to one
thread's: the speed-up that two free cores would give, measurable on a shared machine.
It also prints the slope/roughness statistics of the site (Fig. 7-15 style quantiles).
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def _timed(fn, repeat: int) -> tuple[float, float]:
    """Best wall time and best CPU time of this process (s); on a shared machine the CPU time is
    the better measure of single-core speed."""
    wall = cpu = float("inf")
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall, cpu = min(wall, time.perf_counter() - w0), min(cpu, time.process_time() - c0)
    return wall, cpu


def _critical_path_cpu(fn) -> float:
    """CPU time (s) of one run of ``fn`` along its critical path: the kernel's CPU time in the
    busiest thread plus the CPU time spent outside the kernel (padding, conversion: serial). On a
    shared machine this estimates the wall time on free cores, where a wall clock cannot."""
    import threading

    from landsafe.terrain import characterize as ch

    kernel, per_thread, lock = ch.robust_filter, {}, threading.Lock()

    def timed(*args):
        c0 = time.thread_time()
        kernel(*args)
        dt = time.thread_time() - c0
        with lock:
            per_thread[threading.get_ident()] = per_thread.get(threading.get_ident(), 0.0) + dt

    ch.robust_filter = timed
    try:
        c0 = time.process_time()
        fn()
        total = time.process_time() - c0
    finally:
        ch.robust_filter = kernel
    return max(per_thread.values()) + max(total - sum(per_thread.values()), 0.0)


def main(argv: list[str] | None = None) -> int:
    from landsafe.terrain.characterize import characterize, characterize_array, window_size
    from landsafe.terrain.config import SyntheticSiteConfig
    from landsafe.terrain.synthetic import generate_site

    parser = argparse.ArgumentParser(prog="python -m landsafe.bench terrain", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--size", type=float, default=5000.0, help="site edge in m (default 5000)")
    parser.add_argument("--pixel-size", type=float, default=2.0, help="DTM resolution in m (default 2)")
    parser.add_argument("--footprints", type=float, nargs="+", default=[5.6, 13.6, 29.6],
                        help="footprints d_FP in m; the first runs on the whole site, the others on --crop")
    parser.add_argument("--crop", type=int, default=500, help="edge in px of the crop for the larger footprints")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="thread counts (terrain.threads)")
    parser.add_argument("--repeat", type=int, default=2, help="timing repetitions (best is reported)")
    args = parser.parse_args(argv)

    start = time.perf_counter()
    dem = generate_site(SyntheticSiteConfig(size=args.size, pixel_size=args.pixel_size))
    print(f"synthetic site {dem.shape[0]} x {dem.shape[1]} px ({dem.size / 1e6:.2f} Mpx) generated in "
          f"{time.perf_counter() - start:.1f} s: {dem.attrs['n_craters']} craters, {dem.attrs['n_boulders']} "
          f"boulders, {100 * dem.attrs['nodata_fraction']:.1f} % nodata")
    p = args.pixel_size
    print(f"{'d_FP [m]':>9} {'n':>3} {'threads':>7} {'pixels':>10} {'wall [s]':>9} {'cpu [s]':>8} {'Mpx/s':>7} "
          f"{'Mpx/s cpu':>9} {'speed-up':>8} {'cpu path':>8} {'speed-up cpu':>12}")
    for k, d_fp in enumerate(args.footprints):
        n = window_size(d_fp, p)
        characterize_array(np.zeros((2 * n, 2 * n)), p, d_fp)          # compile / load the cache
        z = dem if k == 0 else dem[:args.crop, :args.crop]
        one_wall = one_path = None
        for threads in args.threads:
            wall, cpu = _timed(lambda: characterize(z, d_fp, threads=threads), args.repeat)
            path = min(_critical_path_cpu(lambda: characterize(z, d_fp, threads=threads)) for _ in range(args.repeat))
            one_wall = wall if one_wall is None else one_wall
            one_path = path if one_path is None else one_path
            print(f"{d_fp:9.2f} {n:3d} {threads:7d} {z.size:10d} {wall:9.3f} {cpu:8.3f} {z.size / wall / 1e6:7.2f} "
                  f"{z.size / cpu / 1e6:9.2f} {one_wall / wall:8.2f} {path:8.3f} {one_path / path:12.2f}", flush=True)
        if k == 0:
            result = characterize(dem, d_fp)
    print(f"statistics of the site at d_FP = {args.footprints[0]} m (all valid nodes):")
    for name in ("slope", "slope_sigma", "roughness", "roughness_sigma", "n_inliers"):
        v = result[name].values
        v = v[np.isfinite(v)]
        q = np.percentile(v, [5, 50, 90, 95])
        print(f"  {name:16s} [{result[name].attrs['units']}]: valid {v.size / result[name].size:.3f}, "
              f"p05 {q[0]:.3g}, median {q[1]:.3g}, p90 {q[2]:.3g}, p95 {q[3]:.3g}")
    return 0
