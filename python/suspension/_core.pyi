"""Type stubs of the extension module ``suspension._core`` (PyO3). SI units throughout."""

from typing import Any, Dict, List, Optional, Tuple, Union
import os

import numpy as np
import numpy.typing as npt

__version__: str

class Study:
    """A validated study (immutable): a preset, a TOML document, then ``set`` overrides.

    Keys are those of ``suspension config --list`` (e.g. ``vehicle.body_mass`` in kg,
    ``hydraulic.spool_gain`` in m/V); numbers are in the key's SI unit, choices by name.
    """

    @staticmethod
    def preset(name: str) -> "Study":
        """The study of a preset: ``thesis-rig`` or ``passenger-car``. ConfigError if unknown."""
    @staticmethod
    def from_toml(source: Union[str, "os.PathLike[str]"], preset: str = "thesis-rig") -> "Study":
        """``preset`` with a TOML configuration applied: its text, or a file's path."""
    @staticmethod
    def from_toml_text(text: str, preset: str = "thesis-rig", label: str = "TOML document") -> "Study": ...
    def set(self, key: str, value: Union[float, str]) -> "Study":
        """A new study with ``key`` set (number in the key's SI unit, or a choice's name),
        validated as a whole; ParameterError (key, value, unit, accepted) if refused."""
    def get(self, key: str) -> Union[float, str]:
        """The value of ``key``: a float in its SI unit, or a choice's name."""
    @staticmethod
    def keys() -> List[str]:
        """Every configuration key, in the registry's order."""
    @staticmethod
    def units() -> List[Tuple[str, str]]:
        """(key, SI unit) of every key (``""`` for a pure number or a choice)."""
    def to_dict(self) -> Dict[str, Union[float, str]]:
        """{key: value} of every key."""
    def to_toml(self) -> str:
        """The study as a TOML document (every key)."""
    @property
    def preset_name(self) -> str:
        """The base preset."""
    def cli_args(self) -> List[str]:
        """``--preset NAME --set KEY=VALUE ...``: the CLI arguments of the same study,
        bit for bit (every key that differs from the preset)."""
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

def run_cli(args: List[str]) -> str:
    """Run ``suspension ARGS...`` in process (GIL released) and return its standard output."""

def care(
    a: npt.NDArray[np.float64],
    b: npt.NDArray[np.float64],
    q: npt.NDArray[np.float64],
    r: npt.NDArray[np.float64],
    e: Optional[npt.NDArray[np.float64]] = None,
    s: Optional[npt.NDArray[np.float64]] = None,
    balanced: bool = True,
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], Dict[str, Any]]: ...
def state_space(study: Study, law: str) -> Tuple[
    npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64],
    npt.NDArray[np.float64], List[str], List[str]]: ...
def freq(
    study: Study, law: str, freqs_hz: List[float], actuator: str = "ideal",
    integrator_name: str = "auto", time_step_s: Optional[float] = None,
    relative_tolerance: float = 1e-6, allow_unstable_step: bool = False,
    allow_large: bool = False, threads: int = 0,
) -> Dict[str, Any]: ...
class DesignHandle:
    """The designs of one quarter-car study (Rust): each key of the ``design --json``
    document is built when read (the LQOF law only for ``lqof``). Wrapped by
    ``suspension.Design``."""

    @staticmethod
    def keys() -> List[str]:
        """The document's top-level keys, in its order."""
    def section(self, key: str, arrays: bool = True) -> Any:
        """The document's value under ``key``: with ``arrays`` numeric lists as NumPy
        arrays and poles as complex arrays (``pole_details`` the records), else plain
        dicts, lists, floats, ints, str, None. KeyError for another key."""

def design(study: Study) -> Optional[DesignHandle]:
    """Every LQR design of a quarter-car study (GIL released); None for a half or full car."""

def report(
    study: Study, out: Union[str, "os.PathLike[str]"], single_file: bool = False,
    threads: Optional[int] = None,
) -> Dict[str, Any]:
    """``suspension report`` to the directory ``out`` (GIL released): what was written
    (paths, counts, sizes in bytes, findings, ``elapsed_s`` in s, ``command``)."""

def gain_labels() -> Dict[str, List[Dict[str, str]]]: ...
def key_unit(key: str) -> Optional[str]: ...
def _time_design(study: Study, repeat: int) -> float:
    """Seconds per call of the Rust work behind ``design`` (``suspension::design``), in a
    Rust loop with the GIL released, for measuring the binding's overhead."""
def _design_compute_seconds() -> float:
    """Seconds that ``design`` calls spent in the Rust computation since the last call
    of this function (which resets the sum)."""
