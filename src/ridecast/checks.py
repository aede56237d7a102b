"""Checks of user values shared by the modules: numbers given as arrays, time bases.

Each turns a value numpy would take silently (text such as ``"1.5"``, True/False, a complex
number whose imaginary part it would drop) or fail on with its own error (a ragged list)
into an :class:`~ridecast.errors.InputError` that names the argument, its value and the
rule.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ridecast.errors import InputError


def show(value: Any) -> str:
    """``repr(value)`` on one line, cut at 60 characters: for an error message."""
    text = " ".join(repr(value).split())
    return text if len(text) <= 60 else text[:57] + "..."


def real_array(values: ArrayLike, field: str, what: str = "numbers") -> NDArray[np.float64]:
    """``values`` as an array of floats (a float64 array as it is, no copy), or
    :class:`InputError` naming ``field``, the value and the rule (``what``, e.g.
    ``"frequencies [Hz]"``). Converted first (a ragged list fails there, not in a later
    test), then refused if complex, text or True/False (a mask passed for a signal)."""
    try:
        array = np.asarray(values)
    except (TypeError, ValueError):
        raise InputError(
            f"{field} = {show(values)}: must be {what} in a rectangular array (lists of one length)"
        ) from None
    if np.iscomplexobj(array):
        raise InputError(f"{field} = {show(values)}: must be real {what}, not complex")
    # An object array (a pandas column of strings, a list of Python values) holds values
    # that astype(float) would take as numbers: "1.5" as 1.5, True as 1.
    kind = array.dtype.kind
    objects = array.ravel().tolist() if kind == "O" else []
    if kind in "USV" or any(isinstance(v, str | bytes) for v in objects):
        raise InputError(f"{field} = {show(values)}: must be {what}, not text")
    if kind == "b" or any(isinstance(v, bool | np.bool_) for v in objects):
        raise InputError(f"{field} = {show(values)}: must be {what}, not True/False")
    try:
        return array.astype(float, copy=False)
    except (TypeError, ValueError):
        raise InputError(f"{field} = {show(values)}: must be {what}") from None


#: Relative tolerance on the time step of a "uniform" time base (CSV rounding): rig records
#: and responses read from files.
TIME_STEP_TOLERANCE = 1e-3


def uneven_step(time: NDArray[np.float64]) -> tuple[float, int | None]:
    """The median step of ``time`` (1-D, >= 2 samples) [s] and the index of its first step
    that differs from the median by more than :data:`TIME_STEP_TOLERANCE` (NaN steps
    included), or None if there is none."""
    steps = np.diff(time)
    median = float(np.median(steps))
    deviation = ~(np.abs(steps - median) <= TIME_STEP_TOLERANCE * abs(median))
    return median, (int(np.argmax(deviation)) if np.any(deviation) else None)
