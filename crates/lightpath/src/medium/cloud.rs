//! pbrt-v4's procedural `cloud` medium: a density in [0, 1] from sums of Perlin noise, its
//! lookups perturbed by the noise's gradient for wisps, thinning with height, and thickened
//! below y = ½ of the medium's coordinate system up to solid at y ≤ 0 (pbrt-v4's
//! `CloudMedium::Density`).
//! The medium's coefficients are σ_a·d(x) and σ_s·d(x) inside its box and zero outside; d ≤ 1
//! makes σ_a + σ_s the majorant, as in pbrt.

use crate::math::{Mat4, Vec3};
use crate::texture::noise::{dnoise, noise};

/// The density field of a cloud.
#[derive(Clone, Debug, PartialEq)]
pub struct Cloud {
    /// World to the medium's coordinate system, where the field is defined.
    to_medium: Mat4,
    /// Scales the noise sum before it is clamped (pbrt's `density`).
    density: f32,
    /// How far the lookups are pushed along the noise's gradient (pbrt's `wispiness`).
    wispiness: f32,
    /// The noise's base frequency per unit of the medium's space (pbrt's `frequency`).
    frequency: f32,
}

impl Cloud {
    /// The field of a medium whose coordinate system `to_world` places; the parameters must be
    /// finite (errors say which is not).
    pub fn new(to_world: Mat4, density: f32, wispiness: f32, frequency: f32) -> Result<Cloud, String> {
        for (name, v) in [("density", density), ("wispiness", wispiness), ("frequency", frequency)] {
            if !v.is_finite() {
                return Err(format!("the cloud's {name} is {v}, not finite"));
            }
        }
        let to_medium = to_world.inverse();
        if !to_medium.is_finite() || to_world.determinant() == 0.0 {
            return Err(format!("the cloud's transform is not invertible: {to_world:?}"));
        }
        Ok(Cloud { to_medium, density, wispiness, frequency })
    }

    /// The density at world point `p`, in [0, 1].
    pub fn density(&self, p: Vec3) -> f32 {
        let p = self.to_medium.transform_point3(p);
        let mut q = p * self.frequency;
        if self.wispiness > 0.0 {
            // Two octaves of displacement along the noise's gradient.
            let (mut omega, mut lambda) = (0.05 * self.wispiness, 10.0);
            for _ in 0..2 {
                q += omega * dnoise(lambda * q);
                omega *= 0.5;
                lambda *= 1.99;
            }
        }
        // Five octaves of noise (pbrt's weights: ½, ¼, …, frequencies ×1.99).
        let (mut d, mut omega, mut lambda) = (0.0, 0.5, 1.0);
        for _ in 0..5 {
            d += omega * noise(lambda * q);
            omega *= 0.5;
            lambda *= 1.99;
        }
        // Thinner with height; below y = ½ thickened, up to solid at y ≤ 0.
        let d = ((1.0 - p.y) * 4.5 * self.density * d).clamp(0.0, 1.0) + 2.0 * (0.5 - p.y).max(0.0);
        d.clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The field follows pbrt's formula: wholly dense at and below y = 0 (where the altitude
    /// term alone reaches 1), bounded by [0, 1], and, without wisps, the clamped noise sum at
    /// the point itself (checked against the sum written out here from `noise`).
    #[test]
    fn density_follows_pbrts_formula() {
        let c = Cloud::new(Mat4::IDENTITY, 2.0, 1.0, 5.0).unwrap();
        for i in 0..200 {
            let x = (i as f32 * 0.618).fract();
            let z = (i as f32 * 0.377).fract();
            assert_eq!(c.density(Vec3::new(x, 0.0, z)), 1.0, "solid at y = 0");
            let d = c.density(Vec3::new(x, (i as f32 * 0.131).fract(), z));
            assert!((0.0..=1.0).contains(&d), "{d}");
        }
        let still = Cloud::new(Mat4::IDENTITY, 1.5, 0.0, 3.0).unwrap();
        for i in 0..50 {
            let p = Vec3::new((i as f32 * 0.618).fract(), 0.5 + 0.5 * (i as f32 * 0.377).fract(), 0.3);
            let q = p * 3.0;
            let sum: f32 = (0..5).map(|k| 0.5f32.powi(k + 1) * noise(1.99f32.powi(k) * q)).sum();
            let want = ((1.0 - p.y) * 4.5 * 1.5 * sum).clamp(0.0, 1.0);
            assert!((still.density(p) - want).abs() < 1e-5, "{} vs {want}", still.density(p));
        }
        // The medium's transform: a cloud moved up by 1 is solid at world y = 1.
        let moved = Cloud::new(Mat4::from_translation(Vec3::Y), 2.0, 1.0, 5.0).unwrap();
        assert_eq!(moved.density(Vec3::new(0.3, 1.0, 0.7)), 1.0);
        assert!(Cloud::new(Mat4::ZERO, 1.0, 1.0, 1.0).is_err());
        assert!(Cloud::new(Mat4::IDENTITY, f32::NAN, 1.0, 1.0).is_err());
    }

    /// Wisps move the lookup by about 0.05·wispiness·|∇noise|: the field changes where
    /// wispiness is on, and by a bounded amount.
    #[test]
    fn wisps_perturb_the_lookup() {
        let plain = Cloud::new(Mat4::IDENTITY, 1.0, 0.0, 5.0).unwrap();
        let wispy = Cloud::new(Mat4::IDENTITY, 1.0, 1.0, 5.0).unwrap();
        let (mut inside, mut changed) = (0, 0);
        for i in 0..400 {
            let p = Vec3::new((i as f32 * 0.618).fract(), 0.55 + 0.4 * (i as f32 * 0.377).fract(), 0.2);
            let (a, b) = (plain.density(p), wispy.density(p));
            // Where both are clamped to 0 or 1, a moved lookup need not show.
            if a > 0.0 && a < 1.0 {
                inside += 1;
                changed += usize::from((a - b).abs() > 1e-4);
            }
        }
        assert!(inside > 50 && changed * 10 >= inside * 9, "wisps changed {changed} of {inside} lookups");
    }
}
