//! Properties of [`BezierCurve`]: each test states the mathematical fact it checks.

use super::basis_change::{bezier_to_power, horner, power_to_bezier};
use super::*;

use crate::math::test_rng::Rng;

fn random_curve(rng: &mut Rng, dim: usize, degree: usize, rational: bool) -> BezierCurve {
    let pts: Vec<f64> = (0..(degree + 1) * dim)
        .map(|_| rng.f() * 4.0 - 2.0)
        .collect();
    let w: Vec<f64> = (0..=degree).map(|_| 0.2 + 2.0 * rng.f()).collect();
    BezierCurve::try_new(dim, &pts, rational.then_some(&w[..])).unwrap()
}

fn grid(n: usize) -> Vec<f64> {
    (0..=n).map(|k| k as f64 / n as f64).collect()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Bernstein polynomial `B_i^n(t)` from its definition.
fn bernstein(n: usize, i: usize, t: f64) -> f64 {
    binomial(n, i) * t.powi(i as i32) * (1.0 - t).powi((n - i) as i32)
}

#[test]
fn validation() {
    assert_eq!(
        BezierCurve::try_new(0, &[1.0], None),
        Err(Error::InvalidDimension { dimension: 0 })
    );
    assert_eq!(
        BezierCurve::try_new(2, &[], None),
        Err(Error::TooFewControlPoints {
            needed: 1,
            found: 0
        })
    );
    assert_eq!(
        BezierCurve::try_new(1, &[0.0; 27], None),
        Err(Error::InvalidDegree { degree: 26 })
    );
    assert!(matches!(
        BezierCurve::try_new(2, &[0.0; 5], None),
        Err(Error::CountMismatch { .. })
    ));
    assert!(matches!(
        BezierCurve::try_new(1, &[0.0, 1.0], Some(&[1.0])),
        Err(Error::CountMismatch {
            what: "weights",
            ..
        })
    ));
    assert_eq!(
        BezierCurve::try_new(1, &[0.0, 1.0], Some(&[1.0, 0.0])),
        Err(Error::InvalidWeight {
            index: 1,
            value: 0.0
        })
    );
    assert!(matches!(
        BezierCurve::try_new(1, &[0.0, f64::NAN], None),
        Err(Error::NonFinite { index: 1, .. })
    ));
    // Degree 0 is a constant curve.
    let c = BezierCurve::try_new(2, &[1.0, 2.0], None).unwrap();
    assert_eq!(c.degree(), 0);
    assert_eq!(c.evaluate(0.3).unwrap(), vec![1.0, 2.0]);
    assert_eq!(
        c.derivatives(0.3, 2).unwrap(),
        vec![1.0, 2.0, 0.0, 0.0, 0.0, 0.0]
    );
    assert!(matches!(
        c.evaluate(1.5),
        Err(Error::ParameterOutOfDomain { .. })
    ));
    assert!(matches!(
        c.evaluate(f64::NAN),
        Err(Error::ParameterOutOfDomain { .. })
    ));
}

#[test]
fn evaluation_is_the_bernstein_sum_and_interpolates_the_ends() {
    let mut rng = Rng(1);
    for degree in 0..=MAX_DEGREE {
        let c = random_curve(&mut rng, 3, degree, false);
        let p = c.control_points();
        for &t in &[0.0, 0.17, 0.5, 0.83, 1.0] {
            // Partition of unity of the Bernstein basis.
            let sum: f64 = (0..=degree).map(|i| bernstein(degree, i, t)).sum();
            assert!((sum - 1.0).abs() <= 1e-13, "degree {degree}: {sum}");
            let mut e = [0.0; 3];
            for i in 0..=degree {
                for k in 0..3 {
                    e[k] += bernstein(degree, i, t) * p[i * 3 + k];
                }
            }
            assert!(dist(&c.evaluate(t).unwrap(), &e) <= 1e-12);
        }
        assert_eq!(c.evaluate(0.0).unwrap(), p[..3].to_vec());
        assert!(dist(&c.evaluate(1.0).unwrap(), &p[degree * 3..]) <= 1e-15);
    }
}

#[test]
fn evaluate_many_matches_single_and_leaves_output_on_error() {
    let mut rng = Rng(2);
    let c = random_curve(&mut rng, 2, 5, true);
    let ts = grid(50);
    let many = c.evaluate_many(&ts).unwrap();
    for (k, &t) in ts.iter().enumerate() {
        assert_eq!(c.evaluate(t).unwrap(), many[k * 2..k * 2 + 2].to_vec());
    }
    let mut out = vec![7.0; 6];
    assert!(c.evaluate_many_into(&[0.5, 2.0, 0.1], &mut out).is_err());
    assert_eq!(out, vec![7.0; 6]);
    assert!(matches!(
        c.evaluate_many_into(&[0.5, 0.2], &mut out[..3]),
        Err(Error::BufferTooSmall { needed: 4, .. })
    ));
}

#[test]
fn affine_invariance() {
    let mut rng = Rng(3);
    for rational in [false, true] {
        let c = random_curve(&mut rng, 2, 7, rational);
        // x -> A x + b with a shear-rotation A.
        let (a, b) = ([0.8, -0.6, 1.1, 0.3], [2.0, -1.0]);
        let map = |p: &[f64]| {
            [
                a[0] * p[0] + a[1] * p[1] + b[0],
                a[2] * p[0] + a[3] * p[1] + b[1],
            ]
        };
        let pts: Vec<f64> = c.control_points().chunks(2).flat_map(map).collect();
        let w = c.weights();
        let m = BezierCurve::try_new(2, &pts, w.as_deref()).unwrap();
        for t in grid(40) {
            let x = map(&c.evaluate(t).unwrap());
            assert!(dist(&m.evaluate(t).unwrap(), &x) <= 1e-13);
        }
    }
}

#[test]
fn end_derivatives_are_scaled_differences() {
    let mut rng = Rng(4);
    for degree in 1..=MAX_DEGREE {
        let c = random_curve(&mut rng, 3, degree, false);
        let p = c.control_points();
        let d0 = c.derivatives(0.0, 1).unwrap();
        let d1 = c.derivatives(1.0, 1).unwrap();
        let n = degree as f64;
        for k in 0..3 {
            let e0 = n * (p[3 + k] - p[k]);
            let e1 = n * (p[degree * 3 + k] - p[(degree - 1) * 3 + k]);
            assert!((d0[3 + k] - e0).abs() <= 1e-13 * n.max(1.0));
            assert!((d1[3 + k] - e1).abs() <= 1e-12 * n.max(1.0));
        }
    }
}

#[test]
fn derivatives_match_nurbs_curve() {
    let mut rng = Rng(5);
    let mut worst: f64 = 0.0;
    for degree in (1..=9).chain([12, 16, 20, 25]) {
        for rational in [false, true] {
            for dim in 1..=4 {
                let c = random_curve(&mut rng, dim, degree, rational);
                let nc = c.to_nurbs().unwrap();
                for &t in &[0.0, 0.1, 0.37, 0.5, 0.91, 1.0] {
                    let order = (degree + 2).min(6);
                    let a = c.derivatives(t, order).unwrap();
                    let b = nc.derivatives(t, order).unwrap();
                    for k in 0..=order {
                        let (x, y) = (&a[k * dim..(k + 1) * dim], &b[k * dim..(k + 1) * dim]);
                        // The k-th derivative multiplies control point differences by
                        // n!/(n-k)! <= n^k, which amplifies rounding alike.
                        let tol = 1e-13 * (degree as f64).powi(k as i32).max(1.0);
                        let r = dist(x, y) / norm(y).max(1.0);
                        worst = worst.max(r / tol);
                        assert!(r <= tol, "deg {degree} rat {rational} k {k}: {r}");
                    }
                }
            }
        }
    }
    eprintln!("bezier vs nurbs derivatives: worst difference / allowance {worst:e}");
}

#[test]
fn split_halves_reproduce_the_curve() {
    let mut rng = Rng(6);
    for degree in [0, 1, 3, 8, 25] {
        for rational in [false, true] {
            let c = random_curve(&mut rng, 3, degree, rational);
            for &s in &[0.25, 0.5, 0.9] {
                let (l, r) = c.split(s).unwrap();
                for u in grid(20) {
                    let p = c.evaluate(s * u).unwrap();
                    let q = c.evaluate(s + (1.0 - s) * u).unwrap();
                    let sc = norm(&p).max(1.0);
                    assert!(dist(&l.evaluate(u).unwrap(), &p) <= 1e-13 * sc);
                    assert!(dist(&r.evaluate(u).unwrap(), &q) <= 1e-13 * norm(&q).max(1.0));
                }
                // segment(a, b) agrees with the split pieces.
                let seg = c.segment(0.0, s).unwrap();
                for (x, y) in seg.hpoints.iter().zip(&l.hpoints) {
                    assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0));
                }
            }
            let seg = c.segment(0.2, 0.7).unwrap();
            for u in grid(20) {
                let p = c.evaluate(0.2 + 0.5 * u).unwrap();
                assert!(dist(&seg.evaluate(u).unwrap(), &p) <= 1e-12 * norm(&p).max(1.0));
            }
            for bad in [0.0, 1.0, -0.5, f64::NAN] {
                assert!(matches!(
                    c.split(bad),
                    Err(Error::ParameterOutOfDomain { .. })
                ));
            }
            assert!(matches!(
                c.segment(0.5, 0.5),
                Err(Error::InvalidArgument(_))
            ));
        }
    }
}

#[test]
fn blossom_properties() {
    let mut rng = Rng(7);
    for degree in [1, 2, 4, 7] {
        for rational in [false, true] {
            let c = random_curve(&mut rng, 2, degree, rational);
            let p = c.control_points();
            let s = 3;
            // b(0^(n-i), 1^i) = P_i.
            for i in 0..=degree {
                let mut args = vec![0.0; degree - i];
                args.extend(std::iter::repeat_n(1.0, i));
                let b = c.blossom(&args).unwrap();
                assert!(dist(&b, &p[i * 2..i * 2 + 2]) <= 1e-13 * norm(&b).max(1.0));
            }
            let args: Vec<f64> = (0..degree).map(|_| rng.f() * 3.0 - 1.0).collect();
            let mut h = [0.0; 3];
            c.blossom_homogeneous_into(&args, &mut h).unwrap();
            // Symmetric: any permutation (here reversal and a rotation) gives the same value.
            let mut rev = args.clone();
            rev.reverse();
            let mut rot = args.clone();
            rot.rotate_left(1);
            for perm in [rev, rot] {
                let mut g = [0.0; 3];
                c.blossom_homogeneous_into(&perm, &mut g).unwrap();
                assert!(dist(&g, &h) <= 1e-12 * norm(&h).max(1.0));
            }
            // Affine in each argument (homogeneously): b(.., αx + (1-α)y, ..) is the same
            // combination of b(.., x, ..) and b(.., y, ..).
            for slot in 0..degree {
                let (x, y, alpha) = (rng.f() * 2.0 - 0.5, rng.f() * 2.0 - 0.5, 1.7);
                let eval = |v: f64| {
                    let mut a = args.clone();
                    a[slot] = v;
                    let mut o = [0.0; 3];
                    c.blossom_homogeneous_into(&a, &mut o).unwrap();
                    o
                };
                let (bx, by, bz) = (eval(x), eval(y), eval(alpha * x + (1.0 - alpha) * y));
                for k in 0..s {
                    let e = alpha * bx[k] + (1.0 - alpha) * by[k];
                    assert!((bz[k] - e).abs() <= 1e-12 * e.abs().max(1.0));
                }
            }
            // Diagonal = curve.
            for t in grid(10) {
                let b = c.blossom(&vec![t; degree]).unwrap();
                assert!(dist(&b, &c.evaluate(t).unwrap()) <= 1e-14 * norm(&b).max(1.0));
            }
            assert!(matches!(
                c.blossom(&vec![0.5; degree + 1]),
                Err(Error::CountMismatch { .. })
            ));
        }
    }
}

#[test]
fn elevation_leaves_the_curve_unchanged() {
    let mut rng = Rng(8);
    let mut worst: f64 = 0.0;
    for degree in [0, 1, 2, 5, 10, 20] {
        for rational in [false, true] {
            let c = random_curve(&mut rng, 3, degree, rational);
            for r in [1, 2, 5] {
                if degree + r > MAX_DEGREE {
                    continue;
                }
                let e = c.elevate(r).unwrap();
                assert_eq!(e.degree(), degree + r);
                assert_eq!(e.is_rational(), rational);
                let scale = norm(&c.control_points()).max(1.0);
                for t in grid(100) {
                    let d = dist(&e.evaluate(t).unwrap(), &c.evaluate(t).unwrap()) / scale;
                    worst = worst.max(d);
                    assert!(d <= 1e-14, "deg {degree} r {r} rat {rational}: {d}");
                }
            }
        }
    }
    eprintln!("elevation: worst relative deviation {worst:e}");
    let c = random_curve(&mut rng, 1, 20, false);
    assert_eq!(c.elevate(6), Err(Error::InvalidDegree { degree: 26 }));
    assert_eq!(c.elevate(0).unwrap(), c);
}

#[test]
fn rational_quarter_circle_is_exact() {
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let c = BezierCurve::try_new(2, &[1.0, 0.0, 1.0, 1.0, 0.0, 1.0], Some(&[1.0, h, 1.0])).unwrap();
    for c in [c.clone(), c.elevate(3).unwrap(), c.split(0.3).unwrap().1] {
        for t in grid(200) {
            let p = c.evaluate(t).unwrap();
            // A few units in the last place: the de Casteljau steps, the division by the
            // weight and the norm each round.
            assert!(
                (norm(&p) - 1.0).abs() <= 4.0 * f64::EPSILON,
                "{t}: {}",
                norm(&p) - 1.0
            );
            // The tangent is perpendicular to the radius.
            let d = c.derivatives(t, 1).unwrap();
            assert!((d[0] * d[2] + d[1] * d[3]).abs() <= 1e-14 * norm(&d[2..]));
        }
    }
}

#[test]
fn reduction_undoes_elevation() {
    let mut rng = Rng(9);
    for degree in [1, 2, 3, 6, 10, 15] {
        for rational in [false, true] {
            let c = random_curve(&mut rng, 3, degree, rational);
            for r in [1, 3] {
                if degree + r > MAX_DEGREE {
                    continue;
                }
                let red = c.elevate(r).unwrap().reduce(r).unwrap();
                assert_eq!(red.curve.degree(), degree);
                let scale = norm(&c.control_points()).max(1.0);
                for (x, y) in red.curve.control_points().iter().zip(c.control_points()) {
                    assert!((x - y).abs() <= 1e-12 * scale, "deg {degree} r {r}");
                }
                assert!(red.max_error <= 1e-13 * scale, "{}", red.max_error);
                if let Some(b) = red.bound {
                    assert!(b <= 1e-13 * scale);
                }
            }
        }
    }
}

#[test]
fn reduction_error_is_the_legendre_coefficient() {
    let mut rng = Rng(10);
    for degree in 2..=12 {
        let c = random_curve(&mut rng, 2, degree, false);
        let red = c.reduce(1).unwrap();
        // Independent sample of the distance on the same grid the method documents.
        let ts = grid(reduce::ERROR_SAMPLE_INTERVALS);
        let a = c.evaluate_many(&ts).unwrap();
        let b = red.curve.evaluate_many(&ts).unwrap();
        let sampled = a
            .chunks(2)
            .zip(b.chunks(2))
            .map(|(x, y)| dist(x, y))
            .fold(0.0, f64::max);
        assert_eq!(red.max_error, sampled);
        // The error curve is a L_n with |L_n| <= 1 attained at both ends, and
        // a = Δ^n P_0 / binom(2n, n) (leading power coefficients of C and L_n).
        let p = c.control_points();
        let mut delta = [0.0; 2];
        for i in 0..=degree {
            let s = if (degree - i) % 2 == 0 { 1.0 } else { -1.0 };
            for k in 0..2 {
                delta[k] += s * binomial(degree, i) * p[i * 2 + k];
            }
        }
        let expected = norm(&delta) / binomial(2 * degree, degree);
        assert!((sampled - expected).abs() <= 1e-12 * expected.max(1e-3));
        assert!((red.bound.unwrap() - expected).abs() <= 1e-14 * expected.max(1.0));
        assert!((dist(&a[..2], &b[..2]) - expected).abs() <= 1e-12 * expected.max(1e-3));
        // No sampled point is farther than the bound, on a finer, shifted grid too.
        for k in 0..3000 {
            let t = (k as f64 + 0.5) / 3000.0;
            let d = dist(&c.evaluate(t).unwrap(), &red.curve.evaluate(t).unwrap());
            assert!(d <= expected * (1.0 + 1e-10) + 1e-15);
        }
        // Least squares: the error is orthogonal to every polynomial of degree n - 1, so in
        // particular to 1 and t (Gauss–Legendre with 20 nodes integrates degree <= 39 exactly).
        let (x, w) = gauss_legendre_20();
        for m in 0..2 {
            let mut ip = [0.0; 2];
            for (xi, wi) in x.iter().zip(&w) {
                let t = 0.5 * (xi + 1.0);
                let e = c.evaluate(t).unwrap();
                let f = red.curve.evaluate(t).unwrap();
                for k in 0..2 {
                    ip[k] += 0.5 * wi * (e[k] - f[k]) * t.powi(m);
                }
            }
            assert!(norm(&ip) <= 1e-14, "{ip:?}");
        }
    }
    let c = random_curve(&mut rng, 2, 3, false);
    assert_eq!(c.reduce(3), Err(Error::InvalidDegree { degree: 0 }));
    assert_eq!(c.reduce(5), Err(Error::InvalidDegree { degree: 0 }));
    let r = c.reduce(2).unwrap();
    assert_eq!(r.curve.degree(), 1);
    assert!(r.max_error <= r.bound.unwrap() * (1.0 + 1e-12));
}

#[test]
fn rational_reduction_reports_its_sampled_error_or_refuses() {
    let mut rng = Rng(14);
    for degree in [2, 5, 9] {
        let c = random_curve(&mut rng, 3, degree, true);
        let red = c.reduce(1).unwrap();
        assert!(red.curve.is_rational() && red.bound.is_none());
        let ts = grid(reduce::ERROR_SAMPLE_INTERVALS);
        let a = c.evaluate_many(&ts).unwrap();
        let b = red.curve.evaluate_many(&ts).unwrap();
        let sampled = a
            .chunks(3)
            .zip(b.chunks(3))
            .map(|(x, y)| dist(x, y))
            .fold(0.0, f64::max);
        assert_eq!(red.max_error, sampled);
        assert!(sampled > 0.0);
    }
    // The weight function 1e-3 (1-t)^2 + 2e-3 t (1-t) + 100 t^2 is close to 100 t^2, whose
    // best linear approximation 100 (t - 1/6) is negative at t = 0: no rational reduction.
    let c = BezierCurve::try_new(1, &[0.0, 1.0, 2.0], Some(&[1e-3, 1e-3, 100.0])).unwrap();
    match c.reduce(1) {
        Err(Error::InvalidArgument(m)) => assert!(m.contains("non-positive weight"), "{m}"),
        other => panic!("expected InvalidArgument, got {other:?}"),
    }
}

/// Nodes and weights of 20-point Gauss–Legendre quadrature on `[-1, 1]`, computed by Newton's
/// method on the Legendre recurrence.
fn gauss_legendre_20() -> (Vec<f64>, Vec<f64>) {
    let n = 20;
    let (mut x, mut w) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..n {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

#[test]
fn power_form_matches_de_casteljau() {
    let mut rng = Rng(11);
    for degree in 0..=12 {
        let c = random_curve(&mut rng, 3, degree, false);
        let a = c.to_power().unwrap();
        for t in grid(30) {
            let mut h = [0.0; 3];
            horner(&a, 3, t, &mut h);
            // Power coefficients grow like 2^n binom(n, n/2): compare relative to them.
            let scale = norm(&a).max(1.0);
            assert!(dist(&h, &c.evaluate(t).unwrap()) <= 1e-14 * scale);
        }
        let back = BezierCurve::from_power(3, &a).unwrap();
        for (x, y) in back.control_points().iter().zip(c.control_points()) {
            assert!((x - y).abs() <= 1e-12 * norm(&a).max(1.0));
        }
        assert_eq!(bezier_to_power(&c.control_points(), 3).unwrap(), a);
        assert_eq!(power_to_bezier(&a, 3).unwrap().len(), a.len());
    }
    let r = random_curve(&mut rng, 2, 2, true);
    assert!(matches!(r.to_power(), Err(Error::InvalidArgument(_))));
}

#[test]
fn hermite_form_matches_derivatives() {
    let mut rng = Rng(12);
    let c = random_curve(&mut rng, 2, 3, false);
    let h = super::basis_change::bezier_to_hermite(&c.control_points(), 2).unwrap();
    let d0 = c.derivatives(0.0, 1).unwrap();
    let d1 = c.derivatives(1.0, 1).unwrap();
    let expected = [d0[0], d0[1], d1[0], d1[1], d0[2], d0[3], d1[2], d1[3]];
    assert!(dist(&h, &expected) <= 1e-13);
    let back = super::basis_change::hermite_to_bezier(&h, 2).unwrap();
    assert!(dist(&back, &c.control_points()) <= 1e-14);
}

#[test]
fn nurbs_round_trip() {
    let mut rng = Rng(13);
    for rational in [false, true] {
        let c = random_curve(&mut rng, 3, 4, rational);
        let nc = c.to_nurbs().unwrap();
        assert_eq!(
            nc.knots().as_slice(),
            &[0., 0., 0., 0., 0., 1., 1., 1., 1., 1.]
        );
        assert_eq!(BezierCurve::from_nurbs(&nc).unwrap(), c);
        for t in grid(20) {
            assert!(dist(&nc.evaluate(t).unwrap(), &c.evaluate(t).unwrap()) <= 1e-14);
        }
    }
    // An unclamped single-span curve on [2, 3]: its Bezier form is the same piece on [0, 1].
    let nc = NurbsCurve::try_bspline(1, 2, &[0., 1., 2., 3., 4., 5.], &[0.0, 1.0, 3.0]).unwrap();
    let b = BezierCurve::from_nurbs(&nc).unwrap();
    for u in grid(10) {
        let x = nc.evaluate(2.0 + u).unwrap()[0];
        assert!((b.evaluate(u).unwrap()[0] - x).abs() <= 1e-14);
    }
    let two = NurbsCurve::try_bspline(1, 1, &[0., 0., 0.5, 1., 1.], &[0.0, 1.0, 0.0]).unwrap();
    assert!(matches!(
        BezierCurve::from_nurbs(&two),
        Err(Error::CountMismatch {
            expected: 2,
            found: 3,
            ..
        })
    ));
    let k = BezierCurve::try_new(1, &[2.0], None).unwrap();
    assert_eq!(k.to_nurbs(), Err(Error::InvalidDegree { degree: 0 }));
}
