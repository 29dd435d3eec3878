//! Lambertian reflection, f = ρ/π, sampled in proportion to cos θ (Malley's method).

use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::sampling::{cosine_hemisphere_pdf, sample_cosine_hemisphere};
use std::f32::consts::FRAC_1_PI;

/// Mitsuba's `diffuse`: reflects only into the hemisphere of `wo`.
#[derive(Clone, Debug)]
pub struct Diffuse {
    reflectance: Rgb,
}

impl Diffuse {
    /// A diffuse BSDF of albedo `reflectance`.
    pub fn new(reflectance: Rgb) -> Diffuse {
        Diffuse { reflectance }
    }
    /// ρ/π when both directions are above the surface, else 0.
    pub fn eval(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> Rgb {
        if wo.z > 0.0 && wi.z > 0.0 {
            self.reflectance * FRAC_1_PI
        } else {
            Rgb::BLACK
        }
    }
    /// Cosine-weighted hemisphere sample.
    pub fn sample(&self, wo: Vec3, _uc: f32, u: Vec2, _mode: TransportMode) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = sample_cosine_hemisphere(u);
        let pdf = cosine_hemisphere_pdf(wi.z);
        let flags = BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE;
        (pdf > 0.0).then(|| BsdfSample { wi, f: self.reflectance * FRAC_1_PI, pdf, flags, eta: 1.0 })
    }
    /// cos θi / π above the surface.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> f32 {
        if wo.z > 0.0 && wi.z > 0.0 {
            cosine_hemisphere_pdf(wi.z)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::testing::Chi2Test;

    const R: TransportMode = TransportMode::Radiance;

    /// sample() must agree with eval() and pdf(), and f·cos/pdf must equal the albedo.
    #[test]
    fn sample_eval_pdf_consistency() {
        let rho = Rgb::new(0.2, 0.5, 0.9);
        let b = Diffuse::new(rho);
        let mut rng = Pcg32::new(11, 0);
        for _ in 0..10_000 {
            let wo = crate::sampling::sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let u = Vec2::new(rng.next_f32(), rng.next_f32());
            match b.sample(wo, rng.next_f32(), u, R) {
                None => assert!(wo.z <= 0.0),
                Some(s) => {
                    assert!(wo.z > 0.0 && s.wi.z > 0.0);
                    assert!((s.wi.length() - 1.0).abs() < 1e-5);
                    let f = b.eval(wo, s.wi, R);
                    assert_eq!(f, s.f);
                    assert!((b.pdf(wo, s.wi, R) - s.pdf).abs() <= 1e-5 * s.pdf);
                    let w = s.f * s.wi.z / s.pdf;
                    for c in 0..3 {
                        assert!((w[c] - rho[c]).abs() < 1e-4 * rho[c].max(1e-3), "{w:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn black_from_behind_and_reciprocal() {
        let b = Diffuse::new(Rgb::splat(0.7));
        let (a, c) = (Vec3::new(0.3, 0.1, 0.9).normalize(), Vec3::new(-0.5, 0.2, 0.4).normalize());
        assert_eq!(b.eval(a, c, R), b.eval(c, a, R));
        assert!(b.eval(-a, c, R).is_black() && b.pdf(-a, c, R) == 0.0);
        assert!(b.eval(a, -c, R).is_black() && b.pdf(a, -c, R) == 0.0);
    }

    #[test]
    fn sampling_chi2() {
        let b = Diffuse::new(Rgb::splat(0.5));
        let wo = Vec3::new(0.3, 0.4, 0.5).normalize();
        Chi2Test::spherical("diffuse_bsdf")
            .run(|u| b.sample(wo, 0.5, u, R).map(|s| s.wi), |wi: Vec3| b.pdf(wo, wi, R))
            .assert_passed();
    }
}
