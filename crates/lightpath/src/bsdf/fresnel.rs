//! Fresnel reflectance of smooth interfaces, and the refracted direction.

use crate::color::Rgb;
use crate::math::Vec3;

/// Unpolarised Fresnel reflectance of a dielectric interface and the refracted cosine.
///
/// `cos_theta_i` is the cosine of the incident direction with the normal (negative: the
/// direction is on the inside); `eta` is the relative index η_inside/η_outside. Returns
/// `(R, cos θt, η_it, η_ti)` where cos θt has the opposite sign of cos θi (0 under total
/// internal reflection, where R = 1) and η_it/η_ti are the relative indices in the
/// direction of travel (after Mitsuba 3's `fresnel`, from the exact Fresnel equations).
pub fn fresnel_dielectric(cos_theta_i: f32, eta: f32) -> (f32, f32, f32, f32) {
    let outside = cos_theta_i >= 0.0;
    let (eta_it, eta_ti) = if outside { (eta, 1.0 / eta) } else { (1.0 / eta, eta) };
    // Snell's law, squared: sin²θt = sin²θi / η².
    let cos_i = cos_theta_i.abs();
    let cos_t_sq = 1.0 - eta_ti * eta_ti * (1.0 - cos_i * cos_i);
    if cos_t_sq <= 0.0 {
        return (1.0, 0.0, eta_it, eta_ti);
    }
    let cos_t = cos_t_sq.sqrt();
    // Amplitude reflection coefficients for the two polarisations.
    let r_s = (cos_i - eta_it * cos_t) / (cos_i + eta_it * cos_t);
    let r_p = (eta_it * cos_i - cos_t) / (eta_it * cos_i + cos_t);
    let r = 0.5 * (r_s * r_s + r_p * r_p);
    (r, if outside { -cos_t } else { cos_t }, eta_it, eta_ti)
}

/// Fresnel reflectance of a conductor with complex index η + ik per channel, for incident
/// cosine `cos_theta_i` ≥ 0 from the outside (exact unpolarised formula, as in pbrt-v4
/// §9.3.6 and Mitsuba 3's `fresnel_conductor`).
pub fn fresnel_conductor(cos_theta_i: f32, eta: Rgb, k: Rgb) -> Rgb {
    let c = cos_theta_i.clamp(0.0, 1.0);
    let f = |eta: f32, k: f32| -> f32 {
        let (c2, s2) = (c * c, 1.0 - c * c);
        let (eta2, k2) = (eta * eta, k * k);
        let t0 = eta2 - k2 - s2;
        let a2_plus_b2 = (t0 * t0 + 4.0 * eta2 * k2).max(0.0).sqrt();
        let t1 = a2_plus_b2 + c2;
        let a = (0.5 * (a2_plus_b2 + t0)).max(0.0).sqrt();
        let t2 = 2.0 * c * a;
        let rs = (t1 - t2) / (t1 + t2);
        let t3 = c2 * a2_plus_b2 + s2 * s2;
        let t4 = t2 * s2;
        let rp = rs * (t3 - t4) / (t3 + t4);
        let r = 0.5 * (rp + rs);
        if r.is_finite() {
            r.clamp(0.0, 1.0)
        } else {
            1.0
        }
    };
    Rgb::new(f(eta.r, k.r), f(eta.g, k.g), f(eta.b, k.b))
}

/// The diffuse Fresnel reflectance F_dr(η): the hemispherical average ∫ F(cos θ) 2 cos θ dcos θ
/// of a smooth interface of relative index `eta` lit by a uniform (cosine-weighted) radiance,
/// by the polynomial fits Mitsuba 3 uses: Egan & Hilgeman (1973) for η < 1, d'Eon & Irving
/// (2011, "A quantized-diffusion model for rendering translucent materials") for η ≥ 1.
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    let inv = 1.0 / eta;
    if eta < 1.0 {
        -1.4399 * eta * eta + 0.7099 * eta + 0.6681 + 0.0636 * inv
    } else {
        // Polynomial in 1/η.
        let c = [0.919317f32, -3.4793, 6.75335, -7.80989, 4.98554, -1.36881];
        c.iter().rev().fold(0.0, |acc, &k| acc * inv + k)
    }
}

/// `w` refracted through the plane of normal `n` (either side) from a medium of relative index
/// `eta` = η(−n side)/η(n side): the refracted direction and the ratio η' across the interface in
/// the direction of travel, `None` under total internal reflection (pbrt-v4's `Refract`).
pub fn refract(w: Vec3, n: Vec3, eta: f32) -> Option<(Vec3, f32)> {
    let (mut n, mut eta, mut cos_i) = (n, eta, n.dot(w));
    if cos_i < 0.0 {
        eta = 1.0 / eta;
        cos_i = -cos_i;
        n = -n;
    }
    let sin2_t = (1.0 - cos_i * cos_i).max(0.0) / (eta * eta);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).max(0.0).sqrt();
    Some((-w / eta + (cos_i / eta - cos_t) * n, eta))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z).normalize()
    }

    #[test]
    fn refraction_obeys_snell_and_tir() {
        let w = dir(0.6, 0.0, 0.8);
        let (t, etap) = refract(w, Vec3::Z, 1.5).unwrap();
        assert_eq!(etap, 1.5);
        assert!((t.length() - 1.0).abs() < 1e-6 && t.z < 0.0);
        // sin θt = sin θi / η.
        assert!((t.x.hypot(t.y) - 0.6 / 1.5).abs() < 1e-6);
        assert!((t.x + 0.4).abs() < 1e-6, "the tangential part reverses: {t}");
        // From inside at a grazing angle: total internal reflection.
        assert!(refract(dir(0.9, 0.0, -0.3), Vec3::Z, 1.5).is_none());
        // Refraction is reversible: from the inside along t, the ray leaves along w.
        let (back, etap) = refract(t, Vec3::Z, 1.5).unwrap();
        assert!((back - w).length() < 1e-5 && (etap - 1.0 / 1.5).abs() < 1e-6);
    }

    #[test]
    fn dielectric_limits() {
        // Normal incidence: ((η − 1)/(η + 1))².
        let (r, cos_t, _, _) = fresnel_dielectric(1.0, 1.5);
        assert!((r - 0.04).abs() < 1e-6 && (cos_t + 1.0).abs() < 1e-6);
        // Grazing incidence reflects everything.
        assert!((fresnel_dielectric(1e-6, 1.5).0 - 1.0).abs() < 1e-4);
        // Total internal reflection from inside beyond the critical angle asin(1/1.5).
        let beyond = (1.0f32 - (0.8f32).powi(2)).sqrt(); // sin θ = 0.8 > 1/1.5
        assert_eq!(fresnel_dielectric(-beyond, 1.5).0, 1.0);
        // The same interface seen from either side at refraction-related angles reflects the same.
        let (r_out, cos_t, _, _) = fresnel_dielectric(0.7, 1.33);
        let (r_in, _, _, _) = fresnel_dielectric(cos_t, 1.33);
        assert!((r_out - r_in).abs() < 1e-5, "{r_out} vs {r_in}");
    }

    /// The fits agree with direct quadrature of the Fresnel equations.
    #[test]
    fn diffuse_reflectance_matches_quadrature() {
        for eta in [0.5f32, 1.0 / 1.49, 1.33, 1.49, 2.0] {
            let n = 20_000;
            let mut sum = 0.0f64;
            for i in 0..n {
                let mu = (i as f64 + 0.5) / n as f64;
                sum += fresnel_dielectric(mu as f32, eta).0 as f64 * 2.0 * mu / n as f64;
            }
            let fit = fresnel_diffuse_reflectance(eta) as f64;
            assert!((fit - sum).abs() < 0.01 * sum.max(0.05), "eta {eta}: fit {fit} vs {sum}");
        }
    }

    #[test]
    fn conductor_limits() {
        // k = 0 is a dielectric.
        let d = fresnel_dielectric(0.6, 1.7).0;
        let c = fresnel_conductor(0.6, Rgb::splat(1.7), Rgb::BLACK);
        assert!((c.r - d).abs() < 1e-5, "{} vs {d}", c.r);
        // Normal incidence: ((η−1)² + k²)/((η+1)² + k²).
        let c = fresnel_conductor(1.0, Rgb::splat(0.2), Rgb::splat(3.0));
        let expect = (0.64 + 9.0) / (1.44 + 9.0);
        assert!((c.g - expect).abs() < 1e-5);
        assert!((fresnel_conductor(0.0, Rgb::splat(0.2), Rgb::splat(3.0)).b - 1.0).abs() < 1e-5);
    }
}
