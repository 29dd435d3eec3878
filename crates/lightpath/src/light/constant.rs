//! A constant environment, sampled uniformly over the sphere of directions.

use super::{LightSample, ShadowTarget};
use crate::color::Rgb;
use crate::math::Vec2;
use crate::sampling::{sample_uniform_sphere, uniform_sphere_pdf};
use std::f32::consts::PI;

/// Radiance `radiance` arriving from every direction (Mitsuba `constant`).
#[derive(Clone, Debug)]
pub struct ConstantLight {
    radiance: Rgb,
    /// Radius of the scene's bounding sphere, for the power estimate.
    scene_radius: f32,
}

impl ConstantLight {
    /// A constant environment around a scene of bounding radius `scene_radius`.
    pub fn new(radiance: Rgb, scene_radius: f32) -> ConstantLight {
        ConstantLight { radiance, scene_radius: scene_radius.max(1e-3) }
    }
    /// Radiance along any escaping ray.
    pub fn le(&self) -> Rgb {
        self.radiance
    }
    /// A uniformly distributed direction.
    pub fn sample_li(&self, u: Vec2) -> LightSample {
        let wi = sample_uniform_sphere(u);
        LightSample {
            radiance: self.radiance,
            wi,
            pdf: uniform_sphere_pdf(),
            target: ShadowTarget::Infinity,
            delta: false,
        }
    }
    /// Solid-angle pdf of any direction.
    pub fn pdf_li(&self) -> f32 {
        uniform_sphere_pdf()
    }
    /// Power through the scene's bounding disk: π · (π r²) · radiance.
    pub fn power(&self) -> f32 {
        PI * PI * self.scene_radius * self.scene_radius * self.radiance.average()
    }
}
