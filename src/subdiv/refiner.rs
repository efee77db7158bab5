//! The public refiner: a validated base mesh refined uniformly to a number of levels, with
//! vertex data interpolated level by level and limit positions and tangents at the last
//! level (OpenSubdiv's `Far::TopologyRefiner` with `RefineUniform` and
//! `Far::PrimvarRefiner`).

use crate::error::{Error, Result};
use crate::subdiv::fvar::FVarLevel;
use crate::subdiv::fvar_primvar::{self, FVarStep};
use crate::subdiv::primvar;
use crate::subdiv::refine::{refine_level, ChildMap, Split};
use crate::subdiv::sdc::options::{Options, Scheme};
use crate::subdiv::sdc::scheme::Rules;
use crate::subdiv::topo::build::{base_level, wind, MAX_ELEMENTS};
use crate::subdiv::topo::descriptor::TopologyDescriptor;
use crate::subdiv::topo::{Index, Level};

/// The most refinement levels accepted (OpenSubdiv's limit as well).
pub const MAX_LEVELS: usize = 10;

/// The most bytes the refined topology of all levels may take (also never more than the
/// machine's physical memory); checked before refining.
pub const MAX_TOPOLOGY_BYTES: usize = 1 << 35;

/// Limit positions and tangents of the vertices of a level, `width` values per vertex each.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitValues {
    /// Limit positions.
    pub positions: Vec<f64>,
    /// First limit tangent (OpenSubdiv's `dPdu` convention of `PrimvarRefiner::Limit`).
    pub tangent1: Vec<f64>,
    /// Second limit tangent.
    pub tangent2: Vec<f64>,
}

/// `values` holds `width` finite values for each of `n` elements.
fn check_data(n: usize, width: usize, values: &[f64], what: &'static str) -> Result<()> {
    if width == 0 {
        return Err(Error::InvalidArgument("width must be at least 1".into()));
    }
    let expected = crate::limits::checked_len(n, width, what)?;
    if values.len() != expected {
        return Err(Error::CountMismatch {
            what,
            expected,
            found: values.len(),
        });
    }
    if let Some(i) = values.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            kind: crate::error::InputKind::Point,
            index: i,
            value: values[i],
        });
    }
    Ok(())
}

/// A mesh refined uniformly to a fixed number of levels.
#[derive(Debug)]
pub struct Refiner {
    pub(crate) rules: Rules,
    split: Split,
    /// Every level; the last holds only faces and holes unless face-varying data
    /// needed more ([`Refiner::level`] completes it on first use).
    pub(crate) levels: Vec<Level>,
    last_complete: std::sync::OnceLock<Level>,
    pub(crate) maps: Vec<ChildMap>,
    /// Per channel, per level.
    fvar: Vec<Vec<FVarLevel>>,
    left_handed: bool,
}

/// Element counts of one level, for the up-front size check.
#[derive(Debug, Clone, Copy)]
struct Counts {
    vertices: usize,
    faces: usize,
    edges: usize,
    corners: usize,
}

impl Counts {
    fn next(self, split: Split) -> Option<Counts> {
        let Counts {
            vertices: v,
            faces: f,
            edges: e,
            corners: c,
        } = self;
        let next = match split {
            Split::Quads => Counts {
                vertices: v.checked_add(f)?.checked_add(e)?,
                faces: c,
                edges: e.checked_mul(2)?.checked_add(c)?,
                corners: c.checked_mul(4)?,
            },
            Split::Triangles => Counts {
                vertices: v.checked_add(e)?,
                faces: f.checked_mul(4)?,
                edges: e.checked_mul(2)?.checked_add(f.checked_mul(3)?)?,
                corners: f.checked_mul(12)?,
            },
        };
        let max = next
            .vertices
            .max(next.faces)
            .max(next.edges)
            .max(next.corners);
        (max <= MAX_ELEMENTS).then_some(next)
    }

    /// Bytes of the flat topology arrays of a level (indices, offsets, sharpness, tags).
    fn bytes(self) -> Option<usize> {
        let per_corner = 4 * 4; // face vertices, face edges, vertex faces, their offsets share
        let per_edge = 4 * 2 + 4 * 2 + 4 + 4 + 4 * 2 + 4;
        let per_vertex = 4 * 2 + 4 + 8 + 4;
        self.corners
            .checked_mul(per_corner)?
            .checked_add(self.edges.checked_mul(per_edge)?)?
            .checked_add(self.vertices.checked_mul(per_vertex)?)?
            .checked_add(self.faces.checked_mul(5)?)
    }
}

/// Refining more than [`MAX_LEVELS`] times is refused before anything is built.
fn check_level_count(levels: usize) -> Result<()> {
    if levels > MAX_LEVELS {
        return Err(Error::TooManyLevels {
            levels,
            max: MAX_LEVELS,
        });
    }
    Ok(())
}

/// How `scheme` splits faces.
pub(crate) fn split_of(scheme: Scheme) -> Split {
    match scheme {
        Scheme::Loop => Split::Triangles,
        Scheme::Catmark | Scheme::Bilinear => Split::Quads,
    }
}

impl Refiner {
    /// Validates `desc` and refines it uniformly `levels` times with `scheme` and `options`.
    ///
    /// Errors: the topology errors of the descriptor (face sizes, indices, repeated vertices,
    /// creases, sharpness, holes, face-varying indices, non-triangles for Loop),
    /// [`Error::TooManyLevels`] above [`MAX_LEVELS`], and [`Error::SizeOverflow`] when the
    /// refined topology would exceed 32-bit indices or [`MAX_TOPOLOGY_BYTES`] (computed
    /// before anything is refined).
    pub fn try_new(
        desc: &TopologyDescriptor,
        scheme: Scheme,
        options: Options,
        levels: usize,
    ) -> Result<Refiner> {
        check_level_count(levels)?;
        // Bound the base level's size before building it (edges are at most the corners).
        let corners = desc
            .face_counts
            .iter()
            .try_fold(0usize, |a, &n| a.checked_add(n))
            .ok_or(Error::SizeOverflow { what: "mesh" })?;
        let bound = Counts {
            vertices: desc.vertex_count,
            faces: desc.face_counts.len(),
            edges: corners,
            corners,
        };
        let budget = crate::limits::memory_budget(MAX_TOPOLOGY_BYTES);
        if bound.bytes().is_none_or(|b| b > budget) {
            return Err(Error::SizeOverflow { what: "mesh" });
        }
        let base = base_level(desc, scheme, options)?;
        Refiner::check_budget(&base, scheme, levels)?;
        let regular_boundary_valence = if scheme == Scheme::Loop { 3 } else { 2 };
        let fvar: Vec<Vec<FVarLevel>> = desc
            .fvar_channels
            .iter()
            .map(|ch| {
                let mut values = vec![0 as Index; ch.value_indices.len()];
                let mut start = 0;
                for (f, &n) in desc.face_counts.iter().enumerate() {
                    let a = base.face_vertices.offsets[f] as usize;
                    wind(
                        &ch.value_indices[start..start + n],
                        desc.left_handed,
                        &mut values[a..a + n],
                    );
                    start += n;
                }
                vec![FVarLevel::base(
                    &base,
                    values,
                    ch.value_count,
                    options,
                    regular_boundary_valence,
                )]
            })
            .collect();
        // The last level keeps only its faces unless face-varying data need its edges.
        let full_last = !fvar.is_empty();
        Ok(Refiner::refine_from(
            base,
            fvar,
            (scheme, options),
            levels,
            full_last,
            desc.left_handed,
        ))
    }

    /// A refiner over `base`, a level built on its own (see
    /// [`crate::subdiv::topo::build::sub_level`]), without face-varying channels. Its last
    /// level is built complete: the local descents that use it read its incidences at once
    /// (building only its faces and then completing it refined it twice).
    pub(crate) fn from_level(
        base: Level,
        scheme: Scheme,
        options: Options,
        levels: usize,
    ) -> Result<Refiner> {
        check_level_count(levels)?;
        Refiner::check_budget(&base, scheme, levels)?;
        Ok(Refiner::refine_from(
            base,
            Vec::new(),
            (scheme, options),
            levels,
            true,
            false,
        ))
    }

    /// The levels below `base`, with the face-varying channels `fvar` (each holding its
    /// base level).
    fn refine_from(
        base: Level,
        mut fvar: Vec<Vec<FVarLevel>>,
        (scheme, options): (Scheme, Options),
        levels: usize,
        full_last: bool,
        left_handed: bool,
    ) -> Refiner {
        let split = split_of(scheme);
        let mut all = vec![base];
        let mut maps = Vec::with_capacity(levels);
        for l in 0..levels {
            let parent = all.last().expect("base level");
            let full = l + 1 < levels || full_last;
            let (child, map) = refine_level(parent, split, options, full);
            for channel in &mut fvar {
                let next = channel
                    .last()
                    .expect("base channel")
                    .refine(parent, &child, &map);
                channel.push(next);
            }
            all.push(child);
            maps.push(map);
        }
        Refiner {
            rules: Rules::new(scheme, options),
            split,
            levels: all,
            last_complete: std::sync::OnceLock::new(),
            maps,
            fvar,
            left_handed,
        }
    }

    /// Checks that refining `base` `levels` times stays within the topology memory budget,
    /// from the counts each level will have (before anything is allocated).
    fn check_budget(base: &Level, scheme: Scheme, levels: usize) -> Result<()> {
        let split = split_of(scheme);
        let budget = crate::limits::memory_budget(MAX_TOPOLOGY_BYTES);
        let mut counts = Counts {
            vertices: base.vertex_count,
            faces: base.face_count(),
            edges: base.edge_count(),
            corners: base.face_vertex_total(),
        };
        let mut bytes = counts.bytes().unwrap_or(usize::MAX);
        for _ in 0..levels {
            counts = counts.next(split).ok_or(Error::SizeOverflow {
                what: "refined mesh",
            })?;
            bytes = counts
                .bytes()
                .and_then(|b| b.checked_add(bytes))
                .filter(|&b| b <= budget)
                .ok_or(Error::SizeOverflow {
                    what: "refined mesh",
                })?;
        }
        Ok(())
    }

    /// The scheme.
    pub fn scheme(&self) -> Scheme {
        self.rules.scheme
    }

    /// The options.
    pub fn options(&self) -> Options {
        self.rules.options
    }

    /// The number of refinement levels (levels `0..=max_level()` exist).
    pub fn max_level(&self) -> usize {
        self.levels.len() - 1
    }

    /// The complete topology of a level (edges and every incidence). The last level's is
    /// built on first use.
    pub fn level(&self, level: usize) -> Result<&Level> {
        let stored = self.level_faces(level)?;
        let last = self.max_level();
        if level < last || level == 0 || !stored.vertex_faces.offsets.is_empty() {
            return Ok(stored);
        }
        Ok(self.last_complete.get_or_init(|| {
            let parent = &self.levels[last - 1];
            refine_level(parent, self.split, self.rules.options, true).0
        }))
    }

    /// A level as stored: its faces, holes and counts, always; edges, incidences, tags and
    /// sharpness too below the last level (and at the last when face-varying channels
    /// needed them). Cheaper than [`Refiner::level`] for reading back faces.
    pub fn level_faces(&self, level: usize) -> Result<&Level> {
        self.levels.get(level).ok_or(Error::IndexOutOfRange {
            index: level,
            len: self.levels.len(),
        })
    }

    /// The face sizes and face vertices of a level (holes included), in the winding of the
    /// input (clockwise again for left-handed input).
    pub fn faces(&self, level: usize) -> Result<(Vec<usize>, Vec<Index>)> {
        let l = self.level_faces(level)?;
        let counts = (0..l.face_count())
            .map(|f| l.face_vertices.count(f))
            .collect();
        let mut verts = l.face_vertices.members.clone();
        if self.left_handed {
            for f in 0..l.face_count() {
                let (a, b) = (
                    l.face_vertices.offsets[f] as usize,
                    l.face_vertices.offsets[f + 1] as usize,
                );
                verts[a + 1..b].reverse();
            }
        }
        Ok((counts, verts))
    }

    pub(crate) fn check_values(&self, level: usize, width: usize, values: &[f64]) -> Result<()> {
        let n = self.level_faces(level)?.vertex_count;
        check_data(n, width, values, "vertex data values")
    }

    /// Vertex data (`width` values per base vertex) interpolated to every level; element `l`
    /// of the result holds level `l` (element 0 is a copy of `base`).
    pub fn interpolate_all(&self, width: usize, base: &[f64]) -> Result<Vec<Vec<f64>>> {
        self.check_values(0, width, base)?;
        let mut all = vec![base.to_vec()];
        for l in 0..self.max_level() {
            let next = self.vertex_step_new(l, width, &all[l])?;
            all.push(next);
        }
        Ok(all)
    }

    /// Vertex data interpolated from the base level to `level` (only two levels' data are
    /// held at a time).
    pub fn interpolate(&self, level: usize, width: usize, base: &[f64]) -> Result<Vec<f64>> {
        let n = self.vertex_data_len(level, width, base)?;
        let mut out = crate::limits::try_zeroed(n)?;
        self.interpolate_into(level, width, base, &mut out)?;
        Ok(out)
    }

    /// [`Refiner::interpolate`] into a caller's buffer of at least vertex count × `width`
    /// values of `level` (the rest is left alone): the last step writes there directly, so
    /// a buffer reused across calls costs no fresh memory.
    ///
    /// Errors: those of [`Refiner::interpolate`], and [`Error::BufferTooSmall`] before
    /// anything is written.
    pub fn interpolate_into(
        &self,
        level: usize,
        width: usize,
        base: &[f64],
        out: &mut [f64],
    ) -> Result<()> {
        let n = self.vertex_data_len(level, width, base)?;
        crate::limits::ensure_room(out.len(), n)?;
        let out = &mut out[..n];
        if level == 0 {
            out.copy_from_slice(base);
            return Ok(());
        }
        let mut current: Option<Vec<f64>> = None;
        for l in 0..level {
            let src = current.as_deref().unwrap_or(base);
            if l + 1 == level {
                self.vertex_step(l, width, src, out);
            } else {
                current = Some(self.vertex_step_new(l, width, src)?);
            }
        }
        Ok(())
    }

    /// The number of values of `width` per vertex at `level`, after checking `base` (data at
    /// the base level).
    fn vertex_data_len(&self, level: usize, width: usize, base: &[f64]) -> Result<usize> {
        self.check_values(0, width, base)?;
        let n = self.level_faces(level)?.vertex_count;
        crate::limits::checked_len(n, width, "vertex data")
    }

    /// [`Refiner::vertex_step`] into a new buffer.
    fn vertex_step_new(&self, l: usize, width: usize, src: &[f64]) -> Result<Vec<f64>> {
        let n = crate::limits::checked_len(self.levels[l + 1].vertex_count, width, "vertex data")?;
        let mut next = crate::limits::try_zeroed(n)?;
        self.vertex_step(l, width, src, &mut next);
        Ok(next)
    }

    /// One refinement step of vertex data from level `l` to `l + 1`.
    fn vertex_step(&self, l: usize, width: usize, src: &[f64], dst: &mut [f64]) {
        primvar::interpolate(
            &self.rules,
            &self.levels[l],
            &self.levels[l + 1],
            &self.maps[l],
            width,
            src,
            dst,
        );
    }

    /// Varying data (`width` values per base vertex) interpolated bilinearly to `level` (as
    /// `PrimvarRefiner::InterpolateVarying`).
    pub fn interpolate_varying(
        &self,
        level: usize,
        width: usize,
        base: &[f64],
    ) -> Result<Vec<f64>> {
        self.check_values(0, width, base)?;
        self.level_faces(level)?;
        self.step_levels(
            level,
            width,
            base,
            |l| l.vertex_count,
            primvar::interpolate_varying,
        )
    }

    /// Per-face data (`width` values per base face) copied to the faces of `level` (as
    /// `PrimvarRefiner::InterpolateFaceUniform`).
    pub fn interpolate_face_uniform(
        &self,
        level: usize,
        width: usize,
        base: &[f64],
    ) -> Result<Vec<f64>> {
        check_data(self.levels[0].face_count(), width, base, "face data values")?;
        self.level_faces(level)?;
        self.step_levels(
            level,
            width,
            base,
            Level::face_count,
            primvar::interpolate_face_uniform,
        )
    }

    /// Applies `step` level after level from the base to `level`; `count` sizes each
    /// level's data (in elements of `width` values).
    fn step_levels(
        &self,
        level: usize,
        width: usize,
        base: &[f64],
        count: impl Fn(&Level) -> usize,
        step: fn(&Level, &ChildMap, usize, &[f64], &mut [f64]),
    ) -> Result<Vec<f64>> {
        let mut current = base.to_vec();
        for l in 0..level {
            let n = crate::limits::checked_len(count(&self.levels[l + 1]), width, "refined data")?;
            let mut next = crate::limits::try_zeroed(n)?;
            step(&self.levels[l], &self.maps[l], width, &current, &mut next);
            current = next;
        }
        Ok(current)
    }

    /// Limit positions and tangents of the last level's vertices from that level's vertex
    /// data (as `PrimvarRefiner::Limit`).
    pub fn limit(&self, width: usize, values: &[f64]) -> Result<LimitValues> {
        let last = self.max_level();
        self.check_values(last, width, values)?;
        let n = values.len();
        let mut positions = crate::limits::try_zeroed(n)?;
        let mut tangent1 = crate::limits::try_zeroed(n)?;
        let mut tangent2 = crate::limits::try_zeroed(n)?;
        primvar::limit(
            &self.rules,
            self.level(last)?,
            width,
            values,
            &mut positions,
            Some((&mut tangent1, &mut tangent2)),
        );
        Ok(LimitValues {
            positions,
            tangent1,
            tangent2,
        })
    }

    /// The number of face-varying channels.
    pub fn fvar_channel_count(&self) -> usize {
        self.fvar.len()
    }

    fn fvar_level(&self, channel: usize, level: usize) -> Result<&FVarLevel> {
        let levels = self.fvar.get(channel).ok_or(Error::IndexOutOfRange {
            index: channel,
            len: self.fvar.len(),
        })?;
        levels.get(level).ok_or(Error::IndexOutOfRange {
            index: level,
            len: levels.len(),
        })
    }

    /// The number of values of a channel at a level.
    pub fn fvar_value_count(&self, channel: usize, level: usize) -> Result<usize> {
        Ok(self.fvar_level(channel, level)?.value_count)
    }

    /// The value index of every face corner of a level (holes included), in the input's
    /// winding, like [`Refiner::faces`].
    pub fn fvar_face_values(&self, channel: usize, level: usize) -> Result<Vec<Index>> {
        let fv = self.fvar_level(channel, level)?;
        let l = self.level_faces(level)?;
        let mut out = fv.face_values.clone();
        if self.left_handed {
            for f in 0..l.face_count() {
                let (a, b) = (
                    l.face_vertices.offsets[f] as usize,
                    l.face_vertices.offsets[f + 1] as usize,
                );
                out[a + 1..b].reverse();
            }
        }
        Ok(out)
    }

    fn check_fvar_values(
        &self,
        channel: usize,
        level: usize,
        width: usize,
        values: &[f64],
    ) -> Result<()> {
        let n = self.fvar_level(channel, level)?.value_count;
        check_data(n, width, values, "face-varying values")
    }

    /// A channel's values (`width` per value, given at the base level) interpolated to
    /// `level` (as `PrimvarRefiner::InterpolateFaceVarying`, level after level).
    pub fn interpolate_fvar(
        &self,
        channel: usize,
        level: usize,
        width: usize,
        base: &[f64],
    ) -> Result<Vec<f64>> {
        self.check_fvar_values(channel, 0, width, base)?;
        self.fvar_level(channel, level)?;
        let mut current = base.to_vec();
        for l in 0..level {
            let levels = &self.fvar[channel];
            let n =
                crate::limits::checked_len(levels[l + 1].value_count, width, "face-varying data")?;
            let mut next = crate::limits::try_zeroed(n)?;
            let step = FVarStep {
                rules: &self.rules,
                parent: &self.levels[l],
                child: &self.levels[l + 1],
                map: &self.maps[l],
                pf: &levels[l],
                cf: &levels[l + 1],
            };
            fvar_primvar::interpolate(&step, width, &current, &mut next);
            current = next;
        }
        Ok(current)
    }

    /// Limit values of a channel at the last level from its values there (as
    /// `PrimvarRefiner::LimitFaceVarying`).
    pub fn limit_fvar(&self, channel: usize, width: usize, values: &[f64]) -> Result<Vec<f64>> {
        let last = self.max_level();
        self.check_fvar_values(channel, last, width, values)?;
        let mut out = crate::limits::try_zeroed(values.len())?;
        fvar_primvar::limit(
            &self.rules,
            &self.levels[last],
            &self.fvar[channel][last],
            width,
            values,
            &mut out,
        );
        Ok(out)
    }
}
