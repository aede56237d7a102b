"""Control laws, actuator limits and controller specs (ridecast.control.laws / feedback)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ridecast.control import (
    LQR,
    Actuator,
    ContinuousSkyhook,
    Groundhook,
    Hybrid,
    OnOffSkyhook,
    Passive,
    Skyhook,
    feedback,
    limit_force,
    parse_controller,
    plant,
)
from ridecast.control.laws import PARAMETER_UNITS
from ridecast.control.simulation import prepare_model
from ridecast.errors import InputError
from ridecast.models import build


def test_parse_controller_examples():
    assert parse_controller("passive") == Passive()
    assert parse_controller("skyhook:c_sky=2500,f_max=2000") == Skyhook(
        c_sky=2500.0, actuator=Actuator(f_max=2000.0)
    )
    assert parse_controller("lqr:comfort_weight=1,travel_weight=1e4,f_max=2000") == LQR(
        comfort_weight=1.0, travel_weight=1e4, actuator=Actuator(f_max=2000.0)
    )
    assert parse_controller("semi_skyhook:c_min=300,c_max=4000") == OnOffSkyhook(300.0, 4000.0)
    assert parse_controller(" Hybrid : alpha=0.25, f_min=200, time_constant=0.01") == Hybrid(
        alpha=0.25, actuator=Actuator(f_min=200.0, time_constant=0.01)
    )
    assert parse_controller("lqr:reference=inertial").reference == "inertial"


@pytest.mark.parametrize(
    ("spec", "expected"),
    [
        ("bogus", "names: passive, skyhook, groundhook, hybrid, semi_skyhook"),
        ("skyhook:c_ground=1", "skyhook takes c_sky, f_max, f_min, time_constant"),
        ("skyhook:c_ground=1", "unknown parameter 'c_ground'"),
        ("skyhook:c_sky", "parameter 'c_sky' has no value"),
        ("skyhook:c_sky=", "parameter 'c_sky' has no value"),
        ("skyhook:c_sky=1,f_max=2000,c_sky=2", "parameter 'c_sky' given twice"),
        ("skyhook:c_sky=abc", "c_sky = 'abc' is not a number"),
        ("skyhook:c_sky=-1", "c_sky [N s/m] = -1.0: must be a finite number >= 0"),
        ("semi_skyhook:c_min=500,c_max=100", "must not exceed c_max"),
        ("hybrid:alpha=2", "alpha = 2.0: must be in [0, 1]"),
        ("skyhook:f_max=100,f_min=200", "f_min = 200.0 N must be below f_max"),
        ("lqr:force_weight=0", "force_weight = 0.0: must be a finite number > 0"),
        ("", "empty"),
    ],
)
def test_parse_controller_errors_name_the_rule(spec, expected):
    with pytest.raises(InputError) as error:
        parse_controller(spec)
    assert expected in str(error.value)


def test_limit_force_saturation_then_dead_band():
    force = np.array([-5000.0, -1500.0, -150.0, 0.0, 199.9, 200.0, 2500.0])
    out = limit_force(force, np.full(7, 2000.0), np.full(7, 200.0))
    np.testing.assert_array_equal(out, [-2000.0, -1500.0, 0.0, 0.0, 0.0, 200.0, 2000.0])


def _velocity_state(model, rng):
    """A random state and the body-point / wheel velocities of each corner, from geometry."""
    x = rng.normal(size=(2 * model.n_dofs, 3))
    q_dot = dict(zip(model.dofs, x[model.n_dofs :], strict=True))
    body, wheel = {}, {}
    for corner in model.corners:
        px, py = model.vehicle.corner_position(corner)
        # Body point vertical velocity (ISO 8855): heave' + y roll' - x pitch'.
        body[corner] = q_dot["heave"] + py * q_dot["roll"] - px * q_dot["pitch"]
        wheel[corner] = q_dot[f"{corner}_wheel"]
    return x, body, wheel


@pytest.mark.parametrize("name", ["full7", "full8", "full14"])
def test_active_laws_on_full_car_use_the_body_point_above_each_wheel(wu2020, name):
    model = build(wu2020, name)
    the_plant = plant(model)
    x, body, wheel = _velocity_state(model, np.random.default_rng(3))
    road = np.zeros((2 * the_plant.n_road, 3))
    cases = {
        Skyhook(c_sky=2500.0): lambda c: -2500.0 * body[c],
        Groundhook(c_ground=1500.0): lambda c: 1500.0 * wheel[c],
        Hybrid(c_sky=2000.0, c_ground=1000.0, alpha=0.3): lambda c: (
            0.3 * -2000.0 * body[c] + 0.7 * 1000.0 * wheel[c]
        ),
        Passive(): lambda c: 0.0 * body[c],
    }
    for law, expected in cases.items():
        forces = feedback(the_plant, law).target(x, road)
        for i, corner in enumerate(the_plant.corners):
            # Identical arithmetic up to summation order: 1e-12 relative.
            np.testing.assert_allclose(forces[i], expected(corner), rtol=1e-12, atol=1e-12)


def test_mixed_corners_realise_each_laws_own_force(wu2020):
    # Semi-active, active and passive corners in one Feedback: every corner's realised force
    # is its own law's, from the geometry (travel rate = body point - wheel velocity).
    model = build(wu2020, "full8")
    laws = {
        "front_left": OnOffSkyhook(c_min=300.0, c_max=4000.0, actuator=Actuator(800.0)),
        "front_right": Skyhook(c_sky=2500.0, actuator=Actuator(f_max=700.0, f_min=50.0)),
        "rear_left": ContinuousSkyhook(c_sky=2500.0, c_min=300.0, c_max=4000.0),
    }
    the_plant = plant(prepare_model("full8", wu2020, laws))
    fb = feedback(the_plant, laws)
    x, body, wheel = _velocity_state(model, np.random.default_rng(5))
    road = np.zeros((2 * the_plant.n_road, x.shape[1]))
    forces = dict(zip(the_plant.corners, fb.force(x, fb.target(x, road)), strict=True))
    rate = {c: body[c] - wheel[c] for c in body}
    on_off = np.where(body["front_left"] * rate["front_left"] > 0, 4000.0, 300.0)
    expected = {
        "front_left": np.clip(-on_off * rate["front_left"], -800.0, 800.0),
        "front_right": limit_force(-2500.0 * body["front_right"], 700.0, 50.0),
        "rear_left": -laws["rear_left"].coefficient(body["rear_left"], rate["rear_left"])
        * rate["rear_left"],
        "rear_right": np.zeros(x.shape[1]),
    }
    for corner, force in expected.items():
        # The same arithmetic up to summation order: 1e-12 relative.
        np.testing.assert_allclose(forces[corner], force, rtol=1e-12, atol=1e-9, err_msg=corner)


@pytest.mark.parametrize("actuator", [Actuator(), Actuator(f_max=600.0)], ids=str)
def test_semi_active_dampers_everywhere_realise_the_limited_damper_force(wu2020, actuator):
    # On/off dampers at every corner: F = limit(-c v_r) with the saturation (a damper has no
    # dead band); a device value below zero (only rounding could make one) gives no force.
    law = OnOffSkyhook(c_min=300.0, c_max=4000.0, actuator=actuator)
    the_plant = plant(prepare_model("full8", wu2020, law))
    fb = feedback(the_plant, law)
    x, body, wheel = _velocity_state(build(wu2020, "full8"), np.random.default_rng(6))
    road = np.zeros((2 * the_plant.n_road, x.shape[1]))
    forces = fb.force(x, fb.target(x, road))
    f_max, f_min = actuator.f_max or np.inf, actuator.f_min or 0.0
    for i, corner in enumerate(the_plant.corners):
        rate = body[corner] - wheel[corner]
        c = np.where(body[corner] * rate > 0, 4000.0, 300.0)
        expected = limit_force(-c * rate, np.full(c.shape, f_max), np.full(c.shape, f_min))
        np.testing.assert_allclose(forces[i], expected, rtol=1e-12, atol=1e-9, err_msg=corner)
    assert np.all(fb.force(x, -np.ones_like(forces)) == 0.0)


def test_semi_active_coefficient_and_force_are_dissipative():
    rng = np.random.default_rng(7)
    body, rate = rng.normal(size=(2, 10000))
    on_off = OnOffSkyhook(c_min=300.0, c_max=4000.0)
    continuous = ContinuousSkyhook(c_sky=2500.0, c_min=300.0, c_max=4000.0)
    c_on_off = on_off.coefficient(body, rate)
    np.testing.assert_array_equal(c_on_off, np.where(body * rate > 0, 4000.0, 300.0))
    c_cont = continuous.coefficient(body, rate)
    assert np.all((c_cont >= 300.0) & (c_cont <= 4000.0))
    # Where the skyhook force is dissipative and within range the damper reproduces it.
    inside = (body * rate > 0) & (2500.0 * body / rate > 300.0) & (2500.0 * body / rate < 4000)
    assert inside.sum() > 1000
    np.testing.assert_allclose(-c_cont[inside] * rate[inside], -2500.0 * body[inside], rtol=1e-12)
    assert np.all(-c_cont * rate * rate <= 0.0)


def test_per_corner_mapping_and_whole_vehicle_lqr(wu2020):
    model = build(wu2020, "full7")
    the_plant = plant(model)
    fb = feedback(the_plant, {"front_left": Skyhook(c_sky=1000.0)})
    assert [type(law).__name__ for law in fb.laws] == ["Skyhook", *["Passive"] * 3]
    with pytest.raises(InputError, match="whole-vehicle law"):
        feedback(the_plant, {"front_left": LQR()})
    with pytest.raises(InputError, match="actuator corners are front_left"):
        feedback(the_plant, {"front": Skyhook()})


@pytest.mark.parametrize(("name", "corner"), [("full8", "rear_left"), ("half", "front")])
def test_semi_active_damper_replaces_the_passive_damper(wu2020, name, corner):
    passive = build(wu2020, name)
    fitted = prepare_model(name, wu2020, {corner: OnOffSkyhook()})
    the_plant = plant(passive)
    g = the_plant.model.actuator_matrix[:, the_plant.corners.index(corner)]
    # The passive damper of that corner contributes c g g^T; fitting the semi-active damper
    # removes exactly that (the half car's axle damper is the sum of its two corners).
    wheels = [c for c in wu2020.corners if c == corner or c.startswith(corner + "_")]
    c_passive = sum(wu2020.corners[c].damping for c in wheels)
    # entries of O(1e4) N s/m subtracted: round-off of ~1e-12, 1e-9 with margin
    np.testing.assert_allclose(
        passive.damping_matrix - fitted.damping_matrix, c_passive * np.outer(g, g), atol=1e-9
    )
    np.testing.assert_array_equal(passive.stiffness_matrix, fitted.stiffness_matrix)


def test_active_laws_drop_the_passive_parts():
    # one rule for rig and forecast: a Passive law or a None entry is a passive corner
    from ridecast.control import Passive, Skyhook, active_laws

    sky = Skyhook(c_sky=2500.0)
    assert active_laws(None) is None and active_laws(Passive()) is None
    assert active_laws(sky) is sky
    assert active_laws({"front_left": Passive(), "rear_left": None}) is None
    assert active_laws({"front_left": sky, "front_right": Passive()}) == {"front_left": sky}


def test_numpy_numbers_are_numbers(wu2020):
    # np.int64(2500) and np.float32(2500) were refused as "must be a finite number >= 0".
    from ridecast.control import simulate_controlled
    from ridecast.road.wheels import WheelInputs

    assert Skyhook(c_sky=np.int64(2500)) == Skyhook(c_sky=2500.0)
    assert Skyhook(c_sky=np.float32(2500)) == Skyhook(c_sky=2500.0)
    given = OnOffSkyhook(
        c_min=np.float32(300), c_max=np.int64(4000), actuator=Actuator(f_max=np.float64(2000))
    )
    t = np.arange(0.0, 0.3, 0.002)
    z = np.tile(0.01 * np.sin(2 * np.pi * 2.0 * t), (4, 1))
    zd = np.tile(0.01 * 2 * np.pi * 2.0 * np.cos(2 * np.pi * 2.0 * t), (4, 1))
    inputs = WheelInputs(time=t, vertical=z, vertical_velocity=zd)
    floats = OnOffSkyhook(c_min=300.0, c_max=4000.0, actuator=Actuator(f_max=2000.0))
    ours = simulate_controlled("quarter", wu2020, inputs, given)
    reference = simulate_controlled("quarter", wu2020, inputs, floats)
    assert np.array_equal(ours.values, reference.values)  # the same numbers, bit for bit
    with pytest.raises(InputError, match="c_sky"):
        Skyhook(c_sky=True)  # a bool is still not a coefficient
    with pytest.raises(InputError, match=r"c_sky \[N s/m\] = (np\.float32\()?nan"):
        Skyhook(c_sky=np.float32("nan"))


@pytest.mark.parametrize(
    "cls", [Passive, Skyhook, Groundhook, Hybrid, OnOffSkyhook, ContinuousSkyhook, LQR]
)
@pytest.mark.parametrize("actuator", [None, "x", {"f_max": 2000.0}])
def test_the_actuator_must_be_an_actuator(cls, actuator):
    # Skyhook(actuator=None) or actuator='x' was taken, then failed at run time with an
    # AttributeError.
    with pytest.raises(
        InputError, match=rf"actuator = {actuator!r}: must be a ridecast\.control\.Actuator"
    ):
        cls(actuator=actuator)


def test_with_actuator_names_an_unknown_limit():
    # A misspelt limit had raised a bare TypeError from dataclasses.replace.
    with pytest.raises(InputError, match=r"unknown limit\(s\) 'fmax'; allowed: f_max, f_min"):
        Skyhook().with_actuator(fmax=1000.0)
    assert Skyhook().with_actuator(f_max=1000.0).actuator.f_max == 1000.0


def test_lqr_gain_needs_an_lqr_law_and_a_plant(wu2020):
    # lqr_gain(plant, Skyhook()) failed with an AttributeError (no comfort_weight).
    from ridecast.control import lqr_gain

    the_plant = plant(build(wu2020, "quarter"))
    with pytest.raises(InputError, match=r"law = Skyhook\(.*\): lqr_gain needs an LQR law"):
        lqr_gain(the_plant, Skyhook())
    with pytest.raises(
        InputError, match=r"plant: a LinearModel: must be a ridecast\.control\.Plant"
    ):
        lqr_gain(build(wu2020, "quarter"), LQR())


def test_describe_says_the_law_for_an_engineer():
    # The case-study report had shown the law as its repr, "Skyhook(c_sky=3000.0,
    # actuator=Actuator(f_max=2000.0, f_min=200.0, time_constant=None))".
    law = parse_controller("skyhook:c_sky=3000,f_max=2000,f_min=200")
    assert law.describe() == (
        "skyhook: F = -c_sky v_b (F > 0 extending the suspension, v_b the body's velocity above "
        "the wheel, z up), c_sky = 3000 N s/m; actuator |F| <= 2000 N, dead band 200 N (smaller "
        "commands give 0)"
    )
    # Every formula says its signs (the module docstring's): "F = c_ground v_w" and
    # "v_b v_r > 0" had read either way, v_r being compression-positive in many textbooks.
    for cls in (Skyhook, Groundhook, Hybrid):
        assert "F > 0 extending the suspension" in cls().describe() and "z up" in cls.formula
    for cls in (OnOffSkyhook, ContinuousSkyhook):
        assert "v_r = v_b - v_w the travel rate, > 0 extending" in cls().describe()
    assert (
        Skyhook()
        .describe()
        .endswith("c_sky = 2500 N s/m; ideal actuator (no force limit, dead band or lag)")
    )
    damper = OnOffSkyhook(actuator=Actuator(f_max=3000.0, time_constant=0.01))
    assert damper.describe().endswith(
        "c_min = 300 N s/m, c_max = 4000 N s/m; damper blow-off at 3000 N, "
        "valve lag on the damping coefficient tau = 0.01 s"
    )
    # A damper has no dead band to be without (f_min is refused for one), and its lag acts
    # on its coefficient, not its force (Actuator's docstring).
    assert OnOffSkyhook().describe().endswith("; ideal damper (no blow-off or valve lag)")
    assert "reference = inertial" in LQR(reference="inertial").describe()
    for cls in (Passive, Skyhook, Groundhook, Hybrid, OnOffSkyhook, ContinuousSkyhook, LQR):
        law = cls()
        text = law.describe()
        assert text.startswith(f"{cls.spec_name}: {cls.formula}")
        assert f"{cls.__name__}(" not in text and "None" not in text  # no repr
        for item in dataclasses.fields(law):  # every parameter, with its unit
            value = getattr(law, item.name)
            if item.name == "actuator" or isinstance(value, str):
                continue
            unit = PARAMETER_UNITS.get(item.name)
            assert unit or item.name == "alpha", (cls, item.name)  # alpha is a share [-]
            assert f"{item.name} = {value:g}{' ' + unit if unit else ''}" in text, (cls, item)
