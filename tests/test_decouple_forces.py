"""Corner forces from body accelerations (Wu 2020, Eqs. 1-5) as a linear system.

References: Eqs. 1-5 transcribed literally in the paper's own signs and corner order; the
moment of a force about the CG as the cross product r x F (Newton-Euler, independent of the
paper); the rank of a rigid body on four vertical supports (statics: 3 equations, 4 forces).
"""

from __future__ import annotations

import numpy as np
import pytest

from ridecast import decouple as dc
from ridecast.errors import InputError
from ridecast.vehicle import load_vehicle

# The 5 x 5 solves are well conditioned (condition numbers < 1e3 here): 1e-9 relative.
SOLVE = 1e-9

PAPER = load_vehicle("wu2020")
BODY = dc.rigid_body(PAPER)


def paper_eqs_1_to_5(body: dc.RigidBody, forces_paper, gamma_paper, fp):
    """Eqs. 1-5 as printed: generalised forces (m z'', m y'', I_y theta'', I_x phi'', I_z psi'').

    Paper order 1..4 = FR, FL, RR, RL; roll phi right side up; l_1 right, l_2 left.
    """
    lf, lr = body.cg_to_front_axle, body.cg_to_rear_axle
    l1, l2 = body.cg_to_right_wheels, body.cg_to_left_wheels
    l4, l3 = body.seat_x, body.seat_y
    fz = forces_paper * np.cos(gamma_paper)
    fy = forces_paper * np.sin(gamma_paper)
    return {
        "heave": fz.sum(0) - fp,  # Eq. 1
        "lateral": fy.sum(0),  # Eq. 2
        "pitch": -lf * fz[0] - lf * fz[1] + lr * fz[2] + lr * fz[3] + l4 * fp,  # Eq. 3
        "roll_paper": l1 * fz[0] - l2 * fz[1] + l1 * fz[2] - l2 * fz[3] + l3 * fp,  # Eq. 4
        "yaw": lf * fy[0] + lf * fy[1] - lr * fy[2] - lr * fy[3],  # Eq. 5
    }


def accelerations_from(generalised, body):
    return {
        "heave": generalised["heave"] / body.mass,
        "lateral": generalised["lateral"] / body.mass,
        "roll": dc.roll_from_paper(generalised["roll_paper"]) / body.roll_inertia,
        "pitch": generalised["pitch"] / body.pitch_inertia,
        "yaw": generalised["yaw"] / body.yaw_inertia,
    }


def test_5x5_solve_reproduces_paper_eqs_1_to_5():
    rng = np.random.default_rng(11)
    for _ in range(20):
        forces = rng.uniform(-3000, 3000, 4)  # CORNERS order
        gamma = rng.uniform(-0.4, 0.4, 4)
        fp = rng.uniform(-500, 500)
        generalised = paper_eqs_1_to_5(
            BODY, dc.to_paper_order(forces), dc.to_paper_order(gamma), fp
        )
        acc = accelerations_from(generalised, BODY)
        solved = dc.corner_forces(BODY, **acc, angles=gamma, paper=True)
        assert solved.determinate and solved.rank == 5
        assert np.allclose(solved.force, forces, rtol=SOLVE, atol=SOLVE * 3000)
        assert solved.seat_force == pytest.approx(fp, abs=SOLVE * 3000)
        assert np.allclose(solved.vertical, forces * np.cos(gamma), atol=SOLVE * 3000)


def test_corrected_roll_row_is_the_moment_r_cross_f():
    # Newton-Euler: generalised forces of corner forces applied at (x_i, y_i, h_i) and the
    # seat force -F_p e_z at (l_4, l_3, 0), by the cross product about the CG.
    rng = np.random.default_rng(12)
    forces = rng.uniform(-3000, 3000, 4)
    gamma = rng.uniform(-0.4, 0.4, 4)
    fp = 321.0
    a = dc.force_system(BODY, gamma)
    total_force = np.zeros(3)
    moment = np.zeros(3)
    for i in range(4):
        r = np.array([BODY.corner_x[i], BODY.corner_y[i], BODY.force_heights[i]])
        f = forces[i] * np.array([0.0, np.sin(gamma[i]), np.cos(gamma[i])])
        total_force += f
        moment += np.cross(r, f)
    seat = np.array([0.0, 0.0, -fp])
    total_force += seat
    moment += np.cross([BODY.seat_x, BODY.seat_y, 0.0], seat)
    expected = [total_force[2], total_force[1], moment[0], moment[1], moment[2]]
    assert np.allclose(a @ np.append(forces, fp), expected, rtol=1e-12, atol=1e-9)
    # The paper's Eq. 4 lacks the lateral forces' roll moment (-h_i F_iy), erratum 4.
    printed = dc.force_system(BODY, gamma, paper=True)
    missing = -np.dot(BODY.force_heights, forces * np.sin(gamma))
    assert (a - printed)[2] @ np.append(forces, fp) == pytest.approx(missing, rel=1e-12)


def test_vertical_forces_only_are_statically_indeterminate():
    # README erratum 8: gamma_i = 0 leaves Eqs. 1, 3, 4 for F_1..F_4 and F_p: rank 3.
    acc = {"heave": 0.8, "roll": -0.3, "pitch": 0.5}
    with pytest.raises(dc.IndeterminateError, match="rank 3 of 5"):
        dc.corner_forces(BODY, **acc)
    no_seat = dc.rigid_body(PAPER, seat=False)
    with pytest.raises(dc.IndeterminateError, match="rank 3 of 4"):
        dc.corner_forces(no_seat, **acc)
    # The warp alone does not close the seated body: F_p is free too.
    with pytest.raises(dc.IndeterminateError, match="seat_force"):
        dc.corner_forces(BODY, **acc, warp_force=0.0)
    # Stated assumptions close it; every solution satisfies Eqs. 1, 3, 4 exactly.
    fp = 150.0
    for options in ({"warp_force": 0.0, "seat_force": fp}, {"warp_force": 42.0, "seat_force": fp}):
        solved = dc.corner_forces(BODY, **acc, **options)
        assert solved.rank == 3 and solved.unknowns == 4 and not solved.determinate
        assert solved.assumption == "warp_force"
        assert solved.warp == pytest.approx(options["warp_force"], abs=1e-9)
        generalised = paper_eqs_1_to_5(BODY, dc.to_paper_order(solved.vertical), 0.0, fp)
        back = accelerations_from(generalised, BODY)
        for key, value in acc.items():
            assert back[key] == pytest.approx(value, rel=SOLVE)
    # Two solutions differ by a pure warp pattern, which Eqs. 1-5 do not see.
    zero = dc.corner_forces(BODY, **acc, warp_force=0.0, seat_force=fp).vertical
    warped = dc.corner_forces(BODY, **acc, warp_force=42.0, seat_force=fp).vertical
    assert np.allclose(warped - zero, 42.0 * dc.WARP_PATTERN, atol=1e-9)
    # Minimum norm: the least-squares minimum-norm solution of the same 3 equations.
    solved = dc.corner_forces(BODY, **acc, minimum_norm=True)
    a = dc.force_system(BODY)[[0, 2, 3]]
    b = np.array([BODY.mass * 0.8, BODY.roll_inertia * -0.3, BODY.pitch_inertia * 0.5])
    reference = np.linalg.lstsq(a, b, rcond=None)[0]
    assert np.allclose(np.append(solved.force, solved.seat_force), reference, rtol=SOLVE)
    assert solved.assumption == "minimum_norm"


def test_impossible_accelerations_and_misused_options_are_errors():
    with pytest.raises(InputError, match="gamma_i != 0"):
        dc.corner_forces(BODY, heave=0.1, roll=0, pitch=0, lateral=0.5, minimum_norm=True)
    with pytest.raises(InputError, match="determinate"):
        dc.corner_forces(BODY, 0.1, 0, 0, angles=[0.1, -0.1, 0.2, 0.05], warp_force=0.0)
    with pytest.raises(InputError, match="no seat"):
        dc.corner_forces(dc.rigid_body(PAPER, seat=False), 0.1, 0, 0, seat_force=1.0)


def test_batches_equal_sample_by_sample_solves():
    rng = np.random.default_rng(13)
    n = 6
    acc = {k: rng.normal(size=n) for k in ("heave", "roll", "pitch", "lateral", "yaw")}
    gamma = rng.uniform(-0.3, 0.3, (4, n))
    batch = dc.corner_forces(BODY, **acc, angles=gamma)
    assert batch.force.shape == (4, n) and batch.seat_force.shape == (n,)
    for k in range(n):
        one = dc.corner_forces(BODY, **{key: v[k] for key, v in acc.items()}, angles=gamma[:, k])
        assert np.allclose(batch.force[:, k], one.force, rtol=SOLVE, atol=1e-9)
        assert batch.seat_force[k] == pytest.approx(one.seat_force, rel=SOLVE, abs=1e-9)
    # Time series with constant angles and the zero-warp assumption.
    series = dc.corner_forces(
        BODY, acc["heave"], acc["roll"], acc["pitch"], warp_force=0.0, seat_force=np.ones(n)
    )
    assert series.vertical.shape == (4, n)
    assert np.allclose(series.warp, 0.0, atol=1e-9)


def test_forward_eqs_1_to_5_invert_the_solve():
    rng = np.random.default_rng(14)
    n = 5
    acc = {k: rng.normal(size=n) for k in ("heave", "lateral", "roll", "pitch", "yaw")}
    gamma = rng.uniform(-0.3, 0.3, 4)
    for paper in (False, True):
        solved = dc.corner_forces(BODY, **acc, angles=gamma, paper=paper)
        back = dc.body_accelerations(
            BODY, solved.vertical, solved.lateral, solved.seat_force, paper=paper
        )
        for key, value in acc.items():
            assert np.allclose(back[key], value, rtol=SOLVE, atol=SOLVE)


def test_body_motion_from_corners_inverts_eqs_6_to_9():
    rng = np.random.default_rng(15)
    lengths = BODY._lengths
    heave, roll, pitch = rng.normal(size=(3, 8))
    corners = dc.corner_vertical_motion(heave, roll, pitch, *lengths)
    fit = dc.body_motion_from_corners(corners, *lengths)
    for key, value in {"heave": heave, "roll": roll, "pitch": pitch}.items():
        assert np.allclose(fit[key], value, rtol=1e-12, atol=1e-12)
    assert np.allclose(fit["warp"], 0.0, atol=1e-12)  # a rigid body does not warp
    # A pure warp pattern of corner motion is invisible to heave, roll and pitch.
    twisted = dc.body_motion_from_corners(corners + 0.3 * dc.WARP_PATTERN[:, None], *lengths)
    assert np.allclose(twisted["warp"], 0.3) and np.allclose(twisted["heave"], heave)
