//! Mitsuba 3's `roughplastic`: a Lambertian base under a rough dielectric coating (Weidlich &
//! Wilkie 2007; microfacets after Walter et al. 2007).
//!
//! - Glossy reflection off the coating: `f = F(wo·h) D(h) G(wo, wi, h) / (4 cos θo cos θi)`,
//!   scaled by `specular_reflectance`.
//! - Diffuse base: `f = ρ' / π · T(θo) T(θi) / η²`, with T(θ) the fraction of light from
//!   direction θ that the rough coating transmits and `ρ' = ρ/(1 − R_int)` (or
//!   `ρ/(1 − ρ·R_int)` when `nonlinear`), R_int the coating's diffuse internal reflectance.
//!
//! T and R_int are what Mitsuba precomputes at construction, and lightpath computes the same
//! quantities the same way ([`CoatingTable`]): T(μ) on 64 evenly spaced μ = cos θ in [0, 1]
//! (μ = 0 replaced by 10⁻⁶), each
//! `T(μ) = ∫ Dvis(m; wi) (1 − F(wi·m)) G1(wt, m) dm` over the normals visible from wi, wt the
//! refracted direction (only refraction to the inside counts), by a tensor Gauss–Legendre rule
//! of 32² nodes (128² when η < 1) in the primary sample space of visible-normal sampling;
//! `R_int = 2 · mean_μ(μ · R(μ))` over the same 64 cosines, with R(μ) the same integral of
//! F(wi·m, 1/η)·G1(wr, m) for reflection inside (128² nodes). Lookups interpolate T linearly.
//!
//! Differences to Mitsuba that change noise only: Beckmann normals are sampled in proportion to
//! D(m) cos θm (Mitsuba samples visible Beckmann normals); the table integrals for Beckmann use
//! GGX visible normals of the same α as the proposal, reweighted by the ratio of the two visible
//! densities (smooth, so the quadrature stays accurate), with 64² nodes.
//!
//! Lobe choice as in Mitsuba: specular with probability ∝ `(1 − T(θo))·w`, diffuse ∝
//! `T(θo)·(1 − w)`, w the specular sampling weight (see [`super::plastic`]). Both lobes are
//! reciprocal.

use super::fresnel::fresnel_dielectric;
use super::microfacet::{Microfacet, MicrofacetKind};
use super::plastic::{internal_scattering, specular_sampling_weight};
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use crate::texture::{Texture, TextureContext};
use std::f32::consts::FRAC_1_PI;
use std::sync::Arc;

/// Number of tabulated cosines (Mitsuba's `MI_ROUGH_TRANSMITTANCE_RES`).
pub const TABLE_RES: usize = 64;

/// The rough coating's transmittance T(cos θ) from outside and its diffuse internal
/// reflectance, computed once per (distribution, α, η).
#[derive(Clone, Debug, PartialEq)]
pub struct CoatingTable {
    /// T at cos θ = i/63, i = 0..64.
    pub external_transmittance: [f32; TABLE_RES],
    /// Cosine-weighted hemispherical reflectance of the coating seen from inside.
    pub internal_reflectance: f32,
}

/// Nodes and weights of the n-point Gauss–Legendre rule on [−1, 1] (Newton's method on
/// the Legendre polynomial from the Chebyshev guesses).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-15 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// Refraction of `w` about `m` given the refracted cosine and η_t/η_i's inverse.
fn refract(w: Vec3, m: Vec3, cos_t: f32, eta_ti: f32) -> Vec3 {
    m * (w.dot(m) * eta_ti + cos_t) - w * eta_ti
}

fn reflect(w: Vec3, m: Vec3) -> Vec3 {
    2.0 * w.dot(m) * m - w
}

/// ∫ over the normals visible from `wi` of `g(m)`, by an n×n Gauss–Legendre rule in the
/// primary sample space of GGX visible-normal sampling (reweighted to `d`'s visible normals
/// when `d` is Beckmann).
fn visible_normal_integral(d: &Microfacet, wi: Vec3, rule: &[(f64, f64)], g: impl Fn(Vec3) -> f32) -> f64 {
    let proposal = Microfacet::ggx(d.alpha_x, d.alpha_y);
    let mut sum = 0.0;
    for &(x, wx) in rule {
        for &(y, wy) in rule {
            let u = Vec2::new((0.5 * x + 0.5) as f32, (0.5 * y + 0.5) as f32);
            let m = proposal.sample(wi, u);
            let ratio = match d.kind {
                MicrofacetKind::Ggx => 1.0,
                MicrofacetKind::Beckmann => {
                    let q = proposal.g1(wi, m) * proposal.d(m);
                    if q > 0.0 {
                        d.g1(wi, m) * d.d(m) / q
                    } else {
                        0.0
                    }
                }
            };
            sum += (ratio * g(m)) as f64 * wx * wy * 0.25;
        }
    }
    sum
}

impl CoatingTable {
    /// The table for a coating of distribution `d` and relative index `eta`.
    pub fn new(d: Microfacet, eta: f32) -> CoatingTable {
        let beckmann = d.kind == MicrofacetKind::Beckmann;
        let res = |e: f32| {
            if beckmann {
                64
            } else if e > 1.0 {
                32
            } else {
                128
            }
        };
        let rule_ext = gauss_legendre(res(eta));
        let rule_int = gauss_legendre(if beckmann { 128 } else { res(1.0 / eta) });
        let mut external_transmittance = [0.0; TABLE_RES];
        let mut reflectance_sum = 0.0;
        for (i, t) in external_transmittance.iter_mut().enumerate() {
            let mu = (i as f32 / (TABLE_RES - 1) as f32).max(1e-6);
            let wi = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
            *t = visible_normal_integral(&d, wi, &rule_ext, |m| {
                let (f, cos_t, _, eta_ti) = fresnel_dielectric(wi.dot(m), eta);
                let wt = refract(wi, m, cos_t, eta_ti);
                if wt.z * wi.z >= 0.0 {
                    0.0
                } else {
                    d.g1(wt, m) * (1.0 - f)
                }
            }) as f32;
            let r = visible_normal_integral(&d, wi, &rule_int, |m| {
                let wr = reflect(wi, m);
                if wr.z <= 0.0 {
                    0.0
                } else {
                    d.g1(wr, m) * fresnel_dielectric(wi.dot(m), 1.0 / eta).0
                }
            });
            reflectance_sum += r * mu as f64;
        }
        let internal_reflectance = (2.0 * reflectance_sum / TABLE_RES as f64) as f32;
        CoatingTable { external_transmittance, internal_reflectance }
    }

    /// T(cos θ) by linear interpolation.
    pub fn transmittance(&self, cos_theta: f32) -> f32 {
        let x = cos_theta.clamp(0.0, 1.0) * (TABLE_RES - 1) as f32;
        let i = (x as usize).min(TABLE_RES - 2);
        let t = x - i as f32;
        let v = &self.external_transmittance;
        v[i] * (1.0 - t) + v[i + 1] * t
    }
}

/// Parameters of a `roughplastic` surface; the coating table is computed by [`Self::new`].
#[derive(Clone, Debug, PartialEq)]
pub struct RoughPlasticDesc {
    /// Albedo of the diffuse base, in [0, 1] (Mitsuba default 0.5).
    pub diffuse_reflectance: Texture,
    /// Scale of the coating's glossy reflection (default 1).
    pub specular_reflectance: Texture,
    /// Account for the colour shift of internal scattering (default false).
    pub nonlinear: bool,
    distribution: Microfacet,
    eta: f32,
    table: Arc<CoatingTable>,
}

impl RoughPlasticDesc {
    /// A rough plastic with an isotropic coating of `kind` and roughness `alpha` (Mitsuba
    /// defaults: Beckmann, 0.1) and relative index `eta` (default 1.49/1.000277). Integrates
    /// the coating table (tens of milliseconds).
    pub fn new(
        diffuse_reflectance: Texture,
        specular_reflectance: Texture,
        kind: MicrofacetKind,
        alpha: f32,
        eta: f32,
        nonlinear: bool,
    ) -> RoughPlasticDesc {
        let distribution = Microfacet::new(kind, alpha, alpha);
        let table = Arc::new(CoatingTable::new(distribution, eta));
        RoughPlasticDesc { diffuse_reflectance, specular_reflectance, nonlinear, distribution, eta, table }
    }
    /// The coating's microfacet distribution.
    pub fn distribution(&self) -> Microfacet {
        self.distribution
    }
    /// The relative index of refraction int_ior/ext_ior.
    pub fn eta(&self) -> f32 {
        self.eta
    }
    /// The precomputed coating table.
    pub fn table(&self) -> &CoatingTable {
        &self.table
    }
    /// The BSDF at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> RoughPlastic {
        let w = specular_sampling_weight(&self.diffuse_reflectance, &self.specular_reflectance);
        let rho =
            internal_scattering(self.diffuse_reflectance.eval(ctx), self.table.internal_reflectance, self.nonlinear);
        RoughPlastic {
            diffuse: rho * (1.0 / (self.eta * self.eta)),
            specular: self.specular_reflectance.eval(ctx),
            distribution: self.distribution,
            eta: self.eta,
            specular_sampling_weight: w,
            table: self.table.clone(),
        }
    }
}

/// A rough plastic surface at one point.
#[derive(Clone, Debug)]
pub struct RoughPlastic {
    /// ρ'/η².
    diffuse: Rgb,
    specular: Rgb,
    distribution: Microfacet,
    eta: f32,
    specular_sampling_weight: f32,
    table: Arc<CoatingTable>,
}

impl RoughPlastic {
    fn prob_specular(&self, cos_o: f32) -> f32 {
        let t = self.table.transmittance(cos_o);
        let s = (1.0 - t) * self.specular_sampling_weight;
        let d = t * (1.0 - self.specular_sampling_weight);
        if s + d > 0.0 {
            s / (s + d)
        } else {
            0.0
        }
    }

    /// Glossy coating plus diffuse base, without the cosine.
    pub fn eval(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let h = (wo + wi).normalize();
        let d = &self.distribution;
        let f = fresnel_dielectric(wo.dot(h), self.eta).0;
        let spec = f * d.d(h) * d.g(wo, wi, h) / (4.0 * wo.z * wi.z);
        let diff = FRAC_1_PI * self.table.transmittance(wo.z) * self.table.transmittance(wi.z);
        self.specular * spec + self.diffuse * diff
    }

    /// Picks the coating or the base by `uc`, samples it, and returns the mixture's f and pdf.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let (wi, flags) = if uc < self.prob_specular(wo.z) {
            let m = self.distribution.sample(wo, u);
            (reflect(wo, m), BsdfFlags::REFLECTION | BsdfFlags::GLOSSY)
        } else {
            (sample_cosine_hemisphere(u), BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE)
        };
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wo, wi, mode);
        (pdf > 0.0).then(|| BsdfSample { wi, f: self.eval(wo, wi, mode), pdf, flags, eta: 1.0 })
    }

    /// The mixture pdf of both lobes.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let p_spec = self.prob_specular(wo.z);
        let h = (wo + wi).normalize();
        let wo_h = wo.dot(h);
        let spec = if wo_h > 0.0 { self.distribution.pdf(wo, h) / (4.0 * wo_h) } else { 0.0 };
        p_spec * spec + (1.0 - p_spec) * cosine_hemisphere_pdf(wi.z)
    }

    /// A glossy and a diffuse reflection lobe.
    pub fn flags(&self) -> BsdfFlags {
        BsdfFlags::REFLECTION | BsdfFlags::GLOSSY | BsdfFlags::DIFFUSE
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::fresnel::fresnel_diffuse_reflectance;
    use crate::bsdf::testutil::{
        albedo, assert_sample_matches_pdf, check_consistency, check_reciprocity, grazing_wos, min_channel,
    };

    const R: TransportMode = TransportMode::Radiance;
    /// χ² tests in this module (Šidák family).
    const FAMILY: usize = 8;

    fn desc(kind: MicrofacetKind, alpha: f32, rho: f32, nonlinear: bool) -> RoughPlasticDesc {
        RoughPlasticDesc::new(Texture::value(rho), Texture::value(1.0), kind, alpha, 1.49 / 1.000277, nonlinear)
    }

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        for n in [5, 32, 128] {
            let r = gauss_legendre(n);
            let w: f64 = r.iter().map(|p| p.1).sum();
            let x4: f64 = r.iter().map(|p| p.0.powi(4) * p.1).sum();
            assert!((w - 2.0).abs() < 1e-12 && (x4 - 0.4).abs() < 1e-12, "n {n}: {w} {x4}");
        }
    }

    /// A smooth coating's table tends to the Fresnel transmittance and the diffuse Fresnel
    /// reflectance; T is in [0, 1] and falls to ~0 at grazing incidence.
    #[test]
    fn table_limits() {
        for kind in [MicrofacetKind::Ggx, MicrofacetKind::Beckmann] {
            let t = CoatingTable::new(Microfacet::new(kind, 0.001, 0.001), 1.5);
            for (i, &v) in t.external_transmittance.iter().enumerate().skip(8) {
                let mu = i as f32 / 63.0;
                let expect = 1.0 - fresnel_dielectric(mu, 1.5).0;
                assert!((v - expect).abs() < 2e-3, "{kind:?} T({mu}) = {v}, smooth {expect}");
            }
            // The 64-point mean is a coarse rule: compare with the fit loosely.
            let fdr = fresnel_diffuse_reflectance(1.0 / 1.5);
            assert!((t.internal_reflectance - fdr).abs() < 0.03, "{kind:?} R_int {} vs {fdr}", t.internal_reflectance);
            let rough = CoatingTable::new(Microfacet::new(kind, 0.5, 0.5), 1.5);
            assert!(rough.external_transmittance.iter().all(|&v| (0.0..=1.0).contains(&v)));
            // Rough coatings still transmit at grazing incidence (the visible facets face wi).
            assert!(rough.external_transmittance[63] > 0.9 && rough.external_transmittance[0] > 0.3);
            assert!(t.external_transmittance[0] < 0.05);
        }
    }

    #[test]
    fn sampling_chi2() {
        let mut i = 0;
        for (kind, alpha, wos) in [
            (MicrofacetKind::Ggx, 0.15, vec![0, 2, 3]),
            (MicrofacetKind::Ggx, 0.6, vec![1]),
            (MicrofacetKind::Beckmann, 0.1, vec![0, 2, 3]),
            (MicrofacetKind::Beckmann, 0.5, vec![1]),
        ] {
            let b = desc(kind, alpha, 0.5, false).evaluate(&TextureContext::default());
            let all = grazing_wos();
            for k in wos {
                let wo = all[k];
                assert_sample_matches_pdf(
                    &format!("roughplastic_{i}"),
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
        for (kind, alpha, nl) in [(MicrofacetKind::Ggx, 0.2, true), (MicrofacetKind::Beckmann, 0.05, false)] {
            let d = RoughPlasticDesc::new(
                Texture::Constant(Rgb::new(0.2, 0.5, 0.9)),
                Texture::value(1.0),
                kind,
                alpha,
                1.7,
                nl,
            );
            let b = d.evaluate(&TextureContext::default());
            check_consistency(
                |wo, uc, u| b.sample(wo, uc, u, R),
                |wo, wi| b.eval(wo, wi, R),
                |wo, wi| b.pdf(wo, wi, R),
            );
            check_reciprocity(|wo, wi| b.eval(wo, wi, R));
        }
    }

    /// White rough plastic keeps albedo ≤ 1 (+1%). The model loses energy with roughness (the
    /// coating is single-scattering, and the masking in R_int lowers the internal bounces), so
    /// it is close to 1 only for a nearly smooth coating away from grazing incidence.
    #[test]
    fn energy() {
        for (kind, alpha) in [(MicrofacetKind::Ggx, 0.05), (MicrofacetKind::Ggx, 0.5), (MicrofacetKind::Beckmann, 0.3)]
        {
            for nl in [false, true] {
                let b = desc(kind, alpha, 1.0, nl).evaluate(&TextureContext::default());
                for wo in grazing_wos() {
                    let a = albedo(wo, |wo, uc, u| b.sample(wo, uc, u, R));
                    assert!(a.max_component() <= 1.01, "{kind:?} α {alpha}: albedo {a:?} at {wo}");
                    if wo.z > 0.5 && alpha <= 0.05 {
                        assert!(min_channel(a) > 0.9, "{kind:?} α {alpha}: albedo {a:?} at {wo}");
                    }
                }
            }
        }
    }
}
