"""Helpers for barsim's integration tests: bounded process runs, temporary
run directories, and the paths ctest passes in."""
import json
import os
import signal
import subprocess
import tempfile
import unittest
from pathlib import Path

SOURCE_DIR = Path(os.environ.get("BARSIM_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BIN_DIR = Path(os.environ.get("BARSIM_BIN_DIR", SOURCE_DIR / "build" / "release" / "bin"))
SCENARIOS = SOURCE_DIR / "scenarios"


def binary(name):
    path = BIN_DIR / name
    if not path.exists():
        raise FileNotFoundError(f"{path} is not built")
    return str(path)


class Completed:
    def __init__(self, returncode, stdout, stderr):
        self.returncode, self.stdout, self.stderr = returncode, stdout, stderr

    def __repr__(self):
        return f"exit {self.returncode}\n--- stdout\n{self.stdout}\n--- stderr\n{self.stderr}"


def run(args, timeout=120, env=None):
    """Runs a command in its own process group; on timeout the whole group is
    killed and the test fails, so nothing is left running."""
    process = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               start_new_session=True, env=env)
    try:
        stdout, stderr = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        stdout, stderr = process.communicate()
        raise AssertionError(f"{args} did not finish within {timeout} s\n{stdout}\n{stderr}")
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
    return Completed(process.returncode, stdout, stderr)


def read_json(path):
    with open(path) as f:
        return json.load(f)


class TempDirTestCase(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="barsim-test-")
        self.tmp = Path(self._tmp.name)

    def tearDown(self):
        self._tmp.cleanup()

    def write_scenario(self, name, text):
        path = self.tmp / name
        path.write_text(text)
        return path


LOOPBACK_CONFIG = SOURCE_DIR / "config" / "cyclonedds-loopback.xml"
INTEGRATION_SCENARIOS = Path(__file__).resolve().parent / "scenarios"


class Processes:
    """Processes a test starts: each in its own session, every wait bounded,
    and all of them killed by PID (SIGKILL) and reaped when the test ends, on
    every path."""

    def __init__(self, tmp):
        self.tmp = Path(tmp)
        self.started = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.kill_all()
        return False

    def start(self, name, args, env=None):
        log = open(self.tmp / f"{name}.log", "w")
        process = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, text=True,
                                   start_new_session=True, env=env)
        process.name, process.log_path, process.log_file = name, self.tmp / f"{name}.log", log
        self.started.append(process)
        return process

    def wait(self, process, timeout):
        """The exit status, or a failure naming the process if it runs past timeout."""
        try:
            return process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"{process.name} still running after {timeout} s:\n{self.output(process)}")

    def output(self, process):
        if not process.log_file.closed:
            process.log_file.flush()
        return Path(process.log_path).read_text()

    def kill_all(self):
        for p in self.started:
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        for p in self.started:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
            p.log_file.close()


def node_args(program, scenario, domain, *extra, clock="lockstep", startup_timeout=20, step_timeout=5):
    return [binary(program), str(scenario), "--domain", str(domain), "--dds-config", str(LOOPBACK_CONFIG),
            "--clock", clock, "--startup-timeout", str(startup_timeout), "--step-timeout", str(step_timeout),
            *map(str, extra)]
