"""Planner: one solver instance with its search and its belief (lbc_planner)."""
import ctypes
import dataclasses
import math

from . import _library as L
from ._owned import OwnedHandle
from . import _toml
from .errors import check
from .model import doubles


@dataclasses.dataclass(frozen=True)
class PlanStats:
    """What the last plan() did; root_q[a] and root_weight[a] per action (NaN: never tried)."""
    action: int
    episodes: int
    terminal_samples: int
    plan_time_s: float
    max_depth_reached: int
    fallback_action: bool
    root_q: list
    root_weight: list
    # Stored episodes kept from the previous step by LABECOP's episode reuse (on top of
    # `episodes`); 0 for other solvers. Last, with a default, so positional use still works.
    reused_episodes: int = 0


@dataclasses.dataclass(frozen=True)
class Belief:
    """The particles (one list of state_dim values each) and their natural-log weights."""
    particles: list
    log_weights: list
    ess: float
    depleted: bool
    observation_ignored: bool

    def weights(self):
        """The normalised weights."""
        top = max(self.log_weights)
        w = [math.exp(x - top) for x in self.log_weights]
        total = sum(w)
        return [x / total for x in w]


class Planner(OwnedHandle):
    """Planner(model, "labecop", seed=1, c=20.0): the solver's parameters as keywords (nested
    ones as dicts: discretisation={"kind": "grid", "width": 1.0})."""

    _free_function = "lbc_planner_free"
    _what = "labecop.Planner: the planner"

    def __init__(self, model, solver, seed=1, **params):
        out = ctypes.c_void_p()
        check(L.lib.lbc_planner_create(ctypes.byref(out), model.handle, solver.encode(),
                                       _toml.table(params).encode(),
                                       int(seed) & 0xFFFFFFFFFFFFFFFF))
        self._handle = out.value
        self.model = model  # a Python model's callbacks must outlive the planner
        self.solver = solver

    def reset(self, particles=1000):
        """A new run: forget the search; the belief becomes `particles` samples of b0."""
        check(L.lib.lbc_planner_reset(self.handle, int(particles)))

    def plan(self, episodes=None, time_s=None, steps_left=0):
        """Plans from the current belief and returns the chosen action index. Give an episode
        budget (exactly reproducible), a time budget in seconds, or both (the first reached
        ends planning); steps_left=0 means the model's max_steps minus the steps done."""
        if not episodes and not time_s:
            raise ValueError("labecop.Planner.plan: give episodes=N or time_s=SECONDS")
        budget = L.init(L.Budget, L.lib.lbc_budget_init)
        budget.episodes = int(episodes or 0)
        budget.time_s = float(time_s or 0.0)
        budget.steps_left = int(steps_left)
        action = ctypes.c_int()
        check(L.lib.lbc_planner_plan(self.handle, ctypes.byref(budget), ctypes.byref(action)))
        return action.value

    def update(self, action, obs):
        """The system executed action and returned obs: the belief and the search follow."""
        m = self.model.obs_dim
        check(L.lib.lbc_planner_update(self.handle, int(action), doubles(obs, m, "obs"), m))

    def stats(self):
        n = self.model.num_actions
        stats = L.init(L.PlanStats, L.lib.lbc_plan_stats_init)
        q, w = (ctypes.c_double * n)(), (ctypes.c_double * n)()
        check(L.lib.lbc_planner_get_stats(self.handle, ctypes.byref(stats), q, w, n))
        return PlanStats(stats.action, stats.episodes, stats.terminal_samples, stats.plan_time_s,
                         stats.max_depth_reached, bool(stats.fallback_action), list(q), list(w),
                         stats.reused_episodes)

    def _belief_info(self):
        info = L.init(L.BeliefInfo, L.lib.lbc_belief_info_init)
        check(L.lib.lbc_planner_belief_info(self.handle, ctypes.byref(info)))
        return info

    def ess(self):
        """The belief's effective sample size."""
        return self._belief_info().ess

    def belief(self):
        info = self._belief_info()
        n, d = info.particles, info.state_dim
        states, logw = (ctypes.c_double * (n * d))(), (ctypes.c_double * n)()
        count = ctypes.c_size_t()
        check(L.lib.lbc_planner_belief_particles(self.handle, states, n * d, logw, n,
                                                 ctypes.byref(count)))
        flat = list(states)
        return Belief([flat[i * d:(i + 1) * d] for i in range(n)], list(logw), info.ess,
                      bool(info.depleted), bool(info.observation_ignored))

    def set_belief(self, particles, log_weights=None):
        """Replaces the belief by particles (rows of state_dim values) with natural-log weights
        (None: equal weights)."""
        d = self.model.state_dim
        rows = [list(p) for p in particles]
        flat = [x for row in rows for x in row]
        if any(len(row) != d for row in rows):
            raise ValueError(f"labecop.Planner.set_belief: every particle needs {d} values")
        weights = doubles(log_weights, len(rows), "log_weights") if log_weights is not None \
            else None
        check(L.lib.lbc_planner_set_belief(self.handle, (ctypes.c_double * len(flat))(*flat),
                                           len(rows), weights))
