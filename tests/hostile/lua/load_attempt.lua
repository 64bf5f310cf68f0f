-- hostile: load of a string is refused
local M = { name = "hostile", state_dim = 1, obs_dim = 1, actions = { "left", "right" },
      discount = 0.9, max_steps = 3 }
local f = load("return 1")
function M.initial_state(rng) return rng:uniform() end
function M.step(s, a, rng)
  local x = s[1] + (a == 1 and -1 or 1)
  return x, x + rng:normal(0, 1), -1.0, false
end
function M.obs_log_density(s, a, o)
  local z = o[1] - s[1]
  return -0.5 * z * z
end
return M
