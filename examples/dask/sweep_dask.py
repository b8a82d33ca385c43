"""A `rotordyn sweep` spread over a Dask cluster, merged to the unsharded bytes.

The sweep splits into N interleaved shards (`rotordyn sweep ... --shard K/N`,
K from 0); each Dask task runs one shard as an ordinary `rotordyn sweep`
process into its own folder, and `rotordyn merge` then writes the same
`sweep.parquet`, `poincare.parquet` and `sweep.json` an unsharded run writes,
byte for byte (see examples/slurm/README.md for the shard rules).

A task whose worker dies is re-run by Dask on another worker (`retries`); the
re-run resumes from the shard's journal, so nothing is computed twice. The
workers need the `rotordyn` program and a file system shared with the client
(one machine, or a cluster file system).

As a library (any `dask.distributed` client: LocalCluster, SLURMCluster, …):

    from dask.distributed import Client, LocalCluster
    from sweep_dask import sweep_on_dask
    with Client(LocalCluster(n_workers=2, threads_per_worker=1)) as client:
        merged = sweep_on_dask(client, "paper", ["--param", "speed=3000:4500:100"],
                               shards=4, out="out", options=["--observe", "node4.y"])

From the command line (a local cluster of --workers processes, or
--scheduler ADDRESS of a running one):

    python examples/dask/sweep_dask.py paper --param speed=3000:4500:100 \
        --shards 4 --workers 2 --out out -- --observe node4.y
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path


def run_shard(rotordyn: str, model: str, params: list[str], options: list[str],
              k: int, n: int, threads: int, folder: str) -> str:
    """Runs shard k of n into `folder`; returns the folder (raises on failure)."""
    cmd = [rotordyn, "sweep", model, *params, *options, "--shard", f"{k}/{n}",
           "--threads", str(threads), "--figures", "none", "--quiet", "--out", folder]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"shard {k}/{n} failed (exit {done.returncode}): "
                           f"{done.stderr.strip()}")
    return folder


def sweep_on_dask(client, model: str, params: list[str], shards: int, out: str,
                  options: list[str] | None = None, rotordyn: str = "rotordyn",
                  threads: int = 1, retries: int = 2, figures: bool = False,
                  task=run_shard) -> Path:
    """Maps the `shards` shards of a sweep over `client`, then merges them.

    `params` are the sweep's `--param` flags, `options` any other `sweep`
    flags (the same for every shard). Shard K goes to `out/shard-K`, the merge
    to `out/merged`, which is returned. Raises if a shard or the merge fails.
    `task` runs one shard (default `run_shard`; a wrapper with the same
    arguments can add logging or staging).
    """
    if shards < 1:
        raise ValueError(f"shards = {shards}: at least 1")
    options = list(options or [])
    root = Path(out).resolve()
    root.mkdir(parents=True, exist_ok=True)
    folders = [str(root / f"shard-{k}") for k in range(shards)]
    futures = [
        client.submit(task, rotordyn, model, list(params), options, k, shards,
                      threads, folders[k], retries=retries, pure=False)
        for k in range(shards)
    ]
    client.gather(futures)
    merged = root / "merged"
    cmd = [rotordyn, "merge", *folders, "--out", str(merged)]
    if not figures:
        cmd += ["--figures", "none"]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"merge failed (exit {done.returncode}): {done.stderr.strip()}")
    return merged


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model")
    ap.add_argument("--param", action="append", required=True,
                    help="as for rotordyn sweep (repeatable)")
    ap.add_argument("--shards", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                    help="processes of a local cluster (default: the cores)")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler instead")
    ap.add_argument("--rotordyn", default="rotordyn", help="the rotordyn program")
    ap.add_argument("options", nargs="*", help="further sweep flags, after --")
    a = ap.parse_args(argv)
    from dask.distributed import Client, LocalCluster
    params = [x for p in a.param for x in ("--param", p)]
    if a.scheduler:
        client = Client(a.scheduler)
    else:
        client = Client(LocalCluster(n_workers=a.workers, threads_per_worker=1,
                                     processes=True))
    with client:
        merged = sweep_on_dask(client, a.model, params, a.shards, a.out,
                               options=a.options, rotordyn=a.rotordyn)
    print(f"merged sweep → {merged}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
