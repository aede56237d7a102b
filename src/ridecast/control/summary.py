"""Actuator figures of a controlled run: force RMS and peak, power, energy."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import trapezoid

from ridecast.errors import InputError

if TYPE_CHECKING:
    from ridecast.control.feedback import Controller
    from ridecast.models import LinearModel
    from ridecast.road import WheelInputs
    from ridecast.simulate import Response
    from ridecast.vehicle import Vehicle


def actuator_energy(power: ArrayLike, dt: float) -> dict[str, NDArray[np.float64]]:
    """Energy figures from actuator power samples P(t) = F v_r [W] (time on the last axis).

    Returns (trapezoidal rule over the record) [J]:

    - ``energy_supplied``: integral of max(P, 0), the work a non-regenerative actuator must
      supply;
    - ``energy_absorbed``: integral of max(-P, 0), the work taken from the vehicle
      (dissipated by a damper, or recoverable by a regenerative actuator);
    - ``net_work``: integral of P = supplied - absorbed.
    """
    p = np.asarray(power, float)
    if p.shape[-1] < 2:
        raise InputError("power: needs at least two samples")
    if not (np.isfinite(dt) and dt > 0):
        raise InputError(f"dt = {dt!r}: must be positive [s]")
    supplied = trapezoid(np.maximum(p, 0.0), dx=dt, axis=-1)
    absorbed = trapezoid(np.maximum(-p, 0.0), dx=dt, axis=-1)
    return {
        "energy_supplied": supplied,
        "energy_absorbed": absorbed,
        "net_work": supplied - absorbed,
    }


def actuator_summary(
    force: ArrayLike, power: ArrayLike, dt: float
) -> dict[str, NDArray[np.float64]]:
    """Force RMS and peak [N], mean power [W] and the energies of :func:`actuator_energy` [J].

    ``force`` and ``power`` have time on the last axis; results have the leading shape.
    """
    f = np.asarray(force, float)
    p = np.asarray(power, float)
    out = {
        "force_rms": np.sqrt(np.mean(f**2, axis=-1)),
        "force_peak": np.max(np.abs(f), axis=-1),
        "power_mean": np.mean(p, axis=-1),
    }
    out.update(actuator_energy(p, dt))
    return out


def actuator_report(response: Response) -> dict[str, dict[str, float | list]]:
    """Per actuator corner, :func:`actuator_summary` of a controlled response, JSON-ready
    (floats; lists over realisations when there are several). {} without actuator channels.

    For ``ridecast simulate --controller``: ``document["actuators"] = actuator_report(r)``.
    """
    out = {}
    for name in response.channels:
        if not name.endswith("_actuator_force"):
            continue
        corner = name[: -len("_actuator_force")]
        figures = actuator_summary(
            response[name], response[f"{corner}_actuator_power"], response.dt
        )
        out[corner] = {
            key: (value.tolist() if value.size > 1 else float(value[0]))
            for key, value in figures.items()
        }
    return out


#: Rows of :func:`comparison_metrics`: key -> (label, unit).
COMPARISON_ROWS: dict[str, tuple[str, str]] = {
    "seat_weighted_rms": ("seat a_w (ISO 2631-1 Wk)", "m/s^2"),
    "heave_acc_rms": ("heave acceleration RMS", "m/s^2"),
    "pitch_acc_rms": ("pitch acceleration RMS", "rad/s^2"),
    "roll_acc_rms": ("roll acceleration RMS", "rad/s^2"),
    "body_acc_rms": ("body acc. above wheels RMS (mean)", "m/s^2"),
    "travel_rms": ("suspension travel RMS (max corner)", "m"),
    "travel_max": ("suspension travel peak (max corner)", "m"),
    "tire_force_rms": ("dynamic tyre load RMS (max corner)", "N"),
    "dynamic_load_coefficient": ("dynamic load coefficient (max)", "-"),
    "lift_off_fraction": ("tyre lift-off, share of samples (max)", "-"),
    "force_rms": ("actuator force RMS (max corner)", "N"),
    "force_peak": ("actuator force peak (max corner)", "N"),
    "energy_supplied": ("actuator energy supplied (sum)", "J"),
    "energy_absorbed": ("actuator energy absorbed (sum)", "J"),
}


def comparison_metrics(response: Response, weighting: str = "Wk") -> dict[str, float | None]:
    """Ride and actuator figures of a controlled response, one number each (the mean over
    realisations): the rows of :data:`COMPARISON_ROWS`; None where the model lacks the
    channel (no seat, no roll in a half car).

    Seat a_w: ISO 2631-1:1997 Eq. 1 with the Wk weighting (:func:`ridecast.metrics.
    weighted_rms`). Per-corner figures take the worst corner (travel, tyre load, force) or
    the mean (body acceleration); energies are summed over the actuators.
    """
    from ridecast.metrics import lift_off_fraction, peak, rms, weighted_rms

    channels = getattr(response, "channels", None) or []
    corners = [c[: -len("_actuator_force")] for c in channels if c.endswith("_actuator_force")]
    if not corners:
        # A passive ridecast.simulate response ended in a zero-size reduction.
        raise InputError(
            f"response: {type(response).__name__} has no <corner>_actuator_force channel: "
            "comparison_metrics needs a controlled response (ridecast.control."
            "simulate_controlled; Passive() gives the passive car's)"
        )
    out: dict[str, float | None] = dict.fromkeys(COMPARISON_ROWS)

    def mean(value) -> float:
        return float(np.mean(value))

    if "seat_acc" in channels:
        out["seat_weighted_rms"] = mean(weighted_rms(response["seat_acc"], response.fs, weighting))
    for name in ("heave", "pitch", "roll"):
        if f"{name}_acc" in channels:
            out[f"{name}_acc_rms"] = mean(rms(response[f"{name}_acc"]))
    body = [rms(response[f"{c}_body_acc"]) for c in corners]
    out["body_acc_rms"] = mean(np.mean(body, axis=0))
    out["travel_rms"] = mean(np.max([rms(response[f"{c}_travel"]) for c in corners], axis=0))
    out["travel_max"] = mean(np.max([peak(response[f"{c}_travel"]) for c in corners], axis=0))
    tire = [rms(response[f"{c}_tire_force"]) for c in corners]
    out["tire_force_rms"] = mean(np.max(tire, axis=0))
    static = response.attrs.get("static_tire_loads") or {}
    loads = [static.get(f"{c}_tire_force") for c in corners]
    if all(load for load in loads):
        ratios = [t / load for t, load in zip(tire, loads, strict=True)]
        out["dynamic_load_coefficient"] = mean(np.max(ratios, axis=0))
        lift_off = [
            lift_off_fraction(response[f"{c}_tire_force"], load)
            for c, load in zip(corners, loads, strict=True)
        ]
        out["lift_off_fraction"] = mean(np.max(lift_off, axis=0))
    dt = response.dt
    forces = [response[f"{c}_actuator_force"] for c in corners]
    powers = [response[f"{c}_actuator_power"] for c in corners]
    out["force_rms"] = mean(np.max([rms(f) for f in forces], axis=0))
    out["force_peak"] = mean(np.max([peak(f) for f in forces], axis=0))
    energies = [actuator_energy(p, dt) for p in powers]
    out["energy_supplied"] = mean(np.sum([e["energy_supplied"] for e in energies], axis=0))
    out["energy_absorbed"] = mean(np.sum([e["energy_absorbed"] for e in energies], axis=0))
    return out


def compare_controllers(
    model: str | LinearModel,
    vehicle: Vehicle | None,
    wheel_inputs: WheelInputs,
    controllers: Mapping[str, Controller],
    **options: Any,
) -> dict[str, dict[str, float | None]]:
    """:func:`comparison_metrics` of each controller on the same road.

    ``controllers`` maps a label to a controller (a law or {corner: law});
    ``options`` go to :func:`ridecast.control.simulate_controlled`. The row
    ``lift_off_fraction`` says when a law lifts a tyre off the road (the ``compare``
    command then warns, :func:`ridecast.metrics.lift_off_warning`).
    """
    from ridecast.control.simulation import simulate_controlled

    if not isinstance(controllers, Mapping):
        raise InputError(
            f"controllers: a {type(controllers).__name__}: must be a {{label: controller}} "
            "mapping, e.g. {'skyhook': Skyhook()}"
        )
    return {
        label: comparison_metrics(
            simulate_controlled(model, vehicle, wheel_inputs, controller, **options)
        )
        for label, controller in controllers.items()
    }
