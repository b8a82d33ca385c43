"""The linear analyses against the binary's outputs for the same model:
`modal --json`, `campbell --json`, and the arrays `rotordyn matrices`
writes (M.npy … with the DOF table of matrices.json)."""

import json
import pathlib

import numpy as np
import pytest

import rotordyn

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_modal_equals_modal_json(cli_json):
    m = rotordyn.preset("paper")
    assert m.modal(speed=3000) == cli_json("modal", "paper", "--speed", "3000")
    assert m.modal() == cli_json("modal", "paper")


def test_campbell_equals_campbell_json(cli_json, tmp_path):
    speeds = [0.0, 2000.0, 4000.0, 6000.0]
    ours = rotordyn.preset("paper").campbell(speeds, modes=4)
    theirs = cli_json(
        "campbell", "paper", "--speeds", "0:6000:2000", "--modes", "4", "--out", tmp_path
    )
    assert ours == theirs


def test_matrices_equal_the_exported_files(cli, tmp_path):
    cli("matrices", "paper", "--speed", "4500", "--out", tmp_path)
    ours = rotordyn.preset("paper").matrices(speed=4500)
    for name in "MKCG":
        a = np.load(tmp_path / f"{name}.npy")
        assert ours[name].shape == a.shape
        assert np.array_equal(ours[name], a), name
    assert np.array_equal(ours["gravity"], np.load(tmp_path / "F_gravity.npy"))
    with open(tmp_path / "matrices.json") as f:
        exported = json.load(f)
    assert ours["dofs"] == exported["dofs"]
    assert ours["linearization"] == exported["linearization"]
    # M is symmetric positive definite (a closed property of a consistent mass)
    M = ours["M"]
    assert np.allclose(M, M.T, rtol=0, atol=1e-15 * np.abs(M).max())
    assert np.all(np.linalg.eigvalsh(M) > 0)


def test_unbalance_and_static_equal_the_json(cli_json, tmp_path):
    m = rotordyn.preset("paper")
    ours = m.unbalance([1000.0, 3000.0, 4500.0], nodes=[2, 4])
    theirs = cli_json(
        "unbalance", "paper", "--speeds", "1000,3000,4500", "--nodes", "2,4", "--out", tmp_path
    )
    assert ours == theirs
    assert m.static() == cli_json("static", "paper")
    assert m.critical() == cli_json("critical", "paper")
    assert m.critical(max_rpm=3000.0) == cli_json("critical", "paper", "--max-rpm", "3000")
    with pytest.raises(rotordyn.InputError, match="max-rpm"):
        m.critical(max_rpm=-1.0)
    with pytest.raises(rotordyn.InputError, match="node 99 does not exist"):
        m.unbalance([1000.0], nodes=[99])
    with pytest.raises(rotordyn.InputError, match="speeds"):
        m.unbalance([-1.0])


def test_from_ross_round_trips_an_exported_rotor(cli, tmp_path):
    # a rotordyn model written as a ROSS rotor (export-ross) and read back
    # through from_ross has the original model's natural frequencies
    source = ROOT / "crates" / "rotordyn-linear" / "tests" / "data" / "ross_example.toml"
    ross_file = tmp_path / "rotor_ross.toml"
    cli("export-ross", source, "--out", ross_file)
    back = rotordyn.from_ross(ross_file, speed=3000.0)
    assert back.speed_rpm == 3000.0
    original = rotordyn.Model.from_file(source)
    f0 = [mode["wd_hz"] for mode in original.modal(speed=0.0)["modes"]]
    f1 = [mode["wd_hz"] for mode in back.modal(speed=0.0)["modes"]]
    assert len(f0) == len(f1) > 4
    assert max(abs(a / b - 1.0) for a, b in zip(f0, f1)) < 1e-9
    with pytest.raises(rotordyn.InputError):
        rotordyn.Model.from_ross_text('ross_version = "2.3.0"\n["Foo_x"]\nn = 0\n')
