"""docker/ for real: the image builds from docker/Dockerfile, and the compose
project runs with one container per process: with the host-network override
(the paper's experiment, byte for byte what `barsim sim` gives; a run that
stops; vehicle 2 flown by a bridge outside the project) and on its own
network with discovery by service name, also with DDS Security
(docker-compose.secure.yml), and with the run directory on a bind mount
(docker-compose.watch.yml) followed by barsim watch. Its exit status is the
supervisor's; containers, networks and volumes are removed on every path."""
import filecmp
import os
import re
import socket
import tempfile
import unittest

from barsim_testlib import (INTEGRATION_SCENARIOS, SCENARIOS, Processes, TempDirTestCase, Xvfb, binary, node_args,
                            read_json, run)
from container_engine import DOCKER_DIR, ComposeProject, ContainerEngine
from test_experiment import ExperimentChecks

IMAGE = "barsim:compose-test"
BUILD_STAGE_IMAGE = "barsim-build:compose-test"
RUN_DIR = "/var/lib/barsim/run"
EXPERIMENT = SCENARIOS / "experiment.toml"
IMAGE_UID = 10001  # the user barsim of docker/Dockerfile


def on_fastdds(service):
    """An override that puts one service on Fast DDS: its BARSIM_DDS alone
    (BARSIM_DDS_CONFIG names a configuration, which each middleware has)."""
    return f"services:\n  {service}:\n    environment:\n      BARSIM_DDS: fastdds\n"


READY_LINES = ["recorder: recording to", "agent 1: ready", "plant: vehicles 1 (", "supervisor: everyone is ready",
               "supervisor: the run is over (13000 steps)"]


class ComposeTest(TempDirTestCase, ExperimentChecks):
    @classmethod
    def setUpClass(cls):
        cls.engine_dir = tempfile.TemporaryDirectory(prefix="barsim-engine-")
        cls.engine = ContainerEngine(cls.engine_dir.name)
        try:
            cls.engine.__enter__()
            cls.engine.build_stage(BUILD_STAGE_IMAGE)
            built = ComposeProject(cls.engine, f"barsimbuild{os.getpid()}", {"BARSIM_IMAGE": IMAGE}).compose(
                "build", timeout=2400)
            if built.returncode != 0:
                raise AssertionError(f"docker-compose build failed: {built}")
            cls.engine.prune_old_generations()
        except BaseException:
            cls.tearDownClass()
            raise

    @classmethod
    def tearDownClass(cls):
        cls.engine.__exit__(None, None, None)
        cls.engine_dir.cleanup()

    @staticmethod
    def run_id(name):
        """The compose project's name, and its run's id on the host network."""
        return f"{name}{os.getpid()}"

    def compose_run(self, name, scenario, domain, host_network=True, up_options=(), overrides=(), settings=None):
        """Runs the project to its end: returns the result of `up` and the
        run directory copied out of the volume, after checking that `down`
        left no container, network or volume of the project. On the host's
        network, which this test does not have to itself (it runs on the
        machine's network, not in a namespace of its own as the other test
        files do: tests/integration/CMakeLists.txt), the run has an id of its
        own, run_id(name); on the project's network, the processes join the
        one run there."""
        own_id = {"BARSIM_RUN_ID": self.run_id(name)} if host_network else {}
        project = ComposeProject(self.engine, self.run_id(name),
                                 {"BARSIM_SCENARIO": str(scenario), "BARSIM_DOMAIN": str(domain),
                                  "BARSIM_IMAGE": IMAGE, **own_id, **(settings or {})}, host_network, overrides)
        try:
            up = project.up("--no-build", *up_options, exit_code_from="supervisor", timeout=600)
            out = self.tmp / name
            project.copy_out("recorder", RUN_DIR, out)
        finally:
            down = project.down()
        self.assertEqual(down.returncode, 0, down)
        self.assertEqual(project.leftovers(), [])
        return up, out

    def check_experiment(self, up, out):
        self.assertEqual(up.returncode, 0, up)
        for line in READY_LINES:
            self.assertIn(line, up.stdout, up)
        summary = read_json(out / "summary.json")
        self.check_summary(summary)                 # every setpoint reached, both impulses recovered
        self.assertEqual((summary["mode"], summary["clock"]), ("run", "lockstep"))
        self.check_events(out / "events.csv")

    def test_the_experiment_on_the_host_network_matches_barsim_sim(self):
        """With vehicle 2's agent on Fast DDS (BARSIM_DDS for its service
        alone), the others on Cyclone: the image carries both."""
        fastdds_agent = self.tmp / "fastdds-agent2.yml"
        fastdds_agent.write_text(on_fastdds("agent2"))
        up, out = self.compose_run("barsimhost", EXPERIMENT, 201, overrides=(fastdds_agent,))
        self.check_experiment(up, out)
        self.assertRegex(up.stdout, r"agent 2: ready \(lockstep run, fastdds\)")
        self.assertRegex(up.stdout, r"agent 1: ready \(lockstep run, cyclone\)")
        self.assertEqual(read_json(out / "summary.json")["vehicles"]["2"]["law"], "barsim")
        sim = self.tmp / "sim"
        result = run([binary("barsim"), "sim", str(EXPERIMENT), "--out", str(sim), "--no-plots", "--quiet"])
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue(filecmp.cmp(out / "trajectory.csv", sim / "trajectory.csv", shallow=False),
                        "the containers' trajectory differs from barsim sim's")

    def test_the_experiment_on_the_projects_network_discovers_by_service_name(self):
        """The recorder on Fast DDS (config/fastdds-compose.xml), the others
        on Cyclone: both find their peers by service name, in any start order."""
        fastdds_recorder = self.tmp / "fastdds-recorder.yml"
        fastdds_recorder.write_text(on_fastdds("recorder"))
        up, out = self.compose_run("barsimnet", EXPERIMENT, 0, host_network=False, overrides=(fastdds_recorder,))
        self.check_experiment(up, out)
        self.assertRegex(up.stdout, rf"recorder: recording to {RUN_DIR} \(run [^,]+, fastdds\)")
        self.assertRegex(up.stdout, r"agent 2: ready \(lockstep run, cyclone\)")
        self.assertIn("Creating network", up.stdout + up.stderr)
        # Each container is its own host: the plant sees the vehicles' agents on two others.
        hosts = re.search(r"plant: vehicles 1 \(\d+@([^)]+)\) and 2 \(\d+@([^)]+)\) present", up.stdout)
        self.assertIsNotNone(hosts, up)
        self.assertNotEqual(hosts[1], hosts[2])
        self.assertNotIn(socket.gethostname(), hosts.groups())

    def test_a_vehicle_flown_by_a_bridge_outside_the_project(self):
        """Vehicle 2's service left out (--scale agent2=0) and a bridge on the
        host in its place, here the reference agent: nothing else changes."""
        with Processes(self.tmp) as procs:
            bridge = procs.start("bridge", node_args("barsim-uav-agent", EXPERIMENT, 202, "--vehicle", 2,
                                                     "--run-id", self.run_id("barsimbridge"), startup_timeout=120))
            up, out = self.compose_run("barsimbridge", EXPERIMENT, 202, up_options=("--scale", "agent2=0"))
            self.assertEqual(procs.wait(bridge, 60), 0, procs.output(bridge))
        self.check_experiment(up, out)
        self.assertNotIn("agent2_1", up.stdout)
        self.assertIn("agent 2: done at step 13000", procs.output(bridge))

    def test_the_secure_project_runs_the_trajectory_of_sim(self):
        """docker-compose.secure.yml: each service with its own identity only
        (docs/security.md), on the project's network: byte for byte barsim sim."""
        identities = self.tmp / "identities"
        made = run([binary("barsim"), "security", "init", str(identities), "--quiet"], timeout=120)
        self.assertEqual(made.returncode, 0, made)
        for key in identities.glob("*/key.pem"):  # the image's user reads its key (docs/docker.md)
            os.chown(key, IMAGE_UID, -1)
        scenario = INTEGRATION_SCENARIOS / "faults.toml"
        up, out = self.compose_run("barsimsecure", scenario, 203, host_network=False,
                                   overrides=(DOCKER_DIR / "docker-compose.secure.yml",),
                                   settings={"BARSIM_SECURITY_DIR": str(identities)})
        self.assertEqual(up.returncode, 0, up)
        self.assertEqual(read_json(out / "summary.json")["status"], "completed")
        sim = self.tmp / "sim"
        result = run([binary("barsim"), "sim", str(scenario), "--out", str(sim), "--no-plots", "--quiet"])
        self.assertEqual(result.returncode, 0, result)
        self.assertTrue(filecmp.cmp(sim / "trajectory.csv", out / "trajectory.csv", shallow=False),
                        "the secure project's trajectory differs from barsim sim's")

    def test_barsim_watch_follows_a_realtime_run_whose_directory_is_a_bind_mount(self):
        """docker-compose.watch.yml: the recorder writes to a directory of the host, where barsim watch (under
        Xvfb, started before the project) follows the run and ends with it."""
        bound = self.tmp / "bound"
        bound.mkdir()
        bound.chmod(0o777)  # the image's user writes it
        with Processes(self.tmp) as procs:
            xvfb = Xvfb(procs)
            self.addCleanup(xvfb.stop)
            watch = procs.start("watch", [binary("barsim"), "watch", str(bound), "--wait", "300"],
                                env=dict(os.environ, DISPLAY=xvfb.display))
            up, _ = self.compose_run("barsimwatch", INTEGRATION_SCENARIOS / "quick.toml", 113,
                                     overrides=(DOCKER_DIR / "docker-compose.watch.yml",),
                                     settings={"BARSIM_RUN_DIR": str(bound), "BARSIM_CLOCK": "realtime"})
            self.assertEqual(up.returncode, 0, up)
            self.assertEqual(procs.wait(watch, 60), 0, procs.output(watch))
            rows = read_json(bound / "summary.json")["rows"]
            self.assertIn(f"the run ended (completed): {rows} rows to t = 8 s", procs.output(watch))
        self.assertEqual(read_json(bound / "summary.json")["clock"], "realtime")

    def test_a_run_that_stops_exits_with_the_supervisors_status_and_a_complete_run_directory(self):
        scenario = self.write_pulse_scenario("slack.toml", "bar", "[0.0, 0.0, 60.0]", cables="rigid")
        up, out = self.compose_run("barsimstop", scenario, 204)
        self.assertEqual(up.returncode, 1, up)
        self.assertIn("cable 1 went slack in the step to t = 1.010 s", up.stdout, up)
        summary = read_json(out / "summary.json")
        self.assertEqual(summary["status"], "stopped")
        self.assertTrue(summary["reason"].startswith("cable 1 went slack"), summary["reason"])
        self.assertEqual(summary["steps"], 100)


if __name__ == "__main__":
    unittest.main()
