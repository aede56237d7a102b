"""Time response of a controlled vehicle: :func:`simulate_controlled`.

Two routes, one answer:

- **linear** (linear laws -- passive, skyhook, groundhook, hybrid, LQR -- with ideal
  actuators): the closed loop x' = (A - B_f K) x + (B_road + B_f G) u is a linear state space
  (:func:`closed_loop`), simulated exactly for a first-order-hold road by
  :func:`ridecast.simulate.lsim_foh`;
- **stepper** (saturation, dead band, lag, semi-active or switching laws): fourth-order
  Runge-Kutta on the continuous-time law, :mod:`ridecast.control.stepper`.

Semi-active dampers replace the passive damper of their corner: the model is rebuilt from a
vehicle copy with ``damping = 0`` at those corners (:func:`prepare_model`).

The response holds the model's channels plus, per actuator corner C,
``C_actuator_force`` [N] (positive extending) and ``C_actuator_power`` = F v_r [W]
(positive: the actuator does work on the vehicle; negative: it absorbs energy).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from numbers import Real
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ridecast.checks import real_array
from ridecast.control.feedback import Controller, Feedback, feedback, semi_active_corners
from ridecast.control.laws import Law
from ridecast.control.plant import Plant, plant
from ridecast.control.stepper import integrate
from ridecast.errors import InputError, RidecastWarning
from ridecast.models import LinearModel, StateSpace, build, check_model
from ridecast.simulate import (
    Response,
    check_wheelbase,
    run_attributes,
    static_state,
    time_grid,
    wheel_input_array,
)
from ridecast.vehicle import CORNERS, Vehicle

METHODS = ("auto", "linear", "stepper")


def _model_options(model: LinearModel) -> dict[str, Any]:
    if model.name == "quarter":
        return {"corner": model.corners[0], "sprung_mass": model.sprung_mass}
    return {}


def prepare_model(
    model: str | LinearModel,
    vehicle: Vehicle | None,
    controller: Controller,
    **model_options: Any,
) -> LinearModel:
    """The model to control: built by name (or taken as given, with ``vehicle`` None or the
    one it was built from), with the passive damping removed at the corners that get a
    semi-active damper (rebuilt from a vehicle copy)."""
    if not isinstance(model, str):
        check_model(model)  # a Vehicle passed for its model, as simulate says it
    if isinstance(model, LinearModel):
        if model_options:
            raise InputError("model options apply when the model is given by name")
        if vehicle is not None and vehicle != model.vehicle:
            # Rebuilding would mix the two (a quarter car kept the first's sprung mass).
            raise InputError(
                f"model {model.name!r} was built for vehicle {model.vehicle.name!r}, not the "
                f"vehicle {vehicle.name!r} given: give the model by name to build it for "
                "that vehicle, or no vehicle"
            )
        vehicle = model.vehicle
        model_options = _model_options(model)
        name = model.name
    else:
        if vehicle is None:
            raise InputError(f"model {model!r}: a vehicle is needed to build it")
        name = model
        model = build(vehicle, name, **model_options)
    fitted = semi_active_corners(plant(model).corners, controller)
    if not fitted:
        return model
    # A half-car axle stands for its two corners.
    wheels = [c for c in CORNERS if any(c == f or c.startswith(f + "_") for f in fitted)]
    corners = dict(vehicle.corners)
    for corner in wheels:
        corners[corner] = dataclasses.replace(corners[corner], damping=0.0)
    # The same vehicle, its passive dampers replaced by the controlled ones: same source.
    return build(vehicle.replace(corners=corners, source=vehicle.source), name, **model_options)


@dataclass(frozen=True)
class ClosedLoop:
    """A linear closed loop (see :func:`closed_loop`).

    Attributes
    ----------
    state_space : x' = A x + B u, y = C x + D u with u the road inputs [displacements,
        velocities] and y the model channels, then the actuator forces [N], then the travel
        rates [m/s] of the actuator corners.
    feedback : the laws.
    gain, road_gain : K, G of F = -K x + G u.
    """

    state_space: StateSpace
    feedback: Feedback
    gain: np.ndarray
    road_gain: np.ndarray


def closed_loop(model: LinearModel, controller: Controller) -> ClosedLoop:
    """The linear closed loop of ``model`` under linear laws with ideal actuators.

    A_cl = A - B_f K, B_cl = B_road + B_f G, C_cl = C - D_f K, D_cl = D_road + D_f G
    (D_f: the accelerations depend on the forces directly).
    """
    the_plant = plant(model)
    laws = feedback(the_plant, controller)
    if not laws.is_linear:
        names = sorted({type(law).__name__ for law in laws.laws if not law.is_linear})
        raise InputError(
            f"closed_loop: {', '.join(names)} with these actuator limits is not linear; "
            "use simulate_controlled (stepper)"
        )
    gain, road_gain = laws.linear_gains()
    return ClosedLoop(_closed_state_space(the_plant, gain, road_gain), laws, gain, road_gain)


def _closed_state_space(the_plant: Plant, gain: np.ndarray, road_gain: np.ndarray) -> StateSpace:
    p = the_plant.n_actuators
    a = the_plant.A - the_plant.B_force @ gain
    b = the_plant.B_road + the_plant.B_force @ road_gain
    c = np.vstack([the_plant.C - the_plant.D_force @ gain, -gain, the_plant.travel_rate])
    d = np.vstack(
        [
            the_plant.D_road + the_plant.D_force @ road_gain,
            road_gain,
            np.zeros((p, b.shape[1])),
        ]
    )
    model = the_plant.model
    ss = model.state_space()
    outputs = [
        *model.channels,
        *(f"{corner}_actuator_force" for corner in the_plant.corners),
        *(f"{corner}_travel_rate" for corner in the_plant.corners),
    ]
    return StateSpace(a, b, c, d, ss.states, ss.inputs, outputs)


def road_input(model: LinearModel, wheel_inputs: Any) -> np.ndarray:
    """The model's road input (2 m_r, n_batch, n_time): displacements then velocities.

    Model inputs = ``model.wheel_input_weights`` @ wheel inputs; rows of lateral inputs
    (``*_road_lateral``) take the lateral wheel inputs (zero when the road has none). Every
    array the model uses must be (4, n_time) or (n_realizations, 4, n_time), n_time that of
    ``wheel_inputs.time``, and finite (as :func:`ridecast.simulate.simulate` requires).
    """
    n_time = np.size(wheel_inputs.time)
    weights = model.wheel_input_weights
    is_lateral = np.array([name.endswith("_road_lateral") for name in model.road_inputs])
    vertical = _road_array(wheel_inputs, "vertical", n_time)
    velocity = _road_array(wheel_inputs, "vertical_velocity", n_time)
    lateral = getattr(wheel_inputs, "lateral", None)
    if lateral is None or not np.any(is_lateral):
        lateral = lateral_velocity = np.zeros_like(vertical)
    else:
        lateral = _road_array(wheel_inputs, "lateral", n_time)
        lateral_velocity = _road_array(wheel_inputs, "lateral_velocity", n_time)
    if not (velocity.shape == lateral.shape == lateral_velocity.shape == vertical.shape):
        raise InputError(
            "wheel_inputs: every input array needs the same realisation count (vertical "
            f"{vertical.shape}, vertical_velocity {velocity.shape}, lateral {lateral.shape}, "
            f"lateral_velocity {lateral_velocity.shape})"
        )
    disp = np.where(
        is_lateral[None, :, None],
        np.einsum("mc,rct->rmt", weights, lateral),
        np.einsum("mc,rct->rmt", weights, vertical),
    )
    vel = np.where(
        is_lateral[None, :, None],
        np.einsum("mc,rct->rmt", weights, lateral_velocity),
        np.einsum("mc,rct->rmt", weights, velocity),
    )
    return np.concatenate([disp, vel], axis=1).transpose(1, 0, 2)


def _road_array(wheel_inputs: Any, name: str, n_time: int) -> np.ndarray:
    """``wheel_inputs.<name>`` as a finite (n_realizations, 4, n_time) array, or an
    InputError naming it (a NaN velocity reached only the outputs' direct term: every
    channel NaN at that sample, no error)."""
    value = wheel_input_array(wheel_inputs, name, n_time)
    if not np.all(np.isfinite(value)):
        r, c, k = (int(i) for i in np.unravel_index(np.argmax(~np.isfinite(value)), value.shape))
        raise InputError(
            f"wheel_inputs.{name}: value {float(value[r, c, k])} at realisation {r}, corner "
            f"{getattr(wheel_inputs, 'corners', CORNERS)[c]}, sample {k} is not finite: every "
            "input sample must be finite"
        )
    return value


@dataclass(frozen=True)
class ControlledRun:
    """Raw result of :func:`run_controlled` (arrays with the batch axis second).

    Attributes
    ----------
    model : the controlled model (semi-active corners without passive damping).
    controller : the controller as given.
    feedback : the laws.
    time : (n_time,). [s]
    channels : channel names (model channels, actuator forces, actuator powers).
    values : (n_channels, n_batch, n_time).
    method : "linear" or "stepper"; substeps : RK4 steps per sample (stepper), else 0.
    states : (n_x, n_batch, n_time) or None (linear route).
    """

    model: LinearModel
    controller: Controller
    feedback: Feedback
    time: np.ndarray
    channels: list[str]
    values: np.ndarray
    method: str
    substeps: int
    states: np.ndarray | None


def run_controlled(
    model: str | LinearModel,
    vehicle: Vehicle | None,
    wheel_inputs: Any,
    controller: Controller,
    *,
    method: str = "auto",
    substeps: int | None = None,
    initial_state: ArrayLike | None = None,
    progress: Callable[[float], Any] | None = None,
    **model_options: Any,
) -> ControlledRun:
    """Simulate the controlled vehicle; see :func:`simulate_controlled` (this returns the
    raw arrays, (channel, batch, time))."""
    if method not in METHODS:
        raise InputError(f"method = {method!r}: must be one of {', '.join(METHODS)}")
    if substeps is not None:
        whole = isinstance(substeps, Real) and not isinstance(substeps, bool)
        whole = whole and math.isfinite(substeps) and int(substeps) == substeps
        if not (whole and substeps >= 1):
            raise InputError(f"substeps = {substeps!r}: must be a positive integer")
        substeps = int(substeps)
    time, dt = time_grid(wheel_inputs)
    model = prepare_model(model, vehicle, controller, **model_options)
    check_wheelbase(model, wheel_inputs)
    the_plant = plant(model)
    laws = feedback(the_plant, controller)
    road = road_input(model, wheel_inputs)
    n_x, n_batch = the_plant.n_states, road.shape[1]
    if initial_state is None:
        # At rest in static equilibrium on the road heights at t = 0, as the passive route.
        x0 = np.zeros((n_x, n_batch))
        static = static_state(model, road[: len(model.road_inputs), :, 0])
        x0[: static.shape[0]] = static
    else:
        x0 = real_array(initial_state, "initial_state")
        if x0.shape not in ((n_x,), (n_batch, n_x)):
            raise InputError(
                f"initial_state: shape {x0.shape} must be ({n_x},) or ({n_batch}, {n_x}) "
                f"(states [q, q'] of model {model.name!r})"
            )
        if not np.all(np.isfinite(x0)):
            index = np.unravel_index(np.argmax(~np.isfinite(x0)), x0.shape)
            where = tuple(int(i) for i in index)
            raise InputError(
                f"initial_state: value {float(x0[where])} at index "
                f"{where[0] if x0.ndim == 1 else where} is not finite: it must be finite"
            )
        x0 = np.broadcast_to(x0, (n_batch, n_x)).T.copy()
    _check_stability(the_plant, laws, controller)
    if method == "auto":
        method = "linear" if laws.is_linear else "stepper"
    if method == "linear":
        if not laws.is_linear:
            raise InputError("method 'linear' needs linear laws with ideal actuators")
        values, states = _linear_route(the_plant, laws, road, dt, x0), None
        used_substeps = 0
    else:
        states, device, used_substeps = integrate(laws, road, dt, x0, substeps, progress)
        values = _outputs(the_plant, laws, states, device, road)
    channels = [
        *model.channels,
        *(f"{c}_actuator_force" for c in the_plant.corners),
        *(f"{c}_actuator_power" for c in the_plant.corners),
    ]
    return ControlledRun(
        model, controller, laws, time, channels, values, method, used_substeps, states
    )


def check_controller(model: LinearModel, controller: Controller, dt: float) -> None:
    """The errors :func:`run_controlled` would raise for ``controller`` on the built ``model``
    at sample interval ``dt`` [s] before simulating -- a law that does not fit the model, an
    LQR without a stabilising solution, an unstable closed loop (refused as in
    :func:`_check_stability`), a closed loop that needs RK4 steps under
    :data:`ridecast.control.stepper.MIN_STEP` -- without simulating. Warnings are left to the
    run. For ``ridecast compare``, which checks every law before running any."""
    from ridecast.control.stepper import default_substeps

    the_plant = plant(prepare_model(model, None, controller))
    laws = feedback(the_plant, controller)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RidecastWarning)
        _check_stability(the_plant, laws, controller)
    if not laws.is_linear:
        default_substeps(laws, dt)


#: Largest real part of a closed-loop eigenvalue that counts as stable: this fraction of the
#: largest |eigenvalue| (free modes sit at 0 within round-off) [-], and at least
#: GROWTH_FLOOR [1/s] (a mode that grows by e^0.1 in 100 s changes no ride result, and an
#: undamped wheel hop nudged by an active force grows at 1e-7-4e-6 1/s).
STABILITY_TOLERANCE = 1e-9
GROWTH_FLOOR = 1e-3


def _check_stability(the_plant: Plant, laws: Feedback, controller: Controller) -> None:
    """Refuse an unstable closed loop, unless every active corner with a nonzero gain has a
    force limit f_max: that bounds the response of the (stable) passive car, and the loop is
    then warned of (RidecastWarning), not refused. A lag (time_constant) or a dead band
    (f_min) bounds nothing: with only those an unstable loop is an error, as is one where any
    active corner is unlimited.

    The loop is taken without its limits: x' = A x + B_f F with F = -K x, or, at a lagged
    actuator, tau F' = -K x - F (semi-active dampers at c_min, their least damping). An active
    force that reacts on the body can destabilise the car: an ideal groundhook on wu2020's
    quarter car from c_ground = 14 kN s/m; a lag can destabilise a stiff skyhook (1e5 N s/m
    behind 50 ms). A car unstable without control is said where it is built
    (:func:`ridecast.modal.static_instability`), not blamed on the law.
    """
    gain = laws.linear_gains(semi_active_coefficient="min")[0]
    semi = laws.semi_active[:, 0]
    active = ~semi & np.any(gain != 0.0, axis=1)
    if not np.any(active):
        return  # passive and semi-active (dissipative) corners only
    if _unstable(the_plant.A) is not None:
        return  # the car itself is unstable
    lagged = laws.lagged[:, 0] & active
    instant = (active & ~lagged) | semi
    a = the_plant.A - the_plant.B_force[:, instant] @ gain[instant]
    if np.any(lagged):
        tau = laws.time_constant[lagged, 0][:, None]
        a = np.block(
            [
                [a, the_plant.B_force[:, lagged]],
                [-gain[lagged] / tau, -np.eye(int(lagged.sum())) / tau],
            ]
        )
    growth = _unstable(a)
    if growth is None:
        return
    text = (
        f"{controller_description(controller)}, on {the_plant.model.name}: the closed loop is "
        f"unstable, a mode grows as exp({growth:.3g} t), t in s (eigenvalues of the loop "
        f"without its limits{', with the actuator lag' if np.any(lagged) else ''}); lower "
        "the gains (a groundhook or hybrid force reacts on the body; an LQR's force_weight "
        "sets its gains; a lag delays the force)"
    )
    unbounded = active & ~np.isfinite(laws.f_max[:, 0])
    if np.any(unbounded):
        # a block model's corners are "<model>:<corner>": the corners once each
        named = [
            c.rpartition(":")[2] for c, u in zip(the_plant.corners, unbounded, strict=True) if u
        ]
        corners = ", ".join(dict.fromkeys(named))
        raise InputError(
            f"{text}; or give f_max at {corners}: a force limit bounds the response of a "
            "loop that stays unstable (a warning then, not this error)"
        )
    warnings.warn(
        f"{text}; only the force limit f_max bounds the response", RidecastWarning, stacklevel=3
    )


def _unstable(a: np.ndarray) -> float | None:
    """The largest real part [1/s] of an eigenvalue of ``a`` if it is positive (beyond
    :data:`STABILITY_TOLERANCE` of the largest |eigenvalue| and :data:`GROWTH_FLOOR`),
    else None."""
    eigenvalues = np.linalg.eigvals(a)
    growth = float(eigenvalues.real.max())
    limit = max(STABILITY_TOLERANCE * float(np.abs(eigenvalues).max()), GROWTH_FLOOR)
    return growth if growth > limit else None


def _linear_route(
    the_plant: Plant, laws: Feedback, road: np.ndarray, dt: float, x0: np.ndarray
) -> np.ndarray:
    from ridecast.simulate import lsim_foh, road_rates

    gain, road_gain = laws.linear_gains()
    ss = _closed_state_space(the_plant, gain, road_gain)
    p = the_plant.n_actuators
    rates = road_rates(road.shape[0] // 2)
    y = lsim_foh(ss.A, ss.B, ss.C, ss.D, road.transpose(1, 0, 2), dt, x0.T, rates=rates)
    y = np.asarray(y).transpose(1, 0, 2)  # (n_out, n_batch, n_time)
    forces, rates = y[-2 * p : -p], y[-p:]
    return np.concatenate([y[: -2 * p], forces, forces * rates], axis=0)


def _outputs(
    the_plant: Plant, laws: Feedback, states: np.ndarray, device: np.ndarray, road: np.ndarray
) -> np.ndarray:
    n_x, n_batch, n_time = states.shape
    flat_x = states.reshape(n_x, -1)
    flat_u = road.reshape(road.shape[0], -1)
    flat_d = device.reshape(device.shape[0], -1)
    forces = laws.force(flat_x, flat_d)
    y = the_plant.C @ flat_x + the_plant.D_road @ flat_u + the_plant.D_force @ forces
    power = forces * (the_plant.travel_rate @ flat_x)
    return np.concatenate([y, forces, power], axis=0).reshape(-1, n_batch, n_time)


def simulate_controlled(
    model: str | LinearModel,
    vehicle: Vehicle | None,
    wheel_inputs: Any,
    controller: Controller,
    *,
    method: str = "auto",
    substeps: int | None = None,
    initial_state: ArrayLike | None = None,
    progress: Callable[[float], Any] | None = None,
    **model_options: Any,
) -> Response:
    """Time response of a vehicle model under a control law.

    Parameters
    ----------
    model : model name (``ridecast.models.MODEL_NAMES``) or a built model.
    vehicle : the vehicle (None: the model's own).
    wheel_inputs : :class:`ridecast.road.WheelInputs` (one road or a batch).
    controller : a law (every actuator corner), or {corner: law} (others passive).
    method : ``"auto"`` (linear route when the closed loop is linear, else the stepper),
        ``"linear"`` or ``"stepper"``.
    substeps : RK4 steps per sample interval (stepper; default from the fastest rate).
    initial_state : [q, q'] at t = 0 (with the actuators' lag states, if any), shape (n_x,)
        or (n_realizations, n_x); default: at rest in static equilibrium on the road heights
        at t = 0 (the name and default of :func:`ridecast.simulate.simulate`'s).
    progress : called with the fraction done (stepper only; the linear route is fast).
    **model_options : builder options when ``model`` is a name (quarter: ``corner``,
        ``sprung_mass``).

    Returns
    -------
    ridecast.simulate.Response
        The model's channels plus ``<corner>_actuator_force`` [N] and
        ``<corner>_actuator_power`` [W].

    Raises
    ------
    InputError
        A bad argument; wheel inputs whose time step is not constant and positive, or with a
        sample that is not finite; an unstable closed loop (eigenvalues of the loop without
        its limits, with the actuators' lag states, semi-active dampers at c_min) unless every
        active corner has a force limit ``f_max`` -- a lag or a dead band alone bounds
        nothing, so an unstable loop with only those is an error.
    ridecast.simulate.NonFiniteResponse
        The stepper's state stopped being finite (a law too stiff for its substeps).

    Warns
    -----
    RidecastWarning
        An unstable closed loop whose every active corner has ``f_max`` (only the limit bounds
        its response); a time step that skips (aliases) the road at the inputs' speed
        (:func:`ridecast.road.wheels.coarse_time_step`, as :func:`ridecast.simulate.simulate`).
    """
    run = run_controlled(
        model,
        vehicle,
        wheel_inputs,
        controller,
        method=method,
        substeps=substeps,
        initial_state=initial_state,
        progress=progress,
        **model_options,
    )
    return to_response(run, wheel_inputs)


def controller_label(controller: Controller) -> str:
    """A short text for a controller (its repr; a mapping as corner=law pairs)."""
    if isinstance(controller, Law):
        return repr(controller)
    return ", ".join(f"{corner}={law!r}" for corner, law in controller.items())


def controller_description(controller: Controller) -> str:
    """The controller for an engineer (:meth:`Law.describe`; a mapping as corner: law)."""
    if isinstance(controller, Law):
        return controller.describe()
    return "; ".join(f"{corner}: {law.describe()}" for corner, law in controller.items())


def to_response(run: ControlledRun, wheel_inputs: Any):
    """The :class:`ridecast.simulate.Response` of a :class:`ControlledRun`."""
    model = run.model
    attrs = {
        **run_attributes(model, getattr(wheel_inputs, "speed", 0.0)),
        "hold": "foh",
        "static_tire_loads": {
            f"{corner}_tire_force": float(load) for corner, load in model.static_tire_loads.items()
        },
        "controller": controller_label(run.controller),
        "method": run.method,
        "substeps": run.substeps,
    }
    return Response(run.time, run.channels, run.values.transpose(1, 0, 2), attrs)
