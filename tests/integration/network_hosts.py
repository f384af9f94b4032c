"""Hosts for the tests of runs across machines: one Linux network namespace
per host, each with a veth link to a bridge in a namespace of its own (the
switch), addresses 10.77.N.K/24. Needs root. Everything is removed on every
path: on exit, and stale namespaces of an earlier test process at start."""
import os
import shutil
import subprocess


def can_make_hosts():
    """Why network namespaces cannot be made here, or None."""
    if os.geteuid() != 0:
        return "needs root to create network namespaces (CI runs as root)"
    if shutil.which("ip") is None:
        return "needs the ip command (Debian package iproute2)"
    return None


def ip(*args, namespace=None):
    command = (["ip", "netns", "exec", namespace] if namespace else []) + ["ip", *args]
    result = subprocess.run(command, capture_output=True, text=True, timeout=30)
    if result.returncode != 0:
        raise AssertionError(f"{' '.join(command)} failed: {result.stderr}")
    return result.stdout


class Hosts:
    """Namespaces named barsim<pid>-<host>, on subnet 10.77.<subnet>.0/24."""

    def __init__(self, names, subnet):
        self.prefix = f"barsim{os.getpid()}-"
        self.switch = self.prefix + "switch"
        self.names = list(names)
        self.subnet = subnet

    def namespace(self, name):
        return self.prefix + name

    def address(self, name):
        return f"10.77.{self.subnet}.{self.names.index(name) + 1}"

    def _links(self, name):
        k = self.names.index(name)
        tag = f"{os.getpid() % 100000}{k}"
        return f"vh{tag}", f"vs{tag}"  # the host's end, the switch's end (at most 15 characters)

    def __enter__(self):
        self._remove_all()
        try:
            ip("netns", "add", self.switch)
            ip("link", "add", "br0", "type", "bridge", namespace=self.switch)
            ip("link", "set", "br0", "up", namespace=self.switch)
            for name in self.names:
                ns, (host_end, switch_end) = self.namespace(name), self._links(name)
                ip("netns", "add", ns)
                ip("link", "add", host_end, "type", "veth", "peer", "name", switch_end)
                ip("link", "set", host_end, "netns", ns)
                ip("link", "set", switch_end, "netns", self.switch)
                ip("link", "set", switch_end, "master", "br0", "up", namespace=self.switch)
                ip("addr", "add", f"{self.address(name)}/24", "dev", host_end, namespace=ns)
                ip("link", "set", host_end, "up", namespace=ns)
                ip("link", "set", "lo", "up", namespace=ns)
        except BaseException:
            self._remove_all()
            raise
        return self

    def __exit__(self, *exc):
        self._remove_all()
        return False

    def _remove_all(self):
        listed = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True, timeout=30).stdout
        for line in listed.splitlines():
            ns = line.split()[0] if line.split() else ""
            if ns.startswith(self.prefix):
                subprocess.run(["ip", "netns", "delete", ns], capture_output=True, timeout=30)

    def exec_prefix(self, name):
        """The command prefix that runs a program on host name."""
        return ["ip", "netns", "exec", self.namespace(name)]

    def set_link(self, name, up):
        """Takes host name's link to the switch down or up."""
        ip("link", "set", self._links(name)[1], "up" if up else "down", namespace=self.switch)

    def udp_sockets(self, name):
        """Host name's UDP sockets as (local address, local port, process) from `ss -ulpn`."""
        listed = subprocess.run([*self.exec_prefix(name), "ss", "-H", "-u", "-a", "-n", "-p"], check=True,
                                capture_output=True, text=True, timeout=30).stdout
        sockets = []
        for line in listed.splitlines():
            fields = line.split()  # State Recv-Q Send-Q Local:Port Peer:Port Process
            address, _, port = fields[3].rpartition(":")
            sockets.append((address, int(port), " ".join(fields[5:])))
        return sockets

    def drop_incoming(self, name, probability):
        """Host name drops that share of the packets it receives, at random."""
        subprocess.run([*self.exec_prefix(name), "iptables", "-A", "INPUT", "-m", "statistic", "--mode", "random",
                        "--probability", str(probability), "-j", "DROP"], check=True, capture_output=True, timeout=30)
