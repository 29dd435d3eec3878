//! Diffuse area emission from a triangle mesh, sampled uniformly by area.

use super::{LightSample, ShadowTarget};
use crate::color::Rgb;
use crate::geometry::offset_ray_origin;
use crate::geometry::triangle::triangle_position_error;
use crate::math::{Vec2, Vec3};
use crate::sampling::{area_to_solid_angle_pdf, sample_uniform_triangle, Distribution1D};
use std::f32::consts::PI;

/// A mesh that emits `radiance` from its front faces (Mitsuba: counter-clockwise side).
#[derive(Clone, Debug)]
pub struct AreaLight {
    triangles: Vec<[Vec3; 3]>,
    /// Triangle selection in proportion to area.
    by_area: Distribution1D,
    area: f32,
    radiance: Rgb,
}

impl AreaLight {
    /// The light of a mesh given as triangles; `None` when its total area is zero.
    pub fn new(triangles: Vec<[Vec3; 3]>, radiance: Rgb) -> Option<AreaLight> {
        let areas: Vec<f32> = triangles.iter().map(|t| 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length()).collect();
        let by_area = Distribution1D::new(&areas)?;
        let area = areas.iter().map(|&a| a as f64).sum::<f64>() as f32;
        Some(AreaLight { triangles, by_area, area, radiance })
    }

    /// Total surface area.
    pub fn area(&self) -> f32 {
        self.area
    }

    /// Emitted radiance toward `w` from a point with geometric normal `n`: front faces only.
    pub fn l(&self, n: Vec3, w: Vec3) -> Rgb {
        if n.dot(w) > 0.0 {
            self.radiance
        } else {
            Rgb::BLACK
        }
    }

    /// A point chosen uniformly on the surface (pdf 1/area), converted to a direction from `p`.
    pub fn sample_li(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        let (i, _, ux) = self.by_area.sample_discrete(u.x);
        let [p0, p1, p2] = self.triangles[i];
        let b = sample_uniform_triangle(Vec2::new(ux, u.y));
        let q = b[0] * p0 + b[1] * p1 + b[2] * p2;
        let n = (p1 - p0).cross(p2 - p0).normalize();
        let to_light = q - p;
        let dist_sq = to_light.length_squared();
        if dist_sq == 0.0 {
            return None;
        }
        let wi = to_light / dist_sq.sqrt();
        let cos_light = -wi.dot(n);
        if cos_light <= 0.0 {
            // The shading point sees the back face, which does not emit.
            return None;
        }
        let pdf = area_to_solid_angle_pdf(1.0 / self.area, dist_sq, cos_light);
        let err = triangle_position_error(p0, p1, p2, b[0], b[1], b[2]);
        let target = offset_ray_origin(q, err, n, -wi);
        Some(LightSample { radiance: self.radiance, wi, pdf, target: ShadowTarget::Point(target) })
    }

    /// Solid-angle pdf of `sample_li` from `p` producing the point `q` with geometric normal `n`.
    pub fn pdf_li(&self, p: Vec3, q: Vec3, n: Vec3) -> f32 {
        let to_light = q - p;
        let dist_sq = to_light.length_squared();
        if dist_sq == 0.0 {
            return 0.0;
        }
        let cos_light = -to_light.dot(n) / dist_sq.sqrt();
        if cos_light <= 0.0 {
            return 0.0;
        }
        area_to_solid_angle_pdf(1.0 / self.area, dist_sq, cos_light)
    }

    /// Power of a Lambertian emitter: π · area · radiance.
    pub fn power(&self) -> f32 {
        PI * self.area * self.radiance.average()
    }
}
