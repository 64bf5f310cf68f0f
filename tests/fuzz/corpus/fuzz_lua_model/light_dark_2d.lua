-- LightDark2D: navigate a plane in the dark, localise under a light, return
-- to the goal and declare arrival. A model that exists only in Lua.
--
-- State (x, y) in [-bound, bound]^2. Four moves of length `step` (east, west,
-- north, south) with Gaussian motion noise, and `declare`, which ends the run
-- with +100 within `goal_radius` of the origin and -100 elsewhere. Each move
-- costs 1. After a move the agent observes its position with isotropic
-- Gaussian noise whose std grows with the distance to the light, the vertical
-- line x = light_x:  σ(x) = sigma_min + sigma_slope * |x - light_x|.
-- The start is uniform on [-init_half_width, init_half_width]^2, so the agent
-- has to walk to the light (about 5 steps east), find out where it is, and
-- walk back.

local light_x = params.light_x or 5.0
local sigma_min = params.sigma_min or 0.05
local sigma_slope = params.sigma_slope or 0.5
local motion_std = params.motion_std or 0.05
local step_length = params.step or 1.0
local goal_radius = params.goal_radius or 0.5
local init_half_width = params.init_half_width or 3.0
local bound = params.bound or 10.0
local discount = params.discount or 0.95

assert(sigma_min > 0 and sigma_slope >= 0 and motion_std >= 0 and step_length > 0,
       "light_dark_2d: sigma_min and step must be positive, sigma_slope and motion_std >= 0")
assert(init_half_width <= bound, "light_dark_2d: the start box must lie inside the bound")

local abs, log, ceil, max, min = math.abs, math.log, math.ceil, math.max, math.min
local DECLARE = 5
local moves = { { 1, 0 }, { -1, 0 }, { 0, 1 }, { 0, -1 } }
local TERMINAL = bound + 1  -- both coordinates; outside the plane
local log_2pi = log(2 * math.pi)

local function sigma(x) return sigma_min + sigma_slope * abs(x - light_x) end
local function clamp(v) return max(-bound, min(bound, v)) end

-- log N(o; s, σ(x)² I) in two dimensions.
local function log_density(ox, oy, x, y)
  local sd = sigma(x)
  local dx, dy = (ox - x) / sd, (oy - y) / sd
  return -0.5 * (dx * dx + dy * dy) - 2 * log(sd) - log_2pi
end

local model = {
  name = "light_dark_2d",
  state_dim = 2,
  obs_dim = 2,
  actions = { "east", "west", "north", "south", "declare" },
  discount = discount,
  max_steps = params.max_steps or 60,
  observation_bounds = { lower = { -bound, -bound }, upper = { bound, bound } },
  -- For DESPOT: rewards lie in [-100, 100]; the blind lower-bound policy
  -- declares at once.
  reward_bounds = { min = -100.0, max = 100.0 },
  particle_lower_bound_action = DECLARE,
}

function model.initial_state(rng)
  return { (2 * rng:uniform() - 1) * init_half_width, (2 * rng:uniform() - 1) * init_half_width }
end

-- Returned tables are copied by the library as soon as a function returns,
-- so the model fills the same two tables every time instead of allocating.
local out_state, out_obs = { 0.0, 0.0 }, { 0.0, 0.0 }
local out_mean, out_std = { 0.0, 0.0 }, { 0.0, 0.0 }

function model.step(s, a, rng)
  local x, y = s[1], s[2]
  if a == DECLARE then
    local reward = (x * x + y * y <= goal_radius * goal_radius) and 100.0 or -100.0
    out_state[1], out_state[2], out_obs[1], out_obs[2] = TERMINAL, TERMINAL, 0.0, 0.0
    return out_state, out_obs, reward, true
  end
  local move = moves[a]
  local nx = clamp(x + step_length * move[1] + rng:normal(0, motion_std))
  local ny = clamp(y + step_length * move[2] + rng:normal(0, motion_std))
  local sd = sigma(nx)
  out_state[1], out_state[2] = nx, ny
  out_obs[1], out_obs[2] = rng:normal(nx, sd), rng:normal(ny, sd)
  return out_state, out_obs, -1.0, false
end

function model.predict_gaussian_observation(s_next, a)
  local x = s_next[1]
  if a == DECLARE or x == TERMINAL then return nil end
  local sd = sigma(x)
  out_mean[1], out_mean[2], out_std[1], out_std[2] = x, s_next[2], sd, sd
  return out_mean, out_std
end

function model.obs_log_density(s_next, a, o)
  if a == DECLARE or s_next[1] == TERMINAL then return 0.0 end
  return log_density(o[1], o[2], s_next[1], s_next[2])
end

function model.obs_log_density_batch(states, a, o, out)
  local n = #states
  if a == DECLARE then
    for i = 1, n do out[i] = 0.0 end
    return
  end
  local ox, oy = o[1], o[2]
  for i = 1, n do
    local s = states[i]
    local x = s[1]
    out[i] = x == TERMINAL and 0.0 or log_density(ox, oy, x, s[2])
  end
end

function model.is_terminal(s) return s[1] == TERMINAL end

function model.is_observation_informative(a) return a ~= DECLARE end

-- Fully observed estimate: the moves needed to come within the goal radius
-- (axis-aligned moves: the Manhattan distance to the goal disc, ignoring
-- motion noise), then declare.
function model.heuristic(s)
  local x, y = s[1], s[2]
  if x == TERMINAL then return 0.0 end
  local n = ceil(max(0, abs(x) + abs(y) - goal_radius) / step_length)
  local gn = discount ^ n
  return -(1 - gn) / (1 - discount) + 100 * gn
end

-- DESPOT's bounds: nothing earns more than one +100; "declare now" is worth
-- ±100 from any state.
function model.despot_upper_bound(s)
  return s[1] == TERMINAL and 0.0 or 100.0
end

function model.particle_lower_bound(s)
  local x, y = s[1], s[2]
  if x == TERMINAL then return 0.0 end
  return (x * x + y * y <= goal_radius * goal_radius) and 100.0 or -100.0
end

return model
