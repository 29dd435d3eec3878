//! Mitsuba 3's `principledthin`: Burley's thin-surface variant of the Disney BSDF (Burley
//! 2015, "Extending the Disney BRDF to a BSDF with Integrated Subsurface Scattering", §5.4) in
//! Mitsuba's parameterisation: a two-sided sheet with no bending of light.
//!
//! The model is symmetric: with `wo` and `wi` mirrored so that `wo` is in front (+z), `wi`
//! in front means reflection and behind means transmission. With spec_trans s, diff_trans
//! d ∈ [0, 2] used as t = d/2, base colour C, h = normalize(wo + wi_r) where wi_r is `wi`
//! mirrored into the front (so that a transmitted direction is a reflection turned through
//! the sheet), f (without the cosine) is the sum of:
//!
//! - **specular reflection**: `s · F_thin · D · G / (4 cos θo cos θi)`, GGX of Mitsuba's
//!   `calc_dist_params` (see `principled`), `F_thin = lerp(F_dielectric(wo·h, η),
//!   Schlick(C/lum(C)·R0(η)), spec_tint)`;
//! - **specular transmission**: `s · C · (1 − F_dielectric) · D' · G' / (4 cos θo |cos θi|)` with
//!   D', G' of the GGX whose roughness is scaled by (0.65 η − 0.35) (Burley 2015, Figure 15);
//! - **diffuse reflection**: `(1 − s)(1 − t) · C/π · lerp(f_d + f_retro, f_ss, flatness)` and
//!   the sheen `(1 − s)(1 − t) · sheen · (1 − cos θd)⁵ · lerp(1, C/lum(C), sheen_tint)`;
//! - **diffuse transmission**: `(1 − s) · t · C/π`.
//!
//! Sampling picks a lobe with probabilities ∝ s·`specular_reflectance_sampling_rate`/2,
//! s·`specular_transmittance_sampling_rate`/2, (1 − s)(1 − t)·`diffuse_reflectance_sampling_rate`
//! and (1 − s)·t·`diffuse_transmittance_sampling_rate`: GGX visible normals of the respective
//! distribution reflected about (and for transmission turned through the sheet), or a
//! cosine-weighted hemisphere on either side; the pdf is the mixture. The sheet does not
//! refract, so every sample has η = 1.

use super::fresnel::fresnel_dielectric;
use super::microfacet::Microfacet;
use super::principled::{disney_diffuse, disney_ggx, reflect, schlick, sheen, tint};
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use crate::texture::{Texture, TextureContext};
use std::f32::consts::FRAC_1_PI;

/// Parameters of a `principledthin` surface (Mitsuba names and defaults).
#[derive(Clone, Debug, PartialEq)]
pub struct PrincipledThinDesc {
    /// Base colour (default 0.5).
    pub base_color: Texture,
    /// Roughness of the specular lobes (default 0.5).
    pub roughness: Texture,
    /// Degree of anisotropy (default 0).
    pub anisotropic: Texture,
    /// Blend from the diffuse to the specular lobes (default 0).
    pub spec_trans: Texture,
    /// Share of the diffuse energy transmitted, in [0, 2] (default 0).
    pub diff_trans: Texture,
    /// Tint of the specular reflection towards the base colour (default 0).
    pub spec_tint: Texture,
    /// Sheen weight (default 0).
    pub sheen: Texture,
    /// Tint of the sheen towards the base colour (default 0).
    pub sheen_tint: Texture,
    /// Blend from the diffuse to the fake-subsurface response (default 0).
    pub flatness: Texture,
    /// Relative index of refraction of the sheet (default 1.5).
    pub eta: Texture,
    /// Sampling weights: specular reflection, specular transmission, diffuse reflection,
    /// diffuse transmission (default 1 each).
    pub sampling_rates: [f32; 4],
}

impl Default for PrincipledThinDesc {
    /// Mitsuba's defaults.
    fn default() -> PrincipledThinDesc {
        PrincipledThinDesc {
            base_color: Texture::value(0.5),
            roughness: Texture::value(0.5),
            anisotropic: Texture::value(0.0),
            spec_trans: Texture::value(0.0),
            diff_trans: Texture::value(0.0),
            spec_tint: Texture::value(0.0),
            sheen: Texture::value(0.0),
            sheen_tint: Texture::value(0.0),
            flatness: Texture::value(0.0),
            eta: Texture::value(1.5),
            sampling_rates: [1.0; 4],
        }
    }
}

impl PrincipledThinDesc {
    /// The BSDF at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> PrincipledThin {
        let roughness = self.roughness.eval_f32(ctx);
        let anisotropic = self.anisotropic.eval_f32(ctx);
        let eta = self.eta.eval_f32(ctx);
        PrincipledThin {
            base_color: self.base_color.eval(ctx),
            roughness,
            spec_trans: self.spec_trans.eval_f32(ctx),
            diff_trans: 0.5 * self.diff_trans.eval_f32(ctx),
            spec_tint: self.spec_tint.eval_f32(ctx),
            sheen: self.sheen.eval_f32(ctx),
            sheen_tint: self.sheen_tint.eval_f32(ctx),
            flatness: self.flatness.eval_f32(ctx),
            eta,
            reflection: disney_ggx(roughness, anisotropic),
            transmission: disney_ggx((0.65 * eta - 0.35) * roughness, anisotropic),
            rates: self.sampling_rates,
        }
    }
}

/// A thin principled surface at one point.
#[derive(Clone, Debug)]
pub struct PrincipledThin {
    base_color: Rgb,
    roughness: f32,
    spec_trans: f32,
    /// Half of Mitsuba's `diff_trans`, the transmitted share of the diffuse energy.
    diff_trans: f32,
    spec_tint: f32,
    sheen: f32,
    sheen_tint: f32,
    flatness: f32,
    eta: f32,
    reflection: Microfacet,
    transmission: Microfacet,
    rates: [f32; 4],
}

/// `wo` and `wi` mirrored through the sheet so that `wo` is in front, and the half vector of
/// `wo` and `wi` turned into the front.
struct Frontal {
    wo: Vec3,
    wi: Vec3,
    h: Vec3,
}

impl Frontal {
    fn new(wo: Vec3, wi: Vec3) -> Option<Frontal> {
        if wo.z == 0.0 || wi.z == 0.0 {
            return None;
        }
        let flip = |w: Vec3| if wo.z < 0.0 { -w } else { w };
        let (wo, wi) = (flip(wo), flip(wi));
        let h = (wo + Vec3::new(wi.x, wi.y, wi.z.abs())).normalize();
        h.is_finite().then_some(Frontal { wo, wi, h })
    }
    fn reflect(&self) -> bool {
        self.wi.z > 0.0
    }
    /// Mitsuba's `mac_mic_compatibility`: both directions see h from their own side.
    fn compatible(&self) -> bool {
        let wi_side = if self.reflect() { 1.0 } else { -1.0 };
        self.wo.dot(self.h) > 0.0 && self.wi.dot(self.h) * wi_side > 0.0
    }
}

impl PrincipledThin {
    /// Normalised lobe probabilities: specular reflection, specular transmission, diffuse
    /// reflection, diffuse transmission.
    fn lobe_probabilities(&self) -> [f32; 4] {
        let (s, t) = (self.spec_trans, self.diff_trans);
        let p = [
            s * self.rates[0] / 2.0,
            s * self.rates[1] / 2.0,
            (1.0 - s) * (1.0 - t) * self.rates[2],
            (1.0 - s) * t * self.rates[3],
        ];
        let total: f32 = p.iter().sum();
        if total > 0.0 {
            p.map(|x| x / total)
        } else {
            [0.0; 4]
        }
    }

    /// All lobes, without the cosine.
    pub fn eval(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> Rgb {
        let Some(fr) = Frontal::new(wo, wi) else {
            return Rgb::BLACK;
        };
        let (s, t) = (self.spec_trans, self.diff_trans);
        let (cos_o, cos_i) = (fr.wo.z, fr.wi.z.abs());
        let cos_oh = fr.wo.dot(fr.h);
        let mut value = Rgb::BLACK;
        if s > 0.0 && fr.compatible() {
            let f_diel = fresnel_dielectric(cos_oh, self.eta).0;
            if fr.reflect() {
                let r0 = ((self.eta - 1.0) / (self.eta + 1.0)).powi(2);
                let f_schlick = (tint(self.base_color) * r0).map(|c| schlick(c, cos_oh, self.eta));
                let f_thin = Rgb::splat(f_diel * (1.0 - self.spec_tint)) + f_schlick * self.spec_tint;
                let dg = self.reflection.d(fr.h) * self.reflection.g(fr.wo, fr.wi, fr.h);
                value += f_thin * (s * dg / (4.0 * cos_o * cos_i));
            } else {
                let dg = self.transmission.d(fr.h) * self.transmission.g(fr.wo, fr.wi, fr.h);
                value += self.base_color * (s * (1.0 - f_diel) * dg / (4.0 * cos_o * cos_i));
            }
        }
        if s < 1.0 {
            if fr.reflect() && t < 1.0 {
                let cos_d = fr.h.dot(fr.wi);
                let w = (1.0 - s) * (1.0 - t);
                let lobe = disney_diffuse(cos_o, cos_i, cos_d, self.roughness, self.flatness);
                value += self.base_color * (w * FRAC_1_PI * lobe);
                if self.sheen > 0.0 {
                    value += sheen(self.base_color, self.sheen_tint, cos_d.abs()) * (w * self.sheen);
                }
            } else if !fr.reflect() && t > 0.0 {
                value += self.base_color * ((1.0 - s) * t * FRAC_1_PI);
            }
        }
        value
    }

    /// Picks a lobe by `uc` and samples it; f and pdf are those of the whole mixture.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let side = wo.z.signum();
        let wo_f = wo * side;
        let [p_sr, p_st, p_dr, _] = self.lobe_probabilities();
        let (wi_f, flags) = if uc < p_sr {
            let wi = reflect(wo_f, self.reflection.sample(wo_f, u));
            (wi, BsdfFlags::REFLECTION | BsdfFlags::GLOSSY)
        } else if uc < p_sr + p_st {
            // A reflection turned through the sheet: no bending. Mitsuba drops the directions
            // that see the microfacet from its front (`mac_mic_compatibility`), which the pdf
            // leaves out too.
            let m = self.transmission.sample(wo_f, u);
            let r = reflect(wo_f, m);
            let wi = Vec3::new(r.x, r.y, -r.z);
            if wi.dot(m) >= 0.0 {
                return None;
            }
            (wi, BsdfFlags::TRANSMISSION | BsdfFlags::GLOSSY)
        } else if uc < p_sr + p_st + p_dr {
            (sample_cosine_hemisphere(u), BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE)
        } else {
            (-sample_cosine_hemisphere(u), BsdfFlags::TRANSMISSION | BsdfFlags::DIFFUSE)
        };
        if wi_f.z == 0.0 || (wi_f.z < 0.0) != flags.is_transmission() {
            return None;
        }
        let wi = wi_f * side;
        let pdf = self.pdf(wo, wi, mode);
        (pdf > 0.0 && pdf.is_finite()).then(|| BsdfSample { wi, f: self.eval(wo, wi, mode), pdf, flags, eta: 1.0 })
    }

    /// The mixture pdf of the four lobes.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> f32 {
        let Some(fr) = Frontal::new(wo, wi) else {
            return 0.0;
        };
        let [p_sr, p_st, p_dr, p_dt] = self.lobe_probabilities();
        let (p_spec, p_diffuse, distr) =
            if fr.reflect() { (p_sr, p_dr, &self.reflection) } else { (p_st, p_dt, &self.transmission) };
        let mut pdf = p_diffuse * cosine_hemisphere_pdf(fr.wi.z.abs());
        if p_spec > 0.0 && fr.compatible() {
            // dωh/dωi of the mirrored reflection: 1/(4 |wi_r·h|), and wi_r·h = wo·h.
            pdf += p_spec * distr.pdf(fr.wo, fr.h) / (4.0 * fr.wo.dot(fr.h));
        }
        pdf
    }

    /// Every kind of lobe on both sides.
    pub fn flags(&self) -> BsdfFlags {
        BsdfFlags::REFLECTION | BsdfFlags::TRANSMISSION | BsdfFlags::DIFFUSE | BsdfFlags::GLOSSY
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::testutil::{albedo, assert_sample_matches_pdf, check_consistency_both_sides, grazing_wos};
    use crate::sampler::Pcg32;
    use crate::sampling::sample_uniform_sphere;

    const R: TransportMode = TransportMode::Radiance;
    /// χ² tests in this module (Šidák family).
    const FAMILY: usize = 9;

    fn dir(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z).normalize()
    }

    /// Every lobe at once; a mostly specular sheet; a mostly diffuse translucent one.
    fn configs() -> Vec<(&'static str, PrincipledThinDesc)> {
        let d = PrincipledThinDesc::default;
        vec![
            (
                "everything",
                PrincipledThinDesc {
                    base_color: Texture::Constant(Rgb::new(0.8, 0.5, 0.3)),
                    spec_trans: Texture::value(0.6),
                    diff_trans: Texture::value(0.7),
                    roughness: Texture::value(0.5),
                    eta: Texture::value(1.4),
                    sheen: Texture::value(0.4),
                    sheen_tint: Texture::value(0.5),
                    spec_tint: Texture::value(0.3),
                    anisotropic: Texture::value(0.5),
                    flatness: Texture::value(0.3),
                    ..d()
                },
            ),
            (
                "sheet",
                PrincipledThinDesc {
                    base_color: Texture::Constant(Rgb::new(0.9, 0.9, 0.7)),
                    spec_trans: Texture::value(0.8),
                    roughness: Texture::value(0.4),
                    ..d()
                },
            ),
            (
                "translucent",
                PrincipledThinDesc {
                    base_color: Texture::Constant(Rgb::new(0.2, 0.6, 0.3)),
                    diff_trans: Texture::value(1.5),
                    roughness: Texture::value(0.6),
                    ..d()
                },
            ),
        ]
    }

    #[test]
    fn sampling_chi2() {
        let mut i = 0;
        let wos = grazing_wos();
        for (name, d) in configs() {
            let b = d.evaluate(&TextureContext::default());
            for wo in [wos[1], wos[3], -wos[2]] {
                assert_sample_matches_pdf(
                    &format!("principledthin_{name}_{i}"),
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
    fn consistency() {
        for (_, d) in configs() {
            let b = d.evaluate(&TextureContext::default());
            check_consistency_both_sides(
                |wo, uc, u| b.sample(wo, uc, u, R),
                |wo, wi| b.eval(wo, wi, R),
                |wo, wi| b.pdf(wo, wi, R),
            );
        }
    }

    /// The sheet is the same seen from either side, f(wo, wi) = f(−wo, −wi), and its
    /// reflection is reciprocal. Its transmission is not: Mitsuba's masking test of the
    /// transmitted direction (wi·h < 0) is not symmetric in wo and wi (Mitsuba 3.9.1 gives
    /// f = 0.03565 and 0.06763, red, for the mixed configuration at wo = (−0.035, 0.568, −0.822),
    /// wi = (0.750, −0.535, 0.388) and swapped), so it is only checked against Mitsuba.
    #[test]
    fn two_sided_and_reciprocal_reflection() {
        let mut rng = Pcg32::new(47, 2);
        for (_, d) in configs() {
            let b = d.evaluate(&TextureContext::default());
            for _ in 0..20_000 {
                let wo = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let wi = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let f = b.eval(wo, wi, R);
                let reciprocal = (wo.z * wi.z > 0.0).then(|| b.eval(wi, wo, R));
                for g in [Some(b.eval(-wo, -wi, R)), reciprocal].into_iter().flatten() {
                    for c in 0..3 {
                        assert!((f[c] - g[c]).abs() <= 1e-3 * f[c].max(g[c]).max(1e-12), "{f:?} vs {g:?} at {wo} {wi}");
                    }
                }
            }
        }
    }

    /// diff_trans = 2 is a Lambertian transmitter of albedo C, from either side.
    #[test]
    fn full_diffuse_transmission_has_the_base_colour_as_albedo() {
        let c = Rgb::new(0.2, 0.6, 0.3);
        let d = PrincipledThinDesc {
            base_color: Texture::Constant(c),
            diff_trans: Texture::value(2.0),
            ..Default::default()
        };
        let b = d.evaluate(&TextureContext::default());
        for wo in [dir(0.3, 0.2, 0.9), dir(0.5, 0.1, -0.3)] {
            let a = albedo(wo, |wo, uc, u| b.sample(wo, uc, u, R));
            for k in 0..3 {
                assert!((a[k] - c[k]).abs() < 1e-4, "albedo {a:?} at {wo}");
            }
            assert!(b.eval(wo, Vec3::new(wo.x, wo.y, -wo.z), R).r > 0.0 && b.eval(wo, -wo, R).r > 0.0);
            assert!(b.eval(wo, Vec3::new(-wo.x, -wo.y, wo.z), R).is_black());
        }
    }

    /// f (divided by |cos θi|) and pdf of Mitsuba 3.9.1's `principledthin` (scalar_rgb), from
    /// `bsdf.eval`/`bsdf.pdf` with `si.wi` = wo and the direction argument = wi in the local
    /// frame (Mitsuba names the two the other way round), for the configurations of
    /// `configs` and wo/wi from above and below.
    #[test]
    fn matches_mitsuba() {
        let pairs = [
            (dir(0.3, 0.1, 0.8), dir(-0.2, 0.3, 0.9)),
            (dir(0.3, 0.1, 0.8), dir(-0.2, -0.1, -0.9)),
            (dir(0.3, 0.1, -0.8), dir(-0.2, 0.1, -0.9)),
            (dir(0.3, 0.1, -0.8), dir(-0.3, 0.0, 0.9)),
            (dir(0.95, 0.1, 0.05), dir(-0.6, -0.1, -0.75)),
            (dir(0.95, 0.1, 0.05), dir(-0.9, -0.1, 0.3)),
        ];
        #[rustfmt::skip]
        let expected: [[([f32; 3], f32); 6]; 3] = [
            [   // everything
                ([0.0643976, 0.0413332, 0.025957], 0.145752),
                ([3.27308, 2.04567, 1.2274], 2.06362),
                ([0.0726048, 0.0484287, 0.0323113], 0.282935),
                ([1.51502, 0.94689, 0.568134], 0.944972),
                ([0.378726, 0.236704, 0.142022], 0.217504),
                ([2.90623, 2.85365, 2.81859], 1.52525),
            ],
            [   // sheet
                ([0.0693145, 0.0693145, 0.0565821], 0.198217),
                ([3.08286, 3.08286, 2.39778], 1.73182),
                ([0.0953756, 0.0953756, 0.0826432], 0.522563),
                ([3.80167, 3.80167, 2.95685], 2.08791),
                ([0.132116, 0.132116, 0.102757], 0.0638103),
                ([8.78083, 8.78083, 8.77328], 3.98912),
            ],
            [   // translucent
                ([0.0159155, 0.0477466, 0.0238733], 0.0738701),
                ([0.0477465, 0.143239, 0.0716197], 0.231689),
                ([0.0159155, 0.0477465, 0.0238733], 0.0772295),
                ([0.0477465, 0.143239, 0.0716197], 0.226481),
                ([0.0477465, 0.143239, 0.0716197], 0.185416),
                ([0.00961351, 0.0288405, 0.0144203], 0.025026),
            ],
        ];
        let close = |a: f32, b: f32| (a - b).abs() <= 2e-4 * b.abs() + 1e-7;
        for ((name, d), expected) in configs().into_iter().zip(expected) {
            let b = d.evaluate(&TextureContext::default());
            for ((wo, wi), (f, p)) in pairs.into_iter().zip(expected) {
                let (ours, pdf) = (b.eval(wo, wi, R), b.pdf(wo, wi, R));
                assert!(
                    (0..3).all(|c| close(ours[c], f[c])) && close(pdf, p),
                    "{name} {wo} {wi}: {ours:?} {pdf} vs {f:?} {p}"
                );
            }
        }
    }
}
