"""Handle ownership: every handle is freed exactly once, copies outlive their originals, nothing
leaks, and interpreter shutdown with live curves is clean."""

from __future__ import annotations

import gc
import os

import numpy as np
import pytest

import knotwork
from conftest import circle_args, run_python


def _rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_dropping_a_curve_frees_its_handle():
    c = knotwork.NurbsCurve(*circle_args())
    fin = c._finalizer
    assert fin.alive
    del c
    gc.collect()
    assert not fin.alive


def test_many_curves_created_and_dropped_do_not_leak():
    n_points = 2000
    knots = np.concatenate([[0, 0, 0, 0], np.linspace(0, 1, n_points - 2)[1:-1], [1, 1, 1, 1]])
    pts = np.random.default_rng(0).normal(size=(n_points, 4))
    w = np.full(n_points, 2.0)

    def churn(count):
        for _ in range(count):
            c = knotwork.NurbsCurve(3, knots, pts, w)
            c.copy().evaluate(0.5)
            del c

    churn(200)  # warm up allocator pools
    gc.collect()
    before = _rss_bytes()
    churn(1500)  # each curve holds ~100 KiB (points, knots, span table): ~150 MiB if leaked
    gc.collect()
    grown = _rss_bytes() - before
    assert grown < 64 * 2**20, f"RSS grew by {grown / 2**20:.1f} MiB"


def test_copy_outlives_the_original():
    c = knotwork.NurbsCurve(*circle_args())
    ts = np.linspace(0, 1, 77)
    expected = c.evaluate(ts)
    d = c.copy()
    fin = c._finalizer
    del c
    gc.collect()
    assert not fin.alive
    np.testing.assert_array_equal(d.evaluate(ts), expected)
    assert d.is_rational and d.knots.shape == (12,)
    e = d.copy()
    del d
    gc.collect()
    np.testing.assert_array_equal(e.evaluate(ts), expected)


def test_arrays_outlive_their_curve():
    c = knotwork.NurbsCurve(*circle_args())
    k, p, w = c.knots, c.points, c.weights
    del c
    gc.collect()
    assert k.shape == (12,) and p.shape == (9, 2) and w.shape == (9,)
    assert k[-1] == 1.0


def test_curves_in_reference_cycles_are_freed():
    class Holder:
        pass

    fins = []
    for _ in range(50):
        h = Holder()
        h.curve = knotwork.NurbsCurve(*circle_args())
        h.me = h
        fins.append(h.curve._finalizer)
        del h
    gc.collect()
    assert not any(f.alive for f in fins)


SHUTDOWN_SCRIPT = r"""
import gc, sys, threading, numpy as np, knotwork
s = np.sqrt(0.5)
args = (2, [0, 0, 0, .25, .25, .5, .5, .75, .75, 1, 1, 1],
        [[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1], [1, 0]],
        [1, s, 1, s, 1, s, 1, s, 1])
keep = [knotwork.NurbsCurve(*args) for _ in range(100)]   # module globals alive at exit
copies = [c.copy() for c in keep]
class Cycle:
    pass
for _ in range(20):                                        # garbage cycles left for shutdown
    o = Cycle(); o.c = knotwork.NurbsCurve(*args); o.o = o
class Late:
    curve = knotwork.NurbsCurve(*args)                     # class attribute
    def __del__(self):                                     # a __del__ that runs late
        try:
            self.curve.evaluate(0.3)
        except Exception:
            pass
late = Late()
big = keep[0].evaluate(np.linspace(0, 1, 200_000))         # the parallel path ran
t = threading.Thread(target=lambda: [c.evaluate(0.2) for c in copies], daemon=True)
t.start(); t.join()
gc.disable()
print("ok", big.shape)
{exit}
"""


@pytest.mark.parametrize("exit", ["", "sys.exit(0)", "import os; os._exit(0)"])
def test_interpreter_shutdown_with_live_curves(exit):
    proc = run_python(SHUTDOWN_SCRIPT.replace("{exit}", exit))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "ok (200000, 2)"
    assert proc.stderr == ""


def test_free_null_is_a_noop():
    knotwork._ffi.lib.kw_nurbs_curve_free(None)
