//! Mitsuba 3's `pplastic` as its RGB variants render it (the pBRDF of Baek et al. 2018 with the
//! polarisation dropped): a rough specular reflection and a Lambertian term added side by
//! side, not layered.
//!
//! - Specular: `f = k_s F(wo·h) D(h) G(wo, wi, h) / (4 cos θo cos θi)`, a microfacet mirror of
//!   the interface with relative index η.
//! - Diffuse: `f = ρ/π · (1 − F(cos θo)) (1 − F(cos θi))`, the light refracted in through the
//!   smooth interface, scattered below it and refracted out again (no internal reflections,
//!   unlike `plastic`, and no 1/η²).
//!
//! The two do not conserve energy (the specular lobe never gains what the refractions lose),
//! as Mitsuba documents. The specular lobe is sampled with probability w = s/(d + s), s and d
//! the means of `specular_reflectance` (1 when not given) and `diffuse_reflectance`, the
//! diffuse one by cosine-weighted directions, as in Mitsuba. One-sided: black below the
//! surface.

use super::fresnel::fresnel_dielectric;
use super::microfacet::{Microfacet, MicrofacetKind};
use super::plastic::specular_sampling_weight;
use super::principled::reflect;
use super::{BsdfFlags, BsdfSample};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use crate::texture::{Texture, TextureContext};
use std::f32::consts::FRAC_1_PI;

/// The parameters of a polarized plastic as a scene describes them.
#[derive(Clone, Debug, PartialEq)]
pub struct PolarizedPlasticDesc {
    /// Albedo ρ of the diffuse term (Mitsuba default 0.5).
    pub diffuse_reflectance: Texture,
    /// Factor k_s on the specular term (default 1).
    pub specular_reflectance: Texture,
    /// The microfacet distribution (Mitsuba's default: Beckmann).
    pub distribution: MicrofacetKind,
    /// Roughness α along the local tangent (default 0.1).
    pub alpha_u: Texture,
    /// Roughness α along the bitangent.
    pub alpha_v: Texture,
    /// Relative index of refraction int_ior/ext_ior (default 1.49/1.000277).
    pub eta: f32,
}

impl PolarizedPlasticDesc {
    /// The BSDF at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> PolarizedPlastic {
        PolarizedPlastic {
            diffuse: self.diffuse_reflectance.eval(ctx),
            specular: self.specular_reflectance.eval(ctx),
            distribution: Microfacet::new(self.distribution, self.alpha_u.eval_f32(ctx), self.alpha_v.eval_f32(ctx)),
            eta: self.eta,
            specular_sampling_weight: specular_sampling_weight(&self.diffuse_reflectance, &self.specular_reflectance),
        }
    }
}

/// A polarized plastic at one point.
#[derive(Clone, Debug)]
pub struct PolarizedPlastic {
    diffuse: Rgb,
    specular: Rgb,
    distribution: Microfacet,
    eta: f32,
    specular_sampling_weight: f32,
}

impl PolarizedPlastic {
    /// Specular plus diffuse term, without the cosine.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let h = (wo + wi).normalize();
        let d = &self.distribution;
        let spec = fresnel_dielectric(wo.dot(h), self.eta).0 * d.d(h) * d.g(wo, wi, h) / (4.0 * wo.z * wi.z);
        let refracted = (1.0 - fresnel_dielectric(wo.z, self.eta).0) * (1.0 - fresnel_dielectric(wi.z, self.eta).0);
        self.specular * spec + self.diffuse * (FRAC_1_PI * refracted)
    }

    /// Picks the specular lobe with probability w by `uc`, else the diffuse one, and returns
    /// the sum's f and the mixture's pdf.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let (wi, flags) = if uc < self.specular_sampling_weight {
            (reflect(wo, self.distribution.sample(wo, u)), BsdfFlags::REFLECTION | BsdfFlags::GLOSSY)
        } else {
            (sample_cosine_hemisphere(u), BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE)
        };
        let pdf = self.pdf(wo, wi);
        (pdf > 0.0).then(|| BsdfSample { wi, f: self.eval(wo, wi), pdf, flags, eta: 1.0 })
    }

    /// The mixture pdf of both lobes.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let h = (wo + wi).normalize();
        let wo_h = wo.dot(h);
        let spec = if wo_h > 0.0 { self.distribution.pdf(wo, h) / (4.0 * wo_h) } else { 0.0 };
        let w = self.specular_sampling_weight;
        w * spec + (1.0 - w) * cosine_hemisphere_pdf(wi.z)
    }

    /// A glossy and a diffuse reflection lobe.
    pub fn flags(&self) -> BsdfFlags {
        BsdfFlags::REFLECTION | BsdfFlags::GLOSSY | BsdfFlags::DIFFUSE
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::testutil::{albedo, assert_sample_matches_pdf, check_consistency, check_reciprocity, grazing_wos};

    /// χ² tests in this module (Šidák family).
    const FAMILY: usize = 6;

    fn desc(kind: MicrofacetKind, au: f32, av: f32, rho: Rgb) -> PolarizedPlasticDesc {
        PolarizedPlasticDesc {
            diffuse_reflectance: Texture::Constant(rho),
            specular_reflectance: Texture::value(1.0),
            distribution: kind,
            alpha_u: Texture::value(au),
            alpha_v: Texture::value(av),
            eta: 1.49 / 1.000277,
        }
    }

    #[test]
    fn sampling_chi2() {
        let mut i = 0;
        for (kind, au, av, wos) in [
            (MicrofacetKind::Ggx, 0.15, 0.15, vec![0, 3]),
            (MicrofacetKind::Ggx, 0.05, 0.4, vec![1]),
            (MicrofacetKind::Beckmann, 0.1, 0.1, vec![0, 2]),
            (MicrofacetKind::Beckmann, 0.5, 0.5, vec![1]),
        ] {
            let b = desc(kind, au, av, Rgb::splat(0.5)).evaluate(&TextureContext::default());
            let all = grazing_wos();
            for k in wos {
                assert_sample_matches_pdf(
                    &format!("pplastic_{i}"),
                    FAMILY,
                    all[k],
                    |wo, uc, u| b.sample(wo, uc, u),
                    |wo, wi| b.pdf(wo, wi),
                );
                i += 1;
            }
        }
        assert_eq!(i, FAMILY);
    }

    #[test]
    fn consistency_and_reciprocity() {
        for (kind, au, av) in [(MicrofacetKind::Ggx, 0.2, 0.2), (MicrofacetKind::Beckmann, 0.05, 0.3)] {
            let b = desc(kind, au, av, Rgb::new(0.2, 0.5, 0.9)).evaluate(&TextureContext::default());
            check_consistency(|wo, uc, u| b.sample(wo, uc, u), |wo, wi| b.eval(wo, wi), |wo, wi| b.pdf(wo, wi));
            check_reciprocity(|wo, wi| b.eval(wo, wi));
        }
    }

    /// The diffuse term alone is ρ times the product of the two Fresnel transmittances: at
    /// normal incidence on both sides, ρ/π·(1 − R0)², R0 = ((η − 1)/(η + 1))², against a
    /// hand-computed value; and the white model loses energy (albedo below 1, as Mitsuba says).
    #[test]
    fn diffuse_term_and_energy() {
        let mut d = desc(MicrofacetKind::Ggx, 0.3, 0.3, Rgb::splat(1.0));
        d.specular_reflectance = Texture::value(0.0);
        d.eta = 1.5;
        let b = d.evaluate(&TextureContext::default());
        let f = b.eval(Vec3::Z, Vec3::Z);
        // (1 − 0.04)² / π.
        assert!((f.g - 0.9216 * FRAC_1_PI).abs() < 1e-6, "{f:?}");
        for (kind, alpha) in [(MicrofacetKind::Ggx, 0.05), (MicrofacetKind::Beckmann, 0.4)] {
            let b = desc(kind, alpha, alpha, Rgb::splat(1.0)).evaluate(&TextureContext::default());
            for wo in grazing_wos() {
                let a = albedo(wo, |wo, uc, u| b.sample(wo, uc, u));
                assert!(a.max_component() < 1.0, "{kind:?} α {alpha}: albedo {a:?} at {wo}");
            }
        }
    }
}
