//! The input topology, in the manner of OpenSubdiv's `Far::TopologyDescriptor`: faces as
//! counts plus vertex indices, with the tags (creases, corners, holes) and face-varying
//! channels attached. It is plain data; [`crate::subdiv::Refiner::try_new`] validates it.

/// A semi-sharp (or, at 10 and above, infinitely sharp) crease on the edge `v0`–`v1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeCrease {
    /// First vertex of the edge.
    pub v0: usize,
    /// Second vertex of the edge.
    pub v1: usize,
    /// Sharpness; rounded to `f32` as OpenSubdiv stores it.
    pub sharpness: f64,
}

/// A sharp vertex (corner).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VertexCorner {
    /// The vertex.
    pub vertex: usize,
    /// Sharpness; rounded to `f32` as OpenSubdiv stores it.
    pub sharpness: f64,
}

/// One face-varying channel: a value index for every face corner (in the order of
/// `TopologyDescriptor::face_vertices`) into `value_count` values.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct FVarChannel {
    /// Number of distinct values in the channel.
    pub value_count: usize,
    /// One value index per face corner.
    pub value_indices: Vec<usize>,
}

/// A polygon mesh's topology and tags, unvalidated.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TopologyDescriptor {
    /// Number of vertices (unused vertices are allowed and kept).
    pub vertex_count: usize,
    /// Number of vertices of each face.
    pub face_counts: Vec<usize>,
    /// The faces' vertices, face after face.
    pub face_vertices: Vec<usize>,
    /// Edge creases.
    pub creases: Vec<EdgeCrease>,
    /// Vertex corners.
    pub corners: Vec<VertexCorner>,
    /// Faces that are holes.
    pub holes: Vec<usize>,
    /// Face-varying channels.
    pub fvar_channels: Vec<FVarChannel>,
    /// Faces are wound clockwise (`Far::TopologyDescriptor::isLeftHanded`): the faces are
    /// read in reverse order, so the refined faces keep the input's winding.
    pub left_handed: bool,
    /// Accept faces that visit a vertex again away from itself (`[a, b, a, c]`, as in
    /// OpenSubdiv's regression shape `catmark_nonman_edges`) and refine them as OpenSubdiv
    /// does: the doubled edges are non-manifold, the face is folded onto them. Off by
    /// default, where such a face is [`crate::Error::RepeatedFaceVertex`], since it is
    /// usually an indexing mistake. A vertex repeated next to itself (a degenerate edge) is
    /// always accepted, as OpenSubdiv refines it.
    pub allow_repeated_vertices: bool,
}

impl TopologyDescriptor {
    /// The descriptor of `vertex_count` vertices and `faces` (each its vertex indices), with
    /// no tags and the default flags.
    pub fn from_faces<F: AsRef<[usize]>>(vertex_count: usize, faces: &[F]) -> TopologyDescriptor {
        TopologyDescriptor {
            vertex_count,
            face_counts: faces.iter().map(|f| f.as_ref().len()).collect(),
            face_vertices: faces
                .iter()
                .flat_map(|f| f.as_ref().iter().copied())
                .collect(),
            ..TopologyDescriptor::default()
        }
    }
}
