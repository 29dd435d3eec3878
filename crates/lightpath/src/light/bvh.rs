//! Many-light sampling: a BVH over the emitters, each node bounding its lights' positions,
//! power and emission directions, walked from the root by choosing a child in proportion to an
//! estimate of the light it sends to the shading point (A. Conty Estevez and C. Kulla 2018,
//! "Importance Sampling of Many Lights with Adaptive Tree Splitting", HPG; pbrt-v4's
//! `BVHLightSampler`, without the splitting). The tree is built binary, by their
//! surface-area-orientation cost, and collapsed to four children a node, whose importance is
//! evaluated in SIMD lanes at once: a descent is half as deep and one evaluation a level.
//!
//! The lights are *units*: each triangle of an area light is one (so that the part of a large
//! emissive mesh near the shading point is sampled more often than the rest), every other
//! light is one. Lights at infinity (environments, directional lights) have no position to
//! bound: they are picked with probability `n / (n + 1)` for `n` of them, uniformly among
//! themselves, and the tree takes the rest, as in pbrt-v4.
//!
//! A unit's probability is the product of its ancestors' child choices. [`LightBvh::pmf`]
//! recomputes it from the unit's path in the tree (a bit per level) with the same arithmetic
//! as [`LightBvh::sample`], so the MIS weight of emission found by a BSDF ray uses the exact
//! probability with which next-event estimation would have picked that light. The estimator
//! stays unbiased whatever the importance estimate, provided it is zero only where a unit
//! sends no light to the point: the nodes' importance is a conservative bound in that sense
//! (tested below).

use crate::math::{Aabb, Vec3};
use crate::sampling::ONE_MINUS_EPSILON;
use glam::Vec4;
use std::f32::consts::{FRAC_PI_2, PI};

/// Where a light is chosen for: the shading point, and its shading normal (zero in a medium,
/// where light from every direction counts alike).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightQuery {
    /// The shading point.
    pub p: Vec3,
    /// Its shading normal, or zero.
    pub n: Vec3,
}

/// What a set of lights can send anywhere: where they are, their total power, and a cone
/// holding their emission directions.
///
/// The cone is Conty Estevez and Kulla's orientation bound: every emitter's normal lies within
/// `θ_o` of the axis `w`, and each emits only within `θ_e` of its normal (π/2 for a surface,
/// 0 for a spot light's beam, whose cone is then all in `θ_o`). The angles are kept, not
/// their cosines, so that merging cones while building takes no inverse cosines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightBounds {
    /// Where the emitters are.
    pub bounds: Aabb,
    /// Emitted power (watts, RGB-averaged), the same measure power-proportional selection uses.
    pub phi: f32,
    /// The cone's axis.
    pub w: Vec3,
    /// θ_o: the normals' spread about `w`, in [0, π].
    pub theta_o: f32,
    /// θ_e: the emission's spread about each normal, in [0, π/2].
    pub theta_e: f32,
    /// Emits toward both sides of its normals: the angle to `w` is folded to at most π/2.
    pub two_sided: bool,
}

/// Importance never exceeds this, so that a sum of two stays finite (a point light at the
/// shading point would otherwise give ∞ and the child probabilities NaN).
const MAX_IMPORTANCE: f32 = 1e30;

impl LightBounds {
    /// The bounds of one emitting triangle with unit normal `n` (front side only unless
    /// `two_sided`) and power `phi`.
    pub fn triangle(corners: [Vec3; 3], n: Vec3, phi: f32, two_sided: bool) -> LightBounds {
        LightBounds { bounds: Aabb::from_points(&corners), phi, w: n, theta_o: 0.0, theta_e: FRAC_PI_2, two_sided }
    }

    /// A point emitting power `phi` within the angle `theta` of the direction `w` (π:
    /// everywhere).
    pub fn point(p: Vec3, phi: f32, w: Vec3, theta: f32) -> LightBounds {
        LightBounds { bounds: Aabb::new(p, p), phi, w, theta_o: theta.clamp(0.0, PI), theta_e: 0.0, two_sided: false }
    }

    /// Bounds of both sets of emitters.
    pub fn union(&self, o: &LightBounds) -> LightBounds {
        if self.phi == 0.0 {
            return *o;
        }
        if o.phi == 0.0 {
            return *self;
        }
        let (w, theta_o) = cone_union((self.w, self.theta_o), (o.w, o.theta_o));
        LightBounds {
            bounds: self.bounds.union(o.bounds),
            phi: self.phi + o.phi,
            w,
            theta_o,
            theta_e: self.theta_e.max(o.theta_e),
            two_sided: self.two_sided || o.two_sided,
        }
    }

    /// The surface-area-orientation heuristic's cost of a node with these bounds, split along
    /// `axis` of a parent whose box is `parent` (Conty Estevez and Kulla, eq. 1): power × the
    /// solid-angle measure of the emission cone × the box's area, with boxes thin along the
    /// split axis (relative to the parent's longest) penalised.
    fn cost(&self, parent: &Aabb, axis: usize) -> f32 {
        let theta_o = self.theta_o;
        let theta_w = (theta_o + self.theta_e).min(PI);
        let (sin_o, cos_o) = theta_o.sin_cos();
        let m_omega = 2.0 * PI * (1.0 - cos_o)
            + FRAC_PI_2 * (2.0 * theta_w * sin_o - (theta_o - 2.0 * theta_w).cos() - 2.0 * theta_o * sin_o + cos_o);
        let e = parent.extent();
        let k_r = if e[axis] > 0.0 { e.max_element() / e[axis] } else { 1.0 };
        self.phi * m_omega * k_r * self.bounds.surface_area()
    }
}

/// The smallest cone (axis, half-angle) found by Conty Estevez and Kulla's merge holding two
/// cones.
fn cone_union(a: (Vec3, f32), b: (Vec3, f32)) -> (Vec3, f32) {
    if a == b {
        return a;
    }
    let (theta_a, theta_b) = (a.1, b.1);
    let theta_d = a.0.angle_between(b.0);
    if (theta_d + theta_b).min(PI) <= theta_a {
        return a;
    }
    if (theta_d + theta_a).min(PI) <= theta_b {
        return b;
    }
    let theta_o = 0.5 * (theta_a + theta_d + theta_b);
    const WHOLE_SPHERE: (Vec3, f32) = (Vec3::Z, PI);
    if theta_o >= PI {
        return WHOLE_SPHERE;
    }
    // Turn a's axis toward b's by θ_o − θ_a.
    let Some(axis) = a.0.cross(b.0).try_normalize() else {
        return WHOLE_SPHERE;
    };
    let w = glam::Quat::from_axis_angle(axis, theta_o - theta_a) * a.0;
    // Rounding must not leave either cone's edge outside: widen by a little.
    (w.normalize(), (theta_o + 1e-4).min(PI))
}

/// What the tree is built over: per unit, its bounds, or that it is at infinity, or that it
/// emits nothing (never picked).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Unit {
    /// A light with a position, bounded.
    Finite(LightBounds),
    /// A light at infinity.
    Infinite,
    /// A light (or triangle) that emits nothing.
    Dark,
}

/// A node of the binary tree the build makes, before it is collapsed to [`Wide`] nodes.
struct Binary {
    bounds: LightBounds,
    /// Two children, or none for a unit's leaf.
    children: Option<Box<[Binary; 2]>>,
    unit: u32,
}

/// Children per node of the sampling tree. Four are tested at once, one per SIMD lane, so a
/// descent takes half the levels of a binary tree and one importance evaluation per level.
const WIDTH: usize = 4;

/// Four children's bounds, lane by lane, in the form [`Wide::importance`] reads: the bounding
/// sphere, the cone with its sine, and power. An unused lane has zero power.
#[derive(Clone, Copy, Debug)]
struct Wide {
    centre: [Vec4; 3],
    radius: Vec4,
    w: [Vec4; 3],
    phi: Vec4,
    cos_o: Vec4,
    sin_o: Vec4,
    cos_e: Vec4,
    /// 1 in the lanes of two-sided emitters, else 0.
    two_sided: Vec4,
    /// Per lane: a node index, `LEAF | unit`, or `EMPTY`.
    children: [u32; WIDTH],
}

/// Marks a child as a unit's leaf.
const LEAF: u32 = 1 << 31;
const EMPTY: u32 = u32::MAX;

/// A unit's place: its lane (two bits) at each level from the root.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Place {
    Tree(u64),
    Infinite,
    Nowhere,
}

/// Binary depth below which splits follow the cost; deeper ones halve by count, so that
/// every binary path is at most 64 levels and every wide one (two bits a level) fits a u64.
const COST_DEPTH: u32 = 32;

/// Buckets per axis for the split search (pbrt-v4's 12).
const BUCKETS: usize = 12;

/// The light BVH over a scene's units.
#[derive(Clone, Debug)]
pub struct LightBvh {
    nodes: Vec<Wide>,
    places: Vec<Place>,
    infinite: Vec<u32>,
}

impl LightBvh {
    /// The tree over `units` (index = unit number).
    pub fn new(units: &[Unit]) -> LightBvh {
        let mut places = vec![Place::Nowhere; units.len()];
        let mut infinite = Vec::new();
        let mut finite = Vec::new();
        for (i, u) in units.iter().enumerate() {
            match u {
                Unit::Finite(b) if b.phi > 0.0 && b.phi.is_finite() => finite.push((i as u32, *b)),
                Unit::Infinite => {
                    infinite.push(i as u32);
                    places[i] = Place::Infinite;
                }
                _ => {}
            }
        }
        let mut nodes = Vec::new();
        if !finite.is_empty() {
            let tree = build(&mut finite, 0);
            nodes.reserve(finite.len() / 2);
            collapse(&tree, &mut nodes, &mut places, 0, 0);
        }
        LightBvh { nodes, places, infinite }
    }

    /// The probability of picking a light at infinity.
    fn p_infinite(&self) -> f32 {
        if self.infinite.is_empty() {
            return 0.0;
        }
        let n = self.infinite.len() as f32;
        n / (n + if self.nodes.is_empty() { 0.0 } else { 1.0 })
    }

    /// Picks a unit for `q` with `u ∈ [0, 1)`: (unit, probability), or `None` when no unit can
    /// light the point.
    pub fn sample(&self, q: &LightQuery, u: f32) -> Option<(u32, f32)> {
        let p_inf = self.p_infinite();
        if u < p_inf {
            let n = self.infinite.len();
            let i = ((u / p_inf * n as f32) as usize).min(n - 1);
            return Some((self.infinite[i], p_inf / n as f32));
        }
        if self.nodes.is_empty() {
            return None;
        }
        let mut u = ((u - p_inf) / (1.0 - p_inf)).min(ONE_MINUS_EPSILON);
        let mut pmf = 1.0 - p_inf;
        let mut at = 0;
        loop {
            let node = &self.nodes[at];
            let (importance, total) = node.weights(q)?;
            // The lane whose share of the total covers u (never one of zero importance, even
            // where rounding leaves u·total at the total), and u rescaled within it.
            let target = u * total;
            let last = (0..WIDTH).rev().find(|&i| importance[i] > 0.0).unwrap_or(0);
            let (mut lane, mut below) = (0, 0.0);
            while lane < last && below + importance[lane] <= target {
                below += importance[lane];
                lane += 1;
            }
            u = ((target - below) / importance[lane]).clamp(0.0, ONE_MINUS_EPSILON);
            pmf *= importance[lane] / total;
            let child = node.children[lane];
            if child & LEAF != 0 {
                return Some((child & !LEAF, pmf));
            }
            at = child as usize;
        }
    }

    /// The probability that [`LightBvh::sample`] picks `unit` for `q`.
    pub fn pmf(&self, q: &LightQuery, unit: u32) -> f32 {
        let mut trail = match self.places[unit as usize] {
            Place::Nowhere => return 0.0,
            Place::Infinite => return self.p_infinite() / self.infinite.len() as f32,
            Place::Tree(trail) => trail,
        };
        let mut pmf = 1.0 - self.p_infinite();
        let mut at = 0;
        loop {
            let node = &self.nodes[at];
            let Some((importance, total)) = node.weights(q) else {
                return 0.0;
            };
            let lane = (trail & 3) as usize;
            trail >>= 2;
            pmf *= importance[lane] / total;
            let child = node.children[lane];
            if child & LEAF != 0 {
                return pmf;
            }
            at = child as usize;
        }
    }
}

impl Wide {
    fn new(children: &[&Binary]) -> Wide {
        let lane = |f: &dyn Fn(&LightBounds) -> f32| {
            Vec4::from_array(std::array::from_fn(|i| children.get(i).map_or(0.0, |c| f(&c.bounds))))
        };
        let sphere = |i: usize| move |b: &LightBounds| b.bounds.bounding_sphere().0[i];
        let axis = |i: usize| move |b: &LightBounds| b.w[i];
        Wide {
            centre: [lane(&sphere(0)), lane(&sphere(1)), lane(&sphere(2))],
            radius: lane(&|b| b.bounds.bounding_sphere().1),
            w: [lane(&axis(0)), lane(&axis(1)), lane(&axis(2))],
            phi: lane(&|b| b.phi),
            cos_o: lane(&|b| b.theta_o.cos()),
            sin_o: lane(&|b| b.theta_o.sin()),
            cos_e: lane(&|b| b.theta_e.cos()),
            two_sided: lane(&|b| if b.two_sided { 1.0 } else { 0.0 }),
            children: [EMPTY; WIDTH],
        }
    }

    /// The four children's importance for `q` and their sum; `None` when all are zero.
    #[inline]
    fn weights(&self, q: &LightQuery) -> Option<([f32; WIDTH], f32)> {
        let importance = self.importance(q).to_array();
        let total = importance.iter().sum::<f32>();
        (total > 0.0).then_some((importance, total))
    }

    /// For each child, an upper bound, up to a common factor, on the light its emitters send
    /// to `q.p` and reflect about `q.n`: power × the cosine of the smallest possible emission
    /// angle toward the point (zero if no emitter can face it) × the cosine of the smallest
    /// possible incidence angle (when there is a normal) / squared distance to the bounds'
    /// centre, no less than the squared radius of their bounding sphere (inside it, the
    /// centre's distance says nothing; pbrt-v4 clamps by the half diagonal, unsquared). The
    /// angles are Conty Estevez and Kulla's: θ_w between the cone's axis and the direction to
    /// the point, less the cone θ_o, less θ_b, the half-angle the bounding sphere subtends.
    #[inline]
    fn importance(&self, q: &LightQuery) -> Vec4 {
        let sqrt = |v: Vec4| v.max(Vec4::ZERO).map(f32::sqrt);
        let v = [
            Vec4::splat(q.p.x) - self.centre[0],
            Vec4::splat(q.p.y) - self.centre[1],
            Vec4::splat(q.p.z) - self.centre[2],
        ];
        let dist2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        let r2 = self.radius * self.radius;
        let inside = dist2.cmple(r2);
        let dist = sqrt(dist2);
        let inv = Vec4::select(dist.cmpgt(Vec4::ZERO), dist.recip(), Vec4::ZERO);
        // At the centre the direction is undefined: the point is inside the sphere anyway,
        // where only θ_b = π matters; take the cone's axis so that cos θ_w is 1.
        let at_centre = dist.cmpeq(Vec4::ZERO);
        let dir = [0, 1, 2].map(|i| Vec4::select(at_centre, self.w[i], v[i] * inv));
        let cos_w = self.w[0] * dir[0] + self.w[1] * dir[1] + self.w[2] * dir[2];
        let cos_w =
            Vec4::select(self.two_sided.cmpgt(Vec4::ZERO), cos_w.abs(), cos_w).clamp(Vec4::splat(-1.0), Vec4::ONE);
        let sin_w = sqrt(Vec4::ONE - cos_w * cos_w);
        let sin_b_outside = self.radius * inv;
        let cos_b = Vec4::select(inside, Vec4::splat(-1.0), sqrt(Vec4::ONE - sin_b_outside * sin_b_outside));
        let sin_b = Vec4::select(inside, Vec4::ZERO, sin_b_outside);
        let sub_cos = |sa: Vec4, ca: Vec4, sb: Vec4, cb: Vec4| Vec4::select(ca.cmpgt(cb), Vec4::ONE, ca * cb + sa * sb);
        let sub_sin =
            |sa: Vec4, ca: Vec4, sb: Vec4, cb: Vec4| Vec4::select(ca.cmpgt(cb), Vec4::ZERO, sa * cb - ca * sb);
        let cos_x = sub_cos(sin_w, cos_w, self.sin_o, self.cos_o);
        let sin_x = sub_sin(sin_w, cos_w, self.sin_o, self.cos_o);
        let cos_p = sub_cos(sin_x, cos_x, sin_b, cos_b);
        let d2 = dist2.max(r2).max(Vec4::splat(f32::MIN_POSITIVE));
        let mut importance = self.phi * cos_p.max(Vec4::ZERO) / d2;
        if q.n != Vec3::ZERO {
            let cos_i = (dir[0] * q.n.x + dir[1] * q.n.y + dir[2] * q.n.z).abs().min(Vec4::ONE);
            let sin_i = sqrt(Vec4::ONE - cos_i * cos_i);
            importance *= sub_cos(sin_i, cos_i, sin_b, cos_b).max(Vec4::ZERO);
        }
        let importance = importance.min(Vec4::splat(MAX_IMPORTANCE));
        // Strictly outside the emission spread: nothing reaches the point.
        Vec4::select(cos_p.cmplt(self.cos_e), Vec4::ZERO, importance)
    }
}

/// Builds the binary tree over `units` (one or more) at binary depth `depth`.
fn build(units: &mut [(u32, LightBounds)], depth: u32) -> Binary {
    if let [(unit, b)] = units {
        return Binary { bounds: *b, children: None, unit: *unit };
    }
    let mid = split(units, depth);
    let (left, right) = units.split_at_mut(mid);
    let (a, b) = if left.len() + right.len() >= PARALLEL_UNITS {
        rayon::join(|| build(left, depth + 1), || build(right, depth + 1))
    } else {
        (build(left, depth + 1), build(right, depth + 1))
    };
    Binary { bounds: a.bounds.union(&b.bounds), children: Some(Box::new([a, b])), unit: 0 }
}

/// Units from which a subtree's two halves are built in parallel.
const PARALLEL_UNITS: usize = 4096;

/// Appends the wide node for the binary subtree `tree` and those below it, depth first,
/// recording each unit's lanes from the root (`trail`, `level` levels so far). A node's
/// children are the binary subtree's descendants at most two levels down: its children, each
/// opened once more unless it is a leaf; a tree of one leaf is a root of one lane.
fn collapse(tree: &Binary, nodes: &mut Vec<Wide>, places: &mut [Place], trail: u64, level: u32) -> usize {
    let mut kids: Vec<&Binary> = Vec::with_capacity(WIDTH);
    match tree.children.as_deref() {
        None => kids.push(tree),
        Some(pair) => {
            for c in pair {
                match c.children.as_deref() {
                    Some(grand) => kids.extend(grand.iter()),
                    None => kids.push(c),
                }
            }
        }
    }
    let at = nodes.len();
    nodes.push(Wide::new(&kids));
    for (lane, kid) in kids.iter().enumerate() {
        let trail = trail | (lane as u64) << (2 * level);
        nodes[at].children[lane] = if kid.children.is_none() {
            places[kid.unit as usize] = Place::Tree(trail);
            LEAF | kid.unit
        } else {
            collapse(kid, nodes, places, trail, level + 1) as u32
        };
    }
    at
}

/// Reorders `units` (two or more) into the two sides of the cheapest bucket split, by the
/// surface-area-orientation cost, and returns where the second side starts. Where no split
/// separates them (all centroids alike) or below [`COST_DEPTH`], halves by count along the
/// centroids' longest axis.
fn split(units: &mut [(u32, LightBounds)], depth: u32) -> usize {
    let centroids = units.iter().fold(Aabb::EMPTY, |b, (_, l)| b.grow(l.bounds.center()));
    let parent = units.iter().fold(Aabb::EMPTY, |b, (_, l)| b.union(l.bounds));
    let extent = centroids.extent();
    let bucket_of = |l: &LightBounds, axis: usize| {
        let t = (l.bounds.center()[axis] - centroids.min[axis]) / extent[axis];
        ((t * BUCKETS as f32) as usize).min(BUCKETS - 1)
    };
    let mut best: Option<(f32, usize, usize)> = None; // cost, axis, last bucket of the first side
    if depth < COST_DEPTH {
        for axis in (0..3).filter(|&a| extent[a] > 0.0) {
            let mut buckets: [Option<LightBounds>; BUCKETS] = [None; BUCKETS];
            for (_, l) in units.iter() {
                let slot = &mut buckets[bucket_of(l, axis)];
                *slot = Some(slot.map_or(*l, |b| b.union(l)));
            }
            // The bounds of buckets 0..=i and of i..: one sweep each way.
            let join = |acc: Option<LightBounds>, b: &Option<LightBounds>| match (acc, b) {
                (Some(a), Some(b)) => Some(a.union(b)),
                (a, b) => a.or(*b),
            };
            let mut below = [None; BUCKETS];
            let mut above = [None; BUCKETS];
            let mut acc = None;
            for i in 0..BUCKETS {
                acc = join(acc, &buckets[i]);
                below[i] = acc;
            }
            acc = None;
            for i in (0..BUCKETS).rev() {
                acc = join(acc, &buckets[i]);
                above[i] = acc;
            }
            for last in 0..BUCKETS - 1 {
                if let (Some(a), Some(b)) = (below[last], above[last + 1]) {
                    let cost = a.cost(&parent, axis) + b.cost(&parent, axis);
                    if best.is_none_or(|(c, ..)| cost < c) {
                        best = Some((cost, axis, last));
                    }
                }
            }
        }
    }
    if let Some((_, axis, last)) = best {
        let mid = partition(units, |(_, l)| bucket_of(l, axis) <= last);
        if mid > 0 && mid < units.len() {
            return mid;
        }
    }
    let axis = centroids.largest_axis();
    let mid = units.len() / 2;
    units.select_nth_unstable_by(mid, |(_, a), (_, b)| a.bounds.center()[axis].total_cmp(&b.bounds.center()[axis]));
    mid
}

/// Moves the elements for which `first` holds to the front; returns their count.
fn partition<T>(v: &mut [T], first: impl Fn(&T) -> bool) -> usize {
    let mut n = 0;
    for i in 0..v.len() {
        if first(&v[i]) {
            v.swap(i, n);
            n += 1;
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::testing::chi2_discrete;

    /// The importance of one set of bounds, from a node's first lane.
    fn importance(b: &LightBounds, q: &LightQuery) -> f32 {
        Wide::new(&[&Binary { bounds: *b, children: None, unit: 0 }]).importance(q).x
    }

    fn random_unit_vector(rng: &mut Pcg32) -> Vec3 {
        loop {
            let v = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - Vec3::ONE;
            if let Some(n) = v.try_normalize().filter(|_| v.length_squared() <= 1.0) {
                return n;
            }
        }
    }

    /// A mixture of units: triangles of both kinds scattered in a box, points, spots, an
    /// infinite light and a dark unit.
    fn scattered_units(n: usize, seed: u64) -> Vec<Unit> {
        let mut rng = Pcg32::new(seed, 3);
        let mut units = Vec::new();
        for i in 0..n {
            let c = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 10.0;
            let phi = 0.1 + 10.0 * rng.next_f32();
            units.push(match i % 5 {
                0..=2 => {
                    let corners = [c, c + random_unit_vector(&mut rng), c + random_unit_vector(&mut rng)];
                    let nrm = (corners[1] - corners[0]).cross(corners[2] - corners[0]).normalize();
                    Unit::Finite(LightBounds::triangle(corners, nrm, phi, i % 5 == 2))
                }
                3 => Unit::Finite(LightBounds::point(c, phi, Vec3::Z, PI)),
                _ => Unit::Finite(LightBounds::point(c, phi, random_unit_vector(&mut rng), 0.6)),
            });
        }
        units.push(Unit::Infinite);
        units.push(Unit::Dark);
        units
    }

    /// Sampling picks each unit with the probability `pmf` gives it, at several shading
    /// points (χ², 10⁶ samples each), and the probabilities of the units plus that of picking
    /// none sum to 1. A pmf computed differently from the descent (say, a child's importance
    /// taken at its parent's bounds) fails this.
    #[test]
    fn sampling_matches_the_pmf() {
        let units = scattered_units(60, 5);
        let bvh = LightBvh::new(&units);
        let mut rng = Pcg32::new(17, 1);
        for k in 0..6 {
            let p = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 14.0 - Vec3::splat(2.0);
            let n = if k % 3 == 2 { Vec3::ZERO } else { random_unit_vector(&mut rng) };
            let q = LightQuery { p, n };
            let mut weights: Vec<f64> = (0..units.len() as u32).map(|u| bvh.pmf(&q, u) as f64).collect();
            let total: f64 = weights.iter().sum();
            assert!(total <= 1.0 + 1e-5, "point {k}: probabilities sum to {total}");
            assert_eq!(weights[units.len() - 1], 0.0, "a dark unit has a probability");
            // The last bin: no unit picked.
            weights.push((1.0 - total).max(0.0));
            let none = weights.len() - 1;
            chi2_discrete(
                &format!("light_bvh_{k}"),
                &weights,
                |u| bvh.sample(&q, u).map_or(none, |(i, _)| i as usize),
                1_000_000,
                6,
            )
            .assert_passed();
            // The probability returned with a sample is the unit's pmf.
            for j in 0..200 {
                if let Some((i, pmf)) = bvh.sample(&q, (j as f32 + 0.5) / 200.0) {
                    assert_eq!(pmf, bvh.pmf(&q, i), "point {k}, unit {i}");
                }
            }
        }
    }

    /// The importance is zero only where no emitter of the node can light the point: for
    /// random clusters of one-sided triangles and random points, wherever some corner of some
    /// triangle faces the point from the front (and is not behind the receiving surface's
    /// plane, either side of it counting), the cluster's importance is positive.
    #[test]
    fn importance_is_zero_only_where_no_emitter_faces_the_point() {
        let mut rng = Pcg32::new(23, 9);
        let mut checked = 0;
        for _ in 0..2000 {
            let c = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 4.0;
            let axis = random_unit_vector(&mut rng);
            let tris: Vec<([Vec3; 3], Vec3)> = (0..1 + rng.next_u32() % 5)
                .map(|_| {
                    let a = c + random_unit_vector(&mut rng) * 0.5;
                    let mut corners = [a, a + random_unit_vector(&mut rng), a + random_unit_vector(&mut rng)];
                    let mut n = (corners[1] - corners[0]).cross(corners[2] - corners[0]).normalize();
                    // Most normals near a common axis, as on a mesh, so cones stay narrow.
                    if n.dot(axis) < 0.0 {
                        corners.swap(1, 2);
                        n = -n;
                    }
                    (corners, n)
                })
                .collect();
            let bounds =
                tris.iter().map(|(t, n)| LightBounds::triangle(*t, *n, 1.0, false)).reduce(|a, b| a.union(&b)).unwrap();
            for _ in 0..20 {
                let p = c + random_unit_vector(&mut rng) * (0.5 + 6.0 * rng.next_f32());
                let n = random_unit_vector(&mut rng);
                let lit = tris
                    .iter()
                    .any(|(t, tn)| t.iter().any(|&corner| tn.dot(p - corner) > 1e-3 && n.dot(corner - p).abs() > 1e-3));
                if lit {
                    checked += 1;
                    assert!(importance(&bounds, &LightQuery { p, n }) > 0.0, "a lit point at {p} got no importance");
                }
            }
        }
        assert!(checked > 5000, "only {checked} lit points");
    }

    /// A spot's bounds give importance inside its beam and none outside it.
    #[test]
    fn spot_bounds_follow_the_beam() {
        let b = LightBounds::point(Vec3::ZERO, 1.0, Vec3::Z, 30f32.to_radians());
        let at = |deg: f32| {
            let (s, c) = deg.to_radians().sin_cos();
            importance(&b, &LightQuery { p: Vec3::new(s, 0.0, c) * 2.0, n: Vec3::ZERO })
        };
        assert!(at(0.0) > 0.0 && at(29.0) > 0.0);
        assert_eq!(at(31.0), 0.0);
        assert_eq!(at(150.0), 0.0);
    }

    /// The merged cone holds both cones' axes with their spreads.
    #[test]
    fn cone_union_holds_both_cones() {
        let mut rng = Pcg32::new(4, 4);
        for _ in 0..10_000 {
            let a = (random_unit_vector(&mut rng), rng.next_f32() * PI);
            let b = (random_unit_vector(&mut rng), rng.next_f32() * PI);
            let (w, theta) = cone_union(a, b);
            for (axis, t) in [a, b] {
                // The farthest direction of the cone from w: its axis's angle plus its spread.
                let reach = (w.angle_between(axis) + t).min(PI);
                assert!(reach <= theta + 1e-3, "cone {axis}, {t} not in {w}, {theta}");
            }
        }
    }

    /// Near lights get more of the samples than far ones of equal power: the point of the tree.
    #[test]
    fn nearby_lights_are_preferred() {
        let units: Vec<Unit> = (0..64)
            .map(|i| Unit::Finite(LightBounds::point(Vec3::new(i as f32, 0.0, 0.0), 1.0, Vec3::Z, PI)))
            .collect();
        let bvh = LightBvh::new(&units);
        let q = LightQuery { p: Vec3::new(0.0, 0.5, 0.0), n: Vec3::ZERO };
        assert!(bvh.pmf(&q, 0) > 20.0 * bvh.pmf(&q, 63), "{} vs {}", bvh.pmf(&q, 0), bvh.pmf(&q, 63));
    }

    /// Many units with the same centroid still build (halved by count), every one reachable.
    #[test]
    fn coincident_units_build_a_tree() {
        let units: Vec<Unit> =
            (0..1000).map(|_| Unit::Finite(LightBounds::point(Vec3::ONE, 1.0, Vec3::Z, PI))).collect();
        let bvh = LightBvh::new(&units);
        let q = LightQuery { p: Vec3::ZERO, n: Vec3::ZERO };
        let total: f32 = (0..1000).map(|u| bvh.pmf(&q, u)).sum();
        assert!((total - 1.0).abs() < 1e-4, "{total}");
    }

    /// A tree of one unit (a single emitting triangle, one point light, a light at infinity
    /// alone): it is picked with probability 1 wherever it can send light, never where it
    /// cannot (behind a one-sided triangle), and its pmf says the same.
    #[test]
    fn one_unit_trees() {
        let corners = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let one_sided = Unit::Finite(LightBounds::triangle(corners, Vec3::Z, 2.0, false));
        let bvh = LightBvh::new(&[one_sided]);
        let front = LightQuery { p: Vec3::new(0.2, 0.2, 1.0), n: Vec3::ZERO };
        let behind = LightQuery { p: Vec3::new(0.2, 0.2, -1.0), n: Vec3::ZERO };
        for u in [0.0, 0.3, 0.999] {
            assert_eq!(bvh.sample(&front, u), Some((0, 1.0)), "u = {u}");
            assert_eq!(bvh.sample(&behind, u), None, "u = {u}");
        }
        assert_eq!((bvh.pmf(&front, 0), bvh.pmf(&behind, 0)), (1.0, 0.0));
        for unit in [Unit::Finite(LightBounds::point(Vec3::ONE, 1.0, Vec3::Z, PI)), Unit::Infinite] {
            let bvh = LightBvh::new(&[unit]);
            assert_eq!(bvh.sample(&front, 0.5), Some((0, 1.0)));
            assert_eq!(bvh.pmf(&behind, 0), 1.0);
        }
    }
}
