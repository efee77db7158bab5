//! Parallel writes into the rows of flat arrays: the refinement of a level writes, for each
//! parent component, a contiguous run of child entries (the child faces of a face, the
//! incidences of a child vertex), so the runs of consecutive components can be filled by
//! separate tasks without sharing anything. Fresh memory faults in on first write, and those
//! faults, which dominate the refinement of large meshes, then also run in parallel.

use std::ops::Range;

#[cfg(feature = "parallel")]
use rayon::prelude::*;

/// Components per task.
#[cfg(feature = "parallel")]
const CHUNK: usize = 2048;

/// For every component `r` in `rows`, runs `f(r, a_row, b_row)` where `a_row` is
/// `a[start(r)..start(r + 1)]` and `b_row` the same range of `b` (or empty when `b` is
/// empty). `start` must be non-decreasing over `rows.start..=rows.end`, and the two
/// slices must start at `start(rows.start)` (they hold exactly the rows given).
pub fn for_rows2<A: Send, B: Send>(
    rows: Range<usize>,
    start: impl Fn(usize) -> usize + Sync,
    a: &mut [A],
    b: &mut [B],
    f: impl Fn(usize, &mut [A], &mut [B]) + Sync,
) {
    let first = start(rows.start);
    let with_b = !b.is_empty();
    let start_b = |r: usize| if with_b { start(r) } else { first };
    for_row_pairs(rows, &start, start_b, a, b, f);
}

/// As [`for_rows2`] with rows of `b` of their own: `b_row` is `b[start_b(r)..start_b(r +
/// 1)]` (e.g. the faces and the edges around each vertex).
pub fn for_row_pairs<A: Send, B: Send>(
    rows: Range<usize>,
    start_a: impl Fn(usize) -> usize + Sync,
    start_b: impl Fn(usize) -> usize + Sync,
    a: &mut [A],
    b: &mut [B],
    f: impl Fn(usize, &mut [A], &mut [B]) + Sync,
) {
    let run = |chunk: Range<usize>, a: &mut [A], b: &mut [B]| {
        let (first_a, first_b) = (start_a(chunk.start), start_b(chunk.start));
        for r in chunk {
            let (sa, ea) = (start_a(r) - first_a, start_a(r + 1) - first_a);
            let (sb, eb) = (start_b(r) - first_b, start_b(r + 1) - first_b);
            f(r, &mut a[sa..ea], &mut b[sb..eb]);
        }
    };
    #[cfg(feature = "parallel")]
    {
        if rows.len() > CHUNK {
            let mut parts = Vec::with_capacity(rows.len().div_ceil(CHUNK));
            let (mut a, mut b) = (a, b);
            let mut r = rows.start;
            while r < rows.end {
                let next = (r + CHUNK).min(rows.end);
                let (ha, ta) = std::mem::take(&mut a).split_at_mut(start_a(next) - start_a(r));
                let (hb, tb) = std::mem::take(&mut b).split_at_mut(start_b(next) - start_b(r));
                parts.push((r..next, ha, hb));
                a = ta;
                b = tb;
                r = next;
            }
            parts
                .into_par_iter()
                .for_each(|(chunk, a, b)| run(chunk, a, b));
            return;
        }
    }
    run(rows, a, b);
}

/// `f(i, &mut a[i], &mut b[i])` for every element of two arrays of the same length, by
/// parallel tasks.
pub fn for_each2<A: Send, B: Send>(
    a: &mut [A],
    b: &mut [B],
    f: impl Fn(usize, &mut A, &mut B) + Sync,
) {
    debug_assert_eq!(a.len(), b.len());
    for_rows2(
        0..a.len(),
        |i| i,
        a,
        b,
        |i, x, y| f(i, &mut x[0], &mut y[0]),
    );
}

/// [`for_rows2`] for one array.
pub fn for_rows<A: Send>(
    rows: Range<usize>,
    start: impl Fn(usize) -> usize + Sync,
    a: &mut [A],
    f: impl Fn(usize, &mut [A]) + Sync,
) {
    for_rows2(rows, start, a, &mut [] as &mut [u8], |r, a, _| f(r, a));
}

/// `(0..n).map(f)` collected into a vector, in parallel chunks.
pub fn collect<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "parallel")]
    {
        if n > CHUNK {
            return (0..n).into_par_iter().with_min_len(CHUNK).map(f).collect();
        }
    }
    (0..n).map(f).collect()
}
