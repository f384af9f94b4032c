"""A process lost mid-run (docs/reliability.md): a killed agent, plant or
supervisor is named in time by everyone, a restarted agent resumes exactly,
a vehicle lost for longer than the rejoin timeout fails the run, and
realtime holds or aborts as asked. Each case runs on Cyclone DDS and on Fast
DDS (on_each_middleware), each test on its own DDS domain, every wait
bounded, everything started killed by PID (tests/integration/barsim_testlib.py)."""
import os
import re
import signal
import time
import unittest

from barsim_testlib import Processes, child_pid, on_each_middleware, read_json, wait_for_text, wait_until_recorded
from fault_testlib import DETECTION_BOUND, FAULTS, LONG_STEPS, FaultTestCase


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
        self.assertRegex(summary["reason"], "^" + died)
        self.assertRegex(said, rf"barsim run: run \S+ failed: {died}")
        self.assert_complete(out, "failed", process="agent 2")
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
        summary = self.assert_complete(out, "failed", f"plant: vehicle 2 was lost at step {step} and no agent "
                                                      "rejoined within 2 s (--rejoin-timeout)", "plant")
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
        self.assertTrue(summary["reason"].startswith(f"plant: vehicle 2's agent {killed}@"), summary["reason"])
        self.assert_complete(out, "failed", process="plant")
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
        summary = self.assert_complete(out, "failed", f"plant: {match.group(0)}", "plant")
        self.assertEqual(summary["steps"], step)


LostProcessOnCyclone, LostProcessOnFastdds = on_each_middleware(LostProcessCases, FaultTestCase, cyclone=0, fastdds=60)

if __name__ == "__main__":
    unittest.main()
