"""``ridecast case-study``: the paper's case study end to end, with figures and a report."""

from __future__ import annotations

import argparse

DESCRIPTION = """\
Wu, Zuo & Wang (2020), Section 3, reproduced in kind: the paper's car (preset wu2020) on a
seeded ISO 8608 class C road with class A lateral roughness, passive and active (skyhook,
force-limited to 200-2000 N) corners. Prints the paper's Tables 1-4 beside its own values,
the errata found and the forecast errors of every method; writes the figures, the virtual rig
records, case_study.json and a self-contained report.html to --out. Reproducible (fixed
seeds); progress goes to stderr."""


DEFAULT_OUT = "ridecast-case-study"


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "case-study",
        help="the paper's case study: Tables 1-4, errata, forecast errors, HTML report",
        description=DESCRIPTION,
    )
    p.add_argument(
        "--out",
        default=None,
        metavar="DIR",
        help=f"output directory (default {DEFAULT_OUT}/)",
    )
    p.add_argument("--json", action="store_true", help="print the results as JSON (no progress)")
    p.add_argument("--duration", type=float, default=10.0, help="record length [s] (default 10)")
    p.add_argument("--speed", type=float, default=20.0, help="speed [m/s] (default 20)")
    p.add_argument(
        "--dt",
        type=float,
        default=0.005,
        help="sample interval of the rig and the full car [s] (default 0.005; at most "
        "0.177 m of road per step, 0.00883 s at 20 m/s)",
    )
    p.add_argument("--seed", type=int, default=2020, help="road seed (default 2020)")
    p.add_argument("--vehicle", default="wu2020", help="preset or TOML file (default wu2020)")
    p.add_argument(
        "--controller",
        default="skyhook:c_sky=3000,f_max=2000,f_min=200",
        metavar="SPEC",
        help="law of the active corners (default skyhook:c_sky=3000,f_max=2000,f_min=200)",
    )
    p.add_argument(
        "--noise",
        type=float,
        default=0.0,
        help="rig measurement noise: Gaussian, standard deviation NOISE x each rig channel's "
        "RMS, noise seed 0; the forecasts read the noisy records, Tables 1, 2 and 4 the "
        "noise-free response (default 0, at most 1)",
    )
    p.add_argument("--no-files", action="store_true", help="print only; write nothing")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import json
    import sys

    from ridecast import case_study as cs
    from ridecast.cli.options import load_vehicle, print_warning
    from ridecast.errors import InputError
    from ridecast.files import directory_for_run

    load_vehicle(args.vehicle, "case-study")  # an early error or warning for a bad file
    config = cs.CaseStudyConfig(
        vehicle=args.vehicle,
        speed=args.speed,
        duration=args.duration,
        dt=args.dt,
        seed=args.seed,
        controller=args.controller,
        noise=args.noise,
    )
    progress = None if args.json else cs.stderr_progress
    problems = cs.check_config(config)
    if args.no_files and args.out is not None:
        problems.append("--out: --no-files writes nothing; give one or the other")
    if args.out is None:
        args.out = DEFAULT_OUT
    if not args.no_files:
        problems += cs.output_problems(args.out)
    if problems:
        raise InputError(problems)
    if args.no_files:
        study = cs.run_case_study(config, progress=progress)
    else:
        with directory_for_run(args.out):  # a bad --out fails now, not after the run
            study = cs.run_case_study(config, progress=progress)
    for warning in cs.forecast_warnings(study):
        print_warning("case-study", warning)
    if not args.json:
        print(cs.format_tables(study))  # before the files: a failing write keeps the tables
        sys.stdout.flush()
    written = {}
    if not args.no_files:
        if progress:
            progress(f"writing figures and report to {args.out}/")
        written = cs.write_outputs(study, args.out)
    if args.json:
        print(json.dumps({**study.to_dict(), "written": written}, indent=2))
        return 0
    if written:
        print()
        print(
            f"wrote {written['report']} (open it in a browser), figures, rig records and "
            f"{written['json']}"
        )
    sys.stdout.flush()
    return 0
