//! One error enum for the whole core. Every variant maps 1:1 to a C status code
//! (`src/ffi/status.rs`), so a message produced here reaches C callers unchanged through
//! `kw_last_error_message`.

use std::fmt;

/// What kind of numeric input held a non-finite value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// The knot vector.
    Knot,
    /// Control point coordinates (index is the flat coordinate index).
    Point,
    /// Rational weights.
    Weight,
    /// An evaluation parameter.
    Parameter,
}

impl fmt::Display for InputKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            InputKind::Knot => "knot",
            InputKind::Point => "control point coordinate",
            InputKind::Weight => "weight",
            InputKind::Parameter => "parameter",
        })
    }
}

/// Errors reported by knotwork. Constructors validate and never silently repair input.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A required pointer was NULL (only raised by the C ABI layer).
    NullPointer {
        /// Name of the argument.
        argument: &'static str,
    },
    /// A caller-provided buffer holds fewer elements than the result needs.
    BufferTooSmall {
        /// Elements required.
        needed: usize,
        /// Elements provided.
        provided: usize,
    },
    /// A count whose byte size (or element count) overflows `usize` or the resource limits.
    SizeOverflow {
        /// What was being sized.
        what: &'static str,
    },
    /// Memory for a result could not be reserved.
    AllocationFailed {
        /// Bytes requested.
        bytes: usize,
    },
    /// An argument is invalid in a way not covered by a more specific variant.
    InvalidArgument(String),
    /// Two counts that must agree do not (e.g. weights vs control points).
    CountMismatch {
        /// What was counted.
        what: &'static str,
        /// The count required.
        expected: usize,
        /// The count given.
        found: usize,
    },
    /// NaN or infinity in numeric input.
    NonFinite {
        /// Which input.
        kind: InputKind,
        /// Index of the offending value.
        index: usize,
        /// The value itself.
        value: f64,
    },
    /// Dimension outside `1..=MAX_DIMENSION`.
    InvalidDimension {
        /// The dimension given.
        dimension: usize,
    },
    /// Degree outside `1..=MAX_DEGREE`.
    InvalidDegree {
        /// The degree given.
        degree: usize,
    },
    /// Knot count differs from control points + degree + 1.
    KnotCountMismatch {
        /// Knots required (control points + degree + 1).
        expected: usize,
        /// Knots given.
        found: usize,
    },
    /// Fewer than degree + 1 control points.
    TooFewControlPoints {
        /// Minimum number (degree + 1).
        needed: usize,
        /// Number given.
        found: usize,
    },
    /// `knots[index] < knots[index - 1]`.
    KnotsDecreasing {
        /// First index at which the sequence decreases.
        index: usize,
        /// `knots[index - 1]`.
        previous: f64,
        /// `knots[index]`.
        value: f64,
    },
    /// A knot value repeats more often than allowed (degree inside, degree + 1 at the ends).
    KnotMultiplicity {
        /// Index of the first occurrence of the value.
        index: usize,
        /// The knot value.
        value: f64,
        /// Its multiplicity.
        multiplicity: usize,
        /// The largest multiplicity allowed at that position.
        max: usize,
    },
    /// A rational weight is zero or negative.
    InvalidWeight {
        /// Index of the weight.
        index: usize,
        /// The weight.
        value: f64,
    },
    /// The parametric domain `[knots[p], knots[n]]` has zero length.
    EmptyDomain {
        /// Domain start.
        start: f64,
        /// Domain end.
        end: f64,
    },
    /// A result (point or derivative) is not representable in double precision: valid input at
    /// the limits of the range, e.g. knot spacings near 1e-300 for a high derivative.
    ResultNotFinite {
        /// What was computed.
        what: &'static str,
        /// Index of the first non-finite value in the output.
        index: usize,
    },
    /// An index is outside `0..len`.
    IndexOutOfRange {
        /// The index given.
        index: usize,
        /// The number of elements.
        len: usize,
    },
    /// A tolerance is zero, negative, infinite or NaN.
    InvalidTolerance {
        /// The tolerance given.
        value: f64,
    },
    /// The value is not an interior knot of the curve (knot removal).
    KnotNotFound {
        /// The value given.
        value: f64,
    },
    /// A knot is to be removed more times than it occurs.
    MultiplicityExceeded {
        /// The knot.
        value: f64,
        /// Its multiplicity.
        multiplicity: usize,
        /// The number of removals requested.
        requested: usize,
    },
    /// Two interpolation parameters (or abscissae) that must be distinct are equal.
    RepeatedParameter {
        /// Index of the second of the two.
        index: usize,
        /// The repeated value.
        value: f64,
    },
    /// Two consecutive points coincide where a parameterization needs distinct points.
    CoincidentPoints {
        /// Index of the first point.
        first: usize,
        /// Index of the second point.
        second: usize,
    },
    /// More subdivision or refinement levels than the documented limit.
    TooManyLevels {
        /// The levels requested.
        levels: usize,
        /// The limit.
        max: usize,
    },
    /// An iteration or a tolerance-driven search did not reach the requested accuracy.
    NotConverged {
        /// What did not converge, and how far it got.
        what: String,
    },
    /// A linear system is singular or too ill-conditioned to give a trustworthy result.
    IllConditioned {
        /// Which system, and why.
        what: String,
    },
    /// A face refers to a vertex index outside `0..vertex_count`.
    FaceVertexOutOfRange {
        /// The face.
        face: usize,
        /// The corner within the face.
        corner: usize,
        /// The vertex index given.
        vertex: usize,
        /// The number of vertices.
        vertex_count: usize,
    },
    /// A face has fewer than three vertices.
    FaceTooSmall {
        /// The face.
        face: usize,
        /// Its vertex count.
        size: usize,
    },
    /// A vertex occurs twice in one face.
    RepeatedFaceVertex {
        /// The face.
        face: usize,
        /// The repeated vertex.
        vertex: usize,
    },
    /// A crease names two vertices that no face edge joins.
    CreaseNotAnEdge {
        /// The crease's index in the input.
        crease: usize,
        /// First vertex.
        v0: usize,
        /// Second vertex.
        v1: usize,
    },
    /// A crease or corner sharpness is negative or NaN.
    InvalidSharpness {
        /// `"crease"` or `"corner"`.
        what: &'static str,
        /// The index of the tag in the input.
        index: usize,
        /// The value given.
        value: f64,
    },
    /// A hole names a face outside `0..face_count`.
    HoleOutOfRange {
        /// The hole's index in the input.
        index: usize,
        /// The face given.
        face: usize,
        /// The number of faces.
        face_count: usize,
    },
    /// A scheme that needs triangles (Loop, sqrt3, butterfly) was given another polygon.
    NonTriangleFace {
        /// The scheme.
        scheme: &'static str,
        /// The face.
        face: usize,
        /// Its vertex count.
        size: usize,
    },
    /// A face-varying value index is outside `0..value_count` of its channel.
    FVarIndexOutOfRange {
        /// The channel.
        channel: usize,
        /// The face-corner (flat index into the face vertices).
        corner: usize,
        /// The value index given.
        value: usize,
        /// The channel's value count.
        value_count: usize,
    },
    /// A malformed record in a mesh file (OBJ with tags).
    Parse {
        /// The file (or `"<memory>"`).
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A file could not be read or written.
    Io {
        /// The path.
        path: String,
        /// The system's message.
        message: String,
    },
    /// The operation is not implemented for this input (the message says what is missing).
    Unsupported(String),
    /// A face has no limit surface: a hole, a face at a smooth boundary with boundary
    /// interpolation `None`, or (Loop) a face next to a non-triangle.
    NoLimitSurface {
        /// The face.
        face: usize,
        /// Why.
        reason: &'static str,
    },
    /// An evaluation parameter lies outside the domain or is NaN. Parameters are never clamped.
    ParameterOutOfDomain {
        /// The parameter.
        t: f64,
        /// Domain start.
        start: f64,
        /// Domain end.
        end: f64,
    },
}

/// Result alias used throughout the core.
pub type Result<T> = std::result::Result<T, Error>;

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NullPointer { argument } => write!(f, "argument `{argument}` is NULL"),
            Error::BufferTooSmall { needed, provided } => write!(
                f,
                "output buffer too small: {needed} elements needed, {provided} provided"
            ),
            Error::SizeOverflow { what } => {
                write!(f, "size of {what} overflows the addressable or allowed size")
            }
            Error::AllocationFailed { bytes } => {
                write!(f, "could not allocate {bytes} bytes")
            }
            Error::InvalidArgument(msg) => write!(f, "invalid argument: {msg}"),
            Error::CountMismatch {
                what,
                expected,
                found,
            } => write!(f, "{found} {what} given, {expected} required"),
            Error::NonFinite { kind, index, value } => {
                write!(f, "{kind} at index {index} is not finite ({value:?})")
            }
            Error::InvalidDimension { dimension } => write!(
                f,
                "dimension {dimension} outside the supported range 1..={}",
                crate::limits::MAX_DIMENSION
            ),
            Error::InvalidDegree { degree } => write!(
                f,
                "degree {degree} outside the supported range 1..={}",
                crate::limits::MAX_DEGREE
            ),
            Error::KnotCountMismatch { expected, found } => write!(
                f,
                "knot count {found} differs from control points + degree + 1 = {expected}"
            ),
            Error::TooFewControlPoints { needed, found } => write!(
                f,
                "{found} control points given, at least degree + 1 = {needed} needed"
            ),
            Error::KnotsDecreasing {
                index,
                previous,
                value,
            } => write!(
                f,
                "knot vector not non-decreasing at index {index} ({value:?} < {previous:?})"
            ),
            Error::KnotMultiplicity {
                index,
                value,
                multiplicity,
                max,
            } => write!(
                f,
                "knot {value:?} starting at index {index} has multiplicity {multiplicity}, at most {max} allowed there"
            ),
            Error::InvalidWeight { index, value } => {
                write!(f, "weight at index {index} is {value:?}, weights must be > 0")
            }
            Error::EmptyDomain { start, end } => {
                write!(f, "parametric domain [{start:?}, {end:?}] is empty")
            }
            Error::ResultNotFinite { what, index } => write!(
                f,
                "{what} at output index {index} overflows double precision (input at the limits of the range)"
            ),
            Error::IndexOutOfRange { index, len } => {
                write!(f, "index {index} out of range (length {len})")
            }
            Error::InvalidTolerance { value } => {
                write!(f, "tolerance {value:?} is not positive and finite")
            }
            Error::KnotNotFound { value } => {
                write!(f, "{value:?} is not an interior knot of the curve")
            }
            Error::MultiplicityExceeded {
                value,
                multiplicity,
                requested,
            } => write!(
                f,
                "knot {value:?} has multiplicity {multiplicity}, cannot remove it {requested} times"
            ),
            Error::RepeatedParameter { index, value } => {
                write!(f, "parameter {index} repeats the value {value:?}")
            }
            Error::CoincidentPoints { first, second } => {
                write!(f, "points {first} and {second} coincide")
            }
            Error::TooManyLevels { levels, max } => {
                write!(f, "{levels} levels requested, at most {max} allowed")
            }
            Error::NotConverged { what } => write!(f, "did not converge: {what}"),
            Error::IllConditioned { what } => write!(f, "ill-conditioned: {what}"),
            Error::FaceVertexOutOfRange {
                face,
                corner,
                vertex,
                vertex_count,
            } => write!(
                f,
                "face {face} corner {corner}: vertex {vertex} out of range ({vertex_count} vertices)"
            ),
            Error::FaceTooSmall { face, size } => {
                write!(f, "face {face} has {size} vertices, at least 3 needed")
            }
            Error::RepeatedFaceVertex { face, vertex } => {
                write!(f, "face {face} uses vertex {vertex} more than once")
            }
            Error::CreaseNotAnEdge { crease, v0, v1 } => {
                write!(f, "crease {crease}: vertices {v0} and {v1} share no edge")
            }
            Error::InvalidSharpness { what, index, value } => {
                write!(f, "{what} {index}: sharpness {value:?} is negative or NaN")
            }
            Error::HoleOutOfRange {
                index,
                face,
                face_count,
            } => write!(f, "hole {index}: face {face} out of range ({face_count} faces)"),
            Error::NonTriangleFace { scheme, face, size } => {
                write!(f, "{scheme} needs triangles, face {face} has {size} vertices")
            }
            Error::FVarIndexOutOfRange {
                channel,
                corner,
                value,
                value_count,
            } => write!(
                f,
                "face-varying channel {channel} corner {corner}: value {value} out of range ({value_count} values)"
            ),
            Error::Parse {
                file,
                line,
                message,
            } => write!(f, "{file}:{line}: {message}"),
            Error::Io { path, message } => write!(f, "{path}: {message}"),
            Error::Unsupported(what) => write!(f, "not supported: {what}"),
            Error::NoLimitSurface { face, reason } => {
                write!(f, "face {face} has no limit surface: {reason}")
            }
            Error::ParameterOutOfDomain { t, start, end } => {
                if t.is_nan() {
                    write!(f, "parameter is NaN (domain [{start:?}, {end:?}])")
                } else {
                    write!(f, "parameter {t:?} outside the domain [{start:?}, {end:?}]")
                }
            }
        }
    }
}

impl std::error::Error for Error {}
