"""Model.from_python: a Python class as a model, planned by every solver, its failures."""
import json
import math
import os
import subprocess
import tempfile
import unittest

import labecop
from light_dark_1d import BatchedLightDark1D, GaussianLightDark1D, LightDark1D

# The solvers with scenarios/light_dark_1d.toml's parameters.
SOLVERS = {
    "labecop": {"c": 20.0},
    "pomcpow": {"c": 80.0, "k_o": 3.25, "alpha_o": 0.01},
    "pomcp": {"c": 40.0, "discretisation": {"kind": "grid", "width": 0.05}},
    "abt": {"c": 300.0, "discretisation": {"kind": "grid", "width": 1.0}},
    "despot": {"num_scenarios": 50, "search_depth": 10, "lambda": 0.1,
               "discretisation": {"kind": "grid", "width": 1.0}},
}


def short_run(model, solver, seed=11, steps=4, episodes=150):
    """A few plan/step/update rounds at a fixed episode budget: actions, root Q, belief."""
    planner = labecop.Planner(model, solver, seed=seed, **SOLVERS[solver])
    world = labecop.Rng(labecop.derive_seed(seed, 1))
    planner.reset(200)
    state = model.sample_initial_state(world)
    trace = []
    for _ in range(steps):
        action = planner.plan(episodes=episodes)
        next_state, obs, reward, terminal = model.step(state, action, world)
        trace.append((action, tuple(planner.stats().root_q), obs[0], reward))
        if terminal:
            break
        planner.update(action, obs)
        state = next_state
    belief = planner.belief()
    trace.append((tuple(p[0] for p in belief.particles), tuple(belief.log_weights)))
    return trace


class FailingStep(LightDark1D):
    """Raises inside step once the position passes 25."""

    def step(self, state, action, rng):
        if state[0] > 25:
            raise ZeroDivisionError(f"position {state[0]} is past 25")
        return super().step(state, action, rng)


class UnluckyStep(LightDark1D):
    """Raises on one draw in a thousand of the library's generator: reproducible per run."""

    def step(self, state, action, rng):
        if rng.uniform() < 1e-3:
            raise ZeroDivisionError("an unlucky draw")
        return super().step(state, action, rng)


class WrongLength(LightDark1D):
    def step(self, state, action, rng):
        next_state, obs, reward, terminal = super().step(state, action, rng)
        return next_state + [0.0], obs, reward, terminal


class RngTest(unittest.TestCase):
    def test_draws_equal_the_native_models(self):
        native = labecop.Model.scenario("light_dark_1d")
        a, b = labecop.Rng(9), labecop.Rng(9)
        self.assertEqual([native.sample_initial_state(a)[0] for _ in range(5)],
                         [float(b.integer(-30, 30)) for _ in range(5)])
        for _ in range(3):
            obs = native.step([4.0], 3, a).obs[0]
            self.assertEqual(obs, b.normal(5.0, abs(5.0 - 10.0) + 1e-4))
        self.assertEqual(a.uniform(), b.uniform())
        self.assertEqual(a.uint64(), b.uint64())
        self.assertTrue(0 <= b.integers(7) < 7)
        self.assertEqual(labecop.Rng(3).below(10), labecop.Rng(3).integer(0, 9))


class PythonModelTest(unittest.TestCase):
    def test_description(self):
        model = labecop.Model.from_python(LightDark1D())
        self.assertEqual(model.name, "light_dark_1d_py")
        self.assertEqual(model.action_names, ("-10", "-1", "0", "+1", "+10"))
        self.assertEqual((model.state_dim, model.obs_dim, model.discount, model.max_steps),
                         (1, 1, 0.95, 100))
        self.assertTrue(model.info.has_heuristic)
        step = model.step([0.0], 2, labecop.Rng(1))
        self.assertEqual((step.next_state, step.reward, step.terminal), ([61.0], 100.0, True))
        self.assertTrue(model.is_terminal([61.0]))
        self.assertEqual(model.obs_log_density([61.0], 2, [0.0]), 0.0)

    def test_missing_method_or_attribute(self):
        class NoStep:
            state_dim, obs_dim, actions, discount = 1, 1, ["a"], 0.9

            def initial_state(self, rng):
                return [0.0]

            def obs_log_density(self, s, a, o):
                return 0.0
        with self.assertRaisesRegex(TypeError, "needs the method step"):
            labecop.Model.from_python(NoStep())
        bare = LightDark1D()
        bare.actions = None
        with self.assertRaisesRegex(TypeError, "needs the attribute actions"):
            labecop.Model.from_python(bare)

    def test_all_five_solvers_equal_the_native_model(self):
        native = labecop.Model.scenario("light_dark_1d")
        python = labecop.Model.from_python(BatchedLightDark1D())
        for solver in SOLVERS:
            with self.subTest(solver=solver):
                self.assertEqual(short_run(python, solver), short_run(native, solver))

    def test_all_five_solvers_plan_the_minimal_model(self):
        for model_class in (LightDark1D, GaussianLightDark1D):
            model = labecop.Model.from_python(model_class())
            for solver in SOLVERS:
                with self.subTest(model=model_class.__name__, solver=solver):
                    trace = short_run(model, solver, steps=2, episodes=60)
                    self.assertTrue(all(0 <= step[0] < 5 for step in trace[:-1]))
                    self.assertEqual(len(trace[-1][0]), 200)

    def test_exception_in_step_is_a_model_error_with_the_traceback(self):
        model = labecop.Model.from_python(FailingStep())
        rng = labecop.Rng(1)
        with self.assertRaises(labecop.ModelError) as caught:
            model.step([26.0], 3, rng)
        message = caught.exception.message
        self.assertIn("callback step", message)
        self.assertIn("Traceback (most recent call last)", message)
        self.assertIn("test_python_model.py", message)
        self.assertIn("ZeroDivisionError: position 26.0 is past 25", message)
        self.assertEqual(model.step([3.0], 3, rng).next_state, [4.0])  # the next call works
        planner = labecop.Planner(model, "labecop", seed=2, c=20.0)
        planner.set_belief([[26.0]] * 10)
        with self.assertRaises(labecop.ModelError) as planned:
            planner.plan(episodes=20)
        self.assertIn("ZeroDivisionError", planned.exception.message)
        planner.set_belief([[3.0]] * 10)
        self.assertIn(planner.plan(episodes=20), range(5))

    def test_wrong_length_state(self):
        model = labecop.Model.from_python(WrongLength())
        with self.assertRaises(labecop.ModelError) as caught:
            model.step([3.0], 3, labecop.Rng(1))
        self.assertIn("step's next_state has 2 values, the model declares 1",
                      caught.exception.message)

    def test_nan_density(self):
        class NanDensity(LightDark1D):
            def obs_log_density(self, next_state, action, obs):
                return math.nan
        model = labecop.Model.from_python(NanDensity())
        with self.assertRaises(labecop.ModelError) as caught:
            model.obs_log_density([3.0], 3, [3.0])
        self.assertIn("obs_log_density", caught.exception.message)


HOST_EXPERIMENT = """\
[model]
host = "ld"

[[solver]]
name = "labecop"
c = 20.0

[[solver]]
name = "pomcpow"
c = 80.0

[planning]
time_s = 0
episodes = 50
particles = 100

[experiment]
runs = 4
seed = 7
threads = 1
max_steps = 6
"""


class HostExperimentTest(unittest.TestCase):
    def runs_of(self, result):
        return sorted((r["solver"], r["run"], r["discounted_return"], tuple(r["action_counts"]))
                      for r in result)

    def test_bound_model_runs_as_the_native_scenario(self):
        model = labecop.Model.from_python(BatchedLightDark1D())
        one = labecop.run_experiment(HOST_EXPERIMENT, models={"ld": model})
        two = labecop.run_experiment(HOST_EXPERIMENT, models={"ld": model}, threads=2)
        native = labecop.run_experiment(
            HOST_EXPERIMENT.replace('host = "ld"', 'scenario = "light_dark_1d"'))
        self.assertEqual(len(one), 8)
        self.assertEqual(self.runs_of(one), self.runs_of(two))
        self.assertEqual(self.runs_of(one), self.runs_of(native))

    def test_summarize_reads_a_host_model_file(self):
        # labecop-cli binds no host model, and needs none: summarize only
        # reads the records and compares the files' stored fingerprints
        # (docs/cluster.md "Merging").
        model = labecop.Model.from_python(BatchedLightDark1D())
        cli = os.environ["LABECOP_CLI"]
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "host.jsonl")
            result = labecop.run_experiment(HOST_EXPERIMENT, models={"ld": model}, out=path)
            p = subprocess.run([cli, "summarize", path, "--format", "json"], capture_output=True,
                               text=True, timeout=60)
            self.assertEqual((p.returncode, p.stderr), (0, ""))
            self.assertEqual(json.loads(p.stdout), result.summary)
            self.assertEqual(result.summary["model"], "ld")
            p = subprocess.run([cli, "summarize", path, "--format", "table"], capture_output=True,
                               text=True, timeout=60)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertTrue(p.stdout.startswith("model ld · seed 7\n"), p.stdout)
            # Another configuration on the same host model is still refused.
            other = os.path.join(tmp, "other.jsonl")
            labecop.run_experiment(HOST_EXPERIMENT, models={"ld": model}, out=other, seed=8)
            p = subprocess.run([cli, "summarize", path, other], capture_output=True, text=True,
                               timeout=60)
            self.assertEqual(p.returncode, 1)
            self.assertIn(f"'{other}' was written by a different configuration than '{path}'",
                          p.stderr)

    def test_a_failing_run_fails_alone(self):
        failed_by_threads = []
        for threads in (1, 2):
            model = labecop.Model.from_python(UnluckyStep())
            with self.assertRaises(labecop.RunFailedError) as caught:
                labecop.run_experiment(HOST_EXPERIMENT, models={"ld": model}, threads=threads)
            self.assertIn("4 of 8 run(s) failed", caught.exception.message)
            result = caught.exception.result
            self.assertEqual(len(result), 8)
            failed = sorted((r["solver"], r["run"]) for r in result if r["error"])
            failed_by_threads.append(failed)
            error = next(r["error"] for r in result if r["error"])
            self.assertIn("host model 'light_dark_1d_py': callback step returned 1", error)
            self.assertIn("Traceback (most recent call last)", error)
            self.assertIn("ZeroDivisionError: an unlucky draw", error)
            self.assertTrue(all(r["steps"] > 0 for r in result if not r["error"]))
        self.assertEqual(failed_by_threads[0], failed_by_threads[1])
        self.assertEqual(failed_by_threads[0], [("labecop", 2), ("labecop", 3), ("pomcpow", 2),
                                                ("pomcpow", 3)])

if __name__ == "__main__":
    unittest.main()
