"""Fast DDS as barsim's second middleware, with real processes on the
loopback configs: every process on Fast DDS, and runs that mix the two
middlewares (started by hand and through barsim run --dds-for), give the
trajectory of barsim sim byte for byte; a realtime run reports its command
ages; and no datagram leaves the loopback interface. (The fault tests of
test_wire_input, test_lost_process, test_faults, test_integrity,
test_stalled_process, test_memory and test_run_end run on both
middlewares.) Each test has its own DDS domain id (190-199), bounds every
wait and kills what it started."""
import filecmp
import os
import unittest
from pathlib import Path

from barsim_testlib import (FASTDDS_LOOPBACK_CONFIG, INTEGRATION_SCENARIOS, LOOPBACK_CONFIG, SCENARIOS, Processes,
                            binary, read_json, run, start_nodes, wait_until_recorded)
from fault_testlib import FaultTestCase

QUICK = INTEGRATION_SCENARIOS / "quick.toml"
EXPERIMENT = SCENARIOS / "experiment.toml"
ROLES = ("plant", "agent1", "agent2", "supervisor", "recorder")
# (a): plant and agent 1 on Fast DDS, the others on Cyclone; (b): the reverse.
MIXED_A = {"plant": "fastdds", "agent1": "fastdds"}
MIXED_B = {"agent2": "fastdds", "supervisor": "fastdds", "recorder": "fastdds"}


def barsim_run(scenario, out, domain, *extra, dds="fastdds"):
    config = FASTDDS_LOOPBACK_CONFIG if dds == "fastdds" else LOOPBACK_CONFIG
    return [binary("barsim"), "run", str(scenario), "--out", str(out), "--domain", str(domain), "--dds", dds,
            "--dds-config", str(config), "--quiet", "--no-plots", *map(str, extra)]


def tx_packets():
    """Datagrams sent so far on every interface but loopback of this
    process's network namespace (/proc/net/dev; /sys/class/net shows the
    namespace sysfs was mounted in). In the tests' own namespace
    (scripts/private-network.sh) there is none, so the bound addresses
    (udp_addresses) are what catch a process off the loopback there."""
    total = 0
    for line in Path("/proc/net/dev").read_text().splitlines()[2:]:
        iface, _, counters = line.partition(":")
        if iface.strip() != "lo":
            total += int(counters.split()[9])  # 8 receive counters, then bytes and packets sent
    return total


def udp_addresses(pid):
    """The local addresses of a process's UDP sockets, from /proc."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    addresses = []
    for table in ("udp", "udp6"):
        for line in Path(f"/proc/{pid}/net/{table}").read_text().splitlines()[1:]:
            fields = line.split()
            if fields[9] in inodes:
                address = fields[1].split(":")[0]
                addresses.append(".".join(str(int(address[i:i + 2], 16)) for i in (6, 4, 2, 0))
                                 if table == "udp" else address)
    return addresses


class SameTrajectoryTest(FaultTestCase):
    def assert_run_is_sim(self, scenario, out, duration=None):
        sim = self.tmp / "sim"
        extra = ["--duration", str(duration)] if duration else []
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(sim), "--quiet", "--no-plots", *extra])
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue(filecmp.cmp(out / "trajectory.csv", sim / "trajectory.csv", shallow=False),
                        "the trajectory differs from barsim sim")
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        return summary

    def test_every_process_on_fastdds_gives_the_trajectory_of_sim(self):
        out = self.tmp / "run"
        result = run(barsim_run(EXPERIMENT, out, 190, "--duration", 12), timeout=180)
        self.assertEqual(result.returncode, 0, result)
        summary = self.assert_run_is_sim(EXPERIMENT, out, duration=12)
        self.assertEqual(summary["rows"], 1201)
        self.assertEqual({name: p["dds"] for name, p in summary["processes"].items()},
                         dict.fromkeys(["recorder", "plant", "agent 1", "agent 2", "supervisor"], "fastdds"))

    def test_mixed_runs_through_barsim_run_give_the_trajectory_of_sim(self):
        for case, (domain, dds, mixed) in {"a": (191, "cyclone", MIXED_A), "b": (192, "fastdds", {
                role: "cyclone" for role in ("plant", "agent1")})}.items():
            with self.subTest(case=case):
                out = self.tmp / f"run-{case}"
                for_args = [arg for role, impl in mixed.items() for arg in ("--dds-for", f"{role}={impl}")]
                result = run(barsim_run(QUICK, out, domain, *for_args, dds=dds), timeout=180)
                self.assertEqual(result.returncode, 0, result)
                summary = self.assert_run_is_sim(QUICK, out)
                on_fastdds = {name for name, p in summary["processes"].items() if p["dds"] == "fastdds"}
                self.assertEqual(on_fastdds, {"plant", "agent 1"} if case == "a"
                                 else {"agent 2", "supervisor", "recorder"})

    def test_mixed_runs_started_by_hand_give_the_trajectory_of_sim(self):
        for case, (domain, mixed) in {"a": (193, MIXED_A), "b": (194, MIXED_B)}.items():
            with self.subTest(case=case):
                out = self.tmp / f"hand-{case}"
                with Processes(self.tmp) as procs:
                    started = start_nodes(procs, QUICK, domain, out, dds=mixed)
                    self.wait_all(procs, started)
                self.assert_run_is_sim(QUICK, out)

    def test_a_process_given_the_other_middlewares_configuration_refuses_it(self):
        result = run([binary("barsim-plant"), str(QUICK), "--domain", "195", "--dds", "fastdds",
                      "--dds-config", str(LOOPBACK_CONFIG), "--startup-timeout", "2"], timeout=30)
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("is a configuration of Cyclone DDS, but this process runs on Fast DDS", result.stderr)

    def test_barsim_run_refuses_a_bad_dds_for(self):
        result = run(barsim_run(QUICK, self.tmp / "bad", 195, "--dds-for", "pilot=fastdds"))
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("--dds-for pilot=fastdds: expected ROLE=IMPL", result.stderr)


class LoopbackTest(FaultTestCase):
    def test_a_realtime_run_reports_its_command_ages_and_stays_on_loopback(self):
        out = self.tmp / "run"
        sent_before = tx_packets()
        with Processes(self.tmp) as procs:
            launcher = procs.start("launcher", [binary("barsim"), "run", str(QUICK), "--out", str(out), "--clock",
                                                "realtime", "--domain", "199", "--dds", "fastdds", "--dds-config",
                                                str(FASTDDS_LOOPBACK_CONFIG), "--quiet", "--no-plots"])
            wait_until_recorded(procs, launcher, out, 100)
            children = [int(pid) for pid in Path(f"/proc/{launcher.pid}/task/{launcher.pid}/children")
                        .read_text().split()]
            self.assertEqual(len(children), 5, procs.output(launcher))
            for pid in children:
                addresses = udp_addresses(pid)
                self.assertTrue(addresses, f"process {pid} has no UDP socket")
                self.assertEqual(set(addresses), {"127.0.0.1"}, f"process {pid} binds {addresses}")
            self.assertEqual(procs.wait(launcher, 120), 0, procs.output(launcher))
        self.assertEqual(tx_packets(), sent_before, "datagrams left the loopback interface")
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertEqual(summary["clock"], "realtime")
        for vehicle in summary["commands"].values():
            self.assertGreater(vehicle["age_mean_ms"], 5.0)
            self.assertLess(vehicle["age_mean_ms"], 15.0)


if __name__ == "__main__":
    unittest.main()
