//! A point light: isotropic (Mitsuba 3's `point` emitter, pbrt-v4's `point`), or with
//! pbrt-v4's goniometric distribution of its intensity over directions.

use super::{LightSample, ShadowTarget};
use crate::color::Rgb;
use crate::math::{Mat3, Vec3};
use crate::sampling::equal_area_sphere_to_square;
use std::f32::consts::PI;
use std::sync::Arc;

/// pbrt-v4's goniometric diagram: a square equal-area octahedral map of the sphere (pbrt's
/// `EqualAreaSphereToSquare`), one value per pixel, rows from the top, that the intensity is
/// multiplied by in the direction of emission (looked up nearest, as pbrt does).
#[derive(Clone, Debug, PartialEq)]
pub struct Goniometric {
    /// World directions to the map's frame.
    pub to_local: Mat3,
    /// Pixels per side.
    pub size: usize,
    /// The `size²` values.
    pub values: Vec<f32>,
}

impl Goniometric {
    /// The value toward the world direction `dir`.
    pub fn at(&self, dir: Vec3) -> f32 {
        let uv = equal_area_sphere_to_square((self.to_local * dir).normalize_or_zero());
        let n = self.size;
        let [x, y] = [uv.x, uv.y].map(|c| ((c * n as f32) as usize).min(n - 1));
        self.values[y * n + x]
    }

    /// The mean over the sphere (each pixel covers the same solid angle).
    fn mean(&self) -> f32 {
        self.values.iter().sum::<f32>() / self.values.len() as f32
    }
}

/// Radiant intensity `intensity` (W/sr) from `position`, the same in every direction or
/// shaped by a goniometric diagram.
#[derive(Clone, Debug)]
pub struct PointLight {
    position: Vec3,
    intensity: Rgb,
    diagram: Option<Arc<Goniometric>>,
}

impl PointLight {
    /// A point light at `position` with intensity `intensity`.
    pub fn new(position: Vec3, intensity: Rgb) -> PointLight {
        PointLight { position, intensity, diagram: None }
    }

    /// A point light whose intensity toward a direction is `intensity` × `diagram` there;
    /// `None` for an empty diagram or one whose values are not all finite and ≥ 0.
    pub fn goniometric(position: Vec3, intensity: Rgb, diagram: Arc<Goniometric>) -> Option<PointLight> {
        let ok = diagram.size > 0
            && diagram.values.len() == diagram.size * diagram.size
            && diagram.values.iter().all(|v| v.is_finite() && *v >= 0.0);
        ok.then_some(PointLight { position, intensity, diagram: Some(diagram) })
    }

    /// The light's position.
    pub fn position(&self) -> Vec3 {
        self.position
    }

    /// The only direction toward the light, with the arriving radiance-equivalent `I / r²`
    /// (the irradiance on a surface facing it) and pdf 1; `None` at the light itself.
    pub fn sample_li(&self, p: Vec3) -> Option<LightSample> {
        let d = self.position - p;
        let dist_sq = d.length_squared();
        if !(dist_sq > 0.0) {
            return None;
        }
        let wi = d / dist_sq.sqrt();
        let intensity = match &self.diagram {
            Some(g) => self.intensity * g.at(-wi),
            None => self.intensity,
        };
        Some(LightSample {
            radiance: intensity / dist_sq,
            wi,
            pdf: 1.0,
            target: ShadowTarget::Point(self.position),
            delta: true,
        })
    }

    /// Emitted power: 4π · intensity (RGB average), times the diagram's mean.
    pub fn power(&self) -> f32 {
        4.0 * PI * self.intensity.average() * self.diagram.as_ref().map_or(1.0, |g| g.mean())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Irradiance I cos θ / r² on a plane below the light, against the analytic value.
    #[test]
    fn inverse_square_irradiance() {
        let light = PointLight::new(Vec3::new(0.0, 2.0, 0.0), Rgb::new(1.0, 2.0, 3.0));
        for x in [0.0f32, 0.5, 1.0, 3.0] {
            let p = Vec3::new(x, 0.0, 0.0);
            let s = light.sample_li(p).unwrap();
            assert!(s.delta && s.pdf == 1.0 && matches!(s.target, ShadowTarget::Point(q) if q == light.position()));
            let e = s.radiance * s.wi.dot(Vec3::Y);
            let r2 = x * x + 4.0;
            let want = 2.0 / r2.sqrt() / r2; // I_g · cos θ / r², cos θ = 2 / r
            assert!((e.g - 2.0 * want).abs() < 1e-6 * want, "{e:?} vs {want}");
        }
        // Mitsuba 3.9.1: intensity (1, 2, 3) at (0, 1, 0) seen from (0, 3, 0) gives (0.25, 0.5, 0.75).
        let light = PointLight::new(Vec3::Y, Rgb::new(1.0, 2.0, 3.0));
        let s = light.sample_li(Vec3::new(0.0, 3.0, 0.0)).unwrap();
        assert_eq!(s.radiance, Rgb::new(0.25, 0.5, 0.75));
        assert_eq!(s.wi, -Vec3::Y);
        assert!(light.sample_li(Vec3::Y).is_none());
        assert!((light.power() - 8.0 * PI).abs() < 1e-5);
    }

    /// A goniometric diagram scales the intensity toward each direction by its pixel: a 2×2
    /// map's quadrants are the octahedron's four sides (+z hemisphere at the centre, so each
    /// quadrant holds one sign of x and y), with the map's frame turned by `to_local`.
    #[test]
    fn goniometric_diagram_shapes_the_intensity() {
        let values = vec![1.0, 2.0, 3.0, 4.0];
        let diagram = Goniometric { to_local: Mat3::IDENTITY, size: 2, values };
        let light = PointLight::goniometric(Vec3::ZERO, Rgb::splat(2.0), Arc::new(diagram.clone())).unwrap();
        for d in [
            Vec3::new(1.0, 1.0, 0.5),
            Vec3::new(-1.0, 1.0, 0.5),
            Vec3::new(1.0, -1.0, -0.5),
            Vec3::new(-1.0, -1.0, 0.5),
        ] {
            let uv = equal_area_sphere_to_square(d.normalize());
            let pixel = (uv.y >= 0.5) as usize * 2 + (uv.x >= 0.5) as usize;
            let p = d.normalize() * 3.0;
            let s = light.sample_li(p).unwrap();
            assert!((s.radiance.r - 2.0 * (pixel + 1) as f32 / 9.0).abs() < 1e-6, "{d}: {:?}", s.radiance);
        }
        assert!((light.power() - 4.0 * PI * 2.0 * 2.5).abs() < 1e-4);
        // Turned a half turn about z, the map's +x quadrants face world −x.
        let turned = Goniometric { to_local: Mat3::from_rotation_z(PI), ..diagram };
        let a = turned.at(Vec3::new(1.0, 0.2, 0.3));
        assert_eq!(
            a,
            Goniometric { to_local: Mat3::IDENTITY, size: 2, values: vec![1.0, 2.0, 3.0, 4.0] }
                .at(Vec3::new(-1.0, -0.2, 0.3))
        );
        let bad = Goniometric { to_local: Mat3::IDENTITY, size: 1, values: vec![f32::NAN] };
        assert!(PointLight::goniometric(Vec3::ZERO, Rgb::WHITE, Arc::new(bad)).is_none());
    }
}
