"""The bridge kit from the outside: barsim installed into a temporary
prefix, examples/bridge built against it with nothing but
find_package(barsim), and its PD bridge flying vehicle 2 of
`barsim run --external-agent 2` to completion, in lockstep and in realtime."""
import os
import shutil
import subprocess
import tempfile
import time
import unittest
from pathlib import Path

from barsim_testlib import (BIN_DIR, INTEGRATION_SCENARIOS, LOOPBACK_CONFIG, LOOPBACK_CONFIGS, SOURCE_DIR, Processes, TempDirTestCase,
                            read_json, run)

QUICK = INTEGRATION_SCENARIOS / "quick.toml"
BUILD_DIR = BIN_DIR.parent


class BridgeKitTest(TempDirTestCase):
    @classmethod
    def setUpClass(cls):
        cls.prefix_dir = tempfile.TemporaryDirectory(prefix="barsim-prefix-")
        cls.prefix = Path(cls.prefix_dir.name)
        try:
            installed = run(["cmake", "--install", str(BUILD_DIR), "--prefix", str(cls.prefix)], timeout=120)
            if installed.returncode != 0:
                raise AssertionError(f"cmake --install failed: {installed}")
            build = cls.prefix / "example-build"
            configured = run(["cmake", "-S", str(SOURCE_DIR / "examples" / "bridge"), "-B", str(build), "-G", "Ninja",
                              f"-DCMAKE_PREFIX_PATH={cls.prefix}", "-DCMAKE_BUILD_TYPE=Release"], timeout=120)
            if configured.returncode != 0:
                raise AssertionError(f"configuring examples/bridge failed: {configured}")
            built = run(["cmake", "--build", str(build)], timeout=300)
            if built.returncode != 0:
                raise AssertionError(f"building examples/bridge failed: {built}")
            cls.bridge = build / "pd-bridge"
        except BaseException:
            cls.prefix_dir.cleanup()
            raise

    @classmethod
    def tearDownClass(cls):
        cls.prefix_dir.cleanup()

    def test_the_package_holds_the_library_its_header_and_its_config(self):
        lib = next((self.prefix / "lib").glob("libbarsim_bridge.so*"), None)
        self.assertIsNotNone(lib, list((self.prefix / "lib").iterdir()))
        self.assertTrue((self.prefix / "include" / "barsim" / "bridge.hpp").exists())
        self.assertTrue((self.prefix / "lib" / "cmake" / "barsim" / "barsimConfig.cmake").exists())
        header = (self.prefix / "include" / "barsim" / "bridge.hpp").read_text()
        for dds_word in ["dds_", "barsim_msg_", "cyclone", "Eigen"]:
            self.assertNotIn(dds_word, header)
        # Only the kit's entry point is exported: barsim's insides stay hidden.
        symbols = run(["nm", "-D", "--defined-only", "-C", str(lib)]).stdout
        exported = [line for line in symbols.splitlines() if " T " in line]
        self.assertTrue(any("barsim::bridge::run_agent" in line for line in exported), symbols)
        self.assertFalse([line for line in exported if "barsim::" in line and "run_agent" not in line], exported)

    def fly(self, clock, domain, bridge_dds="cyclone"):
        """barsim run on Cyclone with vehicle 2 left to the example bridge, on bridge_dds."""
        out = self.tmp / f"run-{clock}-{bridge_dds}"
        barsim = self.prefix / "bin" / "barsim"
        run_id = ["--run-id", f"bridge-kit-{clock}-{bridge_dds}"]
        with Processes(self.tmp) as procs:
            launcher = procs.start("launcher", [str(barsim), "run", str(QUICK), "--out", str(out),
                                                "--external-agent", "2", "--domain", str(domain), "--clock", clock,
                                                "--dds-config", str(LOOPBACK_CONFIG), "--quiet", "--no-plots",
                                                *run_id])
            time.sleep(1.0)
            bridge = procs.start("bridge", [str(self.bridge), str(QUICK), "--vehicle", "2", "--domain", str(domain),
                                            "--dds", bridge_dds, "--dds-config", str(LOOPBACK_CONFIGS[bridge_dds]),
                                            "--clock", clock, *run_id])
            launched = procs.wait(launcher, 120)
            bridged = procs.wait(bridge, 60)
            logs = f"launcher:\n{procs.output(launcher)}\nbridge:\n{procs.output(bridge)}"
        self.assertEqual((launched, bridged), (0, 0), logs)
        return read_json(out / "summary.json"), logs

    def check_flown(self, summary, logs):
        context = f"{logs}\nsummary: {summary}"
        self.assertEqual(summary["status"], "completed", context)
        self.assertEqual(summary["missing_rows"], [], context)
        self.assertIn("agent 2: ready", logs)
        self.assertEqual(summary["vehicles"]["2"]["law"], "own", context)
        self.assertIsNone(summary["vehicles"]["2"]["xi_equilibrium"], context)
        self.assertIsNone(summary["vehicles"]["2"]["xi_error"], context)
        self.assertEqual(summary["vehicles"]["1"]["law"], "barsim", context)
        self.assertIsNotNone(summary["vehicles"]["1"]["xi_error"], context)
        self.assertTrue(summary["timeline_applied"], context)
        # A PD without an integrator still brings the bar to its setpoint.
        self.assertTrue(summary["converged"], context)

    def test_the_example_flies_vehicle_2_in_lockstep(self):
        self.check_flown(*self.fly("lockstep", 185))

    def test_the_example_flies_vehicle_2_on_fastdds_beside_cyclone(self):
        self.check_flown(*self.fly("lockstep", 187, bridge_dds="fastdds"))

    def test_the_example_flies_vehicle_2_in_realtime(self):
        summary, log = self.fly("realtime", 186)
        self.check_flown(summary, log)
        self.assertEqual(summary["clock"], "realtime")


if __name__ == "__main__":
    unittest.main()
