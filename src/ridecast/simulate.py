"""Time response of linear ride models: exact discretisation, batched over road realisations.

The model ``x' = A x + B u, y = C x + D u`` (:meth:`ridecast.models.LinearModel.state_space`)
is discretised exactly for inputs that are linear between samples (**first-order hold**,
FOH; Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed., Sec. 6.3.2).
With the time step h and the matrix exponential of the augmented matrix

    expm([[A h, B h, 0], [0, 0, I], [0, 0, 0]]) = [[Phi, Gamma_1, Gamma_2], [0, I, I], [0, 0, I]]

the states at the samples obey, without approximation,

    x[k+1] = Phi x[k] + (Gamma_1 - Gamma_2) u[k] + Gamma_2 u[k+1]

(the same formula as ``scipy.signal.lsim``'s default). The recursion is run on
xi[k] = x[k] - Gamma_2 u[k], which takes one input sample per step:

    xi[k+1] = Phi xi[k] + (Phi Gamma_2 + Gamma_1 - Gamma_2) u[k]
    y[k]    = C xi[k] + (C Gamma_2 + D) u[k].

Accuracy
--------
For an input that *is* piecewise linear between the samples the result is exact to rounding
(relative error ~1e-12; the matrix exponential is accurate to a few units of 1e-16 in norm).
For a smooth input the only error is that of its linear interpolation, so it falls as dt^2
(measured order 2.0 in ``tests/test_simulate.py``; the zero-order-hold variant,
``hold="zoh"``, falls as dt^1). Road inputs from :func:`ridecast.road.wheel_inputs` are the
linear interpolant of the profile, so with ``v dt`` equal to the profile spacing (or a divisor
of it) the displacement input is reproduced exactly. The road velocities (the tyre damping's
input) are taken between samples as the slope of the held displacement (``rates`` of
:func:`discretize`), which keeps the pair consistent: exact for such a road, where holding
the velocity samples linearly as well (``scipy.signal.lsim`` on the same matrices) leads the
velocity by half a step, a first-order error (full8 with c_t = 300 N s/m: 0.45-0.67 % of
heave_acc at dt = 1 ms, by road realisation).

Batching
--------
Inputs carry leading realisation axes, ``u`` of shape (..., n_inputs, n_time). All
realisations step together, states x realisations as a wide matrix, and B steps at a time
(the lifted system, :func:`lifted_matrix`): one product per block

    [y[k..k+B-1]; xi[k+B]] = L @ [xi[k]; u[k..k+B-1]],   L: (B q + n) x (n + B p),

so the serial recursion runs every B steps and the products are large enough to run near
the processor's speed. B is chosen for the channel count (:func:`block_steps`: full14 with
30 channels B = 4, 4 channels B = 8, no channels B = 32). Inputs that drive nothing (the
road velocities of a car without tyre damping) are left out. Inputs are transposed into
place and outputs copied out a chunk of steps at a time. The realisations are split between
worker threads (each BLAS call releases the GIL), BLAS being limited to one thread meanwhile
(``threadpoolctl`` when installed, else OpenBLAS's own ``set_num_threads`` found in numpy's
bundled library; without either the threads still give the same result). The grouping of
the products changes only the rounding (~1e-14 of each channel's peak against
``scipy.signal.lsim``; a system with a free mode is stepped with B = 1, see
:func:`block_steps`). A state that stops being finite (a NaN input, an unstable system)
raises :class:`NonFiniteResponse`, an :class:`~ridecast.errors.InputError`.
``benchmarks/bench_simulate.py`` measures it against a loop of ``scipy.signal.lsim``.

Initial state: at rest in static equilibrium on the road heights at t = 0
(:func:`static_state`: q = K^-1 K_u u(0), q' = 0; coordinates are measured from the static
equilibrium on a flat road), unless ``initial_state`` is given; :func:`lsim_foh` starts from
x = 0 unless ``x0`` is given.
"""

from __future__ import annotations

import contextlib
import ctypes
import glob
import json
import math
import numbers
import os
import re
import threading
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from ridecast.checks import TIME_STEP_TOLERANCE, real_array, uneven_step
from ridecast.errors import ChannelError, InputError, RidecastWarning, user_stacklevel

if TYPE_CHECKING:
    import xarray

HOLDS = ("foh", "zoh")

#: Time steps per chunk of the batched recursion (the inputs are transposed into place and the
#: outputs copied out a chunk at a time; longer chunks read longer contiguous runs of each input).
BLOCK_STEPS = 128

#: Fewest realisations given to one worker thread.
MIN_REALIZATIONS_PER_THREAD = 64


# --------------------------------------------------------------------------------------------
# Discretisation


@dataclass(frozen=True)
class Discretization:
    """Exact discretisation of x' = A x + B u at step ``dt`` for a held input.

    ``x[k+1] = transition x[k] + input_now u[k] + input_next u[k+1]``; for a zero-order hold
    ``input_next`` is zero. [state units per input unit]
    """

    transition: NDArray[np.float64]
    input_now: NDArray[np.float64]
    input_next: NDArray[np.float64]
    dt: float
    hold: str


def discretize(
    A: ArrayLike,
    B: ArrayLike,
    dt: float,
    hold: str = "foh",
    rates: Sequence[tuple[int, int]] = (),
) -> Discretization:
    """Exact discretisation of ``x' = A x + B u`` for an input held between samples.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix. [1/s]
    B : array_like, shape (n, p)
        Input matrix.
    dt : float
        Time step h. [s]
    hold : {"foh", "zoh"}
        ``"foh"``: the input is linear between samples (first-order hold, triangle hold);
        ``"zoh"``: constant over each step at its value at the step's start.
    rates : sequence of (rate, value) input indices, optional
        Input ``rate`` is the time derivative of input ``value`` (a road velocity and its
        road height). Under the first-order hold it is taken between samples as the slope of
        ``value``'s hold, (u_value[k+1] - u_value[k]) / h, which keeps the pair consistent:
        the response is exact for a piecewise-linear ``value`` whatever the ``rate``
        samples (held linearly themselves, a velocity that is constant over each step, as a
        piecewise-linear road's is, would lead by half a step: a first-order error). The
        ``rate`` samples then reach only the outputs' direct term (D). Ignored for ZOH.

    Returns
    -------
    Discretization
        Phi = e^{A h}; FOH: Gamma_1 = int_0^h e^{A s} ds B, Gamma_2 = (1/h) int_0^h e^{A s}
        (h - s) ds B, ``input_now`` = Gamma_1 - Gamma_2, ``input_next`` = Gamma_2, all from one
        matrix exponential of the augmented matrix (module docstring); a ``rate`` column's
        Gamma_1 / h moves to its ``value`` column (minus now, plus next).
    """
    a = real_array(A, "A")
    b = real_array(B, "B")
    if b.ndim == 1:
        b = b[:, None]
    if b.ndim != 2 or a.shape != (b.shape[0], b.shape[0]):
        raise InputError(f"A {a.shape} and B {b.shape}: A must be square with B's row count")
    n, p = b.shape
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise InputError("A, B: contain NaN or infinite values")
    dt = _check_dt(dt)
    if hold not in HOLDS:
        raise InputError(f"hold = {hold!r}: must be one of {', '.join(HOLDS)}")
    for pair in rates:
        try:
            rate, value = (int(i) for i in pair)
        except (TypeError, ValueError):
            raise InputError(f"rates: {pair!r} must be a pair (rate, value) of inputs") from None
        if not (0 <= rate < p and 0 <= value < p and rate != value):
            raise InputError(f"rates: ({rate}, {value}) must be two different inputs of {p}")
    if hold == "zoh":
        augmented = np.zeros((n + p, n + p))
        augmented[:n, :n] = a * dt
        augmented[:n, n:] = b * dt
        exponential = scipy.linalg.expm(augmented)
        return Discretization(exponential[:n, :n], exponential[:n, n:], np.zeros((n, p)), dt, hold)
    augmented = np.zeros((n + 2 * p, n + 2 * p))
    augmented[:n, :n] = a * dt
    augmented[:n, n : n + p] = b * dt
    augmented[n : n + p, n + p :] = np.eye(p)
    exponential = scipy.linalg.expm(augmented)
    phi = exponential[:n, :n]
    gamma_1 = exponential[:n, n : n + p]
    gamma_2 = exponential[:n, n + p :]
    now, following = gamma_1 - gamma_2, gamma_2.copy()
    for rate, value in rates:
        now[:, value] -= gamma_1[:, rate] / dt
        following[:, value] += gamma_1[:, rate] / dt
        now[:, rate] = 0.0
        following[:, rate] = 0.0
    return Discretization(phi, now, following, dt, hold)


def _check_dt(dt: float) -> float:
    try:
        value = float(dt)
    except (TypeError, ValueError):
        raise InputError(f"dt = {dt!r}: must be a number [s]") from None
    if not math.isfinite(value) or value <= 0.0:
        raise InputError(f"dt = {dt!r}: must be positive [s]")
    return value


# --------------------------------------------------------------------------------------------
# BLAS threads


def _openblas_setter() -> tuple[Callable[[int], Any], Callable[[], int]] | None:
    """numpy's bundled OpenBLAS set/get_num_threads, or None."""
    folder = os.path.join(os.path.dirname(os.path.dirname(np.__file__)), "numpy.libs")
    for path in sorted(glob.glob(os.path.join(folder, "*openblas*"))):
        try:
            library = ctypes.CDLL(path)
        except OSError:  # pragma: no cover - depends on the installation
            continue
        for prefix in ("scipy_openblas", "openblas"):
            for suffix in ("64_", ""):
                setter = getattr(library, f"{prefix}_set_num_threads{suffix}", None)
                getter = getattr(library, f"{prefix}_get_num_threads{suffix}", None)
                if setter is not None and getter is not None:
                    return setter, getter
    return None  # pragma: no cover - depends on the installation


_BLAS_LOCK = threading.Lock()


@contextlib.contextmanager
def single_threaded_blas() -> Iterator[None]:
    """Limit BLAS to one thread inside the block (threadpoolctl, else OpenBLAS directly)."""
    with _BLAS_LOCK:
        try:
            import threadpoolctl
        except ImportError:
            threadpoolctl = None
        if threadpoolctl is not None:  # pragma: no cover - not installed here
            with threadpoolctl.threadpool_limits(limits=1, user_api="blas"):
                yield
            return
        functions = _openblas_setter()
        if functions is None:  # pragma: no cover - depends on the installation
            yield
            return
        setter, getter = functions
        previous = int(getter())
        setter(1)
        try:
            yield
        finally:
            setter(previous)


# --------------------------------------------------------------------------------------------
# The batched recursion


class NonFiniteResponse(InputError):
    """The state of the recursion is no longer finite (a non-finite input, or an unstable
    system whose response overflowed)."""


#: Realisations per piece of the blocked transposes of the inputs (cache-sized pieces).
TRANSPOSE_PIECE = 256

#: Steps per lifted block that :func:`block_steps` chooses from.
BLOCK_CHOICES = (1, 2, 4, 8, 16, 32)

#: |lambda(Phi) - 1| below this marks a free (undamped, unsprung) mode: B = 1.
FREE_MODE = 1e-9


def block_steps(n_states: int, n_inputs: int, n_outputs: int) -> int:
    """Steps B per lifted block (:func:`lifted_matrix`) for a system of this size.

    One block costs (B q + n)(n + B p) multiply-adds per realisation: per step
    n^2 / B + n p + q n + B q p (+ the q p of the direct term), so few output channels favour
    long blocks (the state recursion shrinks towards the input term n p) and many favour
    short ones (the outputs' lower-triangular Toeplitz part grows as B q p). The count per
    step is weighted by (1 + 1/B), the larger products running faster per operation and
    costing fewer calls (full14, 28 states, 8 inputs, 1000 realisations on this project's
    2-core machine: the fastest were B = 4 for 30 channels, B = 8 for 4, B = 32 for none;
    the weighting is a heuristic fitted there).

    A system with a free (rigid-body) mode, an eigenvalue of Phi within :data:`FREE_MODE`
    of 1, is stepped one step per product instead (by :func:`lsim_foh` and :func:`simulate`):
    powers of Phi formed by products lose the exact balance e^{A h} keeps on such a mode,
    and the free drift's error then grows as t^3 (two free masses at 1 m/s for 1000 s at
    1 kHz: 1.5e-4 m with B = 4, 1e-8 m with B = 1).
    """
    n, p, q = n_states, n_inputs, n_outputs
    return min(BLOCK_CHOICES, key=lambda b: (b * q + n) * (n + b * p) / b * (1 + 1 / b))


def lifted_matrix(
    transition: NDArray, drive: NDArray, output_state: NDArray, output_input: NDArray, steps: int
) -> NDArray[np.float64]:
    """The recursion xi[k+1] = Phi xi[k] + G u[k], y[k] = C xi[k] + D' u[k] over B steps at once.

    ``[y[k], ..., y[k+B-1]; xi[k+B]] = L @ [xi[k]; u[k]; ...; u[k+B-1]]`` with

        y[k+i]   = C Phi^i xi[k] + sum_{j<i} C Phi^(i-1-j) G u[k+j] + D' u[k+i]
        xi[k+B]  = Phi^B xi[k] + sum_{j<B} Phi^(B-1-j) G u[k+j]

    (the block-Toeplitz "lifted" system of the same recursion; exact, the products only
    grouped differently). Output rows are channel-major (row c B + i is channel c at step
    k + i); shape (B q + n, n + B p).
    """
    n, p = drive.shape
    q = output_state.shape[0]
    powers = [np.eye(n)]
    for _ in range(steps):
        powers.append(transition @ powers[-1])
    markov = [output_state @ powers[i] @ drive for i in range(steps - 1)]  # C Phi^i G
    lifted = np.zeros((steps * q + n, n + steps * p))
    outputs = lifted[: steps * q].reshape(q, steps, n + steps * p)
    for i in range(steps):
        outputs[:, i, :n] = output_state @ powers[i]
        for j in range(i):
            outputs[:, i, n + j * p : n + (j + 1) * p] = markov[i - 1 - j]
        outputs[:, i, n + i * p : n + (i + 1) * p] = output_input
    lifted[steps * q :, :n] = powers[steps]
    for j in range(steps):
        lifted[steps * q :, n + j * p : n + (j + 1) * p] = powers[steps - 1 - j] @ drive
    return lifted


def lifted_system(disc: Discretization, C: NDArray, D: NDArray) -> tuple[NDArray, int, NDArray]:
    """The lifted matrix (:func:`lifted_matrix`) the batched recursion runs for y = C x + D u.

    Returns the matrix, its steps per block (:func:`block_steps`; 1 for a system with a free
    mode) and the indices of the inputs it takes: inputs that drive neither the states nor
    the outputs (e.g. the road velocities of a car without tyre damping) are left out,
    which is exact and up to a third less work.
    """
    phi, gamma_now, gamma_next = disc.transition, disc.input_now, disc.input_next
    drive = phi @ gamma_next + gamma_now
    output_input = C @ gamma_next + D
    used = np.flatnonzero(np.any(drive != 0, axis=0) | np.any(output_input != 0, axis=0))
    drive, output_input = drive[:, used], output_input[:, used]
    steps = block_steps(phi.shape[0], used.size, C.shape[0])
    if np.any(np.abs(np.linalg.eigvals(phi) - 1.0) < FREE_MODE):
        steps = 1  # a free mode: one step per product (see block_steps)
    return lifted_matrix(phi, drive, C, output_input, steps), steps, used


def _run_chunk(
    lifted: NDArray,
    steps_per_block: int,
    n_states: int,
    inputs: Sequence[tuple[NDArray, int]],
    xi0: NDArray,
    out: NDArray,
    start: int,
    stop: int,
    progress: Callable[[float], Any] | None,
) -> None:
    """Realisations ``start:stop`` of the flattened batch, for all time (see module doc).

    Buffer ``z`` of layout (block, row, realisation), a block's rows being [y (B q, written);
    xi[k] (n); u[k..k+B-1] (B p)]: the input samples of BLOCK_STEPS steps are transposed
    into the input rows (a cache-sized piece at a time), then per block one wide product
    L @ z[b, B q:] writes block b + 1's outputs and state, and the chunk's outputs are
    copied to ``out`` (channel, time, realisation). The outputs of steps past the end are
    dropped.
    """
    n_time = out.shape[1]
    n_outputs = out.shape[0]
    steps, n, p = steps_per_block, n_states, len(inputs)
    head = steps * n_outputs
    count = stop - start
    blocks_per_chunk = max(1, min(BLOCK_STEPS, n_time) // steps)
    z = np.zeros((blocks_per_chunk + 1, head + n + steps * p, count))
    z[0, head : head + n] = xi0[start:stop].T
    for k0 in range(0, n_time, blocks_per_chunk * steps):
        k1 = min(n_time, k0 + blocks_per_chunk * steps)
        blocks = -(-(k1 - k0) // steps)
        full = (k1 - k0) // steps
        # Steps past the end of the last block keep the previous chunk's inputs (or zeros):
        # they reach only outputs that are dropped (each output depends on earlier inputs).
        u = z[:blocks, head + n :].reshape(blocks, steps, p, count)
        for column, (array, i) in enumerate(inputs):
            for r0 in range(0, count, TRANSPOSE_PIECE):
                r1 = min(count, r0 + TRANSPOSE_PIECE)
                piece = array[start + r0 : start + r1, i, k0:k1].T  # (steps, realisations)
                u[:full, :, column, r0:r1] = piece[: full * steps].reshape(full, steps, r1 - r0)
                if full < blocks:
                    u[full, : k1 - k0 - full * steps, column, r0:r1] = piece[full * steps :]
        with np.errstate(over="ignore", invalid="ignore"):  # checked just below
            for b in range(blocks):
                np.matmul(lifted, z[b, head:], out=z[b + 1, : head + n])
        if not np.isfinite(z[blocks, head : head + n]).all():
            # Every input in use reaches the state within a block (NaN * 0 is NaN).
            raise NonFiniteResponse(
                f"the response is not finite by sample {k1 - 1}: an input is not finite, or "
                "the system is unstable and its response left the floating-point range"
            )
        if n_outputs:
            y = z[1 : blocks + 1, :head].reshape(blocks, n_outputs, steps, count)
            target = out[:, k0:k1, start:stop]
            whole = target[:, : full * steps].reshape(n_outputs, full, steps, count)
            whole[...] = y[:full].transpose(1, 0, 2, 3)
            if full < blocks:
                target[:, full * steps :] = y[full, :, : k1 - k0 - full * steps]
        z[0, head : head + n] = z[blocks, head : head + n]
        if progress is not None:
            progress(k1 / n_time)


def _simulate_batch(
    disc: Discretization,
    C: NDArray,
    D: NDArray,
    inputs: Sequence[NDArray],
    x0: NDArray | None,
    threads: int | None,
    progress: Callable[[float], Any] | None,
) -> NDArray:
    """Core: ``inputs`` is a list of arrays (R, p_i, n_t) whose input axes concatenate to
    the system's inputs; returns y as a (R, n_out, n_t) view of a (n_out, n_t, R) array."""
    gamma_next = disc.input_next
    n_states = gamma_next.shape[0]
    n_realizations, n_time = inputs[0].shape[0], inputs[0].shape[-1]
    u0 = np.concatenate([a[:, :, 0] for a in inputs], axis=1)  # (R, p)
    xi0 = np.zeros((n_realizations, n_states)) if x0 is None else np.array(x0, dtype=float)
    xi0 = xi0 - u0 @ gamma_next.T
    out = np.empty((C.shape[0], n_time, n_realizations))
    lifted, steps, used = lifted_system(disc, C, D)
    rows = [(array, i) for array in inputs for i in range(array.shape[1])]
    rows = [rows[i] for i in used]
    if threads is None:
        threads = os.cpu_count() or 1
    elif isinstance(threads, bool) or not isinstance(threads, int | np.integer) or threads < 1:
        raise InputError(f"threads = {threads!r}: must be a positive integer (or None)")
    threads = max(1, min(int(threads), n_realizations // MIN_REALIZATIONS_PER_THREAD))
    args = (lifted, steps, n_states, rows, xi0, out)
    if threads == 1:
        with single_threaded_blas():
            _run_chunk(*args, 0, n_realizations, progress)
        return out.transpose(2, 0, 1)
    edges = np.linspace(0, n_realizations, threads + 1).round().astype(int)
    errors: list[BaseException] = []

    def work(i: int) -> None:
        try:
            _run_chunk(*args, int(edges[i]), int(edges[i + 1]), progress if i == 0 else None)
        except BaseException as error:  # pragma: no cover - re-raised below
            errors.append(error)

    with single_threaded_blas():
        workers = [threading.Thread(target=work, args=(i,)) for i in range(threads)]
        for worker in workers:
            worker.start()
        for worker in workers:
            worker.join()
    if errors:  # pragma: no cover - a worker failed
        raise errors[0]
    return out.transpose(2, 0, 1)


def lsim_foh(
    A: ArrayLike,
    B: ArrayLike,
    C: ArrayLike,
    D: ArrayLike,
    u: ArrayLike,
    dt: float,
    x0: ArrayLike | None = None,
    *,
    hold: str = "foh",
    rates: Sequence[tuple[int, int]] = (),
    return_states: bool = False,
    threads: int | None = None,
) -> NDArray[np.float64] | tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Response of ``x' = A x + B u, y = C x + D u`` to sampled inputs, exactly discretised.

    Parameters
    ----------
    A, B, C, D : array_like
        State-space matrices, shapes (n, n), (n, p), (q, n), (q, p).
    u : array_like, shape (..., p, n_time)
        Input samples at t = 0, dt, ...; leading axes are independent realisations, all
        simulated in one batch.
    dt : float
        Sample interval. [s]
    x0 : array_like, shape (n,) or (..., n), optional
        State at t = 0; default zero (for a ridecast model: at rest in the static
        equilibrium on a flat road; :func:`simulate` starts on the road instead).
    hold : {"foh", "zoh"}
        Input between samples: linear (default; exact for piecewise-linear inputs, error
        O(dt^2) for smooth ones) or constant (error O(dt)).
    rates : sequence of (rate, value) input indices, optional
        Inputs that are the time derivatives of others (see :func:`discretize`).
    return_states : bool
        Also return the states.
    threads : int, optional
        Worker threads (default: the CPU count, at most one per 64 realisations).

    Returns
    -------
    y : numpy.ndarray, shape (..., q, n_time)
    x : numpy.ndarray, shape (..., n, n_time)
        Only with ``return_states``.

    Examples
    --------
    A first-order lag x' = -x + u driven by a ramp u = t from rest: x(t) = t - 1 + e^{-t},
    exact for the (piecewise linear) ramp:

    >>> import numpy as np
    >>> t = np.arange(6) * 0.5
    >>> y = lsim_foh([[-1.0]], [[1.0]], [[1.0]], [[0.0]], t[None, :], 0.5)
    >>> bool(np.allclose(y[0], t - 1 + np.exp(-t), rtol=0, atol=1e-13))
    True
    """
    a = np.atleast_2d(real_array(A, "A"))
    b = real_array(B, "B")
    c = np.atleast_2d(real_array(C, "C"))
    d = real_array(D, "D")
    n = a.shape[0]
    if b.ndim == 1:
        b = b[:, None]
    p = b.shape[1]
    if c.ndim != 2 or c.shape[1] != n:
        raise InputError(f"C {c.shape}: needs {n} columns (the states)")
    q = c.shape[0]
    if d.size == 0 or (d.ndim == 0 and d == 0):
        d = np.zeros((q, p))
    try:
        d = np.broadcast_to(d, (q, p)).astype(float)
    except ValueError:
        raise InputError(f"D {d.shape}: needs shape ({q}, {p}) (outputs x inputs)") from None
    u = real_array(u, "u")
    if u.ndim < 2 or u.shape[-2] != p:
        raise InputError(f"u: shape {u.shape} must be (..., {p}, n_time), n_inputs = {p}")
    if u.shape[-1] < 1:
        raise InputError("u: needs at least one time sample")
    if not np.all(np.isfinite(u)):
        raise InputError("u: every input sample must be finite")
    batch_shape = u.shape[:-2]
    flat = u.reshape(-1, p, u.shape[-1])
    disc = discretize(a, b, dt, hold, rates)
    x_start = None
    if x0 is not None:
        x_start = real_array(x0, "x0")
        if x_start.shape[-1:] != (n,) or not np.all(np.isfinite(x_start)):
            raise InputError(f"x0: shape {x_start.shape} must end in the {n} states, all finite")
        try:
            x_start = np.broadcast_to(x_start, (*batch_shape, n)).reshape(-1, n)
        except ValueError:
            raise InputError(
                f"x0: shape {x_start.shape} does not match the inputs' batch {batch_shape}"
            ) from None
    c_all, d_all = c, d
    if return_states:
        c_all = np.vstack([c, np.eye(n)])
        d_all = np.vstack([d, np.zeros((n, p))])
    y = _simulate_batch(disc, c_all, d_all, [flat], x_start, threads, None)
    y = y.reshape(*batch_shape, c_all.shape[0], u.shape[-1])
    if return_states:
        return y[..., :q, :], y[..., q:, :]
    return y


# --------------------------------------------------------------------------------------------
# Response container


def time_grid(wheel_inputs: Any) -> tuple[NDArray[np.float64], float]:
    """``wheel_inputs.time`` [s] and its sample interval dt [s], checked: at least two
    samples, steps constant and positive to round-off (relative to dt, and to the times' own
    size: a clock at 1e5 s); a RidecastWarning when the step skips (aliases) the road at
    ``wheel_inputs.speed`` (:func:`ridecast.road.wheels.coarse_time_step`; the command line
    refuses it), pointing at the user's call; an InputError for what is no
    :class:`ridecast.road.WheelInputs`. The one rule of :func:`simulate` and of the
    controlled route (:func:`ridecast.control.simulate_controlled`)."""
    from ridecast.road.wheels import coarse_time_step

    if not all(hasattr(wheel_inputs, name) for name in ("time", "vertical", "vertical_velocity")):
        raise InputError(
            f"wheel_inputs: {type(wheel_inputs).__name__} is not ridecast.road.WheelInputs "
            "(time, vertical, vertical_velocity)"
        )
    time = real_array(wheel_inputs.time, "wheel_inputs.time")
    if time.ndim != 1 or time.size < 2:
        raise InputError(
            f"wheel_inputs.time: shape {time.shape}: needs at least two samples, (n_time,)"
        )
    dt = float(time[1] - time[0])
    rounding = 8 * np.finfo(float).eps * float(np.max(np.abs(time)))
    if not (dt > 0 and np.allclose(np.diff(time), dt, rtol=1e-9, atol=rounding)):
        raise InputError(
            f"wheel_inputs.time: first step {dt:g} s: the time step must be constant and positive"
        )
    speed = float(getattr(wheel_inputs, "speed", 0.0) or 0.0)
    coarse = coarse_time_step(dt, speed) if speed > 0 else None
    if coarse is not None:
        warnings.warn(
            f"wheel_inputs: {coarse}: the inputs skip (alias) the road between samples",
            RidecastWarning,
            stacklevel=user_stacklevel(),
        )
    return time, dt


#: Difference between the wheelbase that wheel inputs were made for and the model's above
#: which :func:`check_wheelbase` refuses them [m]: 1 mm, below any road's sample spacing,
#: above the rounding of a wheelbase given as a number (2.6 for 1.1 + 1.5).
WHEELBASE_TOLERANCE = 1e-3


def check_wheelbase(model: Any, wheel_inputs: Any) -> None:
    """Refuse wheel inputs whose rear wheels were delayed for another wheelbase than the
    model's (inputs of one vehicle reused for a variant with other axle positions: the
    rear axle then sees the road at the wrong time, and pitch comes out wrong without a
    sign; wu2020's inputs on l_r = 2.0 m gave pitch_acc 0.598 against 0.622 rad/s^2).
    Inputs without a ``wheelbase`` (a rig's signals) and the quarter car, which has one
    wheel, are not checked."""
    made_for = getattr(wheel_inputs, "wheelbase", None)
    if made_for is None or model.name == "quarter":
        return
    wheelbase = float(model.vehicle.wheelbase)
    if abs(float(made_for) - wheelbase) > WHEELBASE_TOLERANCE:
        raise InputError(
            f"wheel_inputs: made for a wheelbase of {float(made_for):g} m, but the model's "
            f"vehicle {model.vehicle.name!r} has {wheelbase:g} m: make its inputs with "
            "ridecast.road.wheel_inputs(profile, vehicle, ...) from the same profile"
        )


def wheel_input_array(wheel_inputs: Any, name: str, n_time: int) -> NDArray[np.float64]:
    """``wheel_inputs.<name>`` (e.g. ``vertical``, ``vertical_velocity``) as a float array of
    shape (n_realizations, 4, n_time), given as (4, n_time) or that; an InputError naming it
    when it is missing or of another shape. [m or m/s]"""
    array = getattr(wheel_inputs, name, None)
    if array is None:
        raise InputError(f"wheel_inputs.{name}: missing")
    value = real_array(array, f"wheel_inputs.{name}")
    if value.ndim == 2:
        value = value[None]
    if value.ndim != 3 or value.shape[1:] != (4, n_time):
        raise InputError(
            f"wheel_inputs.{name}: shape {np.shape(array)} must be (4, {n_time}) or "
            f"(n_realizations, 4, {n_time}), n_time that of wheel_inputs.time"
        )
    return value


def channel_unit(name: str) -> str:
    """SI unit of a response channel from its name (ridecast channel conventions)."""
    angular = name.split("_")[0] in ("roll", "pitch", "yaw")
    if name.endswith("_acc"):
        return "rad/s^2" if angular else "m/s^2"
    if name.endswith("_velocity"):
        return "rad/s" if angular else "m/s"
    if name.endswith("_force"):
        return "N"
    if name.endswith("_power"):
        return "W"
    if name in ("roll", "pitch", "yaw"):
        return "rad"
    return "m"


#: Ends of ridecast channel names whose SI unit :func:`channel_unit` knows for certain (a
#: name from elsewhere, e.g. ``accel_z``, says nothing of its unit).
_UNIT_SUFFIXES = ("_acc", "_velocity", "_force", "_power", "_travel", "_road")

#: Hints for units met in records from elsewhere: how to bring them to SI.
_UNIT_HINTS = {
    "g": "1 g = 9.80665 m/s^2",
    "mm": "1 mm = 0.001 m",
    "cm": "1 cm = 0.01 m",
    "ms": "1 ms = 0.001 s",
    "kn": "1 kN = 1000 N",
    "deg": "1 deg = pi/180 rad",
    "deg/s": "1 deg/s = pi/180 rad/s",
    "deg/s^2": "1 deg/s^2 = pi/180 rad/s^2",
    "mm/s": "1 mm/s = 0.001 m/s",
}


def canonical_unit(unit: str) -> str:
    """A unit's text in one spelling: ``m s-2``, ``m/s2``, ``m/s**2``, ``m·s^-2`` (CF and
    UDUNITS spellings included) all read ``m/s^2``; lower case."""
    text = " ".join(unit.strip().lower().replace("**", "^").replace("·", " ").split())
    text = text.replace("²", "^2").replace(" / ", "/").replace("*", " ")
    match = re.fullmatch(r"([a-z]+)\s*/\s*([a-z]+)\^?([0-9]?)", text) or re.fullmatch(
        r"([a-z]+)[ .]([a-z]+)\^?-([0-9])", text
    )
    if match is None:
        return text
    numerator, denominator, power = match.groups()
    return f"{numerator}/{denominator}" + (f"^{power}" if power not in ("", "1") else "")


def _check_unit(name: str, attributes: dict[str, Any]) -> None:
    """Refuse a NetCDF variable whose ``units`` attribute is not the SI unit ridecast reads
    for it (only names whose unit is certain: ``time`` and ridecast's channel names)."""
    unit = attributes.get("units")
    if not isinstance(unit, str) or not unit.strip():
        return
    if name == "time":
        expected = "s"
    elif name.endswith(_UNIT_SUFFIXES) or name in ("roll", "pitch", "yaw"):
        expected = channel_unit(name)
    else:
        return
    found = canonical_unit(unit)
    if found == canonical_unit(expected) or (expected == "N" and found == "newton"):
        return
    hint = _UNIT_HINTS.get(found)
    raise InputError(
        f"Response: variable {name!r} has units {unit!r}; ridecast reads it in {expected} "
        f"(SI): convert it first" + (f" ({hint})" if hint else "")
    )


def _check_uniform_time(time: NDArray[np.float64]) -> None:
    """A response's time: 1-D, finite, increasing in steps equal to within
    :data:`ridecast.checks.TIME_STEP_TOLERANCE` of their median, since :attr:`Response.fs`
    (which every metric takes) is read from the first step."""
    if time.ndim != 1 or not np.all(np.isfinite(time)):
        raise InputError("Response: time must be a 1-D array of finite times [s]")
    if time.size < 2:
        return
    median, index = uneven_step(time)
    if median <= 0 or index is not None:
        if index is None:
            index = int(np.argmin(np.diff(time)))
        raise InputError(
            f"Response: time step {time[index + 1] - time[index]:.6g} s after t = "
            f"{time[index]:.6g} s (sample {index + 2}) differs from the median step "
            f"{median:.6g} s by more than {TIME_STEP_TOLERANCE:.1%}: the time must increase "
            "in uniform steps (the sampling frequency fs = 1/dt is read from them); resample "
            "the record first"
        )


@dataclass(frozen=True, eq=False)
class Response:
    """A labelled time response: ``values[realization, channel, time]``.

    Attributes
    ----------
    time : numpy.ndarray, shape (n_time,)
        t, uniform steps. [s]
    channels : list of str
        Channel names (SI units, see :func:`channel_unit`).
    values : numpy.ndarray, shape (n_realizations, n_channels, n_time)
        The responses.
    attrs : dict
        Metadata: ``model``, ``vehicle``, ``speed`` [m/s], ``static_tire_loads`` [N] ...

    ``response["heave_acc"]`` is that channel, shape (n_realizations, n_time).
    """

    time: NDArray[np.float64]
    channels: list[str]
    values: NDArray[np.float64]
    attrs: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        time = np.asarray(self.time, dtype=float)
        values = np.asarray(self.values, dtype=float)
        channels = list(self.channels)
        if values.ndim == 2:
            values = values[None]
        if values.shape[1:] != (len(channels), time.size):
            raise InputError(
                f"Response: values {values.shape} must be (n_realizations, {len(channels)}, "
                f"{time.size})"
            )
        if len(set(channels)) != len(channels):
            raise InputError("Response: channel names must be unique")
        _check_uniform_time(time)
        object.__setattr__(self, "time", time)
        object.__setattr__(self, "values", values)
        object.__setattr__(self, "channels", channels)

    def __getitem__(self, channel: str) -> NDArray[np.float64]:
        if channel not in self.channels:
            raise ChannelError(
                f"channel {channel!r}: not in the response; available: {', '.join(self.channels)}"
            )
        return self.values[:, self.channels.index(channel), :]

    def __contains__(self, channel: object) -> bool:
        return channel in self.channels

    @property
    def realizations(self) -> int:
        """Number of realisations (the leading axis of ``values``)."""
        return int(self.values.shape[0])

    @property
    def dt(self) -> float:
        """Time step. [s]"""
        return float(self.time[1] - self.time[0]) if self.time.size > 1 else 0.0

    @property
    def fs(self) -> float:
        """Sampling frequency 1 / dt. [Hz]"""
        return 1.0 / self.dt if self.dt > 0 else math.inf

    def as_dict(self, realization: int | None = None) -> dict[str, NDArray[np.float64]]:
        """channel -> (n_realizations, n_time) array, or (n_time,) for one realisation."""
        if realization is None:
            return {c: self.values[:, i, :] for i, c in enumerate(self.channels)}
        realization = self._check_realization(realization)
        return {c: self.values[realization, i, :] for i, c in enumerate(self.channels)}

    def _check_realization(self, realization: Any) -> int:
        """``realization`` as an index 0..n-1 (one from the end, -n..-1, counted forward)."""
        n = self.realizations
        if isinstance(realization, bool) or not isinstance(realization, numbers.Integral):
            raise InputError(f"realization = {realization!r}: must be an integer 0..{n - 1}")
        if not -n <= realization < n:
            raise InputError(
                f"realization = {realization!r}: must be in 0..{n - 1} (or -{n}..-1 from the end)"
            )
        return int(realization) % n

    def to_xarray(self) -> xarray.Dataset:
        """An ``xarray.Dataset``: one variable per channel, dims (realization, time)."""
        xr = require_xarray()
        data = {
            name: (("realization", "time"), self.values[:, i, :], {"units": channel_unit(name)})
            for i, name in enumerate(self.channels)
        }
        # Plain numbers and text as they are (readable by any NetCDF tool), and all of them
        # as JSON in one attribute, from which from_xarray restores them exactly.
        attrs = {
            k: v
            for k, v in self.attrs.items()
            if isinstance(v, str | int | float) and not isinstance(v, bool)
        }
        attrs[ATTRS_KEY] = _attrs_json(self.attrs)
        return xr.Dataset(
            data,
            coords={
                "realization": np.arange(self.realizations),
                "time": ("time", self.time, {"units": "s"}),
            },
            attrs=attrs,
        )

    def to_netcdf(self, path: str | Path) -> None:
        """Write every realisation to a NetCDF file (via xarray)."""
        dataset = self.to_xarray()
        try:
            dataset.to_netcdf(path)
        except OSError as error:
            raise InputError(f"{path}: cannot write ({error.strerror or error})") from None

    @classmethod
    def from_xarray(cls, dataset) -> Response:
        """Back from :meth:`to_xarray` (or a NetCDF file opened with xarray), attributes as
        they were (from their JSON copy; a file from elsewhere keeps its own attributes).

        Values are read as SI: a ``units`` attribute that says otherwise on ``time`` or on a
        channel with a ridecast name (``seat_acc`` in ``g``) is refused, spellings such as
        ``m s-2`` accepted (:func:`canonical_unit`). A CF time (``seconds since ...``,
        decoded by xarray to dates) counts from its first sample."""
        if "time" not in dataset.variables:
            raise InputError("Response: the dataset has no 'time' coordinate [s]")
        channels = [str(name) for name in dataset.data_vars]
        _check_unit("time", dict(dataset["time"].attrs))
        rows = []
        for name in channels:  # (realization, time) in any order, or (time,): one record
            variable = dataset[name]
            _check_unit(name, dict(variable.attrs))
            dims = tuple(variable.dims)
            if dims == ("time",):
                rows.append(np.asarray(variable.values)[None])
            elif sorted(dims) == ["realization", "time"]:
                rows.append(np.asarray(variable.transpose("realization", "time").values))
            else:
                raise InputError(
                    f"Response: variable {name!r} has dims {dims}; a channel's must be "
                    "(realization, time) or (time,)"
                )
        if not rows:
            raise InputError("Response: the dataset has no channel variables")
        values = np.stack(rows, axis=1)
        attrs = dict(dataset.attrs)
        if ATTRS_KEY in attrs:
            attrs = json.loads(attrs[ATTRS_KEY])
        else:  # a file from elsewhere, or from ridecast before ATTRS_KEY: dicts as JSON text
            attrs = {key: _json_object_or_value(value) for key, value in attrs.items()}
        time = np.asarray(dataset["time"].values)
        if time.dtype.kind == "M" and time.size:  # CF "seconds since ...", decoded by xarray
            time = time - time[0]
        if time.dtype.kind in "mM":
            time = time / np.timedelta64(1, "s")
        return cls(time, channels, values, attrs)

    @classmethod
    def from_netcdf(cls, path: str | Path) -> Response:
        """Read a file written by :meth:`to_netcdf`."""
        xr = require_xarray()
        try:
            with xr.open_dataset(path) as dataset:
                return cls.from_xarray(dataset.load())
        except (OSError, ValueError) as error:
            if isinstance(error, InputError):
                raise
            raise InputError(f"{path}: cannot read as a ridecast NetCDF file ({error})") from None

    def to_csv(self, path: str | Path, realization: int = 0) -> None:
        """One realisation as CSV: a comment line (``# ridecast response ...; attrs: {JSON}``),
        then a ``time`` column [s] and one column per channel (SI, angles in rad).

        Full float precision (17 significant digits), so :meth:`from_csv` reads it back
        exactly, attributes included.
        """
        realization = self._check_realization(realization)  # the header names it 0..n-1
        bad = [c for c in self.channels if "," in c or "\n" in c]
        if bad:  # the header could not be read back
            raise InputError(f"channels {bad!r}: a CSV column name cannot hold a comma or newline")
        table = np.column_stack([self.time, self.values[realization].T])
        comment = (
            f"# ridecast response, realisation {realization}; SI units, angles in rad; "
            f"attrs: {_attrs_json(self.attrs)}"
        )
        header = comment + "\n" + ",".join(["time", *self.channels])
        try:
            np.savetxt(path, table, delimiter=",", header=header, comments="", fmt="%.17g")
        except OSError as error:
            raise InputError(f"{path}: cannot write ({error.strerror or error})") from None

    @classmethod
    def from_csv(cls, path: str | Path) -> Response:
        """Read a file written by :meth:`to_csv` (one realisation; a file without its
        comment line too)."""
        path = Path(path)
        attrs: Any = {}
        try:
            with path.open(encoding="utf-8") as handle:
                line = handle.readline()
                if line.startswith("#"):
                    _, found, text = line.partition("attrs: ")
                    attrs = json.loads(text) if found else {}
                    line = handle.readline()
                header = line.strip().split(",")
                with warnings.catch_warnings():  # an empty table is said below, not warned
                    warnings.simplefilter("ignore", UserWarning)
                    table = np.loadtxt(handle, delimiter=",", ndmin=2)
        except OSError as error:
            raise InputError(f"{path}: cannot read ({error.strerror})") from None
        except json.JSONDecodeError:
            raise InputError(f"{path}, line 1: attrs are not JSON") from None
        except ValueError as error:
            raise InputError(f"{path}: not a numeric CSV table ({error})") from None
        if not isinstance(attrs, dict):
            raise InputError(f"{path}, line 1: attrs must be a JSON object")
        if table.size == 0:
            raise InputError(f"{path}: no rows of numbers after the header")
        header = [h.strip() for h in header]
        if not header or header[0] != "time":
            raise InputError(f"{path}, line 1: the first column must be 'time'")
        if table.shape[1] != len(header):
            raise InputError(
                f"{path}: {table.shape[1]} columns of numbers but {len(header)} names in line 1"
            )
        attrs["source"] = str(path)
        try:
            return cls(table[:, 0], header[1:], table[:, 1:].T[None], attrs)
        except InputError as error:
            raise InputError(f"{path}: {error}") from None


def require_xarray() -> Any:
    """xarray, or a clear error naming the extra to install."""
    try:
        import netCDF4  # noqa: F401  (xarray's NetCDF-4 engine)
        import xarray
    except ImportError:
        raise InputError(
            "NetCDF files need xarray and netCDF4: pip install 'ridecast[io]'"
        ) from None
    return xarray


def _json_object_or_value(value: Any) -> Any:
    """A JSON object's text back as a dict (how ridecast wrote dict attributes before
    :data:`ATTRS_KEY`); any other value as it is."""
    if isinstance(value, str) and value.startswith("{"):
        try:
            return json.loads(value)
        except ValueError:
            return value
    return value


#: The NetCDF attribute holding a response's attributes as JSON.
ATTRS_KEY = "ridecast_attrs"


def _attrs_json(attrs: dict[str, Any]) -> str:
    """A response's attributes as one line of JSON (numpy numbers and arrays as plain ones);
    a value JSON cannot hold is an error naming its key."""

    def plain(value: Any) -> Any:
        if isinstance(value, np.generic | np.ndarray):
            return value.tolist()
        raise TypeError

    try:
        return json.dumps(attrs, default=plain, allow_nan=False)
    except (TypeError, ValueError):
        for key, value in attrs.items():  # which one: for the message
            try:
                json.dumps(value, default=plain, allow_nan=False)
            except (TypeError, ValueError):
                raise InputError(
                    f"attrs[{key!r}] = {value!r}: not storable in a file (numbers, text, "
                    "bools, None, lists and dicts of them)"
                ) from None
        raise


# --------------------------------------------------------------------------------------------
# Model level


def _input_map(model: Any, has_lateral: bool) -> tuple[NDArray, list[str]]:
    """(model inputs x wheel channels) map and the wheel channel names.

    Wheel channels: vertical (4), [lateral (4)], vertical velocity (4), [lateral velocity
    (4)]; model inputs: road displacements then road velocities (StateSpace order).
    """
    from ridecast.vehicle import CORNERS

    weights = np.asarray(model.wheel_input_weights, dtype=float)
    lateral_rows = np.array([name.endswith("_lateral") for name in model.road_inputs])
    use_lateral = has_lateral and bool(lateral_rows.any())
    vertical = np.where(lateral_rows[:, None], 0.0, weights)
    blocks = [vertical]
    names = [f"{c}_vertical" for c in CORNERS]
    if use_lateral:
        blocks.append(np.where(lateral_rows[:, None], weights, 0.0))
        names += [f"{c}_lateral" for c in CORNERS]
    displacement = np.hstack(blocks)
    m, w = displacement.shape
    mapping = np.zeros((2 * m, 2 * w))
    mapping[:m, :w] = displacement
    mapping[m:, w:] = displacement
    names += [f"{name}_velocity" for name in names]
    return mapping, names


def response_channels(model: Any, include_states: bool = False) -> list[str]:
    """The channels :func:`simulate` can return for ``model``: its output channels, with
    ``include_states`` also ``<dof>`` [m or rad] and ``<dof>_velocity`` of every DOF (the
    state order)."""
    names = list(model.channels)
    if include_states:
        names += [*model.dofs, *(f"{dof}_velocity" for dof in model.dofs)]
    return names


def road_rates(n_displacements: int) -> list[tuple[int, int]]:
    """The (rate, value) pairs (:func:`discretize`) of inputs laid out as ``n`` road
    displacements followed by their ``n`` velocities."""
    return [(n_displacements + i, i) for i in range(n_displacements)]


def static_state(model: Any, road_displacement: ArrayLike) -> NDArray[np.float64]:
    """State [q, q'] at rest in static equilibrium on the given road heights: q = K^-1 K_u u,
    q' = 0 (coordinates from the static equilibrium on a flat road, so gravity drops out).

    ``road_displacement``: the model's road displacement inputs (``model.road_inputs``
    order) [m], shape (n_road_inputs,) or (n_road_inputs, n_batch); the result has shape
    (2 n_dofs,) or (2 n_dofs, n_batch).
    """
    u = real_array(road_displacement, "road_displacement")
    m = len(model.road_inputs)
    if u.ndim not in (1, 2) or u.shape[0] != m:
        raise InputError(
            f"road_displacement: shape {u.shape} must be ({m},) or ({m}, n_batch): the road "
            f"inputs {', '.join(model.road_inputs)} [m]"
        )
    q = np.linalg.solve(model.stiffness_matrix, model.input_stiffness_matrix @ u)
    return np.concatenate([q, np.zeros_like(q)])


def simulate(
    model: Any,
    wheel_inputs: Any,
    *,
    channels: Sequence[str] | None = None,
    initial_state: ArrayLike | None = None,
    include_states: bool = False,
    progress: Callable[[float], Any] | None = None,
    controller: Any = None,
    hold: str = "foh",
    threads: int | None = None,
) -> Response:
    """Time response of a linear model to the four wheels' road inputs.

    Parameters
    ----------
    model : ridecast.models.LinearModel
        The vehicle model (``ridecast.models.build``).
    wheel_inputs : ridecast.road.WheelInputs
        ``time`` (n_time,) with a uniform step; ``vertical`` and ``vertical_velocity`` of
        shape (4, n_time) or (n_realizations, 4, n_time) [m, m/s], corners in
        ``CORNERS`` order; ``lateral`` / ``lateral_velocity`` or None (the 14-DOF model's
        lateral inputs are then zero). The model's road inputs are
        ``model.wheel_input_weights`` times these (e.g. the half car's axle input is the
        mean of left and right); the road velocities drive the tyre damping.
    channels : sequence of str, optional
        Output channels to keep (default all of ``model.channels``; with
        ``include_states`` also ``<dof>`` [m or rad] and ``<dof>_velocity``).
    initial_state : array_like, shape (2 n_dofs,) or (n_realizations, 2 n_dofs), optional
        [q, q'] at t = 0 (``model.state_space().states`` order); default: at rest in static
        equilibrium on the road heights at t = 0 (:func:`static_state`), so a road that does
        not start at height 0 gives no start-up step (its velocity at t = 0 still gives the
        dampers a small transient).
    include_states : bool
        Add the displacement and velocity of every DOF as channels.
    progress : callable, optional
        Called with the fraction done (0..1] after each block of steps (possibly from a
        worker thread).
    controller : optional
        None: the passive vehicle. A control law is simulated by
        :func:`ridecast.control.simulate_controlled` (called here when given; ``channels``
        and ``progress`` apply, ``threads`` does not).
    hold : {"foh", "zoh"}
        Input hold between samples (see :func:`lsim_foh`).
    threads : int, optional
        Worker threads (see :func:`lsim_foh`).

    Returns
    -------
    Response
        values (n_realizations, n_channels, n_time); a single road gives n_realizations = 1.
    """
    if isinstance(channels, str):  # each letter had been reported as an unknown channel
        raise InputError(f"channels = {channels!r}: a list of channel names, e.g. [{channels!r}]")
    from ridecast.models import check_model, require_road_inputs

    require_road_inputs(model)
    if controller is not None:
        from ridecast.control import simulate_controlled

        if include_states or hold != "foh":
            raise InputError(
                "controller: include_states and hold apply to the passive linear route only"
            )
        response = simulate_controlled(
            model, None, wheel_inputs, controller, initial_state=initial_state, progress=progress
        )
        if channels is None:
            return response
        unknown = [c for c in channels if c not in response.channels]
        if unknown:
            raise InputError(
                f"channels: unknown {', '.join(map(repr, unknown))}; available: "
                f"{', '.join(response.channels)}"
            )
        rows = [response.channels.index(c) for c in channels]
        attrs = dict(response.attrs)
        attrs["static_tire_loads"] = _kept_loads(attrs.get("static_tire_loads", {}), channels)
        return Response(response.time, list(channels), response.values[:, rows], attrs)

    check_model(model)
    time, dt = time_grid(wheel_inputs)
    check_wheelbase(model, wheel_inputs)
    lateral = getattr(wheel_inputs, "lateral", None)
    mapping, _ = _input_map(model, lateral is not None)
    use_lateral = mapping.shape[1] == 16
    fields = ["vertical", "lateral", "vertical_velocity", "lateral_velocity"]
    if not use_lateral:
        fields = ["vertical", "vertical_velocity"]
    inputs = []
    for name in fields:
        inputs.append(wheel_input_array(wheel_inputs, name, time.size))
    n_realizations = inputs[0].shape[0]
    if any(a.shape[0] != n_realizations for a in inputs):
        raise InputError("wheel_inputs: every input array needs the same realisation count")
    ss = model.state_space()
    n_states = ss.A.shape[0]
    b = ss.B @ mapping
    d = ss.D @ mapping
    names = response_channels(model, include_states)
    c_all, d_all = ss.C, d
    if include_states:
        c_all = np.vstack([ss.C, np.eye(n_states)])
        d_all = np.vstack([d, np.zeros((n_states, d.shape[1]))])
    if channels is not None:
        unknown = [c for c in channels if c not in names]
        if unknown:
            raise InputError(
                f"channels: unknown {', '.join(map(repr, unknown))}; available: {', '.join(names)}"
            )
        rows = [names.index(c) for c in channels]
        names = list(channels)
        c_all, d_all = c_all[rows], d_all[rows]
    if initial_state is None:
        # At rest in static equilibrium on the road heights at t = 0 (per realisation).
        start = np.concatenate([a[:, :, 0] for a in inputs], axis=1) @ mapping.T
        x_start = static_state(model, start[:, : len(model.road_inputs)].T).T
    else:
        x_start = real_array(initial_state, "initial_state")
        if not np.all(np.isfinite(x_start)):
            raise InputError("initial_state: contains NaN or infinite values")
        if x_start.shape not in ((n_states,), (n_realizations, n_states)):
            raise InputError(
                f"initial_state: shape {x_start.shape} must be ({n_states},) or "
                f"({n_realizations}, {n_states}) (states {', '.join(ss.states)})"
            )
        x_start = np.broadcast_to(x_start, (n_realizations, n_states))
    disc = discretize(ss.A, b, dt, hold, road_rates(b.shape[1] // 2))
    try:
        values = _simulate_batch(disc, c_all, d_all, inputs, x_start, threads, progress)
    except NonFiniteResponse:
        # Found here, not checked beforehand: a pass over every input costs more than the
        # recursion's own check of its state.
        for name, value in zip(fields, inputs, strict=True):
            bad = np.argwhere(~np.isfinite(value))
            if bad.size:
                from ridecast.vehicle import CORNERS

                realization, corner, sample = bad[0]
                raise InputError(
                    f"wheel_inputs.{name}: value {float(value[realization, corner, sample])} at "
                    f"realisation {realization}, corner {CORNERS[corner]}, sample {sample} "
                    "is not finite"
                ) from None
        raise
    attrs = {
        **run_attributes(model, getattr(wheel_inputs, "speed", 0.0)),
        "hold": hold,
        "static_tire_loads": _kept_loads(
            {
                f"{corner}_tire_force": float(load)
                for corner, load in getattr(model, "static_tire_loads", {}).items()
            },
            names,
        ),
    }
    return Response(time, names, values, attrs)


def run_attributes(model: Any, speed: float) -> dict[str, Any]:
    """What a response's attributes (and a command's JSON run block) say of its run:
    ridecast's version, the model, its vehicle (name and source: preset or absolute file
    path), the speed [m/s]; for a quarter car also :func:`quarter_attributes`."""
    from ridecast import __version__

    vehicle = getattr(model, "vehicle", None)
    attrs: dict[str, Any] = {
        "ridecast": __version__,
        "model": getattr(model, "name", ""),
        "vehicle": getattr(vehicle, "name", ""),
        "vehicle_source": getattr(vehicle, "source", ""),
        "speed": float(speed),
    }
    return attrs | quarter_attributes(model)


def quarter_attributes(model: Any) -> dict[str, Any]:
    """A quarter car's ``corner`` and ``sprung_mass`` [kg] (``--sprung-mass`` overrides the
    corner mass, so the name alone does not say which car ran); empty for other models."""
    if getattr(model, "name", "") != "quarter":
        return {}
    return {"corner": model.corners[0], "sprung_mass": float(model.sprung_mass)}


def _kept_loads(loads: dict[str, float], channels: Sequence[str]) -> dict[str, float]:
    """The static tyre loads of the tyre-force channels a response keeps (``channels=``): a
    response's attributes describe its channels, and ``metrics.ride_summary`` refuses a
    load that matches none."""
    return {name: load for name, load in loads.items() if name in channels}
