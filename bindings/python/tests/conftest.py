"""Shared fixtures. The tests import the package from this source tree (bindings/python),
whatever else is installed, and compare it with the C library reached through an independent
set of raw ctypes declarations (``raw``)."""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
import sys
from ctypes import POINTER, byref, c_char, c_double, c_int, c_size_t, c_void_p

import numpy as np
import pytest

PKG_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # bindings/python
REPO_ROOT = os.path.dirname(os.path.dirname(PKG_ROOT))
HEADER = os.path.join(REPO_ROOT, "include", "knotwork.h")

if sys.path[:1] != [PKG_ROOT]:
    sys.path.insert(0, PKG_ROOT)

import knotwork  # noqa: E402


class Raw:
    """The C functions the tests call directly, declared here independently of the package
    (handles as void pointers), so the package's messages can be checked against the C ones."""

    def __init__(self, path: str):
        self.lib = lib = ctypes.CDLL(path)
        dp = POINTER(c_double)
        lib.kw_nurbs_curve_new.argtypes = [c_size_t, c_size_t, dp, c_size_t, dp, c_size_t, dp, c_size_t, POINTER(c_void_p)]
        lib.kw_nurbs_curve_new.restype = c_int
        lib.kw_nurbs_curve_free.argtypes = [c_void_p]
        lib.kw_nurbs_curve_free.restype = None
        lib.kw_nurbs_curve_evaluate.argtypes = [c_void_p, c_double, dp, c_size_t]
        lib.kw_nurbs_curve_evaluate.restype = c_int
        lib.kw_nurbs_curve_evaluate_many.argtypes = [c_void_p, dp, c_size_t, dp, c_size_t]
        lib.kw_nurbs_curve_evaluate_many.restype = c_int
        lib.kw_nurbs_curve_derivatives.argtypes = [c_void_p, c_double, c_size_t, dp, c_size_t]
        lib.kw_nurbs_curve_derivatives.restype = c_int
        lib.kw_last_error_message.argtypes = [POINTER(c_char), c_size_t, POINTER(c_size_t)]
        lib.kw_last_error_message.restype = c_int

    def message(self) -> str:
        needed = c_size_t(0)
        self.lib.kw_last_error_message(None, 0, byref(needed))
        buf = ctypes.create_string_buffer(needed.value)
        assert self.lib.kw_last_error_message(buf, needed.value, byref(needed)) == 0
        return buf.value.decode()

    @staticmethod
    def _arr(a):
        a = np.ascontiguousarray(a, dtype=np.float64)
        return a, a.ctypes.data_as(POINTER(c_double))

    def new(self, degree, knots, points, weights=None):
        """``(status, message)`` of kw_nurbs_curve_new for these inputs (points (n, dim))."""
        k, kp = self._arr(knots)
        p = np.ascontiguousarray(points, dtype=np.float64)
        if p.ndim == 1:
            p = p.reshape(-1, 1)
        p, pp = self._arr(p)
        if weights is None:
            w, wp, wn = None, None, 0
        else:
            w, wp = self._arr(weights)
            wn = w.shape[0]
        out = c_void_p()
        status = self.lib.kw_nurbs_curve_new(p.shape[1], degree, kp, k.shape[0], pp, p.shape[0], wp, wn, byref(out))
        if status == 0:
            self.lib.kw_nurbs_curve_free(out)
            return 0, ""
        return status, self.message()

    def handle(self, degree, knots, points, weights=None):
        k, kp = self._arr(knots)
        p, pp = self._arr(points)
        w, wp = (None, None) if weights is None else self._arr(weights)
        out = c_void_p()
        assert self.lib.kw_nurbs_curve_new(
            p.shape[1], degree, kp, k.shape[0], pp, p.shape[0], wp, 0 if w is None else w.shape[0], byref(out)
        ) == 0
        return out

    def evaluate(self, h, t, dim):
        out = np.zeros(dim)
        s = self.lib.kw_nurbs_curve_evaluate(h, t, out.ctypes.data_as(POINTER(c_double)), dim)
        return (s, self.message()) if s else (0, out)

    def evaluate_many(self, h, ts, dim, fill=0.0):
        ts, tp = self._arr(ts)
        out = np.full(ts.shape[0] * dim, fill)
        s = self.lib.kw_nurbs_curve_evaluate_many(h, tp, ts.shape[0], out.ctypes.data_as(POINTER(c_double)), out.size)
        return s, (self.message() if s else ""), out

    def derivatives(self, h, t, order, dim):
        out = np.zeros((order + 1) * dim)
        s = self.lib.kw_nurbs_curve_derivatives(h, t, order, out.ctypes.data_as(POINTER(c_double)), out.size)
        return (s, self.message()) if s else (0, out)


@pytest.fixture(scope="session")
def raw():
    return Raw(knotwork.library_path())


def circle_args(dimension: int = 2):
    """The exact unit circle as a degree-2 NURBS with 9 control points (The NURBS Book §7.5)."""
    s = np.sqrt(2.0) / 2.0
    knots = [0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1]
    pts = np.array([[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]], dtype=float)
    if dimension == 3:
        pts = np.column_stack([pts, np.full(9, 0.5)])
    weights = [1, s, 1, s, 1, s, 1, s, 1]
    return 2, knots, pts, weights


@pytest.fixture
def circle():
    return knotwork.NurbsCurve(*circle_args())


@pytest.fixture
def cubic():
    """A polynomial cubic B-spline in 3-D with a non-uniform, clamped knot vector."""
    knots = [0, 0, 0, 0, 0.2, 0.5, 0.5, 0.9, 1, 1, 1, 1]
    rng = np.random.default_rng(7)
    pts = rng.uniform(-2, 2, size=(8, 3))
    return knotwork.NurbsCurve(3, knots, pts)


def clean_env(**extra) -> dict:
    """The environment for a child interpreter, without anything that steers discovery."""
    env = dict(os.environ)
    for key in ("KNOTWORK_LIBRARY", "CARGO_TARGET_DIR", "PYTHONPATH", "LD_LIBRARY_PATH"):
        env.pop(key, None)
    env.update({k: v for k, v in extra.items() if v is not None})
    return env


def run_python(code: str, pythonpath: str = PKG_ROOT, cwd: str | None = None, **env) -> subprocess.CompletedProcess:
    """Runs ``code`` in a fresh interpreter that imports knotwork from ``pythonpath``."""
    return subprocess.run(
        [sys.executable, "-c", code],
        env=clean_env(PYTHONPATH=pythonpath, **env),
        cwd=cwd or os.path.dirname(REPO_ROOT),
        capture_output=True,
        text=True,
        timeout=300,
    )


def copy_package(dest_parent: str) -> str:
    """Copies the package sources (no bundled library, no recorded path) under
    ``dest_parent``; returns the directory to put on PYTHONPATH."""
    dest = os.path.join(dest_parent, "knotwork")
    shutil.copytree(
        os.path.join(PKG_ROOT, "knotwork"),
        dest,
        ignore=shutil.ignore_patterns("__pycache__", "_libpath.py", "libknotwork.so*", "*.dylib", "*.dll"),
    )
    return dest_parent
