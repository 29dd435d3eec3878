//! Surface hits and spawning rays from them without self-intersection.
//!
//! Rays leave a surface from a point pushed off the triangle's plane by the computed bound on
//! the hit point's floating-point error (pbrt-v4 §6.8.6, after Wächter & Binder, "A Fast and
//! Robust Method for Avoiding Self-Intersection", Ray Tracing Gems 2019): the offset scales
//! with the coordinates' magnitude instead of being a fixed epsilon, and it goes to the side
//! the new ray travels, so it works for rays leaving on either side.

use crate::math::{Ray, Vec2, Vec3};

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
    /// Index of the triangle in the scene's global triangle list.
    pub triangle: u32,
}

/// Fraction of a shadow ray's length left unchecked at its far end, so the light's own
/// surface (already offset toward the ray) is never reported as an occluder.
pub const SHADOW_EPSILON: f32 = 1e-4;

/// `p` moved off its surface (normal `n`, error bound `p_error`) to the side of direction `w`,
/// then rounded away from `p` so the offset survives the final rounding.
#[inline]
pub fn offset_ray_origin(p: Vec3, p_error: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    let d = n.abs().dot(p_error);
    let mut offset = d * n;
    if w.dot(n) < 0.0 {
        offset = -offset;
    }
    let po = p + offset;
    Vec3::new(step_toward(po.x, offset.x), step_toward(po.y, offset.y), step_toward(po.z, offset.z))
}

/// The float next to `v` in the direction of the sign of `o` (`v.next_up()` for `o > 0`,
/// `v.next_down()` for `o < 0`), and `v` itself for `o = 0` or a non-finite `v`. Written on
/// the bits without branches: the offset's signs vary from ray to ray, so branching on them
/// (as `next_up`/`next_down` and a three-way choice would) mispredicts often.
#[inline]
fn step_toward(v: f32, o: f32) -> f32 {
    let bits = v.to_bits();
    let up = o > 0.0;
    // Stepping away from zero (v's sign bit disagrees with "up") adds one to the magnitude
    // bits, stepping toward zero subtracts one; from ±0 the step lands on the smallest
    // subnormal of the direction's sign.
    let away = (bits >> 31 == 1) != up;
    let stepped = if bits & 0x7fff_ffff == 0 {
        if up {
            1
        } else {
            0x8000_0001
        }
    } else if away {
        bits.wrapping_add(1)
    } else {
        bits.wrapping_sub(1)
    };
    if o == 0.0 || !v.is_finite() {
        v
    } else {
        f32::from_bits(stepped)
    }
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
        Ray::new(self.spawn_origin(w), w)
    }
    /// A shadow ray toward `p_to` (a point already offset off its own surface): it reaches
    /// the target at `t = 1`; test it over `(0, 1 - SHADOW_EPSILON)`.
    pub fn spawn_ray_to(&self, p_to: Vec3) -> Ray {
        let o = self.spawn_origin(p_to - self.p);
        Ray::new(o, p_to - o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_toward_is_next_up_and_next_down() {
        let mut rng = crate::sampler::Pcg32::new(3, 1);
        let special =
            [0.0f32, -0.0, 1.0, -1.0, f32::MIN_POSITIVE, -f32::MIN_POSITIVE, 1e-45, -1e-45, f32::MAX, -f32::MAX];
        let random = (0..10_000).map(|_| f32::from_bits(rng.next_u32())).filter(|v| v.is_finite());
        for v in special.into_iter().chain(random) {
            assert_eq!(step_toward(v, 0.5).to_bits(), v.next_up().to_bits(), "{v:e} up");
            assert_eq!(step_toward(v, -1e-30).to_bits(), v.next_down().to_bits(), "{v:e} down");
            assert_eq!(step_toward(v, 0.0).to_bits(), v.to_bits());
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
