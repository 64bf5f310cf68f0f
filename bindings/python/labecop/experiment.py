"""run_experiment: an experiment file (docs/toml-reference.md) to a list of per-run records."""
import csv
import ctypes
import json
import os
import tempfile
import traceback

from . import _library as L
from .errors import CancelledError, RunFailedError, check, last_error, read_text


class ExperimentResult(list):
    """The per-run records (dicts, the result file's "run" lines, resumed runs included) as a
    list, with .summary (the `--format json` object), .meta (the file's meta record) and
    .stats (new_runs, resumed_runs, failed_runs, cancelled, threads)."""

    def __init__(self, runs, summary, meta, stats):
        super().__init__(runs)
        self.summary = summary
        self.meta = meta
        self.stats = stats


def _read_records(path):
    if path.endswith(".jsonl"):
        with open(path, encoding="utf-8") as f:
            records = [json.loads(line) for line in f if line.strip()]
        meta = next((r for r in records if r.get("type") == "meta"), None)
        return [r for r in records if r.get("type") == "run"], meta
    # CSV: "# meta {json}" and "# summary {json}" comment lines; the run values stay text.
    with open(path, encoding="utf-8", newline="") as f:
        lines = f.read().splitlines()
    meta = next((json.loads(line[len("# meta "):]) for line in lines
                 if line.startswith("# meta ")), None)
    return list(csv.DictReader(line for line in lines if not line.startswith("#"))), meta


def _open(path_or_text):
    handle = ctypes.c_void_p()
    if "\n" in path_or_text:
        check(L.lib.lbc_experiment_open_text(ctypes.byref(handle), path_or_text.encode(), None))
    else:
        check(L.lib.lbc_experiment_open(ctypes.byref(handle), os.fsencode(path_or_text)))
    return handle.value


def _progress_trampoline(progress, errors):
    def call(p, _payload):
        try:
            v = p.contents
            stop = progress({"done": v.done, "total": v.total, "failed": v.failed,
                             "elapsed_s": v.elapsed_s, "eta_s": v.eta_s,
                             "solver": (v.solver or b"").decode(),
                             "point": (v.point or b"").decode(),
                             "running_mean": v.running_mean, "solver_runs": v.solver_runs})
            return 1 if stop else 0
        except BaseException:  # never into C; cancel, and re-raise after the run
            errors.append(traceback.format_exc())
            return 1
    return L.PROGRESS_FN(call)


def _apply_options(handle, set, threads, runs, seed, episodes, time_s, max_steps, solvers,
                   models):
    for item in set:
        check(L.lib.lbc_experiment_set(handle, item.encode()))
    for setter, value in ((L.lib.lbc_experiment_set_threads, threads),
                          (L.lib.lbc_experiment_set_runs, runs),
                          (L.lib.lbc_experiment_set_seed, seed),
                          (L.lib.lbc_experiment_set_episodes, episodes),
                          (L.lib.lbc_experiment_set_time, time_s),
                          (L.lib.lbc_experiment_set_max_steps, max_steps)):
        if value is not None:
            check(setter(handle, value))
    for label in solvers or ():
        check(L.lib.lbc_experiment_select_solver(handle, label.encode()))
    if models:
        if not L.has("lbc_experiment_bind_model"):
            raise NotImplementedError("labecop.run_experiment: models= needs "
                                      "lbc_experiment_bind_model (a newer library)")
        bind = L.declare("lbc_experiment_bind_model", ctypes.c_int,
                         [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_void_p])
        for name, model in models.items():
            check(bind(handle, name.encode(), model.handle))


def run_experiment(path_or_text, set=(), out=None, threads=None, runs=None, seed=None,
                   episodes=None, time_s=None, max_steps=None, solvers=None, models=None,
                   resume=False, progress=None):
    """Runs an experiment file (a path, or TOML text when it has a line break) and returns its
    ExperimentResult. set: overrides "KEY=VALUE" as labecop-cli's --set; out: the result
    file to keep (.jsonl or .csv; None: a temporary one); threads, runs, seed, episodes,
    time_s, max_steps: as the CLI's options; solvers: labels to run; models: {"NAME": Model}
    for [model] host = "NAME"; progress(dict) after each run, a true return cancels.
    Raises RunFailedError or CancelledError with .result when runs failed or were stopped."""
    handle = _open(path_or_text)
    temporary = None
    try:
        _apply_options(handle, set, threads, runs, seed, episodes, time_s, max_steps, solvers,
                       models)
        if out is None:
            fd, temporary = tempfile.mkstemp(prefix="labecop_", suffix=".jsonl")
            os.close(fd)
            os.unlink(temporary)  # the library creates it
        output = os.fspath(out) if out is not None else temporary
        check(L.lib.lbc_experiment_set_output(handle, output.encode()))
        check(L.lib.lbc_experiment_set_resume(handle, 1 if resume else 0))
        errors = []
        callback = _progress_trampoline(progress, errors) if progress else L.PROGRESS_FN()
        status = L.lib.lbc_experiment_run(handle, callback, None)
        failure = last_error(status) if status != 0 else None
        if errors:
            raise RuntimeError("labecop.run_experiment: the progress callback raised\n" +
                               errors[0])
        if failure is not None and not isinstance(failure, (RunFailedError, CancelledError)):
            raise failure
        result = _collect(handle, output)
        if failure is not None:
            failure.result = result
            raise failure
        return result
    finally:
        L.lib.lbc_experiment_free(handle)
        if temporary and os.path.exists(temporary):
            os.unlink(temporary)


def _collect(handle, output):
    summary = json.loads(read_text(
        lambda b, c, n: L.lib.lbc_experiment_summary_json(handle, b, c, n)))
    stats = L.init(L.RunStats, L.lib.lbc_run_stats_init)
    check(L.lib.lbc_experiment_run_stats(handle, ctypes.byref(stats)))
    runs, meta = _read_records(output)
    return ExperimentResult(runs, summary, meta,
                            {"new_runs": stats.new_runs, "resumed_runs": stats.resumed_runs,
                             "failed_runs": stats.failed_runs,
                             "cancelled": bool(stats.cancelled), "threads": stats.threads})


def check_experiment(path_or_text, set=(), models=None):
    """Validates an experiment file; returns its effective configuration (TOML text) or
    raises ConfigError whose message lists every problem."""
    handle = _open(path_or_text)
    try:
        _apply_options(handle, set, None, None, None, None, None, None, None, models)
        check(L.lib.lbc_experiment_check(handle, None))
        return read_text(lambda b, c, n: L.lib.lbc_experiment_effective_config(handle, b, c, n))
    finally:
        L.lib.lbc_experiment_free(handle)
