"""LQR gains, cost and closed loop (ridecast.control.lqr, closed_loop)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from ridecast.control import LQR, closed_loop, lqr_cost, lqr_gain, plant
from ridecast.models import MODEL_NAMES, build

control = pytest.importorskip("control")

WEIGHTS = {"comfort_weight": 1.0, "travel_weight": 1e4, "tire_weight": 1e5, "force_weight": 1e-6}


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_gains_equal_python_control_lqr_with_cross_term(wu2020, name):
    the_plant = plant(build(wu2020, name))
    law = LQR(**WEIGHTS)
    design = lqr_gain(the_plant, law)
    q, n, r = lqr_cost(the_plant, law)
    gain, riccati, poles = control.lqr(the_plant.A, the_plant.B_force, q, r, n)
    scale = np.max(np.abs(gain))
    # python-control without slycot calls scipy's CARE solver too: the comparison checks
    # the gain formula and the cross term; the Riccati residual below, and the Lyapunov
    # cost test, check P independently of any solver.
    a, b, p = the_plant.A, the_plant.B_force, design.riccati
    residual = a.T @ p + p @ a - (p @ b + n) @ np.linalg.solve(r, b.T @ p + n.T) + q
    # Residual relative to the size of its terms: rounding of the 1e-6..1e5 weights.
    assert np.abs(residual).max() <= 1e-8 * np.abs(a.T @ p).max()
    # Two CARE solvers on the same matrices: agreement to 1e-7 of the largest gain (the
    # conditioning of P across the 1e-6..1e5 weights and stiff tyre modes).
    np.testing.assert_allclose(design.gain, gain, rtol=0, atol=1e-7 * scale)
    np.testing.assert_allclose(design.riccati, riccati, rtol=0, atol=1e-7 * np.abs(riccati).max())
    assert np.all(design.closed_loop_poles.real < 0)
    # Every pole has its partner in python-control's list (1e-7 of its magnitude).
    distance = np.abs(design.closed_loop_poles[:, None] - poles[None, :]).min(axis=1)
    assert np.all(distance <= 1e-7 * np.abs(design.closed_loop_poles))


def test_cross_term_is_needed_the_cost_of_the_free_response_is_x0_p_x0(wu2020):
    """J = integral(rho1 a^2 + rho2 s^2 + rho3 d_t^2 + r F^2) from x0 with no road equals
    x0^T P x0. The cost is evaluated from the closed loop's *physical output channels*
    (accelerations include the force feed-through), by the exact Gramian-type integral
    J = x0^T X x0 with (A_cl^T X + X A_cl + M = 0), so a missing N cross term shows."""
    model = build(wu2020, "quarter", corner="front_left")
    law = LQR(**WEIGHTS)
    loop = closed_loop(model, law)
    ss = loop.state_space
    corner = "front_left"
    rows = [
        ss.outputs.index(f"{corner}_body_acc"),
        ss.outputs.index(f"{corner}_travel"),
        ss.outputs.index(f"{corner}_actuator_force"),
    ]
    c_out = ss.C[rows]
    # Tyre deflection with the road at rest = wheel displacement (a state).
    wheel = np.zeros(ss.A.shape[0])
    wheel[model.dofs.index(f"{corner}_wheel")] = 1.0
    c_out = np.vstack([c_out, wheel])
    w = np.diag([law.comfort_weight, law.travel_weight, law.force_weight, law.tire_weight])
    m = c_out.T @ w @ c_out
    x_cost = scipy.linalg.solve_continuous_lyapunov(ss.A.T, -m)
    design = lqr_gain(plant(model), law)
    # Two exact solutions (Lyapunov vs Riccati): 1e-9 relative.
    np.testing.assert_allclose(x_cost, design.riccati, rtol=1e-9, atol=1e-9 * np.abs(x_cost).max())


def test_lqr_beats_any_perturbed_gain(wu2020):
    """Optimality: J(K) = x0^T X(K) x0 for random x0 is smallest at the LQR gain."""
    the_plant = plant(build(wu2020, "quarter"))
    law = LQR(**WEIGHTS)
    q, n, r = lqr_cost(the_plant, law)
    gain = lqr_gain(the_plant, law).gain
    a, b = the_plant.A, the_plant.B_force

    def cost_matrix(k):
        a_cl = a - b @ k
        m = q - n @ k - k.T @ n.T + k.T @ r @ k
        return scipy.linalg.solve_continuous_lyapunov(a_cl.T, -m)

    best = np.trace(cost_matrix(gain))
    rng = np.random.default_rng(0)
    for _ in range(20):
        perturbed = gain * (1.0 + 0.05 * rng.normal(size=gain.shape))
        if np.all(np.linalg.eigvals(a - b @ perturbed).real < 0):
            assert np.trace(cost_matrix(perturbed)) > best


@pytest.mark.parametrize("reference", ["road", "inertial"])
def test_road_reference_follows_a_road_offset(wu2020, reference):
    """A constant road height u0: with road-relative feedback the car settles on the road
    with zero travel change and zero force (like the passive car); with inertial feedback
    the gain on absolute heave holds the body down, leaving a static travel and force."""
    model = build(wu2020, "quarter")
    loop = closed_loop(model, LQR(**WEIGHTS, reference=reference))
    ss = loop.state_space
    u0 = np.array([0.05, 0.0])  # 5 cm step, zero road velocity
    x_static = np.linalg.solve(ss.A, -ss.B @ u0)
    y_static = ss.C @ x_static + ss.D @ u0
    travel = y_static[ss.outputs.index("front_left_travel")]
    force = y_static[ss.outputs.index("front_left_actuator_force")]
    if reference == "road":
        # Exact statics: zero to rounding (1e-12 m on a 0.05 m step; through gains of up to
        # 2e4 N/m, 2e-8 N of force).
        assert abs(travel) < 1e-12
        assert abs(force) < 1e-7
    else:
        assert abs(travel) > 1e-3
        assert abs(force) > 10.0


def test_unsolvable_riccati_is_an_error_not_a_scipy_warning(wu2020):
    # Weights beyond floating point: scipy warned (LinAlgWarning, QZ failed) on stderr
    # before ridecast's own message; now the message alone, with warnings made errors.
    import warnings

    from ridecast.errors import InputError

    the_plant = plant(build(wu2020, "quarter"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InputError, match="lqr: the Riccati equation"):
            lqr_gain(the_plant, LQR(comfort_weight=1e300))
