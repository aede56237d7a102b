"""Estimate a road's spectrum, ISO 8608 degree of roughness, waviness and track coherence.

Estimates use Welch's method (``scipy.signal.welch``, Hann window, 50 % overlap, one-sided
density): with heights in m and the sampling rate 1/dx in samples/m, the PSD is in
m^2/(cycles/m) = m^3, directly comparable with G_d(n) of ISO 8608:2016.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ridecast.errors import InputError
from ridecast.road.profile import RoadProfile
from ridecast.road.spectrum import REFERENCE_SPATIAL_FREQUENCY, classify_gd0, isotropic_coherence

#: Band of the fit of G_d(n_0) and w. [cycles/m]
DEFAULT_FIT_BAND: tuple[float, float] = (0.05, 2.0)

#: Spatial frequencies at which the summary reports the left/right coherence. [cycles/m]
SUMMARY_COHERENCE_FREQUENCIES: tuple[float, ...] = (0.05, 0.1, 0.2, 0.5, 1.0)


def _uniform_spacing(profile: RoadProfile) -> float:
    spacing = profile.spacing
    if spacing is None:
        raise InputError(
            "the profile's distance is not uniformly spaced; resample it before a PSD estimate"
        )
    return spacing


def _segment_length(n_points: int, dx: float, resolution: float | None) -> int:
    if resolution is None:
        # Segments of length / 8 kept within 100-200 m (resolution 0.01-0.005 cycles/m):
        # the fit band starts at 0.05 cycles/m, 5+ bins up, clear of the Hann window's
        # leakage from the steep n^-2 spectrum below (40 m segments bias G_d(n0) by +15 %).
        segment = min(200.0, max(100.0, n_points * dx / 8.0))
    else:
        segment = 1.0 / resolution
    return int(min(n_points, max(16, round(segment / dx))))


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

    z = np.asarray(heights, dtype=float)
    nperseg = _segment_length(z.shape[-1], dx, resolution)
    frequency, psd = signal.welch(z, fs=1.0 / dx, window="hann", nperseg=nperseg, axis=-1)
    psd = psd.reshape(-1, psd.shape[-1]).mean(axis=0)
    return frequency, psd


def fit_iso8608(
    spatial_frequency: ArrayLike,
    psd: ArrayLike,
    band: tuple[float, float] = DEFAULT_FIT_BAND,
    n0: float = REFERENCE_SPATIAL_FREQUENCY,
) -> tuple[float, float]:
    """Fit G_d(n) = G_d(n_0) (n / n_0)^-w to a PSD estimate: returns (G_d(n_0) [m^3], w).

    Least squares on log G versus log n over ``band``, each estimate weighted by dn / n so
    that every octave counts equally (as a fit to octave-band values does); an unweighted
    fit of a linearly spaced Welch estimate is dominated by the top octave.
    """
    n = np.asarray(spatial_frequency, dtype=float)
    g = np.asarray(psd, dtype=float)
    inside = (n >= band[0]) & (n <= band[1]) & (g > 0.0)
    if np.count_nonzero(inside) < 3:
        raise InputError(
            f"fit band {band!r} cycles/m: fewer than 3 PSD estimates inside; use a longer "
            "profile or a finer resolution"
        )
    x = np.log(n[inside] / n0)
    y = np.log(g[inside])
    weight = 1.0 / n[inside]
    slope, intercept = np.polyfit(x, y, 1, w=np.sqrt(weight))
    return float(np.exp(intercept)), float(-slope)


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

    a = np.asarray(left, dtype=float)
    b = np.asarray(right, dtype=float)
    nperseg = _segment_length(a.shape[-1], dx, resolution)
    options = {"fs": 1.0 / dx, "window": "hann", "nperseg": nperseg, "axis": -1}
    frequency, cross = signal.csd(a, b, **options)
    _, auto_a = signal.welch(a, **options)
    _, auto_b = signal.welch(b, **options)

    def mean(x: NDArray) -> NDArray:
        return x.reshape(-1, x.shape[-1]).mean(axis=0)

    with np.errstate(invalid="ignore", divide="ignore"):
        squared = np.abs(mean(cross)) ** 2 / (mean(auto_a) * mean(auto_b))
    return frequency, np.nan_to_num(squared)


def road_summary(
    profile: RoadProfile,
    *,
    fit_band: tuple[float, float] = DEFAULT_FIT_BAND,
    coherence_at: tuple[float, ...] = SUMMARY_COHERENCE_FREQUENCIES,
    track_width: float | None = None,
) -> dict[str, Any]:
    """Estimated roughness, waviness, RMS and coherence of a (uniformly sampled) road.

    Returns a JSON-ready dict: ``estimated_gd0`` [m^3] and ``estimated_waviness`` fitted to
    the mean of the left and right PSDs over ``fit_band`` (reported as the part of it the PSD
    covers, up to the Nyquist frequency 1 / (2 dx)); ``estimated_class``; RMS of each
    track about its mean [m]; ``coherence``: at each of ``coherence_at`` [cycles/m], the
    Welch magnitude-squared coherence, its square root, and (when the track width is known)
    the isotropic model's gamma and gamma^2. The Welch estimates at the lowest
    frequencies are noisy on short roads (few segments).
    """
    dx = _uniform_spacing(profile)
    frequency, psd_left = profile_psd(profile.left, dx)
    _, psd_right = profile_psd(profile.right, dx)
    gd0, waviness = fit_iso8608(frequency, 0.5 * (psd_left + psd_right), fit_band)
    # The band the estimates actually cover (a coarse dx cuts it at the Nyquist frequency).
    covered = (max(fit_band[0], float(frequency[1])), min(fit_band[1], float(frequency[-1])))
    width = track_width if track_width is not None else profile.track_width
    coherence_frequency, squared = track_coherence(profile.left, profile.right, dx)
    rows = []
    for n in coherence_at:
        if not 0.0 < n <= coherence_frequency[-1]:
            continue
        estimate = float(np.interp(n, coherence_frequency, squared))
        row = {
            "spatial_frequency": float(n),
            "squared_coherence_estimate": estimate,
            "coherence_estimate": math.sqrt(max(estimate, 0.0)),
        }
        if width is not None:
            gamma = float(isotropic_coherence(n, width))
            row["isotropic_coherence"] = gamma
            row["isotropic_squared_coherence"] = gamma**2
        rows.append(row)

    def rms(x: NDArray) -> float:
        return float(np.sqrt(np.mean((x - x.mean(axis=-1, keepdims=True)) ** 2)))

    summary: dict[str, Any] = {
        "length": profile.length,
        "dx": dx,
        "n_points": profile.n_points,
        "track_width": width,
        "fit_band": list(covered),
        "estimated_gd0": gd0,
        "estimated_waviness": waviness,
        "estimated_class": classify_gd0(gd0),
        "rms_left": rms(profile.left),
        "rms_right": rms(profile.right),
        "coherence": rows,
    }
    if profile.has_lateral:
        _, lateral_left = profile_psd(profile.left_lateral, dx)
        _, lateral_right = profile_psd(profile.right_lateral, dx)
        lateral_gd0, lateral_w = fit_iso8608(
            frequency, 0.5 * (lateral_left + lateral_right), fit_band
        )
        summary.update(
            estimated_lateral_gd0=lateral_gd0,
            estimated_lateral_waviness=lateral_w,
            estimated_lateral_class=classify_gd0(lateral_gd0),
            rms_left_lateral=rms(profile.left_lateral),
            rms_right_lateral=rms(profile.right_lateral),
        )
    return summary
