"""Quarter-car rig records: the virtual rig's physics, the file format and its validation."""

from __future__ import annotations

import argparse
import re
import shutil

import numpy as np
import pytest

from ridecast import rig
from ridecast.errors import InputError
from ridecast.models import corner_masses
from ridecast.road import road_wheel_inputs
from ridecast.vehicle import CORNERS, load_vehicle

GRAVITY = 9.80665


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle("wu2020")


@pytest.fixture(scope="module")
def records(vehicle):
    inputs = road_wheel_inputs(vehicle, 20.0, 4.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=7)
    return rig.virtual_rig_from_inputs(vehicle, inputs, description="test")


@pytest.fixture
def rig_dir(records, tmp_path):
    return rig.write_rig(records, tmp_path / "rig")


def quarter_car_frf(m_s, m_u, k, c, k_t, omega):
    """Sprung-mass displacement per unit road displacement of the 2-DOF quarter car,
    written out by hand (independent of the assembler):
    m_s x_s'' = -k (x_s - x_u) - c (x_s' - x_u'),
    m_u x_u'' = k (x_s - x_u) + c (x_s' - x_u') - k_t (x_u - u)."""
    s = 1j * omega
    z = k + c * s
    a = np.array([[m_s * s**2 + z, -z], [-z, m_u * s**2 + z + k_t]])
    return np.linalg.solve(a, np.array([0.0, k_t]))[0]


def test_virtual_rig_matches_hand_written_quarter_car(vehicle):
    # Sine road at 1.5 Hz: after the transient has decayed (30 % damping at 1.3 Hz: e-folding
    # time ~0.4 s; we skip 7 s), the sprung acceleration amplitude is omega^2 |H| x amplitude.
    f, amplitude, dt = 1.5, 0.01, 0.005
    time = np.arange(0, 10, dt)
    omega = 2 * np.pi * f
    road = np.tile(amplitude * np.sin(omega * time), (4, 1))
    velocity = np.tile(amplitude * omega * np.cos(omega * time), (4, 1))
    records = rig.virtual_rig(vehicle, time, road, road_velocity_values=velocity)
    masses = corner_masses(vehicle)
    tail = time > 7.0
    basis = np.column_stack([np.sin(omega * time[tail]), np.cos(omega * time[tail])])
    for corner in ("front_left", "rear_right"):
        spec = vehicle.corners[corner]
        h = quarter_car_frf(
            masses[corner],
            spec.unsprung_mass,
            spec.spring_stiffness,
            spec.damping,
            spec.tire_stiffness,
            omega,
        )
        expected = omega**2 * abs(h) * amplitude
        coefficients, *_ = np.linalg.lstsq(
            basis, records.corners[corner].sprung_acc[tail], rcond=None
        )
        # The simulation holds the input linear between samples: the fundamental of that
        # interpolated sine is sinc^2(f dt) = 1 - (pi f dt)^2 / 3 = 1 - 1.9e-4 of the sine.
        assert np.hypot(*coefficients) == pytest.approx(expected, rel=5e-4)


def test_suspension_force_is_newtons_law(records, vehicle):
    # On a quarter car the suspension is the only dynamic force on the sprung mass: the
    # recorded force (m_s a_s) is the spring and damper's -k s - c s', s the travel, s' its
    # spline rate. (It had been checked against m_s a_s, its own formula: a sprung
    # acceleration 5 % off passed.) Tolerance: the spline rate's error (5e-5 at 10 Hz,
    # 0.5 % at 30 Hz, test_road_velocity_is_fourth_order_accurate), measured 4e-4 of the
    # peak force; 2e-3. The first and last samples are left out (the spline's end
    # conditions: 1.4 % there).
    from ridecast.road import spline_rate

    for corner in CORNERS:
        record, spec = records.corners[corner], vehicle.corners[corner]
        rate = spline_rate(records.time, record.travel)
        expected = -(spec.spring_stiffness * record.travel + spec.damping * rate)
        np.testing.assert_allclose(
            record.suspension_force[5:-5],
            expected[5:-5],
            rtol=0,
            atol=2e-3 * np.abs(expected).max(),
            err_msg=corner,
        )


def test_sprung_masses_are_the_lever_rule(records, vehicle):
    masses = corner_masses(vehicle)
    for corner in CORNERS:
        assert records.corners[corner].sprung_mass == pytest.approx(masses[corner], rel=1e-12)
    # Eqs. 25-28 with l_f = 1.1, l_r = 1.5: front 1182 * 1.5 / 2.6 / 2 = 340.96 kg.
    assert records.corners["front_left"].sprung_mass == pytest.approx(340.96, abs=0.005)


def test_round_trip(records, rig_dir):
    back = rig.read_rig(rig_dir)
    # 10 significant digits in the CSV.
    np.testing.assert_allclose(back.time, records.time, rtol=0, atol=1e-12)
    for corner in CORNERS:
        a, b = records.corners[corner], back.corners[corner]
        for name in ("road", "sprung_acc", "unsprung_acc", "travel", "suspension_force"):
            x, y = getattr(a, name), getattr(b, name)
            np.testing.assert_allclose(y, x, rtol=1e-9, atol=1e-9 * np.max(np.abs(x)))
        assert b.sprung_mass == a.sprung_mass
        assert b.unsprung_mass == a.unsprung_mass
        assert b.notes == a.notes
        assert b.active is False
    assert back.speed == 20.0
    assert back.sample_rate == pytest.approx(200.0, rel=1e-12)


def _front_left_in_g_and_mm(rig_dir):
    """The front_left record as read, and its file's header and table with sprung_acc in g
    and travel in mm (to be written back by the test)."""
    path = rig_dir / "front_left.csv"
    original = rig.read_rig(rig_dir).corners["front_left"]
    header = path.read_text().splitlines()[1].split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=2)
    table[:, header.index("sprung_acc")] /= GRAVITY
    table[:, header.index("travel")] *= 1e3
    return path, original, header, table


def _write_table(path, header, table):
    with open(path, "w") as handle:
        handle.write(",".join(header) + "\n")
        np.savetxt(handle, table, delimiter=",", fmt="%.12g")


def test_units_in_g_and_mm(rig_dir):
    path, original, header, table = _front_left_in_g_and_mm(rig_dir)
    _write_table(path, header, table)
    text = (rig_dir / "rig.toml").read_text()
    text = text.replace(
        '[corners.front_left.units]\ntime = "s"\nroad = "m"\nsprung_acc = "m/s^2"',
        '[corners.front_left.units]\ntime = "s"\nroad = "m"\nsprung_acc = "g"',
    ).replace('unsprung_acc = "m/s^2"\ntravel = "m"', 'unsprung_acc = "m/s^2"\ntravel = "mm"', 1)
    (rig_dir / "rig.toml").write_text(text)
    back = rig.read_rig(rig_dir).corners["front_left"]
    # the file's %.12g: 5e-12 relative
    np.testing.assert_allclose(back.sprung_acc, original.sprung_acc, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(back.travel, original.travel, rtol=1e-10, atol=1e-15)


def test_units_in_the_header(rig_dir):
    """A lab file names its columns' units in the header (``travel [mm]``): read as declared
    in rig.toml would be (the header had been refused, one "unknown column" per column);
    a unit not allowed, or one rig.toml contradicts, is an error naming the column."""
    path, original, header, table = _front_left_in_g_and_mm(rig_dir)
    named = [
        {"sprung_acc": "Sprung_Acc [g]", "travel": "travel (mm)", "time": "time [s]"}.get(c, c)
        for c in header
    ]

    text = (rig_dir / "rig.toml").read_text()
    start = text.index("[corners.front_left.units]")
    stop = text.index("[corners.front_right]")
    (rig_dir / "rig.toml").write_text(text[:start] + text[stop:])  # no units declared
    _write_table(path, named, table)
    back = rig.read_rig(rig_dir).corners["front_left"]
    # the file's %.12g: 5e-12 relative
    np.testing.assert_allclose(back.sprung_acc, original.sprung_acc, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(back.travel, original.travel, rtol=1e-10, atol=1e-15)
    _write_table(path, [c.replace("(mm)", "(inch)") for c in named], table)
    with pytest.raises(InputError, match=r"column 'travel \(inch\)': unit 'inch' must be 'm' or"):
        rig.read_rig(rig_dir)
    (rig_dir / "rig.toml").write_text(
        text[:start] + '[corners.front_left.units]\ntravel = "m"\n\n' + text[stop:]
    )
    _write_table(path, named, table)
    with pytest.raises(InputError, match=r"'travel \(mm\)' says 'mm', rig.toml declares travel"):
        rig.read_rig(rig_dir)


def test_noise_is_relative_rms_and_seeded(vehicle):
    inputs = road_wheel_inputs(vehicle, 20.0, 4.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=7)
    clean = rig.virtual_rig_from_inputs(vehicle, inputs)
    noisy = rig.virtual_rig_from_inputs(vehicle, inputs, noise=0.02, seed=5)
    again = rig.virtual_rig_from_inputs(vehicle, inputs, noise=0.02, seed=5)
    for corner in CORNERS:
        a, b = clean.corners[corner].sprung_acc, noisy.corners[corner].sprung_acc
        ratio = np.sqrt(np.mean((b - a) ** 2)) / np.sqrt(np.mean(a**2))
        # 801 samples: the sample RMS of Gaussian noise has relative spread 1/sqrt(2 n) = 2.5 %;
        # 10 % of 0.02 is four of those.
        assert ratio == pytest.approx(0.02, rel=0.1)
        np.testing.assert_array_equal(b, again.corners[corner].sprung_acc)
        np.testing.assert_array_equal(noisy.corners[corner].road, clean.corners[corner].road)
    # The same noise on records simulated once (the case study's noise-free tables and noisy
    # forecasts from one rig run; it had simulated the rig twice).
    added = rig.add_measurement_noise(clean, 0.02, 5)
    for corner in CORNERS:
        for name in rig.MEASURED_CHANNELS:
            np.testing.assert_array_equal(
                getattr(added.corners[corner], name), getattr(noisy.corners[corner], name)
            )
        assert added.corners[corner].notes == noisy.corners[corner].notes
        assert "Gaussian noise 0.02 x RMS per channel" in added.corners[corner].notes
        assert "noise-free" in clean.corners[corner].notes
    with pytest.raises(InputError, match="noise = -1"):
        rig.add_measurement_noise(clean, -1)
    # More noise than signal is no rig record (the case study's limit): refused by both.
    rig.add_measurement_noise(clean, rig.MAX_NOISE)
    with pytest.raises(InputError, match=r"noise = 2: must be a finite number in \[0, 1\]"):
        rig.add_measurement_noise(clean, 2)
    with pytest.raises(InputError, match=r"noise = 1\.5"):
        rig.virtual_rig_from_inputs(vehicle, inputs, noise=1.5)


def test_virtual_rig_names_inputs_it_cannot_take(vehicle):
    """Wheel inputs given for the time (a natural slip: the inputs hold it) had raised
    float()'s TypeError; text in the road had raised numpy's ValueError."""
    inputs = road_wheel_inputs(vehicle, 20.0, 1.0, dt=0.005, road="iso8608:C", seed=1)
    with pytest.raises(InputError, match=r"time: a WheelInputs, not an array; .*_from_inputs"):
        rig.virtual_rig(vehicle, inputs, inputs.vertical, speed=20.0)
    with pytest.raises(InputError, match=r"road = .*: must be wheel inputs \[m\], not text"):
        rig.virtual_rig(vehicle, inputs.time, [["0.0"] * inputs.time.size] * 4)


# ------------------------------------------------------------------------------- validation


def _edit_csv(path, line_number, column, value):
    """Replace one cell (1-based physical line) of a CSV file."""
    lines = path.read_text().splitlines()
    header = next(line for line in lines if not line.startswith("#")).split(",")
    cells = lines[line_number - 1].split(",")
    cells[header.index(column)] = value
    lines[line_number - 1] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")


def _problems(directory, **options):
    with pytest.raises(InputError) as info:
        rig.read_rig(directory, **options)
    return "\n".join(info.value.problems)


def test_nan_names_file_line_column(rig_dir):
    _edit_csv(rig_dir / "rear_left.csv", 10, "travel", "nan")
    text = _problems(rig_dir)
    assert "rear_left.csv line 10, column travel" in text and "not finite" in text


def test_a_semicolon_separated_corner_file_is_said_in_one_line(rig_dir):
    path = rig_dir / "rear_left.csv"
    path.write_text(path.read_text().replace(",", ";"))
    text = _problems(rig_dir)
    assert "rear_left.csv line" in text and "separated by semicolons, not commas" in text
    assert "missing" not in text  # not one line per column


def test_a_trailing_comma_is_read_as_road_files_read_it(rig_dir, records):
    # A spreadsheet's export with a trailing comma on every line had been refused as
    # "unknown column ''" (a road file takes it); an empty value under a column is a gap.
    path = rig_dir / "rear_left.csv"
    lines = path.read_text().splitlines()
    path.write_text("\r\n".join(line + "," for line in lines) + "\r\n")
    back = rig.read_rig(rig_dir).corners["rear_left"]
    np.testing.assert_allclose(back.travel, records.corners["rear_left"].travel, atol=1e-12)
    lines[5] = ",".join(lines[5].split(",")[:-1]) + ","  # suspension_force left empty
    path.write_text("\n".join(lines) + "\n")
    text = _problems(rig_dir)
    assert "rear_left.csv line 6, column suspension_force: '' is not a number" in text


def test_byte_order_mark_is_not_part_of_the_header(rig_dir, records):
    # Spreadsheets write UTF-8 with a BOM; "\ufefftime" must still be the time column.
    for path in (rig_dir / "rear_left.csv", rig_dir / "rig.toml"):
        path.write_text(path.read_text(encoding="utf-8"), encoding="utf-8-sig")
    back = rig.read_rig(rig_dir).corners["rear_left"]
    np.testing.assert_allclose(back.travel, records.corners["rear_left"].travel, rtol=1e-9)


def test_unreadable_file_is_an_input_error(rig_dir, monkeypatch):
    original = rig.Path.read_text

    def read_text(self, *args, **kwargs):
        if self.name == "front_right.csv":
            raise PermissionError(13, "Permission denied")
        return original(self, *args, **kwargs)

    monkeypatch.setattr(rig.Path, "read_text", read_text)
    assert _problems(rig_dir) == "front_right.csv: cannot read (Permission denied)"


def test_not_a_number(rig_dir):
    _edit_csv(rig_dir / "front_right.csv", 7, "sprung_acc", "1.2.3")
    assert "front_right.csv line 7, column sprung_acc: '1.2.3' is not a number" in _problems(
        rig_dir
    )


def test_duplicate_and_unsorted_time(rig_dir):
    lines = (rig_dir / "front_left.csv").read_text().splitlines()
    t_prev = lines[4].split(",")[0]
    _edit_csv(rig_dir / "front_left.csv", 6, "time", t_prev)  # line 6 repeats line 5's time
    text = _problems(rig_dir)
    assert "front_left.csv line 6, column time" in text and "duplicate" in text
    _edit_csv(rig_dir / "front_left.csv", 6, "time", "-1")
    assert "decreasing (unsorted)" in _problems(rig_dir)


def test_non_uniform_time_and_resample(rig_dir):
    path = rig_dir / "rear_right.csv"
    _edit_csv(path, 20, "time", "0.0865")  # the sample at 0.085 s moved by 0.3 dt
    text = _problems(rig_dir)
    assert "rear_right.csv, column time" in text and "uniform" in text and "resample" in text
    back = rig.read_rig(rig_dir, resample=True)
    assert back.time.size == 801  # 0 .. 4 s at the declared 200 Hz
    np.testing.assert_allclose(np.diff(back.time), 0.005, rtol=1e-9)


def test_resample_refuses_gaps_and_down_sampling(rig_dir):
    # resample is for jittery clocks: it linearly interpolated across 10 missing samples
    # (a 55 ms gap over wheel-hop content) and down to a lower declared rate without an
    # anti-aliasing filter, silently. Both are errors now.
    path = rig_dir / "front_left.csv"
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:30] + lines[40:]) + "\n")
    with pytest.raises(InputError, match=r"front_left.csv, column time: a gap of 0.055 s"):
        rig.read_rig(rig_dir, resample=True)
    path.write_text("\n".join(lines) + "\n")
    meta = rig_dir / "rig.toml"
    meta.write_text(meta.read_text().replace("sample_rate = 200", "sample_rate = 100"))
    with pytest.raises(InputError, match=r"above rig\.toml sample_rate = 100 Hz"):
        rig.read_rig(rig_dir, resample=True)
    # One corner logged at half the rate: said as such (it had been "a gap of 0.01 s after
    # t = 8.04 s", the round-off of its regular step; a 101 Hz file had passed).
    meta.write_text(re.sub(r"(?m)^sample_rate = .*\n", "", meta.read_text()))
    path.write_text("\n".join(lines[:1] + lines[1::2]) + "\n")
    with pytest.raises(InputError, match=r"front_left.csv, column time: sampled at 100 Hz, bel"):
        rig.read_rig(rig_dir, resample=True)
    # One corner logged at twice the rate, no rate declared: the common rate is the files'
    # median; it had been said "above rig.toml sample_rate = 200 Hz ... (declare the files'
    # rate)", of a rig.toml without one (and declaring 400 Hz refuses the other three).
    table = np.loadtxt(lines[2:], delimiter=",")
    time = np.arange(0.0, table[-1, 0] + 1e-9, table[1, 0] / 2.0)
    fast = np.column_stack([np.interp(time, table[:, 0], column) for column in table.T])
    path.write_text("\n".join(lines[:2]) + "\n")
    with open(path, "a") as handle:
        np.savetxt(handle, fast, fmt="%.10g", delimiter=",")
    with pytest.raises(InputError) as error:
        rig.read_rig(rig_dir, resample=True)
    message = str(error.value)
    assert "sampled at 400 Hz, above the common 200 Hz (the median" in message
    assert "rig.toml sample_rate" not in message and "declare the files' rate" not in message


def test_clock_timestamps_are_read_from_the_first_sample(rig_dir, vehicle):
    # A logger's Unix time (1.7e9 s) written in full: doubles hold the 5 ms step there only to
    # 2.4e-7 s, which scipy.signal.lsim refused ("Time steps are not equally spaced", a
    # traceback from `ridecast forecast --method paper`). The time base is the files' time
    # from the first sample, the origin kept in the metadata; every method then forecasts
    # what it forecasts from the same records at t = 0: identically (measured 0; bound 1e-12
    # of the peak). Resampled, the interpolation follows the clock's times, which are off the
    # grid by up to 2.4e-7 s (5e-5 of a step): measured 7e-6 of the peak, bound 1e-4.
    from ridecast import forecast as fc

    plain = rig.read_rig(rig_dir)
    epoch = 1.7e9
    for corner in CORNERS:
        path = rig_dir / f"{corner}.csv"
        lines = path.read_text().splitlines()
        header = lines[1].split(",")
        table = np.loadtxt(path, delimiter=",", skiprows=2)
        table[:, header.index("time")] += epoch
        with open(path, "w") as handle:
            handle.write(lines[1] + "\n")
            np.savetxt(handle, table, delimiter=",", fmt="%.17g")
    for resample in (False, True):
        back = rig.read_rig(rig_dir, resample=resample)
        bound = 1e-4 if resample else 1e-12
        for method in fc.METHODS:
            got = fc.forecast(back, vehicle, method).channels
            want = fc.forecast(plain, vehicle, method).channels
            for name, values in want.items():
                peak = np.max(np.abs(values))
                np.testing.assert_allclose(got[name], values, rtol=0, atol=bound * peak)
        assert back.metadata["time_origin"] == epoch
        assert back.time[0] == 0.0
        np.testing.assert_allclose(back.time, plain.time, rtol=0, atol=1e-9)


def test_lengths_must_match(rig_dir):
    path = rig_dir / "rear_right.csv"
    path.write_text("\n".join(path.read_text().splitlines()[:-3]) + "\n")
    text = _problems(rig_dir)
    assert "rear_right.csv" in text and "samples" in text and "one time base" in text


def test_the_odd_file_is_the_one_named(rig_dir):
    # One short file among four: the error names it, even when it is the first corner, and
    # does not blame the three good ones.
    path = rig_dir / "front_left.csv"
    path.write_text("\n".join(path.read_text().splitlines()[:-3]) + "\n")
    text = _problems(rig_dir)
    assert text.startswith("front_left.csv: 798 samples")
    assert len(text.splitlines()) == 1
    # A non-uniform first corner: one problem, no cascade of "other corners differ".
    rig.write_rig(rig.read_rig(rig_dir, resample=True), rig_dir)
    lines = path.read_text().splitlines()
    path.write_text("\n".join(lines[:30] + lines[31:]) + "\n")  # drop one sample
    text = _problems(rig_dir)
    assert "front_left.csv, column time" in text and "uniform" in text
    assert len(text.splitlines()) == 1, text
    # As many samples at another rate (front_left at 100 Hz, no sample_rate in rig.toml):
    # it had been the reference (the first corner, counts equal) and the three good ones
    # were named.
    rig.write_rig(rig.read_rig(rig_dir, resample=True), rig_dir)
    meta = rig_dir / "rig.toml"
    meta.write_text(
        "\n".join(line for line in meta.read_text().splitlines() if "sample_rate" not in line)
    )
    lines = path.read_text().splitlines()
    slow = [
        ",".join([repr(2 * float(row.split(",")[0])), *row.split(",")[1:]]) for row in lines[2:]
    ]
    path.write_text("\n".join(lines[:2] + slow) + "\n")
    text = _problems(rig_dir)
    assert text.startswith("front_left.csv, column time: sample"), text
    assert len(text.splitlines()) == 1, text


def test_missing_pieces(rig_dir, tmp_path):
    (rig_dir / "rear_left.csv").unlink()
    assert "rear_left.csv: missing" in _problems(rig_dir)
    (rig_dir / "rear_left.csv").mkdir()  # it had been said "missing" too
    assert "rear_left.csv: a directory, not a file" in _problems(rig_dir)
    (rig_dir / "rear_left.csv").rmdir()
    text = (rig_dir / "rig.toml").read_text()
    start = text.index("[corners.front_right]")
    end = text.index("[corners.rear_left]")
    (rig_dir / "rig.toml").write_text(text[:start] + text[end:])
    assert "[corners.front_right] missing" in _problems(rig_dir)
    (rig_dir / "rig.toml").unlink()
    assert "rig.toml: missing" in _problems(rig_dir)
    assert "does not exist" in _problems(tmp_path / "nowhere")


def test_two_corners_reading_one_file_are_said(rig_dir, vehicle):
    # One file for two corners (a copied table, or one rig test per axle on purpose): the car
    # sees the same road at both. Read, and said by the forecast, by the kind of pair; equal
    # data from separate files (a road with identical tracks) is not questioned.
    from ridecast import forecast as fc

    text = (rig_dir / "rig.toml").read_text()
    text = text.replace('file = "front_right.csv"', 'file = "front_left.csv"')
    (rig_dir / "rig.toml").write_text(
        text.replace('file = "rear_left.csv"', 'file = "front_left.csv"')
    )
    shutil.copy(rig_dir / "rear_left.csv", rig_dir / "rear_right.csv")
    warned = [w for w in fc.consistency_warnings(rig.read_rig(rig_dir), vehicle) if "one file" in w]
    assert [w.split(" read")[0] for w in warned] == [
        "front_left and front_right",
        "front_left and rear_left",
        "front_right and rear_left",
    ]
    assert "no roll input between them" in warned[0] and "(the pitch input)" in warned[1]
    assert "no roll input or wheelbase delay between them" in warned[2]


def test_bad_metadata(rig_dir):
    text = (rig_dir / "rig.toml").read_text()
    bad = text.replace('sprung_acc = "m/s^2"', 'sprung_acc = "ft/s^2"', 1)
    bad = bad.replace("[corners.rear_left]\nsprung_mass", "[corners.rear_left]\nspring_mass", 1)
    bad = re.sub(r"(\[corners.front_right\]\nsprung_mass = )", r"\1-", bad)
    (rig_dir / "rig.toml").write_text(bad)
    text = _problems(rig_dir)
    assert "[corners.front_left].units: sprung_acc = 'ft/s^2': must be 'm/s^2' or 'g'" in text
    assert "unknown key 'spring_mass'" in text
    assert "sprung_mass missing" in text
    assert "[corners.front_right]: sprung_mass = -340.96" in text and "> 0" in text
    (rig_dir / "rig.toml").write_text("not = [valid")
    assert "not valid TOML" in _problems(rig_dir)


def test_sample_rate_must_match(rig_dir):
    text = (rig_dir / "rig.toml").read_text()
    (rig_dir / "rig.toml").write_text(text.replace("sample_rate = 200.0", "sample_rate = 100.0"))
    assert "differs from rig.toml sample_rate = 100 Hz" in _problems(rig_dir)
    assert "(is the time" not in _problems(rig_dir)  # a factor of 2 is no unit slip


def test_a_time_column_in_ms_read_as_s_is_asked_about(rig_dir):
    # "sample rate 0.2 Hz differs from rig.toml sample_rate = 200 Hz" had said nothing of
    # the likely cause, a logger's time in ms.
    path = rig_dir / "front_left.csv"
    comment, header, *rows = path.read_text().splitlines()
    column = header.split(",").index("time")
    scaled = []
    for row in rows:
        fields = row.split(",")
        fields[column] = repr(float(fields[column]) * 1000.0)
        scaled.append(",".join(fields))
    path.write_text("\n".join([comment, header, *scaled]) + "\n")
    text = _problems(rig_dir)
    assert (
        "front_left.csv, column time: sample rate 0.2 Hz differs from rig.toml sample_rate = "
        '200 Hz (is the time in ms? declare time = "ms" under [corners.front_left.units])'
    ) in text


def test_columns(rig_dir):
    path = rig_dir / "front_left.csv"
    lines = path.read_text().splitlines()
    lines[1] = lines[1].replace("travel", "stroke")
    path.write_text("\n".join(lines) + "\n")
    text = _problems(rig_dir)
    assert "front_left.csv line 2: unknown column 'stroke'" in text
    assert "front_left.csv line 2: column 'travel' missing" in text
    lines[1] = lines[1].replace("stroke", "travel")
    lines[5] = lines[5] + ",1.0"
    path.write_text("\n".join(lines) + "\n")
    assert "front_left.csv line 6: 7 values" in _problems(rig_dir)


def test_missing_force_column_falls_back_to_newton(rig_dir, records):
    path = rig_dir / "rear_left.csv"
    lines = path.read_text().splitlines()
    path.write_text("\n".join(",".join(line.split(",")[:5]) for line in lines[1:]) + "\n")
    toml = (rig_dir / "rig.toml").read_text()
    back = rig.read_rig(rig_dir)
    record = back.corners["rear_left"]
    assert record.suspension_force is None
    np.testing.assert_allclose(record.force(), record.sprung_mass * record.sprung_acc)
    assert "suspension_force" in toml  # the other corners keep theirs


def test_cli_writes_a_readable_directory(tmp_path, capsys):
    from ridecast.cli import rig as rig_cli

    parser = argparse.ArgumentParser()
    rig_cli.register(parser.add_subparsers())
    out = tmp_path / "cli_rig"
    args = parser.parse_args(
        ["rig", "--road", "iso8608:C", "--seed", "1", "--duration", "2", "--out", str(out)]
    )
    assert args.func(args) == 0
    assert "front_left" in capsys.readouterr().out
    back = rig.read_rig(out)
    assert back.time[-1] == pytest.approx(2.0)
    args = parser.parse_args(["rig", "--road", "iso8608:Z", "--out", str(out)])
    with pytest.raises(InputError):
        args.func(args)
    with pytest.raises(SystemExit) as error:  # no road: argparse's own error, exit 2
        parser.parse_args(["rig", "--out", str(out)])
    assert error.value.code == 2
    # The virtual rig writes over a virtual rig's directory (marked virtual = true, as a
    # case study's rigs are too), never over a measured rig's (its records were replaced
    # without a word).
    again = ["rig", "--road", "iso8608:C", "--seed", "2", "--duration", "2", "--out", str(out)]
    args = parser.parse_args(again)
    assert args.func(args) == 0
    meta = out / "rig.toml"
    assert rig.read_rig(out).virtual
    text = meta.read_text()
    assert "virtual = true" in text
    meta.write_text(text.replace("virtual = true", "virtual = false"))
    assert not rig.read_rig(out).virtual
    before = (out / "front_left.csv").read_bytes()
    with pytest.raises(InputError, match="not a virtual rig's"):
        args.func(args)
    assert (out / "front_left.csv").read_bytes() == before
    # A measured rig being put together, its rig.toml not yet written: its corner files had
    # been replaced without a word. Without a rig.toml the virtual rig writes over its own
    # corner files only.
    meta.unlink()
    assert args.func(args) == 0  # the corner files are the virtual rig's
    meta.unlink()
    measured = "time,road,sprung_acc,unsprung_acc,travel\n0,0,0,0,0\n0.005,0,0,0,0\n"
    (out / "rear_left.csv").write_text(measured)
    with pytest.raises(InputError, match=r"holds rear_left\.csv, not written by ridecast's"):
        args.func(args)
    assert (out / "rear_left.csv").read_text() == measured
    assert not meta.exists()
    shutil.rmtree(out)


def test_dt_must_be_below_duration(vehicle):
    with pytest.raises(InputError, match="smaller than duration"):
        road_wheel_inputs(vehicle, 20.0, 1.0, road="iso8608:C", seed=1, dt=5.0)


def test_cli_rejects_seed_with_road_file(tmp_path):
    from ridecast.cli import rig as rig_cli

    parser = argparse.ArgumentParser()
    rig_cli.register(parser.add_subparsers())
    args = parser.parse_args(
        ["rig", "--road-file", "x.csv", "--seed", "3", "--out", str(tmp_path / "r")]
    )
    with pytest.raises(InputError, match="--seed applies to a random road"):
        args.func(args)


def test_other_models_run_the_per_corner_laws(vehicle):
    # Different laws per corner: the extra models (the full car) must run them too, not
    # passive -- else the rig and its reference are two different cars.
    from ridecast.control import parse_controller
    from ridecast.models import full_car

    law = parse_controller("skyhook:c_sky=2500")
    inputs = road_wheel_inputs(vehicle, 20.0, 1.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=3)
    model = full_car(vehicle, seat=True)
    records, extra = rig.virtual_rig_from_inputs(
        vehicle, inputs, controllers={"front_left": law}, extra_models={"full": model}
    )
    assert records.corners["front_left"].active and not records.corners["rear_left"].active
    full = extra["full"]
    assert np.max(np.abs(full["front_left_actuator_force"])) > 10.0
    assert np.max(np.abs(full["rear_left_actuator_force"])) == 0.0
    alone = rig.simulate_model(
        model, inputs.time, inputs.vertical, inputs.vertical_velocity, {"front_left": law}
    )
    # one model alone and in the block: round-off
    np.testing.assert_allclose(full["heave_acc"], alone["heave_acc"], rtol=1e-12, atol=1e-12)


def test_block_run_equals_separate_runs(vehicle):
    # One block-diagonal controlled run of the four quarter cars and the full car must give
    # each model's own response: the blocks do not interact (same integrator, round-off).
    from ridecast.control import parse_controller
    from ridecast.models import full_car, quarter_car

    law = parse_controller("skyhook:c_sky=2500")  # linear: exact route, fast
    inputs = road_wheel_inputs(vehicle, 20.0, 2.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=3)
    t, road, velocity = inputs.time, inputs.vertical, inputs.vertical_velocity
    models = {c: quarter_car(vehicle, c) for c in CORNERS}
    models["full"] = full_car(vehicle, seat=True)
    block = rig.simulate_models(models, t, road, velocity, controller=law)
    for name, model in models.items():
        alone = rig.simulate_model(model, t, road, velocity, controller=law)
        for channel, values in alone.items():
            scale = max(float(np.max(np.abs(values))), 1e-12)
            assert np.max(np.abs(block[name][channel] - values)) <= 1e-9 * scale, channel


def test_road_velocity_is_fourth_order_accurate():
    # The spline derivative of 200 Hz samples of a sine: 5e-5 at 10 Hz, 0.5 % at 30 Hz
    # (numpy.gradient's central differences: 1.6 % and 14 % low). Bounds 1e-4 and 0.6 %.
    time = np.arange(2000) * 0.005
    for frequency, bound in ((10.0, 1e-4), (30.0, 6e-3)):
        omega = 2 * np.pi * frequency
        velocity = rig.road_velocity(time, np.sin(omega * time))
        error = np.abs(velocity - omega * np.cos(omega * time))[10:-10].max() / omega
        assert error < bound, frequency


def test_road_velocity_takes_batches_along_the_last_axis():
    from ridecast.road import spline_rate

    time = np.sort(np.random.default_rng(0).uniform(0.0, 1.0, 50))  # non-uniform too
    values = np.random.default_rng(1).normal(size=(3, 4, 50))
    batched = spline_rate(time, values)
    for index in np.ndindex(3, 4):
        np.testing.assert_allclose(batched[index], spline_rate(time, values[index]), rtol=1e-12)
    # Two samples: the straight line's slope.
    assert spline_rate([0.0, 2.0], [1.0, 5.0]) == pytest.approx([2.0, 2.0])


def test_an_unstable_law_on_the_rig_names_its_models_and_corners_once(vehicle):
    # The rig's block of models had been "block", its corners "front_left:front_left, ...,
    # full8:rear_right" (12 names for 4 corners) in case-study's error.
    from ridecast.control import parse_controller
    from ridecast.models import full_car

    law = parse_controller("groundhook:c_ground=20000")  # unstable on wu2020 (c > 14 kN s/m)
    inputs = road_wheel_inputs(vehicle, 20.0, 1.0, dt=rig.DEFAULT_DT, road="iso8608:C", seed=3)
    with pytest.raises(InputError) as info:
        rig.virtual_rig_from_inputs(
            vehicle, inputs, controller=law, extra_models={"full8": full_car(vehicle, seat=True)}
        )
    text = str(info.value)
    assert "on the block of quarter front_left, quarter front_right, quarter rear_left, " in text
    assert "quarter rear_right, full8: the closed loop is unstable" in text
    assert "give f_max at front_left, front_right, rear_left, rear_right: a force limit" in text
