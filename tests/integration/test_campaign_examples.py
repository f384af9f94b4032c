"""The scenarios of examples/campaigns/ are scenarios/experiment.toml with
the changes their comments state and nothing else, so that they follow the
experiment: a belief held at the experiment's own nominal values, and (the
known bar) the feedforward's bar mass and a wider integral limit. Starts no
process."""
import difflib
import tomllib
import unittest

from barsim_testlib import SCENARIOS, SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "campaigns"


def changed_lines(scenario):
    """The lines of the experiment the example changes, and the lines it adds after the experiment's text, besides
    its opening comment."""
    experiment = (SCENARIOS / "experiment.toml").read_text().splitlines()
    example = scenario.read_text().splitlines()
    opening = next(k for k, line in enumerate(example) if not line.startswith("#"))
    diff = list(difflib.ndiff(experiment, example[opening + 1:]))
    removed = [line[2:] for line in diff if line.startswith("- ")]
    added = [line[2:] for line in diff if line.startswith("+ ")]
    return removed, added


class CampaignExampleScenariosTest(unittest.TestCase):
    def belief_is_the_experiments_nominal(self, scenario):
        experiment = tomllib.loads((SCENARIOS / "experiment.toml").read_text())
        believed = tomllib.loads(scenario.read_text())["control"]["believed"]
        self.assertEqual(believed["bar_mass"], experiment["world"]["bar"]["mass"])
        self.assertEqual({v["id"]: v["cable_length"] for v in believed["vehicle"]},
                         {v["id"]: v["cable_length"] for v in experiment["world"]["vehicle"]})

    def test_the_nominal_belief_only_adds_the_belief(self):
        scenario = EXAMPLES / "experiment-nominal-belief.toml"
        removed, added = changed_lines(scenario)
        self.assertEqual(removed, [])
        self.assertEqual(added[next(k for k, line in enumerate(added) if not line.startswith("#") and line)],
                         "[control.believed]")
        self.belief_is_the_experiments_nominal(scenario)

    def test_the_known_bar_changes_the_feedforward_and_the_integral_limit(self):
        scenario = EXAMPLES / "experiment-known-bar.toml"
        removed, added = changed_lines(scenario)
        self.assertEqual([line.split("=")[0].strip() for line in removed], ["bar_mass_estimate", "integral"])
        control = tomllib.loads(scenario.read_text())["control"]
        self.assertEqual(control["bar_mass_estimate"], 1.48)
        self.assertEqual(control["saturation"]["integral"], 7.0)
        self.belief_is_the_experiments_nominal(scenario)


if __name__ == "__main__":
    unittest.main()
