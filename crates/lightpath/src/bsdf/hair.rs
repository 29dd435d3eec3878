//! The hair BSDF of Chiang et al. 2016 ("A Practical and Controllable Hair and Fur Model for
//! Production Path Tracing"), built on d'Eon et al. 2011 and Marschner et al. 2003: pbrt-v4's
//! `hair` material and Mitsuba 3's `hair` BSDF.
//!
//! A fibre is a dielectric cylinder (relative index η) with an absorbing interior (σ_a per unit
//! fibre *radius*, as in both renderers: the path across the fibre is 2 cos γt / cos θt long).
//! Light that enters at a point leaves at the same point (a "near-field" model) after p
//! segments inside: p = 0 is the surface reflection R, p = 1 the transmission TT, p = 2 the
//! internal reflection TRT, and p ≥ 3 all longer paths together. Each term is a product
//!
//!   f·|cos θ| = Σ_{p<3} M_p(θi; θo′) A_p N_p(φi − φo) + M_3(θi; θo) A_3 / 2π,
//!
//! with M_p the longitudinal lobe (d'Eon's normalised von Mises–Fisher form, variance v_p from
//! the longitudinal roughness β_m; θo′ is θo turned by the cuticle scales' tilt α: −2α for R,
//! +α for TT, +4α for TRT), A_p the attenuation (Fresnel at the fibre's surface, Beer–Lambert
//! inside) and N_p a trimmed logistic in the azimuth about the perfect specular offset
//! Φ(p) = 2pγt − 2γo + pπ, its scale s from the azimuthal roughness β_n (Chiang et al.'s fits).
//!
//! Frame: x along the fibre (∂p/∂u, which curves give along their length), z the normal at the
//! hit, y = z × x. Mitsuba takes the fibre along its shading frame's second axis instead,
//! which on its B-splines is the same direction (their ∂p/∂u runs around the fibre) but on
//! other shapes the one across ∂p/∂u: [`HairFibre::Bitangent`]. The longitudinal angle θ has sin θ = w.x; the azimuth φ = atan2(w.z, w.y).
//! The offset across the fibre, h = sin γo (pbrt reads it off a camera-facing ribbon, Mitsuba
//! from the direction), is here the sine of the angle between the normal and wo's part in the
//! normal plane, which for a round tube is exactly where the ray met it. Only φ differences
//! enter the lobes, so the tube's own frame serves; its mirror image (Mitsuba's frame, with
//! the fibre along y) gives the same values, every angle changing sign together.
//!
//! Sampling follows pbrt-v4: pick p by the attenuations' channel means, sample M_p exactly
//! (d'Eon et al. 2013's inversion) and then N_p (or a uniform azimuth for p = 3); the returned
//! pdf is the full mixture's, so that NEE's MIS weights are consistent. Transmitted directions
//! (wi.z < 0) leave through the fibre, which the ray passes out of without a hit, since curves
//! are hit only where rays enter them.

use super::fresnel::fresnel_dielectric;
use super::{BsdfFlags, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::math::{Vec2, Vec3};
use crate::texture::{Texture, TextureContext};
use std::f32::consts::{FRAC_PI_8, PI, TAU};

/// Scattering terms evaluated separately (R, TT, TRT); the rest are summed in one.
const P_MAX: usize = 3;
/// Roughness below this is clamped to it (pbrt-v4's floor; Mitsuba's model divides by zero
/// at roughness 0).
const MIN_BETA: f32 = 1e-2;

/// Absorption of eumelanin and pheomelanin per unit concentration and fibre radius, in RGB
/// (d'Eon et al. 2011, as pbrt-v4 and Mitsuba 3 use them).
const EUMELANIN_SIGMA_A: Rgb = Rgb::new(0.419, 0.697, 1.37);
const PHEOMELANIN_SIGMA_A: Rgb = Rgb::new(0.187, 0.4, 1.05);

/// Where the fibre's absorption comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum HairAbsorption {
    /// σ_a itself, per unit fibre radius (Mitsuba's `sigma_a` × `scale`, pbrt's `sigma_a`);
    /// negative values are clamped to 0.
    Coefficient(Texture),
    /// The fibre's colour, inverted into σ_a for the azimuthal roughness by Chiang et al.'s fit
    /// (pbrt's `reflectance`, formerly `color`); clamped to [0, 1].
    Reflectance(Texture),
    /// Pigment concentrations (each clamped to ≥ 0).
    Melanin {
        /// Eumelanin (dark brown to black).
        eumelanin: Texture,
        /// Pheomelanin (red).
        pheomelanin: Texture,
    },
}

/// Which axis of the shading frame the fibre runs along.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HairFibre {
    /// s, along ∂p/∂u (pbrt; lightpath's curves, whose u runs along them).
    Tangent,
    /// t = n × s (Mitsuba's hair on shapes other than its B-splines).
    Bitangent,
}

/// Parameters of the hair BSDF, each a texture (pbrt's are; Mitsuba's are constants but
/// `sigma_a`).
#[derive(Clone, Debug, PartialEq)]
pub struct HairDesc {
    /// The frame axis along the fibre.
    pub fibre: HairFibre,
    /// The fibre's absorption.
    pub absorption: HairAbsorption,
    /// Relative index of refraction of the fibre (scalar).
    pub eta: Texture,
    /// Longitudinal roughness β_m in [0, 1] (scalar).
    pub beta_m: Texture,
    /// Azimuthal roughness β_n in [0, 1] (scalar).
    pub beta_n: Texture,
    /// Tilt of the cuticle scales, in degrees (scalar).
    pub alpha: Texture,
}

impl HairDesc {
    /// The BSDF with its textures evaluated at `ctx`.
    pub fn evaluate(&self, ctx: &TextureContext) -> Hair {
        let beta_n = self.beta_n.eval_f32(ctx);
        let sigma_a = match &self.absorption {
            HairAbsorption::Coefficient(t) => t.eval(ctx).map(|v| v.max(0.0)),
            HairAbsorption::Reflectance(t) => {
                Hair::sigma_a_from_reflectance(t.eval(ctx).map(|v| v.clamp(0.0, 1.0)), beta_n.max(MIN_BETA))
            }
            HairAbsorption::Melanin { eumelanin, pheomelanin } => {
                Hair::sigma_a_from_concentration(eumelanin.eval_f32(ctx).max(0.0), pheomelanin.eval_f32(ctx).max(0.0))
            }
        };
        let hair =
            Hair::new(sigma_a, self.eta.eval_f32(ctx), self.beta_m.eval_f32(ctx), beta_n, self.alpha.eval_f32(ctx));
        Hair { bitangent: self.fibre == HairFibre::Bitangent, ..hair }
    }
}

/// A hair fibre's BSDF at one point.
#[derive(Clone, Debug)]
pub struct Hair {
    sigma_a: Rgb,
    eta: f32,
    /// Longitudinal variance of each term.
    v: [f32; P_MAX + 1],
    /// Azimuthal logistic scale.
    s: f32,
    /// sin and cos of 2^k α for k = 0, 1, 2 (the scale tilts of TT, R and TRT).
    sin_2k_alpha: [f32; 3],
    cos_2k_alpha: [f32; 3],
    /// Whether the fibre runs along the frame's y axis ([`HairFibre::Bitangent`]).
    bitangent: bool,
}

/// What every query computes from `wo` alone.
struct Outgoing {
    sin_theta: f32,
    cos_theta: f32,
    phi: f32,
    gamma_o: f32,
    gamma_t: f32,
    /// Attenuation of each term.
    a: [Rgb; P_MAX + 1],
}

impl Hair {
    /// A fibre of absorption `sigma_a` (per unit radius), relative index `eta`, longitudinal
    /// and azimuthal roughness `beta_m`, `beta_n` (each at least 10⁻²) and scale tilt
    /// `alpha_degrees`.
    pub fn new(sigma_a: Rgb, eta: f32, beta_m: f32, beta_n: f32, alpha_degrees: f32) -> Hair {
        let (bm, bn) = (beta_m.max(MIN_BETA), beta_n.max(MIN_BETA));
        // Chiang et al. 2016, §4.1: roughness to variance and to logistic scale.
        let v0 = (0.726 * bm + 0.812 * bm * bm + 3.7 * bm.powi(20)).powi(2);
        let s = (FRAC_PI_8).sqrt() * (0.265 * bn + 1.194 * bn * bn + 5.372 * bn.powi(22));
        let mut sin_2k_alpha = [alpha_degrees.to_radians().sin(), 0.0, 0.0];
        let mut cos_2k_alpha = [(1.0 - sin_2k_alpha[0] * sin_2k_alpha[0]).max(0.0).sqrt(), 0.0, 0.0];
        for k in 1..3 {
            sin_2k_alpha[k] = 2.0 * cos_2k_alpha[k - 1] * sin_2k_alpha[k - 1];
            cos_2k_alpha[k] = cos_2k_alpha[k - 1].powi(2) - sin_2k_alpha[k - 1].powi(2);
        }
        Hair { sigma_a, eta, v: [v0, 0.25 * v0, 4.0 * v0, 4.0 * v0], s, sin_2k_alpha, cos_2k_alpha, bitangent: false }
    }

    /// σ_a of the pigment concentrations.
    pub fn sigma_a_from_concentration(eumelanin: f32, pheomelanin: f32) -> Rgb {
        EUMELANIN_SIGMA_A * eumelanin + PHEOMELANIN_SIGMA_A * pheomelanin
    }

    /// The σ_a that gives a fibre of azimuthal roughness `beta_n` the colour `c` after many
    /// scattering events (Chiang et al. 2016, §4.2, their fit).
    pub fn sigma_a_from_reflectance(c: Rgb, beta_n: f32) -> Rgb {
        let b = beta_n;
        let d = 5.969 - 0.215 * b + 2.532 * b.powi(2) - 10.73 * b.powi(3) + 5.574 * b.powi(4) + 0.245 * b.powi(5);
        c.map(|c| (c.ln() / d).powi(2))
    }

    /// The fibre's direction and the one across it (normal × fibre) in the shading frame.
    fn fibre_axes(&self) -> (Vec3, Vec3) {
        if self.bitangent {
            (Vec3::Y, -Vec3::X)
        } else {
            (Vec3::X, Vec3::Y)
        }
    }

    /// A direction in the fibre's coordinates (x along it), from the shading frame's.
    // By dot products with the axes: the same permutation written as a branch between two
    // shuffled vectors returned different results for identical calls in the fat-LTO release
    // build (rustc 1.95), apparently a miscompilation, which the consistency test caught.
    fn to_fibre(&self, w: Vec3) -> Vec3 {
        let (along, across) = self.fibre_axes();
        Vec3::new(w.dot(along), w.dot(across), w.z)
    }

    /// A direction in the shading frame's coordinates, from the fibre's.
    fn from_fibre(&self, w: Vec3) -> Vec3 {
        let (along, across) = self.fibre_axes();
        along * w.x + across * w.y + Vec3::new(0.0, 0.0, w.z)
    }

    fn outgoing(&self, wo: Vec3) -> Outgoing {
        let sin_theta = wo.x.clamp(-1.0, 1.0);
        let cos_theta = safe_sqrt(1.0 - sin_theta * sin_theta);
        let phi = wo.z.atan2(wo.y);
        // γo = φo − φ(normal) = φo − π/2, and h = sin γo. Seen from inside (wo.z < 0, which a
        // fibre never is but a closed surface of hair is) γo is obtuse, as Mitsuba takes it.
        let gamma_o = (-wo.y).atan2(wo.z);
        let h = gamma_o.sin();
        // Refraction into the fibre: longitudinally by Snell's law, azimuthally with Bravais'
        // index η′ for the projection into the normal plane.
        let sin_theta_t = sin_theta / self.eta;
        let cos_theta_t = safe_sqrt(1.0 - sin_theta_t * sin_theta_t);
        let eta_p = safe_sqrt(self.eta * self.eta - sin_theta * sin_theta) / cos_theta;
        let sin_gamma_t = if eta_p > 0.0 { (h / eta_p).clamp(-1.0, 1.0) } else { 0.0 };
        let cos_gamma_t = safe_sqrt(1.0 - sin_gamma_t * sin_gamma_t);
        let transmittance = (self.sigma_a * (-2.0 * cos_gamma_t / cos_theta_t)).map(f32::exp);
        // A_p: Fresnel at the angle between wo and the surface normal, then one more internal
        // reflection and one more segment per term; the tail is the geometric series' sum.
        let f = fresnel_dielectric(cos_theta * safe_sqrt(1.0 - h * h), self.eta).0;
        let mut a = [Rgb::BLACK; P_MAX + 1];
        a[0] = Rgb::splat(f);
        a[1] = transmittance * (1.0 - f).powi(2);
        for p in 2..P_MAX {
            a[p] = a[p - 1] * transmittance * f;
        }
        let tf = transmittance * f;
        a[P_MAX] = a[P_MAX - 1] * tf * Rgb::new(1.0 / (1.0 - tf.r), 1.0 / (1.0 - tf.g), 1.0 / (1.0 - tf.b));
        Outgoing { sin_theta, cos_theta, phi, gamma_o, gamma_t: sin_gamma_t.asin(), a }
    }

    /// sin and |cos| of θo turned by term p's scale tilt: by −2α (R), α (TT), 4α (TRT).
    fn tilted(&self, o: &Outgoing, p: usize) -> (f32, f32) {
        let (s, c) = (o.sin_theta, o.cos_theta);
        let (k, sign) = match p {
            0 => (1, -1.0),
            1 => (0, 1.0),
            2 => (2, 1.0),
            _ => return (s, c),
        };
        let (sin_a, cos_a) = (sign * self.sin_2k_alpha[k], self.cos_2k_alpha[k]);
        (s * cos_a + c * sin_a, (c * cos_a - s * sin_a).abs())
    }

    /// The probability of sampling each term: its attenuation's channel mean, normalised.
    fn term_pdf(o: &Outgoing) -> [f32; P_MAX + 1] {
        let mut w = o.a.map(Rgb::average);
        let sum: f32 = w.iter().sum();
        if sum > 0.0 {
            w.iter_mut().for_each(|x| *x /= sum);
        }
        w
    }

    /// Σ over the terms of M_p·N_p·weight_p for direction `wi` (x along the fibre), with the
    /// weights given per term: the attenuations for f·|cos θ|, the term pdfs for the pdf.
    fn lobes<T: Copy + Default + std::ops::Add<Output = T> + std::ops::Mul<f32, Output = T>>(
        &self,
        o: &Outgoing,
        wi: Vec3,
        weights: &[T; P_MAX + 1],
    ) -> T {
        let sin_theta_i = wi.x.clamp(-1.0, 1.0);
        let cos_theta_i = safe_sqrt(1.0 - sin_theta_i * sin_theta_i);
        let dphi = wi.z.atan2(wi.y) - o.phi;
        let mut sum = T::default();
        for (p, &w) in weights.iter().enumerate().take(P_MAX) {
            let (sin_o, cos_o) = self.tilted(o, p);
            let mp = longitudinal(cos_theta_i, cos_o, sin_theta_i, sin_o, self.v[p]);
            sum = sum + w * (mp * azimuthal(dphi, p, self.s, o.gamma_o, o.gamma_t));
        }
        let mp = longitudinal(cos_theta_i, o.cos_theta, sin_theta_i, o.sin_theta, self.v[P_MAX]);
        sum + weights[P_MAX] * (mp / TAU)
    }

    fn eval_given(&self, o: &Outgoing, wi: Vec3) -> Rgb {
        let cos = wi.z.abs();
        if cos == 0.0 {
            return Rgb::BLACK;
        }
        let f = self.lobes(o, wi, &o.a) * (1.0 / cos);
        if f.is_finite() {
            f
        } else {
            Rgb::BLACK
        }
    }

    fn pdf_given(&self, o: &Outgoing, wi: Vec3) -> f32 {
        let pdf = self.lobes(o, wi, &Self::term_pdf(o));
        if pdf.is_finite() {
            pdf
        } else {
            0.0
        }
    }

    /// f(wo, wi) without the cosine (the terms' sum divided by |cos θi| to the normal).
    pub fn eval(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> Rgb {
        self.eval_given(&self.outgoing(self.to_fibre(wo)), self.to_fibre(wi))
    }

    /// Picks a term by `uc`, then θi from its M_p by `u.x`, `u.y`, and φi from its N_p by
    /// what is left of `uc`.
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, _mode: TransportMode) -> Option<BsdfSample> {
        let o = self.outgoing(self.to_fibre(wo));
        let weights = Self::term_pdf(&o);
        let (mut p, mut below) = (P_MAX, 0.0);
        for (k, &w) in weights.iter().enumerate().take(P_MAX) {
            if uc < below + w {
                p = k;
                break;
            }
            below += w;
        }
        if weights[p] <= 0.0 {
            return None;
        }
        let uc = ((uc - below) / weights[p]).clamp(0.0, 1.0 - f32::EPSILON / 2.0);
        // M_p about the mirror direction −θo′ (d'Eon et al. 2013; pbrt-v4's form).
        let (sin_o, cos_o) = self.tilted(&o, p);
        let v = self.v[p];
        let cos_theta = (1.0 + v * (u.x + (1.0 - u.x) * (-2.0 / v).exp()).ln()).clamp(-1.0, 1.0);
        let sin_theta = safe_sqrt(1.0 - cos_theta * cos_theta);
        let sin_theta_i = (-cos_theta * sin_o + sin_theta * (TAU * u.y).cos() * cos_o).clamp(-1.0, 1.0);
        let cos_theta_i = safe_sqrt(1.0 - sin_theta_i * sin_theta_i);
        let dphi = if p < P_MAX {
            perfect_offset(p, o.gamma_o, o.gamma_t) + sample_trimmed_logistic(uc, self.s)
        } else {
            TAU * uc
        };
        let phi_i = o.phi + dphi;
        let wi = Vec3::new(sin_theta_i, cos_theta_i * phi_i.cos(), cos_theta_i * phi_i.sin());
        let pdf = self.pdf_given(&o, wi);
        let side = if wi.z * wo.z > 0.0 { BsdfFlags::REFLECTION } else { BsdfFlags::TRANSMISSION };
        (pdf > 0.0).then(|| BsdfSample {
            wi: self.from_fibre(wi),
            f: self.eval_given(&o, wi),
            pdf,
            flags: side | BsdfFlags::GLOSSY,
            eta: 1.0,
        })
    }

    /// Solid-angle pdf of `sample`.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, _mode: TransportMode) -> f32 {
        self.pdf_given(&self.outgoing(self.to_fibre(wo)), self.to_fibre(wi))
    }

    /// Glossy reflection and transmission (through the fibre).
    pub fn flags(&self) -> BsdfFlags {
        BsdfFlags::REFLECTION | BsdfFlags::TRANSMISSION | BsdfFlags::GLOSSY
    }
}

fn safe_sqrt(x: f32) -> f32 {
    x.max(0.0).sqrt()
}

/// Φ(p): the azimuthal change of a perfectly specular path of p segments.
fn perfect_offset(p: usize, gamma_o: f32, gamma_t: f32) -> f32 {
    2.0 * p as f32 * gamma_t - 2.0 * gamma_o + p as f32 * PI
}

/// M_p: the longitudinal lobe of variance v, (κ / 2 sinh κ) e^{−κ sin θi sin θo} I₀(κ cos θi
/// cos θo) with κ = 1/v (d'Eon et al. 2011, eq. 7), normalised so that ∫ M_p cos θi dθi = 1;
/// in logarithms, as κ reaches 10⁴ for smooth fibres.
fn longitudinal(cos_i: f32, cos_o: f32, sin_i: f32, sin_o: f32, v: f32) -> f32 {
    let k = 1.0 / v;
    // ln(κ / 2 sinh κ) = ln κ − κ − ln(1 − e^{−2κ}).
    let ln_norm = k.ln() - k - (-(-2.0 * k).exp()).ln_1p();
    (ln_norm + ln_i0(k * cos_i * cos_o) - k * sin_i * sin_o).exp()
}

/// ln I₀(x) for x ≥ 0: Abramowitz & Stegun 9.8.1 below 3.75, 9.8.2 (for e^{−x}√x I₀(x)) above,
/// each to a few 10⁻⁷.
fn ln_i0(x: f32) -> f32 {
    if x < 3.75 {
        let t = (x / 3.75).powi(2);
        let i0 = 1.0
            + t * (3.515_622_9
                + t * (3.089_942_4 + t * (1.206_749_2 + t * (0.265_973_2 + t * (0.036_076_8 + t * 0.004_581_3)))));
        i0.ln()
    } else {
        let t = 3.75 / x;
        let c = [
            0.398_942_28,
            0.013_285_92,
            0.002_253_19,
            -0.001_575_65,
            0.009_162_81,
            -0.020_577_06,
            0.026_355_37,
            -0.016_476_33,
            0.003_923_77,
        ];
        let poly = c.iter().rev().fold(0.0f32, |acc, &ci| acc * t + ci);
        x - 0.5 * x.ln() + poly.ln()
    }
}

fn logistic_cdf(x: f32, s: f32) -> f32 {
    1.0 / (1.0 + (-x / s).exp())
}

/// N_p: the logistic of scale s trimmed to [−π, π], about the perfect offset, with the azimuth
/// difference wrapped into that interval.
fn azimuthal(dphi: f32, p: usize, s: f32, gamma_o: f32, gamma_t: f32) -> f32 {
    let x = (dphi - perfect_offset(p, gamma_o, gamma_t) + PI).rem_euclid(TAU) - PI;
    let e = (-x.abs() / s).exp();
    e / (s * (1.0 + e).powi(2)) / (logistic_cdf(PI, s) - logistic_cdf(-PI, s))
}

/// Inverts the trimmed logistic's distribution function at `u`.
fn sample_trimmed_logistic(u: f32, s: f32) -> f32 {
    let (lo, hi) = (logistic_cdf(-PI, s), logistic_cdf(PI, s));
    let u = lo + u * (hi - lo);
    (-s * (1.0 / u - 1.0).ln()).clamp(-PI, PI)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bsdf::testutil::{albedo, assert_sample_matches_pdf, check_consistency_both_sides};
    use crate::sampler::Pcg32;
    use crate::sampling::sample_uniform_sphere;

    const R: TransportMode = TransportMode::Radiance;
    /// χ² tests in this module (Šidák family): configurations × outgoing directions.
    const FAMILY: usize = 4 * 3;

    /// Outgoing directions: across the fibre, oblique, and nearly along it.
    fn outgoing() -> [Vec3; 3] {
        [
            Vec3::new(0.1, 0.2, 0.97).normalize(),
            Vec3::new(-0.5, -0.6, 0.62).normalize(),
            Vec3::new(0.9, 0.3, 0.3).normalize(),
        ]
    }

    /// (σ_a, β_m, β_n, α) covering smooth and rough, clear and dark fibres.
    fn configs() -> [(Rgb, f32, f32, f32); 4] {
        [
            (Rgb::BLACK, 0.3, 0.3, 2.0),
            (Rgb::new(0.2, 0.5, 1.2), 0.25, 0.6, 3.0),
            (Rgb::new(1.5, 2.0, 3.0), 0.6, 0.2, -2.0),
            (Rgb::splat(0.05), 0.9, 0.9, 0.0),
        ]
    }

    fn fibre(c: (Rgb, f32, f32, f32)) -> Hair {
        Hair::new(c.0, 1.55, c.1, c.2, c.3)
    }

    #[test]
    fn sampling_matches_pdf() {
        for (i, c) in configs().into_iter().enumerate() {
            let b = fibre(c);
            for (j, wo) in outgoing().into_iter().enumerate() {
                assert_sample_matches_pdf(
                    &format!("hair_{i}_{j}"),
                    FAMILY,
                    wo,
                    |wo, uc, u| b.sample(wo, uc, u, R),
                    |wo, wi| b.pdf(wo, wi, R),
                );
            }
        }
    }

    #[test]
    fn samples_agree_with_eval_and_pdf() {
        for c in configs() {
            for bitangent in [false, true] {
                let b = Hair { bitangent, ..fibre(c) };
                check_consistency_both_sides(
                    |wo, uc, u| b.sample(wo, uc, u, R),
                    |wo, wi| b.eval(wo, wi, R),
                    |wo, wi| b.pdf(wo, wi, R),
                );
            }
        }
    }

    /// A fibre along the frame's y axis is the fibre along x turned a quarter about the normal:
    /// the same values for directions turned with it, and samples turned likewise.
    #[test]
    fn fibre_along_the_bitangent() {
        let along_x = fibre(configs()[1]);
        let along_y = Hair { bitangent: true, ..along_x.clone() };
        // y → x, x → −y: what the fibre along y sees as along x.
        let turn = |w: Vec3| Vec3::new(w.y, -w.x, w.z);
        let mut rng = Pcg32::new(8, 8);
        for _ in 0..2000 {
            let wo = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            let wi = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            assert_eq!(along_y.eval(wo, wi, R), along_x.eval(turn(wo), turn(wi), R));
            let (uc, u) = (rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()));
            if let (Some(a), Some(b)) = (along_y.sample(wo, uc, u, R), along_x.sample(turn(wo), uc, u, R)) {
                assert!((turn(a.wi) - b.wi).length() < 1e-6 && a.pdf == b.pdf);
            }
        }
        // Light along the fibre's axis y reflects into the cone about the axis: a direction
        // mirrored across the fibre's normal plane (y → −y) is a peak, one along x is not.
        let wo = Vec3::new(0.0, 0.6, 0.8);
        let peak = along_y.eval(wo, Vec3::new(0.0, -0.6, 0.8), R).g;
        assert!(peak > 10.0 * along_y.eval(wo, Vec3::new(0.6, 0.0, 0.8), R).g, "{peak}");
    }

    /// Without absorption a fibre scatters all the light it meets, whatever its roughness and
    /// tilt: ∫ f |cos θi| dωi = Σ A_p = 1. Estimated by uniform sphere sampling (independent of
    /// the BSDF's own sampling), within 4σ of the estimate's own standard error.
    #[test]
    fn white_fibre_conserves_energy() {
        let mut rng = Pcg32::new(11, 5);
        for (bm, bn, alpha) in [(0.3, 0.3, 2.0), (0.5, 0.8, 5.0), (0.9, 0.2, -3.0)] {
            let b = Hair::new(Rgb::BLACK, 1.55, bm, bn, alpha);
            for wo in outgoing() {
                let n = 400_000;
                let (mut sum, mut sum2) = (0f64, 0f64);
                for _ in 0..n {
                    let wi = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                    let x = (b.eval(wo, wi, R).g * wi.z.abs() * 4.0 * PI) as f64;
                    sum += x;
                    sum2 += x * x;
                }
                let mean = sum / n as f64;
                let sigma = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
                assert!(
                    (mean - 1.0).abs() < 4.0 * sigma,
                    "β ({bm}, {bn}), α {alpha}, wo {wo}: albedo {mean} ± {sigma}"
                );
            }
        }
    }

    /// Without absorption the term pdfs equal the attenuations, so every sample's weight
    /// f·|cos θi|/pdf is 1 (pbrt-v4's sampling-weight test), even for smooth fibres.
    #[test]
    fn white_fibre_samples_weigh_one() {
        let mut rng = Pcg32::new(3, 9);
        for (bm, bn) in [(0.02, 0.02), (0.1, 0.5), (0.3, 0.3), (1.0, 1.0)] {
            let b = Hair::new(Rgb::BLACK, 1.55, bm, bn, 2.0);
            for _ in 0..20_000 {
                let wo = sample_uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                let Some(s) = b.sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()), R) else {
                    continue;
                };
                let w = s.f * (s.wi.z.abs() / s.pdf);
                for c in 0..3 {
                    assert!((w[c] - 1.0).abs() < 1e-3, "β ({bm}, {bn}), wo {wo}, wi {}: weight {w:?}", s.wi);
                }
            }
        }
    }

    /// With an opaque interior only the surface reflection is left: the albedo is the Fresnel
    /// reflectance at the angle between wo and the fibre's normal, cos θo·cos γo.
    #[test]
    fn opaque_fibre_reflects_its_fresnel() {
        let b = Hair::new(Rgb::splat(1e4), 1.55, 0.4, 0.5, 0.0);
        for wo in outgoing() {
            let a = albedo(wo, |wo, uc, u| b.sample(wo, uc, u, R));
            let cos_theta = (1.0 - wo.x * wo.x).sqrt();
            let cos_gamma = wo.z / (wo.y * wo.y + wo.z * wo.z).sqrt();
            let f = fresnel_dielectric(cos_theta * cos_gamma, 1.55).0;
            for c in 0..3 {
                assert!((a[c] - f).abs() < 1e-3 * f, "wo {wo}: albedo {a:?}, Fresnel {f}");
            }
        }
    }

    /// Absorption darkens, and the reflectance inversion gives darker colours more of it;
    /// a colour of 1 absorbs nothing.
    #[test]
    fn absorption_from_colour_and_pigments() {
        let s = Hair::sigma_a_from_reflectance(Rgb::new(1.0, 0.5, 0.1), 0.3);
        assert_eq!(s.r, 0.0);
        assert!(s.g > 0.0 && s.b > s.g);
        let dark = Hair::sigma_a_from_concentration(1.3, 0.0);
        assert_eq!(dark, Rgb::new(0.419 * 1.3, 0.697 * 1.3, 1.37 * 1.3));
        let wo = outgoing()[0];
        let clear = albedo(wo, |wo, uc, u| Hair::new(Rgb::BLACK, 1.55, 0.3, 0.3, 2.0).sample(wo, uc, u, R));
        let brown = albedo(wo, |wo, uc, u| Hair::new(dark, 1.55, 0.3, 0.3, 2.0).sample(wo, uc, u, R));
        assert!(brown.r < clear.r && brown.b < brown.g && brown.g < brown.r, "{brown:?} vs {clear:?}");
    }

    /// ln I₀ against values of the series Σ (x/2)^{2k} / (k!)², summed in double precision.
    #[test]
    fn bessel_i0_matches_its_series() {
        for x in [0.0f64, 0.5, 2.0, 3.7, 3.8, 8.0, 20.0, 60.0] {
            let (mut term, mut sum, mut k) = (1.0f64, 1.0f64, 0.0f64);
            while term > 1e-17 * sum {
                k += 1.0;
                term *= (x / 2.0).powi(2) / (k * k);
                sum += term;
            }
            let got = ln_i0(x as f32) as f64;
            assert!((got - sum.ln()).abs() < 2e-6 * sum.ln().abs().max(1.0), "x {x}: {got} vs {}", sum.ln());
        }
    }
}
