-- hostile: string.format caps widths at two digits
local M = { name = "hostile", state_dim = 1, obs_dim = 1, actions = { "left", "right" },
      discount = 0.9, max_steps = 3 }
function M.initial_state(rng) return rng:uniform() end
function M.step(s, a, rng)
  local x = string.format("%99999d", 1)
  return s[1], s[1], -1.0, false
end
function M.obs_log_density(s, a, o)
  local z = o[1] - s[1]
  return -0.5 * z * z
end
return M
