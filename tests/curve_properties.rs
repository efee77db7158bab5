//! Property tests of B-spline / NURBS evaluation on random curves: the cached Bezier
//! evaluator, de Boor and the basis-function derivatives are three independent routes to the
//! same point; derivatives agree with finite differences; evaluation is affine invariant and
//! reproduces polynomials given through their polar form.

use knotwork::NurbsCurve;

mod common;
use common::*;

/// Reference point by the plain sum of basis functions times homogeneous points (A4.1),
/// computed through `derivatives(t, 0)`, which shares no code with the evaluators.
#[test]
fn evaluators_agree_on_random_curves() {
    let mut rng = Rng(7);
    let mut checked = 0;
    for case in 0..600 {
        let p = 1 + case % 9;
        let dim = 1 + case % 4;
        let Some(c) = random_curve(&mut rng, dim, p, case % 3 != 0) else {
            continue;
        };
        let scale = c
            .control_points()
            .iter()
            .fold(1.0f64, |m, x| m.max(x.abs()));
        let ts = params(&c, &mut rng);
        let mut batch = vec![0.0; ts.len() * dim];
        c.evaluate_many_into(&ts, &mut batch).unwrap();
        for (i, &t) in ts.iter().enumerate() {
            let e = c.evaluate(t).unwrap();
            let d = c.derivatives(t, 0).unwrap();
            assert_eq!(&e[..], &batch[i * dim..(i + 1) * dim]);
            for x in 0..dim {
                assert!(
                    (e[x] - d[x]).abs() <= 1e-13 * scale,
                    "case {case} p={p} t={t}: {} vs {}",
                    e[x],
                    d[x]
                );
            }
        }
        checked += 1;
    }
    assert!(checked > 400, "only {checked} curves were valid");
}

/// First and second derivatives against central differences away from knots.
#[test]
fn derivatives_match_central_differences() {
    let mut rng = Rng(11);
    for case in 0..200 {
        let p = 2 + case % 6;
        let Some(c) = random_curve(&mut rng, 3, p, case % 2 == 0) else {
            continue;
        };
        let (a, b) = c.domain();
        let u = c.knots().as_slice();
        for _ in 0..10 {
            let t = a + (b - a) * (0.02 + 0.96 * rng.f());
            let h = 1e-5 * (b - a);
            if u.iter().any(|&k| (k - t).abs() < 2.0 * h) {
                continue;
            }
            let d = c.derivatives(t, 2).unwrap();
            let dp = c.derivatives(t + h, 1).unwrap();
            let dm = c.derivatives(t - h, 1).unwrap();
            for k in 0..2 {
                for x in 0..3 {
                    let fd = (dp[k * 3 + x] - dm[k * 3 + x]) / (2.0 * h);
                    let exact = d[(k + 1) * 3 + x];
                    let mag = d[(k + 1) * 3..(k + 2) * 3]
                        .iter()
                        .fold(1.0f64, |m, v| m.max(v.abs()));
                    assert!(
                        (fd - exact).abs() <= 1e-4 * mag,
                        "case {case} p={p} order {} t={t}: fd {fd} vs {exact}",
                        k + 1
                    );
                }
            }
        }
    }
}

/// A linear rational segment with weights 1e3 and 1e-3, one ulp before its end: the closed
/// form w1 s / (w0 (1 - s) + w1 s), with 1 - s taken exactly as (3 - t) / 3.
#[test]
fn extreme_weights_near_span_end() {
    let c = NurbsCurve::try_new(1, 1, &[0., 0., 3., 3.], &[0., 1.], Some(&[1e3, 1e-3])).unwrap();
    let t = 3f64.next_down();
    let (s, s1) = (t / 3.0, (3.0 - t) / 3.0);
    let exact = 1e-3 * s / (1e3 * s1 + 1e-3 * s);
    let v = c.evaluate(t).unwrap()[0];
    assert!((v - exact).abs() <= 4.0 * f64::EPSILON, "{v} vs {exact}");
    // The same through de Boor (degree 6 > the Bezier-table limit): degree-elevated line.
    let mut k = vec![0.0; 7];
    k.extend([3.0; 7]);
    let pts: Vec<f64> = (0..7).map(|i| i as f64 / 6.0).collect();
    let w: Vec<f64> = (0..7)
        .map(|i| if i % 2 == 0 { 1e3 } else { 1e-3 })
        .collect();
    let c6 = NurbsCurve::try_new(1, 6, &k, &pts, Some(&w)).unwrap();
    let d = c6.derivatives(t, 0).unwrap()[0];
    let e = c6.evaluate(t).unwrap()[0];
    assert!((d - e).abs() <= 8.0 * f64::EPSILON, "{e} vs {d}");
}

/// Moving the control points by an affine map moves every curve point by the same map.
#[test]
fn affine_invariance() {
    let mut rng = Rng(3);
    let m = [[0.3, -1.2, 0.5], [2.0, 0.1, -0.7], [0.4, 0.9, 1.1]];
    let tr = [5.0, -3.0, 0.25];
    let apply = |x: &[f64]| -> [f64; 3] {
        let mut y = tr;
        for (r, yr) in y.iter_mut().enumerate() {
            for c in 0..3 {
                *yr += m[r][c] * x[c];
            }
        }
        y
    };
    for case in 0..100 {
        let p = 1 + case % 7;
        let Some(c) = random_curve(&mut rng, 3, p, true) else {
            continue;
        };
        let moved: Vec<f64> = c.control_points().chunks(3).flat_map(apply).collect();
        let c2 = NurbsCurve::try_new(3, p, c.knots().as_slice(), &moved, c.weights().as_deref())
            .unwrap();
        for t in params(&c, &mut rng) {
            let a = apply(&c.evaluate(t).unwrap());
            let b = c2.evaluate(t).unwrap();
            for x in 0..3 {
                assert!((a[x] - b[x]).abs() <= 1e-12 * (1.0 + a[x].abs()));
            }
        }
    }
}

/// A polynomial f of degree <= p is a B-spline whose control points are its polar form at
/// consecutive knots, P_i = F(u_{i+1}, …, u_{i+p}) (de Boor–Fix / Ramshaw). For
/// f(t) = Σ c_k t^k, the polar form is Σ c_k e_k(args) / binom(p, k) with e_k the elementary
/// symmetric polynomials. The curve must reproduce f and its derivatives.
#[test]
fn polynomial_reproduction_through_polar_form() {
    let mut rng = Rng(5);
    for case in 0..60 {
        let p = 1 + case % 9;
        let coeffs: Vec<f64> = (0..=p).map(|_| rng.f() * 2.0 - 1.0).collect();
        let n = p + 1 + rng.below(8);
        let knots = random_knots(&mut rng, n, p, case % 2 == 0);
        let polar = |args: &[f64]| -> f64 {
            // e[k] = elementary symmetric polynomial of degree k of args.
            let mut e = vec![0.0; p + 1];
            e[0] = 1.0;
            for &a in args {
                for k in (1..=p).rev() {
                    e[k] += a * e[k - 1];
                }
            }
            let mut binom = 1.0;
            let mut s = 0.0;
            for k in 0..=p {
                s += coeffs[k] * e[k] / binom;
                binom = binom * (p - k) as f64 / (k + 1) as f64;
            }
            s
        };
        let pts: Vec<f64> = (0..n).map(|i| polar(&knots[i + 1..=i + p])).collect();
        let Ok(c) = NurbsCurve::try_bspline(1, p, &knots, &pts) else {
            continue;
        };
        let f = |t: f64, d: usize| -> f64 {
            (d..=p)
                .map(|k| {
                    let fall: f64 = (k - d + 1..=k).map(|j| j as f64).product();
                    coeffs[k] * fall * t.powi((k - d) as i32)
                })
                .sum()
        };
        // Rounding bound: values are combinations of control points (|P| <= max_p); the k-th
        // derivative divides k differences by knot spacings (>= h_min) with factor <= p each.
        let max_p = pts.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let u = c.knots().as_slice();
        let h_min = u
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|&h| h > 0.0)
            .fold(f64::INFINITY, f64::min);
        for t in params(&c, &mut rng) {
            let v = c.evaluate(t).unwrap()[0];
            assert!((v - f(t, 0)).abs() <= 1e-13 * max_p, "p={p} t={t}");
            let d = c.derivatives(t, p + 1).unwrap();
            for (k, &dk) in d.iter().enumerate().take(p + 1) {
                let bound = 1e-13 * max_p * (p as f64 / h_min).powi(k as i32);
                assert!(
                    (dk - f(t, k)).abs() <= bound,
                    "p={p} k={k} t={t}: {} vs {}",
                    dk,
                    f(t, k)
                );
            }
            assert!(d[p + 1].abs() == 0.0);
        }
    }
}
