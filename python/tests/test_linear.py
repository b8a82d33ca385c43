"""The linear analyses against the binary's outputs for the same model:
`modal --json`, `campbell --json`, and the arrays `rotordyn matrices`
writes (M.npy … with the DOF table of matrices.json)."""

import json

import numpy as np

import rotordyn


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
