//! Catmull–Rom splines: C1 cubic Hermite splines through every point whose tangents come
//! from the neighbouring points, with uniform, chordal or centripetal parameters (Catmull &
//! Rom 1974; Barry & Goldman 1988; Yuksel, Schaefer & Keyser 2011).
//!
//! Convention. Parameters `t_i` are those of [`fit::parameters`] (steps `|P_{i+1} - P_i|^α`
//! with α = 0 uniform, 1/2 centripetal, 1 chordal, normalized to `[0, 1]`; a closed curve
//! includes the step from the last point back to the first). The tangent (derivative with
//! respect to `t`) at an interior point is
//! `M_i = 2s [ (P_i - P_{i-1}) / (t_i - t_{i-1}) - (P_{i+1} - P_{i-1}) / (t_{i+1} - t_{i-1})
//!            + (P_{i+1} - P_i) / (t_{i+1} - t_i) ]`,
//! the derivative of the Barry–Goldman pyramid at `t_i` scaled by `2s`. With tension
//! `s = 1/2` every segment equals the Barry–Goldman pyramid; with uniform parameters `M_i`
//! is `s (P_{i+1} - P_{i-1})` per unit segment parameter, the cardinal spline of the
//! classical matrix form (`s = 1/2`: Catmull–Rom).
//!
//! End condition of open curves: `M_0 = 2s (P_1 - P_0) / (t_1 - t_0)` and likewise at the
//! last point, which is the interior formula with a phantom point `P_{-1} = 2 P_0 - P_1` at
//! `t_{-1} = 2 t_0 - t_1` (reflection of the neighbour).

use super::check_points;
use super::hermite::hermite_spline;
use crate::curve::fit::{self, Parameterization};
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};

/// The Catmull–Rom spline through `points` (`n * dim` coordinates) with tension `s`
/// (`>= 0`; 1/2 is classical) and parameters `param`, open or closed, as a C1 cubic B-spline
/// on `[0, 1]` (double interior knots at the parameters) that passes through every point;
/// closed curves end where they start, with the same tangent.
///
/// Errors: bad dimension, non-finite coordinates, tension negative or not finite
/// ([`Error::InvalidArgument`]), fewer than 2 points (3 closed), consecutive coinciding points
/// under chordal or centripetal parameters ([`Error::CoincidentPoints`]; closed curves also
/// compare the last point with the first, reported as `first = n - 1, second = 0`).
pub fn catmull_rom(
    points: &[f64],
    dim: usize,
    tension: f64,
    param: Parameterization,
    closed: bool,
) -> Result<NurbsCurve> {
    let n = check_points(points, dim)?;
    if tension.is_nan() || tension < 0.0 || tension.is_infinite() {
        return Err(Error::InvalidArgument(format!(
            "tension {tension:?} is not finite and >= 0"
        )));
    }
    let needed = if closed { 3 } else { 2 };
    if n < needed {
        return Err(Error::TooFewControlPoints { needed, found: n });
    }
    let d = dim;
    let mut pts = points.to_vec();
    if closed {
        pts.extend_from_slice(&points[..d]);
    }
    let t = fit::parameters(&pts, d, param).map_err(|e| match e {
        Error::CoincidentPoints { first, second } if second == n => {
            Error::CoincidentPoints { first, second: 0 }
        }
        e => e,
    })?;
    let m = pts.len() / d;
    let mut tangents = vec![0.0; pts.len()];
    let k = 2.0 * tension;
    // Point i with neighbours at indices (into pts/t) prev and next and the parameter steps
    // to them; closed curves wrap point 0's predecessor to point n-1 across the seam.
    let step = |a: usize, b: usize| t[b] - t[a];
    for i in 0..m {
        let out = &mut tangents[i * d..(i + 1) * d];
        let pi = &pts[i * d..(i + 1) * d];
        let interior = closed || (i > 0 && i < m - 1);
        if !interior {
            let (a, b) = if i == 0 { (0, 1) } else { (m - 2, m - 1) };
            let h = step(a, b);
            for c in 0..d {
                out[c] = k * (pts[b * d + c] - pts[a * d + c]) / h;
            }
            continue;
        }
        // Indices of neighbours, and the steps before and after t_i.
        let (prev, h0) = if i == 0 {
            (n - 1, step(n - 1, n))
        } else {
            (i - 1, step(i - 1, i))
        };
        let (next, h1) = if i == m - 1 {
            (1, step(0, 1))
        } else {
            (i + 1, step(i, i + 1))
        };
        for c in 0..d {
            let (p0, p1, p2) = (pts[prev * d + c], pi[c], pts[next * d + c]);
            out[c] = k * ((p1 - p0) / h0 - (p2 - p0) / (h0 + h1) + (p2 - p1) / h1);
        }
    }
    hermite_spline(&pts, &tangents, d, Some(&t))
}

#[cfg(test)]
mod tests {
    use super::super::{max_diff, one_sided};
    use super::*;

    const P: [f64; 12] = [0.0, 0.0, 1.0, 2.0, 1.2, 2.1, 4.0, 0.0, 6.0, 3.0, 5.0, 5.0];

    /// The Barry–Goldman pyramid on [t1, t2] from four points and parameters.
    fn barry_goldman(p: [&[f64]; 4], tk: [f64; 4], t: f64) -> Vec<f64> {
        let lerp = |a: &[f64], b: &[f64], ta: f64, tb: f64| -> Vec<f64> {
            a.iter()
                .zip(b)
                .map(|(x, y)| ((tb - t) * x + (t - ta) * y) / (tb - ta))
                .collect()
        };
        let a1 = lerp(p[0], p[1], tk[0], tk[1]);
        let a2 = lerp(p[1], p[2], tk[1], tk[2]);
        let a3 = lerp(p[2], p[3], tk[2], tk[3]);
        let b1 = lerp(&a1, &a2, tk[0], tk[2]);
        let b2 = lerp(&a2, &a3, tk[1], tk[3]);
        lerp(&b1, &b2, tk[1], tk[2])
    }

    fn all_variants() -> Vec<(Parameterization, bool)> {
        let mut v = Vec::new();
        for p in [
            Parameterization::Uniform,
            Parameterization::Centripetal,
            Parameterization::ChordLength,
        ] {
            v.push((p, false));
            v.push((p, true));
        }
        v
    }

    /// Every variant passes through every point at its parameter and is C1 at the joins.
    #[test]
    fn passes_through_points_and_is_c1() {
        for (param, closed) in all_variants() {
            for s in [0.5, 0.2, 1.0] {
                let c = catmull_rom(&P, 2, s, param, closed).unwrap();
                let mut pts = P.to_vec();
                if closed {
                    pts.extend_from_slice(&P[..2]);
                }
                let t = fit::parameters(&pts, 2, param).unwrap();
                for (i, &ti) in t.iter().enumerate() {
                    let v = c.evaluate(ti).unwrap();
                    assert!(max_diff(&v, &pts[2 * i..2 * i + 2]) <= 1e-13);
                }
                // One-sided derivatives at every interior join agree.
                for &ti in &t[1..t.len() - 1] {
                    let (l, r) = one_sided(&c, ti, 1);
                    let scale = l[2].abs().max(l[3].abs()).max(1.0);
                    assert!(max_diff(&l[2..], &r[2..]) <= 1e-12 * scale, "{l:?} {r:?}");
                }
            }
        }
    }

    /// Closed curves: value and tangent agree at the seam.
    #[test]
    fn closed_is_periodic() {
        for (param, closed) in all_variants() {
            if !closed {
                continue;
            }
            let c = catmull_rom(&P, 2, 0.5, param, true).unwrap();
            let (a, b) = c.domain();
            let (da, db) = (c.derivatives(a, 1).unwrap(), c.derivatives(b, 1).unwrap());
            assert!(max_diff(&da, &db) <= 1e-12, "{da:?} {db:?}");
        }
    }

    /// Uniform parameters: interior segments equal the cardinal-spline matrix form
    /// [1 u u² u³] M [P_{i-1} P_i P_{i+1} P_{i+2}] for several tensions.
    #[test]
    fn uniform_equals_matrix_form() {
        let n = 6;
        for s in [0.5, 0.3, 0.9] {
            let m = [
                [0.0, 1.0, 0.0, 0.0],
                [-s, 0.0, s, 0.0],
                [2.0 * s, s - 3.0, 3.0 - 2.0 * s, -s],
                [-s, 2.0 - s, s - 2.0, s],
            ];
            let c = catmull_rom(&P, 2, s, Parameterization::Uniform, false).unwrap();
            for i in 1..n - 2 {
                for k in 0..=10 {
                    let u = k as f64 / 10.0;
                    let pw = [1.0, u, u * u, u * u * u];
                    let mut e = [0.0; 2];
                    for (r, row) in m.iter().enumerate() {
                        for (j, mj) in row.iter().enumerate() {
                            for cc in 0..2 {
                                e[cc] += pw[r] * mj * P[(i - 1 + j) * 2 + cc];
                            }
                        }
                    }
                    let v = c.evaluate((i as f64 + u) / (n - 1) as f64).unwrap();
                    assert!(max_diff(&v, &e) <= 1e-13, "s={s} i={i} u={u}");
                }
            }
        }
    }

    /// Centripetal (and chordal), tension 1/2, closed: every segment equals the Barry–Goldman
    /// pyramid over parameters computed here from |ΔP|^α, unnormalized.
    #[test]
    fn matches_barry_goldman() {
        let n = 6;
        for (param, alpha) in [
            (Parameterization::Centripetal, 0.5),
            (Parameterization::ChordLength, 1.0),
        ] {
            let c = catmull_rom(&P, 2, 0.5, param, true).unwrap();
            let pt = |i: usize| &P[(i % n) * 2..(i % n) * 2 + 2];
            let mut tk = vec![0.0];
            for i in 0..n {
                let (a, b) = (pt(i), pt(i + 1));
                let dist = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
                tk.push(tk[i] + dist.powf(alpha));
            }
            let total = tk[n];
            let kt = |j: isize| -> f64 {
                // Parameters extended periodically beyond [0, n].
                if j < 0 {
                    tk[(j + n as isize) as usize] - total
                } else if j as usize > n {
                    tk[j as usize - n] + total
                } else {
                    tk[j as usize]
                }
            };
            let mut worst: f64 = 0.0;
            for i in 0..n {
                let ii = i as isize;
                let ts = [kt(ii - 1), kt(ii), kt(ii + 1), kt(ii + 2)];
                let ps = [pt(i + n - 1), pt(i), pt(i + 1), pt(i + 2)];
                for k in 0..=20 {
                    let t = ts[1] + (ts[2] - ts[1]) * k as f64 / 20.0;
                    let e = barry_goldman(ps, ts, t);
                    let v = c.evaluate((t / total).clamp(0.0, 1.0)).unwrap();
                    worst = worst.max(max_diff(&v, &e));
                }
            }
            assert!(worst <= 1e-12, "{worst:e}");
        }
    }

    #[test]
    fn bad_input() {
        let dup = [0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 2.0, 0.0];
        assert!(matches!(
            catmull_rom(&dup, 2, 0.5, Parameterization::Centripetal, false),
            Err(Error::CoincidentPoints {
                first: 1,
                second: 2
            })
        ));
        assert!(catmull_rom(&dup, 2, 0.5, Parameterization::Uniform, false).is_ok());
        let back = [0.0, 0.0, 1.0, 1.0, 2.0, 0.0, 0.0, 0.0];
        assert!(matches!(
            catmull_rom(&back, 2, 0.5, Parameterization::ChordLength, true),
            Err(Error::CoincidentPoints {
                first: 3,
                second: 0
            })
        ));
        assert!(matches!(
            catmull_rom(&P, 2, -0.1, Parameterization::Uniform, false),
            Err(Error::InvalidArgument(_))
        ));
        assert!(matches!(
            catmull_rom(&P, 2, f64::NAN, Parameterization::Uniform, false),
            Err(Error::InvalidArgument(_))
        ));
        assert!(matches!(
            catmull_rom(&P[..4], 2, 0.5, Parameterization::Uniform, true),
            Err(Error::TooFewControlPoints { needed: 3, .. })
        ));
        assert!(matches!(
            catmull_rom(&P[..2], 2, 0.5, Parameterization::Uniform, false),
            Err(Error::TooFewControlPoints { needed: 2, .. })
        ));
    }
}
