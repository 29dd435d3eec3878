//! pbrt-v4 materials (`Material`, `MakeNamedMaterial`) as lightpath BSDF descriptions, with
//! pbrt-v4's parameter names and defaults (`materials.cpp`). Every material is two-sided, as in
//! pbrt; spectra and textures are read by the `spectra` and `textures` modules.
//!
//! - `diffuse` (`reflectance` 0.5) → `diffuse`.
//! - `conductor`: `eta`, `k` (default pbrt's `metal-Cu-eta`/`metal-Cu-k`, Mitsuba's `Cu`), or
//!   instead `reflectance` (pbrt's artist-friendly form: η = 1 and k = 2√r / √(1 − r), r clamped to
//!   [0, 0.9999], which makes the normal-incidence Fresnel reflectance r); roughness as below →
//!   `conductor`, or `roughconductor` (GGX with pbrt's height-correlated masking).
//! - `dielectric`: `eta` (a float, or a spectrum at 550 nm with a warning that dispersion is
//!   ignored; 1.5), roughness as below → `dielectric` or `roughdielectric` (GGX); η = 1 is an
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
//! (`hair`, `measured`, `subsurface`) are refused.

use super::spectra::SpectrumType;
use super::textures::map_texture;
use super::{Loader, Params, Token, Values};
use crate::bitmap::Encoding;
use crate::error::{LoadError, Result};
use lightpath::bsdf::conductor_presets::conductor_preset;
use lightpath::bsdf::microfacet::{Masking, MicrofacetKind};
use lightpath::bsdf::{
    CoatedBase, CoatedDesc, ConductorDesc, DielectricDesc, RoughConductorDesc, RoughDielectricDesc, ThinDielectricDesc,
};
use lightpath::color::Rgb;
use lightpath::scene::{BsdfDesc, MaterialDesc};
use lightpath::texture::{BitmapTexture, FilterType, Scaled, Texture, UvTransform, WrapMode};
use std::path::Path;
use std::sync::Arc;

/// pbrt-v4 treats a microfacet interface with α below this as perfectly smooth.
const SMOOTH_ALPHA: f32 = 1e-3;

/// The material types read here.
const SUPPORTED: &str = "diffuse, conductor, dielectric, thindielectric, coateddiffuse, coatedconductor, \
     diffusetransmission, mix, interface";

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
    pub(super) fn material(&mut self, ty: &Token, params: &Params, dir: &Path) -> Result<BsdfDesc> {
        let _ = params.find("type");
        let bsdf = match ty.text.as_str() {
            "diffuse" => BsdfDesc::Diffuse { reflectance: self.reflectance(params, "reflectance", 0.5, dir)? },
            "conductor" => self.conductor(ty, params, dir)?,
            "dielectric" => {
                let eta = params.real_index("eta", dir, &mut self.warnings)?.unwrap_or(1.5);
                let (alpha_u, alpha_v) = self.alpha(params, "")?;
                if eta == 1.0 || smooth(&alpha_u, &alpha_v) {
                    BsdfDesc::Dielectric(DielectricDesc { int_ior: eta, ext_ior: 1.0, ..Default::default() })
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
                    })
                }
            }
            "thindielectric" => {
                let eta = params.real_index("eta", dir, &mut self.warnings)?.unwrap_or(1.5);
                BsdfDesc::ThinDielectric(ThinDielectricDesc { int_ior: eta, ext_ior: 1.0, ..Default::default() })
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
        Ok(bsdf)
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
        Ok(BsdfDesc::Coated(CoatedDesc {
            base,
            alpha_u,
            alpha_v,
            thickness: self.float_texture(params, "thickness", 0.01)?,
            eta: params.real_index(&format!("{prefix}eta"), dir, &mut self.warnings)?.unwrap_or(1.5),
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
            if m.is_perturbed() {
                return Err(LoadError::unsupported(
                    &p.loc,
                    format!("material \"{n}\" has a normal map, which mix does not support"),
                ));
            }
            bsdfs.push(MaterialDesc::two_sided(m));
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
