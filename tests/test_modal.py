"""Modal analysis and ``ridecast modes``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import random_vehicle, replace_corners
from ridecast import models
from ridecast.cli import main
from ridecast.modal import modes


def test_single_dof_closed_form(wu2020):
    """A quarter car on a rigid tyre is a 1-DOF oscillator: w_n = sqrt(k/m),
    zeta = c / (2 sqrt(k m)); the stiff tyre leaves a relative error of order k_s/k_t."""
    stiff = replace_corners(wu2020, tire_stiffness=1e12)
    spec = stiff.corners["front_left"]
    body_mode = modes(models.quarter_car(stiff, sprung_mass=300.0))[0]
    k, c, m = spec.spring_stiffness, spec.damping, 300.0
    assert body_mode.natural_frequency_hz == pytest.approx(np.sqrt(k / m) / (2 * np.pi), rel=1e-6)
    assert body_mode.undamped_frequency_hz == pytest.approx(np.sqrt(k / m) / (2 * np.pi), rel=1e-6)
    assert body_mode.damping_ratio == pytest.approx(c / (2 * np.sqrt(k * m)), rel=1e-6)
    assert body_mode.damped_frequency_hz == pytest.approx(
        body_mode.natural_frequency_hz * np.sqrt(1 - body_mode.damping_ratio**2), rel=1e-9
    )


def test_modes_sorted_and_shapes_normalised(wu2020):
    found = modes(models.full8(wu2020))
    frequencies = [m.natural_frequency_hz for m in found]
    assert frequencies == sorted(frequencies)
    for mode in found:
        assert mode.shape[mode.dominant_dof] == pytest.approx(1.0)
        assert sum(mode.energy_share.values()) == pytest.approx(1.0)
        assert max(mode.energy_share, key=mode.energy_share.get) == mode.dominant_dof
    assert [m.dominant_dof for m in found[4:]] == [
        "front_left_wheel",
        "front_right_wheel",
        "rear_left_wheel",
        "rear_right_wheel",
    ]
    assert found[3].dominant_dof == "seat"


def test_quarter_car_against_its_characteristic_polynomial(wu2020):
    """2-DOF quarter car, from its own equations rather than the state matrix:
    det(M s^2 + C s + K) = m_s m_u s^4 + (m_s (c_s + c_t) + m_u c_s) s^3
    + (m_s (k_s + k_t) + m_u k_s + c_s c_t) s^2 + (c_s k_t + c_t k_s) s + k_s k_t = 0, and
    undamped: m_s m_u w^4 - (m_s (k_s + k_t) + m_u k_s) w^2 + k_s k_t = 0. The tyre damping
    is set non-zero so every coefficient is exercised; agreement at round-off (1e-9)."""
    car = replace_corners(wu2020, tire_damping=300.0)
    spec = car.corners["front_left"]
    ms, mu = 341.0, spec.unsprung_mass
    ks, cs, kt, ct = spec.spring_stiffness, spec.damping, spec.tire_stiffness, spec.tire_damping
    coefficients = [
        ms * mu,
        ms * (cs + ct) + mu * cs,
        ms * (ks + kt) + mu * ks + cs * ct,
        cs * kt + ct * ks,
        ks * kt,
    ]
    roots = np.roots(coefficients)
    roots = roots[roots.imag > 0]
    roots = roots[np.argsort(np.abs(roots))]
    found = modes(models.quarter_car(car, sprung_mass=ms))
    for root, mode in zip(roots, found, strict=True):
        assert mode.natural_frequency_hz == pytest.approx(abs(root) / (2 * np.pi), rel=1e-9)
        assert mode.damped_frequency_hz == pytest.approx(root.imag / (2 * np.pi), rel=1e-9)
        assert mode.damping_ratio == pytest.approx(-root.real / abs(root), rel=1e-9)
    b = ms * (ks + kt) + mu * ks
    squares = (b + np.array([-1.0, 1.0]) * np.sqrt(b * b - 4 * ms * mu * ks * kt)) / (2 * ms * mu)
    undamped = np.sqrt(squares) / (2 * np.pi)
    assert [m.undamped_frequency_hz for m in found] == pytest.approx(undamped, rel=1e-9)
    # |lambda| is not the undamped frequency of a coupled damped system: 1.8 % apart here.
    assert found[0].natural_frequency_hz / found[0].undamped_frequency_hz - 1 > 0.01


def test_a_statically_unstable_car_still_shows_its_modes(wu2020):
    # Soft springs under a high CG: the weight's overturning moment beats the roll stiffness
    # (K indefinite). normal_modes refuses, but modes() still shows the diverging root,
    # the diagnosis, with no undamped pairing.
    import dataclasses

    soft = replace_corners(wu2020, spring_stiffness=4000.0, roll_center_height=0.0)
    soft = soft.replace(body=dataclasses.replace(soft.body, cg_height=0.9))
    found = modes(models.full14(soft))
    assert all(m.undamped_frequency_hz is None for m in found)
    assert any(m.damped_frequency_hz == 0.0 and m.damping_ratio == -1.0 for m in found)
    eigenvalues = np.linalg.eigvals(models.full14(soft).state_space().A)
    assert eigenvalues.real.max() > 0  # the premise: it is unstable


def test_an_overturning_instability_names_the_cg_height(wu2020):
    import dataclasses

    from ridecast.modal import static_instability

    # A CG height typed in cm (55 for 0.55 m) passes the vehicle checks; full14 then said
    # only "statically unstable, mostly lateral", not what makes it so.
    tall = wu2020.replace(body=dataclasses.replace(wu2020.body, cg_height=55.0))
    text = static_instability(models.full14(tall))
    assert "overturns it about its roll axis (body.cg_height = 55 m above roll centres at" in text
    assert "0.1-0.12 m" in text and "in m" in text
    assert static_instability(models.full14(wu2020)) is None  # the preset is stable
    # a quarter car's instability (no overturning element) is not blamed on the CG
    model = models.quarter_car(wu2020)
    unstable = type(model).__new__(type(model))
    unstable.__dict__.update(model.__dict__)
    object.__setattr__(unstable, "stiffness_matrix", -model.stiffness_matrix)
    assert "cg_height" not in static_instability(unstable)


def test_normal_modes_reject_an_unstable_stiffness(wu2020):
    from ridecast.errors import InputError
    from ridecast.modal import normal_modes

    model = models.quarter_car(wu2020)
    unstable = type(model).__new__(type(model))
    unstable.__dict__.update(model.__dict__)
    object.__setattr__(unstable, "stiffness_matrix", -model.stiffness_matrix)
    with pytest.raises(InputError, match="not positive semi-definite"):
        normal_modes(unstable)


def test_overdamped_mode_reported_with_zeta_one(wu2020):
    heavy = replace_corners(wu2020, damping=2e5)
    found = modes(models.quarter_car(heavy))
    real = [m for m in found if m.damped_frequency_hz == 0.0]
    assert real and all(m.damping_ratio == 1.0 for m in real)
    # The oscillating root (the wheel on its tyre, 3.65 Hz) pairs with an undamped normal
    # mode before any real root does; of the two real roots one takes the other normal mode.
    oscillating = [m for m in found if m.damped_frequency_hz > 0.0]
    assert len(oscillating) == 1 and oscillating[0].undamped_frequency_hz is not None
    assert sum(m.undamped_frequency_hz is None for m in real) == 1
    # Every eigenvalue is accounted for: complex pairs once, real roots singly.
    assert sum(1 if m.damped_frequency_hz == 0 else 2 for m in found) == 4


def test_modes_json_shape(capsys):
    assert main(["modes", "--vehicle", "wu2020", "--model", "full8", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert set(document) == {"model", "dofs", "modes"}
    assert document["model"] == "full8"
    assert document["dofs"][0] == "heave" and document["dofs"][-1] == "seat"
    assert len(document["modes"]) == 8
    for mode in document["modes"]:
        assert set(mode) == {
            "natural_frequency_hz",
            "undamped_frequency_hz",
            "damped_frequency_hz",
            "damping_ratio",
            "dominant_dof",
            "label",
            "shape",
            "energy_share",
        }
        assert set(mode["shape"]) == set(document["dofs"])
        # the table's share, which the JSON had lacked: kinetic energy, summing to 1
        assert set(mode["energy_share"]) == set(document["dofs"])
        assert sum(mode["energy_share"].values()) == pytest.approx(1.0, abs=1e-12)
        assert max(mode["energy_share"], key=mode["energy_share"].get) == mode["dominant_dof"]
    frequencies = [m["natural_frequency_hz"] for m in document["modes"]]
    assert frequencies == sorted(frequencies)


def test_modes_quarter_options(capsys):
    assert (
        main(
            [
                "modes",
                "--model",
                "quarter",
                "--corner",
                "rear_left",
                "--sprung-mass",
                "300",
                "--json",
            ]
        )
        == 0
    )
    document = json.loads(capsys.readouterr().out)
    assert document["dofs"] == ["heave", "rear_left_wheel"]
    assert main(["modes", "--model", "full8", "--corner", "rear_left"]) == 2
    assert "--corner" in capsys.readouterr().err
    assert main(["modes", "--model", "quarter", "--corner", "middle"]) == 2
    assert "corner 'middle'" in capsys.readouterr().err
    assert main(["modes", "--model", "quarter", "--sprung-mass", "-3"]) == 2
    assert "--sprung-mass = -3.0: must be > 0" in capsys.readouterr().err


@pytest.mark.parametrize("mass", ["1e-9", "2e6", "nan"])
def test_sprung_mass_option_obeys_the_vehicle_file_rule(capsys, mass):
    """--sprung-mass 1e-9 once gave a 2.86e11 Hz mode (exit 0); the option now takes the
    masses a vehicle file takes (finite, 1e-3..1e6 kg), with the same message."""
    assert main(["modes", "--model", "quarter", "--sprung-mass", mass]) == 2
    err = capsys.readouterr().err
    assert f"--sprung-mass = {float(mass)!r}: " in err
    assert "Traceback" not in err


def test_sprung_mass_rule_is_the_vehicle_files(capsys, wu2020):
    from ridecast.errors import InputError
    from ridecast.vehicle import loads_vehicle, preset_text

    rule = "1e-09: outside 0.001..1e+06 kg, beyond any road vehicle (check the units)"
    with pytest.raises(InputError) as in_file:
        loads_vehicle(preset_text("wu2020").replace("mass = 80.0", "mass = 1e-9"))
    assert f"seat.mass = {rule}" in str(in_file.value)
    with pytest.raises(InputError) as in_model:
        models.quarter_car(wu2020, sprung_mass=1e-9)
    assert str(in_model.value) == f"sprung_mass = {rule}"
    with pytest.raises(InputError, match="sprung_mass = True: must be a number"):
        models.quarter_car(wu2020, sprung_mass=True)
    for edge in ("0.001", "1e6"):  # the range's ends are in it
        assert main(["modes", "--model", "quarter", "--sprung-mass", edge, "--json"]) == 0
        assert json.loads(capsys.readouterr().out)["model"] == "quarter"


def test_full8_needs_a_seat(capsys):
    assert main(["modes", "--vehicle", "mpe2023", "--model", "full8"]) == 2
    err = capsys.readouterr().err
    assert "no [seat]" in err and "models without a seat: quarter, half, full7" in err


def test_table_output(capsys):
    assert main(["modes", "--model", "full14"]) == 0
    out = capsys.readouterr().out
    assert "full14, 14 DOF" in out
    assert len([line for line in out.splitlines() if line.strip()[:1].isdigit()]) == 14


def test_free_modes_of_the_body_model(wu2020):
    """The body model (heave, roll, pitch, seat; no corners) is free in heave, roll and
    pitch: three undamped double roots lambda = 0, which round-off split into roots of about
    1e-9 of the largest |lambda| (once reported as five 1e-9 Hz modes, zeta NaN or -1). They
    are three free modes, whose shapes are the rigid-body motions (the seat follows the body
    point at x, y: z_seat = z + y roll - x pitch, to round-off: 1e-12), beside the seat mode
    that normal_modes finds (3.212 Hz; the same eigenproblem solved two ways, 1e-9)."""
    from ridecast.modal import normal_modes

    model = models.body_model(wu2020)
    found = modes(model)  # warnings are errors: no 0/0
    assert len(found) == 4
    free, seat = found[:3], found[3]
    assert all(m.is_free and m.damping_ratio is None for m in free)
    assert all(m.natural_frequency_hz == m.damped_frequency_hz == 0.0 for m in free)
    assert all(m.undamped_frequency_hz == 0.0 for m in free)
    assert [m.dominant_dof for m in free] == ["heave", "roll", "pitch"]
    x, y = wu2020.seat.x, wu2020.seat.y
    expected = {"heave": 1.0, "roll": y, "pitch": -x}
    for mode in free:
        assert mode.shape[mode.dominant_dof] == 1.0
        assert mode.shape["seat"] == pytest.approx(expected[mode.dominant_dof], abs=1e-12)
    assert not seat.is_free and 0 < seat.damping_ratio < 1
    assert seat.dominant_dof == "seat"
    undamped, _ = normal_modes(model)
    assert list(undamped[:3]) == [0.0, 0.0, 0.0]
    assert seat.undamped_frequency_hz == pytest.approx(undamped[3], rel=1e-9)
    # On a free body the seat's relative motion is a 1-DOF oscillator of the reduced mass of
    # the seat and the body point under it (1 / m_p = 1 / m + y^2 / I_x + x^2 / I_y): |lambda|
    # = sqrt(k / m_r), zeta = c / (2 sqrt(k m_r)) (it had been 3.2117 Hz, the code's own
    # output); 1e-9: round-off (measured 1e-15).
    assert seat.natural_frequency_hz == pytest.approx(_seat_on_free_body(wu2020)[0], rel=1e-9)
    assert seat.damping_ratio == pytest.approx(_seat_on_free_body(wu2020)[1], rel=1e-9)


def _seat_on_free_body(vehicle):
    """Natural frequency [Hz] and damping ratio of a seat on a free rigid body, by hand."""
    b, s = vehicle.body, vehicle.seat
    point = 1 / b.mass + s.y**2 / b.roll_inertia + s.x**2 / b.pitch_inertia
    reduced = 1 / (1 / s.mass + point)
    return (
        np.sqrt(s.stiffness / reduced) / (2 * np.pi),
        s.damping / (2 * np.sqrt(s.stiffness * reduced)),
    )


def test_free_modes_without_any_spring(wu2020):
    """With no spring at all, every root is free and the largest |lambda| is 0: the body of
    a car without a seat (all six roots exactly 0) gives three free modes. A quarter car with
    its springs removed keeps its damper: lambda = 0 three times (two free modes) and the
    relative motion decaying at lambda = -c (1/m_s + 1/m_u), a real root (zeta = 1) whose
    shape is z_s / z_u = -m_u / m_s (momentum conserved); 1e-9: round-off."""
    from ridecast.vehicle import load_vehicle

    found = modes(models.body_model(load_vehicle("mpe2023")))
    assert [m.dominant_dof for m in found] == ["heave", "roll", "pitch"]
    assert all(m.is_free for m in found)

    model = models.quarter_car(wu2020, sprung_mass=341.0)
    springless = type(model).__new__(type(model))
    springless.__dict__.update(model.__dict__)
    object.__setattr__(springless, "stiffness_matrix", 0.0 * model.stiffness_matrix)
    found = modes(springless)
    assert [m.is_free for m in found] == [True, True, False]
    c, mu = wu2020.corners["front_left"].damping, wu2020.corners["front_left"].unsprung_mass
    decay = found[2]
    assert decay.natural_frequency_hz == pytest.approx(
        c * (1 / 341.0 + 1 / mu) / (2 * np.pi), rel=1e-9
    )
    assert decay.damping_ratio == 1.0 and decay.damped_frequency_hz == 0.0
    assert decay.shape["heave"] == pytest.approx(-mu / 341.0, rel=1e-9)


def test_slow_modes_beside_very_fast_ones_are_not_free(wu2020):
    """A free motion is found from K (K phi = 0), not from |lambda| alone: a quarter car with
    the extremes a vehicle file accepts (a 1e-3 kg wheel on a 1e13 N/m tyre: a 1.6e7 Hz wheel
    hop) keeps its 1.38 Hz body mode, 9e-8 of the largest |lambda|, below the 1e-6 round-off
    guard. On the rigid tyre the body mode is the 1-DOF oscillator's: w_n = sqrt(k/m),
    zeta = c / (2 sqrt(k m)), to the tyre's compliance k_s / k_t = 3e-9 and the round-off of
    a root 1e-7 of the largest (measured 1.5e-9): 1e-6."""
    extreme = replace_corners(wu2020, tire_stiffness=1e13, unsprung_mass=1e-3)
    found = modes(models.quarter_car(extreme, sprung_mass=341.0))
    assert not any(m.is_free for m in found) and len(found) == 2
    k, c = wu2020.corners["front_left"].spring_stiffness, wu2020.corners["front_left"].damping
    body = found[0]
    assert body.dominant_dof == "heave"
    assert body.natural_frequency_hz == pytest.approx(np.sqrt(k / 341.0) / (2 * np.pi), rel=1e-6)
    assert body.damping_ratio == pytest.approx(c / (2 * np.sqrt(k * 341.0)), rel=1e-6)
    assert found[1].natural_frequency_hz / body.natural_frequency_hz > 1e7


def test_modes_cli_prints_a_free_mode(monkeypatch, capsys, wu2020):
    """No model the CLI builds from a valid vehicle file is free; the body model stands in
    for one. The text says 'free' for zeta, the JSON null (strict JSON: no NaN)."""
    import ridecast.cli.modes as command

    monkeypatch.setattr(command, "build_model", lambda args: models.body_model(wu2020))
    assert main(["modes"]) == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines()[2:]]
    zeta = f"{_seat_on_free_body(wu2020)[1]:.3f}"  # 0.269
    assert [row[3] for row in rows] == ["free", "free", "free", zeta]
    assert main(["modes", "--json"]) == 0

    def refuse(constant):
        raise AssertionError(f"{constant} in the JSON")

    document = json.loads(capsys.readouterr().out, parse_constant=refuse)
    assert [m["damping_ratio"] for m in document["modes"][:3]] == [None, None, None]
    assert [m["natural_frequency_hz"] for m in document["modes"][:3]] == [0.0, 0.0, 0.0]


def test_wheel_hop_pairs_are_labelled_by_axle_and_phase(wu2020, capsys):
    """The two wheel-hop modes of one axle have near-equal wheel shares, so the dominant DOF
    picked one wheel at random (wu2020 full7: both rear modes read rear_right_wheel). The
    label says which axle and whether its wheels move in phase (axle hop) or in anti-phase
    (tramp), by the sign of the two wheels' shape components; dominant_dof is unchanged."""
    found = modes(models.full7(wu2020))
    assert [m.label for m in found[3:]] == [
        "front_wheels_in_phase",
        "front_wheels_anti_phase",
        "rear_wheels_in_phase",
        "rear_wheels_anti_phase",
    ]
    for mode in found[3:]:
        axle = mode.label.split("_")[0]
        left, right = mode.shape[f"{axle}_left_wheel"], mode.shape[f"{axle}_right_wheel"]
        assert (left * right > 0) == mode.label.endswith("_in_phase")
        assert mode.dominant_dof in (f"{axle}_left_wheel", f"{axle}_right_wheel")
    assert [m.label for m in found[:3]] == [m.dominant_dof for m in found[:3]]
    lateral = [m.label for m in modes(models.full14(wu2020)) if "lateral_" in m.label]
    assert sorted(lateral) == sorted(
        f"{axle}_wheels_lateral_{phase}"
        for axle in ("front", "rear")
        for phase in ("in_phase", "anti_phase")
    )
    # Four different corners: each wheel hops on its own, and is the label.
    for mode in modes(models.full7(random_vehicle(1))):
        assert mode.label == mode.dominant_dof
    assert [m.label for m in modes(models.quarter_car(wu2020))] == ["heave", "front_left_wheel"]
    assert main(["modes", "--model", "full7"]) == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines()[2:]]
    assert [row[5] for row in rows[3:]] == [m.label for m in found[3:]]
    assert main(["modes", "--model", "full7", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert [m["label"] for m in document["modes"]] == [m.label for m in found]
    assert [m["dominant_dof"] for m in document["modes"]] == [m.dominant_dof for m in found]


def test_a_vehicle_for_a_model_is_an_input_error(wu2020):
    # The vehicle passed for its model had raised AttributeError ('Vehicle' object has no
    # attribute 'n_dofs'), here and in the frequency-domain functions; simulate says it in
    # the same words (one check, models.check_model).
    from ridecast.errors import InputError
    from ridecast.frequency import output_rms, road_frequency_response
    from ridecast.modal import normal_modes, static_instability
    from ridecast.simulate import simulate

    calls = (
        lambda: modes(wu2020),
        lambda: normal_modes(wu2020),
        lambda: static_instability("full8"),
        lambda: output_rms(wu2020, "C", 20.0),
        lambda: road_frequency_response(wu2020, [1.0]),
        lambda: simulate(wu2020, None),
    )
    for call in calls:
        with pytest.raises(
            InputError, match=r"model: a (Vehicle|str) is not a ridecast LinearModel"
        ):
            call()


def test_a_vehicle_for_a_model_is_the_same_input_error_under_control_and_on_the_rig(wu2020):
    # The controlled route (simulate(..., controller=), control.simulate_controlled, plant,
    # closed_loop) had said "model Vehicle(name='wu2020', body=Body(...) ...): a vehicle is
    # needed to build it" (the whole repr), raised TypeError (unhashable type: 'dict') with
    # the vehicle given too, or AttributeError; the rig's simulate_model and virtual_rig's
    # extra_models AttributeError ('Vehicle' object has no attribute 'wheel_input_weights').
    from ridecast import control, rig
    from ridecast.errors import InputError
    from ridecast.road import WheelInputs
    from ridecast.simulate import simulate

    time = np.arange(0.0, 0.1, 0.01)
    road = np.zeros((4, time.size))
    inputs = WheelInputs(time=time, vertical=road, vertical_velocity=road)
    law = control.Skyhook()
    calls = (
        lambda: simulate(wu2020, inputs, controller=law),
        lambda: control.simulate_controlled(wu2020, None, inputs, law),
        lambda: control.simulate_controlled(wu2020, wu2020, inputs, law),
        lambda: control.plant(wu2020),
        lambda: control.closed_loop(wu2020, law),
        lambda: rig.simulate_model(wu2020, time, road, road),
        lambda: rig.virtual_rig(wu2020, time, road, extra_models={"full8": wu2020}),
    )
    for call in calls:
        with pytest.raises(InputError, match=r"model: a Vehicle is not a ridecast LinearModel"):
            call()


def test_an_undamped_model_has_zero_damping_ratios(wu2020):
    # No damper at all: every root is +-j w, so zeta = 0 and f_n = f_d = f_0. Round-off of
    # the eigenvalues had left zeta = -1e-16 in five of the eight modes ("-0.000" in the
    # table of `ridecast modes`, as if they diverged).
    import dataclasses

    undamped = replace_corners(wu2020, damping=0.0, tire_damping=0.0)
    undamped = dataclasses.replace(undamped, seat=dataclasses.replace(undamped.seat, damping=0.0))
    found = modes(models.full8(undamped))
    assert [mode.damping_ratio for mode in found] == [0.0] * 8
    assert all(np.copysign(1.0, mode.damping_ratio) == 1.0 for mode in found)  # not -0.0
    for mode in found:
        # 1e-9: f_0 comes from eigh(K, M), f_n from eig(A); both round-off of about 1e-15.
        assert mode.natural_frequency_hz == pytest.approx(mode.undamped_frequency_hz, rel=1e-9)
        assert mode.damped_frequency_hz == mode.natural_frequency_hz
