"""Vehicle files: the documented schema loads, writes back losslessly, and bad files fail
clearly (exit status 2, a message naming the field, no traceback)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from conftest import random_vehicle
from ridecast.cli import main
from ridecast.errors import VehicleError
from ridecast.vehicle import (
    CORNERS,
    PAPER_CORNER_INDEX,
    load_vehicle,
    loads_vehicle,
    preset_names,
    preset_text,
    save_vehicle,
)

#: The schema exactly as the foundation issue gives it.
ISSUE_SCHEMA = """
name = "example"
description = "free text"
[body]
mass = 1182.0
roll_inertia = 1020.0
pitch_inertia = 2130.0
yaw_inertia = 615.0
cg_to_front_axle = 1.1
cg_to_rear_axle = 1.5
cg_to_left_wheels = 0.8
cg_to_right_wheels = 0.8
cg_height = 0.55
[seat]
mass = 80.0
x = 0.25
y = 0.45
stiffness = 30000.0
damping = 800.0
[corners.front]
unsprung_mass = 40.0
spring_stiffness = 20000.0
damping = 1500.0
tire_stiffness = 200000.0
tire_damping = 0.0
tire_lateral_stiffness = 60000.0
suspension_lateral_stiffness = 2.0e5
suspension_lateral_damping = 2.0e3
roll_center_height = 0.1
[corners.rear]
unsprung_mass = 40.0
spring_stiffness = 20000.0
damping = 1500.0
tire_stiffness = 200000.0
[corners.front_left]
damping = 1600.0
"""


def test_issue_schema_loads_with_overrides():
    v = loads_vehicle(ISSUE_SCHEMA)
    assert v.name == "example"
    assert v.body.mass == 1182.0
    assert v.corners["front_left"].damping == 1600.0  # per-corner override
    assert v.corners["front_right"].damping == 1500.0  # axle table
    assert v.corners["rear_left"].tire_damping == 0.0  # documented default
    assert v.corners["rear_left"].tire_lateral_stiffness == 100000.0  # default: half radial
    assert v.corners["front_left"].tire_lateral_stiffness == 60000.0
    assert v.seat.x == 0.25


def test_four_corner_tables_without_axles():
    text = ISSUE_SCHEMA.split("[corners.front]")[0]
    for i, corner in enumerate(CORNERS):
        text += f"[corners.{corner}]\nunsprung_mass = {30 + i}.0\nspring_stiffness = 2e4\n"
        text += "damping = 1500.0\ntire_stiffness = 2e5\n"
    v = loads_vehicle(text)
    assert [v.corners[c].unsprung_mass for c in CORNERS] == [30.0, 31.0, 32.0, 33.0]


@pytest.mark.parametrize("name", preset_names())
def test_presets_round_trip_losslessly(name, tmp_path):
    v = load_vehicle(name)
    path = tmp_path / "v.toml"
    save_vehicle(v, path)
    assert load_vehicle(path) == v


def test_random_vehicle_round_trips(tmp_path):
    v = random_vehicle(11)  # full-precision random floats must survive the text form
    assert loads_vehicle(v.to_toml()) == v


def test_presets_listed():
    assert {"wu2020", "mpe2023"} <= set(preset_names())


def test_wu2020_ride_frequencies_near_paper_table4(wu2020):
    """The preset's assumed springs put the quarter-car body modes at Table 4's 1.3 / 1.1 Hz
    (front / rear), undamped; 0.5 % allows for the unsprung mass the ride-rate estimate
    k_s k_t / (k_s + k_t) = m (2 pi f)^2 leaves out (and the springs' rounding)."""
    from ridecast.modal import modes
    from ridecast.models import quarter_car

    front = modes(quarter_car(wu2020, "front_left"))[0].undamped_frequency_hz
    rear = modes(quarter_car(wu2020, "rear_left"))[0].undamped_frequency_hz
    assert front == pytest.approx(1.3, rel=0.005)
    assert rear == pytest.approx(1.1, rel=0.005)


def test_paper_corner_index_is_a_bijection():
    assert sorted(PAPER_CORNER_INDEX.values()) == [1, 2, 3, 4]
    assert set(PAPER_CORNER_INDEX) == set(CORNERS)
    assert PAPER_CORNER_INDEX["front_right"] == 1  # l_1 is the right half-track


def test_corner_positions(wu2020):
    assert wu2020.corner_position("front_left") == (1.1, 0.8)
    assert wu2020.corner_position("rear_right") == (-1.5, -0.8)
    assert wu2020.wheelbase == pytest.approx(2.6)
    assert wu2020.track_width == pytest.approx(1.6)


# ---------------------------------------------------------------------------------------------
# Bad files: (edit to the schema, text that must appear in the message)

BAD_FILES = {
    "negative mass": (("mass = 1182.0", "mass = -5"), "body.mass = -5: must be > 0"),
    "zero inertia": (("roll_inertia = 1020.0", "roll_inertia = 0"), "body.roll_inertia = 0"),
    "nan": (
        ("pitch_inertia = 2130.0", "pitch_inertia = nan"),
        "body.pitch_inertia = nan: must be finite",
    ),
    "infinite": (("cg_height = 0.55", "cg_height = inf"), "body.cg_height = inf: must be finite"),
    "string": (
        ("yaw_inertia = 615.0", 'yaw_inertia = "big"'),
        "body.yaw_inertia = 'big': must be a number",
    ),
    "boolean": (
        ("cg_to_front_axle = 1.1", "cg_to_front_axle = true"),
        "body.cg_to_front_axle = True",
    ),
    "typo in key": (("cg_to_rear_axle", "cg_to_rear_axel"), "body.cg_to_rear_axel: unknown key"),
    "missing body key": (("cg_height = 0.55\n", ""), "body.cg_height: missing"),
    "unknown top-level": (
        ('name = "example"', 'name = "example"\ncolour = "red"'),
        "colour: unknown key",
    ),
    "unknown corner table": (
        ("[corners.front_left]", "[corners.front_middle]"),
        "corners.front_middle: unknown corner",
    ),
    "corner missing a key": (
        ("[corners.rear]\nunsprung_mass = 40.0\n", "[corners.rear]\n"),
        "corners.rear_left: missing unsprung_mass",
    ),
    "negative damping in axle table": (
        (
            "damping = 1500.0\ntire_stiffness = 200000.0\ntire_damping",
            "damping = -1.0\ntire_stiffness = 200000.0\ntire_damping",
        ),
        "corners.front.damping = -1.0: must be >= 0",
    ),
    "negative override": (
        ("damping = 1600.0", "damping = -3.0"),
        "corners.front_left.damping = -3.0",
    ),
    "seat ahead of front axle": (
        ("x = 0.25", "x = 2.0"),
        "seat.x = 2.0: must lie within the wheelbase",
    ),
    "seat outside track": (("y = 0.45", "y = 1.2"), "seat.y = 1.2: must lie within the track"),
    "seat missing key": (("stiffness = 30000.0\n", ""), "seat.stiffness: missing"),
    "roll centre above cg": (
        ("roll_center_height = 0.1", "roll_center_height = 0.9"),
        "corners.front.roll_center_height = 0.9: must be <= body.cg_height",
    ),
    "no name": (('name = "example"', ""), "name: missing (a non-empty string"),
    "empty name": (('name = "example"', 'name = " "'), "name = ' ': must be a non-empty string"),
    "roll centre far below ground": (
        ("roll_center_height = 0.1", "roll_center_height = -0.5"),
        "corners.front.roll_center_height = -0.5: must be >= -0.3 (at most 0.3 m below",
    ),
    # Magnitudes beyond any road vehicle: the arithmetic overflowed (0 Hz modes, NaN %).
    "absurd spring": (
        ("spring_stiffness = 20000.0", "spring_stiffness = 1e308"),
        "spring_stiffness = 1e+308: outside 0.001..1e+13 N/m, beyond any road vehicle",
    ),
    "absurd wheelbase": (
        ("cg_to_front_axle = 1.1", "cg_to_front_axle = 1e-300"),
        "body.cg_to_front_axle = 1e-300: outside 0.001..100 m",
    ),
    "absurd inertia": (
        ("pitch_inertia = 2130.0", "pitch_inertia = 1e-300"),
        "body.pitch_inertia = 1e-300: outside 0.001..1e+08 kg m^2",
    ),
    "not toml": (("[body]", "[body"), "not valid TOML"),
    "body not a table": (
        ("[body]\nmass = 1182.0", "body = 3\n[bodyx]\nmass = 1182.0"),
        "body = 3: must be a table",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_vehicle_file_exits_2_naming_the_field(case, tmp_path, capsys):
    (old, new), expected = BAD_FILES[case]
    assert old in ISSUE_SCHEMA, case
    path = tmp_path / "bad.toml"
    path.write_text(ISSUE_SCHEMA.replace(old, new, 1))
    with pytest.raises(VehicleError) as info:
        load_vehicle(path)
    assert expected in str(info.value)
    assert main(["modes", "--vehicle", str(path)]) == 2
    err = capsys.readouterr().err
    assert expected in err
    assert "Traceback" not in err


def test_every_problem_reported_at_once(tmp_path):
    text = ISSUE_SCHEMA.replace("mass = 1182.0", "mass = -1").replace("x = 0.25", "x = 0.25\nz = 1")
    text = text.replace("tire_stiffness = 200000.0", "tire_stiffness = -2", 1)
    with pytest.raises(VehicleError) as info:
        loads_vehicle(text)
    message = str(info.value)
    # An unknown key and bad values, all in one report (the values used to show only after
    # the key was fixed).
    assert "seat.z: unknown key" in message
    assert "body.mass = -1: must be > 0" in message
    assert "corners.front.tire_stiffness = -2: must be > 0" in message
    # A missing key (here a typo of it) stops the checks across fields, not those of the
    # values given: the negative mass used to show only once the key was fixed.
    with pytest.raises(VehicleError) as info:
        loads_vehicle(text.replace("cg_height = 0.55\n", "cg_heigth = 0.55\n"))
    message = str(info.value)
    assert "body.cg_heigth: unknown key" in message and "body.cg_height: missing" in message
    assert "body.mass = -1: must be > 0" in message
    assert message.count("corners.front.tire_stiffness = -2") == 1  # once per axle table


def test_missing_and_unreadable_files(tmp_path, capsys):
    assert main(["modes", "--vehicle", str(tmp_path / "nowhere.toml")]) == 2
    assert "neither a preset" in capsys.readouterr().err
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    assert main(["modes", "--vehicle", str(binary)]) == 2
    assert "Traceback" not in capsys.readouterr().err


def test_a_rig_toml_given_as_the_vehicle_is_said_to_be_one(tmp_path, capsys):
    # It had given some 25 lines of unknown and missing keys.
    virtual = tmp_path / "virtual.toml"
    virtual.write_text('vehicle = "wu2020"\nsample_rate = 200.0\nvirtual = true\n')
    measured = tmp_path / "measured.toml"
    measured.write_text('[corners.front_left]\nfile = "fl.csv"\nsprung_mass = 340.0\n')
    for path, found in ((virtual, "sample_rate, virtual, vehicle"), (measured, "corner files")):
        assert main(["modes", "--vehicle", str(path)]) == 2
        lines = capsys.readouterr().err.strip().splitlines()
        assert len(lines) == 2 and f"rig.toml (it has {found}, no [body])" in lines[1]
        assert "ridecast forecast DIR" in lines[1]


def test_replace_validates(wu2020):
    import dataclasses

    with pytest.raises(VehicleError, match=r"body\.mass = -1\.0"):
        wu2020.replace(body=dataclasses.replace(wu2020.body, mass=-1.0))
    assert math.isclose(wu2020.replace(name="x").body.mass, 1182.0)


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"seat": {"mass": 80.0}}, r"seat = \{'mass': 80\.0\}: must be a ridecast\.vehicle\.Seat"),
        ({"body": None}, r"body = None: must be a ridecast\.vehicle\.Body"),
        ({"corners": [1]}, r"corners = \[1\]: must be a dict"),
        ({"corners": {"front_left": {"damping": 1.0}}}, r"corners\.front_left = .*: must be a"),
    ],
)
def test_replace_with_a_part_of_the_wrong_type_is_a_vehicle_error(change, expected, wu2020):
    # A table (the file's form) given for a part had raised AttributeError ('dict' object has
    # no attribute 'mass') inside validate().
    if isinstance(change.get("corners"), dict):
        change = {"corners": {**wu2020.corners, **change["corners"]}}
    with pytest.raises(VehicleError, match=expected):
        wu2020.replace(**change)


def test_vehicles_command_lists_and_prints(capsys):
    assert main(["vehicles"]) == 0
    out = capsys.readouterr().out
    assert "wu2020" in out and "mpe2023" in out
    assert main(["vehicles", "wu2020"]) == 0
    text = capsys.readouterr().out
    assert loads_vehicle(text) == load_vehicle("wu2020")
    # A preset is printed as shipped: with the comments that say which values are assumed.
    assert text.startswith("# The case-study car of Wu, Zuo & Wang (2020)")
    assert "ASSUMED (the paper gives no values)" in text


def test_readme_vehicle_example_loads():
    # The README's TOML example is the schema users copy: it must stay a valid vehicle.
    readme = (Path(__file__).parents[1] / "README.md").read_text(encoding="utf-8")
    example = readme.split("```toml\n", 1)[1].split("```", 1)[0]
    vehicle = loads_vehicle(example)
    assert vehicle.name == "example"
    assert vehicle.corners["front_left"].damping == 1600.0  # the per-corner override
    assert vehicle.corners["front_right"].damping == 1500.0


def test_equal_values_of_any_number_type_give_one_file_and_digest(wu2020, tmp_path):
    # 1182 and 1182.0 are one mass; so are numpy's float64 and int64 (a sweep's values).
    # The digest (which forecast compares with the rig's) and the written file used to
    # depend on the type: an integer gave another digest, numpy 2's repr wrote
    # "np.float64(25000.0)", a file load_vehicle could not read.
    import dataclasses

    import numpy as np

    typed = wu2020.replace(
        body=dataclasses.replace(wu2020.body, mass=np.int64(1182)),
        corners={
            c: dataclasses.replace(s, spring_stiffness=np.float64(s.spring_stiffness))
            for c, s in wu2020.corners.items()
        },
    )
    assert typed == wu2020 and typed.digest == wu2020.digest
    text = ISSUE_SCHEMA.replace("mass = 1182.0", "mass = 1182")
    assert loads_vehicle(text).digest == loads_vehicle(ISSUE_SCHEMA).digest
    path = tmp_path / "typed.toml"
    save_vehicle(typed, path)
    assert load_vehicle(path) == wu2020
    float32 = wu2020.replace(body=dataclasses.replace(wu2020.body, mass=np.float32(1182.0)))
    assert float32.body.mass == 1182.0


def test_out_of_range_values_the_checks_used_to_miss(wu2020):
    import dataclasses

    # An integer beyond the float range used to raise OverflowError in the finiteness check.
    expected = r"body\.mass = 100000\.\.\. \(401 digits\): must be finite"
    with pytest.raises(VehicleError, match=expected):
        loads_vehicle(ISSUE_SCHEMA.replace("mass = 1182.0", "mass = 1" + "0" * 400))
    # Springs of 1e-300 N/m passed and left a singular stiffness matrix.
    text = ISSUE_SCHEMA.replace("spring_stiffness = 20000.0", "spring_stiffness = 1e-300")
    with pytest.raises(VehicleError, match=r"spring_stiffness = 1e-300: outside 0.001\.\.1e\+13"):
        loads_vehicle(text)
    # A misspelt corner in replace() was kept and ignored: the change was lost.
    stiffer = dataclasses.replace(wu2020.corners["front_left"], damping=3000.0)
    with pytest.raises(VehicleError, match=r"corners\.frontleft: unknown corner"):
        wu2020.replace(corners={**wu2020.corners, "frontleft": stiffer})


def test_an_axle_value_is_reported_once_under_its_own_key():
    # An axle table's bad value was reported once per corner, and a bad tyre stiffness also
    # under tire_lateral_stiffness, a key the file does not have (its default copies it).
    rear = ISSUE_SCHEMA.split("[corners.rear]")[1]
    bad = rear.replace("damping = 1500.0", "damping = -1.0").replace(
        "tire_stiffness = 200000.0", 'tire_stiffness = "200000"'
    )
    with pytest.raises(VehicleError) as info:
        loads_vehicle(ISSUE_SCHEMA.replace(rear, bad))
    message = str(info.value)
    assert message.count("corners.rear.damping = -1.0: must be >= 0") == 1
    assert message.count("corners.rear.tire_stiffness = '200000': must be a number") == 1
    assert "tire_lateral_stiffness" not in message
    # roll_center_height above the CG, given once in [corners.front]: one line.
    high = ISSUE_SCHEMA.replace("roll_center_height = 0.1", "roll_center_height = 0.6")
    with pytest.raises(VehicleError) as info:
        loads_vehicle(high)
    assert str(info.value).count("corners.front.roll_center_height = 0.6") == 1


@pytest.mark.parametrize("character", ["\r", "\x7f", "\x00", "\x1b", "\t", "\x08", "\u2028"])
def test_a_name_with_a_control_character_is_written_readable(character, wu2020, tmp_path):
    # Only backslash, quote and newline were escaped: a name "car\r1" (valid in a file as
    # "car\r1") was written raw, and the file written was not valid TOML.
    text = preset_text("wu2020").replace('name = "wu2020"', 'name = "car\\u000D1"')
    assert loads_vehicle(text).name == "car\r1"
    vehicle = wu2020.replace(name=f"car{character}1", description=f'x{character}y\\"z')
    path = tmp_path / "out.toml"
    save_vehicle(vehicle, path)
    assert load_vehicle(path) == vehicle
    assert all(c == "\n" or (c >= " " and c != "\x7f") for c in vehicle.to_toml())


def test_vehicles_command_prints_a_control_character_name_readably(tmp_path, capsys):
    source = tmp_path / "ctrl.toml"
    source.write_text(preset_text("wu2020").replace('name = "wu2020"', 'name = "car\\r1"'))
    assert main(["vehicles", str(source)]) == 0
    copy = tmp_path / "out.toml"
    copy.write_text(capsys.readouterr().out)
    assert main(["vehicles", str(copy)]) == 0
    assert load_vehicle(copy).name == "car\r1"


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"name": ""}, "name = '': must be a non-empty string"),
        ({"name": "  "}, "name = '  ': must be a non-empty string"),
        ({"name": 3}, "name = 3: must be a non-empty string"),
        ({"description": 5}, "description = 5: must be a string"),
        ({"name": "a\ud800"}, "name = 'a\\ud800': must not hold a lone surrogate"),
    ],
)
def test_validate_checks_name_and_description(change, expected, wu2020):
    # replace() accepted them and wrote files that load_vehicle then refused (or, for the
    # surrogate, could not write at all).
    with pytest.raises(VehicleError) as info:
        wu2020.replace(**change)
    assert expected in str(info.value)
    # With a bad value elsewhere too, both are reported at once.
    bad_body = dataclasses.replace(wu2020.body, mass=-1.0)
    with pytest.raises(VehicleError) as info:
        wu2020.replace(body=bad_body, **change)
    assert expected in str(info.value) and "body.mass = -1.0: must be > 0" in str(info.value)


def test_a_file_with_a_byte_order_mark_loads(tmp_path, capsys):
    # Editors on Windows save UTF-8 with a BOM; it read as "Invalid statement (line 1)".
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + preset_text("wu2020").encode("utf-8"))
    assert load_vehicle(path) == load_vehicle("wu2020")
    assert main(["vehicles", str(path)]) == 0
    assert loads_vehicle(capsys.readouterr().out) == load_vehicle("wu2020")


def test_a_default_roll_centre_above_the_cg_is_said_to_be_the_default(tmp_path, capsys):
    # cg_height 0.05 and no roll_center_height gave four lines "corners.front_left.
    # roll_center_height = 0.1: must be <= body.cg_height", a value the file does not have.
    text = ISSUE_SCHEMA.replace("cg_height = 0.55", "cg_height = 0.05")
    text = text.replace("roll_center_height = 0.1\n", "")
    with pytest.raises(VehicleError) as info:
        loads_vehicle(text)
    assert info.value.problems[1:] == [
        f"corners.{axle}.roll_center_height = 0.1 (default): must be <= body.cg_height = 0.05; "
        f"give roll_center_height in [corners.{axle}]"
        for axle in ("front", "rear")
    ]
    # One corner of an axle gives it: the other corner's default is named under its own table.
    given = text + "[corners.rear_left]\nroll_center_height = 0.04\n"
    with pytest.raises(VehicleError) as info:
        loads_vehicle(given)
    assert info.value.problems[2] == (
        "corners.rear_right.roll_center_height = 0.1 (default): must be <= body.cg_height = "
        "0.05; give roll_center_height in [corners.rear_right]"
    )
    path = tmp_path / "low.toml"
    path.write_text(text)
    assert main(["vehicles", str(path)]) == 2
    assert "corners.front.roll_center_height = 0.1 (default)" in capsys.readouterr().err
    # A value the file gives keeps the plain message.
    written = text.replace("[corners.rear]\n", "[corners.rear]\nroll_center_height = 0.2\n")
    with pytest.raises(VehicleError) as info:
        loads_vehicle(written)
    assert "corners.rear.roll_center_height = 0.2: must be <= body.cg_height = 0.05" in str(
        info.value
    )


def test_impossible_inertias_are_said_by_the_vehicles_command(wu2020, capsys):
    # wu2020's I_y = 2130 > I_x + I_z = 1635 kg m^2 (as published) breaks the rigid-body
    # triangle inequality; only `ridecast decouple` said so. The preset still loads (no
    # warning: pytest makes warnings errors), and `ridecast vehicles` says it once on stderr.
    from ridecast.decouple import inertia_warnings
    from ridecast.vehicle import impossible_inertias

    def of(body):
        return impossible_inertias(body.roll_inertia, body.pitch_inertia, body.yaw_inertia)

    (warning,) = of(wu2020.body)
    assert warning.startswith("inertias impossible for a rigid body: I_x + I_z = 1020 + 615")
    body = wu2020.body
    assert warning in inertia_warnings(*dataclasses.astuple(body)[:8])  # cg_height not used
    # A flat body (I_z = I_x + I_y: mpe2023's assumed yaw inertia) is the bound, allowed.
    assert of(load_vehicle("mpe2023").body) == []
    flat = dataclasses.replace(body, roll_inertia=0.1, pitch_inertia=0.2, yaw_inertia=0.3)
    assert of(flat) == []  # 0.1 + 0.2 = 0.30000000000000004
    said = inertia_warnings(*dataclasses.astuple(flat)[:8])  # decouple: the same rule
    assert not any(w.startswith("inertias impossible") for w in said)
    assert main(["vehicles"]) == 0
    assert capsys.readouterr().err == f"ridecast vehicles: warning: wu2020: {warning}\n"
    assert main(["vehicles", "wu2020"]) == 0
    assert capsys.readouterr().err == f"ridecast vehicles: warning: {warning}\n"
    assert main(["vehicles", "mpe2023"]) == 0
    assert capsys.readouterr().err == ""


def test_a_roll_centre_below_the_ground_is_a_vehicle(tmp_path):
    """Some strut suspensions (lowered cars) have their roll centre below the ground: such a
    file loads and builds the 14-DOF car (it had been refused: must be >= 0). The models'
    moment balance with a negative height is tested in test_models.py."""
    from ridecast import models

    vehicle = loads_vehicle(
        ISSUE_SCHEMA.replace("roll_center_height = 0.1", "roll_center_height = -0.02", 1)
    )
    assert vehicle.corners["front_left"].roll_center_height == -0.02
    assert models.full14(vehicle).n_dofs == 14
