"""python3 -m labecop.plot: figures from result and trace files (docs/results.md §Pictures)."""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")  # files only: no display is needed or opened

from . import (PlotInputError, ResultSet, plot_results, plot_returns, plot_run, plot_sweep,
               read_trace, save, select_run)


def _parser():
    parser = argparse.ArgumentParser(
        prog="python3 -m labecop.plot",
        description="Figures (SVG and PNG) from labecop result files (--out, .jsonl or .csv) "
                    "and trace files (--trace). Means and Student-t intervals are computed "
                    "from the per-run records; several files of one experiment (shards) may "
                    "be given together.")
    commands = parser.add_subparsers(dest="command", required=True)

    def command(name, help_text, files_help):
        sub = commands.add_parser(name, help=help_text, description=help_text)
        sub.add_argument("files", nargs="+", metavar="FILE", help=files_help)
        sub.add_argument("-o", "--out", required=True,
                         help="output path: OUT.svg and OUT.png, or only OUT if it ends in "
                              ".svg or .png")
        sub.add_argument("--title", help="figure title (default: the model)")
        return sub

    for name, text in (("results", "mean per solver with its t interval"),
                       ("returns", "histogram of the returns per solver")):
        sub = command(name, text, "result files")
        sub.add_argument("--level", type=float, default=0.95, help="interval level (0.95)")
        if name == "returns":
            sub.add_argument("--bins", type=int, default=30, help="histogram bins (30)")
    sub = command("sweep", "a sweep: mean over the swept value per solver, with t-interval "
                  "bands, and reference solvers as lines", "result files of sweeps (and of "
                  "the reference solver)")
    sub.add_argument("--key", help="the sweep key on the x axis (needed when a point varies "
                                   "several keys)")
    sub.add_argument("--reference", action="append", metavar="LABEL",
                     help="solver drawn as a horizontal reference line (repeatable; default "
                          "labecop)")
    sub.add_argument("--level", type=float, default=0.95, help="interval level (0.95)")
    sub.add_argument("--linear-x", action="store_true", help="linear x axis (default: log)")
    sub.add_argument("--x-label", default="discretisation granularity (grid width / distance "
                                           "threshold)", help="x axis label")
    sub = command("run", "one run of a trace file: Passage, LightDark1D or 4DOF-Factory",
                  "one trace file")
    sub.add_argument("--solver", help="solver label (default: the first in the file)")
    sub.add_argument("--run", type=int, help="run index (default: the first)")
    sub.add_argument("--point", help="sweep point label (default: the first)")
    sub.add_argument("--belief-step", type=int,
                     help="Passage: the step whose belief is drawn (default: the last)")
    sub.add_argument("--light", type=float, default=10.0,
                     help="LightDark1D: the light's position (the model's light, default 10)")
    return parser


def _figure(args):
    if args.command == "run":
        if len(args.files) != 1:
            raise PlotInputError(f"run: give one trace file, not {len(args.files)}")
        meta, steps = read_trace(args.files[0])
        run = select_run(args.files[0], steps, args.solver, args.run, args.point)
        figure = plot_run(meta["model"], run, args.belief_step, args.light)
        if args.title:
            figure.suptitle(args.title, fontsize=9)
        return figure
    results = ResultSet(args.files)
    if args.command == "results":
        return plot_results(results, args.level, args.title)
    if args.command == "returns":
        return plot_returns(results, args.bins, args.title)
    return plot_sweep(results, args.key, args.level, tuple(args.reference or ["labecop"]),
                      not args.linear_x, args.title, args.x_label)


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        figure = _figure(args)
    except (PlotInputError, ValueError) as e:
        print(f"python3 -m labecop.plot {args.command}: error: {e}", file=sys.stderr)
        return 2
    for path in save(figure, args.out):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
