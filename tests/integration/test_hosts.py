"""A run across hosts (docs/deployment.md): plant, both agents, supervisor
and recorder each on a host of its own (a network namespace with its own
address, tests/integration/network_hosts.py), each with the configuration
`barsim dds-config` makes for its host, give the trajectory of barsim sim
byte for byte, with and without DDS Security; and network faults: an agent's
host or the recorder's off the network for 2 s (lockstep pauses, the same
processes resume, no row is lost) and 5 % of packets lost on every host
(lockstep stays byte-identical, the throughput is printed; realtime counts
its deadline misses). On Fast DDS, every socket is bound to its host's
address (`ss`). Needs root; skipped with the reason otherwise."""
import filecmp
import re
import time
import unittest

from barsim_testlib import INTEGRATION_SCENARIOS, Processes, TempDirTestCase, binary, read_json, run
from network_hosts import Hosts, can_make_hosts

FAULTS = INTEGRATION_SCENARIOS / "faults.toml"
LONG = 150.0  # [s] 15000 steps: long enough to cut a link in the middle
ROLES = {"plant": ["barsim-plant"], "agent1": ["barsim-uav-agent", "--vehicle", "1"],
         "agent2": ["barsim-uav-agent", "--vehicle", "2"], "supervisor": ["barsim-supervisor"],
         "recorder": ["barsim-recorder", "--out"]}


def rows_of(out):
    csv = out / "trajectory.csv"
    return csv.read_text().count("\n") if csv.exists() else 0


def wait_for_rows(out, rows, timeout=60):
    """Until the recorder has written that many rows of trajectory.csv (at most timeout s)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and rows_of(out) < rows:
        time.sleep(0.02)


@unittest.skipIf(can_make_hosts() is not None, can_make_hosts() or "")
class HostsTest(TempDirTestCase):
    def host_config(self, hosts, name, dds):
        path = self.tmp / f"{dds}-{name}.xml"
        peers = [a for other in ROLES if other != name for a in ("--peer", hosts.address(other))]
        made = run([binary("barsim"), "dds-config", "--dds", dds, "--interface", hosts.address(name), *peers, "--out",
                    str(path)])
        self.assertEqual(made.returncode, 0, made)
        return path

    def run_across_hosts(self, subnet, run_id, *extra, during=None, lossy_percent=0, dds="cyclone", plant_extra=(),
                         succeed=True):
        """The five processes on five hosts; the recorder's run directory and
        the processes' output. during(hosts, out) runs while they do; with
        lossy_percent, every host drops that share of its incoming packets
        at random (the kernel's packet filter: iptables' statistic match).
        Every process must exit 0; with succeed=False, every one not 0; with
        succeed=None, all alike (all 0 or none)."""
        out = self.tmp / f"run-{subnet}"
        with Hosts(ROLES, subnet) as hosts, Processes(self.tmp) as procs:
            if lossy_percent:
                for name in ROLES:
                    hosts.drop_incoming(name, lossy_percent / 100.0)
            started = {}
            for name, (program, *args) in ROLES.items():
                if name == "recorder":
                    args = [*args, str(out)]
                if name == "plant":
                    args = [*args, *plant_extra]
                started[name] = procs.start(f"{name}-{subnet}", [
                    *hosts.exec_prefix(name), binary(program), str(FAULTS), *args, "--domain", "7", "--run-id", run_id,
                    "--dds", dds, "--dds-config", str(self.host_config(hosts, name, dds)), "--startup-timeout", "30",
                    *extra])
            if during:
                during(hosts, out)
            statuses = {name: procs.wait(p, 180) for name, p in started.items()}
            for name, p in started.items():
                expected = succeed if succeed is not None else statuses["plant"] == 0
                self.assertEqual(statuses[name] == 0, expected,
                                 f"{name} exited with {statuses[name]} ({statuses}):\n{procs.output(p)}")
            self.assertIn(f"(run {run_id}", procs.output(started["recorder"]))
            said = {name: procs.output(p) for name, p in started.items()}
        return out, said

    def assert_like_sim(self, out, duration=None):
        sim = self.tmp / f"sim-{duration}"
        if not sim.exists():
            simmed = run([binary("barsim"), "sim", str(FAULTS), "--out", str(sim), "--no-plots", "--quiet",
                          *(["--duration", str(duration)] if duration else [])])
            self.assertEqual(simmed.returncode, 0, simmed)
        self.assertEqual(read_json(out / "summary.json")["status"], "completed")
        self.assertTrue(filecmp.cmp(sim / "trajectory.csv", out / "trajectory.csv", shallow=False),
                        "the run across hosts differs from barsim sim")

    def test_a_run_across_five_hosts_is_the_trajectory_of_sim(self):
        out, _ = self.run_across_hosts(1, "40575a000001")
        self.assert_like_sim(out)

    def test_a_secure_run_across_five_hosts_is_the_trajectory_of_sim(self):
        identities = self.tmp / "identities"
        made = run([binary("barsim"), "security", "init", str(identities), "--quiet"], timeout=120)
        self.assertEqual(made.returncode, 0, made)
        out, _ = self.run_across_hosts(2, "40575a000002", "--security", str(identities))
        self.assert_like_sim(out)

    def test_on_fast_dds_every_socket_is_bound_to_its_hosts_address(self):
        # Fast DDS binds every socket to the interfaces of its whitelist
        # (barsim dds-config --dds fastdds); Cyclone binds its receive sockets
        # to 0.0.0.0 whatever it is told (docs/deployment.md).
        seen = {}

        def during(hosts, out):
            wait_for_rows(out, 500)
            seen.update({name: hosts.udp_sockets(name) for name in ROLES})
            seen["addresses"] = {name: hosts.address(name) for name in ROLES}
        out, _ = self.run_across_hosts(6, "40575a000006", "--duration", "20", during=during, dds="fastdds")
        self.assert_like_sim(out, 20.0)
        for name in ROLES:
            barsim = [s for s in seen[name] if "barsim" in s[2]]
            self.assertGreaterEqual(len(barsim), 2, seen[name])  # at least one to receive, one to send
            for address, port, process in barsim:
                self.assertEqual(address, seen["addresses"][name], f"{name}: {process} bound to {address}:{port}")

    def cut_off(self, host, seconds, rows_at_cut, after_rows=3000):
        """A during() that takes host's link down for seconds once the
        recorder has after_rows rows; it appends the rows written when the
        link went down to rows_at_cut."""
        def during(hosts, out):
            wait_for_rows(out, after_rows)
            hosts.set_link(host, False)
            rows_at_cut.append(rows_of(out))
            time.sleep(seconds)
            hosts.set_link(host, True)
        return during

    def assert_paused(self, rows_at_cut, said, seconds):
        """The link went down mid-run, and the run took at least that long more."""
        self.assertTrue(rows_at_cut and 0 < rows_at_cut[0] < LONG * 100, rows_at_cut)
        wall = re.search(r"in ([0-9.]+) s wall", said["plant"])
        self.assertIsNotNone(wall, said["plant"])
        self.assertGreater(float(wall.group(1)), seconds, said["plant"])

    def test_an_agents_host_off_the_network_for_2_s_pauses_the_run_and_it_completes_as_sim(self):
        rows_at_cut = []
        out, said = self.run_across_hosts(3, "40575a000003", "--duration", str(LONG), "--liveliness-lease", "4",
                                          during=self.cut_off("agent1", 2.0, rows_at_cut))
        self.assert_paused(rows_at_cut, said, 2.0)
        self.assert_like_sim(out, LONG)

    def test_an_agents_host_off_the_network_for_longer_than_the_lease_fails_the_run_or_the_agent_resumes_in_time(self):
        # With the default lease (1 s), 2 s of silence is a death: the plant
        # takes agent 1 for lost and pauses for an agent to rejoin, while
        # agent 1 takes the plant for gone and stops; nobody rejoins, and the
        # run fails with the reason (in most runs). When agent 1's status
        # reaches the plant again before it has judged the plant gone, the
        # same agent takes its vehicle back and the run completes; then it
        # must be barsim sim's trajectory. Never a success on wrong data.
        rows_at_cut = []
        out, said = self.run_across_hosts(9, "40575a000009", "--duration", str(LONG), plant_extra=("--rejoin-timeout", "5"),
                                          during=self.cut_off("agent1", 2.0, rows_at_cut), succeed=None)
        self.assertRegex(said["plant"], r"vehicle 1 lost at step \d+: agent \S+'s liveliness lapsed")
        summary = read_json(out / "summary.json")
        if summary["status"] == "completed":
            self.assertRegex(said["plant"], r"vehicle 1 rejoined at step \d+: agent \S+ took it over")
            self.assert_like_sim(out, LONG)
            return
        self.assertRegex(said["agent1"], r"the plant \(\S+\) is gone: its liveliness lapsed")
        self.assertEqual((summary["status"], summary["failed_process"]), ("failed", "plant"))
        self.assertRegex(summary["reason"], r"^plant: (vehicle 1 was lost at step \d+ and no agent rejoined within 5 s|"
                                            r"stopping because (supervisor failed: supervisor: stopping because )?"
                                            r"agent 1 failed)")

    def test_the_recorders_host_off_the_network_for_2_s_loses_no_row(self):
        rows_at_cut = []
        out, said = self.run_across_hosts(4, "40575a000004", "--duration", str(LONG), "--liveliness-lease", "4",
                                          during=self.cut_off("recorder", 2.0, rows_at_cut))
        self.assertTrue(rows_at_cut and 0 < rows_at_cut[0] < LONG * 100, rows_at_cut)
        self.assert_like_sim(out, LONG)
        self.assertEqual(read_json(out / "summary.json")["missing_rows"], [])

    def test_five_percent_of_packets_lost_on_every_host_keeps_lockstep_byte_identical(self):
        out, said = self.run_across_hosts(5, "40575a000005", "--duration", "5", lossy_percent=5)
        self.assert_like_sim(out, 5.0)
        rate = re.search(r"([0-9.]+) steps/s", said["plant"])
        self.assertIsNotNone(rate, said["plant"])
        print(f"\nlockstep with 5 % packet loss on every host: {rate.group(1)} steps/s", flush=True)

    def test_five_percent_of_packets_lost_in_realtime_shows_as_deadline_misses(self):
        # Realtime never waits: a state or command lost on the way makes the
        # plant hold the vehicle's previous command for that step, and counts
        # a deadline miss. The recording is still whole.
        out, _ = self.run_across_hosts(8, "40575a000008", "--clock", "realtime", "--duration", "10", lossy_percent=5)
        summary = read_json(out / "summary.json")
        self.assertEqual((summary["status"], summary["clock"]), ("completed", "realtime"))
        self.assertEqual(summary["missing_rows"], [])
        for vehicle, c in summary["commands"].items():
            self.assertGreater(c["deadline_misses"], 0, (vehicle, c))
            self.assertLess(c["deadline_misses"], 500, (vehicle, c))  # of 1000 steps
            print(f"\nrealtime, 5 % packet loss on every host, vehicle {vehicle}: {c['deadline_misses']} deadline "
                  f"misses in {c['steps']} steps, command age p99 {c['age_p99_ms']:.1f} ms, max {c['age_max_ms']:.1f} ms",
                  flush=True)


if __name__ == "__main__":
    unittest.main()
