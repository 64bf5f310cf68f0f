"""Rng: a Python view of an lbc_rng, the library's seeded generator (xoshiro256**).

The draws equal the native scenarios' draws (core/include/labecop/rng.hpp): integer() is
Lemire's multiply-and-reject over the 64-bit stream, normal() the library's Box-Muller, so a
Python model that draws as a native one does gets the same numbers."""
import ctypes

from . import _library as L
from .errors import check

_normal = L.declare("lbc_rng_normal", ctypes.c_int, [ctypes.c_void_p, L.c_double_p]) \
    if L.has("lbc_rng_normal") else None
_uint64 = L.declare("lbc_rng_uint64", ctypes.c_int,
                    [ctypes.c_void_p, ctypes.POINTER(ctypes.c_uint64)]) \
    if L.has("lbc_rng_uint64") else None
_integer = L.declare("lbc_rng_integer", ctypes.c_int,
                     [ctypes.c_void_p, ctypes.c_int64, ctypes.c_int64,
                      ctypes.POINTER(ctypes.c_int64)]) if L.has("lbc_rng_integer") else None


class Rng:
    """Rng(seed) owns a generator; inside a model callback the rng argument is an Rng that
    borrows the library's generator and is valid only during that call."""
    __slots__ = ("_ptr", "_owned", "_out", "_out_u64", "_out_i64")

    def __init__(self, seed=1):
        self._ptr = None
        ptr = ctypes.c_void_p()
        check(L.lib.lbc_rng_create(ctypes.byref(ptr), int(seed) & 0xFFFFFFFFFFFFFFFF))
        self._ptr, self._owned = ptr.value, True
        self._out = ctypes.c_double()
        self._out_u64 = ctypes.c_uint64()
        self._out_i64 = ctypes.c_int64()

    @classmethod
    def _borrow(cls, ptr):
        rng = cls.__new__(cls)
        rng._ptr, rng._owned = ptr, False
        rng._out = ctypes.c_double()
        rng._out_u64 = ctypes.c_uint64()
        rng._out_i64 = ctypes.c_int64()
        return rng

    def _handle(self):
        if not self._ptr:
            raise RuntimeError("labecop.Rng: this generator belonged to a finished callback "
                               "(keep no reference to the rng argument after the call)")
        return self._ptr

    def close(self):
        if self._owned and self._ptr:
            L.lib.lbc_rng_free(self._ptr)
        self._ptr = None

    def __del__(self):
        self.close()

    def reseed(self, seed):
        check(L.lib.lbc_rng_reseed(self._handle(), int(seed) & 0xFFFFFFFFFFFFFFFF))

    def uniform(self, low=0.0, high=1.0):
        """A uniform draw in [low, high) (53 random bits)."""
        check(L.lib.lbc_rng_uniform(self._handle(), ctypes.byref(self._out)))
        u = self._out.value
        return u if low == 0.0 and high == 1.0 else low + (high - low) * u

    def normal(self, mean=0.0, std=1.0):
        """mean + std * a standard normal draw, as the native models' rng.normal(mean, std)."""
        if _normal is None:
            raise NotImplementedError("labecop.Rng.normal needs lbc_rng_normal (a newer library)")
        check(_normal(self._handle(), ctypes.byref(self._out)))
        return mean + std * self._out.value

    def uint64(self):
        """The next 64 bits of the stream."""
        if _uint64 is None:
            raise NotImplementedError("labecop.Rng.uint64 needs lbc_rng_uint64 (a newer library)")
        check(_uint64(self._handle(), ctypes.byref(self._out_u64)))
        return self._out_u64.value

    def below(self, n):
        """A uniform integer in [0, n), n > 0 (Lemire's method, as the native Rng::below)."""
        if n <= 0:
            raise ValueError(f"labecop.Rng.below: n must be positive, got {n}")
        m = self.uint64() * n
        low = m & 0xFFFFFFFFFFFFFFFF
        if low < n:
            threshold = (-n % (1 << 64)) % n
            while low < threshold:
                m = self.uint64() * n
                low = m & 0xFFFFFFFFFFFFFFFF
        return m >> 64

    def integer(self, low, high):
        """A uniform integer in [low, high], both included (the native Rng::integer)."""
        if _integer is None or not -2**63 <= low <= high < 2**63:
            return low + self.below(high - low + 1)
        check(_integer(self._handle(), low, high, ctypes.byref(self._out_i64)))
        return self._out_i64.value

    def integers(self, low, high=None):
        """A uniform integer in [low, high), or [0, low) without high (numpy's convention)."""
        if high is None:
            low, high = 0, low
        return low + self.below(high - low)
