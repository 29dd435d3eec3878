//! Microfacet normal distributions (Walter et al. 2007, "Microfacet Models for Refraction
//! through Rough Surfaces"): GGX / Trowbridge–Reitz and Beckmann, anisotropic, with Smith
//! masking. GGX samples the normals visible from the outgoing direction (Heitz 2018, "Sampling
//! the GGX Distribution of Visible Normals", JCGT 7(4)); Beckmann samples D(m)·cos θm.
//!
//! Directions are in the local frame of the macro-surface (+z the normal). Masking–shadowing
//! is the separable Smith form G(wo, wi) = G1(wo)·G1(wi), the form Mitsuba 3 uses, so rough
//! BSDFs here and there estimate the same reflectance.

use crate::math::{Vec2, Vec3};
use std::f32::consts::PI;

/// Roughness floor: below it the distributions stop being representable in f32.
pub const MIN_ALPHA: f32 = 1e-4;

/// Which normal distribution (Mitsuba's `distribution` parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MicrofacetKind {
    /// GGX / Trowbridge–Reitz: long tails.
    Ggx,
    /// Beckmann: a Gaussian distribution of slopes.
    Beckmann,
}

/// Which Smith masking–shadowing term a model uses with its distribution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Masking {
    /// G1(wo)·G1(wi), Mitsuba 3's form.
    #[default]
    Separable,
    /// 1 / (1 + Λ(wo) + Λ(wi)), the height-correlated form of pbrt-v4 (§9.6.3; Heitz 2014,
    /// "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs", eq. 99).
    HeightCorrelated,
}

/// An anisotropic microfacet distribution with roughness α along local x and y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Microfacet {
    /// The distribution.
    pub kind: MicrofacetKind,
    /// Roughness along x.
    pub alpha_x: f32,
    /// Roughness along y.
    pub alpha_y: f32,
}

/// The error function, |error| < 1.5·10⁻⁷ (Abramowitz & Stegun 7.1.26).
fn erf(x: f32) -> f32 {
    let t = 1.0 / (1.0 + 0.3275911 * x.abs());
    let poly = t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    let y = 1.0 - poly * (-x * x).exp();
    y.copysign(x)
}

impl Microfacet {
    /// A distribution of roughness (αx, αy), clamped to [`MIN_ALPHA`] to stay finite.
    pub fn new(kind: MicrofacetKind, alpha_x: f32, alpha_y: f32) -> Microfacet {
        Microfacet { kind, alpha_x: alpha_x.max(MIN_ALPHA), alpha_y: alpha_y.max(MIN_ALPHA) }
    }

    /// GGX of roughness (αx, αy).
    pub fn ggx(alpha_x: f32, alpha_y: f32) -> Microfacet {
        Microfacet::new(MicrofacetKind::Ggx, alpha_x, alpha_y)
    }

    /// The normal distribution D(m) per unit solid angle of m, with ∫ D(m) cos θm dω = 1.
    pub fn d(&self, m: Vec3) -> f32 {
        if m.z <= 0.0 {
            return 0.0;
        }
        let (ax, ay) = (self.alpha_x, self.alpha_y);
        match self.kind {
            MicrofacetKind::Ggx => {
                let e = (m.x / ax).powi(2) + (m.y / ay).powi(2) + m.z * m.z;
                1.0 / (PI * ax * ay * e * e)
            }
            MicrofacetKind::Beckmann => {
                let z2 = m.z * m.z;
                let tan2_over_alpha2 = ((m.x / ax).powi(2) + (m.y / ay).powi(2)) / z2;
                (-tan2_over_alpha2).exp() / (PI * ax * ay * z2 * z2)
            }
        }
    }

    /// Smith's Λ(w): the mean invisible projected area of microfacets toward w.
    pub fn lambda(&self, w: Vec3) -> f32 {
        let z2 = w.z * w.z;
        if z2 == 0.0 {
            return f32::INFINITY;
        }
        // α(w)²·tan²θ: the roughness projected onto the plane of w.
        let a2_tan2 = ((w.x * self.alpha_x).powi(2) + (w.y * self.alpha_y).powi(2)) / z2;
        match self.kind {
            MicrofacetKind::Ggx => 0.5 * (-1.0 + (1.0 + a2_tan2).sqrt()),
            MicrofacetKind::Beckmann => {
                if a2_tan2 == 0.0 {
                    return 0.0;
                }
                let a = 1.0 / a2_tan2.sqrt();
                0.5 * (erf(a) - 1.0) + (-a * a).exp() / (2.0 * a * PI.sqrt())
            }
        }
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

    /// Masking–shadowing of the given form; both forms are 0 where either direction sees the
    /// back of m.
    pub fn masking(&self, form: Masking, wo: Vec3, wi: Vec3, m: Vec3) -> f32 {
        match form {
            Masking::Separable => self.g(wo, wi, m),
            Masking::HeightCorrelated => {
                if wo.dot(m) * wo.z <= 0.0 || wi.dot(m) * wi.z <= 0.0 {
                    return 0.0;
                }
                1.0 / (1.0 + self.lambda(wo) + self.lambda(wi))
            }
        }
    }

    /// Samples a microfacet normal for the direction `w` (w.z > 0): the visible normals for
    /// GGX, D(m)·cos θm for Beckmann. Its density is [`Self::pdf`].
    pub fn sample(&self, w: Vec3, u: Vec2) -> Vec3 {
        match self.kind {
            MicrofacetKind::Ggx => self.sample_visible_ggx(w, u),
            MicrofacetKind::Beckmann => self.sample_beckmann(u),
        }
    }

    /// The density of [`Self::sample`] per unit solid angle of m: G1(w, m)·max(0, w·m)·D(m)/w.z
    /// for GGX, D(m)·cos θm for Beckmann.
    pub fn pdf(&self, w: Vec3, m: Vec3) -> f32 {
        match self.kind {
            MicrofacetKind::Ggx => {
                if w.z <= 0.0 {
                    return 0.0;
                }
                self.g1(w, m) * w.dot(m).max(0.0) * self.d(m) / w.z
            }
            MicrofacetKind::Beckmann => self.d(m) * m.z.max(0.0),
        }
    }

    fn sample_visible_ggx(&self, w: Vec3, u: Vec2) -> Vec3 {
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

    fn sample_beckmann(&self, u: Vec2) -> Vec3 {
        let (ax, ay) = (self.alpha_x, self.alpha_y);
        // The azimuth of an anisotropic Gaussian of slopes, then its radial slope² (pbrt-v3
        // §8.4.3, Walter et al. 2007 eq. 28 for the isotropic case).
        let phi = if ax == ay {
            2.0 * PI * u.y
        } else {
            let mut phi = (ay / ax * (2.0 * PI * u.y + 0.5 * PI).tan()).atan();
            if u.y > 0.5 {
                phi += PI;
            }
            phi
        };
        let (sin_phi, cos_phi) = phi.sin_cos();
        let inv_a2 = (cos_phi / ax).powi(2) + (sin_phi / ay).powi(2);
        let tan2 = -(1.0 - u.x).max(f32::MIN_POSITIVE).ln() / inv_a2;
        let cos_theta = 1.0 / (1.0 + tan2).sqrt();
        let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
        Vec3::new(sin_theta * cos_phi, sin_theta * sin_phi, cos_theta)
    }
}

/// A distribution whose x axis is turned about the normal: [`Microfacet`]'s αx lies along the
/// unit tangent-plane direction `axis` = (cos φ, sin φ) of the local frame, αy along
/// (−sin φ, cos φ). glTF's `KHR_materials_anisotropy` orients its roughness this way, by a
/// direction in tangent space rather than by the frame's own tangent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurnedMicrofacet {
    /// The distribution in the turned frame.
    pub dist: Microfacet,
    axis: Vec2,
}

impl TurnedMicrofacet {
    /// `dist` along the frame's own axes (φ = 0).
    pub fn aligned(dist: Microfacet) -> TurnedMicrofacet {
        TurnedMicrofacet { dist, axis: Vec2::X }
    }

    /// `dist` with its x axis along `axis` (normalised; a zero or non-finite `axis` leaves the
    /// frame's axes).
    pub fn turned(dist: Microfacet, axis: Vec2) -> TurnedMicrofacet {
        let axis = axis.try_normalize().unwrap_or(Vec2::X);
        TurnedMicrofacet { dist, axis }
    }

    /// Local coordinates to the turned frame's (a rotation by −φ); exact for φ = 0.
    fn lobe_coords(&self, v: Vec3) -> Vec3 {
        let Vec2 { x: c, y: s } = self.axis;
        Vec3::new(c * v.x + s * v.y, c * v.y - s * v.x, v.z)
    }

    /// The turned frame's coordinates to local ones (a rotation by φ).
    fn local_coords(&self, v: Vec3) -> Vec3 {
        let Vec2 { x: c, y: s } = self.axis;
        Vec3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
    }

    /// [`Microfacet::d`].
    pub fn d(&self, m: Vec3) -> f32 {
        self.dist.d(self.lobe_coords(m))
    }

    /// [`Microfacet::g`].
    pub fn g(&self, wo: Vec3, wi: Vec3, m: Vec3) -> f32 {
        self.dist.g(self.lobe_coords(wo), self.lobe_coords(wi), self.lobe_coords(m))
    }

    /// [`Microfacet::sample`], in local coordinates.
    pub fn sample(&self, w: Vec3, u: Vec2) -> Vec3 {
        self.local_coords(self.dist.sample(self.lobe_coords(w), u))
    }

    /// [`Microfacet::pdf`].
    pub fn pdf(&self, w: Vec3, m: Vec3) -> f32 {
        self.dist.pdf(self.lobe_coords(w), self.lobe_coords(m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::testing::Chi2Test;

    /// Number of chi-square tests below (Šidák family).
    const FAMILY: usize = 8;

    /// ∫ D(m) cos θm dω = 1 and ∫ pdf(w, m) dω = 1, by quadrature over (cos θ, φ); and the
    /// masking of either distribution conserves projected area: ∫ G1(w, m) max(0, w·m) D(m) dω = w.z.
    #[test]
    fn normalized() {
        for (kind, ax, ay) in [
            (MicrofacetKind::Ggx, 0.1, 0.1),
            (MicrofacetKind::Ggx, 0.5, 0.2),
            (MicrofacetKind::Ggx, 1.0, 1.0),
            (MicrofacetKind::Beckmann, 0.2, 0.2),
            (MicrofacetKind::Beckmann, 0.6, 0.3),
        ] {
            let d = Microfacet::new(kind, ax, ay);
            let w = Vec3::new(0.6, -0.3, 0.74).normalize();
            let (n_t, n_p) = (2000, 400);
            let (mut s1, mut s2, mut s3) = (0f64, 0f64, 0f64);
            for i in 0..n_t {
                let ct = (i as f64 + 0.5) / n_t as f64;
                let st = (1.0 - ct * ct).sqrt();
                for j in 0..n_p {
                    let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / n_p as f64;
                    let m = Vec3::new((st * phi.cos()) as f32, (st * phi.sin()) as f32, ct as f32);
                    let dw = (1.0 / n_t as f64) * (2.0 * std::f64::consts::PI / n_p as f64);
                    s1 += d.d(m) as f64 * ct * dw;
                    s2 += d.pdf(w, m) as f64 * dw;
                    s3 += (d.g1(w, m) * w.dot(m).max(0.0) * d.d(m)) as f64 * dw;
                }
            }
            assert!((s1 - 1.0).abs() < 2e-3, "∫D cos = {s1} for {ax},{ay}");
            assert!((s2 - 1.0).abs() < 2e-3, "∫pdf = {s2} for {ax},{ay}");
            assert!((s3 - w.z as f64).abs() < 3e-3, "projected area {s3} vs {} for {kind:?} {ax},{ay}", w.z);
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
            let d = Microfacet::ggx(ax, ay);
            let w = w.normalize();
            Chi2Test::spherical(format!("ggx_visible_normals_{i}"))
                .test_count(FAMILY)
                .run(|u| Some(d.sample(w, u)), |m: Vec3| d.pdf(w, m))
                .assert_passed();
        }
    }

    #[test]
    fn beckmann_sampling_chi2() {
        for (i, (ax, ay)) in [(0.3, 0.3), (0.1, 0.5), (0.8, 0.6)].into_iter().enumerate() {
            let d = Microfacet::new(MicrofacetKind::Beckmann, ax, ay);
            Chi2Test::spherical(format!("beckmann_normals_{i}"))
                .test_count(FAMILY)
                .run(|u| Some(d.sample(Vec3::Z, u)), |m: Vec3| d.pdf(Vec3::Z, m))
                .assert_passed();
        }
    }

    /// A distribution turned by a quarter turn is the one with αx and αy swapped, and one
    /// turned by φ gives at m the value the aligned one gives at m turned by −φ.
    #[test]
    fn turned_distribution_rotates_its_axes() {
        let dist = Microfacet::ggx(0.6, 0.1);
        let quarter = TurnedMicrofacet::turned(dist, Vec2::new(0.0, 2.0));
        let swapped = Microfacet::ggx(0.1, 0.6);
        let (w, wi) = (Vec3::new(0.5, -0.2, 0.8).normalize(), Vec3::new(-0.3, 0.4, 0.7).normalize());
        let m = (w + wi).normalize();
        let close = |a: f32, b: f32| (a - b).abs() <= 1e-5 * b.abs().max(1.0);
        assert!(close(quarter.d(m), swapped.d(m)), "{} vs {}", quarter.d(m), swapped.d(m));
        assert!(close(quarter.g(w, wi, m), swapped.g(w, wi, m)));
        assert!(close(quarter.pdf(w, m), swapped.pdf(w, m)));
        let s = quarter.sample(w, Vec2::new(0.3, 0.8));
        assert!((s - swapped.sample(w, Vec2::new(0.3, 0.8))).length() < 1e-5, "{s}");
        let phi = 0.7f32;
        let turned = TurnedMicrofacet::turned(dist, Vec2::new(phi.cos(), phi.sin()));
        let back = |v: Vec3| Vec3::new(phi.cos() * v.x + phi.sin() * v.y, phi.cos() * v.y - phi.sin() * v.x, v.z);
        assert!(close(turned.d(m), dist.d(back(m))));
        // φ = 0 is the distribution itself, bit for bit.
        let aligned = TurnedMicrofacet::aligned(dist);
        assert_eq!(aligned.d(m), dist.d(m));
        assert_eq!(aligned.sample(w, Vec2::new(0.3, 0.8)), dist.sample(w, Vec2::new(0.3, 0.8)));
    }

    #[test]
    fn turned_visible_normal_sampling_chi2() {
        let d = TurnedMicrofacet::turned(Microfacet::ggx(0.5, 0.08), Vec2::new(0.8, 0.6));
        let w = Vec3::new(0.4, -0.5, 0.6).normalize();
        Chi2Test::spherical("ggx_turned_visible_normals")
            .test_count(FAMILY)
            .run(|u| Some(d.sample(w, u)), |m: Vec3| d.pdf(w, m))
            .assert_passed();
    }

    #[test]
    fn erf_matches_known_values() {
        for (x, v) in [(0.0, 0.0), (0.5, 0.5204999), (1.0, 0.8427008), (2.0, 0.9953223), (-1.0, -0.8427008)] {
            assert!((erf(x) - v).abs() < 2e-6, "erf({x}) = {}", erf(x));
        }
    }

    #[test]
    fn sampled_normals_are_visible() {
        let d = Microfacet::ggx(0.4, 0.1);
        let mut rng = Pcg32::new(3, 0);
        for _ in 0..10_000 {
            let w = Vec3::new(rng.next_f32() - 0.5, rng.next_f32() - 0.5, rng.next_f32() + 0.01).normalize();
            let m = d.sample(w, Vec2::new(rng.next_f32(), rng.next_f32()));
            assert!(m.z > 0.0 && (m.length() - 1.0).abs() < 1e-4 && m.dot(w) >= -1e-4);
        }
    }
}
