"""rotordyn: nonlinear rotor-bearing dynamics and fault diagnosis.

Python bindings of the rotordyn crates (the ``rotordyn`` program's library
layer). Models come from a file, a preset or TOML text; ``Model.run`` runs a
nonlinear transient and classifies the motion exactly as ``rotordyn run``
does (``RunResult.summary`` is the dict of its ``summary.json``);
``Model.matrices``, ``Model.modal``, ``Model.campbell``, ``Model.unbalance``
and ``Model.static`` are the linear analyses; ``Model.sweep`` is
``rotordyn sweep`` (a ``SweepResult`` with the per-point table, the verdicts
and the Poincare points, in memory or in the program's output folder);
``from_ross`` converts a ROSS
rotor; ``analyze`` and ``bands`` work on measured signals.

    >>> import rotordyn
    >>> m = rotordyn.preset("paper").with_values({"faults.rub[0].k_r": 8e7})
    >>> r = m.run(speed=4500, revs=60, discard=30)
    >>> r.verdict, r.probes["node4.y"].shape
"""

import os as _os
import tempfile as _tempfile
import warnings as _warnings

import numpy as _np

from . import _rotordyn
from ._rotordyn import (
    InputError,
    Model,
    ModelError,
    RotordynError,
    RunResult,
    SolverError,
    SweepResult,
    __version__,
    preset,
    presets,
)


def _f64(a):
    # a contiguous float64 view when `a` is one already, else one copy
    return _np.ascontiguousarray(a, dtype=_np.float64)


def analyze(x, y, *, fs, rpm, tol=1e-2):
    """The paper's diagnosis signals of an orbit (x, y) sampled at `fs` Hz
    at `rpm`: spectra and order tables, peak alternation, orbit shape, the
    Poincare section and the motion classification; the dict
    `rotordyn analyze --json` prints. Releases the GIL."""
    return _rotordyn.analyze(_f64(x), _f64(y), fs=fs, rpm=rpm, tol=tol)


def bands(x, *, fs, resample=1024.0, wavelet="db44", level=4, mode="symmetric",
          order="freq", rpm=None):
    """Wavelet-packet band energies of `x` sampled at `fs` Hz (paper 3.4:
    db44, 4 levels, resampled to 1024 Hz); with `rpm` the band holding 2X.
    The dict {"analysis": ..., "two_x": ...} of `rotordyn bands --json`."""
    return _rotordyn.bands(_f64(x), fs=fs, resample=resample, wavelet=wavelet,
                           level=level, mode=mode, order=order, rpm=rpm)

def from_ross(rotor, *, speed=0.0):
    """A ROSS 2.x rotor as a rotordyn Model: a live ``ross.Rotor`` (saved to
    a temporary file with its own ``save``) or the path of a file
    ``Rotor.save`` wrote. The conversion is ``rotordyn import-ross``'s:
    every number copied where the two models agree, an ``InputError``
    naming the element and field for what rotordyn cannot represent, and a
    ``UserWarning`` for each approximation. ``speed`` (rpm) becomes the
    model's operating speed (ROSS rotors have none)."""
    if hasattr(rotor, "save"):
        with _tempfile.TemporaryDirectory() as d:
            path = _os.path.join(d, "rotor.toml")
            rotor.save(path)
            with open(path, encoding="utf-8") as f:
                text = f.read()
        name = "<ross.Rotor>"
    else:
        name = _os.fspath(rotor)
        with open(name, encoding="utf-8") as f:
            text = f.read()
    model, notes = Model.from_ross_text(text, name, speed)
    for note in notes:
        _warnings.warn(f"{name}: {note}", UserWarning, stacklevel=2)
    return model


__all__ = [
    "InputError",
    "Model",
    "ModelError",
    "RotordynError",
    "RunResult",
    "SolverError",
    "SweepResult",
    "__version__",
    "analyze",
    "bands",
    "from_ross",
    "preset",
    "presets",
]
