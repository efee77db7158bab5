//! The generalized Frenet frame (`curve::frenet`) against independent references: the 3D
//! frame, curvature and torsion of `curve::geometry`; the signed curvature of planar curves
//! by its formula; an exact rational 4D "helix" with curvatures derived by hand; the
//! Frenet–Serret equations by finite differences; invariance under rotations, reflections
//! and translations; the degenerate cases.

use knotwork::curve::frenet::FrenetFrame;
use knotwork::{Error, NurbsCurve};

mod common;
use common::*;

/// Determinant by Laplace expansion along the first row (independent of the library's
/// elimination).
fn det(m: &[f64], n: usize) -> f64 {
    if n == 1 {
        return m[0];
    }
    (0..n)
        .map(|j| {
            let minor: Vec<f64> = (1..n)
                .flat_map(|i| (0..n).filter(move |&k| k != j).map(move |k| m[i * n + k]))
                .collect();
            let s = if j % 2 == 0 { 1.0 } else { -1.0 };
            s * m[j] * det(&minor, n - 1)
        })
        .sum()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The condition of the frame at `t`: max_k |C^(k)| / |<C^(k), e_k>|, the factor by which
/// relative perturbations of the derivatives (rounding: 1e-16) grow in e_k and in χ_k
/// (whose diagonal entries <C^(k), e_k> lose that much relative accuracy to cancellation).
fn condition(c: &NurbsCurve, t: f64, f: &FrenetFrame) -> f64 {
    let n = c.dimension();
    let d = c.derivatives(t, n).unwrap();
    (1..=n)
        .map(|k| {
            let dk = &d[k * n..(k + 1) * n];
            dot(dk, dk).sqrt() / dot(dk, f.vector(k - 1)).abs()
        })
        .fold(1.0, f64::max)
}

/// Orthonormal rows with determinant +1, to `tol`; returns the largest deviation.
fn check_orthonormal(f: &FrenetFrame, tol: f64) -> f64 {
    let n = f.dimension();
    let mut worst = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            let want = if i == j { 1.0 } else { 0.0 };
            worst = worst.max((dot(f.vector(i), f.vector(j)) - want).abs());
        }
    }
    worst = worst.max((det(f.vectors(), n) - 1.0).abs());
    assert!(worst <= tol, "frame not orthonormal with det +1: {worst:e}");
    worst
}

/// In 3D the frame is (T, N, B) and (χ_1, χ_2) = (κ, τ) of `geometry.rs`, to rounding, on
/// random rational curves of degree 3 to 5 (generic points: away from inflections).
#[test]
fn three_d_equals_frame_curvature_torsion() {
    let mut rng = Rng(11);
    let (mut worst_frame, mut worst_k, mut worst_tau) = (0.0f64, 0.0f64, 0.0f64);
    let mut checked = 0;
    for case in 0..60 {
        let p = 3 + case % 3;
        let Some(c) = random_curve(&mut rng, 3, p, case % 2 == 0) else {
            continue;
        };
        for t in params(&c, &mut rng) {
            let d = c.derivatives(t, 2).unwrap();
            let (d1, d2) = (&d[3..6], &d[6..9]);
            let cross = [
                d1[1] * d2[2] - d1[2] * d2[1],
                d1[2] * d2[0] - d1[0] * d2[2],
                d1[0] * d2[1] - d1[1] * d2[0],
            ];
            // Conditioning: stay where C' x C'' is not nearly zero.
            if dot(&cross, &cross).sqrt() < 1e-3 * dot(d1, d1).sqrt() * dot(d2, d2).sqrt() {
                continue;
            }
            let f = c.frenet_frame_nd(t).unwrap();
            check_orthonormal(&f, 1e-14);
            assert_eq!(f.rank(), 3);
            let cond = condition(&c, t, &f);
            let g = c.frame(t).unwrap();
            for (i, v) in g.iter().enumerate() {
                for (a, b) in v.to_array().iter().zip(f.vector(i)) {
                    worst_frame = worst_frame.max((a - b).abs() / cond);
                }
            }
            let (k, tau) = (c.curvature(t).unwrap(), c.torsion(t).unwrap());
            worst_k = worst_k.max((f.curvatures()[0] - k).abs() / k / cond);
            worst_tau = worst_tau.max((f.curvatures()[1] - tau).abs() / tau.abs() / cond);
            checked += 1;
        }
    }
    assert!(checked > 500, "{checked}");
    // Errors relative to the condition, in roundings (measured: frame 4e-16, curvature
    // 7e-16, torsion 3e-14). The torsion's is larger because geometry.rs's formula
    // (C' x C'') . C''' / |C' x C''|² multiplies raw derivatives whose sizes span orders of
    // magnitude (weights 1e-3..1e3), where the QR works with unit vectors.
    println!("frame {worst_frame:e} curvature {worst_k:e} torsion {worst_tau:e}");
    assert!(worst_frame <= 2e-15, "frame {worst_frame:e}");
    assert!(worst_k <= 4e-15, "curvature {worst_k:e}");
    assert!(worst_tau <= 1e-13, "torsion {worst_tau:e}");
}

/// In 2D, χ_1 is the signed curvature (x'y'' - y'x'') / |C'|³ and e_2 is e_1 turned by +90°.
#[test]
fn two_d_signed_curvature() {
    let mut rng = Rng(5);
    let mut signs = [0, 0];
    let (mut worst, mut worst_table) = (0.0f64, 0.0f64);
    for case in 0..40 {
        let Some(c) = random_curve(&mut rng, 2, 2 + case % 4, case % 2 == 1) else {
            continue;
        };
        for t in params(&c, &mut rng) {
            let d = c.derivatives(t, 2).unwrap();
            let (x1, y1, x2, y2) = (d[2], d[3], d[4], d[5]);
            let s = (x1 * x1 + y1 * y1).sqrt();
            let k = (x1 * y2 - y1 * x2) / (s * s * s);
            let f = c.frenet_frame_nd(t).unwrap();
            check_orthonormal(&f, 1e-15);
            let (e1, e2) = (f.vector(0), f.vector(1));
            assert!((e1[0] - x1 / s).abs() <= 1e-15 && (e1[1] - y1 / s).abs() <= 1e-15);
            assert!((e2[0] + e1[1]).abs() <= 1e-15 && (e2[1] - e1[0]).abs() <= 1e-15);
            let chi = f.curvatures()[0];
            // Both formulas lose accuracy to cancellation where C'' is nearly along C': the
            // natural scale of their rounding is |C''| / |C'|².
            let scale = (x2 * x2 + y2 * y2).sqrt() / (s * s);
            worst = worst.max((chi - k).abs() / scale);
            // `curvature` takes its derivatives from the cached hodograph table, a different
            // rounding path from `derivatives`: allowed 4x the bound of the same-path pair.
            worst_table = worst_table.max((chi.abs() - c.curvature(t).unwrap()).abs() / scale);
            signs[usize::from(chi > 0.0)] += 1;
        }
    }
    assert!(
        signs[0] > 50 && signs[1] > 50,
        "both turning senses: {signs:?}"
    );
    println!("signed curvature: {worst:e}, against `curvature` {worst_table:e} of |C''|/|C'|²");
    assert!(worst <= 4e-15, "{worst:e}");
    assert!(worst_table <= 1.6e-14, "{worst_table:e}");
}

/// The exact rational quartic "helix" c(t) = (a cos t, a sin t, b cos 2t, b sin 2t) for
/// t = 2 atan(u), u in [0, 1], from cos t = (1-u²)/(1+u²), sin t = 2u/(1+u²) over the common
/// denominator w = (1+u²)²: w c = (a(1-u⁴), 2a(u+u³), b(1-6u²+u⁴), 4b(u-u³)).
fn helix4(a: f64, b: f64) -> NurbsCurve {
    let power: [[f64; 5]; 5] = [
        [a, 0.0, 0.0, 0.0, -a],
        [0.0, 2.0 * a, 0.0, 2.0 * a, 0.0],
        [b, 0.0, -6.0 * b, 0.0, b],
        [0.0, 4.0 * b, 0.0, -4.0 * b, 0.0],
        [1.0, 0.0, 2.0, 0.0, 1.0],
    ];
    let binom = |n: usize, k: usize| -> f64 {
        (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
    };
    // Power to Bernstein on [0, 1]: c_i = Σ_{j<=i} C(i, j) / C(4, j) a_j.
    let bern = |row: &[f64; 5]| -> Vec<f64> {
        (0..5)
            .map(|i| (0..=i).map(|j| binom(i, j) / binom(4, j) * row[j]).sum())
            .collect()
    };
    let h: Vec<Vec<f64>> = power.iter().map(bern).collect();
    let w = h[4].clone();
    let pts: Vec<f64> = (0..5)
        .flat_map(|i| (0..4).map(move |c| (i, c)))
        .map(|(i, c)| h[c][i] / w[i])
        .collect();
    let knots = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0];
    NurbsCurve::try_new(4, 4, &knots, &pts, Some(&w)).unwrap()
}

/// The 4D helix with ω = 2 against curvatures and frame derived by hand. With P1 = (cos t,
/// sin t, 0, 0), Q1 = (-sin t, cos t, 0, 0), P2 = (0, 0, cos ωt, sin ωt), Q2 = (0, 0, -sin ωt,
/// cos ωt): c' = aQ1 + bωQ2, c'' = -(aP1 + bω²P2), c''' = -(aQ1 + bω³Q2),
/// c'''' = aP1 + bω⁴P2. With v = |c'| = sqrt(a² + b²ω²) and m = sqrt(a² + b²ω⁴): c'' ⊥ c', so
/// e_2 = -(aP1 + bω²P2)/m, χ_1 = m/v²; the part of c''' off e_1 is
/// (ω²-1) abω/v² (bωQ1 - aQ2), so e_3 = (bωQ1 - aQ2)/v, χ_2 = (ω²-1) abω / (v² m); and
/// det[c' … c''''] = a²b²ω³(ω²-1)² (block-diagonal in (Q1, Q2 | P1, P2)), so the last
/// diagonal entry is abω²(ω²-1)/m, e_4 = (aP2 - bω²P1)/m and χ_3 = ω/m. The curve is exact,
/// so the agreement is to rounding.
#[test]
fn four_d_helix_closed_form() {
    let (a, b, om) = (1.5, 0.7, 2.0);
    let c = helix4(a, b);
    let v = (a * a + b * b * om * om).sqrt();
    let m = (a * a + b * b * om.powi(4)).sqrt();
    let chi = [
        m / (v * v),
        (om * om - 1.0) * a * b * om / (v * v * m),
        om / m,
    ];
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..=20 {
        let u = i as f64 / 20.0;
        let t = 2.0 * u.atan();
        let p = c.evaluate(u).unwrap();
        let want_p = [
            a * t.cos(),
            a * t.sin(),
            b * (om * t).cos(),
            b * (om * t).sin(),
        ];
        for (x, y) in p.iter().zip(want_p) {
            assert!((x - y).abs() <= 1e-14, "the rational helix itself");
        }
        let (p1, q1) = ([t.cos(), t.sin(), 0., 0.], [-t.sin(), t.cos(), 0., 0.]);
        let (s, co) = ((om * t).sin(), (om * t).cos());
        let (p2, q2) = ([0., 0., co, s], [0., 0., -s, co]);
        let comb = |x: f64, p: [f64; 4], y: f64, q: [f64; 4], d: f64| -> Vec<f64> {
            (0..4).map(|k| (x * p[k] + y * q[k]) / d).collect()
        };
        let want = [
            comb(a, q1, b * om, q2, v),
            comb(-a, p1, -b * om * om, p2, m),
            comb(b * om, q1, -a, q2, v),
            comb(-b * om * om, p1, a, p2, m),
        ];
        assert!(
            (det(&want.concat(), 4) - 1.0).abs() <= 1e-14,
            "hand frame orientation"
        );
        let f = c.frenet_frame_nd(u).unwrap();
        check_orthonormal(&f, 1e-14);
        assert_eq!(f.rank(), 4);
        for (k, w) in want.iter().enumerate() {
            for (x, y) in f.vector(k).iter().zip(w) {
                worst.0 = worst.0.max((x - y).abs());
            }
        }
        for (x, y) in f.curvatures().iter().zip(chi) {
            worst.1 = worst.1.max((x - y).abs() / y);
        }
    }
    assert!(worst.0 <= 1e-13, "frame {:e}", worst.0);
    assert!(worst.1 <= 1e-12, "curvatures {:e}", worst.1);
}

/// The defining relation χ_i = <e_i', e_{i+1}> / |C'| and the whole Frenet–Serret system
/// e_i' = |C'| (-χ_{i-1} e_{i-1} + χ_i e_{i+1}), with e_i' by central differences (step h:
/// truncation O(h²) ≈ 1e-10 times the third derivative of the frame, rounding 1e-16 / h).
#[test]
fn frenet_serret_equations_by_finite_differences() {
    let mut rng = Rng(23);
    let mut worst = 0.0f64;
    let mut checked = 0;
    for case in 0..20 {
        let Some(c) = random_curve(&mut rng, 4, 4 + case % 2, case % 2 == 0) else {
            continue;
        };
        let (lo, hi) = c.domain();
        let br = c.knots().breakpoints();
        let h = 1e-5 * (hi - lo);
        for _ in 0..10 {
            let t = lo + (hi - lo) * (0.05 + 0.9 * rng.f());
            // Central differences need the frame smooth on [t - h, t + h]: one knot interval.
            if br.iter().any(|&k| (k - t).abs() <= 2.0 * h) {
                continue;
            }
            let (fm, f0, fp) = (
                c.frenet_frame_nd(t - h).unwrap(),
                c.frenet_frame_nd(t).unwrap(),
                c.frenet_frame_nd(t + h).unwrap(),
            );
            let d = c.derivatives(t, 1).unwrap();
            let speed = dot(&d[4..8], &d[4..8]).sqrt();
            let chi = f0.curvatures();
            let scale = speed * chi.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for i in 0..4 {
                for k in 0..4 {
                    let de = (fp.vector(i)[k] - fm.vector(i)[k]) / (2.0 * h);
                    let mut want = 0.0;
                    if i > 0 {
                        want -= speed * chi[i - 1] * f0.vector(i - 1)[k];
                    }
                    if i < 3 {
                        want += speed * chi[i] * f0.vector(i + 1)[k];
                    }
                    worst = worst.max((de - want).abs() / scale);
                }
            }
            checked += 1;
        }
    }
    assert!(checked > 50, "{checked}");
    assert!(worst <= 1e-5, "{worst:e}");
}

/// A random orthogonal 4x4 matrix (Gram–Schmidt of a random matrix), rows.
fn random_orthogonal(rng: &mut Rng) -> Vec<f64> {
    let mut q: Vec<f64> = Vec::new();
    while q.len() < 16 {
        let mut v: Vec<f64> = (0..4).map(|_| rng.f() * 2.0 - 1.0).collect();
        for e in q.chunks_exact(4).collect::<Vec<_>>() {
            let c = dot(&v, e);
            v.iter_mut().zip(e).for_each(|(x, y)| *x -= c * y);
        }
        let n = dot(&v, &v).sqrt();
        if n > 0.1 {
            q.extend(v.iter().map(|x| x / n));
        }
    }
    q
}

/// A random clamped curve with uniform knots and weights in [0.5, 2]: its derivatives are
/// evaluated with little cancellation, so rounding in them is near eps |C^(k)|.
fn tame_curve(rng: &mut Rng, dim: usize, p: usize, rational: bool) -> NurbsCurve {
    let n = p + 1 + rng.below(6);
    let inner = n - p;
    let knots: Vec<f64> = (0..n + p + 1)
        .map(|i| (i.saturating_sub(p)).min(inner) as f64 / inner as f64)
        .collect();
    let pts: Vec<f64> = (0..n * dim).map(|_| rng.f() * 4.0 - 2.0).collect();
    let w: Vec<f64> = (0..n).map(|_| 0.5 + 1.5 * rng.f()).collect();
    NurbsCurve::try_new(dim, p, &knots, &pts, rational.then_some(&w[..])).unwrap()
}

/// Rotating the curve rotates the frame and keeps the curvatures; a reflection (det -1) also
/// flips e_n and χ_{n-1} (orientation); translations change nothing.
#[test]
fn rotation_reflection_translation_invariance() {
    let mut rng = Rng(3);
    let mut worst = 0.0f64;
    for case in 0..30 {
        let c = tame_curve(&mut rng, 4, 4 + case % 3, case % 2 == 0);
        let mut q = random_orthogonal(&mut rng);
        if case % 3 == 0 {
            q[..4].iter_mut().for_each(|x| *x = -*x);
        }
        let s = det(&q, 4).signum();
        let shift: Vec<f64> = (0..4).map(|_| 10.0 * rng.f() - 5.0).collect();
        let pts = c.control_points();
        let moved: Vec<f64> = pts
            .chunks_exact(4)
            .flat_map(|p| {
                let shift = &shift;
                let q = &q;
                (0..4).map(move |r| dot(&q[4 * r..4 * r + 4], p) + shift[r])
            })
            .collect();
        let w = c.weights();
        let c2 =
            NurbsCurve::try_new(4, c.degree(), c.knots().as_slice(), &moved, w.as_deref()).unwrap();
        for t in params(&c, &mut rng).into_iter().take(20) {
            let (f, g) = (
                c.frenet_frame_nd(t).unwrap(),
                c2.frenet_frame_nd(t).unwrap(),
            );
            if f.rank() < 4 {
                continue;
            }
            check_orthonormal(&g, 1e-14);
            // Rotating the control points perturbs the derivatives by rounding; the frame and
            // the curvatures move by that times the condition.
            let cond = condition(&c, t, &f);
            for i in 0..4 {
                let sign = if i == 3 { s } else { 1.0 };
                for r in 0..4 {
                    let want = sign * dot(&q[4 * r..4 * r + 4], f.vector(i));
                    worst = worst.max((g.vector(i)[r] - want).abs() / cond);
                }
                if i < 3 {
                    let want = if i == 2 { s } else { 1.0 } * f.curvatures()[i];
                    worst = worst.max((g.curvatures()[i] - want).abs() / want.abs() / cond);
                }
            }
        }
    }
    // Measured 2.4e-15 (about ten roundings times the condition).
    println!("rotated frame and curvatures: {worst:e} x condition");
    assert!(worst <= 1e-14, "{worst:e}");
}

/// Degenerate points: a line (rank 1), a planar curve in 4D (rank 2), zero speed, a constant
/// piece, a 1D curve; the frame stays orthonormal with det +1 and matches `geometry.rs` in 3D.
#[test]
fn degenerate_cases() {
    // A straight line in 4D: e_1 its direction, all curvatures 0.
    let line = NurbsCurve::try_bspline(4, 1, &[0., 0., 1., 1.], &[0., 0., 0., 0., 1., 2., 3., 4.])
        .unwrap();
    let f = line.frenet_frame_nd(0.3).unwrap();
    check_orthonormal(&f, 1e-15);
    assert_eq!((f.rank(), f.curvatures()), (1, &[0.0, 0.0, 0.0][..]));
    let l = 30f64.sqrt();
    for (x, y) in f.vector(0).iter().zip([1.0, 2.0, 3.0, 4.0]) {
        assert!((x - y / l).abs() <= 1e-15);
    }
    // A line in 3D: the completed frame is geometry.rs's.
    let line3 =
        NurbsCurve::try_bspline(3, 1, &[0., 0., 1., 1.], &[0., 0., 0., 1., 2., 3.]).unwrap();
    let (f, g) = (
        line3.frenet_frame_nd(0.5).unwrap(),
        line3.frame(0.5).unwrap(),
    );
    for (i, v) in g.iter().enumerate() {
        for (a, b) in v.to_array().iter().zip(f.vector(i)) {
            assert!((a - b).abs() <= 1e-15, "{i}: {g:?} vs {:?}", f.vectors());
        }
    }
    // A parabola in the x-y plane of 4D: χ_1 its curvature 2/(1+4x²)^{3/2}, χ_2 = χ_3 = 0.
    let parab = NurbsCurve::try_bspline(
        4,
        2,
        &[0., 0., 0., 1., 1., 1.],
        &[-1., 1., 0., 0., 0., -1., 0., 0., 1., 1., 0., 0.],
    )
    .unwrap();
    for t in [0.1, 0.5, 0.8] {
        let x = 2.0 * t - 1.0;
        let f = parab.frenet_frame_nd(t).unwrap();
        check_orthonormal(&f, 1e-15);
        let k = 2.0 / (1.0 + 4.0 * x * x).powf(1.5);
        assert_eq!(f.rank(), 2);
        assert!((f.curvatures()[0] - k).abs() <= 1e-14);
        assert_eq!(&f.curvatures()[1..], &[0.0, 0.0]);
    }
    // Zero speed: a cubic Bezier with P0 = P1. C'(0) = 0, C''(0) ∝ P2 - P0: the tangent
    // follows it, as in geometry.rs, and the curvatures are 0.
    let pts = [0., 0., 0., 0., 0., 0., 1., 2., 2., 3., 0., 1.];
    let cusp = NurbsCurve::try_bspline(3, 3, &[0., 0., 0., 0., 1., 1., 1., 1.], &pts).unwrap();
    let (f, g) = (cusp.frenet_frame_nd(0.0).unwrap(), cusp.frame(0.0).unwrap());
    assert_eq!((f.rank(), f.curvatures()), (0, &[0.0, 0.0][..]));
    for (i, v) in g.iter().enumerate() {
        for (a, b) in v.to_array().iter().zip(f.vector(i)) {
            assert!((a - b).abs() <= 1e-15);
        }
    }
    for (x, y) in f.vector(0).iter().zip([1.0, 2.0, 2.0]) {
        assert!((x - y / 3.0).abs() <= 1e-15);
    }
    // Zero speed beyond the third derivative: a quartic whose first control points coincide
    // has C' = C'' = C''' = 0 at 0 and C'''' ∝ P4 - P0 (looked for up to the degree).
    let quartic = NurbsCurve::try_bspline(
        2,
        4,
        &[0., 0., 0., 0., 0., 1., 1., 1., 1., 1.],
        &[1., 1., 1., 1., 1., 1., 1., 1., 4., 5.],
    )
    .unwrap();
    let f = quartic.frenet_frame_nd(0.0).unwrap();
    assert!((f.vector(0)[0] - 0.6).abs() <= 1e-15 && (f.vector(0)[1] - 0.8).abs() <= 1e-15);
    assert!(matches!(quartic.frame(0.0), Err(Error::InvalidArgument(_))));
    // A constant curve has no tangent; a 1D curve has no frame; t outside the domain.
    let point = NurbsCurve::try_bspline(2, 1, &[0., 0., 1., 1.], &[1., 2., 1., 2.]).unwrap();
    assert!(
        matches!(point.frenet_frame_nd(0.5), Err(Error::InvalidArgument(m)) if m.contains("no tangent"))
    );
    let one = NurbsCurve::try_bspline(1, 1, &[0., 0., 1., 1.], &[0., 1.]).unwrap();
    assert!(
        matches!(one.frenet_frame_nd(0.5), Err(Error::InvalidArgument(m)) if m.contains(">= 2"))
    );
    assert!(matches!(
        line.frenet_frame_nd(1.5),
        Err(Error::ParameterOutOfDomain { .. })
    ));
}
