//! pbrt-v4's spectrum-valued parameters (`rgb`, `blackbody`, `spectrum`) turned into linear
//! sRGB once, at load time, by what each parameter means to pbrt (its `SpectrumType`).
//!
//! pbrt-v4 renders spectrally: an `rgb` reflectance becomes a smooth spectrum whose colour
//! under the sRGB white point (D65) is that rgb, an `rgb` light becomes that spectrum times
//! D65, and the film integrates radiance against the CIE 1931 matching functions. An RGB
//! renderer reproduces that by converting every spectrum once, with the CIE 1931 tables and
//! conversions of [`crate::spectrum`] (CIE 15:2004, 5 nm, the XYZ → linear sRGB matrix):
//!
//! - **Illuminants** (`L` and `I` of lights): pbrt divides every light's spectrum by its
//!   luminance (`scale /= SpectrumToPhotometric(L)`, taking only the colour space's D65 for an
//!   `rgb` value), so a light's colour is its *chromaticity* at luminance 1, times `scale`. An
//!   `rgb` light is therefore that rgb; a `blackbody` (pbrt normalises it to a peak of 1,
//!   which the luminance division cancels), sampled spectrum or named illuminant becomes
//!   `xyz_to_srgb(XYZ / Y)`. The named standard illuminants are taken at the chromaticities
//!   the CIE publishes for them (CIE 15:2004, Tables T.3 and T.8, 2° observer; ACES's D60 white,
//!   SMPTE ST 2065-1): the same integral pbrt computes from their tables.
//! - **Reflectances** (albedo spectra such as `reflectance`): the colour under D65,
//!   normalised so that a constant 1 is white, clamped to [0, 1] with a warning (the
//!   conversion Mitsuba's RGB variants use, [`Spectrum::to_rgb`]). A `blackbody` is used
//!   with pbrt's peak normalisation. `rgb` values must lie in [0, 1], as pbrt requires.
//! - **Unbounded** values (a conductor's `eta` and `k`): weighted by D65 like a reflectance
//!   but only clamped to ≥ 0 ([`Spectrum::to_rgb_unbounded`]). The named metals pbrt ships
//!   (`metal-{Ag,Al,Au,Cu,MgO,TiO2}-{eta,k}`) are Mitsuba's tabulated conductors of the same
//!   names, as lightpath's Mitsuba loader reads them
//!   ([`conductor_preset`]); pbrt's brass (`metal-CuZn-*`) has no table here and is refused.
//! - **Real indices of refraction** (a dielectric's `eta`): a spectrum that varies makes
//!   `dielectric`, `thindielectric` and the coated materials' interfaces disperse light
//!   ([`lightpath::spectrum`], as pbrt's spectral rendering does), with its value at 550 nm as
//!   the nominal index; an `rgb` index is taken at 550 nm, with a warning. The named glasses
//!   (`glass-BK7`, `glass-BAF10`, `glass-FK51A`, `glass-LASF9`, `glass-F5`, `glass-F10`,
//!   `glass-F11`, which pbrt tabulates from refractiveindex.info) are evaluated from the
//!   Sellmeier coefficients of the SCHOTT catalogue (N-BK7, N-BAF10, N-FK51A, N-LASF9, SF5,
//!   SF10, SF11) that those tables were computed from.
//!
//! A `spectrum` is an inline list of wavelength (nm) / value pairs, a named spectrum, or the name
//! of a file of such pairs (whitespace-separated numbers, `#` comments; relative to the file
//! that names it). Between the listed wavelengths a spectrum is linear, outside them 0, as in
//! pbrt. Named spectra that describe camera sensors are refused with a message.

use super::{Loader, Param, Params, Values};
use crate::error::{LoadError, Location, Result};
use crate::spectrum::{
    blackbody, integrate_xyz, piecewise_linear, reflectance_to_srgb, xyz_to_srgb, Spectrum, CIE_MAX, CIE_MIN,
};
use lightpath::bsdf::conductor_presets::conductor_preset;
use lightpath::color::Rgb;
use lightpath::spectrum::Dispersion;
use std::path::Path;
use std::sync::Arc;

/// How a parameter's spectrum is used (pbrt-v4's `SpectrumType`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum SpectrumType {
    /// A reflectance in [0, 1].
    Albedo,
    /// Any non-negative value (indices of refraction and absorption).
    Unbounded,
    /// Emitted light.
    Illuminant,
}

/// The metals pbrt-v4 names, all of which Mitsuba tabulates under the same name.
const METALS: &[&str] = &["Ag", "Al", "Au", "Cu", "MgO", "TiO2"];

/// Sellmeier coefficients `(B1, B2, B3, C1, C2, C3)`, C in µm², of the glasses pbrt-v4 names:
/// n² = 1 + Σ Bᵢ λ² / (λ² − Cᵢ), λ in µm (SCHOTT optical glass catalogue).
#[rustfmt::skip]
const GLASSES: &[(&str, [f64; 6])] = &[
    ("glass-BK7", [1.03961212, 0.231792344, 1.01046945, 0.00600069867, 0.0200179144, 103.560653]),
    ("glass-BAF10", [1.5851495, 0.143559385, 1.08521269, 0.00926681282, 0.0424489805, 105.613573]),
    ("glass-FK51A", [0.971247817, 0.216901417, 0.904651666, 0.00472301995, 0.0153575612, 168.68133]),
    ("glass-LASF9", [2.00029547, 0.298926886, 1.80691843, 0.0121426017, 0.0538736236, 156.530829]),
    ("glass-F5", [1.52481889, 0.187085527, 1.42729015, 0.011254756, 0.0588995392, 129.141675]),
    ("glass-F10", [1.62153902, 0.256287842, 1.64447552, 0.0122241457, 0.0595736775, 147.468793]),
    ("glass-F11", [1.73759695, 0.313747346, 1.89878101, 0.013188707, 0.0623068142, 155.23629]),
];

/// CIE 1931 chromaticities (x, y) of the illuminants pbrt-v4 names.
#[rustfmt::skip]
const ILLUMINANTS: &[(&str, [f64; 2])] = &[
    ("stdillum-A", [0.44757, 0.40745]),
    ("stdillum-D50", [0.34567, 0.35850]),
    ("stdillum-D65", [0.31271, 0.32902]),
    ("stdillum-F1", [0.31310, 0.33727]),
    ("stdillum-F2", [0.37208, 0.37529]),
    ("stdillum-F3", [0.40910, 0.39430]),
    ("stdillum-F4", [0.44018, 0.40329]),
    ("stdillum-F5", [0.31379, 0.34531]),
    ("stdillum-F6", [0.37790, 0.38835]),
    ("stdillum-F7", [0.31292, 0.32933]),
    ("stdillum-F8", [0.34588, 0.35875]),
    ("stdillum-F9", [0.37417, 0.37281]),
    ("stdillum-F10", [0.34609, 0.35986]),
    ("stdillum-F11", [0.38052, 0.37713]),
    ("stdillum-F12", [0.43695, 0.40441]),
    ("illum-acesD60", [0.32168, 0.33767]),
];

/// The refractive index of a named glass at `w` nm.
pub(super) fn sellmeier(c: &[f64; 6], w: f64) -> f64 {
    let l2 = (w * 1e-3).powi(2);
    (1.0 + c[0] * l2 / (l2 - c[3]) + c[1] * l2 / (l2 - c[4]) + c[2] * l2 / (l2 - c[5])).sqrt()
}

/// A spectrum as the file gives it.
enum Given {
    /// `rgb`.
    Rgb(Rgb),
    /// A `float`: the same value at every wavelength.
    Constant(f64),
    /// `blackbody` at this temperature in kelvin.
    Blackbody(f64),
    /// Wavelength / value pairs, inline or from a file.
    Sampled(Vec<f64>, Vec<f64>),
    /// One of pbrt's named metals: Mitsuba's table entry, and whether it is `k` (else `eta`).
    Metal(&'static str, bool),
    /// One of pbrt's named glasses.
    Glass(&'static [f64; 6]),
    /// One of pbrt's named illuminants, by chromaticity.
    Illuminant([f64; 2]),
}

/// pbrt normalises `blackbody` spectra to a peak of 1; the peak is at Wien's λ = b/T.
pub(super) fn normalized_blackbody(t: f64) -> impl Fn(f64) -> f64 {
    let peak = blackbody(2.897_771_955e6 / t, t);
    move |w| blackbody(w, t) / peak
}

/// Checks pbrt's rules for a wavelength/value list: pairs, strictly increasing wavelengths.
fn pairs(v: &[f64], loc: &Location, what: &str) -> Result<(Vec<f64>, Vec<f64>)> {
    if v.len() < 4 || v.len() % 2 != 0 {
        return Err(LoadError::invalid(
            loc,
            format!("{what}: a spectrum needs wavelength/value pairs (at least two), found {} numbers", v.len()),
        ));
    }
    let (wl, vals): (Vec<f64>, Vec<f64>) = v.chunks_exact(2).map(|p| (p[0], p[1])).unzip();
    if wl.windows(2).any(|w| w[1] <= w[0]) || v.iter().any(|x| !x.is_finite()) {
        return Err(LoadError::invalid(loc, format!("{what}: wavelengths must be finite and strictly increasing")));
    }
    Ok((wl, vals))
}

/// Reads a spectrum file: whitespace-separated numbers, `#` to the end of a line a comment
/// (pbrt-v4's `ReadFloatFile`), as wavelength/value pairs.
fn read_spectrum_file(path: &Path, from: &Location) -> Result<(Vec<f64>, Vec<f64>)> {
    let text = std::fs::read_to_string(path).map_err(|e| LoadError::io(Some(from.clone()), path, &e))?;
    let mut numbers = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let content = line.split('#').next().unwrap_or("");
        let mut col = 0;
        for tok in content.split_whitespace() {
            col = content[col..].find(tok).map_or(col, |p| col + p);
            let loc = Location::new(path, i as u32 + 1, col as u32 + 1);
            numbers.push(
                tok.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| LoadError::parse(loc, format!("expected a number, found \"{tok}\"")))?,
            );
            col += tok.len();
        }
    }
    pairs(&numbers, &Location::file(path), "spectrum file")
}

/// A named spectrum, `None` for a name pbrt does not define (then it is a file name).
fn named(name: &str, loc: &Location) -> Result<Option<Given>> {
    if let Some(rest) = name.strip_prefix("metal-") {
        let (metal, k) = if let Some(m) = rest.strip_suffix("-eta") {
            (m, false)
        } else if let Some(m) = rest.strip_suffix("-k") {
            (m, true)
        } else {
            return Ok(None);
        };
        return match METALS.iter().find(|m| **m == metal) {
            Some(m) => Ok(Some(Given::Metal(m, k))),
            None if metal == "CuZn" => Err(LoadError::unsupported(
                loc,
                format!("named spectrum \"{name}\": lightpath has no table for brass; give eta and k as rgb"),
            )),
            None => Ok(None),
        };
    }
    if let Some((_, c)) = GLASSES.iter().find(|(n, _)| *n == name) {
        return Ok(Some(Given::Glass(c)));
    }
    if let Some((_, xy)) = ILLUMINANTS.iter().find(|(n, _)| *n == name) {
        return Ok(Some(Given::Illuminant(*xy)));
    }
    let sensor = ["canon_", "nikon_", "sony_", "hasselblad_", "fujifilm_", "dji_", "gopro_", "panasonic_", "samsung_"];
    if sensor.iter().any(|p| name.starts_with(p)) {
        return Err(LoadError::unsupported(
            loc,
            format!("named spectrum \"{name}\" is a camera sensor response; lightpath has no sensor models"),
        ));
    }
    Ok(None)
}

/// The spectrum a parameter gives, `None` when it is of another type (a texture, a string).
fn given(p: &Param, dir: &Path) -> Result<Option<Given>> {
    let what = format!("\"{} {}\"", p.ty, p.name);
    Ok(Some(match (p.ty.as_str(), &p.values) {
        ("rgb" | "color", Values::Numbers(v)) if v.len() == 3 => {
            if v.iter().any(|x| !x.is_finite() || *x < 0.0) {
                return Err(LoadError::invalid(&p.loc, format!("{what}: rgb values must be finite and ≥ 0")));
            }
            Given::Rgb(Rgb::new(v[0] as f32, v[1] as f32, v[2] as f32))
        }
        ("float", Values::Numbers(v)) if v.len() == 1 => Given::Constant(v[0]),
        ("blackbody", Values::Numbers(v)) if v.len() == 1 => {
            if !(v[0].is_finite() && v[0] > 0.0) {
                return Err(LoadError::invalid(&p.loc, format!("{what}: the temperature must be positive")));
            }
            Given::Blackbody(v[0])
        }
        ("blackbody", _) => {
            return Err(LoadError::invalid(
                &p.loc,
                format!("{what}: pbrt-v4 blackbody takes one value, the temperature"),
            ))
        }
        ("spectrum", Values::Numbers(v)) => {
            let (wl, vals) = pairs(v, &p.loc, &what)?;
            Given::Sampled(wl, vals)
        }
        ("spectrum", Values::Strings(s)) if s.len() == 1 => match named(&s[0], &p.loc)? {
            Some(g) => g,
            None => {
                let (wl, vals) = read_spectrum_file(&dir.join(&s[0]), &p.loc)?;
                Given::Sampled(wl, vals)
            }
        },
        ("rgb" | "color" | "float" | "spectrum", _) => {
            return Err(LoadError::invalid(&p.loc, format!("{what}: malformed value")));
        }
        _ => return Ok(None),
    }))
}

/// `xyz_to_srgb` of a chromaticity at luminance 1.
fn chromaticity_to_rgb(xy: [f64; 2]) -> [f64; 3] {
    let [x, y] = xy;
    xyz_to_srgb([x / y, 1.0, (1.0 - x - y) / y])
}

fn to_rgb(c: [f64; 3]) -> Rgb {
    Rgb::new(c[0] as f32, c[1] as f32, c[2] as f32)
}

/// Clamps a converted colour, with a warning naming the parameter when it had to.
fn clamped(c: [f64; 3], max: f64, p: &Param, warnings: &mut Vec<String>) -> Rgb {
    let k = c.map(|v| v.clamp(0.0, max));
    if k != c {
        warnings.push(format!(
            "{}: \"{} {}\": clamping the out-of-gamut colour ({:.4}, {:.4}, {:.4})",
            p.loc, p.ty, p.name, c[0], c[1], c[2]
        ));
    }
    to_rgb(k)
}

impl Given {
    fn as_function(&self) -> Option<Box<dyn Fn(f64) -> f64 + '_>> {
        match self {
            Given::Blackbody(t) => Some(Box::new(normalized_blackbody(*t))),
            Given::Sampled(wl, vals) => Some(Box::new(move |w| piecewise_linear(wl, vals, w))),
            Given::Glass(c) => Some(Box::new(move |w| sellmeier(c, w))),
            Given::Rgb(_) | Given::Constant(_) | Given::Metal(..) | Given::Illuminant(_) => None,
        }
    }

    /// The colour of this spectrum used as `ty` (see the module docs).
    fn color(&self, ty: SpectrumType, p: &Param, warnings: &mut Vec<String>) -> Result<Rgb> {
        let refuse = |what: &str, only: &str| {
            Err(LoadError::invalid(&p.loc, format!("\"{} {}\": {what}; {only}", p.ty, p.name)))
        };
        match (self, ty) {
            (Given::Rgb(c), SpectrumType::Albedo) if c.max_component() > 1.0 => Err(LoadError::invalid(
                &p.loc,
                format!("\"{} {}\": a reflectance's rgb values must not exceed 1, found {c:?}", p.ty, p.name),
            )),
            (Given::Rgb(c), _) => Ok(*c),
            (Given::Constant(v), _) => Ok(Rgb::splat(*v as f32)),
            (Given::Illuminant(xy), SpectrumType::Illuminant) => Ok(to_rgb(chromaticity_to_rgb(*xy))),
            (Given::Illuminant(_), _) => refuse("it names an illuminant", "only light sources take one"),
            (Given::Metal(name, k), SpectrumType::Unbounded) => {
                let (eta, kk) = conductor_preset(name).expect("every listed metal has a preset");
                Ok(Rgb::from(if *k { kk } else { eta }))
            }
            (Given::Metal(..) | Given::Glass(_), SpectrumType::Albedo | SpectrumType::Illuminant) => {
                refuse("it names an index of refraction", "only conductor and dielectric indices take one")
            }
            (Given::Sampled(wl, vals), SpectrumType::Albedo) => {
                let s = Spectrum::Sampled { wavelengths: wl.clone(), values: vals.clone() };
                let (c, warn) = s.to_rgb(false);
                warnings.extend(warn.map(|w| format!("{}: \"{} {}\": {w}", p.loc, p.ty, p.name)));
                Ok(to_rgb(c))
            }
            (Given::Sampled(wl, vals), SpectrumType::Unbounded) => {
                let s = Spectrum::Sampled { wavelengths: wl.clone(), values: vals.clone() };
                let (c, warn) = s.to_rgb_unbounded();
                warnings.extend(warn.map(|w| format!("{}: \"{} {}\": {w}", p.loc, p.ty, p.name)));
                Ok(to_rgb(c))
            }
            (_, SpectrumType::Illuminant) => {
                let f = self.as_function().expect("the remaining kinds are functions of λ");
                let xyz = integrate_xyz(f, false);
                if !(xyz[1] > 0.0) {
                    return refuse("the spectrum has no luminance", "a light needs some visible emission");
                }
                Ok(clamped(xyz_to_srgb(xyz.map(|v| v / xyz[1])), f64::INFINITY, p, warnings))
            }
            (_, SpectrumType::Albedo) => {
                let f = self.as_function().expect("the remaining kinds are functions of λ");
                Ok(clamped(reflectance_to_srgb(f), 1.0, p, warnings))
            }
            (_, SpectrumType::Unbounded) => {
                let f = self.as_function().expect("the remaining kinds are functions of λ");
                Ok(clamped(reflectance_to_srgb(f), f64::INFINITY, p, warnings))
            }
        }
    }

    /// The value at 550 nm, for a real index of refraction; `true` when it varies with λ.
    fn at_550(&self, p: &Param) -> Result<(f64, bool)> {
        const W: f64 = 550.0;
        match self {
            Given::Constant(v) => Ok((*v, false)),
            Given::Rgb(c) => Ok((c.luminance() as f64, !(c.r == c.g && c.g == c.b))),
            Given::Metal(..) | Given::Illuminant(_) => Err(LoadError::invalid(
                &p.loc,
                format!("\"{} {}\": a dielectric's index must be a real index of refraction", p.ty, p.name),
            )),
            Given::Sampled(wl, vals) if !(wl[0]..=wl[wl.len() - 1]).contains(&W) => Err(LoadError::invalid(
                &p.loc,
                format!("\"{} {}\": the spectrum must cover 550 nm, where lightpath evaluates indices", p.ty, p.name),
            )),
            Given::Sampled(_, vals) => {
                let f = self.as_function().expect("sampled");
                Ok((f(W), vals.windows(2).any(|v| v[0] != v[1])))
            }
            Given::Blackbody(_) | Given::Glass(_) => Ok((self.as_function().expect("a function")(W), true)),
        }
    }
}

impl Params {
    /// The colour of spectrum parameter `name` used as `ty`; `None` when it is absent or of a
    /// non-spectral type (such as a `texture` reference). Relative file names resolve in `dir`.
    pub(super) fn spectrum(
        &self,
        name: &str,
        ty: SpectrumType,
        dir: &Path,
        warnings: &mut Vec<String>,
    ) -> Result<Option<Rgb>> {
        let Some(p) = self.list.iter().find(|p| p.name == name && p.ty != "texture") else { return Ok(None) };
        p.used.set(true);
        match given(p, dir)? {
            Some(g) => Ok(Some(g.color(ty, p, warnings)?)),
            None => Err(LoadError::invalid(&p.loc, format!("\"{} {name}\" is not a spectrum", p.ty))),
        }
    }

    /// A real index of refraction that may vary with wavelength: a `float`, or a spectrum
    /// whose value at 550 nm is the nominal index and which, where it varies, disperses light
    /// ([`lightpath::spectrum`]): tabulated at its own wavelengths, or every 5 nm for the
    /// named glasses. An `rgb` index is used at 550 nm, with a warning.
    pub(super) fn dispersive_index(
        &self,
        name: &str,
        dir: &Path,
        warnings: &mut Vec<String>,
    ) -> Result<Option<(f32, Option<Arc<Dispersion>>)>> {
        let Some(p) = self.find(name) else { return Ok(None) };
        let Some(g) = given(p, dir)? else {
            return Err(LoadError::invalid(&p.loc, format!("\"{} {name}\" is not an index of refraction", p.ty)));
        };
        let (eta, varies) = g.at_550(p)?;
        if !(eta.is_finite() && eta > 0.0) {
            return Err(LoadError::invalid(&p.loc, format!("\"{} {name}\": the index {eta} must be positive", p.ty)));
        }
        let points: Option<Vec<(f32, f32)>> = match &g {
            _ if !varies => None,
            Given::Rgb(_) => {
                warnings.push(format!(
                    "{}: \"{} {name}\": an rgb index does not disperse; the index at 550 nm ({eta:.5}) is used",
                    p.loc, p.ty
                ));
                None
            }
            Given::Sampled(wl, vals) => Some(wl.iter().zip(vals).map(|(&l, &v)| (l as f32, v as f32)).collect()),
            _ => {
                let f = g.as_function().expect("the varying kinds are functions of λ");
                let steps = ((CIE_MAX - CIE_MIN) / 5.0) as usize;
                Some((0..=steps).map(|i| CIE_MIN + 5.0 * i as f64).map(|l| (l as f32, f(l) as f32)).collect())
            }
        };
        let dispersion = match points {
            Some(points) => Some(Arc::new(Dispersion::from_points(&points).ok_or_else(|| {
                LoadError::invalid(
                    &p.loc,
                    format!("\"{} {name}\": the index must be positive at every wavelength", p.ty),
                )
            })?)),
            None => None,
        };
        Ok(Some((eta as f32, dispersion)))
    }
}

impl Loader {
    /// A light's emitted colour `name` (white by default): an `rgb` as given, other spectra at
    /// luminance 1 (see the module docs).
    pub(super) fn emission(&mut self, params: &Params, name: &str, dir: &Path) -> Result<Rgb> {
        Ok(params.spectrum(name, SpectrumType::Illuminant, dir, &mut self.warnings)?.unwrap_or(Rgb::WHITE))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Sellmeier coefficients reproduce the catalogue's n_d (587.56 nm) of each glass, and
    /// pbrt's tabulated index at 550 nm (interpolated from its table rows).
    #[test]
    fn glass_indices_match_the_catalogue_and_pbrt() {
        let n_d = [1.51680, 1.67003, 1.48656, 1.85025, 1.67270, 1.72825, 1.78472];
        // pbrt-v4's GlassBK7_eta rows 542 nm (1.5189335) and 564 nm (1.5178426), linearly at 550.
        let bk7_550 = 1.5189335 + (1.5178426 - 1.5189335) * 8.0 / 22.0;
        for ((name, c), n) in GLASSES.iter().zip(n_d) {
            assert!((sellmeier(c, 587.5618) - n).abs() < 1e-4, "{name}: {} vs {n}", sellmeier(c, 587.5618));
        }
        assert!((sellmeier(&GLASSES[0].1, 550.0) - bk7_550).abs() < 2e-5);
    }

    /// The named illuminants' chromaticities agree with what the CIE tables give: D65 by
    /// integrating lightpath's D65 table, A by integrating the CIE's closed form of illuminant A
    /// (CIE 15:2004 eq. 1, a Planckian radiator at 2848 K with c₂ = 1.435·10⁷ nm·K).
    #[test]
    fn named_illuminants_match_their_spectra() {
        let xy = |xyz: [f64; 3]| [xyz[0] / xyz.iter().sum::<f64>(), xyz[1] / xyz.iter().sum::<f64>()];
        let d65 = xy(integrate_xyz(|_| 1.0, true));
        let c2_over_t = 1.435e7f64 / 2848.0;
        let illuminant_a =
            |w: f64| (560.0 / w).powi(5) * ((c2_over_t / 560.0).exp() - 1.0) / ((c2_over_t / w).exp() - 1.0);
        let a = xy(integrate_xyz(illuminant_a, false));
        for (name, got) in [("stdillum-D65", d65), ("stdillum-A", a)] {
            let (_, want) = ILLUMINANTS.iter().find(|(n, _)| *n == name).unwrap();
            assert!((got[0] - want[0]).abs() < 5e-4 && (got[1] - want[1]).abs() < 5e-4, "{name}: {got:?} vs {want:?}");
        }
        // D65 at luminance 1 is sRGB white.
        let w = chromaticity_to_rgb(ILLUMINANTS[2].1);
        assert!(w.iter().all(|c| (c - 1.0).abs() < 2e-3), "{w:?}");
    }
}
