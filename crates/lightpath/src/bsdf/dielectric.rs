//! A smooth dielectric interface (Mitsuba's `dielectric`): a delta reflection lobe and a delta
//! refraction lobe, chosen in proportion to the exact unpolarised Fresnel reflectance, so that
//! each sampled lobe carries weight 1 (times its tint, and times 1/η² for refracted radiance).
//!
//! Also the table of named indices of refraction that Mitsuba accepts for `int_ior`/`ext_ior`.

use super::fresnel::fresnel_dielectric;
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::spectrum::Dispersion;
use crate::texture::{Texture, TextureContext};
use std::sync::Arc;

/// The named media Mitsuba 3 accepts in place of a number for an index of refraction, with its
/// values (measured around 589 nm, after Hecht, *Optics*; Mitsuba's `ior.h`). Names are matched
/// case-insensitively by [`lookup_ior`].
pub const NAMED_IORS: &[(&str, f32)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// Mitsuba's default interior index of refraction (`bk7`).
pub const DEFAULT_INT_IOR: f32 = 1.5046;
/// Mitsuba's default exterior index of refraction (`air`).
pub const DEFAULT_EXT_IOR: f32 = 1.000277;

/// The index of refraction of a named medium of [`NAMED_IORS`] (case-insensitive).
pub fn lookup_ior(name: &str) -> Option<f32> {
    let lower = name.to_lowercase();
    NAMED_IORS.iter().find(|(n, _)| *n == lower).map(|&(_, v)| v)
}

/// Parameters of a smooth dielectric (Mitsuba's `dielectric`), with Mitsuba's names.
#[derive(Clone, Debug, PartialEq)]
pub struct DielectricDesc {
    /// Index of refraction on the inside (the side opposite the normal).
    pub int_ior: f32,
    /// Index of refraction on the outside (the side the normal points to).
    pub ext_ior: f32,
    /// Tint of the reflected light (physically 1).
    pub specular_reflectance: Texture,
    /// Tint of the refracted light (physically 1).
    pub specular_transmittance: Texture,
    /// The inside's index by wavelength, for glass that disperses light: used for paths that
    /// have fixed a wavelength ([`crate::spectrum`]), `int_ior` for the others.
    pub dispersion: Option<Arc<Dispersion>>,
}

impl Default for DielectricDesc {
    /// Mitsuba's defaults: BK7 glass in air, untinted.
    fn default() -> DielectricDesc {
        DielectricDesc {
            int_ior: DEFAULT_INT_IOR,
            ext_ior: DEFAULT_EXT_IOR,
            specular_reflectance: Texture::value(1.0),
            specular_transmittance: Texture::value(1.0),
            dispersion: None,
        }
    }
}

/// The inside's index at `ctx`: by the path's wavelength where the glass disperses light and
/// the path has one, else the nominal `int_ior`.
pub(super) fn inside_index(int_ior: f32, dispersion: &Option<Arc<Dispersion>>, ctx: &TextureContext) -> f32 {
    match (dispersion, ctx.wavelength) {
        (Some(d), Some(lambda)) => d.eta(lambda),
        _ => int_ior,
    }
}

impl DielectricDesc {
    /// The BSDF with its textures evaluated at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> Dielectric {
        Dielectric::new(
            inside_index(self.int_ior, &self.dispersion, ctx) / self.ext_ior,
            self.specular_reflectance.eval(ctx),
            self.specular_transmittance.eval(ctx),
        )
    }
}

/// A smooth interface between two dielectrics of relative index η = η_int/η_ext.
#[derive(Clone, Debug)]
pub struct Dielectric {
    eta: f32,
    reflectance: Rgb,
    transmittance: Rgb,
}

/// Mirror reflection about the local normal.
pub(crate) fn reflect_z(w: Vec3) -> Vec3 {
    Vec3::new(-w.x, -w.y, w.z)
}

impl Dielectric {
    /// An interface of relative index `eta` = η_inside/η_outside with reflection and
    /// transmission tints.
    pub fn new(eta: f32, reflectance: Rgb, transmittance: Rgb) -> Dielectric {
        Dielectric { eta, reflectance, transmittance }
    }

    /// The relative index η_inside/η_outside.
    pub fn eta(&self) -> f32 {
        self.eta
    }

    /// Zero: both lobes are deltas.
    pub fn eval(&self, _wo: Vec3, _wi: Vec3, _mode: TransportMode) -> Rgb {
        Rgb::BLACK
    }

    /// Zero: both lobes are deltas.
    pub fn pdf(&self, _wo: Vec3, _wi: Vec3, _mode: TransportMode) -> f32 {
        0.0
    }

    /// Reflects with probability F(cos θo) (always under total internal reflection), refracts
    /// by Snell's law otherwise; `uc` makes the choice, `u` is unused.
    pub fn sample(&self, wo: Vec3, uc: f32, _u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let (r, cos_t, eta_it, eta_ti) = fresnel_dielectric(wo.z, self.eta);
        if uc < r {
            let wi = reflect_z(wo);
            let flags = BsdfFlags::REFLECTION | BsdfFlags::SPECULAR;
            Some(BsdfSample { wi, f: self.reflectance * (r / wi.z.abs()), pdf: r, flags, eta: 1.0 })
        } else {
            // Snell: the tangential component scales by η_i/η_t, cos θt has the sign of the far side.
            let wi = Vec3::new(-eta_ti * wo.x, -eta_ti * wo.y, cos_t);
            // Radiance is compressed into the smaller solid angle of the denser medium:
            // L_t = (η_t/η_i)² L_i, so radiance transport carries (η_i/η_t)² (Veach 1997 §5.2).
            let scale = match mode {
                TransportMode::Radiance => eta_ti * eta_ti,
                TransportMode::Importance => 1.0,
            };
            let t = 1.0 - r;
            let flags = BsdfFlags::TRANSMISSION | BsdfFlags::SPECULAR;
            Some(BsdfSample { wi, f: self.transmittance * (t * scale / cos_t.abs()), pdf: t, flags, eta: eta_it })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    const R: TransportMode = TransportMode::Radiance;
    const I: TransportMode = TransportMode::Importance;

    #[test]
    fn named_iors() {
        assert_eq!(lookup_ior("BK7"), Some(DEFAULT_INT_IOR));
        assert_eq!(lookup_ior("air"), Some(DEFAULT_EXT_IOR));
        assert_eq!(lookup_ior("Water Ice"), Some(1.31));
        assert_eq!(lookup_ior("diamond"), Some(2.419));
        assert_eq!(lookup_ior("unobtainium"), None);
        assert_eq!(NAMED_IORS.len(), 23);
    }

    /// Reflection is chosen with probability F (binomial, within 3σ), every per-sample weight
    /// f·|cos|/pdf in importance mode is exactly the lobe's tint (1), so R + T = 1; radiance
    /// mode scales the refracted weight by (η_i/η_t)²; directions follow the mirror and Snell.
    #[test]
    fn lobes_and_weights() {
        let mut rng = Pcg32::new(5, 1);
        for (eta, wo) in [
            (1.5, Vec3::Z),
            (1.5, Vec3::new(0.6, 0.2, 0.5)),
            (1.33, Vec3::new(-0.3, 0.1, -0.9)),
            (1.0 / 1.5, Vec3::new(0.1, 0.7, 0.3)),
            (1.5, Vec3::new(0.0, 0.3, -0.99)),
        ] {
            let wo = wo.normalize();
            let b = Dielectric::new(eta, Rgb::splat(1.0), Rgb::splat(1.0));
            let f = fresnel_dielectric(wo.z, eta).0;
            let n = 200_000;
            let mut reflected = 0usize;
            for _ in 0..n {
                let uc = rng.next_f32();
                let s = b.sample(wo, uc, Vec2::ZERO, I).unwrap();
                let s_rad = b.sample(wo, uc, Vec2::ZERO, R).unwrap();
                assert!((s.wi.length() - 1.0).abs() < 1e-5);
                let w = s.f.r * s.wi.z.abs() / s.pdf;
                assert!((w - 1.0).abs() < 1e-5, "importance weight {w}");
                let w_rad = s_rad.f.r * s_rad.wi.z.abs() / s_rad.pdf;
                if s.flags.contains(BsdfFlags::REFLECTION) {
                    reflected += 1;
                    assert!(s.wi.z * wo.z > 0.0 && (s.wi - reflect_z(wo)).length() < 1e-6);
                    assert_eq!(s.eta, 1.0);
                    assert!((w_rad - 1.0).abs() < 1e-5);
                } else {
                    assert!(s.wi.z * wo.z < 0.0);
                    // Snell's law: η_i sin θi = η_t sin θt, and the azimuth is reversed.
                    let (eta_i, eta_t) = if wo.z > 0.0 { (1.0, eta) } else { (eta, 1.0) };
                    let sin_o = (1.0 - wo.z * wo.z).sqrt();
                    let sin_i = (1.0 - s.wi.z * s.wi.z).sqrt();
                    assert!((eta_i * sin_o - eta_t * sin_i).abs() < 1e-5);
                    assert!(s.wi.x * wo.x <= 0.0 && s.wi.y * wo.y <= 0.0);
                    assert!((s.eta - eta_t / eta_i).abs() < 1e-6);
                    let expect = (eta_i / eta_t).powi(2);
                    assert!((w_rad - expect).abs() < 1e-5 * expect, "{w_rad} vs {expect}");
                }
            }
            let p = reflected as f64 / n as f64;
            let sigma = (f as f64 * (1.0 - f as f64) / n as f64).sqrt();
            assert!((p - f as f64).abs() <= 3.0 * sigma + 1e-9, "P(reflect) {p} vs F {f} (σ {sigma})");
        }
    }

    #[test]
    fn total_internal_reflection() {
        let b = Dielectric::new(1.5, Rgb::splat(1.0), Rgb::splat(1.0));
        // sin θ = 0.8 > 1/1.5 inside.
        let wo = Vec3::new(0.8, 0.0, -0.6);
        for uc in [0.0, 0.5, 0.999] {
            let s = b.sample(wo, uc, Vec2::ZERO, R).unwrap();
            assert!(s.flags.contains(BsdfFlags::REFLECTION) && s.pdf == 1.0 && s.wi.z < 0.0);
        }
        // Just inside the critical angle some light gets out.
        let wo = Vec3::new(0.6, 0.0, -0.8);
        assert!(b.sample(wo, 0.999, Vec2::ZERO, R).unwrap().flags.is_transmission());
    }

    /// At normal incidence F = ((η − 1)/(η + 1))², from either side.
    #[test]
    fn fresnel_at_normal_incidence() {
        for eta in [1.5f32, 1.33, 2.419] {
            let b = Dielectric::new(eta, Rgb::splat(1.0), Rgb::splat(1.0));
            let expect = ((eta - 1.0) / (eta + 1.0)).powi(2);
            for wo in [Vec3::Z, -Vec3::Z] {
                let s = b.sample(wo, 0.0, Vec2::ZERO, R).unwrap();
                assert!((s.pdf - expect).abs() < 1e-6, "{} vs {expect}", s.pdf);
                let s = b.sample(wo, 0.9999, Vec2::ZERO, R).unwrap();
                assert!((s.pdf - (1.0 - expect)).abs() < 1e-6 && s.wi == -wo);
            }
        }
    }

    #[test]
    fn tints_scale_the_weights() {
        let b = Dielectric::new(1.5, Rgb::new(0.5, 0.6, 0.7), Rgb::new(0.1, 0.2, 0.3));
        let wo = Vec3::new(0.3, 0.0, 0.9).normalize();
        let s = b.sample(wo, 0.0, Vec2::ZERO, I).unwrap();
        let w = s.f * (s.wi.z.abs() / s.pdf);
        assert!((w.g - 0.6).abs() < 1e-5);
        let s = b.sample(wo, 0.99, Vec2::ZERO, I).unwrap();
        let w = s.f * (s.wi.z.abs() / s.pdf);
        assert!((w.b - 0.3).abs() < 1e-5);
    }
}
