"""Benchmark: a 10 km two-track ISO 8608 road at 5 cm spacing (200 001 points per track).

ridecast's harmonic generator (one chirp z-transform per track) against

1. the equivalent naive loop: the same harmonics (same amplitudes and phases, so the same
   profile, checked on 1 km) summed one cosine at a time over the whole profile; its cost is
   linear in the number of harmonics, so it is timed on a subset and scaled;
2. roadprofile (PyPI, if installed; not a ridecast dependency): ``RoadProfile.generate``, a
   Python loop over L/dx points with L/(2 dx) harmonics each: its cost is a L + b L^2 (the
   loop's overhead per point, the harmonics' sum), so it is timed on two short roads, a and
   b fitted to them and the cost extrapolated to 10 km, two tracks.

3. Monte Carlo roads: 1000 short two-track roads with lateral tracks in one batched call
   against a loop of one-road calls, and their wheel inputs.

Run: ``python benchmarks/bench_road.py``. Prints times and ratios measured in this run.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ridecast.road import iso8608_profile, iso8608_profiles, isotropic_coherence, wheel_inputs
from ridecast.road.generate import DEFAULT_BAND, harmonic_grid

LENGTH = 10_000.0
DX = 0.05
TRACK_WIDTH = 1.6
GD0 = 256e-6  # class C


def best_of(function, repeat=3):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def naive_two_tracks(length, seed, harmonics=None):
    """Sum the same harmonics as ridecast, one cosine per harmonic (left and right track).

    With ``harmonics`` only the first that many are summed (for timing)."""
    n_points = round(length / DX) + 1
    period, bins, frequency, amplitude = harmonic_grid(n_points, DX, DEFAULT_BAND, GD0, 2.0)
    rng = np.random.default_rng(seed)
    first = rng.uniform(0.0, 2.0 * np.pi, bins.size)  # same draw order as ridecast
    other = rng.uniform(0.0, 2.0 * np.pi, bins.size)
    gamma = isotropic_coherence(frequency, TRACK_WIDTH)
    mix = np.sqrt(1.0 - gamma**2)
    x = np.arange(n_points) * DX
    left = np.zeros(n_points)
    right = np.zeros(n_points)
    count = bins.size if harmonics is None else harmonics
    for k in range(count):
        angle = 2.0 * np.pi * bins[k] * x / period
        shared = np.cos(angle + first[k])  # once: both tracks hold it (it had been twice)
        left += amplitude[k] * shared
        right += amplitude[k] * (gamma[k] * shared + mix[k] * np.cos(angle + other[k]))
    return left, right, bins.size


def main() -> None:
    # No options: --help says what it measures, and unknown arguments are refused (they
    # had been ignored, the benchmark running at full size).
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    print(f"road: class C, {LENGTH / 1000:g} km, dx = {DX} m, two tracks (isotropic, B = 1.6 m)")
    fast, road = best_of(lambda: iso8608_profile("C", LENGTH, DX, seed=1))
    print(f"ridecast harmonic (chirp z):      {fast * 1e3:8.1f} ms  ({road.n_points} points/track)")
    fast_filter, _ = best_of(lambda: iso8608_profile("C", LENGTH, DX, seed=1, method="filter"))
    print(f"ridecast shaping filter:          {fast_filter * 1e3:8.1f} ms")

    # Equivalence on 1 km: the naive loop reproduces ridecast's profile.
    small = iso8608_profile("C", 1000.0, DX, seed=2)
    left, right, _ = naive_two_tracks(1000.0, seed=2)
    error = max(np.max(np.abs(left - small.left)), np.max(np.abs(right - small.right)))
    print(f"naive loop = ridecast on 1 km: max |difference| = {error:.1e} m")

    subset = 400
    slow, (_, _, total) = best_of(lambda: naive_two_tracks(LENGTH, seed=1, harmonics=subset), 1)
    naive = slow * total / subset
    print(
        f"naive loop, {total} harmonics:   {naive:8.1f} s  (timed {subset} harmonics, "
        f"scaled linearly)   ratio {naive / fast:,.0f}x"
    )

    monte_carlo()

    try:
        from roadprofile import RoadProfile as Other
    except ImportError:
        print("roadprofile not installed: skipped (pip install roadprofile to compare)")
        return
    generator = Other(GD0)
    lengths = (200.0, 400.0)
    times = [
        best_of(lambda length=length: generator.generate(length, DX), 1)[0] for length in lengths
    ]
    exponent = np.log(times[1] / times[0]) / np.log(lengths[1] / lengths[0])
    scaled = 2 * extrapolate(lengths, times, LENGTH)
    print(
        f"roadprofile 1.0.4, 2 tracks:      {scaled:8.1f} s  (timed {lengths[0]:g} m: "
        f"{times[0]:.2f} s, {lengths[1]:g} m: {times[1]:.2f} s, growth L^{exponent:.1f}; "
        f"extrapolated as a L + b L^2)   ratio {scaled / fast:,.0f}x"
    )


def extrapolate(lengths: tuple[float, float], times: list[float], length: float) -> float:
    """Seconds at ``length`` of a cost a L + b L^2 (a, b >= 0) through the two timings
    ``times`` at ``lengths``. (Scaling the longer timing as L^2 alone had counted the
    per-point loop's overhead as growing with L^2: 28 % too long at 10 km from 200 and 400 m,
    measured growth L^1.7.)"""
    (l1, l2), (t1, t2) = lengths, times
    b = max((t2 / l2 - t1 / l1) / (l2 - l1), 0.0)
    a = max(t2 / l2 - b * l2, 0.0)  # through the longer timing
    if a == 0.0:
        b = t2 / l2**2
    return a * length + b * length**2


def same_roads(batch, singles) -> bool:
    """Whether the first realisations of ``batch`` are ``singles``, all four tracks (left,
    right and their lateral tracks; the left track alone had been compared)."""
    tracks = ("left", "right", "left_lateral", "right_lateral")
    return all(
        np.array_equal(getattr(batch, track)[r], getattr(single, track))
        for r, single in enumerate(singles)
        for track in tracks
    )


def monte_carlo(count: int = 1000, looped: int = 50) -> None:
    """Monte Carlo roads: ``count`` short two-track roads with lateral tracks (the 10 s at
    20 m/s of bench_simulate, 2 cm spacing) in one batched call against a loop of one-road
    calls (timed on ``looped`` roads, scaled linearly), and their wheel inputs at 1 kHz."""
    length, dx = 202.62, 0.02
    options = dict(track_width=TRACK_WIDTH, lateral_class="A")
    batched, batch = best_of(
        lambda: iso8608_profiles("C", length, dx, realizations=count, seed=3, **options), 1
    )
    rng = np.random.default_rng(3)
    start = time.perf_counter()
    singles = [iso8608_profile("C", length, dx, seed=rng, **options) for _ in range(looped)]
    loop = (time.perf_counter() - start) * count / looped
    same = same_roads(batch, singles)
    print(
        f"\n{count} roads of {length:g} m at {dx:g} m, two tracks + lateral: one batched call "
        f"{batched:.2f} s; a loop of one-road calls {loop:.1f} s (timed {looped}, scaled) "
        f"ratio {loop / batched:.1f}x; same roads: {same}"
    )
    wheels, _ = best_of(lambda: wheel_inputs(batch, 2.6, 20.0, 10.0, 1e-3), 1)
    print(f"  their wheel inputs, 10 s at 1 kHz (4 x 4 x {count} x 10 001 samples): {wheels:.2f} s")


if __name__ == "__main__":
    main()
