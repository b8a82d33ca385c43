"""Type stubs of the rotordyn package (the extension rotordyn._rotordyn)."""

from os import PathLike
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

class RotordynError(Exception):
    """Base class of rotordyn's errors."""

class InputError(RotordynError):
    """Bad input: a model, an override or an argument out of range."""

class ModelError(InputError):
    """A model text the model layer rejected; the message names file, line and key."""

class SolverError(RotordynError):
    """A transient run stopped (Newton failure, singular step matrix)."""

class RunResult:
    """A finished transient run."""

    @property
    def verdict(self) -> Optional[str]:
        """`period-n`, `quasi-periodic`, `chaos`, `undetermined`; None outside model validity or diverged."""
    @property
    def summary(self) -> dict[str, Any]:
        """The dict `rotordyn run` writes to summary.json."""
    @property
    def certificate(self) -> Optional[dict[str, Any]]:
        """The verdict's certificate, when asked for (certify="dt" or "full")."""
    @property
    def probes(self) -> dict[str, npt.NDArray[np.float64]]:
        """Probe name (node4.y in m, node4.y.vel in m/s) -> samples after the discard."""
    @property
    def t(self) -> npt.NDArray[np.float64]:
        """Sample times after the discard (s)."""
    @property
    def warnings(self) -> list[dict[str, Any]]:
        """Pre-flight warnings: code, message, value, limit."""
    def to_pandas(self) -> Any:
        """The probes as a pandas.DataFrame indexed by `t [s]`."""

class SweepResult:
    """A finished sweep: the columns of sweep.parquet and poincare.parquet."""

    @property
    def params(self) -> list[str]:
        """The swept parameter paths, first varying fastest."""
    @property
    def table(self) -> dict[str, Any]:
        """Column -> values per point by index (numpy arrays; list columns as lists of arrays)."""
    @property
    def verdicts(self) -> npt.NDArray[np.str_]:
        """The verdict of each point, by index."""
    @property
    def poincare(self) -> dict[str, npt.NDArray[Any]]:
        """One row per Poincare point: index, revolution, the parameters, poincare [m], poincare_velocity [m/s]."""
    @property
    def manifest(self) -> dict[str, Any]:
        """The dict of sweep.json."""
    @property
    def out(self) -> Optional[PathLike[str]]:
        """The output folder, or None for an in-memory sweep."""
    @property
    def resumed(self) -> int:
        """Points read back from the folder's journal."""
    @property
    def warnings(self) -> list[str]:
        """The model's warnings, each once."""
    def __len__(self) -> int: ...
    def to_pandas(self) -> Any:
        """The per-point table as a pandas.DataFrame."""
    def poincare_to_pandas(self) -> Any:
        """The Poincare table as a pandas.DataFrame."""

class Model:
    """A validated rotor model."""

    @staticmethod
    def from_file(path: Union[str, PathLike[str]]) -> Model: ...
    @staticmethod
    def from_toml(text: str, name: str = "<string>") -> Model: ...
    def with_values(self, values: Mapping[str, float]) -> Model:
        """Numeric values set by dotted path (the paths of `rotordyn sweep --param`)."""
    @property
    def name(self) -> str: ...
    @property
    def toml(self) -> str: ...
    @property
    def speed_rpm(self) -> float: ...
    @property
    def model_hash(self) -> str: ...
    def run(
        self,
        speed: Optional[float] = None,
        revs: Optional[int] = None,
        discard: Optional[int] = None,
        steps_per_rev: Optional[int] = None,
        observe: Optional[str] = None,
        certify: str = "none",
        lyapunov: bool = False,
        no_faults: bool = False,
    ) -> RunResult:
        """One nonlinear transient run, as `rotordyn run` does it (releases the GIL)."""
    def sweep(
        self,
        params: Mapping[str, Sequence[float]],
        *,
        speed: Optional[float] = None,
        revs: Optional[int] = None,
        discard: Optional[int] = None,
        steps_per_rev: Optional[int] = None,
        observe: str = "node4.y",
        ic: str = "cold",
        direction: str = "up",
        certify: str = "none",
        lyapunov: bool = False,
        no_faults: bool = False,
        threads: int = 0,
        shard: Optional[tuple[int, int]] = None,
        out: Optional[Union[str, PathLike[str]]] = None,
        progress: bool = True,
    ) -> SweepResult:
        """A parameter sweep as `rotordyn sweep` runs it (releases the GIL; Ctrl-C stops it)."""
    def matrices(self, speed: float = 0.0) -> dict[str, Any]:
        """M, K, C, G (n x n numpy arrays), gravity, dofs (the DOF table), speed_rpm, linearization."""
    def modal(self, speed: Optional[float] = None) -> dict[str, Any]:
        """Modal analysis: the dict `rotordyn modal --json` prints."""
    def campbell(self, speeds: Sequence[float], modes: int = 8) -> dict[str, Any]:
        """Campbell diagram: the dict `rotordyn campbell --json` prints."""
    def unbalance(
        self, speeds: Sequence[float], nodes: Optional[Sequence[int]] = None
    ) -> dict[str, Any]:
        """Steady unbalance response: the dict `rotordyn unbalance --json` prints."""
    def critical(self, max_rpm: Optional[float] = None) -> dict[str, Any]:
        """1X critical speeds: the dict `rotordyn critical --json` prints."""
    def static(self) -> dict[str, Any]:
        """Static deflection and bearing reactions: the dict `rotordyn static --json` prints."""
    @staticmethod
    def from_ross_text(
        text: str, name: str = "<ross rotor>", speed: float = 0.0
    ) -> tuple[Model, list[str]]:
        """A saved ROSS rotor's text as a model, with the conversion's warnings."""

def from_ross(rotor: Any, *, speed: float = 0.0) -> Model:
    """A ROSS rotor (a live ross.Rotor or the path of its saved file) as a Model."""
def preset(name: str) -> Model: ...
def presets() -> list[str]: ...
def analyze(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    *,
    fs: float,
    rpm: float,
    tol: float = 0.01,
) -> dict[str, Any]:
    """The dict `rotordyn analyze --json` prints, for an orbit (x, y) sampled at fs Hz at rpm."""

def bands(
    x: npt.ArrayLike,
    *,
    fs: float,
    resample: float = 1024.0,
    wavelet: str = "db44",
    level: int = 4,
    mode: str = "symmetric",
    order: str = "freq",
    rpm: Optional[float] = None,
) -> dict[str, Any]:
    """Wavelet-packet band energies: {"analysis": ..., "two_x": ...} as `rotordyn bands --json`."""
