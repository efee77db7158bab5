//! Curve-shortening (curvature) flow `x_t = κN` of closed polylines in 2 to 4 dimensions.
//!
//! **Discretization.** A closed polyline `x_0 … x_{n-1}` (the edge `x_{n-1} → x_0` closes it;
//! do not repeat the first point) has edges `e_i = x_{i+1} - x_i` of lengths `h_i` and unit
//! directions `u_i`. The discrete curvature vector at vertex `i` is
//! `K_i = 2 (u_i - u_{i-1}) / (h_{i-1} + h_i)`: minus the gradient of the length at `x_i`
//! divided by the vertex's dual length `(h_{i-1} + h_i) / 2`, so the flow is the discrete
//! gradient flow of length. On a regular polygon inscribed in a circle of radius `R` it is
//! exactly `1/R` towards the centre, and for a planar polygon the area changes at exactly
//! `dA/dt = -Σ sin θ_i` (`θ_i` the turning angles), the discrete form of Gage–Hamilton's
//! `dA/dt = -2π` (`Σ θ_i = 2π` for a simple curve).
//!
//! **Time stepping.** Explicit Euler, `x ← x + Δt K`. Linearized, the normal displacement
//! obeys a heat equation whose matrix (weighted Laplacian) has, by Gershgorin, eigenvalues in
//! `[-4 / min(h_{i-1} h_i), 0]`, so Euler is stable for `Δt ≤ ½ min_i h_{i-1} h_i`. Every step
//! is clamped to half that bound, `Δt ≤ CFL · min_i h_{i-1} h_i` with [`CFL`] `= 1/4` (on a
//! regular polygon the zig-zag mode is then damped to zero in one step). The requested time is
//! split into `steps` equal intervals (or one, for `steps = 0`) and each interval is covered
//! by as many clamped steps as the bound needs; at most [`MAX_FLOW_STEPS`] steps in total.
//!
//! **Re-sampling.** The flow has no tangential restoring force, so vertices can bunch. With
//! `resample`, whenever the longest edge exceeds [`RESAMPLE_RATIO`] times the shortest (checked
//! before every step), the vertices are redistributed at equal arc length along the polyline
//! (linear interpolation, the first vertex kept). This never increases the length and keeps
//! the point count; without it each output point is the evolved input point.
//!
//! **Collapse.** A closed curve shrinks to a point in finite time (`A(0) / 2π` in the plane,
//! Gage–Hamilton–Grayson). As it does the edges and the stable step shrink; a time beyond
//! the collapse fails with [`Error::TooManyLevels`] once the step limit is reached, or with
//! [`Error::CoincidentPoints`] if two vertices merge first.

use crate::error::{Error, InputKind, Result};
use crate::limits::{check_dimension, checked_len, point_count};

/// Safety factor of the explicit step: `Δt ≤ CFL · min_i h_{i-1} h_i`, half the stability
/// bound (see the module documentation).
pub const CFL: f64 = 0.25;
/// Largest number of explicit steps one call may take (counting clamped sub-steps).
pub const MAX_FLOW_STEPS: usize = 1 << 20;
/// Re-sampling is triggered when the longest edge exceeds this multiple of the shortest.
pub const RESAMPLE_RATIO: f64 = 2.0;

/// Options of [`curve_shortening_flow`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FlowOptions {
    /// Number of equal time intervals (each still clamped to the stable step); 0 lets the
    /// stability bound alone choose the steps.
    pub steps: usize,
    /// Redistribute the vertices at equal arc length when the edges become uneven.
    pub resample: bool,
}

/// The evolved polyline and its history (one entry at the start and one after every step).
#[derive(Debug, Clone, PartialEq)]
pub struct FlowResult {
    /// The polyline at the final time (`n * dim` coordinates, the same `n` as the input).
    pub points: Vec<f64>,
    /// The time of each history entry (0 first, the requested time last).
    pub times: Vec<f64>,
    /// The length of the closed polyline at each entry.
    pub lengths: Vec<f64>,
    /// The signed (counter-clockwise positive) enclosed area at each entry, for planar
    /// polylines (`dim == 2`); empty otherwise.
    pub areas: Vec<f64>,
    /// The number of explicit steps taken.
    pub steps: usize,
}

/// Edge lengths `h_i = |x_{i+1} - x_i|` of the closed polyline.
fn edge_lengths(x: &[f64], dim: usize, h: &mut [f64]) {
    let n = h.len();
    for (i, hi) in h.iter_mut().enumerate() {
        let j = (i + 1) % n;
        *hi = (0..dim)
            .map(|c| (x[j * dim + c] - x[i * dim + c]).powi(2))
            .sum::<f64>()
            .sqrt();
    }
}

/// The first edge whose length is zero to rounding (at most `4 ε max|x|`: below that the
/// coordinates cannot resolve it), as a [`Error::CoincidentPoints`].
fn check_edges(x: &[f64], h: &[f64]) -> Result<()> {
    let n = h.len();
    let floor = 4.0 * f64::EPSILON * x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    match h.iter().position(|&v| v.is_nan() || v <= floor) {
        Some(i) => Err(Error::CoincidentPoints {
            first: i,
            second: (i + 1) % n,
        }),
        None => Ok(()),
    }
}

/// The discrete curvature vectors `K_i = 2 (u_i - u_{i-1}) / (h_{i-1} + h_i)` of a closed
/// polyline of `points.len() / dim` vertices (flat, `dim` coordinates each).
///
/// Errors: as [`curve_shortening_flow`] for the polyline itself.
pub fn curvature_vectors(points: &[f64], dim: usize) -> Result<Vec<f64>> {
    let n = check_polyline(points, dim)?;
    let mut h = vec![0.0; n];
    edge_lengths(points, dim, &mut h);
    check_edges(points, &h)?;
    let mut k = vec![0.0; points.len()];
    curvature_into(points, dim, &h, &mut k);
    Ok(k)
}

fn curvature_into(x: &[f64], dim: usize, h: &[f64], k: &mut [f64]) {
    let n = h.len();
    for i in 0..n {
        let (prev, next) = ((i + n - 1) % n, (i + 1) % n);
        let w = 2.0 / (h[prev] + h[i]);
        for c in 0..dim {
            let u_next = (x[next * dim + c] - x[i * dim + c]) / h[i];
            let u_prev = (x[i * dim + c] - x[prev * dim + c]) / h[prev];
            k[i * dim + c] = w * (u_next - u_prev);
        }
    }
}

/// Signed area of a closed planar polygon (shoelace formula).
fn area2(x: &[f64]) -> f64 {
    let n = x.len() / 2;
    0.5 * (0..n)
        .map(|i| {
            let j = (i + 1) % n;
            x[2 * i] * x[2 * j + 1] - x[2 * j] * x[2 * i + 1]
        })
        .sum::<f64>()
}

/// Redistributes the vertices at equal arc length along the closed polyline (first kept).
fn resample(x: &mut [f64], dim: usize, h: &[f64]) {
    let n = h.len();
    let total: f64 = h.iter().sum();
    let old = x.to_vec();
    let (mut edge, mut start) = (0, 0.0);
    for k in 1..n {
        let s = total * k as f64 / n as f64;
        while edge + 1 < n && start + h[edge] < s {
            start += h[edge];
            edge += 1;
        }
        let f = ((s - start) / h[edge]).clamp(0.0, 1.0);
        let j = (edge + 1) % n;
        for c in 0..dim {
            x[k * dim + c] = old[edge * dim + c] + f * (old[j * dim + c] - old[edge * dim + c]);
        }
    }
}

fn check_polyline(points: &[f64], dim: usize) -> Result<usize> {
    check_dimension(dim)?;
    if dim == 1 {
        return Err(Error::InvalidArgument(
            "curve-shortening flow needs dimension >= 2, got 1".into(),
        ));
    }
    let n = point_count(points, dim, "point coordinates")?;
    if n < 3 {
        return Err(Error::TooFewControlPoints {
            needed: 3,
            found: n,
        });
    }
    if let Some((index, &value)) = points.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFinite {
            kind: InputKind::Point,
            index,
            value,
        });
    }
    Ok(n)
}

/// Evolves the closed polyline `points` (`dim` = 2 … 4 coordinates per point, at least 3
/// points, the closing edge implied) by the curve-shortening flow for `time` (see the module
/// documentation for the discretization, the step bound and re-sampling).
///
/// Errors: dimension outside 1..=4 ([`Error::InvalidDimension`]) or 1
/// ([`Error::InvalidArgument`]); a coordinate count not a multiple of `dim`
/// ([`Error::CountMismatch`]); fewer than 3 points ([`Error::TooFewControlPoints`]);
/// non-finite coordinates ([`Error::NonFinite`]); `time` negative or not finite
/// ([`Error::InvalidArgument`]); two consecutive points (or the last and the first) equal
/// to rounding, `|x_{i+1} - x_i| <= 4 ε max|x|` ([`Error::CoincidentPoints`], also if the flow
/// merges two vertices, as it does at the collapse); more than
/// [`MAX_FLOW_STEPS`] steps requested or needed ([`Error::TooManyLevels`], the "levels" being
/// steps); a point overflowing ([`Error::ResultNotFinite`]).
pub fn curve_shortening_flow(
    points: &[f64],
    dim: usize,
    time: f64,
    options: FlowOptions,
) -> Result<FlowResult> {
    flow(points, dim, time, options, MAX_FLOW_STEPS)
}

/// [`curve_shortening_flow`] with the step limit as an argument (tests use a small one).
fn flow(
    points: &[f64],
    dim: usize,
    time: f64,
    options: FlowOptions,
    max_steps: usize,
) -> Result<FlowResult> {
    let n = check_polyline(points, dim)?;
    if !(time.is_finite() && time >= 0.0) {
        return Err(Error::InvalidArgument(format!(
            "flow time {time:?} is not finite and >= 0"
        )));
    }
    if options.steps > max_steps {
        return Err(Error::TooManyLevels {
            levels: options.steps,
            max: max_steps,
        });
    }
    checked_len(n, dim, "flow points")?;
    let mut x = points.to_vec();
    let mut h = vec![0.0; n];
    let mut k = vec![0.0; x.len()];
    edge_lengths(&x, dim, &mut h);
    check_edges(&x, &h)?;
    let planar = dim == 2;
    let mut result = FlowResult {
        points: Vec::new(),
        times: vec![0.0],
        lengths: vec![h.iter().sum()],
        areas: if planar { vec![area2(&x)] } else { Vec::new() },
        steps: 0,
    };
    let intervals = options.steps.max(1);
    let mut t = 0.0;
    for interval in 1..=intervals {
        let t_end = if interval == intervals {
            time
        } else {
            time * interval as f64 / intervals as f64
        };
        while t < t_end {
            if options.resample {
                let (lo, hi) = h
                    .iter()
                    .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
                if hi > RESAMPLE_RATIO * lo {
                    resample(&mut x, dim, &h);
                    edge_lengths(&x, dim, &mut h);
                    check_edges(&x, &h)?;
                }
            }
            let bound = CFL
                * (0..n)
                    .map(|i| h[(i + n - 1) % n] * h[i])
                    .fold(f64::INFINITY, f64::min);
            if result.steps == max_steps {
                return Err(Error::TooManyLevels {
                    levels: max_steps + 1,
                    max: max_steps,
                });
            }
            let dt = bound.min(t_end - t);
            curvature_into(&x, dim, &h, &mut k);
            x.iter_mut().zip(&k).for_each(|(p, v)| *p += dt * v);
            t = if dt == t_end - t { t_end } else { t + dt };
            result.steps += 1;
            if let Some(index) = x.iter().position(|v| !v.is_finite()) {
                return Err(Error::ResultNotFinite {
                    what: "flow point coordinate",
                    index,
                });
            }
            edge_lengths(&x, dim, &mut h);
            check_edges(&x, &h)?;
            result.times.push(t);
            result.lengths.push(h.iter().sum());
            if planar {
                result.areas.push(area2(&x));
            }
        }
    }
    result.points = x;
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A regular polygon on a circle of radius R: every K_i is exactly 1/R towards the centre.
    #[test]
    fn regular_polygon_curvature_is_one_over_radius() {
        let (n, r) = (17, 2.5);
        let p: Vec<f64> = (0..n)
            .flat_map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        let k = curvature_vectors(&p, 2).unwrap();
        for i in 0..n {
            let (kx, ky) = (k[2 * i], k[2 * i + 1]);
            assert!((kx + p[2 * i] / (r * r)).abs() <= 1e-14);
            assert!((ky + p[2 * i + 1] / (r * r)).abs() <= 1e-14);
        }
    }

    /// The step limit also applies to the steps the stability bound adds.
    #[test]
    fn step_limit_during_the_run() {
        // A unit 16-gon: edges 2 sin(π/16) ≈ 0.39, stable step ≈ 0.038, shrinking with it.
        let p: Vec<f64> = (0..16)
            .flat_map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 16.0;
                [a.cos(), a.sin()]
            })
            .collect();
        let opts = FlowOptions::default();
        let r = flow(&p, 2, 0.4, opts, 10);
        assert_eq!(
            r,
            Err(Error::TooManyLevels {
                levels: 11,
                max: 10
            })
        );
        assert!(flow(&p, 2, 0.4, opts, 1000).unwrap().steps > 10);
        let few = FlowOptions {
            steps: 11,
            resample: false,
        };
        assert!(matches!(
            flow(&p, 2, 0.4, few, 10),
            Err(Error::TooManyLevels { levels: 11, .. })
        ));
    }

    #[test]
    fn resampling_evens_the_edges() {
        // A square with one side split unevenly.
        let mut p = vec![0.0, 0.0, 0.1, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let mut h = vec![0.0; 5];
        edge_lengths(&p, 2, &mut h);
        resample(&mut p, 2, &h);
        edge_lengths(&p, 2, &mut h);
        // Equal arc-length spacing on the square (perimeter 4, step 0.8), first vertex kept.
        assert_eq!(&p[..2], &[0.0, 0.0]);
        assert!((p[2] - 0.8).abs() <= 1e-15 && p[3] == 0.0);
        assert!((p[4] - 1.0).abs() <= 1e-15 && (p[5] - 0.6).abs() <= 1e-15);
        assert!(h.iter().sum::<f64>() <= 4.0 + 1e-15);
    }
}
