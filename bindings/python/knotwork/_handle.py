"""Ownership of the library's opaque handles, shared by the Python classes over them.

A handle is adopted exactly once and freed exactly once, by a ``weakref.finalize`` (when the
object is collected or at interpreter exit, whichever comes first). Immutable handles
(``kw_nurbs_curve``, ``kw_bezier_curve``) also get cloning, cached read-only arrays read with
the two-call convention, and constructors that adopt what a C function writes to ``*out``.
"""

from __future__ import annotations

import weakref
from ctypes import byref, c_size_t

import numpy as np

from ._ffi import as_double_ptr, check, lib

_BUFFER_TOO_SMALL = 101  # KW_STATUS_BUFFER_TOO_SMALL: the size answer of a two-call query


def _read_only(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


class Handle:
    """Owner of one handle. Subclasses name the C free function in ``_FREE`` and may read
    what they cache about the handle in :meth:`_describe`."""

    __slots__ = ("_handle", "_finalizer", "__weakref__")

    #: Name of the ``kw_*_free`` function of the handle type.
    _FREE = ""
    #: What the handle stands for, in the message of a NULL handle.
    _KIND = "curve"

    def _adopt(self, handle) -> None:
        """Takes ownership of a new, non-NULL handle."""
        if not handle:
            raise RuntimeError(f"knotwork returned a NULL {self._KIND} handle with status OK (a knotwork bug)")
        self._handle = handle
        self._finalizer = weakref.finalize(self, getattr(lib, self._FREE), handle)
        self._describe(handle)

    def _describe(self, handle) -> None:
        """Reads the fixed properties of a freshly adopted handle (nothing by default)."""


class SharedHandle(Handle):
    """Owner of a handle to an immutable object: cloning, pickling support through the
    subclass's ``__reduce__``, two-call array reads and handle-returning operations. ``_PTR``
    is the ctypes pointer type, ``_CLONE`` the name of the ``kw_*_clone`` function."""

    __slots__ = ("_cache",)

    _PTR = None
    _CLONE = ""

    def _adopt(self, handle) -> None:
        if handle:
            self._cache = {}
        super()._adopt(handle)

    @classmethod
    def _from_handle(cls, handle):
        """An object owning ``handle``; if adopting fails the handle is freed, not leaked."""
        self = cls.__new__(cls)
        try:
            self._adopt(handle)
        except BaseException:
            if not hasattr(self, "_finalizer"):
                getattr(lib, cls._FREE)(handle)
            raise
        return self

    @classmethod
    def _create(cls, fn, *args):
        """Calls ``fn(*args, &out)`` and adopts ``out``."""
        out = cls._PTR()
        check(fn(*args, byref(out)))
        return cls._from_handle(out)

    def _derive(self, fn, *args):
        """Calls ``fn(handle, *args, &out)`` and adopts ``out``."""
        return type(self)._create(fn, self._handle, *args)

    def _derive_pair(self, fn, *args):
        """Calls ``fn(handle, *args, &left, &right)`` and adopts both (the second is freed if
        adopting the first fails)."""
        cls = type(self)
        left, right = cls._PTR(), cls._PTR()
        check(fn(self._handle, *args, byref(left), byref(right)))
        try:
            first = cls._from_handle(left)
        except BaseException:
            getattr(lib, cls._FREE)(right)
            raise
        return first, cls._from_handle(right)

    def copy(self):
        """A new handle to the same immutable object (``kw_*_clone``); each is freed on its
        own, so the copy outlives the original."""
        return self._derive(getattr(lib, self._CLONE))

    __copy__ = copy

    def __deepcopy__(self, memo):
        return self.copy()

    def _two_call(self, fn) -> np.ndarray:
        needed = c_size_t(0)
        status = fn(self._handle, None, 0, byref(needed))
        if status not in (0, _BUFFER_TOO_SMALL):
            check(status)
        buf = np.empty(needed.value, dtype=np.float64)
        check(fn(self._handle, as_double_ptr(buf), buf.shape[0], byref(needed)))
        return buf

    def _cached(self, key, make):
        value = self._cache.get(key)
        if value is None:
            value = self._cache[key] = _read_only(make())
        return value
