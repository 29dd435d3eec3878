//! The glTF loader's surface description on small hand-written files: tangent frames and
//! their handedness (given and generated), the second uv set, alpha modes, the specular,
//! clearcoat, sheen, iridescence and anisotropy extensions on the principled BSDF, thin and volumetric
//! transmission, malformed extension data, and GPU instancing.

mod common;

use common::temp_dir;
use glam::{Vec2, Vec3};
use lightpath::bsdf::shading_frame;
use lightpath::color::Rgb;
use lightpath::math::Ray;
use lightpath::medium::MediumBoundary;
use lightpath::scene::{BsdfDesc, Scene, SceneDesc};
use lightpath::texture::{Texture, TextureContext};
use lightpath_scene::{load_scene, ErrorKind, LoadError, LoadedScene};
use std::path::PathBuf;

/// Binary vertex data and the accessors onto it, written as `buf.bin`.
#[derive(Default)]
struct Buffers {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

impl Buffers {
    /// An accessor of `values` as float `ty` elements (VEC2, VEC3, VEC4); its index.
    fn floats(&mut self, values: &[f32], ty: &str) -> usize {
        let width = match ty {
            "VEC2" => 2,
            "VEC3" => 3,
            _ => 4,
        };
        let count = values.len() / width;
        let (min, max): (Vec<f32>, Vec<f32>) = (0..width)
            .map(|c| {
                let column = values.iter().skip(c).step_by(width);
                (column.clone().fold(f32::INFINITY, |a, &b| a.min(b)), column.fold(f32::NEG_INFINITY, |a, &b| a.max(b)))
            })
            .unzip();
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes);
        self.accessors.push(format!(
            r#"{{"bufferView": {view}, "componentType": 5126, "count": {count}, "type": "{ty}", "min": {min:?}, "max": {max:?}}}"#
        ));
        self.accessors.len() - 1
    }
    /// An accessor of `count` integer `ty` elements of glTF component type `component`
    /// (5120 byte, 5121 unsigned byte, 5122 short, 5123 unsigned short), each element padded
    /// to `stride` bytes in `bytes` (little-endian), as KHR_mesh_quantization writes them.
    #[allow(clippy::too_many_arguments)]
    fn quantized(
        &mut self,
        bytes: &[u8],
        component: u32,
        normalized: bool,
        ty: &str,
        count: usize,
        stride: usize,
    ) -> usize {
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        self.views.push(format!(
            r#"{{"buffer": 0, "byteOffset": {offset}, "byteLength": {}, "byteStride": {stride}}}"#,
            bytes.len()
        ));
        let view = self.views.len() - 1;
        self.accessors.push(format!(
            r#"{{"bufferView": {view}, "componentType": {component}, "normalized": {normalized}, "count": {count}, "type": "{ty}"}}"#
        ));
        self.accessors.len() - 1
    }
    /// An accessor of 16-bit indices; its index.
    fn indices(&mut self, values: &[u16]) -> usize {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes);
        self.accessors.push(format!(
            r#"{{"bufferView": {view}, "componentType": 5123, "count": {}, "type": "SCALAR"}}"#,
            values.len()
        ));
        self.accessors.len() - 1
    }
    fn view(&mut self, bytes: &[u8]) -> usize {
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        self.views.push(format!(r#"{{"buffer": 0, "byteOffset": {offset}, "byteLength": {}}}"#, bytes.len()));
        self.views.len() - 1
    }
    fn json(&self) -> String {
        format!(
            r#""buffers": [{{"uri": "buf.bin", "byteLength": {}}}], "bufferViews": [{}], "accessors": [{}]"#,
            self.bin.len(),
            self.views.join(", "),
            self.accessors.join(", ")
        )
    }
}

/// The unit square in z = 0 facing +z with glTF texture coordinates (v down the image, so
/// +y is the image's up), optionally mirrored in u: accessors positions, normals, uvs and
/// indices.
fn square(b: &mut Buffers, mirrored: bool) -> [usize; 4] {
    let positions = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0], "VEC3");
    let normals = b.floats(&[0.0, 0.0, 1.0].repeat(4), "VEC3");
    let u = |x: f32| if mirrored { 1.0 - x } else { x };
    let uvs = b.floats(&[u(0.0), 1.0, u(1.0), 1.0, u(1.0), 0.0, u(0.0), 0.0], "VEC2");
    let indices = b.indices(&[0, 1, 2, 0, 2, 3]);
    [positions, normals, uvs, indices]
}

/// Writes `scene.gltf` with `members`, the buffers, and the images (file name, image).
fn write(tag: &str, members: &str, b: &Buffers, images: &[(&str, image::RgbaImage)]) -> PathBuf {
    let dir = temp_dir(tag);
    std::fs::write(dir.join("buf.bin"), &b.bin).unwrap();
    for (name, image) in images {
        image.save(dir.join(name)).unwrap();
    }
    let path = dir.join("scene.gltf");
    std::fs::write(&path, format!(r#"{{"asset": {{"version": "2.0"}}, {members}, {}}}"#, b.json())).unwrap();
    path
}

fn load(tag: &str, members: &str, b: &Buffers, images: &[(&str, image::RgbaImage)]) -> LoadedScene {
    load_scene(&write(tag, members, b, images), &[]).unwrap_or_else(|e| panic!("{e}"))
}

fn load_err(tag: &str, members: &str, b: &Buffers) -> LoadError {
    load_scene(&write(tag, members, b, &[]), &[]).unwrap_err()
}

/// The textures and hit context of the surface point under `(x, y)` seen from +z.
fn hit_at(desc: &SceneDesc, x: f32, y: f32) -> (Scene, lightpath::geometry::SurfaceHit, TextureContext) {
    let scene = Scene::new(desc.clone()).unwrap();
    let hit = scene.intersect(&Ray::new(Vec3::new(x, y, 1.0), -Vec3::Z), f32::INFINITY).expect("a hit");
    let ctx = scene.texture_context(&hit);
    (scene, hit, ctx)
}

/// One texel per entry, in a row.
fn row(texels: &[[u8; 4]]) -> image::RgbaImage {
    image::RgbaImage::from_fn(texels.len() as u32, 1, |x, _| image::Rgba(texels[x as usize]))
}

/// Two normal-mapped squares, at x = 0 and x = 2, with the given extra attribute members
/// (after POSITION, NORMAL and the indices), sharing a normal texture of one texel that tilts
/// the normal toward tangent-space +Y, the image's up.
fn normal_mapped_pair(tag: &str, b: &Buffers, [p, n, idx]: [usize; 3], attributes: [String; 2]) -> LoadedScene {
    let prims = attributes.map(|a| {
        format!(
            r#"{{"primitives": [{{"attributes": {{"POSITION": {p}, "NORMAL": {n}, {a}}}, "indices": {idx}, "material": 0}}]}}"#
        )
    });
    let members = format!(
        r#""scenes": [{{"nodes": [0, 1]}}],
        "nodes": [{{"mesh": 0}}, {{"mesh": 1, "translation": [2, 0, 0]}}],
        "images": [{{"uri": "n.png"}}], "textures": [{{"source": 0}}],
        "materials": [{{"normalTexture": {{"index": 0}}}}],
        "meshes": [{}, {}]"#,
        prims[0], prims[1]
    );
    load(tag, &members, b, &[("n.png", row(&[[128, 200, 230, 255]]))])
}

/// A normal texture on squares whose TANGENT is +x with w = +1 and w = −1 (placed at x = 0 and x = 2): the
/// shading frame is (t, w·(n × t), n), and the mapped normal follows the bitangent.
#[test]
fn tangent_attribute_sets_the_frame_and_its_handedness() {
    let mut b = Buffers::default();
    let [p, n, uv, idx] = square(&mut b, false);
    let right = b.floats(&[1.0, 0.0, 0.0, 1.0].repeat(4), "VEC4");
    let left = b.floats(&[1.0, 0.0, 0.0, -1.0].repeat(4), "VEC4");
    let attributes = [right, left].map(|t| format!(r#""TEXCOORD_0": {uv}, "TANGENT": {t}"#));
    let loaded = normal_mapped_pair("tangents", &b, [p, n, idx], attributes);
    assert!(!loaded.warnings.iter().any(|w| w.contains("mirrored")), "{:?}", loaded.warnings);
    for (x, w) in [(0.5, 1.0), (2.5, -1.0)] {
        let (scene, hit, ctx) = hit_at(&loaded.desc, x, 0.5);
        let frame = shading_frame(hit.n_shading, &ctx);
        assert!((frame.s - Vec3::X).length() < 1e-5, "{:?}", frame.s);
        assert!((frame.t - Vec3::Y * w).length() < 1e-5, "w = {w}: {:?}", frame.t);
        let bsdf = scene.material(&hit).at(hit.n_shading, Vec3::Z, &ctx).unwrap();
        assert!(bsdf.normal().y * w > 0.4, "w = {w}: mapped normal {:?}", bsdf.normal());
    }
}

/// Without TANGENT, normal-mapped squares get MikkTSpace tangents: w = +1 for plain texture
/// coordinates, −1 for mirrored ones, and in both the mapped normal tilts toward the
/// image's up (+y), where the uv-derived frame would tilt the mirrored one down.
#[test]
fn generated_tangents_handle_mirrored_texture_coordinates() {
    let mut b = Buffers::default();
    let [p, n, uv, idx] = square(&mut b, false);
    let [_, _, mirrored_uv, _] = square(&mut b, true);
    let attributes = [uv, mirrored_uv].map(|uv| format!(r#""TEXCOORD_0": {uv}"#));
    let loaded = normal_mapped_pair("generated-tangents", &b, [p, n, idx], attributes);
    for (shape, x, w) in [(0, 0.5, 1.0), (1, 2.5, -1.0)] {
        let tangents = loaded.desc.shapes[shape].mesh.tangents.as_ref().expect("generated tangents");
        assert!(tangents.iter().all(|t| t.w == w && (t.truncate() - Vec3::X * w).length() < 1e-5), "{tangents:?}");
        let (scene, hit, ctx) = hit_at(&loaded.desc, x, 0.5);
        let bsdf = scene.material(&hit).at(hit.n_shading, Vec3::Z, &ctx).unwrap();
        assert!(bsdf.normal().y > 0.4, "shape {shape}: mapped normal {:?}", bsdf.normal());
    }
}

/// Each texture reads the set its texCoord (or KHR_texture_transform's override) names:
/// TEXCOORD_0 sits on the red texel, TEXCOORD_1 on the green one. A primitive without the
/// set its material reads gets a warning and reads TEXCOORD_0.
#[test]
fn textures_read_the_uv_set_they_name() {
    let mut b = Buffers::default();
    let [p, _, _, idx] = square(&mut b, false);
    let uv0 = b.floats(&[0.25, 0.5].repeat(4), "VEC2");
    let uv1 = b.floats(&[0.75, 0.5].repeat(4), "VEC2");
    let members = format!(
        r#""scenes": [{{"nodes": [0, 1, 2, 3]}}],
        "extensionsUsed": ["KHR_texture_transform"],
        "nodes": [{{"mesh": 0}}, {{"mesh": 1, "translation": [2, 0, 0]}}, {{"mesh": 2, "translation": [4, 0, 0]}}, {{"mesh": 3, "translation": [6, 0, 0]}}],
        "images": [{{"uri": "rg.png"}}], "samplers": [{{"magFilter": 9728}}], "textures": [{{"source": 0, "sampler": 0}}],
        "materials": [
            {{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}}}}},
            {{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0, "texCoord": 1}}}}}},
            {{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0, "extensions": {{"KHR_texture_transform": {{"texCoord": 1}}}}}}}}}}
        ],
        "meshes": [
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "TEXCOORD_0": {uv0}, "TEXCOORD_1": {uv1}}}, "indices": {idx}, "material": 0}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "TEXCOORD_0": {uv0}, "TEXCOORD_1": {uv1}}}, "indices": {idx}, "material": 1}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "TEXCOORD_0": {uv0}, "TEXCOORD_1": {uv1}}}, "indices": {idx}, "material": 2}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "TEXCOORD_0": {uv0}}}, "indices": {idx}, "material": 1}}]}}
        ]"#
    );
    let loaded = load("uv-sets", &members, &b, &[("rg.png", row(&[[255, 0, 0, 255], [0, 255, 0, 255]]))]);
    let (red, green) = (Rgb::new(1.0, 0.0, 0.0), Rgb::new(0.0, 1.0, 0.0));
    for (x, expect) in [(0.5, red), (2.5, green), (4.5, green), (6.5, red)] {
        let (scene, hit, ctx) = hit_at(&loaded.desc, x, 0.5);
        let BsdfDesc::Principled(p) = &loaded.desc.shapes[hit.shape as usize].material.front else { panic!() };
        assert_eq!(p.base_color.eval(&ctx), expect, "at x = {x}");
        drop(scene);
    }
    let missing: Vec<_> = loaded.warnings.iter().filter(|w| w.contains("TEXCOORD_1, which it lacks")).collect();
    assert_eq!(missing.len(), 1, "{:?}", loaded.warnings);
    assert!(missing[0].contains("mesh 3"), "{missing:?}");
}

/// `COLOR_0` multiplies the base colour (factor times texture) at the hit, interpolated over
/// the triangle; a primitive of the same material without it keeps the plain base colour.
#[test]
fn vertex_colours_multiply_the_base_colour() {
    let mut b = Buffers::default();
    let [p, _, _, idx] = square(&mut b, false);
    // Vertices at (0,0), (1,0), (1,1), (0,1): red, green, blue, white; alpha 0.5 on the last.
    let colours = b.floats(&[1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.5], "VEC4");
    let members = format!(
        r#""scenes": [{{"nodes": [0, 1]}}],
        "nodes": [{{"mesh": 0}}, {{"mesh": 1, "translation": [2, 0, 0]}}],
        "materials": [{{"pbrMetallicRoughness": {{"baseColorFactor": [0.5, 0.5, 0.5, 1]}}}}],
        "meshes": [
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "COLOR_0": {colours}}}, "indices": {idx}, "material": 0}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": 0}}]}}
        ]"#
    );
    let loaded = load("vertex-colours", &members, &b, &[]);
    let base = |x: f32, y: f32| {
        let (_scene, hit, ctx) = hit_at(&loaded.desc, x, y);
        let BsdfDesc::Principled(p) = &loaded.desc.shapes[hit.shape as usize].material.front else { panic!() };
        p.base_color.eval(&ctx)
    };
    let close = |a: Rgb, e: Rgb| (a.r - e.r).abs() < 1e-5 && (a.g - e.g).abs() < 1e-5 && (a.b - e.b).abs() < 1e-5;
    // On the diagonal from the red to the blue corner, inside the first triangle (barycentrics
    // 0.25 red, 0.5 green, 0.25 blue), and on the square without colours.
    for (x, y, expect) in
        [(0.5, 0.5, Rgb::new(0.25, 0.0, 0.25)), (0.75, 0.25, Rgb::new(0.125, 0.25, 0.125)), (2.5, 0.5, Rgb::splat(0.5))]
    {
        let got = base(x, y);
        assert!(close(got, expect), "at ({x}, {y}): {got:?}, expected {expect:?}");
    }
    assert!(!loaded.warnings.iter().any(|w| w.contains("COLOR_0")), "{:?}", loaded.warnings);
}

/// `COLOR_0`'s alpha multiplies the material's alpha (BLEND here): the opacity at a hit is
/// the base colour factor's alpha times the interpolated vertex alpha; an OPAQUE material
/// ignores it, as it ignores every alpha.
#[test]
fn vertex_alphas_multiply_the_opacity() {
    let mut b = Buffers::default();
    let [p, _, _, idx] = square(&mut b, false);
    // Alphas 1, 0.5, 0, 0.5 at (0,0), (1,0), (1,1), (0,1).
    let colours = b.floats(&[1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.5, 1.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 0.5], "VEC4");
    let members = format!(
        r#""scenes": [{{"nodes": [0, 1]}}],
        "nodes": [{{"mesh": 0}}, {{"mesh": 1, "translation": [2, 0, 0]}}],
        "materials": [
            {{"alphaMode": "BLEND", "pbrMetallicRoughness": {{"baseColorFactor": [1, 1, 1, 0.8]}}}},
            {{"pbrMetallicRoughness": {{"baseColorFactor": [1, 1, 1, 0.8]}}}}
        ],
        "meshes": [
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "COLOR_0": {colours}}}, "indices": {idx}, "material": 0}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "COLOR_0": {colours}}}, "indices": {idx}, "material": 1}}]}}
        ]"#
    );
    let loaded = load("vertex-alphas", &members, &b, &[]);
    let (_scene, hit, ctx) = hit_at(&loaded.desc, 0.75, 0.25);
    let BsdfDesc::Mask { opacity, .. } = &loaded.desc.shapes[hit.shape as usize].material.front else {
        panic!("{:?}", loaded.desc.shapes[0].material)
    };
    // Barycentrics 0.25, 0.5, 0.25 of alphas 1, 0.5, 0: 0.5; times the factor's 0.8.
    assert!((opacity.eval_f32(&ctx) - 0.4).abs() < 1e-5, "{}", opacity.eval_f32(&ctx));
    assert!(matches!(loaded.desc.shapes[1].material.front, BsdfDesc::Principled(_)), "OPAQUE has no mask");
    // Cut-outs are holes: paths and shadow rays pass them without a bounce.
    assert!(loaded.desc.integrator.volumetric);
}

/// The opacity of each alpha mode at texel centres of an RGBA texture whose alphas straddle
/// the cutoff (127/255 < 0.5 ≤ 128/255), and the cases that need no mask.
#[test]
fn alpha_modes_become_mask_opacities() {
    let mut b = Buffers::default();
    let [p, _, _, idx] = square(&mut b, false);
    let uv_left = b.floats(&[0.25, 0.5].repeat(4), "VEC2");
    let uv_right = b.floats(&[0.75, 0.5].repeat(4), "VEC2");
    let base = r#""baseColorTexture": {"index": 0}"#;
    // One primitive per material on the left texel, and the textured ones again on the right.
    let prim = |m: usize, uv: usize| {
        format!(r#"{{"attributes": {{"POSITION": {p}, "TEXCOORD_0": {uv}}}, "indices": {idx}, "material": {m}}}"#)
    };
    let left: Vec<String> = (0..7).map(|m| prim(m, uv_left)).collect();
    let right: Vec<String> = (0..3).map(|m| prim(m, uv_right)).collect();
    let members = format!(
        r#""scenes": [{{"nodes": [0, 1]}}],
        "nodes": [{{"mesh": 0}}, {{"mesh": 1, "translation": [2, 0, 0]}}],
        "images": [{{"uri": "a.png"}}], "samplers": [{{"magFilter": 9728}}], "textures": [{{"source": 0, "sampler": 0}}],
        "materials": [
            {{"alphaMode": "MASK", "pbrMetallicRoughness": {{{base}}}}},
            {{"alphaMode": "MASK", "alphaCutoff": 0.25, "pbrMetallicRoughness": {{{base}, "baseColorFactor": [1, 1, 1, 0.5]}}}},
            {{"alphaMode": "BLEND", "pbrMetallicRoughness": {{{base}, "baseColorFactor": [1, 1, 1, 0.5]}}}},
            {{"alphaMode": "BLEND", "pbrMetallicRoughness": {{"baseColorFactor": [1, 1, 1, 0.3]}}}},
            {{"alphaMode": "MASK", "alphaCutoff": 0.6, "pbrMetallicRoughness": {{"baseColorFactor": [1, 1, 1, 0.5]}}}},
            {{"alphaMode": "OPAQUE", "pbrMetallicRoughness": {{{base}, "baseColorFactor": [1, 1, 1, 0.1]}}}},
            {{"alphaMode": "BLEND"}}
        ],
        "meshes": [{{"primitives": [{}]}}, {{"primitives": [{}]}}]"#,
        left.join(", "),
        right.join(", ")
    );
    let loaded = load("alpha", &members, &b, &[("a.png", row(&[[255, 255, 255, 127], [255, 255, 255, 128]]))]);
    let shapes = &loaded.desc.shapes;
    let opacity = |shape: usize, u: f32| match &shapes[shape].material.front {
        BsdfDesc::Mask { opacity, .. } => Some(opacity.eval_f32(&TextureContext::at_uv(Vec2::new(u, 0.5)))),
        _ => None,
    };
    // MASK at 0.5: the texel below the cutoff is cut out, the one at it kept.
    assert_eq!((opacity(0, 0.25), opacity(7, 0.75)), (Some(0.0), Some(1.0)));
    // MASK at 0.25 of alpha × 0.5: 0.249 is cut, 0.251 kept.
    assert_eq!((opacity(1, 0.25), opacity(8, 0.75)), (Some(0.0), Some(1.0)));
    // BLEND: the product itself.
    let blend = (opacity(2, 0.25).unwrap(), opacity(9, 0.75).unwrap());
    assert!((blend.0 - 0.5 * 127.0 / 255.0).abs() < 1e-6 && (blend.1 - 0.5 * 128.0 / 255.0).abs() < 1e-6, "{blend:?}");
    assert_eq!(opacity(3, 0.5), Some(0.3), "a constant BLEND alpha");
    assert_eq!(opacity(4, 0.5), Some(0.0), "a constant alpha below the cutoff");
    assert!(matches!(shapes[4].material.front, BsdfDesc::Mask { opacity: Texture::Constant(_), .. }));
    // OPAQUE ignores alpha; BLEND of alpha 1 needs no mask.
    assert_eq!((opacity(5, 0.25), opacity(6, 0.5)), (None, None));
    assert!(matches!(shapes[5].material.front, BsdfDesc::Principled(_)));
}

/// KHR_materials_specular on the principled parameters, _clearcoat and _sheen on glTF's
/// layers over it (factors times textures: clearcoat roughness in G, sheen roughness in A,
/// the coat's normal map with its scale), without warnings.
#[test]
fn specular_clearcoat_and_sheen_map_onto_principled() {
    let mut b = Buffers::default();
    let [p, _, _, idx] = square(&mut b, false);
    let members = format!(
        r#""scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
        "extensionsUsed": ["KHR_materials_specular", "KHR_materials_clearcoat", "KHR_materials_sheen"],
        "images": [{{"uri": "n.png"}}], "textures": [{{"source": 0}}],
        "materials": [{{"extensions": {{
            "KHR_materials_specular": {{"specularFactor": 0.5, "specularColorFactor": [1, 0.5, 0.25]}},
            "KHR_materials_clearcoat": {{"clearcoatFactor": 0.8, "clearcoatRoughnessFactor": 0.5,
                "clearcoatRoughnessTexture": {{"index": 0}}, "clearcoatNormalTexture": {{"index": 0, "scale": 0.5}}}},
            "KHR_materials_sheen": {{"sheenColorFactor": [0.5, 0.25, 0.1], "sheenRoughnessFactor": 0.3,
                "sheenRoughnessTexture": {{"index": 0}}}}
        }}}}],
        "meshes": [{{"primitives": [{{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": 0}}, {{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": 0}}]}}]"#
    );
    let loaded = load("layers", &members, &b, &[("n.png", row(&[[128, 64, 255, 200]]))]);
    let BsdfDesc::Principled(d) = &loaded.desc.shapes[0].material.front else { panic!() };
    assert_eq!(
        (d.spec_weight.clone(), d.spec_color.clone()),
        (Texture::value(0.5), Texture::Constant(Rgb::new(1.0, 0.5, 0.25)))
    );
    let ctx = TextureContext::default();
    assert_eq!(d.gltf_coat, Texture::value(0.8));
    let coat_roughness = d.gltf_coat_roughness.eval_f32(&ctx);
    assert!((coat_roughness - 0.5 * 64.0 / 255.0).abs() < 1e-6, "{coat_roughness}");
    assert_eq!(d.gltf_sheen_color, Texture::Constant(Rgb::new(0.5, 0.25, 0.1)));
    let sheen_roughness = d.gltf_sheen_roughness.eval_f32(&ctx);
    assert!((sheen_roughness - 0.3 * 200.0 / 255.0).abs() < 1e-6, "{sheen_roughness}");
    // Mitsuba's own clearcoat and sheen lobes stay off.
    assert_eq!((d.clearcoat.clone(), d.sheen.clone()), (Texture::value(0.0), Texture::value(0.0)));
    // The coat's normal map, re-encoded with its scale: (n·(s, s, 1) + 1)/2 for the texel's
    // n = 2c − 1.
    let n = d.gltf_coat_normal.as_ref().expect("a coat normal map").eval(&ctx);
    let decode = |c: u8| 2.0 * c as f32 / 255.0 - 1.0;
    let expect = Rgb::new(decode(128) * 0.5, decode(64) * 0.5, decode(255)).map(|v| (v + 1.0) * 0.5);
    assert!((0..3).all(|c| (n[c] - expect[c]).abs() < 1e-6), "{n:?} vs {expect:?}");
    // No word about the materials (only that the scene has no lamps).
    assert!(
        !loaded.warnings.iter().any(|w| w.contains("material") || w.contains("clearcoat") || w.contains("sheen")),
        "{:?}",
        loaded.warnings
    );
}

/// KHR_materials_iridescence on the principled thin film, the extension listed as required
/// (which the `gltf` crate alone refuses): the weight is the factor × texture R, the
/// thickness lerp(minimum, maximum, texture G), read at two texels; without a thickness
/// texture the thickness is the maximum; the spec's defaults; a factor of 0 is no film.
#[test]
fn iridescence_maps_onto_the_principled_thin_film() {
    let mut b = Buffers::default();
    let [p, _, uv, idx] = square(&mut b, false);
    let members = format!(
        r#""scenes": [{{"nodes": [0, 1, 2]}}],
        "extensionsUsed": ["KHR_materials_iridescence"], "extensionsRequired": ["KHR_materials_iridescence"],
        "nodes": [{{"mesh": 0}}, {{"mesh": 1, "translation": [2, 0, 0]}}, {{"mesh": 2, "translation": [4, 0, 0]}}],
        "images": [{{"uri": "film.png"}}], "samplers": [{{"magFilter": 9728}}], "textures": [{{"source": 0, "sampler": 0}}],
        "materials": [
            {{"extensions": {{"KHR_materials_iridescence": {{"iridescenceFactor": 0.5, "iridescenceTexture": {{"index": 0}},
                "iridescenceIor": 1.8, "iridescenceThicknessMinimum": 200, "iridescenceThicknessMaximum": 600,
                "iridescenceThicknessTexture": {{"index": 0}}}}}}}},
            {{"extensions": {{"KHR_materials_iridescence": {{"iridescenceFactor": 1}}}}}},
            {{"extensions": {{"KHR_materials_iridescence": {{"iridescenceFactor": 0, "iridescenceIor": 2}}}}}}
        ],
        "meshes": [
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "TEXCOORD_0": {uv}}}, "indices": {idx}, "material": 0}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": 1}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": 2}}]}}
        ]"#
    );
    // Texel 0: weight 1, thickness ratio 0; texel 1: weight 128/255, ratio 1 (u = x on the square).
    let loaded = load("iridescence", &members, &b, &[("film.png", row(&[[255, 0, 0, 255], [128, 255, 0, 255]]))]);
    for (x, weight, thickness) in [(0.25, 0.5, 200.0), (0.75, 0.5 * 128.0 / 255.0, 600.0)] {
        let (_scene, hit, ctx) = hit_at(&loaded.desc, x, 0.5);
        let BsdfDesc::Principled(d) = &loaded.desc.shapes[hit.shape as usize].material.front else { panic!() };
        assert_eq!(d.iridescence_eta, 1.8);
        let (w, t) = (d.iridescence.eval_f32(&ctx), d.iridescence_thickness.eval_f32(&ctx));
        assert!((w - weight).abs() < 1e-6 && (t - thickness).abs() < 1e-3, "at x = {x}: {w} {t}");
    }
    let BsdfDesc::Principled(d) = &loaded.desc.shapes[1].material.front else { panic!() };
    assert_eq!(
        (d.iridescence.clone(), d.iridescence_eta, d.iridescence_thickness.clone()),
        (Texture::value(1.0), 1.3, Texture::value(400.0))
    );
    let BsdfDesc::Principled(d) = &loaded.desc.shapes[2].material.front else { panic!() };
    assert_eq!(d.iridescence, Texture::value(0.0));
    assert!(!loaded.warnings.iter().any(|w| w.contains("KHR_materials_iridescence")), "{:?}", loaded.warnings);
    // A required extension that is not handled is still refused, named.
    let members = members.replace(
        r#""extensionsRequired": ["KHR_materials_iridescence"]"#,
        r#""extensionsRequired": ["KHR_materials_iridescence", "EXT_unknown"]"#,
    );
    let e = load_err("iridescence-and-unknown", &members, &b);
    assert_eq!(e.kind, ErrorKind::Unsupported, "{e}");
    assert!(e.to_string().contains("required glTF extension EXT_unknown"), "{e}");
}

/// KHR_materials_anisotropy, listed as required: strength = factor × texture B, direction =
/// the texture's RG decoded to [−1, 1]² and turned by anisotropyRotation (counter-clockwise),
/// (cos, sin) of the rotation without a texture; strength 0 is no anisotropy; a primitive
/// without TANGENT gets generated tangents. Through `Material::at` on a square whose tangent
/// is +x, the highlight of a quarter-turned anisotropic metal spreads along +y (the
/// bitangent), that of an unturned one along +x.
#[test]
fn anisotropy_turns_the_specular_lobe() {
    let mut b = Buffers::default();
    let [p, n, uv, idx] = square(&mut b, false);
    let tangent = b.floats(&[1.0, 0.0, 0.0, 1.0].repeat(4), "VEC4");
    let members = format!(
        r#""scenes": [{{"nodes": [0, 1, 2, 3]}}],
        "extensionsUsed": ["KHR_materials_anisotropy"], "extensionsRequired": ["KHR_materials_anisotropy"],
        "nodes": [{{"mesh": 0}}, {{"mesh": 1, "translation": [2, 0, 0]}}, {{"mesh": 2, "translation": [4, 0, 0]}}, {{"mesh": 3, "translation": [6, 0, 0]}}],
        "images": [{{"uri": "aniso.png"}}], "samplers": [{{"magFilter": 9728}}], "textures": [{{"source": 0, "sampler": 0}}],
        "materials": [
            {{"pbrMetallicRoughness": {{"roughnessFactor": 0.3}}, "extensions": {{"KHR_materials_anisotropy": {{"anisotropyStrength": 0.9, "anisotropyRotation": 1.5707963}}}}}},
            {{"pbrMetallicRoughness": {{"roughnessFactor": 0.3}}, "extensions": {{"KHR_materials_anisotropy": {{"anisotropyStrength": 0.9}}}}}},
            {{"extensions": {{"KHR_materials_anisotropy": {{"anisotropyStrength": 0.5, "anisotropyRotation": 0.4, "anisotropyTexture": {{"index": 0}}}}}}}},
            {{"extensions": {{"KHR_materials_anisotropy": {{"anisotropyRotation": 0.4}}}}}}
        ],
        "meshes": [
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "NORMAL": {n}, "TEXCOORD_0": {uv}, "TANGENT": {tangent}}}, "indices": {idx}, "material": 0}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "NORMAL": {n}, "TEXCOORD_0": {uv}, "TANGENT": {tangent}}}, "indices": {idx}, "material": 1}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "NORMAL": {n}, "TEXCOORD_0": {uv}}}, "indices": {idx}, "material": 2}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "TEXCOORD_0": {uv}}}, "indices": {idx}, "material": 3}}]}}
        ]"#
    );
    // One texel: direction (0.6, 0.8) encoded (204, 230), strength 128/255.
    let loaded = load("anisotropy", &members, &b, &[("aniso.png", row(&[[204, 230, 128, 255]]))]);
    assert!(!loaded.warnings.iter().any(|w| w.contains("KHR_materials_anisotropy")), "{:?}", loaded.warnings);
    let desc = |s: usize| {
        let BsdfDesc::Principled(d) = &loaded.desc.shapes[s].material.front else { panic!() };
        d.clone()
    };
    // Strength and direction, with and without the texture.
    let (_scene, _hit, ctx) = hit_at(&loaded.desc, 4.5, 0.5);
    let a = desc(2).gltf_anisotropy.expect("anisotropy");
    assert!((a.strength.eval_f32(&ctx) - 0.5 * 128.0 / 255.0).abs() < 1e-6);
    let (x, y) = (2.0 * 204.0 / 255.0 - 1.0, 2.0 * 230.0 / 255.0 - 1.0);
    let (s, c) = 0.4f32.sin_cos();
    let t = a.direction.eval(&ctx);
    assert!((t.r - (c * x - s * y)).abs() < 1e-5 && (t.g - (s * x + c * y)).abs() < 1e-5, "{t:?}");
    let a = desc(0).gltf_anisotropy.expect("anisotropy");
    assert_eq!(a.strength, Texture::value(0.9));
    let t = a.direction.eval(&ctx);
    assert!(t.r.abs() < 1e-6 && (t.g - 1.0).abs() < 1e-6, "{t:?}");
    assert!(desc(3).gltf_anisotropy.is_none(), "strength 0 (the default) is isotropic");
    assert!(loaded.desc.shapes[2].mesh.tangents.is_some(), "tangents generated for the anisotropy");
    // The lobe's orientation in the world, seen from straight above.
    let spread = |x: f32, dir: Vec3| {
        let (scene, hit, ctx) = hit_at(&loaded.desc, x, 0.5);
        let bsdf = scene.material(&hit).at(hit.n_shading, Vec3::Z, &ctx).unwrap();
        let wi = (Vec3::Z * 0.9 + dir * 0.44).normalize();
        bsdf.eval(Vec3::Z, wi, lightpath::bsdf::TransportMode::Radiance).g
    };
    assert!(spread(0.5, Vec3::Y) > 3.0 * spread(0.5, Vec3::X), "turned a quarter: along +y");
    assert!(spread(2.5, Vec3::X) > 3.0 * spread(2.5, Vec3::Y), "unturned: along the tangent +x");
    // Out of range strengths are clamped, with a warning; a rotation that is not a number is an error.
    let clamped = members.replace(r#""anisotropyStrength": 0.9}"#, r#""anisotropyStrength": 1.5}"#);
    let loaded = load("anisotropy-clamped", &clamped, &b, &[("aniso.png", row(&[[204, 230, 128, 255]]))]);
    assert!(
        loaded.warnings.iter().any(|w| w.contains("anisotropyStrength 1.5 is outside [0, 1]")),
        "{:?}",
        loaded.warnings
    );
    let BsdfDesc::Principled(d) = &loaded.desc.shapes[1].material.front else { panic!() };
    assert_eq!(d.gltf_anisotropy.as_ref().unwrap().strength, Texture::value(1.0));
    let broken = members.replace(r#""anisotropyRotation": 0.4}"#, r#""anisotropyRotation": "left"}"#);
    let path = write("anisotropy-broken", &broken, &b, &[("aniso.png", row(&[[204, 230, 128, 255]]))]);
    let e = load_scene(&path, &[]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Invalid, "{e}");
    assert!(e.to_string().contains("KHR_materials_anisotropy anisotropyRotation is not a number"), "{e}");
}

/// KHR_mesh_quantization: the unit square with positions as unsigned shorts (0 or 1000, the
/// node scaling them by 10⁻³), normals and tangents as normalised bytes, uvs as normalised
/// unsigned shorts, loads as its float twin does; 32-bit integer positions or uvs (which
/// the `gltf` crate's checks let through) are errors naming the primitive.
#[test]
fn quantized_attributes_load_as_their_float_twins() {
    let mut b = Buffers::default();
    let [p, n, uv, idx] = square(&mut b, false);
    let tangent = b.floats(&[1.0, 0.0, 0.0, -1.0].repeat(4), "VEC4");
    let le16 = |v: &[u16], pad: usize| -> Vec<u8> {
        v.chunks(pad)
            .flat_map(|c| {
                let mut e: Vec<u8> = c.iter().flat_map(|x| x.to_le_bytes()).collect();
                e.resize(8, 0);
                e
            })
            .collect()
    };
    let qp = b.quantized(&le16(&[0, 0, 0, 1000, 0, 0, 1000, 1000, 0, 0, 1000, 0], 3), 5123, false, "VEC3", 4, 8);
    // Positions carry their bounds (the spec requires them).
    let with_bounds = |a: &str, max: f32| a.replace('}', &format!(r#", "min": [0, 0, 0], "max": [{max}, {max}, 0]}}"#));
    b.accessors[qp] = with_bounds(&b.accessors[qp], 1000.0);
    let qn = b.quantized(&[0u8, 0, 127, 0].repeat(4), 5120, true, "VEC3", 4, 4);
    let qt = b.quantized(&[127u8, 0, 0, 129].repeat(4), 5120, true, "VEC4", 4, 4);
    let quv: Vec<u8> = [0u16, 65535, 65535, 65535, 65535, 0, 0, 0].iter().flat_map(|x| x.to_le_bytes()).collect();
    let quv = b.quantized(&quv, 5123, true, "VEC2", 4, 4);
    let members = |q: [usize; 4], scale: f32| {
        format!(
            r#""scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0, "scale": [{scale}, {scale}, {scale}]}}],
            "extensionsUsed": ["KHR_mesh_quantization"], "extensionsRequired": ["KHR_mesh_quantization"],
            "meshes": [{{"primitives": [{{"attributes": {{"POSITION": {}, "NORMAL": {}, "TEXCOORD_0": {}, "TANGENT": {}}}, "indices": {idx}}}]}}]"#,
            q[0], q[1], q[2], q[3]
        )
    };
    let float = load("unquantized", &members([p, n, uv, tangent], 1.0), &b, &[]);
    let quantized = load("quantized", &members([qp, qn, quv, qt], 0.001), &b, &[]);
    assert!(!quantized.warnings.iter().any(|w| w.contains("quantization")), "{:?}", quantized.warnings);
    let (a, q) = (&float.desc.shapes[0].mesh, &quantized.desc.shapes[0].mesh);
    let close = |x: &[f32], y: &[f32]| x.iter().zip(y).all(|(x, y)| (x - y).abs() < 1e-5);
    for (x, y) in a.positions.iter().zip(&q.positions) {
        assert!(close(&x.to_array(), &y.to_array()), "{x} vs {y}");
    }
    for (x, y) in a.normals.as_ref().unwrap().iter().zip(q.normals.as_ref().unwrap()) {
        assert!(close(&x.to_array(), &y.to_array()), "{x} vs {y}");
    }
    for (x, y) in a.uvs.as_ref().unwrap().iter().zip(q.uvs.as_ref().unwrap()) {
        assert!(close(&x.to_array(), &y.to_array()), "{x} vs {y}");
    }
    for (x, y) in a.tangents.as_ref().unwrap().iter().zip(q.tangents.as_ref().unwrap()) {
        assert!(close(&x.to_array(), &y.to_array()), "byte −127 is −1: {x} vs {y}");
    }
    let u32s = b.quantized(&[0u8; 48], 5125, false, "VEC3", 4, 12);
    b.accessors[u32s] = with_bounds(&b.accessors[u32s], 0.0);
    let uvs_u32 = b.quantized(&[0u8; 32], 5125, false, "VEC2", 4, 8);
    // 6-byte positions in a 4-byte stride overrun each other: an error, not a panic.
    let short = b.quantized(&[0u8; 24], 5123, false, "VEC3", 4, 4);
    b.accessors[short] = with_bounds(&b.accessors[short], 0.0);
    let e = load_err("quantized-stride", &members([short, qn, quv, qt], 1.0), &b);
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("do not fit its view's 4-byte stride"), "{e}");
    for (tag, q, needle) in [
        ("quantized-u32", [u32s, qn, quv, qt], "Positions: accessor"),
        ("quantized-uv-u32", [qp, qn, uvs_u32, qt], "TexCoords(0): accessor"),
    ] {
        let e = load_err(tag, &members(q, 1.0), &b);
        let text = e.to_string();
        assert!(e.kind == ErrorKind::Invalid && text.contains(needle) && text.contains("unsigned 32-bit"), "{e}");
        assert!(text.contains("primitive 0") && text.contains("scene.gltf"), "{e}");
    }
}

/// KHR_materials_diffuse_transmission on the principled diffuse lobe: the share is the factor
/// × texture A, the colour the colour factor × texture (sRGB), read at a texel; the thin
/// surface is two-sided although not doubleSided; on a volume boundary it is dropped with a
/// warning; factors outside [0, 1] are errors.
#[test]
fn diffuse_transmission_maps_onto_the_diffuse_lobe() {
    let mut b = Buffers::default();
    let [p, _, uv, idx] = square(&mut b, false);
    let members = |extra: &str| {
        format!(
            r#""scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
            "extensionsUsed": ["KHR_materials_diffuse_transmission"],
            "images": [{{"uri": "dt.png"}}], "samplers": [{{"magFilter": 9728}}], "textures": [{{"source": 0, "sampler": 0}}],
            "materials": [{{"extensions": {{"KHR_materials_diffuse_transmission": {{"diffuseTransmissionFactor": 0.5,
                "diffuseTransmissionTexture": {{"index": 0}}, "diffuseTransmissionColorFactor": [1, 0.5, 0.25],
                "diffuseTransmissionColorTexture": {{"index": 0}}}}{extra}}}}}],
            "meshes": [{{"primitives": [{{"attributes": {{"POSITION": {p}, "TEXCOORD_0": {uv}}}, "indices": {idx}, "material": 0}}]}}]"#
        )
    };
    let texel = row(&[[255, 128, 0, 204]]);
    let loaded = load("diffuse-through", &members(""), &b, &[("dt.png", texel.clone())]);
    assert!(!loaded.warnings.iter().any(|w| w.contains("diffuse_transmission")), "{:?}", loaded.warnings);
    let material = &loaded.desc.shapes[0].material;
    assert!(material.back.is_some(), "thin diffuse transmission is two-sided");
    let BsdfDesc::Principled(d) = &material.front else { panic!("{material:?}") };
    let (_scene, _hit, ctx) = hit_at(&loaded.desc, 0.5, 0.5);
    assert!((d.gltf_diffuse_transmission.eval_f32(&ctx) - 0.5 * 204.0 / 255.0).abs() < 1e-6);
    let c = d.gltf_diffuse_transmission_color.eval(&ctx);
    let want = Rgb::new(1.0, 0.5 * lightpath::texture::srgb_to_linear(128.0 / 255.0), 0.0);
    assert!((c.r - want.r).abs() < 1e-5 && (c.g - want.g).abs() < 1e-5 && c.b == 0.0, "{c:?} vs {want:?}");
    let volume =
        r#", "KHR_materials_transmission": {"transmissionFactor": 1}, "KHR_materials_volume": {"thicknessFactor": 1}"#;
    let loaded = load("diffuse-through-volume", &members(volume), &b, &[("dt.png", texel.clone())]);
    assert!(
        loaded.warnings.iter().any(|w| w.contains("diffuse_transmission") && w.contains("volume")),
        "{:?}",
        loaded.warnings
    );
    let BsdfDesc::Principled(d) = &loaded.desc.shapes[0].material.front else { panic!() };
    assert!(!d.has_diffuse_transmission());
    let path = write(
        "diffuse-through-bad",
        &members("").replace(r#""diffuseTransmissionFactor": 0.5"#, r#""diffuseTransmissionFactor": 1.5"#),
        &b,
        &[("dt.png", texel)],
    );
    let e = load_scene(&path, &[]).unwrap_err();
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("must lie in [0, 1]"), "{e}");
}

/// Transmission without KHR_materials_volume, or with thickness 0, is thin-walled (a blend
/// with a principled sheet); with a thickness the surface is a one-sided refracting
/// boundary whose interior absorbs σ_a = −ln(attenuationColor)/attenuationDistance.
#[test]
fn transmission_is_thin_or_bounds_an_absorbing_volume() {
    let mut b = Buffers::default();
    let [p, _, _, idx] = square(&mut b, false);
    let prims: Vec<String> = (0..4)
        .map(|m| format!(r#"{{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": {m}}}"#))
        .collect();
    let members = format!(
        r#""scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
        "extensionsUsed": ["KHR_materials_transmission", "KHR_materials_volume"],
        "materials": [
            {{"extensions": {{"KHR_materials_transmission": {{"transmissionFactor": 0.7}}}}, "pbrMetallicRoughness": {{"metallicFactor": 0}}}},
            {{"extensions": {{"KHR_materials_transmission": {{"transmissionFactor": 1}}, "KHR_materials_volume": {{"thicknessFactor": 0}}}}, "pbrMetallicRoughness": {{"metallicFactor": 0}}}},
            {{"doubleSided": true, "extensions": {{"KHR_materials_transmission": {{"transmissionFactor": 1}},
              "KHR_materials_volume": {{"thicknessFactor": 0.5, "attenuationColor": [0.5, 0.25, 1], "attenuationDistance": 2}}}}}},
            {{"extensions": {{"KHR_materials_transmission": {{"transmissionFactor": 1}}, "KHR_materials_volume": {{"thicknessFactor": 1}}}}}}
        ],
        "meshes": [{{"primitives": [{}]}}]"#,
        prims.join(", ")
    );
    let loaded = load("volume", &members, &b, &[]);
    let shapes = &loaded.desc.shapes;
    for (s, weight) in [(0, 0.7), (1, 1.0)] {
        let BsdfDesc::Blend { weight: w, bsdfs } = &shapes[s].material.front else {
            panic!("{:?}", shapes[s].material)
        };
        assert_eq!(*w, Texture::value(weight));
        assert!(matches!((&bsdfs[0].front, &bsdfs[1].front), (BsdfDesc::Principled(_), BsdfDesc::PrincipledThin(_))));
        let BsdfDesc::Principled(opaque) = &bsdfs[0].front else { unreachable!() };
        assert_eq!(opaque.spec_trans, Texture::value(0.0));
        assert_eq!(shapes[s].media, MediumBoundary::None);
    }
    let BsdfDesc::Principled(glass) = &shapes[2].material.front else { panic!("{:?}", shapes[2].material) };
    assert_eq!(glass.spec_trans, Texture::value(1.0));
    assert!(shapes[2].material.back.is_none(), "doubleSided does not apply to volume boundaries");
    let MediumBoundary::Interior(ref interior) = shapes[2].media else { panic!("{:?}", shapes[2].media) };
    assert!(interior.sigma_s.is_black());
    let sigma = interior.sigma_a;
    let expect = Rgb::new(2f32.ln() / 2.0, 4f32.ln() / 2.0, 0.0);
    assert!((sigma.r - expect.r).abs() < 1e-6 && (sigma.g - expect.g).abs() < 1e-6 && sigma.b == 0.0, "{sigma:?}");
    // The default attenuation distance is infinite: a clear interior is none at all.
    assert_eq!(shapes[3].media, MediumBoundary::None);
    assert!(matches!(shapes[3].material.front, BsdfDesc::Principled(_)));
}

/// `KHR_materials_dispersion` makes a volume boundary's index vary as the extension defines
/// it: η_d = ior at the d line and Abbe number V_d = 20/dispersion, so that
/// (η_F − η_C) = (η_d − 1)/V_d (the Abbe number's definition, from the F and C lines). A
/// thin-walled material and dispersion 0 do not disperse; a negative value is an error.
#[test]
fn dispersion_varies_a_volume_boundarys_index() {
    let mut b = Buffers::default();
    let [p, _, _, idx] = square(&mut b, false);
    let prims: Vec<String> = (0..3)
        .map(|m| format!(r#"{{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": {m}}}"#))
        .collect();
    let members = |dispersion: &str| {
        format!(
            r#""scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
            "extensionsUsed": ["KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_dispersion", "KHR_materials_ior"],
            "materials": [
                {{"extensions": {{"KHR_materials_transmission": {{"transmissionFactor": 1}}, "KHR_materials_volume": {{"thicknessFactor": 1}},
                  "KHR_materials_ior": {{"ior": 1.7}}, "KHR_materials_dispersion": {{"dispersion": {dispersion}}}}}}},
                {{"extensions": {{"KHR_materials_transmission": {{"transmissionFactor": 1}},
                  "KHR_materials_dispersion": {{"dispersion": 1}}}}, "pbrMetallicRoughness": {{"metallicFactor": 0}}}},
                {{"extensions": {{"KHR_materials_transmission": {{"transmissionFactor": 1}}, "KHR_materials_volume": {{"thicknessFactor": 1}},
                  "KHR_materials_dispersion": {{}}}}}}
            ],
            "meshes": [{{"primitives": [{}]}}]"#,
            prims.join(", ")
        )
    };
    let loaded = load("dispersion", &members("0.5"), &b, &[]);
    assert!(!loaded.warnings.iter().any(|w| w.contains("material")), "{:?}", loaded.warnings);
    let shapes = &loaded.desc.shapes;
    let BsdfDesc::Principled(glass) = &shapes[0].material.front else { panic!("{:?}", shapes[0].material) };
    let d = glass.dispersion.as_ref().expect("disperses");
    let v_d = 20.0 / 0.5;
    assert!((d.eta(587.56) - 1.7).abs() < 1e-5, "{}", d.eta(587.56));
    let spread = d.eta(486.13) - d.eta(656.27);
    assert!((spread - 0.7 / v_d).abs() < 1e-3 * 0.7 / v_d, "{spread} against {}", 0.7 / v_d);
    assert!(d.eta(400.0) > d.eta(700.0));
    assert!(shapes[0].material.disperses());
    assert!(!shapes[1].material.disperses(), "thin-walled");
    assert!(!shapes[2].material.disperses(), "dispersion 0 by default");
    let e = load_scene(&write("dispersion-bad", &members("-1"), &b, &[]), &[]).unwrap_err();
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("KHR_materials_dispersion"), "{e}");
}

/// `KHR_materials_variants`: by default each primitive keeps its own material; `--variant`
/// (`LoadOptions::variant`) swaps in the material a primitive maps that variant to, and leaves
/// primitives that do not map it alone. An unknown name is an error listing the file's
/// variants, and the option is refused for formats without variants.
#[test]
fn material_variants_swap_mapped_materials() {
    use lightpath_scene::{load_scene_with, LoadOptions};
    let mut b = Buffers::default();
    let [p, _, _, idx] = square(&mut b, false);
    let prim = |mappings: &str| {
        format!(
            r#"{{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": 0,
                "extensions": {{"KHR_materials_variants": {{"mappings": [{mappings}]}}}}}}"#
        )
    };
    let members = format!(
        r#""scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
        "extensionsUsed": ["KHR_materials_variants"],
        "extensions": {{"KHR_materials_variants": {{"variants": [{{"name": "red"}}, {{"name": "blue"}}]}}}},
        "materials": [
            {{"pbrMetallicRoughness": {{"baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": 0}}}},
            {{"pbrMetallicRoughness": {{"baseColorFactor": [0.8, 0.1, 0.1, 1], "metallicFactor": 0}}}},
            {{"pbrMetallicRoughness": {{"baseColorFactor": [0.1, 0.1, 0.8, 1], "metallicFactor": 0}}}}
        ],
        "meshes": [{{"primitives": [{}, {}]}}]"#,
        prim(r#"{"material": 1, "variants": [0]}, {"material": 2, "variants": [1]}"#),
        prim(r#"{"material": 1, "variants": [0]}"#)
    );
    let path = write("variants", &members, &b, &[]);
    let colours = |variant: Option<&str>| -> Vec<Rgb> {
        let loaded = load_scene_with(&path, &LoadOptions { variant, ..LoadOptions::default() })
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(!loaded.warnings.iter().any(|w| w.contains("KHR_materials_variants")), "{:?}", loaded.warnings);
        loaded
            .desc
            .shapes
            .iter()
            .map(|s| match &s.material.front {
                BsdfDesc::Principled(d) => d.base_color.constant().unwrap(),
                other => panic!("{other:?}"),
            })
            .collect()
    };
    let (grey, red, blue) = (Rgb::splat(0.5), Rgb::new(0.8, 0.1, 0.1), Rgb::new(0.1, 0.1, 0.8));
    assert_eq!(colours(None), vec![grey, grey]);
    assert_eq!(colours(Some("red")), vec![red, red]);
    assert_eq!(colours(Some("blue")), vec![blue, grey], "the second primitive does not map blue");
    let e = load_scene_with(&path, &LoadOptions { variant: Some("green"), ..LoadOptions::default() }).unwrap_err();
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("red, blue"), "{e}");
    let pbrt = temp_dir("variants-pbrt").join("scene.pbrt");
    std::fs::write(&pbrt, "WorldBegin\n").unwrap();
    let e = load_scene_with(&pbrt, &LoadOptions { variant: Some("red"), ..LoadOptions::default() }).unwrap_err();
    assert!(e.to_string().contains("--variant"), "{e}");
}

/// Malformed extension data and texture references are errors naming the material.
#[test]
fn malformed_extension_data_is_an_error() {
    let mut b = Buffers::default();
    let [p, _, _, idx] = square(&mut b, false);
    for (tag, ext, needle) in [
        (
            "no-index",
            r#""KHR_materials_clearcoat": {"clearcoatFactor": 1, "clearcoatTexture": {"texCoord": 0}}"#,
            "clearcoatTexture has no texture index",
        ),
        ("bad-number", r#""KHR_materials_clearcoat": {"clearcoatFactor": "much"}"#, "clearcoatFactor is not a number"),
        (
            "bad-color",
            r#""KHR_materials_sheen": {"sheenColorFactor": [1, 0]}"#,
            "sheenColorFactor is not an array of 3 numbers",
        ),
        (
            "no-texture",
            r#""KHR_materials_sheen": {"sheenColorFactor": [1, 1, 1], "sheenColorTexture": {"index": 5}}"#,
            "texture 5 does not exist",
        ),
        (
            "film-ior",
            r#""KHR_materials_iridescence": {"iridescenceFactor": 1, "iridescenceIor": 0.5}"#,
            "iridescenceIor 0.5 is below 1",
        ),
        (
            "film-thickness",
            r#""KHR_materials_iridescence": {"iridescenceFactor": 1, "iridescenceThicknessMinimum": -5}"#,
            "thickness range [-5, 400] nm",
        ),
        (
            "film-factor",
            r#""KHR_materials_iridescence": {"iridescenceFactor": 2}"#,
            "iridescenceFactor 2 is outside [0, 1]",
        ),
    ] {
        let members = format!(
            r#""scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
            "materials": [{{"name": "broken", "extensions": {{{ext}}}}}],
            "meshes": [{{"primitives": [{{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": 0}}]}}]"#
        );
        let e = load_err(tag, &members, &b);
        assert_eq!(e.kind, ErrorKind::Invalid, "{tag}: {e}");
        let text = e.to_string();
        assert!(text.contains(needle) && text.contains("scene.gltf"), "{tag}: {text}");
        assert!(needle.starts_with("texture") || text.contains("material 0 (broken)"), "{tag}: {text}");
    }
}

/// KHR_materials_pbrSpecularGlossiness, listed as required, in place of metallic–roughness:
/// the diffuse colour times 1 − max(F0), roughness 1 − glossiness, no metal; constant
/// factors, and textures (specular in sRGB RGB, glossiness in linear A) read at a texel. The
/// resulting BSDF reflects F0 at normal incidence, as Schlick's Fresnel of the extension does:
/// with a black diffuse, f(n, n) = F0·D(n)·G/4 with GGX's D(n) = 1/(π α²), α = (1 − g)² and
/// G(n, n) = 1.
#[test]
fn specular_glossiness_maps_onto_principled() {
    let mut b = Buffers::default();
    let [p, _, uv, idx] = square(&mut b, false);
    let members = format!(
        r#""scenes": [{{"nodes": [0, 1, 2]}}],
        "extensionsUsed": ["KHR_materials_pbrSpecularGlossiness"],
        "extensionsRequired": ["KHR_materials_pbrSpecularGlossiness"],
        "nodes": [{{"mesh": 0}}, {{"mesh": 1, "translation": [2, 0, 0]}}, {{"mesh": 2, "translation": [4, 0, 0]}}],
        "images": [{{"uri": "sg.png"}}, {{"uri": "d.png"}}],
        "samplers": [{{"magFilter": 9728}}],
        "textures": [{{"source": 0, "sampler": 0}}, {{"source": 1, "sampler": 0}}],
        "materials": [
            {{"pbrMetallicRoughness": {{"metallicFactor": 1}},
              "extensions": {{"KHR_materials_pbrSpecularGlossiness": {{"diffuseFactor": [0.8, 0.6, 0.4, 1],
                "specularFactor": [0.5, 0.2, 0.1], "glossinessFactor": 0.6}}}}}},
            {{"extensions": {{"KHR_materials_pbrSpecularGlossiness": {{"diffuseTexture": {{"index": 1}},
                "specularFactor": [1, 0.5, 1], "glossinessFactor": 0.5, "specularGlossinessTexture": {{"index": 0}}}}}}}},
            {{"extensions": {{"KHR_materials_pbrSpecularGlossiness": {{"diffuseFactor": [0, 0, 0, 1],
                "specularFactor": [0.5, 0.2, 0.1], "glossinessFactor": 0.6}}}}}}
        ],
        "meshes": [
            {{"primitives": [{{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": 0}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "TEXCOORD_0": {uv}}}, "indices": {idx}, "material": 1}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": 2}}]}}
        ]"#
    );
    let (sg, diffuse) = ([186, 124, 89, 153], [200, 150, 100, 255]);
    let images = [("sg.png", row(&[sg])), ("d.png", row(&[diffuse]))];
    let loaded = load("specgloss", &members, &b, &images);
    assert!(!loaded.warnings.iter().any(|w| w.contains("Glossiness")), "{:?}", loaded.warnings);
    let close = |a: Rgb, e: Rgb, what: &str| {
        assert!((0..3).all(|c| (a[c] - e[c]).abs() < 1e-5), "{what}: {a:?} against {e:?}");
    };
    let lin = |c: u8| lightpath::texture::srgb_to_linear(c as f32 / 255.0);
    for (x, diffuse, specular, roughness) in [
        (0.5, Rgb::new(0.8, 0.6, 0.4), Rgb::new(0.5, 0.2, 0.1), 0.4),
        (
            2.5,
            Rgb::new(lin(diffuse[0]), lin(diffuse[1]), lin(diffuse[2])),
            Rgb::new(lin(sg[0]), 0.5 * lin(sg[1]), lin(sg[2])),
            1.0 - 0.5 * sg[3] as f32 / 255.0,
        ),
    ] {
        let (_scene, hit, ctx) = hit_at(&loaded.desc, x, 0.5);
        let BsdfDesc::Principled(d) = &loaded.desc.shapes[hit.shape as usize].material.front else { panic!() };
        let kept = 1.0 - specular.r.max(specular.g).max(specular.b);
        close(d.base_color.eval(&ctx), diffuse.map(|c| c * kept), "diffuse × (1 − max F0)");
        close(d.spec_color.eval(&ctx), specular.map(|c| c / 0.04), "F0 over R0 of η = 1.5");
        assert!((d.roughness.eval_f32(&ctx) - roughness).abs() < 1e-5, "roughness at x = {x}");
        assert_eq!((d.metallic.eval_f32(&ctx), d.eta), (0.0, 1.5));
    }
    let (scene, hit, ctx) = hit_at(&loaded.desc, 4.5, 0.5);
    let bsdf = scene.material(&hit).at(hit.n_shading, Vec3::Z, &ctx).unwrap();
    let f = bsdf.eval(Vec3::Z, Vec3::Z, lightpath::bsdf::TransportMode::Radiance);
    let alpha = 0.4f32 * 0.4;
    close(f.map(|v| v * 4.0 * std::f32::consts::PI * alpha * alpha), Rgb::new(0.5, 0.2, 0.1), "F0 at normal incidence");
    // Out-of-range factors are errors naming the material.
    let broken = members.replacen(r#""glossinessFactor": 0.6"#, r#""glossinessFactor": 1.6"#, 1);
    let e = load_err("specgloss-broken", &broken, &b);
    assert!(
        e.to_string().contains("material 0: KHR_materials_pbrSpecularGlossiness factor 1.6 is outside [0, 1]"),
        "{e}"
    );
}

/// Images beyond 8-bit PNG: `EXT_texture_webp`'s WebP image is read in place of the
/// texture's PNG fallback, also as the only source (the extension required); a 16-bit PNG
/// keeps its precision; an image that cannot be decoded is an error only where a texture
/// shows it, naming the texture and the image.
#[test]
fn webp_and_16_bit_images_load() {
    let mut b = Buffers::default();
    let [p, _, uv, idx] = square(&mut b, false);
    // Three squares, each with a material whose base colour shows the texture of its index.
    let materials =
        [0, 1, 2].map(|t| format!(r#"{{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": {t}}}}}}}"#));
    let meshes = [0, 1, 2].map(|m| {
        format!(
            r#"{{"primitives": [{{"attributes": {{"POSITION": {p}, "TEXCOORD_0": {uv}}}, "indices": {idx}, "material": {m}}}]}}"#
        )
    });
    let members = |textures: &str, extra_image: &str| {
        format!(
            r#""scenes": [{{"nodes": [0, 1, 2]}}],
            "extensionsUsed": ["EXT_texture_webp"], "extensionsRequired": ["EXT_texture_webp"],
            "nodes": [{{"mesh": 0}}, {{"mesh": 1, "translation": [2, 0, 0]}}, {{"mesh": 2, "translation": [4, 0, 0]}}],
            "images": [{{"uri": "fallback.png"}}, {{"uri": "c.webp", "mimeType": "image/webp"}}, {{"uri": "deep%20grey.png"}}{extra_image}],
            "samplers": [{{"magFilter": 9728}}],
            "textures": [{textures}],
            "materials": [{}],
            "meshes": [{}]"#,
            materials.join(", "),
            meshes.join(", ")
        )
    };
    let textures = r#"{"source": 0, "sampler": 0, "extensions": {"EXT_texture_webp": {"source": 1}}},
        {"sampler": 0, "extensions": {"EXT_texture_webp": {"source": 1}}},
        {"source": 2, "sampler": 0}"#;
    let dir = temp_dir("webp");
    let webp = row(&[[10, 100, 200, 255]]);
    webp.save(dir.join("c.webp")).unwrap();
    row(&[[255, 0, 0, 255]]).save(dir.join("fallback.png")).unwrap();
    // 16-bit grey whose value an 8-bit image cannot hold.
    image::ImageBuffer::<image::Luma<u16>, _>::from_pixel(1, 1, image::Luma([0x1234u16]))
        .save(dir.join("deep grey.png"))
        .unwrap();
    std::fs::write(dir.join("broken.png"), b"not an image").unwrap();
    let write_in = |members: &str| {
        std::fs::write(dir.join("buf.bin"), &b.bin).unwrap();
        let path = dir.join("scene.gltf");
        std::fs::write(&path, format!(r#"{{"asset": {{"version": "2.0"}}, {members}, {}}}"#, b.json())).unwrap();
        path
    };
    // An unused image that does not decode (the fourth) is no obstacle.
    let path = write_in(&members(textures, r#", {"uri": "broken.png"}"#));
    let loaded = load_scene(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    let lin = |c: u8| lightpath::texture::srgb_to_linear(c as f32 / 255.0);
    for x in [0.5, 2.5] {
        let (_scene, hit, ctx) = hit_at(&loaded.desc, x, 0.5);
        let BsdfDesc::Principled(d) = &loaded.desc.shapes[hit.shape as usize].material.front else { panic!() };
        let c = d.base_color.eval(&ctx);
        assert!(
            (c.r - lin(10)).abs() < 1e-6 && (c.g - lin(100)).abs() < 1e-6 && (c.b - lin(200)).abs() < 1e-6,
            "{c:?}"
        );
    }
    let (_scene, hit, ctx) = hit_at(&loaded.desc, 4.5, 0.5);
    let BsdfDesc::Principled(d) = &loaded.desc.shapes[hit.shape as usize].material.front else { panic!() };
    let grey = lightpath::texture::srgb_to_linear(0x1234 as f32 / 65535.0);
    assert!((d.base_color.eval(&ctx).g - grey).abs() < 1e-6, "16 bits kept");
    // A texture showing the broken image is an error that names both.
    let path = write_in(&members(
        &textures.replace(r#"{"source": 2, "sampler": 0}"#, r#"{"source": 3}"#),
        r#", {"uri": "broken.png"}"#,
    ));
    let e = load_scene(&path, &[]).unwrap_err();
    assert!(e.to_string().contains("texture 2 shows image 3, which failed: cannot decode"), "{e}");
}

/// KHR_materials_unlit: the base colour (factor × texture) is emitted, on both sides where
/// `doubleSided`, by a surface that reflects nothing; vertex colours are not emitted (a
/// warning).
#[test]
fn unlit_materials_emit_their_base_colour() {
    let mut b = Buffers::default();
    let [p, _, uv, idx] = square(&mut b, false);
    let colors = b.floats(&[0.5; 16], "VEC4");
    let members = format!(
        r#""scenes": [{{"nodes": [0, 1]}}], "nodes": [{{"mesh": 0}}, {{"mesh": 1, "translation": [2, 0, 0]}}],
        "extensionsUsed": ["KHR_materials_unlit"], "extensionsRequired": ["KHR_materials_unlit"],
        "images": [{{"uri": "c.png"}}], "textures": [{{"source": 0}}],
        "materials": [
            {{"pbrMetallicRoughness": {{"baseColorFactor": [0.2, 0.4, 0.6, 1]}}, "doubleSided": true,
              "extensions": {{"KHR_materials_unlit": {{}}}}}},
            {{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}, "baseColorFactor": [1, 0.5, 1, 1]}},
              "extensions": {{"KHR_materials_unlit": {{}}}}}}
        ],
        "meshes": [
            {{"primitives": [{{"attributes": {{"POSITION": {p}}}, "indices": {idx}, "material": 0}}]}},
            {{"primitives": [{{"attributes": {{"POSITION": {p}, "TEXCOORD_0": {uv}, "COLOR_0": {colors}}}, "indices": {idx}, "material": 1}}]}}
        ]"#
    );
    let loaded = load("unlit", &members, &b, &[("c.png", row(&[[255, 128, 64, 255]]))]);
    let s = &loaded.desc.shapes;
    let black = BsdfDesc::Diffuse { reflectance: Texture::value(0.0) };
    assert_eq!((&s[0].material.front, s[0].material.back.as_ref()), (&black, Some(&black)));
    assert_eq!(s[0].emission, Some(Texture::Constant(Rgb::new(0.2, 0.4, 0.6))));
    assert!(s[0].two_sided_emission);
    let (_scene, hit, ctx) = hit_at(&loaded.desc, 2.5, 0.5);
    let shape = &loaded.desc.shapes[hit.shape as usize];
    assert_eq!((&shape.material.front, shape.material.back.as_ref(), shape.two_sided_emission), (&black, None, false));
    let lin = |c: u8| lightpath::texture::srgb_to_linear(c as f32 / 255.0);
    let e = shape.emission.as_ref().expect("emission").eval(&ctx);
    let want = Rgb::new(lin(255), 0.5 * lin(128), lin(64));
    assert!((0..3).all(|c| (e[c] - want[c]).abs() < 1e-6), "{e:?} vs {want:?}");
    assert!(loaded.warnings.iter().any(|w| w.contains("vertex colours are not emitted")), "{:?}", loaded.warnings);
}

/// EXT_mesh_gpu_instancing: the node's mesh placed once per instance by the node's world
/// transform times the instance's T·R·S (rotations as normalised shorts here), as instances of
/// one shape group, and not by the node alone; attributes of different counts and a zero
/// quaternion are errors.
#[test]
fn gpu_instancing_places_the_mesh_per_instance() {
    let mut b = Buffers::default();
    let [p, n, uv, idx] = square(&mut b, false);
    let t = b.floats(&[1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0], "VEC3");
    // 90° about z, then the identity twice: (0, 0, sin 45°, cos 45°) · 32767 = 23170.
    let q: Vec<u8> =
        [0i16, 0, 23170, 23170, 0, 0, 0, 32767, 0, 0, 0, 32767].iter().flat_map(|v| v.to_le_bytes()).collect();
    let r = b.quantized(&q, 5122, true, "VEC4", 3, 8);
    let s = b.floats(&[1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 1.0, 1.0, 1.0], "VEC3");
    let s2 = b.floats(&[1.0; 6], "VEC3");
    let r0 = b.quantized(&[0u8; 24], 5122, true, "VEC4", 3, 8);
    let members = |r: usize, scale: usize| {
        format!(
            r#""scenes": [{{"nodes": [0]}}], "extensionsUsed": ["EXT_mesh_gpu_instancing"], "extensionsRequired": ["EXT_mesh_gpu_instancing"],
            "nodes": [{{"mesh": 0, "translation": [0, 0, 10], "extensions": {{"EXT_mesh_gpu_instancing": {{"attributes": {{"TRANSLATION": {t}, "ROTATION": {r}, "SCALE": {scale}}}}}}}}}],
            "meshes": [{{"primitives": [{{"attributes": {{"POSITION": {p}, "NORMAL": {n}, "TEXCOORD_0": {uv}}}, "indices": {idx}}}]}}]"#
        )
    };
    let loaded = load("gpu-instancing", &members(r, s), &b, &[]);
    let d = &loaded.desc;
    assert!(
        d.shapes.is_empty(),
        "the node alone places nothing: {:?}",
        d.shapes.iter().map(|s| &s.name).collect::<Vec<_>>()
    );
    assert_eq!(d.groups.len(), 1);
    assert_eq!(d.instances.len(), 3);
    // The square's corner (1, 0, 0) per instance: rotated to (0, 1, 0) and moved by (1, 0, 0);
    // scaled by 2 and moved by (0, 2, 0); moved by (0, 0, 3); then by the node's (0, 0, 10).
    let expect = [Vec3::new(1.0, 1.0, 10.0), Vec3::new(2.0, 2.0, 10.0), Vec3::new(1.0, 0.0, 13.0)];
    for (i, e) in d.instances.iter().zip(expect) {
        let c = i.to_world.transform_point3(Vec3::X);
        assert!((c - e).length() < 1e-4, "{}: {c} against {e}", i.name);
    }
    assert!(!loaded.warnings.iter().any(|w| w.contains("EXT_mesh_gpu_instancing")), "{:?}", loaded.warnings);
    let e = load_err("gpu-instancing-counts", &members(r, s2), &b);
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("different counts [3, 3, 2]"), "{e}");
    let e = load_err("gpu-instancing-zero", &members(r0, s), &b);
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("instance 0 has no finite transform"), "{e}");
}
