//! Wavefront OBJ files as whole scenes (`lightpath render model.obj`), through `tobj`, with their
//! MTL materials. (An OBJ *shape* inside a Mitsuba scene is read by `mesh::obj` instead.)
//!
//! Every object or group becomes a shape per material. MTL parameters map onto lightpath's
//! BSDFs by the first rule that applies:
//! 1. `Ke` > 0: an area light of radiance `Ke` on the front faces, over a diffuse `Kd` surface;
//! 2. `d` < 1, `illum` 4, 6, 7 or 9, or a transmission filter `Tf` > 0 on a surface without
//!    `Kd` (exporters write `Tf 1 1 1` on opaque materials too): glass, a dielectric of η = `Ni`
//!    (default 1.5), smooth when `Ns` ≥ 1000, otherwise rough;
//! 3. `Ks` > 0 with `illum` 3 or 5 (ray-traced reflection) or without `Kd`: a mirror-like metal
//!    reflecting `Ks` (Mitsuba's `none` conductor, F = 1; `Kd` is dropped), smooth when
//!    `Ns` ≥ 1000, otherwise rough;
//! 4. `Ks` > 0: a rough plastic, diffuse `Kd` (or `map_Kd`) under a coating reflecting `Ks`,
//!    η = `Ni` (default 1.5);
//! 5. otherwise diffuse `Kd` (or `map_Kd`), default 0.5.
//!
//! `map_Ks` textures the specular reflectance of rules 3 and 4 (and counts as `Ks` > 0).
//! `bump` / `map_bump` is a height field in scene units (× `-bm`), Mitsuba's `bumpmap`; `norm`
//! and a `map_bump` image of unit vectors are tangent-space normal maps (`surface_relief`).
//! `map_d` makes the surface a cut-out: the mask BSDF with the texture's opacity. Texture
//! statements take MTL's `-s`, `-o`, `-clamp`, `-bm` and `-imfchan` options (see
//! `parse_statement`). `map_Ns` and `map_Ka` are ignored with a warning.
//!
//! Rough lobes use GGX with α = √(2 / (`Ns` + 2)), the Beckmann roughness whose distribution
//! matches a Phong lobe of exponent `Ns` (Walter et al. 2007, §5.2). Surfaces act on both sides
//! (`MaterialDesc::either_side`): OBJ has no notion of a back face. Texture coordinates are flipped (v → 1 − v) as Mitsuba
//! does. There is no camera: the bounds are framed from +Z. Without emitters the scene is lit
//! by a uniform white environment, with a warning.

use crate::error::{ErrorKind, LoadError, Location, Result};
use glam::{Vec2, Vec3};
use lightpath::bsdf::microfacet::{Masking, MicrofacetKind};
use lightpath::bsdf::{ConductorDesc, DielectricDesc, RoughConductorDesc, RoughDielectricDesc, RoughPlasticDesc};
use lightpath::color::Rgb;
use lightpath::geometry::TriangleMesh;
use lightpath::math::Aabb;
use lightpath::scene::{
    BsdfDesc, IntegratorDesc, LightDesc, MaterialDesc, Parameterization, SamplerDesc, SceneDesc, ShapeDesc,
};
use lightpath::texture::{BitmapTexture, FilterType, Texture, UvTransform, WrapMode};
use std::path::Path;
use std::sync::Arc;

/// Phong exponents from which a lobe is treated as a perfect mirror.
const SMOOTH_NS: f32 = 1000.0;

/// Loads an OBJ file and its MTL libraries as a scene.
pub fn load_obj_scene(path: &Path) -> Result<crate::LoadedScene> {
    let file = Location::file(path);
    let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
    let (models, materials) = tobj::load_obj(path, &options).map_err(|e| {
        let kind = if matches!(e, tobj::LoadError::OpenFileFailed | tobj::LoadError::ReadError) {
            ErrorKind::Io
        } else {
            ErrorKind::Parse
        };
        LoadError::new(kind, Some(file.clone()), format!("OBJ: {e}"))
    })?;
    let mut warnings = Vec::new();
    let materials = materials.unwrap_or_else(|e| {
        warnings.push(format!("{}: material library: {e}; using diffuse grey", path.display()));
        Vec::new()
    });
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut shapes = Vec::new();
    for model in &models {
        let m = &model.mesh;
        let positions: Vec<Vec3> = m.positions.chunks_exact(3).map(|p| Vec3::new(p[0], p[1], p[2])).collect();
        let normals = (m.normals.len() == m.positions.len() && !m.normals.is_empty())
            .then(|| m.normals.chunks_exact(3).map(|n| Vec3::new(n[0], n[1], n[2])).collect());
        let uvs = (m.texcoords.len() / 2 == positions.len() && !m.texcoords.is_empty())
            .then(|| m.texcoords.chunks_exact(2).map(|t| Vec2::new(t[0], 1.0 - t[1])).collect());
        let indices: Vec<[u32; 3]> = m.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
        if indices.is_empty() {
            continue;
        }
        let mtl = m.material_id.and_then(|i| materials.get(i));
        let (material, emission) = match mtl {
            Some(mtl) => map_material(mtl, dir, &mut warnings)?,
            None => (MaterialDesc::two_sided(BsdfDesc::Diffuse { reflectance: Texture::value(0.5) }), None),
        };
        shapes.push(ShapeDesc {
            parameterization: Parameterization::Mesh,
            name: format!("{}: {}", path.display(), model.name),
            mesh: TriangleMesh { positions, normals, uvs, indices, ..Default::default() },
            material,
            emission,
            two_sided_emission: false,
            media: lightpath::medium::MediumBoundary::None,
        });
    }
    let bounds = shapes.iter().fold(Aabb::EMPTY, |b, s: &ShapeDesc| {
        s.mesh.positions.iter().fold(b, |b, &p| if p.is_finite() { b.grow(p) } else { b })
    });
    let (camera, film) = crate::gltf::framing_camera(&bounds);
    let mut lights = Vec::new();
    if shapes.iter().all(|s| s.emission.is_none()) {
        warnings.push(format!(
            "{}: the scene has no lights; it is lit by a uniform white environment (add one with --env)",
            path.display()
        ));
        lights.push(LightDesc::Constant { radiance: Rgb::WHITE });
    }
    let desc = SceneDesc {
        camera,
        film,
        integrator: IntegratorDesc::default(),
        sampler: SamplerDesc::default(),
        shapes,
        groups: Vec::new(),
        instances: Vec::new(),
        lights,
        curves: Vec::new(),
    };
    Ok(crate::LoadedScene { desc, warnings })
}

fn rgb(v: Option<[f32; 3]>) -> Rgb {
    v.map_or(Rgb::BLACK, |[r, g, b]| Rgb::new(r, g, b))
}

/// The BSDF and emission an MTL material maps onto (the rules in the module header).
fn map_material(m: &tobj::Material, dir: &Path, warnings: &mut Vec<String>) -> Result<(MaterialDesc, Option<Texture>)> {
    let kd = rgb(m.diffuse);
    let ks = rgb(m.specular);
    let ke = rgb(m.emissive);
    let tf = m
        .unknown_param
        .get("Tf")
        .map(|s| s.split_whitespace().filter_map(|v| v.parse::<f32>().ok()).fold(0f32, f32::max));
    let ns = m.shininess.unwrap_or(0.0).max(0.0);
    let eta = m.optical_density.filter(|&n| n > 0.0).unwrap_or(1.5);
    let alpha = (2.0 / (ns + 2.0)).sqrt();
    let smooth = ns >= SMOOTH_NS;
    let diffuse = match &m.diffuse_texture {
        Some(statement) => colour_texture(statement, dir, &m.name, warnings)?,
        None if m.diffuse.is_some() => Texture::Constant(kd),
        None => Texture::value(if ks.is_black() && m.specular_texture.is_none() { 0.5 } else { 0.0 }),
    };
    let specular = match &m.specular_texture {
        Some(statement) => colour_texture(statement, dir, &m.name, warnings)?,
        None => Texture::Constant(ks),
    };
    let has_specular = !ks.is_black() || m.specular_texture.is_some();
    let has_diffuse = m.diffuse_texture.is_some() || !kd.is_black();
    let transmissive = m.dissolve.is_some_and(|d| d < 1.0)
        || (tf.is_some_and(|t| t > 0.0) && !has_diffuse)
        || matches!(m.illumination_model, Some(4 | 6 | 7 | 9));
    let mirror = has_specular && (matches!(m.illumination_model, Some(3 | 5)) || !has_diffuse);
    let bsdf = if !ke.is_black() {
        BsdfDesc::Diffuse { reflectance: diffuse }
    } else if transmissive {
        if smooth {
            BsdfDesc::Dielectric(DielectricDesc { int_ior: eta, ext_ior: 1.0, ..Default::default() })
        } else {
            let a = Texture::value(alpha);
            BsdfDesc::RoughDielectric(RoughDielectricDesc {
                distribution: MicrofacetKind::Ggx,
                alpha_u: a.clone(),
                alpha_v: a,
                int_ior: eta,
                ext_ior: 1.0,
                specular_reflectance: Texture::value(1.0),
                specular_transmittance: Texture::value(1.0),
                masking: Masking::Separable,
                dispersion: None,
            })
        }
    } else if mirror {
        let ([er, eg, eb], [kr, kg, kb]) = lightpath::bsdf::conductor_presets::CONDUCTOR_NONE;
        let (eta, k) = (Texture::Constant(Rgb::new(er, eg, eb)), Texture::Constant(Rgb::new(kr, kg, kb)));
        if smooth {
            BsdfDesc::Conductor(ConductorDesc { eta, k, specular_reflectance: specular })
        } else {
            let a = Texture::value(alpha);
            BsdfDesc::RoughConductor(RoughConductorDesc {
                distribution: MicrofacetKind::Ggx,
                alpha_u: a.clone(),
                alpha_v: a,
                eta,
                k,
                specular_reflectance: specular,
                masking: Masking::Separable,
            })
        }
    } else if has_specular {
        BsdfDesc::RoughPlastic(RoughPlasticDesc::new(diffuse, specular, MicrofacetKind::Ggx, alpha, eta, false))
    } else {
        BsdfDesc::Diffuse { reflectance: diffuse }
    };
    // `bump` (a height field) or `norm` (a tangent-space normal map) perturbs the shading normal.
    let bsdf = match (&m.normal_texture, m.unknown_param.get("norm")) {
        (Some(statement), _) => surface_relief(statement, dir, bsdf, &m.name, warnings)?,
        (None, Some(statement)) => {
            let map = parse_statement(statement, &m.name, warnings);
            let img = crate::bitmap::load(&map.path(dir), true, &map.loc(dir))?;
            let normalmap = map.texture(img.width, img.height, img.channels, img.data, dir)?;
            BsdfDesc::NormalMap { normalmap, bsdf: Box::new(bsdf) }
        }
        (None, None) => bsdf,
    };
    // `map_d`: the opacity of a cut-out (leaves, fences), the mask's stochastic opacity.
    let bsdf = match &m.dissolve_texture {
        Some(statement) => {
            let map = parse_statement(statement, &m.name, warnings);
            let img = crate::bitmap::load(&map.path(dir), true, &map.loc(dir))?;
            let data = map.channel.unwrap_or(Channel::Matte).select(&img);
            let opacity = map.texture(img.width, img.height, 1, data, dir)?;
            BsdfDesc::Mask { opacity, material: Box::new(MaterialDesc::one_sided(bsdf)) }
        }
        None => bsdf,
    };
    if m.shininess_texture.is_some() || m.ambient_texture.is_some() {
        warnings.push(format!("material {}: map_Ns and map_Ka are not supported and are ignored", m.name));
    }
    Ok((MaterialDesc::either_side(bsdf), (!ke.is_black()).then_some(Texture::Constant(ke))))
}

/// An MTL `bump` / `map_bump` statement over `bsdf`: a height field (bump mapping, heights =
/// texture × `-bm`, default 1, in scene units along the normal, as MTL's specification and
/// Mitsuba's `bumpmap` read them), from the channel `-imfchan` names (default the grey value).
/// Many exporters (Blender's among them) write tangent-space normal maps as `map_Bump`, and
/// their importers read them back as normal maps; an RGB image that decodes as one (see
/// [`is_normal_map`]) is read so, with a warning.
fn surface_relief(
    statement: &str,
    dir: &Path,
    bsdf: BsdfDesc,
    material: &str,
    warnings: &mut Vec<String>,
) -> Result<BsdfDesc> {
    let map = parse_statement(statement, material, warnings);
    let img = crate::bitmap::load(&map.path(dir), true, &map.loc(dir))?;
    if img.channels == 3 && map.channel.is_none() && is_normal_map(&img.data) {
        warnings.push(format!(
            "material {material}: the bump map {} holds unit vectors; it is read as a tangent-space normal map",
            map.name
        ));
        let normalmap = map.texture(img.width, img.height, 3, img.data, dir)?;
        return Ok(BsdfDesc::NormalMap { normalmap, bsdf: Box::new(bsdf) });
    }
    let data = map.channel.unwrap_or(Channel::Grey).select(&img);
    let texture = map.texture(img.width, img.height, 1, data, dir)?;
    Ok(BsdfDesc::BumpMap { texture, scale: map.bump_multiplier, bsdf: Box::new(bsdf) })
}

/// Whether linear RGB values encode tangent-space normals (n = 2·rgb − 1): at least 90% of the
/// texels decode to a vector of length 1 ± 0.15, and blue (the normal's own axis) exceeds the
/// mean of red and green by more than 0.2 on average (0.5 for a flat map). A grey height field
/// fails the second test, whatever its values.
fn is_normal_map(rgb: &[f32]) -> bool {
    let texels = rgb.len() / 3;
    let (mut unit, mut blue_excess) = (0usize, 0f64);
    for c in rgb.chunks_exact(3) {
        let v = Vec3::new(c[0], c[1], c[2]) * 2.0 - Vec3::ONE;
        unit += usize::from((v.length() - 1.0).abs() <= 0.15);
        blue_excess += (c[2] - 0.5 * (c[0] + c[1])) as f64;
    }
    texels > 0 && unit * 10 >= texels * 9 && blue_excess > 0.2 * texels as f64
}

/// A colour texture statement (`map_Kd`, `map_Ks`): RGB, sRGB-decoded.
fn colour_texture(statement: &str, dir: &Path, material: &str, warnings: &mut Vec<String>) -> Result<Texture> {
    let map = parse_statement(statement, material, warnings);
    let img = crate::bitmap::load(&map.path(dir), false, &map.loc(dir))?;
    map.texture(img.width, img.height, img.channels, img.data, dir)
}

/// The image channel a scalar texture reads (MTL's `-imfchan`).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Channel {
    /// `r`, `g` or `b`: one colour channel.
    Colour(usize),
    /// `l`: the grey value (RGB averaged).
    Grey,
    /// `m` (matte): the alpha channel where the image has one, else the grey value.
    Matte,
}

impl Channel {
    /// The channel's values of a decoded image.
    fn select(self, img: &crate::bitmap::Decoded) -> Vec<f32> {
        match (self, &img.alpha) {
            (Channel::Matte, Some(alpha)) => alpha.clone(),
            (_, _) if img.channels == 1 => img.data.clone(),
            (Channel::Colour(i), _) => img.data.chunks_exact(3).map(|c| c[i]).collect(),
            (Channel::Grey | Channel::Matte, _) => {
                img.data.chunks_exact(3).map(|c| (c[0] + c[1] + c[2]) / 3.0).collect()
            }
        }
    }
}

/// A parsed MTL texture statement: the file name and the options lightpath applies.
struct Statement {
    name: String,
    scale: [f32; 2],
    offset: [f32; 2],
    wrap: WrapMode,
    /// `-bm`: the bump multiplier.
    bump_multiplier: f32,
    /// `-imfchan`, where given.
    channel: Option<Channel>,
}

impl Statement {
    fn path(&self, dir: &Path) -> std::path::PathBuf {
        dir.join(self.name.replace('\\', "/"))
    }

    fn loc(&self, dir: &Path) -> Location {
        Location::file(self.path(dir))
    }

    /// The bitmap texture of decoded values, with the statement's uv transform and wrapping.
    fn texture(&self, width: u32, height: u32, channels: usize, data: Vec<f32>, dir: &Path) -> Result<Texture> {
        let [s, t] = self.scale;
        let [o, p] = self.offset;
        // MTL's u' = s·u + o and v' likewise, in OBJ's v, which lightpath stores as 1 − v.
        let to_uv = UvTransform { rows: [[s, 0.0, o], [0.0, t, 1.0 - t - p]] };
        let b = BitmapTexture::new(width, height, channels, data, FilterType::Bilinear, self.wrap, to_uv)
            .map_err(|e| LoadError::new(ErrorKind::Invalid, Some(self.loc(dir)), e.0))?;
        Ok(Texture::Bitmap(Arc::new(b)))
    }
}

/// A texture statement of an MTL file: options, then the file name (which may hold spaces,
/// and `\` as a separator). `-s` and `-o` (scale and offset of u and v), `-clamp on`, `-bm`
/// and `-imfchan` are read; the others are skipped with a warning.
fn parse_statement(statement: &str, material: &str, warnings: &mut Vec<String>) -> Statement {
    let mut words = statement.split_whitespace().peekable();
    let mut map = Statement {
        name: String::new(),
        scale: [1.0; 2],
        offset: [0.0; 2],
        wrap: WrapMode::Repeat,
        bump_multiplier: 1.0,
        channel: None,
    };
    let numbers = |words: &mut std::iter::Peekable<std::str::SplitWhitespace>, most: usize| {
        let mut v = Vec::new();
        while v.len() < most {
            match words.peek().and_then(|w| w.parse::<f32>().ok()) {
                Some(x) => {
                    v.push(x);
                    words.next();
                }
                None => break,
            }
        }
        v
    };
    while let Some(option) = words.peek().filter(|w| w.starts_with('-')).map(|w| w.to_string()) {
        words.next();
        match option.as_str() {
            "-s" | "-o" => {
                let v = numbers(&mut words, 3);
                let target = if option == "-s" { &mut map.scale } else { &mut map.offset };
                for (t, x) in target.iter_mut().zip(&v) {
                    *t = *x;
                }
            }
            "-clamp" => {
                if words.next() == Some("on") {
                    map.wrap = WrapMode::Clamp;
                }
            }
            "-bm" => match numbers(&mut words, 1).first() {
                Some(&bm) => map.bump_multiplier = bm,
                None => warnings.push(format!("material {material}: -bm without a number is ignored")),
            },
            "-imfchan" => {
                map.channel = match words.next() {
                    Some("r") => Some(Channel::Colour(0)),
                    Some("g") => Some(Channel::Colour(1)),
                    Some("b") => Some(Channel::Colour(2)),
                    Some("l") => Some(Channel::Grey),
                    Some("m") => Some(Channel::Matte),
                    other => {
                        let other = other.unwrap_or("");
                        warnings.push(format!("material {material}: -imfchan {other} is not supported and is ignored"));
                        None
                    }
                }
            }
            "-t" | "-mm" => {
                numbers(&mut words, 3);
                warnings.push(format!("material {material}: texture option {option} is ignored"));
            }
            _ => {
                // -blendu, -blendv, -boost, -cc, -texres, -type: one argument.
                words.next();
                warnings.push(format!("material {material}: texture option {option} is ignored"));
            }
        }
    }
    map.name = words.collect::<Vec<_>>().join(" ");
    map
}
