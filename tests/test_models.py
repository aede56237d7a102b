"""Models against an independent derivation, closed forms and identities.

The independent route: kinetic, potential and dissipation energies written out here from the
geometry (body point displacement = translation + rotation x position, with numpy's cross
product), and M, K, C read off them by polarisation of the quadratic forms. It shares no code
with ridecast.assembly.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import random_vehicle, replace_corners
from ridecast import models
from ridecast.modal import modes, normal_modes
from ridecast.models import GRAVITY
from ridecast.vehicle import CORNERS, Body, Corner, Vehicle

# ---------------------------------------------------------------------------------------------
# Independent derivation (energy / Lagrange)


def _corner_xy(vehicle: Vehicle, corner: str) -> tuple[float, float]:
    b = vehicle.body
    x = {"front": b.cg_to_front_axle, "rear": -b.cg_to_rear_axle}[corner.split("_")[0]]
    y = {"left": b.cg_to_left_wheels, "right": -b.cg_to_right_wheels}[corner.split("_")[1]]
    return x, y


def _point_displacement(q: dict[str, float], r: np.ndarray) -> np.ndarray:
    """Small-motion displacement of a body point at r (from the CG): t + omega x r."""
    translation = np.array([0.0, q.get("lateral", 0.0), q.get("heave", 0.0)])
    rotation = np.array([q.get("roll", 0.0), q.get("pitch", 0.0), q.get("yaw", 0.0)])
    return translation + np.cross(rotation, r)


def _energies(vehicle: Vehicle, seat: bool, lateral: bool):
    """Functions V(q) and D(q') (quadratic forms in dicts of DOF values) and the mass list."""
    b = vehicle.body
    masses = {"heave": b.mass, "roll": b.roll_inertia, "pitch": b.pitch_inertia}
    if lateral:
        masses.update(lateral=b.mass, yaw=b.yaw_inertia)
    for c in CORNERS:
        masses[f"{c}_wheel"] = vehicle.corners[c].unsprung_mass
        if lateral:
            masses[f"{c}_wheel_lateral"] = vehicle.corners[c].unsprung_mass
    if seat:
        masses["seat"] = vehicle.seat.mass

    def quadratic(q, rate: bool):
        total = 0.0
        for c in CORNERS:
            spec = vehicle.corners[c]
            x, y = _corner_xy(vehicle, c)
            top = _point_displacement(q, np.array([x, y, 0.0]))[2]
            travel = top - q[f"{c}_wheel"]
            tire = q[f"{c}_wheel"]
            if rate:
                total += spec.damping * travel**2 + spec.tire_damping * tire**2
            else:
                total += spec.spring_stiffness * travel**2 + spec.tire_stiffness * tire**2
            if lateral:
                # The wheel's lateral DOF is its contact patch; suspension travel swings it
                # about an instant centre on the line from the patch to the roll centre on
                # the centreline (a swing arm; the patch moves perpendicular to the line):
                # bump (travel < 0) moves it outwards by h_rc / (T/2) per metre. The link's deflection is the patch's
                # lateral offset from that kinematic position, the body's point at ground
                # level below the corner carried along by the body's motion.
                ground = _point_displacement(q, np.array([x, y, -b.cg_height]))[1]
                half_track = (b.cg_to_left_wheels + b.cg_to_right_wheels) / 2
                outwards = np.sign(y) * spec.roll_center_height / half_track
                link = ground - outwards * travel - q[f"{c}_wheel_lateral"]
                if rate:
                    total += spec.suspension_lateral_damping * link**2
                    total += spec.tire_lateral_damping * q[f"{c}_wheel_lateral"] ** 2
                else:
                    total += spec.suspension_lateral_stiffness * link**2
                    total += spec.tire_lateral_stiffness * q[f"{c}_wheel_lateral"] ** 2
                    # The corner's roll centre carries its static share of the body weight
                    # (lever rule); rolled by phi, the CG sinks by (h_cg - h_rc) phi^2 / 2
                    # relative to it: V = -W (h_cg - h_rc) phi^2 / 2.
                    lengthwise = (b.cg_to_rear_axle if x > 0 else b.cg_to_front_axle) / (
                        b.cg_to_front_axle + b.cg_to_rear_axle
                    )
                    across = (b.cg_to_right_wheels if y > 0 else b.cg_to_left_wheels) / (
                        b.cg_to_left_wheels + b.cg_to_right_wheels
                    )
                    weight = GRAVITY * b.mass * lengthwise * across
                    roll = q.get("roll", 0.0)
                    total -= weight * (b.cg_height - spec.roll_center_height) * roll**2
        if seat:
            s = vehicle.seat
            under = _point_displacement(q, np.array([s.x, s.y, 0.0]))[2]
            total += (s.damping if rate else s.stiffness) * (q["seat"] - under) ** 2
        return 0.5 * total

    return masses, quadratic


def _polarise(quadratic, dofs: list[str], rate: bool) -> np.ndarray:
    """Matrix of the quadratic form Q(q) = q^T A q / 2: A_ij = Q(e_i + e_j) - Q(e_i) - Q(e_j)."""
    n = len(dofs)
    unit = [{d: float(i == j) for j, d in enumerate(dofs)} for i in range(n)]
    single = [quadratic(u, rate) for u in unit]
    a = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            both = {d: unit[i][d] + unit[j][d] for d in dofs}
            a[i, j] = quadratic(both, rate) - single[i] - single[j]
    np.fill_diagonal(a, np.array(single) * 2)
    return a


def _reference_matrices(vehicle: Vehicle, dofs: list[str], seat: bool, lateral: bool):
    masses, quadratic = _energies(vehicle, seat, lateral)
    mass = np.diag([masses[d] for d in dofs])
    return mass, _polarise(quadratic, dofs, rate=True), _polarise(quadratic, dofs, rate=False)


def _eigenvalues(mass, damping, stiffness) -> np.ndarray:
    n = len(mass)
    a = np.block(
        [
            [np.zeros((n, n)), np.eye(n)],
            [-np.linalg.solve(mass, stiffness), -np.linalg.solve(mass, damping)],
        ]
    )
    values = np.linalg.eigvals(a)
    return values[values.imag > 0]


def _frequencies_and_ratios(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    order = np.argsort(np.abs(values))
    values = values[order]
    return np.abs(values) / (2 * np.pi), -values.real / np.abs(values)


def _model_frequencies_and_ratios(model) -> tuple[np.ndarray, np.ndarray]:
    found = modes(model)
    return (
        np.array([m.natural_frequency_hz for m in found]),
        np.array([m.damping_ratio for m in found]),
    )


# 1e-6 relative, the tolerance; both routes are exact linear algebra on the same
# numbers, so agreement is at round-off (about 1e-12) in practice.
RTOL = 1e-6


@pytest.mark.parametrize(
    ("name", "seat", "lateral"),
    [("full7", False, False), ("full8", True, False), ("full14", True, True)],
)
def test_full_car_matrices_match_energy_derivation(asymmetric_vehicle, name, seat, lateral):
    vehicle = asymmetric_vehicle
    if lateral:  # every damping term in play, the tyres' lateral (slip) damping too
        vehicle = replace_corners(vehicle, tire_lateral_damping=2500.0)
    model = models.build(vehicle, name)
    mass, damping, stiffness = _reference_matrices(vehicle, model.dofs, seat, lateral)
    # rtol: round-off; atol ~1e-11 of each matrix's largest entry (M 2e3 kg, C 1e4 N s/m, K
    # 1e6 N/m), for the entries the polarisation's differences cancel to zero
    np.testing.assert_allclose(model.mass_matrix, mass, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(model.damping_matrix, damping, rtol=1e-12, atol=1e-7)
    np.testing.assert_allclose(model.stiffness_matrix, stiffness, rtol=1e-12, atol=1e-5)
    f_ref, z_ref = _frequencies_and_ratios(_eigenvalues(mass, damping, stiffness))
    f, z = _model_frequencies_and_ratios(model)
    np.testing.assert_allclose(f, f_ref, rtol=RTOL)
    np.testing.assert_allclose(z, z_ref, rtol=RTOL)


def test_half_car_matches_energy_derivation(asymmetric_vehicle):
    v = asymmetric_vehicle
    b = v.body
    model = models.half_car(v)

    def axle(name, attribute):
        return sum(getattr(v.corners[f"{name}_{side}"], attribute) for side in ("left", "right"))

    dofs = ["heave", "pitch", "front_wheel", "rear_wheel"]
    mass = np.diag(
        [b.mass, b.pitch_inertia, axle("front", "unsprung_mass"), axle("rear", "unsprung_mass")]
    )

    def quadratic(q, rate):
        total = 0.0
        for name, x in (("front", b.cg_to_front_axle), ("rear", -b.cg_to_rear_axle)):
            top = _point_displacement(q, np.array([x, 0.0, 0.0]))[2]
            suspension = axle(name, "damping" if rate else "spring_stiffness")
            tire = axle(name, "tire_damping" if rate else "tire_stiffness")
            total += suspension * (top - q[f"{name}_wheel"]) ** 2 + tire * q[f"{name}_wheel"] ** 2
        return 0.5 * total

    damping = _polarise(quadratic, dofs, rate=True)
    stiffness = _polarise(quadratic, dofs, rate=False)
    assert model.dofs == dofs
    f_ref, z_ref = _frequencies_and_ratios(_eigenvalues(mass, damping, stiffness))
    f, z = _model_frequencies_and_ratios(model)
    np.testing.assert_allclose(f, f_ref, rtol=RTOL)
    np.testing.assert_allclose(z, z_ref, rtol=RTOL)


def _quarter_roots(ms, mu, ks, cs, kt, ct) -> np.ndarray:
    """Roots of det(M s^2 + C s + K) for the 2-DOF quarter car, by polynomial algebra."""
    body = [ms, cs, ks]
    wheel = [mu, cs + ct, ks + kt]
    coupling = [cs, ks]
    characteristic = np.polysub(np.polymul(body, wheel), np.polymul(coupling, coupling))
    roots = np.roots(characteristic)
    return roots[roots.imag > 0]


def test_quarter_car_closed_form(asymmetric_vehicle):
    for corner in CORNERS:
        spec = asymmetric_vehicle.corners[corner]
        model = models.quarter_car(asymmetric_vehicle, corner)
        ms = models.corner_masses(asymmetric_vehicle)[corner]
        assert model.sprung_mass == pytest.approx(ms, rel=1e-15)
        roots = _quarter_roots(
            ms,
            spec.unsprung_mass,
            spec.spring_stiffness,
            spec.damping,
            spec.tire_stiffness,
            spec.tire_damping,
        )
        f_ref, z_ref = _frequencies_and_ratios(roots)
        f, z = _model_frequencies_and_ratios(model)
        np.testing.assert_allclose(f, f_ref, rtol=RTOL)
        np.testing.assert_allclose(z, z_ref, rtol=RTOL)


def test_quarter_car_undamped_closed_form(wu2020):
    """Undamped: m_s m_u w^4 - (k_s m_u + (k_s + k_t) m_s) w^2 + k_s k_t = 0."""
    spec = wu2020.corners["front_left"]
    model = models.quarter_car(wu2020, "front_left", sprung_mass=300.0)
    ms, mu, ks, kt = 300.0, spec.unsprung_mass, spec.spring_stiffness, spec.tire_stiffness
    a, b_, c = ms * mu, -(ks * mu + (ks + kt) * ms), ks * kt
    w2 = np.sort(np.roots([a, b_, c]).real)
    frequencies, _ = normal_modes(model)
    np.testing.assert_allclose(frequencies, np.sqrt(w2) / (2 * np.pi), rtol=1e-12)


def _symmetric_vehicle() -> Vehicle:
    corner = Corner(
        unsprung_mass=40.0,
        spring_stiffness=25e3,
        damping=1500.0,
        tire_stiffness=2e5,
        tire_damping=50.0,
    )
    body = Body(
        mass=1200.0,
        roll_inertia=500.0,
        pitch_inertia=2000.0,
        yaw_inertia=2500.0,
        cg_to_front_axle=1.3,
        cg_to_rear_axle=1.3,
        cg_to_left_wheels=0.75,
        cg_to_right_wheels=0.75,
        cg_height=0.5,
    )
    return Vehicle(name="symmetric", body=body, corners=dict.fromkeys(CORNERS, corner))


def test_symmetric_car_modes_are_quarter_cars():
    """a = b, equal corners: heave, pitch and roll are quarter cars of masses m/4,
    I_y/(4a^2), I_x/(4(t/2)^2); the warp mode is the wheel on a fixed body."""
    v = _symmetric_vehicle()
    b, spec = v.body, v.corners["front_left"]
    a, half_track = b.cg_to_front_axle, b.cg_to_left_wheels
    expected = []
    for equivalent in (
        b.mass / 4,
        b.pitch_inertia / (4 * a**2),
        b.roll_inertia / (4 * half_track**2),
    ):
        expected.extend(
            _quarter_roots(
                equivalent,
                spec.unsprung_mass,
                spec.spring_stiffness,
                spec.damping,
                spec.tire_stiffness,
                spec.tire_damping,
            )
        )
    warp = np.roots(
        [
            spec.unsprung_mass,
            spec.damping + spec.tire_damping,
            spec.spring_stiffness + spec.tire_stiffness,
        ]
    )
    expected.extend(warp[warp.imag > 0])
    f_ref, z_ref = _frequencies_and_ratios(np.array(expected))
    f, z = _model_frequencies_and_ratios(models.full7(v))
    np.testing.assert_allclose(f, f_ref, rtol=RTOL)
    np.testing.assert_allclose(z, z_ref, rtol=RTOL)


# ---------------------------------------------------------------------------------------------
# Identities


@pytest.mark.parametrize("name", models.MODEL_NAMES)
def test_matrices_symmetric_and_stiffness_positive_definite(asymmetric_vehicle, name):
    model = models.build(asymmetric_vehicle, name)
    for matrix in (model.mass_matrix, model.damping_matrix, model.stiffness_matrix):
        np.testing.assert_array_equal(matrix, matrix.T)
    assert np.linalg.eigvalsh(model.stiffness_matrix).min() > 0
    assert np.linalg.eigvalsh(model.mass_matrix).min() > 0
    assert (
        np.linalg.eigvalsh(model.damping_matrix).min() > -1e-9 * np.abs(model.damping_matrix).max()
    )
    # Stable: every pole in the open left half-plane.
    assert np.linalg.eigvals(model.state_space().A).real.max() < 0


def test_corner_masses_sum_to_body_mass(asymmetric_vehicle):
    masses = models.corner_masses(asymmetric_vehicle)
    assert sum(masses.values()) == pytest.approx(asymmetric_vehicle.body.mass, rel=1e-14)


def test_corner_masses_of_paper_car(wu2020):
    """Eqs. 25-28 with l_f = 1.1 < l_r = 1.5 put the larger mass at the front (erratum 1)."""
    masses = models.corner_masses(wu2020)
    assert masses["front_left"] == pytest.approx(1182 * 1.5 / 2.6 / 2, rel=1e-14)
    assert masses["rear_right"] == pytest.approx(1182 * 1.1 / 2.6 / 2, rel=1e-14)


@pytest.mark.parametrize("name", models.MODEL_NAMES)
def test_static_tire_loads_carry_the_weight(asymmetric_vehicle, name):
    model = models.build(asymmetric_vehicle, name)
    v = asymmetric_vehicle
    if name == "quarter":
        carried = model.sprung_mass + v.corners["front_left"].unsprung_mass
    else:
        carried = v.body.mass + sum(v.corners[c].unsprung_mass for c in CORNERS)
        if "seat" in model.dofs:
            carried += v.seat.mass
    total = sum(model.static_tire_loads.values())
    assert total == pytest.approx(carried * models.GRAVITY, rel=1e-12)


def test_static_loads_follow_lever_rule_without_seat(asymmetric_vehicle):
    """With no seat, each axle carries m_c * (other lever) / wheelbase + its unsprung mass."""
    model = models.full7(asymmetric_vehicle)
    b, v = asymmetric_vehicle.body, asymmetric_vehicle
    front = sum(model.static_tire_loads[c] for c in ("front_left", "front_right"))
    expected = (
        b.mass * b.cg_to_rear_axle / v.wheelbase
        + v.corners["front_left"].unsprung_mass
        + v.corners["front_right"].unsprung_mass
    )
    assert front == pytest.approx(expected * models.GRAVITY, rel=1e-12)


@pytest.mark.parametrize("heights", [(0.1, 0.12), (0.0, 0.3), (-0.05, 0.12)])
def test_full14_lateral_force_is_carried_to_the_ground_in_moment_balance(
    asymmetric_vehicle, monkeypatch, heights
):
    """A steady lateral force F at the CG: the tyres' vertical loads carry its moment F h_cg
    about the ground, whatever the roll-centre heights (geometric load transfer through the
    links plus elastic transfer through the springs; Gillespie, Fundamentals of Vehicle
    Dynamics, Ch. 7), and the tyres' lateral forces sum to -F with no yaw moment about the
    CG's lever-rule point. Gravity off, so that the weight's overturning adds no moment.
    Without the links' jacking part the tyres carried F (h_cg - h_rc) only."""
    monkeypatch.setattr(models, "GRAVITY", 0.0)
    front, rear = heights
    v = asymmetric_vehicle
    corners = {
        c: dataclasses.replace(spec, roll_center_height=front if c.startswith("front") else rear)
        for c, spec in v.corners.items()
    }
    v = dataclasses.replace(v, corners=corners)
    model = models.full14(v)
    force = np.zeros(model.n_dofs)
    force[model.dofs.index("lateral")] = 1000.0
    q = dict(zip(model.dofs, np.linalg.solve(model.stiffness_matrix, force), strict=True))
    vertical = {c: -v.corners[c].tire_stiffness * q[f"{c}_wheel"] for c in CORNERS}
    lateral = {c: -v.corners[c].tire_lateral_stiffness * q[f"{c}_wheel_lateral"] for c in CORNERS}
    position = {c: v.corner_position(c) for c in CORNERS}
    # one linear solve of 1e3 N through K: round-off, 1e-9 (N, N m)
    assert sum(vertical.values()) == pytest.approx(0.0, abs=1e-9)
    roll_moment = sum(vertical[c] * position[c][1] for c in CORNERS)
    assert roll_moment == pytest.approx(1000.0 * v.body.cg_height, rel=1e-9)
    assert sum(vertical[c] * position[c][0] for c in CORNERS) == pytest.approx(0.0, abs=1e-9)
    assert sum(lateral.values()) == pytest.approx(-1000.0, rel=1e-9)
    assert sum(lateral[c] * position[c][0] for c in CORNERS) == pytest.approx(0.0, abs=1e-9)


def _textbook_roll_under_lateral_acceleration(vehicle, acceleration):
    """Body roll [rad] and each axle's load transfer [N] (left tyre's gain; geometric, elastic
    and total) under a steady lateral acceleration [m/s^2] of a left-right symmetric car,
    from the roll-axis free bodies of Gillespie (Fundamentals of Vehicle Dynamics, Ch. 8) and
    Milliken (Race Car Vehicle Dynamics, Ch. 18), with each axle's tyres in series:

    - the axles take the lateral force F = m a_y by yaw balance, F b/L front and F a/L rear,
      at their roll centres: geometric transfer F_i h_i / T, which rolls the tyres only;
    - the body rolls about the roll axis, h1 = h_cg - (b h_f + a h_r) / L above the CG:
      F h1 + m g h1 phi = sum K_s,i (phi - phi_t,i), K_s = k_s T^2 / 2 per axle;
    - each axle's tyres roll by phi_t,i = (F_i h_i + K_s,i (phi - phi_t,i)) / K_t,i, K_t =
      k_t T^2 / 2; the elastic transfer is K_s,i (phi - phi_t,i) / T.

    Magnitudes in the direction of the lean (the car leans away from the force's side)."""
    b, width = vehicle.body, vehicle.track_width
    front, rear = vehicle.corners["front_left"], vehicle.corners["rear_left"]
    levers = {"front": b.cg_to_rear_axle / vehicle.wheelbase}
    levers["rear"] = 1.0 - levers["front"]
    heights = {"front": front.roll_center_height, "rear": rear.roll_center_height}
    springs = {"front": front.spring_stiffness, "rear": rear.spring_stiffness}
    tyres = {"front": front.tire_stiffness, "rear": rear.tire_stiffness}
    axis = levers["front"] * heights["front"] + levers["rear"] * heights["rear"]
    h1 = b.cg_height - axis
    force, weight = b.mass * acceleration, b.mass * GRAVITY
    # unknowns [phi, phi_t front, phi_t rear]
    ks = {axle: k * width**2 / 2 for axle, k in springs.items()}
    kt = {axle: k * width**2 / 2 for axle, k in tyres.items()}
    system = np.array(
        [
            [ks["front"] + ks["rear"] - weight * h1, -ks["front"], -ks["rear"]],
            [-ks["front"], ks["front"] + kt["front"], 0.0],
            [-ks["rear"], 0.0, ks["rear"] + kt["rear"]],
        ]
    )
    shares = {axle: force * levers[axle] for axle in levers}
    rhs = [force * h1, shares["front"] * heights["front"], shares["rear"] * heights["rear"]]
    roll, *tyre_roll = np.linalg.solve(system, rhs)
    transfer = {}
    for axle, phi_t in zip(("front", "rear"), tyre_roll, strict=True):
        transfer[axle] = {
            "geometric": shares[axle] * heights[axle] / width,
            "elastic": ks[axle] * (roll - phi_t) / width,
            "total": kt[axle] * phi_t / width,
        }
    return roll, transfer


@pytest.mark.parametrize("heights", [(0.10, 0.12), (-0.05, 0.25)])
def test_full14_roll_gradient_and_load_transfer_split_are_the_textbooks(wu2020, heights):
    """0.5 g steady lateral acceleration on every mass (d'Alembert; the wheels' lateral DOFs
    are their contact patches, so their own inertia moves no load) of wu2020 with the given
    front and rear roll-centre heights: the body's roll and each axle's geometric (jacking)
    and elastic (spring) load transfer are those of the textbook roll-axis free bodies with
    the tyres in series and the weight's overturning moment m g h1 phi
    (:func:`_textbook_roll_under_lateral_acceleration`), which share nothing with the
    model's swing-arm kinematics and need no lateral stiffness: the links' forces pass through
    the roll centres. wu2020: 7.6 deg/g; 6.7 without the overturning moment, the front's
    geometric part reversed with a roll centre below the ground."""
    front, rear = heights
    v = wu2020.replace(
        corners={
            c: dataclasses.replace(
                spec, roll_center_height=front if c.startswith("front") else rear
            )
            for c, spec in wu2020.corners.items()
        }
    )
    acceleration = 0.5 * GRAVITY
    model = models.full14(v)
    rigid_lateral = np.array(
        [float(d == "lateral" or d.endswith("_wheel_lateral")) for d in model.dofs]
    )
    load = model.mass_matrix @ rigid_lateral * acceleration
    q = dict(zip(model.dofs, np.linalg.solve(model.stiffness_matrix, load), strict=True))
    roll, transfer = _textbook_roll_under_lateral_acceleration(v, acceleration)
    # Both routes are exact linear algebra on the same numbers: round-off, 1e-9 relative.
    assert -q["roll"] == pytest.approx(roll, rel=1e-9)  # a force to the left: left side down
    for axle in ("front", "rear"):
        left, right = f"{axle}_left", f"{axle}_right"
        spring = {}
        for c in (left, right):
            x, y = v.corner_position(c)
            travel = q["heave"] + y * q["roll"] - x * q["pitch"] - q[f"{c}_wheel"]
            spring[c] = -v.corners[c].spring_stiffness * travel  # compression
        tyre = {c: -v.corners[c].tire_stiffness * q[f"{c}_wheel"] for c in (left, right)}
        elastic = (spring[left] - spring[right]) / 2
        total = (tyre[left] - tyre[right]) / 2
        expected = transfer[axle]
        scale = abs(expected["total"])  # the geometric part is near 0 N for h_rc near 0
        assert total == pytest.approx(expected["total"], rel=1e-9)
        assert elastic == pytest.approx(expected["elastic"], rel=1e-9)
        assert total - elastic == pytest.approx(expected["geometric"], abs=1e-9 * scale)


@pytest.mark.parametrize(
    ("heights", "tire"), [((0.10, 0.12), 2.0e5), ((-0.05, 0.25), 2.0e5), ((0.10, 0.12), 1e9)]
)
def test_full14_is_statically_unstable_exactly_beyond_the_roll_stiffness(wu2020, heights, tire):
    """The body's weight overturns it when m g (h_cg - h_ra) exceeds the roll stiffness of the
    springs in series with the tyres, sum over the axles of K_s K_t / (K_s + K_t), K = k T^2 / 2
    (h_ra = (b h_f + a h_r) / L, the roll axis under the CG; Gillespie Ch. 8, Milliken
    Ch. 18): a CG 0.1 % below that height leaves K positive definite, 0.1 % above makes it
    indefinite, whatever the lateral links and tyres (a body rolling on the springs and tyres
    with its roll centres kept still strains neither; their stiffness only sets how the body
    shifts). The limit is at h_cg = 3.9 m for wu2020 (4.3 m on rigid tyres)."""
    front, rear = heights
    v = wu2020.replace(
        corners={
            c: dataclasses.replace(
                spec,
                roll_center_height=front if c.startswith("front") else rear,
                tire_stiffness=tire,
            )
            for c, spec in wu2020.corners.items()
        }
    )
    b, width = v.body, v.track_width
    axis = (b.cg_to_rear_axle * front + b.cg_to_front_axle * rear) / v.wheelbase
    stiffness = 0.0
    for axle in ("front", "rear"):
        spec = v.corners[f"{axle}_left"]
        k_s, k_t = spec.spring_stiffness * width**2 / 2, spec.tire_stiffness * width**2 / 2
        stiffness += k_s * k_t / (k_s + k_t)
    limit = axis + stiffness / (b.mass * GRAVITY)
    lowest = {}
    for factor in (0.999, 1.0, 1.001):
        tall = v.replace(body=dataclasses.replace(b, cg_height=limit * factor))
        model = models.full14(tall)
        lowest[factor] = scipy.linalg.eigvalsh(model.stiffness_matrix, model.mass_matrix)[0]
    # 0.1 % of the overturning stiffness moves the lowest w^2 by about 2.5e-3 1/s^2; at the
    # limit itself it is zero to round-off (about 1e-16 of the largest, 3e7 1/s^2 on 1e9 N/m
    # tyres: 1e-9), so 1e-6 places the limit within 4e-7 of the formula's.
    assert lowest[0.999] > 0 > lowest[1.001]
    assert abs(lowest[1.0]) < 1e-6


def test_full14_roll_couples_lateral_below_cg(wu2020):
    """With roll centres below the CG (erratum 4) body roll moves the lateral links."""
    model = models.full14(wu2020)
    roll, lateral = model.dofs.index("roll"), model.dofs.index("lateral")
    assert model.stiffness_matrix[roll, lateral] != 0.0
    assert "front_left_road_lateral" in model.road_inputs
    assert len(model.dofs) == 14


def test_state_space_outputs_are_consistent(wu2020):
    """Channel maps checked against the matrices: the tyre-force channel is k_t (u - z_w) +
    c_t (u' - z_w') and accelerations follow M q'' = -K q - C q' + K_u u + C_u u'. With tyre
    damping (the preset has none, which had left the c_t term unchecked: its sign flipped
    passed)."""
    wu2020 = replace_corners(wu2020, tire_damping=300.0)
    model = models.full8(wu2020)
    ss = model.state_space(actuators=True)
    rng = np.random.default_rng(0)
    x, u = rng.normal(size=ss.A.shape[0]), rng.normal(size=ss.B.shape[1])
    y = dict(zip(ss.outputs, ss.C @ x + ss.D @ u, strict=True))
    n, m = model.n_dofs, len(model.road_inputs)
    q, qd = x[:n], x[n:]
    road, road_rate, force = u[:m], u[m : 2 * m], u[2 * m :]
    qdd = np.linalg.solve(
        model.mass_matrix,
        -model.stiffness_matrix @ q
        - model.damping_matrix @ qd
        + model.input_stiffness_matrix @ road
        + model.input_damping_matrix @ road_rate
        + model.actuator_matrix @ force,
    )
    # one solve each way (1e-10) and sums of products (1e-12): round-off
    np.testing.assert_allclose((ss.A @ x + ss.B @ u)[n:], qdd, rtol=1e-10)
    dof = {d: i for i, d in enumerate(model.dofs)}
    spec = wu2020.corners["rear_right"]
    wheel = dof["rear_right_wheel"]
    expected_tire = spec.tire_stiffness * (road[3] - q[wheel]) + spec.tire_damping * (
        road_rate[3] - qd[wheel]
    )
    assert y["rear_right_tire_force"] == pytest.approx(expected_tire, rel=1e-12)
    x_rr, y_rr = wu2020.corner_position("rear_right")
    body_point = qdd[dof["heave"]] + y_rr * qdd[dof["roll"]] - x_rr * qdd[dof["pitch"]]
    assert y["rear_right_body_acc"] == pytest.approx(body_point, rel=1e-10)
    assert y["seat_acc"] == pytest.approx(qdd[dof["seat"]], rel=1e-10)
    travel = q[dof["heave"]] + y_rr * q[dof["roll"]] - x_rr * q[dof["pitch"]] - q[wheel]
    assert y["rear_right_travel"] == pytest.approx(travel, rel=1e-12)


def test_actuator_pushes_body_up_and_wheel_down(wu2020):
    model = models.quarter_car(wu2020, "front_left")
    column = model.actuator_matrix[:, 0]
    assert column[model.dofs.index("heave")] == 1.0
    assert column[model.dofs.index("front_left_wheel")] == -1.0


def test_to_control_matches_state_space(wu2020):
    control = pytest.importorskip("control")
    model = models.full8(wu2020)
    system = model.to_control()
    ss = model.state_space()
    np.testing.assert_array_equal(system.A, ss.A)
    np.testing.assert_array_equal(system.D, ss.D)
    # python-control's own pole computation agrees with ridecast's modal analysis.
    poles = control.poles(system)
    poles = poles[poles.imag > 0]
    f_ref, _ = _frequencies_and_ratios(poles)
    f, _ = _model_frequencies_and_ratios(model)
    np.testing.assert_allclose(f, f_ref, rtol=RTOL)


def test_wheel_input_weights(wu2020):
    half = models.half_car(wu2020)
    np.testing.assert_array_equal(half.wheel_input_weights, [[0.5, 0.5, 0, 0], [0, 0, 0.5, 0.5]])
    quarter = models.quarter_car(wu2020, "rear_left")
    np.testing.assert_array_equal(quarter.wheel_input_weights, [[0, 0, 1, 0]])
    full = models.full14(wu2020)
    assert full.wheel_input_weights.shape == (8, 4)


def test_model_errors(wu2020):
    from ridecast.errors import InputError

    no_seat = wu2020.replace(seat=None)
    with pytest.raises(InputError, match=r"no \[seat\]"):
        models.full8(no_seat)
    with pytest.raises(InputError, match=r"model 'full9'"):
        models.build(wu2020, "full9")
    with pytest.raises(InputError, match=r"corner 'front'"):
        models.quarter_car(wu2020, "front")
    with pytest.raises(InputError, match=r"sprung_mass = -1"):
        models.quarter_car(wu2020, sprung_mass=-1.0)
    assert models.full14(no_seat).n_dofs == 13


@pytest.mark.parametrize("name", ["quarter", "half", "full7", "full8", "full14"])
def test_builders_refuse_a_preset_name_for_the_vehicle(name):
    """``load_vehicle`` takes a preset's name, the builders a Vehicle: a name given to them
    is an InputError that says how to load it (it was an AttributeError on ``str.body``)."""
    from ridecast.errors import InputError

    with pytest.raises(InputError, match=r"a str \('wu2020'\) is not a ridecast Vehicle"):
        models.build("wu2020", name)


def test_response_is_linear_in_parameters_scaling():
    """Scaling every mass, stiffness and damping by the same factor leaves the poles alone."""
    v = random_vehicle(7)
    f, z = _model_frequencies_and_ratios(models.full8(v))
    factor = 3.0
    body = dataclasses.replace(
        v.body,
        mass=v.body.mass * factor,
        roll_inertia=v.body.roll_inertia * factor,
        pitch_inertia=v.body.pitch_inertia * factor,
        yaw_inertia=v.body.yaw_inertia * factor,
    )
    corners = {
        c: dataclasses.replace(
            s,
            unsprung_mass=s.unsprung_mass * factor,
            spring_stiffness=s.spring_stiffness * factor,
            damping=s.damping * factor,
            tire_stiffness=s.tire_stiffness * factor,
            tire_damping=s.tire_damping * factor,
        )
        for c, s in v.corners.items()
    }
    seat = dataclasses.replace(
        v.seat,
        mass=v.seat.mass * factor,
        stiffness=v.seat.stiffness * factor,
        damping=v.seat.damping * factor,
    )
    scaled = v.replace(body=body, corners=corners, seat=seat)
    f2, z2 = _model_frequencies_and_ratios(models.full8(scaled))
    # eigenvalues of the same A, the matrices scaled: round-off
    np.testing.assert_allclose(f2, f, rtol=1e-10)
    np.testing.assert_allclose(z2, z, rtol=1e-10)


def test_normal_modes_match_generalised_eigenproblem(wu2020):
    model = models.full8(wu2020)
    frequencies, shapes = normal_modes(model)
    w2 = (2 * np.pi * frequencies) ** 2
    residual = model.stiffness_matrix @ shapes - model.mass_matrix @ shapes * w2
    # eigh's residual and M-orthonormality: round-off relative to |K| and to 1
    assert np.abs(residual).max() < 1e-8 * np.abs(model.stiffness_matrix).max()
    np.testing.assert_allclose(
        shapes.T @ model.mass_matrix @ shapes, np.eye(model.n_dofs), atol=1e-10
    )
    assert scipy.linalg.issymmetric(model.stiffness_matrix)


# Property: any positive masses, stiffnesses and dampings give a stable quarter car, and
# its body mode lies below the undamped frequency of the spring on the sprung mass alone
# (the tyre in series softens it).


@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    sprung=st.floats(50, 2000),
    unsprung=st.floats(5, 200),
    spring=st.floats(1e3, 2e5),
    damper=st.floats(1.0, 2e4),
    tire=st.floats(2e4, 1e6),
)
def test_quarter_car_always_stable(sprung, unsprung, spring, damper, tire):
    from ridecast.vehicle import load_vehicle

    vehicle = replace_corners(
        load_vehicle("wu2020"),
        unsprung_mass=unsprung,
        spring_stiffness=spring,
        damping=damper,
        tire_stiffness=tire,
    )
    model = models.quarter_car(vehicle, sprung_mass=sprung)
    assert np.linalg.eigvals(model.state_space().A).real.max() < 0
    lowest, _ = normal_modes(model)
    assert lowest[0] < np.sqrt(spring / sprung) / (2 * np.pi)


def test_full14_roll_mode_is_the_textbook_roll_axis_mode(wu2020):
    # Rigid tyres and lateral links: the body rolls about its roll axis at height h_rc, so
    # its undamped roll frequency is the textbook sqrt((K_phi - m g h') / (I_x + m h'^2)) / 2 pi
    # with K_phi = sum k_s y_i^2 and h' = h_cg - h_rc (Gillespie, Fundamentals of Vehicle
    # Dynamics, Ch. 8: the roll axis model), the weight's overturning moment included.
    # Agreement 1e-3: the 1e9-1e10 N/m "rigid" tyres and links leave ~1e-5.
    stiff = replace_corners(
        wu2020,
        roll_center_height=0.1,
        tire_stiffness=1e9,
        suspension_lateral_stiffness=1e10,
        tire_lateral_stiffness=1e10,
    )
    b = stiff.body
    roll_stiffness = sum(
        stiff.corners[c].spring_stiffness * stiff.corner_position(c)[1] ** 2 for c in CORNERS
    )
    lever = b.cg_height - 0.1
    expected = np.sqrt(
        (roll_stiffness - b.mass * models.GRAVITY * lever) / (b.roll_inertia + b.mass * lever**2)
    ) / (2 * np.pi)
    found = [m for m in modes(models.full_car(stiff, lateral=True)) if m.dominant_dof == "roll"]
    assert len(found) == 1
    assert found[0].undamped_frequency_hz == pytest.approx(expected, rel=1e-3)
    # Without the overturning term it would be 5 % higher: the test tells them apart.
    assert (
        np.sqrt(roll_stiffness / (b.roll_inertia + b.mass * lever**2)) / (2 * np.pi)
        > 1.04 * expected
    )


def test_tire_lateral_damping_damps_lateral_and_yaw_and_enters_the_force(wu2020):
    # A rolling tyre's slip resists sideways motion like a damper of ~C_alpha / v (60 kN/rad
    # at 20 m/s: 3 kN s/m). Without it full14's lateral and yaw modes keep only the
    # linkages' damping (4 % and 3 %); with it, about 21 % and 32 %. The lateral tyre
    # force is k (y_r - y_w) + c (y_r' - y_w').
    def ratio(vehicle, dof):
        return next(m for m in modes(models.full14(vehicle)) if m.dominant_dof == dof)

    damped = replace_corners(wu2020, tire_lateral_damping=3000.0)
    for dof in ("lateral", "yaw"):
        assert ratio(wu2020, dof).damping_ratio < 0.05
        assert ratio(damped, dof).damping_ratio > 0.15
    ss = models.full14(damped).state_space()
    row = ss.outputs.index("front_left_tire_lateral_force")
    assert ss.C[row, ss.states.index("front_left_wheel_lateral_velocity")] == -3000.0
    assert ss.D[row, ss.inputs.index("front_left_road_lateral_velocity")] == 3000.0


def test_frequency_warnings_name_a_unit_slip(wu2020):
    # The presets' corners bounce at 1.1-1.3 Hz and hop at ~10 Hz: nothing to say. A tyre of
    # 200 N/m (meant as kN/m) passes every range check of the file but puts the body
    # bounce at sqrt(k_s k_t / (k_s + k_t) / m_c) / 2 pi = 0.12 Hz (front, m_c = 341 kg).
    assert models.frequency_warnings(wu2020) == []
    slip = replace_corners(wu2020, tire_stiffness=200.0)
    warnings = models.frequency_warnings(slip)
    assert len(warnings) == 4 and all("body bounce" in w for w in warnings)
    assert warnings[0].startswith("front_left: body bounce at 0.121 Hz")
    # A spring given in kN/m (25.7): the wheel hop on the tyre alone stays at 11-12 Hz, the
    # body falls to 0.04-0.05 Hz.
    soft = replace_corners(wu2020, spring_stiffness=25.7)
    bounce = [w for w in models.frequency_warnings(soft) if "body bounce" in w]
    assert len(bounce) == 4 and all("body bounce at 0.0" in w for w in bounce)


def test_frequency_warnings_name_a_damper_in_other_units(wu2020):
    # 1.8 N s/m (an 1800 N s/m damper written in kN s/m) on the preset's springs and corner
    # masses: zeta = c / (2 sqrt(k m)) ~ 3e-4, computed here independently; a zero damper is
    # a legitimate undamped study and is not named.
    slip = replace_corners(wu2020, damping=1.8)
    warnings = models.frequency_warnings(slip)
    assert len(warnings) == 4 and all("damping ratio" in w for w in warnings)
    spec = wu2020.corners["front_left"]
    mass = models.corner_masses(wu2020)["front_left"]
    expected = 1.8 / (2 * np.sqrt(spec.spring_stiffness * mass))
    assert warnings[0].startswith(f"front_left: damping ratio {expected:.3g},")
    assert models.frequency_warnings(replace_corners(wu2020, damping=0.0)) == []


def test_cli_says_frequency_warnings(tmp_path, capsys, wu2020):
    from ridecast.cli import main

    path = tmp_path / "slip.toml"
    path.write_text(replace_corners(wu2020, tire_stiffness=200.0).to_toml())
    assert main(["modes", "--vehicle", str(path)]) == 0
    assert "ridecast modes: warning: front_left: body bounce at 0.121 Hz" in capsys.readouterr().err


def test_a_statically_unstable_car_is_said_by_the_cli(tmp_path, capsys, wu2020):
    # cg_height 5 m: the weight's overturning moment m g (h_cg - h_ra) beats the springs'
    # roll stiffness, K is indefinite. modes still lists the roots (the diagnosis), simulate
    # still runs, but both now say why the numbers grow without bound.
    from ridecast.cli import main
    from ridecast.modal import static_instability

    tall = wu2020.replace(body=dataclasses.replace(wu2020.body, cg_height=5.0))
    assert static_instability(models.full14(wu2020)) is None
    text = static_instability(models.full14(tall))
    # The body rolls over about the low roll axis: with the CG 5 m up, most of the motion's
    # kinetic energy is the CG's sideways travel.
    assert "statically unstable" in text and "mostly lateral" in text
    assert np.linalg.eigvalsh(models.full14(tall).stiffness_matrix).min() < 0  # the premise
    path = tmp_path / "tall.toml"
    path.write_text(tall.to_toml())
    assert main(["modes", "--vehicle", str(path), "--model", "full14"]) == 0
    assert "ridecast modes: warning: full14: stiffness matrix: not positive" in (
        capsys.readouterr().err
    )
    assert main(["modes", "--vehicle", str(path), "--model", "full8"]) == 0
    assert "warning" not in capsys.readouterr().err  # no overturning term without lateral DOFs


def test_a_singular_stiffness_is_an_input_error(wu2020):
    # Built without validation (a Vehicle made directly), springs of 1e-300 N/m leave the
    # body held by nothing: the static solve used to end in numpy's LinAlgError.
    from ridecast.errors import InputError

    loose = {c: dataclasses.replace(wu2020.corners[c], spring_stiffness=1e-300) for c in CORNERS}
    vehicle = dataclasses.replace(wu2020, corners=loose)
    with pytest.raises(InputError, match="stiffness matrix is singular"):
        models.full8(vehicle)


def test_frequency_warnings_name_inertias_and_a_seat_in_other_units(wu2020):
    # The body's pitch and roll on the corners' ride rates k_r = k_s k_t / (k_s + k_t),
    # uncoupled from heave, computed here independently: wu2020 1.14 / 1.05 Hz, nothing to
    # say. Inertias written in t m^2 (2.13 for 2130 kg m^2) pass every range check of the
    # file (>= 1e-3 kg m^2) but put the pitch at 36 Hz; a cushion in N/mm (30 for 30 kN/m)
    # puts the seat at 0.097 Hz.
    def ride_rate(corner):
        spec = wu2020.corners[corner]
        return (
            spec.spring_stiffness
            * spec.tire_stiffness
            / (spec.spring_stiffness + spec.tire_stiffness)
        )

    pitch_stiffness = sum(ride_rate(c) * wu2020.corner_position(c)[0] ** 2 for c in CORNERS)
    tonnes = wu2020.replace(
        body=dataclasses.replace(
            wu2020.body, roll_inertia=1.02, pitch_inertia=2.13, yaw_inertia=0.615
        )
    )
    expected = np.sqrt(pitch_stiffness / 2.13) / (2 * np.pi)  # 35.98 Hz
    warnings = models.frequency_warnings(tonnes)
    assert [w.split(" at ")[0] for w in warnings] == ["body: pitch", "body: roll"]
    assert warnings[0].startswith(f"body: pitch at {expected:.3g} Hz")
    cushion = wu2020.replace(seat=dataclasses.replace(wu2020.seat, stiffness=30.0))
    seat_hz = np.sqrt(30.0 / wu2020.seat.mass) / (2 * np.pi)  # 0.0975 Hz
    assert models.frequency_warnings(cushion) == [
        f"seat: {seat_hz:.3g} Hz, outside 0.5-20 Hz (cushion 30 N/m, driver 80 kg): are the "
        "units right?"
    ]
