//! The topology of an irregular patch's corners, as `Far::SourcePatch`: for each corner the
//! number of incident faces in its span, where the patch face lies among them, and whether
//! the corner is on a boundary, sharp or a dart. Irregular (Gregory) patch points are
//! computed from the rings of source points around each corner.

/// One corner of a source patch (`Far::SourcePatch::Corner`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[allow(dead_code)] // used by the Gregory and Loop patch builders, landing next
pub(crate) struct SourceCorner {
    /// Faces in the corner's span (its valence within the span).
    pub num_faces: usize,
    /// Position of the patch face among them.
    pub patch_face: usize,
    /// The span is bounded (a boundary or inf-sharp edges cut the ring).
    pub boundary: bool,
    /// The corner is sharp (an inf-sharp corner of the limit surface).
    pub sharp: bool,
    /// The corner is a dart.
    pub dart: bool,
    /// Bookkeeping shared with the neighbouring corners, as in OpenSubdiv.
    pub shares_with_prev: bool,
    /// See `shares_with_prev`.
    pub shares_with_next: bool,
    /// An interior corner of valence 2.
    pub val2_interior: bool,
    /// Next to an interior corner of valence 2.
    pub val2_adjacent: bool,
}

/// A source patch (`Far::SourcePatch`): 3 or 4 corners and the sizes derived from them.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
#[allow(dead_code)] // see SourceCorner
pub(crate) struct SourcePatch {
    /// The corners (the first `num_corners` are used).
    pub corners: [SourceCorner; 4],
    /// 3 (triangle) or 4 (quad).
    pub num_corners: usize,
    /// Total distinct source points.
    pub num_source_points: usize,
    /// Largest corner valence.
    pub max_valence: usize,
    /// Largest ring size.
    pub max_ring_size: usize,
    /// Points in each corner's ring.
    pub ring_sizes: [usize; 4],
    /// Points each corner adds to the source points.
    pub local_ring_sizes: [usize; 4],
    /// Where each corner's local points start.
    pub local_ring_offsets: [usize; 4],
}
