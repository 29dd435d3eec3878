//! glTF materials on lightpath's BSDFs, and the textures their parameters read. The mapping
//! itself is listed in the parent module's docs.

use super::images::Image;
use super::Loader;
use crate::error::{ErrorKind, Result};
use gltf::json::Value;
use gltf::material::AlphaMode;
use lightpath::bsdf::{GltfAnisotropy, PrincipledDesc, PrincipledThinDesc};
use lightpath::color::Rgb;
use lightpath::medium::Medium;
use lightpath::scene::{BsdfDesc, MaterialDesc};
use lightpath::spectrum::Dispersion;
use lightpath::texture::{
    srgb_to_linear, BitmapTexture, FilterType, MeshAttribute, Procedural, Product, Texture, UvSet, UvTransform,
    WrapMode,
};
use std::sync::Arc;

/// What a glTF material becomes.
#[derive(Clone, Debug)]
pub(super) struct MappedMaterial {
    pub material: MaterialDesc,
    /// Radiance emitted from the front faces.
    pub emission: Option<Texture>,
    /// Whether the back faces emit too: a `doubleSided` material is lit and shaded on both
    /// sides (the spec reverses the back face's normal "before the lighting equation is
    /// evaluated"), its emission included.
    pub two_sided_emission: bool,
    /// The absorbing interior of a volume boundary (`KHR_materials_volume`).
    pub interior: Option<Medium>,
    /// The texture-coordinate set tangents are generated from where the primitive has none:
    /// the normal texture's, else the coat's normal texture's, else, for anisotropy, its
    /// texture's or the first; `None` where no tangent frame is read.
    pub tangent_uv_set: Option<UvSet>,
    /// Whether some texture reads the second set (`TEXCOORD_1`).
    pub reads_second_uv_set: bool,
}

/// A material parameter's texture: glTF's `textureInfo`, with `KHR_texture_transform`.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct TexRef {
    /// Index into the file's textures.
    index: usize,
    /// `texCoord`, or the transform's override of it.
    tex_coord: u64,
    /// `KHR_texture_transform`'s uv' = T·R·S·uv.
    transform: UvTransform,
}

/// `KHR_texture_transform` as glTF states it.
struct TextureTransform {
    offset: [f32; 2],
    rotation: f32,
    scale: [f32; 2],
    /// The texCoord override.
    tex_coord: Option<u64>,
}

impl TexRef {
    fn new(index: usize, tex_coord: u64, transform: Option<TextureTransform>) -> TexRef {
        match transform {
            None => TexRef { index, tex_coord, transform: UvTransform::IDENTITY },
            // The spec's rotation matrix is [[cos, sin], [−sin, cos]] (a rotation by −rotation).
            Some(TextureTransform { offset: [ox, oy], rotation, scale: [sx, sy], tex_coord: tex_coord_override }) => {
                let (s, c) = rotation.sin_cos();
                let transform = UvTransform { rows: [[c * sx, s * sy, ox], [-s * sx, c * sy, oy]] };
                TexRef { index, tex_coord: tex_coord_override.unwrap_or(tex_coord), transform }
            }
        }
    }

    fn from_info(info: &gltf::texture::Info) -> TexRef {
        let transform = info.texture_transform().map(|t| TextureTransform {
            offset: t.offset(),
            rotation: t.rotation(),
            scale: t.scale(),
            tex_coord: t.tex_coord().map(u64::from),
        });
        TexRef::new(info.texture().index(), info.tex_coord().into(), transform)
    }

    fn from_normal(n: &gltf::material::NormalTexture) -> std::result::Result<TexRef, String> {
        let transform = n.extension_value("KHR_texture_transform").map(json_transform).transpose()?;
        Ok(TexRef::new(n.texture().index(), n.tex_coord().into(), transform))
    }

    /// A `textureInfo` from an extension that the `gltf` crate leaves as JSON.
    fn from_json(v: &Value) -> std::result::Result<TexRef, String> {
        let index = v.get("index").and_then(Value::as_u64).ok_or("has no texture index")? as usize;
        let tex_coord = match v.get("texCoord") {
            None => 0,
            Some(t) => t.as_u64().ok_or("texCoord is not a non-negative integer")?,
        };
        let transform =
            v.get("extensions").and_then(|e| e.get("KHR_texture_transform")).map(json_transform).transpose()?;
        Ok(TexRef::new(index, tex_coord, transform))
    }
}

/// A `KHR_texture_transform` object.
fn json_transform(v: &Value) -> std::result::Result<TextureTransform, String> {
    let tex_coord = match v.get("texCoord") {
        None => None,
        Some(t) => Some(t.as_u64().ok_or("KHR_texture_transform texCoord is not a non-negative integer")?),
    };
    Ok(TextureTransform {
        offset: numbers(v, "offset", [0.0; 2])?,
        rotation: number(v, "rotation", 0.0)?,
        scale: numbers(v, "scale", [1.0; 2])?,
        tex_coord,
    })
}

/// A number member of a JSON object, `default` when absent.
fn number(v: &Value, key: &str, default: f32) -> std::result::Result<f32, String> {
    match v.get(key) {
        None => Ok(default),
        Some(x) => x.as_f64().map(|x| x as f32).ok_or(format!("{key} is not a number")),
    }
}

/// An array-of-`N`-numbers member of a JSON object, `default` when absent.
fn numbers<const N: usize>(v: &Value, key: &str, default: [f32; N]) -> std::result::Result<[f32; N], String> {
    let Some(x) = v.get(key) else { return Ok(default) };
    let values: Option<Vec<f32>> =
        x.as_array().map(|a| a.iter().filter_map(|e| e.as_f64().map(|e| e as f32)).collect());
    values.and_then(|v| <[f32; N]>::try_from(v).ok()).ok_or(format!("{key} is not an array of {N} numbers"))
}

/// The image a texture shows: `EXT_texture_webp`'s or `KHR_texture_basisu`'s where it names
/// one (a client that reads the format takes it over the fallback), else the texture's
/// `source`.
fn image_index(texture: &gltf::Texture) -> Option<usize> {
    let extension = |name: &str| {
        texture.extensions().and_then(|e| e.get(name)).and_then(|w| w.get("source")).and_then(Value::as_u64)
    };
    let preferred = extension("EXT_texture_webp").or_else(|| extension("KHR_texture_basisu"));
    preferred.map(|i| i as usize).or_else(|| texture.source().map(|s| s.index()))
}

/// Which part of a texture a parameter reads, and how it is decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum Channels {
    /// RGB colour in sRGB encoding (base, emissive, specular and sheen colours).
    SrgbColor,
    /// One linear channel (0 = red, 1 = green, 2 = blue, 3 = alpha; 1 where the image has no
    /// alpha).
    Linear(usize),
    /// A tangent-space normal map, re-encoded as `(n·(s, s, 1) + 1)/2` for the normal map
    /// scale `s` (the factor's first value), so the normal-map BSDF decodes the scaled normal.
    ScaledNormal,
    /// One linear channel (numbered as for `Linear`) mapped from [0, 1] onto
    /// [factor[0], factor[1]] (the iridescence thickness range, roughness from glossiness).
    Range(usize),
    /// 1 − the largest of the RGB channels in sRGB encoding times the factor's (the diffuse
    /// share that specular–glossiness leaves).
    OneMinusMaxSrgb,
    /// A tangent-space direction in red and green, decoded from [0, 1]² to [−1, 1]² and
    /// turned counter-clockwise by the angle whose cosine and sine are the factor's first two
    /// values (the anisotropy direction); blue 0.
    TurnedDirection,
}

impl<'a> Loader<'a> {
    /// Texture `index` and its decoded image.
    fn texture_image(&self, index: usize) -> Result<(gltf::Texture<'a>, &'a Image)> {
        let bad = |e: String| self.err(ErrorKind::Invalid, format!("texture {index} {e}"));
        let doc: &'a gltf::Document = self.doc;
        let count = doc.textures().count();
        let texture = doc.textures().nth(index).ok_or_else(|| bad(format!("does not exist ({count} defined)")))?;
        let i = image_index(&texture).ok_or_else(|| bad("has no image".into()))?;
        match self.images.get(i) {
            Some(Ok(image)) => Ok((texture, image)),
            Some(Err(e)) => Err(bad(format!("shows image {i}, which failed: {e}"))),
            None => Err(bad(format!("shows image {i}, which does not exist"))),
        }
    }
}

impl Loader<'_> {
    /// The material of a primitive (`None`: glTF's default material), decoded once per
    /// material and per presence of the primitive's `COLOR_0`, which multiplies the base
    /// colour.
    pub(super) fn mapped_material(&mut self, m: &gltf::Material, colors: (bool, bool)) -> Result<MappedMaterial> {
        if let Some(done) = self.materials.get(&(m.index(), colors)) {
            return Ok(done.clone());
        }
        let mapped = self.material(m, colors)?;
        self.materials.insert((m.index(), colors), mapped.clone());
        Ok(mapped)
    }

    fn material(&mut self, m: &gltf::Material, (vertex_colors, vertex_alphas): (bool, bool)) -> Result<MappedMaterial> {
        self.reads_second_uv_set = false;
        let name = match (m.index(), m.name()) {
            (Some(i), Some(n)) => format!("material {i} ({n})"),
            (Some(i), None) => format!("material {i}"),
            (None, _) => "the default material".to_string(),
        };
        if m.extension_value("KHR_materials_unlit").is_some() {
            return self.unlit(m, &name, vertex_colors, vertex_alphas);
        }
        let (mut principled, base_texture, alpha) = match m.extension_value("KHR_materials_pbrSpecularGlossiness") {
            Some(sg) => self.specular_glossiness(sg, &name)?,
            None => self.metallic_roughness(m)?,
        };
        if vertex_colors {
            let color = Texture::MeshAttribute { attribute: MeshAttribute::VertexColor, scale: 1.0 };
            principled.base_color = Texture::Product(Arc::new(Product { a: principled.base_color, b: color }));
        }
        let coat_normal_uv_set = match m.extension_value("KHR_materials_clearcoat") {
            Some(coat) => self.clearcoat(coat, &name, &mut principled)?,
            None => None,
        };
        if let Some(sheen) = m.extension_value("KHR_materials_sheen") {
            self.sheen(sheen, &name, &mut principled)?;
        }
        if let Some(film) = m.extension_value("KHR_materials_iridescence") {
            self.iridescence(film, &name, &mut principled)?;
        }
        let anisotropy_uv_set = match m.extension_value("KHR_materials_anisotropy") {
            Some(a) => self.anisotropy(a, &name, &mut principled)?,
            None => None,
        };
        if let Some(dt) = m.extension_value("KHR_materials_diffuse_transmission") {
            self.diffuse_transmission(dt, &name, &mut principled)?;
        }
        let diffuse_through = principled.has_diffuse_transmission();
        let (bsdf, interior, volume_boundary) = self.transmission(m, principled, &name)?;
        // A thin surface that transmits diffusely sends light to its back, and light from the
        // back through it: both sides scatter, doubleSided or not.
        let through = diffuse_through && !volume_boundary;
        let bsdf = self.opacity(m, bsdf, base_texture.as_ref(), alpha, vertex_alphas)?;
        // Tangents follow the base's normal map, else the coat's, else the anisotropy's.
        let mut tangent_uv_set = coat_normal_uv_set.or(anisotropy_uv_set);
        let bsdf = match m.normal_texture() {
            // glTF's tangent space has +X along the tangent and +Y along the bitangent
            // w·(n × t), which `shading_frame` uses as the normal-map frame's second axis.
            Some(n) => {
                let tex = TexRef::from_normal(&n)
                    .map_err(|e| self.err(ErrorKind::Invalid, format!("{name}: normalTexture {e}")))?;
                let normals = self.texture(&tex, Channels::ScaledNormal, [n.scale(); 3])?;
                tangent_uv_set = Some(self.uv_set(&tex));
                BsdfDesc::NormalMap { normalmap: normals, bsdf: Box::new(bsdf) }
            }
            None => bsdf,
        };
        if m.occlusion_texture().is_some() {
            // Ambient occlusion is what a path tracer computes; the baked map is not needed.
            self.warn(format!("{name}: occlusionTexture is ignored (the renderer traces occlusion)"));
        }
        // The spec: doubleSided has no effect on volume boundaries (their back is the inside).
        let material = if (m.double_sided() || through) && !volume_boundary {
            MaterialDesc::two_sided(bsdf)
        } else {
            MaterialDesc::one_sided(bsdf)
        };

        let strength = m.emissive_strength().unwrap_or(1.0);
        let factor = m.emissive_factor().map(|v| v * strength);
        let emission = match m.emissive_texture() {
            _ if factor == [0.0; 3] => None,
            t => Some(self.radiance(t.map(|t| TexRef::from_info(&t)), factor, "emissiveTexture", &name)?),
        };
        Ok(MappedMaterial {
            material,
            two_sided_emission: emission.is_some() && m.double_sided() && !volume_boundary,
            emission,
            interior,
            tangent_uv_set,
            reads_second_uv_set: self.reads_second_uv_set,
        })
    }

    /// `KHR_materials_unlit`: the base colour (factor × texture) is what the camera sees, as
    /// for scanned or baked-lighting assets. It becomes the radiance of a surface that
    /// reflects nothing (on both sides where `doubleSided`), with the alpha mode's mask; such
    /// a surface also lights its neighbours, which a rasteriser's unlit material does not.
    /// Vertex colours are not emitted (area lights do not read mesh attributes), with a
    /// warning.
    fn unlit(
        &mut self,
        m: &gltf::Material,
        name: &str,
        vertex_colors: bool,
        vertex_alphas: bool,
    ) -> Result<MappedMaterial> {
        let pbr = m.pbr_metallic_roughness();
        let [r, g, b, alpha] = pbr.base_color_factor();
        let base_texture = pbr.base_color_texture().map(|t| TexRef::from_info(&t));
        if vertex_colors {
            self.warn(format!("{name}: KHR_materials_unlit: vertex colours are not emitted"));
        }
        let emission = self.radiance(base_texture.clone(), [r, g, b], "unlit baseColorTexture", name)?;
        let black = BsdfDesc::Diffuse { reflectance: Texture::value(0.0) };
        let bsdf = self.opacity(m, black, base_texture.as_ref(), alpha, vertex_alphas)?;
        let material = if m.double_sided() { MaterialDesc::two_sided(bsdf) } else { MaterialDesc::one_sided(bsdf) };
        Ok(MappedMaterial {
            material,
            emission: Some(emission),
            two_sided_emission: m.double_sided(),
            interior: None,
            tangent_uv_set: None,
            reads_second_uv_set: false,
        })
    }

    /// An emitted radiance: the sRGB texture `t` (called `what` in warnings) times `factor`, or
    /// the constant `factor`. Area lights look their radiance up at the first uv set only, so
    /// a texture on another set reads the first, with a warning.
    fn radiance(&mut self, t: Option<TexRef>, factor: [f32; 3], what: &str, name: &str) -> Result<Texture> {
        let t = t.map(|mut t| {
            if t.tex_coord != 0 {
                self.warn(format!("{name}: {what} on UV set {} uses set 0", t.tex_coord));
                t.tex_coord = 0;
            }
            t
        });
        self.texture_or(t.as_ref(), Channels::SrgbColor, factor)
    }

    /// The core metallic–roughness model, with `KHR_materials_ior` and
    /// `KHR_materials_specular`: the principled parameters, the base colour's texture and the
    /// alpha factor.
    fn metallic_roughness(&mut self, m: &gltf::Material) -> Result<(PrincipledDesc, Option<TexRef>, f32)> {
        let pbr = m.pbr_metallic_roughness();
        let [r, g, b, alpha] = pbr.base_color_factor();
        let base_texture = pbr.base_color_texture().map(|t| TexRef::from_info(&t));
        let base_color = self.texture_or(base_texture.as_ref(), Channels::SrgbColor, [r, g, b])?;
        let metal_rough = pbr.metallic_roughness_texture().map(|t| TexRef::from_info(&t));
        let metallic = self.texture_or(metal_rough.as_ref(), Channels::Linear(2), [pbr.metallic_factor(); 3])?;
        let roughness = self.texture_or(metal_rough.as_ref(), Channels::Linear(1), [pbr.roughness_factor(); 3])?;
        let (spec_weight, spec_color) = match m.specular() {
            Some(s) => {
                let weight = s.specular_texture().map(|t| TexRef::from_info(&t));
                let color = s.specular_color_texture().map(|t| TexRef::from_info(&t));
                (
                    self.texture_or(weight.as_ref(), Channels::Linear(3), [s.specular_factor(); 3])?,
                    self.texture_or(color.as_ref(), Channels::SrgbColor, s.specular_color_factor())?,
                )
            }
            None => (Texture::value(1.0), Texture::value(1.0)),
        };
        let principled = PrincipledDesc {
            base_color,
            metallic,
            roughness,
            eta: m.ior().unwrap_or(1.5),
            spec_weight,
            spec_color,
            ..PrincipledDesc::mitsuba_default()
        };
        Ok((principled, base_texture, alpha))
    }

    /// `KHR_materials_pbrSpecularGlossiness` (archived, still common in older assets), which
    /// replaces the metallic–roughness model: diffuse colour c = diffuse factor × texture
    /// (sRGB, alpha the material's), specular colour F0 = specular factor × texture RGB
    /// (sRGB), glossiness g = glossiness factor × texture A. The extension's BRDF is a
    /// Lambertian lobe of c·(1 − max(F0)) under a GGX lobe of α = (1 − g)² whose Fresnel is
    /// Schlick's from F0. On the principled BSDF: no metal, base colour c·(1 − max(F0)),
    /// roughness 1 − g (α = roughness²), and the dielectric reflection of η = 1.5 given F0 at
    /// normal incidence through `spec_color` = F0/R0 (see `KHR_materials_specular` above: its
    /// F is F(η) moved by Schlick's change from R0 to F0, so it is F0 at normal incidence and 1
    /// at grazing, as Schlick's). As for metallic–roughness, the diffuse lobe is the
    /// principled one, which the specular does not darken.
    fn specular_glossiness(&mut self, sg: &Value, name: &str) -> Result<(PrincipledDesc, Option<TexRef>, f32)> {
        let bad = |e: String| self.err(ErrorKind::Invalid, format!("{name}: KHR_materials_pbrSpecularGlossiness {e}"));
        let diffuse = numbers(sg, "diffuseFactor", [1.0; 4]).map_err(bad)?;
        let specular = numbers(sg, "specularFactor", [1.0; 3]).map_err(bad)?;
        let glossiness = number(sg, "glossinessFactor", 1.0).map_err(bad)?;
        if let Some(v) = diffuse.iter().chain(&specular).chain([&glossiness]).find(|v| !(0.0..=1.0).contains(*v)) {
            return Err(bad(format!("factor {v} is outside [0, 1]")));
        }
        let diffuse_texture = self.json_texture(sg, "diffuseTexture", name)?;
        let sg_texture = self.json_texture(sg, "specularGlossinessTexture", name)?;
        // R0 of η = 1.5, which `spec_color` scales.
        const R0: f32 = 0.04;
        let [r, g, b, alpha] = diffuse;
        let base_color = match &sg_texture {
            Some(t) => {
                let diffuse = self.texture_or(diffuse_texture.as_ref(), Channels::SrgbColor, [r, g, b])?;
                let kept = self.texture(t, Channels::OneMinusMaxSrgb, specular)?;
                Texture::Product(Arc::new(Product { a: diffuse, b: kept }))
            }
            None => {
                let kept = 1.0 - specular.iter().fold(0.0f32, |a, &b| a.max(b));
                self.texture_or(diffuse_texture.as_ref(), Channels::SrgbColor, [r * kept, g * kept, b * kept])?
            }
        };
        let roughness = match &sg_texture {
            Some(t) => self.texture(t, Channels::Range(3), [1.0, 1.0 - glossiness, 0.0])?,
            None => Texture::value(1.0 - glossiness),
        };
        let spec_color = self.texture_or(sg_texture.as_ref(), Channels::SrgbColor, specular.map(|f| f / R0))?;
        let principled = PrincipledDesc {
            base_color,
            metallic: Texture::value(0.0),
            roughness,
            eta: 1.5,
            spec_weight: Texture::value(1.0),
            spec_color,
            ..PrincipledDesc::mitsuba_default()
        };
        Ok((principled, diffuse_texture, alpha))
    }

    /// `KHR_materials_clearcoat` as glTF's coat layer over the principled base (see
    /// `lightpath::bsdf` `gltf_layers`): weight = clearcoat factor × texture (R), roughness =
    /// clearcoat roughness factor × texture (G), and the coat's own normal map with its scale
    /// (without one the coat keeps the unperturbed normal, even over a normal-mapped base, as
    /// the extension specifies). Returns the uv set of the coat's normal map.
    fn clearcoat(&mut self, coat: &Value, name: &str, p: &mut PrincipledDesc) -> Result<Option<UvSet>> {
        let bad = |e: String| format!("{name}: KHR_materials_clearcoat {e}");
        let factor = number(coat, "clearcoatFactor", 0.0).map_err(|e| self.err(ErrorKind::Invalid, bad(e)))?;
        let rough = number(coat, "clearcoatRoughnessFactor", 0.0).map_err(|e| self.err(ErrorKind::Invalid, bad(e)))?;
        let weight = self.json_texture(coat, "clearcoatTexture", name)?;
        let roughness = self.json_texture(coat, "clearcoatRoughnessTexture", name)?;
        let normal = self.json_texture(coat, "clearcoatNormalTexture", name)?;
        p.gltf_coat = self.texture_or(weight.as_ref(), Channels::Linear(0), [factor; 3])?;
        p.gltf_coat_roughness = self.texture_or(roughness.as_ref(), Channels::Linear(1), [rough; 3])?;
        let Some(normal) = normal else { return Ok(None) };
        let info = &coat["clearcoatNormalTexture"];
        let scale = number(info, "scale", 1.0).map_err(|e| self.err(ErrorKind::Invalid, bad(e)))?;
        p.gltf_coat_normal = Some(self.texture(&normal, Channels::ScaledNormal, [scale; 3])?);
        Ok(Some(self.uv_set(&normal)))
    }

    /// `KHR_materials_sheen` as glTF's Charlie sheen layer over the principled base: colour =
    /// sheen colour factor × texture (sRGB), roughness = sheen roughness factor × texture (A).
    fn sheen(&mut self, sheen: &Value, name: &str, p: &mut PrincipledDesc) -> Result<()> {
        let bad = |e: String| format!("{name}: KHR_materials_sheen {e}");
        let color = numbers(sheen, "sheenColorFactor", [0.0; 3]).map_err(|e| self.err(ErrorKind::Invalid, bad(e)))?;
        let rough = number(sheen, "sheenRoughnessFactor", 0.0).map_err(|e| self.err(ErrorKind::Invalid, bad(e)))?;
        let color_texture = self.json_texture(sheen, "sheenColorTexture", name)?;
        let rough_texture = self.json_texture(sheen, "sheenRoughnessTexture", name)?;
        p.gltf_sheen_color = self.texture_or(color_texture.as_ref(), Channels::SrgbColor, color)?;
        p.gltf_sheen_roughness = self.texture_or(rough_texture.as_ref(), Channels::Linear(3), [rough; 3])?;
        Ok(())
    }

    /// `KHR_materials_iridescence` on the principled thin film: weight = iridescence factor ×
    /// texture R, film index `iridescenceIor`, thickness lerp(minimum, maximum, texture G) nm,
    /// or the maximum without a texture.
    fn iridescence(&mut self, film: &Value, name: &str, p: &mut PrincipledDesc) -> Result<()> {
        let bad = |e: String| self.err(ErrorKind::Invalid, format!("{name}: KHR_materials_iridescence {e}"));
        let factor = number(film, "iridescenceFactor", 0.0).map_err(bad)?;
        let eta = number(film, "iridescenceIor", 1.3).map_err(bad)?;
        let min = number(film, "iridescenceThicknessMinimum", 100.0).map_err(bad)?;
        let max = number(film, "iridescenceThicknessMaximum", 400.0).map_err(bad)?;
        // The schema's ranges: factor in [0, 1], index ≥ 1, thicknesses ≥ 0.
        if !(0.0..=1.0).contains(&factor) {
            return Err(bad(format!("iridescenceFactor {factor} is outside [0, 1]")));
        }
        if !(eta >= 1.0 && eta.is_finite()) {
            return Err(bad(format!("iridescenceIor {eta} is below 1")));
        }
        if !(min >= 0.0 && max >= 0.0 && min.is_finite() && max.is_finite()) {
            return Err(bad(format!("thickness range [{min}, {max}] nm has a negative or infinite bound")));
        }
        let weight = self.json_texture(film, "iridescenceTexture", name)?;
        let thickness = self.json_texture(film, "iridescenceThicknessTexture", name)?;
        if factor == 0.0 {
            // The spec: no effect.
            return Ok(());
        }
        p.iridescence = self.texture_or(weight.as_ref(), Channels::Linear(0), [factor; 3])?;
        p.iridescence_eta = eta;
        p.iridescence_thickness = match &thickness {
            Some(t) => self.texture(t, Channels::Range(1), [min, max, 0.0])?,
            None => Texture::value(max),
        };
        if p.gltf_coat != Texture::value(0.0) {
            self.warn(format!(
                "{name}: KHR_materials_iridescence under KHR_materials_clearcoat: the film's colours are those seen from air, not from inside the coat"
            ));
        }
        Ok(())
    }

    /// `KHR_materials_anisotropy` on the principled BSDF's main specular lobe: strength =
    /// `anisotropyStrength` × texture B (clamped to [0, 1]), direction = the texture's RG
    /// decoded to [−1, 1]² ((1, 0) without a texture) turned counter-clockwise by
    /// `anisotropyRotation` radians, in the tangent frame. Returns the uv set that tangents are
    /// to be generated from where the primitive has none: the texture's, else the first.
    fn anisotropy(&mut self, ext: &Value, name: &str, p: &mut PrincipledDesc) -> Result<Option<UvSet>> {
        let bad = |e: String| self.err(ErrorKind::Invalid, format!("{name}: KHR_materials_anisotropy {e}"));
        let strength = number(ext, "anisotropyStrength", 0.0).map_err(bad)?;
        let rotation = number(ext, "anisotropyRotation", 0.0).map_err(bad)?;
        if !strength.is_finite() || !rotation.is_finite() {
            return Err(bad(format!("strength {strength} or rotation {rotation} is not finite")));
        }
        if !(0.0..=1.0).contains(&strength) {
            self.warn(format!("{name}: anisotropyStrength {strength} is outside [0, 1]; clamped"));
        }
        let texture = self.json_texture(ext, "anisotropyTexture", name)?;
        if strength <= 0.0 {
            // Strength 0 is the isotropic lobe.
            return Ok(None);
        }
        let strength = strength.min(1.0);
        let (sin, cos) = rotation.sin_cos();
        let direction = match &texture {
            Some(t) => self.texture(t, Channels::TurnedDirection, [cos, sin, 0.0])?,
            None => Texture::Constant(Rgb::new(cos, sin, 0.0)),
        };
        let strength = self.texture_or(texture.as_ref(), Channels::Linear(2), [strength; 3])?;
        p.gltf_anisotropy = Some(GltfAnisotropy { strength, direction });
        Ok(Some(match &texture {
            Some(t) => self.uv_set(t),
            None => UvSet::First,
        }))
    }

    /// `KHR_materials_diffuse_transmission` on the principled BSDF's diffuse lobe: share =
    /// `diffuseTransmissionFactor` × texture A, colour = `diffuseTransmissionColorFactor` ×
    /// texture (sRGB), both linear in [0, 1].
    fn diffuse_transmission(&mut self, ext: &Value, name: &str, p: &mut PrincipledDesc) -> Result<()> {
        let bad = |e: String| self.err(ErrorKind::Invalid, format!("{name}: KHR_materials_diffuse_transmission {e}"));
        let factor = number(ext, "diffuseTransmissionFactor", 0.0).map_err(bad)?;
        let color = numbers(ext, "diffuseTransmissionColorFactor", [1.0; 3]).map_err(bad)?;
        if !(0.0..=1.0).contains(&factor) || !color.iter().all(|c| (0.0..=1.0).contains(c)) {
            return Err(bad(format!("factors {factor} and {color:?} must lie in [0, 1]")));
        }
        let share = self.json_texture(ext, "diffuseTransmissionTexture", name)?;
        let tint = self.json_texture(ext, "diffuseTransmissionColorTexture", name)?;
        if factor == 0.0 {
            return Ok(());
        }
        p.gltf_diffuse_transmission = self.texture_or(share.as_ref(), Channels::Linear(3), [factor; 3])?;
        p.gltf_diffuse_transmission_color = self.texture_or(tint.as_ref(), Channels::SrgbColor, color)?;
        Ok(())
    }

    /// `KHR_materials_dispersion` on a volume boundary of index `eta`: `dispersion` is 20/V_d,
    /// V_d the Abbe number (default 0: none).
    fn dispersion(&mut self, m: &gltf::Material, eta: f32, name: &str) -> Result<Option<Arc<Dispersion>>> {
        let Some(ext) = m.extension_value("KHR_materials_dispersion") else { return Ok(None) };
        let bad = |e: String| self.err(ErrorKind::Invalid, format!("{name}: KHR_materials_dispersion {e}"));
        let dispersion = number(ext, "dispersion", 0.0).map_err(bad)?;
        if !(dispersion.is_finite() && dispersion >= 0.0) {
            return Err(bad(format!("dispersion {dispersion} must be a number ≥ 0")));
        }
        if dispersion == 0.0 || eta == 1.0 {
            return Ok(None);
        }
        Dispersion::from_abbe(eta, 20.0 / dispersion)
            .map(|d| Some(Arc::new(d)))
            .ok_or_else(|| bad(format!("dispersion {dispersion} with ior {eta} makes the index non-positive")))
    }

    /// `KHR_materials_transmission`, with `KHR_materials_volume`: the BSDF, the interior and
    /// whether the surface bounds a volume. A volume (thickness > 0) is the principled BSDF's
    /// refracting specular transmission around an absorbing interior; without one the
    /// surface is thin-walled: the principled BSDF blended, by the transmission, with a
    /// principled sheet that transmits without bending light.
    fn transmission(
        &mut self,
        m: &gltf::Material,
        principled: PrincipledDesc,
        name: &str,
    ) -> Result<(BsdfDesc, Option<Medium>, bool)> {
        let weight = match m.transmission() {
            Some(t) => {
                let tex = t.transmission_texture().map(|t| TexRef::from_info(&t));
                self.texture_or(tex.as_ref(), Channels::Linear(0), [t.transmission_factor(); 3])?
            }
            None => Texture::value(0.0),
        };
        if weight == Texture::value(0.0) {
            return Ok((BsdfDesc::Principled(principled), None, false));
        }
        if let Some(v) = m.volume().filter(|v| v.thickness_factor() > 0.0) {
            let mut principled = principled;
            if principled.has_diffuse_transmission() {
                // Into a volume it would need subsurface scattering, which lightpath does not do.
                self.warn(format!(
                    "{name}: KHR_materials_diffuse_transmission on a volume boundary is not rendered (no subsurface scattering)"
                ));
                principled.gltf_diffuse_transmission = Texture::value(0.0);
            }
            let interior = Medium::from_attenuation(Rgb::from(v.attenuation_color()), v.attenuation_distance());
            let dispersion = self.dispersion(m, principled.eta, name)?;
            let bsdf = BsdfDesc::Principled(PrincipledDesc { spec_trans: weight, dispersion, ..principled });
            return Ok((bsdf, (!interior.is_clear()).then_some(interior), true));
        }
        if principled.metallic != Texture::value(0.0) {
            self.warn(format!(
                "{name}: a thin-walled transmissive material with a metallic part is approximated (the metal is weighted by 1 − transmission)"
            ));
        }
        if principled.gltf_anisotropy.is_some() {
            self.warn(format!(
                "{name}: KHR_materials_anisotropy on a thin-walled transmissive material: the transmitted part stays isotropic"
            ));
        }
        let sheet = PrincipledThinDesc {
            base_color: principled.base_color.clone(),
            roughness: principled.roughness.clone(),
            spec_trans: Texture::value(1.0),
            eta: Texture::value(principled.eta),
            ..PrincipledThinDesc::default()
        };
        let bsdfs = [BsdfDesc::Principled(principled), BsdfDesc::PrincipledThin(sheet)].map(MaterialDesc::one_sided);
        Ok((BsdfDesc::Blend { weight, bsdfs: Box::new(bsdfs) }, None, false))
    }

    /// `alphaMode`: OPAQUE ignores alpha; MASK is opaque where alpha ≥ `alphaCutoff` (0.5)
    /// and absent elsewhere; BLEND is stochastically opaque with probability alpha. Alpha is
    /// `baseColorFactor`'s times the base colour texture's, times `COLOR_0`'s where the
    /// primitive has vertex alphas below 1. No mask where it is 1 everywhere.
    fn opacity(
        &mut self,
        m: &gltf::Material,
        bsdf: BsdfDesc,
        base: Option<&TexRef>,
        factor: f32,
        vertex_alphas: bool,
    ) -> Result<BsdfDesc> {
        let mode = m.alpha_mode();
        if mode == AlphaMode::Opaque {
            return Ok(bsdf);
        }
        let alpha = match base {
            Some(t) if self.has_alpha(t.index) => self.texture(t, Channels::Linear(3), [factor; 3])?,
            _ => Texture::value(factor),
        };
        let alpha = if vertex_alphas {
            let vertex = Texture::MeshAttribute { attribute: MeshAttribute::VertexAlpha, scale: 1.0 };
            Texture::Product(Arc::new(Product { a: alpha, b: vertex }))
        } else {
            alpha
        };
        let opacity = match mode {
            AlphaMode::Mask => {
                let cutoff = m.alpha_cutoff().unwrap_or(0.5);
                if alpha.min_value() >= cutoff {
                    Texture::value(1.0)
                } else if alpha.max_value() < cutoff {
                    Texture::value(0.0)
                } else {
                    Texture::Procedural(Arc::new(Procedural::Threshold { texture: alpha, cutoff }))
                }
            }
            _ => alpha,
        };
        if opacity.min_value() >= 1.0 {
            return Ok(bsdf);
        }
        Ok(BsdfDesc::Mask { opacity, material: Box::new(MaterialDesc::one_sided(bsdf)) })
    }

    /// Whether texture `index`'s image has an alpha channel.
    fn has_alpha(&self, index: usize) -> bool {
        let texture = self.doc.textures().nth(index);
        let image = texture.and_then(|t| image_index(&t)).and_then(|i| self.images.get(i));
        image.is_some_and(|i| i.as_ref().is_ok_and(Image::has_alpha))
    }

    /// The optional `textureInfo` member `key` of an extension object.
    fn json_texture(&self, ext: &Value, key: &str, name: &str) -> Result<Option<TexRef>> {
        ext.get(key)
            .map(TexRef::from_json)
            .transpose()
            .map_err(|e| self.err(ErrorKind::Invalid, format!("{name}: {key} {e}")))
    }

    /// The texture times `factor`, or the constant `factor` without one.
    fn texture_or(&mut self, t: Option<&TexRef>, channels: Channels, factor: [f32; 3]) -> Result<Texture> {
        match t {
            Some(t) => self.texture(t, channels, factor),
            None => Ok(Texture::Constant(Rgb::from(factor))),
        }
    }

    /// The uv set a texture reads (sets beyond the second are not kept: the first instead).
    fn uv_set(&mut self, t: &TexRef) -> UvSet {
        match t.tex_coord {
            0 => UvSet::First,
            1 => UvSet::Second,
            n => {
                self.warn(format!("texture {}: TEXCOORD_{n} is not read; it uses TEXCOORD_0", t.index));
                UvSet::First
            }
        }
    }

    /// A texture's channels times `factor`, decoded once per combination.
    pub(super) fn texture(&mut self, t: &TexRef, channels: Channels, factor: [f32; 3]) -> Result<Texture> {
        let uv_set = self.uv_set(t);
        self.reads_second_uv_set |= uv_set == UvSet::Second;
        let key = (t.index, uv_set, t.transform.rows.map(|r| r.map(f32::to_bits)), channels, factor.map(f32::to_bits));
        if let Some(tex) = self.textures.get(&key) {
            return Ok(tex.clone());
        }
        let (texture, image) = self.texture_image(t.index)?;
        let count = image.width as usize * image.height as usize;
        let texel = |i: usize, c: usize| image.texel(i, c);
        let (n_channels, data): (usize, Vec<f32>) = match channels {
            Channels::SrgbColor => (
                3,
                (0..count)
                    .flat_map(|i| (0..3).map(move |c| (i, c)))
                    .map(|(i, c)| srgb_to_linear(texel(i, c)) * factor[c])
                    .collect(),
            ),
            Channels::Linear(c) => (1, (0..count).map(|i| texel(i, c) * factor[0]).collect()),
            Channels::ScaledNormal => (
                3,
                (0..count)
                    .flat_map(|i| (0..3).map(move |c| (i, c)))
                    .map(|(i, c)| {
                        let scale = if c < 2 { factor[0] } else { 1.0 };
                        ((2.0 * texel(i, c) - 1.0) * scale + 1.0) * 0.5
                    })
                    .collect(),
            ),
            Channels::Range(c) => (1, (0..count).map(|i| factor[0] + (factor[1] - factor[0]) * texel(i, c)).collect()),
            Channels::OneMinusMaxSrgb => (
                1,
                (0..count)
                    .map(|i| 1.0 - (0..3).map(|c| srgb_to_linear(texel(i, c)) * factor[c]).fold(0.0, f32::max))
                    .collect(),
            ),
            Channels::TurnedDirection => {
                let [cos, sin, _] = factor;
                (
                    3,
                    (0..count)
                        .flat_map(|i| {
                            let (x, y) = (2.0 * texel(i, 0) - 1.0, 2.0 * texel(i, 1) - 1.0);
                            [cos * x - sin * y, sin * x + cos * y, 0.0]
                        })
                        .collect(),
                )
            }
        };
        let sampler = texture.sampler();
        let wrap = |w: gltf::texture::WrappingMode| match w {
            gltf::texture::WrappingMode::ClampToEdge => WrapMode::Clamp,
            gltf::texture::WrappingMode::MirroredRepeat => WrapMode::Mirror,
            gltf::texture::WrappingMode::Repeat => WrapMode::Repeat,
        };
        let (wrap_s, wrap_t) = (wrap(sampler.wrap_s()), wrap(sampler.wrap_t()));
        if wrap_s != wrap_t {
            self.warn(format!("texture {}: different wrap modes per axis; using the u axis' for both", t.index));
        }
        let filter = match sampler.mag_filter() {
            Some(gltf::texture::MagFilter::Nearest) => FilterType::Nearest,
            _ => FilterType::Bilinear,
        };
        let bitmap = BitmapTexture::new(image.width, image.height, n_channels, data, filter, wrap_s, t.transform)
            .map_err(|e| self.err(ErrorKind::Invalid, format!("texture {}: {}", t.index, e.0)))?
            .with_uv_set(uv_set);
        let tex = Texture::Bitmap(Arc::new(bitmap));
        self.textures.insert(key, tex.clone());
        Ok(tex)
    }
}
