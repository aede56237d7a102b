"""Decoupling a full-car body into four quarter cars (Wu, Zuo & Wang 2020, Section 2).

What is here, by the paper's equations (corrected where the README's errata of the paper say so):

- equivalent corner masses by the lever rule (Eqs. 25-28): :func:`equivalent_corner_masses`;
- decoupled pitch, roll and yaw inertias (Eqs. 21-24) and the textbook dynamic indices
  I/(m a b): :func:`decoupled_inertias`, :func:`dynamic_indices`;
- rigid-body kinematics of the corners and the seat point (Eqs. 6-14):
  :func:`corner_vertical_motion`, :func:`seat_vertical_motion`, :func:`corner_lateral_motion`,
  and their least-squares inverse :func:`body_motion_from_corners`;
- the corner and seat forces from the body accelerations (Eqs. 1-5) as one linear system,
  with its static indeterminacy detected: :func:`force_system`, :func:`corner_forces`; and
  the forward direction, body accelerations from corner forces: :func:`body_accelerations`;
- the decoupled quarter-car accelerations (Eqs. 29-44): :func:`decoupled_accelerations`;
- how well a vehicle decouples, with the numbers: :func:`corner_accelerance`,
  :func:`coupling_measures`, :func:`decoupling_report`.

Conventions
-----------
ridecast is ISO 8855 (x forward, y left, z up; roll about x, **left side up positive**;
pitch about y, nose down positive; yaw about z, nose left positive). Every array over the
corners is in :data:`ridecast.vehicle.CORNERS` order (front_left, front_right, rear_left,
rear_right). All functions here take and return ridecast conventions.

The paper's conventions, and the one place where they are converted (:func:`roll_to_paper`,
:func:`roll_from_paper`, :func:`to_paper_order`, :func:`from_paper_order`):

- corners 1..4 = front_right, front_left, rear_right, rear_left
  (:data:`ridecast.vehicle.PAPER_CORNER_INDEX`; l_1 is the right, l_2 the left half-track);
- heave z_c, pitch theta_c: as ISO (Eq. 6: z_c1 = z_c - l_f theta_c, the front goes down for
  positive pitch; Eq. 3: upward front forces give negative pitch acceleration);
- roll phi_c: **right side up positive**, the opposite of ISO (Eq. 6: z_c1 = z_c + l_1 phi_c
  with corner 1 on the right; Eq. 4: + l_1 F_1z). So phi_paper = -roll;
- lateral y_c and yaw varphi_c: taken as ISO (y left, yaw nose left positive). The paper's
  text does not fix the lateral direction; Eqs. 2, 5 and 11-14 hold equally with y to the
  right and yaw clockwise, which would flip the sign of every lateral quantity (y, yaw,
  F_iy, gamma_i) and no magnitude;
- corner force F_i at angle gamma_i from the vertical in the y-z plane, towards +y:
  F_iz = F_i cos(gamma_i), F_iy = F_i sin(gamma_i) (the signs of Eqs. 37-44 agree with this
  for all four corners);
- F_p: the seat (driver) force, positive compressing the cushion, so it acts downward on the
  body at the seat point (x = l_4 forward, y = l_3 left of the CG; Eqs. 1, 3, 4).

Errata handled here (numbered as in the README's errata of the paper)
-----------------------------------------
1. The text's corner masses (250 kg front, 341 kg rear) contradict Eqs. 25-28 (341 front,
   250 rear); the equations are followed, the text reported (:data:`PAPER_TEXT_CORNER_MASSES`).
3. Eq. 10 is the negative of the seat point's displacement: corrected, ``paper=True`` keeps it.
4. Eqs. 11-14 move a corner laterally by its lateral offset under roll; a roll moves a point
   laterally by its height: corrected (``heights``), ``paper=True`` keeps it. Eq. 4 lacks the
   roll moment of the lateral forces: added unless ``paper=True``.
5. I_z^h can be negative (615 - 1950.3 = -1335.3 kg m^2 for the paper's car): a warning.
6. I_x^h = I_x - m l_1 l_2 / 2 is the paper's choice F^hh = F - m z''/2; the textbook value
   (F^h, as in pitch and yaw) is I_x - m l_1 l_2. Both are given.
7. The Appendix lambdas are replaced by a numerical solve of Eqs. 1-5.
8. With gamma_i = 0 the vertical problem is statically indeterminate (the warp force is free,
   and so is F_p): detected by the rank, and solved only under an explicit assumption.

Found while implementing (not in the README list): Eqs. 41 and 43 write the yaw symbol
varphi where the roll phi is meant (l_1 term), Eq. 44 the roll phi where yaw is meant (l_r
term); every one of Eqs. 37-44 is a_i - a_ci = +/-(F_i/m_ci - a_ci)/2, i.e. the decoupled
quarter car's acceleration is the mean of the rigid-body corner's and of F_i/m_ci. The
paper's inertias violate I_x + I_z >= I_y, which every rigid body satisfies (I_x + I_z - I_y
= 2 sum m y^2). Eqs. 15-24 themselves all hold exactly (``tests/test_decouple_algebra.py``),
although the recipe the text gives for Eq. 21 adds Eqs. 15 (N m) and 18 (N m^2) of different
dimensions.
Eqs. 23 and 24 hold with the printed Eqs. 11-14, not with a real roll of points below the
CG (heights h_i): Eq. 23 is then off by sum(m_ci h_i) roll'' (-521.9 kg m x roll'' for
wu2020's roll centres), Eq. 24 by sum(m_ci x_i h_i) roll'' (-15.0 kg m^2 x roll'': its front
and rear terms nearly cancel, 337.6 against 322.5 kg m^2).

Typical use::

    from ridecast import decouple, load_vehicle
    vehicle = load_vehicle("wu2020")
    report = decouple.decoupling_report(vehicle)          # numbers + verdict + warnings
    body = decouple.rigid_body(vehicle)
    forces = decouple.corner_forces(body, heave=a_z, roll=a_roll, pitch=a_pitch,
                                    warp_force=0.0, seat_force=f_p)   # gamma_i = 0
    quarter = decouple.decoupled_accelerations(body, a_z, a_roll, a_pitch, forces=forces)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ridecast.checks import real_array
from ridecast.errors import InputError
from ridecast.vehicle import CORNERS, PAPER_CORNER_INDEX, Vehicle, impossible_inertias

#: Body degrees of freedom, the row order of :func:`force_system` (as ``models.full14``).
BODY_DOFS: tuple[str, ...] = ("heave", "lateral", "roll", "pitch", "yaw")

#: phi_paper = PAPER_ROLL_SIGN * roll (ISO). The paper's roll is right side up positive.
PAPER_ROLL_SIGN = -1.0

#: The corner masses the paper's text states for its car (Section 3), which contradict its
#: own Eqs. 25-28 (README erratum 1). [kg]
PAPER_TEXT_CORNER_MASSES: dict[str, float] = {
    "front_left": 250.0,
    "front_right": 250.0,
    "rear_left": 341.0,
    "rear_right": 341.0,
}

#: The paper's car body (Section 3), used to decide whether the text's corner masses apply.
PAPER_BODY = {
    "mass": 1182.0,
    "roll_inertia": 1020.0,
    "pitch_inertia": 2130.0,
    "yaw_inertia": 615.0,
    "cg_to_front_axle": 1.1,
    "cg_to_rear_axle": 1.5,
    "cg_to_left_wheels": 0.8,
    "cg_to_right_wheels": 0.8,
}

#: Warp pattern of vertical corner forces, CORNERS order: self-equilibrated (no net force,
#: pitch or roll moment) for any l_f, l_r, l_1, l_2. Warp force W = WARP_PATTERN . F_z / 4.
WARP_PATTERN = np.array([1.0, -1.0, -1.0, 1.0])

#: Relative singular-value threshold below which :func:`force_system` is rank-deficient.
RANK_TOLERANCE = 1e-9

# paper index order as positions into CORNERS: paper corner i (1..4) is CORNERS[_PAPER[i-1]]
_PAPER_ORDER = [CORNERS.index(c) for c in sorted(PAPER_CORNER_INDEX, key=PAPER_CORNER_INDEX.get)]


# --------------------------------------------------------------------------------------------
# Conventions: the one place where the paper's signs and corner numbers are converted


def roll_to_paper(roll: Any) -> Any:
    """The paper's roll phi_c (right side up positive) from ISO 8855 roll. [rad, or rates]"""
    return np.multiply(PAPER_ROLL_SIGN, roll)


def roll_from_paper(roll_paper: Any) -> Any:
    """ISO 8855 roll (left side up positive) from the paper's phi_c. [rad, or rates]"""
    return roll_to_paper(roll_paper)


def to_paper_order(values: Any, axis: int = 0) -> np.ndarray:
    """Reorder an array over corners from CORNERS order to the paper's 1, 2, 3, 4."""
    return np.take(np.asarray(values), _PAPER_ORDER, axis=axis)


def from_paper_order(values: Any, axis: int = 0) -> np.ndarray:
    """Reorder an array over corners from the paper's 1, 2, 3, 4 to CORNERS order."""
    inverse = np.argsort(_PAPER_ORDER)
    return np.take(np.asarray(values), inverse, axis=axis)


# --------------------------------------------------------------------------------------------
# Parameters

#: Unit of each body parameter the functions here take, for their error messages.
_UNITS = {
    "mass": "kg",
    "roll_inertia": "kg m^2",
    "pitch_inertia": "kg m^2",
    "yaw_inertia": "kg m^2",
    "cg_to_front_axle": "m",
    "cg_to_rear_axle": "m",
    "cg_to_left_wheels": "m",
    "cg_to_right_wheels": "m",
}


def _check_positive(**values: Any) -> None:
    """InputError naming the first of ``values`` named in :data:`_UNITS` (others, e.g. a
    function's ``convention``, are passed over: ``_check_positive(**locals())`` checks a
    function's body parameters) that is not a finite number > 0. The lengths are distances
    from the CG (the paper's l_f, l_r, l_2, l_1), not ISO coordinates: the rear axle's x and
    the right wheels' y are negative, and given as lengths they had made Eqs. 21-28 silent
    nonsense (masses of -inf..+inf)."""
    for name, value in values.items():
        if name not in _UNITS:
            continue
        array = real_array(value, name, f"numbers [{_UNITS[name]}]")
        if not np.all(np.isfinite(array) & (array > 0)):
            distance = (
                " (a distance from the CG, not a signed coordinate)" if _UNITS[name] == "m" else ""
            )
            raise InputError(
                f"{name} = {value!r}: must be a finite number > 0 [{_UNITS[name]}]{distance}"
            )


@dataclass(frozen=True)
class RigidBody:
    """The sprung body as the paper's Section 2 sees it: mass, inertias, geometry.

    Attributes
    ----------
    mass : m_c. [kg]
    roll_inertia, pitch_inertia, yaw_inertia : I_x, I_y, I_z about the CG. [kg m^2]
    cg_to_front_axle, cg_to_rear_axle : l_f, l_r. [m]
    cg_to_left_wheels, cg_to_right_wheels : l_2, l_1. [m]
    seat_x, seat_y : seat point forward / left of the CG (l_4, l_3); None without a seat. [m]
    force_heights : height above the CG at which each corner's lateral force acts, CORNERS
        order (negative below the CG; ridecast uses roll_center_height - cg_height). [m]
    """

    mass: float
    roll_inertia: float
    pitch_inertia: float
    yaw_inertia: float
    cg_to_front_axle: float
    cg_to_rear_axle: float
    cg_to_left_wheels: float
    cg_to_right_wheels: float
    seat_x: float | None = None
    seat_y: float | None = None
    force_heights: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        _check_positive(**{name: getattr(self, name) for name in _UNITS})

    @property
    def has_seat(self) -> bool:
        return self.seat_x is not None

    @property
    def corner_x(self) -> np.ndarray:
        """x of each corner, CORNERS order. [m]"""
        return corner_positions(*self._lengths)[0]

    @property
    def corner_y(self) -> np.ndarray:
        """y of each corner, CORNERS order. [m]"""
        return corner_positions(*self._lengths)[1]

    @property
    def _lengths(self) -> tuple[float, float, float, float]:
        return (
            self.cg_to_front_axle,
            self.cg_to_rear_axle,
            self.cg_to_left_wheels,
            self.cg_to_right_wheels,
        )


def rigid_body(vehicle: Vehicle, seat: bool = True) -> RigidBody:
    """The :class:`RigidBody` of a vehicle (seat point if it has one and ``seat``).

    Lateral corner forces act at each corner's roll-centre height, the rigid-body part of
    ``models.full_car(..., lateral=True)``: that model's links also have a vertical
    (jacking) part, which the vertical corner forces here carry instead.
    """
    b = vehicle.body
    has_seat = seat and vehicle.seat is not None
    return RigidBody(
        mass=b.mass,
        roll_inertia=b.roll_inertia,
        pitch_inertia=b.pitch_inertia,
        yaw_inertia=b.yaw_inertia,
        cg_to_front_axle=b.cg_to_front_axle,
        cg_to_rear_axle=b.cg_to_rear_axle,
        cg_to_left_wheels=b.cg_to_left_wheels,
        cg_to_right_wheels=b.cg_to_right_wheels,
        seat_x=vehicle.seat.x if has_seat else None,
        seat_y=vehicle.seat.y if has_seat else None,
        force_heights=tuple(vehicle.corners[c].roll_center_height - b.cg_height for c in CORNERS),
    )


def corner_positions(
    cg_to_front_axle: float,
    cg_to_rear_axle: float,
    cg_to_left_wheels: float,
    cg_to_right_wheels: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) of the four corners relative to the CG, CORNERS order, ISO 8855. [m]

    From the distances [m] (> 0) of the CG to the front and rear axles and to the left and
    right wheels (l_f, l_r, l_2, l_1).
    """
    _check_positive(**locals())
    x = np.array([cg_to_front_axle, cg_to_front_axle, -cg_to_rear_axle, -cg_to_rear_axle])
    y = np.array([cg_to_left_wheels, -cg_to_right_wheels, cg_to_left_wheels, -cg_to_right_wheels])
    return x, y


# --------------------------------------------------------------------------------------------
# Corner masses and inertias


def equivalent_corner_masses(
    mass: float,
    cg_to_front_axle: float,
    cg_to_rear_axle: float,
    cg_to_left_wheels: float,
    cg_to_right_wheels: float,
) -> np.ndarray:
    """Equivalent sprung mass of each corner, CORNERS order (Wu 2020, Eqs. 25-28). [kg]

    The lever rule in both directions: m_ci = m_c (l_r or l_f)/(l_f + l_r) (l_1 or l_2)/(l_1 +
    l_2); a front corner takes the rear lever l_r, a left corner the right lever l_1. The four
    sum to m_c and put the CG where it is. For the paper's car: 341 kg front, 250 kg rear
    (its text says the reverse, README erratum 1).

    Examples
    --------
    >>> equivalent_corner_masses(1182.0, 1.1, 1.5, 0.8, 0.8).round(2).tolist()
    [340.96, 340.96, 250.04, 250.04]
    """
    _check_positive(**locals())
    wheelbase = cg_to_front_axle + cg_to_rear_axle
    track = cg_to_left_wheels + cg_to_right_wheels
    longitudinal = np.array([cg_to_rear_axle, cg_to_rear_axle, cg_to_front_axle, cg_to_front_axle])
    lateral = np.array(
        [cg_to_right_wheels, cg_to_left_wheels, cg_to_right_wheels, cg_to_left_wheels]
    )
    return mass * longitudinal / wheelbase * lateral / track


def decoupled_inertias(
    mass: float,
    roll_inertia: float,
    pitch_inertia: float,
    yaw_inertia: float,
    cg_to_front_axle: float,
    cg_to_rear_axle: float,
    cg_to_left_wheels: float,
    cg_to_right_wheels: float,
    convention: str = "paper",
) -> dict[str, float]:
    """Inertia left over after the corner masses are removed (Wu 2020, Eqs. 21-24). [kg m^2]

    I_y^h = I_y - m l_f l_r, I_z^h = I_z - m l_f l_r (Eqs. 21, 24, with F^h = F - m_ci a_ci),
    and for roll

    - ``convention="paper"``: I_x^h = I_x - m l_1 l_2 / 2, from the paper's choice
      F^hh = F - m_ci z''_ci / 2 in Eq. 22 (README erratum 6);
    - ``convention="textbook"``: I_x^h = I_x - m l_1 l_2, the same F^h as pitch and yaw.

    Zero means the corner masses alone carry that rotation (dynamic index 1). A negative
    value means the corner masses have more inertia than the body.
    """
    if convention not in ("paper", "textbook"):
        raise InputError(f"convention = {convention!r}: must be 'paper' or 'textbook'")
    _check_positive(**locals())
    longitudinal = mass * cg_to_front_axle * cg_to_rear_axle
    lateral = mass * cg_to_left_wheels * cg_to_right_wheels
    roll_share = 0.5 if convention == "paper" else 1.0
    return {
        "pitch": pitch_inertia - longitudinal,
        "roll": roll_inertia - roll_share * lateral,
        "yaw": yaw_inertia - longitudinal,
    }


def dynamic_indices(
    mass: float,
    roll_inertia: float,
    pitch_inertia: float,
    yaw_inertia: float,
    cg_to_front_axle: float,
    cg_to_rear_axle: float,
    cg_to_left_wheels: float,
    cg_to_right_wheels: float,
) -> dict[str, float]:
    """Dynamic indices I_y/(m l_f l_r), I_x/(m l_1 l_2), I_z/(m l_f l_r). [-]

    An index of 1 is a zero textbook decoupled inertia I - m a b (Wu 2020, Eqs. 21-24): the
    corner masses then carry the body's inertia and the corners decouple.

    Gillespie's dynamic index (Fundamentals of Vehicle Dynamics, 1992, Ch. 5), Yu Zhisheng's
    sprung mass distribution coefficient epsilon = rho^2/(a b) (Automobile Theory). At
    index 1 a half car (pitch) or a left/right half car (roll) splits exactly into two
    quarter cars with the lever-rule masses; for yaw the same holds for lateral forces.

    Examples
    --------
    >>> indices = dynamic_indices(1182, 1020, 2130, 615, 1.1, 1.5, 0.8, 0.8)
    >>> {k: round(v, 3) for k, v in indices.items()}
    {'pitch': 1.092, 'roll': 1.348, 'yaw': 0.315}
    """
    _check_positive(**locals())
    longitudinal = mass * cg_to_front_axle * cg_to_rear_axle
    lateral = mass * cg_to_left_wheels * cg_to_right_wheels
    return {
        "pitch": pitch_inertia / longitudinal,
        "roll": roll_inertia / lateral,
        "yaw": yaw_inertia / longitudinal,
    }


# --------------------------------------------------------------------------------------------
# Kinematics (Eqs. 6-14); linear, so they map displacements, velocities and accelerations


def corner_vertical_motion(
    heave: Any,
    roll: Any,
    pitch: Any,
    cg_to_front_axle: float,
    cg_to_rear_axle: float,
    cg_to_left_wheels: float,
    cg_to_right_wheels: float,
) -> np.ndarray:
    """Vertical motion of the body above each corner (Wu 2020, Eqs. 6-9). [m, m/s or m/s^2]

    z_i = z + y_i roll - x_i pitch (ISO roll and pitch); Eq. 6 in the paper's signs reads
    z_c1 = z_c - l_f theta_c + l_1 phi_c. Inputs broadcast; output has a leading corner axis
    (CORNERS order).
    """
    x, y = corner_positions(
        cg_to_front_axle, cg_to_rear_axle, cg_to_left_wheels, cg_to_right_wheels
    )
    heave, roll, pitch = np.broadcast_arrays(*(np.asarray(v, float) for v in (heave, roll, pitch)))
    shape = (4,) + (1,) * heave.ndim
    return heave + y.reshape(shape) * roll - x.reshape(shape) * pitch


def seat_vertical_motion(
    heave: Any,
    roll: Any,
    pitch: Any,
    seat_x: float,
    seat_y: float,
    paper: bool = False,
) -> np.ndarray:
    """Vertical motion of the body at the seat point (Wu 2020, Eq. 10, corrected). [m, ...]

    z_p = z + l_3 roll - l_4 pitch (ISO; l_4 = ``seat_x`` forward, l_3 = ``seat_y`` left).
    With ``paper=True``, Eq. 10 as printed: z_cp = -z_c + l_4 theta_c + l_3 phi_c, which is
    the negative of that point's displacement (README erratum 3).
    """
    heave, roll, pitch = (np.asarray(v, float) for v in (heave, roll, pitch))
    if paper:
        return -heave + seat_x * pitch + seat_y * roll_to_paper(roll)
    return heave + seat_y * roll - seat_x * pitch


def corner_lateral_motion(
    lateral: Any,
    roll: Any,
    yaw: Any,
    cg_to_front_axle: float,
    cg_to_rear_axle: float,
    cg_to_left_wheels: float,
    cg_to_right_wheels: float,
    heights: Any = None,
    paper: bool = False,
) -> np.ndarray:
    """Lateral motion of each corner's body point (Wu 2020, Eqs. 11-14, corrected). [m, ...]

    y_i = y + x_i yaw - h_i roll, with h_i (``heights``, CORNERS order or scalar) the point's
    height above the CG [m]: a roll moves a point sideways by its height (README
    erratum 4). With ``paper=True``, Eqs. 11-14 as printed: y_c1 = y_c + l_f varphi_c + l_1
    phi_c, i.e. y + x_i yaw + y_i roll in ISO signs (``heights`` ignored).
    """
    x, y = corner_positions(
        cg_to_front_axle, cg_to_rear_axle, cg_to_left_wheels, cg_to_right_wheels
    )
    lateral, roll, yaw = np.broadcast_arrays(*(np.asarray(v, float) for v in (lateral, roll, yaw)))
    shape = (4,) + (1,) * lateral.ndim
    if paper:
        arm = y
    else:
        if heights is None:
            raise InputError("heights: required unless paper=True (height above the CG, m)")
        arm = -np.broadcast_to(np.asarray(heights, float), (4,))
    return lateral + x.reshape(shape) * yaw + arm.reshape(shape) * roll


def body_motion_from_corners(
    corner_values: Any,
    cg_to_front_axle: float,
    cg_to_rear_axle: float,
    cg_to_left_wheels: float,
    cg_to_right_wheels: float,
) -> dict[str, np.ndarray]:
    """Heave, roll, pitch (ISO) from the vertical motion of the four corners: Eqs. 6-9 inverted.

    Four corner values (corner axis 0, CORNERS order; displacements, velocities or
    accelerations) over-determine three body DOFs; the least-squares fit is returned with
    ``warp`` = WARP_PATTERN . corner_values / 4, the part no rigid-body motion produces (zero
    for a rigid body; a measured body twist or inconsistent sensors otherwise). [m, rad, ...]
    """
    values = np.asarray(corner_values, float)
    x, y = corner_positions(
        cg_to_front_axle, cg_to_rear_axle, cg_to_left_wheels, cg_to_right_wheels
    )
    jacobian = np.stack([np.ones(4), y, -x], axis=1)  # (4, 3): heave, roll, pitch
    fit = np.tensordot(np.linalg.pinv(jacobian), values, axes=(1, 0))
    return {
        "heave": fit[0],
        "roll": fit[1],
        "pitch": fit[2],
        "warp": np.tensordot(WARP_PATTERN, values, axes=(0, 0)) / 4,
    }


# --------------------------------------------------------------------------------------------
# Corner forces from body accelerations (Eqs. 1-5)


def body_accelerations(
    body: RigidBody,
    vertical_forces: Any,
    lateral_forces: Any = 0.0,
    seat_force: Any = 0.0,
    paper: bool = False,
) -> dict[str, np.ndarray]:
    """Body accelerations from corner and seat forces: Eqs. 1-5 forward (always determinate).

    Parameters
    ----------
    vertical_forces, lateral_forces : F_iz, F_iy on the body, corner axis 0 (CORNERS). [N]
    seat_force : F_p, downward on the body at the seat point (ignored without a seat). [N]
    paper : Eq. 4 as printed (no roll moment of the lateral forces, erratum 4).

    Returns heave, lateral, roll, pitch, yaw accelerations at the CG, ISO 8855.
    [m/s^2, rad/s^2]
    """
    fz = np.asarray(vertical_forces, float)
    fy = np.broadcast_to(np.asarray(lateral_forces, float), fz.shape)
    fp = np.asarray(seat_force, float) if body.has_seat else np.zeros(())
    x, y = body.corner_x, body.corner_y
    heights = np.zeros(4) if paper else np.asarray(body.force_heights, float)
    seat_x = body.seat_x if body.has_seat else 0.0
    seat_y = body.seat_y if body.has_seat else 0.0

    def dot(weights: np.ndarray, values: np.ndarray) -> np.ndarray:
        return np.tensordot(weights, values, axes=(0, 0))

    return {
        "heave": (fz.sum(axis=0) - fp) / body.mass,
        "lateral": fy.sum(axis=0) / body.mass,
        "roll": (dot(y, fz) - dot(heights, fy) - seat_y * fp) / body.roll_inertia,
        "pitch": (-dot(x, fz) + seat_x * fp) / body.pitch_inertia,
        "yaw": dot(x, fy) / body.yaw_inertia,
    }


def force_system(body: RigidBody, angles: Any = 0.0, paper: bool = False) -> np.ndarray:
    """Matrix A with A @ [F_fl, F_fr, F_rl, F_rr, F_p] = generalised body forces (Eqs. 1-5).

    Rows are :data:`BODY_DOFS`: m z'' (Eq. 1), m y'' (Eq. 2), I_x roll'' (Eq. 4), I_y pitch''
    (Eq. 3), I_z yaw'' (Eq. 5), all ISO 8855. Columns are the resultant corner forces F_i
    [N] (CORNERS order) at angle gamma_i from the vertical towards +y (F_iz = F_i cos,
    F_iy = F_i sin), and the seat force F_p [N] (downward on the body at the seat point;
    the column is zero without a seat). ``angles`` [rad] has shape (4,) or (4, ...) for a
    batch; A then has shape (..., 5, 5).

    Unless ``paper``, the roll row includes the roll moment of the lateral forces acting at
    ``body.force_heights`` (-h_i F_iy, README erratum 4); Eq. 4 as printed lacks it.
    """
    angles = np.broadcast_to(np.asarray(angles, float), (4, *np.shape(angles)[1:]))
    angles = np.moveaxis(angles, 0, -1)  # (..., 4)
    cos, sin = np.cos(angles), np.sin(angles)
    x, y = body.corner_x, body.corner_y
    heights = np.zeros(4) if paper else np.asarray(body.force_heights, float)
    batch = angles.shape[:-1]
    a = np.zeros((*batch, 5, 5))
    a[..., 0, :4] = cos
    a[..., 1, :4] = sin
    a[..., 2, :4] = y * cos - heights * sin
    a[..., 3, :4] = -x * cos
    a[..., 4, :4] = x * sin
    if body.has_seat:
        a[..., 0, 4] = -1.0
        a[..., 2, 4] = -body.seat_y
        a[..., 3, 4] = body.seat_x
    return a


@dataclass(frozen=True)
class CornerForces:
    """Corner and seat forces solved from body accelerations (:func:`corner_forces`).

    Attributes
    ----------
    force : resultant corner forces F_i, CORNERS on axis 0, shape (4, ...). [N]
    vertical, lateral : F_i cos(gamma_i), F_i sin(gamma_i), same shape. [N]
    seat_force : F_p, shape (...), zero without a seat. [N]
    warp : warp force WARP_PATTERN . vertical / 4, shape (...). [N]
    rank : smallest rank of the system over the batch (unknowns: 4 + 1 if F_p is unknown).
    unknowns : number of unknown forces.
    determinate : rank == unknowns: Eqs. 1-5 alone fix the forces.
    assumption : what closed an indeterminate system ("warp_force", "minimum_norm") or None.
    residual : largest |A F - b| over rows and batch, relative to max |b|. [-]
    """

    force: np.ndarray
    vertical: np.ndarray
    lateral: np.ndarray
    seat_force: np.ndarray
    warp: np.ndarray
    rank: int
    unknowns: int
    determinate: bool
    assumption: str | None
    residual: float


class IndeterminateError(InputError):
    """Eqs. 1-5 do not fix the corner forces and no extra assumption was given."""


def corner_forces(
    body: RigidBody,
    heave: Any,
    roll: Any,
    pitch: Any,
    lateral: Any = 0.0,
    yaw: Any = 0.0,
    angles: Any = 0.0,
    seat_force: Any = None,
    warp_force: Any = None,
    minimum_norm: bool = False,
    paper: bool = False,
) -> CornerForces:
    """Corner forces F_1..F_4 and seat force F_p from body accelerations (Wu 2020, Eqs. 1-5).

    Solves the linear system of :func:`force_system` instead of the Appendix's closed-form
    lambdas (README erratum 7).

    Parameters
    ----------
    body : the rigid body.
    heave, roll, pitch, lateral, yaw : body accelerations at the CG, ISO 8855; broadcast
        together to the batch shape (...). [m/s^2, rad/s^2]
    angles : gamma_i, CORNERS order, shape (4,) or (4, ...). [rad]
    seat_force : F_p if known (e.g. seat mass times seat acceleration), shape (...). [N]
        Without a seat F_p = 0 and this must be None.
    warp_force : extra equation WARP_PATTERN . F_z / 4 = warp_force for an indeterminate
        system (0 is the "zero warp" assumption). [N]
    minimum_norm : close an indeterminate system by the minimum-norm solution instead.
    paper : Eq. 4 as printed (no roll moment of lateral forces).

    With gamma_i != 0 the 5 x 5 system is generally regular and fixes all five forces. With
    gamma_i = 0 (vertical forces only) only Eqs. 1, 3, 4 remain for four corner forces and
    F_p: rank 3, statically indeterminate (README erratum 8): the warp is free, and so is
    F_p unless given. Then an :class:`IndeterminateError` is raised unless ``warp_force``
    (and ``seat_force`` when there is a seat) or ``minimum_norm`` close it. Accelerations
    that no force set can produce (e.g. lateral with gamma_i = 0) raise an InputError.
    """
    accelerations = np.broadcast_arrays(
        *(np.asarray(v, float) for v in (heave, lateral, roll, pitch, yaw))
    )
    inertia = np.array(
        [body.mass, body.mass, body.roll_inertia, body.pitch_inertia, body.yaw_inertia]
    )
    rhs = np.stack(accelerations, axis=-1) * inertia  # (..., 5)
    # A keeps only the angles' batch shape: constant angles give one 5 x 5 matrix for a
    # whole time series.
    a = force_system(body, angles, paper=paper)
    batch = np.broadcast_shapes(rhs.shape[:-1], a.shape[:-2])
    rhs = np.broadcast_to(rhs, (*batch, 5)).copy()

    if seat_force is not None and not body.has_seat:
        raise InputError("seat_force: given, but the body has no seat (F_p = 0)")
    seat_unknown = body.has_seat and seat_force is None
    if body.has_seat and not seat_unknown:
        rhs = rhs - a[..., :, 4] * np.broadcast_to(np.asarray(seat_force, float), batch)[..., None]
    columns = 5 if seat_unknown else 4
    system = a[..., :, :columns]
    unknowns = columns
    rank = _min_rank(system)
    determinate = rank == unknowns

    assumption = None
    if not determinate:
        if warp_force is not None:
            row = np.zeros((*system.shape[:-2], 1, columns))
            row[..., 0, :4] = WARP_PATTERN * np.cos(_angles_last(angles)) / 4
            system = np.concatenate([system, row], axis=-2)
            warp_value = np.broadcast_to(np.asarray(warp_force, float), batch)[..., None]
            rhs = np.concatenate([rhs, warp_value], axis=-1)
            assumption = "warp_force"
            closed_rank = _min_rank(system)
            if closed_rank < unknowns and not minimum_norm:
                raise IndeterminateError(
                    [
                        f"corner forces: still indeterminate with warp_force given (rank "
                        f"{closed_rank} of {unknowns} unknowns): the seat force F_p is free "
                        "as well;",
                        "give seat_force (seat mass x seat acceleration) or minimum_norm=True",
                    ]
                )
        elif minimum_norm:
            assumption = "minimum_norm"
        else:
            raise IndeterminateError(
                [
                    f"corner forces: statically indeterminate, rank {rank} of {unknowns} "
                    "unknowns (Wu 2020 Eqs. 1-5 with these angles; README erratum 8):",
                    "with vertical forces only a rigid body on four supports leaves the warp "
                    "force (pattern +1 -1 -1 +1 over front_left, front_right, rear_left, "
                    "rear_right) free" + (", and the seat force F_p" if seat_unknown else ""),
                    "state an assumption: warp_force=0.0 (zero warp)"
                    + (" with seat_force=..." if seat_unknown else "")
                    + ", or minimum_norm=True, or use measured corner forces",
                ]
            )
    elif warp_force is not None:
        raise InputError(
            f"warp_force = {warp_force!r}: not allowed, the system is determinate (rank "
            f"{rank}); the angles already fix the warp"
        )

    if determinate and system.shape[-2] == system.shape[-1]:
        # Regular square system (gamma_i != 0): LU, one factorisation if the angles are fixed.
        if system.ndim == 2:
            solution = np.linalg.solve(system, rhs.reshape(-1, 5).T).T.reshape(rhs.shape)
        else:
            solution = np.linalg.solve(system, rhs[..., None])[..., 0]
    else:
        inverse = np.linalg.pinv(system, rcond=RANK_TOLERANCE)
        if inverse.ndim == 2:  # one system for the series: one product
            solution = rhs @ inverse.T
        else:
            solution = (inverse @ rhs[..., None])[..., 0]
    full_rhs = rhs[..., :5]
    if system.ndim == 2:  # one matrix for the series: one product, not one per sample
        residual_vector = solution @ system[:5].T - full_rhs
    else:
        residual_vector = (system[..., :5, :] @ solution[..., None])[..., 0] - full_rhs
    scale = max(float(np.max(np.abs(full_rhs), initial=0.0)), 1e-300)
    residual = float(np.max(np.abs(residual_vector), initial=0.0)) / scale
    if residual > 1e-8:
        raise InputError(
            f"body accelerations: no corner forces at these angles produce them (relative "
            f"residual {residual:.3g} of Eqs. 1-5); e.g. lateral or yaw acceleration needs "
            "gamma_i != 0"
        )
    forces = np.moveaxis(solution[..., :4], -1, 0)
    angle_array = np.moveaxis(np.broadcast_to(_angles_last(angles), (*batch, 4)), -1, 0)
    vertical = forces * np.cos(angle_array)
    if seat_unknown:
        seat = solution[..., 4]
    elif body.has_seat:
        seat = np.broadcast_to(np.asarray(seat_force, float), batch).copy()
    else:
        seat = np.zeros(batch)
    return CornerForces(
        force=forces,
        vertical=vertical,
        lateral=forces * np.sin(angle_array),
        seat_force=seat,
        warp=np.tensordot(WARP_PATTERN, vertical, axes=(0, 0)) / 4,
        rank=rank,
        unknowns=unknowns,
        determinate=determinate,
        assumption=assumption,
        residual=residual,
    )


def _angles_last(angles: Any) -> np.ndarray:
    angles = np.broadcast_to(np.asarray(angles, float), (4, *np.shape(angles)[1:]))
    return np.moveaxis(angles, 0, -1)


def _min_rank(matrices: np.ndarray) -> int:
    """The smallest rank among ``matrices`` (..., m, k) at :data:`RANK_TOLERANCE` (the
    ratio of a singular value to the largest). A square matrix whose determinant already
    proves full rank skips its SVD: sigma_min / sigma_max >= |det| / ||A||_F^k, since
    |det| <= sigma_min sigma_max^(k-1) and sigma_max <= ||A||_F (a 5 x 5 SVD per sample had
    been 3/4 of a time series' forces)."""
    m, k = matrices.shape[-2:]
    flat = matrices.reshape(-1, m, k)
    if m == k:
        norm = np.sqrt(np.sum(flat * flat, axis=(-2, -1)))
        proven = np.abs(np.linalg.det(flat)) > RANK_TOLERANCE * norm**k
        if proven.all():
            return k
        flat = flat[~proven]
    return int(np.min(_rank(flat)))


def _rank(matrices: np.ndarray) -> np.ndarray:
    singular = np.linalg.svd(matrices, compute_uv=False)
    largest = np.max(singular, axis=-1, keepdims=True)
    return np.sum(singular > RANK_TOLERANCE * np.maximum(largest, 1e-300), axis=-1)


# --------------------------------------------------------------------------------------------
# Decoupled quarter cars (Eqs. 29-44)


def quarter_car_acceleration(corner_force: Any, corner_mass: Any, rigid_acceleration: Any) -> Any:
    """Acceleration of the decoupled quarter-car sprung mass (Wu 2020, Eqs. 29-44). [m/s^2]

    a_i = (a_ci + F_i / m_ci) / 2: the mean of the rigid-body corner's acceleration a_ci
    (Eqs. 6-14) and of the acceleration F_i / m_ci an independent quarter car of the
    equivalent mass would have under the same corner force (vertical: F_i cos gamma_i,
    lateral: F_i sin gamma_i). Every one of Eqs. 37-44 is this with Delta_i = +/-(a_i - a_ci);
    see :func:`paper_deltas` for the paper's signs.
    """
    corner_force, corner_mass, rigid_acceleration = (
        np.asarray(v, float) for v in (corner_force, corner_mass, rigid_acceleration)
    )
    return 0.5 * (rigid_acceleration + corner_force / corner_mass)


#: Sign s_i in z_i = z_ci + s_i Delta z_ci (Eqs. 29-32) and y_i = y_ci + s_i Delta y_ci
#: (Eqs. 33-36), CORNERS order (front_left = paper 2, front_right = 1, ...).
PAPER_DELTA_SIGNS = {
    "vertical": from_paper_order([1.0, 1.0, -1.0, -1.0]),
    "lateral": from_paper_order([1.0, -1.0, 1.0, -1.0]),
}


def paper_deltas(quarter_acceleration: Any, rigid_acceleration: Any, direction: str) -> np.ndarray:
    """The paper's Delta z''_ci or Delta y''_ci (Wu 2020, Eqs. 37-44) [m/s^2] from a_i and
    a_ci [m/s^2], corner axis 0.

    Delta_i = s_i (a_i - a_ci) with the signs of Eqs. 29-36 (:data:`PAPER_DELTA_SIGNS`).
    """
    if direction not in PAPER_DELTA_SIGNS:
        raise InputError(f"direction = {direction!r}: must be 'vertical' or 'lateral'")
    difference = np.asarray(quarter_acceleration, float) - np.asarray(rigid_acceleration, float)
    signs = PAPER_DELTA_SIGNS[direction].reshape((4,) + (1,) * (difference.ndim - 1))
    return signs * difference


@dataclass(frozen=True)
class DecoupledAccelerations:
    """Rigid-body corner and decoupled quarter-car accelerations, corner axis 0 (CORNERS).

    Attributes
    ----------
    corner_masses : m_ci. [kg]
    rigid_vertical, rigid_lateral : a_ci of the body point above each corner (Eqs. 6-9,
        11-14). [m/s^2]
    vertical, lateral : decoupled quarter-car sprung-mass accelerations z''_i, y''_i
        (Eqs. 29-36). [m/s^2]
    delta_vertical, delta_lateral : the paper's Delta z''_ci, Delta y''_ci (Eqs. 37-44). [m/s^2]
    forces : the :class:`CornerForces` used.
    """

    corner_masses: np.ndarray
    rigid_vertical: np.ndarray
    rigid_lateral: np.ndarray
    vertical: np.ndarray
    lateral: np.ndarray
    delta_vertical: np.ndarray
    delta_lateral: np.ndarray
    forces: CornerForces = field(repr=False)


def decoupled_accelerations(
    body: RigidBody,
    heave: Any,
    roll: Any,
    pitch: Any,
    lateral: Any = 0.0,
    yaw: Any = 0.0,
    forces: CornerForces | None = None,
    paper: bool = False,
    **force_options: Any,
) -> DecoupledAccelerations:
    """Decoupled quarter-car accelerations [m/s^2] from body accelerations [m/s^2, rad/s^2]
    (Wu 2020, Eqs. 29-44).

    The corner forces are ``forces`` if given (e.g. measured), else :func:`corner_forces`
    with ``force_options`` (angles, seat_force, warp_force, minimum_norm). The rigid-body
    corner accelerations use Eqs. 6-9 and the corrected Eqs. 11-14 (``body.force_heights``),
    or Eqs. 11-14 as printed with ``paper=True`` (which also drops the roll moment of the
    lateral forces in Eq. 4).
    """
    if forces is None:
        forces = corner_forces(body, heave, roll, pitch, lateral, yaw, paper=paper, **force_options)
    elif force_options:
        raise InputError(f"{', '.join(force_options)}: not used when forces are given")
    lengths = body._lengths
    masses = equivalent_corner_masses(body.mass, *lengths)
    rigid_vertical = corner_vertical_motion(heave, roll, pitch, *lengths)
    rigid_lateral = corner_lateral_motion(
        lateral, roll, yaw, *lengths, heights=body.force_heights, paper=paper
    )
    shape = (4,) + (1,) * (np.ndim(forces.vertical) - 1)
    m = masses.reshape(shape)
    vertical = quarter_car_acceleration(forces.vertical, m, rigid_vertical)
    lateral_acc = quarter_car_acceleration(forces.lateral, m, rigid_lateral)
    return DecoupledAccelerations(
        corner_masses=masses,
        rigid_vertical=rigid_vertical,
        rigid_lateral=rigid_lateral,
        vertical=vertical,
        lateral=lateral_acc,
        delta_vertical=paper_deltas(vertical, rigid_vertical, "vertical"),
        delta_lateral=paper_deltas(lateral_acc, rigid_lateral, "lateral"),
        forces=forces,
    )


# --------------------------------------------------------------------------------------------
# How well does a vehicle decouple?


def corner_accelerance(
    mass: float,
    roll_inertia: float,
    pitch_inertia: float,
    cg_to_front_axle: float,
    cg_to_rear_axle: float,
    cg_to_left_wheels: float,
    cg_to_right_wheels: float,
) -> np.ndarray:
    """Vertical accelerance G of the free rigid body between its corners, (4, 4). [1/kg]

    G_ij = 1/m + y_i y_j / I_x + x_i x_j / I_y: the vertical acceleration of the body above
    corner i per unit vertical force at corner j (Eqs. 1, 3, 4, 6-9; seat excluded). Four
    independent quarter cars would have G = diag(1/m_ci). G has rank 3 (the warp pattern is
    its null space), so a rigid body on four corners is never exactly four quarter cars.
    """
    _check_positive(mass=mass, roll_inertia=roll_inertia, pitch_inertia=pitch_inertia)
    x, y = corner_positions(
        cg_to_front_axle, cg_to_rear_axle, cg_to_left_wheels, cg_to_right_wheels
    )
    return 1.0 / mass + np.outer(y, y) / roll_inertia + np.outer(x, x) / pitch_inertia


def coupling_measures(
    mass: float,
    roll_inertia: float,
    pitch_inertia: float,
    cg_to_front_axle: float,
    cg_to_rear_axle: float,
    cg_to_left_wheels: float,
    cg_to_right_wheels: float,
) -> dict[str, Any]:
    """Simple numbers for how far the body is from independent quarter cars. [-]

    From :func:`corner_accelerance` G and the corner masses m_ci (CORNERS order):

    - ``direct_ratio`` m_ci G_ii: a corner's own acceleration per own force relative to its
      quarter car's (1 = as the quarter car);
    - ``own_force_fraction`` G_ii^2 / sum_j G_ij^2: the share of a corner's body acceleration
      variance caused by its own force if the four corner forces were uncorrelated with
      equal variance (1 = no cross-talk);
    - ``axle_own_force_fraction`` (front, rear): the same for left-right identical forces
      (the half car in bounce and pitch), which is 1 exactly when the pitch index is 1.
    - ``ideal_own_force_fraction``: ``own_force_fraction`` of the same geometry at pitch and
      roll dynamic indices 1: about the best worst corner a rigid body on four corners
      reaches here (a single corner of an asymmetric car may do slightly better at other
      indices: 0.742 against 0.736 for one reviewed car's front_left).
    """
    lengths = (cg_to_front_axle, cg_to_rear_axle, cg_to_left_wheels, cg_to_right_wheels)
    masses = equivalent_corner_masses(mass, *lengths)
    g = corner_accelerance(mass, roll_inertia, pitch_inertia, *lengths)
    a, b = cg_to_front_axle, cg_to_rear_axle
    half = 1.0 / mass + np.outer([a, -b], [a, -b]) / pitch_inertia
    ideal = corner_accelerance(
        mass,
        mass * cg_to_left_wheels * cg_to_right_wheels,
        mass * a * b,
        *lengths,
    )
    return {
        "direct_ratio": masses * np.diag(g),
        "own_force_fraction": np.diag(g) ** 2 / np.sum(g**2, axis=1),
        "axle_own_force_fraction": np.diag(half) ** 2 / np.sum(half**2, axis=1),
        "ideal_own_force_fraction": np.diag(ideal) ** 2 / np.sum(ideal**2, axis=1),
    }


def inertia_warnings(
    mass: float,
    roll_inertia: float,
    pitch_inertia: float,
    yaw_inertia: float,
    cg_to_front_axle: float,
    cg_to_rear_axle: float,
    cg_to_left_wheels: float,
    cg_to_right_wheels: float,
) -> list[str]:
    """Warnings about the inertias: negative decoupled inertias, impossible inertia sets.

    ``mass`` [kg] (m_c), the inertias about the CG [kg m^2] (I_x, I_y, I_z) and the CG's
    distances to the axles and wheels [m] (l_f, l_r, l_2, l_1), in SI: the messages give
    the values in kg m^2.
    """
    args = (
        mass,
        roll_inertia,
        pitch_inertia,
        yaw_inertia,
        cg_to_front_axle,
        cg_to_rear_axle,
        cg_to_left_wheels,
        cg_to_right_wheels,
    )
    warnings = []
    longitudinal = mass * cg_to_front_axle * cg_to_rear_axle
    lateral = mass * cg_to_left_wheels * cg_to_right_wheels
    formulas = {
        "pitch": ("I_y - m l_f l_r", pitch_inertia, longitudinal, "Eq. 21"),
        "roll": ("I_x - m l_1 l_2 / 2", roll_inertia, lateral / 2, "Eq. 22"),
        "yaw": ("I_z - m l_f l_r", yaw_inertia, longitudinal, "Eq. 24"),
    }
    for name, value in decoupled_inertias(*args).items():
        text, inertia, share, equation = formulas[name]
        if value < -1e-9 * share:  # not round-off at index 1 (relative 1e-9)
            warnings.append(
                f"decoupled {name} inertia {text} = {inertia:.6g} - {share:.6g} = {value:.6g} "
                f"kg m^2 < 0 (Wu 2020 {equation}): the corner masses have more {name} inertia "
                "than the body"
            )
    for name, value in decoupled_inertias(*args, convention="textbook").items():
        if name == "roll" and value < -1e-9 * lateral:
            warnings.append(
                f"decoupled roll inertia (textbook) I_x - m l_1 l_2 = {roll_inertia:.6g} - "
                f"{lateral:.6g} = {value:.6g} kg m^2 < 0"
            )
    return warnings + impossible_inertias(roll_inertia, pitch_inertia, yaw_inertia)


@dataclass(frozen=True)
class DecouplingReport:
    """The decoupling analysis of one vehicle (:func:`decoupling_report`).

    Dicts over CORNERS or over ("pitch", "roll", "yaw"); see :meth:`to_dict` for the JSON.
    """

    vehicle: str
    corner_masses: dict[str, float]
    paper_text_corner_masses: dict[str, float] | None
    decoupled_inertia: dict[str, float]
    decoupled_inertia_textbook: dict[str, float]
    dynamic_index: dict[str, float]
    coupling: dict[str, dict[str, float]]
    warnings: list[str]
    verdict: list[str]

    def to_dict(self) -> dict[str, Any]:
        """Plain dict for JSON: the keys of ``ridecast decouple --json``."""
        data = {
            "vehicle": self.vehicle,
            "corner_masses": self.corner_masses,
            "decoupled_inertia": self.decoupled_inertia,
            "decoupled_inertia_textbook": self.decoupled_inertia_textbook,
            "dynamic_index": self.dynamic_index,
            "coupling": self.coupling,
            "warnings": self.warnings,
            "verdict": self.verdict,
        }
        if self.paper_text_corner_masses is not None:
            data["paper_text_corner_masses"] = self.paper_text_corner_masses
        return data


def is_paper_body(vehicle: Vehicle) -> bool:
    """Whether the body has the paper's Section 3 values (to within 1e-9 relative)."""
    return all(abs(getattr(vehicle.body, k) - v) <= 1e-9 * abs(v) for k, v in PAPER_BODY.items())


def decoupling_report(vehicle: Vehicle, tolerance: float = 0.1) -> DecouplingReport:
    """How well ``vehicle`` decouples into four quarter cars, with the numbers.

    ``tolerance`` [-]: a dynamic index within 1 +/- tolerance counts as near 1 in the
    verdict (Gillespie: values near 1 are typical of cars; 10 % is a judgement).
    """
    from ridecast import models

    b = vehicle.body
    args = (
        b.mass,
        b.roll_inertia,
        b.pitch_inertia,
        b.yaw_inertia,
        b.cg_to_front_axle,
        b.cg_to_rear_axle,
        b.cg_to_left_wheels,
        b.cg_to_right_wheels,
    )
    masses = models.corner_masses(vehicle)
    indices = dynamic_indices(*args)
    inertia = decoupled_inertias(*args)
    textbook = decoupled_inertias(*args, convention="textbook")
    planar = (b.mass, b.roll_inertia, b.pitch_inertia, *args[4:])
    measures = coupling_measures(*planar)
    coupling = {
        "direct_ratio": dict(zip(CORNERS, measures["direct_ratio"].tolist(), strict=True)),
        "own_force_fraction": dict(
            zip(CORNERS, measures["own_force_fraction"].tolist(), strict=True)
        ),
        "axle_own_force_fraction": dict(
            zip(("front", "rear"), measures["axle_own_force_fraction"].tolist(), strict=True)
        ),
        "ideal_own_force_fraction": dict(
            zip(CORNERS, measures["ideal_own_force_fraction"].tolist(), strict=True)
        ),
    }
    warnings = inertia_warnings(*args)
    text_masses = None
    if is_paper_body(vehicle):
        text_masses = dict(PAPER_TEXT_CORNER_MASSES)
        warnings.insert(
            0,
            "corner masses: the paper's text says {:.0f} kg front, {:.0f} kg rear, but its "
            "Eqs. 25-28 give {:.1f} kg front, {:.1f} kg rear (lever rule, l_f = {} < l_r = {} "
            "m); the equations are followed (README erratum 1)".format(
                text_masses["front_left"],
                text_masses["rear_left"],
                masses["front_left"],
                masses["rear_left"],
                b.cg_to_front_axle,
                b.cg_to_rear_axle,
            ),
        )
    verdict = _verdict(indices, measures, tolerance)
    return DecouplingReport(
        vehicle=vehicle.name,
        corner_masses=masses,
        paper_text_corner_masses=text_masses,
        decoupled_inertia=inertia,
        decoupled_inertia_textbook=textbook,
        dynamic_index=indices,
        coupling=coupling,
        warnings=warnings,
        verdict=verdict,
    )


def _verdict(indices: dict[str, float], measures: dict[str, Any], tolerance: float) -> list[str]:
    lines = []
    pitch = indices["pitch"]
    axle = measures["axle_own_force_fraction"]
    near = abs(pitch - 1) <= tolerance
    lines.append(
        f"front/rear (bounce and pitch, left-right identical inputs): pitch dynamic index "
        f"{pitch:.3f} ({'near' if near else 'far from'} 1); a corner pair's own force explains "
        f"{100 * axle.min():.1f} % of its acceleration variance (the other axle's force: "
        f"{100 * np.sqrt(max(0.0, 1.0 - axle.min())):.1f} % of its RMS acceleration)"
        + (": front and rear act almost as independent quarter cars" if near else "")
    )
    roll = indices["roll"]
    lines.append(
        f"left/right (roll): roll dynamic index {roll:.3f} "
        f"({'near' if abs(roll - 1) <= tolerance else 'far from'} 1; the paper's decoupled "
        f"roll inertia is zero at index 0.5)"
    )
    own, ideal = measures["own_force_fraction"], measures["ideal_own_force_fraction"]
    lines.append(
        f"four corners (uncorrelated corner forces): a corner's own force explains "
        f"{_percent_range(own)} of its acceleration variance ({_percent_range(ideal)} at "
        "dynamic indices 1): a rigid body on four corners (3 DOF, warp free) is never four "
        "independent quarter cars"
    )
    yaw = indices["yaw"]
    lines.append(
        f"lateral (yaw): yaw dynamic index {yaw:.3f} "
        f"({'near' if abs(yaw - 1) <= tolerance else 'far from'} 1)"
    )
    return lines


def _percent_range(values: np.ndarray) -> str:
    low, high = f"{100 * values.min():.1f}", f"{100 * values.max():.1f}"
    return f"{low} %" if low == high else f"{low}-{high} %"


def corner_masses_array(vehicle: Vehicle) -> np.ndarray:
    """:func:`ridecast.models.corner_masses` as an array in CORNERS order. [kg]"""
    from ridecast import models

    masses = models.corner_masses(vehicle)
    return np.array([masses[c] for c in CORNERS])


__all__: Sequence[str] = (
    "BODY_DOFS",
    "PAPER_BODY",
    "PAPER_DELTA_SIGNS",
    "PAPER_ROLL_SIGN",
    "PAPER_TEXT_CORNER_MASSES",
    "RANK_TOLERANCE",
    "WARP_PATTERN",
    "CornerForces",
    "DecoupledAccelerations",
    "DecouplingReport",
    "IndeterminateError",
    "RigidBody",
    "body_accelerations",
    "body_motion_from_corners",
    "corner_accelerance",
    "corner_forces",
    "corner_lateral_motion",
    "corner_masses_array",
    "corner_positions",
    "corner_vertical_motion",
    "coupling_measures",
    "decoupled_accelerations",
    "decoupled_inertias",
    "decoupling_report",
    "dynamic_indices",
    "equivalent_corner_masses",
    "force_system",
    "from_paper_order",
    "inertia_warnings",
    "is_paper_body",
    "paper_deltas",
    "quarter_car_acceleration",
    "rigid_body",
    "roll_from_paper",
    "roll_to_paper",
    "seat_vertical_motion",
    "to_paper_order",
)
