//! Wavelengths in an RGB renderer, for dispersion: glass whose index of refraction varies with
//! wavelength (pbrt-v4's dielectrics with a spectral `eta`, glTF's
//! `KHR_materials_dispersion`).
//!
//! lightpath carries RGB, not spectra. To let the index vary, each channel `c` stands for a
//! band of wavelengths with density `b_c(λ)`: the positive part of the CIE 1931 colour
//! matching functions taken to linear sRGB, normalised to integrate to 1 over 360–830 nm and
//! held constant over 2 nm bins. Channel `c` of the image is then the average, over
//! `λ ~ b_c`, of the image the scene makes with each surface's index at `λ`; where no index
//! varies, that is the plain RGB image. A path fixes its wavelength at the first surface whose
//! index varies, drawn from the one-sample mixture `p(λ) = Σ_k w_k b_k(λ)` with `w_k`
//! proportional to the path's throughput in channel `k`, and multiplies channel `c` by
//! `b_c(λ)/p(λ)` (the balance heuristic over the channels, as spectral MIS does in media):
//! unbiased, because `E[b_c(λ)/p(λ)·g(λ)] = ∫ b_c g`, and never sampling a channel the path no
//! longer carries. Dropping the matching functions' negative lobes only narrows what each
//! channel sees of the rainbow; it cannot bias the rule above, which holds for any densities.

use crate::color::Rgb;
use crate::sampling::distribution::Distribution1D;
use glam::Vec2;
use std::sync::OnceLock;

/// First tabulated wavelength (nm).
pub const CIE_MIN: f64 = 360.0;
/// Last tabulated wavelength (nm).
pub const CIE_MAX: f64 = 830.0;
/// Number of table entries (5 nm spacing).
pub const CIE_SAMPLES: usize = 95;

// CIE 1931 2° standard observer colour matching functions x̄, ȳ, z̄, 360–830 nm in 5 nm steps.
// Source: CIE 15:2004 / ISO 11664-1 tables (the 1 nm CIE data sampled every 5 nm), as tabulated
// e.g. at the CVRL database (http://cvrl.ioo.ucl.ac.uk, "CIE 1931 2-deg XYZ CMFs"). This is the
// same resolution and range Mitsuba 3 uses.
#[rustfmt::skip]
const CIE_X: [f64; CIE_SAMPLES] = [
    0.0001299, 0.0002321, 0.0004149, 0.0007416, 0.001368, 0.002236, 0.004243, 0.00765,
    0.01431, 0.02319, 0.04351, 0.07763, 0.13438, 0.21477, 0.2839, 0.3285,
    0.34828, 0.34806, 0.3362, 0.3187, 0.2908, 0.2511, 0.19536, 0.1421,
    0.09564, 0.05795001, 0.03201, 0.0147, 0.0049, 0.0024, 0.0093, 0.0291,
    0.06327, 0.1096, 0.1655, 0.2257499, 0.2904, 0.3597, 0.4334499, 0.5120501,
    0.5945, 0.6784, 0.7621, 0.8425, 0.9163, 0.9786, 1.0263, 1.0567,
    1.0622, 1.0456, 1.0026, 0.9384, 0.8544499, 0.7514, 0.6424, 0.5419,
    0.4479, 0.3608, 0.2835, 0.2187, 0.1649, 0.1212, 0.0874, 0.0636,
    0.04677, 0.0329, 0.0227, 0.01584, 0.01135916, 0.008110916, 0.005790346, 0.004109457,
    0.002899327, 0.00204919, 0.001439971, 0.0009999493, 0.0006900786, 0.0004760213, 0.0003323011, 0.0002348261,
    0.0001661505, 0.000117413, 0.00008307527, 0.00005870652, 0.00004150994, 0.00002935326, 0.00002067383, 0.00001455977,
    0.00001025398, 0.000007221456, 0.000005085868, 0.000003581652, 0.000002522525, 0.000001776509, 0.000001251141,
];
#[rustfmt::skip]
const CIE_Y: [f64; CIE_SAMPLES] = [
    0.000003917, 0.000006965, 0.00001239, 0.00002202, 0.000039, 0.000064, 0.00012, 0.000217,
    0.000396, 0.00064, 0.00121, 0.00218, 0.004, 0.0073, 0.0116, 0.01684,
    0.023, 0.0298, 0.038, 0.048, 0.06, 0.0739, 0.09098, 0.1126,
    0.13902, 0.1693, 0.20802, 0.2586, 0.323, 0.4073, 0.503, 0.6082,
    0.71, 0.7932, 0.862, 0.9148501, 0.954, 0.9803, 0.9949501, 1.0,
    0.995, 0.9786, 0.952, 0.9154, 0.87, 0.8163, 0.757, 0.6949,
    0.631, 0.5668, 0.503, 0.4412, 0.381, 0.321, 0.265, 0.217,
    0.175, 0.1382, 0.107, 0.0816, 0.061, 0.04458, 0.032, 0.0232,
    0.017, 0.01192, 0.00821, 0.005723, 0.004102, 0.002929, 0.002091, 0.001484,
    0.001047, 0.00074, 0.00052, 0.0003611, 0.0002492, 0.0001719, 0.00012, 0.0000848,
    0.00006, 0.0000424, 0.00003, 0.0000212, 0.00001499, 0.0000106, 0.0000074657, 0.0000052578,
    0.0000037029, 0.0000026078, 0.0000018366, 0.0000012934, 0.00000091093, 0.00000064153, 0.00000045181,
];
#[rustfmt::skip]
const CIE_Z: [f64; CIE_SAMPLES] = [
    0.0006061, 0.001086, 0.001946, 0.003486, 0.006450001, 0.01054999, 0.02005001, 0.03621,
    0.06785001, 0.1102, 0.2074, 0.3713, 0.6456, 1.0390501, 1.3856, 1.62296,
    1.74706, 1.7826, 1.77211, 1.7441, 1.6692, 1.5281, 1.28764, 1.0419,
    0.8129501, 0.6162, 0.46518, 0.3533, 0.272, 0.2123, 0.1582, 0.1117,
    0.07824999, 0.05725001, 0.04216, 0.02984, 0.0203, 0.0134, 0.008749999, 0.005749999,
    0.0039, 0.002749999, 0.0021, 0.0018, 0.001650001, 0.0014, 0.0011, 0.001,
    0.0008, 0.0006, 0.00034, 0.00024, 0.00019, 0.0001, 0.00004999999, 0.00003,
    0.00002, 0.00001, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
];

/// Linear interpolation in a table of the CIE range's 5 nm steps; zero outside the range.
pub fn table_lerp(table: &[f64; CIE_SAMPLES], w: f64) -> f64 {
    if !(CIE_MIN..=CIE_MAX).contains(&w) {
        return 0.0;
    }
    let t = (w - CIE_MIN) * ((CIE_SAMPLES - 1) as f64 / (CIE_MAX - CIE_MIN));
    let i0 = (t.floor() as usize).min(CIE_SAMPLES - 2);
    let f = t - i0 as f64;
    (1.0 - f) * table[i0] + f * table[i0 + 1]
}

/// The CIE 1931 colour matching functions (x̄, ȳ, z̄) at `w` nm, zero outside 360–830 nm.
pub fn cie1931_xyz(w: f64) -> [f64; 3] {
    [table_lerp(&CIE_X, w), table_lerp(&CIE_Y, w), table_lerp(&CIE_Z, w)]
}

/// XYZ → linear sRGB (Rec. 709, D65).
pub fn xyz_to_srgb(c: [f64; 3]) -> [f64; 3] {
    [
        3.240479 * c[0] - 1.537150 * c[1] - 0.498535 * c[2],
        -0.969256 * c[0] + 1.875991 * c[1] + 0.041556 * c[2],
        0.055648 * c[0] - 0.204043 * c[1] + 1.057311 * c[2],
    ]
}

/// The shortest wavelength of the bands, in nm.
pub const LAMBDA_MIN: f32 = CIE_MIN as f32;
/// The longest wavelength of the bands, in nm.
pub const LAMBDA_MAX: f32 = CIE_MAX as f32;
/// Bins of the bands: 2 nm each.
const BINS: usize = 235;

/// The three channels' bands, as distributions over `[0, 1]` ↦ `[LAMBDA_MIN, LAMBDA_MAX]`.
fn bands() -> &'static [Distribution1D; 3] {
    static BANDS: OnceLock<[Distribution1D; 3]> = OnceLock::new();
    BANDS.get_or_init(|| {
        let width = (CIE_MAX - CIE_MIN) / BINS as f64;
        std::array::from_fn(|c| {
            let weights: Vec<f32> = (0..BINS)
                .map(|i| xyz_to_srgb(cie1931_xyz(CIE_MIN + (i as f64 + 0.5) * width))[c].max(0.0) as f32)
                .collect();
            Distribution1D::new(&weights).expect("every channel has a band")
        })
    })
}

fn to_unit(lambda: f32) -> f32 {
    (lambda - LAMBDA_MIN) / (LAMBDA_MAX - LAMBDA_MIN)
}

/// Channel `c`'s band density `b_c(λ)`, per nm.
pub fn band_density(c: usize, lambda: f32) -> f32 {
    bands()[c].pdf(to_unit(lambda)) / (LAMBDA_MAX - LAMBDA_MIN)
}

/// `∫ b_c` over wavelengths below `lambda`: the share of channel `c` that sees an index given
/// for shorter wavelengths.
pub fn band_mass_below(c: usize, lambda: f32) -> f64 {
    let x = (to_unit(lambda).clamp(0.0, 1.0) as f64) * BINS as f64;
    let full = x.floor() as usize;
    let bin = |i: usize| bands()[c].pdf(((i as f64 + 0.5) / BINS as f64) as f32) as f64 / BINS as f64;
    let partial = if full < BINS { bin(full) * (x - full as f64) } else { 0.0 };
    (0..full).map(bin).sum::<f64>() + partial
}

/// A path's wavelength and the factor each channel of its throughput takes with it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WavelengthSample {
    /// In nm.
    pub lambda: f32,
    /// `b_c(λ)/p(λ)` per channel.
    pub weight: Rgb,
}

/// The channels' mixture weights for a path of throughput `throughput`; `None` when it carries
/// nothing.
fn mixture(throughput: Rgb) -> Option<[f32; 3]> {
    let t = [throughput.r.abs(), throughput.g.abs(), throughput.b.abs()];
    let sum = t[0] + t[1] + t[2];
    (sum > 0.0 && sum.is_finite()).then(|| t.map(|x| x / sum))
}

/// Draws a wavelength for a path of throughput `throughput` from the mixture of the bands
/// weighted by it (module docs); `None` when the throughput is black or not finite.
pub fn sample_wavelength(throughput: Rgb, u: Vec2) -> Option<WavelengthSample> {
    let w = mixture(throughput)?;
    // A channel by its weight, then λ in its band; rounding may land on a channel of weight 0.
    let c = if u.x < w[0] {
        0
    } else if u.x < w[0] + w[1] {
        1
    } else {
        2
    };
    let c = if w[c] > 0.0 { c } else { (0..3).rev().find(|&k| w[k] > 0.0)? };
    let (x, _, _) = bands()[c].sample_continuous(u.y);
    let lambda = LAMBDA_MIN + x * (LAMBDA_MAX - LAMBDA_MIN);
    let b: [f32; 3] = std::array::from_fn(|k| band_density(k, lambda));
    let p = w[0] * b[0] + w[1] * b[1] + w[2] * b[2];
    (p > 0.0).then(|| WavelengthSample { lambda, weight: Rgb::new(b[0] / p, b[1] / p, b[2] / p) })
}

/// The density (per nm) of [`sample_wavelength`] drawing `lambda` for `throughput`.
pub fn wavelength_pdf(throughput: Rgb, lambda: f32) -> f32 {
    mixture(throughput).map_or(0.0, |w| (0..3).map(|k| w[k] * band_density(k, lambda)).sum())
}

/// An index of refraction that varies with wavelength: linear between tabulated (λ, η)
/// points, constant beyond the first and last.
#[derive(Clone, Debug, PartialEq)]
pub struct Dispersion {
    lambda: Box<[f32]>,
    eta: Box<[f32]>,
}

impl Dispersion {
    /// From `(λ in nm, η)` points of increasing λ; `None` unless there are some, all finite
    /// with η > 0.
    pub fn from_points(points: &[(f32, f32)]) -> Option<Dispersion> {
        let valid = !points.is_empty()
            && points.iter().all(|&(l, e)| l.is_finite() && e.is_finite() && e > 0.0)
            && points.windows(2).all(|p| p[0].0 < p[1].0);
        valid.then(|| Dispersion {
            lambda: points.iter().map(|p| p.0).collect(),
            eta: points.iter().map(|p| p.1).collect(),
        })
    }

    /// glTF's `KHR_materials_dispersion`: `η(λ) = η_d + (η_d − 1)/V_d · (523655/λ² − 1.5168)`
    /// for the index `eta_d` at the Fraunhofer d line (587.56 nm) and the Abbe number `v_d`,
    /// tabulated every 5 nm (the formula's curvature leaves under 10⁻⁵ between points).
    pub fn from_abbe(eta_d: f32, v_d: f32) -> Option<Dispersion> {
        let eta = |l: f64| eta_d as f64 + (eta_d as f64 - 1.0) / v_d as f64 * (523655.0 / (l * l) - 1.5168);
        let points: Vec<(f32, f32)> =
            (0..=94).map(|i| LAMBDA_MIN as f64 + 5.0 * i as f64).map(|l| (l as f32, eta(l) as f32)).collect();
        Dispersion::from_points(&points)
    }

    /// η at `lambda` nm.
    pub fn eta(&self, lambda: f32) -> f32 {
        let i = self.lambda.partition_point(|&l| l <= lambda);
        if i == 0 {
            return self.eta[0];
        }
        if i == self.lambda.len() {
            return self.eta[i - 1];
        }
        let (l0, l1) = (self.lambda[i - 1], self.lambda[i]);
        let t = (lambda - l0) / (l1 - l0);
        self.eta[i - 1] + t * (self.eta[i] - self.eta[i - 1])
    }

    /// False when η is the same at every wavelength (such glass needs no wavelength).
    pub fn varies(&self) -> bool {
        self.eta.iter().any(|&e| e != self.eta[0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::testing::chi2::{assert_chi2, chi2_discrete};

    #[test]
    fn bands_are_densities_that_cover_their_colours() {
        for c in 0..3 {
            let total = band_mass_below(c, LAMBDA_MAX);
            assert!((total - 1.0).abs() < 1e-5, "channel {c} integrates to {total}");
            let half = band_mass_below(c, 550.0);
            // Blue lies mostly below 550 nm, red above, green around it.
            let expect = [(0.0, 0.2), (0.3, 0.7), (0.9, 1.0 + 1e-6)][c];
            assert!((expect.0..=expect.1).contains(&half), "channel {c}: {half} of it below 550 nm");
        }
        assert_eq!(band_density(0, 300.0), 0.0);
        assert_eq!(band_density(2, 900.0), 0.0);
    }

    /// χ² of the mixture against its pdf over 1 nm cells (two to a bin, so that the uniform
    /// placement within a bin is tested too), for throughputs that weight the channels
    /// differently, one of them with a channel the path no longer carries.
    #[test]
    fn wavelength_sampling_matches_its_pdf() {
        let cases = [Rgb::WHITE, Rgb::new(0.9, 0.05, 0.3), Rgb::new(0.0, 2.0, 0.5)];
        for (k, &t) in cases.iter().enumerate() {
            let cells = (LAMBDA_MAX - LAMBDA_MIN) as usize;
            // Each cell's expected mass: the pdf is constant over it (half a bin).
            let weights: Vec<f64> = (0..cells).map(|i| wavelength_pdf(t, LAMBDA_MIN + i as f32 + 0.5) as f64).collect();
            let mut rng = Pcg32::new(31 + k as u64, 7);
            let result = chi2_discrete(
                &format!("wavelength_mixture_{k}"),
                &weights,
                |u| {
                    let s = sample_wavelength(t, Vec2::new(u, rng.next_f32())).unwrap();
                    ((s.lambda - LAMBDA_MIN) as usize).min(cells - 1)
                },
                400_000,
                cases.len(),
            );
            assert_chi2(&result);
        }
    }

    /// The weights are the bands over the pdf, so each channel's mean weight is `∫ b_c = 1`
    /// whatever the throughput: checked on draws, to 4σ of their own spread, which a weight
    /// over any other density than the one sampled would miss.
    #[test]
    fn weights_average_to_one_per_channel() {
        for (k, t) in [Rgb::WHITE, Rgb::new(0.2, 1.0, 0.05)].into_iter().enumerate() {
            let mut rng = Pcg32::new(5, k as u64);
            let n = 200_000;
            let (mut sum, mut sum_sq) = ([0.0f64; 3], [0.0f64; 3]);
            for _ in 0..n {
                let s = sample_wavelength(t, Vec2::new(rng.next_f32(), rng.next_f32())).unwrap();
                for (c, w) in [s.weight.r, s.weight.g, s.weight.b].into_iter().enumerate() {
                    sum[c] += w as f64;
                    sum_sq[c] += (w as f64).powi(2);
                }
            }
            for c in 0..3 {
                let mean = sum[c] / n as f64;
                let sigma = ((sum_sq[c] / n as f64 - mean * mean) / n as f64).sqrt();
                assert!((mean - 1.0).abs() < 4.0 * sigma, "throughput {t:?}, channel {c}: {mean} ± {sigma}");
            }
        }
        assert!(sample_wavelength(Rgb::BLACK, Vec2::new(0.5, 0.5)).is_none());
    }

    #[test]
    fn abbe_dispersion_is_its_index_at_the_d_line() {
        let d = Dispersion::from_abbe(1.5168, 64.17).unwrap();
        assert!((d.eta(587.56) - 1.5168).abs() < 2e-5, "{}", d.eta(587.56));
        // BK7's catalogue values at the F (486.13 nm) and C (656.27 nm) lines, which define
        // V_d = (n_d − 1)/(n_F − n_C): 1.52238 and 1.51432.
        assert!((d.eta(486.13) - 1.52238).abs() < 5e-4, "{}", d.eta(486.13));
        assert!((d.eta(656.27) - 1.51432).abs() < 5e-4, "{}", d.eta(656.27));
        assert!(d.varies());
    }

    #[test]
    fn tabulated_index_interpolates_and_clamps() {
        let d = Dispersion::from_points(&[(400.0, 1.6), (500.0, 1.5), (700.0, 1.5)]).unwrap();
        assert_eq!(d.eta(300.0), 1.6);
        assert_eq!(d.eta(450.0), 1.55);
        assert_eq!(d.eta(800.0), 1.5);
        assert!(Dispersion::from_points(&[(500.0, 1.5), (400.0, 1.6)]).is_none());
        assert!(Dispersion::from_points(&[(500.0, f32::NAN)]).is_none());
        assert!(!Dispersion::from_points(&[(500.0, 1.5), (600.0, 1.5)]).unwrap().varies());
    }
}
