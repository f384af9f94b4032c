"""The distributed runtime with real processes on the loopback config: each
test has its own DDS domain id, bounds every wait and kills what it started."""
import csv
import filecmp
import json
import os
import time
import unittest
from pathlib import Path

from barsim_testlib import (INTEGRATION_SCENARIOS, LOOPBACK_CONFIG, SCENARIOS, Processes, ProcessTestCase,
                            TempDirTestCase, binary, exit_times, node_args, on_each_middleware, png_size, read_json, run,
                            start_nodes)

QUICK = INTEGRATION_SCENARIOS / "quick.toml"


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


class LockstepTest(TempDirTestCase):
    def test_run_is_byte_identical_to_sim(self):
        run_dir, sim_dir = self.tmp / "run", self.tmp / "sim"
        scenario = SCENARIOS / "experiment.toml"
        result = run([binary("barsim"), "run", str(scenario), "--out", str(run_dir), "--duration", "12",
                      "--domain", "101", "--dds-config", str(LOOPBACK_CONFIG), "--quiet", "--no-plots"], timeout=180)
        self.assertEqual(result.returncode, 0, result)
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(sim_dir), "--duration", "12", "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue(filecmp.cmp(run_dir / "trajectory.csv", sim_dir / "trajectory.csv", shallow=False),
                        "trajectory.csv of barsim run differs from barsim sim")
        summary = read_json(run_dir / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertEqual(summary["mode"], "run")
        self.assertEqual(summary["clock"], "lockstep")
        self.assertEqual(summary["rows"], 1201)
        for vehicle in summary["commands"].values():
            self.assertEqual(vehicle["deadline_misses"], 0)
        self.assertIsNone(summary["step_lateness"])  # realtime only
        for name in ["plant", "agent-1", "agent-2", "supervisor", "recorder"]:
            self.assertTrue((run_dir / "logs" / f"{name}.log").exists(), name)

    def test_the_plant_and_the_agents_run_sched_batch_the_others_the_normal_scheduler(self):
        """A lockstep step's processes run SCHED_BATCH (no privilege needed):
        a thread that wakes another runs on until it blocks, so the plant
        sends both states before an agent it woke takes its CPU
        (docs/performance.md, "Lockstep at the exchange's limit")."""
        out = self.tmp / "batch"
        programs = dict(STEP_PROGRAMS, **{"barsim-supervis": 1, "barsim-recorder": 1})
        with Processes(self.tmp) as procs:
            launcher = procs.start("run", [binary("barsim"), "run", str(QUICK), "--out", str(out), "--duration", "400",
                                           "--domain", "106", "--dds-config", str(LOOPBACK_CONFIG), "--quiet",
                                           "--no-plots"])
            threads = step_threads(launcher.pid, 30, programs)
            self.assertEqual(procs.wait(launcher, 180), 0, procs.output(launcher))
        self.assertEqual(set(threads), set(programs), threads)
        for program, named in threads.items():
            policy = SCHED_BATCH if program in STEP_PROGRAMS else SCHED_OTHER
            for name, actual in named:  # the main thread, and the middleware's receive and delivery threads
                if name in ("main", "dq.user") or name.startswith("recv"):
                    self.assertEqual(actual, policy, (program, name, named))
            self.assertIn(("recvUC", policy), named)
        for name in ["plant", "agent-1", "agent-2"]:
            self.assertNotIn("refused", (out / "logs" / f"{name}.log").read_text(), name)
        self.assertEqual(read_json(out / "summary.json")["status"], "completed")

    def _start_all(self, procs, domain, order, delays=None):
        out = self.tmp / "out"
        return start_nodes(procs, QUICK, domain, out, order, delays), out

    def _expect_success(self, procs, started, out):
        for name, p in started.items():
            self.assertEqual(procs.wait(p, 120), 0, f"{name}:\n{procs.output(p)}")
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertTrue(summary["converged"], summary)
        return summary

    def test_agents_started_before_the_plant(self):
        with Processes(self.tmp) as procs:
            started, out = self._start_all(procs, 102, ["agent1", "agent2", "recorder", "supervisor", "plant"])
            self._expect_success(procs, started, out)

    def test_agents_started_after_the_plant(self):
        with Processes(self.tmp) as procs:
            started, out = self._start_all(procs, 103, ["plant", "supervisor", "recorder", "agent2", "agent1"])
            self._expect_success(procs, started, out)

    def test_an_agent_started_late(self):
        with Processes(self.tmp) as procs:
            started, out = self._start_all(procs, 104, ["plant", "agent1", "supervisor", "recorder", "agent2"],
                                           delays={"agent2": 3.0})
            plant_output = lambda: procs.output(started["plant"])
            summary = self._expect_success(procs, started, out)
            self.assertIn("waiting for vehicle 2", plant_output())
            self.assertEqual(summary["rows"], 801)


class StartUpCases:
    """On each middleware (on_each_middleware)."""

    def test_a_missing_agent_is_named_within_the_watchdog_bound(self):
        domain = self.domain(105)
        with Processes(self.tmp) as procs:
            begin = time.monotonic()
            # The others wait longer than the plant, whose bound is under test: with the same 3 s, agent 1's
            # wait for its first state, begun before a plant slowed by a loaded machine began its own, once
            # ran out first ("agent 1: no state from the plant within 3 s") and ended the plant's.
            plant = procs.start("plant", self.node_args("barsim-plant", QUICK, domain, startup_timeout=3))
            procs.start("agent1", self.node_args("barsim-uav-agent", QUICK, domain, "--vehicle", 1, startup_timeout=10))
            procs.start("supervisor", self.node_args("barsim-supervisor", QUICK, domain, "--no-recorder",
                                                     startup_timeout=10))
            status = procs.wait(plant, 30)
            elapsed = time.monotonic() - begin
            self.assertNotEqual(status, 0)
            self.assertIn("still waiting for vehicle 2 after 3 s", procs.output(plant))
            self.assertLess(elapsed, 3 + 5)


class ExitOrderCases:
    """The others leave a run only after the supervisor's participant has
    gone, so after its exit status is decided (in a completed run: its last
    line printed), and it decides only after the recorder has written the
    run directory, whether the run completed or stopped: what
    `docker-compose up --exit-code-from supervisor` needs. All leave within a
    bounded time of the supervisor."""

    def _run_by_hand(self, scenario, domain, supervisor_last_line=""):
        out, early = self.tmp / "out", []
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, domain, out)

            def check(name):
                if name != "supervisor" and supervisor_last_line not in procs.output(started["supervisor"]):
                    early.append(name)
            begin = time.monotonic()
            times = exit_times(started, 60, check)
            statuses = {name: p.returncode for name, p in started.items()}
            logs = "\n".join(f"--- {name}\n{procs.output(p)}" for name, p in started.items())
        self.assertEqual(early, [], f"left before the supervisor's end\n{logs}")
        self.assertNotIn("warning: leaving before", logs)
        self.assertLess(max(times.values()) - times["supervisor"], 2.0, f"exit times {times}\n{logs}")
        if statuses["recorder"] == 0:  # the judge said DONE: it stays until the others have its word and left
            others = max(exited for name, exited in times.items() if name != "recorder")
            self.assertGreater(times["recorder"], others - 0.1, f"exit times {times}\n{logs}")
        self.assertLess(max(times.values()) - begin, 30.0)
        return statuses, read_json(out / "summary.json")

    def test_a_completed_run(self):
        statuses, summary = self._run_by_hand(QUICK, self.domain(114), "supervisor: the run is over")
        self.assertEqual(statuses, dict.fromkeys(statuses, 0))
        self.assertEqual(summary["status"], "completed")

    def test_a_run_stopped_by_a_slack_cable(self):
        scenario = self.write_pulse_scenario("slack.toml", "bar", "[0.0, 0.0, 60.0]", cables="rigid")
        statuses, summary = self._run_by_hand(scenario, self.domain(115))  # its error is printed as its participant goes
        self.assertEqual(statuses["supervisor"], 1)
        self.assertEqual(summary["status"], "stopped")
        self.assertTrue(summary["reason"].startswith("cable 1 went slack"), summary["reason"])


class BridgeTest(TempDirTestCase):
    def test_an_external_agent_stands_in_for_a_vehicle(self):
        """barsim run --external-agent 2 with the reference agent started
        separately as the bridge: the run is the same as barsim sim."""
        run_dir, sim_dir = self.tmp / "run", self.tmp / "sim"
        with Processes(self.tmp) as procs:
            launcher = procs.start("launcher", [binary("barsim"), "run", str(QUICK), "--out", str(run_dir),
                                                "--external-agent", "2", "--domain", "109",
                                                "--dds-config", str(LOOPBACK_CONFIG), "--quiet", "--no-plots"])
            time.sleep(1.0)
            bridge = procs.start("bridge", node_args("barsim-uav-agent", QUICK, 109, "--vehicle", 2))
            self.assertEqual(procs.wait(launcher, 120), 0, procs.output(launcher))
            self.assertEqual(procs.wait(bridge, 30), 0, procs.output(bridge))
        self.assertIn("waiting up to 30 s for the bridge standing in for agent 2", procs.output(launcher))
        self.assertFalse((run_dir / "logs" / "agent-2.log").exists())
        result = run([binary("barsim"), "sim", str(QUICK), "--out", str(sim_dir), "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue(filecmp.cmp(run_dir / "trajectory.csv", sim_dir / "trajectory.csv", shallow=False))


EVENTS = """
[simulation]
duration = 1.5
[initial]
bar_position = [0.0, 0.0, 0.5]
[[timeline.setpoint]]
time = 0.0
position = [0.0, 0.0, 0.5]
[[timeline.setpoint]]
time = 0.5
position = [0.2, 0.0, 0.5]
[[timeline.disturbance]]
time = 0.733
duration = 0.2
target = "vehicle2"
force = [0.0, 4.0, 0.0]
"""


class EventTimingTest(TempDirTestCase):
    def test_setpoint_and_disturbance_apply_at_their_effective_sim_time(self):
        base = QUICK.read_text()
        base = base[:base.index("[simulation]")]
        scenario = self.write_scenario("events.toml", base + EVENTS)
        out = self.tmp / "run"
        result = run([binary("barsim"), "run", str(scenario), "--out", str(out), "--domain", "107",
                      "--dds-config", str(LOOPBACK_CONFIG), "--quiet", "--no-plots"], timeout=120)
        self.assertEqual(result.returncode, 0, result)
        data = rows(out / "trajectory.csv")
        u1_x = [float(r["u1_x"]) for r in data]
        # At rest on the setpoint with the bar's mass known: no lateral input
        # until the new setpoint's step, 0.5 s / 0.01 s = 50.
        self.assertEqual(u1_x[:50], [0.0] * 50)
        self.assertGreater(u1_x[50], 0.1)  # pulled towards +x
        # The pulse starts at 0.733 s, inside step 73: the lateral velocity of
        # vehicle 2 jumps between rows 73 and 74 and the impulse (0.8 N s)
        # accumulates over [0.733, 0.933).
        v2_y = [float(r["v2_y"]) for r in data]
        self.assertEqual(v2_y[:74], [0.0] * 74)
        self.assertGreater(v2_y[74], 0.005)   # 7 ms of the pulse in step 73
        self.assertGreater(v2_y[94], 0.15)    # the whole 0.8 N s by step 94


class RealtimeTest(TempDirTestCase):
    def test_realtime_run_converges_and_reports_command_statistics(self):
        out = self.tmp / "run"
        begin = time.monotonic()
        result = run([binary("barsim"), "run", str(QUICK), "--out", str(out), "--clock", "realtime",
                      "--domain", "108", "--dds-config", str(LOOPBACK_CONFIG), "--quiet", "--no-plots"], timeout=120)
        elapsed = time.monotonic() - begin
        self.assertEqual(result.returncode, 0, result)
        self.assertGreater(elapsed, 8.0)  # paced to the wall clock: 8 s of sim time
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertEqual(summary["clock"], "realtime")
        self.assertTrue(summary["converged"], summary)
        self.assertAlmostEqual(summary["real_time_factor"], 1.0, delta=0.1)
        for vehicle in summary["commands"].values():
            for key in ["age_mean_ms", "age_p99_ms", "age_max_ms", "deadline_misses"]:
                self.assertIn(key, vehicle)
            # Zero-order hold: a command computed from state k is applied at the
            # end of step k, about one control period (10 ms) after it was sent.
            self.assertGreater(vehicle["age_mean_ms"], 5.0)
            self.assertLess(vehicle["age_mean_ms"], 15.0)
            self.assertLess(vehicle["deadline_misses"], 80)  # < 10% of 800 steps
        lateness = summary["step_lateness"]
        self.assertEqual(lateness["steps"], summary["commands"]["1"]["steps"])
        self.assertLessEqual(lateness["p50_ms"], lateness["p99_ms"])
        self.assertLessEqual(lateness["p99_ms"], lateness["max_ms"])
        self.assertGreater(sum(lateness["histogram"]["count"]), 0)

    def test_a_command_that_arrives_just_before_the_deadline_is_applied_at_it(self):
        """Vehicle 2's bridge answers each state 9.6 ms after it came, about
        0.25 ms before the plant's next deadline (10 ms period): inside the
        plant's last stretch before a deadline, when it sleeps and spins with
        the node's lock held. Step k is integrated with whatever arrived by
        its deadline, so those commands are on time, not one period late."""
        out = self.tmp / "late"
        # SCHED_FIFO where the privilege is there (CI has it), so that the
        # late agent keeps its timing when the tests beside it load the CPUs.
        options = ["--duration", "3", "--rt-priority", "80"]
        with Processes(self.tmp) as procs:
            launcher = procs.start("launcher", [binary("barsim"), "run", str(QUICK), "--out", str(out),
                                                "--external-agent", "2", "--domain", "157", "--clock", "realtime",
                                                "--dds-config", str(LOOPBACK_CONFIG), "--quiet", "--no-plots",
                                                *options])
            time.sleep(1.0)
            bridge = procs.start("late-agent", node_args("barsim-late-agent", QUICK, 157, "--vehicle", 2,
                                                         "--answer-after", 9.6, *options, clock="realtime"))
            self.assertEqual(procs.wait(launcher, 120), 0, procs.output(launcher))
            self.assertEqual(procs.wait(bridge, 30), 0, procs.output(bridge))
        summary = read_json(out / "summary.json")
        late, prompt = summary["commands"]["2"], summary["commands"]["1"]
        context = f"{summary['commands']}\n{procs.output(launcher)}"
        self.assertEqual(summary["status"], "completed", context)
        self.assertEqual(late["steps"], prompt["steps"], context)
        self.assertGreater(late["steps"], 290, context)
        # Arrived by the deadline: applied there, 0.3-0.5 ms after it was
        # sent (the prompt agent's about 10 ms). Held to the next deadline,
        # each would be a miss and about 10.4 ms old: 292-300 misses of 301
        # before the plant took them at the deadline; since, 0-10 (up to 86
        # without SCHED_FIFO beside two busy loops).
        self.assertLess(late["deadline_misses"], late["steps"] / 2, context)
        self.assertLess(late["age_p50_ms"], 2.0, context)
        self.assertGreater(prompt["age_p50_ms"], 8.0, context)

    def test_with_rt_the_step_threads_run_fifo_and_the_timing_is_plotted(self):
        out = self.tmp / "rt"
        with Processes(self.tmp) as procs:
            launcher = procs.start("run-rt", [binary("barsim"), "run", str(QUICK), "--out", str(out), "--clock",
                                              "realtime", "--rt", "--domain", "111", "--dds-config",
                                              str(LOOPBACK_CONFIG), "--quiet"])
            threads = step_threads(launcher.pid, 30)
            self.assertEqual(procs.wait(launcher, 120), 0, procs.output(launcher))
        logs = {name: (out / "logs" / f"{name}.log").read_text() for name in ["plant", "agent-1", "agent-2"]}
        if os.geteuid() == 0:  # as CI runs: the privilege is there
            self.assertEqual(set(threads), {"barsim-plant", "barsim-uav-agen"}, threads)
            for program, named in threads.items():
                for name, policy in named:  # the main thread, and Cyclone's receive and delivery threads
                    if name in ("main", "dq.user") or name.startswith("recv"):
                        self.assertEqual(policy, SCHED_FIFO, (program, name, named))
                self.assertIn(("recvUC", SCHED_FIFO), named)
            for name, log in logs.items():
                self.assertNotIn("refused", log, name)
        else:
            self.assertIn("--rt-priority 80: ", logs["plant"])
            self.assertIn("refused", logs["plant"])
        supervisor = (out / "logs" / "supervisor.log").read_text()
        self.assertNotIn("--rt-priority", supervisor)
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertIn("step_lateness", summary)
        self.assertEqual(png_size(out / "timing.png")[0], (1200, 650))


SCHED_OTHER, SCHED_FIFO, SCHED_BATCH = 0, 1, 3


STEP_PROGRAMS = {"barsim-plant": 1, "barsim-uav-agen": 2}  # /proc's names, truncated: how many of each


def step_threads(launcher_pid, timeout, programs=STEP_PROGRAMS):
    """The threads of barsim run's children named in programs ({name: how
    many}; default the plant and the agents) once they are all up, as
    {program: [(thread name, scheduling policy)]} (from /proc; the main
    thread is named "main")."""
    deadline = time.monotonic() + timeout
    found = {}
    while time.monotonic() < deadline:
        found = {}
        for stat in Path("/proc").glob("[0-9]*/stat"):
            try:
                text = stat.read_text()
            except OSError:
                continue
            name, rest = text[text.index("(") + 1:text.rindex(")")], text[text.rindex(")") + 2:].split()
            if int(rest[1]) == launcher_pid and name in programs:
                found.setdefault(name, []).append(stat.parent)
        if all(len(found.get(name, [])) == n for name, n in programs.items()):
            time.sleep(1.0)  # their participants and threads made
            break
        time.sleep(0.05)
    threads = {}
    for program, processes in found.items():
        for process in processes:
            for task in (process / "task").iterdir():
                try:
                    stat = (task / "stat").read_text()
                    comm = (task / "comm").read_text().strip()
                except OSError:
                    continue
                name = "main" if task.name == process.name else comm
                threads.setdefault(program, []).append((name, int(stat[stat.rindex(")") + 2:].split()[38])))
    return threads


StartUpOnCyclone, StartUpOnFastdds = on_each_middleware(StartUpCases, ProcessTestCase, cyclone=0, fastdds=60)
ExitOrderOnCyclone, ExitOrderOnFastdds = on_each_middleware(ExitOrderCases, ProcessTestCase, cyclone=0, fastdds=60)

if __name__ == "__main__":
    unittest.main()
