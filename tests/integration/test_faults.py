"""Faults and bad input (docs/reliability.md), with real processes on the
loopback configs: each case that involves DDS runs on Cyclone DDS and on
Fast DDS (every process on that middleware: on_each_middleware), each test
has its own DDS domain id, bounds every wait and kills what it started
(tests/integration/barsim_testlib.py)."""
import csv
import filecmp
import os
import re
import signal
import subprocess
import time
import unittest

from barsim_testlib import (INTEGRATION_SCENARIOS, LOOPBACK_CONFIG, ProcessTestCase, Processes, binary, child_pid,
                            on_each_middleware, read_json, run, wait_for_text, wait_until_recorded)

FAULTS = INTEGRATION_SCENARIOS / "faults.toml"
LEASE = 1.0                    # the default --liveliness-lease [s]
DETECTION_BOUND = LEASE + 0.5  # docs/reliability.md: a dead process is noticed within the lease
LONG_STEPS = 30000             # a lockstep run long enough (a few seconds) to kill something in
MAX_EVENTS_OF_A_KIND = 10000   # core/sim/event_limits.hpp: a run's setpoints, and its disturbances


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


class FaultTestCase(ProcessTestCase):
    def many_disturbances(self, count):
        """faults.toml with count more disturbances of 1 mN on the bar, all at t = 5 s."""
        return self.write_scenario("many.toml", FAULTS.read_text() + "".join(
            '\n[[timeline.disturbance]]\ntime = 5.0\nduration = 0.1\ntarget = "bar"\nforce = [0.0001, 0.0, 0.0]\n'
            for _ in range(count - 1)))

    def long_scenario(self, duration=LONG_STEPS / 100):
        return self.write_scenario("long.toml", FAULTS.read_text().replace("duration = 20.0",
                                                                            f"duration = {duration}"))

    def assert_complete(self, out, status):
        """The run directory holds a row for every step up to the last one recorded."""
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], status)
        table = rows(out / "trajectory.csv")
        self.assertEqual(len(table), summary["rows"])
        self.assertEqual(summary["rows"], summary["steps"] + 1)
        self.assertEqual([int(r["step"]) for r in table], list(range(summary["steps"] + 1)))
        return summary

    def assert_same_as_sim(self, scenario, out):
        sim = self.tmp / "sim"
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(sim), "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue(filecmp.cmp(out / "trajectory.csv", sim / "trajectory.csv", shallow=False),
                        "the trajectory differs from barsim sim")

    def wait_all(self, procs, started, expected=0, timeout=120):
        for name, p in started.items():
            self.assertEqual(procs.wait(p, timeout), expected, f"{name}:\n{procs.output(p)}")

    def check_a_killed_plant(self, domain):
        """SIGKILL to the plant mid-run: the others exit 1 within the lease,
        naming it, and the recording is whole up to its end."""
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, domain, out)
            wait_until_recorded(procs, started["recorder"], out, 200)
            os.kill(started["plant"].pid, signal.SIGKILL)
            begin = time.monotonic()
            for name in ["agent1", "agent2", "supervisor", "recorder"]:
                self.assertEqual(procs.wait(started[name], 30), 1, procs.output(started[name]))
                self.assertRegex(procs.output(started[name]),
                                 rf"the plant \({started['plant'].pid}@\S+\) is gone: its liveliness lapsed")
            self.assertLess(time.monotonic() - begin, DETECTION_BOUND + 1.0)
        summary = read_json(out / "summary.json")
        self.assertRegex(summary["status"], rf"^failed: the plant \({started['plant'].pid}@\S+\) is gone")
        self.assertEqual(len(rows(out / "trajectory.csv")), summary["rows"])
        self.assertGreater(summary["rows"], 0)


class WireInputCases:
    """A stray publisher (barsim-inject) sends what a broken bridge would."""

    def _run_with_injection(self, domain, what, scenario=FAULTS):
        out = self.tmp / "out"
        # A run id for everyone: the processes join the run before its
        # supervisor announces it.
        run_id = ["--run-id", f"inject-{domain}"]
        with Processes(self.tmp) as procs:
            inject = procs.start("inject", self.node_args("barsim-inject", scenario, domain, "--what", what, *run_id))
            # The supervisor's grant starts the run: only once the injector
            # sees the plant's states, so that it injects at the step it means.
            started = self.nodes(procs, scenario, domain, out, order=("plant", "agent1", "agent2", "recorder"),
                                 common=run_id)
            wait_for_text(procs, inject, "inject: matched the plant's state writer", 60)
            started.update(self.nodes(procs, scenario, domain, out, order=("supervisor",), common=run_id))
            self.assertEqual(procs.wait(inject, 60), 0, procs.output(inject))
            self.wait_all(procs, started)
            outputs = {name: procs.output(p) for name, p in started.items()}
        summary = self.assert_complete(out, "completed")
        self.assert_same_as_sim(scenario, out)  # refused samples change nothing
        return outputs, summary

    def test_the_plant_rejects_bad_commands_counts_them_and_carries_on(self):
        outputs, summary = self._run_with_injection(self.domain(120), "commands")
        plant = outputs["plant"]
        for reason in ["unknown vehicle id: 7 (expected 1 or 2)",
                       "on another vehicle's topic: vehicle 2's command on barsim/command/1 (expected vehicle 1's)",
                       "not from the assigned agent: vehicle 1's command from incarnation",
                       "non-finite values: vehicle 1's command for step",
                       "implausibly large thrust: vehicle 1's |thrust| = 1e+06 N",
                       "wrong step: vehicle 1's command for step"]:
            self.assertIn(f"rejected a command", plant)
            self.assertIn(reason, plant)
        self.assertIn("6 commands and 0 disturbances rejected", plant)
        self.assertEqual(summary["rejected_commands"], 6)
        # The run directory alone says what was refused, by whom and why.
        rejected = summary["rejected"]
        self.assertEqual(len(rejected), 6, rejected)
        self.assertEqual({(r["by"], r["kind"]) for r in rejected}, {("plant", "command")})
        for reason in ["unknown vehicle id: 7", "on another vehicle's topic", "not from the assigned agent",
                       "non-finite values",
                       "implausibly large thrust", "wrong step"]:
            self.assertTrue(any(r["reason"].startswith(reason) for r in rejected), reason)
        self.assertTrue(summary["timeline_applied"])

    def test_agents_reject_bad_setpoints_and_report_them(self):
        # The run must outlast the samples' way to the agents: the 2000 steps of
        # faults.toml can end in lockstep before the last of the five is taken
        # (seen once in CI: 2 of 5 reported, the run complete and correct).
        outputs, _ = self._run_with_injection(self.domain(121), "setpoints", self.long_scenario())
        for agent in ["agent1", "agent2"]:
            output = outputs[agent]
            self.assertEqual(output.count("rejected setpoint"), 5, output)
            for reason in ["non-finite values", "position 2000 m from the origin (expected within 1000 m)",
                           "pitch 1.55 rad (expected |pitch| <= 1.484 rad, 85 deg)",
                           "setpoint number 3 is not in this run (expected 1 to 2)",
                           "setpoint number 1 was already received"]:
                self.assertIn(reason, output)
            self.assertIn("keeping the previous setpoint", output)
            self.assertIn("5 setpoints rejected", output)
        # The run directory alone says what was refused, by whom and why, and
        # that the run's own setpoints were applied by both agents.
        summary = read_json(self.tmp / "out" / "summary.json")
        rejected = summary["rejected"]
        self.assertEqual(len(rejected), 10, rejected)
        for agent in ["agent 1", "agent 2"]:
            mine = [r for r in rejected if r["by"] == agent]
            self.assertEqual([r["kind"] for r in mine], ["setpoint"] * 5)
            self.assertEqual(sorted(r["sequence"] for r in mine), [1, 2, 2, 2, 3])
        self.assertTrue(summary["timeline_applied"])
        events = rows(self.tmp / "out" / "events.csv")
        self.assertEqual(len([e for e in events if e["kind"] == "rejected"]), 10)
        self.assertEqual({(e["sequence"], e["by"]) for e in events if e["kind"] == "applied"},
                         {("1", "agent 1"), ("1", "agent 2"), ("2", "agent 1"), ("2", "agent 2"), ("1", "plant")})

    def test_the_plant_rejects_bad_disturbances(self):
        outputs, _ = self._run_with_injection(self.domain(122), "disturbances", self.long_scenario())
        plant = outputs["plant"]
        self.assertIn("rejected disturbance 1 (t = 0.11 s): non-finite values", plant)
        self.assertIn("disturbance number 2 is not in this run (expected 1 to 1)", plant)
        self.assertIn("0 commands and 2 disturbances rejected", plant)
        summary = read_json(self.tmp / "out" / "summary.json")
        self.assertEqual([(r["by"], r["kind"], r["sequence"]) for r in summary["rejected"]],
                         [("plant", "disturbance", 1), ("plant", "disturbance", 2)])

    def test_as_many_disturbances_as_a_run_may_have_at_one_instant_run_as_in_sim(self):
        """What the parser accepts the wire carries: as many disturbances as a
        run may have (core/sim/event_limits.hpp), all applied at one step, and
        a report of each (1000 such failed: a writer blocked in the plant's
        delivery thread until it timed out, "write barsim/report: Timeout")."""
        out = self.tmp / "run"
        result = run(self.barsim_run(self.many_disturbances(MAX_EVENTS_OF_A_KIND), out, self.domain(118), "--quiet",
                                     "--no-plots"), timeout=180)
        self.assertEqual(result.returncode, 0, result)
        summary = self.assert_complete(out, "completed")
        self.assertEqual(len([e for e in summary["timeline"] if e["kind"] == "disturbance"]), MAX_EVENTS_OF_A_KIND)
        self.assertTrue(summary["timeline_applied"])
        self.assert_same_as_sim(self.tmp / "many.toml", out)

    def test_a_second_agent_for_a_vehicle_a_live_agent_flies_is_refused_by_name(self):
        """It waits two leases and a second (the first might have just died),
        then leaves without a word in the run: the run is as if alone."""
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            domain = self.domain(123)
            started = self.nodes(procs, FAULTS, domain, out, order=("plant", "supervisor", "recorder", "agent1"))
            first = started["agent1"]
            wait_for_text(procs, first, "vehicle 1 assigned", 30)
            second = procs.start("agent1b", self.node_args("barsim-uav-agent", FAULTS, domain, "--vehicle", 1))
            self.assertEqual(procs.wait(second, 30), 2, procs.output(second))
            self.assertRegex(procs.output(second), rf"agent 1: run \S+ on domain {domain} is taken: its vehicle 1 is "
                                                   rf"flown by agent {first.pid}@\S+ \(still live after 3 s\)")
            started.update(self.nodes(procs, FAULTS, domain, out, order=("agent2",)))
            self.wait_all(procs, started)
        summary = self.assert_complete(out, "completed")
        self.assertEqual(summary["incidents"], [])
        self.assertNotIn(f"{second.pid}@", (out / "events.csv").read_text())
        self.assert_same_as_sim(FAULTS, out)

    def test_of_two_agents_started_at_once_for_a_vehicle_one_flies_and_the_other_is_refused(self):
        """Whichever is first flies. The other finds the vehicle taken while
        it joins (exit 2, nothing in the run), or, if both declared READY
        before either heard the other, the plant refuses it (exit 1, a
        `refused` incident naming both)."""
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            domain = self.domain(119)
            started = self.nodes(procs, FAULTS, domain, out, order=("plant", "supervisor", "recorder"))
            twins = [procs.start(f"agent1-{k}", self.node_args("barsim-uav-agent", FAULTS, domain, "--vehicle", 1))
                     for k in "ab"]
            # Agent 2 answers after 5 ms: the run lasts past the refusal (three seconds), the trajectory unchanged.
            started["agent2"] = procs.start("agent2", self.node_args("barsim-late-agent", FAULTS, domain, "--vehicle",
                                                                     2, "--answer-after", 5))
            statuses = sorted(procs.wait(p, 60) for p in twins)
            said = "\n".join(procs.output(p) for p in twins)
            self.assertIn(statuses, ([0, 1], [0, 2]), said)
            flew, refused = sorted(twins, key=lambda p: p.returncode)
            self.wait_all(procs, started)
            plant = procs.output(started["plant"])
        summary = self.assert_complete(out, "completed")
        if refused.returncode == 1:
            self.assertIn(f"agent 1: refused: vehicle 1 is flown by agent {flew.pid}@", said)
            self.assertRegex(plant, rf"refused agent {refused.pid}@\S+ for vehicle 1: it is flown by agent {flew.pid}@")
            self.assertEqual([(i["kind"], i["vehicle"]) for i in summary["incidents"]], [("refused", 1)])
        else:
            self.assertRegex(said, rf"its vehicle 1 is flown by agent {flew.pid}@\S+ \(still live after 3 s\)")
            self.assertEqual(summary["incidents"], [])
        self.assert_same_as_sim(FAULTS, out)


class LostProcessCases:
    def _kill_when_running(self, procs, started, victim, out, rows_before=200):
        """SIGKILLs started[victim] once the recorder has written rows_before rows; returns the time."""
        wait_until_recorded(procs, started["recorder"], out, rows_before)
        os.kill(started[victim].pid, signal.SIGKILL)
        return time.monotonic()

    def _lost_line(self, plant_output, vehicle, agent_pid):
        match = re.search(rf"vehicle {vehicle} lost at step (\d+): agent {agent_pid}@\S+'s liveliness lapsed, "
                          r"detected ([0-9.]+) s after its last command", plant_output)
        self.assertIsNotNone(match, plant_output)
        return int(match.group(1)), float(match.group(2))

    def test_a_killed_agent_is_named_in_time_and_a_restarted_one_resumes_exactly(self):
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(124), out)
            plant, killed = started["plant"], started["agent2"]
            killed_at = self._kill_when_running(procs, started, "agent2", out)
            del started["agent2"]
            seen = wait_for_text(procs, plant, "vehicle 2 lost at step", 10)
            self.assertLess(seen - killed_at, DETECTION_BOUND)
            step, latency = self._lost_line(procs.output(plant), 2, killed.pid)
            self.assertGreater(step, 0)
            self.assertLess(step, LONG_STEPS)
            self.assertLess(latency, DETECTION_BOUND)
            self.assertIn(f"paused at step {step}, waiting up to 60 s for an agent to rejoin", procs.output(plant))
            time.sleep(2.0)  # paused: the others wait without timing out
            for name, p in started.items():
                self.assertIsNone(p.poll(), f"{name} ended while the plant was paused:\n{procs.output(p)}")
            restarted = procs.start("agent2b", self.node_args("barsim-uav-agent", scenario, self.domain(124),
                                                                "--vehicle", 2))
            started["agent2b"] = restarted
            self.wait_all(procs, started)
            self.assertIn(f"vehicle 2 rejoined at step {step}: agent {restarted.pid}@", procs.output(plant))
            self.assertIn(f"rejoined at step {step}: integrator and attitude re-initialised from the plant's state",
                          procs.output(restarted))
        summary = self.assert_complete(out, "completed")
        self.assertEqual(summary["rows"], LONG_STEPS + 1)
        self.assertEqual([i["kind"] for i in summary["incidents"]], ["lost", "rejoined"])
        self.assertAlmostEqual(summary["incidents"][0]["latency_s"], latency, places=3)
        events = (out / "events.csv").read_text()
        self.assertIn(",lost,", events)
        self.assertIn(",rejoined,", events)
        self.assert_same_as_sim(scenario, out)  # the restarted agent resumed exactly where the dead one stopped

    def test_barsim_run_ends_the_run_when_a_child_dies_and_says_who_everywhere(self):
        """barsim run restarts nothing: a child killed mid-run ends the run at
        once (not after the plant's --rejoin-timeout), and the printed
        verdict, summary.json and the exit status all say it failed and why."""
        scenario, out = self.long_scenario(), self.tmp / "run"
        with Processes(self.tmp) as procs:
            launcher = procs.start("launcher", self.barsim_run(scenario, out, self.domain(117), "--no-plots"))
            wait_until_recorded(procs, launcher, out, 200)
            victim = child_pid(launcher, "barsim-uav-agent", "--vehicle", "2")
            os.kill(victim, signal.SIGKILL)
            killed = time.monotonic()
            self.assertEqual(procs.wait(launcher, 60), 1, procs.output(launcher))
            took, said = time.monotonic() - killed, procs.output(launcher)
        self.assertLess(took, 5.0, said)
        summary = read_json(out / "summary.json")
        # "at step N" unless barsim run had not yet heard the plant's progress (a loaded machine, Fast DDS).
        died = rf"agent 2 \({victim}@\S+\) died( at step \d+)?: killed by signal 9 \(SIGKILL\)"
        self.assertRegex(summary["status"], "^failed: " + died)
        self.assertRegex(said, rf"barsim run: run \S+ failed: {died}")
        self.assert_complete(out, summary["status"])
        self.assertEqual(summary["incidents"][-1]["kind"], "died")
        self.assertEqual(summary["incidents"][-1]["vehicle"], 2)
        self.assertGreater(summary["incidents"][-1]["step"], 0)
        self.assertEqual(summary["processes"]["agent 2"]["exit_status"], 128 + signal.SIGKILL)
        died_rows = [r for r in (out / "events.csv").read_text().splitlines() if ",died," in r]
        self.assertEqual(len(died_rows), 1, died_rows)
        self.assertTrue(died_rows[0].endswith(",barsim run,"), died_rows)

    def test_a_lost_vehicle_fails_the_run_after_the_rejoin_timeout(self):
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(125), out, extra={"plant": ["--rejoin-timeout", 2]})
            plant = started["plant"]
            self._kill_when_running(procs, started, "agent2", out)
            begin = time.monotonic()
            self.assertEqual(procs.wait(plant, 30), 1, procs.output(plant))
            self.assertLess(time.monotonic() - begin, DETECTION_BOUND + 2 + 2)
            step, _ = self._lost_line(procs.output(plant), 2, started["agent2"].pid)
            self.assertIn(f"vehicle 2 was lost at step {step} and no agent rejoined within 2 s (--rejoin-timeout)",
                          procs.output(plant))
            for name in ["agent1", "supervisor", "recorder"]:
                self.assertEqual(procs.wait(started[name], 30), 1, procs.output(started[name]))
            self.assertIn("the plant ended the run", procs.output(started["agent1"]))
        summary = self.assert_complete(out, f"failed: plant: vehicle 2 was lost at step {step} and no agent "
                                            "rejoined within 2 s (--rejoin-timeout)")
        self.assertEqual(summary["steps"], step - 1)

    def test_an_agent_that_takes_a_vehicle_over_and_never_answers_fails_the_run_after_the_rejoin_timeout(self):
        """A bridge that hangs once given its vehicle must not hold a paused
        run forever: the rejoin timeout bounds it as it bounds a lost vehicle."""
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(116), out, extra={"plant": ["--rejoin-timeout", 3]})
            plant = started["plant"]
            self._kill_when_running(procs, started, "agent2", out)
            wait_for_text(procs, plant, "vehicle 2 lost at step", 10)
            mute = procs.start("mute", self.node_args("barsim-inject", scenario, self.domain(116), "--what",
                                                      "mute-agent"))
            wait_for_text(procs, plant, f"vehicle 2 rejoined at step", 10)
            begin = time.monotonic()
            self.assertEqual(procs.wait(plant, 30), 1, procs.output(plant))
            self.assertLess(time.monotonic() - begin, 3 + 2)
            step, _ = self._lost_line(procs.output(plant), 2, started["agent2"].pid)
            self.assertIn(f"vehicle 2's agent {mute.pid}@", procs.output(plant))
            self.assertIn(f"took it over at step {step} but has not answered state {step} within 3 s "
                          "(--rejoin-timeout)", procs.output(plant))
            for name in ["agent1", "supervisor", "recorder"]:
                self.assertEqual(procs.wait(started[name], 30), 1, procs.output(started[name]))
            self.assertEqual(procs.wait(mute, 30), 0, procs.output(mute))

    def _realtime_loss(self, domain, policy):
        scenario, out = FAULTS, self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, domain, out, clock="realtime", common=["--duration", 4],
                                  extra={"plant": ["--on-vehicle-loss", policy]})
            killed_at = self._kill_when_running(procs, started, "agent2", out, rows_before=100)
            seen = wait_for_text(procs, started["plant"], "vehicle 2 lost at step", 10)
            self.assertLess(seen - killed_at, DETECTION_BOUND)
            statuses = {name: procs.wait(p, 60) for name, p in started.items() if name != "agent2"}
            outputs = {name: procs.output(p) for name, p in started.items()}
        killed = started["agent2"].pid
        step, latency = self._lost_line(outputs["plant"], 2, killed)
        self.assertGreater(step, 50)  # a second of real time at 100 Hz, give or take start-up
        self.assertLess(latency, DETECTION_BOUND)
        return out, statuses, outputs, (step, latency, killed)

    def test_realtime_holds_a_lost_vehicles_last_command_and_reports_the_latency(self):
        out, statuses, outputs, (step, latency, _) = self._realtime_loss(self.domain(126), "hold")
        self.assertEqual(statuses, {"plant": 0, "agent1": 0, "supervisor": 0, "recorder": 0}, outputs)
        self.assertIn("holding its last command", outputs["plant"])
        summary = self.assert_complete(out, "completed")
        self.assertEqual(summary["rows"], 401)
        lost = summary["incidents"][0]
        self.assertEqual((lost["kind"], lost["vehicle"], lost["step"]), ("lost", 2, step))
        self.assertAlmostEqual(lost["latency_s"], latency, places=3)

    def test_realtime_aborts_on_a_lost_vehicle_when_asked_to(self):
        out, statuses, outputs, (step, latency, killed) = self._realtime_loss(self.domain(127), "abort")
        self.assertEqual(statuses["plant"], 1, outputs["plant"])
        self.assertIn(f"vehicle 2's agent {killed}@", outputs["plant"])
        self.assertIn(f"was lost at step {step} (detected {latency:.3f} s after its last command)", outputs["plant"])
        for name in ["agent1", "supervisor", "recorder"]:
            self.assertEqual(statuses[name], 1, outputs[name])
        summary = read_json(out / "summary.json")
        self.assertTrue(summary["status"].startswith(f"failed: plant: vehicle 2's agent {killed}@"),
                        summary["status"])
        self.assert_complete(out, summary["status"])
        self.assertGreaterEqual(summary["steps"], step - 1)

    def test_a_killed_plant_makes_everyone_exit_with_a_clear_message(self):
        self.check_a_killed_plant(self.domain(128))

    def test_a_killed_supervisor_stops_the_plant_at_the_last_granted_step(self):
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(129), out)
            self._kill_when_running(procs, started, "supervisor", out)
            plant = started["plant"]
            self.assertEqual(procs.wait(plant, 30), 1, procs.output(plant))
            match = re.search(rf"the supervisor \({started['supervisor'].pid}@\S+\) is gone: its liveliness lapsed: "
                              r"stopped at step (\d+), the last step it granted", procs.output(plant))
            self.assertIsNotNone(match, procs.output(plant))
            for name in ["agent1", "agent2", "recorder"]:
                self.assertEqual(procs.wait(started[name], 30), 1, procs.output(started[name]))
        step = int(match.group(1))
        self.assertLess(step, LONG_STEPS)
        summary = self.assert_complete(out, f"failed: plant: {match.group(0)}")
        self.assertEqual(summary["steps"], step)


class ShutdownCases:
    def _processes_on_domain(self, domain):
        ps = subprocess.run(["ps", "-eo", "pid,args"], capture_output=True, text=True, timeout=10).stdout
        return [line for line in ps.splitlines() if f"--domain {domain} " in line and "barsim-" in line]

    def test_sigint_to_barsim_run_leaves_a_complete_run_marked_interrupted(self):
        scenario, out = self.long_scenario(), self.tmp / "run"
        with Processes(self.tmp) as procs:
            launcher = procs.start("launcher", self.barsim_run(scenario, out, self.domain(130), "--no-plots"))
            wait_until_recorded(procs, launcher, out, 200)
            os.kill(launcher.pid, signal.SIGINT)
            self.assertEqual(procs.wait(launcher, 60), 130, procs.output(launcher))
            self.assertIn("barsim run: stopping on signal 2", procs.output(launcher))
        self.assertEqual(self._processes_on_domain(self.domain(130)), [])
        summary = self.assert_complete(out, "interrupted")
        self.assertLess(summary["steps"], LONG_STEPS)
        self.assertGreater(summary["steps"], 0)
        for name in ["plant", "agent-1", "agent-2", "supervisor", "recorder"]:
            self.assertIn("interrupted", (out / "logs" / f"{name}.log").read_text(), name)

    def test_sigterm_to_one_process_ends_the_run_cleanly_and_marked_interrupted(self):
        scenario, out = self.long_scenario(), self.tmp / "out"
        with Processes(self.tmp) as procs:
            started = self.nodes(procs, scenario, self.domain(131), out)
            wait_until_recorded(procs, started["recorder"], out, 200)
            os.kill(started["agent1"].pid, signal.SIGTERM)
            statuses = {name: procs.wait(p, 30) for name, p in started.items()}
            outputs = {name: procs.output(p) for name, p in started.items()}
        self.assertEqual(statuses, dict.fromkeys(started, 130), outputs)
        self.assertIn("agent 1: interrupted", outputs["agent1"])
        self.assertIn("plant: stopping because the agent 1 was interrupted", outputs["plant"])
        self.assertIn("recorder: stopping because the plant was interrupted: plant: stopping because the agent 1 was "
                      "interrupted", outputs["recorder"])
        summary = self.assert_complete(out, "interrupted")
        self.assertGreater(summary["steps"], 0)


class PhysicsCases:
    def test_a_slack_cable_stops_sim_and_run_alike_with_an_event(self):
        scenario = self.write_pulse_scenario("slack.toml", "bar", "[0.0, 0.0, 60.0]")
        sim, out = self.tmp / "sim", self.tmp / "run"
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(sim), "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 1, result)
        message = "cable 1 went slack in the step to t = 1.010 s (tension -15.36 N): the rigid-cable model no " \
                  "longer holds"
        self.assertIn(message, result.stderr)
        summary = self.assert_complete(sim, f"stopped: {message}")
        self.assertEqual(summary["steps"], 100)
        self.assertIn(f'1.01,fault,,"{message}"', (sim / "events.csv").read_text())
        result = run(self.barsim_run(scenario, out, self.domain(132), "--quiet", "--no-plots"), timeout=180)
        self.assertEqual(result.returncode, 1, result)
        self.assertIn(message, result.stdout + result.stderr)
        self.assert_complete(out, f"stopped: {message}")
        self.assertTrue(filecmp.cmp(out / "trajectory.csv", sim / "trajectory.csv", shallow=False))
        self.assertIn(f'1.01,fault,,"{message}"', (out / "events.csv").read_text())

class SimFaultTest(FaultTestCase):
    """barsim sim alone: no middleware."""

    def test_sigint_to_barsim_sim_keeps_every_step_so_far(self):
        scenario, out = self.long_scenario(3000), self.tmp / "sim"
        with Processes(self.tmp) as procs:
            sim = procs.start("sim", [binary("barsim"), "sim", str(scenario), "--out", str(out), "--quiet",
                                      "--no-plots"])
            wait_until_recorded(procs, sim, out, 1000)
            os.kill(sim.pid, signal.SIGINT)
            self.assertEqual(procs.wait(sim, 30), 130, procs.output(sim))
            summary = self.assert_complete(out, "interrupted")
            self.assertIn(f"barsim sim: interrupted at step {summary['steps']}", procs.output(sim))
        self.assertLess(summary["steps"], 300000)

    def test_a_diverging_state_stops_the_run_naming_the_quantity(self):
        scenario = self.write_pulse_scenario("diverge.toml", "bar", "[0.0, 0.0, -100000.0]")
        sim = self.tmp / "sim"
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(sim), "--quiet", "--no-plots"])
        self.assertEqual(result.returncode, 1, result)
        message = "the state diverged at t = 1.010 s: |v| = 143.1 m/s (bound 100 m/s)"
        self.assertIn(message, result.stderr)
        self.assert_complete(sim, f"stopped: {message}")
        self.assertIn(",fault,", (sim / "events.csv").read_text())


class ScenarioRefusalTest(FaultTestCase):
    def _refused(self, scenario, status, *args):
        out = self.tmp / "run"
        result = run([binary("barsim"), "run", str(scenario), "--out", str(out), "--domain", "133",
                      "--dds-config", str(LOOPBACK_CONFIG), "--no-plots", *args])
        self.assertEqual(result.returncode, status, result)
        self.assertFalse(out.exists(), "nothing may start")
        return result

    def test_run_refuses_a_bad_scenario_before_starting_anything(self):
        text = FAULTS.read_text()
        cases = [
            (text.replace("mass = 3.53", "mass = -3.53"), "mass = -3.53 is invalid"),
            (text.replace("kd_x = 2.5", "kd_x = 2.5\nkdx = 1.0"), "did you mean 'kd_x'"),
            (text.replace("attachment = -1.0", "attachment = 0.5"), "attachment"),
            (text.replace("k_r = 6.0", 'k_r = "fast"'), "k_r"),
            (text + "\n[control.saturation]\nposition_x = 20.0\nvelocity_x = 20.0\nposition_y = 20.0\n"
                    "velocity_y = 20.0\nposition_z = 20.0\nvelocity_z = 20.0\nyaw_rate = 20.0\nintegral = 30.0\n",
             "companion eqs. 49-50"),
        ]
        for i, (scenario_text, expected) in enumerate(cases):
            with self.subTest(expected=expected):
                path = self.write_scenario(f"bad{i}.toml", scenario_text)
                result = self._refused(path, 2)
                self.assertRegex(result.stderr, rf"bad{i}\.toml:\d+: ")
                self.assertIn(expected, result.stderr)

    def test_run_refuses_one_disturbance_more_than_a_run_may_have(self):
        result = self._refused(self.many_disturbances(MAX_EVENTS_OF_A_KIND + 1), 2)
        self.assertRegex(result.stderr, r"many\.toml:\d+: timeline\.disturbance: 10001 disturbances: expected at "
                                        r"most 10000 \(a run's limit on each kind of event\)")

    def test_run_refuses_unstable_gains_unless_allowed_and_marks_the_summary(self):
        path = self.write_scenario("slow.toml", FAULTS.read_text().replace("k_r = 6.0", "k_r = 0.5"))
        result = self._refused(path, 3)
        self.assertIn("not Hurwitz", result.stderr)
        self.assertIn("--allow-unstable", result.stderr)
        out = self.tmp / "run"
        result = run([binary("barsim"), "run", str(path), "--out", str(out), "--domain", "134",
                      "--dds-config", str(LOOPBACK_CONFIG), "--quiet", "--no-plots", "--allow-unstable",
                      "--duration", "1.0"], timeout=120)
        self.assertEqual(result.returncode, 0, result)
        summary = read_json(out / "summary.json")
        self.assertTrue(summary["unstable_allowed"])
        self.assertFalse(summary["analysis"]["stable"])
        self.assertEqual(summary["analysis"]["unstable_setpoints"], [1, 2])


WireInputOnCyclone, WireInputOnFastdds = on_each_middleware(WireInputCases, FaultTestCase, cyclone=0, fastdds=60)
LostProcessOnCyclone, LostProcessOnFastdds = on_each_middleware(LostProcessCases, FaultTestCase, cyclone=0, fastdds=60)
ShutdownOnCyclone, ShutdownOnFastdds = on_each_middleware(ShutdownCases, FaultTestCase, cyclone=0, fastdds=60)
PhysicsOnCyclone, PhysicsOnFastdds = on_each_middleware(PhysicsCases, FaultTestCase, cyclone=0, fastdds=60)

if __name__ == "__main__":
    unittest.main()
