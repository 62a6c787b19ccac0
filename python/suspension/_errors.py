"""The exceptions of the suspension package.

Every error the package raises for a bad input or a failed computation is a
:class:`SuspensionError`, itself a :class:`ValueError`. The subclasses carry the typed
fields of the Rust library's errors as attributes (``None`` where the library gives none).
"""

from __future__ import annotations

from typing import Any, Optional


class SuspensionError(ValueError):
    """Base class: a value the toolkit refuses or a computation that failed.

    ``hint`` is the CLI's one-line advice when the error came from a command; ``output``
    the partial result of a run that did not converge (the command's text), else None.
    """

    def __init__(self, message: str, **attrs: Any) -> None:
        super().__init__(message)
        self.message = message
        self.hint: Optional[str] = attrs.pop("hint", None)
        self.output: Optional[str] = attrs.pop("output", None)
        for k, v in attrs.items():
            setattr(self, k, v)

    def __reduce__(self):  # picklable with its attributes (Dask sends errors back)
        attrs = {k: v for k, v in self.__dict__.items() if k != "message"}
        return (_rebuild, (type(self), self.message, attrs))


def _rebuild(cls, message, attrs):
    return cls(message, **attrs)


class ParameterError(SuspensionError):
    """A configuration value the study refuses.

    Attributes: ``key`` (the dotted configuration key, e.g. ``vehicle.body_mass``),
    ``value`` (the offending value, in ``unit``), ``unit`` (its SI unit, ``""`` or ``"1"``
    for a pure number) and ``accepted`` (what the key accepts).
    """

    key: str
    value: float
    unit: str
    accepted: str


class ConfigError(SuspensionError):
    """A configuration that cannot be read: unknown key or preset, bad TOML, a choice
    that does not exist, an unknown controller or option name."""


class CareError(SuspensionError):
    """A CARE without a (computable) stabilising solution, or unusable data.

    ``reason``: ``dimension_mismatch``, ``empty``, ``non_finite``, ``q_not_symmetric``,
    ``r_not_symmetric``, ``r_not_positive_definite``, ``not_stabilisable``,
    ``imaginary_axis_eigenvalues``, ``not_representable``, ``singular_descriptor``, ...
    """

    reason: str


class AnalysisError(SuspensionError):
    """A design or analysis that failed: an unstable loop, a refused integration, a
    run that did not settle, a semi-active law asked for a linear loop."""


class BudgetError(SuspensionError):
    """Work refused before it started because its estimate exceeds the budget.

    Attributes (when the library's typed error is available): ``what``, ``quantity``,
    ``unit``, ``estimate``, ``limit``, ``raisable`` (``allow_large=True`` would accept it).
    """


class OutputError(SuspensionError):
    """A file or directory that cannot be written (``report``'s ``out``).

    ``path``: the path as given; the message names the file that failed and the
    system's reason, ``hint`` what to do. Nothing half-written is left behind (the report
    writes temporaries and renames them into place last).
    """

    path: str


__all__ = [
    "SuspensionError",
    "ParameterError",
    "ConfigError",
    "CareError",
    "AnalysisError",
    "BudgetError",
    "OutputError",
]
