-- Every optional function of the model table (docs/lua-models.md), in two dimensions.
local model = {
  name = "every_function",
  state_dim = 2, obs_dim = 2,
  actions = { "a", "b" },
  discount = 0.9,
  max_steps = 10,
  stochastic_transitions = true,
  observation_bounds = { lower = { -5, -5 }, upper = { 5, 5 } },
  reward_bounds = { min = -1, max = 1 },
  particle_lower_bound_action = 2,
}
local out = {}
function model.initial_state(rng) return { rng:uniform(), math.random(1, 3) } end
function model.step(s, a, rng)
  local n = { s[1] + a, s[2] * 0.5 }
  return n, { n[1] + rng:normal(0, 1), n[2] }, (a == 1) and 1 or -1, n[1] > 4
end
function model.obs_density(s, a, o) return math.exp(-(o[1] - s[1]) ^ 2) end
function model.obs_log_density_batch(states, a, o, res)
  for i = 1, #states do res[i] = -(o[1] - states[i][1]) ^ 2 end
end
function model.heuristic(s, a_prev, depth) return 0.5 / depth end
function model.is_terminal(s) return s[1] > 4 end
function model.is_observation_informative(a) return a == 1 end
function model.predict_gaussian_observation(s, a) return { s[1], s[2] }, { 1, 1 } end
function model.sample_consistent_states(a, o, n, rng)
  for i = 1, n do out[i] = { o[1], o[2] } end
  return out
end
function model.despot_upper_bound(s) return 10 end
function model.particle_lower_bound(s) return -10 end
function model.default_policy_action(states, weights) return 1 end
function model.state_policy_action(s) return 2 end
return model
