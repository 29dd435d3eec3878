//! The GGX / Trowbridge–Reitz microfacet distribution (Trowbridge & Reitz 1975; Walter et al.
//! 2007), anisotropic, with Smith masking and sampling of the visible normals (Heitz 2018,
//! "Sampling the GGX Distribution of Visible Normals", JCGT 7(4)).
//!
//! Directions are in the local frame of the macro-surface (+z the normal). Masking–shadowing
//! is the separable Smith form G(wo, wi) = G1(wo)·G1(wi), the form Mitsuba 3 uses, so rough
//! BSDFs here and there estimate the same reflectance.

use crate::math::{Vec2, Vec3};
use std::f32::consts::PI;

/// Roughness below which a lobe is treated as a mirror-like delta by callers that choose to.
pub const MIN_ALPHA: f32 = 1e-4;

/// An anisotropic GGX distribution with roughness α along local x and y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrowbridgeReitz {
    /// Roughness along x.
    pub alpha_x: f32,
    /// Roughness along y.
    pub alpha_y: f32,
}

impl TrowbridgeReitz {
    /// A distribution of roughness (αx, αy), clamped to [`MIN_ALPHA`] to stay finite.
    pub fn new(alpha_x: f32, alpha_y: f32) -> TrowbridgeReitz {
        TrowbridgeReitz { alpha_x: alpha_x.max(MIN_ALPHA), alpha_y: alpha_y.max(MIN_ALPHA) }
    }

    /// The normal distribution D(m) per unit solid angle of m, with ∫ D(m) cos θm dω = 1.
    pub fn d(&self, m: Vec3) -> f32 {
        if m.z <= 0.0 {
            return 0.0;
        }
        let (ax, ay) = (self.alpha_x, self.alpha_y);
        let e = (m.x / ax).powi(2) + (m.y / ay).powi(2) + m.z * m.z;
        1.0 / (PI * ax * ay * e * e)
    }

    /// Smith's Λ(w): the mean invisible projected area of microfacets toward w.
    pub fn lambda(&self, w: Vec3) -> f32 {
        let z2 = w.z * w.z;
        if z2 == 0.0 {
            return f32::INFINITY;
        }
        let a2_tan2 = ((w.x * self.alpha_x).powi(2) + (w.y * self.alpha_y).powi(2)) / z2;
        0.5 * (-1.0 + (1.0 + a2_tan2).sqrt())
    }

    /// Smith masking of direction w by microfacets of normal m: 1/(1+Λ(w)) where w sees the
    /// front of m from the front of the macro-surface, else 0.
    pub fn g1(&self, w: Vec3, m: Vec3) -> f32 {
        if w.dot(m) * w.z <= 0.0 {
            return 0.0;
        }
        1.0 / (1.0 + self.lambda(w))
    }

    /// Separable masking–shadowing G1(wo, m)·G1(wi, m).
    pub fn g(&self, wo: Vec3, wi: Vec3, m: Vec3) -> f32 {
        self.g1(wo, m) * self.g1(wi, m)
    }

    /// Samples a microfacet normal visible from `w` (w.z > 0), with pdf [`Self::pdf_visible`].
    pub fn sample_visible(&self, w: Vec3, u: Vec2) -> Vec3 {
        // Stretch to the unit-roughness configuration, where visible normals are a
        // projected hemisphere.
        let wh = Vec3::new(self.alpha_x * w.x, self.alpha_y * w.y, w.z).normalize();
        let len_sq = wh.x * wh.x + wh.y * wh.y;
        let t1 = if len_sq > 0.0 { Vec3::new(-wh.y, wh.x, 0.0) / len_sq.sqrt() } else { Vec3::X };
        let t2 = wh.cross(t1);
        // A uniform disk point, warped onto the part of the disk seen from wh.
        let r = u.x.sqrt();
        let phi = 2.0 * PI * u.y;
        let (p1, mut p2) = (r * phi.cos(), r * phi.sin());
        let s = 0.5 * (1.0 + wh.z);
        p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * p2;
        let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * wh;
        // Unstretch.
        Vec3::new(self.alpha_x * nh.x, self.alpha_y * nh.y, nh.z.max(1e-6)).normalize()
    }

    /// The density of visible normals seen from `w`: G1(w, m)·max(0, w·m)·D(m) / w.z.
    pub fn pdf_visible(&self, w: Vec3, m: Vec3) -> f32 {
        if w.z <= 0.0 {
            return 0.0;
        }
        self.g1(w, m) * w.dot(m).max(0.0) * self.d(m) / w.z
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::testing::Chi2Test;

    /// Number of chi-square tests below (Šidák family).
    const FAMILY: usize = 4;

    /// ∫ D(m) cos θm dω = 1 and ∫ D_w(m) dω = 1, by quadrature over (cos θ, φ).
    #[test]
    fn normalized() {
        for (ax, ay) in [(0.1, 0.1), (0.5, 0.2), (1.0, 1.0)] {
            let d = TrowbridgeReitz::new(ax, ay);
            let w = Vec3::new(0.6, -0.3, 0.74).normalize();
            let (n_t, n_p) = (2000, 400);
            let (mut s1, mut s2) = (0f64, 0f64);
            for i in 0..n_t {
                let ct = (i as f64 + 0.5) / n_t as f64;
                let st = (1.0 - ct * ct).sqrt();
                for j in 0..n_p {
                    let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / n_p as f64;
                    let m = Vec3::new((st * phi.cos()) as f32, (st * phi.sin()) as f32, ct as f32);
                    let dw = (1.0 / n_t as f64) * (2.0 * std::f64::consts::PI / n_p as f64);
                    s1 += d.d(m) as f64 * ct * dw;
                    s2 += d.pdf_visible(w, m) as f64 * dw;
                }
            }
            assert!((s1 - 1.0).abs() < 2e-3, "∫D cos = {s1} for {ax},{ay}");
            assert!((s2 - 1.0).abs() < 2e-3, "∫D_w = {s2} for {ax},{ay}");
        }
    }

    #[test]
    fn visible_normal_sampling_chi2() {
        for (i, (ax, ay, w)) in [
            (0.3, 0.3, Vec3::new(0.0, 0.0, 1.0)),
            (0.2, 0.6, Vec3::new(0.5, 0.5, 0.3)),
            (0.8, 0.8, Vec3::new(0.99, 0.0, 0.05)),
            (0.05, 0.1, Vec3::new(-0.3, 0.2, 0.9)),
        ]
        .into_iter()
        .enumerate()
        {
            let d = TrowbridgeReitz::new(ax, ay);
            let w = w.normalize();
            Chi2Test::spherical(format!("ggx_visible_normals_{i}"))
                .test_count(FAMILY)
                .run(|u| Some(d.sample_visible(w, u)), |m: Vec3| d.pdf_visible(w, m))
                .assert_passed();
        }
    }

    #[test]
    fn sampled_normals_are_visible() {
        let d = TrowbridgeReitz::new(0.4, 0.1);
        let mut rng = Pcg32::new(3, 0);
        for _ in 0..10_000 {
            let w = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() + 0.01).normalize();
            let m = d.sample_visible(w, Vec2::new(rng.next_f32(), rng.next_f32()));
            assert!(m.z > 0.0 && (m.length() - 1.0).abs() < 1e-4 && m.dot(w) >= -1e-4);
        }
    }
}
