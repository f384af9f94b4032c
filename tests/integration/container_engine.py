"""A container engine for the container tests: podman serving the Docker API
on a socket of the test's own (docker/podman/containers.conf), the base image
made locally when no registry has it (docker/podman/base-image.sh), and the
docker CLI and docker-compose talking to it, as Docker users run them. Every
command is bounded in time; the service is stopped by its PID on every path."""
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

from barsim_testlib import SOURCE_DIR, run

DOCKER_DIR = SOURCE_DIR / "docker"
TOOLS = ("podman", "docker", "docker-compose", "debootstrap")


class ContainerEngine:
    def __init__(self, tmp):
        self.tmp = Path(tmp)
        self.socket = self.tmp / "podman.sock"
        self.service = None
        self.env = dict(os.environ,
                        CONTAINERS_CONF=str(DOCKER_DIR / "podman" / "containers.conf"),
                        DOCKER_HOST=f"unix://{self.socket}",
                        DOCKER_BUILDKIT="0",            # the classic builder: podman serves no BuildKit
                        COMPOSE_DOCKER_CLI_BUILD="1")   # docker-compose builds with the docker CLI

    def __enter__(self):
        missing = [t for t in TOOLS if shutil.which(t) is None]
        if missing:
            raise AssertionError(f"the container test needs {', '.join(missing)} (scripts/install-deps.sh test)")
        self._start_service()
        try:
            self.check(["bash", str(DOCKER_DIR / "podman" / "base-image.sh")], timeout=900)
        except BaseException:
            self._stop_service()
            raise
        return self

    def __exit__(self, *exc):
        self._stop_service()
        return False

    def _start_service(self):
        self.service_log = open(self.tmp / "podman-service.log", "w")
        self.service = subprocess.Popen(["podman", "system", "service", "--time=0", f"unix://{self.socket}"],
                                        stdout=self.service_log, stderr=subprocess.STDOUT, env=self.env,
                                        start_new_session=True)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            if self.service.poll() is not None:
                break
            if self.socket.exists() and run(["docker", "version"], timeout=20, env=self.env).returncode == 0:
                return
            time.sleep(0.2)
        log = (self.tmp / "podman-service.log").read_text()
        self._stop_service()
        raise AssertionError(f"podman did not serve the Docker API on {self.socket} within 30 s:\n{log}")

    def _stop_service(self):
        if self.service is None:
            return
        if self.service.poll() is None:
            os.killpg(self.service.pid, signal.SIGTERM)
            try:
                self.service.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(self.service.pid, signal.SIGKILL)
                self.service.wait()
        self.service_log.close()
        self.service = None

    def build_stage(self, tag):
        """Builds docker/Dockerfile's build stage alone, tagged, so that it
        stays as the cache of the next build while older ones are pruned."""
        self.check(["docker", "build", "--network", "host", "--target", "build", "--tag", tag,
                    "--file", str(DOCKER_DIR / "Dockerfile"), str(SOURCE_DIR)], timeout=2400)

    def prune_old_generations(self):
        """Removes the untagged images of earlier builds of the Dockerfile
        (labelled io.barsim.stage), none of anyone else's."""
        self.check(["docker", "image", "prune", "--force", "--filter", "label=io.barsim.stage"], timeout=300)

    def run(self, args, timeout, settings=None):
        return run(args, timeout=timeout, env={**self.env, **(settings or {})})

    def check(self, args, timeout):
        result = self.run(args, timeout)
        if result.returncode != 0:
            raise AssertionError(f"{' '.join(map(str, args))} failed: {result}")
        return result


class ComposeProject:
    """docker-compose on docker/docker-compose.yml (and the host-network
    override, when host_network, and the given override files), as its own
    project (containers, network and volume named after it), with the
    settings given as environment variables."""

    def __init__(self, engine, name, settings, host_network=True, overrides=()):
        self.engine, self.name = engine, name
        files = [DOCKER_DIR / "docker-compose.yml"] + ([DOCKER_DIR / "docker-compose.host.yml"] if host_network else [])
        self.base = ["docker-compose", "--project-name", name, "--project-directory", str(DOCKER_DIR)]
        for f in [*files, *overrides]:
            self.base += ["-f", str(f)]
        self.settings = settings

    def compose(self, *args, timeout):
        return self.engine.run([*self.base, *args], timeout, self.settings)

    # docker-compose 1.29's log printer, attaching to a container that has
    # already exited, dies of this (compose/cli/log_printer.py) and exits 1
    # whatever the run did (seen once in CI, after "the run is over").
    LOG_PRINTER_CRASH = "AttributeError: 'NoneType' object has no attribute 'log_stream'"

    def up(self, *args, exit_code_from, timeout):
        """`up --exit-code-from SERVICE`; when docker-compose's log printer
        crashed, the status is the service's container's own exit code (what
        --exit-code-from reports) and the output the project's logs."""
        up = self.compose("up", "--exit-code-from", exit_code_from, *args, timeout=timeout)
        if up.returncode == 0 or self.LOG_PRINTER_CRASH not in up.stderr:
            return up
        status = self.engine.check(["docker", "wait", self.container(exit_code_from)], timeout=timeout)
        logs = self.compose("logs", "--no-color", timeout=120)
        return subprocess.CompletedProcess(up.args, int(status.stdout.split()[0]), up.stdout + logs.stdout,
                                           up.stderr + logs.stderr)

    def container(self, service):
        result = self.compose("ps", "--all", "-q", service, timeout=60)
        ids = result.stdout.split()
        if result.returncode != 0 or len(ids) != 1:
            raise AssertionError(f"no single container for {service}: {result}")
        return ids[0]

    def copy_out(self, service, path, destination):
        """Copies the contents of directory path in service's container into
        destination (made if missing)."""
        Path(destination).mkdir(parents=True, exist_ok=True)
        self.engine.check(["docker", "cp", f"{self.container(service)}:{path}/.", str(destination)], timeout=120)

    def leftovers(self):
        """The project's containers, networks and volumes still on the engine."""
        label = f"label=com.docker.compose.project={self.name}"
        found = []
        for kind in ("container", "network", "volume"):
            listing = ["docker", kind, "ls", "-q", "--filter", label] + (["--all"] if kind == "container" else [])
            found += [f"{kind} {i}" for i in self.engine.check(listing, timeout=60).stdout.split()]
        return found

    def down(self):
        """Removes the project's containers, networks and volumes (stopping
        whatever still runs)."""
        return self.compose("down", "--volumes", "--remove-orphans", "--timeout", "5", timeout=180)
