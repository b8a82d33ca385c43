#!/usr/bin/env python3
"""Time PyWavelets on the computation of crates/rotordyn-wavelet/benches/band_energies.rs:
db44 (custom filter bank from the crate's embedded table), level-4 wavelet packet,
mode 'symmetric', 2^20 samples, energy ratio per terminal node in frequency order.

Usage: python3 bench_band_energies.py [--repeat R] [--n N]
"""
import argparse
import math
import pathlib
import re
import statistics
import time

import numpy as np
import pywt

ROOT = pathlib.Path(__file__).resolve().parents[2]
TABLE = ROOT / "crates" / "rotordyn-wavelet" / "src" / "daubechies_table.rs"


def db_rec_lo(n):
    """rec_lo of dbN parsed from the crate's generated table (pywt orientation)."""
    src = TABLE.read_text()
    m = re.search(r"const DB%d: \[f64; %d\] = \[(.*?)\];" % (n, 2 * n), src, re.S)
    if m is None:
        raise SystemExit("db%d not found in %s" % (n, TABLE))
    return [float(v) for v in m.group(1).replace("\n", " ").split(",") if v.strip()]


def wavelet(n):
    rec_lo = db_rec_lo(n)
    L = len(rec_lo)
    rec_hi = [(-1) ** k * rec_lo[L - 1 - k] for k in range(L)]
    return pywt.Wavelet("db%d" % n, filter_bank=[rec_lo[::-1], rec_hi[::-1], rec_lo, rec_hi])


def record(n):
    """Same deterministic record as the Rust benchmark (64-bit LCG noise)."""
    mask = (1 << 64) - 1
    state = 0x2545F4914F6CDD1D
    u = np.empty(n)
    for i in range(n):
        state = (state * 6364136223846793005 + 1442695040888963407) & mask
        u[i] = (state >> 11) / float(1 << 53) - 0.5
    t = np.arange(n) / 1024.0
    w = 2 * math.pi
    return (np.sin(w * 75 * t) + 0.5 * np.sin(w * 150 * t + 1.1)
            + 0.25 * np.sin(w * 225 * t + 2.0) + 0.2 * u)


def band_ratios(x, w, level=4, mode="symmetric"):
    wp = pywt.WaveletPacket(x, w, mode=mode, maxlevel=level)
    e = np.array([np.sum(node.data ** 2) for node in wp.get_level(level, "freq")])
    return e / e.sum()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--n", type=int, default=1 << 20)
    a = ap.parse_args()
    w = wavelet(44)
    x = record(a.n)
    band_ratios(x, w)  # warm-up
    times = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        r = band_ratios(x, w)
        times.append(time.perf_counter() - t0)
    print("pywt %s, numpy %s" % (pywt.__version__, np.__version__))
    print("band ratios db44 L4 symmetric n=%d: min %.1f ms, median %.1f ms over %d runs"
          % (a.n, 1e3 * min(times), 1e3 * statistics.median(times), a.repeat))
    print("ratios (freq order):", " ".join("%.6g" % v for v in r))


if __name__ == "__main__":
    main()
