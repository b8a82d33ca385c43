"""Benchmark of `Model.sweep` against `rotordyn sweep` on the same grid (not a
test: timings vary by machine).

A small sweep of the paper preset (speed × rub stiffness, 40 revolutions at
512 steps, 20 kept) run by the program (`--figures none --quiet`, a fresh
folder each time: process start, model load, the runs, sweep.json, the
journal and the two Parquet tables) and by `Model.sweep`, in memory and into
a folder (`progress=False`); median wall time of 5 repetitions each, on 1 and
on 2 threads. A one-point sweep of 2 revolutions shows the fixed cost.

Usage: python bench/sweep_overhead.py [path/to/rotordyn]
"""

import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import rotordyn


def median_time(f, n=5):
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def main():
    exe = sys.argv[1] if len(sys.argv) > 1 else "rotordyn"
    m = rotordyn.preset("paper")
    work = tempfile.mkdtemp()
    cases = [
        ("4 points, 40 revs", {"speed": [3000.0, 4500.0], "faults.rub[0].k_r": [5e6, 8e7]},
         ["--param", "speed=3000,4500", "--param", "faults.rub[0].k_r=5e6,8e7"],
         dict(revs=40, discard=20, steps_per_rev=512)),
        ("1 point, 2 revs", {"speed": [4500.0]}, ["--param", "speed=4500"],
         dict(revs=2, discard=0, steps_per_rev=512)),
    ]
    for label, params, flags, run in cases:
        opts = ["--revs", str(run["revs"]), "--discard", str(run["discard"]),
                "--steps-per-rev", str(run["steps_per_rev"])]
        for threads in (1, 2):
            out = os.path.join(work, "cli")

            def cli():
                shutil.rmtree(out, ignore_errors=True)
                subprocess.run([exe, "sweep", "paper", *flags, *opts, "--threads", str(threads),
                                "--figures", "none", "--quiet", "--out", out],
                               check=True, capture_output=True)

            pyout = os.path.join(work, "py")

            def py_folder():
                shutil.rmtree(pyout, ignore_errors=True)
                m.sweep(params, **run, threads=threads, out=pyout, progress=False)

            t_cli = median_time(cli)
            t_mem = median_time(lambda: m.sweep(params, **run, threads=threads, progress=False))
            t_dir = median_time(py_folder)
            print(f"{label}, {threads} thread(s): CLI {t_cli * 1e3:.1f} ms, "
                  f"Python in memory {t_mem * 1e3:.1f} ms, Python into a folder "
                  f"{t_dir * 1e3:.1f} ms")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
