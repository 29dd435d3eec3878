//! `<spectrum>` values turned into linear sRGB the way Mitsuba 3's RGB variants do at load time.
//!
//! Method (semantics from Mitsuba 3's XML loader and `spectrum_list_to_srgb`, re-implemented):
//! * The wavelength:value list is scaled by `1 / 106.7502593994140625` (the integral of the CIE
//!   1931 ȳ curve over the tabulated range, so a unit spectrum has luminance ≈ 1).
//! * It is integrated by a Riemann sum of 1000 samples at λᵢ = 360 + i·470/999 nm, each weighted
//!   by 470/1000 nm. Samples outside `[first wavelength, last wavelength]` contribute nothing
//!   (the list is *not* extended beyond its ends). Between list entries the value is linearly
//!   interpolated; the CIE curves are linearly interpolated in their 5 nm table.
//! * Reflectances (anything not inside an emitter) are weighted by the CIE D65 illuminant,
//!   normalized by 1/98.99741751876255 so that D65 has the same luminance as the equal-energy
//!   spectrum: a constant reflectance 1 over the whole range comes out ≈ (1, 1, 1) since D65 is
//!   sRGB's white point. Emitter spectra are integrated without D65.
//! * XYZ → linear sRGB (Rec. 709 primaries, D65 white) with the matrix
//!   `[3.240479 −1.537150 −0.498535; −0.969256 1.875991 0.041556; 0.055648 −0.204043 1.057311]`.
//! * Reflectances are clamped to [0, 1], emitter spectra only to ≥ 0 (a warning is issued).
//! * A single value (no `:`) is a uniform spectrum: a grey reflectance, but for an emitter
//!   `value · xyz_to_srgb(1, 1, 1)` ≈ value · (1.2048, 0.9483, 0.9089) — an equal-energy white,
//!   slightly purple in sRGB — as Mitsuba does so that RGB and spectral variants agree.

use crate::error::{LoadError, Location, Result};
use lightpath::spectrum::table_lerp;
pub use lightpath::spectrum::{cie1931_xyz, xyz_to_srgb, CIE_MAX, CIE_MIN, CIE_SAMPLES};

/// 1 / ∫ȳ as used by Mitsuba 3.
#[allow(clippy::excessive_precision)]
pub const CIE_Y_NORMALIZATION: f64 = 1.0 / 106.7502593994140625;
/// Normalization of the D65 table (relative power 100 at 560 nm) to the luminance of E.
pub const D65_NORMALIZATION: f64 = 1.0 / 98.99741751876255;

// Source: CIE S 014-2 / ISO 11664-2 (CIE 15:2004 Table T.1), 5 nm values.
#[rustfmt::skip]
const D65: [f64; CIE_SAMPLES] = [
    46.6383, 49.3637, 52.0891, 51.0323, 49.9755, 52.3118, 54.6482, 68.7015,
    82.7549, 87.1204, 91.486, 92.4589, 93.4318, 90.057, 86.6823, 95.7736,
    104.865, 110.936, 117.008, 117.41, 117.812, 116.336, 114.861, 115.392,
    115.923, 112.367, 108.811, 109.082, 109.354, 108.578, 107.802, 106.296,
    104.79, 106.239, 107.689, 106.047, 104.405, 104.225, 104.046, 102.023,
    100.0, 98.1671, 96.3342, 96.0611, 95.788, 92.2368, 88.6856, 89.3459,
    90.0062, 89.8026, 89.5991, 88.6489, 87.6987, 85.4936, 83.2886, 83.4939,
    83.6992, 81.863, 80.0268, 80.1207, 80.2146, 81.2462, 82.2778, 80.281,
    78.2842, 74.0027, 69.7213, 70.6652, 71.6091, 72.979, 74.349, 67.9765,
    61.604, 65.7448, 69.8856, 72.4863, 75.087, 69.3398, 63.5927, 55.0054,
    46.4182, 56.6118, 66.8054, 65.0941, 63.3828, 63.8434, 64.304, 61.8779,
    59.4519, 55.7054, 51.959, 54.6998, 57.4406, 58.8765, 60.3125,
];

/// D65 relative power at `w` nm scaled to the luminance of the equal-energy spectrum.
pub fn d65(w: f64) -> f64 {
    table_lerp(&D65, w) * D65_NORMALIZATION
}

/// Integrates `f(λ)` against the colour matching functions over the tabulated range, by
/// Mitsuba's Riemann sum (see the module docs), weighted by the normalized D65 illuminant when
/// `with_d65`. `f` carries the caller's choice of normalization.
pub fn integrate_xyz(f: impl Fn(f64) -> f64, with_d65: bool) -> [f64; 3] {
    let steps = 1000;
    let mut xyz = [0.0f64; 3];
    for i in 0..steps {
        let w = CIE_MIN + (i as f64 / (steps - 1) as f64) * (CIE_MAX - CIE_MIN);
        let weight = f(w) * if with_d65 { d65(w) } else { 1.0 };
        let c = cie1931_xyz(w);
        for j in 0..3 {
            xyz[j] += c[j] * weight;
        }
    }
    let dw = (CIE_MAX - CIE_MIN) / steps as f64;
    xyz.map(|x| x * dw)
}

/// A wavelength:value list as a function of λ: linear between the entries, 0 outside them
/// (the list is *not* extended beyond its ends).
pub fn piecewise_linear(wavelengths: &[f64], values: &[f64], w: f64) -> f64 {
    let (first, last) = (wavelengths[0], wavelengths[wavelengths.len() - 1]);
    if w < first || w > last {
        return 0.0;
    }
    // Largest index k ≤ n−2 with wavelengths[k] ≤ w.
    let k = wavelengths[..wavelengths.len() - 1].iter().rposition(|&x| x <= w).unwrap_or(0);
    let (w0, w1, v0, v1) = (wavelengths[k], wavelengths[k + 1], values[k], values[k + 1]);
    ((w - w1) * v0 + (w0 - w) * v1) / (w0 - w1)
}

/// Integrates a wavelength:value list to XYZ (values already scaled by the caller's choice of
/// normalization; see the module docs). `with_d65` weights by the normalized D65 illuminant.
pub fn spectrum_to_xyz(wavelengths: &[f64], values: &[f64], with_d65: bool) -> [f64; 3] {
    integrate_xyz(|w| piecewise_linear(wavelengths, values, w), with_d65)
}

/// Linear sRGB of a reflectance-like spectrum `f(λ)`: weighted by D65 and normalized so that a
/// constant 1 is white (1, 1, 1), not clamped (what Mitsuba's RGB variants compute for
/// reflectances and for inline conductor indices).
pub fn reflectance_to_srgb(f: impl Fn(f64) -> f64) -> [f64; 3] {
    xyz_to_srgb(integrate_xyz(|w| f(w) * CIE_Y_NORMALIZATION, true))
}

/// Planck's law: the spectral radiance of a black body at temperature `t` kelvin, at `w` nm, in
/// W·sr⁻¹·m⁻³ (CODATA 2010 constants, as pbrt-v4's `Blackbody`); 0 for `t` ≤ 0.
pub fn blackbody(w: f64, t: f64) -> f64 {
    if t <= 0.0 {
        return 0.0;
    }
    const C: f64 = 299_792_458.0;
    const H: f64 = 6.62606957e-34;
    const KB: f64 = 1.3806488e-23;
    let l = w * 1e-9;
    2.0 * H * C * C / (l.powi(5) * ((H * C / (l * KB * t)).exp() - 1.0))
}

/// A parsed `<spectrum>` value.
#[derive(Clone, Debug, PartialEq)]
pub enum Spectrum {
    /// One value at all wavelengths.
    Uniform(f64),
    /// Sampled values at strictly increasing wavelengths (nm).
    Sampled {
        /// Wavelengths in nm.
        wavelengths: Vec<f64>,
        /// Values at those wavelengths.
        values: Vec<f64>,
    },
    /// Linear sRGB already (the `uniform`, `d65` and `srgb` plugins in Mitsuba's RGB
    /// variants), the same for emitters and reflectances.
    Rgb([f64; 3]),
}

impl Spectrum {
    /// Checks Mitsuba's rules: at least two entries, strictly increasing wavelengths.
    pub fn sampled(wavelengths: Vec<f64>, values: Vec<f64>, loc: &Location) -> Result<Spectrum> {
        if wavelengths.len() < 2 {
            return Err(LoadError::invalid(loc, "a sampled spectrum needs at least two wavelength:value entries"));
        }
        if wavelengths.windows(2).any(|w| w[1] <= w[0]) {
            return Err(LoadError::invalid(loc, "spectrum wavelengths must be strictly increasing"));
        }
        Ok(Spectrum::Sampled { wavelengths, values })
    }

    /// Linear sRGB as Mitsuba's RGB variants compute it; `emitter` selects the emitter rules
    /// (no D65 weighting, no upper clamp, uniform spectra as equal-energy white). A warning is
    /// returned when the colour had to be clamped.
    pub fn to_rgb(&self, emitter: bool) -> ([f64; 3], Option<String>) {
        match self {
            Spectrum::Rgb(c) => (*c, None),
            Spectrum::Uniform(v) => {
                if emitter {
                    (xyz_to_srgb([1.0; 3]).map(|c| c * v), None)
                } else {
                    ([*v; 3], None)
                }
            }
            Spectrum::Sampled { wavelengths, values } => {
                let scaled: Vec<f64> = values.iter().map(|v| v * CIE_Y_NORMALIZATION).collect();
                let rgb = xyz_to_srgb(spectrum_to_xyz(wavelengths, &scaled, !emitter));
                let clamped = if emitter { rgb.map(|c| c.max(0.0)) } else { rgb.map(|c| c.clamp(0.0, 1.0)) };
                let warn = (clamped != rgb).then(|| {
                    format!("spectrum: clamping out-of-gamut colour ({:.4}, {:.4}, {:.4})", rgb[0], rgb[1], rgb[2])
                });
                (clamped, warn)
            }
        }
    }
}

impl Spectrum {
    /// Linear sRGB of an unbounded, non-emitter quantity (a conductor's `eta` and `k` given
    /// inline), as Mitsuba 3.9's RGB variants load it: a uniform value stays grey; a sampled
    /// spectrum is weighted by D65 like a reflectance but only clamped to ≥ 0 (verified against
    /// Mitsuba: `400:1.5, 700:2.5` loads as (2.29716, 1.97609, 1.62841)). A warning is returned
    /// when a channel had to be clamped.
    pub fn to_rgb_unbounded(&self) -> ([f64; 3], Option<String>) {
        match self {
            Spectrum::Rgb(c) => (*c, None),
            Spectrum::Uniform(v) => ([*v; 3], None),
            Spectrum::Sampled { wavelengths, values } => {
                let rgb = reflectance_to_srgb(|w| piecewise_linear(wavelengths, values, w));
                let clamped = rgb.map(|c| c.max(0.0));
                let warn = (clamped != rgb).then(|| {
                    format!("spectrum: clamping out-of-gamut colour ({:.4}, {:.4}, {:.4})", rgb[0], rgb[1], rgb[2])
                });
                (clamped, warn)
            }
        }
    }
}

/// Parses Mitsuba's `.spd` text: one `wavelength value` pair per line, `#` comments.
pub fn parse_spd(text: &str, file: &std::path::Path) -> Result<(Vec<f64>, Vec<f64>)> {
    let (mut wl, mut vals) = (Vec::new(), Vec::new());
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let loc = Location::new(file, i as u32 + 1, 1);
        let toks: Vec<&str> = line.split_whitespace().collect();
        if toks.len() != 2 {
            return Err(LoadError::parse(loc, format!("expected \"wavelength value\", found \"{line}\"")));
        }
        let parse = |t: &str| -> Result<f64> {
            t.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| LoadError::parse(loc.clone(), format!("invalid number \"{t}\"")))
        };
        wl.push(parse(toks[0])?);
        vals.push(parse(toks[1])?);
    }
    Ok((wl, vals))
}

/// The Bradford cone response matrix (Lam 1985), LMS from XYZ: the space in which pbrt-v4's
/// `WhiteBalance` scales each response (von Kries).
const LMS_FROM_XYZ: glam::DMat3 = glam::DMat3::from_cols_array(&[
    0.8951, -0.7502, 0.0389, // column 0
    0.2664, 1.7135, -0.0685, // column 1
    -0.1614, 0.0367, 1.0296, // column 2
]);

/// XYZ of chromaticity `xy` with luminance Y = 1.
fn xyz_of(xy: [f64; 2]) -> glam::DVec3 {
    glam::DVec3::new(xy[0] / xy[1], 1.0, (1.0 - xy[0] - xy[1]) / xy[1])
}

/// pbrt-v4's `WhiteBalance(src, dst)` on XYZ: each Bradford cone response scaled by the
/// target white's over the source white's, so that the source white (Y = 1) maps onto the
/// target white (Y = 1).
pub fn white_balance_xyz(src: [f64; 2], dst: [f64; 2]) -> glam::DMat3 {
    let (s, d) = (LMS_FROM_XYZ * xyz_of(src), LMS_FROM_XYZ * xyz_of(dst));
    LMS_FROM_XYZ.inverse() * glam::DMat3::from_diagonal(d / s) * LMS_FROM_XYZ
}

/// The chromaticity of pbrt-v4's `Spectra::D(t)`, the illuminant its `whitebalance` names: the
/// CIE daylight locus (CIE 15:2004, eq. 3.3–3.4) at the correlated colour temperature
/// t·1.4388/1.4380 (pbrt's update of the radiation constant c₂), and below 4000 K, where
/// the daylight series is not defined, the black body's (as pbrt falls back to it).
pub fn daylight_xy(t: f64) -> [f64; 2] {
    let cct = t * 1.4388 / 1.4380;
    if cct < 4000.0 {
        let [x, y, z] = integrate_xyz(|w| blackbody(w, cct), false);
        return [x / (x + y + z), y / (x + y + z)];
    }
    let (a, b, c, d) = if cct <= 7000.0 {
        (-4.6070e9, 2.9678e6, 0.09911e3, 0.244063)
    } else {
        (-2.0064e9, 1.9018e6, 0.24748e3, 0.237040)
    };
    let x = a / cct.powi(3) + b / (cct * cct) + c / cct + d;
    [x, -3.0 * x * x + 2.870 * x - 0.275]
}

/// The chromaticity of D65, the white of sRGB.
pub const D65_XY: [f64; 2] = [0.3127, 0.3290];

/// pbrt-v4's CIE 1931 sensor white-balanced for an illuminant of temperature `t` kelvin, as
/// a map on linear sRGB: XYZ adapted from the illuminant's white to D65, sRGB's.
pub fn white_balance_srgb(t: f64) -> glam::Mat3 {
    let column = |c: [f64; 3]| glam::DVec3::from(xyz_to_srgb(c));
    let srgb_from_xyz =
        glam::DMat3::from_cols(column([1.0, 0.0, 0.0]), column([0.0, 1.0, 0.0]), column([0.0, 0.0, 1.0]));
    (srgb_from_xyz * white_balance_xyz(daylight_xy(t), D65_XY) * srgb_from_xyz.inverse()).as_mat3()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Bradford adaptation from D50 to D65 is Lindbloom's published matrix (computed from
    /// the whites' XYZ (0.96422, 1, 0.82521) and (0.95047, 1, 1.08883)), and the source white
    /// lands on the target white.
    #[test]
    fn white_balance_is_bradford() {
        let xy = |x: f64, z: f64| [x / (x + 1.0 + z), 1.0 / (x + 1.0 + z)];
        let (d50, d65) = (xy(0.96422, 0.82521), xy(0.95047, 1.08883));
        let m = white_balance_xyz(d50, d65);
        let lindbloom = [
            [0.9555766, -0.0230393, 0.0631636],
            [-0.0282895, 1.0099416, 0.0210077],
            [0.0122982, -0.0204830, 1.3299098],
        ];
        for (r, row) in lindbloom.iter().enumerate() {
            for (c, &v) in row.iter().enumerate() {
                assert!((m.col(c)[r] - v).abs() < 2e-6, "({r}, {c}): {} against {v}", m.col(c)[r]);
            }
        }
        assert!((m * xyz_of(d50) - xyz_of(d65)).length() < 1e-12);
    }

    /// The daylight locus passes through D65 at 6504 K and D50 at 5003 K (correlated colour
    /// temperatures with c₂ = 1.4388, so pbrt's temperatures 6500 and 5000), and balancing
    /// for 6500 K leaves sRGB nearly as it is.
    #[test]
    fn daylight_whites() {
        let close = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 5e-4 && (a[1] - b[1]).abs() < 5e-4;
        assert!(close(daylight_xy(6500.0), D65_XY), "{:?}", daylight_xy(6500.0));
        assert!(close(daylight_xy(5000.0), [0.3457, 0.3585]), "{:?}", daylight_xy(5000.0));
        // A 2856 K black body is CIE illuminant A.
        assert!(close(daylight_xy(2856.0 * 1.4380 / 1.4388), [0.44757, 0.40745]), "{:?}", daylight_xy(2856.0));
        let m = white_balance_srgb(6500.0);
        assert!((m - glam::Mat3::IDENTITY).to_cols_array().iter().all(|v| v.abs() < 3e-3), "{m}");
        // Balancing for a warm light makes its white neutral: blue gained, red lost.
        let warm = white_balance_srgb(3000.0);
        assert!(warm.col(2)[2] > 1.5 && warm.col(0)[0] < 0.8, "{warm}");
    }
}
