"""Native scenarios through the package: the same plan as the C ABI, model calls, errors."""
import math
import os
import subprocess
import sys
import unittest

import labecop


def python_plan_light_dark(seed=1):
    """bindings/examples/plan_light_dark.c, line by line, through the package."""
    model = labecop.Model.scenario("light_dark_1d", max_steps=60)
    planner = labecop.Planner(model, "labecop", seed=seed, c=20.0)
    world = labecop.Rng(labecop.derive_seed(seed, 1))
    planner.reset(1000)
    state = model.sample_initial_state(world)
    lines = [f"true initial state {state[0]:.0f}"]
    total, discount, terminal = 0.0, 1.0, False
    for t in range(model.max_steps):
        if terminal:
            break
        action = planner.plan(episodes=1000)
        stats = planner.stats()
        next_state, obs, reward, terminal = model.step(state, action, world)
        total += discount * reward
        discount *= model.discount
        lines.append(f"step {t:2d}  s={state[0]:4.0f}  action {model.action_names[action]:<3s}  "
                     f"obs {obs[0]:8.3f}  reward {reward:6.1f}  ({stats.episodes} episodes)")
        if not terminal:
            planner.update(action, obs)
        state = next_state
    lines.append(f"discounted return {total:.3f}")
    return lines


class ScenarioTest(unittest.TestCase):
    def test_version(self):
        self.assertRegex(labecop.version(), r"^\d+\.\d+\.\d+$")
        self.assertIn(labecop.version(), labecop.build_info())
        self.assertEqual(labecop.abi_version(), 1)

    def test_plan_equals_the_c_example(self):
        c = subprocess.run([os.environ["LABECOP_EXAMPLE_PLAN"]], capture_output=True, text=True,
                           check=True, timeout=120).stdout.splitlines()[1:]
        # The C example also prints the planning time, which varies; drop it.
        c = [line.split(", ")[0] + ")" if line.startswith("step") else line for line in c]
        self.assertEqual(python_plan_light_dark(), c)
        self.assertEqual(c[-1], "discounted return 59.610")

    def test_missing_library_is_a_clear_import_error(self):
        env = dict(os.environ, LABECOP_LIBRARY="/nonexistent/liblabecop.so.1")
        p = subprocess.run([sys.executable, "-c", "import labecop"], capture_output=True,
                           text=True, env=env, timeout=60)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("ImportError: labecop: cannot load the C library liblabecop.so.1; tried",
                      p.stderr)
        self.assertIn("LABECOP_LIBRARY: /nonexistent/liblabecop.so.1 (no such file)", p.stderr)

    def test_model_calls(self):
        model = labecop.Model.scenario("light_dark_1d", light=8.0, max_steps=30)
        self.assertEqual(model.name, "light_dark_1d")
        self.assertEqual((model.state_dim, model.obs_dim, model.num_actions), (1, 1, 5))
        self.assertEqual(model.action_names, ("-10", "-1", "0", "+1", "+10"))
        self.assertEqual((model.discount, model.max_steps), (0.95, 30))
        step = model.step([3.0], 3, labecop.Rng(7))
        self.assertEqual((step.next_state, step.reward, step.terminal), ([4.0], -1.0, False))
        sd = abs(4.0 - 8.0) + 1e-4
        z = (step.obs[0] - 4.0) / sd
        self.assertAlmostEqual(model.obs_log_density([4.0], 3, step.obs),
                               -0.5 * z * z - math.log(sd) - 0.5 * math.log(2 * math.pi), 12)
        declared = model.step([0.0], 2, labecop.Rng(7))
        self.assertEqual((declared.reward, declared.terminal), (100.0, True))
        self.assertTrue(model.is_terminal(declared.next_state))

    def test_stats_and_belief(self):
        model = labecop.Model.scenario("light_dark_1d")
        planner = labecop.Planner(model, "pomcpow", seed=3)
        planner.reset(300)
        action = planner.plan(episodes=400)
        stats = planner.stats()
        self.assertEqual((stats.action, stats.episodes), (action, 400))
        self.assertEqual(stats.reused_episodes, 0)  # only LABECOP's episode reuse keeps any
        self.assertEqual(len(stats.root_q), 5)
        self.assertEqual(stats.root_q.index(max(q for q in stats.root_q if not math.isnan(q))),
                         action)
        belief = planner.belief()
        self.assertEqual(len(belief.particles), 300)
        self.assertAlmostEqual(belief.ess, 300.0, 6)
        self.assertTrue(all(-30 <= p[0] <= 30 for p in belief.particles))
        planner.set_belief([[4.0], [5.0]], [0.0, math.log(3.0)])
        b = planner.belief()
        self.assertEqual(b.particles, [[4.0], [5.0]])
        self.assertAlmostEqual(sum(b.weights()), 1.0, 12)
        self.assertAlmostEqual(b.weights()[1], 0.75, 12)
        self.assertAlmostEqual(planner.ess(), 1.6, 12)  # 1 / (1/16 + 9/16)

    def test_reused_episodes(self):
        # LABECOP with episode reuse (docs/solvers.md §LABECOP.8): the second plan starts from
        # part of the first one's 300 episodes, those that took the executed action first.
        model = labecop.Model.scenario("light_dark_1d")
        planner = labecop.Planner(model, "labecop", seed=7, c=20.0, reuse_episodes=True,
                                  min_reuse_ess=0.0)
        world = labecop.Rng(11)
        planner.reset(200)
        state = model.sample_initial_state(world)
        action = planner.plan(episodes=300)
        self.assertEqual(planner.stats().reused_episodes, 0)
        planner.update(action, model.step(state, action, world).obs)
        planner.plan(episodes=300)
        stats = planner.stats()
        self.assertEqual(stats.episodes, 300)
        self.assertGreater(stats.reused_episodes, 0)
        self.assertLess(stats.reused_episodes, 300)
        self.assertIsInstance(stats.reused_episodes, int)

    def test_registry(self):
        registry = labecop.registry()
        self.assertIn("light_dark_1d", [s["name"] for s in registry["scenarios"]])
        self.assertEqual(sorted(s["name"] for s in registry["solvers"]),
                         ["abt", "despot", "labecop", "pomcp", "pomcpow"])


class ErrorTest(unittest.TestCase):
    def test_config_error_names_the_key_and_position(self):
        with self.assertRaises(labecop.ConfigError) as caught:
            labecop.Model.scenario("light_dark_1d", lightt=3.0)
        e = caught.exception
        self.assertEqual((e.code, e.status), (-4, "LBC_ECONFIG"))
        self.assertIn("unknown key 'lightt'", e.message)
        self.assertIn("did you mean 'light'?", e.message)
        self.assertEqual((e.file, e.line, e.column), ("<params of scenario light_dark_1d>", 1, 1))
        self.assertIsInstance(e, labecop.LabecopError)

    def test_not_found(self):
        with self.assertRaises(labecop.NotFoundError) as caught:
            labecop.Model.scenario("no_such_scenario")
        self.assertIn("no_such_scenario", caught.exception.message)
        model = labecop.Model.scenario("tiger")
        with self.assertRaises(labecop.NotFoundError):
            labecop.Planner(model, "pomcpp")

    def test_invalid_argument(self):
        planner = labecop.Planner(labecop.Model.scenario("light_dark_1d"), "labecop")
        with self.assertRaises(labecop.InvalidArgumentError) as caught:
            planner.plan(episodes=10)  # no belief yet
        self.assertEqual(caught.exception.status, "LBC_EINVAL")
        planner.reset(10)
        with self.assertRaises(labecop.InvalidArgumentError):
            planner.update(7, [0.0])  # action out of range
        with self.assertRaises(ValueError):
            planner.update(0, [0.0, 1.0])  # obs of the wrong length, caught before the call
        with self.assertRaises(labecop.ConfigError):
            labecop.Planner(labecop.Model.scenario("tiger"), "labecop", c="high")


if __name__ == "__main__":
    unittest.main()
