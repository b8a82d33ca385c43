#!/usr/bin/env bash
# Dask: examples/dask/sweep_dask.py maps a sweep's shards over a LocalCluster
# of 2 worker processes; the merge must equal the unsharded sweep byte for
# byte, also after a shard killed mid-run is retried (tests/cluster/test_dask.py).
#
#   bash tests/cluster/dask.sh [path/to/rotordyn]   # default target/debug/rotordyn
#
# Installs dask[distributed] into a fresh virtual environment; skips (exit 0,
# with a message) only when it cannot be installed. About 1 min.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
BIN=${1:-$ROOT/target/debug/rotordyn}
[[ -x $BIN ]] || { echo "tests/cluster/dask.sh: no rotordyn at $BIN (build it first)" >&2; exit 1; }
VENV=$(mktemp -d)
trap 'rm -rf "$VENV"' EXIT
skip() { echo "tests/cluster/dask.sh: SKIP: $1" >&2; exit 0; }
python3 -m venv "$VENV/venv" 2>/dev/null || skip "python3 -m venv failed"
"$VENV/venv/bin/pip" install --quiet --disable-pip-version-check "dask[distributed]" \
    > "$VENV/pip.log" 2>&1 || { cat "$VENV/pip.log" >&2; skip "pip install dask[distributed] failed"; }
ROTORDYN_BIN=$BIN "$VENV/venv/bin/python" "$ROOT/tests/cluster/test_dask.py"
