"""The paper's decoupling algebra (Wu 2020, Eqs. 15-24 and 29-44), checked numerically.

Method: random body accelerations; corner forces that satisfy Eqs. 1-5 exactly (the 5 x 5
solve, or for vertical forces the zero/random-warp solution); then every equation of
Section 2 is evaluated as printed, in the paper's own signs and corner order, and its
residual compared with zero. Findings (which hold exactly, which do not) are asserted.
"""

from __future__ import annotations

import numpy as np
import pytest

from ridecast import decouple as dc
from ridecast import models
from ridecast.vehicle import CORNERS, load_vehicle

# Residuals of identities among O(1e3) N quantities: 1e-9 relative to the largest term.
IDENTITY = 1e-9

PAPER = load_vehicle("wu2020")


def random_state(body: dc.RigidBody, seed: int, vertical_only: bool = True):
    """Random accelerations and Eqs. 1-5-consistent forces, in the paper's notation."""
    rng = np.random.default_rng(seed)
    acc = dict(zip(("heave", "roll", "pitch"), rng.normal(size=3) * [2.0, 1.0, 1.0], strict=True))
    if vertical_only:
        fp = rng.uniform(-300, 300)
        forces = dc.corner_forces(body, **acc, warp_force=rng.uniform(-500, 500), seat_force=fp)
    else:
        acc.update(lateral=rng.normal(), yaw=rng.normal())
        forces = dc.corner_forces(body, **acc, angles=rng.uniform(-0.3, 0.3, 4), paper=True)
    return acc, forces


def paper_symbols(body: dc.RigidBody, acc: dict, forces: dc.CornerForces):
    """Everything in the paper's notation: corners 1..4 = FR, FL, RR, RL; roll right side up."""
    lengths = body._lengths
    s = {
        "m": body.mass, "Ix": body.roll_inertia, "Iy": body.pitch_inertia,
        "Iz": body.yaw_inertia, "lf": body.cg_to_front_axle, "lr": body.cg_to_rear_axle,
        "l1": body.cg_to_right_wheels, "l2": body.cg_to_left_wheels,
        "l3": body.seat_y, "l4": body.seat_x,
        "z": acc["heave"], "th": acc["pitch"], "ph": dc.roll_to_paper(acc["roll"]),
        "y": acc.get("lateral", 0.0), "ps": acc.get("yaw", 0.0),
        "Fp": float(forces.seat_force),
    }  # fmt: skip
    s["F"] = dc.to_paper_order(forces.vertical)  # F_iz
    s["Fy"] = dc.to_paper_order(forces.lateral)  # F_iy
    s["mc"] = dc.to_paper_order(dc.equivalent_corner_masses(body.mass, *lengths))
    s["zc"] = dc.to_paper_order(
        dc.corner_vertical_motion(acc["heave"], acc["roll"], acc["pitch"], *lengths)
    )
    s["yc"] = dc.to_paper_order(
        dc.corner_lateral_motion(s["y"], acc["roll"], s["ps"], *lengths, paper=True)
    )
    return s


def eqs_15_to_19(s):
    """Residuals (LHS - RHS) of Eqs. 15-19 as printed."""
    m, Ix, Iy, lf, lr, l1, l2, l3, l4 = (s[k] for k in "m Ix Iy lf lr l1 l2 l3 l4".split())
    th, ph, Fp = s["th"], s["ph"], s["Fp"]
    z1, z2, z3, z4 = s["zc"]
    F1, F2, F3, F4 = s["F"]
    L, T = lf + lr, l1 + l2
    return {
        15: m * lr * z1
        + m * lf * lr * th
        - Iy * th
        - m * lr * l1 * ph
        - (L * F1 + L * F2 - (lr + l4) * Fp),
        16: m * lr * l2 * z1
        + m * lf * lr * l2 * th
        - Iy * l2 * th
        - m * lr * l1 * l2 * ph
        + Ix * L * ph
        - (L * T * F1 + L * l1 * F3 - L * l2 * F4 - (lr + l4) * l2 * Fp + L * l3 * Fp),
        17: m * lr * l1 * z2
        + m * lf * lr * l1 * th
        - Iy * l1 * th
        + m * lr * l1 * l2 * ph
        - Ix * L * ph
        - (L * T * F2 - L * l1 * F3 + L * l2 * F4 - (lr + l4) * l1 * Fp - L * l3 * Fp),
        18: m * lf * l2 * z3
        - m * lf * lr * l2 * th
        + Iy * l2 * th
        - m * lf * l1 * l2 * ph
        + Ix * L * ph
        - (L * l1 * F1 - L * l2 * F2 + L * T * F3 - (lf - l4) * l2 * Fp + L * l3 * Fp),
        19: m * lf * l1 * z4
        - m * lf * lr * l1 * th
        + Iy * l1 * th
        + m * lf * l1 * l2 * ph
        - Ix * L * ph
        - (-L * l1 * F1 + L * l2 * F2 + L * T * F4 - (lf - l4) * l1 * Fp - L * l3 * Fp),
    }


def eqs_20_to_22(s, roll_inertia_share=0.5, roll_force_share=0.5):
    """Residuals of Eqs. 20-22 with the paper's definitions (shares 1/2 in Eq. 22)."""
    m, Ix, Iy, lf, lr, l1, l2, l3, l4 = (s[k] for k in "m Ix Iy lf lr l1 l2 l3 l4".split())
    F, mc, zc, Fp = s["F"], s["mc"], s["zc"], s["Fp"]
    Fh = F - mc * zc  # F^h
    Fhh = F - roll_force_share * mc * zc  # F^hh (paper: mc z / 2)
    Iyh = Iy - m * lf * lr
    Ixh = Ix - roll_inertia_share * m * l1 * l2
    return {
        20: np.dot(mc, zc) - (F.sum() - Fp),
        21: Iyh * s["th"] - (-lf * Fh[0] - lf * Fh[1] + lr * Fh[2] + lr * Fh[3] + l4 * Fp),
        22: Ixh * s["ph"] - (l1 * Fhh[0] - l2 * Fhh[1] + l1 * Fhh[2] - l2 * Fhh[3] + l3 * Fp),
    }


def eqs_23_24(s, yc=None):
    m, Iz, lf, lr = s["m"], s["Iz"], s["lf"], s["lr"]
    yc = s["yc"] if yc is None else yc
    Fy, mc = s["Fy"], s["mc"]
    Fyh = Fy - mc * yc
    Izh = Iz - m * lf * lr
    return {
        23: np.dot(mc, yc) - Fy.sum(),
        24: Izh * s["ps"] - (lf * Fyh[0] + lf * Fyh[1] - lr * Fyh[2] - lr * Fyh[3]),
    }


def scale(s):
    return max(abs(s["m"] * s["z"]), abs(s["F"]).max(), abs(s["Iy"] * s["th"]), 1.0) * 10


def test_eqs_15_to_22_hold_for_random_accelerations_and_warps():
    body = dc.rigid_body(PAPER)
    for seed in range(25):
        acc, forces = random_state(body, seed)
        s = paper_symbols(body, acc, forces)
        tolerance = IDENTITY * scale(s)
        for number, residual in {**eqs_15_to_19(s), **eqs_20_to_22(s)}.items():
            assert abs(residual) < tolerance * 10, (number, residual)  # x10: lengths^2 terms
        # Eq. 22 holds as well with F^h and the textbook I_x - m l_1 l_2: the 1/2 is the
        # paper's choice (erratum 6), not forced by the algebra...
        assert abs(eqs_20_to_22(s, 1.0, 1.0)[22]) < tolerance
        # ...but mixing the two (paper's inertia with F^h) fails whenever roll'' != 0.
        assert abs(eqs_20_to_22(s, 0.5, 1.0)[22]) > 1e3 * tolerance


def test_eqs_20_to_24_hold_with_lateral_forces():
    body = dc.rigid_body(PAPER)
    for seed in range(25):
        acc, forces = random_state(body, seed, vertical_only=False)
        s = paper_symbols(body, acc, forces)
        tolerance = IDENTITY * scale(s)
        for number, residual in {**eqs_20_to_22(s), **eqs_23_24(s)}.items():
            assert abs(residual) < tolerance, (number, residual)


def test_eq_23_fails_with_real_roll_kinematics_below_the_cg():
    # With corrected Eqs. 11-14 (roll moves a point sideways by its height, erratum 4),
    # sum m_ci y''_ci = m y'' + m hbar roll'' (hbar: mass-weighted height), not m y''.
    body = dc.rigid_body(PAPER)
    acc, forces = random_state(body, 3, vertical_only=False)
    s = paper_symbols(body, acc, forces)
    corrected = dc.to_paper_order(
        dc.corner_lateral_motion(
            s["y"], acc["roll"], s["ps"], *body._lengths, heights=body.force_heights
        )
    )
    residual = eqs_23_24(s, corrected)[23]
    masses = dc.equivalent_corner_masses(body.mass, *body._lengths)
    expected = -np.dot(masses, body.force_heights) * acc["roll"]  # m hbar roll'' (sign: -h)
    assert residual == pytest.approx(expected, rel=1e-9)
    assert abs(residual) > 1.0  # N: not round-off
    # Eq. 24 fails with them too, by sum m_ci x_i h_i roll'' (-15.0 kg m^2 for wu2020: the
    # front and rear terms nearly cancel, which hides it), not only Eq. 23.
    residual = eqs_23_24(s, corrected)[24]
    moment = np.dot(masses * body.corner_x, body.force_heights)
    assert moment == pytest.approx(-15.0023, abs=1e-4)  # by hand: 2(340.96)(1.1)(-0.45) + ...
    assert residual == pytest.approx(-moment * acc["roll"], rel=1e-9)
    assert abs(residual) > 1e3 * IDENTITY * scale(s)  # not round-off


def paper_eqs_37_to_44(s, as_printed: bool):
    """Delta z''_ci, Delta y''_ci as printed (paper order). ``as_printed`` keeps the
    varphi/phi mix-ups of Eqs. 41, 43 (yaw for roll on the l_1 term) and 44 (roll for yaw on
    the l_r term); otherwise they are corrected."""
    lf, lr, l1, l2 = s["lf"], s["lr"], s["l1"], s["l2"]
    z, th, ph, y, ps = s["z"], s["th"], s["ph"], s["y"], s["ps"]
    Fz, Fy, mc = s["F"], s["Fy"], s["mc"]
    dz = np.array(
        [
            Fz[0] / (2 * mc[0]) - z / 2 + lf / 2 * th - l1 / 2 * ph,  # Eq. 37
            Fz[1] / (2 * mc[1]) - z / 2 + lf / 2 * th + l2 / 2 * ph,  # Eq. 38
            -Fz[2] / (2 * mc[2]) + z / 2 + lr / 2 * th + l1 / 2 * ph,  # Eq. 39
            -Fz[3] / (2 * mc[3]) + z / 2 + lr / 2 * th - l2 / 2 * ph,  # Eq. 40
        ]
    )
    roll41 = ps if as_printed else ph
    yaw44 = ph if as_printed else ps
    dy = np.array(
        [
            Fy[0] / (2 * mc[0]) - y / 2 - lf / 2 * ps - l1 / 2 * roll41,  # Eq. 41
            -Fy[1] / (2 * mc[1]) + y / 2 + lf / 2 * ps - l2 / 2 * ph,  # Eq. 42
            Fy[2] / (2 * mc[2]) - y / 2 + lr / 2 * ps - l1 / 2 * roll41,  # Eq. 43
            -Fy[3] / (2 * mc[3]) + y / 2 - lr / 2 * yaw44 - l2 / 2 * ph,  # Eq. 44
        ]
    )
    return dz, dy


def test_eqs_29_to_44_are_the_mean_of_rigid_corner_and_quarter_car():
    body = dc.rigid_body(PAPER)
    for seed in range(10):
        acc, forces = random_state(body, seed, vertical_only=False)
        result = dc.decoupled_accelerations(body, **acc, forces=forces, paper=True)
        s = paper_symbols(body, acc, forces)
        dz, dy = paper_eqs_37_to_44(s, as_printed=False)
        # the same algebra rearranged: round-off of O(1e3) N over O(1e2) kg masses, 1e-10
        assert np.allclose(dc.to_paper_order(result.delta_vertical), dz, rtol=1e-10, atol=1e-10)
        assert np.allclose(dc.to_paper_order(result.delta_lateral), dy, rtol=1e-10, atol=1e-10)
        # Eqs. 29-36: z_i = z_ci +/- Delta z_ci, reassembled from the literal Deltas.
        signs_z = np.array([1, 1, -1, -1])
        signs_y = np.array([1, -1, 1, -1])
        assert np.allclose(
            dc.to_paper_order(result.vertical), s["zc"] + signs_z * dz, rtol=1e-10, atol=1e-10
        )
        assert np.allclose(
            dc.to_paper_order(result.lateral), s["yc"] + signs_y * dy, rtol=1e-10, atol=1e-10
        )
        # Found: Eqs. 41, 43, 44 as printed (yaw/roll symbols swapped) disagree.
        _, printed = paper_eqs_37_to_44(s, as_printed=True)
        assert not np.allclose(printed[[0, 2, 3]], dy[[0, 2, 3]], rtol=1e-3)
        assert np.allclose(printed[1], dy[1])


def test_half_car_at_index_one_decouples_exactly():
    # Theory (Gillespie; Yu Zhisheng): at I_y = m l_f l_r and left-right identical forces the
    # body point above each axle moves exactly as a quarter car of mass m b/L (or m a/L):
    # a_ci = F_i / m_ci, so Eqs. 37-40 give Delta = 0 and z_i = z_ci.
    b = PAPER.body
    vehicle = PAPER.replace(
        body=type(b)(
            **{**b.__dict__, "pitch_inertia": b.mass * b.cg_to_front_axle * b.cg_to_rear_axle}
        ),
        seat=None,
    )
    body = dc.rigid_body(vehicle)
    rng = np.random.default_rng(4)
    front, rear = rng.uniform(-2000, 2000, 2)
    forces = np.array([front, front, rear, rear])
    heave = forces.sum() / body.mass
    pitch = (
        -body.cg_to_front_axle * 2 * front / body.pitch_inertia
        + body.cg_to_rear_axle * (2 * rear) / body.pitch_inertia
    )
    solved = dc.corner_forces(body, heave, 0.0, pitch, warp_force=0.0)
    # a well-conditioned solve and the lever rule: round-off, 1e-9 (SOLVE in test_decouple_forces)
    assert np.allclose(solved.vertical, forces, rtol=1e-9)
    result = dc.decoupled_accelerations(body, heave, 0.0, pitch, forces=solved)
    quarter = forces / result.corner_masses
    assert np.allclose(result.rigid_vertical, quarter, rtol=1e-9)
    assert np.allclose(result.delta_vertical, 0.0, atol=1e-9 * abs(quarter).max())
    # and the coupling measure says so: the axle pairs' own-force fraction is 1.
    measures = dc.coupling_measures(
        body.mass, body.roll_inertia, body.pitch_inertia, *body._lengths
    )
    assert np.allclose(measures["axle_own_force_fraction"], 1.0, rtol=1e-12)


def test_accelerance_equals_the_full_car_mass_matrix_route():
    # Second route: G = J M^-1 J^T with M the body block of ridecast's full7 model and J the
    # body-point maps of its assembler; and rank 3 with the warp pattern as null space.
    b = PAPER.body
    model = models.build(PAPER, "full7")
    index = [model.dofs.index(d) for d in ("heave", "roll", "pitch")]
    mass = model.mass_matrix[np.ix_(index, index)]
    from ridecast.assembly import body_point_vertical

    jacobian = np.array(
        [
            [body_point_vertical(*PAPER.corner_position(c))[d] for d in ("heave", "roll", "pitch")]
            for c in CORNERS
        ]
    )
    reference = jacobian @ np.linalg.solve(mass, jacobian.T)
    g = dc.corner_accelerance(
        b.mass, b.roll_inertia, b.pitch_inertia, b.cg_to_front_axle, b.cg_to_rear_axle,
        b.cg_to_left_wheels, b.cg_to_right_wheels,
    )  # fmt: skip
    assert np.allclose(g, reference, rtol=1e-12)
    assert np.linalg.matrix_rank(g) == 3
    assert np.allclose(g @ dc.WARP_PATTERN, 0.0, atol=1e-15)


def test_report_numbers_are_the_library_numbers():
    report = dc.decoupling_report(PAPER)
    b = PAPER.body
    args = (
        b.mass, b.roll_inertia, b.pitch_inertia, b.yaw_inertia, b.cg_to_front_axle,
        b.cg_to_rear_axle, b.cg_to_left_wheels, b.cg_to_right_wheels,
    )  # fmt: skip
    assert report.dynamic_index == dc.dynamic_indices(*args)
    assert report.decoupled_inertia == dc.decoupled_inertias(*args)
    assert report.decoupled_inertia["yaw"] < 0
    assert len(report.verdict) == 4
    fractions = report.coupling["own_force_fraction"]
    assert all(0 < v < 1 for v in fractions.values())


def test_own_force_fraction_by_monte_carlo():
    # Independent route: simulate uncorrelated, equal-variance corner forces, compute the
    # corner accelerations through Eqs. 1, 3, 4, 6-9, and measure the variance share of each
    # corner's own-force term. 200 000 samples: sampling error of a variance ratio ~ 0.5 %.
    body = dc.rigid_body(PAPER, seat=False)
    rng = np.random.default_rng(21)
    forces = rng.normal(size=(4, 200_000)) * 1000.0
    acc = dc.body_accelerations(body, forces)
    corner = dc.corner_vertical_motion(acc["heave"], acc["roll"], acc["pitch"], *body._lengths)
    g = dc.corner_accelerance(body.mass, body.roll_inertia, body.pitch_inertia, *body._lengths)
    own = np.diag(g)[:, None] * forces
    measured = own.var(axis=1) / corner.var(axis=1)
    expected = dc.coupling_measures(
        body.mass, body.roll_inertia, body.pitch_inertia, *body._lengths
    )["own_force_fraction"]
    assert np.allclose(measured, expected, rtol=0.02)  # 4 sigma of the sampling error


def test_min_rank_equals_the_svd_rank_of_every_sample():
    # The determinant bound only skips SVDs it can prove full rank: a series with a few
    # gamma = 0 samples (rank 3 of 5 unknowns) among regular ones keeps rank 3, and
    # matrices near the tolerance still get their SVD.
    body = dc.rigid_body(load_vehicle("wu2020"))
    rng = np.random.default_rng(1)
    angles = np.array([0.05, -0.04, 0.03, -0.02])[:, None] + 0.01 * rng.normal(size=(4, 2000))
    regular = dc.force_system(body, angles)
    assert dc._min_rank(regular) == 5 == int(np.min(dc._rank(regular)))
    mixed = regular.copy()
    mixed[[7, 1500]] = dc.force_system(body, np.zeros(4))
    assert dc._min_rank(mixed) == int(np.min(dc._rank(mixed))) == 3
    scaled = np.diag([1.0, 1.0, 1.0, 1.0, 1e-9])  # sigma ratio 1e-9: at the tolerance
    assert dc._min_rank(scaled) == int(dc._rank(scaled)) == 4
    assert dc._min_rank(np.diag([1.0, 1.0, 1.0, 1.0, 1e-8])) == 5
    assert dc._min_rank(regular[:, :, :4]) == int(np.min(dc._rank(regular[:, :, :4])))
