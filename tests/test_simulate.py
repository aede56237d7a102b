"""Time response (ridecast.simulate): exact FOH discretisation checked against independent routes."""

from __future__ import annotations

import dataclasses
import itertools
import json
import sys

import numpy as np
import pytest
import scipy.linalg
from scipy import integrate, signal

from conftest import replace_corners
from ridecast import models
from ridecast import simulate as simulate_module
from ridecast.errors import InputError
from ridecast.frequency import road_frequency_response
from ridecast.road import WheelInputs
from ridecast.simulate import (
    BLOCK_CHOICES,
    Response,
    block_steps,
    discretize,
    lifted_matrix,
    lsim_foh,
    simulate,
    static_state,
)
from ridecast.vehicle import CORNERS


def _smooth_inputs(rng, n_inputs, n_time, dt, n_realizations=None):
    """Band-limited random inputs (sum of a few sines) [m] and their derivatives [m/s]."""
    t = np.arange(n_time) * dt
    shape = (n_inputs,) if n_realizations is None else (n_realizations, n_inputs)
    u = np.zeros((*shape, n_time))
    du = np.zeros_like(u)
    for _ in range(4):
        amplitude = rng.uniform(1e-3, 1e-2, shape)[..., None]
        frequency = rng.uniform(0.5, 15.0, shape)[..., None]
        phase = rng.uniform(0, 2 * np.pi, shape)[..., None]
        u += amplitude * np.sin(2 * np.pi * frequency * t + phase)
        du += amplitude * 2 * np.pi * frequency * np.cos(2 * np.pi * frequency * t + phase)
    return t, u, du


def test_discretization_matches_closed_forms_and_scipy_foh(wu2020):
    # Closed forms for an invertible A (independent of the augmented-matrix exponential):
    #   Gamma_1 = A^-1 (Phi - I) B,  Gamma_2 = (1/h) int_0^h e^{As} (h - s) ds B
    #           = A^-2 (Phi - I - A h) B / h.
    ss = models.build(wu2020, "full8").state_space()
    h = 2e-3
    disc = discretize(ss.A, ss.B, h)
    phi = scipy.linalg.expm(ss.A * h)
    eye = np.eye(len(phi))
    gamma_1 = np.linalg.solve(ss.A, (phi - eye) @ ss.B)
    gamma_2 = np.linalg.solve(ss.A, np.linalg.solve(ss.A, (phi - eye - ss.A * h) @ ss.B)) / h
    assert np.allclose(disc.transition, phi, rtol=0, atol=1e-12)  # both expm, rounding only
    # Phi - I - A h cancels to O(h^2): rounding grows to ~1e-14 of the largest entry (measured
    # 1.5e-14 for Gamma_2, 5e-16 for Gamma_1); 1e-10 leaves room and still catches any term.
    scale_1, scale_2 = np.abs(gamma_1).max(), np.abs(gamma_2).max()
    assert np.allclose(disc.input_now + disc.input_next, gamma_1, rtol=0, atol=1e-10 * scale_1)
    assert np.allclose(disc.input_next, gamma_2, rtol=0, atol=1e-10 * scale_2)
    # scipy.signal.cont2discrete(method="foh") returns the recursion on xi = x - Gamma_2 u
    # (module docstring): B_d = Phi Gamma_2 + Gamma_1 - Gamma_2, D_d = D + C Gamma_2.
    a_d, b_d, _, d_d, _ = signal.cont2discrete((ss.A, ss.B, ss.C, ss.D), h, method="foh")
    b_ours = disc.transition @ disc.input_next + disc.input_now
    assert np.allclose(disc.transition, a_d, rtol=0, atol=1e-12)
    assert np.allclose(b_ours, b_d, rtol=0, atol=1e-12 * np.abs(b_d).max())
    d_ours = ss.D + ss.C @ disc.input_next
    assert np.allclose(d_ours, d_d, rtol=0, atol=1e-12 * np.abs(d_d).max())


def test_matches_solve_ivp_on_foh_interpolated_input(wu2020):
    # Independent route: adaptive Runge-Kutta (DOP853, rtol 1e-10) on x' = A x + B u(t)
    # with u(t) the FOH (linear) interpolant of the samples; zero and random initial state.
    model = models.build(wu2020, "full8")
    ss = model.state_space()
    rng = np.random.default_rng(4)
    dt, n_time = 2e-3, 251
    t, u, du = _smooth_inputs(rng, 4, n_time, dt)
    inputs = np.vstack([u, du])
    x0 = rng.normal(0, 1e-3, ss.A.shape[0])

    def rhs(time, x):
        k = min(int(time / dt), n_time - 2)
        frac = time / dt - k
        return ss.A @ x + ss.B @ ((1 - frac) * inputs[:, k] + frac * inputs[:, k + 1])

    y, x = lsim_foh(ss.A, ss.B, ss.C, ss.D, inputs, dt, x0, return_states=True)
    reference = integrate.solve_ivp(
        rhs, (0, t[-1]), x0, method="DOP853", t_eval=t, rtol=1e-10, atol=1e-14
    ).y
    y_reference = ss.C @ reference + ss.D @ inputs
    error = np.sqrt(np.mean((y - y_reference) ** 2, axis=1))
    scale = np.sqrt(np.mean(y_reference**2, axis=1))
    # The bar is 1e-4 relative RMS; both routes are far better (rtol 1e-10 and the
    # kinks of the interpolant at every sample limit the Runge-Kutta reference).
    assert np.all(error <= 1e-6 * scale)
    assert np.allclose(x, reference, rtol=0, atol=1e-7 * np.abs(reference).max())


def test_matches_scipy_lsim_including_initial_state(wu2020):
    # scipy.signal.lsim (default interp=True: the same FOH) on the same system.
    ss = models.build(wu2020, "full14").state_space()
    rng = np.random.default_rng(5)
    t, u, du = _smooth_inputs(rng, 8, 300, 1e-3)
    inputs = np.vstack([u, du])
    x0 = rng.normal(0, 1e-3, ss.A.shape[0])
    y = lsim_foh(ss.A, ss.B, ss.C, ss.D, inputs, 1e-3, x0)
    _, y_lsim, _ = signal.lsim((ss.A, ss.B, ss.C, ss.D), inputs.T, t, X0=x0)
    # Same formula, different arithmetic order: agreement to rounding (1e-10 of the peak).
    assert np.allclose(y, y_lsim.T, rtol=0, atol=1e-10 * np.abs(y_lsim).max())


@pytest.mark.parametrize(("hold", "expected_order"), [("foh", 2.0), ("zoh", 1.0)])
def test_error_falls_at_the_expected_order(wu2020, hold, expected_order):
    # Exact reference for a sinusoidal input u = sin(w t) from rest (closed form):
    # x(t) = Im[X e^{j w t}] + e^{A t} (x0 - Im X),  X = (j w I - A)^{-1} B.
    ss = models.build(wu2020, "quarter").state_space()
    b = ss.B[:, :1]  # the displacement input only
    w = 2 * np.pi * 4.0
    phasor = np.linalg.solve(1j * w * np.eye(4) - ss.A, b[:, 0])
    check = np.arange(101) * 4e-3  # compare at t = 0, 4 ms, ..., 0.4 s
    transition = scipy.linalg.expm(ss.A[None] * check[:, None, None])
    exact = (
        np.imag(phasor[None] * np.exp(1j * w * check)[:, None]) + transition @ (-phasor.imag)
    ).T
    errors = []
    for dt in (4e-3, 2e-3, 1e-3, 5e-4):
        t = np.arange(round(0.4 / dt) + 1) * dt
        u = np.sin(w * t)[None, :]
        _, x = lsim_foh(
            ss.A, b, ss.C, np.zeros((ss.C.shape[0], 1)), u, dt, hold=hold, return_states=True
        )
        errors.append(np.abs(x[:, :: round(4e-3 / dt)] - exact).max())
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    # Observed order within 0.1 of the theoretical one (FOH: O(dt^2) interpolation error of a
    # smooth input; ZOH: O(dt)); measured 2.00 and 1.00.
    assert np.all(np.abs(orders - expected_order) < 0.1), orders


def test_piecewise_linear_input_is_exact():
    # u = t is exactly linear between samples: x' = -x + u from rest is t - 1 + e^{-t} to
    # rounding at any dt.
    t = np.arange(41) * 0.25
    y = lsim_foh([[-1.0]], [[1.0]], [[1.0]], [[0.0]], t[None, :], 0.25)
    assert np.allclose(y[0], t - 1 + np.exp(-t), rtol=0, atol=1e-13)


def test_tyre_damping_on_a_piecewise_linear_road_is_exact(wu2020):
    # With v dt equal to the profile spacing (and the wheelbase a multiple of it) every wheel
    # input is linear between the samples and its velocity constant over each step. The
    # exact response then follows by the matrix exponential of [x; z; s] with z' = s,
    # s' = 0 over each step (s the step's slope): a route independent of discretize's
    # Gamma_1 / Gamma_2 formulas. The road velocity held linearly between its samples (as
    # it was) led by half a step: heave_acc 0.67 % off here at c_t = 300 N s/m (0.45-0.67 %
    # over other roads), falling only as dt.
    from ridecast.road import iso8608_profiles, wheel_inputs

    vehicle = replace_corners(wu2020, tire_damping=300.0)
    model = models.build(vehicle, "full8")
    speed, dt, duration = 20.0, 1e-3, 1.0
    assert vehicle.wheelbase / (speed * dt) == pytest.approx(round(vehicle.wheelbase / 0.02))
    profile = iso8608_profiles("C", 30.0, speed * dt, seed=3, realizations=1)
    inputs = wheel_inputs(profile, vehicle, speed, duration, dt)
    response = simulate(model, inputs)
    vertical, velocity = inputs.vertical[0], inputs.vertical_velocity[0]
    slope = np.diff(vertical, axis=-1) / dt
    # wheel_inputs' velocity is the right-hand slope, so the reference's pair is the same
    # road (rounding of the interpolation only).
    np.testing.assert_allclose(velocity[:, :-1], slope, rtol=0, atol=1e-9 * np.abs(slope).max())
    ss = model.state_space()
    n, m = ss.A.shape[0], 4
    weights = np.asarray(model.wheel_input_weights)
    augmented = np.zeros((n + 2 * m, n + 2 * m))
    augmented[:n, :n] = ss.A
    augmented[:n, n : n + m] = ss.B[:, :m] @ weights
    augmented[:n, n + m :] = ss.B[:, m:] @ weights
    augmented[n : n + m, n + m :] = np.eye(m)
    step = scipy.linalg.expm(augmented * dt)
    x = static_state(model, weights @ vertical[:, 0])
    states = [x]
    for k in range(vertical.shape[1] - 1):
        x = (step @ np.concatenate([x, vertical[:, k], slope[:, k]]))[:n]
        states.append(x)
    states = np.array(states).T
    reference = ss.C @ states + ss.D @ np.vstack([weights @ vertical, weights @ velocity])
    for channel in ("heave_acc", "seat_acc", "front_left_tire_force", "rear_right_travel"):
        expected = reference[ss.outputs.index(channel)]
        # Both routes exact: rounding of 1000 steps of an 8-DOF recursion (observed ~1e-13).
        np.testing.assert_allclose(
            response[channel][0], expected, rtol=0, atol=1e-10 * np.abs(expected).max()
        )


def _undamped(vehicle):
    vehicle = replace_corners(
        vehicle, damping=0.0, tire_damping=0.0, suspension_lateral_damping=0.0
    )
    return vehicle.replace(seat=dataclasses.replace(vehicle.seat, damping=0.0))


@pytest.mark.parametrize("name", ["full8", "full14"])
def test_undamped_free_vibration_conserves_energy(wu2020, name):
    model = models.build(_undamped(wu2020), name)
    assert np.abs(model.damping_matrix).max() == 0.0
    n = model.n_dofs
    rng = np.random.default_rng(6)
    x0 = np.concatenate([rng.normal(0, 0.01, n), rng.normal(0, 0.1, n)])
    n_time = 5001
    zero = np.zeros((4, n_time))
    inputs = WheelInputs(time=np.arange(n_time) * 2e-3, vertical=zero, vertical_velocity=zero)
    response = simulate(model, inputs, initial_state=x0, include_states=True)
    q = np.stack([response[d][0] for d in model.dofs])
    v = np.stack([response[f"{d}_velocity"][0] for d in model.dofs])
    energy = 0.5 * np.einsum("it,ij,jt->t", v, model.mass_matrix, v) + 0.5 * np.einsum(
        "it,ij,jt->t", q, model.stiffness_matrix, q
    )
    # Phi = e^{A h} is exact, so energy drifts by rounding only over 5000 steps (10 s).
    assert np.abs(energy / energy[0] - 1).max() < 1e-10


def test_sine_road_gives_the_frf_amplitude_at_steady_state(wu2020):
    model = models.build(wu2020, "full8")
    f, dt = 1.7, 1e-3
    w = 2 * np.pi * f
    t = np.arange(15001) * dt
    amplitude = 0.01
    vertical = np.zeros((4, t.size))
    velocity = np.zeros_like(vertical)
    vertical[0] = amplitude * np.sin(w * t)  # front_left only
    velocity[0] = amplitude * w * np.cos(w * t)
    response = simulate(model, WheelInputs(time=t, vertical=vertical, vertical_velocity=velocity))
    h = road_frequency_response(model, [f])[0][:, model.road_inputs.index("front_left_road")]
    steady = t >= 12.0  # slowest mode decays by e^{-zeta w_n 12 s} < 1e-6
    basis = np.column_stack([np.sin(w * t[steady]), np.cos(w * t[steady])])
    for channel in (
        "heave_acc",
        "pitch_acc",
        "seat_acc",
        "front_left_tire_force",
        "rear_right_travel",
    ):
        i = model.channels.index(channel)
        (s, c), *_ = np.linalg.lstsq(basis, response[channel][0, steady], rcond=None)
        measured = (s + 1j * c) / amplitude  # y = Im(H a e^{jwt}) = a(Re H sin + Im H cos)
        # FOH interpolation of a 1.7 Hz sine at 1 kHz changes it by ~(w dt)^2 / 12 = 1e-5.
        assert abs(measured - h[i]) <= 1e-4 * abs(h[i]), channel


def test_batched_equals_looped_and_threads_agree(wu2020):
    ss = models.build(wu2020, "full14").state_space()
    rng = np.random.default_rng(7)
    _, u, du = _smooth_inputs(rng, 8, 120, 1e-3, n_realizations=130)
    inputs = np.concatenate([u, du], axis=1)
    x0 = rng.normal(0, 1e-3, (130, ss.A.shape[0]))
    batch_1 = lsim_foh(ss.A, ss.B, ss.C, ss.D, inputs, 1e-3, x0, threads=1)
    batch_2 = lsim_foh(ss.A, ss.B, ss.C, ss.D, inputs, 1e-3, x0, threads=2)
    scale = np.abs(batch_1).max()
    for r in (0, 64, 65, 129):  # both halves of the two-thread split
        looped = lsim_foh(ss.A, ss.B, ss.C, ss.D, inputs[r], 1e-3, x0[r])
        assert np.allclose(batch_1[r], looped, rtol=0, atol=1e-12 * scale)
    assert np.allclose(batch_1, batch_2, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("steps", BLOCK_CHOICES)
def test_lifted_block_equals_that_many_plain_steps(steps):
    # L @ [xi; u[0..B-1]] against B steps of xi <- Phi xi + G u, y = C xi + D' u written out.
    rng = np.random.default_rng(steps)
    n, p, q = 5, 3, 4
    phi = 0.3 * rng.standard_normal((n, n))
    drive, output_state, output_input = (rng.standard_normal(s) for s in ((n, p), (q, n), (q, p)))
    xi0, u = rng.standard_normal(n), rng.standard_normal((steps, p))
    xi, expected = xi0, []
    for k in range(steps):
        expected.append(output_state @ xi + output_input @ u[k])
        xi = phi @ xi + drive @ u[k]
    lifted = lifted_matrix(phi, drive, output_state, output_input, steps)
    got = lifted @ np.concatenate([xi0, u.ravel()])
    # Channel-major output rows: row c B + i is channel c at step i. Values are O(1).
    assert np.allclose(got[: steps * q].reshape(q, steps).T, expected, rtol=0, atol=1e-12)
    assert np.allclose(got[steps * q :], xi, rtol=0, atol=1e-12)


@pytest.mark.parametrize("steps", BLOCK_CHOICES)
def test_every_block_length_gives_the_same_response(monkeypatch, wu2020, steps):
    # 300 realisations (two transpose pieces in one thread; the reference on two threads) and
    # 2 x 128 + 51 steps: partial chunks and blocks; 5 steps: fewer than one block. All equal to
    # rounding to the one-step recursion, checked against scipy.signal.lsim elsewhere.
    ss = models.build(wu2020, "full14").state_space()
    rng = np.random.default_rng(11)
    for n_time in (307, 5):
        _, u, du = _smooth_inputs(rng, 8, n_time, 1e-3, n_realizations=300)
        inputs = np.concatenate([u, du], axis=1)
        x0 = rng.normal(0, 1e-3, (300, ss.A.shape[0]))
        monkeypatch.setattr(simulate_module, "block_steps", lambda *sizes: 1)
        reference = lsim_foh(ss.A, ss.B, ss.C, ss.D, inputs, 1e-3, x0, threads=2)
        monkeypatch.setattr(simulate_module, "block_steps", lambda *sizes: steps)
        blocked = lsim_foh(ss.A, ss.B, ss.C, ss.D, inputs, 1e-3, x0, threads=1)
        scale = np.abs(reference).max(axis=(0, 2), keepdims=True)
        assert np.allclose(blocked, reference, rtol=0, atol=1e-12 * scale)
        for r in (0, 149, 150, 255, 256, 299):  # both sides of the thread split and of a piece
            alone = lsim_foh(ss.A, ss.B, ss.C, ss.D, inputs[r], 1e-3, x0[r])
            assert np.allclose(blocked[r], alone, rtol=0, atol=1e-12 * scale[0])


def test_block_length_falls_as_channels_are_added():
    # Few channels favour long blocks, many short ones (block_steps' operation count).
    lengths = [block_steps(28, 8, q) for q in range(0, 61)]
    assert lengths[0] == max(BLOCK_CHOICES)
    assert all(a >= b for a, b in itertools.pairwise(lengths))
    assert lengths[-1] < lengths[0]


def test_free_mode_drifts_as_exactly_as_one_step_per_product():
    # Two masses joined by a spring and damper, free as a pair, drifting at 1 m/s for 100 s
    # at 1 kHz: position = t. One step per product (chosen for a free mode) keeps the error at
    # the rounding of 1e5 steps, 2.5e-10 m; products of Phi^B (B = 4) drift ~1e-7 m.
    k, c, dt = 1e4, 10.0, 1e-3
    A = np.zeros((4, 4))
    A[0, 2] = A[1, 3] = 1.0
    A[2] = [-k, k, -c, c]
    A[3] = [k, -k, c, -c]
    B = np.array([[0.0], [0.0], [1.0], [0.0]])
    n_time = 100_001
    y = lsim_foh(A, B, np.eye(4), np.zeros((4, 1)), np.zeros((1, n_time)), dt, [0, 0, 1, 1])
    t = np.arange(n_time) * dt
    assert np.abs(y[:2] - t).max() < 5e-9
    assert np.abs(y[2:] - 1.0).max() < 1e-9


def test_simulate_maps_wheel_inputs_with_the_model_weights(wu2020):
    # The half car's axle input is the mean of left and right: driving the left wheels only
    # with 2 z equals driving the axle input with z.
    model = models.build(wu2020, "half")
    ss = model.state_space()
    rng = np.random.default_rng(8)
    t, u, du = _smooth_inputs(rng, 2, 200, 1e-3)
    vertical = np.zeros((4, t.size))
    velocity = np.zeros_like(vertical)
    for axle, corner in ((0, "front_left"), (1, "rear_left")):
        vertical[CORNERS.index(corner)] = 2 * u[axle]
        velocity[CORNERS.index(corner)] = 2 * du[axle]
    response = simulate(model, WheelInputs(time=t, vertical=vertical, vertical_velocity=velocity))
    start = static_state(model, u[:, 0])  # simulate starts at rest on the road at t = 0
    direct = lsim_foh(ss.A, ss.B, ss.C, ss.D, np.vstack([u, du]), 1e-3, start)
    assert response.values.shape == (1, len(model.channels), t.size)
    assert np.allclose(response.values[0], direct, rtol=0, atol=1e-12 * np.abs(direct).max())


def test_full14_lateral_inputs_are_used_when_given(wu2020):
    model = models.build(wu2020, "full14")
    rng = np.random.default_rng(9)
    t, u, du = _smooth_inputs(rng, 4, 150, 1e-3)
    zero = np.zeros_like(u)
    vertical_only = simulate(model, WheelInputs(time=t, vertical=u, vertical_velocity=du))
    with_zero = simulate(model, WheelInputs(t, u, du, lateral=zero, lateral_velocity=zero))
    lateral = simulate(model, WheelInputs(t, zero, zero, lateral=u, lateral_velocity=du))
    # Zero lateral inputs change only the arithmetic (a different matrix width): rounding.
    scale = np.abs(vertical_only.values).max()
    assert np.allclose(vertical_only.values, with_zero.values, rtol=0, atol=1e-12 * scale)
    ss = model.state_space()
    start = static_state(model, np.concatenate([zero[:, 0], u[:, 0]]))
    direct = lsim_foh(ss.A, ss.B, ss.C, ss.D, np.vstack([zero, u, zero, du]), 1e-3, start)
    assert np.allclose(lateral.values[0], direct, rtol=0, atol=1e-12 * np.abs(direct).max())


def test_channels_and_states_selection(wu2020):
    model = models.build(wu2020, "quarter")
    rng = np.random.default_rng(10)
    t, u, du = _smooth_inputs(rng, 4, 100, 1e-3)
    inputs = WheelInputs(time=t, vertical=u, vertical_velocity=du)
    full = simulate(model, inputs, include_states=True)
    part = simulate(model, inputs, channels=["heave", "heave_acc"], include_states=True)
    assert full.channels[: len(model.channels)] == model.channels
    assert "front_left_wheel_velocity" in full.channels
    # The lifted block length depends on the channel count (block_steps), so the products are
    # grouped differently: equal to rounding, not bit for bit.
    scale = np.abs(full["heave_acc"]).max()
    assert np.allclose(part["heave_acc"], full["heave_acc"], rtol=0, atol=1e-12 * scale)
    # heave_acc is the derivative of heave_velocity: v[k+1] - v[k] = dt (a[k] + a[k+1]) / 2 up
    # to the trapezoid rule's dt^3 a'' / 12 (measured 5e-4 of max |a| at dt = 1 ms with the
    # 15 Hz input components, falling 4x per halving of dt).
    v, a = full["heave_velocity"][0], full["heave_acc"][0]
    assert np.allclose(np.diff(v) / 1e-3, (a[1:] + a[:-1]) / 2, rtol=0, atol=1e-3 * np.abs(a).max())
    with pytest.raises(InputError, match="unknown"):
        simulate(model, inputs, channels=["nope"])
    with pytest.raises(InputError, match=r"channels = 'heave_acc': a list of channel names"):
        simulate(model, inputs, channels="heave_acc")  # each letter had been 'unknown'
    with pytest.raises(InputError, match="initial_state"):
        simulate(model, inputs, initial_state=np.zeros(3))
    # The attributes describe the channels kept: the static load of a tyre-force channel
    # left out is left out too (ride_summary had refused the response's own loads).
    # (340.96 kg corner mass + 40 kg unsprung) x 9.80665 m/s^2 = 3735.96 N
    load = (model.sprung_mass + wu2020.corners["front_left"].unsprung_mass) * 9.80665
    assert full.attrs["static_tire_loads"] == {"front_left_tire_force": pytest.approx(load)}
    assert part.attrs["static_tire_loads"] == {}
    kept = simulate(model, inputs, channels=["heave_acc", "front_left_tire_force"])
    assert kept.attrs["static_tire_loads"] == full.attrs["static_tire_loads"]
    from ridecast.metrics import ride_summary

    summary = ride_summary(
        part.as_dict(), part.fs, static_tire_loads=part.attrs["static_tire_loads"]
    )
    assert summary["tire"] == {}


def test_controlled_run_keeps_the_requested_channels(wu2020):
    from ridecast.control import parse_controller

    model = models.build(wu2020, "quarter")
    rng = np.random.default_rng(12)
    t, u, du = _smooth_inputs(rng, 4, 200, 1e-3)
    inputs = WheelInputs(time=t, vertical=u, vertical_velocity=du)
    law = parse_controller("skyhook:c_sky=2500")
    full = simulate(model, inputs, controller=law)
    part = simulate(model, inputs, controller=law, channels=["heave_acc"])
    assert part.channels == ["heave_acc"]
    assert np.array_equal(part["heave_acc"], full["heave_acc"])  # rows picked afterwards
    assert full.attrs["static_tire_loads"] and part.attrs["static_tire_loads"] == {}
    with pytest.raises(InputError, match="unknown"):
        simulate(model, inputs, controller=law, channels=["nope"])
    with pytest.raises(InputError, match="passive linear route"):
        simulate(model, inputs, controller=law, include_states=True)


def test_response_files_round_trip(tmp_path, wu2020):
    rng = np.random.default_rng(11)
    values = rng.normal(size=(2, 3, 50))
    response = Response(np.arange(50) * 0.01, ["heave_acc", "pitch_acc", "x_travel"], values)
    assert response.fs == pytest.approx(100.0)
    assert response.realizations == 2
    assert response["pitch_acc"].shape == (2, 50)
    response.to_csv(tmp_path / "r.csv", realization=1)
    back = Response.from_csv(tmp_path / "r.csv")
    assert back.channels == response.channels
    assert np.array_equal(back.values[0], values[1])  # %.17g round-trips exactly
    assert (tmp_path / "r.csv").read_text().splitlines()[1] == "time,heave_acc,pitch_acc,x_travel"
    dataset = response.to_xarray()
    assert dataset["heave_acc"].dims == ("realization", "time")
    assert dataset["pitch_acc"].attrs["units"] == "rad/s^2"
    response.to_netcdf(tmp_path / "r.nc")
    again = Response.from_netcdf(tmp_path / "r.nc")
    assert np.array_equal(again.values, values)
    with pytest.raises(InputError, match="realization"):
        response.to_csv(tmp_path / "x.csv", realization=2)


def test_response_lookups_refuse_what_it_does_not_hold(tmp_path):
    """A channel it does not hold is an InputError (still a KeyError, as a mapping's
    lookup); a realisation index that is not an integer is an InputError (numpy's
    IndexError before); one counted from the end is written as the realisation it is
    (the CSV's header had said 'realisation -1')."""
    values = np.arange(2 * 1 * 5, dtype=float).reshape(2, 1, 5)
    response = Response(np.arange(5) * 0.01, ["heave_acc"], values)
    with pytest.raises(InputError, match=r"channel 'seat_acc': not in the response; available"):
        response["seat_acc"]
    with pytest.raises(KeyError):
        response["seat_acc"]
    for bad in (1.5, "1", True):
        with pytest.raises(InputError, match=r"realization = .*: must be an integer 0\.\.1"):
            response.as_dict(realization=bad)
        with pytest.raises(InputError, match=r"must be an integer 0\.\.1"):
            response.to_csv(tmp_path / "x.csv", realization=bad)
    assert np.array_equal(response.as_dict(np.int64(1))["heave_acc"], values[1, 0])
    response.to_csv(tmp_path / "last.csv", realization=-1)
    header = (tmp_path / "last.csv").read_text().splitlines()[0]
    assert header.startswith("# ridecast response, realisation 1;")
    assert np.array_equal(Response.from_csv(tmp_path / "last.csv").values[0], values[1])


def test_inputs_of_another_wheelbase_are_refused(wu2020):
    """Inputs of one car reused for a variant with its rear axle 0.5 m further back: the rear
    wheels would see the road 25 ms early at 20 m/s, and nothing said so (pitch_acc RMS 0.598
    against 0.622 rad/s^2 over 10 s of class C, seed 1). The quarter car has one wheel and no delay to get wrong; a rig's inputs
    carry no wheelbase and are not checked."""
    import dataclasses

    from ridecast import control, rig
    from ridecast.road import iso8608_profile, wheel_inputs

    longer = wu2020.replace(body=dataclasses.replace(wu2020.body, cg_to_rear_axle=2.0))
    profile = iso8608_profile("C", 60.0, 0.02, seed=1)
    inputs = wheel_inputs(profile, wu2020, 20.0, 1.0, 1e-3)
    message = r"made for a wheelbase of 2\.6 m, but the model's vehicle 'wu2020' has 3\.1 m"
    for name in ("half", "full7", "full8", "full14"):
        with pytest.raises(InputError, match=message):
            simulate(models.build(longer, name), inputs)
    with pytest.raises(InputError, match=message):
        control.simulate_controlled("full8", longer, inputs, control.Skyhook())
    with pytest.raises(InputError, match=r"made for a wheelbase of 2\.6 m, but vehicle"):
        rig.virtual_rig_from_inputs(longer, inputs)
    own = simulate(models.build(longer, "full8"), wheel_inputs(profile, longer, 20.0, 1.0, 1e-3))
    assert own.realizations == 1
    quarter = models.build(longer, "quarter", corner="rear_left")
    assert simulate(quarter, inputs).realizations == 1
    unknown = dataclasses.replace(inputs, wheelbase=None)  # as a rig's signals
    assert simulate(models.build(longer, "full8"), unknown).realizations == 1


def test_netcdf_from_before_the_json_copy_keeps_its_dict_attributes(tmp_path):
    # Files written before ridecast_attrs held dicts as JSON text attributes: still decoded.
    xr = pytest.importorskip("xarray")
    loads = {"front_left_tire_force": 3500.0}
    dataset = xr.Dataset(
        {"heave_acc": (("realization", "time"), np.zeros((1, 3)))},
        coords={"realization": [0], "time": np.arange(3) * 0.1},
        attrs={"model": "full8", "static_tire_loads": json.dumps(loads)},
    )
    dataset.to_netcdf(tmp_path / "old.nc")
    again = Response.from_netcdf(tmp_path / "old.nc")
    assert again.attrs == {"model": "full8", "static_tire_loads": loads}


def test_a_dataset_from_elsewhere_is_read_whatever_its_dimension_order(tmp_path):
    # A measured record (dims (time,): no realization axis) or dims (time, realization) had
    # been stacked as (1, n_time, n_channels) or (n_time, n_channels, n_realizations) and
    # refused with a message about ridecast's internal shape.
    xr = pytest.importorskip("xarray")
    time = np.arange(4) * 0.01
    seat = np.array([0.0, 1.0, 0.0, -1.0])
    heave = np.arange(8.0).reshape(2, 4)
    measured = xr.Dataset({"seat_acc": ("time", seat)}, coords={"time": time})
    measured.to_netcdf(tmp_path / "measured.nc")
    one = Response.from_netcdf(tmp_path / "measured.nc")
    assert one.values.shape == (1, 1, 4) and np.array_equal(one["seat_acc"][0], seat)
    assert one.fs == pytest.approx(100.0)
    batch = xr.Dataset(
        {"heave_acc": (("time", "realization"), heave.T)},
        coords={"time": time, "realization": [0, 1]},
    )
    assert np.array_equal(Response.from_xarray(batch)["heave_acc"], heave)
    with pytest.raises(InputError, match=r"variable 'x' has dims \('time', 'axis'\)"):
        Response.from_xarray(
            xr.Dataset({"x": (("time", "axis"), np.zeros((4, 3)))}, coords={"time": time})
        )
    with pytest.raises(InputError, match="no 'time' coordinate"):
        Response.from_xarray(xr.Dataset({"x": ("sample", seat)}))


def test_a_dataset_in_other_units_is_refused_and_a_cf_time_read_in_seconds(tmp_path):
    # Values are read as SI: a seat record in g had been weighted as m/s^2 (9.81 times too
    # small a comfort figure), and a CF time ("seconds since ...", which xarray decodes to
    # dates) had been read as nanoseconds since 1970, fs = 1e-7 Hz.
    xr = pytest.importorskip("xarray")
    time = np.arange(200) * 0.01
    seat = np.sin(2 * np.pi * 5.0 * time)

    def dataset(seat_units: str, time_units: str = "s", other: str = "g") -> xr.Dataset:
        return xr.Dataset(
            {
                "seat_acc": ("time", seat, {"units": seat_units}),
                "sensor_3": ("time", seat, {"units": other}),  # not a ridecast name: not read
            },
            coords={"time": ("time", time, {"units": time_units})},
        )

    with pytest.raises(
        InputError,
        match=r"^Response: variable 'seat_acc' has units 'g'; ridecast reads it in m/s\^2 "
        r"\(SI\): convert it first \(1 g = 9.80665 m/s\^2\)$",
    ):
        Response.from_xarray(dataset("g"))
    with pytest.raises(InputError, match=r"variable 'time' has units 'ms'.*1 ms = 0.001 s"):
        Response.from_xarray(dataset("m/s^2", time_units="ms"))
    for spelling in ("m s-2", "m/s2", "m s**-2", "M/S^2", "m.s-2"):
        assert np.array_equal(Response.from_xarray(dataset(spelling))["seat_acc"][0], seat)
    dataset("m s-2", time_units="seconds since 2026-12-16").to_netcdf(tmp_path / "cf.nc")
    record = Response.from_netcdf(tmp_path / "cf.nc")
    np.testing.assert_allclose(record.time, time, rtol=0, atol=1e-9)  # ns resolution
    assert record.fs == pytest.approx(100.0)


@pytest.mark.parametrize("name", ["r.nc", "r.csv"])
def test_files_keep_the_attributes(tmp_path, name):
    # simulate() stores the static tyre loads as a dict (the dynamic load coefficient needs
    # them). A bool made NetCDF raise netCDF4's TypeError, None, lists and numpy integers were
    # dropped, and CSV kept none of them.
    loads = {"front_left_tire_force": 3500.0, "rear_left_tire_force": 2900.0}
    attrs = {
        "model": "full8",
        "speed": 20.0,
        "static_tire_loads": loads,
        "flag": True,
        "nothing": None,
        "seeds": [1, 2],
        "count": np.int64(3),
    }
    response = Response(np.arange(3) * 0.1, ["heave_acc"], np.zeros((1, 1, 3)), attrs)
    path = tmp_path / name
    if name.endswith(".nc"):
        pytest.importorskip("xarray")
        response.to_netcdf(path)
        again = Response.from_netcdf(path)
    else:
        response.to_csv(path)
        again = Response.from_csv(path)
        assert again.attrs.pop("source") == str(path)
    assert again.attrs == {**attrs, "count": 3}
    with pytest.raises(InputError, match=r"attrs\['bad'\]"):
        Response(response.time, ["heave_acc"], response.values, {"bad": object()}).to_csv(path)


def test_a_response_refuses_a_time_base_its_fs_would_misread(tmp_path):
    # fs (which every metric takes) is 1 / the first step: a record with a 2 ms gap after
    # 1 ms steps had been taken as 1 kHz throughout, and decreasing times gave fs = inf.
    time = np.array([0.0, 0.001, 0.002, 0.004, 0.005, 0.006])
    with pytest.raises(InputError, match=r"time step 0.002 s after t = 0.002 s \(sample 4\)"):
        Response(time, ["seat_acc"], np.zeros((1, 1, 6)))
    with pytest.raises(InputError, match="uniform steps"):
        Response(np.arange(5)[::-1] * 0.1, ["seat_acc"], np.zeros((1, 1, 5)))
    path = tmp_path / "measured.csv"
    path.write_text("time,seat_acc\n" + "".join(f"{t},0\n" for t in time))
    with pytest.raises(InputError, match=r"measured.csv: Response: time step"):
        Response.from_csv(path)
    # CSV rounding of a uniform time base (7 decimals at 3 kHz: 0.03 % jitter) is accepted.
    jittered = np.round(np.arange(30) / 3000.0, 7)
    assert Response(jittered, ["seat_acc"], np.zeros((1, 1, 30))).fs == pytest.approx(3000, 1e-3)


@pytest.mark.parametrize("name", ["r.csv", "r.nc"])
def test_unwritable_output_is_an_input_error(tmp_path, name):
    response = Response(np.arange(3) * 0.1, ["heave_acc"], np.zeros((1, 1, 3)))
    path = tmp_path / "no_such_folder" / name
    with pytest.raises(InputError, match="cannot write"):
        response.to_csv(path) if name.endswith(".csv") else response.to_netcdf(path)


def test_bad_inputs_raise_input_error(wu2020):
    for hold in ("foh", "zoh"):  # checked for both holds, though only FOH uses them
        with pytest.raises(InputError, match=r"rates: \(3, 0\)"):
            discretize([[-1.0]], [[1.0]], 0.1, hold, [(3, 0)])
    model = models.build(wu2020, "quarter")
    t = np.arange(10) * 1e-3
    with pytest.raises(InputError, match="shape"):
        simulate(
            model,
            WheelInputs(time=t, vertical=np.zeros((3, 10)), vertical_velocity=np.zeros((3, 10))),
        )
    with pytest.raises(InputError, match="dt"):
        lsim_foh([[-1.0]], [[1.0]], [[1.0]], [[0.0]], np.zeros((1, 5)), -1.0)
    with pytest.raises(InputError, match="u: shape"):
        lsim_foh([[-1.0]], [[1.0]], [[1.0]], [[0.0]], np.zeros((2, 5)), 1e-3)
    vertical = np.zeros((2, 4, 10))
    vertical[1, 2, 7] = np.nan
    with pytest.raises(
        InputError, match="vertical: value nan at realisation 1, corner rear_left, sample 7 "
    ):
        simulate(models.build(wu2020, "full8"), WheelInputs(t, vertical, np.zeros((2, 4, 10))))
    with pytest.raises(InputError, match="unstable"):  # x' = x: e^t overflows at t ~ 710 s
        lsim_foh([[1.0]], [[1.0]], [[1.0]], [[0.0]], np.ones((1, 2000)), 1.0)
    # The body alone (driven by forces, no tyres) had stopped with numpy's "Singular matrix"
    # in the static start.
    with pytest.raises(InputError, match=r"^model 'body' has no road inputs"):
        simulate(models.body_model(wu2020), WheelInputs(t, np.zeros((4, 10)), np.zeros((4, 10))))


def test_netcdf_without_xarray_is_a_clear_error(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "xarray", None)  # import xarray now raises ImportError
    response = Response(np.arange(3) * 0.1, ["heave_acc"], np.zeros((1, 1, 3)))
    with pytest.raises(InputError, match=r"pip install 'ridecast\[io\]'"):
        response.to_netcdf(tmp_path / "r.nc")


@pytest.mark.parametrize("name", ["quarter", "half", "full8", "full14"])
def test_default_start_is_at_rest_on_the_road(wu2020, name):
    # A road raised by 2 cm everywhere: starting in static equilibrium on it, nothing moves
    # (from x = 0 the tyres would see a 2 cm step: forces of ~4 kN).
    model = models.build(wu2020, name)
    t = np.arange(500) * 1e-3
    raised = np.full((4, t.size), 0.02)
    response = simulate(model, WheelInputs(t, raised, np.zeros_like(raised)))
    moving = [c for c in response.channels if not c.endswith("_road")]
    # the static solve's round-off (m, N) only
    assert np.abs(response.values[0, [response.channels.index(c) for c in moving]]).max() < 1e-9
    wheel = "front_left_wheel" if name != "half" else "front_wheel"
    states = simulate(model, WheelInputs(t, raised, np.zeros_like(raised)), include_states=True)
    assert np.allclose(states[wheel], 0.02, rtol=0, atol=1e-12)  # wheel sits on the road


def test_api_arguments_are_checked_before_the_run(wu2020, tmp_path):
    # Each had given a raw ValueError / AttributeError, silently wrong work, or a
    # misleading "an input is not finite" about the initial state.
    from ridecast.errors import RidecastWarning
    from ridecast.road import road_wheel_inputs

    model = models.build(wu2020, "quarter")
    t = np.arange(50) * 1e-3
    flat = WheelInputs(t, np.zeros((4, 50)), np.zeros((4, 50)))
    for inputs in (None, {"time": t}):
        with pytest.raises(InputError, match=r"is not ridecast\.road\.WheelInputs"):
            simulate(model, inputs)
    with pytest.raises(InputError, match="initial_state = 'abc': must be numbers, not text"):
        simulate(model, flat, initial_state="abc")
    with pytest.raises(InputError, match="initial_state: contains NaN or infinite"):
        simulate(model, flat, initial_state=[np.inf, 0.0, 0.0, 0.0])
    for threads in (0, -1, "x", True):
        with pytest.raises(InputError, match=r"threads = .*: must be a positive integer"):
            simulate(model, flat, threads=threads)
    # a uniform clock far from zero (1e5 s) is uniform: its steps differ by round-off only
    clock = dataclasses.replace(flat, time=1e5 + t)
    np.testing.assert_array_equal(simulate(model, clock).values, simulate(model, flat).values)
    with pytest.raises(InputError, match="cannot read as a ridecast NetCDF file"):
        Response.from_netcdf(tmp_path / "missing.nc")
    # 1 m of road per step at 20 m/s skips its short wavelengths (wheel acceleration RMS
    # 86 % low): the command line refuses it, the library warns
    coarse = road_wheel_inputs(wu2020, 20.0, 2.0, dt=0.05, road="iso8608:C", seed=1)
    with pytest.warns(RidecastWarning, match="wheels move 1 m per step"):
        simulate(model, coarse)


def test_csv_files_that_cannot_round_trip_are_refused(tmp_path):
    # A comma in a channel name had been written and then not read back; bad attrs JSON was
    # called "not a numeric CSV table", attrs that are no object a TypeError, a header
    # without rows a numpy warning and then a column count.
    with pytest.raises(InputError, match="cannot hold a comma"):
        Response(np.arange(3.0), ["a,b"], np.zeros((1, 1, 3)), {}).to_csv(tmp_path / "x.csv")
    cases = {
        "# ridecast response; attrs: {bad\ntime,a\n0,1\n": "line 1: attrs are not JSON",
        "# ridecast response; attrs: [1, 2]\ntime,a\n0,1\n": "attrs must be a JSON object",
        "time,a,b\n": "no rows of numbers after the header",
    }
    for number, (text, message) in enumerate(cases.items()):
        path = tmp_path / f"bad{number}.csv"
        path.write_text(text)
        with pytest.raises(InputError, match=message):
            Response.from_csv(path)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        # each had been a raw LinAlgError, ValueError or TypeError
        ({"A": [[np.nan]]}, "A, B: contain NaN or infinite"),
        ({"A": "x"}, "A = 'x': must be numbers, not text"),
        ({"A": [[True]]}, r"A = \[\[True\]\]: must be numbers, not True/False"),  # had been 1
        ({"D": np.zeros((2, 2))}, r"D \(2, 2\): needs shape \(1, 1\)"),
        ({"x0": np.zeros((3, 1))}, r"does not match the inputs' batch \(2,\)"),
        ({"rates": [0]}, r"rates: 0 must be a pair \(rate, value\)"),
    ],
)
def test_lsim_foh_arguments_are_input_errors(change, message):
    arguments = {"A": [[-1.0]], "B": [[1.0]], "C": [[1.0]], "D": [[0.0]], "x0": None}
    rates = change.pop("rates", ())
    arguments.update(change)
    u = np.zeros((2, 1, 5))
    with pytest.raises(InputError, match=message):
        lsim_foh(*(arguments[k] for k in "ABCD"), u, 1e-3, arguments["x0"], rates=rates)


def test_static_state_checks_the_road_heights(wu2020):
    model = models.build(wu2020, "full8")  # four road inputs
    q = static_state(model, np.full(4, 0.01))[:8]
    assert np.allclose(q[3:7], 0.01, rtol=0, atol=1e-15)  # every wheel up 1 cm (rounding)
    for bad in (np.zeros(3), np.zeros((5, 2)), np.zeros((4, 2, 1)), "level"):
        with pytest.raises(InputError, match="road_displacement"):  # had been numpy's error
            static_state(model, bad)
