"""Benchmark: batched exact-FOH simulation vs a loop of scipy.signal.lsim; frequency-domain RMS
vs Monte Carlo.

Run: ``python benchmarks/bench_simulate.py [--realizations 1000] [--lsim-calls 5] [--runs 3]``.

1. 1000 realisations of the 14-DOF car (preset wu2020, class C road, lateral class A) for
   10 s at 1 kHz (10 001 samples, 16 inputs, 28 states, 30 channels) with
   ``ridecast.simulate.simulate`` against ``scipy.signal.lsim`` (default first-order hold)
   on the same state space, from the same initial state (at rest on the road at t = 0).
   lsim is timed on a few realisations and extrapolated to all of them (printed as such);
   medians are compared with medians.
   Then 4 channels (heave, pitch, roll, seat; against lsim on the same 4-output system, each
   result checked against lsim's). A second baseline, what a user who knows numpy would
   write for a batch: the same FOH recursion (``batched_recursion``: the discretisation
   lsim uses, then one product per time step for all realisations at once, all channels),
   timed whole (its input transpose and start states included) and checked against
   ``simulate``. ``simulate`` runs on one thread per CPU, lsim and the recursion as numpy
   runs them (one realisation per lsim call). Two parts of a batched run are measured alone
   in the same run, as the bounds they put on the ratio: its block products on the same
   threads with no data moved in or out (the arithmetic), and allocating and writing its
   2.4 GB output array once with no arithmetic, on fresh memory and on memory the process
   used before.
2. Output RMS from the road PSD (``ridecast.frequency.output_rms``) against the Monte Carlo
   RMS of the same 1000 runs (after a 3 s start-up transient): time and agreement, with the
   Monte Carlo standard error.
"""

from __future__ import annotations

import argparse
import os
import threading
import time

import numpy as np
import scipy.linalg
from scipy import signal

from ridecast import models, road
from ridecast.frequency import output_rms
from ridecast.simulate import (
    BLOCK_STEPS,
    MIN_REALIZATIONS_PER_THREAD,
    _input_map,
    discretize,
    lifted_system,
    simulate,
    single_threaded_blas,
    static_state,
)
from ridecast.vehicle import load_vehicle

#: Start-up transient left out of the Monte Carlo RMS. [s]
TRANSIENT = 3.0


def write_alone(shape: tuple[int, ...], threads: int) -> float:
    """Seconds to allocate an array of ``shape`` and write it once, split between threads
    along the last axis as ``simulate`` splits its realisations (no arithmetic)."""
    t0 = time.perf_counter()
    scratch = np.empty(shape)
    edges = np.linspace(0, shape[-1], threads + 1).round().astype(int)

    def fill(i: int) -> None:
        scratch[..., edges[i] : edges[i + 1]] = 1.0

    workers = [threading.Thread(target=fill, args=(i,)) for i in range(threads)]
    for worker in workers:
        worker.start()
    for worker in workers:
        worker.join()
    return time.perf_counter() - t0


def products_alone(
    model, channels: list[str] | None, count: int, n_time: int, threads: int
) -> float:
    """Seconds for the block products ``simulate`` runs for ``channels`` (``n_time`` steps of
    ``count`` realisations on ``threads`` threads), on each thread's cache-sized buffer,
    with no inputs transposed in and no outputs copied out: the arithmetic alone."""
    ss = model.state_space()
    mapping, _ = _input_map(model, True)
    rows = range(len(ss.outputs)) if channels is None else [ss.outputs.index(c) for c in channels]
    disc = discretize(ss.A, ss.B @ mapping, 1e-3)
    lifted, steps, used = lifted_system(disc, ss.C[rows], (ss.D @ mapping)[rows])
    head, n = steps * len(rows), ss.A.shape[0]
    blocks = BLOCK_STEPS // steps
    buffers = []
    for seed in range(threads):  # made before the clock starts, one generator each
        z = np.zeros((blocks + 1, head + n + steps * used.size, count // threads))
        z[:, head + n :] = np.random.default_rng(seed).uniform(-0.01, 0.01, z[:, head + n :].shape)
        buffers.append(z)

    def run(z: np.ndarray) -> None:
        for _ in range(0, n_time, blocks * steps):
            for b in range(blocks):
                np.matmul(lifted, z[b, head:], out=z[b + 1, : head + n])
            z[0, head : head + n] = z[blocks, head : head + n]

    with single_threaded_blas():
        workers = [threading.Thread(target=run, args=(z,)) for z in buffers]
        t0 = time.perf_counter()
        for worker in workers:
            worker.start()
        for worker in workers:
            worker.join()
    return time.perf_counter() - t0


def batched_recursion(
    system: tuple[np.ndarray, ...], u: np.ndarray, x0: np.ndarray, dt: float
) -> np.ndarray:
    """The baseline a user who knows numpy writes for a batch: lsim's exact FOH
    discretisation (one matrix exponential), then x[k+1] = Phi x[k] + (G1 - G2) u[k] +
    G2 u[k+1] and y[k] = C x[k] + D u[k], one product per time step for all realisations.

    system: (A, B, C, D); u: (R, m, n_t) inputs; x0: (n, R) start states; dt [s].
    Returns y as (n_t, q, R)."""
    A, B, C, D = system
    n, m = B.shape
    augmented = np.zeros((n + 2 * m, n + 2 * m))
    augmented[:n, :n] = A * dt
    augmented[:n, n : n + m] = B * dt
    augmented[n : n + m, n + m :] = np.eye(m)
    exponential = scipy.linalg.expm(augmented)
    phi, g1, g2 = exponential[:n, :n], exponential[:n, n : n + m], exponential[:n, n + m :]
    step = np.hstack([phi, g1 - g2, g2])  # [x; u_k; u_k+1] -> x_k+1
    output = np.hstack([C, D])  # [x; u_k] -> y_k
    inputs = np.ascontiguousarray(u.transpose(2, 1, 0))  # (n_t, m, R)
    y = np.empty((inputs.shape[0], C.shape[0], u.shape[0]))
    z = np.empty((n + 2 * m, u.shape[0]))
    z[:n] = x0
    for k in range(inputs.shape[0]):
        z[n : n + m] = inputs[k]
        np.matmul(output, z[: n + m], out=y[k])
        if k + 1 < inputs.shape[0]:
            z[n + m :] = inputs[k + 1]
            z[:n] = step @ z
    return y


def time_recursion(
    model, u_all: np.ndarray, values: np.ndarray, dt: float, runs: int
) -> tuple[list[float], float]:
    """Seconds of ``runs`` runs of :func:`batched_recursion` on ``model``'s state space,
    all channels, timed whole (the start states and its input transpose are in its timing,
    as simulate's are in simulate's; ``u_all`` (R, m, n_t), made for lsim, is not), and its
    largest difference to ``values`` (R, channel, n_t), relative to each channel's peak."""
    ss = model.state_space()
    n_road = len(model.road_inputs)
    ours = values.transpose(2, 1, 0)  # (n_t, channel, realisation), a view
    times, worst = [], 0.0
    for _ in range(runs):
        t0 = time.perf_counter()
        start = np.stack([static_state(model, u[:n_road, 0]) for u in u_all], axis=1)
        y = batched_recursion((ss.A, ss.B, ss.C, ss.D), u_all, start, dt)
        times.append(time.perf_counter() - t0)
        peak, difference = np.zeros(ours.shape[1:]), np.zeros(ours.shape[1:])
        for k0 in range(0, ours.shape[0], 1000):  # a slice at a time: no 2.4 GB temporary
            np.maximum(peak, np.abs(ours[k0 : k0 + 1000]).max(axis=0), out=peak)
            change = np.abs(y[k0 : k0 + 1000] - ours[k0 : k0 + 1000]).max(axis=0)
            np.maximum(difference, change, out=difference)
        worst = max(worst, float(np.max(difference / peak)))
        del y
    return times, worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--realizations", type=int, default=1000)
    parser.add_argument("--lsim-calls", type=int, default=5)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--duration", type=float, default=10.0)
    args = parser.parse_args()
    # The Monte Carlo RMS drops the start-up transient and needs two realisations for its
    # standard error (shorter or single runs had printed NaN for every channel); lsim is
    # called on the first --lsim-calls realisations.
    if args.realizations < 2 or args.runs < 1 or not 1 <= args.lsim_calls <= args.realizations:
        parser.error("needs --realizations >= 2, --runs >= 1, 1 <= --lsim-calls <= --realizations")
    if not args.duration > TRANSIENT + 1.0:
        parser.error(f"--duration must exceed the {TRANSIENT:g} s start-up transient by 1 s")
    count, duration, dt, speed = args.realizations, args.duration, 1e-3, 20.0

    vehicle = load_vehicle("wu2020")
    model = models.build(vehicle, "full14")
    ss = model.state_space()
    print(
        f"model full14 (wu2020): {ss.A.shape[0]} states, {ss.B.shape[1]} inputs, "
        f"{ss.C.shape[0]} channels; {count} realisations x {duration:g} s at 1 kHz; "
        f"{os.cpu_count()} CPUs"
    )

    t0 = time.perf_counter()
    length = speed * duration + vehicle.wheelbase + speed * dt
    profiles = road.iso8608_profiles(
        "C",
        length,
        speed * dt,
        realizations=count,
        track_width=vehicle.track_width,
        seed=2020,
        lateral_class="A",
    )
    inputs = road.wheel_inputs(profiles, vehicle, speed, duration, dt)
    print(f"road generation + wheel inputs: {time.perf_counter() - t0:.2f} s (not timed below)")

    # The first run writes its 2.4 GB into memory this process never used (the first touch of
    # fresh memory is slow in a virtual machine); later runs, each after the previous result
    # is freed, into memory the process used before.
    subset = ["heave_acc", "pitch_acc", "roll_acc", "seat_acc"]
    rows = [model.channels.index(c) for c in subset]
    times, times_few = [], []
    for _ in range(args.runs):
        response = None
        t0 = time.perf_counter()
        response = simulate(model, inputs)
        times.append(time.perf_counter() - t0)
    for _ in range(args.runs):
        t0 = time.perf_counter()
        few = simulate(model, inputs, channels=subset)
        times_few.append(time.perf_counter() - t0)
    print(
        f"ridecast simulate, {count} realisations, all {len(model.channels)} channels: "
        + ", ".join(f"{t:.3f}" for t in times)
        + " s (the first on fresh memory)"
    )
    print(f"  only {len(subset)} channels: " + ", ".join(f"{t:.3f}" for t in times_few) + " s")

    # The threads simulate() runs (its default: one per CPU, at least 64 realisations each).
    threads = max(1, min(os.cpu_count() or 1, count // MIN_REALIZATIONS_PER_THREAD))
    n_time = len(inputs.time)
    floor = [write_alone(response.values.shape, threads) for _ in range(2)]
    print(
        f"  memory alone: a {response.values.nbytes / 1e9:.1f} GB array allocated and written "
        f"once by {threads} threads, no arithmetic: {floor[0]:.3f} s (fresh memory), "
        f"{floor[1]:.3f} s (used before)"
    )
    arithmetic = {
        key: min(products_alone(model, selection, count, n_time, threads) for _ in range(2))
        for key, selection in (("all", None), ("few", subset))
    }
    print(
        f"  arithmetic alone: the same block products on {threads} threads, no inputs moved "
        f"in, no outputs out: all channels {arithmetic['all']:.3f} s, {len(subset)} channels "
        f"{arithmetic['few']:.3f} s (best of 2)"
    )

    # scipy.signal.lsim, one realisation per call, the same 16 inputs (vertical, lateral,
    # and their velocities) on the same (A, B, C, D), from the same state at rest on the
    # road; calls with all outputs and with the 4 outputs interleaved (lsim's cost is its
    # state loop, whatever the outputs).
    u_all = np.concatenate(
        [inputs.vertical, inputs.lateral, inputs.vertical_velocity, inputs.lateral_velocity],
        axis=1,
    )
    n_road = len(model.road_inputs)
    per_call = {"all": [], "few": []}
    worst = {"all": 0.0, "few": 0.0}
    for r in range(args.lsim_calls):
        x0 = static_state(model, u_all[r, :n_road, 0])
        for key, selection, result in (
            ("all", list(range(len(model.channels))), response),
            ("few", rows, few),
        ):
            system = (ss.A, ss.B, ss.C[selection], ss.D[selection])
            t0 = time.perf_counter()
            _, y, _ = signal.lsim(system, u_all[r].T, inputs.time, x0)
            per_call[key].append(time.perf_counter() - t0)
            y = y.reshape(len(inputs.time), len(selection)).T
            scale = np.abs(y).max(axis=1)
            difference = np.abs(y - result.values[r]).max(axis=1) / scale
            worst[key] = max(worst[key], float(difference.max()))
    lsim_all = float(np.median(per_call["all"])) * count
    lsim_few = float(np.median(per_call["few"])) * count
    print(
        f"scipy.signal.lsim, ms per realisation over {args.lsim_calls} calls (median; range): "
        f"all outputs {np.median(per_call['all']) * 1e3:.1f} "
        f"({min(per_call['all']) * 1e3:.0f}-{max(per_call['all']) * 1e3:.0f}), "
        f"{len(subset)} outputs {np.median(per_call['few']) * 1e3:.1f} "
        f"({min(per_call['few']) * 1e3:.0f}-{max(per_call['few']) * 1e3:.0f}); "
        f"x {count} realisations: {lsim_all:.1f} s, {lsim_few:.1f} s"
    )
    print(
        "largest difference to lsim, relative to each channel's peak: "
        f"all channels {worst['all']:.1e}, {len(subset)} channels {worst['few']:.1e}"
    )

    times_recursion, worst_recursion = time_recursion(model, u_all, response.values, dt, args.runs)
    recursion = float(np.median(times_recursion))
    print(
        "batched numpy recursion (lsim's discretisation, one product per step for all "
        "realisations), all channels: "
        + ", ".join(f"{t:.3f}" for t in times_recursion)
        + f" s; largest difference to simulate {worst_recursion:.1e} of a channel's peak"
    )

    batched, batched_few = float(np.median(times)), float(np.median(times_few))
    print(
        f"\nSPEED-UP vs the lsim loop (target >= 200x), median against median (simulate on "
        f"{threads} threads, lsim one realisation per call):"
    )
    print(
        f"  all {len(model.channels)} channels: {batched:.3f} s vs {lsim_all:.1f} s: "
        f"{lsim_all / batched:.0f}x; the products alone would allow at most "
        f"{lsim_all / arithmetic['all']:.0f}x, writing the {response.values.nbytes / 1e9:.1f} "
        f"GB alone at most {lsim_all / min(floor):.0f}x"
    )
    print(
        f"  {len(subset)} channels ({', '.join(subset)}): {batched_few:.3f} s vs "
        f"{lsim_few:.1f} s: {lsim_few / batched_few:.0f}x; the products alone would allow at "
        f"most {lsim_few / arithmetic['few']:.0f}x"
    )

    print(
        f"  vs the batched numpy recursion, all {len(model.channels)} channels: {batched:.3f} s "
        f"vs {recursion:.3f} s: {recursion / batched:.1f}x"
    )

    # Frequency-domain RMS vs Monte Carlo.
    t0 = time.perf_counter()
    expected = output_rms(model, "C", speed, lateral="A")
    frequency_time = time.perf_counter() - t0
    kept = response.time >= TRANSIENT
    print(
        f"\nfrequency-domain RMS (all {len(expected)} channels): {frequency_time * 1e3:.0f} ms; "
        f"Monte Carlo: {batched:.2f} s -> {batched / frequency_time:.0f}x faster"
    )
    print(f"{'channel':<32} {'FD rms':>11} {'MC rms':>11} {'MC/FD-1':>9} {'MC s.e.':>8}")
    z_scores = []
    for channel in model.channels:
        mean_square = np.mean(response[channel][:, kept] ** 2, axis=1)
        estimate = float(np.sqrt(mean_square.mean()))
        error = float(mean_square.std(ddof=1) / np.sqrt(count) / mean_square.mean() / 2)
        z_scores.append((estimate / expected[channel] - 1) / error)
        print(
            f"{channel:<32} {expected[channel]:11.5g} {estimate:11.5g} "
            f"{estimate / expected[channel] - 1:+9.4f} {error:8.4f}"
        )
    print(f"largest |MC/FD - 1| / s.e. over channels: {np.max(np.abs(z_scores)):.2f}")


if __name__ == "__main__":
    main()
