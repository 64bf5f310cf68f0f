"""Model.from_python: a Python object as an lbc_model of host callbacks (docs/python.md §Python
models). Each method the object defines becomes one C callback through a ctypes trampoline;
an optional callback is given to the library only when the object has that method."""
import ctypes
import traceback

from . import _library as L
from .errors import check
from .rng import Rng

_D = ctypes.POINTER(ctypes.c_double)
_I = ctypes.POINTER(ctypes.c_int)
_int, _vp, _sz = ctypes.c_int, ctypes.c_void_p, ctypes.c_size_t
F = ctypes.CFUNCTYPE
SAMPLE_INITIAL_STATE = F(_int, _vp, _vp, _D)
STEP = F(_int, _vp, _D, _int, _vp, _D, _D, _D, _I)
OBS_LOG_DENSITY = F(_int, _vp, _D, _int, _D, _D)
OBS_LOG_DENSITY_BATCH = F(_int, _vp, _D, _sz, _int, _D, _D)
PREDICT_GAUSSIAN = F(_int, _vp, _D, _int, _D, _D, _I)
IS_TERMINAL = F(_int, _vp, _D, _I)
HEURISTIC = F(_int, _vp, _D, _int, _int, _D)
ROLLOUT_ACTION = F(_int, _vp, _D, _vp, _I)
STATE_VALUE = F(_int, _vp, _D, _D)
SAMPLE_CONSISTENT = F(_int, _vp, _int, _D, _sz, _vp, _D, ctypes.POINTER(_sz))
PAYLOAD_CLONE = F(_vp, _vp)
PAYLOAD_FREE = F(None, _vp)


class Callbacks(ctypes.Structure):
    """lbc_model_callbacks of labecop.h, field by field."""
    _fields_ = [
        ("struct_size", ctypes.c_uint32), ("name", ctypes.c_char_p), ("state_dim", _int),
        ("obs_dim", _int), ("num_actions", _int),
        ("action_names", ctypes.POINTER(ctypes.c_char_p)), ("discount", ctypes.c_double),
        ("max_steps", _int),
        ("sample_initial_state", SAMPLE_INITIAL_STATE), ("step", STEP),
        ("obs_log_density", OBS_LOG_DENSITY), ("obs_log_density_batch", OBS_LOG_DENSITY_BATCH),
        ("predict_gaussian_observation", PREDICT_GAUSSIAN), ("is_terminal", IS_TERMINAL),
        ("heuristic", HEURISTIC), ("rollout_action", ROLLOUT_ACTION),
        ("despot_upper_bound", STATE_VALUE), ("particle_lower_bound", STATE_VALUE),
        ("sample_consistent_states", SAMPLE_CONSISTENT), ("payload_clone", PAYLOAD_CLONE),
        ("payload_free", PAYLOAD_FREE),
        ("has_reward_bounds", _int), ("reward_min", ctypes.c_double),
        ("reward_max", ctypes.c_double), ("particle_lower_bound_action", _int),
        ("deterministic_transitions", _int), ("observation_informative", _I),
        ("observation_lo", _D), ("observation_hi", _D)]


def _fail(what):
    """Reports the exception being handled to the library; the callback then returns 1."""
    text = f"{what} raised:\n{traceback.format_exc()}".rstrip()
    try:
        _set_error(text.encode("utf-8", "replace"))
    except BaseException:  # nothing may escape into C, not even a failed report
        pass
    return 1


def _store(values, out, n, what):
    """Writes n numbers (or one number when n is 1) into the C array out."""
    if n == 1 and not hasattr(values, "__len__"):
        out[0] = values
        return
    if len(values) != n:
        raise ValueError(f"{what} has {len(values)} values, the model declares {n}")
    for i in range(n):
        out[i] = values[i]


def _trampolines(obj, d, m):
    """The C callbacks of obj's methods: {field: ctypes function}."""
    made = {}

    def method(name):
        return getattr(obj, name, None)

    # One view for every call: the library serialises this model's callbacks (no
    # payload_clone), so no two calls use it at once; it is invalid between calls.
    rng = Rng._borrow(None)

    initial_state, step, density = obj.initial_state, obj.step, obj.obs_log_density

    def c_initial(_payload, rng_ptr, out):
        rng._ptr = rng_ptr
        try:
            _store(initial_state(rng), out, d, "initial_state's state")
            return 0
        except BaseException:
            return _fail("initial_state")
        finally:
            rng._ptr = None
    made["sample_initial_state"] = SAMPLE_INITIAL_STATE(c_initial)

    def c_step(_payload, s, a, rng_ptr, s_next, o, reward, terminal):
        rng._ptr = rng_ptr
        try:
            next_state, obs, r, done = step(s[:d], a, rng)
            _store(next_state, s_next, d, "step's next_state")
            _store(obs, o, m, "step's observation")
            reward[0] = r
            terminal[0] = 1 if done else 0
            return 0
        except BaseException:
            return _fail("step")
        finally:
            rng._ptr = None
    made["step"] = STEP(c_step)

    def c_density(_payload, s, a, o, out):
        try:
            out[0] = density(s[:d], a, o[:m])
            return 0
        except BaseException:
            return _fail("obs_log_density")
    made["obs_log_density"] = OBS_LOG_DENSITY(c_density)

    batch = method("obs_log_density_batch")
    if batch:
        def c_batch(_payload, states, n, a, o, out):
            try:
                flat = states[:n * d]
                _store(batch([flat[i * d:(i + 1) * d] for i in range(n)], a, o[:m]), out, n,
                       "obs_log_density_batch's result")
                return 0
            except BaseException:
                return _fail("obs_log_density_batch")
        made["obs_log_density_batch"] = OBS_LOG_DENSITY_BATCH(c_batch)

    gaussian = method("predict_gaussian_observation")
    if gaussian:
        def c_gaussian(_payload, s, a, mean, std, is_gaussian):
            try:
                prediction = gaussian(s[:d], a)
                if prediction is None:
                    is_gaussian[0] = 0
                    return 0
                _store(prediction[0], mean, m, "predict_gaussian_observation's mean")
                _store(prediction[1], std, m, "predict_gaussian_observation's std")
                is_gaussian[0] = 1
                return 0
            except BaseException:
                return _fail("predict_gaussian_observation")
        made["predict_gaussian_observation"] = PREDICT_GAUSSIAN(c_gaussian)

    terminal_of = method("is_terminal")
    if terminal_of:
        def c_is_terminal(_payload, s, out):
            try:
                out[0] = 1 if terminal_of(s[:d]) else 0
                return 0
            except BaseException:
                return _fail("is_terminal")
        made["is_terminal"] = IS_TERMINAL(c_is_terminal)

    heuristic = method("heuristic")
    if heuristic:
        def c_heuristic(_payload, s, prev_action, depth, out):
            try:
                out[0] = heuristic(s[:d], prev_action, depth)
                return 0
            except BaseException:
                return _fail("heuristic")
        made["heuristic"] = HEURISTIC(c_heuristic)

    rollout = method("rollout_action")
    if rollout:
        def c_rollout(_payload, s, rng_ptr, out):
            rng._ptr = rng_ptr
            try:
                out[0] = rollout(s[:d], rng)
                return 0
            except BaseException:
                return _fail("rollout_action")
            finally:
                rng._ptr = None
        made["rollout_action"] = ROLLOUT_ACTION(c_rollout)

    for field in ("despot_upper_bound", "particle_lower_bound"):
        bound = method(field)
        if bound:
            def c_bound(_payload, s, out, bound=bound, field=field):
                try:
                    out[0] = bound(s[:d])
                    return 0
                except BaseException:
                    return _fail(field)
            made[field] = STATE_VALUE(c_bound)

    consistent = method("sample_consistent_states")
    if consistent:
        def c_consistent(_payload, a, o, n, rng_ptr, out, written):
            rng._ptr = rng_ptr
            try:
                states = list(consistent(a, o[:m], n, rng))
                if len(states) > n:
                    raise ValueError(f"sample_consistent_states returned {len(states)} states, "
                                     f"at most n = {n} fit")
                for k, state in enumerate(states):
                    row = [state] if d == 1 and not hasattr(state, "__len__") else state
                    if len(row) != d:
                        raise ValueError(f"sample_consistent_states' state {k} has {len(row)} "
                                         f"values, the model declares {d}")
                    for i in range(d):
                        out[k * d + i] = row[i]
                written[0] = len(states)
                return 0
            except BaseException:
                return _fail("sample_consistent_states")
            finally:
                rng._ptr = None
        made["sample_consistent_states"] = SAMPLE_CONSISTENT(c_consistent)
    return made


def _attribute(obj, name, kind, default=None):
    value = getattr(obj, name, default)
    if value is None:
        raise TypeError(f"labecop.Model.from_python: {type(obj).__name__} needs the attribute "
                        f"{name} ({kind})")
    return value


def _description(obj, cb, keep):
    """The table's description fields from obj's attributes; the C arrays go into keep."""
    for name in ("initial_state", "step", "obs_log_density"):
        if not callable(getattr(obj, name, None)):
            raise TypeError(f"labecop.Model.from_python: {type(obj).__name__} needs the method "
                            f"{name} (docs/python.md §Python models)")
    actions = _attribute(obj, "actions", "a list of action names, or their number")
    names = [str(a) for a in actions] if not isinstance(actions, int) else \
        [f"a{i}" for i in range(actions)]
    cb.name = str(getattr(obj, "name", type(obj).__name__)).encode()
    cb.state_dim = int(_attribute(obj, "state_dim", "an int"))
    cb.obs_dim = int(_attribute(obj, "obs_dim", "an int"))
    cb.num_actions = len(names)
    keep["action_names"] = (ctypes.c_char_p * len(names))(*[n.encode() for n in names])
    cb.action_names = keep["action_names"]
    cb.discount = float(_attribute(obj, "discount", "a float in (0, 1]"))
    cb.max_steps = int(getattr(obj, "max_steps", 100))

    bounds = getattr(obj, "reward_bounds", None)
    if bounds is not None:
        cb.has_reward_bounds, (cb.reward_min, cb.reward_max) = 1, bounds
    cb.particle_lower_bound_action = int(getattr(obj, "particle_lower_bound_action", 0))
    cb.deterministic_transitions = 1 if getattr(obj, "deterministic_transitions", False) else 0
    informative = getattr(obj, "observation_informative", None)
    if informative is not None:
        keep["informative"] = (ctypes.c_int * cb.num_actions)(*[1 if x else 0
                                                                for x in informative])
        cb.observation_informative = keep["informative"]
    observation_bounds = getattr(obj, "observation_bounds", None)
    if observation_bounds is not None:
        lo, hi = observation_bounds
        keep["lo"] = (ctypes.c_double * cb.obs_dim)(*lo)
        keep["hi"] = (ctypes.c_double * cb.obs_dim)(*hi)
        cb.observation_lo, cb.observation_hi = keep["lo"], keep["hi"]


def create_python_model(obj):
    """(lbc_model handle, what must stay alive while the C side can call back)."""
    if not L.has("lbc_model_create_callbacks"):
        raise NotImplementedError("labecop.Model.from_python needs lbc_model_create_callbacks "
                                  "(a newer liblabecop.so.1)")
    cb = L.init(Callbacks, _init)
    keep = {"object": obj, "table": cb}
    _description(obj, cb, keep)
    functions = _trampolines(obj, cb.state_dim, cb.obs_dim)
    for field, function in functions.items():
        setattr(cb, field, function)
    keep["functions"] = functions
    out = ctypes.c_void_p()
    check(_create(ctypes.byref(out), ctypes.byref(cb), None))
    return out.value, keep


if L.has("lbc_model_create_callbacks"):
    _init = L.declare("lbc_model_callbacks_init", ctypes.c_int,
                      [ctypes.POINTER(Callbacks), ctypes.c_size_t])
    _create = L.declare("lbc_model_create_callbacks", ctypes.c_int,
                        [ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(Callbacks), _vp])
    _set_error = L.declare("lbc_callback_set_error", None, [ctypes.c_char_p])
else:
    _init = _create = _set_error = None
