//! An isotropic point light (Mitsuba 3's `point` emitter).

use super::{LightSample, ShadowTarget};
use crate::color::Rgb;
use crate::math::Vec3;
use std::f32::consts::PI;

/// Radiant intensity `intensity` (W/sr) in every direction from `position`.
#[derive(Clone, Debug)]
pub struct PointLight {
    position: Vec3,
    intensity: Rgb,
}

impl PointLight {
    /// A point light at `position` with intensity `intensity`.
    pub fn new(position: Vec3, intensity: Rgb) -> PointLight {
        PointLight { position, intensity }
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
        Some(LightSample {
            radiance: self.intensity / dist_sq,
            wi: d / dist_sq.sqrt(),
            pdf: 1.0,
            target: ShadowTarget::Point(self.position),
            delta: true,
        })
    }

    /// Emitted power: 4π · intensity (RGB average).
    pub fn power(&self) -> f32 {
        4.0 * PI * self.intensity.average()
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
}
