//! Curve subdivision schemes on control polygons: Chaikin corner cutting, Lane–Riesenfeld
//! refinement of any degree, the interpolating 4-point scheme, and any stationary binary scheme
//! given by its mask, on open and closed polygons.
//!
//! Polygons are flat arrays of `n * dim` coordinates (any dimension `1..=4`).
//!
//! **Mask convention.** A mask `α_0 … α_{m-1}` refines by upsampling and convolution: with
//! `U` the polygon with a zero between consecutive points, `Q_i = Σ_k α_k U_{i-k}`, i.e.
//! `Q_i = Σ α_k P_{(i-k)/2}` over the `k` with `i - k` even. Both the even and the odd
//! coefficients must sum to 1 (affine invariance). On an open polygon only the outputs whose
//! non-zero taps all fall on existing points are kept (for Lane–Riesenfeld of degree `d`,
//! `2n - d` points); on a closed polygon the indices wrap and `2n` points come out, starting
//! with the same output as the open case.

use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::limits::{checked_len, MAX_DEGREE, MAX_DIMENSION};

/// Highest number of subdivision levels accepted in one call.
pub const MAX_SUBDIVISION_LEVELS: usize = 30;
/// Largest number of points a subdivision call may produce.
pub const MAX_SUBDIVISION_POINTS: usize = 1 << 26;

/// A binary stationary subdivision mask (see the module documentation for the convention).
#[derive(Debug, Clone, PartialEq)]
pub struct Mask {
    coeffs: Vec<f64>,
}

impl Mask {
    /// A mask from its coefficients; the even-indexed and the odd-indexed ones must each sum to
    /// 1 within 1e-12 (otherwise the scheme is not affine invariant and cannot converge).
    pub fn new(coeffs: Vec<f64>) -> Result<Self> {
        if coeffs.is_empty() || coeffs.iter().any(|c| !c.is_finite()) {
            return Err(Error::InvalidArgument(
                "a mask needs at least one coefficient, all finite".into(),
            ));
        }
        let even: f64 = coeffs.iter().step_by(2).sum();
        let odd: f64 = coeffs.iter().skip(1).step_by(2).sum();
        if (even - 1.0).abs() > 1e-12 || (odd - 1.0).abs() > 1e-12 {
            return Err(Error::InvalidArgument(format!(
                "mask coefficients must sum to 1 over even and odd indices (got {even:?} and {odd:?})"
            )));
        }
        Ok(Mask { coeffs })
    }

    /// Chaikin's corner cutting: `(1, 3, 3, 1) / 4` (Lane–Riesenfeld of degree 2).
    pub fn chaikin() -> Self {
        Mask {
            coeffs: vec![0.25, 0.75, 0.75, 0.25],
        }
    }

    /// Lane–Riesenfeld of degree `d`: the binomial mask `binom(d + 1, k) / 2^d`, whose limit is
    /// the uniform B-spline of degree `d`.
    pub fn lane_riesenfeld(degree: usize) -> Result<Self> {
        check_degree(degree)?;
        let mut c = vec![1.0];
        for _ in 0..=degree {
            let mut next = vec![0.0; c.len() + 1];
            for (i, v) in c.iter().enumerate() {
                next[i] += 0.5 * v;
                next[i + 1] += 0.5 * v;
            }
            c = next;
        }
        // (d + 1) halvings of a binomial row sum to 1; the even and odd halves to 1/2 each.
        Ok(Mask {
            coeffs: c.iter().map(|v| 2.0 * v).collect(),
        })
    }

    /// The interpolating 4-point scheme of Dyn, Levin & Gregory with tension `w`:
    /// `(-w, 0, 1/2 + w, 1, 1/2 + w, 0, -w)`.
    pub fn four_point(w: f64) -> Result<Self> {
        Mask::new(vec![-w, 0.0, 0.5 + w, 1.0, 0.5 + w, 0.0, -w])
    }

    /// The coefficients.
    pub fn coefficients(&self) -> &[f64] {
        &self.coeffs
    }

    /// One refinement step (see the module documentation).
    fn step(&self, p: &[f64], dim: usize, closed: bool) -> Result<Vec<f64>> {
        let n = p.len() / dim;
        let m = self.coeffs.len() as isize;
        let taps: Vec<(isize, f64)> = (0..m)
            .zip(self.coeffs.iter().copied())
            .filter(|&(_, a)| a != 0.0)
            .collect();
        // First output whose taps are all on points with index >= 0.
        let first = (0..2 * m)
            .find(|&i| taps.iter().all(|&(k, _)| (i - k) % 2 != 0 || i - k >= 0))
            .unwrap_or(0);
        let valid = |i: isize| {
            taps.iter()
                .all(|&(k, _)| (i - k) % 2 != 0 || ((i - k) >= 0 && (i - k) / 2 < n as isize))
        };
        let range: Vec<isize> = if closed {
            (first..first + 2 * n as isize).collect()
        } else {
            // The longest run of outputs with all taps on points: when the even and odd
            // sub-masks have different supports (the 4-point mask), an isolated valid output
            // can precede it.
            let (mut best, mut run) = (first..first, first);
            for i in first..=2 * (n as isize + m) {
                if !valid(i) {
                    run = i + 1;
                } else if i + 1 - run > best.end - best.start {
                    best = run..i + 1;
                }
            }
            best.collect()
        };
        if range.is_empty() {
            return Err(Error::TooFewControlPoints {
                needed: (m as usize).div_ceil(2),
                found: n,
            });
        }
        let len = checked_len(range.len(), dim, "subdivided polygon")?;
        let mut q = vec![0.0; len];
        for (o, &i) in q.chunks_exact_mut(dim).zip(&range) {
            for &(k, a) in &taps {
                if (i - k) % 2 != 0 {
                    continue;
                }
                let j = ((i - k) / 2).rem_euclid(n as isize) as usize;
                for (x, y) in o.iter_mut().zip(&p[j * dim..(j + 1) * dim]) {
                    *x += a * y;
                }
            }
        }
        Ok(q)
    }
}

fn check_degree(d: usize) -> Result<()> {
    if d == 0 || d > MAX_DEGREE {
        return Err(Error::InvalidDegree { degree: d });
    }
    Ok(())
}

fn check_polygon(points: &[f64], dim: usize, levels: usize) -> Result<usize> {
    if dim == 0 || dim > MAX_DIMENSION {
        return Err(Error::InvalidDimension { dimension: dim });
    }
    if points.len() % dim != 0 {
        return Err(Error::CountMismatch {
            what: "point coordinates",
            expected: points.len().next_multiple_of(dim),
            found: points.len(),
        });
    }
    if let Some((index, &value)) = points.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFinite {
            kind: crate::error::InputKind::Point,
            index,
            value,
        });
    }
    if levels > MAX_SUBDIVISION_LEVELS {
        return Err(Error::TooManyLevels {
            levels,
            max: MAX_SUBDIVISION_LEVELS,
        });
    }
    let n = points.len() / dim;
    // The output roughly doubles per level; refuse before allocating.
    let grown = n.checked_shl(levels as u32).filter(|&g| g >> levels == n);
    if grown.is_none_or(|g| g > MAX_SUBDIVISION_POINTS) {
        return Err(Error::SizeOverflow {
            what: "subdivided polygon",
        });
    }
    Ok(n)
}

/// `levels` steps of the scheme with `mask` on the polygon `points` (`dim` coordinates per
/// point). Errors: bad dimension, non-finite coordinates, more than
/// [`MAX_SUBDIVISION_LEVELS`] levels or more than [`MAX_SUBDIVISION_POINTS`] output points,
/// an open polygon too short for the mask.
pub fn subdivide(
    points: &[f64],
    dim: usize,
    mask: &Mask,
    levels: usize,
    closed: bool,
) -> Result<Vec<f64>> {
    check_polygon(points, dim, levels)?;
    let mut p = points.to_vec();
    for _ in 0..levels {
        p = mask.step(&p, dim, closed)?;
    }
    Ok(p)
}

/// Lane–Riesenfeld refinement of degree `d` by its definition: double every point, then
/// average neighbours `d` times (Lane & Riesenfeld 1980). `levels` steps; open polygons lose
/// `d` points per step (`2n - d`), closed ones wrap (`2n`). Chaikin is `d = 2`.
pub fn lane_riesenfeld(
    points: &[f64],
    dim: usize,
    degree: usize,
    levels: usize,
    closed: bool,
) -> Result<Vec<f64>> {
    check_degree(degree)?;
    let mut n = check_polygon(points, dim, levels)?;
    if !closed && n < degree + 1 {
        return Err(Error::TooFewControlPoints {
            needed: degree + 1,
            found: n,
        });
    }
    if closed && n < 2 {
        return Err(Error::TooFewControlPoints {
            needed: 2,
            found: n,
        });
    }
    let mut p = points.to_vec();
    for _ in 0..levels {
        let mut q: Vec<f64> = p
            .chunks_exact(dim)
            .flat_map(|x| x.iter().chain(x.iter()).copied())
            .collect();
        let mut len = 2 * n;
        for _ in 0..degree {
            let count = if closed { len } else { len - 1 };
            let mut r = vec![0.0; count * dim];
            for i in 0..count {
                let j = (i + 1) % len;
                for c in 0..dim {
                    r[i * dim + c] = 0.5 * (q[i * dim + c] + q[j * dim + c]);
                }
            }
            q = r;
            len = count;
        }
        p = q;
        n = len;
    }
    Ok(p)
}

/// Chaikin corner cutting (`levels` steps): each edge `(P_i, P_{i+1})` gives
/// `3/4 P_i + 1/4 P_{i+1}` and `1/4 P_i + 3/4 P_{i+1}`. The limit is the uniform quadratic
/// B-spline of the polygon.
pub fn chaikin(points: &[f64], dim: usize, levels: usize, closed: bool) -> Result<Vec<f64>> {
    lane_riesenfeld(points, dim, 2, levels, closed)
}

/// The interpolating 4-point scheme (Dyn, Levin & Gregory 1987) with tension `w` (1/16 for
/// the classical scheme, which reproduces cubics): old points stay, and the new point of the
/// edge `(P_i, P_{i+1})` is `(1/2 + w)(P_i + P_{i+1}) - w (P_{i-1} + P_{i+2})`. On an open
/// polygon the missing neighbours of the end edges are the linear extrapolations
/// `P_{-1} = 2 P_0 - P_1` and `P_n = 2 P_{n-1} - P_{n-2}`, so ends are interpolated and lines
/// are reproduced there. `n` points give `2n - 1` (open) or `2n` (closed).
pub fn four_point(
    points: &[f64],
    dim: usize,
    levels: usize,
    w: f64,
    closed: bool,
) -> Result<Vec<f64>> {
    if !w.is_finite() {
        return Err(Error::InvalidArgument(format!(
            "tension {w:?} is not finite"
        )));
    }
    let mut n = check_polygon(points, dim, levels)?;
    let needed = if closed { 3 } else { 2 };
    if n < needed {
        return Err(Error::TooFewControlPoints { needed, found: n });
    }
    let mut p = points.to_vec();
    for _ in 0..levels {
        let get = |p: &[f64], i: isize, c: usize| -> f64 {
            let nn = n as isize;
            if closed {
                p[(i.rem_euclid(nn) as usize) * dim + c]
            } else if i < 0 {
                2.0 * p[c] - p[dim + c]
            } else if i >= nn {
                2.0 * p[(n - 1) * dim + c] - p[(n - 2) * dim + c]
            } else {
                p[i as usize * dim + c]
            }
        };
        let edges = if closed { n } else { n - 1 };
        let out = edges + n;
        let mut q = vec![0.0; out * dim];
        for i in 0..n {
            q[2 * i * dim..(2 * i + 1) * dim].copy_from_slice(&p[i * dim..(i + 1) * dim]);
            if i < edges {
                let ii = i as isize;
                for c in 0..dim {
                    q[(2 * i + 1) * dim + c] = (0.5 + w) * (get(&p, ii, c) + get(&p, ii + 1, c))
                        - w * (get(&p, ii - 1, c) + get(&p, ii + 2, c));
                }
            }
        }
        p = q;
        n = out;
    }
    Ok(p)
}

/// The limit curve of Lane–Riesenfeld subdivision of degree `d` as a B-spline: for an open
/// polygon of `n` points, the uniform B-spline with knots `0, 1, …, n + d` (domain `[d, n]`);
/// for a closed one, the periodic B-spline written with the first `d` points repeated at the
/// end (knots `0 … n + 2d`, domain `[d, n + d]`). After `L` levels the refined polygon is the
/// control polygon of the same curve with knot spacing `2^-L` starting at `d (1 - 2^-L)`.
pub fn lane_riesenfeld_limit(
    points: &[f64],
    dim: usize,
    degree: usize,
    closed: bool,
) -> Result<NurbsCurve> {
    check_degree(degree)?;
    check_polygon(points, dim, 0)?;
    let mut pts = points.to_vec();
    if closed {
        let n = points.len() / dim;
        for i in 0..degree {
            let j = i % n.max(1);
            pts.extend_from_slice(&points[j * dim..(j + 1) * dim]);
        }
    }
    let count = pts.len() / dim;
    let knots: Vec<f64> = (0..=count + degree).map(|i| i as f64).collect();
    NurbsCurve::try_bspline(dim, degree, &knots, &pts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polygon() -> Vec<f64> {
        vec![0., 0., 1., 2., 3., 2.5, 4., 0., 6., 1., 7., 3.]
    }

    /// Chaikin by its definition equals the mask form, open and closed.
    #[test]
    fn chaikin_matches_its_mask() {
        for closed in [false, true] {
            let a = chaikin(&polygon(), 2, 3, closed).unwrap();
            let b = subdivide(&polygon(), 2, &Mask::chaikin(), 3, closed).unwrap();
            assert_eq!(a.len(), b.len());
            for (x, y) in a.iter().zip(&b) {
                assert!((x - y).abs() <= 1e-14);
            }
        }
        // Counts: open 2n - 2 per level, closed 2n.
        assert_eq!(chaikin(&polygon(), 2, 1, false).unwrap().len() / 2, 10);
        assert_eq!(chaikin(&polygon(), 2, 1, true).unwrap().len() / 2, 12);
    }

    /// Lane–Riesenfeld by split-and-average equals its binomial mask for several degrees.
    #[test]
    fn lane_riesenfeld_matches_its_mask() {
        for d in 1..=5 {
            for closed in [false, true] {
                let a = lane_riesenfeld(&polygon(), 2, d, 2, closed).unwrap();
                let b = subdivide(&polygon(), 2, &Mask::lane_riesenfeld(d).unwrap(), 2, closed)
                    .unwrap();
                assert_eq!(a.len(), b.len(), "d={d} closed={closed}");
                for (x, y) in a.iter().zip(&b) {
                    assert!((x - y).abs() <= 1e-13);
                }
            }
        }
    }

    /// The refined polygon after L levels is the control polygon of the limit B-spline with
    /// knot spacing 2^-L (the limit is the uniform B-spline of degree d).
    #[test]
    fn lane_riesenfeld_limits_are_b_splines() {
        for d in 1..=5 {
            for closed in [false, true] {
                let limit = lane_riesenfeld_limit(&polygon(), 2, d, closed).unwrap();
                for levels in 1..=4 {
                    let mut q = lane_riesenfeld(&polygon(), 2, d, levels, closed).unwrap();
                    if closed {
                        let head = q[..2 * d].to_vec();
                        q.extend(head);
                    }
                    let h = 0.5f64.powi(levels as i32);
                    let count = q.len() / 2;
                    let knots: Vec<f64> = (0..=count + d)
                        .map(|i| d as f64 * (1.0 - h) + i as f64 * h)
                        .collect();
                    let c = NurbsCurve::try_bspline(2, d, &knots, &q).unwrap();
                    assert_eq!(c.domain(), limit.domain());
                    let (a, b) = limit.domain();
                    for i in 0..=200 {
                        let t = a + (b - a) * i as f64 / 200.0;
                        let (p, r) = (limit.evaluate(t).unwrap(), c.evaluate(t).unwrap());
                        assert!(
                            (p[0] - r[0]).abs() + (p[1] - r[1]).abs() <= 1e-12,
                            "d={d} L={levels} closed={closed}"
                        );
                    }
                }
            }
        }
    }

    /// The 4-point scheme interpolates, equals its mask on closed polygons, and with w = 1/16
    /// reproduces cubic polynomials sampled at uniform parameters.
    #[test]
    fn four_point_properties() {
        let p = polygon();
        let q = four_point(&p, 2, 1, 1.0 / 16.0, true).unwrap();
        for i in 0..6 {
            assert_eq!(&q[4 * i..4 * i + 2], &p[2 * i..2 * i + 2]);
        }
        let m = subdivide(&p, 2, &Mask::four_point(1.0 / 16.0).unwrap(), 2, true).unwrap();
        let d = four_point(&p, 2, 2, 1.0 / 16.0, true).unwrap();
        // The mask form starts at a different output; compare as cyclic sequences.
        let nq = d.len() / 2;
        let shift = (0..nq).find(|&s| {
            (0..nq).all(|i| {
                let j = (i + s) % nq;
                (m[2 * i] - d[2 * j]).abs() + (m[2 * i + 1] - d[2 * j + 1]).abs() <= 1e-13
            })
        });
        assert!(shift.is_some());
        let f = |x: f64| 0.5 * x * x * x - 2.0 * x * x + x - 3.0;
        let ys: Vec<f64> = (0..8).map(|i| f(i as f64)).collect();
        let r = four_point(&ys, 1, 1, 1.0 / 16.0, false).unwrap();
        // Interior new points (not the two end edges, which use extrapolated neighbours).
        for i in 1..6 {
            assert!((r[2 * i + 1] - f(i as f64 + 0.5)).abs() <= 1e-12);
        }
    }

    /// On an open polygon the 4-point mask (whose even and odd sub-masks have different
    /// supports) keeps every output with all taps on points: the stretch of the explicit
    /// scheme's output that does not use the extrapolated end neighbours.
    #[test]
    fn open_four_point_mask_keeps_the_interior() {
        let p = polygon();
        let m = subdivide(&p, 2, &Mask::four_point(1.0 / 16.0).unwrap(), 1, false).unwrap();
        let d = four_point(&p, 2, 1, 1.0 / 16.0, false).unwrap();
        // Vertices 1..=4 and the edges between them: 7 points, starting at output 2.
        assert_eq!(m.len(), 14);
        for (x, y) in m.iter().zip(&d[4..]) {
            assert!((x - y).abs() <= 1e-14);
        }
    }

    #[test]
    fn bad_input() {
        let p = polygon();
        assert!(Mask::new(vec![0.5, 0.5]).is_err());
        assert!(Mask::new(vec![]).is_err());
        assert!(matches!(
            chaikin(&p, 2, 31, false),
            Err(Error::TooManyLevels { levels: 31, .. })
        ));
        assert!(matches!(
            chaikin(&p, 2, 25, false),
            Err(Error::SizeOverflow { .. })
        ));
        assert!(matches!(
            lane_riesenfeld(&p[..4], 2, 3, 1, false),
            Err(Error::TooFewControlPoints { .. })
        ));
        assert!(matches!(
            chaikin(&[0., f64::NAN], 1, 1, false),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            four_point(&p[..4], 2, 1, 1.0 / 16.0, true),
            Err(Error::TooFewControlPoints { .. })
        ));
        assert!(matches!(
            chaikin(&p[..3], 2, 1, false),
            Err(Error::CountMismatch { .. })
        ));
    }
}
