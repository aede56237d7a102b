"""Full-vehicle forecasts from quarter-car rig records, and what they are worth.

Given the four corners' rig records (:mod:`ridecast.rig`) and the vehicle's body parameters,
estimate the full vehicle's body motion: ``heave_acc`` [m/s^2], ``roll_acc``, ``pitch_acc``
[rad/s^2], ``seat_acc`` [m/s^2] (if the vehicle has a seat) and ``<corner>_body_acc``
[m/s^2], the body acceleration above each wheel (the channel names of ``ridecast simulate``).
Lateral and yaw accelerations are not forecast: the rig records hold vertical data only.

Methods (:data:`METHODS`)
-------------------------
``paper`` -- the forecasting loop of Wu 2020 (Fig. 2, Eqs. 45-49), with the interpretations
    it needs written down (the paper leaves them open):

    1. *Pre-estimates* (Eqs. 45, 47, 48; Eq. 45 read as the vertical one, erratum 2):
       ``z''_c = s_1 (z_e1 + z_e2 + z_e3 + z_e4) / (4 t_s^2)``,
       ``theta'' = s_3 atan([(z_e3 + z_e4) - (z_e1 + z_e2)] / [2 (l_f + l_r)]) / t_s^2``,
       ``phi'' = s_4 atan([l_f (z_e4 - z_e3) + l_r (z_e2 - z_e1)] / [L (l_1 + l_2)]) / t_s^2``
       (L = l_f + l_r),
       with the paper's corner indices (:data:`ridecast.vehicle.PAPER_CORNER_INDEX`: 1 front
       right, 2 front left, 3 rear right, 4 rear left), z_ei the rig's ``road`` columns. The
       paper does not define t_s; we take the sample interval (any other constant is absorbed
       by the fitted s_j). The atan's argument is read as the whole fraction (the road plane's
       pitch and roll angles). Eq. 48 as printed is left minus right ((z_e2 - z_e1), corner 1
       on the right), i.e. the ISO roll, opposite to the paper's own roll sign (Eq. 6, right
       side up): it is used as the ISO roll; the fitted s_4 would absorb the sign anyway.
       Lateral and yaw pre-estimates (Eqs. 46, 49) are not formed: the rig records carry no
       lateral data, so there is nothing to fit s_2, s_5 against.
    2. *Pre-estimated quarter-car accelerations* (Eqs. 6-9, 29-32, 37-40 with gamma_i = 0,
       vertical forces only): the rigid-body corner acceleration z''_ci = z''_c - x_i theta''
       + y_i phi'' and the paper's correction give z''_i,pre = z''_ci + dz''_ci =
       (z''_ci + F_i / m_ci) / 2 (Eqs. 37-40 rearranged;
       :func:`ridecast.decouple.corner_vertical_motion` and
       :func:`ridecast.decouple.quarter_car_acceleration`).
       **Erratum 8** (corner forces statically indeterminate with vertical forces only): the
       F_i are the rig's measured ``suspension_force`` columns; when a corner has none,
       ``F_i = m_ci * sprung_acc`` -- the extra assumption that the rig's sprung mass moves
       freely on its guides, so that the suspension is the only dynamic force on it.
    3. *The loop* ("adjust s_j until the difference between pre-estimated and tested
       quarter-car accelerations is below a threshold") is solved at its fixed point: s_1,
       s_3, s_4 by linear least squares of z''_i,pre - z''_i,real over the four corners and
       all samples (the z''_i,pre are linear in s_j). The fitted s_j and the remaining
       relative RMS difference are reported (``details``); they say how far the paper's
       road-proportional pre-estimates are from the measured accelerations (a body
       acceleration is not proportional to the road displacement under it: the
       pre-estimates have no dynamics). The paper fits s_j "in the passive mode" and says
       to give them "a small value" when the suspension is controlled, without a value;
       ridecast fits them on active rigs too (only ``paper-pre`` depends on them). With no
       roll input (one track under both sides of a symmetric car) s_4 is undetermined and
       reads 0.
    4. *Corrected body motion* (the forecast): the body accelerations that make the
       pre-estimated quarter-car accelerations equal the measured ones, sample by sample:
       z''_ci = 2 z''_i,real - F_i / m_ci (Eqs. 29-40 inverted), then Eqs. 6-9 solved for
       (z''_c, theta'', phi'') by least squares weighted by the corner masses m_ci. With the
       lever-rule masses this weighting makes the three unknowns uncouple: z''_c =
       sum(m_ci z''_ci) / m_c (Eq. 20), theta'' = -sum(m_ci x_i z''_ci) / (m_c l_f l_r),
       phi'' = sum(m_ci y_i z''_ci) / (m_c l_1 l_2); the fourth (warp) pattern of the corners
       is the residual (with l_1 = l_2 the pitch is then (rear axle mean - front axle mean) /
       wheelbase, the naive split's pitch, identically). Note: on a rig whose sprung mass
       moves freely, F_i = m_ci z''_i,real, so this step reduces to z''_ci = z''_i,real:
       the corrected body motion is the lever-rule rigid-body fit of the measured
       quarter-car accelerations, and the pre-estimates (and s_j) do not enter it. It is
       exact when the full car's corners move as the quarter cars (dynamic index 1,
       identical tracks), biased otherwise.

``paper-pre`` -- the s_j-fitted pre-estimates of step 3 themselves, the literal reading of
    "the three motions of the full car body can be obtained" (for comparison).

``naive`` -- each corner carries one quarter of the body mass: heave is the plain mean of the
    four measured sprung accelerations, pitch the difference of the rear and front axle means
    over the wheelbase, roll that of the left and right side means over the track.

``forces`` -- Newton-Euler for the body (Wu 2020, Eqs. 1, 3, 4 forward, with the real
    inertias): the four measured corner forces F_i (step 2 above) act on the rigid body at
    the corner points, the seat (if any) rides on it through its cushion. This replays the
    quarter cars' forces open loop: exact when the full car's corners move as the quarter
    cars did (dynamic index 1, see :mod:`ridecast.decouple`), otherwise biased.

``assembly`` -- the better forecast: the four rig corners are *identified* and assembled with
    the vehicle's real body (mass, inertias, geometry, seat) into the 8-DOF (or 7-DOF) full car
    of :mod:`ridecast.models`, driven by the rig's road columns. Identification per corner
    (:func:`identify_corner`, :func:`identify_tire`): the suspension force F_i (step 2)
    regressed by least squares on the travel s and its rate s': F = -k s - c s', in a band
    that holds the body mode and the wheel hop (:data:`SUSPENSION_FIT_BAND`; a fit that leaves
    much of the force unexplained warns, :data:`SUSPENSION_FIT_RESIDUAL`); the tyre from
    the tyre force the record implies, F_t = F_i + m_u a_u, regressed on the tyre deflection and
    its rate; the unsprung mass from ``rig.toml`` (else the vehicle file). A tyre that cannot be
    identified (a record shorter than 3.3 s, a rig sampled below 50 Hz, a poor fit) is taken
    from the vehicle file, with a warning; an identified tyre stiffness more than 5 % off the
    file's is used, with a warning. For a corner declared active in ``rig.toml`` (``active =
    true``) the regression cannot separate the passive part from the actuator's force (the law
    correlates with the travel rate), so its passive k, c come from the vehicle file and the
    rest of the measured force, F - (-k s - c s') -- the actuator's force on the rig -- is
    replayed open loop as the corner's actuator force (an approximation: a feedback law would
    react to the full car's motion, not the quarter car's). Given a control law
    (``controller=``) the assembled car is instead simulated in closed loop under it: the law
    the active corners ran, or, on a passive rig, a law to forecast (what the car the rig
    measured would do under it). For passive linear corners the assembled model is the full
    vehicle itself, so the forecast is exact up to the identification error: this is what a
    physically consistent forecast from quarter-car tests can do, given the body's mass,
    inertias and geometry (which every method here needs).

Forecast error (:func:`forecast_error`): each method against a direct simulation of the
full vehicle (8-DOF with a seat, 7-DOF without) on the same wheel inputs -- the rig's road
columns -- channel by channel: relative RMS error rms(f - r) / rms(r) and relative peak
error (max|f| - max|r|) / max|r| (signed: positive means the forecast overstates the peak).

Seat: for ``paper``, ``paper-pre`` and ``naive`` the seat acceleration is the body point
(l_4, l_3) acceleration filtered by the seat's own base-excitation transfer function
(c s + k) / (m s^2 + c s + k) (the seat's reaction on the body is neglected);
``forces`` and ``assembly`` include the seat in the body model.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ridecast.errors import InputError, RidecastWarning, user_stacklevel
from ridecast.models import GRAVITY
from ridecast.names import FORECAST_METHODS
from ridecast.rig import RigRecords
from ridecast.road import spline_rate
from ridecast.vehicle import CORNERS, PAPER_CORNER_INDEX, Vehicle

METHODS = FORECAST_METHODS

#: A reference channel with a smaller RMS [SI] is treated as zero (no relative error):
#: e.g. roll of a symmetric car on identical tracks, which is round-off (1e-15).
ZERO_REFERENCE_RMS = 1e-9

#: Channels a forecast holds (``seat_acc`` only for a vehicle with a seat).
BODY_CHANNELS = ("heave_acc", "roll_acc", "pitch_acc")


@dataclass(frozen=True, eq=False)
class Forecast:
    """A full-vehicle forecast.

    Attributes
    ----------
    method : one of :data:`METHODS`.
    time : sample times (n_t,). [s]
    channels : name -> values (n_t,), SI (m/s^2, rad/s^2).
    details : method-specific numbers (fitted s_j, identified corners, ...) and
        ``warnings`` (:func:`consistency_warnings`), JSON-ready.
    """

    method: str
    time: NDArray[np.float64]
    channels: dict[str, NDArray[np.float64]]
    details: dict[str, Any] = field(default_factory=dict)

    def to_csv(self, path: str | Path) -> None:
        """Write ``time`` and the channels as CSV (SI units, angles in rad, 10 significant
        digits)."""
        names = ["time", *self.channels]
        table = np.column_stack([self.time, *self.channels.values()])
        try:
            with open(path, "w", encoding="utf-8", newline="") as handle:
                handle.write(
                    f"# ridecast forecast, method {self.method}; SI units, angles in rad\n"
                )
                handle.write(",".join(names) + "\n")
                np.savetxt(handle, table, fmt="%.10g", delimiter=",")
        except OSError as error:
            raise InputError(f"--out {str(path)!r}: cannot write ({error})") from None


# --------------------------------------------------------------------------------------------
# Geometry helpers


def _positions(vehicle: Vehicle) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    xy = np.array([vehicle.corner_position(c) for c in CORNERS])
    return xy[:, 0], xy[:, 1]


def corner_kinematics(vehicle: Vehicle) -> NDArray[np.float64]:
    """Matrix G (4 x 3): corner body-point accelerations = G @ (heave, roll, pitch) accelerations.

    Rows in CORNERS order: z_ci = z_c + y_i phi - x_i theta (Wu 2020, Eqs. 6-9 in ISO 8855
    signs; x forward, y left).
    """
    x, y = _positions(vehicle)
    return np.column_stack([np.ones(4), y, -x])


def body_from_corners(
    vehicle: Vehicle, corner_acc: NDArray[np.float64], weights: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Weighted least-squares solution of Eqs. 6-9 for (heave, roll, pitch) accelerations.

    Parameters
    ----------
    corner_acc : (4, n_t) corner body-point accelerations, CORNERS order. [m/s^2]
    weights : (4,) positive weights (the corner masses for the paper method, equal for naive).

    Returns
    -------
    (3, n_t): heave [m/s^2], roll, pitch [rad/s^2].
    """
    g = corner_kinematics(vehicle)
    w = np.sqrt(np.asarray(weights, dtype=float))[:, None]
    solution, *_ = np.linalg.lstsq(w * g, w * corner_acc, rcond=None)
    return solution


def _body_channels(
    vehicle: Vehicle, time: NDArray[np.float64], body: NDArray[np.float64]
) -> dict[str, NDArray[np.float64]]:
    """heave/roll/pitch, seat (through the seat transfer function) and corner channels."""
    channels = {"heave_acc": body[0], "roll_acc": body[1], "pitch_acc": body[2]}
    if vehicle.seat is not None:
        s = vehicle.seat
        base = body[0] + s.y * body[1] - s.x * body[2]
        channels["seat_acc"] = seat_response(vehicle, time, base)
    g = corner_kinematics(vehicle)
    corner_acc = g @ body
    for index, corner in enumerate(CORNERS):
        channels[f"{corner}_body_acc"] = corner_acc[index]
    return channels


def seat_response(
    vehicle: Vehicle, time: NDArray[np.float64], base_acc: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Seat acceleration from the body point's acceleration under it. [m/s^2]

    Base excitation of the seat's mass m on its cushion (k, c): the transfer function
    (c s + k) / (m s^2 + c s + k) maps base to seat displacement, hence also base to seat
    acceleration. From rest, first-order hold between samples (``scipy.signal.lsim``).
    """
    from scipy import signal

    s = vehicle.seat
    system = signal.TransferFunction([s.damping, s.stiffness], [s.mass, s.damping, s.stiffness])
    # lsim wants equal steps to round-off: rebuilt from the step, not the clock's times (at a
    # Unix timestamp, 1.7e9 s, doubles hold a 5 ms step only to 2e-7 s).
    n = len(time)
    uniform = np.arange(n) * ((float(time[-1]) - float(time[0])) / (n - 1))
    _, out, _ = signal.lsim(system, base_acc, uniform, interp=True)
    return np.asarray(out, dtype=float)


def _check(records: RigRecords, vehicle: Vehicle) -> None:
    if not isinstance(records, RigRecords):
        raise InputError("records: must be RigRecords (ridecast.rig.read_rig)")
    if not isinstance(vehicle, Vehicle):
        raise InputError("vehicle: must be a ridecast Vehicle (ridecast.load_vehicle)")


#: Relative difference between a rig's sprung mass and the vehicle's equivalent corner mass
#: above which :func:`consistency_warnings` warns.
MASS_MISMATCH_TOLERANCE = 0.01

#: Relative RMS difference between a measured suspension force and sprung mass x sprung
#: acceleration above which :func:`consistency_warnings` warns (2 % noise on both gives 3 %).
FORCE_MISMATCH_TOLERANCE = 0.1


#: Band [Hz] of the check that the travel is the second integral of sprung_acc - unsprung_acc
#: (:func:`consistency_warnings`; its upper edge at most 0.3 x the sample rate).
KINEMATIC_CHECK_BAND = (1.0, 20.0)

#: Ratio of the two sides of that check outside which :func:`consistency_warnings` warns: a
#: unit slip is a factor of 9.81 or 1000; 2 % noise on every channel moves it by under 1 %.
KINEMATIC_CHECK_RATIO = 2.0

#: A scale of one accelerometer in that check (the fit s = a I(z_s'') - b I(z_u'')) within
#: this factor of g = 9.81 or 1 / g is said to be the unit slip it looks like (g read as
#: m/s^2, or the reverse): with 20 % noise on every channel a g slip reads 8.3-11.1. Other
#: scales are not said: records of an on/off damper without a valve lag (sliding, see
#: :func:`ridecast.control.ideal_on_off`), whose sampled accelerations chatter, read -1.5 to
#: 0.95 (and had been asked "is the unit of sprung_acc right?").
G_SLIP_FACTOR = 1.5

#: Share of the residual of the fit with a = b = 1 that the free fit may leave for its scales
#: to be read at all (:func:`_kinematic_check`).
G_SLIP_RESIDUAL = 0.25

#: Band [Hz] of the check that the wheel follows the road (:func:`consistency_warnings`):
#: above the body mode and below the wheel hop a tyre on the road moves the wheel with it.
ROAD_CHECK_BAND = (1.0, 5.0)

#: Ratio of the second integral of unsprung_acc to the road in that band outside which
#: :func:`consistency_warnings` warns: a road in mm read as m gives 0.001. With 20 % noise on
#: every channel it stays within 0.97-1.44 on ISO 8608 roads (wu2020 and mpe2023, classes
#: A-E, 5-35 m/s, passive and skyhook) and 1.7 on a 0.5-20 Hz swept sine.
ROAD_CHECK_RATIO = 3.0

#: Least share of the road's variance above the band's lower edge that must lie in the band
#: for that check to tell: a road with only leakage there (a sine at 8 Hz, a 5-20 Hz sweep)
#: leaves the accelerometer's noise, integrated twice, to dominate (ratios 7-40 with 20 %
#: noise).
ROAD_CHECK_SHARE = 0.25

#: Lowest rig sample rate [Hz] :func:`consistency_warnings` takes without a warning: its
#: Nyquist frequency reaches a car's wheel hop (10-15 Hz). For a record over 1000 s long the
#: warning asks whether the time is in ms read as s (a 10 s test at 200 Hz then reads
#: 10 000 s at 0.2 Hz).
MIN_SAMPLE_RATE = 30.0

#: Shortest rig record [s] :func:`consistency_warnings` takes without a warning: two periods
#: of a body mode near 1 Hz, the least a record of ride can hold. A shorter one sampled at
#: :data:`UNUSUAL_SAMPLE_RATE` or faster is asked whether its time in s was declared as ms (a
#: 10 s test at 200 Hz then reads 0.01 s at 200 kHz).
MIN_RECORD_DURATION = 2.0

#: Sample rate [Hz] above which a short rig record is asked about the unit of its time.
UNUSUAL_SAMPLE_RATE = 10_000.0

#: |mean| / RMS about the mean of a rig acceleration above which :func:`consistency_warnings`
#: warns: the larger of this and 1 / (T x 1 Hz) for a record of T seconds. The mean
#: acceleration is (v(T) - v(0)) / T, small for a mass vibrating about rest: for a body
#: motion at f about 1 / (pi f T) of the RMS at most (wu2020's virtual rig on classes A-E at
#: 5-35 m/s over 1-10 s: at most 0.12; a 1.2 Hz sine over 1 s: 0.26). An offset such as
#: gravity left in a DC-coupled accelerometer's signal gives 5-50.
ACCELERATION_OFFSET_RATIO = 0.25


def _band_pass(time: NDArray, band: tuple[float, float]) -> tuple[NDArray | None, float]:
    """The zero-phase band-pass of the record checks and fits: 2nd-order Butterworth
    sections over ``band`` [Hz], its upper edge at most 0.3 x the sample rate; and that edge.
    None when the edge is not above the lower one by half an octave."""
    from scipy import signal

    fs = 1.0 / float(time[1] - time[0])
    high = min(band[1], 0.3 * fs)
    if high < 1.5 * band[0]:
        return None, high
    return signal.butter(2, (band[0], high), "bandpass", fs=fs, output="sos"), high


def _second_integral(time: NDArray, acceleration: NDArray) -> NDArray:
    """The second integral [m] of an acceleration [m/s^2] sampled at ``time``, of its cubic
    spline (from 0 and 0 at the first sample): what the record checks compare."""
    from scipy.interpolate import CubicSpline

    return CubicSpline(time, acceleration).antiderivative(2)(time)


def _kinematic_check(
    time: NDArray, travel: NDArray, sprung: NDArray, unsprung: NDArray
) -> tuple[float, float, float, float] | None:
    """RMS of s over RMS of the second integral of z_s'' - z_u'', their correlation, and the
    scales a, b of the least-squares fit s = a I(z_s'') - b I(z_u'') (I the second
    integral), all band-passed to :data:`KINEMATIC_CHECK_BAND` (s = z_s - z_u, so 1, 1, 1 and
    1 for a consistent record; integrating the accelerations, not differentiating the travel,
    keeps the noise down); None when the record cannot tell.

    The scales tell a unit slip of one accelerometer, which the ratio and the correlation do
    not: with one corner's sprung_acc in g read as m/s^2, the ratio of the paper's car is
    1.2-1.5 and the correlation 0.3-0.9 (20 % noise on every channel gives 0.7), but a is 9.8
    (b 1.0); with 20 % noise on every channel a and b stay within 0.56-1.37. They are given
    (else 1 and 1) only where they fit the travel much better than 1 and 1 do, leaving at
    most :data:`G_SLIP_RESIDUAL` of that fit's residual: a g slip leaves 0-0.08 of it
    (0.51 at most with 20 % noise), while the chattering samples of a sliding on/off damper
    (:func:`ridecast.control.ideal_on_off`), whose scale is not determined, leave 0.29-0.96.
    ``sprung``, ``unsprung``: the second integrals I(z_s''), I(z_u'') (:func:`_second_integral`)."""
    from scipy import signal

    sections, high = _band_pass(time, KINEMATIC_CHECK_BAND)
    if sections is None or high <= 2.0 * KINEMATIC_CHECK_BAND[0] or time.size < 100:
        return None
    measured = signal.sosfiltfilt(sections, travel)
    sprung, unsprung = signal.sosfiltfilt(sections, np.vstack([sprung, unsprung]), axis=1)
    integrated = sprung - unsprung
    rms_integrated = float(np.sqrt(np.mean(integrated**2)))
    rms_measured = float(np.sqrt(np.mean(measured**2)))
    if rms_integrated == 0.0 or rms_measured == 0.0:
        return None
    correlation = float(np.mean(measured * integrated)) / (rms_measured * rms_integrated)
    design = np.column_stack([sprung, -unsprung])
    scale = np.linalg.norm(design, axis=0)
    if np.any(scale == 0.0):
        a = b = 1.0
    else:
        solution, *_ = np.linalg.lstsq(design / scale, measured, rcond=None)
        a, b = (float(value) for value in solution / scale)
        free = float(np.mean((measured - a * sprung + b * unsprung) ** 2))
        if free > G_SLIP_RESIDUAL * float(np.mean((measured - integrated) ** 2)):
            a = b = 1.0
    return rms_measured / rms_integrated, correlation, a, b


def _road_check(time: NDArray, road: NDArray, wheel: NDArray) -> float | None:
    """RMS of ``wheel``, the second integral of z_u'' (:func:`_second_integral`), over RMS
    of the road, both band-passed to :data:`ROAD_CHECK_BAND`, where a tyre on the road makes
    them about equal;
    None when the record cannot tell (band out of reach, or less than
    :data:`ROAD_CHECK_SHARE` of the road's variance above the band's lower edge in it)."""
    from scipy import signal

    sections, _ = _band_pass(time, ROAD_CHECK_BAND)
    if sections is None or time.size < 100:
        return None
    fs = 1.0 / float(time[1] - time[0])
    above = signal.butter(2, ROAD_CHECK_BAND[0], "highpass", fs=fs, output="sos")
    in_band = signal.sosfiltfilt(sections, road)
    total = float(np.mean(signal.sosfiltfilt(above, road) ** 2))
    if total == 0.0 or float(np.mean(in_band**2)) < ROAD_CHECK_SHARE * total:
        return None
    wheel = signal.sosfiltfilt(sections, wheel)
    return float(np.sqrt(np.mean(wheel**2) / np.mean(in_band**2)))


def consistency_warnings(records: RigRecords, vehicle: Vehicle) -> list[str]:
    """What in the rig records does not fit the vehicle the forecast is for (empty: fine).

    - ``rig.toml`` names another vehicle;
    - the rig's sample interval is too coarse for its speed (``rig.toml`` speed), by the
      check of ``ridecast rig`` (:func:`ridecast.road.wheels.coarse_time_step`): the road
      columns skip road between samples, and a forecast error against a reference on the same
      columns does not see it (a 50 Hz rig at 20 m/s: 1.9 % heave error for a true 26 %);
    - a rig sprung mass differs from the vehicle's equivalent corner mass (Wu 2020, Eqs.
      25-28, the lever rule) by more than :data:`MASS_MISMATCH_TOLERANCE`: the rig did not
      test this vehicle's corners, and the forecast mixes two cars (the ``forces`` method,
      for one, puts the rig's corner forces on this vehicle's body);
    - a measured ``suspension_force`` that differs from sprung mass x sprung acceleration
      (Newton's law for a sprung mass moving freely on its guides) by more than
      :data:`FORCE_MISMATCH_TOLERANCE` of the latter's RMS, or is anti-correlated with it (a sign
      flipped: every method would take the force the wrong way round);
    - the travel and the second integral of sprung_acc - unsprung_acc (of its cubic
      spline), which are equal (s = z_s - z_u), differ in RMS by more than a factor of
      :data:`KINEMATIC_CHECK_RATIO` in :data:`KINEMATIC_CHECK_BAND` (checked on records
      of at least :data:`MIN_RECORD_DURATION`), a unit slip (travel in
      mm read as m gives 1000; it made the assembly forecast 140 times too small, silently),
      or are anti-correlated, a flipped travel sign, or match only with one acceleration
      scaled by g or 1 / g (within :data:`G_SLIP_FACTOR`: one accelerometer in g read as
      m/s^2; the paper and forces methods had been 43 % off in heave without a word);
    - the second integral of unsprung_acc and the road, which a tyre on the road keeps about
      equal below the wheel hop, differ in RMS by more than a factor of
      :data:`ROAD_CHECK_RATIO` in :data:`ROAD_CHECK_BAND` (a road in mm read as m gives
      0.001; the assembly forecast and its reference both run on that road, so its error
      had read 0.0 %);
    - a sample rate below :data:`MIN_SAMPLE_RATE` (or time in ms read as s);
    - a record shorter than :data:`MIN_RECORD_DURATION` (or time in s declared as ms);
    - an acceleration whose mean exceeds :data:`ACCELERATION_OFFSET_RATIO` of its RMS about
      the mean, or 1 / (T x 1 Hz) of a short record (gravity left in: ``paper`` had read 9.9
      m/s^2 heave RMS for 0.82);
    - two corners that read one file (a copied table in ``rig.toml``, or one test per axle):
      the car then sees the same road at both, with no roll (or pitch) input between them.
    """
    from ridecast.models import corner_masses
    from ridecast.road.wheels import coarse_time_step, largest_time_step

    warnings = []
    if records.vehicle_digest and records.vehicle_digest != vehicle.digest:
        warnings.append(
            f"the rig was run with vehicle {records.vehicle!r} of digest "
            f"{records.vehicle_digest} ({records.vehicle_source or 'source unknown'}); the "
            f"forecast is for {vehicle.name!r} of digest {vehicle.digest} ({vehicle.source}): "
            "other parameters"
        )
    elif records.vehicle and records.vehicle != vehicle.name:
        warnings.append(
            f"rig.toml names vehicle {records.vehicle!r}; the forecast is for {vehicle.name!r}"
        )
    coarse = None if records.speed is None else coarse_time_step(records.dt, records.speed)
    if coarse is not None:
        warnings.append(
            f"the rig's sample interval {records.dt:.4g} s is too coarse for its speed: {coarse} "
            f"(ridecast rig refuses dt > {largest_time_step(records.speed):.3g} s): the road "
            "columns alias the road, and the --error reference, driven by the same columns, "
            "does not see it"
        )
    rate = 1.0 / records.dt
    span = float(records.time[-1] - records.time[0])
    if rate < MIN_SAMPLE_RATE:
        hint = (  # a rig test lasts seconds to minutes: over 1000 s, ms read as s
            ': is its time in ms read as s? (declare time = "ms" under [corners.<corner>.units])'
            if span > 1000.0
            else ""
        )
        warnings.append(
            f"the rig is sampled at {rate:.3g} Hz, too slowly to resolve a car's wheel hop "
            f"(10-15 Hz needs at least {MIN_SAMPLE_RATE:g} Hz){hint}"
        )
    # n samples of dt last n dt (as metrics counts a record): the span (n - 1) dt of a 2 s
    # test of 400 samples at 200 Hz, 1.995 s, had been said as "last 2 s ... need 2 s"
    length = records.time.size * float(records.dt)
    if length < MIN_RECORD_DURATION:
        hint = (
            ": is its time in s declared as ms? ([corners.<corner>.units] time)"
            if rate >= UNUSUAL_SAMPLE_RATE
            else ""
        )
        warnings.append(
            f"the rig records last {length:g} s, too short for a car's ride (two periods of "
            f"its body modes near 1 Hz need {MIN_RECORD_DURATION:g} s){hint}"
        )
    expected = corner_masses(vehicle)
    mismatch = {
        corner: (records.corners[corner].sprung_mass - expected[corner]) / expected[corner]
        for corner in CORNERS
    }
    worst = max(mismatch, key=lambda corner: abs(mismatch[corner]))
    if abs(mismatch[worst]) > MASS_MISMATCH_TOLERANCE:
        warnings.append(
            f"rig sprung mass of {worst} {records.corners[worst].sprung_mass:.1f} kg differs by "
            f"{100 * mismatch[worst]:+.1f} % from the vehicle's equivalent corner mass "
            f"{expected[worst]:.1f} kg (Wu 2020, Eqs. 25-28): the rig did not test this "
            "vehicle's corners"
        )
    files = records.metadata.get("files", {})
    for i, corner in enumerate(CORNERS):
        for other in CORNERS[i + 1 :]:
            if corner in files and files[corner] == files.get(other):
                axle, side = (corner.split("_")[k] == other.split("_")[k] for k in (0, 1))
                lost = (
                    "roll input between them (one track under both sides)"
                    if axle
                    else "wheelbase delay between them (the pitch input)"
                    if side
                    else "roll input or wheelbase delay between them"
                )
                warnings.append(
                    f"{corner} and {other} read one file ({Path(files[corner]).name}): the "
                    f"car then sees the same road at both, with no {lost}; is that the test "
                    "you meant?"
                )
    offset_ratio = max(ACCELERATION_OFFSET_RATIO, 1.0 / span) if span > 0 else math.inf
    for corner in CORNERS:
        record = records.corners[corner]
        for name in ("sprung_acc", "unsprung_acc"):
            values = getattr(record, name)
            mean = float(np.mean(values))
            spread = float(np.std(values))
            if abs(mean) > offset_ratio * spread:
                hint = " (gravity left in?)" if abs(abs(mean) - GRAVITY) < 0.5 else ""
                warnings.append(
                    f"{corner}: {name} has a mean of {mean:.3g} m/s^2, {abs(mean) / spread:.3g} "
                    f"times its RMS about the mean{hint}; a mass vibrating about rest has a "
                    "mean acceleration near zero: remove the offset (the paper, naive and "
                    "forces methods take it as body motion)"
                )
        check = wheel = None  # their bands start at 1 Hz: not in a record too short (said above)
        if length >= MIN_RECORD_DURATION:
            sprung = _second_integral(records.time, record.sprung_acc)
            unsprung = _second_integral(records.time, record.unsprung_acc)  # once, for both
            check = _kinematic_check(records.time, record.travel, sprung, unsprung)
            wheel = _road_check(records.time, record.road, unsprung)
        ratio, correlation, *scales = check if check is not None else (1.0, 1.0, 1.0, 1.0)
        off = {
            name: value
            for name, value in zip(("sprung_acc", "unsprung_acc"), scales, strict=True)
            if any(
                1 / G_SLIP_FACTOR <= value / slip <= G_SLIP_FACTOR
                for slip in (GRAVITY, 1 / GRAVITY)
            )
        }
        if correlation < 0:
            warnings.append(
                f"{corner}: the travel is anti-correlated with the second integral of "
                "sprung_acc - unsprung_acc, which it equals (travel = z_s - z_u, positive in "
                "extension): is its sign flipped?"
            )
        elif not 1 / KINEMATIC_CHECK_RATIO <= ratio <= KINEMATIC_CHECK_RATIO:
            warnings.append(
                f"{corner}: the travel is {ratio:.3g} times the second integral of sprung_acc "
                "- unsprung_acc, which it equals (travel = z_s - z_u): are the units of travel "
                "and of the accelerations right? (travel in mm read as m gives 1000, both "
                "accelerations in g read as m/s^2 9.81)"
            )
        elif off:
            warnings.append(
                f"{corner}: the travel is the second integral of sprung_acc - unsprung_acc "
                "(travel = z_s - z_u) only with "
                + " and ".join(f"{name} multiplied by {value:.3g}" for name, value in off.items())
                + f": is the unit of {' and '.join(off)} right? (an acceleration in g read as "
                f'm/s^2 gives 9.81: declare it "g" under [corners.{corner}.units])'
            )
        if wheel is not None and not 1 / ROAD_CHECK_RATIO <= wheel <= ROAD_CHECK_RATIO:
            warnings.append(
                f"{corner}: the wheel does not follow the road: the second integral of "
                f"unsprung_acc is {wheel:.3g} times the road in {ROAD_CHECK_BAND[0]:g}-"
                f"{ROAD_CHECK_BAND[1]:g} Hz, about 1 for a tyre on the road below its wheel "
                "hop: are the units of road and unsprung_acc right? (a road in mm read as m "
                "gives 0.001)"
            )
        if record.suspension_force is None:
            continue
        newton = record.sprung_mass * record.sprung_acc
        scale = float(np.sqrt(np.mean(newton**2))) or 1.0
        difference = float(np.sqrt(np.mean((record.suspension_force - newton) ** 2))) / scale
        if float(np.dot(record.suspension_force, newton)) < 0:
            warnings.append(
                f"{corner}: suspension_force is anti-correlated with sprung_mass x sprung_acc: "
                "is its sign flipped? (z up: the force on the sprung mass)"
            )
        elif difference > FORCE_MISMATCH_TOLERANCE:
            warnings.append(
                f"{corner}: suspension_force differs from sprung_mass x sprung_acc by "
                f"{difference:.0%} of the latter's RMS (guide friction, the sprung mass or the "
                "units?)"
            )
    return warnings


# --------------------------------------------------------------------------------------------
# The paper's loop (Wu 2020, Fig. 2, Eqs. 45-49)


def pre_estimate_basis(
    vehicle: Vehicle, road: NDArray[np.float64], sample_interval: float
) -> NDArray[np.float64]:
    """The paper's pre-estimates with all s_j = 1 (Wu 2020, Eqs. 45, 47, 48).

    Parameters
    ----------
    road : (4, n_t) road displacements under the wheels, CORNERS order. [m]
    sample_interval : t_s (our reading: the sample interval). [s]

    Returns
    -------
    (3, n_t): heave [m/s^2], roll, pitch [rad/s^2] pre-estimates for s_1 = s_4 = s_3 = 1.
    """
    b = vehicle.body
    wheelbase, track = vehicle.wheelbase, vehicle.track_width
    z = {PAPER_CORNER_INDEX[c]: road[i] for i, c in enumerate(CORNERS)}
    ts2 = sample_interval**2
    heave = (z[1] + z[2] + z[3] + z[4]) / (4.0 * ts2)  # Eq. 45 (erratum 2: vertical)
    pitch = np.arctan(((z[3] + z[4]) - (z[1] + z[2])) / (2.0 * wheelbase)) / ts2  # Eq. 47
    roll_slope = (b.cg_to_front_axle * (z[4] - z[3]) + b.cg_to_rear_axle * (z[2] - z[1])) / (
        wheelbase * track
    )
    roll = np.arctan(roll_slope) / ts2  # Eq. 48
    return np.vstack([heave, roll, pitch])


def _decoupled(
    vehicle: Vehicle,
    body: NDArray[np.float64],
    forces: NDArray[np.float64],
    masses: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Decoupled quarter-car accelerations (4, n_t) from body accelerations and corner forces
    (Wu 2020, Eqs. 6-9, 29-32, 37-40, gamma_i = 0): (z''_ci + F_i / m_ci) / 2."""
    from ridecast import decouple

    b = vehicle.body
    lengths = (b.cg_to_front_axle, b.cg_to_rear_axle, b.cg_to_left_wheels, b.cg_to_right_wheels)
    rigid = decouple.corner_vertical_motion(body[0], body[1], body[2], *lengths)
    return decouple.quarter_car_acceleration(forces, masses[:, None], rigid)


def paper_loop(records: RigRecords, vehicle: Vehicle) -> dict[str, Any]:
    """Steps 1-4 of the ``paper`` method (Wu 2020, Fig. 2, Eqs. 45-49; module docstring):
    pre-estimates, s_j fit, correction; accelerations in m/s^2 and rad/s^2.

    Returns
    -------
    dict with ``pre_estimate`` (3, n_t), ``corrected`` (3, n_t) body accelerations (heave,
    roll, pitch), ``sigma`` {"sigma_1": s_1 (heave), "sigma_3": s_3 (pitch), "sigma_4": s_4
    (roll)}, ``fit_relative_rms`` (relative RMS of z''_pre - z''_real at the fit, over all
    corners), ``correction_residual_relative_rms`` (the warp part the correction cannot match).
    """
    masses = records.sprung_masses()
    forces = records.forces()
    measured = records.sprung_acc()
    basis = pre_estimate_basis(vehicle, records.road(), records.dt)
    # z_pre(s) = sum_j s_j * D_j with D_j the decoupled response to basis row j alone, plus the
    # force part (body = 0): linear in s.
    force_part = _decoupled(vehicle, np.zeros_like(basis), forces, masses)
    columns = []
    for row in range(3):
        unit = np.zeros_like(basis)
        unit[row] = basis[row]
        columns.append((_decoupled(vehicle, unit, forces, masses) - force_part).ravel())
    design = np.column_stack(columns)
    target = (measured - force_part).ravel()
    scale = np.linalg.norm(design, axis=0)
    scale[scale == 0] = 1.0
    solution, *_ = np.linalg.lstsq(design / scale, target, rcond=None)
    sigma = solution / scale
    pre_estimate = sigma[:, None] * basis
    fitted = force_part + (design @ sigma).reshape(measured.shape)
    denominator = float(np.sqrt(np.mean(measured**2))) or 1.0
    fit_error = float(np.sqrt(np.mean((fitted - measured) ** 2))) / denominator
    # Step 4: invert Eqs. 29-40 sample by sample, then Eqs. 6-9 by mass-weighted LS.
    corner_acc = 2.0 * measured - forces / masses[:, None]
    corrected = body_from_corners(vehicle, corner_acc, masses)
    residual = corner_acc - corner_kinematics(vehicle) @ corrected
    correction_error = float(np.sqrt(np.mean(residual**2))) / denominator
    return {
        "pre_estimate": pre_estimate,
        "corrected": corrected,
        "sigma": {
            "sigma_1": float(sigma[0]),
            "sigma_3": float(sigma[2]),
            "sigma_4": float(sigma[1]),
        },
        "fit_relative_rms": fit_error,
        "correction_residual_relative_rms": correction_error,
        "t_s": records.dt,
    }


# --------------------------------------------------------------------------------------------
# Other methods


def _naive(records: RigRecords, vehicle: Vehicle) -> NDArray[np.float64]:
    a = dict(zip(CORNERS, records.sprung_acc(), strict=True))
    heave = np.mean(list(a.values()), axis=0)
    front = 0.5 * (a["front_left"] + a["front_right"])
    rear = 0.5 * (a["rear_left"] + a["rear_right"])
    left = 0.5 * (a["front_left"] + a["rear_left"])
    right = 0.5 * (a["front_right"] + a["rear_right"])
    pitch = (rear - front) / vehicle.wheelbase  # nose down positive: front down, rear up
    roll = (left - right) / vehicle.track_width  # left side up positive
    return np.vstack([heave, roll, pitch])


def _forces(records: RigRecords, vehicle: Vehicle) -> dict[str, NDArray[np.float64]]:
    from ridecast.models import body_model
    from ridecast.simulate import lsim_foh

    ss = body_model(vehicle).state_space(actuators=True)
    outputs = lsim_foh(ss.A, ss.B, ss.C, ss.D, records.forces(), records.dt)
    out = dict(zip(ss.outputs, outputs, strict=True))
    body = np.vstack([out["heave_acc"], out["roll_acc"], out["pitch_acc"]])
    channels = _body_channels(vehicle, records.time, body)
    if "seat_acc" in out:
        channels["seat_acc"] = out["seat_acc"]
    return channels


def _forecast_channels(outputs: dict[str, NDArray[np.float64]]) -> dict[str, NDArray[np.float64]]:
    """The forecast's channels out of a full-car simulation's outputs."""
    names = [*BODY_CHANNELS, "seat_acc", *(f"{corner}_body_acc" for corner in CORNERS)]
    return {name: outputs[name] for name in names if name in outputs}


#: Band [Hz] of the suspension fit (:func:`identify_corner`). It keeps the two modes whose
#: content fixes k and c: the body mode of cars (about 1-1.5 Hz; the quarter cars of the
#: paper's car 1.32 Hz front, 1.11 Hz rear), where the travel and the spring force are
#: largest, and the wheel hop (10-15 Hz; 11.8 and 12.3 Hz), where the travel rate and the
#: damper force are. Below the lower edge, half the lowest body mode, a travel sensor's
#: offset and drift and a force's preload, which the dynamic relation does not hold; above
#: the upper edge, the travel's measurement noise, which the differentiation amplifies in
#: proportion to frequency, outweighs the travel rate and biases c low (errors in variables:
#: with 5 % noise on every channel and no band, c came out 21 % low). Its upper edge is at
#: most 0.3 x the sample rate.
SUSPENSION_FIT_BAND = (0.5, 20.0)

#: Shortest record the suspension fit takes [s]: two periods of a 1 Hz body mode (the lowest
#: of cars), one of the fit band's lower edge. On the paper's car with 5 % noise on every
#: channel the identified k scatters by 0.7 % (1 sd) over 2 s, 1.3 % over 1 s, 6 % over 0.5 s;
#: a few samples give nonsense (3: springs 7-29 times off). The tyre fit needs 3.33 s
#: (:data:`TIRE_FIT_CYCLES`); between the two the tyre comes from the vehicle file.
SUSPENSION_FIT_MIN_DURATION = 2.0

#: Relative RMS residual of the suspension fit (in its band) above which the forecast warns
#: that the corner is not the linear spring-damper the assembly takes it for. On the paper's
#: car a passive linear corner leaves 1e-4 noise-free and 0.06-0.10 with 5 % noise on every
#: channel (2-6 s records); 0.15 is passed by 8-10 % noise and by a damper 3 times stiffer in
#: rebound than in compression (0.20; 2 times: 0.14).
SUSPENSION_FIT_RESIDUAL = 0.15


def _mirror_filtered(sections: NDArray, values: NDArray) -> NDArray:
    """``values`` (n_t, ...) through the zero-phase filter ``sections`` along axis 0, the
    record mirrored (even extension) over its whole length at both ends.

    Not scipy's default odd extension: that one steps by twice an end sample's value, and the
    spline rate's end samples are the least accurate (a noisy one most of all); through the
    band's high-pass part the step rings for about a period of the lower edge, and with 5 %
    noise on the travel it biased the identified damping by -10 %."""
    from scipy import signal

    return signal.sosfiltfilt(sections, values, axis=0, padtype="even", padlen=len(values) - 1)


def identify_corner(
    time: NDArray[np.float64], travel: NDArray[np.float64], force: NDArray[np.float64]
) -> dict[str, float]:
    """Linear suspension rates from a rig record: least squares of F = -k s - c s'.

    Parameters
    ----------
    time : (n_t,) uniform sample times [s]; travel s : (n_t,) [m], positive in extension;
        force F : (n_t,) force on the sprung mass, z up [N].

    Returns
    -------
    dict: ``spring_stiffness`` k [N/m], ``damping`` c [N s/m], ``relative_rms_residual``
    (rms of the residual force over rms of F, both in the fit band; near 0 for a passive
    linear corner).

    The travel rate is the derivative of the cubic spline through the travel samples
    (:func:`ridecast.road.spline_rate`, not-a-knot; fourth-order accurate, relative error of
    the order of (omega dt)^4 / 100 inside the record: 1e-4 at 10 Hz and 200 Hz sampling;
    plain central differences would give (omega dt)^2 / 6 = 1.6 % there and bias c). Both
    sides of the (linear) relation pass through the same zero-phase band-pass
    (:data:`SUSPENSION_FIT_BAND`, 2nd-order Butterworth forward and backward, the record
    mirrored at its ends), which keeps the relation and leaves out the differentiated noise
    of the travel above the wheel hop: noise on the travel is noise on a regressor, which
    biases the least squares low (errors in variables). On the virtual rig of the paper's car
    (200 Hz, 10 s, class C road, seed 2020) k and c come out within 1e-4 noise-free and, with
    5 % noise on every channel, c 0.4 % low on average over noise seeds (without the band: 18 %
    low, 1427 for 1800 N s/m on the front left).
    """
    # n samples of dt last n dt (as consistency_warnings and metrics count a record): a 2 s
    # test of 400 samples at 200 Hz spans 1.995 s, and had been refused as "2 s (400
    # samples) is too short ... it needs 2 s"
    duration = len(time) * float(time[1] - time[0]) if len(time) > 1 else 0.0
    if duration < SUSPENSION_FIT_MIN_DURATION * (1 - 1e-9):
        raise InputError(
            f"rig record: {duration:.4g} s ({len(time)} samples) is too short to identify the "
            f"suspension: it needs {SUSPENSION_FIT_MIN_DURATION:g} s, two periods of the body "
            "mode of a car (about 1 Hz), for the spring to be told from the damper"
        )
    sections, high = _band_pass(time, SUSPENSION_FIT_BAND)
    if sections is None:
        raise InputError(
            f"rig record: a sample rate of {1.0 / float(time[1] - time[0]):g} Hz is too low to "
            f"identify the suspension (its fit band ends at 0.3 x the sample rate, {high:.3g} "
            f"Hz, not above the band's lower edge {SUSPENSION_FIT_BAND[0]:g} Hz)"
        )
    if np.ptp(travel) == 0:
        raise InputError("rig record: the travel column is constant; cannot identify the corner")
    rate = spline_rate(time, travel)
    filtered = _mirror_filtered(sections, np.column_stack([-travel, -rate, force]))
    design, target = filtered[:, :2], filtered[:, 2]
    scale = np.linalg.norm(design, axis=0)
    solution, *_ = np.linalg.lstsq(design / scale, target, rcond=None)
    k, c = solution / scale
    residual = target - design @ (solution / scale)
    rms_force = float(np.sqrt(np.mean(target**2))) or 1.0
    return {
        "spring_stiffness": float(k),
        "damping": float(c),
        "relative_rms_residual": float(np.sqrt(np.mean(residual**2))) / rms_force,
        "_residual": residual,
    }


#: Band [Hz] of the tyre fit (:func:`identify_tire`): it holds the wheel hop of cars (10-15
#: Hz), where the tyre deflects most, and leaves out the drift of the integrated wheel
#: acceleration below it and, above, the frequencies where a rate from the samples errs
#: (with tyre damping c_t = 300 N s/m on the virtual rig: k_t -0.5 % up to 20 Hz, -0.9 %
#: up to 30 Hz). Its upper edge is at most 0.3 x the sample rate and at least
#: :data:`TIRE_FIT_MIN_UPPER`.
TIRE_FIT_BAND = (3.0, 20.0)

#: Lowest upper edge of the tyre fit band [Hz] (a rig sampled below 50 Hz does not resolve
#: the wheel hop: its tyre comes from the vehicle file).
TIRE_FIT_MIN_UPPER = 15.0

#: Periods of the fit band's lower edge a record must span for the tyre fit (the zero-phase
#: filter's start and end transients last about one period).
TIRE_FIT_CYCLES = 10

#: Relative RMS residual of the tyre fit above which the vehicle file's tyre is used instead.
TIRE_FIT_RESIDUAL = 0.2

#: Relative difference between the rig's identified tyre stiffness and the vehicle file's
#: above which the forecast warns.
TIRE_MISMATCH_TOLERANCE = 0.05


def identify_tire(
    time: NDArray[np.float64],
    road: NDArray[np.float64],
    sprung_acc: NDArray[np.float64],
    travel: NDArray[np.float64],
    tire_force: NDArray[np.float64],
) -> dict[str, float]:
    """Linear tyre rates from a rig record: F_t = k_t (z_r - z_u) + c_t (z_r' - z_u').

    Parameters
    ----------
    time : (n_t,) uniform sample times [s]; road z_r, travel s : (n_t,) [m]; sprung_acc
        z_s'' : (n_t,) [m/s^2]; tire_force F_t : (n_t,) dynamic force of the tyre on the
        unsprung mass, z up: F_t = F_s + m_u z_u'' (the unsprung mass's equation of motion). [N]

    Returns
    -------
    dict: ``tire_stiffness`` k_t [N/m], ``tire_damping`` c_t [N s/m] (both >= 0) and
    ``relative_rms_residual`` of the fit in its band.

    The wheel moves as z_u = z_s - s: z_s and z_s' are the second and first integrals of the
    cubic spline through z_s'' (``scipy.interpolate.CubicSpline``; the body's acceleration lies
    well below the Nyquist frequency, so this is far more accurate than integrating the
    wheel's), s' and z_r' the rates of the splines through s and z_r (as in
    :func:`identify_corner`). The integrals' unknown initial values, an accelerometer's offset
    and the random walk that integrating its noise makes lie below a few hertz, so both sides of
    the (linear) relation pass through the same zero-phase band-pass (:data:`TIRE_FIT_BAND`,
    2nd-order Butterworth forward and backward), which keeps the relation and removes them; k_t
    and c_t are the bounded least squares (``scipy.optimize.lsq_linear``). On the virtual rig of
    the paper's car (200 Hz, 10 s, 200 kN/m and no damping) k_t comes out 200.00 kN/m (residual
    5e-6) and, with 2 % noise on every channel, within about 0.5 %, c_t below 6 N s/m. With tyre
    damping the road rate from the samples errs near the band's top (the virtual rig's road,
    sampled from a finer profile, has content above the Nyquist frequency): c_t = 300 N s/m
    comes out about 4 % high and k_t 0.5 % low.
    """
    from scipy import signal
    from scipy.interpolate import CubicSpline
    from scipy.optimize import lsq_linear

    fs = 1.0 / float(time[1] - time[0])
    low = TIRE_FIT_BAND[0]
    sections, high = _band_pass(time, TIRE_FIT_BAND)
    if high < TIRE_FIT_MIN_UPPER:
        raise InputError(
            f"rig record: a sample rate of {fs:g} Hz is too low to identify the tyre (it needs "
            f"{TIRE_FIT_MIN_UPPER / 0.3:g} Hz to resolve the wheel hop up to "
            f"{TIRE_FIT_MIN_UPPER:g} Hz)"
        )
    duration = len(time) * float(time[1] - time[0])  # n samples of dt, as identify_corner
    if duration < TIRE_FIT_CYCLES / low * (1 - 1e-9):
        raise InputError(
            f"rig record: {duration:.4g} s is too short to identify the tyre (too few "
            f"cycles: it needs {TIRE_FIT_CYCLES / low:.4g} s, {TIRE_FIT_CYCLES} periods of the "
            f"fit band's lower edge {low:g} Hz)"
        )
    body = CubicSpline(time, sprung_acc)
    wheel_velocity = body.antiderivative(1)(time) - spline_rate(time, travel)
    wheel_displacement = body.antiderivative(2)(time) - travel
    design = np.column_stack([road - wheel_displacement, spline_rate(time, road) - wheel_velocity])
    design = signal.sosfiltfilt(sections, design, axis=0)
    target = signal.sosfiltfilt(sections, tire_force)
    scale = np.linalg.norm(design, axis=0)
    if np.any(scale == 0):
        raise InputError("rig record: no tyre deflection in the fit band; cannot identify it")
    fit = lsq_linear(design / scale, target, bounds=(0.0, np.inf))
    k, c = fit.x / scale
    residual = target - design @ (fit.x / scale)
    rms_force = float(np.sqrt(np.mean(target**2))) or 1.0
    return {
        "tire_stiffness": float(k),
        "tire_damping": float(c),
        "relative_rms_residual": float(np.sqrt(np.mean(residual**2))) / rms_force,
    }


def _identified_vehicle(
    records: RigRecords, vehicle: Vehicle
) -> tuple[Vehicle, NDArray[np.float64], dict, list[str]]:
    """The vehicle with the rig's identified corners; the active corners' non-passive
    force [N] (4, n_t); what was identified per corner; warnings."""
    import dataclasses

    corners = {}
    identified = {}
    residuals = np.zeros((4, records.time.size))
    problems, warnings, mismatches = [], [], []
    for index, corner in enumerate(CORNERS):
        record = records.corners[corner]
        spec = vehicle.corners[corner]
        force = record.force()
        fit = identify_corner(records.time, record.travel, force)
        k, c = fit["spring_stiffness"], fit["damping"]
        if record.active:
            # The regression cannot split an active corner's force into its passive part and
            # the actuator's (the law correlates with the travel rate): take the passive
            # rates from the vehicle file and keep the rest, the actuator force.
            k, c = spec.spring_stiffness, spec.damping
            rate = spline_rate(records.time, record.travel)
            residuals[index] = force + k * record.travel + c * rate
        elif not (k > 0 and c >= 0):
            problems.append(
                f"{corner}: identified spring {k:.4g} N/m, damping {c:.4g} N s/m: not a "
                "physical passive suspension (check the sign conventions of travel and "
                "suspension_force, or declare the corner active in rig.toml)"
            )
            continue
        elif fit["relative_rms_residual"] > SUSPENSION_FIT_RESIDUAL:
            warnings.append(
                f"{corner}: the linear spring-damper fit (k {k:.4g} N/m, c {c:.4g} N s/m) leaves "
                f"{fit['relative_rms_residual']:.0%} of the suspension force unexplained in "
                f"{SUSPENSION_FIT_BAND[0]:g}-{SUSPENSION_FIT_BAND[1]:g} Hz (a nonlinear or "
                "friction damper, an actuator not declared active in rig.toml, or heavy noise?); "
                "the assembly uses it"
            )
        unsprung_mass = spec.unsprung_mass if record.unsprung_mass is None else record.unsprung_mass
        tire_force = force + unsprung_mass * record.unsprung_acc
        try:
            tire = identify_tire(
                records.time, record.road, record.sprung_acc, record.travel, tire_force
            )
        except InputError as error:  # not identified (JSON: null)
            tire = {"tire_stiffness": None, "tire_damping": None, "relative_rms_residual": None}
            tire["error"] = str(error)
        changes = {"spring_stiffness": k, "damping": c, "unsprung_mass": unsprung_mass}
        tire_source = "rig"
        fitted = tire["tire_stiffness"] is not None
        if (
            fitted
            and tire["tire_stiffness"] > 0
            and tire["relative_rms_residual"] < TIRE_FIT_RESIDUAL
        ):
            changes["tire_stiffness"] = tire["tire_stiffness"]
            changes["tire_damping"] = tire["tire_damping"]
            difference = tire["tire_stiffness"] / spec.tire_stiffness - 1
            if abs(difference) > TIRE_MISMATCH_TOLERANCE:
                mismatches.append(
                    f"{corner} {tire['tire_stiffness']:.4g} N/m ({100 * difference:+.1f} %)"
                )
        else:
            tire_source = "vehicle file"
            reason = tire.get("error") or (
                f"the tyre fit leaves {tire['relative_rms_residual']:.0%} of the tyre force "
                "unexplained (a tyre that leaves the road, or the units of road?)"
            )
            warnings.append(f"{corner}: {reason}; the assembly uses the vehicle file's tyre")
        corners[corner] = dataclasses.replace(spec, **changes)
        identified[corner] = {
            "spring_stiffness": fit["spring_stiffness"],
            "damping": fit["damping"],
            "relative_rms_residual": fit["relative_rms_residual"],
            "active": record.active,
            "tire_stiffness": tire["tire_stiffness"],
            "tire_damping": tire["tire_damping"],
            "tire_relative_rms_residual": tire["relative_rms_residual"],
            "tire_source": tire_source,
        }
    if problems:
        raise InputError(problems)
    if mismatches:
        warnings.append(
            "the tyre stiffness identified on the rig differs from the vehicle file's by more "
            f"than {TIRE_MISMATCH_TOLERANCE:.0%}: {', '.join(mismatches)}; the assembly uses "
            "the rig's"
        )
    return vehicle.replace(corners=corners), residuals, identified, warnings


def rig_laws(records: RigRecords, controller: Any) -> Any:
    """The control law(s) of the full car for rig ``records``: one law runs at the corners
    ``rig.toml`` declares active (``active = true``; the others were tested passive), or at
    all four of a passive rig (a law to forecast); a {corner: law} dict must name exactly
    the active corners of an active rig (any corners of a passive one); None is None."""
    active = [c for c in CORNERS if records.corners[c].active]
    from ridecast.control.laws import active_laws

    given, controller = controller, active_laws(controller)
    if controller is None:
        if given is not None and active:  # passive laws for corners the rig ran under one
            raise InputError(
                f"controller: passive, but the rig's corners {', '.join(active)} are active "
                "(rig.toml active = true): give the control law they ran"
            )
        return None
    if isinstance(controller, dict):
        named = [c for c in CORNERS if controller.get(c) is not None]
        if active and named != active:
            raise InputError(
                f"controller: laws at {', '.join(named) or 'no corner'} (a passive law counts "
                f"as none), but the rig's active corners are {', '.join(active)} (rig.toml "
                "active = true): give the laws they ran, at those corners"
            )
        return controller
    if active and not controller.local:
        # Spread over the active corners it had failed in assign_laws with "LQR is a
        # whole-vehicle law; give it alone, not per corner", although it was given alone.
        raise InputError(
            f"controller: {controller.spec_name} is a whole-vehicle law, but the rig ran it "
            f"at {', '.join(active)} as one quarter car each (a quarter-car design per "
            "corner), which the full car cannot run: forecast that rig without a controller "
            "(the assembly then replays the rig's actuator force open loop)"
        )
    return {c: controller for c in active} if active else controller


def _assembly(
    records: RigRecords, vehicle: Vehicle, controller: Any = None
) -> tuple[dict[str, NDArray[np.float64]], dict]:
    from ridecast.models import full_car
    from ridecast.rig import road_velocity, simulate_model

    assembled, residuals, identified, warnings = _identified_vehicle(records, vehicle)
    model = full_car(assembled, seat=assembled.seat is not None)
    road = records.road()
    velocity = road_velocity(records.time, road)
    if controller is None:
        outputs = simulate_model(model, records.time, road, velocity, actuator_forces=residuals)
    else:
        # The law is known: close the loop on the assembled car instead of replaying the
        # rig's actuator force.
        laws = rig_laws(records, controller)
        outputs = simulate_model(model, records.time, road, velocity, controller=laws)
    details = {
        "identified_corners": identified,
        "model": model.name,
        "closed_loop": controller is not None,
        "warnings": warnings,
    }
    return _forecast_channels(outputs), details


def forecast(
    records: RigRecords, vehicle: Vehicle, method: str = "paper", controller: Any = None
) -> Forecast:
    """Forecast the full vehicle's body motion from rig records (see the module docstring).

    Parameters
    ----------
    records
        The four corners' rig records (:func:`ridecast.rig.read_rig` or
        :func:`ridecast.rig.virtual_rig`).
    vehicle
        Body mass, inertias, geometry and seat of the full vehicle (its corners are used
        only by ``assembly``: an active corner's passive rates, and an unsprung mass or a
        tyre the rig does not give).
    method
        One of :data:`METHODS`.
    controller
        ``assembly`` only: a control law (a :mod:`ridecast.control` law or {corner: law}):
        the one the rig's active corners ran (a single law runs at those corners only,
        :func:`rig_laws`), or one to forecast on a passive rig (at all four). Given, the
        assembled car is simulated in closed loop under it; not given, active corners replay
        their rig force open loop (module docstring).

    Returns
    -------
    Forecast
    """
    _check(records, vehicle)
    if method not in METHODS:
        raise InputError(f"method {method!r}: must be one of {', '.join(METHODS)}")
    if controller is not None and method != "assembly":
        raise InputError(f"controller: used by method 'assembly' only, not {method!r}")
    details: dict[str, Any] = {}
    if method in ("paper", "paper-pre"):
        loop = paper_loop(records, vehicle)
        body = loop["corrected"] if method == "paper" else loop["pre_estimate"]
        channels = _body_channels(vehicle, records.time, body)
        details = {k: v for k, v in loop.items() if k not in ("pre_estimate", "corrected")}
    elif method == "naive":
        channels = _body_channels(vehicle, records.time, _naive(records, vehicle))
    elif method == "forces":
        channels = _forces(records, vehicle)
    else:
        try:
            channels, details = _assembly(records, vehicle, controller)
        except InputError as error:
            # What the records' checks find may be why (time in ms read as s gives a rate
            # the fits cannot use): said with the error, which had stood alone.
            found = consistency_warnings(records, vehicle)
            if not found:
                raise
            raise InputError(
                [*error.problems, "the records' checks found (the cause?):", *found]
            ) from None
    warnings = consistency_warnings(records, vehicle) + details.pop("warnings", [])
    details = {**details, "warnings": warnings}
    return Forecast(
        method=method, time=np.asarray(records.time), channels=channels, details=details
    )


# --------------------------------------------------------------------------------------------
# Forecast error


def direct_simulation(
    records: RigRecords, vehicle: Vehicle, controller: Any = None
) -> dict[str, NDArray[np.float64]]:
    """The reference: the full vehicle (8-DOF with a seat, else 7-DOF) simulated directly on
    the rig's road columns (the wheel inputs), from rest. Channels of :mod:`ridecast.models`.

    With ``controller`` the full car runs it (:mod:`ridecast.control`) where
    :func:`rig_laws` puts it: a single law at the rig's active corners, or at all four of a
    passive rig.
    """
    from ridecast.models import full_car
    from ridecast.rig import road_velocity, simulate_model

    check_error_reference(records, controller, ())
    model = full_car(vehicle, seat=vehicle.seat is not None)
    road = records.road()
    laws = rig_laws(records, controller)
    from ridecast.control import ideal_on_off

    sliding = ideal_on_off(laws)
    if sliding:
        warnings.warn(
            f"controller: {sliding[0].spec_name} switches its damper without a valve lag and "
            "slides on v_b = 0; the reference's sampled body accelerations read the damper "
            "on either side of the switch, so their waveforms move by about 13 % with the "
            "integration step (RMS values 1-2 %; travel, tyre force and seat acceleration "
            "within 1 %), which floors every method's error on them. A valve lag (e.g. "
            "time_constant=0.005) removes that but is another damper: on wu2020 it raises "
            "heave_acc's RMS by 19 % (ridecast.control.ideal_on_off)",
            RidecastWarning,
            stacklevel=user_stacklevel(),
        )
    return simulate_model(
        model, records.time, road, road_velocity(records.time, road), controller=laws
    )


def check_error_reference(records: RigRecords, controller: Any, methods: Any) -> None:
    """Refuse a reference that cannot be made or compared, before any work: an active rig
    without the law its corners ran, laws per corner that do not name the active corners
    (:func:`rig_laws`), and a controlled reference for a forecast of the passive car (on a
    passive rig the methods other than ``assembly`` forecast the car the rig measured,
    whatever the law: a skyhook reference had given ``paper`` 46 % heave error for 9 %)."""
    from ridecast.control.laws import active_laws

    others = [m for m in ([methods] if isinstance(methods, str) else methods) if m != "assembly"]
    active = [c for c in CORNERS if records.corners[c].active]
    if active and active_laws(controller) is None:
        raise InputError(
            f"direct simulation: the rig's corners {', '.join(active)} are active (rig.toml "
            "active = true): give the control law they ran (controller / --controller) for "
            "the reference"
        )
    rig_laws(records, controller)  # laws per corner must name the active corners
    if active_laws(controller) is not None and not active and others:
        raise InputError(
            f"controller: the rig is passive, so the {', '.join(others)} forecast is of the "
            "passive car and cannot be compared with the car under a law; give the law to "
            "--method assembly only (it closes the loop), or drop it"
        )


def channel_errors(
    forecast_channels: dict[str, NDArray[np.float64]],
    reference: dict[str, NDArray[np.float64]],
) -> dict[str, dict[str, float | None]]:
    """Relative RMS error and relative peak error of each forecast channel.

    ``relative_rms_error = rms(f - r) / rms(r)``; ``peak_error = (max|f| - max|r|) / max|r|``
    (signed); None (JSON null) where the reference is zero, as roll on identical tracks;
    also ``rms_forecast`` and ``rms_reference`` [SI]. Only channels present in both; each
    reference channel must have the forecast's shape (n_time,) (or (1, n_time), one
    realisation of a :class:`~ridecast.simulate.Response`): a reference at another time step,
    of another length or of several realisations is an InputError, not a broadcast.
    """
    out = {}
    for name, values in forecast_channels.items():
        if name not in reference:
            continue
        ref = np.asarray(reference[name], dtype=float)
        f = np.asarray(values, dtype=float)
        if ref.shape == (1, *f.shape):
            ref = ref[0]
        if ref.shape != f.shape:
            raise InputError(
                f"reference[{name!r}]: shape {ref.shape}, but the forecast's is {f.shape} "
                "(the rig's time base): the reference must be sampled at the rig's times, "
                "one realisation (ridecast.forecast.direct_simulation gives it)"
            )
        rms_ref = float(np.sqrt(np.mean(ref**2)))
        peak_ref = float(np.max(np.abs(ref)))
        if rms_ref < ZERO_REFERENCE_RMS:  # e.g. roll on identical tracks: no relative error
            rms_ref = peak_ref = 0.0
        out[name] = {
            "relative_rms_error": float(np.sqrt(np.mean((f - ref) ** 2))) / rms_ref
            if rms_ref > 0
            else None,
            "peak_error": (float(np.max(np.abs(f))) - peak_ref) / peak_ref
            if peak_ref > 0
            else None,
            "rms_forecast": float(np.sqrt(np.mean(f**2))),
            "rms_reference": rms_ref,
        }
    return out


def forecast_error(
    records: RigRecords,
    vehicle: Vehicle,
    methods: tuple[str, ...] | list[str] = ("paper", "naive", "assembly"),
    *,
    reference: dict[str, NDArray[np.float64]] | None = None,
    controller: Any = None,
) -> dict[str, dict[str, dict[str, float]]]:
    """Forecast errors of ``methods`` against the direct full-vehicle simulation.

    Parameters
    ----------
    records, vehicle
        As for :func:`forecast`. The rig's road columns must be the wheel inputs the full
        vehicle sees (as a virtual rig writes them).
    methods
        Methods to compare.
    reference
        The direct simulation's channels, if already computed (else :func:`direct_simulation`).
    controller
        Control law of the full car in the reference (None: passive); also given to the
        ``assembly`` forecast (closed loop).

    Returns
    -------
    dict: method -> channel -> {relative_rms_error, peak_error, rms_forecast, rms_reference}.
    """
    if isinstance(methods, str):  # iterated, a name would be read letter by letter
        raise InputError(f"methods = {methods!r}: a tuple of method names, e.g. ({methods!r},)")
    check_error_reference(records, controller, methods)
    if reference is None:
        reference = direct_simulation(records, vehicle, controller=controller)
    return {
        method: channel_errors(
            forecast(
                records, vehicle, method, controller=controller if method == "assembly" else None
            ).channels,
            reference,
        )
        for method in methods
    }
