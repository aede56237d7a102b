"""Random ISO 8608 profiles: Welch PSD vs target, variance, coherence, filter scaling, seeds."""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pytest
from scipy import signal

from ridecast.errors import InputError, RidecastWarning
from ridecast.road import (
    ISO8608_CLASSES,
    ShapingFilterRoad,
    band_variance,
    fit_iso8608,
    iso8608_profile,
    iso8608_profiles,
    isotropic_coherence,
    profile_psd,
    shaping_filter_track,
    track_coherence,
)
from ridecast.road.generate import (
    filter_aliasing,
    generated_band,
    harmonic_grid,
    synthesis_period,
)

DX = 0.05
LONG = 10_000.0  # m: 50 Welch segments of 200 m (resolution 0.005 cycles/m)
FIT_BAND = (0.05, 2.0)


def _fit(track, dx=DX):
    frequency, psd = profile_psd(track, dx)
    return fit_iso8608(frequency, psd, FIT_BAND)


@pytest.mark.parametrize("road_class", ["A", "C", "E", "H"])
def test_harmonic_psd_fit(road_class):
    road = iso8608_profile(road_class, LONG, DX, seed=11)
    target = ISO8608_CLASSES[road_class]
    for track in (road.left, road.right):
        gd0, waviness = _fit(track)
        # issue 3 acceptance: G_d(n0) within 10 %, w within 0.1 over 0.05-2 cycles/m
        assert gd0 == pytest.approx(target, rel=0.10)
        assert waviness == pytest.approx(2.0, abs=0.1)


def test_harmonic_psd_fit_custom_waviness():
    road = iso8608_profile(gd0=5e-4, waviness=2.6, length=LONG, dx=DX, seed=3)
    gd0, waviness = _fit(road.left)
    assert gd0 == pytest.approx(5e-4, rel=0.10)  # acceptance tolerance
    assert waviness == pytest.approx(2.6, abs=0.1)


def test_variance_equals_band_integral_exactly():
    """The harmonic amplitudes carry the exact band power of each bin; over a whole period
    the discrete harmonics are orthogonal, so the sample variance equals the integral of G_d
    over the band (to 1e-9: the chirp z-transform's accuracy is about 1e-10 of the peak)."""
    period = synthesis_period(1.0, 0.011)
    assert period == pytest.approx(8 / 0.011, rel=1e-15)
    n_points = 2**14
    dx = period / n_points  # the profile spans one period exactly
    road = iso8608_profile("D", (n_points - 1) * dx, dx, seed=5, correlation="independent")
    assert harmonic_grid(road.n_points, dx, (0.011, 2.83), ISO8608_CLASSES["D"], 2.0)[0] == period
    expected = band_variance("D")
    assert np.var(road.left) == pytest.approx(expected, rel=1e-9)
    assert np.var(road.right) == pytest.approx(expected, rel=1e-9)
    assert abs(np.mean(road.left)) < 1e-12  # no power at n = 0


def test_a_seed_is_one_road_at_any_spacing_and_length():
    # The harmonics' period depends on the band and on the length's octave, not on dx: the
    # same seed sampled at 2 cm, 1.5 cm and 10 um (speed x dt of three runs) is one road, and
    # a 120 m road is the first 120 m of the 700 m one. Before, the period followed dx and
    # the roads of a speed sweep correlated 0.5-0.8. Tolerance: 1e-9 m, ~1e-7 of the road's
    # peak, above the chirp z-transform's 1e-10 relative accuracy.
    options = dict(seed=4, lateral_class="A")
    base = iso8608_profile("C", 120.0, 0.02, **options)
    finer = iso8608_profile("C", 120.0, 0.015, **options)
    long = iso8608_profile("C", 700.0, 0.02, **options)
    tiny = iso8608_profile("C", 0.3, 1e-5, **options)
    for name in ("left", "right", "left_lateral", "right_lateral"):
        track = getattr(base, name)
        np.testing.assert_allclose(getattr(finer, name)[::4], track[::3], rtol=0, atol=1e-9)
        np.testing.assert_allclose(getattr(long, name)[: track.size], track, rtol=0, atol=1e-9)
        np.testing.assert_allclose(getattr(tiny, name)[::2000], track[:16], rtol=0, atol=1e-9)
    assert np.ptp(base.left) > 0.02  # the premise: a real road, 2 cm and more peak to peak
    # Beyond the period (727 m) the period doubles: another road.
    longer = iso8608_profile("C", 800.0, 0.02, **options)
    assert not np.allclose(longer.left[: base.n_points], base.left, atol=1e-3)


def test_variance_of_band_limited_profile():
    # Another band: the profile's variance follows the band integral, not the full one.
    band = (0.05, 1.0)
    period = synthesis_period(1.0, band[0])  # 160 m; a profile of one period
    road = iso8608_profile("C", period * (1 - 2**-13), period / 2**13, seed=6, band=band)
    # exact over a whole period, as above (the chirp z-transform's ~1e-10)
    assert np.var(road.left) == pytest.approx(band_variance("C", band=band), rel=1e-10)


def test_isotropic_coherence_estimate():
    """Welch magnitude-squared coherence of 24 realisations x 2 km (about 450 segment
    averages) against gamma^2 = (Omega B K1(Omega B))^2."""
    batch = iso8608_profiles("C", 2000.0, DX, realizations=24, track_width=1.6, seed=21)
    frequency, squared = track_coherence(batch.left, batch.right, DX, resolution=0.01)
    model = isotropic_coherence(frequency, 1.6) ** 2
    inside = (frequency >= 0.02) & (frequency <= 1.0)
    # Estimator s.d. ~ sqrt(2) gamma (1 - gamma^2) / sqrt(K) <= 0.03 for K ~ 450, and bias
    # ~ (1 - gamma^2)^2 / K ~ 0.002: 0.06 is two s.d. at the worst frequency.
    assert np.max(np.abs(squared[inside] - model[inside])) < 0.06
    # the estimate is of gamma^2, not gamma: at n = 0.1 gamma = 0.60, gamma^2 = 0.36
    at = np.argmin(np.abs(frequency - 0.1))
    assert abs(squared[at] - 0.36) < 0.06 and abs(squared[at] - 0.60) > 0.15


def test_cross_spectrum_is_real_and_equals_gamma_times_psd():
    """Mixing amplitudes gives the real, positive cross-spectrum gamma G_d (phase blending
    would give a cross-spectrum of the wrong size)."""
    batch = iso8608_profiles("C", 2000.0, DX, realizations=24, seed=22)
    nperseg = 2000
    frequency, cross = signal.csd(batch.left, batch.right, fs=1 / DX, nperseg=nperseg)
    _, auto = signal.welch(batch.left, fs=1 / DX, nperseg=nperseg)
    cross, auto = cross.mean(axis=0), auto.mean(axis=0)
    inside = (frequency >= 0.03) & (frequency <= 0.3)
    ratio = cross[inside] / auto[inside]
    gamma = isotropic_coherence(frequency[inside], 1.6)
    # 24 x 39 segments of 100 m: s.d. of each part of the ratio ~ sqrt((1 - gamma^2) / 2K)
    # <= 0.03 per bin (K ~ 650 effective); 0.11 is ~4 s.d. over the 28 bins, and the mean
    # imaginary part over the bins must vanish (no phase shift between the tracks)
    assert np.max(np.abs(ratio.real - gamma)) < 0.11
    assert np.max(np.abs(ratio.imag)) < 0.11
    assert abs(np.mean(ratio.imag)) < 0.02


def test_coherence_follows_the_waviness():
    """For w != 2 the isotropic surface has the Matern coherence of order w / 2 (for w = 3:
    (1 + x) e^-x), not the w = 2 Bessel form: the generator must use the same as
    ``ridecast.frequency``."""
    batch = iso8608_profiles("C", 2000.0, DX, realizations=24, seed=23, waviness=3.0)
    frequency, cross = signal.csd(batch.left, batch.right, fs=1 / DX, nperseg=2000)
    _, auto = signal.welch(batch.left, fs=1 / DX, nperseg=2000)
    inside = (frequency >= 0.03) & (frequency <= 0.3)
    ratio = (cross.mean(axis=0) / auto.mean(axis=0))[inside].real
    right = isotropic_coherence(frequency[inside], 1.6, waviness=3.0)
    wrong = isotropic_coherence(frequency[inside], 1.6)
    # Per-bin s.d. <= 0.03 (as above), so the mean over 28 bins is good to ~0.01; the two
    # forms differ by 0.08-0.13 over this band.
    assert abs(np.mean(ratio - right)) < 0.03
    assert np.mean(right - wrong) > 0.07
    assert abs(np.mean(ratio - wrong)) > 0.05


def test_full_and_independent_tracks():
    full = iso8608_profile("C", 2000.0, DX, seed=4, correlation="full")
    np.testing.assert_array_equal(full.left, full.right)
    independent = iso8608_profiles(
        "C", 2000.0, DX, realizations=12, seed=4, correlation="independent"
    )
    frequency, squared = track_coherence(independent.left, independent.right, DX, resolution=0.01)
    inside = (frequency >= 0.02) & (frequency <= 2.0)
    # independent tracks: only the estimator's bias ~1/K (K ~ 230) plus scatter
    assert np.mean(squared[inside]) < 0.02
    assert np.max(squared[inside]) < 0.05


def test_seeds_reproduce():
    a = iso8608_profile("B", 500.0, DX, seed=7, lateral_class="A")
    b = iso8608_profile("B", 500.0, DX, seed=7, lateral_class="A")
    c = iso8608_profile("B", 500.0, DX, seed=8, lateral_class="A")
    for name in ("left", "right", "left_lateral", "right_lateral"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
        assert not np.allclose(getattr(a, name), getattr(c, name))
    d = iso8608_profile("B", 500.0, DX, seed=np.random.default_rng(7), lateral_class="A")
    np.testing.assert_array_equal(a.left, d.left)  # a Generator seeded alike is the same


def test_batch_axis_and_first_realisation():
    batch = iso8608_profiles("C", 500.0, DX, realizations=3, seed=9)
    assert batch.left.shape == (3, 10001) and batch.n_realizations == 3
    single = iso8608_profile("C", 500.0, DX, seed=9)
    np.testing.assert_array_equal(batch.realization(0).left, single.left)
    np.testing.assert_array_equal(batch.right[0], single.right)
    assert not np.allclose(batch.left[0], batch.left[1])


@pytest.mark.parametrize("method", ["harmonic", "filter"])
def test_batch_equals_one_realisation_after_another(method):
    # Realisation r draws after r - 1 from the same generator: a batch of 70 (three synthesis
    # batches of 32, the last partial) equals 70 single draws from one Generator, every track.
    options = dict(lateral_class="A", method=method, correlation="independent")
    batch = iso8608_profiles(
        "C", 20.0, DX, realizations=70, seed=np.random.default_rng(3), **options
    )
    rng = np.random.default_rng(3)
    done = []  # the progress callback: fractions of the batch, rising to 1
    again = iso8608_profiles(
        "C", 20.0, DX, realizations=70, seed=3, progress=done.append, **options
    )
    np.testing.assert_array_equal(again.left, batch.left)
    assert done[-1] == 1.0 and np.all(np.diff(done) > 0) and len(done) >= 3
    for r in range(70):
        single = iso8608_profile("C", 20.0, DX, seed=rng, **options)
        for name in ("left", "right", "left_lateral", "right_lateral"):
            np.testing.assert_array_equal(getattr(batch, name)[r], getattr(single, name))


@pytest.mark.parametrize(
    "method, correlation, expected",
    [
        ("harmonic", "isotropic", (0.03432352572208496, -0.0044470121953973,
                                   -0.007022740707659505, 0.004066743435366613)),
        ("harmonic", "full", (0.03564597170098946, 0.017767742236710404,
                              -0.0015434358344770041, 0.0062062296565237865)),
        ("harmonic", "independent", (0.03432352572208496, -0.0068971101632775145,
                                     -0.007022740707659505, -0.005550215489679803)),
        ("filter", "independent", (-0.0014347037179731651, 0.01717965355190896,
                                   0.00416074116363172, 0.005242765908171772)),
    ],
)  # fmt: skip
def test_same_seed_gives_the_same_road_as_before(method, correlation, expected):
    # Reproducibility across versions: heights recorded for seed 11 since the harmonics'
    # period stopped following dx (2026-12-16; any change of the random-number order, e.g.
    # right before left, or of the harmonics, changes them completely); 1e-11 m (1e-9 of the
    # heights) allows for other platforms' FFT and libm rounding in the chirp z-transform.
    road = iso8608_profiles(
        "C", 20.0, DX, realizations=3, seed=11, lateral_class="A", correlation=correlation,
        method=method,
    )  # fmt: skip
    got = (
        road.left[2, 100],
        road.right[2, 200],
        road.left_lateral[1, 50],
        road.right_lateral[2, 300],
    )
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-11)


@pytest.mark.parametrize("method", ["harmonic", "filter"])
def test_lateral_tracks_leave_the_vertical_tracks_of_the_seed(method):
    # full8 and full14 runs with the same seed ride the same vertical roads: the lateral
    # tracks draw from their own streams. (They were drawn interleaved with the vertical
    # ones, so --lateral-road changed realisations 1.. by up to 0.06 m.)
    plain = iso8608_profiles("C", 20.0, DX, realizations=40, seed=5, method=method)
    with_lateral = iso8608_profiles(
        "C", 20.0, DX, realizations=40, seed=5, method=method, lateral_class="A"
    )
    np.testing.assert_array_equal(plain.left, with_lateral.left)
    np.testing.assert_array_equal(plain.right, with_lateral.right)

    # The lateral streams follow the generator's state, for any Generator: a jumped one
    # (numpy's recipe for parallel streams, whose SeedSequence is fresh entropy) gives the
    # same road twice; a part-used one another road than a fresh one.
    def jumped():
        return np.random.Generator(np.random.PCG64(7).jumped())

    options = dict(realizations=3, method=method, lateral_class="A")
    first = iso8608_profiles("C", 20.0, DX, seed=jumped(), **options)
    second = iso8608_profiles("C", 20.0, DX, seed=jumped(), **options)
    np.testing.assert_array_equal(first.left_lateral, second.left_lateral)
    used = np.random.default_rng(5)
    used.random(10)
    other = iso8608_profiles("C", 20.0, DX, seed=used, **options)
    fresh = iso8608_profiles("C", 20.0, DX, seed=5, **options)
    assert not np.allclose(other.left_lateral, fresh.left_lateral)


def test_lateral_tracks():
    road = iso8608_profile("C", LONG, DX, seed=12, lateral_class="A")
    gd0, waviness = _fit(road.left_lateral)
    assert gd0 == pytest.approx(ISO8608_CLASSES["A"], rel=0.10)  # acceptance tolerance
    assert waviness == pytest.approx(2.0, abs=0.1)
    # lateral independent of vertical: coherence estimate at the bias floor (K ~ 100)
    frequency, squared = track_coherence(road.left, road.left_lateral, DX)
    inside = (frequency >= 0.05) & (frequency <= 2.0)
    assert np.mean(squared[inside]) < 0.03


def test_short_profile_keeps_band():
    # 50 m profile: the synthesis period is raised so that dn <= 0.011/8; the variance of
    # a short window is random, but its PSD level is still right on average over 20 roads.
    batch = iso8608_profiles("C", 50.0, DX, realizations=40, seed=13)
    frequency, psd = profile_psd(batch.left, DX, resolution=0.1)
    inside = (frequency >= 0.2) & (frequency <= 2.0)
    ratio = psd[inside] / (256e-6 * (frequency[inside] / 0.1) ** -2)
    # 40 roads x ~9 segments: about 360 averages, s.d. ~5 % per bin; mean over 19 bins
    assert np.mean(ratio) == pytest.approx(1.0, abs=0.1)


# --- shaping filter -------------------------------------------------------------------------


def _filter_psd(frequency, gd0, corner=0.011):
    """PSD of the first-order filter road: G_d(n0) n0^2 / (n^2 + n_c^2)."""
    return gd0 * 0.1**2 / (frequency**2 + corner**2)


@pytest.mark.parametrize("road_class", ["B", "D"])
def test_filter_matches_psd_and_iso_fit(road_class):
    batch = iso8608_profiles(
        road_class, LONG, DX, realizations=4, seed=31, method="filter", correlation="independent"
    )
    target = ISO8608_CLASSES[road_class]
    frequency, psd = profile_psd(batch.left, DX)
    inside = (frequency >= 0.05) & (frequency <= 2.0)
    ratio = psd[inside] / _filter_psd(frequency[inside], target)
    # factor-2 trap: the ratio must be 1, not 2. 4 x 99 segment averages: s.d. ~5 % per
    # bin, and the mean over ~400 bins is within 1 %; 3 % allows the Hann leakage at 0.05.
    assert np.mean(ratio) == pytest.approx(1.0, abs=0.03)
    gd0, waviness = fit_iso8608(frequency, psd, FIT_BAND)
    # acceptance tolerance; the n_c = 0.011 corner lowers the fit by ~4 % at most
    assert gd0 == pytest.approx(target, rel=0.10)
    assert waviness == pytest.approx(2.0, abs=0.1)


def test_filter_aliasing_matches_the_sampled_psd():
    # The sampled filter road's PSD over ISO 8608: about (pi n dx / sin(pi n dx))^2 (the n^-2
    # tail folded in), exactly the AR(1) spectrum's ratio. At dx = 0.25 m that is x 1.23-2.3
    # over 1-1.9 cycles/m, measured by Welch on an independent road.
    dx = 0.25
    with pytest.warns(RidecastWarning, match="folds into the samples"):
        batch = iso8608_profiles(
            "C", LONG, dx, realizations=4, seed=34, method="filter", correlation="independent"
        )
    frequency, psd = profile_psd(batch.left, dx)
    upper = (frequency >= 1.0) & (frequency <= 1.9)
    factor = np.array([filter_aliasing(n, dx) for n in frequency[upper]])
    assert factor.min() > 1.2 and factor.max() > 2.0  # a test of the factor, not of 1
    iso = 256e-6 * 0.1**2 / frequency[upper] ** 2
    ratio = psd[upper] / (iso * factor)
    # 4 x 99 Welch averages: ~5 % per bin, the mean over ~180 bins ~0.4 %; 3 % allows the
    # Hann window's leakage.
    assert np.mean(ratio) == pytest.approx(1.0, abs=0.03)
    assert filter_aliasing(2.0, dx) == np.inf  # at the Nyquist frequency: no continuous PSD
    # Its limits: the folding formula for n >> n_c (2.83 cycles/m at 5 cm: 1.06856, exact
    # 1.06854), the corner's roll-off n^2 / (n^2 + n_c^2) as dx -> 0, both to 1e-4.
    phase = np.pi * 2.83 * 0.05
    assert filter_aliasing(2.83, 0.05) == pytest.approx((phase / np.sin(phase)) ** 2, rel=1e-4)
    assert filter_aliasing(1.0, 1e-6, corner=0.5) == pytest.approx(1 / 1.25, rel=1e-4)


def test_filter_aliasing_warning_and_its_advice():
    # Default band top 2.83 cycles/m: dx = 0.1 m lifts the PSD by (0.889 / sin 0.889)^2 - 1
    # = 31 %; the advised dx keeps it within 10 % and one just above does not.
    with pytest.warns(
        RidecastWarning,
        match=r"31 % above ISO 8608 at 2\.83 cycles/m.*"
        r"dx <= 0\.0598 m keeps it within 10 %",
    ):
        iso8608_profile("C", 100.0, 0.1, seed=1, method="filter")
    assert filter_aliasing(2.83, 0.0598) - 1.0 < 0.10 < filter_aliasing(2.83, 0.0599) - 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        iso8608_profile("C", 5.98, 0.0598, seed=1, method="filter")
        iso8608_profile("C", 100.0, 0.5, seed=1, band=(0.011, 0.3), method="filter")  # x 1.08
    with pytest.warns(RidecastWarning, match="folds into the samples"):
        iso8608_profile("C", 6.0, 0.06, seed=1, method="filter")
    with pytest.warns(RidecastWarning, match="31 % above ISO 8608 at 2.83"):
        ShapingFilterRoad("C", dx=0.1)  # a stream has no band: checked at the default's top
    # A corner of 0.5 cycles/m rolls the PSD off 3 % below ISO 8608 at 2.83 cycles/m: 28 %.
    with pytest.warns(RidecastWarning, match="28 % above ISO 8608 at 2.83"):
        iso8608_profile("C", 100.0, 0.1, seed=1, method="filter", band=(0.5, 2.83))


def test_filter_variance():
    # Stationary variance pi G_d(n0) n0^2 / (2 n_c): exact for the AR(1) recursion.
    batch = iso8608_profiles(
        "C", LONG, DX, realizations=8, seed=32, method="filter", correlation="independent"
    )
    expected = np.pi * 256e-6 * 0.01 / (2 * 0.011)
    # correlation length 1/(2 pi n_c) = 14.5 m: ~350 independent lengths per 10 km, 16
    # tracks -> s.d. of the variance estimate ~ sqrt(2/5600) = 2 %; 6 % is 3 s.d.
    variance = np.mean(np.var(np.concatenate([batch.left, batch.right]), axis=1))
    assert variance == pytest.approx(expected, rel=0.06)


def test_filter_isotropic_coherence():
    batch = iso8608_profiles("C", 2000.0, DX, realizations=24, seed=33, method="filter")
    frequency, squared = track_coherence(batch.left, batch.right, DX, resolution=0.01)
    model = isotropic_coherence(frequency, 1.6) ** 2
    inside = (frequency >= 0.02) & (frequency <= 1.0)
    assert np.max(np.abs(squared[inside] - model[inside])) < 0.06  # budget as harmonic test
    _, psd_right = profile_psd(batch.right, DX)
    freq, psd_left = profile_psd(batch.left, DX)
    band = (freq >= 0.05) & (freq <= 2.0)
    # mixing keeps the right track's PSD: G_rr = (gamma^2 + 1 - gamma^2) G
    assert np.mean(psd_right[band] / psd_left[band]) == pytest.approx(1.0, abs=0.05)


def test_stream_in_chunks():
    stream = ShapingFilterRoad("C", dx=DX, seed=41)
    chunks = [stream.next(997) for _ in range(200)]
    left = np.concatenate([c[0] for c in chunks])
    frequency, psd = profile_psd(left, DX)
    inside = (frequency >= 0.05) & (frequency <= 2.0)
    # 200 x 997 x 0.05 m = 9.97 km, one track: ~100 segments, s.d. ~10 % per bin and ~1 %
    # on the mean over ~400 bins; 5 % allows Hann leakage at the low end
    ratio = psd[inside] / _filter_psd(frequency[inside], 256e-6)
    assert np.mean(ratio) == pytest.approx(1.0, abs=0.05)
    assert stream.distance == pytest.approx(200 * 997 * DX)
    # continuity across chunk boundaries: the lag-1 correlation is a = exp(-2 pi n_c dx)
    a = np.exp(-2 * np.pi * 0.011 * DX)
    boundary = np.array([(c0[0][-1], c1[0][0]) for c0, c1 in itertools.pairwise(chunks)])
    increments = boundary[:, 1] - a * boundary[:, 0]
    sd = np.sqrt(np.pi * 256e-6 * 0.01 / 0.022 * (1 - a * a))
    assert np.std(increments) == pytest.approx(sd, rel=0.2)  # 199 samples: s.d. 5 %
    full = ShapingFilterRoad("C", dx=DX, seed=1, correlation="full").next(10)
    np.testing.assert_array_equal(full[0], full[1])
    # a count that is no number was a bare ValueError / TypeError / OverflowError
    for count in ("a", None, float("nan"), float("inf"), 2.5, 0, True):
        with pytest.raises(InputError, match=r"^count = .*: must be a positive integer$"):
            stream.next(count)
    assert stream.next(3.0)[0].shape == (3,) and stream.next(np.int64(2))[0].shape == (2,)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"road_class": "X"}, "road class"),
        ({"road_class": "C", "length": 10.01, "dx": 0.05}, "whole multiple"),
        ({"road_class": "C", "dx": -1.0}, "dx"),
        ({"road_class": "C", "correlation": "partial"}, "correlation"),
        ({"road_class": "C", "method": "fft"}, "method"),
        ({"road_class": "C", "band": (2.0, 1.0)}, "band"),
        ({"road_class": "C", "length": 100.0, "dx": 1.0, "band": (0.6, 2.0)}, "Nyquist"),
        # a tiny lower limit needed 1.6e8 samples and ended in "not enough memory"
        ({"road_class": "C", "band": (1e-6, 2.83)}, r"band\[0\] = 1e-06 cycles/m: below 0.001"),
        ({"road_class": "C", "length": 5e6, "band": (1e-3, 2.83)}, "synthesis period"),
        ({"road_class": "C", "method": "filter", "waviness": 2.5}, "w = 2"),
        # w = 50 gave 2e23 mm RMS, G_d(n0) = 1e10 m^3 130 km: slips, refused
        ({"road_class": "C", "waviness": 50.0}, r"must be in \(0, 6\]"),
        ({"gd0": 1e10}, "beyond ISO 8608's roughest class H"),
        ({"road_class": "C", "seed": 1.5}, "seed"),
        # the lateral level's errors named the vertical one ("road class 'Q'", "gd0 = -1.0")
        ({"road_class": "C", "lateral_class": "Q"}, r"^lateral_class 'Q': must be one of"),
        ({"road_class": "C", "lateral_gd0": -1.0}, r"^lateral_gd0 = -1.0: must be a positive"),
        ({"road_class": "C", "lateral_gd0": "x"}, r"^lateral_gd0 = 'x': must be a positive"),
        ({"road_class": "Q"}, r"^road class 'Q': must be one of"),
        ({"road_class": "C", "gd0": -1.0}, r"^gd0 = -1.0: must be a positive"),
    ],
)
def test_bad_arguments(kwargs, match):
    options = {"length": 100.0, "dx": DX, **kwargs}
    with pytest.raises(InputError, match=match):
        iso8608_profile(**options)


def test_no_seed_is_the_default_seed_not_fresh_entropy():
    # "Randomness only through explicit seeds": a road asked for without a seed is the
    # DEFAULT_SEED road, the same every call (it was a different road every run).
    from ridecast.names import DEFAULT_SEED

    first = iso8608_profile("C", length=100.0, dx=0.05)
    again = iso8608_profile("C", length=100.0, dx=0.05)
    seeded = iso8608_profile("C", length=100.0, dx=0.05, seed=DEFAULT_SEED)
    np.testing.assert_array_equal(first.left, again.left)
    np.testing.assert_array_equal(first.left, seeded.left)


def test_every_level_has_the_one_upper_bound():
    # The vertical level was refused above 1 m^3; the lateral level and the stream took
    # 1e10 m^3 (lateral tracks of -100 km, a stream of 48 km RMS).
    with pytest.raises(InputError, match=r"^lateral_gd0 = 10000000000.0 m\^3: above 1, beyond"):
        iso8608_profile("C", 100.0, DX, lateral_gd0=1e10)
    with pytest.raises(InputError, match=r"^gd0 = 10000000000.0 m\^3: above 1, beyond"):
        ShapingFilterRoad(gd0=1e10, dx=DX)
    with pytest.raises(InputError, match=r"^gd0 = 10000000000.0 m\^3: above 1, beyond"):
        shaping_filter_track(np.random.default_rng(1), 10, DX, 1e10)
    # class H's mean and the bound itself are taken
    assert iso8608_profile("C", 100.0, DX, lateral_gd0=1.0).has_lateral
    ShapingFilterRoad("H", dx=DX)


def test_the_filter_corner_has_a_floor():
    # A corner of 1e-9 cycles/m gave a variance pi G_d n0^2 / (2 n_c) of 4000 m^2 (63 m
    # RMS) without a word; 1e-3 cycles/m (1 km wavelengths) is the documented floor.
    with pytest.raises(InputError, match=r"^band\[0\] \(the corner\) = 1e-09 cycles/m: below"):
        iso8608_profile("C", 100.0, DX, method="filter", band=(1e-9, 1.0))
    with pytest.raises(InputError, match=r"^corner = 1e-09 cycles/m: below 0.001"):
        ShapingFilterRoad("C", dx=DX, corner=1e-9)
    with pytest.raises(InputError, match=r"^corner = 1e-09 cycles/m: below 0.001"):
        shaping_filter_track(np.random.default_rng(1), 10, DX, 256e-6, corner=1e-9)
    # At the floor the stationary variance is the formula's: class C, 63 mm RMS.
    rms = np.sqrt(np.pi * 256e-6 * 0.1**2 / (2 * 1e-3))
    assert rms == pytest.approx(0.0634, abs=1e-4)
    track = shaping_filter_track(np.random.default_rng(2), 4000, 10.0, 256e-6, corner=1e-3)
    assert np.std(track) == pytest.approx(rms, rel=0.15)  # 4000 samples, a = 0.94


@pytest.mark.parametrize("method", ["harmonic", "filter"])
def test_the_track_width_is_bounded(method):
    # 1e9 m was taken; with the filter's isotropic tracks the padding of 100 B / dx samples
    # asked for gigabytes at B = 1e5 m and ended in an out-of-memory message.
    with pytest.raises(InputError, match=r"^track_width = 100000.0: must be in \(0, 10\] m"):
        iso8608_profile("C", 100.0, DX, track_width=1e5, method=method)
    assert iso8608_profile("C", 100.0, DX, track_width=10.0, method=method).track_width == 10.0


def test_a_band_clipped_at_the_nyquist_frequency_warns():
    # dx = 0.5 m holds 0.011-1 cycles/m of the default 0.011-2.83: it was said only in the
    # description (the CSV comment).
    with pytest.warns(RidecastWarning, match=r"the road holds 0.011-1 cycles/m") as record:
        road = iso8608_profile("C", 100.0, 0.5, seed=1)
    # The advice is rounded down, so that it keeps the band (0.5 / 2.83 = 0.17668: "0.177"
    # had still clipped).
    assert len(record) == 1 and "dx <= 0.176 m keeps the whole band" in str(record[0].message)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        iso8608_profile("C", 17.6, 0.176, seed=1)  # the advice taken: no clip, no warning
    # A bound already of three digits stays (0.5 / 100 = 0.005 had been advised as 0.00499).
    assert generated_band((0.011, 100.0), 0.005) == (0.011, 100.0)
    with pytest.warns(RidecastWarning, match=r"dx <= 0\.005 m keeps the whole band"):
        iso8608_profile("C", 1.0, 0.01, band=(0.011, 100.0), seed=1)
    with pytest.raises(InputError, match=r"corner = -1: must be a finite number > 0"):
        ShapingFilterRoad("C", dx=0.1, corner=-1)  # had said "band = (-1.0, -2.0)"
    with pytest.raises(InputError, match=r"realizations = inf: must be a positive integer"):
        iso8608_profiles("C", 10.0, 0.1, realizations=float("inf"))  # OverflowError
    assert generated_band((0.011, 2.83), 0.5) == (0.011, 1.0)
    assert generated_band((0.011, 2.83), 0.05) == (0.011, 2.83)  # no clip, no warning
    assert generated_band((0.011, 2.83), 0.5, "filter") == (0.011, 2.83)  # not band-limited
    frequency, psd = profile_psd(road.left, 0.5)
    assert psd[frequency > 1.0].size == 0  # nothing above the Nyquist frequency to hold
    # No band to clip, but the filter's spectrum folds into the samples (see below).
    with pytest.warns(RidecastWarning, match=r"2\.83 cycles/m lies above its Nyquist frequency 1 "):
        iso8608_profile("C", 100.0, 0.5, seed=1, method="filter")


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        # each was a bare ValueError or TypeError
        ({"waviness": "x"}, "waviness = 'x': must be a number"),
        ({"track_width": "x"}, "track_width = 'x': must be a number [m]"),
        ({"length": "x"}, "length = 'x': must be a number [m]"),
        ({"dx": "x"}, "dx = 'x': must be a number [m]"),
        ({"realizations": "x"}, "realizations = 'x': must be a positive integer"),
    ],
)
def test_arguments_that_are_no_numbers_are_input_errors(kwargs, message):
    with pytest.raises(InputError) as info:
        iso8608_profiles("C", **{"length": 100.0, "dx": DX, **kwargs})
    assert str(info.value) == message
    with pytest.raises(InputError, match=r"^corner = 'x': must be a number \[cycles/m\]$"):
        ShapingFilterRoad("C", dx=DX, corner="x")
    with pytest.raises(InputError, match=r"^dx = 'x': must be a number \[m\]$"):
        ShapingFilterRoad("C", dx="x")
    # a numpy integer is an integer
    assert iso8608_profiles("C", 10.0, DX, realizations=np.int64(2)).n_realizations == 2
