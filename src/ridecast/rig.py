"""Quarter-car rig records: the file format, its validation, and a virtual rig.

A **rig directory** holds what a quarter-car test bench measures on each of the four corners
of a vehicle, each corner tested alone on its shaker (Wu 2020, Section 2: "a quarter
suspension model with two DOFs is usually set up in a laboratory"):

``rig.toml``::

    description = "free text"                 # optional
    vehicle = "wu2020"                        # optional: the vehicle's name
    vehicle_source = "preset wu2020"          # optional: its preset, or its file's path
    vehicle_digest = "3f0c..."                # optional: Vehicle.digest of its parameters
    virtual = false                           # optional: true if simulated (ridecast rig)
    speed = 20.0                              # optional: road speed of the input [m/s]
    sample_rate = 200.0                       # optional [Hz]; if given, the files must match it
    [corners.front_left]                      # one table per corner, all four required
    sprung_mass = 340.96                      # kg: the rig's sprung mass (equivalent corner mass)
    unsprung_mass = 40.0                      # kg, optional (if known)
    file = "front_left.csv"                   # optional, default "<corner>.csv"
    notes = "accelerometers PCB 352C33, ..."  # optional sensor notes
    active = false                            # optional: true if an actuator is controlled
    [corners.front_left.units]                # optional: units of the columns (defaults SI)
    sprung_acc = "m/s^2"                      # "m/s^2" or "g"
    unsprung_acc = "g"
    travel = "m"                              # "m" or "mm"
    road = "m"                                # "m" or "mm"
    suspension_force = "N"                    # "N" or "kN"
    time = "s"                                # "s" or "ms"

``front_left.csv`` ... ``rear_right.csv`` (UTF-8, with or without a byte-order mark; ``#``
comment lines and blank lines skipped; columns in any order, names matched ignoring case and
surrounding spaces; a column may name its unit, ``travel [mm]`` or ``travel (mm)``, one of
those rig.toml allows, which must agree with rig.toml's if it declares one)::

    time,road,sprung_acc,unsprung_acc,travel[,suspension_force]

- ``time``: strictly increasing sample times, from any origin (a clock's, e.g. a Unix
  timestamp); read back counted from the first sample. [s]
- ``road``: the shaker (road) displacement under the tyre, z up. [m]
- ``sprung_acc``, ``unsprung_acc``: vertical accelerations of the sprung and unsprung masses,
  z up, dynamic (gravity removed). [m/s^2 or g as declared; 1 g = 9.80665 m/s^2]
- ``travel``: sprung minus unsprung displacement from static equilibrium, positive in
  extension (the convention of ``C_travel`` in :mod:`ridecast.models`). [m]
- ``suspension_force`` (optional): the dynamic vertical force the suspension (spring, damper
  and actuator) applies to the sprung mass, z up, static preload removed. [N] On a rig whose
  sprung mass moves freely on vertical guides it equals ``sprung_mass * sprung_acc``
  (Newton's second law); :meth:`CornerRecord.force` uses that when the column is missing.

Validation (:func:`read_rig`) reports every problem it finds with the file, line and column:
unknown or missing columns, text that is not a number, NaN or infinite values, units that are
not allowed, corners missing, time not strictly increasing (duplicate or unsorted samples),
a time step that is not uniform (within 0.1 % of the median step, the rounding of a CSV
written with 9 significant digits) unless ``resample=True`` (linear interpolation onto a
uniform grid over the span common to the four corners), corners that do not share one
time base, and a sample rate that differs from the one declared.

The **virtual rig** (:func:`virtual_rig`) simulates the four corners as independent quarter
cars (:func:`ridecast.models.quarter_car`, sprung mass = the equivalent corner mass of Wu
2020, Eqs. 25-28) on the wheel inputs the full vehicle would see at the speed (front/rear
delay and the two tracks come from the wheel inputs), optionally under a controller, with
optional seeded measurement noise, and returns the records :func:`write_rig` stores.
"""

from __future__ import annotations

import csv
import math
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ridecast.checks import TIME_STEP_TOLERANCE, real_array, uneven_step
from ridecast.errors import InputError
from ridecast.files import HEADER_UNIT, without_trailing_comma, wrong_delimiter
from ridecast.models import GRAVITY
from ridecast.names import RIG_SAMPLE_INTERVAL
from ridecast.simulate import WHEELBASE_TOLERANCE, static_state
from ridecast.vehicle import CORNERS, Vehicle

#: Required CSV columns, in the order written.
REQUIRED_COLUMNS = ("time", "road", "sprung_acc", "unsprung_acc", "travel")
#: Optional CSV columns.
OPTIONAL_COLUMNS = ("suspension_force",)

#: Allowed units of each column and their factor to SI.
UNITS: dict[str, dict[str, float]] = {
    "time": {"s": 1.0, "ms": 1e-3},
    "road": {"m": 1.0, "mm": 1e-3},
    "sprung_acc": {"m/s^2": 1.0, "g": GRAVITY},
    "unsprung_acc": {"m/s^2": 1.0, "g": GRAVITY},
    "travel": {"m": 1.0, "mm": 1e-3},
    "suspension_force": {"N": 1.0, "kN": 1e3},
}
SI_UNITS = {column: next(iter(units)) for column, units in UNITS.items()}

#: At most this many problems are listed for one rig directory.
MAX_REPORTED_PROBLEMS = 25

_TOP_KEYS = (
    "description",
    "vehicle",
    "vehicle_source",
    "vehicle_digest",
    "virtual",
    "speed",
    "sample_rate",
    "corners",
)
_CORNER_KEYS = ("sprung_mass", "unsprung_mass", "file", "notes", "active", "units")


# --------------------------------------------------------------------------------------------
# Records


@dataclass(frozen=True, eq=False)
class CornerRecord:
    """The record of one corner on the rig, in SI units.

    Attributes
    ----------
    corner : corner name (one of :data:`ridecast.vehicle.CORNERS`).
    sprung_mass : the rig's sprung mass. [kg]
    unsprung_mass : the rig's unsprung mass, None if unknown. [kg]
    road : shaker (road) displacement, shape (n_t,). [m]
    sprung_acc, unsprung_acc : accelerations, z up, shape (n_t,). [m/s^2]
    travel : sprung minus unsprung displacement, positive in extension, (n_t,). [m]
    suspension_force : dynamic force of the suspension on the sprung mass, z up, (n_t,),
        or None when not measured. [N]
    notes : sensor notes.
    active : True if the corner has an actuator under a control law on the rig (rig.toml
        ``active = true``); the ``assembly`` forecast then replays its non-passive force.
    """

    corner: str
    sprung_mass: float
    unsprung_mass: float | None
    road: NDArray[np.float64]
    sprung_acc: NDArray[np.float64]
    unsprung_acc: NDArray[np.float64]
    travel: NDArray[np.float64]
    suspension_force: NDArray[np.float64] | None = None
    notes: str = ""
    active: bool = False

    def force(self) -> NDArray[np.float64]:
        """Suspension force on the sprung mass [N]: measured, or ``sprung_mass * sprung_acc``.

        The fallback assumes the rig's sprung mass moves freely on its guides (no guide
        friction), so that the suspension is the only dynamic force on it (Newton's law).
        """
        if self.suspension_force is not None:
            return self.suspension_force
        return self.sprung_mass * self.sprung_acc


@dataclass(frozen=True, eq=False)
class RigRecords:
    """The four corners' records on one uniform time base.

    Attributes
    ----------
    time : sample times, uniform, shape (n_t,); from :func:`read_rig` counted from the first
        sample (the files' own time of that sample is ``metadata["time_origin"]``). [s]
    corners : corner name -> :class:`CornerRecord`, all four (CORNERS order).
    speed : road speed the shaker input stands for, None if unknown. [m/s]
    description : free text.
    vehicle : name of the vehicle the records belong to.
    vehicle_source : where that vehicle came from (``Vehicle.source``: ``"preset <name>"``
        or a file's absolute path), "" if unknown; ``ridecast forecast`` takes it without
        ``--vehicle`` (a relative path from the rig directory).
    vehicle_digest : :attr:`ridecast.vehicle.Vehicle.digest` of that vehicle, "" if unknown:
        a forecast for a vehicle of another digest warns.
    virtual : simulated by :func:`virtual_rig`, not measured (``ridecast rig --out`` writes
        over such a directory only: :func:`check_overwritable`).
    """

    time: NDArray[np.float64]
    corners: dict[str, CornerRecord]
    speed: float | None = None
    description: str = ""
    vehicle: str = ""
    vehicle_source: str = ""
    vehicle_digest: str = ""
    virtual: bool = False
    metadata: dict[str, Any] = field(default_factory=dict)

    @property
    def dt(self) -> float:
        """Sample interval. [s]"""
        return float(self.time[1] - self.time[0])

    @property
    def sample_rate(self) -> float:
        """Sample rate. [Hz]"""
        return 1.0 / self.dt

    def road(self) -> NDArray[np.float64]:
        """Road displacement under the four wheels, shape (4, n_t), CORNERS order. [m]"""
        return np.stack([self.corners[c].road for c in CORNERS])

    def sprung_acc(self) -> NDArray[np.float64]:
        """Sprung-mass accelerations, shape (4, n_t), CORNERS order. [m/s^2]"""
        return np.stack([self.corners[c].sprung_acc for c in CORNERS])

    def forces(self) -> NDArray[np.float64]:
        """Suspension forces on the sprung masses (see :meth:`CornerRecord.force`), (4, n_t). [N]"""
        return np.stack([self.corners[c].force() for c in CORNERS])

    def sprung_masses(self) -> NDArray[np.float64]:
        """The rig's sprung masses, shape (4,), CORNERS order. [kg]"""
        return np.array([self.corners[c].sprung_mass for c in CORNERS])


# --------------------------------------------------------------------------------------------
# Writing


#: How :func:`write_rig` starts each corner file (:func:`check_overwritable` knows its own).
RECORD_COMMENT = "# ridecast rig record"


def check_overwritable(directory: str | Path) -> None:
    """Refuse (:class:`InputError`) a ``directory`` holding a rig.toml not marked
    ``virtual = true``, or without a rig.toml a corner file (``front_left.csv`` ...) that
    :func:`write_rig` did not write (its first line is :data:`RECORD_COMMENT`'s): its
    records may be measured ones, which nothing could restore."""
    meta = Path(directory) / "rig.toml"
    if not meta.is_file():
        for corner in CORNERS:
            path = Path(directory) / f"{corner}.csv"
            if not path.is_file():
                continue
            try:
                with open(path, encoding="utf-8-sig", errors="replace") as handle:
                    first = handle.readline()
            except OSError:
                first = ""
            if not first.startswith(RECORD_COMMENT):
                # A measured rig being put together, its rig.toml not yet written: its
                # corner files had been replaced without a word.
                raise InputError(
                    f"--out {directory}: holds {path.name}, not written by ridecast's virtual "
                    "rig (a measured record?); it would be overwritten: give another --out"
                )
        return
    try:
        virtual = tomllib.loads(meta.read_text(encoding="utf-8-sig")).get("virtual") is True
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
        virtual = False
    if not virtual:
        raise InputError(
            f"--out {directory}: holds a rig directory that is not a virtual rig's (its "
            "rig.toml has no 'virtual = true'); its records would be overwritten: give "
            "another --out"
        )


def write_rig(records: RigRecords, directory: str | Path) -> Path:
    """Write ``rig.toml`` and the four corner CSV files (SI units) into ``directory``.

    The directory is created if needed; existing rig files in it are overwritten. Values are
    written with 10 significant digits. Returns the directory path.
    """
    directory = Path(directory)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputError(
            f"--out {str(directory)!r}: cannot create the directory ({error})"
        ) from None
    lines = []
    if records.description:
        lines.append(f"description = {_toml_string(records.description)}")
    if records.vehicle:
        lines.append(f"vehicle = {_toml_string(records.vehicle)}")
    if records.vehicle_source:
        lines.append(f"vehicle_source = {_toml_string(records.vehicle_source)}")
    if records.vehicle_digest:
        lines.append(f"vehicle_digest = {_toml_string(records.vehicle_digest)}")
    if records.virtual:
        lines.append("virtual = true  # simulated by ridecast's virtual rig")
    if records.speed is not None:
        lines.append(f"speed = {float(records.speed)!r}  # m/s")
    lines.append(f"sample_rate = {float(records.sample_rate)!r}  # Hz")
    for corner in CORNERS:
        record = records.corners[corner]
        lines += ["", f"[corners.{corner}]", f"sprung_mass = {float(record.sprung_mass)!r}  # kg"]
        if record.unsprung_mass is not None:
            lines.append(f"unsprung_mass = {float(record.unsprung_mass)!r}  # kg")
        lines.append(f'file = "{corner}.csv"')
        if record.notes:
            lines.append(f"notes = {_toml_string(record.notes)}")
        lines.append(f"active = {'true' if record.active else 'false'}")
        lines += ["", f"[corners.{corner}.units]"]
        columns = [*REQUIRED_COLUMNS] + (
            ["suspension_force"] if record.suspension_force is not None else []
        )
        lines += [f'{column} = "{SI_UNITS[column]}"' for column in columns]
    (directory / "rig.toml").write_text("\n".join(lines) + "\n", encoding="utf-8")
    for corner in CORNERS:
        record = records.corners[corner]
        columns = {
            "time": records.time,
            "road": record.road,
            "sprung_acc": record.sprung_acc,
            "unsprung_acc": record.unsprung_acc,
            "travel": record.travel,
        }
        if record.suspension_force is not None:
            columns["suspension_force"] = record.suspension_force
        table = np.column_stack(list(columns.values()))
        units = ", ".join(f"{name} [{SI_UNITS[name]}]" for name in columns)
        with open(directory / f"{corner}.csv", "w", encoding="utf-8", newline="") as handle:
            handle.write(f"{RECORD_COMMENT}, corner {corner}: {units}\n")
            handle.write(",".join(columns) + "\n")
            np.savetxt(handle, table, fmt="%.10g", delimiter=",")
    return directory


def _toml_string(text: str) -> str:
    escaped = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return f'"{escaped}"'


# --------------------------------------------------------------------------------------------
# Reading and validation


def read_rig(directory: str | Path, resample: bool = False) -> RigRecords:
    """Read and validate a rig directory (see the module docstring for the format).

    Parameters
    ----------
    directory
        Path of the directory holding ``rig.toml`` and the four corner CSV files.
    resample
        If False (default) the time base must be uniform and shared by the four corners. If
        True, each corner is linearly interpolated onto one uniform grid spanning the time
        common to the four corners, at ``sample_rate`` from ``rig.toml`` or else the median
        sample rate of the files.

    Returns
    -------
    RigRecords
        In SI units; ``time`` from the first sample (the files' time of it in
        ``metadata["time_origin"]``).

    Raises
    ------
    InputError
        Listing every problem found, each naming the file, line and column.
    """
    directory = Path(directory)
    if not directory.is_dir():
        raise InputError(f"rig directory {str(directory)!r}: does not exist or is not a directory")
    meta_path = directory / "rig.toml"
    if not meta_path.is_file():
        raise InputError(f"{meta_path}: missing (a rig directory needs rig.toml)")
    try:
        meta = tomllib.loads(meta_path.read_text(encoding="utf-8-sig"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
        raise InputError(f"{meta_path}: not valid TOML ({error})") from None
    except OSError as error:
        raise InputError(f"{meta_path}: cannot read ({error.strerror or error})") from None
    problems: list[str] = []
    where = "rig.toml"
    for key in meta:
        if key not in _TOP_KEYS:
            problems.append(f"{where}: unknown key {key!r} (allowed: {', '.join(_TOP_KEYS)})")
    speed = _optional_positive(meta, "speed", where, problems)
    declared_rate = _optional_positive(meta, "sample_rate", where, problems)
    for key in ("description", "vehicle", "vehicle_source", "vehicle_digest"):
        if key in meta and not isinstance(meta[key], str):
            problems.append(f"{where}: {key} = {meta[key]!r}: must be a string")
    if "virtual" in meta and not isinstance(meta["virtual"], bool):
        problems.append(f"{where}: virtual = {meta['virtual']!r}: must be true or false")
    corner_tables = meta.get("corners")
    if not isinstance(corner_tables, dict):
        problems.append(f"{where}: missing [corners.<corner>] tables for {', '.join(CORNERS)}")
        raise InputError(problems)
    for name in corner_tables:
        if name not in CORNERS:
            problems.append(
                f"{where}: [corners.{name}]: unknown corner (allowed: {', '.join(CORNERS)})"
            )
    parsed: dict[str, tuple[dict[str, Any], dict[str, NDArray[np.float64]]]] = {}
    for corner in CORNERS:
        table = corner_tables.get(corner)
        if not isinstance(table, dict):
            problems.append(f"{where}: [corners.{corner}] missing: all four corners are required")
            continue
        settings = _corner_settings(corner, table, problems)
        if settings is None:
            continue
        path = directory / settings["file"]
        columns = _read_corner_csv(path, settings["units"], problems)
        if columns is not None:
            parsed[corner] = (settings, columns)
    if problems:
        raise InputError(_limit(problems))
    origin, time = _common_time_base(parsed, declared_rate, resample, problems)
    if problems:
        raise InputError(_limit(problems))
    corners = {}
    for corner in CORNERS:
        settings, columns = parsed[corner]
        if resample:
            columns = {
                name: np.interp(time, columns["time"] - origin, values)
                for name, values in columns.items()
            }
        corners[corner] = CornerRecord(
            corner=corner,
            sprung_mass=settings["sprung_mass"],
            unsprung_mass=settings["unsprung_mass"],
            road=_frozen(columns["road"]),
            sprung_acc=_frozen(columns["sprung_acc"]),
            unsprung_acc=_frozen(columns["unsprung_acc"]),
            travel=_frozen(columns["travel"]),
            suspension_force=(
                _frozen(columns["suspension_force"]) if "suspension_force" in columns else None
            ),
            notes=settings["notes"],
            active=settings["active"],
        )
    return RigRecords(
        time=_frozen(time),
        corners=corners,
        speed=speed,
        description=meta.get("description", ""),
        vehicle=meta.get("vehicle", ""),
        vehicle_source=meta.get("vehicle_source", ""),
        vehicle_digest=meta.get("vehicle_digest", ""),
        virtual=meta.get("virtual", False),
        metadata={
            "directory": str(directory),
            "resampled": resample,
            "time_origin": origin,
            "files": {c: str((directory / parsed[c][0]["file"]).resolve()) for c in CORNERS},
        },
    )


def _limit(problems: list[str]) -> list[str]:
    if len(problems) <= MAX_REPORTED_PROBLEMS:
        return problems
    extra = len(problems) - MAX_REPORTED_PROBLEMS
    return [*problems[:MAX_REPORTED_PROBLEMS], f"... and {extra} more problems"]


def _frozen(values: ArrayLike) -> NDArray[np.float64]:
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    return array


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _optional_positive(table: dict, key: str, where: str, problems: list[str]) -> float | None:
    if key not in table:
        return None
    value = table[key]
    if not (_is_number(value) and math.isfinite(value) and value > 0):
        problems.append(f"{where}: {key} = {value!r}: must be a finite number > 0")
        return None
    return float(value)


def _corner_settings(corner: str, table: dict, problems: list[str]) -> dict[str, Any] | None:
    where = f"rig.toml [corners.{corner}]"
    before = len(problems)
    for key in table:
        if key not in _CORNER_KEYS:
            problems.append(f"{where}: unknown key {key!r} (allowed: {', '.join(_CORNER_KEYS)})")
    if "sprung_mass" not in table:
        problems.append(f"{where}: sprung_mass missing (the rig's sprung mass [kg])")
    sprung = _optional_positive(table, "sprung_mass", where, problems)
    unsprung = _optional_positive(table, "unsprung_mass", where, problems)
    file_name = table.get("file", f"{corner}.csv")
    if not isinstance(file_name, str) or not file_name:
        problems.append(f"{where}: file = {file_name!r}: must be a file name")
    notes = table.get("notes", "")
    if not isinstance(notes, str):
        problems.append(f"{where}: notes = {notes!r}: must be a string")
    active = table.get("active", False)
    if not isinstance(active, bool):
        problems.append(f"{where}: active = {active!r}: must be true or false")
    units_table = table.get("units", {})
    units = {}  # the units rig.toml declares; the others are the header's or SI
    if not isinstance(units_table, dict):
        problems.append(f"{where}: units must be a table [corners.{corner}.units]")
        units_table = {}
    for column, unit in units_table.items():
        if column not in UNITS:
            problems.append(
                f"{where}.units: unknown column {column!r} (allowed: {', '.join(UNITS)})"
            )
        elif unit not in UNITS[column]:
            allowed = " or ".join(repr(u) for u in UNITS[column])
            problems.append(f"{where}.units: {column} = {unit!r}: must be {allowed}")
        else:
            units[column] = unit
    if len(problems) > before:
        return None
    return {
        "sprung_mass": sprung,
        "unsprung_mass": unsprung,
        "file": file_name,
        "notes": notes,
        "active": active,
        "units": units,
    }


def _header(
    cells: list[str], declared: dict[str, str], where: str, problems: list[str]
) -> tuple[list[str], dict[str, str]]:
    """The columns of a header line and their units: a column may name its unit
    (``travel [mm]``, :data:`HEADER_UNIT`), which must be one of :data:`UNITS` and agree with
    the unit rig.toml declares for it; columns without one take rig.toml's, or SI."""
    units = dict(SI_UNITS) | declared
    header = []
    for cell in cells:
        cell = cell.strip()
        match = HEADER_UNIT.match(cell)
        column = match["column"].lower() if match else cell.lower()
        if match is None or column not in UNITS:
            header.append(cell.lower())
            continue
        header.append(column)
        unit = match["unit"].replace("²", "^2")
        if unit not in UNITS[column]:
            allowed = " or ".join(repr(u) for u in UNITS[column])
            problems.append(f"{where}: column {cell!r}: unit {unit!r} must be {allowed}")
        elif column in declared and declared[column] != unit:
            problems.append(
                f"{where}: column {cell!r} says {unit!r}, rig.toml declares {column} = "
                f"{declared[column]!r} under [corners.<corner>.units]: which is it?"
            )
        else:
            units[column] = unit
    return header, units


def _read_corner_csv(
    path: Path, declared: dict[str, str], problems: list[str]
) -> dict[str, NDArray[np.float64]] | None:
    """Parse one corner file (``declared``: the units rig.toml gives its columns); append
    problems naming file, line and column."""
    name = path.name
    if not path.is_file():
        kind = "a directory, not a file" if path.is_dir() else "missing"  # it read "missing"
        problems.append(f"{name}: {kind} (expected in the rig directory)")
        return None
    before = len(problems)
    try:
        # utf-8-sig: a spreadsheet's byte-order mark is not part of the first column's name.
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as error:
        problems.append(f"{name}: not UTF-8 text ({error})")
        return None
    except OSError as error:
        problems.append(f"{name}: cannot read ({error.strerror or error})")
        return None
    header: list[str] | None = None
    header_line = 0
    rows: list[list[float]] = []
    row_lines: list[int] = []
    for number, row in enumerate(csv.reader(text.splitlines()), start=1):
        if not row or all(not cell.strip() for cell in row) or row[0].lstrip().startswith("#"):
            continue
        row = without_trailing_comma(row, header)  # as road files read it
        if header is None:
            header, units = _header(row, declared, f"{name} line {number}", problems)
            header_line = number
            hint = wrong_delimiter(header)
            if hint is not None:  # one line, not one per "missing" column
                problems.append(f"{name} line {number}: {hint}")
                return None
            for column in header:
                if column not in REQUIRED_COLUMNS + OPTIONAL_COLUMNS:
                    allowed = ", ".join(REQUIRED_COLUMNS + OPTIONAL_COLUMNS)
                    problems.append(
                        f"{name} line {number}: unknown column {column!r} (allowed: {allowed})"
                    )
            for column in REQUIRED_COLUMNS:
                if column not in header:
                    problems.append(f"{name} line {number}: column {column!r} missing")
            duplicates = sorted({c for c in header if header.count(c) > 1})
            if duplicates:
                problems.append(f"{name} line {number}: duplicate column(s) {duplicates}")
            if len(problems) > before:
                return None
            continue
        if len(row) != len(header):
            problems.append(
                f"{name} line {number}: {len(row)} values, the header (line {header_line}) "
                f"has {len(header)} columns"
            )
            continue
        values = []
        for column, cell in zip(header, row, strict=True):
            try:
                value = float(cell)
            except ValueError:
                problems.append(
                    f"{name} line {number}, column {column}: {cell.strip()!r} is not a number"
                )
                value = math.nan
            else:
                if not math.isfinite(value):
                    problems.append(
                        f"{name} line {number}, column {column}: value {cell.strip()!r} is not "
                        "finite (NaN or infinite; fill or cut the gap)"
                    )
            values.append(value)
        rows.append(values)
        row_lines.append(number)
        if len(problems) - before > MAX_REPORTED_PROBLEMS:
            break
    if header is None:
        problems.append(f"{name}: empty (no header line)")
        return None
    if len(rows) < 2:
        problems.append(f"{name}: {len(rows)} data line(s): at least 2 samples are needed")
    if len(problems) > before:
        return None
    table = np.array(rows)
    columns = {
        column: table[:, header.index(column)] * UNITS[column][units[column]] for column in header
    }
    time = columns["time"]
    steps = np.diff(time)
    bad = np.flatnonzero(steps <= 0)
    for index in bad[:5]:
        kind = "duplicate" if steps[index] == 0 else "decreasing (unsorted)"
        problems.append(
            f"{name} line {row_lines[index + 1]}, column time: {time[index + 1]:.10g} s is "
            f"{kind} after {time[index]:.10g} s on line {row_lines[index]}: time must "
            "strictly increase"
        )
    if len(bad) > 5:
        problems.append(f"{name}: ... {len(bad) - 5} more time steps that do not increase")
    if len(problems) > before:
        return None
    columns["_lines"] = np.array(row_lines, dtype=float)
    return columns


def _shares_time_base(time: NDArray[np.float64], reference: NDArray[np.float64]) -> bool:
    """Whether ``time`` is ``reference``'s time base: the same sample count and every sample
    within :data:`TIME_STEP_TOLERANCE` of ``time``'s median step."""
    step = float(np.median(np.diff(time)))
    return time.size == reference.size and (
        float(np.max(np.abs(time - reference))) <= TIME_STEP_TOLERANCE * step
    )


def _reference_corner(times: dict[str, NDArray[np.float64]]) -> str:
    """The corner whose time base most corners share (:func:`_shares_time_base`; first in
    CORNERS order on a tie): the time base the others are compared with, so that one short,
    long, slow or shifted file is the one named in the error, not the other three (a count
    alone had made a front_left at 100 Hz, of as many samples, the reference, and named the
    other three)."""
    return max(
        times, key=lambda c: sum(_shares_time_base(times[c], other) for other in times.values())
    )


#: Largest step, in steps of the resampled rate, that ``resample`` interpolates across
#: (a jittery logger's steps stay well below; a gap of missing samples does not).
RESAMPLE_GAP = 2.0

#: ``resample`` to a rate this much (relative) below the files' own is refused: linear
#: interpolation is no anti-aliasing filter; so is one this much above a file's own (linear
#: interpolation up smooths the content near that file's Nyquist frequency).
RESAMPLE_RATE_TOLERANCE = 0.05


def _common_time_base(
    parsed: dict[str, tuple[dict[str, Any], dict[str, NDArray[np.float64]]]],
    declared_rate: float | None,
    resample: bool,
    problems: list[str],
) -> tuple[float, NDArray[np.float64]]:
    """One uniform time base for the four corners (checked, or made by resampling): the
    files' time of its first sample [s] and the sample times from there, ``arange(n) * dt``.

    Relative, not the files' own times: a clock's absolute time (a Unix timestamp, 1.7e9 s)
    holds a 5 ms step only to 2e-7 s (the spacing of doubles there), too unevenly for
    ``scipy.signal.lsim``, and costs the splines of the rates and integrals digits."""
    for _, columns in parsed.values():
        columns.pop("_lines", None)
    if resample:
        start = max(columns["time"][0] for _, columns in parsed.values())
        stop = min(columns["time"][-1] for _, columns in parsed.values())
        if declared_rate is not None:
            rate = declared_rate
        else:
            rate = float(
                np.median([1.0 / np.median(np.diff(c["time"])) for _, c in parsed.values()])
            )
        if not stop > start:
            problems.append(
                "resample: the four corners' time spans do not overlap "
                f"(latest start {start:g} s, earliest end {stop:g} s)"
            )
            return start, np.zeros(0)
        for settings, columns in parsed.values():
            steps = np.diff(columns["time"])
            file_rate = 1.0 / float(np.median(steps)) if steps.size else rate
            if file_rate < rate / (1.0 + RESAMPLE_RATE_TOLERANCE):
                # Before the gap test: a file's regular step is no gap (a 100 Hz corner among
                # 200 Hz ones had been told of "a gap of 0.01 s" by round-off).
                problems.append(
                    f"{settings['file']}, column time: sampled at {file_rate:.6g} Hz, below the "
                    f"common {rate:g} Hz: linear interpolation up to it would smooth the wheel "
                    "hop (bring the corners to one rate with an interpolating filter first)"
                )
                continue
            if steps.size and steps.max() > RESAMPLE_GAP / rate * (1.0 + 1e-6):
                index = int(np.argmax(steps))
                problems.append(
                    f"{settings['file']}, column time: a gap of {steps[index]:.6g} s after "
                    f"t = {columns['time'][index]:.6g} s, more than {RESAMPLE_GAP:g} steps at "
                    f"{rate:g} Hz: resampling would invent the data across it (cut the record "
                    "there)"
                )
            if file_rate > (1.0 + RESAMPLE_RATE_TOLERANCE) * rate:
                # Without a declared rate the common one is the files' median: there is no
                # rig.toml value to declare otherwise (it had been named, "above rig.toml
                # sample_rate = 200 Hz ... (declare the files' rate)", for a rig.toml without
                # one, and declaring the fast file's rate refuses the other corners).
                common, hint = (
                    (f"rig.toml sample_rate = {rate:g} Hz", "declare the files' rate")
                    if declared_rate is not None
                    else (
                        f"the common {rate:g} Hz (the median of the files' rates; rig.toml "
                        "declares none)",
                        "bring the corners to one rate with an anti-aliasing filter first",
                    )
                )
                problems.append(
                    f"{settings['file']}, column time: sampled at {file_rate:.6g} Hz, above "
                    f"{common}: resampling down without an anti-aliasing filter would alias "
                    f"the wheel hop ({hint})"
                )
        n = math.floor((stop - start) * rate * (1 + 1e-9)) + 1
        if n < 2:
            problems.append(f"resample: the common span {stop - start:g} s holds < 2 samples")
        return start, np.arange(n) / rate
    uniform = []
    for corner in CORNERS:
        time = parsed[corner][1]["time"]
        name = parsed[corner][0]["file"]
        median, index = uneven_step(time)
        if index is not None:
            step = time[index + 1] - time[index]
            problems.append(
                f"{name}, column time: step {step:.6g} s after t = {time[index]:.6g} s "
                f"(sample {index + 2}) differs from the median step {median:.6g} s by more than "
                f"{TIME_STEP_TOLERANCE:.1%}: the time base must be uniform (or read with "
                "resample=True / --resample)"
            )
            continue
        if declared_rate is not None and abs(1.0 / median - declared_rate) > (
            TIME_STEP_TOLERANCE * declared_rate
        ):
            ratio = declared_rate * median  # 1000: time in ms read as s; 0.001: s as ms
            hint = next(
                (
                    text
                    for factor, text in (
                        (
                            1e3,
                            ' (is the time in ms? declare time = "ms" under [corners.'
                            f"{corner}.units])",
                        ),
                        (1e-3, " (is the time in s, declared as ms?)"),
                    )
                    if abs(ratio / factor - 1.0) <= 0.01
                ),
                "",
            )
            problems.append(
                f"{name}, column time: sample rate {1.0 / median:.6g} Hz differs from "
                f"rig.toml sample_rate = {declared_rate:g} Hz{hint}"
            )
        uniform.append(corner)
    if not uniform:
        return 0.0, parsed[CORNERS[0]][1]["time"]
    reference_corner = _reference_corner({c: parsed[c][1]["time"] for c in uniform})
    reference = parsed[reference_corner][1]["time"]
    for corner in uniform:
        time = parsed[corner][1]["time"]
        name = parsed[corner][0]["file"]
        if _shares_time_base(time, reference):
            continue
        if time.size != reference.size:
            problems.append(
                f"{name}: {time.size} samples, {parsed[reference_corner][0]['file']} has "
                f"{reference.size}: the four corners must share one time base (or use resample)"
            )
        else:
            index = int(np.argmax(np.abs(time - reference)))
            problems.append(
                f"{name}, column time: sample {index + 1} at {time[index]:.6g} s, "
                f"{parsed[reference_corner][0]['file']} has {reference[index]:.6g} s: the four "
                "corners must share one time base (or use resample)"
            )
    if problems:
        return 0.0, reference
    n = reference.size
    # Uniform grid from the first sample and the mean step (removes CSV rounding).
    step = (reference[-1] - reference[0]) / (n - 1)
    return float(reference[0]), np.arange(n) * step


# --------------------------------------------------------------------------------------------
# Virtual rig


def _lsim(
    state_space: Any,
    time: NDArray[np.float64],
    inputs: NDArray[np.float64],
    x0: NDArray[np.float64] | None = None,
    n_road: int = 0,
) -> NDArray[np.float64]:
    """Outputs (n_outputs, n_t) of ``x' = A x + B u, y = C x + D u`` from ``x0`` (default
    rest), inputs linear between samples (first-order hold, exactly discretised:
    :func:`ridecast.simulate.lsim_foh`), the first ``n_road`` inputs road displacements
    followed by their velocities (:func:`ridecast.simulate.road_rates`). ``time`` must be
    uniform."""
    from ridecast.simulate import lsim_foh, road_rates

    dt = float(time[1] - time[0])
    ss = state_space
    u = np.asarray(inputs, dtype=float)
    outputs = lsim_foh(ss.A, ss.B, ss.C, ss.D, u, dt, x0, rates=road_rates(n_road))
    return np.asarray(outputs, dtype=float).reshape(len(ss.outputs), time.size)


def simulate_model(
    model: Any,
    time: NDArray[np.float64],
    road: NDArray[np.float64],
    velocity: NDArray[np.float64],
    controller: Any = None,
    actuator_forces: NDArray[np.float64] | None = None,
    lateral: NDArray[np.float64] | None = None,
    lateral_velocity: NDArray[np.float64] | None = None,
) -> dict[str, NDArray[np.float64]]:
    """Channels of ``model`` driven by the four wheel inputs, from the quasi-static start.

    Parameters
    ----------
    model : a :class:`ridecast.models.LinearModel` (its ``wheel_input_weights`` pick its inputs
        from the four wheels).
    time : (n_t,) uniform. [s]
    road, velocity : (4, n_t) wheel inputs, CORNERS order. [m], [m/s]
    controller : None, or a control law / {corner: law} for
        :func:`ridecast.control.run_controlled` (adds ``<corner>_actuator_force`` [N]).
    actuator_forces : (n_actuators, n_t) open-loop actuator forces (no controller). [N]
    lateral, lateral_velocity : (4, n_t) lateral wheel inputs for the 14-DOF model (default
        zero). [m], [m/s]
    """
    from ridecast.models import check_model

    if lateral is None:
        lateral = np.zeros_like(road)
        lateral_velocity = np.zeros_like(road)
    elif lateral_velocity is None:
        lateral_velocity = road_velocity(time, lateral)
    weights = check_model(model).wheel_input_weights
    is_lateral = np.array([name.endswith("_road_lateral") for name in model.road_inputs])
    u = np.where(is_lateral[:, None], weights @ lateral, weights @ road)
    du = np.where(is_lateral[:, None], weights @ lateral_velocity, weights @ velocity)
    x0 = static_state(model, u[:, 0])
    if controller is not None:
        from ridecast import control
        from ridecast.road import WheelInputs

        inputs = WheelInputs(
            time=time,
            vertical=road,
            vertical_velocity=velocity,
            lateral=lateral,
            lateral_velocity=lateral_velocity,
        )
        # x0: as the passive route. The static state depends on K and K_u only, so it holds
        # for the controlled model too (a semi-active law only removes passive damping).
        run = control.run_controlled(model, None, inputs, controller, initial_state=x0)
        return {name: run.values[i, 0] for i, name in enumerate(run.channels)}
    if actuator_forces is not None:
        ss = model.state_space(actuators=True)
        inputs = np.vstack([u, du, actuator_forces])
    else:
        ss = model.state_space()
        inputs = np.vstack([u, du])
    return dict(zip(ss.outputs, _lsim(ss, time, inputs, x0, n_road=u.shape[0]), strict=True))


def block_model(parts: dict[str, Any]) -> Any:
    """Several independent models as one block-diagonal model (names ``"<prefix>:<name>"``).

    Used to run a nonlinear controlled simulation of several models in one batched RK4
    integration (:mod:`ridecast.control`), e.g. the full car and the four quarter cars of a
    rig: the dynamics are exactly those of the separate models (no coupling terms).
    """
    from scipy.linalg import block_diag

    from ridecast.models import LinearModel, Output, check_model

    def rename(prefix: str, coefficients: dict) -> dict:
        return {f"{prefix}:{k}": v for k, v in coefficients.items()}

    models = [check_model(model) for model in parts.values()]
    outputs = {}
    for prefix, model in parts.items():
        for name, spec in model.outputs.items():
            outputs[f"{prefix}:{name}"] = Output(
                displacement=rename(prefix, spec.displacement),
                velocity=rename(prefix, spec.velocity),
                acceleration=rename(prefix, spec.acceleration),
                road=rename(prefix, spec.road),
                road_velocity=rename(prefix, spec.road_velocity),
            )
    described = (
        prefix if prefix == m.name else f"{m.name} {prefix}" for prefix, m in parts.items()
    )
    return LinearModel(
        name=f"the block of {', '.join(described)}",
        vehicle=models[0].vehicle,
        dofs=[f"{p}:{d}" for p, m in parts.items() for d in m.dofs],
        mass_matrix=block_diag(*(m.mass_matrix for m in models)),
        damping_matrix=block_diag(*(m.damping_matrix for m in models)),
        stiffness_matrix=block_diag(*(m.stiffness_matrix for m in models)),
        road_inputs=[f"{p}:{u}" for p, m in parts.items() for u in m.road_inputs],
        input_stiffness_matrix=block_diag(*(m.input_stiffness_matrix for m in models)),
        input_damping_matrix=block_diag(*(m.input_damping_matrix for m in models)),
        actuators=[f"{p}:{a}" for p, m in parts.items() for a in m.actuators],
        actuator_matrix=block_diag(*(m.actuator_matrix for m in models)),
        corners=[f"{p}:{c}" for p, m in parts.items() for c in m.corners],
        wheel_input_weights=np.vstack([m.wheel_input_weights for m in models]),
        outputs=outputs,
        static_tire_loads={
            f"{p}:{c}": v for p, m in parts.items() for c, v in m.static_tire_loads.items()
        },
        sprung_mass=float(sum(m.sprung_mass for m in models)),
    )


def simulate_models(
    parts: dict[str, Any],
    time: NDArray[np.float64],
    road: NDArray[np.float64],
    velocity: NDArray[np.float64],
    controller: Any = None,
    lateral: NDArray[np.float64] | None = None,
    lateral_velocity: NDArray[np.float64] | None = None,
) -> dict[str, dict[str, NDArray[np.float64]]]:
    """:func:`simulate_model` for several models on the same wheel inputs: prefix -> channels.

    Under one local active law (skyhook, groundhook, hybrid, passive; any actuator limits)
    the models run as one :func:`block_model` in a single controlled simulation; otherwise
    one by one. Results are the same either way (independent models, same integrator).
    """
    from ridecast.control.laws import LocalActiveLaw

    if controller is None or not isinstance(controller, LocalActiveLaw) or len(parts) == 1:
        return {
            prefix: simulate_model(
                model,
                time,
                road,
                velocity,
                controller=controller,
                lateral=lateral,
                lateral_velocity=lateral_velocity,
            )
            for prefix, model in parts.items()
        }
    channels = simulate_model(
        block_model(parts),
        time,
        road,
        velocity,
        controller=controller,
        lateral=lateral,
        lateral_velocity=lateral_velocity,
    )
    out: dict[str, dict[str, NDArray[np.float64]]] = {prefix: {} for prefix in parts}
    for name, values in channels.items():
        prefix, _, channel = name.partition(":")
        out[prefix][channel] = values
    return out


def road_velocity(time: ArrayLike, road: ArrayLike) -> NDArray[np.float64]:
    """Road (shaker) velocity from the sampled road (:func:`ridecast.road.spline_rate`); it
    drives the tyre damper. [m/s]"""
    from ridecast.road import spline_rate

    return spline_rate(time, road)


def quarter_car_response(
    vehicle: Vehicle,
    corner: str,
    time: ArrayLike,
    road: ArrayLike,
    *,
    sprung_mass: float | None = None,
    road_velocity_values: ArrayLike | None = None,
    controller: Any = None,
) -> dict[str, NDArray[np.float64]]:
    """Simulate one independent quarter car and return its rig channels.

    Parameters
    ----------
    vehicle, corner
        The corner's suspension, tyre and unsprung mass come from ``vehicle``.
    time
        Uniform sample times, shape (n_t,). [s]
    road
        Road displacement under the tyre, shape (n_t,). [m]
    sprung_mass
        Default: the equivalent corner mass (Wu 2020, Eqs. 25-28). [kg]
    road_velocity_values
        Road velocity [m/s]; default :func:`road_velocity` of ``road``.
    controller
        None for a passive corner; else a control law (``ridecast.control``) acting through
        the corner's actuator.

    Returns
    -------
    dict
        ``sprung_acc``, ``unsprung_acc`` [m/s^2], ``travel`` [m], ``suspension_force`` [N]
        (= sprung mass x sprung acceleration: the suspension is the only dynamic force on a
        quarter car's sprung mass), ``actuator_force`` [N] (zeros when passive). The run
        starts at rest in the quasi-static position on the road at t = 0.
    """
    from ridecast.models import quarter_car

    time = np.asarray(time, dtype=float)
    road = np.asarray(road, dtype=float)
    model = quarter_car(vehicle, corner, sprung_mass=sprung_mass)
    velocity = (
        road_velocity(time, road)
        if road_velocity_values is None
        else np.asarray(road_velocity_values, dtype=float)
    )
    full_road = np.zeros((4, time.size))
    full_velocity = np.zeros((4, time.size))
    full_road[CORNERS.index(corner)] = road
    full_velocity[CORNERS.index(corner)] = velocity
    channels = simulate_model(model, time, full_road, full_velocity, controller=controller)
    return _rig_channels(model, corner, channels)


def _rig_channels(model: Any, corner: str, channels: dict) -> dict[str, NDArray[np.float64]]:
    """The rig's measured channels from a quarter car's model channels."""
    sprung_acc = channels["heave_acc"]
    return {
        "sprung_acc": sprung_acc,
        "unsprung_acc": channels[f"{corner}_wheel_acc"],
        "travel": channels[f"{corner}_travel"],
        "suspension_force": model.sprung_mass * sprung_acc,
        "actuator_force": channels.get(f"{corner}_actuator_force", np.zeros_like(sprung_acc)),
    }


def virtual_rig(
    vehicle: Vehicle,
    time: ArrayLike,
    road: ArrayLike,
    *,
    road_velocity_values: ArrayLike | None = None,
    speed: float | None = None,
    controller: Any = None,
    controllers: dict[str, Any] | None = None,
    noise: float = 0.0,
    seed: int | np.random.Generator | None = None,
    description: str = "",
    extra_models: dict[str, Any] | None = None,
    lateral: NDArray[np.float64] | None = None,
    lateral_velocity: NDArray[np.float64] | None = None,
) -> RigRecords | tuple[RigRecords, dict[str, dict[str, NDArray[np.float64]]]]:
    """Simulate the four corners of ``vehicle`` as independent quarter cars on a rig.

    Each corner is :func:`ridecast.models.quarter_car` with the equivalent corner mass (Wu
    2020, Eqs. 25-28: the lever rule) as its sprung mass, its own unsprung mass, suspension
    and tyre, driven by the road displacement that corner's wheel sees on the full vehicle
    (``road[i]``: the wheel inputs carry the front/rear delay wheelbase / speed and the left
    and right tracks). This is the paper's "after decoupling" quarter car (Wu 2020,
    Section 3, Table 2).

    Parameters
    ----------
    vehicle
        The vehicle whose corners are tested.
    time
        Uniform sample times, shape (n_t,), at least 2. [s]
    road
        Wheel inputs, shape (4, n_t), CORNERS order. [m]
    road_velocity_values
        Their velocities (4, n_t) [m/s]; default :func:`road_velocity` of ``road``.
    speed
        Road speed the inputs stand for (stored as metadata). [m/s]
    controller, controllers
        One controller for every corner, or a dict corner -> controller (None: passive).
    noise
        Measurement noise: Gaussian, standard deviation ``noise`` x the RMS of each measured
        channel (``sprung_acc``, ``unsprung_acc``, ``travel``, ``suspension_force``; the
        shaker displacement ``road`` is the commanded input and is kept exact). [-]
    seed
        Seed or numpy Generator for the noise (None: :data:`ridecast.names.DEFAULT_SEED`).
    description
        Free text stored in ``rig.toml``.
    extra_models, lateral, lateral_velocity
        Other models (prefix -> :class:`ridecast.models.LinearModel`, e.g. the full car)
        to simulate on the same inputs under the same controller -- in one integration with
        the quarter cars when the law allows (:func:`simulate_models`) -- and their lateral
        wheel inputs (the quarter cars have none).

    Returns
    -------
    RigRecords, or (RigRecords, {prefix: channels}) with ``extra_models``.
    """
    for name, value in (("time", time), ("road", road)):
        if hasattr(value, "vertical"):  # WheelInputs: float() had raised a TypeError
            raise InputError(
                f"{name}: a {type(value).__name__}, not an array; for wheel inputs call "
                "ridecast.rig.virtual_rig_from_inputs(vehicle, inputs)"
            )
    time = real_array(time, "time", "sample times [s]")
    road = real_array(road, "road", "wheel inputs [m]")
    if time.ndim != 1 or time.size < 2:
        raise InputError(f"time: shape {time.shape} must be (n_t,) with n_t >= 2")
    steps = np.diff(time)
    if np.any(steps <= 0) or np.ptp(steps) > TIME_STEP_TOLERANCE * np.median(steps):
        raise InputError("time: must be uniformly spaced and strictly increasing")
    if road.shape != (4, time.size):
        raise InputError(f"road: shape {road.shape} must be (4, {time.size}) (CORNERS order)")
    if not np.all(np.isfinite(road)):
        raise InputError("road: contains NaN or infinite values")
    _check_noise(noise)
    velocities = (
        road_velocity(time, road)
        if road_velocity_values is None
        else np.asarray(road_velocity_values, dtype=float)
    )
    if controllers is None:
        controllers = {corner: controller for corner in CORNERS}
    from ridecast.control.laws import active_laws

    # A passive "law" is a passive corner: tested passive, so marked active = false.
    laws = active_laws(controllers) or {}
    controllers = {corner: laws.get(corner) for corner in CORNERS}
    from ridecast.road.generate import random_generator

    rng = random_generator(seed)
    from ridecast.models import corner_masses, quarter_car

    masses = corner_masses(vehicle)
    quarters = {corner: quarter_car(vehicle, corner) for corner in CORNERS}
    laws = [controllers.get(corner) for corner in CORNERS]
    extra = dict(extra_models or {})
    if all(law is laws[0] for law in laws):
        runs = simulate_models(
            {**quarters, **extra},
            time,
            road,
            velocities,
            controller=laws[0],
            lateral=lateral,
            lateral_velocity=lateral_velocity,
        )
    else:
        runs = {
            corner: simulate_model(
                quarters[corner], time, road, velocities, controller=controllers.get(corner)
            )
            for corner in CORNERS
        }
        # The other models run the same per-corner laws ({corner: law}; unnamed corners
        # passive), not passive: they must see what the rig's corners saw.
        per_corner = {c: law for c, law in zip(CORNERS, laws, strict=True) if law is not None}
        runs.update(
            {
                prefix: simulate_model(
                    model,
                    time,
                    road,
                    velocities,
                    controller=per_corner or None,
                    lateral=lateral,
                    lateral_velocity=lateral_velocity,
                )
                for prefix, model in extra.items()
            }
        )
    corners = {}
    for index, corner in enumerate(CORNERS):
        channels = _rig_channels(quarters[corner], corner, runs[corner])
        measured = {name: _frozen(channels[name]) for name in MEASURED_CHANNELS}
        notes = "virtual rig (ridecast): independent quarter car, sprung mass = corner mass"
        notes += f" (Wu 2020, Eqs. 25-28); {NOISE_FREE}"
        if controllers.get(corner) is not None:
            notes += f"; controller {getattr(controllers[corner], 'name', controllers[corner])!s}"
        corners[corner] = CornerRecord(
            corner=corner,
            sprung_mass=float(masses[corner]),
            unsprung_mass=float(vehicle.corners[corner].unsprung_mass),
            road=_frozen(road[index]),
            notes=notes,
            active=controllers.get(corner) is not None,
            **measured,
        )
    records = RigRecords(
        time=_frozen(time),
        corners=corners,
        speed=None if speed is None else float(speed),
        description=description,
        vehicle=vehicle.name,
        vehicle_source=vehicle.source or "unknown (built in Python)",
        vehicle_digest=vehicle.digest,
        virtual=True,
    )
    if noise > 0:
        records = add_measurement_noise(records, noise, rng)
    if extra_models is not None:
        return records, {prefix: runs[prefix] for prefix in extra}
    return records


#: The channels a rig measures (the shaker displacement ``road`` is commanded, kept exact).
MEASURED_CHANNELS = ("sprung_acc", "unsprung_acc", "travel", "suspension_force")
#: A virtual rig's note for records without measurement noise.
NOISE_FREE = "noise-free"

#: Largest relative measurement noise a rig takes (standard deviation / the channel's RMS)
#: [-]: more noise than signal is no rig record, and 2 is 2 % typed as a percentage (200 %
#: noise had been written without a word). The case study's limit too.
MAX_NOISE = 1.0


def _check_noise(noise: Any) -> None:
    """Refuse a ``noise`` that is not a finite number in [0, :data:`MAX_NOISE`]."""
    if _is_number(noise) and math.isfinite(noise) and 0 <= noise <= MAX_NOISE:
        return
    hint = ""
    if _is_number(noise) and MAX_NOISE < noise <= 100:
        hint = f"; a percentage? {noise:g} % is {noise / 100:g}"
    raise InputError(
        f"noise = {noise!r}: must be a finite number in [0, {MAX_NOISE:g}] (relative RMS: "
        f"standard deviation / the channel's RMS{hint})"
    )


def add_measurement_noise(
    records: RigRecords, noise: float, seed: int | np.random.Generator | None = None
) -> RigRecords:
    """``records`` with Gaussian measurement noise added: standard deviation ``noise`` x the
    RMS of each measured channel (:data:`MEASURED_CHANNELS`, ``suspension_force`` where
    measured), drawn corner by corner (CORNERS order) and channel by channel from ``seed``
    (None: :data:`ridecast.names.DEFAULT_SEED`); the road is kept exact. What
    :func:`virtual_rig` does with its ``noise``, for records simulated or measured once and
    read at several noise levels. [-]"""
    _check_noise(noise)
    from ridecast.road.generate import random_generator

    rng = random_generator(seed)
    corners = {}
    for corner in CORNERS:
        record = records.corners[corner]
        noisy = {}
        for name in MEASURED_CHANNELS:
            values = getattr(record, name)
            if values is None:
                continue
            scale = noise * float(np.sqrt(np.mean(values**2)))
            noisy[name] = _frozen(values + rng.normal(0.0, scale, size=values.shape))
        said = f"Gaussian noise {noise:g} x RMS per channel"
        if NOISE_FREE in record.notes:
            notes = record.notes.replace(NOISE_FREE, said)
        else:
            notes = f"{record.notes}; {said} added" if record.notes else f"{said} added"
        corners[corner] = replace(record, notes=notes, **noisy)
    return replace(records, corners=corners)


def records_summary(records: RigRecords) -> dict[str, Any]:
    """A JSON-ready summary: per corner sprung mass, max |sprung_acc| and its std. [SI]"""
    out: dict[str, Any] = {
        "sample_rate": records.sample_rate,
        "duration": float(records.time[-1] - records.time[0]),
        "speed": records.speed,
        "corners": {},
    }
    for corner in CORNERS:
        record = records.corners[corner]
        out["corners"][corner] = {
            "sprung_mass": record.sprung_mass,
            "sprung_acc_max": float(np.max(np.abs(record.sprung_acc))),
            "sprung_acc_std": float(np.std(record.sprung_acc)),
            "travel_max": float(np.max(np.abs(record.travel))),
        }
    return out


# --------------------------------------------------------------------------------------------
# Road inputs for a virtual rig

#: Default sample interval of a virtual rig. [s]
DEFAULT_DT = RIG_SAMPLE_INTERVAL


def virtual_rig_from_inputs(vehicle: Vehicle, inputs: Any, **options: Any) -> RigRecords:
    """:func:`virtual_rig` on :class:`ridecast.road.WheelInputs` (one road, not a batch)
    made for ``vehicle``'s wheelbase (the forecast's reference drives the full car on them)."""
    vertical = np.asarray(inputs.vertical, dtype=float)
    if vertical.ndim != 2:
        raise InputError(
            "wheel inputs: a batch of roads; give one realisation (the wheel inputs of "
            "profile.realization(i))"
        )
    made_for = getattr(inputs, "wheelbase", None)
    if made_for is not None and abs(made_for - vehicle.wheelbase) > WHEELBASE_TOLERANCE:
        raise InputError(
            f"wheel inputs: made for a wheelbase of {made_for:g} m, but vehicle "
            f"{vehicle.name!r} has {vehicle.wheelbase:g} m: make them with "
            "ridecast.road.wheel_inputs(profile, vehicle, ...)"
        )
    return virtual_rig(
        vehicle,
        inputs.time,
        vertical,
        road_velocity_values=inputs.vertical_velocity,
        speed=options.pop("speed", getattr(inputs, "speed", None)),
        **options,
    )
