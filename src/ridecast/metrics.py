"""Ride metrics: statistics, PSD, ISO 2631-1 frequency weighting, VDV, MTVV and ride summaries.

Pure functions on arrays. Time signals carry time on the **last axis**; any leading axes
(realisations, channels) are batched, so ``weighted_rms(acc, fs)`` with ``acc`` of shape
``(n_realisations, n_samples)`` returns shape ``(n_realisations,)``.

Frequency weightings
--------------------
ISO 2631-1:1997, Annex A defines every weighting as a cascade of analogue filters whose
parameters ISO 8041 repeats (:data:`WEIGHTINGS`)::

    H(s) = K * Hh(s) * Hl(s) * Ht(s) * Hs(s)

    Hh(s) = s^2 / (s^2 + w1 s / Q1 + w1^2)             band limiting high-pass, Q1 = 1/sqrt2
    Hl(s) = w2^2 / (s^2 + w2 s / Q2 + w2^2)            band limiting low-pass,  Q2 = 1/sqrt2
    Ht(s) = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)    acceleration-velocity transition
    Hs(s) = (w5/w6)^2 (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2)   upward step

with w_i = 2 pi f_i; an infinite f_i removes its term. :func:`frequency_weighting` evaluates
this exactly; :func:`weighting_filter` turns it into a digital filter (second-order sections,
bilinear transform with each section pre-warped at its own characteristic frequency).

Accuracy of the digital filter (measured by the tests): at fs = 1 kHz its magnitude is within
1.5 % of the analogue weighting from 0.5 Hz to 80 Hz and within 0.05 % up to 10 Hz (the error
is the bilinear frequency warping of the roll-off above the transition); it falls as 1/fs^2
(0.35 % at 2 kHz). Nearer the Nyquist frequency the warping grows (at 256 Hz, -25 % at
80 Hz), so below :data:`FILTER_RATE_FACTOR` times the weighting's highest filter frequency
(500 Hz for Wk, Wd, We, Wc) the metric functions' default ``method="auto"`` applies the
analogue weighting exactly in the frequency domain instead (``method="fft"``, a linear
convolution through zero padding, so both routes weight a record the same way but for the
warping and, near the Nyquist frequency, the cut-off weighting's two-sided tail); a 200 Hz
rig record is weighted that way.

References
----------
ISO 2631-1:1997 Mechanical vibration and shock — Evaluation of human exposure to whole-body
vibration — Part 1: General requirements (Annex A weightings; 6.1 a_w; 6.3 running RMS, MTVV
and VDV; 6.5 vibration total value; clauses 7 and 8 multiplying factors; Annex C comfort
reactions).
ISO 8041-1:2017 Human response to vibration — Measuring instrumentation (weighting
parameters; design-goal factors, Annex B).
Griffin, M. J. (1998), J. Sound Vib. 215(4), 883-914 (the 1.4 health factor on x and y, not
used for comfort).
"""

from __future__ import annotations

import functools
import math
import warnings
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ridecast.checks import real_array, show
from ridecast.errors import InputError, RidecastWarning

__all__ = [
    "COMFORT_REACTIONS",
    "COMFORT_SEAT_MULTIPLIERS",
    "CREST_FACTOR_LIMIT",
    "FILTER_RATE_FACTOR",
    "HEALTH_SEAT_MULTIPLIERS",
    "LIFT_OFF_WARNING",
    "NOT_COMFORT_WEIGHTINGS",
    "SETTLING_CYCLES",
    "VDV_RATIO_LIMIT",
    "VIBRATION_FREE",
    "WEIGHTINGS",
    "WeightingMethod",
    "WeightingParameters",
    "band_psd_table",
    "comfort_reaction",
    "comfort_reactions",
    "crest_factor",
    "dynamic_load_coefficient",
    "frequency_weighting",
    "lift_off_fraction",
    "lift_off_warning",
    "mtvv",
    "peak",
    "psd",
    "psd_at",
    "resolve_method",
    "ride_summary",
    "rms",
    "running_rms",
    "std",
    "travel_max",
    "travel_rms",
    "vdv",
    "vibration_total_value",
    "weight_signal",
    "weighted_rms",
    "weighting_filter",
]

_SQRT_HALF = 1.0 / math.sqrt(2.0)
_INF = math.inf


@dataclass(frozen=True)
class WeightingParameters:
    """ISO 8041 parameters of one frequency weighting (ISO 2631-1:1997, Annex A).

    Frequencies in [Hz]; ``math.inf`` removes the corresponding filter term. ``gain`` is the
    overall factor K [-].
    """

    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float
    q5: float
    f6: float
    q6: float
    q1: float = _SQRT_HALF
    q2: float = _SQRT_HALF
    gain: float = 1.0
    use: str = ""


#: ISO 8041 weighting parameters (the same as ISO 2631-1:1997 Annex A for Wc, Wd, We, Wf,
#: Wj, Wk; Wb as ISO 2631-4:2001 Table A.1 but with the exact Q1 = 1/sqrt2 and K = 1.024 of
#: ISO 8041). Read from the ISO 8041 parameter table reproduced in the Larson Davis HVM200
#: reference manual (Table 3.1, "source: ISO 8041"); checked against the ISO 8041-1:2017
#: Annex B factors by the tests (all within 0.05 %).
WEIGHTINGS: dict[str, WeightingParameters] = {
    "Wk": WeightingParameters(
        f1=0.4, f2=100.0, f3=12.5, f4=12.5, q4=0.63, f5=2.37, q5=0.91, f6=3.35, q6=0.91,
        use="vertical (z) seat, standing, recumbent; health, comfort, perception",
    ),
    "Wd": WeightingParameters(
        f1=0.4, f2=100.0, f3=2.0, f4=2.0, q4=0.63, f5=_INF, q5=1.0, f6=_INF, q6=1.0,
        use="horizontal (x, y) seat, standing; health, comfort, perception",
    ),
    "Wc": WeightingParameters(
        f1=0.4, f2=100.0, f3=8.0, f4=8.0, q4=0.63, f5=_INF, q5=1.0, f6=_INF, q6=1.0,
        use="seat back, x axis",
    ),
    "We": WeightingParameters(
        f1=0.4, f2=100.0, f3=1.0, f4=1.0, q4=0.63, f5=_INF, q5=1.0, f6=_INF, q6=1.0,
        use="rotational (roll, pitch, yaw) on the seat [rad/s^2]",
    ),
    "Wf": WeightingParameters(
        f1=0.08, f2=0.63, f3=_INF, f4=0.25, q4=0.86, f5=0.0625, q5=0.80, f6=0.10, q6=0.80,
        use="vertical, motion sickness",
    ),
    "Wj": WeightingParameters(
        f1=0.4, f2=100.0, f3=_INF, f4=_INF, q4=1.0, f5=3.75, q5=0.91, f6=5.32, q6=0.91,
        use="recumbent, vertical under the head",
    ),
    "Wb": WeightingParameters(
        f1=0.4, f2=100.0, f3=16.0, f4=16.0, q4=0.55, f5=2.5, q5=0.90, f6=4.0, q6=0.95,
        gain=1.024, use="vertical, railway passengers (ISO 2631-4:2001; BS 6841:1987)",
    ),
}  # fmt: skip


def _parameters(name: str) -> WeightingParameters:
    try:
        return WEIGHTINGS[name]
    except (KeyError, TypeError):
        raise InputError(
            f"weighting: unknown weighting {name!r}; known weightings are "
            + ", ".join(sorted(WEIGHTINGS))
        ) from None


def _analog_sections(name: str) -> list[tuple[list[float], list[float], float]]:
    """Second-order analogue sections (b, a in descending powers of s, pre-warp omega).

    ISO 2631-1:1997, Annex A, Eqs. (A.1)-(A.4) with the ISO 8041 parameters.
    """
    p = _parameters(name)
    w1, w2 = 2 * math.pi * p.f1, 2 * math.pi * p.f2
    sections: list[tuple[list[float], list[float], float]] = [
        ([1.0, 0.0, 0.0], [1.0, w1 / p.q1, w1 * w1], w1),  # Hh, band-limiting high-pass
        ([w2 * w2], [1.0, w2 / p.q2, w2 * w2], w2),  # Hl, band-limiting low-pass
    ]
    if math.isfinite(p.f4):  # Ht, acceleration-velocity transition
        w4 = 2 * math.pi * p.f4
        b = [1.0 / (2 * math.pi * p.f3), 1.0] if math.isfinite(p.f3) else [1.0]
        sections.append((b, [1.0 / (w4 * w4), 1.0 / (p.q4 * w4), 1.0], w4))
    if math.isfinite(p.f5) and math.isfinite(p.f6):  # Hs, upward step
        w5, w6 = 2 * math.pi * p.f5, 2 * math.pi * p.f6
        scale = (w5 / w6) ** 2
        b = [scale / (w5 * w5), scale / (p.q5 * w5), scale]
        sections.append((b, [1.0 / (w6 * w6), 1.0 / (p.q6 * w6), 1.0], math.sqrt(w5 * w6)))
    return sections


def frequency_weighting(name: str, frequency_hz: ArrayLike) -> NDArray[np.complex128]:
    """Complex frequency response of an ISO 2631-1 frequency weighting.

    The overall weighting ``H = K Hh Hl Ht Hs`` including the band limiting (ISO 2631-1:1997,
    Annex A, parameters :data:`WEIGHTINGS`), evaluated exactly at ``s = j 2 pi f``.

    Parameters
    ----------
    name : str
        ``"Wk"``, ``"Wd"``, ``"Wc"``, ``"We"``, ``"Wf"``, ``"Wj"`` or ``"Wb"``.
    frequency_hz : array_like
        Frequencies [Hz], any shape, >= 0.

    Returns
    -------
    ndarray of complex
        H(j 2 pi f) [-] (for ``We``: [(rad/s^2) / (rad/s^2)]), same shape as the input.
        ``abs()`` gives the weighting factor that ISO 2631-1 Table 3 lists at the nominal
        one-third-octave frequencies; the tests check Wk and Wd to 1 % there (but Wd at
        10 Hz, a misprint in the table) and every weighting to 0.1 % against the 4-figure
        ISO 8041-1 Annex B factors at the exact band centres.

    Examples
    --------
    >>> round(float(abs(frequency_weighting("Wk", 6.3))), 3)  # ISO 2631-1 Table 3: 1.054
    1.054
    """
    f = real_array(frequency_hz, "frequency_hz", "frequencies [Hz]")
    if not np.all(np.isfinite(f)) or np.any(f < 0):
        raise InputError(
            f"frequency_hz = {show(frequency_hz)}: frequencies must be finite and >= 0 Hz"
        )
    s = 2j * math.pi * f
    response = np.full(f.shape, _parameters(name).gain, dtype=complex)
    for b, a, _ in _analog_sections(name):
        response *= np.polyval(b, s) / np.polyval(a, s)
    return response


#: ``method="auto"`` uses the digital filter at sampling frequencies of at least this many
#: times the weighting's highest filter frequency (there its error at 80 Hz is within 6 %,
#: 0.5 dB), else the exact FFT route.
FILTER_RATE_FACTOR = 5.0


def _highest_filter_frequency(name: str) -> float:
    """The highest characteristic frequency of the weighting's sections [Hz]."""
    return max(w for _, _, w in _analog_sections(name)) / (2 * math.pi)


#: The FFT route pads each record with this many periods of the weighting's lowest filter
#: frequency (f1: 25 s for Wk at 0.4 Hz), over which the analogue impulse response decays to
#: below 1e-12 of its peak (slowest pole: decay rate 2 pi f1 / (2 Q1), Q1 = 1/sqrt2). The
#: weighting sampled up to the Nyquist frequency, where it is not zero (Wk at 100 Hz: 0.09,
#: Wj: 0.71), has a slowly decaying two-sided tail as well: 200 cycles instead of 10 move a
#: 200 Hz record's weighted signal by 4e-6 of its peak for Wk, 2e-4 for Wj.
SETTLING_CYCLES = 10.0

#: Samples (rows x padded length) the FFT route transforms at once (16 MB a real array).
FFT_CHUNK_SAMPLES = 2**21


def _lowest_filter_frequency(name: str) -> float:
    """The lowest characteristic frequency of the weighting's sections [Hz]."""
    return min(w for _, _, w in _analog_sections(name)) / (2 * math.pi)


def _number(value: Any) -> float:
    """``float(value)`` for a real number; a bool or text (which ``float`` would take) is a
    ValueError, as the array arguments refuse them (:func:`_as_array`)."""
    if isinstance(value, bool | str | bytes):
        raise ValueError(value)
    return float(value)


def _check_fs(fs: float) -> float:
    try:
        fs = _number(fs)
    except (TypeError, ValueError):
        raise InputError(f"fs: sampling frequency must be a number, got {fs!r}") from None
    if not math.isfinite(fs) or fs <= 0:
        raise InputError(f"fs: sampling frequency must be > 0 Hz, got {fs}")
    return fs


def weighting_filter(name: str, fs: float) -> NDArray[np.float64]:
    """Digital filter of an ISO 2631-1 weighting as second-order sections.

    Each analogue section of ISO 2631-1:1997 Annex A is mapped by the bilinear transform,
    pre-warped at the section's own characteristic frequency (f1, f2, f4 and sqrt(f5 f6)), so
    those frequencies are reproduced exactly and the band limits stay in place.

    Accuracy (checked by the tests): the magnitude differs from :func:`frequency_weighting`
    by at most 1.5 % from 0.5 Hz to 80 Hz at ``fs = 1000`` Hz (1.42 % observed, at 80 Hz;
    < 0.05 % below 10 Hz), falling as 1/fs^2. Wf: < 0.1 % over 0.02-4 Hz.

    Parameters
    ----------
    name : str
        Weighting name, see :data:`WEIGHTINGS`.
    fs : float
        Sampling frequency [Hz]. Must exceed twice the highest filter frequency (200 Hz for
        the 100 Hz band limit of Wk, Wd, ...). Accuracy at 80 Hz: -1.4 % at 1 kHz, -5.7 % at
        500 Hz, -25 % at 256 Hz, -50 % at 201 Hz; below ``FILTER_RATE_FACTOR`` x that
        frequency the metric functions use the exact FFT route instead.

    Returns
    -------
    ndarray, shape (n_sections, 6)
        ``scipy.signal.sosfilt`` coefficients; the overall gain K is folded into the first
        section.
    """
    _parameters(name)  # validates the name before it reaches the cache
    return _weighting_filter_cached(name, _check_fs(fs)).copy()


@functools.lru_cache(maxsize=64)
def _weighting_filter_cached(name: str, fs: float) -> NDArray[np.float64]:
    from scipy import signal

    sections = _analog_sections(name)
    f_highest = _highest_filter_frequency(name)
    if not fs > 2 * f_highest:
        raise InputError(
            f"fs: sampling frequency {fs} Hz is too low for a digital filter of weighting "
            f"{name}: it must exceed {2 * f_highest:g} Hz (twice its {f_highest:g} Hz filter "
            "frequency); method='fft' (or 'auto') weights the spectrum exactly instead"
        )
    sos = []
    for b, a, w_prewarp in sections:
        # s = c (z - 1)/(z + 1) with c = w / tan(w / (2 fs)) maps s = j w exactly onto
        # z = exp(j w / fs); scipy's bilinear uses c = 2 fs', so pass fs' = c / 2.
        c = w_prewarp / math.tan(w_prewarp / (2 * fs))
        # bilinear returns numerator and denominator of the denominator's order: 2 here.
        bz, az = signal.bilinear(b, a, fs=c / 2)
        sos.append(np.concatenate([bz / az[0], az / az[0]]))
    out = np.array(sos)
    out[0, :3] *= _parameters(name).gain
    return out


@functools.lru_cache(maxsize=64)
def _steady_state(name: str, fs: float) -> NDArray[np.float64]:
    """``scipy.signal.sosfilt_zi`` of the weighting filter: its state for a unit constant
    input (cached: it costs more than filtering one short record)."""
    from scipy import signal

    steady = signal.sosfilt_zi(_weighting_filter_cached(name, fs))
    steady.flags.writeable = False
    return steady


def _broadcast(arrays: Mapping[str, NDArray[np.float64]]) -> tuple[int, ...]:
    """The broadcast shape of ``arrays`` (name -> array), or :class:`InputError` naming
    them, their shapes and numpy's rule."""
    try:
        return np.broadcast_shapes(*(a.shape for a in arrays.values()))
    except ValueError:
        shapes = ", ".join(f"{name} {a.shape}" for name, a in arrays.items())
        raise InputError(
            f"{shapes}: shapes do not broadcast together (axis by axis from the last, each "
            "length must be equal or 1)"
        ) from None


def _as_signal(values: ArrayLike, field: str = "signal") -> NDArray[np.float64]:
    x = real_array(values, field)
    if x.ndim == 0 or x.shape[-1] == 0:
        raise InputError(f"{field}: needs at least one sample on the last (time) axis")
    if not np.all(np.isfinite(x)):
        raise InputError(f"{field}: contains NaN or infinite values")
    return x


WeightingMethod = Literal["auto", "filter", "fft"]


def resolve_method(weighting: str, fs: float, method: WeightingMethod = "auto") -> str:
    """The weighting route ``method="auto"`` takes at ``fs``: ``"filter"`` or ``"fft"``."""
    if method == "auto":
        use_filter = _check_fs(fs) >= FILTER_RATE_FACTOR * _highest_filter_frequency(weighting)
        return "filter" if use_filter else "fft"
    if method not in ("filter", "fft"):
        raise InputError(f"method: must be 'auto', 'filter' or 'fft', got {method!r}")
    return method


def weight_signal(
    acc: ArrayLike, fs: float, weighting: str = "Wk", *, method: WeightingMethod = "auto"
) -> NDArray[np.float64]:
    """Frequency-weighted time history a_w(t) (ISO 2631-1:1997, 6.4 and Annex A).

    Parameters
    ----------
    acc : array_like
        Acceleration [m/s^2] (``We``: angular [rad/s^2]); time on the last axis.
    fs : float
        Sampling frequency [Hz].
    weighting : str
        Weighting name (default ``"Wk"``).
    method : {"auto", "filter", "fft"}
        ``"filter"``: causal digital filter from :func:`weighting_filter`, started in the
        steady state of the record's mean: an offset (gravity left in an accelerometer's
        signal) is removed by the band-limiting high-pass without a start-up transient; an
        acceleration record of zero mean starts from rest.
        ``"fft"``: the exact analogue weighting applied in the frequency domain to the record
        zero-padded by :data:`SETTLING_CYCLES` periods of the weighting's lowest filter
        frequency: a linear convolution, not a circular one, started like the filter at rest
        in the record's mean. For content well below the Nyquist frequency it is causal and
        the two routes differ by the filter's bilinear warping only; the weighting cut off at
        Nyquist, where it is not zero, spreads a step's content a few samples either way.
        ``"auto"`` (default): the filter if ``fs`` is at least :data:`FILTER_RATE_FACTOR`
        times the weighting's highest filter frequency (500 Hz for Wk), else the FFT.

    Returns
    -------
    ndarray
        Weighted signal, same shape and unit as ``acc``.
    """
    from scipy import signal

    x = _as_signal(acc, "acc")
    fs = _check_fs(fs)
    method = resolve_method(weighting, fs, method)
    lowest = _lowest_filter_frequency(weighting)
    if fs / 2 <= lowest:
        raise InputError(
            f"fs: a sampling frequency of {fs:g} Hz holds nothing above {fs / 2:g} Hz, below "
            f"weighting {weighting}'s band (from {lowest:.3g} Hz); fs is in Hz (1/dt), not the "
            "time step"
        )
    if method == "filter":
        sections = weighting_filter(weighting, fs)
        # (n_sections, ..., 2): the steady state for a constant input, times the mean.
        steady = _steady_state(weighting, fs)
        start = steady.reshape(len(sections), *([1] * (x.ndim - 1)), 2)
        start = start * np.mean(x, axis=-1, keepdims=True)
        return signal.sosfilt(sections, x, axis=-1, zi=start)[0]
    if method == "fft":
        import scipy.fft

        n = x.shape[-1]
        # Zero padding long enough for the weighting's impulse response to die out makes the
        # spectral product a linear (causal) convolution, not a circular one: without it the
        # step from the record's end back to its start is weighted as if it were signal.
        padded = n + math.ceil(SETTLING_CYCLES * fs / lowest)
        n_fft = scipy.fft.next_fast_len(padded, real=True)
        response = frequency_weighting(weighting, scipy.fft.rfftfreq(n_fft, d=1.0 / fs))
        rows = x.reshape(-1, n)
        out = np.empty_like(rows)
        # Rows a few at a time: the padding (25 s for Wk) may be many times a short record.
        chunk = max(1, FFT_CHUNK_SAMPLES // n_fft)
        for r0 in range(0, rows.shape[0], chunk):
            part = rows[r0 : r0 + chunk]
            spectrum = scipy.fft.rfft(part - part.mean(axis=-1, keepdims=True), n=n_fft, axis=-1)
            spectrum *= response
            out[r0 : r0 + chunk] = scipy.fft.irfft(spectrum, n=n_fft, axis=-1)[:, :n]
        return out.reshape(x.shape)
    raise InputError(f"method: must be 'auto', 'filter' or 'fft', got {method!r}")


# --------------------------------------------------------------------------- statistics


def rms(x: ArrayLike) -> NDArray[np.float64]:
    """Root mean square along the last axis, sqrt(mean(x^2)) [unit of x]."""
    return _rms(_as_signal(x))


def peak(x: ArrayLike) -> NDArray[np.float64]:
    """Peak value max|x| along the last axis [unit of x]."""
    return _peak(_as_signal(x))


def std(x: ArrayLike) -> NDArray[np.float64]:
    """Population standard deviation (ddof = 0) along the last axis [unit of x]."""
    return np.std(_as_signal(x), axis=-1)


def _rms(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`rms` of a checked signal (:func:`_as_signal`)."""
    return np.sqrt(np.einsum("...i,...i->...", x, x) / x.shape[-1])


def _peak(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`peak` of a checked signal: the larger of max x and -min x (no |x| copy); + 0.0
    turns the -0.0 of an all-zero signal (np.maximum(0.0, -0.0) is -0.0) into 0.0."""
    return np.maximum(np.max(x, axis=-1), -np.min(x, axis=-1)) + 0.0


def crest_factor(x: ArrayLike) -> NDArray[np.float64]:
    """Crest factor peak/RMS along the last axis [-]; NaN where the RMS is zero.

    ISO 2631-1:1997, 6.2 uses it on the *weighted* acceleration (basic method adequate for
    crest factors up to 9); pass a weighted signal for that.
    """
    x = _as_signal(x)
    return _crest_factor(_peak(x), _rms(x))


def _crest_factor(peak_value: NDArray[np.float64], rms_value: NDArray[np.float64]) -> NDArray:
    """Peak / RMS, NaN where the RMS is zero (:func:`crest_factor` of checked values)."""
    return np.divide(
        peak_value, rms_value, out=np.full(np.shape(rms_value), np.nan), where=rms_value > 0
    )


def travel_rms(travel: ArrayLike) -> NDArray[np.float64]:
    """Suspension travel RMS [m] along the last axis (travel = body point - wheel)."""
    return rms(travel)


def travel_max(travel: ArrayLike) -> NDArray[np.float64]:
    """Suspension travel maximum max|travel| [m] along the last axis."""
    return peak(travel)


def dynamic_load_coefficient(tire_force: ArrayLike, static_load: ArrayLike) -> NDArray[np.float64]:
    """Dynamic load coefficient RMS(dynamic tyre load) / static tyre load [-].

    Parameters
    ----------
    tire_force : array_like
        Dynamic tyre load (total minus static, positive in compression) [N], time on the
        last axis.
    static_load : array_like
        Static tyre load [N], > 0, broadcastable to the leading axes of ``tire_force``.
    """
    force, static = _tire_force_and_load(tire_force, static_load)
    return _rms(force) / static


def lift_off_fraction(tire_force: ArrayLike, static_load: ArrayLike) -> NDArray[np.float64]:
    """Fraction of the samples in which the tyre would lift off: dynamic load below minus the
    static load (the total load negative) [-].

    The linear models keep the tyre force linear in its deflection, so in those samples the
    tyre pulls the wheel down instead of leaving the road: the run is then that of a tyre
    glued to the road, not of the car. Arguments as :func:`dynamic_load_coefficient`.
    """
    return _lift_off_fraction(*_tire_force_and_load(tire_force, static_load))


def _lift_off_fraction(force: NDArray[np.float64], static: NDArray[np.float64]) -> NDArray:
    """:func:`lift_off_fraction` of a checked force and load (:func:`_tire_force_and_load`)."""
    return np.mean(force < -np.asarray(static)[..., None], axis=-1)


def _tire_force_and_load(
    tire_force: ArrayLike, static_load: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Checked dynamic tyre load (..., n_time) and static load (broadcastable to ...)."""
    static = real_array(static_load, "static_load", "static tyre loads [N]")
    if not np.all(np.isfinite(static)) or np.any(static <= 0):
        raise InputError(f"static_load: static tyre load must be > 0 N, got {static_load!r}")
    force = _as_signal(tire_force, "tire_force")
    leading = force.shape[:-1]
    try:
        fits = np.broadcast_shapes(static.shape, leading) == leading
    except ValueError:
        fits = False
    if not fits:
        raise InputError(
            f"static_load: shape {static.shape} does not broadcast to the leading axes "
            f"{leading} of tire_force {force.shape} (time on the last axis)"
        )
    return force, static


# --------------------------------------------------------------------------- ISO 2631-1


def weighted_rms(
    acc: ArrayLike, fs: float, weighting: str = "Wk", *, method: WeightingMethod = "auto"
) -> NDArray[np.float64]:
    """Frequency-weighted RMS acceleration a_w (ISO 2631-1:1997, 6.1, Eq. 1).

    a_w = [ (1/T) integral_0^T a_w(t)^2 dt ]^(1/2), the mean taken over all samples.

    Parameters
    ----------
    acc : array_like
        Acceleration [m/s^2], time on the last axis, leading axes batched.
    fs : float
        Sampling frequency [Hz].
    weighting : str
        Weighting name (default ``"Wk"``, vertical seat).
    method : {"auto", "filter", "fft"}
        See :func:`weight_signal`.

    Returns
    -------
    ndarray
        a_w [m/s^2], shape ``acc.shape[:-1]``. For a long sinusoid of amplitude A at f:
        A |W(f)| / sqrt2.
    """
    return rms(weight_signal(acc, fs, weighting, method=method))


def vdv(
    acc: ArrayLike, fs: float, weighting: str = "Wk", *, method: WeightingMethod = "auto"
) -> NDArray[np.float64]:
    """Fourth-power vibration dose value (ISO 2631-1:1997, 6.3, fourth power method).

    VDV = [ integral_0^T a_w(t)^4 dt ]^(1/4), integrated with the rectangle rule
    (sum a_w^4 / fs), which is exact for band-limited periodic signals sampled over whole
    periods.

    Returns
    -------
    ndarray
        VDV [m/s^1.75], shape ``acc.shape[:-1]``. For a sinusoid of weighted amplitude A_w
        over a whole number of periods T: (3 T / 8)^(1/4) A_w.
    """
    fs = _check_fs(fs)
    return _vdv(weight_signal(acc, fs, weighting, method=method), fs)


def _vdv(weighted: NDArray[np.float64], fs: float) -> NDArray[np.float64]:
    """VDV of a weighted signal: (sum a_w^4 / fs)^(1/4), the fourth power as a square of
    squares (``a**4`` took numpy's general power: 6 times slower)."""
    square = weighted * weighted
    return (np.einsum("...i,...i->...", square, square) / fs) ** 0.25


def running_rms(
    signal_values: ArrayLike,
    fs: float,
    window: float = 1.0,
    *,
    averaging: Literal["linear", "exponential"] = "linear",
) -> NDArray[np.float64]:
    """Running RMS of a (weighted) signal (ISO 2631-1:1997, 6.3, running RMS method).

    ``"linear"``: a(t0) = [ (1/tau) integral_{t0-tau}^{t0} a(t)^2 dt ]^(1/2), evaluated at every
    sample with a complete window (output length n - round(tau fs) + 1).
    ``"exponential"``: a(t0) = [ (1/tau) integral_{-inf}^{t0} a(t)^2 exp((t - t0)/tau) dt ]^(1/2)
    (the exponential form of ISO 8041), output length n.

    Parameters
    ----------
    signal_values : array_like
        Signal (normally already weighted), time on the last axis.
    fs : float
        Sampling frequency [Hz].
    window : float
        Integration time tau [s]; ISO 2631-1 recommends 1 s.
    """
    x = _as_signal(signal_values)
    fs = _check_fs(fs)
    try:
        window = _number(window)
    except (TypeError, ValueError):
        raise InputError(f"window: integration time must be a number [s], got {window!r}") from None
    if not (math.isfinite(window) and window * fs >= 2):
        raise InputError(
            f"window: integration time must span at least two samples ({2 / fs:g} s at {fs:g} "
            f"Hz), got {window}"
        )
    squared = x * x
    if averaging == "linear":
        n_window = max(1, round(window * fs))
        if n_window > x.shape[-1]:
            raise InputError(
                f"window: integration time {window} s needs {n_window} samples but the signal "
                f"has only {x.shape[-1]}"
            )
        cumulative = np.cumsum(squared, axis=-1)
        window_sum = cumulative[..., n_window - 1 :].copy()
        window_sum[..., 1:] -= cumulative[..., : x.shape[-1] - n_window]
        # Rounding of the differences of cumulative sums can dip just below zero.
        np.maximum(window_sum, 0.0, out=window_sum)
        return np.sqrt(window_sum / n_window)
    if averaging == "exponential":
        from scipy import signal

        # m_k = d m_(k-1) + (1 - d) a_k^2, d = exp(-1/(tau fs)): the exact discretisation
        # of dm/dt = (a^2 - m)/tau with a^2 held over each sample.
        decay = math.exp(-1.0 / (window * fs))
        mean_square = signal.lfilter([1.0 - decay], [1.0, -decay], squared, axis=-1)
        return np.sqrt(mean_square)
    raise InputError(f"averaging: must be 'linear' or 'exponential', got {averaging!r}")


def mtvv(
    acc: ArrayLike,
    fs: float,
    weighting: str = "Wk",
    window: float = 1.0,
    *,
    averaging: Literal["linear", "exponential"] = "linear",
    method: WeightingMethod = "auto",
) -> NDArray[np.float64]:
    """Maximum transient vibration value MTVV = max_t0 a_w(t0) (ISO 2631-1:1997, 6.3).

    The maximum of the running RMS (:func:`running_rms`, integration time ``window``, 1 s by
    default) of the weighted acceleration.

    Returns
    -------
    ndarray
        MTVV [m/s^2], shape ``acc.shape[:-1]``. For a sinusoid of weighted amplitude A_w and
        linear averaging: A_w [1/2 + |sin(w tau)| / (2 w tau)]^(1/2), w = 2 pi f.
    """
    aw = weight_signal(acc, fs, weighting, method=method)
    return np.max(running_rms(aw, fs, window, averaging=averaging), axis=-1)


#: ISO 2631-1:1997, Annex C (C.2.3) likely reactions to weighted RMS (or vibration total
#: value) [m/s^2]: (lower bound, upper bound, text). The standard's bands overlap.
COMFORT_REACTIONS: tuple[tuple[float, float, str], ...] = (
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, _INF, "extremely uncomfortable"),
)

# Single-answer rule: each overlap is split at its geometric midpoint, i.e. the reaction
# changes at 0.315, sqrt(0.5*0.63) = 0.561, sqrt(0.8*1.0) = 0.894, sqrt(1.25*1.6) = 1.414
# and sqrt(2.0*2.5) = 2.236 m/s^2.
_REACTION_SPLITS = (
    0.315,
    math.sqrt(0.5 * 0.63),
    math.sqrt(0.8 * 1.0),
    math.sqrt(1.25 * 1.6),
    math.sqrt(2.0 * 2.5),
)


def _check_magnitude(a_w: float) -> float:
    try:
        value = _number(a_w)
    except (TypeError, ValueError):
        raise InputError(f"a_w: weighted acceleration must be a number, got {a_w!r}") from None
    if not math.isfinite(value) or value < 0:
        raise InputError(f"a_w: weighted acceleration must be finite and >= 0 m/s^2, got {a_w}")
    return value


def comfort_reaction(a_w: float) -> str:
    """Likely comfort reaction for a weighted RMS acceleration (ISO 2631-1:1997, Annex C).

    ISO 2631-1 C.2.3 gives overlapping bands (< 0.315 not uncomfortable; 0.315-0.63 a little
    uncomfortable; 0.5-1 fairly; 0.8-1.6 uncomfortable; 1.25-2.5 very; > 2 extremely
    uncomfortable [m/s^2]). To give one answer, each overlap is split at its geometric
    midpoint: the reaction changes at 0.315, 0.561, 0.894, 1.414 and 2.236 m/s^2 (a value on
    a boundary takes the higher band). :func:`comfort_reactions` lists every band instead.

    Parameters
    ----------
    a_w : float
        Weighted RMS acceleration or vibration total value [m/s^2].

    Returns
    -------
    str
        The reaction text of the standard.
    """
    value = _check_magnitude(a_w)
    index = int(np.searchsorted(_REACTION_SPLITS, value, side="right"))
    return COMFORT_REACTIONS[index][2]


def comfort_reactions(a_w: float) -> tuple[str, ...]:
    """All ISO 2631-1 Annex C reaction bands that contain ``a_w`` [m/s^2] (lower <= a_w < upper)."""
    value = _check_magnitude(a_w)
    return tuple(text for low, high, text in COMFORT_REACTIONS if low <= value < high)


#: Axis multiplying factors (k_x, k_y, k_z) for a seated person, seat surface.
#: Health (ISO 2631-1:1997, clause 7): 1.4, 1.4, 1.0. Comfort (clause 8): 1.0, 1.0, 1.0.
#: (Griffin 1998 confirms the 1.4 for health and its absence for comfort.)
HEALTH_SEAT_MULTIPLIERS = (1.4, 1.4, 1.0)
COMFORT_SEAT_MULTIPLIERS = (1.0, 1.0, 1.0)


def vibration_total_value(
    a_wx: ArrayLike,
    a_wy: ArrayLike,
    a_wz: ArrayLike,
    multipliers: tuple[float, float, float] = COMFORT_SEAT_MULTIPLIERS,
) -> NDArray[np.float64]:
    """Point vibration total value a_v = sqrt(kx^2 a_wx^2 + ky^2 a_wy^2 + kz^2 a_wz^2).

    ISO 2631-1:1997, 6.5. The a_w are weighted RMS values (Wd for x and y, Wk for z on the
    seat); use :data:`COMFORT_SEAT_MULTIPLIERS` (all 1) for comfort and
    :data:`HEALTH_SEAT_MULTIPLIERS` (1.4, 1.4, 1) for health.

    Returns
    -------
    ndarray
        a_v [m/s^2], broadcast shape of the inputs.
    """
    factors = real_array(multipliers, "multipliers", "three numbers (k_x, k_y, k_z)")
    if factors.shape != (3,):
        raise InputError(
            f"multipliers: three numbers (k_x, k_y, k_z) expected, got {multipliers!r}"
        )
    kx, ky, kz = (float(k) for k in factors)
    if not all(math.isfinite(k) and k >= 0 for k in (kx, ky, kz)):
        raise InputError(f"multipliers: must be finite and >= 0, got {multipliers!r}")
    values = {}
    for name, a in (("a_wx", a_wx), ("a_wy", a_wy), ("a_wz", a_wz)):
        value = real_array(a, name, "numbers [m/s^2]")
        if not np.all(np.isfinite(value)) or np.any(value < 0):
            raise InputError(f"{name}: weighted RMS values must be finite and >= 0 m/s^2")
        values[name] = value
    _broadcast(values)
    ax, ay, az = values.values()
    return np.sqrt((kx * ax) ** 2 + (ky * ay) ** 2 + (kz * az) ** 2)


# --------------------------------------------------------------------------- spectra


def _default_nperseg(n: int, fs: float) -> int:
    """Segments of about 4 s (power of two samples, at least 2), resolution ~0.25 Hz."""
    return min(n, 2 ** math.ceil(math.log2(max(4.0 * fs, 2.0))))


def psd(
    signal_values: ArrayLike,
    fs: float,
    nperseg: int | None = None,
    *,
    window: str = "hann",
    noverlap: int | None = None,
    detrend: str | Literal[False] = "constant",
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """One-sided Welch power spectral density (``scipy.signal.welch``, density scaling).

    Scaling: for a signal in unit U (e.g. m/s^2) the PSD is in U^2/Hz (e.g. (m/s^2)^2/Hz),
    one-sided, so that its integral over 0..fs/2 equals the mean-square (variance after the
    default mean removal) of the signal.

    Parameters
    ----------
    signal_values : array_like
        Signal, time on the last axis, leading axes batched.
    fs : float
        Sampling frequency [Hz].
    nperseg : int, optional
        Segment length [samples]. Default: the power of two >= 4 s of samples (resolution
        about 0.25 Hz), capped at the signal length.
    window, noverlap, detrend
        Passed to ``scipy.signal.welch`` (defaults: Hann, 50 % overlap, mean removed).

    Returns
    -------
    frequency : ndarray
        Frequencies [Hz].
    psd_values : ndarray
        PSD [U^2/Hz], shape ``(*signal.shape[:-1], n_frequencies)``.
    """
    from scipy import signal

    x = _as_signal(signal_values)
    fs = _check_fs(fs)
    n = x.shape[-1]
    if nperseg is None:
        nperseg = _default_nperseg(n, fs)
    if n < 2:
        raise InputError(f"signal: a PSD needs at least two samples, got {n}")
    valid = isinstance(nperseg, int | np.integer) and not isinstance(nperseg, bool)
    if not (valid and 2 <= nperseg <= n):
        raise InputError(f"nperseg: must be an integer from 2 to {n}, got {nperseg!r}")
    # No records (a leading axis of length 0): scipy returns an empty array for the
    # frequencies too, so they come from a zero record of the same length.
    rows = x if x.size else np.zeros(n)
    try:
        frequency, values = signal.welch(
            rows,
            fs=fs,
            window=window,
            nperseg=int(nperseg),
            noverlap=noverlap,
            detrend=detrend,
            return_onesided=True,
            scaling="density",
            axis=-1,
        )
    except (TypeError, ValueError) as error:  # window, noverlap, detrend
        raise InputError(f"psd: {error}") from None
    if not x.size:
        values = np.empty((*x.shape[:-1], frequency.size))
    return frequency, values


def psd_at(
    psd_frequency: ArrayLike, psd_values: ArrayLike, at_hz: ArrayLike
) -> NDArray[np.float64]:
    """PSD values at given frequencies by linear interpolation along the last axis.

    Parameters
    ----------
    psd_frequency : array_like
        Increasing frequencies of the PSD [Hz], shape (n,).
    psd_values : array_like
        PSD [U^2/Hz], shape (..., n).
    at_hz : array_like
        Frequencies to read [Hz], 1-D, within the PSD's frequency range.

    Returns
    -------
    ndarray
        Shape ``(*psd_values.shape[:-1], len(at_hz))`` [U^2/Hz].
    """
    f = real_array(psd_frequency, "psd_frequency", "frequencies [Hz]")
    values = real_array(psd_values, "psd_values", "numbers [U^2/Hz]")
    at = np.atleast_1d(real_array(at_hz, "at_hz", "frequencies [Hz]"))
    if at.ndim != 1 or not np.all(np.isfinite(at)):
        raise InputError(f"at_hz: must be finite frequencies in a 1-D list, got {at_hz!r}")
    if f.ndim != 1 or values.shape[-1] != f.size:
        raise InputError("psd_frequency: must be 1-D with the length of psd_values' last axis")
    if not (np.all(np.isfinite(f)) and np.all(np.isfinite(values))):
        raise InputError("psd_frequency, psd_values: contain NaN or infinite values")
    if np.any(np.diff(f) <= 0):
        raise InputError("psd_frequency: must be strictly increasing")
    if np.any(at < f[0]) or np.any(at > f[-1]):
        raise InputError(
            f"at_hz: frequencies must lie within {f[0]:g}..{f[-1]:g} Hz, got {at.tolist()}"
        )
    flat = values.reshape(-1, f.size)
    out = np.empty((flat.shape[0], at.size))  # no rows (np.stack had failed on none)
    for index, row in enumerate(flat):
        out[index] = np.interp(at, f, row)
    return out.reshape(*values.shape[:-1], at.size)


def band_psd_table(
    signal_values: ArrayLike,
    fs: float,
    frequencies: Iterable[float] = range(1, 11),
    **psd_options: Any,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """PSD values at 1, 2, ..., 10 Hz, as in Wu 2020, Table 3.

    Welch PSD (:func:`psd`, options passed through) read at ``frequencies`` by linear
    interpolation (:func:`psd_at`). The PSD's bin spacing fs / nperseg must be at most the
    smallest spacing of ``frequencies`` and below the lowest of them: a coarser spectrum
    would be read between bins it does not resolve, or toward its DC bin, which the mean
    removal empties (300 samples of white noise at 1 kHz, 3.3 Hz bins, had read 7 times
    low at 1 Hz).

    Returns
    -------
    frequency : ndarray
        The requested frequencies [Hz].
    values : ndarray
        PSD [U^2/Hz] (for accelerations (m/s^2)^2/Hz), shape
        ``(*signal.shape[:-1], len(frequencies))``.
    """
    at = np.atleast_1d(real_array(frequencies, "frequencies", "frequencies [Hz]"))
    if at.ndim != 1 or not np.all(np.isfinite(at)) or np.any(at <= 0):
        raise InputError(
            f"frequencies = {show(frequencies)}: must be a 1-D list of positive frequencies [Hz]"
        )
    frequency, values = psd(signal_values, fs, **psd_options)
    spacing = frequency[1] - frequency[0]
    distinct = np.unique(at)
    finest = np.min(np.diff(distinct)) if distinct.size > 1 else math.inf
    if spacing > finest * (1 + 1e-9) or np.any(at < spacing):
        raise InputError(
            f"frequencies: the PSD's bins are {spacing:.3g} Hz apart (segments of "
            f"{1.0 / spacing:.3g} s), too coarse to read at {show(at.tolist())} Hz; give a "
            f"record (and nperseg) of at least {1.0 / min(finest, float(np.min(at))):.3g} s"
        )
    return at, psd_at(frequency, values, at)


# --------------------------------------------------------------------------- summary


def _plain(value: NDArray[np.float64]) -> float | list:
    """JSON-ready: a float for a 0-d result, nested lists for batched results."""
    return np.asarray(value, dtype=float).tolist()


def _plain_or_none(value: NDArray[np.float64]) -> float | list | None:
    """As :func:`_plain`, with None (JSON null) where the value is not finite."""
    value = np.asarray(value, dtype=float)
    return np.where(np.isfinite(value), value, None).tolist()


#: Share of the samples with a tyre lifting off (:func:`lift_off_fraction`) above which
#: :func:`ride_summary` (in any realisation) and ``compare`` (its mean over realisations)
#: warn. Rare 3-4 sigma load peaks lift a tyre for a few milliseconds (wu2020's rear tyres
#: on a class C road at 20 m/s: 0.15-0.2 % of the samples in the worst of 100 runs of 10 s,
#: 0.02 % on average, none in most runs), which the RMS figures hardly feel; a class E road
#: lifts them 20 %.
LIFT_OFF_WARNING = 0.01


#: Weightings whose a_w is not read on the comfort scale of ISO 2631-1 Annex C: Wf weights
#: for motion sickness (Annex D), whose dose is a different measure; We weights rotational
#: vibration, whose a_w [rad/s^2] enters the comfort scale only through the vibration total
#: value's multipliers [m/rad] (:func:`vibration_total_value`), not alone.
NOT_COMFORT_WEIGHTINGS = frozenset({"Wf", "We"})


#: A weighted RMS at most this fraction of the unweighted signal's RMS is rounding left by
#: the weighting of a vibration-free signal (a constant seat signal: 1e-11 at 1 kHz), whose
#: crest factor would be a ratio of rounding errors.
VIBRATION_FREE = 1e-9


def short_record_warning(channel: str, duration: float, weighting: str = "Wk") -> str | None:
    """Why the a_w of a ``duration`` [s] record of ``channel`` under ``weighting`` misses part
    of its band -- the record is shorter than one period of the weighting's lower band limit
    (2.5 s for Wk) -- or None when it is long enough. What :func:`ride_summary` and
    ``ridecast compare`` warn of."""
    lowest = _parameters(weighting).f1
    if duration >= 1.0 / lowest:
        return None
    return (
        f"{channel}: the record ({duration:g} s) is shorter than one period of {weighting}'s "
        f"lower band limit {lowest:g} Hz ({1.0 / lowest:g} s): its a_w (and the comfort "
        "reaction read from it) miss the lowest part of the band"
    )


def ride_summary(
    channels: Mapping[str, ArrayLike],
    fs: float,
    *,
    static_tire_loads: Mapping[str, float] | None = None,
    seat_channel: str | None = None,
    seat_weighting: str = "Wk",
) -> dict[str, Any]:
    """Summary of a simulated ride, ready for JSON.

    Parameters
    ----------
    channels : mapping of str to array_like
        Output channels (SI units), time on the last axis, all of one shape (those of one
        response: :meth:`ridecast.simulate.Response.as_dict`); leading axes (realisations)
        are kept in every result.
    fs : float
        Sampling frequency [Hz].
    static_tire_loads : mapping, optional
        Static tyre load [N] per corner, keyed by the channel name (``"front_left_tire_force"``)
        or the corner name (``"front_left"``). Enables the dynamic load coefficients.
    seat_channel : str, optional
        Channel with the vertical seat acceleration [m/s^2]. Default ``"seat_acc"`` when it
        is there (a car without a seat: the comfort is None); a name given must be a channel
        (else an InputError).
    seat_weighting : str
        Weighting for the seat channel (default Wk, ISO 2631-1 vertical comfort).

    Returns
    -------
    dict
        ``{"metrics": {channel: {"rms", "peak", "std"}},
        "comfort": {"weighting", "weighting_method" (:func:`resolve_method`),
        "seat_weighted_rms" [m/s^2], "seat_vdv" [m/s^1.75], "seat_mtvv" [m/s^2] (None for
        a record shorter than the 1 s running window), "seat_crest_factor" [-] (None for a
        vibration-free seat: a_w at most :data:`VIBRATION_FREE` of the seat signal's RMS),
        "reaction" (None for a weighting in :data:`NOT_COMFORT_WEIGHTINGS`)} or None without
        a seat channel,
        "suspension": {channel: {"travel_rms", "travel_max"}} [m] for ``*_travel``,
        "tire": {channel: {"dynamic_load_coefficient", "lift_off_fraction"}} [-] for
        ``*_tire_force`` with a static load}``. Values are floats, or nested lists for
        batched channels. The reaction (:func:`comfort_reaction`) is read from the vertical
        seat a_w alone: ISO 2631-1 Annex C applies it to the vibration total value over all
        axes (:func:`vibration_total_value`), of which this is a lower bound.

    Warns
    -----
    RidecastWarning
        When a tyre would lift off (:func:`lift_off_fraction` above :data:`LIFT_OFF_WARNING`
        in any realisation),
        and when the seat record is shorter than one period of the weighting's lower band
        limit f1 (2.5 s for Wk), over which a_w and the reaction miss the lowest part of
        the band (0.5 s of a class C road at 20 m/s: a_w 0.30 against 0.46 m/s^2 over 10 s),
        and when the weighted seat signal is too impulsive for a_w alone (crest factor above
        :data:`CREST_FACTOR_LIMIT` or VDV / (a_w T^(1/4)) above :data:`VDV_RATIO_LIMIT`,
        ISO 2631-1:1997 6.2.1 and 6.3.3): a bump, a pothole.
    """
    fs = _check_fs(fs)
    if not isinstance(channels, Mapping):  # a Response had raised AttributeError on .items
        raise InputError(
            f"channels: a {type(channels).__name__} is not a mapping of channel name to "
            "array; for a ridecast Response pass response.as_dict(), response.fs and "
            "static_tire_loads=response.attrs['static_tire_loads']"
        )
    data = {name: _as_signal(values, name) for name, values in channels.items()}
    for name, x in data.items():
        if not x.size:  # a leading axis of length 0 (no realisations) has nothing to sum up
            raise InputError(f"{name}: shape {x.shape} holds no record (a leading axis of 0)")
    shapes = {x.shape: name for name, x in data.items()}
    if len(shapes) > 1:  # channels of two runs: one fs cannot hold for both
        (first, one), (second, other) = list(shapes.items())[:2]
        raise InputError(
            f"channels: {one} has shape {first} but {other} {second}: the channels must be "
            "those of one response (one time step and duration, the same realisations)"
        )
    if seat_channel is None:  # the model's seat channel, if it has a seat
        seat_channel = "seat_acc"
    elif seat_channel not in data:  # named, so meant to be there
        raise InputError(
            f"seat_channel = {seat_channel!r}: not among the channels ({', '.join(data)})"
        )
    tire_channels = [name for name in data if name.endswith("_tire_force")]
    known = set(tire_channels) | {name[: -len("_tire_force")] for name in tire_channels}
    unknown = sorted(set(static_tire_loads or {}) - known)
    if unknown:
        raise InputError(
            f"static_tire_loads: {', '.join(map(repr, unknown))} match no *_tire_force channel "
            f"(channels: {', '.join(tire_channels) or 'none'})"
        )
    summary: dict[str, Any] = {
        "metrics": {
            name: {
                "rms": _plain(_rms(x)),
                "peak": _plain(_peak(x)),
                "std": _plain(np.std(x, axis=-1)),
            }
            for name, x in data.items()
        },
        "comfort": None,
        "suspension": {},
        "tire": {},
    }
    if seat_channel in data:
        weighted = weight_signal(data[seat_channel], fs, seat_weighting)
        a_w = _rms(weighted)  # weighted is finite: the seat channel was checked above
        reactions = None
        if seat_weighting not in NOT_COMFORT_WEIGHTINGS:
            reactions = np.vectorize(comfort_reaction, otypes=[object])(a_w).tolist()
        duration = weighted.shape[-1] / fs
        short = short_record_warning(seat_channel, duration, seat_weighting)
        if short is not None:
            warnings.warn(short, RidecastWarning, stacklevel=2)
        dose = _vdv(weighted, fs)
        mtvv_value = (
            np.max(running_rms(weighted, fs, 1.0), axis=-1)
            if weighted.shape[-1] >= round(fs)
            else None
        )
        vibrating = a_w > VIBRATION_FREE * _rms(data[seat_channel])
        crest = np.where(vibrating, _crest_factor(_peak(weighted), a_w), np.nan)
        ratio = np.divide(dose, a_w * duration**0.25, out=np.zeros(np.shape(a_w)), where=vibrating)
        _warn_if_basic_method_underestimates(seat_channel, crest, ratio)
        summary["comfort"] = {
            "weighting": seat_weighting,
            "weighting_method": resolve_method(seat_weighting, fs),
            "seat_weighted_rms": _plain(a_w),
            "seat_vdv": _plain(dose),
            "seat_mtvv": None if mtvv_value is None else _plain(mtvv_value),
            "seat_crest_factor": _plain_or_none(crest),
            "reaction": reactions,
        }
    lifting: dict[str, float] = {}
    for name, x in data.items():
        if name.endswith("_travel"):
            summary["suspension"][name] = {
                "travel_rms": summary["metrics"][name]["rms"],
                "travel_max": summary["metrics"][name]["peak"],
            }
        if name.endswith("_tire_force") and static_tire_loads:
            corner = name[: -len("_tire_force")]
            load = static_tire_loads.get(name, static_tire_loads.get(corner))
            if load is not None:
                try:
                    force, static = _tire_force_and_load(x, load)  # checked once for both
                except InputError as error:
                    raise InputError(f"static_tire_loads[{corner!r}]: {error}") from None
                coefficient = _rms(force) / static
                lift_off = _lift_off_fraction(force, static)
                summary["tire"][name] = {
                    "dynamic_load_coefficient": _plain(coefficient),
                    "lift_off_fraction": _plain(lift_off),
                }
                if np.max(lift_off) > LIFT_OFF_WARNING:
                    lifting[corner] = float(np.max(lift_off))
    if lifting:
        runs = int(np.prod(next(iter(data.values())).shape[:-1]))
        note = f"the largest of {runs} realisations" if runs > 1 else ""
        warnings.warn(lift_off_warning(lifting, note=note), RidecastWarning, stacklevel=2)
    return summary


#: ISO 2631-1:1997, 6.2.1: the basic method (a_w) is normally sufficient for weighted
#: signals of crest factor up to 9; 6.3.3: the additional methods matter where VDV / (a_w
#: T^(1/4)) exceeds 1.75 (it is the weighted signal's kurtosis to the power 1/4: 1.32 for
#: Gaussian vibration). The standard's other ratio, MTVV / a_w > 1.5, is not used: on a
#: stationary random road it grows with the record's length (wu2020's seat on a class C road
#: at 20 m/s: 1.24-1.57 over 10 s), so it would flag ordinary runs.
CREST_FACTOR_LIMIT = 9.0
VDV_RATIO_LIMIT = 1.75


def _warn_if_basic_method_underestimates(
    channel: str, crest: NDArray[np.float64], vdv_ratio: NDArray[np.float64]
) -> None:
    """Warn where a weighted record is too impulsive for a_w alone (ISO 2631-1, 6.2.1 and
    6.3.3): crest factor above :data:`CREST_FACTOR_LIMIT` or VDV / (a_w T^(1/4)) above
    :data:`VDV_RATIO_LIMIT` in any realisation (the largest of each is said)."""
    crest_max = float(np.nanmax(crest, initial=0.0))
    ratio_max = float(np.max(vdv_ratio, initial=0.0))
    if crest_max > CREST_FACTOR_LIMIT or ratio_max > VDV_RATIO_LIMIT:
        warnings.warn(
            f"{channel}: the weighted signal is impulsive (crest factor {crest_max:.3g}, "
            f"limit {CREST_FACTOR_LIMIT:g}; VDV / (a_w T^1/4) {ratio_max:.3g}, limit "
            f"{VDV_RATIO_LIMIT:g}): ISO 2631-1 6.2.1 and 6.3.3 say a_w (and the comfort "
            "reaction read from it) may underestimate such vibration; judge it by the VDV "
            "and MTVV as well",
            RidecastWarning,
            stacklevel=3,
        )


def lift_off_warning(fractions: Mapping[str, float], prefix: str = "", note: str = "") -> str:
    """The warning for tyres that would lift off: ``fractions`` maps each corner (or each
    control law, with ``prefix="under "``) to the fraction of the samples
    (:func:`lift_off_fraction`), ``note`` says which figure it is (e.g. the largest of the
    realisations)."""
    listed = ", ".join(f"{prefix}{name} {100.0 * share:.3g} %" for name, share in fractions.items())
    listed += f", {note}" if note else ""
    return (
        f"the tyres would lift off (total load below zero) in part of the samples ({listed}): "
        "the linear model holds a tyre to the road in tension there, so those results are not "
        "the car's; take a smoother road or a lower speed"
    )
