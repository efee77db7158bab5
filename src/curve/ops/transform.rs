//! Reversal and affine reparameterization.

use crate::basis::KnotVector;
use crate::curve::NurbsCurve;
use crate::error::{Error, Result};

impl NurbsCurve {
    /// The curve traversed backwards over the same domain `[a, b]`: knots
    /// `u'_i = a + b - u_{m-i}` and control points in reverse order, so `C'(t) = C(a + b - t)`.
    pub fn reverse(&self) -> Result<NurbsCurve> {
        let (a, b) = self.domain();
        let s = self.dimension() + 1;
        // The domain ends map exactly onto each other, so the domain is exactly [a, b].
        let knots: Vec<f64> = self
            .knots()
            .as_slice()
            .iter()
            .rev()
            .map(|&u| {
                if u == a {
                    b
                } else if u == b {
                    a
                } else {
                    a + b - u
                }
            })
            .collect();
        let pts: Vec<f64> = self
            .homogeneous_points()
            .chunks_exact(s)
            .rev()
            .flatten()
            .copied()
            .collect();
        let kv = KnotVector::try_new(self.degree(), knots)?;
        NurbsCurve::from_parts(self.dimension(), kv, pts, self.is_rational())
    }

    /// The same curve with its domain mapped affinely onto `[start, end]`:
    /// `u' = start + (u - a) (end - start) / (b - a)`. The control points are unchanged.
    ///
    /// Errors: `start >= end` or either not finite ([`Error::InvalidArgument`]).
    pub fn reparameterize(&self, start: f64, end: f64) -> Result<NurbsCurve> {
        if !(start.is_finite() && end.is_finite() && start < end) {
            return Err(Error::InvalidArgument(format!(
                "new domain [{start:?}, {end:?}] is not a finite, non-empty interval"
            )));
        }
        let (a, b) = self.domain();
        let scale = (end - start) / (b - a);
        let knots: Vec<f64> = self
            .knots()
            .as_slice()
            .iter()
            .map(|&u| {
                // Exact at the domain ends so the new domain is exactly [start, end].
                if u == a {
                    start
                } else if u == b {
                    end
                } else {
                    start + (u - a) * scale
                }
            })
            .collect();
        let kv = KnotVector::try_new(self.degree(), knots)?;
        NurbsCurve::from_parts(
            self.dimension(),
            kv,
            self.homogeneous_points().to_vec(),
            self.is_rational(),
        )
    }
}
