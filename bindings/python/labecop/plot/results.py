"""Figures from result files: the solvers' means with their t intervals, the distribution of
the returns, and a sweep as curves with interval bands (docs/results.md §Pictures).

Each function returns a matplotlib Figure built without pyplot, so it works under any backend
and in tests; the means and intervals are computed here from the run records (stats.py)."""
from matplotlib.figure import Figure

from .stats import mean_interval

_RETURN = "total discounted reward"


def _labels(results):
    return ", ".join(sorted({m.get("model", "?") for m in results.metas})) or "results"


def _short_point(point):
    """"solver.abt.discretisation.threshold=0.1" -> "threshold=0.1" (each key's last part)."""
    return ",".join(part.split("=", 1)[0].rsplit(".", 1)[-1] + "=" + part.split("=", 1)[-1]
                    for part in point.split(","))


def returns_by_entry(results):
    """{label: returns of the finished runs}, one entry per solver; with several sweep
    points, one per (point, solver), labelled "solver @ point"."""
    points = list(dict.fromkeys(r.get("point", "") for r in results.runs))
    entries = {}
    for point in points:
        for solver in results.solvers():
            values = results.returns(solver, point)
            if values:
                label = f"{solver} @ {_short_point(point)}" if len(points) > 1 else solver
                entries[label] = values
    return entries


def solver_intervals(results, level=0.95):
    """{label: MeanInterval} for the entries of returns_by_entry."""
    return {label: mean_interval(values, level)
            for label, values in returns_by_entry(results).items()}


def plot_results(results, level=0.95, title=None):
    """One bar per solver at its mean, with the t interval as error bar."""
    intervals = solver_intervals(results, level)
    labels = list(intervals)
    fig = Figure(figsize=(1.2 + 1.1 * len(labels), 4.0), layout="constrained")
    ax = fig.add_subplot()
    means = [intervals[s].mean for s in labels]
    errors = [intervals[s].half_width or 0.0 for s in labels]
    ax.bar(range(len(labels)), means, yerr=errors, capsize=6, color="C0", alpha=0.8,
           error_kw={"elinewidth": 1.5})
    ax.set_xticks(range(len(labels)), [f"{s}\nn={intervals[s].n}" for s in labels],
                  rotation=30 if len(labels) > 6 else 0, fontsize=8 if len(labels) > 6 else 10)
    ax.axhline(0.0, color="black", linewidth=0.6)
    ax.set_ylabel(f"mean {_RETURN}\n± {level:.0%} Student-t interval")
    ax.set_title(title or _labels(results), fontsize=9)
    return fig


def plot_returns(results, bins=30, title=None):
    """The returns of each solver (and sweep point) as a histogram, one row each on one
    x axis."""
    entries = returns_by_entry(results)
    labels = list(entries)
    fig = Figure(figsize=(6.4, 0.6 + 1.4 * len(labels)), layout="constrained")
    axes = fig.subplots(len(labels), 1, sharex=True, squeeze=False)[:, 0]
    every = [v for values in entries.values() for v in values]
    low, high = min(every), max(every)
    edges = [low + (high - low) * i / bins for i in range(bins + 1)] if high > low else bins
    for index, (ax, solver) in enumerate(zip(axes, labels)):
        values = entries[solver]
        ax.hist(values, bins=edges, color=f"C{index}", alpha=0.85)
        ax.axvline(mean_interval(values).mean, color="black", linestyle="--", linewidth=1)
        ax.set_ylabel(f"{solver}\nruns", fontsize=9)
    axes[-1].set_xlabel(f"{_RETURN} (dashed: mean)")
    axes[0].set_title(title or f"return distribution, {_labels(results)}", fontsize=9)
    return fig


def _sweep_value(path, run, key):
    sweep = run.get("sweep") or {}
    if key is None:
        if len(sweep) != 1:
            raise ValueError(f"{path}: the runs of point {run.get('point')!r} vary "
                             f"{sorted(sweep) or 'no key'}; choose the x axis with --key")
        return next(iter(sweep.values()))
    return sweep.get(key)


def sweep_curves(results, key=None, level=0.95, reference=("labecop",)):
    """{solver: [(x, MeanInterval), ...] sorted by x} for the swept solvers and
    {solver: MeanInterval} for the reference solvers (all their runs pooled)."""
    path = ", ".join(results.paths)
    grouped, reference_runs = {}, {}
    for run in results.finished():
        if run["solver"] in reference:
            reference_runs.setdefault(run["solver"], {}).setdefault(run["run"], run)
            continue
        x = _sweep_value(path, run, key)
        grouped.setdefault(run["solver"], {}).setdefault(x, []).append(run["discounted_return"])
    curves = {solver: sorted(((x, mean_interval(v, level)) for x, v in points.items()),
                             key=lambda item: item[0])
              for solver, points in grouped.items()}
    references = {solver: mean_interval([r["discounted_return"] for r in runs.values()], level)
                  for solver, runs in reference_runs.items()}
    return curves, references


def plot_sweep(results, key=None, level=0.95, reference=("labecop",), log_x=True, title=None,
               x_label="discretisation granularity (grid width / distance threshold)"):
    """A curve of the mean per swept solver over the sweep values with its t-interval band;
    each reference solver (one that needs no discretisation) is a horizontal line and band.
    A reference solver that ran at several points counts each run index once."""
    curves, references = sweep_curves(results, key, level, reference)
    fig = Figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.add_subplot()
    for index, (solver, points) in enumerate(curves.items()):
        xs = [x for x, _ in points]
        ax.plot(xs, [m.mean for _, m in points], marker="o", color=f"C{index}",
                label=f"{solver} (n={min(m.n for _, m in points)} per point)")
        if all(m.half_width is not None for _, m in points):
            ax.fill_between(xs, [m.low for _, m in points], [m.high for _, m in points],
                            color=f"C{index}", alpha=0.2, linewidth=0)
    for offset, (solver, m) in enumerate(references.items()):
        color = f"C{len(curves) + offset}"
        ax.axhline(m.mean, color=color, linestyle="--", label=f"{solver} (reference, n={m.n})")
        if m.half_width is not None:
            ax.axhspan(m.low, m.high, color=color, alpha=0.15, linewidth=0)
    xs = sorted({x for points in curves.values() for x, _ in points})
    if all(isinstance(x, (int, float)) for x in xs):
        if log_x and all(x > 0 for x in xs):
            ax.set_xscale("log")
        ax.set_xticks(xs, [f"{x:g}" for x in xs])
        ax.minorticks_off()
    ax.set_xlabel(x_label)
    ax.set_ylabel(f"mean {_RETURN}\n± {level:.0%} Student-t band")
    ax.set_title(title or f"discretisation sweep, {_labels(results)}", fontsize=9)
    ax.legend(fontsize=8)
    return fig
