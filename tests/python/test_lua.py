"""Lua script models through the package (docs/lua-models.md)."""
import os
import unittest

import labecop

EXAMPLES = os.path.join(os.environ["LABECOP_SOURCE_DIR"], "lua", "examples")
BROKEN = """\
local M = { state_dim = 1, obs_dim = 1, actions = { 'a', 'b' }, discount = 0.9 }
function M.initial_state(rng) return 0 end
function M.step(s, a, rng)
  return s[1] + undefined_value.x, 0, -1, false
end
function M.obs_log_density(s, a, o) return 0 end
return M
"""


@unittest.skipUnless(os.environ.get("LABECOP_WITH_LUA") == "1", "this build has no Lua")
class LuaTest(unittest.TestCase):
    def first_plan(self, model):
        planner = labecop.Planner(model, "labecop", seed=4, c=20.0)
        planner.reset(200)
        return planner.plan(episodes=200), planner.stats().root_q

    def test_script_file_plans_as_the_native_scenario(self):
        script = labecop.Model.lua(os.path.join(EXAMPLES, "light_dark_1d.lua"))
        self.assertEqual(script.action_names, ("-10", "-1", "0", "+1", "+10"))
        self.assertEqual((script.state_dim, script.obs_dim, script.discount), (1, 1, 0.95))
        native = labecop.Model.scenario("light_dark_1d")
        self.assertEqual(self.first_plan(script), self.first_plan(native))

    def test_script_text_with_params_and_options(self):
        with open(os.path.join(EXAMPLES, "light_dark_1d.lua"), encoding="utf-8") as f:
            text = f.read()
        model = labecop.Model.lua(text, name="inline.lua", options={"memory_limit_mb": 64})
        self.assertEqual(model.num_actions, 5)

    def test_script_error_names_the_line(self):
        model = labecop.Model.lua(BROKEN, name="broken.lua")
        with self.assertRaises(labecop.ScriptError) as caught:
            model.step([0.0], 0, labecop.Rng(1))
        e = caught.exception
        self.assertEqual((e.file, e.line), ("broken.lua", 4))
        self.assertIn("model function 'step': broken.lua:4:", e.message)
        self.assertIn("undefined_value", e.message)

    def test_script_that_does_not_load(self):
        with self.assertRaises(labecop.ScriptError) as caught:
            labecop.Model.lua("return {\n", name="unfinished.lua")
        self.assertEqual((caught.exception.file, caught.exception.line), ("unfinished.lua", 2))


if __name__ == "__main__":
    unittest.main()
