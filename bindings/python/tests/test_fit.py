"""Global interpolation: the curve passes through every point, reproduces polynomials, and
reports bad input."""

import numpy as np
import pytest

import knotwork

PTS = np.array([[0, 0], [1, 2], [3, 2.5], [4, 0], [6, 1], [7, 3], [7.5, 5]], dtype=float)


def _params(points, kind):
    d = np.linalg.norm(np.diff(points, axis=0), axis=1)
    if kind == "uniform":
        return np.linspace(0, 1, len(points))
    steps = d if kind == "chord" else np.sqrt(d)
    return np.concatenate([[0], np.cumsum(steps) / steps.sum()])


@pytest.mark.parametrize("param", ["uniform", "chord", "centripetal"])
@pytest.mark.parametrize("degree", [1, 2, 3, 5])
def test_interpolant_hits_every_point(param, degree):
    c = knotwork.interpolate(PTS, degree, param=param)
    assert c.degree == degree and c.domain == (0.0, 1.0)
    t = _params(PTS, param)
    assert np.max(np.abs(c.evaluate(t) - PTS)) <= 1e-12


def test_reproduces_a_cubic():
    t = np.linspace(0, 1, 9)
    f = lambda s: np.stack([1 + 2 * s - s**3, 0.5 * s**2 + 3 * s**3], axis=-1)  # noqa: E731
    c = knotwork.interpolate(f(t), 3, param="uniform", knots="uniform")
    s = np.linspace(0, 1, 101)
    assert np.max(np.abs(c.evaluate(s) - f(s))) <= 1e-13


def test_bad_interpolation_input():
    with pytest.raises(knotwork.TooFewControlPointsError):
        knotwork.interpolate(PTS[:3], 3)
    with pytest.raises(knotwork.CoincidentPointsError, match="1 and 2 coincide"):
        knotwork.interpolate([[0, 0], [1, 1], [1, 1], [2, 0]], 2, param="chord")
    with pytest.raises(ValueError):
        knotwork.interpolate(PTS, 3, param="bogus")
    with pytest.raises(knotwork.NonFiniteError):
        knotwork.interpolate([[0, 0], [1, np.nan], [2, 0]], 2)
