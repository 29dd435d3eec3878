//! Mitsuba's `roughconductor`: a Cook–Torrance microfacet metal (Cook & Torrance 1982; Walter et
//! al. 2007, "Microfacet Models for Refraction through Rough Surfaces", eq. 20),
//!
//! f(wo, wi) = F(wo·m) D(m) G(wo, wi, m) / (4 cos θo cos θi),  m = normalize(wo + wi),
//!
//! with a GGX or Beckmann distribution ([`Microfacet`]), Smith masking (Mitsuba's separable
//! form, or pbrt-v4's height-correlated one for pbrt's `conductor` and the base of its
//! `coatedconductor`), and the conductor Fresnel term of [`ConductorFresnel`], scaled by
//! `specular_reflectance`.
//!
//! Sampling draws a microfacet normal with [`Microfacet::sample`] and reflects `wo` about it;
//! the Jacobian of the reflection, dωm/dωi = 1/(4 |wo·m|), turns the normal's density into
//! that of `wi`. GGX draws the normals visible from `wo` (Heitz 2018), as Mitsuba does with its
//! default `sample_visible = true`; Beckmann draws D(m)·cos θm (Walter et al. 2007), where
//! Mitsuba would draw Beckmann's visible normals. Both are unbiased estimators of the same f, so
//! images agree in expectation and differ only in noise.

use super::conductor::ConductorFresnel;
use super::microfacet::{Masking, Microfacet, MicrofacetKind};
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::texture::Texture;

/// The parameters of a rough conductor as a scene describes them.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughConductorDesc {
    /// The microfacet distribution (Mitsuba's default: Beckmann).
    pub distribution: MicrofacetKind,
    /// Roughness α along the local tangent (x).
    pub alpha_u: Texture,
    /// Roughness α along the bitangent (y).
    pub alpha_v: Texture,
    /// Real part of the complex index of refraction (linear sRGB channels; a colour texture).
    pub eta: Texture,
    /// Extinction coefficient (a colour texture).
    pub k: Texture,
    /// A factor on the reflectance (Mitsuba's `specular_reflectance`, default 1).
    pub specular_reflectance: Texture,
    /// The masking–shadowing term: Mitsuba's separable one, or pbrt-v4's height-correlated one
    /// for pbrt scenes.
    pub masking: Masking,
}

/// A rough conductor evaluated at a surface point. One-sided: black when `wo` or `wi` is
/// below the surface.
#[derive(Clone, Debug)]
pub struct RoughConductor {
    distribution: Microfacet,
    fresnel: ConductorFresnel,
    specular_reflectance: Rgb,
    masking: Masking,
}

impl RoughConductor {
    /// A rough conductor with normal distribution `distribution`, Fresnel term `fresnel` and a
    /// `specular_reflectance` factor, with separable masking.
    pub fn new(distribution: Microfacet, fresnel: ConductorFresnel, specular_reflectance: Rgb) -> RoughConductor {
        RoughConductor { distribution, fresnel, specular_reflectance, masking: Masking::Separable }
    }

    /// The same conductor with the masking term `masking`.
    pub fn with_masking(self, masking: Masking) -> RoughConductor {
        RoughConductor { masking, ..self }
    }

    /// Cook–Torrance f(wo, wi) without the cosine; 0 unless both directions are above the
    /// surface.
    pub fn eval(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let Some(m) = (wo + wi).try_normalize() else { return Rgb::BLACK };
        self.f(wo, wi, m)
    }

    fn f(&self, wo: Vec3, wi: Vec3, m: Vec3) -> Rgb {
        let d = &self.distribution;
        let dg = d.d(m) * d.masking(self.masking, wo, wi, m);
        if dg <= 0.0 {
            return Rgb::BLACK;
        }
        self.specular_reflectance * self.fresnel.eval(wo.dot(m)) * (dg / (4.0 * wo.z * wi.z))
    }

    /// Draws a microfacet normal m for `wo` and reflects `wo` about it; `None` when `wo` is
    /// below the surface or the reflection leaves the upper hemisphere.
    pub fn sample(&self, wo: Vec3, _uc: f32, u: Vec2, _mode: TransportMode) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let m = self.distribution.sample(wo, u);
        let wo_m = wo.dot(m);
        if wo_m <= 0.0 {
            return None;
        }
        let wi = 2.0 * wo_m * m - wo;
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.distribution.pdf(wo, m) / (4.0 * wo_m);
        if !(pdf > 0.0) || !pdf.is_finite() {
            return None;
        }
        let flags = BsdfFlags::REFLECTION | BsdfFlags::GLOSSY;
        Some(BsdfSample { wi, f: self.f(wo, wi, m), pdf, flags, eta: 1.0 })
    }

    /// The density of [`Self::sample`]: the normal's density over 4 |wo·m|.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let Some(m) = (wo + wi).try_normalize() else { return 0.0 };
        let wo_m = wo.dot(m);
        if wo_m <= 0.0 {
            return 0.0;
        }
        self.distribution.pdf(wo, m) / (4.0 * wo_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::conductor_presets::CONDUCTOR_PRESETS;
    use crate::sampler::Pcg32;
    use crate::testing::Chi2Test;

    const R: TransportMode = TransportMode::Radiance;

    /// χ² tests in this module (Šidák family): configurations × outgoing directions.
    const FAMILY: usize = 2 * 4 * 3;

    fn configs() -> Vec<(MicrofacetKind, f32, f32)> {
        let mut v = Vec::new();
        for kind in [MicrofacetKind::Ggx, MicrofacetKind::Beckmann] {
            for (ax, ay) in [(0.05, 0.05), (0.3, 0.3), (0.8, 0.8), (0.1, 0.6)] {
                v.push((kind, ax, ay));
            }
        }
        v
    }

    fn outgoing() -> [Vec3; 3] {
        [
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.5, -0.4, 0.6).normalize(),
            // Grazing: cos θo = 0.05.
            Vec3::new(0.6, (1.0f32 - 0.36 - 0.0025).sqrt(), 0.05),
        ]
    }

    fn copper() -> ConductorFresnel {
        let (_, eta, k) = CONDUCTOR_PRESETS.iter().find(|p| p.0 == "Cu").unwrap();
        ConductorFresnel::Complex { eta: Rgb::from(*eta), k: Rgb::from(*k) }
    }

    fn bsdf(kind: MicrofacetKind, ax: f32, ay: f32, fresnel: ConductorFresnel) -> RoughConductor {
        RoughConductor::new(Microfacet::new(kind, ax, ay), fresnel, Rgb::splat(1.0))
    }

    #[test]
    fn sampling_chi2() {
        for (kind, ax, ay) in configs() {
            let b = bsdf(kind, ax, ay, copper());
            for (i, wo) in outgoing().into_iter().enumerate() {
                let name = format!("roughconductor_{kind:?}_{ax}_{ay}_wo{i}");
                // The sharpest lobes need a finer grid to resolve their peak.
                let res = if ax.min(ay) < 0.1 { (41, 81) } else { (21, 41) };
                Chi2Test::spherical(name)
                    .test_count(FAMILY)
                    .samples(200_000)
                    .resolution(res.0, res.1)
                    .run(|u| b.sample(wo, 0.5, u, R).map(|s| s.wi), |wi: Vec3| b.pdf(wo, wi, R))
                    .assert_passed();
            }
        }
    }

    /// sample() agrees with eval() and pdf() for random directions and random numbers.
    #[test]
    fn sample_eval_pdf_consistency() {
        let mut rng = Pcg32::new(17, 0);
        for (kind, ax, ay) in configs() {
            let b = bsdf(kind, ax, ay, copper());
            let mut accepted = 0;
            for _ in 0..5_000 {
                let wo = crate::sampling::sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let u = Vec2::new(rng.next_f32(), rng.next_f32());
                let Some(s) = b.sample(wo, rng.next_f32(), u, R) else { continue };
                accepted += 1;
                assert!(wo.z > 0.0 && s.wi.z > 0.0 && (s.wi.length() - 1.0).abs() < 1e-4);
                assert!(!s.is_specular() && s.eta == 1.0);
                let f = b.eval(wo, s.wi, R);
                let pdf = b.pdf(wo, s.wi, R);
                assert!((pdf - s.pdf).abs() <= 2e-3 * s.pdf, "{kind:?} {ax} {ay}: pdf {pdf} vs {}", s.pdf);
                for c in 0..3 {
                    assert!(
                        (f[c] - s.f[c]).abs() <= 2e-3 * s.f[c].max(1e-6),
                        "{kind:?} {ax} {ay}: f {f:?} vs {:?}",
                        s.f
                    );
                }
            }
            assert!(accepted > 1_000, "{kind:?} {ax} {ay}: only {accepted} samples");
        }
    }

    #[test]
    fn reciprocal_and_one_sided() {
        let mut rng = Pcg32::new(23, 0);
        for (kind, ax, ay) in configs() {
            let b = bsdf(kind, ax, ay, copper());
            for _ in 0..1_000 {
                let a = crate::sampling::sample_cosine_hemisphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let c = crate::sampling::sample_cosine_hemisphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let (f1, f2) = (b.eval(a, c, R), b.eval(c, a, R));
                for ch in 0..3 {
                    assert!((f1[ch] - f2[ch]).abs() <= 1e-4 * f1[ch].max(1e-3), "{f1:?} vs {f2:?}");
                }
                let below = Vec3::new(c.x, c.y, -c.z);
                assert!(b.eval(a, below, R).is_black() && b.pdf(a, below, R) == 0.0);
                assert!(b.eval(below, a, R).is_black() && b.pdf(below, a, R) == 0.0);
                assert!(b.sample(below, 0.5, Vec2::new(rng.next_f32(), rng.next_f32()), R).is_none());
            }
        }
    }

    /// pbrt's height-correlated masking: with visible-normal sampling each sample weighs
    /// f·cos θi/pdf = F·(1 + Λ(wo))/(1 + Λ(wo) + Λ(wi)) (Heitz 2018, eq. 19, with the
    /// correlated G): between the separable form's F·G1(wi) (which also counts the
    /// correlation of the two directions' shadowing as independent) and F; eval agrees with
    /// the sample's f.
    #[test]
    fn height_correlated_masking_weights() {
        let mut rng = Pcg32::new(29, 4);
        for (ax, ay) in [(0.3, 0.3), (0.1, 0.6), (0.8, 0.8)] {
            let d = Microfacet::ggx(ax, ay);
            let b = RoughConductor::new(d, copper(), Rgb::splat(1.0)).with_masking(Masking::HeightCorrelated);
            let separable = RoughConductor::new(d, copper(), Rgb::splat(1.0));
            for _ in 0..2000 {
                let wo = crate::sampling::sample_cosine_hemisphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let Some(s) = b.sample(wo, 0.5, Vec2::new(rng.next_f32(), rng.next_f32()), R) else { continue };
                let m = (wo + s.wi).normalize();
                let f = copper().eval(wo.dot(m));
                let g = (1.0 + d.lambda(wo)) / (1.0 + d.lambda(wo) + d.lambda(s.wi));
                let weight = s.f * (s.wi.z / s.pdf);
                for c in 0..3 {
                    assert!((weight[c] - f[c] * g).abs() <= 1e-3 * f[c], "{ax} {ay}: {weight:?} vs {}", f[c] * g);
                }
                let sep = separable.eval(wo, s.wi, R) * (s.wi.z / s.pdf);
                assert!(weight.g >= sep.g * (1.0 - 1e-4) && weight.g <= f.g * (1.0 + 1e-4), "{weight:?} vs {sep:?}");
                assert!((b.eval(wo, s.wi, R).g - s.f.g).abs() <= 1e-4 * s.f.g);
            }
        }
    }

    /// ∫ f(wo, wi) cos θi dωi by quadrature over (cos θi, φi), from `eval` alone.
    fn albedo_quadrature(b: &RoughConductor, wo: Vec3) -> f64 {
        let (n_t, n_p) = (1000, 400);
        let mut sum = 0f64;
        for i in 0..n_t {
            let ct = (i as f64 + 0.5) / n_t as f64;
            let st = (1.0 - ct * ct).sqrt();
            for j in 0..n_p {
                let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / n_p as f64;
                let wi = Vec3::new((st * phi.cos()) as f32, (st * phi.sin()) as f32, ct as f32);
                sum += b.eval(wo, wi, R).r as f64 * ct;
            }
        }
        sum * (1.0 / n_t as f64) * (2.0 * std::f64::consts::PI / n_p as f64)
    }

    /// The albedo mean(f·cos θi/pdf) never exceeds 1 (+1% for the estimate's noise), with
    /// F = 1 and with copper; and for the wider lobes it matches a quadrature of `eval` (so a
    /// wrong Jacobian, a missing cosine or a sampler/eval mismatch in the weights shows).
    /// With GGX's long tails the single-scattering albedo is well below 1 even at normal
    /// incidence (≈ 0.88 for α = 0.3: the normals beyond 45° reflect below the horizon).
    #[test]
    fn energy() {
        for (kind, ax, ay) in configs() {
            for fresnel in [ConductorFresnel::One, copper()] {
                let b = bsdf(kind, ax, ay, fresnel);
                for (i, wo) in outgoing().into_iter().enumerate() {
                    let mut rng = Pcg32::new(31 + i as u64, 0);
                    let n = 100_000;
                    let mut sum = Rgb::BLACK;
                    for _ in 0..n {
                        let u = Vec2::new(rng.next_f32(), rng.next_f32());
                        if let Some(s) = b.sample(wo, 0.5, u, R) {
                            sum += s.f * s.wi.z / s.pdf;
                        }
                    }
                    let albedo = sum / n as f32;
                    assert!(albedo.max_component() <= 1.01, "{kind:?} {ax} {ay} wo{i} {fresnel:?}: {albedo:?}");
                    if fresnel == ConductorFresnel::One && i < 2 && ax.min(ay) >= 0.1 {
                        let q = albedo_quadrature(&b, wo);
                        assert!(
                            (albedo.r as f64 - q).abs() < 0.01 * q,
                            "{kind:?} {ax} {ay} wo{i}: {albedo:?} vs quadrature {q}"
                        );
                    }
                }
            }
        }
    }
}
