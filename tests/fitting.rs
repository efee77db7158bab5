//! Universal parameters, interpolation with end tangents, and least-squares approximation,
//! checked against mathematics: an independent Cox–de Boor recursion for basis functions and
//! their derivatives, polynomial reproduction, the normal equations, nested spaces.

use knotwork::curve::approx::{
    approximate, approximate_tolerance, approximate_with_knots, approximation_knots,
};
use knotwork::curve::fit::{
    interpolate, interpolate_tangents, parameters_for_degree, universal_parameters, KnotPlacement,
    Parameterization,
};
use knotwork::{Error, KnotVector, NurbsCurve};

mod common;
use common::Rng;

/// `N_{i,p}(t)` by the textbook recursion (0/0 = 0), right-continuous, and closed at the
/// domain end.
fn basis(u: &[f64], i: usize, p: usize, t: f64) -> f64 {
    if p == 0 {
        let end = u[u.len() - 1];
        let last = t == end && u[i + 1] == end && u[i] < end;
        return if (u[i] <= t && t < u[i + 1]) || last {
            1.0
        } else {
            0.0
        };
    }
    let a = if u[i + p] > u[i] {
        (t - u[i]) / (u[i + p] - u[i]) * basis(u, i, p - 1, t)
    } else {
        0.0
    };
    let b = if u[i + p + 1] > u[i + 1] {
        (u[i + p + 1] - t) / (u[i + p + 1] - u[i + 1]) * basis(u, i + 1, p - 1, t)
    } else {
        0.0
    };
    a + b
}

/// `N'_{i,p}(t) = p/(u_{i+p}-u_i) N_{i,p-1} - p/(u_{i+p+1}-u_{i+1}) N_{i+1,p-1}` (eq. 2.7).
fn basis_slope(u: &[f64], i: usize, p: usize, t: f64) -> f64 {
    let pf = p as f64;
    let a = if u[i + p] > u[i] {
        pf / (u[i + p] - u[i]) * basis(u, i, p - 1, t)
    } else {
        0.0
    };
    let b = if u[i + p + 1] > u[i + 1] {
        pf / (u[i + p + 1] - u[i + 1]) * basis(u, i + 1, p - 1, t)
    } else {
        0.0
    };
    a - b
}

fn uniform_clamped(n: usize, p: usize) -> Vec<f64> {
    let mut u = vec![0.0; p + 1];
    for j in 1..n - p {
        u.push(j as f64 / (n - p) as f64);
    }
    u.extend(vec![1.0; p + 1]);
    u
}

fn random_points(rng: &mut Rng, n: usize, dim: usize) -> Vec<f64> {
    // A wobbly curve plus noise: points in order, never coinciding.
    let mut q = Vec::with_capacity(n * dim);
    for k in 0..n {
        let s = k as f64 / (n - 1) as f64;
        for c in 0..dim {
            let f = ((c + 1) as f64 * 3.0 * s + c as f64).sin() * 2.0 + s * (c as f64 - 1.0);
            q.push(f + 0.05 * (rng.f() - 0.5));
        }
    }
    q
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Universal parameters are where the basis functions on uniform knots peak: the independent
/// derivative changes sign from + to - across each, and vanishes there to rounding; degree 1
/// peaks are the knots themselves; the parameters are symmetric about 1/2.
#[test]
fn universal_parameters_are_the_basis_maxima() {
    let mut worst = 0.0f64;
    for p in 1..=6 {
        for n in p + 1..p + 12 {
            let t = universal_parameters(n, p).unwrap();
            let u = uniform_clamped(n, p);
            assert_eq!((t.len(), t[0], t[n - 1]), (n, 0.0, 1.0));
            for i in 1..n - 1 {
                assert!((t[i] + t[n - 1 - i] - 1.0).abs() <= 4.0 * f64::EPSILON);
                if p == 1 {
                    assert!((t[i] - u[i + 1]).abs() <= 2.0 * f64::EPSILON);
                    continue;
                }
                let h = 1e-7 / n as f64;
                assert!(basis_slope(&u, i, p, t[i] - h) > 0.0, "p {p} n {n} i {i}");
                assert!(basis_slope(&u, i, p, t[i] + h) < 0.0, "p {p} n {n} i {i}");
                // The slope's scale: p / (knot spacing).
                let scale = (p * (n - p)) as f64;
                let rel = basis_slope(&u, i, p, t[i]).abs() / scale;
                worst = worst.max(rel);
                assert!(rel <= 1e-13, "p {p} n {n} i {i}: {rel:e}");
                let peak = basis(&u, i, p, t[i]);
                assert!(peak >= basis(&u, i, p, t[i] - h) && peak >= basis(&u, i, p, t[i] + h));
            }
        }
    }
    println!("largest relative slope at a universal parameter: {worst:e}");
}

#[test]
fn universal_interpolants_hit_every_point() {
    let mut rng = Rng(3);
    for p in 1..=5 {
        for dim in 1..=4 {
            let q = random_points(&mut rng, 9 + p, dim);
            let c = interpolate(
                &q,
                dim,
                p,
                Parameterization::Universal,
                KnotPlacement::Average,
            )
            .unwrap();
            assert_eq!(c.knots().as_slice(), &uniform_clamped(9 + p, p)[..]);
            let t = universal_parameters(9 + p, p).unwrap();
            for (k, &tk) in t.iter().enumerate() {
                let v = c.evaluate(tk).unwrap();
                assert!(dist(&v, &q[k * dim..(k + 1) * dim]) <= 1e-12);
            }
        }
    }
}

/// End tangents: the curve hits the points and its first derivatives at 0 and 1 (with
/// respect to the [0, 1] parameter) are the given vectors.
#[test]
fn tangent_interpolants_hit_points_and_tangents() {
    let mut rng = Rng(11);
    for p in 2..=5 {
        for method in [
            Parameterization::Uniform,
            Parameterization::ChordLength,
            Parameterization::Centripetal,
            Parameterization::Universal,
        ] {
            for n in [2, 3, 4, 7, 12] {
                if n + 1 < p {
                    continue;
                }
                let dim = 1 + (n + p) % 4;
                let q = random_points(&mut rng, n, dim);
                let d0: Vec<f64> = (0..dim).map(|_| 6.0 * rng.f() - 3.0).collect();
                let d1: Vec<f64> = (0..dim).map(|_| 6.0 * rng.f() - 3.0).collect();
                let c = interpolate_tangents(&q, dim, p, method, &d0, &d1).unwrap();
                assert_eq!(c.control_point_count(), n + 2);
                let t = parameters_for_degree(&q, dim, p.min(n - 1), method).unwrap();
                for (k, &tk) in t.iter().enumerate() {
                    let v = c.evaluate(tk).unwrap();
                    assert!(
                        dist(&v, &q[k * dim..(k + 1) * dim]) <= 1e-11,
                        "{p} {n} {method:?}"
                    );
                }
                let a = c.derivatives(0.0, 1).unwrap();
                let b = c.derivatives(1.0, 1).unwrap();
                assert!(dist(&a[dim..], &d0) <= 1e-12 * (1.0 + max_abs(&d0)));
                assert!(dist(&b[dim..], &d1) <= 1e-12 * (1.0 + max_abs(&d1)));
            }
        }
    }
}

/// Points and end derivatives of a cubic polynomial curve (uniform parameters) give back the
/// polynomial: it lies in the spline space and the interpolant is unique.
#[test]
fn tangent_interpolation_reproduces_cubics() {
    let f = |t: f64| [1.0 + 2.0 * t - t * t * t, 0.5 * t * t + 3.0 * t * t * t];
    let df = |t: f64| [2.0 - 3.0 * t * t, t + 9.0 * t * t];
    for n in [2, 3, 5, 8] {
        let q: Vec<f64> = (0..n).flat_map(|k| f(k as f64 / (n - 1) as f64)).collect();
        for p in 3..=(n + 1).min(4) {
            let c = interpolate_tangents(&q, 2, p, Parameterization::Uniform, &df(0.0), &df(1.0))
                .unwrap();
            for i in 0..=50 {
                let t = i as f64 / 50.0;
                assert!(dist(&c.evaluate(t).unwrap(), &f(t)) <= 1e-13, "n {n} p {p}");
            }
        }
    }
}

#[test]
fn tangent_bad_input() {
    let q = [0., 0., 1., 1., 2., 0.];
    let d = [1.0, 0.0];
    let u = Parameterization::Uniform;
    assert!(matches!(
        interpolate_tangents(&q, 2, 1, u, &d, &d),
        Err(Error::InvalidDegree { degree: 1 })
    ));
    assert!(matches!(
        interpolate_tangents(&q, 2, 3, u, &d, &[1.0]),
        Err(Error::CountMismatch {
            what: "end tangent",
            ..
        })
    ));
    assert!(matches!(
        interpolate_tangents(&q, 2, 3, u, &[f64::NAN, 0.0], &d),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        interpolate_tangents(&q, 2, 6, u, &d, &d),
        Err(Error::TooFewControlPoints {
            needed: 5,
            found: 3
        })
    ));
}

#[test]
fn approximation_with_as_many_control_points_interpolates() {
    let mut rng = Rng(5);
    for p in 1..=5 {
        for dim in 1..=4 {
            let q = random_points(&mut rng, 20, dim);
            let a = approximate(&q, dim, p, 20, Parameterization::Centripetal).unwrap();
            assert!(a.max_error <= 1e-12, "p {p}: {:e}", a.max_error);
            for (k, &tk) in a.parameters.iter().enumerate() {
                let v = a.curve.evaluate(tk).unwrap();
                assert!(dist(&v, &q[k * dim..(k + 1) * dim]) <= 1e-12);
            }
        }
    }
}

/// The knots of `approximation_knots` satisfy the Schoenberg–Whitney conditions for the free
/// basis functions (an increasing match of interior parameters inside their open supports,
/// found greedily), so the fit is never rank deficient.
#[test]
fn approximation_knots_meet_schoenberg_whitney() {
    let mut rng = Rng(9);
    for p in 1..=5 {
        for m in [p + 1, p + 2, 10, 37, 100] {
            let q = random_points(&mut rng, m, 2);
            let t = parameters_for_degree(&q, 2, p, Parameterization::ChordLength).unwrap();
            for n_ctrl in p + 1..=m {
                let u = approximation_knots(&t, p, n_ctrl);
                assert_eq!(u.len(), n_ctrl + p + 1);
                let mut k = 0;
                for j in 1..n_ctrl - 1 {
                    k += 1;
                    while k < m - 1 && !(u[j] < t[k] && t[k] < u[j + p + 1]) {
                        k += 1;
                    }
                    assert!(k < m - 1, "p {p} m {m} n {n_ctrl}: N_{j} unmatched");
                }
            }
        }
    }
}

/// With as many control points as points the knots are de Boor's averages (eq. 9.8).
#[test]
fn approximation_knots_reduce_to_averaging() {
    let mut rng = Rng(29);
    for p in 1..=5 {
        let q = random_points(&mut rng, 15, 3);
        let t = parameters_for_degree(&q, 3, p, Parameterization::Centripetal).unwrap();
        let u = approximation_knots(&t, p, 15);
        for j in 1..15 - p {
            let avg = t[j..j + p].iter().sum::<f64>() / p as f64;
            assert!((u[p + j] - avg).abs() <= 4.0 * f64::EPSILON);
        }
    }
}

/// Points sampled from a B-spline on the fit's own knots come back exactly.
#[test]
fn approximation_reproduces_curves_in_the_spline_space() {
    let mut rng = Rng(13);
    for p in 1..=5 {
        for n_ctrl in [p + 1, p + 3, 12] {
            let m = 40;
            let t: Vec<f64> = (0..m).map(|k| k as f64 / (m - 1) as f64).collect();
            let u = approximation_knots(&t, p, n_ctrl);
            let ctrl: Vec<f64> = (0..n_ctrl * 3).map(|_| 4.0 * rng.f() - 2.0).collect();
            let c = NurbsCurve::try_bspline(3, p, &u, &ctrl).unwrap();
            let mut q = vec![0.0; m * 3];
            c.evaluate_many_into(&t, &mut q).unwrap();
            let a = approximate(&q, 3, p, n_ctrl, Parameterization::Uniform).unwrap();
            assert!(a.max_error <= 1e-13, "{:e}", a.max_error);
            let back = a.curve.control_points();
            assert!(dist(&back, &ctrl) <= 1e-11, "p {p} n {n_ctrl}");
        }
    }
}

/// The residual is orthogonal to every free basis function (the normal equations hold), by
/// the independent basis recursion.
#[test]
fn approximation_residual_is_orthogonal_to_the_free_basis() {
    let mut rng = Rng(17);
    for p in 1..=4 {
        for dim in [2, 3] {
            let q = random_points(&mut rng, 30, dim);
            let n_ctrl = 8 + p;
            let a = approximate(&q, dim, p, n_ctrl, Parameterization::Centripetal).unwrap();
            let u = a.curve.knots().as_slice().to_vec();
            let mut at = vec![0.0; q.len()];
            a.curve.evaluate_many_into(&a.parameters, &mut at).unwrap();
            for i in 1..n_ctrl - 1 {
                for c in 0..dim {
                    let (mut dot, mut scale) = (0.0, 0.0);
                    for (k, &tk) in a.parameters.iter().enumerate() {
                        let nik = basis(&u, i, p, tk);
                        dot += nik * (q[k * dim + c] - at[k * dim + c]);
                        scale += nik * q[k * dim + c].abs();
                    }
                    assert!(dot.abs() <= 1e-13 * scale.max(1.0), "p {p} i {i}: {dot:e}");
                }
            }
        }
    }
}

/// Refining the knots (a superset: a larger spline space) never increases the least-squares
/// objective, the RMS error.
#[test]
fn approximation_error_does_not_grow_on_nested_knots() {
    let mut rng = Rng(19);
    for p in 1..=4 {
        let q = random_points(&mut rng, 60, 2);
        let t = parameters_for_degree(&q, 2, p, Parameterization::ChordLength).unwrap();
        let mut u = approximation_knots(&t, p, p + 2);
        let mut prev = f64::INFINITY;
        for _ in 0..4 {
            let kv = KnotVector::try_new(p, u.clone()).unwrap();
            let a = approximate_with_knots(&q, 2, &t, &kv).unwrap();
            assert!(
                a.rms_error <= prev * (1.0 + 1e-12),
                "{:e} > {prev:e}",
                a.rms_error
            );
            prev = a.rms_error;
            // Insert the midpoint of every span.
            let mut v = u[..=p].to_vec();
            for w in u[p..u.len() - p].windows(2) {
                v.push(0.5 * (w[0] + w[1]));
                v.push(w[1]);
            }
            v.extend(vec![1.0; p]);
            u = v;
        }
        assert!(prev < 0.05, "refined fit still {prev:e} off");
    }
}

/// Tolerance mode: the result meets the tolerance and one control point fewer does not.
#[test]
fn approximation_tolerance_mode_finds_the_count() {
    let mut rng = Rng(23);
    for p in [2, 3, 5] {
        for tol in [1e-1, 3e-2, 1e-2, 1e-3] {
            let q = random_points(&mut rng, 80, 3);
            let m = Parameterization::Centripetal;
            let a = approximate_tolerance(&q, 3, p, tol, m).unwrap();
            assert!(a.max_error <= tol);
            let n = a.curve.control_point_count();
            if n > p + 1 {
                let b = approximate(&q, 3, p, n - 1, m).unwrap();
                assert!(b.max_error > tol, "p {p} tol {tol}: {n} - 1 also meets it");
            }
        }
    }
    let q = random_points(&mut rng, 10, 2);
    assert!(matches!(
        approximate_tolerance(&q, 2, 3, 1e-300, Parameterization::Uniform),
        Err(Error::NotConverged { .. })
    ));
}

#[test]
fn approximation_bad_input() {
    let q = random_points(&mut Rng(1), 10, 2);
    let u = Parameterization::Uniform;
    assert!(matches!(
        approximate(&q, 2, 3, 3, u),
        Err(Error::TooFewControlPoints {
            needed: 4,
            found: 3
        })
    ));
    assert!(matches!(
        approximate(&q, 2, 3, 11, u),
        Err(Error::InvalidArgument(m)) if m.contains("11 control points for 10 points")
    ));
    for tol in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            approximate_tolerance(&q, 2, 3, tol, u),
            Err(Error::InvalidTolerance { .. })
        ));
    }
    let kv = KnotVector::try_new(1, vec![0., 0., 1., 1.]).unwrap();
    assert!(matches!(
        approximate_with_knots(&q, 2, &[0.0, 1.0], &kv),
        Err(Error::CountMismatch { .. })
    ));
    let t: Vec<f64> = (0..10).map(|k| 0.5 * k as f64 / 9.0).collect();
    assert!(matches!(
        approximate_with_knots(&q, 2, &t, &kv),
        Err(Error::InvalidArgument(_))
    ));
    // A basis function with no parameter in its support: singular normal equations.
    let kv = KnotVector::try_new(1, vec![0., 0., 0.9, 0.95, 1., 1.]).unwrap();
    let t: Vec<f64> = (0..10)
        .map(|k| if k == 9 { 1.0 } else { 0.1 * k as f64 })
        .collect();
    assert!(matches!(
        approximate_with_knots(&q, 2, &t, &kv),
        Err(Error::IllConditioned { .. })
    ));
}
