"""barsim campaign --dask on a real Dask cluster on the loopback (Debian's python3-distributed):
a scheduler and two workers of one thread each. The campaign's campaign.csv is byte for byte that
of --jobs 1, and stays so when one worker is killed (SIGKILL) while the campaign runs: the
scheduler computes its chunks again on the other. Every process is started in a session of its
own, every wait is bounded, and all are killed by PID on every path."""
import os
import re
import shutil
import signal
import tempfile
import time
import unittest
from pathlib import Path

from barsim_testlib import INTEGRATION_SCENARIOS, Processes, TempDirTestCase, binary, run, wait_for_text

SAMPLES = 40
CHUNK_SIZE = 4
# Long enough (about 0.1 s a sample) for a worker to be killed while chunks are left.
DURATION_S = 100.0
CAMPAIGN = f"""scenario = "dask_scenario.toml"
samples = {SAMPLES}
seed = 11

[[vary]]
key = "world.bar.mass"
distribution = "uniform"
low = 1.2
high = 1.8

[[vary]]
key = "control.k_r"
distribution = "relative_normal"
std = 0.05

[criteria]
converged = true
"""
PART_NAME = re.compile(r"\d{9}-\d{9}\.csv")


def dask_program():
    program = shutil.which("dask")
    if program is None:
        raise AssertionError("the dask program is missing: scripts/install-deps.sh test installs python3-distributed")
    return program


class DaskCluster:
    """A dask scheduler on 127.0.0.1 (a port it chose) and workers of one thread, no nanny (a worker
    is one process), each in a session of its own."""

    def __init__(self, procs, tmp, workers=2):
        dask = dask_program()
        self.scheduler = procs.start("dask-scheduler", [dask, "scheduler", "--host", "127.0.0.1", "--port", "0",
                                                        "--no-dashboard", "--dashboard-address", "127.0.0.1:0"])
        wait_for_text(procs, self.scheduler, "Scheduler at:", 30)
        self.address = re.search(r"Scheduler at:\s+(tcp://\S+)", procs.output(self.scheduler)).group(1)
        self.workers = [procs.start(f"dask-worker{i}", [
            dask, "worker", self.address, "--nthreads", "1", "--no-nanny", "--host", "127.0.0.1", "--no-dashboard",
            "--dashboard-address", "127.0.0.1:0", "--local-directory", str(tmp / f"worker{i}"),
            "--death-timeout", "60"]) for i in range(1, workers + 1)]
        for worker in self.workers:
            wait_for_text(procs, worker, "Registered to:", 30)


class CampaignDaskTest(TempDirTestCase):
    @classmethod
    def setUpClass(cls):
        """The campaign's files, and its campaign.csv by barsim campaign --jobs 1 (the reference)."""
        cls._files = tempfile.TemporaryDirectory(prefix="barsim-test-")
        cls.addClassCleanup(cls._files.cleanup)
        files = Path(cls._files.name)
        scenario, count = re.subn(r"(?m)^duration = .*$", f"duration = {DURATION_S}",
                                  (INTEGRATION_SCENARIOS / "quick.toml").read_text())
        assert count == 1, "quick.toml has one duration"
        (files / "dask_scenario.toml").write_text(scenario)
        cls.campaign_file = files / "dask_campaign.toml"
        cls.campaign_file.write_text(CAMPAIGN)
        out = files / "local"
        result = run([binary("barsim"), "campaign", str(cls.campaign_file), "--out", str(out), "--jobs", "1",
                      "--no-plots"], timeout=120)
        assert result.returncode == 0, result
        cls.reference = (out / "campaign.csv").read_bytes()

    def campaign_args(self, cluster, out):
        return [binary("barsim"), "campaign", str(self.campaign_file), "--out", str(out), "--dask", cluster.address,
                "--chunk-size", str(CHUNK_SIZE), "--no-plots"]

    def parts(self, out):
        return sorted(name for name in os.listdir(out / "parts") if PART_NAME.fullmatch(name)) \
            if (out / "parts").is_dir() else []

    def test_the_reference_varies_every_sample(self):
        rows = self.reference.decode().splitlines()
        self.assertEqual(len(rows), SAMPLES + 1)
        self.assertEqual([row.split(",")[0] for row in rows[1:]], [str(k) for k in range(SAMPLES)])
        masses = {row.split(",")[2] for row in rows[1:]}
        self.assertEqual(len(masses), SAMPLES, "each sample draws its own bar mass")

    def test_a_campaign_on_two_workers_is_byte_identical_to_jobs_1(self):
        out = self.tmp / "dask"
        with Processes(self.tmp) as procs:
            cluster = DaskCluster(procs, self.tmp)
            result = run(self.campaign_args(cluster, out), timeout=90)
            self.assertEqual(result.returncode, 0, f"{result}\n{procs.every_output()}")
        self.assertEqual((out / "campaign.csv").read_bytes(), self.reference)
        self.assertEqual(self.parts(out), [f"{a:09d}-{min(a + CHUNK_SIZE, SAMPLES):09d}.csv"
                                           for a in range(0, SAMPLES, CHUNK_SIZE)])
        self.assertIn(f"barsim campaign: {SAMPLES}/{SAMPLES} samples (dask)", result.stderr)

    def test_a_worker_killed_during_the_campaign_loses_no_sample(self):
        out = self.tmp / "dask"
        with Processes(self.tmp) as procs:
            cluster = DaskCluster(procs, self.tmp)
            campaign = procs.start("campaign", self.campaign_args(cluster, out))
            deadline = time.monotonic() + 60
            while len(self.parts(out)) < 2 and campaign.poll() is None and time.monotonic() < deadline:
                time.sleep(0.01)
            parts_before = len(self.parts(out))
            self.assertIsNone(campaign.poll(), f"the campaign ended before a worker was killed:\n"
                                               f"{procs.every_output()}")
            self.assertGreaterEqual(parts_before, 2, f"no 2 parts within 60 s:\n{procs.every_output()}")
            self.assertLess(parts_before, SAMPLES // CHUNK_SIZE, "chunks are left for the worker to be killed")
            os.killpg(cluster.workers[0].pid, signal.SIGKILL)  # the worker and the barsim it runs
            self.assertEqual(procs.wait(campaign, 90), 0, procs.every_output())
            self.assertEqual(cluster.workers[0].wait(timeout=10), -signal.SIGKILL)
            killed = re.escape(worker_address(procs, cluster.workers[0]))
            self.assertRegex(procs.output(cluster.scheduler), f"Remove worker .*{killed}",
                             "the scheduler saw the worker go")
        self.assertEqual((out / "campaign.csv").read_bytes(), self.reference)


def worker_address(procs, worker):
    return re.search(r"Start worker at:\s+(tcp://\S+)", procs.output(worker)).group(1)


if __name__ == "__main__":
    unittest.main()
