//! Knot insertion (Boehm) and knot refinement.

use super::point;
use crate::basis::bspline::ORDER_MAX;
use crate::basis::knots::span_by_search;
use crate::basis::KnotVector;
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::limits::{checked_len, MAX_CONTROL_POINTS};

/// One insertion of `u` into `(knots, pts)` of degree `p` (Boehm 1980; The NURBS Book eq. 5.15):
/// with `u_k <= u <= u_{k+1}`, `Q_i = α_i P_i + (1 - α_i) P_{i-1}` for `k-p < i <= k`,
/// `α_i = (u - u_i) / (u_{i+p} - u_i)`, the other points shifted. Valid with `u` at either end
/// of the span (the new points are blossoms of the same polynomial piece), which lets the
/// domain end of an unclamped curve use its last span.
fn boehm_insert(
    p: usize,
    knots: &[f64],
    pts: &[f64],
    s: usize,
    k: usize,
    u: f64,
) -> (Vec<f64>, Vec<f64>) {
    let n = pts.len() / s;
    let mut q = Vec::with_capacity(pts.len() + s);
    q.extend_from_slice(&pts[..(k + 1 - p) * s]);
    for i in k + 1 - p..=k {
        let a = (u - knots[i]) / (knots[i + p] - knots[i]);
        let (pi, pm) = (point(pts, s, i), point(pts, s, i - 1));
        q.extend(pi.iter().zip(pm).map(|(x, y)| a * x + (1.0 - a) * y));
    }
    q.extend_from_slice(&pts[k * s..n * s]);
    let mut kn = Vec::with_capacity(knots.len() + 1);
    kn.extend_from_slice(&knots[..=k]);
    kn.push(u);
    kn.extend_from_slice(&knots[k + 1..]);
    (kn, q)
}

/// The NURBS Book A5.4 on points of a compile-time stride `S` (so the blends unroll and the
/// points move as whole arrays), with its `n` = count - 1 and `r` = new knots - 1; `a`, `b` its
/// spans and `m` the last knot index. Fills `ubar` and returns the refined points, flat.
#[allow(clippy::too_many_arguments)]
fn refine_s<const S: usize>(
    p: usize,
    u: &[f64],
    pw: &[f64],
    x: &[f64],
    a: usize,
    b: usize,
    m: usize,
    ubar: &mut [f64],
) -> Result<Vec<f64>> {
    let r = x.len();
    let n = pw.len() / S;
    let pts: Vec<[f64; S]> = pw
        .chunks_exact(S)
        .map(|c| std::array::from_fn(|i| c[i]))
        .collect();
    let mut qw: Vec<[f64; S]> = Vec::new();
    qw.try_reserve_exact(n + r)
        .map_err(|_| Error::AllocationFailed {
            bytes: (n + r).saturating_mul(S * 8),
        })?;
    qw.resize(n + r, [0.0; S]);
    qw[..=a - p].copy_from_slice(&pts[..=a - p]);
    qw[b - 1 + r..].copy_from_slice(&pts[b - 1..]);
    ubar[..=a].copy_from_slice(&u[..=a]);
    ubar[b + p + r..].copy_from_slice(&u[b + p..=m]);
    let mut i = b + p - 1;
    let mut k = b + p + r - 1;
    for j in (0..r).rev() {
        while x[j] <= u[i] && i > a {
            qw[k - p - 1] = pts[i - p - 1];
            ubar[k] = u[i];
            k -= 1;
            i -= 1;
        }
        qw[k - p - 1] = qw[k - p];
        for l in 1..=p {
            let ind = k - p + l;
            let alfa = ubar[k + l] - x[j];
            if alfa == 0.0 {
                qw[ind - 1] = qw[ind];
            } else {
                let alfa = alfa / (ubar[k + l] - u[i - p + l]);
                let (lo, hi) = (qw[ind - 1], qw[ind]);
                qw[ind - 1] = std::array::from_fn(|c| alfa * lo[c] + (1.0 - alfa) * hi[c]);
            }
        }
        ubar[k] = x[j];
        k = k.wrapping_sub(1);
    }
    Ok(qw.into_flattened())
}

impl NurbsCurve {
    /// Inserts the knot `u` `times` times (Boehm's algorithm, The NURBS Book A5.1 in its
    /// one-knot-at-a-time form; the span is the right-hand one inside the domain and the last
    /// non-empty one at its end). The curve is unchanged as a point set and parametrically.
    ///
    /// Errors: `u` outside the domain or NaN ([`Error::ParameterOutOfDomain`]); a resulting
    /// multiplicity above the degree inside the vector, or above degree + 1 at its first or
    /// last value ([`Error::KnotMultiplicity`]).
    pub fn insert_knot(&self, u: f64, times: usize) -> Result<NurbsCurve> {
        self.knots().check_parameter(u)?;
        let p = self.degree();
        let have = self.knots().multiplicity(u);
        let ks = self.knots().as_slice();
        let at_end = u == ks[0] || u == ks[ks.len() - 1];
        let max = if at_end { p + 1 } else { p };
        if times > max - have {
            // Where the value is (or would be inserted) in the knot vector.
            let index = ks.partition_point(|&k| k < u);
            return Err(Error::KnotMultiplicity {
                index,
                value: u,
                multiplicity: have.saturating_add(times),
                max,
            });
        }
        // One Boehm step at a time: independent of the refinement algorithm below, which the
        // tests check against it.
        self.insert_knots_boehm(&vec![u; times])
    }

    /// Inserts every knot of the non-decreasing list `new_knots` at once (knot refinement,
    /// The NURBS Book A5.4): `O(n + r p)` for `r` new knots instead of `r` separate
    /// insertions. The curve is unchanged.
    ///
    /// Errors: a knot outside the domain or NaN; the list not non-decreasing
    /// ([`Error::KnotsDecreasing`], with its index); a resulting multiplicity above the limits
    /// ([`Error::KnotMultiplicity`]); more control points than the resource limit.
    pub fn refine(&self, new_knots: &[f64]) -> Result<NurbsCurve> {
        if new_knots.is_empty() {
            return Ok(self.clone());
        }
        self.check_new_knots(new_knots)?;
        let n = self.control_point_count();
        let s = self.dimension() + 1;
        let p = self.degree();
        let (u, pw) = (self.knots().as_slice(), self.homogeneous_points());
        let x = new_knots;
        let r = x.len();
        // The NURBS Book A5.4 with its `n` = count - 1, `r` = number of new knots - 1.
        let nb = n - 1;
        let m = nb + p + 1;
        let a = self.knots().find_span(x[0]);
        let b = self.knots().find_span(x[r - 1]) + 1;
        let total = checked_len(n + r, s, "refined control points")?;
        let mut ubar = vec![0.0; u.len() + r];
        let qw = match s {
            2 => refine_s::<2>(p, u, pw, x, a, b, m, &mut ubar),
            3 => refine_s::<3>(p, u, pw, x, a, b, m, &mut ubar),
            4 => refine_s::<4>(p, u, pw, x, a, b, m, &mut ubar),
            _ => refine_s::<5>(p, u, pw, x, a, b, m, &mut ubar),
        }?;
        debug_assert_eq!(qw.len(), total);
        // A merge of a valid vector with sorted knots in its domain: only the multiplicities
        // can be new.
        let kv = KnotVector::from_ordered(p, ubar)?;
        NurbsCurve::from_parts(self.dimension(), kv, qw, self.is_rational())
    }

    /// Knot refinement by the Oslo algorithm (Cohen, Lyche & Riesenfeld 1980, algorithm 1):
    /// each new control point `Q_j = Σ_i α_{i,p}(j) P_i` is computed on its own from the
    /// discrete B-splines `α`, by the recurrence
    /// `α_{i,k}(j) = ω_{i,k}(τ_{j+k}) α_{i,k-1}(j) + (1 - ω_{i+1,k}(τ_{j+k})) α_{i+1,k-1}(j)`
    /// started at the old span `μ` with `u_μ <= τ_j < u_{μ+1}` (`τ` the refined vector).
    /// Every factor is non-negative, so each point is a convex combination of old ones and the
    /// algorithm is as stable as Boehm's. `O(p²)` per point and independent per point; the
    /// same curve and control points as [`NurbsCurve::refine`] to rounding, which the tests
    /// check. Same inputs and errors as `refine`.
    pub fn refine_oslo(&self, new_knots: &[f64]) -> Result<NurbsCurve> {
        self.check_new_knots(new_knots)?;
        let (p, s) = (self.degree(), self.dimension() + 1);
        let u = self.knots().as_slice();
        // Merge the two sorted knot lists.
        let mut tau = Vec::with_capacity(u.len() + new_knots.len());
        let (mut i, mut j) = (0, 0);
        while i < u.len() || j < new_knots.len() {
            if j == new_knots.len() || (i < u.len() && u[i] <= new_knots[j]) {
                tau.push(u[i]);
                i += 1;
            } else {
                tau.push(new_knots[j]);
                j += 1;
            }
        }
        let kv = KnotVector::from_ordered(p, tau)?;
        let tau = kv.as_slice();
        let m = kv.control_point_count();
        let pts = self.homogeneous_points();
        let n = self.control_point_count();
        let r = new_knots.len();
        let mut q = crate::limits::try_zeroed(checked_len(m, s, "refined control points")?)?;
        // Two rows of the triangle on the stack: no allocation per point.
        let mut alpha = [0.0; ORDER_MAX];
        let mut next = [0.0; ORDER_MAX];
        for (j, qj) in q.chunks_exact_mut(s).enumerate() {
            if tau[j] >= u[n] {
                // Support entirely after the domain (unclamped end): shifted by the r knots.
                qj.copy_from_slice(&pts[(j - r) * s..(j - r + 1) * s]);
                continue;
            }
            // μ with u_μ <= τ_j < u_{μ+1}; alpha[k - (μ - i)] holds α_{i,k}(j), i = μ-k..=μ.
            let mu = u[..=n].partition_point(|&x| x <= tau[j]) - 1;
            alpha[0] = 1.0;
            for k in 1..=p {
                let x = tau[j + k];
                // New row: α_{i,k} = ω_{i,k}(x) α_{i,k-1} + (1 - ω_{i+1,k}(x)) α_{i+1,k-1}, with
                // ω_{i,k}(x) = (x - u_i) / (u_{i+k} - u_i) (0 where the difference is 0). Every
                // factor is non-negative, so the result is a convex combination.
                for (slot, nx) in next[..=k].iter_mut().enumerate() {
                    // slot 0 is i = μ - k, slot k is i = μ.
                    let Some(i) = (mu + slot).checked_sub(k) else {
                        continue;
                    };
                    let mut v = 0.0;
                    if slot >= 1 {
                        // α_{i,k-1} lives at slot - 1 of the previous row.
                        let den = u[i + k] - u[i];
                        if den > 0.0 {
                            v += (x - u[i]) / den * alpha[slot - 1];
                        }
                    }
                    if slot < k {
                        // α_{i+1,k-1} lives at slot of the previous row.
                        let den = u[i + k + 1] - u[i + 1];
                        if den > 0.0 {
                            v += (u[i + k + 1] - x) / den * alpha[slot];
                        }
                    }
                    *nx = v;
                }
                alpha[..=k].copy_from_slice(&next[..=k]);
            }
            for (slot, &aij) in alpha[..=p].iter().enumerate() {
                if let Some(i) = (mu + slot).checked_sub(p) {
                    if aij != 0.0 {
                        for (o, v) in qj.iter_mut().zip(&pts[i * s..(i + 1) * s]) {
                            *o += aij * v;
                        }
                    }
                }
            }
        }
        NurbsCurve::from_parts(self.dimension(), kv, q, self.is_rational())
    }

    /// The checks shared by the refinement algorithms: the size limit first (before any knot
    /// is read, so an absurd count cannot walk off a caller's buffer), then every new knot in
    /// the domain, then the list non-decreasing.
    fn check_new_knots(&self, new_knots: &[f64]) -> Result<()> {
        if self.control_point_count() + new_knots.len().min(MAX_CONTROL_POINTS) > MAX_CONTROL_POINTS
        {
            return Err(Error::SizeOverflow {
                what: "refined control points",
            });
        }
        for &x in new_knots {
            self.knots().check_parameter(x)?;
        }
        if let Some(index) = (1..new_knots.len()).find(|&i| new_knots[i] < new_knots[i - 1]) {
            return Err(Error::KnotsDecreasing {
                index,
                previous: new_knots[index - 1],
                value: new_knots[index],
            });
        }
        Ok(())
    }

    /// Knot insertion by repeated single Boehm steps on raw arrays; the knot vector is
    /// validated once, at the end. The knots must lie in the domain (checked by the caller).
    fn insert_knots_boehm(&self, new_knots: &[f64]) -> Result<NurbsCurve> {
        let s = self.dimension() + 1;
        let p = self.degree();
        let mut knots = self.knots().as_slice().to_vec();
        let mut pts = self.homogeneous_points().to_vec();
        for &u in new_knots {
            let k = span_by_search(&knots, p, u);
            (knots, pts) = boehm_insert(p, &knots, &pts, s, k, u);
        }
        // Each knot went in at its sorted place inside the domain.
        let kv = KnotVector::from_ordered(p, knots)?;
        NurbsCurve::from_parts(self.dimension(), kv, pts, self.is_rational())
    }
}
