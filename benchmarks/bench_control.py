"""Benchmark of the controlled simulation routes (run: python benchmarks/bench_control.py).

Baseline, measured in the same run: the exact linear route (closed loop through
``ridecast.simulate.lsim_foh``) for skyhook without limits. Compared: the RK4 stepper on the
same law (with f_max = 1e9 N, never reached; its largest difference to the linear route's
channels, relative to each channel's peak, is printed), the semi-active on/off law
(h = 0.25 ms; no other route runs it, so its column is only the cost of the law), and
batching. Also prints, as the RK4 step halves, the on/off law's channels against a
fine-step reference (h = dt/16) in two measures: the error of their RMS values, rms(run) /
rms(ref) - 1, what a ride figure feels, and their relative RMS error, rms(run - ref) /
rms(ref), the waveform's (the basis of ``stepper.SWITCHING_STEP``).

wu2020 car, full8, ISO 8608 class C road, 20 m/s, 10 s, dt = 1 ms.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from ridecast.control import Actuator, OnOffSkyhook, Skyhook, run_controlled
from ridecast.road import iso8608_profiles, wheel_inputs
from ridecast.vehicle import load_vehicle


def _timed(function, repeat=1):
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def difference_to(run, exact) -> float:
    """The largest |difference| of ``run``'s channels to ``exact``'s (two controlled runs of
    the same channels), relative to each channel's peak in ``exact``."""
    if run.channels != exact.channels:
        raise ValueError("the two runs have different channels")
    peak = np.abs(exact.values).max(axis=(1, 2))
    difference = np.abs(run.values - exact.values).max(axis=(1, 2))
    return float(np.max(difference / np.where(peak > 0, peak, 1.0)))


def main() -> None:
    # No options: --help says what it measures, and unknown arguments are refused (they
    # had been ignored, the benchmark running at full size).
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    vehicle = load_vehicle("wu2020")
    duration, dt, speed = 10.0, 0.001, 20.0
    length = speed * duration + vehicle.wheelbase + 0.04
    inputs = {}
    for count in (1, 16):
        profile = iso8608_profiles(
            "C", length, 0.02, realizations=count, seed=1, track_width=vehicle.track_width
        )
        inputs[count] = wheel_inputs(profile, vehicle, speed, duration, dt)
    linear_law = Skyhook(c_sky=2500.0)
    saturated = Skyhook(c_sky=2500.0, actuator=Actuator(f_max=1e9))
    semi = OnOffSkyhook(c_min=300.0, c_max=4000.0)

    print("route                                   realisations   time [s]   time / linear's")
    for count in (1, 16):
        base, exact = _timed(
            lambda c=count: run_controlled("full8", vehicle, inputs[c], linear_law), 2
        )
        print(f"linear (lsim_foh), skyhook              {count:>5}        {base:8.3f}      1.00")
        for label, law in (
            ("RK4 stepper, skyhook f_max=1e9", saturated),
            ("RK4 stepper, on/off (4 substeps)", semi),
        ):
            elapsed, run = _timed(
                lambda c=count, law=law: run_controlled("full8", vehicle, inputs[c], law)
            )
            agreement = ""
            if law is saturated:  # the same problem as the linear route
                worst = difference_to(run, exact)
                agreement = f"; differs from linear by {worst:.1e} of a channel's peak"
            print(
                f"{label:<40}{count:>5}        {elapsed:8.3f}   {elapsed / base:7.2f}"
                f"   (substeps {run.substeps}{agreement})"
            )

    reference = run_controlled("full8", vehicle, inputs[1], semi, substeps=16)
    channels = [
        "seat_acc",
        "front_left_travel",
        "front_left_tire_force",
        "front_left_actuator_force",
    ]
    runs = {s: run_controlled("full8", vehicle, inputs[1], semi, substeps=s) for s in (1, 2, 4, 8)}

    def rms(x: np.ndarray) -> float:
        return float(np.sqrt(np.mean(x**2)))

    for title, measure in (
        ("error of the RMS value, rms(run) / rms(ref) - 1", lambda a, b: rms(a) / rms(b) - 1.0),
        ("relative RMS error, rms(run - ref) / rms(ref)", lambda a, b: rms(a - b) / rms(b)),
    ):
        print(f"\non/off skyhook, 1 realisation, against the h = dt/16 reference: {title}")
        print("h [ms]  " + "  ".join(f"{c:>26}" for c in channels))
        for substeps, run in runs.items():
            errors = [
                measure(
                    run.values[run.channels.index(c)], reference.values[reference.channels.index(c)]
                )
                for c in channels
            ]
            print(f"{dt / substeps * 1e3:6.3f}  " + "  ".join(f"{e:>+26.2e}" for e in errors))


if __name__ == "__main__":
    main()
