"""Model: a labecop model (a native scenario, a Lua script, or a Python class) over lbc_model."""
import ctypes
import dataclasses
import os

from . import _library as L
from ._owned import OwnedHandle
from . import _toml
from .errors import check, read_text


@dataclasses.dataclass(frozen=True)
class ModelInfo:
    name: str
    state_dim: int
    obs_dim: int
    num_actions: int
    action_names: tuple
    discount: float
    max_steps: int
    has_heuristic: bool


@dataclasses.dataclass(frozen=True)
class StepResult:
    next_state: list
    obs: list
    reward: float
    terminal: bool

    def __iter__(self):  # next_state, obs, reward, terminal = model.step(...)
        return iter((self.next_state, self.obs, self.reward, self.terminal))


def doubles(values, length, what):
    """values (any sequence of numbers, a numpy array too) as a ctypes double array."""
    values = list(values)
    if len(values) != length:
        raise ValueError(f"labecop: {what} has {len(values)} values, the model's is {length}")
    return (ctypes.c_double * length)(*values)


class Model(OwnedHandle):
    """Make one with Model.scenario, Model.lua or Model.from_python."""

    _free_function = "lbc_model_free"
    _what = "labecop.Model: the model"

    def __init__(self, handle, keepalive=None):
        self._handle = handle
        self._keepalive = keepalive  # what the C side calls into (a Python model's callbacks)
        info = L.init(L.ModelInfo, L.lib.lbc_model_info_init)
        check(L.lib.lbc_model_get_info(handle, ctypes.byref(info)))
        name = read_text(lambda b, c, n: L.lib.lbc_model_name(handle, b, c, n))
        actions = tuple(
            read_text(lambda b, c, n, a=a: L.lib.lbc_model_action_name(handle, a, b, c, n))
            for a in range(info.num_actions))
        self.info = ModelInfo(name, info.state_dim, info.obs_dim, info.num_actions, actions,
                              info.discount, info.max_steps, bool(info.has_heuristic))

    @staticmethod
    def _create(create, *args):
        out = ctypes.c_void_p()
        check(create(ctypes.byref(out), *args))
        return out.value

    @classmethod
    def scenario(cls, name, **params):
        """A native scenario with parameters: Model.scenario("light_dark_1d", light=8.0)."""
        return cls(cls._create(L.lib.lbc_model_create, name.encode(),
                               _toml.table(params).encode()))

    @classmethod
    def lua(cls, path_or_text, params=None, options=None, name=None):
        """A Lua script model (docs/lua-models.md) from a file path or from the script's text
        (text when it has a line break). params: the script's `params` table; options: the
        engine's limits, e.g. {"memory_limit_mb": 64}."""
        params_text = _toml.table(params).encode()
        is_text = "\n" in path_or_text
        if not is_text and not options:
            return cls(cls._create(L.lib.lbc_model_create_script, os.fsencode(path_or_text),
                                   params_text))
        if not is_text:
            name = name or path_or_text
            with open(path_or_text, encoding="utf-8") as f:
                path_or_text = f.read()
        return cls(cls._create(L.lib.lbc_model_create_script_text, path_or_text.encode(),
                               name.encode() if name else None, params_text,
                               _toml.table(options).encode()))

    @classmethod
    def from_python(cls, obj):
        """A model from a Python object (docs/python.md §Python models)."""
        from .callbacks import create_python_model
        handle, keepalive = create_python_model(obj)
        return cls(handle, keepalive)

    name = property(lambda self: self.info.name)
    state_dim = property(lambda self: self.info.state_dim)
    obs_dim = property(lambda self: self.info.obs_dim)
    num_actions = property(lambda self: self.info.num_actions)
    action_names = property(lambda self: self.info.action_names)
    discount = property(lambda self: self.info.discount)
    max_steps = property(lambda self: self.info.max_steps)

    def __repr__(self):
        return f"<labecop.Model {self.name} state_dim={self.state_dim} obs_dim={self.obs_dim} " \
               f"actions={list(self.action_names)}>"

    def sample_initial_state(self, rng):
        """A state drawn from the initial belief b0 with the labecop.Rng rng."""
        state = (ctypes.c_double * self.state_dim)()
        check(L.lib.lbc_model_sample_initial_state(self.handle, rng._handle(), state,
                                                   self.state_dim))
        return list(state)

    def step(self, state, action, rng):
        """The generative step: StepResult(next_state, obs, reward, terminal)."""
        n, m = self.state_dim, self.obs_dim
        next_state, obs = (ctypes.c_double * n)(), (ctypes.c_double * max(m, 1))()
        reward, terminal = ctypes.c_double(), ctypes.c_int()
        check(L.lib.lbc_model_step(self.handle, doubles(state, n, "state"), n, int(action),
                                   rng._handle(), next_state, n, obs, m, ctypes.byref(reward),
                                   ctypes.byref(terminal)))
        return StepResult(list(next_state), list(obs)[:m], reward.value, bool(terminal.value))

    def obs_log_density(self, next_state, action, obs):
        """log Z(next_state, action, obs); -inf when impossible."""
        out = ctypes.c_double()
        check(L.lib.lbc_model_obs_log_density(
            self.handle, doubles(next_state, self.state_dim, "next_state"), self.state_dim,
            int(action), doubles(obs, self.obs_dim, "obs"), self.obs_dim, ctypes.byref(out)))
        return out.value

    def is_terminal(self, state):
        out = ctypes.c_int()
        check(L.lib.lbc_model_is_terminal(self.handle, doubles(state, self.state_dim, "state"),
                                          self.state_dim, ctypes.byref(out)))
        return bool(out.value)
