"""Estimate a road's spectrum, ISO 8608 degree of roughness, waviness and track coherence.

Estimates use Welch's method (``scipy.signal.welch``, Hann window, 50 % overlap, one-sided
density, each segment's least-squares line removed, so a road's grade does not leak into
the low frequencies): with heights in m and the sampling rate 1/dx in samples/m, the PSD is
in m^2/(cycles/m) = m^3, directly comparable with G_d(n) of ISO 8608:2016.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ridecast.errors import InputError
from ridecast.road.generate import CORRELATIONS, check_band, round_down
from ridecast.road.profile import RoadProfile
from ridecast.road.spectrum import (
    REFERENCE_SPATIAL_FREQUENCY,
    as_float,
    classify_gd0,
    iso8608_class_bounds,
    isotropic_coherence,
)

#: Band of the fit of G_d(n_0) and w. [cycles/m]
DEFAULT_FIT_BAND: tuple[float, float] = (0.05, 2.0)

#: Variance in the fit band below which a road is flat (1 nm RMS, below any profilometer's
#: resolution): nothing to fit. [m^2]
FLAT_VARIANCE = 1e-18

#: Waviness range of road spectra (ISO 8608 takes 2; measured roads 1.5-3.5): outside it
#: the summary warns that a class is not meaningful. [-]
ROAD_WAVINESS_RANGE = (1.0, 4.0)

#: Spacing below which the summary of a road file asks whether its distances are in km
#: (road profiles are sampled every 1 mm or more; 5 cm in km is 5e-5). [m]
UNIT_HINT_SPACING = 1e-3

#: Spatial frequencies at which the summary reports the left/right coherence. [cycles/m]
SUMMARY_COHERENCE_FREQUENCIES: tuple[float, ...] = (0.05, 0.1, 0.2, 0.5, 1.0)

#: Fewest Welch segments the summary averages for a coherence estimate. The estimate of the
#: magnitude-squared coherence is biased up by about 1 / (number of segments): one segment
#: gives 1 whatever the tracks are; 16 segments (with 50 % overlap) give about 0.1 for two
#: independent tracks.
COHERENCE_SEGMENTS = 16


def _uniform_spacing(profile: RoadProfile) -> float:
    spacing = profile.spacing
    if spacing is None:
        # where: in a file of 200 000 lines one dropped sample had been said of the whole
        steps = np.diff(profile.distance)
        median = float(np.median(steps))
        index = int(np.argmax(np.abs(steps - median)))
        raise InputError(
            "the profile's distance is not uniformly spaced (the step furthest from the "
            f"median {median:.6g} m: {steps[index]:.6g} m after {profile.distance[index]:.10g} "
            f"m, sample {index + 2}); resample it before a PSD estimate"
        )
    return spacing


def _check_spacing(dx: float) -> float:
    dx = as_float("dx", dx, "m")
    if not (math.isfinite(dx) and dx > 0.0):
        raise InputError(f"dx = {dx!r}: must be a positive sample spacing [m]")
    return dx


def _segment_length(n_points: int, dx: float, resolution: float | None) -> int:
    if resolution is None:
        # Segments of length / 8 kept within 100-200 m (resolution 0.01-0.005 cycles/m):
        # the fit band starts at 0.05 cycles/m, 5+ bins up, clear of the Hann window's
        # leakage from the steep n^-2 spectrum below (40 m segments bias G_d(n0) by +15 %).
        segment = min(200.0, max(100.0, n_points * dx / 8.0))
    else:
        segment = 1.0 / resolution
    return int(min(n_points, max(16, round(segment / dx))))


def _welch_segments(n_points: int, nperseg: int) -> int:
    """Segments ``scipy.signal.welch`` averages (50 % overlap) over ``n_points``."""
    return 1 + (n_points - nperseg) // (nperseg - nperseg // 2)


def profile_psd(
    heights: ArrayLike, dx: float, *, resolution: float | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Welch estimate of the one-sided displacement PSD of a track.

    Parameters
    ----------
    heights
        Track heights, uniformly spaced, shape (..., n_points); a batch is averaged over
        its leading axes. [m]
    dx
        Sample spacing. [m]
    resolution
        Frequency resolution (1 / segment length) [cycles/m]; default: segments of 1/8 of
        the road, kept within 100-200 m (0.01-0.005 cycles/m), at most the whole road.

    Returns
    -------
    spatial_frequency
        n [cycles/m], from 0 to 1/(2 dx).
    psd
        G_d(n) estimate. [m^3]
    """
    from scipy import signal  # lazy: scipy.signal takes ~1 s to import

    dx = _check_spacing(dx)
    z = np.asarray(heights, dtype=float)
    nperseg = _segment_length(z.shape[-1], dx, resolution)
    frequency, psd = signal.welch(
        z, fs=1.0 / dx, window="hann", nperseg=nperseg, detrend="linear", axis=-1
    )
    psd = psd.reshape(-1, psd.shape[-1]).mean(axis=0)
    return frequency, psd


def fit_iso8608(
    spatial_frequency: ArrayLike,
    psd: ArrayLike,
    band: tuple[float, float] = DEFAULT_FIT_BAND,
    n0: float = REFERENCE_SPATIAL_FREQUENCY,
) -> tuple[float, float]:
    """Fit G_d(n) = G_d(n_0) (n / n_0)^-w to a PSD estimate: returns (G_d(n_0) [m^3], w).

    Maximum likelihood (the Whittle fit): a Welch estimate is the PSD times a chi-square
    variable over its degrees of freedom, and minimising sum(dn / n (ln G + P / G)) over the
    estimates P in ``band`` is unbiased whatever the number of segments averaged (down to
    roads of about 50 m; shorter segments leak the steep spectrum's power upwards through the
    Hann window: over 200 class C roads, 50 m read 1.00 +- 0.03 of the target, 30 m
    1.09 +- 0.03). Each
    estimate is weighted by dn / n so that every octave counts equally (as a fit to
    octave-band values does; an unweighted fit of a linearly spaced estimate is dominated by
    the top octave). A least-squares line through ln P, the usual shortcut, is biased low
    by the log of a chi-square variable: -24 % in theory for one 100 m segment of a class C
    road, -21 % measured over 48 roads.
    """
    from scipy.optimize import brentq
    from scipy.special import logsumexp, softmax

    band = check_band(band, name="fit band")
    n = np.asarray(spatial_frequency, dtype=float)
    g = np.asarray(psd, dtype=float)
    if n.ndim != 1 or g.shape != n.shape:
        raise InputError(
            f"spatial_frequency has shape {n.shape} and psd {g.shape}: give one PSD estimate "
            "per spatial frequency, both one-dimensional"
        )
    inside = (n >= band[0]) & (n <= band[1]) & (n > 0.0)
    if np.count_nonzero(inside) < 3:
        raise InputError(
            f"fit band {band!r} cycles/m: fewer than 3 PSD estimates inside; use a longer "
            "profile or a finer resolution"
        )
    estimate = g[inside]
    if not np.all(np.isfinite(estimate)) or np.any(estimate < 0.0):
        raise InputError(
            f"fit band {band!r} cycles/m: the PSD estimate there must be finite and non-negative"
        )
    if float(np.sum(estimate)) * float(n[1] - n[0]) < FLAT_VARIANCE:
        raise InputError(
            f"fit band {band!r} cycles/m: no roughness there (variance under "
            f"{FLAT_VARIANCE:g} m^2): a flat road, or one with content only outside the band"
        )
    positive = estimate > 0.0
    weight = 1.0 / n[inside]
    weight = weight / weight.sum()
    x = np.log(n[inside] / n0)
    mean_x = float(weight @ x)
    x, log_terms = x[positive], np.log(weight[positive] * estimate[positive])

    # At waviness w the likelihood's best G_d(n0) is the weighted mean of P (n / n0)^w, and
    # what is left to minimise, ln G_d(n0)(w) - w mean(x), is convex in w: its derivative,
    # a weighted mean of x less mean(x), rises through zero once.
    def slope(w: float) -> float:
        return float(softmax(log_terms + w * x) @ x) - mean_x

    low, high = -100.0, 100.0
    if not slope(low) < 0.0 < slope(high):
        raise InputError(
            f"fit band {band!r} cycles/m: no waviness in {low:g}..{high:g} fits this PSD"
        )
    waviness = float(brentq(slope, low, high, xtol=1e-14, rtol=1e-14))
    return float(np.exp(logsumexp(log_terms + waviness * x))), waviness


def track_coherence(
    left: ArrayLike, right: ArrayLike, dx: float, *, resolution: float | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Welch estimate of the **magnitude-squared** coherence of two tracks.

    ``scipy.signal.coherence`` returns |G_lr|^2 / (G_ll G_rr), the square of
    :func:`~ridecast.road.spectrum.isotropic_coherence`. For a batch (leading axes) the
    cross- and auto-spectra are averaged over the realisations before the ratio.

    Returns
    -------
    spatial_frequency
        [cycles/m]
    squared_coherence
        [-]
    """
    from scipy import signal

    dx = _check_spacing(dx)
    a = np.asarray(left, dtype=float)
    b = np.asarray(right, dtype=float)
    if a.shape != b.shape or a.ndim == 0:
        raise InputError(
            f"left track has shape {a.shape} and right {b.shape}: give two tracks of the same "
            "shape, sampled at the same distances"
        )
    nperseg = _segment_length(a.shape[-1], dx, resolution)
    options = {
        "fs": 1.0 / dx,
        "window": "hann",
        "nperseg": nperseg,
        "detrend": "linear",
        "axis": -1,
    }
    frequency, cross = signal.csd(a, b, **options)
    _, auto_a = signal.welch(a, **options)
    _, auto_b = signal.welch(b, **options)

    def mean(x: NDArray) -> NDArray:
        return x.reshape(-1, x.shape[-1]).mean(axis=0)

    with np.errstate(invalid="ignore", divide="ignore"):
        squared = np.abs(mean(cross)) ** 2 / (mean(auto_a) * mean(auto_b))
    return frequency, np.nan_to_num(squared)


def roughness_spread(
    spatial_frequency: ArrayLike,
    band: tuple[float, float],
    segments: int,
    squared_coherence: ArrayLike | None = None,
) -> float:
    """Standard deviation of ln G_d(n0) from :func:`fit_iso8608` over ``band`` [cycles/m]
    of a Welch estimate that averaged ``segments`` Hann segments (50 % overlap). [-]

    The sandwich covariance J^-1 V J^-1 of the fit's estimating equations, each estimate P
    being G times a chi-square variable of variance 1 / K, K = segments / (1 + 2 c^2) with
    c = 0.167 the overlap's correlation (Welch 1967), neighbouring estimates correlated by
    the Hann window's spectral leakage (4/9 next door, 1/36 two bins apart: |2/3|^2 and
    |1/6|^2). It holds the extrapolation to n0 when the band does not contain it. For one
    track of Gaussian road (the case of a file whose tracks are alike) it predicts 0.33,
    0.15 and 0.081 at 100 m, 300 m and 1 km, against the scatter of 100-150 such roads:
    0.35, 0.15 and 0.080. The fit of the mean of two tracks whose estimates have the
    magnitude-squared coherence gamma^2 (``squared_coherence``, on the same frequencies;
    None: tracks alike) has (1 + gamma^2) / 2 of one track's variance in each bin: over 60
    Gaussian roads of 1 km it predicts 0.059 / 0.070 / 0.081 for independent / isotropic /
    identical tracks against a scatter of 0.062 / 0.069 / 0.084. (A road of one Welch
    segment estimates gamma^2 = 1: its range stays the one-track range, on the safe side;
    100 m of independent tracks: 0.33 against 0.22.) Harmonic roads (fixed amplitudes)
    scatter less than Gaussian ones.
    """
    n = np.asarray(spatial_frequency, dtype=float)
    inside = (n >= band[0]) & (n <= band[1]) & (n > 0.0)
    weight = 1.0 / n[inside]
    weight = weight / weight.sum()
    gradient = np.stack([np.ones(weight.size), -np.log(n[inside] / REFERENCE_SPATIAL_FREQUENCY)])
    averages = segments / (1.0 + 2.0 * 0.167**2) if segments > 1 else 1.0
    leakage = (
        np.eye(weight.size)
        + 4.0 / 9.0 * (np.eye(weight.size, k=1) + np.eye(weight.size, k=-1))
        + 1.0 / 36.0 * (np.eye(weight.size, k=2) + np.eye(weight.size, k=-2))
    )
    weighted = gradient * weight
    information = weighted @ gradient.T
    if squared_coherence is not None:
        alike = np.clip(np.asarray(squared_coherence, dtype=float)[inside], 0.0, 1.0)
        weighted = weighted * np.sqrt((1.0 + alike) / 2.0)
    scatter = weighted @ leakage @ weighted.T / averages
    inverse = np.linalg.inv(information)
    return float(np.sqrt((inverse @ scatter @ inverse)[0, 0]))


def _fit_range(
    frequency: NDArray[np.float64],
    fit_band: tuple[float, float],
    band: tuple[float, float] | None,
) -> tuple[float, float]:
    """The part of ``fit_band`` :func:`road_summary` fits on a PSD at ``frequency``: up to
    the Nyquist frequency and, for a road generated over ``band``, two bins inside its
    edges (the Hann window leaks part of the edge bins' power out of the band: a fit to
    0.1 cycles/m read 200 m roads 6 % low); the band itself when that is under an octave."""
    covered = (max(fit_band[0], float(frequency[1])), min(fit_band[1], float(frequency[-1])))
    if band is not None:
        inner = (band[0] + 2.0 * float(frequency[1]), band[1] - 2.0 * float(frequency[1]))
        overlap = (max(covered[0], inner[0]), min(covered[1], inner[1]))
        if overlap[1] < 2.0 * overlap[0]:  # less than an octave in common: fit the band
            overlap = (max(inner[0], float(frequency[1])), min(inner[1], float(frequency[-1])))
        covered = overlap
    return covered


def _estimates_in(frequency: NDArray[np.float64], covered: tuple[float, float]) -> int:
    return int(np.count_nonzero((frequency >= covered[0]) & (frequency <= covered[1])))


def road_summary(
    profile: RoadProfile,
    *,
    fit_band: tuple[float, float] = DEFAULT_FIT_BAND,
    coherence_at: tuple[float, ...] = SUMMARY_COHERENCE_FREQUENCIES,
    track_width: float | None = None,
    band: tuple[float, float] | None = None,
    waviness: float | None = None,
    correlation: str = "isotropic",
) -> dict[str, Any]:
    """Estimated roughness, waviness, RMS and coherence of a (uniformly sampled) road.

    Parameters
    ----------
    profile
        The road.
    fit_band
        Band of the fit of G_d(n0) and w. [cycles/m]
    coherence_at
        Spatial frequencies of the coherence rows. [cycles/m]
    track_width
        B for the model coherence (default the profile's). [m]
    band, waviness, correlation
        How the road was generated, when it was: the fit keeps to the part of ``fit_band``
        two bins inside ``band`` [cycles/m] (all of that when the two do not overlap by an
        octave), and the model coherence is that of ``correlation`` with ``waviness``
        (default: the fitted w; "isotropic" for a measured road).

    Returns
    -------
    dict
        JSON-ready: ``estimated_gd0`` [m^3] and ``estimated_waviness`` fitted
        (:func:`fit_iso8608`) to the mean of the left and right PSDs over ``fit_band``
        (the part the estimate covers, up to the Nyquist frequency 1 / (2 dx)),
        ``estimated_class``; ``estimated_gd0_range`` and ``estimated_class_range``, two
        standard deviations of the estimate either side (:func:`roughness_spread`); all
        these None (and ``fit_band`` None) for a road too short, too coarsely sampled or
        too flat to fit, the reason in ``warnings``, as :func:`ridecast.metrics.ride_summary`
        leaves out what a record cannot give;
        ``warnings``: that, G_d(n0) extrapolated beyond the fit band, a range over more
        than one class, a waviness outside :data:`ROAD_WAVINESS_RANGE` and, for a road not
        generated here (``band`` None), a G_d(n0) above class H (heights in mm?) or a
        spacing below :data:`UNIT_HINT_SPACING` (distances in km?); each track's ``grade``
        (slope of its least-squares line) and RMS about that line [m]; ``coherence``: at
        each of ``coherence_at`` that the estimate resolves (two bins up; inside ``band``),
        the Welch magnitude-squared coherence averaged over ``coherence_segments`` (shorter
        segments on a short road; biased up by about 1 / segments; no rows when a road too
        short for 16-sample segments gives fewer than :data:`COHERENCE_SEGMENTS`), its
        square root, and (when the track width is known) the model's gamma and gamma^2
        (``coherence_model`` names it). The same for the lateral tracks when the profile
        has them.
    """
    fit_band = check_band(fit_band, name="fit_band")
    dx = _uniform_spacing(profile)
    frequency, psd_left = profile_psd(profile.left, dx)
    _, psd_right = profile_psd(profile.right, dx)
    covered = _fit_range(frequency, fit_band, band)
    warnings: list[str] = []
    too_short = _estimates_in(frequency, covered) < 3
    nyquist = float(frequency[-1])
    # The estimates a road of any length would give at this dx (Welch segments stay within
    # 100-200 m): fewer than 3, no length helps and, the Nyquist frequency within the fit
    # band, the spacing is at fault (a road file with distances in mm, 1000 km of road, or
    # 20 km at dx = 10 m, whose Nyquist frequency 0.05 cycles/m is the fit band's lower end,
    # read "too short").
    longest = np.fft.rfftfreq(_segment_length(np.iinfo(np.int64).max, dx, None), dx)
    coarse = nyquist < fit_band[1]
    coarse = coarse and _estimates_in(longest, _fit_range(longest, fit_band, band)) < 3
    if too_short and coarse:
        where = "below" if nyquist < fit_band[0] else "too little of"
        estimate: tuple[float, float] | str = (
            f"the road is sampled too coarsely for its roughness: dx = {dx:g} m holds "
            f"spatial frequencies up to 1/(2 dx) = {nyquist:.3g} cycles/m, {where} the fit "
            f"band {fit_band[0]:g}-{fit_band[1]:g} cycles/m, whatever its length; dx <= "
            f"{round_down(0.5 / fit_band[1]):g} m covers the fit band"
            + (" (distances in mm? they must be in m)" if band is None else "")
        )
    elif too_short:
        estimate = (
            f"the road is too short for its roughness: {profile.length:g} m gives PSD "
            f"estimates every {float(frequency[1]):.3g} cycles/m, fewer than 3 within the fit "
            f"band {fit_band[0]:g}-{fit_band[1]:g} cycles/m"
            + (f" and the generated band {band[0]:g}-{band[1]:g}" if band is not None else "")
        )
    else:
        estimate = _estimate(frequency, 0.5 * (psd_left + psd_right), covered)
    if isinstance(estimate, str):  # why the road gives no estimate
        warnings.append(f"{estimate}; G_d(n0), w and the class are not estimated")
        gd0 = fitted_waviness = None
        estimates: dict[str, Any] = dict.fromkeys(
            ("fit_band", "estimated_gd0", "estimated_waviness", "estimated_class")
        )
        estimates.update(estimated_gd0_range=None, estimated_class_range=None)
    else:
        gd0, fitted_waviness = estimate
        # A batch's PSD averages its roads' segments (profile_psd).
        segments = _welch_segments(profile.n_points, _segment_length(profile.n_points, dx, None))
        segments *= profile.n_realizations or 1
        _, squared_coherence = track_coherence(profile.left, profile.right, dx)
        spread = math.exp(2.0 * roughness_spread(frequency, covered, segments, squared_coherence))
        low, high = gd0 / spread, gd0 * spread
        if not covered[0] <= REFERENCE_SPATIAL_FREQUENCY <= covered[1]:
            warnings.append(
                f"G_d(n0) is extrapolated to n0 = {REFERENCE_SPATIAL_FREQUENCY:g} cycles/m from "
                f"the fit over {covered[0]:.3g}-{covered[1]:.3g} cycles/m"
            )
        if classify_gd0(low) != classify_gd0(high):
            warnings.append(
                f"G_d(n0) is {gd0:.3g} m^3 within {low:.3g}-{high:.3g} (2 s.d.): classes "
                f"{classify_gd0(low)}-{classify_gd0(high)}, not one"
                + (" (a longer road narrows it)" if spread > 2.0 else "")
            )
        if not ROAD_WAVINESS_RANGE[0] <= fitted_waviness <= ROAD_WAVINESS_RANGE[1]:
            warnings.append(
                f"w = {fitted_waviness:.3g}, outside the {ROAD_WAVINESS_RANGE[0]:g}-"
                f"{ROAD_WAVINESS_RANGE[1]:g} of road spectra (ISO 8608: 2): its class is not "
                "meaningful"
            )
        estimates = {
            "fit_band": list(covered),
            "estimated_gd0": gd0,
            "estimated_waviness": fitted_waviness,
            "estimated_class": classify_gd0(gd0),
            "estimated_gd0_range": [low, high],
            "estimated_class_range": [classify_gd0(low), classify_gd0(high)],
        }
    if band is None:  # a road not generated here: a file's units may have slipped
        warnings += _unit_warnings(dx, gd0, "")
    width = track_width if track_width is not None else profile.track_width
    summary: dict[str, Any] = {
        "length": profile.length,
        "dx": dx,
        "n_points": profile.n_points,
        "track_width": width,
        **estimates,
        "warnings": warnings,
        **_grade_and_rms(profile.distance, profile.left, "left"),
        **_grade_and_rms(profile.distance, profile.right, "right"),
    }
    model_waviness = fitted_waviness if waviness is None else waviness
    summary.update(
        _coherence_rows(profile, dx, coherence_at, width, correlation, model_waviness, band)
    )
    if profile.has_lateral:
        _, lateral_left = profile_psd(profile.left_lateral, dx)
        _, lateral_right = profile_psd(profile.right_lateral, dx)
        lateral = None
        if not too_short:
            lateral = _estimate(frequency, 0.5 * (lateral_left + lateral_right), covered)
            if isinstance(lateral, str):
                warnings.append(f"lateral tracks: {lateral}; their G_d(n0) is not estimated")
                lateral = None
            elif band is None:
                warnings += _unit_warnings(dx, lateral[0], "lateral ", spacing=False)
        lateral_gd0, lateral_w = (None, None) if lateral is None else lateral
        summary.update(
            estimated_lateral_gd0=lateral_gd0,
            estimated_lateral_waviness=lateral_w,
            estimated_lateral_class=None if lateral is None else classify_gd0(lateral_gd0),
            **_grade_and_rms(profile.distance, profile.left_lateral, "left_lateral"),
            **_grade_and_rms(profile.distance, profile.right_lateral, "right_lateral"),
        )
    return summary


def _estimate(
    frequency: NDArray, psd: NDArray, band: tuple[float, float]
) -> tuple[float, float] | str:
    """(G_d(n0), w) of :func:`fit_iso8608` over ``band``, or why the PSD gives none (no
    roughness there, no waviness that fits)."""
    try:
        return fit_iso8608(frequency, psd, band)
    except InputError as error:
        return str(error)


def _unit_warnings(dx: float, gd0: float | None, what: str, spacing: bool = True) -> list[str]:
    """Hints that a road file's units slipped: a G_d(n0) [m^3] above ISO 8608's roughest
    class H (heights in mm: 1e6 times the roughness), a spacing ``dx`` [m] below
    :data:`UNIT_HINT_SPACING` (distances in km)."""
    hints = []
    highest = iso8608_class_bounds("H")[1]
    if gd0 is not None and gd0 > highest:
        hints.append(
            f"{what}G_d(n0) = {gd0:.4g} m^3, above ISO 8608's roughest class H (at most "
            f"{highest:.3g} m^3): heights in mm? (they must be in m)"
        )
    if spacing and dx < UNIT_HINT_SPACING:
        hints.append(
            f"dx = {dx:.3g} m, finer than road profiles are sampled ({UNIT_HINT_SPACING * 1e3:g}"
            " mm and more): distances in km? (they must be in m)"
        )
    return hints


def _grade_and_rms(distance: NDArray, heights: NDArray, track: str) -> dict[str, float]:
    """The slope of the track's least-squares line and the RMS about that line (a batch of
    tracks, shape (..., n_points): the mean slope and the RMS over all)."""
    z = np.asarray(heights, dtype=float).reshape(-1, distance.size)
    slope, intercept = np.polyfit(distance, z.T, 1)
    residual = z - (slope[:, None] * distance + intercept[:, None])
    return {
        f"grade_{track}": float(slope.mean()),
        f"rms_{track}": float(np.sqrt(np.mean(residual**2))),
    }


def _coherence_rows(
    profile: RoadProfile,
    dx: float,
    coherence_at: tuple[float, ...],
    width: float | None,
    correlation: str,
    waviness: float | None,
    band: tuple[float, float] | None,
) -> dict[str, Any]:
    if correlation not in CORRELATIONS:
        raise InputError(f"correlation = {correlation!r}: must be one of {', '.join(CORRELATIONS)}")
    from scipy import signal

    n_points = profile.n_points
    tracks = np.asarray(profile.left).size // n_points  # a batch averages every realisation

    def segments(nperseg: int) -> int:
        return tracks * _welch_segments(n_points, nperseg)

    nperseg = _segment_length(n_points, dx, None)
    while nperseg > 16 and segments(nperseg) < COHERENCE_SEGMENTS:
        nperseg = max(16, nperseg * 3 // 4)
    coherence_frequency, squared = track_coherence(
        profile.left, profile.right, dx, resolution=1.0 / (nperseg * dx)
    )
    if correlation == "isotropic" and not (waviness is not None and waviness > 0.0):
        width = None  # no isotropic surface has this w (or no w, unfitted): no model
    model_name = correlation
    if correlation == "isotropic" and width is not None:
        model_name = f"isotropic, w = {waviness:.3g}"
    rows = []
    lowest, highest = 2.0 * coherence_frequency[1], coherence_frequency[-1]
    if band is not None:  # no content outside a generated band: nothing to estimate there
        lowest, highest = max(lowest, band[0]), min(highest, band[1])
    # A flat track (no variance about its line) has no coherence with the other: 0/0, which
    # had been reported as 0.000 at every frequency.
    flat = any(
        float(np.var(signal.detrend(np.asarray(track, dtype=float), axis=-1))) < FLAT_VARIANCE
        for track in (profile.left, profile.right)
    )
    for n in coherence_at if segments(nperseg) >= COHERENCE_SEGMENTS and not flat else ():
        if not lowest <= n <= highest:
            continue
        estimate = float(np.interp(n, coherence_frequency, squared))
        row = {
            "spatial_frequency": float(n),
            "squared_coherence_estimate": estimate,
            "coherence_estimate": math.sqrt(max(estimate, 0.0)),
        }
        if width is not None:
            if correlation == "isotropic":
                gamma = float(isotropic_coherence(n, width, waviness=waviness))
            else:
                gamma = 1.0 if correlation == "full" else 0.0
            row["model_coherence"] = gamma
            row["model_squared_coherence"] = gamma**2
        rows.append(row)
    return {
        "coherence_model": model_name if width is not None else None,
        "coherence_segments": segments(nperseg),
        "coherence": rows,
        "flat_track": flat,
    }
