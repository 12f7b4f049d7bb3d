"""`semiactive list`: every parameter set, road, damper and law with its parameters, units and
source, read from the components themselves."""

import contextlib
import dataclasses
import io


import semiactive as sa
from semiactive import catalogue, cli
from semiactive.parameter_sets import load


def test_every_component_documents_every_parameter_with_its_unit():
    listed = catalogue.components()
    assert {c.kind for c in listed} == set(catalogue.KINDS)
    undocumented = [(c.name, p.name) for c in listed for p in c.parameters
                    if not p.unit or not p.meaning]
    assert undocumented == []


def test_the_catalogue_holds_the_library():
    names = {c.kind: {x.name for x in catalogue.components(c.kind)} for c in
             catalogue.components()}
    assert set(sa.parameter_sets("all")) == names["parameter-sets"]
    assert {"Chirp", "Step", "ISO8608", "Measured"} <= names["roads"]
    assert {"Linear", "TwoState", "Continuous", "Hydraulic", "Active"} == names["dampers"]
    assert {"Passive", "SignSwitching", "Skyhook", "ClippedLQR", "ActiveLQR"} <= names["laws"]
    hydraulic = next(c for c in catalogue.components("dampers") if c.name == "Hydraulic")
    diameter = next(p for p in hydraulic.parameters if p.name == "piston_diameter")
    assert (diameter.default, diameter.unit) == (0.04, "m")
    assert "10.21595/jve.2020.20578" in hydraulic.source
    seed = next(c for c in catalogue.components("parameter-sets") if c.name == "goszczak2020")
    assert {p.name: p.default for p in seed.parameters}["sprung_mass"] == 350.0


def test_the_half_and_full_car_sets_list_their_body_corners_and_damping():
    listed = {c.name: c for c in catalogue.components("parameter-sets")}
    assert {"ikenaga2000", "ikenaga2000_half"} <= set(listed)
    full = {p.name: p for p in listed["ikenaga2000"].parameters}
    car = sa.parameter_set("ikenaga2000")
    assert (full["roll_inertia"].default, full["roll_inertia"].unit) == (car.roll_inertia,
                                                                         "kg m^2")
    assert full["rear.spring_stiffness"].default == car.rear.spring_stiffness
    assert full["rear.spring_stiffness"].unit == "N/m"
    assert full["front.unsprung_mass"].meaning.startswith("front corners: ")
    damping = dict(zip(car.corner_names, load("ikenaga2000").damping))
    assert {name: full[f"damping.{name}"].default for name in car.corner_names} == damping
    assert "front" not in full and "10.1109/ACC.2000.876977" in listed["ikenaga2000"].source
    half = {p.name: p for p in listed["ikenaga2000_half"].parameters}
    assert set(half) >= {"pitch_inertia", "front.tyre_stiffness", "damping.front",
                         "damping.rear"} and "roll_inertia" not in half
    assert half["front.unsprung_mass"].meaning.startswith("front corner: ")


def test_docstring_entries_span_lines_and_share_names():
    @dataclasses.dataclass
    class Example:
        """An example.

        width, height : float - the sides of a rectangle drawn
            on a page [mm]
        ratio : float - a ratio [-]; the unit may also stand inside
        """

        width: float = 1.0
        height: float = 2.0
        ratio: float = 0.5

    assert catalogue.documented_fields(Example) == {
        "width": ("mm", "the sides of a rectangle drawn on a page"),
        "height": ("mm", "the sides of a rectangle drawn on a page"),
        "ratio": ("-", "a ratio [-]; the unit may also stand inside")}


def _run(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(argv)
    return code, out.getvalue(), err.getvalue()


def test_semiactive_list_prints_each_kind_with_units_and_sources():
    code, out, _ = _run(["list"])
    assert code == 0
    for heading in ("Parameter sets", "Roads", "Dampers", "Laws"):
        assert f"\n{heading}\n" in f"\n{out}"
    assert "    piston_diameter = 0.04 [m]  piston diameter D" in out
    assert "    hydraulic.flow_rate = 0.001144 [m^3/s]  its hydraulic damper's" in out
    assert "    soft_damping = 22.0 [N s/m]" in out and "hydraulic damper: Goszczak" in out
    assert "  ikenaga2000_half: Half car" in out
    assert "    damping.rear_left = 1620.0 [N s/m]  nominal passive damper" in out
    assert "Karnopp, Crosby & Harwood 1974" in out and "ISO 8608:2016" in out
    code, laws, _ = _run(["list", "laws"])
    assert code == 0 and laws.startswith("Laws\n") and "Dampers" not in laws


def test_semiactive_list_refuses_an_unknown_kind():
    code, _, err = _run(["list", "road"])
    assert code == 2 and "`kind`='road'" in err and "did you mean 'roads'" in err
