"""labecop.plot (docs/results.md §Pictures): the run figures of Passage, LightDark1D and
4DOF-Factory drawn from the small traces in plot_fixtures/, and the command line."""
import math
import os
import subprocess
import sys
import tempfile
import unittest

import matplotlib.image
import matplotlib.patches

from labecop import plot
from plot_checks import PngCheck, fixture


class RunFigures(PngCheck):
    def test_passage_map_belief_scans_and_path(self):
        meta, steps = plot.read_trace(fixture("passage_trace.jsonl"))
        run = plot.select_run("passage_trace.jsonl", steps)
        fig = plot.plot_run(meta["model"], run)
        ax = fig.axes[0]
        path = [line for line in ax.lines if line.get_label() == "robot path"][0]
        self.assertEqual(list(path.get_xdata()), [s["state"][0] for s in run] +
                         [run[-1]["next_state"][0]])
        self.assertEqual(list(path.get_ydata()), [s["state"][1] for s in run] +
                         [run[-1]["next_state"][1]])
        scans = [s for s in run if s["action_name"] == "SCAN"]
        self.assertGreater(len(scans), 0)
        circles = [p for p in ax.patches if isinstance(p, matplotlib.patches.Circle)]
        self.assertEqual(sorted(c.get_radius() for c in circles),
                         sorted(d for s in scans for d in s["observation"]))
        squares = [p for p in ax.patches if p.get_label().startswith("obstacle")]
        self.assertEqual([(sq.get_x() + 0.5, sq.get_y() + 0.5) for sq in squares],
                         [tuple(run[0]["state"][2 + 2 * i:4 + 2 * i]) for i in range(3)])
        belief = [c for c in ax.collections if len(c.get_offsets()) == len(run[-1]["belief"])]
        self.assertEqual(len(belief), 3)
        self.assert_drawn(fig)

    def test_light_dark_position_belief_and_light(self):
        meta, steps = plot.read_trace(fixture("light_dark_trace.jsonl"))
        run = plot.select_run("light_dark_trace.jsonl", steps, solver="labecop", run=0)
        fig = plot.plot_run(meta["model"], run, light=10.0)
        ax = fig.axes[0]
        truth = [line for line in ax.lines if line.get_label() == "true position"][0]
        self.assertEqual(list(truth.get_ydata()), [s["state"][0] for s in run])
        light = [line for line in ax.lines if line.get_label().startswith("light")][0]
        self.assertEqual(list(light.get_ydata()), [10.0, 10.0])
        self.assertEqual(len(ax.collections[0].get_offsets()),
                         sum(len(s["belief"]) for s in run))
        self.assert_drawn(fig)

    def test_factory_tip_path_follows_the_observed_tip(self):
        self.assertEqual(plot.factory_joint_positions([0, 0, 0, 0])[-1], (4.0, 0.0, 0.0))
        tip = plot.factory_joint_positions([math.pi / 2, 0, math.pi / 2, 0])[-1]
        for got, want in zip(tip, (0.0, 2.0, -2.0)):
            self.assertAlmostEqual(got, want, places=12)
        meta, steps = plot.read_trace(fixture("factory_trace.jsonl"))
        run = plot.select_run("factory_trace.jsonl", steps)
        fig = plot.plot_run(meta["model"], run)
        top = fig.axes[0]
        path = [line for line in top.lines if line.get_label() == "tip path"][0]
        self.assertEqual(len(path.get_xdata()), len(run) + 1)
        # The observation is the tip after the step plus noise of 0.2 m per axis.
        errors = [math.dist((x, y), s["observation"][:2]) for x, y, s in
                  zip(path.get_xdata()[1:], path.get_ydata()[1:], run)]
        self.assertLess(sum(errors) / len(errors), 0.6)
        self.assertEqual(len(fig.axes), 2)
        self.assert_drawn(fig)

    def test_unknown_run_is_named(self):
        _, steps = plot.read_trace(fixture("passage_trace.jsonl"))
        with self.assertRaisesRegex(plot.PlotInputError,
                                    r"t.jsonl: no steps for solver 'pomcp' run None"):
            plot.select_run("t.jsonl", steps, solver="pomcp")


class CommandLine(unittest.TestCase):
    def run_tool(self, *args):
        env = dict(os.environ, LABECOP_LIBRARY="/nonexistent/liblabecop.so.1")
        return subprocess.run([sys.executable, "-m", "labecop.plot", *args],
                              capture_output=True, text=True, env=env, timeout=120)

    def test_writes_svg_and_png_without_the_library(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "passage")
            p = self.run_tool("run", fixture("passage_trace.jsonl"), "-o", out)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertEqual(p.stdout.split(), [out + ".svg", out + ".png"])
            with open(out + ".svg") as f:
                self.assertIn("<svg", f.read(2000))
            self.assertGreater(matplotlib.image.imread(out + ".png").shape[0], 400)

    def test_a_file_that_is_no_trace_is_an_error_naming_it(self):
        p = self.run_tool("run", fixture("light_dark_results.jsonl"), "-o", "/tmp/unused.png")
        self.assertEqual(p.returncode, 2)
        self.assertIn("light_dark_results.jsonl:1: not a trace file", p.stderr)


if __name__ == "__main__":
    unittest.main()
