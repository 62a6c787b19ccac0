"""suspension: active vehicle suspension design and simulation, from Python.

The Python face of the Rust toolkit ``suspension`` (thesis "A model analysis of an active
vehicle suspension system using hydraulic control"): LQR design through one CARE solver,
exact linear responses, and the rig's nonlinear hydraulic actuator. SI units throughout.

>>> import numpy as np, suspension as sp
>>> study = sp.Study.preset("thesis-rig").set("hydraulic.spool_gain", 3e-4)
>>> laws = sp.design(study)                    # the CLI's `design --json`, with numpy arrays
>>> fr = sp.freq(study, "optimal", np.linspace(1, 15, 57))
>>> A, B, C, D = sp.state_space(study, "optimal")

Results are plain dicts, lists and NumPy arrays: the dict of a command (for ``design``
a read-only Mapping, :class:`Design`) is the JSON document of the same ``suspension``
CLI command (``--json``), computed by the same code, with its numeric lists as arrays.
``report`` writes the CLI's HTML report. Every function that computes releases the GIL.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping as _MappingABC
from typing import Any, Dict, Iterable, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._core import Study
from ._errors import (
    AnalysisError,
    BudgetError,
    CareError,
    ConfigError,
    OutputError,
    ParameterError,
    SuspensionError,
)

__version__: str = _core.__version__

__all__ = [
    "Study",
    "design",
    "freq",
    "state_space",
    "care",
    "riccati",
    "step",
    "compare",
    "road",
    "simulate",
    "sweep",
    "force_loop",
    "size_valve",
    "fit",
    "report",
    "batch",
    "normal",
    "uniform",
    "lognormal",
    "grid",
    "Rows",
    "Response",
    "Design",
    "OUTPUTS",
    "SuspensionError",
    "ParameterError",
    "ConfigError",
    "CareError",
    "AnalysisError",
    "BudgetError",
    "OutputError",
    "__version__",
]

#: The outputs of ``state_space``, ``freq`` and the batch ``freq`` job, in order:
#: (key, unit of the output; the response is per metre of road displacement).
OUTPUTS: Tuple[Tuple[str, str], ...] = (
    ("body", "m"),
    ("axle", "m"),
    ("body_acceleration", "m/s²"),
    ("travel", "m"),
    ("tyre", "m"),
    ("tyre_load_ratio", "1"),
    ("force", "N"),
    ("relative_velocity", "m/s"),
)


# ------------------------------------------------------------------------- conversion


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _arrays(doc: Any) -> Any:
    """The CLI's JSON document with its numeric lists as float arrays (a list of equal
    numeric lists as a 2-D array) and every ``poles`` list of {re, im, ...} records as a
    complex array (the records kept under ``pole_details``). A list holding a ``null``
    (a non-finite value the CLI refused to print) stays a list."""
    if isinstance(doc, dict):
        out: Dict[str, Any] = {}
        for k, v in doc.items():
            if (
                k == "poles"
                and isinstance(v, list)
                and v
                and all(isinstance(p, dict) and "re" in p and "im" in p for p in v)
            ):
                out[k] = np.array([complex(p["re"], p["im"]) for p in v])
                out["pole_details"] = v
            else:
                out[k] = _arrays(v)
        return out
    if isinstance(doc, list):
        if doc and all(_is_number(x) for x in doc):
            return np.array(doc, dtype=float)
        if (
            doc
            and all(isinstance(r, list) and r and all(_is_number(x) for x in r) for r in doc)
            and len({len(r) for r in doc}) == 1
        ):
            return np.array(doc, dtype=float)
        return [_arrays(x) for x in doc]
    return doc


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def _flags(flags: Mapping[str, Any]) -> List[str]:
    """Keyword arguments as CLI flags: ``time_step=1e-3`` → ``--time-step 0.001``,
    ``log=True`` → ``--log`` (False or None: omitted), a list → comma separated."""
    out: List[str] = []
    for k, v in flags.items():
        if v is None or v is False:
            continue
        if v is True:
            out.append(_flag(k))
        elif isinstance(v, (list, tuple)):
            out += [_flag(k), ",".join(_text(x) for x in v)]
        else:
            out += [_flag(k), _text(v)]
    return out


def _text(v: Any) -> str:
    # repr of a float is the shortest decimal that reads back as the same double.
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)


def _study(study: Optional[Study]) -> Study:
    if study is None:
        return Study.preset("thesis-rig")
    if not isinstance(study, Study):
        raise TypeError(f"a suspension.Study, got {type(study).__name__}")
    return study


def _command(name: str, study: Optional[Study], json_flag: bool = True, **flags: Any) -> Any:
    config = [] if name == "road" else _study(study).cli_args()  # road takes no study
    args = [name] + (["--json"] if json_flag else []) + config + _flags(flags)
    return json.loads(_core.run_cli(args))


# --------------------------------------------------------------------------- results


class Response(dict):
    """A frequency response: ``freq_hz`` and one array per column (``body_db``,
    ``body_phase_deg``, ...), as the CLI's ``freq --json`` points; ``to_frame()`` gives
    them as a pandas DataFrame (pandas is optional)."""

    def to_frame(self):
        import pandas as pd

        n = len(self["freq_hz"])
        cols = {
            k: v
            for k, v in self.items()
            if (isinstance(v, np.ndarray) and v.ndim == 1 and len(v) == n)
            or (isinstance(v, list) and len(v) == n)
        }
        return pd.DataFrame(cols)


class Rows(list):
    """Batch rows: plain dicts, each the JSON line of ``suspension batch`` for one run
    (``index``, ``inputs``, ``outputs`` or ``None``, ``error`` or ``None``), in index
    order. ``to_frame()`` gives a long pandas DataFrame: one row per run and frequency
    (freq jobs) or per run and output (step job), the inputs as columns."""

    def to_frame(self):
        import pandas as pd

        records: List[Dict[str, Any]] = []
        for row in self:
            base = {"index": row["index"], **row["inputs"], "error": row["error"]}
            out = row["outputs"]
            if out is None:
                records.append(base)
            elif "points" in out:
                for p in out["points"]:
                    records.append({**base, "controller": out["controller"], **p})
            elif "metrics" in out:
                for m in out["metrics"]:
                    records.append({**base, "controller": out["controller"], **m})
            else:
                cols = [k for k, v in out.items() if isinstance(v, list) and k != "freq_hz"]
                for i, f in enumerate(out["freq_hz"]):
                    rec = {**base, "controller": out["controller"], "freq_hz": f}
                    for k in cols:
                        rec[k] = out[k][i]
                    records.append(rec)
        return pd.DataFrame.from_records(records)


# ------------------------------------------------------------------------ the bindings


class Design(_MappingABC):
    """The designs of one study, read as the document of ``suspension design --json``.

    A read-only :class:`~collections.abc.Mapping` from the document's keys (``lqr``,
    ``sub_optimal``, ``five_signal``, ``frequency_shaped``, ``lqof``, ``vehicle``,
    ``errata``, ``configuration``, ``schema_version``) and ``gain_labels`` to their
    values, numeric lists as NumPy arrays (poles as complex arrays, their records under
    ``pole_details``). The designs are computed when :func:`design` is called; a key's
    value is built and converted to Python in Rust on its first read and kept, so
    reading ``laws["lqr"]["k"]`` pays for neither the other keys nor a JSON text (the
    LQOF law, the costliest part, is computed only when ``lqof`` is read).
    ``dict(laws)`` or :meth:`to_dict` gives the whole document as a plain dict (what
    ``design`` returned before); a ``Design`` pickles as that dict.
    """

    __slots__ = ("_handle", "_items", "_keys")

    def __init__(self, handle: Any = None, items: Optional[Dict[str, Any]] = None) -> None:
        self._handle = handle
        self._items: Dict[str, Any] = {} if items is None else items
        self._keys: Optional[List[str]] = None if handle is not None else list(self._items)

    def __getitem__(self, key: str) -> Any:
        try:
            return self._items[key]
        except KeyError:
            if self._handle is None:
                raise
        if key == "gain_labels":
            value = _core.gain_labels()
        else:
            value = self._handle.section(key)  # with arrays; KeyError for an unknown key
        self._items[key] = value
        return value

    def _key_list(self) -> List[str]:
        if self._keys is None:
            self._keys = list(self._handle.keys()) + ["gain_labels"]
        return self._keys

    def __iter__(self) -> Iterator[str]:
        return iter(self._key_list())

    def __len__(self) -> int:
        return len(self._key_list())

    def __contains__(self, key: object) -> bool:
        return key in self._key_list()

    def to_dict(self) -> Dict[str, Any]:
        """Every key's value, as one plain dict (the whole document converted)."""
        return {k: self[k] for k in self._key_list()}

    def __repr__(self) -> str:
        return f"Design(keys={self._key_list()!r})"

    def __reduce__(self):
        return (dict, (self.to_dict(),))


def design(study: Optional[Study] = None) -> Design:
    """Every LQR design of the study, as the document of ``suspension design --json``
    (a :class:`Design`, a read-only Mapping): standard LQR ``lqr``, ``sub_optimal``,
    ``five_signal``, ``frequency_shaped``, ``lqof``, the thesis's printed values and
    errata, gains as float arrays (thesis sign u = +K x̂, x̂ = [x1 − x0, x2 − x0, x3, x4]
    in m, m, m/s, m/s; gains in N/m and N·s/m; their labels under ``gain_labels``),
    poles as complex arrays (rad/s), performance indices J = x̂(0)ᵀ P x̂(0) (s).

    The designs are computed here (GIL released); each key is converted to Python when
    first read. A half or full car's document comes from the ``design`` command."""
    handle = _core.design(_study(study))  # quarter car: no command line, no JSON text
    if handle is not None:
        return Design(handle)
    doc = _arrays(_command("design", study))
    doc["gain_labels"] = _core.gain_labels()
    return Design(None, doc)


def freq(
    study: Optional[Study],
    law: str = "optimal",
    freqs_hz: Union[Sequence[float], np.ndarray, None] = None,
    actuator: str = "ideal",
    *,
    integrator: str = "auto",
    time_step_s: Optional[float] = None,
    tolerance: float = 1e-6,
    allow_unstable_step: bool = False,
    allow_large: bool = False,
    threads: Optional[int] = None,
) -> Response:
    """The frequency response of ``law`` at ``freqs_hz`` (Hz, each > 0; default 1–15 Hz
    in 281 points, as the CLI).

    ``actuator="ideal"``: the exact linear response of every output of :data:`OUTPUTS`
    per metre of road displacement: ``<out>_db`` (20 log10 |Y/X0|), ``<out>_phase_deg``
    (deg), and ``response[out]`` (complex, in (unit)/m). ``actuator="hydraulic"``: the
    rig's nonlinear actuator run to the sinusoidal steady state at each frequency on the
    study's sine road: ``body_db``, ``axle_db`` beside ``ideal_body_db``,
    ``ideal_axle_db``, ``peak_spool_m`` (m), ``spool_saturated_fraction``, ``periods``,
    ``integrator``. ``integrator``: auto, rk4 (with ``time_step_s``), adaptive, stiff;
    ``tolerance``: the adaptive integrators' relative tolerance."""
    f = np.linspace(1.0, 15.0, 281) if freqs_hz is None else np.asarray(freqs_hz, dtype=float)
    if f.ndim != 1:
        raise TypeError("freqs_hz: a 1-D sequence of frequencies (Hz)")
    out = _core.freq(
        _study(study),
        law,
        [float(x) for x in f],
        actuator,
        integrator,
        time_step_s,
        float(tolerance),
        bool(allow_unstable_step),
        bool(allow_large),
        int(threads or 0),
    )
    # A non-finite value is never a result: an output that is identically zero (the
    # passive law's actuator force) has no dB value, written None as the CLI writes null.
    for k, v in list(out.items()):
        if isinstance(v, np.ndarray) and v.dtype.kind == "f" and not np.all(np.isfinite(v)):
            out[k] = [float(x) if math.isfinite(x) else None for x in v]
    return Response(out)


def state_space(
    study: Optional[Study], law: str = "optimal"
) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The closed loop of a linear ``law`` as (A, B, C, D), for ``control.ss(A, B, C, D)``.

    Input: the road displacement x0 (m). Outputs, in order, :data:`OUTPUTS`: body x2 (m),
    axle x1 (m), body acceleration x2'' (m/s²), suspension travel x1 − x2 (m), tyre
    deflection x1 − x0 (m), dynamic tyre load / static load (1), actuator force (N),
    relative velocity x3 − x4 (m/s). States: the absolute axle and body displacements and
    velocities [x1, x2, x3, x4] (m, m, m/s, m/s) followed by the controller's own states
    (the frequency-shaped law's filter state). C (sI − A)⁻¹ B + D equals ``freq``'s
    ``response``."""
    a, b, c, d, _names, _units = _core.state_space(_study(study), law)
    return a, b, c, d


def _matrix(name: str, m: Any) -> np.ndarray:
    x = np.atleast_2d(np.asarray(m, dtype=float))
    if x.ndim != 2:
        raise TypeError(f"{name}: a 2-D array")
    return np.ascontiguousarray(x)


def care(
    a: Any,
    b: Any,
    q: Any,
    r: Any,
    e: Any = None,
    s: Any = None,
    balanced: bool = True,
) -> Tuple[np.ndarray, np.ndarray, Dict[str, Any]]:
    """The stabilising solution of the CARE, with scipy.linalg.solve_continuous_are's
    arguments (``e`` the descriptor matrix, ``s`` the cross term):

        Aᵀ X E + Eᵀ X A − (Eᵀ X B + S) R⁻¹ (Bᵀ X E + Sᵀ) + Q = 0,

    returned as (X, K, info) with K = R⁻¹ (Bᵀ X E + Sᵀ) for u = −K x. ``info``:
    ``relative_residual`` (‖residual‖_F/‖X‖_F of this equation), ``backward_error``,
    ``symmetry_error``, ``closed_loop_poles`` (complex: eig(A − BK, E)), ``iterations``,
    ``refinement_steps``, ``descriptor_condition`` (κ₁(E), or None). E is reduced by E⁻¹
    and refused (CareError, reason ``singular_descriptor``) when κ₁(E) > 1e12."""
    return _core.care(
        _matrix("a", a),
        _matrix("b", b),
        _matrix("q", q),
        _matrix("r", r),
        None if e is None else _matrix("e", e),
        None if s is None else _matrix("s", s),
        bool(balanced),
    )


def riccati(a: Any, b: Any, q: Any, r: Any) -> Dict[str, Any]:
    """The standard CARE AᵀX + XA − XBR⁻¹BᵀX + Q = 0 as one dict (``suspension
    riccati``'s quantities): ``x``, ``k`` (u = −Kx) and the diagnostics of :func:`care`."""
    X, K, info = care(a, b, q, r)
    return {"x": X, "k": K, **info}


def step(study: Optional[Study] = None, law: str = "optimal", **flags: Any) -> Dict[str, Any]:
    """``suspension step --json``: the exact step response of linear laws and its
    characteristics. Flags as keywords: ``controller``, ``amplitude`` (m), ``duration``
    (s), ``time_step`` (s), ``allow_large``."""
    flags.setdefault("controller", law)
    return _arrays(_command("step", study, **flags))


def compare(study: Optional[Study] = None, **flags: Any) -> Dict[str, Any]:
    """``suspension compare --json``: ride metrics of the controllers on an ISO 8608 road
    (keywords are the command's flags, e.g. ``road_class="C"``, ``speed=20``)."""
    return _arrays(_command("compare", study, **flags))


def road(**flags: Any) -> Dict[str, Any]:
    """``suspension road --json``: an ISO 8608 road profile's synthesis and its PSD
    (keywords: ``class_="C"``, ``speed`` (m/s), ``duration`` (s), ``time_step`` (s),
    ``seed``, ``method``, ``tracks``, ``track_width`` (m)); it takes no study."""
    if "class_" in flags:
        flags["class"] = flags.pop("class_")
    return _arrays(_command("road", None, **flags))


def simulate(study: Optional[Study] = None, **flags: Any) -> Dict[str, Any]:
    """``suspension simulate --json``: a time run through the hydraulic actuator."""
    return _arrays(_command("simulate", study, **flags))


def sweep(study: Optional[Study], vary: Mapping[str, Any], **flags: Any) -> Any:
    """``suspension sweep --json``: keys swept through the hydraulic actuator's
    responses; ``vary={key: [values]}`` (the key's SI unit), other flags as keywords
    (``controller``, ``freq``/``input``, ``from_``/``to``/``points``)."""
    if "from_" in flags:
        flags["from"] = flags.pop("from_")
    args = ["sweep", "--json"] + _study(study).cli_args() + _vary_args(vary) + _flags(flags)
    return _arrays(json.loads(_core.run_cli(args)))


def force_loop(study: Optional[Study] = None, **flags: Any) -> Dict[str, Any]:
    """``suspension force-loop --json``: the hydraulic force loop's diagnosis."""
    return _arrays(_command("force-loop", study, **flags))


def size_valve(study: Optional[Study] = None, **flags: Any) -> Dict[str, Any]:
    """``suspension size-valve --json``: the servo-valve sizing and its check."""
    return _arrays(_command("size-valve", study, **flags))


def fit(study: Optional[Study] = None, **flags: Any) -> Dict[str, Any]:
    """``suspension fit --json``: identification of keys from measured data (``data``: a
    file path; ``keys``: the keys to fit)."""
    return _arrays(_command("fit", study, **flags))


def report(
    study: Optional[Study],
    out: Union[str, "os.PathLike[str]"] = "report",
    single_file: bool = False,
    threads: Optional[int] = None,
) -> Dict[str, Any]:
    """``suspension report``: the whole thesis analysis of the study as one HTML page,
    ``out/index.html`` (``out`` a directory, made if missing), with the data behind every
    figure and table as ``out/data/<id>.csv`` (``single_file=True``: inside the page as
    ``data:`` links, no ``data/``). ``threads``: the nonlinear sweeps' threads (1 to
    4096; None: every core). The GIL is released while it runs (about a second).

    Returns what was written: ``page`` (the page's path), ``data_files`` (the CSV paths,
    in id order), ``sections``, ``appendices``, ``figures`` (counts), ``page_bytes``,
    ``data_bytes`` (bytes), ``findings`` (the summary's lines, each a dict ``section``,
    ``lead``, ``text``, ``link`` (the anchor on the page), ``label``), ``elapsed_s`` (s)
    and ``command`` (the ``suspension report`` command line that writes the same page).

    A directory that cannot be written raises :class:`OutputError` (``path``), before
    any section is computed where that can be seen, and a failed write leaves no page."""
    return _core.report(
        _study(study), os.fspath(out), bool(single_file), None if threads is None else int(threads)
    )


# ------------------------------------------------------------------------------ batch


class Distribution:
    """The values of one varied key (the CLI's ``--vary KEY=SPEC``)."""

    def __init__(self, spec: str) -> None:
        self.spec = spec

    def __repr__(self) -> str:
        return f"Distribution({self.spec!r})"


def _num(x: float, name: str) -> str:
    x = float(x)
    if not math.isfinite(x):
        raise ConfigError(f"{name} = {x} is not a finite number")
    return repr(x)


def normal(mean: float, sd: float) -> Distribution:
    """Normal draws with mean ``mean`` and standard deviation ``sd`` (the key's unit)."""
    return Distribution(f"normal({_num(mean, 'mean')},{_num(sd, 'sd')})")


def uniform(lo: float, hi: float) -> Distribution:
    """Uniform draws on [lo, hi] (the key's unit)."""
    return Distribution(f"uniform({_num(lo, 'lo')},{_num(hi, 'hi')})")


def lognormal(mu_log: float, sigma_log: float) -> Distribution:
    """exp(mu_log + sigma_log·z), z standard normal: mu_log and sigma_log are the mean and
    standard deviation of the value's natural logarithm."""
    return Distribution(f"lognormal({_num(mu_log, 'mu_log')},{_num(sigma_log, 'sigma_log')})")


def grid(lo: float, hi: float, count: int) -> Distribution:
    """``count`` evenly spaced values from lo to hi, both included (a grid axis)."""
    return Distribution(f"{_num(lo, 'lo')}:{_num(hi, 'hi')}:{int(count)}")


def _vary_args(vary: Mapping[str, Any]) -> List[str]:
    if not vary:
        raise ConfigError("batch: vary needs at least one key")
    out: List[str] = []
    for key, v in vary.items():
        if isinstance(v, Distribution):
            spec = v.spec
        elif isinstance(v, str):
            spec = v
        else:
            values = np.asarray(v, dtype=float).ravel()
            spec = ",".join(_num(x, key) for x in values)
        out += ["--vary", f"{key}={spec}"]
    return out


def _parse_rows(text: str) -> List[Dict[str, Any]]:
    return [json.loads(line) for line in text.splitlines() if line]


def _run_shard(args: List[str], index: int, count: int) -> List[Dict[str, Any]]:
    """One shard of a batch (a Dask task): rows ``⌊runs·index/count⌋..``; one thread,
    because Dask supplies the parallelism."""
    from suspension import _core as core

    text = core.run_cli(args + ["--shard", f"{index}/{count}", "--threads", "1"])
    return _parse_rows(text)


def batch(
    study: Optional[Study],
    vary: Mapping[str, Any],
    n: Optional[int] = None,
    seed: int = 1,
    job: str = "freq",
    shard: Optional[Tuple[int, int]] = None,
    client: Any = None,
    *,
    threads: Optional[int] = None,
    chunks: Optional[int] = None,
    **flags: Any,
) -> Rows:
    """Many runs of one job on a study whose keys vary: ``suspension batch``.

    ``vary``: ``{key: values}`` with values a list (grid axis), :func:`grid`, or a
    distribution (:func:`normal`, :func:`uniform`, :func:`lognormal`; then ``n`` runs,
    run i drawn from a generator seeded by (``seed``, i) only). ``job``: ``freq``,
    ``freq:hydraulic`` or ``step``. ``shard=(i, N)``: only slice i of 0..N−1. Other
    keywords are the command's flags (``controller``, ``from_``/``to``/``points``/``log``,
    ``amplitude``, ``duration``, ``time_step``, ``integrator``, ``allow_large``).

    ``client=None``: the runs on local threads (``threads``, default all cores) in Rust,
    GIL released. ``client=`` a ``dask.distributed.Client``: the runs cut into ``chunks``
    shards (default 4 per worker thread), one task each, gathered in index order. Both
    give the same rows, bit for bit, as the CLI's JSON lines."""
    if "from_" in flags:
        flags["from"] = flags.pop("from_")
    args = ["batch"] + _study(study).cli_args() + _vary_args(vary)
    if n is not None:
        args += ["--n", str(int(n))]
    args += ["--seed", str(int(seed)), "--job", job] + _flags(flags)
    if client is None:
        extra: List[str] = []
        if shard is not None:
            extra += ["--shard", f"{int(shard[0])}/{int(shard[1])}"]
        if threads is not None:
            extra += ["--threads", str(int(threads))]
        return Rows(_parse_rows(_core.run_cli(args + extra)))
    from . import _dask

    return Rows(_dask.run(client, args, shard, chunks))
