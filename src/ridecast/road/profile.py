"""A road as two wheel tracks sampled along the distance travelled, and its CSV file.

Array convention: ``distance`` has shape (n_points,). Each track (``left``, ``right`` and the
optional lateral tracks) has shape (n_points,) for one road, or (n_realizations, n_points)
for a batch of random realisations of the same road (the leading axis is the realisation).
Left and right are the vehicle's left and right wheel tracks (ISO 8855: y to the left).
Vertical values are heights, z up [m]; lateral values are displacements, y to the left [m].

Road file (CSV, UTF-8)::

    # comment lines start with '#', blank lines are skipped
    distance,left,right[,left_lateral,right_lateral]
    0.0,0.0,0.0
    0.05,0.00012,-0.00003
    ...

Distance in metres, strictly increasing; heights and lateral displacements in metres.
Columns may come in any order; names are matched ignoring case and surrounding spaces. A
column may name its unit, ``left [mm]`` or ``distance (m)``: one of :data:`FILE_UNITS`,
converted to metres on reading.
"""

from __future__ import annotations

import csv
import math
import numbers
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ridecast.errors import InputError
from ridecast.files import HEADER_UNIT, without_trailing_comma, wrong_delimiter
from ridecast.road.spectrum import as_float

REQUIRED_COLUMNS = ("distance", "left", "right")
LATERAL_COLUMNS = ("left_lateral", "right_lateral")

#: Units a road file's header may give a column (``left [mm]``), in metres per unit.
FILE_UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2}

#: At most this many problems are listed for one bad file.
MAX_REPORTED_PROBLEMS = 20

#: A profile is uniformly sampled when each distance lies within this fraction of a step of
#: the uniform grid (:attr:`RoadProfile.spacing`), plus the rounding of distances written to
#: fewer decimals (:data:`ROUNDING_SHARE`). [-]
SPACING_TOLERANCE = 0.01

#: Distances that are all whole multiples of a decimal unit u (1 mm: 3 decimals in metres) no
#: larger than this share of a step are taken as rounded to it: each may lie a further u / 2
#: off the grid (1 mm on steps of 1 inch, 25.4 mm, is 2 % of a step; a missing sample, half
#: a step or more, is still not uniform). [-]
ROUNDING_SHARE = 0.1


def _as_track(name: str, values: ArrayLike | None, n_points: int) -> NDArray[np.float64] | None:
    if values is None:
        return None
    try:
        array = np.array(values, dtype=float)
    except (TypeError, ValueError) as error:
        raise InputError(f"{name}: not an array of numbers ({error})") from None
    if array.ndim not in (1, 2) or array.shape[-1] != n_points:
        raise InputError(
            f"{name}: shape {array.shape} must be ({n_points},) or "
            f"(n_realizations, {n_points}), matching distance"
        )
    if not np.all(np.isfinite(array)):
        index = tuple(int(i) for i in np.unravel_index(np.argmax(~np.isfinite(array)), array.shape))
        where = index[0] if len(index) == 1 else index
        raise InputError(f"{name}: value {float(array[index])} at index {where} is not finite")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class RoadProfile:
    """Left and right wheel tracks of a road, sampled at increasing distances.

    Parameters
    ----------
    distance
        Distance along the road, strictly increasing, at least 2 points. [m]
    left, right
        Heights of the left and right wheel tracks, shape (n_points,) or
        (n_realizations, n_points). [m]
    left_lateral, right_lateral
        Optional lateral displacement of each track (both or neither), same shape. [m]
    track_width
        Lateral distance of the tracks the profile was made for, if known (information
        only). [m]
    description
        Free text: how the profile was made.

    The arrays are copied and made read-only.
    """

    distance: NDArray[np.float64]
    left: NDArray[np.float64]
    right: NDArray[np.float64]
    left_lateral: NDArray[np.float64] | None = None
    right_lateral: NDArray[np.float64] | None = None
    track_width: float | None = None
    description: str = field(default="")

    def __post_init__(self) -> None:
        try:
            distance = np.array(self.distance, dtype=float)
        except (TypeError, ValueError) as error:
            raise InputError(f"distance: not an array of numbers ({error})") from None
        if distance.ndim != 1 or distance.size < 2:
            raise InputError(f"distance: shape {distance.shape} must be (n_points,), n_points >= 2")
        if not np.all(np.isfinite(distance)):
            raise InputError("distance: every value must be finite [m]")
        steps = np.diff(distance)
        if np.any(steps <= 0.0):
            i = int(np.argmax(steps <= 0.0))
            raise InputError(
                f"distance: must be strictly increasing; distance[{i + 1}] = "
                f"{float(distance[i + 1])} follows distance[{i}] = {float(distance[i])} [m]"
            )
        distance.setflags(write=False)
        object.__setattr__(self, "distance", distance)
        n_points = distance.size
        left = _as_track("left", self.left, n_points)
        right = _as_track("right", self.right, n_points)
        if left is None or right is None:
            raise InputError("left and right tracks are both required")
        if left.shape != right.shape:
            raise InputError(f"left {left.shape} and right {right.shape} must have the same shape")
        object.__setattr__(self, "left", left)
        object.__setattr__(self, "right", right)
        if (self.left_lateral is None) != (self.right_lateral is None):
            raise InputError("left_lateral and right_lateral: give both or neither")
        for name in LATERAL_COLUMNS:
            track = _as_track(name, getattr(self, name), n_points)
            if track is not None and track.shape != left.shape:
                raise InputError(f"{name} {track.shape} must have the shape of left {left.shape}")
            object.__setattr__(self, name, track)
        if self.track_width is not None:
            width = as_float("track_width", self.track_width, "m")
            if not math.isfinite(width) or width <= 0.0:
                raise InputError(f"track_width = {self.track_width!r}: must be positive [m]")
            object.__setattr__(self, "track_width", width)

    @property
    def n_points(self) -> int:
        """Number of samples along the road."""
        return int(self.distance.size)

    @property
    def length(self) -> float:
        """Distance from the first to the last sample. [m]"""
        return float(self.distance[-1] - self.distance[0])

    @property
    def n_realizations(self) -> int | None:
        """Number of realisations of a batch, or None for a single road."""
        return None if self.left.ndim == 1 else int(self.left.shape[0])

    @property
    def has_lateral(self) -> bool:
        """Whether lateral tracks are present."""
        return self.left_lateral is not None

    @property
    def spacing(self) -> float | None:
        """The sample spacing if it is uniform, else None. [m]

        Uniform: every distance within :data:`SPACING_TOLERANCE` of a step of the uniform
        grid from the first distance to the last, plus half the decimal unit the distances
        are rounded to when that unit is at most :data:`ROUNDING_SHARE` of a step (a file's
        distances rounded to its decimals are: 1 mm on steps of 1/15 m is 0.75 % of a step,
        on steps of 1 inch 2 %, which the 1 % alone had refused).
        """
        step = self.length / (self.n_points - 1)
        grid = self.distance[0] + step * np.arange(self.n_points)
        tolerance = SPACING_TOLERANCE * step + _rounding(self.distance, ROUNDING_SHARE * step)
        if np.max(np.abs(self.distance - grid)) <= tolerance:
            return float(step)
        return None

    def realization(self, index: int) -> RoadProfile:
        """One realisation of a batch as a single-road profile."""
        if self.n_realizations is None:
            raise InputError("realization(): this profile is a single road, not a batch")
        if (
            isinstance(index, bool)
            or not isinstance(index, numbers.Integral)
            or not -self.n_realizations <= index < self.n_realizations
        ):
            raise InputError(
                f"realization index {index!r}: must be an integer in 0..{self.n_realizations - 1}"
            )
        lateral = {
            name: None if getattr(self, name) is None else getattr(self, name)[index]
            for name in LATERAL_COLUMNS
        }
        return RoadProfile(
            self.distance,
            self.left[index],
            self.right[index],
            **lateral,
            track_width=self.track_width,
            description=self.description,
        )

    def to_csv(self, path: str | Path) -> None:
        """Write the road file (see the module docstring), full float precision."""
        if self.n_realizations is not None:
            raise InputError(
                "to_csv: a batch of realisations cannot be one road file; "
                "write profile.realization(i)"
            )
        columns = [self.distance, self.left, self.right]
        names = list(REQUIRED_COLUMNS)
        if self.has_lateral:
            columns += [self.left_lateral, self.right_lateral]
            names += list(LATERAL_COLUMNS)
        header = ",".join(names)
        if self.description:
            header = "".join(f"# {line}\n" for line in self.description.splitlines()) + header
        np.savetxt(
            Path(path),
            np.column_stack(columns),
            delimiter=",",
            fmt="%.17g",
            header=header,
            comments="",
        )

    @classmethod
    def from_csv(cls, path: str | Path) -> RoadProfile:
        """Read a road file; every problem is an :class:`InputError` naming the line."""
        return read_road_csv(path)


def _rounding(values: NDArray[np.float64], largest: float) -> float:
    """Half the decimal unit u = 10^-d (d = 0..6) that ``values`` are all whole multiples of,
    the coarsest such, if u <= ``largest``; else 0 (values rounded to no decimals, or to
    decimals too coarse to tell rounding from a gap)."""
    for decimals in range(7):
        unit = 10.0**-decimals
        if unit > largest:
            continue
        scaled = values / unit
        if np.all(np.abs(scaled - np.rint(scaled)) <= 1e-6):
            return unit / 2.0
    return 0.0


def _fields(line: str, header: list[str] | None) -> list[str]:
    """The comma-separated fields of a line, quoted or not (RFC 4180), a trailing comma's
    empty field dropped (:func:`ridecast.files.without_trailing_comma`)."""
    fields = [item.strip() for item in next(csv.reader([line], skipinitialspace=True))]
    return without_trailing_comma(fields, header)


def read_road_csv(path: str | Path) -> RoadProfile:
    """Read a road CSV file (see the module docstring) into a :class:`RoadProfile`.

    Raises
    ------
    InputError
        File missing or unreadable, no header, a missing, unknown or repeated column, a row
        with the wrong number of fields, a value that is not a number or not finite, a
        distance that does not increase strictly, fewer than 2 rows. Messages read
        ``<file>, line <N>: ...`` and up to 20 problems are listed at once.
    """
    path = Path(path)
    where = str(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError(f"{where}: road file not found") from None
    except UnicodeDecodeError as error:
        raise InputError(f"{where}: not a UTF-8 text file ({error.reason})") from None
    except OSError as error:
        raise InputError(f"{where}: cannot read road file ({error.strerror})") from None

    problems: list[str] = []
    header: list[str] | None = None
    header_line = 0
    rows: list[list[float]] = []
    row_lines: list[int] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        fields = _fields(line, header)
        if header is None:
            header_line = number
            header = [name.lower() for name in fields]
            hint = wrong_delimiter(header)
            if hint is not None:  # one line, not one per "missing" column
                raise InputError(f"{where}, line {number}: {hint}")
            header, scales, unit_problems = _header_units(where, number, fields)
            problems += unit_problems + _check_header(where, number, header)
            if problems:
                raise InputError(problems)
            continue
        if len(fields) != len(header):
            problems.append(
                f"{where}, line {number}: {len(fields)} fields, the header has {len(header)} "
                f"({','.join(header)})"
            )
        else:
            values = []
            for name, item in zip(header, fields, strict=True):
                try:
                    value = float(item)
                except ValueError:
                    problems.append(f"{where}, line {number}: {name} = {item!r} is not a number")
                    continue
                if not math.isfinite(value):
                    problems.append(
                        f"{where}, line {number}: {name} = {item!r} is not finite (NaN or infinity)"
                    )
                values.append(value)
            if len(values) == len(header):
                rows.append(values)
                row_lines.append(number)
        if len(problems) >= MAX_REPORTED_PROBLEMS:
            problems.append(f"{where}: stopped after {MAX_REPORTED_PROBLEMS} problems")
            raise InputError(problems)
    if header is None:
        raise InputError(
            f"{where}: empty road file; expected a header line "
            f"'{','.join(REQUIRED_COLUMNS)}' and data rows"
        )
    if problems:
        raise InputError(problems)

    data = np.array(rows, dtype=float).reshape(-1, len(header)) * scales
    column = {name: data[:, header.index(name)] for name in header}
    distance = column["distance"]
    for i in range(1, distance.size):
        if not distance[i] > distance[i - 1]:
            kind = "repeated" if distance[i] == distance[i - 1] else "decreasing"
            problems.append(
                f"{where}, line {row_lines[i]}: distance = {float(distance[i])!r} is {kind} "
                f"(previous row, line {row_lines[i - 1]}: {float(distance[i - 1])!r}); "
                "distance must increase strictly"
            )
            if len(problems) >= MAX_REPORTED_PROBLEMS:
                break
    if distance.size < 2:
        problems.append(
            f"{where}, line {header_line}: {distance.size} data row(s) after the header; "
            "a road needs at least 2"
        )
    if problems:
        raise InputError(problems)
    lateral = {name: column.get(name) for name in LATERAL_COLUMNS}
    return RoadProfile(
        distance, column["left"], column["right"], **lateral, description=f"read from {where}"
    )


def _header_units(
    where: str, number: int, cells: list[str]
) -> tuple[list[str], NDArray[np.float64], list[str]]:
    """The column names of a header line, each column's factor to metres and the problems:
    a column may name its unit, ``left [mm]`` (:data:`ridecast.files.HEADER_UNIT`), one of
    :data:`FILE_UNITS` (such a header had been read as the unknown column 'left [mm]' and
    the missing column 'left')."""
    names, scales, problems = [], [], []
    for cell in cells:
        cell = cell.strip()
        match = HEADER_UNIT.match(cell)
        if match is None:
            names.append(cell.lower())
            scales.append(1.0)
            continue
        names.append(match["column"].lower())
        unit = match["unit"]
        if unit not in FILE_UNITS:
            allowed = ", ".join(repr(u) for u in FILE_UNITS)
            problems.append(
                f"{where}, line {number}: column {cell!r}: unit {unit!r} must be one of "
                f"{allowed} (a road file holds lengths)"
            )
        scales.append(FILE_UNITS.get(unit, 1.0))
    return names, np.array(scales), problems


def _check_header(where: str, number: int, header: list[str]) -> list[str]:
    problems = []
    allowed = (*REQUIRED_COLUMNS, *LATERAL_COLUMNS)
    for name in header:
        if name not in allowed:
            if _is_number(name):
                problems.append(
                    f"{where}, line {number}: no header; the first line must name the "
                    f"columns, e.g. '{','.join(REQUIRED_COLUMNS)}'"
                )
                return problems
            problems.append(
                f"{where}, line {number}: unknown column {name!r}; allowed: {', '.join(allowed)}"
            )
        elif header.count(name) > 1:
            problems.append(f"{where}, line {number}: column {name!r} appears more than once")
    for name in REQUIRED_COLUMNS:
        if name not in header:
            problems.append(f"{where}, line {number}: missing column {name!r} in the header")
    if (LATERAL_COLUMNS[0] in header) != (LATERAL_COLUMNS[1] in header):
        problems.append(
            f"{where}, line {number}: give both lateral columns "
            f"{' and '.join(LATERAL_COLUMNS)} or neither"
        )
    return sorted(set(problems), key=problems.index)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
