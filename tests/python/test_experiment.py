"""run_experiment: an experiment to a list of per-run dicts plus the summary."""
import os
import tempfile
import unittest

import labecop

TINY = """\
[model]
scenario = "light_dark_1d"

[[solver]]
name = "labecop"
c = 20.0

[[solver]]
name = "pomcp"
discretisation = { kind = "grid", width = 0.05 }

[planning]
time_s = 0
episodes = 40
particles = 200

[experiment]
runs = 3
seed = 5
threads = 1
max_steps = 8
"""


def key_fields(runs):
    return sorted((r["solver"], r["run"], r["seed"], r["discounted_return"], r["steps"],
                   tuple(r["action_counts"])) for r in runs)


class ExperimentTest(unittest.TestCase):
    def test_runs_as_dicts_and_summary(self):
        result = labecop.run_experiment(TINY)
        self.assertIsInstance(result, list)
        self.assertEqual(len(result), 6)
        self.assertEqual(sorted((r["solver"], r["run"]) for r in result),
                         [(s, i) for s in ("labecop", "pomcp") for i in range(3)])
        for record in result:
            self.assertEqual(record["type"], "run")
            self.assertIsNone(record["error"])
            self.assertLessEqual(record["steps"], 8)
        self.assertEqual(result.stats["new_runs"], 6)
        self.assertEqual(result.meta["seed"], 5)
        rows = {row["solver"]: row for row in result.summary["results"]}
        for solver, row in rows.items():
            returns = [r["discounted_return"] for r in result if r["solver"] == solver]
            self.assertAlmostEqual(row["mean"], sum(returns) / 3, 12)

    def test_threads_and_overrides(self):
        one = labecop.run_experiment(TINY, set=["solver.labecop.c=30"], runs=4, threads=1)
        two = labecop.run_experiment(TINY, set=["solver.labecop.c=30"], runs=4, threads=2)
        self.assertEqual(len(one), 8)
        self.assertEqual(key_fields(one), key_fields(two))
        self.assertEqual(two.stats["threads"], 2)
        only = labecop.run_experiment(TINY, solvers=["pomcp"], episodes=20)
        self.assertEqual({r["solver"] for r in only}, {"pomcp"})
        self.assertEqual({r["mean_episodes_per_step"] for r in only}, {20})

    def test_output_file_kept(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "runs.jsonl")
            written = labecop.run_experiment(TINY, out=path, runs=2)
            self.assertTrue(os.path.isfile(path))
            resumed = labecop.run_experiment(TINY, out=path, runs=3, resume=True)
            self.assertEqual((resumed.stats["new_runs"], resumed.stats["resumed_runs"]), (2, 4))
            self.assertEqual(len(resumed), 6)
            self.assertEqual(key_fields(resumed)[:2], key_fields(written)[:2])
            csv_path = os.path.join(tmp, "runs.csv")
            as_csv = labecop.run_experiment(TINY, out=csv_path, runs=1)
            self.assertEqual(sorted((r["solver"], r["run"]) for r in as_csv),
                             [("labecop", "0"), ("pomcp", "0")])
            self.assertEqual(as_csv.meta["runs"], 1)

    def test_progress_and_cancel(self):
        seen = []
        result = labecop.run_experiment(TINY, progress=lambda p: seen.append(p["done"]))
        self.assertEqual(sorted(seen), [1, 2, 3, 4, 5, 6])
        self.assertEqual(len(result), 6)
        with self.assertRaises(labecop.CancelledError) as caught:
            labecop.run_experiment(TINY, progress=lambda p: True)
        self.assertTrue(caught.exception.result.stats["cancelled"])
        self.assertLess(len(caught.exception.result), 6)
        with self.assertRaises(RuntimeError) as raised:
            labecop.run_experiment(TINY, progress=lambda p: 1 / 0)
        self.assertIn("ZeroDivisionError", str(raised.exception))

    def test_log_handler(self):
        messages = []
        labecop.set_log_handler(lambda level, text: messages.append((level, text)), max_level=2)
        try:
            labecop.run_experiment(TINY)
        finally:
            labecop.set_log_handler(None)
        self.assertIn((2, "experiment : 1 point(s), 2 solver(s)"), messages)
        messages.clear()
        labecop.run_experiment(TINY)
        self.assertEqual(messages, [])

    def test_errors(self):
        with self.assertRaises(labecop.ConfigError) as caught:
            labecop.run_experiment(TINY.replace("episodes = 40", "episodes = \"many\""))
        self.assertIn("episodes", caught.exception.message)
        with self.assertRaises(labecop.NotFoundError):
            labecop.run_experiment("/no/such/experiment.toml")
        with self.assertRaises(labecop.NotFoundError):
            labecop.run_experiment(TINY, solvers=["nope"])
        effective = labecop.check_experiment(TINY)
        self.assertIn("particles = 200", effective)


if __name__ == "__main__":
    unittest.main()
