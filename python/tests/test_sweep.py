"""`Model.sweep` against `rotordyn sweep` on the same model and grid: the
per-point floats equal the program's journal bit for bit (the journal
writes shortest round-trip decimals, which Python reads back exactly), a
sweep into a folder writes the program's sweep.json, sweep.parquet and
poincare.parquet byte for byte, the two resume each other's journals, and
a bad dotted path is the program's error line."""

import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import rotordyn

# 2 speeds × 2 rub stiffnesses of the paper rotor, 40 revolutions at 512
# steps, 20 kept (the cheap case of test_run.py)
PARAMS = {"speed": [3000.0, 4500.0], "faults.rub[0].k_r": [5e6, 8e7]}
RUN = dict(revs=40, discard=20, steps_per_rev=512)
FLAGS = ["--param", "speed=3000,4500", "--param", "faults.rub[0].k_r=5e6,8e7",
         "--revs", "40", "--discard", "20", "--steps-per-rev", "512"]
TABLES = ["sweep.json", "sweep.parquet", "poincare.parquet"]


def cli_sweep(cli, out, model="paper", flags=FLAGS, *extra):
    p = cli("sweep", model, *flags, *extra, "--figures", "none", "--quiet", "--out", out)
    return p.stdout


def journal(folder):
    """The journal's records by index (NaN written as the string "NaN")."""
    nonfinite = {"NaN": float("nan"), "inf": float("inf"), "-inf": float("-inf")}

    def num(x):
        return nonfinite[x] if isinstance(x, str) else float(x)

    recs = {}
    with open(folder / "journal.jsonl") as f:
        for line in f:
            r = json.loads(line)["record"]
            for k in ("k_01", "lyapunov", "max_penetration_m", "contact_fraction"):
                r[k] = num(r[k])
            for k in ("values", "orders", "poincare", "poincare_velocity",
                      "spectrum_order", "spectrum_amp"):
                r[k] = [num(x) for x in r[k]]
            recs[r["index"]] = r
    return recs


def bits(x):
    """float64 bit patterns, every NaN as the canonical quiet NaN."""
    a = np.array(x, dtype=np.float64)
    a[np.isnan(a)] = np.nan
    return a.view(np.uint64)


def assert_same_points(result, recs):
    t = result.table
    assert list(t["index"]) == sorted(recs)
    for col, key in [("k_01", "k_01"), ("lyapunov [1/s]", "lyapunov"),
                     ("max_penetration [m]", "max_penetration_m"),
                     ("contact_fraction", "contact_fraction")]:
        assert np.array_equal(bits(t[col]), bits([recs[i][key] for i in t["index"]])), col
    for k, name in enumerate(["1X", "2X", "3X", "1/2X", "1/3X", "1/4X"]):
        theirs = [recs[i]["orders"][k] for i in t["index"]]
        assert np.array_equal(bits(t[f"amp_{name} [m]"]), bits(theirs)), name
    for j, path in enumerate(result.params):
        assert np.array_equal(bits(t[path]), bits([recs[i]["values"][j] for i in t["index"]]))
    assert list(t["verdict"]) == [recs[i]["verdict"] for i in t["index"]]
    assert list(t["status"]) == [recs[i]["status"] for i in t["index"]]
    assert list(t["period"]) == [recs[i]["period"] for i in t["index"]]
    for row, i in enumerate(t["index"]):
        assert np.array_equal(bits(t["poincare [m]"][row]), bits(recs[i]["poincare"]))
        assert np.array_equal(bits(t["poincare_velocity [m/s]"][row]),
                              bits(recs[i]["poincare_velocity"]))
        assert np.array_equal(bits(t["spectrum_amp [m]"][row]), bits(recs[i]["spectrum_amp"]))


@pytest.fixture(scope="module")
def cli_folder(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "sweep"
    cli_sweep(cli, out)
    return out


@pytest.fixture(scope="module")
def in_memory():
    return rotordyn.preset("paper").sweep(PARAMS, **RUN, threads=2, progress=False)


def test_in_memory_points_equal_the_clis_journal(cli_folder, in_memory):
    r = in_memory
    assert len(r) == 4 and r.out is None and r.resumed == 0
    assert r.params == ["speed", "faults.rub[0].k_r"]
    # the first parameter varies fastest, as in the program's grid
    assert list(r.table["speed"]) == [3000.0, 4500.0, 3000.0, 4500.0]
    assert_same_points(r, journal(cli_folder))
    assert list(r.verdicts) == list(r.table["verdict"])
    # the long Poincaré table holds every point's section, in order
    p = r.poincare
    for row, i in enumerate(r.table["index"]):
        mine = p["poincare [m]"][p["index"] == i]
        assert np.array_equal(bits(mine), bits(r.table["poincare [m]"][row]))


def test_a_folder_sweep_writes_the_clis_bytes(cli, cli_folder, tmp_path):
    out = tmp_path / "py"
    r = rotordyn.preset("paper").sweep(PARAMS, **RUN, threads=1, out=out, progress=False)
    assert os.fspath(r.out) == os.fspath(out)
    for name in TABLES:
        assert (out / name).read_bytes() == (cli_folder / name).read_bytes(), name
    # the same journal lines (completion order depends on the threads)
    lines = lambda d: sorted((d / "journal.jsonl").read_text().splitlines())
    assert lines(out) == lines(cli_folder)
    with open(out / "sweep.json") as f:
        assert r.manifest == json.load(f)


def test_the_cli_resumes_a_python_shard_and_python_resumes_the_cli(cli, cli_folder, tmp_path):
    out = tmp_path / "shared"
    half = rotordyn.preset("paper").sweep(PARAMS, **RUN, shard=(0, 2), out=out, progress=False)
    assert list(half.table["index"]) == [0, 2]
    stdout = cli_sweep(cli, out)
    assert "4 points (2 resumed from the journal)" in stdout, stdout
    for name in TABLES:
        assert (out / name).read_bytes() == (cli_folder / name).read_bytes(), name
    again = rotordyn.preset("paper").sweep(PARAMS, **RUN, out=out, progress=False)
    assert again.resumed == 4
    assert_same_points(again, journal(cli_folder))


def test_with_values_sweeps_the_edited_model(cli, tmp_path):
    text = rotordyn.preset("paper").toml
    assert "\nk_r = 5e6\n" in text
    path = tmp_path / "stiff.toml"
    path.write_text(text.replace("\nk_r = 5e6\n", "\nk_r = 8e7\n", 1))
    flags = ["--param", "speed=3000,4500", "--revs", "40", "--discard", "20",
             "--steps-per-rev", "512"]
    cli_sweep(cli, tmp_path / "cli", path, flags)
    m = rotordyn.preset("paper").with_values({"faults.rub[0].k_r": 8e7})
    r = m.sweep({"speed": [3000, 4500]}, **RUN, progress=False)
    assert_same_points(r, journal(tmp_path / "cli"))
    # the fixed values are part of the sweep's identity
    assert r.manifest["settings"]["fixed"] == [["faults.rub[0].k_r", 8e7]]


def test_a_bad_path_is_the_clis_error(cli, tmp_path):
    with pytest.raises(rotordyn.InputError) as e:
        rotordyn.preset("paper").sweep({"faults.rub[0].kr": [1e6]}, **RUN, progress=False)
    p = cli("sweep", "paper", "--param", "faults.rub[0].kr=1e6", "--out", tmp_path / "bad",
            check=False)
    assert p.returncode == 2
    assert p.stderr.splitlines()[0] == f"error: {e.value}"


def test_progress_line_counts_the_points(capsys):
    # the plain line is the fallback without tqdm
    try:
        import tqdm  # noqa: F401
        pytest.skip("tqdm installed: the bar is tqdm's")
    except ImportError:
        pass
    rotordyn.preset("paper").sweep({"speed": [3000.0, 4500.0]}, **RUN, threads=1)
    err = capsys.readouterr().err
    assert err.endswith("\n") and err.rstrip("\n").split("\r")[-1].startswith("sweep: 2/2 points")


def test_ctrl_c_stops_the_sweep_and_the_journal_resumes(tmp_path):
    out = tmp_path / "stopped"
    speeds = list(np.linspace(3000.0, 4500.0, 40))

    def interrupt_after_first_point():
        deadline = time.monotonic() + 60
        j = out / "journal.jsonl"
        while time.monotonic() < deadline:
            if j.exists() and j.read_text().count("\n") >= 1:
                os.kill(os.getpid(), signal.SIGINT)
                return
            time.sleep(0.005)

    t = threading.Thread(target=interrupt_after_first_point)
    t.start()
    with pytest.raises(KeyboardInterrupt):
        rotordyn.preset("paper").sweep({"speed": speeds}, **RUN, threads=1, out=out,
                                       progress=False)
    t.join()
    done = (out / "journal.jsonl").read_text().count("\n")
    assert 1 <= done < len(speeds)
    # the lock is released and the finished points are not run again
    r = rotordyn.preset("paper").sweep({"speed": speeds}, **RUN, threads=1, out=out,
                                       progress=False)
    assert r.resumed == done and len(r) == len(speeds)
