"""Faults at a run's end (docs/reliability.md, "The end of a run"): a
process that dies or is stopped after the plant's last step. Every process
exits within a stated bound of the run's end, with an exit status that
matches summary.json, and the summary lists every incident. Each case runs
on Cyclone DDS and on Fast DDS (every process on that middleware), with real
processes on the loopback configs; each test has its own DDS domain id,
bounds every wait and kills what it started (barsim_testlib.py)."""
import os
import signal
import subprocess
import time
import unittest

from barsim_testlib import (INTEGRATION_SCENARIOS, NODES, Processes, exit_times, node_args, on_each_middleware,
                            read_json, start_nodes, wait_for_text, wait_until_recorded)
from fault_testlib import FaultTestCase

FAULTS = INTEGRATION_SCENARIOS / "faults.toml"
LEASE = 1.0                     # the default --liveliness-lease [s]
END_BOUND = 2 * LEASE + 1.0     # docs/reliability.md: every process exits within this of the run's end
SLACK = 1.5                     # for a loaded machine (process start-up, the poll periods)
LAST_STEP = 2000                # faults.toml: 20 s at 100 Hz


class RunEndCases:
    """The cases, run on each middleware (on_each_middleware: self.dds, self.domain(n))."""

    def setUp(self):
        super().setUp()
        # Each test its own domain: 10, 11, ... in the order of the tests' names.
        tests = sorted(name for name in dir(type(self)) if name.startswith("test_"))
        self.run_domain = self.domain(10 + tests.index(self._testMethodName))

    def start(self, procs, out, order=tuple(NODES), extra=None, scenario=FAULTS, **kw):
        return start_nodes(procs, scenario, self.run_domain, out, order=order, extra=extra,
                           dds=dict.fromkeys(NODES, self.dds), **kw)

    def node(self, procs, name, program, *args, **kw):
        return procs.start(name, node_args(program, FAULTS, self.run_domain, *args, dds=self.dds, **kw))

    def assert_exit_within(self, procs, started, since, bound, expected):
        times = exit_times(started, bound + 60)
        late = {n: round(t - since, 2) for n, t in times.items() if t - since > bound}
        self.assertEqual(late, {}, f"exited later than {bound} s after the run's end:\n{procs.every_output()}")
        statuses = {name: p.returncode for name, p in started.items()}
        self.assertEqual(statuses, dict.fromkeys(started, expected), procs.every_output())

    def test_an_agent_that_dies_after_its_last_answer_fails_the_run_at_once(self):
        """Its answer to the final state is in, but it never reports the end
        of its part (a bridge that crashes on its way out): the plant ends
        the run within the lease, naming it, and every row is kept."""
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.start(procs, out, order=("plant", "agent1", "supervisor", "recorder"))
            dying = self.node(procs, "dying", "barsim-inject", "--what", "dying-agent", "--vehicle", 2)
            self.assertEqual(procs.wait(dying, 60), -signal.SIGKILL, procs.output(dying))
            died = time.monotonic()
            # A replacement finds the run failing or ended (within its --startup-timeout
            # at most, if the run's processes left before it heard them).
            replacement = self.node(procs, "agent2b", "barsim-uav-agent", "--vehicle", 2, startup_timeout=3)
            self.assert_exit_within(procs, started, died, LEASE + END_BOUND + SLACK, 1)
            self.assertNotEqual(procs.wait(replacement, 30), 0, procs.output(replacement))
            plant = procs.output(started["plant"])
        self.assertRegex(plant, rf"vehicle 2's agent {dying.pid}@\S+ was lost after the last step")
        summary = self.assert_complete(out, "failed", process="plant")
        self.assertRegex(summary["reason"], rf"^plant: vehicle 2's agent {dying.pid}@\S+ was lost after the last step")
        self.assertEqual(summary["steps"], LAST_STEP)
        lost = [i for i in summary["incidents"] if i["kind"] == "lost"]
        self.assertEqual([(i["vehicle"], i["step"]) for i in lost], [(2, LAST_STEP)], summary["incidents"])

    def test_an_agent_that_dies_on_the_final_state_is_replaced_and_the_run_is_exact(self):
        """It dies before answering the final state: the plant waits for a
        replacement as for any lost vehicle, and the run completes as sim."""
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.start(procs, out, order=("plant", "agent1", "supervisor", "recorder"))
            dying = self.node(procs, "dying", "barsim-late-agent", "--vehicle", 2, "--answer-after", 0,
                              "--die-at-final")
            self.assertEqual(procs.wait(dying, 60), -signal.SIGKILL, procs.output(dying))
            wait_for_text(procs, started["plant"], "vehicle 2 lost at step", 10)
            started["agent2b"] = self.node(procs, "agent2b", "barsim-uav-agent", "--vehicle", 2)
            self.wait_all(procs, started)
        summary = self.assert_complete(out, "completed")
        self.assertEqual([(i["kind"], i["vehicle"]) for i in summary["incidents"]], [("lost", 2), ("rejoined", 2)])
        self.assert_same_as_sim(FAULTS, out)

    def test_an_agent_that_dies_on_the_final_state_unreplaced_fails_everyone(self):
        """No replacement within --rejoin-timeout: every process exits 1 (the
        agent that finished its part too), and the summary says why."""
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.start(procs, out, order=("plant", "agent1", "supervisor", "recorder"),
                                 extra={"plant": ["--rejoin-timeout", 2]})
            dying = self.node(procs, "dying", "barsim-late-agent", "--vehicle", 2, "--answer-after", 0,
                              "--die-at-final")
            self.assertEqual(procs.wait(dying, 60), -signal.SIGKILL, procs.output(dying))
            died = time.monotonic()
            self.assert_exit_within(procs, started, died, LEASE + 2 + END_BOUND + SLACK, 1)
            agent1 = procs.output(started["agent1"])
        self.assertIn("the run did not complete", agent1)
        summary = read_json(out / "summary.json")
        self.assertEqual((summary["status"], summary["failed_process"]), ("failed", "plant"))
        self.assertRegex(summary["reason"], r"^plant: vehicle 2 was lost at step 2000 and no agent rejoined")
        self.assertEqual([(i["kind"], i["vehicle"]) for i in summary["incidents"]], [("lost", 2)])

    def _recorder_stopped_after_the_last_step(self, procs, out, **kw):
        """The run's processes, the recorder stopped (SIGSTOP) while the plant
        runs on to its last step (it keeps the rows for it); returns once both
        agents answered the final state."""
        started = self.start(procs, out, **kw)
        wait_until_recorded(procs, started["recorder"], out, 100)
        os.kill(started["recorder"].pid, signal.SIGSTOP)
        for agent in ("agent1", "agent2"):
            wait_for_text(procs, started[agent], f"done at step {LAST_STEP}", 60)
        return started

    def test_a_recorder_killed_after_the_last_step_fails_everyone_and_blames_it(self):
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self._recorder_stopped_after_the_last_step(procs, out, extra={"plant": ["--rejoin-timeout", 2]})
            recorder = started.pop("recorder")
            os.kill(recorder.pid, signal.SIGKILL)
            killed = time.monotonic()
            self.assert_exit_within(procs, started, killed, LEASE + 2 + END_BOUND + SLACK, 1)
            outputs = {name: procs.output(p) for name, p in started.items()}
        self.assertRegex(outputs["plant"], r"the recorder confirmed rows 0 to -?\d+ of 2001 and did not come back "
                                           r"within 2 s \(--rejoin-timeout\)")
        self.assertIn("stopping because plant failed: plant: the recorder", outputs["supervisor"])
        self.assertNotIn("the plant made no progress", outputs["supervisor"])
        for agent in ("agent1", "agent2"):
            self.assertIn("the run did not complete", outputs[agent])

    def test_a_recorder_stopped_after_the_last_step_catches_up_and_lists_its_incidents(self):
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self._recorder_stopped_after_the_last_step(procs, out)
            time.sleep(3 * LEASE)
            os.kill(started["recorder"].pid, signal.SIGCONT)
            resumed = time.monotonic()
            self.assert_exit_within(procs, started, resumed, LEASE + END_BOUND + SLACK, 0)
        summary = self.assert_complete(out, "completed")
        self.assertEqual([(i["kind"], i["vehicle"]) for i in summary["incidents"]], [("lost", 0), ("rejoined", 0)])
        self.assert_same_as_sim(FAULTS, out)

    def test_a_supervisor_stopped_mid_run_exits_within_the_bound_of_resuming(self):
        """The plant stops at the last step granted (the supervisor is gone);
        the supervisor, resumed, leaves within the bound instead of waiting
        out its watchdog."""
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.start(procs, out, scenario=self.long_scenario())
            wait_until_recorded(procs, started["recorder"], out, 200)
            os.kill(started["supervisor"].pid, signal.SIGSTOP)
            time.sleep(3 * LEASE)
            os.kill(started["supervisor"].pid, signal.SIGCONT)
            resumed = time.monotonic()
            self.assert_exit_within(procs, started, resumed, LEASE + END_BOUND + SLACK, 1)
        summary = read_json(out / "summary.json")
        self.assertEqual((summary["status"], summary["failed_process"]), ("failed", "plant"))
        self.assertRegex(summary["reason"], rf"^plant: the supervisor \({started['supervisor'].pid}@\S+\) is gone")

    def test_a_supervisor_stopped_across_the_end_exits_within_the_bound_of_resuming(self):
        """Its grant covers the whole run, which ends while it is stopped: the
        others leave once its lease lapses, each with the run's outcome; the
        supervisor, resumed after they left, within the bound. It exits 0 if
        the recorder's last word reached it before it was stopped, else 1
        saying that the others left while it did not run."""
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.start(procs, out, extra={"supervisor": ["--horizon", 30]})
            supervisor = started.pop("supervisor")
            wait_until_recorded(procs, started["recorder"], out, 100)
            os.kill(supervisor.pid, signal.SIGSTOP)
            stopped = time.monotonic()
            try:
                self.assert_exit_within(procs, started, stopped, LEASE + END_BOUND + SLACK, 0)
            finally:
                os.kill(supervisor.pid, signal.SIGCONT)
            try:
                supervisor.wait(timeout=LEASE + END_BOUND + SLACK)
            except subprocess.TimeoutExpired:
                self.fail(f"the supervisor runs {LEASE + END_BOUND + SLACK} s after it resumed:\n"
                          f"{procs.output(supervisor)}")
            said = procs.output(supervisor)
        if supervisor.returncode != 0:
            self.assertEqual(supervisor.returncode, 1, said)
            self.assertRegex(said, r"is gone: its liveliness lapsed after this process had not run for \d+\.\d s")
        self.assert_complete(out, "completed")
        self.assert_same_as_sim(FAULTS, out)


RunEndOnCyclone, RunEndOnFastdds = on_each_middleware(RunEndCases, FaultTestCase, cyclone=0, fastdds=30)

if __name__ == "__main__":
    unittest.main()
