"""Measured roads: from arrays, CSV files (good and bad) and OpenCRG files."""

from pathlib import Path

import numpy as np
import pytest

from semiactive.exceptions import ParameterError
from semiactive.roads.measured import Measured

DATA = Path(__file__).parent / "data"


def cubic(x):
    return 1e-3 * (2.0 + 0.5 * x - 0.3 * x ** 2 + 0.04 * x ** 3)


def cubic_slope(x):
    return 1e-3 * (0.5 - 0.6 * x + 0.12 * x ** 2)


def test_from_arrays_reproduces_a_cubic_exactly():
    # the not-a-knot spline is exact for cubics, even on an uneven grid
    distance = np.array([5.0, 5.3, 6.1, 6.4, 7.9, 8.0, 9.5])
    road = Measured(distance, cubic(distance), speed=2.0)
    assert road.natural_duration == pytest.approx(2.25)
    time = np.linspace(0.0, road.natural_duration, 37)
    x = 5.0 + 2.0 * time   # time 0 at the first sample
    np.testing.assert_allclose(road.displacement(time), cubic(x), rtol=0, atol=1e-15)
    np.testing.assert_allclose(road.velocity(time), 2.0 * cubic_slope(x), rtol=0, atol=1e-14)


def test_velocity_is_the_derivative_of_displacement():
    distance = np.linspace(0.0, 20.0, 81)
    road = Measured(distance, 0.01 * np.sin(distance) * np.cos(0.3 * distance), speed=12.0)
    time = np.linspace(0.01, road.natural_duration - 0.01, 300)
    step = 1e-6
    slope = (road.displacement(time + step) - road.displacement(time - step)) / (2 * step)
    velocity = road.velocity(time)
    np.testing.assert_allclose(slope, velocity, rtol=0, atol=1e-6 * np.abs(velocity).max())


def test_time_beyond_the_profile_raises():
    road = Measured([0.0, 1.0, 2.0, 3.0], [0.0, 0.1, 0.0, 0.1], speed=1.0)
    road.displacement(3.0)
    with pytest.raises(ParameterError, match=r"time 3\.5 s.*longer profile"):
        road.displacement([1.0, 3.5])


@pytest.mark.parametrize("distance, height, speed, match", [
    ([0, 1, 2], [0, 0, 0], 1.0, "at least 4"),
    ([0, 1, 2, 3], [0, 0, 0, 0, 0], 1.0, "one height per distance"),
    ([0, 1, 1, 3], [0, 0, 0, 0], 1.0, r"`distance`\[2\]"),
    ([0, 2, 1, 3], [0, 0, 0, 0], 1.0, "increase strictly"),
    ([0, 1, 2, 3], [0, np.nan, 0, 0], 1.0, r"`height`\[1\]"),
    ([[0, 1], [2, 3]], [0, 0, 0, 0], 1.0, "1-D"),
    ([0, 1, 2, 3], [0, 0, 0, 0], 0.0, "speed"),
])
def test_bad_arrays_are_rejected(distance, height, speed, match):
    with pytest.raises(ParameterError, match=match):
        Measured(distance, height, speed)


def test_batch_of_speeds():
    road = Measured([0.0, 1.0, 2.0, 3.0], [0.0, 0.1, 0.0, 0.1], speed=[1.0, 2.0])
    assert Measured.batch_fields == ("speed",)
    np.testing.assert_allclose(road.natural_duration, [3.0, 1.5])
    with pytest.raises(ParameterError, match="`speed` is an array"):
        road.displacement(0.0)


def expected_profile():
    distance = 0.5 * np.arange(20)
    return distance, 5e-3 * np.sin(2 * np.pi * distance / 4.0)


def test_csv_with_units_in_the_header_converts_mm():
    road = Measured.from_csv(DATA / "profile_mm.csv", speed=10.0)
    distance, height = expected_profile()
    np.testing.assert_allclose(road.distance, distance)
    np.testing.assert_allclose(road.height, height, atol=1e-9)
    assert road.speed == 10.0


def test_csv_with_units_as_arguments():
    road = Measured.from_csv(DATA / "profile_no_units.csv", speed=10.0, distance_unit="m",
                             height_unit="mm")
    np.testing.assert_allclose(road.height, expected_profile()[1], atol=1e-9)
    in_km = Measured.from_csv(DATA / "profile_no_units.csv", speed=10.0, distance_unit="km",
                              height_unit="cm")
    np.testing.assert_allclose(in_km.distance, 1000.0 * expected_profile()[0])
    np.testing.assert_allclose(in_km.height, 10.0 * expected_profile()[1], atol=1e-9)
    agreeing = Measured.from_csv(DATA / "profile_mm.csv", speed=10.0, height_unit="mm")
    np.testing.assert_allclose(agreeing.height, expected_profile()[1], atol=1e-9)


def test_csv_without_units_asks_for_them():
    with pytest.raises(ParameterError, match="no unit for the distance column.*distance_unit"):
        Measured.from_csv(DATA / "profile_no_units.csv", speed=10.0)
    with pytest.raises(ParameterError, match="no unit for the height column.*height_unit"):
        Measured.from_csv(DATA / "missing_height_unit.csv", speed=10.0)


def test_csv_unit_disagreeing_with_the_header_raises():
    with pytest.raises(ParameterError, match="header gives height in 'mm' but `height_unit`='m'"):
        Measured.from_csv(DATA / "profile_mm.csv", speed=10.0, height_unit="m")
    with pytest.raises(ParameterError, match="`distance_unit`: unit 'ft'"):
        Measured.from_csv(DATA / "profile_no_units.csv", speed=10.0, distance_unit="ft",
                          height_unit="mm")


@pytest.mark.parametrize("name, line, match", [
    ("bad_non_numeric.csv", 5, "height '4.2x' is not a number"),
    ("bad_nan.csv", 6, "height is 'nan'"),
    ("bad_empty_field.csv", 4, "height field is empty"),
    ("bad_columns.csv", 7, "3 columns"),
    ("bad_not_increasing.csv", 8, "distance 1.0 is not greater than 2.5 on line 7"),
    ("bad_blank_line.csv", 6, "blank line"),
    ("bad_gap.csv", 7, "gap of 20.5 m after line 6"),
    ("bad_header_name.csv", 1, "no distance column among \\[.time., .height.\\]"),
    ("bad_unit.csv", 1, "unit 'inch'"),
])
def test_bad_csv_names_the_file_and_line(name, line, match):
    with pytest.raises(ParameterError, match=rf"{name}, line {line}\b.*{match}"):
        Measured.from_csv(DATA / name, speed=10.0)


def test_gap_tolerance_is_an_argument():
    road = Measured.from_csv(DATA / "bad_gap.csv", speed=10.0, max_gap_ratio=None)
    assert road.distance[-1] == pytest.approx(23.5)
    Measured.from_csv(DATA / "bad_gap.csv", speed=10.0, max_gap_ratio=50.0)
    with pytest.raises(ParameterError, match="max_gap_ratio"):
        Measured.from_csv(DATA / "bad_gap.csv", speed=10.0, max_gap_ratio=-1.0)


def test_too_few_lines(tmp_path):
    path = tmp_path / "short.csv"
    path.write_text("distance [m], height [m]\n0, 0\n1, 0\n2, 0\n")
    with pytest.raises(ParameterError, match="short.csv: 3 data lines"):
        Measured.from_csv(path, speed=1.0)


def write_crg(path, mods):
    pycrg = pytest.importorskip("pycrg")
    u = 0.25 * np.arange(41)
    v = np.array([-1.0, 0.0, 1.0])
    z = np.stack([0.01 * np.sin(u), 0.02 * np.cos(u), 0.005 * u], axis=1)
    pycrg.write(path, z, 0.25, v, mods=mods)
    return u, z


def test_crg_round_trip(tmp_path):
    path = tmp_path / "road.crg"
    u, z = write_crg(path, mods={})   # empty modifiers: data exactly as stored
    road = Measured.from_crg(path, speed=5.0)
    np.testing.assert_allclose(road.distance, u)
    np.testing.assert_allclose(road.height, z[:, 1], atol=1e-8)   # single precision file
    assert road.natural_duration == pytest.approx(2.0)
    between = Measured.from_crg(path, speed=5.0, lateral_offset=0.5)   # linear across v
    np.testing.assert_allclose(between.height, 0.5 * (z[:, 1] + z[:, 2]), atol=1e-8)
    np.testing.assert_allclose(road.displacement(u[::7] / 5.0), z[::7, 1], atol=1e-8)


def test_crg_default_modifiers_start_the_surface_at_zero(tmp_path):
    path = tmp_path / "road.crg"
    _, z = write_crg(path, mods=None)
    road = Measured.from_crg(path, speed=5.0)
    np.testing.assert_allclose(road.height, z[:, 1] - z[0, 1], atol=1e-8)


def test_crg_errors(tmp_path):
    path = tmp_path / "road.crg"
    write_crg(path, mods={})
    with pytest.raises(ParameterError, match=r"`lateral_offset`=2.0 m is outside.*-1 to 1 m"):
        Measured.from_crg(path, speed=5.0, lateral_offset=2.0)
    bad = tmp_path / "bad.crg"
    bad.write_text("not a crg file\n")
    with pytest.raises(ParameterError, match="bad.crg is not a valid OpenCRG file"):
        Measured.from_crg(bad, speed=5.0)
    with pytest.raises(ParameterError, match="speed"):
        Measured.from_crg(path, speed=-1.0)


@pytest.mark.parametrize("distance, height, speed, match", [
    ([0, 1, 2, 3], [0, 1j, 0, 0], 1.0, "`height` is complex"),
    ([0, 1, 2, 3], np.zeros(4, dtype=complex), 1.0, "`height` is complex"),
    (["0", "1", "2", "3"], [0, 0, 0, 0], 1.0, "`distance` holds str"),
    ([0, 1, 2, 3], [True, False, True, False], 1.0, "`height` holds bool"),
    ([0, [1, 2], 3, 4], [0, 0, 0, 0], 1.0, "`distance` holds object"),
    (None, [0, 0, 0, 0], 1.0, "`distance` holds object"),
    ([0, 1, 2, 3], [[0, 0, 0, 0]], 1.0, r"`height` has shape \(1, 4\)"),
    ([0, 1, 2, 3], [0, np.inf, 0, 0], 1.0, r"`height`\[1\]=inf is not finite"),
    ([-1e308, 0, 1e308, 1.5e308], [0, 0, 0, 0], 1.0, "length beyond float64"),
    ([0, 1e-300, 1, 2], [0, 1, 0, 1], 1.0, "spline through the profile.*smallest step 1e-300"),
    ([0, 1, 2, 3], [0, 1e308, -1e308, 0], 1.0, "check the units of `height`"),
    ([0, 1, 2, 3], [0, 1, 0, 1], 1e300, r"`speed`=1e\+300 .*sensible range of a speed"),
    ([0, 1, 2, 3], [0, 1, 0, 1], 1e-320, "`speed`=1e-320 .*sensible range of a speed"),
    ([0, 1, 2, 3], [0, 1, 0, 1], 1j, "`speed`"),
])
def test_arrays_that_mean_nothing_are_rejected(distance, height, speed, match):
    with pytest.raises(ParameterError, match=match):
        Measured(distance, height, speed)


@pytest.mark.parametrize("time, match", [
    (True, "`time`=True is not real numbers"),
    (1j, "`time`=1j is not real numbers"),
    ("0.5", "is not real numbers"),
    ([0.0, [1.0]], "is not real numbers"),
    ([0.5, np.nan], "time nan s is not a finite number"),
    (-np.inf, "time -inf s is not a finite number"),
])
def test_bad_times_name_the_time(time, match):
    road = Measured([0.0, 1.0, 2.0, 3.0], [0.0, 0.1, 0.0, 0.1], speed=1.0)
    for evaluate in (road.displacement, road.velocity):
        with pytest.raises(ParameterError, match=match):
            evaluate(time)


def write(tmp_path, name, content: bytes):
    path = tmp_path / name
    path.write_bytes(content)
    return path


GOOD_ROWS = b"0, 1\n1, 2\n2, 3\n3, 4\n"
HEADER = b"distance [m], height [mm]\n"


def test_latin1_file_names_the_file_line_and_byte(tmp_path):
    path = write(tmp_path, "latin.csv", HEADER + "# Straße\n".encode("latin-1") + GOOD_ROWS)
    with pytest.raises(ParameterError, match=r"latin.csv, line 2: byte 32 \(0xdf\) is not "
                                             r"UTF-8 text: save the file as UTF-8.*"
                                             r"encoding='latin-1'"):
        Measured.from_csv(path, speed=10.0)
    road = Measured.from_csv(path, speed=10.0, encoding="latin-1")
    np.testing.assert_allclose(road.height, [1e-3, 2e-3, 3e-3, 4e-3])


@pytest.mark.parametrize("name, content, match", [
    ("empty.csv", b"", "empty.csv: 0 data lines; a profile needs at least 4"),
    ("header.csv", HEADER, "header.csv: 0 data lines"),
    ("single.csv", HEADER + b"0, 1\n", "single.csv: 1 data line;"),
    ("garbage.csv", b"\x00\x9f\xff\xfe" * 20, r"garbage.csv, line 1: byte 1 \(0x9f\)"),
    ("utf16.csv", (HEADER + GOOD_ROWS).decode().encode("utf-16"), r"utf16.csv, line 1: byte 0"),
    ("complex.csv", HEADER + b"0, 1\n1, 2+1j\n2, 3\n3, 4\n",
     r"complex.csv, line 3: height '2\+1j' is not a number"),
    ("inf.csv", HEADER + b"0, 1\n1, -inf\n2, 3\n3, 4\n", "inf.csv, line 3: height is '-inf'"),
    ("huge.csv", HEADER + b"0, 1\n1, 1e999\n2, 3\n3, 4\n", "huge.csv, line 3: height is '1e999'"),
    ("nan_distance.csv", HEADER + b"0, 1\nnan, 2\n2, 3\n3, 4\n",
     "nan_distance.csv, line 3: distance is 'nan'"),
    ("overflow.csv", b"distance [km], height [km]\n0, 1\n1, 1e306\n2, 3\n3, 4\n",
     r"overflow.csv, line 3: height 1e\+306 km overflows float64 in m"),
    ("crlf.csv", HEADER.replace(b"\n", b"\r\n") + b"0, 1\r\n1, 2\r\n2, x\r\n3, 4\r\n",
     "crlf.csv, line 4: height 'x' is not a number"),
    ("spline.csv", b"distance [m], height [m]\n0, 1e300\n1e-300, -1e300\n2, 0\n3, 4\n",
     "spline.csv: Measured: the spline through the profile"),
])
def test_bad_file_contents_name_the_file(tmp_path, name, content, match):
    path = write(tmp_path, name, content)
    with pytest.raises(ParameterError, match=match):
        Measured.from_csv(path, speed=10.0)


def test_paths_that_are_no_profile_file(tmp_path):
    with pytest.raises(ParameterError, match=r"missing.csv does not exist: check the path"):
        Measured.from_csv(tmp_path / "missing.csv", speed=10.0)
    with pytest.raises(ParameterError, match="is a directory, not a file"):
        Measured.from_csv(tmp_path, speed=10.0)
    with pytest.raises(ParameterError, match="`path`=3 is not a file path"):
        Measured.from_csv(3, speed=10.0)
    with pytest.raises(ParameterError, match="NUL character"):
        Measured.from_csv("a\0b.csv", speed=10.0)


@pytest.mark.parametrize("kwargs, match", [
    ({"delimiter": ""}, "`delimiter`='' must be a non-empty string"),
    ({"delimiter": 3}, "`delimiter`=3"),
    ({"encoding": "rot13"}, "`encoding`='rot13' is not a text encoding"),
    ({"encoding": "no-such-codec"}, "`encoding`='no-such-codec'"),
    ({"encoding": None}, "`encoding`=None"),
    ({"max_gap_ratio": [1.0, 2.0]}, "`max_gap_ratio` must be one number"),
    ({"height_unit": ["mm"]}, r"`height_unit`: unit \['mm'\]"),
    ({"speed": -1.0}, "`speed`=-1.0"),
])
def test_bad_reader_arguments_name_the_argument(tmp_path, kwargs, match):
    path = write(tmp_path, "good.csv", HEADER + GOOD_ROWS)
    with pytest.raises(ParameterError, match=match):
        Measured.from_csv(path, **{"speed": 10.0, **kwargs})


def test_crg_files_that_are_not_crg(tmp_path):
    pytest.importorskip("pycrg")
    for name, content in (("empty.crg", b""), ("text.crg", HEADER + GOOD_ROWS),
                          ("garbage.crg", bytes(range(256)) * 4)):
        with pytest.raises(ParameterError, match=rf"{name} is not a valid OpenCRG file"):
            Measured.from_crg(write(tmp_path, name, content), speed=5.0)
    with pytest.raises(ParameterError, match="missing.crg does not exist"):
        Measured.from_crg(tmp_path / "missing.crg", speed=5.0)
    with pytest.raises(ParameterError, match="is a directory"):
        Measured.from_crg(tmp_path, speed=5.0)
    path = tmp_path / "road.crg"
    write_crg(path, mods={})
    with pytest.raises(ParameterError, match="`lateral_offset` must be one number"):
        Measured.from_crg(path, speed=5.0, lateral_offset=[0.0, 0.5])


@pytest.mark.parametrize("key, value, match", [
    ("reference_line_increment", "-0.25", "reference_line_increment = -0.25 must be > 0"),
    ("reference_line_end_u", "-1.0", "reference_line_end_u = -1.0 must be greater"),
    ("reference_line_start_u", "11.0", "must be greater than reference_line_start_u = 11.0"),
])
def test_crg_header_that_would_crash_opencrg_is_refused(tmp_path, key, value, match):
    # OpenCRG's loader dies with a segmentation fault on these files instead of refusing them
    path = tmp_path / "road.crg"
    write_crg(path, mods={})
    lines = [f"{key:26s}= {value}" if line.startswith(key) else line
             for line in path.read_bytes().decode("latin-1").split("\n")]
    path.write_bytes("\n".join(lines).encode("latin-1"))
    with pytest.raises(ParameterError, match=rf"road.crg is not a valid OpenCRG file: in "
                                             rf"\$ROAD_CRG, .*{match}"):
        Measured.from_crg(path, speed=5.0)


# ------------------------------------------- profiles as instruments and spreadsheets write them

PROFILE_X = 0.5 * np.arange(12)
PROFILE_MM = np.round(5.0 * np.sin(2 * np.pi * PROFILE_X / 4.0), 6)  # as written


def profile_text(header, delimiter, line_end="\n", extra=None):
    """A profile file: ``header`` (or None), rows of distance [m] and height [mm] joined by
    ``delimiter``, with an ``extra`` column before them when given."""
    rows = [delimiter.join(([extra.format(i)] if extra else []) + [f"{x:g}", f"{h:.6f}"])
            for i, (x, h) in enumerate(zip(PROFILE_X, PROFILE_MM))]
    return line_end.join(([header] if header else []) + rows) + line_end


@pytest.mark.parametrize("header, delimiter", [
    ("distance_m,height_mm", ","),
    ("Distance (m), Elevation (mm)", ","),
    ("distance [m];height [mm]", ";"),
    ("Station [m]\tZ [mm]", "\t"),
    ('"Distance (m)","Height (mm)"', ","),
    ("chainage_m   profile_mm", "   "),
])
def test_the_usual_header_forms_and_delimiters_are_read(tmp_path, header, delimiter):
    path = write(tmp_path, "p.csv", profile_text(header, delimiter).encode())
    road = Measured.from_csv(path, speed=10.0)
    np.testing.assert_allclose(road.distance, PROFILE_X)
    np.testing.assert_allclose(road.height, 1e-3 * PROFILE_MM, rtol=1e-12, atol=1e-12)


def test_byte_order_mark_and_windows_line_ends(tmp_path):
    text = profile_text("Distance (m);Elevation (mm)", ";", line_end="\r\n")
    path = write(tmp_path, "excel.csv", b"\xef\xbb\xbf" + text.encode())
    road = Measured.from_csv(path, speed=10.0)
    np.testing.assert_allclose(road.height, 1e-3 * PROFILE_MM, rtol=1e-12, atol=1e-12)


def test_columns_picked_by_name_or_position(tmp_path):
    named = write(tmp_path, "named.csv", profile_text(
        "time [s], x [m], z [mm]", ",", extra="{}").encode())   # the columns found by name
    positions = write(tmp_path, "positions.csv", profile_text(None, "\t", extra="{}").encode())
    chosen = write(tmp_path, "chosen.csv", profile_text(
        "t [s], Laser 1 [m], Laser 2 [mm]", ",", extra="{}").encode())
    for road in (Measured.from_csv(named, speed=10.0),
                 Measured.from_csv(positions, speed=10.0, distance_column=1, height_column=2,
                                   distance_unit="m", height_unit="mm"),
                 Measured.from_csv(chosen, speed=10.0, distance_column="laser 1",
                                   height_column="Laser 2")):
        np.testing.assert_allclose(road.distance, PROFILE_X)
        np.testing.assert_allclose(road.height, 1e-3 * PROFILE_MM, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("text, options, match", [
    ("t [s], Laser 1 [m], Laser 2 [mm]", {}, r"no distance column among \['t', 'Laser 1'"),
    ("t [s], Laser 1 [m], Laser 2 [mm]", {"distance_column": "laser1"},
     r"`distance_column`='laser1' is not a column of .*did you mean 'Laser 1'"),
    ("t [s], Laser 1 [m], Laser 2 [mm]", {"distance_column": 3}, "from 0 to 2"),
    ("t [s], Laser 1 [m], Laser 2 [mm]", {"distance_column": 1, "height_column": "laser 1"},
     "both column 1"),
    (None, {"distance_unit": "m", "height_unit": "mm"}, r"3 columns and no header: pass "
                                                        "`distance_column`"),
])
def test_ambiguous_or_wrong_columns_are_refused(tmp_path, text, options, match):
    path = write(tmp_path, "three.csv", profile_text(text, ",", extra="{}").encode())
    with pytest.raises(ParameterError, match=match):
        Measured.from_csv(path, speed=10.0, **options)


def test_every_bad_line_is_named(tmp_path):
    lines = profile_text("distance [m], height [mm]", ",").splitlines()
    lines[3] = "1.0, 4.2x"       # file line 4
    lines[6] = "2.5, nan"        # 7
    lines[9] = "4.0, , 2"        # 10
    path = write(tmp_path, "three_bad.csv", "\n".join(lines).encode())
    with pytest.raises(ParameterError, match=r"three_bad.csv, line 4: height '4.2x' is not a "
                                             r"number.*; line 7: height is 'nan'.*; line 10: 3 "
                                             "columns"):
        Measured.from_csv(path, speed=10.0)
    many = ["distance [m], height [mm]"] + [f"{i}, x" for i in range(40)]
    path = write(tmp_path, "many_bad.csv", "\n".join(many).encode())
    with pytest.raises(ParameterError, match=r"many_bad.csv, line 2: .*; line 11: .*; and 30 "
                                             r"more bad lines: 12, 13, .*, 31, \.\.\.$"):
        Measured.from_csv(path, speed=10.0)


def test_the_fast_reader_and_the_line_by_line_reader_agree(tmp_path):
    """A clean numeric file goes through pandas' reader; one with a text column (not read)
    through the line-by-line pass, and one with indented lines through the comment-aware line
    split: the same numbers, to the bit."""
    clean = write(tmp_path, "clean.csv", profile_text("distance [m], height [mm]", ",").encode())
    text_column = write(tmp_path, "noted.csv", profile_text(
        "note, distance [m], height [mm]", ",", extra="pass {}").encode())
    indented = write(tmp_path, "indented.csv", profile_text(
        "# logged by hand\ndistance [m], height [mm]", ",", line_end="\n  ").encode())
    fast = Measured.from_csv(clean, speed=10.0)
    for other in (text_column, indented):
        slow = Measured.from_csv(other, speed=10.0)
        assert np.array_equal(fast.distance, slow.distance)
        assert np.array_equal(fast.height, slow.height)


@pytest.mark.parametrize("start", ["   \n", "\t\n", "\n"])
def test_a_blank_first_line_is_named(tmp_path, start):
    path = write(tmp_path, "blank_start.csv", (start + "0, 1\n1, 2\n2, 3\n3, 4\n").encode())
    with pytest.raises(ParameterError, match="blank_start.csv, line 1: blank line"):
        Measured.from_csv(path, speed=1.0, distance_unit="m", height_unit="m")


def test_two_profiles_compare_by_identity():
    distance = np.linspace(0.0, 20.0, 41)
    a, b = (Measured(distance, 0.01 * np.sin(distance), 10.0) for _ in range(2))
    assert a == a and a != b and len({a, b}) == 2
