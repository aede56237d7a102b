"""``ridecast decouple``: the paper's decoupling analysis of one vehicle (Wu 2020, Section 2)."""

from __future__ import annotations

import argparse

DESCRIPTION = """\
Equivalent corner masses (Wu 2020, Eqs. 25-28), decoupled pitch/roll/yaw inertias (Eqs. 21-24,
the paper's and the textbook's roll convention), dynamic indices I/(m a b), coupling measures and
a verdict on how well the body splits into four quarter cars, with warnings (negative decoupled
inertias, physically impossible inertias, the paper's text vs its equations)."""


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "decouple",
        help="how well a vehicle decouples into four quarter cars (Wu 2020, Section 2)",
        description=DESCRIPTION,
    )
    p.add_argument("--vehicle", required=True, help="preset name (e.g. wu2020) or TOML file")
    p.add_argument("--json", action="store_true", help="print the analysis as JSON")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import json

    from ridecast.cli.options import load_vehicle
    from ridecast.decouple import decoupling_report
    from ridecast.vehicle import CORNERS

    report = decoupling_report(load_vehicle(args.vehicle, "decouple"))
    if args.json:
        print(json.dumps(report.to_dict(), indent=2))
        return 0
    print(f"Decoupling analysis of {report.vehicle!r} (Wu 2020, Section 2)")
    print()
    text_masses = report.paper_text_corner_masses
    header = f"  {'corner':<12} {'mass [kg]':>10}"
    if text_masses:
        header += f" {'paper text':>11}"
    header += f" {'m G_ii':>7} {'own share':>10}"
    print("Equivalent corner masses (Eqs. 25-28) and coupling")
    print(header)
    for corner in CORNERS:
        line = f"  {corner:<12} {report.corner_masses[corner]:>10.1f}"
        if text_masses:
            line += f" {text_masses[corner]:>11.1f}"
        line += f" {report.coupling['direct_ratio'][corner]:>7.3f}"
        line += f" {100 * report.coupling['own_force_fraction'][corner]:>9.1f}%"
        print(line)
    print()
    print("Inertias [kg m^2] and dynamic indices")
    print(f"  {'axis':<6} {'decoupled (paper)':>18} {'decoupled (textbook)':>21} {'index':>7}")
    for axis in ("pitch", "roll", "yaw"):
        print(
            f"  {axis:<6} {report.decoupled_inertia[axis]:>18.1f} "
            f"{report.decoupled_inertia_textbook[axis]:>21.1f} "
            f"{report.dynamic_index[axis]:>7.3f}"
        )
    print("  (paper: I_x^h = I_x - m l_1 l_2 / 2; textbook: I_x - m l_1 l_2; index 1 = decoupled)")
    print()
    print("Verdict")
    for line in report.verdict:
        print(f"  - {line}")
    if report.warnings:
        print()
        print("Warnings")
        for line in report.warnings:
            print(f"  - {line}")
    return 0
