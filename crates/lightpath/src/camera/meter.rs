//! Mitsuba's measuring sensors: `radiancemeter` (the radiance along one ray), `distant` (the
//! radiance leaving the scene in one direction, averaged over a target) and `irradiancemeter`
//! (the irradiance averaged over a surface). Each measures one number, so the film is a single
//! pixel, and each draws its rays from the sample the other cameras spend on film and lens.

use std::sync::Arc;

use crate::geometry::triangle::triangle_position_error;
use crate::geometry::{offset_ray_origin, TriangleMesh};
use crate::math::{Frame, Vec2, Vec3};
use crate::sampling::{sample_uniform_triangle, Distribution1D};

/// A surface that a meter draws points on uniformly by area: the world-space triangles of a
/// shape, with its vertex normals where it has them.
#[derive(Clone, Debug)]
pub struct MeterSurface {
    triangles: Vec<[Vec3; 3]>,
    normals: Option<Vec<[Vec3; 3]>>,
    by_area: Distribution1D,
}

/// A point drawn on a [`MeterSurface`].
#[derive(Clone, Copy, Debug)]
pub struct MeterPoint {
    /// The point.
    pub p: Vec3,
    /// A bound on the rounding error of `p`, per component.
    pub error: Vec3,
    /// The triangle's normal (from its winding).
    pub geometric_normal: Vec3,
    /// The interpolated vertex normal, or the triangle's where the mesh has none (as Mitsuba's
    /// `Mesh::sample_position` gives it).
    pub normal: Vec3,
}

impl MeterSurface {
    /// The surface of `mesh` (in world space). Fails when the mesh has no area or a vertex that
    /// is not finite.
    pub fn new(mesh: &TriangleMesh) -> Result<MeterSurface, String> {
        if mesh.positions.iter().any(|p| !p.is_finite()) {
            return Err("the meter's surface has vertices that are not finite".into());
        }
        let corners = |[a, b, c]: [u32; 3]| [a as usize, b as usize, c as usize];
        let triangles: Vec<[Vec3; 3]> = mesh.indices.iter().map(|&t| corners(t).map(|i| mesh.positions[i])).collect();
        let normals = mesh.normals.as_ref().map(|ns| mesh.indices.iter().map(|&t| corners(t).map(|i| ns[i])).collect());
        let areas: Vec<f32> = triangles.iter().map(|[a, b, c]| 0.5 * (*b - *a).cross(*c - *a).length()).collect();
        let by_area = Distribution1D::new(&areas).ok_or("the meter's surface has no area")?;
        Ok(MeterSurface { triangles, normals, by_area })
    }

    /// A point drawn uniformly by area from `u` ∈ [0, 1)²: a triangle in proportion to its
    /// area by `u.x` (rescaled to reuse), then a uniform point of it.
    pub fn sample(&self, u: Vec2) -> MeterPoint {
        let (i, _, ux) = self.by_area.sample_discrete(u.x);
        let [p0, p1, p2] = self.triangles[i];
        let b = sample_uniform_triangle(Vec2::new(ux, u.y));
        let p = b[0] * p0 + b[1] * p1 + b[2] * p2;
        let geometric_normal = (p1 - p0).cross(p2 - p0).normalize();
        let normal = match &self.normals {
            Some(ns) => {
                let [n0, n1, n2] = ns[i];
                (b[0] * n0 + b[1] * n1 + b[2] * n2).try_normalize().unwrap_or(geometric_normal)
            }
            None => geometric_normal,
        };
        MeterPoint { p, error: triangle_position_error(p0, p1, p2, b[0], b[1], b[2]), geometric_normal, normal }
    }
}

impl PartialEq for MeterSurface {
    fn eq(&self, other: &MeterSurface) -> bool {
        self.triangles == other.triangles && self.normals == other.normals
    }
}

/// Where a `distant` sensor's rays are aimed.
#[derive(Clone, Debug, PartialEq)]
pub enum DistantTarget {
    /// Uniformly over the cross-section of the scene's bounding sphere (Mitsuba's default).
    Scene,
    /// At one point.
    Point(Vec3),
    /// At points drawn uniformly by area on a surface (one that is not rendered).
    Surface(Arc<MeterSurface>),
}

/// The ray of an irradiance meter on `surface`: from a point drawn with `u_position`, a
/// cosine-distributed direction about its normal drawn with `u_direction`. Its weight is π:
/// with points drawn by area and directions with density cos θ / π, π·L estimates the
/// irradiance ∫ L cos θ dω averaged over the surface.
pub fn irradiance_ray(surface: &MeterSurface, u_position: Vec2, u_direction: Vec2) -> (Vec3, Vec3) {
    let q = surface.sample(u_position);
    let d = Frame::from_z(q.normal).to_world(crate::sampling::sample_cosine_hemisphere(u_direction)).normalize();
    (offset_ray_origin(q.p, q.error, q.geometric_normal, d), d)
}

/// The origin of a `distant` sensor's ray along `d` (unit), aimed by `target` at a point from
/// `u`, for a scene in the sphere (`centre`, `radius`): always outside that sphere, so the ray
/// meets everything in the scene along its line (Mitsuba's `DistantSensor::sample_ray`).
pub fn distant_origin(target: &DistantTarget, frame: &Frame, d: Vec3, centre: Vec3, radius: f32, u: Vec2) -> Vec3 {
    match target {
        DistantTarget::Point(p) => *p - 2.0 * radius * d,
        DistantTarget::Surface(s) => s.sample(u).p - 2.0 * radius * d,
        DistantTarget::Scene => {
            let o = crate::sampling::sample_uniform_disk_concentric(u) * radius;
            centre + frame.s * o.x + frame.t * o.y - radius * d
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(normals: bool) -> TriangleMesh {
        TriangleMesh {
            positions: vec![
                Vec3::new(0.0, 0.0, 1.0),
                Vec3::new(2.0, 0.0, 1.0),
                Vec3::new(2.0, 1.0, 1.0),
                Vec3::new(0.0, 1.0, 1.0),
            ],
            normals: normals.then(|| vec![Vec3::Z, Vec3::Z, Vec3::new(0.0, 1.0, 1.0), Vec3::Z]),
            indices: vec![[0, 1, 2], [0, 2, 3]],
            ..Default::default()
        }
    }

    /// Points fall uniformly over the surface: χ² of their (x, y) against the density 1/2 of
    /// the 2×1 rectangle, cut into three triangles of areas 1, 0.75 and 0.25.
    #[test]
    fn points_are_uniform_by_area() {
        let at = |x: f32, y: f32| Vec3::new(x, y, 1.0);
        let mesh = TriangleMesh {
            positions: vec![at(0.0, 0.0), at(2.0, 0.0), at(2.0, 1.0), at(0.5, 1.0), at(0.0, 1.0)],
            indices: vec![[0, 1, 3], [1, 2, 3], [0, 3, 4]],
            ..Default::default()
        };
        let s = MeterSurface::new(&mesh).unwrap();
        crate::testing::chi2::Chi2Test::planar("meter_surface_by_area", Vec2::ZERO, Vec2::new(2.0, 1.0))
            .resolution(16, 8)
            .run(
                |u| {
                    let q = s.sample(u);
                    assert!((q.p.z - 1.0).abs() < 1e-6 && q.geometric_normal == Vec3::Z && q.normal == Vec3::Z);
                    Some(q.p.truncate())
                },
                |_| 0.5,
            )
            .assert_passed();
    }

    /// Vertex normals are interpolated, and an irradiance ray leaves on their side, from a
    /// point moved off the surface to the side it goes.
    #[test]
    fn irradiance_rays_follow_the_vertex_normals() {
        let s = MeterSurface::new(&square(true)).unwrap();
        let q = s.sample(Vec2::new(0.2, 0.99));
        assert!(q.normal.y > 0.0 && (q.normal.length() - 1.0).abs() < 1e-6);
        let u_position = Vec2::new(0.3, 0.4);
        let n = s.sample(u_position).normal;
        for k in 0..64 {
            let u = Vec2::new((k % 8) as f32 / 8.0 + 0.01, (k / 8) as f32 / 8.0 + 0.01);
            let (o, d) = irradiance_ray(&s, u_position, u);
            assert!(d.dot(n) > 0.0 && (d.length() - 1.0).abs() < 1e-5, "{d} about {n}");
            assert!((o.z - 1.0) * d.z > 0.0, "{o} leaves the surface toward {d}");
        }
        assert!(MeterSurface::new(&TriangleMesh::default()).is_err());
    }

    /// A distant ray starts outside the scene's sphere and passes through its target.
    #[test]
    fn distant_rays_pass_through_their_target() {
        let d = Vec3::new(0.0, -0.6, -0.8);
        let frame = Frame::from_z(d);
        let (centre, radius) = (Vec3::new(1.0, 2.0, 3.0), 5.0);
        let point = Vec3::new(1.5, 2.0, 2.0);
        let o = distant_origin(&DistantTarget::Point(point), &frame, d, centre, radius, Vec2::ZERO);
        assert!((o - centre).length() > radius && ((point - o).normalize() - d).length() < 1e-5);
        for u in [Vec2::new(0.1, 0.9), Vec2::new(0.5, 0.5), Vec2::new(0.99, 0.01)] {
            let o = distant_origin(&DistantTarget::Scene, &frame, d, centre, radius, u);
            // In the plane through the sphere's back, within its cross-section.
            let along = (o - centre).dot(d);
            assert!((along + radius).abs() < 1e-4 && (o - centre - along * d).length() <= radius * (1.0 + 1e-5));
        }
    }
}
