"""barsim campaign from the outside (docs/campaigns.md): campaign.csv the
same bytes whether computed on one thread or two, stopped by SIGINT and
resumed, or computed as Slurm's array tasks and merged; a sample replayed
gives the trajectory its digest names; a refused sample is a result; bad
campaign files refused with exit 2 naming the line. No DDS."""
import csv
import hashlib
import io
import os
import shutil
import signal
import subprocess
import time

from barsim_testlib import INTEGRATION_SCENARIOS, Processes, TempDirTestCase, binary, run

SAMPLES = 240

# quick.toml for 20 s; the bar's mass a normal whose tail (std 0.8 about
# 1.48 kg) goes negative in about 3 % of the samples: those are refused.
CAMPAIGN = f"""scenario = "{INTEGRATION_SCENARIOS / 'quick.toml'}"
samples = {SAMPLES}
seed = 11

[[vary]]
key = "simulation.duration"
distribution = "list"
values = [20.0]

[[vary]]
key = "world.bar.mass"
distribution = "normal"
mean = 1.48
std = 0.8

[[vary]]
key = "world.vehicle[2].cable_length"
distribution = "relative_normal"
std = 0.05

[[vary]]
key = "world.vehicle.1.drag_model"
distribution = "choice"
values = ["linear", "quadratic"]

[criteria]
min_tension = 1.0
max_tilt_deg = 40.0
"""


def sha256(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


class CampaignTest(TempDirTestCase):
    def setUp(self):
        super().setUp()
        self.file = self.tmp / "campaign.toml"
        self.file.write_text(CAMPAIGN)

    def campaign(self, *args, timeout=120):
        return run([binary("barsim"), "campaign", *map(str, args)], timeout=timeout)

    def computed(self, out, *args):
        result = self.campaign(self.file, "--out", self.tmp / out, "--no-plots", *args)
        self.assertEqual(result.returncode, 0, result)
        return (self.tmp / out / "campaign.csv").read_bytes()

    def test_a_campaign_without_digests_has_the_same_rows_and_an_empty_digest_column(self):
        one = self.computed("one").decode().splitlines()
        self.file.write_text(CAMPAIGN.replace("seed = 11\n", "seed = 11\ndigest = false\n"))
        fast = self.computed("fast").decode().splitlines()
        self.assertEqual(len(fast), len(one))
        self.assertEqual(fast[0], one[0])
        for with_digest, without in zip(one[1:], fast[1:]):
            self.assertEqual(without, with_digest.rsplit(",", 1)[0] + ",")
        replay = self.campaign("replay", self.tmp / "fast", 3, "--out", self.tmp / "replay", "--no-plots")
        self.assertEqual(replay.returncode, 0, replay)
        self.assertIn("the campaign has digest = false", replay.stderr)

    def test_every_way_of_computing_gives_the_same_campaign_csv(self):
        one = self.computed("one", "--jobs", "1", "--quiet")
        self.assertEqual(self.computed("two", "--jobs", "2"), one)
        rows = list(csv.DictReader(io.StringIO(one.decode())))
        self.assertEqual([int(r["sample"]) for r in rows], list(range(SAMPLES)))
        self.assertEqual(list(rows[0])[:7], ["sample", "seed", "simulation.duration", "world.bar.mass",
                                             "world.vehicle[2].cable_length", "world.vehicle.1.drag_model", "outcome"])
        refused = [r for r in rows if r["outcome"] == "refused"]
        self.assertTrue(refused, "some drawn masses are negative")
        for r in refused:
            self.assertLessEqual(float(r["world.bar.mass"]), 0.0)
            self.assertIn("world.bar.mass", r["reason"])
            self.assertEqual((r["success"], r["trajectory_sha256"], r["min_tension"]), ("0", "", ""))
        completed = [r for r in rows if r["outcome"] == "completed"]
        self.assertGreater(len(completed), SAMPLES // 2)
        self.assertEqual({r["world.vehicle.1.drag_model"] for r in rows}, {'"linear"', '"quadratic"'})
        for r in completed:
            self.assertEqual(r["success"] == "1", float(r["min_tension"]) >= 1.0 and float(r["max_tilt_deg"]) <= 40.0)
        summary = (self.tmp / "one" / "summary.json").read_text()
        self.assertIn('"samples": 240', summary)

        # A sample replayed is the very trajectory its digest names; so is barsim sim on its scenario file.
        k = int(completed[3]["sample"])
        replay = self.campaign("replay", self.tmp / "one", k, "--out", self.tmp / "replay", "--no-plots", "--quiet")
        self.assertEqual(replay.returncode, 0, replay)
        self.assertEqual(sha256(self.tmp / "replay" / "trajectory.csv"), completed[3]["trajectory_sha256"])
        printed = self.campaign("scenario", self.tmp / "one", k)
        self.assertEqual(printed.returncode, 0, printed)
        (self.tmp / "printed.toml").write_text(printed.stdout)
        sim = run([binary("barsim"), "sim", self.tmp / "printed.toml", "--out", self.tmp / "sim", "--no-plots",
                   "--quiet", "--allow-unstable"])
        self.assertEqual(sim.returncode, 0, sim)
        self.assertEqual(sha256(self.tmp / "sim" / "trajectory.csv"), completed[3]["trajectory_sha256"])

        # Slurm's array tasks (run --chunk I/3), then merge: the same bytes again.
        # The directory prepared by slurm --from, which computes nothing.
        slurm_dir = self.tmp / "slurm"
        result = self.campaign("slurm", slurm_dir, "--from", self.file, "--tasks", "3")
        self.assertEqual(result.returncode, 0, result)
        self.assertEqual((slurm_dir / "campaign.toml").read_bytes(), (self.tmp / "one" / "campaign.toml").read_bytes())
        self.assertEqual(list((slurm_dir / "parts").iterdir()), [])
        script = (slurm_dir / "slurm.sh").read_text()
        self.assertIn("#SBATCH --array=1-3", script)
        self.assertIn("campaign merge", script.splitlines()[-1])
        for i in (1, 2, 3):
            task = run(["bash", slurm_dir / "slurm.sh"], env={**os.environ, "SLURM_ARRAY_TASK_ID": str(i)})
            self.assertEqual(task.returncode, 0, task)
            if i == 2:   # a merge before every task is done fails, naming what is missing
                early = self.campaign("merge", slurm_dir, "--no-plots")
                self.assertEqual(early.returncode, 1, early)
                self.assertIn(f"samples 160 to {SAMPLES - 1} are missing", early.stderr)
        merged = self.campaign("merge", slurm_dir, "--no-plots", "--quiet")
        self.assertEqual(merged.returncode, 0, merged)
        self.assertEqual((slurm_dir / "campaign.csv").read_bytes(), one)
        # run --stdout: the part's text, nothing written.
        part = self.campaign("run", slurm_dir, "--samples", "80:160", "--stdout", "--jobs", "2")
        self.assertEqual(part.returncode, 0, part)
        self.assertEqual(part.stdout, (slurm_dir / "parts" / "000000080-000000160.csv").read_text())

    def test_an_interrupted_campaign_resumes_to_the_same_campaign_csv(self):
        whole = self.computed("whole", "--jobs", "2", "--quiet", "--chunk-size", "4")
        out = self.tmp / "stopped"
        with Processes(self.tmp) as procs:
            p = procs.start("campaign", [binary("barsim"), "campaign", str(self.file), "--out", str(out), "--jobs", "1",
                                         "--chunk-size", "4", "--no-plots"])
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline and len(list((out / "parts").glob("*.csv"))) < 3:
                time.sleep(0.01)
            os.kill(p.pid, signal.SIGINT)
            self.assertEqual(procs.wait(p, 60), 130, procs.output(p))
            self.assertIn("--resume", procs.output(p))
        kept = list((out / "parts").glob("*.csv"))
        self.assertGreaterEqual(len(kept), 3)
        self.assertLess(len(kept), SAMPLES // 4, "stopped before the end")
        self.assertFalse((out / "campaign.csv").exists())
        refused = self.campaign(self.file, "--out", out, "--no-plots")
        self.assertEqual(refused.returncode, 2, refused)
        self.assertIn("pass --resume", refused.stderr)
        self.assertEqual(self.computed("stopped", "--resume", "--jobs", "2"), whole)
        # --resume refuses a directory that holds another campaign.
        self.file.write_text(CAMPAIGN.replace("seed = 11", "seed = 12"))
        other = self.campaign(self.file, "--out", out, "--resume", "--no-plots")
        self.assertEqual(other.returncode, 2, other)
        self.assertIn("does not hold the campaign", other.stderr)

    def test_bad_campaign_files_are_refused_naming_the_line(self):
        # Line 14 of CAMPAIGN is the mass's std, line 10 its [[vary]] header.
        for old, new, words in [
            ("std = 0.8", "std = -1.0", "campaign.toml:14: [[vary]] 2 (world.bar.mass): std must be >= 0, got -1"),
            ('distribution = "list"', 'distribution = "uniform"\nlow = 3.0\nhigh = 2.0',
             "campaign.toml:8: [[vary]] 1 (simulation.duration): low must be <= high, got low 3 > high 2"),
            ("mean = 1.48", "mean = 1.48\nsigma = 2", "campaign.toml:14: [[vary]] 2 (world.bar.mass): unknown key sigma"),
            ("mean = 1.48", "mean = -1.0", "campaign.toml:10: [[vary]] 2 (world.bar.mass): the value -1.0 makes the "
                                           "scenario refuse itself"),
            ("world.bar.mass", "world.bar.mas", "campaign.toml:10: [[vary]] 2 (world.bar.mas): the value 1.48 makes "
                                                "the scenario refuse itself: scenario.toml"),
        ]:
            with self.subTest(words=words):
                self.assertIn(old, CAMPAIGN)
                self.file.write_text(CAMPAIGN.replace(old, new, 1))
                result = self.campaign(self.file, "--out", self.tmp / "bad", "--no-plots")
                self.assertEqual(result.returncode, 2, result)
                self.assertIn(words, result.stderr)
                self.assertFalse((self.tmp / "bad" / "parts").exists(), "nothing written")
