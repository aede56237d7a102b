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
    "argv",
    [
        ["modes", "--vehicle", "no_such_car"],
        ["road", "--class", "Z"],
        ["simulate", "--road", "iso8608:C", "--speed", "-3"],
        ["compare", "--road", "iso8608:C", "--controllers", "skyhook:c_sky=-1"],
        ["decouple", "--vehicle", "no_such_car"],
        ["rig", "--road", "iso8608:C", "--duration", "0", "--out", "never"],
        ["rig", "--road", "iso8608:C", "--dt", "0.05", "--out", "never"],  # skips the road
        ["forecast", "no_such_directory"],
        ["case-study", "--speed", "-1", "--no-files"],
    ],
)
def test_bad_input_exits_2_with_a_message(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"ridecast {argv[0]}: error:")
    assert "Traceback" not in err
