"""Bounded memory (docs/reliability.md, docs/performance.md "Memory"): barsim
sim of two billion steps in constant memory, a recorder whose memory does not
grow with the run, and each process's peak memory in summary.json. The
lockstep cases on both middlewares, each test on its own DDS domain."""
import os
import signal
import time
import unittest

from barsim_testlib import Processes, binary, on_each_middleware, read_json, run
from fault_testlib import QUICK, FaultTestCase


def rss_mib(pid):
    """A process's resident memory [MiB] from /proc (0 once it is gone)."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except (FileNotFoundError, ProcessLookupError):
        pass
    return 0.0


class BoundedMemoryTest(FaultTestCase):
    def test_sim_refuses_a_control_period_below_the_limit(self):
        scenario = self.write_scenario("fine.toml", QUICK.read_text().replace("control_period = 0.01",
                                                                              "control_period = 1e-9"))
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(self.tmp / "out"), "--duration", "1",
                      "--no-plots"])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("simulation.control_period = 1e-09 is invalid: expected a number in [1e-05, 1]", result.stderr)

    def test_sim_of_two_billion_steps_runs_in_constant_memory(self):
        # --duration 20000000 at 0.01 s: 2e9 steps, the documented limit.
        # A row in the CSV every 10^6 steps; the summary streams.
        scenario = self.write_scenario("long.toml", QUICK.read_text().replace("[simulation]",
                                                                              "[simulation]\nrecord_every = 1000000"))
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            sim = procs.start("sim", [binary("barsim"), "sim", str(scenario), "--out", str(out), "--duration",
                                      "20000000", "--quiet", "--no-plots"])
            time.sleep(2.0)
            early = rss_mib(sim.pid)
            time.sleep(6.0)
            late = rss_mib(sim.pid)
            self.assertIsNone(sim.poll(), procs.output(sim))
            os.kill(sim.pid, signal.SIGINT)
            self.assertEqual(procs.wait(sim, 30), 130, procs.output(sim))
        self.assertGreater(early, 0.0)
        self.assertLess(late - early, 1.0, f"RSS grew from {early:.1f} to {late:.1f} MiB")
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "interrupted")
        self.assertGreater(summary["steps"], 1_000_000)



class RunMemoryCases:
    def _recorder_peak(self, steps, domain):
        """The recorder's peak memory [MiB] over a lockstep run of steps, watched from /proc."""
        scenario = self.write_scenario(f"run{steps}.toml", QUICK.read_text().replace("duration = 8.0",
                                                                                    f"duration = {steps / 100}"))
        out = self.tmp / f"out{steps}"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, domain, out)
            recorder, peak = started["recorder"], 0.0
            deadline = time.monotonic() + 300
            while recorder.poll() is None and time.monotonic() < deadline:
                peak = max(peak, rss_mib(recorder.pid))
                time.sleep(0.05)
            self.wait_all(procs, started, timeout=300)
        self.assertEqual(self.assert_complete(out)["rows"], steps + 1)
        return peak

    def test_the_recorders_memory_does_not_grow_with_the_run(self):
        # Both runs are long enough for the recorder to hold a full recording
        # window of states (the plant runs at most 8192 states ahead of it);
        # 60,000 more rows at the 117 B a row that a per-row summary costs
        # would be 6.7 MiB more.
        short, long = self._recorder_peak(20000, self.domain(152)), self._recorder_peak(80000, self.domain(153))
        self.assertLess(long - short, 2.0, f"{short:.1f} MiB for 20,000 steps, {long:.1f} MiB for 80,000")

    def test_barsim_run_reports_each_processes_peak_memory(self):
        out = self.tmp / "out"
        result = run(self.barsim_run(QUICK, out, self.domain(154), "--quiet", "--no-plots"))
        self.assertEqual(result.returncode, 0, result)
        processes = read_json(out / "summary.json")["processes"]
        self.assertEqual(set(processes), {"plant", "agent 1", "agent 2", "supervisor", "recorder"})
        for name, p in processes.items():
            self.assertEqual(p["exit_status"], 0, name)
            self.assertGreater(p["max_rss_mib"], 1.0, name)
            self.assertLess(p["max_rss_mib"], 64.0, name)


RunMemoryOnCyclone, RunMemoryOnFastdds = on_each_middleware(RunMemoryCases, FaultTestCase, cyclone=0, fastdds=60)

if __name__ == "__main__":
    unittest.main()
