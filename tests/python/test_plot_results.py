"""labecop.plot (docs/results.md §Pictures): the statistics, and the result-file figures
drawn from the small runs in plot_fixtures/, checked through the figure's data and the PNG."""
import math
import os
import tempfile
import unittest

import matplotlib.container

from labecop import plot
from plot_checks import PngCheck, fixture, summary_rows, summary_rows_csv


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


if __name__ == "__main__":
    unittest.main()
