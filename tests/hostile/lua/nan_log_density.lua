-- hostile: obs_log_density returns NaN
local M = { name = "hostile", state_dim = 1, obs_dim = 1, actions = { "left", "right" },
      discount = 0.9, max_steps = 3 }
function M.initial_state(rng) return rng:uniform() end
function M.step(s, a, rng)
  local x = s[1] + (a == 1 and -1 or 1)
  return x, x + rng:normal(0, 1), -1.0, false
end
function M.obs_log_density(s, a, o)
  return 0 / 0
end
return M
