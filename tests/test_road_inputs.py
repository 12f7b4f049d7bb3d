"""Property-based tests: no input, however wrong, makes a road reader or road constructor raise
anything but ParameterError (naming the file or the field), or give a non-finite road."""

from unittest import mock

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from semiactive import iso8608
from semiactive.exceptions import ParameterError
from semiactive.roads.measured import Measured
from semiactive.roads.random import ISO8608

DELIMITERS = [",", ";", "\t", " ", ", ", "|"]
ENCODINGS = ["utf-8", "utf-8-sig", "latin-1", "cp1252", "utf-16"]
often = st.sampled_from([True, True, True, False])
"""True three times in four: keeps most examples sensible enough to reach the code past the
first check."""

number_texts = st.one_of(
    st.floats(-1e3, 1e3).map(repr),
    st.floats().map(repr),   # NaN, inf, huge, tiny, subnormal
    st.integers(-10 ** 400, 10 ** 400).map(str),
    st.sampled_from(["nan", "inf", "-inf", "1e999", "-1e-400", "", "x", "1+2j", "é", "1,5",
                     "0x10", "1_000", "\x00", " 3 "]),
)


@st.composite
def profile_files(draw):
    """(bytes of a two-column profile file, often valid, else wrong in one or more places, its
    delimiter, its encoding)."""
    delimiter = draw(st.sampled_from(DELIMITERS))
    count = draw(st.integers(4, 12) if draw(often) else st.integers(0, 12))
    steps = draw(st.lists(st.floats(1e-3, 10.0), min_size=count, max_size=count))
    distances = [repr(float(x)) for x in np.cumsum(steps)]
    heights = draw(st.lists(st.floats(-0.1, 0.1).map(repr), min_size=count, max_size=count))
    if count and not draw(often):
        for column in draw(st.lists(st.sampled_from([distances, heights]), min_size=1,
                                    max_size=2)):
            column[draw(st.integers(0, count - 1))] = draw(number_texts)
    rows = [f"{d}{delimiter}{h}" for d, h in zip(distances, heights)]
    if rows and not draw(often):
        index = draw(st.integers(0, len(rows) - 1))
        rows.insert(index, draw(st.sampled_from(["", "# comment", "1", f"1{delimiter}2"
                                                 f"{delimiter}3", "\x0c", "\u2028"])))
    header = "distance [m], height [mm]" if draw(often) else draw(st.sampled_from([
        "distance, height", "distance [km], height [km]", "station [m], z [m]",
        "distance [ft], height [m]", None]))
    if header is not None:
        rows.insert(0, header.replace(", ", delimiter))
    newline = draw(st.sampled_from(["\n", "\r\n", "\r"]))
    encoding = draw(st.sampled_from(ENCODINGS))
    return newline.join(rows).encode(encoding, errors="replace"), delimiter, encoding


file_contents = st.one_of(
    profile_files(), profile_files(), profile_files(),
    st.binary(max_size=300).map(lambda data: (data, ",", "utf-8")),
    st.text(max_size=200).map(lambda text: (text.encode("utf-8"), ",", "utf-8")),
)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("road_inputs")


def assert_finite_road(road):
    """The road's samples and its displacement and velocity over its whole length are
    finite."""
    assert np.all(np.isfinite(road.distance)) and np.all(np.isfinite(road.height))
    time = np.linspace(0.0, float(np.min(road.natural_duration)), 9)
    assert np.all(np.isfinite(road.displacement(time)))
    assert np.all(np.isfinite(road.velocity(time)))


def read_or_name_the_file(read, path):
    """Either ``read()`` gives a finite road, or a ParameterError naming the file."""
    try:
        road = read()
    except ParameterError as error:
        assert path.name in str(error), str(error)
        return
    assert_finite_road(road)


@given(content=file_contents, use_delimiter=often, use_encoding=often,
       header_units=often, units=st.sampled_from([("m", "mm"), ("km", "m"), ("m", None)]))
def test_any_csv_file_gives_a_finite_road_or_names_the_file(folder, content, use_delimiter,
                                                            use_encoding, header_units, units):
    data, delimiter, encoding = content
    path = folder / "profile.csv"
    path.write_bytes(data)
    options = {} if header_units else {"distance_unit": units[0], "height_unit": units[1]}
    if use_delimiter:
        options["delimiter"] = delimiter
    if use_encoding:
        options["encoding"] = encoding
    read_or_name_the_file(lambda: Measured.from_csv(path, speed=10.0, **options), path)


@settings(max_examples=30)
@given(content=file_contents)
def test_any_file_read_as_opencrg_names_the_file(folder, content):
    pytest.importorskip("pycrg")
    path = folder / "road.crg"
    path.write_bytes(content[0])
    read_or_name_the_file(lambda: Measured.from_crg(path, speed=10.0), path)


CRG_KEYS = ["reference_line_start_u", "reference_line_end_u", "reference_line_increment",
            "long_section_v_right", "long_section_v_left", "long_section_v_increment",
            "reference_line_start_x", "reference_line_end_z", "reference_line_start_phi"]
CRG_VALUES = ["-1", "0", "1e300", "-1e300", "nan", "inf", "1e-300", "-0.25", "0.25", "10",
              "11", "abc", ""]


@pytest.fixture(scope="module")
def crg_file(folder):
    """The bytes of a small valid OpenCRG file (written by pycrg)."""
    pycrg = pytest.importorskip("pycrg")
    path = folder / "valid.crg"
    u = 0.25 * np.arange(41)
    pycrg.write(path, np.stack([np.sin(u), np.cos(u), u], axis=1) * 0.01, 0.25,
                np.array([-1.0, 0.0, 1.0]), mods={})
    return path.read_bytes()


@settings(max_examples=40)
@given(edits=st.lists(st.tuples(st.sampled_from(CRG_KEYS), st.sampled_from(CRG_VALUES)),
                      min_size=1, max_size=3),
       kept=st.sampled_from([1.0, 1.0, 0.5, 0.02]))
def test_a_corrupt_opencrg_file_gives_a_finite_road_or_names_the_file(folder, crg_file, edits,
                                                                      kept):
    # header values changed, the data section maybe cut: the C loader must never see a file
    # it would crash on, and its errors become ParameterError
    lines = crg_file.split(b"\n")
    for key, value in edits:
        lines = [f"{key:26s}= {value}".encode() if line.startswith(key.encode()) else line
                 for line in lines]
    data = b"\n".join(lines)
    path = folder / "corrupt.crg"
    path.write_bytes(data[:max(1, round(kept * len(data)))])
    read_or_name_the_file(lambda: Measured.from_crg(path, speed=10.0), path)


small_floats = st.floats(-1e3, 1e3)
anything = st.one_of(
    st.floats(),   # NaN, inf, huge, tiny, negative, subnormal
    st.sampled_from([0.0, -1.0, 5e-324, 1e-300, 1e-9, 0.011, 2.83, 25.0, 2000.0, 1e8, 1e300,
                     1.7e308]),
    st.integers(-5, 5000),
    st.integers(-2 ** 70, 2 ** 70),
    st.booleans(),
    st.none(),
    st.text(max_size=3),
    st.sampled_from(list("ABCDEFGH") + ["c", "mean", "lower", "upper"]),
    st.complex_numbers(max_magnitude=1e3),
    st.tuples(small_floats, small_floats),
    st.tuples(st.floats(), st.floats()),
    st.lists(st.one_of(small_floats, st.integers(0, 10)), max_size=3).map(np.array),
)

SENSIBLE_ISO8608 = {
    "road_class": st.sampled_from(list("ABCDEFGH")),
    "speed": st.one_of(st.floats(0.5, 60.0), st.lists(st.floats(0.5, 60.0), min_size=1,
                                                      max_size=3).map(np.array)),
    "length": st.floats(1.0, 500.0),
    "seed": st.integers(0, 2 ** 63 - 1),
    "gd_n0": st.one_of(st.none(), st.floats(1e-7, 1e-2)),
    "bound": st.sampled_from(["mean", "upper"]),
    "band": st.tuples(st.floats(0.005, 0.5), st.floats(0.6, 10.0)),
    "spacing": st.one_of(st.none(), st.floats(0.01, 0.05)),
}
"""Values of each ISO8608 field that make sense alone (not always together)."""
ISO8608_FIELDS = tuple(SENSIBLE_ISO8608)


def construct_or_name_a_field(build, fields):
    """The road ``build()`` makes, or None after a ParameterError naming one of ``fields``."""
    try:
        return build()
    except ParameterError as error:
        assert any(f"`{name}" in str(error) for name in fields), str(error)
        return None


def evaluate_or_name_a_field(road, fields):
    """Displacement and velocity of ``road`` on a short grid are finite, or (a batch road)
    raise ParameterError naming one of ``fields``."""
    try:
        time = np.linspace(0.0, min(1.0, float(np.min(road.natural_duration))), 11)
        values = road.displacement(time), road.velocity(time)
    except ParameterError as error:
        assert any(f"`{name}` is an array" in str(error) for name in fields), str(error)
        return
    assert all(np.all(np.isfinite(value)) for value in values)


@settings(max_examples=80)
@given(fields=st.fixed_dictionaries({}, optional={
    name: st.tuples(often, sensible, anything) for name, sensible in SENSIBLE_ISO8608.items()}))
def test_iso8608_fields_give_a_finite_road_or_name_the_field(fields):
    fields = {name: value if sensible else other for name, (sensible, value, other)
              in fields.items()}
    # a smaller memory budget keeps every example fast (the limit itself is what is tested)
    with mock.patch.object(iso8608, "PROFILE_MEMORY_LIMIT", 2 ** 24):
        road = construct_or_name_a_field(lambda: ISO8608(**fields), ISO8608_FIELDS)
        if road is not None:
            evaluate_or_name_a_field(road, ISO8608.batch_fields)


@st.composite
def profile_arrays(draw):
    """(distance, height) of n samples: often a valid profile, else arrays of the same or other
    lengths holding extreme, complex or non-numeric values, or not arrays at all."""
    count = draw(st.integers(4, 10) if draw(often) else st.integers(0, 10))
    sized = {"min_size": count, "max_size": count}
    distance = draw(
        st.lists(st.floats(1e-3, 10.0), **sized).map(np.cumsum) if draw(often) else
        st.one_of(anything, st.lists(st.floats(), **sized).map(np.array),
                  st.lists(st.complex_numbers(), **sized).map(np.array),
                  st.lists(st.lists(small_floats, min_size=2, max_size=2), **sized)))
    height = draw(
        st.lists(st.floats(-0.1, 0.1), **sized) if draw(often) else
        st.one_of(anything, st.lists(st.floats(), **sized),
                  st.lists(st.floats(-0.1, 0.1), max_size=10)))
    return distance, height


@given(arrays=profile_arrays(), sensible_speed=often, speed=anything)
def test_measured_fields_give_a_finite_road_or_name_the_field(arrays, sensible_speed, speed):
    distance, height = arrays
    speed = 10.0 if sensible_speed else speed
    fields = ("distance", "height", "speed")
    road = construct_or_name_a_field(lambda: Measured(distance, height, speed), fields)
    if road is not None:
        evaluate_or_name_a_field(road, Measured.batch_fields)


@given(time=anything)
def test_any_time_gives_a_finite_value_or_names_the_time(time):
    for road in (Measured([0.0, 1.0, 2.0, 3.0], [0.0, 0.1, 0.0, 0.1], speed=1.0),
                 ISO8608(length=50.0)):
        try:
            values = road.displacement(time), road.velocity(time)
        except ParameterError as error:
            assert "time" in str(error), str(error)
            continue
        assert all(np.all(np.isfinite(value)) for value in values)
