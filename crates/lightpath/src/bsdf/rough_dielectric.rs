//! A rough dielectric interface (Mitsuba's `roughdielectric`): the microfacet model of
//! Walter, Marschner, Li and Torrance 2007, "Microfacet Models for Refraction through Rough
//! Surfaces" (EGSR), with GGX or Beckmann normals and Smith masking (Mitsuba's separable form, or
//! pbrt-v4's height-correlated one for pbrt's `dielectric`).
//!
//! With η_o the index on the side of `wo`, η_i the index on the side of `wi`, and the
//! generalised half vector `m ∝ ±(η_o wo + η_i wi)` turned into the upper hemisphere
//! (Walter eq. 16; for reflection η_o = η_i and m ∝ wo + wi, eq. 13), the BSDF without the
//! cosine is
//!
//! ```text
//! reflection:   f = F(wo·m) D(m) G(wo, wi, m) / (4 |cos θo| |cos θi|)                  (eq. 20)
//! refraction:   f = (1 − F(wo·m)) D(m) G(wo, wi, m) η_i² |wo·m| |wi·m|
//!                   / (|cos θo| |cos θi| (η_o wo·m + η_i wi·m)²) · s                     (eq. 21)
//! ```
//!
//! where `s` is 1 for importance and (η_o/η_i)² for radiance: radiance crossing into a denser
//! medium is compressed by (η_i/η_o)², so the radiance BTDF is the adjoint of the importance
//! one, and `f_rad(wo, wi)/η_o² = f_rad(wi, wo)/η_i²` (Veach 1997, thesis §5.2).
//!
//! Sampling draws m from the distribution seen from `wo` (its visible normals for GGX,
//! D(m) cos θm for Beckmann; with `wo` inside, from `−wo`, so the model is symmetric with η
//! inverted), picks reflection with probability F(wo·m) and refraction otherwise, and maps m
//! to `wi` with the Jacobians dωm/dωi = 1/(4 |wi·m|) (eq. 14) and
//! η_i² |wi·m| / (η_o wo·m + η_i wi·m)² (eq. 17).

use super::dielectric::{inside_index, DEFAULT_EXT_IOR, DEFAULT_INT_IOR};
use super::fresnel::fresnel_dielectric;
use super::microfacet::{Masking, Microfacet, MicrofacetKind};
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::spectrum::Dispersion;
use crate::texture::{Texture, TextureContext};
use std::sync::Arc;

/// Parameters of a rough dielectric (Mitsuba's `roughdielectric`), with Mitsuba's names.
#[derive(Clone, Debug, PartialEq)]
pub struct RoughDielectricDesc {
    /// The microfacet distribution (Mitsuba's default: Beckmann).
    pub distribution: MicrofacetKind,
    /// Roughness along the tangent (`alpha_u`, or `alpha` for both; Mitsuba's default 0.1).
    pub alpha_u: Texture,
    /// Roughness along the bitangent (`alpha_v`).
    pub alpha_v: Texture,
    /// Index of refraction on the inside (the side opposite the normal).
    pub int_ior: f32,
    /// Index of refraction on the outside (the side the normal points to).
    pub ext_ior: f32,
    /// Tint of the reflected light (physically 1).
    pub specular_reflectance: Texture,
    /// Tint of the refracted light (physically 1).
    pub specular_transmittance: Texture,
    /// The masking–shadowing term: Mitsuba's separable one, or pbrt-v4's height-correlated one
    /// for pbrt scenes.
    pub masking: Masking,
    /// The inside's index by wavelength, for glass that disperses light: used for paths that
    /// have fixed a wavelength ([`crate::spectrum`]), `int_ior` for the others.
    pub dispersion: Option<Arc<Dispersion>>,
}

impl Default for RoughDielectricDesc {
    /// Mitsuba's defaults: Beckmann of roughness 0.1, BK7 in air, untinted.
    fn default() -> RoughDielectricDesc {
        RoughDielectricDesc {
            distribution: MicrofacetKind::Beckmann,
            alpha_u: Texture::value(0.1),
            alpha_v: Texture::value(0.1),
            int_ior: DEFAULT_INT_IOR,
            ext_ior: DEFAULT_EXT_IOR,
            specular_reflectance: Texture::value(1.0),
            specular_transmittance: Texture::value(1.0),
            masking: Masking::Separable,
            dispersion: None,
        }
    }
}

impl RoughDielectricDesc {
    /// The BSDF with its textures evaluated at `ctx` (roughness as scalars, Mitsuba's `eval_1`).
    pub fn evaluate(&self, ctx: &TextureContext) -> RoughDielectric {
        RoughDielectric::new(
            Microfacet::new(self.distribution, self.alpha_u.eval_f32(ctx), self.alpha_v.eval_f32(ctx)),
            inside_index(self.int_ior, &self.dispersion, ctx) / self.ext_ior,
            self.specular_reflectance.eval(ctx),
            self.specular_transmittance.eval(ctx),
        )
        .with_masking(self.masking)
    }
}

/// A rough interface of relative index η = η_inside/η_outside (η ≠ 1).
#[derive(Clone, Debug)]
pub struct RoughDielectric {
    distr: Microfacet,
    eta: f32,
    reflectance: Rgb,
    transmittance: Rgb,
    masking: Masking,
}

/// The configuration of a pair of directions: which lobe, the (upper-hemisphere) microfacet
/// normal, and η_i/η_o.
struct HalfVector {
    reflect: bool,
    m: Vec3,
    /// η on the side of `wi` over η on the side of `wo` (1 for reflection).
    eta: f32,
}

impl RoughDielectric {
    /// An interface with microfacet distribution `distr`, relative index `eta` =
    /// η_inside/η_outside and reflection and transmission tints.
    pub fn new(distr: Microfacet, eta: f32, reflectance: Rgb, transmittance: Rgb) -> RoughDielectric {
        RoughDielectric { distr, eta, reflectance, transmittance, masking: Masking::Separable }
    }

    /// The same interface with the masking term `masking`.
    pub fn with_masking(self, masking: Masking) -> RoughDielectric {
        RoughDielectric { masking, ..self }
    }

    /// The generalised half vector of (wo, wi), or `None` where no microfacet can connect
    /// them: a direction in the tangent plane, a degenerate half vector, or a microfacet seen
    /// from behind by either direction (it must face `wo` and `wi` from their own sides).
    fn half_vector(&self, wo: Vec3, wi: Vec3) -> Option<HalfVector> {
        if wo.z == 0.0 || wi.z == 0.0 {
            return None;
        }
        let reflect = wo.z * wi.z > 0.0;
        let eta = if reflect {
            1.0
        } else if wo.z > 0.0 {
            self.eta
        } else {
            1.0 / self.eta
        };
        let h = wo + eta * wi;
        let len_sq = h.length_squared();
        if len_sq == 0.0 || !len_sq.is_finite() {
            return None;
        }
        let mut m = h / len_sq.sqrt();
        if m.z < 0.0 {
            m = -m;
        }
        if m.z <= 0.0 || wo.dot(m) * wo.z <= 0.0 || wi.dot(m) * wi.z <= 0.0 {
            return None;
        }
        Some(HalfVector { reflect, m, eta })
    }

    /// `wo` turned into the upper hemisphere, from where microfacet normals are sampled.
    fn upper(wo: Vec3) -> Vec3 {
        if wo.z < 0.0 {
            -wo
        } else {
            wo
        }
    }

    /// f(wo, wi) without the cosine; `mode` decides the 1/η² factor of refraction.
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        let Some(HalfVector { reflect, m, eta }) = self.half_vector(wo, wi) else {
            return Rgb::BLACK;
        };
        let d = self.distr.d(m);
        if d == 0.0 {
            return Rgb::BLACK;
        }
        let (cos_om, cos_im) = (wo.dot(m), wi.dot(m));
        let f = fresnel_dielectric(cos_om, self.eta).0;
        let g = self.distr.masking(self.masking, wo, wi, m);
        let cos_o_cos_i = (wo.z * wi.z).abs();
        if reflect {
            self.reflectance * (f * d * g / (4.0 * cos_o_cos_i))
        } else {
            let denom = cos_om + eta * cos_im;
            let scale = match mode {
                TransportMode::Radiance => 1.0 / (eta * eta),
                TransportMode::Importance => 1.0,
            };
            let v = (1.0 - f) * d * g * eta * eta * (cos_om * cos_im).abs() / (cos_o_cos_i * denom * denom);
            self.transmittance * (v * scale)
        }
    }

    /// The solid-angle density with which [`Self::sample`] returns `wi`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> f32 {
        let Some(HalfVector { reflect, m, eta }) = self.half_vector(wo, wi) else {
            return 0.0;
        };
        let pdf_m = self.distr.pdf(Self::upper(wo), m);
        let (cos_om, cos_im) = (wo.dot(m), wi.dot(m));
        let f = fresnel_dielectric(cos_om, self.eta).0;
        if reflect {
            pdf_m * f / (4.0 * cos_im.abs())
        } else {
            let denom = cos_om + eta * cos_im;
            pdf_m * (1.0 - f) * eta * eta * cos_im.abs() / (denom * denom)
        }
    }

    /// Samples a microfacet normal seen from `wo`, then reflection about it with probability
    /// F(wo·m) or refraction through it; `None` when the microfacet faces away from `wo` or
    /// the scattered direction ends on the wrong side of the macro-surface (both are masked).
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let m = self.distr.sample(Self::upper(wo), u);
        let cos_om = wo.dot(m);
        if cos_om * wo.z <= 0.0 {
            return None;
        }
        let (f, cos_t, eta_it, eta_ti) = fresnel_dielectric(cos_om, self.eta);
        let (wi, flags, eta) = if uc < f {
            let wi = 2.0 * cos_om * m - wo;
            if wi.z * wo.z <= 0.0 {
                return None;
            }
            (wi, BsdfFlags::REFLECTION | BsdfFlags::GLOSSY, 1.0)
        } else {
            // Refraction through m (Walter eq. 40), cos_t carrying the far side's sign.
            let wi = (eta_ti * cos_om + cos_t) * m - eta_ti * wo;
            if wi.z * wo.z >= 0.0 {
                return None;
            }
            (wi, BsdfFlags::TRANSMISSION | BsdfFlags::GLOSSY, eta_it)
        };
        let wi = wi.normalize();
        let pdf = self.pdf(wo, wi, mode);
        if !(pdf > 0.0) || !pdf.is_finite() {
            return None;
        }
        Some(BsdfSample { wi, f: self.eval(wo, wi, mode), pdf, flags, eta })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::sampling::sample_uniform_sphere;
    use crate::testing::Chi2Test;

    const R: TransportMode = TransportMode::Radiance;
    const I: TransportMode = TransportMode::Importance;

    /// The χ² tests below (Šidák family).
    const FAMILY: usize = 16;

    fn glass(kind: MicrofacetKind, ax: f32, ay: f32, eta: f32) -> RoughDielectric {
        RoughDielectric::new(Microfacet::new(kind, ax, ay), eta, Rgb::splat(1.0), Rgb::splat(1.0))
    }

    fn dir(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z).normalize()
    }

    use MicrofacetKind::{Beckmann, Ggx};

    /// (distribution, αx, αy, η, wo): roughness 0.05/0.3/0.7, iso and aniso, both
    /// distributions, η 1.5, 1.33 and 1/1.5 (denser outside), wo near the normal, oblique,
    /// grazing, and inside.
    fn chi2_cases() -> Vec<(MicrofacetKind, f32, f32, f32, Vec3)> {
        vec![
            (Ggx, 0.3, 0.3, 1.5, dir(0.0, 0.0, 1.0)),
            (Ggx, 0.3, 0.3, 1.5, dir(0.5, 0.2, 0.6)),
            (Ggx, 0.05, 0.05, 1.5, dir(0.3, 0.0, 0.9)),
            (Ggx, 0.7, 0.7, 1.33, dir(0.9, 0.1, 0.1)),
            (Ggx, 0.2, 0.6, 1.33, dir(-0.4, 0.5, 0.5)),
            (Ggx, 0.3, 0.3, 1.5, dir(0.3, -0.2, -0.8)),
            (Ggx, 0.5, 0.2, 1.5, dir(0.8, 0.1, -0.35)),
            (Ggx, 0.3, 0.3, 1.0 / 1.5, dir(0.4, 0.0, 0.6)),
            (Ggx, 0.4, 0.4, 1.0 / 1.33, dir(0.2, 0.3, -0.7)),
            (Ggx, 0.3, 0.3, 1.5, dir(0.99, 0.0, 0.02)),
            (Beckmann, 0.3, 0.3, 1.5, dir(0.0, 0.0, 1.0)),
            (Beckmann, 0.05, 0.05, 1.33, dir(0.2, 0.2, 0.9)),
            (Beckmann, 0.7, 0.7, 1.5, dir(0.6, 0.0, -0.5)),
            (Beckmann, 0.1, 0.5, 1.5, dir(0.5, 0.5, 0.4)),
            (Beckmann, 0.3, 0.3, 1.0 / 1.5, dir(-0.6, 0.1, 0.3)),
            (Beckmann, 0.4, 0.4, 1.33, dir(0.97, 0.0, 0.05)),
        ]
    }

    /// `sample` draws `wi` over the whole sphere (reflection and refraction) with the density
    /// `pdf` claims; rejected samples are accounted for by pdf integrating below 1.
    /// (Split over three tests so that they run in parallel.)
    fn sampling_chi2(cases: std::ops::Range<usize>) {
        assert_eq!(chi2_cases().len(), FAMILY);
        for (i, (kind, ax, ay, eta, wo)) in chi2_cases().into_iter().enumerate().skip(cases.start).take(cases.len()) {
            let b = glass(kind, ax, ay, eta);
            let mut t = Chi2Test::spherical(format!("roughdielectric_{i}_{kind:?}_{ax}_{ay}_{eta}"))
                .test_count(FAMILY)
                .samples(500_000);
            if ax < 0.1 {
                t = t.integration_resolution(16);
            }
            t.run_with_rng(
                |rng| {
                    let uc = rng.next_f32();
                    let u = Vec2::new(rng.next_f32(), rng.next_f32());
                    b.sample(wo, uc, u, R).map(|s| s.wi)
                },
                |wi: Vec3| b.pdf(wo, wi, R),
            )
            .assert_passed();
        }
    }

    #[test]
    fn sampling_chi2_ggx_outside() {
        sampling_chi2(0..5);
    }

    #[test]
    fn sampling_chi2_ggx_inside_grazing_denser_outside() {
        sampling_chi2(5..10);
    }

    #[test]
    fn sampling_chi2_beckmann() {
        sampling_chi2(10..FAMILY);
    }

    /// The sample's f, pdf and flags agree with eval and pdf; the weight in importance mode is
    /// G1(wi) for visible-normal sampling, so at most 1.
    #[test]
    fn sample_eval_pdf_consistency() {
        let mut rng = Pcg32::new(17, 3);
        for (kind, ax, ay, eta, _) in chi2_cases() {
            let b = glass(kind, ax, ay, eta);
            for _ in 0..5_000 {
                let wo = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let (uc, u) = (rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()));
                for mode in [R, I] {
                    let Some(s) = b.sample(wo, uc, u, mode) else { continue };
                    assert!((s.wi.length() - 1.0).abs() < 1e-4);
                    let transmit = s.wi.z * wo.z < 0.0;
                    assert_eq!(transmit, s.flags.is_transmission());
                    let f = b.eval(wo, s.wi, mode);
                    assert!((f.r - s.f.r).abs() <= 1e-4 * f.r.max(1e-6), "{f:?} vs {:?}", s.f);
                    let p = b.pdf(wo, s.wi, mode);
                    assert!((p - s.pdf).abs() <= 1e-4 * p, "{p} vs {}", s.pdf);
                    let expect_eta = if !transmit {
                        1.0
                    } else if wo.z > 0.0 {
                        eta
                    } else {
                        1.0 / eta
                    };
                    assert!((s.eta - expect_eta).abs() < 1e-5);
                    let w = s.f.r * s.wi.z.abs() / s.pdf;
                    if mode == I && kind == Ggx {
                        assert!(w <= 1.0 + 1e-3, "importance weight {w}");
                    }
                }
            }
        }
    }

    /// Reflection is reciprocal; refraction obeys f_rad(wo, wi)/η_o² = f_rad(wi, wo)/η_i²
    /// (η_o the index on wo's side), and importance is the adjoint of radiance:
    /// f_imp(wo, wi) = f_rad(wi, wo). pdfs are non-zero exactly where f is.
    #[test]
    fn reciprocity() {
        let mut rng = Pcg32::new(23, 4);
        let mut checked = [0usize; 2];
        for (kind, ax, ay, eta, _) in chi2_cases() {
            let b = glass(kind, ax, ay, eta);
            for _ in 0..20_000 {
                let wo = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let wi = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let (f, fr) = (b.eval(wo, wi, R), b.eval(wi, wo, R));
                // (Beckmann's tails underflow into denormals, which carry no precision.)
                if f.r.max(fr.r) < 1e-30 {
                    continue;
                }
                assert_eq!(f.r > 0.0, b.pdf(wo, wi, R) > 0.0, "{wo} {wi} {f:?}");
                let close = |a: f32, c: f32| (a - c).abs() <= 1e-3 * a.abs().max(c.abs());
                if wo.z * wi.z > 0.0 {
                    checked[0] += 1;
                    assert!(close(f.r, fr.r), "reflection {} vs {}", f.r, fr.r);
                } else {
                    let (eta_o, eta_i) = if wo.z > 0.0 { (1.0, eta) } else { (eta, 1.0) };
                    // Near the critical angle 1 − F(cos) is ill-conditioned in f32 (the
                    // refracted side grazes the microfacet); compare well-conditioned pairs.
                    let m = (eta_o * wo + eta_i * wi).normalize();
                    if wo.dot(m).abs().min(wi.dot(m).abs()) < 0.05 {
                        continue;
                    }
                    checked[1] += 1;
                    assert!(
                        close(f.r / (eta_o * eta_o), fr.r / (eta_i * eta_i)),
                        "refraction {} vs {} ({kind:?} {ax} {ay} {eta} wo {wo} wi {wi})",
                        f.r,
                        fr.r
                    );
                    let fi = b.eval(wo, wi, I);
                    assert!(close(fi.r, fr.r), "adjoint {} vs {}", fi.r, fr.r);
                }
            }
        }
        assert!(checked[0] > 1000 && checked[1] > 1000, "{checked:?}");
    }

    /// The directional albedo ∫ f |cos θi| dωi, estimated with the sampler in importance mode
    /// (no 1/η²), is at most 1; with a nearly smooth surface it tends to the Fresnel split of a
    /// smooth interface, separately for reflection and refraction (which checks eval's
    /// constants against physics, not only against pdf); in radiance mode the refracted part
    /// carries (η_o/η_i)².
    #[test]
    fn energy() {
        let n = 100_000;
        let mut rng = Pcg32::new(31, 5);
        let mut albedo = |b: &RoughDielectric, wo: Vec3, mode: TransportMode| {
            let (mut r, mut t) = (0f64, 0f64);
            for _ in 0..n {
                let (uc, u) = (rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()));
                if let Some(s) = b.sample(wo, uc, u, mode) {
                    let w = (s.f.r * s.wi.z.abs() / s.pdf) as f64;
                    if s.flags.is_transmission() {
                        t += w
                    } else {
                        r += w
                    }
                }
            }
            (r / n as f64, t / n as f64)
        };
        for (kind, ax, ay, eta, wo) in chi2_cases() {
            let b = glass(kind, ax, ay, eta);
            let (r, t) = albedo(&b, wo, I);
            assert!(r + t <= 1.01, "albedo {} for {kind:?} {ax} {ay} {eta} {wo}", r + t);
        }
        for (kind, eta, wo) in [
            (Ggx, 1.5, dir(0.0, 0.0, 1.0)),
            (Ggx, 1.5, dir(0.5, 0.0, 0.7)),
            (Beckmann, 1.33, dir(0.3, 0.3, -0.8)),
            (Ggx, 1.0 / 1.5, dir(0.0, 0.4, 0.9)),
        ] {
            let b = glass(kind, 0.01, 0.01, eta);
            let (fr, _, _, eta_ti) = fresnel_dielectric(wo.z, eta);
            let (r, t) = albedo(&b, wo, I);
            assert!((r - fr as f64).abs() < 0.01 * fr as f64 + 2e-3, "R {r} vs {fr}");
            assert!((t - (1.0 - fr) as f64).abs() < 0.01, "T {t} vs {}", 1.0 - fr);
            let (r2, t2) = albedo(&b, wo, R);
            let expect = (1.0 - fr) as f64 * (eta_ti * eta_ti) as f64;
            assert!((r2 - fr as f64).abs() < 0.01 * fr as f64 + 2e-3, "R {r2} vs {fr}");
            assert!((t2 - expect).abs() < 0.01 * expect, "T(radiance) {t2} vs {expect}");
        }
    }

    /// pbrt's height-correlated masking changes f by exactly G_corr/G_sep =
    /// (1 + Λ(wo))(1 + Λ(wi)) / (1 + Λ(wo) + Λ(wi)) in both lobes (sampling and pdf are the
    /// same; the factor is symmetric, so `reciprocity` covers this form too), and keeps the
    /// albedo at most 1 in importance mode.
    #[test]
    fn height_correlated_masking() {
        let mut rng = Pcg32::new(37, 3);
        let mut checked = [0; 2];
        for (kind, ax, ay, eta, _) in chi2_cases() {
            let sep = glass(kind, ax, ay, eta);
            let corr = glass(kind, ax, ay, eta).with_masking(Masking::HeightCorrelated);
            let d = Microfacet::new(kind, ax, ay);
            for _ in 0..2000 {
                let wo = crate::sampling::sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let wi = crate::sampling::sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let (a, c) = (sep.eval(wo, wi, R).r, corr.eval(wo, wi, R).r);
                assert_eq!(sep.pdf(wo, wi, R), corr.pdf(wo, wi, R));
                if a < 1e-20 {
                    // Zero, or too small for f32 to hold the ratio (subnormal).
                    assert!(c < 1e-18, "{c} where separable gives {a}");
                    continue;
                }
                let (lo, li) = (d.lambda(wo), d.lambda(wi));
                let ratio = (1.0 + lo) * (1.0 + li) / (1.0 + lo + li);
                assert!((c / a - ratio).abs() <= 1e-4 * ratio, "{kind:?} {ax} {ay} {eta}: {} vs {ratio}", c / a);
                checked[(wo.z * wi.z < 0.0) as usize] += 1;
            }
        }
        assert!(checked[0] > 1000 && checked[1] > 1000, "{checked:?}");
        let n = 50_000;
        for (kind, ax, ay, eta, wo) in chi2_cases() {
            let b = glass(kind, ax, ay, eta).with_masking(Masking::HeightCorrelated);
            let mut sum = 0f64;
            for _ in 0..n {
                let (uc, u) = (rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()));
                if let Some(s) = b.sample(wo, uc, u, I) {
                    sum += (s.f.r * s.wi.z.abs() / s.pdf) as f64;
                }
            }
            assert!(sum / (n as f64) <= 1.01, "albedo {} for {kind:?} {ax} {ay} {eta} {wo}", sum / n as f64);
        }
    }

    /// Near normal incidence on a smooth-ish surface the reflected fraction is Fresnel's
    /// ((η − 1)/(η + 1))², from either side.
    #[test]
    fn fresnel_at_normal_incidence() {
        for eta in [1.5f32, 1.33] {
            let b = glass(Ggx, 0.001, 0.001, eta);
            let expect = ((eta - 1.0) / (eta + 1.0)).powi(2);
            for wo in [Vec3::Z, -Vec3::Z] {
                let s = b.sample(wo, 0.5, Vec2::new(0.3, 0.7), R).unwrap();
                assert!(s.flags.is_transmission());
                let p = b.pdf(wo, -wo, R);
                let pr = b.pdf(wo, wo, R);
                // pdf(reflect)/pdf(transmit) at the mirror / straight directions: F · J_r / ((1 − F) J_t).
                let eta_rel = if wo.z > 0.0 { eta } else { 1.0 / eta };
                let (jr, jt) = (0.25, eta_rel * eta_rel / (1.0 - eta_rel).powi(2));
                let f = (pr / jr) / (pr / jr + p / jt);
                assert!((f - expect).abs() < 1e-4, "{f} vs {expect}");
            }
        }
    }

    #[test]
    fn tangent_directions_are_black() {
        let b = glass(Ggx, 0.3, 0.3, 1.5);
        let wo = dir(0.3, 0.2, 0.8);
        assert!(b.eval(wo, Vec3::X, R).is_black() && b.pdf(wo, Vec3::X, R) == 0.0);
        assert!(b.sample(Vec3::Y, 0.5, Vec2::splat(0.5), R).is_none());
    }
}
