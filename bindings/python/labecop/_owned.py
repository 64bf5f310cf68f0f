"""The lifetime of one library handle, shared by Model and Planner."""
from . import _library as L


class OwnedHandle:
    """Owns one library object: freed by close(), at the end of a with block, or
    when collected. Subclasses name their free function and what they are."""

    _free_function = None  # name of the lbc_*_free function
    _what = None  # "labecop.Model: the model", for the closed-handle error
    _handle = None  # set once the C object exists; close() and __del__ need it

    def close(self):
        if self._handle:
            getattr(L.lib, self._free_function)(self._handle)
        self._handle = None

    def __del__(self):
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def handle(self):
        if not self._handle:
            raise ValueError(f"{self._what} is closed")
        return self._handle
