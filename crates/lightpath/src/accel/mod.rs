//! Bounding volume hierarchy over primitives given by their bounding boxes.
//!
//! [`Bvh::build`] makes a binned-SAH tree (see `build.rs`) stored as 32-byte nodes in
//! depth-first order. Traversal ([`Bvh::closest_hit`], [`Bvh::any_hit`]) is iterative with a
//! fixed-size stack, visits the nearer child first, and uses a slab test that is conservative
//! under rounding (Ize 2013) and well defined for direction components of zero. Primitive
//! tests are delegated to a closure, so the BVH knows nothing about triangles.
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

use crate::math::{Aabb, Ray};
use node::{BvhNode, RayBox};

/// Traversal stack capacity; the builder bounds the tree depth below it.
const STACK_SIZE: usize = build::MAX_DEPTH + 1;

/// Relative slack on the distance up to which boxes are visited. The closure computes its
/// `t` differently from the slab test, so a primitive whose computed `t` is just below the
/// current `t_max` can lie in a box whose computed entry distance is just above it (a ray
/// through a vertex shared by primitives in different leaves). Visiting boxes up to
/// `t_max·(1 + 2⁻¹²)` keeps the result identical to a linear scan over all primitives with
/// the same closure, at a negligible cost in extra box visits.
const CULL_SLACK: f32 = 1.0 + 1.0 / 4096.0;

/// A bounding volume hierarchy over primitives identified by their index in the slice of
/// boxes it was built from.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    /// Depth-first: an interior node's first child follows it; leaves reference
    /// `prim_indices[offset..offset + count]`.
    nodes: Vec<BvhNode>,
    /// Primitive indices reordered so that each leaf's are contiguous.
    prim_indices: Vec<u32>,
    /// Maximum number of interior nodes on a root-to-leaf path.
    depth: usize,
}

impl Bvh {
    /// Builds a BVH over primitives with bounds `prim_bounds`; primitive `i` has box
    /// `prim_bounds[i]`. Primitives whose box is empty or has non-finite coordinates are left
    /// out (they are never reported). The tree is deterministic: it does not depend on the
    /// number of threads used to build it.
    pub fn build(prim_bounds: &[Aabb]) -> Bvh {
        let (nodes, prim_indices, depth) = build::build(prim_bounds);
        assert!(depth < STACK_SIZE, "BVH depth {depth} exceeds the traversal stack");
        Bvh { nodes, prim_indices, depth }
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
        self.traverse(ray, t_max, |prims| {
            for &prim in prims {
                if let Some(t) = hit(prim, t_max) {
                    if t > 0.0 && t < t_max {
                        t_max = t;
                        best = Some((prim, t));
                    }
                }
            }
            (false, t_max)
        });
        best
    }

    /// True when some primitive blocks `ray` within `(0, t_max)`: `hit(prim, t_max)` returns
    /// true for a primitive that does. Stops at the first such primitive.
    pub fn any_hit(&self, ray: &Ray, t_max: f32, mut hit: impl FnMut(u32, f32) -> bool) -> bool {
        let mut found = false;
        self.traverse(ray, t_max, |prims| {
            found = prims.iter().any(|&prim| hit(prim, t_max));
            (found, t_max)
        });
        found
    }

    /// Visits the leaves whose boxes the ray enters before `t_max`, nearer child first.
    /// `leaf(prims)` returns whether to stop and the (possibly reduced) `t_max`.
    ///
    /// Both children of an interior node are tested together; the one the ray enters first is
    /// visited next and the other is pushed with its entry distance, so that it is skipped
    /// when popped if a hit found meanwhile lies before it.
    #[inline(always)]
    fn traverse(&self, ray: &Ray, t_max: f32, mut leaf: impl FnMut(&[u32]) -> (bool, f32)) {
        if self.nodes.is_empty() || t_max.is_nan() || t_max <= 0.0 {
            return;
        }
        let rb = RayBox::new(ray);
        let mut t_cull = t_max * CULL_SLACK;
        if rb.entry(&self.nodes[0], t_cull).is_none() {
            return;
        }
        let mut stack = [(0u32, 0f32); STACK_SIZE];
        let mut sp = 0;
        let mut index = 0;
        loop {
            let node = &self.nodes[index];
            if node.is_leaf() {
                let first = node.offset as usize;
                let (stop, t) = leaf(&self.prim_indices[first..first + node.count as usize]);
                if stop {
                    return;
                }
                t_cull = t * CULL_SLACK;
            } else {
                let (a, b) = (index + 1, node.offset as usize);
                match (rb.entry(&self.nodes[a], t_cull), rb.entry(&self.nodes[b], t_cull)) {
                    (Some(ta), Some(tb)) => {
                        let (near, far, t_far) = if ta <= tb { (a, b, tb) } else { (b, a, ta) };
                        stack[sp] = (far as u32, t_far);
                        sp += 1;
                        index = near;
                        continue;
                    }
                    (Some(_), None) => {
                        index = a;
                        continue;
                    }
                    (None, Some(_)) => {
                        index = b;
                        continue;
                    }
                    (None, None) => {}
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
                    index = next as usize;
                    break;
                }
            }
        }
    }

    /// Number of nodes (0 for an empty BVH).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bytes of heap memory held by the nodes and the primitive index array.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<BvhNode>()
            + self.prim_indices.capacity() * std::mem::size_of::<u32>()
    }

    /// Bounds of all (finite, non-empty) primitives; empty for an empty BVH.
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, BvhNode::bounds)
    }

    /// Maximum number of interior nodes on a path from the root to a leaf.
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

    /// Every primitive appears exactly once, leaves are within bounds, and every node's box
    /// contains its children's and its primitives' boxes.
    fn check_invariants(bvh: &Bvh, boxes: &[Aabb]) {
        let mut seen = vec![false; boxes.len()];
        for &p in &bvh.prim_indices {
            assert!(!seen[p as usize], "primitive {p} twice");
            seen[p as usize] = true;
        }
        let contains =
            |outer: &Aabb, inner: &Aabb| outer.min.cmple(inner.min).all() && outer.max.cmpge(inner.max).all();
        for (i, n) in bvh.nodes.iter().enumerate() {
            let b = n.bounds();
            if n.is_leaf() {
                assert!(n.count as usize <= 16);
                for &p in &bvh.prim_indices[n.offset as usize..(n.offset + n.count as u32) as usize] {
                    assert!(contains(&b, &boxes[p as usize]));
                }
            } else {
                assert!(n.offset as usize > i + 1 && (n.offset as usize) < bvh.nodes.len());
                assert!(contains(&b, &bvh.nodes[i + 1].bounds()));
                assert!(contains(&b, &bvh.nodes[n.offset as usize].bounds()));
            }
        }
        assert!(bvh.depth < STACK_SIZE);
    }

    #[test]
    fn node_is_32_bytes() {
        assert_eq!(std::mem::size_of::<BvhNode>(), 32);
        assert_eq!(std::mem::align_of::<BvhNode>(), 4);
        assert_eq!(node::FAR_SCALE, 1.0 + 2.0 * crate::geometry::triangle::gamma(3));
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
            assert!(bvh.memory_bytes() >= bvh.node_count() * 32 + n * 4);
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
            assert!(n.bounds().min.is_finite() && n.bounds().max.is_finite());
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
        assert_eq!(a.prim_indices, b.prim_indices);
        check_invariants(&a, &boxes);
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

    #[test]
    fn slab_test_edge_cases() {
        let n = BvhNode::leaf(Aabb::new(Vec3::ZERO, Vec3::ONE), 0, 1);
        let hit = |o: Vec3, d: Vec3, t: f32| RayBox::new(&Ray::new(o, d)).entry(&n, t).is_some();
        // Origin on each face plane, ray parallel to it (0·∞ cases), both zero signs.
        for s in [0.0f32, -0.0] {
            assert!(hit(Vec3::new(0.0, 0.5, -1.0), Vec3::new(s, s, 1.0), f32::INFINITY));
            assert!(hit(Vec3::new(1.0, 0.5, -1.0), Vec3::new(s, s, 1.0), f32::INFINITY));
            assert!(hit(Vec3::new(0.0, 0.0, -1.0), Vec3::new(s, s, 1.0), f32::INFINITY));
            assert!(hit(Vec3::new(1.0, 1.0, 2.0), Vec3::new(s, s, -1.0), f32::INFINITY));
            // Parallel and outside the slab: miss, even for an unbounded ray.
            assert!(!hit(Vec3::new(-0.1, 0.5, -1.0), Vec3::new(s, s, 1.0), f32::INFINITY));
            assert!(!hit(Vec3::new(1.1, 0.5, -1.0), Vec3::new(s, s, 1.0), f32::INFINITY));
        }
        // Touching a corner, inside, behind, and beyond t_max.
        assert!(hit(Vec3::new(-1.0, -1.0, -1.0), Vec3::ONE, 1.0));
        assert!(hit(Vec3::splat(0.5), Vec3::new(0.3, -0.2, 0.1), 1e-3));
        assert!(!hit(Vec3::splat(2.0), Vec3::ONE, f32::INFINITY));
        assert!(!hit(Vec3::splat(-2.0), Vec3::ONE, 0.9));
        // A zero-extent box hit head-on.
        let flat = BvhNode::leaf(Aabb::new(Vec3::new(0.0, 0.0, 1.0), Vec3::new(1.0, 1.0, 1.0)), 0, 1);
        assert!(RayBox::new(&Ray::new(Vec3::new(0.3, 0.3, 0.0), Vec3::Z)).entry(&flat, 2.0).is_some());
        let point = BvhNode::leaf(Aabb::new(Vec3::splat(0.1), Vec3::splat(0.1)), 0, 1);
        assert!(RayBox::new(&Ray::new(Vec3::ZERO, Vec3::ONE)).entry(&point, 1.0).is_some());
    }
}
