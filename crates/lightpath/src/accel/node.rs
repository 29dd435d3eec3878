//! The flattened BVH node and the robust ray–box slab test.

use crate::math::{Aabb, Ray};
use glam::{BVec3A, Vec3A};

/// One BVH node, 32 bytes so that two share a 64-byte cache line.
///
/// Nodes are stored in depth-first order: an interior node's first child immediately follows
/// it, so descending to the first child touches the next bytes in memory, and only the second
/// child needs an index.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BvhNode {
    /// Lower corner of the node's bounds.
    pub min: [f32; 3],
    /// Upper corner of the node's bounds.
    pub max: [f32; 3],
    /// Leaf: index of the first primitive in `Bvh::prim_indices`. Interior: index of the
    /// second child (the first child is the next node).
    pub offset: u32,
    /// Leaf: number of primitives (at least 1). Interior: 0.
    pub count: u16,
    /// Interior: the split axis (0, 1 or 2), used to order traversal.
    pub axis: u16,
}

impl BvhNode {
    /// A leaf over `count` primitives starting at `first`.
    pub fn leaf(bounds: Aabb, first: u32, count: u16) -> BvhNode {
        debug_assert!(count > 0);
        BvhNode { min: bounds.min.into(), max: bounds.max.into(), offset: first, count, axis: 0 }
    }
    /// An interior node whose second child is node `second`.
    pub fn interior(bounds: Aabb, second: u32, axis: u16) -> BvhNode {
        BvhNode { min: bounds.min.into(), max: bounds.max.into(), offset: second, count: 0, axis }
    }
    /// True for leaves.
    pub fn is_leaf(&self) -> bool {
        self.count > 0
    }
    /// The node's bounds.
    pub fn bounds(&self) -> Aabb {
        Aabb { min: self.min.into(), max: self.max.into() }
    }
}

/// Per-ray data for the slab test: origin, reciprocal direction and direction signs.
pub(crate) struct RayBox {
    o: Vec3A,
    inv_d: Vec3A,
    /// Per axis: the ray travels towards −∞, so it meets `max` before `min`.
    neg: BVec3A,
}

/// Ize 2013, "Robust BVH Ray Traversal" (JCGT 2(2)): with correctly rounded
/// `(bound − o)·inv_d`, scaling the far distance by `1 + 2γ(3)` makes the slab interval
/// conservative, so a box the exact ray touches is never rejected by rounding.
pub(crate) const FAR_SCALE: f32 = 1.0 + 2.0 * (3.0 * (f32::EPSILON * 0.5)) / (1.0 - 3.0 * (f32::EPSILON * 0.5));

impl RayBox {
    /// Precomputes the reciprocal direction of `ray`.
    pub fn new(ray: &Ray) -> RayBox {
        // A zero component gives an infinite reciprocal. Map −0 to +0 first: with +∞, an
        // origin on a slab plane yields NaN (0·∞) only for the `near` bound on the `min` plane
        // or the `far` bound on the `max` plane, both of which `entry` ignores; with −∞ the far
        // bound on the `min` plane would become −∞ and wrongly reject the box.
        let inv = |x: f32| if x == 0.0 { f32::INFINITY } else { 1.0 / x };
        let inv_d = Vec3A::new(inv(ray.d.x), inv(ray.d.y), inv(ray.d.z));
        RayBox { o: ray.o.into(), inv_d, neg: inv_d.cmplt(Vec3A::ZERO) }
    }

    /// The distance at which the ray's interval `[0, t_max]` enters the node's box, or `None`
    /// when it misses it (boundary included). The three slabs are tested at once in SIMD lanes.
    #[inline(always)]
    pub fn entry(&self, n: &BvhNode, t_max: f32) -> Option<f32> {
        let (min, max) = (Vec3A::from_array(n.min), Vec3A::from_array(n.max));
        let near = (Vec3A::select(self.neg, max, min) - self.o) * self.inv_d;
        let far = (Vec3A::select(self.neg, min, max) - self.o) * self.inv_d * FAR_SCALE;
        // A NaN (0·∞: the ray runs inside the plane of a slab it is parallel to) must leave
        // the interval unchanged: the ray is on the boundary, which counts as inside. max/min
        // with a NaN first operand return the second, both for f32::max and for SSE's maxps,
        // so these map NaN lanes to ∓∞ and leave the others as they are.
        let near = near.max(Vec3A::NEG_INFINITY);
        let far = far.min(Vec3A::INFINITY);
        let t0 = near.max_element().max(0.0);
        // Clamp so that a slab entry at +∞ (an origin outside a slab the ray is parallel to)
        // rejects the box even for an unbounded ray.
        let t1 = far.min_element().min(t_max.min(f32::MAX));
        (t0 <= t1).then_some(t0)
    }
}
