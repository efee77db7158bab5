//! Exact limit evaluation: at dyadic parameters it equals the limit position of the refined
//! vertex there (an independent path: refinement then limit masks), and its derivatives
//! agree with finite differences of its positions.

use knotwork::subdiv::*;

mod common;
use common::desc;

fn cube() -> (TopologyDescriptor, Vec<f64>) {
    let mut p = Vec::new();
    for i in 0..8 {
        let s = |b: usize| if i & b != 0 { 1.0 } else { -1.0 };
        p.extend([
            s(1) * (1.0 + 0.1 * i as f64),
            s(2),
            s(4) * (1.0 - 0.05 * i as f64),
        ]);
    }
    let faces = vec![
        vec![0, 2, 3, 1],
        vec![4, 5, 7, 6],
        vec![0, 1, 5, 4],
        vec![2, 6, 7, 3],
        vec![0, 4, 6, 2],
        vec![1, 3, 7, 5],
    ];
    (desc(8, &faces), p)
}

fn grid(n: usize) -> (TopologyDescriptor, Vec<f64>) {
    common::wavy_grid(n)
}

/// The vertex of `r`'s level `depth` at dyadic `(u, v)` of base face `f` (denominator
/// 2^depth), following the child numbering (child j of a quad holds corner j).
fn dyadic_vertex(r: &Refiner, f: usize, mut u: f64, mut v: f64, depth: usize) -> usize {
    let mut face = f;
    for l in 0..depth {
        let lvl = r.level(l).unwrap();
        // The same quadrant choice as the evaluator: the upper half includes 0.5 and 1.
        let (qu, qv) = (u >= 0.5, v >= 0.5);
        let j = match (qu, qv) {
            (false, false) => 0,
            (true, false) => 1,
            (true, true) => 2,
            (false, true) => 3,
        };
        face = lvl.face_vertices.offsets[face] as usize + j;
        u = 2.0 * u - qu as u8 as f64;
        v = 2.0 * v - qv as u8 as f64;
    }
    let corner = match (u == 1.0, v == 1.0) {
        (false, false) => 0,
        (true, false) => 1,
        (true, true) => 2,
        (false, true) => 3,
    };
    assert!(u == 0.0 || u == 1.0);
    r.level(depth).unwrap().face(face)[corner] as usize
}

/// Compares at every dyadic point of every face except at darts (`skip`), whose limit
/// OpenSubdiv's masks only approximate (checked separately).
fn check_dyadic(d: &TopologyDescriptor, p: &[f64], opts: Options, label: &str) {
    check_dyadic_except(d, p, opts, label, &[]);
}

fn check_dyadic_except(
    d: &TopologyDescriptor,
    p: &[f64],
    opts: Options,
    label: &str,
    skip: &[usize],
) {
    let depth = 2;
    let r = Refiner::try_new(d, Scheme::Catmark, opts, depth).unwrap();
    let q = r.interpolate(depth, 3, p).unwrap();
    let lim = r.limit(3, &q).unwrap().positions;
    let surf = ExactSurface::try_new(d, Scheme::Catmark, opts, 3, p).unwrap();
    let mut worst = 0.0f64;
    for f in 0..d.face_counts.len() {
        for i in 0..=4 {
            for j in 0..=4 {
                let (u, v) = (i as f64 / 4.0, j as f64 / 4.0);
                let s = surf.evaluate(f, u, v).unwrap();
                let vtx = dyadic_vertex(&r, f, u, v, depth);
                if skip.contains(&vtx) {
                    continue;
                }
                for k in 0..3 {
                    let e = (s.p[k] - lim[3 * vtx + k]).abs();
                    if e > 1e-12 && std::env::var("KW_DEBUG").is_ok() {
                        println!("  {label} face {f} ({u},{v}) vertex {vtx} err {e:.2e}");
                    }
                    worst = worst.max(e);
                }
            }
        }
    }
    println!("{label}: max |exact - refined limit| at dyadic points = {worst:.2e}");
    assert!(worst < 1e-12, "{label}: {worst}");
}

#[test]
fn exact_evaluation_matches_refined_limits_at_dyadic_points() {
    let (c, pc) = cube();
    check_dyadic(&c, &pc, Options::default(), "cube (valence 3)");
    let mut semi = c.clone();
    semi.creases.push(EdgeCrease {
        v0: 4,
        v1: 5,
        sharpness: 1.5,
    });
    check_dyadic(&semi, &pc, Options::default(), "semi-sharp crease");
    let mut inf = c.clone();
    inf.creases.push(EdgeCrease {
        v0: 0,
        v1: 2,
        sharpness: 10.0,
    });
    inf.creases.push(EdgeCrease {
        v0: 2,
        v1: 3,
        sharpness: 10.0,
    });
    // Vertices 0 and 3 end the crease: darts.
    check_dyadic_except(
        &inf,
        &pc,
        Options::default(),
        "infinitely sharp crease",
        &[0, 3],
    );
    let mut cc = c.clone();
    cc.creases.push(EdgeCrease {
        v0: 0,
        v1: 2,
        sharpness: 10.0,
    });
    cc.creases.push(EdgeCrease {
        v0: 2,
        v1: 3,
        sharpness: 10.0,
    });
    cc.creases.push(EdgeCrease {
        v0: 4,
        v1: 5,
        sharpness: 1.5,
    });
    cc.corners.push(VertexCorner {
        vertex: 7,
        sharpness: 10.0,
    });
    check_dyadic_except(&cc, &pc, Options::default(), "creased cube", &[0, 3]);
    let (g, pg) = grid(4);
    for b in [
        VtxBoundaryInterpolation::EdgeOnly,
        VtxBoundaryInterpolation::EdgeAndCorner,
    ] {
        let opts = Options {
            vtx_boundary: b,
            ..Options::default()
        };
        check_dyadic(&g, &pg, opts, &format!("open grid {b:?}"));
    }
    // A semi-sharp vertex at a corner of the grid (one face): a corner while its sharpness
    // lasts, then (edge-only boundaries) a crease, so its face is no regular corner patch.
    let mut sharp_corner = g.clone();
    sharp_corner.corners.push(VertexCorner {
        vertex: 0,
        sharpness: 1.5,
    });
    check_dyadic(
        &sharp_corner,
        &pg,
        Options::default(),
        "semi-sharp grid corner, edge-only",
    );
}

#[test]
fn derivatives_agree_with_finite_differences() {
    let (c, pc) = cube();
    let (g, pg) = grid(4);
    let cases = [(c, pc), (g, pg)];
    for (d, p) in &cases {
        let surf = ExactSurface::try_new(d, Scheme::Catmark, Options::default(), 3, p).unwrap();
        let h = 1e-5;
        let mut worst = 0.0f64;
        for f in 0..d.face_counts.len() {
            for &(u, v) in &[(0.3, 0.7), (0.61, 0.13), (0.05, 0.9), (0.5, 0.5)] {
                let s = surf.evaluate(f, u, v).unwrap();
                let pu0 = surf.evaluate(f, u - h, v).unwrap();
                let pu1 = surf.evaluate(f, u + h, v).unwrap();
                let pv0 = surf.evaluate(f, u, v - h).unwrap();
                let pv1 = surf.evaluate(f, u, v + h).unwrap();
                for k in 0..3 {
                    let fu = (pu1.p[k] - pu0.p[k]) / (2.0 * h);
                    let fv = (pv1.p[k] - pv0.p[k]) / (2.0 * h);
                    let fuu = (pu1.du[k] - pu0.du[k]) / (2.0 * h);
                    let fvv = (pv1.dv[k] - pv0.dv[k]) / (2.0 * h);
                    let fuv = (pv1.du[k] - pv0.du[k]) / (2.0 * h);
                    for (a, b) in [
                        (s.du[k], fu),
                        (s.dv[k], fv),
                        (s.duu[k], fuu),
                        (s.dvv[k], fvv),
                        (s.duv[k], fuv),
                    ] {
                        worst = worst.max((a - b).abs() / (1.0 + b.abs()));
                    }
                }
            }
        }
        println!("derivatives vs central differences: worst relative {worst:.2e}");
        // Central differences of h = 1e-5: O(h^2) on smooth stretches, O(h) where a sample
        // straddles the sub-patch boundary (u = 0.5 is one) and the third derivative jumps.
        assert!(worst < 1e-6, "{worst}");
    }
}

#[test]
fn bad_queries_are_refused() {
    let (c, pc) = cube();
    let surf = ExactSurface::try_new(&c, Scheme::Catmark, Options::default(), 3, &pc).unwrap();
    assert!(matches!(
        surf.evaluate(6, 0.5, 0.5),
        Err(knotwork::Error::IndexOutOfRange { index: 6, len: 6 })
    ));
    assert!(matches!(
        surf.evaluate(0, 1.5, 0.5),
        Err(knotwork::Error::ParameterOutOfDomain { .. })
    ));
    assert!(matches!(
        surf.evaluate(0, f64::NAN, 0.5),
        Err(knotwork::Error::ParameterOutOfDomain { .. })
    ));
    assert!(ExactSurface::try_new(&c, Scheme::Loop, Options::default(), 3, &pc).is_err());
}

#[test]
fn darts_converge_to_the_limit_of_deep_refinement() {
    // At a dart (vertex 0: one infinitely sharp edge) the smooth limit mask applied after L
    // levels approaches the true limit as L grows; the exact value is that limit.
    let (c, pc) = cube();
    let mut d = c.clone();
    d.creases.push(EdgeCrease {
        v0: 0,
        v1: 2,
        sharpness: 10.0,
    });
    d.creases.push(EdgeCrease {
        v0: 2,
        v1: 3,
        sharpness: 10.0,
    });
    let surf = ExactSurface::try_new(&d, Scheme::Catmark, Options::default(), 3, &pc).unwrap();
    let exact = surf.evaluate(0, 0.0, 0.0).unwrap().p;
    let mut errors = Vec::new();
    for levels in [1usize, 3, 5, 7] {
        let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), levels).unwrap();
        let q = r.interpolate(levels, 3, &pc).unwrap();
        let l = r.limit(3, &q).unwrap().positions;
        errors.push((0..3).map(|k| (l[k] - exact[k]).abs()).fold(0.0, f64::max));
    }
    println!("dart: |limit mask after L levels - exact| for L = 1, 3, 5, 7: {errors:?}");
    assert!(errors.windows(2).all(|w| w[1] < w[0] * 0.5), "{errors:?}");
    assert!(errors[3] < errors[0] * 1e-2);
}

/// A dart among triangles converges slowly: its limit estimates move by a factor of about
/// 0.55 a level, so 48 levels did not bring them to 1e-15 and the evaluation gave up
/// (`NotConverged`). The exact value must come, lie where the deep-refinement estimates
/// head (inside the geometric tail their last moves leave), and be the limit of the exact
/// values around it.
#[test]
fn slow_darts_converge_to_the_limit_of_deep_refinement() {
    // A fan of six triangles around vertex 0 with one inf-sharp spoke, inside a ring of
    // quads.
    let n = 6;
    let mut faces: Vec<Vec<usize>> = (0..n).map(|i| vec![0, 1 + i, 1 + (i + 1) % n]).collect();
    for i in 0..n {
        let (a, b) = (1 + i, 1 + (i + 1) % n);
        faces.push(vec![a, a + n, b + n, b]);
    }
    let mut pts = vec![0.0, 0.0, 0.3];
    for ring in [1.0f64, 2.1] {
        for i in 0..n {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            pts.extend([
                ring * t.cos(),
                ring * (1.1 * t).sin(),
                0.1 * ring * (3.0 * t).cos(),
            ]);
        }
    }
    let d = TopologyDescriptor {
        creases: vec![EdgeCrease {
            v0: 0,
            v1: 1,
            sharpness: 10.0,
        }],
        ..TopologyDescriptor::from_faces(1 + 2 * n, &faces)
    };
    let surf = ExactSurface::try_new(&d, Scheme::Catmark, Options::default(), 3, &pts).unwrap();
    // Face 0's quad sub-face 0 has the centre at its corner (0, 0).
    let exact = surf.evaluate(0, 0.0, 0.0).unwrap().p;
    let estimates: Vec<Vec<f64>> = (6..=8)
        .map(|levels| {
            let r = Refiner::try_new(&d, Scheme::Catmark, Options::default(), levels).unwrap();
            let q = r.interpolate(levels, 3, &pts).unwrap();
            r.limit(3, &q).unwrap().positions[..3].to_vec()
        })
        .collect();
    let dist = |a: &[f64], b: &[f64]| (0..3).fold(0.0f64, |m, k| m.max((a[k] - b[k]).abs()));
    let off: Vec<f64> = estimates.iter().map(|e| dist(e, &exact)).collect();
    let last_move = dist(&estimates[2], &estimates[1]);
    println!(
        "slow dart: |estimate after 6, 7, 8 levels - exact| {off:?}, last move {last_move:.2e}"
    );
    // The estimates approach the exact value, which lies within the tail of a sequence that
    // shrinks by at most 3/4 a level (three times its last move).
    assert!(off[2] < off[1] && off[1] < off[0], "{off:?}");
    assert!(off[2] < 3.0 * last_move, "{off:?} {last_move}");
    let near = surf.evaluate(0, 1e-7, 1e-7).unwrap().p;
    let gap = (0..3).fold(0.0f64, |m, k| m.max((near[k] - exact[k]).abs()));
    assert!(gap < 1e-5, "{gap}");
}

/// Chaikin creasing averages the sharpness of a vertex's other semi-sharp edges around its
/// fan, in `f32`: the local refinements of the exact mode must keep the fans in the whole
/// mesh's rotation, or the child sharpness rounds differently and the points drift (2e-8
/// at vertex 4 here, a vertex of three semi-sharp edges; random shape 882). Compared with
/// the refined limit five levels down, where every semi-sharp feature has decayed.
#[test]
fn chaikin_creases_keep_their_rounding_in_local_refinement() {
    #[rustfmt::skip]
    let p = vec![
        0.050413, 2.014702, -0.007577, 1.080065, 2.165946, -0.044524, 1.959066, 1.881155,
        -0.031425, 0.143763, 0.144909, 2.173944, 1.035209, -0.139306, 2.091056, 2.017947,
        -0.023351, 2.073554, -0.089455, -2.027250, -0.026121, 1.031340, -2.114064, -0.093998,
        1.936741, -2.023611, -0.183316, 0.142999, 0.122911, -1.862930, 1.114912, -0.065422,
        -2.029712, 1.811571, -0.093145, -1.808409,
    ];
    let faces: [&[usize]; 10] = [
        &[0, 1, 3],
        &[1, 4, 3],
        &[1, 2, 5, 4],
        &[3, 4, 7, 6],
        &[4, 5, 8, 7],
        &[6, 7, 10],
        &[6, 10, 9],
        &[7, 8, 11, 10],
        &[9, 10, 1, 0],
        &[10, 11, 2, 1],
    ];
    let mut d = TopologyDescriptor {
        vertex_count: 12,
        face_counts: faces.iter().map(|f| f.len()).collect(),
        face_vertices: faces.iter().flat_map(|f| f.iter().copied()).collect(),
        ..Default::default()
    };
    for (v0, v1, sharpness) in [
        (6, 10, 0.442),
        (7, 10, 2.0),
        (0, 3, 3.5),
        (3, 4, 0.5),
        (1, 4, 3.969),
        (4, 7, 2.282),
    ] {
        d.creases.push(EdgeCrease { v0, v1, sharpness });
    }
    d.corners.push(VertexCorner {
        vertex: 5,
        sharpness: 2.5,
    });
    let opts = Options {
        creasing: CreasingMethod::Chaikin,
        ..Options::default()
    };
    let depth = 5;
    let r = Refiner::try_new(&d, Scheme::Catmark, opts, depth).unwrap();
    let lim = r
        .limit(3, &r.interpolate(depth, 3, &p).unwrap())
        .unwrap()
        .positions;
    let surf = ExactSurface::try_new(&d, Scheme::Catmark, opts, 3, &p).unwrap();
    let mut worst = 0.0f64;
    for f in (0..faces.len()).filter(|&f| faces[f].len() == 4) {
        for i in 0..=4 {
            for j in 0..=4 {
                let (u, v) = (i as f64 / 4.0, j as f64 / 4.0);
                let s = surf.evaluate(f, u, v).unwrap();
                let vtx = dyadic_vertex(&r, f, u, v, depth);
                for k in 0..3 {
                    worst = worst.max((s.p[k] - lim[3 * vtx + k]).abs());
                }
            }
        }
    }
    assert!(worst < 1e-13, "{worst:e}");
}
