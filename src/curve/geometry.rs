//! Differential geometry of curves: arc length (adaptive Gauss–Kronrod per span), the
//! parameter at a given length, unit tangent, curvature, torsion and the Frenet frame.
//!
//! **Where the frame is undefined.** At a point of zero speed the tangent is taken along the
//! first non-vanishing derivative (the limit of `C'/|C'|` from the right). Where `C' × C''`
//! vanishes (straight pieces, inflections) the curvature and torsion are 0 and the principal
//! normal is the unit vector along `T × e × T` for the coordinate axis `e` least aligned with
//! `T` (in 2D: `T` turned by +90°), so the frame stays orthonormal and deterministic.

use crate::basis::bspline::ORDER_MAX;
#[cfg(feature = "parallel")]
use crate::curve::nurbs::PARALLEL_THRESHOLD;
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::limits::MAX_DIMENSION;
use crate::math::{least_aligned_axis, DVec3};

/// Gauss–Legendre nodes and weights on [-1, 1], 8 points (symmetric; positive half listed).
/// Kept as an independent rule for the tests.
#[cfg(test)]
const GL8_X: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
#[cfg(test)]
const GL8_W: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

/// Gauss–Kronrod 21-point nodes on [-1, 1] (positive half, descending; the last is 0) and
/// weights; the odd-indexed nodes are the 10-point Gauss–Legendre nodes, with weights `G10_W`
/// (values as tabulated in QUADPACK's `qk21`).
const K21_X: [f64; 11] = [
    0.995_657_163_025_808_1,
    0.973_906_528_517_171_7,
    0.930_157_491_355_708_2,
    0.865_063_366_688_984_5,
    0.780_817_726_586_416_9,
    0.679_409_568_299_024_4,
    0.562_757_134_668_604_7,
    0.433_395_394_129_247_2,
    0.294_392_862_701_460_2,
    0.148_874_338_981_631_2,
    0.0,
];
const K21_W: [f64; 11] = [
    0.011_694_638_867_371_874,
    0.032_558_162_307_964_73,
    0.054_755_896_574_352,
    0.075_039_674_810_919_95,
    0.093_125_454_583_697_6,
    0.109_387_158_802_297_64,
    0.123_491_976_262_065_85,
    0.134_709_217_311_473_33,
    0.142_775_938_577_060_08,
    0.147_739_104_901_338_5,
    0.149_445_554_002_916_9,
];
/// 10-point Gauss–Legendre weights for the nodes `K21_X[1], K21_X[3], …, K21_X[9]`.
const G10_W: [f64; 5] = [
    0.066_671_344_308_688_14,
    0.149_451_349_150_580_6,
    0.219_086_362_515_982_04,
    0.269_266_719_309_996_35,
    0.295_524_224_714_752_87,
];

/// Deepest bisection of a span in the adaptive quadrature (2^-40 of the span).
const MAX_DEPTH: u32 = 40;

/// `|d1 × d2| / |d1|³`, 0 where the cross product vanishes to rounding (straight pieces,
/// inflections) or the speed is 0.
#[inline]
fn curvature_of(d1: DVec3, d2: DVec3) -> f64 {
    // Squared lengths: one square root and one division per curvature.
    let ss = d1.length_squared();
    let cc = d1.cross(d2).length_squared();
    if ss == 0.0 || cc <= 1e-28 * ss * d2.length_squared() {
        return 0.0;
    }
    (cc / (ss * ss * ss)).sqrt()
}

/// Compensated (Neumaier) summation: the pieces of a long curve are many and of similar size,
/// and plain summation would add an error of up to their count in ulps of the total.
#[derive(Default)]
struct Neumaier {
    sum: f64,
    comp: f64,
}

impl Neumaier {
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        self.comp += if self.sum.abs() >= x.abs() {
            (self.sum - t) + x
        } else {
            (x - t) + self.sum
        };
        self.sum = t;
    }

    fn value(&self) -> f64 {
        self.sum + self.comp
    }
}

/// A piece `[a, b]` of a knot interval in local coordinates (`0..=1` over the interval), with
/// the complements `a1 = 1 - a` and `b1 = 1 - b` kept on their own: bisection from `[0, 1]`
/// makes all four exact dyadic numbers, so the quadrature nodes are as precise near the
/// interval's right end as near its left.
#[derive(Clone, Copy)]
struct Piece {
    a: f64,
    a1: f64,
    b: f64,
    b1: f64,
}

impl Piece {
    /// Its width, from whichever end keeps more precision.
    fn width(&self) -> f64 {
        if self.a <= self.b1 {
            self.b - self.a
        } else {
            self.a1 - self.b1
        }
    }

    fn halves(&self) -> (Piece, Piece) {
        let (m, m1) = (0.5 * (self.a + self.b), 0.5 * (self.a1 + self.b1));
        (
            Piece {
                b: m,
                b1: m1,
                ..*self
            },
            Piece {
                a: m,
                a1: m1,
                ..*self
            },
        )
    }
}

/// The 21-point Kronrod and embedded 10-point Gauss values on a piece, and the spread (largest
/// minus smallest) of the 21 speed values.
struct Rule {
    kronrod: f64,
    gauss: f64,
    spread: f64,
}

/// Outcome of [`NurbsCurve::newton_on_length`].
pub(crate) enum LengthSearch {
    /// A parameter whose length is within the accepted distance (or the bracket collapsed).
    Found(f64),
    /// The steps ran out: the last iterate and the bracket around the solution.
    Bracket {
        /// Last iterate.
        t: f64,
        /// Lower end of the bracket.
        lo: f64,
        /// Upper end of the bracket.
        hi: f64,
    },
}

impl NurbsCurve {
    /// Speed `|C'(t)|` (`j`: the interval of `t`, if known). Through the Bezier table where
    /// there is one (no allocation), else the basis-function derivatives.
    pub(crate) fn speed(&self, j: Option<usize>, t: f64) -> Result<f64> {
        if let Some([_, d1]) = self.ders_fast::<2>(j, t) {
            return Ok(d1.length());
        }
        let d = self.derivatives(t, 1)?;
        Ok(d[self.dimension()..]
            .iter()
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt())
    }

    /// The 8-point Gauss–Legendre rule on `[a, b]` inside interval `j`.
    #[cfg(test)]
    fn gl8(&self, j: Option<usize>, a: f64, b: f64) -> Result<f64> {
        let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
        let mut s = 0.0;
        for (x, w) in GL8_X.iter().zip(GL8_W) {
            s += w * (self.speed(j, (m - h * x).max(a))? + self.speed(j, (m + h * x).min(b))?);
        }
        Ok(s * h)
    }

    /// The embedded 10-point Gauss / 21-point Kronrod pair on `piece` of interval `j`, from
    /// the same 21 speed values, in local coordinates (multiply by the interval's width for a
    /// length). The 21-point pair rather than the 15-point one: exact to degree 31 instead of
    /// 23, it needs fewer bisections near the speed's near-singularities, and on the
    /// benchmark curve of BENCHMARKS.md it took 9% fewer speed values in all.
    fn k21(&self, j: usize, piece: &Piece) -> Result<Rule> {
        let Piece { a, a1, b, b1 } = *piece;
        let (m, m1, h) = (0.5 * (a + b), 0.5 * (a1 + b1), 0.5 * piece.width());
        let mut nodes = [(m, m1); 21];
        for (k, x) in K21_X[..10].iter().enumerate() {
            let d = h * x;
            nodes[2 * k] = ((m - d).max(a), (m1 + d).min(a1));
            nodes[2 * k + 1] = ((m + d).min(b), (m1 - d).max(b1));
        }
        let f = self.speeds(j, &nodes)?;
        let (mut kr, mut ga) = (K21_W[10] * f[20], 0.0);
        for k in 0..10 {
            let pair = f[2 * k] + f[2 * k + 1];
            kr += K21_W[k] * pair;
            if k % 2 == 1 {
                ga += G10_W[k / 2] * pair;
            }
        }
        let (lo, hi) = f.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        Ok(Rule {
            kronrod: kr * h,
            gauss: ga * h,
            spread: hi - lo,
        })
    }

    /// Speeds at `N` points of interval `j` given by local coordinates (one dispatch to the
    /// table for all of them).
    fn speeds<const N: usize>(&self, j: usize, local: &[(f64, f64); N]) -> Result<[f64; N]> {
        if let Some(v) = self.speeds_fast(j, local) {
            return Ok(v);
        }
        // The basis functions on the knots around the span shifted by its start: near each
        // other (within a factor 2 of the span's start) their differences are exact
        // (Sterbenz), so the shifted knots carry the curve's knot differences unchanged and
        // a node carries the rounding of `x h`, not the `ulp(t)` of its parameter.
        let (p, d) = (self.degree(), self.dimension());
        let span = self.knots().interval_span(j);
        let u = self.knots().as_slice();
        let u0 = u[span];
        let h = u[span + 1] - u0;
        let mut shifted = [0.0; 2 * ORDER_MAX];
        for (v, &k) in shifted.iter_mut().zip(&u[span - p..=span + p]) {
            *v = k - u0;
        }
        let mut out = [0.0; N];
        let mut ders = [0.0; 2 * MAX_DIMENSION];
        for (o, &(x, x1)) in out.iter_mut().zip(local) {
            // From the nearer end, so the local parameter is as precise as the coordinate.
            let tl = if x <= x1 { x * h } else { h - x1 * h };
            self.derivatives_on(&shifted, p, span, tl.clamp(0.0, h), 1, &mut ders[..2 * d])?;
            *o = ders[d..2 * d].iter().map(|v| v * v).sum::<f64>().sqrt();
        }
        Ok(out)
    }

    /// Adaptive Gauss–Kronrod on `piece` of interval `j` (Piessens et al., QUADPACK `qag`
    /// without the global priority queue), in local coordinates, to the absolute tolerance
    /// `tol` (in local units: a length divided by the interval's width); adds the pieces'
    /// values, times `width`, to `sum`. Local coordinates keep the nodes exact to the rounding
    /// of numbers below 1: in the parameter, a node far from 0 carries a rounding of
    /// `ulp(t)`, which on a short piece is a large part of its width and makes the values
    /// disagree at a level no bisection removes.
    ///
    /// A piece is accepted at once when its 21-point Kronrod and embedded 10-point Gauss values
    /// agree to `tol`. Otherwise it is bisected, and the Kronrod values of the halves are
    /// accepted when their sum agrees with the whole's to the piece's share of `tol`: that
    /// difference measures the error of the whole's Kronrod value, and on an analytic
    /// integrand the halves' error is smaller by about 2^-32 (the rule is exact to degree
    /// 31), so the test is far sharper than Kronrod against Gauss on the halves themselves,
    /// which measures the error of the 10-point rule. Explicit stack, depth-first, so the
    /// pieces are summed left to right.
    fn length_adaptive(
        &self,
        j: usize,
        piece: Piece,
        width: f64,
        tol: f64,
        sum: &mut Neumaier,
    ) -> Result<()> {
        let whole = self.k21(j, &piece)?;
        // The mean speed over the piece at the top: the scale of the rounding errors of the
        // speed values.
        let speed = whole.kronrod.abs() / piece.width();
        // Below the rounding floor no subdivision can help; without it a tolerance finer than
        // double precision would bisect down to MAX_DEPTH everywhere. The speed values carry
        // absolute errors of a few ulps of the typical speed, also where the speed itself is
        // near 0 (a near-cusp), so the floor scales with the mean speed, not with this
        // piece's value.
        let floor =
            |value: f64, piece: &Piece| 64.0 * f64::EPSILON * (value.abs() + speed * piece.width());
        if (whole.kronrod - whole.gauss).abs() <= tol.max(floor(whole.kronrod, &piece)) {
            sum.add(whole.kronrod * width);
            return Ok(());
        }
        // (piece, its Kronrod value, tol, relative disagreement one level up, depth)
        let mut stack: Vec<(Piece, f64, f64, f64, u32)> = Vec::new();
        let mut cur = (piece, whole.kronrod, tol, f64::INFINITY, 0u32);
        loop {
            let (piece, whole, tol, parent, depth) = cur;
            let (lp, rp) = piece.halves();
            let (left, right) = (self.k21(j, &lp)?, self.k21(j, &rp)?);
            let halves = left.kronrod + right.kronrod;
            let diff = (whole - halves).abs();
            let rel = diff / halves.abs();
            // Rounding noise: the nodes carry the rounding of their local coordinates, which
            // moves a value by up to the speed's spread over the piece times that rounding;
            // and the speed itself carries rounding errors larger than the floor where the
            // control points nearly cancel in C'. Either way the disagreement then stays at
            // the same relative size however far the piece is bisected, while on an analytic
            // integrand it shrinks by about 2^32 per level: a disagreement within that noise
            // (or below 1e-12 relative) that did not at least halve since the level above is
            // taken as noise, since bisecting further would only multiply the work. A genuine
            // kink (zero speed) keeps relative disagreements far above it and is bisected.
            let nodes = f64::EPSILON * piece.b.max(0.5) * (left.spread + right.spread);
            if diff <= tol.max(floor(halves, &piece))
                || depth >= MAX_DEPTH
                || (diff <= nodes.max(1e-12 * halves.abs()) && rel > 0.5 * parent)
            {
                sum.add(left.kronrod * width);
                sum.add(right.kronrod * width);
                match stack.pop() {
                    Some(next) => cur = next,
                    None => return Ok(()),
                }
            } else {
                stack.push((rp, right.kronrod, 0.5 * tol, rel, depth + 1));
                cur = (lp, left.kronrod, 0.5 * tol, rel, depth + 1);
            }
        }
    }

    /// Length of the curve over `[t0, t1]` (inside the domain) to the absolute tolerance `tol`:
    /// adaptive 10/21-point Gauss–Kronrod on every knot interval (the speed is smooth inside an
    /// interval), the tolerance shared in proportion to the interval lengths, the pieces
    /// summed with compensation. A tolerance below the rounding of the speed values (about
    /// 1e-14 of the length) is met only down to that floor: pieces whose estimates agree to 64
    /// ulps, or to 1e-12 without improving under bisection, are accepted. The speeds are taken
    /// at local coordinates of each knot interval (through the derivative table, or, without
    /// one, basis functions on the knots shifted to the interval's start), so parameters far
    /// from 0 cost no accuracy.
    pub fn arc_length_between(&self, t0: f64, t1: f64, tol: f64) -> Result<f64> {
        if !(tol > 0.0 && tol.is_finite()) {
            return Err(Error::InvalidTolerance { value: tol });
        }
        self.knots().check_parameter(t0)?;
        self.knots().check_parameter(t1)?;
        let (lo, hi) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
        if lo == hi {
            return Ok(0.0);
        }
        let br = self.knots().breakpoints();
        let mut total = Neumaier::default();
        // Only the intervals that meet [lo, hi] (breakpoints are sorted).
        let first = br.partition_point(|&x| x <= lo).saturating_sub(1);
        for (j, w) in br.windows(2).enumerate().skip(first) {
            if w[0] >= hi {
                break;
            }
            let (u0, u1) = (w[0], w[1]);
            let (a, b) = (u0.max(lo), u1.min(hi));
            if a < b {
                let width = u1 - u0;
                let inv = 1.0 / width;
                // Local coordinates of [a, b], each with its complement from its own end.
                let piece = Piece {
                    a: (a - u0) * inv,
                    a1: (u1 - a) * inv,
                    b: (b - u0) * inv,
                    b1: (u1 - b) * inv,
                };
                let share = tol * (b - a) / (hi - lo);
                self.length_adaptive(j, piece, width, share * inv, &mut total)?;
            }
        }
        Ok(total.value())
    }

    /// Length of the whole curve to the absolute tolerance `tol`.
    pub fn arc_length(&self, tol: f64) -> Result<f64> {
        let (a, b) = self.domain();
        self.arc_length_between(a, b, tol)
    }

    /// The parameter `t` with `length(a, t) = s` (`0 <= s <=` the length), to `tol` in length:
    /// Newton steps on `length(a, t) - s` (derivative: the speed), kept inside a shrinking
    /// bracket and replaced by bisection when they leave it or the speed vanishes.
    pub fn param_at_length(&self, s: f64, tol: f64) -> Result<f64> {
        let total = self.arc_length(tol * 0.25)?;
        if !(s >= 0.0 && s <= total * (1.0 + 1e-12) + tol) {
            return Err(Error::InvalidArgument(format!(
                "length {s:?} outside [0, {total:?}]"
            )));
        }
        let (a, b) = self.domain();
        let t = a + (b - a) * (s / total).clamp(0.0, 1.0);
        // Length from a to t, kept up to date by integrating only over each step rather than
        // from a again; the per-step tolerance keeps 16 steps (more than Newton takes) within
        // tol / 4 in total.
        let step_tol = tol / 64.0;
        let len = self.arc_length_between(a, t, step_tol)?;
        Ok(
            match self.newton_on_length(s, t, len, (a, b), tol, step_tol, 200)? {
                LengthSearch::Found(t) => t,
                LengthSearch::Bracket { t, .. } => t,
            },
        )
    }

    /// Newton steps on `length(start, t) - s` from `t` (whose length from the start is `len`),
    /// kept inside the bracket `lo < t < hi` that they shrink and replaced by bisection when
    /// they leave it or the speed vanishes; each step's length is integrated over the step
    /// only, to `step_tol`. Stops when the length is within `accept` of `s`, when the bracket
    /// is down to rounding, or after `steps` steps (returning the bracket).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn newton_on_length(
        &self,
        s: f64,
        mut t: f64,
        mut len: f64,
        (mut lo, mut hi): (f64, f64),
        accept: f64,
        step_tol: f64,
        steps: usize,
    ) -> Result<LengthSearch> {
        for _ in 0..steps {
            let f = len - s;
            if f.abs() <= accept {
                return Ok(LengthSearch::Found(t));
            }
            if f > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            let v = self.speed(None, t)?;
            let newton = t - f / v;
            let next = if v > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= f64::EPSILON * (hi.abs() + lo.abs()) {
                return Ok(LengthSearch::Found(next));
            }
            let d = self.arc_length_between(t, next, step_tol)?;
            len += if next > t { d } else { -d };
            t = next;
        }
        Ok(LengthSearch::Bracket { t, lo, hi })
    }

    /// Derivatives 1..=3 at `t` as 3D vectors (2D and 1D curves padded with zeros).
    fn derivs3(&self, t: f64) -> Result<[DVec3; 4]> {
        if self.dimension() > 3 {
            return Err(Error::InvalidDimension {
                dimension: self.dimension(),
            });
        }
        let d = self.dimension();
        let raw = self.derivatives(t, 3)?;
        let mut out = [DVec3::ZERO; 4];
        for (k, o) in out.iter_mut().enumerate() {
            let mut a = [0.0; 3];
            a[..d].copy_from_slice(&raw[k * d..(k + 1) * d]);
            *o = DVec3::from_array(a);
        }
        Ok(out)
    }

    /// Curvature `κ = |C' × C''| / |C'|³` at `t` (curves in 1 to 3 dimensions; 0 where
    /// `C' × C''` vanishes, including points of zero speed).
    pub fn curvature(&self, t: f64) -> Result<f64> {
        if self.dimension() > 3 {
            return Err(Error::InvalidDimension {
                dimension: self.dimension(),
            });
        }
        self.knots().check_parameter(t)?;
        let mut k = 0.0;
        self.curvatures_in_domain(&[t], std::slice::from_mut(&mut k))?;
        Ok(k)
    }

    /// [`NurbsCurve::curvature`] at parameters known to be in the domain of a curve of
    /// dimension at most 3: the table kernel, and the basis-function derivatives from the
    /// first parameter it cannot do onwards (and back to the kernel after that one).
    fn curvatures_in_domain(&self, mut ts: &[f64], mut out: &mut [f64]) -> Result<()> {
        while !ts.is_empty() {
            let done = self.curvatures_fast(ts, out);
            if done < ts.len() {
                let [_, d1, d2, _] = self.derivs3(ts[done])?;
                out[done] = curvature_of(d1, d2);
            }
            let next = (done + 1).min(ts.len());
            ts = &ts[next..];
            out = &mut out[next..];
        }
        Ok(())
    }

    /// Curvature at every parameter of `ts` into `out[..ts.len()]`. All parameters are checked
    /// before anything is computed; on error `out` may be partly written (the C ABI computes
    /// into scratch). Runs in parallel above
    /// [`PARALLEL_THRESHOLD`] parameters with the
    /// `parallel` feature.
    pub fn curvature_many_into(&self, ts: &[f64], out: &mut [f64]) -> Result<()> {
        if self.dimension() > 3 {
            return Err(Error::InvalidDimension {
                dimension: self.dimension(),
            });
        }
        if out.len() < ts.len() {
            return Err(Error::BufferTooSmall {
                needed: ts.len(),
                provided: out.len(),
            });
        }
        if let Some(&t) = ts.iter().find(|&&t| !self.knots().contains(t)) {
            self.knots().check_parameter(t)?;
        }
        let run = |tc: &[f64], oc: &mut [f64]| self.curvatures_in_domain(tc, oc);
        #[cfg(feature = "parallel")]
        if ts.len() >= PARALLEL_THRESHOLD {
            use rayon::prelude::*;
            const CHUNK: usize = 4096;
            return ts
                .par_chunks(CHUNK)
                .zip(out.par_chunks_mut(CHUNK))
                .try_for_each(|(tc, oc)| run(tc, oc));
        }
        run(ts, &mut out[..ts.len()])
    }

    /// Torsion `τ = (C' × C'') · C''' / |C' × C''|²` at `t` (0 where `C' × C''` vanishes, and
    /// for planar curves).
    pub fn torsion(&self, t: f64) -> Result<f64> {
        let [_, d1, d2, d3] = self.derivs3(t)?;
        let b = d1.cross(d2);
        let bb = b.length_squared();
        if bb <= 1e-28 * d1.length_squared() * d2.length_squared() || bb == 0.0 {
            return Ok(0.0);
        }
        Ok(b.dot(d3) / bb)
    }

    /// The Frenet frame `(T, N, B)` at `t` as 3D unit vectors (see the module documentation
    /// for the conventions where it is undefined).
    pub fn frame(&self, t: f64) -> Result<[DVec3; 3]> {
        let [_, d1, d2, d3] = self.derivs3(t)?;
        let tan = [d1, d2, d3]
            .into_iter()
            .find_map(|d| d.try_normalize())
            .ok_or_else(|| {
                Error::InvalidArgument(format!(
                    "the first three derivatives vanish at {t:?}: no tangent direction"
                ))
            })?;
        let b = d1.cross(d2);
        let normal = if b.length() > 1e-14 * d1.length() * d2.length() && b.length() > 0.0 {
            b.normalize().cross(tan)
        } else if self.dimension() <= 2 {
            DVec3::new(-tan.y, tan.x, 0.0)
        } else {
            tan.cross(least_aligned_axis(tan)).cross(tan).normalize()
        };
        Ok([tan, normal, tan.cross(normal)])
    }

    /// The osculating circle at `t`: centre `C + N / κ` and radius `1 / κ`. Errors where the
    /// curvature is 0 (the osculating circle degenerates to the tangent line).
    pub fn osculating_circle(&self, t: f64) -> Result<(DVec3, f64)> {
        let k = self.curvature(t)?;
        if k == 0.0 {
            return Err(Error::InvalidArgument(format!(
                "curvature is 0 at {t:?}: the osculating circle is the tangent line"
            )));
        }
        let [_, n, _] = self.frame(t)?;
        Ok((self.point3(t)? + n / k, 1.0 / k))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::fit::{interpolate, KnotPlacement, Parameterization};
    use std::f64::consts::TAU;

    /// The exact NURBS circle: length 2πr to the requested tolerance, curvature 1/r, torsion 0,
    /// osculating circle = the circle itself, and length-parameter round trips.
    #[test]
    fn circle_geometry_is_exact() {
        let r = 2.5;
        let center = DVec3::new(1.0, -1.0, 0.5);
        let c = NurbsCurve::circle(center, DVec3::new(0.3, 0.4, 1.0), r).unwrap();
        for tol in [1e-6, 1e-10, 1e-13] {
            let l = c.arc_length(tol).unwrap();
            assert!((l - TAU * r).abs() <= tol, "tol {tol}: {l} vs {}", TAU * r);
        }
        for i in 0..20 {
            let t = i as f64 / 20.0 + 0.013;
            assert!((c.curvature(t).unwrap() - 1.0 / r).abs() <= 1e-12);
            assert!(c.torsion(t).unwrap().abs() <= 1e-12);
            let (cc, rr) = c.osculating_circle(t).unwrap();
            assert!((cc - center).length() <= 1e-12 && (rr - r).abs() <= 1e-12);
            let [tt, n, b] = c.frame(t).unwrap();
            assert!(tt.dot(n).abs() <= 1e-14 && (b.length() - 1.0).abs() <= 1e-14);
        }
        let quarter = TAU * r / 4.0;
        let t = c.param_at_length(quarter, 1e-12).unwrap();
        assert!((c.arc_length_between(0.0, t, 1e-13).unwrap() - quarter).abs() <= 2e-12);
        assert!((t - 0.25).abs() <= 1e-11, "{t}");
    }

    /// A random curve: clamped, `n` control points in [-1, 1]^dim, knots with gaps varying
    /// by up to 20x (some repeated), weights in 0.3..3 when rational.
    fn random_curve(seed: u64, dim: usize, p: usize, n: usize, rational: bool) -> NurbsCurve {
        let mut x = seed;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut knots = vec![0.0; p + 1];
        let mut acc = 0.0;
        while knots.len() < n {
            acc += 0.05 + next();
            knots.push(acc);
            if next() < 0.15 && knots.len() < n && p > 1 {
                knots.push(acc);
            }
        }
        knots.extend(vec![acc + 1.0; p + 1]);
        let pts: Vec<f64> = (0..n * dim).map(|_| 2.0 * next() - 1.0).collect();
        let w: Vec<f64> = (0..n).map(|_| 0.3 + 2.7 * next()).collect();
        NurbsCurve::try_new(dim, p, &knots, &pts, rational.then_some(&w[..])).unwrap()
    }

    /// The Bezier-table path of speed and curvature (degrees 1 to 5, dimensions 1 to 3)
    /// agrees with the basis-function derivatives (The NURBS Book A2.3 / A4.2) and the
    /// textbook formula, to rounding: curvature relative to its natural scale |C''| / |C'|²
    /// (which stays meaningful at inflections), speed relative to the largest speed. Degree 6 has no
    /// table and must give exactly the basis-function result.
    #[test]
    fn fast_derivatives_match_basis_functions() {
        for p in 1..=6 {
            for dim in 1..=3 {
                for rational in [false, true] {
                    let c =
                        random_curve(17 + p as u64 * 31 + dim as u64, dim, p, 3 * p + 8, rational);
                    let (a, b) = c.domain();
                    let (mut worst, mut vmax) = ((0.0f64, 0.0f64), 0.0f64);
                    for i in 0..=400 {
                        let t = (a + (b - a) * i as f64 / 400.0).min(b);
                        let [_, d1, d2, _] = c.derivs3(t).unwrap();
                        let reference = curvature_of(d1, d2);
                        let k = c.curvature(t).unwrap();
                        let scale = d2.length() / d1.length_squared();
                        if p == 6 {
                            assert_eq!(k, reference);
                        } else if scale.is_finite() && scale > 0.0 {
                            worst.0 = worst.0.max((k - reference).abs() / scale);
                        }
                        let v = c.speed(None, t).unwrap();
                        worst.1 = worst.1.max((v - d1.length()).abs());
                        vmax = vmax.max(d1.length());
                    }
                    worst.1 /= vmax;
                    assert!(
                        worst.0 <= 1e-12 && worst.1 <= 1e-12,
                        "p {p} dim {dim} {rational}: {worst:?}"
                    );
                }
            }
        }
    }

    /// The batch equals one call per parameter bit for bit (also above the parallel threshold),
    /// checks every parameter first, and refuses 4D curves and short buffers.
    #[test]
    fn curvature_many_matches_single_calls() {
        let c = random_curve(5, 3, 3, 40, true);
        let (a, b) = c.domain();
        let n = crate::curve::nurbs::PARALLEL_THRESHOLD + 123;
        let ts: Vec<f64> = (0..n)
            .map(|i| a + (b - a) * ((i * 7919) % n) as f64 / (n - 1) as f64)
            .collect();
        let mut out = vec![0.0; n];
        c.curvature_many_into(&ts, &mut out).unwrap();
        for (i, &t) in ts.iter().enumerate().step_by(37) {
            assert_eq!(out[i], c.curvature(t).unwrap());
        }
        assert!(matches!(
            c.curvature_many_into(&[a, b + 1.0], &mut out),
            Err(Error::ParameterOutOfDomain { .. })
        ));
        assert!(matches!(
            c.curvature_many_into(&[a, b], &mut [0.0; 1]),
            Err(Error::BufferTooSmall {
                needed: 2,
                provided: 1
            })
        ));
        let c4 = NurbsCurve::try_bspline(4, 1, &[0., 0., 1., 1.], &[0.; 8]).unwrap();
        assert!(matches!(
            c4.curvature_many_into(&[0.5], &mut [0.0; 1]),
            Err(Error::InvalidDimension { dimension: 4 })
        ));
    }

    /// Sorted parameters go through the lane kernel in runs within one knot interval; the
    /// result must not depend on that grouping: bit for bit the single calls, for every table
    /// shape (degrees 1 to 5, dimensions 1 to 3, polynomial and rational), with runs cut by
    /// interior knots, repeated knots, the domain ends and a zero-speed point.
    #[test]
    fn sorted_curvature_runs_match_single_calls() {
        for p in 1..=5 {
            for dim in 1..=3 {
                for rational in [false, true] {
                    let c = random_curve(11 + p as u64 * 7 + dim as u64, dim, p, 12, rational);
                    let (a, b) = c.domain();
                    let mut ts: Vec<f64> = (0..997)
                        .map(|i| a + (b - a) * (i as f64 / 996.0).powf(1.3))
                        .collect();
                    ts.extend(c.knots().breakpoints());
                    ts.extend([a, a, b, b, b, b, b]);
                    ts.sort_by(f64::total_cmp);
                    let mut out = vec![f64::NAN; ts.len()];
                    c.curvature_many_into(&ts, &mut out).unwrap();
                    for (&t, &k) in ts.iter().zip(&out) {
                        let single = c.curvature(t).unwrap();
                        assert_eq!(k.to_bits(), single.to_bits(), "p {p} dim {dim} t {t}");
                    }
                }
            }
        }
        // A cubic with a cusp (three coincident control points): zero speed at the middle.
        let cusp = NurbsCurve::try_bspline(
            2,
            3,
            &[0., 0., 0., 0., 0.5, 1., 1., 1., 1.],
            &[0., 0., 1., 1., 1., 1., 1., 1., 2., 0.],
        )
        .unwrap();
        let ts: Vec<f64> = (0..=64).map(|i| i as f64 / 64.0).collect();
        let mut out = vec![f64::NAN; ts.len()];
        cusp.curvature_many_into(&ts, &mut out).unwrap();
        for (&t, &k) in ts.iter().zip(&out) {
            assert_eq!(
                k.to_bits(),
                cusp.curvature(t).unwrap().to_bits(),
                "cusp t {t}"
            );
        }
    }

    /// Arc length of a random curve at the tolerances the floor allows: the result moves by
    /// less than the tolerance when the tolerance is tightened, and agrees with a fixed,
    /// heavily subdivided 8-point rule (64 pieces per knot interval).
    /// Far from the parameter origin the parameters themselves round by `ulp(t)`: at 1e6 that
    /// is 1.2e-10, a sizeable part of a short piece. The quadrature works in local
    /// coordinates, so the length of an exact circle is as accurate there as near 0, and the
    /// pieces whose values disagree only by that rounding do not bisect to the depth limit.
    #[test]
    fn arc_length_far_from_the_parameter_origin() {
        let r = 3.0;
        let c =
            NurbsCurve::circle(DVec3::new(0.5, 2.0, -1.0), DVec3::new(1.0, -0.2, 0.4), r).unwrap();
        // Degree 7 has no Bezier table: the speeds come from the basis functions on knots
        // shifted to each interval's start (before that shift it missed 2πr by 4.9e-10 at
        // tolerance 1e-10 from 1e6).
        let high = c.elevate_degree(5).unwrap();
        for (curve, start) in [
            (&c, 0.0),
            (&c, 1e6),
            (&c, -3e7),
            (&high, 0.0),
            (&high, 1e6),
            (&high, -3e7),
        ] {
            let far = curve.reparameterize(start, start + 1.0).unwrap();
            for tol in [1e-8, 1e-10, 1e-12] {
                let l = far.arc_length(tol).unwrap();
                assert!((l - TAU * r).abs() <= tol, "start {start}, tol {tol}: {l}");
            }
            // A quarter of the circle between parameters given far from 0.
            let (a, b) = (start + 0.125, start + 0.375);
            // (Both ends are exact in binary, so the two requests are the same arc.)
            let l = far.arc_length_between(a, b, 1e-12).unwrap();
            let near = c.arc_length_between(0.125, 0.375, 1e-12).unwrap();
            assert!((l - near).abs() <= 1e-12, "start {start}: {l} vs {near}");
        }
    }

    #[test]
    fn arc_length_converges() {
        for rational in [false, true] {
            let c = random_curve(99, 3, 3, 30, rational);
            let br = c.knots().breakpoints().to_vec();
            let mut fixed = 0.0;
            for (j, w) in br.windows(2).enumerate() {
                for k in 0..64 {
                    let lo = w[0] + (w[1] - w[0]) * k as f64 / 64.0;
                    let hi = w[0] + (w[1] - w[0]) * (k + 1) as f64 / 64.0;
                    fixed += c.gl8(Some(j), lo, hi).unwrap();
                }
            }
            let l6 = c.arc_length(1e-6).unwrap();
            let l12 = c.arc_length(1e-12).unwrap();
            assert!((l6 - l12).abs() <= 1e-6, "{l6} {l12}");
            assert!((l12 - fixed).abs() <= 1e-11 * fixed, "{l12} {fixed}");
        }
    }

    /// A helix interpolated by a quintic B-spline: curvature r/(r²+b²) and torsion b/(r²+b²)
    /// to the accuracy of the approximation.
    #[test]
    fn helix_torsion() {
        let (r, b) = (2.0, 0.5);
        let n = 200;
        let q: Vec<f64> = (0..n)
            .flat_map(|k| {
                let s = 4.0 * TAU * k as f64 / (n - 1) as f64;
                [r * s.cos(), r * s.sin(), b * s]
            })
            .collect();
        let c = interpolate(&q, 3, 5, Parameterization::Uniform, KnotPlacement::Average).unwrap();
        let (k_exact, tau_exact) = (r / (r * r + b * b), b / (r * r + b * b));
        for i in 1..20 {
            let t = i as f64 / 20.0;
            assert!((c.curvature(t).unwrap() - k_exact).abs() <= 1e-6 * k_exact);
            assert!((c.torsion(t).unwrap() - tau_exact).abs() <= 1e-4 * tau_exact);
        }
    }

    /// A straight line: curvature 0, a well-defined orthonormal frame, and no osculating circle.
    #[test]
    fn straight_pieces_have_a_defined_frame() {
        let c =
            NurbsCurve::try_bspline(3, 1, &[0., 0., 1., 1.], &[0., 0., 0., 1., 2., 3.]).unwrap();
        assert_eq!(c.curvature(0.5).unwrap(), 0.0);
        let [t, n, b] = c.frame(0.5).unwrap();
        assert!(
            t.dot(n).abs() <= 1e-15 && n.dot(b).abs() <= 1e-15 && (n.length() - 1.0).abs() <= 1e-15
        );
        assert!(c.osculating_circle(0.5).is_err());
        assert!((c.arc_length(1e-12).unwrap() - 14f64.sqrt()).abs() <= 1e-12);
        assert!(matches!(
            c.arc_length(0.0),
            Err(Error::InvalidTolerance { .. })
        ));
        assert!(c.param_at_length(100.0, 1e-9).is_err());
    }
}
