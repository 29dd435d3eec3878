//! pbrt-v4 materials (`Material`, `MakeNamedMaterial`) as lightpath BSDF descriptions, with
//! pbrt-v4's parameter names and defaults (`materials.cpp`). Every material acts on both sides, as
//! in pbrt (`MaterialDesc::either_side`: reflection models mirrored onto the back, dielectrics
//! telling the sides apart themselves); spectra and textures are read by the `spectra` and `textures` modules.
//!
//! - `diffuse` (`reflectance` 0.5) → `diffuse`.
//! - `conductor`: `eta`, `k` (default pbrt's `metal-Cu-eta`/`metal-Cu-k`, Mitsuba's `Cu`), or
//!   instead `reflectance` (pbrt's artist-friendly form: η = 1 and k = 2√r / √(1 − r), r clamped to
//!   [0, 0.9999], which makes the normal-incidence Fresnel reflectance r); roughness as below →
//!   `conductor`, or `roughconductor` (GGX with pbrt's height-correlated masking).
//! - `dielectric`: `eta` (a float, or a spectrum, which disperses light where it varies; 1.5),
//!   roughness as below → `dielectric` or `roughdielectric` (GGX); η = 1 is an
//!   index-matched, smooth interface whatever the roughness, as in pbrt; the rough one has
//!   pbrt's height-correlated masking.
//! - `thindielectric`: `eta` as for `dielectric` → `thindielectric`.
//! - `coateddiffuse` (`reflectance` 0.5, roughness as below, `thickness` 0.01, `eta` 1.5,
//!   `albedo` 0, `g` 0, `maxdepth` 10, `nsamples` 1) → lightpath's port of pbrt's stochastic
//!   layered BSDF (`coated`, which documents its one deviation from pbrt).
//! - `coatedconductor`: the same layers over a metal, with pbrt's parameter names: the coat's
//!   `interface.eta` (1.5) and `interface.roughness` (or `interface.uroughness`/`…vroughness`,
//!   0), the metal's `conductor.eta` and `conductor.k` (copper) or `reflectance` (as for
//!   `conductor`), and `conductor.roughness` (or `conductor.uroughness`/`…vroughness`, 0);
//!   `thickness`, `albedo`, `g`, `maxdepth`, `nsamples` and `remaproughness` as for
//!   `coateddiffuse`. The metal's index is divided by the coat's, as in pbrt.
//! - `diffusetransmission` (`reflectance` 0.25, `transmittance` 0.25, `scale` 1 multiplying both).
//! - `mix` (`materials`: two named materials, defined earlier in the file; `amount` 0.5, a float
//!   or float texture) → `blendbsdf` with weight `amount`. pbrt picks one of the two per shading
//!   point at random with probability `amount`; the blend is that choice's expectation, and it
//!   samples the same way (see `bsdf::mix`). Amounts outside [0, 1] pick one material in pbrt
//!   and are clamped here.
//! - `subsurface`: a dielectric boundary (`eta` 1.33, a float; roughness as below) around a
//!   homogeneous medium of Henyey–Greenstein asymmetry `g` (0), through which the volumetric
//!   path tracer walks: light transport inside the object exact, where pbrt-v4 approximates
//!   it with a photon-beam-diffusion BSSRDF over a locally flat surface (the two agree on
//!   thick, flat regions and differ at thin parts and edges). The medium's coefficients are
//!   `sigma_a` and `sigma_s` times `scale` (1); or, with `reflectance` instead, those that give
//!   a semi-infinite slab that diffuse reflectance with mean free path `mfp` (1) × `scale`
//!   (see `coefficients_from_reflectance`); or pbrt's skin-like default (σ_a = (0.0011,
//!   0.0024, 0.014), σ_s = (2.55, 3.21, 3.77) per unit). Textured coefficients and measured
//!   media by `name` are refused. The medium nests in the one around the shape, or sits inside
//!   a `MediumInterface`'s outside medium; `Integrator "path"` drops it with the other media,
//!   with the warning that says so, leaving a clear dielectric.
//! - `hair` (Chiang et al. 2016, lightpath's `bsdf::hair`, for curves): the absorption from
//!   `sigma_a` (per unit fibre radius), else `reflectance` (or pbrt-v3's `color`) inverted for
//!   `beta_n`, else the concentrations `eumelanin` and `pheomelanin` (0 where one of them is
//!   given), else eumelanin 1.3; what the first of those given overrides is ignored with
//!   pbrt's warning. `eta` 1.55, `beta_m` and `beta_n` 0.3 (at least 0.01, as pbrt clamps),
//!   `alpha` 2 (degrees), all float textures.
//! - `interface` (and the empty or `none` material): pbrt's boundary between media, which rays
//!   pass through: a `mask` of opacity 0, which the volumetric path tracer every pbrt file
//!   renders with passes without a bounce, shadow rays included (as pbrt's `volpath` does).
//!
//! Roughness: `uroughness` and `vroughness`, each defaulting to `roughness` (0), floats or float
//! textures; with `remaproughness` (true) GGX α = √roughness (pbrt-v4's `RoughnessToAlpha`),
//! applied texel by texel to image textures. A constant α below 10⁻³ is a smooth interface
//! (pbrt's `EffectivelySmooth`); a textured one is always rough here (α ≥ 10⁻⁴).
//!
//! Any material: `normalmap` (an image file, read linearly, `n = normalize(2·rgb − 1)` in the
//! frame of ∂p/∂u and the shading normal, as pbrt builds it) → lightpath's `normalmap` wrapper,
//! which applies Mitsuba's side rules and terminator shadowing besides (not in `mix` or on
//! `interface`). `displacement` is pbrt's bump mapping, on the `bumpmap` BSDF (with its
//! Mitsuba-style softening of the shadow terminator, which pbrt does not apply: they differ
//! where bumps are steep); under a `normalmap` it is ignored, as pbrt does. Other types
//! (`measured`) are refused.

use super::spectra::SpectrumType;
use super::textures::map_texture;
use super::{Loader, Params, Token, Values};
use crate::bitmap::Encoding;
use crate::error::{LoadError, Result};
use lightpath::bsdf::conductor_presets::conductor_preset;
use lightpath::bsdf::microfacet::{Masking, MicrofacetKind};
use lightpath::bsdf::{
    CoatedBase, CoatedDesc, ConductorDesc, DielectricDesc, HairAbsorption, HairDesc, HairFibre, RoughConductorDesc,
    RoughDielectricDesc, ThinDielectricDesc,
};
use lightpath::color::Rgb;
use lightpath::medium::{Medium, Phase};
use lightpath::scene::{BsdfDesc, MaterialDesc};
use lightpath::spectrum::Dispersion;
use lightpath::texture::{BitmapTexture, FilterType, Scaled, Texture, UvTransform, WrapMode};
use std::path::Path;
use std::sync::Arc;

/// pbrt-v4 treats a microfacet interface with α below this as perfectly smooth.
const SMOOTH_ALPHA: f32 = 1e-3;

/// The material types read here.
const SUPPORTED: &str = "diffuse, conductor, dielectric, thindielectric, coateddiffuse, coatedconductor, \
     diffusetransmission, measured, subsurface, hair, mix, interface";

/// A pbrt material: the BSDF of its surface and, for `subsurface`, the medium it encloses.
#[derive(Clone, Debug)]
pub(super) struct PbrtMaterial {
    pub bsdf: BsdfDesc,
    pub interior: Option<Medium>,
}

impl PbrtMaterial {
    /// A material that is a surface only.
    pub fn surface(bsdf: BsdfDesc) -> PbrtMaterial {
        PbrtMaterial { bsdf, interior: None }
    }
}

/// Total diffuse reflectance of a semi-infinite medium of reduced albedo `albedo` under a
/// boundary whose diffuse Fresnel reflectance is `f_dr`: the classical dipole's closed form
/// (Jensen et al. 2001, "A Practical Model for Subsurface Light Transport", eq. in §4;
/// A = (1 + F_dr)/(1 − F_dr)).
fn dipole_reflectance(albedo: f64, f_dr: f64) -> f64 {
    let a = (1.0 + f_dr) / (1.0 - f_dr);
    let s = (3.0 * (1.0 - albedo)).sqrt();
    0.5 * albedo * (1.0 + (-4.0 / 3.0 * a * s).exp()) * (-s).exp()
}

/// Diffuse Fresnel reflectance of a boundary of relative index `eta`: Egan and Hilgeman's fit,
/// F_dr = −1.440/η² + 0.710/η + 0.668 + 0.0636η.
fn diffuse_fresnel(eta: f64) -> f64 {
    -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta
}

/// Absorption and scattering coefficients that give a semi-infinite medium under a boundary
/// of index `eta` the diffuse reflectance `r` with mean free path `mfp` (1/σ_t), per channel,
/// for pbrt's `reflectance` form of `subsurface`. pbrt inverts its photon-beam-diffusion
/// table; this inverts the dipole's closed form instead ([`dipole_reflectance`], increasing
/// in the albedo from 0 at 0 to 1 at 1, so bisection finds it), with the diffuse Fresnel
/// reflectance of [`diffuse_fresnel`], and
/// takes the reduced albedo α′ = σ_s(1 − g)/(σ_s(1 − g) + σ_a) back to the single-scattering
/// one, α = α′/(1 − g + gα′). Both inversions approximate the slab's reflectance (how far
/// apart they are is not measured here); the walk through the medium is then exact.
fn coefficients_from_reflectance(r: Rgb, mfp: Rgb, eta: f32, g: f32) -> (Rgb, Rgb) {
    let f_dr = diffuse_fresnel(f64::from(eta));
    let g = f64::from(g);
    let channel = |r: f32, mfp: f32| -> (f32, f32) {
        let r = f64::from(r).clamp(0.0, 1.0);
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if dipole_reflectance(mid, f_dr) < r {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let reduced = 0.5 * (lo + hi);
        let albedo = reduced / (1.0 - g + g * reduced);
        let sigma_t = 1.0 / f64::from(mfp);
        (((1.0 - albedo) * sigma_t) as f32, (albedo * sigma_t) as f32)
    };
    let [(ar, sr), (ag, sg), (ab, sb)] = [channel(r.r, mfp.r), channel(r.g, mfp.g), channel(r.b, mfp.b)];
    (Rgb::new(ar, ag, ab), Rgb::new(sr, sg, sb))
}

/// True for a constant texture whose largest value is below pbrt's smoothness threshold.
fn smooth(u: &Texture, v: &Texture) -> bool {
    let small = |t: &Texture| t.constant().is_some_and(|c| c.max_component() < SMOOTH_ALPHA);
    small(u) && small(v)
}

/// pbrt's `interface`: lightpath's pass-through surface.
fn pass_through() -> BsdfDesc {
    BsdfDesc::Mask {
        opacity: Texture::value(0.0),
        material: Box::new(MaterialDesc::one_sided(BsdfDesc::Diffuse { reflectance: Texture::value(0.0) })),
    }
}

impl Loader {
    /// The BSDF of a material of type `ty` (the `Material` argument or `MakeNamedMaterial`'s
    /// `"string type"`); relative file names resolve in `dir`.
    pub(super) fn material(&mut self, ty: &Token, params: &Params, dir: &Path) -> Result<PbrtMaterial> {
        let _ = params.find("type");
        let mut interior = None;
        let bsdf = match ty.text.as_str() {
            "diffuse" => BsdfDesc::Diffuse { reflectance: self.reflectance(params, "reflectance", 0.5, dir)? },
            "conductor" => self.conductor(ty, params, dir)?,
            "dielectric" => {
                let (eta, dispersion) = params.dispersive_index("eta", dir, &mut self.warnings)?.unwrap_or((1.5, None));
                self.dielectric(params, eta, dispersion)?
            }
            "thindielectric" => {
                let (eta, dispersion) = params.dispersive_index("eta", dir, &mut self.warnings)?.unwrap_or((1.5, None));
                BsdfDesc::ThinDielectric(ThinDielectricDesc {
                    int_ior: eta,
                    ext_ior: 1.0,
                    dispersion,
                    ..Default::default()
                })
            }
            "coateddiffuse" => {
                let base = CoatedBase::Diffuse { reflectance: self.reflectance(params, "reflectance", 0.5, dir)? };
                self.coated(ty, params, dir, base, "")?
            }
            "coatedconductor" => {
                let (eta, k) = self.metal_index(ty, params, dir, "conductor.")?;
                let (alpha_u, alpha_v) = self.alpha(params, "conductor.")?;
                self.coated(ty, params, dir, CoatedBase::Conductor { eta, k, alpha_u, alpha_v }, "interface.")?
            }
            "diffusetransmission" => {
                let scale = params.float("scale", 1.0)? as f32;
                let scaled = |t: Texture| {
                    let s = Texture::Scaled(Arc::new(Scaled { tex: t, scale: Texture::value(scale) }));
                    s.constant().map_or(s, Texture::Constant)
                };
                BsdfDesc::DiffuseTransmission {
                    reflectance: scaled(self.reflectance(params, "reflectance", 0.25, dir)?),
                    transmittance: scaled(self.reflectance(params, "transmittance", 0.25, dir)?),
                }
            }
            "mix" => self.mix(ty, params)?,
            "hair" => self.hair(ty, params, dir)?,
            "measured" => {
                let Some(name) = params.string("filename")? else {
                    return Err(LoadError::invalid(&ty.loc, "measured: needs \"string filename\""));
                };
                let path = dir.join(&name);
                let data = match self.measured.get(&path) {
                    Some(d) => d.clone(),
                    None => {
                        let loc = &params.find("filename").expect("read above").loc;
                        let d = Arc::new(crate::measured::load_measured(&path, loc)?);
                        self.measured.insert(path, d.clone());
                        d
                    }
                };
                BsdfDesc::Measured(data)
            }
            "subsurface" => {
                let (boundary, medium) = self.subsurface(ty, params, dir)?;
                interior = Some(medium);
                boundary
            }
            // A boundary between media that does not scatter light itself.
            "interface" | "none" | "" => pass_through(),
            other => {
                return Err(LoadError::unsupported(&ty.loc, format!("material \"{other}\" (supported: {SUPPORTED})")))
            }
        };
        let bsdf = match self.float_texture_or_none(params, "displacement")? {
            // pbrt-v4 applies the normal map where a material has both.
            Some(_) if params.find("normalmap").is_some() => {
                self.warnings.push(format!(
                    "{}: material \"{}\": \"displacement\" is ignored under its \"normalmap\", as in pbrt",
                    ty.loc, ty.text
                ));
                bsdf
            }
            // pbrt's BumpMap: the shading normal of the surface displaced along its normal by
            // the texture, ∂p′/∂u = ∂p/∂u + (∂d/∂u)·n and likewise for v (the term d·∂n/∂u,
            // which only curved shading normals have, is left out, as in Mitsuba's bumpmap).
            Some(d) if d.constant().is_none() && bsdf != pass_through() => match bsdf {
                BsdfDesc::Blend { .. } | BsdfDesc::Mask { .. } => {
                    return Err(LoadError::unsupported(
                        &ty.loc,
                        format!("\"displacement\" on material \"{}\"", ty.text),
                    ))
                }
                bsdf => BsdfDesc::BumpMap { texture: d, scale: 1.0, bsdf: Box::new(bsdf) },
            },
            _ => bsdf,
        };
        let bsdf = self.normal_map(ty, params, bsdf, dir)?;
        params.unused("material", &mut self.warnings);
        Ok(PbrtMaterial { bsdf, interior })
    }

    /// A dielectric interface of index `eta` (by wavelength: `dispersion`) with the roughness
    /// parameters of `params`: smooth where the roughness is below pbrt's threshold or the
    /// index is 1 (index-matched) at every wavelength.
    fn dielectric(&mut self, params: &Params, eta: f32, dispersion: Option<Arc<Dispersion>>) -> Result<BsdfDesc> {
        let (alpha_u, alpha_v) = self.alpha(params, "")?;
        Ok(if (eta == 1.0 && dispersion.is_none()) || smooth(&alpha_u, &alpha_v) {
            BsdfDesc::Dielectric(DielectricDesc { int_ior: eta, ext_ior: 1.0, dispersion, ..Default::default() })
        } else {
            BsdfDesc::RoughDielectric(RoughDielectricDesc {
                distribution: MicrofacetKind::Ggx,
                alpha_u,
                alpha_v,
                int_ior: eta,
                ext_ior: 1.0,
                specular_reflectance: Texture::value(1.0),
                specular_transmittance: Texture::value(1.0),
                masking: Masking::HeightCorrelated,
                dispersion,
            })
        })
    }

    /// `subsurface`: its dielectric boundary (`eta` 1.33, roughness as for `dielectric`) and
    /// the homogeneous medium it encloses, which the volumetric path tracer walks through
    /// (see the module docs for how the medium's coefficients are found).
    fn subsurface(&mut self, ty: &Token, params: &Params, dir: &Path) -> Result<(BsdfDesc, Medium)> {
        let g = params.float("g", 0.0)?;
        let scale = params.float("scale", 1.0)?;
        let eta = params.float("eta", 1.33)?;
        if !(scale.is_finite() && scale >= 0.0) {
            return Err(LoadError::invalid(&ty.loc, format!("subsurface: \"scale\" {scale} must be ≥ 0")));
        }
        if !(eta.is_finite() && eta > 0.0) {
            return Err(LoadError::invalid(&ty.loc, format!("subsurface: \"eta\" {eta} must be positive")));
        }
        if !(g > -1.0 && g < 1.0) {
            return Err(LoadError::invalid(&ty.loc, format!("subsurface: \"g\" {g} must lie in (−1, 1)")));
        }
        // The coefficients are the medium's, the same at every point inside: a texture, which
        // pbrt evaluates where the path enters, has no value there.
        let constant = |l: &mut Loader, name: &str, st: SpectrumType| -> Result<Option<Rgb>> {
            if let Some(p) = params.find(name).filter(|p| p.ty == "texture") {
                return Err(LoadError::unsupported(
                    &p.loc,
                    format!("subsurface \"{name}\" as a texture: the medium inside has one value everywhere"),
                ));
            }
            params.spectrum(name, st, dir, &mut l.warnings)
        };
        let (sigma_a, sigma_s) = if let Some(name) = params.string("name")? {
            return Err(LoadError::unsupported(
                &params.find("name").expect("given").loc,
                format!("subsurface \"name\" \"{name}\" (measured media): give sigma_a and sigma_s instead"),
            ));
        } else {
            let sigma_a = constant(self, "sigma_a", SpectrumType::Unbounded)?;
            let sigma_s = constant(self, "sigma_s", SpectrumType::Unbounded)?;
            match (sigma_a, sigma_s) {
                (Some(a), Some(s)) => (a * scale as f32, s * scale as f32),
                (Some(_), None) | (None, Some(_)) => {
                    return Err(LoadError::invalid(
                        &ty.loc,
                        "subsurface: give both \"sigma_a\" and \"sigma_s\", or neither",
                    ))
                }
                (None, None) => match constant(self, "reflectance", SpectrumType::Albedo)? {
                    Some(r) => {
                        let mfp = constant(self, "mfp", SpectrumType::Unbounded)?.unwrap_or(Rgb::WHITE) * scale as f32;
                        coefficients_from_reflectance(r, mfp, eta as f32, g as f32)
                    }
                    // pbrt's default, in its units (per mm): skin-like, after Jensen et al. 2001.
                    None => (Rgb::new(0.0011, 0.0024, 0.014) * scale as f32, Rgb::new(2.55, 3.21, 3.77) * scale as f32),
                },
            }
        };
        let valid = |c: Rgb| c.is_finite() && c.r >= 0.0 && c.g >= 0.0 && c.b >= 0.0;
        if !(valid(sigma_a) && valid(sigma_s)) {
            return Err(LoadError::invalid(
                &ty.loc,
                format!("subsurface: sigma_a {sigma_a:?} and sigma_s {sigma_s:?} must be finite and ≥ 0"),
            ));
        }
        let medium = Medium::homogeneous(sigma_a, sigma_s, Phase::HenyeyGreenstein { g: g as f32 });
        Ok((self.dielectric(params, eta as f32, None)?, medium))
    }

    /// `hair`: see the module docs for which absorption parameter wins.
    fn hair(&mut self, ty: &Token, params: &Params, dir: &Path) -> Result<BsdfDesc> {
        let sigma_a = self.spectrum_texture(params, "sigma_a", SpectrumType::Unbounded, dir)?;
        let reflectance = match self.spectrum_texture(params, "reflectance", SpectrumType::Albedo, dir)? {
            Some(r) => Some(r),
            None => self.spectrum_texture(params, "color", SpectrumType::Albedo, dir)?,
        };
        let eumelanin = self.float_texture_or_none(params, "eumelanin")?;
        let pheomelanin = self.float_texture_or_none(params, "pheomelanin")?;
        let ignore = |l: &mut Loader, given: bool, what: &str, since: &str| {
            if given {
                l.warnings.push(format!(
                    "{}: hair: ignoring \"{what}\" since \"{since}\" was provided, as pbrt does",
                    ty.loc
                ));
            }
        };
        let absorption = if let Some(sigma_a) = sigma_a {
            ignore(self, reflectance.is_some(), "reflectance", "sigma_a");
            ignore(self, eumelanin.is_some(), "eumelanin", "sigma_a");
            ignore(self, pheomelanin.is_some(), "pheomelanin", "sigma_a");
            HairAbsorption::Coefficient(sigma_a)
        } else if let Some(r) = reflectance {
            ignore(self, eumelanin.is_some(), "eumelanin", "reflectance");
            ignore(self, pheomelanin.is_some(), "pheomelanin", "reflectance");
            HairAbsorption::Reflectance(r)
        } else if eumelanin.is_some() || pheomelanin.is_some() {
            HairAbsorption::Melanin {
                eumelanin: eumelanin.unwrap_or(Texture::value(0.0)),
                pheomelanin: pheomelanin.unwrap_or(Texture::value(0.0)),
            }
        } else {
            // pbrt's default: brown hair.
            HairAbsorption::Melanin { eumelanin: Texture::value(1.3), pheomelanin: Texture::value(0.0) }
        };
        Ok(BsdfDesc::Hair(HairDesc {
            fibre: HairFibre::Tangent,
            absorption,
            eta: self.float_texture(params, "eta", 1.55)?,
            beta_m: self.float_texture(params, "beta_m", 0.3)?,
            beta_n: self.float_texture(params, "beta_n", 0.3)?,
            alpha: self.float_texture(params, "alpha", 2.0)?,
        }))
    }

    /// A reflectance parameter (a spectrum texture used as an albedo), or the grey `default`.
    fn reflectance(&mut self, params: &Params, name: &str, default: f32, dir: &Path) -> Result<Texture> {
        Ok(self.spectrum_texture(params, name, SpectrumType::Albedo, dir)?.unwrap_or(Texture::value(default)))
    }

    /// A coat over `base` (pbrt's layered materials), with the coat's roughness and index
    /// named with `prefix` (`interface.` for `coatedconductor`) and the medium's parameters.
    fn coated(&mut self, ty: &Token, params: &Params, dir: &Path, base: CoatedBase, prefix: &str) -> Result<BsdfDesc> {
        let count = |name: &str, default: f64| -> Result<u32> {
            let v = params.float(name, default)?;
            if !(1.0..=1e6).contains(&v) || v.fract() != 0.0 {
                let loc = params.find(name).map_or(ty.loc.clone(), |p| p.loc.clone());
                return Err(LoadError::invalid(&loc, format!("\"{name}\" must be a whole number ≥ 1, found {v}")));
            }
            Ok(v as u32)
        };
        let (alpha_u, alpha_v) = self.alpha(params, prefix)?;
        let (eta, dispersion) =
            params.dispersive_index(&format!("{prefix}eta"), dir, &mut self.warnings)?.unwrap_or((1.5, None));
        Ok(BsdfDesc::Coated(CoatedDesc {
            base,
            alpha_u,
            alpha_v,
            thickness: self.float_texture(params, "thickness", 0.01)?,
            eta,
            dispersion,
            albedo: self.reflectance(params, "albedo", 0.0, dir)?,
            g: self.float_texture(params, "g", 0.0)?,
            max_depth: count("maxdepth", 10.0)?,
            samples: count("nsamples", 1.0)?,
        }))
    }

    /// GGX (αu, αv) from pbrt's roughness parameters, their names prefixed by `prefix` (see
    /// the module docs).
    fn alpha(&mut self, params: &Params, prefix: &str) -> Result<(Texture, Texture)> {
        let name = |n: &str| format!("{prefix}{n}");
        let (u, v) = (
            self.float_texture_or_none(params, &name("uroughness"))?,
            self.float_texture_or_none(params, &name("vroughness"))?,
        );
        let (u, v) = match (u, v) {
            (Some(u), Some(v)) => (u, v),
            (u, v) => {
                let r = self.float_texture(params, &name("roughness"), 0.0)?;
                (u.unwrap_or_else(|| r.clone()), v.unwrap_or(r))
            }
        };
        if !params.bool("remaproughness", true)? {
            return Ok((u, v));
        }
        let remap = |t: Texture| {
            map_texture(&t, &|r| r.max(0.0).sqrt()).ok_or_else(|| {
                let loc = ["uroughness", "vroughness", "roughness"]
                    .iter()
                    .find_map(|n| params.list.iter().find(|p| p.name == name(n) && p.ty == "texture"))
                    .map(|p| p.loc.clone())
                    .expect("only textures can fail");
                LoadError::unsupported(
                    &loc,
                    "a remapped roughness texture must be an image, a checkerboard or a constant (or set remaproughness false)",
                )
            })
        };
        Ok((remap(u)?, remap(v)?))
    }

    fn conductor(&mut self, ty: &Token, params: &Params, dir: &Path) -> Result<BsdfDesc> {
        let (eta, k) = self.metal_index(ty, params, dir, "")?;
        let (alpha_u, alpha_v) = self.alpha(params, "")?;
        Ok(if smooth(&alpha_u, &alpha_v) {
            BsdfDesc::Conductor(ConductorDesc { eta, k, specular_reflectance: Texture::value(1.0) })
        } else {
            BsdfDesc::RoughConductor(RoughConductorDesc {
                distribution: MicrofacetKind::Ggx,
                alpha_u,
                alpha_v,
                eta,
                k,
                specular_reflectance: Texture::value(1.0),
                masking: Masking::HeightCorrelated,
            })
        })
    }

    /// A metal's complex index (η, k): `{prefix}eta` and `{prefix}k` (default copper), or
    /// instead `reflectance` (see the module docs).
    fn metal_index(&mut self, ty: &Token, params: &Params, dir: &Path, prefix: &str) -> Result<(Texture, Texture)> {
        let (eta_name, k_name) = (format!("{prefix}eta"), format!("{prefix}k"));
        let eta = self.spectrum_texture(params, &eta_name, SpectrumType::Unbounded, dir)?;
        let k = self.spectrum_texture(params, &k_name, SpectrumType::Unbounded, dir)?;
        let reflectance = self.spectrum_texture(params, "reflectance", SpectrumType::Albedo, dir)?;
        Ok(match reflectance {
            Some(_) if eta.is_some() || k.is_some() => {
                return Err(LoadError::invalid(
                    &ty.loc,
                    format!("{}: give either \"reflectance\" or \"{eta_name}\" and \"{k_name}\", not both", ty.text),
                ))
            }
            Some(r) => {
                let k = map_texture(&r, &|r| {
                    let r = r.clamp(0.0, 0.9999);
                    2.0 * r.sqrt() / (1.0 - r).sqrt()
                })
                .ok_or_else(|| {
                    LoadError::unsupported(
                        &ty.loc,
                        format!("{} \"reflectance\" must be an image, a checkerboard or a constant", ty.text),
                    )
                })?;
                (Texture::value(1.0), k)
            }
            None => {
                let (cu_eta, cu_k) = conductor_preset("Cu").expect("Mitsuba's table has copper");
                (eta.unwrap_or(Texture::Constant(Rgb::from(cu_eta))), k.unwrap_or(Texture::Constant(Rgb::from(cu_k))))
            }
        })
    }

    fn mix(&mut self, ty: &Token, params: &Params) -> Result<BsdfDesc> {
        let Some(p) = params.find("materials") else {
            return Err(LoadError::invalid(&ty.loc, "mix needs \"string materials\" naming two materials"));
        };
        let names = match &p.values {
            Values::Strings(n) if n.len() == 2 => n.clone(),
            _ => return Err(LoadError::invalid(&p.loc, "\"materials\" must name two materials")),
        };
        let mut bsdfs = Vec::new();
        for n in &names {
            let m = self.named_materials.get(n).cloned().ok_or_else(|| {
                LoadError::invalid(&p.loc, format!("no material named \"{n}\" (mix takes materials defined before it)"))
            })?;
            // A shading point's choice cannot pick what medium the surface encloses.
            if m.interior.is_some() {
                return Err(LoadError::unsupported(
                    &p.loc,
                    format!("material \"{n}\" is a subsurface material, which mix does not support"),
                ));
            }
            let m = m.bsdf;
            if m.is_perturbed() {
                return Err(LoadError::unsupported(
                    &p.loc,
                    format!("material \"{n}\" has a normal map, which mix does not support"),
                ));
            }
            bsdfs.push(MaterialDesc::either_side(m));
        }
        let amount = self.float_texture(params, "amount", 0.5)?;
        let weight = if amount.min_value() >= 0.0 && amount.max_value() <= 1.0 {
            amount
        } else {
            map_texture(&amount, &|a| a.clamp(0.0, 1.0)).ok_or_else(|| {
                LoadError::unsupported(
                    &ty.loc,
                    "a mix \"amount\" texture beyond [0, 1] must be an image, a checkerboard or a constant",
                )
            })?
        };
        let [a, b]: [MaterialDesc; 2] = bsdfs.try_into().expect("two materials");
        Ok(BsdfDesc::Blend { weight, bsdfs: Box::new([a, b]) })
    }

    /// `bsdf` under pbrt's `normalmap`, if the material names one.
    fn normal_map(&mut self, ty: &Token, params: &Params, bsdf: BsdfDesc, dir: &Path) -> Result<BsdfDesc> {
        let Some(p) = params.find("normalmap") else { return Ok(bsdf) };
        let Values::Strings(names) = &p.values else {
            return Err(LoadError::invalid(&p.loc, "\"normalmap\" must be a string (an image file)"));
        };
        if matches!(bsdf, BsdfDesc::Blend { .. } | BsdfDesc::Mask { .. }) {
            return Err(LoadError::unsupported(&p.loc, format!("a normal map on material \"{}\"", ty.text)));
        }
        let path = dir.join(&names[0]);
        let img = crate::bitmap::load_encoded(&path, Encoding::Linear, &p.loc)?;
        if img.channels != 3 {
            return Err(LoadError::invalid(&p.loc, format!("normal map \"{}\" must be an RGB image", path.display())));
        }
        let map = BitmapTexture::new(
            img.width,
            img.height,
            3,
            img.data,
            FilterType::Bilinear,
            WrapMode::Repeat,
            UvTransform::IDENTITY,
        )
        .map_err(|e| LoadError::invalid(&p.loc, format!("normal map \"{}\": {e}", path.display())))?;
        Ok(BsdfDesc::NormalMap { normalmap: Texture::Bitmap(Arc::new(map)), bsdf: Box::new(bsdf) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coefficients found for a reflectance give it back through the dipole's closed form
    /// (the reduced albedo recomputed from them), keep σ_t = 1/mfp, and the closed form runs
    /// from 0 to 1 over the albedo, so every reflectance in [0, 1] is reached.
    #[test]
    fn reflectance_inversion_round_trips() {
        assert_eq!(dipole_reflectance(0.0, 0.4), 0.0);
        assert!((dipole_reflectance(1.0, 0.4) - 1.0).abs() < 1e-12);
        for (eta, g) in [(1.0f32, 0.0f32), (1.33, 0.0), (1.5, 0.6), (1.33, -0.3)] {
            let f_dr = diffuse_fresnel(f64::from(eta));
            let r = Rgb::new(0.05, 0.4, 0.9);
            let mfp = Rgb::new(0.5, 1.0, 3.0);
            let (sa, ss) = coefficients_from_reflectance(r, mfp, eta, g);
            for (c, (a, s)) in [(sa.r, ss.r), (sa.g, ss.g), (sa.b, ss.b)].into_iter().enumerate() {
                let (a, s) = (f64::from(a), f64::from(s));
                let want = [r.r, r.g, r.b][c] as f64;
                assert!(((a + s) * f64::from([mfp.r, mfp.g, mfp.b][c]) - 1.0).abs() < 1e-6);
                let reduced = s * (1.0 - f64::from(g)) / (s * (1.0 - f64::from(g)) + a);
                let got = dipole_reflectance(reduced, f_dr);
                assert!((got - want).abs() < 1e-5, "η {eta} g {g} channel {c}: {got} for {want}");
            }
        }
    }
}
