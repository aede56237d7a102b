"""Wheel inputs at speed, rig patterns, events and test signals."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy import integrate

from ridecast.errors import InputError
from ridecast.road import (
    CORNERS,
    chirp_road,
    chirp_signal,
    cosine_bump,
    iso8608_profile,
    iso8608_profiles,
    pothole,
    rig_inputs,
    rig_pattern,
    road_wheel_inputs,
    sample_track,
    sine_road,
    sine_signal,
    step,
    wheel_inputs,
)
from ridecast.road.profile import RoadProfile

VEHICLE_FILE = Path(__file__).resolve().parents[1] / "src" / "ridecast" / "vehicle.py"


def test_rear_is_front_delayed_by_wheelbase_over_speed():
    road = iso8608_profile("C", 200.0, 0.05, seed=2)
    wheelbase, speed = 2.6, 20.0
    dt = wheelbase / speed / 100  # the delay L/v is exactly 100 steps
    inputs = wheel_inputs(road, wheelbase, speed, 5.0, dt)
    front, rear = inputs.vertical[[0, 1]], inputs.vertical[[2, 3]]
    # exact up to float rounding of the positions (s0 + v t - L vs s0 + v (t - L/v))
    np.testing.assert_allclose(rear[:, 100:], front[:, :-100], rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        inputs.vertical_velocity[[2, 3], 100:],
        inputs.vertical_velocity[[0, 1], :-100],
        rtol=0,
        atol=1e-9,
    )
    # rear wheels start at the profile's start by default
    assert inputs.vertical[2, 0] == road.left[0]
    assert inputs.corners == CORNERS


@pytest.mark.skipif(not VEHICLE_FILE.exists(), reason="ridecast.vehicle not written yet")
def test_with_vehicle_preset():
    import ridecast

    vehicle = ridecast.load_vehicle("wu2020")
    road = iso8608_profile("C", 200.0, 0.05, seed=2, track_width=vehicle.track_width)
    speed = 20.0
    steps = 130  # L / v = 2.6 / 20 s = 0.13 s = 130 ms steps of 1 ms
    inputs = wheel_inputs(road, vehicle, speed, 2.0, vehicle.wheelbase / speed / steps)
    np.testing.assert_allclose(
        inputs.vertical[[2, 3], steps:], inputs.vertical[[0, 1], :-steps], rtol=0, atol=1e-12
    )
    assert inputs.front_position[0] == pytest.approx(vehicle.wheelbase)


def test_interpolation_and_velocity_are_consistent():
    road = iso8608_profile("C", 100.0, 0.05, seed=3, lateral_class="A")
    speed = 10.0
    dt = 0.05 / speed / 4  # four time steps per profile segment: steps never straddle a sample
    inputs = wheel_inputs(road, 2.5, speed, 7.0, dt)
    # on samples (every 4th step) the input is the profile value itself
    np.testing.assert_allclose(
        inputs.vertical[0, ::4], road.left[50 : 50 + inputs.time[::4].size], rtol=0, atol=1e-15
    )
    np.testing.assert_allclose(
        inputs.vertical[1, ::4], road.right[50 : 50 + inputs.time[::4].size], rtol=0, atol=1e-15
    )
    # velocity is the exact derivative of the interpolant: integrating it gives the displacement
    for values, rates in (
        (inputs.vertical, inputs.vertical_velocity),
        (inputs.lateral, inputs.lateral_velocity),
    ):
        integral = values[:, :1] + np.concatenate(
            [np.zeros((4, 1)), np.cumsum(rates[:, :-1] * dt, axis=1)], axis=1
        )
        np.testing.assert_allclose(integral, values, rtol=0, atol=1e-12)  # float summation


def test_velocity_of_sine_road_converges():
    # z = a sin(2 pi x / lambda): at speed v the exact velocity is a v 2 pi / lambda cos(.)
    amplitude, wavelength, speed = 0.01, 2.0, 15.0
    errors = []
    for dx in (0.01, 0.005):
        road = sine_road(amplitude, wavelength, length=60.0, dx=dx)
        inputs = wheel_inputs(road, 2.0, speed, 3.0, 0.001)
        x = inputs.front_position
        exact = amplitude * speed * 2 * np.pi / wavelength * np.cos(2 * np.pi * x / wavelength)
        errors.append(np.max(np.abs(inputs.vertical_velocity[0] - exact)))
    # the segment slope is first-order accurate at arbitrary points: error ~ dx
    assert errors[1] < 0.6 * errors[0]
    assert errors[1] < amplitude * speed * (2 * np.pi / wavelength) ** 2 * 0.005


def test_left_wheels_on_left_track():
    road = cosine_bump(0.05, 0.5, position=5.0, length=20.0, dx=0.01, track="left")
    inputs = wheel_inputs(road, 2.0, 5.0, 2.5, 0.001)
    # the crest lies on a sample, and the interpolant passes through it (measured exact)
    assert inputs.corner("front_left").max() == pytest.approx(0.05, abs=1e-6)
    assert inputs.corner("rear_left").max() == pytest.approx(0.05, abs=1e-6)
    assert np.all(inputs.corner("front_right") == 0.0)
    assert np.all(inputs.corner("rear_right") == 0.0)


def test_batched_inputs():
    # 70 realisations: two sampling batches of 64, the second partial.
    batch = iso8608_profiles("C", 100.0, 0.05, realizations=70, seed=4, lateral_class="A")
    inputs = wheel_inputs(batch, 2.6, 20.0, 4.0, 0.01)
    assert inputs.vertical.shape == (70, 4, inputs.time.size)
    assert inputs.n_realizations == 70
    for r in (1, 63, 64, 69):
        single = wheel_inputs(batch.realization(r), 2.6, 20.0, 4.0, 0.01)
        for name in ("vertical", "vertical_velocity", "lateral", "lateral_velocity"):
            np.testing.assert_array_equal(getattr(inputs, name)[r], getattr(single, name))


def test_profile_too_short_and_bad_arguments():
    road = iso8608_profile("C", 100.0, 0.05, seed=5)
    with pytest.raises(InputError, match="too short"):
        wheel_inputs(road, 2.6, 20.0, 5.0, 0.01)  # needs 2.6 + 100 m
    wheel_inputs(road, 2.6, 20.0, 4.87, 0.01)  # 2.6 + 97.4 = 100 m: fits exactly
    with pytest.raises(InputError, match="rear wheels"):
        wheel_inputs(road, 2.6, 20.0, 1.0, 0.01, start=1.0)
    with pytest.raises(InputError, match="speed"):
        wheel_inputs(road, 2.6, 0.0, 1.0, 0.01)
    with pytest.raises(InputError, match="dt"):
        wheel_inputs(road, 2.6, 10.0, 1.0, 0.0)
    with pytest.raises(InputError, match="wheelbase"):
        wheel_inputs(road, -1.0, 10.0, 1.0, 0.01)
    with pytest.raises(InputError, match="Vehicle"):
        wheel_inputs(road, "car", 10.0, 1.0, 0.01)


def test_rig_patterns():
    z = np.array([0.01])
    assert rig_pattern("heave", z)[:, 0].tolist() == [0.01, 0.01, 0.01, 0.01]
    # ISO 8855: pitch nose down positive (front down, rear up); roll left side up positive
    assert rig_pattern("pitch", z)[:, 0].tolist() == [-0.01, -0.01, 0.01, 0.01]
    assert rig_pattern("roll", z)[:, 0].tolist() == [0.01, -0.01, 0.01, -0.01]
    assert rig_pattern("warp", z)[:, 0].tolist() == [0.01, -0.01, -0.01, 0.01]
    # patterns are orthogonal (independent rig modes)
    signs = np.array([rig_pattern(p, [1.0])[:, 0] for p in ("heave", "pitch", "roll", "warp")])
    np.testing.assert_array_equal(signs @ signs.T, 4 * np.eye(4))
    t = np.linspace(0, 2, 2001)
    z, v = sine_signal(t, 0.005, 1.5)
    inputs = rig_inputs("roll", t, z, v)
    assert inputs.vertical.shape == (4, t.size) and inputs.speed == 0.0
    np.testing.assert_array_equal(inputs.vertical_velocity[1], -v)
    with pytest.raises(InputError, match="rig pattern"):
        rig_pattern("bounce", z)


def test_signals_derivatives():
    t = np.linspace(0.0, 10.0, 200_001)
    for z, v in (
        sine_signal(t, 0.01, 2.0),
        chirp_signal(t, 0.01, 0.5, 20.0, method="linear"),
        chirp_signal(t, 0.01, 0.5, 20.0, method="logarithmic"),
    ):
        # central differences: error ~ (2 pi f)^3 a dt^2 / 6 = 8.3e-6 m/s at 20 Hz, dt = 5e-5 s
        np.testing.assert_allclose(np.gradient(z, t)[1:-1], v[1:-1], rtol=0, atol=1e-5)
    # the logarithmic chirp's instantaneous frequency: zero crossings near the end are
    # half a period 1/(2 f) apart, f -> 20 Hz
    z, _ = chirp_signal(t, 1.0, 0.5, 20.0, method="logarithmic")
    crossings = t[np.nonzero(np.diff(np.sign(z)))[0]]
    assert 1.0 / (2.0 * np.diff(crossings[-3:]).mean()) == pytest.approx(20.0, rel=0.02)


def test_events():
    bump = cosine_bump(0.08, 2.0, position=3.0, length=10.0, dx=0.001)
    assert bump.left.max() == pytest.approx(0.08)
    assert bump.left[np.argmax(bump.left)] == bump.left[4000]  # peak at the bump's middle
    # area under h/2 (1 - cos): h l / 2 (the trapezoid rule is exact on a whole raised
    # cosine: round-off, measured 2e-16)
    assert integrate.trapezoid(bump.left, bump.distance) == pytest.approx(0.08, rel=1e-6)
    np.testing.assert_array_equal(bump.left, bump.right)

    hole = pothole(0.04, 0.6, position=2.0, length=5.0, dx=0.01)
    assert hole.left.min() == -0.04 and np.all(hole.right == 0.0)
    width = np.ptp(hole.distance[hole.left < 0])
    assert width == pytest.approx(0.6, abs=0.011)  # sharp edges: within one sample
    rounded = pothole(0.04, 0.6, edge_length=0.2, position=2.0, length=5.0, dx=0.01)
    assert np.max(np.abs(np.diff(rounded.left))) < 0.04 * np.pi / 2 * 0.01 / 0.2 * 1.01

    up = step(0.02, position=1.0, length=3.0, dx=0.01, track="opposite")
    assert up.left[-1] == 0.02 and up.right[-1] == -0.02 and up.left[99] == 0.0
    ramp = step(0.02, ramp_length=0.5, position=1.0, length=3.0, dx=0.01)
    assert np.all(np.diff(ramp.left) >= 0.0) and ramp.left[150] == pytest.approx(0.02)

    chirp = chirp_road(0.01, 10.0, 1.0, length=100.0, dx=0.001, method="linear")
    crossings = chirp.distance[np.nonzero(np.diff(np.sign(chirp.left)))[0]]
    # near the end the wavelength is 1 m: zero crossings 0.5 m apart
    assert np.diff(crossings[-3:]).mean() == pytest.approx(0.5, rel=0.02)

    with pytest.raises(InputError, match="within the profile"):
        cosine_bump(0.05, 2.0, position=9.0, length=10.0)
    with pytest.raises(InputError, match="track"):
        cosine_bump(0.05, 1.0, track="middle")
    # a phase that is not a number had given an all-NaN signal (and a road refused for
    # its heights, not its phase)
    with pytest.raises(InputError, match=r"^phase = nan: must be finite \[rad\]$"):
        sine_road(0.01, 5.0, phase=float("nan"))
    with pytest.raises(InputError, match=r"^phase = inf: must be finite \[rad\]$"):
        sine_signal([0.0, 1.0], 0.01, 1.0, phase=float("inf"))


@pytest.mark.parametrize(
    ("make", "name"),
    [
        # each was lost or aliased without a word: an all-zero profile, a 0.3 m bump
        # peaking 25 % low, a pothole with no sample inside, a 0.015 m sine read as 0.03 m
        (lambda: cosine_bump(0.08, 0.1, length=20.0, dx=0.25), "bump_length"),
        (lambda: cosine_bump(0.08, 0.3, length=20.0, dx=0.2), "bump_length"),
        (lambda: pothole(0.04, 0.005, dx=0.01), "pothole_length"),
        (lambda: sine_road(0.01, 0.015, dx=0.01), "wavelength"),
        # exactly 2 dx at phase 0 samples the zeros: a flat road (3.5e-14 m)
        (lambda: sine_road(0.01, 0.02, dx=0.01), "wavelength"),
        (lambda: chirp_road(0.01, 1.0, 0.01, dx=0.01), "shortest wavelength"),
    ],
)
def test_events_the_grid_cannot_carry_are_refused(make, name):
    with pytest.raises(InputError, match=f"{name} = .*too short for dx"):
        make()


def test_events_at_the_sampling_limits_are_kept():
    # The main lobe at or just below the Nyquist frequency: 4 samples per bump, 2 per
    # pothole, 2.5 per wavelength (a sine at 2.5 dx still reaches 95 % of its amplitude).
    assert cosine_bump(0.08, 1.0, position=1.0, length=2.0, dx=0.25).left.max() == 0.08
    assert pothole(0.04, 0.02, position=1.0, length=2.0, dx=0.01).left.min() == -0.04
    assert sine_road(0.01, 0.025, dx=0.01).left.max() > 0.0095


def test_profile_event_interpolated_at_speed():
    # a step at 10 m seen by the front wheels at t = (10 - 2) / 4 s and the rear L/v later
    road = step(0.03, position=10.0, length=20.0, dx=0.01)
    inputs = wheel_inputs(road, 2.0, 4.0, 3.5, 0.005)
    rise_front = inputs.time[np.argmax(inputs.vertical[0] > 0.015)]
    rise_rear = inputs.time[np.argmax(inputs.vertical[2] > 0.015)]
    # within one sample interval (0.005 s): the rise is found on the sample grid
    assert rise_front == pytest.approx((10.0 - 2.0) / 4.0, abs=0.005)
    assert rise_rear - rise_front == pytest.approx(2.0 / 4.0, abs=0.005)
    assert isinstance(road, RoadProfile)


def test_the_velocity_is_the_rate_at_the_sample_not_the_held_slope(wu2020):
    # A step of the rig's 5 ms at 20 m/s spans two 5 cm segments: the velocity samples are
    # the interpolant's slope at each sample time, not the held slope (u[k+1] - u[k]) / dt
    # (a review proposed it). They reach only the direct term (the tyre damping's force),
    # where the rate at the sample is the closer to the road's: against a run 20 times
    # finer in time on the same road, the quarter car's wheel acceleration errs by 4 % RMS
    # with it and 7.5 % with the held slope.
    import dataclasses

    from ridecast import rig

    vehicle = wu2020.replace(
        corners={c: dataclasses.replace(s, tire_damping=300.0) for c, s in wu2020.corners.items()}
    )
    fine = road_wheel_inputs(vehicle, 20.0, 4.0, dt=0.00025, road="iso8608:C", seed=2)
    coarse = road_wheel_inputs(vehicle, 20.0, 4.0, dt=0.005, road="iso8608:C", seed=2)
    # the same road (one seed is one road at any spacing; the synthesis to ~1e-10 m)
    np.testing.assert_allclose(coarse.vertical, fine.vertical[:, ::20], rtol=0, atol=1e-9)
    held = np.diff(coarse.vertical, axis=1) / coarse.dt
    off = coarse.vertical_velocity[:, :-1] - held
    # the premise: the two velocities differ materially (measured 0.26 of the RMS; the pinned
    # 0.26 had been this run's own output, the errors below are the physics)
    assert np.sqrt(np.mean(off**2)) / np.sqrt(np.mean(held**2)) > 0.1

    def wheel_acc(inputs, velocity):
        return rig.quarter_car_response(
            vehicle, "rear_left", inputs.time, inputs.vertical[2], road_velocity_values=velocity
        )["unsprung_acc"]

    reference = wheel_acc(fine, fine.vertical_velocity[2])[::20]

    def error(velocity):
        difference = wheel_acc(coarse, velocity) - reference
        return np.sqrt(np.mean(difference**2) / np.mean(reference**2))

    point = error(coarse.vertical_velocity[2])
    assert point < 0.05 and error(np.append(held[2], held[2, -1])) > 1.5 * point


@pytest.mark.parametrize("position", [10.0, 10.003, 10.005])
def test_a_sharp_pothole_is_as_long_as_stated(position):
    # pothole(0.05, 0.5, dx=0.01) had 51 samples at full depth over [10.0, 10.5]: its
    # sampled profile dipped from 9.99 to 10.51 m, area -0.0255 for -0.025. Each sample is
    # now the depth times its cell's share of the pothole, on or off the grid.
    hole = pothole(0.05, 0.5, position=position, length=20.0, dx=0.01)
    assert integrate.trapezoid(hole.left, hole.distance) == pytest.approx(-0.025, rel=1e-12)
    dipped = hole.distance[hole.left < 0.0]
    assert dipped[0] > position - 0.005 and dipped[-1] < position + 0.5 + 0.005
    assert np.count_nonzero(hole.left == -0.05) in (49, 50)
    if position != 10.003:  # an edge on a sample or midway: half depth there
        for edge in (position, position + 0.5):
            assert np.interp(edge, hole.distance, hole.left) == pytest.approx(-0.025, rel=1e-9)


def test_the_refusal_states_the_rule_that_failed():
    # sine_road(0.01, 0.02, dx=0.01) said "needs wavelength >= 2 dx; use dx <= 0.01 m",
    # both of which held: a sine needs more than 2 samples a wavelength.
    with pytest.raises(InputError) as info:
        sine_road(0.01, 0.02, dx=0.01)
    assert str(info.value).endswith("needs wavelength > 2 dx); use dx < 0.01 m")
    with pytest.raises(InputError) as info:  # a pothole may be exactly 2 dx long
        pothole(0.04, 0.015, dx=0.01)
    assert str(info.value).endswith("needs pothole_length >= 2 dx); use dx <= 0.0075 m")


def test_a_sharp_step_at_the_start_is_refused():
    # step(0.02, position=0) returned a flat profile at 0.02 m: no step at all.
    with pytest.raises(InputError, match=r"^position = 0.0: a sharp step must lie after"):
        step(0.02, position=0.0, length=3.0, dx=0.01)
    ramp = step(0.02, ramp_length=0.5, position=0.0, length=3.0, dx=0.01)  # a ramp from 0 m
    assert ramp.left[0] == 0.0 and ramp.left[-1] == pytest.approx(0.02)
    first = step(0.02, position=0.01, length=3.0, dx=0.01)  # one sample in: a step
    assert first.left[0] == 0.0 and first.left[1] == 0.02


def test_event_and_wheel_arguments_that_are_no_numbers_are_input_errors(wu2020, tmp_path):
    # each was a bare ValueError, TypeError or AttributeError, or taken (a NaN velocity)
    for call, message in (
        (lambda: cosine_bump("x", 1.0), "height = 'x': must be a number [m]"),
        (lambda: pothole(0.1, 1.0, edge_length="x"), "edge_length = 'x': must be a number [m]"),
        (lambda: step(0.1, ramp_length="x"), "ramp_length = 'x': must be a number [m]"),
        (lambda: sine_signal([0.0, 1.0], "x", 1.0), "amplitude = 'x': must be a number [m]"),
        (
            lambda: wheel_inputs(iso8608_profile("C", 100.0), 2.6, "x", 1.0, 0.01),
            "speed = 'x': must be a number [m/s]",
        ),
        (
            lambda: rig_inputs("heave", [0.0, 1.0, 2.0], [0.0, 0.0, 0.0], [0.0, np.nan, 0.0]),
            "velocity: value nan is not finite [m/s]",
        ),
    ):
        with pytest.raises(InputError) as info:
            call()
        assert str(info.value) == message
    # road_wheel_inputs takes a plain wheelbase as wheel_inputs does (a road file); a
    # generated road needs the track width too
    with pytest.raises(InputError, match=r"^vehicle 2.6: a generated road needs the track width"):
        road_wheel_inputs(2.6, 20.0, 1.0, dt=0.001, road="iso8608:C")
    path = tmp_path / "road.csv"
    iso8608_profile("C", 30.0, 0.02, seed=1).to_csv(path)
    plain = road_wheel_inputs(2.6, 20.0, 1.0, dt=0.001, road_file=path)
    np.testing.assert_array_equal(
        plain.vertical, road_wheel_inputs(wu2020, 20.0, 1.0, dt=0.001, road_file=path).vertical
    )
    # a numpy integer is a number of realisations (iso8608_profiles took it, this refused it)
    batch = road_wheel_inputs(
        wu2020, 20.0, 1.0, dt=0.001, road="iso8608:C", realizations=np.int64(2)
    )
    assert batch.n_realizations == 2


def test_a_road_too_fine_to_generate_names_the_speed_and_the_step(wu2020):
    # --speed 1e-9 said "length / dx = 2600000010001 ... dx = 1e-12 m", a dx nobody gave.
    with pytest.raises(InputError) as info:
        road_wheel_inputs(wu2020, 1e-9, 10.0, dt=0.001, road="iso8608:C")
    message = str(info.value)
    assert message.startswith("speed = 1e-09 m/s, dt = 0.001 s: the road, sampled every")
    assert message.endswith("more than 200 million; raise the speed or dt")


def test_a_road_file_too_coarse_for_the_wheel_hop_warns(tmp_path, wu2020):
    # Between its samples a road file is linear: at speed v a spacing dx holds road content
    # up to v / (2 dx). Distances in mm read as m (dx = 50 m: 0.2 Hz at 20 m/s) had run on a
    # nearly flat road without a word; a profilometer's 0.25 m at 20 m/s (40 Hz) says nothing.
    from ridecast.errors import RidecastWarning

    fine = tmp_path / "fine.csv"
    iso8608_profile("C", 60.0, 0.25, seed=1, band=(0.011, 2.0)).to_csv(fine)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RidecastWarning)
        road_wheel_inputs(wu2020, 20.0, 1.0, dt=0.001, road_file=fine)
    coarse = tmp_path / "mm.csv"
    RoadProfile(np.arange(40) * 50.0, np.zeros(40), np.zeros(40)).to_csv(coarse)
    with pytest.warns(
        RidecastWarning, match=r"every 50 m .* reaches v / \(2 dx\) = 0.2 Hz"
    ) as seen:
        road_wheel_inputs(wu2020, 20.0, 1.0, dt=0.001, road_file=coarse)
    assert "distances in mm?" in str(seen[0].message)
    assert seen[0].filename == __file__  # at the caller's line, not inside the package
    # 0.25 m at 5 m/s reaches 10 Hz: below the wheel hop, said without the mm hint
    with pytest.warns(RidecastWarning, match=r"at 5 m/s its road reaches .* = 10 Hz") as seen:
        road_wheel_inputs(wu2020, 5.0, 1.0, dt=0.001, road_file=fine)
    assert "mm?" not in str(seen[0].message)


def test_a_road_file_in_the_wrong_units_is_asked_about_them(tmp_path, wu2020):
    # Heights in mm had run with only a lift-off warning (heave RMS 1544 m/s^2), distances in
    # km had stopped at "too short": ridecast road --input asks about both of the same
    # files; simulate --road-file now does too. A class H road (0.49 m RMS) is not asked.
    from ridecast.errors import RidecastWarning

    road = iso8608_profile("C", 60.0, 0.05, seed=1)
    in_mm = tmp_path / "mm.csv"
    RoadProfile(road.distance, road.left * 1e3, road.right * 1e3).to_csv(in_mm)
    with pytest.warns(
        RidecastWarning, match=r"its (left|right) track varies by 1\d\.\d m RMS"
    ) as seen:
        road_wheel_inputs(wu2020, 20.0, 1.0, dt=0.001, road_file=in_mm)
    assert "heights in mm?" in str(seen[0].message)
    in_km = tmp_path / "km.csv"
    RoadProfile(road.distance / 1e3, road.left, road.right).to_csv(in_km)
    with pytest.warns(RidecastWarning, match=r"every 5e-05 m, .*distances in km\?"):
        with pytest.raises(InputError):  # 60 m in km is 0.06 m: too short, as before
            road_wheel_inputs(wu2020, 20.0, 1.0, dt=0.001, road_file=in_km)
    rough = tmp_path / "h.csv"
    iso8608_profile("H", 300.0, 0.05, seed=1).to_csv(rough)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RidecastWarning)
        road_wheel_inputs(wu2020, 20.0, 1.0, dt=0.001, road_file=rough)


def test_sample_track_interpolates_inside_and_refuses_to_extrapolate():
    distance = np.array([0.0, 1.0, 3.0])
    track = np.array([0.0, 0.01, -0.01])
    value, slope = sample_track(distance, track, np.array([0.5, 2.0, 3.0]))
    np.testing.assert_allclose(value, [0.005, 0.0, -0.01], rtol=0, atol=1e-15)
    np.testing.assert_allclose(slope, [0.01, -0.01, -0.01], rtol=0, atol=1e-15)
    # 3.5 m had been extrapolated along the last segment (-0.015 m) without a word.
    with pytest.raises(InputError, match=r"^position 3.5 m lies outside the track's 0..3 m"):
        sample_track(distance, track, np.array([1.0, 3.5]))
    with pytest.raises(InputError, match=r"strictly increasing"):
        sample_track(np.array([0.0, 1.0, 1.0]), track, np.array([0.5]))
    with pytest.raises(InputError, match=r"^track has shape \(2,\)"):
        sample_track(distance, track[:2], np.array([0.5]))
