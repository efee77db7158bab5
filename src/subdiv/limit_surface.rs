//! A mesh's limit surface in either evaluation mode: OpenSubdiv-compatible (the default, the
//! surface `Bfr::Surface` builds) or exact (the true limit near extraordinary vertices).

use crate::error::{Error, Result};
use crate::limits::memory_budget;
use crate::subdiv::bfr::surface::{CompatibleSurface, Parameterization};
use crate::subdiv::eval::{evaluate_grouped_rows, stride, ExactSurface, LimitSample};
use crate::subdiv::sdc::options::{Options, Scheme};
use crate::subdiv::topo::descriptor::TopologyDescriptor;

/// How the limit surface is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LimitMode {
    /// The numbers of OpenSubdiv's `Bfr::Surface` with default options: exact on regular
    /// patches, Gregory end caps after isolating irregular features (2 levels smooth, 6
    /// sharp). Faces of any size (n-gons through quad sub-faces).
    #[default]
    Compatible,
    /// The true limit surface (refinement until the patch is regular).
    Exact,
}

#[derive(Debug)]
enum Inner {
    Compatible(CompatibleSurface),
    Exact(ExactSurface),
    /// Loop's exact surface shares the compatible mode's descent (bilinear's is the
    /// compatible one).
    ExactLoop(CompatibleSurface),
}

/// A mesh with its vertex data and the mode its limit surface is evaluated in.
#[derive(Debug)]
pub struct LimitSurface {
    inner: Inner,
    width: usize,
}

impl LimitSurface {
    /// The limit surface of `desc` with `points` (`width` values per vertex).
    pub fn try_new(
        desc: &TopologyDescriptor,
        scheme: Scheme,
        options: Options,
        mode: LimitMode,
        width: usize,
        points: &[f64],
    ) -> Result<LimitSurface> {
        let inner = match mode {
            LimitMode::Compatible => Inner::Compatible(CompatibleSurface::try_new(
                desc, scheme, options, width, points,
            )?),
            LimitMode::Exact if scheme == Scheme::Loop => {
                Inner::ExactLoop(CompatibleSurface::exact_loop(desc, options, width, points)?)
            }
            // Bilinear subdivision converges to the bilinear patches Bfr evaluates.
            LimitMode::Exact if scheme == Scheme::Bilinear => Inner::ExactLoop(
                CompatibleSurface::try_new(desc, scheme, options, width, points)?,
            ),
            LimitMode::Exact => {
                Inner::Exact(ExactSurface::try_new(desc, scheme, options, width, points)?)
            }
        };
        Ok(LimitSurface { inner, width })
    }

    /// The evaluation mode.
    pub fn mode(&self) -> LimitMode {
        match self.inner {
            Inner::Compatible(_) => LimitMode::Compatible,
            Inner::Exact(_) | Inner::ExactLoop(_) => LimitMode::Exact,
        }
    }

    /// Values per vertex.
    pub fn width(&self) -> usize {
        self.width
    }

    /// The sample at `(u, v)` of base face `face`.
    pub fn evaluate(&self, face: usize, u: f64, v: f64) -> Result<LimitSample> {
        match &self.inner {
            Inner::Compatible(s) | Inner::ExactLoop(s) => s.evaluate(face, u, v),
            Inner::Exact(s) => s.evaluate(face, u, v),
        }
    }

    /// The `(u, v)` layout of base face `face` (the same in both modes).
    pub fn parameterization(&self, face: usize) -> Result<Parameterization> {
        match &self.inner {
            Inner::Compatible(s) | Inner::ExactLoop(s) => s.parameterization(face),
            Inner::Exact(s) => s.parameterization(face),
        }
    }

    /// Whether base face `face` has a limit surface (not a hole; faces at a smooth boundary
    /// under boundary interpolation `None` are holes).
    pub fn has_limit(&self, face: usize) -> Result<bool> {
        match &self.inner {
            Inner::Compatible(s) | Inner::ExactLoop(s) => s.has_limit(face),
            Inner::Exact(s) => s.has_limit(face),
        }
    }

    /// The samples at `params` of base face `face` (sharing refinement where the mode can).
    pub fn evaluate_face(&self, face: usize, params: &[(f64, f64)]) -> Result<Vec<LimitSample>> {
        match &self.inner {
            Inner::Compatible(s) | Inner::ExactLoop(s) => s.evaluate_face(face, params),
            Inner::Exact(s) => params
                .iter()
                .map(|&(u, v)| s.evaluate(face, u, v))
                .collect(),
        }
    }

    /// Values per query of [`LimitSurface::evaluate_many`] for a derivative order.
    pub fn stride(&self, derivatives: usize) -> usize {
        stride(self.width, derivatives)
    }

    /// Evaluates many queries at once (in parallel), as [`ExactSurface::evaluate_many`].
    pub fn evaluate_many(
        &self,
        faces: &[usize],
        u: &[f64],
        v: &[f64],
        derivatives: usize,
    ) -> Result<Vec<f64>> {
        match &self.inner {
            // Queries on one face share its patch tree.
            Inner::Compatible(s) | Inner::ExactLoop(s) => evaluate_grouped_rows(
                self.width,
                faces,
                u,
                v,
                derivatives,
                true,
                |f, params, rows| s.evaluate_face_rows(f, params, rows),
            ),
            Inner::Exact(s) => s.evaluate_many(faces, u, v, derivatives),
        }
    }
}

/// How far the OpenSubdiv-compatible surface of a mesh is from its exact limit surface: for
/// each base face the largest distance between the two modes' positions over
/// [`Parameterization::grid`]`(samples)`, NaN for a face without a limit surface. Zero (to
/// rounding) where Bfr's patches are regular; the Gregory end caps near irregular features
/// account for the rest.
pub fn mode_deviation(
    desc: &TopologyDescriptor,
    scheme: Scheme,
    options: Options,
    width: usize,
    points: &[f64],
    samples: usize,
) -> Result<Vec<f64>> {
    let compatible =
        LimitSurface::try_new(desc, scheme, options, LimitMode::Compatible, width, points)?;
    let exact = LimitSurface::try_new(desc, scheme, options, LimitMode::Exact, width, points)?;
    (0..desc.face_counts.len())
        .map(|f| {
            if !compatible.has_limit(f)? {
                return Ok(f64::NAN);
            }
            let mut worst = 0.0f64;
            let param = compatible.parameterization(f)?;
            // The grid is held whole (16 bytes a parameter), the samples a block at a time.
            param
                .grid_len(samples)
                .filter(|&n| n.saturating_mul(16) <= memory_budget(isize::MAX as usize))
                .ok_or(Error::SizeOverflow {
                    what: "mode deviation grid",
                })?;
            let grid = param.grid(samples);
            for block in grid.chunks(4096) {
                let a_all = compatible.evaluate_face(f, block)?;
                for (&(u, v), a) in block.iter().zip(a_all) {
                    let b = exact.evaluate(f, u, v)?;
                    let d2: f64 = a.p.iter().zip(&b.p).map(|(x, y)| (x - y) * (x - y)).sum();
                    worst = worst.max(d2.sqrt());
                }
            }
            Ok(worst)
        })
        .collect()
}
