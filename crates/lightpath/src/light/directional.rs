//! A directional light at infinity (Mitsuba 3's `directional` emitter).

use super::{LightSample, ShadowTarget};
use crate::color::Rgb;
use crate::math::Vec3;
use std::f32::consts::PI;

/// Parallel light of irradiance `irradiance` (W/m² on a surface facing it) travelling along
/// `direction`.
#[derive(Clone, Debug)]
pub struct DirectionalLight {
    /// Unit direction the light travels in (from the light into the scene).
    direction: Vec3,
    irradiance: Rgb,
    scene_radius: f32,
}

impl DirectionalLight {
    /// Light travelling along `direction` (normalised here), around a scene of bounding radius
    /// `scene_radius`; `None` for a zero or non-finite direction.
    pub fn new(direction: Vec3, irradiance: Rgb, scene_radius: f32) -> Option<DirectionalLight> {
        let direction = direction.try_normalize()?;
        Some(DirectionalLight { direction, irradiance, scene_radius: scene_radius.max(1e-3) })
    }

    /// The only direction toward the light, `−direction`, with the irradiance and pdf 1.
    pub fn sample_li(&self) -> LightSample {
        LightSample {
            radiance: self.irradiance,
            wi: -self.direction,
            pdf: 1.0,
            target: ShadowTarget::Infinity,
            delta: true,
        }
    }

    /// Power through the scene's bounding disk: π r² · irradiance (RGB average).
    pub fn power(&self) -> f32 {
        PI * self.scene_radius * self.scene_radius * self.irradiance.average()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Irradiance E cos θ on a tilted surface, and Mitsuba's result for direction (0, −1, 0):
    /// the sample direction is +Y with weight (1, 2, 3).
    #[test]
    fn irradiance_and_direction() {
        let l = DirectionalLight::new(Vec3::new(0.0, -2.0, 0.0), Rgb::new(1.0, 2.0, 3.0), 2.0).unwrap();
        let s = l.sample_li();
        assert!(s.delta && s.pdf == 1.0 && matches!(s.target, ShadowTarget::Infinity));
        assert_eq!(s.wi, Vec3::Y);
        assert_eq!(s.radiance, Rgb::new(1.0, 2.0, 3.0));
        let n = Vec3::new(1.0, 1.0, 0.0).normalize();
        let e = s.radiance * s.wi.dot(n).max(0.0);
        assert!((e.b - 3.0 / 2f32.sqrt()).abs() < 1e-6);
        assert!((l.power() - PI * 4.0 * 2.0).abs() < 1e-4);
        assert!(DirectionalLight::new(Vec3::ZERO, Rgb::WHITE, 1.0).is_none());
    }
}
