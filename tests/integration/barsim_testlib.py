"""Helpers for barsim's integration tests: bounded process runs, temporary
run directories, and the paths ctest passes in."""
import json
import os
import re
import signal
import struct
import subprocess
import tempfile
import threading
import time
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


def png_size(path):
    """A PNG's (width, height) and its length in bytes."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", data[16:24]), len(data)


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

    def write_pulse_scenario(self, name, target, force, cables=None):
        """tests/integration/scenarios/faults.toml with a 0.2 s pulse of force
        (a TOML array) on target from t = 1 s, and [cables] model = cables
        when given. Upwards on the bar with [0.0, 0.0, 60.0] and
        cables="rigid": cable 1 goes slack in the step to t = 1.010 s and the
        run stops after 100 steps."""
        model = f'\n[cables]\nmodel = "{cables}"\n' if cables else ""
        return self.write_scenario(name, (INTEGRATION_SCENARIOS / "faults.toml").read_text() + f"""
[[timeline.disturbance]]
time = 1.0
duration = 0.2
target = "{target}"
force = {force}
""" + model)


class ProcessTestCase(TempDirTestCase):
    """A test of barsim's processes. dds is the middleware of every process
    it starts, domain(n) its DDS domain ids (on_each_middleware sets both for
    each class it makes)."""
    dds = "cyclone"

    def domain(self, n):
        return n

    def nodes(self, procs, scenario, domain, out, **kw):
        """start_nodes with every process on self.dds."""
        return start_nodes(procs, scenario, domain, out, dds=dict.fromkeys(NODES, self.dds), **kw)

    def node_args(self, program, scenario, domain, *args, **kw):
        return node_args(program, scenario, domain, *args, dds=self.dds, **kw)

    def barsim_run(self, scenario, out, domain, *extra):
        """barsim run's arguments, on self.dds and its loopback config."""
        return [binary("barsim"), "run", str(scenario), "--out", str(out), "--domain", str(domain), "--dds", self.dds,
                "--dds-config", str(LOOPBACK_CONFIGS[self.dds]), *map(str, extra)]


def on_each_middleware(cases, base, **domain_offsets):
    """One TestCase class per middleware, each running the tests of the mixin
    `cases` with every process on it: `cases` names its middleware self.dds
    and its DDS domain ids self.domain(n), n plus the middleware's offset in
    domain_offsets (cyclone=0, fastdds=60), so that every test keeps a domain
    of its own. The classes are named after the mixin: "LostProcessCases"
    gives LostProcessOnCyclone and LostProcessOnFastdds."""
    name = cases.__name__.removesuffix("Cases")
    return [type(f"{name}On{dds.capitalize()}", (cases, base),
                 {"dds": dds, "domain": lambda self, n, offset=offset: n + offset, "__module__": cases.__module__})
            for dds, offset in domain_offsets.items()]


LOOPBACK_CONFIG = SOURCE_DIR / "config" / "cyclonedds-loopback.xml"
FASTDDS_LOOPBACK_CONFIG = SOURCE_DIR / "config" / "fastdds-loopback.xml"
LOOPBACK_CONFIGS = {"cyclone": LOOPBACK_CONFIG, "fastdds": FASTDDS_LOOPBACK_CONFIG}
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

    def every_output(self):
        """What every process started so far printed, each under its name (for a failure's message)."""
        return "\n".join(f"--- {p.name} (pid {p.pid}, {'running' if p.poll() is None else f'exit {p.returncode}'}):\n"
                         f"{self.output(p)}" for p in self.started)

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


def node_args(program, scenario, domain, *extra, clock="lockstep", startup_timeout=20, step_timeout=5,
              dds="cyclone"):
    """A barsim program's arguments on the middleware dds and its loopback config."""
    return [binary(program), str(scenario), "--domain", str(domain), "--dds", dds,
            "--dds-config", str(LOOPBACK_CONFIGS[dds]), "--clock", clock, "--startup-timeout", str(startup_timeout),
            "--step-timeout", str(step_timeout), *map(str, extra)]


NODES = {
    "plant": ("barsim-plant",),
    "agent1": ("barsim-uav-agent", "--vehicle", 1),
    "agent2": ("barsim-uav-agent", "--vehicle", 2),
    "supervisor": ("barsim-supervisor",),
    "recorder": ("barsim-recorder", "--out"),
}


def start_nodes(procs, scenario, domain, out, order=("plant", "agent1", "agent2", "supervisor", "recorder"),
                delays=None, extra=None, common=(), dds=None, **node_kw):
    """Starts the run's processes by hand in the given order (the recorder
    writing to out), each after its delay [s], with the common arguments and
    its own extra ones, each on the middleware dds names for it (default
    cyclone); returns them by name."""
    delays, extra, dds = delays or {}, extra or {}, dds or {}
    started = {}
    for name in order:
        program, *args = NODES[name]
        if name == "recorder":
            args = [*args, out]
        time.sleep(delays.get(name, 0))
        started[name] = procs.start(name, node_args(program, scenario, domain, *args, *common, *extra.get(name, ()),
                                                    dds=dds.get(name, "cyclone"), **node_kw))
    return started


def exit_times(processes, timeout, on_exit=lambda name: None):
    """Waits for every process (bounded); returns when each exited
    (time.monotonic(), taken by a thread blocked in its wait, which then
    calls on_exit(name))."""
    times = {}

    def wait(name, process):
        try:
            process.wait(timeout=timeout)
            times[name] = time.monotonic()
            on_exit(name)
        except subprocess.TimeoutExpired:
            pass
    threads = [threading.Thread(target=wait, args=item) for item in processes.items()]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    late = sorted(set(processes) - set(times))
    if late:
        raise AssertionError(f"{', '.join(late)} still running after {timeout} s")
    return times


def wait_for_text(procs, process, text, timeout):
    """Waits until process's output holds text; returns the monotonic time it was seen."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if text in procs.output(process):
            return time.monotonic()
        if process.poll() is not None and text not in procs.output(process):
            raise AssertionError(f"{process.name} exited ({process.returncode}) without printing {text!r}:\n"
                                 f"{procs.output(process)}")
        time.sleep(0.02)
    raise AssertionError(f"{process.name} did not print {text!r} within {timeout} s:\n{procs.output(process)}")


def child_pid(launcher, program, *args):
    """The PID of barsim run's child running program with args (in /proc)."""
    for pid in Path(f"/proc/{launcher.pid}/task/{launcher.pid}/children").read_text().split():
        try:
            argv = Path(f"/proc/{pid}/cmdline").read_text().split("\0")
        except FileNotFoundError:
            continue
        if argv[0].endswith(program) and all(a in argv for a in args):
            return int(pid)
    raise AssertionError(f"barsim run {launcher.pid} has no child {program} {' '.join(args)}")


def supervisor_run_id(procs, supervisor, timeout=30):
    """The run id a supervisor made (it prints "supervisor: run ID on domain N")."""
    wait_for_text(procs, supervisor, "supervisor: run ", timeout)
    return re.search(r"supervisor: run (\S+) on domain", procs.output(supervisor)).group(1)


def wait_until_recorded(procs, recorder, out, count, timeout=60):
    """Waits until out/trajectory.csv holds more than count rows (the run is
    under way); recorder is the process writing it (or the launcher)."""
    path, deadline = Path(out) / "trajectory.csv", time.monotonic() + timeout
    while time.monotonic() < deadline:
        if path.exists():
            with open(path) as f:
                if sum(1 for _ in f) > count + 1:
                    return
        if recorder.poll() is not None:
            raise AssertionError(f"{recorder.name} exited ({recorder.returncode}) before recording {count} rows:\n"
                                 f"{procs.every_output()}")
        time.sleep(0.02)
    raise AssertionError(f"{path} did not reach {count} rows within {timeout} s:\n{procs.every_output()}")


class Xvfb:
    """A virtual X display for the test (its number chosen by Xvfb itself), stopped by PID."""

    def __init__(self, procs, width=1400, height=900):
        self.width, self.height = width, height
        self.process = procs.start("xvfb", ["Xvfb", "-displayfd", "1", "-screen", "0", f"{width}x{height}x24",
                                            "-nolisten", "tcp"])
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            number = procs.output(self.process).strip()
            if re.fullmatch(r"\d+", number):
                self.display = f":{number}"
                return
            if self.process.poll() is not None:
                break
            time.sleep(0.05)
        raise AssertionError(f"Xvfb did not start:\n{procs.output(self.process)}")

    def screenshot(self):
        """The whole screen as rgb24 bytes (ffmpeg's x11grab).

        Tried up to three times: in one of twelve runs of test_animate, ffmpeg could not open the
        display Xvfb had announced ("Cannot open display :0, error 1"); the cause was not found, and
        a failure names Xvfb's state."""
        for _ in range(3):
            result = subprocess.run(["ffmpeg", "-v", "error", "-f", "x11grab", "-video_size",
                                     f"{self.width}x{self.height}", "-i", self.display, "-frames:v", "1", "-f",
                                     "rawvideo", "-pix_fmt", "rgb24", "-"], capture_output=True, timeout=30)
            if len(result.stdout) == self.width * self.height * 3:
                return result.stdout
            time.sleep(0.5)
        state = "running" if self.process.poll() is None else f"exited with {self.process.returncode}"
        raise AssertionError(f"no screenshot of {self.display} (Xvfb {state}): {result.stderr!r}")

    def stop(self):
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)  # so that it removes its lock file
            self.process.wait(timeout=10)
