"""`Model.run` against `rotordyn run` on the same case: the summary dict is
the binary's summary.json (verdict, certificate, solver counts, model
hash), the probes are its probes.csv columns bit for bit (CSV floats are
written in shortest round-trip form), and overrides by dotted path equal
the same value edited into the model file."""

import csv
import json

import numpy as np
import pytest

import rotordyn

# A cheap paper case: 40 revolutions at 512 steps, 20 kept, Δt/2 certificate.
CASE = dict(speed=4500, revs=40, discard=20, steps_per_rev=512)
FLAGS = ["--speed", "4500", "--revs", "40", "--discard", "20", "--steps-per-rev", "512"]


def cli_run(cli, tmp_path, model, *extra):
    out = tmp_path / "out"
    cli("run", model, *FLAGS, *extra, "--no-figure", "--csv", "--out", out)
    with open(out / "summary.json") as f:
        summary = json.load(f)
    with open(out / "probes.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array([[float(v) for v in r] for r in rows[1:]])
    probes = {h.split(" [")[0]: data[:, i] for i, h in enumerate(header)}
    return summary, probes


@pytest.fixture(scope="module")
def paper_run():
    return rotordyn.preset("paper").run(**CASE, certify="dt")


def test_summary_and_probes_equal_the_binarys(cli, tmp_path, paper_run):
    summary, probes = cli_run(cli, tmp_path, "paper", "--certify", "dt")
    r = paper_run
    assert r.summary == summary
    assert r.summary["certificate"] is not None
    # the verdict label is the summary's classification
    v = summary["classification"]["verdict"]
    label = f"period-{v['period']}" if isinstance(v, dict) else v
    assert r.verdict == label
    assert np.array_equal(r.t, probes.pop("t"))
    assert set(r.probes) == set(probes)
    for name, values in probes.items():
        assert np.array_equal(r.probes[name], values), name


def test_probes_are_float64_arrays_owning_no_copy(paper_run):
    r = paper_run
    y = r.probes["node4.y"]
    assert y.dtype == np.float64 and y.ndim == 1 and len(y) == len(r.t)
    # the same object each time: the probes are built once, not per access
    assert r.probes["node4.y"] is y
    # a DataFrame over the probes, indexed by time
    pd = pytest.importorskip("pandas")
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert df.index.name == "t [s]"
    assert np.array_equal(df["node4.y"].to_numpy(), y)


def test_with_values_equals_the_edited_model_file(cli, tmp_path):
    text = rotordyn.preset("paper").toml
    # the value's line (a comment above it quotes the value too)
    assert "\nk_r = 5e6\n" in text
    path = tmp_path / "stiff.toml"
    path.write_text(text.replace("\nk_r = 5e6\n", "\nk_r = 8e7\n", 1))
    summary, _ = cli_run(cli, tmp_path, path)
    r = rotordyn.preset("paper").with_values({"faults.rub[0].k_r": 8e7}).run(**CASE)
    # same model (same hash), named differently
    assert summary.pop("model") == str(path)
    ours = dict(r.summary)
    assert ours.pop("model") == "preset:paper"
    assert ours == summary


def test_from_file_and_from_toml_name_the_model(tmp_path):
    text = rotordyn.preset("paper").toml
    path = tmp_path / "paper.toml"
    path.write_text(text)
    a = rotordyn.Model.from_file(path)
    b = rotordyn.Model.from_toml(text, name="mine")
    assert a.name == str(path) and b.name == "mine"
    assert a.model_hash == b.model_hash == rotordyn.preset("paper").model_hash
