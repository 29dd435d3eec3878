//! The BVH over a scene's triangles, with each leaf's triangles packed four to a SIMD group.

use super::Bvh;
use crate::geometry::triangle::{is_degenerate, RayShear, Triangle4, TriangleHit};
use crate::math::{Aabb, Ray, Vec3};
use rayon::prelude::*;

/// A [`Bvh`] over triangles whose leaves hold their triangles as [`Triangle4`] groups, so a
/// leaf of up to four triangles costs one 4-wide test rather than four scalar ones. Results
/// are exactly those of the scalar watertight test run over the leaf's triangles in order.
#[derive(Clone, Debug, Default)]
pub struct TriangleBvh {
    bvh: Bvh,
    /// The leaves' triangles, each leaf's in consecutive groups, in leaf order.
    groups: Vec<Group>,
}

/// Four triangles and their ids, on three whole cache lines: a group test reads three lines,
/// where a group of 160 bytes at 16-byte alignment straddled four one time in four and its
/// ids, kept apart, cost a line (and for incoherent rays a miss) per hit.
#[repr(C, align(64))]
#[derive(Clone, Copy, Debug)]
struct Group {
    tris: Triangle4,
    /// The id of the triangle in each lane (`u64::MAX` for padding).
    ids: [u64; 4],
}
const _: () = assert!(std::mem::size_of::<Group>() == 192 && std::mem::offset_of!(Group, tris) == 0);

/// A hit found by [`TriangleBvh::closest_hit`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BvhHit {
    /// The triangle's id: its input index, or what [`TriangleBvh::build_with_ids`] gave it.
    pub id: u64,
    /// Its corners, exactly as given to the build.
    pub corners: [Vec3; 3],
    /// Where along the ray it is met, and the barycentrics there.
    pub hit: TriangleHit,
}

/// Groups per leaf are at most 4 (16 triangles), so a leaf's reference in the tree holds its
/// first group shifted by this and its group count less one in the bits below.
const GROUP_COUNT_BITS: u32 = 2;

impl TriangleBvh {
    /// Builds the BVH over `triangles`; a hit of triangle `i` has id `i`. Degenerate
    /// ([`is_degenerate`]) and non-finite triangles are left out: they can never be hit.
    pub fn build(triangles: &[[Vec3; 3]]) -> TriangleBvh {
        TriangleBvh::build_with_ids(triangles, |i| i as u64)
    }

    /// [`TriangleBvh::build`] with triangle `i` reported as `id(i)`: a caller that maps hits
    /// to its own records (a scene's shape and triangle) stores the key in the group's lines,
    /// which the test has loaded, instead of looking it up in an array of its own.
    pub fn build_with_ids(triangles: &[[Vec3; 3]], id: impl Fn(usize) -> u64 + Sync) -> TriangleBvh {
        let bvh = Bvh::build_from(triangles.len(), |i| {
            let [a, b, c] = triangles[i];
            if is_degenerate(a, b, c) {
                Aabb::EMPTY
            } else {
                Aabb::from_points(&[a, b, c])
            }
        });
        let leaf_groups: Vec<u32> = (0..bvh.leaf_count())
            .scan(0, |first, leaf| {
                let n = bvh.leaf_prims(leaf).len().div_ceil(4) as u32;
                assert!((1..=1 << GROUP_COUNT_BITS).contains(&n), "a leaf of {n} groups");
                assert!(*first < 1 << (31 - GROUP_COUNT_BITS), "more than 2³¹ triangles");
                *first += n;
                Some((*first - n) << GROUP_COUNT_BITS | (n - 1))
            })
            .collect();
        // The groups' triangles, listed first so that they are packed by an indexed parallel
        // iterator, which writes straight into the array (a flattening one collects them
        // in pieces and copies those, touching twice the memory).
        let chunks: Vec<&[u32]> = (0..bvh.leaf_count()).flat_map(|leaf| bvh.leaf_prims(leaf).chunks(4)).collect();
        let groups = chunks
            .par_iter()
            .map(|chunk| {
                let mut tris = [[Vec3::ZERO; 3]; 4];
                let mut ids = [u64::MAX; 4];
                for (lane, &p) in chunk.iter().enumerate() {
                    tris[lane] = triangles[p as usize];
                    ids[lane] = id(p as usize);
                }
                Group { tris: Triangle4::new(&tris[..chunk.len()]), ids }
            })
            .collect();
        // Each leaf's reference in the tree names its groups directly.
        let bvh = bvh.relabel_leaves(|leaf| leaf_groups[leaf as usize]);
        TriangleBvh { bvh, groups }
    }

    /// The closest triangle hit along `ray` with `t` in `(0, t_max)`.
    pub fn closest_hit(&self, ray: &Ray, t_max: f32) -> Option<BvhHit> {
        let shear = RayShear::new(ray);
        let mut best = None;
        let mut t_max = t_max;
        self.bvh.traverse(
            ray,
            t_max,
            |leaf| self.prefetch_first_group(leaf),
            |leaf| {
                for g in self.groups_of(leaf) {
                    if let Some((lane, hit)) = shear.intersect4(&self.groups[g].tris, t_max) {
                        t_max = hit.t;
                        best = Some((g, lane, hit));
                    }
                }
                (false, t_max)
            },
        );
        // The triangle's id and corners are read once, from the group's lines the test
        // loaded, rather than from arrays of their own (a miss each on a large mesh).
        best.map(|(g, lane, hit)| {
            let group = &self.groups[g];
            BvhHit { id: group.ids[lane], corners: group.tris.triangle(lane), hit }
        })
    }

    /// True when some triangle blocks `ray` within `(0, t_max)`.
    pub fn any_hit(&self, ray: &Ray, t_max: f32) -> bool {
        let shear = RayShear::new(ray);
        let mut found = false;
        self.bvh.traverse(
            ray,
            t_max,
            |leaf| self.prefetch_first_group(leaf),
            |leaf| {
                found = self.groups_of(leaf).any(|g| shear.intersect4(&self.groups[g].tris, t_max).is_some());
                (found, t_max)
            },
        );
        found
    }

    /// Asks the cache for a leaf's first group, all three lines of it (the ids share the
    /// third). Nearly every leaf holds just one (all but 0.4% on a million triangles), and
    /// hinting every group of a leaf measured no faster.
    #[inline(always)]
    fn prefetch_first_group(&self, label: u32) {
        if let Some(group) = self.groups.get(self.groups_of(label).start) {
            group.tris.line_starts().into_iter().for_each(super::node::prefetch_line);
        }
    }

    /// The groups of a leaf, from its label in the tree.
    fn groups_of(&self, label: u32) -> std::ops::Range<usize> {
        let first = (label >> GROUP_COUNT_BITS) as usize;
        first..first + (label & ((1 << GROUP_COUNT_BITS) - 1)) as usize + 1
    }

    /// Bounds of all triangles that can be hit.
    pub fn bounds(&self) -> Aabb {
        self.bvh.bounds()
    }

    /// Bytes of heap memory held by the tree and the packed triangles.
    pub fn memory_bytes(&self) -> usize {
        self.bvh.memory_bytes() + self.groups.capacity() * std::mem::size_of::<Group>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    /// A hit reports the id the build gave its triangle and the triangle's own corners.
    #[test]
    fn hits_carry_ids_and_corners() {
        let mut rng = Pcg32::new(9, 1);
        let mut point = || Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 10.0;
        let tris: Vec<[Vec3; 3]> = (0..300).map(|_| [point(), point(), point()]).collect();
        let id = |i: usize| (i as u64) << 40 | (7 * i as u64 + 3);
        let (plain, labelled) = (TriangleBvh::build(&tris), TriangleBvh::build_with_ids(&tris, id));
        let mut hits = 0;
        for _ in 0..2000 {
            let (o, target) = (point() - Vec3::splat(5.0), point());
            let ray = Ray::new(o, target - o);
            let (a, b) = (plain.closest_hit(&ray, f32::INFINITY), labelled.closest_hit(&ray, f32::INFINITY));
            assert_eq!(a.is_some(), b.is_some());
            if let (Some(a), Some(b)) = (a, b) {
                hits += 1;
                assert_eq!((b.id, b.corners, b.hit), (id(a.id as usize), tris[a.id as usize], a.hit));
            }
        }
        assert!(hits > 500, "only {hits} hits");
    }
}
