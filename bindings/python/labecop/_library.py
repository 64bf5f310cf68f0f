"""Finds and loads liblabecop.so.1 and declares the C functions this package calls.

Where the library is looked for, first hit wins (docs/python.md §Finding the library):
  1. the file named by the environment variable LABECOP_LIBRARY;
  2. the path that the install wrote into _paths.py, relative to this package;
  3. the build tree: a copy of the package made by the build has a _paths.py too, and a
     package run from the source tree looks in <source>/build/capi/;
  4. the system's dynamic loader (LD_LIBRARY_PATH, ldconfig).
"""
import ctypes
import os

ABI_VERSION = 1
SONAME = f"liblabecop.so.{ABI_VERSION}"
_HERE = os.path.dirname(os.path.abspath(__file__))


def _candidates():
    override = os.environ.get("LABECOP_LIBRARY")
    if override:
        yield "LABECOP_LIBRARY", override
        return
    try:
        from . import _paths  # written by the install or the build (bindings/python/CMakeLists.txt)
        yield "_paths.py", os.path.normpath(os.path.join(_HERE, _paths.LIBRARY))
    except ImportError:
        pass
    source_root = os.path.dirname(os.path.dirname(os.path.dirname(_HERE)))
    yield "source tree", os.path.join(source_root, "build", "capi", SONAME)
    yield "dynamic loader", SONAME


def _load():
    tried = []
    for origin, path in _candidates():
        if origin != "dynamic loader" and not os.path.isfile(path):
            tried.append(f"{origin}: {path} (no such file)")
            continue
        try:
            return ctypes.CDLL(path)
        except OSError as e:
            tried.append(f"{origin}: {path} ({e})")
    raise ImportError(
        "labecop: cannot load the C library " + SONAME + "; tried\n  " + "\n  ".join(tried) +
        "\nSet LABECOP_LIBRARY to the path of liblabecop.so.1 (e.g. build/capi/liblabecop.so.1)")


lib = _load()

c_double_p = ctypes.POINTER(ctypes.c_double)
c_int_p = ctypes.POINTER(ctypes.c_int)
c_size_p = ctypes.POINTER(ctypes.c_size_t)
_vp = ctypes.c_void_p


class Error(ctypes.Structure):
    _fields_ = [("code", ctypes.c_int), ("message", ctypes.c_char_p), ("file", ctypes.c_char_p),
                ("line", ctypes.c_int), ("column", ctypes.c_int)]


class ModelInfo(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("state_dim", ctypes.c_int),
                ("obs_dim", ctypes.c_int), ("num_actions", ctypes.c_int),
                ("discount", ctypes.c_double), ("max_steps", ctypes.c_int),
                ("has_heuristic", ctypes.c_int)]


class Budget(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("time_s", ctypes.c_double),
                ("episodes", ctypes.c_int64), ("steps_left", ctypes.c_int)]


class PlanStats(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("action", ctypes.c_int),
                ("episodes", ctypes.c_int64), ("terminal_samples", ctypes.c_int64),
                ("plan_time_s", ctypes.c_double), ("max_depth_reached", ctypes.c_int),
                ("fallback_action", ctypes.c_int), ("num_actions", ctypes.c_int),
                ("reused_episodes", ctypes.c_int64)]  # struct version 2


class BeliefInfo(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("particles", ctypes.c_size_t),
                ("state_dim", ctypes.c_int), ("ess", ctypes.c_double),
                ("depleted", ctypes.c_int), ("observation_ignored", ctypes.c_int)]


class Progress(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("done", ctypes.c_int64),
                ("total", ctypes.c_int64), ("failed", ctypes.c_int64),
                ("elapsed_s", ctypes.c_double), ("eta_s", ctypes.c_double),
                ("solver", ctypes.c_char_p), ("point", ctypes.c_char_p),
                ("running_mean", ctypes.c_double), ("solver_runs", ctypes.c_int64)]


class RunStats(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("new_runs", ctypes.c_int64),
                ("resumed_runs", ctypes.c_int64), ("failed_runs", ctypes.c_int64),
                ("cancelled", ctypes.c_int), ("threads", ctypes.c_int)]


PROGRESS_FN = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.POINTER(Progress), _vp)
LOG_FN = ctypes.CFUNCTYPE(None, ctypes.c_int, ctypes.c_char_p, _vp)

_I = ctypes.c_int
_SZ = ctypes.c_size_t
_S = ctypes.c_char_p
_PP = ctypes.POINTER(_vp)
_SIGNATURES = {
    "lbc_version_number": (_I, []),
    "lbc_version_string": (_S, []),
    "lbc_abi_version": (_I, []),
    "lbc_build_info": (_S, []),
    "lbc_last_error": (ctypes.POINTER(Error), []),
    "lbc_clear_error": (None, []),
    "lbc_status_name": (_S, [_I]),
    "lbc_set_log_handler": (None, [LOG_FN, _vp, _I]),
    "lbc_registry_json": (_I, [_vp, _SZ, c_size_p]),
    "lbc_rng_create": (_I, [_PP, ctypes.c_uint64]),
    "lbc_rng_free": (None, [_vp]),
    "lbc_rng_reseed": (_I, [_vp, ctypes.c_uint64]),
    "lbc_rng_uniform": (_I, [_vp, c_double_p]),
    "lbc_derive_seed": (ctypes.c_uint64, [ctypes.c_uint64, ctypes.c_uint64]),
    "lbc_model_create": (_I, [_PP, _S, _S]),
    "lbc_model_create_script": (_I, [_PP, _S, _S]),
    "lbc_model_create_script_text": (_I, [_PP, _S, _S, _S, _S]),
    "lbc_model_free": (None, [_vp]),
    "lbc_model_info_init": (_I, [ctypes.POINTER(ModelInfo), _SZ]),
    "lbc_model_get_info": (_I, [_vp, ctypes.POINTER(ModelInfo)]),
    "lbc_model_name": (_I, [_vp, _vp, _SZ, c_size_p]),
    "lbc_model_action_name": (_I, [_vp, _I, _vp, _SZ, c_size_p]),
    "lbc_model_sample_initial_state": (_I, [_vp, _vp, c_double_p, _SZ]),
    "lbc_model_step": (_I, [_vp, c_double_p, _SZ, _I, _vp, c_double_p, _SZ, c_double_p, _SZ,
                            c_double_p, c_int_p]),
    "lbc_model_obs_log_density": (_I, [_vp, c_double_p, _SZ, _I, c_double_p, _SZ, c_double_p]),
    "lbc_model_is_terminal": (_I, [_vp, c_double_p, _SZ, c_int_p]),
    "lbc_planner_create": (_I, [_PP, _vp, _S, _S, ctypes.c_uint64]),
    "lbc_planner_free": (None, [_vp]),
    "lbc_planner_reset": (_I, [_vp, _SZ]),
    "lbc_planner_set_belief": (_I, [_vp, c_double_p, _SZ, c_double_p]),
    "lbc_budget_init": (_I, [ctypes.POINTER(Budget), _SZ]),
    "lbc_planner_plan": (_I, [_vp, ctypes.POINTER(Budget), c_int_p]),
    "lbc_planner_update": (_I, [_vp, _I, c_double_p, _SZ]),
    "lbc_plan_stats_init": (_I, [ctypes.POINTER(PlanStats), _SZ]),
    "lbc_planner_get_stats": (_I, [_vp, ctypes.POINTER(PlanStats), c_double_p, c_double_p, _SZ]),
    "lbc_belief_info_init": (_I, [ctypes.POINTER(BeliefInfo), _SZ]),
    "lbc_planner_belief_info": (_I, [_vp, ctypes.POINTER(BeliefInfo)]),
    "lbc_planner_belief_particles": (_I, [_vp, c_double_p, _SZ, c_double_p, _SZ, c_size_p]),
    "lbc_experiment_open": (_I, [_PP, _S]),
    "lbc_experiment_open_text": (_I, [_PP, _S, _S]),
    "lbc_experiment_free": (None, [_vp]),
    "lbc_experiment_set": (_I, [_vp, _S]),
    "lbc_experiment_select_solver": (_I, [_vp, _S]),
    "lbc_experiment_set_output": (_I, [_vp, _S]),
    "lbc_experiment_set_resume": (_I, [_vp, _I]),
    "lbc_experiment_set_trace": (_I, [_vp, _S, ctypes.c_int64]),
    "lbc_experiment_set_threads": (_I, [_vp, ctypes.c_int64]),
    "lbc_experiment_set_runs": (_I, [_vp, ctypes.c_int64]),
    "lbc_experiment_set_seed": (_I, [_vp, ctypes.c_uint64]),
    "lbc_experiment_set_max_steps": (_I, [_vp, ctypes.c_int64]),
    "lbc_experiment_set_episodes": (_I, [_vp, ctypes.c_int64]),
    "lbc_experiment_set_time": (_I, [_vp, ctypes.c_double]),
    "lbc_experiment_set_command_line": (_I, [_vp, _S]),
    "lbc_experiment_check": (_I, [_vp, c_int_p]),
    "lbc_experiment_report": (_I, [_vp, _vp, _SZ, c_size_p]),
    "lbc_experiment_effective_config": (_I, [_vp, _vp, _SZ, c_size_p]),
    "lbc_experiment_run": (_I, [_vp, PROGRESS_FN, _vp]),
    "lbc_experiment_cancel": (_I, [_vp]),
    "lbc_experiment_summary_json": (_I, [_vp, _vp, _SZ, c_size_p]),
    "lbc_run_stats_init": (_I, [ctypes.POINTER(RunStats), _SZ]),
    "lbc_experiment_run_stats": (_I, [_vp, ctypes.POINTER(RunStats)]),
}


def _declare():
    for name, (restype, argtypes) in _SIGNATURES.items():
        function = getattr(lib, name)
        function.restype = restype
        function.argtypes = argtypes


_declare()
if lib.lbc_abi_version() != ABI_VERSION:
    raise ImportError(f"labecop: {lib._name} has ABI {lib.lbc_abi_version()}, this package needs "
                      f"{ABI_VERSION}")


def has(name):
    """True when the loaded library exports the C function name (newer ABI additions)."""
    return hasattr(lib, name)


def declare(name, restype, argtypes):
    """Declares an optional function once the caller knows the library has it."""
    function = getattr(lib, name)
    function.restype = restype
    function.argtypes = argtypes
    return function


def init(struct_type, init_function):
    """A struct of struct_type initialised by its lbc_*_init function."""
    value = struct_type()
    init_function(ctypes.byref(value), ctypes.sizeof(value))
    return value
