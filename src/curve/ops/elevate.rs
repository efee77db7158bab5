//! Degree elevation by blossom averaging, with knot insertion as the only arithmetic.
//!
//! Raising a degree-`p` spline by `t` keeps its distinct knots and adds `t` to every
//! multiplicity. Control point `i` of the result is its degree-`q = p + t` blossom at the knots
//! `ũ_{i+1..=i+q}`, and the degree-`q` blossom of a degree-`p` polynomial is the average of its
//! degree-`p` blossom over the `binom(q, p)` choices of `p` of the `q` arguments (Ramshaw 1989,
//! blossoming; cf. Cohen, Lyche & Schumaker 1985 for splines). Because every knot strictly
//! inside that window appears there `t` times more often than in the input, each choice still
//! contains every such knot at least as often as the input does, so it is a run of `p`
//! consecutive knots of a refinement of the input vector: its blossom is a control point of
//! the curve after knot insertion (Boehm), a convex combination of the input points. The whole
//! result is thus built from convex combinations only — unlike The NURBS Book's A5.9, whose
//! knot-removal step extrapolates where the knots are unevenly spaced and loses digits (all of
//! them at degree 15 with knot gaps varying a hundredfold), so that it needed a corrective
//! solve; here none is needed.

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
/// knots `knots[j + 1..=j + p]`. Knot insertion keeps that correspondence. A stretch may keep
/// only its first `keep` points (and the knots they belong to): insertion never reads a point
/// to the right of the one it computes, so those stay exact.
struct Local<const S: usize> {
    knots: Vec<f64>,
    pts: Vec<[f64; S]>,
    keep: usize,
}

impl<const S: usize> Default for Local<S> {
    fn default() -> Self {
        Local {
            knots: Vec::new(),
            pts: Vec::new(),
            keep: usize::MAX,
        }
    }
}

impl<const S: usize> Local<S> {
    /// Becomes a copy of the first `keep` points of `other` and their knots, reusing the
    /// storage.
    fn copy_front(&mut self, other: &Local<S>, keep: usize, p: usize) {
        let n = other.pts.len().min(keep);
        self.pts.clear();
        self.pts.extend_from_slice(&other.pts[..n]);
        self.knots.clear();
        self.knots.extend_from_slice(&other.knots[..n + p]);
        self.keep = keep;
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
        self.insert_at(k, s, x, p);
    }

    /// [`Local::insert`] with the last copy `k` of `x` and its multiplicity `s` known.
    fn insert_at(&mut self, k: usize, s: usize, x: f64, p: usize) {
        debug_assert!(self.knots[k] == x && self.knots[k + 1] > x && self.knots[k + 1 - s] == x);
        let pts = &mut self.pts;
        let top = (k - s).min(self.keep - 1);
        if k + 1 - s < self.keep {
            pts.insert(k + 1 - s, pts[k - s]);
            pts.truncate(self.keep);
        }
        for j in (k + 1 - p..=top).rev() {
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
        self.knots.truncate(self.keep.saturating_add(p));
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
///
/// The new points are gathered during one left-to-right sweep over the distinct knots (the
/// Bezier extraction of The NURBS Book A5.6): before distinct knot `k + 1` is raised, the
/// sweep holds the curve with every knot up to `k` at multiplicity `p` and the others as in
/// the input; it then inserts knot `k + 1` until it has multiplicity `p`. A window of new
/// knots from `v_k` to `v_l` needs the blossoms with `v_k` chosen any number of times (the
/// sweep has all `p` copies), each knot strictly inside chosen exactly as often as the
/// refinement holds it (the sweep passes through every multiplicity of `v_{k+1}`; knots
/// further inside are inserted into a copy), and `v_l` as often as the window allows
/// (inserted into a copy where that exceeds its input multiplicity).
struct Elevation<'a, const S: usize> {
    u: &'a [f64],
    pw: Vec<[f64; S]>,
    p: usize,
    t: usize,
    runs: &'a Runs,
    /// Index in the new vector of the first copy of each distinct value.
    start: Vec<usize>,
    /// `binom[n * (p + t + 1) + k]` = `binom(n, k)` for `n <= p + t`.
    binom: Vec<f64>,
    /// `binom(p + t, p)`, the number of ways to choose the arguments.
    choices: f64,
    /// The new points (homogeneous).
    q: Vec<[f64; S]>,
    /// The sweep: its first `p + 1` knots are the current distinct knot; its last point is
    /// input point `sweep_end`, and the points beyond the refined ones are input points.
    sweep: Local<S>,
    sweep_end: usize,
    /// Working copies for the knots further inside a window and for its last knot.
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
            .flat_map(|n| (0..=q).map(move |k| if k <= n { binomial(n, k) } else { 0.0 }))
            .collect();
        Elevation {
            u,
            pw: pw
                .chunks_exact(S)
                .map(|c| std::array::from_fn(|i| c[i]))
                .collect(),
            p,
            t,
            runs,
            start,
            binom,
            choices: binomial(q, p),
            q: vec![[0.0; S]; count],
            sweep: Local::default(),
            sweep_end: 0,
            stack: Vec::new(),
        }
    }

    #[inline]
    fn binom(&self, n: usize, k: usize) -> f64 {
        self.binom[n * (self.p + self.t + 1) + k]
    }

    /// The groups of windows, in order.
    fn groups(&self) -> Vec<Group> {
        let q = self.p + self.t;
        let count = self.q.len();
        let mut groups = Vec::with_capacity(2 * self.runs.value.len());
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
            groups.push(Group {
                k0,
                kl,
                first: i,
                last,
            });
            i = last + 1;
        }
        groups
    }

    /// All new points, flat.
    fn run(mut self) -> Vec<f64> {
        let (p, t, runs) = (self.p, self.t, self.runs);
        let groups = self.groups();
        self.sweep.knots.extend_from_slice(&self.u[..=p]);
        self.sweep.pts.push(self.pw[0]);
        let mut rest = &groups[..];
        while let Some(g0) = rest.first() {
            let k = g0.k0;
            let n = rest.iter().take_while(|g| g.k0 == k).count();
            let (gs, tail) = rest.split_at(n);
            rest = tail;
            for g in gs.iter().filter(|g| g.kl == g.k0) {
                // All q knots equal (an end, or an interior knot of multiplicity p): the
                // blossom is the input point whose p knots are that value.
                let first = runs.last[g.k0] + 1 - runs.mult[g.k0];
                let pt = self.pw[first.saturating_sub(1)];
                self.q[g.first..=g.last].fill(pt);
            }
            if k + 1 == runs.value.len() {
                break;
            }
            // Every blossom of these windows lies in the pieces up to the last knot's.
            let reach = gs.iter().fold(runs.last[k], |r, g| {
                r.max(runs.last[g.kl.saturating_sub(1).max(k)])
            });
            while self.sweep_end < reach {
                self.sweep_end += 1;
                self.sweep.pts.push(self.pw[self.sweep_end]);
                self.sweep.knots.push(self.u[self.sweep_end + p]);
            }
            let (x, m) = (runs.value[k + 1], runs.mult[k + 1]);
            let far = &gs[gs.partition_point(|g| g.kl <= g.k0 + 1)..];
            for level in m..=m.max(p) {
                if level > m {
                    self.sweep.insert_at(p + level - 1, level - 1, x, p);
                }
                if level <= (m + t).min(p) {
                    self.inside(far, level, self.binom(m + t, level));
                }
            }
            let sweep = std::mem::take(&mut self.sweep);
            for g in gs.iter().filter(|g| g.kl == g.k0 + 1) {
                self.gather(*g, &sweep, 0, 1.0);
            }
            self.sweep = sweep;
            // On to the next distinct knot: its p copies now follow the sweep's knot p.
            self.sweep.knots.drain(..p);
            self.sweep.pts.drain(..p);
        }
        self.q.into_flattened()
    }

    /// The blossoms of the window groups `gs` (one first value, reaching past the next one,
    /// by increasing last value), with the next value `v_{k0+1}` chosen `level` times (in
    /// `weight` ways) as the sweep holds it.
    fn inside(&mut self, gs: &[Group], level: usize, weight: f64) {
        let Some(g) = gs.last() else { return };
        let layers = g.kl - g.k0 - 1;
        if self.stack.len() < layers {
            self.stack.resize_with(layers, Local::default);
        }
        let m = self.runs.mult[g.k0 + 1];
        let sweep = std::mem::take(&mut self.sweep);
        let mut stack = std::mem::take(&mut self.stack);
        let skipped = m + self.t - level;
        self.interior(gs, &sweep, &mut stack, g.k0 + 2, level, skipped, weight);
        self.sweep = sweep;
        self.stack = stack;
    }

    /// Continues [`Elevation::inside`] at the distinct knot `k`: it ends the groups of `gs`
    /// whose last value it is (raised in a copy of `from` as far as a window may choose it),
    /// and for the others it is chosen every possible number of times (between its input
    /// multiplicity and that plus `t`, each refined into a copy of `from`). `used` arguments
    /// are chosen so far, in `weight` ways, with `skipped` window knots left out; a choice
    /// leaving out more than `t` of a window's `p + t` knots cannot be completed.
    #[allow(clippy::too_many_arguments)]
    fn interior(
        &mut self,
        gs: &[Group],
        from: &Local<S>,
        stack: &mut [Local<S>],
        k: usize,
        used: usize,
        skipped: usize,
        weight: f64,
    ) {
        let (p, t) = (self.p, self.t);
        let (work, deeper) = stack
            .split_first_mut()
            .expect("one working copy per knot inside a window");
        let (x, m) = (self.runs.value[k], self.runs.mult[k]);
        let ends = gs.partition_point(|g| g.kl == k);
        if let Some(&g) = gs.first().filter(|g| g.kl == k) {
            let nl = g.last + p + t + 1 - self.start[g.kl];
            let need = nl.min(p - used);
            if need <= m {
                self.gather(g, from, used, weight);
            } else {
                work.copy_front(from, p + 1, p);
                work.raise(x, need, p);
                self.gather(g, work, used, weight);
            }
        }
        let beyond = &gs[ends..];
        if beyond.is_empty() {
            return;
        }
        // Only blossoms starting at a copy of the first value (point p or before) are read.
        work.copy_front(from, p + 1, p);
        for level in m..=(m + t).min(p - used) {
            if level > m {
                work.insert(x, p);
            }
            let more = m + t - level;
            if skipped + more <= t {
                let w = weight * self.binom(m + t, level);
                self.interior(beyond, work, deeper, k + 1, used + level, skipped + more, w);
            }
        }
    }

    /// Adds to each window of the group the blossoms that take the inside knots as `from`
    /// holds them (`used` arguments, chosen in `weight` ways) and the rest from the end
    /// values; `from` has the first value's last copy at knot `p`.
    fn gather(&mut self, g: Group, from: &Local<S>, used: usize, weight: f64) {
        let (p, q) = (self.p, self.p + self.t);
        let rest = p - used;
        for i in g.first..=g.last {
            let n0 = self.start[g.k0 + 1] - (i + 1);
            let nl = i + q + 1 - self.start[g.kl];
            let mut acc = self.q[i];
            for c0 in rest.saturating_sub(nl)..=rest.min(n0) {
                // The run of p knots starting with the last c0 copies of the first value. The
                // count of ways is an exact integer: one rounding for its share.
                let w = weight * self.binom(n0, c0) * self.binom(nl, rest - c0) / self.choices;
                for (o, &y) in acc.iter_mut().zip(&from.pts[p - c0]) {
                    *o += w * y;
                }
            }
            self.q[i] = acc;
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::curve::bezier::BezierCurve;
    use crate::curve::NurbsCurve;

    use crate::math::test_rng::Rng;

    /// A random curve of degree `p`: knot gaps log-uniform over three orders of magnitude,
    /// about a third of the interior knots repeated (up to multiplicity `p`), clamped or not,
    /// dimension 1..=4, rational (weights log-uniform in 0.1..10) or not.
    fn random_curve(rng: &mut Rng, p: usize) -> NurbsCurve {
        loop {
            let n = p + 1 + rng.below(16);
            let mut knots = Vec::with_capacity(n + p + 1);
            let mut x = 0.0;
            let ends = if rng.f() < 0.5 { p + 1 } else { 1 };
            while knots.len() < n + p + 1 - ends {
                let m = if knots.len() < ends {
                    ends
                } else if rng.f() < 0.3 {
                    1 + rng.below(p)
                } else {
                    1
                };
                knots.extend(std::iter::repeat_n(x, m));
                x += 10f64.powf(3.0 * rng.f());
            }
            knots.truncate(n + p + 1 - ends);
            knots.extend(std::iter::repeat_n(x, ends));
            let dim = 1 + rng.below(4);
            let pts: Vec<f64> = (0..n * dim).map(|_| rng.f() * 4.0 - 2.0).collect();
            let w: Vec<f64> = (0..n).map(|_| 10f64.powf(2.0 * rng.f() - 1.0)).collect();
            let rational = rng.f() < 0.5;
            if let Ok(c) = NurbsCurve::try_new(dim, p, &knots, &pts, rational.then_some(&w[..])) {
                return c;
            }
        }
    }

    /// Largest coordinate distance between `a` and `b` over the domain (a grid, the knots and
    /// the ends), relative to the largest control-point coordinate of `a` (at least 1).
    fn deviation(a: &NurbsCurve, b: &NurbsCurve) -> f64 {
        let (t0, t1) = a.domain();
        let scale = a
            .control_points()
            .iter()
            .fold(1.0f64, |m, x| m.max(x.abs()));
        let knots = a.knots().as_slice().iter().copied();
        (0..=400)
            .map(|i| (t0 + (t1 - t0) * i as f64 / 400.0).min(t1))
            .chain(knots.filter(|&u| u >= t0 && u <= t1))
            .chain([t1])
            .map(|t| {
                let (x, y) = (a.evaluate(t).unwrap(), b.evaluate(t).unwrap());
                x.iter()
                    .zip(&y)
                    .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()))
            })
            .fold(0.0, f64::max)
            / scale
    }

    /// Degree elevation changes the representation, not the curve, and keeps every knot's
    /// continuity: on random curves of degrees 1..=7 raised by 1..=4 (uneven knots, repeated
    /// knots, rational, unclamped) the curve moves by at most 1e-14 of its size (A5.9 with
    /// its knot removal reached 3.6e-14 here), and every distinct knot of the (clamped) input
    /// gains exactly `times` in multiplicity.
    #[test]
    fn elevation_keeps_the_curve_and_its_continuity() {
        let mut rng = Rng(0xE1E7);
        for case in 0..1400 {
            let p = 1 + case % 7;
            let t = 1 + rng.below(4);
            let c = random_curve(&mut rng, p);
            let e = c.elevate_degree(t).unwrap();
            assert_eq!(e.degree(), p + t);
            assert_eq!(e.domain(), c.domain());
            let d = deviation(&c, &e);
            assert!(
                d <= 1e-14,
                "p={p} t={t}: moved by {d:e}; knots {:?}",
                c.knots().as_slice()
            );
            let cl = c.clamp().unwrap();
            let breaks = cl.knots().breakpoints();
            for &k in breaks {
                assert_eq!(e.knots().multiplicity(k), cl.knots().multiplicity(k) + t);
            }
            let segments = breaks.len() - 1;
            assert_eq!(e.knots().len(), cl.knots().len() + t * breaks.len());
            assert_eq!(
                e.control_point_count(),
                cl.control_point_count() + t * segments
            );
        }
    }

    /// A spline has one representation on a given knot vector, so raising by `a` and then by
    /// `b` gives the control points of raising by `a + b` (up to rounding), though the two
    /// take different blossoms.
    #[test]
    fn elevation_in_steps_matches_elevation_at_once() {
        let mut rng = Rng(0x57E9);
        for case in 0..300 {
            let p = 1 + case % 6;
            let (a, b) = (1 + rng.below(3), 1 + rng.below(3));
            let c = random_curve(&mut rng, p);
            let steps = c.elevate_degree(a).unwrap().elevate_degree(b).unwrap();
            let once = c.elevate_degree(a + b).unwrap();
            assert_eq!(steps.knots().as_slice(), once.knots().as_slice());
            let (hs, ho) = (steps.homogeneous_points(), once.homogeneous_points());
            let scale = ho.iter().fold(1.0f64, |m, x| m.max(x.abs()));
            let d = hs
                .iter()
                .zip(ho)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(d <= 1e-14 * scale, "p={p} {a}+{b}: {d:e}");
        }
    }

    /// On each Bezier piece, the elevated spline is the elevated Bezier curve: the pieces of
    /// the result (by knot insertion) against the closed formula of The NURBS Book eq. 5.36
    /// applied to the pieces of the input.
    #[test]
    fn elevated_pieces_are_the_elevated_bezier_pieces() {
        let mut rng = Rng(0xBE21);
        for case in 0..300 {
            let p = 1 + case % 7;
            let t = 1 + rng.below(4);
            let c = random_curve(&mut rng, p);
            let pieces = c.to_bezier().unwrap();
            let elevated = c.elevate_degree(t).unwrap().to_bezier().unwrap();
            assert_eq!(pieces.len(), elevated.len());
            for (piece, got) in pieces.iter().zip(&elevated) {
                let w = piece.weights();
                let bez =
                    BezierCurve::try_new(c.dimension(), &piece.control_points(), w.as_deref())
                        .unwrap()
                        .elevate(t)
                        .unwrap();
                let ws = bez.weights().unwrap_or_else(|| vec![1.0; p + t + 1]);
                let want: Vec<f64> = bez
                    .control_points()
                    .chunks(c.dimension())
                    .zip(&ws)
                    .flat_map(|(x, &w)| x.iter().map(move |v| v * w).chain([w]))
                    .collect();
                let h = got.homogeneous_points();
                let scale = want.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                let d = h
                    .iter()
                    .zip(&want)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                assert!(d <= 1e-14 * scale, "p={p} t={t}: {d:e}");
            }
        }
    }

    /// Degrees up to the limit stay exact to rounding (The NURBS Book's A5.9 lost digits here,
    /// 1.5e-11 at degree 15 raised to 25, its knot removal extrapolating).
    #[test]
    fn high_degrees_stay_accurate() {
        let mut rng = Rng(0x4D16);
        for (p, t) in [(3, 6), (15, 10), (10, 1), (20, 3)] {
            for _ in 0..20 {
                let c = random_curve(&mut rng, p);
                let d = deviation(&c, &c.elevate_degree(t).unwrap());
                assert!(d <= 1e-14, "p={p} t={t}: {d:e}");
            }
        }
    }
}
