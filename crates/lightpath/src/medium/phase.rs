//! Phase functions: the density of scattering by angle, per steradian. Directions follow the
//! BSDFs' convention: `wo` and `wi` both point away from the scattering point, so forward
//! scattering (the light going on as it came) is `wi = −wo`, and the scattering cosine is
//! μ = −wo·wi.
//!
//! Henyey–Greenstein and Rayleigh are closed forms; Mitsuba 3's `tabphase` is a table of values
//! over μ at regular steps from −1 to 1, linearly interpolated and normalised; its `blendphase`
//! mixes two phase functions, (1 − w)·first + w·second. Every one is sampled exactly (the
//! sampled direction's density is its value), so a sample weighs 1.

use std::sync::Arc;

use crate::math::{Frame, Vec2, Vec3};
use crate::sampling::distribution::Distribution1D;
use crate::sampling::{henyey_greenstein, sample_henyey_greenstein};

/// A phase function.
#[derive(Clone, Debug, PartialEq)]
pub enum Phase {
    /// Henyey–Greenstein (1941) with asymmetry `g` in (−1, 1): 0 scatters isotropically,
    /// g > 0 forward.
    HenyeyGreenstein {
        /// The mean cosine of the scattering angle.
        g: f32,
    },
    /// Rayleigh scattering, by particles much smaller than the wavelength (air): 3/(16π) ·
    /// (1 + cos²θ).
    Rayleigh,
    /// A tabulated density over the scattering cosine (Mitsuba's `tabphase`).
    Tabulated(Arc<TabulatedPhase>),
    /// A mixture of two phase functions (Mitsuba's `blendphase`).
    Blend(Arc<BlendPhase>),
}

/// Isotropic.
impl Default for Phase {
    fn default() -> Phase {
        Phase::HenyeyGreenstein { g: 0.0 }
    }
}

impl Phase {
    /// The density for light arriving from `wi` and leaving toward `wo`, both pointing away
    /// from the scattering point; also the density with which [`Phase::sample`] returns `wi`.
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> f32 {
        match self {
            Phase::HenyeyGreenstein { g } => henyey_greenstein(wo.dot(wi), *g),
            Phase::Rayleigh => {
                let c = wo.dot(wi);
                3.0 / (16.0 * std::f32::consts::PI) * (1.0 + c * c)
            }
            Phase::Tabulated(t) => t.eval(-wo.dot(wi)),
            Phase::Blend(b) => (1.0 - b.weight) * b.first.eval(wo, wi) + b.weight * b.second.eval(wo, wi),
        }
    }

    /// Samples `wi` with density [`Phase::eval`]`(wo, ·)`: its weight p/pdf is 1. A mixture
    /// picks its member with `u_lobe` (read only where [`Phase::uses_lobe_number`]).
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2) -> Vec3 {
        match self {
            Phase::HenyeyGreenstein { g } => sample_henyey_greenstein(wo, *g, u),
            Phase::Rayleigh => {
                // cos θ from the CDF (c³ + 3c + 4)/8 = u: the one real root of the
                // depressed cubic c³ + 3c + (4 − 8u) = 0 by Cardano's formula.
                let h = 4.0 * u.x - 2.0; // −q/2
                let r = (h * h + 1.0).sqrt();
                let cos = ((h + r).cbrt() + (h - r).cbrt()).clamp(-1.0, 1.0);
                around(wo, cos, u.y)
            }
            Phase::Tabulated(t) => around(-wo, t.sample_cosine(u.x), u.y),
            // Each member is sampled exactly, so picking one by its weight samples the
            // mixture exactly: the density of the result is the mixture's.
            Phase::Blend(b) => {
                if u_lobe < b.weight {
                    b.second.sample(wo, u_lobe / b.weight, u)
                } else {
                    b.first.sample(wo, ((u_lobe - b.weight) / (1.0 - b.weight)).min(1.0 - f32::EPSILON), u)
                }
            }
        }
    }

    /// True when [`Phase::sample`] reads its lobe number (a mixture).
    pub fn uses_lobe_number(&self) -> bool {
        matches!(self, Phase::Blend(_))
    }
}

/// The direction at cosine `cos` from `axis` (unit), at azimuth 2π·`u_phi` about it.
fn around(axis: Vec3, cos: f32, u_phi: f32) -> Vec3 {
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = std::f32::consts::TAU * u_phi;
    Frame::from_z(axis).to_world(Vec3::new(sin * phi.cos(), sin * phi.sin(), cos))
}

/// A phase function tabulated over the scattering cosine μ (1: forward): values at `n`
/// regular steps from −1 to 1, linearly interpolated between them and normalised over the
/// sphere (Mitsuba 3's `tabphase`, its `ContinuousDistribution` over [−1, 1]).
#[derive(Clone, Debug)]
pub struct TabulatedPhase {
    /// The values, scaled so that their linear interpolation integrates to 1 over [−1, 1].
    values: Vec<f32>,
    /// The intervals between them, weighted by their (trapezoid) areas.
    intervals: Distribution1D,
}

impl TabulatedPhase {
    /// The phase function of `values` (at least two, finite, ≥ 0, not all 0); errors say
    /// what is wrong.
    pub fn new(values: &[f32]) -> Result<TabulatedPhase, String> {
        if values.len() < 2 {
            return Err(format!("a tabulated phase function needs at least 2 values, not {}", values.len()));
        }
        if let Some(v) = values.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            return Err(format!("a tabulated phase function's values must be finite and ≥ 0, found {v}"));
        }
        let step = 2.0 / (values.len() - 1) as f64;
        let areas: Vec<f64> = values.windows(2).map(|w| 0.5 * (w[0] + w[1]) as f64 * step).collect();
        let total: f64 = areas.iter().sum();
        let areas: Vec<f32> = areas.iter().map(|&a| a as f32).collect();
        let intervals = Distribution1D::new(&areas)
            .filter(|_| total > 0.0 && total.is_finite())
            .ok_or("a tabulated phase function's values must not all be 0")?;
        Ok(TabulatedPhase { values: values.iter().map(|&v| (v as f64 / total) as f32).collect(), intervals })
    }

    /// The density over μ at `mu`, by linear interpolation (0 outside [−1, 1]).
    fn density(&self, mu: f32) -> f32 {
        if !(-1.0..=1.0).contains(&mu) {
            return 0.0;
        }
        let n = self.values.len() - 1;
        let x = (mu + 1.0) * 0.5 * n as f32;
        let i = (x as usize).min(n - 1);
        let t = x - i as f32;
        (1.0 - t) * self.values[i] + t * self.values[i + 1]
    }

    /// The density per steradian of scattering cosine `mu` (uniform in azimuth).
    pub fn eval(&self, mu: f32) -> f32 {
        self.density(mu) * (0.5 * std::f32::consts::FRAC_1_PI)
    }

    /// A scattering cosine with density [`density`](Self::density): an interval by its area,
    /// then the point within it by inverting its linear density's CDF.
    fn sample_cosine(&self, u: f32) -> f32 {
        let (i, _, u) = self.intervals.sample_discrete(u);
        let (f0, f1) = (self.values[i], self.values[i + 1]);
        // ∫₀ᵗ f0 + (f1 − f0)·s ds = u·(f0 + f1)/2 for t in [0, 1], in the form that stays
        // accurate as f1 → f0: t = 2a / (f0 + √(f0² + 2(f1 − f0)a)), a = u·(f0 + f1)/2.
        let a = u * 0.5 * (f0 + f1);
        let t = 2.0 * a / (f0 + (f0 * f0 + 2.0 * (f1 - f0) * a).max(0.0).sqrt());
        let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { u };
        let step = 2.0 / (self.values.len() - 1) as f32;
        (-1.0 + (i as f32 + t) * step).clamp(-1.0, 1.0)
    }
}

/// Tables are equal when their normalised values are (the intervals follow from them).
impl PartialEq for TabulatedPhase {
    fn eq(&self, other: &TabulatedPhase) -> bool {
        self.values == other.values
    }
}

/// Mitsuba 3's `blendphase`: (1 − `weight`)·`first` + `weight`·`second`.
#[derive(Clone, Debug, PartialEq)]
pub struct BlendPhase {
    /// The second member's share, in [0, 1].
    pub weight: f32,
    /// Mitsuba's first nested phase function (by the identifiers' order).
    pub first: Phase,
    /// Its second.
    pub second: Phase,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::chi2::Chi2Test;

    fn tabulated(values: &[f32]) -> Phase {
        Phase::Tabulated(Arc::new(TabulatedPhase::new(values).unwrap()))
    }

    fn blend(weight: f32, first: Phase, second: Phase) -> Phase {
        Phase::Blend(Arc::new(BlendPhase { weight, first, second }))
    }

    /// The phase samples' directions are distributed as their densities say (χ²): several g,
    /// Rayleigh's, tables (a forward peak, a flat one, one with zeros) and mixtures, nested
    /// too (the lobe number drawn with the direction).
    #[test]
    fn phase_sampling_matches_the_phase_function() {
        let wo = Vec3::new(0.2, -0.6, 0.5).normalize();
        let mut phases: Vec<Phase> = [-0.6f32, 0.0, 0.35, 0.9].map(|g| Phase::HenyeyGreenstein { g }).into();
        phases.push(Phase::Rayleigh);
        phases.push(tabulated(&[0.1, 0.2, 0.5, 1.0, 4.0]));
        phases.push(tabulated(&[1.0, 1.0]));
        phases.push(tabulated(&[0.0, 3.0, 0.0, 0.0, 1.0, 2.0]));
        phases.push(blend(0.3, Phase::HenyeyGreenstein { g: 0.8 }, Phase::Rayleigh));
        phases.push(blend(
            0.6,
            tabulated(&[2.0, 0.5, 0.1]),
            blend(0.5, Phase::HenyeyGreenstein { g: -0.5 }, Phase::HenyeyGreenstein { g: 0.7 }),
        ));
        for phase in phases {
            let result = Chi2Test::spherical(format!("{phase:?}")).test_count(10).run_with_rng(
                |rng| Some(phase.sample(wo, rng.next_f32(), Vec2::new(rng.next_f32(), rng.next_f32()))),
                |wi: Vec3| phase.eval(wo, wi),
            );
            result.assert_passed();
        }
        // Rayleigh's is symmetric, twice as dense forward and back as sideways.
        let (fwd, side) =
            (Phase::Rayleigh.eval(wo, -wo), Phase::Rayleigh.eval(wo, Vec3::new(0.0, 0.0, 1.0).cross(wo).normalize()));
        assert!((fwd / side - 2.0).abs() < 1e-5 && (Phase::Rayleigh.eval(wo, wo) - fwd).abs() < 1e-7);
    }

    /// A table's values are its density up to normalisation, forward at μ = 1 (`wi = −wo`),
    /// linear between them; the density integrates to 1 over the sphere; two values equal
    /// make it isotropic. A mixture's value is the blend of its members'.
    #[test]
    fn tables_and_blends_evaluate_as_mitsuba_defines_them() {
        let t = TabulatedPhase::new(&[1.0, 2.0, 5.0]).unwrap();
        // Trapezoids: (1 + 2)/2 + (2 + 5)/2 = 5 over [−1, 1].
        let two_pi = std::f32::consts::TAU;
        assert!((t.eval(1.0) * two_pi - 1.0).abs() < 1e-6, "{}", t.eval(1.0) * two_pi);
        assert!((t.eval(-1.0) * two_pi - 0.2).abs() < 1e-6);
        assert!((t.eval(0.5) * two_pi - 0.7).abs() < 1e-6, "halfway between 2 and 5, over 5");
        let wo = Vec3::new(0.3, 0.4, -0.5).normalize();
        let p = Phase::Tabulated(Arc::new(t));
        assert!((p.eval(wo, -wo) * two_pi - 1.0).abs() < 1e-5, "forward is wi = −wo");
        let n = 2000;
        let integral: f64 = (0..n)
            .map(|i| {
                let mu = -1.0 + (i as f64 + 0.5) * 2.0 / n as f64;
                p.eval(wo, around(-wo, mu as f32, 0.3)) as f64 * std::f64::consts::TAU * 2.0 / n as f64
            })
            .sum();
        assert!((integral - 1.0).abs() < 1e-4, "{integral}");
        let flat = tabulated(&[3.0, 3.0]);
        assert!((flat.eval(wo, wo) - 0.25 * std::f32::consts::FRAC_1_PI).abs() < 1e-7);
        let b = blend(0.25, Phase::Rayleigh, flat.clone());
        let wi = Vec3::new(0.0, 1.0, 0.0);
        let want = 0.75 * Phase::Rayleigh.eval(wo, wi) + 0.25 * flat.eval(wo, wi);
        assert!((b.eval(wo, wi) - want).abs() < 1e-7);
        assert!(b.uses_lobe_number() && !flat.uses_lobe_number());
        for bad in [&[1.0][..], &[0.0, 0.0], &[1.0, -1.0], &[1.0, f32::NAN]] {
            assert!(TabulatedPhase::new(bad).is_err(), "{bad:?}");
        }
    }
}
