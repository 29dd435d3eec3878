//! pbrt-v4's participating media: `MakeNamedMedium` of type `homogeneous` (`sigma_a`,
//! `sigma_s`, unbounded spectra with pbrt's default of 1; `scale`; `g`, the Henyey–Greenstein
//! asymmetry), placed by `MediumInterface` on the shapes that follow it and, through the
//! outside medium current at `Camera`, around the camera. Grid media (`uniformgrid`,
//! `rgbgrid`, `cloud`, `nanovdb`), measured `preset`s and emission `Le` are not rendered.

use super::spectra::SpectrumType;
use super::{GraphicsState, Loader, Params, Token};
use crate::error::{LoadError, Location, Result};
use lightpath::color::Rgb;
use lightpath::medium::{Medium, MediumBoundary, Phase};
use std::path::Path;

impl Loader {
    /// A `MakeNamedMedium` named `name`.
    pub(super) fn medium(&mut self, name: &Token, params: &Params, dir: &Path) -> Result<Medium> {
        let ty = params.string("type")?.unwrap_or_default();
        match ty.as_str() {
            "homogeneous" => {}
            "uniformgrid" | "rgbgrid" | "cloud" | "nanovdb" => {
                return Err(LoadError::unsupported(
                    &name.loc,
                    format!("medium \"{}\" of type \"{ty}\": lightpath renders homogeneous media only", name.text),
                ))
            }
            other => {
                return Err(LoadError::invalid(
                    &name.loc,
                    format!("medium \"{}\": unknown type \"{other}\" (supported: homogeneous)", name.text),
                ))
            }
        }
        if let Some(preset) = params.string("preset")? {
            return Err(LoadError::unsupported(
                &params.find("preset").expect("given").loc,
                format!("medium preset \"{preset}\" (measured media): give sigma_a and sigma_s instead"),
            ));
        }
        let sigma = |l: &mut Loader, n: &str| -> Result<Rgb> {
            Ok(params.spectrum(n, SpectrumType::Unbounded, dir, &mut l.warnings)?.unwrap_or(Rgb::WHITE))
        };
        let (sigma_a, sigma_s) = (sigma(self, "sigma_a")?, sigma(self, "sigma_s")?);
        let scale = params.float("scale", 1.0)?;
        let g = params.float("g", 0.0)?;
        if !(scale.is_finite() && scale >= 0.0) {
            return Err(LoadError::invalid(&name.loc, format!("medium \"{}\": scale {scale} must be ≥ 0", name.text)));
        }
        if !(g > -1.0 && g < 1.0) {
            return Err(LoadError::invalid(&name.loc, format!("medium \"{}\": g {g} must lie in (−1, 1)", name.text)));
        }
        let le = params.spectrum("Le", SpectrumType::Illuminant, dir, &mut self.warnings)?;
        let _ = params.float("Lescale", 1.0)?;
        if le.is_some_and(|l| !l.is_black()) {
            self.warnings.push(format!(
                "{}: medium \"{}\": emission \"Le\" is not rendered (lightpath's media do not emit)",
                name.loc, name.text
            ));
        }
        let scale = scale as f32;
        Ok(Medium {
            sigma_a: sigma_a * scale,
            sigma_s: sigma_s * scale,
            phase: Phase::HenyeyGreenstein { g: g as f32 },
        })
    }

    /// The medium `MakeNamedMedium` gave `name`.
    pub(super) fn named_medium(&self, name: &str, loc: &Location) -> Result<Medium> {
        self.named_media.get(name).copied().ok_or_else(|| {
            LoadError::invalid(loc, format!("no medium named \"{name}\" (MakeNamedMedium must come before its use)"))
        })
    }

    /// The media the `MediumInterface` of `st` puts around a shape given at `loc`: a boundary
    /// only where the two sides differ (pbrt's `IsMediumTransition`); elsewhere rays keep
    /// the medium they are in.
    pub(super) fn shape_media(&self, st: &GraphicsState, loc: &Location) -> Result<MediumBoundary> {
        if st.inside == st.outside {
            return Ok(MediumBoundary::None);
        }
        let resolve = |n: &Option<String>| n.as_deref().map(|n| self.named_medium(n, loc)).transpose();
        Ok(MediumBoundary::Interface { inside: resolve(&st.inside)?, outside: resolve(&st.outside)? })
    }
}
