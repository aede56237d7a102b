"""Linear vehicle ride models: quarter, half, full 7-, 8- and 14-DOF, all from one assembler.

Each builder declares bodies, elements, road inputs, actuators and output channels; the
matrices come from :class:`ridecast.assembly.Assembler`. Coordinates are measured from static
equilibrium (gravity enters only :attr:`LinearModel.static_tire_loads`).

DOF names: body ``heave`` [m], ``lateral`` [m], ``roll`` [rad], ``pitch`` [rad], ``yaw``
[rad]; wheels ``<corner>_wheel`` (vertical) and ``<corner>_wheel_lateral`` [m]; ``seat`` [m].
Road inputs: ``<corner>_road`` (vertical) and ``<corner>_road_lateral`` [m]. Actuators:
``<corner>_actuator`` [N], acting between the body point above the wheel and the wheel,
positive extending the suspension. The half car's corners are the axles ``front``, ``rear``.

Output channels (SI, angles in rad): ``heave_acc``, ``roll_acc``, ``pitch_acc``,
``lateral_acc``, ``yaw_acc`` (as the model has them), ``seat_acc``, and per corner C:
``C_body_acc`` (the body point above the wheel), ``C_wheel_acc``, ``C_travel`` (body point
minus wheel displacement, positive in extension), ``C_tire_force`` (dynamic tyre load,
positive in compression, N), ``C_road``; the 14-DOF model adds ``C_tire_lateral_force``
(the dynamic lateral tyre force on the wheel, positive to the left, +y, N).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ridecast.assembly import (
    Assembler,
    Coefficients,
    body_point_lateral,
    body_point_vertical,
    combine,
)
from ridecast.decouple import equivalent_corner_masses
from ridecast.errors import InputError
from ridecast.names import MODEL_NAMES
from ridecast.vehicle import CORNERS, Corner, Vehicle, check_corner, check_mass

if TYPE_CHECKING:
    import control

#: Standard gravity, the value of 1 g. [m/s^2]
GRAVITY = 9.80665


@dataclass(frozen=True)
class Output:
    """An output channel, linear in displacements, velocities, accelerations and inputs.

    Each field maps DOF (or input) names to coefficients:
    ``y = d.q + v.q' + a.q'' + road.u + road_velocity.u'``.
    """

    displacement: Coefficients = field(default_factory=dict)
    velocity: Coefficients = field(default_factory=dict)
    acceleration: Coefficients = field(default_factory=dict)
    road: Coefficients = field(default_factory=dict)
    road_velocity: Coefficients = field(default_factory=dict)


@dataclass(frozen=True)
class StateSpace:
    """x' = A x + B u, y = C x + D u.

    States are the DOF displacements then the DOF velocities (``<dof>_velocity``). Inputs are
    the road displacements [m], then the road velocities (``<input>_velocity``) [m/s], then
    the actuator forces [N] when requested. Outputs are the model's channels.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: list[str]
    inputs: list[str]
    outputs: list[str]


@dataclass(frozen=True)
class LinearModel:
    """A linear ride model ``M q'' + C q' + K q = K_u u + C_u u' + B_f f``.

    Attributes
    ----------
    name : model name (``"quarter"``, ``"half"``, ``"full7"``, ``"full8"``, ``"full14"``).
    vehicle : the vehicle it was built from.
    dofs : DOF names.
    mass_matrix, damping_matrix, stiffness_matrix : M, C, K (n x n). Entry (i, j) is the
        generalised force of DOF i (N for a translation, N m for a rotation) per unit
        acceleration, velocity or displacement of DOF j (m for a translation, rad for a
        rotation): M [kg; kg m^2 between rotations]; C [N s/m between translations,
        N m s/rad between rotations, N s/rad for a force per angular rate, N s for a moment
        per velocity]; K [N/m, N m/rad, N/rad for a force per angle, N for a moment per
        displacement].
    road_inputs : names of the road inputs u [m].
    input_stiffness_matrix, input_damping_matrix : K_u [N/m; N for a rotation's row],
        C_u [N s/m; N s for a rotation's row] (n x m).
    actuators : actuator names (forces f [N]); actuator_matrix : B_f (n x p) [-; m for a
        rotation's row: the moment arm].
    corners : the corners (or axles) whose channels the model outputs.
    wheel_input_weights : (m x 4) map from the four wheels' inputs (CORNERS order, vertical,
        and for lateral inputs the lateral ones) to this model's road inputs.
    outputs : channel name -> :class:`Output`.
    static_tire_loads : corner -> static tyre load under gravity [N].
    sprung_mass : the body mass this model carries (the corner mass for a quarter car). [kg]
    """

    name: str
    vehicle: Vehicle
    dofs: list[str]
    mass_matrix: np.ndarray
    damping_matrix: np.ndarray
    stiffness_matrix: np.ndarray
    road_inputs: list[str]
    input_stiffness_matrix: np.ndarray
    input_damping_matrix: np.ndarray
    actuators: list[str]
    actuator_matrix: np.ndarray
    corners: list[str]
    wheel_input_weights: np.ndarray
    outputs: dict[str, Output]
    static_tire_loads: dict[str, float]
    sprung_mass: float
    elements: list[Any] = field(default_factory=list, repr=False)

    @property
    def n_dofs(self) -> int:
        return len(self.dofs)

    @property
    def channels(self) -> list[str]:
        """Output channel names, in state-space output order."""
        return list(self.outputs)

    def state_space(self, actuators: bool = False) -> StateSpace:
        """The first-order form (see :class:`StateSpace`); with ``actuators`` their forces are
        inputs after the road velocities."""
        n = self.n_dofs
        m_inv = np.linalg.inv(self.mass_matrix)
        acc_q = -m_inv @ self.stiffness_matrix
        acc_v = -m_inv @ self.damping_matrix
        acc_u = m_inv @ self.input_stiffness_matrix
        acc_du = m_inv @ self.input_damping_matrix
        acc_f = m_inv @ self.actuator_matrix
        a = np.block([[np.zeros((n, n)), np.eye(n)], [acc_q, acc_v]])
        b_parts = [acc_u, acc_du] + ([acc_f] if actuators else [])
        b = np.vstack([np.zeros((n, sum(p.shape[1] for p in b_parts))), np.hstack(b_parts)])
        c_rows, d_rows = [], []
        for spec in self.outputs.values():
            pd = self._dof_row(spec.displacement)
            pv = self._dof_row(spec.velocity)
            pa = self._dof_row(spec.acceleration)
            qd = self._input_row(spec.road)
            qv = self._input_row(spec.road_velocity)
            c_rows.append(np.concatenate([pd + pa @ acc_q, pv + pa @ acc_v]))
            d_row = [qd + pa @ acc_u, qv + pa @ acc_du] + ([pa @ acc_f] if actuators else [])
            d_rows.append(np.concatenate(d_row))
        inputs = [*self.road_inputs, *(f"{u}_velocity" for u in self.road_inputs)]
        if actuators:
            inputs += self.actuators
        return StateSpace(
            A=a,
            B=b,
            C=np.array(c_rows).reshape(len(c_rows), 2 * n),
            D=np.array(d_rows).reshape(len(d_rows), b.shape[1]),
            states=[*self.dofs, *(f"{d}_velocity" for d in self.dofs)],
            inputs=inputs,
            outputs=self.channels,
        )

    def to_control(self, actuators: bool = False) -> control.StateSpace:
        """The state space as a python-control ``StateSpace`` (needs ``pip install control``)."""
        try:
            import control
        except ImportError:  # pragma: no cover - depends on the environment
            raise InputError(
                "to_control() needs python-control: pip install 'ridecast[control]'"
            ) from None
        ss = self.state_space(actuators=actuators)
        return control.ss(
            ss.A,
            ss.B,
            ss.C,
            ss.D,
            states=ss.states,
            inputs=ss.inputs,
            outputs=ss.outputs,
            name=self.name,
        )

    def _dof_row(self, coefficients: Coefficients) -> np.ndarray:
        row = np.zeros(self.n_dofs)
        for name, value in coefficients.items():
            row[self.dofs.index(name)] += value
        return row

    def _input_row(self, coefficients: Coefficients) -> np.ndarray:
        row = np.zeros(len(self.road_inputs))
        for name, value in coefficients.items():
            row[self.road_inputs.index(name)] += value
        return row


# --------------------------------------------------------------------------------------------
# Shared pieces


def corner_masses(vehicle: Vehicle) -> dict[str, float]:
    """Equivalent sprung mass of each corner by the lever rule (Wu 2020, Eqs. 25-28). [kg]

    See :func:`ridecast.decouple.equivalent_corner_masses`; the four sum to m_c.
    """
    b = vehicle.body
    masses = equivalent_corner_masses(
        b.mass, b.cg_to_front_axle, b.cg_to_rear_axle, b.cg_to_left_wheels, b.cg_to_right_wheels
    )
    return {corner: float(mass) for corner, mass in zip(CORNERS, masses, strict=True)}


#: Ranges of a road vehicle's corner frequencies [Hz] outside which
#: :func:`frequency_warnings` warns: body bounce on the ride rate, wheel hop on spring plus
#: tyre. Cars run 0.8-2 Hz and 10-15 Hz; the ranges leave room for trucks, race cars and
#: scaled laboratory rigs (a 2.5 kg, 900 N/m rig corner bounces at 3 Hz).
BODY_FREQUENCY_RANGE = (0.3, 5.0)
WHEEL_HOP_FREQUENCY_RANGE = (2.0, 60.0)
#: Range of a corner's body damping ratio c / (2 sqrt(k_s m_c)) [-] outside which
#: :func:`frequency_warnings` warns when the damper is not zero: cars run 0.2-0.5, and a
#: damper in kN s/m read as N s/m (1.8 for 1800) gives 3e-4.
DAMPING_RATIO_RANGE = (0.01, 5.0)
#: Range of the seat's frequency sqrt(k / m_p) / 2 pi [Hz] outside which
#: :func:`frequency_warnings` warns: car seats run 2.5-5 Hz, truck suspension seats 1-2 Hz; a
#: cushion in N/mm (30 for 30 kN/m) gives 0.1 Hz, a driver in g (80000 for 80 kg) 0.1 Hz.
SEAT_FREQUENCY_RANGE = (0.5, 20.0)


def frequency_warnings(vehicle: Vehicle) -> list[str]:
    """Corners whose undamped quarter-car frequencies lie outside any road vehicle's, and a
    body pitch, body roll or seat frequency outside them.

    Body: sqrt(k_s k_t / (k_s + k_t) / m_c) / 2 pi with m_c the corner's equivalent sprung
    mass (:func:`corner_masses`); wheel hop: sqrt((k_s + k_t) / m_u) / 2 pi; and a nonzero
    damper's ratio c / (2 sqrt(k_s m_c)) outside :data:`DAMPING_RATIO_RANGE`. A value in the
    wrong units (a tyre of 200 "N/m" meant as kN/m) passes every range check of the file yet
    puts a mode at 0.1 Hz; this names it. The body's pitch and roll, on the corners' ride
    rates k_r = k_s k_t / (k_s + k_t) (uncoupled from heave, Gillespie Ch. 5):
    sqrt(sum k_r x^2 / I_y) / 2 pi and sqrt(sum k_r y^2 / I_x) / 2 pi, in
    :data:`BODY_FREQUENCY_RANGE` (wu2020: 1.14 and 1.05 Hz; inertias in t m^2, 2.13 for
    2130 kg m^2, put the pitch at 36 Hz); the seat's sqrt(k / m_p) / 2 pi in
    :data:`SEAT_FREQUENCY_RANGE` (wu2020: 3.1 Hz). Pitch and roll are not judged when a
    corner's body bounce is named (its ride rate is the slip). Empty: nothing unusual.
    """
    masses = corner_masses(vehicle)
    warnings = []
    for corner in CORNERS:
        spec = vehicle.corners[corner]
        k_s, k_t = spec.spring_stiffness, spec.tire_stiffness
        values = (k_s, k_t, spec.unsprung_mass, masses[corner])
        if not all(math.isfinite(v) and v > 0 for v in values):
            continue  # not a vehicle file's corner (those are checked positive and finite)
        body = math.sqrt(k_s * k_t / (k_s + k_t) / masses[corner]) / (2.0 * math.pi)
        wheel = math.sqrt((k_s + k_t) / spec.unsprung_mass) / (2.0 * math.pi)
        for name, value, (low, high) in (
            ("body bounce", body, BODY_FREQUENCY_RANGE),
            ("wheel hop", wheel, WHEEL_HOP_FREQUENCY_RANGE),
        ):
            if not low <= value <= high:
                warnings.append(
                    f"{corner}: {name} at {value:.3g} Hz, outside {low:g}-{high:g} Hz (spring "
                    f"{k_s:g} N/m, tyre {k_t:g} N/m, unsprung {spec.unsprung_mass:g} kg, "
                    f"sprung {masses[corner]:.4g} kg): are the units right?"
                )
        ratio = spec.damping / (2.0 * math.sqrt(k_s * masses[corner]))
        low, high = DAMPING_RATIO_RANGE
        if spec.damping > 0 and not low <= ratio <= high:
            warnings.append(
                f"{corner}: damping ratio {ratio:.3g}, outside {low:g}-{high:g} (damper "
                f"{spec.damping:g} N s/m, spring {k_s:g} N/m, sprung {masses[corner]:.4g} kg): "
                "are the units right?"
            )
    # The inertias are judged on ride rates found plausible (a tyre in the wrong units has
    # been named above; its pitch and roll would say it again).
    bounce = any("body bounce" in warning for warning in warnings)
    return warnings + _body_and_seat_warnings(vehicle, inertias=not bounce)


def _body_and_seat_warnings(vehicle: Vehicle, inertias: bool) -> list[str]:
    """The pitch and roll (with ``inertias``) and seat checks of :func:`frequency_warnings`."""
    b = vehicle.body
    rates, points = [], []
    for corner in CORNERS:
        spec = vehicle.corners[corner]
        k_s, k_t = spec.spring_stiffness, spec.tire_stiffness
        if not all(math.isfinite(v) and v > 0 for v in (k_s, k_t)):
            inertias = False  # not a vehicle file's corner (those are checked positive, finite)
        rates.append(k_s * k_t / (k_s + k_t))
        points.append(vehicle.corner_position(corner))
    warnings = []
    low, high = BODY_FREQUENCY_RANGE
    for name, inertia, axis in (("pitch", b.pitch_inertia, 0), ("roll", b.roll_inertia, 1)):
        if not (inertias and math.isfinite(inertia) and inertia > 0):
            continue
        stiffness = sum(k * point[axis] ** 2 for k, point in zip(rates, points, strict=True))
        value = math.sqrt(stiffness / inertia) / (2.0 * math.pi)
        if not low <= value <= high:
            radius = math.sqrt(inertia / b.mass) if b.mass > 0 else math.nan
            warnings.append(
                f"body: {name} at {value:.3g} Hz on the corners' ride rates, outside "
                f"{low:g}-{high:g} Hz ({name} inertia {inertia:g} kg m^2, body {b.mass:g} kg: "
                f"radius of gyration {radius:.3g} m): are the units right?"
            )
    seat = vehicle.seat
    if seat is not None and all(math.isfinite(v) and v > 0 for v in (seat.mass, seat.stiffness)):
        value = math.sqrt(seat.stiffness / seat.mass) / (2.0 * math.pi)
        low, high = SEAT_FREQUENCY_RANGE
        if math.isfinite(value) and not low <= value <= high:
            warnings.append(
                f"seat: {value:.3g} Hz, outside {low:g}-{high:g} Hz (cushion "
                f"{seat.stiffness:g} N/m, driver {seat.mass:g} kg): are the units right?"
            )
    return warnings


def _corner_outputs(
    outputs: dict[str, Output],
    corner: str,
    body_point: Coefficients,
    wheel: str,
    road: str,
    spec: Corner,
) -> None:
    """The five standard channels of one corner."""
    k_t, c_t = spec.tire_stiffness, spec.tire_damping
    outputs[f"{corner}_body_acc"] = Output(acceleration=body_point)
    outputs[f"{corner}_wheel_acc"] = Output(acceleration={wheel: 1.0})
    outputs[f"{corner}_travel"] = Output(displacement={**_negate({wheel: 1.0}), **body_point})
    outputs[f"{corner}_tire_force"] = Output(
        displacement={wheel: -k_t},
        velocity={wheel: -c_t},
        road={road: k_t},
        road_velocity={road: c_t},
    )
    outputs[f"{corner}_road"] = Output(road={road: 1.0})


def _negate(coefficients: Coefficients) -> dict[str, float]:
    return {k: -v for k, v in coefficients.items()}


def _finish(
    name: str,
    vehicle: Vehicle,
    assembler: Assembler,
    corners: list[str],
    wheel_input_weights: np.ndarray,
    outputs: dict[str, Output],
    gravity_masses: dict[str, float],
    tire_elements: dict[str, str],
    sprung_mass: float,
) -> LinearModel:
    matrices = assembler.matrices()
    # Static equilibrium under gravity: K q_s = -g * (mass on each vertical DOF).
    weight = -GRAVITY * assembler.dof_vector(gravity_masses)
    try:
        static = np.linalg.solve(matrices["stiffness"], weight)
    except np.linalg.LinAlgError:
        raise InputError(
            f"vehicle {vehicle.name!r}: the {name} model's stiffness matrix is singular (a "
            "motion no spring holds): no static equilibrium under gravity"
        ) from None
    elements = {e.name: e for e in assembler.elements}
    static_loads = {
        corner: -elements[tire].stiffness * float(elements[tire].dof_map @ static)
        for corner, tire in tire_elements.items()
    }
    return LinearModel(
        name=name,
        vehicle=vehicle,
        dofs=assembler.dofs,
        mass_matrix=matrices["mass"],
        damping_matrix=matrices["damping"],
        stiffness_matrix=matrices["stiffness"],
        road_inputs=assembler.inputs,
        input_stiffness_matrix=matrices["input_stiffness"],
        input_damping_matrix=matrices["input_damping"],
        actuators=assembler.actuators,
        actuator_matrix=matrices["actuator"],
        corners=corners,
        wheel_input_weights=wheel_input_weights,
        outputs=outputs,
        static_tire_loads=static_loads,
        sprung_mass=sprung_mass,
        elements=assembler.elements,
    )


# --------------------------------------------------------------------------------------------
# Builders


def check_vehicle(vehicle: Any) -> Vehicle:
    """``vehicle`` if it is a :class:`~ridecast.vehicle.Vehicle`, else an
    :class:`~ridecast.errors.InputError` saying how to get one (a preset's name given for it
    had raised an AttributeError)."""
    if not isinstance(vehicle, Vehicle):
        raise InputError(
            f"vehicle: a {type(vehicle).__name__} ({vehicle!r:.40}) is not a ridecast Vehicle; "
            "load one with ridecast.load_vehicle(preset name or path)"
        )
    return vehicle


def quarter_car(
    vehicle: Vehicle, corner: str = "front_left", sprung_mass: float | None = None
) -> LinearModel:
    """Quarter car of one corner, 2 DOF (``heave`` of the sprung mass, ``<corner>_wheel``).

    The sprung mass defaults to the corner's equivalent mass (Wu 2020, Eqs. 25-28); one given
    must pass the check of a vehicle file's masses (:func:`ridecast.vehicle.check_mass`: a
    finite number from 1e-3 to 1e6 kg).
    """
    check_vehicle(vehicle)
    check_corner(corner)
    if sprung_mass is None:
        sprung_mass = corner_masses(vehicle)[corner]
    sprung_mass = check_mass("sprung_mass", sprung_mass)  # the rule of vehicle files' masses
    spec = vehicle.corners[corner]
    wheel, road = f"{corner}_wheel", f"{corner}_road"
    asm = Assembler(["heave", wheel], [road])
    asm.add_mass({"heave": 1.0}, sprung_mass)
    asm.add_mass({wheel: 1.0}, spec.unsprung_mass)
    travel = {"heave": 1.0, wheel: -1.0}
    asm.add_element(f"{corner}_suspension", spec.spring_stiffness, spec.damping, travel)
    asm.add_element(
        f"{corner}_tire", spec.tire_stiffness, spec.tire_damping, {wheel: 1.0}, {road: 1.0}
    )
    asm.add_actuator(f"{corner}_actuator", travel)
    outputs = {"heave_acc": Output(acceleration={"heave": 1.0})}
    _corner_outputs(outputs, corner, {"heave": 1.0}, wheel, road, spec)
    weights = np.zeros((1, 4))
    weights[0, CORNERS.index(corner)] = 1.0
    return _finish(
        "quarter",
        vehicle,
        asm,
        [corner],
        weights,
        outputs,
        {"heave": sprung_mass, wheel: spec.unsprung_mass},
        {corner: f"{corner}_tire"},
        sprung_mass,
    )


def half_car(vehicle: Vehicle) -> LinearModel:
    """Pitch-plane half car, 4 DOF: ``heave``, ``pitch``, ``front_wheel``, ``rear_wheel``.

    Each axle lumps its two corners (masses, stiffnesses and dampings add); its road input is
    the mean of the left and right wheel inputs. The body carries the full mass and pitch
    inertia; the seat, if any, is left out.
    """
    b = check_vehicle(vehicle).body
    asm = Assembler(["heave", "pitch", "front_wheel", "rear_wheel"], ["front_road", "rear_road"])
    asm.add_mass({"heave": 1.0}, b.mass)
    asm.add_mass({"pitch": 1.0}, b.pitch_inertia)
    outputs = {
        "heave_acc": Output(acceleration={"heave": 1.0}),
        "pitch_acc": Output(acceleration={"pitch": 1.0}),
    }
    gravity = {"heave": b.mass}
    tires = {}
    weights = np.zeros((2, 4))
    for row, (axle, x) in enumerate((("front", b.cg_to_front_axle), ("rear", -b.cg_to_rear_axle))):
        left, right = vehicle.corners[f"{axle}_left"], vehicle.corners[f"{axle}_right"]
        lumped = Corner(
            unsprung_mass=left.unsprung_mass + right.unsprung_mass,
            spring_stiffness=left.spring_stiffness + right.spring_stiffness,
            damping=left.damping + right.damping,
            tire_stiffness=left.tire_stiffness + right.tire_stiffness,
            tire_damping=left.tire_damping + right.tire_damping,
        )
        wheel, road = f"{axle}_wheel", f"{axle}_road"
        point = body_point_vertical(x, 0.0)
        del point["roll"]
        asm.add_mass({wheel: 1.0}, lumped.unsprung_mass)
        travel = {**point, wheel: -1.0}
        asm.add_element(f"{axle}_suspension", lumped.spring_stiffness, lumped.damping, travel)
        asm.add_element(
            f"{axle}_tire", lumped.tire_stiffness, lumped.tire_damping, {wheel: 1.0}, {road: 1.0}
        )
        asm.add_actuator(f"{axle}_actuator", travel)
        _corner_outputs(outputs, axle, point, wheel, road, lumped)
        gravity[wheel] = lumped.unsprung_mass
        tires[axle] = f"{axle}_tire"
        weights[row, CORNERS.index(f"{axle}_left")] = 0.5
        weights[row, CORNERS.index(f"{axle}_right")] = 0.5
    return _finish(
        "half", vehicle, asm, ["front", "rear"], weights, outputs, gravity, tires, b.mass
    )


def _add_body(asm: Assembler, body: Any) -> dict[str, Output]:
    """The body's heave, roll and pitch masses; returns their acceleration outputs."""
    asm.add_mass({"heave": 1.0}, body.mass)
    asm.add_mass({"roll": 1.0}, body.roll_inertia)
    asm.add_mass({"pitch": 1.0}, body.pitch_inertia)
    return {
        "heave_acc": Output(acceleration={"heave": 1.0}),
        "roll_acc": Output(acceleration={"roll": 1.0}),
        "pitch_acc": Output(acceleration={"pitch": 1.0}),
    }


def _add_seat(asm: Assembler, seat: Any, outputs: dict[str, Output]) -> None:
    """The driver on the cushion at (x, y) of the body, and ``seat_acc`` (Wu 2020, Eqs. 1,
    3, 4 and 10, Eq. 10's sign corrected: erratum 3)."""
    asm.add_mass({"seat": 1.0}, seat.mass)
    asm.add_element(
        "seat",
        seat.stiffness,
        seat.damping,
        {"seat": 1.0, **_negate(body_point_vertical(seat.x, seat.y))},
    )
    outputs["seat_acc"] = Output(acceleration={"seat": 1.0})


def body_model(vehicle: Vehicle) -> LinearModel:
    """The rigid body (heave, roll, pitch) and the seat if the vehicle has one, without
    corners, driven by a vertical force at each corner's body point (actuators
    ``<corner>_force`` [N], positive up): Wu 2020 Eqs. 1-5 with the lateral forces zero. Free
    in heave, roll and pitch (no static state); used by the ``forces`` forecast."""
    dofs = ["heave", "roll", "pitch"] + (["seat"] if vehicle.seat is not None else [])
    asm = Assembler(dofs, [])
    outputs = _add_body(asm, vehicle.body)
    if vehicle.seat is not None:
        _add_seat(asm, vehicle.seat, outputs)
    for corner in CORNERS:
        asm.add_actuator(f"{corner}_force", body_point_vertical(*vehicle.corner_position(corner)))
    m = asm.matrices()
    return LinearModel(
        name="body",
        vehicle=vehicle,
        dofs=dofs,
        mass_matrix=m["mass"],
        damping_matrix=m["damping"],
        stiffness_matrix=m["stiffness"],
        road_inputs=[],
        input_stiffness_matrix=m["input_stiffness"],
        input_damping_matrix=m["input_damping"],
        actuators=asm.actuators,
        actuator_matrix=m["actuator"],
        corners=[],
        wheel_input_weights=np.zeros((0, 4)),
        outputs=outputs,
        static_tire_loads={},
        sprung_mass=vehicle.body.mass,
    )


def full_car(vehicle: Vehicle, seat: bool = False, lateral: bool = False) -> LinearModel:
    """Full car: heave, roll, pitch and four wheels (7 DOF), + seat (8), + lateral (14).

    With ``lateral`` (the paper's 14-DOF model, Wu 2020 Eqs. 1-14 with erratum 4 corrected) the
    body also has ``lateral`` and ``yaw``, each wheel a lateral DOF (its contact patch); a
    lateral tyre spring joins each wheel to its lateral road input. The suspension's kinematics
    are those of the roll-centre model: suspension travel swings the contact patch about an
    instant centre on the line from the patch to the corner's ``roll_center_height`` h_rc on the
    car's centreline (a swing arm: the patch moves perpendicular to that line, outwards by h_rc
    / (T/2) per metre of bump, T the track width), and a lateral linkage
    (``suspension_lateral_stiffness``, ``suspension_lateral_damping``) resists the patch's
    offset from that path. Its force thus acts along the line: its lateral part reaches the body
    through the roll centre (body roll moves the link's end by h_cg - h_rc per radian), its
    vertical ("jacking") part carries the moment h_rc F_y of the lateral forces to the tyres as
    geometric load transfer, so that a lateral force F at the CG loads the tyres with its whole
    moment F h_cg (Gillespie, Fundamentals of Vehicle Dynamics, Ch. 7; tested). The same
    kinematics make the track change in bump work against the link and the tyre's lateral spring
    in series, s^2 k_link k_tire / (k_link + k_tire) of vertical rate per corner, s = h_rc /
    (T/2) (wu2020: +1.0 kN/m front, +1.5 kN/m rear, 4 % and 12 % of the springs), which stiffens
    the vertical modes (heave 1.28 Hz, pitch 1.13 Hz; 1.26 and 1.07 Hz without the jacking). A
    rolling tyre resists the track change by slip (a damping of about C_alpha / v) rather than
    by a spring, so the model's static lateral spring, which ``tire_lateral_damping`` is in
    parallel with, not in series, overstates the stiffening: a limit of this tyre model.

    The body's weight, carried through the roll centres, overturns it as it rolls: a roll
    stiffness of -m g (h_cg - h_ra), h_ra the roll-centre heights weighted by each corner's
    static share of the body's weight (lever rule; (l_r h_front + l_f h_rear) / L for equal
    heights left and right; the seat's weight is left out, its height being no parameter);
    wu2020: -5.1 kN m/rad, 10 % of the springs' roll stiffness. Left out: the weight's moment
    from the body's sideways shift over the road through the lateral compliance of the links
    and of the tyres, and from the tyres' roll about the ground rather than the roll axis
    (wu2020 under a 1 kN lateral force the CG moves 9.0 mm over the road, 5.1 mm of it by the
    roll about the roll axis that the model counts, 59 N m; left out 1.3 mm through the links,
    2.6 mm through the tyres and 0.1 mm by the tyres' roll: 15 + 30 + 1.5 = 46 N m, 8 % of
    the 609 N m on the tyres). The wheels' lateral inertia acts at the contact patch, so it
    moves no load (a wheel centre at height r would add m_u a_y r / T per axle). The driver
    moves vertically only: as in the paper's Eq. 2, the seat's mass is not in the lateral
    mass or the yaw inertia (80 kg on wu2020's 1182 kg body: 6 % of the lateral mass).
    """
    b = check_vehicle(vehicle).body
    if seat and vehicle.seat is None:
        raise InputError(
            f"vehicle {vehicle.name!r} has no [seat]: the model needs one (models without "
            "a seat: quarter, half, full7, and full14, which has one only if the vehicle has)"
        )
    body_dofs = ["heave", "roll", "pitch"]
    if lateral:
        body_dofs = ["heave", "lateral", "roll", "pitch", "yaw"]
    dofs = [*body_dofs, *(f"{c}_wheel" for c in CORNERS)]
    inputs = [f"{c}_road" for c in CORNERS]
    if lateral:
        dofs += [f"{c}_wheel_lateral" for c in CORNERS]
        inputs += [f"{c}_road_lateral" for c in CORNERS]
    if seat:
        dofs.append("seat")
    asm = Assembler(dofs, inputs)
    outputs = _add_body(asm, b)
    if lateral:
        asm.add_mass({"lateral": 1.0}, b.mass)
        asm.add_mass({"yaw": 1.0}, b.yaw_inertia)
        outputs["lateral_acc"] = Output(acceleration={"lateral": 1.0})
        outputs["yaw_acc"] = Output(acceleration={"yaw": 1.0})
    gravity = {"heave": b.mass}
    tires = {}
    for corner in CORNERS:
        spec = vehicle.corners[corner]
        x, y = vehicle.corner_position(corner)
        wheel, road = f"{corner}_wheel", f"{corner}_road"
        point = body_point_vertical(x, y)
        asm.add_mass({wheel: 1.0}, spec.unsprung_mass)
        travel = {**point, wheel: -1.0}
        asm.add_element(f"{corner}_suspension", spec.spring_stiffness, spec.damping, travel)
        asm.add_element(
            f"{corner}_tire", spec.tire_stiffness, spec.tire_damping, {wheel: 1.0}, {road: 1.0}
        )
        asm.add_actuator(f"{corner}_actuator", travel)
        _corner_outputs(outputs, corner, point, wheel, road, spec)
        gravity[wheel] = spec.unsprung_mass
        tires[corner] = f"{corner}_tire"
        if lateral:
            wheel_lateral, road_lateral = f"{corner}_wheel_lateral", f"{corner}_road_lateral"
            asm.add_mass({wheel_lateral: 1.0}, spec.unsprung_mass)
            # The wheel's lateral DOF is its contact patch, which suspension travel swings
            # about an instant centre on the line to the roll centre (h_rc / (T/2) outwards
            # per metre of bump); the link's deflection is measured from that path, so that
            # its force acts along the line and has its vertical (jacking) part too: the
            # lateral forces' moment h_rc F_y reaches the tyres as geometric load transfer.
            scrub = spec.roll_center_height / (np.sign(y) * vehicle.track_width / 2)
            link = combine(
                (1.0, body_point_lateral(x, -b.cg_height)),
                (-scrub, travel),
                (-1.0, {wheel_lateral: 1.0}),
            )
            asm.add_element(
                f"{corner}_suspension_lateral",
                spec.suspension_lateral_stiffness,
                spec.suspension_lateral_damping,
                link,
            )
            asm.add_element(
                f"{corner}_tire_lateral",
                spec.tire_lateral_stiffness,
                spec.tire_lateral_damping,
                {wheel_lateral: 1.0},
                {road_lateral: 1.0},
            )
            outputs[f"{corner}_tire_lateral_force"] = Output(
                displacement={wheel_lateral: -spec.tire_lateral_stiffness},
                velocity={wheel_lateral: -spec.tire_lateral_damping},
                road={road_lateral: spec.tire_lateral_stiffness},
                road_velocity={road_lateral: spec.tire_lateral_damping},
            )
    if lateral:
        # Each corner's roll centre carries its static share of the body weight (lever rule
        # lengthwise and across); rolled by phi, the CG sinks by (h_cg - h_rc) phi^2 / 2.
        axis = 0.0
        for corner in CORNERS:
            x, y = vehicle.corner_position(corner)
            lengthwise = (b.cg_to_rear_axle if x > 0 else b.cg_to_front_axle) / vehicle.wheelbase
            across = (b.cg_to_right_wheels if y > 0 else b.cg_to_left_wheels) / vehicle.track_width
            axis += lengthwise * across * vehicle.corners[corner].roll_center_height
        overturning = GRAVITY * b.mass * (b.cg_height - axis)
        asm.add_element("body_weight_roll", -overturning, 0.0, {"roll": 1.0})
    if seat:
        _add_seat(asm, vehicle.seat, outputs)
        gravity["seat"] = vehicle.seat.mass
    weights = np.zeros((len(inputs), 4))
    weights[:4, :4] = np.eye(4)
    if lateral:
        weights[4:, :4] = np.eye(4)
    name = "full14" if lateral else ("full8" if seat else "full7")
    return _finish(name, vehicle, asm, list(CORNERS), weights, outputs, gravity, tires, b.mass)


def full7(vehicle: Vehicle) -> LinearModel:
    """7-DOF full car: heave, roll, pitch, four wheels (no seat)."""
    return full_car(vehicle)


def full8(vehicle: Vehicle) -> LinearModel:
    """8-DOF full car: the 7-DOF car plus the driver seat."""
    return full_car(vehicle, seat=True)


def full14(vehicle: Vehicle) -> LinearModel:
    """The paper's 14-DOF car (Wu 2020, Eqs. 1-14; erratum 4 corrected): see :func:`full_car`.

    Has 14 DOF when the vehicle has a seat, 13 without.
    """
    return full_car(vehicle, seat=check_vehicle(vehicle).seat is not None, lateral=True)


_BUILDERS: dict[str, Callable[..., LinearModel]] = {
    "quarter": quarter_car,
    "half": half_car,
    "full7": full7,
    "full8": full8,
    "full14": full14,
}


def require_road_inputs(model: Any) -> None:
    """An :class:`~ridecast.errors.InputError` for a model without road inputs (the body
    alone, :func:`body_model`, driven by forces): nothing drives it from a road (it had
    stopped with numpy's singular-matrix or type errors)."""
    if not getattr(model, "road_inputs", True):
        raise InputError(
            f"model {model.name!r} has no road inputs (the body alone, driven by forces): "
            "build one on its tyres (quarter, half, full7, full8, full14)"
        )


def check_model(model: Any) -> LinearModel:
    """``model`` if it is a :class:`LinearModel`, else an
    :class:`~ridecast.errors.InputError` saying how to build one (a Vehicle passed for its
    model had raised an AttributeError)."""
    if not isinstance(model, LinearModel):
        names = ", ".join(MODEL_NAMES)
        raise InputError(
            f"model: a {type(model).__name__} is not a ridecast LinearModel; build one with "
            f"ridecast.models.build(vehicle, name), name one of {names}"
        )
    return model


def build(vehicle: Vehicle, name: str, **options: Any) -> LinearModel:
    """Build model ``name`` (one of :data:`MODEL_NAMES`) of ``vehicle``.

    ``options`` go to the builder: ``corner`` and ``sprung_mass`` for the quarter car.
    """
    if name not in _BUILDERS:
        raise InputError(f"model {name!r}: must be one of {', '.join(MODEL_NAMES)}")
    if options and name != "quarter":
        raise InputError(f"model {name!r} takes no options (given: {', '.join(options)})")
    return _BUILDERS[name](vehicle, **options)
