"""``ridecast rig``: a virtual quarter-car rig -- the four corners tested alone, as files."""

from __future__ import annotations

import argparse

from ridecast.cli.options import (
    add_road_options,
    add_vehicle_option,
    check_road_options,
    road_inputs,
    used_seed,
)
from ridecast.names import RIG_SAMPLE_INTERVAL

DESCRIPTION = """\
Simulate the four corners of a vehicle as independent quarter cars (sprung mass = the
equivalent corner mass, Wu 2020 Eqs. 25-28) on the wheel inputs the full vehicle would see at
the given speed (rear wheels delayed by wheelbase / speed, left and right tracks), optionally
under a control law and with seeded measurement noise, and write a rig directory: rig.toml and
front_left.csv ... rear_right.csv (time, road, sprung_acc, unsprung_acc, travel,
suspension_force; SI units). 'ridecast forecast DIR' reads it back."""


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "rig",
        help="virtual quarter-car rig: write the four corners' test records",
        description=DESCRIPTION,
    )
    add_vehicle_option(p)
    add_road_options(p, dt=RIG_SAMPLE_INTERVAL, batch=False)
    p.add_argument(
        "--controller",
        metavar="SPEC",
        help="control law at every corner, e.g. skyhook:c_sky=3000,f_max=2000,f_min=200 "
        "(see ridecast.control.parse_controller); default passive",
    )
    p.add_argument(
        "--noise",
        type=float,
        default=0.0,
        help="measurement noise, relative RMS per channel (e.g. 0.02 for 2 %%); default 0, "
        "at most 1",
    )
    p.add_argument("--noise-seed", type=int, default=0, help="seed of the noise (default 0)")
    p.add_argument("--out", required=True, metavar="DIR", help="rig directory to write")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import json

    from ridecast import rig
    from ridecast.cli.options import load_vehicle
    from ridecast.errors import InputError
    from ridecast.vehicle import CORNERS

    problems = check_road_options(args)
    if problems:
        raise InputError("\n  ".join(problems))
    rig.check_overwritable(args.out)
    vehicle = load_vehicle(args.vehicle, "rig")
    controller = None
    if args.controller:
        from ridecast.control import parse_controller

        controller = parse_controller(args.controller)
    from ridecast.files import directory_for_run

    source = args.road_file or f"{args.road} seed {used_seed(args)}"
    description = (
        f"virtual rig: {vehicle.name}, road {source}, {args.speed:g} m/s, "
        f"controller {args.controller or 'passive'}, noise {args.noise:g}"
    )
    # A bad --out fails now, not after the run; a failed run (an unstable law, a bad road
    # file) leaves no empty folders.
    with directory_for_run(args.out):
        inputs = road_inputs(args, vehicle)
        records = rig.virtual_rig_from_inputs(
            vehicle,
            inputs,
            controller=controller,
            noise=args.noise,
            seed=args.noise_seed,
            description=description,
        )
    directory = rig.write_rig(records, args.out)
    summary = {"out": str(directory), "description": description, **rig.records_summary(records)}
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(description)
    print(f"{summary['duration']:g} s at {summary['sample_rate']:g} Hz")
    print(f"  {'corner':<12} {'mass [kg]':>10} {'max |a| [m/s^2]':>16} {'std a [m/s^2]':>14}")
    for corner in CORNERS:
        c = summary["corners"][corner]
        print(
            f"  {corner:<12} {c['sprung_mass']:>10.1f} {c['sprung_acc_max']:>16.3f} "
            f"{c['sprung_acc_std']:>14.3f}"
        )
    print(f"wrote {directory}/rig.toml and the four corner files")
    return 0
