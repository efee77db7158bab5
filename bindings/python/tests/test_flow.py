"""Curve-shortening flow: shrinking circles r(t) = sqrt(r0^2 - 2t) with refinement, the
Gage–Hamilton area rate 2π, monotone length, re-sampling, and bad input."""

import numpy as np
import pytest

import knotwork


def circle(n, r=1.0, dim=2):
    a = 2 * np.pi * np.arange(n) / n
    p = np.zeros((n, dim))
    p[:, 0], p[:, 1] = r * np.cos(a), r * np.sin(a)
    return p


def shoelace(p):
    x, y = p[:, 0], p[:, 1]
    return 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)


def length(p):
    return np.sum(np.linalg.norm(np.roll(p, -1, axis=0) - p, axis=1))


def test_circle_shrinks_and_converges():
    time = 0.3
    exact = np.sqrt(1 - 2 * time)
    errors = []
    for n in [32, 64]:
        q = knotwork.curve_shortening_flow(circle(n), time)
        assert q.shape == (n, 2)
        errors.append(np.max(np.abs(np.linalg.norm(q, axis=1) - exact)))
    # Euler error, Δt ∝ h^2 ∝ 1/n^2: about 4x smaller per doubling.
    assert 3.5 <= errors[0] / errors[1] <= 4.5
    assert errors[1] <= 1e-3
    q3 = knotwork.curve_shortening_flow(circle(64, dim=3), time, resample=True)
    assert np.max(np.abs(np.linalg.norm(q3, axis=1) - exact)) == pytest.approx(errors[1], abs=1e-12)
    # Refining the time steps at fixed n: first order.
    e = [np.max(np.abs(np.linalg.norm(knotwork.curve_shortening_flow(circle(16), time, steps=s), axis=1) - exact))
         for s in (400, 800)]
    assert e[0] / e[1] == pytest.approx(2.0, abs=0.05)


def test_area_rate_and_length():
    a = 2 * np.pi * np.arange(200) / 200
    p = np.column_stack([2 * np.cos(a), np.sin(a)])
    time = 0.05
    q = knotwork.curve_shortening_flow(p, time)
    rate = (shoelace(q) - shoelace(p)) / time
    # dA/dt = -Σ sin θ_i, 2π up to Σ (θ - sin θ) ≈ 4e-4 here, plus the O(Δt) term.
    assert rate == pytest.approx(-2 * np.pi, abs=5e-3)
    assert length(q) < length(p)
    ratio = lambda x: length(x) ** 2 / shoelace(x)  # noqa: E731
    assert 4 * np.pi < ratio(q) < ratio(p)
    # In place through numpy views is not needed; the input is untouched.
    assert np.array_equal(p[:, 0], 2 * np.cos(a))


def test_resampling_keeps_edges_even():
    a = np.concatenate([np.linspace(0, 0.2 * np.pi, 50, endpoint=False),
                        np.linspace(0.2 * np.pi, 2 * np.pi, 50, endpoint=False)])
    p = np.column_stack([np.cos(a), np.sin(a)])
    q = knotwork.curve_shortening_flow(p, 0.01, resample=True)
    h = np.linalg.norm(np.roll(q, -1, axis=0) - q, axis=1)
    assert q.shape == p.shape and h.max() <= 2.1 * h.min()
    plain = knotwork.curve_shortening_flow(p, 0.01)
    hp = np.linalg.norm(np.roll(plain, -1, axis=0) - plain, axis=1)
    assert hp.max() > 5 * hp.min()


def test_bad_flow_input():
    p = circle(8)
    with pytest.raises(knotwork.TooFewControlPointsError, match="2"):
        knotwork.curve_shortening_flow(p[:2], 0.1)
    bad = p.copy()
    bad[2, 1] = np.nan
    with pytest.raises(knotwork.NonFiniteError, match="index 5"):
        knotwork.curve_shortening_flow(bad, 0.1)
    for t in (-1.0, np.inf, np.nan):
        with pytest.raises(knotwork.InvalidArgumentError, match="time"):
            knotwork.curve_shortening_flow(p, t)
    dup = p.copy()
    dup[3] = dup[2]
    with pytest.raises(knotwork.CoincidentPointsError, match="points 2 and 3 coincide"):
        knotwork.curve_shortening_flow(dup, 0.1)
    with pytest.raises(knotwork.CoincidentPointsError, match="points 8 and 0"):
        knotwork.curve_shortening_flow(np.vstack([p, p[:1]]), 0.1)
    with pytest.raises(knotwork.TooManyLevelsError, match="1048577"):
        knotwork.curve_shortening_flow(p, 0.1, steps=(1 << 20) + 1)
    with pytest.raises(knotwork.CoincidentPointsError):
        knotwork.curve_shortening_flow(p, 1.0)  # beyond the collapse at 1/2
    with pytest.raises(knotwork.InvalidDimensionError):
        knotwork.curve_shortening_flow(np.zeros((4, 5)), 0.1)
    with pytest.raises(knotwork.InvalidArgumentError, match=">= 2"):
        knotwork.curve_shortening_flow(np.arange(4.0).reshape(4, 1), 0.1)
    with pytest.raises(ValueError):
        knotwork.curve_shortening_flow(np.arange(4.0), 0.1)
    with pytest.raises(ValueError):
        knotwork.curve_shortening_flow(p, 0.1, steps=-1)
    with pytest.raises(TypeError):
        knotwork.curve_shortening_flow(p, "0.1")
    assert np.array_equal(knotwork.curve_shortening_flow(p, 0.0), p)
