//! Stencil tables: every refined (or limit) point of a level as a weighted sum of the BASE
//! control vertices (OpenSubdiv's `Far::StencilTableFactory` with factorized intermediate
//! levels). Once built, a table turns new base positions into refined points with one
//! sparse product, without the topology.
//!
//! Tables are composed level by level from the same masks as [`primvar`]: the stencil of a
//! child point is the sum, over its mask's sources, of the mask weight times the source's
//! stencil (a parent vertex's, or a face point's of the same child level). As in
//! `Far::StencilBuilder`, terms with a zero mask weight are skipped, duplicate base indices
//! are merged in order of first appearance, and weights that cancel to zero are kept, so each
//! row holds OpenSubdiv's entries in OpenSubdiv's order, accumulated in the same order
//! (checked entry by entry against `Far::StencilTableFactoryReal<double>` in cpp-tests).
//!
//! From level 2 on (level 1 too for quad splits, and limit tables from level 1), when the
//! faces of the mesh share few neighbourhoods (on average at least 16 faces per
//! neighbourhood, as on regular regions; `hull_stencil.rs`), the table is instead copied from
//! per-face templates: each neighbourhood is refined alone once and its rows mapped to every
//! face that has it. The result is the same table, bit for bit; only the work differs.

#[cfg(feature = "parallel")]
use rayon::prelude::*;

use crate::error::{Error, InputKind, Result};
use crate::subdiv::marks::Marks;
use crate::subdiv::primvar::{self, LimitKind, Source, Work};
use crate::subdiv::refine::Split;
use crate::subdiv::refiner::Refiner;
use crate::subdiv::topo::Level;

/// Rows per parallel task.
const ROWS: usize = 1024;

/// Points as sparse combinations of control vertices, in compressed-row form: the stencil
/// of point `i` has indices `indices[offsets[i]..offsets[i + 1]]` with the parallel weights.
///
/// The rows are valid by construction (offsets from 0 to the entry count, non-decreasing,
/// indices below the control vertex count, finite weights), so applying a table checks only
/// the data.
///
/// A table built level by level keeps its rows in the blocks of consecutive rows that the
/// parallel tasks built (each with offsets from 0) rather than in one array as OpenSubdiv's
/// does: copying them into one array wrote the table a second time (a sixth of a level-1
/// build) and held both copies at the peak. Applying, reading a stencil and copying the rows
/// out (as the C ABI does) work on the blocks; [`StencilTable::offsets`] and the other slices
/// of the whole table are assembled once, on the first request.
#[derive(Debug, Clone)]
pub struct StencilTable {
    pub(crate) control_vertices: usize,
    /// At least one block; none empty unless it is the only one.
    blocks: Vec<Part>,
    /// The first row of each block, then the row count.
    row_starts: Vec<usize>,
    /// The first entry of each block, then the entry count.
    entry_starts: Vec<usize>,
    /// The rows as one block, when there are several.
    flat: std::sync::OnceLock<Part>,
}

/// Limit stencils of the last level's vertices: positions and the two tangents, each over
/// the base control vertices (the stencil form of [`Refiner::limit`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LimitStencilTable {
    /// Limit positions.
    pub positions: StencilTable,
    /// First limit tangents.
    pub tangent1: StencilTable,
    /// Second limit tangents.
    pub tangent2: StencilTable,
}

/// Up to [`ROWS`] consecutive rows, built by one task: local offsets (starting at 0),
/// indices and weights.
#[derive(Debug, Clone)]
struct Part {
    offsets: Vec<u32>,
    indices: Vec<u32>,
    weights: Vec<f64>,
}

/// The rows of one level in parts of [`ROWS`] rows, read in place while the next level is
/// built, and kept as the blocks of a [`StencilTable`] at the requested level.
struct Rows {
    parts: Vec<Part>,
    len: usize,
}

impl Rows {
    /// The identity rows of `n` control vertices.
    fn identity(n: usize) -> Rows {
        let parts = (0..n.div_ceil(ROWS))
            .map(|c| {
                let range = c * ROWS..((c + 1) * ROWS).min(n);
                Part {
                    offsets: (0..=range.len() as u32).collect(),
                    indices: range.map(|i| i as u32).collect(),
                    weights: vec![1.0; n.min((c + 1) * ROWS) - c * ROWS],
                }
            })
            .collect();
        Rows { parts, len: n }
    }

    /// Row `i`.
    #[inline]
    fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let p = &self.parts[i / ROWS];
        let k = i % ROWS;
        let (a, b) = (p.offsets[k] as usize, p.offsets[k + 1] as usize);
        (&p.indices[a..b], &p.weights[a..b])
    }
}

/// Per-task state: the mask buffers and, for every control vertex, its position in the
/// row being built ([`Marks::NONE`] when absent), so that merging a duplicate index is O(1).
struct Builder {
    work: Work,
    slot: Marks,
}

/// One row under construction in a part.
struct RowSink<'a> {
    part: &'a mut Part,
    slot: &'a mut [u32],
}

impl RowSink<'_> {
    /// Adds `w` times `row` (indices and weights on control vertices) to the current row. A
    /// zero mask weight adds nothing (as `StencilBuilder::Index::AddWithWeight`), so the rows
    /// hold the same entries as OpenSubdiv's, e.g. no far vertices of smooth edges around a
    /// crease.
    #[inline]
    fn add(&mut self, (idx, ws): (&[u32], &[f64]), w: f64) {
        if w == 0.0 {
            return;
        }
        for (&j, &sw) in idx.iter().zip(ws) {
            self.merge(j, sw * w);
        }
    }

    /// [`RowSink::add`] of control vertex `j`'s own row (the identity: `j` with weight 1),
    /// the sources of level 1, without looking that row up.
    #[inline]
    fn add_one(&mut self, j: u32, w: f64) {
        if w != 0.0 {
            self.merge(j, w);
        }
    }

    /// [`RowSink::add`] of the row of face `f`'s point at level 1 (its vertices, with the
    /// weights of [`primvar::face_point_terms`]).
    #[inline]
    fn add_face(&mut self, parent: &Level, f: usize, w: f64) {
        if w != 0.0 {
            primvar::face_point_terms(parent, f, |v, sw| self.merge(v as u32, sw * w));
        }
    }

    /// Adds `w` times the row of mask source `s`: a parent vertex's row or a face point's of
    /// the same level. At level 1 (`base` given) a vertex's row is itself (the identity) and
    /// a face point's its face's vertices, both added without a lookup.
    #[inline(always)]
    fn add_source(
        &mut self,
        s: Source,
        w: f64,
        base: Option<&Level>,
        parent_rows: &Groups,
        face_rows: &Rows,
    ) {
        match (s, base) {
            (Source::Vertex(v), _) => self.add_vertex(v, w, base, parent_rows),
            (Source::FacePoint(f), Some(base)) => self.add_face(base, f, w),
            (Source::FacePoint(f), None) => self.add(face_rows.row(f), w),
        }
    }

    /// Adds `w` times parent vertex `v`'s row: at level 1 (`base` given) `v` itself.
    #[inline(always)]
    fn add_vertex(&mut self, v: usize, w: f64, base: Option<&Level>, parent_rows: &Groups) {
        match base {
            Some(_) => self.add_one(v as u32, w),
            None => self.add(parent_rows.row(v), w),
        }
    }

    /// A new index is appended; a repeated one has its weight accumulated in place
    /// (`StencilBuilder`'s merge, which finds it by a linear search of the row). A weight
    /// that is zero is kept.
    #[inline]
    fn merge(&mut self, j: u32, x: f64) {
        let s = &mut self.slot[j as usize];
        if *s == Marks::NONE {
            *s = self.part.indices.len() as u32;
            self.part.indices.push(j);
            self.part.weights.push(x);
        } else {
            self.part.weights[*s as usize] += x;
        }
    }
}

/// Builds `n` rows, row `i` by `row(i, work, sink)`, in parallel parts, reserving `hint`
/// entries per row (a generous guess costs only address space: untouched pages are never
/// faulted in, while regrowing a part copies it).
fn build_rows(
    n: usize,
    control_vertices: usize,
    hint: usize,
    row: impl Fn(usize, &mut Work, &mut RowSink<'_>) + Sync + Send,
) -> Rows {
    let init = || Builder {
        work: Work::default(),
        slot: Marks::take(control_vertices),
    };
    let task = |b: &mut Builder, c: usize| {
        let range = c * ROWS..((c + 1) * ROWS).min(n);
        let mut part = Part {
            offsets: Vec::with_capacity(range.len() + 1),
            indices: Vec::with_capacity(range.len() * hint),
            weights: Vec::with_capacity(range.len() * hint),
        };
        part.offsets.push(0);
        for i in range {
            let start = part.indices.len();
            let mut sink = RowSink {
                part: &mut part,
                slot: &mut b.slot,
            };
            row(i, &mut b.work, &mut sink);
            for &j in &part.indices[start..] {
                b.slot[j as usize] = Marks::NONE;
            }
            part.offsets.push(part.indices.len() as u32);
        }
        // The part stays in the table: give back the reserve it did not use (shrinking a
        // block in place copies nothing).
        part.indices.shrink_to_fit();
        part.weights.shrink_to_fit();
        part
    };
    let chunks = n.div_ceil(ROWS);
    #[cfg(feature = "parallel")]
    let parts: Vec<Part> = (0..chunks).into_par_iter().map_init(init, task).collect();
    #[cfg(not(feature = "parallel"))]
    let parts: Vec<Part> = {
        let mut b = init();
        (0..chunks).map(|c| task(&mut b, c)).collect()
    };
    Rows { parts, len: n }
}

/// One refinement step of stencils: the child level's rows from the parent level's. The
/// child's vertices are numbered vertex points first, then face points, then edge points.
fn refine_rows(refiner: &Refiner, l: usize, parent_rows: &Groups, cv: usize) -> Vec<Rows> {
    let rules = &refiner.rules;
    let parent: &Level = &refiner.levels[l];
    let child: &Level = &refiner.levels[l + 1];
    let map = &refiner.maps[l];
    let faces = match map.split {
        Split::Quads => parent.face_count(),
        Split::Triangles => 0,
    };
    // Entries per child row: about 1.7 times the parent's on smooth regions; reserve more.
    let hint = 3 * parent_rows.entries().div_ceil(parent_rows.len().max(1)) + 8;
    // At level 1 the parent's rows are the identity: sources are added without a lookup.
    let base = (l == 0).then_some(parent);
    let face_rows = build_rows(faces, cv, hint, |f, _, sink| {
        primvar::face_point_terms(parent, f, |v, w| sink.add_vertex(v, w, base, parent_rows));
    });
    let edge_rows = build_rows(parent.edge_count(), cv, hint, |e, work, sink| {
        primvar::edge_point_terms(rules, parent, child, map, e, work, |s, w| {
            sink.add_source(s, w, base, parent_rows, &face_rows)
        });
    });
    let vert_rows = build_rows(parent.vertex_count, cv, hint, |v, work, sink| {
        primvar::vertex_point_terms(rules, parent, child, map, v, work, |s, w| {
            sink.add_source(s, w, base, parent_rows, &face_rows)
        });
    });
    vec![vert_rows, face_rows, edge_rows]
}

/// Rows of several groups gathered into one indexable set (parts of a group keep [`ROWS`]
/// rows each, so a group is looked up first).
pub(crate) struct Groups {
    groups: Vec<Rows>,
    starts: Vec<usize>,
}

impl Groups {
    fn new(groups: Vec<Rows>) -> Groups {
        let mut starts = Vec::with_capacity(groups.len());
        let mut at = 0;
        for g in &groups {
            starts.push(at);
            at += g.len;
        }
        Groups { groups, starts }
    }

    /// Number of rows.
    fn len(&self) -> usize {
        self.groups.iter().map(|g| g.len).sum()
    }

    /// Number of entries.
    fn entries(&self) -> usize {
        self.groups
            .iter()
            .flat_map(|g| &g.parts)
            .map(|p| p.indices.len())
            .sum()
    }

    #[inline]
    pub(crate) fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let g = self.starts.partition_point(|&s| s <= i) - 1;
        self.groups[g].row(i - self.starts[g])
    }
}

/// The table of groups of rows, their parts kept as its blocks.
fn table_of(control_vertices: usize, groups: Vec<Rows>) -> Result<StencilTable> {
    StencilTable::from_blocks(
        control_vertices,
        groups.into_iter().flat_map(|g| g.parts).collect(),
    )
}

/// The rows of `level` over the base vertices, as groups (vertex, face and edge points).
fn level_rows(refiner: &Refiner, level: usize) -> Vec<Rows> {
    let cv = refiner.levels[0].vertex_count;
    let mut rows = vec![Rows::identity(cv)];
    for l in 0..level {
        rows = refine_rows(refiner, l, &Groups::new(rows), cv);
    }
    rows
}

/// The rows of `level` over the base vertices, indexable by the level's vertex.
pub(crate) fn level_groups(refiner: &Refiner, level: usize) -> Groups {
    Groups::new(level_rows(refiner, level))
}

impl StencilTable {
    /// The table of the rows of `blocks`, in order; an error when the entries exceed 32-bit
    /// offsets.
    fn from_blocks(control_vertices: usize, blocks: Vec<Part>) -> Result<StencilTable> {
        let mut blocks: Vec<Part> = blocks.into_iter().filter(|b| b.offsets.len() > 1).collect();
        if blocks.is_empty() {
            blocks.push(Part {
                offsets: vec![0],
                indices: Vec::new(),
                weights: Vec::new(),
            });
        }
        let mut row_starts = Vec::with_capacity(blocks.len() + 1);
        let mut entry_starts = Vec::with_capacity(blocks.len() + 1);
        let (mut rows, mut entries) = (0, 0);
        for b in &blocks {
            row_starts.push(rows);
            entry_starts.push(entries);
            rows += b.offsets.len() - 1;
            entries += b.indices.len();
        }
        row_starts.push(rows);
        entry_starts.push(entries);
        if entries > u32::MAX as usize {
            return Err(Error::SizeOverflow {
                what: "stencil table",
            });
        }
        Ok(StencilTable {
            control_vertices,
            blocks,
            row_starts,
            entry_starts,
            flat: std::sync::OnceLock::new(),
        })
    }

    /// A table of valid compressed rows in one block.
    pub(crate) fn contiguous(
        control_vertices: usize,
        offsets: Vec<u32>,
        indices: Vec<u32>,
        weights: Vec<f64>,
    ) -> StencilTable {
        let (rows, entries) = (offsets.len() - 1, indices.len());
        StencilTable {
            control_vertices,
            blocks: vec![Part {
                offsets,
                indices,
                weights,
            }],
            row_starts: vec![0, rows],
            entry_starts: vec![0, entries],
            flat: std::sync::OnceLock::new(),
        }
    }

    /// The identity table of `n` control vertices (each its own stencil, weight 1).
    pub fn identity(n: usize) -> Result<StencilTable> {
        if n > u32::MAX as usize {
            return Err(Error::SizeOverflow {
                what: "stencil table",
            });
        }
        Ok(StencilTable::contiguous(
            n,
            (0..=n as u32).collect(),
            (0..n as u32).collect(),
            vec![1.0; n],
        ))
    }

    /// A table from compressed rows, checked as [`apply_csr`] checks them.
    pub fn from_parts(
        control_vertices: usize,
        offsets: Vec<u32>,
        indices: Vec<u32>,
        weights: Vec<f64>,
    ) -> Result<StencilTable> {
        check_rows(control_vertices, &offsets, &indices, &weights)?;
        Ok(StencilTable::contiguous(
            control_vertices,
            offsets,
            indices,
            weights,
        ))
    }

    /// The control vertex count, offsets, indices and weights.
    pub fn into_parts(mut self) -> (usize, Vec<u32>, Vec<u32>, Vec<f64>) {
        let flat = match self.blocks.len() {
            1 => self.blocks.pop().expect("one block"),
            _ => match self.flat.take() {
                Some(flat) => flat,
                None => self.assemble(),
            },
        };
        (
            self.control_vertices,
            flat.offsets,
            flat.indices,
            flat.weights,
        )
    }

    /// The rows as one block: the only one, or all of them assembled once.
    fn flat(&self) -> &Part {
        match self.blocks.as_slice() {
            [one] => one,
            _ => self.flat.get_or_init(|| self.assemble()),
        }
    }

    /// All blocks copied into one.
    fn assemble(&self) -> Part {
        let mut flat = Part {
            offsets: vec![0; self.len() + 1],
            indices: vec![0; self.entries()],
            weights: vec![0.0; self.entries()],
        };
        self.copy_into(&mut flat.offsets, &mut flat.indices, &mut flat.weights);
        flat
    }

    /// Copies the rows into compressed-row arrays of exactly `len() + 1` offsets and
    /// `entries()` indices and weights, by parallel tasks (so that fresh pages of the
    /// destination fault in on every core).
    pub(crate) fn copy_into(&self, offsets: &mut [u32], indices: &mut [u32], weights: &mut [f64]) {
        offsets[0] = 0;
        let rows = self.blocks.iter().map(|b| b.offsets.len() - 1);
        let entries = || self.blocks.iter().map(|b| b.indices.len());
        let jobs = self.blocks.iter().zip(&self.entry_starts).zip(
            split_runs(&mut offsets[1..], rows)
                .into_iter()
                .zip(split_runs(indices, entries()))
                .zip(split_runs(weights, entries())),
        );
        let copy = |((block, &base), ((o, i), w))| copy_block(block, base as u32, o, i, w);
        #[cfg(feature = "parallel")]
        jobs.collect::<Vec<_>>().into_par_iter().for_each(copy);
        #[cfg(not(feature = "parallel"))]
        jobs.for_each(copy);
    }

    /// Number of control (source) vertices the indices refer to.
    pub fn control_vertices(&self) -> usize {
        self.control_vertices
    }

    /// Row starts, one per stencil plus the end (`offsets()[0] == 0`).
    pub fn offsets(&self) -> &[u32] {
        &self.flat().offsets
    }

    /// Control-vertex indices, row after row.
    pub fn indices(&self) -> &[u32] {
        &self.flat().indices
    }

    /// Weights, parallel to [`StencilTable::indices`].
    pub fn weights(&self) -> &[f64] {
        &self.flat().weights
    }

    /// Number of entries (index-weight pairs) of all rows.
    pub fn entries(&self) -> usize {
        self.entry_starts[self.blocks.len()]
    }

    /// Number of stencils (destination points).
    pub fn len(&self) -> usize {
        self.row_starts[self.blocks.len()]
    }

    /// Whether the table has no stencils.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The indices and weights of stencil `i` (panics when `i >= len()`).
    #[inline]
    pub fn stencil(&self, i: usize) -> (&[u32], &[f64]) {
        let b = self.row_starts.partition_point(|&s| s <= i) - 1;
        let block = &self.blocks[b];
        let k = i - self.row_starts[b];
        let (a, e) = (block.offsets[k] as usize, block.offsets[k + 1] as usize);
        (&block.indices[a..e], &block.weights[a..e])
    }

    /// The points of the table from control-vertex data `src` (`width` values per control
    /// vertex): `len() * width` values.
    pub fn apply(&self, width: usize, src: &[f64]) -> Result<Vec<f64>> {
        let n = crate::limits::checked_len(self.len(), width, "stencil output")?;
        let mut dst = crate::limits::try_zeroed(n)?;
        self.apply_into(width, src, &mut dst)?;
        Ok(dst)
    }

    /// As [`StencilTable::apply`], writing into `dst` (exactly `len() * width` values), so
    /// the buffer can be reused from call to call.
    ///
    /// Errors: [`Error::InvalidArgument`] for width 0, [`Error::CountMismatch`] for wrong
    /// buffer lengths, [`Error::NonFinite`] for NaN or infinite input (`dst` untouched).
    pub fn apply_into(&self, width: usize, src: &[f64], dst: &mut [f64]) -> Result<()> {
        check_apply(self.control_vertices, self.len(), width, src, dst)?;
        if let [one] = self.blocks.as_slice() {
            apply_rows(&one.offsets, &one.indices, &one.weights, width, src, dst);
            return Ok(());
        }
        // Each block into its own rows of `dst` (a block is a task's worth of rows).
        let rows = self.blocks.iter().map(|b| (b.offsets.len() - 1) * width);
        let jobs = self.blocks.iter().zip(split_runs(dst, rows));
        let run = |(b, out): (&Part, &mut [f64])| {
            apply_serial(&b.offsets, &b.indices, &b.weights, width, src, 0, out)
        };
        #[cfg(feature = "parallel")]
        jobs.collect::<Vec<_>>().into_par_iter().for_each(run);
        #[cfg(not(feature = "parallel"))]
        jobs.for_each(run);
        Ok(())
    }
}

impl PartialEq for StencilTable {
    /// The same control vertex count and the same rows, however they are split in blocks.
    fn eq(&self, other: &StencilTable) -> bool {
        self.control_vertices == other.control_vertices
            && self.len() == other.len()
            && self.entries() == other.entries()
            && (0..self.len()).all(|i| self.stencil(i) == other.stencil(i))
    }
}

/// Block `block`'s rows into their places: offsets rebased on `base`, the entries copied.
fn copy_block(
    block: &Part,
    base: u32,
    offsets: &mut [u32],
    indices: &mut [u32],
    weights: &mut [f64],
) {
    for (d, &s) in offsets.iter_mut().zip(&block.offsets[1..]) {
        *d = base + s;
    }
    indices.copy_from_slice(&block.indices);
    weights.copy_from_slice(&block.weights);
}

/// `slice` cut into consecutive runs of the lengths given (which sum to at most its length).
fn split_runs<T>(mut slice: &mut [T], lens: impl Iterator<Item = usize>) -> Vec<&mut [T]> {
    let mut runs = Vec::with_capacity(lens.size_hint().0);
    for n in lens {
        let (run, rest) = std::mem::take(&mut slice).split_at_mut(n);
        runs.push(run);
        slice = rest;
    }
    runs
}

/// Checks the data of an application: width, lengths, finite input.
fn check_apply(
    control_vertices: usize,
    stencils: usize,
    width: usize,
    src: &[f64],
    dst: &[f64],
) -> Result<()> {
    if width == 0 {
        return Err(Error::InvalidArgument("width must be at least 1".into()));
    }
    let expected = crate::limits::checked_len(control_vertices, width, "stencil input")?;
    if src.len() != expected {
        return Err(Error::CountMismatch {
            what: "control vertex values",
            expected,
            found: src.len(),
        });
    }
    let expected = crate::limits::checked_len(stencils, width, "stencil output")?;
    if dst.len() != expected {
        return Err(Error::CountMismatch {
            what: "stencil output values",
            expected,
            found: dst.len(),
        });
    }
    if let Some(i) = src.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            kind: InputKind::Point,
            index: i,
            value: src[i],
        });
    }
    Ok(())
}

/// The sparse product of checked rows with `src`, in parallel chunks of rows. Each point is
/// accumulated from zero in row order (as `StencilTable::UpdateValues`), in registers for the
/// common widths.
fn apply_rows(
    offsets: &[u32],
    indices: &[u32],
    weights: &[f64],
    width: usize,
    src: &[f64],
    dst: &mut [f64],
) {
    #[cfg(feature = "parallel")]
    dst.par_chunks_mut(APPLY_ROWS * width)
        .enumerate()
        .for_each(|(c, out)| {
            apply_serial(offsets, indices, weights, width, src, c * APPLY_ROWS, out)
        });
    #[cfg(not(feature = "parallel"))]
    apply_serial(offsets, indices, weights, width, src, 0, dst);
}

/// Rows `first..` of checked rows applied to `src` into `out` (as many rows as it holds), on
/// this thread.
fn apply_serial(
    offsets: &[u32],
    indices: &[u32],
    weights: &[f64],
    width: usize,
    src: &[f64],
    first: usize,
    out: &mut [f64],
) {
    match width {
        1 => rows_fixed::<1>(offsets, indices, weights, src, first, out),
        2 => rows_fixed::<2>(offsets, indices, weights, src, first, out),
        3 => rows_fixed::<3>(offsets, indices, weights, src, first, out),
        4 => rows_fixed::<4>(offsets, indices, weights, src, first, out),
        _ => {
            for (k, row) in out.chunks_exact_mut(width).enumerate() {
                let i = first + k;
                let (a, b) = (offsets[i] as usize, offsets[i + 1] as usize);
                row.fill(0.0);
                for (&j, &w) in indices[a..b].iter().zip(&weights[a..b]) {
                    let s = &src[j as usize * width..(j as usize + 1) * width];
                    for (d, x) in row.iter_mut().zip(s) {
                        *d += w * x;
                    }
                }
            }
        }
    }
}

/// Rows per parallel task of an application (a task streams about 100 KiB of table).
#[cfg(feature = "parallel")]
const APPLY_ROWS: usize = 4096;

/// [`apply_rows`] for `W` values per point.
#[inline]
fn rows_fixed<const W: usize>(
    offsets: &[u32],
    indices: &[u32],
    weights: &[f64],
    src: &[f64],
    first: usize,
    out: &mut [f64],
) {
    let n = out.len() / W;
    let offs = &offsets[first..=first + n];
    for (row, o) in out.chunks_exact_mut(W).zip(offs.windows(2)) {
        let (a, b) = (o[0] as usize, o[1] as usize);
        let mut acc = [0.0f64; W];
        for (&j, &w) in indices[a..b].iter().zip(&weights[a..b]) {
            let s = &src[j as usize * W..j as usize * W + W];
            for k in 0..W {
                acc[k] += w * s[k];
            }
        }
        row.copy_from_slice(&acc);
    }
}

/// The first non-finite weight and the first index not below `control_vertices`, found in
/// one pass over the entries (in parallel chunks).
fn first_bad_entries(
    control_vertices: usize,
    indices: &[u32],
    weights: &[f64],
) -> (Option<usize>, Option<usize>) {
    const CHUNK: usize = 1 << 16;
    let scan = |c: usize| {
        let start = c * CHUNK;
        let end = (start + CHUNK).min(indices.len());
        let (mut w, mut j) = (None, None);
        for i in start..end {
            if w.is_none() && !weights[i].is_finite() {
                w = Some(i);
            }
            if j.is_none() && indices[i] as usize >= control_vertices {
                j = Some(i);
            }
        }
        (w, j)
    };
    let first = |a: Option<usize>, b: Option<usize>| match (a, b) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, y) => x.or(y),
    };
    let chunks = indices.len().div_ceil(CHUNK);
    #[cfg(feature = "parallel")]
    let found = (0..chunks)
        .into_par_iter()
        .map(scan)
        .reduce(|| (None, None), |a, b| (first(a.0, b.0), first(a.1, b.1)));
    #[cfg(not(feature = "parallel"))]
    let found = (0..chunks)
        .map(scan)
        .fold((None, None), |a, b| (first(a.0, b.0), first(a.1, b.1)));
    found
}

/// Applies a stencil table given as borrowed compressed rows (as received through the C
/// ABI): `offsets` (`stencil count + 1` values from 0 to `indices.len()`, non-decreasing),
/// `indices` below `control_vertices`, `weights` parallel to `indices`; `src` holds
/// `control_vertices * width` values, `dst` receives `stencil count * width`.
///
/// Errors: those of [`StencilTable::apply_into`], [`Error::InvalidArgument`] for malformed
/// offsets, [`Error::CountMismatch`] for weights not parallel to indices and
/// [`Error::IndexOutOfRange`] for an index not below `control_vertices`, [`Error::NonFinite`]
/// for a NaN or infinite weight.
pub fn apply_csr(
    control_vertices: usize,
    offsets: &[u32],
    indices: &[u32],
    weights: &[f64],
    width: usize,
    src: &[f64],
    dst: &mut [f64],
) -> Result<()> {
    check_rows(control_vertices, offsets, indices, weights)?;
    check_apply(control_vertices, offsets.len() - 1, width, src, dst)?;
    apply_rows(offsets, indices, weights, width, src, dst);
    Ok(())
}

/// The structure checks of compressed rows (see [`apply_csr`]).
fn check_rows(
    control_vertices: usize,
    offsets: &[u32],
    indices: &[u32],
    weights: &[f64],
) -> Result<()> {
    if offsets.first() != Some(&0) {
        return Err(Error::InvalidArgument(
            "stencil offsets must start at 0".into(),
        ));
    }
    if let Some(i) = offsets.windows(2).position(|w| w[1] < w[0]) {
        return Err(Error::InvalidArgument(format!(
            "stencil offsets decrease at {}",
            i + 1
        )));
    }
    let last = *offsets.last().expect("non-empty") as usize;
    if last != indices.len() {
        return Err(Error::CountMismatch {
            what: "stencil indices",
            expected: last,
            found: indices.len(),
        });
    }
    if weights.len() != indices.len() {
        return Err(Error::CountMismatch {
            what: "stencil weights",
            expected: indices.len(),
            found: weights.len(),
        });
    }
    let (bad_weight, bad_index) = first_bad_entries(control_vertices, indices, weights);
    if let Some(i) = bad_weight {
        return Err(Error::NonFinite {
            kind: InputKind::Weight,
            index: i,
            value: weights[i],
        });
    }
    if let Some(i) = bad_index {
        return Err(Error::IndexOutOfRange {
            index: indices[i] as usize,
            len: control_vertices,
        });
    }
    Ok(())
}

impl Refiner {
    /// The stencils of the vertices of `level` over the base vertices: applying them to base
    /// vertex data gives [`Refiner::interpolate`] of that level (up to rounding, as the
    /// weights are products summed in another order). Level 0 is the identity.
    ///
    /// Errors: [`Error::IndexOutOfRange`] for a level above [`Refiner::max_level`],
    /// [`Error::SizeOverflow`] when the table exceeds 32-bit offsets,
    /// [`Error::AllocationFailed`].
    pub fn stencils(&self, level: usize) -> Result<StencilTable> {
        // Only the range is checked: the rows read the stored levels, so the last level's
        // complete topology (about 60 MB for 100k quads at level 1) is not built for them.
        self.level_faces(level)?;
        // At level 1 a stencil is one mask over base points, built directly: with the rows
        // kept in the blocks they were built in, gathering each face's hull for a template
        // costs more than the masks (catmark 100k faces, one thread: templates 117–122 ms,
        // level by level 86–93 ms before the blocks were kept, on a loaded machine where
        // OpenSubdiv took 147–167 ms).
        let templates = match level {
            0 | 1 => None,
            _ => crate::subdiv::hull_stencil::from_templates(self, level, false),
        };
        match templates {
            Some(table) => table,
            None => self.stencils_by_levels(level),
        }
    }

    /// [`Refiner::stencils`] built level by level over the whole mesh, as OpenSubdiv builds
    /// them (the templates of [`crate::subdiv::hull_stencil`] give the same table).
    pub(crate) fn stencils_by_levels(&self, level: usize) -> Result<StencilTable> {
        table_of(self.levels[0].vertex_count, level_rows(self, level))
    }

    /// The limit stencils (positions and both tangents) of the last level's vertices over
    /// the base vertices: applying them to base data gives [`Refiner::limit`] of
    /// [`Refiner::interpolate`] at the last level. Isolated vertices get their own stencil
    /// as position and empty tangent stencils.
    ///
    /// Errors: as [`Refiner::stencils`].
    pub fn limit_stencils(&self) -> Result<LimitStencilTable> {
        let last = self.max_level();
        // As for [`Refiner::stencils`]; a limit stencil is a mask of masks, so templates pay
        // from level 1 on (catmark 100k faces: 88 ms against 760 ms).
        let templates = match last {
            0 => None,
            _ => crate::subdiv::hull_stencil::limit_from_templates(self, false),
        };
        match templates {
            Some(tables) => tables,
            None => self.limit_stencils_by_levels(),
        }
    }

    /// [`Refiner::limit_stencils`] built level by level over the whole mesh.
    pub(crate) fn limit_stencils_by_levels(&self) -> Result<LimitStencilTable> {
        let last = self.max_level();
        let cv = self.levels[0].vertex_count;
        let groups = level_groups(self, last);
        let table = |kind| table_of(cv, vec![limit_rows(self, &groups, kind)?]);
        Ok(LimitStencilTable {
            positions: table(LimitKind::Position)?,
            tangent1: table(LimitKind::Tangent1)?,
            tangent2: table(LimitKind::Tangent2)?,
        })
    }
}

/// The limit rows (`kind`) of every vertex of the refiner's last level, from that level's
/// point rows `groups`. A vertex without a limit mask (an isolated one) keeps its point as
/// position and has empty tangents.
fn limit_rows(refiner: &Refiner, groups: &Groups, kind: LimitKind) -> Result<Rows> {
    let cv = refiner.levels[0].vertex_count;
    let level = refiner.level(refiner.max_level())?;
    let hint = 3 * groups.entries().div_ceil(groups.len().max(1)) + 8;
    Ok(build_rows(level.vertex_count, cv, hint, |v, work, sink| {
        let complete = primvar::limit_terms(&refiner.rules, level, v, kind, work, |u, w| {
            sink.add(groups.row(u), w)
        });
        if !complete && kind == LimitKind::Position {
            sink.add(groups.row(v), 1.0);
        }
    }))
}

/// [`limit_rows`] as indexable rows.
pub(crate) fn limit_groups(refiner: &Refiner, groups: &Groups, kind: LimitKind) -> Result<Groups> {
    Ok(Groups::new(vec![limit_rows(refiner, groups, kind)?]))
}
