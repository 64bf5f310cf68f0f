"""labecop: online POMDP planning for continuous observations, over the C ABI of
liblabecop.so.1 (docs/python.md). Standard library only (ctypes)."""
import sys as _sys


def _plot_tool_only():
    """True under `python3 -m labecop.plot`, which reads files and needs no C library."""
    argv = getattr(_sys, "orig_argv", [])
    return argv[argv.index("-m") + 1:][:1] == ["labecop.plot"] if "-m" in argv else False


try:
    from ._library import lib as _lib
except ImportError:
    if not _plot_tool_only():
        raise
else:
    from .errors import (BufferSizeError, CancelledError, ConfigError, FileError,
                         InternalError, InvalidArgumentError, LabecopError, ModelError,
                         NotFoundError, OutOfMemoryError, RunFailedError, ScriptError,
                         UnsupportedError)
    from .log import log_to_python, set_log_handler
    from .experiment import ExperimentResult, check_experiment, run_experiment
    from .model import Model, ModelInfo, StepResult
    from .planner import Belief, Planner, PlanStats
    from .rng import Rng
    from .registry import registry

__all__ = ["version", "build_info", "abi_version", "derive_seed", "registry",
           "set_log_handler", "log_to_python", "Model",
           "ModelInfo", "StepResult", "Planner", "PlanStats", "Belief", "Rng", "run_experiment",
           "check_experiment", "ExperimentResult", "LabecopError", "InternalError",
           "InvalidArgumentError", "NotFoundError", "ConfigError", "ScriptError",
           "UnsupportedError", "ModelError", "FileError", "CancelledError", "BufferSizeError",
           "OutOfMemoryError", "RunFailedError"]


def version():
    """The library's version, e.g. "0.1.0"."""
    return _lib.lbc_version_string().decode()


def build_info():
    """The library's build provenance: version, git describe, build type, compiler."""
    return _lib.lbc_build_info().decode()


def abi_version():
    return _lib.lbc_abi_version()


def derive_seed(seed, index):
    """Seed of sub-stream index of seed; the experiment runner seeds run i with
    derive_seed(seed, i), and its world with derive_seed(run seed, 1)."""
    return _lib.lbc_derive_seed(int(seed) & 0xFFFFFFFFFFFFFFFF, int(index) & 0xFFFFFFFFFFFFFFFF)
