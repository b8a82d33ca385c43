"""Shared set-up: the `rotordyn` binary the tests compare against.

The binary is ROTORDYN_BIN when set, else the workspace's
target/release/rotordyn or target/debug/rotordyn (build it with
`cargo build --release -p rotordyn-cli`). Without one the comparisons fail:
they are the tests' independent answers.
"""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _binary():
    env = os.environ.get("ROTORDYN_BIN")
    if env:
        return pathlib.Path(env)
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "rotordyn"
        if p.exists():
            return p
    raise RuntimeError(
        "no rotordyn binary: set ROTORDYN_BIN or run `cargo build --release -p rotordyn-cli`"
    )


@pytest.fixture(scope="session")
def cli():
    """Runs the rotordyn binary: cli(*args, cwd=None) -> CompletedProcess."""
    exe = _binary()

    def run(*args, cwd=None, check=True):
        p = subprocess.run(
            [str(exe), *map(str, args)],
            cwd=cwd,
            capture_output=True,
            text=True,
            env={**os.environ, "RUST_BACKTRACE": "0"},
        )
        if check and p.returncode != 0:
            raise AssertionError(f"rotordyn {args}: exit {p.returncode}\n{p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """The JSON a rotordyn command prints with --json."""

    def run(*args):
        return json.loads(cli(*args, "--json").stdout)

    return run
