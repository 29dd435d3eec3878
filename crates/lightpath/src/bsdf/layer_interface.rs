//! A dielectric interface with pbrt-v4's `DielectricBxDF` semantics: the coat of
//! [`Coated`](super::Coated), where the layered random walk needs two things
//! lightpath's Mitsuba-style dielectrics do not offer.
//!
//! - **Lobe-restricted sampling** ([`Lobes`], pbrt's `BxDFReflTransFlags`): asked for
//!   transmission only, the reflection probability is set to 0 (and vice versa), so the lobe
//!   is chosen with probability 1 and its pdf is not scaled by the Fresnel choice.
//! - **pbrt's masking–shadowing**: the height-correlated Smith form
//!   `G(wo, wi) = 1 / (1 + Λ(wo) + Λ(wi))` of the Trowbridge–Reitz (GGX) distribution (pbrt-v4
//!   §9.6.3), not the separable `G1·G1` of `roughdielectric`.
//!
//! With η the index inside over outside, η' the ratio across the interface in the direction of
//! `wi` (η entering, 1/η leaving, 1 for reflection) and `wm` the generalised half vector
//! `normalize(η' wi + wo)` turned to +z, the rough model is pbrt-v4's equations 9.33–9.40:
//!
//! ```text
//! reflection:    f = D(wm) G(wo, wi) F(wo·wm) / |4 cos θi cos θo|
//! transmission:  f = D(wm) G(wo, wi) (1 − F(wo·wm)) |wi·wm wo·wm| / |cos θi cos θo (wi·wm + wo·wm/η')²|
//!                    / η'² in radiance mode
//! ```
//!
//! sampled through the visible normals of `wo` with the lobe chosen by F. The interface counts
//! as smooth (delta lobes, `f = pdf = 0`) when max(αx, αy) < 10⁻³, or when η = 1, where it only
//! transmits (pbrt's `EffectivelySmooth` and its `eta == 1` case).

use super::fresnel::{fresnel_dielectric, refract};
use super::microfacet::Microfacet;
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};

/// Roughness below which pbrt-v4 treats a microfacet interface as perfectly smooth.
const SMOOTH_ALPHA: f32 = 1e-3;

/// The lobes a sampling or pdf query may use (pbrt-v4's `BxDFReflTransFlags`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Lobes {
    /// Reflection and transmission.
    All,
    /// Reflection only.
    Reflection,
    /// Transmission only.
    Transmission,
}

impl Lobes {
    /// The reflection and transmission weights with the excluded lobe zeroed.
    fn mask(self, r: f32, t: f32) -> (f32, f32) {
        match self {
            Lobes::All => (r, t),
            Lobes::Reflection => (r, 0.0),
            Lobes::Transmission => (0.0, t),
        }
    }
}

/// `w` if it is above the surface, else `−w`: microfacets are sampled from there.
fn upper(w: Vec3) -> Vec3 {
    if w.z < 0.0 {
        -w
    } else {
        w
    }
}

/// A dielectric interface of relative index η = η_inside/η_outside.
#[derive(Clone, Debug)]
pub(crate) struct LayerInterface {
    eta: f32,
    distr: Microfacet,
    smooth: bool,
}

/// A pair of directions' lobe, half vector and η' (see the module docs).
struct Configuration {
    reflect: bool,
    m: Vec3,
    etap: f32,
}

impl LayerInterface {
    /// An interface of index `eta` with GGX roughness (αx, αy).
    pub fn new(eta: f32, alpha_x: f32, alpha_y: f32) -> LayerInterface {
        LayerInterface { eta, distr: Microfacet::ggx(alpha_x, alpha_y), smooth: alpha_x.max(alpha_y) < SMOOTH_ALPHA }
    }

    /// True when pbrt flags the interface's lobes as deltas (smooth, whatever η).
    pub fn is_specular(&self) -> bool {
        self.smooth
    }

    /// True when every query goes through the delta branch (smooth, or index-matched).
    fn delta(&self) -> bool {
        self.eta == 1.0 || self.smooth
    }

    /// The height-correlated Smith masking–shadowing term.
    fn g(&self, wo: Vec3, wi: Vec3) -> f32 {
        1.0 / (1.0 + self.distr.lambda(wo) + self.distr.lambda(wi))
    }

    /// The configuration of (wo, wi), `None` where no microfacet connects them (a direction in
    /// the tangent plane, a degenerate half vector, or a microfacet seen from behind).
    fn configuration(&self, wo: Vec3, wi: Vec3) -> Option<Configuration> {
        let (co, ci) = (wo.z, wi.z);
        if co == 0.0 || ci == 0.0 {
            return None;
        }
        let reflect = co * ci > 0.0;
        let etap = if reflect {
            1.0
        } else if co > 0.0 {
            self.eta
        } else {
            1.0 / self.eta
        };
        let h = wi * etap + wo;
        let len_sq = h.length_squared();
        if len_sq == 0.0 || !len_sq.is_finite() {
            return None;
        }
        let m = upper(h / len_sq.sqrt());
        if m.dot(wi) * ci < 0.0 || m.dot(wo) * co < 0.0 {
            return None;
        }
        Some(Configuration { reflect, m, etap })
    }

    /// f(wo, wi) without the cosine (0 for the delta branch).
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> f32 {
        if self.delta() {
            return 0.0;
        }
        let Some(Configuration { reflect, m, etap }) = self.configuration(wo, wi) else { return 0.0 };
        let f = fresnel_dielectric(wo.dot(m), self.eta).0;
        let dg = self.distr.d(m) * self.g(wo, wi);
        if reflect {
            return dg * f / (4.0 * wi.z * wo.z).abs();
        }
        let denom = (wi.dot(m) + wo.dot(m) / etap).powi(2) * wi.z * wo.z;
        let ft = dg * (1.0 - f) * (wi.dot(m) * wo.dot(m) / denom).abs();
        match mode {
            TransportMode::Radiance => ft / (etap * etap),
            TransportMode::Importance => ft,
        }
    }

    /// The density with which [`sample`](Self::sample) restricted to `lobes` returns `wi`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, lobes: Lobes) -> f32 {
        if self.delta() {
            return 0.0;
        }
        let Some(Configuration { reflect, m, etap }) = self.configuration(wo, wi) else { return 0.0 };
        let f = fresnel_dielectric(wo.dot(m), self.eta).0;
        let (pr, pt) = lobes.mask(f, 1.0 - f);
        if pr == 0.0 && pt == 0.0 {
            return 0.0;
        }
        let pdf_m = self.distr.pdf(upper(wo), m);
        if reflect {
            pdf_m / (4.0 * wo.dot(m).abs()) * pr / (pr + pt)
        } else {
            let denom = (wi.dot(m) + wo.dot(m) / etap).powi(2);
            pdf_m * wi.dot(m).abs() / denom * pt / (pr + pt)
        }
    }

    /// Samples a lobe among `lobes` by `uc` (in proportion to its Fresnel weight) and a direction
    /// in it by `u`; `None` where pbrt finds no sample (total internal reflection on the
    /// transmission lobe, a scattered direction on the wrong side, or the tangent plane).
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode, lobes: Lobes) -> Option<BsdfSample> {
        let radiance_scale = |etap: f32| match mode {
            TransportMode::Radiance => 1.0 / (etap * etap),
            TransportMode::Importance => 1.0,
        };
        if self.delta() {
            let r = fresnel_dielectric(wo.z, self.eta).0;
            let (pr, pt) = lobes.mask(r, 1.0 - r);
            if pr == 0.0 && pt == 0.0 {
                return None;
            }
            let (wi, f, flags, eta) = if uc < pr / (pr + pt) {
                let wi = Vec3::new(-wo.x, -wo.y, wo.z);
                (wi, r, BsdfFlags::REFLECTION, 1.0)
            } else {
                let (wi, etap) = refract(wo, Vec3::Z, self.eta)?;
                (wi, (1.0 - r) * radiance_scale(etap), BsdfFlags::TRANSMISSION, etap)
            };
            let pdf = if flags == BsdfFlags::REFLECTION { pr } else { pt } / (pr + pt);
            return (wi.z != 0.0).then(|| BsdfSample {
                wi,
                f: Rgb::splat(f / wi.z.abs()),
                pdf,
                flags: flags | BsdfFlags::SPECULAR,
                eta,
            });
        }
        if wo.z == 0.0 {
            return None;
        }
        let m = self.distr.sample(upper(wo), u);
        let cos_om = wo.dot(m);
        let r = fresnel_dielectric(cos_om, self.eta).0;
        let (pr, pt) = lobes.mask(r, 1.0 - r);
        if pr == 0.0 && pt == 0.0 {
            return None;
        }
        let pdf_m = self.distr.pdf(upper(wo), m);
        let dg = |wi: Vec3| self.distr.d(m) * self.g(wo, wi);
        if uc < pr / (pr + pt) {
            let wi = 2.0 * cos_om * m - wo;
            if wo.z * wi.z <= 0.0 {
                return None;
            }
            let pdf = pdf_m / (4.0 * cos_om.abs()) * pr / (pr + pt);
            let f = dg(wi) * r / (4.0 * wi.z * wo.z);
            return Some(BsdfSample {
                wi,
                f: Rgb::splat(f),
                pdf,
                flags: BsdfFlags::REFLECTION | BsdfFlags::GLOSSY,
                eta: 1.0,
            });
        }
        let (wi, etap) = refract(wo, m, self.eta)?;
        if wo.z * wi.z > 0.0 || wi.z == 0.0 {
            return None;
        }
        let denom = (wi.dot(m) + cos_om / etap).powi(2);
        let pdf = pdf_m * wi.dot(m).abs() / denom * pt / (pr + pt);
        let ft = dg(wi) * (1.0 - r) * (wi.dot(m) * cos_om / (wi.z * wo.z * denom)).abs() * radiance_scale(etap);
        Some(BsdfSample { wi, f: Rgb::splat(ft), pdf, flags: BsdfFlags::TRANSMISSION | BsdfFlags::GLOSSY, eta: etap })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::testutil::{assert_sample_matches_pdf, check_consistency_both_sides};

    const R: TransportMode = TransportMode::Radiance;
    /// χ² tests in this module (Šidák family).
    const FAMILY: usize = 6;

    fn dir(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z).normalize()
    }

    /// The smooth interface's delta lobes carry F and 1 − F (over η² for radiance entering), and
    /// a restricted query picks its lobe with probability 1.
    #[test]
    fn smooth_lobes_and_restrictions() {
        let i = LayerInterface::new(1.5, 0.0, 0.0);
        let wo = dir(0.3, 0.2, 0.9);
        let f = fresnel_dielectric(wo.z, 1.5).0;
        let r = i.sample(wo, 0.0, Vec2::ZERO, R, Lobes::All).unwrap();
        assert!(r.flags.contains(BsdfFlags::REFLECTION | BsdfFlags::SPECULAR));
        assert!((r.pdf - f).abs() < 1e-6 && (r.f.r * r.wi.z - f).abs() < 1e-6);
        let t = i.sample(wo, 0.0, Vec2::ZERO, R, Lobes::Transmission).unwrap();
        assert!(t.flags.contains(BsdfFlags::TRANSMISSION) && t.pdf == 1.0 && t.eta == 1.5);
        assert!((t.f.r * t.wi.z.abs() - (1.0 - f) / 2.25).abs() < 1e-6);
        let t = i.sample(wo, 0.0, Vec2::ZERO, TransportMode::Importance, Lobes::Transmission).unwrap();
        assert!((t.f.r * t.wi.z.abs() - (1.0 - f)).abs() < 1e-6);
        let r = i.sample(wo, 0.99, Vec2::ZERO, R, Lobes::Reflection).unwrap();
        assert!(r.flags.contains(BsdfFlags::REFLECTION) && r.pdf == 1.0);
        assert_eq!(i.eval(wo, r.wi, R), 0.0);
        // An index-matched interface only transmits, straight through.
        let m = LayerInterface::new(1.0, 0.3, 0.3);
        assert!(m.sample(wo, 0.5, Vec2::splat(0.5), R, Lobes::Reflection).is_none());
        let s = m.sample(wo, 0.5, Vec2::splat(0.5), R, Lobes::All).unwrap();
        assert!((s.wi + wo).length() < 1e-6 && s.pdf == 1.0);
        assert!(!m.is_specular() && i.is_specular());
    }

    #[test]
    fn rough_sample_eval_pdf_consistency() {
        for (ax, ay, eta) in [(0.3, 0.3, 1.5), (0.1, 0.4, 1.33), (0.5, 0.5, 1.0 / 1.5)] {
            let i = LayerInterface::new(eta, ax, ay);
            for lobes in [Lobes::All, Lobes::Reflection, Lobes::Transmission] {
                check_consistency_both_sides(
                    |wo, uc, u| i.sample(wo, uc, u, R, lobes),
                    |wo, wi| {
                        let restricted = match lobes {
                            Lobes::All => true,
                            Lobes::Reflection => wo.z * wi.z > 0.0,
                            Lobes::Transmission => wo.z * wi.z < 0.0,
                        };
                        if restricted {
                            Rgb::splat(i.eval(wo, wi, R))
                        } else {
                            Rgb::BLACK
                        }
                    },
                    |wo, wi| i.pdf(wo, wi, lobes),
                );
            }
        }
    }

    /// Importance-mode transmission is the adjoint of radiance mode: f_R(wo, wi)·η'² = f_I(wo, wi),
    /// and f_I(wo, wi) = f_R(wi, wo) (pbrt-v4 §9.5.2).
    #[test]
    fn transport_modes_are_adjoint() {
        let i = LayerInterface::new(1.5, 0.25, 0.4);
        let pairs = [(dir(0.3, 0.1, 0.9), dir(-0.2, 0.3, -0.8)), (dir(0.1, -0.6, -0.7), dir(0.5, 0.4, 0.6))];
        for (wo, wi) in pairs {
            let (fr, fi) = (i.eval(wo, wi, R), i.eval(wo, wi, TransportMode::Importance));
            let etap = if wo.z > 0.0 { 1.5f32 } else { 1.0 / 1.5 };
            assert!(fr > 0.0 && (fr * etap * etap - fi).abs() < 1e-4 * fi, "{fr} {fi}");
            assert!((fi - i.eval(wi, wo, R)).abs() < 1e-4 * fi);
        }
    }

    #[test]
    fn rough_sampling_chi2() {
        let cases = [
            (0.3, 0.3, 1.5, dir(0.3, 0.2, 0.8), Lobes::All),
            (0.2, 0.5, 1.5, dir(-0.7, 0.1, 0.3), Lobes::All),
            (0.3, 0.3, 1.5, dir(0.2, 0.1, -0.9), Lobes::All),
            (0.4, 0.4, 1.33, dir(0.5, 0.0, 0.5), Lobes::Transmission),
            (0.4, 0.4, 1.33, dir(0.5, 0.0, -0.5), Lobes::Reflection),
            (0.15, 0.15, 1.5, dir(0.1, 0.2, -0.8), Lobes::Transmission),
        ];
        for (k, (ax, ay, eta, wo, lobes)) in cases.into_iter().enumerate() {
            let i = LayerInterface::new(eta, ax, ay);
            assert_sample_matches_pdf(
                &format!("layer_interface_{k}"),
                FAMILY,
                wo,
                |wo, uc, u| i.sample(wo, uc, u, R, lobes),
                |wo, wi| i.pdf(wo, wi, lobes),
            );
        }
    }
}
