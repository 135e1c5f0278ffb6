#!/usr/bin/env python3
"""Speed of the Python package (figures for docs/speed.md, "Python package").

1. ``Scenario.fly()`` from Python against the same library call made from Rust
   (``hyflight_sim::Scenario::fly``, what ``hyflight simulate`` calls; timed inside the extension,
   no Python in the loop), best of N each, interleaved; plus ``hyflight simulate`` as a whole
   process (start-up, flight, CSV, JSON, plots) for scale.
2. ``hyflight.rocket_batch`` on the 20 000 frozen cases of tools/cea/bench_vs_cea.py against NASA
   CEA's own Python API (``pip install cea``) on the same rows, in one run, with a sample checked
   for agreement (0.1 %).

Usage: python3 python/bench/bench_speed.py [--repeats 20] [--hyflight target/release/hyflight]
"""
import argparse
import statistics
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import hyflight
from hyflight import _hyflight

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CASES = ["cases/appendix_a.toml", "cases/paper/m2100_of1.9_controlled.toml"]


def best(f, n):
    b = float("inf")
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        b = min(b, time.perf_counter() - t0)
    return b


def bench_fly(repeats, exe):
    print("## Scenario.fly(): Python against the same call from Rust "
          f"({repeats} of each, interleaved; min and median)")
    for case in CASES:
        s = hyflight.Scenario.load(os.path.join(REPO, case))
        s.fly()  # warm
        py, rs = [], []
        for _ in range(repeats):
            t0 = time.perf_counter()
            f = s.fly()
            py.append(time.perf_counter() - t0)
            del f
            rs.append(_hyflight._native_fly_seconds(s._s, 1))
        f = s.fly()
        traj = best(lambda: f._f.trajectory_columns(), 5)
        mp, mr = statistics.median(py), statistics.median(rs)
        line = (f"{case}: python min {min(py) * 1e3:.2f} / median {mp * 1e3:.2f} ms, "
                f"rust min {min(rs) * 1e3:.2f} / median {mr * 1e3:.2f} ms, "
                f"median ratio {mp / mr:.3f}; trajectory to numpy {traj * 1e3:.2f} ms")
        if exe and os.path.exists(exe):
            with tempfile.TemporaryDirectory() as d:
                cli = best(lambda: subprocess.run([exe, "simulate", os.path.join(REPO, case), "--out", d],
                                                  check=True, capture_output=True), 3)
            line += f"; `hyflight simulate` whole process {cli * 1e3:.0f} ms"
        print(line)


def bench_batch():
    sys.path.insert(0, os.path.join(REPO, "tools", "cea"))
    import bench_vs_cea as b  # the CEA side and the grid of tools/cea/bench_vs_cea.py

    cases = b.grid(50, 20, 20)
    n = len(cases)
    table = {
        "fuel": [b.FUEL] * n,
        "fuel_temperature_K": np.full(n, b.T_REACTANT),
        "oxidizer": [b.OX] * n,
        "oxidizer_temperature_K": np.full(n, b.T_REACTANT),
        "products": ["paper"] * n,
        "of": np.array([c[0] for c in cases]),
        "chamber_pressure_Pa": np.array([c[1] for c in cases]),
        "area_ratio": np.array([c[2] for c in cases]),
        "frozen": np.ones(n, dtype=bool),
    }
    hyflight.rocket_batch({k: v[:100] for k, v in table.items()})  # warm (database parsed once)
    t0 = time.perf_counter()
    out = hyflight.rocket_batch(table)
    t_hy = time.perf_counter() - t0
    t_cea, ce = b.run_cea(cases)
    cols = ["chamber_temperature_K", "throat_temperature_K", "exit_temperature_K", "cstar_m_s",
            "isp_vacuum_m_s", "throat_viscosity_Pa_s"]
    worst = [0.0] * 6
    checked = 0
    for k in range(0, n, 97):
        if ce[k] is None or out["error"][k]:
            continue
        checked += 1
        for i, c in enumerate(cols):
            worst[i] = max(worst[i], abs(out[c][k] / ce[k][i] - 1.0))
    failed = int(sum(1 for e in out["error"] if e))
    print(f"## rocket_batch vs NASA CEA {b.cea.__version__}, {n} frozen cases, one run")
    print(f"hyflight.rocket_batch (dict of numpy columns in, dict out, {os.cpu_count()} cores): "
          f"{t_hy:.3f} s ({t_hy / n * 1e6:.1f} us/case), {failed} failed")
    print(f"NASA CEA Python RocketSolver: {t_cea:.3f} s ({t_cea / n * 1e6:.1f} us/case)")
    print(f"ratio CEA/hyflight: {t_cea / t_hy:.1f}x")
    print(f"sample of {checked}: worst relative difference " +
          ", ".join(f"{c} {w:.1e}" for c, w in zip(cols, worst)))
    return t_cea / t_hy, max(worst[:5])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=60)
    ap.add_argument("--hyflight", default=os.path.join(REPO, "target", "release", "hyflight"))
    ap.add_argument("--skip-cea", action="store_true")
    a = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    bench_fly(a.repeats, a.hyflight)
    if not a.skip_cea:
        ratio, worst = bench_batch()
        ok = ratio >= 4.0 and worst < 1e-3
        print("PASS" if ok else "FAIL")
        sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
