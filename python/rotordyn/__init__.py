"""rotordyn: nonlinear rotor-bearing dynamics and fault diagnosis.

Python bindings of the rotordyn crates (the ``rotordyn`` program's library
layer). Models come from a file, a preset or TOML text; ``Model.run`` runs a
nonlinear transient and classifies the motion exactly as ``rotordyn run``
does (``RunResult.summary`` is the dict of its ``summary.json``);
``Model.matrices``, ``Model.modal`` and ``Model.campbell`` are the linear
analyses; ``analyze`` and ``bands`` work on measured signals.

    >>> import rotordyn
    >>> m = rotordyn.preset("paper").with_values({"faults.rub[0].k_r": 8e7})
    >>> r = m.run(speed=4500, revs=60, discard=30)
    >>> r.verdict, r.probes["node4.y"].shape
"""

import numpy as _np

from . import _rotordyn
from ._rotordyn import (
    InputError,
    Model,
    ModelError,
    RotordynError,
    RunResult,
    SolverError,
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

__all__ = [
    "InputError",
    "Model",
    "ModelError",
    "RotordynError",
    "RunResult",
    "SolverError",
    "__version__",
    "analyze",
    "bands",
    "preset",
    "presets",
]
