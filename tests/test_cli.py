"""The ``ridecast`` command as a whole: every sub-command registered, a fast start."""

import subprocess
import sys

import pytest

from ridecast.cli import COMMAND_MODULES, build_parser, main


def test_every_command_is_registered():
    commands = build_parser()._subparsers._group_actions[0].choices
    expected = {module.rsplit(".", 1)[1].replace("_", "-") for module in COMMAND_MODULES}
    assert set(commands) == expected
    assert {"simulate", "compare", "rig", "forecast", "case-study"} <= set(commands)


def test_parser_does_not_import_numpy():
    # `ridecast --help` must start fast: numpy alone costs ~0.3 s to import here.
    code = "import sys, ridecast.cli as c; c.build_parser(); print('numpy' in sys.modules)"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "False"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["modes", "--vehicle", "no_such_car"], "neither a preset"),
        (["road", "--class", "Z"], "road class 'Z'"),
        (["simulate", "--road", "iso8608:C", "--speed", "-3"], "--speed -3.0: must be"),
        (["compare", "--road", "iso8608:C", "--controllers", "skyhook:c_sky=-1"], "c_sky [N s/m]"),
        (["decouple", "--vehicle", "no_such_car"], "neither a preset"),
        (["rig", "--road", "iso8608:C", "--duration", "0", "--out", "never"], "--duration 0.0:"),
        # skips the road
        (["rig", "--road", "iso8608:C", "--dt", "0.05", "--out", "never"], "1 m per step"),
        # 2 % typed as a percentage: 200 % noise had been written as a rig record.
        (["rig", "--road", "iso8608:C", "--noise", "2", "--out", "never"], "2 % is 0.02"),
        (["forecast", "no_such_directory"], "does not exist"),
        (["case-study", "--speed", "-1", "--no-files"], "speed = -1.0: must be"),
        (["case-study", "--seed", "-1", "--no-files"], "seed = -1: must be"),
        (["case-study", "--no-files", "--out", "ignored"], "--no-files writes nothing"),
        (["compare", "--road", "iso8608:C", "--controllers", ""], "names no controller"),
    ],
)
def test_bad_input_exits_2_with_a_message(argv, message, capsys):
    # Each case names its own rule: exit 2 alone had passed with the --speed and --duration
    # checks removed (later checks then refused the run with "use --dt <= -0.0589 s").
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"ridecast {argv[0]}: error:")
    assert message in err and "Traceback" not in err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        # A file the command writes in a folder that does not exist: said before the road
        # is generated.
        (["road", "--class", "C", "--seed", "1", "--out", "/nonexistent/x.csv"], "no folder"),
        # A plot format matplotlib cannot write: refused before the road is generated.
        (["road", "--class", "C", "--seed", "1", "--plot", "p.txt"], "must end in one of"),
        # 1e10 samples (10 s at 1 ns) need ~3.7 TB: refused before the run (at 1e-7 s, on a
        # 24 GB machine, the run used to grow to 9 GB with no word for 40 s).
        (["simulate", "--road", "iso8608:C", "--seed", "1", "--dt", "1e-9"], "GB available"),
        (["compare", "--road", "iso8608:C", "--realizations", "100000000"], "GB available"),
    ],
)
def test_file_and_memory_errors_are_messages(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"ridecast {argv[0]}: error:") and message in err
    assert "Traceback" not in err


def test_unknown_option_shows_the_sub_command_usage(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["rig", "--road", "iso8608:C", "--out", "x", "--model", "full8"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: ridecast rig")
    assert "unrecognized arguments: --model full8" in err


def test_memory_check_counts_what_each_command_holds(monkeypatch):
    # 1 GB available, 10 s at 1 kHz, 250 MB base: simulate holds ~58 arrays of 10 001
    # doubles per realisation (up to 161 realisations fit), compare with its five laws ~100
    # (93 fit).
    from ridecast.cli import compare, options

    monkeypatch.setattr(options, "_available_memory", lambda: 1e9)
    parser = build_parser()
    road = ["--road", "iso8608:C", "--realizations", "150"]
    simulate_args = parser.parse_args(["simulate", *road])
    compare_args = parser.parse_args(["compare", *road])
    assert options.check_road_options(simulate_args) == []
    problems = compare._check(compare_args)
    assert len(problems) == 1 and "GB available" in problems[0]


@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "--road", "iso8608:C", "--out", "{folder}/r.csv"],
        ["road", "--class", "C", "--out", "{folder}/r.csv"],
        ["road", "--class", "C", "--plot", "{folder}/r.png"],
        ["rig", "--road", "iso8608:C", "--out", "{folder}/rig"],
    ],
)
def test_an_unwritable_out_fails_before_the_run(argv, tmp_path, monkeypatch, capsys):
    # /sys or a read-only folder: the run took its time and then failed (200 realisations:
    # 4 s, no table). The probe is a temporary file, faked to fail here (the tests may run
    # as root, whom chmod does not stop).
    import tempfile

    from ridecast import files

    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    work = []
    monkeypatch.setattr(tempfile, "TemporaryFile", refuse)
    monkeypatch.setattr(files.tempfile, "TemporaryFile", refuse)
    import ridecast.road

    monkeypatch.setattr(ridecast.road, "road_wheel_inputs", lambda *a, **k: work.append(1))
    monkeypatch.setattr(ridecast.road, "iso8608_profile", lambda *a, **k: work.append(1))
    argv = [a.format(folder=tmp_path) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Permission denied" in err and "Traceback" not in err and work == []


def test_forecast_out_must_be_a_csv_file(tmp_path, capsys):
    assert main(["forecast", str(tmp_path), "--out", str(tmp_path / "f.txt")]) == 2
    assert "the file name must end in .csv" in capsys.readouterr().err


def test_an_empty_out_folder_name_is_refused(tmp_path, capsys, monkeypatch):
    # Path('') is the working folder: `rig --out ''` wrote rig.toml and the corners there.
    monkeypatch.chdir(tmp_path)
    argv = ["rig", "--road", "iso8608:C", "--duration", "2", "--out", ""]
    assert main(argv) == 2
    assert "--out '': an empty or blank name; give a folder" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_failed_rig_run_leaves_no_folder(tmp_path, capsys):
    # --out is made before the run (to fail early); an unstable law then failed the run and
    # left an empty folder behind.
    out = tmp_path / "nest" / "a" / "rig"
    argv = ["rig", "--road", "iso8608:C", "--duration", "2", "--out", str(out)]
    assert main([*argv, "--controller", "groundhook:c_ground=20000"]) == 2
    assert "unstable" in capsys.readouterr().err and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", ["modes", "simulate", "compare"])
def test_the_default_model_fits_every_preset(command, capsys):
    # --model defaulted to full8, which needs a [seat]: `ridecast modes --vehicle mpe2023`
    # (a built-in preset without one) exited 2. The default is full8 with a seat, else full7.
    import json

    run = {
        "modes": [],
        "simulate": ["--road", "iso8608:A", "--duration", "0.2"],
        "compare": ["--road", "iso8608:A", "--duration", "0.2", "--controllers", "passive"],
    }[command]
    for vehicle, model in (("mpe2023", "full7"), ("wu2020", "full8")):
        assert main([command, "--vehicle", vehicle, *run, "--json"]) == 0, capsys.readouterr()
        document = json.loads(capsys.readouterr().out)
        assert (document["run"] if "run" in document else document)["model"] == model
    parser = build_parser()._subparsers._group_actions[0].choices[command]
    help_text = " ".join(parser.format_help().split())
    assert "default full8 if the vehicle has a [seat], else full7" in help_text
