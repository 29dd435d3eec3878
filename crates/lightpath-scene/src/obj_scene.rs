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
//! `map_d` makes the surface a cut-out: the mask BSDF with the texture's opacity. Texture
//! statements take MTL's `-s`, `-o` and `-clamp` options (see `map_texture`).
//!
//! Rough lobes use GGX with α = √(2 / (`Ns` + 2)), the Beckmann roughness whose distribution
//! matches a Phong lobe of exponent `Ns` (Walter et al. 2007, §5.2). Surfaces are two-sided:
//! OBJ has no notion of a back face. Texture coordinates are flipped (v → 1 − v) as Mitsuba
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
        Some(statement) => map_texture(statement, dir, false, &m.name, warnings)?,
        None if m.diffuse.is_some() => Texture::Constant(kd),
        None => Texture::value(if ks.is_black() { 0.5 } else { 0.0 }),
    };
    let has_diffuse = m.diffuse_texture.is_some() || !kd.is_black();
    let transmissive = m.dissolve.is_some_and(|d| d < 1.0)
        || (tf.is_some_and(|t| t > 0.0) && !has_diffuse)
        || matches!(m.illumination_model, Some(4 | 6 | 7 | 9));
    let mirror = !ks.is_black() && (matches!(m.illumination_model, Some(3 | 5)) || !has_diffuse);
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
            })
        }
    } else if mirror {
        let ([er, eg, eb], [kr, kg, kb]) = lightpath::bsdf::conductor_presets::CONDUCTOR_NONE;
        let (eta, k) = (Texture::Constant(Rgb::new(er, eg, eb)), Texture::Constant(Rgb::new(kr, kg, kb)));
        if smooth {
            BsdfDesc::Conductor(ConductorDesc { eta, k, specular_reflectance: Texture::Constant(ks) })
        } else {
            let a = Texture::value(alpha);
            BsdfDesc::RoughConductor(RoughConductorDesc {
                distribution: MicrofacetKind::Ggx,
                alpha_u: a.clone(),
                alpha_v: a,
                eta,
                k,
                specular_reflectance: Texture::Constant(ks),
                masking: Masking::Separable,
            })
        }
    } else if !ks.is_black() {
        BsdfDesc::RoughPlastic(RoughPlasticDesc::new(
            diffuse,
            Texture::Constant(ks),
            MicrofacetKind::Ggx,
            alpha,
            eta,
            false,
        ))
    } else {
        BsdfDesc::Diffuse { reflectance: diffuse }
    };
    // `map_d`: the opacity of a cut-out (leaves, fences), the mask's stochastic opacity.
    let bsdf = match &m.dissolve_texture {
        Some(statement) => {
            let opacity = map_texture(statement, dir, true, &m.name, warnings)?;
            BsdfDesc::Mask { opacity, material: Box::new(MaterialDesc::one_sided(bsdf)) }
        }
        None => bsdf,
    };
    for unused in ["bump", "map_bump", "norm", "map_Ks"] {
        if m.unknown_param.contains_key(unused) {
            warnings.push(format!("material {}: {unused} is not supported and is ignored", m.name));
        }
    }
    if m.normal_texture.is_some() || m.specular_texture.is_some() {
        warnings.push(format!("material {}: only map_Kd and map_d textures are read", m.name));
    }
    Ok((MaterialDesc::two_sided(bsdf), (!ke.is_black()).then_some(Texture::Constant(ke))))
}

/// A texture statement of an MTL file: options, then the file name (which may hold spaces,
/// and `\` as a separator). `-s` and `-o` (scale and offset of u and v) and `-clamp on` are
/// applied; the others are skipped with a warning. A scalar texture (`map_d`) is read
/// linearly, as its alpha channel where the image has one, else its grey (RGB averaged);
/// colour textures are sRGB-decoded.
fn map_texture(
    statement: &str,
    dir: &Path,
    scalar: bool,
    material: &str,
    warnings: &mut Vec<String>,
) -> Result<Texture> {
    let mut words = statement.split_whitespace().peekable();
    let (mut scale, mut offset, mut wrap) = ([1.0f32; 2], [0.0f32; 2], WrapMode::Repeat);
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
                let target = if option == "-s" { &mut scale } else { &mut offset };
                for (t, x) in target.iter_mut().zip(&v) {
                    *t = *x;
                }
            }
            "-clamp" => {
                if words.next() == Some("on") {
                    wrap = WrapMode::Clamp;
                }
            }
            "-t" | "-mm" => {
                numbers(&mut words, 3);
                warnings.push(format!("material {material}: texture option {option} is ignored"));
            }
            _ => {
                // -blendu, -blendv, -bm, -boost, -cc, -imfchan, -texres, -type: one argument.
                words.next();
                warnings.push(format!("material {material}: texture option {option} is ignored"));
            }
        }
    }
    let name = words.collect::<Vec<_>>().join(" ");
    let path = dir.join(name.replace('\\', "/"));
    let loc = Location::file(&path);
    let img = crate::bitmap::load(&path, scalar, &loc)?;
    let (channels, data) = match (scalar, img.alpha) {
        (true, Some(alpha)) => (1, alpha),
        (true, None) if img.channels == 3 => {
            (1, img.data.chunks_exact(3).map(|c| (c[0] + c[1] + c[2]) / 3.0).collect())
        }
        _ => (img.channels, img.data),
    };
    // MTL's u' = s·u + o and v' likewise, in OBJ's v, which lightpath stores as 1 − v.
    let to_uv = UvTransform { rows: [[scale[0], 0.0, offset[0]], [0.0, scale[1], 1.0 - scale[1] - offset[1]]] };
    let b = BitmapTexture::new(img.width, img.height, channels, data, FilterType::Bilinear, wrap, to_uv)
        .map_err(|e| LoadError::new(ErrorKind::Invalid, Some(loc), e.0))?;
    Ok(Texture::Bitmap(Arc::new(b)))
}
