#!/usr/bin/env python3
"""Shards, merged result files and paired comparisons through labecop-cli:
`cli_shards_test.py PATH/TO/labecop-cli SOURCE_DIR CASE` (one ctest entry per case)."""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

CLI, SOURCE, CASE = sys.argv[1:4]
TMP = tempfile.mkdtemp(prefix="labecop_shards_")

# Two solver entries on two sweep points, an episode budget (no wall clock):
# every number but the plan times is reproducible.
SWEEP = """\
[model]
scenario = "light_dark_1d"

[[solver]]
name = "labecop"
label = "a"
c = 20.0

[[solver]]
name = "labecop"
label = "b"
c = 5.0

[planning]
time_s = 0
episodes = 20
particles = 200

[experiment]
runs = 7
seed = 5
threads = 2
max_steps = 8

[[sweep]]
key = "solver.a.c"
values = [10.0, 20.0]
"""

TIMING = ("mean_plan_time_s",)  # wall-clock measurements: differ between any two sessions


def write(name, text):
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def run(*args, expect, env=None):
    p = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=120, env=env)
    if p.returncode != expect:
        sys.exit(f"labecop-cli {' '.join(args)}: exit {p.returncode}, expected {expect}\n"
                 f"stdout:\n{p.stdout}\nstderr:\n{p.stderr}")
    return p


def require(cond, what, p=None):
    if not cond:
        extra = f"\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}" if p else ""
        sys.exit(f"FAILED: {what}{extra}")


def records(path, kind="run"):
    with open(path) as f:
        return [r for r in map(json.loads, f) if r["type"] == kind]


def without_timing(summary):
    for row in summary["results"]:
        for key in TIMING:
            row.pop(key)
    return summary


def runs_by_key(rows):
    out = {}
    for r in rows:
        r = {k: v for k, v in r.items() if k not in TIMING}
        out[(r["point"], r["solver"], r["run"])] = r
    return out


def unsharded(toml):
    """run's JSON summary and its result file for the whole experiment."""
    full = os.path.join(TMP, "full.jsonl")
    whole = json.loads(run(toml, "--format", "json", "--out", full, "-q", expect=0).stdout)
    return whole, full


def require_union_is_unsharded(merged, whole, outdir, shards, full):
    """The merged summary and the shards' records are the unsharded run's
    (all but plan times), each run in exactly one shard."""
    require(without_timing(merged) == without_timing(json.loads(json.dumps(whole))),
            "the merged summary equals the unsharded one (all but plan times)")
    per_shard = [runs_by_key(records(os.path.join(outdir, f"shard-{k}.jsonl")))
                 for k in range(1, shards + 1)]
    total = len(runs_by_key(records(full)))
    require(sum(map(len, per_shard)) == total and len(set().union(*per_shard)) == total,
            f"{shards} disjoint shards of {total} runs")
    merged_runs = {}
    for rows in per_shard:
        merged_runs.update(rows)
    require(merged_runs == runs_by_key(records(full)), "per-run records equal the unsharded ones")


def case_parallel_recipe():
    # The recipe of docs/cluster.md, as a user runs it: 4 shards under GNU
    # parallel, then summarize. Debian's `parallel` is in scripts/setup.sh, so
    # a machine without it fails here instead of skipping.
    require(shutil.which("parallel") is not None,
            "GNU parallel is not installed (Debian package 'parallel', see scripts/setup.sh)")
    toml = write("sweep.toml", SWEEP)
    whole, full = unsharded(toml)
    outdir = os.path.join(TMP, "shards")
    env = dict(os.environ, LABECOP_CLI=CLI, JOBS="2")
    script = os.path.join(SOURCE, "scripts", "cluster", "parallel_shards.sh")
    p = subprocess.run(["bash", script, toml, "4", outdir, "--threads", "1"], env=env,
                       capture_output=True, text=True, timeout=300)
    require(p.returncode == 0, f"parallel_shards.sh exit {p.returncode}", p)
    with open(os.path.join(outdir, "summary.json")) as f:
        merged = json.load(f)
    require_union_is_unsharded(merged, whole, outdir, 4, full)
    # summarize of the unsharded file prints what run printed.
    again = json.loads(run("summarize", full, "--format", "json", expect=0).stdout)
    require(again == whole, "summarize(full file) == run's JSON, plan times included")
    csv_run = run(toml, "--format", "csv", "--out", "", "-q", expect=0).stdout.splitlines()
    csv_sum = run("summarize", full, "--format", "csv", expect=0).stdout.splitlines()
    require(csv_sum[0] == csv_run[0] and len(csv_sum) == 5, "the same CSV header and 4 rows")
    table = run("summarize", *[os.path.join(outdir, f"shard-{k}.jsonl") for k in range(1, 5)],
                "--format", "table", expect=0).stdout
    require("mean ± 95% CI" in table and "se" in table, "the table", None)


def case_share_options():
    toml = write("sweep.toml", SWEEP)
    out = os.path.join(TMP, "part.jsonl")
    p = run(toml, "--format", "json", "--out", out, "--run-range", "2:5", "--point", "1", "-q",
            expect=0)
    keys = sorted((r["point"], r["run"]) for r in records(out))
    require(keys == [("solver.a.c=20.0", i) for i in (2, 2, 3, 3, 4, 4)],
            f"runs 2-4 of point 1 only: {keys}", p)
    require([r["point"] for r in json.loads(p.stdout)["results"]] == ["solver.a.c=20.0"] * 2,
            "the summary has only the chosen point", p)
    require(records(out, "meta")[0]["share"]["run_from"] == 2, "the meta record says the share")
    by_label = run(toml, "--format", "json", "--out", "", "--run-range", "2:5", "--point",
                   "solver.a.c=20.0", "-q", expect=0)
    require(without_timing(json.loads(by_label.stdout)) == without_timing(json.loads(p.stdout)),
            "a point by label or by index")
    p = run(toml, "--shard", "0/4", expect=2)
    require("--shard needs K/N with 1 <= K <= N" in p.stderr, "shard 0 refused", p)
    p = run(toml, "--run-range", "5:5", expect=2)
    require("--run-range needs A:B with A < B" in p.stderr, "empty range refused", p)
    p = run(toml, "--point", "9", "--out", "", expect=1)
    require("--point 9: the experiment has no such sweep point" in p.stderr, "bad point", p)
    # check runs nothing: the options of a share or a comparison are refused.
    for option in (["--shard", "2/3"], ["--run-range", "1:3"], ["--point", "0"], ["--paired"]):
        p = run("check", toml, *option, expect=2)
        require(p.stderr == f"labecop-cli check: {option[0]} applies to 'run' (and --paired to "
                "'summarize'); check validates the whole file and runs nothing\n",
                f"check refuses {option[0]}", p)
    run("check", toml, "--shard", "1/1", expect=0)


def case_summarize_checks():
    toml = write("sweep.toml", SWEEP)
    one = os.path.join(TMP, "one.jsonl")
    other = os.path.join(TMP, "other.jsonl")
    run(toml, "--out", one, "--runs", "3", "--format", "json", expect=0)
    run(toml, "--out", other, "--runs", "3", "--seed", "6", "--format", "json", expect=0)
    p = run("summarize", one, other, expect=1)
    require(f"'{other}' was written by a different configuration than '{one}'" in p.stderr,
            "a file of another configuration is refused, naming both", p)
    single = json.loads(run("summarize", one, "--format", "json", expect=0).stdout)
    twice = run("summarize", one, one, "--format", "json", expect=0)
    require(json.loads(twice.stdout) == single, "duplicate run records count once", twice)
    require(twice.stderr == "", "no warning for files of one host", twice)
    # A file from another machine: warned about, still merged.
    moved = os.path.join(TMP, "moved.jsonl")
    with open(one) as f, open(moved, "w") as g:
        for line in f:
            r = json.loads(line)
            if r["type"] == "meta":
                r["host"], r["cpus"] = "elsewhere", r["cpus"] + 1
            g.write(json.dumps(r) + "\n")
    p = run("summarize", one, moved, "--format", "json", expect=0)
    require("different hosts" in p.stderr and "different CPU counts" in p.stderr, "warned", p)
    p = run("summarize", os.path.join(TMP, "missing.jsonl"), expect=1)
    require("missing.jsonl" in p.stderr, "a missing file is named", p)


def case_paired_hand_made():
    # A result file whose returns are set by hand: a = 1, 2, 3, 4 and
    # b = 0.5, 2.5, 2, (failed): the paired differences over the common runs
    # 0-2 are 0.5, -0.5, 1.
    toml = write("two.toml", SWEEP.split("[[sweep]]")[0].replace("runs = 7", "runs = 4"))
    path = os.path.join(TMP, "hand.jsonl")
    run(toml, "--out", path, "--format", "json", expect=0)
    returns = {"a": [1.0, 2.0, 3.0, 4.0], "b": [0.5, 2.5, 2.0, None]}
    lines = []
    with open(path) as f:
        for line in f:
            r = json.loads(line)
            if r["type"] == "summary":
                continue
            if r["type"] == "run":
                value = returns[r["solver"]][r["run"]]
                if value is None:
                    r["terminal_reason"], r["error"] = "error", "hand-made failure"
                else:
                    r["discounted_return"] = value
            lines.append(json.dumps(r) + "\n")
    with open(path, "w") as f:
        f.writelines(lines)
    p = run("summarize", path, "--paired", "--format", "json", expect=0)
    j = json.loads(p.stdout)
    t3, t2 = 3.182446305, 4.302652730  # t quantiles 0.975 with 3 and 2 degrees of freedom
    a = j["results"][0]
    std_a = math.sqrt(5.0 / 3.0)
    require(a["runs"] == 4 and a["mean"] == 2.5 and abs(a["std"] - std_a) < 1e-12, "a's row", p)
    require(abs(a["se"] - std_a / 2) < 1e-12 and abs(a["ci95"] - t3 * std_a / 2) < 1e-8,
            "a's interval is Student's t", p)
    require(j["results"][1]["runs"] == 3 and j["results"][1]["failed"] == 1, "b's row", p)
    [pair] = j["paired"]
    std_d = math.sqrt(((0.5 - 1 / 3) ** 2 + (-0.5 - 1 / 3) ** 2 + (1 - 1 / 3) ** 2) / 2)
    require(pair["solver_a"] == "a" and pair["solver_b"] == "b" and pair["runs"] == 3, "pair", p)
    require(abs(pair["mean_difference"] - 1 / 3) < 1e-12, "mean difference 1/3", p)
    require(abs(pair["std"] - std_d) < 1e-12 and abs(pair["se"] - std_d / math.sqrt(3)) < 1e-12,
            "std and se of the differences", p)
    require(abs(pair["ci95"] - t2 * std_d / math.sqrt(3)) < 1e-8, "t interval with 2 dof", p)
    csv = run("summarize", path, "--paired", "--format", "csv", expect=0).stdout.split("\n\n")
    require(len(csv) == 2 and csv[1].startswith("point,solver_a,solver_b,runs,mean_difference,"
                                                "ci95,std,se\n,a,b,3,"), "paired CSV block")
    table = run("summarize", path, "--paired", "--format", "table", expect=0).stdout
    require("a - b" in table and "0.333 ± " in table, "paired table")
    # run --paired: the same member on a real run.
    p = run(toml, "--paired", "--format", "json", "--out", "", expect=0)
    require(len(json.loads(p.stdout)["paired"]) == 1, "run --paired", p)



def case_summarize_no_runs():
    # Every run of b failed: its table row says "no runs" with a note under
    # the table; JSON and CSV keep their fields, with null / empty numbers
    # (docs/results.md "Intervals").
    toml = write("two.toml", SWEEP.split("[[sweep]]")[0].replace("runs = 7", "runs = 4"))
    path = os.path.join(TMP, "no_runs.jsonl")
    run(toml, "--out", path, "--format", "json", expect=0)
    lines = []
    with open(path) as f:
        for line in f:
            r = json.loads(line)
            if r["type"] == "summary":
                continue
            if r["type"] == "run" and r["solver"] == "b":
                r["terminal_reason"], r["error"] = "error", "hand-made failure"
            lines.append(json.dumps(r) + "\n")
    with open(path, "w") as f:
        f.writelines(lines)
    p = run("summarize", path, "--paired", "--format", "table", expect=0)
    table, paired = p.stdout.split("paired differences")
    table = table.splitlines()
    [row_a] = [line for line in table if line.split()[:1] == ["a"]]
    [row_b] = [line for line in table if line.split()[:1] == ["b"]]
    require(" ± " in row_a and "no runs" not in row_a, "a's row has its interval", p)
    require(row_b.split()[:3] == ["b", "0", "4"] and "no runs" in row_b and "±" not in row_b,
            "b's row: 0 runs, 4 failed, no runs", p)
    require('no runs: b has no finished run (4 failed): no mean, interval or steps; the failed '
            'run records\' "error" says why' in table, "the note under the table", p)
    require(not any(line.startswith("no runs: a") for line in table), "no note for a", p)
    require(paired.splitlines()[1:] == ["no pair of solver entries has a common finished run"],
            "the paired table says why it is empty", p)
    j = json.loads(run("summarize", path, "--paired", "--format", "json", expect=0).stdout)
    b = j["results"][1]
    require(b["solver"] == "b" and b["runs"] == 0 and b["failed"] == 4, "b in JSON", p)
    require(all(b[k] is None for k in ("mean", "ci95", "std", "se", "mean_steps")),
            f"b's numbers are null in JSON: {b}")
    require(j["paired"] == [], f"a pair without common runs is left out: {j['paired']}")
    csv = run("summarize", path, "--format", "csv", expect=0).stdout.splitlines()
    require(csv[2].startswith(",b,labecop,0,4,,,,"), f"b in CSV: {csv}")


# The environment Slurm 22.05 gives the tasks of an array (checked on a real
# Slurm, docs/cluster.md "Checking the Slurm recipe on one machine"): each
# task's index, the array's smallest and largest index, its step and its size.
SLURM_ARRAYS = {
    "1-4": dict(ids=[1, 2, 3, 4], min=1, max=4, count=4, step=1),
    "0-3": dict(ids=[0, 1, 2, 3], min=0, max=3, count=4, step=1),
    "1-7:2": dict(ids=[1, 3, 5, 7], min=1, max=7, count=4, step=2),
    "2-14:4": dict(ids=[2, 6, 10, 14], min=2, max=14, count=4, step=4),
    # Lists with gaps: Slurm reports the first range's step.
    "1,3,4": dict(ids=[1, 3, 4], min=1, max=4, count=3, step=1),
    "0-2:2,3,6": dict(ids=[0, 2, 3, 6], min=0, max=6, count=4, step=2),
    "2,4": dict(ids=[2, 4], min=2, max=4, count=2, step=1),
}
SLURM_SCRIPT = os.path.join(SOURCE, "scripts", "cluster", "slurm_array.sh")


def outside_slurm():
    """This process's environment without what Slurm or the user set for the script."""
    return {k: v for k, v in os.environ.items()
            if not k.startswith("SLURM_") and k not in ("LABECOP_SHARDS", "LABECOP_CLI")}


def slurm_task(array, task_id, args, cpus=None, shards=None):
    """slurm_array.sh as Slurm runs it for one task of `sbatch --array=ARRAY`
    (with --export=ALL,LABECOP_SHARDS=shards when shards is given)."""
    a = SLURM_ARRAYS[array]
    env = outside_slurm()
    if shards is not None:
        env["LABECOP_SHARDS"] = str(shards)
    env.update(LABECOP_CLI=CLI, SLURM_ARRAY_JOB_ID="41", SLURM_JOB_ID=str(100 + task_id),
               SLURM_ARRAY_TASK_ID=str(task_id), SLURM_ARRAY_TASK_MIN=str(a["min"]),
               SLURM_ARRAY_TASK_MAX=str(a["max"]), SLURM_ARRAY_TASK_COUNT=str(a["count"]),
               SLURM_ARRAY_TASK_STEP=str(a["step"]))
    if cpus is not None:
        env["SLURM_CPUS_PER_TASK"] = str(cpus)
    return subprocess.run(["bash", SLURM_SCRIPT, *args], env=env, capture_output=True,
                          text=True, timeout=120)


def case_slurm_recipe():
    # The Slurm recipe of docs/cluster.md without Slurm: every task of the
    # array runs the script with the environment Slurm gives it, then
    # summarize merges the shards as the afterok job does.
    toml = write("sweep.toml", SWEEP)
    whole, full = unsharded(toml)
    for array, cpus in (("1-4", 2), ("0-3", None), ("1-7:2", 1), ("2-14:4", 3)):
        outdir = os.path.join(TMP, "slurm-" + array.replace(":", "s"))
        for task_id in SLURM_ARRAYS[array]["ids"]:
            p = slurm_task(array, task_id, [toml, outdir], cpus)
            require(p.returncode == 0 and p.stderr == "",
                    f"--array={array} task {task_id}: exit {p.returncode}", p)
        files = sorted(os.listdir(outdir))
        require(files == [f"shard-{k}.jsonl" for k in range(1, 5)], f"--array={array}: {files}")
        for k in range(1, 5):
            [meta] = records(os.path.join(outdir, f"shard-{k}.jsonl"), "meta")
            require(meta["share"]["shard"] == f"{k}/4", f"--array={array}: shard {k}/4")
            require(meta["threads"] == (cpus or 1), f"--array={array}: threads = CPUs per task")
        merged = json.loads(run("summarize", *[os.path.join(outdir, f) for f in files],
                                "--format", "json", expect=0).stdout)
        require_union_is_unsharded(merged, whole, outdir, 4, full)
    # A requeued task (killed half-way, `scontrol requeue`) continues its
    # shard: cut shard 2 after its first run record and a torn line, run the
    # task again, and the shards are the unsharded run again.
    outdir = os.path.join(TMP, "slurm-1-4")
    path = os.path.join(outdir, "shard-2.jsonl")
    with open(path) as f:
        lines = f.readlines()
    with open(path, "w") as f:
        f.writelines(lines[:2])
        f.write(lines[2][:20])
    p = slurm_task("1-4", 2, [toml, outdir, "--threads", "1"], 2)
    require(p.returncode == 0, "the requeued task", p)
    metas = records(path, "meta")
    require(len(metas) == 2 and metas[1]["resumed"] and metas[1]["threads"] == 1,
            "the requeued task resumed its file (options after OUTDIR reach the CLI)")
    merged = json.loads(run("summarize", *[os.path.join(outdir, f"shard-{k}.jsonl")
                                           for k in range(1, 5)], "--format", "json",
                            expect=0).stdout)
    require_union_is_unsharded(merged, whole, outdir, 4, full)
    # Shards 2 and 4 lost: --array=2,4 with the shard count runs them again.
    for k in (2, 4):
        os.remove(os.path.join(outdir, f"shard-{k}.jsonl"))
    for task_id in (2, 4):
        p = slurm_task("2,4", task_id, [toml, outdir], 1, shards=4)
        require(p.returncode == 0 and p.stderr == "", f"--array=2,4 task {task_id}", p)
    merged = json.loads(run("summarize", *[os.path.join(outdir, f"shard-{k}.jsonl")
                                           for k in range(1, 5)], "--format", "json",
                            expect=0).stdout)
    require_union_is_unsharded(merged, whole, outdir, 4, full)


def case_slurm_refusals():
    toml = write("sweep.toml", SWEEP)
    env = outside_slurm()
    usage = ("  sbatch --array=1-N scripts/cluster/slurm_array.sh FILE.toml OUTDIR "
             "[labecop-cli run options...]\n")
    # Not an array task (run by hand, or sbatch without --array): the usage.
    p = subprocess.run(["bash", SLURM_SCRIPT, toml, os.path.join(TMP, "x")], env=env,
                       capture_output=True, text=True, timeout=60)
    require(p.returncode == 2 and p.stdout == "", f"no array: exit {p.returncode}", p)
    require(p.stderr.startswith("slurm_array.sh: SLURM_ARRAY_TASK_ID is not set: submit this "
                                "script with sbatch --array\n" + usage), "no array: the usage", p)
    require("--dependency=afterok:JOBID" in p.stderr and "#" not in p.stderr, "the whole usage", p)
    p = slurm_task("1-4", 1, [toml])
    require(p.returncode == 2 and p.stderr.startswith(usage), "one argument: the usage", p)
    # Lists with gaps cannot be numbered into shards: refused before running.
    gap = ("slurm_array.sh: array task {} of an array with indices {} to {}, step {}, {} tasks: "
           "the indices are not one evenly stepped range, so the task's shard cannot be told; "
           "submit with --array=A-B or --array=A-B:S (a % limit is fine), or give the shard "
           "count (--export=ALL,LABECOP_SHARDS=N) to make the indices the shard numbers\n")
    for array, task_id in (("1,3,4", 1), ("1,3,4", 4), ("0-2:2,3,6", 3)):
        a = SLURM_ARRAYS[array]
        outdir = os.path.join(TMP, "gap")
        p = slurm_task(array, task_id, [toml, outdir])
        require(p.returncode == 2 and p.stderr == gap.format(task_id, a["min"], a["max"],
                                                             a["step"], a["count"]),
                f"--array={array} task {task_id} refused", p)
        require(not os.path.exists(outdir), f"--array={array}: nothing written", p)
    p = slurm_task("1-4", 2, [toml, os.path.join(TMP, "x")])
    require(p.returncode == 0, "the same task with a regular array runs", p)
    # With the shard count, an index is a shard number: 1 to N, nothing else.
    for task_id, shards, message in (
            (5, "4", "array task 5: with LABECOP_SHARDS=4 the indices are shard numbers, 1 to 4"),
            (0, "4", "array task 0: with LABECOP_SHARDS=4 the indices are shard numbers, 1 to 4"),
            (1, "four", "LABECOP_SHARDS is 'four', not a number")):
        p = slurm_task("0-3" if task_id == 0 else "1-4", task_id, [toml, os.path.join(TMP, "z")],
                       shards=shards)
        require(p.returncode == 2 and p.stderr == f"slurm_array.sh: {message}\n",
                f"LABECOP_SHARDS={shards}, task {task_id} refused", p)
    env.update(SLURM_ARRAY_TASK_ID="1", SLURM_ARRAY_TASK_MIN="1", SLURM_ARRAY_TASK_COUNT="4")
    p = subprocess.run(["bash", SLURM_SCRIPT, toml, os.path.join(TMP, "y")], env=env,
                       capture_output=True, text=True, timeout=60)
    require(p.returncode == 2 and p.stderr == "slurm_array.sh: SLURM_ARRAY_TASK_MAX is not set: "
            "the script needs the environment of an sbatch --array task\n", "no MAX", p)


CASES = {name[5:]: fn for name, fn in globals().items() if name.startswith("case_")}
if CASE not in CASES:
    sys.exit(f"unknown case {CASE}; cases: {', '.join(CASES)}")
CASES[CASE]()
shutil.rmtree(TMP, ignore_errors=True)
