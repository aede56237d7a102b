"""``ridecast modes``: natural frequencies, damping ratios and mode shapes of a model."""

from __future__ import annotations

import argparse
import json

from ridecast.cli.options import add_model_options, add_vehicle_option, build_model


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "modes",
        help="modal analysis of a vehicle model",
        description="Damped modes of a linear vehicle model, sorted by natural frequency: "
        "f_n = |lambda| / 2 pi, f_d = |Im lambda| / 2 pi, zeta = -Re lambda / |lambda| from "
        "the state matrix; f_0: the undamped normal mode (K phi = w^2 M phi) each pairs with "
        "(largest modal assurance criterion). A free (rigid-body) mode, lambda = 0, shows zeta "
        "'free' (null in --json). motion: the DOF with the largest share of the mode's "
        "kinetic energy, or for the wheel hop of one axle front_wheels_in_phase (axle hop) "
        "or front_wheels_anti_phase (tramp), and the like for rear and lateral.",
    )
    add_vehicle_option(parser)
    add_model_options(parser)
    parser.add_argument("--json", action="store_true", help="print JSON on stdout")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ridecast.modal import modes

    model = build_model(args)
    found = modes(model)
    if args.json:
        from ridecast.simulate import quarter_attributes

        document = {
            "model": model.name,
            "dofs": model.dofs,
            **quarter_attributes(model),
            "modes": [mode.to_dict() for mode in found],
        }
        print(json.dumps(document, indent=2, allow_nan=False))
        return 0
    title = f"{model.vehicle.name}: {model.name}, {model.n_dofs} DOF"
    if model.name == "quarter":
        title += f" ({model.corners[0]}, sprung mass {model.sprung_mass:.4g} kg)"
    print(title)
    width = max(len("motion"), *(len(mode.label) for mode in found))
    print(
        f"{'mode':>4}  {'f_n [Hz]':>9}  {'f_d [Hz]':>9}  {'zeta':>6}  {'f_0 [Hz]':>9}"
        f"  {'motion':<{width}}  energy share"
    )
    for number, mode in enumerate(found, start=1):
        shares = sorted(mode.energy_share.items(), key=lambda item: -item[1])
        text = ", ".join(f"{dof} {share:.0%}" for dof, share in shares[:3] if share >= 0.05)
        undamped = (
            "-" if mode.undamped_frequency_hz is None else f"{mode.undamped_frequency_hz:.3f}"
        )
        zeta = "free" if mode.damping_ratio is None else f"{mode.damping_ratio:.3f}"
        print(
            f"{number:>4}  {mode.natural_frequency_hz:9.3f}  {mode.damped_frequency_hz:9.3f}"
            f"  {zeta:>6}  {undamped:>9}  {mode.label:<{width}}  {text}"
        )
    return 0
