//! A base face's whole patch tree, built once per control-hull topology and shared by every
//! face with that topology (Bfr's `SurfaceFactoryCache`, which caches irregular patches by
//! topology). The tree is built over the weights of the hull's vertices instead of their
//! values: the hull is refined with the identity as its vertex data (one column per hull
//! vertex), so each patch's control points come out as rows of weights, and a face's
//! samples need only its hull's values. The tree holds every node the face's descent can
//! reach (Bfr's `PatchTree` also covers the whole face), so it serves any query.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use crate::error::Result;
use crate::subdiv::bfr::patch::Patch;
use crate::subdiv::bfr::sparse::refine_selected;
use crate::subdiv::bfr::surface::{sample_into, Query, Walk};
use crate::subdiv::bfr::tags::{face_tags, FarTag};
use crate::subdiv::refiner::Refiner;
use crate::subdiv::topo::descriptor::TopologyDescriptor;
use crate::subdiv::topo::Level;

/// A node of the tree: a patch, or the children after one refinement step (an n-gon's
/// sub-faces at the root, else the four quadrants or sub-triangles).
#[derive(Debug)]
enum Node {
    /// Index of the patch in [`PatchTree::patches`].
    Leaf(usize),
    /// The children, consecutive in [`PatchTree::nodes`] from `first` (child `j` at
    /// `first + j`).
    Split { n_gon: bool, first: usize },
}

/// The patch tree of a face (node 0 its root), its patches over the weights of its hull's
/// vertices.
#[derive(Debug)]
pub(crate) struct PatchTree {
    nodes: Vec<Node>,
    patches: Vec<Patch>,
    hull_vertices: usize,
}

/// Bytes the trees of one surface may keep: past it, further trees are built, used and
/// dropped. A mesh whose faces all differ (every crease of its own sharpness) would otherwise
/// hold every face's tree, up to hundreds of kilobytes each near deep sharp features.
const CACHE_BYTES: usize = 256 << 20;

/// Trees by hull topology (the hull's descriptor, as [`key`] encodes it), up to a budget of
/// bytes.
#[derive(Debug)]
pub(crate) struct Cache {
    trees: Mutex<Stored>,
    budget: usize,
}

#[derive(Debug, Default)]
struct Stored {
    map: HashMap<Vec<u64>, Arc<PatchTree>>,
    bytes: usize,
}

impl Default for Cache {
    fn default() -> Cache {
        Cache::with_budget(CACHE_BYTES)
    }
}

impl Cache {
    /// An empty cache that keeps trees of at most `budget` bytes in all.
    pub(crate) fn with_budget(budget: usize) -> Cache {
        Cache {
            trees: Mutex::default(),
            budget,
        }
    }

    /// The number of trees kept.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.lock().map.len()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Stored> {
        // A poisoned lock only means another thread panicked while holding it; the map is
        // still consistent (each change is one insert and one addition).
        self.trees.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The tree of hull `desc` (root face 0), built by `build` on the first request and
    /// kept while the budget allows. The lock is not held while building, so two threads may
    /// build the same tree once each; the first stored wins.
    pub(crate) fn get(
        &self,
        desc: &TopologyDescriptor,
        build: impl FnOnce() -> Result<PatchTree>,
    ) -> Result<Arc<PatchTree>> {
        let k = key(desc);
        if let Some(t) = self.lock().map.get(&k).cloned() {
            return Ok(t);
        }
        let tree = Arc::new(build()?);
        let bytes = tree.bytes() + 8 * k.len();
        let mut stored = self.lock();
        if let Some(t) = stored.map.get(&k) {
            return Ok(t.clone());
        }
        if stored.bytes + bytes <= self.budget {
            stored.bytes += bytes;
            stored.map.insert(k, tree.clone());
        }
        Ok(tree)
    }
}

/// Everything of a hull that the tree depends on, as integers: counts, face vertices,
/// crease and corner sharpness (bits of the value), holes, winding.
fn key(d: &TopologyDescriptor) -> Vec<u64> {
    debug_assert!(d.fvar_channels.is_empty());
    let mut k = Vec::with_capacity(
        6 + d.face_counts.len() + d.face_vertices.len() + 3 * d.creases.len() + 2 * d.corners.len(),
    );
    k.push(d.vertex_count as u64);
    k.push(d.face_counts.len() as u64);
    k.extend(d.face_counts.iter().map(|&x| x as u64));
    k.extend(d.face_vertices.iter().map(|&x| x as u64));
    k.push(d.creases.len() as u64);
    for c in &d.creases {
        k.extend([c.v0 as u64, c.v1 as u64, c.sharpness.to_bits()]);
    }
    k.push(d.corners.len() as u64);
    for c in &d.corners {
        k.extend([c.vertex as u64, c.sharpness.to_bits()]);
    }
    k.push(d.holes.len() as u64);
    k.extend(d.holes.iter().map(|&x| x as u64));
    k.push(u64::from(d.left_handed));
    k
}

impl PatchTree {
    /// Bytes held by the tree (its nodes and patch rows).
    fn bytes(&self) -> usize {
        std::mem::size_of::<Node>() * self.nodes.len()
            + self.patches.iter().map(Patch::bytes).sum::<usize>()
    }

    /// The tree of face 0 of `hull` (the base level of a refiner of the hull alone; `tags`
    /// its corners' Far tags), descending as `walk` decides. Built level by level, as
    /// `RefineAdaptive` isolates features: the faces of one depth that `walk` refines further
    /// are refined together, once, with the union of their one-rings (which holds all that
    /// their children's patches and tags depend on, see [`refine_selected`]).
    pub(crate) fn build(walk: &Walk<'_>, hull: &Level, tags: Vec<FarTag>) -> Result<PatchTree> {
        let n = hull.vertex_count;
        let mut identity = vec![0.0; n * n];
        for v in 0..n {
            identity[v * n + v] = 1.0;
        }
        let mut tree = PatchTree {
            nodes: vec![Node::Leaf(usize::MAX)],
            patches: Vec::new(),
            hull_vertices: n,
        };
        // (node, face of the current level, its tags when known) at the current depth.
        let mut pending = vec![(0, 0, Some(tags))];
        let mut refined: Option<(Refiner, Vec<f64>)> = None;
        for depth in 0.. {
            let (level, pts) = match &refined {
                Some((r, p)) => (r.level(1)?, p.as_slice()),
                None => (hull, identity.as_slice()),
            };
            let mut split = Vec::new();
            for (node, f, tags) in pending {
                let tags = tags.unwrap_or_else(|| face_tags(level, f, walk.reg, false));
                let (leaf, regular) = walk.leaf(level, f, &tags, depth)?;
                if leaf {
                    tree.patches
                        .push(Patch::new(level, pts, n, f, &tags, walk.reg, regular)?);
                    tree.nodes[node] = Node::Leaf(tree.patches.len() - 1);
                } else {
                    split.push((node, f));
                }
            }
            if split.is_empty() {
                break;
            }
            let faces: Vec<usize> = split.iter().map(|&(_, f)| f).collect();
            let (r, p1) = refine_selected(level, pts, n, &faces, (walk.scheme(), walk.local))?;
            // The children of the k-th refined face follow those of the faces before it.
            pending = Vec::new();
            let mut first_child = 0;
            for (node, f) in split {
                let size = level.face_vertices.count(f);
                let n_gon = size != walk.reg;
                let count = if n_gon { size } else { 4 };
                let first = tree.nodes.len();
                for j in 0..count {
                    tree.nodes.push(Node::Leaf(usize::MAX));
                    pending.push((first + j, first_child + j, None));
                }
                first_child += count;
                tree.nodes[node] = Node::Split { n_gon, first };
            }
            refined = Some((r, p1));
        }
        Ok(tree)
    }

    /// Evaluates `queries` with the hull's vertex data `values` (`w` each, in hull order)
    /// into `rows` (a packed row per query index, as [`sample_into`] fills it; `reg` the
    /// scheme's regular face size). Each patch reached is turned into values once.
    pub(crate) fn evaluate(
        &self,
        reg: usize,
        values: &[f64],
        w: usize,
        queries: Vec<Query>,
        rows: &mut [f64],
    ) {
        debug_assert_eq!(values.len(), self.hull_vertices * w);
        let stride = rows.len() / queries.len().max(1);
        let mut applied: Vec<Option<Patch>> = vec![None; self.patches.len()];
        for mut q in queries {
            let (mut node, mut scale) = (&self.nodes[0], 1.0);
            loop {
                match node {
                    Node::Leaf(i) => {
                        let patch =
                            applied[*i].get_or_insert_with(|| self.patches[*i].applied(values, w));
                        let row = &mut rows[q.index * stride..(q.index + 1) * stride];
                        sample_into(patch, &q, scale, reg, w, row);
                        break;
                    }
                    Node::Split { n_gon, first } => {
                        node = &self.nodes[first + q.enter_child(*n_gon, reg)];
                        scale *= 2.0;
                    }
                }
            }
        }
    }
}
