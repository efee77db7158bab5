//! Degree elevation (Piegl & Tiller 1994; The NURBS Book A5.9).

use crate::basis::bspline::{basis_funs, ORDER_MAX};
use crate::basis::KnotVector;
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::limits::MAX_DEGREE;
use crate::math::banded::BandedLu;
use crate::math::binomial;

/// `out = Σ_j c_j · pts[j]` over homogeneous points of stride `s`.
fn axpy_into(out: &mut [f64], c: f64, x: &[f64]) {
    for (o, v) in out.iter_mut().zip(x) {
        *o += c * v;
    }
}

/// `a ← α a + (1 - α) b` for homogeneous points.
fn blend(a: &mut [f64], alpha: f64, b: &[f64]) {
    for (x, y) in a.iter_mut().zip(b) {
        *x = alpha * *x + (1.0 - alpha) * y;
    }
}

impl NurbsCurve {
    /// The same curve with its degree raised by `times` (The NURBS Book A5.9: each Bezier
    /// segment is extracted by knot insertion, elevated with the coefficients
    /// `binom(p, j) binom(t, i-j) / binom(p+t, i)`, and the knots are removed again so that
    /// every interior knot keeps its continuity; its multiplicity grows by `times`). An
    /// unclamped curve is clamped first (the result is clamped; the curve over its domain is
    /// unchanged).
    ///
    /// Errors: a resulting degree above 25 ([`Error::InvalidDegree`]).
    // Index-heavy by nature: kept close to the published algorithm so it can be checked
    // against it line by line.
    #[allow(clippy::needless_range_loop)]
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
        let s = c.dimension() + 1;
        let u = c.knots().as_slice();
        let pw = c.homogeneous_points();
        let t = times;
        let m = u.len() - 1;
        let ph = p + t;
        let ph2 = ph / 2;
        // Bezier degree-elevation coefficients.
        let mut bezalfs = vec![vec![0.0; p + 1]; ph + 1];
        bezalfs[0][0] = 1.0;
        bezalfs[ph][p] = 1.0;
        for i in 1..=ph2 {
            let inv = 1.0 / binomial(ph, i);
            for j in i.saturating_sub(t)..=p.min(i) {
                bezalfs[i][j] = inv * binomial(p, j) * binomial(t, i - j);
            }
        }
        for i in ph2 + 1..ph {
            for j in i.saturating_sub(t)..=p.min(i) {
                bezalfs[i][j] = bezalfs[ph - i][p - j];
            }
        }
        let segments = c.knots().breakpoints().len() - 1;
        let nh = c.control_point_count() + t * segments;
        let mut qw = vec![0.0; nh * s];
        let mut uh = vec![0.0; nh + ph + 1];
        let mut bpts = vec![0.0; (p + 1) * s];
        let mut ebpts = vec![0.0; (ph + 1) * s];
        let mut next_bpts = vec![0.0; p.saturating_sub(1).max(1) * s];
        let mut alfs = vec![0.0; p.max(1)];
        let mut kind = ph + 1;
        // Largest |1 - 2 f| over the removal blends f: 1 when every blend is convex.
        let mut worst_blend = 1.0f64;
        let mut r: isize = -1;
        let mut a = p;
        let mut b = p + 1;
        let mut cind = 1;
        let mut ua = u[0];
        qw[..s].copy_from_slice(&pw[..s]);
        for x in uh[..=ph].iter_mut() {
            *x = ua;
        }
        bpts.copy_from_slice(&pw[..(p + 1) * s]);
        while b < m {
            let i0 = b;
            while b < m && u[b] == u[b + 1] {
                b += 1;
            }
            let mul = b - i0 + 1;
            let ub = u[b];
            let oldr = r;
            r = p as isize - mul as isize;
            let lbz = if oldr > 0 { (oldr as usize + 2) / 2 } else { 1 };
            let rbz = if r > 0 {
                ph - (r as usize).div_ceil(2)
            } else {
                ph
            };
            if r > 0 {
                // Insert u_b r times to isolate the Bezier segment.
                let numer = ub - ua;
                for k in (mul + 1..=p).rev() {
                    alfs[k - mul - 1] = numer / (u[a + k] - ua);
                }
                for j in 1..=r as usize {
                    let save = r as usize - j;
                    let sidx = mul + j;
                    for k in (sidx..=p).rev() {
                        let (lo, hi) = bpts.split_at_mut(k * s);
                        blend(&mut hi[..s], alfs[k - sidx], &lo[(k - 1) * s..]);
                    }
                    next_bpts[save * s..(save + 1) * s].copy_from_slice(&bpts[p * s..(p + 1) * s]);
                }
            }
            // Degree-elevate the Bezier segment (points lbz..=ph are used below).
            for i in lbz..=ph {
                let e = &mut ebpts[i * s..(i + 1) * s];
                e.fill(0.0);
                for j in i.saturating_sub(t)..=p.min(i) {
                    axpy_into(e, bezalfs[i][j], &bpts[j * s..(j + 1) * s]);
                }
            }
            if oldr > 1 {
                // Remove the knot u_a oldr - 1 times.
                let oldr = oldr as usize;
                let den = ub - ua;
                let bet = (ub - uh[kind - 1]) / den;
                for tr in 1..oldr {
                    // The removal window widens by one on each side per step.
                    let (first, last) = (kind - 1 - tr, kind - 1 + tr);
                    let (mut i, mut j) = (first, last);
                    let mut kj = j as isize - kind as isize + 1;
                    while j as isize - i as isize > tr as isize {
                        if i < cind {
                            let alf = (ub - uh[i]) / (ua - uh[i]);
                            worst_blend = worst_blend.max((1.0 - 2.0 * alf).abs());
                            let (lo, hi) = qw.split_at_mut(i * s);
                            blend(&mut hi[..s], alf, &lo[(i - 1) * s..]);
                        }
                        if j >= lbz {
                            let kj_u = kj as usize;
                            let gam = if j - tr <= kind - ph + oldr {
                                (ub - uh[j - tr]) / den
                            } else {
                                bet
                            };
                            worst_blend = worst_blend.max((1.0 - 2.0 * gam).abs());
                            let (lo, hi) = ebpts.split_at_mut((kj_u + 1) * s);
                            blend(&mut lo[kj_u * s..], gam, &hi[..s]);
                        }
                        i += 1;
                        j -= 1;
                        kj -= 1;
                    }
                }
            }
            if a != p {
                // Load the knot u_a.
                for _ in 0..ph - oldr.max(0) as usize {
                    uh[kind] = ua;
                    kind += 1;
                }
            }
            for j in lbz..=rbz {
                qw[cind * s..(cind + 1) * s].copy_from_slice(&ebpts[j * s..(j + 1) * s]);
                cind += 1;
            }
            if b < m {
                let rr = r.max(0) as usize;
                bpts[..rr * s].copy_from_slice(&next_bpts[..rr * s]);
                for j in rr..=p {
                    let src = (b - p + j) * s;
                    bpts[j * s..(j + 1) * s].copy_from_slice(&pw[src..src + s]);
                }
                a = b;
                b += 1;
                ua = ub;
            } else {
                for i in 0..=ph {
                    uh[kind + i] = ub;
                }
            }
        }
        debug_assert_eq!(cind, nh);
        let kv = KnotVector::try_new(ph, uh)?;
        // A5.9's knot-removal blends exceed 1 where knots are unevenly spaced, and at high
        // degrees that costs digits (up to 1e-10 of the size at degree 9). Iterative refinement
        // on the collocation system at the Greville abscissae (banded and totally positive, so
        // Gaussian elimination without pivoting is stable; de Boor 1976) restores them. Each
        // step is kept only while it lowers the (homogeneous) collocation residual.
        // Convex blends lose nothing; only extrapolating ones call for the refinement (which
        // works in homogeneous space and so is the weaker of the two where weights are small).
        let needs_refinement = worst_blend > 1.0 + 1e-12;
        let q = if needs_refinement {
            match s {
                2 => refine_by_collocation::<2>(c, &kv, qw),
                3 => refine_by_collocation::<3>(c, &kv, qw),
                4 => refine_by_collocation::<4>(c, &kv, qw),
                _ => refine_by_collocation::<5>(c, &kv, qw),
            }
        } else {
            qw
        };
        NurbsCurve::from_parts(c.dimension(), kv, q, c.is_rational())
    }
}

/// Up to two steps of iterative refinement of the homogeneous points `qw` (flat, stride `S`)
/// on the collocation system of `kv` at its Greville abscissae, each kept only while it lowers
/// the residual (and stays finite). Returns `qw` unchanged if the system cannot be factored.
fn refine_by_collocation<const S: usize>(
    c: &NurbsCurve,
    kv: &KnotVector,
    qw: Vec<f64>,
) -> Vec<f64> {
    let Some(sys) = Collocation::<S>::new(c, kv) else {
        return qw;
    };
    let mut q: Vec<[f64; S]> = qw
        .chunks_exact(S)
        .map(|p| std::array::from_fn(|i| p[i]))
        .collect();
    let mut r = vec![[0.0; S]; q.len()];
    let mut d = vec![[0.0; S]; q.len()];
    let mut next = vec![[0.0; S]; q.len()];
    let mut rnext = vec![[0.0; S]; q.len()];
    sys.residual(&q, &mut r);
    for _ in 0..2 {
        let rn = norm(&r);
        if rn == 0.0 {
            break;
        }
        d.copy_from_slice(&r);
        sys.lu.solve_points(&mut d);
        for ((n, a), b) in next.iter_mut().zip(&q).zip(&d) {
            *n = std::array::from_fn(|i| a[i] + b[i]);
        }
        sys.residual(&next, &mut rnext);
        if norm(&rnext) >= rn || next.iter().flatten().any(|v| !v.is_finite()) {
            break;
        }
        std::mem::swap(&mut q, &mut next);
        std::mem::swap(&mut r, &mut rnext);
    }
    q.into_flattened()
}

/// The size of a residual: its largest homogeneous coordinate (the errors of a
/// homogeneous-space solve scale with the largest homogeneous values).
fn norm<const S: usize>(r: &[[f64; S]]) -> f64 {
    r.iter().flatten().fold(0.0, |m, x| m.max(x.abs()))
}

/// The collocation system of a knot vector's B-splines at its Greville abscissae, factored,
/// with the homogeneous points (stride `S`) of the curve to reproduce at those abscissae.
struct Collocation<const S: usize> {
    ph: usize,
    /// Row k: its first column, and its `ph + 1` basis values at `vals[k (ph + 1)..]` (for
    /// the residual).
    col0: Vec<usize>,
    vals: Vec<f64>,
    lu: BandedLu,
    /// The homogeneous points of the target curve at the abscissae.
    h: Vec<[f64; S]>,
}

impl<const S: usize> Collocation<S> {
    /// `None` if a pivot vanishes (never for distinct Greville abscissae of a valid vector, by
    /// Schoenberg–Whitney, but checked rather than assumed).
    fn new(c: &NurbsCurve, kv: &KnotVector) -> Option<Self> {
        let ph = kv.degree();
        let tau = kv.as_slice();
        let m = kv.control_point_count();
        let (p, u, pw) = (c.degree(), c.knots().as_slice(), c.homogeneous_points());
        let (a, b) = c.domain();
        let mut lu = BandedLu::zeros(m, ph);
        let mut h = vec![[0.0; S]; m];
        let mut col0 = Vec::with_capacity(m);
        let mut vals = vec![0.0; m * (ph + 1)];
        for (k, (hk, nb)) in h.iter_mut().zip(vals.chunks_exact_mut(ph + 1)).enumerate() {
            let g = (tau[k + 1..=k + ph].iter().sum::<f64>() / ph as f64).clamp(a, b);
            let span = kv.find_span(g);
            basis_funs(tau, span, g, ph, nb);
            if !lu.set_row(k, span - ph, nb) {
                return None;
            }
            col0.push(span - ph);
            let sp = c.knots().find_span(g);
            let mut no = [0.0; ORDER_MAX];
            basis_funs(u, sp, g, p, &mut no);
            for (i, &v) in no[..=p].iter().enumerate() {
                let src = &pw[(sp - p + i) * S..(sp - p + i + 1) * S];
                for (x, y) in hk.iter_mut().zip(src) {
                    *x += v * y;
                }
            }
        }
        Some(Collocation {
            ph,
            col0,
            vals,
            lu: lu.factor()?,
            h,
        })
    }

    /// `out = h - A q`.
    fn residual(&self, q: &[[f64; S]], out: &mut [[f64; S]]) {
        let w = self.ph + 1;
        for (((rk, hk), &c0), nb) in out
            .iter_mut()
            .zip(&self.h)
            .zip(&self.col0)
            .zip(self.vals.chunks_exact(w))
        {
            let mut x = *hk;
            for (&v, y) in nb.iter().zip(&q[c0..c0 + w]) {
                for i in 0..S {
                    x[i] -= v * y[i];
                }
            }
            *rk = x;
        }
    }
}
