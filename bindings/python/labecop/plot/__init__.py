"""labecop.plot: pictures from result files and trace files (docs/results.md §Pictures).

Reads the files only (it needs matplotlib, not liblabecop.so.1). Command line:
`python3 -m labecop.plot {results,returns,sweep,run} FILE... -o OUT` writes OUT.svg and
OUT.png; `python3 -m labecop.plot --help` lists the options."""
from .files import PlotInputError, ResultSet, read_trace, select_run
from .results import (plot_results, plot_returns, plot_sweep, returns_by_entry, solver_intervals,
                      sweep_curves)
from .runs import (factory_joint_positions, plot_factory, plot_light_dark, plot_passage,
                   plot_run)
from .stats import MeanInterval, mean_interval, t_quantile

__all__ = ["PlotInputError", "ResultSet", "read_trace", "select_run", "plot_results",
           "plot_returns", "plot_sweep", "returns_by_entry", "solver_intervals", "sweep_curves",
           "factory_joint_positions", "plot_factory", "plot_light_dark", "plot_passage",
           "plot_run", "MeanInterval", "mean_interval", "t_quantile", "save"]


def save(fig, out):
    """Writes fig to OUT.svg and OUT.png, or only to OUT when it ends in .svg or .png;
    returns the paths written."""
    paths = [out] if out.endswith((".svg", ".png")) else [out + ".svg", out + ".png"]
    for path in paths:
        fig.savefig(path, dpi=100, metadata={"Date": None} if path.endswith(".svg") else None)
    return paths
