//! Watertight ray–triangle intersection.
//!
//! The test is the one of Woop, Benthin and Wald 2013, "Watertight Ray/Triangle
//! Intersection" (JCGT 2(1)): the triangle is translated to the ray origin and sheared so the
//! ray becomes the +z axis, then the 2D edge functions of the projected triangle decide
//! inclusion. Two triangles sharing an edge evaluate that edge's function from the same
//! transformed vertices with the operands swapped, so the values are exact negations of each
//! other and a ray can never slip through the crack between them. Points on an edge or
//! vertex (edge functions of exactly 0) count as inside, so such rays hit at least one of the
//! triangles sharing it.
//!
//! The `t` acceptance additionally uses the conservative error bound on `t` from pbrt-v4
//! (Pharr, Jakob, Humphreys, "Physically Based Rendering", 4th ed., §6.8.7): a hit whose `t`
//! is not provably positive is rejected, which prevents re-intersecting the surface a ray was
//! spawned from. The bound grows as the ray approaches the triangle's plane, so hits of rays
//! grazing a triangle within roughly 1e-4 radians can be rejected, as in pbrt; away from
//! grazing incidence the test is watertight.

use crate::math::Ray;
use glam::{Vec3, Vec4};

/// The `γ(n) = n·ε / (1 − n·ε)` bound of Higham (2002, §3.1) with `ε = f32::EPSILON / 2`, the
/// unit roundoff: `n` rounded f32 operations perturb a value by a factor within `1 ± γ(n)`.
pub fn gamma(n: u32) -> f32 {
    let e = n as f32 * F32_ROUNDOFF as f32;
    e / (1.0 - e)
}

/// The unit roundoff of f32, `f32::EPSILON / 2`.
const F32_ROUNDOFF: f64 = f32::EPSILON as f64 / 2.0;

/// A ray–triangle hit: parameter `t` along the ray and barycentric coordinates.
///
/// The hit point is `(1 − b1 − b2)·p0 + b1·p1 + b2·p2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// Ray parameter of the hit, in `(0, t_max)`.
    pub t: f32,
    /// Barycentric weight of `p1`.
    pub b1: f32,
    /// Barycentric weight of `p2`.
    pub b2: f32,
}

impl TriangleHit {
    /// Barycentric weight of `p0`, `1 − b1 − b2`.
    pub fn b0(&self) -> f32 {
        1.0 - self.b1 - self.b2
    }
}

/// A triangle translated to the ray origin, sheared so the ray runs along +z, with z not yet
/// scaled: per vertex (p0, p1, p2), the permuted x and y after the shear, and z.
struct Sheared {
    x: [f32; 3],
    y: [f32; 3],
    z: [f32; 3],
}

/// The per-ray part of the watertight test (axis permutation and shear), computed once per
/// ray so that testing many triangles (a BVH leaf loop) does not redo it.
#[derive(Clone, Copy, Debug)]
pub struct RayShear {
    o: Vec3,
    /// Permuted axes: `kz` is the dominant direction axis; `kx`, `ky` the other two.
    kx: usize,
    ky: usize,
    kz: usize,
    /// Shear constants: `sx = dx/dz`, `sy = dy/dz`, `sz = 1/dz` (in permuted axes).
    sx: f32,
    sy: f32,
    sz: f32,
    /// False for a zero (or non-finite) direction, which hits nothing.
    valid: bool,
}

impl RayShear {
    /// Precomputes the permutation and shear for `ray`.
    pub fn new(ray: &Ray) -> RayShear {
        let (d, a) = (ray.d.to_array(), ray.d.abs());
        // Dominant axis as z so the shear divides by the largest component (Woop et al. §3):
        // x if it is at least the others, else y if at least z, else z. Computed without
        // branches, which random directions mispredict.
        let not_x = !(a.x >= a.y && a.x >= a.z) as usize;
        let kz = not_x * (1 + !(a.y >= a.z) as usize);
        // Swapping x and y for a negative dz keeps the winding of the projected triangle (the
        // sign of the edge functions) independent of the ray direction's sign.
        let neg = (d[kz] < 0.0) as usize;
        let (kx, ky) = ((kz + 1 + neg) % 3, (kz + 2 - neg) % 3);
        let dz = d[kz];
        let valid = dz != 0.0 && ray.d.is_finite();
        let sz = 1.0 / dz;
        RayShear { o: ray.o, kx, ky, kz, sx: d[kx] * sz, sy: d[ky] * sz, sz, valid }
    }

    /// The watertight test of the ray against triangle `(p0, p1, p2)`: the hit with `t` in
    /// `(0, t_max)`, either face (no culling). Zero-area triangles never hit.
    ///
    /// Whether a hit is reported depends on `t_max` only through the comparison of the
    /// computed `t` with it, so calling with a smaller `t_max` never turns a hit with
    /// `t < t_max` into a miss.
    pub fn intersect(&self, p0: Vec3, p1: Vec3, p2: Vec3, t_max: f32) -> Option<TriangleHit> {
        if !self.valid {
            return None;
        }
        // Dispatch once per call on the ray's axis permutation to a copy of the test with the
        // axes as constants, so that vertex components are read directly rather than through
        // run-time indices (the branch always goes the same way for a given ray).
        let hit = self.intersect_non_degenerate(p0, p1, p2, t_max)?;
        // A collinear triangle can project to a sliver of rounding-error width; reject it
        // explicitly. Only reached for hits, so the f64 work is rare.
        (!is_degenerate(p0, p1, p2)).then_some(hit)
    }

    /// [`RayShear::intersect`] for a triangle known to have non-zero area (a BVH leaves
    /// zero-area triangles out when it is built), without the degeneracy check.
    #[inline(always)]
    pub fn intersect_non_degenerate(&self, p0: Vec3, p1: Vec3, p2: Vec3, t_max: f32) -> Option<TriangleHit> {
        if !self.valid {
            return None;
        }
        match (self.kx, self.ky, self.kz) {
            (1, 2, 0) => self.intersect_permuted::<1, 2, 0>(p0, p1, p2, t_max),
            (2, 1, 0) => self.intersect_permuted::<2, 1, 0>(p0, p1, p2, t_max),
            (2, 0, 1) => self.intersect_permuted::<2, 0, 1>(p0, p1, p2, t_max),
            (0, 2, 1) => self.intersect_permuted::<0, 2, 1>(p0, p1, p2, t_max),
            (0, 1, 2) => self.intersect_permuted::<0, 1, 2>(p0, p1, p2, t_max),
            _ => self.intersect_permuted::<1, 0, 2>(p0, p1, p2, t_max),
        }
    }

    #[inline(always)]
    fn intersect_permuted<const KX: usize, const KY: usize, const KZ: usize>(
        &self,
        p0: Vec3,
        p1: Vec3,
        p2: Vec3,
        t_max: f32,
    ) -> Option<TriangleHit> {
        let (kx, ky, kz) = (KX, KY, KZ);
        // Vertices relative to the ray origin.
        let a = p0 - self.o;
        let b = p1 - self.o;
        let c = p2 - self.o;
        // Shear x and y so the ray runs along +z (z is scaled later, only for hits).
        let ax = a[kx] - self.sx * a[kz];
        let ay = a[ky] - self.sy * a[kz];
        let bx = b[kx] - self.sx * b[kz];
        let by = b[ky] - self.sy * b[kz];
        let cx = c[kx] - self.sx * c[kz];
        let cy = c[ky] - self.sy * c[kz];

        // 2D edge functions: twice the signed areas of the sub-triangles (origin, edge), i.e.
        // unnormalised barycentrics of the vertex opposite each edge.
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        // An exact 0 may be a rounded tiny value of either sign; products of f32 values are
        // exact in f64, so recomputing there gives the correct sign (Woop et al. §4.1).
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let (ax, ay, bx, by, cx, cy) = (ax as f64, ay as f64, bx as f64, by as f64, cx as f64, cy as f64);
            u = (cx * by - cy * bx) as f32;
            v = (ax * cy - ay * cx) as f32;
            w = (bx * ay - by * ax) as f32;
        }
        let sheared = Sheared { x: [ax, bx, cx], y: [ay, by, cy], z: [a[kz], b[kz], c[kz]] };
        self.finish(&sheared, [u, v, w], t_max, [p0, p1, p2])
    }

    /// The rest of the test once the edge functions `uvw` of the sheared triangle `p` are
    /// known: inclusion, the hit distance and its conservative positivity, the barycentrics.
    #[inline(always)]
    fn finish(&self, s: &Sheared, [u, v, w]: [f32; 3], t_max: f32, p: [Vec3; 3]) -> Option<TriangleHit> {
        // Inside when all edge functions share a sign (zeros count as either: edges and
        // vertices are inside). Accepting both signs means both faces are hit.
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 || !det.is_finite() {
            return None;
        }

        // Scaled z coordinates, and the scaled hit distance t·det.
        let az = self.sz * s.z[0];
        let bz = self.sz * s.z[1];
        let cz = self.sz * s.z[2];
        let t_scaled = u * az + v * bz + w * cz;
        // Sign check before dividing (Woop et al. §4): with the sign of det folded in, t > 0
        // requires t·|det| > 0. The comparison with t_max is made on the divided t instead of
        // against t_max·|det|: the two can round differently, and acceptance must depend on
        // t_max only through the computed t, or a linear scan and a BVH (which call this with
        // different t_max sequences) could disagree on which of two nearly equal hits is
        // closer.
        let t_s = if det < 0.0 { -t_scaled } else { t_scaled };
        if t_s.is_nan() || t_s <= 0.0 {
            return None;
        }
        let inv_det = 1.0 / det;
        let t = t_scaled * inv_det;
        // The division can underflow to 0.
        if !(t > 0.0 && t < t_max) {
            return None;
        }

        if !self.in_front(s.x, s.y, [az, bz, cz], [u, v, w], inv_det, t, p) {
            return None;
        }
        Some(TriangleHit { t, b1: v * inv_det, b2: w * inv_det })
    }

    /// Conservative positivity of a hit's `t` (pbrt-v4 §6.8.7), from the sheared triangle's
    /// `x`, `y` and scaled `z`, its edge functions `e` and `1/det`: true when the rounding error
    /// of `t` cannot have made it positive. The bound is loose where the ray is nearly
    /// parallel to a small triangle (it lets the errors of the edge functions move t by up to
    /// max|z|), and there it rejects real hits, such as one of a 16 µm triangle at 18 mm (a
    /// test below) that Embree reports; such rare hits are proved again in f64.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn in_front(&self, x: [f32; 3], y: [f32; 3], z: [f32; 3], e: [f32; 3], inv_det: f32, t: f32, p: [Vec3; 3]) -> bool {
        (t as f64) > Self::t_error_bound(x, y, z, e, inv_det, F32_ROUNDOFF) || self.hit_in_front_f64(p)
    }

    /// pbrt-v4's bound (§6.8.7) on the rounding error of the `t` computed from sheared
    /// coordinates `x`, `y`, scaled `z`, edge functions `e` and `1/det`, for arithmetic with unit
    /// roundoff `roundoff`. In f64 so that products of large coordinates cannot overflow.
    fn t_error_bound<T: Into<f64> + Copy>(
        x: [T; 3],
        y: [T; 3],
        z: [T; 3],
        e: [T; 3],
        inv_det: T,
        roundoff: f64,
    ) -> f64 {
        let max_abs = |v: [T; 3]| v.map(|c| c.into().abs()).into_iter().fold(0.0, f64::max);
        let gamma = |n: f64| n * roundoff / (1.0 - n * roundoff);
        let (max_x, max_y, max_z, max_e) = (max_abs(x), max_abs(y), max_abs(z), max_abs(e));
        let delta_z = gamma(3.0) * max_z;
        let delta_x = gamma(5.0) * (max_x + max_z);
        let delta_y = gamma(5.0) * (max_y + max_z);
        let delta_e = 2.0 * (gamma(2.0) * max_x * max_y + delta_y * max_x + delta_x * max_y);
        3.0 * (gamma(3.0) * max_e * max_z + delta_e * max_z + delta_z * max_e) * inv_det.into().abs()
    }

    /// The watertight test of the same sheared ray redone in f64, for a hit whose f32 `t` is
    /// not provably positive: true when the ray passes through the triangle in f64 too and
    /// its `t` there exceeds the same bound for f64 arithmetic. Differences of f32 values are
    /// exact or nearly so in f64, which is what the small triangles seen from afar need.
    ///
    /// Only well-shaped triangles are proved again: one whose f32 normal (the cross product
    /// of its edges, used for shading) is off by more than 2⁻¹⁰ radians, about γ(4)/sin θ for
    /// the angle θ between its edges, is a sliver that rounding alone may have made, and it
    /// keeps pbrt-v4's verdict.
    fn hit_in_front_f64(&self, p: [Vec3; 3]) -> bool {
        let [p0, p1, p2] = p.map(|v| v.as_dvec3());
        let (e1, e2) = (p1 - p0, p2 - p0);
        if e1.cross(e2).length() < 1024.0 * gamma(4) as f64 * e1.length() * e2.length() {
            return false;
        }
        let o = self.o.as_dvec3();
        let (sx, sy, sz) = (self.sx as f64, self.sy as f64, self.sz as f64);
        let shear = |p: Vec3| {
            let a = p.as_dvec3() - o;
            (a[self.kx] - sx * a[self.kz], a[self.ky] - sy * a[self.kz], sz * a[self.kz])
        };
        let [(ax, ay, az), (bx, by, bz), (cx, cy, cz)] = p.map(shear);
        let e = [cx * by - cy * bx, ax * cy - ay * cx, bx * ay - by * ax];
        if e.iter().any(|&c| c < 0.0) && e.iter().any(|&c| c > 0.0) {
            return false;
        }
        let det = e[0] + e[1] + e[2];
        let t = (e[0] * az + e[1] * bz + e[2] * cz) / det;
        let bound = Self::t_error_bound([ax, bx, cx], [ay, by, cy], [az, bz, cz], e, 1.0 / det, f64::EPSILON / 2.0);
        det != 0.0 && t > bound
    }
}

/// Four triangles in structure-of-arrays form, for testing one ray against all four in SIMD
/// lanes: `v[vertex][axis]` holds that coordinate of `p0`, `p1` or `p2` of each triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle4 {
    v: [[Vec4; 3]; 3],
    /// Bit `i` set: lane `i` holds a triangle (the others are padding).
    lanes: u32,
}

impl Triangle4 {
    /// One value in each of the three 64-byte lines the corners span when the packet is
    /// line-aligned (bytes 0, 64 and 128), for a prefetch.
    pub(crate) fn line_starts(&self) -> [&Vec4; 3] {
        [&self.v[0][0], &self.v[1][1], &self.v[2][2]]
    }

    /// Packs up to four triangles; unused lanes are never hit.
    pub fn new(tris: &[[Vec3; 3]]) -> Triangle4 {
        assert!(!tris.is_empty() && tris.len() <= 4);
        let mut v = [[[0.0f32; 4]; 3]; 3];
        for (lane, tri) in tris.iter().enumerate() {
            for (vertex, p) in tri.iter().enumerate() {
                for axis in 0..3 {
                    v[vertex][axis][lane] = p[axis];
                }
            }
        }
        Triangle4 { v: v.map(|vertex| vertex.map(Vec4::from_array)), lanes: (1 << tris.len()) - 1 }
    }

    /// The vertices of the triangle in `lane`.
    pub fn triangle(&self, lane: usize) -> [Vec3; 3] {
        self.v.map(|[x, y, z]| Vec3::new(x[lane], y[lane], z[lane]))
    }
}

impl RayShear {
    /// The closest hit with `t` in `(0, t_max)` among the triangles of `tris` (which must have
    /// non-zero area), as (lane, hit); the lower lane wins ties. Exactly the result of calling
    /// [`RayShear::intersect_non_degenerate`] on each lane in order while shrinking `t_max`:
    /// whether a lane hits depends on `t_max` only through `t < t_max`, so that result is the
    /// lane of least `(t, lane)` among those that hit with the `t_max` given.
    ///
    /// The scalar test's steps, up to the conservative positivity of `t`, are computed for all
    /// four lanes at once, with the same operations in the same order, so the values are
    /// bit-identical. Only the nearest surviving lane takes the last, scalar step (the error
    /// bound on `t`), and the next one only if that fails; a lane with an edge function of
    /// exactly 0 is handed to the scalar test whole, which resolves its sign in f64.
    #[inline(always)]
    pub fn intersect4(&self, tris: &Triangle4, t_max: f32) -> Option<(usize, TriangleHit)> {
        if !self.valid {
            return None;
        }
        let (kx, ky, kz) = (self.kx, self.ky, self.kz);
        let (sx, sy, sz) = (Vec4::splat(self.sx), Vec4::splat(self.sy), Vec4::splat(self.sz));
        let o = [Vec4::splat(self.o.x), Vec4::splat(self.o.y), Vec4::splat(self.o.z)];
        let shear = |vertex: &[Vec4; 3]| {
            let (x, y, z) = (vertex[kx] - o[kx], vertex[ky] - o[ky], vertex[kz] - o[kz]);
            (x - sx * z, y - sy * z, z)
        };
        let (ax, ay, az) = shear(&tris.v[0]);
        let (bx, by, bz) = shear(&tris.v[1]);
        let (cx, cy, cz) = shear(&tris.v[2]);
        let u = cx * by - cy * bx;
        let v = ax * cy - ay * cx;
        let w = bx * ay - by * ax;
        let zero = Vec4::ZERO;
        let zero_lanes = (u.cmpeq(zero) | v.cmpeq(zero) | w.cmpeq(zero)).bitmask() & tris.lanes;
        // `finish`, lane-wise: inside (most tests end here, with no lane inside), a finite
        // non-zero determinant, t·sign(det) > 0 and the divided t in (0, t_max).
        let outside = (u.cmplt(zero) | v.cmplt(zero) | w.cmplt(zero)) & (u.cmpgt(zero) | v.cmpgt(zero) | w.cmpgt(zero));
        let inside = !outside;
        if inside.bitmask() & tris.lanes == 0 && zero_lanes == 0 {
            return None;
        }
        let det = u + v + w;
        let (az, bz, cz) = (sz * az, sz * bz, sz * cz);
        let t_scaled = u * az + v * bz + w * cz;
        let t_signed = Vec4::select(det.cmplt(zero), -t_scaled, t_scaled);
        let inv_det = Vec4::ONE / det;
        let t = t_scaled * inv_det;
        let passed = inside
            & det.cmpne(zero)
            & det.is_finite_mask()
            & t_signed.cmpgt(zero)
            & t.cmpgt(zero)
            & t.cmplt(Vec4::splat(t_max));
        let mut candidates = passed.bitmask() & tris.lanes & !zero_lanes;

        let before = |t: f32, lane: usize, best: &Option<(usize, TriangleHit)>| {
            best.is_none_or(|(l, h)| t < h.t || (t == h.t && lane < l))
        };
        let mut best = None;
        let mut zeros = zero_lanes;
        while zeros != 0 {
            let lane = zeros.trailing_zeros() as usize;
            zeros &= zeros - 1;
            let [p0, p1, p2] = tris.triangle(lane);
            if let Some(h) = self.intersect_non_degenerate(p0, p1, p2, t_max) {
                if before(h.t, lane, &best) {
                    best = Some((lane, h));
                }
            }
        }
        // Lanes are read through arrays: indexing a vector by a run-time lane extracts all four.
        let t_lanes = t.to_array();
        while candidates != 0 {
            // The nearest remaining lane, the lowest of equal ones.
            let mut lane = candidates.trailing_zeros() as usize;
            let mut rest = candidates & (candidates - 1);
            while rest != 0 {
                let l = rest.trailing_zeros() as usize;
                rest &= rest - 1;
                if t_lanes[l] < t_lanes[lane] {
                    lane = l;
                }
            }
            candidates &= !(1 << lane);
            if !before(t_lanes[lane], lane, &best) {
                break; // the rest are no nearer
            }
            let at = |v: Vec4| v.to_array()[lane];
            let (x, y, z) = ([at(ax), at(bx), at(cx)], [at(ay), at(by), at(cy)], [at(az), at(bz), at(cz)]);
            let (e, inv_det) = ([at(u), at(v), at(w)], at(inv_det));
            if self.in_front(x, y, z, e, inv_det, t_lanes[lane], tris.triangle(lane)) {
                best = Some((lane, TriangleHit { t: t_lanes[lane], b1: e[1] * inv_det, b2: e[2] * inv_det }));
                break;
            }
        }
        best
    }
}

/// True when the triangle has zero area: the cross product of its edges, evaluated in f64
/// (where differences of f32 values of similar magnitude are exact), is exactly zero.
pub fn is_degenerate(p0: Vec3, p1: Vec3, p2: Vec3) -> bool {
    let e1 = p1.as_dvec3() - p0.as_dvec3();
    let e2 = p2.as_dvec3() - p0.as_dvec3();
    e1.cross(e2) == glam::DVec3::ZERO
}

/// The watertight ray–triangle test (Woop, Benthin & Wald 2013): the hit of `ray` with
/// triangle `(p0, p1, p2)` with `t` strictly in `(0, t_max)`, on either face. `ray.d` need not
/// be unit length (`t` is in units of `ray.d`). Zero-area triangles never hit.
///
/// For many triangles against one ray, build a [`RayShear`] once and call
/// [`RayShear::intersect`]; the results are identical.
pub fn intersect_triangle(ray: &Ray, p0: Vec3, p1: Vec3, p2: Vec3, t_max: f32) -> Option<TriangleHit> {
    RayShear::new(ray).intersect(p0, p1, p2, t_max)
}

/// A conservative bound on the absolute rounding error of the interpolated point
/// `b0·p0 + b1·p1 + b2·p2` evaluated in f32, per axis (pbrt-v4 §6.8.7):
/// `γ(7)·(|b0·p0| + |b1·p1| + |b2·p2|)`. Spawned rays are offset by this to escape the
/// surface.
pub fn triangle_position_error(p0: Vec3, p1: Vec3, p2: Vec3, b0: f32, b1: f32, b2: f32) -> Vec3 {
    gamma(7) * ((b0 * p0).abs() + (b1 * p1).abs() + (b2 * p2).abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    const P0: Vec3 = Vec3::new(0.0, 0.0, 0.0);
    const P1: Vec3 = Vec3::new(1.0, 0.0, 0.0);
    const P2: Vec3 = Vec3::new(0.0, 1.0, 0.0);

    fn down(x: f32, y: f32) -> Ray {
        Ray::new(Vec3::new(x, y, 1.0), Vec3::new(0.0, 0.0, -1.0))
    }

    #[test]
    fn hit_reports_t_and_barycentrics() {
        let h = intersect_triangle(&down(0.25, 0.5), P0, P1, P2, f32::INFINITY).unwrap();
        assert_eq!(h.t, 1.0);
        assert!((h.b1 - 0.25).abs() < 1e-6 && (h.b2 - 0.5).abs() < 1e-6);
        assert!((h.b0() - 0.25).abs() < 1e-6);
        let p = h.b0() * P0 + h.b1 * P1 + h.b2 * P2;
        assert!((p - Vec3::new(0.25, 0.5, 0.0)).length() < 1e-6);
    }

    #[test]
    fn barycentrics_reconstruct_hit_point_for_general_rays() {
        let mut rng = Pcg32::new(11, 0);
        let mut r = || rng.next_f32() * 2.0 - 1.0;
        let mut hits = 0;
        for _ in 0..2000 {
            let (p0, p1, p2) = (Vec3::new(r(), r(), r()), Vec3::new(r(), r(), r()), Vec3::new(r(), r(), r()));
            let o = Vec3::new(r(), r(), r()) * 3.0;
            // Aim near the triangle (barycentrics in [-0.2, 1.2]) so that most rays hit.
            let (u, v) = (r() * 0.7 + 0.5, r() * 0.7 + 0.5);
            let target = p0 + (p1 - p0) * u * 0.5 + (p2 - p0) * v * 0.5;
            let d = (target - o) * (0.1 + 5.0 * r().abs());
            let ray = Ray::new(o, d);
            if let Some(h) = intersect_triangle(&ray, p0, p1, p2, f32::INFINITY) {
                hits += 1;
                assert!(h.t > 0.0);
                assert!(h.b1 >= 0.0 && h.b2 >= 0.0 && h.b0() >= -1e-6);
                let p = h.b0() * p0 + h.b1 * p1 + h.b2 * p2;
                let scale = o.abs().max_element() + d.abs().max_element() * h.t + 1.0;
                assert!((p - ray.at(h.t)).length() < 1e-3 * scale, "{p} vs {}", ray.at(h.t));
            }
        }
        assert!(hits > 500, "{hits}");
    }

    #[test]
    fn misses_outside_and_behind() {
        assert!(intersect_triangle(&down(0.6, 0.6), P0, P1, P2, f32::INFINITY).is_none());
        assert!(intersect_triangle(&down(-0.1, 0.5), P0, P1, P2, f32::INFINITY).is_none());
        let up = Ray::new(Vec3::new(0.2, 0.2, 1.0), Vec3::Z);
        assert!(intersect_triangle(&up, P0, P1, P2, f32::INFINITY).is_none());
    }

    #[test]
    fn t_range_is_open() {
        let r = down(0.25, 0.25);
        assert!(intersect_triangle(&r, P0, P1, P2, 1.0).is_none());
        assert!(intersect_triangle(&r, P0, P1, P2, 1.0f32.next_up()).is_some());
        assert!(intersect_triangle(&r, P0, P1, P2, 0.0).is_none());
        // Origin on the triangle: t = 0 is not a hit.
        let on = Ray::new(Vec3::new(0.25, 0.25, 0.0), Vec3::new(0.0, 0.0, -1.0));
        assert!(intersect_triangle(&on, P0, P1, P2, f32::INFINITY).is_none());
    }

    #[test]
    fn both_faces_hit() {
        let below = Ray::new(Vec3::new(0.25, 0.25, -2.0), Vec3::Z);
        assert_eq!(intersect_triangle(&below, P0, P1, P2, f32::INFINITY).unwrap().t, 2.0);
        // Reversed winding from above.
        assert_eq!(intersect_triangle(&down(0.25, 0.25), P0, P2, P1, f32::INFINITY).unwrap().t, 1.0);
    }

    #[test]
    fn non_unit_direction_scales_t() {
        let r = Ray::new(Vec3::new(0.25, 0.25, 1.0), Vec3::new(0.0, 0.0, -4.0));
        assert_eq!(intersect_triangle(&r, P0, P1, P2, f32::INFINITY).unwrap().t, 0.25);
    }

    #[test]
    fn edges_and_vertices_are_inside() {
        for (x, y) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.5, 0.0), (0.0, 0.5), (0.5, 0.5)] {
            assert!(intersect_triangle(&down(x, y), P0, P1, P2, f32::INFINITY).is_some(), "({x},{y})");
        }
    }

    #[test]
    fn shared_edge_has_no_crack() {
        // Two triangles sharing a slanted edge; rays aimed at points on the edge from
        // awkward directions must hit at least one of them.
        let mut rng = Pcg32::new(5, 1);
        let a = Vec3::new(0.1, 0.2, 0.3);
        let b = Vec3::new(0.9, 0.7, -0.2);
        let c = Vec3::new(0.2, 0.9, 0.1);
        let e = Vec3::new(0.8, -0.1, 0.2);
        for _ in 0..20000 {
            let s = rng.next_f32();
            let target = a + (b - a) * s;
            let o = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 4.0 - 2.0;
            let ray = Ray::new(o, target - o);
            let sh = RayShear::new(&ray);
            let h1 = sh.intersect(a, b, c, f32::INFINITY);
            let h2 = sh.intersect(b, a, e, f32::INFINITY);
            // Quads a-c-b-e are not coplanar so a ray close to the edge plane could graze
            // past; only check rays that cross the shared edge from a clear side.
            let n1 = (b - a).cross(c - a).normalize();
            let n2 = (a - b).cross(e - b).normalize();
            let dn = ray.d.normalize();
            if n1.dot(dn).abs() > 0.05 && n2.dot(dn).abs() > 0.05 && n1.dot(dn).signum() == n2.dot(dn).signum() {
                assert!(h1.is_some() || h2.is_some(), "crack at s={s} o={o}");
            }
        }
    }

    #[test]
    fn degenerate_triangles_never_hit() {
        let mut rng = Pcg32::new(3, 3);
        let a = Vec3::new(0.0, 0.0, 0.0);
        let b = Vec3::new(1.0, 1.0, 1.0);
        let m = Vec3::new(0.5, 0.5, 0.5);
        let q = Vec3::new(0.3, 0.7, 0.1);
        let tris = [(a, b, m), (a, m, b), (a, a, b), (q, q, q), (a, b, b), (q, b, q)];
        for _ in 0..5000 {
            let o = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 4.0 - 2.0;
            for &(p0, p1, p2) in &tris {
                let target = p0 * 0.3 + p1 * 0.3 + p2 * 0.4;
                let ray = Ray::new(o, target - o);
                assert!(intersect_triangle(&ray, p0, p1, p2, f32::INFINITY).is_none());
            }
        }
    }

    #[test]
    fn zero_direction_never_hits() {
        let r = Ray::new(Vec3::new(0.25, 0.25, 1.0), Vec3::ZERO);
        assert!(intersect_triangle(&r, P0, P1, P2, f32::INFINITY).is_none());
    }

    #[test]
    fn double_precision_fallback_decides_sign() {
        // Edge B–C passes within ε²/‖·‖ of the ray: in f32 its edge function
        // (1+ε)² − (1+2ε) rounds to exactly 0 (which alone would count as "on the edge" for
        // both triangles below); in f64 it is −ε², so the origin lies strictly on one side and
        // exactly one of the two triangles, with A on opposite sides of the line, is hit.
        let e = f32::EPSILON;
        let b = Vec3::new(1.0 + 2.0 * e, 1.0 + e, 0.0);
        let c = Vec3::new(-(1.0 + e), -1.0, 0.0);
        let ray = Ray::new(Vec3::new(0.0, 0.0, -1.0), Vec3::Z);
        let left = intersect_triangle(&ray, Vec3::new(-1.0, 1.0, 0.0), b, c, f32::INFINITY);
        let right = intersect_triangle(&ray, Vec3::new(1.0, -1.0, 0.0), b, c, f32::INFINITY);
        assert!(left.is_none());
        assert_eq!(right.map(|h| h.t), Some(1.0));
    }

    #[test]
    fn shear_matches_wrapper() {
        let mut rng = Pcg32::new(9, 2);
        let mut r = || rng.next_f32() * 2.0 - 1.0;
        for _ in 0..1000 {
            let ray = Ray::new(Vec3::new(r(), r(), r()) * 2.0, Vec3::new(r(), r(), r()));
            let (p0, p1, p2) = (Vec3::new(r(), r(), r()), Vec3::new(r(), r(), r()), Vec3::new(r(), r(), r()));
            assert_eq!(RayShear::new(&ray).intersect(p0, p1, p2, 10.0), intersect_triangle(&ray, p0, p1, p2, 10.0));
        }
    }

    #[test]
    fn acceptance_depends_on_t_max_only_through_t() {
        // Regression: a range check on t·det before the division rounded differently from
        // the divided t, so a hit at t just below t_max could be rejected.
        let mut rng = Pcg32::new(4, 4);
        let mut r = || rng.next_f32() * 2.0 - 1.0;
        let mut hits = 0;
        for _ in 0..20000 {
            let (p0, p1, p2) = (Vec3::new(r(), r(), r()), Vec3::new(r(), r(), r()), Vec3::new(r(), r(), r()));
            let o = Vec3::new(r(), r(), r()) * 3.0;
            let ray = Ray::new(o, (p0 + p1 + p2) / 3.0 + Vec3::new(r(), r(), r()) * 0.2 - o);
            let sh = RayShear::new(&ray);
            if let Some(h) = sh.intersect(p0, p1, p2, f32::INFINITY) {
                hits += 1;
                assert_eq!(sh.intersect(p0, p1, p2, h.t.next_up()), Some(h));
                assert_eq!(sh.intersect(p0, p1, p2, h.t), None);
            }
        }
        assert!(hits > 5000);
    }

    /// Regression: a 16 µm triangle hit head-on from 18 mm (MetalRoughSpheresNoTextures,
    /// a camera ray of the Embree comparison). pbrt-v4's bound on the error of t came out at
    /// 0.0186 for t = 0.0178 and rejected the hit; every vertex lies in front of the origin,
    /// so the hit is provably in front. Embree reports t = 0.0178045.
    #[test]
    fn small_triangle_far_away_is_hit() {
        let v = |x: u32, y: u32, z: u32| Vec3::new(f32::from_bits(x), f32::from_bits(y), f32::from_bits(z));
        let p0 = v(0xb97bd272, 0x3981c131, 0x387ac858);
        let p1 = v(0xb97f2d03, 0x3981c131, 0x383ce868);
        let p2 = v(0xb9863bcd, 0x39735df9, 0x3868d38b);
        let o = v(0x3c2e4c6a, 0x3c13f93d, 0x3c3586f5);
        let d = v(0xbf1c6d07, 0xbefc9cd4, 0xbf1e7910);
        let h = intersect_triangle(&Ray::new(o, d), p0, p1, p2, f32::INFINITY).expect("hit");
        assert!((h.t - 0.017_804_48).abs() < 1e-4 * 0.0178, "{}", h.t);
    }

    #[test]
    fn position_error_bounds_interpolation() {
        let mut rng = Pcg32::new(1, 7);
        for _ in 0..10000 {
            let s = 10f32.powi((rng.next_u32() % 13) as i32 - 6);
            let mut v = || (Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0) * s;
            let (p0, p1, p2) = (v(), v(), v());
            let b1 = rng.next_f32();
            let b2 = rng.next_f32() * (1.0 - b1);
            let b0 = 1.0 - b1 - b2;
            let p = b0 * p0 + b1 * p1 + b2 * p2;
            let exact = b0 as f64 * p0.as_dvec3() + b1 as f64 * p1.as_dvec3() + b2 as f64 * p2.as_dvec3();
            let err = triangle_position_error(p0, p1, p2, b0, b1, b2).as_dvec3();
            let diff = (p.as_dvec3() - exact).abs();
            assert!(diff.cmple(err).all(), "{diff} > {err}");
        }
        assert!(gamma(3) > 3.0 * f32::EPSILON / 2.0);
    }

    /// The 4-wide test returns exactly what the scalar test does lane by lane, for full and
    /// partly filled groups and for rays through vertices and along edges, where edge
    /// functions are exactly 0 and the scalar test resolves them in f64.
    #[test]
    fn four_wide_test_matches_scalar_bit_for_bit() {
        let mut rng = Pcg32::new(11, 5);
        let mut f = move || rng.next_f32();
        // Triangles of a small grid (integer vertices, shared edges) and random ones.
        let grid = |i: u32| {
            let (x, y) = ((i % 3) as f32, (i / 3 % 3) as f32);
            let z = (i % 2) as f32 * 0.5;
            [Vec3::new(x, y, z), Vec3::new(x + 1.0, y, z), Vec3::new(x, y + 1.0, z)]
        };
        let (mut zero_cases, mut hits, mut past_origin_triangle) = (0, 0, 0);
        for case in 0..20_000u32 {
            let n = 1 + (case % 4) as usize;
            let tris: Vec<[Vec3; 3]> = (0..n)
                .map(|k| {
                    if case % 3 == 0 {
                        [0, 1, 2].map(|_| Vec3::new(f(), f(), f()) * 2.0 - 1.0)
                    } else {
                        grid(case / 3 + k as u32)
                    }
                })
                .collect();
            let target = match case % 5 {
                0 => tris[0][(case / 5 % 3) as usize],                 // a vertex
                1 => (tris[0][0] + tris[0][1]) * 0.5,                  // an edge midpoint
                _ => Vec3::new(f() * 3.0 - 0.5, f() * 3.0 - 0.5, f()), // anywhere
            };
            // Some rays leave from a point on the first triangle, as spawned rays do: its t is
            // about 0 and the error bound decides, and the next nearest lane must win instead.
            let from_surface = case % 11 == 0;
            let o = if from_surface {
                let [a, b, c] = tris[0];
                a * 0.4 + b * 0.3 + c * 0.3
            } else {
                Vec3::new(f() * 4.0 - 2.0, f() * 4.0 - 2.0, 2.0 + f())
            };
            let ray = Ray::new(o, target - o);
            let shear = RayShear::new(&ray);
            let t_max = if case % 7 == 0 { 0.5 + f() } else { f32::INFINITY };
            let mut expected = None;
            let mut t = t_max;
            for (lane, &[p0, p1, p2]) in tris.iter().enumerate() {
                if let Some(h) = shear.intersect_non_degenerate(p0, p1, p2, t) {
                    t = h.t;
                    expected = Some((lane, h));
                }
            }
            let got = shear.intersect4(&Triangle4::new(&tris), t_max);
            let bits =
                |r: Option<(usize, TriangleHit)>| r.map(|(l, h)| (l, h.t.to_bits(), h.b1.to_bits(), h.b2.to_bits()));
            assert_eq!(bits(got), bits(expected), "case {case}: {ray:?} against {tris:?}");
            hits += expected.is_some() as usize;
            zero_cases += (case % 5 < 2 && case % 3 != 0) as usize;
            past_origin_triangle += (from_surface && expected.is_some_and(|(lane, _)| lane > 0)) as usize;
        }
        assert!(hits > 5000 && zero_cases > 5000, "{hits} hits, {zero_cases} vertex/edge rays");
        assert!(past_origin_triangle > 50, "{past_origin_triangle} rays from a triangle hit another lane");
    }
}
