#!/usr/bin/env python3
"""Every dynamic symbol that liblabecop defines must be part of the C ABI (lbc_*)."""
import subprocess
import sys

lib = sys.argv[1]
out = subprocess.run(["nm", "-D", "--defined-only", lib], check=True, capture_output=True,
                     text=True).stdout
names = [line.split()[-1] for line in out.splitlines() if line.strip()]
foreign = [n for n in names if not n.startswith("lbc_")]
if not names:
    sys.exit(f"{lib}: no dynamic symbols at all")
if foreign:
    sys.exit(f"{lib}: {len(foreign)} exported symbol(s) outside the C ABI, e.g. {foreign[:10]}")
required = ["lbc_version_number", "lbc_last_error", "lbc_model_create", "lbc_planner_create",
            "lbc_planner_plan", "lbc_planner_update", "lbc_experiment_run", "lbc_registry_json",
            "lbc_experiment_summary_json", "lbc_experiment_summary_csv"]
missing = [r for r in required if r not in names]
if missing:
    sys.exit(f"{lib}: missing {missing}")
print(f"{lib}: {len(names)} symbols, all lbc_")
