"""``ridecast road``: generated file, JSON summary, plot, and bad input -> exit 2."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ridecast import cli
from ridecast.road import RoadProfile, band_variance, isotropic_coherence


@pytest.fixture
def main():
    return cli.main


def test_generate_json_and_file(main, tmp_path, capsys):
    out = tmp_path / "road.csv"
    status = main(
        [
            "road",
            "--class",
            "C",
            "--length",
            "1000",
            "--dx",
            "0.05",
            "--track-width",
            "1.6",
            "--seed",
            "1",
            "--out",
            str(out),
            "--lateral-class",
            "A",
            "--json",
        ]
    )
    assert status == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["class"] == "C"
    assert summary["gd0_used"] == pytest.approx(256e-6)
    # a 1 km road gives ~15 Welch segments of 125 m; over 20 seeds the fit stayed within
    # 9 % and 0.04 of the target, inside the acceptance tolerances
    assert summary["estimated_gd0"] == pytest.approx(256e-6, rel=0.10)
    assert summary["estimated_waviness"] == pytest.approx(2.0, abs=0.1)
    assert summary["estimated_class"] == "C"
    assert summary["estimated_lateral_gd0"] == pytest.approx(16e-6, rel=0.10)
    road = RoadProfile.from_csv(out)
    # A 1 km window of the 1455 m synthesis period: its variance is the band's within the
    # scatter of a window (s.d. 9.5 %, 0.81-1.20 of it over 30 seeds; exactness over a whole
    # period is tested with the generator).
    variance = np.mean((road.left - road.left.mean()) ** 2)
    assert variance == pytest.approx(band_variance("C"), rel=0.3)
    # The summary's RMS is the file's, about the track's least-squares line.
    line = np.polyval(np.polyfit(road.distance, road.left, 1), road.distance)
    assert summary["rms_left"] == pytest.approx(np.sqrt(np.mean((road.left - line) ** 2)), rel=1e-6)
    assert summary["coherence_model"] == "isotropic, w = 2"
    for row in summary["coherence"]:
        expected = float(isotropic_coherence(row["spatial_frequency"], 1.6))
        assert row["model_coherence"] == pytest.approx(expected)
        assert row["model_squared_coherence"] == pytest.approx(expected**2)
    assert road.n_points == 20001 and road.has_lateral
    # same seed, same file
    second = tmp_path / "again.csv"
    main(
        [
            "road",
            "--class",
            "C",
            "--length",
            "1000",
            "--seed",
            "1",
            "--lateral-class",
            "A",
            "--out",
            str(second),
        ]
    )
    assert second.read_text() == out.read_text()


def test_plot_and_text_summary(main, tmp_path, capsys):
    png = tmp_path / "psd.png"
    assert main(["road", "--class", "B", "--length", "500", "--seed", "2", "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = capsys.readouterr().out
    assert "G_d(n0) = 6.4e-05 m^3" in text and "wrote" in text
    # summarise and plot an existing road file
    road_file = tmp_path / "road.csv"
    main(["road", "--gd0", "1e-4", "--length", "2000", "--seed", "3", "--out", str(road_file)])
    capsys.readouterr()
    assert main(["road", "--input", str(road_file), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["estimated_gd0"] == pytest.approx(1e-4, rel=0.10)  # acceptance tolerance


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["road", "--class", "Q"], "road class"),
        (["road"], "--class"),
        (["road", "--class", "C", "--length", "10.01"], "whole multiple"),
        (["road", "--class", "C", "--method", "filter", "--waviness", "3"], "w = 2"),
        (["road", "--input", "missing.csv"], "not found"),
        (["road", "--input", "x.csv", "--class", "C"], "applies only"),
        # Options with defaults are told apart from given ones (they were silently ignored).
        (["road", "--input", "x.csv", "--dx", "1", "--method", "filter"], "--dx, --method apply"),
    ],
)
def test_bad_input_exits_2_without_traceback(main, capsys, argv, words):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err


def test_bad_road_file_exits_2(main, tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("distance,left,right\n0,0,0\n1,0,0\n0.5,0,0\n")
    assert main(["road", "--input", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "line 4" in err and "Traceback" not in err


def test_out_over_the_input_file_is_refused(main, tmp_path, capsys, monkeypatch):
    # --input road.csv --out road.csv had rewritten the file in ridecast's form: its own
    # comment lines replaced by "# read from road.csv".
    monkeypatch.chdir(tmp_path)
    text = "# measured 2026-12-01, laser profilometer\ndistance,left,right\n"
    text += "".join(f"{0.05 * i:.2f},{1e-3 * np.sin(i):.6f},0\n" for i in range(200))
    (tmp_path / "road.csv").write_text(text)
    assert main(["road", "--input", "road.csv", "--out", "./road.csv"]) == 2
    assert "--out './road.csv': is the --input file" in capsys.readouterr().err
    assert (tmp_path / "road.csv").read_text() == text
    assert main(["road", "--input", "road.csv", "--out", "copy.csv"]) == 0  # another name


def test_fit_band_reported_as_covered(main, capsys):
    # dx = 1 m: the PSD stops at the Nyquist frequency 0.5 cycles/m, inside the default fit
    # band 0.05-2 cycles/m; the summary reports the band the fit actually used.
    assert main(["road", "--class", "C", "--dx", "1", "--seed", "1", "--json"]) == 0
    low, high = json.loads(capsys.readouterr().out)["fit_band"]
    assert low == 0.05 and 0.45 < high <= 0.5


def test_out_is_written_before_the_summary_and_warnings_are_said(main, tmp_path, capsys):
    # A road too short to estimate still is the road asked for: --out used to be lost, then
    # written with exit status 2 ("error: ... too short"). Now: written, warned, status 0.
    out = tmp_path / "short.csv"
    argv = ["road", "--class", "C", "--length", "1", "--dx", "0.01", "--out", str(out)]
    assert main([*argv, "--plot", str(tmp_path / "short.png")]) == 0
    captured = capsys.readouterr()
    assert "ridecast road: warning: the road is too short for its roughness" in captured.err
    assert "G_d(n0), w: not estimated (see the warning)" in captured.out
    assert "error" not in captured.err
    assert RoadProfile.from_csv(out).n_points == 101
    assert (tmp_path / "short.png").read_bytes()[:4] == b"\x89PNG"  # the PSD, without a fit
    flat = tmp_path / "flat.csv"
    argv = ["road", "--class", "C", "--gd0", "1e-30", "--length", "100", "--out", str(flat)]
    assert main([*argv, "--json"]) == 0
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert summary["estimated_gd0"] is None and summary["fit_band"] is None
    assert "no roughness there" in captured.err and flat.exists()
    # --gd0 overrides the class: the header had said "class C" beside a G_d(n0) of class B
    assert summary["class"] is None and summary["gd0_used"] == 1e-30
    assert main(["road", "--class", "C", "--gd0", "1e-4", "--length", "100"]) == 0
    assert "road: custom roughness, G_d(n0) = 0.0001 m^3" in capsys.readouterr().out
    assert main(["road", "--class", "C", "--length", "3", "--dx", "0.01"]) == 0
    captured = capsys.readouterr()
    assert "(class E; 2 s.d.: A-H)" in captured.out
    assert "ridecast road: warning: G_d(n0) is extrapolated" in captured.err
    # --band with the shaping filter: its lower limit is a corner, its upper one unused.
    assert main(["road", "--class", "C", "--method", "filter", "--band", "0.1", "2.83"]) == 0
    assert "--band with --method filter" in capsys.readouterr().err


def test_the_lateral_level_is_bounded_like_the_vertical_one(main, tmp_path, capsys):
    # --lateral-gd0 1e10 wrote lateral tracks of about -100 km and exited 0.
    out = tmp_path / "lat.csv"
    argv = ["road", "--class", "C", "--length", "100", "--lateral-gd0", "1e10", "--out", str(out)]
    assert main(argv) == 2
    assert "lateral_gd0 = 10000000000.0 m^3: above 1" in capsys.readouterr().err
    assert not out.exists()


def test_the_track_width_is_bounded_on_the_command_line(main, capsys):
    argv = ["road", "--class", "C", "--length", "100", "--track-width", "1e9"]
    assert main([*argv, "--method", "filter"]) == 2
    assert "track_width = 1000000000.0: must be in (0, 10] m" in capsys.readouterr().err


def test_the_band_the_road_holds_is_reported(main, capsys):
    # --dx 0.5 holds 0.011-1 cycles/m: the JSON said "band": [0.011, 2.83] without a word.
    assert main(["road", "--class", "C", "--dx", "0.5", "--length", "1000", "--json"]) == 0
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert summary["band"] == [0.011, 1.0] and summary["requested_band"] == [0.011, 2.83]
    assert summary["fit_band"][1] < 1.0  # two bins inside the band's clipped edge
    assert "warning: band = (0.011, 2.83) cycles/m: clipped at the Nyquist" in captured.err
    assert main(["road", "--class", "C", "--dx", "0.5", "--length", "1000"]) == 0
    assert "harmonic (band 0.011-1 cycles/m)" in capsys.readouterr().out


def test_a_file_in_mm_or_km_is_said(main, tmp_path, capsys):
    # A class C road in mm read "G_d(n0) = 243.5 m^3 (class H), RMS 15787 mm", exit 0, no
    # word; distances in km, "too short for its roughness".
    road = RoadProfile.from_csv(_generated(main, tmp_path, capsys))
    mm, km = tmp_path / "mm.csv", tmp_path / "km.csv"
    RoadProfile(road.distance, road.left * 1e3, road.right * 1e3).to_csv(mm)
    RoadProfile(road.distance / 1e3, road.left, road.right).to_csv(km)
    assert main(["road", "--input", str(mm)]) == 0
    err = capsys.readouterr().err
    assert "warning: G_d(n0) = " in err and "above ISO 8608's roughest class H" in err
    assert "heights in mm?" in err
    assert main(["road", "--input", str(km)]) == 0
    assert "dx = 5e-05 m, finer than road profiles are sampled" in capsys.readouterr().err
    assert main(["road", "--input", str(tmp_path / "road.csv")]) == 0  # in m: no hint
    assert "in mm?" not in capsys.readouterr().err


def _generated(main, tmp_path, capsys):
    out = tmp_path / "road.csv"
    assert main(["road", "--class", "C", "--length", "500", "--seed", "1", "--out", str(out)]) == 0
    capsys.readouterr()
    return out
