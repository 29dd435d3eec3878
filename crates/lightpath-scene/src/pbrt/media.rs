//! pbrt-v4's participating media: `MakeNamedMedium` of type `homogeneous` (`sigma_a`,
//! `sigma_s`, unbounded spectra with pbrt's default of 1; `scale`; `g`, the Henyey–Greenstein
//! asymmetry), `uniformgrid` (the same coefficients scaled by a `density` grid of `nx`×`ny`×`nz`
//! values over the box `p0`–`p1`) and `rgbgrid` (RGB grids of `sigma_a` and `sigma_s`, a
//! missing one being 1 everywhere, times `scale`), placed by `MediumInterface` on the shapes
//! that follow it and, through the outside medium current at `Camera`, around the camera.
//! Grids live in the coordinate system current at `MakeNamedMedium`, their samples at cell
//! centres, fading to zero over the outer half cells (pbrt's `SampledGrid`). Homogeneous and
//! `uniformgrid` media emit σ_a·`Le`·`Lescale` (a scalar `Lescale`). `cloud` is pbrt-v4's
//! procedural cloud (`lightpath::medium::cloud`) over the box `p0`–`p1`. `nanovdb` reads the
//! float grids `density` and `temperature` (or those `gridname` and `temperaturename` name)
//! of a NanoVDB file (`crate::nanovdb`), the density scaling σ_a and σ_s inside the world box of
//! the grids' active voxels, the temperature making the medium emit blackbody light. Measured
//! `preset`s, `rgbgrid` emission and grid media's `temperature` parameter are not rendered.

use super::spectra::{normalized_blackbody, SpectrumType};
use super::{GraphicsState, Loader, Params, Token};
use crate::error::{LoadError, Location, Result};
use crate::nanovdb::read_grids;
use crate::spectrum::{integrate_xyz, xyz_to_srgb};
use glam::{DMat4, DVec3};
use lightpath::color::Rgb;
use lightpath::medium::cloud::Cloud;
use lightpath::medium::grid::{Density, GridBorder, GridDensity, GridFilter, Temperature, VolumeGrid};
use lightpath::medium::{Medium, MediumBoundary, Phase};
use std::path::Path;
use std::sync::Arc;

impl Loader {
    /// A `MakeNamedMedium` named `name`.
    pub(super) fn medium(&mut self, name: &Token, params: &Params, dir: &Path) -> Result<Medium> {
        self.start_ctm(&format!("medium \"{}\"", name.text), &name.loc);
        let ty = params.string("type")?.unwrap_or_default();
        match ty.as_str() {
            "homogeneous" | "uniformgrid" | "rgbgrid" => {}
            "cloud" => return self.cloud(name, params, dir),
            "nanovdb" => return self.nanovdb(name, params, dir),
            other => {
                return Err(LoadError::invalid(
                    &name.loc,
                    format!(
                        "medium \"{}\": unknown type \"{other}\" (supported: homogeneous, uniformgrid, rgbgrid, cloud, nanovdb)",
                        name.text
                    ),
                ))
            }
        }
        if let Some(preset) = params.string("preset")? {
            return Err(LoadError::unsupported(
                &params.find("preset").expect("given").loc,
                format!("medium preset \"{preset}\" (measured media): give sigma_a and sigma_s instead"),
            ));
        }
        let scale = params.float("scale", 1.0)?;
        let g = params.float("g", 0.0)?;
        if !(scale.is_finite() && scale >= 0.0) {
            return Err(LoadError::invalid(&name.loc, format!("medium \"{}\": scale {scale} must be ≥ 0", name.text)));
        }
        if !(g > -1.0 && g < 1.0) {
            return Err(LoadError::invalid(&name.loc, format!("medium \"{}\": g {g} must lie in (−1, 1)", name.text)));
        }
        if params.find("temperature").is_some() {
            return Err(LoadError::unsupported(
                &name.loc,
                format!("medium \"{}\": \"temperature\" (blackbody emission) is not rendered", name.text),
            ));
        }
        // Emission: σ_a·Le per unit length, Le an illuminant at luminance 1 times `Lescale`
        // (pbrt-v4 divides by the spectrum's luminance), as in pbrt's homogeneous and
        // uniformgrid media; an rgbgrid's grid of Le is not rendered.
        let lescale = match params.numbers("Lescale")? {
            None => 1.0,
            Some((v, _)) if v.len() == 1 => v[0] as f32,
            Some((_, loc)) => {
                return Err(LoadError::unsupported(
                    loc,
                    format!("medium \"{}\": a grid of \"Lescale\" values", name.text),
                ))
            }
        };
        let emission = if ty == "rgbgrid" {
            if params.numbers("Le")?.is_some_and(|(v, _)| v.iter().any(|&x| x != 0.0)) {
                self.warnings.push(format!(
                    "{}: medium \"{}\": an rgbgrid's emission grid \"Le\" is not rendered",
                    name.loc, name.text
                ));
            }
            Rgb::BLACK
        } else {
            params.spectrum("Le", SpectrumType::Illuminant, dir, &mut self.warnings)?.unwrap_or(Rgb::BLACK) * lescale
        };
        if !(emission.is_finite() && emission.r >= 0.0 && emission.g >= 0.0 && emission.b >= 0.0) {
            return Err(LoadError::invalid(
                &name.loc,
                format!("medium \"{}\": emission {emission:?} must be finite and ≥ 0", name.text),
            ));
        }
        let (scale, phase) = (scale as f32, Phase::HenyeyGreenstein { g: g as f32 });
        if ty == "rgbgrid" {
            let density = self.rgb_grids(name, params)?;
            return Ok(Medium {
                density: Some(Arc::new(density)),
                ..Medium::homogeneous(Rgb::splat(scale), Rgb::splat(scale), phase)
            });
        }
        let sigma = |l: &mut Loader, n: &str| -> Result<Rgb> {
            Ok(params.spectrum(n, SpectrumType::Unbounded, dir, &mut l.warnings)?.unwrap_or(Rgb::WHITE))
        };
        let (sigma_a, sigma_s) = (sigma(self, "sigma_a")?, sigma(self, "sigma_s")?);
        let mut medium = Medium { emission, ..Medium::homogeneous(sigma_a * scale, sigma_s * scale, phase) };
        if ty == "uniformgrid" {
            let (values, loc) = params.numbers("density")?.ok_or_else(|| {
                LoadError::invalid(&name.loc, format!("medium \"{}\": uniformgrid needs \"density\"", name.text))
            })?;
            let grid = self.grid(name, params, values.iter().map(|&v| v as f32).collect(), 1, loc)?;
            medium.density =
                Some(Arc::new(GridDensity::new(Density::Scaled(grid)).map_err(|m| LoadError::invalid(loc, m))?));
        }
        Ok(medium)
    }

    /// pbrt-v4's `cloud` medium (`CloudMedium::Create`): `density` (1), `wispiness` (1),
    /// `frequency` (5), `g`, `sigma_a` and `sigma_s` (1), over the box `p0`–`p1`, all in the
    /// coordinate system at `MakeNamedMedium`; pbrt reads no `scale` for it.
    fn cloud(&mut self, name: &Token, params: &Params, dir: &Path) -> Result<Medium> {
        let number = |n: &str, default: f64| finite(name, params, n, default);
        let (density, wispiness, frequency, g) =
            (number("density", 1.0)?, number("wispiness", 1.0)?, number("frequency", 5.0)?, number("g", 0.0)?);
        if !(g > -1.0 && g < 1.0) {
            return Err(LoadError::invalid(&name.loc, format!("medium \"{}\": g {g} must lie in (−1, 1)", name.text)));
        }
        let sigma = |l: &mut Loader, n: &str| -> Result<Rgb> {
            Ok(params.spectrum(n, SpectrumType::Unbounded, dir, &mut l.warnings)?.unwrap_or(Rgb::WHITE))
        };
        let (sigma_a, sigma_s) = (sigma(self, "sigma_a")?, sigma(self, "sigma_s")?);
        let invalid = |m: String| LoadError::invalid(&name.loc, format!("medium \"{}\": {m}", name.text));
        let cloud = Cloud::new(self.ctm().as_mat4(), density, wispiness, frequency).map_err(invalid)?;
        let density = Density::cloud(cloud, self.grid_to_world(params)?).map_err(invalid)?;
        Ok(Medium {
            density: Some(Arc::new(GridDensity::new(density).map_err(invalid)?)),
            ..Medium::homogeneous(sigma_a, sigma_s, Phase::HenyeyGreenstein { g })
        })
    }

    /// pbrt-v4's `nanovdb` medium (`NanoVDBMedium::Create`): `filename`, the grids `gridname`
    /// (`density`) and `temperaturename` (`temperature`, optional), `sigma_a` and `sigma_s`
    /// (1) times `scale`, `g`, and for the temperature `Lescale` (1), `temperatureoffset`
    /// (or the older `temperaturecutoff`; 0) and `temperaturescale` (1). The grids' world
    /// space is the coordinate system at `MakeNamedMedium`; the medium fills the union of
    /// their world boxes, as in pbrt.
    fn nanovdb(&mut self, name: &Token, params: &Params, dir: &Path) -> Result<Medium> {
        let invalid = |loc: &Location, m: String| LoadError::invalid(loc, format!("medium \"{}\": {m}", name.text));
        let Some(file) = params.string("filename")? else {
            return Err(invalid(&name.loc, "a nanovdb medium needs \"string filename\"".into()));
        };
        let loc = params.find("filename").expect("read above").loc.clone();
        let number = |n: &str, default: f64| finite(name, params, n, default);
        let (scale, g, lescale) = (number("scale", 1.0)?, number("g", 0.0)?, number("Lescale", 1.0)?);
        let offset = number("temperatureoffset", params.float("temperaturecutoff", 0.0)?)?;
        let temperature_scale = number("temperaturescale", 1.0)?;
        if !(g > -1.0 && g < 1.0) {
            return Err(invalid(&name.loc, format!("g {g} must lie in (−1, 1)")));
        }
        if scale < 0.0 || lescale < 0.0 {
            return Err(invalid(&name.loc, format!("scale {scale} and Lescale {lescale} must be ≥ 0")));
        }
        let density_name = params.string("gridname")?.unwrap_or_else(|| "density".into());
        let temperature_name = params.string("temperaturename")?.unwrap_or_else(|| "temperature".into());
        let path = dir.join(&file);
        let mut grids = read_grids(&path, &[&density_name, &temperature_name], self.ctm(), &loc)?;
        let (temperature, density) = (grids.pop().flatten(), grids.pop().flatten());
        let Some(density) = density else {
            return Err(invalid(&loc, format!("\"{}\" has no float grid named \"{density_name}\"", path.display())));
        };
        if density.lowest < 0.0 {
            return Err(invalid(
                &loc,
                format!(
                    "\"{}\": grid \"{density_name}\" holds negative densities (down to {}), which no medium can have",
                    path.display(),
                    density.lowest
                ),
            ));
        }
        let (mut lo, mut hi) = density.world_box;
        if let Some(t) = &temperature {
            (lo, hi) = (lo.min(t.world_box.0), hi.max(t.world_box.1));
        }
        let box_to_world = (self.ctm() * DMat4::from_translation(lo) * DMat4::from_scale(hi - lo)).as_mat4();
        let in_file = |m: String| invalid(&loc, format!("\"{}\": {m}", path.display()));
        let mut grid =
            GridDensity::new(Density::sparse(density.grid, box_to_world).map_err(in_file)?).map_err(in_file)?;
        if let Some(t) = temperature {
            // The grid holds the file's values less their lowest (where some are negative).
            let offset = offset - t.lowest;
            let hottest = (t.grid.max() - offset) * temperature_scale;
            if lescale > 0.0 && hottest > 100.0 {
                grid = grid.with_temperature(blackbody_table(t.grid, offset, temperature_scale, lescale, hottest));
            }
        }
        let sigma = |l: &mut Loader, n: &str| -> Result<Rgb> {
            Ok(params.spectrum(n, SpectrumType::Unbounded, dir, &mut l.warnings)?.unwrap_or(Rgb::WHITE))
        };
        let (sigma_a, sigma_s) = (sigma(self, "sigma_a")?, sigma(self, "sigma_s")?);
        Ok(Medium {
            density: Some(Arc::new(grid)),
            ..Medium::homogeneous(sigma_a * scale, sigma_s * scale, Phase::HenyeyGreenstein { g })
        })
    }

    /// An `rgbgrid`'s grids: `sigma_a` and `sigma_s`, RGB triples per sample; a missing one
    /// is 1 everywhere (pbrt's rule).
    fn rgb_grids(&self, name: &Token, params: &Params) -> Result<GridDensity> {
        let given = |n: &str| {
            params.numbers(n).map(|v| v.map(|(v, loc)| (v.iter().map(|&x| x as f32).collect::<Vec<_>>(), loc.clone())))
        };
        let (a, s) = (given("sigma_a")?, given("sigma_s")?);
        let Some(loc) = a.as_ref().or(s.as_ref()).map(|(_, loc)| loc.clone()) else {
            return Err(LoadError::invalid(
                &name.loc,
                format!("medium \"{}\": rgbgrid needs \"sigma_a\" or \"sigma_s\"", name.text),
            ));
        };
        let grid = |v: Option<(Vec<f32>, Location)>| -> Result<VolumeGrid> {
            match v {
                Some((values, loc)) => self.grid(name, params, values, 3, &loc),
                // One sample, held to the cube's edges: 1 everywhere inside.
                None => VolumeGrid::new(
                    [1; 3],
                    1,
                    vec![1.0],
                    self.grid_to_world(params)?,
                    GridFilter::Nearest,
                    GridBorder::Clamp,
                )
                .map_err(|m| LoadError::invalid(&loc, m)),
            }
        };
        let (absorption, scattering) = (grid(a)?, grid(s)?);
        GridDensity::new(Density::Coefficients { absorption, scattering }).map_err(|m| LoadError::invalid(&loc, m))
    }

    /// A grid of `nx`×`ny`×`nz` samples of `channels` values each from `values` (given at
    /// `loc`), over the medium's box.
    fn grid(
        &self,
        name: &Token,
        params: &Params,
        values: Vec<f32>,
        channels: usize,
        loc: &Location,
    ) -> Result<VolumeGrid> {
        let mut res = [0usize; 3];
        for (r, n) in res.iter_mut().zip(["nx", "ny", "nz"]) {
            let v = params.float(n, 1.0)?;
            if !(v >= 1.0 && v.fract() == 0.0 && v <= 1e9) {
                return Err(LoadError::invalid(
                    loc,
                    format!("medium \"{}\": \"{n}\" must be a positive integer, found {v}", name.text),
                ));
            }
            *r = v as usize;
        }
        VolumeGrid::new(res, channels, values, self.grid_to_world(params)?, GridFilter::Trilinear, GridBorder::Zero)
            .map_err(|m| LoadError::invalid(loc, format!("medium \"{}\": {m}", name.text)))
    }

    /// The world placement of a grid medium's unit cube: the box `p0`–`p1` (default the unit
    /// cube) in the coordinate system current at `MakeNamedMedium`.
    fn grid_to_world(&self, params: &Params) -> Result<glam::Mat4> {
        let point = |n: &str, default: DVec3| -> Result<DVec3> {
            match params.numbers(n)? {
                None => Ok(default),
                Some((v, _)) if v.len() == 3 => Ok(DVec3::new(v[0], v[1], v[2])),
                Some((_, loc)) => Err(LoadError::invalid(loc, format!("parameter \"{n}\" needs 3 values"))),
            }
        };
        let (p0, p1) = (point("p0", DVec3::ZERO)?, point("p1", DVec3::ONE)?);
        Ok((self.ctm() * DMat4::from_translation(p0) * DMat4::from_scale(p1 - p0)).as_mat4())
    }

    /// The medium `MakeNamedMedium` gave `name`.
    pub(super) fn named_medium(&self, name: &str, loc: &Location) -> Result<Medium> {
        self.named_media.get(name).cloned().ok_or_else(|| {
            LoadError::invalid(loc, format!("no medium named \"{name}\" (MakeNamedMedium must come before its use)"))
        })
    }

    /// The media the `MediumInterface` of `st` puts around a shape given at `loc`: a boundary
    /// only where the two sides differ (pbrt's `IsMediumTransition`); elsewhere rays keep
    /// the medium they are in. A `subsurface` material's medium is the inside: nested in
    /// whatever medium surrounds the shape, or within the interface's outside one.
    pub(super) fn shape_media(&self, st: &GraphicsState, loc: &Location) -> Result<MediumBoundary> {
        let resolve = |n: &Option<String>| n.as_deref().map(|n| self.named_medium(n, loc)).transpose();
        Ok(match (&st.material.interior, st.inside == st.outside) {
            (None, true) => MediumBoundary::None,
            (Some(interior), true) => MediumBoundary::Interior(interior.clone()),
            (interior, false) => MediumBoundary::Interface {
                inside: interior.clone().map_or_else(|| resolve(&st.inside), |m| Ok(Some(m)))?,
                outside: resolve(&st.outside)?,
            },
        })
    }
}

/// Medium `name`'s float parameter `n` (`default` if not given), which must be finite.
fn finite(name: &Token, params: &Params, n: &str, default: f64) -> Result<f32> {
    let v = params.float(n, default)?;
    if !v.is_finite() {
        return Err(LoadError::invalid(&name.loc, format!("medium \"{}\": {n} {v} must be finite", name.text)));
    }
    Ok(v as f32)
}

/// Entries of the temperature table: from pbrt's cut-off of 100 K to the hottest voxel.
const TEMPERATURE_STEPS: usize = 1024;

/// The blackbody emission of `grid` (pbrt's `BlackbodySpectrum`, peak 1, times `lescale`) as
/// linear sRGB, tabulated from 100 K to `hottest`: the XYZ a pbrt `cie1931` sensor records
/// (the colour matching functions' integral over that of ȳ), then sRGB.
fn blackbody_table(
    grid: lightpath::medium::sparse::SparseGrid,
    offset: f32,
    scale: f32,
    lescale: f32,
    hottest: f32,
) -> Temperature {
    let y_integral = integrate_xyz(|_| 1.0, false)[1];
    let step = (hottest - 100.0) / (TEMPERATURE_STEPS - 1) as f32;
    let table = (0..TEMPERATURE_STEPS)
        .map(|i| {
            let t = 100.0 + step as f64 * i as f64;
            let xyz = integrate_xyz(normalized_blackbody(t), false).map(|c| c / y_integral);
            let [r, g, b] = xyz_to_srgb(xyz).map(|c| (c.max(0.0) * lescale as f64) as f32);
            Rgb::new(r, g, b)
        })
        .collect();
    Temperature { grid, offset, scale, table, first: 100.0, step }
}
