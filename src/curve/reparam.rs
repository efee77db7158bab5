//! Arc-length reparameterization: the parameter at many arc lengths, points at equal arc
//! length, and a B-spline approximation of the curve parameterized by arc length.
//!
//! The sampler tabulates the length at a few parameters per knot interval once (adaptive
//! Gauss–Kronrod, [`NurbsCurve::arc_length_between`]); a query then starts from the inverse
//! cubic Hermite interpolant of that table (`dt/ds = 1/|C'|`) and corrects it by safeguarded
//! Newton steps on `s(t) - s` that integrate only over the short step from the previous
//! iterate, so each query costs a few short quadratures instead of a whole-curve one.

use crate::basis::KnotVector;
use crate::curve::approx::approximate_with_knots;
use crate::curve::geometry::LengthSearch;
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};

/// Table nodes per knot interval.
const NODES_PER_INTERVAL: usize = 8;

/// Maps arc length to parameter on one curve, to a fixed tolerance in length.
#[derive(Debug, Clone)]
pub struct ArcLengthSampler<'a> {
    curve: &'a NurbsCurve,
    tol: f64,
    /// Table of parameters, lengths from the domain start, and speeds there.
    t: Vec<f64>,
    s: Vec<f64>,
    v: Vec<f64>,
}

impl<'a> ArcLengthSampler<'a> {
    /// Builds the table for `curve`; queries are then accurate to `tol` in length (the
    /// returned `t` satisfies `|length(start, t) - s| <= tol`, as far as the quadrature's
    /// error estimates hold and down to the rounding floor of `16 ε` times the length).
    ///
    /// Errors: `tol` not positive and finite ([`Error::InvalidTolerance`]).
    pub fn new(curve: &'a NurbsCurve, tol: f64) -> Result<Self> {
        if tol.is_nan() || tol <= 0.0 || tol.is_infinite() {
            return Err(Error::InvalidTolerance { value: tol });
        }
        let br = curve.knots().breakpoints();
        let pieces = (br.len() - 1) * NODES_PER_INTERVAL;
        let mut t = Vec::with_capacity(pieces + 1);
        for w in br.windows(2) {
            for k in 0..NODES_PER_INTERVAL {
                t.push(w[0] + (w[1] - w[0]) * k as f64 / NODES_PER_INTERVAL as f64);
            }
        }
        t.push(br[br.len() - 1]);
        // The table's errors add up to at most tol / 4.
        let piece_tol = 0.25 * tol / pieces as f64;
        let mut s = Vec::with_capacity(t.len());
        s.push(0.0);
        for w in t.windows(2) {
            let d = curve.arc_length_between(w[0], w[1], piece_tol)?;
            s.push(s[s.len() - 1] + d);
        }
        let v = t
            .iter()
            .map(|&x| curve.speed(None, x))
            .collect::<Result<_>>()?;
        Ok(ArcLengthSampler {
            curve,
            tol,
            t,
            s,
            v,
        })
    }

    /// The curve's length (to the tolerance).
    pub fn length(&self) -> f64 {
        self.s[self.s.len() - 1]
    }

    /// The parameter at arc length `s` from the domain start (`0 <= s <=` [`Self::length`]).
    ///
    /// Errors: `s` NaN or outside that range ([`Error::InvalidArgument`]).
    pub fn param(&self, s: f64) -> Result<f64> {
        let total = self.length();
        if s.is_nan() || s < 0.0 || s > total * (1.0 + 1e-12) + self.tol {
            return Err(Error::InvalidArgument(format!(
                "length {s:?} outside [0, {total:?}]"
            )));
        }
        let s = s.min(total);
        let i = self
            .s
            .partition_point(|&x| x <= s)
            .clamp(1, self.s.len() - 1)
            - 1;
        let (t0, t1, s0, s1) = (self.t[i], self.t[i + 1], self.s[i], self.s[i + 1]);
        if s1 <= s0 {
            return Ok(t0);
        }
        let t = self.initial_guess(i, s).clamp(t0, t1);
        // Each step integrates with tol / 64, so 16 steps stay within tol / 4; stopping at
        // tol / 2 keeps table + steps + residual within tol.
        let step_tol = self.tol / 64.0;
        // Lengths carry rounding errors of a few ulps of the total: asking for less than that
        // would only spin.
        let accept = (0.5 * self.tol).max(16.0 * f64::EPSILON * total);
        let len = s0 + self.curve.arc_length_between(t0, t, step_tol)?;
        let (mut lo, mut hi) =
            match self
                .curve
                .newton_on_length(s, t, len, (t0, t1), accept, step_tol, 16)?
            {
                LengthSearch::Found(t) => return Ok(t),
                LengthSearch::Bracket { lo, hi, .. } => (lo, hi),
            };
        // Still not within tolerance (a vanishing speed slows Newton): finish from the table
        // node by bisection on freshly integrated lengths.
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let f = s0 + self.curve.arc_length_between(t0, mid, 0.25 * self.tol)? - s;
            if f.abs() <= accept {
                return Ok(mid);
            }
            if f > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// Inverse cubic Hermite interpolation of the table on interval `i` (slopes `1/|C'|`),
    /// linear where a speed vanishes.
    fn initial_guess(&self, i: usize, s: f64) -> f64 {
        let (t0, t1, s0, s1) = (self.t[i], self.t[i + 1], self.s[i], self.s[i + 1]);
        let h = s1 - s0;
        let x = (s - s0) / h;
        let (v0, v1) = (self.v[i], self.v[i + 1]);
        if v0 > 0.0 && v1 > 0.0 {
            let (m0, m1) = (h / v0, h / v1);
            let (x2, x3) = (x * x, x * x * x);
            (2.0 * x3 - 3.0 * x2 + 1.0) * t0
                + (x3 - 2.0 * x2 + x) * m0
                + (-2.0 * x3 + 3.0 * x2) * t1
                + (x3 - x2) * m1
        } else {
            t0 + x * (t1 - t0)
        }
    }

    /// The parameters at the arc lengths `s` (each as [`Self::param`]).
    pub fn params(&self, s: &[f64]) -> Result<Vec<f64>> {
        s.iter().map(|&x| self.param(x)).collect()
    }

    /// The parameters of `n >= 2` points equally spaced in arc length, from start to end.
    pub fn params_at_equal_length(&self, n: usize) -> Result<Vec<f64>> {
        if n < 2 {
            return Err(Error::TooFewControlPoints {
                needed: 2,
                found: n,
            });
        }
        let (a, b) = self.curve.domain();
        let total = self.length();
        let mut t = Vec::with_capacity(n);
        t.push(a);
        for k in 1..n - 1 {
            t.push(self.param(total * k as f64 / (n - 1) as f64)?);
        }
        t.push(b);
        Ok(t)
    }

    /// `n >= 2` points equally spaced in arc length (`n * dim` coordinates), from start to end.
    pub fn points_at_equal_length(&self, n: usize) -> Result<Vec<f64>> {
        let t = self.params_at_equal_length(n)?;
        let mut out = vec![0.0; n * self.curve.dimension()];
        self.curve.evaluate_many_into(&t, &mut out)?;
        Ok(out)
    }
}

/// Degree of the arc-length approximation.
pub const REPARAM_DEGREE: usize = 3;

/// Smallest tolerance, relative to the curve's length, [`reparameterize_by_arc_length`]
/// accepts: its arc-length parameters are computed to `tol / 64`, and the lengths themselves
/// carry rounding errors of some `16 ε` of the length.
pub const MIN_RELATIVE_TOLERANCE: f64 = 1e-12;

/// Most knot intervals the arc-length approximation may use before giving up.
const MAX_REPARAM_INTERVALS: usize = 1 << 16;

/// A cubic B-spline `B` on `[0, L]` (`L` the curve's length) with `B(s) ≈ C(t(s))`, the curve
/// at arc length `s`, so `|B'| ≈ 1`, and the largest distance `|B(s) - C(t(s))|` found over a
/// dense check (10 points inside every knot interval of `B`, none of them fitted samples) —
/// at most `tol` on return.
///
/// `B`'s knots are the lengths at the curve's breakpoints (with the multiplicity that lets
/// `B` keep the curve's continuity there, so corners stay corners) plus `2^r - 1` uniform
/// knots in each piece; `B` is the least-squares fit ([`approximate_with_knots`]) to
/// `2 (p + 1)` samples per interval, and `r` grows until the check meets `tol`. `t(s)` comes
/// from an [`ArcLengthSampler`] with tolerance `tol / 64`, so the reported error is within
/// that of the exact one.
///
/// Errors: `tol` not positive and finite, or below [`MIN_RELATIVE_TOLERANCE`] times the
/// length ([`Error::InvalidTolerance`]); a curve of zero length ([`Error::InvalidArgument`]);
/// `tol` not reached with 65536 intervals, or the error no longer halving when the intervals
/// are halved, twice in a row (the rounding floor; [`Error::NotConverged`]).
pub fn reparameterize_by_arc_length(curve: &NurbsCurve, tol: f64) -> Result<(NurbsCurve, f64)> {
    if tol.is_nan() || tol <= 0.0 || tol.is_infinite() {
        return Err(Error::InvalidTolerance { value: tol });
    }
    let sampler = ArcLengthSampler::new(curve, tol / 64.0)?;
    let total = sampler.length();
    if total.is_nan() || total <= 0.0 {
        return Err(Error::InvalidArgument(
            "the curve has zero length; it has no arc-length parameterization".into(),
        ));
    }
    if tol < MIN_RELATIVE_TOLERANCE * total {
        return Err(Error::InvalidTolerance { value: tol });
    }
    let q = REPARAM_DEGREE;
    let p = curve.degree();
    let br = curve.knots().breakpoints();
    // Breakpoints in length, merging pieces of zero length; multiplicity q - p + k keeps the
    // C^(p-k) continuity of a knot of multiplicity k (capped to 1..=q).
    let mut pieces: Vec<(f64, usize)> = vec![(0.0, q + 1)];
    for &b in &br[1..br.len() - 1] {
        let sb = curve.arc_length_between(br[0], b, tol / 64.0)?;
        let mult = (q + curve.knots().multiplicity(b))
            .saturating_sub(p)
            .clamp(1, q);
        let last = pieces.len() - 1;
        if sb <= pieces[last].0 || sb >= total {
            pieces[last].1 = pieces[last].1.max(mult);
        } else {
            pieces.push((sb, mult));
        }
    }
    pieces.push((total, q + 1));
    pieces[0].1 = q + 1;
    let mut sub = 1usize;
    let (mut prev, mut stalls) = (f64::INFINITY, 0);
    loop {
        let mut knots = Vec::new();
        for w in pieces.windows(2) {
            let (a, b) = (w[0].0, w[1].0);
            knots.extend(std::iter::repeat_n(a, w[0].1));
            for k in 1..sub {
                knots.push(a + (b - a) * k as f64 / sub as f64);
            }
        }
        knots.extend(std::iter::repeat_n(total, q + 1));
        let kv = KnotVector::try_new(q, knots)?;
        let br_out = kv.breakpoints().to_vec();
        let per = 2 * (q + 1);
        let mut s = Vec::with_capacity(br_out.len() * per);
        for w in br_out.windows(2) {
            for k in 0..per {
                s.push(w[0] + (w[1] - w[0]) * k as f64 / per as f64);
            }
        }
        s.push(total);
        let t = sampler.params(&s)?;
        let dim = curve.dimension();
        let mut pts = vec![0.0; t.len() * dim];
        curve.evaluate_many_into(&t, &mut pts)?;
        let fit = approximate_with_knots(&pts, dim, &s, &kv)?;
        let err = check_error(&fit.curve, curve, &sampler, &br_out)?;
        if err <= tol {
            return Ok((fit.curve, err));
        }
        // Halving the intervals divides a cubic's error by about 16; twice in a row less than
        // 2 means the rounding floor (or the sampler's tolerance) has been reached.
        stalls = if err > 0.5 * prev { stalls + 1 } else { 0 };
        prev = err;
        if stalls >= 2 || (br_out.len() - 1) * 2 > MAX_REPARAM_INTERVALS {
            return Err(Error::NotConverged {
                what: format!("the arc-length approximation is still {err:e} off"),
            });
        }
        sub *= 2;
    }
}

/// Largest `|B(s) - C(t(s))|` over 10 points inside each knot interval of `B`, at the
/// multiples of 1/11 of the interval, so none is a fitted sample (those are at multiples
/// of 1/8).
fn check_error(
    b: &NurbsCurve,
    c: &NurbsCurve,
    sampler: &ArcLengthSampler,
    br: &[f64],
) -> Result<f64> {
    let dim = c.dimension();
    let mut s = Vec::with_capacity((br.len() - 1) * 10);
    for w in br.windows(2) {
        for k in 0..10 {
            s.push(w[0] + (w[1] - w[0]) * (k + 1) as f64 / 11.0);
        }
    }
    let t = sampler.params(&s)?;
    let (mut pb, mut pc) = (vec![0.0; s.len() * dim], vec![0.0; s.len() * dim]);
    b.evaluate_many_into(&s, &mut pb)?;
    c.evaluate_many_into(&t, &mut pc)?;
    Ok(pb
        .chunks_exact(dim)
        .zip(pc.chunks_exact(dim))
        .map(|(x, y)| {
            x.iter()
                .zip(y)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max))
}
