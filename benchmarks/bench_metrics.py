"""Benchmark: ISO 2631-1 metrics on a Monte Carlo batch, batched call vs a per-realisation loop.

Run: ``python benchmarks/bench_metrics.py``. Prints wall times and ratios measured in the
same run, both sides the best of three; 1000 realisations of a 10 s seat acceleration at
1 kHz. The weighted metrics are compared with a loop of the same function over the
realisations (what batching saves), and a_w also with what a user would write with scipy:
``scipy.signal.sosfilt`` of the same sections on the whole batch (same start: the steady
state of each record's mean), then the RMS (the ratio is ridecast's checks and start, about
1). The PSD is compared with ``scipy.signal.welch`` called on the whole batch, which
``metrics.psd`` wraps (the ratio is the wrapper's cost, about 1). Each row prints the
largest difference to its baseline's result, relative to the baseline's largest value.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy import signal

from ridecast import metrics


def _best_of(function, repeats: int = 3) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def _difference(ours, theirs) -> float:
    """Largest |ours - theirs| relative to the largest |theirs|."""
    ours, theirs = np.asarray(ours), np.asarray(theirs)
    return float(np.max(np.abs(ours - theirs)) / np.max(np.abs(theirs)))


def compare(realisations: int = 1000, duration: float = 10.0, repeats: int = 3) -> list[tuple]:
    """Rows (metric, batched [s], baseline [s], difference, baseline's name) for
    ``realisations`` seat accelerations of ``duration`` [s] at 1 kHz."""
    fs = 1000.0
    rng = np.random.default_rng(0)
    acc = rng.normal(0.0, 0.5, size=(realisations, int(duration * fs)))
    nperseg = min(4096, acc.shape[-1])  # metrics.psd's default: about 4 s, a power of two
    # What a user builds once, outside the timing: the sections and their steady state.
    sections = metrics.weighting_filter("Wk", fs)
    steady = signal.sosfilt_zi(sections)[:, None, :]

    def loop(function):
        return lambda: np.array([function(row) for row in acc])

    def welch():
        return signal.welch(acc, fs=fs, nperseg=nperseg, axis=-1)[1]

    def sosfilt_rms():
        start = steady * np.mean(acc, axis=-1)[None, :, None]
        weighted = signal.sosfilt(sections, acc, axis=-1, zi=start)[0]
        return np.sqrt(np.mean(weighted * weighted, axis=-1))

    def weighted_rms(a):
        return metrics.weighted_rms(a, fs, "Wk", method="filter")

    cases = (  # (name, ridecast on the batch or on one record, baseline or None: a loop)
        ("weighted_rms (filter)", weighted_rms, None),
        ("weighted_rms (filter)", weighted_rms, ("scipy.signal.sosfilt on the batch", sosfilt_rms)),
        ("weighted_rms (fft)", lambda a: metrics.weighted_rms(a, fs, "Wk", method="fft"), None),
        ("vdv (filter)", lambda a: metrics.vdv(a, fs, "Wk"), None),
        ("mtvv (filter)", lambda a: metrics.mtvv(a, fs, "Wk"), None),
        (
            "psd (Welch)",
            lambda a: metrics.psd(a, fs, nperseg)[1],
            ("scipy.signal.welch on the batch", welch),
        ),
    )
    rows = []
    for name, function, baseline in cases:
        label, base_function = (
            ("loop of the same call per realisation", loop(function))
            if baseline is None
            else baseline
        )
        batched = _best_of(lambda f=function: f(acc), repeats)
        base = _best_of(base_function, repeats)
        rows.append((name, batched, base, _difference(function(acc), base_function()), label))
    summary = _best_of(lambda: metrics.ride_summary({"seat_acc": acc}, fs), repeats=1)
    rows.append(("ride_summary (seat)", summary, None, None, ""))
    return rows


def main() -> None:
    # No options: --help says what it measures, and unknown arguments are refused (they
    # had been ignored, the benchmark running at full size).
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    realisations, duration = 1000, 10.0
    print(f"{realisations} realisations x {duration:g} s at 1000 Hz")
    print(
        f"{'metric':24s} {'batched [s]':>12s} {'baseline [s]':>13s} {'ratio':>7s} "
        f"{'differ':>8s}  baseline"
    )
    for name, batched, base, difference, label in compare(realisations, duration):
        if base is None:
            print(f"{name:24s} {batched:12.3f}")
        else:
            print(
                f"{name:24s} {batched:12.3f} {base:13.3f} {base / batched:7.2f} "
                f"{difference:8.1e}  {label}"
            )


if __name__ == "__main__":
    main()
