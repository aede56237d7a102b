"""The paper's case study, end to end (Wu, Zuo & Wang 2020, Section 3, Tables 1-4, Figs. 3-6).

The paper's car (preset ``wu2020``: the paper's body, assumed corners -- see the preset file)
drives over a seeded ISO 8608:2016 class C road (vertical, two tracks with isotropic
coherence) with class A lateral roughness, first with passive corners, then with active,
force-limited corners. For each configuration:

- **before decoupling** (the paper's term): the corners of the full car -- the body
  acceleration above each wheel of the 8-DOF car (``<corner>_body_acc``); the 14-DOF car with
  the lateral input gives the lateral and yaw motion;
- **after decoupling**: the four corners as independent quarter cars with the equivalent
  corner masses (Eqs. 25-28) on the same wheel inputs -- the virtual rig
  (:func:`ridecast.rig.virtual_rig`);
- the forecasts of the full car's body motion from those rig records, by every method of
  :mod:`ridecast.forecast`, and their errors against the direct full-car simulation.

Assumptions the paper forces (it gives no speed, no road realisation, no control law,
README erratum 9), all in :class:`CaseStudyConfig`:

- speed 20 m/s (72 km/h), 10 s, 200 Hz sampling, road seed 2020;
- active corners: skyhook, F = -c_sky v_b with c_sky = 3000 N s/m, an ideal force actuator in
  parallel with the passive spring and damper, limited as the paper says ("the force of each
  quarter suspension can be controlled from 200 to 2000 N"): |F| <= 2000 N and a 200 N dead
  band (:class:`ridecast.control.Actuator`);
- the paper's tables are reproduced in form, the paper's own values printed beside ours:
  the heave mode agrees with the paper's 1.2 Hz, many other entries do not (README erratum
  9 lists which).
  Ours cannot match digit for digit: the paper's accelerations (std 5-8 m/s^2) are far
  above what any passenger car shows on a class C road at road speeds (about 1 m/s^2).

Table numbering follows the paper: suspension No. i is the paper's corner i (1 front right,
2 front left, 3 rear right, 4 rear left; :data:`ridecast.vehicle.PAPER_CORNER_INDEX`).
The paper's "Difference (%)" is (after - before) / after (checked against its Table 2:
(14.44 - 13.15) / 14.44 = 8.9 %); Table 1's is (this paper - Ref. 2) / Ref. 2.
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ridecast.errors import InputError
from ridecast.files import prepare_directory
from ridecast.names import FORECAST_METHODS
from ridecast.vehicle import PAPER_CORNER_INDEX

#: The paper's Table 1 (m/s^2): quarter suspensions No. 1 and 2, Ref. 2 vs the paper.
#: Ref. 2 is the paper's second reference, the source of its car's parameters and of the
#: active-control results it compares with (its reference list is not in the text we have).
REF2_NOTE = (
    "Ref. 2: the paper's second reference, the source of its car's parameters and of the "
    "active-control results its Table 1 compares with"
)
PAPER_TABLE_1 = {
    1: {"max": {"ref2": 11.68, "paper": 12.54}, "std": {"ref2": 6.83, "paper": 7.17}},
    2: {"max": {"ref2": 11.68, "paper": 12.32}, "std": {"ref2": 6.83, "paper": 7.09}},
}
#: The paper's Table 2 (m/s^2): after / before decoupling, per suspension No.
PAPER_TABLE_2 = {
    1: {"max": (14.44, 13.15), "std": (7.33, 5.97)},
    2: {"max": (14.80, 12.47), "std": (7.78, 6.33)},
    3: {"max": (11.70, 11.72), "std": (5.64, 5.46)},
    4: {"max": (11.23, 12.44), "std": (4.64, 4.71)},
}
#: Welch segment [s] of the case study's Table 3: 0.5 Hz bins, fine enough for its 1 Hz
#: grid, and over a 10 s record 9 segments (50 % overlap) whose average scatters +-30 % (one
#: standard deviation) between roads, where the 4 s default (two segments) scattered +-60 %
#: (40 roads: the same mean at 1 Hz; shorter segments bias it low, by 15 % at 1.28 s). In
#: seconds, so the table does not move with the sample rate.
TABLE3_SEGMENT = 2.0


def table3_segment(fs: float, samples: int) -> int:
    """Welch segment of Table 3 and of the report's PSD panels [samples]:
    :data:`TABLE3_SEGMENT` at the sample rate ``fs`` [Hz], at most the record's ``samples``."""
    return min(round(TABLE3_SEGMENT * fs), samples)


#: Welch segment [s] of Table 4's PSDs at the body modes: 0.25 Hz bins for peaks 0.2 Hz
#: apart (1.04-1.30 Hz). In seconds too (the default, a power of two of samples, had moved
#: the front quarter car's value by 20 % between 5 ms and 1 ms steps).
TABLE4_SEGMENT = 4.0


def psd_averaging(samples: int, fs: float, segment_seconds: float) -> dict[str, float]:
    """How a case-study PSD of ``samples`` at ``fs`` [Hz] is averaged (:func:`ridecast.metrics.psd`:
    Hann segments of ``segment_seconds`` [s], at most the record, 50 % overlap).

    Returns ``segment_s`` [s], ``bin_hz`` [Hz], ``segments`` (the number averaged) and
    ``relative_std``: the relative standard deviation of one record's estimate for a Gaussian
    signal, sqrt((1 + 2 (K - 1) / K c^2) / K) for K segments whose windows overlap with
    correlation c = sum w(n) w(n + D) / sum w(n)^2 (Welch 1967, doi:10.1109/TAU.1967.1161901;
    1/6 for Hann at 50 %): 0.341 for the 9 segments of the default 10 s record (2 s
    segments; 4000 white-noise records: 0.341; seeds 0-40 of the default road: 0.32), 1 for
    a single segment, which the report had still called +-30 %.
    """
    from scipy import signal

    nperseg = min(round(segment_seconds * fs), samples)  # as Tables 3 and 4 take it
    step = nperseg - nperseg // 2  # scipy's default overlap, nperseg // 2
    segments = (samples - nperseg) // step + 1
    window = signal.get_window("hann", nperseg)
    c = float(np.sum(window[:-step] * window[step:]) / np.sum(window**2))
    return {
        "segment_s": nperseg / fs,
        "bin_hz": fs / nperseg,
        "segments": segments,
        "relative_std": float(np.sqrt((1 + 2 * (segments - 1) / segments * c**2) / segments)),
    }


def psd_note(study: CaseStudy) -> str:
    """What Tables 3 and 4 are estimates of, said for the run as it was (segments, bins,
    averaging and the scatter that follows), one paragraph for the console and the report."""
    samples, fs = study.inputs.time.size, 1.0 / study.config.dt
    three = psd_averaging(samples, fs, TABLE3_SEGMENT)
    four = psd_averaging(samples, fs, TABLE4_SEGMENT)

    def said(a: dict[str, float]) -> str:
        return (
            f"{a['segment_s']:.3g} s segments ({a['bin_hz']:.3g} Hz bins), "
            f"{a['segments']} averaged: one road's value scatters about "
            f"±{100 * a['relative_std']:.0f} % (one standard deviation)"
        )

    table3 = f"Table 3 {said(three)}; " if "table3" in study.tables else ""
    return (
        f"Welch PSDs (Hann, 50 % overlap) of one {study.config.duration:g} s record on one "
        f"road: {table3}Table 4 {said(four)}, read by linear interpolation at each mode "
        "(scatter after Welch 1967; seeds 0-40 give 0.11-0.56 at 1 Hz in Table 3, mean 0.28, "
        "on the default settings). Read their order of magnitude and their shape, not their "
        "digits."
    )


#: The paper's Table 3: driver PSD at 1..10 Hz ((m/s^2)^2/Hz, presumably).
PAPER_TABLE_3 = [0.25, 0.05, 1e-4, 1e-4, 1e-4, 2e-4, 1e-4, 1e-4, 5e-5, 1e-4]
#: The corners whose quarter cars are Table 4's front and rear columns (the paper's
#: suspensions No. 2 and 4, the left ones; a car asymmetric left to right differs on the
#: right).
TABLE4_QUARTER_CORNERS = {"front": "front_left", "rear": "rear_left"}

#: The paper's Table 4: natural frequencies [Hz] and PSD values there.
PAPER_TABLE_4 = {
    "frequency_hz": {"full": 1.2, "front_quarter": 1.3, "rear_quarter": 1.1},
    "vertical": {"full": 0.44, "front_quarter": 0.06, "rear_quarter": 0.003},
    "pitch": {"full": 0.01},
    "roll": {"full": 0.17},
}

#: What Tables 1 and 2's "max" and "std" are (the paper's "maximum" and "standard
#: deviation of sprung mass acceleration"), said beside them.
STATISTICS = "max = largest |a|, std = standard deviation"
#: The forecast error the tables give (:func:`ridecast.forecast.channel_errors`), said beside
#: them: "relative RMS" alone also reads as the difference of the two RMS values, which is
#: much smaller (passive heave, paper method: 1.4 % against 9.0 %).
FORECAST_ERROR = "relative RMS error rms(forecast - direct) / rms(direct)"

#: The paper's tables carry no units, and its Tables 3 and 4 do not say of which quantity
#: they are: said beside them, since ours are printed in units under the same headings.
PAPER_UNITS_NOTE = (
    "The paper's Tables 1-4 state no units, and its Tables 3 and 4 do not say of which quantity "
    "they are (its Figs. 5 and 6 plot vertical vibration and pitch and roll angles, so its "
    "pitch and roll PSDs may be of angles): the paper's values are printed as published, "
    "ours in the units of each heading."
)


def no_table_3(vehicle: Any) -> str:
    """What the outputs say in Table 3's place for a car without a seat (it had vanished)."""
    return (
        f"Table 3 - not computed: {vehicle.name} has no seat, and the paper's Table 3 is the "
        "driver's PSD"
    )


CONFIGURATIONS = ("passive", "active")
#: Channels whose forecast errors are tabulated.
ERROR_CHANNELS = (
    "heave_acc",
    "pitch_acc",
    "roll_acc",
    "seat_acc",
    "front_left_body_acc",
    "rear_right_body_acc",
)


@dataclass(frozen=True)
class CaseStudyConfig:
    """What the case study runs (the assumptions the paper leaves open; module docstring).

    Attributes
    ----------
    vehicle : preset or file. speed [m/s]. duration [s]. dt [s].
    road_class, lateral_class : ISO 8608 classes of the vertical and lateral roughness.
    seed : road seed. controller : the active corners' law (``parse_controller`` spec).
    noise : relative RMS measurement noise of the virtual rig. noise_seed : its seed.
    """

    vehicle: str = "wu2020"
    speed: float = 20.0
    duration: float = 10.0
    dt: float = 0.005
    road_class: str = "C"
    lateral_class: str = "A"
    seed: int = 2020
    controller: str = "skyhook:c_sky=3000,f_max=2000,f_min=200"
    noise: float = 0.0
    noise_seed: int = 0


@dataclass
class CaseStudy:
    """Everything the case study computed (arrays, tables, errata); see :func:`run_case_study`.

    ``rigs`` are the rig records the forecasts read (with the configured noise),
    ``quarter_cars`` the same rig's noise-free response (Tables 1, 2 and 4, the corners'
    figure; the same records when the noise is 0).
    """

    config: CaseStudyConfig
    vehicle: Any
    inputs: Any
    full: dict[str, dict[str, np.ndarray]]
    full14: dict[str, dict[str, np.ndarray]]
    rigs: dict[str, Any]
    quarter_cars: dict[str, Any]
    forecasts: dict[str, dict[str, Any]]
    errors: dict[str, dict[str, dict[str, dict[str, float]]]]
    tables: dict[str, Any]
    errata: list[str]
    decoupling: dict[str, Any]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (no time series), with the ridecast version that made it."""
        from ridecast import __version__

        return {
            "ridecast_version": __version__,
            "config": asdict(self.config),
            "tables": self.tables,
            "forecast_errors": self.errors,
            "forecast_details": {
                c: {m: _plain(f.details) for m, f in self.forecasts[c].items()}
                for c in self.forecasts
            },
            "errata": self.errata,
            "decoupling": self.decoupling,
        }


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items() if not str(k).startswith("_")}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.floating | np.integer):
        return value.item()
    return value


def _quiet(_message: str) -> None:
    return None


def stderr_progress(message: str) -> None:
    """Progress reporter that writes one line to stderr."""
    print(f"[case-study] {message}", file=sys.stderr, flush=True)


#: Samples (duration / dt) a case study runs at most: 100 times the default run (the active
#: corners' stepping is per sample; 1e6 samples had run for minutes without a word).
MAX_SAMPLES = 200_000


def check_config(config: CaseStudyConfig) -> list[str]:
    """Every problem with the settings, found before any work (empty list: all good).

    speed > 0 [m/s], duration >= 2 s (the PSD at 1 Hz needs two periods), 0 < dt < 0.05 s
    (Table 3 reads the PSD at 10 Hz: sample rate above 20 Hz, and Table 3's Welch grid, of
    :func:`table3_segment`, reaching 10 Hz) and fine enough for the speed
    (:func:`ridecast.road.wheels.coarse_time_step`, as ``rig`` and ``simulate`` check: at 40
    m/s the road was aliased without a word), at most :data:`MAX_SAMPLES` samples,
    0 <= noise <= 1 (relative RMS: more noise than signal is no rig record; 1e6 had ended
    in an "identified spring < 0" message about rig.toml); all finite.
    """

    def finite(value: Any) -> bool:
        return isinstance(value, int | float) and not isinstance(value, bool) and np.isfinite(value)

    problems = []
    if not (finite(config.speed) and config.speed > 0):
        problems.append(f"speed = {config.speed!r}: must be a finite number > 0 [m/s]")
    if not (finite(config.duration) and config.duration >= 2.0):
        problems.append(
            f"duration = {config.duration!r}: must be a finite number >= 2 s (PSD at 1 Hz)"
        )
    if not (finite(config.dt) and 0 < config.dt < 0.05):
        problems.append(
            f"dt = {config.dt!r}: must be a finite number in (0, 0.05) s (Table 3 reads the "
            "PSD at 10 Hz: sample rate above 20 Hz)"
        )
    if not problems:
        from ridecast.road.wheels import sample_count

        # Table 3's own Welch grid: an odd segment stops short of fs / 2 (41 samples of
        # 0.049 s reach 9.96 Hz, and the table failed after the whole run).
        samples = sample_count(config.duration, config.dt)
        segment = table3_segment(1.0 / config.dt, samples)
        top = (segment // 2) / (segment * config.dt)
        if top < 10.0:
            problems.append(
                f"dt = {config.dt!r}: Table 3's Welch PSD ({segment} samples, "
                f"{TABLE3_SEGMENT:g} s segments) reaches only {top:.4g} Hz, not 10 Hz; give a "
                "smaller dt (--dt), e.g. 0.04 s"
            )
    if not problems:  # the check of ridecast rig and simulate, at the case study's dt
        from ridecast.road.wheels import coarse_time_step, largest_time_step

        coarse = coarse_time_step(config.dt, config.speed)
        if coarse is not None:
            problems.append(
                f"speed = {config.speed!r}: {coarse}; give dt <= "
                f"{largest_time_step(config.speed):.3g} s (--dt)"
            )
    if not problems and config.duration / config.dt > MAX_SAMPLES:
        problems.append(
            f"duration / dt = {config.duration:g} s / {config.dt:g} s = "
            f"{config.duration / config.dt:.3g} samples: at most {MAX_SAMPLES:g} (e.g. "
            f"{MAX_SAMPLES * CaseStudyConfig.dt:g} s at the default dt); shorten --duration "
            "or lengthen --dt"
        )
    from ridecast.rig import MAX_NOISE

    if not (finite(config.noise) and 0 <= config.noise <= MAX_NOISE):
        problems.append(
            f"noise = {config.noise!r}: must be a finite number in [0, {MAX_NOISE:g}] (relative "
            "RMS of each rig channel)"
        )
    for name in ("seed", "noise_seed"):
        value = getattr(config, name)
        if not (isinstance(value, int) and not isinstance(value, bool) and value >= 0):
            problems.append(f"{name} = {value!r}: must be an integer >= 0")
    from ridecast.road.spectrum import check_road_class

    for name in ("road_class", "lateral_class"):  # None had run as "class None" roughness
        try:
            check_road_class(getattr(config, name), name)
        except InputError as error:
            problems.append(str(error))
    return problems


def run_case_study(
    config: CaseStudyConfig | None = None, progress: Callable[[str], Any] | None = None
) -> CaseStudy:
    """Run the case study (module docstring); ``progress`` gets one message per step."""
    from ridecast import control, decouple, metrics, rig
    from ridecast import forecast as fc
    from ridecast.models import full_car
    from ridecast.road import road_wheel_inputs
    from ridecast.vehicle import load_vehicle

    config = config or CaseStudyConfig()
    say = progress or _quiet
    problems = check_config(config)
    if problems:
        raise InputError(problems)
    from ridecast.road.spectrum import check_road_class

    config = dataclasses.replace(  # "c" is class C, and the report says so
        config,
        road_class=check_road_class(config.road_class),
        lateral_class=check_road_class(config.lateral_class),
    )
    vehicle = load_vehicle(config.vehicle)
    law = control.parse_controller(config.controller)
    if isinstance(law, control.Passive):  # the "active" car would be the passive one again
        raise InputError(
            f"controller = {config.controller!r}: the case study sets an active car beside the "
            "passive one; give a control law (e.g. skyhook:c_sky=3000,f_max=2000,f_min=200)"
        )
    if not law.local:
        # The rig had run a quarter-car LQR at each corner and the direct full car one LQR of
        # the whole car: the forecast errors compared two differently controlled cars.
        raise InputError(
            f"controller = {config.controller!r}: {law.spec_name} is a whole-vehicle law; the "
            "rig would run a quarter-car design at each corner and the full car one design of "
            "the whole car, two different controllers, so the forecast errors would compare "
            "different cars; give a corner law (skyhook, groundhook, hybrid, semi_skyhook, "
            "continuous_skyhook)"
        )
    say(
        f"road: ISO 8608 class {config.road_class} vertical, class {config.lateral_class} "
        f"lateral, seed {config.seed}, {config.speed:g} m/s, {config.duration:g} s"
    )
    inputs = road_wheel_inputs(
        vehicle,
        config.speed,
        config.duration,
        road=f"iso8608:{config.road_class}",
        seed=config.seed,
        dt=config.dt,
        lateral_class=config.lateral_class,
    )
    controllers = {"passive": None, "active": law}
    model8 = full_car(vehicle, seat=vehicle.seat is not None)
    model14 = full_car(vehicle, seat=vehicle.seat is not None, lateral=True)
    full, full14, rigs, quarter_cars, forecasts, errors = {}, {}, {}, {}, {}, {}
    for name, controller in controllers.items():
        say(
            f"{name}: full vehicle ({model8.name}, {model14.name}) and virtual rig (four "
            "quarter cars)"
        )
        # Tables 1, 2 and 4 compare the quarter cars' physics with the full car's: the
        # noise-free response; the noise belongs to the records the forecasts read.
        quarter_cars[name], extra = rig.virtual_rig_from_inputs(
            vehicle,
            inputs,
            controller=controller,
            description=f"case study, {name}",
            extra_models={"full8": model8, "full14": model14},
            lateral=inputs.lateral,
            lateral_velocity=inputs.lateral_velocity,
        )
        full[name], full14[name] = extra["full8"], extra["full14"]
        rigs[name] = quarter_cars[name]
        if config.noise > 0:
            rigs[name] = rig.add_measurement_noise(rigs[name], config.noise, config.noise_seed)
        say(f"{name}: forecasts ({', '.join(FORECAST_METHODS)}) and their errors")
        # The assembly forecast is given no control law: for active corners it replays the
        # rig's actuator force open loop, what a rig record alone allows. (Given the law,
        # `ridecast forecast --controller` closes the loop on the assembled car.)
        forecasts[name] = {
            method: fc.forecast(rigs[name], vehicle, method) for method in FORECAST_METHODS
        }
        errors[name] = {
            method: fc.channel_errors(result.channels, full[name])
            for method, result in forecasts[name].items()
        }
    say("tables and errata")
    report = decouple.decoupling_report(vehicle)
    tables = _tables(vehicle, full, quarter_cars, 1.0 / config.dt)
    tables["lateral"] = {
        name: {
            "lateral_acc_rms": float(metrics.rms(full14[name]["lateral_acc"])),
            "yaw_acc_rms": float(metrics.rms(full14[name]["yaw_acc"])),
            "heave_acc_rms_full14": float(metrics.rms(full14[name]["heave_acc"])),
            "heave_acc_rms_full8": float(metrics.rms(full[name]["heave_acc"])),
            "roll_acc_rms_full14": float(metrics.rms(full14[name]["roll_acc"])),
            "roll_acc_rms_full8": float(metrics.rms(full[name]["roll_acc"])),
        }
        for name in CONFIGURATIONS
    }
    errata = _errata(vehicle, report, forecasts, tables["table4"]["frequency_hz"])
    if not _law_acted(full["active"], quarter_cars):
        errata.append(  # e.g. at 0.5 m/s the skyhook force stays inside its 200 N dead band
            f"The active law ({law.describe()}) never acted on this road: its actuator force is 0 "
            "throughout, on the full car and on every rig corner (inside its dead band?), so "
            "the active car is the passive one and its tables and forecast errors are the "
            "passive ones."
        )
    finding = _sliding_finding(law)
    if finding:
        errata.append(finding)
    return CaseStudy(
        config=config,
        vehicle=vehicle,
        inputs=inputs,
        full=full,
        full14=full14,
        rigs=rigs,
        quarter_cars=quarter_cars,
        forecasts=forecasts,
        errors=errors,
        tables=tables,
        errata=errata,
        decoupling=report.to_dict(),
    )


# --------------------------------------------------------------------------------------------
# Tables


def _paper_order() -> list[tuple[int, str]]:
    return sorted(((i, c) for c, i in PAPER_CORNER_INDEX.items()), key=lambda item: item[0])


def _stats(values: np.ndarray) -> dict[str, float]:
    return {"max": float(np.max(np.abs(values))), "std": float(np.std(values))}


def _tables(vehicle: Any, full: dict, quarter_cars: dict, fs: float) -> dict[str, Any]:
    from ridecast import metrics, modal
    from ridecast.models import full_car, quarter_car

    tables: dict[str, Any] = {}
    # Table 2 (and 1): max |a| and std of the sprung acceleration, after (quarter car) and
    # before (the full car's corner) decoupling.
    table2 = {}
    for configuration in CONFIGURATIONS:
        rows = []
        for number, corner in _paper_order():
            after = _stats(quarter_cars[configuration].corners[corner].sprung_acc)
            before = _stats(full[configuration][f"{corner}_body_acc"])
            paper = PAPER_TABLE_2[number]
            rows.append(
                {
                    "suspension": number,
                    "corner": corner,
                    **{
                        f"{stat}_{when}": value
                        for when, values in (("after", after), ("before", before))
                        for stat, value in values.items()
                    },
                    "max_difference_percent": 100 * (after["max"] - before["max"]) / after["max"],
                    "std_difference_percent": 100 * (after["std"] - before["std"]) / after["std"],
                    "paper_max_after": paper["max"][0],
                    "paper_max_before": paper["max"][1],
                    "paper_std_after": paper["std"][0],
                    "paper_std_before": paper["std"][1],
                    "paper_max_difference_percent": 100
                    * (paper["max"][0] - paper["max"][1])
                    / paper["max"][0],
                    "paper_std_difference_percent": 100
                    * (paper["std"][0] - paper["std"][1])
                    / paper["std"][0],
                }
            )
        table2[configuration] = rows
    tables["table2"] = table2
    table1 = []
    for number in (1, 2):
        row = next(r for r in table2["active"] if r["suspension"] == number)
        paper = PAPER_TABLE_1[number]
        passive = next(r for r in table2["passive"] if r["suspension"] == number)
        table1.append(
            {
                "suspension": number,
                "corner": row["corner"],
                "max_active": row["max_after"],
                "max_passive": passive["max_after"],
                "std_active": row["std_after"],
                "std_passive": passive["std_after"],
                "active_vs_passive_max_percent": 100
                * (row["max_after"] - passive["max_after"])
                / passive["max_after"],
                "active_vs_passive_std_percent": 100
                * (row["std_after"] - passive["std_after"])
                / passive["std_after"],
                "paper_max": paper["max"]["paper"],
                "paper_max_ref2": paper["max"]["ref2"],
                "paper_std": paper["std"]["paper"],
                "paper_std_ref2": paper["std"]["ref2"],
            }
        )
    tables["table1"] = table1
    # Table 3: driver (seat) PSD at 1..10 Hz, Welch segments of TABLE3_SEGMENT seconds.
    if vehicle.seat is not None:
        table3 = {}
        for configuration in CONFIGURATIONS:
            seat = full[configuration]["seat_acc"]
            segment = table3_segment(fs, seat.size)
            frequency, values = metrics.band_psd_table(seat, fs, nperseg=segment)
            table3[configuration] = dict(zip(frequency.tolist(), values.tolist(), strict=True))
        table3["paper"] = dict(zip([float(f) for f in range(1, 11)], PAPER_TABLE_3, strict=True))
        tables["table3"] = table3
    # Table 4: undamped natural frequencies (of the normal modes the damped modes pair with)
    # and the PSD there. The full car's three channels (vertical, pitch, roll) are all read
    # at its heave mode, as the paper's single full-car column (1.2 Hz) is, not at the pitch
    # and roll modes; each quarter car at its own mode. The keys say so.
    body_modes = body_mode_frequencies(
        modal.modes(full_car(vehicle, seat=vehicle.seat is not None))
    )
    quarter = {}
    for axle, corner in TABLE4_QUARTER_CORNERS.items():
        modes = modal.modes(quarter_car(vehicle, corner))
        quarter[axle] = min(m.undamped_frequency_hz for m in modes if m.undamped_frequency_hz)
    table4: dict[str, Any] = {
        "frequency_hz": {
            "full_heave_mode": body_modes.get("heave"),
            "full_pitch_mode": body_modes.get("pitch"),
            "full_roll_mode": body_modes.get("roll"),
            "front_quarter": quarter["front"],
            "rear_quarter": quarter["rear"],
        },
        "psd_read_at_hz": {
            "full": body_modes["heave"],
            "front_quarter": quarter["front"],
            "rear_quarter": quarter["rear"],
        },
        "quarter_corners": dict(TABLE4_QUARTER_CORNERS),
        "paper": PAPER_TABLE_4,
    }

    def spectrum(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return metrics.psd(values, fs, nperseg=min(round(TABLE4_SEGMENT * fs), values.size))

    for configuration in CONFIGURATIONS:
        f_full = body_modes["heave"]
        entry = {}
        for label, channel in (
            ("vertical", "heave_acc"),
            ("pitch", "pitch_acc"),
            ("roll", "roll_acc"),
        ):
            f, p = spectrum(full[configuration][channel])
            entry[f"full_{label}_at_heave_mode"] = float(metrics.psd_at(f, p, [f_full])[0])
        for axle, corner in TABLE4_QUARTER_CORNERS.items():
            f, p = spectrum(quarter_cars[configuration].corners[corner].sprung_acc)
            entry[f"{axle}_quarter_vertical"] = float(metrics.psd_at(f, p, [quarter[axle]])[0])
        table4[configuration] = entry
    tables["table4"] = table4
    return tables


def _law_acted(full_active: dict[str, np.ndarray], quarter_cars: dict[str, Any]) -> bool:
    """Whether the active law exerted any force: on the full car (its actuator forces) or on
    a rig corner (the active quarter car's response differs from the passive one's by more
    than 1e-6 of its peak: the stepper and the exact route differ by up to 4e-9 where the
    law never acts, wu2020 and mpe2023, 10 and 100 s; at 1.5 m/s only the front quarter
    cars crossed the 200 N dead band, the full car never did, and their responses differed
    by 8 % and 100 % of the peak)."""
    forces = [v for c, v in full_active.items() if c.endswith("_actuator_force")]
    if any(np.any(force) for force in forces):
        return True
    for corner, active in quarter_cars["active"].corners.items():
        passive = quarter_cars["passive"].corners[corner].sprung_acc
        peak = float(np.max(np.abs(passive)))
        if np.max(np.abs(active.sprung_acc - passive)) > 1e-6 * peak:
            return True
    return False


def planar_model(vehicle: Any) -> str:
    """The direct full car's name: 8-DOF with a seat, 7-DOF without."""
    return "8-DOF" if vehicle.seat is not None else "7-DOF"


def body_mode_frequencies(modes: list[Any]) -> dict[str, float]:
    """Undamped frequency [Hz] of the body's heave, pitch and roll modes: each DOF gets the
    mode with the largest share of it in its kinetic energy (``Mode.energy_share``), one
    mode per DOF, the largest shares first. By the dominant DOF alone a stiffer-sprung
    wu2020 (24 / 20 kN/m) had two "pitch" modes and no heave mode (case-study ended in a
    KeyError)."""
    candidates = sorted(
        (
            (m.energy_share.get(dof, 0.0), dof, index)
            for index, m in enumerate(modes)
            if m.undamped_frequency_hz
            for dof in ("heave", "pitch", "roll")
        ),
        reverse=True,
    )
    frequencies: dict[str, float] = {}
    taken: set[int] = set()
    for share, dof, index in candidates:
        if share > 0.0 and dof not in frequencies and index not in taken:
            frequencies[dof] = modes[index].undamped_frequency_hz
            taken.add(index)
    return frequencies


def is_wu2020(vehicle: Any) -> bool:
    """Whether ``vehicle`` is the ``wu2020`` preset's car (body, corners and seat; any name):
    what README erratum 9 compares with the paper. By name alone, a copy of the preset file
    with other corners (``ridecast vehicles wu2020 > my.toml``, edited) had been given the
    preset's findings."""
    from ridecast.vehicle import load_vehicle

    preset = load_vehicle("wu2020")
    return (vehicle.body, vehicle.corners, vehicle.seat) == (
        preset.body,
        preset.corners,
        preset.seat,
    )


def _frequency_agreement(frequency_hz: dict[str, float | None], wu2020: bool = True) -> str:
    """Whether the full car's heave mode agrees with the paper's "first natural frequency" of
    1.2 Hz (given to 0.1 Hz: within 0.05 Hz), said with the numbers, with the lowest body
    mode when it is another (the paper's "first" then is not ours), and whether the quarter
    cars' frequencies agree (``wu2020``, the preset's car: its springs are chosen to give
    them, no test of the car)."""
    heave = frequency_hz["full_heave_mode"]
    paper = PAPER_TABLE_4["frequency_hz"]
    if heave is None:
        return "the full car has no heave mode to compare with the paper's 1.2 Hz"
    verdict = "agrees" if abs(heave - paper["full"]) <= 0.05 else "does not agree"
    text = f"the full car's heave mode {verdict} ({heave:.2f} / {paper['full']:g} Hz)"
    modes = {
        name: frequency_hz[f"full_{name}_mode"]
        for name in ("heave", "pitch", "roll")
        if frequency_hz.get(f"full_{name}_mode") is not None
    }
    lowest = min(modes, key=modes.__getitem__)
    if lowest != "heave":
        text += (
            f", but it is not the first: {lowest} is, at {modes[lowest]:.2f} Hz (the paper "
            'says "first natural frequency")'
        )
    quarters = (frequency_hz["front_quarter"], frequency_hz["rear_quarter"])
    papers = (paper["front_quarter"], paper["rear_quarter"])
    pairs = f"{quarters[0]:.2f} / {quarters[1]:.2f} Hz"
    if all(abs(ours - theirs) <= 0.05 for ours, theirs in zip(quarters, papers, strict=True)):
        chosen = " (the wu2020 preset's springs are chosen to give them)" if wu2020 else ""
        return f"{text}; the quarter cars' {pairs} agree with 1.3 / 1.1{chosen}"
    return f"{text}; the quarter cars' {pairs} do not agree with 1.3 / 1.1"


def paper_tables_disagreement() -> str:
    """The paper's Table 1 ("this paper") against its Table 2 ("after decoupling") for
    suspensions No. 1 and 2, one quantity with two values [m/s^2], as text."""
    return "; ".join(
        f"No. {n}: max {PAPER_TABLE_1[n]['max']['paper']:g} against "
        f"{PAPER_TABLE_2[n]['max'][0]:g}, std {PAPER_TABLE_1[n]['std']['paper']:g} against "
        f"{PAPER_TABLE_2[n]['std'][0]:g}"
        for n in (1, 2)
    )


def _sliding_finding(law: Any) -> str | None:
    """The finding for an on/off damper without a valve lag (:func:`control.ideal_on_off`):
    its body accelerations' waveforms, and so the forecasts' errors on them, depend on the
    step; the rest of those errors, and a valve lag's cost, said beside it."""
    from ridecast.control import ideal_on_off

    if not ideal_on_off(law):
        return None
    return (
        f"The active law ({law.describe()}) switches its damper without a valve lag: it slides "
        "on v_b = 0, and the stepper's samples read the damper on either side of the switch, "
        "so the waveforms of the body accelerations move with the integration step and with "
        "any change of the car (measured on wu2020 on the default road: heave_acc by 13 % "
        "from 20 to 40 RK4 steps per sample, by 12-15 % for a 1e-5 change of one tyre's "
        "stiffness; the RMS values by 1-2 %, travel and seat acceleration within 1 %). That "
        "floors the active body-acceleration errors (13 % with the loop closed on the law); "
        "the rest is the open-loop replay of the rig's damper force (with a 5 ms valve lag "
        "heave_acc is still 35 % off, and seat_acc, which the sliding leaves alone, is off "
        "here too). A "
        "valve lag removes the step dependence but is another damper (time_constant=0.005: "
        "heave_acc RMS 0.854 against 0.716 m/s^2, the passive car's 0.809; "
        "ridecast.control.ideal_on_off)."
    )


def _errata(
    vehicle: Any, report: Any, forecasts: dict, frequency_hz: dict[str, float | None]
) -> list[str]:
    errata = list(report.warnings)
    preset = is_wu2020(vehicle)
    heights = sorted({c.roll_center_height for c in vehicle.corners.values()})
    inertia = report.decoupled_inertia["roll"], report.decoupled_inertia_textbook["roll"]
    seat_use = (
        "the seat point's own displacement is used"
        if vehicle.seat is not None
        else f"{vehicle.name} has no seat, so no seat point is used"
    )
    levels = (
        "the acceleration levels and several differences and orderings do not (README "
        "erratum 9, for the wu2020 car)"
        if preset
        else "README erratum 9 compares the wu2020 car's levels, differences and orderings "
        "with the paper's"
    )
    errata += [
        "Eq. 10, z_cp = -z_c + l_4 theta + l_3 phi, is the negative of the seat point's "
        f"displacement; {seat_use} (README erratum 3).",
        "Eqs. 11-14 move a corner sideways by l_1 phi or l_2 phi under roll, and Eq. 4 lacks the "
        "lateral forces' roll moment: a roll moves a point by its height, so the 14-DOF car "
        f"uses the CG height ({vehicle.body.cg_height:g} m) and roll-centre heights "
        f"({' / '.join(f'{h:g}' for h in heights)} m) of the vehicle file, as the paper gives "
        "none (README erratum 4).",
        f"Eq. 22's F^hh = F - m z''/2 makes the decoupled roll inertia I_x - m l_1 l_2 / 2 = "
        f"{inertia[0]:.6g} kg m^2; the textbook decoupling condition (dynamic index 1) takes "
        f"I_x - m l_1 l_2 = {inertia[1]:.6g} kg m^2; both are reported (README erratum 6).",
        'The paper\'s Table 1 ("this paper") and Table 2 ("after decoupling") give one '
        f"quantity for suspensions No. 1 and 2 and differ: {paper_tables_disagreement()} m/s^2.",
        "The Appendix's lambda coefficients carry typos; they are the closed-form solution of "
        "Eqs. 1-5 for the corner forces and F_p, which is solved numerically instead (README "
        "erratum 7).",
        "Eq. 45 and Eq. 46 both read y''_c; Eq. 45 is the vertical one, z''_c from z_e1..z_e4 "
        "(README erratum 2).",
        "Eq. 48 as printed is left minus right, (z_e2 - z_e1) with corner 1 on the right: the "
        "ISO roll (left up), the opposite of the paper's own roll sign (right side up, Eq. 6); "
        "the fitted sigma_4 absorbs the sign.",
        "Eqs. 45-49 are undefined in t_s (taken as the sample interval; the fitted sigma_j "
        "absorb any constant) and make body accelerations proportional to road displacements, "
        "which no dynamic system does: the fitted pre-estimates miss the measured quarter-car "
        "accelerations by {:.0f} % (relative RMS, passive).".format(
            100 * forecasts["passive"]["paper"].details["fit_relative_rms"]
        ),
        "With vertical forces only (gamma_i = 0) Eqs. 1-5 cannot give the four corner forces "
        "and F_p (statically indeterminate, README erratum 8): the forecast takes the rig's "
        "measured corner forces.",
        "The paper gives no corner, seat or tyre values, no speed, road realisation or control "
        "law: its tables are reproduced in form only; "
        f"{_frequency_agreement(frequency_hz, preset)}; "
        f"{levels}.",
    ]
    paper = forecasts["passive"]["paper"].channels["pitch_acc"]
    naive = forecasts["passive"]["naive"].channels["pitch_acc"]
    if np.allclose(paper, naive, rtol=1e-9, atol=1e-12 * float(np.max(np.abs(naive)))):
        errata.append(
            "The paper's corrected pitch is the naive split's pitch, identically: with the "
            "lever-rule corner masses and l_1 = l_2 both are (rear axle mean - front axle mean) "
            "/ wheelbase of the measured accelerations, so their pitch errors are equal; the "
            "methods differ in heave and roll only."
        )
    return errata


# --------------------------------------------------------------------------------------------
# Text output


def forecast_warnings(study: CaseStudy) -> list[str]:
    """What the forecasts warned of (their ``details["warnings"]``: the records' checks and
    the assembly's fits, e.g. a record too short to identify the tyres, which the assembly
    then takes from the vehicle file), each once, prefixed with the rig ("passive rig:
    ..."): what ``ridecast forecast`` says on stderr, which the case study had kept to its
    JSON."""
    out: list[str] = []
    for name, results in study.forecasts.items():
        for result in results.values():
            for text in result.details.get("warnings", []):
                line = f"{name} rig: {text}"
                if line not in out:  # the records' checks come with every method
                    out.append(line)
    return out


def format_tables(study: CaseStudy) -> str:
    """The tables, errata and forecast errors as plain text (what the CLI prints)."""
    t = study.tables
    lines = [
        f"Case study of Wu, Zuo & Wang (2020): {study.vehicle.name}, ISO 8608 class "
        f"{study.config.road_class} (vertical) / {study.config.lateral_class} (lateral), "
        f"{study.config.speed:g} m/s, {study.config.duration:g} s, seed {study.config.seed}; "
        f"active = {study.config.controller}"
        + (
            f"; rig noise {study.config.noise:g} x RMS (the forecasts read the noisy records, "
            "Tables 1, 2 and 4 the noise-free response)"
            if study.config.noise > 0
            else ""
        ),
        "",
        "Table 1 - quarter suspensions No. 1 and 2 (after decoupling), sprung acceleration "
        f"[m/s^2]; {STATISTICS}",
        f"  {'No.':<4}{'corner':<12}{'max pas':>9}{'max act':>9}{'paper':>8}{'Ref.2':>7}"
        f"{'std pas':>9}{'std act':>9}{'paper':>8}{'Ref.2':>7}",
    ]
    for r in t["table1"]:
        lines.append(
            f"  {r['suspension']:<4}{r['corner']:<12}{r['max_passive']:>9.3f}"
            f"{r['max_active']:>9.3f}{r['paper_max']:>8.2f}{r['paper_max_ref2']:>7.2f}"
            f"{r['std_passive']:>9.3f}{r['std_active']:>9.3f}{r['paper_std']:>8.2f}"
            f"{r['paper_std_ref2']:>7.2f}"
        )
    lines += [
        f"  ({REF2_NOTE})",
        "",
        "Table 2 - sprung acceleration after (independent quarter car) and before (corner of "
        f"the full car) decoupling [m/s^2]; {STATISTICS}; difference = (after - before) / after",
    ]
    for configuration in CONFIGURATIONS:
        lines.append(f"  {configuration}:")
        lines.append(
            f"    {'No.':<4}{'corner':<12}{'max after':>10}{'before':>8}{'diff':>8}"
            f"{'paper':>8}{'std after':>10}{'before':>8}{'diff':>8}{'paper':>8}"
        )
        for r in t["table2"][configuration]:
            lines.append(
                f"    {r['suspension']:<4}{r['corner']:<12}{r['max_after']:>10.3f}"
                f"{r['max_before']:>8.3f}{r['max_difference_percent']:>7.1f}%"
                f"{r['paper_max_difference_percent']:>7.1f}%{r['std_after']:>10.3f}"
                f"{r['std_before']:>8.3f}{r['std_difference_percent']:>7.1f}%"
                f"{r['paper_std_difference_percent']:>7.1f}%"
            )
    if "table3" in t:
        lines += ["", "Table 3 - driver (seat) acceleration PSD [(m/s^2)^2/Hz] (Welch: see below)"]
        lines.append("  " + f"{'':<9}" + "".join(f"{f:>9.0f}Hz" for f in range(1, 11)))
        for key in (*CONFIGURATIONS, "paper"):
            values = t["table3"][key]
            lines.append(
                "  " + f"{key:<9}" + "".join(f"{values[float(f)]:>11.3g}" for f in range(1, 11))
            )
    else:
        lines += ["", no_table_3(study.vehicle)]
    f4 = t["table4"]["frequency_hz"]
    lines += [
        "",
        "Table 4 - undamped natural frequencies [Hz] and PSD there [(m/s^2)^2/Hz, (rad/s^2)^2/Hz]",
        f"  full car body modes: heave {f4['full_heave_mode']:.3f}, pitch "
        f"{f4['full_pitch_mode']:.3f}, roll {f4['full_roll_mode']:.3f} Hz (paper: first "
        "1.2 Hz); quarter cars: front "
        f"{f4['front_quarter']:.3f} Hz (paper 1.3), rear {f4['rear_quarter']:.3f} Hz (paper 1.1), "
        f"of the {' and '.join(TABLE4_QUARTER_CORNERS.values())} corners",
        f"  PSD of the full car, all three channels read at its heave mode "
        f"{f4['full_heave_mode']:.3f} Hz (the paper's one column, 1.2 Hz; not at the pitch or "
        "roll mode); of each quarter car at its own mode",
    ]
    p4 = PAPER_TABLE_4
    for configuration in CONFIGURATIONS:
        e = t["table4"][configuration]
        lines.append(
            f"  {configuration:<8} full @ {f4['full_heave_mode']:.3f} Hz: vertical "
            f"{e['full_vertical_at_heave_mode']:.3g}, pitch {e['full_pitch_at_heave_mode']:.3g}, "
            f"roll {e['full_roll_at_heave_mode']:.3g}; front quarter @ "
            f"{f4['front_quarter']:.3f} Hz {e['front_quarter_vertical']:.3g}, rear quarter @ "
            f"{f4['rear_quarter']:.3f} Hz {e['rear_quarter_vertical']:.3g}"
        )
    lines.append(
        f"  paper    full @ 1.2 Hz: vertical {p4['vertical']['full']}, pitch "
        f"{p4['pitch']['full']}, roll {p4['roll']['full']}; front quarter @ 1.3 Hz "
        f"{p4['vertical']['front_quarter']}, rear quarter @ 1.1 Hz "
        f"{p4['vertical']['rear_quarter']}"
    )
    lines += [f"  {psd_note(study)}", f"  {PAPER_UNITS_NOTE}"]
    lines += ["", "14-DOF car with the lateral input: RMS [m/s^2, rad/s^2]"]
    planar = planar_model(study.vehicle)
    for configuration in CONFIGURATIONS:
        e = t["lateral"][configuration]
        lines.append(
            f"  {configuration:<8} lateral {e['lateral_acc_rms']:.4g}, yaw {e['yaw_acc_rms']:.4g}; "
            f"heave {e['heave_acc_rms_full14']:.4g} ({planar} {e['heave_acc_rms_full8']:.4g}), "
            f"roll {e['roll_acc_rms_full14']:.4g} ({planar} {e['roll_acc_rms_full8']:.4g})"
        )
    lines += [
        "",
        f"Forecast errors against the direct full-vehicle simulation ({FORECAST_ERROR}, %); "
        "active: the assembly replays the rig's actuator force open loop (control law not "
        "given)",
    ]
    for configuration in CONFIGURATIONS:
        lines.append(f"  {configuration}:")
        lines.append(
            f"    {'method':<11}" + "".join(f"{c.replace('_acc', ''):>20}" for c in ERROR_CHANNELS)
        )
        for method, channels in study.errors[configuration].items():
            cells = "".join(
                f"{100 * channels[c]['relative_rms_error']:>19.1f}%"
                if c in channels and channels[c]["relative_rms_error"] is not None
                else f"{'-':>20}"
                for c in ERROR_CHANNELS
            )
            lines.append(f"    {method:<11}{cells}")
    lines += ["", "Errata and findings"]
    lines += [f"  - {item}" for item in study.errata]
    lines += ["", "Decoupling verdict"]
    lines += [f"  - {item}" for item in study.decoupling["verdict"]]
    return "\n".join(lines)


def output_problems(directory: str | Path) -> list[str]:
    """What in ``directory`` would stop :func:`write_outputs` (empty: nothing): a folder where
    it writes a file (a figure, ``report.html``, ``case_study.json``), a file where it writes
    a rig directory. Checked before the run, which they had failed only after."""
    from ridecast.report import FIGURES

    directory = Path(directory)
    problems = [
        f"--out {str(directory)!r}: {name} is a folder; the case study writes that file"
        for name in (*FIGURES, "report.html", "case_study.json")
        if (directory / name).is_dir()
    ]
    problems += [
        f"--out {str(directory)!r}: rig_{name} is a file; the case study writes that rig directory"
        for name in CONFIGURATIONS
        if (directory / f"rig_{name}").exists() and not (directory / f"rig_{name}").is_dir()
    ]
    return problems


def write_outputs(study: CaseStudy, directory: str | Path) -> dict[str, str]:
    """Write the figures (PNG), ``report.html``, ``case_study.json`` and the rig directories.

    Returns a dict of what was written (name -> path).
    """
    import json

    from ridecast import report, rig

    directory = prepare_directory(directory)
    written = report.write_report(study, directory)
    for configuration in CONFIGURATIONS:
        path = rig.write_rig(study.rigs[configuration], directory / f"rig_{configuration}")
        written[f"rig_{configuration}"] = str(path)
    summary = directory / "case_study.json"
    summary.write_text(json.dumps(study.to_dict(), indent=2), encoding="utf-8")
    written["json"] = str(summary)
    return written
