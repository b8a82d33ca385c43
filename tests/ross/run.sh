#!/usr/bin/env bash
# rotordyn import-ross / export-ross against ROSS itself (issue #24 item 3).
#
# Builds a fresh virtual environment with ROSS (PyPI), builds the rotordyn
# binary, and runs tests/ross/test_ross_import.py with pytest. Skips (exit 0,
# with a message) only when ROSS cannot be installed (no Python venv, no
# PyPI); any other failure fails.
#
#   tests/ross/run.sh            # from the project root
#   ROTORDYN_BIN=path/to/rotordyn tests/ross/run.sh   # use a built binary
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
cd "$ROOT"
VENV="$ROOT/target/ross-venv"
# ROSS 2.3.0 (the version of shared/reference/ross); plotly 6 breaks its import
PKGS=("ross-rotordynamics==2.3.0" "plotly<6" "pytest")

skip() { echo "tests/ross: SKIP: ROSS cannot be installed: $1" >&2; exit 0; }

rm -rf "$VENV"
python3 -m venv "$VENV" 2>/dev/null || skip "python3 -m venv failed (install python3-venv)"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "${PKGS[@]}" \
    > "$ROOT/target/ross-pip.log" 2>&1 || skip "pip install ${PKGS[*]} failed (see target/ross-pip.log)"
# installed but not importable is a failure, not a skip
"$VENV/bin/python" -c "import ross" 2>/dev/null >/dev/null || {
    echo "tests/ross: ROSS installed but 'import ross' fails:" >&2
    "$VENV/bin/python" -c "import ross" >&2; exit 1; }

if [ -z "${ROTORDYN_BIN:-}" ]; then
    cargo build --release -p rotordyn-cli --quiet
    ROTORDYN_BIN="$ROOT/target/release/rotordyn"
fi
export ROTORDYN_BIN
exec "$VENV/bin/python" -m pytest -q -p no:cacheprovider -p no:warnings "$ROOT/tests/ross/test_ross_import.py" "$@"
