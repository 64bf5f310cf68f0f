"""labecop.plot (docs/results.md §Pictures): the statistics, and each figure drawn from the
small result and trace files in plot_fixtures/ (made by plot_fixtures/make_fixtures.sh),
checked through the figure's data and the decoded PNG."""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")
import matplotlib.container  # noqa: E402
import matplotlib.image  # noqa: E402
import matplotlib.patches  # noqa: E402

from labecop import plot  # noqa: E402

FIXTURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "plot_fixtures")


def fixture(name):
    return os.path.join(FIXTURES, name)


def summary_rows(path):
    with open(path) as f:
        records = [json.loads(line) for line in f]
    return [r for r in records if r["type"] == "summary"][-1]["results"]


class PngCheck(unittest.TestCase):
    def assert_drawn(self, fig):
        """Saves fig as PNG and SVG and checks that the PNG holds a picture, not a blank."""
        with tempfile.TemporaryDirectory() as tmp:
            svg, png = plot.save(fig, os.path.join(tmp, "figure"))
            self.assertTrue(svg.endswith(".svg") and png.endswith(".png"))
            with open(svg) as f:
                self.assertIn("<svg", f.read(2000))
            pixels = matplotlib.image.imread(png)[:, :, :3]
        width, height = fig.get_size_inches() * 100
        self.assertEqual(pixels.shape[:2], (round(height), round(width)))
        ink = (pixels.sum(axis=2) < 2.9).mean()  # share of pixels that are not white
        self.assertGreater(ink, 0.02)
        self.assertLess(ink, 0.9)
        coloured = (pixels.max(axis=2) - pixels.min(axis=2) > 0.2).mean()
        self.assertGreater(coloured, 0.002)


class Statistics(unittest.TestCase):
    def test_t_quantiles_match_tables(self):
        for probability, dof, expected in [(0.975, 1, 12.706204736174704),
                                           (0.975, 4, 2.7764451051977987),
                                           (0.975, 29, 2.045229642132703),
                                           (0.995, 10, 3.169272672616951),
                                           (0.9, 3, 1.6377443536962102)]:
            self.assertAlmostEqual(plot.t_quantile(probability, dof), expected, places=9)
        self.assertAlmostEqual(plot.t_quantile(0.025, 4), -2.7764451051977987, places=9)
        self.assertAlmostEqual(plot.t_quantile(0.975, 100000), 1.959983, places=5)

    def test_mean_interval_by_hand(self):
        m = plot.mean_interval([1, 2, 3, 4])
        std = math.sqrt(5 / 3)
        self.assertEqual((m.n, m.mean), (4, 2.5))
        self.assertAlmostEqual(m.std, std, places=12)
        self.assertAlmostEqual(m.half_width, 3.182446305284263 * std / 2, places=9)
        self.assertIsNone(plot.mean_interval([7.0]).half_width)
        with self.assertRaisesRegex(ValueError, "outside"):
            plot.t_quantile(1.0, 3)

    def test_means_equal_the_files_summary_and_shards_count_once(self):
        path = fixture("light_dark_results.jsonl")
        results = plot.ResultSet([path, path])  # the same runs twice: duplicates dropped
        self.assertEqual(len(results.runs), 20)
        intervals = plot.solver_intervals(results)
        rows = summary_rows(path)
        self.assertEqual(list(intervals), [r["solver"] for r in rows])
        for row in rows:
            m = intervals[row["solver"]]
            self.assertEqual(m.n, row["runs"])
            self.assertAlmostEqual(m.mean, row["mean"], places=9)
            self.assertAlmostEqual(m.std, row["std"], places=9)
            self.assertAlmostEqual(m.half_width, 3.182446305284263 * row["std"] / 2, places=8)


class ResultFigures(PngCheck):
    def test_results_bars_are_the_means_with_t_intervals(self):
        results = plot.ResultSet([fixture("light_dark_results.jsonl")])
        fig = plot.plot_results(results)
        ax = fig.axes[0]
        bars = [c for c in ax.containers if isinstance(c, matplotlib.container.BarContainer)][0]
        rows = summary_rows(fixture("light_dark_results.jsonl"))
        self.assertEqual(len(bars), 5)
        for bar, row in zip(bars, rows):
            self.assertAlmostEqual(bar.get_height(), row["mean"], places=9)
        segments = ax.collections[0].get_segments()
        for segment, row in zip(segments, rows):
            half = 3.182446305284263 * row["std"] / 2
            self.assertAlmostEqual(segment[1][1] - segment[0][1], 2 * half, places=6)
        self.assert_drawn(fig)

    def test_a_sweep_file_gets_one_bar_and_one_histogram_per_point(self):
        path = fixture("sweep_pomcp.jsonl")
        results = plot.ResultSet([path])
        fig = plot.plot_results(results)
        bars = [c for c in fig.axes[0].containers
                if isinstance(c, matplotlib.container.BarContainer)][0]
        rows = summary_rows(path)
        self.assertEqual(len(bars), len(rows))
        for bar, row in zip(bars, rows):
            self.assertAlmostEqual(bar.get_height(), row["mean"], places=9)
        self.assertEqual(fig.axes[0].get_xticklabels()[1].get_text(), "pomcp @ width=0.1\nn=2")
        self.assertEqual(len(plot.plot_returns(results).axes), 8)

    def test_return_histograms_hold_every_run(self):
        results = plot.ResultSet([fixture("light_dark_results.jsonl")])
        fig = plot.plot_returns(results, bins=10)
        self.assertEqual(len(fig.axes), 5)
        for ax, solver in zip(fig.axes, results.solvers()):
            self.assertEqual(sum(p.get_height() for p in ax.patches), 4)
            self.assertIn(solver, ax.get_ylabel())
        self.assert_drawn(fig)

    def test_csv_results(self):
        results = plot.ResultSet([fixture("factory_results.csv")])
        self.assertEqual(results.model, "factory_4dof")
        self.assertEqual(results.solvers(), ["labecop"])
        row = summary_rows_csv(fixture("factory_results.csv"))[0]
        self.assertAlmostEqual(plot.solver_intervals(results)["labecop"].mean, row["mean"])

    def test_csv_sweep_points_come_from_the_point_label(self):
        rows = ["# meta {\"type\":\"meta\",\"model\":\"light_dark_1d\"}",
                "point,solver,solver_name,run,discounted_return,terminal_reason"]
        for width, run, value, reason in [("0.05", 0, 10.5, "terminal"),
                                          ("0.05", 1, 12.5, "max_steps"),
                                          ("1.0", 0, -3, "terminal"), ("1.0", 1, -5, "error")]:
            rows.append(f"solver.pomcp.discretisation.width={width},pomcp,pomcp,{run},{value},"
                        f"{reason}")
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "sweep.csv")
            with open(path, "w") as f:
                f.write("\n".join(rows) + "\n")
            curves, references = plot.sweep_curves(plot.ResultSet([path]))
        self.assertEqual(references, {})
        self.assertEqual([(x, m.n, m.mean) for x, m in curves["pomcp"]],
                         [(0.05, 2, 11.5), (1.0, 1, -3.0)])  # the failed run is left out

    def test_sweep_curves_are_the_sweeps_summary(self):
        names = [fixture(f"sweep_{s}.jsonl") for s in ("pomcp", "abt", "despot", "labecop")]
        fig = plot.plot_sweep(plot.ResultSet(names))
        ax = fig.axes[0]
        curves = [line for line in ax.lines if len(line.get_xdata()) > 2]
        self.assertEqual(len(curves), 3)
        for line, name in zip(curves, names):
            rows = summary_rows(name)
            self.assertEqual(list(line.get_xdata()),
                             [next(iter(r["sweep"].values())) for r in rows])
            for y, row in zip(line.get_ydata(), rows):
                self.assertAlmostEqual(y, row["mean"], places=9)
        self.assertEqual(len(ax.collections), 3)  # one interval band per curve
        reference = summary_rows(names[3])[0]["mean"]
        self.assertIn(reference, [line.get_ydata()[0] for line in ax.lines
                                  if line.get_linestyle() == "--"])
        self.assertEqual(ax.get_xscale(), "log")
        self.assertEqual([t.get_text() for t in ax.get_xticklabels()],
                         ["0.05", "0.1", "0.25", "0.5", "1", "2", "4", "8"])
        self.assert_drawn(fig)


def summary_rows_csv(path):
    with open(path) as f:
        line = [line for line in f if line.startswith("# summary ")][-1]
    return json.loads(line[len("# summary "):])["results"]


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
            self.assertGreater(matplotlib.image.imread(out + ".png").shape[0], 400)

    def test_a_file_that_is_no_trace_is_an_error_naming_it(self):
        p = self.run_tool("run", fixture("light_dark_results.jsonl"), "-o", "/tmp/unused.png")
        self.assertEqual(p.returncode, 2)
        self.assertIn("light_dark_results.jsonl:1: not a trace file", p.stderr)


if __name__ == "__main__":
    unittest.main()
