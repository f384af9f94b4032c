"""The docs as references: no sentence of the repository speaks of the
project's tracker (issues, their numbers); every code location that
docs/errata.md and docs/model.md name exists, with the symbol named beside
it; every section of a doc that a file names (`runtime.md, "How a run
ends"`) exists; every core .cpp names at its top the equations it
implements, or says why it implements none. Starts no process."""
import re
import subprocess
import unittest
from pathlib import Path

from barsim_testlib import SOURCE_DIR

# Words that speak of a tracker's entries rather than of the project: "the
# issue", "issue 12", "#30", "the third issue", "pull request 7". The verb
# ("the supervisor issues every event") is not matched.
ORDINAL = r"(?:first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth|last|\d+(?:st|nd|rd|th))"
TRACKER_WORDING = re.compile("|".join([
    rf"\b(?:the|this|that|an|earlier|later|previous|next|same|{ORDINAL})\s+issue(?:s|'s)?\b",
    r"\bissue'?s?\s*(?:no\.?\s*)?#?\d",
    r"(?<![\w&#/])#\d{1,5}(?![\w])",
    r"\b(?:pull request|merge request|PR|ticket|bug)\s*#?\d",
]), re.IGNORECASE)

SOURCE_SUFFIXES = {".cpp", ".hpp", ".h", ".py", ".sh", ".md", ".cmake", ".txt", ".toml", ".xml",
                   ".idl", ".yml", ".yaml", ".json", ".in"}

# docs/errata.md and docs/model.md: a backticked repository path, and the
# backticked names beside it.
PATH_TOKEN = re.compile(r"`((?:[\w.-]+/)*[\w.-]+\.(?:cpp|hpp|h|py|sh|toml|idl|xml))`")
DIR_HEADING = re.compile(r"^#+ .*\(`((?:[\w-]+/)+)`\)")
NAME = r"[A-Za-z_]\w*(?:::[A-Za-z_]\w*)?"
# `file` `name`[, `name`]...: a table cell naming a function in a file.
NAMES_AFTER_FILE = re.compile(rf"`([\w./-]+\.(?:cpp|hpp|py))`((?:,?\s*`{NAME}`)+)")
# `name` in `file`, `name` (`file`): a sentence naming a function in a file.
NAME_BEFORE_FILE = re.compile(
    rf"`({NAME})`(?:\s+\(with `({NAME})`\))?,?\s+(?:in\s+|\(\s*)`([\w./-]+\.(?:cpp|hpp|py))`")
# `Suite.Name`: a GoogleTest the doc cites.
GTEST_NAME = re.compile(r"`([A-Z]\w*\.[A-Z]\w*)`")

# A doc's section named by a file: docs/runtime.md, "How a run ends", docs/runtime.md ("How a run
# ends"), [runtime.md](runtime.md), "How a run ends".
SECTION_REFERENCE = re.compile(r'\b([a-z]+\.md)\]?(?:\([^)]*\))?(?:,\s*|\s+\(?)"([^"]+)"')
EQUATION_CITATION = re.compile(r"\b(?:paper|companion)\b[^.]*?\beqs?\.\s*\d+", re.IGNORECASE | re.DOTALL)
NO_EQUATION = re.compile(r"\bno equation\b", re.IGNORECASE)


def tracked_files():
    listing = subprocess.run(["git", "ls-files", "-z"], cwd=SOURCE_DIR, capture_output=True,
                             check=True).stdout.decode().split("\0")
    return [SOURCE_DIR / name for name in listing if name and (SOURCE_DIR / name).is_file()]


def tracker_wording(paths):
    """Every line of the given files that speaks of the tracker, as file:line: text."""
    found = []
    for path in paths:
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue
        for number, line in enumerate(text.splitlines(), 1):
            if TRACKER_WORDING.search(line):
                found.append(f"{path.relative_to(SOURCE_DIR)}:{number}: {line.strip()}")
    return found


def resolve(token, directory):
    """A path as a doc names it: from the repository's root, else in the
    directory the doc's context gives (its section, or the path before it)."""
    for base in ([SOURCE_DIR] + ([SOURCE_DIR / directory] if directory else [])):
        if (base / token).is_file():
            return base / token
    return None


def code_locations(doc):
    """The code locations a doc names: (line, path token, directory, names the path must contain).
    A name and its file may be on consecutive lines; the pair belongs to the line the name is on."""
    lines = doc.read_text().splitlines()
    locations, section_dir = [], None
    for number, line in enumerate(lines, 1):
        heading = DIR_HEADING.match(line)
        if line.startswith("#"):
            section_dir = heading.group(1) if heading else None
        joined = line + " " + (lines[number] if number < len(lines) else "")
        named = {}
        for match in NAMES_AFTER_FILE.finditer(line):
            named.setdefault(match.group(1), []).extend(re.findall(NAME, match.group(2)))
        for match in NAME_BEFORE_FILE.finditer(joined):
            if match.start() < len(line):
                named.setdefault(match.group(3), []).extend(n for n in match.group(1, 2) if n)
        directory = section_dir
        tokens = PATH_TOKEN.findall(line)
        tokens += [t for t in named if t not in tokens]
        for token in tokens:
            locations.append((number, token, directory, named.get(token, [])))
            if "/" in token:
                directory = str(Path(token).parent)
    return locations


def gtest_names():
    names = set()
    for path in (SOURCE_DIR / "tests" / "unit").rglob("*.cpp"):
        for suite, test in re.findall(r"\bTEST(?:_F|_P)?\(\s*(\w+),\s*(\w+)\)", path.read_text()):
            names.add(f"{suite}.{test}")
    return names


def first_comment_block(text):
    """The comment lines a C++ file opens with (after blank lines)."""
    block = []
    for line in text.splitlines():
        if line.startswith("//"):
            block.append(line[2:].strip())
        elif block or line.strip():
            break
    return " ".join(block)


def section_references(paths):
    """(file:line, doc, section) for every doc section a file names; a name may run over a line break
    (and the comment marks that continue it)."""
    found = []
    for path in paths:
        try:
            lines = path.read_text().splitlines()
        except UnicodeDecodeError:
            continue
        for number, line in enumerate(lines, 1):
            following = lines[number] if number < len(lines) else ""
            joined = line + " " + re.sub(r"^\s*(?:///?|#|\*)?\s*", "", following)
            for match in SECTION_REFERENCE.finditer(joined):
                # `docs/reliability.md, "A section" in docs/bridge.md`: the section is bridge.md's.
                elsewhere = re.match(r"\s+in\s+(?:docs/)?([a-z]+\.md)", joined[match.end():])
                doc = elsewhere.group(1) if elsewhere else match.group(1)
                if match.start() < len(line):
                    found.append((f"{path.relative_to(SOURCE_DIR)}:{number}", doc, match.group(2)))
    return found


def headings(doc):
    return [re.sub(r"[`*]", "", line.lstrip("#").strip()) for line in doc.read_text().splitlines()
            if line.startswith("#")]


class NoTrackerWordingTest(unittest.TestCase):
    def test_no_file_speaks_of_issues_or_numbers_them(self):
        this_file = Path(__file__).resolve()
        paths = [p for p in tracked_files() if p.suffix in SOURCE_SUFFIXES or p.name == "CMakeLists.txt"]
        found = tracker_wording(p for p in paths if p.resolve() != this_file)
        if found:
            self.fail("these lines speak of the tracker, not of the project:\n" + "\n".join(found))

    def test_the_wording_it_looks_for_is_found(self):
        for line in ["as the issue asks", "see issue 12", "fixed in #30", "the third issue's table",
                     "upstream pull request 1657"]:
            with self.subTest(line=line):
                self.assertRegex(line, TRACKER_WORDING)
        for line in ["the supervisor issues every event", "color #202020", "issues setpoints",
                     "a # comment", "item 3 of the list", "#include <cmath>"]:
            with self.subTest(line=line):
                self.assertNotRegex(line, TRACKER_WORDING)


class SectionReferencesTest(unittest.TestCase):
    def test_every_section_a_file_names_exists(self):
        docs = {path.name: headings(path) for path in (SOURCE_DIR / "docs").glob("*.md")}
        docs["README.md"] = headings(SOURCE_DIR / "README.md")
        this_file = Path(__file__).resolve()
        references = [r for r in section_references(p for p in tracked_files() if p.resolve() != this_file)
                      if r[1] in docs]
        self.assertGreater(len(references), 20)
        for where, doc, section in references:
            with self.subTest(where=where, section=section):
                name = re.sub(r"[`*]", "", section)
                self.assertTrue(any(h == name or h.startswith(name + ":") for h in docs[doc]),
                                f"{where}: {doc} has no section \"{section}\"")


class CodeLocationsTest(unittest.TestCase):
    def check(self, doc_name):
        doc = SOURCE_DIR / "docs" / doc_name
        locations = code_locations(doc)
        self.assertGreater(len(locations), 5, f"{doc_name} names no code")
        for line, token, directory, names in locations:
            where = f"docs/{doc_name}:{line}"
            with self.subTest(where=where, path=token):
                path = resolve(token, directory)
                self.assertIsNotNone(path, f"{where}: no file {token}" + (f" (nor {directory}/{token})"
                                                                          if directory else ""))
                text = path.read_text()
                for name in names:
                    for part in name.split("::"):
                        self.assertTrue(re.search(rf"\b{part}\b", text), f"{where}: {token} has no {name}")

    def test_every_unit_test_the_errata_cite_exists(self):
        unit = gtest_names()
        lines = (SOURCE_DIR / "docs" / "errata.md").read_text().splitlines()
        cited = [(n, name) for n, line in enumerate(lines, 1) for name in GTEST_NAME.findall(line)]
        self.assertGreater(len(cited), 20)
        for line, name in cited:
            with self.subTest(line=line, test=name):
                self.assertIn(name, unit, f"docs/errata.md:{line}: no unit test {name}")

    def test_every_location_in_the_errata_exists(self):
        self.check("errata.md")

    def test_every_location_in_the_model_exists(self):
        self.check("model.md")

    def test_it_reads_the_functions_named_beside_a_file(self):
        locations = code_locations(SOURCE_DIR / "docs" / "errata.md")
        self.assertIn(("core/model/dynamics.hpp", ["thrust_from_input"]),
                      [(token, names) for _, token, _, names in locations])


class CoreEquationHeadersTest(unittest.TestCase):
    def test_every_core_cpp_cites_its_equations_or_says_why_none(self):
        files = sorted((SOURCE_DIR / "core").rglob("*.cpp"))
        self.assertGreater(len(files), 20)
        for path in files:
            with self.subTest(file=str(path.relative_to(SOURCE_DIR))):
                block = first_comment_block(path.read_text())
                self.assertTrue(EQUATION_CITATION.search(block) or NO_EQUATION.search(block),
                                f"{path.relative_to(SOURCE_DIR)}:1: its first comment block cites no "
                                f"equation (\"paper eq. N\" or \"companion eq. N\") and does not say "
                                f"\"no equation\" and why")

    def test_the_model_maps_equations_to_files(self):
        text = (SOURCE_DIR / "docs" / "model.md").read_text()
        section = text.split("## Equations and files", 1)
        self.assertEqual(len(section), 2, "docs/model.md has no section \"Equations and files\"")
        table = [line for line in section[1].splitlines() if line.startswith("| ")]
        cited = " ".join(table)
        for path in sorted((SOURCE_DIR / "core").rglob("*.cpp")):
            block = first_comment_block(path.read_text())
            if EQUATION_CITATION.search(block) and not NO_EQUATION.search(block):
                name = str(path.relative_to(SOURCE_DIR))
                with self.subTest(file=name):
                    self.assertTrue(f"`{name}`" in cited,
                                    f"docs/model.md, \"Equations and files\", has no row for {name}")


if __name__ == "__main__":
    unittest.main()
