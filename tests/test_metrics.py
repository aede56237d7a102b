"""Ride metrics: closed forms for sinusoids, PSD scaling, batching, comfort bands, summary."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ridecast import metrics
from ridecast.errors import InputError, RidecastWarning

FS = 1000.0


def _sine(amplitude: float, frequency: float, duration: float, fs: float = FS) -> np.ndarray:
    t = np.arange(round(duration * fs)) / fs
    return amplitude * np.sin(2 * np.pi * frequency * t)


# ------------------------------------------------------------------ basic statistics


def test_statistics_of_a_sinusoid():
    # Whole periods: RMS = A/sqrt2, std = RMS (zero mean), peak = A, crest factor = sqrt2.
    x = _sine(3.0, 5.0, 2.0) + 0.0
    assert metrics.rms(x) == pytest.approx(3.0 / math.sqrt(2), rel=1e-12)
    assert metrics.std(x) == pytest.approx(3.0 / math.sqrt(2), rel=1e-12)
    # Samples hit the crest exactly: 5 Hz at 1 kHz puts a sample at t = 0.05 s.
    assert metrics.peak(x) == pytest.approx(3.0, rel=1e-12)
    assert metrics.crest_factor(x) == pytest.approx(math.sqrt(2), rel=1e-12)


def test_std_removes_mean_and_rms_does_not():
    x = np.full(100, 2.0)
    assert metrics.rms(x) == pytest.approx(2.0)
    assert metrics.std(x) == pytest.approx(0.0, abs=1e-15)


def test_crest_factor_of_zero_signal_is_nan_without_warning():
    assert np.isnan(metrics.crest_factor(np.zeros(10)))


def test_bad_signals_raise():
    with pytest.raises(InputError, match="NaN"):
        metrics.rms([1.0, np.nan])
    with pytest.raises(InputError, match="at least one sample"):
        metrics.peak(np.zeros((3, 0)))
    with pytest.raises(InputError, match="fs"):
        metrics.weighted_rms(np.zeros(10), 0.0)


def test_dynamic_load_coefficient_and_travel():
    # Dynamic load F0 sin(wt) on static load W: DLC = F0 / (sqrt2 W).
    force = _sine(400.0, 3.0, 1.0)
    assert metrics.dynamic_load_coefficient(force, 4000.0) == pytest.approx(
        400.0 / math.sqrt(2) / 4000.0, rel=1e-12
    )
    with pytest.raises(InputError, match="static_load"):
        metrics.dynamic_load_coefficient(force, 0.0)
    travel = _sine(0.02, 5.0, 1.0)
    assert metrics.travel_rms(travel) == pytest.approx(0.02 / math.sqrt(2), rel=1e-12)
    assert metrics.travel_max(travel) == pytest.approx(0.02, rel=1e-12)


def test_lift_off_fraction_of_a_sinusoid():
    # Dynamic load a sin(wt) on static load W < a: the total load is negative while
    # sin < -W / a, a share arccos(W / a) / pi of each period (1/3 for a = 2 W).
    # 1000 samples: the count is an integer (333, 1/3000 off), and each of the six crossings
    # may move by a sample: abs 2e-3.
    force = _sine(8000.0, 3.0, 1.0)
    assert metrics.lift_off_fraction(force, 4000.0) == pytest.approx(1.0 / 3.0, abs=2e-3)
    assert metrics.lift_off_fraction(force, 8000.0) == 0.0
    batch = np.stack([force, 0.5 * force])  # per realisation, like the static loads
    np.testing.assert_allclose(
        metrics.lift_off_fraction(batch, [4000.0, 4000.0]), [1 / 3, 0.0], atol=2e-3
    )
    with pytest.raises(InputError, match="static_load"):
        metrics.lift_off_fraction(force, -1.0)


# ------------------------------------------------------------------ a_w, VDV, MTVV closed forms


def _steady_part(metric, x: np.ndarray, power: int, t1: float, fs: float = FS) -> float:
    """The metric over [t1, T] of a causally weighted record: ``metric**power`` is an
    integral over time (a_w^2 T, VDV^4) and the record's prefix weights as the prefix
    (causal), so the steady part is (m(T)^p w(T) - m(t1)^p w(t1)) / (w(T) - w(t1)), with
    w = T for a_w and 1 for VDV. A zero-mean record (whole periods) keeps both routes'
    start at rest."""
    n1, n = round(t1 * fs), x.shape[-1]
    whole, prefix = metric(x) ** power, metric(x[:n1]) ** power
    if power == 2:  # mean square: weight by duration
        return float(((whole * n - prefix * n1) / (n - n1)) ** (1 / power))
    return float((whole - prefix) ** (1 / power))


@pytest.mark.parametrize(("weighting", "frequency"), [("Wk", 5.0), ("Wd", 1.0), ("We", 2.0)])
def test_weighted_rms_of_sinusoid_fft_route_is_the_exact_weighting(weighting, frequency):
    # a_w = A |W(f)| / sqrt2 for a sinusoid in steady state. The FFT route applies the
    # analogue W exactly (no warping) as a causal convolution, so once the band-limiting
    # transient has died out (e^-53 after 30 s) only rounding remains.
    amplitude = 1.7
    x = _sine(amplitude, frequency, 60.0)
    expected = amplitude * abs(metrics.frequency_weighting(weighting, frequency)) / math.sqrt(2)
    steady = _steady_part(lambda a: metrics.weighted_rms(a, FS, weighting, method="fft"), x, 2, 30)
    assert steady == pytest.approx(expected, rel=1e-9)


def test_fft_route_is_causal_not_circular():
    # The weighted prefix of a record is the prefix of the weighted record (both of zero
    # mean, so both start at rest): the zero padding makes the spectral product a linear
    # convolution. A circular one (no padding) weights the step from the record's end back
    # to its start, and at 200 Hz a 1.98 Hz sine's weighted peak came out 48 % high.
    # The weighting cut off at the Nyquist frequency is causal only for signals without
    # content there (white noise at 200 Hz: 1e-3 of its peak), so the record is band-limited
    # (a 20 Hz Butterworth low-pass, -84 dB at 50 Hz).
    from scipy import signal

    rng = np.random.default_rng(8041)
    fs, n1 = 200.0, 3000
    low_pass = signal.butter(8, 20.0, fs=fs, output="sos")
    x = signal.sosfiltfilt(low_pass, rng.normal(size=5000))
    x[:n1] -= x[:n1].mean()
    x[n1:] -= x[n1:].mean()
    whole = metrics.weight_signal(x, fs, "Wk", method="fft")
    prefix = metrics.weight_signal(x[:n1], fs, "Wk", method="fft")
    # Without the padding: 0.2 of the peak at the start. The prefix's last 0.1 s is left out:
    # its end is a step, whose content at the Nyquist frequency reaches back a few samples
    # (1e-3 of the peak in the last ten).
    np.testing.assert_allclose(prefix[:-20], whole[: n1 - 20], atol=1e-5 * np.abs(whole).max())
    # A sine dwell weighted at 200 Hz (FFT route) and at 1 kHz (filter route) alike: the
    # same start-up transient, the same peak, within the filter's 0.2 % warping at 2 Hz
    # plus the coarser grid's sampling of the crest.
    sine_200, sine_1000 = _sine(1.0, 1.98, 10.0, fs), _sine(1.0, 1.98, 10.0)
    peak_200 = metrics.peak(metrics.weight_signal(sine_200, fs, "Wk"))
    peak_1000 = metrics.peak(metrics.weight_signal(sine_1000, FS, "Wk"))
    assert peak_200 == pytest.approx(peak_1000, rel=2e-3)


def test_weighting_padding_outlasts_every_impulse_response():
    # SETTLING_CYCLES periods of the lowest filter frequency: the slowest analogue pole of
    # every weighting decays by at least e^-27.6 = 1e-12 over them (the docstring's claim).
    for name in metrics.WEIGHTINGS:
        poles = np.concatenate([np.roots(a) for _, a, _ in metrics._analog_sections(name)])
        lowest = min(w for _, _, w in metrics._analog_sections(name)) / (2 * math.pi)
        assert min(-poles.real) * metrics.SETTLING_CYCLES / lowest > math.log(1e12), name


def test_weighted_rms_of_sinusoid_filter_route():
    # The causal filter starts from rest, so the record begins with the 0.4 Hz high-pass
    # transient. Mean squares add over time: a_w(T2)^2 T2 - a_w(T1)^2 T1 is the integral of
    # a_w^2 over [T1, T2] (causal filter: the shorter record is a prefix of the longer one),
    # which in steady state is (A_w^2 / 2)(T2 - T1).
    amplitude, frequency, t1, t2 = 2.0, 5.0, 30.0, 60.0
    x = _sine(amplitude, frequency, t2)
    n1 = round(t1 * FS)
    a1 = metrics.weighted_rms(x[:n1], FS, "Wk")
    a2 = metrics.weighted_rms(x, FS, "Wk")
    steady = math.sqrt((a2**2 * t2 - a1**2 * t1) / (t2 - t1))
    expected = amplitude * abs(metrics.frequency_weighting("Wk", frequency)) / math.sqrt(2)
    # Digital vs analog magnitude at 5 Hz < 5e-4 (test_metrics_weighting); the transient
    # left after 30 s is < 1e-6.
    assert steady == pytest.approx(expected, rel=1e-3)
    # And over the whole record the transient costs little: within 1 %.
    assert a2 == pytest.approx(expected, rel=1e-2)


def test_vdv_of_sinusoid_closed_form():
    # VDV^4 = int_0^T (A_w sin wt)^4 dt. With sin^4 = 3/8 - cos(2wt)/2 + cos(4wt)/8 the cosine
    # terms integrate to zero over whole periods, so VDV = (3 T / 8)^(1/4) A_w. The rectangle
    # rule on whole periods sums the cosines to zero too.
    # The FFT route's steady part over [30 s, 60 s] (after the start-up transient), as for
    # a_w: only rounding remains.
    amplitude, frequency = 1.3, 4.0
    x = _sine(amplitude, frequency, 60.0)
    a_weighted = amplitude * abs(metrics.frequency_weighting("Wk", frequency))
    steady = _steady_part(lambda a: metrics.vdv(a, FS, "Wk", method="fft"), x, 4, 30)
    assert steady == pytest.approx((3.0 * 30.0 / 8.0) ** 0.25 * a_weighted, rel=1e-9)

    # Filter route, as for a_w: VDV^4 adds over time, so the steady part over [T1, T2] is
    # (3 (T2 - T1) / 8) A_w^4; tolerance from the filter's < 5e-4 magnitude error at 4 Hz
    # (x4 in the fourth power, /4 back in the root).
    long = _sine(amplitude, frequency, 60.0)
    v1 = metrics.vdv(long[: round(30 * FS)], FS, "Wk")
    v2 = metrics.vdv(long, FS, "Wk")
    steady = ((v2**4 - v1**4) / (3.0 * 30.0 / 8.0)) ** 0.25
    assert steady == pytest.approx(a_weighted, rel=1e-3)


@pytest.mark.parametrize("frequency", [1.25, 2.0, 0.75])
def test_mtvv_of_sinusoid_closed_form(frequency):
    # Linear running mean square of (A_w sin wt)^2 over [t0 - tau, t0]:
    #   A_w^2 [1/2 - (sin 2w t0 - sin 2w(t0 - tau)) / (4 w tau)],
    # whose maximum over t0 is A_w^2 [1/2 + |sin w tau| / (2 w tau)]. At 2 Hz (whole periods
    # in 1 s) MTVV = a_w; at 1.25 Hz and 0.75 Hz it is 6 % and 9 % higher.
    # MTVV is this maximum of the weighted signal's running RMS; a sine switched on at t = 0
    # adds the band-limiting transient (+4 % at 2 Hz), so the averaging is checked on the
    # weighted sine itself, and MTVV on one that starts in steady state.
    amplitude, tau = 1.0, 1.0
    a_weighted = amplitude * abs(metrics.frequency_weighting("Wk", frequency))
    wt = 2 * math.pi * frequency * tau
    expected = a_weighted * math.sqrt(0.5 + abs(math.sin(wt)) / (2 * wt))
    # Sampling: the discrete mean differs by (w/fs)^2/6 ~ 1e-5 and the sampled t0 grid misses
    # the maximum by < 1e-4 of the ripple; 2e-4 covers both.
    running = metrics.running_rms(_sine(a_weighted, frequency, 8.0), FS, tau)
    assert running.max() == pytest.approx(expected, rel=2e-4)


def test_mtvv_exponential_averaging_of_sinusoid():
    # Exponential averaging, d m / dt = (a_w(t)^2 - m) / tau, of a_w(t) = A_w sin(wt) with
    # a_w^2 = (A_w^2/2)(1 - cos 2wt): in steady state m = (A_w^2/2)[1 - cos(2wt - phi) / sqrt(1
    # + (2 w tau)^2)], so MTVV = a_w sqrt(1 + 1/sqrt(1 + (2 w tau)^2)) (0.4 % above a_w at
    # 10 Hz, tau = 1 s). After 20 tau the start-up transient is e^-20.
    frequency, tau = 10.0, 1.0
    a_w = abs(metrics.frequency_weighting("Wk", frequency)) / math.sqrt(2)
    weighted = _sine(a_w * math.sqrt(2), frequency, 20.0)
    value = metrics.running_rms(weighted, FS, tau, averaging="exponential").max()
    expected = a_w * math.sqrt(1 + 1 / math.sqrt(1 + (4 * math.pi * frequency * tau) ** 2))
    # The discrete recursion's gain at 2w differs from the continuous one by O(w/fs) of the
    # 0.8 % ripple, and the sampled maximum misses the crest by < 1e-5.
    assert value == pytest.approx(expected, rel=1e-4)


def test_mtvv_catches_a_transient_that_aw_averages_out():
    # One 0.5 s burst in a 20 s record.
    x = np.zeros(round(20 * FS))
    burst = _sine(5.0, 5.0, 0.5)
    x[round(10 * FS) : round(10 * FS) + burst.size] = burst
    a_w = metrics.weighted_rms(x, FS, "Wk")
    value = metrics.mtvv(x, FS, "Wk")
    # Energy E in the burst: a_w^2 = E / 20 s, while a window holding the whole burst gives
    # E / 1 s, so MTVV / a_w ~ sqrt(20) (minus the filter's ring-out outside the window).
    assert 0.9 * math.sqrt(20) < value / a_w <= math.sqrt(20) * 1.001


def test_running_rms_rejects_window_longer_than_signal():
    with pytest.raises(InputError, match="window"):
        metrics.running_rms(np.ones(100), FS, window=1.0)


# ------------------------------------------------------------------ comfort, total value


@pytest.mark.parametrize(
    ("a_w", "reaction"),
    [
        (0.0, "not uncomfortable"),
        (0.3149, "not uncomfortable"),
        (0.315, "a little uncomfortable"),
        (0.55, "a little uncomfortable"),  # overlap 0.5-0.63 split at sqrt(0.5*0.63) = 0.561
        (0.57, "fairly uncomfortable"),
        (0.89, "fairly uncomfortable"),  # overlap 0.8-1.0 split at sqrt(0.8) = 0.894
        (0.9, "uncomfortable"),
        (1.4, "uncomfortable"),  # overlap 1.25-1.6 split at sqrt(2) = 1.414
        (1.42, "very uncomfortable"),
        (2.2, "very uncomfortable"),  # overlap 2.0-2.5 split at sqrt(5) = 2.236
        (2.3, "extremely uncomfortable"),
        (10.0, "extremely uncomfortable"),
    ],
)
def test_comfort_reaction_bands(a_w, reaction):
    assert metrics.comfort_reaction(a_w) == reaction


def test_comfort_reactions_lists_overlaps():
    assert metrics.comfort_reactions(0.55) == ("a little uncomfortable", "fairly uncomfortable")
    assert metrics.comfort_reactions(0.2) == ("not uncomfortable",)
    # Every single answer is one of the bands that contain the value.
    for value in np.linspace(0, 4, 401):
        assert metrics.comfort_reaction(value) in metrics.comfort_reactions(value)
    with pytest.raises(InputError, match="a_w"):
        metrics.comfort_reaction(-0.1)


def test_vibration_total_value():
    # a_v = sqrt(sum (k a_w)^2) (ISO 2631-1 6.5); health multipliers 1.4 on x and y.
    assert metrics.vibration_total_value(0.3, 0.4, 1.2) == pytest.approx(1.3)
    health = metrics.vibration_total_value(1.0, 1.0, 1.0, metrics.HEALTH_SEAT_MULTIPLIERS)
    assert health == pytest.approx(math.sqrt(1.4**2 * 2 + 1.0))


# ------------------------------------------------------------------ PSD


def test_psd_of_white_noise_recovers_variance():
    # Gaussian white noise of variance s^2 sampled at fs has the one-sided PSD 2 s^2 / fs.
    rng = np.random.default_rng(20240601)
    sigma = 0.7
    x = rng.normal(0.0, sigma, size=2**20)
    frequency, values = metrics.psd(x, FS)
    df = frequency[1] - frequency[0]
    # Integral of the one-sided PSD = variance. Welch with Hann windows preserves power on
    # average; with ~510 segments the scatter of the integral is ~0.1 % (5 sigma < 0.5 %).
    assert np.sum(values) * df == pytest.approx(np.var(x), rel=5e-3)
    # Flat level: the mean over 1-400 Hz (~1600 bins x 510 segments) has scatter ~0.2 %.
    band = (frequency >= 1.0) & (frequency <= 400.0)
    assert np.mean(values[band]) == pytest.approx(2 * sigma**2 / FS, rel=1e-2)


def test_psd_peak_of_sinusoid_matches_window_bandwidth():
    # A sinusoid on a bin centre: the density-scaled Welch peak is (A^2/2) / ENBW with the
    # periodic Hann window's equivalent noise bandwidth ENBW = 1.5 df, exactly.
    nperseg = 4096
    frequency_bin = 20
    f0 = frequency_bin * FS / nperseg
    x = _sine(2.0, f0, 40 * nperseg / FS)
    frequency, values = metrics.psd(x, FS, nperseg=nperseg)
    df = frequency[1] - frequency[0]
    assert frequency[frequency_bin] == pytest.approx(f0)
    assert values[frequency_bin] == pytest.approx((2.0**2 / 2) / (1.5 * df), rel=1e-9)


def test_psd_default_segment_is_about_four_seconds():
    frequency, _ = metrics.psd(np.random.default_rng(1).normal(size=20000), FS)
    # 2^12 = 4096 samples >= 4 s at 1 kHz: resolution 0.244 Hz.
    assert frequency[1] == pytest.approx(FS / 4096)


def test_psd_at_interpolates_linearly_and_checks_range():
    frequency = np.array([0.0, 1.0, 2.0, 3.0])
    values = np.array([[0.0, 2.0, 4.0, 6.0], [1.0, 1.0, 1.0, 1.0]])
    out = metrics.psd_at(frequency, values, [0.5, 2.25])
    np.testing.assert_allclose(out, [[1.0, 4.5], [1.0, 1.0]])
    with pytest.raises(InputError, match="at_hz"):
        metrics.psd_at(frequency, values, [4.0])


def test_band_psd_table_is_psd_read_at_1_to_10_hz():
    rng = np.random.default_rng(7)
    x = rng.normal(size=(2, 30000))
    at, table = metrics.band_psd_table(x, FS)
    frequency, values = metrics.psd(x, FS)
    np.testing.assert_array_equal(at, np.arange(1, 11))
    assert table.shape == (2, 10)
    for row in range(2):
        # the same interpolation: round-off
        np.testing.assert_allclose(table[row], np.interp(at, frequency, values[row]), rtol=1e-12)
    # 300 samples at 1 kHz: 3.3 Hz bins, whose "1 Hz" value (read toward the emptied DC
    # bin) had been 7 times low; refused, as are bins coarser than the spacing asked for.
    with pytest.raises(InputError, match=r"bins are 3.33 Hz apart .* at least 1 s"):
        metrics.band_psd_table(x[0, :300], FS)
    with pytest.raises(InputError, match=r"bins are 2 Hz apart .* at least 1 s"):
        metrics.band_psd_table(x[0, :500], FS, frequencies=[3.0, 4.0])
    assert metrics.band_psd_table(x[0, :500], FS, frequencies=[4.0, 6.0])[1].shape == (2,)
    with pytest.raises(InputError, match="frequencies = 'a': must be frequencies"):
        metrics.band_psd_table(x, FS, frequencies="a")
    for bad in ([0.0, 1.0], [-1.0, 1.0], [1.0, np.nan]):  # DC, negative: no band to read
        with pytest.raises(InputError, match="must be a 1-D list of positive frequencies"):
            metrics.band_psd_table(x, FS, frequencies=bad)
    repeated = metrics.band_psd_table(x, FS, frequencies=[1.0, 1.0, 2.0])[1]
    np.testing.assert_array_equal(repeated[:, 0], repeated[:, 1])
    with pytest.raises(InputError, match="psd_values: contain NaN"):
        metrics.psd_at([0.0, 1.0], [1.0, np.nan], [0.5])
    # at 0.25 Hz the default segment had been 1 sample, refused as an nperseg never given
    assert metrics.psd(np.arange(10.0), 0.25)[0].size == 2


# ------------------------------------------------------------------ batching


def test_batched_inputs_equal_loop():
    rng = np.random.default_rng(42)
    batch = rng.normal(size=(3, 2, 6000))
    cases = [
        lambda a: metrics.rms(a),
        lambda a: metrics.peak(a),
        lambda a: metrics.std(a),
        lambda a: metrics.crest_factor(a),
        lambda a: metrics.weighted_rms(a, FS, "Wk"),
        lambda a: metrics.weighted_rms(a, FS, "Wd", method="fft"),
        lambda a: metrics.vdv(a, FS, "Wk"),
        lambda a: metrics.mtvv(a, FS, "Wk"),
        lambda a: metrics.mtvv(a, FS, "We", averaging="exponential"),
        lambda a: metrics.psd(a, FS)[1],
        lambda a: metrics.band_psd_table(a, FS)[1],
    ]
    for function in cases:
        together = function(batch)
        looped = np.array([[function(batch[i, j]) for j in range(2)] for i in range(3)])
        # Same arithmetic per row; only summation order may differ (BLAS/pairwise sums).
        np.testing.assert_allclose(together, looped, rtol=1e-12, atol=1e-15)


# ------------------------------------------------------------------ ride summary


def test_ride_summary_structure_and_values():
    rng = np.random.default_rng(3)
    n = 5000
    channels = {
        "seat_acc": rng.normal(0.0, 0.5, n),
        "heave_acc": rng.normal(0.0, 0.4, n),
        "front_left_travel": 0.01 * rng.normal(size=n),
        "front_left_tire_force": 300.0 * rng.normal(size=n),
        "rear_left_tire_force": 200.0 * rng.normal(size=n),
    }
    loads = {"front_left": 3500.0, "rear_left_tire_force": 2800.0}
    summary = metrics.ride_summary(channels, FS, static_tire_loads=loads)
    json.dumps(summary)  # JSON-ready: plain floats, lists and strings only
    assert set(summary["metrics"]) == set(channels)
    heave = channels["heave_acc"]
    assert summary["metrics"]["heave_acc"] == {
        "rms": pytest.approx(float(metrics.rms(heave))),
        "peak": pytest.approx(float(metrics.peak(heave))),
        "std": pytest.approx(float(metrics.std(heave))),
    }
    comfort = summary["comfort"]
    seat = channels["seat_acc"]
    assert comfort["seat_weighted_rms"] == pytest.approx(float(metrics.weighted_rms(seat, FS)))
    assert comfort["seat_vdv"] == pytest.approx(float(metrics.vdv(seat, FS)))
    assert comfort["seat_mtvv"] == pytest.approx(float(metrics.mtvv(seat, FS)))
    assert comfort["reaction"] == metrics.comfort_reaction(comfort["seat_weighted_rms"])
    assert summary["suspension"]["front_left_travel"]["travel_rms"] == pytest.approx(
        float(metrics.rms(channels["front_left_travel"]))
    )
    tire = summary["tire"]
    assert tire["front_left_tire_force"]["dynamic_load_coefficient"] == pytest.approx(
        float(metrics.rms(channels["front_left_tire_force"])) / 3500.0
    )
    assert tire["rear_left_tire_force"]["dynamic_load_coefficient"] == pytest.approx(
        float(metrics.rms(channels["rear_left_tire_force"])) / 2800.0
    )


def test_ride_summary_warns_of_tyres_lifting_off():
    # A tyre in tension is the linear model's, not the car's: the run says so (a class E
    # road at 20 m/s had reported its comfort with 20 % of the samples in tension).
    heave = _sine(1.0, 2.0, 3.0)
    lifting = {"front_left_tire_force": _sine(8000.0, 3.0, 3.0), "rear_left_tire_force": heave}
    loads = {"front_left": 4000.0, "rear_left": 3000.0}
    with pytest.warns(RidecastWarning, match=r"samples \(front_left 33.\d %\): "):
        tire = metrics.ride_summary(lifting, FS, static_tire_loads=loads)["tire"]
    # the sampling of the crossings, as in test_lift_off_fraction_of_a_sinusoid
    assert tire["front_left_tire_force"]["lift_off_fraction"] == pytest.approx(1 / 3, abs=2e-3)
    assert tire["rear_left_tire_force"]["lift_off_fraction"] == 0.0
    # Rare load peaks (here 1 % of the samples, the threshold) are reported, not warned of.
    peaks = np.where(np.arange(3000) % 200 == 0, -5000.0, 0.0)
    peaks[1::200] = -4500.0
    quiet = metrics.ride_summary(
        {"front_left_tire_force": peaks}, FS, static_tire_loads={"front_left": 4000.0}
    )
    assert quiet["tire"]["front_left_tire_force"]["lift_off_fraction"] == 0.01


def test_ride_summary_comfort_caveats():
    noise = np.random.default_rng(5).normal(0.0, 3.0, 15000)
    # Wf weights for motion sickness: its a_w is not read on the comfort scale (3 m/s^2 of
    # white noise had been "not uncomfortable").
    comfort = metrics.ride_summary({"seat_acc": noise}, FS, seat_weighting="Wf")["comfort"]
    assert comfort["reaction"] is None and comfort["seat_weighted_rms"] > 0.0
    # Nor is We's: rotational, rad/s^2 (0.14 rad/s^2 had read "not uncomfortable").
    comfort = metrics.ride_summary({"seat_acc": noise}, FS, seat_weighting="We")["comfort"]
    assert comfort["reaction"] is None and comfort["seat_weighted_rms"] > 0.0
    assert metrics.ride_summary({"seat_acc": noise}, FS)["comfort"]["reaction"] is not None
    # Shorter than one period of Wk's 0.4 Hz band limit: said; shorter than the 1 s
    # running window: no MTVV.
    with pytest.warns(RidecastWarning, match=r"\(0.5 s\) is shorter than one period"):
        short = metrics.ride_summary({"seat_acc": noise[:500]}, FS)["comfort"]
    assert short["seat_mtvv"] is None


def test_ride_summary_says_when_a_w_alone_underestimates_a_shock():
    # 20 s of a 1 m/s^2, 4 Hz sine with one 0.5 s burst 8 times as strong (a bump): a_w 1.07
    # m/s^2 ("uncomfortable") had been given without a word, though ISO 2631-1 6.3.3 says
    # a_w underestimates a signal with VDV / (a_w T^1/4) above 1.75 (here 2.14; crest factor
    # 7.43, MTVV 3.72 m/s^2, VDV 4.83 m/s^1.75).
    seat = _sine(1.0, 4.0, 20.0)
    seat[10000:10500] *= 8.0
    with pytest.warns(RidecastWarning, match=r"impulsive \(crest factor 7.43.*T\^1/4\) 2.14"):
        comfort = metrics.ride_summary({"seat_acc": np.stack([seat, seat[::-1]])}, FS)["comfort"]
    assert comfort["seat_vdv"][0] / (comfort["seat_weighted_rms"][0] * 20.0**0.25) > 1.75
    # Stationary vibration (Gaussian: VDV / (a_w T^1/4) = 3^(1/4) = 1.32), crest factor
    # 3.7-4.1: no warning (the pytest configuration turns one into an error).
    noise = np.random.default_rng(2).normal(0.0, 1.0, (3, 20000))
    metrics.ride_summary({"seat_acc": noise}, FS)


def test_ride_summary_batched_and_without_seat():
    rng = np.random.default_rng(4)
    channels = {"seat_acc": rng.normal(size=(2, 3000)), "heave_acc": rng.normal(size=(2, 3000))}
    summary = metrics.ride_summary(channels, FS)
    assert len(summary["metrics"]["heave_acc"]["rms"]) == 2
    assert len(summary["comfort"]["reaction"]) == 2
    assert summary["tire"] == {}
    no_seat = metrics.ride_summary({"heave_acc": channels["heave_acc"][0]}, FS)
    assert no_seat["comfort"] is None


@pytest.mark.parametrize("fs", [FS, 200.0])
def test_ride_summary_of_a_vibration_free_seat_has_no_crest_factor(fs):
    # A constant seat signal (gravity left in) weights to rounding (a_w 1e-11 at 1 kHz,
    # 1e-16 at 200 Hz), whose peak/RMS was 1.8 and 14 (over ISO 2631-1's limit of 9 for the
    # basic method); a zero signal gave NaN, which strict JSON refuses. Both are null now,
    # and a seat that vibrates a little on top of gravity keeps its crest factor.
    batch = np.stack([np.full(5000, 9.81), np.zeros(5000), 9.81 + _sine(1e-3, 4.0, 5000 / fs, fs)])
    comfort = metrics.ride_summary({"seat_acc": batch}, fs)["comfort"]
    assert comfort["seat_crest_factor"][:2] == [None, None]
    assert 1.4 < comfort["seat_crest_factor"][2] < 2.0  # a sine with its start-up transient
    json.dumps(comfort, allow_nan=False)


# ------------------------------------------------------------------ random signals, two routes


def test_weighted_rms_of_white_noise_two_routes_and_theory():
    # White noise of variance s^2 at fs has the one-sided PSD 2 s^2/fs, so
    #   E[a_w^2] = (2 s^2 / fs) * integral_0^(fs/2) |W(f)|^2 df          (theory)
    # The FFT route applies the analogue |W| exactly; the filter route applies the digital
    # one, so on the same records filter/fft = sqrt(int |H_d|^2 / int |H_a|^2) (-0.20 % for
    # Wk at 1 kHz, from the warping near 80 Hz).
    from scipy import signal
    from scipy.integrate import trapezoid  # np.trapezoid is numpy >= 2.0 only

    rng = np.random.default_rng(2631)
    x = rng.normal(0.0, 1.0, size=(20, 100_000))
    a_fft = metrics.weighted_rms(x, FS, "Wk", method="fft")
    a_filter = metrics.weighted_rms(x, FS, "Wk")
    f = np.linspace(0.0, FS / 2, 50_001)
    analog = trapezoid(np.abs(metrics.frequency_weighting("Wk", f)) ** 2, f)
    _, digital = signal.sosfreqz(metrics.weighting_filter("Wk", FS), worN=f, fs=FS)
    expected_ratio = math.sqrt(trapezoid(np.abs(digital) ** 2, f) / analog)
    # Same realisations, so the ratio scatters only through the spectral shape of the error
    # (observed 3e-5); 5e-4 also absorbs the filter's start-up transient in 100 s.
    np.testing.assert_allclose(a_filter / a_fft, expected_ratio, atol=5e-4)
    # Theory vs Monte Carlo: mean of a_w^2 over 20 records within 4 standard errors.
    mean_square = a_fft**2
    standard_error = mean_square.std(ddof=1) / math.sqrt(mean_square.size)
    assert abs(mean_square.mean() - 2.0 / FS * analog) < 4 * standard_error


def test_ride_summary_rejects_bad_static_load_naming_the_corner():
    channels = {"front_left_tire_force": np.ones(100)}
    with pytest.raises(InputError, match="static_tire_loads\\['front_left'\\]"):
        metrics.ride_summary(channels, FS, static_tire_loads={"front_left": -1.0})


def test_ride_summary_refuses_channels_of_two_runs():
    """Channels of two runs in one mapping cannot share one fs: a seat record at half the
    rate (every second sample of a run at FS), read at FS, had given its a_w at twice its
    frequencies, silently; channels of another realisation count are refused as well."""
    rng = np.random.default_rng(5)
    seat, heave = rng.normal(size=(2, 3, 4000))
    with pytest.raises(InputError, match=r"seat_acc has shape \(3, 2000\) but heave_acc"):
        metrics.ride_summary({"seat_acc": seat[:, ::2], "heave_acc": heave}, FS)
    with pytest.raises(InputError, match=r"seat_acc has shape \(1, 4000\) but heave_acc"):
        metrics.ride_summary({"seat_acc": seat[:1], "heave_acc": heave}, FS)


def test_ride_summary_names_what_it_cannot_read():
    """A Response (not a mapping) had raised AttributeError on ``.items``; a seat channel
    named but absent had left the comfort silently None (only the default ``seat_acc`` may
    be absent: a model without a seat)."""
    from ridecast.simulate import Response

    time = np.arange(100) / FS
    response = Response(time, ["seat_acc"], np.zeros((1, 1, 100)))
    with pytest.raises(InputError, match=r"pass response\.as_dict\(\)"):
        metrics.ride_summary(response, FS)
    with pytest.raises(InputError, match=r"seat_channel = 'driver_acc': not among"):
        metrics.ride_summary({"seat_acc": np.ones(100)}, FS, seat_channel="driver_acc")
    assert metrics.ride_summary({"heave_acc": np.ones(100)}, FS)["comfort"] is None


def test_an_offset_is_removed_without_a_start_up_transient():
    # Gravity left in the record (9.81 m/s^2) under a 0.5 m/s^2 sine at 5 Hz, 60 s (whole
    # periods): the 0.4 Hz high-pass removes the offset; started from rest it rang through
    # the first seconds (a_w 0.458 against 0.367, VDV 3.6 against 1.13). Started in the
    # steady state of the mean, a_w and VDV are the sine's own closed forms; 0.1 % bounds
    # the filter's warping at 5 Hz (< 0.05 %).
    t = np.arange(60 * FS) / FS
    sine = 0.5 * np.sin(2 * np.pi * 5.0 * t)
    gain = abs(metrics.frequency_weighting("Wk", 5.0))
    a_w = metrics.weighted_rms(sine + 9.81, FS, "Wk", method="filter")
    assert a_w == pytest.approx(0.5 * gain / math.sqrt(2), rel=1e-3)
    vdv = metrics.vdv(sine + 9.81, FS, "Wk", method="filter")
    assert vdv == pytest.approx(0.5 * gain * (3 * 60.0 / 8) ** 0.25, rel=1e-3)
    # A record that starts at rest (zero mean) is weighted as before, from rest.
    from scipy import signal

    rest = signal.sosfilt(metrics.weighting_filter("Wk", FS), sine)
    # Whole periods: zero mean to round-off, so the two routes agree to round-off (1e-11 of a
    # weighted 0.5 m/s^2 sine).
    mean = np.mean(sine)
    assert abs(mean) < 1e-12
    np.testing.assert_allclose(metrics.weight_signal(sine, FS), rest, atol=1e-11)


def test_auto_method_takes_the_fft_route_at_low_sample_rates():
    # At 200 Hz (the rig's sample rate) the digital Wk cannot exist (its 100 Hz band limit
    # is the Nyquist frequency): "auto" weights the spectrum exactly. Below 500 Hz it does
    # so too (the bilinear warping costs 25 % at 80 Hz at 256 Hz); from 500 Hz the filter.
    assert metrics.resolve_method("Wk", 200.0) == "fft"
    assert metrics.resolve_method("Wk", 499.0) == "fft"
    assert metrics.resolve_method("Wk", 500.0) == "filter"
    assert metrics.resolve_method("Wf", 10.0) == "filter"  # Wf's highest frequency: 0.63 Hz
    assert metrics.resolve_method("Wk", 200.0, "filter") == "filter"
    with pytest.raises(InputError, match="method"):
        metrics.resolve_method("Wk", 1000.0, "iir")
    fs = 200.0
    for frequency in (1.0, 5.0, 31.5):
        sine = _sine(1.0, frequency, 60.0, fs)  # steady part: the exact weighting
        expected = abs(metrics.frequency_weighting("Wk", frequency)) / math.sqrt(2)
        steady = _steady_part(lambda a: metrics.weighted_rms(a, fs), sine, 2, 30, fs)
        assert steady == pytest.approx(expected, rel=1e-9)
    with pytest.raises(InputError, match="method='fft'"):
        metrics.weighted_rms(sine, fs, method="filter")
    summary = metrics.ride_summary({"seat_acc": sine}, fs)
    assert summary["comfort"]["weighting_method"] == "fft"


def test_metric_inputs_are_checked():
    with pytest.raises(InputError, match="numbers"):
        metrics.rms(["a", "b"])
    with pytest.raises(InputError, match="complex"):
        metrics.rms(np.ones(4) * 1j)
    x = np.ones(1000)
    with pytest.raises(InputError, match="window: integration time must be a number"):
        metrics.running_rms(x, FS, None)
    with pytest.raises(InputError, match="two samples"):
        metrics.running_rms(x, FS, 1e-6)
    with pytest.raises(InputError, match="nperseg"):
        metrics.psd(x, FS, nperseg=True)
    with pytest.raises(InputError, match="two samples"):
        metrics.psd(np.ones(1), FS)
    with pytest.raises(InputError, match="psd:"):
        metrics.psd(x, FS, window="no-such-window")
    f = np.linspace(0, 10, 11)
    with pytest.raises(InputError, match="at_hz"):
        metrics.psd_at(f, f, [np.nan])
    with pytest.raises(InputError, match="at_hz"):
        metrics.psd_at(f, f, [[1.0, 2.0]])
    with pytest.raises(InputError, match="a_wz"):
        metrics.vibration_total_value(0.1, 0.1, -0.2)
    with pytest.raises(InputError, match="multipliers"):
        metrics.vibration_total_value(0.1, 0.1, 0.2, (1.4, 1.4))
    # text is refused, as for the a_w (("1.4", "1.4", "1") had been taken as numbers)
    with pytest.raises(InputError, match=r"multipliers = .*: must be three numbers .*not text"):
        metrics.vibration_total_value(0.1, 0.1, 0.2, ("1.4", "1.4", "1"))
    channels = {"front_left_tire_force": np.ones(100)}
    with pytest.raises(InputError, match="'front_lefft' match no"):
        metrics.ride_summary(channels, FS, static_tire_loads={"front_lefft": 3000.0})


@pytest.mark.parametrize(
    ("call", "message"),
    [
        # Each once escaped as numpy's ValueError or TypeError; the message names the
        # argument, its value or shape, and the rule.
        (
            lambda: metrics.dynamic_load_coefficient(np.ones((2, 50)), [1000, 2000, 3000]),
            r"static_load: shape \(3,\) does not broadcast to the leading axes \(2,\) "
            r"of tire_force \(2, 50\)",
        ),
        (
            lambda: metrics.dynamic_load_coefficient(np.ones(50), "a"),
            "static_load = 'a': must be static tyre loads \\[N\\], not text",
        ),
        (
            lambda: metrics.vibration_total_value([0.1, 0.2], [0.1, 0.2, 0.3], 0.5),
            r"a_wx \(2,\), a_wy \(3,\), a_wz \(\): shapes do not broadcast together",
        ),
        (
            lambda: metrics.frequency_weighting("Wk", "abc"),
            "frequency_hz = 'abc': must be frequencies .* not text",
        ),
        (
            lambda: metrics.frequency_weighting("Wk", 1 + 1j),
            r"frequency_hz = \(1\+1j\): must be real frequencies .* not complex",
        ),
        (
            lambda: metrics.psd_at([0, 1], [1, 2], "x"),
            "at_hz = 'x': must be frequencies .* not text",
        ),
        (
            lambda: metrics.rms([[1, 2], [3]]),
            r"signal = \[\[1, 2\], \[3\]\]: must be numbers in a rectangular array",
        ),
        (
            lambda: metrics.rms([[1 + 1j, 2], [3]]),
            r"signal = .*: must be numbers in a rectangular array",
        ),
        # A mask passed for a signal (a_w of [True, False] * 100 had been 0.09 m/s^2).
        (
            lambda: metrics.weighted_rms(np.array([True, False] * 100), 100.0),
            r"acc = array\(\[ True, .*: must be numbers, not True/False",
        ),
        # Scalars as the arrays: text and bools refused (float() took "1000" and True).
        (lambda: metrics.weighted_rms(np.ones(100), "1000"), "fs: .* number, got '1000'"),
        (lambda: metrics.weighted_rms(np.ones(100), True), "fs: .* number, got True"),
        (lambda: metrics.comfort_reaction("0.5"), "a_w: .* number, got '0.5'"),
        (lambda: metrics.mtvv(np.ones(3000), 1000.0, window="1"), "window: .* got '1'"),
    ],
    ids=[
        "dlc-load-shape",
        "dlc-load-text",
        "vtv-shapes",
        "weighting-text",
        "weighting-complex",
        "psd_at-text",
        "rms-ragged",
        "rms-ragged-complex",
        "signal-bool",
        "fs-text",
        "fs-bool",
        "a_w-text",
        "window-text",
    ],
)
def test_malformed_arguments_raise_input_error(call, message):
    with pytest.raises(InputError, match=message):
        call()


def test_broadcasting_arguments_still_broadcast():
    """The shape checks refuse only what numpy cannot broadcast: a static load per row, one
    load for every row, and a_w arrays that broadcast to a (2, 2) table."""
    force = np.vstack([_sine(400.0, 3.0, 1.0), _sine(200.0, 3.0, 1.0)])
    expected = 400.0 / math.sqrt(2) / 4000.0  # F0 / (sqrt2 W), as above; 1e-12: round-off
    assert metrics.dynamic_load_coefficient(force, [4000.0, 2000.0]) == pytest.approx(
        [expected, expected], rel=1e-12
    )
    assert metrics.dynamic_load_coefficient(force, 4000.0) == pytest.approx(
        [expected, expected / 2], rel=1e-12
    )
    table = metrics.vibration_total_value([0.3, 0.0], 0.0, [[0.4], [0.0]])
    assert table == pytest.approx(np.array([[0.5, 0.4], [0.3, 0.0]]), rel=1e-12)


def test_an_empty_batch_keeps_the_frequency_axis():
    # No realisations (a leading axis of length 0, e.g. seat[mask] with nothing selected):
    # scipy's welch returned the frequencies as an empty (0, n) array, band_psd_table then
    # raised IndexError and psd_at ValueError (np.stack of nothing); ride_summary raised
    # ValueError (max of no lift-off fractions).
    frequency, values = metrics.psd(np.ones((0, 3, 2000)), 100.0)
    assert frequency.shape == (257,) and frequency[1] == 100.0 / 512  # 512-sample segments
    assert values.shape == (0, 3, 257)
    at, table = metrics.band_psd_table(np.ones((0, 2000)), 100.0)
    assert at.tolist() == list(range(1, 11)) and table.shape == (0, 10)
    with pytest.raises(InputError, match=r"seat_acc: shape \(0, 3000\) holds no record"):
        metrics.ride_summary({"seat_acc": np.ones((0, 3000))}, 1000.0)


def test_the_peak_of_a_zero_signal_is_plus_zero():
    # np.maximum(max x, -min x) is -0.0 for an all-zero signal: `simulate --controller
    # passive` had printed the actuator forces' peak as "-0" (and JSON -0.0).
    for value in (metrics.peak(np.zeros(5)), metrics.travel_max(np.zeros((2, 5)))[1]):
        assert value == 0.0 and np.copysign(1.0, value) == 1.0
    summary = metrics.ride_summary({"front_left_actuator_force": np.zeros(5)}, 100.0)
    assert np.copysign(1.0, summary["metrics"]["front_left_actuator_force"]["peak"]) == 1.0
