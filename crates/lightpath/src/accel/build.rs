//! Binned SAH construction (Wald 2007, "On fast Construction of SAH-based Bounding Volume
//! Hierarchies", IEEE Symposium on Interactive Ray Tracing).
//!
//! Each node bins its primitives' centroids into equal slots per axis (up to `NUM_BINS`),
//! evaluates the surface area heuristic (MacDonald & Booth 1990) at every bin boundary of all
//! three axes, and takes the cheapest split, or makes a leaf when that is cheaper. The result
//! is a pure function of the input: subtrees are built in parallel with `rayon::join`, but
//! each one depends only on its own slice of primitives, and the binary tree is collapsed into
//! wide nodes with every subtree written, in parallel, into its own share of exactly sized
//! arrays, so the layout is identical for any thread count.

use super::node::{Leaf, Node, LEAF, WIDTH};
use crate::math::Aabb;
use glam::{Vec3A, Vec4};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Centroid bins per axis.
const NUM_BINS: usize = 32;
/// How primitives are grouped into leaves.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LeafPolicy {
    /// Leaves test their primitives in blocks of this many.
    block: usize,
    /// Nodes with more primitives than this are always split.
    max: usize,
}

impl LeafPolicy {
    /// Triangles: tested in SIMD blocks of four (`TriangleBvh`'s `Triangle4`), up to 16 to
    /// a leaf where the SAH finds that cheaper than splitting.
    pub const TRIANGLES: LeafPolicy = LeafPolicy { block: 4, max: MAX_LEAF };
    /// One primitive per leaf, for primitives far costlier to test than a box (instances,
    /// each a traversal of its own BVH): the nodes' box tests cull and order every one.
    pub const SINGLE: LeafPolicy = LeafPolicy { block: 1, max: 1 };
}

/// The largest leaf any policy makes.
const MAX_LEAF: usize = 16;
/// Below this depth only median splits are made, which halve the primitive count, so a tree
/// over at most 2³² primitives is at most `MAX_SAH_DEPTH + 30` levels deep however skewed
/// the SAH splits above it are. This bounds the traversal stack.
const MAX_SAH_DEPTH: usize = 48;
/// Cost of a binary split relative to intersecting one block of primitives. The binary tree is
/// collapsed into 8-wide nodes, so a ray pays one wide-node visit (about one block test) for
/// three binary levels: a split costs about a third of a block. The SAH's area ratio models
/// rays from outside a node, but rays that start inside a room enter every box that spans it,
/// and a wall's flat box far less often than the third of the room's area the ratio gives it.
/// Just below a third, two walls that share a block split apart; in the Cornell box the leaf of
/// 16 triangles that spanned the room becomes leaves of one or two walls. (A greedy SAH still
/// keeps an empty box-shaped room in one leaf: no single split lowers its cost.) Measured
/// against 1.0 (BENCHMARKS.md): random rays in the Cornell box +28%, its render 12% fewer
/// instructions; rays on the bunny and on a million triangles 0 to 4% slower, their BVH 8–17%
/// larger and built 5–15% slower.
const TRAVERSAL_COST: f64 = 0.25;
/// Subtrees with more primitives than this are built on another rayon task.
const PARALLEL_THRESHOLD: usize = 4096;

/// Upper bound on the depth (number of interior nodes on a root-to-leaf path) of the binary
/// tree, and so of the wide tree collapsed from it.
pub(crate) const MAX_DEPTH: usize = MAX_SAH_DEPTH + 32;

/// A box in SIMD lanes (glam's `Vec3A`), for the build's inner loops: a union is one min and
/// one max instruction. The primitives are finite (the build drops the others), so no NaN
/// handling is needed.
#[derive(Clone, Copy)]
struct Box3A {
    lo: Vec3A,
    hi: Vec3A,
}

impl Box3A {
    const EMPTY: Box3A = Box3A { lo: Vec3A::splat(f32::INFINITY), hi: Vec3A::splat(f32::NEG_INFINITY) };

    fn union(self, o: Box3A) -> Box3A {
        Box3A { lo: self.lo.min(o.lo), hi: self.hi.max(o.hi) }
    }

    fn grow(self, p: Vec3A) -> Box3A {
        Box3A { lo: self.lo.min(p), hi: self.hi.max(p) }
    }

    fn aabb(&self) -> Aabb {
        Aabb { min: self.lo.into(), max: self.hi.into() }
    }
}

/// A primitive during the build: its box and its input index, in 32 bytes. The passes over a
/// node's primitives are bound by memory traffic at the top of the tree, where a million
/// primitives fill the caches many times over, so the centre is computed where it is needed
/// rather than stored, and the index rides in the fourth lanes of the corners, 16 bits in
/// each as a small whole float (not as raw bits, which would be subnormal floats and slow
/// every SIMD operation on the corners).
#[derive(Clone, Copy)]
struct BuildPrim {
    /// Min corner in x, y, z; the index's upper 16 bits in w.
    lo: Vec4,
    /// Max corner in x, y, z; the index's lower 16 bits in w.
    hi: Vec4,
}

impl BuildPrim {
    fn new(b: Aabb, index: u32) -> BuildPrim {
        BuildPrim { lo: b.min.extend((index >> 16) as f32), hi: b.max.extend((index & 0xFFFF) as f32) }
    }

    fn bounds(&self) -> Box3A {
        Box3A { lo: Vec3A::from_vec4(self.lo), hi: Vec3A::from_vec4(self.hi) }
    }

    /// The centre of the box scaled by ½, which keeps centroid differences finite for boxes
    /// near ±f32::MAX: quartered before adding, so that neither the sum nor a difference of
    /// two such centres can overflow.
    #[inline(always)]
    fn half_centroid(&self) -> Vec3A {
        let b = self.bounds();
        b.lo * 0.25 + b.hi * 0.25
    }

    fn index(&self) -> u32 {
        (self.lo.w as u32) << 16 | self.hi.w as u32
    }
}

/// The box around a set of primitives and the box around their halved centroids: what a node
/// needs before it can bin them.
#[derive(Clone, Copy)]
struct Extent {
    bounds: Box3A,
    centroids: Box3A,
}

impl Extent {
    const EMPTY: Extent = Extent { bounds: Box3A::EMPTY, centroids: Box3A::EMPTY };

    fn add(&mut self, p: &BuildPrim) {
        self.bounds = self.bounds.union(p.bounds());
        self.centroids = self.centroids.grow(p.half_centroid());
    }

    fn of(prims: &[BuildPrim]) -> Extent {
        let mut e = Extent::EMPTY;
        prims.iter().for_each(|p| e.add(p));
        e
    }
}

enum BuildNode {
    Leaf {
        bounds: Aabb,
        first: u32,
        count: usize,
    },
    /// `count` primitives in `leaves` leaves below. `wide_nodes` is set by [`count_wide`] on
    /// the nodes that become a wide node: the number of wide nodes their subtree collapses into.
    Interior {
        bounds: Aabb,
        count: usize,
        leaves: usize,
        wide_nodes: AtomicUsize,
        children: Box<(BuildNode, BuildNode)>,
    },
}

/// The map from a primitive's halved centroid to its bin on each axis: `count` equal bins over
/// the node's centroid bounds. An axis along which the centroids do not spread (or spread
/// too little for an f32 scale) maps everything to bin 0 and is never split.
struct BinMapping {
    origin: Vec3A,
    scale: Vec3A,
    count: usize,
}

impl BinMapping {
    /// Bins for `n` primitives with halved centroids in `centroids`. Small nodes get fewer
    /// bins (4 + n/20, at most `NUM_BINS`: the rule of Embree's binned builder), since the
    /// sweep over the bins, not the binning, dominates their cost.
    fn new(centroids: &Box3A, n: usize) -> BinMapping {
        let count = NUM_BINS.min(4 + n / 20);
        let extent = centroids.hi - centroids.lo;
        let scale = Vec3A::splat(count as f32) / extent;
        let splittable = extent.cmpgt(Vec3A::ZERO) & scale.is_finite_mask();
        BinMapping { origin: centroids.lo, scale: Vec3A::select(splittable, scale, Vec3A::ZERO), count }
    }

    fn splittable(&self, axis: usize) -> bool {
        self.scale[axis] > 0.0
    }

    /// The bin of `half_centroid` on each axis, as floats in `[0, count)` to be truncated.
    /// Binning and partitioning both go through it, so the partition matches the counts the
    /// split was chosen from.
    #[inline(always)]
    fn scaled(&self, half_centroid: Vec3A) -> Vec3A {
        ((half_centroid - self.origin) * self.scale).min(Vec3A::splat((self.count - 1) as f32))
    }

    /// The bin of `half_centroid` on each axis (`i32` casts: x86 has no direct f32-to-u64 one).
    #[inline(always)]
    fn bins(&self, half_centroid: Vec3A) -> [usize; 3] {
        let f = self.scaled(half_centroid);
        [f.x as i32 as usize, f.y as i32 as usize, f.z as i32 as usize]
    }

    /// The bin of `half_centroid` on `axis`.
    #[inline(always)]
    fn bin(&self, half_centroid: Vec3A, axis: usize) -> usize {
        self.scaled(half_centroid)[axis] as i32 as usize
    }
}

/// Per axis and bin (up to `N` bins): the union of the boxes and the number of primitives whose
/// centroids fall in it. `N` is a capacity: small nodes use few bins, and filling a table sized
/// for the most would cost them more than the binning.
#[derive(Clone, Copy)]
struct Bins<const N: usize> {
    boxes: [[Box3A; N]; 3],
    counts: [[u32; N]; 3],
}

impl<const N: usize> Bins<N> {
    const EMPTY: Self = Bins { boxes: [[Box3A::EMPTY; N]; 3], counts: [[0; N]; 3] };

    fn add(&mut self, p: &BuildPrim, bins: [usize; 3]) {
        for (axis, b) in bins.into_iter().enumerate() {
            self.boxes[axis][b] = self.boxes[axis][b].union(p.bounds());
            self.counts[axis][b] += 1;
        }
    }

    /// Bins all of `prims` (`map.count <= N`), on all three axes in one pass. Consecutive
    /// primitives of a mesh tend to fall in the same bin, which chains each update to the last
    /// through memory; alternating between two sets of bins halves the length of those chains.
    fn of(prims: &[BuildPrim], map: &BinMapping) -> Self {
        if prims.len() < 32 {
            // Chains this short cost less than filling and merging a second set of bins.
            let mut a = Self::EMPTY;
            for p in prims {
                a.add(p, map.bins(p.half_centroid()));
            }
            return a;
        }
        let (mut a, mut b) = (Self::EMPTY, Self::EMPTY);
        let mut pairs = prims.chunks_exact(2);
        for pair in &mut pairs {
            a.add(&pair[0], map.bins(pair[0].half_centroid()));
            b.add(&pair[1], map.bins(pair[1].half_centroid()));
        }
        for p in pairs.remainder() {
            a.add(p, map.bins(p.half_centroid()));
        }
        for axis in 0..3 {
            for i in 0..map.count {
                a.boxes[axis][i] = a.boxes[axis][i].union(b.boxes[axis][i]);
                a.counts[axis][i] += b.counts[axis][i];
            }
        }
        a
    }
}

/// A chosen SAH split: primitives whose centroid falls in bins `0..=bin` of `axis` go left.
#[derive(Clone, Copy)]
struct Split {
    axis: usize,
    bin: usize,
    cost: f64,
}

/// Builds the tree: wide nodes in depth-first order (the root first), the leaves, the
/// reordered primitive indices, the depth in wide levels and the bounds of everything.
/// Primitives with empty or non-finite boxes are left out: they cannot be hit, and their
/// boxes would poison the cost function with NaN or infinities.
pub(crate) fn build(count: usize, prim_bounds: impl Fn(usize) -> Aabb + Sync, policy: LeafPolicy) -> Built {
    assert!(count <= u32::MAX as usize, "too many primitives for a u32 index");
    let usable = |b: &Box3A| b.lo.is_finite() && b.hi.is_finite() && b.lo.cmple(b.hi).all();
    let some_unusable = AtomicBool::new(false);
    // In parallel and indexed, so each record is written in place (its page faults alone took
    // a tenth of a two-thread build), straight from the boxes (an array of them first would
    // be as many pages again); the unusable ones, if any, are dropped after.
    let mut prims: Vec<BuildPrim> = (0..count)
        .into_par_iter()
        .map(|i| {
            let p = BuildPrim::new(prim_bounds(i), i as u32);
            if !usable(&p.bounds()) {
                some_unusable.store(true, Ordering::Relaxed);
            }
            p
        })
        .collect();
    if some_unusable.into_inner() {
        prims.retain(|p| usable(&p.bounds()));
    }
    if prims.is_empty() {
        return Built {
            nodes: Vec::new(),
            leaves: Vec::new(),
            prim_indices: Vec::new(),
            depth: 0,
            bounds: Aabb::EMPTY,
        };
    }
    let extent = Extent::of(&prims);
    let root = build_node(&mut prims, extent, 0, 0, policy);
    let bounds = root.bounds();
    // Sized exactly, so that no array is grown: `Node` is cache-line aligned, and the system
    // allocator reallocates such blocks by copying them.
    let node_count = count_wide(&root);
    let mut nodes = Vec::with_capacity(node_count);
    (0..node_count).into_par_iter().map(|_| Node::EMPTY).collect_into_vec(&mut nodes);
    let mut leaves = vec![Leaf { first: 0, count: 0 }; root.leaves()];
    let depth = collapse(&root, &mut nodes, 0, &mut leaves, 0);
    Built { nodes, leaves, prim_indices: prims.par_iter().map(BuildPrim::index).collect(), depth, bounds }
}

/// What [`build`] returns.
pub(crate) struct Built {
    pub nodes: Vec<Node>,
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

/// [`half_area`] of a build box.
fn half_area3a(b: &Box3A) -> f64 {
    half_area(&b.aabb())
}

/// The intersection cost of `n` primitives tested `block` at a time: the SAH counts blocks,
/// not primitives (Embree's SAH block size; Wald et al. 2014). Splitting five primitives
/// into 4 + 1 costs as much as keeping them together, two blocks of four either way.
fn blocks(n: usize, block: usize) -> f64 {
    n.div_ceil(block) as f64
}

/// The subtree over `prims`, whose extent is `extent` (computed by the parent's partition, which
/// saves each node a pass over its primitives).
fn build_node(prims: &mut [BuildPrim], extent: Extent, first: u32, depth: usize, policy: LeafPolicy) -> BuildNode {
    let Extent { bounds, centroids } = extent;
    let n = prims.len();
    let leaf = BuildNode::Leaf { bounds: bounds.aabb(), first, count: n };
    if n <= policy.block {
        // One block's SIMD test costs the same for its primitives together, but apart they
        // may sit in boxes that rays enter far less often (the walls of a room).
        let split = if depth < MAX_SAH_DEPTH { small_split(prims, &bounds) } else { None };
        return match split {
            Some(halves) => split_node(prims, halves, first, depth, policy, bounds),
            None => leaf,
        };
    }
    let map = BinMapping::new(&centroids, n);
    let split = if depth < MAX_SAH_DEPTH { best_sah_split(prims, &bounds, &map, policy.block) } else { None };

    let halves = match split {
        Some(s) => {
            // Costs are in units of "half area × primitive intersections"; dividing by the
            // parent's area would only rescale both sides (and fails for zero-area parents).
            if n <= policy.max && blocks(n, policy.block) * half_area3a(&bounds) <= s.cost {
                return leaf;
            }
            partition(prims, |p| map.bin(p.half_centroid(), s.axis) <= s.bin)
        }
        None => {
            // All centroids coincide (or binning cannot separate them): splitting cannot
            // reduce the work per ray, so make a leaf if it is small enough.
            if n <= policy.max && depth < MAX_SAH_DEPTH {
                return leaf;
            }
            // Otherwise split at the median, which bounds leaf size and depth. The total order
            // (centroid, then input index) makes the halves independent of the sort algorithm.
            let axis = centroids.aabb().largest_axis();
            let mid = n / 2;
            prims.select_nth_unstable_by(mid, |a, b| {
                a.half_centroid()[axis].total_cmp(&b.half_centroid()[axis]).then(a.index().cmp(&b.index()))
            });
            Halves { mid, extents: [Extent::of(&prims[..mid]), Extent::of(&prims[mid..])] }
        }
    };
    split_node(prims, halves, first, depth, policy, bounds)
}

/// The interior node over `prims` split into `halves`, building both.
fn split_node(
    prims: &mut [BuildPrim],
    halves: Halves,
    first: u32,
    depth: usize,
    policy: LeafPolicy,
    bounds: Box3A,
) -> BuildNode {
    let Halves { mid, extents: [le, re] } = halves;
    debug_assert!(mid > 0 && mid < prims.len());
    let n = prims.len();
    let (left, right) = prims.split_at_mut(mid);
    let right_first = first + mid as u32;
    let children = if n > PARALLEL_THRESHOLD {
        rayon::join(
            || build_node(left, le, first, depth + 1, policy),
            || build_node(right, re, right_first, depth + 1, policy),
        )
    } else {
        (build_node(left, le, first, depth + 1, policy), build_node(right, re, right_first, depth + 1, policy))
    };
    let leaves = children.0.leaves() + children.1.leaves();
    BuildNode::Interior {
        bounds: bounds.aabb(),
        count: n,
        leaves,
        wide_nodes: AtomicUsize::new(0),
        children: Box::new(children),
    }
}

/// For a node of at most one block (too few primitives to bin, at most eight): the
/// cheapest split into two parts, over every partition, if it is cheaper than the leaf: the
/// halves of `prims` once it is reordered to put the first part first. Both
/// parts and the leaf cost one block test each, so only their areas decide.
fn small_split(prims: &mut [BuildPrim], bounds: &Box3A) -> Option<Halves> {
    let n = prims.len();
    debug_assert!((1..=8).contains(&n));
    // The leaf's cost, in the units of `sah_split_with`.
    let leaf_cost = half_area3a(bounds);
    let mut best: Option<(f64, u32)> = None;
    // Bit i of `second` puts primitive i in the second part; the first primitive is always
    // in the first, so each partition is tried once.
    for second in (1..1u32 << (n - 1)).map(|m| m << 1) {
        let (a, b) = prims.iter().enumerate().fold((Box3A::EMPTY, Box3A::EMPTY), |(a, b), (i, p)| {
            if second >> i & 1 == 1 {
                (a, b.union(p.bounds()))
            } else {
                (a.union(p.bounds()), b)
            }
        });
        let cost = TRAVERSAL_COST * leaf_cost + half_area3a(&a) + half_area3a(&b);
        // Strict comparisons: the leaf wins ties, and the earlier partition among splits.
        if cost < best.map_or(leaf_cost, |b| b.0) {
            best = Some((cost, second));
        }
    }
    let (_, second) = best?;
    // The input indices of the second part, which `partition` moves behind the first.
    let mut moved = [u32::MAX; 8];
    for (i, p) in prims.iter().enumerate().filter(|&(i, _)| second >> i & 1 == 1) {
        moved[i] = p.index();
    }
    Some(partition(prims, |p| !moved[..n].contains(&p.index())))
}

/// The cheapest SAH split over all bin boundaries of all three axes, or `None` when no
/// boundary has primitives on both sides (all centroids in one bin on every axis).
fn best_sah_split(prims: &[BuildPrim], bounds: &Box3A, map: &BinMapping, block: usize) -> Option<Split> {
    match map.count {
        0..=8 => sah_split_with::<8>(prims, bounds, map, block),
        9..=16 => sah_split_with::<16>(prims, bounds, map, block),
        _ => sah_split_with::<NUM_BINS>(prims, bounds, map, block),
    }
}

/// [`best_sah_split`] with room for `N >= map.count` bins.
fn sah_split_with<const N: usize>(
    prims: &[BuildPrim],
    bounds: &Box3A,
    map: &BinMapping,
    block: usize,
) -> Option<Split> {
    let parent_area = half_area3a(bounds);
    let bins = Bins::<N>::of(prims, map);
    let nb = map.count;
    let mut best: Option<Split> = None;
    for axis in (0..3).filter(|&a| map.splittable(a)) {
        let (boxes, counts) = (&bins.boxes[axis], &bins.counts[axis]);
        // Sweep from the right to get, for each boundary, the area and count of what lies
        // right of it; then sweep from the left evaluating the cost at each boundary.
        let mut right_area = [0.0f64; N];
        let mut right_count = [0usize; N];
        let (mut acc, mut count) = (Box3A::EMPTY, 0);
        for i in (1..nb).rev() {
            acc = acc.union(boxes[i]);
            count += counts[i] as usize;
            right_area[i] = half_area3a(&acc);
            right_count[i] = count;
        }
        let (mut acc, mut count) = (Box3A::EMPTY, 0);
        for i in 0..nb - 1 {
            acc = acc.union(boxes[i]);
            count += counts[i] as usize;
            let rc = right_count[i + 1];
            if count == 0 || rc == 0 {
                continue;
            }
            let cost = TRAVERSAL_COST * parent_area
                + half_area3a(&acc) * blocks(count, block)
                + right_area[i + 1] * blocks(rc, block);
            // Strict comparison: ties keep the earlier (axis, bin), deterministically.
            let better = match best {
                Some(b) => cost < b.cost,
                None => true,
            };
            if better {
                best = Some(Split { axis, bin: i, cost });
            }
        }
    }
    best
}

/// A node's primitives split in two: the first `mid` form one half, the rest the other, with
/// the halves' extents.
struct Halves {
    mid: usize,
    extents: [Extent; 2],
}

/// Reorders `prims` so that those satisfying `left` come first, and measures both halves on
/// the way: each primitive is classified once, where it lands.
fn partition(prims: &mut [BuildPrim], left: impl Fn(&BuildPrim) -> bool) -> Halves {
    let (mut i, mut j) = (0, prims.len());
    let (mut le, mut re) = (Extent::EMPTY, Extent::EMPTY);
    while i < j {
        if left(&prims[i]) {
            le.add(&prims[i]);
            i += 1;
        } else {
            j -= 1;
            prims.swap(i, j);
            re.add(&prims[j]);
        }
    }
    Halves { mid: i, extents: [le, re] }
}

impl BuildNode {
    fn bounds(&self) -> Aabb {
        match self {
            BuildNode::Leaf { bounds, .. } | BuildNode::Interior { bounds, .. } => *bounds,
        }
    }

    fn leaves(&self) -> usize {
        match self {
            BuildNode::Leaf { .. } => 1,
            BuildNode::Interior { leaves, .. } => *leaves,
        }
    }

    /// An interior node with more than `PARALLEL_THRESHOLD` primitives below: worth a task of
    /// its own when collapsing.
    fn is_large(&self) -> bool {
        matches!(self, BuildNode::Interior { count, .. } if *count > PARALLEL_THRESHOLD)
    }
}

/// The children of the wide node made from binary node `node`. They start as the binary node's
/// two; while there are fewer than `WIDTH`, the interior child with the largest surface area
/// is replaced by its two children: it is the one rays are most likely to enter (the SAH's
/// probability), so opening it saves the most box tests. This is the rule of Embree's
/// wide-BVH builders (Wald et al. 2014, "Embree: A Kernel Framework for Efficient CPU Ray
/// Tracing").
fn widen(node: &BuildNode) -> Vec<&BuildNode> {
    // Each child's half area, computed once, or −1 for a leaf, which cannot be opened.
    let area = |k: &BuildNode| match k {
        BuildNode::Interior { bounds, .. } => half_area(bounds),
        BuildNode::Leaf { .. } => -1.0,
    };
    let mut kids = Vec::with_capacity(WIDTH);
    match node {
        BuildNode::Interior { children, .. } => kids.extend([&children.0, &children.1]),
        leaf => kids.push(leaf),
    }
    let mut areas = [0.0; WIDTH];
    for (a, k) in areas.iter_mut().zip(&kids) {
        *a = area(k);
    }
    while kids.len() < WIDTH {
        // The last of the largest interior children: ties go to the later slot.
        let widest =
            (0..kids.len()).filter(|&i| areas[i] >= 0.0).reduce(|w, i| if areas[i] >= areas[w] { i } else { w });
        let Some(i) = widest else { break };
        let BuildNode::Interior { children, .. } = kids[i] else { unreachable!() };
        kids[i] = &children.0;
        kids.insert(i + 1, &children.1);
        areas.copy_within(i + 1..kids.len() - 1, i + 2);
        (areas[i], areas[i + 1]) = (area(&children.0), area(&children.1));
    }
    kids
}

/// The number of wide nodes the binary tree below `node` collapses into. Records each interior
/// child's own count in its `wide_nodes` on the way, so that [`collapse`] can give every
/// subtree its share of the node array before building any of them.
fn count_wide(node: &BuildNode) -> usize {
    let kids = widen(node);
    let count = |k: &&BuildNode| match k {
        BuildNode::Interior { wide_nodes, .. } => {
            let n = count_wide(k);
            wide_nodes.store(n, Ordering::Relaxed);
            n
        }
        BuildNode::Leaf { .. } => 0,
    };
    1 + if kids.iter().filter(|k| k.is_large()).count() > 1 {
        kids.par_iter().map(count).sum::<usize>()
    } else {
        kids.iter().map(count).sum()
    }
}

/// Writes the wide tree of binary node `node` into `nodes`, exactly its [`count_wide`] nodes in
/// depth-first order (a node before its children), and its leaves into `leaves`, in the order
/// the nodes reference them; `base` and `leaf_base` are the indices of `nodes[0]` and
/// `leaves[0]` in the whole tree. Returns the number of wide levels.
///
/// Each interior child's subtree gets the slices its counts call for, so children with more
/// than `PARALLEL_THRESHOLD` primitives below are collapsed on rayon tasks of their own, and
/// the arrays are the same for any thread count.
fn collapse(node: &BuildNode, nodes: &mut [Node], base: u32, leaves: &mut [Leaf], leaf_base: u32) -> usize {
    let (this, mut rest) = nodes.split_first_mut().expect("room for the node");
    let mut rest_leaves = leaves;
    let (mut next, mut next_leaf) = (base + 1, leaf_base);
    // The interior children's subtrees, with their shares of the arrays.
    let mut subtrees = Vec::new();
    for (slot, kid) in widen(node).into_iter().enumerate() {
        match kid {
            BuildNode::Leaf { bounds, first, count } => {
                debug_assert!(*count > 0 && *count <= MAX_LEAF);
                let (leaf, r) = std::mem::take(&mut rest_leaves).split_first_mut().expect("room for the leaf");
                *leaf = Leaf { first: *first, count: *count as u32 };
                this.set(slot, *bounds, LEAF | next_leaf);
                (rest_leaves, next_leaf) = (r, next_leaf + 1);
            }
            BuildNode::Interior { bounds, leaves: n_leaves, wide_nodes, .. } => {
                let n = wide_nodes.load(Ordering::Relaxed);
                let (sub, r) = std::mem::take(&mut rest).split_at_mut(n);
                let (sub_leaves, rl) = std::mem::take(&mut rest_leaves).split_at_mut(*n_leaves);
                this.set(slot, *bounds, next);
                subtrees.push((kid, sub, next, sub_leaves, next_leaf));
                (rest, next) = (r, next + n as u32);
                (rest_leaves, next_leaf) = (rl, next_leaf + *n_leaves as u32);
            }
        }
    }
    debug_assert!(rest.is_empty() && rest_leaves.is_empty());
    let build = |(kid, sub, base, sub_leaves, leaf_base): (&BuildNode, &mut [Node], u32, &mut [Leaf], u32)| {
        collapse(kid, sub, base, sub_leaves, leaf_base)
    };
    let depth = if subtrees.iter().filter(|s| s.0.is_large()).count() > 1 {
        subtrees.into_par_iter().map(build).max()
    } else {
        subtrees.into_iter().map(build).max()
    };
    1 + depth.unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// The index survives its split into the corners' fourth lanes, over the whole u32 range,
    /// and the corners and centre are those of the box.
    #[test]
    fn build_prim_keeps_box_and_index() {
        let b = Aabb::new(Vec3::new(-1.0, 2.0, -3.5), Vec3::new(4.0, 2.5, 8.0));
        for index in [0, 1, 0xFFFF, 0x1_0000, 0x1234_5678, u32::MAX - 1, u32::MAX] {
            let p = BuildPrim::new(b, index);
            assert_eq!(p.index(), index);
            assert_eq!(p.bounds().aabb(), b);
            assert_eq!(Vec3::from(p.half_centroid()), b.min * 0.25 + b.max * 0.25);
        }
        assert_eq!(std::mem::size_of::<BuildPrim>(), 32);
    }
}
