"""Wind, gusts, drag and limited rotors end to end: the experiment with a
gusty wind, drag on both vehicles and the bar, a thrust bound and a motor
lag flies in barsim sim, differs from the still-air run, and a lockstep
barsim run gives the same trajectory.csv byte for byte (the plant node goes
through the same actuators, drag and seeded gusts), on Cyclone DDS and with
the plant on Fast DDS. Each run has its own DDS domain id (215-216), bounds
every wait and kills what it started."""
import filecmp
import unittest

from barsim_testlib import LOOPBACK_CONFIG, SCENARIOS, TempDirTestCase, binary, read_json, run

EXPERIMENT = SCENARIOS / "experiment.toml"
DURATION = "15"  # the first move and the start of the rotation


def windy(text):
    """The experiment with drag, a thrust bound, motor lags and a gusty wind."""
    for old, new in (("mass = 1.48\n", "mass = 1.48\nlength = 2.0\ndrag_per_length = 0.3\n"),
                     ("cable_length = 1.45\n", "cable_length = 1.45\nmax_thrust = 34\nmotor_time_constant = 0.05\n"
                                               "drag = 0.3\n"),
                     ("cable_length = 1.2\n", "cable_length = 1.2\nmotor_time_constant = 0.03\ndrag = 0.2\n"
                                              "drag_model = \"quadratic\"\n")):
        assert old in text, old
        text = text.replace(old, new, 1)
    return text + "\n[wind]\nvelocity = [2.0, 1.0, 0.0]\ngust_intensity = 0.8\ngust_length = 30\n"


class WindActuatorsTest(TempDirTestCase):
    def setUp(self):
        super().setUp()
        self.scenario = self.tmp / "windy.toml"
        self.scenario.write_text(windy(EXPERIMENT.read_text()))

    def sim(self, out, scenario):
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(out), "--duration", DURATION, "--quiet",
                      "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        return read_json(out / "summary.json")

    def assert_run_is_sim(self, domain, *extra):
        out, sim = self.tmp / f"run-{domain}", self.tmp / f"sim-{domain}"
        result = run([binary("barsim"), "run", str(self.scenario), "--out", str(out), "--duration", DURATION,
                      "--domain", str(domain), "--dds", "cyclone", "--dds-config", str(LOOPBACK_CONFIG), "--quiet",
                      "--no-plots", *extra], timeout=180)
        self.assertEqual(result.returncode, 0, result)
        self.assertEqual(self.sim(sim, self.scenario)["status"], "completed")
        self.assertTrue(filecmp.cmp(out / "trajectory.csv", sim / "trajectory.csv", shallow=False),
                        "trajectory.csv of barsim run differs from barsim sim")
        self.assertEqual(read_json(out / "summary.json")["status"], "completed")
        still = self.tmp / f"still-{domain}"
        self.sim(still, EXPERIMENT)
        self.assertFalse(filecmp.cmp(still / "trajectory.csv", sim / "trajectory.csv", shallow=False),
                         "the wind and the actuators changed nothing")

    def test_run_is_sim_on_cyclone(self):
        self.assert_run_is_sim(215)

    def test_run_is_sim_with_the_plant_on_fastdds(self):
        self.assert_run_is_sim(216, "--dds-for", "plant=fastdds")


if __name__ == "__main__":
    unittest.main()
