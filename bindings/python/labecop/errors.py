"""Library errors as Python exceptions: one class per LBC_E* status (docs/python.md §Errors)."""
import ctypes

from ._library import lib


class LabecopError(Exception):
    """A failed labecop call: code (an LBC_E* value), status (its name), message, and the
    file, line and column of the TOML or Lua text it concerns (None / 0 when none applies)."""

    def __init__(self, code, message, file=None, line=0, column=0):
        super().__init__(message)
        self.code = code
        self.status = lib.lbc_status_name(code).decode()
        self.message = message
        self.file = file
        self.line = line
        self.column = column

    def __str__(self):
        return f"{self.status}: {self.message}"


class InternalError(LabecopError):
    """LBC_EINTERNAL: an unexpected failure inside the library (a bug)."""


class InvalidArgumentError(LabecopError, ValueError):
    """LBC_EINVAL: a bad argument (wrong length, action out of range, no belief yet)."""


class NotFoundError(LabecopError, LookupError):
    """LBC_ENOTFOUND: an unknown scenario, solver or solver label, or a missing file."""


class ConfigError(LabecopError):
    """LBC_ECONFIG: malformed or ill-typed configuration or parameter text."""


class ScriptError(LabecopError):
    """LBC_ESCRIPT: a Lua script failed."""


class UnsupportedError(LabecopError):
    """LBC_EUNSUPPORTED: the model lacks what the solver needs, or the build lacks Lua."""


class ModelError(LabecopError):
    """LBC_EMODEL: the model failed: a NaN, a bad density, or a Python model's exception
    (then the message holds its traceback)."""


class FileError(LabecopError):
    """LBC_EIO: a file could not be read or written."""


class CancelledError(LabecopError):
    """LBC_ECANCELLED: the experiment was stopped; .result holds the runs that finished."""
    result = None


class BufferSizeError(LabecopError):
    """LBC_EBUFSIZE: a buffer was too small (the package retries, so you should not see it)."""


class OutOfMemoryError(LabecopError, MemoryError):
    """LBC_ENOMEM."""


class RunFailedError(LabecopError):
    """LBC_ERUNFAILED: the experiment finished but some runs failed; .result holds every run
    (the failed ones with their "error" field)."""
    result = None


_BY_CODE = {-1: InternalError, -2: InvalidArgumentError, -3: NotFoundError, -4: ConfigError,
            -5: ScriptError, -6: UnsupportedError, -7: ModelError, -8: FileError,
            -9: CancelledError, -10: BufferSizeError, -11: OutOfMemoryError, -12: RunFailedError}


def _text(raw):
    return raw.decode("utf-8", "replace") if raw else None


def last_error(status):
    """The exception for status, with this thread's lbc_last_error."""
    e = lib.lbc_last_error().contents
    code = status
    message = _text(e.message) or lib.lbc_status_name(status).decode()
    return _BY_CODE.get(code, LabecopError)(code, message, _text(e.file), e.line, e.column)


def check(status):
    """Raises the exception of a nonzero status; returns None on LBC_OK."""
    if status != 0:
        raise last_error(status)


def read_text(call):
    """Text from a caller-buffer function: call(buf, capacity, needed_p) -> status."""
    needed = ctypes.c_size_t(0)
    status = call(None, 0, ctypes.byref(needed))
    if status not in (0, -10):
        raise last_error(status)
    while True:
        buf = ctypes.create_string_buffer(max(needed.value, 1))
        status = call(buf, len(buf), ctypes.byref(needed))
        if status == -10:  # it grew between the calls
            continue
        check(status)
        return buf.value.decode("utf-8", "replace")
