#!/usr/bin/env python3
"""Hostile-input corpus: every tests/hostile/*/cases.tsv names inputs that
labecop-cli must refuse with an exact exit code and first line of stderr.

usage: run_hostile.py LABECOP_CLI [CORPUS_ROOT]

cases.tsv: one case a line, `FILE<TAB>SUBCOMMAND<TAB>EXIT_CODE<TAB>FIRST_LINE`;
blank lines and lines starting with '#' are skipped.
  FILE        relative to the cases.tsv folder, or absolute (/dev/zero);
              `@name` is a file this driver generates at test time (GENERATED below:
              the inputs too large or too odd to commit).
  SUBCOMMAND  `check` or `run`, optionally followed by CLI arguments
              (split as a shell would: `check --set solver.labecop.c=-2`).
  FIRST_LINE  matched exactly against the first line on stderr, after the
              absolute corpus folder (or the generated files' folder) is
              replaced with `<dir>`.
Every mismatch is reported; the exit status is 1 when there is any.
Python standard library only.
"""
import os
import shlex
import subprocess
import sys
import tempfile

TIMEOUT_S = 60


def deep_dotted_key(path):
    # 50,000 levels: made toml++ overflow the stack (rc 139).
    with open(path, "w") as f:
        f.write(".".join(["a"] * 50000) + " = 1\n")


def deep_header(path):
    with open(path, "w") as f:
        f.write("[" + ".".join(["a"] * 50000) + "]\nb = 1\n")


def oversize(path):
    # 2 M keys, 35 MB: took 1.24 GB and 17 s before the size cap.
    with open(path, "w") as f:
        f.write("".join("k%d = %d\n" % (i, i) for i in range(2000000)))


def directory(path):
    os.mkdir(path)


def fifo(path):
    os.mkfifo(path)


def binary_garbage(path):
    with open(path, "wb") as f:
        f.write(bytes((i * 37 + 11) % 256 for i in range(4096)))


def script_directory(path):
    # A [model] script that is a directory next to the file.
    os.mkdir(os.path.join(os.path.dirname(path), "model_dir.lua"))
    with open(path, "w") as f:
        f.write('[model]\nscript = "model_dir.lua"\n\n[[solver]]\nname = "labecop"\n\n'
                "[planning]\nepisodes = 20\n")


GENERATED = {
    "deep_dotted_key.toml": deep_dotted_key,
    "deep_header.toml": deep_header,
    "oversize.toml": oversize,
    "directory.toml": directory,
    "fifo.toml": fifo,
    "binary_garbage.toml": binary_garbage,
    "script_directory.toml": script_directory,
}


def read_cases(tsv):
    cases = []
    with open(tsv, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line.strip() or line.startswith("#"):
                continue
            fields = line.split("\t")
            if len(fields) != 4:
                raise SystemExit("%s:%d: expected 4 tab-separated fields, got %d"
                                 % (tsv, number, len(fields)))
            cases.append((number, fields))
    return cases


def input_path(name, folder, generated_dir):
    if not name.startswith("@"):
        return os.path.join(folder, name)
    key = name[1:]
    if key not in GENERATED:
        raise SystemExit("unknown generated input %s (known: %s)" % (name, ", ".join(GENERATED)))
    path = os.path.join(generated_dir, key)
    if not os.path.lexists(path):
        GENERATED[key](path)
    return path


def first_line(text, folder, generated_dir):
    line = text.splitlines()[0] if text else ""
    for d in (folder, generated_dir):
        line = line.replace(d + os.sep, "<dir>/").replace(d, "<dir>")
    return line


def run_case(cli, folder, generated_dir, fields):
    name, command, want_rc, want_line = fields
    path = input_path(name, folder, generated_dir)
    words = shlex.split(command)
    argv = [cli, words[0], path] + words[1:]
    try:
        p = subprocess.run(argv, capture_output=True, text=True, errors="replace",
                           timeout=TIMEOUT_S, cwd=folder)
    except subprocess.TimeoutExpired:
        return "timed out after %d s" % TIMEOUT_S
    got_line = first_line(p.stderr, folder, generated_dir)
    problems = []
    if p.returncode != int(want_rc):
        problems.append("exit code %d, expected %s" % (p.returncode, want_rc))
    if got_line != want_line:
        problems.append("first line of stderr\n      got:      %s\n      expected: %s"
                        % (got_line, want_line))
    return "; ".join(problems)


def main():
    if len(sys.argv) not in (2, 3):
        raise SystemExit(__doc__)
    cli = os.path.abspath(sys.argv[1])
    root = os.path.abspath(sys.argv[2] if len(sys.argv) == 3 else os.path.dirname(__file__))
    tables = sorted(os.path.join(root, d, "cases.tsv") for d in os.listdir(root)
                    if os.path.isfile(os.path.join(root, d, "cases.tsv")))
    if not tables:
        raise SystemExit("no */cases.tsv under " + root)
    failures = total = 0
    with tempfile.TemporaryDirectory(prefix="labecop_hostile_") as tmp:
        for tsv in tables:
            folder = os.path.dirname(tsv)
            generated_dir = os.path.join(tmp, os.path.basename(folder))
            os.makedirs(generated_dir, exist_ok=True)
            for number, fields in read_cases(tsv):
                total += 1
                problem = run_case(cli, folder, os.path.realpath(generated_dir), fields)
                if problem:
                    failures += 1
                    print("FAIL %s:%d %s %s: %s" % (os.path.relpath(tsv, root), number,
                                                    fields[1], fields[0], problem))
    print("%d of %d hostile cases as expected" % (total - failures, total))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
