//! O(1) location of a parameter among strictly increasing breakpoints.
//!
//! Binary search costs a dozen unpredictable branches per query when queries come in random
//! order. Here the range is cut into uniform buckets (about four per interval); bucket `k`
//! stores the first interval `j` with `bucket(b_{j+1}) >= k`. Because `bucket` is monotone,
//! every `t` with `bucket(t) = k` lies in interval `j` or later, so a lookup reads one table
//! entry and walks forward over the (usually zero) breakpoints left in the bucket. Correctness
//! never depends on how the bucket arithmetic rounds, since the same function builds the table
//! and answers queries.

/// Breakpoints `b_0 < b_1 < … < b_m` and the bucket table over `[b_0, b_m]`.
#[derive(Debug, Clone, PartialEq)]
pub struct IntervalIndex {
    breaks: Vec<f64>,
    table: Vec<u32>,
    scale: f64,
}

impl IntervalIndex {
    /// Builds the index. `breaks` must be strictly increasing with at least two values and at
    /// most `u32::MAX` intervals (the caller validates).
    pub fn new(breaks: Vec<f64>) -> Self {
        debug_assert!(breaks.len() >= 2 && breaks.windows(2).all(|w| w[0] < w[1]));
        let intervals = breaks.len() - 1;
        let mut buckets = (4 * intervals).clamp(1, 1 << 22);
        let mut scale = buckets as f64 / (breaks[intervals] - breaks[0]);
        if !scale.is_finite() {
            // A range so short (below ~1e-302) that the scale overflows: one bucket, and the
            // lookup walks the breakpoints. Correct, merely linear, for such ranges.
            buckets = 1;
            scale = 0.0;
        }
        // One spare entry: for `t` in the range, `(t - b_0) * scale` is at most
        // `buckets (1 + 2 eps) < buckets + 1`, so `bucket(t) <= buckets` without clamping.
        let mut index = IntervalIndex {
            scale,
            table: vec![0; buckets + 1],
            breaks,
        };
        // Interval j owns the buckets up to that of its right end; the last one the rest.
        let mut next = 0usize;
        for j in 0..intervals - 1 {
            let reach = index.bucket(index.breaks[j + 1]);
            if reach >= next {
                index.table[next..=reach].fill(j as u32);
                next = reach + 1;
            }
        }
        index.table[next..].fill((intervals - 1) as u32);
        index
    }

    /// The bucket of `t` in `[b_0, b_m]`: in `0..=buckets`, an index of the table.
    /// Conversion through `i64` is one instruction on x86-64, unlike the saturating
    /// conversion to `usize`; `t >= b_0` keeps it non-negative.
    #[inline(always)]
    fn bucket(&self, t: f64) -> usize {
        ((t - self.breaks[0]) * self.scale) as i64 as usize
    }

    /// The breakpoints.
    #[inline]
    pub fn breaks(&self) -> &[f64] {
        &self.breaks
    }

    /// Number of intervals.
    #[inline]
    pub fn len(&self) -> usize {
        self.breaks.len() - 1
    }

    /// Always false (at least one interval).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.breaks.len() < 2
    }

    /// The interval `j` with `b_j <= t < b_{j+1}`, or the last interval for `t >= b_m`.
    /// `t` must not be below `b_0` or NaN.
    #[inline(always)]
    pub fn locate(&self, t: f64) -> usize {
        let last = self.breaks.len() - 2;
        if t >= self.breaks[last + 1] {
            return last;
        }
        let mut j = self.table[self.bucket(t)] as usize;
        // One branch-free step covers nearly every query, so random query orders cost no
        // mispredictions; the loop (stopping by `j = last` because `b_{last+1} > t`) only runs
        // for buckets holding several breakpoints.
        j += (self.breaks[j + 1] <= t) as usize;
        while self.breaks[j + 1] <= t {
            j += 1;
        }
        j
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn by_search(b: &[f64], t: f64) -> usize {
        let m = b.len() - 1;
        if t >= b[m] {
            return m - 1;
        }
        b.partition_point(|&x| x <= t) - 1
    }

    /// Agreement with binary search at, just below and just above every breakpoint, on a
    /// uniform grid, with breakpoints a few ulps apart and with long gaps.
    #[test]
    fn matches_binary_search() {
        let c = 0.3f64;
        let sets: Vec<Vec<f64>> = vec![
            vec![0.0, 1.0],
            vec![0.0, 0.1, 0.25, 0.7, 0.9, 1.0],
            vec![
                -2.0,
                c,
                c.next_up(),
                c.next_up().next_up(),
                0.30000001,
                0.9,
                1e3,
            ],
            (0..1000).map(|i| (i as f64).powi(3)).collect(),
            // A range whose bucket scale would overflow.
            vec![0.0, 3e-321, 6e-321, 1e-320],
        ];
        for b in sets {
            let idx = IntervalIndex::new(b.clone());
            let (lo, hi) = (b[0], b[b.len() - 1]);
            let mut ts: Vec<f64> = (0..=5000)
                .map(|i| lo + (hi - lo) * i as f64 / 5000.0)
                .collect();
            for &x in &b {
                ts.extend([x, x.next_down(), x.next_up()]);
            }
            for t in ts.into_iter().filter(|&t| t >= lo && t <= hi) {
                assert_eq!(idx.locate(t), by_search(&b, t), "t = {t:e}");
            }
        }
    }
}
