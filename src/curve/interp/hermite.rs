//! Cubic Hermite interpolation: the basis, one segment, and C1 piecewise cubic splines.
//!
//! On `[t_0, t_1]` with `h = t_1 - t_0` and `s = (t - t_0) / h`,
//! `C(t) = H0(s) P0 + h H1(s) M0 + H2(s) P1 + h H3(s) M1`, where `M0`, `M1` are derivatives
//! with respect to `t` and (in this order) `H0 = 2s³ - 3s² + 1`, `H1 = s³ - 2s² + s`,
//! `H2 = -2s³ + 3s²`, `H3 = s³ - s²`. Its Bezier points are `P0, P0 + h M0 / 3, P1 - h M1 / 3,
//! P1` (The NURBS Book §1.4 and §9.3.4), which is how segments become B-spline spans.

use super::{check_increasing, check_points};
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};

/// The `derivative`-th derivative with respect to `s` of `[H0, H1, H2, H3]` at `s`
/// (order in the module documentation); zero above the third. Any finite `s` is accepted.
pub fn hermite_basis(s: f64, derivative: usize) -> [f64; 4] {
    let (s2, s3) = (s * s, s * s * s);
    match derivative {
        0 => [
            2.0 * s3 - 3.0 * s2 + 1.0,
            s3 - 2.0 * s2 + s,
            -2.0 * s3 + 3.0 * s2,
            s3 - s2,
        ],
        1 => [
            6.0 * s2 - 6.0 * s,
            3.0 * s2 - 4.0 * s + 1.0,
            -6.0 * s2 + 6.0 * s,
            3.0 * s2 - 2.0 * s,
        ],
        2 => [
            12.0 * s - 6.0,
            6.0 * s - 4.0,
            -12.0 * s + 6.0,
            6.0 * s - 2.0,
        ],
        3 => [12.0, 6.0, -12.0, 6.0],
        _ => [0.0; 4],
    }
}

/// The cubic from `p0` (tangent `m0`) at `t0` to `p1` (tangent `m1`) at `t1`, as a Bezier
/// curve on `[t0, t1]`; tangents are derivatives with respect to `t`.
///
/// Errors: `p0`, `m0`, `p1`, `m1` of different lengths or not of dimension 1..=4, non-finite
/// values, `t0 >= t1` ([`Error::RepeatedParameter`] or [`Error::KnotsDecreasing`]).
pub fn hermite_segment(
    p0: &[f64],
    m0: &[f64],
    p1: &[f64],
    m1: &[f64],
    t0: f64,
    t1: f64,
) -> Result<NurbsCurve> {
    let d = p0.len();
    for (what, v) in [("m0", m0), ("p1", p1), ("m1", m1)] {
        if v.len() != d {
            return Err(Error::InvalidArgument(format!(
                "{what} has {} coordinates, p0 has {d}",
                v.len()
            )));
        }
    }
    let points: Vec<f64> = [p0, p1].concat();
    let tangents: Vec<f64> = [m0, m1].concat();
    hermite_spline(&points, &tangents, d, Some(&[t0, t1]))
}

/// The C1 piecewise cubic through `points` (`n >= 2` points of dimension `dim`) with
/// derivatives `tangents` (same layout, with respect to the parameter) at `params` (`n`
/// strictly increasing values; `None` means `0, 1, …, n-1`).
///
/// The result is a cubic B-spline on `[t_0, t_{n-1}]` with knots `t_0` and `t_{n-1}` four
/// times and every interior `t_i` twice (so C1 there): control points are the inner Bezier points of
/// the segments (`P_0`, `P_i ± h M_i / 3`, `P_{n-1}`: `2n` in all).
///
/// Errors: bad dimension, fewer than 2 points, tangent or parameter counts that differ from the
/// point count ([`Error::CountMismatch`]), non-finite values, equal consecutive parameters
/// ([`Error::RepeatedParameter`]) or decreasing ones ([`Error::KnotsDecreasing`]).
pub fn hermite_spline(
    points: &[f64],
    tangents: &[f64],
    dim: usize,
    params: Option<&[f64]>,
) -> Result<NurbsCurve> {
    let n = check_points(points, dim)?;
    if tangents.len() != points.len() {
        return Err(Error::CountMismatch {
            what: "tangent coordinates",
            expected: points.len(),
            found: tangents.len(),
        });
    }
    check_points(tangents, dim)?;
    if n < 2 {
        return Err(Error::TooFewControlPoints {
            needed: 2,
            found: n,
        });
    }
    let uniform: Vec<f64>;
    let t = match params {
        Some(t) => {
            if t.len() != n {
                return Err(Error::CountMismatch {
                    what: "parameters",
                    expected: n,
                    found: t.len(),
                });
            }
            check_increasing(t)?;
            t
        }
        None => {
            uniform = (0..n).map(|i| i as f64).collect();
            &uniform
        }
    };
    let d = dim;
    // Two Bezier points per segment; the shared end points P_i at double knots are implied
    // (P_i divides b2 of segment i-1 and b1 of segment i in the ratio h_{i-1} : h_i).
    let mut ctrl = Vec::with_capacity(2 * n * d);
    ctrl.extend_from_slice(&points[..d]);
    for i in 0..n - 1 {
        let h = t[i + 1] - t[i];
        let (p0, p1) = (
            &points[i * d..(i + 1) * d],
            &points[(i + 1) * d..(i + 2) * d],
        );
        let (m0, m1) = (
            &tangents[i * d..(i + 1) * d],
            &tangents[(i + 1) * d..(i + 2) * d],
        );
        ctrl.extend(p0.iter().zip(m0).map(|(p, m)| p + h * m / 3.0));
        ctrl.extend(p1.iter().zip(m1).map(|(p, m)| p - h * m / 3.0));
    }
    ctrl.extend_from_slice(&points[(n - 1) * d..]);
    let mut knots = vec![t[0]; 4];
    for &ti in &t[1..n - 1] {
        knots.extend([ti, ti]);
    }
    knots.extend([t[n - 1]; 4]);
    NurbsCurve::try_bspline(d, 3, &knots, &ctrl)
}

#[cfg(test)]
mod tests {
    use super::super::{max_diff, one_sided};
    use super::*;

    /// The basis against its defining conditions: H0 and H2 interpolate values, H1 and H3
    /// derivatives, at s = 0 and 1; derivatives agree with central differences.
    #[test]
    fn basis_conditions() {
        let (b0, b1) = (hermite_basis(0.0, 0), hermite_basis(1.0, 0));
        let (d0, d1) = (hermite_basis(0.0, 1), hermite_basis(1.0, 1));
        assert_eq!(b0, [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(b1, [0.0, 0.0, 1.0, 0.0]);
        assert_eq!(d0, [0.0, 1.0, 0.0, 0.0]);
        assert_eq!(d1, [0.0, 0.0, 0.0, 1.0]);
        for i in 0..=10 {
            let s = -0.5 + 0.2 * i as f64;
            let v = hermite_basis(s, 0);
            assert!((v[0] + v[2] - 1.0).abs() <= 1e-15);
            for k in 0..3 {
                let (a, b, c) = (
                    hermite_basis(s - 1e-5, k),
                    hermite_basis(s + 1e-5, k),
                    hermite_basis(s, k + 1),
                );
                for j in 0..4 {
                    assert!(((b[j] - a[j]) / 2e-5 - c[j]).abs() <= 1e-8);
                }
            }
        }
        assert_eq!(hermite_basis(0.3, 4), [0.0; 4]);
    }

    /// The spline hits the points, has the given derivatives (w.r.t. the actual, unevenly
    /// spaced parameter) from both sides, and equals the basis formula on each segment.
    #[test]
    fn hits_points_and_tangents() {
        let pts = [0.0, 0.0, 1.0, 2.0, 3.0, -1.0, 4.0, 0.5];
        let tan = [1.0, 0.0, 0.5, 0.5, -2.0, 1.0, 0.0, 3.0];
        let params = [0.0, 0.3, 1.5, 1.6];
        let c = hermite_spline(&pts, &tan, 2, Some(&params)).unwrap();
        for i in 0..4 {
            let t = params[i];
            let dv = c.derivatives(t, 1).unwrap();
            assert!(max_diff(&dv[..2], &pts[2 * i..2 * i + 2]) <= 1e-14);
            assert!(
                max_diff(&dv[2..], &tan[2 * i..2 * i + 2]) <= 1e-12,
                "{dv:?}"
            );
        }
        // Both one-sided derivatives at the interior joins are the given tangent (C1).
        for i in 1..3 {
            let (l, r) = one_sided(&c, params[i], 1);
            assert!(max_diff(&l[2..], &tan[2 * i..2 * i + 2]) <= 1e-12, "{l:?}");
            assert!(max_diff(&r[2..], &tan[2 * i..2 * i + 2]) <= 1e-12, "{r:?}");
        }
        // Each segment equals its own Hermite formula.
        for i in 0..3 {
            let h = params[i + 1] - params[i];
            for k in 0..=10 {
                let s = k as f64 / 10.0;
                let b = hermite_basis(s, 0);
                let e: Vec<f64> = (0..2)
                    .map(|c| {
                        b[0] * pts[2 * i + c]
                            + h * b[1] * tan[2 * i + c]
                            + b[2] * pts[2 * i + 2 + c]
                            + h * b[3] * tan[2 * i + 2 + c]
                    })
                    .collect();
                let v = c.evaluate(params[i] + s * h).unwrap();
                assert!(max_diff(&v, &e) <= 1e-13);
            }
        }
    }

    /// Values and derivatives sampled from a cubic reproduce it exactly.
    #[test]
    fn reproduces_cubics() {
        let f = |t: f64| [t * t * t - 2.0 * t, 1.0 + t * t];
        let df = |t: f64| [3.0 * t * t - 2.0, 2.0 * t];
        let params = [-1.0, -0.2, 0.5, 2.0];
        let pts: Vec<f64> = params.iter().flat_map(|&t| f(t)).collect();
        let tan: Vec<f64> = params.iter().flat_map(|&t| df(t)).collect();
        let c = hermite_spline(&pts, &tan, 2, Some(&params)).unwrap();
        for i in 0..=60 {
            let t = -1.0 + 3.0 * i as f64 / 60.0;
            assert!(max_diff(&c.evaluate(t).unwrap(), &f(t)) <= 1e-13);
        }
        let seg = hermite_segment(&[0.0], &[1.0], &[1.0], &[1.0], 2.0, 3.0).unwrap();
        assert!((seg.evaluate(2.5).unwrap()[0] - 0.5).abs() <= 1e-15);
    }

    #[test]
    fn default_params_are_uniform() {
        let pts = [0.0, 1.0, 4.0];
        let tan = [0.0, 2.0, 4.0];
        let c = hermite_spline(&pts, &tan, 1, None).unwrap();
        assert_eq!(c.domain(), (0.0, 2.0));
        // t² sampled with its derivative: reproduced.
        assert!((c.evaluate(1.5).unwrap()[0] - 2.25).abs() <= 1e-14);
    }

    #[test]
    fn bad_input() {
        let pts = [0.0, 1.0, 2.0];
        let tan = [1.0, 1.0, 1.0];
        assert!(matches!(
            hermite_spline(&pts, &tan, 1, Some(&[0.0, 1.0, 1.0])),
            Err(Error::RepeatedParameter {
                index: 2,
                value: 1.0
            })
        ));
        assert!(matches!(
            hermite_spline(&pts, &tan, 1, Some(&[0.0, 2.0, 1.0])),
            Err(Error::KnotsDecreasing { index: 2, .. })
        ));
        assert!(matches!(
            hermite_spline(&pts, &tan[..2], 1, None),
            Err(Error::CountMismatch { .. })
        ));
        assert!(matches!(
            hermite_spline(&pts, &tan, 1, Some(&[0.0, 1.0])),
            Err(Error::CountMismatch { .. })
        ));
        assert!(matches!(
            hermite_spline(&pts[..1], &tan[..1], 1, None),
            Err(Error::TooFewControlPoints { .. })
        ));
        assert!(matches!(
            hermite_spline(&pts, &[1.0, f64::NAN, 1.0], 1, None),
            Err(Error::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            hermite_segment(&[0.0], &[1.0, 2.0], &[1.0], &[1.0], 0.0, 1.0),
            Err(Error::InvalidArgument(_))
        ));
    }
}
