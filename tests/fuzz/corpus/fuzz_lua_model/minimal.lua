local noise = params.noise or 0.5

local model = {
  state_dim = 1, obs_dim = 1,
  actions = { "left", "right", "stop" },
  discount = 0.95,
  max_steps = 50,
}

function model.initial_state(rng) return rng:normal(0, 1) end

function model.step(s, a, rng)
  local x = s[1]
  if a == 3 then return x, 0, (math.abs(x) < 1 and 10 or -10), true end
  local next_x = x + (a == 1 and -1 or 1)
  return next_x, rng:normal(next_x, noise), -1, false
end

function model.obs_log_density(s_next, a, o)
  local z = (o[1] - s_next[1]) / noise
  return -0.5 * z * z - math.log(noise) - 0.5 * math.log(2 * math.pi)
end

return model
