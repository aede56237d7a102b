"""Vehicle parameters: validated objects, TOML files and built-in presets.

Conventions (ISO 8855): x forward, y left, z up, origin at the sprung mass centre of gravity
(CG). All values are SI: m, kg, N/m, N s/m, kg m^2.

Corners are named ``front_left``, ``front_right``, ``rear_left``, ``rear_right``
(:data:`CORNERS`). The paper (Wu, Zuo & Wang 2020) numbers them 1..4 with l_1 the right and
l_2 the left half-track; :data:`PAPER_CORNER_INDEX` is the one mapping table.

A vehicle file (TOML)::

    name = "example"
    description = "free text"                # optional
    [body]                                    # sprung mass, driver excluded
    mass = 1182.0                             # kg (m_c)
    roll_inertia = 1020.0                     # kg m^2 about x through the CG (I_x)
    pitch_inertia = 2130.0                    # kg m^2 about y (I_y)
    yaw_inertia = 615.0                       # kg m^2 about z (I_z)
    cg_to_front_axle = 1.1                    # m (l_f)
    cg_to_rear_axle = 1.5                     # m (l_r)
    cg_to_left_wheels = 0.8                   # m (l_2)
    cg_to_right_wheels = 0.8                  # m (l_1)
    cg_height = 0.55                          # m above ground
    [seat]                                    # optional: driver + cushion, one vertical DOF
    mass = 80.0                               # kg (m_p)
    x = 0.25                                  # m forward of the CG (l_4)
    y = 0.45                                  # m left of the CG (l_3)
    stiffness = 30000.0                       # N/m
    damping = 800.0                           # N s/m
    [corners.front]                           # both front corners (or [corners.rear])
    unsprung_mass = 40.0
    ...
    [corners.front_left]                      # per-corner keys override the axle table
    damping = 1600.0
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from ridecast.errors import InputError, VehicleError

#: Corner names in the order used by every array in ridecast.
CORNERS: tuple[str, ...] = ("front_left", "front_right", "rear_left", "rear_right")

#: Corner name -> the paper's index i (Wu 2020, nomenclature: l_1 is the right, l_2 the left
#: half-track; 1, 2 front; 3, 4 rear).
PAPER_CORNER_INDEX: dict[str, int] = {
    "front_right": 1,
    "front_left": 2,
    "rear_right": 3,
    "rear_left": 4,
}

AXLES: tuple[str, ...] = ("front", "rear")

#: Default ratio of a tyre's lateral to its radial (vertical) stiffness, used when
#: ``tire_lateral_stiffness`` is not given. An assumption: passenger-car tyres have a lateral
#: carcass stiffness of the order of half the radial one.
DEFAULT_TIRE_LATERAL_RATIO = 0.5


@dataclass(frozen=True)
class Body:
    """The sprung mass (body), driver excluded.

    Attributes
    ----------
    mass : sprung mass m_c. [kg]
    roll_inertia, pitch_inertia, yaw_inertia : I_x, I_y, I_z about axes through the CG. [kg m^2]
    cg_to_front_axle, cg_to_rear_axle : l_f, l_r. [m]
    cg_to_left_wheels, cg_to_right_wheels : l_2, l_1 (lateral distance to the wheel centres). [m]
    cg_height : CG height above the ground. [m]
    """

    mass: float
    roll_inertia: float
    pitch_inertia: float
    yaw_inertia: float
    cg_to_front_axle: float
    cg_to_rear_axle: float
    cg_to_left_wheels: float
    cg_to_right_wheels: float
    cg_height: float


@dataclass(frozen=True)
class Seat:
    """Driver and seat cushion as one vertical degree of freedom on the body.

    Attributes
    ----------
    mass : driver + moving seat mass m_p. [kg]
    x : position forward of the CG (l_4). [m]
    y : position left of the CG (l_3). [m]
    stiffness : cushion stiffness. [N/m]
    damping : cushion damping. [N s/m]
    """

    mass: float
    x: float
    y: float
    stiffness: float
    damping: float


@dataclass(frozen=True)
class Corner:
    """One suspension corner: unsprung mass, suspension, tyre.

    Attributes
    ----------
    unsprung_mass : wheel, hub, brake and moving suspension mass. [kg]
    spring_stiffness : suspension rate at the wheel. [N/m]
    damping : damper rate at the wheel. [N s/m]
    tire_stiffness : tyre radial stiffness. [N/m]
    tire_damping : tyre radial damping. [N s/m]
    tire_lateral_stiffness : tyre lateral stiffness (14-DOF model). [N/m]
    suspension_lateral_stiffness : lateral stiffness of the linkage, body to wheel. [N/m]
    suspension_lateral_damping : lateral damping of the linkage. [N s/m]
    roll_center_height : height above ground of the roll centre, on the car's centreline,
        through which the lateral link forces reach the body (14-DOF model); negative below
        the ground, down to :data:`LOWEST_ROLL_CENTER`. [m]
    tire_lateral_damping : tyre lateral damping (14-DOF model); a rolling tyre resists
        sideways motion through its slip angle like a damper of about C_alpha / v (cornering
        stiffness over speed: 60 kN/rad at 20 m/s gives 3 kN s/m). [N s/m]
    """

    unsprung_mass: float
    spring_stiffness: float
    damping: float
    tire_stiffness: float
    tire_damping: float = 0.0
    tire_lateral_stiffness: float | None = None
    suspension_lateral_stiffness: float = 2.0e5
    suspension_lateral_damping: float = 2.0e3
    roll_center_height: float = 0.1
    tire_lateral_damping: float = 0.0

    def __post_init__(self) -> None:
        if self.tire_lateral_stiffness is None:
            object.__setattr__(
                self, "tire_lateral_stiffness", DEFAULT_TIRE_LATERAL_RATIO * self.tire_stiffness
            )


@dataclass(frozen=True)
class Vehicle:
    """A full vehicle: body, four corners, optional seat.

    Build one with :func:`load_vehicle` (preset or file) or :func:`vehicle_from_dict`; both
    validate. Constructing directly does not validate: call :meth:`validate`.
    """

    name: str
    body: Body
    corners: dict[str, Corner]
    seat: Seat | None = None
    description: str = ""
    source: str = field(default="", compare=False)

    @property
    def wheelbase(self) -> float:
        """l_f + l_r. [m]"""
        return self.body.cg_to_front_axle + self.body.cg_to_rear_axle

    @property
    def track_width(self) -> float:
        """l_1 + l_2, the same at both axles in this model. [m]"""
        return self.body.cg_to_left_wheels + self.body.cg_to_right_wheels

    def corner_position(self, corner: str) -> tuple[float, float]:
        """(x, y) of a corner's suspension point relative to the CG. [m]"""
        check_corner(corner)
        b = self.body
        x = b.cg_to_front_axle if corner.startswith("front") else -b.cg_to_rear_axle
        y = b.cg_to_left_wheels if corner.endswith("left") else -b.cg_to_right_wheels
        return x, y

    def replace(self, **changes: Any) -> Vehicle:
        """A validated copy with some fields changed (``dataclasses.replace``); its
        ``source`` says so (``"preset wu2020, modified (corners)"``) unless given."""
        if changes and "source" not in changes:
            changes["source"] = f"{self.source or 'unknown'}, modified ({', '.join(changes)})"
        vehicle = dataclasses.replace(self, **changes)
        vehicle.validate()
        return vehicle

    def validate(self) -> None:
        """Raise :class:`VehicleError` listing every invalid value at once."""
        problems = _check_values(self)
        if problems:
            raise VehicleError([f"vehicle {self.name!r}:", *problems])

    def to_dict(self) -> dict[str, Any]:
        """The vehicle as a plain dict in the file schema (every corner written out)."""
        data: dict[str, Any] = {"name": self.name}
        if self.description:
            data["description"] = self.description
        data["body"] = _floats(dataclasses.asdict(self.body))
        if self.seat is not None:
            data["seat"] = _floats(dataclasses.asdict(self.seat))
        data["corners"] = {c: _floats(dataclasses.asdict(self.corners[c])) for c in CORNERS}
        return data

    def to_toml(self) -> str:
        """The vehicle as TOML text; :func:`loads_vehicle` gives back an equal vehicle."""
        return _dump_toml(self.to_dict())

    @property
    def digest(self) -> str:
        """A fingerprint of every parameter (the first 16 hex digits of the SHA-256 of the
        TOML text of :meth:`to_dict` without name and description): equal for vehicles with
        equal parameters, whatever they are called or where they came from."""
        import hashlib

        data = {k: v for k, v in self.to_dict().items() if k not in ("name", "description")}
        return hashlib.sha256(_dump_toml(data).encode("utf-8")).hexdigest()[:16]


def _floats(values: dict[str, Any]) -> dict[str, Any]:
    """``values`` with each number as a Python float: equal values (1182, 1182.0, numpy's
    float64 or int64) write one TOML text and give one :attr:`Vehicle.digest`."""
    return {key: float(v) if _is_number(v) else v for key, v in values.items()}


def impossible_inertias(roll_inertia: float, pitch_inertia: float, yaw_inertia: float) -> list[str]:
    """The triangle inequalities that the body's inertias I_x, I_y, I_z [kg m^2] break
    (empty: none).

    For any rigid body, I_x + I_z - I_y = 2 sum m y^2 >= 0 (and likewise about each axis):
    no inertia exceeds the sum of the other two; equality is a flat body (I_z = I_x + I_y,
    the thin-plate estimate of mpe2023's yaw inertia), allowed to round-off (1e-9 of the
    sum). Not a validation rule: the preset wu2020 is the paper's car, whose I_y = 2130 >
    I_x + I_z = 1635 kg m^2, and must load. ``ridecast vehicles`` says it on stderr, as
    ``ridecast decouple`` does (:func:`ridecast.decouple.inertia_warnings` lists these
    too); the commands that only use the vehicle do not, or every run on the default preset
    would print it.
    """
    inertia = {"x": roll_inertia, "y": pitch_inertia, "z": yaw_inertia}
    warnings = []
    for axis, (p, q) in {"x": ("y", "z"), "y": ("x", "z"), "z": ("x", "y")}.items():
        total = inertia[p] + inertia[q]
        if total < inertia[axis] * (1.0 - 1e-9):
            warnings.append(
                f"inertias impossible for a rigid body: I_{p} + I_{q} = "
                f"{inertia[p]:.6g} + {inertia[q]:.6g} = {total:.6g} < "
                f"I_{axis} = {inertia[axis]:.6g} kg m^2 (every body has I_{p} + I_{q} - "
                f"I_{axis} = 2 sum m {axis}^2 >= 0)"
            )
    return warnings


def check_corner(corner: str) -> str:
    """Return ``corner`` if it is one of :data:`CORNERS`, else raise an InputError."""
    if corner not in CORNERS:
        raise VehicleError(f"corner {corner!r}: must be one of {', '.join(CORNERS)}")
    return corner


# --------------------------------------------------------------------------------------------
# Validation rules: field -> (predicate, text of the rule)

_POSITIVE = (lambda v: v > 0, "must be > 0")
_NON_NEGATIVE = (lambda v: v >= 0, "must be >= 0")
#: Lowest roll-centre height: a roll centre may lie below the ground (some strut
#: suspensions, lowered cars), by less than a wheel's radius. [m]
LOWEST_ROLL_CENTER = -0.3

_BODY_RULES = {name: _POSITIVE for name in (f.name for f in dataclasses.fields(Body))}
_SEAT_RULES = {
    "mass": _POSITIVE,
    "x": (lambda v: True, ""),
    "y": (lambda v: True, ""),
    "stiffness": _POSITIVE,
    "damping": _NON_NEGATIVE,
}
_CORNER_RULES = {
    "unsprung_mass": _POSITIVE,
    "spring_stiffness": _POSITIVE,
    "damping": _NON_NEGATIVE,
    "tire_stiffness": _POSITIVE,
    "tire_damping": _NON_NEGATIVE,
    "tire_lateral_stiffness": _POSITIVE,
    "suspension_lateral_stiffness": _POSITIVE,
    "suspension_lateral_damping": _NON_NEGATIVE,
    "roll_center_height": (
        lambda v: v >= LOWEST_ROLL_CENTER,
        f"must be >= {LOWEST_ROLL_CENTER:g} (at most {-LOWEST_ROLL_CENTER:g} m below the ground)",
    ),
    "tire_lateral_damping": _NON_NEGATIVE,
}
_CORNER_REQUIRED = ("unsprung_mass", "spring_stiffness", "damping", "tire_stiffness")


def _is_number(value: Any) -> bool:
    """A real number (Python's or numpy's), not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


#: Magnitudes no road vehicle's parameter reaches, by the field's kind (its name's ending):
#: (lowest nonzero, highest) in SI; masses and inertias are divided by, and stiffnesses
#: solved for the static state, so they have a floor. Beyond them a value is a unit slip or
#: a typo, and the models' arithmetic overflows (a 1e308 N/m spring gave 0 Hz modes, a
#: 1e-300 kg m^2 inertia NaN decoupling measures, 1e-300 N/m springs a singular matrix).
_MAGNITUDES = {
    "mass": (1e-3, 1e6, "kg"),
    "inertia": (1e-3, 1e8, "kg m^2"),
    "stiffness": (1e-3, 1e13, "N/m"),
    "damping": (0.0, 1e10, "N s/m"),
}
_LENGTH = (0.0, 100.0, "m")
#: The CG's distances to the axles and wheels are divided by (wheelbase, track): a floor.
_CG_DISTANCE = (1e-3, 100.0, "m")


def _magnitude(where: str, value: float) -> list[str]:
    kind = next((k for k in _MAGNITUDES if where.endswith(k)), None)
    if kind:
        low, high, unit = _MAGNITUDES[kind]
    else:
        low, high, unit = _CG_DISTANCE if ".cg_to_" in where else _LENGTH
    if value != 0 and not low <= abs(value) <= high:
        return [
            f"{where} = {value!r}: outside {low:g}..{high:g} {unit}, beyond any road vehicle "
            "(check the units)"
        ]
    return []


def _check_number(where: str, value: Any, rule: tuple) -> list[str]:
    if not _is_number(value):
        return [f"{where} = {value!r}: must be a number"]
    try:
        finite = math.isfinite(value)
    except OverflowError:  # an integer beyond the float range
        text = str(value)
        return [f"{where} = {text[:6]}... ({len(text.lstrip('-'))} digits): must be finite"]
    if not finite:
        return [f"{where} = {value!r}: must be finite"]
    predicate, text = rule
    if not predicate(value):
        return [f"{where} = {value!r}: {text}"]
    return _magnitude(where, value)


def check_mass(where: str, value: Any) -> float:
    """``value`` if a vehicle file would accept it as a mass [kg] (a finite number > 0,
    within the ``_MAGNITUDES`` range of masses: 1e-3..1e6 kg), else :class:`InputError`
    whose message starts with ``where`` (for a mass given elsewhere than in a vehicle file,
    such as the quarter car's sprung mass)."""
    problems = _check_number(where, value, _POSITIVE)
    if problems:
        raise InputError(problems)
    return float(value)


def _check_text(name: Any, description: Any) -> list[str]:
    """The rules of the name (a non-empty string) and the description (a string); neither may
    hold a lone surrogate, which no UTF-8 file can carry."""
    problems = []
    if name is None:
        problems.append('name: missing (a non-empty string, e.g. name = "my car")')
    elif not isinstance(name, str) or not name.strip():
        problems.append(f"name = {name!r}: must be a non-empty string")
    if not isinstance(description, str):
        problems.append(f"description = {description!r}: must be a string")
    for key, value in (("name", name), ("description", description)):
        if isinstance(value, str) and any("\ud800" <= c <= "\udfff" for c in value):
            problems.append(f"{key} = {value!r}: must not hold a lone surrogate (not UTF-8)")
    return problems


def _check_types(vehicle: Vehicle) -> list[str]:
    """The parts of a Vehicle built directly (or by :meth:`Vehicle.replace`) that are not the
    dataclasses it holds: a dict given for the seat had raised AttributeError in validate."""
    hint = "(vehicle_from_dict builds a vehicle from tables)"
    problems = []
    for name, value, kind in (("body", vehicle.body, Body), ("seat", vehicle.seat, Seat)):
        if not isinstance(value, kind) and not (name == "seat" and value is None):
            problems.append(
                f"{name} = {value!r}: must be a ridecast.vehicle.{kind.__name__} {hint}"
            )
    if not isinstance(vehicle.corners, dict):
        problems.append(f"corners = {vehicle.corners!r}: must be a dict of corner -> Corner")
    else:
        problems += [
            f"corners.{corner} = {value!r}: must be a ridecast.vehicle.Corner {hint}"
            for corner, value in vehicle.corners.items()
            if not isinstance(value, Corner)
        ]
    return problems


def _check_values(
    vehicle: Vehicle, where: dict[str, str] | None = None, defaulted: frozenset[str] = frozenset()
) -> list[str]:
    """Every rule broken by ``vehicle``; ``where`` maps 'corners.C.key' to the file's key,
    ``defaulted`` holds the 'corners.C.key' the file does not give (their defaults apply)."""
    where = where or {}
    text = _check_text(vehicle.name, vehicle.description)  # they stop no other check
    problems = _check_types(vehicle)
    if problems:  # no value can be read from a part of the wrong type
        return list(dict.fromkeys(text + problems))
    for name, rule in _BODY_RULES.items():
        problems += _check_number(f"body.{name}", getattr(vehicle.body, name), rule)
    problems += [
        f"corners.{corner}: unknown corner (allowed: {', '.join(CORNERS)})"
        for corner in vehicle.corners
        if corner not in CORNERS
    ]
    for corner in CORNERS:
        values = vehicle.corners.get(corner)
        if values is None:
            problems.append(f"corners.{corner}: missing")
            continue
        for name, rule in _CORNER_RULES.items():
            key = f"corners.{corner}.{name}"
            problems += _check_number(where.get(key, key), getattr(values, name), rule)
    if vehicle.seat is not None:
        for name, rule in _SEAT_RULES.items():
            problems += _check_number(f"seat.{name}", getattr(vehicle.seat, name), rule)
    if problems:
        return list(dict.fromkeys(text + problems))  # an axle table's value once, not per corner
    b, s = vehicle.body, vehicle.seat
    if s is not None:
        if not -b.cg_to_rear_axle <= s.x <= b.cg_to_front_axle:
            problems.append(
                f"seat.x = {s.x!r}: must lie within the wheelbase, "
                f"-{b.cg_to_rear_axle} <= x <= {b.cg_to_front_axle} m"
            )
        if not -b.cg_to_right_wheels <= s.y <= b.cg_to_left_wheels:
            problems.append(
                f"seat.y = {s.y!r}: must lie within the track, "
                f"-{b.cg_to_right_wheels} <= y <= {b.cg_to_left_wheels} m"
            )
    for corner in CORNERS:
        height = vehicle.corners[corner].roll_center_height
        if height > b.cg_height:
            key = f"corners.{corner}.roll_center_height"
            line = f"{where.get(key, key)} = {height!r}"
            rule = f"must be <= body.cg_height = {b.cg_height}"
            if key in defaulted:  # a value the user never wrote: say so, and where to give it
                table = where.get(key, key).rsplit(".", 1)[0]
                line += f" (default): {rule}; give roll_center_height in [{table}]"
            else:
                line += f": {rule}"
            problems.append(line)
    return list(dict.fromkeys(text + problems))


# --------------------------------------------------------------------------------------------
# Reading


def vehicle_from_dict(data: dict[str, Any], source: str = "") -> Vehicle:
    """Build and validate a vehicle from a dict in the file schema.

    Every problem (unknown key, missing key, wrong type, non-finite or out-of-range value,
    seat outside the wheelbase or track) is collected and raised at once as a
    :class:`~ridecast.errors.VehicleError` whose lines read ``field = value: rule``.
    """
    problems: list[str] = []
    unknown_keys: list[str] = []  # reported, but they do not stop the value checks
    known_top = {"name", "description", "body", "seat", "corners"}
    tables = data.get("corners")
    corner_files = isinstance(tables, dict) and any(
        isinstance(table, dict) and "file" in table for table in tables.values()
    )
    rig_keys = [key for key in ("sample_rate", "virtual", "vehicle") if key in data]
    if "body" not in data and (rig_keys or corner_files):
        # a rig.toml given for a vehicle had been some 25 lines of unknown and missing keys
        raise VehicleError(
            f"vehicle file {source or data.get('name')!r}: a rig directory's rig.toml (it has "
            f"{', '.join(rig_keys) or 'corner files'}, no [body]), not a vehicle file: give a "
            "preset name or a vehicle TOML file (ridecast vehicles NAME prints one); a rig "
            "directory is read by ridecast forecast DIR"
        )
    for key in data:
        if key not in known_top:
            unknown_keys.append(f"{key}: unknown key (allowed: {', '.join(sorted(known_top))})")
    name = data.get("name")
    description = data.get("description", "")
    problems += _check_text(name, description)
    name = name if isinstance(name, str) else str(name)
    if not isinstance(description, str):
        description = ""

    body_fields = [f.name for f in dataclasses.fields(Body)]
    body_table = _table(data, "body", problems, required=True)
    unknown_keys += _unknown_keys("body", body_table, body_fields)
    problems += [f"body.{k}: missing" for k in body_fields if k not in body_table]

    seat_table = _table(data, "seat", problems, required=False)
    seat_fields = [f.name for f in dataclasses.fields(Seat)]
    if seat_table is not None:
        unknown_keys += _unknown_keys("seat", seat_table, seat_fields)
        problems += [f"seat.{k}: missing" for k in seat_fields if k not in seat_table]

    corner_fields = [f.name for f in dataclasses.fields(Corner)]
    corners_table = _table(data, "corners", problems, required=True)
    allowed_tables = (*AXLES, *CORNERS)
    for key, value in corners_table.items():
        if key not in allowed_tables:
            problems.append(
                f"corners.{key}: unknown corner table (allowed: {', '.join(allowed_tables)})"
            )
        elif not isinstance(value, dict):
            problems.append(f"corners.{key} = {value!r}: must be a table")
        else:
            unknown_keys += _unknown_keys(f"corners.{key}", value, corner_fields)

    merged: dict[str, dict[str, Any]] = {}
    where: dict[str, str] = {}
    for corner in CORNERS:
        axle = corner.split("_")[0]
        values: dict[str, Any] = {}
        for table_name in (axle, corner):
            table = corners_table.get(table_name)
            if isinstance(table, dict):
                for key, value in table.items():
                    if key in corner_fields:
                        values[key] = value
                        where[f"corners.{corner}.{key}"] = f"corners.{table_name}.{key}"
        if "tire_lateral_stiffness" not in values and "tire_stiffness" in values:
            # Its default comes from the tyre's stiffness (Corner): a bad value is that one.
            key = f"corners.{corner}.tire_stiffness"
            where[f"corners.{corner}.tire_lateral_stiffness"] = where[key]
        missing = [k for k in _CORNER_REQUIRED if k not in values]
        if missing:
            problems.append(
                f"corners.{corner}: missing {', '.join(missing)} "
                f"(give them in [corners.{axle}] or [corners.{corner}])"
            )
        merged[corner] = values
    # A default roll_center_height is reported under the table to give it in: the axle's if
    # neither of its corners gives it, else the corner's.
    defaulted = frozenset(
        f"corners.{c}.roll_center_height" for c in CORNERS if "roll_center_height" not in merged[c]
    )
    for key in defaulted:
        corner = key.split(".")[1]
        axle = corner.split("_")[0]
        both = all(
            f"corners.{c}.roll_center_height" in defaulted for c in CORNERS if c.startswith(axle)
        )
        where[key] = f"corners.{axle if both else corner}.roll_center_height"

    # Unknown keys do not stop the value checks (so that one run reports every problem);
    # anything missing or malformed stops the checks across fields, not those of the values
    # that are there.
    if problems:
        present = _check_present(body_table, seat_table, merged, where)
        raise VehicleError(
            [f"vehicle file {source or name!r}:", *unknown_keys, *problems, *present]
        )

    vehicle = Vehicle(
        name=name,
        description=description,
        body=Body(**{k: v for k, v in body_table.items() if k in body_fields}),
        seat=Seat(**{k: v for k, v in seat_table.items() if k in seat_fields})
        if seat_table is not None
        else None,
        corners={c: _make_corner(merged[c]) for c in CORNERS},
        source=source,
    )
    problems = unknown_keys + _check_values(vehicle, where, defaulted)
    if problems:
        raise VehicleError([f"vehicle file {source or name!r}:", *problems])
    return vehicle


def _check_present(
    body: dict[str, Any],
    seat: dict[str, Any] | None,
    corners: dict[str, dict[str, Any]],
    where: dict[str, str],
) -> list[str]:
    """The rules of each single value given (for a file that cannot make a vehicle)."""
    problems: list[str] = []
    for table, rules, prefix in ((body, _BODY_RULES, "body"), (seat or {}, _SEAT_RULES, "seat")):
        for name, rule in rules.items():
            if name in table:
                problems += _check_number(f"{prefix}.{name}", table[name], rule)
    reported = set()
    for corner, values in corners.items():
        for name, rule in _CORNER_RULES.items():
            key = f"corners.{corner}.{name}"
            if name in values and where.get(key, key) not in reported:
                reported.add(where.get(key, key))  # an axle's value once, not per corner
                problems += _check_number(where.get(key, key), values[name], rule)
    return problems


def _make_corner(values: dict[str, Any]) -> Corner:
    # A non-number tire_stiffness must not break the default of the lateral stiffness:
    # validation reports it afterwards.
    if "tire_lateral_stiffness" not in values and not _is_number(values["tire_stiffness"]):
        values = {**values, "tire_lateral_stiffness": values["tire_stiffness"]}
    return Corner(**values)


def _table(data: dict, key: str, problems: list[str], required: bool) -> Any:
    if key not in data:
        if required:
            problems.append(f"[{key}]: missing table")
            return {}
        return None
    value = data[key]
    if not isinstance(value, dict):
        problems.append(f"{key} = {value!r}: must be a table")
        return {} if required else None
    return value


def _unknown_keys(prefix: str, table: dict, allowed: list[str]) -> list[str]:
    return [
        f"{prefix}.{key}: unknown key (allowed: {', '.join(allowed)})"
        for key in table
        if key not in allowed
    ]


def loads_vehicle(text: str, source: str = "<string>") -> Vehicle:
    """Parse and validate a vehicle from TOML text."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise VehicleError(f"vehicle file {source!r}: not valid TOML: {error}") from None
    return vehicle_from_dict(data, source=source)


def preset_names() -> list[str]:
    """Names of the built-in vehicles (``ridecast vehicles`` lists them)."""
    folder = resources.files("ridecast") / "presets"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def preset_text(name: str) -> str:
    """The TOML text of a built-in preset as shipped, with the comments that give its sources
    and assumptions."""
    if name not in preset_names():
        raise VehicleError(f"preset {name!r}: not one of {', '.join(preset_names())}")
    return (resources.files("ridecast") / "presets" / f"{name}.toml").read_text(encoding="utf-8")


def load_vehicle(name_or_path: str | Path) -> Vehicle:
    """Load a built-in preset by name (e.g. ``"wu2020"``) or a vehicle TOML file by path
    (UTF-8, with or without a byte-order mark). A preset's name is the preset even where a
    file of that name exists in the working folder: give ``./wu2020`` for the file.

    Raises :class:`~ridecast.errors.VehicleError` (an InputError) for an unknown name, a file
    that cannot be read, or any invalid value.
    """
    text_name = str(name_or_path)
    path = Path(text_name)
    if text_name in preset_names() and not path.suffix:
        return loads_vehicle(preset_text(text_name), source=f"preset {text_name}")
    if path.is_file():
        try:
            text = path.read_text(encoding="utf-8-sig")  # a byte-order mark is no TOML
        except (OSError, UnicodeDecodeError) as error:
            raise VehicleError(f"vehicle file {text_name!r}: cannot be read: {error}") from None
        return loads_vehicle(text, source=str(path.resolve()))
    raise VehicleError(
        f"vehicle {text_name!r}: neither a preset ({', '.join(preset_names())}) nor a file"
    )


def save_vehicle(vehicle: Vehicle, path: str | Path) -> None:
    """Write ``vehicle`` as a TOML file that :func:`load_vehicle` reads back unchanged."""
    Path(path).write_text(vehicle.to_toml(), encoding="utf-8")


# --------------------------------------------------------------------------------------------
# Writing (the schema needs strings, floats and tables only)


def _toml_value(value: Any) -> str:
    if isinstance(value, str):
        return f'"{_toml_escape(value)}"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)  # shortest repr round-trips exactly
    raise TypeError(f"cannot write {value!r} to TOML")


#: Characters a TOML basic string must not hold raw: backslash, double quote and the control
#: characters U+0000..U+001F and U+007F (TOML 1.0, "Basic strings"); tab is allowed raw but
#: is escaped too. A str.translate table.
_TOML_ESCAPES = str.maketrans(
    {
        "\\": "\\\\",
        '"': '\\"',
        "\n": "\\n",
        **{chr(code): f"\\u{code:04X}" for code in (*range(0x20), 0x7F) if code != 0x0A},
    }
)


def _toml_escape(text: str) -> str:
    """``text`` as the inside of a TOML basic string (read back unchanged)."""
    return text.translate(_TOML_ESCAPES)


def _dump_toml(data: dict[str, Any]) -> str:
    lines: list[str] = []
    for key, value in data.items():
        if not isinstance(value, dict):
            lines.append(f"{key} = {_toml_value(value)}")
    for key, value in data.items():
        if isinstance(value, dict):
            _dump_table(lines, [key], value)
    return "\n".join(lines) + "\n"


def _dump_table(lines: list[str], path: list[str], table: dict[str, Any]) -> None:
    scalars = {k: v for k, v in table.items() if not isinstance(v, dict)}
    if scalars:
        lines.append("")
        lines.append(f"[{'.'.join(path)}]")
        lines.extend(f"{k} = {_toml_value(v)}" for k, v in scalars.items())
    for key, value in table.items():
        if isinstance(value, dict):
            _dump_table(lines, [*path, key], value)
