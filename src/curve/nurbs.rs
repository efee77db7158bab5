//! B-spline and NURBS curves of degree `1..=25` in dimensions `1..=4`.
//!
//! Rational curves are stored homogeneously: control point `P_i` with weight `w_i` is kept as
//! `(w_i P_i, w_i)`, so evaluation is one de Boor / basis-function sum in `dim + 1` coordinates
//! followed by one division (The NURBS Book §4.2). A polynomial B-spline is the same object with
//! all weights 1 and no weights reported.
//!
//! **Evaluation.** Points come from de Boor's algorithm: for degrees up to 5 each span's Bezier
//! form is computed once from the de Boor blossom ([`super::segments`]) and evaluated with
//! the Bernstein triangle, above that the de Boor triangle runs per point ([`super::blossom`]).
//! Derivatives use the basis-function derivatives (The NURBS Book A2.3, A3.2, A4.2).
//!
//! **Derivative convention.** At an interior knot where a derivative is discontinuous the
//! right-hand derivative is returned; at the domain end the left-hand one (see
//! [`KnotVector::find_span`]). Parameters outside the domain, and NaN, are errors, never clamped.

use super::blossom::de_boor;
use super::segments::{
    homogeneous_rows, BezierSegments, DerivativeSegments, Powers, SEGMENT_MAX_DEGREE,
};
use crate::basis::bspline::ders_basis_funs;
use std::sync::OnceLock;

use crate::basis::KnotVector;
use crate::error::{Error, InputKind, Result};
use crate::limits::{checked_len, MAX_CONTROL_POINTS, MAX_DERIVATIVE_ORDER, MAX_DIMENSION};
use crate::math::{DVec2, DVec3};

/// Largest ratio between the weights of a rational curve for which speed and curvature use
/// the cached homogeneous derivative table (see `NurbsCurve::moderate_weights`).
const FAST_DERIVATIVE_WEIGHT_RATIO: f64 = 100.0;

/// Number of parameters above which [`NurbsCurve::evaluate_many_into`] splits the work across
/// threads (below it the scheduling overhead outweighs the gain).
pub const PARALLEL_THRESHOLD: usize = 16 * 1024;

/// A B-spline or NURBS curve. Immutable once built, so it can be shared between threads.
#[derive(Debug, Clone)]
pub struct NurbsCurve {
    dim: usize,
    knots: KnotVector,
    /// Homogeneous control points, stride `dim + 1`: `(w x_1, …, w x_dim, w)`.
    hpoints: Vec<f64>,
    rational: bool,
    /// Cached Bezier form of every span for degrees up to [`SEGMENT_MAX_DEGREE`], built on
    /// the first evaluation (so chains of operations do not pay for tables they never use).
    segments: OnceLock<Option<BezierSegments>>,
    /// Cached Bezier form of the first two derivatives, built on the first derivative query
    /// that uses it (speed, curvature), same degrees as `segments`.
    dsegments: OnceLock<Option<DerivativeSegments>>,
    /// Whether every point is provably finite (see [`points_provably_finite`]); if not,
    /// evaluation checks its results before writing them.
    finite_points: bool,
}

/// Curves are equal when their definitions are (dimension, knots, homogeneous points and
/// whether weights were given); caches do not take part.
impl PartialEq for NurbsCurve {
    fn eq(&self, other: &Self) -> bool {
        self.dim == other.dim
            && self.rational == other.rational
            && self.knots == other.knots
            && self.hpoints == other.hpoints
    }
}

/// Fails with [`Error::ResultNotFinite`] at the first non-finite value (`offset` is added to
/// the reported index).
fn check_finite(values: &[f64], offset: usize) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(Error::ResultNotFinite {
            what: "point coordinate",
            index: offset + i,
        }),
        None => Ok(()),
    }
}

/// A point is a convex combination of the control points computed as `h(t) / w(t)`, with
/// `h(t)` a convex combination of the homogeneous points. It stays finite when the
/// homogeneous values (times the binomials, at most 10, of the Bezier table) are far from
/// overflow and the weights far from underflow: the largest of the `p + 1` Bernstein or
/// B-spline weights is at least `1 / (p + 1)`, so `w(t) >= w_min / 26`.
fn points_provably_finite(hpoints: &[f64], stride: usize) -> bool {
    // Every |coordinate| <= f64::MAX / 1024 and every weight >= 1e-300 (a weight that is not
    // positive, never expected, or NaN fails the test). Folds with `&` rather than early exits
    // or integer maxima: double comparisons that vectorise on the baseline x86-64 target.
    let small = hpoints
        .iter()
        .fold(true, |ok, v| ok & (v.abs() <= f64::MAX / 1024.0));
    let weights = hpoints
        .chunks_exact(stride)
        .fold(true, |ok, h| ok & (h[stride - 1] >= 1e-300));
    small && weights
}

/// Whether every value is finite (NaN and infinities compare false), as one vectorisable scan.
fn all_finite(values: &[f64]) -> bool {
    values.iter().fold(true, |ok, v| ok & (v.abs() <= f64::MAX))
}

impl NurbsCurve {
    /// Builds a curve from `dimension`, `degree`, `knots` (`n + degree + 1` values), `points`
    /// (`n * dimension` Euclidean coordinates, point-major) and optional `weights` (`n` values,
    /// all `> 0`).
    ///
    /// Validation order (the first failing rule is reported): dimension, degree, number of
    /// control points, knot count, knot values (finite, non-decreasing, multiplicities,
    /// non-empty domain), point coordinates finite, weights finite and positive.
    pub fn try_new(
        dimension: usize,
        degree: usize,
        knots: &[f64],
        points: &[f64],
        weights: Option<&[f64]>,
    ) -> Result<Self> {
        if dimension == 0 || dimension > MAX_DIMENSION {
            return Err(Error::InvalidDimension { dimension });
        }
        if degree == 0 || degree > crate::limits::MAX_DEGREE {
            return Err(Error::InvalidDegree { degree });
        }
        if points.len() % dimension != 0 {
            return Err(Error::CountMismatch {
                what: "point coordinates",
                expected: points.len().next_multiple_of(dimension),
                found: points.len(),
            });
        }
        let n = points.len() / dimension;
        if n > MAX_CONTROL_POINTS {
            return Err(Error::SizeOverflow {
                what: "control points",
            });
        }
        if n < degree + 1 {
            return Err(Error::TooFewControlPoints {
                needed: degree + 1,
                found: n,
            });
        }
        if let Some(w) = weights {
            if w.len() != n {
                return Err(Error::CountMismatch {
                    what: "weights",
                    expected: n,
                    found: w.len(),
                });
            }
        }
        if knots.len() != n + degree + 1 {
            return Err(Error::KnotCountMismatch {
                expected: n + degree + 1,
                found: knots.len(),
            });
        }
        // Copied only now that its length is known to be consistent with the points.
        let mut owned = Vec::new();
        owned
            .try_reserve_exact(knots.len())
            .map_err(|_| Error::AllocationFailed {
                bytes: knots.len().saturating_mul(8),
            })?;
        owned.extend_from_slice(knots);
        let knots = KnotVector::try_new(degree, owned)?;
        let hpoints = homogenize(points, weights, dimension)?;
        Self::from_parts(dimension, knots, hpoints, weights.is_some())
    }

    /// Assembles a curve from a validated knot vector and homogeneous points (stride
    /// `dim + 1`, weights positive and finite): the common end of the constructors and of every
    /// operation that derives one curve from another.
    pub(crate) fn from_parts(
        dim: usize,
        knots: KnotVector,
        hpoints: Vec<f64>,
        rational: bool,
    ) -> Result<Self> {
        let stride = dim + 1;
        debug_assert_eq!(hpoints.len(), knots.control_point_count() * stride);
        if !all_finite(&hpoints) {
            let index = hpoints.iter().position(|x| !x.is_finite()).unwrap_or(0);
            return Err(Error::ResultNotFinite {
                what: "homogeneous control point",
                index,
            });
        }
        let finite_points = points_provably_finite(&hpoints, stride);
        Ok(NurbsCurve {
            dim,
            knots,
            hpoints,
            rational,
            segments: OnceLock::new(),
            dsegments: OnceLock::new(),
            finite_points,
        })
    }

    /// A polynomial B-spline curve (all weights 1).
    pub fn try_bspline(
        dimension: usize,
        degree: usize,
        knots: &[f64],
        points: &[f64],
    ) -> Result<Self> {
        Self::try_new(dimension, degree, knots, points, None)
    }

    /// The Bezier table, built on first use. `None` above [`SEGMENT_MAX_DEGREE`], or when the
    /// table would not be finite (homogeneous values within a factor 10 of the double range)
    /// or could not be allocated: those curves evaluate by de Boor.
    pub(super) fn segments(&self) -> Option<&BezierSegments> {
        self.segments
            .get_or_init(|| {
                (self.degree() <= SEGMENT_MAX_DEGREE)
                    .then(|| {
                        BezierSegments::build(
                            &self.knots,
                            &self.hpoints,
                            self.dim + 1,
                            self.rational,
                        )
                        .ok()
                    })
                    .flatten()
                    .filter(BezierSegments::is_finite)
            })
            .as_ref()
    }

    /// Whether the weights lie within a factor [`FAST_DERIVATIVE_WEIGHT_RATIO`] of each other.
    /// The homogeneous derivative table forms `w A' - w' A`, which cancels where the weights
    /// vary steeply; beyond that ratio the quotient-rule path (A4.2, scaled per span) is the
    /// more accurate one (tests/frenet.rs, random curves: at ratios up to 1e6 the table lost
    /// 5e-11 of the natural scale |C''|/|C'|² where the quotient rule keeps 1e-15; at 1e2, 1e-14).
    fn moderate_weights(&self) -> bool {
        if !self.rational {
            return true;
        }
        let (lo, hi) = self.hpoints[self.dim..]
            .iter()
            .step_by(self.dim + 1)
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), &w| {
                (lo.min(w), hi.max(w))
            });
        hi <= FAST_DERIVATIVE_WEIGHT_RATIO * lo
    }

    /// The derivative table, built on first use; `None` as for [`NurbsCurve::segments`].
    pub(super) fn dsegments(&self) -> Option<&DerivativeSegments> {
        self.dsegments
            .get_or_init(|| {
                (self.degree() <= SEGMENT_MAX_DEGREE && self.moderate_weights())
                    .then(|| {
                        DerivativeSegments::build(&self.knots, &self.hpoints, self.dim + 1).ok()
                    })
                    .flatten()
                    .filter(DerivativeSegments::is_finite)
            })
            .as_ref()
    }

    /// Euclidean dimension of the control points.
    #[inline]
    pub fn dimension(&self) -> usize {
        self.dim
    }

    /// Polynomial degree.
    #[inline]
    pub fn degree(&self) -> usize {
        self.knots.degree()
    }

    /// The knot vector.
    #[inline]
    pub fn knots(&self) -> &KnotVector {
        &self.knots
    }

    /// Number of control points.
    #[inline]
    pub fn control_point_count(&self) -> usize {
        self.knots.control_point_count()
    }

    /// Whether weights were given (a NURBS rather than a polynomial B-spline).
    #[inline]
    pub fn is_rational(&self) -> bool {
        self.rational
    }

    /// The parametric domain `[u_p, u_n]`.
    #[inline]
    pub fn domain(&self) -> (f64, f64) {
        self.knots.domain()
    }

    /// Homogeneous control points, stride `dimension + 1`.
    #[inline]
    pub fn homogeneous_points(&self) -> &[f64] {
        &self.hpoints
    }

    /// Euclidean control points, `n * dimension` values.
    pub fn control_points(&self) -> Vec<f64> {
        let s = self.dim + 1;
        self.hpoints
            .chunks_exact(s)
            .flat_map(|h| h[..self.dim].iter().map(move |x| x / h[self.dim]))
            .collect()
    }

    /// The weights if the curve is rational.
    pub fn weights(&self) -> Option<Vec<f64>> {
        self.rational.then(|| {
            self.hpoints
                .chunks_exact(self.dim + 1)
                .map(|h| h[self.dim])
                .collect()
        })
    }

    /// The point at `t` into `out[..dimension]`.
    pub fn evaluate_into(&self, t: f64, out: &mut [f64]) -> Result<()> {
        self.knots.check_parameter(t)?;
        if out.len() < self.dim {
            return Err(Error::BufferTooSmall {
                needed: self.dim,
                provided: out.len(),
            });
        }
        let mut p = [0.0; MAX_DIMENSION];
        self.eval_unchecked(t, &mut p[..self.dim]);
        if !self.finite_points {
            check_finite(&p[..self.dim], 0)?;
        }
        out[..self.dim].copy_from_slice(&p[..self.dim]);
        Ok(())
    }

    /// The point at `t`.
    pub fn evaluate(&self, t: f64) -> Result<Vec<f64>> {
        let mut out = vec![0.0; self.dim];
        self.evaluate_into(t, &mut out)?;
        Ok(out)
    }

    /// Points at every parameter of `ts` into `out` (point-major, `ts.len() * dimension`
    /// values). All parameters are checked before anything is written, so on error `out` is
    /// untouched. Runs in parallel above [`PARALLEL_THRESHOLD`] parameters with the `parallel`
    /// feature.
    pub fn evaluate_many_into(&self, ts: &[f64], out: &mut [f64]) -> Result<()> {
        let needed = checked_len(ts.len(), self.dim, "evaluation output")?;
        if out.len() < needed {
            return Err(Error::BufferTooSmall {
                needed,
                provided: out.len(),
            });
        }
        if let Some(&t) = ts.iter().find(|&&t| !self.knots.contains(t)) {
            self.knots.check_parameter(t)?;
        }
        let out = &mut out[..needed];
        if !self.finite_points {
            // Curves near the limits of the double range: a first pass without writing, so
            // that a non-finite result is reported with `out` untouched.
            let mut scratch = [0.0; 1024];
            let per = scratch.len() / self.dim;
            for (c, tc) in ts.chunks(per).enumerate() {
                let sc = &mut scratch[..tc.len() * self.dim];
                self.eval_batch(tc, sc);
                check_finite(sc, c * per * self.dim)?;
            }
        }
        #[cfg(feature = "parallel")]
        if ts.len() >= PARALLEL_THRESHOLD {
            use rayon::prelude::*;
            const CHUNK: usize = 4096;
            ts.par_chunks(CHUNK)
                .zip(out.par_chunks_mut(CHUNK * self.dim))
                .for_each(|(tc, oc)| self.eval_batch(tc, oc));
            return Ok(());
        }
        self.eval_batch(ts, out);
        Ok(())
    }

    fn eval_batch(&self, ts: &[f64], out: &mut [f64]) {
        match self.dim {
            1 => self.eval_batch_s::<2>(ts, out),
            2 => self.eval_batch_s::<3>(ts, out),
            3 => self.eval_batch_s::<4>(ts, out),
            _ => self.eval_batch_s::<5>(ts, out),
        }
    }

    /// Chooses the kernel once per batch: the stride `S = dim + 1` and, for the Bezier-table
    /// path, the degree (as `P1 = p + 1`) become compile-time constants so every loop unrolls.
    fn eval_batch_s<const S: usize>(&self, ts: &[f64], out: &mut [f64]) {
        let Some(seg) = self.segments() else {
            for (t, o) in ts.iter().zip(out.chunks_exact_mut(S - 1)) {
                let span = self.knots.find_span(*t);
                let mut h = [0.0; S];
                de_boor(
                    self.knots.as_slice(),
                    &self.hpoints,
                    S,
                    span,
                    self.degree(),
                    *t,
                    &mut h,
                );
                self.project(&h, o);
            }
            return;
        };
        macro_rules! run {
            ($p1:literal) => {
                for (t, o) in ts.iter().zip(out.chunks_exact_mut(S - 1)) {
                    let j = self.knots.find_interval(*t);
                    self.project(&seg.eval::<S, $p1>(j, *t), o);
                }
            };
        }
        match self.degree() {
            1 => run!(2),
            2 => run!(3),
            3 => run!(4),
            4 => run!(5),
            _ => run!(6),
        }
    }

    /// Evaluation for a parameter already known to be in the domain (same kernel as batches,
    /// so single and batch results agree bit for bit).
    #[inline]
    fn eval_unchecked(&self, t: f64, out: &mut [f64]) {
        self.eval_batch(std::slice::from_ref(&t), out);
    }

    /// Homogeneous to Euclidean: divide by the weight (skipped for polynomial curves, whose
    /// weight sum is exactly 1 only up to rounding).
    #[inline(always)]
    fn project<const S: usize>(&self, h: &[f64; S], out: &mut [f64]) {
        let out = &mut out[..S - 1];
        if self.rational {
            let inv = 1.0 / h[S - 1];
            for c in 0..S - 1 {
                out[c] = h[c] * inv;
            }
        } else {
            out.copy_from_slice(&h[..S - 1]);
        }
    }

    /// `C` and its first `D - 1` derivatives (`D` = 2 or 3) at `t` as 3D vectors (padded
    /// with zeros), through the cached Bezier table: no allocation, no basis functions. `j` is
    /// the interval of `t` if the caller knows it. `None` where the table is absent (degree
    /// above 5, dimension 4) or a value is not finite; callers then use
    /// [`NurbsCurve::derivatives_into`], which scales huge weights and reports overflow.
    /// `t` must lie in the domain.
    pub(crate) fn ders_fast<const D: usize>(&self, j: Option<usize>, t: f64) -> Option<[DVec3; D]> {
        let h = self.hders_fast::<D>(j, t)?;
        let mut out = [DVec3::ZERO; D];
        if !self.rational {
            for (o, (a, _)) in out.iter_mut().zip(&h) {
                *o = *a;
            }
            return Some(out);
        }
        // Quotient rule (The NURBS Book eq. 4.8): C^(k) = (A^(k) - Σ binom(k, i) w^(i) C^(k-i)) / w.
        let inv = 1.0 / h[0].1;
        out[0] = h[0].0 * inv;
        if D > 1 {
            out[1] = (h[1].0 - out[0] * h[1].1) * inv;
        }
        if D > 2 {
            out[2] = (h[2].0 - out[1] * (2.0 * h[1].1) - out[0] * h[2].1) * inv;
        }
        out.iter().all(|v| v.is_finite()).then_some(out)
    }

    /// Speeds `|C'(t)|` at `N` parameters of interval `j` given by their local coordinates
    /// `(s, 1 - s)` in the interval (each in `[0, 1]`, the second computed on its own so that
    /// it keeps its relative precision near the interval's end), through the Bezier table,
    /// with one dispatch on dimension and degree for all of them (the quadrature's inner
    /// loop). Local coordinates rather than parameters: a parameter far from 0 carries a
    /// rounding of `ulp(t)`, which on a short piece of an interval is a large part of its
    /// width. `None` as for [`NurbsCurve::ders_fast`], or if a speed is not finite.
    pub(crate) fn speeds_fast<const N: usize>(
        &self,
        j: usize,
        local: &[(f64, f64); N],
    ) -> Option<[f64; N]> {
        let seg = self.segments()?;
        let dseg = self.dsegments()?;
        let out = match self.dim {
            1 => self.speeds_fast_s::<2, N>(seg, dseg, j, local),
            2 => self.speeds_fast_s::<3, N>(seg, dseg, j, local),
            3 => self.speeds_fast_s::<4, N>(seg, dseg, j, local),
            _ => return None,
        };
        out.iter().all(|v| v.is_finite()).then_some(out)
    }

    #[inline(always)]
    fn speeds_fast_s<const S: usize, const N: usize>(
        &self,
        seg: &BezierSegments,
        dseg: &DerivativeSegments,
        j: usize,
        local: &[(f64, f64); N],
    ) -> [f64; N] {
        macro_rules! run {
            ($p1:literal) => {{
                let mut out = [0.0; N];
                for (o, &(x, x1)) in out.iter_mut().zip(local) {
                    let pw = Powers::<$p1>::local(x, x1);
                    let d = dseg.eval_at::<S, $p1, 2>(j, &pw)[1];
                    let mut ss = 0.0;
                    if self.rational {
                        // Quotient rule as in `ders_fast`: C' = (A' - C w') / w.
                        let h = seg.eval_lanes_rational::<S, $p1, 1>(j, &pw).map(|[x]| x);
                        let inv = 1.0 / h[S - 1];
                        for c in 0..S - 1 {
                            let v = (d[c] - h[c] * inv * d[S - 1]) * inv;
                            ss += v * v;
                        }
                    } else {
                        for x in &d[..S - 1] {
                            ss += x * x;
                        }
                    }
                    *o = ss.sqrt();
                }
                out
            }};
        }
        match self.degree() {
            1 => run!(2),
            2 => run!(3),
            3 => run!(4),
            4 => run!(5),
            _ => run!(6),
        }
    }

    /// The homogeneous derivatives `(A^(k), w^(k))`, `k < D`, at `t` through the Bezier table
    /// (3D parts padded with zeros; `w = 1`, `w' = w'' = 0` for polynomial curves). `None` as
    /// for [`NurbsCurve::ders_fast`].
    pub(crate) fn hders_fast<const D: usize>(
        &self,
        j: Option<usize>,
        t: f64,
    ) -> Option<[(DVec3, f64); D]> {
        debug_assert!(self.knots.contains(t));
        let seg = self.segments()?;
        let dseg = self.dsegments()?;
        let j = j.unwrap_or_else(|| self.knots.find_interval(t));
        let out = match self.dim {
            1 => self.hders_fast_s::<2, D>(seg, dseg, j, t),
            2 => self.hders_fast_s::<3, D>(seg, dseg, j, t),
            3 => self.hders_fast_s::<4, D>(seg, dseg, j, t),
            _ => return None,
        };
        out.iter()
            .all(|(a, w)| a.is_finite() && w.is_finite())
            .then_some(out)
    }

    #[inline(always)]
    fn hders_fast_s<const S: usize, const D: usize>(
        &self,
        seg: &BezierSegments,
        dseg: &DerivativeSegments,
        j: usize,
        t: f64,
    ) -> [(DVec3, f64); D] {
        macro_rules! rows {
            ($p1:literal) => {{
                let pw = seg.powers::<$p1>(j, t);
                homogeneous_rows::<S, $p1, D, 1>(seg, dseg, j, &pw).map(|r| r.map(|[x]| x))
            }};
        }
        let h: [[f64; S]; D] = match self.degree() {
            1 => rows!(2),
            2 => rows!(3),
            3 => rows!(4),
            4 => rows!(5),
            _ => rows!(6),
        };
        let mut out = [(DVec3::ZERO, 0.0); D];
        for (o, row) in out.iter_mut().zip(&h) {
            let mut a = [0.0; 3];
            a[..S - 1].copy_from_slice(&row[..S - 1]);
            // Polynomial curves store weight 1; its derivatives are 0 up to rounding of the
            // table, and exactly 0 here.
            *o = (DVec3::from_array(a), row[S - 1]);
        }
        if !self.rational {
            out[0].1 = 1.0;
            for o in out.iter_mut().skip(1) {
                o.1 = 0.0;
            }
        }
        out
    }

    /// Derivatives `C, C', …, C^(order)` at `t` into `out` (`(order + 1) * dimension` values,
    /// derivative-major). Rational curves use the quotient rule on the homogeneous derivatives,
    /// `C^(k) = (A^(k) - Σ_{i=1..k} binom(k, i) w^(i) C^(k-i)) / w` (The NURBS Book A4.2).
    pub fn derivatives_into(&self, t: f64, order: usize, out: &mut [f64]) -> Result<()> {
        if order > MAX_DERIVATIVE_ORDER {
            return Err(Error::InvalidArgument(format!(
                "derivative order {order} above the supported maximum {MAX_DERIVATIVE_ORDER}"
            )));
        }
        self.knots.check_parameter(t)?;
        let needed = (order + 1) * self.dim;
        if out.len() < needed {
            return Err(Error::BufferTooSmall {
                needed,
                provided: out.len(),
            });
        }
        let span = self.knots.find_span(t);
        self.derivatives_on(
            self.knots.as_slice(),
            span,
            span,
            t,
            order,
            &mut out[..needed],
        )
    }

    /// [`NurbsCurve::derivatives_into`] on span `span` (a knot index) at `t`, with the basis
    /// functions taken on `knots` at its own index `at` (the curve's knots, or a window of
    /// them shifted to the span's start, whose parameter then carries the rounding of a
    /// local coordinate instead of `ulp(t)`). `out` holds `(order + 1) * dimension` values.
    pub(crate) fn derivatives_on(
        &self,
        knots: &[f64],
        at: usize,
        span: usize,
        t: f64,
        order: usize,
        out: &mut [f64],
    ) -> Result<()> {
        let p = self.degree();
        let s = self.dim + 1;
        let kb = order.min(p);
        let mut nders = vec![0.0; (kb + 1) * (p + 1)];
        ders_basis_funs(knots, at, t, p, kb, &mut nders);
        let local = &self.hpoints[(span - p) * s..(span + 1) * s];
        // A rational curve is unchanged when all homogeneous points are scaled alike; scaling
        // the span's points so that its largest weight is 1 keeps A^(k) and w^(k) from
        // overflowing when weights are huge.
        let scale = if self.rational {
            1.0 / local.chunks_exact(s).map(|h| h[s - 1]).fold(0.0, f64::max)
        } else {
            1.0
        };
        // Homogeneous derivatives A^(k) (with w^(k) last); zero above the degree.
        let mut hd = vec![0.0; (order + 1) * s];
        for k in 0..=kb {
            let row = &mut hd[k * s..(k + 1) * s];
            for (j, h) in local.chunks_exact(s).enumerate() {
                let nk = nders[k * (p + 1) + j] * scale;
                for c in 0..s {
                    row[c] += nk * h[c];
                }
            }
        }
        project_derivatives(&hd, self.dim, self.rational, order, out)
    }

    /// A 3D curve from glam points (`weights`: `None` for a polynomial B-spline).
    pub fn try_from_points3(
        degree: usize,
        knots: &[f64],
        points: &[DVec3],
        weights: Option<&[f64]>,
    ) -> Result<Self> {
        let flat: Vec<f64> = points.iter().flat_map(|p| p.to_array()).collect();
        Self::try_new(3, degree, knots, &flat, weights)
    }

    /// A 2D curve from glam points (`weights`: `None` for a polynomial B-spline).
    pub fn try_from_points2(
        degree: usize,
        knots: &[f64],
        points: &[DVec2],
        weights: Option<&[f64]>,
    ) -> Result<Self> {
        let flat: Vec<f64> = points.iter().flat_map(|p| p.to_array()).collect();
        Self::try_new(2, degree, knots, &flat, weights)
    }

    /// The point at `t` of a 3D curve as a `DVec3`; 1D and 2D curves are padded with zeros,
    /// a 4D curve is an [`Error::InvalidDimension`].
    pub fn point3(&self, t: f64) -> Result<DVec3> {
        if self.dim > 3 {
            return Err(Error::InvalidDimension {
                dimension: self.dim,
            });
        }
        let mut p = [0.0; 3];
        self.evaluate_into(t, &mut p[..self.dim])?;
        Ok(DVec3::from_array(p))
    }

    /// Derivatives `C, C', …, C^(order)` at `t`, derivative-major.
    pub fn derivatives(&self, t: f64, order: usize) -> Result<Vec<f64>> {
        let mut out = vec![0.0; (order.min(MAX_DERIVATIVE_ORDER) + 1) * self.dim];
        self.derivatives_into(t, order, &mut out)?;
        Ok(out)
    }
}

/// Validated homogeneous control points `(w x_1, …, w x_dim, w)` from Cartesian `points`
/// (`dim` each) and optional `weights` (one per point, lengths already checked): finite
/// coordinates, finite positive weights, and no homogeneous coordinate overflowing (which can
/// happen with finite inputs).
pub(crate) fn homogenize(points: &[f64], weights: Option<&[f64]>, dim: usize) -> Result<Vec<f64>> {
    if let Some((index, &value)) = points.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(Error::NonFinite {
            kind: InputKind::Point,
            index,
            value,
        });
    }
    if let Some(w) = weights {
        if let Some((index, &value)) = w.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(Error::NonFinite {
                kind: InputKind::Weight,
                index,
                value,
            });
        }
        if let Some((index, &value)) = w.iter().enumerate().find(|(_, &x)| x <= 0.0) {
            return Err(Error::InvalidWeight { index, value });
        }
    }
    let n = points.len() / dim;
    let stride = dim + 1;
    let mut hpoints = crate::limits::try_zeroed(checked_len(n, stride, "control points")?)?;
    for i in 0..n {
        let w = weights.map_or(1.0, |w| w[i]);
        let src = &points[i * dim..(i + 1) * dim];
        let dst = &mut hpoints[i * stride..(i + 1) * stride];
        for (d, s) in dst.iter_mut().zip(src) {
            *d = s * w;
        }
        dst[dim] = w;
    }
    if let Some(index) = hpoints.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            kind: InputKind::Point,
            index: (index / stride) * dim + (index % stride).min(dim - 1),
            value: hpoints[index],
        });
    }
    Ok(hpoints)
}

/// Cartesian derivatives `C, C', …, C^(order)` (derivative-major, `dim` each) from the
/// homogeneous ones `A^(k)` (stride `dim + 1`, weight last) by the quotient rule of The NURBS
/// Book A4.2: `C^(k) = (A^(k) − Σ_{i=1..k} binom(k, i) w^(i) C^(k−i)) / w`. Written to `out`
/// only if every value is finite: extreme but valid input (knot spacings near 1e-300, say)
/// can make a derivative exceed the double range, which is reported, never returned as inf.
pub(crate) fn project_derivatives(
    hd: &[f64],
    dim: usize,
    rational: bool,
    order: usize,
    out: &mut [f64],
) -> Result<()> {
    let (d, s) = (dim, dim + 1);
    let mut res = vec![0.0; (order + 1) * d];
    if !rational {
        for k in 0..=order {
            res[k * d..(k + 1) * d].copy_from_slice(&hd[k * s..k * s + d]);
        }
    } else {
        let w0 = hd[d];
        let mut binom = vec![0.0f64; order + 1];
        for k in 0..=order {
            // binom holds row k of Pascal's triangle.
            binom[k] = 1.0;
            for i in (1..k).rev() {
                binom[i] += binom[i - 1];
            }
            for c in 0..d {
                let mut v = hd[k * s + c];
                for i in 1..=k {
                    v -= binom[i] * hd[i * s + d] * res[(k - i) * d + c];
                }
                res[k * d + c] = v / w0;
            }
        }
    }
    if let Some(index) = res.iter().position(|v| !v.is_finite()) {
        return Err(Error::ResultNotFinite {
            what: "derivative",
            index,
        });
    }
    out[..res.len()].copy_from_slice(&res);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// Unit circle as 9-point rational quadratic (The NURBS Book Ex. 7.1).
    fn circle() -> NurbsCurve {
        let r = std::f64::consts::FRAC_1_SQRT_2;
        let pts = [
            1., 0., 1., 1., 0., 1., -1., 1., -1., 0., -1., -1., 0., -1., 1., -1., 1., 0.,
        ];
        let w = [1., r, 1., r, 1., r, 1., r, 1.];
        let k = vec![0., 0., 0., 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1., 1., 1.];
        NurbsCurve::try_new(2, 2, &k, &pts, Some(&w)).unwrap()
    }

    #[test]
    fn circle_is_exact() {
        let c = circle();
        for i in 0..=1000 {
            let t = i as f64 / 1000.0;
            let p = c.evaluate(t).unwrap();
            let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
            assert!((r - 1.0).abs() <= 1e-15 * 4.0, "t={t} r={r}");
        }
    }

    /// Rational derivatives against central differences on the circle; the tangent is
    /// perpendicular to the radius.
    #[test]
    fn rational_derivatives_match_differences() {
        let c = circle();
        let h = 1e-5;
        for &t in &[0.1, 0.3, 0.6, 0.9] {
            let d = c.derivatives(t, 3).unwrap();
            let dp = c.derivatives(t + h, 2).unwrap();
            let dm = c.derivatives(t - h, 2).unwrap();
            for k in 0..2 {
                for x in 0..2 {
                    let fd = (dp[k * 2 + x] - dm[k * 2 + x]) / (2.0 * h);
                    let scale = 1.0 + d[(k + 1) * 2 + x].abs();
                    assert!(
                        (fd - d[(k + 1) * 2 + x]).abs() < 1e-5 * scale,
                        "t={t} k={k} fd={fd} d={}",
                        d[(k + 1) * 2 + x]
                    );
                }
            }
            let dot = d[0] * d[2] + d[1] * d[3];
            assert_abs_diff_eq!(dot, 0.0, epsilon = 1e-12);
        }
    }

    /// A clamped cubic Bezier (one span) reproduces the polynomial given by its Bernstein form.
    #[test]
    fn polynomial_reproduction_and_derivative_orders() {
        let pts = [0., 1., 3., -2.];
        let c = NurbsCurve::try_bspline(1, 3, &[0., 0., 0., 0., 1., 1., 1., 1.], &pts).unwrap();
        for i in 0..=20 {
            let t = i as f64 / 20.0;
            let s = 1.0 - t;
            let b = s * s * s * pts[0]
                + 3.0 * s * s * t * pts[1]
                + 3.0 * s * t * t * pts[2]
                + t * t * t * pts[3];
            let d = c.derivatives(t, 5).unwrap();
            assert_abs_diff_eq!(d[0], b, epsilon = 1e-14);
            // Third derivative of a cubic Bezier: 6 (P3 - 3 P2 + 3 P1 - P0); above it, zero.
            assert_abs_diff_eq!(
                d[3],
                6.0 * (pts[3] - 3.0 * pts[2] + 3.0 * pts[1] - pts[0]),
                epsilon = 1e-12
            );
            assert_eq!(d[4], 0.0);
            assert_eq!(d[5], 0.0);
        }
    }

    /// At a double knot of a quadratic, the first derivative jumps; the right-hand one is
    /// returned inside, the left-hand one at the domain end.
    #[test]
    fn one_sided_derivatives_at_knots() {
        // Quadratic with knot 1 of multiplicity 2: C0 at t = 1, control point P2 interpolated.
        let k = vec![0., 0., 0., 1., 1., 2., 2., 2.];
        let pts = [0., 0., 1., 0., 1., 1., 3., 1., 3., 3.];
        let c = NurbsCurve::try_bspline(2, 2, &k, &pts).unwrap();
        let d = c.derivatives(1.0, 1).unwrap();
        assert_eq!(&d[..2], &[1.0, 1.0]);
        // Right-hand tangent 2 (P3 - P2) / (u5 - u3) ... = 2 * (2, 0) / 1.
        assert_abs_diff_eq!(d[2], 4.0, epsilon = 1e-14);
        assert_abs_diff_eq!(d[3], 0.0, epsilon = 1e-14);
        let e = c.derivatives(2.0, 1).unwrap();
        // Left-hand tangent at the end: 2 (P4 - P3).
        assert_abs_diff_eq!(e[2], 0.0, epsilon = 1e-14);
        assert_abs_diff_eq!(e[3], 4.0, epsilon = 1e-14);
    }

    #[test]
    fn rejects_out_of_domain_and_small_buffers() {
        let c = circle();
        assert!(matches!(
            c.evaluate(1.5),
            Err(Error::ParameterOutOfDomain { .. })
        ));
        assert!(matches!(
            c.evaluate(f64::NAN),
            Err(Error::ParameterOutOfDomain { .. })
        ));
        let mut out = [7.0; 3];
        assert!(matches!(
            c.evaluate_many_into(&[0.1, 0.2], &mut out),
            Err(Error::BufferTooSmall { needed: 4, .. })
        ));
        assert!(matches!(
            c.evaluate_many_into(&[0.0, 2.0], &mut [0.0; 4]),
            Err(Error::ParameterOutOfDomain { .. })
        ));
        assert_eq!(out, [7.0; 3]);
    }

    #[test]
    fn rejects_bad_curves() {
        let k4 = vec![0., 0., 1., 1.];
        assert!(matches!(
            NurbsCurve::try_bspline(5, 1, &k4, &[0.; 10]),
            Err(Error::InvalidDimension { dimension: 5 })
        ));
        assert!(matches!(
            NurbsCurve::try_bspline(1, 1, &[0., 0., 1.], &[0., 1.]),
            Err(Error::KnotCountMismatch {
                expected: 4,
                found: 3
            })
        ));
        assert!(matches!(
            NurbsCurve::try_bspline(1, 2, &k4, &[0., 1.]),
            Err(Error::TooFewControlPoints { .. })
        ));
        assert!(matches!(
            NurbsCurve::try_new(1, 1, &k4, &[0., 1.], Some(&[1.0, 0.0])),
            Err(Error::InvalidWeight { index: 1, .. })
        ));
        assert!(matches!(
            NurbsCurve::try_new(1, 1, &k4, &[0., f64::INFINITY], None),
            Err(Error::NonFinite {
                kind: InputKind::Point,
                index: 1,
                ..
            })
        ));
        assert!(matches!(
            NurbsCurve::try_new(1, 1, &k4, &[0., 1.], Some(&[1.0, f64::NAN])),
            Err(Error::NonFinite {
                kind: InputKind::Weight,
                ..
            })
        ));
    }

    /// Results beyond the double range are errors, and nothing is written.
    #[test]
    fn non_finite_results_are_reported() {
        // Slope 1e300 / 1e-100 = 1e400: the point is fine, the derivative overflows.
        let c = NurbsCurve::try_bspline(1, 1, &[0., 0., 1e-100, 1e-100], &[0., 1e300]).unwrap();
        assert!(c.evaluate(5e-101).is_ok());
        let mut out = [3.0; 2];
        assert!(matches!(
            c.derivatives_into(5e-101, 1, &mut out),
            Err(Error::ResultNotFinite { index: 1, .. })
        ));
        assert_eq!(out, [3.0; 2]);
        // Weights at the smallest subnormal: 1 / w(t) overflows.
        let w = [5e-324, 5e-324];
        let c = NurbsCurve::try_new(1, 1, &[0., 0., 1., 1.], &[1., 2.], Some(&w)).unwrap();
        assert!(matches!(
            c.evaluate(0.5),
            Err(Error::ResultNotFinite { .. })
        ));
        let mut many = [3.0; 3];
        assert!(matches!(
            c.evaluate_many_into(&[0.0, 0.5, 1.0], &mut many),
            Err(Error::ResultNotFinite { .. })
        ));
        assert_eq!(many, [3.0; 3]);
    }

    /// Huge weight ratios do not overflow the rational derivatives: scaling the homogeneous
    /// points is exact, so the result equals that of the curve with weights divided by 1e300.
    #[test]
    fn huge_weights_derivatives_are_scale_invariant() {
        // Second derivatives of the basis reach ~2 / (0.01 * 0.02) = 1e4, so 1e307 * 1e4
        // overflows unless the homogeneous points are scaled first.
        let k = [0., 0., 0., 0.01, 0.02, 1., 1., 1.];
        let pts = [0., 0., 0.1, 0.2, 0.3, 0.1, 0.4, 0., 0.5, 0.5];
        let ws = [0.5, 1.0, 0.25, 1.0, 0.7];
        let w: Vec<f64> = ws.iter().map(|x| x * 1e307).collect();
        let a = NurbsCurve::try_new(2, 2, &k, &pts, Some(&w)).unwrap();
        let b = NurbsCurve::try_new(2, 2, &k, &pts, Some(&ws)).unwrap();
        for t in [0.0, 0.004, 0.01, 0.015, 0.5, 1.0] {
            let da = a.derivatives(t, 4).unwrap();
            let db = b.derivatives(t, 4).unwrap();
            for (ra, rb) in da.chunks(2).zip(db.chunks(2)) {
                let mag = rb.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for (x, y) in ra.iter().zip(rb) {
                    assert!((x - y).abs() <= 1e-12 * mag, "t={t}: {x} vs {y}");
                }
            }
        }
    }

    /// The glam conveniences agree with the flat-array API.
    #[test]
    fn glam_points() {
        let pts = [
            DVec3::new(0., 0., 0.),
            DVec3::new(1., 2., 0.),
            DVec3::new(3., 1., 1.),
        ];
        let c = NurbsCurve::try_from_points3(2, &[0., 0., 0., 1., 1., 1.], &pts, None).unwrap();
        let p = c.point3(0.5).unwrap();
        assert_eq!(p.to_array().to_vec(), c.evaluate(0.5).unwrap());
        assert_eq!(c.point3(1.0).unwrap(), pts[2]);
        let q = [DVec2::new(0., 0.), DVec2::new(1., 1.)];
        let c2 = NurbsCurve::try_from_points2(1, &[0., 0., 1., 1.], &q, None).unwrap();
        assert_eq!(c2.point3(0.5).unwrap(), DVec3::new(0.5, 0.5, 0.0));
    }

    /// The bucketed batch path and the single-point path agree bit for bit in any order.
    #[test]
    fn batch_matches_single() {
        let c = circle();
        let ts: Vec<f64> = (0..PARALLEL_THRESHOLD + 77)
            .map(|i| ((i * 7919) % 10007) as f64 / 10006.0)
            .collect();
        let mut out = vec![0.0; ts.len() * 2];
        c.evaluate_many_into(&ts, &mut out).unwrap();
        for (i, &t) in ts.iter().enumerate().step_by(97) {
            assert_eq!(&out[2 * i..2 * i + 2], &c.evaluate(t).unwrap()[..]);
        }
    }
}
