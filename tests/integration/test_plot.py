"""barsim plot and the figures drawn at the end of sim and run."""
import unittest

from barsim_testlib import INTEGRATION_SCENARIOS, TempDirTestCase, binary, png_size, run

FIGURES = {"bar_position.png": (1200, 650), "bar_attitude.png": (1200, 650), "vehicle_positions.png": (1200, 650),
           "inputs.png": (1200, 650), "integrators.png": (1200, 650), "tensions.png": (1200, 650),
           "overview.png": (1600, 1500)}


class PlotTest(TempDirTestCase):
    def simulate(self, *extra):
        out = self.tmp / "run"
        result = run([binary("barsim"), "sim", str(INTEGRATION_SCENARIOS / "quick.toml"), "--out", str(out),
                      "--quiet", *extra])
        self.assertEqual(result.returncode, 0, result)
        return out

    def test_sim_draws_every_figure_at_the_expected_size(self):
        out = self.simulate()
        for name, size in FIGURES.items():
            (width, height), length = png_size(out / name)
            self.assertEqual((width, height), size, name)
            self.assertGreater(length, 20_000, f"{name} looks empty")

    def test_no_plots_and_plot_later(self):
        out = self.simulate("--no-plots")
        self.assertFalse((out / "overview.png").exists())
        result = run([binary("barsim"), "plot", str(out)])
        self.assertEqual(result.returncode, 0, result)
        self.assertIn("wrote 7 figures", result.stdout)
        self.assertEqual(png_size(out / "tensions.png")[0], (1200, 650))

    def test_a_missing_directory_fails_clearly(self):
        result = run([binary("barsim"), "plot", str(self.tmp / "nowhere")])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("nowhere: not a directory", result.stderr)

    def test_a_directory_without_a_trajectory_fails_clearly(self):
        (self.tmp / "empty").mkdir()
        result = run([binary("barsim"), "plot", str(self.tmp / "empty")])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("trajectory.csv: missing", result.stderr)

    def test_a_malformed_trajectory_fails_clearly(self):
        out = self.simulate("--no-plots")
        rows = (out / "trajectory.csv").read_text().splitlines()
        (out / "trajectory.csv").write_text("\n".join(rows[:5] + ["0.1,abc" + rows[5][rows[5].index(",", 4):]]))
        result = run([binary("barsim"), "plot", str(out)])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("trajectory.csv:6: malformed row", result.stderr)
        (out / "trajectory.csv").write_text("t,p_x\n0,1\n1,2\n")
        result = run([binary("barsim"), "plot", str(out)])
        self.assertEqual(result.returncode, 2, result)
        self.assertIn("missing columns p_y", result.stderr)
        self.assertFalse((out / "overview.png").exists())


if __name__ == "__main__":
    unittest.main()
