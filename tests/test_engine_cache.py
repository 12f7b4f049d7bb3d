"""The compiled code is keyed on everything it compiles: an edit of a law, of the hydraulic
force law the kernel inlines from another file, or of the summary table is seen by the
next process (on a copy of the package, with its own cache directory); a kernel is compiled
by a worker process and run from the cache; a second copy of the same source (a fresh clone
or install) loads the kernels the first compiled; and a kernel loaded from the cache gives
the bits of a process that compiled it itself (sweeps promise the same bits in-process and
on a cluster, whose workers load cached kernels)."""

import json
import pathlib
import shutil
import subprocess
import sys

import pytest

import semiactive

PACKAGE = pathlib.Path(semiactive.__file__).resolve().parent

SCRIPT = r"""
import json, sys
import numpy as np
import semiactive as sa
import semiactive.engine.build
from semiactive.simulate import compile_ahead
semiactive.engine.build.COMPILE_IN_WORKER = sys.argv[1:] != ["here"]
submitted = []  # the compilations handed to a worker process
_submit = semiactive.engine.build._submit
semiactive.engine.build._submit = lambda *a: submitted.append(a) or _submit(*a)
car = sa.parameter_set("goszczak2020")
road = sa.roads.Chirp(end_frequency=1.5)
if sys.argv[1:] == ["ahead"]:  # both kernels compiled at once by two workers, nothing run
    compile_ahead(car, sa.dampers.TwoState(22.0, 2200.0), sa.control.SignSwitching(), road,
                  dt=1e-3, signals=["wheel_acceleration"])
    compile_ahead(car, sa.dampers.Hydraulic(critical_flow_number=1e6),
                  sa.control.SignSwitching(), road, dt=1e-3, signals=[])
    assert len(semiactive.engine.build._AHEAD) == 2
    assert semiactive.engine.build.compiling()  # a fresh cache: both under way
seed = sa.simulate(car, sa.dampers.TwoState(22.0, 2200.0), sa.control.SignSwitching(), road,
                   dt=1e-3, signals=["wheel_acceleration"])
hydraulic = sa.simulate(car, sa.dampers.Hydraulic(critical_flow_number=1e6),
                        sa.control.SignSwitching(), road, dt=1e-3, signals=[])
print(json.dumps({
    "package": sa.__file__,
    "seed": float(seed.summary["body_acceleration_rms"][0]),
    "hydraulic": float(hydraulic.summary["body_acceleration_rms"][0]),
    "every_metric": {key: [float(seed.summary[key][0]), float(hydraulic.summary[key][0])]
                     for key in seed.summary},
    "keys": sorted(seed.summary),
    "wheel_rms": float(np.sqrt(np.mean(seed["wheel_acceleration"] ** 2))),
    "wheel_summary": float(seed.summary["wheel_acceleration_rms"][0])
    if "wheel_acceleration_rms" in seed.summary else None,
    "ahead_left": len(semiactive.engine.build._AHEAD),
    "compiling": semiactive.engine.build.compiling(),  # nothing left under way
    "submitted": len(submitted),
    "compiled_here": sum(sum(module.run_block.stats.cache_misses.values())
                         for name, module in list(sys.modules.items())
                         if name.startswith("semiactive._generated."))}))
"""


def _run(root, cache, *arguments):
    completed = subprocess.run(
        [sys.executable, "-c", SCRIPT, *arguments], capture_output=True, text=True, check=True,
        env={"PYTHONPATH": str(root), "SEMIACTIVE_CACHE_DIR": str(cache), "PATH": "/usr/bin"})
    return json.loads(completed.stdout.strip().splitlines()[-1])


def _edit(path, old, new):
    text = path.read_text()
    assert old in text, f"{old!r} not in {path.name}: update this test with the code"
    path.write_text(text.replace(old, new))


def test_every_edit_is_seen_by_the_next_run(tmp_path):
    root = tmp_path / "src"
    shutil.copytree(PACKAGE, root / "semiactive",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    copy = root / "semiactive"
    cache = tmp_path / "cache"
    before = _run(root, cache)
    assert before["package"].startswith(str(root))
    assert before["wheel_summary"] is None
    assert before["compiled_here"] == 0  # compiled by a worker, run from the cache
    assert before["submitted"] == 2
    again = _run(root, cache)  # warm cache: the same numbers, every bit of every metric
    assert again == {**before, "submitted": 0}
    # a fresh clone or install of the same source elsewhere: the same cache directory (keyed
    # on the source, not on where it lies), and its kernels load without compiling
    clone = tmp_path / "clone"
    shutil.copytree(copy, clone / "semiactive",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    fresh = _run(clone, cache)
    assert fresh["package"].startswith(str(clone))
    assert fresh == {**before, "package": fresh["package"], "submitted": 0}
    # a cache copied to another path: numba keys a kernel's cache files on the generated
    # module's path, so it does not load the copied ones; workers compile them again, and the
    # running process does not take them for cached and compile them all itself
    shutil.copytree(cache, tmp_path / "cache-copied")
    assert _run(root, tmp_path / "cache-copied") == before
    here = _run(root, tmp_path / "cache-here", "here")  # compiled in the running process
    assert here["compiled_here"] == 2
    assert {**here, "compiled_here": 0} == {**before, "submitted": 0}
    ahead = _run(root, tmp_path / "cache-ahead", "ahead")  # compiled ahead, then waited for
    assert ahead == before  # every bit, nothing compiled here, no compilation left waiting

    # a law: the seed's switching function with its sign flipped
    _edit(copy / "control" / "seed.py", "return m[DEFLECTION] * m[DEFLECTION_VELOCITY]",
          "return -m[DEFLECTION] * m[DEFLECTION_VELOCITY]")
    flipped = _run(root, cache)
    assert flipped["seed"] != pytest.approx(before["seed"], rel=1e-3)
    assert flipped["hydraulic"] != pytest.approx(before["hydraulic"], rel=1e-6)  # its law too

    # a function the kernel inlines from another file: the near-laminar series, which the
    # seed's hydraulic damper (critical flow number 1e6) runs on
    _edit(copy / "hydraulics.py", "    q0 = 0.5 * density * active_area * scale",
          "    q0 = 1.0 * density * active_area * scale")
    doubled = _run(root, cache)
    assert doubled["hydraulic"] != pytest.approx(before["hydraulic"], rel=1e-3)

    # a new summary metric: one entry in the table
    _edit(copy / "signals.py", '    "damper_power": ("mean", "peak"),\n',
          '    "damper_power": ("mean", "peak"),\n    "wheel_acceleration": ("rms", "peak"),\n')
    extended = _run(root, cache)
    assert "wheel_acceleration_rms" in extended["keys"]
    assert extended["wheel_summary"] == pytest.approx(extended["wheel_rms"], rel=1e-12)


def test_compile_ahead_checks_its_arguments_and_starts_nothing_without_a_kernel():
    from semiactive.engine import build
    from semiactive.exceptions import ParameterError
    from semiactive.simulate import compile_ahead

    car = semiactive.parameter_set("goszczak2020")
    damper, law = semiactive.dampers.TwoState(22.0, 2200.0), semiactive.control.SignSwitching()
    road = semiactive.roads.Chirp()
    with pytest.raises(TypeError, match="duraton"):  # a misspelt option, as simulate's
        compile_ahead(car, damper, law, road, duraton=1.0)
    with pytest.raises(ParameterError, match="no_such_signal"):  # checked as simulate does
        compile_ahead(car, damper, law, road, signals=["no_such_signal"])
    waiting = dict(build._AHEAD)
    compile_ahead(car, damper, law, road, method="reference")  # no kernel to compile
    assert build._AHEAD == waiting
