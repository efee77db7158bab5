//! OpenSubdiv-compatible limit evaluation (`LimitMode::Compatible`, Bfr's surface). Where
//! Bfr's patches are regular B-spline patches it must equal the exact limit surface (an
//! independent path: local refinement until regular); at vertices Gregory end caps
//! interpolate the limit positions (`Refiner::limit`); the sub-faces of n-gons join up.
//! The numbers against OpenSubdiv's own `Bfr::Surface` are checked in cpp-tests (osd_bfr).

use knotwork::subdiv::*;

mod common;
use common::{desc, torus, Rng};

fn grid(n: usize) -> (TopologyDescriptor, Vec<f64>) {
    common::wavy_grid(n)
}

fn surfaces(d: &TopologyDescriptor, p: &[f64], options: Options) -> (LimitSurface, LimitSurface) {
    let c =
        LimitSurface::try_new(d, Scheme::Catmark, options, LimitMode::Compatible, 3, p).unwrap();
    let e = LimitSurface::try_new(d, Scheme::Catmark, options, LimitMode::Exact, 3, p).unwrap();
    (c, e)
}

/// The largest coordinate difference over the common length of `x` and `y`.
fn gap(x: &[f64], y: &[f64]) -> f64 {
    x.iter()
        .zip(y)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
}

fn max_diff(a: &LimitSample, b: &LimitSample) -> [f64; 3] {
    let d = gap;
    [
        d(&a.p, &b.p),
        d(&a.du, &b.du).max(d(&a.dv, &b.dv)),
        d(&a.duu, &b.duu)
            .max(d(&a.duv, &b.duv))
            .max(d(&a.dvv, &b.dvv)),
    ]
}

/// Compatible and exact agree on `faces` at random and grid parameters.
fn check_equal(c: &LimitSurface, e: &LimitSurface, faces: &[usize], label: &str) {
    let mut rng = Rng(7);
    let mut worst = [0.0f64; 3];
    for &f in faces {
        let mut params: Vec<(f64, f64)> = (0..6).map(|_| (rng.f(), rng.f())).collect();
        params.extend([(0.5, 0.5), (0.25, 0.75), (1.0, 0.5), (0.0, 0.3)]);
        for (u, v) in params {
            let a = c.evaluate(f, u, v).unwrap();
            let b = e.evaluate(f, u, v).unwrap();
            let m = max_diff(&a, &b);
            for k in 0..3 {
                worst[k] = worst[k].max(m[k]);
            }
        }
    }
    eprintln!(
        "{label}: compatible vs exact max |dP| {:.2e}, |dD1| {:.2e}, |dD2| {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(
        worst[0] < 1e-13 && worst[1] < 1e-12 && worst[2] < 1e-10,
        "{label}: {worst:?}"
    );
}

#[test]
fn regular_faces_are_the_exact_bspline_patches() {
    // A regular torus: every face is one bicubic patch in both modes.
    let (d, p) = torus(8, 6, false);
    let (c, e) = surfaces(&d, &p, Options::default());
    check_equal(
        &c,
        &e,
        &(0..d.face_counts.len()).collect::<Vec<_>>(),
        "torus",
    );
}

/// A 6 x 6 grid with a crease of `sharpness` straight across row j = 3, edge-and-corner
/// boundaries: compatible and exact modes on `faces`.
fn creased_grid(sharpness: f64) -> (LimitSurface, LimitSurface) {
    let (mut d, p) = grid(6);
    let id = |i: usize, j: usize| j * 7 + i;
    for i in 0..6 {
        d.creases.push(EdgeCrease {
            v0: id(i, 3),
            v1: id(i + 1, 3),
            sharpness,
        });
    }
    let options = Options {
        vtx_boundary: VtxBoundaryInterpolation::EdgeAndCorner,
        ..Options::default()
    };
    surfaces(&d, &p, options)
}

#[test]
fn regular_boundary_corner_and_inf_crease_faces_match_the_exact_surface() {
    // The infinitely sharp crease bisects regular vertices, so the faces beside it are
    // regular patches with a boundary mask; every face of the grid (interior, boundary,
    // corner, beside the crease) matches. The crease's ends at the boundary are regular too
    // (a T of sharp edges is an inf-sharp corner of valence 3, all edges sharp).
    let (c, e) = creased_grid(10.0);
    check_equal(&c, &e, &(0..36).collect::<Vec<_>>(), "creased grid");
}

#[test]
fn decayed_semi_sharp_creases_leave_regular_patches() {
    // Sharpness 1.5: isolated until it decays (two levels), then the patches are regular,
    // so the compatible surface is the exact one.
    let (c, e) = creased_grid(1.5);
    check_equal(&c, &e, &(12..24).collect::<Vec<_>>(), "semi-sharp grid");
}

#[test]
fn parameterization_follows_bfr() {
    assert_eq!(
        Parameterization::of(Scheme::Catmark, 4),
        Parameterization::Quad
    );
    assert_eq!(
        Parameterization::of(Scheme::Loop, 3),
        Parameterization::Triangle
    );
    // udim = 2 for triangles and quads' neighbours, 3 up to 9 sides, then 1 + floor(sqrt(n-1)).
    for (n, udim) in [(3, 2), (5, 3), (9, 3), (10, 4), (17, 5), (26, 6)] {
        assert_eq!(
            Parameterization::of(Scheme::Catmark, n),
            Parameterization::QuadSubFaces { faces: n, udim }
        );
    }
}

#[test]
fn holes_have_no_limit_surface_and_bad_parameters_are_rejected() {
    let (mut d, p) = grid(3);
    d.holes = vec![4];
    let c = LimitSurface::try_new(
        &d,
        Scheme::Catmark,
        Options::default(),
        LimitMode::Compatible,
        3,
        &p,
    )
    .unwrap();
    assert!(!c.has_limit(4).unwrap());
    assert!(c.has_limit(3).unwrap());
    assert!(matches!(
        c.evaluate(4, 0.5, 0.5),
        Err(knotwork::Error::NoLimitSurface { face: 4, .. })
    ));
    assert!(matches!(
        c.evaluate(9, 0.5, 0.5),
        Err(knotwork::Error::IndexOutOfRange { .. })
    ));
    for (u, v) in [(1.5, 0.5), (0.5, -0.1), (f64::NAN, 0.5)] {
        assert!(matches!(
            c.evaluate(0, u, v),
            Err(knotwork::Error::ParameterOutOfDomain { .. })
        ));
    }
    assert!(matches!(
        LimitSurface::try_new(
            &d,
            Scheme::Loop,
            Options::default(),
            LimitMode::Compatible,
            3,
            &p
        ),
        Err(knotwork::Error::Unsupported(_)) | Err(knotwork::Error::NonTriangleFace { .. })
    ));
}

/// A pentagonal prism (two pentagons, five quads), slightly irregular.
fn prism() -> (TopologyDescriptor, Vec<f64>) {
    let mut p = Vec::new();
    for z in [0.0, 1.3] {
        for k in 0..5 {
            let a = std::f64::consts::TAU * k as f64 / 5.0;
            let r = 1.0 + 0.1 * k as f64;
            p.extend([r * a.cos(), r * a.sin(), z + 0.05 * k as f64]);
        }
    }
    let mut faces = vec![vec![4, 3, 2, 1, 0], vec![5, 6, 7, 8, 9]];
    for k in 0..5 {
        let n = (k + 1) % 5;
        faces.push(vec![k, n, n + 5, k + 5]);
    }
    (desc(10, &faces), p)
}

/// Sub-face `k`'s origin in the parameterization of an n-gon with `udim` columns.
fn tile(k: usize, udim: usize) -> (f64, f64) {
    ((k % udim) as f64, (k / udim) as f64)
}

fn eval_n_gon_checks(mode: LimitMode, tol: f64) {
    let (d, p) = prism();
    let s = LimitSurface::try_new(&d, Scheme::Catmark, Options::default(), mode, 3, &p).unwrap();
    let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 1).unwrap();
    let p1 = r.interpolate(1, 3, &p).unwrap();
    let lim1 = r.limit(3, &p1).unwrap().positions;
    let udim = match s.parameterization(0).unwrap() {
        Parameterization::QuadSubFaces { faces: 5, udim } => udim,
        other => panic!("{other:?}"),
    };
    assert_eq!(udim, 3);
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol);
    // The limit positions of level 1 (all quads, where the limit masks are exact; at level 0
    // they are not next to the n-gons) at the corners of the pentagons' sub-faces.
    let l0 = r.level(0).unwrap();
    let l1 = r.level(1).unwrap();
    for f in 0..2 {
        let child = |k: usize| l1.face(l0.face_vertices.offsets[f] as usize + k);
        let at = |x: u32| &lim1[3 * x as usize..3 * x as usize + 3];
        for k in 0..5 {
            let (tu, tv) = tile(k, udim);
            let at_vertex = s.evaluate(f, tu, tv).unwrap();
            assert_eq!(child(k)[0] as usize, d.face_vertices[5 * f + k]);
            assert!(
                close(&at_vertex.p, at(child(k)[0])),
                "{mode:?} face {f} corner {k}: {:?} vs {:?}",
                at_vertex.p,
                at(child(k)[0])
            );
            let at_centre = s.evaluate(f, tu + 0.5, tv + 0.5).unwrap();
            assert!(
                close(&at_centre.p, at(child(k)[2])),
                "{mode:?} face {f} centre via {k}"
            );
            // Sub-face k's edge towards the centre from edge k's midpoint is sub-face k+1's
            // edge from the same midpoint: (1/2, τ/2) in k is (τ/2, 1/2) in k+1.
            let (nu, nv) = tile((k + 1) % 5, udim);
            for tau in [0.1, 0.37, 0.8] {
                let a = s.evaluate(f, tu + 0.5, tv + 0.5 * tau).unwrap();
                let b = s.evaluate(f, nu + 0.5 * tau, nv + 0.5).unwrap();
                assert!(
                    close(&a.p, &b.p),
                    "{mode:?} face {f} seam {k}: {:?} vs {:?}",
                    a.p,
                    b.p
                );
            }
        }
        // Outside the sub-faces: between tiles, beyond the grid.
        for (u, v) in [(0.6, 0.2), (2.2, 1.2), (-0.1, 0.0), (3.1, 0.0)] {
            assert!(matches!(
                s.evaluate(f, u, v),
                Err(knotwork::Error::ParameterOutOfDomain { .. })
            ));
        }
    }
}

#[test]
fn n_gons_exact_mode_interpolates_limits_and_joins_its_sub_faces() {
    eval_n_gon_checks(LimitMode::Exact, 1e-13);
}

#[test]
fn n_gons_compatible_mode_interpolates_limits_and_joins_its_sub_faces() {
    // Gregory end caps interpolate the limit positions at their corners and agree along
    // shared edges (their boundary curves come from the shared corners' data).
    eval_n_gon_checks(LimitMode::Compatible, 1e-13);
}

#[test]
fn parameter_grids_cover_each_domain() {
    let q = Parameterization::Quad.grid(4);
    assert_eq!(q.len(), 25);
    assert!(q.contains(&(0.0, 0.0)) && q.contains(&(1.0, 1.0)) && q.contains(&(0.25, 0.75)));
    let t = Parameterization::Triangle.grid(4);
    assert_eq!(t.len(), 15);
    assert!(t.iter().all(|&(u, v)| u + v <= 1.0));
    let p = Parameterization::of(Scheme::Catmark, 5);
    let g = p.grid(4);
    assert_eq!(g.len(), 5 * 25);
    // Every point lies in its sub-face: sub-face k's points come k-th.
    for (i, &(u, v)) in g.iter().enumerate() {
        assert!(p.locate(u, v).is_ok(), "({u}, {v})");
        let k = i / 25;
        let (tu, tv) = tile(k, 3);
        assert!(u >= tu && u <= tu + 0.5 && v >= tv && v <= tv + 0.5);
    }
}

#[test]
fn the_modes_agree_on_regular_meshes_and_differ_near_extraordinary_vertices() {
    let (d, p) = torus(6, 5, false);
    let dev = mode_deviation(&d, Scheme::Catmark, Options::default(), 3, &p, 4).unwrap();
    assert!(dev.iter().all(|&x| x < 1e-13), "{dev:?}");
    // The prism: every face touches valence-3 vertices (the pentagons a valence-5 face
    // point); the Gregory end caps Bfr uses near them are an approximation, close to the
    // exact surface but not equal to it.
    let (d, p) = prism();
    // (Samples off the dyadic points, where the end caps interpolate the limit positions.)
    let dev = mode_deviation(&d, Scheme::Catmark, Options::default(), 3, &p, 5).unwrap();
    eprintln!("prism: compatible vs exact per face {dev:?}");
    assert!(
        dev.iter().all(|&x| x.is_finite() && x > 1e-9 && x < 2e-2),
        "{dev:?}"
    );
}

/// An octahedron (every vertex of valence 4: extraordinary for Loop), slightly irregular.
fn octahedron() -> (TopologyDescriptor, Vec<f64>) {
    let p = vec![
        1.0, 0.0, 0.0, -1.1, 0.0, 0.0, 0.0, 1.2, 0.0, 0.0, -0.9, 0.0, 0.0, 0.0, 1.05, 0.0, 0.0,
        -1.0,
    ];
    let faces = vec![
        vec![0, 2, 4],
        vec![2, 1, 4],
        vec![1, 3, 4],
        vec![3, 0, 4],
        vec![2, 0, 5],
        vec![1, 2, 5],
        vec![3, 1, 5],
        vec![0, 3, 5],
    ];
    (desc(6, &faces), p)
}

/// The corners and edge midpoints of base triangle `f` of a Loop refiner, as (u, v) and the
/// level-1 vertex there (child 3 is [e1, e2, e0]; children 0..2 hold the corners).
fn level_one_points(r: &Refiner, f: usize) -> [((f64, f64), u32); 6] {
    let l1 = r.level(1).unwrap();
    let c3 = l1.face(4 * f + 3);
    [
        ((0.0, 0.0), l1.face(4 * f)[0]),
        ((1.0, 0.0), l1.face(4 * f + 1)[1]),
        ((0.0, 1.0), l1.face(4 * f + 2)[2]),
        ((0.5, 0.0), c3[2]),
        ((0.5, 0.5), c3[0]),
        ((0.0, 0.5), c3[1]),
    ]
}

/// Loop: at the corners and edge midpoints of every base triangle the compatible surface is
/// the limit position of the level-1 vertex there (box splines and Gregory triangles
/// interpolate them); first and second derivatives agree with central differences inside
/// sub-triangles of every orientation (the centre ones are turned by half a turn).
fn check_loop(d: &TopologyDescriptor, p: &[f64], label: &str) {
    let o = Options::default();
    let s = LimitSurface::try_new(d, Scheme::Loop, o, LimitMode::Compatible, 3, p).unwrap();
    let r = Refiner::try_new(d, Scheme::Loop, o, 1).unwrap();
    let p1 = r.interpolate(1, 3, p).unwrap();
    let lim1 = r.limit(3, &p1).unwrap().positions;
    let mut worst = [0.0f64; 3];
    for f in 0..d.face_counts.len() {
        assert_eq!(s.parameterization(f).unwrap(), Parameterization::Triangle);
        for ((u, v), x) in level_one_points(&r, f) {
            let a = s.evaluate(f, u, v).unwrap();
            let want = &lim1[3 * x as usize..3 * x as usize + 3];
            let e =
                a.p.iter()
                    .zip(want)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            worst[0] = worst[0].max(e);
        }
        // Derivatives inside box-spline sub-triangles (Gregory patches differentiate only
        // approximately, as in OpenSubdiv): the centre of child 0 (0.1, 0.17), child 3
        // (0.3, 0.3), the centre of child 1 (0.62, 0.13), child 3 again (0.4, 0.35).
        let h = 1e-5;
        for (u, v) in [(0.1, 0.17), (0.3, 0.3), (0.62, 0.13), (0.4, 0.35)] {
            let at = |du: f64, dv: f64| s.evaluate(f, u + du, v + dv).unwrap();
            let c = at(0.0, 0.0);
            let (pu, mu, pv, mv) = (at(h, 0.0), at(-h, 0.0), at(0.0, h), at(0.0, -h));
            for k in 0..3 {
                let fu = (pu.p[k] - mu.p[k]) / (2.0 * h);
                let fv = (pv.p[k] - mv.p[k]) / (2.0 * h);
                worst[1] = worst[1].max((fu - c.du[k]).abs()).max((fv - c.dv[k]).abs());
                let fuu = (pu.du[k] - mu.du[k]) / (2.0 * h);
                let fvv = (pv.dv[k] - mv.dv[k]) / (2.0 * h);
                let fuv = (pv.du[k] - mv.du[k]) / (2.0 * h);
                worst[2] = worst[2]
                    .max((fuu - c.duu[k]).abs())
                    .max((fvv - c.dvv[k]).abs())
                    .max((fuv - c.duv[k]).abs());
            }
        }
    }
    eprintln!(
        "{label}: vertices {:.1e}, d1 vs differences {:.1e}, d2 {:.1e}",
        worst[0], worst[1], worst[2]
    );
    assert!(
        worst[0] < 1e-13 && worst[1] < 1e-6 && worst[2] < 1e-4,
        "{label}: {worst:?}"
    );
}

#[test]
fn loop_regular_and_extraordinary_triangles_interpolate_limits_with_consistent_derivatives() {
    let (d, p) = torus(6, 5, true);
    check_loop(&d, &p, "loop torus (regular)");
    let (d, p) = octahedron();
    check_loop(&d, &p, "loop octahedron (valence 4)");
}

#[test]
fn bilinear_faces_are_bilinear_patches_of_the_control_points() {
    // Bilinear subdivision converges to the control mesh's bilinear patches: the limit at
    // dyadic points is the refined vertex there. Checked on the prism (quads and pentagon
    // sub-faces) at the corners and centres of the level-1 faces, plus derivatives.
    let (d, p) = prism();
    let o = Options::default();
    let s = LimitSurface::try_new(&d, Scheme::Bilinear, o, LimitMode::Compatible, 3, &p).unwrap();
    let r = Refiner::try_new(&d, Scheme::Bilinear, o, 1).unwrap();
    let p1 = r.interpolate(1, 3, &p).unwrap();
    let l0 = r.level(0).unwrap();
    let l1 = r.level(1).unwrap();
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-14);
    for f in 0..d.face_counts.len() {
        let n = d.face_counts[f];
        let param = s.parameterization(f).unwrap();
        for k in 0..n {
            let child = l1.face(l0.face_vertices.offsets[f] as usize + k);
            // Corner k of the face and its centre in the face's (u, v).
            let ((u0, v0), (uc, vc)) = match param {
                Parameterization::Quad => (
                    [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)][k],
                    (0.5, 0.5),
                ),
                Parameterization::QuadSubFaces { udim, .. } => {
                    let (tu, tv) = tile(k, udim);
                    ((tu, tv), (tu + 0.5, tv + 0.5))
                }
                Parameterization::Triangle => unreachable!(),
            };
            // A quad's child k holds the parent's corner k at its corner k (OpenSubdiv keeps
            // quads' orientation), an n-gon's at its corner 0.
            let (corner, centre) = if n == 4 {
                (child[k], child[(k + 2) % 4])
            } else {
                (child[0], child[2])
            };
            let a = s.evaluate(f, u0, v0).unwrap();
            assert!(
                close(&a.p, &p1[3 * corner as usize..][..3]),
                "face {f} corner {k}"
            );
            let c = s.evaluate(f, uc, vc).unwrap();
            assert!(
                close(&c.p, &p1[3 * centre as usize..][..3]),
                "face {f} centre"
            );
        }
    }
    // Derivatives of a bilinear quad: du = (P1 - P0)(1 - v) + (P2 - P3) v.
    let q = s.evaluate(2, 0.3, 0.6).unwrap();
    let fv = &d.face_vertices[10..14];
    let pt = |i: usize, c: usize| p[3 * fv[i] + c];
    for c in 0..3 {
        let du = (pt(1, c) - pt(0, c)) * 0.4 + (pt(2, c) - pt(3, c)) * 0.6;
        let duv = pt(0, c) - pt(1, c) + pt(2, c) - pt(3, c);
        assert!((q.du[c] - du).abs() < 1e-14 && (q.duv[c] - duv).abs() < 1e-14);
        assert_eq!(q.duu[c], 0.0);
    }
}

#[test]
fn loop_exact_mode_equals_refined_limits_and_differs_from_the_end_caps() {
    let (d, p) = octahedron();
    let o = Options::default();
    let e = LimitSurface::try_new(&d, Scheme::Loop, o, LimitMode::Exact, 3, &p).unwrap();
    // Level-2 vertices at the dyadic points of face 0: through child c then child c' of it.
    let r = Refiner::try_new(&d, Scheme::Loop, o, 2).unwrap();
    let p2 = r.interpolate(2, 3, &p).unwrap();
    let lim2 = r.limit(3, &p2).unwrap().positions;
    let l2 = r.level(2).unwrap();
    // Child c of a triangle: its corner k sits at these parent coordinates.
    let frame = |c: usize| -> [(f64, f64); 3] {
        match c {
            0 => [(0.0, 0.0), (0.5, 0.0), (0.0, 0.5)],
            1 => [(0.5, 0.0), (1.0, 0.0), (0.5, 0.5)],
            2 => [(0.0, 0.5), (0.5, 0.5), (0.0, 1.0)],
            _ => [(0.5, 0.5), (0.0, 0.5), (0.5, 0.0)],
        }
    };
    let map = |c: usize, (s, t): (f64, f64)| {
        let fr = frame(c);
        (
            fr[0].0 + s * (fr[1].0 - fr[0].0) + t * (fr[2].0 - fr[0].0),
            fr[0].1 + s * (fr[1].1 - fr[0].1) + t * (fr[2].1 - fr[0].1),
        )
    };
    let mut worst = 0.0f64;
    for c1 in 0..4 {
        for c2 in 0..4 {
            // Grandchild c2 of child c1 of face 0; its corner k in face 0's coordinates.
            let g = 4 * c1 + c2;
            for (k, local) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)].into_iter().enumerate() {
                let (u, v) = map(c1, map(c2, local));
                let x = l2.face(g)[k] as usize;
                let a = e.evaluate(0, u, v).unwrap();
                let err =
                    a.p.iter()
                        .zip(&lim2[3 * x..3 * x + 3])
                        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                worst = worst.max(err);
            }
        }
    }
    assert!(worst < 1e-13, "exact Loop vs level-2 limits: {worst:e}");
    // Derivatives against differences near an extraordinary vertex (exact everywhere).
    let h = 1e-5;
    let at = |du: f64, dv: f64| e.evaluate(0, 0.03 + du, 0.02 + dv).unwrap();
    let c = at(0.0, 0.0);
    for k in 0..3 {
        let fu = (at(h, 0.0).p[k] - at(-h, 0.0).p[k]) / (2.0 * h);
        let fuu = (at(h, 0.0).du[k] - at(-h, 0.0).du[k]) / (2.0 * h);
        assert!(
            (fu - c.du[k]).abs() < 1e-6 && (fuu - c.duu[k]).abs() < 1e-3,
            "{k}"
        );
    }
    // The end caps approximate this surface: close, not equal.
    let dev = mode_deviation(&d, Scheme::Loop, o, 3, &p, 5).unwrap();
    assert!(dev.iter().all(|&x| x > 1e-9 && x < 2e-2), "{dev:?}");
    let (d, p) = torus(6, 5, true);
    let dev = mode_deviation(&d, Scheme::Loop, o, 3, &p, 5).unwrap();
    assert!(dev.iter().all(|&x| x < 1e-13), "{dev:?}");
}

#[test]
fn interior_valence_two_vertices_take_their_true_limit_in_both_modes() {
    // A pillow: two quads on the same four vertices, every vertex interior of valence 2.
    // Refinement moves vertex 0 towards (4 v0 + 4 (v1 + v3) + 2 v2) / 14 (Catmull–Clark's
    // general limit mask with n = 2); OpenSubdiv's limit mask, and `Refiner::limit` with it,
    // keeps it in place.
    let d = desc(4, &[[0, 1, 2, 3], [3, 2, 1, 0]]);
    let p = vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.1, 1.2, 1.0, 0.0, 0.0, 0.9, 0.3];
    let want: Vec<f64> = (0..3)
        .map(|c| (4.0 * p[c] + 4.0 * (p[3 + c] + p[9 + c]) + 2.0 * p[6 + c]) / 14.0)
        .collect();
    let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), 10).unwrap();
    let q = r.interpolate(10, 3, &p).unwrap();
    let refined_gap = gap(&q, &want);
    assert!(
        refined_gap < 1e-5,
        "level-10 vertex {:?} vs {want:?}",
        &q[0..3]
    );
    for mode in [LimitMode::Compatible, LimitMode::Exact] {
        let s =
            LimitSurface::try_new(&d, Scheme::Catmark, Options::default(), mode, 3, &p).unwrap();
        let at = s.evaluate(0, 0.0, 0.0).unwrap().p;
        assert!(gap(&at, &want) < 1e-14, "{mode:?}: {at:?} vs {want:?}");
    }
}

#[test]
fn loop_interior_valence_two_vertices_take_their_limit_mask_in_both_modes() {
    // A Loop pillow: two triangles on the same three vertices, every vertex interior of
    // valence 2. Loop's vertex rule with β = (5/8 - (3/8 + cos(2π/n)/4)²) / n = 39/128 and its
    // limit mask (ω v + Σ v_i) / (ω + n), ω = 3 / (8 β) = 16/13 (Loop 1987), give
    // (16 v0 + 13 (v1 + v2)) / 42; unlike Catmull–Clark, OpenSubdiv's Loop mask has no special
    // case at valence 2. The refined position of the vertex converges to it by the factor
    // 5/8 - n β = 1/64 per level (the eigenvalues 1/8 of the ring's other modes have
    // eigenvectors that vanish at the vertex).
    let d = desc(3, &[[0, 1, 2], [2, 1, 0]]);
    let p = vec![0.0, 0.0, 0.0, 1.0, 0.2, 0.1, 0.3, 1.1, -0.4];
    let want: Vec<f64> = (0..3)
        .map(|c| (16.0 * p[c] + 13.0 * (p[3 + c] + p[6 + c])) / 42.0)
        .collect();
    let levels = 8;
    let r = Refiner::try_new(&d, Scheme::Loop, Options::default(), levels).unwrap();
    let q = r.interpolate(levels, 3, &p).unwrap();
    // 64^-8 = 3.6e-15 of the data's spread (about 1.5).
    let refined_gap = gap(&q, &want);
    assert!(
        refined_gap < 2e-14,
        "level-{levels} vertex {:?} vs {want:?}",
        &q[0..3]
    );
    let lim = r.limit(3, &q).unwrap().positions;
    let limit_gap = gap(&lim, &want);
    assert!(
        limit_gap < 1e-13,
        "Refiner::limit {:?} vs {want:?}",
        &lim[0..3]
    );
    for mode in [LimitMode::Compatible, LimitMode::Exact] {
        let s = LimitSurface::try_new(&d, Scheme::Loop, Options::default(), mode, 3, &p).unwrap();
        for (face, (u, v)) in [(0, (0.0, 0.0)), (1, (0.0, 1.0))] {
            // Vertex 0 is corner 0 of face 0 and corner 2 of face 1.
            let at = s.evaluate(face, u, v).unwrap().p;
            assert!(
                gap(&at, &want) < 1e-14,
                "{mode:?} face {face}: {at:?} vs {want:?}"
            );
        }
    }
}

/// Loop triangles at interior valence-2 vertices (the pillows of
/// `tests/shapes/loop_val2_pillows.obj`: alone, joined to a fan at a vertex, standing on an
/// edge of four faces): in both modes the surface passes through the limit positions of the
/// level-1 vertices at the corners and edge midpoints of every triangle. Two triangles
/// sharing two edges each split off their own edge between the same two edge points, so
/// the refined neighbourhoods the evaluation descends through must keep both edges (merged,
/// they make the edge points non-manifold and move the surface by about 1 % of its size).
#[test]
fn loop_valence_two_pillows_pass_through_the_level_one_limits() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/shapes/loop_val2_pillows.obj");
    let m = knotwork::mesh::ObjMesh::read(&path).unwrap();
    let (d, o, p) = (m.descriptor(), m.options(), m.positions.clone());
    let r = Refiner::try_new(&d, Scheme::Loop, o, 1).unwrap();
    let p1 = r.interpolate(1, 3, &p).unwrap();
    let lim1 = r.limit(3, &p1).unwrap().positions;
    for mode in [LimitMode::Compatible, LimitMode::Exact] {
        let s = LimitSurface::try_new(&d, Scheme::Loop, o, mode, 3, &p).unwrap();
        let mut worst = 0.0f64;
        for f in 0..d.face_counts.len() {
            for ((u, v), x) in level_one_points(&r, f) {
                let at = s.evaluate(f, u, v).unwrap().p;
                worst = worst.max(gap(&at, &lim1[3 * x as usize..3 * x as usize + 3]));
            }
        }
        assert!(worst < 1e-13, "{mode:?}: {worst:e} from the level-1 limits");
    }
}

/// Compatible evaluation shares a face's patch tree with every later face whose control hull
/// has the same topology (tags included); the tree depends on the topology alone, so the
/// samples are bit for bit those of a surface that built the tree for that face itself. The
/// mesh repeats each feature with different values: crease sharpness 1.5 and 2.5 (same
/// topology, different trees), an infinitely sharp crease, a semi-sharp corner, an
/// extraordinary vertex (a pentagon at the centre, whose hull is an n-gon), and a random
/// wobble so that faces of one topology carry different points.
#[test]
fn shared_patch_trees_give_the_samples_of_trees_built_per_face() {
    let n = 8;
    let (mut d, mut p) = grid(n);
    let id = |i: usize, j: usize| j * (n + 1) + i;
    let mut rng = Rng(0x7A3E_55C1_0B1D_9E21);
    for x in p.iter_mut() {
        *x += 0.2 * (rng.f() - 0.5);
    }
    for (row, sharpness) in [(2, 1.5), (5, 2.5), (7, 10.0)] {
        for i in 1..n - 1 {
            d.creases.push(EdgeCrease {
                v0: id(i, row),
                v1: id(i + 1, row),
                sharpness,
            });
        }
    }
    d.corners.push(VertexCorner {
        vertex: id(1, 1),
        sharpness: 3.0,
    });
    // Split the central quad's top edge with a new vertex: the quad becomes a pentagon and
    // the face above it a pentagon too.
    let mid = d.vertex_count;
    d.vertex_count += 1;
    let (a, b) = (id(4, 4), id(5, 4));
    p.extend([4.5, 4.0, 0.3]);
    let mut faces: Vec<Vec<usize>> = Vec::new();
    let mut at = 0;
    for &c in &d.face_counts {
        let f = &d.face_vertices[at..at + c];
        at += c;
        let mut g = Vec::new();
        for k in 0..c {
            g.push(f[k]);
            let next = f[(k + 1) % c];
            if (f[k], next) == (a, b) || (f[k], next) == (b, a) {
                g.push(mid);
            }
        }
        faces.push(g);
    }
    d.face_counts = faces.iter().map(Vec::len).collect();
    d.face_vertices = faces.concat();
    assert_eq!(d.face_counts.iter().filter(|&&c| c == 5).count(), 2);
    let options = Options::default();
    let make = || {
        LimitSurface::try_new(&d, Scheme::Catmark, options, LimitMode::Compatible, 3, &p).unwrap()
    };
    let shared = make();
    let faces = d.face_counts.len();
    let mut all = (Vec::new(), Vec::new(), Vec::new());
    for f in 0..faces {
        for (u, v) in shared.parameterization(f).unwrap().grid(3) {
            all.0.push(f);
            all.1.push(u);
            all.2.push(v);
        }
    }
    let got = shared.evaluate_many(&all.0, &all.1, &all.2, 2).unwrap();
    assert_eq!(
        got,
        shared.evaluate_many(&all.0, &all.1, &all.2, 2).unwrap()
    );
    let stride = shared.stride(2);
    let mut at = 0;
    for f in 0..faces {
        let own = make();
        let params = own.parameterization(f).unwrap().grid(3);
        let k = params.len();
        let alone = own
            .evaluate_many(
                &vec![f; k],
                &params.iter().map(|x| x.0).collect::<Vec<_>>(),
                &params.iter().map(|x| x.1).collect::<Vec<_>>(),
                2,
            )
            .unwrap();
        assert!(
            alone == got[at * stride..(at + k) * stride],
            "face {f} differs"
        );
        at += k;
    }
}

/// Loop, exact mode, next to non-manifold vertices (a strip of triangles folded back on itself
/// with a fin: random shape 25 of `scripts/random_shapes.py`): the surface is continuous at
/// every corner of every face, where it is the vertex's limit. Far takes some faces at a
/// non-manifold vertex for regular patches of the vertex's manifold subset; the exact surface
/// must refine past them (it approached a point 6 % of the mesh's size from the limit).
#[test]
fn loop_exact_surface_is_continuous_at_non_manifold_vertices() {
    let p = vec![
        0.148683, 2.054585, -0.183043, 1.181189, 1.902273, -0.077640, 1.969632, 2.035406,
        -0.150243, 3.074671, 2.132896, 0.004928, 4.117784, 2.049992, 0.129925, 4.872376, 1.943471,
        -0.012242, -0.158406, -1.810757, 0.054412, 0.839290, -1.966890, -0.034230, 1.875759,
        -2.135627, -0.015703, 2.828148, -1.974769, 0.005971, 3.850832, -1.849936, -0.183789,
        4.868829, -1.873129, -0.111674,
    ];
    let faces: [[usize; 3]; 18] = [
        [0, 7, 6],
        [1, 2, 7],
        [2, 8, 7],
        [2, 3, 9],
        [2, 9, 8],
        [3, 4, 10],
        [3, 10, 9],
        [4, 5, 10],
        [5, 11, 10],
        [6, 7, 1],
        [6, 1, 0],
        [7, 8, 2],
        [7, 2, 1],
        [9, 3, 2],
        [9, 10, 4],
        [9, 4, 3],
        [10, 11, 5],
        [10, 5, 4],
    ];
    let d = TopologyDescriptor {
        vertex_count: 12,
        face_counts: vec![3; faces.len()],
        face_vertices: faces.iter().flatten().copied().collect(),
        ..Default::default()
    };
    let o = Options {
        vtx_boundary: VtxBoundaryInterpolation::None,
        ..Options::default()
    };
    let s = LimitSurface::try_new(&d, Scheme::Loop, o, LimitMode::Exact, 3, &p).unwrap();
    let mut worst = 0.0f64;
    for f in 0..faces.len() {
        if !s.has_limit(f).unwrap() {
            continue;
        }
        for ((u, v), (du, dv)) in [
            ((0.0, 0.0), (1.0, 1.0)),
            ((1.0, 0.0), (-2.0, 1.0)),
            ((0.0, 1.0), (1.0, -2.0)),
        ] {
            let at = s.evaluate(f, u, v).unwrap().p;
            let h = 1e-7;
            let near = s.evaluate(f, u + h * du, v + h * dv).unwrap().p;
            worst = worst.max(gap(&at, &near));
        }
    }
    assert!(worst < 1e-5, "{worst:e}");
}

/// The exact mode resolves every double: a query a hair's breadth from an extraordinary
/// vertex (down to 1e-300, a thousand levels of refinement) or from an edge (1 - 2^-53)
/// reaches a patch, its position tends to the vertex's limit, and its derivatives are those
/// of the same mesh moved far away (the descent keeps the points near its own origin: from
/// the mesh's origin, their differences at level 45 would keep none of their digits).
#[test]
fn exact_mode_resolves_parameters_down_to_the_smallest_doubles() {
    let shift = [1.0e3, -2.0e3, 5.0e2];
    let moved = |p: &[f64]| -> Vec<f64> {
        p.chunks_exact(3)
            .flat_map(|x| (0..3).map(move |k| x[k] + shift[k]))
            .collect()
    };
    let (prism_d, prism_p) = prism();
    let (octa_d, octa_p) = octahedron();
    for (scheme, d, p, face) in [
        (Scheme::Catmark, &prism_d, &prism_p, 2),
        (Scheme::Loop, &octa_d, &octa_p, 0),
    ] {
        let o = Options::default();
        let s = LimitSurface::try_new(d, scheme, o, LimitMode::Exact, 3, p).unwrap();
        let far = LimitSurface::try_new(d, scheme, o, LimitMode::Exact, 3, &moved(p)).unwrap();
        let at_vertex = s.evaluate(face, 0.0, 0.0).unwrap().p;
        // Towards corner 0 (an extraordinary vertex): the distance to its limit shrinks
        // with the parameter (as λ^k, k levels down), to rounding at 1e-300.
        let mut last = f64::INFINITY;
        for d in [2f64.powi(-20), 2f64.powi(-45), 2f64.powi(-70), 1e-300] {
            let e = s.evaluate(face, d, 0.7 * d).unwrap();
            let off = gap(&e.p, &at_vertex);
            assert!(
                off <= last + 1e-15,
                "{scheme:?}: {off:e} at {d:e} after {last:e}"
            );
            last = off;
            assert!(e.du.iter().chain(&e.dvv).all(|x| x.is_finite()), "{e:?}");
        }
        assert!(last < 1e-15, "{scheme:?}: {last:e}");
        // Derivatives 2^-45 from the vertex, and next to an edge, against the moved mesh.
        let by_edge = if scheme == Scheme::Loop {
            (0.3, 1e-17)
        } else {
            (0.3, 1.0 - f64::EPSILON / 2.0)
        };
        for (u, v) in [(2f64.powi(-45), 0.7 * 2f64.powi(-45)), by_edge] {
            let (a, b) = (
                s.evaluate(face, u, v).unwrap(),
                far.evaluate(face, u, v).unwrap(),
            );
            let moved_back: Vec<f64> = b.p.iter().zip(shift).map(|(x, t)| x - t).collect();
            assert!(
                gap(&a.p, &moved_back) < 1e-12,
                "{scheme:?} ({u:e}, {v}): {a:?} {b:?}"
            );
            for (x, y) in [
                (&a.du, &b.du),
                (&a.dv, &b.dv),
                (&a.duu, &b.duu),
                (&a.dvv, &b.dvv),
            ] {
                let size = x.iter().fold(1e-300f64, |m, c| m.max(c.abs()));
                let rel = gap(x, y) / size;
                assert!(rel < 1e-9, "{scheme:?} ({u:e}, {v}): {rel:e} {x:?} {y:?}");
            }
        }
    }
    // A triangle's point whose coordinates only round to the edge u + v = 1 is on it.
    let s = LimitSurface::try_new(
        &octa_d,
        Scheme::Loop,
        Options::default(),
        LimitMode::Exact,
        3,
        &octa_p,
    )
    .unwrap();
    let corner = s.evaluate(0, 0.0, 1.0).unwrap().p;
    assert!(gap(&s.evaluate(0, 1e-300, 1.0).unwrap().p, &corner) < 1e-15);
}

/// Exactly on a non-manifold edge (three faces: a fin on a strip) the exact mode gives the
/// position with NaN derivatives, each sheet having its own there: the query reaches a
/// vertex of the edge at some level (every double is a dyadic fraction), whose limit is the
/// refiner's limit at a dyadic point and, elsewhere, what the surface tends to from inside
/// the face.
#[test]
fn exact_mode_on_a_non_manifold_edge_gives_the_limit_position() {
    #[rustfmt::skip]
    let p = vec![
        0.0, 0.0, 0.0, 1.0, 0.1, 0.0, 2.0, 0.0, 0.1, 0.0, 1.0, 0.1, 1.1, 1.0, 0.0, 2.0, 1.1, 0.0,
        1.0, 0.0, 1.0, 1.1, 1.0, 1.1,
    ];
    let quads: [&[usize]; 3] = [&[0, 1, 4, 3], &[1, 2, 5, 4], &[1, 4, 7, 6]];
    let tris: [&[usize]; 6] = [
        &[0, 1, 4],
        &[0, 4, 3],
        &[1, 2, 5],
        &[1, 5, 4],
        &[1, 4, 7],
        &[1, 7, 6],
    ];
    // Face 0 meets the fin's edge 1-4 at u = 1 (quad) or u + v = 1 (triangle).
    let on_edge = |scheme: Scheme, t: f64| {
        if scheme == Scheme::Loop {
            (1.0 - t, t)
        } else {
            (1.0, t)
        }
    };
    for (scheme, faces) in [(Scheme::Catmark, &quads[..]), (Scheme::Loop, &tris[..])] {
        let d = desc(8, faces);
        let o = Options::default();
        let s = LimitSurface::try_new(&d, scheme, o, LimitMode::Exact, 3, &p).unwrap();
        // The edge's midpoint is the child vertex of the edge at level 1.
        let r = Refiner::try_new(&d, scheme, o, 1).unwrap();
        let limits = r.limit(3, &r.interpolate(1, 3, &p).unwrap()).unwrap();
        let level0 = r.level(0).unwrap();
        let e = (0..level0.edge_count())
            .find(|&e| {
                let [a, b] = level0.edge_vertices[e];
                (a.min(b), a.max(b)) == (1, 4)
            })
            .unwrap();
        // (Child vertices: those of vertices, faces, then edges.)
        let m = r.level(1).unwrap().vertex_count - level0.edge_count() + e;
        assert!(
            level0.edge_faces.count(e) == 3,
            "{scheme:?}: the fin's edge"
        );
        let (u, v) = on_edge(scheme, 0.5);
        let mid = s.evaluate(0, u, v).unwrap();
        assert!(
            gap(&mid.p, &limits.positions[3 * m..3 * m + 3]) < 1e-14,
            "{scheme:?}: {mid:?}"
        );
        assert!(mid.du.iter().all(|x| x.is_nan()), "{mid:?}");
        // At t = 0.3 the limit from inside the face.
        let (u, v) = on_edge(scheme, 0.3);
        let at = s.evaluate(0, u, v).unwrap().p;
        let inside = s.evaluate(0, u - 2f64.powi(-40), v).unwrap();
        assert!(gap(&at, &inside.p) < 1e-10, "{scheme:?}: {at:?} {inside:?}");
        assert!(inside.du.iter().all(|x| x.is_finite()), "{inside:?}");
    }
}
