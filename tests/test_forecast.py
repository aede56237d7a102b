"""Full-vehicle forecasts from rig records: the theory's exact case, the paper's algebra,
the methods' building blocks, and the forecast error."""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np
import pytest

from ridecast import forecast as fc
from ridecast import rig
from ridecast.errors import InputError
from ridecast.models import corner_masses
from ridecast.road import iso8608_profile, road_wheel_inputs, spline_rate, wheel_inputs
from ridecast.vehicle import CORNERS, PAPER_CORNER_INDEX, load_vehicle


def decoupling_car(a: float = 1.1, b: float = 1.5):
    """Left-right symmetric car, no seat, pitch dynamic index 1 (I_y = m a b)."""
    v = load_vehicle("wu2020")
    body = dataclasses.replace(
        v.body,
        cg_to_front_axle=a,
        cg_to_rear_axle=b,
        pitch_inertia=v.body.mass * a * b,
    )
    return v.replace(seat=None, body=body)


def identical_tracks_records(vehicle, seed=1, duration=8.0):
    profile = iso8608_profile("C", length=200.0, dx=0.05, seed=seed, correlation="full")
    inputs = wheel_inputs(profile, vehicle, speed=20.0, duration=duration, dt=0.005)
    return rig.virtual_rig_from_inputs(vehicle, inputs)


@pytest.fixture(scope="module")
def exact_case():
    vehicle = decoupling_car()
    records = identical_tracks_records(vehicle)
    return vehicle, records, fc.direct_simulation(records, vehicle)


@pytest.mark.parametrize("method", ["paper", "forces", "assembly"])
def test_dynamic_index_one_forecast_equals_full_car(exact_case, method):
    # Theory: with I_y = m a b and identical tracks (no roll) the full car's front and rear
    # split exactly into quarter cars of the lever-rule masses m b / L and m a / L, so the
    # rig's quarter cars move as the full car's corners do. The 1 % bound is the issue's;
    # the methods that use the lever-rule masses reach round-off, the assembly the
    # identification error of the travel rate (1e-4).
    vehicle, records, reference = exact_case
    # The theorem's premises, checked rather than assumed of the preset: left-right
    # symmetric corners and geometry, no seat, I_y = m a b, identical tracks.
    b = vehicle.body
    assert vehicle.seat is None and b.cg_to_left_wheels == b.cg_to_right_wheels
    assert vehicle.corners["front_left"] == vehicle.corners["front_right"]
    assert vehicle.corners["rear_left"] == vehicle.corners["rear_right"]
    assert b.pitch_inertia == pytest.approx(b.mass * b.cg_to_front_axle * b.cg_to_rear_axle)
    road = dict(zip(CORNERS, records.road(), strict=True))
    np.testing.assert_array_equal(road["front_left"], road["front_right"])
    np.testing.assert_array_equal(road["rear_left"], road["rear_right"])
    errors = fc.channel_errors(fc.forecast(records, vehicle, method).channels, reference)
    for channel in ("heave_acc", "pitch_acc", "front_left_body_acc", "rear_right_body_acc"):
        assert errors[channel]["relative_rms_error"] < 0.01, (channel, errors[channel])
    # no roll input: zero to round-off (rad/s^2)
    assert np.max(np.abs(fc.forecast(records, vehicle, method).channels["roll_acc"])) < 1e-9


def test_dynamic_index_one_paper_method_is_exact(exact_case):
    # The paper's corrected body motion is exact here, not merely within 1 %: every step is
    # algebra on exact records (round-off only).
    vehicle, records, reference = exact_case
    errors = fc.channel_errors(fc.forecast(records, vehicle, "paper").channels, reference)
    assert errors["heave_acc"]["relative_rms_error"] < 1e-8
    assert errors["pitch_acc"]["relative_rms_error"] < 1e-8


def test_naive_split_is_wrong_unless_a_equals_b(exact_case):
    vehicle, records, reference = exact_case
    errors = fc.channel_errors(fc.forecast(records, vehicle, "naive").channels, reference)
    # Heave: the plain mean weights front and rear 1/2 each instead of b/L = 0.577 and
    # a/L = 0.423; the front and rear accelerations differ, so the error is large (15 %).
    assert errors["heave_acc"]["relative_rms_error"] > 0.05
    # With a = b the corner masses are equal, the naive split is the lever rule: exact.
    even = decoupling_car(a=1.3, b=1.3)
    records = identical_tracks_records(even, duration=4.0)
    errors = fc.channel_errors(
        fc.forecast(records, even, "naive").channels, fc.direct_simulation(records, even)
    )
    assert errors["heave_acc"]["relative_rms_error"] < 1e-8
    assert errors["pitch_acc"]["relative_rms_error"] < 1e-8


def test_pre_estimates_transcribe_eqs_45_47_48():
    vehicle = load_vehicle("wu2020")
    rng = np.random.default_rng(0)
    road = rng.normal(0, 0.01, (4, 5))
    z = {i: road[CORNERS.index(c)] for c, i in PAPER_CORNER_INDEX.items()}
    t_s = 0.01
    basis = fc.pre_estimate_basis(vehicle, road, t_s)
    l_f, l_r, l_1, l_2 = 1.1, 1.5, 0.8, 0.8
    np.testing.assert_allclose(basis[0], (z[1] + z[2] + z[3] + z[4]) / (4 * t_s**2))
    np.testing.assert_allclose(
        basis[2], np.arctan(((z[3] + z[4]) - (z[1] + z[2])) / (2 * (l_f + l_r))) / t_s**2
    )
    # Eq. 48 gives the paper's roll (right side up, README errata, decouple); with l_1 the right
    # half-track: (z_e2 - z_e1) is left minus right at the front -> ISO roll (left up).
    expected_roll = (
        np.arctan((l_f * (z[4] - z[3]) + l_r * (z[2] - z[1])) / ((l_f + l_r) * (l_1 + l_2)))
        / t_s**2
    )
    np.testing.assert_allclose(basis[1], expected_roll)


def test_decoupled_accelerations_follow_eqs_29_40():
    # Eqs. 29-32 and 37-40 as printed, in the paper's corner numbering and its roll sign
    # (phi right side up: z_c1 = z_c - l_f theta + l_1 phi with corner 1 front right).
    vehicle = load_vehicle("wu2020")
    rng = np.random.default_rng(3)
    heave, roll_iso, pitch = rng.normal(size=(3, 6))
    forces = rng.normal(0, 2000, (4, 6))
    masses = np.array([corner_masses(vehicle)[c] for c in CORNERS])
    phi = -roll_iso
    l_f, l_r, l_1, l_2 = 1.1, 1.5, 0.8, 0.8
    f = {i: forces[CORNERS.index(c)] for c, i in PAPER_CORNER_INDEX.items()}
    m = {i: masses[CORNERS.index(c)] for c, i in PAPER_CORNER_INDEX.items()}
    zc = {
        1: heave - l_f * pitch + l_1 * phi,
        2: heave - l_f * pitch - l_2 * phi,
        3: heave + l_r * pitch + l_1 * phi,
        4: heave + l_r * pitch - l_2 * phi,
    }
    delta = {
        1: f[1] / (2 * m[1]) - heave / 2 + l_f * pitch / 2 - l_1 * phi / 2,
        2: f[2] / (2 * m[2]) - heave / 2 + l_f * pitch / 2 + l_2 * phi / 2,
        3: -f[3] / (2 * m[3]) + heave / 2 + l_r * pitch / 2 + l_1 * phi / 2,
        4: -f[4] / (2 * m[4]) + heave / 2 + l_r * pitch / 2 - l_2 * phi / 2,
    }
    quarter = {1: zc[1] + delta[1], 2: zc[2] + delta[2], 3: zc[3] - delta[3], 4: zc[4] - delta[4]}
    ours = fc._decoupled(vehicle, np.vstack([heave, roll_iso, pitch]), forces, masses)
    for corner, i in PAPER_CORNER_INDEX.items():
        np.testing.assert_allclose(ours[CORNERS.index(corner)], quarter[i], rtol=1e-12)


def test_sigma_fit_recovers_known_sigma():
    # Synthetic records built from the pre-estimates with known s_j: the loop's least-squares
    # fixed point returns them (to round-off) and the fit difference is zero.
    vehicle = load_vehicle("wu2020")
    rng = np.random.default_rng(4)
    n = 400
    time = np.arange(n) * 0.005
    road = np.cumsum(rng.normal(0, 1e-4, (4, n)), axis=1)
    basis = fc.pre_estimate_basis(vehicle, road, 0.005)
    sigma = np.array([3e-4, -2e-4, 5e-4])  # heave, roll, pitch rows
    body = sigma[:, None] * basis
    corner_acc = fc.corner_kinematics(vehicle) @ body
    masses = corner_masses(vehicle)
    corners = {
        c: rig.CornerRecord(
            corner=c,
            sprung_mass=masses[c],
            unsprung_mass=None,
            road=road[i],
            sprung_acc=corner_acc[i],
            unsprung_acc=np.zeros(n),
            travel=np.zeros(n),
            suspension_force=masses[c] * corner_acc[i],
        )
        for i, c in enumerate(CORNERS)
    }
    records = rig.RigRecords(time=time, corners=corners)
    loop = fc.paper_loop(records, vehicle)
    assert loop["sigma"]["sigma_1"] == pytest.approx(3e-4, rel=1e-9)
    assert loop["sigma"]["sigma_4"] == pytest.approx(-2e-4, rel=1e-9)
    assert loop["sigma"]["sigma_3"] == pytest.approx(5e-4, rel=1e-9)
    assert loop["fit_relative_rms"] < 1e-9
    np.testing.assert_allclose(loop["corrected"], body, atol=1e-9 * np.max(np.abs(body)))


def test_body_from_corners_mass_weighted_is_eq_20():
    vehicle = load_vehicle("wu2020")
    rng = np.random.default_rng(5)
    corner_acc = rng.normal(size=(4, 7))
    masses = np.array([corner_masses(vehicle)[c] for c in CORNERS])
    body = fc.body_from_corners(vehicle, corner_acc, masses)
    # Eq. 20: sum m_ci z''_ci = m_c z''_c (F terms cancel); pitch and roll by the lever rule.
    np.testing.assert_allclose(body[0], masses @ corner_acc / vehicle.body.mass)
    x = np.array([1.1, 1.1, -1.5, -1.5])
    y = np.array([0.8, -0.8, 0.8, -0.8])
    np.testing.assert_allclose(body[2], -(masses * x) @ corner_acc / (1182.0 * 1.1 * 1.5))
    np.testing.assert_allclose(body[1], (masses * y) @ corner_acc / (1182.0 * 0.8 * 0.8))


def test_forces_method_is_newton_euler():
    # A constant 1000 N at the front-left corner of a seatless body: Eqs. 1, 3, 4 give
    # z'' = F/m, theta'' = -l_f F / I_y, phi'' = l_2 F / I_x (ISO signs), at every sample.
    vehicle = load_vehicle("wu2020").replace(seat=None)
    n = 50
    time = np.arange(n) * 0.01
    masses = corner_masses(vehicle)
    corners = {
        c: rig.CornerRecord(
            corner=c,
            sprung_mass=masses[c],
            unsprung_mass=None,
            road=np.zeros(n),
            sprung_acc=np.zeros(n),
            unsprung_acc=np.zeros(n),
            travel=np.zeros(n),
            suspension_force=np.full(n, 1000.0 if c == "front_left" else 0.0),
        )
        for c in CORNERS
    }
    out = fc.forecast(rig.RigRecords(time=time, corners=corners), vehicle, "forces").channels
    # Newton-Euler of a constant force is exact: round-off, 1e-9
    np.testing.assert_allclose(out["heave_acc"], 1000 / 1182.0, rtol=1e-9)
    np.testing.assert_allclose(out["pitch_acc"], -1.1 * 1000 / 2130.0, rtol=1e-9)
    np.testing.assert_allclose(out["roll_acc"], 0.8 * 1000 / 1020.0, rtol=1e-9)


def _rigid_body_records(vehicle, heave, roll, pitch, time):
    """Rig records whose sprung accelerations are those of the body points above the corners
    for the given body accelerations, by ISO 8855 kinematics written out here: a point at x
    forward, y left moves by heave + y roll - x pitch."""
    masses = corner_masses(vehicle)
    corners = {}
    for c in CORNERS:
        x, y = vehicle.corner_position(c)
        acc = heave + y * roll - x * pitch
        corners[c] = rig.CornerRecord(
            corner=c,
            sprung_mass=masses[c],
            unsprung_mass=None,
            road=np.zeros(time.size),
            sprung_acc=acc,
            unsprung_acc=np.zeros(time.size),
            travel=np.zeros(time.size),
            suspension_force=masses[c] * acc,
        )
    return rig.RigRecords(time=time, corners=corners)


def _even_car():
    """wu2020 (with its seat) on a = b = 1.3 m and l_1 = l_2: the naive split is exact."""
    v = load_vehicle("wu2020")
    return v.replace(body=dataclasses.replace(v.body, cg_to_front_axle=1.3, cg_to_rear_axle=1.3))


def test_naive_split_recovers_a_rigid_body_motion_with_iso_signs():
    # On a car with a = b and l_1 = l_2 the corners' mean, (rear - front) / L and (left -
    # right) / T are the exact inverse of the rigid-body kinematics: heave, roll (left side
    # up positive) and pitch (nose down positive) come back to round-off (1e-12 of the
    # peak). The identical tracks of test_naive_split_is_wrong_unless_a_equals_b have no
    # roll: the roll's sign had been unchecked (flipped, the corner channels were wrong).
    vehicle = _even_car()
    b = vehicle.body
    assert b.cg_to_front_axle == b.cg_to_rear_axle
    assert b.cg_to_left_wheels == b.cg_to_right_wheels
    time = np.arange(400) * 0.005
    heave = 0.3 * np.sin(2 * np.pi * 1.5 * time)
    roll = 0.5 * np.sin(2 * np.pi * 1.1 * time + 0.3)
    pitch = 0.4 * np.sin(2 * np.pi * 0.9 * time + 1.0)
    records = _rigid_body_records(vehicle, heave, roll, pitch, time)
    out = fc.forecast(records, vehicle, "naive").channels
    for name, expected in (("heave_acc", heave), ("roll_acc", roll), ("pitch_acc", pitch)):
        np.testing.assert_allclose(out[name], expected, rtol=0, atol=1e-12, err_msg=name)
    for c in CORNERS:
        np.testing.assert_allclose(
            out[f"{c}_body_acc"], records.corners[c].sprung_acc, rtol=0, atol=1e-12, err_msg=c
        )


@pytest.mark.parametrize("method", ["naive", "paper"])
def test_seat_sees_the_body_point_under_it(method):
    # The seat's base is the body point (x_s, y_s) under it: a pitch theta moves it as a
    # heave of -x_s theta does, a roll phi as a heave of y_s phi (ISO 8855 kinematics), so
    # the forecast seat accelerations of the two records must agree. Both runs filter the
    # same base signal: round-off (1e-9 of the peak). The seatless exact cases had left the
    # seat's base point unchecked (+x_s theta passed).
    vehicle = _even_car()
    seat = vehicle.seat
    assert seat.x != 0.0 and seat.y != 0.0
    time = np.arange(400) * 0.005
    zero = np.zeros(time.size)
    angle = 0.5 * np.sin(2 * np.pi * 2.0 * time)
    for rotated, shifted in (
        ((zero, zero, angle), (-seat.x * angle, zero, zero)),  # pitch
        ((zero, angle, zero), (seat.y * angle, zero, zero)),  # roll
    ):
        first = fc.forecast(_rigid_body_records(vehicle, *rotated, time), vehicle, method)
        second = fc.forecast(_rigid_body_records(vehicle, *shifted, time), vehicle, method)
        reference = second.channels["seat_acc"]
        assert np.max(np.abs(reference)) > 0.01
        np.testing.assert_allclose(
            first.channels["seat_acc"], reference, rtol=0, atol=1e-9 * np.abs(reference).max()
        )


@pytest.fixture(scope="module")
def paper_car_case():
    vehicle = load_vehicle("wu2020")
    inputs = road_wheel_inputs(vehicle, 20.0, 6.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=2)
    records = rig.virtual_rig_from_inputs(vehicle, inputs)
    return vehicle, records, fc.direct_simulation(records, vehicle)


def test_assembly_identifies_the_corners(paper_car_case):
    vehicle, records, reference = paper_car_case
    result = fc.forecast(records, vehicle, "assembly")
    for corner, fit in result.details["identified_corners"].items():
        spec = vehicle.corners[corner]
        # The spline travel rate is fourth-order accurate: 1e-4-level bias at 200 Hz.
        assert fit["spring_stiffness"] == pytest.approx(spec.spring_stiffness, rel=1e-3)
        assert fit["damping"] == pytest.approx(spec.damping, rel=1e-3)
    errors = fc.channel_errors(result.channels, reference)
    assert max(e["relative_rms_error"] for e in errors.values()) < 0.005


def test_assembly_with_noise_stays_close(paper_car_case):
    vehicle, _, reference = paper_car_case
    inputs = road_wheel_inputs(vehicle, 20.0, 6.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=2)
    noisy = rig.virtual_rig_from_inputs(vehicle, inputs, noise=0.02, seed=1)
    errors = fc.channel_errors(fc.forecast(noisy, vehicle, "assembly").channels, reference)
    # 2 % white noise on travel is amplified by the differentiation for the damping fit; the
    # fit band (SUSPENSION_FIT_BAND) leaves most of it out: measured 0.25-0.52 % (heave) and
    # 0.27-0.55 % (pitch) over noise seeds 0-5 (4.0-4.3 % and 4.9-5.4 % before the band), so
    # 2 % bounds it; a noise-free rig gives < 0.5 % (test_paper_car_methods_are_not_exact).
    assert errors["heave_acc"]["relative_rms_error"] < 0.02
    assert errors["pitch_acc"]["relative_rms_error"] < 0.02


def test_suspension_fit_is_not_biased_by_noise_on_the_travel(paper_car_case):
    # Noise on the travel is noise on a regressor (its rate, differentiated, most of all):
    # least squares is biased low (errors in variables). With 5 % noise on every channel the
    # unfiltered fit gave c 18-21 % low and a 14.5 % heave error (the reviewer's rig, seed
    # 2020, 10 s); in the fit band, over noise seeds 0-9 on this 6 s record, k errs by -0.7 to
    # +0.5 %, c by -1.5 to +0.8 %, the heave forecast by 0.9-1.7 %, the fit's residual <= 0.08.
    # Bounds: 2 % (k), 4 % (c), 3 % (heave), about twice the worst measured.
    vehicle, _, reference = paper_car_case
    inputs = road_wheel_inputs(vehicle, 20.0, 6.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=2)
    noisy = rig.virtual_rig_from_inputs(vehicle, inputs, noise=0.05, seed=4)
    result = fc.forecast(noisy, vehicle, "assembly")
    for corner, fit in result.details["identified_corners"].items():
        spec = vehicle.corners[corner]
        assert fit["spring_stiffness"] == pytest.approx(spec.spring_stiffness, rel=0.02), corner
        assert fit["damping"] == pytest.approx(spec.damping, rel=0.04), corner
        assert fit["relative_rms_residual"] < fc.SUSPENSION_FIT_RESIDUAL
    assert not any("unexplained" in w for w in result.details["warnings"])
    errors = fc.channel_errors(result.channels, reference)
    assert errors["heave_acc"]["relative_rms_error"] < 0.03


def test_suspension_fit_needs_two_body_mode_periods(paper_car_case):
    # 3 samples (0.01 s) gave springs 7-29 times off and a printed forecast, 4 samples an error
    # blaming the sign conventions. The fit needs SUSPENSION_FIT_MIN_DURATION = 2 s (two
    # periods of a 1 Hz body mode); exactly 2 s (400 samples at 200 Hz: n samples of dt last
    # n dt, as consistency_warnings counts a record) is taken, and noise-free identifies k
    # and c to 1e-3 (measured 3e-5 and 1e-4, as over 6 s). 400 samples had been refused as
    # "2 s (400 samples) is too short ... it needs 2 s" (their span, 1.995 s, taken).
    vehicle, records, _ = paper_car_case
    record = records.corners["front_left"]
    spec = vehicle.corners["front_left"]
    for n in (3, 4, 399):
        with pytest.raises(InputError, match=r"too short to identify the suspension.* 2 s"):
            fc.identify_corner(records.time[:n], record.travel[:n], record.force()[:n])
    with pytest.raises(InputError, match=r"1\.995 s \(399 samples\) is too short"):
        fc.identify_corner(records.time[:399], record.travel[:399], record.force()[:399])
    fit = fc.identify_corner(records.time[:400], record.travel[:400], record.force()[:400])
    assert fit["spring_stiffness"] == pytest.approx(spec.spring_stiffness, rel=1e-3)
    assert fit["damping"] == pytest.approx(spec.damping, rel=1e-3)
    short = dataclasses.replace(
        records,
        time=records.time[:3],
        corners={
            c: dataclasses.replace(
                r,
                road=r.road[:3],
                sprung_acc=r.sprung_acc[:3],
                unsprung_acc=r.unsprung_acc[:3],
                travel=r.travel[:3],
                suspension_force=r.suspension_force[:3],
            )
            for c, r in records.corners.items()
        },
    )
    with pytest.raises(InputError, match=r"0\.015 s \(3 samples\) is too short"):
        fc.forecast(short, vehicle, "assembly")


def test_suspension_fit_warns_when_the_linear_model_does_not_fit(paper_car_case):
    # A bilinear damper, 3 times stiffer in rebound (extension) than in compression with the
    # same mean rate (rear left), is not F = -k s - c s': the linear fit leaves 20 % of the force
    # unexplained (measured 0.199), above SUSPENSION_FIT_RESIDUAL (0.15); the noise-free
    # linear corners leave 1e-4 (bound 1e-3).
    vehicle, records, _ = paper_car_case
    corners = dict(records.corners)
    record = corners["rear_left"]
    c = vehicle.corners["rear_left"].damping
    rate = spline_rate(records.time, record.travel)
    bilinear = record.force() + c * rate - c * np.where(rate > 0, 1.5, 0.5) * rate
    corners["rear_left"] = dataclasses.replace(record, suspension_force=bilinear)
    result = fc.forecast(dataclasses.replace(records, corners=corners), vehicle, "assembly")
    fits = result.details["identified_corners"]
    assert fits["rear_left"]["relative_rms_residual"] > fc.SUSPENSION_FIT_RESIDUAL
    assert fits["front_left"]["relative_rms_residual"] < 1e-3
    warned = [w for w in result.details["warnings"] if "unexplained" in w]
    assert len(warned) == 1 and warned[0].startswith("rear_left"), warned


def test_paper_car_methods_are_not_exact(paper_car_case):
    # I_y / (m a b) = 1.09 and I_x / (m l_1 l_2) = 1.35: the corners couple, the lever-rule
    # methods are biased; the assembly is not. (Numbers go to the README; here only order.)
    vehicle, records, reference = paper_car_case
    errors = fc.forecast_error(
        records, vehicle, ("paper", "naive", "assembly"), reference=reference
    )
    for channel in ("heave_acc", "pitch_acc", "roll_acc"):
        assert errors["assembly"][channel]["relative_rms_error"] < 0.005
        assert errors["paper"][channel]["relative_rms_error"] > 0.02
    assert errors["naive"]["heave_acc"]["relative_rms_error"] > 0.05


def test_assembly_takes_the_tyre_from_the_rig_not_the_vehicle_file(paper_car_case):
    # The rig tested a car with 250 kN/m tyres; the vehicle file says 200 kN/m. The tyre is
    # identified from the rig's own record (F_t = F_s + m_u a_u against the tyre deflection),
    # so the assembly still forecasts the car on the rig; with the file's tyre (the previous
    # behaviour) its heave error was 21 %.
    vehicle, _, _ = paper_car_case
    stiff = vehicle.replace(
        corners={
            c: dataclasses.replace(spec, tire_stiffness=250e3, tire_damping=50.0)
            for c, spec in vehicle.corners.items()
        }
    )
    inputs = road_wheel_inputs(vehicle, 20.0, 6.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=2)
    records = rig.virtual_rig_from_inputs(stiff, inputs)
    reference = fc.direct_simulation(records, stiff)
    result = fc.forecast(records, vehicle, "assembly")
    for corner, fit in result.details["identified_corners"].items():
        # Noise-free rig: the spline integrals leave ~1e-5 of the tyre force unexplained.
        assert fit["tire_stiffness"] == pytest.approx(250e3, rel=1e-3), corner
        # c_t: the road rate from 200 Hz samples errs near the fit band's top (as in the next
        # test): measured +1.3 to +4.3 %; abs 5 N s/m is 10 %
        assert fit["tire_damping"] == pytest.approx(50.0, abs=5.0), corner
        assert fit["tire_source"] == "rig"
    assert any("tyre stiffness" in w and "rear_right" in w for w in result.details["warnings"])
    errors = fc.channel_errors(result.channels, reference)
    assert max(e["relative_rms_error"] for e in errors.values()) < 0.005
    paper = fc.channel_errors(fc.forecast(records, vehicle, "paper").channels, reference)
    assert paper["heave_acc"]["relative_rms_error"] > 0.05
    # A law the rig did not run (a what-if): the loop closes on the car the rig measured.
    from ridecast.control import parse_controller

    law = parse_controller("skyhook:c_sky=2500")
    closed = fc.forecast(records, vehicle, "assembly", controller=law)
    reference = fc.direct_simulation(records, stiff, controller=law)
    errors = fc.channel_errors(closed.channels, reference)
    assert max(e["relative_rms_error"] for e in errors.values()) < 0.005


def test_tyre_damping_a_slow_rig_and_a_short_record(paper_car_case):
    # With tyre damping the road rate from the samples errs near the fit band's top (the
    # virtual rig's road has content above its Nyquist frequency): c_t = 300 N s/m measured
    # +1.3 to +4.5 %, k_t -0.4 to -0.5 %, forecast 0.6 %; bounds 10 %, 1 %, 1.5 %.
    vehicle, _, _ = paper_car_case
    damped = vehicle.replace(
        corners={
            c: dataclasses.replace(spec, tire_damping=300.0) for c, spec in vehicle.corners.items()
        }
    )
    inputs = road_wheel_inputs(vehicle, 20.0, 6.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=2)
    records = rig.virtual_rig_from_inputs(damped, inputs)
    result = fc.forecast(records, vehicle, "assembly")
    for corner, fit in result.details["identified_corners"].items():
        assert fit["tire_stiffness"] == pytest.approx(200e3, rel=0.01), corner
        assert fit["tire_damping"] == pytest.approx(300.0, rel=0.1), corner
    errors = fc.channel_errors(result.channels, fc.direct_simulation(records, damped))
    assert max(e["relative_rms_error"] for e in errors.values()) < 0.015
    # A 40 Hz rig cannot resolve the wheel hop (the band would end at 12 Hz).
    record = records.corners["front_left"]
    every = slice(None, None, 5)
    with pytest.raises(InputError, match="too low to identify the tyre"):
        fc.identify_tire(
            records.time[every],
            record.road[every],
            record.sprung_acc[every],
            record.travel[every],
            record.force()[every],
        )
    # 10 periods of 3 Hz, 3.333 s, are 667 samples at 200 Hz (n samples of dt last n dt, as
    # identify_corner counts them); 667 had been refused as "3.33 s is too short ... it needs
    # 3.33 s" (their span, 3.33 s, taken), 666 now read "3.33 s ... needs 3.333 s".
    parts = ("road", "sprung_acc", "travel")
    args = [records.time] + [getattr(record, name) for name in parts] + [record.force()]
    with pytest.raises(InputError, match=r"3\.33 s is too short .* it needs 3\.333 s"):
        fc.identify_tire(*(values[:666] for values in args))
    fc.identify_tire(*(values[:667] for values in args))
    # A 3 s record is too short for the fit: the vehicle file's tyre, with a warning.
    short = road_wheel_inputs(vehicle, 20.0, 3.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=2)
    result = fc.forecast(rig.virtual_rig_from_inputs(vehicle, short), vehicle, "assembly")
    assert all(
        fit["tire_source"] == "vehicle file"
        for fit in result.details["identified_corners"].values()
    )
    assert any("too short" in w for w in result.details["warnings"])
    import json

    json.dumps(result.details, allow_nan=False)  # not identified is null, not NaN


def test_identify_tire_survives_noise_and_an_accelerometer_offset(paper_car_case):
    # 2 % noise on every channel and a 0.05 m/s^2 offset on the sprung accelerometer: the
    # integrals drift (t^2), the fit band (3-20 Hz) removes the drift. Measured 0.4 %; 2 %
    # bounds it.
    vehicle, _, _ = paper_car_case
    inputs = road_wheel_inputs(vehicle, 20.0, 6.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=2)
    noisy = rig.virtual_rig_from_inputs(vehicle, inputs, noise=0.02, seed=3)
    for corner in CORNERS:
        record = noisy.corners[corner]
        spec = vehicle.corners[corner]
        tire_force = record.force() + spec.unsprung_mass * record.unsprung_acc
        fit = fc.identify_tire(
            noisy.time, record.road, record.sprung_acc + 0.05, record.travel, tire_force
        )
        assert fit["tire_stiffness"] == pytest.approx(spec.tire_stiffness, rel=0.02), corner
        assert fit["tire_damping"] < 20.0  # the truth is 0 N s/m
    short = noisy.time[:20]
    with pytest.raises(InputError, match="too short"):
        fc.identify_tire(short, short, short, short + 1.0, short)


def test_channel_errors_definitions():
    t = np.linspace(0, 1, 101)
    reference = {"a": np.sin(2 * np.pi * t), "zero": np.zeros(101)}
    same = fc.channel_errors({"a": reference["a"]}, reference)["a"]
    assert same["relative_rms_error"] == 0.0 and same["peak_error"] == 0.0
    double = fc.channel_errors({"a": 2 * reference["a"], "zero": t}, reference)
    assert double["a"]["relative_rms_error"] == pytest.approx(1.0)
    assert double["a"]["peak_error"] == pytest.approx(1.0)
    assert double["zero"]["relative_rms_error"] is None  # JSON null, not NaN


def test_forecast_error_refuses_a_reference_off_the_rig_time_base(paper_car_case):
    """A reference sampled at another step (every second sample: 2 dt), cut short, or of
    several realisations is named, not broadcast (numpy's 'operands could not be broadcast'
    for the first two; a batch of R realisations had broadcast against the forecast and
    averaged its errors over them); one realisation of a Response, (1, n_time), is the
    reference itself."""
    vehicle, records, reference = paper_car_case
    n = len(records.time)
    for bad, shape in [
        ({k: v[::2] for k, v in reference.items()}, (n + 1) // 2),
        ({k: v[:100] for k, v in reference.items()}, 100),
        ({k: np.stack([v, v]) for k, v in reference.items()}, f"2, {n}"),
    ]:
        with pytest.raises(InputError, match=rf"reference\['heave_acc'\]: shape \({shape},?\)"):
            fc.forecast_error(records, vehicle, ("paper",), reference=bad)
    row = {k: v[None] for k, v in reference.items()}
    errors = fc.forecast_error(records, vehicle, ("paper",), reference=row)
    assert errors == fc.forecast_error(records, vehicle, ("paper",), reference=reference)


def test_forecast_error_refuses_one_method_name_as_a_string(paper_car_case):
    """A string is a sequence of letters: methods='paper' had been read as 'p', 'a', ...
    and failed on "method 'p'", which names no method the user gave."""
    vehicle, records, reference = paper_car_case
    with pytest.raises(InputError, match=r"methods = 'paper': a tuple of method names"):
        fc.forecast_error(records, vehicle, "paper", reference=reference)


def test_bad_method_and_cli(tmp_path, paper_car_case, capsys):
    vehicle, records, _ = paper_car_case
    with pytest.raises(InputError, match="method 'magic'"):
        fc.forecast(records, vehicle, "magic")
    from ridecast.cli import forecast as forecast_cli

    directory = rig.write_rig(records, tmp_path / "rig")
    parser = argparse.ArgumentParser()
    forecast_cli.register(parser.add_subparsers())
    out = tmp_path / "forecast.csv"
    args = parser.parse_args(["forecast", str(directory), "--method", "naive", "--out", str(out)])
    assert args.func(args) == 0
    comment, header = out.read_text().splitlines()[:2]
    assert comment.endswith("; SI units, angles in rad")  # roll_acc, pitch_acc: rad/s^2
    header = header.split(",")
    assert header[:5] == ["time", "heave_acc", "roll_acc", "pitch_acc", "seat_acc"]
    assert "front_left_body_acc" in header
    args = parser.parse_args(["forecast", str(tmp_path / "missing")])
    with pytest.raises(InputError, match="does not exist"):
        args.func(args)
    # An --out onto one of the rig's own files is refused before anything is written (it
    # replaced front_left.csv with forecast channels, and the rig could no longer be read).
    before = (directory / "front_left.csv").read_bytes()
    args = parser.parse_args(
        ["forecast", str(directory), "--out", str(directory / "front_left.csv")]
    )
    with pytest.raises(InputError, match="would overwrite a file of the rig directory"):
        args.func(args)
    assert (directory / "front_left.csv").read_bytes() == before
    # A record rig.toml takes from outside the rig directory (file = "../x.csv") is refused
    # too (it had been replaced by the forecast channels), and so is an empty --out (it had
    # been ignored: exit 0, nothing written).
    shared = tmp_path / "shared"
    shared.mkdir()
    (directory / "front_left.csv").rename(shared / "fl.csv")
    meta = directory / "rig.toml"
    meta.write_text(
        meta.read_text().replace('file = "front_left.csv"', 'file = "../shared/fl.csv"')
    )
    args = parser.parse_args(["forecast", str(directory), "--out", str(shared / "fl.csv")])
    with pytest.raises(InputError, match="is the front_left record of the rig"):
        args.func(args)
    assert (shared / "fl.csv").read_bytes() == before
    args = parser.parse_args(["forecast", str(directory), "--out", ""])
    with pytest.raises(InputError, match=r"must end in \.csv"):
        args.func(args)


def test_active_corners_decouple_exactly_too():
    # With I_y = m a b and identical tracks the full car's corners move as the quarter cars
    # even under a local control law (the law sees the same corner velocities), so replaying
    # the rig's actuator forces open loop (assembly without the law) and the rig's forces on
    # the rigid body (forces) reproduce the controlled full car. Bound: the spline travel rate
    # used to split off the passive force (1e-4 relative), 100x margin.
    from ridecast.control import parse_controller

    law = parse_controller("skyhook:c_sky=2500")  # linear, ideal actuator: exact route
    vehicle = decoupling_car()
    profile = iso8608_profile("C", length=120.0, dx=0.05, seed=5, correlation="full")
    inputs = wheel_inputs(profile, vehicle, speed=20.0, duration=4.0, dt=0.005)
    records = rig.virtual_rig_from_inputs(vehicle, inputs, controller=law)
    assert all(records.corners[c].active for c in CORNERS)
    with pytest.raises(InputError, match="are active"):
        fc.direct_simulation(records, vehicle)
    reference = fc.direct_simulation(records, vehicle, controller=law)
    for method in ("assembly", "forces", "paper"):
        errors = fc.channel_errors(fc.forecast(records, vehicle, method).channels, reference)
        for channel in ("heave_acc", "pitch_acc"):
            assert errors[channel]["relative_rms_error"] < 0.01, (method, channel)
    closed = fc.forecast(records, vehicle, "assembly", controller=law)
    errors = fc.channel_errors(closed.channels, reference)
    # The loop closed on the assembled car: exact up to the tyre identified from the rig
    # (spline integrals of the sprung acceleration, ~1e-5 of the tyre force): 2.5e-6.
    defined = [
        e["relative_rms_error"] for e in errors.values() if e["relative_rms_error"] is not None
    ]
    assert max(defined) < 1e-4  # roll on identical tracks has no relative error (None)


def test_a_law_runs_only_at_the_corners_the_rig_marks_active():
    # A skyhook on the front corners only: the law given once must run there only, in the
    # closed-loop forecast and in the --error reference. It had run at all four in both,
    # whose agreement (1 %) hid a 24 % heave error against the car the rig measured.
    from ridecast.control import parse_controller
    from ridecast.models import full_car

    law = parse_controller("skyhook:c_sky=2500")
    vehicle = load_vehicle("wu2020")
    inputs = road_wheel_inputs(vehicle, 20.0, 4.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=3)
    front = {"front_left": law, "front_right": law}
    car = {"full": full_car(vehicle, seat=True)}
    records, runs = rig.virtual_rig_from_inputs(
        vehicle, inputs, controllers=front, extra_models=car
    )
    truth = runs["full"]
    assert fc.rig_laws(records, law) == front
    assert fc.rig_laws(records, front) == front
    with pytest.raises(
        InputError, match=r"laws at front_left \(a passive law counts as none\), but"
    ):
        fc.rig_laws(records, {"front_left": law, "front_right": parse_controller("passive")})
    # the reference's own checks, before any work: no law for an active rig, the wrong corners
    with pytest.raises(InputError, match="front_left, front_right are active"):
        fc.check_error_reference(records, None, "assembly")
    with pytest.raises(InputError, match="passive, but the rig's corners front_left, front_ri"):
        fc.forecast(records, vehicle, "assembly", controller=parse_controller("passive"))
    with pytest.raises(InputError, match="laws at front_left "):
        fc.check_error_reference(records, {"front_left": law}, "assembly")
    reference = fc.direct_simulation(records, vehicle, controller=law)
    for channel in ("heave_acc", "pitch_acc", "seat_acc"):  # one computation, two routes
        np.testing.assert_allclose(reference[channel], truth[channel], rtol=0, atol=1e-9)
    closed = fc.forecast(records, vehicle, "assembly", controller=law)
    errors = fc.channel_errors(closed.channels, truth)
    # the loop closed on the assembled car, exact but for the identified tyres (1e-5)
    assert max(errors[c]["relative_rms_error"] for c in ("heave_acc", "pitch_acc")) < 1e-3


def test_a_controlled_reference_needs_an_active_rig_or_assembly(paper_car_case):
    # On a passive rig paper / naive / forces forecast the passive car: against a skyhook
    # reference they had read 46 % heave error for their 9 %.
    from ridecast.control import parse_controller

    vehicle, records, _ = paper_car_case
    law = parse_controller("skyhook:c_sky=2500")
    with pytest.raises(InputError, match="the rig is passive, so the paper forecast"):
        fc.forecast_error(records, vehicle, ("paper", "assembly"), controller=law)
    errors = fc.forecast_error(records, vehicle, ("assembly",), controller=law)
    assert errors["assembly"]["heave_acc"]["relative_rms_error"] < 0.01
    fc.check_error_reference(records, parse_controller("passive"), "paper")  # no law: fine
    fc.check_error_reference(records, {"front_left": parse_controller("passive")}, "paper")
    assert fc.rig_laws(records, parse_controller("passive")) is None
    # a "passive" law is a passive corner: marked so on the rig
    passive = rig.virtual_rig_from_inputs(
        vehicle, records_inputs(records), controller=parse_controller("passive")
    )
    assert not any(passive.corners[c].active for c in CORNERS)


def test_a_rig_run_under_a_whole_vehicle_law_is_not_forecast_under_it():
    # The rig ran an LQR per quarter car; the full car cannot run those laws. Spread over
    # the active corners, the law given alone had failed with "LQR is a whole-vehicle law;
    # give it alone, not per corner".
    from ridecast.control import parse_controller

    law = parse_controller("lqr:f_max=2000")
    vehicle = load_vehicle("wu2020")
    inputs = road_wheel_inputs(vehicle, 20.0, 2.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=3)
    records = rig.virtual_rig_from_inputs(vehicle, inputs, controller=law)
    message = r"lqr is a whole-vehicle law, but the rig ran it at front_left, front_right"
    with pytest.raises(InputError, match=message):
        fc.forecast(records, vehicle, "assembly", controller=law)
    with pytest.raises(InputError, match=message):
        fc.check_error_reference(records, law, "assembly")
    fc.forecast(records, vehicle, "assembly")  # the open-loop replay of the rig's force


def test_cli_json_with_error(tmp_path, paper_car_case, capsys):
    import json

    from ridecast.cli import forecast as forecast_cli

    vehicle, records, _ = paper_car_case
    directory = rig.write_rig(records, tmp_path / "rig")
    parser = argparse.ArgumentParser()
    forecast_cli.register(parser.add_subparsers())
    args = parser.parse_args(["forecast", str(directory), "--method", "paper", "--error", "--json"])
    assert args.func(args) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["method"] == "paper"
    assert set(data["details"]["sigma"]) == {"sigma_1", "sigma_3", "sigma_4"}
    # Read back from files (10 digits) the errors equal those of the in-memory records.
    direct = fc.forecast_error(records, vehicle, ("paper",))["paper"]
    for channel, values in direct.items():
        assert data["error"][channel]["relative_rms_error"] == pytest.approx(
            values["relative_rms_error"], rel=1e-5, abs=1e-9
        )


def test_cli_zero_reference_is_null_in_json_and_na_in_text(tmp_path, exact_case, capsys):
    # Roll on identical tracks has a zero reference: its relative error is undefined. The
    # JSON said NaN (not JSON: strict parsers refuse it), the text "nan%".
    import json

    from ridecast.cli import main

    vehicle, records, _ = exact_case
    directory = rig.write_rig(records, tmp_path / "rig")
    (tmp_path / "car.toml").write_text(vehicle.to_toml())
    argv = ["forecast", str(directory), "--vehicle", str(tmp_path / "car.toml"), "--error"]
    assert main([*argv, "--json"]) == 0

    def refuse(constant):
        raise ValueError(f"{constant} is not JSON")

    data = json.loads(capsys.readouterr().out, parse_constant=refuse)
    assert data["error"]["roll_acc"]["relative_rms_error"] is None
    assert data["error"]["heave_acc"]["relative_rms_error"] < 0.01
    assert main(argv) == 0
    roll = next(line for line in capsys.readouterr().out.splitlines() if "roll_acc" in line)
    assert "n/a" in roll and "nan" not in roll


def test_consistency_warnings(paper_car_case):
    # Records of the paper's car forecast for the paper's car: nothing to say. For another
    # vehicle: its name and its corner masses do not fit the rig, and the forecast says so.
    vehicle, records, _ = paper_car_case
    assert fc.forecast(records, vehicle, "naive").details["warnings"] == []
    other = load_vehicle("mpe2023")
    warnings = fc.forecast(records, other, "naive").details["warnings"]
    assert any("the rig was run with vehicle 'wu2020' of digest" in w for w in warnings)
    assert any("equivalent corner mass" in w and "did not test" in w for w in warnings)
    # The same name, other parameters (an edited copy): only the digest tells them apart.
    corners = {c: dataclasses.replace(s, spring_stiffness=30e3) for c, s in vehicle.corners.items()}
    edited = fc.consistency_warnings(records, vehicle.replace(corners=corners))
    assert len(edited) == 1 and "other parameters" in edited[0]
    renamed = vehicle.replace(name="wu2020-copy")
    assert fc.consistency_warnings(records, renamed) == [
        "rig.toml names vehicle 'wu2020'; the forecast is for 'wu2020-copy'"
    ]


def test_consistency_warnings_on_a_rig_sampled_too_coarsely_for_its_speed(paper_car_case):
    # A 50 Hz rig at 20 m/s (0.4 m of road per step; ridecast rig refuses dt > 0.00883 s):
    # the forecast and its --error reference share the aliased road columns, so --error
    # reported 1.9 % heave error where the truth was 26 %, silently. Same criterion as the
    # rig's (one function, coarse_time_step); the 200 Hz rig (0.1 m per step) gets no warning.
    vehicle, records, _ = paper_car_case
    assert records.speed == 20.0
    assert not any("too coarse" in w for w in fc.consistency_warnings(records, vehicle))
    inputs = road_wheel_inputs(vehicle, 20.0, 6.0, dt=0.02, road="iso8608:C", seed=2)
    coarse = rig.virtual_rig_from_inputs(vehicle, inputs)
    warned = [w for w in fc.consistency_warnings(coarse, vehicle) if "too coarse" in w]
    assert len(warned) == 1 and "0.00883 s" in warned[0], warned
    from ridecast.road.wheels import coarse_time_step

    assert coarse_time_step(0.02, 20.0) in warned[0]
    assert coarse_time_step(0.0088, 20.0) is None


def test_consistency_warnings_on_offsets_and_slow_clocks(paper_car_case):
    # Gravity left in the accelerations (a DC-coupled sensor) had given paper 9.9 m/s^2
    # heave RMS for 0.82; a time column in ms read as s (a 0.2 Hz rig) a forecast without a
    # word. Both are said; the clean records say nothing (their |mean| / RMS is below 0.05).
    vehicle, records, _ = paper_car_case
    corners = dict(records.corners)
    corners["rear_left"] = dataclasses.replace(  # no force column: nothing else can tell
        corners["rear_left"],
        sprung_acc=records.corners["rear_left"].sprung_acc + 9.80665,
        suspension_force=None,
    )
    lifted = dataclasses.replace(records, corners=corners)
    warned = fc.consistency_warnings(lifted, vehicle)
    assert len(warned) == 1 and warned[0].startswith("rear_left: sprung_acc has a mean of 9.8")
    assert "(gravity left in?)" in warned[0]
    slow = dataclasses.replace(records, time=records.time * 1000.0, speed=None)
    warned = fc.consistency_warnings(slow, vehicle)
    assert any(w.startswith("the rig is sampled at 0.2 Hz") and "in ms" in w for w in warned)
    # time in s declared as ms (a 6 s test read as 0.006 s at 200 kHz) had been said only as
    # three unit slips of the travel and one flipped sign (the 1-20 Hz kinematic check on a
    # 6 ms record); it is said once, as a record too short, asking about the time's unit
    short = dataclasses.replace(records, time=records.time / 1000.0, speed=None)
    warned = fc.consistency_warnings(short, vehicle)
    assert len(warned) == 1 and "last 0.006005 s" in warned[0], warned  # 1201 samples
    assert "declared as ms" in warned[0]
    # a short record at a usual rate (1 s at 200 Hz) is short, not a unit slip
    channels = ("road", "sprung_acc", "unsprung_acc", "travel", "suspension_force")
    short = dataclasses.replace(
        records,
        time=records.time[:201],
        corners={
            corner: dataclasses.replace(
                record, **{name: getattr(record, name)[:201] for name in channels}
            )
            for corner, record in records.corners.items()
        },
    )
    warned = [w for w in fc.consistency_warnings(short, vehicle) if "too short" in w]
    assert len(warned) == 1 and "last 1.005 s" in warned[0] and "ms" not in warned[0], warned
    # a 2 s test of 400 samples at 200 Hz (times 0 to 1.995 s) is long enough: its span had
    # been taken for its length ("the rig records last 2 s, too short ... need 2 s")
    kept = {
        corner: dataclasses.replace(
            record, **{name: getattr(record, name)[:400] for name in channels}
        )
        for corner, record in records.corners.items()
    }
    two = dataclasses.replace(records, time=records.time[:400], corners=kept)
    assert not [w for w in fc.consistency_warnings(two, vehicle) if "too short" in w]
    # a slow rig of a plausible length (60 s at 20 Hz) is slow, not a unit slip
    slow = dataclasses.replace(records, time=records.time * 10.0, speed=None)
    warned = [w for w in fc.consistency_warnings(slow, vehicle) if "sampled at" in w]
    assert len(warned) == 1 and "20 Hz" in warned[0] and "in ms" not in warned[0]
    # A coarse but sound rig (40 Hz at 5 m/s, what ridecast rig writes) is not questioned.
    inputs = road_wheel_inputs(vehicle, 5.0, 6.0, dt=0.025, road="iso8608:C", seed=2)
    assert fc.consistency_warnings(rig.virtual_rig_from_inputs(vehicle, inputs), vehicle) == []


def test_consistency_warnings_on_the_suspension_force(paper_car_case):
    # A freely guided sprung mass: F_s = m_s a_s. A flipped sign, or a force 20 % off
    # (friction, wrong units), is named; the noisy rig (2 % on each, 3 % apart) is not.
    vehicle, records, _ = paper_car_case
    record = records.corners["front_left"]
    flipped = dataclasses.replace(record, suspension_force=-record.suspension_force)
    scaled = dataclasses.replace(
        records.corners["rear_right"],
        suspension_force=0.8 * records.corners["rear_right"].suspension_force,
    )
    changed = dataclasses.replace(
        records, corners={**records.corners, "front_left": flipped, "rear_right": scaled}
    )
    warnings = fc.consistency_warnings(changed, vehicle)
    assert len(warnings) == 2
    assert warnings[0].startswith("front_left: suspension_force is anti-correlated")
    assert warnings[1].startswith("rear_right: suspension_force differs") and "20%" in warnings[1]
    inputs = road_wheel_inputs(vehicle, 20.0, 6.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=2)
    noisy = rig.virtual_rig_from_inputs(vehicle, inputs, noise=0.02, seed=1)
    assert fc.consistency_warnings(noisy, vehicle) == []


def test_consistency_warnings_on_the_units_of_travel(paper_car_case):
    # travel = z_s - z_u, so the travel equals the second integral of sprung_acc -
    # unsprung_acc (1.004-1.006 here in the 1-20 Hz band; within 1 % with 2 % noise on
    # every channel, tested above by the silence of the noisy rig). Travel in mm read as m
    # made the assembly forecast 140 times too small with no word; accelerations in g read
    # as m/s^2 are caught the same way.
    vehicle, records, _ = paper_car_case
    record = records.corners["front_left"]
    millimetres = dataclasses.replace(record, travel=1000.0 * record.travel)
    in_g = dataclasses.replace(
        records.corners["rear_left"],
        sprung_acc=records.corners["rear_left"].sprung_acc / 9.81,
        unsprung_acc=records.corners["rear_left"].unsprung_acc / 9.81,
    )
    flipped = dataclasses.replace(
        records.corners["rear_right"], travel=-records.corners["rear_right"].travel
    )
    changed = dataclasses.replace(
        records,
        corners={
            **records.corners,
            "front_left": millimetres,
            "rear_left": in_g,
            "rear_right": flipped,
        },
    )
    warnings = [w for w in fc.consistency_warnings(changed, vehicle) if "the travel is" in w]
    assert len(warnings) == 3
    assert warnings[0].startswith("front_left: the travel is 1e+03 times")
    assert warnings[1].startswith("rear_left: the travel is 9.8")
    assert warnings[2].startswith("rear_right: the travel is anti-correlated")
    assert fc.consistency_warnings(records, vehicle) == []


def test_consistency_warnings_on_the_unit_of_one_accelerometer(paper_car_case):
    # One corner's sprung accelerometer in g, read as m/s^2 (the units table's default), on a
    # rig without a suspension_force column: the travel is then 1.2-1.3 times the second
    # integral of sprung_acc - unsprung_acc and still correlated with it (0.5-0.8), so no
    # word was said, and the paper and forces forecasts came out 43 % off in heave. The fit
    # s = a I(z_s'') - b I(z_u'') gives a = 9.8 (b = 1.0): said, naming the accelerometer.
    # The unsprung one likewise; 10 % noise on every channel leaves both scales within 2.
    vehicle, records, _ = paper_car_case
    g = 9.80665
    sprung_in_g = dataclasses.replace(
        records.corners["front_left"],
        sprung_acc=records.corners["front_left"].sprung_acc / g,
        suspension_force=None,
    )
    unsprung_in_g = dataclasses.replace(
        records.corners["rear_right"], unsprung_acc=records.corners["rear_right"].unsprung_acc / g
    )
    changed = dataclasses.replace(
        records,
        corners={**records.corners, "front_left": sprung_in_g, "rear_right": unsprung_in_g},
    )
    warnings = fc.consistency_warnings(changed, vehicle)
    assert len(warnings) == 3, warnings
    assert warnings[0].startswith("front_left: the travel is the second integral")
    assert "only with sprung_acc multiplied by 9.8" in warnings[0]
    assert "unsprung_acc multiplied" not in warnings[0]
    assert warnings[1].startswith("rear_right: the travel is the second integral")
    assert "only with unsprung_acc multiplied by 9.9" in warnings[1]
    # ... and the wheel, 1/g of the road, does not follow it (the road check, below)
    assert warnings[2].startswith("rear_right: the wheel does not follow the road")
    noisy = rig.add_measurement_noise(records, 0.1, seed=1)
    assert not [w for w in fc.consistency_warnings(noisy, vehicle) if "the travel" in w]


def test_an_on_off_damper_rig_is_not_asked_about_its_units(paper_car_case):
    # The virtual rig of an on/off damper without a valve lag slides: its sampled body
    # accelerations chatter and fit the travel with scales of -1.5..0.95 (G_SLIP_FACTOR's
    # docstring). ridecast's own SI records had been asked "is the unit of sprung_acc
    # right?" on three corners; only a scale that looks like g (or 1 / g) is said.
    from ridecast.control import parse_controller
    from ridecast.road import road_wheel_inputs

    vehicle = paper_car_case[0]
    inputs = road_wheel_inputs(vehicle, 20.0, 4.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=1)
    records = rig.virtual_rig_from_inputs(
        vehicle, inputs, controller=parse_controller("semi_skyhook")
    )
    assert not [w for w in fc.consistency_warnings(records, vehicle) if "unit of" in w]


def test_consistency_warnings_on_the_unit_of_the_road(paper_car_case):
    # One corner's road in mm read as m: the wheel's motion, the second integral of
    # unsprung_acc, is then 0.001 times the road in 1-5 Hz, where a tyre on the road keeps
    # them about equal. Nothing had said it, and the assembly forecast's error read 0.0 %
    # (its reference runs on the same road columns). Said, naming the corner; 20 % noise on
    # every channel leaves the ratio within 0.97-1.44 (ROAD_CHECK_RATIO's docstring), and a
    # road with no content in the band (an 8 Hz sine) is not checked.
    vehicle, records, _ = paper_car_case
    in_mm = dataclasses.replace(
        records.corners["rear_left"], road=records.corners["rear_left"].road * 1e3
    )
    changed = dataclasses.replace(records, corners={**records.corners, "rear_left": in_mm})
    warnings = [w for w in fc.consistency_warnings(changed, vehicle) if "follow the road" in w]
    assert len(warnings) == 1 and warnings[0].startswith("rear_left: the wheel does not")
    assert "is 0.00102 times the road in 1-5 Hz" in warnings[0]  # 1.02 for the true road
    noisy = rig.add_measurement_noise(records, 0.2, seed=2)
    assert not [w for w in fc.consistency_warnings(noisy, vehicle) if "follow the road" in w]
    time = records.time
    sine = 0.005 * np.sin(2 * np.pi * 8.0 * time)
    wheel = fc._second_integral(time, records.corners["front_left"].unsprung_acc)
    assert fc._road_check(time, sine, wheel) is None


def test_an_assembly_that_cannot_fit_says_what_the_records_checks_found(paper_car_case):
    # Time in ms read as s (rig.toml declaring no rate): the assembly's fits refuse the
    # 0.2 Hz records, and the error had stood alone; the consistency check's question
    # (time in ms read as s?) is now said with it, as the other methods' warnings say it.
    vehicle, records, _ = paper_car_case
    slow = dataclasses.replace(records, time=records.time * 1e3)
    with pytest.raises(InputError) as info:
        fc.forecast(slow, vehicle, "assembly")
    message = str(info.value)
    assert message.startswith("rig record: a sample rate of 0.2 Hz is too low to identify")
    assert "is its time in ms read as s?" in message


def test_forecast_takes_the_vehicle_rig_toml_names(paper_car_case, tmp_path):
    # Without --vehicle the forecast was for wu2020 whatever rig.toml said: a rig of mpe2023
    # came out 74-84 % off with exit status 0, and a rig of an edited copy of wu2020 (same
    # name, other dampers) 37 % off. Now the vehicle rig.toml records, by its source; one
    # that cannot be loaded as it was asks for --vehicle rather than guess.
    import dataclasses

    from ridecast.cli.forecast import default_vehicle
    from ridecast.vehicle import load_vehicle

    _, records, _ = paper_car_case

    def named(vehicle, source=""):
        return default_vehicle(dataclasses.replace(records, vehicle=vehicle, vehicle_source=source))

    assert named("mpe2023", "preset mpe2023") == "mpe2023"
    assert named("mpe2023") == "mpe2023"  # a rig.toml without vehicle_source
    assert named("") == "wu2020"
    edited = tmp_path / "edited.toml"
    edited.write_text(load_vehicle("wu2020").to_toml())
    assert named("wu2020", str(edited)) == str(edited)
    for vehicle, source in (
        ("wu2020", "preset wu2020, modified (corners)"),
        ("wu2020", str(tmp_path / "gone.toml")),
        ("prototype 7", ""),
    ):
        with pytest.raises(InputError, match="with --vehicle"):
            named(vehicle, source)
    # The virtual rig records its vehicle's source and digest, and write_rig / read_rig keep
    # them; a relative source is taken from the rig directory, not the working directory.
    back = rig.read_rig(rig.write_rig(records, tmp_path / "rig"))
    assert back.vehicle_source == records.vehicle_source == "preset wu2020"
    assert back.vehicle_digest == records.vehicle_digest == load_vehicle("wu2020").digest
    (tmp_path / "rig" / "car.toml").write_text(load_vehicle("wu2020").to_toml())
    relative = dataclasses.replace(back, vehicle_source="car.toml")
    assert default_vehicle(relative) == str(tmp_path / "rig" / "car.toml")
    # A car built in Python has no file to load: the rig says so, the forecast asks.
    built = load_vehicle("wu2020").replace(source="")
    unknown = rig.virtual_rig_from_inputs(built, records_inputs(records))
    assert unknown.vehicle_source == "unknown (built in Python)"
    with pytest.raises(InputError, match="with --vehicle"):
        default_vehicle(unknown)


def records_inputs(records):
    """The wheel inputs of a rig's records (road columns and their spline rates)."""
    from ridecast.road import WheelInputs
    from ridecast.road.wheels import spline_rate

    road = np.array([records.corners[c].road for c in CORNERS])
    return WheelInputs(
        time=records.time, vertical=road, vertical_velocity=spline_rate(records.time, road)
    )


def test_a_changed_vehicle_says_so_in_its_source():
    from ridecast.vehicle import load_vehicle

    vehicle = load_vehicle("wu2020")
    corners = {c: dataclasses.replace(s, damping=3000.0) for c, s in vehicle.corners.items()}
    assert vehicle.replace(corners=corners).source == "preset wu2020, modified (corners)"
    assert vehicle.replace(source="mine").source == "mine"
    # The digest follows the parameters only.
    assert vehicle.replace(name="copy", description="x").digest == vehicle.digest
    assert vehicle.replace(corners=corners).digest != vehicle.digest


def test_an_ideal_on_off_law_is_said_to_floor_the_errors():
    # An on/off damper without a valve lag slides: its waveforms depend on the integration
    # step (control.ideal_on_off), and every method's waveform error has that floor (the case
    # study's semi_skyhook run: 68 % for every method, 13 % with the loop closed on the law,
    # 0.8 % with a 5 ms valve lag). The reference says so; with a lag it does not.
    import warnings

    from ridecast import case_study
    from ridecast.control import parse_controller
    from ridecast.errors import RidecastWarning

    vehicle = load_vehicle("wu2020")
    inputs = road_wheel_inputs(vehicle, 20.0, 1.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=2)
    ideal = parse_controller("semi_skyhook")
    records = rig.virtual_rig_from_inputs(vehicle, inputs, controller=ideal)
    with pytest.warns(RidecastWarning, match="semi_skyhook switches its damper without a valve"):
        fc.direct_simulation(records, vehicle, controller=ideal)
    # The lag is advised as another damper, not as a finer model of this one (with 5 ms the
    # case study's heave_acc RMS is 0.854 m/s^2 against 0.716, the passive car's 0.809; the
    # warning had offered it as the fix, "0.8 %").
    with pytest.warns(RidecastWarning, match="removes that but is another damper"):
        fc.direct_simulation(records, vehicle, controller=ideal)
    lagged = parse_controller("semi_skyhook:time_constant=0.005")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fc.direct_simulation(records, vehicle, controller=lagged)
    # The case study's finding, for the same law only.
    assert "slides on v_b = 0" in case_study._sliding_finding(ideal)
    assert "semi_skyhook: damper F = -c v_r" in case_study._sliding_finding(ideal)
    # Not every error is the floor: the case study's open-loop replay keeps 35 % for heave_acc
    # with a 5 ms valve lag, and its seat_acc errors (36-39 %) are not the sliding's (the seat
    # is step-robust to 0.6 %); it had said "Every active forecast error below is floored".
    finding = case_study._sliding_finding(ideal)
    assert "Every active forecast error" not in finding and "open-loop replay" in finding
    assert "another damper" in finding
    assert case_study._sliding_finding(lagged) is None
    assert case_study._sliding_finding(parse_controller("skyhook")) is None
