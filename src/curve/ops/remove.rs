//! Knot removal with a tolerance (Tiller 1992; The NURBS Book A5.8).

use super::point;
use crate::basis::KnotVector;
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};

/// The result of [`NurbsCurve::remove_knot`].
#[derive(Debug, Clone)]
pub struct KnotRemoval {
    /// The curve with the knot removed `removed` times (a copy of the input if 0).
    pub curve: NurbsCurve,
    /// How many times the knot was removed (at most the number requested).
    pub removed: usize,
    /// The largest distance between the input and the result, measured at 32 parameters per
    /// span of the input and at every knot; 0 when nothing was removed.
    pub error: f64,
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

impl NurbsCurve {
    /// Removes the interior knot `u` up to `times` times while the curve moves by at most
    /// `tol` (Euclidean). Each removal is kept only if the two solutions of the removal
    /// equations agree within the homogeneous tolerance `tol · w_min / (1 + |P|_max)`, which
    /// bounds the deviation of the curve by `tol` (The NURBS Book eq. 5.30). Stops at the first
    /// removal that fails; the achieved deviation is returned.
    ///
    /// Errors: `tol` not positive and finite ([`Error::InvalidTolerance`]); `u` not an interior
    /// knot ([`Error::KnotNotFound`]); `times` above its multiplicity
    /// ([`Error::MultiplicityExceeded`]).
    pub fn remove_knot(&self, u: f64, times: usize, tol: f64) -> Result<KnotRemoval> {
        let mut times = times;
        loop {
            let r = self.remove_knot_once(u, times, tol)?;
            // The homogeneous criterion bounds the deviation; the sampled check guards the
            // bound against rounding, retrying with one removal fewer if it is exceeded.
            if r.error <= tol || r.removed == 0 {
                return Ok(r);
            }
            times = r.removed - 1;
        }
    }

    fn remove_knot_once(&self, u: f64, times: usize, tol: f64) -> Result<KnotRemoval> {
        if !(tol > 0.0 && tol.is_finite()) {
            return Err(Error::InvalidTolerance { value: tol });
        }
        let (a, b) = self.domain();
        let mult = self.knots().multiplicity(u);
        if !(u > a && u < b) || mult == 0 {
            return Err(Error::KnotNotFound { value: u });
        }
        if times > mult {
            return Err(Error::MultiplicityExceeded {
                value: u,
                multiplicity: mult,
                requested: times,
            });
        }
        let p = self.degree();
        let s = self.dimension() + 1;
        let d = self.dimension();
        let uk = self.knots().as_slice();
        let mut pw = self.homogeneous_points().to_vec();
        let w_min = pw
            .chunks_exact(s)
            .map(|h| h[d])
            .fold(f64::INFINITY, f64::min);
        let p_max = self
            .control_points()
            .chunks_exact(d)
            .map(|q| q.iter().map(|x| x * x).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        let tolh = tol * w_min / (1.0 + p_max);
        // Book notation: r = index of the last copy of u, s_m = multiplicity.
        let r = uk.iter().rposition(|&k| k == u).expect("u is a knot");
        let sm = mult;
        let ord = p + 1;
        let fout = (2 * r - sm - p) / 2;
        let mut last = r - sm;
        let mut first = r - p;
        let mut temp = vec![0.0; (2 * p + 1) * s];
        let mut t = 0;
        while t < times {
            let off = first - 1;
            temp[..s].copy_from_slice(point(&pw, s, off));
            temp[(last + 1 - off) * s..(last + 2 - off) * s].copy_from_slice(point(
                &pw,
                s,
                last + 1,
            ));
            let (mut i, mut j) = (first, last);
            let (mut ii, mut jj) = (1usize, last - off);
            while j as isize - i as isize > t as isize {
                let alfi = (u - uk[i]) / (uk[i + ord + t] - uk[i]);
                let alfj = (u - uk[j - t]) / (uk[j + ord] - uk[j - t]);
                for c in 0..s {
                    temp[ii * s + c] =
                        (pw[i * s + c] - (1.0 - alfi) * temp[(ii - 1) * s + c]) / alfi;
                    temp[jj * s + c] =
                        (pw[j * s + c] - alfj * temp[(jj + 1) * s + c]) / (1.0 - alfj);
                }
                i += 1;
                ii += 1;
                j -= 1;
                jj -= 1;
            }
            let removable = if (j as isize - i as isize) < t as isize {
                dist(point(&temp, s, ii - 1), point(&temp, s, jj + 1)) <= tolh
            } else {
                let alfi = (u - uk[i]) / (uk[i + ord + t] - uk[i]);
                let blend: Vec<f64> = (0..s)
                    .map(|c| {
                        alfi * temp[(ii + t + 1) * s + c] + (1.0 - alfi) * temp[(ii - 1) * s + c]
                    })
                    .collect();
                dist(point(&pw, s, i), &blend) <= tolh
            };
            // A removal that would need a zero or negative weight is no removal: the result
            // would not be a valid NURBS (its curve has poles), whatever the tolerance.
            let weights_ok = {
                let (mut i, mut j) = (first, last);
                let mut ok = true;
                while j as isize - i as isize > t as isize {
                    for idx in [i - off, j - off] {
                        let w = temp[idx * s + d];
                        ok &= w > 0.0 && w.is_finite();
                    }
                    i += 1;
                    j -= 1;
                }
                ok
            };
            if !removable || !weights_ok {
                break;
            }
            let (mut i, mut j) = (first, last);
            while j as isize - i as isize > t as isize {
                let (ti, tj) = (i - off, j - off);
                pw[i * s..(i + 1) * s].copy_from_slice(point(&temp, s, ti));
                pw[j * s..(j + 1) * s].copy_from_slice(point(&temp, s, tj));
                i += 1;
                j -= 1;
            }
            first -= 1;
            last += 1;
            t += 1;
        }
        if t == 0 {
            return Ok(KnotRemoval {
                curve: self.clone(),
                removed: 0,
                error: 0.0,
            });
        }
        let mut knots = uk.to_vec();
        knots.drain(r + 1 - t..=r);
        let n = self.control_point_count();
        let (mut i, mut j) = (fout, fout);
        for k in 1..t {
            if k % 2 == 1 {
                i += 1;
            } else {
                j -= 1;
            }
        }
        // Points i+1..n shift down to j.., dropping t points.
        pw.copy_within((i + 1) * s..n * s, j * s);
        pw.truncate((n - t) * s);
        let kv = KnotVector::try_new(p, knots)?;
        let curve = NurbsCurve::from_parts(d, kv, pw, self.is_rational())?;
        let error = self.max_distance_to(&curve)?;
        Ok(KnotRemoval {
            curve,
            removed: t,
            error,
        })
    }

    /// Largest distance between `self` and `other` (same domain) at 32 parameters per span of
    /// `self` and at every knot.
    pub(crate) fn max_distance_to(&self, other: &NurbsCurve) -> Result<f64> {
        let d = self.dimension();
        let br = self.knots().breakpoints();
        let mut ts = Vec::with_capacity(br.len() * 32);
        for w in br.windows(2) {
            ts.extend((0..32).map(|i| w[0] + (w[1] - w[0]) * i as f64 / 32.0));
        }
        ts.push(br[br.len() - 1]);
        let mut a = vec![0.0; ts.len() * d];
        let mut b = vec![0.0; ts.len() * d];
        self.evaluate_many_into(&ts, &mut a)?;
        other.evaluate_many_into(&ts, &mut b)?;
        Ok(a.chunks_exact(d)
            .zip(b.chunks_exact(d))
            .map(|(x, y)| dist(x, y))
            .fold(0.0, f64::max))
    }
}
