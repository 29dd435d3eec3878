//! pbrt-v4 `Texture "name" "float"|"spectrum" "class" …` directives and the texture-valued
//! parameters of materials (`"texture reflectance" "name"`), mapped onto lightpath's
//! [`Texture`].
//!
//! Float and spectrum textures live in separate namespaces, as in pbrt; a name is defined once.
//! Classes read:
//!
//! - `constant` (`value`);
//! - `scale` (`tex` × the float texture `scale`) and `mix` (`(1 − amount)·tex1 + amount·tex2`,
//!   `amount` a float texture), folded to a constant when their inputs are;
//! - `directionmix` (`a·tex1 + (1 − a)·tex2`, a = |n·dir| with n the geometric normal and
//!   `dir` (default +y) in the coordinate system of the `Texture` directive);
//! - `bilerp` (the values `v00`, `v10`, `v01`, `v11` at the corners of the (s, t) square,
//!   interpolated bilinearly; defaults 0, 0, 1, 1);
//! - `checkerboard`, 2D (`tex1` where ⌊s⌋ + ⌊t⌋ is even, else `tex2`), on Mitsuba's
//!   checkerboard with the coordinates halved (its 2×2 squares per unit cell become pbrt's unit
//!   squares; its scalar lookups show the other square, so float checkerboards swap the two);
//! - `imagemap` (`filename`: PNG, JPEG, TGA, HDR, EXR, PFM; `encoding` `sRGB`, `linear` or
//!   `gamma γ`, defaulting like pbrt to sRGB for PNG files and linear otherwise, and applied to
//!   integer images only; `scale`, `invert` (`max(0, 1 − scale·v)`, baked into the texels);
//!   `wrap` `repeat`, `black` or `clamp`; `filter` `point` or `bilinear`: lightpath has no ray
//!   differentials, so `trilinear` and `ewa` are bilinear lookups at full resolution, which is
//!   what pbrt's filters do for a zero footprint, with a warning). A float image texture reads
//!   pbrt's channel: the alpha channel of an RGBA image whose alpha is not all 1, else the
//!   average of R, G and B for bilinear lookups and the first channel for point lookups.
//!
//! Every 2D class takes pbrt's `uv` mapping (`uscale`, `vscale`, `udelta`, `vdelta`:
//! `(s, t) = (su·u + du, sv·v + dv)`); pbrt looks images up at `(s, 1 − t)`. lightpath stores
//! pbrt meshes' texture coordinates as `(u, 1 − v)` (Mitsuba's image orientation), and the
//! mappings below are written in those coordinates. The `spherical`, `cylindrical` and
//! `planar` mappings (`v1`, `v2`, `udelta`, `vdelta`) map the surface point, in the coordinate
//! system of the `Texture` directive, to (s, t) instead (`texture::Mapped`). A 3D
//! checkerboard (`dimension` 3) alternates over the unit cubes of that coordinate system.
//! `dots` (a 2D class, `inside` and `outside`) and the solid noise classes `fbm`, `wrinkled`,
//! `windy` (float textures; `octaves`, `roughness`) and `marble` (a spectrum texture; also
//! `scale`, `variation`) are pbrt's (`texture::Procedural`, with pbrt's Perlin noise), the
//! solids evaluated at the point in the directive's coordinate system with every octave
//! (pbrt drops the octaves finer than the ray differentials' footprint). `ptex` is refused
//! with its location.
//!
//! Spectrum values inside textures are converted as unbounded spectra; a material that uses a
//! texture as a reflectance clamps it to [0, 1] (pbrt clamps albedo textures when evaluating
//! them), baked into an image's texels, with a warning.

use super::spectra::SpectrumType;
use super::{Loader, Params, Token, Values};
use crate::bitmap::Encoding;
use crate::error::{LoadError, Location, Result};
use glam::DVec3;
use lightpath::color::Rgb;
use lightpath::texture::{
    Bilerp, BitmapTexture, Checkerboard, DirectionMix, FilterType, Mapped, Mixed, Octaves, PointMapping, Procedural,
    Scaled, Solid, Texture, UvTransform, WrapMode,
};
use std::path::Path;
use std::sync::Arc;

/// A pbrt texture's namespace.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum TexType {
    /// `float` textures (scalar lookups).
    Float,
    /// `spectrum` textures (colour lookups).
    Spectrum,
}

/// pbrt's `uv` mapping `(s, t) = (su·u + du, sv·v + dv)`.
struct UvMapping {
    su: f32,
    sv: f32,
    du: f32,
    dv: f32,
}

impl UvMapping {
    /// The `uv` mapping's parameters; the identity for the other mappings, whose textures
    /// [`Loader::point_mapping`] wraps.
    fn read(params: &Params, class: &Token) -> Result<UvMapping> {
        match params.string("mapping")?.as_deref() {
            None | Some("uv") => {}
            Some("spherical" | "cylindrical" | "planar") => {
                return Ok(UvMapping { su: 1.0, sv: 1.0, du: 0.0, dv: 0.0 })
            }
            Some(m) => {
                return Err(LoadError::unsupported(
                    &class.loc,
                    format!("texture mapping \"{m}\" (supported: uv, spherical, cylindrical, planar)"),
                ))
            }
        }
        let f = |name: &str, default: f64| params.float(name, default).map(|v| v as f32);
        Ok(UvMapping { su: f("uscale", 1.0)?, sv: f("vscale", 1.0)?, du: f("udelta", 0.0)?, dv: f("vdelta", 0.0)? })
    }
    /// Image lookups at pbrt's `(s, 1 − t)` with `v = 1 − v_stored`: `(su·u + du, sv·v + 1 − sv − dv)`.
    fn image(&self) -> UvTransform {
        UvTransform { rows: [[self.su, 0.0, self.du], [0.0, self.sv, 1.0 - self.sv - self.dv]] }
    }
    /// pbrt's `(s, t)` itself, with `v = 1 − v_stored`.
    fn st(&self) -> UvTransform {
        UvTransform { rows: [[self.su, 0.0, self.du], [0.0, -self.sv, self.sv + self.dv]] }
    }
    /// `(s, t) / 2` with `v = 1 − v_stored`, where Mitsuba's checkerboard has pbrt's squares.
    fn checkerboard(&self) -> UvTransform {
        UvTransform { rows: [[0.5 * self.su, 0.0, 0.5 * self.du], [0.0, -0.5 * self.sv, 0.5 * (self.sv + self.dv)]] }
    }
}

/// `t` with `f` applied to its values, where that can be done exactly or texel by texel:
/// constants, images (before interpolation) and checkerboards of those; `None` otherwise.
pub(super) fn map_texture(t: &Texture, f: &dyn Fn(f32) -> f32) -> Option<Texture> {
    match t {
        Texture::Constant(c) => Some(Texture::Constant(c.map(f))),
        Texture::Bitmap(b) => b.map_values(f).ok().map(|b| Texture::Bitmap(Arc::new(b))),
        Texture::Checkerboard(c) => Some(Texture::Checkerboard(Arc::new(Checkerboard {
            color0: map_texture(&c.color0, f)?,
            color1: map_texture(&c.color1, f)?,
            to_uv: c.to_uv,
        }))),
        Texture::Bilerp(b) => {
            Some(Texture::Bilerp(Arc::new(Bilerp { corners: b.corners.map(|c| c.map(f)), to_st: b.to_st })))
        }
        Texture::Mapped(m) => Some(Texture::Mapped(Arc::new(Mapped {
            to_texture: m.to_texture,
            mapping: m.mapping,
            texture: map_texture(&m.texture, f)?,
        }))),
        Texture::MeshAttribute { .. }
        | Texture::Procedural(_)
        | Texture::Scaled(_)
        | Texture::Mixed(_)
        | Texture::Product(_)
        | Texture::DirectionMix(_) => None,
    }
}

/// The octaves of a noise texture: `octaves` (a whole number, default 8) and `roughness` ω
/// (default 0.5).
fn octaves(params: &Params, class: &Token) -> Result<Octaves> {
    let count = params.float("octaves", 8.0)?;
    if !(1.0..=64.0).contains(&count) || count.fract() != 0.0 {
        return Err(LoadError::invalid(&class.loc, format!("\"octaves\" {count} (a whole number from 1 to 64)")));
    }
    Ok(Octaves { omega: params.float("roughness", 0.5)? as f32, count: count as u32 })
}

fn encoding(name: &str, loc: &Location) -> Result<Encoding> {
    match name {
        "sRGB" => Ok(Encoding::Srgb),
        "linear" => Ok(Encoding::Linear),
        _ => match name.strip_prefix("gamma ").and_then(|g| g.trim().parse::<f32>().ok()) {
            Some(g) if g.is_finite() && g > 0.0 => Ok(Encoding::Gamma(g)),
            _ => Err(LoadError::invalid(
                loc,
                format!("unknown encoding \"{name}\" (expected sRGB, linear or \"gamma <value>\")"),
            )),
        },
    }
}

impl Loader {
    /// A `Texture` directive.
    pub(super) fn texture(
        &mut self,
        name: &Token,
        ty: &Token,
        class: &Token,
        params: &Params,
        dir: &Path,
    ) -> Result<()> {
        let tex_type = match ty.text.as_str() {
            "float" => TexType::Float,
            "spectrum" => TexType::Spectrum,
            other => {
                return Err(LoadError::invalid(
                    &ty.loc,
                    format!("texture type \"{other}\" (must be \"float\" or \"spectrum\")"),
                ))
            }
        };
        let texture = match class.text.as_str() {
            "constant" => self.texture_param(params, "value", tex_type, 1.0, dir)?,
            "scale" => {
                let tex = self.texture_param(params, "tex", tex_type, 1.0, dir)?;
                let scale = self.float_texture(params, "scale", 1.0)?;
                fold(Texture::Scaled(Arc::new(Scaled { tex, scale })))
            }
            "mix" => {
                let tex1 = self.texture_param(params, "tex1", tex_type, 0.0, dir)?;
                let tex2 = self.texture_param(params, "tex2", tex_type, 1.0, dir)?;
                let amount = self.float_texture(params, "amount", 0.5)?;
                fold(Texture::Mixed(Arc::new(Mixed { tex1, tex2, amount })))
            }
            "checkerboard" => {
                let dim = params.float("dimension", 2.0)?;
                if dim != 2.0 && dim != 3.0 {
                    return Err(LoadError::invalid(
                        &class.loc,
                        format!("{dim}-dimensional checkerboard textures (the dimension is 2 or 3)"),
                    ));
                }
                let tex1 = self.texture_param(params, "tex1", tex_type, 1.0, dir)?;
                let tex2 = self.texture_param(params, "tex2", tex_type, 0.0, dir)?;
                let (color0, color1) = match tex_type {
                    TexType::Spectrum => (tex1, tex2),
                    TexType::Float => (tex2, tex1),
                };
                if dim == 3.0 {
                    // The 2D board over the numbered unit cubes of the directive's coordinate
                    // system (pbrt's PointTransformMapping).
                    let to_uv = UvMapping { su: 1.0, sv: 1.0, du: 0.0, dv: 0.0 }.checkerboard();
                    let board = Texture::Checkerboard(Arc::new(Checkerboard { color0, color1, to_uv }));
                    let to_texture = self.texture_from_world(&class.loc)?;
                    Texture::Mapped(Arc::new(Mapped { to_texture, mapping: PointMapping::Cubes, texture: board }))
                } else {
                    let to_uv = UvMapping::read(params, class)?.checkerboard();
                    let board = Texture::Checkerboard(Arc::new(Checkerboard { color0, color1, to_uv }));
                    self.point_mapping(params, class, board)?
                }
            }
            "imagemap" => {
                let image = self.imagemap(params, class, tex_type, dir)?;
                self.point_mapping(params, class, image)?
            }
            "directionmix" => {
                let tex1 = self.texture_param(params, "tex1", tex_type, 0.0, dir)?;
                let tex2 = self.texture_param(params, "tex2", tex_type, 1.0, dir)?;
                // In the coordinate system the texture is defined in (pbrt's renderFromTexture).
                let d = self.ctm().transform_vector3(params.point("dir", DVec3::Y)?);
                if !(d.length() > 0.0 && d.is_finite()) {
                    return Err(LoadError::invalid(&class.loc, "directionmix: \"dir\" must be a non-zero direction"));
                }
                let dir = d.normalize().as_vec3();
                fold(Texture::DirectionMix(Arc::new(DirectionMix { tex1, tex2, dir })))
            }
            "bilerp" => {
                let mut corners = [Rgb::BLACK; 4];
                for (c, (name, default)) in corners.iter_mut().zip([("v00", 0.0), ("v10", 0.0), ("v01", 1.0), ("v11", 1.0)]) {
                    let v = self.texture_param(params, name, tex_type, default, dir)?;
                    *c = v.constant().ok_or_else(|| {
                        LoadError::invalid(&class.loc, format!("bilerp: \"{name}\" must be a value, not a texture"))
                    })?;
                }
                let to_st = UvMapping::read(params, class)?.st();
                self.point_mapping(params, class, Texture::Bilerp(Arc::new(Bilerp { corners, to_st })))?
            }
            "fbm" | "wrinkled" | "windy" | "marble" => {
                // pbrt-v4 has these in one namespace each.
                let (float, name) = (class.text != "marble", class.text.as_str());
                if float != (tex_type == TexType::Float) {
                    let kind = if float { "float" } else { "spectrum" };
                    return Err(LoadError::invalid(&class.loc, format!("\"{name}\" is a {kind} texture in pbrt-v4")));
                }
                let pattern = match name {
                    "fbm" => Solid::Fbm(octaves(params, class)?),
                    "wrinkled" => Solid::Wrinkled(octaves(params, class)?),
                    "windy" => Solid::Windy,
                    _ => Solid::Marble {
                        octaves: octaves(params, class)?,
                        scale: params.float("scale", 1.0)? as f32,
                        variation: params.float("variation", 0.2)? as f32,
                    },
                };
                let to_texture = self.texture_from_world(&class.loc)?;
                Texture::Procedural(Arc::new(Procedural::Solid { to_texture, pattern }))
            }
            "dots" => {
                let inside = self.texture_param(params, "inside", tex_type, 1.0, dir)?;
                let outside = self.texture_param(params, "outside", tex_type, 0.0, dir)?;
                let to_st = UvMapping::read(params, class)?.st();
                let dots = Texture::Procedural(Arc::new(Procedural::Dots { to_st, inside, outside }));
                self.point_mapping(params, class, dots)?
            }
            other => {
                return Err(LoadError::unsupported(
                    &class.loc,
                    format!(
                        "texture \"{other}\" (supported: constant, scale, mix, directionmix, checkerboard, bilerp, imagemap, dots, fbm, wrinkled, windy, marble)"
                    ),
                ))
            }
        };
        let textures = match tex_type {
            TexType::Float => &mut self.float_textures,
            TexType::Spectrum => &mut self.spectrum_textures,
        };
        if textures.insert(name.text.clone(), texture).is_some() {
            return Err(LoadError::invalid(
                &name.loc,
                format!("{} texture \"{}\" is defined twice", ty.text, name.text),
            ));
        }
        Ok(())
    }

    fn imagemap(&mut self, params: &Params, class: &Token, tex_type: TexType, dir: &Path) -> Result<Texture> {
        let file = params.find("filename").cloned();
        let Some(super::Param { values: Values::Strings(names), loc, .. }) = file.filter(|p| p.ty == "string") else {
            return Err(LoadError::invalid(&class.loc, "imagemap needs \"string filename\""));
        };
        let path = dir.join(&names[0]);
        let png = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("png"));
        let encoding = match params.find("encoding") {
            Some(super::Param { values: Values::Strings(e), loc, .. }) if e.len() == 1 => encoding(&e[0], loc)?,
            Some(p) => return Err(LoadError::invalid(&p.loc, "\"encoding\" must be one string")),
            None if png => Encoding::Srgb,
            None => Encoding::Linear,
        };
        let filter = match params.string("filter")?.as_deref() {
            None | Some("bilinear") => FilterType::Bilinear,
            Some("point") => FilterType::Nearest,
            Some(f @ ("trilinear" | "ewa")) => {
                self.warnings.push(format!(
                    "{}: imagemap filter \"{f}\" is a bilinear lookup at full resolution (lightpath has no ray differentials)",
                    class.loc
                ));
                FilterType::Bilinear
            }
            Some(f) => {
                return Err(LoadError::invalid(
                    &class.loc,
                    format!("imagemap filter \"{f}\" (expected point, bilinear, trilinear or ewa)"),
                ))
            }
        };
        // Only EWA filtering reads it, and EWA is bilinear here.
        let _ = params.find("maxanisotropy");
        let wrap = match params.string("wrap")?.as_deref() {
            None | Some("repeat") => WrapMode::Repeat,
            Some("black") => WrapMode::Black,
            Some("clamp") => WrapMode::Clamp,
            Some("octahedralsphere") => {
                return Err(LoadError::unsupported(
                    &class.loc,
                    "imagemap wrap \"octahedralsphere\" (supported: repeat, black, clamp)",
                ))
            }
            Some(w) => {
                return Err(LoadError::invalid(
                    &class.loc,
                    format!("imagemap wrap \"{w}\" (expected repeat, black or clamp)"),
                ))
            }
        };
        let scale = params.float("scale", 1.0)? as f32;
        let invert = params.bool("invert", false)?;
        if invert && wrap == WrapMode::Black {
            self.warnings.push(format!(
                "{}: an inverted imagemap with wrap \"black\" is black outside the image (pbrt's inverted border is white)",
                class.loc
            ));
        }
        let to_uv = UvMapping::read(params, class)?.image();
        let img = crate::bitmap::load_encoded(&path, encoding, &loc)?;
        let (channels, data) = match tex_type {
            TexType::Spectrum => (img.channels, img.data),
            TexType::Float => (1, float_channel(img.channels, &img.data, img.alpha.as_deref(), filter)),
        };
        let data = data.into_iter().map(|v| (if invert { 1.0 - scale * v } else { scale * v }).max(0.0)).collect();
        let bitmap = BitmapTexture::new(img.width, img.height, channels, data, filter, wrap, to_uv)
            .map_err(|e| LoadError::invalid(&loc, format!("image \"{}\": {e}", path.display())))?;
        Ok(Texture::Bitmap(Arc::new(bitmap)))
    }

    /// `texture` looked up through the `spherical`, `cylindrical` or `planar` mapping that
    /// `params` name, in the coordinate system of the `Texture` directive (pbrt's
    /// `textureFromRender`, the inverse of the CTM); `texture` itself for the `uv` mapping.
    fn point_mapping(&self, params: &Params, class: &Token, texture: Texture) -> Result<Texture> {
        let mapping = match params.string("mapping")?.as_deref() {
            Some("spherical") => PointMapping::Spherical,
            Some("cylindrical") => PointMapping::Cylindrical,
            Some("planar") => {
                let vs = params.point("v1", DVec3::X)?.as_vec3();
                let vt = params.point("v2", DVec3::Y)?.as_vec3();
                let (ds, dt) = (params.float("udelta", 0.0)? as f32, params.float("vdelta", 0.0)? as f32);
                PointMapping::Planar { vs, vt, ds, dt }
            }
            _ => return Ok(texture),
        };
        let to_texture = self.texture_from_world(&class.loc)?;
        Ok(Texture::Mapped(Arc::new(Mapped { to_texture, mapping, texture })))
    }

    /// World to the coordinate system of the `Texture` directive (pbrt's `textureFromRender`).
    fn texture_from_world(&self, at: &Location) -> Result<glam::Mat4> {
        let ctm = self.ctm();
        let det = ctm.determinant();
        if !(det.is_finite() && det != 0.0) {
            return Err(LoadError::invalid(at, "the texture's transform cannot be inverted to map points"));
        }
        Ok(ctm.inverse().as_mat4())
    }

    /// A texture-valued parameter of a texture: a reference into `tex_type`'s namespace, or a
    /// value (a float, or a spectrum converted as unbounded), or `default`.
    fn texture_param(
        &mut self,
        params: &Params,
        name: &str,
        tex_type: TexType,
        default: f32,
        dir: &Path,
    ) -> Result<Texture> {
        match tex_type {
            TexType::Float => self.float_texture(params, name, default),
            TexType::Spectrum => Ok(self
                .spectrum_texture(params, name, SpectrumType::Unbounded, dir)?
                .unwrap_or(Texture::value(default))),
        }
    }

    /// A named texture referenced by a `texture` parameter, `None` without one.
    fn referenced(&self, params: &Params, name: &str, tex_type: TexType) -> Result<Option<Texture>> {
        let Some(p) = params.list.iter().find(|p| p.name == name && p.ty == "texture") else { return Ok(None) };
        p.used.set(true);
        let Values::Strings(names) = &p.values else { unreachable!("texture parameters hold strings") };
        let [tex] = names.as_slice() else {
            return Err(LoadError::invalid(&p.loc, format!("\"texture {name}\" must name one texture")));
        };
        let (map, kind) = match tex_type {
            TexType::Float => (&self.float_textures, "float"),
            TexType::Spectrum => (&self.spectrum_textures, "spectrum"),
        };
        map.get(tex)
            .cloned()
            .map(Some)
            .ok_or_else(|| LoadError::invalid(&p.loc, format!("no {kind} texture named \"{tex}\"")))
    }

    /// A float-texture parameter: a `texture` reference, a `float`, or `default`.
    pub(super) fn float_texture(&self, params: &Params, name: &str, default: f32) -> Result<Texture> {
        Ok(self.float_texture_or_none(params, name)?.unwrap_or(Texture::value(default)))
    }

    /// A float-texture parameter, `None` when absent.
    pub(super) fn float_texture_or_none(&self, params: &Params, name: &str) -> Result<Option<Texture>> {
        if let Some(t) = self.referenced(params, name, TexType::Float)? {
            return Ok(Some(t));
        }
        Ok(match params.numbers(name)? {
            None => None,
            Some((v, _)) if v.len() == 1 => Some(Texture::value(v[0] as f32)),
            Some((_, loc)) => return Err(LoadError::invalid(loc, format!("\"{name}\" needs one value"))),
        })
    }

    /// A spectrum-texture parameter: a `texture` reference or a spectrum used as `ty`; `None`
    /// when absent. Reflectance textures beyond [0, 1] are clamped (see the module docs).
    pub(super) fn spectrum_texture(
        &mut self,
        params: &Params,
        name: &str,
        ty: SpectrumType,
        dir: &Path,
    ) -> Result<Option<Texture>> {
        if let Some(t) = self.referenced(params, name, TexType::Spectrum)? {
            if ty != SpectrumType::Albedo || (t.min_value() >= 0.0 && t.max_value() <= 1.0) {
                return Ok(Some(t));
            }
            let loc = params.list.iter().find(|p| p.name == name).map(|p| p.loc.clone()).expect("referenced");
            let clamped = map_texture(&t, &|v| v.clamp(0.0, 1.0)).ok_or_else(|| {
                LoadError::unsupported(&loc, format!("\"{name}\": a reflectance texture whose values leave [0, 1] must be an image, a checkerboard or a constant"))
            })?;
            self.warnings.push(format!("{loc}: \"texture {name}\": reflectance values outside [0, 1] are clamped"));
            return Ok(Some(clamped));
        }
        Ok(params.spectrum(name, ty, dir, &mut self.warnings)?.map(Texture::Constant))
    }
}

/// A combination of constants as the constant it is.
fn fold(t: Texture) -> Texture {
    t.constant().map_or(t, Texture::Constant)
}

/// The channel a pbrt float texture reads from an image (see the module docs).
fn float_channel(channels: usize, data: &[f32], alpha: Option<&[f32]>, filter: FilterType) -> Vec<f32> {
    match (channels, alpha, filter) {
        (1, None, _) => data.to_vec(),
        (_, _, FilterType::Nearest) => data.iter().step_by(channels).copied().collect(),
        (_, Some(a), FilterType::Bilinear) => a.to_vec(),
        (_, None, FilterType::Bilinear) => {
            data.chunks_exact(channels).map(|c| c.iter().sum::<f32>() / channels as f32).collect()
        }
    }
}
