"""Dask: a sweep mapped over a LocalCluster of 2 worker processes merges to
the unsharded sweep's bytes; a shard killed mid-run is retried by Dask and
resumes from its journal (run by tests/cluster/dask.sh)."""

import filecmp
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples" / "dask"))
import sweep_dask  # noqa: E402

BIN = os.environ["ROTORDYN_BIN"]
MODEL = "paper"
PARAMS = ["--param", "speed=3000:4500:200"]  # 8 points
OPTIONS = ["--observe", "node4.y", "--ic", "cold", "--revs", "600", "--discard", "10",
           "--steps-per-rev", "128"]
TABLES = ["sweep.parquet", "poincare.parquet", "sweep.json"]


def killed_once(rotordyn, model, params, options, k, n, threads, folder):
    """Shard 1's first attempt: its rotordyn process is killed after its
    first journaled point and the task fails; Dask retries it, and the retry
    must resume the journaled points."""
    marker = Path(folder + ".killed")
    if k == 1 and not marker.exists():
        cmd = [rotordyn, "sweep", model, *params, *options, "--shard", f"{k}/{n}",
               "--threads", str(threads), "--figures", "none", "--quiet", "--out", folder]
        p = subprocess.Popen(cmd)
        journal = Path(folder) / "journal.jsonl"
        deadline = time.time() + 120
        while time.time() < deadline and p.poll() is None:
            if journal.exists() and '"record"' in journal.read_text():
                break
            time.sleep(0.05)
        p.kill()
        p.wait()
        lines = journal.read_text().count('"record"') if journal.exists() else 0
        marker.write_text(str(lines))
        raise RuntimeError(f"shard {k} killed after {lines} journaled point(s)")
    if k == 1:
        # the retry: resumes the journaled points instead of recomputing them
        cmd = [rotordyn, "sweep", model, *params, *options, "--shard", f"{k}/{n}",
               "--threads", str(threads), "--figures", "none", "--quiet", "--out", folder]
        done = subprocess.run(cmd, capture_output=True, text=True, check=True)
        lines = int(marker.read_text())
        if f"({lines} resumed from the journal)" not in done.stdout:
            raise AssertionError(f"the retry did not resume {lines} point(s): {done.stdout}")
        return folder
    return sweep_dask.run_shard(rotordyn, model, params, options, k, n, threads, folder)


def main():
    from dask.distributed import Client, LocalCluster

    work = Path(tempfile.mkdtemp(prefix="rotordyn-dask-"))
    ref = work / "ref"
    subprocess.run([BIN, "sweep", MODEL, *PARAMS, *OPTIONS, "--threads", "2",
                    "--figures", "none", "--quiet", "--out", str(ref)], check=True)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster, \
            Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        merged = sweep_dask.sweep_on_dask(client, MODEL, PARAMS, 4, str(work / "a"),
                                          options=OPTIONS, rotordyn=BIN)
        for f in TABLES:
            assert filecmp.cmp(ref / f, merged / f, shallow=False), f"{f} differs"
        print("dask: 4 shards on 2 workers merge to the unsharded bytes")
        # a shard killed mid-run: the task fails, Dask retries it, the retry
        # resumes the journaled points, and the merge is still the same bytes
        merged = sweep_dask.sweep_on_dask(client, MODEL, PARAMS, 4, str(work / "b"),
                                          options=OPTIONS, rotordyn=BIN, retries=1,
                                          task=killed_once)
        killed_after = int((work / "b" / "shard-1.killed").read_text())
        assert killed_after >= 1, "the killed shard had journaled no point"
        for f in TABLES:
            assert filecmp.cmp(ref / f, merged / f, shallow=False), f"{f} differs after retry"
        print(f"dask: a shard killed after {killed_after} point(s) was retried, resumed, "
              "and the merge equals the unsharded bytes")
    subprocess.run(["rm", "-rf", str(work)])


if __name__ == "__main__":
    main()
