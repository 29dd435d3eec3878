//! glTF 2.0 scenes (`.gltf` with external or embedded buffers, `.glb`), through the `gltf`
//! crate.
//!
//! What is read, and how it maps onto lightpath (the rest gives one warning line each):
//! - the default scene's node hierarchy (TRS or matrix transforms, composed parent first); a
//!   mesh that several nodes place is stored once, as a shape group that each node
//!   instances (its emitting primitives, and placements that are not invertible, are copied);
//!   `EXT_mesh_gpu_instancing` places a node's mesh once per instance, by the node's world
//!   transform times the instance's T·R·S (the extension's order), and not by the node alone;
//! - mesh primitives in triangle, strip and fan modes, indexed or not (points and lines are
//!   skipped); positions, normals, `TEXCOORD_0` and `TEXCOORD_1` (each texture reads the set
//!   its `texCoord`, or its `KHR_texture_transform` override, names), and `TANGENT` (xyz and
//!   the handedness w: the normal-map frame is (t, w·(n × t), n), as the spec defines the
//!   bitangent). A normal-mapped primitive without tangents gets MikkTSpace tangents from
//!   its normal texture's uv set (see `tangents`), as the spec asks, so mirrored texture
//!   coordinates work; `COLOR_0` multiplies the base colour and its alpha the material's;
//!   attributes may be stored as `KHR_mesh_quantization`'s 8- and 16-bit integers,
//!   normalised or not (see `accessors`), or compressed by `KHR_draco_mesh_compression`
//!   (see `draco`), or held in buffer views that `EXT_meshopt_compression` or
//!   `KHR_meshopt_compression` compresses (see `meshopt`); an accessor without a buffer
//!   view holds zeros, as the spec defines it;
//! - metallic–roughness materials on the principled BSDF: base colour, metallic and
//!   roughness factors and textures (glTF's roughness is perceptual, α = roughness², as in
//!   the principled BSDF; metallic is the texture's blue channel, roughness its green),
//!   `KHR_materials_ior` as η (default 1.5, glTF's F0 = 0.04), normal textures (with their
//!   scale) through the normal-map BSDF, `doubleSided` as a two-sided material (otherwise
//!   black from behind, Mitsuba's rule for one-sided surfaces; volume boundaries are
//!   one-sided, their back being the inside); texture samplers' wrap and filter modes and
//!   `KHR_texture_transform`; `occlusionTexture` is ignored (the renderer traces occlusion);
//! - `KHR_materials_unlit` as a surface that emits its base colour and reflects nothing (see
//!   `material`'s `unlit`);
//! - `KHR_materials_pbrSpecularGlossiness` in place of metallic–roughness (see
//!   `material`'s `specular_glossiness` for how its model maps onto the principled BSDF);
//! - images in buffer views, data URIs and files, PNG (8- and 16-bit), JPEG,
//!   `EXT_texture_webp`'s WebP and `KHR_texture_basisu`'s KTX2, each extension's image read
//!   over the texture's fallback (see `images`);
//! - `KHR_materials_variants`: with a variant chosen (`LoadOptions::variant`), a primitive
//!   whose mappings name it gets that mapping's material;
//! - `alphaMode` on the mask BSDF, alpha being `baseColorFactor`'s times the base colour
//!   texture's: MASK is opacity 1 where alpha ≥ `alphaCutoff` (default 0.5, compared after
//!   texture filtering) and 0 elsewhere, BLEND the stochastic opacity alpha, OPAQUE no mask;
//!   a material whose opacity is 1 everywhere gets no mask;
//! - `KHR_materials_transmission` with `KHR_materials_volume`: a thickness > 0 makes the
//!   surface a volume boundary, the principled BSDF's refracting specular transmission
//!   (weight = transmission factor × texture R) around an absorbing interior with
//!   σ_a = −ln(attenuationColor)/attenuationDistance (Beer–Lambert; default distance ∞, no
//!   absorption; the thickness texture is not needed, the geometry being traced), whose
//!   index disperses light with `KHR_materials_dispersion` (Abbe number V_d = 20/dispersion,
//!   the extension's η(λ); see `lightpath::spectrum`). Without
//!   the extension or with thickness 0 the surface is thin-walled, as the spec defines it:
//!   a blend, weighted by the transmission, of the opaque principled BSDF and a
//!   `principledthin` sheet (spec_trans 1: reflection, and transmission tinted by the base
//!   colour without bending; its transmission roughness is Burley's scaled one). Exact for
//!   dielectrics; a metallic part of a thin transmissive material is weighted by
//!   1 − transmission instead of 1 (a warning);
//! - `KHR_materials_specular` as the principled BSDF's `spec_weight` (specular factor ×
//!   texture A) and `spec_color` (colour factor × sRGB texture): the dielectric reflection
//!   is k·[F(η) + (min(R0·c, 1) − R0)(1 − (1 − cos)⁵)], the exact Fresnel moved by the
//!   colour's change of Schlick's curve (the spec's F is k·Schlick(min(R0·c, 1))); the
//!   transmitted share stays 1 − F(η), and the principled diffuse is not darkened by the
//!   specular (it never is);
//! - `KHR_materials_clearcoat` and `KHR_materials_sheen` as glTF's own layers over the
//!   principled BSDF (lightpath's `bsdf::gltf_layers`, combined as the two specifications
//!   define it): the coat of weight factor × texture R and GGX roughness factor × texture G,
//!   with Schlick's F0 = 0.04 at the view darkening what lies under it; the Charlie sheen of
//!   colour factor × sRGB texture and roughness factor × texture A, over the base scaled by
//!   the sheen's albedo. The coat has its own normal map (`clearcoatNormalTexture`, with its
//!   scale, in the same tangent frame as the base's) and, without one, the unperturbed
//!   normal even where the base is normal-mapped, as the extension specifies;
//! - `KHR_materials_iridescence` as the principled BSDF's thin film: weight = iridescence
//!   factor × texture R, film index `iridescenceIor` (default 1.3), thickness
//!   lerp(`iridescenceThicknessMinimum`, `…Maximum`, texture G) nm (defaults 100 and 400),
//!   or the maximum without a thickness texture; a factor of 0 is no film. The film's
//!   Fresnel (the extension's Schlick-interface model, see lightpath's `bsdf::thin_film`) is
//!   mixed by the weight into the Fresnel factor of the main specular reflection, dielectric
//!   (F0 from η and the specular colour) and metallic (F0 = base colour) parts alike, as the
//!   extension does; it is seen from air even under a clearcoat (a warning: the principled
//!   clearcoat is added, not layered, so the spec's clearcoat-index outside medium does not
//!   apply), and the transmitted share keeps the plain 1 − F. The film's reflectance is
//!   clamped to [0, 1] (the extension only clamps at 0);
//! - `KHR_materials_anisotropy` on the principled BSDF's main specular lobe (reflection and
//!   refraction alike): with α = roughness² and strength s = `anisotropyStrength` × texture
//!   B (clamped to [0, 1]), GGX of α_t = lerp(α, 1, s²) along the direction t and α_b = α
//!   along n × t, the extension's formulas; t is the texture's RG decoded to [−1, 1]²
//!   ((1, 0) without one) turned counter-clockwise by `anisotropyRotation`, in the tangent
//!   frame (x along `TANGENT`, y along the bitangent; MikkTSpace tangents are generated where
//!   the primitive has none). Masking is the principled BSDF's separable Smith term, not
//!   the height-correlated one of the extension's sample code. The thin-walled
//!   transmission sheet stays isotropic (a warning);
//! - `KHR_materials_diffuse_transmission` on the principled BSDF's diffuse lobe: the share
//!   `diffuseTransmissionFactor` × texture A of it is Lambertian transmission of colour
//!   `diffuseTransmissionColorFactor` × texture (sRGB) to the other side, the extension's
//!   mix of the diffuse BRDF and BTDF; such a thin surface scatters on both sides, so it is
//!   two-sided whatever `doubleSided` says. On a volume boundary (which would need
//!   subsurface scattering) it is not rendered, with a warning;
//! - emission (`emissiveFactor` × `KHR_materials_emissive_strength`, times the emissive
//!   texture where there is one, read at `TEXCOORD_0`) as an area light on the front faces,
//!   and on the back faces too where the material is `doubleSided`;
//! - `KHR_lights_punctual` in the spec's photometric units, converted to radiometric ones with
//!   683 lm/W (the luminous efficacy at 555 nm, the factor Blender's glTF importer uses):
//!   point and spot intensity in cd → W/sr, directional illuminance in lux → W/m². Spot cones
//!   map onto Mitsuba's spot (cutoff = outer angle, beam width = inner angle), whose falloff
//!   between them differs from glTF's suggested one; `range` is ignored (no physical light
//!   has one);
//! - `extensionsRequired`: an extension this loader does not handle is an error; the ones
//!   it handles are taken off the list before the `gltf` crate validates the file, since the
//!   crate refuses any outside its own short list (iridescence, clearcoat, sheen, specular
//!   and volume among them);
//! - cameras, perspective and orthographic (the first one met in the node hierarchy, or the
//!   one `camera` picks); without one, a view of the scene's bounds from +Z.
//!
//! A scene with no punctual light and no surface of constant emission (textured emission is
//! decoration, such as glowing labels) is lit by a uniform white environment, with a warning.

mod accessors;
mod draco;
mod images;
mod material;
mod meshopt;
mod tangents;

use crate::error::{ErrorKind, LoadError, Location, Result};
use draco::DracoPrimitive;
use glam::{Mat4, Vec2, Vec3, Vec4};
use gltf::json::Value;
use lightpath::color::Rgb;
use lightpath::geometry::{Placement, TriangleMesh};
use lightpath::light::SpotFalloff;
use lightpath::math::{look_at, Aabb};
use lightpath::medium::MediumBoundary;
use lightpath::scene::{
    CameraDesc, FilmDesc, FilterDesc, FovAxis, InstanceDesc, IntegratorDesc, LightDesc, Parameterization, Projection,
    SamplerDesc, SceneDesc, ShapeDesc, ShapeGroupDesc,
};
use lightpath::texture::{Texture, UvSet};
use material::{Channels, MappedMaterial};
use std::collections::HashMap;
use std::path::Path;

/// Extensions this loader interprets, and the metadata ones (`KHR_xmp`, `KHR_xmp_json_ld`:
/// licences and authorship), which change nothing in an image and are accepted silently.
const SUPPORTED_EXTENSIONS: &[&str] = &[
    "EXT_mesh_gpu_instancing",
    "EXT_meshopt_compression",
    "EXT_texture_webp",
    "KHR_draco_mesh_compression",
    "KHR_lights_punctual",
    "KHR_materials_anisotropy",
    "KHR_materials_clearcoat",
    "KHR_materials_diffuse_transmission",
    "KHR_materials_dispersion",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_iridescence",
    "KHR_materials_pbrSpecularGlossiness",
    "KHR_materials_sheen",
    "KHR_materials_specular",
    "KHR_materials_transmission",
    "KHR_materials_unlit",
    "KHR_materials_variants",
    "KHR_materials_volume",
    "KHR_mesh_quantization",
    "KHR_meshopt_compression",
    "KHR_texture_basisu",
    "KHR_texture_transform",
    "KHR_xmp",
    "KHR_xmp_json_ld",
];

/// Lumens per watt at 555 nm: glTF lights are photometric, lightpath's radiometric.
const LUMENS_PER_WATT: f32 = 683.0;

/// Loads a glTF 2.0 file. `camera` picks a camera by its index in the file's camera list.
pub fn load_gltf(path: &Path, camera: Option<usize>, variant: Option<&str>) -> Result<crate::LoadedScene> {
    let file = Location::file(path);
    let gltf_err = |e: gltf::Error| {
        let kind = match e {
            gltf::Error::Io(_) => ErrorKind::Io,
            _ => ErrorKind::Parse,
        };
        LoadError::new(kind, Some(file.clone()), format!("glTF: {e}"))
    };
    let reader = std::io::BufReader::new(std::fs::File::open(path).map_err(|e| gltf_err(gltf::Error::Io(e)))?);
    let gltf::Gltf { document, blob } = gltf::Gltf::from_reader_without_validation(reader).map_err(gltf_err)?;
    let mut json = document.into_json();
    check_required_extensions(&json.extensions_required, &file)?;
    // The `gltf` crate's validation refuses required extensions it does not model itself
    // (such as KHR_materials_iridescence, read here from the raw JSON); every remaining one
    // is handled by this loader, so validate the rest without them.
    json.extensions_required.clear();
    let doc = validated(json).map_err(gltf_err)?;
    let base = path.parent().unwrap_or_else(|| Path::new("./"));
    let invalid = |e: String| LoadError::new(ErrorKind::Invalid, Some(file.clone()), format!("glTF: {e}"));
    let mut buffers = meshopt::import_buffers(&doc, base, blob).map_err(gltf_err)?.map_err(invalid)?;
    meshopt::decode_views(&doc, &mut buffers).map_err(invalid)?;
    let images = images::decode_all(&doc, base, &buffers);
    let variant = variant.map(|name| variant_index(&doc, name)).transpose().map_err(invalid)?;
    let mut loader = Loader {
        path,
        doc: &doc,
        buffers: &buffers,
        images: &images,
        warnings: Vec::new(),
        textures: HashMap::new(),
        materials: HashMap::new(),
        reads_second_uv_set: false,
        variant,
    };
    loader.warn_unsupported_extensions();
    loader.load(camera)
}

/// The document, checked by the `gltf` crate's rules but one: an accessor may lack a buffer
/// view (glTF 2.0 §5.1.1: its elements are then zeros, unless sparse values or an extension
/// such as `KHR_draco_mesh_compression` give them), which the crate reports as missing.
fn validated(json: gltf::json::Root) -> std::result::Result<gltf::Document, gltf::Error> {
    use gltf::json::validation::{Error, Validate};
    let mut errors = Vec::new();
    json.validate(&json, gltf::json::Path::new, &mut |path, error| {
        let path = path();
        let p = path.as_str();
        let view_less = matches!(error, Error::Missing) && p.starts_with("accessors[") && p.ends_with("].bufferView");
        if !view_less {
            errors.push((path, error));
        }
    });
    match errors.is_empty() {
        true => Ok(gltf::Document::from_json_without_validation(json)),
        false => Err(gltf::Error::Validation(errors)),
    }
}

/// The bytes of buffer view `view`, `None` where they lie beyond its buffer.
fn view_bytes<'a>(view: &gltf::buffer::View, buffers: &'a [gltf::buffer::Data]) -> Option<&'a [u8]> {
    buffers.get(view.buffer().index())?.0.get(view.offset()..view.offset().checked_add(view.length())?)
}

/// A required extension this loader does not handle is an error, as the glTF spec asks of a
/// client.
fn check_required_extensions(required: &[String], file: &Location) -> Result<()> {
    match required.iter().find(|e| !SUPPORTED_EXTENSIONS.contains(&e.as_str())) {
        Some(ext) => Err(LoadError::new(
            ErrorKind::Unsupported,
            Some(file.clone()),
            format!("required glTF extension {ext} is not supported (supported: {})", SUPPORTED_EXTENSIONS.join(", ")),
        )),
        None => Ok(()),
    }
}

struct Loader<'a> {
    path: &'a Path,
    doc: &'a gltf::Document,
    buffers: &'a [gltf::buffer::Data],
    images: &'a [std::result::Result<images::Image, String>],
    warnings: Vec<String>,
    /// Decoded textures.
    textures: HashMap<TextureKey, Texture>,
    /// Mapped materials by index (`None`: the default material).
    /// Decoded materials by (material index, whether the primitive has `COLOR_0`, and whether
    /// its alpha is below 1 somewhere).
    materials: HashMap<(Option<usize>, (bool, bool)), MappedMaterial>,
    /// Whether a texture of the material being mapped reads `TEXCOORD_1`.
    reads_second_uv_set: bool,
    /// The `KHR_materials_variants` variant chosen, by index (`None`: each primitive's own
    /// material).
    variant: Option<usize>,
}

/// The names of the document's `KHR_materials_variants` variants, in order.
fn variants(doc: &gltf::Document) -> Vec<&str> {
    doc.extension_value("KHR_materials_variants")
        .and_then(|v| v.get("variants"))
        .and_then(Value::as_array)
        .map(|a| a.iter().map(|v| v.get("name").and_then(Value::as_str).unwrap_or("")).collect())
        .unwrap_or_default()
}

/// The names of the `KHR_materials_variants` variants of the glTF file at `path` (none for a
/// file without the extension), for `lightpath info`.
pub fn variant_names(path: &Path) -> Result<Vec<String>> {
    let gltf = gltf::Gltf::open(path)
        .map_err(|e| LoadError::new(ErrorKind::Parse, Some(Location::file(path)), format!("glTF: {e}")))?;
    Ok(variants(&gltf.document).into_iter().map(str::to_string).collect())
}

/// The index of the `KHR_materials_variants` variant called `name`.
fn variant_index(doc: &gltf::Document, name: &str) -> std::result::Result<usize, String> {
    let names = variants(doc);
    names.iter().position(|&n| n == name).ok_or_else(|| match names.is_empty() {
        true => format!("--variant {name}: the file has no KHR_materials_variants variants"),
        false => format!("--variant {name}: no such variant (the file's: {})", names.join(", ")),
    })
}

/// What makes a decoded texture: texture index, uv set, uv transform bits, channels, factor bits.
type TextureKey = (usize, UvSet, [[u32; 3]; 2], Channels, [u32; 3]);

/// A primitive in object space: its vertex attributes (without indices) and triangles.
struct Primitive {
    mesh: TriangleMesh,
    triangles: Vec<[u32; 3]>,
}

impl Primitive {
    /// MikkTSpace tangents from the uv set `set` (none without that set), splitting the
    /// vertices whose corners get different tangents.
    fn generate_tangents(&mut self, set: UvSet) {
        let m = &self.mesh;
        let Some(uvs) = (match set {
            UvSet::First => &m.uvs,
            UvSet::Second => &m.uvs1,
        }) else {
            return;
        };
        let Some(tangents::Generated { source, tangents, triangles }) =
            tangents::generate(&m.positions, m.normals.as_deref(), uvs, &self.triangles)
        else {
            return;
        };
        self.mesh = TriangleMesh { tangents: Some(tangents), ..m.with_vertices(&source) };
        self.triangles = triangles;
    }
}

/// The scene's geometry as the node hierarchy places it.
#[derive(Default)]
struct Geometry {
    shapes: Vec<ShapeDesc>,
    groups: Vec<ShapeGroupDesc>,
    instances: Vec<InstanceDesc>,
    /// Per mesh that several nodes place: its group (none when every primitive emits), and
    /// its emitting primitives in object space, copied for each placement.
    shared: HashMap<usize, (Option<u32>, Vec<ShapeDesc>)>,
}

/// A camera found in the node hierarchy, in world space.
struct FoundCamera {
    index: usize,
    world: Mat4,
}

impl<'a> Loader<'a> {
    fn location(&self) -> Location {
        Location::file(self.path)
    }

    fn err(&self, kind: ErrorKind, message: impl Into<String>) -> LoadError {
        LoadError::new(kind, Some(self.location()), message)
    }

    fn warn(&mut self, message: impl AsRef<str>) {
        self.warnings.push(format!("{}: {}", self.path.display(), message.as_ref()));
    }

    /// One warning per used extension that is not handled (required ones have been refused).
    fn warn_unsupported_extensions(&mut self) {
        let unsupported: Vec<String> =
            self.doc.extensions_used().filter(|e| !SUPPORTED_EXTENSIONS.contains(e)).map(str::to_string).collect();
        for ext in unsupported {
            self.warn(format!("glTF extension {ext} is not supported and is ignored"));
        }
    }

    fn load(mut self, camera_pick: Option<usize>) -> Result<crate::LoadedScene> {
        let scene = self
            .doc
            .default_scene()
            .or_else(|| self.doc.scenes().next())
            .ok_or_else(|| self.err(ErrorKind::Invalid, "the glTF file has no scene"))?;
        let (mut lights, mut cameras) = (Vec::new(), Vec::new());
        let mut stack: Vec<(gltf::Node, Mat4)> = scene.nodes().map(|n| (n, Mat4::IDENTITY)).collect();
        stack.reverse();
        let mut placed = Vec::new();
        while let Some((node, parent)) = stack.pop() {
            let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
            if let Some(mesh) = node.mesh() {
                match self.gpu_instances(&node)? {
                    Some(instances) => {
                        placed.extend(instances.iter().map(|i| (mesh.clone(), node.clone(), world * *i)))
                    }
                    None => placed.push((mesh, node.clone(), world)),
                }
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
        let mut uses: HashMap<usize, usize> = HashMap::new();
        for (mesh, _, _) in &placed {
            *uses.entry(mesh.index()).or_default() += 1;
        }
        let mut geometry = Geometry::default();
        for (mesh, node, world) in &placed {
            self.place_mesh(mesh, node, world, uses[&mesh.index()] > 1, &mut geometry)?;
        }
        let Geometry { shapes, groups, instances, .. } = geometry;
        let grow = |b: Aabb, m: &TriangleMesh, to_world: Option<&Mat4>| {
            m.positions.iter().map(|&p| to_world.map_or(p, |w| w.transform_point3(p))).fold(b, |b, p| {
                if p.is_finite() {
                    b.grow(p)
                } else {
                    b
                }
            })
        };
        let bounds = shapes.iter().fold(Aabb::EMPTY, |b, s| grow(b, &s.mesh, None));
        let bounds = instances.iter().fold(bounds, |b, i: &InstanceDesc| {
            groups[i.group as usize].shapes.iter().fold(b, |b, s| grow(b, &s.mesh, Some(&i.to_world)))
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
            // Alpha-masked and blended surfaces are partly holes: paths and shadow rays pass them
            // without a bounce (the volumetric integrator's index-matched masks).
            integrator: IntegratorDesc { volumetric: true, ..Default::default() },
            sampler: SamplerDesc::default(),
            shapes,
            groups,
            instances,
            lights,
            curves: Vec::new(),
        };
        Ok(crate::LoadedScene { desc, warnings: self.warnings })
    }

    /// The instance transforms of `EXT_mesh_gpu_instancing` on `node`: T·R·S from its
    /// `TRANSLATION`, `ROTATION` (normalised integers allowed) and `SCALE` accessors, each
    /// optional, all of one count; the mesh is placed once per instance, by the node's world
    /// transform times the instance's, and not by the node alone. `None` without the extension.
    fn gpu_instances(&self, node: &gltf::Node) -> Result<Option<Vec<Mat4>>> {
        let Some(ext) = node.extension_value("EXT_mesh_gpu_instancing") else { return Ok(None) };
        let name = format!("node {} ({}): EXT_mesh_gpu_instancing", node.index(), node.name().unwrap_or("unnamed"));
        let attributes = ext.get("attributes").and_then(|a| a.as_object());
        let attribute = |key: &str| -> Result<Option<gltf::Accessor>> {
            let Some(index) = attributes.and_then(|a| a.get(key)) else { return Ok(None) };
            index
                .as_u64()
                .and_then(|i| self.doc.accessors().nth(i as usize))
                .map(Some)
                .ok_or_else(|| self.err(ErrorKind::Invalid, format!("{name}: {key} names no accessor ({index})")))
        };
        let read = |key: &str| -> Result<Option<Vec<[f32; 4]>>> {
            let Some(accessor) = attribute(key)? else { return Ok(None) };
            let values = if key == "ROTATION" {
                accessors::read::<4>(&accessor, self.buffers)
            } else {
                accessors::read::<3>(&accessor, self.buffers)
                    .map(|v| v.into_iter().map(|[x, y, z]| [x, y, z, 0.0]).collect())
            };
            values.map(Some).map_err(|e| self.err(ErrorKind::Invalid, format!("{name}: {key}: {e}")))
        };
        let (t, r, s) = (read("TRANSLATION")?, read("ROTATION")?, read("SCALE")?);
        let counts: Vec<usize> = [&t, &r, &s].iter().filter_map(|a| a.as_ref().map(Vec::len)).collect();
        let Some(&count) = counts.first() else {
            return Err(self.err(ErrorKind::Invalid, format!("{name}: no TRANSLATION, ROTATION or SCALE attribute")));
        };
        if counts.iter().any(|&c| c != count) {
            return Err(self.err(ErrorKind::Invalid, format!("{name}: attributes of different counts {counts:?}")));
        }
        let at = |a: &Option<Vec<[f32; 4]>>, i: usize, default: [f32; 4]| a.as_ref().map_or(default, |v| v[i]);
        let instance = |i: usize| {
            let [tx, ty, tz, _] = at(&t, i, [0.0; 4]);
            let q = glam::Quat::from_array(at(&r, i, [0.0, 0.0, 0.0, 1.0]));
            let [sx, sy, sz, _] = at(&s, i, [1.0; 4]);
            let m = Mat4::from_scale_rotation_translation(Vec3::new(sx, sy, sz), q.normalize(), Vec3::new(tx, ty, tz));
            if m.is_finite() && q.length_squared() > 0.0 {
                Ok(m)
            } else {
                Err(self.err(ErrorKind::Invalid, format!("{name}: instance {i} has no finite transform")))
            }
        };
        (0..count).map(instance).collect::<Result<Vec<_>>>().map(Some)
    }

    /// Places `mesh` by `world` (node `node`'s transform): as world-space copies of its
    /// primitives, or, for a mesh that several nodes place (`shared`), as an instance of a
    /// shape group holding its primitives once, in object space. Emitting primitives are always
    /// copied (lights are sampled in world space), and so are the primitives of a placement
    /// that is not invertible (a node scaled to zero, as animations hide nodes).
    fn place_mesh(
        &mut self,
        mesh: &gltf::Mesh,
        node: &gltf::Node,
        world: &Mat4,
        shared: bool,
        out: &mut Geometry,
    ) -> Result<()> {
        if !(shared && Placement::is_invertible(world)) {
            for s in self.object_shapes(mesh, node)? {
                out.shapes.push(s.transformed(world));
            }
            return Ok(());
        }
        if !out.shared.contains_key(&mesh.index()) {
            let (emitters, members): (Vec<ShapeDesc>, Vec<ShapeDesc>) =
                self.object_shapes(mesh, node)?.into_iter().partition(|s| s.emission.is_some());
            let group = (!members.is_empty()).then(|| {
                let name = format!("{}: mesh {}", self.path.display(), mesh.index());
                out.groups.push(ShapeGroupDesc { name, shapes: members });
                out.groups.len() as u32 - 1
            });
            out.shared.insert(mesh.index(), (group, emitters));
        }
        let (group, emitters) = &out.shared[&mesh.index()];
        out.shapes.extend(emitters.iter().map(|s| s.clone().transformed(world)));
        if let Some(group) = *group {
            let name = format!("{}: node {} ({})", self.path.display(), node.index(), node.name().unwrap_or("unnamed"));
            out.instances.push(InstanceDesc { name, group, to_world: *world, surface: None, motion: None });
        }
        Ok(())
    }

    /// The material `KHR_materials_variants` gives `prim` in the chosen variant, if the
    /// primitive maps that variant.
    fn variant_material(&self, prim: &gltf::Primitive, name: &str) -> Result<Option<gltf::Material<'a>>> {
        let Some(variant) = self.variant else { return Ok(None) };
        let Some(mappings) = prim.extension_value("KHR_materials_variants").and_then(|v| v.get("mappings")) else {
            return Ok(None);
        };
        let bad = |e: &str| self.err(ErrorKind::Invalid, format!("{name}: KHR_materials_variants {e}"));
        for mapping in mappings.as_array().ok_or_else(|| bad("mappings is not an array"))? {
            let variants =
                mapping.get("variants").and_then(Value::as_array).ok_or_else(|| bad("a mapping lacks variants"))?;
            if variants.iter().any(|v| v.as_u64() == Some(variant as u64)) {
                let index = mapping
                    .get("material")
                    .and_then(Value::as_u64)
                    .ok_or_else(|| bad("a mapping lacks its material"))?;
                let doc: &'a gltf::Document = self.doc;
                let material =
                    doc.materials().nth(index as usize).ok_or_else(|| bad("names a material that does not exist"))?;
                return Ok(Some(material));
            }
        }
        Ok(None)
    }

    /// The shapes of `mesh`'s primitives, in object space (`node` names them when the mesh
    /// has no name).
    fn object_shapes(&mut self, mesh: &gltf::Mesh, node: &gltf::Node) -> Result<Vec<ShapeDesc>> {
        let mut out = Vec::new();
        for (pi, prim) in mesh.primitives().enumerate() {
            let name = format!(
                "{}: mesh {} ({}) primitive {pi}",
                self.path.display(),
                mesh.index(),
                mesh.name().or(node.name()).unwrap_or("unnamed")
            );
            let Some(mut primitive) = self.primitive(&prim, &name)? else { continue };
            let colors = (primitive.mesh.vertex_colors.is_some(), primitive.mesh.vertex_alphas.is_some());
            let material = self.variant_material(&prim, &name)?.unwrap_or_else(|| prim.material());
            let mapped = self.mapped_material(&material, colors)?;
            if let Some(set) = mapped.tangent_uv_set.filter(|_| primitive.mesh.tangents.is_none()) {
                primitive.generate_tangents(set);
            }
            if mapped.reads_second_uv_set && primitive.mesh.uvs1.is_none() {
                self.warn(format!("{name}: its material reads TEXCOORD_1, which it lacks; TEXCOORD_0 is read instead"));
                primitive.mesh.uvs1 = primitive.mesh.uvs.clone();
            }
            // Placing the mesh (`ShapeDesc::transformed`) moves normals by the inverse
            // transpose and tangents as directions, and restores counter-clockwise winding
            // under a mirroring transform, so the geometric normal (and with it emission)
            // faces the way glTF says.
            let mesh = TriangleMesh { indices: primitive.triangles, ..primitive.mesh };
            out.push(ShapeDesc {
                parameterization: Parameterization::Mesh,
                name,
                mesh,
                material: mapped.material,
                emission: mapped.emission,
                media: mapped.interior.map_or(MediumBoundary::None, MediumBoundary::Interior),
                two_sided_emission: mapped.two_sided_emission,
            });
        }
        Ok(out)
    }

    /// Vertex attribute `semantic` of `prim` as `N`-vectors of floats, dequantized
    /// (`accessors`), or decoded from the primitive's Draco data where that holds it;
    /// `None` where the primitive has none.
    fn attribute<const N: usize>(
        &self,
        prim: &gltf::Primitive,
        draco: Option<&DracoPrimitive>,
        semantic: gltf::Semantic,
        name: &str,
    ) -> Result<Option<Vec<[f32; N]>>> {
        let Some(accessor) = prim.get(&semantic) else { return Ok(None) };
        draco
            .and_then(|d| d.attribute::<N>(&semantic, &accessor))
            .unwrap_or_else(|| accessors::read::<N>(&accessor, self.buffers))
            .map(Some)
            .map_err(|e| self.err(ErrorKind::Invalid, format!("{name}: {semantic:?}: {e}")))
    }

    /// A primitive's triangles and vertex attributes in object space; `None` for primitives
    /// that are skipped (with a warning).
    fn primitive(&mut self, prim: &gltf::Primitive, name: &str) -> Result<Option<Primitive>> {
        // Every accessor the primitive reads: elements that overrun their stride are an error.
        for accessor in prim.attributes().map(|(_, a)| a).chain(prim.indices()) {
            accessors::check_stride(&accessor).map_err(|e| self.err(ErrorKind::Invalid, format!("{name}: {e}")))?;
        }
        let reader = prim.reader(|b| self.buffers.get(b.index()).map(|d| &d.0[..]));
        let draco = DracoPrimitive::of(prim, self.doc, self.buffers)
            .map_err(|e| self.err(ErrorKind::Invalid, format!("{name}: {e}")))?;
        let draco = draco.as_ref();
        let Some(positions) = self.attribute::<3>(prim, draco, gltf::Semantic::Positions, name)? else {
            self.warn(format!("{name} has no positions and is skipped"));
            return Ok(None);
        };
        let positions: Vec<Vec3> = positions.into_iter().map(Vec3::from).collect();
        let n = positions.len() as u32;
        let indices: Vec<u32> = match draco {
            // Draco compresses triangle lists only (its faces are triangles).
            Some(d) if prim.mode() == gltf::mesh::Mode::Triangles => d.triangles().concat(),
            Some(_) => {
                return Err(self.err(
                    ErrorKind::Invalid,
                    format!(
                        "{name}: KHR_draco_mesh_compression on a {:?} primitive (Draco holds triangle lists)",
                        prim.mode()
                    ),
                ))
            }
            None => match (prim.indices(), reader.read_indices()) {
                (_, Some(i)) => i.into_u32().collect(),
                // An indices accessor without data holds zeros (`accessors::zeros`).
                (Some(a), None) => {
                    vec![0; accessors::zeros(&a).map_err(|e| self.err(ErrorKind::Invalid, format!("{name}: {e}")))?]
                }
                (None, None) => (0..n).collect(),
            },
        };
        if let Some(&bad) = indices.iter().find(|&&i| i >= n) {
            return Err(self.err(ErrorKind::Invalid, format!("{name}: vertex index {bad} out of range ({n} vertices)")));
        }
        let triangles: Vec<[u32; 3]> = match prim.mode() {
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
                return Ok(None);
            }
        };
        // COLOR_0 (linear, RGB or RGBA, float or normalised integers) multiplies the base colour.
        let draco_colors = draco.zip(prim.get(&gltf::Semantic::Colors(0))).and_then(|(d, a)| d.colors(&a));
        let colors: Option<Vec<[f32; 4]>> = match draco_colors {
            Some(c) => Some(c.map_err(|e| self.err(ErrorKind::Invalid, format!("{name}: {e}")))?),
            None => reader.read_colors(0).map(|c| c.into_rgba_f32().collect()),
        };
        let uv_set = |set: u32| -> Result<Option<Vec<Vec2>>> {
            let uvs = self.attribute::<2>(prim, draco, gltf::Semantic::TexCoords(set), name)?;
            Ok(uvs.map(|t| t.into_iter().map(Vec2::from).collect()))
        };
        let normals = self.attribute::<3>(prim, draco, gltf::Semantic::Normals, name)?;
        let tangents = self.attribute::<4>(prim, draco, gltf::Semantic::Tangents, name)?;
        let mesh = TriangleMesh {
            positions,
            normals: normals.map(|ns| ns.into_iter().map(Vec3::from).collect()),
            uvs: uv_set(0)?,
            uvs1: uv_set(1)?,
            tangents: tangents.map(|ts| ts.into_iter().map(Vec4::from).collect()),
            vertex_colors: colors.as_ref().map(|cs| cs.iter().map(|&[r, g, b, _]| Rgb::new(r, g, b)).collect()),
            // Only where some vertex is not opaque: it multiplies the material's alpha.
            vertex_alphas: colors
                .as_ref()
                .filter(|cs| cs.iter().any(|c| c[3] != 1.0))
                .map(|cs| cs.iter().map(|c| c[3]).collect()),
            ..Default::default()
        };
        let lengths = [
            mesh.normals.as_ref().map(Vec::len),
            mesh.uvs.as_ref().map(Vec::len),
            mesh.uvs1.as_ref().map(Vec::len),
            mesh.tangents.as_ref().map(Vec::len),
            mesh.vertex_colors.as_ref().map(Vec::len),
        ];
        if lengths.iter().flatten().any(|&l| l != n as usize) {
            return Err(self.err(
                ErrorKind::Invalid,
                format!("{name}: attributes of different lengths (normals, uvs, uvs1, tangents, colours: {lengths:?}; {n} positions)"),
            ));
        }
        Ok(Some(Primitive { mesh, triangles }))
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
                    falloff: SpotFalloff::Linear,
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
                    principal_point_offset: glam::Vec2::ZERO,
                    medium: None,
                    shutter: [0.0, 0.0],
                    motion: None,
                };
                (camera, FilmDesc::new(width, height, FilterDesc::Box))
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
                    principal_point_offset: glam::Vec2::ZERO,
                    medium: None,
                    shutter: [0.0, 0.0],
                    motion: None,
                };
                (camera, FilmDesc::new(width, height, FilterDesc::Box))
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
        principal_point_offset: glam::Vec2::ZERO,
        medium: None,
        shutter: [0.0, 0.0],
        motion: None,
    };
    (camera, FilmDesc::new(768, 576, FilterDesc::Box))
}
