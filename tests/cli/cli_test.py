#!/usr/bin/env python3
"""labecop-cli end to end: `cli_test.py PATH/TO/labecop-cli CASE` (one ctest entry per case)."""
import json
import os
import subprocess
import sys
import tempfile

CLI = sys.argv[1]
CASE = sys.argv[2]
TMP = tempfile.mkdtemp(prefix="labecop_cli_")

TINY = """\
[model]
scenario = "light_dark_1d"

[[solver]]
name = "labecop"
c = 20.0

[planning]
time_s = 0
episodes = 20
particles = 200

[experiment]
runs = 3
seed = 5
threads = 2
max_steps = 8
"""

BAD = """\
[model]
scenario = "light_dark_1d"
[[solver]]
name = "labecop"
cc = 20.0
[planning]
episodes = "many"
"""


def write(name, text):
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def run(*args, expect):
    p = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=120)
    if p.returncode != expect:
        sys.exit(f"labecop-cli {' '.join(args)}: exit {p.returncode}, expected {expect}\n"
                 f"stdout:\n{p.stdout}\nstderr:\n{p.stderr}")
    return p


def require(cond, what, p=None):
    if not cond:
        extra = f"\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}" if p else ""
        sys.exit(f"failed: {what}{extra}")


def case_check_bad():
    bad = write("bad.toml", BAD)
    p = run("check", bad, expect=1)
    require(f"{bad}:5:1: error: unknown key 'cc'" in p.stderr, "unknown key cites file:5:1", p)
    require("did you mean 'c'?" in p.stderr, "did-you-mean suggestion", p)
    require(f"{bad}:7:12: error: 'episodes' in [planning] must be an integer" in p.stderr,
            "wrong type cites file:7:12", p)
    require("    cc = 20.0\n    ^\n" in p.stderr, "source excerpt with a caret", p)
    require(p.stdout == "", "nothing on stdout", p)
    # run refuses the same file with the same messages, exit 1
    p = run(bad, "--format", "json", expect=1)
    require(f"{bad}:5:1: error:" in p.stderr and p.stdout == "", "run reports the error", p)
    # an override error cites --set
    tiny = write("tiny.toml", TINY)
    p = run("check", tiny, "--set", "solver.labecop.c=-2", expect=1)
    require("--set solver.labecop.c=-2: error: 'c' = -2" in p.stderr, "override error cites --set", p)
    p = run("check", os.path.join(TMP, "missing.toml"), expect=1)
    require("missing.toml" in p.stderr, "missing file named", p)


def case_check_effective():
    tiny = write("tiny.toml", TINY)
    p = run("check", tiny, expect=0)
    require("ok" in p.stderr, "check says ok", p)
    p = run("check", tiny, "--print-effective", "--runs", "7", expect=0)
    require("[[solver]]\nname = \"labecop\"\nlabel = \"labecop\"\n" in p.stdout, "solver section", p)
    require("runs = 7\n" in p.stdout and "max_steps = 8\n" in p.stdout, "overrides applied", p)
    require("backup = " in p.stdout, "solver defaults filled in", p)
    again = write("effective.toml", p.stdout)
    p2 = run("check", again, "--print-effective", expect=0)
    strip = lambda s: "\n".join(l for l in s.splitlines() if not l.startswith("# from "))
    require(strip(p2.stdout) == strip(p.stdout), "the effective configuration round-trips", p2)


def case_usage():
    for args in (["--bogus"], ["run"], ["run", "x.toml", "--runs", "many"], ["frobnicate"],
                 ["run", "x.toml", "--format", "xml"], ["check", "x.toml", "--set", "noequals"], []):
        p = run(*args, expect=2)
        require("usage: labecop-cli" in p.stderr, f"usage text for {args}", p)
    p = run("--help", expect=0)
    require("--set KEY=VALUE" in p.stdout and "--resume" in p.stdout, "help lists options", p)
    p = run("--version", expect=0)
    require(p.stdout.startswith("labecop-cli 0."), "version line", p)


def case_usage_numbers():
    # Numbers on the command line are checked for their type's range, not wrapped or clamped.
    tiny = write("tiny.toml", TINY)
    for flag, value, says in (("--runs", "99999999999999999999", "--runs is at most 9223372036854775807"),
                              ("--runs", "-1", "--runs needs a whole number of 0 or more"),
                              ("--seed", "-1", "--seed needs a whole number of 0 or more"),
                              ("--seed", "18446744073709551616", "--seed is at most 18446744073709551615"),
                              ("--threads", "1.5", "--threads needs a whole number"),
                              ("--episodes", "0x10", "--episodes needs a whole number"),
                              ("--time", "nan", "--time needs a number of seconds"),
                              ("--time", "1e999", "--time needs a number of seconds")):
        p = run("check", tiny, flag, value, expect=2)
        require(f"labecop-cli: {says}, got '{value}'" in p.stderr and "usage: labecop-cli" in p.stderr,
                f"{flag} {value} is a usage error", p)
    p = run("check", tiny, "--print-effective", "--runs=010", expect=0)
    require("runs = 10\n" in p.stdout, "a leading zero is decimal, not octal", p)


def case_table_non_ascii():
    # Columns are padded by display width, so a non-ASCII label keeps the table aligned.
    two = write("alpha.toml", TINY.replace('c = 20.0\n', 'c = 20.0\nlabel = "labecop-α"\n\n[[solver]]\n'
                                           'name = "labecop"\nlabel = "b"\nc = 5.0\n'))
    p = run(two, "--format", "table", expect=0)
    lines = p.stdout.splitlines()
    require(lines[0].startswith("model light_dark_1d"), "model line", p)
    table = lines[1:]
    require(len(table) == 3 and table[1].startswith("labecop-α  ") and table[2].startswith("b  "),
            "header and one row per solver", p)
    require(len({len(line) for line in table}) == 1, "every line equally wide in characters", p)
    runs_end = {line.index("runs") + 4 for line in table[:1]} | {line.index(" 3 ") + 2 for line in table[1:]}
    require(len(runs_end) == 1, "the runs column lines up", p)


def case_list():
    p = run("list", expect=0)
    require("light_dark_1d" in p.stdout and "labecop" in p.stdout, "names listed", p)
    require("sigma_min" in p.stdout, "scenario parameters listed", p)
    p = run("list", "--format", "json", expect=0)
    j = json.loads(p.stdout)
    names = [s["name"] for s in j["solvers"]]
    require("labecop" in names, "labecop in the JSON listing", p)
    ld = [s for s in j["scenarios"] if s["name"] == "light_dark_1d"][0]
    clamp = [q for q in ld["params"] if q["name"] == "clamp"][0]
    require(clamp["type"] == "integer" and clamp["default"] == 60 and clamp["min"] == 1,
            "parameter entries carry type, default and bounds", p)


def case_run_json():
    tiny = write("tiny.toml", TINY)
    p = run(tiny, "--format", "json", "--quiet", expect=0)  # the default subcommand is run
    j = json.loads(p.stdout)
    require(j["model"] == "light_dark_1d" and j["runs"] == 3 and j["seed"] == 5, "header", p)
    r = j["results"][0]
    for key in ("solver", "runs", "mean", "ci95", "std", "mean_steps", "mean_episodes_per_step",
                "mean_plan_time_s", "params"):
        require(key in r, f"result has {key}", p)
    require(r["solver"] == "labecop" and r["runs"] == 3, "3 runs of labecop", p)
    require(r["mean_episodes_per_step"] == 20.0, "20 episodes per step", p)
    require(r["params"] == {"c": 20.0}, "given params", p)
    require(p.stderr == "", "no progress when stderr is not a terminal", p)
    # Results do not depend on the thread count.
    p1 = run(tiny, "--format", "json", "--threads", "1", expect=0)
    require(json.loads(p1.stdout)["results"][0]["mean"] == r["mean"], "same mean with 1 thread", p1)
    # --format csv and table
    p = run(tiny, "--format", "csv", expect=0)
    lines = p.stdout.strip().splitlines()
    require(lines[0].startswith("point,solver,solver_name,runs,failed,mean,ci95"), "csv header", p)
    require(lines[1].startswith(",labecop,labecop,3,0,"), "csv row", p)
    # Labels with a comma, a quote or a line break stay one quoted field.
    odd = write("odd.toml", TINY.replace('c = 20.0\n', 'c = 20.0\nlabel = "a,\\"b\\"\\r"\n'))
    p = run(odd, "--format", "csv", "--runs", "1", expect=0)
    require(p.stdout.splitlines()[1].startswith(',"a,""b"" ",labecop,1,0,'), "csv quoting", p)
    p = run(tiny, "--format", "table", expect=0)
    require("mean ± 95% CI" in p.stdout and "labecop" in p.stdout, "table", p)


def case_run_out_resume():
    tiny = write("tiny.toml", TINY)
    out = os.path.join(TMP, "res", "runs.jsonl")
    p = run(tiny, "--format", "json", "--out", out, "--runs", "2", expect=0)
    first = json.loads(p.stdout)
    with open(out) as f:
        records = [json.loads(l) for l in f]
    require(records[0]["type"] == "meta" and "effective_config" in records[0], "meta first")
    require(records[0]["command_line"].endswith(f"--out {out} --runs 2"), "command line recorded")
    runs = [r for r in records if r["type"] == "run"]
    require(len(runs) == 2 and all(isinstance(r["seed"], str) for r in runs), "2 run records")
    require(records[-1]["type"] == "summary", "summary last")
    p = run(tiny, "--format", "json", "--out", out, "--resume", expect=0)
    with open(out) as f:
        records = [json.loads(l) for l in f]
    runs = [r for r in records if r["type"] == "run"]
    require(sorted(r["run"] for r in runs) == [0, 1, 2], "resume added only run 2", p)
    fresh = json.loads(run(tiny, "--format", "json", expect=0).stdout)
    require(json.loads(p.stdout)["results"][0]["mean"] == fresh["results"][0]["mean"],
            "the resumed summary equals an uninterrupted run", p)
    # A different configuration may not resume into this file.
    p = run(tiny, "--out", out, "--resume", "--seed", "6", expect=1)
    require("different configuration" in p.stderr, "fingerprint mismatch reported", p)
    # CSV output
    csv = os.path.join(TMP, "runs.csv")
    run(tiny, "--out", csv, "--format", "json", expect=0)
    with open(csv) as f:
        lines = f.read().splitlines()
    require(lines[0].startswith("# meta {"), "csv meta comment")
    require(lines[1].startswith("point,solver,solver_name,run,seed,discounted_return"), "csv header")
    require(len([l for l in lines if not l.startswith("#")]) == 4, "header + 3 rows")


def case_resume_untrusted():
    # The killed writer: the summary never written, the last run record
    # complete but without its newline. Resuming runs that run again and the
    # file ends with every run once, as many as the summary counts.
    tiny = write("tiny.toml", TINY.replace("seed = 5", "seed = 7"))
    for ext in ("jsonl", "csv"):
        out = os.path.join(TMP, "killed." + ext)
        run(tiny, "--out", out, expect=0)
        with open(out) as f:
            lines = f.read().splitlines()
        with open(out, "w") as f:
            f.write("\n".join(lines[:-1]))  # no summary, no final newline
        p = run(tiny, "--format", "json", "--out", out, "--resume", expect=0)
        require(json.loads(p.stdout)["results"][0]["runs"] == 3, f"{ext}: the summary counts 3", p)
        with open(out) as f:
            lines = f.read().splitlines()
        rows = [l for l in lines if '"type":"run"' in l] if ext == "jsonl" else \
            [l for l in lines if not l.startswith("#")][1:]
        require(len(rows) == 3, f"{ext}: 3 run records, got {len(rows)}", p)
    # Run records without their meta record are refused, whatever the
    # configuration resuming them.
    out = os.path.join(TMP, "no_meta.jsonl")
    run(tiny, "--out", out, expect=0)
    with open(out) as f:
        kept = [l for l in f if '"type":"meta"' not in l]
    with open(out, "w") as f:
        f.writelines(kept)
    p = run(tiny, "--out", out, "--resume", "--seed", "999", "--set", "solver.labecop.c=1",
            expect=1)
    require(f"--resume: '{out}' line 1: a run record with no meta record before it: cannot tell "
            "which configuration wrote it; use a new --out file or delete this one" in p.stderr,
            "no meta record: refused", p)
    with open(out) as f:
        require(f.readlines() == kept, "the refused file is left as it was")


def case_run_solver_select():
    two = write("two.toml", TINY.replace('c = 20.0\n', 'c = 20.0\nlabel = "a"\n\n[[solver]]\n'
                                         'name = "labecop"\nlabel = "b"\nc = 5.0\n'))
    p = run(two, "--format", "json", "--solver", "b", expect=0)
    res = json.loads(p.stdout)["results"]
    require([r["solver"] for r in res] == ["b"], "only b ran", p)
    p = run(two, "--format", "json", "--solver", "zz", expect=1)
    require("--solver zz" in p.stderr, "unknown solver label reported", p)


def case_shipped_files():
    # Every experiment file the project ships must load, build its model and
    # create each of its solvers.
    scenarios = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scenarios")
    files = sorted(f for f in os.listdir(scenarios) if f.endswith(".toml"))
    require(len(files) >= 7, f"the shipped experiment files are found ({files})")
    for f in files:
        run("check", os.path.join(scenarios, f), expect=0)


CASES = {name[5:]: fn for name, fn in globals().items() if name.startswith("case_")}
if CASE not in CASES:
    sys.exit(f"unknown case {CASE}; cases: {', '.join(CASES)}")
CASES[CASE]()
print(f"cli {CASE}: ok")
