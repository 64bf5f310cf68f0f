#!/usr/bin/env python3
"""labecop-cli with Lua models: `cli_lua_test.py CLI SOURCE_DIR CASE` (one ctest entry per case)."""
import atexit
import json
import os
import shutil
import subprocess
import sys
import tempfile

CLI, SOURCE, CASE = sys.argv[1], sys.argv[2], sys.argv[3]
TMP = tempfile.mkdtemp(prefix="labecop_cli_lua_")
atexit.register(shutil.rmtree, TMP, True)
EXAMPLES = os.path.join(SOURCE, "lua", "examples")

EXPERIMENT = """\
[model]
{model}

[[solver]]
name = "labecop"
c = 20.0

[planning]
time_s = 0
episodes = 60
particles = 200

[experiment]
runs = 4
seed = 3
threads = 2
max_steps = 25
"""

BROKEN_STEP = """\
local M = { state_dim = 1, obs_dim = 1, actions = { 'a', 'b' }, discount = 0.9 }
function M.initial_state(rng) return 0 end
function M.step(s, a, rng)
  return s[1] + undefined_value.x, 0, -1, false
end
function M.obs_log_density(s, a, o) return 0 end
return M
"""

LATE_FAILURE = BROKEN_STEP.replace("return s[1] + undefined_value.x, 0, -1, false",
                                   "if s[1] >= 2 then error('broken at two') end\n"
                                   "  return s[1] + 1, 0, -1, false")


def write(name, text):
    path = os.path.join(TMP, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def run(*args, expect):
    p = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=300)
    if p.returncode != expect:
        sys.exit(f"labecop-cli {' '.join(args)}: exit {p.returncode}, expected {expect}\n"
                 f"stdout:\n{p.stdout}\nstderr:\n{p.stderr}")
    return p


def require(cond, what, p=None):
    if not cond:
        extra = f"\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}" if p else ""
        sys.exit(f"failed: {what}{extra}")


def case_lua_check():
    for name in ("light_dark_1d.toml", "light_dark_2d.toml"):
        p = run("check", os.path.join(EXAMPLES, name), expect=0)
        require("ok" in p.stderr, f"{name} checks ok", p)
    # check calls step, so an error that only shows when step runs is found.
    write("broken.lua", BROKEN_STEP)
    toml = write("broken.toml", EXPERIMENT.format(model='script = "broken.lua"'))
    p = run("check", toml, expect=1)
    require("broken.lua:4: attempt to index a nil value (global 'undefined_value')" in p.stderr,
            "the script's line and message", p)
    require("model function 'step'" in p.stderr, "the function", p)
    # A sandbox escape at the top level, and a missing script.
    write("escape.lua", "os.execute('true')\n" + BROKEN_STEP)
    toml = write("escape.toml", EXPERIMENT.format(model='script = "escape.lua"'))
    p = run("check", toml, expect=1)
    require("escape.lua:1: 'os.execute' is not available in the labecop Lua sandbox" in p.stderr,
            "escape refused at its line", p)
    toml = write("missing.toml", EXPERIMENT.format(model='script = "missing.lua"'))
    p = run("check", toml, expect=1)
    require("missing.lua" in p.stderr and "not found" in p.stderr, "missing script", p)
    # Limits are [model] keys, checked against the loader's options.
    toml = write("limits.toml", EXPERIMENT.format(
        model=f'script = "{os.path.join(EXAMPLES, "light_dark_1d.lua")}"\nmemory_limit_mb = 0'))
    p = run("check", toml, expect=1)
    require("memory_limit_mb" in p.stderr, "bad limit reported", p)


def case_lua_run_same_as_native():
    native = write("native.toml", EXPERIMENT.format(model='scenario = "light_dark_1d"'))
    lua = write("lua.toml", EXPERIMENT.format(
        model=f'script = "{os.path.join(EXAMPLES, "light_dark_1d.lua")}"'))
    a = json.loads(run(native, "--format", "json", expect=0).stdout)["results"][0]
    b = json.loads(run(lua, "--format", "json", expect=0).stdout)["results"][0]
    for key in ("runs", "mean", "std", "mean_undiscounted", "mean_steps", "mean_episodes_per_step"):
        require(a[key] == b[key], f"native and Lua agree on {key}: {a[key]} vs {b[key]}")
    require(a["runs"] == 4 and a["failed"] == 0 and b["failed"] == 0, "4 runs each, none failed")
    # One Lua state per worker: 1 thread and 2 threads give the same numbers.
    c = json.loads(run(lua, "--format", "json", "--threads", "1", expect=0).stdout)["results"][0]
    require(c["mean"] == b["mean"] and c["std"] == b["std"], "thread count does not matter")


def case_lua_run_failure():
    write("late.lua", LATE_FAILURE)
    toml = write("late.toml", EXPERIMENT.format(model='script = "late.lua"'))
    run("check", toml, expect=0)  # the first step of each action works
    p = run(toml, "--format", "json", expect=1)
    r = json.loads(p.stdout)["results"][0]
    require(r["failed"] == 4 and r["runs"] == 0, "every run failed and was counted", p)
    require("late.lua:4: broken at two" in p.stderr, "the failure names the script line", p)
    require("stack traceback" in p.stderr, "with a traceback", p)
    # run's table says so instead of "- ± -" (docs/results.md "Intervals").
    p = run(toml, "--format", "table", expect=1)
    [row] = [line for line in p.stdout.splitlines() if line.split()[:1] == ["labecop"]]
    require(row.split()[:3] == ["labecop", "0", "4"] and "no runs" in row, "the table row", p)
    require('no runs: labecop has no finished run (4 failed): no mean, interval or steps; the '
            'failed run records\' "error" says why\n' in p.stdout, "the note under it", p)


def case_lua_summarize_moved_script():
    # summarize only reads the records: the script may be gone (docs/cluster.md "Merging").
    shutil.copy(os.path.join(EXAMPLES, "light_dark_1d.lua"), os.path.join(TMP, "moved.lua"))
    toml = write("moved.toml", EXPERIMENT.format(model='script = "moved.lua"'))
    out = os.path.join(TMP, "moved.jsonl")
    ran = json.loads(run(toml, "--format", "json", "--out", out, expect=0).stdout)
    os.remove(os.path.join(TMP, "moved.lua"))
    p = run("summarize", out, "--format", "json", expect=0)
    require(json.loads(p.stdout) == ran and p.stderr == "", "the summary without the script", p)
    p = run(toml, "--out", "", expect=1)
    require("script 'moved.lua' not found" in p.stderr, "run still needs it", p)


CASES = {name[5:]: fn for name, fn in globals().items() if name.startswith("case_")}
if CASE not in CASES:
    sys.exit(f"unknown case {CASE}; cases: {', '.join(CASES)}")
CASES[CASE]()
