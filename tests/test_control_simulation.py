"""Controlled time responses: linear route, RK4 stepper, limits, semi-active energy."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ridecast.control import (
    LQR,
    Actuator,
    ContinuousSkyhook,
    Groundhook,
    Hybrid,
    OnOffSkyhook,
    Passive,
    Skyhook,
    closed_loop,
    feedback,
    plant,
    run_controlled,
    simulate_controlled,
)
from ridecast.control.stepper import integrate
from ridecast.errors import InputError
from ridecast.models import build
from ridecast.road import iso8608_profiles, wheel_inputs
from ridecast.road.wheels import WheelInputs
from ridecast.simulate import lsim_foh, simulate

LQR_LAW = LQR(comfort_weight=1.0, travel_weight=1e4, tire_weight=1e5, force_weight=1e-6)


@pytest.fixture(scope="module")
def road_c(request):
    """Two realisations of an ISO 8608 class C road, 2 s at 20 m/s, dt = 1 ms."""
    from ridecast.vehicle import load_vehicle

    vehicle = load_vehicle("wu2020")
    profile = iso8608_profiles("C", length=50.0, dx=0.02, seed=11, realizations=2)
    return vehicle, wheel_inputs(profile, vehicle, speed=20.0, duration=2.0, dt=0.001)


def _max_relative(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_passive_equals_ridecast_simulate(road_c):
    vehicle, inputs = road_c
    reference = simulate(build(vehicle, "full8"), inputs)
    response = simulate_controlled("full8", vehicle, inputs, Passive())
    assert response.attrs["method"] == "linear"
    for channel in reference.channels:
        # Same exact discretisation of the same A: equal to rounding.
        np.testing.assert_allclose(
            response[channel],
            reference[channel],
            rtol=0,
            atol=1e-10 * np.abs(reference[channel]).max(),
        )
    assert np.all(response["front_left_actuator_force"] == 0.0)


@pytest.mark.parametrize(
    "law",
    [LQR_LAW, Skyhook(c_sky=2500.0), Groundhook(c_ground=1500.0), Hybrid(alpha=0.4)],
    ids=["lqr", "skyhook", "groundhook", "hybrid"],
)
def test_unconstrained_stepper_equals_linear_route_and_huge_f_max_changes_nothing(road_c, law):
    """The exact linear closed loop (lsim_foh) against RK4 on the continuous law, and the
    'saturated' law with f_max = 1e9 N (never reached) through the stepper."""
    vehicle, inputs = road_c
    linear = run_controlled("full8", vehicle, inputs, law)
    assert linear.method == "linear"
    stepper = run_controlled("full8", vehicle, inputs, law, method="stepper")
    saturated = run_controlled("full8", vehicle, inputs, law.with_actuator(f_max=1e9))
    assert saturated.method == "stepper"
    for run in (stepper, saturated):
        for channel in (
            "seat_acc",
            "front_left_body_acc",
            "rear_right_travel",
            "front_right_tire_force",
            "rear_left_actuator_force",
            "front_left_actuator_power",
        ):
            i = linear.channels.index(channel)
            # RK4 (h = 1 ms, |lambda| h <= 0.5) against the exact discretisation: measured
            # 1e-7..1e-6 of the channel's peak; 1e-5 leaves margin.
            assert _max_relative(run.values[i], linear.values[i]) < 1e-5, channel


def test_stepper_and_linear_route_agree_with_tyre_damping(road_c):
    """Both routes take the road velocity between samples as the displacement's slope: with
    tyre damping (where the velocity drives the car) they agree as without it, and the linear
    route's passive law is ridecast.simulate's passive car."""
    from conftest import replace_corners

    vehicle, inputs = road_c
    vehicle = replace_corners(vehicle, tire_damping=300.0)
    law = Skyhook(c_sky=2500.0)
    linear = run_controlled("full8", vehicle, inputs, law)
    stepper = run_controlled("full8", vehicle, inputs, law, method="stepper")
    for channel in ("seat_acc", "front_left_tire_force", "rear_right_travel"):
        i = linear.channels.index(channel)
        # As in the test above: RK4 at |lambda| h <= 0.5 within 1e-5 of the channel's peak.
        assert _max_relative(stepper.values[i], linear.values[i]) < 1e-5, channel
    passive = simulate_controlled("full8", vehicle, inputs, Passive())
    reference = simulate(build(vehicle, "full8"), inputs)
    # The same exact discretisation: equal to rounding.
    assert _max_relative(passive["heave_acc"], reference["heave_acc"]) < 1e-10


def _bump_inputs(dt=0.002, duration=0.5):
    """A 5 cm cosine bump (0.2 s long) under the front left wheel only: rig-style input."""
    t = np.arange(0.0, duration + 1e-12, dt)
    inside = (t > 0.05) & (t < 0.25)
    z = np.where(inside, 0.025 * (1.0 - np.cos(2 * np.pi * (t - 0.05) / 0.2)), 0.0)
    zd = np.where(inside, 0.025 * 2 * np.pi / 0.2 * np.sin(2 * np.pi * (t - 0.05) / 0.2), 0.0)
    vertical = np.zeros((4, t.size))
    velocity = np.zeros((4, t.size))
    vertical[0], velocity[0] = z, zd
    return WheelInputs(time=t, vertical=vertical, vertical_velocity=velocity)


def _reference(the_plant, fb, road, time):
    """The closed loop's exact answer: lsim_foh for a linear law; otherwise solve_ivp
    (DOP853, rtol 1e-9, at most one road sample interval per step) of the same continuous
    closed loop, the road interpolated linearly between samples like the stepper's."""
    if fb.is_linear:
        gain, road_gain = fb.linear_gains()
        a = the_plant.A - the_plant.B_force @ gain
        b = the_plant.B_road + the_plant.B_force @ road_gain
        n_x = the_plant.n_states
        return lsim_foh(
            a, b, np.eye(n_x), np.zeros((n_x, b.shape[1])), road[:, 0, :], time[1] - time[0]
        )

    def rhs(t, y):
        x = y[:, None]
        u = np.array([[np.interp(t, time, channel)] for channel in road[:, 0, :]])
        forces = fb.force(x, fb.target(x, u))
        return (the_plant.A @ x + the_plant.B_road @ u + the_plant.B_force @ forces)[:, 0]

    x0 = np.zeros(the_plant.n_states)
    sol = solve_ivp(
        rhs,
        (0.0, time[-1]),
        x0,
        t_eval=time,
        method="DOP853",
        rtol=1e-9,
        atol=1e-12,
        max_step=time[1] - time[0],
    )
    assert sol.success
    return sol.y


@pytest.mark.parametrize(
    ("law", "first_error", "min_gain"),
    [
        # smooth law: order 4, error ratio ~16 per halving; asserted >= 12 per halving
        (LQR_LAW, 1e-5, 12.0),
        # saturation kinks: measured 3e-5 at h = dt, 5e-7 at dt / 8; asserted 1e-4, >= 10
        (LQR_LAW.with_actuator(f_max=300.0), 1e-4, 10.0),
        # clipped coefficient: measured 5e-4 at h = dt, 3e-6 at dt / 8
        (ContinuousSkyhook(c_sky=2500.0, c_min=300.0, c_max=4000.0), 2e-3, 10.0),
        # on/off switching: the force jumps, error first order locally; measured 2.5e-2
        # at h = 2 ms and 3e-4 at 0.25 ms
        (OnOffSkyhook(c_min=300.0, c_max=4000.0), 5e-2, 10.0),
    ],
    ids=["lqr", "lqr_saturated", "continuous_skyhook", "on_off_skyhook"],
)
def test_stepper_converges_to_solve_ivp(wu2020, law, first_error, min_gain):
    """Max error over the states (relative to their peak) as the RK4 step h = dt / substeps
    halves, dt = 2 ms, against the exact answer of the same closed loop.

    The plant keeps its passive damper here (the stepper's accuracy does not depend on
    which damping the plant has): without it the on/off law has sliding (chattering)
    segments on which an adaptive reference solver stalls.
    """
    inputs = _bump_inputs()
    from ridecast.control.simulation import road_input

    model = build(wu2020, "quarter", corner="front_left")
    the_plant = plant(model)
    fb = feedback(the_plant, law)
    road = road_input(model, inputs)
    reference = _reference(the_plant, fb, road, inputs.time)
    errors = []
    for substeps in (1, 2, 4, 8):
        states, _, _ = integrate(fb, road, inputs.dt, np.zeros((4, 1)), substeps)
        errors.append(_max_relative(states[:, 0, :], reference))
    assert errors[0] < first_error, errors
    if law.is_linear:
        assert errors[0] / errors[1] > min_gain and errors[1] / errors[2] > min_gain, errors
    else:
        assert errors[0] / errors[3] > min_gain, errors


@pytest.mark.parametrize(
    "law",
    [
        OnOffSkyhook(c_min=300.0, c_max=4000.0),
        ContinuousSkyhook(c_sky=3000.0, c_min=300.0, c_max=4000.0),
        OnOffSkyhook(
            c_min=300.0,
            c_max=4000.0,
            actuator=Actuator(f_max=2000.0, time_constant=0.01),
        ),
        ContinuousSkyhook(actuator=Actuator(f_max=1000.0, time_constant=0.02)),
    ],
    ids=["on_off", "continuous", "on_off_limited_lagged", "continuous_lagged"],
)
def test_semi_active_damper_never_adds_energy(road_c, law):
    vehicle, inputs = road_c
    response = simulate_controlled("full8", vehicle, inputs, law)
    dt = response.dt
    for corner in ("front_left", "front_right", "rear_left", "rear_right"):
        power = response[f"{corner}_actuator_power"]
        force = response[f"{corner}_actuator_force"]
        assert np.all(power <= 0.0), corner  # at every sample of both realisations
        assert np.sum(power) * dt < -1.0  # it does dissipate (J over 2 s)
        if law.actuator.f_max is not None:
            assert np.abs(force).max() <= law.actuator.f_max


@pytest.mark.parametrize(("name", "corners"), [("full8", None), ("half", ("front", "rear"))])
def test_semi_active_at_fixed_passive_coefficient_is_the_passive_car(road_c, name, corners):
    """A controllable damper held at c_min = c_max = the passive damping replaces the passive
    damper exactly: same response as the passive car (to the stepper's error)."""
    vehicle, inputs = road_c
    reference = simulate(build(vehicle, name), inputs)
    if name == "full8":
        controller = {
            c: OnOffSkyhook(c_min=vehicle.corners[c].damping, c_max=vehicle.corners[c].damping)
            for c in vehicle.corners
        }
    else:
        controller = {
            axle: OnOffSkyhook(c_min=c, c_max=c)
            for axle in corners
            for c in [
                vehicle.corners[f"{axle}_left"].damping + vehicle.corners[f"{axle}_right"].damping
            ]
        }
    response = simulate_controlled(name, vehicle, inputs, controller)
    for channel in reference.channels:
        if channel.endswith("_road"):
            continue
        # RK4 vs exact discretisation: 1e-5 of the channel's peak (measured ~1e-7).
        assert _max_relative(response[channel], reference[channel]) < 1e-5, channel
    # The damper's force is then exactly -c v_r: its power is -c v_r^2.
    first = corners[0] if corners else "front_left"
    power = response[f"{first}_actuator_power"]
    assert np.all(power <= 0.0)


def test_actuator_lag_equals_the_augmented_linear_system(road_c):
    """tau F' + F = -c_sky v_b is linear: simulate [x; F] exactly with lsim_foh and compare."""
    vehicle, inputs = road_c
    tau, c_sky = 0.02, 2500.0
    law = Skyhook(c_sky=c_sky, actuator=Actuator(time_constant=tau))
    run = run_controlled("full7", vehicle, inputs, law)
    assert run.method == "stepper"
    the_plant = plant(build(vehicle, "full7"))
    gain = c_sky * the_plant.body_velocity
    n_x, p = the_plant.n_states, the_plant.n_actuators
    a = np.block([[the_plant.A, the_plant.B_force], [-gain / tau, -np.eye(p) / tau]])
    b = np.vstack([the_plant.B_road, np.zeros((p, the_plant.B_road.shape[1]))])
    c = np.hstack([np.zeros((p, n_x)), np.eye(p)])
    from ridecast.control.simulation import road_input
    from ridecast.simulate import static_state

    road = road_input(the_plant.model, inputs).transpose(1, 0, 2)
    # Both start at rest in static equilibrium on the road at t = 0, with no actuator force.
    start = static_state(the_plant.model, road[:, : len(the_plant.model.road_inputs), 0].T).T
    start = np.hstack([start, np.zeros((start.shape[0], n_x - start.shape[1] + p))])
    forces = lsim_foh(a, b, c, np.zeros((p, b.shape[1])), road, inputs.dt, start)
    for i, corner in enumerate(the_plant.corners):
        k = run.channels.index(f"{corner}_actuator_force")
        # RK4 vs exact: 1e-5 of the peak force.
        assert _max_relative(run.values[k], forces[:, i, :]) < 1e-5


def test_saturation_and_dead_band_hold_at_every_sample(road_c):
    vehicle, inputs = road_c
    law = Skyhook(c_sky=8000.0, actuator=Actuator(f_max=600.0, f_min=200.0))
    response = simulate_controlled("full8", vehicle, inputs, law)
    force = np.stack([response[f"{c}_actuator_force"] for c in vehicle.corners])
    assert np.abs(force).max() == pytest.approx(600.0)  # reached and never exceeded
    assert np.all((force == 0.0) | (np.abs(force) >= 200.0))
    assert np.mean(force == 0.0) > 0.01  # the dead band acted


def test_batch_equals_separate_runs(road_c):
    vehicle, inputs = road_c
    law = ContinuousSkyhook(actuator=Actuator(f_max=1500.0))
    both = simulate_controlled("full8", vehicle, inputs, law)
    for r in range(2):
        one = dataclasses.replace(
            inputs, vertical=inputs.vertical[r], vertical_velocity=inputs.vertical_velocity[r]
        )
        single = simulate_controlled("full8", vehicle, one, law)
        # Same arithmetic on a narrower batch: equal to rounding.
        np.testing.assert_allclose(single.values[0], both.values[r], rtol=1e-9, atol=1e-9)


def _quarter_transmissibility(vehicle, corner, c_sky, frequency):
    """|a_body / a_road| of a quarter car with an ideal skyhook actuator, from the two
    equations of motion written out by hand (tyre damping 0 in wu2020):

        m_s a_s = -k (z_s - z_u) - c (v_s - v_u) - c_sky v_s
        m_u a_u =  k (z_s - z_u) + c (v_s - v_u) + c_sky v_s - k_t (z_u - z_r)
    """
    from ridecast.models import corner_masses

    spec = vehicle.corners[corner]
    m_s, m_u = corner_masses(vehicle)[corner], spec.unsprung_mass
    k, c, k_t = spec.spring_stiffness, spec.damping, spec.tire_stiffness
    out = []
    for f in frequency:
        s = 2j * np.pi * f
        matrix = np.array(
            [
                [m_s * s**2 + (c + c_sky) * s + k, -(c * s + k)],
                [-(c * s + k) - c_sky * s, m_u * s**2 + c * s + k + k_t],
            ]
        )
        z_s, _ = np.linalg.solve(matrix, [0.0, k_t])
        out.append(abs(z_s))  # |a_s / a_r| = |z_s / z_r|
    return np.array(out)


def _transmissibility(loop, channel, frequency):
    ss = loop.state_space
    i = ss.outputs.index(channel)
    n = ss.A.shape[0]
    out = []
    for f in frequency:
        s = 2j * np.pi * f
        b = ss.B[:, 0] + s * ss.B[:, 1]  # road displacement and its velocity s z_r
        h = ss.C[i] @ np.linalg.solve(s * np.eye(n) - ss.A, b) + ss.D[i, 0] + s * ss.D[i, 1]
        out.append(abs(h) / abs(s) ** 2)
    return np.array(out)


def test_skyhook_lowers_the_body_mode_peak_of_the_quarter_car(wu2020):
    corner = "front_left"
    model = build(wu2020, "quarter", corner=corner)
    frequency = np.linspace(0.3, 4.0, 741)  # 5 mHz grid around the 1.3 Hz body mode
    peaks = {}
    for c_sky in (0.0, 1000.0, 2500.0):
        loop = closed_loop(model, Skyhook(c_sky=c_sky))
        ours = _transmissibility(loop, f"{corner}_body_acc", frequency)
        by_hand = _quarter_transmissibility(wu2020, corner, c_sky, frequency)
        # Assembled closed loop vs the hand-written 2-DOF equations: rounding only.
        np.testing.assert_allclose(ours, by_hand, rtol=1e-9)
        peaks[c_sky] = ours.max()
    # Measured (wu2020 front quarter car, m_s = 341 kg): passive 2.325 at 1.258 Hz (body
    # mode damping ratio 0.26); skyhook 1000: 1.465 at 1.146 Hz; 2500: 1.034 at 0.693 Hz
    # (0.915 at 1.258 Hz; damping ratio 0.68).
    assert peaks[1000.0] < 0.8 * peaks[0.0]
    assert peaks[2500.0] < 0.5 * peaks[0.0]


@pytest.mark.parametrize(
    "law",
    [
        OnOffSkyhook(c_min=300.0, c_max=4000.0),
        ContinuousSkyhook(actuator=Actuator(f_max=800.0, time_constant=0.01)),
        Groundhook(c_ground=1500.0, actuator=Actuator(f_max=1000.0)),
    ],
    ids=["on_off", "continuous_limited_lagged", "active_groundhook"],
)
def test_energy_balance_of_a_free_decay(wu2020, law):
    """Road at rest, the car released from a displaced, rolling state: the mechanical energy
    E = q'^T M q' / 2 + q^T K q / 2 obeys E(T) - E(0) = -int(q'^T C q') + int(sum F v_r)
    with C the controlled model's damping (no passive damper at semi-active corners). This
    checks the reported actuator power against the force that really drove the states, and
    that a semi-active damper never feeds energy in (E never rises, its work is negative),
    while the active groundhook does supply some (the balance would show a fake force)."""
    dt = 1e-3
    t = np.arange(0.0, 2.0 + dt / 2, dt)
    rest = np.zeros((4, t.size))
    inputs = WheelInputs(time=t, vertical=rest, vertical_velocity=rest)
    base = build(wu2020, "full8")
    n = base.n_dofs
    x0 = np.zeros(2 * n)
    x0[base.dofs.index("heave")] = 0.05
    x0[base.dofs.index("pitch")] = 0.02
    x0[n + base.dofs.index("roll")] = 0.3
    run = run_controlled("full8", wu2020, inputs, law, initial_state=x0)
    model = run.model
    q, q_dot = run.states[:n, 0], run.states[n:, 0]
    energy = 0.5 * np.einsum("it,ij,jt->t", q_dot, model.mass_matrix, q_dot)
    energy += 0.5 * np.einsum("it,ij,jt->t", q, model.stiffness_matrix, q)
    dissipated = np.einsum("it,ij,jt->t", q_dot, model.damping_matrix, q_dot)
    power = sum(run.values[run.channels.index(f"{c}_actuator_power"), 0] for c in model.corners)
    actuator_work = np.sum(0.5 * (power[1:] + power[:-1])) * dt
    passive_work = -np.sum(0.5 * (dissipated[1:] + dissipated[:-1])) * dt
    # Trapezoidal rule on 1 ms samples of switching forces: measured 3e-4..8e-4 of E(0).
    assert energy[-1] - energy[0] == pytest.approx(
        passive_work + actuator_work, abs=2e-3 * energy[0]
    )
    if law.kind == "semi_active":
        # E never rises (RK4 only adds numerical damping; measured max step -1e-13 E(0)).
        assert np.max(np.diff(energy)) <= 1e-9 * energy[0]
        assert actuator_work < -0.5 * energy[0]  # the damper does most of the work
    else:
        assert actuator_work > 1.0  # [J] groundhook pushes energy in (measured ~10 J)


def test_stepper_reports_progress_to_the_end(road_c):
    vehicle, inputs = road_c
    fractions = []
    law = OnOffSkyhook(c_min=300.0, c_max=4000.0)
    simulate(build(vehicle, "quarter"), inputs, controller=law, progress=fractions.append)
    assert len(fractions) >= 50  # every 1 % of the 2001 samples
    assert np.all(np.diff(fractions) > 0) and fractions[-1] == 1.0


def test_half_car_laws_are_per_axle(wu2020):
    # The half car's axle lumps two wheels: a law on it acts per axle. On a left-right
    # symmetric car, full7's heave and pitch are the half car's on the mean of the two
    # tracks, so skyhook at 2500 N s/m per wheel on full7 is 5000 per axle on the half
    # car, to rounding (linear law: the exact route on both).
    profiles = iso8608_profiles("C", 240.0, 0.02, realizations=1, track_width=1.6, seed=4)
    inputs = wheel_inputs(profiles, wu2020, speed=20.0, duration=5.0, dt=0.002)
    full = simulate_controlled("full7", wu2020, inputs, Skyhook(c_sky=2500.0))
    half = simulate_controlled("half", wu2020, inputs, Skyhook(c_sky=5000.0))
    same = simulate_controlled("half", wu2020, inputs, Skyhook(c_sky=2500.0))
    for channel in ("heave_acc", "pitch_acc"):
        scale = np.max(np.abs(full[channel]))
        assert np.max(np.abs(half[channel] - full[channel])) < 1e-9 * scale
        assert np.max(np.abs(same[channel] - full[channel])) > 1e-2 * scale


def test_an_unstable_closed_loop_is_refused_or_said(road_c):
    # A groundhook force reacts on the body: on the quarter car the loop loses stability
    # near c_ground = 14 kN s/m. Independent reference: the quarter car's matrices by hand
    # (states z_s, z_u, v_s, v_u; F = c_g v_u, +F on the body, -F on the wheel). Before, a
    # 20 kN s/m groundhook ran and reported 3.7 m of travel RMS with exit status 0.
    import warnings

    from ridecast.errors import InputError, RidecastWarning

    vehicle, inputs = road_c
    quarter = build(vehicle, "quarter")
    spec = vehicle.corners["front_left"]
    m_s, m_u = quarter.sprung_mass, spec.unsprung_mass
    k, c, k_t = spec.spring_stiffness, spec.damping, spec.tire_stiffness

    def growth(c_g):
        a = np.array(
            [
                [0, 0, 1, 0],
                [0, 0, 0, 1],
                [-k / m_s, k / m_s, -c / m_s, (c + c_g) / m_s],
                [k / m_u, -(k + k_t) / m_u, c / m_u, -(c + c_g) / m_u],
            ]
        )
        return np.linalg.eigvals(a).real.max()

    assert growth(10e3) < 0 < growth(20e3)  # the premise, by hand
    single = inputs.realization(0) if hasattr(inputs, "realization") else inputs
    simulate_controlled(quarter, None, single, Groundhook(c_ground=10e3))  # stable: runs
    with pytest.raises(InputError, match="the closed loop is unstable"):
        simulate_controlled(quarter, None, single, Groundhook(c_ground=20e3))
    limited = Groundhook(c_ground=20e3, actuator=Actuator(f_max=2000.0))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        simulate_controlled(quarter, None, single, limited)
    assert any(issubclass(w.category, RidecastWarning) for w in caught)

    # A lag can destabilise a stiff skyhook (stable without it): the loop with the lag
    # states tau F' = -c_sky v_s - F, by hand; a lag alone bounds nothing, so an error.
    def lagged_growth(c_sky, tau):
        a = np.zeros((5, 5))
        a[0, 2] = a[1, 3] = 1.0
        a[2] = [-k / m_s, k / m_s, -c / m_s, c / m_s, 1 / m_s]
        a[3] = [k / m_u, -(k + k_t) / m_u, c / m_u, -c / m_u, -1 / m_u]
        a[4] = [0.0, 0.0, -c_sky / tau, 0.0, -1 / tau]
        return np.linalg.eigvals(a).real.max()

    assert lagged_growth(1e5, 0.05) > 0  # the premise; without the lag skyhook is stable
    stiff = Skyhook(c_sky=1e5, actuator=Actuator(time_constant=0.05))
    with pytest.raises(InputError, match="with the actuator lag"):
        simulate_controlled(quarter, None, single, stiff)
    # Passive and semi-active corners are dissipative: nothing to check, nothing said.
    with warnings.catch_warnings():
        warnings.simplefilter("error", RidecastWarning)
        simulate_controlled(quarter, None, single, OnOffSkyhook(c_min=300.0, c_max=4000.0))


def test_a_built_model_is_not_mixed_with_another_vehicle(road_c):
    # A quarter car of wu2020 with mpe2023 was rebuilt keeping wu2020's sprung mass.
    from ridecast.errors import InputError
    from ridecast.vehicle import load_vehicle

    vehicle, inputs = road_c
    quarter = build(vehicle, "quarter")
    with pytest.raises(InputError, match="was built for vehicle 'wu2020'"):
        simulate_controlled(quarter, load_vehicle("mpe2023"), inputs, Skyhook())
    simulate_controlled(quarter, vehicle, inputs, Skyhook())  # its own vehicle: fine


def test_a_diverging_stepper_says_so(road_c):
    # c_sky = 2e6 N s/m at one RK4 step per sample diverges: the states used to become NaN
    # and the error came later from the metrics, naming the signal, not the cause.
    from ridecast.simulate import NonFiniteResponse

    vehicle, inputs = road_c
    with pytest.raises(NonFiniteResponse, match="not finite by sample"):
        simulate_controlled(
            build(vehicle, "quarter"),
            None,
            inputs,
            Skyhook(c_sky=2e6),
            method="stepper",
            substeps=1,
        )


def test_a_car_unstable_without_control_is_not_blamed_on_the_law(road_c):
    # cg_height 5 m: the 14-DOF body rolls over whatever the law (modal.static_instability
    # says so where the model is built); a plain skyhook was refused as "unstable, lower the
    # gains".
    import dataclasses

    from ridecast.road import road_wheel_inputs

    vehicle, _ = road_c
    tall = vehicle.replace(body=dataclasses.replace(vehicle.body, cg_height=5.0))
    inputs = road_wheel_inputs(tall, 20.0, 0.2, dt=0.001, road="iso8608:C", lateral_class="A")
    run = simulate_controlled("full14", tall, inputs, Skyhook())
    assert run.values.shape[-1] == inputs.time.size


def test_a_stable_mix_of_active_and_semi_active_corners_runs(road_c):
    # The semi-active corners have no passive damper (the law replaces it) and the preset
    # no tyre damping: taken off in the stability check, their undamped wheel hop was
    # nudged by the groundhook to a growth of 2e-7 1/s and the mix refused. At c_min, their
    # least damping, the loop is stable (largest real part <= -0.34 1/s, reviewer).
    vehicle, inputs = road_c
    mix = {
        "rear_left": Groundhook(),
        "front_left": OnOffSkyhook(),
        "front_right": OnOffSkyhook(),
        "rear_right": OnOffSkyhook(),
    }
    run = simulate_controlled("full7", vehicle, inputs, mix)
    assert np.isfinite(run.values).all()


def _sine_inputs(dt=0.002, duration=0.5, speed=0.0):
    """A 1 cm, 2 Hz sine under all four wheels (0.5 s, 251 samples at 2 ms)."""
    t = np.arange(0.0, duration + dt / 2, dt)
    z = 0.01 * np.sin(2 * np.pi * 2.0 * t)
    zd = 0.01 * 2 * np.pi * 2.0 * np.cos(2 * np.pi * 2.0 * t)
    return WheelInputs(
        time=t, vertical=np.tile(z, (4, 1)), vertical_velocity=np.tile(zd, (4, 1)), speed=speed
    )


@pytest.mark.parametrize(
    "law",
    [OnOffSkyhook(), Skyhook(c_sky=2500.0, actuator=Actuator(f_max=2000.0)), Skyhook()],
    ids=["on_off_stepper", "saturated_stepper", "linear_route"],
)
@pytest.mark.parametrize("grid", ["reversed", "all_zero"])
def test_a_time_grid_that_is_not_constant_and_positive_is_refused(wu2020, law, grid):
    # The stepper took a negative step: reversed time gave -17252.8 m of travel (on/off) and
    # -268.6 m (skyhook, f_max 2000) with no error; an all-zero time vector was blamed on
    # "the law's gains" with a numpy RuntimeWarning. The rule of ridecast.simulate.simulate.
    inputs = _sine_inputs()
    time = inputs.time[::-1].copy() if grid == "reversed" else np.zeros_like(inputs.time)
    bad = dataclasses.replace(inputs, time=time)
    with pytest.raises(InputError, match=r"wheel_inputs\.time: first step .* the time step must"):
        simulate_controlled("quarter", wu2020, bad, law)


def test_a_coarse_time_step_is_warned_as_on_the_passive_route(wu2020):
    # At 20 m/s the largest step is 8.8 ms (half the shortest road wavelength): 10 ms skips
    # the road between samples. ridecast.simulate warns; the controlled route said nothing.
    from ridecast.errors import RidecastWarning
    from ridecast.road.wheels import largest_time_step

    assert largest_time_step(20.0) < 0.01  # the premise
    inputs = _sine_inputs(dt=0.01, speed=20.0)
    for route, law in (("stepper", OnOffSkyhook()), ("linear", Skyhook())):
        with pytest.warns(RidecastWarning, match=r"skip \(alias\) the road") as record:
            run = simulate_controlled("quarter", wu2020, inputs, law)
        assert run.attrs["method"] == route
        assert record[0].filename == __file__  # at the user's line
    model = build(wu2020, "quarter")
    calls = (
        lambda: simulate(model, inputs),  # the same words on the passive route
        lambda: simulate(model, inputs, controller=Skyhook()),  # had pointed into simulate.py
        lambda: run_controlled(model, None, inputs, Skyhook()),  # had pointed a frame too far
    )
    for call in calls:
        with pytest.warns(RidecastWarning, match=r"skip \(alias\) the road") as record:
            call()
        assert record[0].filename == __file__


@pytest.mark.parametrize("law", [OnOffSkyhook(), Skyhook()], ids=["stepper", "linear"])
@pytest.mark.parametrize("name", ["vertical_velocity", "vertical"])
def test_a_non_finite_road_input_is_named(wu2020, law, name):
    # One NaN road velocity sample reached only the outputs' direct term: the stepper
    # returned a run with that sample NaN in every channel, no error (the linear route said
    # "u: every input sample must be finite", naming no wheel input).
    inputs = _sine_inputs()
    values = getattr(inputs, name).copy()
    values[1, 50] = np.nan
    bad = dataclasses.replace(inputs, **{name: values})
    with pytest.raises(
        InputError, match=f"wheel_inputs.{name}: value nan at realisation 0, corner front_right"
    ):
        simulate_controlled("quarter", wu2020, bad, law)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"substeps": float("nan")}, "substeps = nan: must be a positive integer"),
        ({"substeps": float("inf")}, "substeps = inf: must be a positive integer"),
        ({"initial_state": "abc"}, "initial_state = 'abc': must be numbers, not text"),
        ({"initial_state": [0.0, np.nan, 0.0, 0.0]}, "initial_state: value nan at index 1 is"),
        ({"wheel_inputs": None}, "wheel_inputs: NoneType is not ridecast.road.WheelInputs"),
        ({"longer_time": True}, r"wheel_inputs.vertical: shape \(4, 251\) must be \(4, 300\)"),
    ],
    ids=["substeps_nan", "substeps_inf", "x0_text", "x0_nan", "no_inputs", "longer_time"],
)
@pytest.mark.parametrize("law", [OnOffSkyhook(), Skyhook()], ids=["stepper", "linear"])
def test_bad_arguments_are_input_errors_naming_them(wu2020, law, options, message):
    # Each was a raw ValueError, OverflowError or AttributeError; NaN in x0 was blamed on
    # "the law's gains"; a time vector longer than the road arrays failed in Response.
    options = dict(options)
    inputs = options.pop("wheel_inputs", _sine_inputs())
    if options.pop("longer_time", False):
        inputs = dataclasses.replace(inputs, time=np.arange(300) * 0.002)
    with pytest.raises(InputError, match=message):
        simulate_controlled("quarter", wu2020, inputs, law, **options)


def test_a_whole_float_substeps_is_taken(wu2020):
    # substeps = 2.0 passed the check and then failed in range() with a TypeError.
    inputs = _sine_inputs()
    run = run_controlled("quarter", wu2020, inputs, OnOffSkyhook(), substeps=2.0)
    assert run.substeps == 2 and isinstance(run.substeps, int)


def test_an_ideal_on_off_damper_slides_and_a_valve_lag_removes_the_step_dependence(wu2020):
    # ideal_on_off's claim, on a quarter car (class C, 20 m/s, 5 s, dt = 5 ms): without a
    # valve lag the on/off law slides on v_b = 0, its switching instants move with the RK4
    # step and heave_acc's waveform with them (measured 16 % from 20 to 40 steps per sample),
    # while its RMS moves by 1 %; a 5 ms lag removes that (0.6 %). Bounds: half and
    # about three times the measured values, either side of the 2 % between them.
    from ridecast.control import ideal_on_off, parse_controller

    model = build(wu2020, "quarter")
    profile = iso8608_profiles(
        "C", 20 * 5 + wu2020.wheelbase + 0.1, 0.1, track_width=wu2020.track_width, seed=1
    ).realization(0)
    inputs = wheel_inputs(profile, wu2020, 20.0, 5.0, 0.005)

    def step_dependence(law, channel="heave_acc"):
        coarse = run_controlled(model, None, inputs, law)
        fine = run_controlled(model, None, inputs, law, substeps=2 * coarse.substeps)
        index = coarse.channels.index(channel)
        a, b = coarse.values[index, 0], fine.values[index, 0]
        rms = np.sqrt(np.mean(b**2))
        return np.sqrt(np.mean((a - b) ** 2)) / rms, abs(np.sqrt(np.mean(a**2)) / rms - 1)

    ideal = parse_controller("semi_skyhook")
    lagged = parse_controller("semi_skyhook:time_constant=0.005")
    waveform, rms = step_dependence(ideal)
    assert waveform > 0.08 and rms < 0.03
    # The states converge (the law is well-posed; what moves is the sampled acceleration,
    # read on either side of the switch): travel measured 0.3 %, bound 2 % as the lag's.
    assert step_dependence(ideal, "front_left_travel")[0] < 0.02
    assert step_dependence(lagged)[0] < 0.02
    # The predicate: the ideal on/off damper once, not the lagged one, nor one whose two
    # settings are equal (a passive damper), nor an active law.
    same = OnOffSkyhook(c_min=1000.0, c_max=1000.0)
    controller = {
        "front_left": ideal,
        "front_right": ideal,
        "rear_left": lagged,
        "rear_right": same,
    }
    assert ideal_on_off(controller) == [ideal]
    assert ideal_on_off(lagged) == [] and ideal_on_off(Skyhook()) == [] and ideal_on_off(None) == []
