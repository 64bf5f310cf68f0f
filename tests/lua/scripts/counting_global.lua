-- Counts the calls of its model functions in a global and lets the count into
-- what they return: the initial state is the count (1 on a fresh instance) and
-- action 'count' is rewarded with the count modulo 7. A model instance shared
-- by two runs, or by the world and the planner of one run, changes the
-- results (tests/lua/lua_isolation_test.cpp, tests/capi/lua_abi_test.c).
local M = { state_dim = 1, obs_dim = 1, actions = { 'count', 'fixed' }, discount = 0.95,
            max_steps = 8 }

calls = 0

function M.initial_state(rng)
  calls = calls + 1
  return calls
end

function M.step(s, a, rng)
  calls = calls + 1
  local reward = a == 1 and calls % 7 or 3
  return s[1] + 1, rng:normal(s[1] + 1, 1), reward, false
end

function M.obs_log_density(s, a, o)
  calls = calls + 1
  return -0.5 * (o[1] - s[1]) ^ 2
end

return M
