"""Errors carry the messages the `rotordyn` program prints: a model error
names the file, the line and the key, and equals the binary's `error:`
line for the same file."""

import re

import pytest

import rotordyn


def test_a_model_error_names_file_line_and_key(cli, tmp_path):
    # the value's line (a comment above it quotes the value too)
    text = rotordyn.preset("paper").toml.replace("\nk_r = 5e6\n", "\nk_r = -5e6\n", 1)
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(rotordyn.ModelError) as e:
        rotordyn.Model.from_file(path)
    msg = str(e.value)
    line = 1 + text[: text.index("k_r = -5e6")].count("\n")
    assert str(path) in msg and f":{line}:" in msg and "k_r" in msg, msg
    p = cli("modal", path, check=False)
    assert p.returncode == 2
    assert p.stderr.splitlines()[0] == f"error: {msg}"
    # a ModelError is an InputError is a RotordynError
    assert isinstance(e.value, rotordyn.InputError)
    assert isinstance(e.value, rotordyn.RotordynError)


def test_a_bad_override_path_is_refused_with_suggestions():
    with pytest.raises(rotordyn.ModelError, match=re.escape("faults.rub[0].kr")):
        rotordyn.preset("paper").with_values({"faults.rub[0].kr": 1.0})


def test_an_unknown_preset_lists_the_presets():
    with pytest.raises(rotordyn.InputError) as e:
        rotordyn.preset("nope")
    for name in rotordyn.presets():
        assert name in str(e.value)


def test_a_bad_run_size_is_the_clis_message(cli):
    with pytest.raises(rotordyn.InputError) as e:
        rotordyn.preset("paper").run(revs=10, discard=10)
    p = cli("run", "paper", "--revs", "10", "--discard", "10", "--out", "/nonexistent/x",
            check=False)
    assert p.returncode == 2
    assert p.stderr.splitlines()[0] == f"error: {e.value}"
