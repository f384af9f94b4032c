"""DDS Security from the outside (docs/security.md): barsim security init
makes every role's identity and permissions; a secure lockstep run gives
barsim sim's trajectory byte for byte; a stranger who knows the protocol
and the run id steers a plain run but changes nothing in a secure one; agent
1's identity cannot publish setpoints or disturbances (vehicle 2's commands
it can: DDS permissions do not tell one topic's keys apart, docs/security.md);
and an expired
certificate, one from another CA and a tampered permissions document are
refused at start-up with a message that says which file and why."""
import filecmp
import shutil
import subprocess
import unittest

from barsim_testlib import (INTEGRATION_SCENARIOS, LOOPBACK_CONFIG, Processes, TempDirTestCase, binary, read_json,
                            run)

FAULTS = INTEGRATION_SCENARIOS / "faults.toml"
ROLES = ["plant", "agent1", "agent2", "supervisor", "recorder", "monitor"]


def security_init(directory, *extra):
    result = run([binary("barsim"), "security", "init", str(directory), "--quiet", *extra], timeout=120)
    assert result.returncode == 0, result
    return directory


def barsim_run(out, domain, *extra, run_id=None):
    args = [binary("barsim"), "run", str(FAULTS), "--out", str(out), "--domain", str(domain), "--dds-config",
            str(LOOPBACK_CONFIG), "--quiet", "--no-plots", *extra]
    if run_id:
        args += ["--run-id", run_id]
    return run(args, timeout=240)


def plant_with(security, domain):
    """barsim-plant started with these identities: what it says at start-up."""
    return run([binary("barsim-plant"), str(FAULTS), "--domain", str(domain), "--dds-config", str(LOOPBACK_CONFIG),
                "--security", str(security), "--startup-timeout", "2"], timeout=60)


class SecurityTest(TempDirTestCase):
    def setUp(self):
        super().setUp()
        self.identities = security_init(self.tmp / "identities")
        self.sim = self.tmp / "sim"
        simmed = run([binary("barsim"), "sim", str(FAULTS), "--out", str(self.sim), "--no-plots", "--quiet"])
        self.assertEqual(simmed.returncode, 0, simmed)

    def same_as_sim(self, out):
        return filecmp.cmp(self.sim / "trajectory.csv", out / "trajectory.csv", shallow=False)

    def test_init_makes_every_roles_identity_and_its_permissions(self):
        for role in ROLES:
            for name in ["cert.pem", "key.pem", "permissions.xml", "permissions.p7s"]:
                self.assertTrue((self.identities / role / name).is_file(), (role, name))
        agent = (self.identities / "agent1" / "permissions.xml").read_text()
        publish = agent[agent.index("<publish>"):agent.index("</publish>")]
        self.assertIn("<topic>barsim/command/1</topic>", publish)
        self.assertNotIn("barsim/command/2", publish)
        self.assertNotIn("barsim/setpoint", publish)
        self.assertNotIn("barsim/disturbance", publish)
        self.assertNotIn("<publish>", (self.identities / "monitor" / "permissions.xml").read_text())
        again = run([binary("barsim"), "security", "init", str(self.identities)])
        self.assertEqual(again.returncode, 2, again)
        self.assertIn("give --force", again.stderr)

    def test_a_secure_lockstep_run_gives_the_trajectory_of_sim(self):
        out = self.tmp / "secure"
        ran = barsim_run(out, 170, "--security", str(self.identities))
        self.assertEqual(ran.returncode, 0, ran)
        summary = read_json(out / "summary.json")
        self.assertEqual((summary["status"], summary["secure"]), ("completed", True))
        self.assertTrue(self.same_as_sim(out), "the secure run's trajectory differs from barsim sim's")
        own = self.tmp / "own"  # --secure alone: identities of the run's own
        ran = barsim_run(own, 171, "--secure")
        self.assertEqual(ran.returncode, 0, ran)
        self.assertTrue((own / "security" / "plant" / "cert.pem").is_file())
        self.assertTrue(self.same_as_sim(own))

    def stranger_beside(self, out, domain, run_id, *secure):
        """barsim run with a stranger (no identity) racing its agents on the same domain and run id."""
        with Processes(self.tmp) as procs:
            stranger = procs.start(f"stranger-{domain}", [
                binary("barsim-inject"), str(FAULTS), "--domain", str(domain), "--dds-config", str(LOOPBACK_CONFIG),
                "--run-id", run_id, "--what", "race", "--for", "20", "--startup-timeout", "15"])
            ran = barsim_run(out, domain, *secure, run_id=run_id)
            status = procs.wait(stranger, 60)
            return ran, status, procs.output(stranger)

    def test_a_stranger_steers_a_plain_run_but_not_a_secure_one(self):
        plain = self.tmp / "plain"
        ran, _, said = self.stranger_beside(plain, 172, "5747a1e00001")
        self.assertIn("racing the agents", said)
        self.assertTrue(ran.returncode != 0 or not self.same_as_sim(plain),
                        "without security the stranger's commands should have raced the agents'")
        secure = self.tmp / "secure"
        ran, status, said = self.stranger_beside(secure, 173, "5747a1e00002", "--security", str(self.identities))
        self.assertEqual(ran.returncode, 0, ran)
        self.assertNotEqual(status, 0, said)
        self.assertIn("saw no state and no assignment of the run", said)
        self.assertTrue(self.same_as_sim(secure), "the stranger changed the secure run")

    def inject_as_agent_1(self, what):
        return run([binary("barsim-inject"), str(FAULTS), "--domain", "174", "--dds-config", str(LOOPBACK_CONFIG),
                    "--run-id", "5747a1e00003", "--what", what, "--startup-timeout", "2", "--security",
                    str(self.identities), "--security-role", "agent1"], timeout=60)

    def test_agent_1s_identity_cannot_publish_setpoints_disturbances_or_vehicle_2s_commands(self):
        for what in ["setpoints", "disturbances"]:
            result = self.inject_as_agent_1(what)
            self.assertNotEqual(result.returncode, 0, result)
            self.assertIn("not allowed by security", result.stderr.lower(), what)
            self.assertNotIn("matched the plant", result.stdout)
        # race writes vehicle 1's commands on barsim/command/1 and vehicle 2's on
        # barsim/command/2: the first topic and writer are made, the second refused.
        result = self.inject_as_agent_1("race")
        self.assertNotEqual(result.returncode, 0, result)
        self.assertIn("barsim/command/2: not allowed by security", result.stderr.lower())
        self.assertNotIn("barsim/command/1", result.stderr)
        # With vehicle 1's topic only, agent 1's identity gets as far as waiting for a run (there is none).
        result = self.inject_as_agent_1("commands")
        self.assertNotEqual(result.returncode, 0, result)
        self.assertNotIn("not allowed by security", result.stderr.lower())
        self.assertIn("the plant's state writer: 0 of 1 matched within 2 s", result.stderr)

    def test_identities_for_one_domain_are_refused_on_another(self):
        one = security_init(self.tmp / "domain-178", "--domain", "178")
        self.assertIn("<domains><id>178</id></domains>", (one / "governance.xml").read_text())
        self.assertIn("<domains><id>178</id></domains>", (one / "plant" / "permissions.xml").read_text())
        result = plant_with(one, 179)
        self.assertNotEqual(result.returncode, 0, result)
        self.assertIn("Could not find domain 179 in governance", result.stderr)
        self.assertIn("create participant in domain 179 with DDS Security (refused by the security plugins",
                      result.stderr)
        out = self.tmp / "on-178"
        ran = barsim_run(out, 178, "--security", str(one))
        self.assertEqual(ran.returncode, 0, ran)
        self.assertTrue(self.same_as_sim(out))

    def test_identities_that_do_not_hold_are_refused_with_the_reason(self):
        expired = self.tmp / "expired"
        shutil.copytree(self.identities, expired)
        key, cert = expired / "plant" / "key.pem", expired / "plant" / "cert.pem"
        subprocess.run(["openssl", "req", "-new", "-key", str(key), "-out", str(self.tmp / "plant.csr"), "-subj",
                        "/O=barsim/CN=plant"], check=True, capture_output=True)
        subprocess.run(["openssl", "x509", "-req", "-in", str(self.tmp / "plant.csr"), "-CA",
                        str(expired / "identity_ca.pem"), "-CAkey", str(expired / "ca" / "identity_ca_key.pem"),
                        "-CAcreateserial", "-days", "-1", "-out", str(cert)], check=True, capture_output=True)
        result = plant_with(expired, 175)
        self.assertEqual(result.returncode, 2, result)
        self.assertIn(f"the certificate {cert} expired on", result.stderr)

        foreign = security_init(self.tmp / "foreign")
        other_ca = self.tmp / "other-ca"
        shutil.copytree(self.identities, other_ca)
        shutil.copy(foreign / "plant" / "cert.pem", other_ca / "plant" / "cert.pem")
        shutil.copy(foreign / "plant" / "key.pem", other_ca / "plant" / "key.pem")
        result = plant_with(other_ca, 176)
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("is not signed by the identity CA", result.stderr)
        self.assertIn("another CA", result.stderr)

        tampered = self.tmp / "tampered"
        shutil.copytree(self.identities, tampered)
        document = tampered / "plant" / "permissions.p7s"
        document.write_text(document.read_text().replace("barsim/state", "barsim/setpoint", 1))
        result = plant_with(tampered, 177)
        self.assertEqual(result.returncode, 2, result)
        self.assertIn(f"the signature of {document} does not verify", result.stderr)


if __name__ == "__main__":
    unittest.main()
