//! Properties of the subdivision engine: rules derived by hand on small meshes, affine
//! invariance, reproduction of constants, consistency between the face-varying and vertex
//! paths, and every bad-input status. (Conformance with OpenSubdiv itself is checked in
//! cpp-tests against the library.)

use knotwork::subdiv::*;
use knotwork::Error;

mod common;
use common::{desc, torus};

/// The cube [-1, 1]^3 with outward faces.
fn cube() -> (TopologyDescriptor, Vec<f64>) {
    let mut p = Vec::new();
    for i in 0..8 {
        p.extend([
            if i & 1 != 0 { 1.0 } else { -1.0 },
            if i & 2 != 0 { 1.0 } else { -1.0 },
            if i & 4 != 0 { 1.0 } else { -1.0 },
        ]);
    }
    let faces: [&[usize]; 6] = [
        &[0, 2, 3, 1],
        &[4, 5, 7, 6],
        &[0, 1, 5, 4],
        &[2, 6, 7, 3],
        &[0, 4, 6, 2],
        &[1, 3, 7, 5],
    ];
    (desc(8, &faces), p)
}

/// An n x m grid of quads in the plane z = 0, vertices (i, j) at (i, j, 0).
fn grid(n: usize, m: usize) -> (TopologyDescriptor, Vec<f64>) {
    let id = |i: usize, j: usize| j * (n + 1) + i;
    let mut faces = Vec::new();
    for j in 0..m {
        for i in 0..n {
            faces.push(vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    let refs: Vec<&[usize]> = faces.iter().map(|f| f.as_slice()).collect();
    let mut p = Vec::new();
    for j in 0..=m {
        for i in 0..=n {
            p.extend([i as f64, j as f64, 0.0]);
        }
    }
    (desc((n + 1) * (m + 1), &refs), p)
}

fn row(p: &[f64], v: usize) -> [f64; 3] {
    [p[3 * v], p[3 * v + 1], p[3 * v + 2]]
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= tol)
}

#[test]
fn cube_level_one_matches_the_catmull_clark_rules() {
    let (d, p) = cube();
    let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 1).unwrap();
    let q = r.interpolate(1, 3, &p).unwrap();
    assert_eq!(q.len() / 3, 8 + 6 + 12);
    // Vertex points: (n-2)/n v + (sum of edge neighbours + sum of face centroids)/n^2 with
    // n = 3: for the corner (1,1,1) the neighbours sum to (1,1,1), so do the three face
    // centroids (1,0,0), (0,1,0), (0,0,1): 1/3 + 1/9 + 1/9 = 5/9 per coordinate.
    for v in 0..8 {
        let expected = row(&p, v).map(|x| x * 5.0 / 9.0);
        assert!(close(row(&q, v), expected, 1e-15), "vertex {v}");
    }
    // Face points are centroids: one coordinate is ±1, the others 0.
    for f in 0..6 {
        let c = row(&q, 8 + f);
        let ones = c.iter().filter(|x| (x.abs() - 1.0).abs() < 1e-15).count();
        let zeros = c.iter().filter(|x| x.abs() < 1e-15).count();
        assert_eq!((ones, zeros), (1, 2), "face {f}: {c:?}");
    }
    // Edge points: (v0 + v1 + f0 + f1) / 4, e.g. between (1,1,1) and (1,1,-1):
    // ((2,2,0) + (1,0,0) + (0,1,0)) / 4 = (3/4, 3/4, 0); every edge point has two
    // coordinates of magnitude 3/4 and one 0.
    for e in 0..12 {
        let c = row(&q, 14 + e);
        let big = c.iter().filter(|x| (x.abs() - 0.75).abs() < 1e-15).count();
        assert_eq!(big, 2, "edge {e}: {c:?}");
    }
}

#[test]
fn counts_per_level_follow_the_splits() {
    let (d, _) = cube();
    let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 3).unwrap();
    let counts: Vec<_> = (0..=3)
        .map(|l| {
            let lv = r.level(l).unwrap();
            (lv.vertex_count, lv.face_count(), lv.edge_count())
        })
        .collect();
    // V' = V + F + E, F' = corners, E' = 2E + corners (Euler: V - E + F = 2 throughout).
    assert_eq!(
        counts,
        vec![(8, 6, 12), (26, 24, 48), (98, 96, 192), (386, 384, 768)]
    );
    let (t, _) = torus(6, 4, true);
    let r = Refiner::try_new(&t, Scheme::Loop, Options::default(), 2).unwrap();
    let l1 = r.level(1).unwrap();
    // Loop: V' = V + E, F' = 4F, E' = 2E + 3F; the torus keeps V - E + F = 0.
    assert_eq!(
        (l1.vertex_count, l1.face_count(), l1.edge_count()),
        (24 + 72, 192, 288)
    );
}

#[test]
fn bilinear_refinement_is_midpoint_splitting() {
    let (d, p) = grid(1, 1);
    let r = Refiner::try_new(&d, Scheme::Bilinear, Options::default(), 1).unwrap();
    let q = r.interpolate(1, 3, &p).unwrap();
    // Corners fixed, face point the centre, edge points the midpoints.
    for v in 0..4 {
        assert_eq!(row(&q, v), row(&p, v));
    }
    assert_eq!(row(&q, 4), [0.5, 0.5, 0.0]);
    let mids: Vec<[f64; 3]> = (5..9).map(|v| row(&q, v)).collect();
    for m in [
        [0.5, 0.0, 0.0],
        [1.0, 0.5, 0.0],
        [0.5, 1.0, 0.0],
        [0.0, 0.5, 0.0],
    ] {
        assert!(mids.contains(&m), "{m:?} in {mids:?}");
    }
}

#[test]
fn boundaries_follow_the_cubic_b_spline_rules() {
    // With sharp boundaries the boundary of a planar grid refines as a cubic B-spline: the
    // vertex (1,0) becomes 3/4 (1,0) + 1/8 ((0,0) + (2,0)) = (1,0), the corner stays (with
    // EDGE_AND_CORNER), boundary edge points are midpoints.
    let (d, p) = grid(3, 2);
    let opts = Options {
        vtx_boundary: VtxBoundaryInterpolation::EdgeAndCorner,
        ..Options::default()
    };
    let r = Refiner::try_new(&d, Scheme::Catmark, opts, 1).unwrap();
    let q = r.interpolate(1, 3, &p).unwrap();
    assert_eq!(row(&q, 1), [1.0, 0.0, 0.0]);
    assert_eq!(row(&q, 0), [0.0, 0.0, 0.0]);
    let lvl = r.level(0).unwrap();
    let e = lvl.find_edge(0, 1).unwrap();
    let first_edge_vertex = 12 + 6;
    assert_eq!(row(&q, first_edge_vertex + e), [0.5, 0.0, 0.0]);
    // A planar grid stays planar and its limit tangents lie in the plane.
    let r3 = Refiner::try_new(&d, Scheme::Catmark, opts, 3).unwrap();
    let q3 = r3.interpolate(3, 3, &p).unwrap();
    let lim = r3.limit(3, &q3).unwrap();
    assert!(lim.positions.chunks(3).all(|c| c[2] == 0.0));
    assert!(lim
        .tangent1
        .chunks(3)
        .chain(lim.tangent2.chunks(3))
        .all(|c| c[2] == 0.0));
}

fn affine(p: &[f64]) -> Vec<f64> {
    let a = [[0.8, -0.3, 0.2], [0.1, 1.1, -0.4], [0.3, 0.2, 0.9]];
    let b = [1.5, -2.0, 0.25];
    p.chunks(3)
        .flat_map(|v| (0..3).map(move |i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2] + b[i]))
        .collect()
}

fn linear(p: &[f64]) -> Vec<f64> {
    let a = [[0.8, -0.3, 0.2], [0.1, 1.1, -0.4], [0.3, 0.2, 0.9]];
    p.chunks(3)
        .flat_map(|v| (0..3).map(move |i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2]))
        .collect()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn refinement_and_limits_are_affine_invariant() {
    let creased = {
        let (mut d, p) = torus(8, 5, false);
        d.creases.push(EdgeCrease {
            v0: 0,
            v1: 1,
            sharpness: 1.7,
        });
        d.creases.push(EdgeCrease {
            v0: 1,
            v1: 2,
            sharpness: 0.4,
        });
        d.corners.push(VertexCorner {
            vertex: 13,
            sharpness: 2.5,
        });
        (d, p)
    };
    let cases = [
        (creased.clone(), Scheme::Catmark),
        (torus(7, 5, true), Scheme::Loop),
        (grid(4, 3), Scheme::Catmark),
        (creased, Scheme::Bilinear),
    ];
    for ((d, p), scheme) in cases {
        for creasing in [CreasingMethod::Uniform, CreasingMethod::Chaikin] {
            let opts = Options {
                creasing,
                ..Options::default()
            };
            let r = Refiner::try_new(&d, scheme, opts, 3).unwrap();
            let q = r.interpolate(3, 3, &p).unwrap();
            let qa = r.interpolate(3, 3, &affine(&p)).unwrap();
            assert!(
                max_diff(&affine(&q), &qa) < 1e-12,
                "{scheme:?} {creasing:?}"
            );
            let l = r.limit(3, &q).unwrap();
            let la = r.limit(3, &qa).unwrap();
            assert!(max_diff(&affine(&l.positions), &la.positions) < 1e-12);
            // Tangents are differences: they transform by the linear part only.
            assert!(max_diff(&linear(&l.tangent1), &la.tangent1) < 1e-11);
            assert!(max_diff(&linear(&l.tangent2), &la.tangent2) < 1e-11);
        }
    }
}

#[test]
fn constants_are_reproduced_and_have_zero_tangents() {
    let (d, _) = torus(6, 5, false);
    let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 2).unwrap();
    let ones = vec![1.0; d.vertex_count];
    let q = r.interpolate(2, 1, &ones).unwrap();
    assert!(q.iter().all(|x| (x - 1.0).abs() < 1e-14));
    let l = r.limit(1, &q).unwrap();
    assert!(l.positions.iter().all(|x| (x - 1.0).abs() < 1e-14));
    assert!(l
        .tangent1
        .iter()
        .chain(&l.tangent2)
        .all(|x| x.abs() < 1e-13));
}

#[test]
fn face_varying_without_seams_follows_the_vertices() {
    // A channel whose values are the vertices themselves has no seams; on a closed mesh
    // with FVAR_LINEAR_NONE it must refine exactly as the vertex data do.
    for (scheme, (mut d, p)) in [
        (Scheme::Catmark, torus(6, 5, false)),
        (Scheme::Loop, torus(6, 5, true)),
    ] {
        d.fvar_channels.push(FVarChannel {
            value_count: d.vertex_count,
            value_indices: d.face_vertices.clone(),
        });
        let opts = Options {
            fvar_linear: FVarLinearInterpolation::None,
            ..Options::default()
        };
        let r = Refiner::try_new(&d, scheme, opts, 2).unwrap();
        let q = r.interpolate(2, 3, &p).unwrap();
        let f = r.interpolate_fvar(0, 2, 3, &p).unwrap();
        let (_, verts) = r.faces(2).unwrap();
        let corners = r.fvar_face_values(0, 2).unwrap();
        for (&v, &c) in verts.iter().zip(&corners) {
            assert!(close(row(&q, v as usize), row(&f, c as usize), 1e-14));
        }
        let lq = r.limit(3, &q).unwrap().positions;
        let lf = r.limit_fvar(0, 3, &f).unwrap();
        for (&v, &c) in verts.iter().zip(&corners) {
            assert!(close(row(&lq, v as usize), row(&lf, c as usize), 1e-14));
        }
    }
}

#[test]
fn linear_face_varying_is_bilinear_on_a_quad() {
    // FVAR_LINEAR_ALL: the refined values of a single quad's corners are its bilinear
    // interpolant at the split points.
    let (mut d, p) = grid(1, 1);
    d.fvar_channels.push(FVarChannel {
        value_count: 4,
        value_indices: vec![0, 1, 2, 3],
    });
    let uv = [0.0, 0.0, 2.0, 0.0, 2.0, 3.0, 0.0, 3.0];
    let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 2).unwrap();
    let f = r.interpolate_fvar(0, 2, 2, &uv).unwrap();
    let q = r.interpolate(2, 3, &p).unwrap();
    let bil = Refiner::try_new(&d, Scheme::Bilinear, Options::default(), 2).unwrap();
    let qb = bil.interpolate(2, 3, &p).unwrap();
    let (_, verts) = r.faces(2).unwrap();
    let corners = r.fvar_face_values(0, 2).unwrap();
    let _ = q;
    for (&v, &c) in verts.iter().zip(&corners) {
        // The bilinear map of the unit square to [0,2]x[0,3].
        let x = qb[3 * v as usize];
        let y = qb[3 * v as usize + 1];
        assert!((f[2 * c as usize] - 2.0 * x).abs() < 1e-15);
        assert!((f[2 * c as usize + 1] - 3.0 * y).abs() < 1e-15);
    }
}

#[test]
fn left_handed_input_gives_the_same_surface() {
    let (d, p) = torus(6, 4, false);
    let mut lh = d.clone();
    lh.left_handed = true;
    let mut start = 0;
    for &n in &d.face_counts {
        lh.face_vertices[start..start + n].reverse();
        start += n;
    }
    let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 2).unwrap();
    let rl = Refiner::try_new(&lh, Scheme::Catmark, Options::default(), 2).unwrap();
    let q = r.interpolate(2, 3, &p).unwrap();
    let ql = rl.interpolate(2, 3, &p).unwrap();
    // Same points as sets (the numbering may differ, and sums run in another order): sort
    // by coordinates rounded far above the rounding error, then compare closely.
    let sorted = |v: &[f64]| {
        let mut s: Vec<[f64; 3]> = v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        let key = |c: &[f64; 3]| c.map(|x| (x * 1e6).round() as i64);
        s.sort_by_key(key);
        s
    };
    let (a, b) = (sorted(&q), sorted(&ql));
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(&b).all(|(x, y)| close(*x, *y, 1e-13)));
    // Faces come back clockwise, as given.
    let (_, fl) = rl.faces(0).unwrap();
    assert_eq!(
        fl.iter().map(|&v| v as usize).collect::<Vec<_>>(),
        lh.face_vertices
    );
}

#[test]
fn holes_propagate_to_their_children() {
    let (mut d, _) = grid(3, 3);
    d.holes = vec![4];
    let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 2).unwrap();
    let l2 = r.level(2).unwrap();
    assert_eq!(l2.face_holes.iter().filter(|&&h| h).count(), 16);
}

#[test]
fn non_manifold_edges_are_infinitely_sharp() {
    // Three quads sharing the edge 0-1: its midpoint is the edge point.
    let d = desc(8, &[&[0, 1, 2, 3], &[1, 0, 4, 5], &[0, 1, 6, 7]]);
    let p = [
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 1.0, -1.0, 0.0,
        0.0, 0.0, 1.0, 1.0, 0.0, 1.0,
    ];
    let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 1).unwrap();
    let q = r.interpolate(1, 3, &p).unwrap();
    let l0 = r.level(0).unwrap();
    let e = l0.find_edge(0, 1).unwrap();
    assert!(l0.edge_tags[e].non_manifold);
    assert_eq!(row(&q, 8 + 3 + e), [0.5, 0.0, 0.0]);
}

#[test]
fn fractional_edge_sharpness_blends_the_rules() {
    // Sharpness 0.25 on an interior edge: the edge point is 0.25 of the midpoint plus 0.75
    // of the smooth edge point.
    let (d, p) = grid(2, 1);
    let mut dc = d.clone();
    dc.creases.push(EdgeCrease {
        v0: 1,
        v1: 4,
        sharpness: 0.25,
    });
    let smooth = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 1).unwrap();
    let sharp = Refiner::try_new(&dc, Scheme::Catmark, Options::default(), 1).unwrap();
    let e = smooth.level(0).unwrap().find_edge(1, 4).unwrap();
    let ev = 6 + 2 + e;
    let qs = smooth.interpolate(1, 3, &p).unwrap();
    let qc = sharp.interpolate(1, 3, &p).unwrap();
    let mid = [1.0, 0.5, 0.0];
    let expected: Vec<f64> = (0..3)
        .map(|k| 0.25 * mid[k] + 0.75 * qs[3 * ev + k])
        .collect();
    assert!(close(
        row(&qc, ev),
        [expected[0], expected[1], expected[2]],
        1e-15
    ));
}

#[test]
fn bad_input_has_its_own_error() {
    let (d, _) = cube();
    let opts = Options::default();
    let err = |d: &TopologyDescriptor, s: Scheme| Refiner::try_new(d, s, opts, 1).unwrap_err();
    let mut x = d.clone();
    x.face_vertices[5] = 8;
    assert!(matches!(
        err(&x, Scheme::Catmark),
        Error::FaceVertexOutOfRange {
            face: 1,
            corner: 1,
            vertex: 8,
            ..
        }
    ));
    let x = desc(3, &[&[0, 1]]);
    assert!(matches!(
        err(&x, Scheme::Catmark),
        Error::FaceTooSmall { face: 0, size: 2 }
    ));
    let mut x = desc(4, &[&[0, 1, 0, 2]]);
    assert!(matches!(
        err(&x, Scheme::Catmark),
        Error::RepeatedFaceVertex { face: 0, vertex: 0 }
    ));
    // On request the folded face is refined as OpenSubdiv refines it: each doubled edge is
    // met twice by the face, so it gets a second instance and both are non-manifold.
    x.allow_repeated_vertices = true;
    let r = Refiner::try_new(&x, Scheme::Catmark, opts, 1).unwrap();
    let base = r.level(0).unwrap();
    assert_eq!(base.edge_count(), 4);
    assert!(base.edge_tags.iter().all(|t| t.non_manifold));
    assert_eq!(r.level(1).unwrap().face_count(), 4);
    // Positions within a face are 16-bit (OpenSubdiv's limit): 65535 vertices at most.
    let big = |n: usize| TopologyDescriptor {
        vertex_count: n,
        face_counts: vec![n],
        face_vertices: (0..n).collect(),
        ..TopologyDescriptor::default()
    };
    assert!(matches!(
        err(&big(65536), Scheme::Bilinear),
        Error::SizeOverflow { .. }
    ));
    assert!(Refiner::try_new(&big(3000), Scheme::Bilinear, opts, 1).is_ok());
    // A consecutive repeat is a degenerate edge, refined as OpenSubdiv does.
    let x = desc(3, &[&[0, 1, 1, 2]]);
    assert!(Refiner::try_new(&x, Scheme::Catmark, opts, 1).is_ok());
    let mut x = d.clone();
    x.creases.push(EdgeCrease {
        v0: 0,
        v1: 7,
        sharpness: 1.0,
    });
    assert!(matches!(
        err(&x, Scheme::Catmark),
        Error::CreaseNotAnEdge {
            crease: 0,
            v0: 0,
            v1: 7
        }
    ));
    for bad in [-1.0, f64::NAN] {
        let mut x = d.clone();
        x.creases.push(EdgeCrease {
            v0: 0,
            v1: 1,
            sharpness: bad,
        });
        assert!(matches!(
            err(&x, Scheme::Catmark),
            Error::InvalidSharpness { what: "crease", .. }
        ));
        let mut x = d.clone();
        x.corners.push(VertexCorner {
            vertex: 0,
            sharpness: bad,
        });
        assert!(matches!(
            err(&x, Scheme::Catmark),
            Error::InvalidSharpness { what: "corner", .. }
        ));
    }
    let mut x = d.clone();
    x.holes.push(6);
    assert!(matches!(
        err(&x, Scheme::Catmark),
        Error::HoleOutOfRange {
            index: 0,
            face: 6,
            face_count: 6
        }
    ));
    assert!(matches!(
        err(&d, Scheme::Loop),
        Error::NonTriangleFace {
            scheme: "loop",
            face: 0,
            size: 4
        }
    ));
    let mut x = d.clone();
    x.fvar_channels.push(FVarChannel {
        value_count: 4,
        value_indices: vec![0; 24],
    });
    x.fvar_channels[0].value_indices[7] = 4;
    assert!(matches!(
        err(&x, Scheme::Catmark),
        Error::FVarIndexOutOfRange {
            channel: 0,
            corner: 7,
            value: 4,
            value_count: 4
        }
    ));
    let mut x = d.clone();
    x.fvar_channels.push(FVarChannel {
        value_count: 4,
        value_indices: vec![0; 23],
    });
    assert!(matches!(
        err(&x, Scheme::Catmark),
        Error::CountMismatch {
            expected: 24,
            found: 23,
            ..
        }
    ));
    let mut x = d.clone();
    x.corners.push(VertexCorner {
        vertex: 9,
        sharpness: 1.0,
    });
    assert!(matches!(
        err(&x, Scheme::Catmark),
        Error::IndexOutOfRange { index: 9, len: 8 }
    ));
    assert!(matches!(
        Refiner::try_new(&d, Scheme::Catmark, opts, 11).unwrap_err(),
        Error::TooManyLevels {
            levels: 11,
            max: 10
        }
    ));
    // 6 quads refined 10 times would need 6 * 4^10 faces: fine; a vertex count beyond the
    // memory bound is refused before anything is allocated.
    let mut x = d.clone();
    x.vertex_count = usize::MAX / 2;
    assert!(matches!(
        err(&x, Scheme::Catmark),
        Error::SizeOverflow { .. }
    ));
    let big = desc(4, &[&[0, 1, 2, 3]]);
    let r = Refiner::try_new(&big, Scheme::Catmark, opts, 10);
    assert!(r.is_ok());
    // Data errors.
    let r = Refiner::try_new(&d, Scheme::Catmark, opts, 1).unwrap();
    let mut p = vec![0.0; 24];
    p[5] = f64::NAN;
    assert!(matches!(
        r.interpolate(1, 3, &p).unwrap_err(),
        Error::NonFinite { index: 5, .. }
    ));
    assert!(matches!(
        r.interpolate(1, 3, &p[..23]).unwrap_err(),
        Error::CountMismatch { .. }
    ));
    assert!(matches!(
        r.interpolate(2, 3, &[0.0; 24]).unwrap_err(),
        Error::IndexOutOfRange { index: 2, len: 2 }
    ));
}

#[test]
fn varying_data_is_bilinear_and_face_data_is_inherited() {
    let (d, p) = torus(5, 4, false);
    let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 2).unwrap();
    let bil = {
        let b = Refiner::try_new(&d, Scheme::Bilinear, Options::default(), 2).unwrap();
        b.interpolate(2, 3, &p).unwrap()
    };
    // Varying interpolation of a Catmull-Clark mesh is the bilinear scheme's refinement.
    assert_eq!(r.interpolate_varying(2, 3, &p).unwrap(), bil);
    let ids: Vec<f64> = (0..d.face_counts.len()).map(|f| f as f64).collect();
    let per_face = r.interpolate_face_uniform(2, 1, &ids).unwrap();
    assert_eq!(per_face.len(), 20 * 16);
    // Children are numbered parent by parent, one per corner (quads: four each).
    let expected: Vec<f64> = ids
        .iter()
        .flat_map(|&f| std::iter::repeat_n(f, 16))
        .collect();
    assert_eq!(per_face, expected);
    // Loop splits each triangle in four.
    let (t, _) = torus(4, 3, true);
    let r = Refiner::try_new(&t, Scheme::Loop, Options::default(), 1).unwrap();
    let ids: Vec<f64> = (0..t.face_counts.len()).map(|f| f as f64).collect();
    let per_face = r.interpolate_face_uniform(1, 1, &ids).unwrap();
    let expected: Vec<f64> = ids
        .iter()
        .flat_map(|&f| std::iter::repeat_n(f, 4))
        .collect();
    assert_eq!(per_face, expected);
}

/// A creased cube: semi-sharp and infinitely sharp edges and a semi-sharp corner, so that
/// rules change from level to level.
fn creased_cube() -> (TopologyDescriptor, Vec<f64>) {
    let (mut d, p) = cube();
    for (v0, v1, s) in [(0, 1, 1.5), (1, 3, 2.25), (3, 2, 0.5), (4, 5, 10.0)] {
        d.creases.push(EdgeCrease {
            v0,
            v1,
            sharpness: s,
        });
    }
    d.corners.push(VertexCorner {
        vertex: 6,
        sharpness: 1.75,
    });
    (d, p)
}

#[test]
fn the_last_level_derives_the_tags_a_stored_level_holds() {
    // Refined to level L, the last level stores no vertex tags and interpolation derives
    // them from level L - 1; refined to L + 1, level L is complete and stores them. The
    // data at level L must be the same doubles either way.
    let (d, p) = creased_cube();
    for creasing in [CreasingMethod::Uniform, CreasingMethod::Chaikin] {
        for scheme in [Scheme::Catmark, Scheme::Bilinear] {
            let opts = Options {
                creasing,
                ..Options::default()
            };
            for level in 1..=3 {
                let last = Refiner::try_new(&d, scheme, opts, level).unwrap();
                let inner = Refiner::try_new(&d, scheme, opts, level + 1).unwrap();
                assert_eq!(
                    last.interpolate(level, 3, &p).unwrap(),
                    inner.interpolate(level, 3, &p).unwrap(),
                    "{scheme:?} {creasing:?} level {level}"
                );
                assert_eq!(
                    last.stencils(level).unwrap().apply(3, &p).unwrap(),
                    inner.stencils(level).unwrap().apply(3, &p).unwrap()
                );
            }
        }
    }
}

#[test]
fn interpolation_into_a_buffer_and_every_width_agree() {
    let (d, p) = creased_cube();
    let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 2).unwrap();
    let n = r.level_faces(2).unwrap().vertex_count;
    // Widths 1 to 4 have kernels of their own, wider data the general one: every width
    // must give, per component, the doubles of width 1.
    let components: Vec<Vec<f64>> = (0..6)
        .map(|k| {
            let base: Vec<f64> = (0..8).map(|v| p[3 * v + k % 3] * (k + 1) as f64).collect();
            r.interpolate(2, 1, &base).unwrap()
        })
        .collect();
    for width in 1..=6 {
        let base: Vec<f64> = (0..8)
            .flat_map(|v| (0..width).map(move |k| (v, k)))
            .map(|(v, k)| p[3 * v + k % 3] * (k + 1) as f64)
            .collect();
        let all = r.interpolate(2, width, &base).unwrap();
        for (i, row) in all.chunks(width).enumerate() {
            for (k, &x) in row.iter().enumerate() {
                assert_eq!(x, components[k][i], "width {width}");
            }
        }
        // Into a longer buffer: the same values, the tail untouched.
        let mut buf = vec![7.0; n * width + 5];
        r.interpolate_into(2, width, &base, &mut buf).unwrap();
        assert_eq!(&buf[..n * width], &all[..]);
        assert!(buf[n * width..].iter().all(|&x| x == 7.0));
    }
    // Level 0 is a copy; a short buffer is an error and nothing is written.
    let mut buf = vec![0.0; 24];
    r.interpolate_into(0, 3, &p, &mut buf).unwrap();
    assert_eq!(buf, p);
    let mut short = vec![7.0; 3 * n - 1];
    assert!(matches!(
        r.interpolate_into(2, 3, &p, &mut short).unwrap_err(),
        Error::BufferTooSmall { .. }
    ));
    assert!(short.iter().all(|&x| x == 7.0));
}
