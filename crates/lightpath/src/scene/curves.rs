//! The scene's round curves: their segments under one BVH, and the surface at a hit (see
//! [`crate::geometry::curve`] for the tube and its intersection).

use super::SceneError;
use crate::accel::Bvh;
use crate::geometry::curve::{CurveHit, CurveSegment};
use crate::geometry::{SurfaceHit, NOT_INSTANCED};
use crate::math::{Aabb, Ray, Vec2, Vec3};

/// Every curve segment of the scene, in world space.
#[derive(Clone, Debug)]
pub(super) struct Curves {
    bvh: Bvh,
    segments: Vec<CurveSegment>,
    /// Per segment: the scene shape it belongs to.
    shape: Vec<u32>,
    /// Per segment: whether it continues the segment before it (the same curve).
    joined: Vec<bool>,
}

impl Curves {
    /// Curves of segments `segments`, segment `i` of shape `shape[i]`, continuing segment
    /// `i − 1` where `joined[i]`; `None` when there are none.
    pub(super) fn new(segments: Vec<CurveSegment>, shape: Vec<u32>, joined: Vec<bool>) -> Option<Curves> {
        if segments.is_empty() {
            return None;
        }
        let bounds: Vec<Aabb> = segments.iter().map(CurveSegment::bounds).collect();
        Some(Curves { bvh: Bvh::build(&bounds), segments, shape, joined })
    }

    /// Checks the segments of shape `name`: finite control points, radii finite and ≥ 0 and
    /// not all 0.
    pub(super) fn validate(name: &str, segments: &[CurveSegment]) -> Result<(), SceneError> {
        for (i, s) in segments.iter().enumerate() {
            let finite = s.p.iter().all(|p| p.is_finite()) && s.r.iter().all(|r| r.is_finite() && *r >= 0.0);
            if !finite || s.r.iter().all(|&r| r == 0.0) {
                return Err(SceneError::InvalidParameter {
                    what: name.into(),
                    message: format!(
                        "curve segment {i} needs finite control points and radii ≥ 0, not all 0 (points {:?}, radii {:?})",
                        s.p, s.r
                    ),
                });
            }
        }
        Ok(())
    }

    pub(super) fn bounds(&self) -> Aabb {
        self.bvh.bounds()
    }

    pub(super) fn len(&self) -> usize {
        self.segments.len()
    }

    pub(super) fn memory_bytes(&self) -> usize {
        self.bvh.memory_bytes()
            + self.segments.capacity() * std::mem::size_of::<CurveSegment>()
            + self.shape.capacity() * 4
            + self.joined.capacity()
    }

    /// A hit on segment `i` at `p` that lies inside the segment its curve continues from or
    /// into is inside the tube, not on it. "Inside" by more than `p`'s rounding (it is the
    /// ray's point in single precision) and a ten-thousandth of the radius, so that hits on the
    /// sphere the two share are kept.
    fn inside_neighbour(&self, i: usize, p: Vec3) -> bool {
        let r = self.segments[i].r.iter().fold(0.0f32, |a, &b| a.max(b));
        let margin = 1e-4 * r + 4.0 * f32::EPSILON * p.abs().max_element();
        (self.joined[i] && self.segments[i - 1].end_contains(1, p, margin))
            || (self.joined.get(i + 1) == Some(&true) && self.segments[i + 1].end_contains(0, p, margin))
    }

    /// The closest entry into a tube along `ray` within `(0, t_max)`.
    pub(super) fn closest_hit(&self, ray: &Ray, t_max: f32) -> Option<(u32, CurveHit)> {
        let mut best = None;
        self.bvh.closest_hit(ray, t_max, |i, t_max| {
            let h = self.segments[i as usize].intersect(ray, t_max)?;
            if self.inside_neighbour(i as usize, ray.at(h.t)) {
                return None;
            }
            best = Some((i, h));
            Some(h.t)
        });
        best
    }

    /// True when a tube blocks `ray` within `(0, t_max)`.
    pub(super) fn any_hit(&self, ray: &Ray, t_max: f32) -> bool {
        self.bvh.any_hit(ray, t_max, |i, t_max| {
            self.segments[i as usize]
                .intersect(ray, t_max)
                .is_some_and(|h| !self.inside_neighbour(i as usize, ray.at(h.t)))
        })
    }

    /// The surface at hit `h` of segment `i`: u along the curve (the loader's), v the angle
    /// about the centre line over 2π from Mitsuba's frame (the direction of +z made normal
    /// to the curve, and its cross product with the tangent), ∂p/∂u the centre line's and
    /// ∂p/∂v the circle's.
    pub(super) fn surface_hit(&self, ray: &Ray, i: u32, h: &CurveHit) -> SurfaceHit {
        use std::f32::consts::TAU;
        let seg = &self.segments[i as usize];
        let p = ray.at(h.t);
        let g = seg.at(h.s);
        let n = Some(seg.normal_at(h.s, p)).filter(|n| *n != Vec3::ZERO && n.dot(h.n) > 0.0).unwrap_or(h.n);
        let tangent = g.dc.normalize_or_zero();
        let v_rot = (Vec3::Z - tangent * tangent.z).try_normalize().unwrap_or(Vec3::Y);
        let v_rad = v_rot.cross(tangent);
        let v = n.dot(v_rot).atan2(n.dot(v_rad)).rem_euclid(TAU) / TAU;
        let du = seg.u[1] - seg.u[0];
        let dpdu = if du > 0.0 { g.dc / du } else { g.dc };
        let dpdv = n.cross(tangent) * (TAU * g.r);
        let uv = Vec2::new(seg.u[0] + du * h.s, v);
        // The hit point is the ray's at a distance found in double precision.
        let p_error = Vec3::splat(1e-6 * (p.abs().max_element() + g.r));
        SurfaceHit {
            p,
            uv,
            dpdu,
            dpdv,
            p_error,
            n_geometric: h.n,
            n_shading: n,
            t: h.t,
            shape: self.shape[i as usize],
            triangle: i,
            instance: NOT_INSTANCED,
            barycentrics: uv,
            time: ray.time,
        }
    }
}
