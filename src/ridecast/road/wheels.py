"""Wheel inputs at speed: the height (and lateral displacement) under each wheel over time.

Array convention of :class:`WheelInputs`: ``time`` has shape (n_time,); every input array has
shape (4, n_time) for one road, or (n_realizations, 4, n_time) for a batch, the corner axis
in :data:`ridecast.vehicle.CORNERS` order (front_left, front_right, rear_left, rear_right).

Geometry: at time t the front wheels are at distance s0 + v t along the profile and the rear
wheels at s0 + v t - L (L the wheelbase), so the rear wheels see exactly the front input
delayed by L / v. By default s0 = distance[0] + L: the rear wheels start at the profile's
start. Left wheels run on the left track, right wheels on the right track.

Between samples the profile is interpolated linearly, and the velocity input at each time
is the exact derivative of that interpolant there: v * (z[i+1] - z[i]) / (d[i+1] - d[i]) on
the segment [d[i], d[i+1]) containing the wheel (the right-hand segment at a sample point,
the last one at the profile's end; a position within 1e-9 dx below a sample counts as on it,
so that the rounding of s0 + v t - L does not pick the segment). It is the road's rate at
the sample time, which is what the velocity samples are for: :mod:`ridecast.simulate` takes
the rate between samples as the slope of the held displacement (``rates`` of
:func:`ridecast.simulate.discretize`), and the velocity samples reach only the outputs'
direct term (the tyre damping's share of the wheel acceleration and tyre force). When each
time step lies within one segment the two agree, and integrating the velocity samples as a
first-order hold's rate, u[k+1] = u[k] + dt v[k], gives back the displacement exactly. When
a step spans several segments (a road finer than v dt: the rig's 5 ms at 20 m/s crosses two
5 cm segments) it does not: the held slope (u[k+1] - u[k]) / dt differs by 26 % RMS there on
a class C road (51 % at 30 m/s), and the point rate is the closer to the road's (a quarter
car's wheel acceleration with c_t = 300 N s/m at 20 m/s and 5 ms: 4 % RMS off a run at
0.25 ms with it, 7.5 % with the held slope, 1.8 % with :func:`spline_rate` of the samples).
Sample the road finely (dx well below the shortest wavelength of interest) if a smoother
velocity is wanted.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from numbers import Integral, Real
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ridecast.errors import InputError
from ridecast.road.profile import RoadProfile
from ridecast.road.spectrum import as_float
from ridecast.vehicle import CORNERS

#: Realisations per batch when sampling the tracks at the wheels.
SAMPLE_BATCH = 64


@dataclass(frozen=True, eq=False)
class WheelInputs:
    """Road inputs of the four wheels over time.

    Attributes
    ----------
    time
        t, shape (n_time,), starting at 0. [s]
    vertical
        Road height under each wheel, shape (4, n_time) or (n_realizations, 4, n_time). [m]
    vertical_velocity
        Its time derivative at each sample time (not the rate of the samples' first-order
        hold when a step spans several profile segments: see the module docstring). [m/s]
    lateral, lateral_velocity
        Lateral road displacement under each wheel (y to the left) and its derivative, same
        shape, or None. [m], [m/s]
    speed
        v, the forward speed (0 for a rig signal). [m/s]
    corners
        Names of the corner axis (``CORNERS``).
    front_position
        Distance of the front axle along the profile at each time, or None (rig). [m]
    wheelbase
        l_f + l_r of the vehicle the rear inputs were delayed for (:func:`wheel_inputs`), or
        None (a rig's signals); a full or half car of another wheelbase refuses them. [m]
    """

    time: NDArray[np.float64]
    vertical: NDArray[np.float64]
    vertical_velocity: NDArray[np.float64]
    lateral: NDArray[np.float64] | None = None
    lateral_velocity: NDArray[np.float64] | None = None
    speed: float = 0.0
    corners: tuple[str, ...] = CORNERS
    front_position: NDArray[np.float64] | None = None
    wheelbase: float | None = None

    @property
    def n_realizations(self) -> int | None:
        """Number of realisations of a batch, or None for a single road."""
        return None if self.vertical.ndim == 2 else int(self.vertical.shape[0])

    @property
    def dt(self) -> float:
        """Time step. [s]"""
        return float(self.time[1] - self.time[0]) if self.time.size > 1 else 0.0

    def corner(self, name: str) -> NDArray[np.float64]:
        """Vertical input of one corner, shape (n_time,) or (n_realizations, n_time). [m]"""
        if name not in self.corners:
            raise InputError(f"corner {name!r}: must be one of {', '.join(self.corners)}")
        return self.vertical[..., self.corners.index(name), :]


def _wheelbase(vehicle: Any) -> float:
    if isinstance(vehicle, Real) and not isinstance(vehicle, bool):
        wheelbase = float(vehicle)
    else:
        try:
            wheelbase = float(vehicle.wheelbase)
        except (AttributeError, TypeError, ValueError):
            raise InputError(
                f"vehicle {vehicle!r}: must be a ridecast Vehicle or a wheelbase in metres"
            ) from None
    if not math.isfinite(wheelbase) or wheelbase <= 0.0:
        raise InputError(f"wheelbase = {wheelbase!r}: must be positive [m]")
    return wheelbase


def sample_track(
    distance: NDArray[np.float64], track: NDArray[np.float64], position: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Linear interpolation of a track and its exact slope at ``position``.

    Parameters
    ----------
    distance
        Sample distances, strictly increasing, shape (n_points,). [m]
    track
        Heights, shape (..., n_points). [m]
    position
        Where to evaluate, within [distance[0], distance[-1]], any shape P. [m]

    Returns
    -------
    value
        Interpolated heights, shape (..., *P). [m]
    slope
        dz/ds of the interpolant on the segment holding each position, shape (..., *P). [-]
    """
    distance = np.asarray(distance, dtype=float)
    position = np.asarray(position, dtype=float)
    if distance.ndim != 1 or distance.size < 2 or np.any(np.diff(distance) <= 0.0):
        raise InputError("distance must be one-dimensional and strictly increasing, 2 or more")
    if np.shape(track)[-1:] != distance.shape:
        raise InputError(
            f"track has shape {np.shape(track)}: its last axis must hold the {distance.size} "
            "heights at the sample distances"
        )
    snap = 1e-9 * float(np.min(np.diff(distance)))  # as _segments rounds onto a sample
    outside = (position < distance[0] - snap) | (position > distance[-1] + snap)
    if np.any(outside):
        raise InputError(
            f"position {float(position[outside].flat[0]):g} m lies outside the track's "
            f"{distance[0]:g}..{distance[-1]:g} m: sample_track does not extrapolate"
        )
    return _interpolate(np.asarray(track, dtype=float), _segments(distance, position))


def _interpolate(
    track: NDArray[np.float64], segments: tuple[NDArray, NDArray, NDArray]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Heights and slopes of ``track`` (..., n_points) on the :func:`_segments` found."""
    index, offset, width = segments
    low = track[..., index]
    slope = (track[..., index + 1] - low) / width
    return low + slope * offset, slope


def _segments(
    distance: NDArray[np.float64], position: ArrayLike
) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]]:
    """Segment index of each position, its distance from the segment's start and the
    segment's length [m] (for :func:`sample_track`)."""
    position = np.asarray(position, dtype=float)
    # A position within 1e-9 of the smallest spacing below a sample counts as on it (and so
    # on the segment to its right): the slope at a sample does not depend on the rounding of
    # s0 + v t - L.
    snap = 1e-9 * float(np.min(np.diff(distance)))
    index = np.searchsorted(distance, position + snap, side="right") - 1
    index = np.clip(index, 0, distance.size - 2)
    start = distance[index]
    return index, position - start, distance[index + 1] - start


def sample_count(duration: float, dt: float) -> int:
    """Samples at t = 0, dt, ... up to ``duration`` [s] inclusive: floor(duration / dt) + 1,
    a duration that is a whole number of steps up to rounding (10 s / 0.005 s) keeping its
    last sample."""
    return math.floor(duration / dt * (1.0 + 1e-9)) + 1


def wheel_inputs(
    profile: RoadProfile,
    vehicle: Any,
    speed: float,
    duration: float,
    dt: float,
    *,
    start: float | None = None,
) -> WheelInputs:
    """Displacement and velocity input of each wheel driving over ``profile`` at ``speed``.

    Parameters
    ----------
    profile
        The road; a batch profile gives inputs of shape (n_realizations, 4, n_time).
    vehicle
        A :class:`ridecast.vehicle.Vehicle` (its ``wheelbase`` l_f + l_r is used) or the
        wheelbase itself. [m]
    speed
        v, constant forward speed; positive. [m/s]
    duration
        Length of the time record; the times are 0, dt, ..., n dt <= duration (plus 1e-9
        relative tolerance). [s]
    dt
        Time step. [s]
    start
        s0, distance of the front axle at t = 0; default ``distance[0] + wheelbase``. [m]

    Returns
    -------
    WheelInputs

    Raises
    ------
    InputError
        If the profile is too short: the rear wheels must start at or after its start and
        the front wheels must end at or before its end.

    Examples
    --------
    >>> import numpy as np
    >>> road = RoadProfile([0.0, 10.0], [0.0, 1.0], [0.0, 1.0])
    >>> inputs = wheel_inputs(road, 2.0, speed=1.0, duration=4.0, dt=1.0)
    >>> inputs.vertical[0]  # front left: heights at s = 2, 3, 4, 5, 6 m
    array([0.2, 0.3, 0.4, 0.5, 0.6])
    """
    wheelbase = _wheelbase(vehicle)
    speed = as_float("speed", speed, "m/s")
    dt = as_float("dt", dt, "s")
    duration = as_float("duration", duration, "s")
    if not math.isfinite(speed) or speed <= 0.0:
        raise InputError(f"speed = {speed!r}: must be positive [m/s]")
    if not math.isfinite(dt) or dt <= 0.0:
        raise InputError(f"dt = {dt!r}: must be positive [s]")
    if not math.isfinite(duration) or duration < 0.0:
        raise InputError(f"duration = {duration!r}: must be non-negative [s]")
    n_time = sample_count(duration, dt)
    if n_time > 5e8:
        raise InputError(f"duration / dt = {n_time}: too many time steps")
    time = np.arange(n_time) * dt
    first, last = float(profile.distance[0]), float(profile.distance[-1])
    s0 = first + wheelbase if start is None else as_float("start", start, "m")
    if not math.isfinite(s0):
        raise InputError(f"start = {start!r}: must be finite [m]")
    tolerance = 1e-9 * max(1.0, abs(last), abs(first))
    end = s0 + speed * time[-1]
    if s0 - wheelbase < first - tolerance:
        raise InputError(
            f"start = {s0:g} m: the rear wheels would start at {s0 - wheelbase:g} m, before the "
            f"profile's start {first:g} m; start must be >= {first + wheelbase:g} m"
        )
    if end > last + tolerance:
        raise InputError(
            f"road profile too short: {duration:g} s at {speed:g} m/s from s0 = {s0:g} m needs "
            f"the profile to reach {end:g} m, it ends at {last:g} m "
            f"(length needed from the profile's start: {end - first:g} m)"
        )
    front = np.clip(s0 + speed * time, first, last)
    rear = np.clip(front - wheelbase, first, last)

    segments = {"front": _segments(profile.distance, front)}
    segments["rear"] = _segments(profile.distance, rear)

    def corners_of(left: NDArray, right: NDArray) -> tuple[NDArray, NDArray]:
        # Realisations a batch at a time: the temporaries stay small enough to be reused.
        shape = (*left.shape[:-1], 4, time.size)
        values, velocities = np.empty(shape), np.empty(shape)
        rows = (left.reshape(-1, left.shape[-1]), right.reshape(-1, right.shape[-1]))
        value_rows = values.reshape(-1, 4, time.size)
        velocity_rows = velocities.reshape(-1, 4, time.size)
        for corner, (side, axle) in enumerate(
            ((0, "front"), (1, "front"), (0, "rear"), (1, "rear"))
        ):
            for r0 in range(0, rows[side].shape[0], SAMPLE_BATCH):
                value, slope = _interpolate(rows[side][r0 : r0 + SAMPLE_BATCH], segments[axle])
                value_rows[r0 : r0 + SAMPLE_BATCH, corner] = value
                velocity_rows[r0 : r0 + SAMPLE_BATCH, corner] = slope * speed
        return values, velocities

    vertical, vertical_velocity = corners_of(profile.left, profile.right)
    lateral = lateral_velocity = None
    if profile.has_lateral:
        lateral, lateral_velocity = corners_of(profile.left_lateral, profile.right_lateral)
    return WheelInputs(
        time=time,
        vertical=vertical,
        vertical_velocity=vertical_velocity,
        lateral=lateral,
        lateral_velocity=lateral_velocity,
        speed=speed,
        front_position=front,
        wheelbase=wheelbase,
    )


#: Four-post-rig patterns: signs of each corner's displacement (CORNERS order). Positive
#: signal = heave up; pitch nose down (front down, rear up: positive pitch, ISO 8855); roll
#: left side up (positive roll, ISO 8855); warp front-left and rear-right up.
RIG_PATTERNS: dict[str, tuple[float, float, float, float]] = {
    "heave": (1.0, 1.0, 1.0, 1.0),
    "pitch": (-1.0, -1.0, 1.0, 1.0),
    "roll": (1.0, -1.0, 1.0, -1.0),
    "warp": (1.0, -1.0, -1.0, 1.0),
}


def spline_rate(time: ArrayLike, values: ArrayLike) -> NDArray[np.float64]:
    """Rate of a sampled signal: the derivative of the not-a-knot cubic spline through the
    samples, along the last axis. [unit of values / s]

    Fourth-order accurate: at 30 Hz and 200 Hz sampling it errs by 0.5 % (at 10 Hz 5e-5),
    where the second-order central differences of ``numpy.gradient`` are 14 % low (1.6 %).
    Needs at least 2 samples (a straight line for 2, a parabola for 3).
    """
    from scipy.interpolate import CubicSpline

    time = np.asarray(time, dtype=float)
    return CubicSpline(time, np.asarray(values, dtype=float), axis=-1)(time, 1)


def largest_time_step(speed: float) -> float:
    """Largest sample interval [s] of wheel inputs at ``speed`` [m/s]: two samples on the
    shortest wavelength of the ISO 8608 band (:data:`ridecast.road.generate.DEFAULT_BAND`,
    0.353 m), i.e. 0.5 / (2.83 / m) / speed; 0.00883 s at 20 m/s.

    Coarser, the wheel inputs skip (alias) the road between samples. Measured on a class C
    road, quarter car: wheel acceleration RMS 3 % low at v dt = 0.16 m, 15 % at 0.4 m, 86 %
    at 1 m.
    """
    from ridecast.road.generate import DEFAULT_BAND

    return 0.5 / DEFAULT_BAND[1] / speed


def coarse_time_step(dt: float, speed: float) -> str | None:
    """What is wrong with sampling wheel inputs every ``dt`` [s] at ``speed`` [m/s], the
    remedy left to the caller (None: fine, ``dt <= largest_time_step(speed)``). The one check
    of ``ridecast rig`` and ``simulate`` (an error) and of ``ridecast forecast`` on a rig's
    records (a warning)."""
    from ridecast.road.generate import DEFAULT_BAND

    largest = largest_time_step(speed)
    if dt <= largest:
        return None
    return (
        f"at {speed!r} m/s the wheels move {speed * dt:.3g} m per step, more than half the "
        f"shortest road wavelength ({1 / DEFAULT_BAND[1]:.3g} m)"
    )


def rig_pattern(pattern: str, signal: ArrayLike) -> NDArray[np.float64]:
    """Four-post-rig actuator displacements for a pattern: shape (4, *signal.shape).

    Each wheel moves by +signal or -signal (``RIG_PATTERNS``): heave all in phase; pitch
    front against rear; roll left against right; warp diagonals against each other (the
    wheels "in/out of phase").

    Examples
    --------
    >>> rig_pattern("warp", [0.01])[:, 0]
    array([ 0.01, -0.01, -0.01,  0.01])
    """
    if pattern not in RIG_PATTERNS:
        raise InputError(f"rig pattern {pattern!r}: must be one of {', '.join(RIG_PATTERNS)}")
    values = np.asarray(signal, dtype=float)
    signs = np.asarray(RIG_PATTERNS[pattern]).reshape((4,) + (1,) * values.ndim)
    return signs * values


def rig_inputs(
    pattern: str, time: ArrayLike, displacement: ArrayLike, velocity: ArrayLike | None = None
) -> WheelInputs:
    """Four-post-rig :class:`WheelInputs` (speed 0) from one signal and a pattern.

    Parameters
    ----------
    pattern
        "heave", "pitch", "roll" or "warp".
    time
        t, increasing, shape (n_time,). [s]
    displacement
        Actuator displacement signal, shape (n_time,). [m]
    velocity
        Its derivative [m/s]; default :func:`spline_rate` (fourth order). Give the exact one
        when known (:func:`ridecast.road.events.sine_signal` returns both).
    """
    t = np.asarray(time, dtype=float)
    z = np.asarray(displacement, dtype=float)
    if t.ndim != 1 or t.size < 2 or z.shape != t.shape:
        raise InputError(
            f"time {t.shape} and displacement {z.shape} must be 1-D of the same length >= 2"
        )
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(z)) and np.all(np.diff(t) > 0.0)):
        raise InputError("time must increase strictly; time and displacement must be finite")
    v = spline_rate(t, z) if velocity is None else np.asarray(velocity, float)
    if v.shape != t.shape:
        raise InputError(f"velocity {v.shape} must have the shape of time {t.shape}")
    if not np.all(np.isfinite(v)):
        raise InputError(f"velocity: value {float(v[~np.isfinite(v)][0])} is not finite [m/s]")
    return WheelInputs(
        time=t,
        vertical=rig_pattern(pattern, z),
        vertical_velocity=rig_pattern(pattern, v),
        speed=0.0,
    )


#: Largest sample spacing of a road generated for a run. [m] (7 samples on the shortest
#: wavelength of the ISO 8608 band, 0.35 m.)
MAX_ROAD_SPACING = 0.05

#: Road content [Hz] a road file must reach at the speed, v / (2 dx) at its largest spacing
#: dx, for :func:`road_wheel_inputs` not to warn: a car's wheel hop (10-15 Hz). Between its
#: samples a file is linear, so a spacing of 0.25 m (a profilometer's) holds 40 Hz at 20
#: m/s, 10 Hz at 5 m/s; distances in mm read as m (dx = 50 m) 0.2 Hz.
MIN_ROAD_FILE_FREQUENCY = 15.0


#: RMS [m] of a road file's track about its straight line above which the heights are asked
#: whether they are in mm: a generated class H road, ISO 8608's roughest, has 0.49 m (0.7 m
#: at the class's upper limit); a class C road's 0.016 m in mm reads 16.
ROAD_FILE_MAX_RMS = 1.0


def _warn_road_file_units(profile: RoadProfile) -> None:
    """Warn when a road file's units look slipped, as ``ridecast road --input`` asks of the
    same file: heights far rougher than any road (:data:`ROAD_FILE_MAX_RMS`: in mm?), a
    spacing finer than profiles are sampled (distances in km?)."""
    import warnings

    from ridecast.errors import RidecastWarning, user_stacklevel
    from ridecast.road.analysis import UNIT_HINT_SPACING

    hints = []
    distance = profile.distance
    for name in ("left", "right"):
        heights = getattr(profile, name)
        slope, intercept = np.polyfit(distance, heights, 1)
        rms = float(np.sqrt(np.mean((heights - slope * distance - intercept) ** 2)))
        if rms > ROAD_FILE_MAX_RMS:
            hints.append(
                f"its {name} track varies by {rms:.3g} m RMS about its straight line, rougher "
                f"than any road (ISO 8608 class H: about 0.5 m): heights in mm? (they must "
                "be in m)"
            )
    spacing = float(np.min(np.diff(distance)))
    if spacing < UNIT_HINT_SPACING:
        hints.append(
            f"it is sampled every {spacing:.3g} m, finer than road profiles are "
            f"({UNIT_HINT_SPACING * 1e3:g} mm and more): distances in km? (they must be in m)"
        )
    for hint in hints:
        warnings.warn(f"the road file: {hint}", RidecastWarning, stacklevel=user_stacklevel())


def _warn_coarse_road_file(profile: RoadProfile, speed: float) -> None:
    """Warn when a road file's spacing leaves the wheel hop without road content at
    ``speed`` (:data:`MIN_ROAD_FILE_FREQUENCY`): the run goes on, on a road smoother than
    the one meant (distances in mm read as m)."""
    import warnings

    from ridecast.errors import RidecastWarning, user_stacklevel

    spacing = float(np.max(np.diff(profile.distance)))
    reach = float(speed) / (2.0 * spacing)
    if reach < MIN_ROAD_FILE_FREQUENCY:
        hint = " (distances in mm? they must be in m)" if spacing > 10.0 else ""
        warnings.warn(
            f"the road file is sampled every {spacing:.3g} m (at most): at {float(speed):g} "
            f"m/s its road reaches v / (2 dx) = {reach:.3g} Hz, below a car's wheel hop "
            f"(10-15 Hz), which it then leaves unexcited{hint}",
            RidecastWarning,
            stacklevel=user_stacklevel(),
        )


def road_wheel_inputs(
    vehicle: Any,
    speed: float,
    duration: float,
    *,
    dt: float,
    road: str | None = None,
    road_file: str | Any | None = None,
    seed: int | None = None,
    realizations: int = 1,
    lateral_class: str | None = None,
    progress: Callable[[float], Any] | None = None,
) -> WheelInputs:
    """The wheel inputs of ``vehicle`` at ``speed`` on a road given as ``"iso8608:CLASS"``
    (generated, seeded) or as a road file: what ``ridecast simulate``, ``compare``, ``rig``
    and ``case-study`` drive on.

    Parameters
    ----------
    vehicle
        Gives the wheelbase (rear delay) and the track width (left/right coherence): a
        :class:`ridecast.vehicle.Vehicle`, or for a ``road_file`` the wheelbase itself. [m]
    speed, duration, dt
        Forward speed [m/s], record length [s], sample interval [s].
    road
        ``"iso8608:C"`` (any class A-H): a random ISO 8608:2016 road on two tracks with
        isotropic coherence at the vehicle's track width
        (:func:`ridecast.road.iso8608_profiles`), just long enough for the run, its spacing
        the largest divisor of ``speed * dt`` not above :data:`MAX_ROAD_SPACING`. The
        first-order hold then reproduces the profile exactly at the rear wheels, which start
        at its first sample, and at the front wheels when the wheelbase is a whole number of
        spacings (20 m/s, 1 ms and 2.6 m: 130); otherwise the front wheels' samples are
        linear interpolations between the profile's (17.3 m/s, 1.1 ms: 1e-3 of the height's
        RMS, 10 % of the rate's, which only tyre damping feels).
    road_file
        A road CSV file instead (:func:`ridecast.road.read_road_csv`).
    seed
        Seed of the generated road (None: :data:`ridecast.names.DEFAULT_SEED`).
    realizations
        Independent generated roads (a batch), >= 1; 1 for a road file.
    lateral_class
        Class of the lateral roughness of a generated road (None: vertical only).
    progress
        Called with the fraction of the generated roads done (0..1]).
    """
    from ridecast.road.generate import MAX_PROFILE_SAMPLES, iso8608_profiles
    from ridecast.road.profile import read_road_csv

    problems = []
    if (road is None) == (road_file is None):
        problems.append("road: give exactly one of road='iso8608:CLASS' or road_file")
    positive = (("speed", speed, "m/s"), ("duration", duration, "s"), ("dt", dt, "s"))
    for name, value, unit in positive:
        if not (isinstance(value, Real) and math.isfinite(value) and value > 0):
            problems.append(f"{name} = {value!r}: must be a finite number > 0 [{unit}]")
    if not problems and dt >= duration:
        problems.append(f"dt = {dt!r} s: must be smaller than duration = {duration!r} s")
    whole = isinstance(realizations, Integral) and not isinstance(realizations, bool)
    if not (whole and realizations >= 1):
        problems.append(f"realizations = {realizations!r}: must be an integer >= 1")
    if road_file is not None and (realizations != 1 or seed is not None or lateral_class):
        problems.append("realizations, seed and lateral_class apply to a generated road")
    if problems:
        raise InputError(problems)
    wheelbase = _wheelbase(vehicle)
    if road_file is not None:
        profile = read_road_csv(road_file)
        _warn_road_file_units(profile)
        _warn_coarse_road_file(profile, speed)
        return wheel_inputs(profile, vehicle, speed, duration, dt)
    track_width = getattr(vehicle, "track_width", None)
    if track_width is None:
        raise InputError(
            f"vehicle {vehicle!r}: a generated road needs the track width (the tracks' "
            "coherence) too: give a ridecast Vehicle, or drive a road_file"
        )
    kind, _, road_class = str(road).partition(":")
    if kind.strip().lower() != "iso8608" or not road_class.strip():
        raise InputError(f"road = {road!r}: must be iso8608:CLASS with CLASS one of A-H")
    step = speed * dt
    spacing = step / math.ceil(step / MAX_ROAD_SPACING)
    steps = math.ceil((speed * duration + wheelbase + spacing) / spacing)
    if steps > MAX_PROFILE_SAMPLES:
        raise InputError(
            f"speed = {speed!r} m/s, dt = {dt!r} s: the road, sampled every speed x dt = "
            f"{spacing:.3g} m (or a divisor of it up to {MAX_ROAD_SPACING:g} m), must cover "
            f"the wheelbase {wheelbase:g} m and speed x duration = {speed * duration:.3g} m: "
            f"{steps:.3g} samples, more than {MAX_PROFILE_SAMPLES / 1e6:g} million; raise the "
            "speed or dt"
        )
    length = spacing * steps
    profile = iso8608_profiles(
        road_class.strip().upper(),
        length,
        spacing,
        realizations=realizations,
        track_width=track_width,
        seed=seed,
        lateral_class=lateral_class,
        progress=progress,
    )
    if realizations == 1:
        profile = profile.realization(0)
    return wheel_inputs(profile, vehicle, speed, duration, dt)
