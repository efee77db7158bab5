"""knotwork.SubdivisionMesh / RefinedMesh (kw_subdiv_refiner): counts, exact values of the
Catmull–Clark, Loop and bilinear rules on small meshes, limit positions, properties (affine
invariance, planarity), creases, holes, face-varying validation and every bad input."""

from __future__ import annotations

import math
import os
import re

import numpy as np
import pytest

import knotwork
from knotwork import _subdiv, _subdiv_schemes
from conftest import HEADER

# The cube [-1, 1]^3: vertex 4*ix + 2*iy + iz at (±1, ±1, ±1); faces counter-clockwise seen
# from outside (checked in test_cube_fixture_is_outward).
CUBE_P = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])
CUBE_F = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]

# A regular tetrahedron centred at the origin, faces outward.
TET_P = np.array([[1.0, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]])
TET_F = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]


def cube(**kw):
    return knotwork.SubdivisionMesh([4] * 6, CUBE_F, CUBE_P, **kw)


def grid(n, heights=None):
    """An n x n grid of unit quads in the plane z = 0 (or z = heights), vertex j*(n+1)+i at
    (i, j)."""
    pts = np.array([[i, j, 0.0] for j in range(n + 1) for i in range(n + 1)])
    if heights is not None:
        pts[:, 2] = heights
    faces = []
    for j in range(n):
        for i in range(n):
            v = j * (n + 1) + i
            faces.append([v, v + 1, v + n + 2, v + n + 1])
    return [4] * len(faces), faces, pts


def boundary_edges(n):
    """The edges on the boundary of grid(n)."""
    w = n + 1
    edges = []
    for i in range(n):
        edges += [(i, i + 1), (n * w + i, n * w + i + 1), (i * w, (i + 1) * w), (i * w + n, (i + 1) * w + n)]
    return edges


def find_point(points, p):
    """Index of the row of `points` equal to `p` exactly, or -1."""
    hits = np.nonzero(np.all(points == np.asarray(p, dtype=float), axis=1))[0]
    return int(hits[0]) if hits.size else -1


def test_cube_fixture_is_outward():
    for f in CUBE_F:
        a, b, c = CUBE_P[f[0]], CUBE_P[f[1]], CUBE_P[f[2]]
        assert np.dot(np.cross(b - a, c - a), CUBE_P[f].mean(axis=0)) > 0
    for f in TET_F:
        a, b, c = TET_P[f]
        assert np.dot(np.cross(b - a, c - a), (a + b + c) / 3) > 0


# --- counts ----------------------------------------------------------------------------------


@pytest.mark.parametrize("levels", [1, 2, 3])
def test_cube_counts(levels):
    # Catmull–Clark: V' = V + F + E, F' = sum of face sizes, E' = 2E + sum of face sizes.
    v, f, e, c = 8, 6, 12, 24
    r = cube().refine(levels)
    assert r.levels == levels
    for level in range(levels + 1):
        lv = r.level(level)
        assert (lv.vertex_count, lv.face_counts.shape[0], lv.edge_count) == (v, f, e)
        assert lv.points.shape == (v, 3)
        assert lv.face_indices.shape == (c,) and lv.face_counts.sum() == c
        assert lv.face_indices.min() >= 0 and lv.face_indices.max() < v
        if level > 0:
            assert np.all(lv.face_counts == 4)
        v, f, e, c = v + f + e, c, 2 * e + c, 4 * c
    assert [r.level(i).vertex_count for i in range(1, levels + 1)] == [26, 98, 386][:levels]
    assert [r.level(i).face_counts.shape[0] for i in range(1, levels + 1)] == [24, 96, 384][:levels]
    last = r.level(levels)
    assert r.points is last.points and r.face_counts is last.face_counts and r.face_indices is last.face_indices
    assert r.level(-1) is last and r.level(-levels - 1) is r.level(0)


def test_level_zero_is_the_input():
    r = cube().refine(2)
    base = r.level(0)
    assert np.array_equal(base.points, CUBE_P)
    assert np.array_equal(base.face_counts, [4] * 6)
    assert np.array_equal(base.face_indices, np.ravel(CUBE_F))
    assert not base.holes.any()


# --- exact Catmull–Clark values --------------------------------------------------------------


def test_cube_level1_catmull_clark_points():
    r = cube().refine(1)
    p = r.points
    # Vertex rule for valence n: V' = (Q + 2R + (n - 3) S) / n, Q the mean of the adjacent
    # face points, R the mean of the incident edge midpoints. At the corner (1,1,1): n = 3,
    # Q = mean((1,0,0), (0,1,0), (0,0,1)) = (1/3)(1,1,1), R = mean((1,1,0), (1,0,1), (0,1,1))
    # = (2/3)(1,1,1), so V' = (1/3 + 4/3)/3 (1,1,1) = (5/9)(1,1,1); by symmetry
    # (5/9)(±1, ±1, ±1) at every corner. Vertex points keep their indices (they come first).
    assert np.array_equal(p[:8], CUBE_P * (5.0 / 9.0))
    # Face points are the face centroids: (±1, 0, 0), (0, ±1, 0), (0, 0, ±1).
    for axis in range(3):
        for s in (-1.0, 1.0):
            c = np.zeros(3)
            c[axis] = s
            assert find_point(p, c) >= 8
    # Edge point (v0 + v1 + f0 + f1)/4 of the edge (1,1,-1)-(1,1,1), faces x = 1 and y = 1:
    # ((1,1,-1) + (1,1,1) + (1,0,0) + (0,1,0))/4 = (3/4, 3/4, 0); likewise for all 12 edges.
    for a in (-0.75, 0.75):
        for b in (-0.75, 0.75):
            for q in ([a, b, 0], [a, 0, b], [0, a, b]):
                assert find_point(p, q) >= 8
    assert len({tuple(x) for x in p}) == 26


def test_cube_corner_limit():
    # Limit position of a valence-n vertex (Halstead et al. 1993): (n^2 S + 4 sum e_i +
    # sum f_i) / (n (n + 5)), e_i the edge neighbours and f_i the opposite face vertices.
    # Level 0, corner (1,1,1): n = 3, S = 1, e = (1,1,-1), (1,-1,1), (-1,1,1) (x sum 1),
    # f = (1,-1,-1), (-1,1,-1), (-1,-1,1) (x sum -1): x = (9 + 4 - 1)/24 = 1/2.
    # Level 1: S = 5/9, e = the edge points (3/4,3/4,0), (3/4,0,3/4), (0,3/4,3/4) (x sum 3/2),
    # f = the face points (1,0,0), (0,1,0), (0,0,1) (x sum 1): x = (5 + 6 + 1)/24 = 1/2.
    # Refinement does not move the limit surface, so every level gives (1/2)(±1, ±1, ±1).
    for levels in range(4):
        lim = cube().refine(levels).limit_points()
        assert np.allclose(lim[:8], CUBE_P / 2, rtol=0, atol=1e-15), levels
    assert np.array_equal(cube().refine(1).limit_points()[:8], CUBE_P / 2)


def test_cube_corner_tangents():
    # The 3-fold symmetry about the diagonal makes the limit normal at a corner parallel to the
    # corner: both tangents are orthogonal to it, independent, and (counter-clockwise faces)
    # t1 x t2 points outward.
    r = cube().refine(1)
    t1, t2 = r.limit_tangents()
    for v in range(8):
        d = CUBE_P[v]
        assert abs(np.dot(t1[v], d)) <= 1e-14 * np.linalg.norm(t1[v])
        assert abs(np.dot(t2[v], d)) <= 1e-14 * np.linalg.norm(t2[v])
        n = np.cross(t1[v], t2[v])
        assert np.dot(n, d) > 0.999 * np.linalg.norm(n) * np.linalg.norm(d)


def test_left_handed_is_the_mirror_of_the_winding():
    right = cube().refine(2)
    left = knotwork.SubdivisionMesh([4] * 6, [[f[0]] + f[:0:-1] for f in CUBE_F], CUBE_P, left_handed=True).refine(2)
    assert np.array_equal(left.points, right.points)
    assert np.array_equal(left.limit_points(), right.limit_points())
    lt, rt = left.limit_tangents(), right.limit_tangents()
    assert np.array_equal(lt[0], rt[0]) and np.array_equal(lt[1], rt[1])
    # Faces come back in the input's (clockwise) winding: reversed, same first vertex.
    lf, rf = left.face_indices.reshape(-1, 4), right.face_indices.reshape(-1, 4)
    assert np.array_equal(lf[:, 0], rf[:, 0]) and np.array_equal(lf[:, 1:], rf[:, :0:-1])


# --- properties ------------------------------------------------------------------------------


def test_planar_grid_limit_stays_in_the_plane():
    counts, faces, pts = grid(4)
    # Put the grid in a tilted plane through c with normal nrm.
    rng = np.random.default_rng(7)
    basis, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    c = np.array([0.3, -1.2, 2.5])
    p = pts @ basis.T + c
    nrm = basis[:, 2]
    r = knotwork.SubdivisionMesh(counts, faces, p).refine(2)
    assert np.max(np.abs((r.points - c) @ nrm)) < 1e-14
    lim = r.limit_points()
    assert np.max(np.abs((lim - c) @ nrm)) < 1e-14
    t1, t2 = r.limit_tangents()
    scale = np.maximum(np.linalg.norm(t1, axis=1), np.linalg.norm(t2, axis=1))
    assert np.all(scale > 0)
    assert np.max(np.abs(t1 @ nrm) / scale) < 1e-14
    assert np.max(np.abs(t2 @ nrm) / scale) < 1e-14


@pytest.mark.parametrize("scheme", ["catmark", "bilinear"])
def test_affine_invariance(scheme):
    rng = np.random.default_rng(11)
    p = CUBE_P + rng.normal(scale=0.2, size=CUBE_P.shape)
    a = rng.normal(size=(3, 3))
    b = rng.normal(size=3)
    r = knotwork.SubdivisionMesh([4] * 6, CUBE_F, p, scheme=scheme).refine(3)
    q = knotwork.SubdivisionMesh([4] * 6, CUBE_F, p @ a.T + b, scheme=scheme).refine(3)
    assert np.max(np.abs(q.points - (r.points @ a.T + b))) < 1e-12
    assert np.max(np.abs(q.limit_points() - (r.limit_points() @ a.T + b))) < 1e-12
    for tq, tr in zip(q.limit_tangents(), r.limit_tangents()):
        assert np.max(np.abs(tq - tr @ a.T)) < 1e-12


def test_affine_invariance_loop():
    rng = np.random.default_rng(5)
    a = rng.normal(size=(3, 3))
    b = rng.normal(size=3)
    r = knotwork.SubdivisionMesh([3] * 4, TET_F, TET_P, scheme="loop").refine(3)
    q = knotwork.SubdivisionMesh([3] * 4, TET_F, TET_P @ a.T + b, scheme="loop").refine(3)
    assert np.max(np.abs(q.points - (r.points @ a.T + b))) < 1e-12
    assert np.max(np.abs(q.limit_points() - (r.limit_points() @ a.T + b))) < 1e-12


def test_width_is_free():
    # Vertex data of any width is refined coordinate by coordinate.
    rng = np.random.default_rng(3)
    data = rng.normal(size=(8, 5))
    r = knotwork.SubdivisionMesh([4] * 6, CUBE_F, data).refine(2)
    assert r.points.shape == (98, 5)
    for k in range(5):
        rk = knotwork.SubdivisionMesh([4] * 6, CUBE_F, data[:, k]).refine(2)
        assert np.array_equal(rk.points[:, 0], r.points[:, k])


def test_regular_vertex_limit_is_the_bicubic_b_spline():
    # At a valence-4 vertex Catmull–Clark is the uniform bicubic B-spline, whose value at a
    # knot is the tensor mask (1, 4, 1)/6 x (1, 4, 1)/6 of the control points (also Halstead's
    # (16 S + 4 sum e + sum f)/36). With heights z = i^2 along x: (1/6)((i-1)^2 + 4 i^2 +
    # (i+1)^2) = i^2 + 1/3, x and y reproduced exactly. The tangent plane contains
    # d/dx = (1, 0, (1/2)((i+1)^2 - (i-1)^2)) = (1, 0, 2i) and d/dy = (0, 1, 0): its normal
    # is (-2i, 0, 1). Only the 1-ring matters, so every vertex not on the boundary qualifies,
    # and the limit does not change with refinement (vertex points keep their indices).
    n = 6
    counts, faces, pts = grid(n)
    pts[:, 2] = pts[:, 0] ** 2
    interior = [j * (n + 1) + i for j in range(1, n) for i in range(1, n)]
    for levels in (0, 1, 2):
        r = knotwork.SubdivisionMesh(counts, faces, pts).refine(levels)
        lim = r.limit_points()[interior]
        expected = pts[interior] + [0, 0, 1 / 3]
        assert np.max(np.abs(lim - expected)) < 1e-14, levels
        t1, t2 = r.limit_tangents()
        nrm = np.column_stack([-2 * pts[interior, 0], np.zeros(len(interior)), np.ones(len(interior))])
        for t in (t1[interior], t2[interior]):
            cos = np.abs(np.sum(t * nrm, axis=1)) / (np.linalg.norm(t, axis=1) * np.linalg.norm(nrm, axis=1))
            assert np.max(cos) < 1e-13, levels
        assert np.all(np.linalg.norm(np.cross(t1[interior], t2[interior]), axis=1) > 0)


def test_bilinear_limit_is_the_vertices():
    # The bilinear limit surface is the piecewise bilinear patch through the vertices.
    rng = np.random.default_rng(2)
    p = CUBE_P + rng.normal(scale=0.1, size=CUBE_P.shape)
    r = knotwork.SubdivisionMesh([4] * 6, CUBE_F, p, scheme="bilinear").refine(2)
    assert np.array_equal(r.limit_points(), r.points)


def test_dropping_a_refined_mesh_frees_its_handle():
    import gc

    r = cube().refine(1)
    fin = r._finalizer
    assert fin.alive
    del r
    gc.collect()
    assert not fin.alive


def test_concurrent_reads_agree():
    from concurrent.futures import ThreadPoolExecutor

    r = cube().refine(3)
    expected = r.limit_points(), r.limit_tangents()[0]

    def work(_):
        return r.limit_points(), r.limit_tangents()[0], r._interpolate(3, 386)

    with ThreadPoolExecutor(4) as pool:
        for lim, t1, pts in pool.map(work, range(16)):
            assert np.array_equal(lim, expected[0]) and np.array_equal(t1, expected[1])
            assert np.array_equal(pts, r.points)


# --- bilinear, Loop ---------------------------------------------------------------------------


def test_bilinear_quad_is_the_bilinear_patch():
    # Integer corners: every bilinear average below is a dyadic rational, exact in binary.
    q = np.array([[0.0, 0, 0], [8, 0, 0], [12, 8, 4], [0, 4, 8]])

    def patch(u, v):
        return (1 - u) * (1 - v) * q[0] + u * (1 - v) * q[1] + u * v * q[2] + (1 - u) * v * q[3]

    r = knotwork.SubdivisionMesh([4], [0, 1, 2, 3], q, scheme="bilinear").refine(2)
    for level, steps in ((1, 2), (2, 4)):
        pts = r.level(level).points
        expected = {tuple(patch(i / steps, j / steps)) for i in range(steps + 1) for j in range(steps + 1)}
        assert {tuple(p) for p in pts} == expected
        assert r.level(level).face_counts.shape[0] == steps * steps
    # Level 1 faces are the four sub-quads: each has the corner, two edge midpoints, centre.
    p1 = r.level(1).points
    faces = r.level(1).face_indices.reshape(-1, 4)
    centre = find_point(p1, patch(0.5, 0.5))
    assert all(centre in f for f in faces)
    for k in range(4):
        f = faces[k]
        assert k in f  # one child quad per corner, in corner order


def test_loop_tetrahedron():
    r = knotwork.SubdivisionMesh([3] * 4, TET_F, TET_P, scheme="loop").refine(1)
    lv = r.level(1)
    assert lv.vertex_count == 4 + 6 and lv.face_counts.shape[0] == 16 and lv.edge_count == 2 * 6 + 3 * 4
    assert np.all(lv.face_counts == 3)
    # Loop's vertex rule with beta(3) = (1/3)(5/8 - (3/8 + cos(2 pi/3)/4)^2) = 3/16:
    # v' = (7/16) v + (3/16) (sum of the 3 others) = (7/16 - 3/16) v = v/4, because the
    # vertices sum to 0. Edge rule: (3/8)(v0 + v1) + (1/8)(v2 + v3) = (1/4)(v0 + v1).
    assert math.isclose((5 / 8 - (3 / 8 + math.cos(2 * math.pi / 3) / 4) ** 2) / 3, 3 / 16, rel_tol=1e-15)
    assert np.array_equal(lv.points[:4], TET_P / 4)
    for i in range(4):
        for j in range(i + 1, 4):
            assert find_point(lv.points, (TET_P[i] + TET_P[j]) / 4) >= 4


def test_loop_three_levels_counts():
    r = knotwork.SubdivisionMesh([3] * 4, TET_F, TET_P, scheme="loop").refine(3)
    v, e, f = 4, 6, 4
    for level in range(4):
        lv = r.level(level)
        assert (lv.vertex_count, lv.edge_count, lv.face_counts.shape[0]) == (v, e, f)
        v, e, f = v + e, 2 * e + 3 * f, 4 * f


def test_triangle_ten_levels():
    # One triangle refined the maximum number of times: 3 * 4^9 quads at level 10.
    r = knotwork.SubdivisionMesh([3], [0, 1, 2], [[0.0, 0], [1, 0], [0, 1]]).refine(10)
    assert r.levels == 10 and r.face_counts.shape[0] == 3 * 4**9


# --- creases, holes, face-varying ------------------------------------------------------------


def test_infinitely_sharp_boundary_creases():
    # With boundary="none" the boundary faces leave the surface (holes), unless the boundary
    # edges are creased infinitely sharp; then the boundary edge points are the edge
    # midpoints (the sharp edge rule).
    counts, faces, pts = grid(3)
    smooth = knotwork.SubdivisionMesh(counts, faces, pts, boundary="none").refine(1)
    assert smooth.level(0).holes.sum() == 8 and smooth.level(0).face_counts.shape[0] == 1
    edges = boundary_edges(3)
    creased = knotwork.SubdivisionMesh(
        counts, faces, pts, boundary="none", creases=[(a, b, 10.0) for a, b in edges]
    ).refine(1)
    assert not creased.level(0).holes.any() and not creased.level(1).holes.any()
    assert creased.face_counts.shape[0] == 36
    p = creased.points
    for a, b in edges:
        assert find_point(p, (pts[a] + pts[b]) / 2) >= 16


def test_infinitely_sharp_interior_crease():
    # A non-planar grid: a smooth interior edge point is not the midpoint, a sharp one is.
    counts, faces, pts = grid(3, heights=np.arange(16.0) ** 2 / 8)
    line = [(4 + i, 5 + i) for i in range(3)]  # the edges of row j = 1
    smooth = knotwork.SubdivisionMesh(counts, faces, pts).refine(1)
    sharp = knotwork.SubdivisionMesh(counts, faces, pts, creases=[(a, b, 10) for a, b in line]).refine(1)
    pairs = (np.array(line, dtype=np.int64), np.full(3, 10.0))
    sharp2 = knotwork.SubdivisionMesh(counts, faces, pts, creases=pairs).refine(1)
    assert np.array_equal(sharp.points, sharp2.points)
    for a, b in line:
        mid = (pts[a] + pts[b]) / 2
        assert find_point(sharp.points, mid) >= 16
        assert find_point(smooth.points, mid) == -1


def test_holes_are_excluded():
    r = cube(holes=[0]).refine(2)
    l0, l1, l2 = r.level(0), r.level(1), r.level(2)
    assert np.array_equal(l0.holes, [True, False, False, False, False, False])
    assert np.array_equal(l0.face_counts, [4] * 5)
    assert np.array_equal(l0.face_indices, np.ravel(CUBE_F[1:]))
    assert (l1.holes.sum(), l1.face_counts.shape[0], l1.all_face_counts.shape[0]) == (4, 20, 24)
    assert (l2.holes.sum(), l2.face_counts.shape[0], l2.all_face_counts.shape[0]) == (16, 80, 96)
    # The kept faces are the non-hole ones, in order.
    kept = l1.all_face_indices.reshape(-1, 4)[~l1.holes]
    assert np.array_equal(l1.face_indices, kept.ravel())
    # Holes change the faces, not the vertices.
    assert np.array_equal(l2.points, cube().refine(2).points)
    assert r.face_counts is l2.face_counts


def test_face_varying_channel_passes_validation():
    uv = np.array([[i % 2, i // 2 % 2] for i in range(24)], dtype=float)
    m = cube(fvar=(np.arange(24), uv))
    idx, values = m.fvar
    assert np.array_equal(idx, np.arange(24)) and np.array_equal(values, uv)
    assert np.array_equal(m.refine(1).points, cube().refine(1).points)
    # Values shared between corners are fine too.
    cube(fvar=(np.zeros(24, dtype=int), [[0.5, 0.5]]))


def test_options_are_applied():
    # Each option string reaches the C options: the results differ where they should.
    counts, faces, pts = grid(2, heights=np.arange(9.0) ** 2 / 4)
    base = knotwork.SubdivisionMesh(counts, faces, pts).refine(2)
    corner = knotwork.SubdivisionMesh(counts, faces, pts, boundary="edge-and-corner").refine(2)
    # A corner vertex of the grid (valence 2) is sharp with edge-and-corner: it stays put.
    assert np.array_equal(corner.points[0], pts[0])
    assert not np.array_equal(base.points[0], pts[0])
    creases = [(3, 4, 0.5), (4, 5, 2.5)]  # Chaikin averages unequal neighbours
    uni = knotwork.SubdivisionMesh(counts, faces, pts, creases=creases, crease_method="uniform").refine(3)
    cha = knotwork.SubdivisionMesh(counts, faces, pts, creases=creases, crease_method="chaikin").refine(3)
    assert not np.array_equal(uni.points, cha.points)
    tri = ([3, 3], [0, 1, 2, 0, 2, 3], [[0.0, 0, 0], [1, 0, 1], [1, 1, 0], [0, 1, 2]])
    cc = knotwork.SubdivisionMesh(*tri).refine(2)
    sm = knotwork.SubdivisionMesh(*tri, triangle_subdivision="smooth").refine(2)
    assert not np.array_equal(cc.points, sm.points)
    for value in _subdiv.FVAR_INTERPOLATION:
        cube(fvar_interpolation=value, fvar=(np.arange(24), np.zeros((24, 2)))).refine(1)


@pytest.mark.skipif(not os.path.isfile(HEADER), reason="not in the repository")
def test_option_tables_match_the_header():
    with open(HEADER) as f:
        text = f.read()
    defines = {n: int(v) for n, v in re.findall(r"^#define (KW_\w+) (\d+)$", text, re.MULTILINE)}
    tables = {
        # Schemes 3-5 are kw_subdiv_scheme_refine's (knotwork.subdivide_scheme).
        "KW_SUBDIV_SCHEME_": {**_subdiv.SCHEMES, **_subdiv_schemes._SCHEMES},
        "KW_VTX_BOUNDARY_": _subdiv.BOUNDARY,
        "KW_FVAR_LINEAR_": _subdiv.FVAR_INTERPOLATION,
        "KW_CREASING_": _subdiv.CREASE_METHODS,
        "KW_TRI_SUB_": _subdiv.TRIANGLE_SUBDIVISION,
    }
    for prefix, table in tables.items():
        header = {n[len(prefix):]: v for n, v in defines.items() if n.startswith(prefix)}
        ours = {k.upper().replace("-", "_"): v for k, v in table.items()}
        assert ours == header, prefix


def test_inputs_are_copied_not_frozen():
    p = CUBE_P.copy()
    f = np.array(CUBE_F, dtype=np.uint32)
    m = knotwork.SubdivisionMesh(np.full(6, 4, dtype=np.uint32), f, p)
    assert p.flags.writeable and f.flags.writeable
    p[0] = 100.0
    assert np.array_equal(m.refine(1).level(0).points, CUBE_P)
    r = m.refine(1)
    with pytest.raises(ValueError):
        r.points[0, 0] = 1.0
    assert "RefinedMesh(levels=1" in repr(r) and "SubdivisionMesh(vertices=8" in repr(m)


def test_refined_mesh_outlives_its_level_objects():
    r = cube().refine(2)
    lv = r.level(2)
    del r
    import gc

    gc.collect()
    assert lv.points.shape == (98, 3)


# --- bad input -------------------------------------------------------------------------------


def _raises(cls, fragment, fn, *args, **kw):
    with pytest.raises(cls) as info:
        fn(*args, **kw)
    assert fragment in str(info.value), str(info.value)
    return info.value


def test_face_vertex_out_of_range():
    faces = [f[:] for f in CUBE_F]
    faces[2][1] = 8
    e = _raises(knotwork.FaceVertexOutOfRangeError, "face 2 corner 1: vertex 8 out of range (8 vertices)",
                knotwork.SubdivisionMesh, [4] * 6, faces, CUBE_P)
    assert e.status == knotwork.Status.FACE_VERTEX_OUT_OF_RANGE and isinstance(e, IndexError)


def test_face_too_small():
    _raises(knotwork.FaceTooSmallError, "face 1 has 2 vertices", knotwork.SubdivisionMesh,
            [3, 2], [0, 1, 2, 2, 3], [[0.0, 0], [1, 0], [0, 1], [1, 1]])


def test_repeated_face_vertex():
    _raises(knotwork.RepeatedFaceVertexError, "face 0 uses vertex 0 more than once", knotwork.SubdivisionMesh,
            [4], [0, 1, 0, 2], [[0.0, 0], [1, 0], [0, 1]])
    # On request the folded face is refined (as OpenSubdiv does): one quad per corner.
    folded = knotwork.SubdivisionMesh([4], [0, 1, 0, 2], [[0.0, 0], [1, 0], [0, 1]],
                                      allow_repeated_vertices=True)
    assert list(folded.refine(1).face_counts) == [4, 4, 4, 4]


def test_crease_not_an_edge():
    # 0 and 3 are diagonal on the face x = -1.
    _raises(knotwork.CreaseNotAnEdgeError, "crease 1: vertices 0 and 3 share no edge", cube,
            creases=[(0, 1, 1.0), (0, 3, 1.0)])
    _raises(knotwork.CreaseNotAnEdgeError, "vertices 0 and 9", cube, creases=[(0, 9, 1.0)])


def test_invalid_sharpness():
    _raises(knotwork.InvalidSharpnessError, "crease 0: sharpness -1.0 is negative", cube, creases=[(0, 1, -1.0)])
    _raises(knotwork.InvalidSharpnessError, "crease 0: sharpness NaN", cube, creases=[(0, 1, math.nan)])
    _raises(knotwork.InvalidSharpnessError, "corner 1: sharpness -0.5", cube, corners=[(0, 1.0), (1, -0.5)])
    _raises(knotwork.InvalidSharpnessError, "corner 0: sharpness NaN", cube, corners=[(0, math.nan)])
    cube(creases=[(0, 1, 0.0)], corners=[(0, 0.0)])  # zero is valid


def test_corner_out_of_range():
    _raises(knotwork.IndexOutOfRangeError, "index 8 out of range (length 8)", cube, corners=[(8, 1.0)])


def test_hole_out_of_range():
    _raises(knotwork.HoleOutOfRangeError, "hole 1: face 6 out of range (6 faces)", cube, holes=[0, 6])


def test_loop_needs_triangles():
    _raises(knotwork.NonTriangleFaceError, "loop needs triangles, face 0 has 4 vertices", cube, scheme="loop")


def test_fvar_index_out_of_range():
    idx = np.arange(24)
    idx[5] = 24
    _raises(knotwork.FVarIndexOutOfRangeError, "face-varying channel 0 corner 5: value 24 out of range (24 values)",
            cube, fvar=(idx, np.zeros((24, 2))))


def test_count_mismatches():
    _raises(knotwork.CountMismatchError, "23 face-varying value indices given, 24 required", cube,
            fvar=(np.arange(23), np.zeros((24, 2))))
    _raises(knotwork.CountMismatchError, "23 face vertex indices given, 24 required", knotwork.SubdivisionMesh,
            [4] * 6, np.ravel(CUBE_F)[:-1], CUBE_P)
    _raises(knotwork.CountMismatchError, "1 crease sharpness values given, 2 required", cube,
            creases=(np.array([[0, 1], [1, 3]]), [1.0]))


def test_non_finite_points():
    p = CUBE_P.copy()
    p[1, 2] = math.nan
    _raises(knotwork.NonFiniteError, "index 5", knotwork.SubdivisionMesh, [4] * 6, CUBE_F, p)
    p[1, 2] = math.inf
    _raises(knotwork.NonFiniteError, "not finite", knotwork.SubdivisionMesh, [4] * 6, CUBE_F, p)


def test_too_many_levels():
    m = cube()
    _raises(knotwork.TooManyLevelsError, "11 levels requested, at most 10 allowed", m.refine, 11)
    with pytest.raises(ValueError, match="non-negative"):
        m.refine(-1)


def test_size_overflow():
    # A 64 x 64 grid refined 10 times would have 4^10 * 4096 > 2^32 faces: refused up front.
    counts, faces, pts = grid(64)
    m = knotwork.SubdivisionMesh(counts, faces, pts)
    _raises(knotwork.SizeOverflowError, "refined mesh", m.refine, 10)


def test_level_out_of_range():
    r = cube().refine(2)
    _raises(knotwork.IndexOutOfRangeError, "index 3 out of range (length 3)", r.level, 3)
    with pytest.raises(IndexError, match="level -4 out of range"):
        r.level(-4)


@pytest.mark.parametrize(
    "option, value, valid",
    [
        ("scheme", "catmull-clark", "'catmark', 'loop', 'bilinear'"),
        ("boundary", "edge", "'none', 'edge-only', 'edge-and-corner'"),
        ("fvar_interpolation", "linear", "'none', 'corners-only', 'corners-plus1', 'corners-plus2', 'boundaries', 'all'"),
        ("crease_method", "smooth", "'uniform', 'chaikin'"),
        ("triangle_subdivision", "loop", "'catmark', 'smooth'"),
        ("boundary", 1, "'none', 'edge-only'"),
    ],
)
def test_unknown_option_string(option, value, valid):
    e = _raises(ValueError, valid, cube, **{option: value})
    assert option in str(e) and repr(value) in str(e)
    assert not isinstance(e, knotwork.KnotworkError)


def test_python_side_shape_errors():
    with pytest.raises(ValueError, match="non-negative"):
        knotwork.SubdivisionMesh([3], [0, -1, 2], [[0.0, 0]] * 3)
    with pytest.raises(TypeError, match="integers"):
        knotwork.SubdivisionMesh([3], [0.0, 1.0, 2.0], [[0.0, 0]] * 3)
    with pytest.raises(ValueError, match=r"shape \(n, width\)"):
        knotwork.SubdivisionMesh([3], [0, 1, 2], np.zeros((3, 2, 1)))
    with pytest.raises(ValueError, match="fvar must be"):
        cube(fvar=np.arange(24))
    with pytest.raises(ValueError, match=r"crease 0 must be \(v0, v1, sharpness\)"):
        cube(creases=[(0, 1)])


def test_scalar_indices_are_checked_not_wrapped():
    # ctypes would wrap -1 or 2^32 + 1 into a valid-looking face or level.
    m = cube()
    for bad, error in ((-1, ValueError), (2**32 + 1, OverflowError), (1.0, TypeError)):
        with pytest.raises(error):
            m.has_limit(bad)
        with pytest.raises(error):
            m.parameterization(bad)
    assert m.has_limit(np.int64(1)) and m.parameterization(np.uint32(2)) == ("quad", 0)
    r = m.refine(1)
    with pytest.raises(ValueError, match="non-negative"):
        r.stencils(-1)
    with pytest.raises(TypeError, match="integer"):
        r.level(1.5)
    assert r.level(-1) is r.level(1)
    # The deviation grid, (samples + 1)^2 parameters a face, is sized before it is made.
    with pytest.raises(ValueError, match="non-negative"):
        m.limit_mode_deviation(-1)
    with pytest.raises(knotwork.SizeOverflowError, match="mode deviation grid"):
        m.limit_mode_deviation(2**40)


# --- sizes beyond the memory budget through the C ABI: a status, never an abort ---------------

_HUGE_VERTEX_COUNT = """
import resource, sys
resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))  # allocations beyond 4 GiB fail
from ctypes import POINTER, byref, c_uint32
import numpy as np
from knotwork import _ffi
counts = np.array([3], dtype=np.uint32)
faces = np.array([0, 1, 2], dtype=np.uint32)
d = _ffi.kw_subdiv_topology_desc()
_ffi.check(_ffi.lib.kw_subdiv_topology_desc_default(byref(d)))
d.vertex_count = 1 << 31  # one triangle and 2^31 - 3 unused vertices (kept, as documented)
d.face_count = 1
d.face_counts = counts.ctypes.data_as(POINTER(c_uint32))
d.face_vertices = faces.ctypes.data_as(POINTER(c_uint32))
o = _ffi.kw_subdiv_options()
_ffi.check(_ffi.lib.kw_subdiv_options_default(byref(o)))
out = _ffi.RefinerPtr()
st = _ffi.lib.kw_subdiv_refiner_new(byref(d), byref(o), LEVELS, byref(out))
print(st)
"""


@pytest.mark.parametrize("levels, statuses", [(1, {102}), (0, {102, 103})])
def test_huge_vertex_count_is_reported_not_fatal(levels, statuses):
    from conftest import run_python

    # One level: 2^31 vertices of about 28 bytes of topology exceed the documented 2^35-byte
    # limit, so SIZE_OVERFLOW is due before refining. No levels: SIZE_OVERFLOW or
    # ALLOCATION_FAILED, but a status either way.
    proc = run_python(
        _HUGE_VERTEX_COUNT.replace("LEVELS", str(levels)),
        KNOTWORK_LIBRARY=knotwork.library_path(),
        RUST_BACKTRACE="0",
    )
    assert proc.returncode == 0, proc.stderr[-400:]
    assert int(proc.stdout.split()[-1]) in statuses


def test_face_varying_without_seams_follows_the_vertices():
    # A channel whose values are the cube's vertices has no seams: on the closed cube with
    # fvar_interpolation "none" it refines, and has limits, exactly as the vertex data.
    corners = np.array(CUBE_F).ravel()
    m = cube(fvar=(corners, CUBE_P), fvar_interpolation="none")
    r = m.refine(2)
    at_corners_fvar = r.fvar_values[r.fvar_indices]
    at_corners_vertex = r.points[r.face_indices]
    assert np.abs(at_corners_fvar - at_corners_vertex).max() < 1e-14
    lim = r.limit_fvar()[r.fvar_indices]
    assert np.abs(lim - r.limit_points()[r.face_indices]).max() < 1e-14


def test_linear_face_varying_values_are_bilinear():
    # "all" (the default): the values of a single quad refine bilinearly, whatever the
    # positions do: level-2 values are the bilinear map of the unit square to [0,2]x[0,3]
    # at the bilinear scheme's points.
    counts, faces, pts = grid(1)
    uv = np.array([[0.0, 0.0], [2.0, 0.0], [0.0, 3.0], [2.0, 3.0]])
    m = knotwork.SubdivisionMesh(counts, faces, pts, fvar=(np.array(faces).ravel(), uv))
    r = m.refine(2)
    b = knotwork.SubdivisionMesh(counts, faces, pts, scheme="bilinear").refine(2)
    assert np.array_equal(r.face_indices, b.face_indices)
    xy = b.points[b.face_indices][:, :2]
    assert np.abs(r.fvar_values[r.fvar_indices] - xy * [2.0, 3.0]).max() < 1e-15


def test_seams_split_values():
    # Give one cube face its own four values: at level 1 the seam vertices carry two values
    # and the corner count of values grows, while the positions do not change.
    corners = np.array(CUBE_F).ravel().copy()
    corners[:4] = [8, 9, 10, 11]
    values = np.vstack([CUBE_P[:, :2], CUBE_P[[0, 1, 3, 2], :2] * 0.5])
    r = cube(fvar=(corners, values)).refine(1)
    assert r.fvar_values.shape[0] > r.points.shape[0]
    assert np.array_equal(r.points, cube().refine(1).points)
    with pytest.raises(ValueError, match="no face-varying"):
        cube().refine(1).limit_fvar()


def test_exact_limit_evaluation():
    # At dyadic parameters the exact surface passes through the limit positions of the refined
    # vertices: the centre of each cube face is its level-1 face point, whose limit is
    # limit_points() of a one-level refinement; a corner is the base vertex's limit.
    m = cube()
    r1 = m.refine(1)
    lim1 = r1.limit_points()
    lv1 = r1.level(1)
    for f in range(6):
        centre = m.evaluate_limit([f], [0.5], [0.5], mode="exact")[0]
        # Child faces of base face f are 4f..4f+3 (one per corner); their shared vertex is
        # the face point, corner 2 of child 0.
        child0 = lv1.all_face_indices[16 * f : 16 * f + 4]
        assert np.abs(centre - lim1[child0[2]]).max() < 1e-14
    lim0 = m.refine(0).limit_points()
    corners = m.evaluate_limit(np.arange(6), np.zeros(6), np.zeros(6), mode="exact")
    assert np.abs(corners - lim0[[f[0] for f in CUBE_F]]).max() < 1e-14
    # Derivatives against central differences.
    p, du, dv = m.evaluate_limit([2], [0.3], [0.6], derivatives=1, mode="exact")
    h = 1e-6
    fu = (m.evaluate_limit([2], [0.3 + h], [0.6], mode="exact") - m.evaluate_limit([2], [0.3 - h], [0.6], mode="exact")) / (2 * h)
    fv = (m.evaluate_limit([2], [0.3], [0.6 + h], mode="exact") - m.evaluate_limit([2], [0.3], [0.6 - h], mode="exact")) / (2 * h)
    assert np.abs(du - fu).max() < 1e-7 and np.abs(dv - fv).max() < 1e-7
    second = m.evaluate_limit([2], [0.3], [0.6], derivatives=2, mode="exact")
    assert len(second) == 6 and np.array_equal(second[0], p)
    # The refined mesh evaluates the same (base-face) limit surface.
    assert np.array_equal(m.refine(2).evaluate_limit([2], [0.3], [0.6], derivatives=1, mode="exact")[1], du)
    # At an extraordinary vertex the derivatives are not defined.
    at_ev = m.evaluate_limit([0], [0.0], [0.0], derivatives=1, mode="exact")
    assert np.isnan(at_ev[1]).all()


def test_exact_limit_bad_queries():
    m = cube()
    with pytest.raises(knotwork.IndexOutOfRangeError, match="index 6"):
        m.evaluate_limit([6], [0.5], [0.5], mode="exact")
    with pytest.raises(knotwork.ParameterOutOfDomainError):
        m.evaluate_limit([0], [1.5], [0.5], mode="exact")
    with pytest.raises(knotwork.ParameterOutOfDomainError):
        m.evaluate_limit([0], [0.5], [float("nan")], mode="exact")
    with pytest.raises(ValueError, match="derivatives"):
        m.evaluate_limit([0], [0.5], [0.5], derivatives=3, mode="exact")
    with pytest.raises(ValueError, match="one length"):
        m.evaluate_limit([0, 1], [0.5], [0.5], mode="exact")
    with pytest.raises(knotwork.NonTriangleFaceError):
        cube(scheme="loop").evaluate_limit([0], [0.2], [0.2], mode="exact")


def test_stencils_reproduce_refinement_and_limits():
    # Stencils applied to the control points give the refined points of each level and the
    # limit positions and tangents; moved control points need no new refinement.
    m = cube(creases=[(0, 1, 2.5)], corners=[(7, 1.5)])
    r = m.refine(2)
    for level in (1, 2):
        t = r.stencils(level)
        assert t.control_vertex_count == 8 and t.stencil_count == r.level(level).vertex_count
        assert np.abs(t.apply(CUBE_P) - r.level(level).points).max() < 1e-14
        # Rows are partitions of unity over base vertices.
        sums = np.add.reduceat(t.weights, t.offsets[:-1])
        assert np.abs(sums - 1).max() < 1e-14
    pos, t1, t2 = r.stencils(limit=True)
    lim = r.limit_points()
    tan1, tan2 = r.limit_tangents()
    assert np.abs(pos.apply(CUBE_P) - lim).max() < 1e-14
    assert np.abs(t1.apply(CUBE_P) - tan1).max() < 1e-13
    assert np.abs(t2.apply(CUBE_P) - tan2).max() < 1e-13
    moved = CUBE_P * [2.0, 1.0, 0.5] + [0.0, 3.0, 0.0]
    fresh = knotwork.SubdivisionMesh([4] * 6, CUBE_F, moved, creases=[(0, 1, 2.5)], corners=[(7, 1.5)]).refine(2)
    assert np.abs(r.stencils(2).apply(moved) - fresh.points).max() < 1e-13
    with pytest.raises(ValueError, match="last level"):
        r.stencils(1, limit=True)
    with pytest.raises(knotwork.IndexOutOfRangeError):
        r.stencils(3)


def test_compatible_limit_evaluation():
    # The default mode is OpenSubdiv's Bfr surface: Gregory end caps near the cube's
    # valence-3 corners interpolate the limit positions and stay close to the exact surface.
    m = cube()
    lim0 = m.refine(0).limit_points()
    corners = m.evaluate_limit(np.arange(6), np.zeros(6), np.zeros(6))
    assert np.abs(corners - lim0[[f[0] for f in CUBE_F]]).max() < 1e-14
    # (Near the corners, inside the end caps; elsewhere the patches are regular and equal.)
    p, du, dv = m.evaluate_limit([1, 2], [0.1, 0.9], [0.05, 0.12], derivatives=1)
    pe = m.evaluate_limit([1, 2], [0.1, 0.9], [0.05, 0.12], mode="exact")
    assert 0 < np.abs(p - pe).max() < 1e-2
    assert np.isfinite(du).all() and np.isfinite(dv).all()
    dev = m.limit_mode_deviation(samples=5)
    assert dev.shape == (6,) and (dev > 0).all() and (dev < 1e-2).all()
    assert m.parameterization(0) == ("quad", 0)
    assert m.has_limit(0)
    with pytest.raises(ValueError, match="mode"):
        m.evaluate_limit([0], [0.5], [0.5], mode="bfr")


def test_compatible_limit_n_gons_holes_and_loop():
    # A pentagon with a quad on each side (an open cup): sub-face tiles, a hole, and Loop.
    pts = [[np.cos(2 * np.pi * k / 5), np.sin(2 * np.pi * k / 5), 0.0] for k in range(5)]
    pts += [[2 * np.cos(2 * np.pi * k / 5), 2 * np.sin(2 * np.pi * k / 5), 0.5] for k in range(5)]
    faces = [[0, 1, 2, 3, 4]] + [[k, k + 5, (k + 1) % 5 + 5, (k + 1) % 5] for k in range(5)]
    counts = [len(f) for f in faces]
    flat = [i for f in faces for i in f]
    m = knotwork.SubdivisionMesh(counts, flat, pts, holes=[3])
    assert m.parameterization(0) == ("quad_subfaces", 3)
    assert not m.has_limit(3) and m.has_limit(1)
    with pytest.raises(knotwork.NoLimitSurfaceError, match="face 3"):
        m.evaluate_limit([3], [0.5], [0.5])
    # Sub-face k's corner (k % 3, k // 3) is vertex k's limit; between tiles is outside.
    r1 = m.refine(1)
    lim1 = r1.limit_points()
    lv1 = r1.level(1)
    for k in range(5):
        at = m.evaluate_limit([0], [k % 3], [k // 3])[0]
        assert np.abs(at - lim1[lv1.all_face_indices[4 * k]]).max() < 1e-13
    with pytest.raises(knotwork.ParameterOutOfDomainError):
        m.evaluate_limit([0], [0.6], [0.2])
    tet = knotwork.SubdivisionMesh([3] * 4, TET_F, TET_P, scheme="loop")
    p = tet.evaluate_limit([0], [0.0], [0.0])
    assert np.abs(p[0] - tet.refine(0).limit_points()[TET_F[0][0]]).max() < 1e-14
    # Loop's exact mode refines until the box-spline patches are regular: at the vertex it
    # gives the same limit position.
    pe = tet.evaluate_limit([0], [0.0], [0.0], mode="exact")
    assert np.abs(pe - p).max() < 1e-14
