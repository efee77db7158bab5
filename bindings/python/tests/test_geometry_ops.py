"""Arc length, parameter at length, curvature, torsion, frames and osculating circles."""

import numpy as np
import pytest

import knotwork


def test_circle_geometry():
    r, center = 2.5, np.array([1.0, -1.0, 0.5])
    c = knotwork.circle(center, [0.3, 0.4, 1.0], r)
    assert abs(c.arc_length(1e-12) - 2 * np.pi * r) <= 1e-12
    assert abs(c.arc_length(1e-12, 0.0, 0.25) - np.pi * r / 2) <= 1e-12
    t = c.param_at_length(np.pi * r / 2, 1e-12)
    assert abs(t - 0.25) <= 1e-11
    assert abs(c.curvature(0.3) - 1 / r) <= 1e-12
    assert abs(c.torsion(0.3)) <= 1e-12
    f = c.frame(0.3)
    assert np.allclose(f @ f.T, np.eye(3), atol=1e-14)
    cc, rr = c.osculating_circle(0.3)
    assert np.max(np.abs(cc - center)) <= 1e-12 and abs(rr - r) <= 1e-12


def test_helix_torsion_and_line_degeneracies():
    rr, b = 2.0, 0.5
    s = np.linspace(0, 4 * np.pi * 2, 200)
    pts = np.stack([rr * np.cos(s), rr * np.sin(s), b * s], axis=1)
    h = knotwork.interpolate(pts, 5, param="uniform")
    for t in np.linspace(0.05, 0.95, 10):
        assert abs(h.torsion(t) - b / (rr * rr + b * b)) <= 1e-4 * b / (rr * rr + b * b)
        assert abs(h.curvature(t) - rr / (rr * rr + b * b)) <= 1e-6
    line = knotwork.NurbsCurve(1, [0, 0, 1, 1], [[0, 0, 0], [1, 2, 3]])
    assert line.curvature(0.5) == 0.0
    f = line.frame(0.5)
    assert np.allclose(f @ f.T, np.eye(3), atol=1e-14)
    with pytest.raises(knotwork.InvalidArgumentError):
        line.osculating_circle(0.5)
    with pytest.raises(knotwork.InvalidToleranceError):
        line.arc_length(0.0)
    with pytest.raises(knotwork.ParameterOutOfDomainError):
        line.curvature(2.0)
    with pytest.raises(knotwork.InvalidDimensionError):
        knotwork.NurbsCurve(1, [0, 0, 1, 1], np.zeros((2, 4))).curvature(0.5)


def test_curvature_of_many_parameters():
    """The batch (kw_nurbs_curve_curvature_many) equals one call per parameter, in any shape,
    for the circle (1 / r everywhere) and a random rational cubic; above the 16384-parameter
    threshold it runs in parallel and still agrees bit for bit."""
    r = 2.5
    c = knotwork.circle([1.0, -1.0, 0.5], [0.3, 0.4, 1.0], r)
    ts = np.linspace(0.0, 1.0, 101).reshape(1, 101)
    k = c.curvature(ts)
    assert k.shape == (1, 101)
    assert np.max(np.abs(k - 1 / r)) <= 1e-12
    rng = np.random.default_rng(7)
    knots = np.concatenate([[0.0] * 4, np.sort(rng.uniform(0, 1, 30)), [1.0] * 4])
    pts = rng.uniform(-1, 1, (34, 3))
    w = rng.uniform(0.5, 2.0, 34)
    cu = knotwork.NurbsCurve(3, knots, pts, w)
    many = rng.uniform(0, 1, 20000)
    batch = cu.curvature(many)
    single = np.array([cu.curvature(t) for t in many[::97]])
    assert np.array_equal(batch[::97], single)
    with pytest.raises(knotwork.ParameterOutOfDomainError, match="outside"):
        cu.curvature(np.array([0.5, 1.5]))
    with pytest.raises(knotwork.InvalidDimensionError):
        knotwork.NurbsCurve(1, [0, 0, 1, 1], np.zeros((2, 4))).curvature(np.array([0.5]))
