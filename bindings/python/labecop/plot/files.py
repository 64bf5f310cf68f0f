"""Reading result files (JSON Lines or CSV, docs/toml-reference.md §Result files) and trace
files (docs/traces.md) into plain Python records. Standard library only."""
import csv
import io
import json


class PlotInputError(ValueError):
    """A file that cannot be plotted; the message names the file and what is wrong."""


def _read_lines(path):
    try:
        with open(path, encoding="utf-8") as f:
            return f.read().splitlines()
    except OSError as e:
        raise PlotInputError(f"{path}: cannot read ({e.strerror})") from None


def _parse_json(path, number, line):
    try:
        return json.loads(line)
    except json.JSONDecodeError as e:
        raise PlotInputError(f"{path}:{number}: not a JSON record ({e.msg})") from None


def _csv_run(row):
    record = {"type": "run"}
    for key, text in row.items():
        try:
            record[key] = json.loads(text)
        except (json.JSONDecodeError, TypeError):
            record[key] = text
    record["point"] = str(record.get("point", ""))
    if "sweep" not in record:
        record["sweep"] = _point_values(record["point"])
    return record


def _point_values(label):
    """{key: value} from a CSV row's point label, "key=value" joined by commas (the CSV
    rows carry no separate sweep field)."""
    values = {}
    for part in filter(None, (p.strip() for p in label.split(","))):
        key, _, text = part.partition("=")
        try:
            values[key] = json.loads(text)
        except json.JSONDecodeError:
            values[key] = text
    return values


def _read_csv(path, lines):
    records, table = [], []
    for number, line in enumerate(lines, 1):
        for prefix, kind in (("# meta ", "meta"), ("# summary ", "summary")):
            if line.startswith(prefix):
                record = _parse_json(path, number, line[len(prefix):])
                record["type"] = kind
                records.append(record)
                break
        else:
            if not line.startswith("#"):
                table.append(line)
    records.extend(_csv_run(row) for row in csv.DictReader(io.StringIO("\n".join(table))))
    return records


class ResultSet:
    """The run records of one or more result files (shards of one experiment may be passed
    together). A run seen twice, by (point, solver, run), counts once."""

    def __init__(self, paths):
        self.paths = list(paths)
        if not self.paths:
            raise PlotInputError("no result file given")
        self.metas, self.summaries, self.runs = [], [], []
        seen = set()
        for path in self.paths:
            lines = _read_lines(path)
            if path.endswith(".jsonl"):
                records = [_parse_json(path, n, line) for n, line in enumerate(lines, 1)
                           if line.strip()]
            else:
                records = _read_csv(path, lines)
            for record in records:
                kind = record.get("type")
                if kind == "meta":
                    self.metas.append(record)
                elif kind == "summary":
                    self.summaries.append(record)
                elif kind == "run":
                    key = (record.get("point", ""), record["solver"], record["run"])
                    if key not in seen:
                        seen.add(key)
                        self.runs.append(record)
        if not self.runs:
            raise PlotInputError(f"{', '.join(self.paths)}: no run records")

    @property
    def model(self):
        return self.metas[0]["model"] if self.metas else None

    def finished(self):
        """The runs that ended without error: the ones the summary's mean is over."""
        return [r for r in self.runs if r.get("terminal_reason") != "error"]

    def solvers(self):
        """Solver labels in the order they first appear."""
        return list(dict.fromkeys(r["solver"] for r in self.runs))

    def returns(self, solver, point=None):
        return [r["discounted_return"] for r in self.finished()
                if r["solver"] == solver and (point is None or r.get("point", "") == point)]


def read_trace(path):
    """The trace_meta record and the step records, sorted by (solver, point, run, t)."""
    lines = _read_lines(path)
    records = [_parse_json(path, n, line) for n, line in enumerate(lines, 1) if line.strip()]
    if not records or records[0].get("type") != "trace_meta":
        raise PlotInputError(f"{path}:1: not a trace file (the first record must be trace_meta; "
                             "write one with labecop-cli run FILE --trace PATH.jsonl)")
    steps = [r for r in records if r.get("type") == "step"]
    steps.sort(key=lambda s: (s["solver"], s["point"], s["run"], s["t"]))
    return records[0], steps


def select_run(path, steps, solver=None, run=None, point=None):
    """The steps of one run: the first (solver, point, run) in sort order unless chosen."""
    chosen = [s for s in steps if (solver is None or s["solver"] == solver) and
              (run is None or s["run"] == run) and (point is None or s["point"] == point)]
    if not chosen:
        have = sorted({(s["solver"], s["point"], s["run"]) for s in steps})
        listed = ", ".join(f"solver {s!r} point {p!r} run {r}" for s, p, r in have[:10])
        raise PlotInputError(f"{path}: no steps for solver {solver!r} run {run!r} point "
                             f"{point!r}; the file has {listed or 'no steps'}")
    first = chosen[0]
    return [s for s in chosen if (s["solver"], s["point"], s["run"]) ==
            (first["solver"], first["point"], first["run"])]
