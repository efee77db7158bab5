//! Subdivision surfaces with OpenSubdiv's rule set, in OpenSubdiv's layers: [`sdc`] holds the
//! scheme rules only, [`topo`] the validated index topology, [`refine`] the refinement of
//! topology level by level, [`primvar`] the interpolation of data through it, and
//! [`Refiner`] puts them together.

pub mod bfr;
pub mod eval;
pub mod fvar;
pub mod fvar_primvar;
pub(crate) mod hull_stencil;
pub mod limit_surface;
pub(crate) mod marks;
pub mod primvar;
pub mod refine;
pub mod refiner;
pub(crate) mod rows;
pub mod schemes;
pub mod sdc;
pub mod stencil;
pub mod topo;

pub use bfr::surface::{CompatibleSurface, Parameterization};
pub use eval::{ExactSurface, LimitSample};
pub use limit_surface::{mode_deviation, LimitMode, LimitSurface};
pub use refiner::{LimitValues, Refiner, MAX_LEVELS};
pub use sdc::options::{
    CreasingMethod, FVarLinearInterpolation, Options, Scheme, TriangleSubdivision,
    VtxBoundaryInterpolation,
};
pub use stencil::{LimitStencilTable, StencilTable};
pub use topo::descriptor::{EdgeCrease, FVarChannel, TopologyDescriptor, VertexCorner};
