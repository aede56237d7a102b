"""``ridecast simulate``, through the command line's entry point."""

from __future__ import annotations

import json

import numpy as np
import pytest

import ridecast
from ridecast import models, road
from ridecast.cli import main
from ridecast.cli import simulate as command
from ridecast.metrics import weighted_rms
from ridecast.simulate import Response, simulate


def run(argv: list[str]) -> int:
    """``ridecast simulate ARGV``: the exit status (2 for bad input)."""
    return main(["simulate", *argv])


def test_json_metrics_match_the_library(capsys, wu2020):
    status = run(
        [
            "--model",
            "full8",
            "--road",
            "iso8608:C",
            "--seed",
            "3",
            "--speed",
            "20",
            "--duration",
            "4",
            "--json",
        ]
    )
    assert status == 0
    captured = capsys.readouterr()
    assert captured.err == ""  # no progress line in --json mode
    document = json.loads(captured.out)
    assert set(document["comfort"]) >= {"seat_weighted_rms", "seat_vdv", "reaction"}
    # Same road and model through the library: the CLI only orchestrates.
    model = models.build(wu2020, "full8")
    profile = road.iso8608_profiles(
        "C", 20 * 4 + wu2020.wheelbase + 0.02, 0.02, track_width=wu2020.track_width, seed=3
    ).realization(0)
    response = simulate(model, road.wheel_inputs(profile, wu2020, 20.0, 4.0, 1e-3))
    heave = response["heave_acc"][0]
    # the same computation, through JSON's exact float repr: round-off only
    assert document["metrics"]["heave_acc"]["rms"] == pytest.approx(
        np.sqrt(np.mean(heave**2)), rel=1e-12
    )
    assert document["comfort"]["seat_weighted_rms"] == pytest.approx(
        float(weighted_rms(response["seat_acc"][0], 1000.0, "Wk")), rel=1e-9
    )
    assert document["run"]["realizations"] == 1
    # Provenance: which ridecast and which vehicle (a preset, or a file by absolute path:
    # an edited copy of wu2020 keeps the name wu2020).
    assert document["run"]["ridecast"] == ridecast.__version__
    assert document["run"]["vehicle_source"] == "preset wu2020"


def test_dof_states_and_a_channel_selection_on_request(tmp_path, capsys, wu2020):
    # The issue: "displacements and velocities of every DOF on request"; --channels keeps some.
    nc = tmp_path / "states.nc"
    chosen = ["heave", "heave_velocity", "seat_acc", "front_left_tire_force"]
    base = ["--model", "full8", "--road", "iso8608:C", "--seed", "3", "--duration", "3"]
    argv = [*base, "--states", "--channels", ",".join(chosen), "--out", str(nc), "--json"]
    assert run(argv) == 0
    document = json.loads(capsys.readouterr().out)
    assert list(document["metrics"]) == chosen
    assert list(document["tire"]) == ["front_left_tire_force"]  # its static load only
    assert document["comfort"]["seat_weighted_rms"] > 0
    assert document["run"]["channels"] == chosen  # the document says which selection it is
    stored = Response.from_netcdf(nc)
    model = models.build(wu2020, "full8")
    profile = road.iso8608_profiles(
        "C", 20 * 3 + wu2020.wheelbase + 0.02, 0.02, track_width=wu2020.track_width, seed=3
    ).realization(0)
    inputs = road.wheel_inputs(profile, wu2020, 20.0, 3.0, 1e-3)
    library = simulate(model, inputs, include_states=True, channels=chosen)
    assert stored.channels == chosen
    assert np.array_equal(stored.values, library.values)  # the same computation, bit for bit
    # Every DOF with --states alone; a DOF without --states, an unknown channel or a
    # selection under a controller: exit 2 before the run.
    assert run([*base, "--states", "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    metrics = document["metrics"]
    assert {*model.dofs, *(f"{dof}_velocity" for dof in model.dofs)} <= set(metrics)
    assert document["run"]["channels"] == list(metrics)
    assert run([*base, "--json"]) == 0  # no selection: every channel, not listed again
    assert "channels" not in json.loads(capsys.readouterr().out)["run"]
    for bad, message in (
        (["--channels", "heave"], "--states"),
        (["--channels", "heave_acc,nope"], "unknown 'nope'"),
        (["--channels", "heave_acc,,seat_acc"], "comma-separated"),
        (["--states", "--controller", "skyhook"], "passive car, not with --controller (the "),
        (["--channels", "heave_acc", "--controller", "skyhook"], "actuator report reads"),
    ):
        assert run([*base, *bad]) == 2
        assert message in capsys.readouterr().err


def test_controlled_runs_carry_the_same_provenance(wu2020):
    from ridecast.control import OnOffSkyhook, Skyhook, simulate_controlled

    inputs = road.road_wheel_inputs(wu2020, 20.0, 0.5, road="iso8608:C", seed=1, dt=1e-3)
    for law in (Skyhook(c_sky=2000.0), OnOffSkyhook(c_min=300.0, c_max=4000.0)):
        attrs = simulate_controlled("full8", wu2020, inputs, law).attrs
        assert attrs["ridecast"] == ridecast.__version__
        assert attrs["vehicle_source"] == "preset wu2020"


def test_vehicle_file_source_is_its_absolute_path(tmp_path, monkeypatch):
    from ridecast.vehicle import load_vehicle, preset_text

    (tmp_path / "copy.toml").write_text(preset_text("wu2020"), encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    vehicle = load_vehicle("copy.toml")
    assert vehicle.name == "wu2020" and vehicle.source == str(tmp_path / "copy.toml")


def test_table_csv_and_netcdf_outputs(tmp_path, capsys):
    csv = tmp_path / "out.csv"
    assert (
        run(
            [
                "--model",
                "quarter",
                "--corner",
                "rear_left",
                "--road",
                "iso8608:B",
                "--seed",
                "1",
                "--duration",
                "2",
                "--out",
                str(csv),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "heave_acc" in text and "rear_left_tire_force" in text
    back = Response.from_csv(csv)
    assert back.channels[0] == "heave_acc" and back.time[-1] == pytest.approx(2.0)
    nc = tmp_path / "out.nc"
    assert (
        run(
            [
                "--model",
                "full8",
                "--road",
                "iso8608:C",
                "--seed",
                "1",
                "--duration",
                "1",
                "--realizations",
                "3",
                "--out",
                str(nc),
                "--json",
            ]
        )
        == 0
    )
    document = json.loads(capsys.readouterr().out)
    assert len(document["metrics"]["heave_acc"]["rms"]) == 3
    stored = Response.from_netcdf(nc)
    assert stored.realizations == 3
    # The JSON holds every realisation's RMS, and the realisations differ (independent roads).
    rms = np.sqrt(np.mean(stored["heave_acc"] ** 2, axis=1))
    assert np.allclose(rms, document["metrics"]["heave_acc"]["rms"], rtol=1e-12)
    assert len(set(np.round(rms, 12))) == 3
    # The files say how to run them again (they had said only vehicle, model and speed): the
    # same run from the stored attributes gives the same numbers.
    run_block = {k: stored.attrs[k] for k in ("road", "seed", "duration", "dt", "realizations")}
    assert run_block == {
        "road": "iso8608:C", "seed": 1, "duration": 1.0, "dt": 0.001, "realizations": 3,
    }  # fmt: skip
    assert Response.from_csv(csv).attrs["road"] == "iso8608:B"
    again = tmp_path / "again.nc"
    argv = ["--model", stored.attrs["model"], "--road", stored.attrs["road"]]
    argv += ["--seed", str(stored.attrs["seed"]), "--duration", str(stored.attrs["duration"])]
    argv += ["--dt", str(stored.attrs["dt"]), "--realizations", str(stored.attrs["realizations"])]
    assert run([*argv, "--out", str(again), "--json"]) == 0
    capsys.readouterr()
    assert np.array_equal(Response.from_netcdf(again).values, stored.values)


def test_csv_of_several_realisations_says_it_holds_the_first(tmp_path, capsys):
    csv = tmp_path / "out.csv"
    argv = ["--model", "quarter", "--road", "iso8608:C", "--duration", "0.5", "--out", str(csv)]
    assert run([*argv, "--realizations", "3", "--json"]) == 0
    err = capsys.readouterr().err
    assert "the first of 3" in err and ".nc" in err
    assert Response.from_csv(csv).realizations == 1
    assert run(argv) == 0  # one realisation: nothing to say
    assert "CSV file holds" not in capsys.readouterr().err


def test_road_file(tmp_path, capsys, wu2020):
    profile = road.iso8608_profile("C", 100.0, 0.05, seed=4)
    path = tmp_path / "road.csv"
    profile.to_csv(path)
    assert (
        run(
            [
                "--model",
                "half",
                "--road-file",
                str(path),
                "--speed",
                "15",
                "--duration",
                "5",
                "--json",
            ]
        )
        == 0
    )
    assert "front_travel" in json.loads(capsys.readouterr().out)["metrics"]
    # Profile too short for 10 s at 15 m/s (needs 152.6 m): a clear error, status 2.
    assert run(["--road-file", str(path), "--speed", "15", "--duration", "10"]) == 2
    # Lateral tracks in the file: used by full14, named as unused by the others.
    lateral = road.iso8608_profile("C", 120.0, 0.05, seed=4, lateral_class="A")
    lateral.to_csv(path)
    capsys.readouterr()
    for model, warned in (("full8", True), ("full14", False)):
        argv = ["--model", model, "--road-file", str(path), "--duration", "2", "--json"]
        assert run(argv) == 0
        assert ("lateral tracks are not used" in capsys.readouterr().err) == warned


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--road", "iso8608:Q"], "road class 'Q'"),
        (["--road", "gauss:C"], "must be iso8608:CLASS"),
        (["--road", "iso8608:C", "--speed", "-5"], "--speed -5.0: must be"),
        (["--road", "iso8608:C", "--duration", "0"], "--duration 0.0: must be"),
        (["--road", "iso8608:C", "--dt", "nan"], "--dt nan: must be"),
        (["--road", "iso8608:C", "--realizations", "0"], "--realizations 0: must be"),
        (["--road", "iso8608:C", "--out", "result.txt"], "must end in .csv or .nc"),
        (["--road", "iso8608:C", "--model", "full8", "--corner", "front_left"], "apply to --model"),
        (["--road-file", "missing.csv"], "road file not found"),
    ],
)
def test_bad_options_exit_2(argv, message, capsys):
    # The message names the rule (exit 2 alone passed with the --speed check removed).
    assert run(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("ridecast simulate: error:") and "Traceback" not in err
    assert message in err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--road-file", "road.csv", "--lateral-road", "A"], "--lateral-road applies to a random"),
        (["--road", "iso8608:C", "--model", "full8", "--lateral-road", "A"], "no lateral road"),
        (["--road", "iso8608:C", "--out", "no_such_folder/r.csv"], "no folder"),
        (["--road", "iso8608:C", "--out", "no_such_folder/r.nc"], "no folder"),
    ],
)
def test_options_that_cannot_apply_fail_before_the_run(argv, message, capsys, monkeypatch):
    def never(*args, **kwargs):
        raise AssertionError("the run should not start")

    monkeypatch.setattr(command, "run_simulation", never)
    assert run(argv) == 2
    assert message in capsys.readouterr().err


def test_time_step_must_resolve_the_road(capsys):
    # At 20 m/s the shortest ISO 8608 wavelength, 1 / 2.83 m, needs dt <= 8.83 ms (two
    # samples per wavelength); at dt = 0.3 s the wheels would skip 6 m of road per step.
    quarter = ["--model", "quarter", "--road", "iso8608:C", "--seed", "1", "--duration", "1"]
    assert run([*quarter, "--dt", "0.3"]) == 2
    assert "use --dt <= 0.00883 s" in capsys.readouterr().err
    assert run([*quarter, "--dt", "0.0088", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["run"]["dt"] == pytest.approx(0.0088)


def test_out_of_memory_is_a_clear_error(capsys, monkeypatch):
    def too_big(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(command, "run_simulation", too_big)
    assert run(["--model", "quarter", "--road", "iso8608:C", "--duration", "1"]) == 2
    assert "not enough memory" in capsys.readouterr().err


def test_unknown_model_is_rejected_by_the_parser():
    with pytest.raises(SystemExit) as error:  # argparse choices: exit status 2
        run(["--model", "full9", "--road", "iso8608:C"])
    assert error.value.code == 2


def test_progress_line_on_long_runs(capsys, monkeypatch):
    monkeypatch.setattr(command, "PROGRESS_SAMPLES", 1000)
    assert run(["--model", "quarter", "--road", "iso8608:C", "--seed", "1", "--duration", "1"]) == 0
    err = capsys.readouterr().err
    # the road's generation has its own bar (it had taken 6 of a silent 27 s at 500 roads)
    assert "road [####################] 100%" in err
    assert "simulating [####################] 100%" in err
    # stderr is no terminal here: a line per 25 %, no carriage returns (a log had one
    # 883-byte line of redrawn bars)
    assert "\r" not in err and err.count("simulating [") == 5


def test_controller_hook_routes_to_the_control_module(monkeypatch, wu2020):
    import ridecast.control

    seen = {}

    def fake(model, vehicle, wheel_inputs, controller, **options):
        seen["controller"] = controller
        return "controlled"

    monkeypatch.setattr(ridecast.control, "simulate_controlled", fake, raising=False)
    model = models.build(wu2020, "quarter")
    inputs = road.wheel_inputs(
        road.iso8608_profile("C", 30.0, 0.02, seed=1), wu2020, 10.0, 1.0, 1e-3
    )
    assert command.run_simulation(model, inputs, controller="skyhook") == "controlled"
    assert seen["controller"] == "skyhook"


def test_no_seed_runs_are_reproducible(capsys):
    # Without --seed each run drew a new road: two runs gave 0.73 and 0.63 m/s^2 heave RMS.
    argv = ["simulate", "--model", "quarter", "--road", "iso8608:C", "--duration", "1", "--json"]
    runs = []
    for _ in range(2):
        assert main(argv) == 0
        runs.append(json.loads(capsys.readouterr().out))
    assert runs[0]["run"]["seed"] == 0
    assert runs[0]["metrics"] == runs[1]["metrics"]


def test_tyres_lifting_off_are_said(capsys):
    # Class E at 20 m/s lifts the wheels in part of the samples, where the linear tyre pulls:
    # a run had reported its comfort with no word of it (exit status 0 is kept: the
    # figures are the linear model's).
    argv = ["--model", "full8", "--road", "iso8608:E", "--seed", "1", "--duration", "3"]
    assert run(argv) == 0
    captured = capsys.readouterr()
    assert "ridecast simulate: warning: the tyres would lift off" in captured.err
    assert "lift-off in" in captured.out
    assert run([*argv[:3], "iso8608:B", *argv[4:]]) == 0
    captured = capsys.readouterr()
    assert "lift off" not in captured.err and "lift-off" not in captured.out


def test_netcdf_without_xarray_fails_before_the_run(tmp_path, monkeypatch, capsys):
    # Without xarray the run went to its end, then exited 2 with nothing printed or written.
    import ridecast.road
    import ridecast.simulate
    from ridecast.errors import InputError

    def missing():
        raise InputError("NetCDF files need xarray and netCDF4: pip install 'ridecast[io]'")

    monkeypatch.setattr(ridecast.simulate, "require_xarray", missing)
    monkeypatch.setattr(ridecast.road, "road_wheel_inputs", lambda *a, **k: pytest.fail("ran"))
    assert run(["--road", "iso8608:C", "--out", str(tmp_path / "r.nc")]) == 2
    assert "ridecast[io]" in capsys.readouterr().err


def test_a_quarter_car_run_records_its_corner_and_sprung_mass(capsys, tmp_path):
    # simulate's header, its JSON "run" block and modes --json had said "quarter" only: a
    # --sprung-mass 300 run could not be told from (or repeated as) the 341 kg default.
    argv = ["--model", "quarter", "--corner", "rear_left", "--sprung-mass", "300",
            "--road", "iso8608:C", "--duration", "0.5", "--dt", "0.002"]  # fmt: skip
    assert run(argv) == 0
    out = capsys.readouterr().out
    assert out.startswith("wu2020: quarter (rear_left, sprung mass 300 kg) on iso8608:C")
    assert run([*argv, "--json"]) == 0
    record = json.loads(capsys.readouterr().out)["run"]
    assert record["corner"] == "rear_left" and record["sprung_mass"] == 300.0
    assert run(["--model", "full7", *argv[6:], "--json"]) == 0
    assert "sprung_mass" not in json.loads(capsys.readouterr().out)["run"]
    assert main(["modes", *argv[:6], "--json"]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["corner"] == "rear_left" and document["sprung_mass"] == 300.0
    # ... and so do its files, passive or controlled (--out had said "quarter" only)
    from ridecast.simulate import Response

    for extra in ([], ["--controller", "skyhook"]):
        path = tmp_path / f"quarter{len(extra)}.csv"
        assert run([*argv, *extra, "--out", str(path)]) == 0
        attrs = Response.from_csv(path).attrs
        assert attrs["corner"] == "rear_left" and attrs["sprung_mass"] == 300.0, extra
