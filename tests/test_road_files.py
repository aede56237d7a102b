"""Road CSV files: round trip, and every bad file gives an InputError naming the line."""

from __future__ import annotations

import numpy as np
import pytest

from ridecast.errors import InputError
from ridecast.road import RoadProfile, iso8608_profile


def test_round_trip_is_exact(tmp_path):
    road = iso8608_profile("C", 100.0, 0.05, seed=1, lateral_class="A")
    path = tmp_path / "road.csv"
    road.to_csv(path)
    back = RoadProfile.from_csv(path)
    # %.17g writes every double exactly
    for name in ("distance", "left", "right", "left_lateral", "right_lateral"):
        np.testing.assert_array_equal(getattr(back, name), getattr(road, name))
    header = next(line for line in path.read_text().splitlines() if not line.startswith("#"))
    assert header == "distance,left,right,left_lateral,right_lateral"


def test_columns_any_order_comments_and_blank_lines(tmp_path):
    path = tmp_path / "road.csv"
    path.write_text("# measured\n\n Right , distance,LEFT\n0.1,0,0.2\n\n0.3,1.5,0.4\n")
    road = RoadProfile.from_csv(path)
    np.testing.assert_array_equal(road.distance, [0.0, 1.5])
    np.testing.assert_array_equal(road.left, [0.2, 0.4])
    np.testing.assert_array_equal(road.right, [0.1, 0.3])
    assert not road.has_lateral


BAD_FILES = [
    # (content, expected line number in the message, words in the message)
    ("distance,left,right\n0,0,0\n2,0,0\n1,0,0\n", 4, "decreasing"),
    ("distance,left,right\n0,0,0\n1,0,0\n1,0.1,0\n", 4, "repeated"),
    ("distance,left,right\n0,0,0\n1,nan,0\n", 3, "not finite"),
    ("distance,left,right\n0,0,0\n1,0,inf\n", 3, "not finite"),
    ("distance,left\n0,0\n1,0\n", 1, "missing column 'right'"),
    ("distance,left,right\n0,0,0\n1,abc,0\n", 3, "'abc' is not a number"),
    ("distance,left,right\n0,0,0\n1,0\n", 3, "2 fields"),
    ("distance,left,right\n0,0,0\n1,0,0,0\n", 3, "4 fields"),
    ("distance,left,right,height\n0,0,0,0\n", 1, "unknown column 'height'"),
    ("distance,left,right,left_lateral\n0,0,0,0\n1,0,0,0\n", 1, "both lateral"),
    ("distance,left,left,right\n0,0,0,0\n", 1, "more than once"),
    ("0,0,0\n1,0,0\n", 1, "no header"),
    ("distance,left,right\n0,0,0\n", 1, "at least 2"),
    ("# only a comment\n\n", None, "empty road file"),
    ("", None, "empty road file"),
    ("distance,left,right\n0,0,0\n1,,0\n", 3, "'' is not a number"),
    # A gap in the last column: an empty value, not a row cut short ("2 fields, the header
    # has 3", as "1,0" gives); a spreadsheet's trailing comma on every line too.
    ("distance,left,right\n0,0,0\n1,0.001,\n", 3, "right = '' is not a number"),
    ("distance,left,right,\n0,0,0,\n1,0.001,,\n", 3, "right = '' is not a number"),
    # A spreadsheet's export with decimal commas: one line naming the separator (it had been
    # four: an unknown column 'distance;left;right' and three missing ones).
    ("distance;left;right\n0;0;0\n1;0,001;0\n", 1, "separated by semicolons, not commas"),
    ("distance\tleft\tright\n0\t0\t0\n1\t0\t0\n", 1, "separated by tabs, not commas"),
]


@pytest.mark.parametrize(("content", "line", "words"), BAD_FILES)
def test_bad_file(tmp_path, content, line, words):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(InputError) as info:
        RoadProfile.from_csv(path)
    message = str(info.value)
    assert words in message
    assert str(path) in message
    if line is not None:
        assert f"line {line}:" in message


def test_many_problems_listed_at_once(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("distance,left,right\n0,0,0\n1,x,0\n2,0,nan\n")
    with pytest.raises(InputError) as info:
        RoadProfile.from_csv(path)
    assert len(info.value.problems) == 2
    assert "line 3" in info.value.problems[0] and "line 4" in info.value.problems[1]


def test_missing_and_binary_files(tmp_path):
    with pytest.raises(InputError, match="not found"):
        RoadProfile.from_csv(tmp_path / "nope.csv")
    binary = tmp_path / "binary.csv"
    binary.write_bytes(b"\xff\xfe\x00\x81garbage")
    with pytest.raises(InputError, match="UTF-8"):
        RoadProfile.from_csv(binary)
    with pytest.raises(InputError, match="cannot read"):
        RoadProfile.from_csv(tmp_path)  # a directory


def test_profile_validation():
    with pytest.raises(
        InputError, match=r"increasing; distance\[2\] = 1.0 follows distance\[1\] = 1.0 \[m\]$"
    ):
        RoadProfile([0.0, 1.0, 1.0], [0, 0, 0], [0, 0, 0])
    with pytest.raises(InputError, match="shape"):
        RoadProfile([0.0, 1.0], [0, 0, 0], [0, 0])
    with pytest.raises(InputError, match=r"^left: value nan at index 1 is not finite$"):
        RoadProfile([0.0, 1.0], [0, np.nan], [0, 0])
    with pytest.raises(InputError, match=r"^right: value inf at index \(1, 0\) is not finite$"):
        RoadProfile([0.0, 1.0], [[0, 0], [0, 0]], [[0, 0], [np.inf, 0]])
    with pytest.raises(InputError, match="both or neither"):
        RoadProfile([0.0, 1.0], [0, 0], [0, 0], left_lateral=[0, 0])
    with pytest.raises(InputError, match="n_points >= 2"):
        RoadProfile([0.0], [0.0], [0.0])
    road = RoadProfile([0.0, 1.0], [0.0, 1.0], [0.0, 2.0])
    with pytest.raises(ValueError, match="read-only"):
        road.left[0] = 5.0  # arrays are frozen


def test_batch_cannot_be_one_file(tmp_path):
    from ridecast.road import iso8608_profiles

    batch = iso8608_profiles("C", 10.0, 0.05, realizations=2, seed=1)
    with pytest.raises(InputError, match="batch"):
        batch.to_csv(tmp_path / "x.csv")


def _write_rows(path, header: str, road, row: str) -> None:
    """A road file as other software writes it: ``header``, then ``row`` (a format of
    distance, left, right) for each sample of ``road``."""
    rows = [
        row.format(*sample) for sample in zip(road.distance, road.left, road.right, strict=True)
    ]
    path.write_text(header + "\n" + "\n".join(rows) + "\n")


def test_files_as_spreadsheets_and_loggers_write_them(tmp_path):
    # Distances rounded to 1 mm on steps of 1/15 m (0.75 % of a step off the grid), a
    # quoted header and a trailing comma were all refused ("not uniformly spaced; resample
    # it", with no command to resample; "unknown column '"distance"'").
    road = iso8608_profile("C", 20.0, 1.0 / 15.0, seed=3)
    path = tmp_path / "logger.csv"
    _write_rows(path, '"distance","left","right",', road, "{:.3f},{:.17g},{:.17g},")
    back = RoadProfile.from_csv(path)
    np.testing.assert_array_equal(back.left, road.left)
    assert back.spacing == pytest.approx(1.0 / 15.0, rel=1e-4)  # the grid from first to last
    # A real gap (one sample missing, a whole step off) is still not uniform.
    gappy = RoadProfile(
        np.delete(road.distance, 5), np.delete(road.left, 5), np.delete(road.right, 5)
    )
    assert gappy.spacing is None


@pytest.mark.parametrize("step", [0.0254, 0.03048])  # 1 inch, 0.1 ft
def test_distances_rounded_to_mm_on_inch_steps_are_uniform(tmp_path, step):
    # Steps of 1 inch (or 0.1 ft) written in m to 3 decimals lie up to 0.5 mm off the grid,
    # 2 % (1.6 %) of a step: the 1 % tolerance refused them, and "ridecast road --input"
    # said "not uniformly spaced; resample it" of a profilometer's plain file.
    road = iso8608_profile("C", 2000 * step, step, seed=3)
    path = tmp_path / "inch.csv"
    _write_rows(path, "distance,left,right", road, "{:.3f},{:.6f},{:.6f}")
    back = RoadProfile.from_csv(path)
    assert back.spacing == pytest.approx(step, rel=1e-9)
    # Still not uniform: a missing sample, and a jitter larger than the rounding.
    missing = RoadProfile(
        np.delete(back.distance, 700), np.delete(back.left, 700), np.delete(back.right, 700)
    )
    assert missing.spacing is None
    jitter = np.random.default_rng(0).uniform(-1.5e-3, 1.5e-3, back.n_points)
    assert RoadProfile(np.round(back.distance + jitter, 3), back.left, back.right).spacing is None


def test_a_header_may_name_each_columns_unit(tmp_path):
    # 'left [mm]' had been read as the unknown column 'left [mm]' and the missing column
    # 'left' (two lines per column); rig records took units in their headers, road files not.
    path = tmp_path / "units.csv"
    path.write_text("Distance [m],left [mm],right (cm),left_lateral [mm],right_lateral\n")
    with path.open("a") as handle:
        handle.write("0,0,0,0,0\n0.05,1.5,-0.2,3,0.004\n0.1,0,0,0,0\n")
    road = RoadProfile.from_csv(path)
    np.testing.assert_allclose(road.distance, [0.0, 0.05, 0.1], rtol=0, atol=0)
    np.testing.assert_allclose(road.left, [0.0, 1.5e-3, 0.0], rtol=1e-15, atol=0)
    np.testing.assert_allclose(road.right, [0.0, -2e-3, 0.0], rtol=1e-15, atol=0)
    np.testing.assert_allclose(road.left_lateral, [0.0, 3e-3, 0.0], rtol=1e-15, atol=0)
    np.testing.assert_allclose(road.right_lateral, [0.0, 0.004, 0.0], rtol=1e-15, atol=0)
    path.write_text("distance [m],left [in],right\n0,0,0\n0.05,0.1,0\n")
    with pytest.raises(InputError) as error:
        RoadProfile.from_csv(path)
    assert str(error.value) == (
        f"{path}, line 1: column 'left [in]': unit 'in' must be one of 'm', 'mm', 'cm' (a "
        "road file holds lengths)"
    )
