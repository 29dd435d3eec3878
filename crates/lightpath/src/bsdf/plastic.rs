//! Mitsuba 3's `plastic`: a Lambertian base under a smooth dielectric coating, with the
//! internal scattering between base and coating summed in closed form.
//!
//! The model (Weidlich & Wilkie 2007, "Arbitrarily layered micro-facet surfaces"; the closed
//! form of the internal bounces as in Mitsuba's plugin documentation):
//!
//! - a delta reflection off the coating of weight `F(θo)·specular_reflectance`;
//! - a diffuse term `f = ρ' / π · (1 − F(θo)) (1 − F(θi)) / η²`, where light refracts in
//!   (1 − F(θo)), scatters off the base, refracts out (1 − F(θi)), and the solid angle
//!   expands by 1/η² on the way out. The geometric series of bounces between the base and the
//!   inside of the coating gives `ρ' = ρ / (1 − F_dr,int)` by default, or
//!   `ρ' = ρ / (1 − ρ·F_dr,int)` with `nonlinear` (the physically consistent series, which
//!   darkens and saturates colours), with F_dr,int the diffuse Fresnel reflectance of the
//!   interface seen from inside ([`fresnel_diffuse_reflectance`]`(1/η)`).
//!
//! Sampling picks the specular lobe with probability ∝ `F(θo)·w` against `(1 − F(θo))(1 − w)`
//! for the diffuse lobe, with `w = mean(specular) / (mean(diffuse) + mean(specular))` (Mitsuba's
//! specular sampling weight), then cosine-samples the base. The model is reflection-only and
//! one-sided, and its diffuse lobe is reciprocal (symmetric in θo, θi).

use super::fresnel::{fresnel_dielectric, fresnel_diffuse_reflectance};
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use crate::texture::{Texture, TextureContext};
use std::f32::consts::FRAC_1_PI;

/// Parameters of a `plastic` surface (Mitsuba names and defaults).
#[derive(Clone, Debug, PartialEq)]
pub struct PlasticDesc {
    /// Albedo of the diffuse base, in [0, 1] (Mitsuba default 0.5).
    pub diffuse_reflectance: Texture,
    /// Scale of the coating's specular reflection (default 1; physically it should stay 1).
    pub specular_reflectance: Texture,
    /// Relative index of refraction int_ior/ext_ior (default polypropylene 1.49 over air
    /// 1.000277).
    pub eta: f32,
    /// Account for the colour shift of internal scattering (default false).
    pub nonlinear: bool,
}

impl PlasticDesc {
    /// Mitsuba's defaults: ρ = 0.5, specular 1, η = 1.49/1.000277, linear.
    pub fn mitsuba_default() -> PlasticDesc {
        PlasticDesc {
            diffuse_reflectance: Texture::value(0.5),
            specular_reflectance: Texture::value(1.0),
            eta: 1.49 / 1.000277,
            nonlinear: false,
        }
    }

    /// The BSDF at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> Plastic {
        let weight = specular_sampling_weight(&self.diffuse_reflectance, &self.specular_reflectance);
        Plastic::new(
            self.diffuse_reflectance.eval(ctx),
            self.specular_reflectance.eval(ctx),
            self.eta,
            self.nonlinear,
            weight,
        )
    }
}

/// Mitsuba's `m_specular_sampling_weight`: the mean of the specular reflectance over the mean of
/// both reflectances (means over the texture and the colour channels).
pub(crate) fn specular_sampling_weight(diffuse: &Texture, specular: &Texture) -> f32 {
    let mean = |t: &Texture| {
        let a = t.average();
        (a.r + a.g + a.b) / 3.0
    };
    let (d, s) = (mean(diffuse), mean(specular));
    if d + s > 0.0 {
        s / (d + s)
    } else {
        0.5
    }
}

/// The base albedo corrected for the internal bounces: ρ/(1 − F_dr) or, nonlinear, ρ/(1 − ρ·F_dr).
pub(crate) fn internal_scattering(rho: Rgb, fdr: f32, nonlinear: bool) -> Rgb {
    let f = |r: f32| r / (1.0 - if nonlinear { r * fdr } else { fdr });
    Rgb::new(f(rho.r), f(rho.g), f(rho.b))
}

/// A smooth plastic surface at one point.
#[derive(Clone, Debug)]
pub struct Plastic {
    /// ρ' / η²: the corrected base albedo with the solid-angle factor.
    diffuse: Rgb,
    specular: Rgb,
    eta: f32,
    specular_sampling_weight: f32,
}

impl Plastic {
    /// A plastic of base albedo `diffuse`, specular scale `specular`, relative index `eta`,
    /// with the given internal-scattering mode and specular sampling weight in [0, 1].
    pub fn new(diffuse: Rgb, specular: Rgb, eta: f32, nonlinear: bool, specular_sampling_weight: f32) -> Plastic {
        let fdr_int = fresnel_diffuse_reflectance(1.0 / eta);
        let diffuse = internal_scattering(diffuse, fdr_int, nonlinear) * (1.0 / (eta * eta));
        Plastic { diffuse, specular, eta, specular_sampling_weight }
    }

    /// Probability of sampling the specular lobe for an outgoing cosine with Fresnel F.
    fn prob_specular(&self, f_o: f32) -> f32 {
        let s = f_o * self.specular_sampling_weight;
        let d = (1.0 - f_o) * (1.0 - self.specular_sampling_weight);
        if s + d > 0.0 {
            s / (s + d)
        } else {
            0.0
        }
    }

    /// The diffuse lobe, without the cosine (the delta lobe is not evaluated).
    pub fn eval(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let f_o = fresnel_dielectric(wo.z, self.eta).0;
        let f_i = fresnel_dielectric(wi.z, self.eta).0;
        self.diffuse * (FRAC_1_PI * (1.0 - f_o) * (1.0 - f_i))
    }

    /// Picks the coating's mirror reflection or the base by `uc`, then samples the lobe.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let f_o = fresnel_dielectric(wo.z, self.eta).0;
        let p_spec = self.prob_specular(f_o);
        if uc < p_spec {
            let wi = Vec3::new(-wo.x, -wo.y, wo.z);
            let f = self.specular * (f_o / wi.z);
            let flags = BsdfFlags::REFLECTION | BsdfFlags::SPECULAR;
            return Some(BsdfSample { wi, f, pdf: p_spec, flags, eta: 1.0 });
        }
        let wi = sample_cosine_hemisphere(u);
        let pdf = (1.0 - p_spec) * cosine_hemisphere_pdf(wi.z);
        if !(pdf > 0.0) || wi.z <= 0.0 {
            return None;
        }
        let flags = BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE;
        Some(BsdfSample { wi, f: self.eval(wo, wi, mode), pdf, flags, eta: 1.0 })
    }

    /// Solid-angle pdf of the diffuse lobe's samples.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let p_spec = self.prob_specular(fresnel_dielectric(wo.z, self.eta).0);
        (1.0 - p_spec) * cosine_hemisphere_pdf(wi.z)
    }

    /// A delta and a diffuse reflection lobe.
    pub fn flags(&self) -> BsdfFlags {
        BsdfFlags::REFLECTION | BsdfFlags::SPECULAR | BsdfFlags::DIFFUSE
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::testutil::{albedo, assert_sample_matches_pdf, check_consistency, check_reciprocity, grazing_wos};

    const R: TransportMode = TransportMode::Radiance;
    /// χ² tests in this module (Šidák family).
    const FAMILY: usize = 6;

    fn plastic(rho: f32, nonlinear: bool) -> Plastic {
        let d = PlasticDesc { diffuse_reflectance: Texture::value(rho), nonlinear, ..PlasticDesc::mitsuba_default() };
        d.evaluate(&TextureContext::default())
    }

    /// The diffuse lobe's samples follow its pdf, whichever lobe `uc` picks (the delta samples
    /// are dropped and the pdf integrates to the diffuse probability).
    #[test]
    fn sampling_chi2() {
        let mut i = 0;
        for (rho, nl) in [(0.5, false), (0.9, true)] {
            let b = plastic(rho, nl);
            for wo in grazing_wos().into_iter().take(3) {
                assert_sample_matches_pdf(
                    &format!("plastic_{i}"),
                    FAMILY,
                    wo,
                    |wo, uc, u| b.sample(wo, uc, u, R),
                    |wo, wi| b.pdf(wo, wi, R),
                );
                i += 1;
            }
        }
        assert_eq!(i, FAMILY);
    }

    #[test]
    fn consistency_and_reciprocity() {
        for nl in [false, true] {
            let b = Plastic::new(Rgb::new(0.2, 0.5, 0.9), Rgb::splat(1.0), 1.49, nl, 0.4);
            check_consistency(
                |wo, uc, u| b.sample(wo, uc, u, R),
                |wo, wi| b.eval(wo, wi, R),
                |wo, wi| b.pdf(wo, wi, R),
            );
            check_reciprocity(|wo, wi| b.eval(wo, wi, R));
        }
    }

    /// White plastic conserves energy within the accuracy of the F_dr fit, and the linear
    /// model's albedo of a white base is close to 1 (what the 1/(1 − F_dr) correction is for).
    #[test]
    fn energy() {
        for nl in [false, true] {
            let b = plastic(1.0, nl);
            for wo in grazing_wos() {
                let a = albedo(wo, |wo, uc, u| b.sample(wo, uc, u, R));
                assert!(a.max_component() <= 1.01, "albedo {a:?} at {wo}");
                assert!(crate::bsdf::testutil::min_channel(a) >= 0.95, "albedo {a:?} at {wo}");
            }
        }
        let dark = plastic(0.3, true);
        let lin = plastic(0.3, false);
        let (a, b) = (
            albedo(Vec3::Z, |wo, uc, u| dark.sample(wo, uc, u, R)),
            albedo(Vec3::Z, |wo, uc, u| lin.sample(wo, uc, u, R)),
        );
        assert!(a.r < b.r, "nonlinear must darken: {a:?} vs {b:?}");
    }

    #[test]
    fn one_sided() {
        let b = plastic(0.5, false);
        let (a, c) = (Vec3::new(0.3, 0.1, 0.9).normalize(), Vec3::new(-0.5, 0.2, 0.4).normalize());
        assert!(
            b.eval(-a, c, R).is_black() && b.pdf(-a, c, R) == 0.0 && b.sample(-a, 0.5, Vec2::splat(0.5), R).is_none()
        );
        assert!(b.eval(a, -c, R).is_black() && b.pdf(a, -c, R) == 0.0);
    }

    /// The documented closed form at normal incidence: F = ((η−1)/(η+1))², diffuse value.
    #[test]
    fn closed_form_values() {
        let eta = 1.5f32;
        let b = Plastic::new(Rgb::splat(0.5), Rgb::splat(1.0), eta, false, 0.5);
        let f0 = ((eta - 1.0) / (eta + 1.0)).powi(2);
        let s = b.sample(Vec3::Z, 0.0, Vec2::splat(0.5), R).unwrap();
        assert!(s.is_specular() && (s.f.r * s.wi.z - f0).abs() < 1e-6 && s.wi == Vec3::Z);
        let fdr = fresnel_diffuse_reflectance(1.0 / eta);
        let expect = 0.5 / (1.0 - fdr) / (eta * eta) * FRAC_1_PI * (1.0 - f0) * (1.0 - f0);
        assert!((b.eval(Vec3::Z, Vec3::Z, R).g - expect).abs() < 1e-6);
    }
}
