#!/usr/bin/env bash
# PyWavelets timing of the rotordyn-wavelet benchmark (db44, level 4, symmetric,
# 2^20 samples). Installs PyWavelets with pip, then runs the timing script.
# Compare with: cargo bench -p rotordyn-wavelet --bench band_energies -- --measurement-time 5 --warm-up-time 1
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
python3 -m pip install --quiet --disable-pip-version-check "PyWavelets>=1.8" numpy
exec python3 "$here/bench_band_energies.py" "$@"
