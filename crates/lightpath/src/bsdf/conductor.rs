//! Mitsuba's `conductor`: a perfectly smooth metal, a mirror whose reflectance is the
//! unpolarised Fresnel reflectance of a complex index of refraction η + ik (per RGB channel),
//! scaled by `specular_reflectance`.

use super::fresnel::fresnel_conductor;
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::texture::Texture;

/// The Fresnel term of a metal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ConductorFresnel {
    /// The exact Fresnel reflectance of the complex index η + ik relative to the outside.
    Complex {
        /// Real part of the index, per channel.
        eta: Rgb,
        /// Imaginary part (extinction coefficient), per channel.
        k: Rgb,
    },
    /// F = 1 at every angle: an ideal reflector (for tests; Mitsuba's preset `none`,
    /// η = 0, k = 1, a purely imaginary index, is the same up to rounding).
    One,
}

impl ConductorFresnel {
    /// The reflectance for a microfacet (or the surface) seen at cosine `cos_theta` ≥ 0.
    pub fn eval(&self, cos_theta: f32) -> Rgb {
        match *self {
            ConductorFresnel::Complex { eta, k } => fresnel_conductor(cos_theta, eta, k),
            ConductorFresnel::One => Rgb::splat(1.0),
        }
    }
}

/// The parameters of a smooth conductor as a scene describes them.
#[derive(Clone, Debug, PartialEq)]
pub struct ConductorDesc {
    /// Real part of the complex index of refraction (linear sRGB channels; a colour texture).
    pub eta: Texture,
    /// Extinction coefficient (a colour texture).
    pub k: Texture,
    /// A factor on the reflectance (Mitsuba's `specular_reflectance`, default 1).
    pub specular_reflectance: Texture,
}

/// A smooth conductor evaluated at a surface point: one delta lobe in the mirror direction.
/// One-sided: black when `wo` is below the surface.
#[derive(Clone, Debug)]
pub struct Conductor {
    fresnel: ConductorFresnel,
    specular_reflectance: Rgb,
}

impl Conductor {
    /// A mirror with Fresnel term `fresnel` scaled by `specular_reflectance`.
    pub fn new(fresnel: ConductorFresnel, specular_reflectance: Rgb) -> Conductor {
        Conductor { fresnel, specular_reflectance }
    }
    /// Zero: a delta lobe has no density.
    pub fn eval(&self, _wo: Vec3, _wi: Vec3, _mode: TransportMode) -> Rgb {
        Rgb::BLACK
    }
    /// The mirror direction (−wo.x, −wo.y, wo.z), chosen with probability 1, of weight
    /// `specular_reflectance · F(cos θo)`.
    pub fn sample(&self, wo: Vec3, _uc: f32, _u: Vec2, _mode: TransportMode) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = Vec3::new(-wo.x, -wo.y, wo.z);
        let weight = self.specular_reflectance * self.fresnel.eval(wo.z);
        let flags = BsdfFlags::REFLECTION | BsdfFlags::SPECULAR;
        Some(BsdfSample { wi, f: weight / wo.z, pdf: 1.0, flags, eta: 1.0 })
    }
    /// Zero: a delta lobe has no density.
    pub fn pdf(&self, _wo: Vec3, _wi: Vec3, _mode: TransportMode) -> f32 {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::conductor_presets::CONDUCTOR_PRESETS;
    use crate::sampler::Pcg32;

    const R: TransportMode = TransportMode::Radiance;

    fn preset(name: &str) -> ConductorFresnel {
        let (_, eta, k) = CONDUCTOR_PRESETS.iter().find(|p| p.0 == name).unwrap();
        ConductorFresnel::Complex { eta: Rgb::from(*eta), k: Rgb::from(*k) }
    }

    #[test]
    fn mirror_direction_and_weight() {
        let b = Conductor::new(preset("Cu"), Rgb::new(0.9, 0.8, 0.7));
        let wo = Vec3::new(0.3, -0.4, 0.5).normalize();
        let s = b.sample(wo, 0.3, Vec2::new(0.1, 0.9), R).unwrap();
        assert!((s.wi - Vec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-6);
        assert!(s.is_specular() && s.pdf == 1.0 && s.eta == 1.0);
        let w = s.f * s.wi.z / s.pdf;
        let expect = Rgb::new(0.9, 0.8, 0.7) * preset("Cu").eval(wo.z);
        for c in 0..3 {
            assert!((w[c] - expect[c]).abs() < 1e-6, "{w:?} vs {expect:?}");
        }
        assert!(b.sample(-wo, 0.3, Vec2::new(0.1, 0.9), R).is_none());
        assert!(b.eval(wo, s.wi, R).is_black() && b.pdf(wo, s.wi, R) == 0.0);
    }

    /// F = 1, specular_reflectance 1: the albedo is 1 at every angle (to rounding), and Mitsuba's
    /// default preset `none` (η = 0, k = 1) is the same ideal mirror.
    #[test]
    fn ideal_mirror_conserves_energy() {
        let one = Conductor::new(ConductorFresnel::One, Rgb::splat(1.0));
        let none = Conductor::new(ConductorFresnel::Complex { eta: Rgb::BLACK, k: Rgb::splat(1.0) }, Rgb::splat(1.0));
        let mut rng = Pcg32::new(5, 0);
        for _ in 0..1000 {
            let wo = crate::sampling::sample_cosine_hemisphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            if wo.z <= 1e-3 {
                continue;
            }
            let s = one.sample(wo, 0.5, Vec2::ZERO, R).unwrap();
            let w = s.f * s.wi.z / s.pdf;
            for c in 0..3 {
                assert!((w[c] - 1.0).abs() <= 2.0 * f32::EPSILON, "{w:?} at cos {}", wo.z);
            }
            let s = none.sample(wo, 0.5, Vec2::ZERO, R).unwrap();
            let w = s.f * s.wi.z / s.pdf;
            for c in 0..3 {
                assert!((w[c] - 1.0).abs() < 1e-5, "{w:?} at cos {}", wo.z);
            }
        }
    }

    /// Gold at normal incidence: ((η−1)² + k²)/((η+1)² + k²) with the table's η ≈ (0.143,
    /// 0.375, 1.442), k ≈ (3.983, 2.386, 1.603) is ≈ (0.967, 0.802, 0.324): red–yellow, with
    /// blue absorbed — gold's colour. Copper is redder and dimmer in green; silver is bright and
    /// nearly neutral; and every preset's reflectance rises to 1 at grazing incidence.
    #[test]
    fn preset_fresnel_sanity() {
        let au = preset("Au").eval(1.0);
        for (c, v) in [0.967, 0.802, 0.324].into_iter().enumerate() {
            assert!((au[c] - v).abs() < 2e-3, "gold {au:?}");
        }
        let cu = preset("Cu").eval(1.0);
        assert!(cu.r > 0.9 && cu.g < au.g && cu.b < 0.65, "copper {cu:?}");
        let ag = preset("Ag").eval(1.0);
        assert!(ag.r > 0.95 && ag.g > 0.95 && ag.b > 0.9, "silver {ag:?}");
        for (name, _, _) in CONDUCTOR_PRESETS {
            let f = preset(name);
            let grazing = f.eval(1e-4);
            assert!(grazing.r > 0.99 && grazing.g > 0.99 && grazing.b > 0.99, "{name}: {grazing:?}");
            let normal = f.eval(1.0);
            assert!(normal.is_finite() && normal.r >= 0.0 && normal.max_component() <= 1.0, "{name}: {normal:?}");
        }
    }
}
