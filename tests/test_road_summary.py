"""The road summary: unbiased fit on short roads, the generation's band and coherence model,
coherence estimates that average enough segments, the grade removed."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy import special

from ridecast.errors import InputError, RidecastWarning
from ridecast.road import (
    RoadProfile,
    fit_iso8608,
    iso8608_profile,
    iso8608_profiles,
    isotropic_coherence,
    profile_psd,
    road_summary,
    track_coherence,
)

CLASS_C = 256e-6  # m^3


def test_fit_is_unbiased_on_short_roads():
    # A 100 m road is one Welch segment: each estimate is G chi^2_nu / nu with few degrees of
    # freedom, and a straight line through ln P is low by E[ln chi^2_nu / nu] (about 0.76
    # at nu = 4; measured 0.79 over these seeds with that fit). The maximum-likelihood fit
    # is unbiased: the mean over 48 seeds is within 2.5 of its standard errors (4.5 %).
    estimates = [
        road_summary(iso8608_profile("C", 100.0, 0.05, track_width=1.6, seed=seed))["estimated_gd0"]
        / CLASS_C
        for seed in range(48)
    ]
    standard_error = np.std(estimates, ddof=1) / np.sqrt(len(estimates))
    assert abs(np.mean(estimates) - 1.0) < 2.5 * standard_error + 0.02  # + Hann leakage


def test_fit_of_exact_spectrum_and_scaled_chi_square():
    # Exact PSD values: the fit returns them. Values times a chi^2_2 / 2 variable (one
    # segment, no averaging): the mean over many draws is unbiased; the log fit is not.
    n = np.linspace(0.01, 2.0, 400)
    exact = 1e-4 * (n / 0.1) ** -2.3
    gd0, waviness = fit_iso8608(n, exact, (0.05, 2.0))
    # exact data: the root finder returns them to round-off (measured 1e-15)
    assert gd0 == pytest.approx(1e-4, rel=1e-8) and waviness == pytest.approx(2.3, abs=1e-8)
    rng = np.random.default_rng(5)
    fits = np.array([fit_iso8608(n, exact * rng.exponential(size=n.size)) for _ in range(400)])
    assert np.mean(fits[:, 0]) / 1e-4 == pytest.approx(1.0, abs=0.03)  # s.e. ~0.5 %
    assert np.mean(fits[:, 1]) == pytest.approx(2.3, abs=0.02)
    # A straight line through ln P is off by exp(E ln(chi^2_2 / 2)) = exp(psi(1)) = 0.56.
    log_fits = [
        np.exp(np.polyfit(np.log(n / 0.1), np.log(exact * rng.exponential(size=n.size)), 1)[1])
        for _ in range(100)
    ]
    # the mean of 100 log fits scatters by ~1 % (measured 0.9 % over sets of 100); 10 % keeps
    # 0.56 apart from 1
    assert np.mean(log_fits) / 1e-4 == pytest.approx(np.exp(special.digamma(1.0)), rel=0.1)


def test_fit_keeps_to_the_generated_band():
    # A road generated over 0.1-2.83 cycles/m has no content at 0.05-0.1: a fit over the
    # default 0.05-2 cycles/m gave G_d(n0) = 2.6e-7 (class A) and w = -1.7.
    for band in ((0.1, 2.83), (0.011, 1.0), (1.0, 100.0)):
        with warnings.catch_warnings():  # 1-100 cycles/m is clipped at 10 (dx = 5 cm)
            warnings.simplefilter("ignore", RidecastWarning)
            summaries = [
                road_summary(iso8608_profile("C", 1000.0, 0.05, seed=seed, band=band), band=band)
                for seed in range(8)
            ]
        # 8 roads of 1 km: scatter of the mean ~3 % (0.1-2 octaves) to ~10 % (1-2 octave)
        gd0 = np.mean([s["estimated_gd0"] for s in summaries]) / CLASS_C
        waviness = np.mean([s["estimated_waviness"] for s in summaries])
        assert gd0 == pytest.approx(1.0, abs=0.15), band
        assert waviness == pytest.approx(2.0, abs=0.15), band
        assert summaries[0]["fit_band"][0] >= min(band[0], 1.0)


def test_coherence_rows_only_where_the_road_has_content():
    # Outside a generated band there is nothing to estimate (the rows at 0.05-0.2 cycles/m of
    # a 0.3-2.83 band compared noise with the model); a road too short for 16 segments of 16
    # samples gives no rows (one 10 m segment gave "1.000, model 0.000").
    band = (0.3, 2.83)
    summary = road_summary(iso8608_profile("C", 1000.0, 0.05, seed=1, band=band), band=band)
    assert [row["spatial_frequency"] for row in summary["coherence"]] == [0.5, 1.0]
    assert summary["fit_band"][0] > band[0]  # two bins inside the band's edge
    with pytest.warns(RidecastWarning, match="clipped at the Nyquist frequency"):
        road = iso8608_profile("C", 10.0, 0.5, seed=1)
    short = road_summary(road)
    assert short["coherence_segments"] < 16 and short["coherence"] == []


def test_coherence_of_independent_short_roads_is_near_zero():
    # One 100 m segment gave a squared coherence of exactly 1 for independent tracks; the
    # summary now shortens the segments to average at least 16 (bias ~1/16) and reports
    # only frequencies two bins up.
    rows = []
    for seed in range(10):
        road = iso8608_profile("C", 100.0, 0.05, seed=seed, correlation="independent")
        summary = road_summary(road, correlation="independent", track_width=1.6)
        assert summary["coherence_segments"] >= 16
        rows.append([row["squared_coherence_estimate"] for row in summary["coherence"]])
        assert all(row["model_squared_coherence"] == 0.0 for row in summary["coherence"])
    assert 0 < len(rows[0]) and np.max(np.mean(rows, axis=0)) < 0.15


@pytest.mark.parametrize(("correlation", "waviness"), [("isotropic", 3.0), ("full", 2.0)])
def test_model_coherence_is_the_generated_one(correlation, waviness):
    road = iso8608_profile(
        "C", 2000.0, 0.05, seed=1, correlation=correlation, waviness=waviness, track_width=1.6
    )
    summary = road_summary(road, correlation=correlation, waviness=waviness)
    for row in summary["coherence"]:
        n = row["spatial_frequency"]
        model = isotropic_coherence(n, 1.6, waviness=waviness) if correlation != "full" else 1.0
        assert row["model_coherence"] == pytest.approx(float(model))
        # 2 km, 19 segments of 200 m: the estimate scatters by ~0.1 about the model
        assert row["squared_coherence_estimate"] == pytest.approx(float(model) ** 2, abs=0.2)


def test_grade_is_removed():
    road = iso8608_profile("C", 2000.0, 0.05, seed=3, track_width=1.6)
    graded = RoadProfile(
        road.distance, road.left + 0.03 * road.distance, road.right, track_width=1.6
    )
    flat, steep = road_summary(road), road_summary(graded)
    # the grade enters only least-squares lines: round-off; the fit's 1e-6 allows its root
    # finder's tolerance
    assert steep["grade_left"] == pytest.approx(flat["grade_left"] + 0.03, abs=1e-12)
    assert steep["rms_left"] == pytest.approx(flat["rms_left"], rel=1e-9)
    # Each Welch segment's least-squares line is removed: the grade leaves no trace.
    assert steep["estimated_gd0"] == pytest.approx(flat["estimated_gd0"], rel=1e-6)
    assert steep["estimated_waviness"] == pytest.approx(flat["estimated_waviness"], abs=1e-6)


def test_text_summary_shows_lateral_tracks_and_grade(tmp_path, capsys):
    from ridecast.cli import main

    argv = ["road", "--class", "C", "--length", "500", "--seed", "2", "--lateral-class", "A"]
    assert main(argv) == 0
    assert "lateral tracks: G_d(n0) = " in capsys.readouterr().out
    road = iso8608_profile("C", 500.0, 0.05, seed=2, track_width=1.6)
    graded = RoadProfile(
        road.distance, road.left + 0.03 * road.distance, road.right + 0.03 * road.distance
    )
    graded.to_csv(tmp_path / "graded.csv")
    assert main(["road", "--input", str(tmp_path / "graded.csv")]) == 0
    text = capsys.readouterr().out
    assert "about a grade of 3.00 % / 3.00 %" in text and "class C" in text


def test_the_class_comes_with_its_spread_and_honest_warnings():
    # A 3 m road read "class E, w = 3.0" and a 5 m one "class B" with no word of doubt; a
    # 2.9-3 cycles/m band "class H". The 2-s.d. range of G_d(n0) (roughness_spread, checked
    # against 80 roads a length in its docstring) now spans the classes the road allows.
    long = road_summary(iso8608_profile("C", 1000.0, 0.05, seed=1), band=(0.011, 2.83))
    assert long["estimated_class_range"] == ["C", "C"] and long["warnings"] == []
    low, high = long["estimated_gd0_range"]
    assert low < CLASS_C < high and high / low < 1.6  # +-2 s.d. of 0.11 in ln G_d
    short = road_summary(iso8608_profile("C", 3.0, 0.01, seed=1), band=(0.011, 2.83))
    assert short["estimated_class_range"] == ["A", "H"]
    assert any("extrapolated to n0 = 0.1" in w for w in short["warnings"])
    narrow = road_summary(
        iso8608_profile("C", 200.0, 0.05, seed=1, band=(2.9, 3.0)), band=(2.9, 3.0)
    )
    assert any(w.startswith("w = ") and "not meaningful" in w for w in narrow["warnings"])


def test_a_road_too_short_or_too_flat_to_estimate_says_so():
    # It used to say "fit band (13.34, -10.50) cycles/m: fewer than 3 PSD estimates"; then
    # the summary was an error. Now the estimates are None and a warning says why (as
    # ride_summary's figures a record cannot give); the RMS is still the road's.
    road = iso8608_profile("C", 1.0, 0.01, seed=1)
    summary = road_summary(road, band=(0.011, 2.83))
    assert summary["warnings"][0].startswith("the road is too short for its roughness: 1 m")
    assert summary["warnings"][0].endswith("G_d(n0), w and the class are not estimated")
    for key in ("fit_band", "estimated_gd0", "estimated_waviness", "estimated_class"):
        assert summary[key] is None
    assert summary["estimated_gd0_range"] is None and summary["estimated_class_range"] is None
    assert summary["rms_left"] > 0.0
    flat = road_summary(iso8608_profile(None, 1e3, 0.05, gd0=1e-30, seed=1, lateral_class="A"))
    assert flat["estimated_gd0"] is None and "no roughness there" in flat["warnings"][0]
    # the lateral tracks, rough, are still estimated (1 km: 2 s.d. of ln G_d are 0.16)
    assert flat["estimated_lateral_gd0"] == pytest.approx(16e-6, rel=0.2)


def test_the_spread_is_the_scatter_of_gaussian_roads():
    # Independent reference: the scatter of ln G_d(n0) over 40 Gaussian roads (the shaping
    # filter's, both tracks alike, the case roughness_spread models) of 300 m. With 40 roads
    # the sample s.d. itself scatters by ~11 %: 20 % allows 1.8 of those (the formula without
    # the Hann leakage predicted 0.115 here, 24 % under).
    estimates, predicted = [], []
    for seed in range(40):
        road = iso8608_profile("C", 300.0, 0.05, seed=seed, method="filter", correlation="full")
        summary = road_summary(road)
        estimates.append(np.log(summary["estimated_gd0"]))
        low, high = summary["estimated_gd0_range"]
        predicted.append(np.log(high / low) / 4.0)
    assert np.std(estimates, ddof=1) == pytest.approx(np.mean(predicted), rel=0.2)


def test_a_batch_narrows_the_range_by_its_roads():
    # A batch's PSD averages all its roads' segments: 16 roads have 16 times the degrees
    # of freedom, so the spread is a quarter of one road's (it was one road's). Identical
    # tracks, so that the tracks' coherence (1) is the same in both.
    single = road_summary(iso8608_profile("C", 300.0, 0.05, seed=1, correlation="full"))
    batch = road_summary(
        iso8608_profiles("C", 300.0, 0.05, realizations=16, seed=1, correlation="full")
    )

    def spread(summary):
        low, high = summary["estimated_gd0_range"]
        return np.log(high / low)

    assert spread(batch) / spread(single) == pytest.approx(0.25, rel=1e-9)


def test_the_spread_of_two_independent_tracks_is_narrower():
    # The fit averages the two tracks: independent ones halve each bin's variance, which
    # the range now takes from their measured coherence. Against the scatter of 40
    # Gaussian roads of 1 km (the sample s.d. scatters by ~11 %: 20 % allows 1.8 of
    # those); the one-track formula predicted 0.081 here, 1.3 times the scatter.
    estimates, predicted = [], []
    for seed in range(40):
        road = iso8608_profile(
            "C", 1000.0, 0.05, seed=seed, method="filter", correlation="independent"
        )
        summary = road_summary(road)
        estimates.append(np.log(summary["estimated_gd0"]))
        low, high = summary["estimated_gd0_range"]
        predicted.append(np.log(high / low) / 4.0)
    assert np.std(estimates, ddof=1) == pytest.approx(np.mean(predicted), rel=0.2)
    assert np.mean(predicted) < 0.07  # the premise: narrower than one track's 0.081


def test_bad_spacings_bands_and_indices_are_input_errors():
    # profile_psd(dx=0) was a ZeroDivisionError, a text fit band a TypeError and
    # realization(1.5) an IndexError.
    with pytest.raises(InputError, match=r"^dx = 0.0: must be a positive sample spacing \[m\]$"):
        profile_psd(np.zeros(100), 0)
    with pytest.raises(InputError, match=r"^dx = 'x': must be a number \[m\]$"):
        track_coherence(np.zeros(100), np.zeros(100), "x")
    road = iso8608_profile("C", 100.0, 0.05, seed=1)
    with pytest.raises(InputError, match=r"^fit_band = 'x': must be two numbers"):
        road_summary(road, fit_band="x")
    with pytest.raises(InputError, match=r"^fit band = 'x': must be two numbers"):
        fit_iso8608([0.1, 0.2, 0.3], [1.0, 1.0, 1.0], band="x")
    batch = iso8608_profiles("C", 10.0, 0.05, realizations=2, seed=1)
    with pytest.raises(InputError, match=r"^realization index 1.5: must be an integer in 0..1$"):
        batch.realization(1.5)
    np.testing.assert_array_equal(batch.realization(np.int64(1)).left, batch.left[1])
    with pytest.raises(InputError, match=r"^track_width = 'x': must be a number \[m\]$"):
        RoadProfile([0.0, 1.0], [0.0, 0.0], [0.0, 0.0], track_width="x")


def test_a_road_sampled_too_coarsely_is_not_called_too_short():
    # A road file with distances in mm (dx = 50 m, 1000 km of road) read "the road is too
    # short for its roughness: 1e+06 m"; so did 4 km generated at dx = 20 m. No length helps
    # (Welch segments stay within 100-200 m): the spacing is at fault, and the warning says so.
    road = iso8608_profile("C", 1000.0, 0.05, seed=1)
    in_mm = RoadProfile(road.distance * 1e3, road.left, road.right)
    warning = road_summary(in_mm)["warnings"][0]
    assert warning.startswith(
        "the road is sampled too coarsely for its roughness: dx = 50 m holds spatial "
        "frequencies up to 1/(2 dx) = 0.01 cycles/m, below the fit band 0.05-2 cycles/m"
    )
    assert "dx <= 0.25 m covers the fit band (distances in mm? they must be in m)" in warning
    assert "too short" not in warning
    with pytest.warns(RidecastWarning, match="clipped at the Nyquist"):
        coarse = iso8608_profile("C", 4000.0, 20.0, seed=1)
    summary = road_summary(coarse, band=(0.011, 0.025))
    assert summary["warnings"][0].startswith("the road is sampled too coarsely")
    assert "in mm?" not in summary["warnings"][0]  # a generated road's units are right
    assert summary["estimated_gd0"] is None
    # a short road is still too short
    assert road_summary(iso8608_profile("C", 1.0, 0.01, seed=1))["warnings"][0].startswith(
        "the road is too short for its roughness"
    )


def test_a_road_whose_nyquist_frequency_is_the_fit_bands_end_is_sampled_too_coarsely():
    # 20 km at dx = 10 m (Nyquist 0.05 cycles/m, the fit band's lower end) had read "the
    # road is too short for its roughness: 19990 m": Welch segments stay within 100-200 m,
    # so no length gives more than one estimate in the band. At dx = 8 m the fit is made.
    road = iso8608_profile("C", 1000.0, 0.05, seed=1)
    for dx, coarse in ((10.0, True), (9.0, True), (8.0, False)):
        x = np.arange(0.0, 20000.0, dx)
        stretched = RoadProfile(
            x,
            np.interp(x, road.distance * 20, road.left),
            np.interp(x, road.distance * 20, road.right),
        )
        summary = road_summary(stretched)
        assert (summary["estimated_gd0"] is None) == coarse, dx
        assert not any("too short" in w for w in summary["warnings"])
        if coarse:
            assert summary["warnings"][0].startswith(
                f"the road is sampled too coarsely for its roughness: dx = {dx:g} m holds "
                f"spatial frequencies up to 1/(2 dx) = {0.5 / dx:.3g} cycles/m, too little of "
                "the fit band 0.05-2 cycles/m, whatever its length"
            )
    # a generated band below the fit band, fitted on a long road at this dx (four estimates
    # in 0.021-0.040 cycles/m), is too short on 150 m, not too coarsely sampled
    x = np.arange(0.0, 150.0, 11.0)
    short = RoadProfile(
        x, np.interp(x, road.distance, road.left), np.interp(x, road.distance, road.right)
    )
    warning = road_summary(short, band=(0.011, 0.05))["warnings"][0]
    assert warning.startswith("the road is too short for its roughness"), warning


def test_a_profile_not_uniformly_spaced_says_where():
    # One dropped sample in a long file had been "not uniformly spaced; resample it", with
    # nothing to find it by; the step furthest from the median is named with its distance.
    road = iso8608_profile("C", 100.0, 0.05, seed=1)
    keep = np.ones(road.distance.size, dtype=bool)
    keep[1234] = False  # then sample 1235, counted from 1, follows a double step
    gappy = RoadProfile(road.distance[keep], road.left[keep], road.right[keep])
    with pytest.raises(InputError, match=r"median 0\.05 m: 0\.1 m after 61\.65 m, sample 1235\)"):
        road_summary(gappy)


def test_mismatched_tracks_and_estimates_are_input_errors():
    # Both were bare numpy errors ("operands could not be broadcast", a boolean index of
    # the wrong length) that named neither argument.
    with pytest.raises(InputError, match=r"^left track has shape \(100,\) and right \(90,\)"):
        track_coherence(np.zeros(100), np.zeros(90), 0.1)
    with pytest.raises(InputError, match=r"^spatial_frequency has shape \(4,\) and psd \(3,\)"):
        fit_iso8608([0.1, 0.2, 0.3, 0.4], [1.0, 1.0, 1.0])


def test_a_flat_track_has_no_coherence_to_report(tmp_path, capsys):
    # 0/0 had been reported as a squared coherence of 0.000 at every frequency.
    from ridecast.cli import main

    distance = np.arange(4001) * 0.05
    flat = RoadProfile(distance, np.zeros(distance.size), np.zeros(distance.size))
    summary = road_summary(flat)
    assert summary["flat_track"] and summary["coherence"] == []
    rough = iso8608_profile("C", 200.0, 0.05, seed=1)
    assert not road_summary(rough)["flat_track"] and road_summary(rough)["coherence"]
    one_flat = RoadProfile(rough.distance, rough.left, np.zeros(rough.n_points))
    assert road_summary(one_flat)["coherence"] == []  # 0/0 too: no coherence with nothing
    path = tmp_path / "flat.csv"
    flat.to_csv(path)
    assert main(["road", "--input", str(path)]) == 0
    assert "left/right coherence: undefined (a flat track: 0/0)" in capsys.readouterr().out
