//! Mitsuba 3's `principled`: the Disney BRDF (Burley 2012, "Physically Based Shading at
//! Disney"; Burley 2015, "Extending the Disney BRDF to a BSDF with Integrated Subsurface
//! Scattering") in Mitsuba's parameterisation, without specular transmission (`spec_trans`
//! must be 0; the loader rejects other values).
//!
//! With `brdf = 1 − metallic`, base colour C, θo/θi the angles of `wo`/`wi`, h the half vector
//! and θd the angle between h and either direction, f (without the cosine) is the sum of:
//!
//! - **main specular**: `F_p · D · G / (4 cos θo cos θi)` with anisotropic GGX
//!   (α = max(0.001, r²/a), max(0.001, r²·a) along local x/y, a = √(1 − 0.9·anisotropic)) and
//!   separable Smith G; `F_p = (1−metallic)(1−spec_tint)·F_dielectric(wo·h, η)
//!   + metallic·Schlick(C) + (1−metallic)·spec_tint·Schlick(C/lum(C)·R0(η))` with
//!   R0(η) = ((η−1)/(η+1))²;
//! - **clearcoat** (when clearcoat > 0): `0.25·clearcoat · Schlick(0.04) · D_GTR1(h) · G`, GTR1
//!   of α = lerp(0.1, 0.001, clearcoat_gloss) and Smith-GGX G of α = 0.25. Mitsuba's value for
//!   this lobe carries no 1/(4 cos θo cos θi) factor, unlike Burley's; kept as Mitsuba has it;
//! - **diffuse**: `brdf · C/π · lerp(f_d + f_retro, f_ss, flatness)` with Schlick weights
//!   Fo, Fi = (1 − cos)⁵, `f_d = (1 − Fo/2)(1 − Fi/2)`, `R_r = 2·roughness·cos²θd`,
//!   `f_retro = R_r (Fo + Fi + Fo Fi (R_r − 1))` and the Hanrahan–Krueger-like
//!   `f_ss = 1.25 (F_ss (1/(cos θo + cos θi) − 0.5) + 0.5)`, `F_ss = (1 + (R_r/2 − 1) Fo)(1 + (R_r/2 − 1) Fi)`;
//! - **sheen** (when brdf > 0): `sheen · (1−metallic) · (1 − cos θd)⁵ · lerp(1, C/lum(C), sheen_tint)`.
//!
//! Schlick(R0) at cosine c is `R0 + (1 − R0)(1 − c)⁵` when η > 1, and uses the refracted cosine
//! when η < 1 (Mitsuba's `calc_schlick`).
//!
//! Sampling: lobe probabilities ∝ `main_specular_sampling_rate`,
//! `0.25·clearcoat·clearcoat_sampling_rate` and `brdf·diffuse_reflectance_sampling_rate`,
//! normalised; GGX visible normals, GTR1 normals ∝ D·cos θ, and a cosine-weighted hemisphere;
//! the pdf is the mixture of the three. Reflection-only and one-sided (without transmission,
//! Mitsuba's lobes are zero from behind). All lobes are reciprocal. The model is not
//! energy-bounded in general: the diffuse, retro-reflection and sheen terms are not coupled to
//! the specular energy.

use super::fresnel::fresnel_dielectric;
use super::microfacet::Microfacet;
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use crate::texture::{Texture, TextureContext};
use std::f32::consts::{FRAC_1_PI, PI};

/// Parameters of a `principled` surface (Mitsuba names and defaults).
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipledDesc {
    /// Base colour (default 0.5).
    pub base_color: Texture,
    /// Roughness of the main specular lobe (default 0.5).
    pub roughness: Texture,
    /// Degree of anisotropy (default 0).
    pub anisotropic: Texture,
    /// Metallic blend (default 0).
    pub metallic: Texture,
    /// Tint of the dielectric reflection towards the base colour (default 0).
    pub spec_tint: Texture,
    /// Sheen weight (default 0).
    pub sheen: Texture,
    /// Tint of the sheen towards the base colour (default 0).
    pub sheen_tint: Texture,
    /// Blend from the diffuse to the fake-subsurface response (default 0).
    pub flatness: Texture,
    /// Clearcoat weight (default 0).
    pub clearcoat: Texture,
    /// Clearcoat glossiness (default 0).
    pub clearcoat_gloss: Texture,
    /// Relative index of refraction of the dielectric specular lobe (default from
    /// specular = 0.5: η = 2/(1 − √(0.08·specular)) − 1 ≈ 1.5).
    pub eta: f32,
    /// Weight of the diffuse lobe in sampling (default 1).
    pub diffuse_reflectance_sampling_rate: f32,
    /// Weight of the main specular lobe in sampling (default 1).
    pub main_specular_sampling_rate: f32,
    /// Weight of the clearcoat lobe in sampling (default 1).
    pub clearcoat_sampling_rate: f32,
}

impl PrincipledDesc {
    /// Mitsuba's defaults.
    pub fn mitsuba_default() -> PrincipledDesc {
        PrincipledDesc {
            base_color: Texture::value(0.5),
            roughness: Texture::value(0.5),
            anisotropic: Texture::value(0.0),
            metallic: Texture::value(0.0),
            spec_tint: Texture::value(0.0),
            sheen: Texture::value(0.0),
            sheen_tint: Texture::value(0.0),
            flatness: Texture::value(0.0),
            clearcoat: Texture::value(0.0),
            clearcoat_gloss: Texture::value(0.0),
            eta: eta_from_specular(0.5),
            diffuse_reflectance_sampling_rate: 1.0,
            main_specular_sampling_rate: 1.0,
            clearcoat_sampling_rate: 1.0,
        }
    }

    /// The BSDF at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> Principled {
        let roughness = self.roughness.eval_f32(ctx);
        let anisotropic = self.anisotropic.eval_f32(ctx);
        let r2 = roughness * roughness;
        let aspect = (1.0 - 0.9 * anisotropic).sqrt();
        let spec = Microfacet::ggx((r2 / aspect).max(0.001), (r2 * aspect).max(0.001));
        Principled {
            base_color: self.base_color.eval(ctx),
            roughness,
            metallic: self.metallic.eval_f32(ctx),
            spec_tint: self.spec_tint.eval_f32(ctx),
            sheen: self.sheen.eval_f32(ctx),
            sheen_tint: self.sheen_tint.eval_f32(ctx),
            flatness: self.flatness.eval_f32(ctx),
            clearcoat: self.clearcoat.eval_f32(ctx),
            clearcoat_alpha: lerp(0.1, 0.001, self.clearcoat_gloss.eval_f32(ctx)),
            eta: self.eta,
            spec,
            rates: [
                self.diffuse_reflectance_sampling_rate,
                self.main_specular_sampling_rate,
                self.clearcoat_sampling_rate,
            ],
        }
    }
}

/// Mitsuba's mapping of the `specular` parameter to η: 2/(1 − √(0.08·specular)) − 1.
pub fn eta_from_specular(specular: f32) -> f32 {
    2.0 / (1.0 - (0.08 * specular).sqrt()) - 1.0
}

fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

/// (1 − c)⁵ for c clamped to [0, 1].
fn schlick_weight(c: f32) -> f32 {
    let m = (1.0 - c).clamp(0.0, 1.0);
    m * m * m * m * m
}

/// Schlick's Fresnel for reflectance `r0` at microfacet cosine `cos_i` (≥ 0, outside) of an
/// interface of index `eta`: the incident cosine when η > 1, the refracted one when η < 1.
fn schlick(r0: f32, cos_i: f32, eta: f32) -> f32 {
    let w = if eta > 1.0 {
        schlick_weight(cos_i.abs())
    } else {
        let cos_t_sq = 1.0 - (1.0 - cos_i * cos_i) / (eta * eta);
        schlick_weight(cos_t_sq.max(0.0).sqrt())
    };
    r0 + (1.0 - r0) * w
}

/// Smith masking of GGX of roughness α, isotropic (for the clearcoat).
fn smith_ggx1(v: Vec3, h: Vec3, alpha: f32) -> f32 {
    if v.dot(h) * v.z <= 0.0 {
        return 0.0;
    }
    if v.z == 1.0 {
        return 1.0;
    }
    let c2 = v.z * v.z;
    let tan2 = (1.0 - c2) / c2;
    2.0 / (1.0 + (1.0 + alpha * alpha * tan2).sqrt())
}

/// Burley's GTR1 ("generalised Trowbridge–Reitz", γ = 1) normal distribution.
#[derive(Clone, Copy, Debug)]
struct Gtr1 {
    alpha: f32,
}

impl Gtr1 {
    fn d(&self, m: Vec3) -> f32 {
        let a2 = self.alpha * self.alpha;
        let r = (a2 - 1.0) / (PI * a2.ln() * (1.0 + (a2 - 1.0) * m.z * m.z));
        if r * m.z > 1e-20 {
            r
        } else {
            0.0
        }
    }
    /// D(m)·cos θm.
    fn pdf(&self, m: Vec3) -> f32 {
        if m.z < 0.0 {
            0.0
        } else {
            m.z * self.d(m)
        }
    }
    fn sample(&self, u: Vec2) -> Vec3 {
        let (sin_phi, cos_phi) = (2.0 * PI * u.x).sin_cos();
        let a2 = self.alpha * self.alpha;
        let cos2 = (1.0 - a2.powf(1.0 - u.y)) / (1.0 - a2);
        let sin_t = (1.0 - cos2).max(0.0).sqrt();
        Vec3::new(cos_phi * sin_t, sin_phi * sin_t, cos2.max(0.0).sqrt())
    }
}

/// A principled surface at one point.
#[derive(Clone, Debug)]
pub struct Principled {
    base_color: Rgb,
    roughness: f32,
    metallic: f32,
    spec_tint: f32,
    sheen: f32,
    sheen_tint: f32,
    flatness: f32,
    clearcoat: f32,
    clearcoat_alpha: f32,
    eta: f32,
    spec: Microfacet,
    /// Sampling rates: diffuse, main specular, clearcoat.
    rates: [f32; 3],
}

fn reflect(w: Vec3, m: Vec3) -> Vec3 {
    2.0 * w.dot(m) * m - w
}

impl Principled {
    /// Normalised lobe probabilities (diffuse, specular, clearcoat).
    fn lobe_probabilities(&self) -> [f32; 3] {
        let d = (1.0 - self.metallic) * self.rates[0];
        let s = self.rates[1];
        let c = 0.25 * self.clearcoat * self.rates[2];
        let t = d + s + c;
        if t > 0.0 {
            [d / t, s / t, c / t]
        } else {
            [0.0; 3]
        }
    }

    /// C/lum(C), or white for a black base.
    fn tint(&self) -> Rgb {
        let lum = self.base_color.luminance();
        if lum > 0.0 {
            self.base_color * (1.0 / lum)
        } else {
            Rgb::splat(1.0)
        }
    }

    /// All lobes, without the cosine.
    pub fn eval(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> Rgb {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let h = (wo + wi).normalize();
        let (cos_oh, cos_ih) = (wo.dot(h), wi.dot(h));
        if cos_oh <= 0.0 || cos_ih <= 0.0 {
            return Rgb::BLACK;
        }
        let mut value = Rgb::BLACK;
        let m = self.metallic;
        // Main specular reflection.
        let f_diel = fresnel_dielectric(cos_oh, self.eta).0;
        if f_diel > 0.0 {
            let r0 = ((self.eta - 1.0) / (self.eta + 1.0)).powi(2);
            let c = self.base_color;
            let metal = Rgb::new(
                schlick(c.r, cos_oh, self.eta),
                schlick(c.g, cos_oh, self.eta),
                schlick(c.b, cos_oh, self.eta),
            );
            let t = self.tint() * r0;
            let tinted = Rgb::new(
                schlick(t.r, cos_oh, self.eta),
                schlick(t.g, cos_oh, self.eta),
                schlick(t.b, cos_oh, self.eta),
            );
            let f = Rgb::splat((1.0 - m) * (1.0 - self.spec_tint) * f_diel)
                + metal * m
                + tinted * ((1.0 - m) * self.spec_tint);
            value += f * (self.spec.d(h) * self.spec.g(wo, wi, h) / (4.0 * wo.z * wi.z));
        }
        // Clearcoat.
        if self.clearcoat > 0.0 {
            let f = schlick(0.04, cos_oh, self.eta);
            let d = Gtr1 { alpha: self.clearcoat_alpha }.d(h);
            let g = smith_ggx1(wo, h, 0.25) * smith_ggx1(wi, h, 0.25);
            value += Rgb::splat(0.25 * self.clearcoat * f * d * g);
        }
        // Diffuse, retro-reflection, fake subsurface and sheen.
        let brdf = 1.0 - m;
        if brdf > 0.0 {
            let (fo, fi) = (schlick_weight(wo.z), schlick_weight(wi.z));
            let f_diff = (1.0 - 0.5 * fo) * (1.0 - 0.5 * fi);
            let rr = 2.0 * self.roughness * cos_ih * cos_ih;
            let f_retro = rr * (fo + fi + fo * fi * (rr - 1.0));
            let fss90 = 0.5 * rr;
            let fss = lerp(1.0, fss90, fo) * lerp(1.0, fss90, fi);
            let f_ss = 1.25 * (fss * (1.0 / (wo.z + wi.z) - 0.5) + 0.5);
            let lobe = lerp(f_diff + f_retro, f_ss, self.flatness);
            value += self.base_color * (brdf * FRAC_1_PI * lobe);
            if self.sheen > 0.0 {
                let fd = schlick_weight(cos_ih);
                let c_sheen = Rgb::splat(1.0 - self.sheen_tint) + self.tint() * self.sheen_tint;
                value += c_sheen * (self.sheen * brdf * fd);
            }
        }
        value
    }

    /// Picks a lobe by `uc` and samples it; f and pdf are those of the whole mixture.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let [p_d, _, p_c] = self.lobe_probabilities();
        let (wi, flags) = if uc < p_d {
            (sample_cosine_hemisphere(u), BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE)
        } else if uc < p_d + p_c {
            let m = Gtr1 { alpha: self.clearcoat_alpha }.sample(u);
            (reflect(wo, m), BsdfFlags::REFLECTION | BsdfFlags::GLOSSY)
        } else {
            let m = self.spec.sample(wo, u);
            (reflect(wo, m), BsdfFlags::REFLECTION | BsdfFlags::GLOSSY)
        };
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wo, wi, mode);
        (pdf > 0.0).then(|| BsdfSample { wi, f: self.eval(wo, wi, mode), pdf, flags, eta: 1.0 })
    }

    /// The mixture pdf of the three lobes.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let [p_d, p_s, p_c] = self.lobe_probabilities();
        let mut pdf = p_d * cosine_hemisphere_pdf(wi.z);
        let h = (wo + wi).normalize();
        let (cos_oh, cos_ih) = (wo.dot(h), wi.dot(h));
        if cos_oh > 0.0 && cos_ih > 0.0 {
            let jacobian = 1.0 / (4.0 * cos_ih);
            pdf += p_s * self.spec.pdf(wo, h) * jacobian;
            if p_c > 0.0 {
                pdf += p_c * Gtr1 { alpha: self.clearcoat_alpha }.pdf(h) * jacobian;
            }
        }
        pdf
    }

    /// Diffuse and glossy reflection lobes.
    pub fn flags(&self) -> BsdfFlags {
        BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE | BsdfFlags::GLOSSY
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::testutil::{albedo, assert_sample_matches_pdf, check_consistency, check_reciprocity, grazing_wos};

    const R: TransportMode = TransportMode::Radiance;
    /// χ² tests in this module (Šidák family).
    const FAMILY: usize = 10;

    fn configs() -> Vec<(&'static str, PrincipledDesc)> {
        let d = PrincipledDesc::mitsuba_default;
        vec![
            ("default", d()),
            (
                "metal",
                PrincipledDesc {
                    metallic: Texture::value(1.0),
                    roughness: Texture::value(0.3),
                    base_color: Texture::Constant(Rgb::new(0.9, 0.6, 0.3)),
                    ..d()
                },
            ),
            (
                "clearcoat",
                PrincipledDesc {
                    clearcoat: Texture::value(1.0),
                    clearcoat_gloss: Texture::value(0.7),
                    roughness: Texture::value(0.6),
                    ..d()
                },
            ),
            (
                "sheen",
                PrincipledDesc {
                    sheen: Texture::value(1.0),
                    sheen_tint: Texture::value(0.5),
                    flatness: Texture::value(0.5),
                    spec_tint: Texture::value(0.5),
                    base_color: Texture::Constant(Rgb::new(0.8, 0.2, 0.1)),
                    ..d()
                },
            ),
            (
                "aniso",
                PrincipledDesc {
                    anisotropic: Texture::value(0.8),
                    roughness: Texture::value(0.4),
                    metallic: Texture::value(0.5),
                    ..d()
                },
            ),
        ]
    }

    #[test]
    fn sampling_chi2() {
        let mut i = 0;
        for (name, d) in configs() {
            let b = d.evaluate(&TextureContext::default());
            let wos = grazing_wos();
            for wo in [wos[1], wos[3]] {
                assert_sample_matches_pdf(
                    &format!("principled_{name}_{i}"),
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
        for (_, d) in configs() {
            let b = d.evaluate(&TextureContext::default());
            check_consistency(
                |wo, uc, u| b.sample(wo, uc, u, R),
                |wo, wi| b.eval(wo, wi, R),
                |wo, wi| b.pdf(wo, wi, R),
            );
            check_reciprocity(|wo, wi| b.eval(wo, wi, R));
        }
    }

    /// Energy only where the model is bounded: a pure metal (metallic = 1: GGX with Schlick
    /// Fresnel ≤ 1, single scattering). Diffuse + retro + sheen are not coupled to the
    /// specular and can exceed 1.
    #[test]
    fn metal_energy() {
        for r in [0.1, 0.5, 1.0] {
            let d = PrincipledDesc {
                metallic: Texture::value(1.0),
                roughness: Texture::value(r),
                base_color: Texture::value(1.0),
                ..PrincipledDesc::mitsuba_default()
            };
            let b = d.evaluate(&TextureContext::default());
            for wo in grazing_wos() {
                let a = albedo(wo, |wo, uc, u| b.sample(wo, uc, u, R));
                assert!(a.max_component() <= 1.01, "roughness {r}: albedo {a:?} at {wo}");
            }
        }
    }

    #[test]
    fn specular_parameter_maps_to_eta() {
        assert!((eta_from_specular(0.5) - 1.5).abs() < 1e-6);
        let d = PrincipledDesc::mitsuba_default().evaluate(&TextureContext::default());
        assert!(d.eval(-Vec3::Z, Vec3::Z, R).is_black() && d.pdf(Vec3::Z, -Vec3::Z, R) == 0.0);
    }

    /// GTR1 is normalised: ∫ D cos θ dω = 1.
    #[test]
    fn gtr1_normalised() {
        for alpha in [0.1f32, 0.03] {
            let g = Gtr1 { alpha };
            let n = 200_000;
            let s: f64 = (0..n)
                .map(|i| {
                    let c = (i as f64 + 0.5) / n as f64;
                    g.pdf(Vec3::new((1.0 - c * c).sqrt() as f32, 0.0, c as f32)) as f64 * 2.0 * std::f64::consts::PI
                        / n as f64
                })
                .sum();
            assert!((s - 1.0).abs() < 2e-3, "alpha {alpha}: {s}");
        }
    }
}
