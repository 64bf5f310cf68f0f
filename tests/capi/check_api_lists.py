#!/usr/bin/env python3
"""The C ABI's function lists agree: every LBC_API function of labecop.h is in
docs/c-api.md's "Function list" and the other way round, every one is matched
by a global pattern of labecop.map, and the built library exports exactly the
header's functions.

usage: check_api_lists.py labecop.h c-api.md labecop.map liblabecop.so
"""
import fnmatch
import os
import re
import subprocess
import sys

header_path, docs_path, map_path, lib_path = sys.argv[1:5]
problems = []

header = open(header_path, encoding="utf-8").read()
# labecop.h keeps some sections in headers of its own that it includes.
for part in re.findall(r'^#include "labecop/(labecop_\w+\.h)"', header, flags=re.M):
    if part != "labecop_export.h":
        header += open(os.path.join(os.path.dirname(header_path), part), encoding="utf-8").read()
header = re.sub(r"/\*.*?\*/", " ", header, flags=re.S)  # a comment may say "LBC_API"
declared = set(re.findall(r"\bLBC_API\b[^;{]*?\b(lbc_\w+)\s*\(", header))
if len(declared) < 50:
    sys.exit(f"{header_path}: only {len(declared)} LBC_API functions found; is the parser wrong?")

docs = open(docs_path, encoding="utf-8").read()
section = re.search(r"^## Function list\n(.*?)(?=^## |\Z)", docs, flags=re.S | re.M)
if not section:
    sys.exit(f"{docs_path}: no '## Function list' section")
documented = set(re.findall(r"`(lbc_\w+)`", section.group(1)))

for name in sorted(declared - documented):
    problems.append(f"{name} is declared in labecop.h but missing from the function list of "
                    f"{docs_path}")
for name in sorted(documented - declared):
    problems.append(f"{name} is in the function list of {docs_path} but not declared in "
                    f"labecop.h")

version_script = re.sub(r"/\*.*?\*/", " ", open(map_path, encoding="utf-8").read(), flags=re.S)
glob = re.search(r"global:(.*?)(?:local:|})", version_script, flags=re.S)
patterns = [p.strip() for p in glob.group(1).split(";") if p.strip()] if glob else []
for name in sorted(declared):
    if not any(fnmatch.fnmatchcase(name, p) for p in patterns):
        problems.append(f"{name} is matched by no global pattern of {map_path}")

nm = subprocess.run(["nm", "-D", "--defined-only", lib_path], check=True, capture_output=True,
                    text=True).stdout
exported = {line.split()[-1] for line in nm.splitlines() if line.strip()}
for name in sorted(declared - exported):
    problems.append(f"{name} is declared in labecop.h but {lib_path} does not export it")
for name in sorted(exported - declared):
    problems.append(f"{lib_path} exports {name}, which labecop.h does not declare")

for p in problems:
    print(p, file=sys.stderr)
if problems:
    sys.exit(1)
print(f"{len(declared)} functions: header, docs, version script and exports agree")
