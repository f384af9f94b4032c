"""The benchmarks' own programs report what they measured (their figures are
not checked here: benchmarks measure, tests do not time)."""
import json
import sys
import unittest

from barsim_testlib import BIN_DIR, SOURCE_DIR, binary, run


class RealtimeFloorTest(unittest.TestCase):
    def floor(self, *options):
        result = run([binary("bench_realtime_floor"), "--seconds", "0.3", *options], timeout=60)
        self.assertEqual(result.returncode, 0, result.stderr)
        return json.loads(result.stdout)

    def test_every_step_is_exchanged_and_counted(self):
        for options in ([], ["--rt-priority", "80", "--poll-idle"], ["--period", "0.002"]):
            with self.subTest(options=options):
                figures = self.floor(*options)
                period = 0.002 if "--period" in options else 0.001
                self.assertEqual(figures["steps"], round(0.3 / period))
                self.assertGreaterEqual(figures["misses"], 0.0)
                self.assertLess(figures["misses"], 100.0)  # some answers arrived: the agents took part
                self.assertGreater(figures["round_trip_p99_ms"], 0.0)
                self.assertGreaterEqual(figures["round_trip_max_ms"], figures["round_trip_p99_ms"])
                self.assertGreaterEqual(figures["lateness_max_ms"], figures["lateness_p99_ms"])
                self.assertGreaterEqual(figures["misses_at_one_phase"], 0.0)
                self.assertLessEqual(figures["misses_at_one_phase"], 100.0)
                if figures["misses"] > 0:  # at least one miss is in the busiest phase
                    self.assertGreater(figures["misses_at_one_phase"], 0.0)

    def test_a_bad_option_is_refused(self):
        result = run([binary("bench_realtime_floor"), "--period", "5"], timeout=30)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("--period", result.stderr + result.stdout)


class CampaignBenchmarkTest(unittest.TestCase):
    def test_it_reports_the_rate_per_core_and_the_estimate(self):
        result = run([sys.executable, str(SOURCE_DIR / "bench" / "campaign_benchmark.py"), "--bin", str(BIN_DIR),
                      "--samples", "6", "--rounds", "1", "--json"], timeout=300)
        self.assertEqual(result.returncode, 0, result)
        figures = json.loads(result.stdout)
        self.assertEqual((figures["samples"], figures["rounds"]), (6, 1))
        self.assertEqual(set(figures["samples_per_s_per_core"]), {"1", "2"})
        self.assertAlmostEqual(figures["samples_per_s_per_core"]["2"], figures["samples_per_s"]["2"] / 2)
        per_core = figures["samples_per_s_per_core"]["2"]
        self.assertAlmostEqual(figures["estimate_10000_on_16_cores_s"], 10000 / (16 * per_core))
        self.assertEqual(figures["per_core_target_met"], per_core >= 50)


class McapBenchmarkTest(unittest.TestCase):
    def test_it_reports_the_export_time_and_the_sizes(self):
        result = run([sys.executable, str(SOURCE_DIR / "bench" / "mcap_benchmark.py"), "--bin", str(BIN_DIR),
                      "--rounds", "2"], timeout=300)
        self.assertEqual(result.returncode, 0, result)
        self.assertRegex(result.stdout, r"wrote .*run\.mcap \(13001 rows, \d+ messages")
        self.assertRegex(result.stdout, r"export: best \d+\.\d{3} s, median \d+\.\d{3} s over 2 rounds")
        self.assertRegex(result.stdout, r"size: run\.mcap \d+\.\d\d MB, trajectory\.csv 11\.\d\d MB, ratio \d+\.\d{3}")


if __name__ == "__main__":
    unittest.main()
