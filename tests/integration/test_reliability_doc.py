"""docs/reliability.md is a table of faults, each row naming the tests that
show it: every test named there exists (a Python integration test as
module.Class.method, a GoogleTest as Suite.Name), and a row that says it
holds on both middlewares names tests that run on both. Starts no process."""
import importlib
import itertools
import re
import unittest

from barsim_testlib import SOURCE_DIR

DOC = SOURCE_DIR / "docs" / "reliability.md"
UNIT_TESTS = SOURCE_DIR / "tests" / "unit"


def table_rows(text):
    """The rows of the page's tables that have a test column: (cells, line number)."""
    rows, header = [], None
    for number, line in enumerate(text.splitlines(), 1):
        if not line.startswith("|"):
            header = None
            continue
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
        if header is None:
            header = cells
        elif not set("".join(cells)) <= set("-: "):
            rows.append((dict(zip(header, cells)), number))
    return [(cells, number) for cells, number in rows if "test" in cells]


def expand(name):
    """`m.LostProcessOn{Cyclone,Fastdds}.t` as the names it stands for."""
    parts = re.split(r"\{([^}]*)\}", name)
    choices = [[p] if k % 2 == 0 else p.split(",") for k, p in enumerate(parts)]
    return ["".join(c) for c in itertools.product(*choices)]


def gtest_names():
    names = set()
    for path in UNIT_TESTS.rglob("*.cpp"):
        for suite, test in re.findall(r"\bTEST(?:_F|_P)?\(\s*(\w+),\s*(\w+)\)", path.read_text()):
            names.add(f"{suite}.{test}")
    return names


class ReliabilityDocTest(unittest.TestCase):
    def setUp(self):
        self.rows = table_rows(DOC.read_text())

    def test_the_page_has_its_tables(self):
        self.assertGreater(len(self.rows), 50)

    def test_every_test_it_names_exists(self):
        unit = gtest_names()
        for cells, line in self.rows:
            for named in re.findall(r"`([^`]+)`", cells["test"]):
                for name in expand(named):
                    with self.subTest(line=line, test=name):
                        parts = name.split(".")
                        if len(parts) == 3:
                            module = importlib.import_module(parts[0])
                            self.assertTrue(hasattr(getattr(module, parts[1], None), parts[2]),
                                            f"docs/reliability.md:{line}: no test {name}")
                        else:
                            self.assertTrue(name in unit, f"docs/reliability.md:{line}: no unit test {name}")

    def test_a_row_on_both_middlewares_names_tests_that_run_on_both(self):
        for cells, line in self.rows:
            if cells.get("on") != "both":
                continue
            with self.subTest(line=line):
                named = re.findall(r"`([^`]+)`", cells["test"])
                self.assertTrue(any("On{Cyclone,Fastdds}." in n for n in named),
                                f"docs/reliability.md:{line}: a row on both names no test on both middlewares")


if __name__ == "__main__":
    unittest.main()
