//! Surface hits and spawning rays from them without self-intersection.
//!
//! Rays leave a surface from a point pushed off the triangle's plane by the computed bound on
//! the hit point's floating-point error (pbrt-v4 §6.8.6, after Wächter & Binder, "A Fast and
//! Robust Method for Avoiding Self-Intersection", Ray Tracing Gems 2019): the offset scales
//! with the coordinates' magnitude instead of being a fixed epsilon, and it goes to the side
//! the new ray travels, so it works for rays leaving on either side.

use crate::math::{Ray, Vec2, Vec3};
use glam::Vec3A;

/// Everything the integrator needs to know about a ray's closest hit.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceHit {
    /// Hit point.
    pub p: Vec3,
    /// Texture coordinates.
    pub uv: Vec2,
    /// ∂p/∂u from the triangle's uv parameterisation (world space, unnormalised). Without
    /// texture coordinates, or when they are degenerate, the edge p1 − p0 (as in Mitsuba,
    /// whose fallback uv are the barycentrics (b1, b2)).
    pub dpdu: Vec3,
    /// ∂p/∂v, likewise; the fallback is the edge p2 − p0.
    pub dpdv: Vec3,
    /// Conservative absolute error bound of `p`, per axis.
    pub p_error: Vec3,
    /// Unit geometric normal (front side by counter-clockwise winding).
    pub n_geometric: Vec3,
    /// Unit shading normal (interpolated vertex normal, or `n_geometric`).
    pub n_shading: Vec3,
    /// Ray distance to the hit.
    pub t: f32,
    /// Index of the shape in the scene.
    pub shape: u32,
    /// Index of the triangle in the shape's mesh.
    pub triangle: u32,
    /// Index of the instance that placed the shape, or [`NOT_INSTANCED`].
    pub instance: u32,
    /// Barycentric coordinates (b1, b2) of `p` in the triangle as placed in world space
    /// (b0 = 1 − b1 − b2): a mirroring instance reverses its winding, as flattening does.
    pub barycentrics: Vec2,
    /// The time of the ray that found it, which the rays leaving it keep.
    pub time: f32,
}

/// [`SurfaceHit::instance`] of a shape that is not placed by an instance.
pub const NOT_INSTANCED: u32 = u32::MAX;

/// Mitsuba's `sphere` texture coordinates of a point in the unit sphere's object space:
/// (φ/2π, θ/π), φ ∈ [0, 2π) about +z from +x, θ from +z.
pub fn sphere_uv(local: Vec3) -> Vec2 {
    use std::f32::consts::PI;
    let r = local.length().max(f32::MIN_POSITIVE);
    let mut phi = local.y.atan2(local.x);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    let theta = (local.z / r).clamp(-1.0, 1.0).acos();
    Vec2::new(phi / (2.0 * PI), theta / PI)
}

/// Fraction of a shadow ray's length left unchecked at its far end, so the light's own
/// surface (already offset toward the ray) is never reported as an occluder.
pub const SHADOW_EPSILON: f32 = 1e-4;

/// `p` moved off its surface (normal `n`, error bound `p_error`) to the side of direction `w`,
/// then moved one or two ulps further, so the offset survives the final rounding.
#[inline]
pub fn offset_ray_origin(p: Vec3, p_error: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    let d = n.abs().dot(p_error);
    let mut offset = d * n;
    if w.dot(n) < 0.0 {
        offset = -offset;
    }
    step_away(p + offset, offset)
}

/// `po` moved by at least one ulp, and at most two, in the direction of the sign of
/// `offset`, per component (not at all where `offset` is 0). `|po|·2⁻²³` is at least one
/// ulp of `po` (an ulp is `2⁻²³` of the power of two at or below `|po|`), so rounding the sum
/// to nearest cannot fall back onto `po`; the smallest subnormal covers `po = 0`. Arithmetic
/// in SIMD lanes rather than `next_up`/`next_down`, whose branches on each component's sign
/// mispredict, as those signs vary from ray to ray.
fn step_away(po: Vec3, offset: Vec3) -> Vec3 {
    let (po, offset) = (Vec3A::from(po), Vec3A::from(offset));
    let step = (po.abs() * f32::EPSILON).max(Vec3A::splat(f32::from_bits(1)));
    Vec3A::select(offset.cmpeq(Vec3A::ZERO), po, po + step.copysign(offset)).into()
}

/// (∂p/∂u, ∂p/∂v) of the triangle (p0, p1, p2) under its vertices' texture coordinates
/// `uvs`: the solution of `p_i − p0 = (u_i − u0)·∂p/∂u + (v_i − v0)·∂p/∂v` for i = 1, 2. Without
/// texture coordinates, or when they are degenerate (zero uv area), the edges (p1 − p0,
/// p2 − p0): the derivatives for Mitsuba's fallback uv, the barycentrics (b1, b2).
pub fn triangle_tangents(p0: Vec3, p1: Vec3, p2: Vec3, uvs: Option<[Vec2; 3]>) -> (Vec3, Vec3) {
    let (dp0, dp1) = (p1 - p0, p2 - p0);
    if let Some([uv0, uv1, uv2]) = uvs {
        let (duv0, duv1) = (uv1 - uv0, uv2 - uv0);
        let det = duv0.x * duv1.y - duv0.y * duv1.x;
        if det != 0.0 {
            let inv = 1.0 / det;
            let dpdu = (dp0 * duv1.y - dp1 * duv0.y) * inv;
            let dpdv = (dp1 * duv0.x - dp0 * duv1.x) * inv;
            if dpdu.is_finite() && dpdv.is_finite() {
                return (dpdu, dpdv);
            }
        }
    }
    (dp0, dp1)
}

impl SurfaceHit {
    /// The origin for a ray leaving in direction `w`.
    pub fn spawn_origin(&self, w: Vec3) -> Vec3 {
        offset_ray_origin(self.p, self.p_error, self.n_geometric, w)
    }
    /// A ray leaving the surface in direction `w`.
    pub fn spawn_ray(&self, w: Vec3) -> Ray {
        Ray::new(self.spawn_origin(w), w).at_time(self.time)
    }
    /// A shadow ray toward `p_to` (a point already offset off its own surface): it reaches
    /// the target at `t = 1`; test it over `(0, 1 - SHADOW_EPSILON)`.
    pub fn spawn_ray_to(&self, p_to: Vec3) -> Ray {
        let o = self.spawn_origin(p_to - self.p);
        Ray::new(o, p_to - o).at_time(self.time)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_away_moves_one_or_two_ulps() {
        let mut rng = crate::sampler::Pcg32::new(3, 1);
        let special = [0.0f32, -0.0, 1.0, -1.0, 2.0, -0.5, f32::MIN_POSITIVE, -f32::MIN_POSITIVE, 1e-45, -1e-45, 1e30];
        let random = (0..10_000).map(|_| f32::from_bits(rng.next_u32())).filter(|v| v.is_finite() && v.abs() < 1e38);
        for v in special.into_iter().chain(random) {
            for (o, one, two) in
                [(0.5, v.next_up(), v.next_up().next_up()), (-1e-30, v.next_down(), v.next_down().next_down())]
            {
                let r = step_away(Vec3::splat(v), Vec3::new(o, 0.0, -0.0));
                assert!(
                    if o > 0.0 { r.x >= one && r.x <= two } else { r.x <= one && r.x >= two },
                    "{v:e} by {o}: {}",
                    r.x
                );
                assert_eq!((r.y.to_bits(), r.z.to_bits()), (v.to_bits(), v.to_bits()));
            }
        }
    }

    #[test]
    fn tangents_follow_the_uv_parameterisation() {
        let (p0, p1, p2) = (Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 3.0, 0.0));
        // uv = (x/2, y/3): ∂p/∂u = (2, 0, 0), ∂p/∂v = (0, 3, 0).
        let uvs = [Vec2::ZERO, Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0)];
        let (du, dv) = triangle_tangents(p0, p1, p2, Some(uvs));
        assert!((du - Vec3::new(2.0, 0.0, 0.0)).length() < 1e-6 && (dv - Vec3::new(0.0, 3.0, 0.0)).length() < 1e-6);
        // A v-flipped parameterisation (Mitsuba's OBJ convention) reverses ∂p/∂v.
        let flipped = [Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 0.0)];
        let (du, dv) = triangle_tangents(p0, p1, p2, Some(flipped));
        assert!((du - Vec3::new(2.0, 0.0, 0.0)).length() < 1e-6 && (dv + Vec3::new(0.0, 3.0, 0.0)).length() < 1e-6);
        // Degenerate or missing uvs fall back to the edges.
        for uvs in [None, Some([Vec2::ZERO; 3])] {
            let (du, dv) = triangle_tangents(p0, p1, p2, uvs);
            assert_eq!((du, dv), (p1 - p0, p2 - p0));
        }
    }

    #[test]
    fn offset_goes_to_the_side_of_the_ray() {
        let n = Vec3::Z;
        let p = Vec3::new(1000.0, -3.0, 0.0);
        let err = Vec3::splat(1e-4);
        assert!(offset_ray_origin(p, err, n, Vec3::new(0.3, 0.0, 1.0)).z > 0.0);
        assert!(offset_ray_origin(p, err, n, Vec3::new(0.3, 0.0, -1.0)).z < 0.0);
    }
}
