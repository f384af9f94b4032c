"""Slack cables end to end (scenarios/slack-recovery.toml): the bar thrown up
goes slack on both cables, snaps taut and recovers in barsim sim; a lockstep
barsim run gives the same trajectory.csv, events and summary of the cables,
byte for byte, on Cyclone DDS, on Fast DDS and with the two mixed; with
[cables] model = "rigid" the same throw stops the run. Each run has its own
DDS domain id (224-226), bounds every wait and kills what it started."""
import csv
import filecmp
import unittest

from barsim_testlib import (FASTDDS_LOOPBACK_CONFIG, LOOPBACK_CONFIG, SCENARIOS, TempDirTestCase, binary, read_json,
                            run)

SLACK_RECOVERY = SCENARIOS / "slack-recovery.toml"
DURATION = "6"  # the throw at 3 s, both snaps by 3.33 s


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def cable_events(path):
    return [r for r in rows(path) if r["kind"] in ("slack", "snap")]


class SlackRecoveryTest(TempDirTestCase):
    def sim(self, out, *extra, scenario=SLACK_RECOVERY):
        return run([binary("barsim"), "sim", str(scenario), "--out", str(out), "--quiet", "--no-plots", *extra])

    def test_both_cables_go_slack_snap_taut_and_the_bar_recovers(self):
        out = self.tmp / "sim"
        result = self.sim(out)
        self.assertEqual(result.returncode, 0, result)
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertTrue(summary["convergence"]["converged"], summary["convergence"])
        cables = summary["cables"]
        intervals = {i["cable"]: i for i in cables["slack_intervals"]}
        self.assertEqual(sorted(intervals), [1, 2], cables)
        for interval in intervals.values():
            self.assertEqual(interval["start_s"], 3.0)  # the throw's first step: a tension negative at once
            self.assertGreater(interval["end_s"], 3.1)
        snaps = cables["snaps"]
        self.assertEqual(sorted(s["cable"] for s in snaps), [1, 2])
        for snap in snaps:
            self.assertEqual(snap["t_s"], intervals[snap["cable"]]["end_s"])
            self.assertGreater(snap["impulse_N_s"], 0.1)
            self.assertGreater(snap["energy_lost_J"], 0.0)  # inelastic
            self.assertTrue(snap["taut_after"])
        # trajectory.csv: the cables' modes row by row, and the impulses in the rows of the snaps' steps.
        table = rows(out / "trajectory.csv")
        for cable in (1, 2):
            slack_rows = [float(r["t"]) for r in table if r[f"taut{cable}"] == "0"]
            self.assertAlmostEqual(slack_rows[0], 3.01, places=12)
            self.assertLess(abs(slack_rows[-1] - intervals[cable]["end_s"]), 0.011)
            # A cable takes an impulse in the step of its own snap, and a taut
            # one a share in the step of the other's (the snaps are solved jointly).
            impulses = {round(float(r["t"]), 6): float(r[f"impulse{cable}"]) for r in table
                        if r[f"impulse{cable}"] != "0"}
            snap_rows = {s["cable"]: round(int(s["t_s"] * 100 + 1) / 100, 6) for s in snaps}
            own, other = (next(s for s in snaps if s["cable"] == c) for c in (cable, 3 - cable))
            taut_at_other = other["t_s"] > own["t_s"]
            expected = {snap_rows[cable]} | ({snap_rows[3 - cable]} if taut_at_other else set())
            self.assertEqual(set(impulses), expected, impulses)
            self.assertEqual(impulses[snap_rows[cable]], own["impulse_N_s"])
        self.assertEqual([r["kind"] for r in cable_events(out / "events.csv")], ["slack", "slack", "snap", "snap"])

    def test_a_cable_slack_at_the_start_snaps_taut_when_its_vehicle_and_the_bar_part_to_its_length(self):
        scenario = self.tmp / "slack-start.toml"
        scenario.write_text(SLACK_RECOVERY.read_text().replace(
            'integrators = "equilibrium"', 'integrators = "equilibrium"\ncable_extent = [0.9, 1.0]'))
        out = self.tmp / "slack-start"
        result = self.sim(out, "--duration", "2", scenario=scenario)
        self.assertEqual(result.returncode, 0, result)
        table = rows(out / "trajectory.csv")
        self.assertEqual((table[0]["taut1"], table[0]["taut2"]), ("0", "1"))
        cables = read_json(out / "summary.json")["cables"]
        first = cables["slack_intervals"][0]
        self.assertEqual((first["cable"], first["start_s"]), (1, 0.0))
        snap = cables["snaps"][0]
        self.assertEqual((snap["cable"], snap["t_s"]), (1, first["end_s"]))
        # 0.145 m to close: the vehicle climbs on the thrust meant for its share of the bar, the bar falls
        self.assertGreater(snap["t_s"], 0.1)
        self.assertLess(snap["t_s"], 0.2)

    def test_with_rigid_cables_the_throw_stops_the_run(self):
        scenario = self.tmp / "rigid.toml"
        scenario.write_text(SLACK_RECOVERY.read_text().replace('model = "hybrid"', 'model = "rigid"'))
        out = self.tmp / "rigid"
        result = self.sim(out, scenario=scenario)
        self.assertNotEqual(result.returncode, 0, result)
        self.assertIn("went slack in the step to t = 3.010 s", result.stderr + result.stdout)
        self.assertEqual(read_json(out / "summary.json")["status"], "stopped")


class SlackRecoveryRunTest(TempDirTestCase):
    """barsim run through slack and snaps is barsim sim, byte for byte."""

    def assert_run_is_sim(self, domain, dds, *extra):
        out, sim = self.tmp / f"run-{domain}", self.tmp / f"sim-{domain}"
        config = FASTDDS_LOOPBACK_CONFIG if dds == "fastdds" else LOOPBACK_CONFIG
        result = run([binary("barsim"), "run", str(SLACK_RECOVERY), "--out", str(out), "--duration", DURATION,
                      "--domain", str(domain), "--dds", dds, "--dds-config", str(config), "--quiet", "--no-plots",
                      *extra], timeout=180)
        self.assertEqual(result.returncode, 0, result)
        result = run([binary("barsim"), "sim", str(SLACK_RECOVERY), "--out", str(sim), "--duration", DURATION,
                      "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue(filecmp.cmp(out / "trajectory.csv", sim / "trajectory.csv", shallow=False),
                        "trajectory.csv of barsim run differs from barsim sim")
        self.assertEqual(cable_events(out / "events.csv"), cable_events(sim / "events.csv"))
        run_summary, sim_summary = read_json(out / "summary.json"), read_json(sim / "summary.json")
        self.assertEqual(run_summary["status"], "completed")
        self.assertEqual(run_summary["cables"], sim_summary["cables"])
        self.assertEqual(len(run_summary["cables"]["snaps"]), 2)

    def test_on_cyclone(self):
        self.assert_run_is_sim(224, "cyclone")

    def test_on_fastdds(self):
        self.assert_run_is_sim(225, "fastdds")

    def test_mixed(self):
        # The plant and agent 1 on Fast DDS, the others on Cyclone.
        self.assert_run_is_sim(226, "cyclone", "--dds-for", "plant=fastdds", "--dds-for", "agent1=fastdds")


if __name__ == "__main__":
    unittest.main()
