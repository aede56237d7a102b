"""Decoupling analysis: corner masses, inertias, indices, kinematics and sign conventions.

References: the lever rule and static moment balance (corner masses); the paper's Eqs. 6-14
transcribed literally in its own signs (roll right side up, corners 1..4 = FR, FL, RR, RL);
exact 3D rotation matrices (what a roll or pitch does to a body point); ridecast's assembler
(a second, independent implementation of body-point kinematics).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ridecast import assembly, models
from ridecast import decouple as dc
from ridecast.errors import InputError
from ridecast.vehicle import CORNERS, PAPER_CORNER_INDEX, load_vehicle

# Machine-precision comparisons of sums and products of O(1e3) numbers: 1e-12 relative.
EXACT = 1e-12


def random_vehicles(n: int, seed: int = 1):
    """Valid random variants of the paper's car: masses, inertias and geometry all changed."""
    rng = np.random.default_rng(seed)
    base = load_vehicle("wu2020")
    for _ in range(n):
        body = dataclasses.replace(
            base.body,
            mass=rng.uniform(300, 3000),
            roll_inertia=rng.uniform(200, 2000),
            pitch_inertia=rng.uniform(500, 5000),
            yaw_inertia=rng.uniform(500, 6000),
            cg_to_front_axle=rng.uniform(0.6, 2.0),
            cg_to_rear_axle=rng.uniform(0.6, 2.0),
            cg_to_left_wheels=rng.uniform(0.5, 1.0),
            cg_to_right_wheels=rng.uniform(0.5, 1.0),
        )
        seat = dataclasses.replace(base.seat, x=rng.uniform(-0.5, 0.5), y=rng.uniform(-0.4, 0.4))
        yield base.replace(body=body, seat=seat)


def test_corner_masses_follow_the_lever_rule_for_random_vehicles():
    for vehicle in random_vehicles(50):
        b = vehicle.body
        masses = dc.equivalent_corner_masses(
            b.mass, b.cg_to_front_axle, b.cg_to_rear_axle, b.cg_to_left_wheels,
            b.cg_to_right_wheels,
        )  # fmt: skip
        x = np.array([vehicle.corner_position(c)[0] for c in CORNERS])
        y = np.array([vehicle.corner_position(c)[1] for c in CORNERS])
        # The four point masses reproduce the body mass and put the CG at the origin.
        assert masses.sum() == pytest.approx(b.mass, rel=EXACT)
        assert np.dot(masses, x) == pytest.approx(0.0, abs=EXACT * b.mass)
        assert np.dot(masses, y) == pytest.approx(0.0, abs=EXACT * b.mass)
        # ...and the lever rule factorises: axle load shares times side shares.
        front = masses[0] + masses[1]
        assert front / b.mass == pytest.approx(b.cg_to_rear_axle / vehicle.wheelbase, rel=EXACT)
        assert masses[0] / front == pytest.approx(b.cg_to_right_wheels / vehicle.track_width)
        # The vehicle-level function of ridecast.models gives the same numbers.
        assert np.allclose(dc.corner_masses_array(vehicle), masses, rtol=EXACT, atol=0)


def test_paper_car_corner_masses_contradict_its_text():
    # README erratum 1: Eqs. 25-28 give 341 kg front and 250 kg rear (1182 * 1.5/2.6/2 and
    # 1182 * 1.1/2.6/2); the text says the reverse. Rounded to the text's 1 kg.
    report = dc.decoupling_report(load_vehicle("wu2020"))
    rounded = {c: round(m) for c, m in report.corner_masses.items()}
    assert rounded == {"front_left": 341, "front_right": 341, "rear_left": 250, "rear_right": 250}
    assert report.paper_text_corner_masses == {
        "front_left": 250.0, "front_right": 250.0, "rear_left": 341.0, "rear_right": 341.0,
    }  # fmt: skip
    assert any("250 kg front, 341 kg rear" in w for w in report.warnings)
    # A different car is not compared with the paper's text.
    other = dc.decoupling_report(load_vehicle("mpe2023"))
    assert other.paper_text_corner_masses is None
    assert "paper_text_corner_masses" not in other.to_dict()


def test_decoupled_inertias_and_indices_of_the_paper_car():
    # Hand values (README errata 5, 6): m l_f l_r = 1182 * 1.1 * 1.5 = 1950.3,
    # m l_1 l_2 = 1182 * 0.64 = 756.48.
    args = (1182.0, 1020.0, 2130.0, 615.0, 1.1, 1.5, 0.8, 0.8)
    paper = dc.decoupled_inertias(*args)
    textbook = dc.decoupled_inertias(*args, convention="textbook")
    assert paper["pitch"] == pytest.approx(2130 - 1950.3, rel=EXACT)
    assert paper["yaw"] == pytest.approx(615 - 1950.3, rel=EXACT)  # -1335.3: negative
    assert paper["roll"] == pytest.approx(1020 - 756.48 / 2, rel=EXACT)
    assert textbook["roll"] == pytest.approx(1020 - 756.48, rel=EXACT)
    assert textbook["pitch"] == paper["pitch"] and textbook["yaw"] == paper["yaw"]
    indices = dc.dynamic_indices(*args)
    assert indices["pitch"] == pytest.approx(2130 / 1950.3, rel=EXACT)
    assert indices["roll"] == pytest.approx(1020 / 756.48, rel=EXACT)
    assert indices["yaw"] == pytest.approx(615 / 1950.3, rel=EXACT)
    warnings = dc.inertia_warnings(*args)
    assert any("yaw inertia" in w and "-1335.3" in w for w in warnings)
    # I_x + I_z = 1635 < I_y = 2130: no rigid body has these inertias.
    assert any("impossible" in w and "1635" in w for w in warnings)
    with pytest.raises(InputError, match="convention"):
        dc.decoupled_inertias(*args, convention="gillespie")


def test_textbook_decoupled_inertia_is_zero_exactly_at_index_one():
    rng = np.random.default_rng(3)
    for _ in range(20):
        m, a, b, l1, l2 = rng.uniform([300, 0.5, 0.5, 0.5, 0.5], [3000, 2, 2, 1, 1])
        args = (m, m * l1 * l2, m * a * b, m * a * b, a, b, l2, l1)
        assert all(v == pytest.approx(1.0, rel=EXACT) for v in dc.dynamic_indices(*args).values())
        inertia = dc.decoupled_inertias(*args, convention="textbook")
        assert all(abs(v) <= EXACT * m * a * b for v in inertia.values())
        # At index 1 no decoupled inertia is negative (round-off is not a warning).
        assert not [w for w in dc.inertia_warnings(*args) if w.startswith("decoupled")]


# --------------------------------------------------------------------------------------------
# Sign conventions: the one conversion, tested against the paper's own equations


def test_paper_order_and_roll_sign_conversion():
    values = np.array([10.0, 20.0, 30.0, 40.0])  # CORNERS order
    paper = dc.to_paper_order(values)
    for corner, index in PAPER_CORNER_INDEX.items():
        assert paper[index - 1] == values[CORNERS.index(corner)]
    assert np.array_equal(dc.from_paper_order(paper), values)
    batch = np.arange(12.0).reshape(4, 3)
    assert np.array_equal(dc.from_paper_order(dc.to_paper_order(batch)), batch)
    assert dc.roll_to_paper(0.1) == -0.1 and dc.roll_from_paper(dc.roll_to_paper(0.3)) == 0.3


def _paper_eqs_6_to_9(z, theta, phi_paper, lf, lr, l1, l2):
    """Eqs. 6-9 as printed, paper order 1..4."""
    return np.array(
        [
            z - lf * theta + l1 * phi_paper,
            z - lf * theta - l2 * phi_paper,
            z + lr * theta + l1 * phi_paper,
            z + lr * theta - l2 * phi_paper,
        ]
    )


def test_corner_vertical_motion_is_paper_eqs_6_to_9_and_iso_rotation():
    rng = np.random.default_rng(5)
    lf, lr, l1, l2 = 1.1, 1.5, 0.75, 0.85
    heave, roll, pitch = rng.normal(size=(3, 7)) * [[0.01], [0.002], [0.003]]
    ours = dc.corner_vertical_motion(heave, roll, pitch, lf, lr, l2, l1)
    literal = _paper_eqs_6_to_9(heave, pitch, dc.roll_to_paper(roll), lf, lr, l1, l2)
    assert np.allclose(dc.to_paper_order(ours), literal, rtol=EXACT, atol=EXACT)
    # ISO 8855 by exact rotation: roll about +x (y towards z), pitch about +y (z towards x).
    # small: the linear kinematics hold to O(angle^2) ~ 1e-14; the difference quotient
    # (R p - p) / angle loses ~1e-16 / angle = 1e-9 to cancellation: abs 1e-6 below
    angle = 1e-7
    x, y = dc.corner_positions(lf, lr, l2, l1)
    for i in range(4):
        p = np.array([x[i], y[i], 0.0])
        rx = np.array(
            [[1, 0, 0], [0, np.cos(angle), -np.sin(angle)], [0, np.sin(angle), np.cos(angle)]]
        )
        ry = np.array(
            [[np.cos(angle), 0, np.sin(angle)], [0, 1, 0], [-np.sin(angle), 0, np.cos(angle)]]
        )
        dz_roll = (rx @ p - p)[2] / angle
        dz_pitch = (ry @ p - p)[2] / angle
        assert dc.corner_vertical_motion(0, 1, 0, lf, lr, l2, l1)[i] == pytest.approx(
            dz_roll, abs=1e-6
        )
        assert dc.corner_vertical_motion(0, 0, 1, lf, lr, l2, l1)[i] == pytest.approx(
            dz_pitch, abs=1e-6
        )
    # Positive ISO roll lifts the left corners; positive pitch lowers the front.
    lifted = dc.corner_vertical_motion(0, 0.01, 0, lf, lr, l2, l1)
    assert lifted[CORNERS.index("front_left")] > 0 > lifted[CORNERS.index("front_right")]
    nose = dc.corner_vertical_motion(0, 0, 0.01, lf, lr, l2, l1)
    assert nose[CORNERS.index("front_left")] < 0 < nose[CORNERS.index("rear_left")]


def test_corner_kinematics_agree_with_the_assembler():
    vehicle = load_vehicle("wu2020")
    b = vehicle.body
    lengths = (b.cg_to_front_axle, b.cg_to_rear_axle, b.cg_to_left_wheels, b.cg_to_right_wheels)
    q = {"heave": 0.013, "lateral": -0.02, "roll": 0.004, "pitch": -0.006, "yaw": 0.003}
    vertical = dc.corner_vertical_motion(q["heave"], q["roll"], q["pitch"], *lengths)
    heights = [vehicle.corners[c].roll_center_height - b.cg_height for c in CORNERS]
    lateral = dc.corner_lateral_motion(q["lateral"], q["roll"], q["yaw"], *lengths, heights=heights)
    for i, corner in enumerate(CORNERS):
        x, y = vehicle.corner_position(corner)
        expected = sum(v * q[k] for k, v in assembly.body_point_vertical(x, y).items())
        assert vertical[i] == pytest.approx(expected, rel=EXACT)
        expected = sum(v * q[k] for k, v in assembly.body_point_lateral(x, heights[i]).items())
        assert lateral[i] == pytest.approx(expected, rel=EXACT)
    s = vehicle.seat
    seat = dc.seat_vertical_motion(q["heave"], q["roll"], q["pitch"], s.x, s.y)
    expected = sum(v * q[k] for k, v in assembly.body_point_vertical(s.x, s.y).items())
    assert seat == pytest.approx(expected, rel=EXACT)


def test_seat_eq_10_as_printed_is_the_negative_of_the_seat_point():
    # README erratum 3. Literal Eq. 10: z_cp = -z_c + l_4 theta_c + l_3 phi_c (paper roll).
    l4, l3 = 0.25, 0.45
    z, roll, pitch = 0.01, 0.003, -0.002
    literal = -z + l4 * pitch + l3 * dc.roll_to_paper(roll)
    printed = dc.seat_vertical_motion(z, roll, pitch, l4, l3, paper=True)
    corrected = dc.seat_vertical_motion(z, roll, pitch, l4, l3)
    assert printed == pytest.approx(literal, rel=EXACT)
    assert corrected == pytest.approx(-literal, rel=EXACT)


def test_lateral_eqs_11_to_14_as_printed_versus_a_real_roll():
    lf, lr, l1, l2 = 1.1, 1.5, 0.8, 0.7
    y, roll, yaw = 0.02, 0.01, -0.004
    phi = dc.roll_to_paper(roll)
    literal = np.array(  # Eqs. 11-14 as printed, paper order
        [y + lf * yaw + l1 * phi, y + lf * yaw - l2 * phi, y - lr * yaw + l1 * phi,
         y - lr * yaw - l2 * phi]
    )  # fmt: skip
    printed = dc.corner_lateral_motion(y, roll, yaw, lf, lr, l2, l1, paper=True)
    assert np.allclose(dc.to_paper_order(printed), literal, rtol=EXACT)
    # A real roll about x moves a point at height h sideways by -h * roll (exact rotation),
    # whatever its lateral offset (README erratum 4).
    heights = np.array([-0.45, -0.45, -0.43, -0.43])
    angle = 1e-7
    x, yy = dc.corner_positions(lf, lr, l2, l1)
    rx = np.array(
        [[1, 0, 0], [0, np.cos(angle), -np.sin(angle)], [0, np.sin(angle), np.cos(angle)]]
    )
    for i in range(4):
        p = np.array([x[i], yy[i], heights[i]])
        dy = (rx @ p - p)[1] / angle
        ours = dc.corner_lateral_motion(0, 1, 0, lf, lr, l2, l1, heights=heights)[i]
        assert ours == pytest.approx(dy, abs=1e-6)  # O(angle) linearisation error
    with pytest.raises(InputError, match="heights"):
        dc.corner_lateral_motion(y, roll, yaw, lf, lr, l2, l1)


def test_rigid_body_from_vehicle():
    vehicle = load_vehicle("wu2020")
    body = dc.rigid_body(vehicle)
    assert body.seat_x == vehicle.seat.x and body.seat_y == vehicle.seat.y
    assert body.force_heights[0] == pytest.approx(0.10 - 0.55)
    assert body.force_heights[3] == pytest.approx(0.12 - 0.55)
    assert not dc.rigid_body(vehicle, seat=False).has_seat
    assert not dc.rigid_body(load_vehicle("mpe2023")).has_seat
    assert dc.is_paper_body(vehicle) and not dc.is_paper_body(load_vehicle("mpe2023"))


def test_models_corner_masses_unchanged_api():
    # decouple reuses models.corner_masses for the vehicle-level numbers; both are checked
    # against the lever rule written out (the report had only been compared with the
    # function it calls: a 1 % error in both passed).
    vehicle = load_vehicle("mpe2023")
    b = vehicle.body
    along = {"front": b.cg_to_rear_axle, "rear": b.cg_to_front_axle}
    across = {"left": b.cg_to_right_wheels, "right": b.cg_to_left_wheels}
    by_hand = {
        c: b.mass * along[c.split("_")[0]] / vehicle.wheelbase
        * across[c.split("_")[1]] / vehicle.track_width
        for c in CORNERS
    }  # fmt: skip
    for masses in (dc.decoupling_report(vehicle).corner_masses, models.corner_masses(vehicle)):
        assert masses == pytest.approx(by_hand, rel=EXACT)


def test_signed_coordinates_for_distances_are_refused():
    # The lengths are distances from the CG (> 0), as l_f, l_r, l_1, l_2 in the paper; the
    # ISO coordinates of the rear axle (x = -l_r) and the right wheels (y = -l_1) are
    # negative. Given those, Eqs. 25-28 had returned masses of -inf..+inf (track 0) or
    # negative masses summing to m_c, and Eqs. 21-24 a decoupled pitch inertia of
    # I_y + m l_f l_r = 4080.3 kg m^2 that looks plausible: refused, naming the argument.
    args = (1182.0, 1020.0, 2130.0, 615.0, 1.1, -1.5, 0.8, 0.8)
    for function in (dc.decoupled_inertias, dc.dynamic_indices):
        with pytest.raises(InputError, match=r"cg_to_rear_axle = -1\.5: must be"):
            function(*args)
    with pytest.raises(InputError, match=r"cg_to_right_wheels = -0\.8: must be"):
        dc.equivalent_corner_masses(1182.0, 1.1, 1.5, 0.8, -0.8)
    with pytest.raises(InputError, match=r"cg_to_rear_axle = -1\.5: must be"):
        dc.corner_positions(1.1, -1.5, 0.8, 0.8)
    with pytest.raises(InputError, match=r"cg_to_front_axle = 0\.0: must be"):
        dc.dynamic_indices(1182.0, 1020.0, 2130.0, 615.0, 0.0, 1.5, 0.8, 0.8)  # was 1/0
    with pytest.raises(InputError, match=r"roll_inertia = 0\.0: must be"):
        dc.corner_accelerance(1182.0, 0.0, 2130.0, 1.1, 1.5, 0.8, 0.8)  # was 1/0
    with pytest.raises(InputError, match=r"mass = -1182\.0: must be"):
        dc.RigidBody(-1182.0, 1020.0, 2130.0, 615.0, 1.1, 1.5, 0.8, 0.8)
    with pytest.raises(InputError, match=r"mass = nan: must be"):
        dc.equivalent_corner_masses(float("nan"), 1.1, 1.5, 0.8, 0.8)
    # Positive values, numpy scalars too, still go through.
    masses = dc.equivalent_corner_masses(np.float64(1182.0), 1.1, 1.5, np.float64(0.8), 0.8)
    assert masses.sum() == pytest.approx(1182.0, rel=EXACT)
