"""Error types raised by the analysis functions for bad arguments."""

from __future__ import annotations

from geardyn.errors import GeardynError

__all__ = ["AccuracyError", "AnalysisError", "ReductionError", "TooFewModesError"]


class AnalysisError(GeardynError):
    """A bad argument to an analysis function (unknown DOF, bad frequency, bad mode count...).

    A :class:`~geardyn.errors.GeardynError`, hence a :class:`ValueError`, so
    ``except ValueError`` catches it.  The message is one line that names the offending
    argument and its value.
    """


class TooFewModesError(AnalysisError):
    """More modes were asked for than the model has flexible (non-rigid-body) modes.

    ``field`` is ``"n_modes"``, ``value`` the number asked for and ``available`` the number
    that exists, so that a caller can ask again for fewer (as :func:`~geardyn.analysis.campbell`
    does with its spare modes) without reading the message.

    Parameters
    ----------
    message : str
        The one-line message.
    n_modes : int
        The number of modes asked for.
    available : int
        The number of flexible modes the model has.
    """

    def __init__(self, message: str, *, n_modes: int, available: int):
        super().__init__(message, field="n_modes", value=n_modes,
                         rule=f"at most {available} modes exist")
        self.available = available


class AccuracyError(AnalysisError):
    """A modal result whose accuracy figures stay above geardyn's thresholds after refinement.

    ``failure`` says which figure failed (eigen residual, biorthonormality, error bound) and
    ``cause`` the likely cause in model terms (e.g. a bearing damping far above critical).

    Parameters
    ----------
    message : str
        The one-line message.
    failure : str
        Which accuracy figure failed.
    cause : str
        The likely cause, in model terms.
    """

    def __init__(self, message: str, *, failure: str = "", cause: str = ""):
        super().__init__(message)
        self.failure, self.cause = failure, cause


class ReductionError(AccuracyError):
    """A reduced (Krylov) FRF whose error estimate stays above the requested ``rtol``.

    Raised by ``geardyn.frf(..., method="reduced")`` when adding expansion points no longer
    brings the estimate down (too many points, or only rounding left to learn).  ``field`` is
    the argument to change (``"rtol"``), ``value`` its value and ``rule`` the estimate reached.

    Parameters
    ----------
    message : str
        The one-line message.
    field : str
        The argument concerned.
    value : object
        Its value.
    rule : str
        What was reached instead.
    """

    def __init__(self, message: str, *, field: str = "", value=None, rule: str = ""):
        super().__init__(message, failure="reduced FRF error estimate")
        self.field, self.value, self.rule = field, value, rule
