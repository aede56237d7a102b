"""``ridecast simulate``: time response of a vehicle model on a road, and its ride metrics."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ridecast.cli.options import (
    add_model_options,
    add_road_options,
    add_vehicle_option,
    build_model,
    check_road_options,
    model_text,
    print_warning,
    road_inputs,
    run_description,
    warn_unused_lateral,
)

#: Runs with more samples (realisations x time steps) than this show a progress line;
#: controlled runs, whose stepper costs ~100x more per sample (a 10 s run at 1 kHz: 5-9 s),
#: from CONTROLLED_PROGRESS_SAMPLES.
PROGRESS_SAMPLES = 2_000_000
CONTROLLED_PROGRESS_SAMPLES = 10_000


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "simulate",
        help="time response on a road, ride metrics and ISO 2631-1 comfort",
        description="Simulate a linear vehicle model driving at constant speed over a random "
        "ISO 8608 road (or a road file): exact discretisation with first-order hold on the "
        "road inputs, batched over realisations. Prints RMS / peak / std per channel and the "
        "seat's ISO 2631-1 Wk-weighted RMS, VDV and comfort reaction. With --controller the "
        "corners carry actuators under a control law (linear laws without limits: exact "
        "closed loop; limits, switching or semi-active dampers: RK4 stepper), and the actuator "
        "force RMS / peak [N] and energy [J] are reported too.",
    )
    add_vehicle_option(parser)
    add_model_options(parser)
    add_road_options(parser)
    parser.add_argument(
        "--controller",
        metavar="SPEC",
        default=None,
        help="control law NAME[:key=value,...], e.g. skyhook:c_sky=2500,f_max=2000; names: "
        "passive, skyhook, groundhook, hybrid, semi_skyhook, continuous_skyhook, lqr; "
        "parameters: the law's plus the actuator's f_max [N], f_min [N] (dead band: |F| below "
        "it gives no force) and time_constant [s] (default: the passive car, no actuators)",
    )
    parser.add_argument(
        "--out",
        metavar="FILE",
        default=None,
        help="write the response: .csv (time + channels, first realisation) or .nc "
        "(NetCDF, every realisation)",
    )
    parser.add_argument(
        "--states",
        action="store_true",
        help="add the displacement [m or rad] and velocity [m/s or rad/s] of every DOF as "
        "channels (<dof>, <dof>_velocity; the passive car)",
    )
    parser.add_argument(
        "--channels",
        metavar="LIST",
        default=None,
        help="comma-separated channels to keep, e.g. heave_acc,seat_acc (default all; "
        "seat_acc gives the comfort figures, <corner>_tire_force the tyre's)",
    )
    parser.add_argument("--json", action="store_true", help="print JSON on stdout")
    parser.set_defaults(func=run)


def _check(args: argparse.Namespace) -> list[str]:
    from ridecast.errors import InputError
    from ridecast.files import output_file_problems

    problems = check_road_options(args)
    if getattr(args, "controller", None) is not None:
        reasons = {
            "states": "the controlled route returns no DOF states",
            "channels": "a controlled run keeps every channel: its actuator report reads them",
        }
        for option, reason in reasons.items():
            if getattr(args, option, None) not in (None, False):
                problems.append(
                    f"--{option} applies to the passive car, not with --controller ({reason})"
                )
    if args.out is not None:  # found before the run, not after it
        problems += output_file_problems(args.out, "--out", (".csv", ".nc"))
        if args.out.lower().endswith(".nc"):
            from ridecast.simulate import require_xarray

            try:
                require_xarray()
            except InputError as error:
                problems.append(f"--out {args.out!r}: {error}")
    return problems


def selected_channels(args: argparse.Namespace, model: Any) -> list[str] | None:
    """The channels of ``--channels`` (None: all), checked against the model's (with
    ``--states`` also its DOFs and their velocities) before the run."""
    from ridecast.errors import InputError
    from ridecast.simulate import response_channels

    if getattr(args, "channels", None) is None:
        return None
    names = [name.strip() for name in args.channels.split(",")]
    if not all(names) or len(set(names)) != len(names):
        raise InputError(
            f"--channels {args.channels!r}: a comma-separated list of different channel names"
        )
    available = response_channels(model, getattr(args, "states", False))
    unknown = [name for name in names if name not in available]
    if unknown:
        hint = "" if getattr(args, "states", False) else " (DOF displacements with --states)"
        raise InputError(
            f"--channels: unknown {', '.join(map(repr, unknown))} for {model.name}; "
            f"available: {', '.join(available)}{hint}"
        )
    return names


def run_simulation(
    model: Any,
    inputs: Any,
    controller: Any = None,
    progress: Any = None,
    channels: list[str] | None = None,
    states: bool = False,
):
    """The response: the passive model, or under ``controller`` (the ``--controller`` hook;
    :func:`ridecast.simulate.simulate` routes a non-None controller to
    :func:`ridecast.control.simulate_controlled`); ``channels`` and ``states`` as
    ``simulate``'s ``channels`` and ``include_states``."""
    from ridecast.simulate import simulate

    return simulate(
        model,
        inputs,
        controller=controller,
        progress=progress,
        channels=channels,
        include_states=states,
    )


class Progress:
    """A progress indicator on stderr, ``label`` before its bar: one line redrawn in 5 %
    steps on a terminal; a line per 25 % where stderr is a file or a pipe (a log), which
    carriage returns would fill with every redrawn bar."""

    def __init__(self, label: str = "simulating") -> None:
        self.label = label
        self.shown = -1
        self.step, self.end = (5, "") if sys.stderr.isatty() else (25, "\n")

    def __call__(self, fraction: float) -> None:
        percent = int(100 * fraction)
        if percent // self.step != max(self.shown, -self.step) // self.step:
            self.shown = percent
            bar = "#" * (percent // 5)
            line = f"{self.label} [{bar:<20}] {percent:3d}%"
            start = "\r" if self.end == "" else ""
            print(start + line, end=self.end, file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.shown >= 0 and self.end == "":
            print(file=sys.stderr, flush=True)


def summary(response: Any, model: Any, args: argparse.Namespace) -> dict[str, Any]:
    """The ``--json`` document."""
    from ridecast.metrics import ride_summary

    if response.realizations == 1:
        channels = response.as_dict(0)
    else:
        channels = response.as_dict()
    document = ride_summary(
        channels, response.fs, static_tire_loads=response.attrs.get("static_tire_loads")
    )
    document["run"] = run_description(
        args, model, response.time, response.dt, response.realizations
    )
    if getattr(args, "channels", None) is not None or getattr(args, "states", False):
        document["run"]["channels"] = list(response.channels)  # the selection run
    return document


def controller_document(spec: str, controller: Any, response: Any) -> dict[str, Any]:
    """The ``--json`` entries of a controlled run: the law (its repr and in words), the route
    taken and, per actuator corner, force RMS / peak [N], mean power [W] and energies [J]
    (:func:`ridecast.control.actuator_report`)."""
    from ridecast.control import actuator_report
    from ridecast.control.simulation import controller_description

    return {
        "controller": {
            "spec": spec,
            "law": response.attrs.get("controller"),
            "description": controller_description(controller),
            "method": response.attrs.get("method"),
            "substeps": response.attrs.get("substeps"),
        },
        "actuators": actuator_report(response),
    }


def _print_actuators(document: dict[str, Any]) -> None:
    actuators = document.get("actuators")
    if not actuators:
        return

    def value(x: Any) -> float:
        return float(sum(x) / len(x)) if isinstance(x, list) else float(x)

    law = document["controller"]
    print(f"controller {law['spec']} ({law['method']} route): {law['description']}")
    # As the channel table says it: the figures of several realisations are their means.
    batched = any(isinstance(x, list) for figures in actuators.values() for x in figures.values())
    label = " (mean over realisations)" if batched else ""
    print(
        f"{'actuator':<32} {'force rms':>12} {'force peak':>12} {'supplied':>12} "
        f"{'absorbed':>12}{label}"
    )
    print(f"{'':<32} {'[N]':>12} {'[N]':>12} {'[J]':>12} {'[J]':>12}")
    for corner, figures in actuators.items():
        print(
            f"{corner:<32} {value(figures['force_rms']):12.5g} "
            f"{value(figures['force_peak']):12.5g} {value(figures['energy_supplied']):12.5g} "
            f"{value(figures['energy_absorbed']):12.5g}"
        )


def _print_table(document: dict[str, Any], response: Any) -> None:
    from ridecast.simulate import channel_unit

    run = document["run"]
    print(
        f"{run['vehicle']}: {model_text(run)} on {run['road']} at {run['speed']:g} m/s, "
        f"{run['duration']:g} s, dt {run['dt']:g} s, {run['realizations']} realisation(s)"
    )
    batched = run["realizations"] > 1
    label = " (mean over realisations)" if batched else ""
    print(f"{'channel':<32} {'unit':<8} {'rms':>12} {'peak':>12} {'std':>12}{label}")

    def value(x: Any) -> float:
        return float(sum(x) / len(x)) if isinstance(x, list) else float(x)

    for name, metrics in document["metrics"].items():
        print(
            f"{name:<32} {channel_unit(name):<8} {value(metrics['rms']):12.5g} "
            f"{value(metrics['peak']):12.5g} {value(metrics['std']):12.5g}"
        )
    comfort = document.get("comfort")
    if comfort:
        reaction = comfort["reaction"]
        if isinstance(reaction, list):
            reaction = ", ".join(sorted(set(reaction)))
        print(
            f"seat (ISO 2631-1, {comfort['weighting']}): a_w = "
            f"{value(comfort['seat_weighted_rms']):.4g} m/s^2, VDV = "
            f"{value(comfort['seat_vdv']):.4g} m/s^1.75"
            + ("" if reaction is None else f" -> {reaction}")
        )
    tire = document.get("tire") or {}
    for name, entry in tire.items():
        line = f"{name}: dynamic load coefficient {value(entry['dynamic_load_coefficient']):.4g}"
        lift_off = value(entry["lift_off_fraction"])
        if lift_off > 0.0:
            line += f", lift-off in {100.0 * lift_off:.3g} % of the samples"
        print(line + (" (means over realisations)" if batched else ""))


def run(args: argparse.Namespace, controller: Any = None) -> int:
    from ridecast.errors import InputError

    problems = _check(args)
    if problems:
        raise InputError(problems)
    spec = getattr(args, "controller", None)
    if controller is None and spec is not None:
        from ridecast.control import parse_controller

        controller = parse_controller(spec)  # before the road: bad specs fail fast
    model = build_model(args)
    channels = selected_channels(args, model)
    threshold = PROGRESS_SAMPLES if controller is None else CONTROLLED_PROGRESS_SAMPLES
    samples = args.realizations * (args.duration / args.dt + 1)  # the road's, as the run's
    progress = None
    try:  # out of memory: the command line's own message (ridecast.cli.main)
        if not args.json and args.road_file is None and samples > PROGRESS_SAMPLES:
            progress = Progress("road")
        inputs = road_inputs(args, model.vehicle, progress)
        if progress is not None:
            progress.close()
            progress = None
        warn_unused_lateral(inputs, model, "simulate")
        if not args.json and inputs.vertical.size // 4 > threshold:
            progress = Progress()
        response = run_simulation(
            model,
            inputs,
            controller=controller,
            progress=progress,
            channels=channels,
            states=getattr(args, "states", False),
        )
    finally:
        if progress is not None:
            progress.close()
    if args.out is not None:
        # The file says how to run it again: road, seed, duration, dt (it had said only the
        # vehicle, model and speed).
        response.attrs.update(
            run_description(args, model, response.time, response.dt, response.realizations)
        )
        if args.out.lower().endswith(".nc"):
            response.to_netcdf(args.out)
        else:
            response.to_csv(args.out)
            if response.realizations > 1:
                print_warning(
                    "simulate",
                    f"--out {args.out}: a CSV file holds one realisation, the first of "
                    f"{response.realizations}; use a .nc file for all of them",
                )
    document = summary(response, model, args)
    if args.out is not None:
        document["run"]["out"] = args.out
    if controller is not None:
        document.update(controller_document(spec or repr(controller), controller, response))
    if args.json:
        print(json.dumps(document, indent=2))
    else:
        _print_table(document, response)
        _print_actuators(document)
        if args.out is not None:
            print(f"wrote {args.out}")
    return 0
