"""The reports format what the studies return: no value of the seed's damper is written into
their prose or figure labels, so a change of the parameter set reaches every sentence."""

import ast
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[1]
REPORTS = sorted((ROOT / "src" / "semiactive" / "report").glob("*.py"))
SEED_NUMBERS = re.compile(r"(?<![\d.])(2200|2194\.7|2195\.6|2196|22)(?:\.0)?\s*N s/m"
                          r"|(?<![\d.])(2200|2194\.7)(?![\d.])")
"""The seed's damper coefficients as a literal would write them."""


def _literals(path: pathlib.Path):
    """(line, text) of every string constant of the module, f-string parts included."""
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            yield node.lineno, node.value


def test_no_report_writes_the_seed_damper_as_a_literal():
    found = [f"{path.name}:{line}: {text!r}" for path in REPORTS
             for line, text in _literals(path) if SEED_NUMBERS.search(text)]
    assert not found, "\n".join(found)


def test_the_literal_check_sees_a_literal(tmp_path):
    module = tmp_path / "m.py"
    module.write_text('x = f"the passive 2200 N s/m damper at {v:g}"\ny = "c = 22 N s/m"\n'
                      'z = "GAMT 0.334 at 22.5 Hz"\n')
    assert sorted(line for line, text in _literals(module) if SEED_NUMBERS.search(text)) == [1, 2]
