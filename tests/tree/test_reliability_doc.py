"""docs/reliability.md's table of bad-input cases stays true to the tests: every row names tests
that exist, and every test of the reliability suite has its row."""
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "reliability.md"
SUITE = ["experiments/cli/test_full_disk.py", "experiments/cli/test_corrupt_files.py",
         "experiments/cli/test_bad_input.py"]
PY_REF = re.compile(r"`([\w/]+\.py)::(\w+)`")
CC_REF = re.compile(r"`(\w+)\.(\w+)`")


def table_rows():
    text = DOC.read_text()
    section = text.split("## Cases", 1)[1].split("\n## ", 1)[0]
    return [line for line in section.splitlines() if line.startswith("| ") and "---" not in line][1:]


def cc_tests():
    names = set()
    for path in (ROOT / "tests").rglob("*.cc"):
        for suite, name in re.findall(r"TEST(?:_F|_P)?\((\w+),\s*(\w+)\)", path.read_text()):
            names.add((suite, name))
    return names


def test_every_row_names_tests_that_exist():
    rows = table_rows()
    assert len(rows) >= 20
    known_cc = cc_tests()
    for row in rows:
        test_cell = row.rstrip(" |").rsplit("|", 1)[1]
        py, cc = PY_REF.findall(test_cell), CC_REF.findall(test_cell)
        assert py or cc, f"a row names no test: {row}"
        for path, name in py:
            source = (ROOT / "tests" / path).read_text()
            assert f"def {name}(" in source, f"{path}::{name} (docs/reliability.md) does not exist"
        for suite, name in cc:
            assert (suite, name) in known_cc, f"{suite}.{name} (docs/reliability.md) does not exist"


def test_every_reliability_test_has_a_row():
    cell_text = "\n".join(table_rows())
    for path in SUITE:
        for name in re.findall(r"^def (test_\w+)\(", (ROOT / "tests" / path).read_text(), re.M):
            assert f"`{path}::{name}`" in cell_text, f"{path}::{name} has no row in {DOC.name}"
