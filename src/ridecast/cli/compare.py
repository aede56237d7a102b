"""``ridecast compare``: several control laws on the same road, one table side by side."""

from __future__ import annotations

import argparse
import json
import math

from ridecast.cli.options import (
    add_model_options,
    add_road_options,
    add_vehicle_option,
    check_road_options,
    print_warning,
)

#: Controllers compared when none are given.
DEFAULT_CONTROLLERS = "passive,skyhook,groundhook,hybrid,lqr"


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "compare",
        help="compare suspension control laws on the same road",
        description="Run several controllers (passive, skyhook, groundhook, hybrid, "
        "semi_skyhook, continuous_skyhook, lqr) on the same road and print seat a_w "
        "(ISO 2631-1 Wk), body accelerations, suspension travel, dynamic tyre load and "
        "actuator force and energy side by side. A controller is NAME[:key=value,...], e.g. "
        "skyhook:c_sky=2500,f_max=2000; parameters are the law's (see the ridecast.control "
        "docs) plus the actuator's f_max [N], f_min [N] (dead band) and time_constant [s]. "
        "On --model half a corner is an axle of two wheels: coefficients, limits and the "
        "(max corner) figures are per axle. The actuator rows differ by kind of law: for a "
        "semi-active law (semi_skyhook, continuous_skyhook) the actuator is the whole "
        "controllable damper, which replaces the passive damper; for an active law it is the "
        "force added to the passive damper, which stays (the table says which column is which; "
        "--json gives each controller's kind).",
    )
    add_vehicle_option(parser)
    add_model_options(parser)
    add_road_options(parser)
    parser.add_argument(
        "--controllers",
        metavar="LIST",
        default=None,
        help="comma-separated controller specs; a new controller starts at each NAME or "
        f"NAME:... item, key=value items belong to the one before (default {DEFAULT_CONTROLLERS})",
    )
    parser.add_argument(
        "--controller",
        metavar="SPEC",
        action="append",
        default=None,
        help="one controller spec (repeatable; after those of --controllers)",
    )
    parser.add_argument(
        "--f-max",
        type=float,
        default=None,
        metavar="N",
        help="actuator force limit [N] for every controller that does not set its own; on a "
        "semi-active damper a blow-off cap (its force keeps its dissipative sign, its magnitude "
        "is capped)",
    )
    parser.add_argument(
        "--f-min",
        type=float,
        default=None,
        metavar="N",
        help="actuator dead band [N] (|F| below it -> 0) for every active controller without "
        "its own (semi-active dampers have none)",
    )
    parser.add_argument("--json", action="store_true", help="print JSON on stdout")
    parser.set_defaults(func=run)


def split_controllers(text: str) -> list[str]:
    """Split ``passive,skyhook:c_sky=2500,f_max=2000,lqr`` into controller specs: an item
    with ``=`` but no ``:`` continues the previous spec."""
    from ridecast.errors import InputError

    specs: list[str] = []
    for item in (part.strip() for part in text.split(",")):
        if not item:
            continue
        if "=" in item and ":" not in item:
            if not specs:
                raise InputError(f"--controllers {text!r}: {item!r} comes before any name")
            separator = "," if ":" in specs[-1] else ":"
            specs[-1] += separator + item
        else:
            specs.append(item)
    return specs


#: Arrays of n_time doubles per realisation at the peak of a comparison (the default five
#: laws measured 92): for the memory check.
COMPARE_ARRAYS_PER_REALIZATION = 100


def _check(args: argparse.Namespace) -> list[str]:
    problems = check_road_options(args, COMPARE_ARRAYS_PER_REALIZATION)
    if args.f_max is not None and not (math.isfinite(args.f_max) and args.f_max > 0):
        problems.append(f"--f-max {args.f_max!r}: must be a finite number > 0 [N]")
    if args.f_min is not None and not (math.isfinite(args.f_min) and args.f_min >= 0):
        problems.append(f"--f-min {args.f_min!r}: must be a finite number >= 0 [N]")
    elif args.f_min is not None and args.f_max is not None and args.f_min >= args.f_max > 0:
        # Said once here; each active law had repeated the actuator's error.
        problems.append(
            f"--f-min {args.f_min!r} N (dead band) must be below --f-max {args.f_max!r} N"
        )
    return problems


def controllers_from_args(args: argparse.Namespace) -> dict:
    """{spec: law} from ``--controllers`` / ``--controller`` with ``--f-max`` / ``--f-min``
    applied where the spec leaves them unset (not to ``passive``, which has no force, and
    ``--f-min``, a force actuator's dead band, not to semi-active dampers)."""
    from ridecast.control import Passive, parse_controller
    from ridecast.control.laws import SemiActiveLaw
    from ridecast.errors import InputError

    specs = []
    if args.controllers is not None:
        specs += split_controllers(args.controllers)
        if not specs:
            raise InputError(f"--controllers {args.controllers!r}: names no controller")
    specs += list(args.controller or [])
    if not specs:
        specs = split_controllers(DEFAULT_CONTROLLERS)
    out, problems = {}, []
    for spec in specs:
        try:
            law = parse_controller(spec)
        except InputError as error:
            problems += error.problems
            continue
        if not isinstance(law, Passive):
            limits = {}
            if args.f_max is not None and law.actuator.f_max is None:
                limits["f_max"] = args.f_max
            if args.f_min is not None and law.actuator.f_min is None:
                if not isinstance(law, SemiActiveLaw):
                    limits["f_min"] = args.f_min
            if limits:
                try:
                    law = law.with_actuator(**limits)
                except InputError as error:
                    given = ", ".join(f"--{k.replace('_', '-')} {v:g}" for k, v in limits.items())
                    problems += [f"controller {spec!r} with {given}:", *error.problems]
                    continue
        if spec in out:
            problems.append(f"controller {spec!r} given twice")
        else:
            # Specs spelt differently can give one law ("skyhook", "Skyhook",
            # "skyhook:c_sky=2500"): two identical columns under different names.
            same = next((s for s, other in out.items() if other == law), None)
            if same is not None:
                problems.append(f"controller {spec!r} is the same law as {same!r}")
        out[spec] = law
    if problems:
        raise InputError(problems)
    return out


def _format(value) -> str:
    return "-" if value is None else f"{value:.4g}"


#: What the actuator rows measure, by kind of law (:func:`law_kind`).
ACTUATOR_MEANING = {
    "passive": "no actuator (0); the passive damper's force is not counted",
    "active": "the force added to the passive damper, which stays",
    "semi_active": "the whole controllable damper, which replaces the passive damper",
}
#: The rows that ACTUATOR_MEANING applies to.
ACTUATOR_ROWS = ("force_rms", "force_peak", "energy_supplied", "energy_absorbed")


def law_kind(law) -> str:
    """What the actuator rows of ``law`` measure: "passive", "active" or "semi_active"."""
    from ridecast.control import Passive

    return "passive" if isinstance(law, Passive) else law.kind


def actuator_note(names: list[str], kinds: list[str]) -> list[str]:
    """The table's footnote on the actuator rows: which columns (``names``) are dampers,
    which added forces; no lines when no column has an actuator."""
    if all(kind == "passive" for kind in kinds):
        return []
    lines = []
    for kind in dict.fromkeys(kinds):  # in column order
        columns = [n for n, k in zip(names, kinds, strict=True) if k == kind]
        label = kind.replace("_", "-")
        lines.append(f"  {', '.join(columns)} ({label}): {ACTUATOR_MEANING[kind]}")
    return ["actuator rows:", *lines]


def run(args: argparse.Namespace) -> int:
    from ridecast.cli.options import (
        build_model,
        model_text,
        road_inputs,
        run_description,
        warn_unused_lateral,
    )
    from ridecast.cli.simulate import CONTROLLED_PROGRESS_SAMPLES, Progress
    from ridecast.control import COMPARISON_ROWS, compare_controllers
    from ridecast.control.simulation import check_controller
    from ridecast.errors import InputError
    from ridecast.metrics import LIFT_OFF_WARNING, lift_off_warning, short_record_warning

    problems = _check(args)
    if problems:
        raise InputError(problems)
    controllers = controllers_from_args(args)
    model = build_model(args)
    inputs = road_inputs(args, model.vehicle)
    warn_unused_lateral(inputs, model, "compare")
    for spec, law in controllers.items():
        # Before any run, naming the law: an unstable or unsolvable law had been found only
        # after the laws before it had run, and the step-size error had not said whose it was.
        try:
            check_controller(model, law, inputs.dt)
        except InputError as error:
            problems += [f"controller {spec!r}:", *error.problems]
    if problems:
        raise InputError(problems)
    results = {}
    # Progress as simulate shows it for a controlled run.
    show = not args.json and inputs.vertical.size // 4 > CONTROLLED_PROGRESS_SAMPLES
    for number, (spec, law) in enumerate(controllers.items(), start=1):
        progress = Progress(f"{spec} ({number}/{len(controllers)})") if show else None
        try:
            results.update(compare_controllers(model, None, inputs, {spec: law}, progress=progress))
        finally:
            if progress is not None:
                progress.close()
    if any(figures["seat_weighted_rms"] is not None for figures in results.values()):
        # The seat a_w row, as simulate warns of it (a 1 s run had compared them silently).
        short = short_record_warning("seat_acc", inputs.time.size * inputs.dt, "Wk")
        if short is not None:
            print_warning("compare", short)
    lifting = {spec: figures["lift_off_fraction"] for spec, figures in results.items()}
    lifting = {spec: share for spec, share in lifting.items() if share and share > LIFT_OFF_WARNING}
    if lifting:
        note = "means over realisations" if (inputs.n_realizations or 1) > 1 else ""
        text = lift_off_warning(lifting, "under ", note)
        print_warning("compare", text)
    run_info = run_description(args, model, inputs.time, inputs.dt, inputs.n_realizations or 1)
    if args.json:
        rows = {}
        for key, (label, unit) in COMPARISON_ROWS.items():
            rows[key] = {"label": label, "unit": unit}
            if key in ACTUATOR_ROWS:
                rows[key]["actuator"] = dict(ACTUATOR_MEANING)
        document = {
            "run": run_info,
            "rows": rows,
            "controllers": [
                {
                    "spec": spec,
                    "controller": repr(controllers[spec]),
                    "description": controllers[spec].describe(),
                    "kind": law_kind(controllers[spec]),
                    "metrics": metrics,
                }
                for spec, metrics in results.items()
            ],
        }
        print(json.dumps(document, indent=2))
        return 0
    print(
        f"{run_info['vehicle']}: {model_text(run_info)} on {run_info['road']} at "
        f"{run_info['speed']:g} m/s, {run_info['duration']:g} s, dt {run_info['dt']:g} s, "
        f"{run_info['realizations']} realisation(s)"
        + (" (means)" if run_info["realizations"] > 1 else "")
    )
    specs = list(results)
    names = [s.split(":")[0].strip() for s in specs]
    names = [f"{n}#{i}" if names.count(n) > 1 else n for i, n in enumerate(names, 1)]
    width = max(12, *(len(n) + 2 for n in names))
    header = f"{'':<38} {'unit':<8}" + "".join(f"{n:>{width}}" for n in names)
    print(header)
    for key, (label, unit) in COMPARISON_ROWS.items():
        values = [results[s][key] for s in specs]
        if all(v is None for v in values):
            continue
        print(f"{label:<38} {unit:<8}" + "".join(f"{_format(v):>{width}}" for v in values))
    for line in actuator_note(names, [law_kind(controllers[s]) for s in specs]):
        print(line)
    print("controllers:")
    for i, spec in enumerate(specs, 1):
        print(f"  {i}. {spec}: {controllers[spec].describe()}")
    return 0
