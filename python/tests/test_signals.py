"""`analyze` and `bands` on synthetic signals with closed-form answers, and
against the binary on the same samples."""

import numpy as np
import pytest

import rotordyn


def circle(rpm, amp, revs, per_rev):
    """A forward circular orbit x = A cos Ωt, y = A sin Ωt sampled
    `per_rev` times per revolution over `revs` whole revolutions."""
    f = rpm / 60.0
    fs = f * per_rev
    t = np.arange(revs * per_rev) / fs
    return amp * np.cos(2 * np.pi * f * t), amp * np.sin(2 * np.pi * f * t), fs


def test_analyze_a_sine_is_period_one_with_its_amplitude():
    # 96 whole revolutions (the classifier needs ≥ 64 Poincaré points after
    # the analysis's settling share): 1X falls on an exact bin, so the order table's
    # 1X amplitude is A to rounding (a coherent DFT of a bin-centred tone;
    # 1e-9 relative allows the FFT's O(ε log N) error with a wide margin),
    # and every other order is empty to the same level
    amp = 3.5e-5
    x, y, fs = circle(3000, amp, 96, 64)
    r = rotordyn.analyze(x, y, fs=fs, rpm=3000)
    assert r["classification"]["verdict"] == {"period": 1}
    lines = {l["label"]: l["amplitude"] for l in r["y"]["orders"]["lines"]}
    assert abs(lines["1X"] - amp) < 1e-9 * amp, lines
    assert all(a < 1e-9 * amp for k, a in lines.items() if k != "1X"), lines


def test_analyze_equals_the_binary(cli_json, tmp_path):
    x, y, fs = circle(4500, 1e-4, 48, 50)
    y = y + 2e-5 * np.cos(2 * np.pi * 2 * 75.0 * np.arange(len(y)) / fs)
    path = tmp_path / "orbit.csv"
    with open(path, "w") as f:
        f.write("x,y\n")
        for a, b in zip(x, y):
            f.write(f"{float(a)!r},{float(b)!r}\n")
    assert rotordyn.analyze(x, y, fs=fs, rpm=4500) == cli_json(
        "analyze", path, "--fs", repr(fs), "--rpm", "4500"
    )


def test_bands_of_a_tone_put_its_energy_in_its_band():
    # 1024 Hz, 4 levels: 16 bands of 32 Hz; a tone at 80 Hz sits at the
    # centre of band 64–96 Hz. With periodization and no resampling the
    # wavelet packet transform is orthonormal, so the band energies sum to
    # Σx² (Parseval; 1e-12 relative: rounding over the 4 levels' filters).
    # db44's packet filters pass a band-centred tone with a leakage of a
    # few parts in 10⁴ into the neighbours; 0.99 leaves room for it.
    fs = 1024.0
    t = np.arange(4096) / fs
    x = np.sin(2 * np.pi * 80.0 * t)
    r = rotordyn.bands(x, fs=fs, resample=0, mode="periodization")
    bands = r["analysis"]["energies"]["bands"]
    assert len(bands) == 16
    total = sum(b["energy"] for b in bands)
    assert abs(total - np.sum(x * x)) < 1e-12 * np.sum(x * x)
    holder = max(bands, key=lambda b: b["ratio"])
    assert holder["f_lo_hz"] <= 80.0 <= holder["f_hi_hz"]
    assert holder["ratio"] > 0.99, holder


def test_bands_flags_two_x_and_equals_the_binary(cli, tmp_path):
    fs = 2048.0
    t = np.arange(8192) / fs
    x = np.sin(2 * np.pi * 75.0 * t) + 0.3 * np.sin(2 * np.pi * 150.0 * t)
    path = tmp_path / "tone.csv"
    with open(path, "w") as f:
        f.write("x\n")
        for a in x:
            f.write(f"{float(a)!r}\n")
    ours = rotordyn.bands(x, fs=fs, rpm=4500)
    # 2X = 150 Hz lies in the 128–160 Hz band of the 1024 Hz analysis
    assert ours["two_x"]["band"]["f_lo_hz"] <= 150.0 <= ours["two_x"]["band"]["f_hi_hz"]
    import json

    theirs = json.loads(
        cli("bands", path, "--fs", repr(fs), "--rpm", "4500", "--json").stdout
    )
    assert ours["analysis"] == theirs["analysis"]
    assert ours["two_x"] == theirs["two_x"]


def test_bad_arguments_are_input_errors():
    with pytest.raises(rotordyn.InputError, match="fs = 0"):
        rotordyn.bands(np.zeros(64), fs=0)
    with pytest.raises(rotordyn.InputError, match="sample 3"):
        rotordyn.analyze(np.array([0, 0, 0, np.nan]), np.zeros(4), fs=10, rpm=60)
