"""The case study end to end: it runs, writes its report, and its numbers make sense."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math

import numpy as np
import pytest

from ridecast import case_study as cs
from ridecast.errors import InputError
from ridecast.models import corner_masses
from ridecast.vehicle import CORNERS, load_vehicle

#: Short runs keep the test fast; 2 s is the shortest the PSD at 1 Hz allows.
SHORT = cs.CaseStudyConfig(duration=2.0)


@pytest.fixture(scope="module")
def study():
    # "c": a lower-case class is the upper-case one (test_a_lower_case_class_is_the_class).
    return cs.run_case_study(dataclasses.replace(SHORT, road_class="c"))


def test_a_lower_case_class_is_the_class(study):
    assert study.config.road_class == "C"  # the report had said "class c"
    assert "ISO 8608 class C" in cs.format_tables(study)


def test_report_is_written_and_self_contained(study, tmp_path):
    written = cs.write_outputs(study, tmp_path / "out")
    report = (tmp_path / "out" / "report.html").read_text()
    assert report.count("data:image/png;base64,") == len(cs_figures())
    assert "Table 2" in report and "Forecast errors" in report and "Errata" in report
    assert "src='http" not in report  # nothing fetched from elsewhere
    for name in cs_figures():
        assert (tmp_path / "out" / name).stat().st_size > 10_000
    data = json.loads((tmp_path / "out" / "case_study.json").read_text())
    assert set(data["forecast_errors"]) == {"passive", "active"}
    assert (tmp_path / "out" / "rig_active" / "rig.toml").exists()
    assert written["report"].endswith("report.html")


def cs_figures():
    from ridecast.report import FIGURES

    return list(FIGURES)


def test_quarter_car_frequencies_by_hand(study):
    # The 2-DOF quarter car written out: M = diag(m_s, m_u), K = [[k, -k], [-k, k + k_t]],
    # C = [[c, -c], [-c, c]]. Table 4 reports the undamped det(K - w^2 M) = 0 frequency of
    # the sprung-mass mode, the value the preset's springs were chosen for (1.3 Hz front,
    # 1.1 Hz rear; the rates are rounded to 100 N/m: within 0.5 %), not |lambda| / (2 pi) of
    # the damped system (1.8 % higher at the front).
    vehicle = load_vehicle("wu2020")
    masses = corner_masses(vehicle)
    for axle, corner, target in (("front", "front_left", 1.3), ("rear", "rear_left", 1.1)):
        spec = vehicle.corners[corner]
        m = np.diag([masses[corner], spec.unsprung_mass])
        k, c = spec.spring_stiffness, spec.damping
        stiffness = np.array([[k, -k], [-k, k + spec.tire_stiffness]])
        damping = np.array([[c, -c], [-c, c]])
        a = np.block(
            [
                [np.zeros((2, 2)), np.eye(2)],
                [-np.linalg.solve(m, stiffness), -np.linalg.solve(m, damping)],
            ]
        )
        pole = np.min(np.abs(np.linalg.eigvals(a))) / (2 * np.pi)
        omega2 = np.sort(np.linalg.eigvals(np.linalg.solve(m, stiffness)).real)
        expected = np.sqrt(omega2[0]) / (2 * np.pi)
        found = study.tables["table4"]["frequency_hz"][f"{axle}_quarter"]
        # the same undamped eigenproblem, here by hand: round-off
        assert found == pytest.approx(expected, rel=1e-9)
        assert expected == pytest.approx(target, rel=0.005)
        assert abs(found / pole - 1) > 0.005  # the two are told apart


def test_table_2_is_the_records(study):
    rows = {r["corner"]: r for r in study.tables["table2"]["passive"]}
    assert [r["suspension"] for r in study.tables["table2"]["passive"]] == [1, 2, 3, 4]
    for corner in CORNERS:
        after = study.rigs["passive"].corners[corner].sprung_acc
        before = study.full["passive"][f"{corner}_body_acc"]
        assert rows[corner]["max_after"] == pytest.approx(np.max(np.abs(after)))
        assert rows[corner]["std_before"] == pytest.approx(np.std(before))
    # The paper's own difference column, recomputed: (14.44 - 13.15) / 14.44 = 8.9 % (abs 0.05:
    # the column's rounding to one decimal).
    assert rows["front_right"]["paper_max_difference_percent"] == pytest.approx(8.9, abs=0.05)


def test_active_corners_respect_the_force_limits(study):
    # The rig's corners are declared active; the full car's actuator forces (the reference,
    # under the same law): |F| <= 2000 N, none in (0, 200) N.
    for corner in CORNERS:
        record = study.rigs["active"].corners[corner]
        assert record.active
    forces = np.concatenate(
        [study.full["active"][f"{corner}_actuator_force"] for corner in CORNERS]
    )
    assert np.max(np.abs(forces)) > 200.0  # the law acts
    assert np.max(np.abs(forces)) <= 2000.0 + 1e-9
    assert not np.any((np.abs(forces) > 0) & (np.abs(forces) < 200.0 - 1e-9))


def test_reproducible_and_cli_json(study, tmp_path, capsys):
    from ridecast.cli import case_study as cli

    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    args = parser.parse_args(["case-study", "--json", "--duration", "2", "--no-files"])
    assert args.func(args) == 0
    captured = capsys.readouterr()
    assert "[case-study]" not in captured.err  # no progress with --json
    # The forecasts' warnings are said on stderr, as `ridecast forecast` says them: a 2 s
    # record is too short to identify the tyres (3.33 s), which the assembly then takes from
    # the vehicle file; the case study had kept that to its JSON.
    warned = [line for line in captured.err.splitlines() if line]
    assert warned and all(line.startswith("ridecast case-study: warning: ") for line in warned)
    assert (
        "passive rig: front_left: rig record: 2.005 s is too short to identify the tyre"
        in captured.err
    )
    data = json.loads(captured.out)
    from ridecast import __version__

    assert data["ridecast_version"] == __version__  # the JSON says what made it
    # Same seeds, same numbers (to the last digit).
    assert data["tables"] == json.loads(json.dumps(study.to_dict()["tables"]))
    assert data["forecast_errors"] == json.loads(json.dumps(study.to_dict()["forecast_errors"]))


def test_forecast_warnings_are_said_once_per_rig(study):
    warned = cs.forecast_warnings(study)
    assert len(warned) == len(set(warned))  # the records' checks come with every method
    for name in cs.CONFIGURATIONS:
        for method, result in study.forecasts[name].items():
            for text in result.details["warnings"]:
                assert f"{name} rig: {text}" in warned, method
    # The assembly's tyres: 2 s < 10 periods of the tyre fit's 3 Hz, one line per corner.
    for corner in CORNERS:
        assert any(
            line.startswith(f"passive rig: {corner}: rig record: ")
            and line.endswith("the assembly uses the vehicle file's tyre")
            for line in warned
        )


def test_report_header_and_findings(study):
    from ridecast.report import format_config, html_report

    config = format_config(study)
    assert "{" not in config and "rig noise 0 (relative RMS, seed 0)" in config
    # The law as run, not only as typed ("skyhook:" runs c_sky = 2500 without limits), in
    # an engineer's words (it had been the repr, "Skyhook(c_sky=3000.0, actuator=...)").
    assert (
        "that is skyhook: F = -c_sky v_b (F > 0 extending the suspension, v_b the body's "
        "velocity above the wheel, z up), c_sky = 3000 N s/m; actuator |F| <= 2000 N, dead "
        "band 200 N (smaller commands give 0) "
        "(assumed: the paper gives no control law)" in config
    )
    assert "Skyhook(" not in config and "Actuator(" not in config
    report = html_report(study, {})
    assert "doi:10.18494/SAM.2020.2682" in report and "<html lang='en'>" in report
    # The paper's two tables of one quantity disagree, and the report says so.
    assert "No. 1: max 12.54 against 14.44, std 7.17 against 7.33" in report
    # Table 1's "Ref. 2" column is said to be the paper's reference, in both outputs.
    assert "Ref. 2: the paper's second reference" in report
    assert "Ref. 2: the paper's second reference" in cs.format_tables(study)
    # Every forecast method is explained, and the exact assembly is called a check.
    for method in cs.FORECAST_METHODS:
        assert f"<li><b>{method}</b>" in report
    assert "exact by construction" in report and "heave_acc [%]" in report
    assert "1 averaged: one road's value scatters about ±100 %" in report  # a 2 s record
    # Errata 3, 4, 6 and 7 had been in the README only; the report states each one.
    for number in (2, 3, 4, 6, 7):
        assert any(f"README erratum {number})" in item for item in study.errata), number
    assert any("641.76 kg m^2" in e and "263.52 kg m^2" in e for e in study.errata)
    # The paper's Tables 1 and 2 disagree: in the errata too, so in the JSON.
    assert any("No. 1: max 12.54 against 14.44" in item for item in study.to_dict()["errata"])
    assert any("roll-centre heights (0.1 / 0.12 m)" in item for item in study.errata)
    # Said of any car: the heights and the yaw inertia are the vehicle file's ("assumed for
    # this car" and "the paper's small yaw inertia" were wrong for a user's measured car).
    assert any("0.12 m) of the vehicle file, as the paper gives none" in e for e in study.errata)
    assert "with this car's yaw inertia (615 kg m²)" in report
    assert not any("assumed for this car" in item for item in study.errata)
    # l_1 = l_2: the paper's corrected pitch is the naive split's, and the report says so.
    assert any("naive split's pitch, identically" in item for item in study.errata)
    paper = study.errors["passive"]["paper"]["pitch_acc"]["relative_rms_error"]
    naive = study.errors["passive"]["naive"]["pitch_acc"]["relative_rms_error"]
    assert paper == pytest.approx(naive, rel=1e-9)


def test_bad_settings_fail_before_any_work(tmp_path):
    from ridecast.errors import InputError

    bad = cs.CaseStudyConfig(speed=-1.0, duration=float("nan"), dt=0.1, noise=-0.1)
    problems = cs.check_config(bad)
    assert [p.split(" =")[0] for p in problems] == ["speed", "duration", "dt", "noise"]
    said = []
    with pytest.raises(InputError) as info:
        cs.run_case_study(bad, progress=said.append)
    assert info.value.problems == problems and said == []
    with pytest.raises(InputError, match="unknown name 'bogus'"):
        cs.run_case_study(cs.CaseStudyConfig(controller="bogus"), progress=said.append)
    # Library settings the CLI does not set: lateral_class=None had run as "class None
    # lateral roughness"; a lower-case class runs as the upper-case one (below).
    problems = cs.check_config(cs.CaseStudyConfig(road_class="z", lateral_class=None))
    assert problems == [
        "road_class 'z': must be one of the ISO 8608 classes A, B, C, D, E, F, G, H",
        "lateral_class None: must be one of the ISO 8608 classes A, B, C, D, E, F, G, H",
    ]
    # "passive" made the active car a second passive one, still called active
    with pytest.raises(InputError, match="sets an active car beside the passive one"):
        cs.run_case_study(cs.CaseStudyConfig(controller="passive"), progress=said.append)
    # an LQR had run as four quarter-car LQRs on the rig against one full-car LQR in the
    # reference: the active assembly errors (6-23 % over 4 s) compared two different cars
    with pytest.raises(InputError, match="lqr is a whole-vehicle law; the rig would run"):
        cs.run_case_study(cs.CaseStudyConfig(controller="lqr:f_max=2000"), progress=said.append)
    assert said == []
    (tmp_path / "file").write_text("")
    with pytest.raises(InputError, match="cannot create"):
        cs.prepare_directory(tmp_path / "file" / "out")
    assert cs.check_config(SHORT) == []
    # 40 m/s at the 5 ms step aliases the road (rig and simulate refuse it; case-study ran)
    fast = cs.check_config(cs.CaseStudyConfig(speed=40.0))
    assert fast == [
        "speed = 40.0: at 40.0 m/s the wheels move 0.2 m per step, more than half the shortest "
        "road wavelength (0.353 m); give dt <= 0.00442 s (--dt)"
    ]
    assert cs.check_config(cs.CaseStudyConfig(speed=40.0, dt=0.004)) == []
    # The command line: bad settings fail before the output directory is made.
    from ridecast.cli import case_study as cli

    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    out = tmp_path / "never"
    args = parser.parse_args(["case-study", "--speed", "-1", "--out", str(out)])
    with pytest.raises(InputError, match=r"speed = -1\.0"):
        args.func(args)
    assert not out.exists()


def test_text_output_has_every_table(study):
    text = cs.format_tables(study)
    assert (
        'Table 2 ("after decoupling") give one quantity for suspensions No. 1 and 2 and '
        "differ: No. 1: max 12.54 against 14.44, std 7.17 against 7.33" in text
    )  # in the errata
    assert "rig noise" not in text  # said only when there is noise
    for title in ("Table 1", "Table 2", "Table 3", "Table 4", "Forecast errors", "Errata"):
        assert title in text
    assert "-1335.3" in text  # the negative decoupled yaw inertia (README erratum 5)


def test_table_4_says_where_each_psd_is_read(study):
    """The full car's pitch and roll PSD are read at its heave mode (as the paper's one
    full-car column, 1.2 Hz), not at the pitch and roll modes printed above them: the keys,
    the text and the HTML say so. The values are those of psd_at at the heave mode (the same
    computation: exactly equal) and differ from the PSD at the pitch and roll modes."""
    from ridecast import metrics
    from ridecast.report import html_report

    table = study.tables["table4"]
    heave = table["frequency_hz"]["full_heave_mode"]
    assert table["psd_read_at_hz"] == {
        "full": heave,
        "front_quarter": table["frequency_hz"]["front_quarter"],
        "rear_quarter": table["frequency_hz"]["rear_quarter"],
    }
    fs = 1.0 / SHORT.dt
    for configuration in cs.CONFIGURATIONS:
        entry = table[configuration]
        assert not {"full_vertical", "full_pitch", "full_roll"} & set(entry)
        for label, channel, mode in (
            ("pitch", "pitch_acc", "full_pitch_mode"),
            ("roll", "roll_acc", "full_roll_mode"),
        ):
            f, p = metrics.psd(study.full[configuration][channel], fs)
            value = entry[f"full_{label}_at_heave_mode"]
            assert value == float(metrics.psd_at(f, p, [heave])[0])
            assert value != float(metrics.psd_at(f, p, [table["frequency_hz"][mode]])[0])
    text = cs.format_tables(study)
    assert f"all three channels read at its heave mode {heave:.3f} Hz" in text
    assert f"passive  full @ {heave:.3f} Hz: vertical" in text
    report = html_report(study, {})
    assert f"full pitch @ heave mode {heave:.3f} Hz" in report
    assert f"full roll @ heave mode {heave:.3f} Hz" in report


def test_claims_about_the_paper_are_computed_for_the_car():
    # The errata said "the natural frequencies agree" and the report "8-DOF" for any car:
    # mpe2023 (no seat: 7-DOF) has 1.52 / 1.47 / 1.59 Hz against the paper's 1.2 / 1.3 / 1.1.
    from ridecast.case_study import _frequency_agreement, planar_model
    from ridecast.vehicle import load_vehicle

    # The paper's "first natural frequency" of 1.2 Hz is wu2020's heave mode, not its first
    # (roll, 1.04 Hz), and its quarter cars agree by the preset's choice of springs: said so.
    wu2020 = {"full_heave_mode": 1.240, "full_pitch_mode": 1.065, "full_roll_mode": 1.037}
    mpe2023 = {"full_heave_mode": 1.519, "full_pitch_mode": 1.9, "full_roll_mode": None}
    wu2020 |= {"front_quarter": 1.300, "rear_quarter": 1.100}
    mpe2023 |= {"front_quarter": 1.468, "rear_quarter": 1.595}
    assert _frequency_agreement(wu2020) == (
        "the full car's heave mode agrees (1.24 / 1.2 Hz), but it is not the first: roll is, "
        'at 1.04 Hz (the paper says "first natural frequency"); the quarter cars\' 1.30 / '
        "1.10 Hz agree with 1.3 / 1.1 (the wu2020 preset's springs are chosen to give them)"
    )
    assert _frequency_agreement(mpe2023) == (
        "the full car's heave mode does not agree (1.52 / 1.2 Hz); the quarter cars' 1.47 / "
        "1.59 Hz do not agree with 1.3 / 1.1"
    )
    assert planar_model(load_vehicle("wu2020")) == "8-DOF"
    assert planar_model(load_vehicle("mpe2023")) == "7-DOF"
    # The errata list had said mpe2023 uses a seat point it lacks, and claimed the wu2020
    # car's README findings (levels, differences, orderings) for it.
    from types import SimpleNamespace

    from ridecast.case_study import _errata

    inertias = {"roll": 1.0}
    report = SimpleNamespace(
        warnings=[], decoupled_inertia=inertias, decoupled_inertia_textbook=inertias
    )
    pitch = {"pitch_acc": np.array([0.0, 1.0])}
    paper = SimpleNamespace(channels=pitch, details={"fit_relative_rms": 0.5})
    naive = SimpleNamespace(channels={"pitch_acc": np.array([0.0, 2.0])})
    forecasts = {"passive": {"paper": paper, "naive": naive}}
    texts = {
        name: " ".join(_errata(load_vehicle(name), report, forecasts, frequencies))
        for name, frequencies in (("wu2020", wu2020), ("mpe2023", mpe2023))
    }
    assert "the seat point's own displacement is used" in texts["wu2020"]
    assert "mpe2023 has no seat, so no seat point is used" in texts["mpe2023"]
    assert "orderings do not (README erratum 9, for the wu2020 car)" in texts["wu2020"]
    assert "README erratum 9 compares the wu2020 car's" in texts["mpe2023"]
    assert "for the wu2020 car" not in texts["mpe2023"]
    # A copy of the preset file with other springs keeps the name "wu2020" (``ridecast
    # vehicles wu2020 > my.toml``, edited): it had been given the preset's README findings.
    # A renamed exact copy is the preset's car and keeps them.
    preset = load_vehicle("wu2020")
    stiffer = {
        name: dataclasses.replace(corner, spring_stiffness=2 * corner.spring_stiffness)
        for name, corner in preset.corners.items()
    }
    edited, renamed = preset.replace(corners=stiffer), preset.replace(name="mycar")
    assert edited.name == "wu2020" and not cs.is_wu2020(edited) and cs.is_wu2020(renamed)
    edited_text = " ".join(_errata(edited, report, forecasts, wu2020))
    assert "README erratum 9 compares the wu2020 car's" in edited_text
    assert "for the wu2020 car" not in edited_text
    assert "preset's springs are chosen" not in edited_text  # not this car's springs
    assert "for the wu2020 car" in " ".join(_errata(renamed, report, forecasts, wu2020))


def test_tables_compare_the_noise_free_quarter_cars_while_the_forecasts_read_the_noise(study):
    # With --noise the quarter cars' Tables 1, 2 and 4 had read the noisy rig signal beside
    # the noise-free full car (noise 1: front_right std 1.43 -> 1.98 m/s^2), so that the
    # "difference (after - before) / after" measured the sensor. The tables are physics;
    # the noise belongs to the records the forecasts read.
    # (The active quarter cars rerun alone, not in one integration with the full cars:
    # equal to round-off.)
    noisy = cs.run_case_study(dataclasses.replace(SHORT, noise=0.5))

    def numbers(value):
        if isinstance(value, dict):
            return [x for key in sorted(value) for x in numbers(value[key])]
        if isinstance(value, list):
            return [x for item in value for x in numbers(item)]
        return [value] if isinstance(value, float) else []

    for table in ("table1", "table2", "table4"):
        assert numbers(noisy.tables[table]) == pytest.approx(numbers(study.tables[table]), 1e-12)
    corner = noisy.rigs["passive"].corners["front_left"].sprung_acc
    clean = noisy.quarter_cars["passive"].corners["front_left"].sprung_acc
    # 401 samples: the sample s.d. of Gaussian noise scatters by 1 / sqrt(2 n) = 3.5 %; 10 %
    # is about three of those
    assert np.std(corner - clean) == pytest.approx(0.5 * np.sqrt(np.mean(clean**2)), rel=0.1)
    assert noisy.errors != study.errors  # the forecasts did read the noisy records
    assert "rig noise 0.5 x RMS (the forecasts read the noisy records" in cs.format_tables(noisy)


def test_figures_read_the_psd_as_table_3_does(study, tmp_path, monkeypatch):
    # The figures' PSD panels had used the 1024-sample default segment, the tables 2 s and
    # 4 s: the seat PSD at 2-5 Hz differed from Table 3's by -48 to +39 %.
    from ridecast import metrics, report

    segments = []
    psd = metrics.psd

    def spy(values, fs, **options):
        segments.append(options.get("nperseg"))
        return psd(values, fs, **options)

    monkeypatch.setattr(metrics, "psd", spy)
    report.figure_heave_seat(study, tmp_path / "f.png")
    assert segments and set(segments) == {round(cs.TABLE3_SEGMENT / study.config.dt)}


def test_psd_panels_cite_table_3_only_when_there_is_one(study, tmp_path, monkeypatch):
    # A car without a seat has no Table 3, yet its PSD panels said "2 s segments as Table 3".
    from ridecast import report

    labels = []

    def keep_label(fig, path):
        labels.append(fig.axes[-1].get_xlabel())
        report._pyplot().close(fig)

    monkeypatch.setattr(report, "_save", keep_label)
    report.figure_pitch_roll(study, tmp_path / "f.png")
    seatless = dataclasses.replace(
        study, tables={k: v for k, v in study.tables.items() if k != "table3"}
    )
    report.figure_pitch_roll(seatless, tmp_path / "g.png")
    assert labels == [
        "frequency [Hz] (Welch, 2 s segments as Table 3; shaded: 1-10 Hz)",
        "frequency [Hz] (Welch, 2 s segments; shaded: 1-10 Hz)",
    ]


def test_the_case_study_runs_every_forecast_method():
    # It had its own copy of the methods' names, which a new method would not have reached.
    from ridecast import names

    assert cs.FORECAST_METHODS is names.FORECAST_METHODS


def test_a_law_that_never_acts_is_said():
    # At 0.5 m/s the skyhook force stays inside its 200 N dead band: the "active" tables and
    # errors were the passive ones, without a word.
    slow = cs.run_case_study(dataclasses.replace(SHORT, speed=0.5))
    assert any("never acted on this road" in item for item in slow.errata)
    assert not any("Skyhook(" in item for item in slow.errata)  # the law in words, no repr
    assert not any("never acted" in item for item in cs.run_case_study(SHORT).errata)
    # At 1.5 m/s the full car's actuators never act but the front rig corners' do: the
    # tables are not the passive ones, and the finding must not say so.
    assert cs._law_acted(slow.full["active"], slow.quarter_cars) is False
    crossing = cs.run_case_study(dataclasses.replace(SHORT, speed=1.5, duration=10.0))
    forces = [v for c, v in crossing.full["active"].items() if c.endswith("_actuator_force")]
    assert not any(np.any(force) for force in forces)  # the premise: the full car never acts
    assert not any("never acted" in item for item in crossing.errata)


def test_noise_and_length_bounds():
    # noise 1e6 had ended in "identified spring -654.9 N/m ... declare the corner active in
    # rig.toml"; --dt 1e-5 ran for minutes without a word.
    assert cs.check_config(dataclasses.replace(SHORT, noise=1.0)) == []
    (problem,) = cs.check_config(dataclasses.replace(SHORT, noise=1e6))
    assert problem.startswith("noise = 1000000.0: must be a finite number in [0, 1]")
    (problem,) = cs.check_config(cs.CaseStudyConfig(dt=1e-5))
    assert problem.startswith("duration / dt = 10 s / 1e-05 s = 1e+06 samples: at most 200000")
    assert "--duration" in problem and "--dt" in problem


def test_a_time_step_whose_table_3_misses_10_hz_fails_before_the_run():
    # At 1 m/s, dt = 0.049 s passed the checks (under 0.05 s), ran the whole study and then
    # ended in "at_hz: frequencies must lie within 0..9.9552 Hz": 2 s segments of 41 samples
    # reach only 20 / 41 / 0.049 s = 9.96 Hz. The check reads Table 3's own Welch grid.
    from ridecast import metrics

    (problem,) = cs.check_config(cs.CaseStudyConfig(speed=1.0, dt=0.049, duration=3.0))
    assert problem.startswith("dt = 0.049: Table 3's Welch PSD")
    assert "reaches only 9.955 Hz" in problem
    for dt in np.linspace(0.04, 0.0499, 100):
        config = cs.CaseStudyConfig(speed=1.0, dt=float(dt), duration=2.0)
        samples = math.floor(config.duration / config.dt * (1.0 + 1e-9)) + 1
        segment = cs.table3_segment(1.0 / config.dt, samples)
        try:
            metrics.band_psd_table(np.ones(samples), 1.0 / config.dt, nperseg=segment)
            readable = True
        except InputError:
            readable = False
        assert (cs.check_config(config) == []) == readable, dt


def test_cli_out_is_a_folder_and_a_failed_run_leaves_none(tmp_path, monkeypatch):
    from ridecast.cli import case_study as cli
    from ridecast.errors import InputError

    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError, match="an empty or blank name"):  # had written to the default
        args = parser.parse_args(["case-study", "--out", ""])
        args.func(args)
    (tmp_path / "file").write_text("")
    with pytest.raises(InputError, match="is a file, not a directory"):  # "File exists"
        args = parser.parse_args(["case-study", "--out", "file"])
        args.func(args)

    def fail(*args, **kwargs):
        raise InputError("the run failed")

    monkeypatch.setattr(cs, "run_case_study", fail)
    args = parser.parse_args(["case-study", "--out", "new/out"])
    with pytest.raises(InputError, match="the run failed"):
        args.func(args)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]  # no empty new/out left


def test_names_taken_in_the_out_folder_fail_before_the_run(tmp_path, monkeypatch):
    # A folder named report.html, or a file named rig_active, had failed only after the run
    # (with --json nothing printed at all).
    from ridecast.cli import case_study as cli

    (tmp_path / "out" / "report.html").mkdir(parents=True)
    (tmp_path / "out" / "heave_seat.png").mkdir()
    (tmp_path / "out" / "rig_active").write_text("")
    (tmp_path / "out" / "rig_passive").mkdir()  # a rig directory already there: rewritten
    assert cs.output_problems(tmp_path / "out") == [
        f"--out {str(tmp_path / 'out')!r}: heave_seat.png is a folder; the case study writes "
        "that file",
        f"--out {str(tmp_path / 'out')!r}: report.html is a folder; the case study writes that "
        "file",
        f"--out {str(tmp_path / 'out')!r}: rig_active is a file; the case study writes that rig "
        "directory",
    ]
    monkeypatch.setattr(cs, "run_case_study", lambda *a, **k: pytest.fail("the run started"))
    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    args = parser.parse_args(["case-study", "--json", "--out", str(tmp_path / "out")])
    with pytest.raises(InputError, match="rig_active is a file"):
        args.func(args)
    assert cs.output_problems(tmp_path / "new") == []  # nothing there yet: nothing taken


def test_an_existing_directory_that_cannot_be_written_fails_before_the_run(tmp_path, monkeypatch):
    # An existing but read-only --out (/sys/kernel as root) passed, the run took its 18 s and
    # then failed on the first figure with the tables never printed. The probe is a
    # temporary file (faked to fail here: the tests may run as root, whom chmod does not stop).
    import tempfile

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "TemporaryFile", refuse)
    from ridecast.errors import InputError

    with pytest.raises(InputError, match="cannot write in it"):
        cs.prepare_directory(tmp_path)


def test_every_body_dof_gets_its_own_mode():
    # wu2020 with 24 / 20 kN/m springs couples heave and pitch (shares 0.46 / 0.46 and
    # 0.44 / 0.53): both modes were "pitch" by their dominant DOF, none "heave", and the
    # case study ended in KeyError: 'heave'. Each DOF now takes the mode with its largest
    # share, one mode each.
    import dataclasses

    from ridecast import modal
    from ridecast.case_study import body_mode_frequencies
    from ridecast.models import full_car
    from ridecast.vehicle import load_vehicle

    car = load_vehicle("wu2020")
    springs = {"front_left": 24e3, "front_right": 24e3, "rear_left": 20e3, "rear_right": 20e3}
    stiff = car.replace(
        corners={
            c: dataclasses.replace(s, spring_stiffness=springs[c]) for c, s in car.corners.items()
        }
    )
    modes = modal.modes(full_car(stiff, seat=True))
    assert sorted(m.dominant_dof for m in modes[:3]) == ["pitch", "pitch", "roll"]
    found = body_mode_frequencies(modes)
    by_frequency = {round(m.undamped_frequency_hz, 3): m for m in modes[:3]}
    assert set(found) == {"heave", "pitch", "roll"}
    assert by_frequency[round(found["heave"], 3)].energy_share["heave"] > 0.4
    assert by_frequency[round(found["pitch"], 3)].energy_share["pitch"] > 0.5
    assert len({found["heave"], found["pitch"], found["roll"]}) == 3
    # On the preset the heave mode is the normal mode (scipy's eigh of K, M) with the largest
    # heave share of its kinetic energy (it had been 1.2405 Hz, the code's own output); 1e-9:
    # two eigensolvers on the same matrices, round-off.
    import scipy.linalg

    model = full_car(car, seat=True)
    w2, shapes = scipy.linalg.eigh(model.stiffness_matrix, model.mass_matrix)
    heave = model.dofs.index("heave")
    share = (model.mass_matrix @ shapes)[heave] * shapes[heave]  # shapes^T M shapes = I
    expected = np.sqrt(w2[np.argmax(share)]) / (2 * np.pi)
    assert body_mode_frequencies(modal.modes(model))["heave"] == pytest.approx(expected, rel=1e-9)


def test_psd_tables_do_not_follow_the_sample_rate():
    # Welch segments of a power of two of samples (5 s of a 5 s record at 5 ms, 4.1 s at
    # 1 ms) had moved Table 3 by 45 % and Table 4's front quarter car by 20 % between the two
    # steps; in seconds (2 s, 4 s) both runs share their bins and agree to 2 %.
    config = dataclasses.replace(SHORT, duration=5.0)
    coarse, fine = (cs.run_case_study(dataclasses.replace(config, dt=dt)) for dt in (0.005, 0.001))
    for configuration in ("passive", "active"):
        three = coarse.tables["table3"][configuration], fine.tables["table3"][configuration]
        for frequency in (1.0, 2.0, 3.0):
            assert three[1][frequency] == pytest.approx(three[0][frequency], rel=0.02)
        four = coarse.tables["table4"][configuration], fine.tables["table4"][configuration]
        for key in ("front_quarter_vertical", "full_vertical_at_heave_mode"):
            assert four[1][key] == pytest.approx(four[0][key], rel=0.02)


def test_table4_names_the_corners_of_its_quarter_cars(study, tmp_path):
    # The quarter-car columns are the left corners' (the paper's No. 2 and 4); on a car
    # asymmetric left to right the right ones differ, and the table had not said whose.
    assert study.tables["table4"]["quarter_corners"] == {"front": "front_left", "rear": "rear_left"}
    assert "of the front_left and rear_left corners" in cs.format_tables(study)
    cs.write_outputs(study, tmp_path / "out")
    report = (tmp_path / "out" / "report.html").read_text()
    assert "front quarter (front_left)" in report and "rear quarter (rear_left)" in report


def test_psd_scatter_is_said_for_the_record_as_run(study):
    """The report had called Table 3 "about ±30 % in one standard deviation" and Table 4
    "4 s segments" for any record: a 2 s record has one 2 s segment (±100 %), not the nine
    averaged segments of the default 10 s record. The stated scatter is checked against a
    Monte Carlo of white noise, independent of the formula: 4000 records give the relative
    standard deviation of one bin to about 1.2 % (its own sampling error, 1/sqrt(2 x 4000)
    of it), so 5 % is a loose bound."""
    from types import SimpleNamespace

    from scipy import signal

    rng = np.random.default_rng(7)
    for samples, seconds in ((2001, cs.TABLE3_SEGMENT), (2001, cs.TABLE4_SEGMENT), (401, 2.0)):
        said = cs.psd_averaging(samples, 200.0, seconds)
        nperseg = min(round(seconds * 200.0), samples)
        _, p = signal.welch(rng.standard_normal((4000, samples)), fs=200.0, nperseg=nperseg)
        one_bin = p[:, 10]  # white noise: any bin but DC and Nyquist
        assert said["relative_std"] == pytest.approx(np.std(one_bin) / np.mean(one_bin), rel=0.05)
    # The default record: 9 segments of 2 s (Table 3) and 4 of 4 s (Table 4).
    default = SimpleNamespace(
        inputs=SimpleNamespace(time=np.arange(2001) * 0.005),
        config=cs.CaseStudyConfig(),
        tables={"table3": {}},
    )
    note = cs.psd_note(default)
    assert "of one 10 s record" in note
    assert "Table 3 2 s segments (0.5 Hz bins), 9 averaged" in note
    assert "Table 4 4 s segments (0.25 Hz bins), 4 averaged" in note
    # The 2 s fixture: one segment each, and nothing said of ±30 % or of 4 s segments.
    note = cs.psd_note(study)
    assert note.count("1 averaged: one road's value scatters about ±100 %") == 2
    assert "±30" not in note and "4 s segments" not in note
    text = cs.format_tables(study)
    assert note in text  # the console says it too (it had said nothing of the averaging)


def test_the_statistics_and_the_forecast_error_are_defined_where_they_are_shown(study):
    """ "Relative RMS" alone also reads as (rms(f) - rms(r)) / rms(r), far smaller than the
    error tabulated; "max" as the largest signed value. Both outputs say what they are, and
    the values are that (recomputed here from the study's own arrays, to 1e-12: the same
    arithmetic in another order)."""
    from ridecast.report import html_report

    forecast = study.forecasts["passive"]["paper"].channels["heave_acc"]
    direct = study.full["passive"]["heave_acc"]
    error = np.sqrt(np.mean((forecast - direct) ** 2)) / np.sqrt(np.mean(direct**2))
    tabulated = study.errors["passive"]["paper"]["heave_acc"]["relative_rms_error"]
    assert tabulated == pytest.approx(error, rel=1e-12)
    rms_difference = abs(np.sqrt(np.mean(forecast**2)) / np.sqrt(np.mean(direct**2)) - 1)
    assert rms_difference < 0.5 * tabulated  # the other reading is another number
    quarter = study.quarter_cars["passive"].corners["front_right"].sprung_acc
    row = study.tables["table2"]["passive"][0]
    assert row["corner"] == "front_right"
    assert row["max_after"] == pytest.approx(np.max(np.abs(quarter)), rel=1e-12)
    assert row["std_after"] == pytest.approx(np.std(quarter), rel=1e-12)
    text, report = cs.format_tables(study), html_report(study, {})
    for output in (text, report):
        assert "rms(forecast - direct) / rms(direct)" in output
        assert output.count("max = largest |a|, std = standard deviation") == 2  # Tables 1, 2


def test_the_paper_s_units_and_a_missing_table_3_are_said(study):
    # The paper's values sat under our unit headings ("[(m/s^2)^2/Hz]") as if the paper had
    # given them (it gives none, and its Fig. 6 plots angles); a car without a seat lost
    # Table 3 without a word.
    from ridecast.report import html_report

    seatless = dataclasses.replace(
        study,
        tables={k: v for k, v in study.tables.items() if k != "table3"},
        vehicle=load_vehicle("mpe2023"),
    )
    for output in (cs.format_tables, lambda s: html_report(s, {})):
        assert "The paper's Tables 1-4 state no units" in output(study)
        assert "Table 3 - not computed" not in output(study)
        assert "Table 3 - not computed: mpe2023 has no seat" in output(seatless)
