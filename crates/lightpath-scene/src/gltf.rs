//! glTF 2.0 scenes (`.gltf` with external or embedded buffers, `.glb`), through the `gltf`
//! crate.
//!
//! What is read, and how it maps onto lightpath (the rest gives one warning line each):
//! - the default scene's node hierarchy (TRS or matrix transforms, composed parent first);
//! - mesh primitives in triangle, strip and fan modes, indexed or not (points and lines are
//!   skipped); positions, normals and the texture-coordinate set the base colour uses;
//! - metallic–roughness materials on the principled BSDF: base colour, metallic and
//!   roughness factors and textures (glTF's roughness is perceptual, α = roughness², as in
//!   the principled BSDF; metallic is the texture's blue channel, roughness its green),
//!   `KHR_materials_ior` as η (default 1.5, glTF's F0 = 0.04), `KHR_materials_transmission`
//!   as the principled BSDF's specular transmission, normal textures (with their
//!   scale) through the normal-map BSDF, `doubleSided` as a two-sided
//!   material (otherwise black from behind, Mitsuba's rule for one-sided surfaces); texture
//!   samplers' wrap and filter modes and `KHR_texture_transform`;
//! - emission (`emissiveFactor` × `KHR_materials_emissive_strength`, times the emissive
//!   texture where there is one) as an area light on the front faces;
//! - `KHR_lights_punctual` in the spec's photometric units, converted to radiometric ones with
//!   683 lm/W (the luminous efficacy at 555 nm, the factor Blender's glTF importer uses):
//!   point and spot intensity in cd → W/sr, directional illuminance in lux → W/m². Spot cones
//!   map onto Mitsuba's spot (cutoff = outer angle, beam width = inner angle), whose falloff
//!   between them differs from glTF's suggested one; `range` is ignored (no physical light
//!   has one);
//! - cameras, perspective and orthographic (the first one met in the node hierarchy, or the
//!   one `camera` picks); without one, a view of the scene's bounds from +Z.
//!
//! A scene with no punctual light and no surface of constant emission (textured emission is
//! decoration, such as glowing labels) is lit by a uniform white environment, with a warning.

use crate::error::{ErrorKind, LoadError, Location, Result};
use glam::{Mat3, Mat4, Vec2, Vec3};
use lightpath::bsdf::PrincipledDesc;
use lightpath::color::Rgb;
use lightpath::geometry::TriangleMesh;
use lightpath::math::{look_at, Aabb};
use lightpath::scene::{
    BsdfDesc, CameraDesc, FilmDesc, FilterDesc, FovAxis, IntegratorDesc, LightDesc, MaterialDesc, Parameterization,
    Projection, SamplerDesc, SceneDesc, ShapeDesc,
};
use lightpath::texture::{srgb_to_linear, BitmapTexture, FilterType, Texture, UvTransform, WrapMode};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// Extensions this loader interprets.
const SUPPORTED_EXTENSIONS: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_transmission",
    "KHR_texture_transform",
];

/// Lumens per watt at 555 nm: glTF lights are photometric, lightpath's radiometric.
const LUMENS_PER_WATT: f32 = 683.0;

/// Loads a glTF 2.0 file. `camera` picks a camera by its index in the file's camera list.
pub fn load_gltf(path: &Path, camera: Option<usize>) -> Result<crate::LoadedScene> {
    let file = Location::file(path);
    let (doc, buffers, images) = gltf::import(path).map_err(|e| {
        let kind = match e {
            gltf::Error::Io(_) => ErrorKind::Io,
            _ => ErrorKind::Parse,
        };
        LoadError::new(kind, Some(file.clone()), format!("glTF: {e}"))
    })?;
    let mut loader =
        Loader { path, doc: &doc, buffers: &buffers, images: &images, warnings: Vec::new(), textures: HashMap::new() };
    loader.check_extensions()?;
    loader.load(camera)
}

struct Loader<'a> {
    path: &'a Path,
    doc: &'a gltf::Document,
    buffers: &'a [gltf::buffer::Data],
    images: &'a [gltf::image::Data],
    warnings: Vec<String>,
    /// Decoded textures by (texture index, which channels, factor bits).
    textures: HashMap<(usize, Channels, [u32; 3]), Texture>,
}

/// Which part of a texture a parameter reads, and how it is decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Channels {
    /// RGB colour in sRGB encoding (base colour, emission).
    SrgbColor,
    /// One linear channel (0 = red, 1 = green, 2 = blue).
    Linear(usize),
    /// A tangent-space normal map, re-encoded as `(n·(s, s, 1) + 1)/2` for the normal map
    /// scale `s` (the factor's first value), so the normal-map BSDF decodes the scaled normal.
    ScaledNormal,
}

/// A camera found in the node hierarchy, in world space.
struct FoundCamera {
    index: usize,
    world: Mat4,
}

impl Loader<'_> {
    fn location(&self) -> Location {
        Location::file(self.path)
    }

    fn err(&self, kind: ErrorKind, message: impl Into<String>) -> LoadError {
        LoadError::new(kind, Some(self.location()), message)
    }

    fn warn(&mut self, message: impl AsRef<str>) {
        self.warnings.push(format!("{}: {}", self.path.display(), message.as_ref()));
    }

    fn check_extensions(&mut self) -> Result<()> {
        for ext in self.doc.extensions_required() {
            if !SUPPORTED_EXTENSIONS.contains(&ext) {
                return Err(self.err(
                    ErrorKind::Unsupported,
                    format!(
                        "required glTF extension {ext} is not supported (supported: {})",
                        SUPPORTED_EXTENSIONS.join(", ")
                    ),
                ));
            }
        }
        let unsupported: Vec<String> =
            self.doc.extensions_used().filter(|e| !SUPPORTED_EXTENSIONS.contains(e)).map(str::to_string).collect();
        for ext in unsupported {
            self.warn(format!("glTF extension {ext} is not supported and is ignored"));
        }
        Ok(())
    }

    fn load(mut self, camera_pick: Option<usize>) -> Result<crate::LoadedScene> {
        let scene = self
            .doc
            .default_scene()
            .or_else(|| self.doc.scenes().next())
            .ok_or_else(|| self.err(ErrorKind::Invalid, "the glTF file has no scene"))?;
        let (mut shapes, mut lights, mut cameras) = (Vec::new(), Vec::new(), Vec::new());
        let mut stack: Vec<(gltf::Node, Mat4)> = scene.nodes().map(|n| (n, Mat4::IDENTITY)).collect();
        stack.reverse();
        while let Some((node, parent)) = stack.pop() {
            let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
            if let Some(mesh) = node.mesh() {
                self.mesh(&mesh, &world, &node, &mut shapes)?;
            }
            if let Some(cam) = node.camera() {
                cameras.push(FoundCamera { index: cam.index(), world });
            }
            if let Some(light) = node.light() {
                lights.push(self.light(&light, &world));
            }
            let children: Vec<_> = node.children().map(|c| (c, world)).collect();
            stack.extend(children.into_iter().rev());
        }
        let bounds = shapes.iter().fold(Aabb::EMPTY, |b, s: &ShapeDesc| {
            s.mesh.positions.iter().fold(b, |b, &p| if p.is_finite() { b.grow(p) } else { b })
        });
        let (camera, film) = self.camera(&cameras, camera_pick, &bounds)?;
        // glTF files rarely carry their lighting (viewers add an environment). Surfaces of
        // constant emission are meant as lights (a Cornell box's lamp); textured emission is
        // decoration (glowing labels, dials), so a scene with only that gets the sky too.
        let lamps = shapes.iter().any(|s| matches!(s.emission, Some(Texture::Constant(_))));
        if lights.is_empty() && !lamps {
            self.warn("the scene has no lamps; it is lit by a uniform white environment (add one with --env)");
            lights.push(LightDesc::Constant { radiance: Rgb::WHITE });
        } else if lights.is_empty() {
            // glTF viewers light models with an environment; the file itself rarely has one.
            self.warn("the scene's only lights are its emissive surfaces (add an environment with --env)");
        }
        let desc = SceneDesc {
            camera,
            film,
            integrator: IntegratorDesc::default(),
            sampler: SamplerDesc { kind: lightpath::scene::SamplerKind::default(), spp: 64, seed: 0 },
            shapes,
            lights,
        };
        Ok(crate::LoadedScene { desc, warnings: self.warnings })
    }

    fn mesh(&mut self, mesh: &gltf::Mesh, world: &Mat4, node: &gltf::Node, out: &mut Vec<ShapeDesc>) -> Result<()> {
        let normal_matrix = Mat3::from_mat4(*world).inverse().transpose();
        let flips = world.determinant() < 0.0;
        for (pi, prim) in mesh.primitives().enumerate() {
            let name = format!(
                "{}: mesh {} ({}) primitive {pi}",
                self.path.display(),
                mesh.index(),
                mesh.name().or(node.name()).unwrap_or("unnamed")
            );
            let reader = prim.reader(|b| self.buffers.get(b.index()).map(|d| &d.0[..]));
            let Some(positions) = reader.read_positions() else {
                self.warn(format!("{name} has no positions and is skipped"));
                continue;
            };
            let positions: Vec<Vec3> = positions.map(|p| world.transform_point3(Vec3::from(p))).collect();
            let n = positions.len() as u32;
            let indices: Vec<u32> = match reader.read_indices() {
                Some(i) => i.into_u32().collect(),
                None => (0..n).collect(),
            };
            if let Some(&bad) = indices.iter().find(|&&i| i >= n) {
                return Err(
                    self.err(ErrorKind::Invalid, format!("{name}: vertex index {bad} out of range ({n} vertices)"))
                );
            }
            let mut tris: Vec<[u32; 3]> = match prim.mode() {
                gltf::mesh::Mode::Triangles => indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
                // Strips alternate winding so that every triangle keeps the first one's.
                gltf::mesh::Mode::TriangleStrip => (2..indices.len())
                    .map(|i| {
                        let (a, b, c) = (indices[i - 2], indices[i - 1], indices[i]);
                        if i % 2 == 0 {
                            [a, b, c]
                        } else {
                            [b, a, c]
                        }
                    })
                    .collect(),
                gltf::mesh::Mode::TriangleFan => {
                    (2..indices.len()).map(|i| [indices[0], indices[i - 1], indices[i]]).collect()
                }
                mode => {
                    self.warn(format!("{name}: {mode:?} primitives are not rendered and are skipped"));
                    continue;
                }
            };
            if flips {
                // A mirroring transform turns counter-clockwise winding clockwise: restore it,
                // so the geometric normal (and with it emission) faces the way glTF says.
                tris.iter_mut().for_each(|t| t.swap(1, 2));
            }
            let normals = reader
                .read_normals()
                .map(|ns| ns.map(|v| (normal_matrix * Vec3::from(v)).normalize_or_zero()).collect::<Vec<_>>());
            let material = prim.material();
            let pbr = material.pbr_metallic_roughness();
            let uv_set = pbr.base_color_texture().map_or(0, |t| t.tex_coord());
            let uvs = reader.read_tex_coords(uv_set).map(|t| t.into_f32().map(Vec2::from).collect::<Vec<_>>());
            let (material_desc, emission) = self.material(&material)?;
            if let (Some(uvs), true) = (&uvs, material.normal_texture().is_some()) {
                // glTF's v runs down the image, so a front-facing triangle with unmirrored
                // texture coordinates is clockwise in uv; a counter-clockwise one is mirrored.
                let mirrored = tris.iter().any(|t| {
                    let [a, b, c] = t.map(|i| uvs[i as usize]);
                    (b - a).perp_dot(c - a) > 0.0
                });
                if mirrored {
                    self.warn(format!(
                        "{name}: the normal map meets mirrored texture coordinates, where its bitangent should flip (glTF tangents' handedness is not read yet)"
                    ));
                }
            }
            out.push(ShapeDesc {
                parameterization: Parameterization::Mesh,
                name,
                mesh: TriangleMesh { positions, normals, uvs, indices: tris, ..Default::default() },
                material: material_desc,
                emission,
            });
        }
        Ok(())
    }

    /// The material of a primitive, and its emitted radiance.
    fn material(&mut self, m: &gltf::Material) -> Result<(MaterialDesc, Option<Texture>)> {
        let pbr = m.pbr_metallic_roughness();
        let [r, g, b, _alpha] = pbr.base_color_factor();
        let base_color = match pbr.base_color_texture() {
            Some(t) => self.texture(&t.texture(), t.texture_transform(), Channels::SrgbColor, [r, g, b])?,
            None => Texture::Constant(Rgb::new(r, g, b)),
        };
        let (metallic, roughness) = match pbr.metallic_roughness_texture() {
            Some(t) => (
                self.texture(&t.texture(), t.texture_transform(), Channels::Linear(2), [pbr.metallic_factor(); 3])?,
                self.texture(&t.texture(), t.texture_transform(), Channels::Linear(1), [pbr.roughness_factor(); 3])?,
            ),
            None => (Texture::value(pbr.metallic_factor()), Texture::value(pbr.roughness_factor())),
        };
        if m.alpha_mode() != gltf::material::AlphaMode::Opaque {
            self.warn(format!(
                "material {}: alphaMode {:?} is rendered opaque (no opacity yet)",
                m.name().unwrap_or("unnamed"),
                m.alpha_mode()
            ));
        }
        let eta = m.ior().unwrap_or(1.5);
        // KHR_materials_transmission: the share of the dielectric base that transmits, which
        // is the principled BSDF's specular transmission (thin-walled volumes are not read).
        let spec_trans = match m.transmission() {
            Some(t) => match t.transmission_texture() {
                Some(tex) => self.texture(&tex.texture(), None, Channels::Linear(0), [t.transmission_factor(); 3])?,
                None => Texture::value(t.transmission_factor()),
            },
            None => Texture::value(0.0),
        };
        let mut bsdf = BsdfDesc::Principled(PrincipledDesc {
            base_color,
            metallic,
            roughness,
            eta,
            spec_trans,
            ..PrincipledDesc::mitsuba_default()
        });
        if let Some(n) = m.normal_texture() {
            // glTF's tangent space has +X along +u and +Y toward the image's top, that is
            // along −v, as glTF's v runs down the image. Mitsuba's normal-map frame is
            // (∂p/∂u, n × ∂p/∂u, n), whose second axis is the same −v direction, so the
            // texture is used as it is. Tangents are taken from the uv parameterisation
            // (glTF's TANGENT attribute is not read yet).
            if n.tex_coord() != 0 {
                self.warn(format!(
                    "material {}: normal texture on UV set {} uses set 0",
                    m.name().unwrap_or("unnamed"),
                    n.tex_coord()
                ));
            }
            let normals = self.texture(&n.texture(), None, Channels::ScaledNormal, [n.scale(); 3])?;
            bsdf = BsdfDesc::NormalMap { normalmap: normals, bsdf: Box::new(bsdf) };
        }
        let material = if m.double_sided() { MaterialDesc::two_sided(bsdf) } else { MaterialDesc::one_sided(bsdf) };

        let strength = m.emissive_strength().unwrap_or(1.0);
        let [er, eg, eb] = m.emissive_factor().map(|v| v * strength);
        let emission = match m.emissive_texture() {
            _ if [er, eg, eb] == [0.0; 3] => None,
            Some(t) => Some(self.texture(&t.texture(), t.texture_transform(), Channels::SrgbColor, [er, eg, eb])?),
            None => Some(Texture::Constant(Rgb::new(er, eg, eb))),
        };
        Ok((material, emission))
    }

    /// A texture's channels times `factor`, decoded once per combination.
    fn texture(
        &mut self,
        t: &gltf::Texture,
        transform: Option<gltf::texture::TextureTransform>,
        channels: Channels,
        factor: [f32; 3],
    ) -> Result<Texture> {
        let key = (t.index(), channels, factor.map(f32::to_bits));
        if transform.is_none() {
            if let Some(tex) = self.textures.get(&key) {
                return Ok(tex.clone());
            }
        }
        let image = self
            .images
            .get(t.source().index())
            .ok_or_else(|| self.err(ErrorKind::Invalid, format!("texture {} has no image", t.index())))?;
        let stride = match image.format {
            gltf::image::Format::R8 => 1,
            gltf::image::Format::R8G8 => 2,
            gltf::image::Format::R8G8B8 => 3,
            gltf::image::Format::R8G8B8A8 => 4,
            other => {
                return Err(self.err(
                    ErrorKind::Unsupported,
                    format!("texture {}: image format {other:?} is not supported (8-bit images only)", t.index()),
                ))
            }
        };
        let texel = |i: usize, c: usize| image.pixels[i * stride + c.min(stride - 1)] as f32 / 255.0;
        let count = image.width as usize * image.height as usize;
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
        };
        let sampler = t.sampler();
        let wrap = |w: gltf::texture::WrappingMode| match w {
            gltf::texture::WrappingMode::ClampToEdge => WrapMode::Clamp,
            gltf::texture::WrappingMode::MirroredRepeat => WrapMode::Mirror,
            gltf::texture::WrappingMode::Repeat => WrapMode::Repeat,
        };
        let (wrap_s, wrap_t) = (wrap(sampler.wrap_s()), wrap(sampler.wrap_t()));
        if wrap_s != wrap_t {
            self.warn(format!("texture {}: different wrap modes per axis; using the u axis' for both", t.index()));
        }
        let filter = match sampler.mag_filter() {
            Some(gltf::texture::MagFilter::Nearest) => FilterType::Nearest,
            _ => FilterType::Bilinear,
        };
        let to_uv = match &transform {
            // KHR_texture_transform: uv' = T·R·S·uv, with R rotating by −rotation (the spec's
            // matrix [[cos, sin], [−sin, cos]]).
            Some(tr) => {
                let ([ox, oy], r, [sx, sy]) = (tr.offset(), tr.rotation(), tr.scale());
                let (s, c) = r.sin_cos();
                UvTransform { rows: [[c * sx, s * sy, ox], [-s * sx, c * sy, oy]] }
            }
            None => UvTransform::IDENTITY,
        };
        if transform.as_ref().is_some_and(|tr| tr.tex_coord().is_some()) {
            self.warn(format!("texture {}: KHR_texture_transform texCoord override is ignored", t.index()));
        }
        let bitmap = BitmapTexture::new(image.width, image.height, n_channels, data, filter, wrap_s, to_uv)
            .map_err(|e| self.err(ErrorKind::Invalid, format!("texture {}: {}", t.index(), e.0)))?;
        let tex = Texture::Bitmap(Arc::new(bitmap));
        if transform.is_none() {
            self.textures.insert(key, tex.clone());
        }
        Ok(tex)
    }

    fn light(&mut self, light: &gltf::khr_lights_punctual::Light, world: &Mat4) -> LightDesc {
        use gltf::khr_lights_punctual::Kind;
        let [r, g, b] = light.color();
        let power = Rgb::new(r, g, b) * (light.intensity() / LUMENS_PER_WATT);
        let position = world.transform_point3(Vec3::ZERO);
        // glTF lights shine along their node's −Z.
        let direction = world.transform_vector3(-Vec3::Z).normalize_or_zero();
        match light.kind() {
            Kind::Point => LightDesc::Point { position, intensity: power },
            Kind::Directional => LightDesc::Directional { direction, irradiance: power },
            Kind::Spot { inner_cone_angle, outer_cone_angle } => {
                // Mitsuba's spot points along its local +Z.
                let to_world = look_at(position, position + direction, any_perpendicular(direction))
                    .unwrap_or(Mat4::from_translation(position));
                LightDesc::Spot {
                    to_world,
                    intensity: power,
                    cutoff_angle: outer_cone_angle.to_degrees(),
                    beam_width: inner_cone_angle.to_degrees().min(outer_cone_angle.to_degrees()),
                    texture: None,
                }
            }
        }
    }

    fn camera(
        &mut self,
        cameras: &[FoundCamera],
        pick: Option<usize>,
        bounds: &Aabb,
    ) -> Result<(CameraDesc, FilmDesc)> {
        let found = match pick {
            Some(i) => Some(cameras.iter().find(|c| c.index == i).ok_or_else(|| {
                self.err(
                    ErrorKind::Invalid,
                    format!(
                        "--camera {i}: the scene's nodes use cameras {:?} (of {} defined)",
                        cameras.iter().map(|c| c.index).collect::<Vec<_>>(),
                        self.doc.cameras().count()
                    ),
                )
            })?),
            None => cameras.first(),
        };
        if pick.is_none() && cameras.len() > 1 {
            self.warn(format!(
                "{} cameras; rendering camera {} (pick another with --camera)",
                cameras.len(),
                cameras[0].index
            ));
        }
        let Some(found) = found else { return Ok(framing_camera(bounds)) };
        let cam = self.doc.cameras().nth(found.index).expect("node camera indices are valid");
        // glTF cameras look along −Z with +X right; Mitsuba's camera space looks along +Z with
        // +X to the image's left: a half turn about Y maps one onto the other.
        let to_world = found.world * Mat4::from_rotation_y(std::f32::consts::PI);
        let (to_world, rigid_scale) = remove_scale(to_world);
        if (rigid_scale - 1.0).abs() > 1e-3 {
            self.warn("camera node transform has a scale; it is ignored");
        }
        Ok(match cam.projection() {
            gltf::camera::Projection::Perspective(p) => {
                let aspect = p.aspect_ratio().unwrap_or(4.0 / 3.0);
                let height = 576;
                let width = ((height as f32 * aspect).round() as u32).max(1);
                let camera = CameraDesc {
                    projection: Projection::Perspective,
                    to_world,
                    fov_degrees: p.yfov().to_degrees(),
                    fov_axis: FovAxis::Y,
                    near_clip: p.znear(),
                    far_clip: p.zfar().unwrap_or(1e7),
                    aperture_radius: 0.0,
                    focus_distance: 1.0,
                };
                (camera, FilmDesc { width, height, filter: FilterDesc::Box })
            }
            gltf::camera::Projection::Orthographic(o) => {
                let (xmag, ymag) = (o.xmag().abs(), o.ymag().abs());
                let height = 576;
                let width = ((height as f32 * xmag / ymag.max(1e-12)).round() as u32).max(1);
                let camera = CameraDesc {
                    projection: Projection::Orthographic,
                    to_world: to_world * Mat4::from_scale(Vec3::new(xmag, xmag, 1.0)),
                    fov_degrees: 0.0,
                    fov_axis: FovAxis::X,
                    near_clip: o.znear(),
                    far_clip: o.zfar(),
                    aperture_radius: 0.0,
                    focus_distance: 1.0,
                };
                (camera, FilmDesc { width, height, filter: FilterDesc::Box })
            }
        })
    }
}

/// A unit vector perpendicular to `d` (any), as an up vector for `look_at`.
fn any_perpendicular(d: Vec3) -> Vec3 {
    if d.x.abs() < 0.9 {
        d.cross(Vec3::X).normalize()
    } else {
        d.cross(Vec3::Y).normalize()
    }
}

/// The rigid part of `m` (rotation and translation) and its mean axis scale.
fn remove_scale(m: Mat4) -> (Mat4, f32) {
    let (scale, rotation, translation) = m.to_scale_rotation_translation();
    let mean = (scale.x.abs() + scale.y.abs() + scale.z.abs()) / 3.0;
    (Mat4::from_rotation_translation(rotation, translation), mean)
}

/// Without a camera: look at the bounds' centre along −Z from +Z, far enough for the bounding
/// sphere to fill a 40° vertical field of view.
pub(crate) fn framing_camera(bounds: &Aabb) -> (CameraDesc, FilmDesc) {
    let (center, radius) = if bounds.is_empty() { (Vec3::ZERO, 1.0) } else { bounds.bounding_sphere() };
    let radius = radius.max(1e-6);
    let fov = 40f32;
    let distance = radius / (fov.to_radians() / 2.0).sin() * 1.05;
    let eye = center + Vec3::Z * distance;
    let to_world = look_at(eye, center, Vec3::Y).expect("the view axis is Z and up is Y");
    let camera = CameraDesc {
        projection: Projection::Perspective,
        to_world,
        fov_degrees: fov,
        fov_axis: FovAxis::Y,
        near_clip: distance * 1e-4,
        far_clip: distance * 10.0,
        aperture_radius: 0.0,
        focus_distance: distance,
    };
    (camera, FilmDesc { width: 768, height: 576, filter: FilterDesc::Box })
}
