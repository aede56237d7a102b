"""``ridecast compare`` and the actuator figures (ridecast.cli.compare, control.summary)."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest

from ridecast.cli import compare
from ridecast.control import actuator_energy, actuator_report, simulate_controlled
from ridecast.errors import InputError


def _run(argv, capsys):
    parser = argparse.ArgumentParser()
    compare.register(parser.add_subparsers())
    args = parser.parse_args(argv)
    status = args.func(args)
    return status, capsys.readouterr().out


def test_split_controllers_keeps_parameters_with_their_law():
    assert compare.split_controllers(
        "passive,skyhook:c_sky=2500,f_max=2000,hybrid,alpha=0.3,lqr:travel_weight=1e4"
    ) == ["passive", "skyhook:c_sky=2500,f_max=2000", "hybrid:alpha=0.3", "lqr:travel_weight=1e4"]
    with pytest.raises(InputError, match="before any name"):
        compare.split_controllers("c_sky=1,skyhook")


def test_compare_json_side_by_side(capsys):
    argv = [
        "compare",
        "--model",
        "quarter",
        "--road",
        "iso8608:C",
        "--seed",
        "3",
        "--duration",
        "1.0",
        "--dt",
        "0.002",
        "--f-max",
        "2000",
        "--json",
        "--controllers",
        "passive,skyhook:c_sky=2500,semi_skyhook:c_min=300,c_max=4000",
    ]
    status, out = _run(argv, capsys)
    assert status == 0
    document = json.loads(out)
    specs = [c["spec"] for c in document["controllers"]]
    assert specs == ["passive", "skyhook:c_sky=2500", "semi_skyhook:c_min=300,c_max=4000"]
    by_spec = {c["spec"]: c for c in document["controllers"]}
    passive = by_spec["passive"]["metrics"]
    assert passive["force_rms"] == 0.0 and passive["energy_supplied"] == 0.0
    assert passive["seat_weighted_rms"] is None  # a quarter car has no seat
    # --f-max reached the laws that did not set one (not passive: it has no force).
    assert "f_max=2000.0" in by_spec["skyhook:c_sky=2500"]["controller"]
    assert "f_max=None" in by_spec["passive"]["controller"]
    assert by_spec["skyhook:c_sky=2500"]["description"].endswith("actuator |F| <= 2000 N")
    assert by_spec["semi_skyhook:c_min=300,c_max=4000"]["description"].endswith(
        "c_min = 300 N s/m, c_max = 4000 N s/m; damper blow-off at 2000 N"
    )
    semi = by_spec["semi_skyhook:c_min=300,c_max=4000"]["metrics"]
    assert semi["energy_supplied"] == 0.0 and semi["energy_absorbed"] > 0.0


def test_compare_table_and_errors(capsys):
    status, out = _run(
        [
            "compare",
            "--model",
            "half",
            "--road",
            "iso8608:B",
            "--seed",
            "1",
            "--duration",
            "0.5",
            "--dt",
            "0.002",
            "--controller",
            "passive",
            "--controller",
            "lqr",
        ],
        capsys,
    )
    assert status == 0
    assert "passive" in out and "lqr" in out and "suspension travel RMS" in out
    assert "roll acceleration" not in out  # the half car has no roll: row left out
    # The laws in an engineer's words, as simulate --controller and the report say them
    # (the list had printed each law's repr; the repr stays in --json).
    assert "  1. passive: passive: F = 0 (no control force)" in out and "LQR(" not in out
    with pytest.raises(InputError, match="unknown name 'skyhok'"):
        _run(["compare", "--road", "iso8608:C", "--controllers", "skyhok"], capsys)


def test_actuator_energy_of_a_sinusoidal_power():
    """P = P0 sin(w t) over whole periods: supplied = absorbed = P0 T_total / pi."""
    dt, periods, f = 1e-4, 4, 2.0
    t = np.arange(0.0, periods / f + dt / 2, dt)
    p0 = 100.0
    figures = actuator_energy(p0 * np.sin(2 * np.pi * f * t), dt)
    expected = p0 * t[-1] / np.pi
    # Trapezoidal rule on 5000 samples per period: 1e-6 relative.
    assert figures["energy_supplied"] == pytest.approx(expected, rel=1e-6)
    assert figures["energy_absorbed"] == pytest.approx(expected, rel=1e-6)
    assert abs(figures["net_work"]) < 1e-6 * expected


def test_actuator_report_per_corner(wu2020):
    from ridecast.control import Skyhook
    from ridecast.road.wheels import WheelInputs

    t = np.arange(0.0, 1.0, 0.001)
    z = 0.01 * np.sin(2 * np.pi * 1.5 * t)
    zd = 0.01 * 2 * np.pi * 1.5 * np.cos(2 * np.pi * 1.5 * t)
    inputs = WheelInputs(time=t, vertical=np.tile(z, (4, 1)), vertical_velocity=np.tile(zd, (4, 1)))
    response = simulate_controlled("full7", wu2020, inputs, Skyhook(c_sky=2000.0))
    report = actuator_report(response)
    assert list(report) == ["front_left", "front_right", "rear_left", "rear_right"]
    force = response["front_left_actuator_force"][0]
    assert report["front_left"]["force_peak"] == pytest.approx(np.abs(force).max())
    assert report["front_left"]["force_rms"] == pytest.approx(np.sqrt(np.mean(force**2)))


def test_compare_rejects_a_zero_force_limit_once(capsys):
    from ridecast.cli import main

    status = main(["compare", "--road", "iso8608:C", "--f-max", "0", "--controllers", "skyhook"])
    err = capsys.readouterr().err
    assert status == 2
    assert "--f-max 0.0: must be a finite number > 0 [N]" in err and "Traceback" not in err


SIMULATE = ["simulate", "--model", "full7", "--road", "iso8608:C", "--seed", "2", "--speed", "20"]


def test_simulate_controller_json_reports_actuators(capsys, wu2020):
    from ridecast.cli import main
    from ridecast.control import Skyhook, actuator_summary
    from ridecast.models import build
    from ridecast.road import iso8608_profiles, wheel_inputs

    spec = "skyhook:c_sky=2500,f_max=300"
    argv = [*SIMULATE, "--duration", "1", "--controller", spec, "--json"]
    assert main(argv) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["controller"]["spec"] == spec
    assert document["controller"]["method"] == "stepper"  # f_max: nonlinear route
    assert set(document["actuators"]) == {"front_left", "front_right", "rear_left", "rear_right"}
    assert "front_left_actuator_force" in document["metrics"]
    # The same road through the library: the CLI only orchestrates.
    law = Skyhook(c_sky=2500.0).with_actuator(f_max=300.0)
    assert document["controller"]["law"] == repr(law)  # exact, for Python
    assert document["controller"]["description"] == law.describe()  # for an engineer
    assert "c_sky = 2500 N s/m; actuator |F| <= 300 N" in law.describe()
    profile = iso8608_profiles(
        "C", 20 + wu2020.wheelbase + 0.02, 0.02, track_width=wu2020.track_width, seed=2
    ).realization(0)
    inputs = wheel_inputs(profile, wu2020, 20.0, 1.0, 1e-3)
    response = simulate_controlled(build(wu2020, "full7"), None, inputs, law)
    expected = actuator_summary(
        response["rear_left_actuator_force"][0], response["rear_left_actuator_power"][0], 1e-3
    )
    figures = document["actuators"]["rear_left"]
    for key in ("force_rms", "force_peak", "energy_supplied", "energy_absorbed"):
        assert figures[key] == pytest.approx(float(expected[key]), rel=1e-12), key
    peaks = [entry["force_peak"] for entry in document["actuators"].values()]
    assert 250.0 < max(peaks) <= 300.0  # the limit acts (measured 297.6 N), never exceeded


def test_simulate_controller_table(capsys):
    from ridecast.cli import main

    assert main([*SIMULATE, "--duration", "0.5", "--controller", "semi_skyhook"]) == 0
    out = capsys.readouterr().out
    # The law in words (Law.describe), not its repr: the semi-active damper and its range.
    assert "controller semi_skyhook (stepper route): semi_skyhook: damper F = -c v_r" in out
    assert "c_max = 4000 N s/m" in out and "OnOffSkyhook(" not in out
    assert "force rms" in out and "absorbed" in out
    assert "absorbed (mean over realisations)" not in out
    # several realisations: the actuator figures are means, said as the channel table says it
    assert (
        main([*SIMULATE, "--duration", "0.5", "--realizations", "2", "--controller", "skyhook"])
        == 0
    )
    out = capsys.readouterr().out
    assert "absorbed (mean over realisations)" in out


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("skyhoook", "unknown name 'skyhoook'; names: passive, skyhook"),
        ("skyhook:c_sk=2500", "unknown parameter 'c_sk'; skyhook takes c_sky"),
        ("skyhook:c_sky=-2500", "c_sky [N s/m] = -2500.0: must be a finite number >= 0"),
        ("lqr:f_min=500,f_max=200", "f_min = 500.0 N must be below f_max = 200.0 N"),
        ("semi_skyhook:c_max=nan", "c_max [N s/m] = nan: must be a finite number"),
        # Each asked the stepper for 64 762 to 2 000 000 RK4 steps per sample: a silent hang.
        ("skyhook:c_sky=2000,time_constant=1e-9", "shortest actuator time_constant 1e-09 s"),
        ("semi_skyhook:c_max=1e9", "needs RK4 steps of"),
        # scipy's LinAlgWarning used to print (with its source path) before the message.
        ("lqr:comfort_weight=1e300", "lqr: the Riccati equation"),
    ],
)
def test_simulate_bad_controller_exit_2_without_traceback(capsys, spec, message):
    from ridecast.cli import main

    assert main([*SIMULATE, "--duration", "0.5", "--controller", spec]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert message in captured.err and "Traceback" not in captured.err
    assert "Warning" not in captured.err


def test_a_damper_has_no_dead_band_and_compare_shows_progress(capsys, monkeypatch):
    # f_min = 200 N on a 300 N s/m soft damper switched it off below 0.67 m/s, nearly all of
    # a road's travel rates: refused in a spec, and --f-min is for the active laws only.
    from ridecast.cli import main, simulate
    from ridecast.control import parse_controller

    with pytest.raises(InputError, match="a damper has no dead band"):
        parse_controller("semi_skyhook:f_min=200")
    args = argparse.Namespace(
        controllers="semi_skyhook,skyhook", controller=None, f_max=None, f_min=200.0
    )
    laws = compare.controllers_from_args(args)
    assert laws["semi_skyhook"].actuator.f_min is None
    assert laws["skyhook"].actuator.f_min == 200.0
    # A controlled comparison long enough shows each law's progress (it said nothing).
    monkeypatch.setattr(simulate, "CONTROLLED_PROGRESS_SAMPLES", 100)
    argv = ["compare", "--road", "iso8608:C", "--seed", "1", "--duration", "0.5", "--f-min",
            "200", "--controllers", "semi_skyhook,skyhook"]  # fmt: skip
    assert main(argv) == 0
    err = capsys.readouterr().err
    assert "semi_skyhook (1/2) [####################] 100%" in err


def test_compare_says_an_unstable_loop(capsys):
    # An ideal 20 kN s/m groundhook destabilises full8 (exit 2, the law named); limited to
    # 2000 N it runs, and the command says the loop is unstable until the actuators saturate.
    from ridecast.cli import main

    base = ["compare", "--road", "iso8608:C", "--seed", "1", "--duration", "0.5"]
    assert main([*base, "--controllers", "groundhook:c_ground=20000"]) == 2
    err = capsys.readouterr().err
    # the law in words (it had been its repr, "Groundhook(c_ground=20000.0, actuator=...")
    assert "groundhook: F = " in err and "c_ground = 20000 N s/m" in err
    assert "Groundhook(" not in err and "the closed loop is unstable" in err
    assert main([*base, "--f-max", "2000", "--controllers", "groundhook:c_ground=20000"]) == 0
    err = capsys.readouterr().err
    assert "ridecast compare: warning: " in err and "only the force limit f_max bounds" in err


def test_compare_says_which_laws_lift_a_tyre_off(capsys):
    parser = argparse.ArgumentParser()
    compare.register(parser.add_subparsers())
    argv = ["compare", "--model", "full8", "--road", "iso8608:E", "--seed", "1", "--duration"]
    args = parser.parse_args([*argv, "2", "--controllers", "passive,skyhook"])
    assert args.func(args) == 0
    captured = capsys.readouterr()
    row = next(line for line in captured.out.splitlines() if line.startswith("tyre lift-off"))
    assert all(float(value) > 0.01 for value in row.split()[-2:])
    assert "warning: the tyres would lift off" in captured.err
    assert "(under passive " in captured.err and ", under skyhook " in captured.err


def test_comparison_needs_controlled_responses_and_a_mapping(wu2020):
    # A passive ridecast.simulate response ended in a zero-size ValueError with numpy
    # RuntimeWarnings; a list of laws in an AttributeError (.items).
    from ridecast.control import Skyhook, compare_controllers, comparison_metrics
    from ridecast.models import build
    from ridecast.road.wheels import WheelInputs
    from ridecast.simulate import simulate

    t = np.arange(0.0, 0.3, 0.002)
    z = np.tile(0.01 * np.sin(2 * np.pi * 2.0 * t), (4, 1))
    inputs = WheelInputs(time=t, vertical=z, vertical_velocity=np.zeros_like(z))
    passive = simulate(build(wu2020, "quarter"), inputs)
    with pytest.raises(InputError, match="response: Response has no <corner>_actuator_force"):
        comparison_metrics(passive)
    with pytest.raises(InputError, match=r"controllers: a list: must be a \{label: controller\}"):
        compare_controllers("quarter", wu2020, inputs, [Skyhook()])
    figures = compare_controllers("quarter", wu2020, inputs, {"skyhook": Skyhook()})
    assert figures["skyhook"]["force_rms"] > 0.0


def test_compare_records_the_quarter_cars_corner_and_sprung_mass(capsys):
    # Neither --corner nor --sprung-mass was in the text header or the JSON "run" block.
    argv = ["compare", "--model", "quarter", "--corner", "rear_left", "--sprung-mass", "300",
            "--road", "iso8608:C", "--duration", "0.5", "--dt", "0.002",
            "--controllers", "passive"]  # fmt: skip
    status, out = _run(argv, capsys)
    assert status == 0
    assert out.startswith("wu2020: quarter (rear_left, sprung mass 300 kg) on iso8608:C")
    status, out = _run([*argv, "--json"], capsys)
    run = json.loads(out)["run"]
    assert run["corner"] == "rear_left" and run["sprung_mass"] == 300.0
    status, out = _run(["compare", "--model", "half", *argv[7:], "--json"], capsys)
    assert "corner" not in json.loads(out)["run"]  # a full or half car has no such option


def test_compare_says_what_the_actuator_rows_measure(capsys, monkeypatch):
    # A semi-active column's actuator is the whole damper (the passive one removed), an
    # active column's the force added to the passive damper: on the quarter car (default
    # 10 s class C road) the force RMS read 573 N semi_skyhook, 178 N skyhook, unlabelled.
    argv = ["compare", "--model", "quarter", "--road", "iso8608:C", "--duration", "0.5",
            "--dt", "0.002", "--controllers", "passive,skyhook,semi_skyhook,lqr"]  # fmt: skip
    status, out = _run(argv, capsys)
    assert status == 0
    lines = out.splitlines()
    note = lines.index("actuator rows:")
    # In column order, the passive column too (its 0 J is no damper absorbing nothing).
    assert lines[note + 1 : note + 4] == [
        "  passive (passive): no actuator (0); the passive damper's force is not counted",
        "  skyhook, lqr (active): the force added to the passive damper, which stays",
        "  semi_skyhook (semi-active): the whole controllable damper, which replaces the "
        "passive damper",
    ]
    status, out = _run([*argv, "--json"], capsys)
    document = json.loads(out)
    kinds = {c["spec"]: c["kind"] for c in document["controllers"]}
    assert kinds == {
        "passive": "passive",
        "skyhook": "active",
        "semi_skyhook": "semi_active",
        "lqr": "active",
    }
    for key in ("force_rms", "force_peak", "energy_supplied", "energy_absorbed"):
        assert set(document["rows"][key]["actuator"]) == set(kinds.values())  # every kind
    assert "actuator" not in document["rows"]["travel_rms"]
    # --help says both, and that --f-max caps a damper's force (a blow-off valve).
    monkeypatch.setenv("COLUMNS", "1000")  # one line per option: no hyphen broken at a wrap
    parser = argparse.ArgumentParser()
    compare.register(parser.add_subparsers())
    with pytest.raises(SystemExit):
        parser.parse_args(["compare", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "the actuator is the whole controllable damper, which replaces the passive" in text
    assert "on a semi-active damper a blow-off cap" in text


@pytest.mark.parametrize(
    "controllers",
    ["skyhook,Skyhook", "skyhook,skyhook:c_sky=2500", "lqr,lqr:reference=road,force_weight=1e-6"],
)
def test_compare_refuses_one_law_under_two_specs(capsys, controllers):
    # Two spellings of one law had run it twice, two identical columns.
    with pytest.raises(InputError, match="is the same law as"):
        _run(
            ["compare", "--road", "iso8608:C", "--duration", "0.5", "--controllers", controllers],
            capsys,
        )


def test_compare_refuses_one_law_made_equal_by_f_max(capsys):
    argv = ["compare", "--road", "iso8608:C", "--duration", "0.5", "--f-max", "2000"]
    argv += ["--controllers", "skyhook,skyhook:f_max=2000"]
    with pytest.raises(InputError, match="'skyhook:f_max=2000' is the same law as 'skyhook'"):
        _run(argv, capsys)


def test_compare_says_a_dead_band_above_the_force_limit_once(capsys):
    from ridecast.cli import main

    argv = ["compare", "--road", "iso8608:C", "--duration", "0.5"]
    status = main([*argv, "--f-max", "100", "--f-min", "200"])
    err = capsys.readouterr().err
    assert status == 2 and "Traceback" not in err
    # One line naming both options (each of the four active default laws had repeated it).
    assert err.count("must be below") == 1
    assert "--f-min 200.0 N (dead band) must be below --f-max 100.0 N" in err
    # A spec's own f_max against --f-min: the error says the limit came from --f-min.
    status = main([*argv, "--controllers", "skyhook:f_max=100", "--f-min", "200"])
    err = capsys.readouterr().err
    assert status == 2 and "controller 'skyhook:f_max=100' with --f-min 200:" in err


def test_compare_checks_every_law_before_running_any(capsys, monkeypatch):
    import ridecast.control

    def no_run(*args, **kwargs):
        raise AssertionError("a law ran before the bad one was found")

    monkeypatch.setattr(ridecast.control, "compare_controllers", no_run)
    argv = ["compare", "--road", "iso8608:C", "--duration", "0.5", "--controllers"]
    argv += ["skyhook:f_max=2000,skyhook:time_constant=1e-8,groundhook:c_ground=20000"]
    with pytest.raises(InputError) as caught:
        _run(argv, capsys)
    problems = caught.value.problems
    # Each bad law named with its own reason (the step-size error had named no law).
    first = problems.index("controller 'skyhook:time_constant=1e-8':")
    assert "needs RK4 steps" in problems[first + 1]
    second = problems.index("controller 'groundhook:c_ground=20000':")
    assert "the closed loop is unstable" in problems[second + 1]


def test_compare_says_a_seat_record_too_short_for_its_a_w(capsys):
    # simulate warned that a_w misses the bottom of Wk's band on a record under 2.5 s (one
    # period of 0.4 Hz); compare tabulated the same a_w without a word.
    from ridecast.cli import main

    base = ["compare", "--road", "iso8608:C", "--seed", "1", "--dt", "0.002"]
    assert main([*base, "--duration", "0.5", "--controllers", "passive"]) == 0
    err = capsys.readouterr().err
    assert "ridecast compare: warning: seat_acc: the record (0.502 s) is shorter than one" in err
    assert "Wk's lower band limit 0.4 Hz (2.5 s)" in err
    # A record of 2.5 s holds the period; a quarter car has no seat row to warn of.
    assert main([*base, "--duration", "2.5", "--controllers", "passive"]) == 0
    assert "shorter than one period" not in capsys.readouterr().err
    assert main([*base, "--duration", "0.5", "--model", "quarter", "--controllers", "passive"]) == 0
    assert "shorter than one period" not in capsys.readouterr().err
