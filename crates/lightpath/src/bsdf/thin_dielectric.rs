//! A thin dielectric slab (Mitsuba's `thindielectric`): two parallel smooth interfaces so close
//! together that they are modelled as one surface. Light bounces between the faces; summing the
//! geometric series of internal reflections gives the total reflectance
//! R' = R + T²R/(1 − R²) = 2R/(1 + R) with T = 1 − R, and the rest, 1 − R', leaves the far
//! side in the incident direction (the two refractions cancel), so the medium does not change
//! and no η² factor applies.

use super::dielectric::{inside_index, reflect_z, DEFAULT_EXT_IOR, DEFAULT_INT_IOR};
use super::fresnel::fresnel_dielectric;
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::spectrum::Dispersion;
use crate::texture::{Texture, TextureContext};
use std::sync::Arc;

/// Parameters of a thin dielectric slab (Mitsuba's `thindielectric`), with Mitsuba's names.
#[derive(Clone, Debug, PartialEq)]
pub struct ThinDielectricDesc {
    /// Index of refraction of the slab.
    pub int_ior: f32,
    /// Index of refraction around it.
    pub ext_ior: f32,
    /// Tint of the reflected light (physically 1).
    pub specular_reflectance: Texture,
    /// Tint of the transmitted light (physically 1).
    pub specular_transmittance: Texture,
    /// The slab's index by wavelength, for glass that disperses light: used for paths that
    /// have fixed a wavelength ([`crate::spectrum`]), `int_ior` for the others.
    pub dispersion: Option<Arc<Dispersion>>,
}

impl Default for ThinDielectricDesc {
    /// Mitsuba's defaults: a BK7 sheet in air, untinted.
    fn default() -> ThinDielectricDesc {
        ThinDielectricDesc {
            int_ior: DEFAULT_INT_IOR,
            ext_ior: DEFAULT_EXT_IOR,
            specular_reflectance: Texture::value(1.0),
            specular_transmittance: Texture::value(1.0),
            dispersion: None,
        }
    }
}

impl ThinDielectricDesc {
    /// The BSDF with its textures evaluated at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> ThinDielectric {
        ThinDielectric::new(
            inside_index(self.int_ior, &self.dispersion, ctx) / self.ext_ior,
            self.specular_reflectance.eval(ctx),
            self.specular_transmittance.eval(ctx),
        )
    }
}

/// A thin slab of relative index η = η_slab/η_around, the same from both sides.
#[derive(Clone, Debug)]
pub struct ThinDielectric {
    eta: f32,
    reflectance: Rgb,
    transmittance: Rgb,
}

impl ThinDielectric {
    /// A slab of relative index `eta` with reflection and transmission tints.
    pub fn new(eta: f32, reflectance: Rgb, transmittance: Rgb) -> ThinDielectric {
        ThinDielectric { eta, reflectance, transmittance }
    }

    /// The slab's total reflectance 2R/(1 + R) for incident cosine `cos_theta` (either side).
    pub fn reflectance(&self, cos_theta: f32) -> f32 {
        // From outside the slab's first face; the light inside meets the second face at the
        // refracted angle, where the single-face reflectance is the same R.
        let r = fresnel_dielectric(cos_theta.abs(), self.eta).0;
        if r < 1.0 {
            r + (1.0 - r) * (1.0 - r) * r / (1.0 - r * r)
        } else {
            1.0
        }
    }

    /// Zero: both lobes are deltas.
    pub fn eval(&self, _wo: Vec3, _wi: Vec3, _mode: TransportMode) -> Rgb {
        Rgb::BLACK
    }

    /// Zero: both lobes are deltas.
    pub fn pdf(&self, _wo: Vec3, _wi: Vec3, _mode: TransportMode) -> f32 {
        0.0
    }

    /// Mirror reflection with probability R', straight transmission (`wi = −wo`) otherwise.
    pub fn sample(&self, wo: Vec3, uc: f32, _u: Vec2, _mode: TransportMode) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let r = self.reflectance(wo.z);
        let cos = wo.z.abs();
        if uc < r {
            let flags = BsdfFlags::REFLECTION | BsdfFlags::SPECULAR;
            Some(BsdfSample { wi: reflect_z(wo), f: self.reflectance * (r / cos), pdf: r, flags, eta: 1.0 })
        } else {
            let t = 1.0 - r;
            let flags = BsdfFlags::TRANSMISSION | BsdfFlags::SPECULAR;
            Some(BsdfSample { wi: -wo, f: self.transmittance * (t / cos), pdf: t, flags, eta: 1.0 })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    #[test]
    fn slab_reflectance() {
        let b = ThinDielectric::new(1.5, Rgb::splat(1.0), Rgb::splat(1.0));
        // Normal incidence: R = 0.04, R' = 2R/(1+R).
        assert!((b.reflectance(1.0) - 0.08 / 1.04).abs() < 1e-6);
        assert!((b.reflectance(-1.0) - 0.08 / 1.04).abs() < 1e-6);
        // Grazing: everything is reflected.
        assert!(b.reflectance(1e-7) > 0.999);
        // A slab reflects more than one face and less than everything.
        for c in [0.1f32, 0.4, 0.8] {
            let r1 = fresnel_dielectric(c, 1.5).0;
            assert!(b.reflectance(c) > r1 && b.reflectance(c) < 1.0);
        }
    }

    /// Lobe frequencies match R' within 3σ; weights are the tints, in both modes; transmission
    /// goes straight through with η = 1.
    #[test]
    fn sampling_and_weights() {
        let mut rng = Pcg32::new(9, 2);
        let b = ThinDielectric::new(1.33, Rgb::splat(1.0), Rgb::splat(1.0));
        for wo in [Vec3::new(0.2, 0.1, 0.9), Vec3::new(0.7, -0.3, -0.2)] {
            let wo = wo.normalize();
            let r = b.reflectance(wo.z) as f64;
            let n = 200_000;
            let mut reflected = 0;
            for _ in 0..n {
                for mode in [TransportMode::Radiance, TransportMode::Importance] {
                    let s = b.sample(wo, rng.next_f32(), Vec2::ZERO, mode).unwrap();
                    let w = s.f.g * s.wi.z.abs() / s.pdf;
                    assert!((w - 1.0).abs() < 1e-5 && s.eta == 1.0);
                    if s.flags.contains(BsdfFlags::REFLECTION) {
                        reflected += 1;
                        assert_eq!(s.wi, reflect_z(wo));
                    } else {
                        assert_eq!(s.wi, -wo);
                    }
                }
            }
            let p = reflected as f64 / (2 * n) as f64;
            let sigma = (r * (1.0 - r) / (2 * n) as f64).sqrt();
            assert!((p - r).abs() <= 3.0 * sigma, "{p} vs {r}");
        }
    }
}
