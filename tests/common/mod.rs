//! Random curves and parameters, and mesh descriptors, shared by the integration tests.
#![allow(dead_code)]

use knotwork::NurbsCurve;

pub struct Rng(pub u64);
impl Rng {
    pub fn f(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn below(&mut self, n: usize) -> usize {
        ((self.f() * n as f64) as usize).min(n - 1)
    }
}

/// Random knots for `n` control points of degree `p`: non-uniform, interior multiplicities up
/// to `p`, clamped or not.
pub fn random_knots(rng: &mut Rng, n: usize, p: usize, clamped: bool) -> Vec<f64> {
    let m = n + p + 1;
    let mut k = Vec::with_capacity(m);
    let mut x = 0.0;
    if clamped {
        k.extend(std::iter::repeat_n(0.0, p + 1));
    }
    while k.len() < m {
        x += 0.05 + rng.f();
        let mult = 1 + rng.below(p);
        for _ in 0..mult {
            if k.len() < m - if clamped { p + 1 } else { 0 } {
                k.push(x);
            }
        }
        if clamped && k.len() == m - (p + 1) {
            x += 0.05 + rng.f();
            k.extend(std::iter::repeat_n(x, p + 1));
        }
    }
    k
}

pub fn random_curve(rng: &mut Rng, dim: usize, p: usize, rational: bool) -> Option<NurbsCurve> {
    let n = p + 1 + rng.below(12);
    let clamped = rng.f() < 0.5;
    let knots = random_knots(rng, n, p, clamped);
    let pts: Vec<f64> = (0..n * dim).map(|_| rng.f() * 4.0 - 2.0).collect();
    // Log-uniform weights in 1e-3..1e3: large ratios expose precision loss near span ends.
    let w: Vec<f64> = (0..n).map(|_| 10f64.powf(rng.f() * 6.0 - 3.0)).collect();
    // Unclamped random vectors can produce an empty domain; those are skipped.
    NurbsCurve::try_new(dim, p, &knots, &pts, rational.then_some(&w[..])).ok()
}

pub fn params(c: &NurbsCurve, rng: &mut Rng) -> Vec<f64> {
    let (a, b) = c.domain();
    let mut ts: Vec<f64> = (0..40).map(|_| a + (b - a) * rng.f()).collect();
    ts.extend(
        c.knots()
            .as_slice()
            .iter()
            .copied()
            .filter(|&u| u >= a && u <= b),
    );
    ts.extend([a, b]);
    ts
}

/// A subdivision descriptor of `n` vertices and the given faces (no tags).
pub fn desc<F: AsRef<[usize]>>(n: usize, faces: &[F]) -> knotwork::subdiv::TopologyDescriptor {
    knotwork::subdiv::TopologyDescriptor::from_faces(n, faces)
}

/// A torus of n x m quads (closed, every vertex regular), with a deterministic wobble.
pub fn torus(
    n: usize,
    m: usize,
    triangles: bool,
) -> (knotwork::subdiv::TopologyDescriptor, Vec<f64>) {
    let id = |i: usize, j: usize| (j % m) * n + (i % n);
    let mut faces = Vec::new();
    for j in 0..m {
        for i in 0..n {
            let q = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
            if triangles {
                faces.push(vec![q[0], q[1], q[2]]);
                faces.push(vec![q[0], q[2], q[3]]);
            } else {
                faces.push(q.to_vec());
            }
        }
    }
    let refs: Vec<&[usize]> = faces.iter().map(|f| f.as_slice()).collect();
    let mut p = Vec::new();
    for j in 0..m {
        for i in 0..n {
            let (u, v) = (
                std::f64::consts::TAU * i as f64 / n as f64,
                std::f64::consts::TAU * j as f64 / m as f64,
            );
            let r = 1.0 + 0.05 * ((3 * i + 7 * j) % 5) as f64;
            p.extend([
                (2.0 + r * v.cos()) * u.cos(),
                (2.0 + r * v.cos()) * u.sin(),
                r * v.sin(),
            ]);
        }
    }
    (desc(n * m, &refs), p)
}

/// An `n` x `n` grid of quads over a wavy height field, vertex `j * (n + 1) + i` at `(i, j)`.
pub fn wavy_grid(n: usize) -> (knotwork::subdiv::TopologyDescriptor, Vec<f64>) {
    let id = |i: usize, j: usize| j * (n + 1) + i;
    let mut faces = Vec::new();
    for j in 0..n {
        for i in 0..n {
            faces.push(vec![id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    let mut p = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64, j as f64);
            p.extend([x, y, 0.3 * (x * 0.7).sin() * (y * 0.5).cos()]);
        }
    }
    (desc((n + 1) * (n + 1), &faces), p)
}
