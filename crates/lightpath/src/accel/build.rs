//! Binned SAH construction (Wald 2007, "On fast Construction of SAH-based Bounding Volume
//! Hierarchies", IEEE Symposium on Interactive Ray Tracing).
//!
//! Each node bins its primitives' centroids into `NUM_BINS` equal slots per axis, evaluates
//! the surface area heuristic (MacDonald & Booth 1990) at every bin boundary of all three
//! axes, and takes the cheapest split, or makes a leaf when that is cheaper. The result is a
//! pure function of the input: subtrees are built in parallel with `rayon::join`, but each
//! one depends only on its own slice of primitives, and the binary tree is collapsed into
//! 4-wide nodes serially, so the layout is identical for any thread count.

use super::node::{Leaf, Node4, LEAF};
use crate::math::{Aabb, Vec3};

/// Centroid bins per axis.
const NUM_BINS: usize = 32;
/// Leaves test their primitives in SIMD blocks of this many (`TriangleBvh`'s `Triangle4`).
const BLOCK: usize = 4;
/// Nodes with at most this many primitives (one block) are always leaves.
const MIN_LEAF: usize = BLOCK;
/// Nodes with more primitives than this are always split.
const MAX_LEAF: usize = 16;
/// Below this depth only median splits are made, which halve the primitive count, so a tree
/// over at most 2³² primitives is at most `MAX_SAH_DEPTH + 30` levels deep however skewed
/// the SAH splits above it are. This bounds the traversal stack.
const MAX_SAH_DEPTH: usize = 48;
/// Cost of visiting a node relative to intersecting one block of primitives.
const TRAVERSAL_COST: f64 = 1.0;
/// Subtrees with more primitives than this are built on another rayon task.
const PARALLEL_THRESHOLD: usize = 4096;

/// Upper bound on the depth (number of interior nodes on a root-to-leaf path) of the binary
/// tree, and so of the 4-wide tree collapsed from it.
pub(crate) const MAX_DEPTH: usize = MAX_SAH_DEPTH + 32;

#[derive(Clone, Copy)]
struct BuildPrim {
    bounds: Aabb,
    centroid: Vec3,
    index: u32,
}

enum BuildNode {
    Leaf { bounds: Aabb, first: u32, count: usize },
    Interior { bounds: Aabb, children: Box<(BuildNode, BuildNode)> },
}

/// A chosen SAH split: primitives whose centroid falls in bins `0..=bin` of `axis` go left.
#[derive(Clone, Copy)]
struct Split {
    axis: usize,
    bin: usize,
    lo: f64,
    scale: f64,
    cost: f64,
}

/// Builds the tree: 4-wide nodes in depth-first order (the root first), the leaves, the
/// reordered primitive indices, the depth in 4-wide levels and the bounds of everything. Primitives with empty or non-finite boxes are left out: they cannot be hit,
/// and their boxes would poison the cost function with NaN or infinities.
pub(crate) fn build(prim_bounds: &[Aabb]) -> Built {
    assert!(prim_bounds.len() <= u32::MAX as usize, "too many primitives for a u32 index");
    let mut prims: Vec<BuildPrim> = prim_bounds
        .iter()
        .enumerate()
        .filter(|(_, b)| b.min.is_finite() && b.max.is_finite() && b.min.cmple(b.max).all())
        // Halve before adding so that the centroid of a box near ±f32::MAX cannot overflow.
        .map(|(i, b)| BuildPrim { bounds: *b, centroid: b.min * 0.5 + b.max * 0.5, index: i as u32 })
        .collect();
    if prims.is_empty() {
        return Built {
            nodes: Vec::new(),
            leaves: Vec::new(),
            prim_indices: Vec::new(),
            depth: 0,
            bounds: Aabb::EMPTY,
        };
    }
    let root = build_node(&mut prims, 0, 0);
    let bounds = root.bounds();
    let (mut nodes, mut leaves) = (Vec::new(), Vec::new());
    let depth = collapse(root, &mut nodes, &mut leaves);
    nodes.shrink_to_fit();
    leaves.shrink_to_fit();
    Built { nodes, leaves, prim_indices: prims.iter().map(|p| p.index).collect(), depth, bounds }
}

/// What [`build`] returns.
pub(crate) struct Built {
    pub nodes: Vec<Node4>,
    pub leaves: Vec<Leaf>,
    pub prim_indices: Vec<u32>,
    pub depth: usize,
    pub bounds: Aabb,
}

/// Half the surface area, in f64 so that boxes with coordinates up to f32::MAX do not
/// overflow (the SAH only compares ratios, so the factor 2 does not matter).
fn half_area(b: &Aabb) -> f64 {
    if b.is_empty() {
        return 0.0;
    }
    let e = b.max.as_dvec3() - b.min.as_dvec3();
    e.x * e.y + e.y * e.z + e.z * e.x
}

/// The intersection cost of `n` primitives: they are tested a block at a time, so the SAH
/// counts blocks, not primitives (Embree's SAH block size; Wald et al. 2014). Splitting five
/// primitives into 4 + 1 costs as much as keeping them together, two blocks either way.
fn blocks(n: usize) -> f64 {
    n.div_ceil(BLOCK) as f64
}

/// The bin of centroid coordinate `c`. The same function is used for binning and for
/// partitioning, so the partition matches the counts the split was chosen from.
fn bin_of(c: f32, lo: f64, scale: f64) -> usize {
    (((c as f64 - lo) * scale) as usize).min(NUM_BINS - 1)
}

fn build_node(prims: &mut [BuildPrim], first: u32, depth: usize) -> BuildNode {
    let bounds = prims.iter().fold(Aabb::EMPTY, |b, p| b.union(p.bounds));
    let n = prims.len();
    if n <= MIN_LEAF {
        return BuildNode::Leaf { bounds, first, count: n };
    }
    let centroids = prims.iter().fold(Aabb::EMPTY, |b, p| b.grow(p.centroid));
    let split = if depth < MAX_SAH_DEPTH { best_sah_split(prims, &bounds, &centroids) } else { None };

    let mid = match split {
        Some(s) => {
            // Costs are in units of "half area × primitive intersections"; dividing by the
            // parent's area would only rescale both sides (and fails for zero-area parents).
            if n <= MAX_LEAF && blocks(n) * half_area(&bounds) <= s.cost {
                return BuildNode::Leaf { bounds, first, count: n };
            }
            partition(prims, |p| bin_of(p.centroid[s.axis], s.lo, s.scale) <= s.bin)
        }
        None => {
            // All centroids coincide (or binning cannot separate them): splitting cannot
            // reduce the work per ray, so make a leaf if it is small enough.
            if n <= MAX_LEAF && depth < MAX_SAH_DEPTH {
                return BuildNode::Leaf { bounds, first, count: n };
            }
            // Otherwise split at the median, which bounds leaf size and depth. The total order
            // (centroid, then input index) makes the halves independent of the sort algorithm.
            let axis = centroids.largest_axis();
            let mid = n / 2;
            prims.select_nth_unstable_by(mid, |a, b| {
                a.centroid[axis].total_cmp(&b.centroid[axis]).then(a.index.cmp(&b.index))
            });
            mid
        }
    };
    debug_assert!(mid > 0 && mid < n);

    let (left, right) = prims.split_at_mut(mid);
    let right_first = first + mid as u32;
    let children = if n > PARALLEL_THRESHOLD {
        rayon::join(|| build_node(left, first, depth + 1), || build_node(right, right_first, depth + 1))
    } else {
        (build_node(left, first, depth + 1), build_node(right, right_first, depth + 1))
    };
    BuildNode::Interior { bounds, children: Box::new(children) }
}

/// The cheapest SAH split over all bin boundaries of all three axes, or `None` when no
/// boundary has primitives on both sides (all centroids in one bin on every axis).
fn best_sah_split(prims: &[BuildPrim], bounds: &Aabb, centroids: &Aabb) -> Option<Split> {
    let parent_area = half_area(bounds);
    let mut best: Option<Split> = None;
    for axis in 0..3 {
        let lo = centroids.min[axis] as f64;
        let extent = centroids.max[axis] as f64 - lo;
        if extent <= 0.0 {
            continue;
        }
        let scale = NUM_BINS as f64 / extent;
        let mut counts = [0usize; NUM_BINS];
        let mut boxes = [Aabb::EMPTY; NUM_BINS];
        for p in prims {
            let b = bin_of(p.centroid[axis], lo, scale);
            counts[b] += 1;
            boxes[b] = boxes[b].union(p.bounds);
        }
        // Sweep from the right to get, for each boundary, the area and count of what lies
        // right of it; then sweep from the left evaluating the cost at each boundary.
        let mut right_area = [0.0f64; NUM_BINS];
        let mut right_count = [0usize; NUM_BINS];
        let (mut acc, mut count) = (Aabb::EMPTY, 0);
        for i in (1..NUM_BINS).rev() {
            acc = acc.union(boxes[i]);
            count += counts[i];
            right_area[i] = half_area(&acc);
            right_count[i] = count;
        }
        let (mut acc, mut count) = (Aabb::EMPTY, 0);
        for i in 0..NUM_BINS - 1 {
            acc = acc.union(boxes[i]);
            count += counts[i];
            let rc = right_count[i + 1];
            if count == 0 || rc == 0 {
                continue;
            }
            let cost = TRAVERSAL_COST * parent_area + half_area(&acc) * blocks(count) + right_area[i + 1] * blocks(rc);
            // Strict comparison: ties keep the earlier (axis, bin), deterministically.
            let better = match best {
                Some(b) => cost < b.cost,
                None => true,
            };
            if better {
                best = Some(Split { axis, bin: i, lo, scale, cost });
            }
        }
    }
    best
}

/// Reorders `prims` so that those satisfying `left` come first; returns how many do.
fn partition(prims: &mut [BuildPrim], left: impl Fn(&BuildPrim) -> bool) -> usize {
    let (mut i, mut j) = (0, prims.len());
    while i < j {
        if left(&prims[i]) {
            i += 1;
        } else {
            j -= 1;
            prims.swap(i, j);
        }
    }
    i
}

impl BuildNode {
    fn bounds(&self) -> Aabb {
        match self {
            BuildNode::Leaf { bounds, .. } | BuildNode::Interior { bounds, .. } => *bounds,
        }
    }
}

/// Collapses the binary tree below `node` into 4-wide nodes appended in depth-first order
/// (a node before its children) and returns the number of 4-wide levels. The node's children
/// start as the binary node's two; while there are fewer than four, the interior child with
/// the largest surface area is replaced by its two children: it is the one rays are most
/// likely to enter (the SAH's probability), so opening it saves the most box tests. This is
/// the rule of Embree's wide-BVH builders (Wald et al. 2014, "Embree: A Kernel Framework for
/// Efficient CPU Ray Tracing").
fn collapse(node: BuildNode, nodes: &mut Vec<Node4>, leaves: &mut Vec<Leaf>) -> usize {
    let mut kids = match node {
        BuildNode::Interior { children, .. } => vec![children.0, children.1],
        leaf => vec![leaf],
    };
    while kids.len() < 4 {
        let widest = kids
            .iter()
            .enumerate()
            .filter(|(_, k)| matches!(k, BuildNode::Interior { .. }))
            .max_by(|(_, a), (_, b)| half_area(&a.bounds()).total_cmp(&half_area(&b.bounds())))
            .map(|(i, _)| i);
        let Some(i) = widest else { break };
        let BuildNode::Interior { children, .. } = kids.remove(i) else { unreachable!() };
        kids.insert(i, children.1);
        kids.insert(i, children.0);
    }
    let index = nodes.len();
    nodes.push(Node4::EMPTY);
    let mut depth = 1;
    for (slot, kid) in kids.into_iter().enumerate() {
        let bounds = kid.bounds();
        let child = match kid {
            BuildNode::Leaf { first, count, .. } => {
                debug_assert!(count > 0 && count <= MAX_LEAF);
                leaves.push(Leaf { first, count: count as u32 });
                LEAF | (leaves.len() - 1) as u32
            }
            interior => {
                let child = nodes.len() as u32;
                depth = depth.max(1 + collapse(interior, nodes, leaves));
                child
            }
        };
        nodes[index].set(slot, bounds, child);
    }
    depth
}
