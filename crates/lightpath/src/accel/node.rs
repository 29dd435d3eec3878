//! The wide BVH node and the robust ray–box slab test, four boxes per SIMD operation.

use crate::math::{Aabb, Ray};
use glam::Vec4;

/// Children per node. Two groups of four: each group is one 4-lane slab test (SSE2). Eight
/// children make the tree about half as deep as four do, so a ray waits on fewer dependent
/// node loads: measured against the 4-wide tree, +33% random rays on the bunny, +17% on a
/// million triangles, +9% samples/s on the environment-map scene (BENCHMARKS.md).
pub(crate) const WIDTH: usize = 8;
/// Groups of four children per node.
const GROUPS: usize = WIDTH / 4;

/// Marks a child reference as a leaf: the low bits index `Bvh::leaves`. Without it, a child
/// reference is the index of an interior node in `Bvh::nodes`.
pub(crate) const LEAF: u32 = 1 << 31;

/// A child reference for an unused slot (its box is empty, so no ray ever reaches it).
pub(crate) const NO_CHILD: u32 = u32::MAX;

/// One node of the wide BVH: the boxes of up to `WIDTH` children in structure-of-arrays
/// form, four to a group so that one SIMD slab test covers a group, and the children's
/// references.
///
/// 256 bytes, aligned to 64-byte cache lines; each group's boxes are 96 contiguous bytes.
/// Unused slots hold an empty box (min +∞, max −∞), which every ray misses, so the slab
/// test needs no occupancy mask.
#[repr(C, align(64))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Node {
    /// `bounds[g][k][i]`: for k = 0, 1, 2 the min x, y, z of child `4g + i`; for k = 3, 4, 5
    /// its max.
    pub bounds: [[[f32; 4]; 6]; GROUPS],
    /// Per child: an interior node index, `LEAF | leaf index`, or `NO_CHILD`.
    pub children: [u32; WIDTH],
}

impl Node {
    /// A node with no children.
    pub const EMPTY: Node = Node {
        bounds: [[
            [f32::INFINITY; 4],
            [f32::INFINITY; 4],
            [f32::INFINITY; 4],
            [f32::NEG_INFINITY; 4],
            [f32::NEG_INFINITY; 4],
            [f32::NEG_INFINITY; 4],
        ]; GROUPS],
        children: [NO_CHILD; WIDTH],
    };

    /// Puts child reference `child` with box `b` into slot `i`.
    pub fn set(&mut self, i: usize, b: Aabb, child: u32) {
        let group = &mut self.bounds[i / 4];
        for axis in 0..3 {
            group[axis][i % 4] = b.min[axis];
            group[axis + 3][i % 4] = b.max[axis];
        }
        self.children[i] = child;
    }

    /// The box of slot `i` (empty for an unused slot).
    #[cfg(test)]
    pub fn child_bounds(&self, i: usize) -> Aabb {
        let (b, l) = (&self.bounds[i / 4], i % 4);
        Aabb { min: [b[0][l], b[1][l], b[2][l]].into(), max: [b[3][l], b[4][l], b[5][l]].into() }
    }
}

/// Asks the cache for the line holding `r`, ahead of its use: a ray's children are known a
/// whole subtree before they are visited, and on a large mesh each node and triangle group
/// is a miss (Embree's single-ray traversal prefetches likewise). A hint only: no effect on
/// results, and none at all off x86.
#[inline(always)]
pub(crate) fn prefetch_line<T>(r: &T) {
    #[cfg(all(any(target_arch = "x86", target_arch = "x86_64"), target_feature = "sse"))]
    safe_arch::prefetch_t0(r);
    #[cfg(not(all(any(target_arch = "x86", target_arch = "x86_64"), target_feature = "sse")))]
    let _ = r;
}

/// [`prefetch_line`] for the four lines of `node`: bytes 0, 64, 128 and 192 of the 64-byte
/// aligned node.
#[inline(always)]
pub(crate) fn prefetch(node: &Node) {
    prefetch_line(&node.bounds[0][0]);
    prefetch_line(&node.bounds[0][4]);
    prefetch_line(&node.bounds[1][2]);
    prefetch_line(&node.children);
}

/// A leaf: `count` primitives at `Bvh::prim_indices[first..first + count]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Leaf {
    pub first: u32,
    pub count: u32,
}

/// Ize 2013, "Robust BVH Ray Traversal" (JCGT 2(2)): with correctly rounded
/// `(bound − o)·inv_d`, scaling the far distance by `1 + 2γ(3)` makes the slab interval
/// conservative, so a box the exact ray touches is never rejected by rounding.
pub(crate) const FAR_SCALE: f32 = 1.0 + 2.0 * (3.0 * (f32::EPSILON * 0.5)) / (1.0 - 3.0 * (f32::EPSILON * 0.5));

/// Per-ray data for the slab test: origin and reciprocal direction splatted across four
/// lanes, and per axis which row of `Node::bounds` the ray meets first.
pub(crate) struct RayBox {
    o: [Vec4; 3],
    inv_d: [Vec4; 3],
    /// `inv_d · FAR_SCALE`: scaling the reciprocal once per ray instead of each far distance
    /// rounds as often (four roundings from the exact distance either way), so `FAR_SCALE`
    /// keeps the test conservative.
    inv_d_far: [Vec4; 3],
    /// Row of the near plane per axis (in each group of `Node::bounds`): the min row, or the
    /// max row for a ray travelling towards −∞ on that axis; the far plane is the other one.
    near: [usize; 3],
    far: [usize; 3],
}

impl RayBox {
    /// Precomputes the reciprocal direction of `ray` and the plane order per axis.
    pub fn new(ray: &Ray) -> RayBox {
        // A zero component gives an infinite reciprocal. Map −0 to +0 first: with +∞, an
        // origin on a slab plane yields NaN (0·∞) only for the `near` bound on the `min` plane
        // or the `far` bound on the `max` plane, both of which `entries` ignores; with −∞ the
        // far bound on the `min` plane would become −∞ and wrongly reject the box.
        let inv = |x: f32| if x == 0.0 { f32::INFINITY } else { 1.0 / x };
        let inv_d = [inv(ray.d.x), inv(ray.d.y), inv(ray.d.z)];
        let neg = inv_d.map(|v| v < 0.0);
        RayBox {
            o: [Vec4::splat(ray.o.x), Vec4::splat(ray.o.y), Vec4::splat(ray.o.z)],
            inv_d: inv_d.map(Vec4::splat),
            inv_d_far: inv_d.map(|v| Vec4::splat(v * FAR_SCALE)),
            near: [0, 1, 2].map(|a| if neg[a] { a + 3 } else { a }),
            far: [0, 1, 2].map(|a| if neg[a] { a } else { a + 3 }),
        }
    }

    /// For the ray's interval `[0, t_max]` against the node's boxes: a bit mask of the boxes
    /// it enters (boundary included, bit `i` for child `i`) and, per child, the entry distance.
    #[inline(always)]
    pub fn entries(&self, n: &Node, t_max: f32) -> (u32, [f32; WIDTH]) {
        let mut mask = 0;
        let mut t_entry = [0.0; WIDTH];
        for (g, rows) in n.bounds.iter().enumerate() {
            let (m, t) = self.entries4(rows, t_max);
            mask |= m << (4 * g);
            t_entry[4 * g..4 * g + 4].copy_from_slice(&t.to_array());
        }
        (mask, t_entry)
    }

    /// [`RayBox::entries`] for one group of four boxes: the mask of the four lanes.
    #[inline(always)]
    fn entries4(&self, rows: &[[f32; 4]; 6], t_max: f32) -> (u32, Vec4) {
        let near = |axis: usize| (Vec4::from_array(rows[self.near[axis]]) - self.o[axis]) * self.inv_d[axis];
        let far = |axis: usize| (Vec4::from_array(rows[self.far[axis]]) - self.o[axis]) * self.inv_d_far[axis];
        // A NaN (0·∞: the ray runs inside the plane of a slab it is parallel to) must leave
        // the interval unchanged: the ray is on the boundary, which counts as inside. max and
        // min with a NaN first operand return the second, both for SSE's maxps/minps (which
        // glam uses) and for f32::max/min (its scalar fallback), so folding each axis into an
        // accumulator that starts from a number skips the NaN lanes at no extra cost.
        let t0 = near(0).max(near(1).max(near(2).max(Vec4::ZERO)));
        // Clamp so that a slab entry at +∞ (an origin outside a slab the ray is parallel to)
        // rejects the box even for an unbounded ray.
        let t1 = far(0).min(far(1).min(far(2).min(Vec4::splat(t_max.min(f32::MAX)))));
        (t0.cmple(t1).bitmask(), t0)
    }
}
