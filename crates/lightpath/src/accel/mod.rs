//! Bounding volume hierarchy over primitives given by their bounding boxes.
//!
//! [`Bvh::build`] makes a binned-SAH binary tree and collapses it into 8-wide nodes of 256
//! bytes in depth-first order (see `build.rs`). Traversal ([`Bvh::closest_hit`],
//! [`Bvh::any_hit`]) is iterative with a fixed-size stack, tests a node's child boxes four at a
//! time in SIMD lanes (glam's `Vec4`: SSE2 on x86-64, NEON on aarch64, a scalar fallback
//! elsewhere), visits them nearest first, and uses a slab test that is conservative under
//! rounding (Ize 2013) and well defined for direction components of zero. Primitive tests are
//! delegated to a closure, so the BVH knows nothing about triangles.
//!
//! ```
//! use lightpath::accel::Bvh;
//! use lightpath::geometry::triangle::RayShear;
//! use lightpath::math::{Aabb, Ray, Vec3};
//!
//! let tris = [[Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)]];
//! let bvh = Bvh::build(&tris.iter().map(|t| Aabb::from_points(t)).collect::<Vec<_>>());
//! let ray = Ray::new(Vec3::new(0.2, 0.2, 1.0), Vec3::new(0.0, 0.0, -1.0));
//! let shear = RayShear::new(&ray);
//! let hit = bvh.closest_hit(&ray, f32::INFINITY, |i, t_max| {
//!     let [p0, p1, p2] = tris[i as usize];
//!     shear.intersect(p0, p1, p2, t_max).map(|h| h.t)
//! });
//! assert_eq!(hit, Some((0, 1.0)));
//! ```

mod build;
mod node;
mod triangles;

pub use triangles::{BvhHit, TriangleBvh};

use crate::math::{Aabb, Ray};
use node::{Leaf, Node, RayBox, LEAF, WIDTH};
use std::cell::Cell;

/// Traversal stack capacity for a tree `depth` levels deep: each level pushes at most
/// `WIDTH - 1` siblings.
const fn stack_size(depth: usize) -> usize {
    (WIDTH - 1) * depth + 1
}

/// Trees up to this depth traverse with a stack on the call stack, zeroed on every traversal
/// (safe Rust has no uninitialised arrays), which for 22 entries costs less than fetching the
/// thread's stack; 3 levels cover a Cornell box (one node).
const SHALLOW_DEPTH: usize = 3;

/// A traversal stack for the deepest possible tree.
type DeepStack = [(u32, f32); stack_size(build::MAX_DEPTH)];

/// A thread's stacks for deeper trees, one per level of a two-level BVH (the top level's and
/// an instance's).
struct DeepStacks {
    /// How many deep traversals the thread is inside.
    nesting: Cell<usize>,
    slots: [Cell<Option<Box<DeepStack>>>; 2],
}

thread_local! {
    /// Each thread's stacks for deeper trees, zeroed once when the thread first needs them
    /// rather than on every traversal (zeroing even a 12-level stack took 2–4% of tracing a
    /// large mesh).
    static DEEP_STACKS: DeepStacks =
        const { DeepStacks { nesting: Cell::new(0), slots: [Cell::new(None), Cell::new(None)] } };
}

/// Relative slack on the distance up to which boxes are visited. The closure computes its
/// `t` differently from the slab test, so a primitive whose computed `t` is just below the
/// current `t_max` can lie in a box whose computed entry distance is just above it (a ray
/// through a vertex shared by primitives in different leaves). Visiting boxes up to
/// `t_max·(1 + 2⁻¹²)` keeps the result identical to a linear scan over all primitives with
/// the same closure, at a negligible cost in extra box visits.
const CULL_SLACK: f32 = 1.0 + 1.0 / 4096.0;

/// A bounding volume hierarchy over primitives identified by their index in the slice of
/// boxes it was built from.
///
/// The tree is wide: a binned-SAH binary tree collapsed so that each node holds up to
/// `WIDTH` children, whose boxes SIMD slab tests check four at a time. A leaf is a run of
/// primitives.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    /// Depth-first, the root first; empty for a BVH over nothing.
    nodes: Vec<Node>,
    leaves: Vec<Leaf>,
    /// Primitive indices reordered so that each leaf's are contiguous.
    prim_indices: Vec<u32>,
    /// Number of wide levels.
    depth: usize,
    bounds: Aabb,
}

impl Bvh {
    /// Builds a BVH over primitives with bounds `prim_bounds`; primitive `i` has box
    /// `prim_bounds[i]`. Primitives whose box is empty or has non-finite coordinates are left
    /// out (they are never reported). The tree is deterministic: it does not depend on the
    /// number of threads used to build it.
    pub fn build(prim_bounds: &[Aabb]) -> Bvh {
        Bvh::build_from(prim_bounds.len(), |i| prim_bounds[i])
    }

    /// [`Bvh::build`] over `count` primitives whose boxes `prim_bounds(i)` gives, for callers
    /// that would otherwise fill an array of boxes only to build from it.
    pub(crate) fn build_from(count: usize, prim_bounds: impl Fn(usize) -> Aabb + Sync) -> Bvh {
        Bvh::build_with(count, prim_bounds, build::LeafPolicy::TRIANGLES)
    }

    /// [`Bvh::build`] with one primitive per leaf, for primitives whose test costs far more
    /// than a box test (the instances of a two-level BVH, each a traversal of its own): the
    /// nodes' SIMD box tests then cull each one, nearest first.
    pub fn build_one_per_leaf(prim_bounds: &[Aabb]) -> Bvh {
        Bvh::build_with(prim_bounds.len(), |i| prim_bounds[i], build::LeafPolicy::SINGLE)
    }

    fn build_with(count: usize, prim_bounds: impl Fn(usize) -> Aabb + Sync, policy: build::LeafPolicy) -> Bvh {
        let b = build::build(count, prim_bounds, policy);
        assert!(b.depth <= build::MAX_DEPTH, "BVH depth {} exceeds the traversal stack", b.depth);
        Bvh { nodes: b.nodes, leaves: b.leaves, prim_indices: b.prim_indices, depth: b.depth, bounds: b.bounds }
    }

    /// The closest primitive hit along `ray` with `t` in `(0, t_max)`, and its `t`.
    ///
    /// `hit(prim, current_t_max)` tests primitive `prim` and returns `Some(t)` with
    /// `0 < t < current_t_max` when it is hit; `current_t_max` shrinks to the closest `t`
    /// found so far, and values outside that range are ignored. Among primitives with equal
    /// `t`, the one tested first wins.
    pub fn closest_hit(
        &self,
        ray: &Ray,
        t_max: f32,
        mut hit: impl FnMut(u32, f32) -> Option<f32>,
    ) -> Option<(u32, f32)> {
        let mut best = None;
        let mut t_max = t_max;
        self.traverse(
            ray,
            t_max,
            |_| {},
            |leaf| {
                for &prim in self.leaf_prims(leaf as usize) {
                    if let Some(t) = hit(prim, t_max) {
                        if t > 0.0 && t < t_max {
                            t_max = t;
                            best = Some((prim, t));
                        }
                    }
                }
                (false, t_max)
            },
        );
        best
    }

    /// True when some primitive blocks `ray` within `(0, t_max)`: `hit(prim, t_max)` returns
    /// true for a primitive that does. Stops at the first such primitive.
    pub fn any_hit(&self, ray: &Ray, t_max: f32, mut hit: impl FnMut(u32, f32) -> bool) -> bool {
        let mut found = false;
        self.traverse(
            ray,
            t_max,
            |_| {},
            |leaf| {
                found = self.leaf_prims(leaf as usize).iter().any(|&prim| hit(prim, t_max));
                (found, t_max)
            },
        );
        found
    }

    /// The tree with each leaf's child reference carrying `label(leaf)` (which must be below
    /// `2³¹ − 1`) instead of its index, and without its leaf and primitive-index arrays:
    /// [`Bvh::traverse`] then reports the labels, so a caller that keeps its own per-leaf data
    /// can encode where it lies in the reference and skip the indirection through `leaves`
    /// (a dependent load per leaf visit, a cache miss for incoherent rays on a large tree).
    /// [`Bvh::closest_hit`], [`Bvh::any_hit`] and [`Bvh::leaf_prims`] no longer apply.
    pub(crate) fn relabel_leaves(mut self, label: impl Fn(u32) -> u32) -> Bvh {
        for node in &mut self.nodes {
            for child in node.children.iter_mut().filter(|c| **c & LEAF != 0 && **c != node::NO_CHILD) {
                let l = label(*child & !LEAF);
                assert!(l < !LEAF, "leaf label {l} out of range");
                *child = LEAF | l;
            }
        }
        self.leaves = Vec::new();
        self.prim_indices = Vec::new();
        self
    }

    /// Number of leaves.
    pub(crate) fn leaf_count(&self) -> usize {
        self.leaves.len()
    }

    /// The primitives of leaf `leaf`.
    pub(crate) fn leaf_prims(&self, leaf: usize) -> &[u32] {
        let Leaf { first, count } = self.leaves[leaf];
        &self.prim_indices[first as usize..(first + count) as usize]
    }

    /// Visits the leaves whose boxes the ray enters before `t_max`, nearer boxes first.
    /// `leaf(index)` tests leaf `index` and returns whether to stop and the (possibly
    /// reduced) `t_max`; `prefetch_leaf(index)` is told of each leaf entered as soon as its
    /// parent is tested, to ask the cache for its data.
    ///
    /// At each node the child boxes are tested together; the nearest child entered is
    /// visited next and the others are pushed with their entry distances, farthest first, so
    /// that each is skipped when popped if a hit found meanwhile lies before it.
    #[inline(always)]
    pub(crate) fn traverse(
        &self,
        ray: &Ray,
        t_max: f32,
        prefetch_leaf: impl Fn(u32),
        leaf: impl FnMut(u32) -> (bool, f32),
    ) {
        if self.nodes.is_empty() || t_max.is_nan() || t_max <= 0.0 {
            return;
        }
        if self.depth <= SHALLOW_DEPTH {
            self.traverse_with_stack(ray, t_max, &mut [(0, 0.0); stack_size(SHALLOW_DEPTH)], prefetch_leaf, leaf)
        } else {
            // Each nesting level (a traversal started from inside `leaf`) has its own; deeper
            // levels than the two make theirs.
            DEEP_STACKS.with(|stacks| {
                let level = stacks.nesting.replace(stacks.nesting.get() + 1);
                let slot = stacks.slots.get(level);
                let mut stack =
                    slot.and_then(Cell::take).unwrap_or_else(|| Box::new([(0, 0.0); stack_size(build::MAX_DEPTH)]));
                self.traverse_with_stack(ray, t_max, &mut stack, prefetch_leaf, leaf);
                if let Some(slot) = slot {
                    slot.set(Some(stack));
                }
                stacks.nesting.set(level);
            });
        }
    }

    /// [`Bvh::traverse`] with a stack of `N ≥ stack_size(self.depth)` entries; its
    /// contents on entry do not matter.
    #[inline(always)]
    fn traverse_with_stack<const N: usize>(
        &self,
        ray: &Ray,
        t_max: f32,
        stack: &mut [(u32, f32); N],
        prefetch_leaf: impl Fn(u32),
        mut leaf: impl FnMut(u32) -> (bool, f32),
    ) {
        let rb = RayBox::new(ray);
        let mut t_cull = t_max * CULL_SLACK;
        let mut sp = 0;
        let mut current = 0u32;
        loop {
            if current & LEAF != 0 {
                let (stop, t) = leaf(current & !LEAF);
                if stop {
                    return;
                }
                t_cull = t * CULL_SLACK;
            } else {
                let node = &self.nodes[current as usize];
                let (mut mask, t_entry) = rb.entries(node, t_cull);
                if mask != 0 {
                    // The entered children, sorted by entry distance (few: insertion sort).
                    let mut order = [(0u32, 0f32); WIDTH];
                    let mut n = 0;
                    while mask != 0 {
                        let i = mask.trailing_zeros() as usize;
                        mask &= mask - 1;
                        let mut j = n;
                        while j > 0 && order[j - 1].1 > t_entry[i] {
                            order[j] = order[j - 1];
                            j -= 1;
                        }
                        let child = node.children[i];
                        if child & LEAF == 0 {
                            node::prefetch(&self.nodes[child as usize]);
                        } else {
                            prefetch_leaf(child & !LEAF);
                        }
                        order[j] = (child, t_entry[i]);
                        n += 1;
                    }
                    for &entry in order[1..n].iter().rev() {
                        stack[sp] = entry;
                        sp += 1;
                    }
                    current = order[0].0;
                    continue;
                }
            }
            // Pop the next subtree that the ray enters before the closest hit so far.
            loop {
                if sp == 0 {
                    return;
                }
                sp -= 1;
                let (next, t_entry) = stack[sp];
                if t_entry <= t_cull {
                    current = next;
                    break;
                }
            }
        }
    }

    /// Number of nodes (0 for an empty BVH).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bytes of heap memory held by the nodes, the leaves and the primitive index array.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>()
            + self.leaves.capacity() * std::mem::size_of::<Leaf>()
            + self.prim_indices.capacity() * std::mem::size_of::<u32>()
    }

    /// Bounds of all (finite, non-empty) primitives; empty for an empty BVH.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Maximum number of wide nodes on a path from the root to a leaf.
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// Number of primitives stored (those with finite, non-empty boxes).
    pub fn prim_count(&self) -> usize {
        self.prim_indices.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;
    use crate::sampler::Pcg32;

    fn random_boxes(n: usize, seed: u64) -> Vec<Aabb> {
        let mut rng = Pcg32::new(seed, 0);
        (0..n)
            .map(|_| {
                let c = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 100.0;
                let e = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
                Aabb::new(c - e, c + e)
            })
            .collect()
    }

    /// Every primitive appears exactly once, every node and leaf is reached exactly once from
    /// the root, children come after their parent, leaves are within bounds, and every slot's
    /// box contains its child node's boxes or its leaf's primitives' boxes.
    fn check_invariants(bvh: &Bvh, boxes: &[Aabb]) {
        let mut seen = vec![false; boxes.len()];
        for &p in &bvh.prim_indices {
            assert!(!seen[p as usize], "primitive {p} twice");
            seen[p as usize] = true;
        }
        let contains =
            |outer: &Aabb, inner: &Aabb| outer.min.cmple(inner.min).all() && outer.max.cmpge(inner.max).all();
        let (mut node_refs, mut leaf_refs) = (vec![0; bvh.nodes.len()], vec![0; bvh.leaves.len()]);
        node_refs[0] = 1;
        let mut prims_in_leaves = 0;
        for (i, n) in bvh.nodes.iter().enumerate() {
            for slot in 0..WIDTH {
                let (b, child) = (n.child_bounds(slot), n.children[slot]);
                if child == node::NO_CHILD {
                    assert!(b.is_empty());
                } else if child & LEAF != 0 {
                    let leaf = bvh.leaves[(child & !LEAF) as usize];
                    leaf_refs[(child & !LEAF) as usize] += 1;
                    assert!(leaf.count >= 1 && leaf.count <= 16);
                    prims_in_leaves += leaf.count as usize;
                    for &p in &bvh.prim_indices[leaf.first as usize..(leaf.first + leaf.count) as usize] {
                        assert!(contains(&b, &boxes[p as usize]));
                    }
                } else {
                    assert!(child as usize > i && (child as usize) < bvh.nodes.len());
                    node_refs[child as usize] += 1;
                    for s in 0..WIDTH {
                        assert!(contains(&b, &bvh.nodes[child as usize].child_bounds(s)));
                    }
                }
            }
        }
        assert!(node_refs.iter().chain(&leaf_refs).all(|&r| r == 1));
        assert_eq!(prims_in_leaves, bvh.prim_indices.len());
        assert!(bvh.depth <= build::MAX_DEPTH);
    }

    #[test]
    fn node_is_32_bytes_per_child_cache_aligned() {
        assert_eq!(std::mem::size_of::<Node>(), 32 * WIDTH);
        assert_eq!(std::mem::align_of::<Node>(), 64);
        assert_eq!(node::FAR_SCALE, 1.0 + 2.0 * crate::geometry::triangle::gamma(3));
    }

    /// Number of leaves below node `index`; asserts that every node with at least `WIDTH`
    /// leaves below it has all its slots in use, which the collapse guarantees (it opens
    /// interior children while it has fewer than `WIDTH`).
    fn leaves_below_full_nodes(bvh: &Bvh, index: usize) -> usize {
        let node = &bvh.nodes[index];
        let used = node.children.iter().filter(|&&c| c != node::NO_CHILD).count();
        let leaves = node
            .children
            .iter()
            .filter(|&&c| c != node::NO_CHILD)
            .map(|&c| if c & LEAF != 0 { 1 } else { leaves_below_full_nodes(bvh, c as usize) })
            .sum();
        assert!(leaves < WIDTH || used == WIDTH, "node {index}: {used} children over {leaves} leaves");
        leaves
    }

    #[test]
    fn wide_nodes_are_full() {
        for n in [5, 100, 5000] {
            let boxes = random_boxes(n, 9);
            let bvh = Bvh::build(&boxes);
            check_invariants(&bvh, &boxes);
            assert_eq!(leaves_below_full_nodes(&bvh, 0), bvh.leaves.len());
        }
    }

    #[test]
    fn empty_and_single() {
        let bvh = Bvh::build(&[]);
        assert_eq!(bvh.node_count(), 0);
        assert!(bvh.bounds().is_empty());
        let ray = Ray::new(Vec3::ZERO, Vec3::X);
        assert_eq!(bvh.closest_hit(&ray, f32::INFINITY, |_, _| Some(1.0)), None);
        assert!(!bvh.any_hit(&ray, f32::INFINITY, |_, _| true));

        let b = Aabb::new(Vec3::splat(1.0), Vec3::splat(2.0));
        let bvh = Bvh::build(&[b]);
        assert_eq!(bvh.node_count(), 1);
        assert_eq!(bvh.bounds(), b);
        let ray = Ray::new(Vec3::ZERO, Vec3::ONE);
        assert_eq!(bvh.closest_hit(&ray, f32::INFINITY, |i, _| Some(1.5 + i as f32)), Some((0, 1.5)));
        assert_eq!(bvh.closest_hit(&ray, 1.0, |_, _| Some(0.5)), Some((0, 0.5)));
        // Hits at or beyond t_max, or non-positive, are ignored.
        assert_eq!(bvh.closest_hit(&ray, 1.0, |_, _| Some(1.0)), None);
        assert_eq!(bvh.closest_hit(&ray, 1.0, |_, _| Some(0.0)), None);
        // The box is entered at t = 1: a ray ending before it never calls the closure.
        assert_eq!(bvh.closest_hit(&ray, 0.9, |_, _| panic!("culled box visited")), None);
        assert!(bvh.any_hit(&ray, 2.0, |_, _| true));
        assert!(!bvh.any_hit(&Ray::new(Vec3::ZERO, -Vec3::ONE), 2.0, |_, _| true));
    }

    #[test]
    fn invariants_on_random_boxes() {
        for n in [2, 3, 5, 17, 100, 5000] {
            let boxes = random_boxes(n, n as u64);
            let bvh = Bvh::build(&boxes);
            assert_eq!(bvh.prim_count(), n);
            check_invariants(&bvh, &boxes);
            assert!(bvh.memory_bytes() >= bvh.node_count() * 128 + n * 4);
        }
    }

    /// One primitive per leaf, however the boxes lie (random, or all identical, where only
    /// median splits separate them), with the tree's invariants.
    #[test]
    fn one_primitive_per_leaf() {
        for boxes in [random_boxes(3000, 12), vec![Aabb::new(Vec3::ZERO, Vec3::ONE); 500]] {
            let bvh = Bvh::build_one_per_leaf(&boxes);
            check_invariants(&bvh, &boxes);
            assert_eq!(bvh.leaf_count(), boxes.len());
            assert!((0..bvh.leaf_count()).all(|l| bvh.leaf_prims(l).len() == 1));
        }
    }

    #[test]
    fn identical_and_zero_extent_boxes() {
        let b = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let boxes = vec![b; 1000];
        let bvh = Bvh::build(&boxes);
        check_invariants(&bvh, &boxes);
        let ray = Ray::new(Vec3::splat(-1.0), Vec3::ONE);
        let mut calls = 0;
        assert!(bvh
            .closest_hit(&ray, f32::INFINITY, |_, _| {
                calls += 1;
                None
            })
            .is_none());
        assert_eq!(calls, 1000);

        // Points (zero-extent boxes), some coincident, on a line and in a plane.
        let mut pts: Vec<Aabb> =
            (0..500).map(|i| Aabb::new(Vec3::new(i as f32, 0.0, 0.0), Vec3::new(i as f32, 0.0, 0.0))).collect();
        pts.extend((0..500).map(|i| {
            Aabb::new(Vec3::new((i % 7) as f32, (i / 7) as f32, 3.0), Vec3::new((i % 7) as f32, (i / 7) as f32, 3.0))
        }));
        pts.extend([Aabb::new(Vec3::ONE, Vec3::ONE); 100]);
        let bvh = Bvh::build(&pts);
        check_invariants(&bvh, &pts);
        // A ray along the x axis lies exactly in the slab planes y = 0 and z = 0 of the
        // line's boxes: all 500 points on it must be offered to the closure.
        let ray = Ray::new(Vec3::new(-1.0, 0.0, 0.0), Vec3::X);
        let mut seen = Vec::new();
        bvh.closest_hit(&ray, f32::INFINITY, |i, _| {
            seen.push(i);
            None
        });
        for i in 0..500 {
            assert!(seen.contains(&i), "point {i} culled");
        }
        // Same with a negative direction, and with -0.0 components.
        let ray = Ray::new(Vec3::new(600.0, 0.0, 0.0), Vec3::new(-1.0, -0.0, -0.0));
        let mut seen = Vec::new();
        bvh.closest_hit(&ray, f32::INFINITY, |i, _| {
            seen.push(i);
            None
        });
        for i in 0..500 {
            assert!(seen.contains(&i), "point {i} culled");
        }
    }

    #[test]
    fn huge_and_invalid_boxes() {
        let m = f32::MAX;
        let mut boxes = vec![
            Aabb::new(Vec3::splat(-m), Vec3::splat(m)),
            Aabb::new(Vec3::splat(m), Vec3::splat(m)),
            Aabb::new(Vec3::splat(-m), Vec3::splat(-m * 0.5)),
        ];
        boxes.extend(random_boxes(200, 3).iter().map(|b| Aabb { min: b.min * 1e30, max: b.max * 1e30 }));
        let invalid = [
            Aabb::EMPTY,
            Aabb { min: Vec3::ZERO, max: Vec3::splat(f32::NAN) },
            Aabb { min: Vec3::ZERO, max: Vec3::new(1.0, f32::INFINITY, 1.0) },
        ];
        boxes.extend(invalid);
        let bvh = Bvh::build(&boxes);
        assert_eq!(bvh.prim_count(), boxes.len() - invalid.len());
        for n in &bvh.nodes {
            for slot in (0..WIDTH).filter(|&s| n.children[s] != node::NO_CHILD) {
                assert!(n.child_bounds(slot).min.is_finite() && n.child_bounds(slot).max.is_finite());
            }
        }
        let ray = Ray::new(Vec3::ZERO, Vec3::ONE);
        let mut seen = Vec::new();
        bvh.closest_hit(&ray, f32::INFINITY, |i, _| {
            seen.push(i);
            None
        });
        assert!(seen.contains(&0) && seen.contains(&1));
        assert!(seen.iter().all(|&i| (i as usize) < boxes.len() - invalid.len()));
    }

    #[test]
    fn deterministic_across_thread_counts() {
        let boxes = random_boxes(60_000, 42);
        let build_with = |threads| {
            rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| Bvh::build(&boxes))
        };
        let a = build_with(1);
        let b = build_with(4);
        assert_eq!(a.nodes, b.nodes);
        assert_eq!(a.leaves, b.leaves);
        assert_eq!(a.prim_indices, b.prim_indices);
        check_invariants(&a, &boxes);
    }

    /// Two triangles of a floor and two of a ceiling fit one block, but a leaf of all four
    /// would span the room: they get a leaf per wall. Four triangles of a compact patch stay
    /// one leaf.
    #[test]
    fn one_block_splits_only_where_boxes_shrink() {
        let s = 10.0;
        let floor = Aabb::new(Vec3::ZERO, Vec3::new(s, 0.0, s));
        let ceiling = Aabb::new(Vec3::new(0.0, s, 0.0), Vec3::splat(s));
        let room = [floor, ceiling, floor, ceiling];
        let bvh = Bvh::build(&room);
        check_invariants(&bvh, &room);
        assert_eq!(bvh.leaf_count(), 2);
        for leaf in 0..2 {
            let prims = bvh.leaf_prims(leaf);
            assert!(prims.iter().all(|&p| room[p as usize] == room[prims[0] as usize]), "leaf {leaf} spans the room");
        }
        let patch: Vec<Aabb> = (0..4)
            .map(|i| {
                let lo = Vec3::new((i % 2) as f32, 0.0, (i / 2) as f32);
                Aabb::new(lo, lo + Vec3::new(1.0, 0.1, 1.0))
            })
            .collect();
        assert_eq!(Bvh::build(&patch).leaf_count(), 1);
    }

    /// A relabelled tree reports each leaf's label where the original reports its index, in
    /// the same order, and drops the leaf arrays.
    #[test]
    fn relabelled_leaves_are_reported_by_label() {
        let boxes = random_boxes(5_000, 6);
        let bvh = Bvh::build(&boxes);
        let label = |leaf: u32| 3 * leaf + 1;
        let relabelled = bvh.clone().relabel_leaves(label);
        assert!(relabelled.leaves.is_empty() && relabelled.prim_indices.is_empty());
        let mut rng = crate::sampler::Pcg32::new(8, 2);
        let mut visited = 0;
        for _ in 0..1000 {
            let o = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 120.0 - 10.0;
            let d = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() - 0.5).normalize();
            let ray = Ray::new(o, d);
            let visits = |tree: &Bvh| {
                let mut seen = Vec::new();
                tree.traverse(
                    &ray,
                    f32::INFINITY,
                    |_| {},
                    |leaf| {
                        seen.push(leaf);
                        (false, f32::INFINITY)
                    },
                );
                seen
            };
            let (original, labels) = (visits(&bvh), visits(&relabelled));
            assert_eq!(labels, original.iter().map(|&l| label(l)).collect::<Vec<_>>());
            visited += original.len();
        }
        assert!(visited > 200, "{visited} leaf visits");
    }

    /// A traversal started from a leaf test of another (which holds the thread's stack) gets
    /// a stack of its own, and so does one started from within that: each finds what it finds
    /// alone, on a tree deeper than `SHALLOW_DEPTH`.
    #[test]
    fn nested_traversals_keep_their_own_stacks() {
        let boxes = random_boxes(60_000, 4);
        let bvh = Bvh::build(&boxes);
        assert!(bvh.depth() > SHALLOW_DEPTH);
        // Each box the ray enters is hit at the distance to its centre.
        let hit = |ray: &Ray, i: u32| {
            let c = boxes[i as usize].center();
            let t = (c - ray.o).dot(ray.d);
            (t > 0.0 && (ray.o + t * ray.d - c).length() < 2.0).then_some(t)
        };
        let outer = Ray::new(Vec3::new(-5.0, 50.0, 50.0), Vec3::new(1.0, 0.1, -0.05).normalize());
        let inner = Ray::new(Vec3::new(50.0, -5.0, 40.0), Vec3::new(0.05, 1.0, 0.2).normalize());
        let alone = |ray: &Ray| bvh.closest_hit(ray, f32::INFINITY, |i, _| hit(ray, i));
        let (outer_alone, inner_alone) = (alone(&outer), alone(&inner));
        assert!(outer_alone.is_some() && inner_alone.is_some());
        let (mut nested, mut third) = (Vec::new(), Vec::new());
        let outer_nested = bvh.closest_hit(&outer, f32::INFINITY, |i, _| {
            // Two levels have stacks kept per thread; a third makes its own.
            nested.push(bvh.closest_hit(&inner, f32::INFINITY, |j, _| {
                third.push(alone(&outer));
                hit(&inner, j)
            }));
            hit(&outer, i)
        });
        assert_eq!(outer_nested, outer_alone);
        assert!(nested.len() > 1 && nested.iter().all(|&r| r == inner_alone));
        assert!(third.len() > 1 && third.iter().all(|&r| r == outer_alone));
    }

    #[test]
    fn depth_is_bounded_for_skewed_input() {
        // Exponentially spaced boxes make SAH peel off one primitive per level.
        let boxes: Vec<Aabb> = (0..3000)
            .map(|i| {
                let x = 1.01f32.powi(i);
                Aabb::new(Vec3::new(x, 0.0, 0.0), Vec3::new(x * 1.001, 1.0, 1.0))
            })
            .collect();
        let bvh = Bvh::build(&boxes);
        check_invariants(&bvh, &boxes);
        assert!(bvh.depth() <= build::MAX_DEPTH);
    }

    /// A node with box `b` in slot `slot` and the other slots unused.
    fn node_with(b: Aabb, slot: usize) -> Node {
        let mut n = Node::EMPTY;
        n.set(slot, b, 0);
        n
    }

    #[test]
    fn slab_test_edge_cases() {
        let unit = Aabb::new(Vec3::ZERO, Vec3::ONE);
        for slot in 0..WIDTH {
            let n = node_with(unit, slot);
            let hit = |o: Vec3, d: Vec3, t: f32| {
                let (mask, _) = RayBox::new(&Ray::new(o, d)).entries(&n, t);
                // Unused slots are never entered.
                assert_eq!(mask & !(1 << slot), 0);
                mask != 0
            };
            // Origin on each face plane, ray parallel to it (0·∞ cases), both zero signs.
            for s in [0.0f32, -0.0] {
                assert!(hit(Vec3::new(0.0, 0.5, -1.0), Vec3::new(s, s, 1.0), f32::INFINITY));
                assert!(hit(Vec3::new(1.0, 0.5, -1.0), Vec3::new(s, s, 1.0), f32::INFINITY));
                assert!(hit(Vec3::new(0.0, 0.0, -1.0), Vec3::new(s, s, 1.0), f32::INFINITY));
                assert!(hit(Vec3::new(1.0, 1.0, 2.0), Vec3::new(s, s, -1.0), f32::INFINITY));
                // Parallel and outside the slab: miss, even for an unbounded ray.
                assert!(!hit(Vec3::new(-0.1, 0.5, -1.0), Vec3::new(s, s, 1.0), f32::INFINITY));
                assert!(!hit(Vec3::new(1.1, 0.5, -1.0), Vec3::new(s, s, 1.0), f32::INFINITY));
                // An unused slot is missed even by a ray with zero direction components.
                assert!(!hit(Vec3::splat(5.0), Vec3::new(s, s, 1.0), f32::INFINITY));
            }
            // Touching a corner, inside, behind, and beyond t_max.
            assert!(hit(Vec3::new(-1.0, -1.0, -1.0), Vec3::ONE, 1.0));
            assert!(hit(Vec3::splat(0.5), Vec3::new(0.3, -0.2, 0.1), 1e-3));
            assert!(!hit(Vec3::splat(2.0), Vec3::ONE, f32::INFINITY));
            assert!(!hit(Vec3::splat(-2.0), Vec3::ONE, 0.9));
        }
        // Entry distances per lane, and the mask of several boxes at once, in both groups.
        let mut n = Node::EMPTY;
        for (i, x) in [3.0f32, 1.0, 2.0, 9.0, 0.5, 1.5].into_iter().enumerate() {
            n.set(i + 2 * (i / 3), Aabb::new(Vec3::new(x, -1.0, -1.0), Vec3::new(x + 0.5, 1.0, 1.0)), i as u32);
        }
        let (mask, t) = RayBox::new(&Ray::new(Vec3::ZERO, Vec3::X)).entries(&n, 2.2);
        assert_eq!(mask, 0b1100_0110);
        assert_eq!((t[1], t[2], t[6], t[7]), (1.0, 2.0, 0.5, 1.5));
        // A zero-extent box hit head-on, and a point.
        let flat = node_with(Aabb::new(Vec3::new(0.0, 0.0, 1.0), Vec3::new(1.0, 1.0, 1.0)), 0);
        assert_eq!(RayBox::new(&Ray::new(Vec3::new(0.3, 0.3, 0.0), Vec3::Z)).entries(&flat, 2.0).0, 1);
        let point = node_with(Aabb::new(Vec3::splat(0.1), Vec3::splat(0.1)), WIDTH - 1);
        assert_eq!(RayBox::new(&Ray::new(Vec3::ZERO, Vec3::ONE)).entries(&point, 1.0).0, 1 << (WIDTH - 1));
    }
}
