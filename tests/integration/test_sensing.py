"""Sensing end to end: a scenario whose vehicles measure the state (a
[sensing] table and vehicle 2's own `sensing`, with noise, a slower rate, a
latency and both estimators) and a seed. barsim sim writes the measured
columns; a lockstep barsim run gives the same trajectory.csv, byte for byte,
on Cyclone DDS and on Fast DDS; another --seed gives another trajectory, and
a process started with another seed than the run's is refused. Each run has
its own DDS domain id (227-229), bounds every wait and kills what it started."""
import csv
import filecmp
import subprocess
import unittest

from barsim_testlib import FASTDDS_LOOPBACK_CONFIG, LOOPBACK_CONFIG, SOURCE_DIR, TempDirTestCase, binary, read_json, run

QUICK = SOURCE_DIR / "tests" / "integration" / "scenarios" / "quick.toml"
DURATION = "3"
SENSING = """
[sensing]
rate = 50
latency = 0.02
position_noise = 0.002
angle_noise = 0.002
velocity_noise = 0.01
angular_rate_noise = 0.01
estimator = "kalman"
process_noise = 2.0
"""


def sensed_scenario(directory):
    text = QUICK.read_text()
    text = text.replace('name = "quick"', 'name = "quick-sensed"\nseed = 5')
    # vehicle 2 (the entry with attachment -1.0) has a sensor of its own
    text = text.replace("attachment = -1.0\n",
                        'attachment = -1.0\nsensing = { latency = 0.03, estimator = "finite_difference" }\n')
    path = directory / "sensed.toml"
    path.write_text(text + SENSING)
    return path


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


class SensingTest(TempDirTestCase):
    def setUp(self):
        super().setUp()
        self.scenario = sensed_scenario(self.tmp)

    def sim(self, out, *extra):
        result = run([binary("barsim"), "sim", str(self.scenario), "--out", str(out), "--duration", DURATION,
                      "--quiet", "--no-plots", *extra])
        self.assertEqual(result.returncode, 0, result)
        return out / "trajectory.csv"

    def test_the_laws_see_a_measurement_and_the_csv_records_it(self):
        table = rows(self.sim(self.tmp / "sim"))
        self.assertEqual(list(table[0])[-20:], [f"meas{j}_{c}" for j in (1, 2)
                                                for c in ("px", "py", "pz", "vx", "vy", "vz", "nx", "ny", "nz", "wz")])
        for j in (1, 2):
            errors = [float(r[f"meas{j}_px"]) - float(r[f"p{j}_x"]) for r in table[10:]]
            self.assertTrue(all(abs(e) < 0.1 for e in errors), errors[:5])
            self.assertGreater(max(abs(e) for e in errors), 1e-4, "the measurement is not the truth")
        # vehicle 2 samples every other step, 3 steps late, and differences: steps 2m + 1 and 2m + 2 see the
        # sample of step 2m - 2
        held = [r["meas2_px"] for r in table[101:141]]
        self.assertEqual(held[0::2], held[1::2])
        self.assertNotEqual(held[0], held[2])
        self.assertEqual(read_json(self.tmp / "sim" / "summary.json")["status"], "completed")

    def test_the_seed_sets_the_draws(self):
        base = self.sim(self.tmp / "file-seed")
        same = self.sim(self.tmp / "seed-5", "--seed", "5")
        other = self.sim(self.tmp / "seed-6", "--seed", "6")
        self.assertTrue(filecmp.cmp(base, same, shallow=False), "--seed 5 is the file's seed = 5")
        self.assertFalse(filecmp.cmp(base, other, shallow=False), "--seed 6 draws other noise")
        self.assertNotEqual(rows(base)[50]["meas1_px"], rows(other)[50]["meas1_px"])

    def test_without_sensing_there_are_no_measured_columns(self):
        out = self.tmp / "exact"
        result = run([binary("barsim"), "sim", str(QUICK), "--out", str(out), "--duration", "0.5", "--quiet",
                      "--no-plots", "--seed", "9"])
        self.assertEqual(result.returncode, 0, result)
        header = (out / "trajectory.csv").read_text().splitlines()[0]
        self.assertTrue(header.endswith(",taut1,taut2,impulse1,impulse2"), header)


class SensingRunTest(TempDirTestCase):
    """barsim run with sensing is barsim sim, byte for byte, on either middleware."""

    def setUp(self):
        super().setUp()
        self.scenario = sensed_scenario(self.tmp)

    def assert_run_is_sim(self, domain, dds):
        out, sim = self.tmp / f"run-{domain}", self.tmp / f"sim-{domain}"
        config = FASTDDS_LOOPBACK_CONFIG if dds == "fastdds" else LOOPBACK_CONFIG
        result = run([binary("barsim"), "run", str(self.scenario), "--out", str(out), "--duration", DURATION,
                      "--seed", "11", "--domain", str(domain), "--dds", dds, "--dds-config", str(config), "--quiet",
                      "--no-plots"], timeout=180)
        self.assertEqual(result.returncode, 0, result)
        result = run([binary("barsim"), "sim", str(self.scenario), "--out", str(sim), "--duration", DURATION,
                      "--seed", "11", "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        self.assertIn("meas2_wz", (sim / "trajectory.csv").read_text().splitlines()[0])
        self.assertTrue(filecmp.cmp(out / "trajectory.csv", sim / "trajectory.csv", shallow=False),
                        "trajectory.csv of barsim run differs from barsim sim")
        self.assertEqual(read_json(out / "summary.json")["status"], "completed")

    def test_on_cyclone(self):
        self.assert_run_is_sim(227, "cyclone")

    def test_on_fastdds(self):
        self.assert_run_is_sim(228, "fastdds")

    def test_an_agent_with_another_seed_is_refused(self):
        out = self.tmp / "refused"
        launcher = subprocess.Popen(
            [binary("barsim"), "run", str(self.scenario), "--out", str(out), "--duration", DURATION, "--seed", "11",
             "--domain", "229", "--dds-config", str(LOOPBACK_CONFIG), "--external-agent", "1", "--quiet",
             "--no-plots", "--startup-timeout", "20"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            agent = run([binary("barsim-uav-agent"), str(self.scenario), "--vehicle", "1", "--domain", "229",
                         "--dds-config", str(LOOPBACK_CONFIG), "--duration", DURATION, "--seed", "12",
                         "--startup-timeout", "20"], timeout=60)
            self.assertEqual(agent.returncode, 2, agent)
            self.assertIn("runs seed = 11, but this process has seed = 12", agent.stderr)
        finally:
            launcher.kill()
            launcher.communicate(timeout=30)


if __name__ == "__main__":
    unittest.main()
