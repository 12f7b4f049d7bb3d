"""ISO 8608 roughness: class table, PSD formulas, generated profiles, the ISO8608 road."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.integrate
import scipy.signal

from semiactive import iso8608
from semiactive.exceptions import ParameterError
from semiactive.roads.random import ISO8608

# ISO 8608 class table, Gd(n0) in 1e-6 m^3 (lower, geometric mean, upper), as given in the
# project's reference notes (shared/reference/standards.md, section 1).
STANDARD_TABLE = {
    "A": (None, 16, 32), "B": (32, 64, 128), "C": (128, 256, 512), "D": (512, 1024, 2048),
    "E": (2048, 4096, 8192), "F": (8192, 16384, 32768), "G": (32768, 65536, 131072),
    "H": (131072, 262144, None),
}
N0 = 0.1
BAND = (0.011, 2.83)


def test_class_table_equals_the_standard():
    table = iso8608.class_table()
    assert list(table) == list(STANDARD_TABLE)
    for letter, limits in STANDARD_TABLE.items():
        for bound, value in zip(("lower", "mean", "upper"), limits):
            if value is None:
                assert getattr(table[letter], bound) is None
                with pytest.raises(ParameterError, match=f"class {letter} has no {bound}"):
                    iso8608.class_psd_level(letter, bound)
            else:
                assert iso8608.class_psd_level(letter, bound) == pytest.approx(value * 1e-6,
                                                                             rel=1e-12)


def test_default_bound_is_the_geometric_mean():
    for letter in "BCDEFG":
        row = iso8608.class_table()[letter]
        assert iso8608.class_psd_level(letter) == pytest.approx(math.sqrt(row.lower * row.upper))


@pytest.mark.parametrize("level, letter", [(10e-6, "A"), (32e-6, "B"), (500e-6, "C"),
                                           (3000e-6, "E"), (1.0, "H")])
def test_classify_level_uses_the_limits(level, letter):
    assert iso8608.classify_level(level) == letter


def test_displacement_psd_spatial_form():
    gd = 256e-6
    assert iso8608.displacement_psd(N0, gd) == pytest.approx(gd)
    assert iso8608.displacement_psd(2 * N0, gd) == pytest.approx(gd / 4)
    assert iso8608.displacement_psd(2 * N0, gd, waviness=3.0) == pytest.approx(gd / 8)


def test_angular_form_conversion():
    assert iso8608.angular_psd_level(1.0) == pytest.approx(0.06283, rel=1e-4)
    assert iso8608.spatial_psd_level(iso8608.angular_psd_level(256e-6)) == pytest.approx(256e-6)
    # Gd(Omega) = Gd(n) / (2 pi) at Omega = 2 pi n, for any n
    n = np.array([0.02, 0.3, 2.0])
    angular = iso8608.angular_psd_level(256e-6) * (2 * np.pi * n) ** -2
    np.testing.assert_allclose(angular, iso8608.displacement_psd(n, 256e-6) / (2 * np.pi))


@pytest.mark.parametrize("waviness", [1.0, 2.0, 2.5])
def test_band_variance_is_the_psd_integral(waviness):
    expected, _ = scipy.integrate.quad(
        lambda n: iso8608.displacement_psd(n, 256e-6, waviness), *BAND, limit=200)
    assert iso8608.band_variance(256e-6, *BAND, waviness) == pytest.approx(expected, rel=1e-8)
    if waviness == 2.0:
        assert iso8608.band_variance(256e-6, *BAND) == pytest.approx(
            256e-6 * N0 ** 2 * (1 / BAND[0] - 1 / BAND[1]), rel=1e-12)


def test_octave_bands_of_the_default_band():
    edges = iso8608.octave_bands()
    assert edges.size == 9
    assert edges[0] == BAND[0] and edges[-1] == pytest.approx(BAND[1])
    np.testing.assert_allclose(edges[1:] / edges[:-1], 2.0, rtol=2e-3)


def test_generated_psd_matches_target_in_every_octave_band():
    gd = iso8608.class_psd_level("C")
    edges = iso8608.octave_bands()
    ratios = []
    for seed in range(10):
        distance, height = iso8608.generate_profile(gd, 4000.0, 0.04, seed)
        frequency, psd = iso8608.estimate_psd(distance, height, segment_length=1000.0)
        ratios.append([np.mean(psd[inside] / iso8608.displacement_psd(frequency[inside], gd))
                       for inside in ((frequency >= low) & (frequency < high)
                                      for low, high in zip(edges[:-1], edges[1:]))])
    deviation = np.abs(np.mean(ratios, axis=0) - 1.0)
    assert deviation.max() < 0.15, deviation


def test_generated_profile_has_no_power_outside_the_band():
    distance, height = iso8608.generate_profile(256e-6, 2000.0, 0.05, seed=3)
    spectrum = np.abs(np.fft.rfft(height)) ** 2   # 2000 m is one whole period here
    frequency = np.fft.rfftfreq(height.size, 0.05)
    outside = (frequency < BAND[0]) | (frequency > BAND[1])
    assert spectrum[outside].sum() < 1e-20 * spectrum.sum()


@pytest.mark.parametrize("road_class", ["A", "C", "E"])
def test_generated_rms_matches_band_variance(road_class):
    gd = iso8608.class_psd_level(road_class)
    target = math.sqrt(iso8608.band_variance(gd, *BAND))
    for seed in range(5):
        _, height = iso8608.generate_profile(gd, 2000.0, 0.04, seed)
        assert np.std(height) == pytest.approx(target, rel=0.03)


def test_variance_over_a_whole_period_is_exact():
    # each harmonic carries the PSD integral over its share of the band
    _, height = iso8608.generate_profile(256e-6, 3000.0, 0.05, seed=5, band=(0.02, 1.5))
    assert np.var(height) == pytest.approx(iso8608.band_variance(256e-6, 0.02, 1.5), rel=1e-9)


def test_profile_is_reproducible_from_the_seed():
    first = iso8608.generate_profile(256e-6, 500.0, 0.05, seed=7)
    again = iso8608.generate_profile(256e-6, 500.0, 0.05, seed=7)
    other = iso8608.generate_profile(256e-6, 500.0, 0.05, seed=8)
    np.testing.assert_array_equal(first[1], again[1])
    assert abs(np.corrcoef(first[1], other[1])[0, 1]) < 0.5
    assert first[0][0] == 0.0 and first[0][-1] == pytest.approx(500.0)


def test_short_road_keeps_the_lowest_frequencies():
    # shorter than 4 / n_low: generated on a longer period and cut, not squeezed
    distance, height = iso8608.generate_profile(256e-6, 100.0, 0.05, seed=1)
    assert distance[-1] == pytest.approx(100.0)
    assert np.std(height) < math.sqrt(iso8608.band_variance(256e-6, *BAND))


@pytest.mark.parametrize("road_class", list("ABCDE"))
def test_estimate_class_recovers_the_class(road_class):
    gd = iso8608.class_psd_level(road_class)
    distance, height = iso8608.generate_profile(gd, 2000.0, 0.04, seed=11)
    estimate = iso8608.estimate_class(distance, height)
    assert estimate.road_class == road_class
    assert estimate.gd_n0 == pytest.approx(gd, rel=0.15)


def test_estimate_psd_rejects_uneven_spacing():
    distance = np.cumsum(np.linspace(0.01, 0.02, 100))
    with pytest.raises(ParameterError, match="evenly spaced"):
        iso8608.estimate_psd(distance, np.zeros(100))


@pytest.mark.parametrize("speed", [10.0, 40.0])
def test_road_velocity_psd_is_white_at_the_iso_level(speed):
    road = ISO8608(road_class="C", speed=speed, length=2000.0, seed=2)
    rate = 25 * speed * BAND[1]
    time = np.arange(0.0, road.natural_duration, 1.0 / rate)
    frequency, psd = scipy.signal.welch(road.velocity(time), fs=rate, nperseg=2 ** 14)
    flat = (frequency > 4 * speed * BAND[0]) & (frequency < 0.5 * speed * BAND[1])
    expected = 4 * np.pi ** 2 * N0 ** 2 * road.level * speed
    assert np.mean(psd[flat]) == pytest.approx(expected, rel=0.10)


def test_iso8608_interpolates_its_profile_and_velocity_is_the_derivative():
    road = ISO8608(road_class="D", speed=20.0, length=300.0, seed=4)
    distance, height = road.profile.distance, road.profile.height
    np.testing.assert_allclose(road.displacement(distance[::50] / road.speed), height[::50],
                               rtol=0, atol=1e-14)
    time = np.random.default_rng(0).uniform(0.01, road.natural_duration - 0.01, 200)
    step = 1e-6
    slope = (road.displacement(time + step) - road.displacement(time - step)) / (2 * step)
    velocity = road.velocity(time)
    np.testing.assert_allclose(slope, velocity, rtol=0, atol=1e-6 * np.abs(velocity).max())


def test_iso8608_defaults_and_level():
    road = ISO8608()
    assert road.level == 256e-6
    assert road.natural_duration == pytest.approx(80.0)
    assert road.sample_spacing == pytest.approx(1 / (8 * 2.83))
    assert ISO8608(road_class="B", bound="upper").level == 128e-6
    assert ISO8608(road_class="B", gd_n0=1e-4).level == 1e-4
    assert road.breakpoints() == ()


def test_time_beyond_the_road_raises():
    road = ISO8608(speed=25.0, length=100.0)
    road.displacement([0.0, 4.0])
    with pytest.raises(ParameterError, match=r"time 4\.5 s .*lengthen the road"):
        road.displacement([1.0, 4.5])
    with pytest.raises(ParameterError, match="time -1.0 s"):
        road.velocity(-1.0)


def test_batch_fields_and_scalar_copies():
    batch = ISO8608(speed=[10.0, 20.0], seed=np.array([1, 2]), gd_n0=[1e-4, 2e-4])
    assert set(ISO8608.batch_fields) >= {"speed", "seed"}
    assert batch.seed.dtype == np.int64
    slow = dataclasses.replace(batch, speed=10.0, seed=1, gd_n0=1e-4)
    fast = dataclasses.replace(slow, speed=30.0)
    assert slow.profile is fast.profile   # a speed sweep shares the generated profile
    x = 50.0
    assert slow.displacement(x / 10.0) == pytest.approx(fast.displacement(x / 30.0), abs=1e-15)
    assert fast.velocity(1.0) != slow.velocity(1.0)
    with pytest.raises(ParameterError, match="`seed` is an array"):
        batch.displacement(0.0)
    # simulate's batch table holds seeds as floats: an integral float is the same seed
    assert dataclasses.replace(slow, seed=1.0).seed == 1


@pytest.mark.parametrize("kwargs, match", [
    ({"road_class": "CC"}, r"road_class.*did you mean 'C'"),
    ({"road_class": "c"}, r"road_class.*did you mean 'C'"),
    ({"road_class": "Z"}, "road_class"),
    ({"bound": "median"}, "bound"),
    ({"road_class": "A", "bound": "lower"}, "no lower limit"),
    ({"speed": 0.0}, "speed"),
    ({"speed": [10.0, -1.0]}, "speed"),
    ({"length": -5.0}, "length"),
    ({"length": [100.0, 200.0]}, "length"),
    ({"band": (2.83, 0.011)}, "band"),
    ({"band": (0.5, 0.5)}, "band"),
    ({"band": (0.011,)}, "band"),
    ({"band": (-0.1, 2.0)}, r"band\[0\]"),
    ({"seed": -1}, "seed"),
    ({"seed": 1.5}, "seed"),
    ({"gd_n0": 0.0}, "gd_n0"),
    ({"spacing": 0.2}, "spacing"),
])
def test_bad_parameters_name_the_argument(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        ISO8608(**kwargs)


def test_generate_profile_checks_its_arguments():
    with pytest.raises(ParameterError, match="spacing.*Nyquist"):
        iso8608.generate_profile(256e-6, 100.0, 0.2, 1)
    with pytest.raises(ParameterError, match="length"):
        iso8608.generate_profile(256e-6, 0.0, 0.05, 1)
    with pytest.raises(ParameterError, match="band"):
        iso8608.band_variance(256e-6, 2.0, 1.0)
    with pytest.raises(ParameterError, match=r"did you mean 'C'"):
        iso8608.class_psd_level("c")


def test_seeded_realisations_are_unchanged():
    # stored numbers: the synthesis must give these bits for these arguments forever
    _, height = iso8608.generate_profile(256e-6, 500.0, 0.05, seed=7)
    assert height.size == 10001
    assert height[[0, 1, 2500, 9999, 10000]].tolist() == [
        0.000731137105088545, 0.0007891192171921548, -0.019939138782455092,
        0.0005712836028831885, 0.0006620731543598346]
    road = ISO8608(road_class="C", speed=20.0, length=300.0, seed=4)
    time = np.array([0.0, 0.123, 7.5, 14.99])
    assert road.displacement(time).tolist() == [
        0.005931584552190838, 0.01671628970567443, 0.004977448994998496,
        -0.00017920619812593062]
    assert road.velocity(time).tolist() == [
        0.42542728960271103, -0.023411768500516895, -0.3242079422062102, 0.2110132031263332]


def test_a_road_too_long_to_synthesise_is_refused_up_front():
    # 100,000 km for a 1 s run: refused at once with the length that is needed, not a
    # MemoryError after a minute
    with pytest.raises(ParameterError, match=r"`length`=100000000.0 m .*needs only length = "
                                             r"v T .*use length <= 2.964e\+05 m"):
        ISO8608(road_class="C", speed=25.0, length=1e8, seed=1)
    with pytest.raises(ParameterError, match="PROFILE_MEMORY_LIMIT"):
        iso8608.generate_profile(256e-6, 1e8, 0.05, seed=1)
    ISO8608(length=2.9e5)   # under the budget: constructs (the profile is made when read)
    with pytest.raises(ParameterError, match="1 GiB budget"):
        ISO8608(length=3e5)


@pytest.mark.parametrize("kwargs, match", [
    ({"length": 1e-300}, r"`length`=1e-300 m gives 1 profile samples.*at least 4"),
    ({"length": 1e300}, r"`length`=1e\+300 m"),
    ({"spacing": 5e-324}, r"`length`=2000.0 m at a spacing of 4.941e-324 m"),
    ({"band": (1e-300, 2.83)}, r"`band`\[0\]=1e-300 cycles/m needs 4 / \(n_low spacing\)"),
    ({"band": (1.0, 1e308)}, r"a lower `band`\[1\] allows one"),
    ({"band": (1.0, 1.0 + 1e-12)}, "narrower than the frequency resolution"),
    ({"band": (0.011, np.nan)}, r"band\[1\]"),
    ({"band": "ab"}, r"band\[0\]"),
    ({"speed": 1e300}, r"`speed`=1e\+300 .*sensible range of a speed"),
    ({"speed": [25.0, 1e300]}, r"`speed`=an array .* 1e\+300 .*sensible range"),
    ({"speed": 1e-320}, "`speed`=1e-320 .*sensible range of a speed"),
    ({"speed": 1j}, "speed"),
    ({"gd_n0": 1e308}, r"`gd_n0`=1e\+308 m\^3 gives heights up to ~inf m"),
    ({"gd_n0": 5e-324}, "underflow"),
    ({"road_class": None}, "`road_class`=None is not a class letter"),
    ({"road_class": np.array([1.0, 2.0])}, "is not a class letter"),
    ({"seed": 2 ** 63}, "seed"),
    ({"seed": 2 ** 70}, "seed"),
    ({"seed": [1, [2]]}, "seed"),
    ({"seed": "1"}, "seed"),
])
def test_extreme_parameters_are_refused_at_construction(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        ISO8608(**kwargs)


def test_extreme_psd_arguments_raise_parameter_errors():
    with pytest.raises(ParameterError, match="waviness=1000.0"):
        iso8608.band_variance(256e-6, 0.011, 2.83, waviness=1000.0)
    with pytest.raises(ParameterError, match="waviness"):
        iso8608.generate_profile(256e-6, 100.0, 0.05, 1, waviness=1000.0)
    with pytest.raises(ParameterError, match="Gd.Omega0.*waviness"):
        iso8608.angular_psd_level(256e-6, waviness=5000.0)
    with pytest.raises(ParameterError, match=r"Gd\(n0\).*waviness"):
        iso8608.spatial_psd_level(1e-5, waviness=5000.0)
    with pytest.raises(ParameterError, match=r"Gd\(n\).*waviness"):
        iso8608.displacement_psd(1e-3, 1.0, waviness=1000.0)
    assert iso8608.displacement_psd(1e3, 1.0, waviness=1000.0) == 0.0   # harmless underflow
    with pytest.raises(ParameterError, match="ratio beyond float64"):
        iso8608.octave_bands((1e-300, 1e300))
    with pytest.raises(ParameterError, match="PROFILE_MEMORY_LIMIT"):
        iso8608.generate_profile(256e-6, 100.0, 0.05, 1, band=(1e-300, 2.83))
    with pytest.raises(ParameterError, match="`seed` must be one integer"):
        iso8608.generate_profile(256e-6, 100.0, 0.05, [1, 2])
    with pytest.raises(ParameterError, match="`length` must be one number"):
        iso8608.generate_profile(256e-6, [100.0, 200.0], 0.05, 1)
    with pytest.raises(ParameterError, match="`gd_n0` must be one number"):
        iso8608.band_variance([1e-4, 2e-4], 0.011, 2.83)


@pytest.mark.parametrize("height, match", [
    (np.r_[np.zeros(15), np.nan], "must be finite"),
    (np.zeros(16) + 1e-3j, "arrays of real numbers"),
    (["a"] * 16, "arrays of real numbers"),
    (np.zeros(12), "same length >= 8"),
])
def test_estimates_refuse_profiles_that_mean_nothing(height, match):
    with pytest.raises(ParameterError, match=match):
        iso8608.estimate_class(0.05 * np.arange(16), height)
