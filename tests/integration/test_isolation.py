"""A test file's network of its own (scripts/private-network.sh, which ctest
runs each integration test file in): two runs on a test's DDS domain outside
it, as another file's test, another copy of the suite or someone's barsim
run would be, are not seen by its processes. Outside, where they live, a
process without a run id sees both and refuses (what failed two CI runs: a
process saw a stranger's run, "supervisor 815@vm", beside its own); inside,
a run on the same domain without run ids completes. Needs the namespace the
file was started from (BARSIM_OUTER_NETNS, set by scripts/private-network.sh)
and root to enter it; skipped with the reason otherwise."""
import os
import unittest

from barsim_testlib import (INTEGRATION_SCENARIOS, NODES, Processes, TempDirTestCase, node_args, read_json,
                            start_nodes, supervisor_run_id)

QUICK = INTEGRATION_SCENARIOS / "quick.toml"
OUTER = os.environ.get("BARSIM_OUTER_NETNS")


def outside(args):
    """args run in the network namespace the suite was started from."""
    return ["nsenter", f"--net={OUTER}", "--", *args]


@unittest.skipIf(OUTER is None, "not started by scripts/private-network.sh (BARSIM_OUTER_NETNS is unset)")
class PrivateNetworkTest(TempDirTestCase):
    def check_strangers_are_not_seen(self, domain, dds):
        self.assertNotEqual(os.readlink("/proc/self/ns/net"), os.readlink(OUTER), "the suite shares the network")
        out = self.tmp / "out"
        with Processes(self.tmp) as procs:
            strangers = [procs.start(f"stranger{k}", outside(node_args("barsim-supervisor", QUICK, domain,
                                                                       "--no-recorder", dds=dds, startup_timeout=120)))
                         for k in (1, 2)]
            ids = [supervisor_run_id(procs, s) for s in strangers]
            seen = procs.start("seen", outside(node_args("barsim-plant", QUICK, domain, dds=dds)))
            self.assertEqual(procs.wait(seen, 30), 2, procs.output(seen))
            refusal = procs.output(seen)  # "two runs on domain N: ...", or more where others run there too
            self.assertRegex(refusal, rf"plant: \w+ runs on domain {domain}: .*; pass --run-id")
            for run_id, s in zip(ids, strangers):
                self.assertIn(f"{run_id} (supervisor {s.pid}@", refusal)
            started = start_nodes(procs, QUICK, domain, out, dds=dict.fromkeys(NODES, dds))
            for name, p in started.items():
                self.assertEqual(procs.wait(p, 120), 0, f"{name}:\n{procs.every_output()}")
            for s in strangers:
                self.assertIsNone(s.poll(), f"a stranger ended during the run:\n{procs.output(s)}")
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "completed")
        self.assertNotIn(summary["run_id"], ids)
        self.assertGreater(summary["rows"], 0)

    def test_two_runs_outside_on_the_domain_are_not_seen_on_cyclone(self):
        self.check_strangers_are_not_seen(205, "cyclone")

    def test_two_runs_outside_on_the_domain_are_not_seen_on_fastdds(self):
        self.check_strangers_are_not_seen(206, "fastdds")


if __name__ == "__main__":
    unittest.main()
