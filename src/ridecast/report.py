"""Figures and a self-contained HTML report of the case study (matplotlib, Agg backend).

Each figure is written as a PNG and embedded in ``report.html`` as base64, so the report is a
single file that opens anywhere. Figures (Wu 2020's Figs. 3-6 in kind, plus the forecast):

- ``road_excitations.png``: vertical and lateral road input under each wheel (Fig. 3);
- ``corner_accelerations.png``: each corner's sprung acceleration before (full car) and after
  (independent quarter car) decoupling, active corners (Fig. 4);
- ``heave_seat.png``: body heave and seat acceleration, time and frequency domain (Fig. 5);
- ``pitch_roll.png``: pitch and roll acceleration, time and frequency domain (Fig. 6);
- ``lateral_yaw.png``: lateral and yaw acceleration of the 14-DOF car (lateral input);
- ``forecast.png``: heave, pitch and roll forecasts of each method against the direct
  simulation, and their errors.

PSDs are one-sided Welch estimates (:func:`ridecast.metrics.psd`).
"""

from __future__ import annotations

import base64
import html
from pathlib import Path
from typing import Any

import numpy as np

from ridecast.vehicle import CORNERS, PAPER_CORNER_INDEX

_COLORS = {"passive": "tab:blue", "active": "tab:red"}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    _pyplot().close(fig)


def figure_road(study: Any, path: Path) -> None:
    """The case study's Fig. 3 counterpart: each wheel's vertical and lateral road input
    [mm] against time [s], written to ``path``."""
    plt = _pyplot()
    inputs = study.inputs
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    for i, corner in enumerate(CORNERS):
        axes[0].plot(inputs.time, 1e3 * inputs.vertical[i], lw=0.8, label=corner)
        if inputs.lateral is not None:
            axes[1].plot(inputs.time, 1e3 * inputs.lateral[i], lw=0.8, label=corner)
    axes[0].set_ylabel("vertical input [mm]")
    axes[0].set_title(
        f"Road excitations under the wheels: ISO 8608 class {study.config.road_class} vertical, "
        f"class {study.config.lateral_class} lateral, {study.config.speed:g} m/s"
    )
    axes[1].set_ylabel("lateral input [mm]")
    axes[1].set_xlabel("time [s]")
    axes[0].legend(ncol=4, fontsize=8)
    _save(fig, path)


def _middle_window(time: np.ndarray, seconds: float = 2.0) -> np.ndarray:
    """Mask of ``seconds`` from the record's middle (readable at the sample rate), or of the
    record's second half if that is shorter."""
    return (time >= time[-1] / 2) & (time <= time[-1] / 2 + seconds)


def _span(time: np.ndarray) -> str:
    return f"{time[-1] - time[0]:.3g} s"


def figure_corners(study: Any, path: Path, configuration: str = "active") -> None:
    """Each corner's sprung acceleration [m/s^2] before decoupling (the full car's body
    above the wheel) and after (the independent quarter car of the virtual rig), over 2 s
    mid-run, for ``configuration`` ("passive" or "active"): the paper's Fig. 4 question."""
    plt = _pyplot()
    window = _middle_window(study.inputs.time)
    time = study.inputs.time[window]
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True, sharey=True)
    for ax, corner in zip(axes.ravel(), CORNERS, strict=True):
        ax.plot(
            time,
            study.full[configuration][f"{corner}_body_acc"][window],
            lw=0.8,
            label="before (full car corner)",
        )
        ax.plot(
            time,
            study.quarter_cars[configuration].corners[corner].sprung_acc[window],
            lw=0.8,
            alpha=0.8,
            label="after (quarter car)",
        )
        ax.set_title(f"{corner} (suspension No. {PAPER_CORNER_INDEX[corner]})", fontsize=10)
        ax.set_ylabel("sprung acc. [m/s²]")
    for ax in axes[1]:
        ax.set_xlabel("time [s]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(
        f"Sprung acceleration of each corner, {configuration} corners ({_span(time)} mid-run)",
        fontsize=11,
    )
    _save(fig, path)


def _time_and_psd(
    study: Any,
    path: Path,
    channels: list[tuple[str, str, str]],
    title: str,
    source: str = "full",
):
    from ridecast import metrics
    from ridecast.case_study import table3_segment

    plt = _pyplot()
    time = study.inputs.time
    fs = 1.0 / study.config.dt
    # Table 3's Welch segment, so that the panels and the table read the same estimate
    # (the 1024-sample default had differed from it by -48 to +39 % at 2-5 Hz).
    segment = table3_segment(fs, time.size)
    fig, axes = plt.subplots(len(channels), 2, figsize=(11, 3.0 * len(channels)))
    axes = np.atleast_2d(axes)
    for row, (channel, label, unit) in enumerate(channels):
        for configuration in ("passive", "active"):
            values = getattr(study, source)[configuration][channel]
            color = _COLORS[configuration]
            axes[row, 0].plot(time, values, lw=0.7, color=color, label=configuration)
            f, p = metrics.psd(values, fs, nperseg=segment)
            keep = (f > 0) & (f <= 20)
            axes[row, 1].semilogy(f[keep], p[keep], color=color, label=configuration)
        axes[row, 0].set_ylabel(f"{label} [{unit}]")
        axes[row, 1].set_ylabel(f"PSD [({unit})²/Hz]")
        axes[row, 1].axvspan(1, 10, color="0.9", zorder=0)
    axes[-1, 0].set_xlabel("time [s]")
    same = " as Table 3" if "table3" in study.tables else ""  # a car without a seat has none
    axes[-1, 1].set_xlabel(
        f"frequency [Hz] (Welch, {segment / fs:g} s segments{same}; shaded: 1-10 Hz)"
    )
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(title, fontsize=11)
    _save(fig, path)


def figure_heave_seat(study: Any, path: Path) -> None:
    """Body heave and (with a seat) driver acceleration [m/s^2], passive and active: time
    history and Welch PSD [(m/s^2)^2/Hz] with Table 3's segments (the paper's Fig. 5)."""
    channels = [("heave_acc", "heave acc.", "m/s²")]
    if "seat_acc" in study.full["passive"]:
        channels.append(("seat_acc", "seat acc.", "m/s²"))
    subject = "the body and the driver" if len(channels) > 1 else "the body"
    _time_and_psd(study, path, channels, f"Vertical vibration of {subject}")


def figure_pitch_roll(study: Any, path: Path) -> None:
    """Body pitch and roll acceleration [rad/s^2], passive and active: time history and
    Welch PSD [(rad/s^2)^2/Hz] (the paper's Fig. 6, in accelerations)."""
    channels = [("pitch_acc", "pitch acc.", "rad/s²"), ("roll_acc", "roll acc.", "rad/s²")]
    _time_and_psd(study, path, channels, "Pitch and roll of the body")


def figure_lateral_yaw(study: Any, path: Path) -> None:
    """Lateral [m/s^2] and yaw [rad/s^2] acceleration of the 14-DOF car under the lateral
    road input, passive and active: time history and Welch PSD."""
    channels = [("lateral_acc", "lateral acc.", "m/s²"), ("yaw_acc", "yaw acc.", "rad/s²")]
    _time_and_psd(
        study, path, channels, "Lateral and yaw motion (14-DOF car, lateral input)", "full14"
    )


def figure_forecast(study: Any, path: Path, configuration: str = "passive") -> None:
    """Heave, pitch and roll: each forecast with the direct simulation drawn on top (left),
    and each forecast's error, forecast minus direct (right), over 2 s mid-run."""
    plt = _pyplot()
    time = study.inputs.time
    window = _middle_window(time)
    channels = (("heave_acc", "heave", "m/s²"), ("pitch_acc", "pitch", "rad/s²"))
    channels += (("roll_acc", "roll", "rad/s²"),)
    fig, axes = plt.subplots(3, 2, figsize=(12, 8.5), sharex=True)
    for (ax, ax_error), (channel, name, unit) in zip(axes, channels, strict=True):
        direct = study.full[configuration][channel][window]
        for method in ("paper", "naive", "forces", "assembly"):
            forecast = study.forecasts[configuration][method].channels[channel][window]
            (line,) = ax.plot(time[window], forecast, lw=0.9, alpha=0.8, label=method)
            ax_error.plot(time[window], forecast - direct, lw=0.9, color=line.get_color())
        ax.plot(
            time[window], direct, color="k", lw=1.2, zorder=5, label="direct full-car simulation"
        )
        ax.set_ylabel(f"{name} acc. [{unit}]")
        ax_error.set_ylabel(f"forecast - direct [{unit}]")
        ax_error.axhline(0.0, color="k", lw=0.6)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    # One legend below the panels (the methods' RMS errors are in the table): legends in
    # the panels had covered the data.
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.suptitle(f"Forecasts from the rig records vs the full car, {configuration}", fontsize=11)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8)
    fig.savefig(path, dpi=100)
    plt.close(fig)


FIGURES = {
    "road_excitations.png": ("Road excitations (paper Fig. 3)", figure_road),
    "corner_accelerations.png": (
        "Corner sprung accelerations before / after decoupling (paper Fig. 4)",
        figure_corners,
    ),
    "heave_seat.png": (
        "Vertical acceleration of the body and, with a seat, the driver (paper Fig. 5)",
        figure_heave_seat,
    ),
    "pitch_roll.png": (
        "Pitch and roll acceleration (the paper's Fig. 6 shows the angles)",
        figure_pitch_roll,
    ),
    "lateral_yaw.png": ("Lateral and yaw acceleration, 14-DOF car", figure_lateral_yaw),
    "forecast.png": (
        "Forecasts vs the direct full-car simulation, and their errors",
        figure_forecast,
    ),
}


def write_figures(study: Any, directory: Path) -> dict[str, str]:
    """Write every figure of :data:`FIGURES`; returns name -> path."""
    written = {}
    for name, (_, function) in FIGURES.items():
        path = directory / name
        function(study, path)
        written[name] = str(path)
    return written


def _table_html(header: list[str], rows: list[list[Any]]) -> str:
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(_fmt(c))}</td>" for c in row) + "</tr>" for row in rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def html_report(study: Any, figures: dict[str, str]) -> str:
    """The report as one HTML string, figures embedded as base64 PNG."""
    from ridecast.case_study import (
        CONFIGURATIONS,
        ERROR_CHANNELS,
        FORECAST_ERROR,
        PAPER_TABLE_3,
        PAPER_UNITS_NOTE,
        REF2_NOTE,
        STATISTICS,
        TABLE4_QUARTER_CORNERS,
        no_table_3,
        paper_tables_disagreement,
        planar_model,
        psd_note,
    )

    t = study.tables
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        "<title>ridecast case study: Wu, Zuo & Wang (2020)</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}"
        "table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #bbb;"
        "padding:2px 6px;text-align:right;font-size:90%}th{background:#eee}"
        "img{max-width:100%}li{margin:0.2em 0}</style></head><body>",
        "<h1>Case study: Wu, Zuo &amp; Wang (2020), Sensors and Materials, "
        "doi:10.18494/SAM.2020.2682</h1>",
        "<p>" + html.escape(format_config(study)) + "</p>",
        "<h2>Table 1 - quarter suspensions No. 1 and 2 (after decoupling) [m/s²]</h2>",
    ]
    parts.append(
        _table_html(
            [
                "No.",
                "corner",
                "max passive",
                "max active",
                "paper",
                "Ref. 2",
                "std passive",
                "std active",
                "paper",
                "Ref. 2",
            ],
            [
                [
                    r["suspension"],
                    r["corner"],
                    r["max_passive"],
                    r["max_active"],
                    r["paper_max"],
                    r["paper_max_ref2"],
                    r["std_passive"],
                    r["std_active"],
                    r["paper_std"],
                    r["paper_std_ref2"],
                ]
                for r in t["table1"]
            ],
        )
    )
    clash = paper_tables_disagreement()
    parts.append(
        '<p>The paper\'s Table 1 ("this paper") and its Table 2 ("after decoupling") are '
        f"the same quantity for suspensions No. 1 and 2, yet differ ({clash}): an "
        "inconsistency of the paper. Here both tables read one quantity. The paper does not "
        "say whether its Table 2 is of the passive or the controlled car; its values are shown "
        f"beside both. Ours are the noise-free virtual rig's; {STATISTICS}. "
        f"{html.escape(REF2_NOTE, quote=False)}.</p>"
    )
    parts.append(
        "<h2>Table 2 - sprung acceleration after / before decoupling [m/s²]</h2><p>After: "
        "independent quarter car (virtual rig); before: the full car's body above the wheel. "
        f"{STATISTICS}. Difference = (after - before) / after, as in the paper.</p>"
    )
    for configuration in CONFIGURATIONS:
        parts.append(f"<h3>{configuration}</h3>")
        parts.append(
            _table_html(
                [
                    "No.",
                    "corner",
                    "max after",
                    "max before",
                    "diff %",
                    "paper after",
                    "paper before",
                    "paper diff %",
                    "std after",
                    "std before",
                    "diff %",
                    "paper after",
                    "paper before",
                    "paper diff %",
                ],
                [
                    [
                        r["suspension"],
                        r["corner"],
                        r["max_after"],
                        r["max_before"],
                        r["max_difference_percent"],
                        r["paper_max_after"],
                        r["paper_max_before"],
                        r["paper_max_difference_percent"],
                        r["std_after"],
                        r["std_before"],
                        r["std_difference_percent"],
                        r["paper_std_after"],
                        r["paper_std_before"],
                        r["paper_std_difference_percent"],
                    ]
                    for r in t["table2"][configuration]
                ],
            )
        )
    if "table3" in t:
        parts.append("<h2>Table 3 - driver (seat) acceleration PSD [(m/s²)²/Hz]</h2>")
        rows = [
            [key, *(t["table3"][key][float(f)] for f in range(1, 11))] for key in CONFIGURATIONS
        ]
        rows.append(["paper", *PAPER_TABLE_3])
        parts.append(_table_html(["", *(f"{f} Hz" for f in range(1, 11))], rows))
        parts.append(f"<p>{html.escape(psd_note(study), quote=False)}</p>")
    else:
        parts.append(f"<h2>{html.escape(no_table_3(study.vehicle))}</h2>")
    f4 = t["table4"]["frequency_hz"]
    parts.append(
        "<h2>Table 4 - undamped natural frequencies and PSD there</h2><p>PSD in (m/s²)²/Hz; pitch "
        "and roll in (rad/s²)²/Hz."
        + ("" if "table3" in t else f" {html.escape(psd_note(study), quote=False)}")
        + f" {html.escape(PAPER_UNITS_NOTE, quote=False)}</p>"
    )
    parts.append(
        _table_html(
            [
                "",
                "full: heave mode",
                "pitch mode",
                "roll mode",
                *(f"{axle} quarter ({corner})" for axle, corner in TABLE4_QUARTER_CORNERS.items()),
            ],
            [
                [
                    "frequency [Hz]",
                    f4["full_heave_mode"],
                    f4["full_pitch_mode"],
                    f4["full_roll_mode"],
                    f4["front_quarter"],
                    f4["rear_quarter"],
                ],
                ["paper [Hz]", 1.2, "", "", 1.3, 1.1],
            ],
        )
    )
    rows = []
    for configuration in CONFIGURATIONS:
        e = t["table4"][configuration]
        rows.append(
            [
                configuration,
                e["full_vertical_at_heave_mode"],
                e["full_pitch_at_heave_mode"],
                e["full_roll_at_heave_mode"],
                e["front_quarter_vertical"],
                e["rear_quarter_vertical"],
            ]
        )
    rows.append(["paper (at 1.2, 1.3, 1.1 Hz)", 0.44, 0.01, 0.17, 0.06, 0.003])
    heave = f"{f4['full_heave_mode']:.3f} Hz"
    parts.append(
        "<p>The full car's pitch and roll PSD are read at its heave mode, as its vertical PSD "
        "and the paper's one full-car column (1.2 Hz) are, not at the pitch and roll modes "
        "above; each quarter car's at its own mode.</p>"
    )
    parts.append(
        _table_html(
            [
                "PSD",
                f"full vertical @ heave mode {heave}",
                f"full pitch @ heave mode {heave}",
                f"full roll @ heave mode {heave}",
                f"front quarter vertical @ its mode {f4['front_quarter']:.3f} Hz",
                f"rear quarter vertical @ its mode {f4['rear_quarter']:.3f} Hz",
            ],
            rows,
        )
    )
    parts.append(
        "<h2>14-DOF car with the lateral input (RMS)</h2><p>Heave and lateral in m/s², roll "
        "and yaw in rad/s². Heights and lateral values are the vehicle file's (the paper gives "
        "none: CG and roll-centre heights, lateral tyre and link stiffness; the presets assume "
        "them), the lateral roughness drives the tyres' lateral springs as a displacement, and "
        "the tyres have no slip damping unless the vehicle gives "
        "<code>tire_lateral_damping</code>: the lateral and yaw levels are those of this "
        "model, lightly damped, with this car's yaw inertia "
        f"({study.vehicle.body.yaw_inertia:g} kg m²), not a measured car's. The 14-DOF heave "
        "and roll differ from the "
        f"{planar_model(study.vehicle)} car's through the model more than through the lateral "
        "input: the links' roll-centre kinematics make the track change in bump work against "
        "the tyres' lateral springs, which stiffens the vertical modes (see "
        "<code>ridecast.models.full_car</code>). The paper says lateral excitation should not "
        "be considered for a car driving straight, yet applies class A lateral roughness in "
        "its own case study.</p>"
    )
    parts.append(
        _table_html(
            [
                "",
                "lateral [m/s²]",
                "yaw [rad/s²]",
                "heave 14-DOF",
                f"heave {planar_model(study.vehicle)}",
                "roll 14-DOF",
                f"roll {planar_model(study.vehicle)}",
            ],
            [
                [
                    configuration,
                    *(
                        t["lateral"][configuration][key]
                        for key in (
                            "lateral_acc_rms",
                            "yaw_acc_rms",
                            "heave_acc_rms_full14",
                            "heave_acc_rms_full8",
                            "roll_acc_rms_full14",
                            "roll_acc_rms_full8",
                        )
                    ),
                ]
                for configuration in CONFIGURATIONS
            ],
        )
    )
    parts.append(
        f"<h2>Forecast errors</h2><p>The {FORECAST_ERROR} of each forecast from the rig records "
        "against the direct full-vehicle "
        f"({planar_model(study.vehicle)}) simulation on the same wheel inputs, %. The "
        "methods:</p><ul>"
        "<li><b>paper</b>: the forecasting loop of the paper's Fig. 2 (Eqs. 45-49), its "
        "sigma_j fitted by least squares, with the body motion corrected;</li>"
        "<li><b>paper-pre</b>: the paper's pre-estimates (Eqs. 45-49) taken literally;</li>"
        "<li><b>naive</b>: each corner carries a quarter of the body;</li>"
        "<li><b>forces</b>: the rig's measured corner forces applied to the real rigid body "
        "(Eqs. 1-5);</li>"
        "<li><b>assembly</b> (ridecast's method): each corner's spring, damper and tyre "
        "identified from its record, assembled with the real body into the full car. On "
        "passive corners of a noise-free virtual rig it is exact by construction (the same "
        "linear model, identified back), so its 0 % there is a check, not a measurement; "
        "with noise or a real rig it is not. For the active corners it is not given the "
        "control law: it replays the rig's actuator force open loop (given the law, "
        "<code>ridecast forecast --controller</code> closes the loop on the assembled car "
        "instead).</li></ul>"
    )
    for configuration in CONFIGURATIONS:
        parts.append(f"<h3>{configuration}</h3>")
        rows = []
        for method, channels in study.errors[configuration].items():
            rows.append(
                [
                    method,
                    *(
                        100 * channels[c]["relative_rms_error"]
                        if c in channels and channels[c]["relative_rms_error"] is not None
                        else "-"
                        for c in ERROR_CHANNELS
                    ),
                ]
            )
        parts.append(_table_html(["method", *(f"{c} [%]" for c in ERROR_CHANNELS)], rows))
    parts.append("<h2>Errata and findings</h2><ul>")
    parts += [f"<li>{html.escape(item)}</li>" for item in study.errata]
    parts.append("</ul><h2>Decoupling verdict</h2><ul>")
    parts += [f"<li>{html.escape(item)}</li>" for item in study.decoupling["verdict"]]
    parts.append("</ul><h2>Figures</h2>")
    for name, (caption, _) in FIGURES.items():
        if name not in figures:
            continue
        data = base64.b64encode(Path(figures[name]).read_bytes()).decode("ascii")
        parts.append(
            f"<figure><img alt='{html.escape(caption)}' src='data:image/png;base64,{data}'>"
            f"<figcaption>{html.escape(caption)}</figcaption></figure>"
        )
    parts.append("</body></html>")
    return "\n".join(parts)


def format_config(study: Any) -> str:
    """One sentence with the case study's settings (ridecast version, vehicle and its source,
    road, speed, control law, noise)."""
    from ridecast import __version__, control

    c = study.config
    return (
        f"ridecast {__version__}. Vehicle {study.vehicle.name} ({study.vehicle.source}); "
        f"ISO 8608 class {c.road_class} vertical and class "
        f"{c.lateral_class} lateral roughness, road seed {c.seed}; {c.speed:g} m/s for "
        f"{c.duration:g} s at {1 / c.dt:g} Hz; active corners: {c.controller}, that is "
        f"{control.parse_controller(c.controller).describe()} (assumed: the paper gives no "
        f"control law); rig noise {c.noise:g} (relative RMS, seed {c.noise_seed})."
    )


def write_report(study: Any, directory: str | Path) -> dict[str, str]:
    """Write the figures and ``report.html`` into ``directory``; returns name -> path."""
    directory = Path(directory)
    written = write_figures(study, directory)
    path = directory / "report.html"
    path.write_text(html_report(study, written), encoding="utf-8")
    written["report"] = str(path)
    return written
