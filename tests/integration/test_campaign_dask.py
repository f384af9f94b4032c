"""barsim campaign --dask on a real Dask cluster on the loopback (Debian's python3-distributed):
a scheduler and two workers of one thread each. The campaign's campaign.csv is byte for byte that
of --jobs 1, and stays so when one worker is killed (SIGKILL) while the campaign runs: the
scheduler computes its chunks again on the other. barsim-campaign-dask itself, with a stand-in for
barsim on the workers: a chunk that fails on every try stops it (exit 1) with the chunk and the
stand-in's standard error, wrong rows are not written, SIGINT stops it (130) with its parts kept
and --resume computes only the rest, an unreachable scheduler fails within the bound. Every
process is started in a session of its own, every wait is bounded, and all are killed by PID on
every path."""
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
CHUNK_SIZE = 2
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
            self.assertTrue(wait_for_a_child(cluster.workers[0], 10),
                            f"the worker to be killed computes a chunk:\n{procs.every_output()}")
            os.killpg(cluster.workers[0].pid, signal.SIGKILL)  # the worker and the barsim computing its chunk
            self.assertEqual(procs.wait(campaign, 90), 0, procs.every_output())
            self.assertEqual(cluster.workers[0].wait(timeout=10), -signal.SIGKILL)
            killed = re.escape(worker_address(procs, cluster.workers[0]))
            self.assertRegex(procs.output(cluster.scheduler), f"Remove worker .*{killed}",
                             f"the scheduler saw the worker go:\n{procs.every_output()}")
        self.assertEqual((out / "campaign.csv").read_bytes(), self.reference)


# barsim campaign run DIR --samples A:B --stdout, standing in for barsim: a header and rows "K,7K",
# 0.2 s a chunk; what the chunk's DIR/campaign.toml (the text the task carried) says changes that.
STAND_IN = """#!/usr/bin/python3
import sys, time
directory, samples = sys.argv[3], sys.argv[sys.argv.index("--samples") + 1]
first, end = map(int, samples.split(":"))
campaign = open(directory + "/campaign.toml").read()
time.sleep(0.2)
if "fail at 5" in campaign and first <= 5 < end:
    sys.exit("stand-in: sample 5 cannot be computed")
if "skip 6" in campaign:
    end = min(end, 6)
sys.stdout.write("sample,seed\\n" + "".join(f"{k},{7 * k}\\n" for k in range(first, end)))
"""


class DaskDriverTest(TempDirTestCase):
    """barsim-campaign-dask on one cluster (started once) with the stand-in as --barsim."""

    @classmethod
    def setUpClass(cls):
        cls._tmp_class = tempfile.TemporaryDirectory(prefix="barsim-test-")
        cls.addClassCleanup(cls._tmp_class.cleanup)
        cls.procs = Processes(cls._tmp_class.name)
        cls.addClassCleanup(cls.procs.kill_all)
        cls.cluster = DaskCluster(cls.procs, Path(cls._tmp_class.name))

    def setUp(self):
        super().setUp()
        self.stand_in = self.tmp / "stand-in"
        self.stand_in.write_text(STAND_IN)
        self.stand_in.chmod(0o755)

    def campaign_dir(self, samples, note=""):
        directory = self.tmp / "campaign"
        directory.mkdir()
        (directory / "campaign.toml").write_text(f'scenario = "scenario.toml"\nsamples = {samples}\n# {note}\n')
        (directory / "scenario.toml").write_text("# the stand-in reads no scenario\n")
        return directory

    def driver(self, directory, *options):
        return [binary("barsim-campaign-dask"), str(directory), self.cluster.address, "--barsim", str(self.stand_in),
                *options]

    def rows(self, directory):
        """The rows of every part, in the parts' order."""
        if not (directory / "parts").is_dir():
            return []
        return [line for name in sorted(os.listdir(directory / "parts")) if PART_NAME.fullmatch(name)
                for line in (directory / "parts" / name).read_text().splitlines()[1:]]

    def test_a_chunk_failing_on_every_try_stops_the_campaign_with_its_error(self):
        directory = self.campaign_dir(12, "fail at 5")
        result = run(self.driver(directory, "--chunk-size", "4", "--retries", "1"), timeout=60)
        self.assertEqual(result.returncode, 1, result)
        self.assertIn("samples 4:8 failed after 1 retries", result.stderr)
        self.assertIn("stand-in: sample 5 cannot be computed", result.stderr)
        self.assertFalse((directory / "parts" / "000000004-000000008.csv").exists())

    def test_rows_that_are_not_the_chunks_are_not_written(self):
        directory = self.campaign_dir(8, "skip 6")
        result = run(self.driver(directory, "--chunk-size", "4"), timeout=60)
        self.assertEqual(result.returncode, 1, result)
        self.assertIn("printed 2 rows (4, 5)", result.stderr)
        self.assertFalse((directory / "parts" / "000000004-000000008.csv").exists())

    def test_an_interrupted_campaign_keeps_its_parts_and_resume_computes_the_rest(self):
        directory = self.campaign_dir(24)
        driver = self.procs.start(f"driver-{self.id()}", self.driver(directory, "--chunk-size", "2"))
        deadline = time.monotonic() + 30
        while len(self.rows(directory)) < 4 and time.monotonic() < deadline:
            self.assertIsNone(driver.poll(), self.procs.output(driver))
            time.sleep(0.01)
        driver.send_signal(signal.SIGINT)
        self.assertEqual(self.procs.wait(driver, 30), 130, self.procs.output(driver))
        kept = {name: (directory / "parts" / name).read_bytes() for name in os.listdir(directory / "parts")
                if PART_NAME.fullmatch(name)}
        self.assertLess(len(kept), 12, f"the interrupt came before the end:\n{self.procs.output(driver)}")
        self.assertIn(f"interrupted; {len(kept)} parts kept", self.procs.output(driver))

        again = run(self.driver(directory, "--chunk-size", "2"), timeout=60)
        self.assertEqual(again.returncode, 2, again)
        self.assertIn("--resume keeps them", again.stderr)
        resumed = run(self.driver(directory, "--chunk-size", "2", "--resume"), timeout=60)
        self.assertEqual(resumed.returncode, 0, f"{resumed}\n{self.procs.every_output()}")
        self.assertEqual(self.rows(directory), [f"{k},{7 * k}" for k in range(24)])
        for name, text in kept.items():
            self.assertEqual((directory / "parts" / name).read_bytes(), text, f"{name} was kept as it was")

    def test_an_unreachable_scheduler_fails_within_the_connect_timeout(self):
        directory = self.campaign_dir(4)
        begin = time.monotonic()
        result = run([binary("barsim-campaign-dask"), str(directory), "tcp://127.0.0.1:9", "--connect-timeout", "2"],
                     timeout=30)
        self.assertEqual(result.returncode, 1, result)
        self.assertIn("the Dask scheduler at tcp://127.0.0.1:9 cannot be reached within 2.0 s", result.stderr)
        self.assertLess(time.monotonic() - begin, 15)


def wait_for_a_child(process, timeout):
    """Whether process has a child (a worker's barsim campaign run) within timeout [s]: any of its
    threads' (the worker's executor thread starts it)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for children in Path(f"/proc/{process.pid}/task").glob("*/children"):
            try:
                if children.read_text().split():
                    return True
            except FileNotFoundError:  # a thread that ended
                pass
        time.sleep(0.005)
    return False


def worker_address(procs, worker):
    return re.search(r"Start worker at:\s+(tcp://\S+)", procs.output(worker)).group(1)


if __name__ == "__main__":
    unittest.main()
