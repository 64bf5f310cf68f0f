-- LightDark1D (Sunberg's SimpleLightDark, docs/scenarios.md §LightDark) as a Lua model: the
-- same model as the native scenario `light_dark_1d`, draw for draw. With the
-- same seed it produces the same episodes, because every function below makes
-- the same generator calls in the same order and the same floating-point
-- operations as scenarios/light_dark_1d/light_dark_1d.cpp.
--
-- The state is the integer position s on [-clamp, clamp] (plus the terminal
-- state ⊥, stored as clamp + 1). Actions move by -10, -1, +1, +10 or declare
-- (0): declaring at s = 0 earns +100, elsewhere -100, and ends the run; every
-- move costs 1. A move observes o ~ N(s', σ(s')²) with σ(s) = |s - light| + σ_min.

local light = params.light or 10.0
local sigma_min = params.sigma_min or 1e-4
local init_min = params.init_min or -30
local init_max = params.init_max or 30
local clamp = params.clamp or 60
local discount = params.discount or 0.95
local leaf = params.leaf or "fo_value"                 -- or "rollout"
local upper_bound = params.upper_bound or "constant"   -- DESPOT: 100, or "fo_value" (V*)
local lower_bound = params.lower_bound or "declare"    -- DESPOT: declare now, or "qmdp"

assert(init_min <= init_max and clamp >= math.max(-init_min, init_max),
       "light_dark_1d: the initial range must lie inside the clamp")

local abs, log, exp = math.abs, math.log, math.exp
local moves = { -10, -1, 0, 1, 10 }
local DECLARE = 3  -- the index of the action 0
local terminal = clamp + 1
local half_log_2pi = 0.91893853320467274178

local function sigma(s) return abs(s - light) + sigma_min end

local function gaussian_log_density(o, s)
  local sd = sigma(s)
  local z = (o - s) / sd
  return -0.5 * z * z - log(sd) - half_log_2pi
end

-- V*(s) of the fully observable problem: the fewest moves n to 0 (a backwards
-- breadth-first search over the clamped line), then declare:
-- V*(s) = -(1 - γ^n) / (1 - γ) + 100 γ^n.
local value = {}  -- indexed by s + clamp + 1
do
  local width = 2 * clamp + 1
  local predecessors, fewest = {}, {}
  for i = 1, width do predecessors[i], fewest[i] = {}, -1 end
  for s = -clamp, clamp do
    for _, m in ipairs(moves) do
      if m ~= 0 then
        local next_s = math.max(-clamp, math.min(clamp, s + m))
        local list = predecessors[next_s + clamp + 1]
        list[#list + 1] = s
      end
    end
  end
  local queue, head = { 0 }, 1
  fewest[clamp + 1] = 0
  while head <= #queue do
    local s = queue[head]
    head = head + 1
    for _, p in ipairs(predecessors[s + clamp + 1]) do
      if fewest[p + clamp + 1] < 0 then
        fewest[p + clamp + 1] = fewest[s + clamp + 1] + 1
        queue[#queue + 1] = p
      end
    end
  end
  for i = 1, width do
    -- Lua evaluates γ^2 as γ*γ where C's pow may differ in the last bit for
    -- some γ (not for 0.95, the problem's discount).
    local gn = discount ^ fewest[i]
    value[i] = -(1.0 - gn) / (1.0 - discount) + 100.0 * gn
  end
end

local function fully_observed_value(x)
  if x == terminal then return 0.0 end
  local rounded = x >= 0 and math.floor(x + 0.5) or -math.floor(-x + 0.5)
  return value[rounded + clamp + 1]
end

local model = {
  name = "light_dark_1d_lua",
  state_dim = 1,
  obs_dim = 1,
  actions = { "-10", "-1", "0", "+1", "+10" },
  discount = discount,
  max_steps = params.max_steps or 100,
  stochastic_transitions = false,
  observation_bounds = { lower = { -clamp }, upper = { clamp } },
  -- DESPOT: every reward lies in [-100, 100]; its blind lower-bound policy
  -- declares at once.
  reward_bounds = { min = -100.0, max = 100.0 },
  particle_lower_bound_action = DECLARE,
}

function model.initial_state(rng)
  return rng:integer(init_min, init_max)
end

function model.step(s, a, rng)
  local x = s[1]
  if a == DECLARE then
    return terminal, 0.0, (x == 0 and 100.0 or -100.0), true
  end
  local next_x = x + moves[a]
  if next_x < -clamp then next_x = -clamp elseif next_x > clamp then next_x = clamp end
  return next_x, rng:normal(next_x, sigma(next_x)), -1.0, false
end

function model.obs_log_density(s_next, a, o)
  local x = s_next[1]
  if a == DECLARE or x == terminal then return 0.0 end
  return gaussian_log_density(o[1], x)
end

function model.obs_log_density_batch(states, a, o, out)
  local n = #states
  if a == DECLARE then
    for i = 1, n do out[i] = 0.0 end
    return
  end
  local obs = o[1]
  for i = 1, n do
    local x = states[i][1]
    if x == terminal then
      out[i] = 0.0
    else
      local sd = abs(x - light) + sigma_min
      local z = (obs - x) / sd
      out[i] = -0.5 * z * z - log(sd) - half_log_2pi
    end
  end
end

-- The observation is Gaussian around s' (LABECOP caches this prediction per
-- stored state instead of calling obs_log_density in its hot loop).
function model.predict_gaussian_observation(s_next, a)
  local x = s_next[1]
  if a == DECLARE or x == terminal then return nil end
  return x, sigma(x)
end

function model.is_terminal(s) return s[1] == terminal end

function model.is_observation_informative(a) return a ~= DECLARE end

if leaf ~= "rollout" then
  function model.heuristic(s) return fully_observed_value(s[1]) end
end

-- DESPOT's bounds: U(s) = 100 (Sunberg's setting) or V*(s); the value of
-- "declare now" below.
function model.despot_upper_bound(s)
  local x = s[1]
  if x == terminal then return 0.0 end
  return upper_bound == "constant" and 100.0 or fully_observed_value(x)
end

function model.particle_lower_bound(s)
  local x = s[1]
  if x == terminal then return 0.0 end
  return x == 0 and 100.0 or -100.0
end

-- QMDP default policy: the action with the best weighted fully observed Q.
if lower_bound == "qmdp" then
  local function fully_observed_q(x, a)
    if a == DECLARE then return x == 0 and 100.0 or -100.0 end
    local next_x = x + moves[a]
    if next_x < -clamp then next_x = -clamp elseif next_x > clamp then next_x = clamp end
    return -1.0 + discount * fully_observed_value(next_x)
  end
  local q = { 0.0, 0.0, 0.0, 0.0, 0.0 }
  function model.default_policy_action(states, weights)
    for a = 1, 5 do q[a] = 0.0 end
    for i = 1, #weights do
      local x = states[i][1]
      if x ~= terminal then
        for a = 1, 5 do q[a] = q[a] + weights[i] * fully_observed_q(x, a) end
      end
    end
    local best = 1
    for a = 2, 5 do if q[a] > q[best] then best = a end end
    return best
  end
end

-- SIR recovery when no particle explains o: positions drawn in proportion to
-- how well they explain it.
function model.sample_consistent_states(a, o, n, rng)
  if a == DECLARE then return nil end
  local width = 2 * clamp + 1
  local logw, m = {}, -math.huge
  for i = 1, width do
    logw[i] = gaussian_log_density(o[1], (i - 1) - clamp)
    if logw[i] > m then m = logw[i] end
  end
  if m == -math.huge or m ~= m then return nil end
  local cumulative, total = {}, 0.0
  for i = 1, width do
    total = total + exp(logw[i] - m)
    cumulative[i] = total
  end
  local states = {}
  for k = 1, n do
    local u = rng:uniform() * total
    -- the first i with cumulative[i] > u (std::upper_bound)
    local lo, hi = 1, width + 1
    while lo < hi do
      local mid = (lo + hi) // 2
      if cumulative[mid] > u then hi = mid else lo = mid + 1 end
    end
    if lo > width then lo = width end
    states[k] = { (lo - 1) - clamp }
  end
  return states
end

return model
