"""LightDark1D as a Python model: scenarios/light_dark_1d/light_dark_1d.cpp with its default
parameters, draw for draw and operation for operation, so plans equal the native model's."""
import bisect
import math

HALF_LOG_2PI = 0.91893853320467274178
MOVES = (-10, -1, 0, 1, 10)
DECLARE = 2  # the index of the move 0


class LightDark1D:
    name = "light_dark_1d_py"
    state_dim = 1
    obs_dim = 1
    actions = ["-10", "-1", "0", "+1", "+10"]
    discount = 0.95
    max_steps = 100
    reward_bounds = (-100.0, 100.0)
    deterministic_transitions = True
    observation_informative = [a != DECLARE for a in range(5)]
    particle_lower_bound_action = DECLARE

    def __init__(self, light=10.0, sigma_min=1e-4, init_min=-30, init_max=30, clamp=60):
        self.light, self.sigma_min = light, sigma_min
        self.init_min, self.init_max, self.clamp = init_min, init_max, clamp
        self.terminal = float(clamp + 1)
        self.observation_bounds = ([-float(clamp)], [float(clamp)])
        self.value = self._fully_observed_values()

    def _fully_observed_values(self):
        """V*(s): the fewest moves n to 0, then declare (breadth-first from 0)."""
        width, c = 2 * self.clamp + 1, self.clamp
        predecessors = [[] for _ in range(width)]
        for s in range(-c, c + 1):
            for move in MOVES:
                if move != 0:
                    predecessors[min(max(s + move, -c), c) + c].append(s)
        moves = [-1] * width
        moves[c] = 0
        queue = [0]
        for s in queue:
            for p in predecessors[s + c]:
                if moves[p + c] < 0:
                    moves[p + c] = moves[s + c] + 1
                    queue.append(p)
        g = self.discount
        return [-(1.0 - g ** n) / (1.0 - g) + 100.0 * g ** n for n in moves]

    def sigma(self, s):
        return abs(s - self.light) + self.sigma_min

    def initial_state(self, rng):
        return [float(rng.integer(self.init_min, self.init_max))]

    def step(self, state, action, rng):
        s = state[0]
        if action == DECLARE:
            return [self.terminal], [0.0], (100.0 if s == 0.0 else -100.0), True
        s_next = min(max(s + MOVES[action], -float(self.clamp)), float(self.clamp))
        return [s_next], [rng.normal(s_next, self.sigma(s_next))], -1.0, False

    def obs_log_density(self, next_state, action, obs):
        s = next_state[0]
        if action == DECLARE or s == self.terminal:
            return 0.0
        sd = self.sigma(s)
        z = (obs[0] - s) / sd
        return -0.5 * z * z - math.log(sd) - HALF_LOG_2PI

    def is_terminal(self, state):
        return state[0] == self.terminal

    def fully_observed_value(self, s):
        return 0.0 if s == self.terminal else self.value[round(s) + self.clamp]

    def heuristic(self, state, prev_action, depth):
        return self.fully_observed_value(state[0])

    def despot_upper_bound(self, state):
        return 0.0 if state[0] == self.terminal else 100.0

    def particle_lower_bound(self, state):
        if state[0] == self.terminal:
            return 0.0
        return 100.0 if state[0] == 0.0 else -100.0

    def sample_consistent_states(self, action, obs, n, rng):
        if action == DECLARE:
            return []
        logw = [self.obs_log_density([float(i - self.clamp)], action, obs)
                for i in range(len(self.value))]
        top = max(logw)
        if not math.isfinite(top):
            return []
        cumulative, total = [], 0.0
        for x in logw:
            total += math.exp(x - top)
            cumulative.append(total)
        out = []
        for _ in range(n):
            i = min(bisect.bisect_right(cumulative, rng.uniform() * total), len(cumulative) - 1)
            out.append([float(i - self.clamp)])
        return out


class GaussianLightDark1D(LightDark1D):
    """With the Gaussian prediction that LABECOP caches (docs/solvers.md, LABECOP)."""

    def predict_gaussian_observation(self, next_state, action):
        s = next_state[0]
        if action == DECLARE or s == self.terminal:
            return None
        return [s], [self.sigma(s)]


class BatchedLightDark1D(GaussianLightDark1D):
    """With the batched density too, as the native model has."""

    def obs_log_density_batch(self, states, action, obs):
        if action == DECLARE:
            return [0.0] * len(states)
        o, out = obs[0], []
        for (s,) in states:
            sd = abs(s - self.light) + self.sigma_min
            z = (o - s) / sd
            out.append(0.0 if s == self.terminal else -0.5 * z * z - math.log(sd) - HALF_LOG_2PI)
        return out
