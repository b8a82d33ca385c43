"""Benchmarks of the Python package (not a test: timings vary by machine).

1. Overhead of a `run` call against the `rotordyn run` program on the same
   case (the paper preset at 4500 rpm, 60 revolutions, 30 discarded, 1024
   steps per revolution): median wall time of 3 repetitions each. The
   program also writes probes.parquet, poincare.parquet and summary.json
   (no figure); the Python call encodes the summary and hands the probes
   to numpy. A 2-revolution case shows the fixed cost of a call.
2. Memory of a 10⁶-sample probe: a run keeping 1000 revolutions at 1000
   steps (10⁶ samples per series; 4 probes × displacement and velocity +
   time = 9 series = 72 MB of float64): the resident set before and after
   the call, and whether the arrays are views of the solver's buffers.

Usage: python bench/run_overhead.py [path/to/rotordyn]
"""

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import rotordyn


def rss_mb():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def median_time(f, n=3):
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else "rotordyn"
    m = rotordyn.preset("paper")
    for revs, discard in ((60, 30), (2, 0)):
        out = tempfile.mkdtemp()
        args = [exe, "run", "paper", "--speed", "4500", "--revs", str(revs),
                "--discard", str(discard), "--no-figure", "--out", os.path.join(out, "r")]
        t_cli = median_time(lambda: subprocess.run(args, check=True, capture_output=True))
        t_py = median_time(lambda: m.run(speed=4500, revs=revs, discard=discard))
        print(f"run {revs} revs ({discard} discarded): CLI {t_cli * 1e3:.1f} ms, "
              f"Python {t_py * 1e3:.1f} ms, Python − CLI {1e3 * (t_py - t_cli):+.1f} ms")

    before = rss_mb()
    t0 = time.perf_counter()
    r = m.run(speed=4500, revs=1010, discard=10, steps_per_rev=1000)
    dt = time.perf_counter() - t0
    after = rss_mb()
    y = r.probes["node4.y"]
    series = len(r.probes) + 1
    data_mb = series * y.nbytes / 2**20
    print(f"10^6-sample run: {len(y)} samples × {series} series = {data_mb:.1f} MiB of float64 "
          f"({dt:.1f} s); RSS {before:.0f} → {after:.0f} MiB (+{after - before:.0f} MiB), "
          f"peak {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")
    print(f"node4.y base: {type(y.base).__name__} (a view of the solver's Vec, not a copy); "
          f"owns data: {y.flags['OWNDATA']}")
    assert np.isfinite(y).all()


if __name__ == "__main__":
    main()
