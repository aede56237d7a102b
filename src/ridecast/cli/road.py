"""``ridecast road``: generate an ISO 8608 road on two tracks (or read one), summarise, plot."""

from __future__ import annotations

import argparse

from ridecast.cli.options import print_warning
from ridecast.names import DEFAULT_SEED


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "road",
        help="generate an ISO 8608 road profile, or summarise / plot a road file",
        description="Generate a random ISO 8608:2016 road on two wheel tracks (isotropic "
        "coherence by default) and write it as CSV (distance,left,right[,left_lateral,"
        "right_lateral], metres); or read a road file with --input. Prints a summary: the "
        "G_d(n0) used, G_d(n0) and waviness w fitted to the profile's Welch PSD over 0.05-2 "
        "cycles/m (within --band), RMS about the grade and left/right coherence. --plot "
        "draws the PSD over the class bands.",
    )
    source = parser.add_argument_group("road")
    source.add_argument(
        "--class", dest="road_class", metavar="A-H", help="ISO 8608 class (geometric-mean G_d(n0))"
    )
    source.add_argument(
        "--gd0",
        type=float,
        metavar="M3",
        help="degree of roughness G_d(n0) [m^3], overrides the class mean",
    )
    source.add_argument("--waviness", type=float, default=None, metavar="W", help="w (default 2)")
    source.add_argument(
        "--length", type=float, default=None, metavar="M", help="length [m] (default 1000)"
    )
    source.add_argument(
        "--dx", type=float, default=None, metavar="M", help="spacing [m] (default 0.05)"
    )
    source.add_argument(
        "--track-width",
        type=float,
        default=None,
        metavar="M",
        help="track width B [m] (default 1.6)",
    )
    source.add_argument(
        "--correlation",
        choices=("isotropic", "full", "independent"),
        default=None,
        help="left/right tracks: isotropic coherence (Dodds & Robson), identical, or independent",
    )
    source.add_argument(
        "--method",
        choices=("harmonic", "filter"),
        default=None,
        help="harmonic superposition (default) or first-order shaping filter (w = 2)",
    )
    source.add_argument(
        "--band",
        type=float,
        nargs=2,
        default=None,
        metavar=("LOW", "HIGH"),
        help="spatial band [cycles/m] (default 0.011 2.83, ISO 8608's octave bands); with "
        "--method filter LOW is the filter's corner and HIGH only the frequency up to which its "
        "aliasing is checked",
    )
    source.add_argument(
        "--seed", type=int, default=None, help=f"random seed (reproducible profile; {DEFAULT_SEED})"
    )
    source.add_argument("--lateral-class", metavar="A-H", help="add lateral tracks of this class")
    source.add_argument("--lateral-gd0", type=float, metavar="M3", help="lateral G_d(n0) [m^3]")
    source.add_argument("--input", metavar="CSV", help="read this road file instead of generating")
    output = parser.add_argument_group("output")
    output.add_argument("--out", metavar="CSV", help="write the profile to this CSV file")
    output.add_argument("--json", action="store_true", help="print the summary as JSON")
    output.add_argument("--plot", metavar="PNG", help="plot the PSD against the ISO 8608 classes")
    parser.set_defaults(func=run)


#: Options of a generated road only, with their defaults (None on the parser, so that
#: --input can tell a given one from a default).
GENERATION = {
    "waviness": 2.0,
    "length": 1000.0,
    "dx": 0.05,
    "track_width": 1.6,
    "correlation": "isotropic",
    "method": "harmonic",
    "band": (0.011, 2.83),
}

#: File name endings matplotlib's default (Agg) backend writes.
PLOT_FORMATS = (".png", ".pdf", ".svg", ".jpg", ".jpeg", ".tif", ".tiff", ".webp", ".eps", ".ps")


def run(args: argparse.Namespace) -> int:
    import json
    import os

    from ridecast.errors import InputError
    from ridecast.files import output_file_problems
    from ridecast.road import RoadProfile, iso8608_profile, plot_psd, road_summary
    from ridecast.road.generate import generated_band
    from ridecast.road.spectrum import check_road_class, resolve_gd0

    if args.plot and os.path.splitext(args.plot)[1].lower() not in PLOT_FORMATS:
        raise InputError(
            f"--plot {args.plot}: the file name must end in one of {', '.join(PLOT_FORMATS)}"
        )
    problems = [] if args.plot is None else output_file_problems(args.plot, "--plot")
    if args.out is not None:
        problems += output_file_problems(args.out, "--out", (".csv",))
        if args.input and os.path.realpath(args.out) == os.path.realpath(args.input):
            # It had been rewritten in ridecast's form, its own comment lines lost.
            problems.append(
                f"--out {args.out!r}: is the --input file; writing it would replace the file "
                "(its comment lines too) with ridecast's copy: give another name"
            )
    if problems:  # before the road is made, not after
        raise InputError(problems)
    if args.input:
        given = [
            name
            for name in ("road_class", "gd0", "lateral_class", "lateral_gd0", "seed", *GENERATION)
            if getattr(args, name) is not None
        ]
        if given:
            options = ", ".join(
                "--" + name.replace("road_", "").replace("_", "-") for name in given
            )
            verb = "applies" if len(given) == 1 else "apply"
            raise InputError(
                f"--input reads a road file; {options} {verb} only to a generated road"
            )
        profile = RoadProfile.from_csv(args.input)
        header = {"source": args.input}
        target = None
        generation = {}
    else:
        if args.method == "filter" and args.band is not None:
            print_warning(
                "road",
                "--band with --method filter: the shaping filter is not band-limited; "
                f"{args.band[0]:g} cycles/m is its corner, below which its PSD flattens (20 % "
                f"under ISO 8608 at twice the corner), and {args.band[1]:g} only the frequency "
                "up to which its aliasing is checked (--method harmonic keeps a band)",
            )
        for name, default in GENERATION.items():
            if getattr(args, name) is None:
                setattr(args, name, default)
        if args.seed is None:
            args.seed = DEFAULT_SEED
        if args.road_class is None and args.gd0 is None:
            raise InputError("give --class A..H (or --gd0), or --input FILE")
        road_class = check_road_class(args.road_class) if args.road_class else None
        gd0 = resolve_gd0(road_class, args.gd0)
        profile = iso8608_profile(
            road_class,
            args.length,
            args.dx,
            track_width=args.track_width,
            correlation=args.correlation,
            seed=args.seed,
            band=tuple(args.band),
            lateral_class=args.lateral_class,
            lateral_gd0=args.lateral_gd0,
            gd0=gd0,
            waviness=args.waviness,
            method=args.method,
        )
        # The band the road holds: the harmonic band is clipped at the Nyquist frequency
        # (the generator warns).
        band = generated_band(tuple(args.band), args.dx, args.method)
        header = {  # --gd0 overrides the class: the road is then of no class given
            "class": road_class if args.gd0 is None else None,
            "gd0_used": gd0,
            "waviness_used": args.waviness,
            "band": list(band),
            "requested_band": list(args.band),
            "correlation": args.correlation,
            "method": args.method,
            "seed": args.seed,
        }
        target = gd0
        generation = {
            "band": band,
            "waviness": args.waviness,
            "correlation": args.correlation,
        }
    if args.out:  # a road too short or too flat to estimate is still written: warnings, exit 0
        profile.to_csv(args.out)
    summary = {**header, **road_summary(profile, **generation)}
    if args.out:
        summary["out"] = args.out
    for warning in summary["warnings"]:
        print_warning("road", warning)
    if args.plot:
        try:
            plot_psd(
                profile,
                args.plot,
                gd0=target,
                waviness=args.waviness,
                fit_band=None if summary["fit_band"] is None else tuple(summary["fit_band"]),
            )
        except OSError as error:
            raise InputError(f"--plot {args.plot}: cannot write ({error.strerror})") from None
        summary["plot"] = args.plot
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(_text(summary))
    return 0


def _rms_line(summary: dict, kind: str) -> str:
    """RMS about each track's least-squares line, and the grade when there is one."""
    text = (
        f"RMS left {summary[f'rms_left{kind}'] * 1e3:.2f} mm, right "
        f"{summary[f'rms_right{kind}'] * 1e3:.2f} mm"
    )
    grades = (summary[f"grade_left{kind}"], summary[f"grade_right{kind}"])
    if max(abs(g) for g in grades) >= 5e-4:  # 0.05 %: below, a random road's own drift
        text += f" about a grade of {grades[0] * 100:.2f} % / {grades[1] * 100:.2f} %"
    return text


def _text(summary: dict) -> str:
    lines = []
    if "class" in summary:
        used = f"class {summary['class']}" if summary["class"] else "custom roughness"
        low, high = summary["band"]
        band = f"corner {low:g}" if summary["method"] == "filter" else f"band {low:g}-{high:g}"
        lines.append(
            f"road: {used}, G_d(n0) = {summary['gd0_used']:.4g} m^3, w = "
            f"{summary['waviness_used']:g}, {summary['correlation']} tracks, {summary['method']} "
            f"({band} cycles/m)"
        )
    else:
        lines.append(f"road file: {summary['source']}")
    lines.append(
        f"length {summary['length']:g} m, dx {summary['dx']:g} m, {summary['n_points']} points"
    )
    if summary["estimated_gd0"] is None:
        lines.append("G_d(n0), w: not estimated (see the warning)")
    else:
        low, high = summary["estimated_class_range"]
        lines.append(
            f"fitted over {summary['fit_band'][0]:g}-{summary['fit_band'][1]:g} cycles/m: "
            f"G_d(n0) = {summary['estimated_gd0']:.4g} m^3 (class {summary['estimated_class']}"
            + ("" if low == high else f"; 2 s.d.: {low}-{high}")
            + f"), w = {summary['estimated_waviness']:.3f}"
        )
    lines.append(_rms_line(summary, ""))
    if "estimated_lateral_gd0" in summary:
        estimate = "G_d(n0) not estimated"
        if summary["estimated_lateral_gd0"] is not None:
            estimate = (
                f"G_d(n0) = {summary['estimated_lateral_gd0']:.4g} m^3 (class "
                f"{summary['estimated_lateral_class']}), w = "
                f"{summary['estimated_lateral_waviness']:.3f}"
            )
        lines.append(f"lateral tracks: {estimate}; {_rms_line(summary, '_lateral')}")
    if summary["coherence"]:
        model = summary["coherence_model"]
        lines.append(
            f"left/right squared coherence, Welch over {summary['coherence_segments']} "
            "segments" + (f" (model: {model})" if model else "") + ":"
        )
    if summary.get("flat_track"):
        lines.append("left/right coherence: undefined (a flat track: 0/0)")
    for row in summary["coherence"]:
        model = row.get("model_squared_coherence")
        model_text = "" if model is None else f", model {model:.3f}"
        lines.append(
            f"  n = {row['spatial_frequency']:g} cycles/m: "
            f"{row['squared_coherence_estimate']:.3f}{model_text}"
        )
    for key in ("out", "plot"):
        if key in summary:
            lines.append(f"wrote {summary[key]}")
    return "\n".join(lines)
