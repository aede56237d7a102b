"""The benchmarks' command lines (what they measure is timed by running them, not here)."""

from __future__ import annotations

import importlib.util
import pathlib
import sys

import numpy as np
import pytest

BENCHMARKS = pathlib.Path(__file__).parents[1] / "benchmarks"


def load(name: str):
    """The benchmark script ``benchmarks/<name>.py`` as a module (not run)."""
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        # all within the start-up transient: the Monte Carlo RMS had been NaN
        (["--duration", "2"], "--duration must exceed"),
        (["--duration", "4"], "--duration must exceed"),  # 1 s after it at the least
        # no standard error from one realisation: NaN
        (["--realizations", "1"], "needs --realizations >= 2"),
        # more lsim calls than realisations: an IndexError
        (["--lsim-calls", "3"], "needs --realizations >= 2"),
    ],
)
def test_simulate_benchmark_refuses_runs_it_cannot_report(argv, message, monkeypatch, capsys):
    bench = load("bench_simulate")
    # A run the benchmark takes (4.5 s: 1.5 s after the transient), so each case is refused
    # for its own option (the base had been --duration 4, itself refused: the realisation
    # and lsim-call cases passed without their check)
    small = ["--realizations", "2", "--runs", "1", "--lsim-calls", "1", "--duration", "4.5"]
    monkeypatch.setattr(sys, "argv", ["bench_simulate.py", *small, *argv])
    with pytest.raises(SystemExit) as exit_info:
        bench.main()
    assert exit_info.value.code == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize(
    "name", ["bench_control", "bench_decouple", "bench_metrics", "bench_rig", "bench_road"]
)
def test_benchmarks_without_options_refuse_arguments(name, monkeypatch, capsys):
    # They had ignored their arguments: "--realizations 64" ran the full-size benchmark.
    bench = load(name)
    monkeypatch.setattr(sys, "argv", [f"{name}.py", "--realizations", "64"])
    with pytest.raises(SystemExit) as exit_info:
        bench.main()
    assert exit_info.value.code == 2
    assert "unrecognized arguments: --realizations 64" in capsys.readouterr().err


def test_metrics_benchmark_checks_each_result_against_its_baseline():
    # Not timed here: a small batch (4 records of 3 s, longer than Wk's 2.5 s lowest period)
    # only to see that every timed pair is compared. It had printed no agreement, and a_w had
    # no scipy baseline (only a loop of its own call).
    rows = load("bench_metrics").compare(realisations=4, duration=3.0, repeats=1)
    timed = [row for row in rows if row[2] is not None]
    assert {label for *_, label in timed} >= {
        "loop of the same call per realisation",
        "scipy.signal.sosfilt on the batch",
        "scipy.signal.welch on the batch",
    }
    # The same filter, start and sums in another order: rounding only (1e-16 relative seen).
    assert all(difference < 1e-12 for _, _, _, difference, _ in timed), timed


def test_control_benchmark_checks_the_stepper_against_the_linear_route():
    # The benchmark times the RK4 stepper against the exact linear route on the same law
    # and had not compared their results. 2 s of its road here, not timed.
    from ridecast.control import Actuator, Skyhook, run_controlled
    from ridecast.road import iso8608_profiles, wheel_inputs
    from ridecast.vehicle import load_vehicle

    bench = load("bench_control")
    vehicle = load_vehicle("wu2020")
    profile = iso8608_profiles(
        "C", 40.0 + vehicle.wheelbase + 0.04, 0.02, seed=1, track_width=vehicle.track_width
    )
    inputs = wheel_inputs(profile, vehicle, 20.0, 2.0, 0.001)
    exact = run_controlled("full8", vehicle, inputs, Skyhook(c_sky=2500.0))
    law = Skyhook(c_sky=2500.0, actuator=Actuator(f_max=1e9))
    rk4 = run_controlled("full8", vehicle, inputs, law)
    # RK4 at h = 1 ms (|lambda| h <= 0.5) on a smooth law against the exact answer: 1.1e-6
    # of a channel's peak seen; 1e-4 leaves room for another BLAS, and stays far below what
    # another law gives (next).
    assert bench.difference_to(rk4, exact) < 1e-4
    # A different law gives a difference the check sees (passive damping left alone)
    other = run_controlled("full8", vehicle, inputs, Skyhook(c_sky=1500.0))
    assert bench.difference_to(other, exact) > 1e-2


def test_road_benchmark_extrapolates_roadprofile_as_its_loop_costs():
    # roadprofile loops over L/dx points, each a sum of L/(2 dx) cosines: a L + b L^2.
    # Timings of exactly that cost give its value at 10 km (the benchmark had scaled the
    # 400 m timing as L^2: a linear part of a = 1e-3 s/m would be counted 25 times too much).
    bench = load("bench_road")

    def cost(length):
        return 1e-3 * length + 7e-6 * length**2

    lengths = (200.0, 400.0)
    estimate = bench.extrapolate(lengths, [cost(length) for length in lengths], 10_000.0)
    assert estimate == pytest.approx(cost(10_000.0), rel=1e-12)  # rounding only
    # A pure L^2 cost stays L^2; noise that makes the fit's linear part negative is held at 0
    assert bench.extrapolate(lengths, [0.5, 2.0], 800.0) == pytest.approx(8.0, rel=1e-12)
    assert bench.extrapolate(lengths, [0.5, 2.5], 800.0) == pytest.approx(10.0, rel=1e-12)


def test_simulate_benchmark_recursion_baseline_is_lsim():
    # The batched baseline must solve lsim's problem: a random stable system (5 states, 2
    # inputs, 3 outputs, 4 realisations of 200 steps) against scipy.signal.lsim per
    # realisation, from the same start state.
    from scipy import signal

    bench = load("bench_simulate")
    rng = np.random.default_rng(5)
    a = rng.normal(size=(5, 5))
    a -= (np.max(np.linalg.eigvals(a).real) + 1.0) * np.eye(5)  # eigenvalues <= -1 1/s
    b, c, d = rng.normal(size=(5, 2)), rng.normal(size=(3, 5)), rng.normal(size=(3, 2))
    dt, u = 0.01, rng.normal(size=(4, 2, 200))
    x0 = rng.normal(size=(5, 4))
    y = bench.batched_recursion((a, b, c, d), u, x0, dt)
    time = np.arange(200) * dt
    for r in range(4):
        _, expected, _ = signal.lsim((a, b, c, d), u[r].T, time, x0[:, r])
        # The same matrix exponential and recursion, summed in another order: rounding only
        # (1e-15 of the peak seen).
        np.testing.assert_allclose(y[:, :, r], expected, rtol=0, atol=1e-12 * abs(expected).max())


def test_road_benchmark_compares_all_four_tracks_of_its_roads():
    # Its "same roads" had compared the left track only: a batch whose right or lateral
    # tracks differ from the one-road calls passed.
    import dataclasses

    from ridecast.road import iso8608_profile, iso8608_profiles

    bench = load("bench_road")
    options = dict(track_width=1.6, lateral_class="A")
    batch = iso8608_profiles("C", 20.0, 0.02, realizations=3, seed=3, **options)
    rng = np.random.default_rng(3)
    singles = [iso8608_profile("C", 20.0, 0.02, seed=rng, **options) for _ in range(2)]
    assert bench.same_roads(batch, singles)
    for track in ("right", "left_lateral", "right_lateral"):
        changed = getattr(singles[1], track).copy()
        changed[5] += 1e-9  # one sample, a nanometre
        other = dataclasses.replace(singles[1], **{track: changed})
        assert not bench.same_roads(batch, [singles[0], other]), track
