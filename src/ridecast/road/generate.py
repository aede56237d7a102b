"""Random ISO 8608 road profiles on two wheel tracks: harmonic superposition and shaping filter.

Two generators, one target spectrum G_d(n) (:func:`ridecast.road.spectrum.iso8608_psd`):

``method="harmonic"`` (default)
    Harmonic superposition with random phases (spectral representation, Shinozuka &
    Deodatis 1991, Appl. Mech. Rev. 44(4)):

        z(x) = sum_k A_k cos(2 pi n_k x + phi_k),   A_k = sqrt(2 P_k),

    with n_k = k / L_p, phases phi_k uniform on [0, 2 pi) and P_k the *exact* integral of
    G_d(n) over bin k clipped to the band (not G_d(n_k) dn), so the variance of a profile that
    spans a whole period is the integral of G_d over the band. The period L_p is
    :data:`MIN_BINS_BELOW_BAND` / band[0] (727 m for the default band), doubled until it
    holds the profile (:func:`synthesis_period`): the harmonics, their amplitudes and their
    phases depend on the seed, the spectrum and L_p only, not on the spacing dx, so **a seed
    is one road**, a function of distance, whatever dx and whatever the length up to L_p
    (a speed sweep, sampled at speed x dt, drives one road). The sum is evaluated at
    x_j = j dx by a chirp z-transform (Rabiner, Schafer & Rader 1969; ``scipy.signal.CZT``),
    O((K + N) log(K + N)) for K harmonics and N samples, to about 1e-10 of the profile's
    peak on roads of 1 km, 1e-9 on 10 km and 4e-7 on 100 km (3e-8 m, far below any
    profilometer's resolution). A seed is one road
    for profiles within one period; two runs whose roads straddle L_p (at 20 m/s, 30 s
    against 25 m/s, 30 s: 603 and 753 m) have periods of 727 and 1455 m and other roads:
    drive one road file for such a sweep.

``method="filter"``
    First-order shaping filter (filtered white noise), exact in discrete time (the sampled
    Ornstein-Uhlenbeck process, an AR(1) recursion), for w = 2:

        dz/dx = -2 pi n_c z + 2 pi n_0 sqrt(G_d(n_0)) xi(x)

    xi is white noise of two-sided spectral density 1/2 (E[xi(x) xi(x')] = delta(x - x')/2),
    giving the one-sided PSD G(n) = G_d(n_0) n_0^2 / (n^2 + n_c^2), equal to ISO 8608 for
    n >> n_c = band[0]. **Factor-2 trap:** the textbook form with unit-intensity white noise
    (discretised as ``randn / sqrt(dx)``) gives twice this PSD, because the one-sided PSD of
    unit white noise is 2, not 1. Here the exact recursion is

        z[i+1] = a z[i] + sqrt(var (1 - a^2)) e[i],  a = exp(-2 pi n_c dx),
        var = pi G_d(n_0) n_0^2 / (2 n_c)  (the integral of G(n) over n > 0),

    started from the stationary distribution. The filter profile is not band-limited and
    supports w = 2 only. Below n_c its PSD flattens; above, it falls as n^-2, and the
    sampled process adds its aliases near the Nyquist frequency 1 / (2 dx): (pi n dx /
    sin(pi n dx))^2 times the continuous PSD, +7 % at 2.83 cycles/m for dx = 5 cm, x 2.47 at
    the Nyquist frequency (:func:`filter_aliasing`; a road lifted more than 10 % at the band's
    upper limit warns, :data:`FILTER_ALIASING`). Its variance, pi G_d(n0) n0^2 / (2 n_c), is
    1.58 times the harmonic road's over the default band (class C: 3.66e-4 against 2.32e-4 m^2): its
    response spectra match the frequency domain's (:mod:`ridecast.frequency`, band-limited)
    inside the band, its RMS values do not.
    :class:`ShapingFilterRoad` streams it in chunks of any size.

Two tracks: the right track mixes the *amplitudes* of the left track's harmonics and of an
independent set (Dodds & Robson 1973: mix amplitudes, not phases):

    R_k = A_k (gamma_k e^{i phi_k} + sqrt(1 - gamma_k^2) e^{i psi_k})

so that G_rr = G_ll = G_d and the cross-spectrum is gamma G_d, gamma from
:func:`~ridecast.road.spectrum.isotropic_coherence`. ``correlation="full"`` gives right = left
(gamma = 1), ``"independent"`` gamma = 0.

Lateral tracks (the 14-DOF model's lateral input, Wu 2020 Section 3: "A-grade" lateral
roughness) are generated the same way with their own class and independent phases, drawn
from a generator seeded by the vertical one's state (so a road with lateral tracks has the
vertical tracks of the same seed's road without them); vertical and lateral tracks are
mutually independent.

Default spatial band 0.011-2.83 cycles/m (wavelengths 91 m to 0.35 m): the eight octave bands
of ISO 8608:2016 (centre frequencies 1/64 ... 2 cycles/m, band edges centre / sqrt(2) and
centre * sqrt(2)) over which the standard classifies roads. Longer wavelengths are road
gradient and, at road speeds (0.011 cycles/m is 0.2 Hz at 20 m/s), lie below the body modes
(about 1 Hz); shorter ones are filtered by the tyre's contact patch (about 0.2 m long) and,
at 20 m/s, lie above 57 Hz, past wheel hop (10-15 Hz). A band's lower limit (the filter's
corner) is at least :data:`MIN_LOWER_FREQUENCY`, 1e-3 cycles/m (1 km wavelengths).
"""

from __future__ import annotations

import functools
import math
import numbers
import os
import warnings
from collections.abc import Callable
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from scipy import fft

from ridecast.errors import InputError, RidecastWarning, user_stacklevel
from ridecast.names import DEFAULT_SEED
from ridecast.road.profile import RoadProfile
from ridecast.road.spectrum import (
    REFERENCE_SPATIAL_FREQUENCY,
    as_float,
    iso8608_band_power,
    isotropic_coherence,
    resolve_gd0,
)

#: Default spatial band of the generated profiles. [cycles/m] See the module docstring.
DEFAULT_BAND: tuple[float, float] = (0.011, 2.83)

#: Default track width: the paper's car, l_1 + l_2 = 0.8 + 0.8 m (Wu 2020, Section 3). [m]
DEFAULT_TRACK_WIDTH = 1.6

#: Largest degree of roughness G_d(n0) [m^3] and waviness w [-] the generators take: beyond
#: them a value is a slip (w = 50 gave a road of 2e23 mm RMS, G_d = 1e10 m^3 one of 130 km).
MAX_GD0 = 1.0
MAX_WAVINESS = 6.0

#: Lowest spatial frequency the generators take as the band's lower limit (the harmonic
#: band, the filter's corner). [cycles/m] Wavelengths beyond 1 km are the road's vertical
#: alignment, not its roughness, and the variance grows as 1 / n_low: the filter's class C
#: road is 19 mm RMS at the default 0.011 cycles/m, 63 mm at this limit and 63 m at 1e-9.
MIN_LOWER_FREQUENCY = 1e-3

#: Largest track width B the generators take (road vehicles: 1-3 m): the filter's isotropic
#: tracks are padded by 100 B / dx samples, which at B = 1e5 m (a slip) asked for gigabytes.
MAX_TRACK_WIDTH = 10.0

#: Most samples of a generated profile (a track of 1.6 GB). [-]
MAX_PROFILE_SAMPLES = 2e8

#: The harmonic generator's frequency step is at most band[0] / this.
MIN_BINS_BELOW_BAND = 8

#: Most harmonics the harmonic generator sums (2^24: 256 MB per track of complex
#: coefficients for a batch of one). [-]
MAX_HARMONICS = 2**24

#: Realisations per batch of the harmonic synthesis (one chirp z-transform per track), at
#: most this many harmonics plus samples per batch (long syntheses go fewer at a time), and
#: samples per transform (a long profile is evaluated a piece at a time, each piece's phases
#: shifted to its start: memory, and the transform's accuracy, which falls with its length).
SYNTHESIS_BATCH = 32
SYNTHESIS_POINTS = 2**21
SYNTHESIS_PIECE = 2**16

CORRELATIONS = ("isotropic", "full", "independent")
METHODS = ("harmonic", "filter")

Correlation = Literal["isotropic", "full", "independent"]
Method = Literal["harmonic", "filter"]


def _level_generators(rng: np.random.Generator, n_levels: int) -> list[np.random.Generator]:
    """One realisation's generators, one per level: the vertical tracks draw from ``rng``;
    each further (lateral) level from a generator seeded by ``rng``'s current state, which
    it does not advance. So adding lateral tracks leaves every vertical track as it is
    without them, the same state gives the same lateral tracks (for any Generator: made from
    a seed, jumped, or part-used), and each realisation's lateral stream is another."""
    if n_levels == 1:
        return [rng]
    words = _state_words(rng.bit_generator.state)
    return [rng] + [
        np.random.Generator(type(rng.bit_generator)(np.random.SeedSequence([*words, level])))
        for level in range(1, n_levels)
    ]


def _state_words(state: Any) -> list[int]:
    """The non-negative integers of a bit generator's state dict, in order (the entropy of a
    SeedSequence)."""
    if isinstance(state, dict):
        return [word for key in sorted(state) for word in _state_words(state[key])]
    if isinstance(state, np.ndarray):
        return [int(word) for word in state.ravel().astype(np.uint64)]
    if isinstance(state, bool | str) or not isinstance(state, int | np.integer):
        return []
    return [int(state) % 2**128]


def random_generator(seed: int | np.random.Generator | None) -> np.random.Generator:
    """The random generator of ``seed`` (a road's, a virtual rig's noise): None is
    :data:`ridecast.names.DEFAULT_SEED`, so nothing is drawn from fresh entropy unless a
    Generator so made is passed; a bool, a non-integer or a negative seed is an error."""
    if isinstance(seed, np.random.Generator):
        return seed
    if seed is None:
        seed = DEFAULT_SEED
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int | np.integer)):
        raise InputError(f"seed = {seed!r}: must be an integer, a numpy Generator or None")
    if seed is not None and seed < 0:
        raise InputError(f"seed = {seed!r}: must be non-negative")
    return np.random.default_rng(seed)


def _positive_integer(value: Any, name: str) -> int:
    """``value`` as an int if it is a whole number >= 1 (an integral float such as 3.0
    too), else an InputError naming ``name`` (not True, text, NaN or 2.5)."""
    if (
        isinstance(value, bool)
        or not isinstance(value, numbers.Integral | float)
        or not math.isfinite(value)
        or int(value) != value
        or value < 1
    ):
        raise InputError(f"{name} = {value!r}: must be a positive integer")
    return int(value)


def check_level(
    road_class: str | None,
    gd0: float | None,
    name: str = "gd0",
    class_name: str = "road class",
) -> float:
    """G_d(n_0) [m^3] of a generated level (:func:`~ridecast.road.spectrum.resolve_gd0`),
    at most :data:`MAX_GD0`: the one check of the vertical and the lateral level of every
    generator; ``name`` and ``class_name`` name the value and the class in the messages."""
    level = resolve_gd0(road_class, gd0, name, class_name)
    if level > MAX_GD0:
        raise InputError(
            f"{name} = {level!r} m^3: above {MAX_GD0:g}, beyond ISO 8608's roughest class H "
            "(0.26 m^3, at most 0.52); check the units"
        )
    return level


def check_lower_frequency(lower: float, name: str = "band[0]") -> float:
    """A generator's lowest spatial frequency (harmonic band, filter corner), at least
    :data:`MIN_LOWER_FREQUENCY`. [cycles/m]"""
    if lower < MIN_LOWER_FREQUENCY:
        raise InputError(
            f"{name} = {lower!r} cycles/m: below {MIN_LOWER_FREQUENCY:g} (wavelengths beyond "
            f"{1.0 / MIN_LOWER_FREQUENCY:g} m are the road's grade, not its roughness, and the "
            "variance grows as 1 / n_low); ISO 8608's octave bands start at 0.011"
        )
    return lower


def _check_corner(corner: Any) -> float:
    """A shaping filter's corner frequency n_c [cycles/m]: a finite number of at least
    :data:`MIN_LOWER_FREQUENCY`, named ``corner`` in the message."""
    value = as_float("corner", corner, "cycles/m")
    if not (math.isfinite(value) and value > 0.0):
        raise InputError(f"corner = {corner!r}: must be a finite number > 0 [cycles/m]")
    return check_lower_frequency(value, "corner")


def round_down(value: float, digits: int = 3) -> float:
    """``value`` > 0 rounded down to ``digits`` significant digits (a bound stays a bound;
    a value already of that many digits, 0.5 / 100 = 0.005, stays, within 1e-12)."""
    exponent = math.floor(math.log10(value)) - digits + 1
    mantissa = math.floor(value / 10.0**exponent * (1.0 + 1e-12))
    return float(f"{mantissa}e{exponent}")  # the nearest float to the decimal, not n * 10^e


def check_band(
    band: tuple[float, float], unbounded: bool = False, name: str = "band"
) -> tuple[float, float]:
    """(lower, upper) of a spatial band [cycles/m]: finite with 0 < lower < upper, or with
    ``unbounded`` (a PSD evaluated without band limits) 0 <= lower < upper <= inf; ``name``
    names it in the message."""
    try:
        lower, upper = (float(value) for value in band)
    except (TypeError, ValueError):
        raise InputError(
            f"{name} = {band!r}: must be two numbers (lower, upper) [cycles/m]"
        ) from None
    if unbounded:
        if not (0.0 <= lower < upper):  # NaN fails too
            raise InputError(f"{name} = {band!r}: must satisfy 0 <= lower < upper [cycles/m]")
    elif not (math.isfinite(lower) and math.isfinite(upper) and 0.0 < lower < upper):
        raise InputError(f"{name} = {band!r}: must be finite with 0 < lower < upper [cycles/m]")
    return lower, upper


def _check_grid(length: float, dx: float) -> int:
    length = as_float("length", length, "m")
    dx = as_float("dx", dx, "m")
    if not math.isfinite(dx) or dx <= 0.0:
        raise InputError(f"dx = {dx!r}: must be a positive sample spacing [m]")
    if not math.isfinite(length) or length <= 0.0:
        raise InputError(f"length = {length!r}: must be positive [m]")
    steps = length / dx
    n_steps = round(steps)
    if abs(steps - n_steps) > 1e-6 * max(1.0, steps):
        raise InputError(f"length = {length!r}: must be a whole multiple of dx = {dx!r} [m]")
    if n_steps < 1:
        raise InputError(f"length = {length!r}: must be at least dx = {dx!r} [m]")
    if n_steps > MAX_PROFILE_SAMPLES:
        raise InputError(
            f"length / dx = {n_steps}: more than {MAX_PROFILE_SAMPLES / 1e6:g} million "
            f"samples; use a larger dx (dx = {dx:g} m)"
        )
    return n_steps + 1


def generated_band(
    band: tuple[float, float], dx: float, method: str = "harmonic"
) -> tuple[float, float]:
    """The band [cycles/m] a generated road holds: the harmonic generator's ``band`` clipped
    at the Nyquist frequency 1 / (2 dx) of its spacing ``dx`` [m] (it has no harmonics
    there); the filter's ``band`` as given (its lower limit is a corner; it is not
    band-limited)."""
    lower, upper = band
    if method == "harmonic" and upper > 0.5 / dx:
        return lower, 0.5 / dx
    return lower, upper


def left_right_coherence(
    correlation: str,
    spatial_frequency: NDArray[np.float64],
    track_width: float,
    waviness: float = 2.0,
) -> NDArray[np.float64]:
    """Amplitude coherence gamma(n) of the left and right tracks for ``correlation`` (one of
    :data:`CORRELATIONS`): 1 (``"full"``), 0 (``"independent"``) or the isotropic surface's
    (:func:`ridecast.road.isotropic_coherence`). [-]"""
    if correlation not in CORRELATIONS:
        raise InputError(f"correlation = {correlation!r}: must be one of {', '.join(CORRELATIONS)}")
    if correlation == "full":
        return np.ones_like(spatial_frequency)
    if correlation == "independent":
        return np.zeros_like(spatial_frequency)
    return isotropic_coherence(spatial_frequency, track_width, waviness=waviness)


def synthesis_period(length: float, lower: float) -> float:
    """The harmonic generator's period L_p [m] for a profile ``length`` [m] long and a band
    from ``lower`` [cycles/m]: :data:`MIN_BINS_BELOW_BAND` / lower (so that the harmonics'
    spacing 1 / L_p puts that many bins below the band), doubled until it holds the profile.
    It does not depend on the spacing: one seed is one road at any dx."""
    period = MIN_BINS_BELOW_BAND / lower
    while period * (1.0 + 1e-9) < length:
        period *= 2.0
    return period


def harmonic_grid(
    n_points: int, dx: float, band: tuple[float, float], gd0: float, waviness: float
) -> tuple[float, NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]]:
    """Harmonics of the generator for a profile of ``n_points`` samples every ``dx`` [m].

    Returns
    -------
    period
        L_p, the synthesis period (:func:`synthesis_period` of the profile's length
        ``(n_points - 1) * dx``). [m]
    bins
        Indices k of the harmonics, n_k = k / L_p: every bin that holds power of the band,
        whatever ``dx`` (the random phases are drawn for each, so that one seed is one road).
    spatial_frequency
        n_k. [cycles/m]
    amplitude
        A_k = sqrt(2 P_k), P_k the integral of G_d over bin k within the band; 0 at and above
        the Nyquist frequency 1 / (2 dx), which the samples cannot hold. [m]
    """
    lower, upper = band
    length = (n_points - 1) * dx
    period = synthesis_period(length, lower)
    step = 1.0 / period
    count = math.floor(upper * period + 0.5)  # the last bin whose lower edge is in the band
    if count > MAX_HARMONICS:
        raise InputError(
            f"band = {band!r} cycles/m over {length / 1e3:.3g} km: a synthesis period of "
            f"{period / 1e3:.3g} km ({MIN_BINS_BELOW_BAND} / n_low = "
            f"{MIN_BINS_BELOW_BAND / lower / 1e3:.3g} km, doubled to hold the profile) has "
            f"{count:.3g} harmonics, more than {MAX_HARMONICS:.3g}; raise the band's lower "
            "limit (ISO 8608's octave bands start at 0.011 cycles/m) or generate a shorter road"
        )
    k = np.arange(1, count + 1)
    centre = k * step
    power = iso8608_band_power(
        np.clip(centre - step / 2.0, lower, upper),
        np.clip(centre + step / 2.0, lower, upper),
        gd0,
        waviness,
        REFERENCE_SPATIAL_FREQUENCY,
    )
    keep = power > 0.0
    amplitude = np.sqrt(2.0 * power[keep])
    amplitude[centre[keep] >= 0.5 / dx] = 0.0
    if not np.any(amplitude):
        raise InputError(
            f"band = {band!r} cycles/m: lies above the Nyquist frequency 1/(2 dx) = "
            f"{0.5 / dx:g} cycles/m of dx = {dx!r} m; use a smaller dx"
        )
    return period, k[keep], centre[keep], amplitude


def _synthesise(
    coefficients: NDArray[np.complex128],
    bins: NDArray[np.int64],
    period: float,
    dx: float,
    n_points: int,
) -> NDArray[np.float64]:
    """sum_k Re(c_k exp(2 pi i k j dx / period)) for j < n_points, along the last axis.

    The bins are consecutive (k_0 .. k_0 + K - 1): the sum over them at x_j = (j0 + i) dx is
    exp(2 pi i k_0 x_j / period) times a chirp z-transform on the unit circle of the
    coefficients, each phase-shifted to the piece's start x_j0.
    """
    first = int(bins[0])
    out = np.empty((*coefficients.shape[:-1], n_points))
    offsets = np.arange(bins.size)
    piece = _piece(bins.size)
    for j0 in range(0, n_points, piece):
        size = min(piece, n_points - j0)
        start = j0 * dx / period  # the piece's start, in periods
        shifted = coefficients * np.exp(2j * np.pi * ((offsets * start) % 1.0))
        transform = _unit_circle_transform(bins.size, size, dx / period)
        carrier = np.exp(2j * np.pi * ((first * (start + np.arange(size) * dx / period)) % 1.0))
        with fft.set_workers(_cpus()):  # the transform's FFTs, on all the CPUs
            out[..., j0 : j0 + size] = (transform(shifted, axis=-1) * carrier).real
    return out


def _piece(n_harmonics: int) -> int:
    """Samples per chirp z-transform: :data:`SYNTHESIS_PIECE`, or the power of two of at
    least twice the harmonics (each transform costs O(K + N); shorter pieces of a long road
    would make its cost grow as its length squared)."""
    return max(SYNTHESIS_PIECE, 1 << (2 * n_harmonics - 1).bit_length())


@functools.lru_cache(maxsize=4)
def _unit_circle_transform(n_in: int, n_out: int, step: float) -> Any:
    """The chirp z-transform X_j = sum_m x_m exp(2 pi i m j step), j < n_out (its chirps
    and their FFT made once for all the tracks and batches of a synthesis)."""
    from scipy.signal import CZT

    return CZT(n_in, n_out, w=np.exp(2j * np.pi * step), a=1.0)


def _cpus() -> int:
    """CPUs this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        return os.cpu_count() or 1


@functools.lru_cache(maxsize=8)
def _harmonic_setup(
    n_points: int,
    dx: float,
    band: tuple[float, float],
    gd0: float,
    waviness: float,
    correlation: str,
    track_width: float,
) -> tuple[float, NDArray[np.int64], NDArray[np.float64], NDArray[np.float64], NDArray]:
    """Grid, amplitudes, coherence gamma and mixing sqrt(1 - gamma^2) of the harmonic
    generator: the same for every realisation, so computed once (read-only arrays)."""
    period, bins, frequency, amplitude = harmonic_grid(n_points, dx, band, gd0, waviness)
    gamma = left_right_coherence(correlation, frequency, track_width, waviness)
    mix = np.sqrt(np.clip(1.0 - gamma**2, 0.0, 1.0))
    for array in (bins, amplitude, gamma, mix):
        array.flags.writeable = False
    return period, bins, amplitude, gamma, mix


def _harmonic_coefficients(
    rng: np.random.Generator, setup: tuple, correlation: str
) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
    """Complex amplitudes A_k e^{i phi_k} of one realisation's left and right track (random
    phases; the right track mixes the left's phases with its own by the coherence)."""
    _, bins, amplitude, gamma, mix = setup
    first = np.exp(1j * rng.uniform(0.0, 2.0 * np.pi, bins.size))
    if correlation == "full":
        second = first
    else:
        other = np.exp(1j * rng.uniform(0.0, 2.0 * np.pi, bins.size))
        second = gamma * first + mix * other
    return amplitude * first, amplitude * second


def _check_filter_waviness(waviness: float) -> None:
    if not math.isclose(waviness, 2.0, rel_tol=0.0, abs_tol=1e-12):
        raise InputError(
            f"waviness = {waviness!r}: method='filter' (first-order shaping filter) "
            "supports w = 2 only; use method='harmonic'"
        )


#: Largest excess of the sampled shaping filter's PSD over ISO 8608 by aliasing, at the
#: band's upper limit, that passes without a warning (:func:`filter_aliasing`): +10 %, a
#: fraction of one class's factor of 4 in G_d(n_0) (the default dx = 5 cm gives +7 %).
FILTER_ALIASING = 0.10


def filter_aliasing(frequency: float, dx: float, corner: float = DEFAULT_BAND[0]) -> float:
    """The sampled shaping filter's PSD over ISO 8608's (w = 2) at spatial frequency n =
    ``frequency`` [cycles/m] below the Nyquist frequency 1 / (2 dx), for the filter's
    ``corner`` n_c [cycles/m]; inf at or above the Nyquist frequency.

    Exact for the AR(1) samples (module docstring), a = exp(-2 pi n_c dx):

        pi dx (1 - a^2) n^2 / (n_c (1 - 2 a cos(2 pi n dx) + a^2)),

    which tends to (pi n dx / sin(pi n dx))^2 for n >> n_c (the n^-2 spectrum's aliases
    folded into the samples) and to n^2 / (n^2 + n_c^2) as dx -> 0 (the corner's roll-off).
    """
    if np.pi * frequency * dx >= 0.5 * np.pi:
        return math.inf
    # 1 - 2 a cos(2 x) + a^2 = (1 - a)^2 + 4 a sin^2(x), with expm1: no cancellation at small dx
    a = math.exp(-2.0 * np.pi * corner * dx)
    one_minus_a = -math.expm1(-2.0 * np.pi * corner * dx)
    folded = one_minus_a**2 + 4.0 * a * math.sin(np.pi * frequency * dx) ** 2
    return np.pi * dx * one_minus_a * (1.0 + a) * frequency**2 / (corner * folded)


def _warn_filter_aliasing(upper: float, dx: float, corner: float) -> None:
    """Warn when aliasing lifts the filter road's PSD more than :data:`FILTER_ALIASING` over
    ISO 8608 at ``upper`` [cycles/m] (the band's upper limit), naming the dx that keeps it
    within."""
    excess = filter_aliasing(upper, dx, corner) - 1.0
    if excess <= FILTER_ALIASING:
        return
    from scipy.optimize import brentq  # lazy: only on this warning's path

    # The spacing at which the excess is FILTER_ALIASING (0.0598 m at 2.83 cycles/m); the
    # excess grows with dx, from below 0 (the corner's roll-off) to inf at the Nyquist limit.
    nyquist_dx = 0.5 / upper
    largest = brentq(
        lambda h: filter_aliasing(upper, h, corner) - 1.0 - FILTER_ALIASING,
        1e-9 * nyquist_dx,
        nyquist_dx * (1.0 - 1e-12),
    )
    where = (
        f"{100.0 * excess:.0f} % above ISO 8608 at {upper:g} cycles/m"
        if math.isfinite(excess)
        else f"{upper:g} cycles/m lies above its Nyquist frequency {0.5 / dx:g} cycles/m"
    )
    warnings.warn(
        f"method='filter' at dx = {dx:g} m: the sampled shaping filter is not band-limited "
        f"and its spectrum folds into the samples (about (pi n dx / sin(pi n dx))^2 times "
        f"ISO 8608): {where}, and a fit reads a lower waviness; dx <= "
        f"{round_down(largest):g} m keeps it within {100.0 * FILTER_ALIASING:.0f} % up to "
        f"{upper:g} cycles/m",
        RidecastWarning,
        stacklevel=user_stacklevel(),
    )


def _filter_pair(
    rng: np.random.Generator,
    n_realizations: int,
    n_points: int,
    dx: float,
    band: tuple[float, float],
    gd0: float,
    waviness: float,
    correlation: str,
    track_width: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    corner = band[0]
    # Isotropic mixing is a (non-causal) linear filter applied in the frequency domain; pad
    # so that its circular wrap-around and the ends' discontinuity are cut away.
    margin = math.ceil(100.0 * track_width / dx) if correlation == "isotropic" else 0
    total = n_points + 2 * margin
    if margin:
        total = fft.next_fast_len(total, real=True)
    left = np.empty((n_realizations, n_points))
    right = np.empty_like(left)
    for r in range(n_realizations):
        first = shaping_filter_track(rng, total, dx, gd0, corner)
        if correlation == "full":
            second = first
        else:
            second = shaping_filter_track(rng, total, dx, gd0, corner)
        if correlation == "isotropic":
            frequency = fft.rfftfreq(total, dx)
            gamma = isotropic_coherence(frequency, track_width)
            mix = np.sqrt(np.clip(1.0 - gamma**2, 0.0, 1.0))
            second = fft.irfft(gamma * fft.rfft(first) + mix * fft.rfft(second), n=total)
        left[r] = first[margin : margin + n_points]
        right[r] = second[margin : margin + n_points]
    return left, right


def shaping_filter_track(
    rng: np.random.Generator,
    n_points: int,
    dx: float,
    gd0: float,
    corner: float = DEFAULT_BAND[0],
    initial: float | None = None,
) -> NDArray[np.float64]:
    """One track of the first-order shaping-filter road (see the module docstring).

    Parameters
    ----------
    rng
        Random generator.
    n_points
        Number of samples.
    dx
        Sample spacing. [m]
    gd0
        G_d(n_0), w = 2. [m^3]
    corner
        n_c, the filter's corner spatial frequency, at least :data:`MIN_LOWER_FREQUENCY`
        (the variance is pi G_d(n_0) n_0^2 / (2 n_c)). [cycles/m]
    initial
        Height before the first sample (the first sample follows it by one step); None
        draws the first sample from the stationary distribution. [m]

    Returns
    -------
    numpy.ndarray
        Heights z, shape (n_points,), one-sided PSD G_d(n_0) n_0^2 / (n^2 + n_c^2). [m]
    """
    gd0 = check_level(None, gd0)
    corner = _check_corner(corner)
    dx = as_float("dx", dx, "m")
    n0 = REFERENCE_SPATIAL_FREQUENCY
    variance = np.pi * gd0 * n0**2 / (2.0 * corner)
    a = math.exp(-2.0 * np.pi * corner * dx)
    innovation = math.sqrt(variance * (1.0 - a * a))
    from scipy import signal  # lazy: scipy.signal takes ~1 s to import

    noise = rng.standard_normal(n_points)
    out = np.empty(n_points)
    if initial is None:
        out[0] = math.sqrt(variance) * noise[0]
        start, previous = 1, out[0]
    else:
        start, previous = 0, float(initial)
    if n_points > start:
        out[start:], _ = signal.lfilter([innovation], [1.0, -a], noise[start:], zi=[a * previous])
    return out


class ShapingFilterRoad:
    """Stream an ISO 8608 (w = 2) road on two tracks chunk by chunk (shaping filter).

    Each call of :meth:`next` continues the profile where the previous call stopped, so a
    run of any length needs memory only for one chunk; a stream cut into chunks equals one
    long :func:`shaping_filter_track` draw in distribution (not sample by sample).

    Parameters
    ----------
    road_class, gd0
        ISO 8608 class (geometric mean) or G_d(n_0) [m^3].
    dx
        Sample spacing. [m]
    correlation
        "full" (right = left) or "independent". Isotropic coherence needs a non-causal
        filter and is not streamed: use :func:`iso8608_profile`.
    corner
        n_c, at least :data:`MIN_LOWER_FREQUENCY`. [cycles/m]
    seed
        Integer seed or numpy Generator (None: :data:`ridecast.names.DEFAULT_SEED`).
    """

    def __init__(
        self,
        road_class: str | None = None,
        *,
        dx: float,
        gd0: float | None = None,
        correlation: Literal["full", "independent"] = "independent",
        corner: float = DEFAULT_BAND[0],
        seed: int | np.random.Generator | None = None,
    ) -> None:
        if correlation not in ("full", "independent"):
            raise InputError(
                f"correlation = {correlation!r}: a stream supports 'full' or 'independent'"
            )
        self.gd0 = check_level(road_class, gd0)
        dx = as_float("dx", dx, "m")
        _check_grid(dx, dx)
        self.dx = float(dx)
        self.corner = _check_corner(corner)
        _warn_filter_aliasing(DEFAULT_BAND[1], self.dx, self.corner)
        self.correlation = correlation
        self._rng = random_generator(seed)
        self._last: list[float | None] = [None, None]
        self.distance = 0.0

    def next(self, count: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The next ``count`` samples of the left and right tracks. [m]"""
        count = _positive_integer(count, "count")
        tracks = []
        for side in range(1 if self.correlation == "full" else 2):
            z = shaping_filter_track(
                self._rng, count, self.dx, self.gd0, self.corner, self._last[side]
            )
            self._last[side] = float(z[-1])
            tracks.append(z)
        if self.correlation == "full":
            tracks.append(tracks[0].copy())
        self.distance += count * self.dx
        return tracks[0], tracks[1]


def iso8608_profiles(
    road_class: str | None = None,
    length: float = 1000.0,
    dx: float = 0.05,
    *,
    realizations: int = 1,
    track_width: float = DEFAULT_TRACK_WIDTH,
    correlation: Correlation = "isotropic",
    seed: int | np.random.Generator | None = None,
    band: tuple[float, float] = DEFAULT_BAND,
    lateral_class: str | None = None,
    lateral_gd0: float | None = None,
    gd0: float | None = None,
    waviness: float = 2.0,
    method: Method = "harmonic",
    progress: Callable[[float], Any] | None = None,
) -> RoadProfile:
    """A batch of random ISO 8608 roads: arrays of shape (realizations, n_points).

    Same parameters as :func:`iso8608_profile`, plus ``realizations`` and ``progress``
    (called with the fraction of the realisations done, 0..1]). Realisation r draws its
    random numbers after realisation r - 1 from the same generator, so realisation 0 of a
    batch equals :func:`iso8608_profile` with the same seed.
    """
    realizations = _positive_integer(realizations, "realizations")
    level = check_level(road_class, gd0)
    waviness = as_float("waviness", waviness)
    if not math.isfinite(waviness) or not 0.0 < waviness <= MAX_WAVINESS:
        raise InputError(
            f"waviness = {waviness!r}: must be in (0, {MAX_WAVINESS:g}] (ISO 8608: 2; measured "
            "roads 1.5-3.5)"
        )
    band = check_band(band)
    check_lower_frequency(band[0], "band[0]" if method != "filter" else "band[0] (the corner)")
    n_points = _check_grid(length, dx)
    dx = float(dx)
    if correlation not in CORRELATIONS:
        raise InputError(f"correlation = {correlation!r}: must be one of {', '.join(CORRELATIONS)}")
    if method not in METHODS:
        raise InputError(f"method = {method!r}: must be one of {', '.join(METHODS)}")
    track_width = as_float("track_width", track_width, "m")
    if not (math.isfinite(track_width) and 0.0 < track_width <= MAX_TRACK_WIDTH):
        raise InputError(
            f"track_width = {track_width!r}: must be in (0, {MAX_TRACK_WIDTH:g}] m (road "
            "vehicles: 1-3 m); check the units"
        )
    lateral_level = None
    if lateral_class is not None or lateral_gd0 is not None:
        lateral_level = check_level(lateral_class, lateral_gd0, "lateral_gd0", "lateral_class")
    rng = random_generator(seed)
    levels = [(level, waviness)]
    if lateral_level is not None:
        # Lateral roughness: ISO 8608 shape with w = 2 (Wu 2020, Section 3).
        levels.append((lateral_level, 2.0))
    if method == "harmonic":
        setups = [  # also checks the band against the sampling (before any allocation)
            _harmonic_setup(n_points, dx, band, height, w, correlation, track_width)
            for height, w in levels
        ]
        held = generated_band(band, dx, method)
        if held != band:
            warnings.warn(
                f"band = {band!r} cycles/m: clipped at the Nyquist frequency 1/(2 dx) = "
                f"{held[1]:g} cycles/m of dx = {dx:g} m, the road holds {held[0]:g}-"
                f"{held[1]:g} cycles/m (wavelengths down to {2.0 * dx:g} m); dx <= "
                f"{round_down(0.5 / band[1]):g} m keeps the whole band",
                RidecastWarning,
                stacklevel=2,
            )
    else:
        _check_filter_waviness(waviness)
        _warn_filter_aliasing(band[1], dx, band[0])
    # tracks[2 j], tracks[2 j + 1]: left and right of level j (vertical, then lateral).
    tracks = np.empty((2 * len(levels), realizations, n_points))
    if method == "harmonic":
        # Batches of realisations per transform, fewer for long syntheses (memory).
        size = setups[0][1].size + min(n_points, _piece(setups[0][1].size))
        batch = max(1, min(SYNTHESIS_BATCH, SYNTHESIS_POINTS // size))
        for r0 in range(0, realizations, batch):
            r1 = min(realizations, r0 + batch)
            coefficients = [
                np.empty((r1 - r0, setup[1].size), dtype=complex)
                for setup in setups
                for _ in (0, 1)
            ]
            for r in range(r1 - r0):  # random numbers in realisation order
                generators = _level_generators(rng, len(levels))
                for j, setup in enumerate(setups):
                    left, right = _harmonic_coefficients(generators[j], setup, correlation)
                    coefficients[2 * j][r], coefficients[2 * j + 1][r] = left, right
            for t, values in enumerate(coefficients):
                period, bins = setups[t // 2][:2]
                tracks[t, r0:r1] = _synthesise(values, bins, period, dx, n_points)
            if progress is not None:
                progress(r1 / realizations)
    else:
        for r in range(realizations):
            generators = _level_generators(rng, len(levels))
            for j, (height, w) in enumerate(levels):
                pair = _filter_pair(
                    generators[j], 1, n_points, dx, band, height, w, correlation, track_width
                )
                tracks[2 * j, r], tracks[2 * j + 1, r] = pair[0][0], pair[1][0]
            if progress is not None:
                progress((r + 1) / realizations)
    distance = np.arange(n_points) * dx
    name = road_class.upper() if isinstance(road_class, str) else "custom"
    description = (
        f"ISO 8608 class {name}, G_d(n0) = {level:g} m^3, w = {waviness:g}, "
        f"band {band[0]:g}-{band[1]:g} cycles/m, {correlation} tracks at B = {track_width:g} m, "
        f"method {method}, seed {DEFAULT_SEED if seed is None else seed!r}"
    )
    if method == "harmonic" and band[1] >= 0.5 / dx:
        description += f" (band clipped at the Nyquist frequency {0.5 / dx:g} cycles/m)"
    if lateral_level is not None:
        description += f"; lateral G_d(n0) = {lateral_level:g} m^3"
    return RoadProfile(
        distance,
        tracks[0],
        tracks[1],
        left_lateral=tracks[2] if lateral_level is not None else None,
        right_lateral=tracks[3] if lateral_level is not None else None,
        track_width=track_width,
        description=description,
    )


def iso8608_profile(
    road_class: str | None = None,
    length: float = 1000.0,
    dx: float = 0.05,
    *,
    track_width: float = DEFAULT_TRACK_WIDTH,
    correlation: Correlation = "isotropic",
    seed: int | np.random.Generator | None = None,
    band: tuple[float, float] = DEFAULT_BAND,
    lateral_class: str | None = None,
    lateral_gd0: float | None = None,
    gd0: float | None = None,
    waviness: float = 2.0,
    method: Method = "harmonic",
) -> RoadProfile:
    """A random ISO 8608 road on two wheel tracks (see the module docstring for the methods).

    Parameters
    ----------
    road_class
        ISO 8608 class "A".."H" (its geometric-mean G_d(n_0) is used unless ``gd0`` is given).
    length
        Road length, a whole multiple of ``dx``; the profile has length / dx + 1 samples at
        distances 0, dx, ..., length. [m]
    dx
        Sample spacing. It should be well below the shortest wavelength of the band
        (1 / 2.83 = 0.35 m by default); the band is clipped at the Nyquist frequency
        1 / (2 dx), with a :class:`~ridecast.errors.RidecastWarning`
        (:func:`generated_band`). [m]
    track_width
        B, lateral distance of the left and right tracks (for ``"isotropic"``), at most
        :data:`MAX_TRACK_WIDTH`. [m]
    correlation
        ``"isotropic"`` (coherence Omega B K_1(Omega B), Dodds & Robson 1973),
        ``"full"`` (right = left) or ``"independent"``.
    seed
        Integer seed or numpy Generator; the same seed gives the same profile (None:
        :data:`ridecast.names.DEFAULT_SEED`).
    band
        (lower, upper) spatial frequencies of the harmonic generator [cycles/m]; default
        0.011-2.83, ISO 8608's octave bands (see module docstring); the lower limit at
        least :data:`MIN_LOWER_FREQUENCY`. The filter generator uses ``band[0]`` as its
        corner frequency and has no upper limit.
    lateral_class, lateral_gd0
        Class or G_d(n_0) [m^3] of the lateral displacement of each track (w = 2); None
        for no lateral tracks.
    gd0
        Degree of roughness G_d(n_0), overriding the class mean. [m^3]
    waviness
        w. [-]
    method
        ``"harmonic"`` or ``"filter"``.

    Returns
    -------
    RoadProfile
        Tracks of shape (n_points,). [m]

    Examples
    --------
    >>> road = iso8608_profile("C", length=100.0, dx=0.05, seed=1)
    >>> road.n_points
    2001
    """
    return iso8608_profiles(
        road_class,
        length,
        dx,
        realizations=1,
        track_width=track_width,
        correlation=correlation,
        seed=seed,
        band=band,
        lateral_class=lateral_class,
        lateral_gd0=lateral_gd0,
        gd0=gd0,
        waviness=waviness,
        method=method,
    ).realization(0)


def band_variance(
    road_class: str | None = None,
    *,
    gd0: float | None = None,
    waviness: float = 2.0,
    band: tuple[float, float] = DEFAULT_BAND,
) -> float:
    """Variance of a profile band-limited to ``band``: the integral of G_d(n) over it. [m^2]

    Examples
    --------
    Class C, w = 2, 0.011-2.83 cycles/m: 256e-6 * 0.1^2 * (1/0.011 - 1/2.83) = 2.318e-4 m^2
    (RMS 15.2 mm):

    >>> round(band_variance("C") * 1e4, 3)
    2.318
    """
    lower, upper = check_band(band)
    level = resolve_gd0(road_class, gd0)
    return float(iso8608_band_power(lower, upper, level, as_float("waviness", waviness)))
