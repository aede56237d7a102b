"""Frequency domain (ridecast.frequency): FRFs against closed forms and python-control; output
spectra against their identities and against Monte Carlo time simulation."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from conftest import replace_corners
from ridecast import models, road
from ridecast.errors import InputError
from ridecast.frequency import (
    frequency_grid,
    frequency_response,
    output_psd,
    output_rms,
    road_frequency_response,
    wheel_input_spectrum,
)
from ridecast.simulate import simulate
from ridecast.vehicle import CORNERS


def test_frf_matches_python_control(wu2020):
    control = pytest.importorskip("control")
    model = models.build(wu2020, "full14")
    ss = model.state_space()
    f = np.array([0.3, 1.2, 4.0, 11.0, 30.0])
    h = frequency_response(model, f)
    # The system evaluated at s = j w (control >= 0.10.0; FrequencyResponseData's arrays
    # were renamed between 0.10.0 and 0.10.2).
    reference = control.ss(ss.A, ss.B, ss.C, ss.D)(2j * np.pi * f, squeeze=False)
    expected = np.moveaxis(reference, -1, 0)  # (n_out, n_in, n_f) -> (n_f, ...)
    # the same (j w I - A)^-1 B by another library: round-off of the complex solve
    assert np.allclose(h, expected, rtol=1e-10, atol=1e-12 * np.abs(expected).max())
    sub = frequency_response(ss, f, outputs=["seat_acc"], inputs=["rear_left_road_velocity"])
    i, j = ss.outputs.index("seat_acc"), ss.inputs.index("rear_left_road_velocity")
    assert np.array_equal(sub[:, 0, 0], h[:, i, j])


def test_quarter_car_road_frf_matches_closed_form(wu2020):
    # Two-mass quarter car with tyre damping:
    #   (-m_s w^2 + k + j w c) Z_s = (k + j w c) Z_u
    #   (-m_u w^2 + k + j w c + k_t + j w c_t) Z_u - (k + j w c) Z_s = (k_t + j w c_t) Z_r
    # The preset has no tyre damping (c_t = 0), which had left the road-velocity input (its
    # sign in H_u + j w H_u') and the c_t term of the tyre-force channel unchecked: 300 N s/m.
    vehicle = replace_corners(wu2020, tire_damping=300.0)
    model = models.build(vehicle, "quarter", corner="front_left")
    corner = vehicle.corners["front_left"]
    assert corner.tire_damping > 0.0
    m_s, m_u = model.sprung_mass, corner.unsprung_mass
    k, c, k_t, c_t = (
        corner.spring_stiffness,
        corner.damping,
        corner.tire_stiffness,
        corner.tire_damping,
    )
    f = np.geomspace(0.1, 50, 60)
    w = 2 * np.pi * f
    suspension = k + 1j * w * c
    tire = k_t + 1j * w * c_t
    sprung = -m_s * w**2 + suspension
    z_u = tire / (-m_u * w**2 + suspension + tire - suspension**2 / sprung)
    z_s = suspension / sprung * z_u
    h = road_frequency_response(model, f)[:, :, 0]
    # closed form against the assembled model: round-off of the complex solves, 1e-9
    channels = model.channels
    expected = {
        "heave_acc": -(w**2) * z_s,
        "front_left_wheel_acc": -(w**2) * z_u,
        "front_left_travel": z_s - z_u,
        "front_left_tire_force": tire * (1 - z_u),
        "front_left_road": np.ones_like(w),
    }
    for name, value in expected.items():
        assert np.allclose(h[:, channels.index(name)], value, rtol=1e-9, atol=0), name


def test_wheel_input_spectrum_structure():
    f = np.array([0.1, 1.0, 5.0, 40.0, 80.0])
    v, gd0, wheelbase, width = 20.0, 256e-6, 2.6, 1.6
    s = wheel_input_spectrum(f, v, gd0, wheelbase, width)
    n = f / v
    inside = (n >= 0.011) & (n <= 2.83)
    g = np.where(inside, gd0 * (n / 0.1) ** -2 / v, 0.0)  # ISO 8608: G(f) = G_d(f/v) / v
    gamma = road.isotropic_coherence(n, width)
    fl, fr, rl, rr = (CORNERS.index(c) for c in CORNERS)
    # the same formulas evaluated: round-off, 1e-14
    assert np.allclose(s, np.conj(np.swapaxes(s, 1, 2)), rtol=1e-14, atol=0)  # Hermitian
    for i in range(4):
        assert np.allclose(s[:, i, i].real, g, rtol=1e-14, atol=0)
    assert np.allclose(s[:, fl, fr], gamma * g, rtol=1e-14, atol=0)
    delay = np.exp(-2j * np.pi * f * wheelbase / v)  # rear = front delayed by L / v
    assert np.allclose(s[:, rl, fl], g * delay, rtol=1e-14, atol=0)
    assert np.allclose(s[:, rr, fl], gamma * g * delay, rtol=1e-14, atol=0)
    assert np.allclose(s[:, rr, rl], gamma * g, rtol=1e-14, atol=0)
    independent = wheel_input_spectrum(f, v, gd0, wheelbase, width, correlation="independent")
    assert np.all(independent[:, fl, fr] == 0)
    with pytest.raises(InputError, match="correlation"):
        wheel_input_spectrum(f, v, gd0, wheelbase, width, correlation="partial")


def test_road_channel_rms_is_the_band_variance(wu2020):
    # C_road = u, so its RMS is the integral of G_d over the band (ISO 8608, closed form).
    model = models.build(wu2020, "full8")
    rms = output_rms(model, "C", 20.0, channels=["front_left_road"])["front_left_road"]
    # Simpson's rule on the default grid of a power law: measured 3e-12; 1e-9
    assert rms == pytest.approx(np.sqrt(road.band_variance("C")), rel=1e-9)


def test_rms_grid_is_converged(wu2020):
    model = models.build(wu2020, "full14")
    coarse = output_rms(model, "C", 25.0, lateral="A")
    fine = output_rms(model, "C", 25.0, lateral="A", points_per_decade=1600)
    # Default 400 points per decade: Simpson's error (h^4) is below 1e-6 relative.
    assert max(abs(coarse[k] / fine[k] - 1) for k in coarse) < 1e-6
    f = frequency_grid(25.0)
    assert f[0] == pytest.approx(0.011 * 25) and f[-1] == pytest.approx(2.83 * 25)


def test_independent_tracks_psd_is_a_sum_of_wheel_terms(wu2020):
    # With gamma = 0 and wheelbase delay, only the left-track pair (front/rear) interferes:
    # S_y = G (|H_FL|^2 + |H_RL|^2 + 2 Re(H_FL H_RL^* e^{+j w L / v})) + (same for right).
    model = models.build(wu2020, "full8")
    f, v = np.geomspace(0.3, 50, 40), 15.0
    psd = output_psd(model, "C", v, f, correlation="independent")["pitch_acc"]
    h = road_frequency_response(model, f, channels=["pitch_acc"])[:, 0, :4]
    g = road.iso8608_psd(f / v, "C") / v * (f / v <= 2.83)  # the generator's band
    phase = np.exp(2j * np.pi * f * wu2020.wheelbase / v)
    total = 0
    for front, rear in ((0, 2), (1, 3)):
        total = total + g * (
            abs(h[:, front]) ** 2
            + abs(h[:, rear]) ** 2
            + 2 * np.real(h[:, front] * np.conj(h[:, rear]) * phase)
        )
    assert np.allclose(psd, total, rtol=1e-12, atol=0)  # the same sums reordered: round-off


@pytest.mark.parametrize(
    ("name", "lateral", "channels"),
    [
        (
            "full8",
            None,
            [
                "heave_acc",
                "pitch_acc",
                "roll_acc",
                "seat_acc",
                "front_left_wheel_acc",
                "rear_right_tire_force",
                "front_right_travel",
            ],
        ),
        (
            "full14",
            "A",
            [
                "heave_acc",
                "lateral_acc",
                "yaw_acc",
                "seat_acc",
                "rear_left_tire_lateral_force",
                "front_left_tire_force",
            ],
        ),
    ],
)
def test_time_domain_rms_agrees_with_frequency_domain(wu2020, name, lateral, channels):
    # Monte Carlo: 8 isotropic class C roads (harmonic generator, band 0.011-2.83 cycles/m,
    # track width = the car's), 25 s kept after a 5 s start-up transient, at 20 m/s with
    # v dt = dx so the wheel inputs are the profile samples.
    model = models.build(wu2020, name)
    speed, dt, duration, count = 20.0, 1e-3, 30.0, 8
    profiles = road.iso8608_profiles(
        "C",
        speed * duration + wu2020.wheelbase + speed * dt,
        speed * dt,
        realizations=count,
        track_width=wu2020.track_width,
        seed=2024,
        lateral_class=lateral,
    )
    response = simulate(
        model, road.wheel_inputs(profiles, wu2020, speed, duration, dt), channels=channels
    )
    expected = output_rms(model, "C", speed, lateral=lateral, channels=channels)
    kept = response.time >= 5.0
    for channel in channels:
        mean_square = np.mean(response[channel][:, kept] ** 2, axis=1)  # one per realisation
        estimate = mean_square.mean()
        # Scatter of the Monte Carlo mean square: its standard error from the 8 realisations
        # (measured 0.4-4 % here); allow 4 standard errors (Student t, 7 dof: a false alarm
        # 5e-3 per check; the seeds are fixed, measured |z| <= 2.7 for full8). The check
        # has teeth: a wheelbase delay of the wrong sign gives z = 4.1 (pitch) and 6.0
        # (roll), a squared coherence 4.1 (pitch), -5.0 (roll) and 7.2 (seat).
        standard_error = mean_square.std(ddof=1) / np.sqrt(count)
        assert standard_error < 0.1 * estimate, channel  # the check has teeth
        assert abs(estimate - expected[channel] ** 2) < 4 * standard_error, channel


def test_bad_arguments(wu2020):
    model = models.build(wu2020, "quarter")
    with pytest.raises(InputError, match="speed"):
        output_rms(model, "C", -1.0)
    with pytest.raises(InputError, match="road class"):
        output_rms(model, "Z", 10.0)
    with pytest.raises(InputError, match="frequency_hz"):
        frequency_response(model, [-1.0])
    with pytest.raises(InputError, match="output"):
        frequency_response(model, [1.0], outputs=["nope"])
    # A negative wheelbase would flip the sign of the rear wheels' delay, a negative G_d(n_0)
    # the sign of the PSD, a reversed band would zero it: all rejected.
    f = [1.0, 5.0]
    with pytest.raises(InputError, match="wheelbase"):
        wheel_input_spectrum(f, 20.0, 256e-6, -2.6, 1.6)
    with pytest.raises(InputError, match="gd0"):
        wheel_input_spectrum(f, 20.0, -256e-6, 2.6, 1.6)
    with pytest.raises(InputError, match="band"):
        wheel_input_spectrum(f, 20.0, 256e-6, 2.6, 1.6, band=(2.83, 0.011))
    unbounded = wheel_input_spectrum(f, 20.0, 256e-6, 2.6, 1.6, band=(0.0, np.inf))
    assert np.all(unbounded[:, 0, 0].real > 0)
    # A grid of 0 to 19 points per decade had given 3 points (heave RMS 0.25 for 0.80).
    for points in (0, 1, -5, 2.5, True):
        with pytest.raises(InputError, match=r"points_per_decade = .* at least 20"):
            output_rms(model, "C", 20.0, points_per_decade=points)
    with pytest.raises(InputError, match=r"gd0 = True: must be a positive"):
        output_rms(model, True, 20.0)
    # not used by a quarter car, but checked; named as the lateral road's (it had read
    # "road class 'Z'" as if the vertical road were wrong)
    with pytest.raises(InputError, match=r"^lateral: road class 'Z'"):
        output_rms(model, "C", 20.0, lateral="Z")
    with pytest.raises(InputError, match=r"band = \(0.011, inf\): must be finite"):
        output_rms(model, "C", 20.0, band=(0.011, np.inf))
    one = output_rms(model, "C", 20.0, channels="front_left_travel")
    assert list(one) == ["front_left_travel"]


def test_frf_of_a_matrix_tuple_with_a_scalar_d():
    # (A, B, C, 0): D = 0 stands for the zero matrix, as in lsim_foh; x' = -x + u gives
    # H = 1 / (1 + j w) on every output row.
    a, b, c = -np.eye(2), np.eye(2), np.array([[1.0, 0.0], [0.0, 2.0], [1.0, 1.0]])
    f = np.array([0.0, 0.5])
    h = frequency_response((a, b, c, 0.0), f)
    lag = 1 / (1 + 2j * np.pi * f)
    assert h.shape == (2, 3, 2)
    assert np.allclose(h, lag[:, None, None] * c, rtol=1e-14, atol=0)  # exact: round-off
    with pytest.raises(InputError, match="D"):
        frequency_response((a, b, c, np.zeros((2, 2))), f)
    with pytest.raises(InputError, match="need"):
        frequency_response((a, b, np.ones((3, 3)), 0.0), f)


@pytest.mark.parametrize("correlation", ["isotropic", "full", "independent"])
@pytest.mark.parametrize("waviness", [np.nan, np.inf, -1.0, 0.0, "two", True])
def test_waviness_is_checked_for_every_correlation(wu2020, correlation, waviness):
    # Only the isotropic coherence had checked w: with "full" or "independent" a NaN gave a
    # NaN RMS and w = -1 a PSD rising with n (full8 heave RMS 14.4 m/s^2 for 1.02 at w = 2).
    model = models.build(wu2020, "full8")
    with pytest.raises(InputError, match="waviness"):
        output_rms(model, "C", 20.0, correlation=correlation, waviness=waviness)
    with pytest.raises(InputError, match="waviness"):
        wheel_input_spectrum(
            [1.0], 20.0, 256e-6, 2.6, 1.6, correlation=correlation, waviness=waviness
        )


@pytest.mark.parametrize(
    ("call", "message"),
    [
        # Each once escaped as numpy's or float()'s ValueError / TypeError, or was taken.
        (lambda m: frequency_response(m, "abc"), r"frequency_hz = 'abc': .* not text"),
        (lambda m: frequency_response(m, [[1, 2], [3]]), r"frequency_hz = .* rectangular array"),
        (lambda m: frequency_response(m, [1 + 1j]), r"frequency_hz = .*: must be real"),
        # a mask had been 1 and 0 Hz, as metrics refuses it for a signal
        (lambda m: frequency_response(m, [True, False]), r"frequency_hz = .* not True/False"),
        (lambda m: output_psd(m, "C", 20.0, [1.0], track_width="x"), r"track_width = 'x'"),
        (lambda m: output_psd(m, "C", True, [1.0]), r"speed = True: must be a number"),
        # int(1.5) had read output 1, int(True) output 1.
        (lambda m: frequency_response(m, [1.0], outputs=[1.5]), r"output 1.5: must be a name"),
        (lambda m: frequency_response(m, [1.0], inputs=[True]), r"input True: must be a name"),
    ],
    ids=[
        "f-text",
        "f-ragged",
        "f-complex",
        "f-bool",
        "width-text",
        "speed-bool",
        "index-1.5",
        "index-bool",
    ],
)
def test_malformed_frequency_arguments_raise_input_error(wu2020, call, message):
    with pytest.raises(InputError, match=message):
        call(models.build(wu2020, "full8"))


def test_road_levels_beyond_the_generators_limits_are_refused(wu2020):
    # The generators refuse G_d(n_0) > 1 m^3 and w > 6 as slips; the frequency route had
    # taken them: G_d = 256 (class C in the ISO tables' 1e-6 m^3) gave full8 a heave RMS of
    # 804 m/s^2, w = 20 a quarter car 3.3e6 m/s^2. The Monte Carlo route it stands for
    # (iso8608_profiles) could not have made either road.
    model = models.build(wu2020, "full8")
    with pytest.raises(InputError, match=r"gd0 = 256.0 m\^3: above 1, .*check the units"):
        output_rms(model, 256.0, 20.0)
    with pytest.raises(InputError, match=r"^lateral: gd0 = 5.0 m\^3: above 1"):
        output_rms(models.build(wu2020, "full14"), "C", 20.0, lateral=5.0)
    with pytest.raises(InputError, match=r"gd0 = 2.0 m\^3: above 1"):
        wheel_input_spectrum([1.0], 20.0, 2.0, 2.6, 1.6)
    with pytest.raises(InputError, match=r"waviness = 20.0: must be in \(0, 6\]"):
        output_rms(model, "C", 20.0, waviness=20.0)
    # the limits themselves are taken, as by the generators
    assert np.isfinite(output_rms(model, 1.0, 20.0, waviness=6.0)["heave_acc"])


def _quarter_car_values(model):
    """(m_s, m_u, k, c, k_t) of a quarter car model's corner [kg, kg, N/m, N s/m, N/m]."""
    spec = model.vehicle.corners[model.corners[0]]
    return (
        model.sprung_mass,
        spec.unsprung_mass,
        spec.spring_stiffness,
        spec.damping,
        spec.tire_stiffness,
    )


def test_a_resonance_too_narrow_for_the_grid_warns_and_an_undamped_one_is_refused(wu2020):
    from scipy import integrate

    from ridecast.errors import RidecastWarning

    # Quarter car with 10 N s/m dampers, no tyre damping: body mode zeta = 0.0014, wheel hop
    # 0.0017, whose half-power bandwidths (2 zeta in ln f) span 0.5 and 0.6 steps of the
    # default grid (ln 10 / 400). Its RMS, by quad on the 2-DOF closed form with the peaks as
    # break points (the ISO 8608 road, class C, 0.011-2.83 cycles/m at 20 m/s):
    car = replace_corners(wu2020, damping=10.0)
    model = models.quarter_car(car)
    m_s, m_u, k, c, k_t = _quarter_car_values(model)
    speed = 20.0

    def heave_psd(f):
        w = 2 * np.pi * f
        suspension = k + 1j * w * c
        sprung = -m_s * w**2 + suspension
        z_u = k_t / (-m_u * w**2 + suspension + k_t - suspension**2 / sprung)
        return abs(w**2 * suspension / sprung * z_u) ** 2 * road.iso8608_psd(f / speed, "C") / speed

    peaks = [1.2997, 11.964]  # the undamped frequencies, inside each resonance
    exact = np.sqrt(
        integrate.quad(heave_psd, 0.011 * speed, 2.83 * speed, points=peaks, limit=2000)[0]
    )
    with pytest.warns(RidecastWarning, match=r"zeta = 0.0014 \(and 1 more\).* >= 3282"):
        coarse = output_rms(model, "C", speed, channels=["heave_acc"])["heave_acc"]
    assert coarse < 0.9 * exact  # the premise: the default grid misses 17 % here
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the grid asked for is quiet ...
        fine = output_rms(model, "C", speed, channels=["heave_acc"], points_per_decade=3282)
    # ... and right: 4 steps per bandwidth, measured 2e-4 at 3.7 steps; 1e-3
    assert fine["heave_acc"] == pytest.approx(exact, rel=1e-3)
    # Undamped: the RMS is infinite, whatever the grid (it had given finite numbers).
    with pytest.raises(InputError, match=r"1.3 Hz \(heave\) is undamped .*\(infinite RMS\)"):
        output_rms(models.quarter_car(replace_corners(wu2020, damping=0.0)), "C", speed)


def test_an_unstable_model_or_one_without_road_inputs_has_no_road_spectrum(wu2020):
    import dataclasses

    # A statically unstable full14 (soft springs, high CG: test_modal) had given finite
    # RMS values (roll 0.55 rad/s^2) for a response that grows without bound.
    soft = replace_corners(wu2020, spring_stiffness=4000.0, roll_center_height=0.0)
    soft = soft.replace(body=dataclasses.replace(soft.body, cg_height=0.9))
    unstable = models.full14(soft)
    assert np.linalg.eigvals(unstable.state_space().A).real.max() > 0  # the premise
    with pytest.raises(InputError, match=r"'full14' is unstable .* no PSD or RMS"):
        output_rms(unstable, "C", 20.0)
    with pytest.raises(InputError, match=r"'full14' is unstable"):
        output_psd(unstable, "C", 20.0, [1.0])
    # The body model (forces in, no tyres) had raised numpy's TypeError.
    with pytest.raises(InputError, match=r"'body' has no road inputs"):
        output_psd(models.body_model(wu2020), "C", 20.0, [1.0])


def test_quarter_car_rms_under_white_road_velocity_is_the_lyapunov_solution(wu2020):
    # ISO 8608 with w = 2 is white in road velocity: at speed v the velocity's one-sided PSD
    # is S_0 = (2 pi)^2 G_d(n_0) n_0^2 v [(m/s)^2/Hz] (G(f) = G_d(f / v) / v times w^2), a
    # white noise of intensity S_0 / 2. Then the quarter car's stationary covariance solves
    # A P + P A^T + b b^T S_0 / 2 = 0 in coordinates free of the road's drift (travel x_1,
    # tyre deflection x_2, velocities), and the travel has the closed form
    # sigma^2 = S_0 (m_s + m_u) / (4 c_s) (= pi S (m_s + m_u) / c_s with S the two-sided
    # PSD per rad/s). A factor 2 (one/two-sided), 2 pi (Hz/rad/s) or v (the n -> f
    # conversion) would show at once.
    import scipy.linalg

    model = models.quarter_car(wu2020)
    m_s, m_u, k, c, k_t = _quarter_car_values(model)
    speed, gd0 = 20.0, road.ISO8608_CLASSES["C"]
    white = (2 * np.pi) ** 2 * gd0 * 0.1**2 * speed
    a = np.array(
        [
            [0.0, 0.0, 1.0, -1.0],  # x_1' = v_s - v_u
            [0.0, 0.0, 0.0, 1.0],  # x_2' = v_u - u'
            [-k / m_s, 0.0, -c / m_s, c / m_s],
            [k / m_u, -k_t / m_u, c / m_u, -c / m_u],
        ]
    )
    b = np.array([[0.0], [-1.0], [0.0], [0.0]])
    covariance = scipy.linalg.solve_continuous_lyapunov(a, -b @ b.T * white / 2)
    heave_variance = (a[2] @ covariance @ a[2]).item()
    # A band of 10 decades around the car's modes holds all but round-off of both
    # integrals (measured 3e-14 and 5e-15 below; 1e-12).
    rms = output_rms(
        model, "C", speed, band=(1e-6, 1e4), channels=["heave_acc", "front_left_travel"]
    )
    assert rms["heave_acc"] ** 2 == pytest.approx(heave_variance, rel=1e-12)
    assert rms["front_left_travel"] ** 2 == pytest.approx(covariance[0, 0], rel=1e-12)
    closed_form = white * (m_s + m_u) / (4 * c)
    assert rms["front_left_travel"] ** 2 == pytest.approx(closed_form, rel=1e-12)
