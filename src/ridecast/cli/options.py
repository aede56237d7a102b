"""Options shared by several sub-commands (parsing only; no physics)."""

from __future__ import annotations

import argparse
import math
from typing import Any

from ridecast.names import DEFAULT_SEED


def print_warning(command: str | None, text: str) -> None:
    """Say ``text`` on stderr as every command says its warnings: ``ridecast COMMAND:
    warning: TEXT`` (``ridecast: warning: TEXT`` without a command)."""
    import sys

    prefix = f"ridecast {command}" if command else "ridecast"
    print(f"{prefix}: warning: {text}", file=sys.stderr)


def add_vehicle_option(parser: argparse.ArgumentParser, default: str = "wu2020") -> None:
    """``--vehicle NAME_OR_PATH``: a preset name (``ridecast vehicles``) or a TOML file."""
    parser.add_argument(
        "--vehicle",
        default=default,
        metavar="NAME|PATH",
        help=f"preset name (see 'ridecast vehicles') or vehicle TOML file (default {default})",
    )


def default_model(vehicle: Any) -> str:
    """The model ``--model`` defaults to: the seated full car ``full8`` if ``vehicle`` has a
    seat, else ``full7`` (full8 needs a [seat]; the preset mpe2023 has none)."""
    return "full8" if vehicle.seat is not None else "full7"


def add_model_options(parser: argparse.ArgumentParser, default: str | None = None) -> None:
    """``--model``, ``--corner`` and ``--sprung-mass`` (the latter two for the quarter car);
    ``--model``'s default None is chosen by :func:`build_model` (:func:`default_model`)."""
    from ridecast.names import MODEL_NAMES

    if default is None:
        text = "default full8 if the vehicle has a [seat], else full7"
    else:
        text = f"default {default}"
    parser.add_argument(
        "--model", default=default, choices=MODEL_NAMES, help=f"vehicle model ({text})"
    )
    parser.add_argument(
        "--corner",
        default=None,
        help="corner of the quarter car: front_left, front_right, rear_left, rear_right "
        "(default front_left)",
    )
    parser.add_argument(
        "--sprung-mass",
        type=float,
        default=None,
        metavar="KG",
        help="quarter car sprung mass [kg], 0.001 to 1e6 as in vehicle files (default: the "
        "equivalent corner mass, Wu 2020 Eqs. 25-28)",
    )


def load_vehicle(name: str, command: str | None) -> Any:
    """The vehicle ``name`` (preset or TOML file); unusual corner, body or seat frequencies, a
    sign of a unit slip (:func:`ridecast.models.frequency_warnings`), are said on stderr."""
    from ridecast.models import frequency_warnings
    from ridecast.vehicle import load_vehicle as load

    vehicle = load(name)
    for warning in frequency_warnings(vehicle):
        print_warning(command, warning)
    return vehicle


def build_model(args: argparse.Namespace):
    """The model selected by :func:`add_vehicle_option` and :func:`add_model_options` (no
    ``--model``: :func:`default_model`, set in ``args.model``); a statically unstable one
    (:func:`ridecast.modal.static_instability`) is said on stderr."""
    from ridecast.errors import InputError
    from ridecast.modal import static_instability
    from ridecast.models import build
    from ridecast.vehicle import check_mass

    vehicle = load_vehicle(args.vehicle, getattr(args, "command", None))
    if args.model is None:
        args.model = default_model(vehicle)
    options = {}
    if args.model == "quarter":
        options["corner"] = args.corner or "front_left"
        if args.sprung_mass is not None:
            # The rule of a vehicle file's masses, in the option's name.
            options["sprung_mass"] = check_mass("--sprung-mass", args.sprung_mass)
    elif args.corner is not None or args.sprung_mass is not None:
        raise InputError(f"--corner and --sprung-mass apply to --model quarter, not {args.model}")
    model = build(vehicle, args.model, **options)
    instability = static_instability(model)
    if instability is not None:
        print_warning(getattr(args, "command", None), f"{args.model}: {instability}")
    lateral = any(name.endswith("_lateral") for name in model.road_inputs)
    if getattr(args, "lateral_road", None) is not None and not lateral:
        raise InputError(
            f"--lateral-road: --model {args.model} has no lateral road inputs (full14 has)"
        )
    return model


def add_road_options(
    parser: argparse.ArgumentParser, *, dt: float = 0.001, batch: bool = True
) -> None:
    """The road and run options of ``simulate``, ``compare`` and ``rig``: ``--road`` or
    ``--road-file``, ``--seed``, ``--speed``, ``--duration``, ``--dt`` (default ``dt`` [s])
    and, with ``batch``, ``--lateral-road`` and ``--realizations``."""
    road = parser.add_mutually_exclusive_group(required=True)
    road.add_argument(
        "--road", metavar="iso8608:CLASS", help="random ISO 8608 road, e.g. iso8608:C"
    )
    road.add_argument("--road-file", metavar="CSV", help="road profile file (distance,left,right)")
    parser.add_argument(
        "--seed", type=int, default=None, help=f"seed of the random road ({DEFAULT_SEED})"
    )
    if batch:
        parser.add_argument(
            "--lateral-road",
            metavar="CLASS",
            default=None,
            help="ISO 8608 class of the lateral roughness of a random road (full14), e.g. A",
        )
    parser.add_argument("--speed", type=float, default=20.0, help="forward speed [m/s] (20)")
    parser.add_argument("--duration", type=float, default=10.0, help="record length [s] (10)")
    parser.add_argument("--dt", type=float, default=dt, help=f"time step [s] ({dt:g})")
    if batch:
        parser.add_argument(
            "--realizations", type=int, default=1, help="random road realisations (1)"
        )


def check_road_options(
    args: argparse.Namespace, arrays_per_realization: int | None = None
) -> list[str]:
    """Every problem with the options of :func:`add_road_options` (empty: all good), and a
    run too large for the memory available (``arrays_per_realization`` arrays of n_time
    doubles per realisation at the run's peak; default :data:`ARRAYS_PER_REALIZATION`)."""
    problems = []
    for name, unit in (("speed", "m/s"), ("duration", "s"), ("dt", "s")):
        value = getattr(args, name)
        if not (math.isfinite(value) and value > 0):
            problems.append(f"--{name} {value!r}: must be a finite number > 0 [{unit}]")
    if not problems and args.dt >= args.duration:
        problems.append(f"--dt {args.dt!r}: must be smaller than --duration {args.duration!r}")
    if not problems:
        from ridecast.road.wheels import coarse_time_step, largest_time_step

        problem = coarse_time_step(args.dt, args.speed)
        if problem is not None:
            problems.append(
                f"--dt {args.dt!r}: {problem}; use --dt <= {largest_time_step(args.speed):.3g} s"
            )
    realizations = getattr(args, "realizations", 1)
    if realizations < 1:
        problems.append(f"--realizations {realizations!r}: must be >= 1")
    if not problems:
        arrays = (
            ARRAYS_PER_REALIZATION if arrays_per_realization is None else arrays_per_realization
        )
        problems += _memory_problems(realizations, args.duration / args.dt + 1, arrays)
    if args.road_file is not None and realizations != 1:
        problems.append("--realizations: a road file is one road; use 1")
    if args.road_file is not None and args.seed is not None:
        problems.append("--seed applies to a random road (--road), not --road-file")
    if args.road_file is not None and getattr(args, "lateral_road", None) is not None:
        problems.append("--lateral-road applies to a random road (--road), not --road-file")
    return problems


#: Arrays of n_time doubles per realisation a run holds at its peak, for the memory check:
#: 16 wheel inputs, the road's 4 tracks, up to 30 output channels and the metrics' work
#: arrays (``ridecast simulate --model full14 --lateral-road A``, 10 s at 1 kHz: peak RSS
#: 515 MB for 100 realisations, 1337 MB for 300, so 52.6 arrays each), with 10 % margin.
ARRAYS_PER_REALIZATION = 58

#: Memory a run holds whatever its size [bytes]: 94 MB in the same measurement; 190 MB for
#: short records at 200 Hz, whose comfort metrics take the padded FFT route a chunk of rows
#: at a time (full8, 4000 realisations x 1 s: peak 563 MB against 373 MB of arrays).
BASE_MEMORY = 250e6


def _available_memory() -> float | None:
    """Memory available to a new process [bytes] (Linux: MemAvailable), or None."""
    try:
        with open("/proc/meminfo", encoding="ascii") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    return None


def _memory_problems(realizations: int, n_time: float, arrays: int) -> list[str]:
    """A run that cannot fit in memory, said before it starts (not after minutes of work)."""
    available = _available_memory()
    needed = BASE_MEMORY + 8.0 * arrays * realizations * n_time
    if available is None or needed <= available:
        return []
    return [
        f"{realizations} realisation(s) of {n_time:.4g} samples need about {needed / 1e9:.3g} GB, "
        f"more than the {available / 1e9:.3g} GB available: use fewer --realizations, a "
        "shorter --duration or a larger --dt"
    ]


def used_seed(args: argparse.Namespace) -> int | None:
    """The seed of the generated road (``--seed``, else the default); None for a road file."""
    if args.road_file is not None:
        return None
    return DEFAULT_SEED if args.seed is None else args.seed


def road_inputs(args: argparse.Namespace, vehicle: Any, progress: Any = None):
    """Wheel inputs for the options of :func:`add_road_options` (a batch for several
    realisations; :func:`ridecast.road.road_wheel_inputs`, ``progress`` passed on)."""
    from ridecast.road import road_wheel_inputs

    return road_wheel_inputs(
        vehicle,
        args.speed,
        args.duration,
        dt=args.dt,
        road=args.road,
        road_file=args.road_file,
        seed=args.seed,
        realizations=getattr(args, "realizations", 1),
        lateral_class=getattr(args, "lateral_road", None),
        progress=progress,
    )


def warn_unused_lateral(inputs: Any, model: Any, command: str) -> None:
    """Say on stderr when the road's lateral tracks go unused (a model without lateral DOFs)."""
    if getattr(inputs, "lateral", None) is not None and not any(
        name.endswith("_lateral") for name in model.road_inputs
    ):
        print_warning(
            command,
            f"the road's lateral tracks are not used by {model.name} (only full14 has "
            "lateral DOFs)",
        )


def run_description(
    args: argparse.Namespace, model: Any, time: Any, dt: float, realizations: int
) -> dict[str, Any]:
    """The ``run`` block of a command's JSON: :func:`ridecast.simulate.run_attributes`
    (version, vehicle, model, speed, a quarter car's corner and sprung mass) and the road,
    seed, duration [s], dt [s], realisations (and the lateral road, when given)."""
    from ridecast.simulate import run_attributes

    run = {
        **run_attributes(model, args.speed),
        "road": args.road if args.road is not None else args.road_file,
        "seed": used_seed(args),
        "duration": float(time[-1]),
        "dt": dt,
        "realizations": realizations,
    }
    if getattr(args, "lateral_road", None) is not None:
        run["lateral_road"] = args.lateral_road
    return run


def model_text(run: dict[str, Any]) -> str:
    """The model as a command's text header names it: ``full8``, or for a quarter car
    ``quarter (rear_left, sprung mass 300 kg)`` (from a :func:`run_description` block)."""
    if "sprung_mass" not in run:
        return run["model"]
    return f"{run['model']} ({run['corner']}, sprung mass {run['sprung_mass']:.4g} kg)"
