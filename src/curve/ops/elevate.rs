//! Degree elevation by blossom averaging, with knot insertion as the only arithmetic.
//!
//! Raising a degree-`p` spline by `t` keeps its distinct knots and adds `t` to every
//! multiplicity. Control point `i` of the result is its degree-`q = p + t` blossom at the knots
//! `ũ_{i+1..=i+q}`, and the degree-`q` blossom of a degree-`p` polynomial is the average of its
//! degree-`p` blossom over the `binom(q, p)` choices of `p` of the `q` arguments (Ramshaw 1989;
//! the degree-raising formula of Cohen, Lyche & Schumaker 1985). Because every knot strictly
//! inside that window appears there `t` times more often than in the input, each choice still
//! contains every such knot at least as often as the input does, so it is a run of `p`
//! consecutive knots of a refinement of the input vector: its blossom is a control point of
//! the curve after knot insertion (Boehm), a convex combination of the input points. The whole
//! result is thus built from convex combinations only — unlike The NURBS Book's A5.9, whose
//! knot-removal step extrapolates where the knots are unevenly spaced and loses digits at high
//! degrees.

use crate::basis::KnotVector;
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::limits::MAX_DEGREE;
use crate::math::binomial;

impl NurbsCurve {
    /// The same curve with its degree raised by `times`: every interior knot keeps its
    /// continuity (its multiplicity grows by `times`). Each new control point is an average of
    /// control points of the curve refined by knot insertion (see the module notes), so the
    /// result carries only the rounding of convex combinations. An unclamped curve is clamped
    /// first (the result is clamped; the curve over its domain is unchanged).
    ///
    /// Errors: a resulting degree above 25 ([`Error::InvalidDegree`]).
    pub fn elevate_degree(&self, times: usize) -> Result<NurbsCurve> {
        if times == 0 {
            return Ok(self.clone());
        }
        let p = self.degree();
        if times > MAX_DEGREE - p {
            return Err(Error::InvalidDegree {
                degree: p.saturating_add(times),
            });
        }
        let clamped;
        let c = if self.knots().is_clamped() {
            self
        } else {
            clamped = self.clamp()?;
            &clamped
        };
        let u = c.knots().as_slice();
        let runs = Runs::of(u);
        let pw = c.homogeneous_points();
        let qw = match c.dimension() + 1 {
            2 => Elevation::<2>::new(u, pw, p, times, &runs).run(),
            3 => Elevation::<3>::new(u, pw, p, times, &runs).run(),
            4 => Elevation::<4>::new(u, pw, p, times, &runs).run(),
            _ => Elevation::<5>::new(u, pw, p, times, &runs).run(),
        };
        let mut uh = Vec::with_capacity(u.len() + times * runs.value.len());
        for (&v, &m) in runs.value.iter().zip(&runs.mult) {
            uh.extend(std::iter::repeat_n(v, m + times));
        }
        let kv = KnotVector::from_ordered(p + times, uh)?;
        NurbsCurve::from_parts(c.dimension(), kv, qw, c.is_rational())
    }
}

/// The distinct values of a knot vector, their multiplicities and the index of each one's last
/// copy.
struct Runs {
    value: Vec<f64>,
    mult: Vec<usize>,
    last: Vec<usize>,
}

impl Runs {
    fn of(u: &[f64]) -> Runs {
        let mut r = Runs {
            value: Vec::new(),
            mult: Vec::new(),
            last: Vec::new(),
        };
        for (i, &x) in u.iter().enumerate() {
            if r.value.last() == Some(&x) {
                *r.mult.last_mut().unwrap() += 1;
                *r.last.last_mut().unwrap() = i;
            } else {
                r.value.push(x);
                r.mult.push(1);
                r.last.push(i);
            }
        }
        r
    }
}

/// A stretch of a knot vector with the control points it determines: point `j` belongs to the
/// knots `knots[j + 1..=j + p]`. Knot insertion keeps that correspondence.
#[derive(Default)]
struct Local<const S: usize> {
    knots: Vec<f64>,
    pts: Vec<[f64; S]>,
}

impl<const S: usize> Local<S> {
    /// Becomes a copy of `other`, reusing the storage.
    fn copy_from(&mut self, other: &Local<S>) {
        self.knots.clone_from(&other.knots);
        self.pts.clone_from(&other.pts);
    }

    /// Index of the last copy of `x` (a value present in the stretch).
    fn last_of(&self, x: f64) -> usize {
        self.knots.partition_point(|&k| k <= x) - 1
    }

    /// Inserts `x` (already a knot, neither the stretch's first nor its last value) once
    /// (Boehm 1980; The NURBS Book eq. 5.15): with `k` its last copy and `s` its multiplicity,
    /// `Q_j = α_j P_j + (1 - α_j) P_{j-1}` for `k - p < j <= k - s`,
    /// `α_j = (x - u_j) / (u_{j+p} - u_j)`, which lies in `[0, 1]` since
    /// `u_j <= x < u_{j+p}`. The stretch must reach `p` knots beyond the run of `x` and `p`
    /// before its last copy.
    fn insert(&mut self, x: f64, p: usize) {
        let k = self.last_of(x);
        let s = k + 1 - self.knots.partition_point(|&v| v < x);
        let pts = &mut self.pts;
        pts.insert(k + 1 - s, pts[k - s]);
        for j in (k + 1 - p..=k - s).rev() {
            let (lo, hi) = (self.knots[j], self.knots[j + p]);
            // Both weights from their own differences: each keeps full relative precision.
            let inv = 1.0 / (hi - lo);
            let (a, b) = ((x - lo) * inv, (hi - x) * inv);
            let (left, right) = pts.split_at_mut(j);
            let (pm, pj) = (&left[j - 1], &mut right[0]);
            for (y, &z) in pj.iter_mut().zip(pm) {
                *y = a * *y + b * z;
            }
        }
        self.knots.insert(k + 1, x);
    }

    /// Inserts `x` until it has multiplicity `level` (nothing if it has at least that).
    fn raise(&mut self, x: f64, level: usize, p: usize) {
        let have = self.last_of(x) + 1 - self.knots.partition_point(|&v| v < x);
        for _ in have..level {
            self.insert(x, p);
        }
    }
}

/// The elevation of one curve: input knots `u`, points of stride `S`, degree `p`, by `t`.
struct Elevation<'a, const S: usize> {
    u: &'a [f64],
    pw: &'a [[f64; S]],
    p: usize,
    t: usize,
    runs: &'a Runs,
    /// Index in the new vector of the first copy of each distinct value.
    start: Vec<usize>,
    /// `binom[n][k]` for `n <= p + t`.
    binom: Vec<Vec<f64>>,
    /// `1 / binom(p + t, p)`.
    inv_count: f64,
    /// The new points (homogeneous).
    q: Vec<[f64; S]>,
    base: Local<S>,
    /// One working stretch per knot inside a window.
    stack: Vec<Local<S>>,
}

/// Windows `first..=last` (new control points) whose knots take the distinct values
/// `k0..=kl`.
#[derive(Clone, Copy)]
struct Group {
    k0: usize,
    kl: usize,
    first: usize,
    last: usize,
}

impl<'a, const S: usize> Elevation<'a, S> {
    fn new(u: &'a [f64], pw: &'a [f64], p: usize, t: usize, runs: &'a Runs) -> Self {
        let q = p + t;
        let mut start = Vec::with_capacity(runs.mult.len() + 1);
        let mut acc = 0;
        for &m in &runs.mult {
            start.push(acc);
            acc += m + t;
        }
        start.push(acc);
        let count = acc - q - 1;
        let binom = (0..=q)
            .map(|n| (0..=n).map(|k| binomial(n, k)).collect())
            .collect();
        Elevation {
            u,
            pw: pw.as_chunks::<S>().0,
            p,
            t,
            runs,
            start,
            binom,
            inv_count: 1.0 / binomial(q, p),
            q: vec![[0.0; S]; count],
            base: Local::default(),
            stack: Vec::new(),
        }
    }

    /// All new points, flat.
    fn run(mut self) -> Vec<f64> {
        let q = self.p + self.t;
        let count = self.q.len();
        let (mut k0, mut kl) = (0, 0);
        let mut i = 0;
        while i < count {
            // Window i holds the new knots i+1..=i+q.
            while self.start[k0 + 1] <= i + 1 {
                k0 += 1;
            }
            while self.start[kl + 1] <= i + q {
                kl += 1;
            }
            let last = (self.start[k0 + 1] - 2)
                .min(self.start[kl + 1] - 1 - q)
                .min(count - 1);
            self.group(Group {
                k0,
                kl,
                first: i,
                last,
            });
            i = last + 1;
        }
        self.q.into_flattened()
    }

    /// The new points of one group of windows.
    fn group(&mut self, g: Group) {
        let (p, runs) = (self.p, self.runs);
        if g.k0 == g.kl {
            // All q knots equal (an end, or an interior knot of multiplicity p): the blossom
            // is the input point whose p knots are that value.
            let first = runs.last[g.k0] + 1 - runs.mult[g.k0];
            let pt = self.pw[first.saturating_sub(1)];
            self.q[g.first..=g.last].fill(pt);
            return;
        }
        // The input points and knots every blossom of these windows depends on: from the
        // piece after the first value to the piece before the last.
        let (mu0, mu1) = (runs.last[g.k0], runs.last[g.kl - 1]);
        self.base.knots.clear();
        self.base.knots.extend_from_slice(&self.u[mu0 - p..=mu1 + p]);
        self.base.pts.clear();
        self.base.pts.extend_from_slice(&self.pw[mu0 - p..=mu1]);
        // The end values as often as any window may choose them.
        let n0 = self.start[g.k0 + 1] - (g.first + 1);
        let nl = g.last + p + self.t + 1 - self.start[g.kl];
        self.base.raise(runs.value[g.k0], n0.min(p), p);
        self.base.raise(runs.value[g.kl], nl.min(p), p);
        let interior = g.kl - g.k0 - 1;
        if self.stack.len() < interior {
            self.stack.resize_with(interior, Local::default);
        }
        let base = std::mem::take(&mut self.base);
        let mut stack = std::mem::take(&mut self.stack);
        self.interior(g, &base, &mut stack[..interior], g.k0 + 1, 0, 1.0);
        self.base = base;
        self.stack = stack;
    }

    /// Every choice of multiplicities for the knots `k..kl` inside the windows (knot `j`
    /// chosen between its input multiplicity and that plus `t`, at most `p` in all), each
    /// refined into a copy of `from`; `used` arguments are taken so far, with `weight` the
    /// number of ways to choose them.
    fn interior(
        &mut self,
        g: Group,
        from: &Local<S>,
        stack: &mut [Local<S>],
        k: usize,
        used: usize,
        weight: f64,
    ) {
        let Some((work, deeper)) = stack.split_first_mut() else {
            self.gather(g, from, used, weight);
            return;
        };
        let (p, t) = (self.p, self.t);
        let (x, m) = (self.runs.value[k], self.runs.mult[k]);
        work.copy_from(from);
        for level in m..=(m + t).min(p - used) {
            if level > m {
                work.insert(x, p);
            }
            let w = weight * self.binom[m + t][level];
            self.interior(g, work, deeper, k + 1, used + level, w);
        }
    }

    /// Adds to each window of the group the blossoms that take the inside knots as `from`
    /// holds them (`used` arguments, chosen in `weight` ways) and the rest from the end values.
    fn gather(&mut self, g: Group, from: &Local<S>, used: usize, weight: f64) {
        let (p, q) = (self.p, self.p + self.t);
        let rest = p - used;
        let last0 = from.last_of(self.runs.value[g.k0]);
        for i in g.first..=g.last {
            let n0 = self.start[g.k0 + 1] - (i + 1);
            let nl = i + q + 1 - self.start[g.kl];
            let out = &mut self.q[i];
            for c0 in rest.saturating_sub(nl)..=rest.min(n0) {
                // The run of p knots starting with the last c0 copies of the first value.
                let w = weight * self.binom[n0][c0] * self.binom[nl][rest - c0] * self.inv_count;
                for (o, &y) in out.iter_mut().zip(&from.pts[last0 - c0]) {
                    *o += w * y;
                }
            }
        }
    }
}
