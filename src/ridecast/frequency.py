"""Frequency response of linear ride models, and output spectra for random ISO 8608 roads.

Frequency response function (FRF) of ``x' = A x + B u, y = C x + D u``:

    H(j w) = C (j w I - A)^-1 B + D,   w = 2 pi f.

A model's inputs are the road displacements u and the road velocities u'
(:meth:`ridecast.models.LinearModel.state_space`); per unit road *displacement* the two
combine as H_u + j w H_u' (:func:`road_frequency_response`).

Random road (ISO 8608:2016): at a constant speed v the road displacement under a wheel has
the one-sided PSD G(f) = G_d(n) / v at n = f / v [m^2/Hz], here band-limited to the road
generator's band (``ridecast.road.DEFAULT_BAND``, 0.011-2.83 cycles/m, so the spectra agree
with Monte Carlo runs on :func:`ridecast.road.iso8608_profiles`). The four wheel inputs
(``CORNERS`` order) have the cross-spectral matrix

    S_u[i, j](f) = G(f) gamma_ij(n) s_i s_j^*,

gamma = 1 on one track and the track coherence gamma(n) between left and right (amplitude
coherence, ``ridecast.road.isotropic_coherence``: Dodds & Robson 1973, Omega B K_1(Omega B)
for w = 2; 1 for ``"full"``; 0 for ``"independent"``), and s = 1 at the front wheels,
exp(-j w L / v) at the rear (they see the front tracks delayed by wheelbase / speed). The
output PSDs are the diagonal of S_y = H_w S_u H_w^H (H_w: outputs per unit wheel input), one
sided [unit^2/Hz]; lateral road inputs (14-DOF model) add an independent term of the same
form. RMS values integrate the PSD over the band (:func:`output_rms`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import integrate

from ridecast.checks import real_array
from ridecast.errors import InputError
from ridecast.models import check_model, require_road_inputs
from ridecast.road.spectrum import as_float

#: Default resolution of the RMS frequency grid (log-spaced). At 400 points per decade the
#: step is 0.58 % of the frequency; the narrowest resonance of a car, wheel hop with
#: damping ratio ~0.05, has a half-power bandwidth of ~10 % of its frequency, so it is
#: sampled by ~17 points; Simpson's rule on that grid converges to < 1e-6 relative
#: (tests/test_frequency.py doubles the grid).
POINTS_PER_DECADE = 400

#: The coarsest grid taken: at 20 points per decade the step (12 %) is about the wheel-hop
#: resonance's half-power bandwidth, below which the resonance falls between points.
MIN_POINTS_PER_DECADE = 20

#: Fewest grid steps across a resonance's half-power bandwidth (2 zeta in ln f) for which
#: :func:`output_rms` is silent; below, it warns. Measured on lightly damped quarter cars
#: (zeta 4e-4 to 0.04) against ``scipy.integrate.quad``: 3.7 steps 2e-4 relative, 4.9
#: steps 3e-5 (3.1 steps: 1.3e-3, the yaw mode of the seeded random full14 of seed 3,
#: zeta 0.0089); 1.2 to 2 steps 1-2 %; under 0.5 steps 17-90 % (a failed damper, zeta 6e-6,
#: had given wheel acceleration RMS 1706, 893 and 5738 m/s^2 at 400, 1600 and 6400 points
#: per decade). The wu2020 presets' least damped mode (full14 yaw, zeta 0.028) has 9.7.
MIN_STEPS_PER_BANDWIDTH = 4.0


def _system(system: Any) -> tuple[NDArray, NDArray, NDArray, NDArray, list[str], list[str]]:
    """(A, B, C, D, input names, output names) from a model, a StateSpace or a 4-tuple."""
    if hasattr(system, "state_space") and callable(system.state_space):
        system = system.state_space()
    if all(hasattr(system, name) for name in ("A", "B", "C", "D")):
        matrices = [getattr(system, k) for k in "ABCD"]
    else:
        matrices = system
    try:
        a, b, c, d = (np.asarray(m, dtype=float) for m in matrices)
    except (TypeError, ValueError):
        raise InputError(
            f"system {system!r}: give a ridecast model, a StateSpace or (A, B, C, D)"
        ) from None
    a, b, c = np.atleast_2d(a), np.atleast_2d(b), np.atleast_2d(c)
    n = a.shape[0]
    if a.shape != (n, n) or b.ndim != 2 or b.shape[0] != n or c.ndim != 2 or c.shape[1] != n:
        raise InputError(f"A {a.shape}, B {b.shape}, C {c.shape}: need (n, n), (n, p) and (q, n)")
    q, p = c.shape[0], b.shape[1]
    try:
        d = np.broadcast_to(d, (q, p))  # a scalar D (e.g. 0) stands for every entry
    except ValueError:
        raise InputError(f"D {d.shape}: needs shape ({q}, {p}) (outputs x inputs)") from None
    inputs = list(getattr(system, "inputs", [str(i) for i in range(p)]))
    outputs = list(getattr(system, "outputs", [str(i) for i in range(q)]))
    return a, b, c, d, inputs, outputs


def _select(names: list[str], wanted: Sequence[str | int] | None, what: str) -> list[int]:
    if wanted is None:
        return list(range(len(names)))
    if isinstance(wanted, str | int | np.integer):
        wanted = [wanted]
    rows = []
    for item in wanted:
        if isinstance(item, str):
            if item not in names:
                raise InputError(f"{what} {item!r}: unknown; available: {', '.join(names)}")
            rows.append(names.index(item))
        else:
            if isinstance(item, bool) or not isinstance(item, int | np.integer):
                raise InputError(f"{what} {item!r}: must be a name or an integer index")
            if not -len(names) <= int(item) < len(names):
                raise InputError(f"{what} index {item!r}: must be in 0..{len(names) - 1}")
            rows.append(int(item))
    return rows


def _frequencies(frequency_hz: ArrayLike) -> NDArray[np.float64]:
    f = np.atleast_1d(real_array(frequency_hz, "frequency_hz", "frequencies [Hz]"))
    if f.ndim != 1 or not np.all(np.isfinite(f)) or np.any(f < 0):
        raise InputError("frequency_hz: must be a 1-D array of finite, non-negative values [Hz]")
    return f


def frequency_response(
    system: Any,
    frequency_hz: ArrayLike,
    outputs: Sequence[str | int] | None = None,
    inputs: Sequence[str | int] | None = None,
) -> NDArray[np.complex128]:
    """Frequency response H(j w) = C (j w I - A)^-1 B + D.

    Parameters
    ----------
    system
        A :class:`ridecast.models.LinearModel` (its ``state_space()``), a
        :class:`ridecast.models.StateSpace`, or a tuple (A, B, C, D).
    frequency_hz : array_like, shape (n_f,)
        f, non-negative. [Hz]
    outputs, inputs : sequence of names or indices, optional
        Rows / columns to compute (default all; names as in the state space, e.g.
        ``"heave_acc"``, ``"front_left_road_velocity"``).

    Returns
    -------
    numpy.ndarray, complex, shape (n_f, n_outputs, n_inputs)
        [output unit per input unit]
    """
    a, b, c, d, input_names, output_names = _system(system)
    f = _frequencies(frequency_hz)
    cols = _select(input_names, inputs, "input")
    rows = _select(output_names, outputs, "output")
    b, c, d = b[:, cols], c[rows], d[np.ix_(rows, cols)]
    n = a.shape[0]
    s = 2j * np.pi * f
    resolvent = s[:, None, None] * np.eye(n) - a  # (n_f, n, n)
    try:
        x = np.linalg.solve(resolvent, np.broadcast_to(b, (f.size, *b.shape)))
    except np.linalg.LinAlgError:
        raise InputError(
            "frequency_response: j w is an eigenvalue of A (an undamped mode?)"
        ) from None
    return c @ x + d


def _road_rows(model: Any) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    lateral = np.array([name.endswith("_lateral") for name in model.road_inputs])
    return lateral, np.asarray(model.wheel_input_weights, dtype=float)


def road_frequency_response(
    model: Any,
    frequency_hz: ArrayLike,
    channels: Sequence[str] | None = None,
) -> NDArray[np.complex128]:
    """Output per unit road displacement of each of the model's road inputs.

    The road velocity inputs are folded in: H = H_u + j w H_u' (u' = j w u).

    Parameters
    ----------
    model : ridecast.models.LinearModel
    frequency_hz : array_like, shape (n_f,)  [Hz]
    channels : sequence of str, optional
        Output channels (default ``model.channels``).

    Returns
    -------
    numpy.ndarray, complex, shape (n_f, n_channels, n_road_inputs)
        Columns in ``model.road_inputs`` order. [output unit per m]
    """
    f = _frequencies(frequency_hz)
    ss = check_model(model).state_space()
    m = len(model.road_inputs)
    h = frequency_response(ss, f, outputs=channels)
    return h[:, :, :m] + (2j * np.pi * f)[:, None, None] * h[:, :, m : 2 * m]


def _gd0(road: str | float) -> float:
    """G_d(n_0) [m^3] of a class or a value, at most the generators' ``MAX_GD0`` (1 m^3)
    (:func:`ridecast.road.generate.check_level`: a value in the ISO tables' 1e-6 m^3, 256
    for class C, had given full8 a heave RMS of 804 m/s^2 while the generators refused it)."""
    from ridecast.road.generate import check_level

    if isinstance(road, str):
        text = road.strip()
        if text.lower().startswith("iso8608:"):
            text = text.split(":", 1)[1]
        return check_level(text, None)
    return check_level(None, road)


def _check_speed(speed: float) -> float:
    value = as_float("speed", speed, "m/s")
    if not math.isfinite(value) or value <= 0.0:
        raise InputError(f"speed = {speed!r}: must be positive [m/s]")
    return value


def _check_length(name: str, value: float) -> float:
    length = as_float(name, value, "m")
    if not math.isfinite(length) or length <= 0.0:
        raise InputError(f"{name} = {value!r}: must be positive [m]")
    return length


def _check_waviness(waviness: float) -> float:
    """w of the road PSD n^-w, checked for every correlation (the isotropic coherence checked
    it, "full" and "independent" did not: NaN gave NaN spectra, -1 a PSD rising with n), at
    most the generators' ``MAX_WAVINESS`` (6; w = 20 had given a quarter car 3.3e6 m/s^2 RMS)."""
    from ridecast.road.generate import MAX_WAVINESS

    value = as_float("waviness", waviness)
    if not math.isfinite(value) or not 0.0 < value <= MAX_WAVINESS:
        raise InputError(
            f"waviness = {waviness!r}: must be in (0, {MAX_WAVINESS:g}] (ISO 8608: 2; measured "
            "roads 1.5-3.5) [-]"
        )
    return value


def wheel_input_spectrum(
    frequency_hz: ArrayLike,
    speed: float,
    gd0: float,
    wheelbase: float,
    track_width: float,
    *,
    correlation: str = "isotropic",
    waviness: float = 2.0,
    band: tuple[float, float] | None = None,
) -> NDArray[np.complex128]:
    """Cross-spectral matrix of the four wheels' road displacements (module docstring).

    Parameters
    ----------
    frequency_hz : array_like, shape (n_f,)  [Hz]
    speed : float
        v. [m/s]
    gd0 : float
        G_d(n_0), ISO 8608 degree of roughness. [m^3]
    wheelbase : float
        L; the rear wheels see the front tracks delayed by L / v. [m]
    track_width : float
        B, distance of the left and right tracks. [m]
    correlation : {"isotropic", "full", "independent"}
        Left/right coherence (as :func:`ridecast.road.iso8608_profiles`).
    waviness : float
        w. [-]
    band : (float, float), optional
        Spatial band [cycles/m] outside which the PSD is zero, 0 <= lower < upper <= inf;
        default the road generator's ``DEFAULT_BAND`` (0.011, 2.83). ``(0, inf)``: no limit.

    Returns
    -------
    numpy.ndarray, complex, shape (n_f, 4, 4)
        S_u[i, j] = E[U_i U_j^*] one-sided, ``CORNERS`` order. [m^2/Hz]
    """
    from ridecast.road.generate import DEFAULT_BAND, check_band, check_level, left_right_coherence

    f = _frequencies(frequency_hz)
    v = _check_speed(speed)
    gd0 = check_level(None, gd0)  # as the generators: at most MAX_GD0
    wheelbase = _check_length("wheelbase", wheelbase)
    track_width = _check_length("track_width", track_width)
    waviness = _check_waviness(waviness)
    lower, upper = check_band(DEFAULT_BAND if band is None else band, unbounded=True)
    n = f / v
    inside = (n >= lower * (1 - 1e-12)) & (n <= upper * (1 + 1e-12)) & (n > 0)
    psd = np.zeros_like(f)
    psd[inside] = gd0 * (n[inside] / 0.1) ** (-waviness) / v
    gamma = left_right_coherence(correlation, n, track_width, waviness)
    delay = np.exp(-2j * np.pi * f * wheelbase / v)
    shift = np.stack([np.ones_like(delay), np.ones_like(delay), delay, delay], axis=1)
    track = np.array([0, 1, 0, 1])
    same = track[:, None] == track[None, :]
    coherence = np.where(same[None], 1.0, gamma[:, None, None])
    return psd[:, None, None] * coherence * shift[:, :, None] * shift[:, None, :].conj()


def output_psd(
    model: Any,
    road: str | float,
    speed: float,
    frequency_hz: ArrayLike,
    track_width: float | None = None,
    correlation: str = "isotropic",
    waviness: float = 2.0,
    *,
    band: tuple[float, float] | None = None,
    lateral: str | float | None = None,
    channels: Sequence[str] | None = None,
) -> dict[str, NDArray[np.float64]]:
    """One-sided PSD of each output channel on a stationary random ISO 8608 road.

    Parameters
    ----------
    model : ridecast.models.LinearModel
    road : str or float
        ISO 8608 class ("C" or "iso8608:C", its geometric-mean G_d(n_0)) or G_d(n_0) [m^3].
    speed : float
        v. [m/s]
    frequency_hz : array_like, shape (n_f,)  [Hz]
    track_width : float, optional
        B for the coherence (default the vehicle's track width). [m]
    correlation : {"isotropic", "full", "independent"}
    waviness : float
        w. [-]
    band : (float, float), optional
        Spatial band of the road [cycles/m] (default 0.011-2.83, the road generator's).
    lateral : str or float, optional
        Class or G_d(n_0) [m^3] of the lateral road displacement (w = 2, independent of the
        vertical, same track correlation) for models with lateral road inputs; default none.
    channels : sequence of str, optional
        Default ``model.channels``.

    Returns
    -------
    dict
        channel -> PSD, shape (n_f,). [unit^2/Hz]
    """
    _check_stable(check_model(model))
    return _road_psd(
        model,
        road,
        speed,
        frequency_hz,
        track_width,
        correlation,
        waviness,
        band,
        lateral,
        channels,
    )


def _road_psd(
    model: Any,
    road: str | float,
    speed: float,
    frequency_hz: ArrayLike,
    track_width: float | None,
    correlation: str,
    waviness: float,
    band: tuple[float, float] | None,
    lateral: str | float | None,
    channels: Sequence[str] | None,
) -> dict[str, NDArray[np.float64]]:
    """:func:`output_psd` of a model whose stability its caller has checked."""
    f = _frequencies(frequency_hz)
    v = _check_speed(speed)
    vehicle = check_model(model).vehicle
    require_road_inputs(model)
    width = _check_length(
        "track_width", vehicle.track_width if track_width is None else track_width
    )
    if isinstance(channels, str):
        channels = [channels]
    names = list(model.channels) if channels is None else list(channels)
    h_road = road_frequency_response(model, f, channels=names)
    lateral_rows, weights = _road_rows(model)
    total = np.zeros((f.size, len(names)))
    parts = [(~lateral_rows, _gd0(road), _check_waviness(waviness))]
    try:  # checked on any model
        lateral_level = None if lateral is None else _gd0(lateral)
    except InputError as error:  # "road class 'Z'" had not said which road
        raise InputError(f"lateral: {error}") from None
    if lateral_level is not None and lateral_rows.any():
        parts.append((lateral_rows, lateral_level, 2.0))
    for rows, level, w in parts:
        if not rows.any():
            continue
        h_wheel = h_road[:, :, rows] @ weights[rows]  # (n_f, n_out, 4)
        s_u = wheel_input_spectrum(
            f, v, level, vehicle.wheelbase, width, correlation=correlation, waviness=w, band=band
        )
        total += np.einsum("foi,fij,foj->fo", h_wheel, s_u, h_wheel.conj()).real
    return {name: total[:, i] for i, name in enumerate(names)}


def _check_stable(model: Any, found: Sequence[Any] | None = None) -> None:
    """An InputError if a root of ``model`` diverges: its response to a random road grows
    without bound, and has no PSD or RMS (the FRF of an unstable system is no steady
    state; a statically unstable full14 had given finite RMS values). ``found``: its
    :func:`ridecast.modal.modes`, if the caller has them."""
    from ridecast.modal import modes

    for mode in modes(model) if found is None else found:
        if mode.damping_ratio is not None and mode.damping_ratio < 0:
            raise InputError(
                f"model {model.name!r} is unstable (a root at {mode.natural_frequency_hz:.4g} "
                f"Hz with zeta = {mode.damping_ratio:.3g}, mostly {mode.dominant_dof}): its "
                "response to a random road grows without bound and has no PSD or RMS"
            )


def _check_resonances(model: Any, f: NDArray[np.float64], points_per_decade: int) -> None:
    """An InputError for an undamped mode inside the grid ``f`` (its RMS is infinite); a
    RidecastWarning for a mode whose half-power bandwidth spans fewer than
    :data:`MIN_STEPS_PER_BANDWIDTH` steps of the log grid (Simpson's rule misses it)."""
    import warnings

    from ridecast.errors import RidecastWarning, user_stacklevel
    from ridecast.modal import modes

    found = modes(model)
    _check_stable(model, found)  # first: a diverging root is no resonance to resolve
    step = math.log(f[1] / f[0])
    narrow = []
    for mode in found:
        frequency = mode.damped_frequency_hz
        if mode.damping_ratio is None or not f[0] <= frequency <= f[-1]:
            continue  # free, overdamped (0 Hz) or outside the road band
        if mode.damping_ratio == 0.0:
            raise InputError(
                f"the mode at {frequency:.4g} Hz ({mode.label}) is undamped and inside the road "
                f"band ({f[0]:.3g}-{f[-1]:.3g} Hz): its response to a random road is unbounded "
                "(infinite RMS)"
            )
        if 2.0 * mode.damping_ratio < MIN_STEPS_PER_BANDWIDTH * step:
            narrow.append(mode)
    if narrow:
        worst = min(narrow, key=lambda mode: mode.damping_ratio)
        needed = math.ceil(MIN_STEPS_PER_BANDWIDTH * math.log(10) / (2 * worst.damping_ratio))
        others = f" (and {len(narrow) - 1} more)" if len(narrow) > 1 else ""
        warnings.warn(
            f"output_rms: the mode at {worst.damped_frequency_hz:.4g} Hz ({worst.label}), zeta "
            f"= {worst.damping_ratio:.2g}{others}, is too lightly damped for "
            f"{points_per_decade} points per decade: its resonance spans "
            f"{2 * worst.damping_ratio / step:.2g} grid steps, and the RMS is off by about 1e-3 "
            "at 3 steps, 1-2 % at 1-2, tens of per cent below 0.5; give points_per_decade >= "
            f"{needed} (or simulate in time)",
            RidecastWarning,
            stacklevel=user_stacklevel(),
        )


def frequency_grid(
    speed: float,
    band: tuple[float, float] | None = None,
    points_per_decade: int = POINTS_PER_DECADE,
) -> NDArray[np.float64]:
    """Log-spaced frequencies [Hz] spanning the road band at ``speed``: f = n v, n in band.

    An odd number of points (for Simpson's rule), at least ``points_per_decade`` per decade.
    """
    from ridecast.road.generate import DEFAULT_BAND, check_band

    v = _check_speed(speed)
    lower, upper = check_band(DEFAULT_BAND if band is None else band)
    integer = isinstance(points_per_decade, int | np.integer) and not isinstance(
        points_per_decade, bool
    )
    if not (integer and points_per_decade >= MIN_POINTS_PER_DECADE):
        raise InputError(
            f"points_per_decade = {points_per_decade!r}: must be an integer of at least "
            f"{MIN_POINTS_PER_DECADE} (see ridecast.frequency.POINTS_PER_DECADE)"
        )
    decades = math.log10(upper / lower)
    count = max(3, math.ceil(decades * int(points_per_decade)))
    count += 1 - count % 2
    return np.geomspace(lower * v, upper * v, count)


def output_rms(
    model: Any,
    road: str | float,
    speed: float,
    track_width: float | None = None,
    correlation: str = "isotropic",
    waviness: float = 2.0,
    *,
    band: tuple[float, float] | None = None,
    lateral: str | float | None = None,
    channels: Sequence[str] | None = None,
    points_per_decade: int = POINTS_PER_DECADE,
) -> dict[str, float]:
    """RMS of each output channel on a stationary random road, from its PSD.

    sigma^2 = int S_y(f) df over the road band [n_lo v, n_hi v] (the PSD is zero outside),
    by Simpson's rule in ln f on :func:`frequency_grid` (``points_per_decade``, default 400:
    see :data:`POINTS_PER_DECADE` for the resolution). Parameters as :func:`output_psd`,
    except that ``band`` must be finite and above 0 (the integral runs over it on a log
    grid; the n^-w road PSD's variance diverges without a lower limit). An undamped mode in
    the band is an InputError (infinite RMS); one too lightly damped for the grid (fewer
    than :data:`MIN_STEPS_PER_BANDWIDTH` steps across its half-power bandwidth, e.g. a
    wheel with a failed damper and no tyre damping) warns, naming the points_per_decade it
    needs.

    Returns
    -------
    dict
        channel -> RMS. [unit]
    """
    f = frequency_grid(speed, band, points_per_decade)
    _check_resonances(check_model(model), f, points_per_decade)  # stability included
    psd = _road_psd(
        model, road, speed, f, track_width, correlation, waviness, band, lateral, channels
    )
    log_f = np.log(f)
    return {
        name: float(math.sqrt(max(integrate.simpson(s * f, x=log_f), 0.0)))
        for name, s in psd.items()
    }
