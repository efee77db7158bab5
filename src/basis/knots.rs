//! Validated knot vectors and span lookup.
//!
//! A knot vector `u_0 <= … <= u_m` for degree `p` and `n = m - p` control points has the
//! parametric domain `[u_p, u_n]` (The NURBS Book §2.2). Clamped (end multiplicity `p + 1`) and
//! unclamped vectors are both accepted.
//!
//! **Span convention.** For `t` in `[u_p, u_n)` the span is the largest `i` in `p..n` with
//! `u_i <= t`, i.e. the *right-hand* span: at an interior knot (of any multiplicity up to `p`)
//! evaluation uses the piece to the right, so a derivative that is discontinuous there is
//! returned as its right-hand limit. At `t = u_n` (the domain end) the span is the last
//! non-empty one, giving the left-hand limit.

use super::intervals::IntervalIndex;
use crate::error::{Error, InputKind, Result};
use crate::limits::MAX_DEGREE;

/// A validated, non-decreasing knot vector together with its degree.
///
/// Invariants (checked by [`KnotVector::try_new`]): `1 <= degree <= MAX_DEGREE`, at least
/// `2 (degree + 1)` knots, all finite, non-decreasing, each interior value of multiplicity at most
/// `degree`, the first and last values of multiplicity at most `degree + 1`, and a non-empty
/// domain.
#[derive(Debug, Clone, PartialEq)]
pub struct KnotVector {
    knots: Vec<f64>,
    degree: usize,
    /// The distinct knot values of the domain `[u_p, u_n]`, indexed for O(1) lookup.
    intervals: IntervalIndex,
    /// Span (knot index) of each interval: the largest `i < n` with `u_i` = the interval start.
    interval_span: Vec<u32>,
}

impl KnotVector {
    /// Validates `knots` for `degree`. Never sorts or otherwise repairs the input.
    pub fn try_new(degree: usize, knots: Vec<f64>) -> Result<Self> {
        if degree == 0 || degree > MAX_DEGREE {
            return Err(Error::InvalidDegree { degree });
        }
        let min_len = 2 * (degree + 1);
        if knots.len() < min_len {
            return Err(Error::TooFewControlPoints {
                needed: degree + 1,
                found: knots.len().saturating_sub(degree + 1),
            });
        }
        // One branch-free scan settles the common case (finite and non-decreasing); only a
        // failing vector walks the ordered checks, which name the first offending knot.
        let ordered = knots.windows(2).fold(knots[0].is_finite(), |ok, w| {
            ok & w[1].is_finite() & (w[0] <= w[1])
        });
        if !ordered {
            Self::first_invalid(degree, &knots)?;
        }
        Self::from_ordered(degree, knots)
    }

    /// A vector known to be finite and non-decreasing, with at least `2 (degree + 1)` knots and
    /// a valid degree: for knots merged from a valid vector and sorted insertions inside its
    /// domain (knot refinement), where those properties and the (unchanged) domain hold by
    /// construction. The multiplicities are still checked, with the errors of
    /// [`KnotVector::try_new`].
    pub(crate) fn from_ordered(degree: usize, knots: Vec<f64>) -> Result<Self> {
        debug_assert!((1..=MAX_DEGREE).contains(&degree) && knots.len() >= 2 * (degree + 1));
        debug_assert!(knots.iter().all(|k| k.is_finite()));
        debug_assert!(knots.windows(2).all(|w| w[0] <= w[1]));
        // In a sorted vector an interior value repeats more than `degree` times exactly where
        // `u_i = u_{i+degree}` with `u_i` not an end value, and an end value more than
        // `degree + 1` times where `u_0 = u_{degree+1}` or `u_m = u_{m-degree-1}`: a
        // vectorisable count, with the ordered scan only to name the offender.
        let (first, last) = (knots[0], knots[knots.len() - 1]);
        let interior = knots
            .iter()
            .zip(&knots[degree..])
            .filter(|&(&a, &b)| (a == b) & (a != first) & (a != last))
            .count();
        let ends = knots[0] == knots[degree + 1] || last == knots[knots.len() - degree - 2];
        if interior > 0 || ends {
            Self::first_invalid(degree, &knots)?;
        }
        let n = knots.len() - degree - 1;
        let (start, end) = (knots[degree], knots[n]);
        if end <= start {
            return Err(Error::EmptyDomain { start, end });
        }
        if n > u32::MAX as usize {
            return Err(Error::SizeOverflow {
                what: "knot vector",
            });
        }
        let mut breaks = Vec::with_capacity(n - degree + 1);
        let mut interval_span = Vec::with_capacity(n - degree);
        for i in degree..n {
            if knots[i] < knots[i + 1] {
                breaks.push(knots[i]);
                interval_span.push(i as u32);
            }
        }
        breaks.push(end);
        Ok(KnotVector {
            knots,
            degree,
            intervals: IntervalIndex::new(breaks),
            interval_span,
        })
    }

    /// The first violated rule among finiteness, order and multiplicity, in that order, as the
    /// error [`KnotVector::try_new`] reports.
    fn first_invalid(degree: usize, knots: &[f64]) -> Result<()> {
        if let Some((index, &value)) = knots.iter().enumerate().find(|(_, k)| !k.is_finite()) {
            return Err(Error::NonFinite {
                kind: InputKind::Knot,
                index,
                value,
            });
        }
        if let Some(index) = (1..knots.len()).find(|&i| knots[i] < knots[i - 1]) {
            return Err(Error::KnotsDecreasing {
                index,
                previous: knots[index - 1],
                value: knots[index],
            });
        }
        let first = knots[0];
        let last = knots[knots.len() - 1];
        let mut i = 0;
        while i < knots.len() {
            let value = knots[i];
            let mut j = i + 1;
            while j < knots.len() && knots[j] == value {
                j += 1;
            }
            let multiplicity = j - i;
            let max = if value == first || value == last {
                degree + 1
            } else {
                degree
            };
            if multiplicity > max {
                return Err(Error::KnotMultiplicity {
                    index: i,
                    value,
                    multiplicity,
                    max,
                });
            }
            i = j;
        }
        Ok(())
    }

    /// Right-hand span by binary search (reference implementation; The NURBS Book A2.1 with the
    /// right-hand convention at repeated knots).
    #[cfg(test)]
    fn span_by_search(&self, t: f64) -> usize {
        span_by_search(&self.knots, self.degree, t)
    }

    /// The degree the vector was validated for.
    #[inline]
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The knots.
    #[inline]
    pub fn as_slice(&self) -> &[f64] {
        &self.knots
    }

    /// Number of knots.
    #[inline]
    pub fn len(&self) -> usize {
        self.knots.len()
    }

    /// Always false: a validated vector has at least `2 (degree + 1)` knots.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.knots.is_empty()
    }

    /// Number of control points this vector supports: `len - degree - 1`.
    #[inline]
    pub fn control_point_count(&self) -> usize {
        self.knots.len() - self.degree - 1
    }

    /// The parametric domain `[u_p, u_n]`.
    #[inline]
    pub fn domain(&self) -> (f64, f64) {
        (
            self.knots[self.degree],
            self.knots[self.control_point_count()],
        )
    }

    /// Whether `t` lies in the (closed) domain; NaN is never in it.
    #[inline]
    pub fn contains(&self, t: f64) -> bool {
        let (a, b) = self.domain();
        t >= a && t <= b
    }

    /// Checks that `t` is a valid evaluation parameter. Parameters are never clamped.
    #[inline]
    pub fn check_parameter(&self, t: f64) -> Result<()> {
        if self.contains(t) {
            Ok(())
        } else {
            let (start, end) = self.domain();
            Err(Error::ParameterOutOfDomain { t, start, end })
        }
    }

    /// The span index `i` (`p <= i < n`) with `u_i <= t < u_{i+1}` (right-hand convention), or
    /// the last non-empty span at the domain end. `t` must lie in the domain.
    #[inline(always)]
    pub fn find_span(&self, t: f64) -> usize {
        debug_assert!(self.contains(t));
        self.interval_span[self.intervals.locate(t)] as usize
    }

    /// The index of the non-empty span containing `t` among the domain's intervals
    /// (same convention as [`KnotVector::find_span`]). `t` must lie in the domain.
    #[inline(always)]
    pub fn find_interval(&self, t: f64) -> usize {
        debug_assert!(self.contains(t));
        self.intervals.locate(t)
    }

    /// The distinct knot values in the domain, `u_p = b_0 < … < b_m = u_n`.
    #[inline]
    pub fn breakpoints(&self) -> &[f64] {
        self.intervals.breaks()
    }

    /// The span (knot index) of interval `j`.
    #[inline]
    pub fn interval_span(&self, j: usize) -> usize {
        self.interval_span[j] as usize
    }

    /// Multiplicity of the value `t` in the vector (0 if it is not a knot).
    pub fn multiplicity(&self, t: f64) -> usize {
        self.knots.iter().filter(|&&k| k == t).count()
    }

    /// Whether the vector is clamped at both ends (`p + 1` equal knots at each end).
    pub fn is_clamped(&self) -> bool {
        let p = self.degree;
        let k = &self.knots;
        let m = k.len() - 1;
        k[..=p].iter().all(|&x| x == k[0]) && k[m - p..].iter().all(|&x| x == k[m])
    }
}

/// The span of `t` in a raw knot slice for degree `p`, by binary search, with the convention of
/// [`KnotVector::find_span`] (right-hand inside, last non-empty span at the domain end). For
/// vectors in the making, where building the O(1) index would cost more than the lookup.
pub(crate) fn span_by_search(knots: &[f64], p: usize, t: f64) -> usize {
    let n = knots.len() - p - 1;
    if t >= knots[n] {
        return (p..n).rev().find(|&i| knots[i] < knots[i + 1]).unwrap_or(p);
    }
    // Largest i with u_i <= t, restricted to p..n.
    knots[..n]
        .partition_point(|&k| k <= t)
        .saturating_sub(1)
        .clamp(p, n - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kv(p: usize, k: &[f64]) -> Result<KnotVector> {
        KnotVector::try_new(p, k.to_vec())
    }

    /// The vectorised multiplicity count of `from_ordered` against the ordered scan, on sorted
    /// vectors drawn from few values (so runs of every length occur, at the ends and inside).
    #[test]
    fn from_ordered_matches_ordered_scan() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for _ in 0..20000 {
            let p = 1 + (next() % 4) as usize;
            let len = 2 * (p + 1) + (next() % 8) as usize;
            let mut k: Vec<f64> = (0..len).map(|_| (next() % 5) as f64).collect();
            k.sort_by(f64::total_cmp);
            let fast = KnotVector::from_ordered(p, k.clone()).map(|_| ());
            let reference = KnotVector::first_invalid(p, &k).and_then(|()| {
                let n = k.len() - p - 1;
                if k[n] <= k[p] {
                    Err(Error::EmptyDomain {
                        start: k[p],
                        end: k[n],
                    })
                } else {
                    Ok(())
                }
            });
            assert_eq!(format!("{fast:?}"), format!("{reference:?}"), "{k:?} p={p}");
        }
    }

    #[test]
    fn rejects_each_invalid_form() {
        assert!(matches!(
            kv(0, &[0., 1.]),
            Err(Error::InvalidDegree { degree: 0 })
        ));
        assert!(matches!(
            kv(26, &[0.; 60]),
            Err(Error::InvalidDegree { degree: 26 })
        ));
        assert!(matches!(
            kv(2, &[0., 0., 1., 1.]),
            Err(Error::TooFewControlPoints { .. })
        ));
        assert!(matches!(
            kv(1, &[0., f64::NAN, 1., 2.]),
            Err(Error::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            kv(1, &[0., 1., 0.5, 2.]),
            Err(Error::KnotsDecreasing { index: 2, .. })
        ));
        assert!(matches!(
            kv(2, &[0., 0., 0., 0.5, 0.5, 0.5, 1., 1., 1.]),
            Err(Error::KnotMultiplicity {
                index: 3,
                multiplicity: 3,
                max: 2,
                ..
            })
        ));
        assert!(matches!(
            kv(1, &[0., 0., 0., 1., 1.]),
            Err(Error::KnotMultiplicity {
                index: 0,
                multiplicity: 3,
                max: 2,
                ..
            })
        ));
        assert!(matches!(
            kv(1, &[0., 1., 1., 2.]),
            Err(Error::KnotMultiplicity { .. }) | Err(Error::EmptyDomain { .. })
        ));
        assert!(matches!(
            kv(2, &[0., 1., 2., 2., 3., 4.]),
            Err(Error::EmptyDomain { .. })
        ));
    }

    /// The accelerated lookup agrees with binary search everywhere, including at every knot
    /// (right-hand), just either side of every knot, and at the domain end (left-hand).
    #[test]
    fn span_lookup_matches_search_at_knots() {
        let k = [0., 0., 0., 0.1, 0.1, 0.25, 0.7, 0.7, 0.9, 1., 1., 1.];
        let v = kv(2, &k).unwrap();
        let (a, b) = v.domain();
        let mut ts: Vec<f64> = (0..=1000)
            .map(|i| a + (b - a) * i as f64 / 1000.0)
            .collect();
        for &x in &k {
            ts.extend([x, x.next_down(), x.next_up()]);
        }
        for t in ts.into_iter().filter(|&t| v.contains(t)) {
            let s = v.find_span(t);
            assert_eq!(s, v.span_by_search(t), "t = {t}");
            assert!(v.as_slice()[s] <= t);
            if t < b {
                assert!(t < v.as_slice()[s + 1]);
            } else {
                assert!(v.as_slice()[s] < v.as_slice()[s + 1]);
            }
        }
        assert_eq!(v.find_span(0.1), 4);
        assert_eq!(v.find_span(0.7), 7);
        assert_eq!(v.find_span(1.0), 8);
    }

    /// Knots a few ulps apart and a long gap stress the bucket rounding.
    #[test]
    fn span_lookup_with_clustered_knots() {
        let c = 0.3f64;
        let mut k = vec![0., 0., 0., 0.];
        k.extend([c, c.next_up(), c.next_up().next_up(), 0.30000001, 0.9]);
        k.extend([1., 1., 1., 1.]);
        let v = kv(3, &k).unwrap();
        let mut ts: Vec<f64> = (0..=10000).map(|i| i as f64 / 10000.0).collect();
        for &x in &k {
            ts.extend([x, x.next_down(), x.next_up()]);
        }
        for t in ts.into_iter().filter(|&t| v.contains(t)) {
            assert_eq!(v.find_span(t), v.span_by_search(t), "t = {t:e}");
        }
    }

    #[test]
    fn span_lookup_unclamped_with_repeated_domain_end() {
        // n = 5, domain [u2, u5] = [2, 4]; u4 = u5 = 4 so the last non-empty span is 3.
        let v = kv(2, &[0., 1., 2., 3., 4., 4., 5., 6.]).unwrap();
        assert_eq!(v.domain(), (2.0, 4.0));
        assert_eq!(v.find_span(4.0), 3);
        assert_eq!(v.find_span(2.0), 2);
        assert_eq!(v.find_span(3.0), 3);
        assert!(!v.is_clamped());
    }
}
