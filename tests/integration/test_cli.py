"""barsim analyze and barsim sim as a user runs them."""
import csv
import json
import re
import shlex
import shutil
import subprocess
import unittest

from barsim_testlib import SCENARIOS, SOURCE_DIR, TempDirTestCase, binary, read_json, run

MINIMAL = """
[world]
g = 9.81
[world.bar]
mass = 1.48
inertia = 1.2933
[[world.vehicle]]
id = 1
mass = 2.22
cable_length = 1.45
attachment = 1.0
[[world.vehicle]]
id = 2
mass = 3.53
cable_length = 1.2
attachment = -1.0
[control]
kp_x = 1.0
kd_x = 1.5
kp_y = 1.0
kd_y = 1.5
kp_z = 2.0
kd_z = 2.5
ki_z = 0.5
k_r = {k_r}
bar_mass_estimate = 0.0
"""


class AnalyzeTest(TempDirTestCase):
    def test_json_has_the_documented_keys_and_the_theorem_holds(self):
        result = run([binary("barsim"), "analyze", str(SCENARIOS / "experiment.toml"), "--json"])
        self.assertEqual(result.returncode, 0, result)
        report = json.loads(result.stdout)
        for key in ["gains", "asymmetry", "conditions", "blocks", "jacobian_eigenvalues",
                    "max_eigenvalue_mismatch", "coupling", "hurwitz", "max_real_part"]:
            self.assertIn(key, report)
        self.assertEqual(set(report["gains"]), {"1", "2"})
        for gains in report["gains"].values():
            self.assertEqual(set(gains), {"kp_x", "kd_x", "kp_y", "kd_y", "kp_psi", "kd_psi",
                                          "kp_z", "kd_z", "ki_z", "k_r"})
        self.assertEqual(set(report["blocks"]), {"z", "theta", "x", "delta", "y", "psi"})
        self.assertEqual(sum(len(v) for v in report["blocks"].values()), 24)
        self.assertEqual(len(report["jacobian_eigenvalues"]), 32)
        self.assertLess(report["max_eigenvalue_mismatch"], 1e-8)
        for name in ["F_x", "F_y", "F_z"]:
            self.assertLess(report["coupling"][name], 1e-9)
        self.assertTrue(report["hurwitz"])
        self.assertLess(report["max_real_part"], 0)
        self.assertEqual(report["asymmetry"]["reading"], "good")
        for condition in report["conditions"]:
            self.assertEqual(set(condition) >= {"name", "lhs", "rhs", "holds"}, True)
            self.assertTrue(condition["holds"], condition)

    def test_tables_by_default(self):
        result = run([binary("barsim"), "analyze", str(SCENARIOS / "symmetric.toml")])
        self.assertEqual(result.returncode, 0, result)
        self.assertIn("Conditions:", result.stdout)
        self.assertIn("k_r > kp_x/kd_x", result.stdout)
        self.assertIn("Hurwitz at the paper's equilibrium (theta* = 0, F* = 0): yes", result.stdout)
        self.assertTrue(result.stdout.endswith("Verdict: stable at its setpoint, but poorly damped (see the warnings)\n"),
                        result.stdout[-300:])
        self.assertIn("warning: setpoint 1: a poorly damped mode, cables swinging in yaw with bar yaw: damping ratio",
                      result.stdout)

    def test_invalid_scenario_exits_non_zero_with_the_reason(self):
        path = self.write_scenario("bad.toml", MINIMAL.format(k_r=4.0).replace("mass = 3.53", "mass = -3.53"))
        result = run([binary("barsim"), "analyze", str(path)])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("bad.toml:", result.stderr)
        self.assertIn("mass = -3.53 is invalid", result.stderr)

    def test_unstable_gains_are_reported(self):
        path = self.write_scenario("slow.toml", MINIMAL.format(k_r=0.5))
        result = run([binary("barsim"), "analyze", str(path), "--json"])
        self.assertEqual(result.returncode, 0, result)
        report = json.loads(result.stdout)
        self.assertFalse(report["hurwitz"])
        self.assertGreater(report["max_real_part"], 0)
        attitude = [c for c in report["conditions"] if c["name"] == "k_r > kp_x/kd_x"][0]
        self.assertFalse(attitude["holds"])


class SimTest(TempDirTestCase):
    def test_symmetric_run_converges_with_the_integrators_at_xi_star(self):
        out = self.tmp / "run"
        result = run([binary("barsim"), "sim", str(SCENARIOS / "symmetric.toml"), "--out", str(out), "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertTrue(summary["converged"])
        self.assertLess(summary["final"]["position_error_m"], 0.02)
        self.assertLess(summary["max_constraint_residual"], 1e-9)
        for vehicle in summary["vehicles"].values():
            self.assertGreater(vehicle["min_tension_N"], 0)
            self.assertAlmostEqual(vehicle["xi_final"], vehicle["xi_equilibrium"],
                                   delta=0.01 * abs(vehicle["xi_equilibrium"]))
        with open(out / "trajectory.csv") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), summary["rows"])
        self.assertEqual(int(rows[-1]["step"]), summary["steps"])
        self.assertEqual(float(rows[0]["t"]), 0.0)
        self.assertIn("xi2", rows[0])
        self.assertIn("thrust2_z", rows[0])

    def test_refuses_unstable_gains_unless_allowed(self):
        path = self.write_scenario("slow.toml", MINIMAL.format(k_r=0.5) + "[simulation]\nduration = 1.0\n")
        out = self.tmp / "run"
        refused = run([binary("barsim"), "sim", str(path), "--out", str(out), "--no-plots"])
        self.assertEqual(refused.returncode, 3, refused)
        self.assertIn("not Hurwitz", refused.stderr)
        self.assertFalse((out / "trajectory.csv").exists())
        allowed = run([binary("barsim"), "sim", str(path), "--out", str(out), "--allow-unstable", "--quiet", "--no-plots"])
        self.assertEqual(allowed.returncode, 0, allowed)
        self.assertTrue(read_json(out / "summary.json")["unstable_allowed"])

    def test_duration_override(self):
        out = self.tmp / "run"
        result = run([binary("barsim"), "sim", str(SCENARIOS / "experiment.toml"), "--out", str(out),
                      "--duration", "2", "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        self.assertEqual(result.stdout, "")
        self.assertEqual(read_json(out / "summary.json")["steps"], 200)


NODE_PROGRAMS = ["barsim-plant", "barsim-uav-agent", "barsim-supervisor", "barsim-recorder"]
# CLI11's notation, which the pages must not show: type tags and its markers.
PARSER_NOTATION = re.compile(r"\b(TEXT|FLOAT|INT|UINT|BOOLEAN|REQUIRED|POSITIVE|NONNEGATIVE)\b|:FILE|:DIR|\[Exactly")
HEADINGS = ("Arguments:", "Options:", "Commands:", "Examples:")


def help_sections(page):
    """{heading: [(head, description)]} of a help page: each entry's head line
    (indented by 2) and its sentence (the lines indented by 8 below it, joined)."""
    sections, entries = {}, None
    for line in page.splitlines():
        if line in HEADINGS:
            entries = sections.setdefault(line[:-1], [])
        elif entries is not None and line.startswith("        "):
            head, text = entries[-1]
            entries[-1] = (head, (text + " " + line.strip()).strip())
        elif entries is not None and line.startswith("  "):
            head, _, text = line[2:].partition("  ")  # a command's sentence may be beside it
            entries.append((head.strip(), text.strip()))
        elif line:
            entries = None
    return sections


def option_head(head):
    """An option's names and its argument ("" for a flag) from its head: "-h, --help", "--out DIR"."""
    match = re.fullmatch(r"(-[^\s,]+(?:, -[^\s,]+)*)(?: (\S+))?", head)
    assert match, head
    return match.group(1).split(", "), match.group(2) or ""


def help_pages():
    """{command line: its --help page} for barsim, each of its commands (and theirs), and each node program."""
    pages = {}

    def visit(args):
        result = run([binary(args[0]), *args[1:], "--help"])
        assert result.returncode == 0, result
        pages[" ".join(args)] = result.stdout
        for command, _ in help_sections(result.stdout).get("Commands", []):
            visit([*args, command])

    for program in ["barsim", *NODE_PROGRAMS]:
        visit([program])
    return pages


class HelpTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.pages = help_pages()

    def test_every_option_has_a_sentence_with_its_default_or_required_and_no_parser_notation(self):
        self.assertIn("barsim security init", self.pages)
        self.assertGreaterEqual(len(self.pages), 15)
        for command, page in self.pages.items():
            self.assertIsNone(PARSER_NOTATION.search(page), f"{command} --help:\n{page}")
            self.assertIn(f"Usage: {command} ", page, "the program by its name, not by its path")
            sections = help_sections(page)
            for head, text in sections.get("Arguments", []) + sections["Options"]:
                with self.subTest(command=command, option=head):
                    self.assertTrue(text.endswith("."), text)
                    self.assertRegex(text, r"^[A-Z$]", "a sentence")
                    self.assertLessEqual(text.count("default"), 1, "the page adds the default; the text has none")
                    if head.startswith("-") and option_head(head)[1]:  # an option with a value
                        self.assertRegex(text, r"\((required|default: [^)]+|repeatable; default: [^)]+)\)\.$")
                    if not head.startswith("-"):  # required, or a default that says when it may go
                        self.assertRegex(text, r"\((required|default: [^)]+)\)\.$")

    def test_units_are_the_options_arguments_and_follow_their_defaults(self):
        options = dict(help_sections(self.pages["barsim-plant"])["Options"])
        self.assertEqual(options["--startup-timeout SECONDS"],
                         "How long to wait, in wall-clock time, for the others to appear (default: 30 s).")
        self.assertEqual(options["--clock lockstep|realtime"],
                         "Lockstep (every step waits for every answer) or realtime (docs/runtime.md) "
                         "(default: lockstep).")
        self.assertIn("--on-vehicle-loss hold|abort", options)
        analyze = dict(help_sections(self.pages["barsim analyze"])["Options"])
        self.assertIn("--pitch-deg DEGREES", analyze)
        self.assertIn("--normal-force NEWTONS", analyze)
        self.assertEqual(analyze["--setpoint N"],
                         "Only this setpoint of the timeline, counted from 1: its row, its verdict and its details "
                         "(default: every setpoint, the details of the first).")

    def test_barsim_help_ends_with_examples_of_its_commands_that_work(self):
        page = self.pages["barsim"]
        examples = help_sections(page)["Examples"]
        self.assertTrue(page.rstrip().endswith(examples[-1][1]), "the examples are the page's end")
        commands = {name for name, _ in help_sections(page)["Commands"]}
        used = []
        for line, what in examples:
            with self.subTest(example=line):
                self.assertTrue(what.endswith("."), what)
                args = shlex.split(line)
                self.assertEqual(args[0], "barsim")
                self.assertIn(args[1], commands)
                used.append(args[1])
                options = {name for head, _ in help_sections(self.pages[f"barsim {args[1]}"])["Options"]
                           for name in option_head(head)[0]}
                for arg in args[2:]:
                    if arg.startswith("--"):
                        self.assertIn(arg, options)
        self.assertEqual(used[:5], ["analyze", "sim", "run", "plot", "map"])
        analyze = shlex.split(examples[0][0])
        result = run([binary("barsim"), *analyze[1:2], str(SOURCE_DIR / analyze[2])])
        self.assertEqual(result.returncode, 0, result)
        self.assertIn("Verdict: stable at all 4 setpoints", result.stdout)


class VersionTest(unittest.TestCase):
    def test_every_program_prints_the_projects_version_and_the_git_description_of_its_sources(self):
        version = re.search(r"project\(barsim VERSION (\S+)", (SOURCE_DIR / "CMakeLists.txt").read_text()).group(1)
        git = shutil.which("git") and (SOURCE_DIR / ".git").exists()
        for program in ["barsim", *NODE_PROGRAMS]:
            with self.subTest(program=program):
                result = run([binary(program), "--version"])
                self.assertEqual(result.returncode, 0, result)
                match = re.fullmatch(rf"{program} (\S+) \((?:git ([^\s()]+)|git: unknown)\)\n", result.stdout)
                self.assertIsNotNone(match, result.stdout)
                self.assertEqual(match.group(1), version)
                if not git:
                    continue
                self.assertIsNotNone(match.group(2), "a git checkout has a description")
                # --always --tags: TAG, TAG-N-gHASH or HASH, then -dirty if the tree was.
                commit = re.fullmatch(r"(?:.*-g)?([0-9a-f]{7,40}|[^-]+?)(?:-dirty)?", match.group(2)).group(1)
                known = subprocess.run(["git", "-C", str(SOURCE_DIR), "rev-parse", "--verify", "--quiet",
                                        f"{commit}^{{commit}}"], capture_output=True)
                self.assertEqual(known.returncode, 0, f"{match.group(2)} names no commit of {SOURCE_DIR}")


if __name__ == "__main__":
    unittest.main()
