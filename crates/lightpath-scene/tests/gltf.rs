//! The glTF loader on small hand-written files: node transforms, primitive modes, the material
//! mapping, lights in photometric units, cameras, extensions and errors.

mod common;

use common::temp_dir;
use glam::{Vec3, Vec4Swizzles};
use lightpath::color::Rgb;
use lightpath::scene::{BsdfDesc, FovAxis, LightDesc, SceneDesc};
use lightpath::texture::Texture;
use lightpath_scene::{load_scene, load_scene_with, ErrorKind, LoadOptions};
use std::path::PathBuf;

/// Four vertices of the unit square in z = 0 and the index lists the tests use: two
/// triangles (0 1 2, 0 2 3) as a list, the same quad as a strip (1 2 0 3) and as a fan
/// (0 1 2 3).
fn buffer() -> Vec<u8> {
    let mut b = Vec::new();
    for p in [[0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]] {
        p.iter().for_each(|v| b.extend_from_slice(&v.to_le_bytes()));
    }
    for i in [0u16, 1, 2, 0, 2, 3, 1, 2, 0, 3, 0, 1, 2, 3] {
        b.extend_from_slice(&i.to_le_bytes());
    }
    b
}

/// Accessors: 0 positions, 1 list indices, 2 strip indices, 3 fan indices.
const ACCESSORS: &str = r#"
  "buffers": [{"uri": "buf.bin", "byteLength": 76}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 28}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "byteOffset": 0, "componentType": 5123, "count": 6, "type": "SCALAR"},
    {"bufferView": 1, "byteOffset": 12, "componentType": 5123, "count": 4, "type": "SCALAR"},
    {"bufferView": 1, "byteOffset": 20, "componentType": 5123, "count": 4, "type": "SCALAR"}
  ]"#;

/// Writes `scene.gltf` (the given top-level members plus the buffer and accessors) and
/// `buf.bin` to a fresh folder; returns the file.
fn write(tag: &str, members: &str) -> PathBuf {
    let dir = temp_dir(tag);
    std::fs::write(dir.join("buf.bin"), buffer()).unwrap();
    let path = dir.join("scene.gltf");
    std::fs::write(&path, format!("{{\"asset\": {{\"version\": \"2.0\"}}, {members}, {ACCESSORS}}}")).unwrap();
    path
}

fn load(tag: &str, members: &str) -> (SceneDesc, Vec<String>) {
    let loaded = load_scene(&write(tag, members), &[]).unwrap_or_else(|e| panic!("{e}"));
    (loaded.desc, loaded.warnings)
}

#[test]
fn node_transforms_compose_parent_first() {
    // Parent: translate (10, 0, 0); child: scale 2 then rotate 90° about Z (quaternion).
    let s = std::f32::consts::FRAC_1_SQRT_2;
    let members = format!(
        r#""scene": 0, "scenes": [{{"nodes": [0]}}],
        "nodes": [{{"translation": [10, 0, 0], "children": [1]}}, {{"mesh": 0, "scale": [2, 2, 2], "rotation": [0, 0, {s}, {s}]}}],
        "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}]"#
    );
    let (d, _) = load("transforms", &members);
    assert_eq!(d.shapes.len(), 1);
    let p = &d.shapes[0].mesh.positions;
    // (1, 0, 0) → scaled (2, 0, 0) → rotated (0, 2, 0) → translated (10, 2, 0).
    assert!((p[1] - Vec3::new(10.0, 2.0, 0.0)).length() < 1e-5, "{:?}", p[1]);
    assert!((p[2] - Vec3::new(8.0, 2.0, 0.0)).length() < 1e-5, "{:?}", p[2]);
    assert_eq!(d.shapes[0].mesh.indices, vec![[0, 1, 2], [0, 2, 3]]);
}

/// A mesh that several nodes place is one shape group instanced per node, its emitting
/// primitive copied per node; a node scaled to zero (not invertible) gets a copy; a mesh
/// placed once stays a plain shape. Flattened, the instances are the copies the nodes place.
#[test]
fn meshes_placed_by_several_nodes_are_instanced() {
    let members = r#""scenes": [{"nodes": [0, 1, 2, 3]}],
        "nodes": [{"mesh": 0}, {"mesh": 0, "translation": [5, 0, 0], "scale": [-1, 1, 1]}, {"mesh": 0, "scale": [0, 0, 0]}, {"mesh": 1}],
        "materials": [{"emissiveFactor": [1, 1, 1]}],
        "meshes": [
            {"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}, {"attributes": {"POSITION": 0}, "indices": 3, "mode": 6, "material": 0}]},
            {"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}
        ]"#;
    let (d, _) = load("instanced", members);
    assert_eq!(d.groups.len(), 1);
    assert_eq!(d.groups[0].shapes.len(), 1, "the emitting primitive is not in the group");
    assert_eq!(d.instances.iter().map(|i| i.group).collect::<Vec<_>>(), [0, 0]);
    assert!(d.instances[1].name.contains("node 1"), "{}", d.instances[1].name);
    // Copies: the emitter per placing node (three), the zero-scaled node's plain primitive,
    // and mesh 1.
    assert_eq!(d.shapes.len(), 5);
    assert_eq!(d.shapes.iter().filter(|s| s.emission.is_some()).count(), 3);
    let flat = d.flattened();
    assert_eq!(flat.shapes.len(), 7);
    // The mirrored node's copy: (1, 0, 0) → (4, 0, 0), winding restored to face +z.
    let copy = &flat.shapes[6].mesh;
    assert!((copy.positions[1] - Vec3::new(4.0, 0.0, 0.0)).length() < 1e-6, "{:?}", copy.positions[1]);
    for t in &copy.indices {
        let [a, b, c] = t.map(|i| copy.positions[i as usize]);
        assert!((b - a).cross(c - a).z > 0.0, "{t:?}");
    }
}

#[test]
fn strips_fans_and_unindexed_primitives_become_triangles() {
    let members = r#""scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [
            {"attributes": {"POSITION": 0}, "indices": 2, "mode": 5},
            {"attributes": {"POSITION": 0}, "indices": 3, "mode": 6},
            {"attributes": {"POSITION": 0}, "mode": 4},
            {"attributes": {"POSITION": 0}, "mode": 1}
        ]}]"#;
    let (d, warnings) = load("modes", members);
    assert_eq!(d.shapes.len(), 3, "the line primitive is skipped");
    // The strip 1 2 0 3: triangles (1 2 0) and, with the winding restored, (0 2 3) — the
    // same counter-clockwise orientation as the list.
    assert_eq!(d.shapes[0].mesh.indices, vec![[1, 2, 0], [0, 2, 3]]);
    assert_eq!(d.shapes[1].mesh.indices, vec![[0, 1, 2], [0, 2, 3]]);
    // Non-indexed: consecutive vertices (only one whole triangle in four vertices).
    assert_eq!(d.shapes[2].mesh.indices, vec![[0, 1, 2]]);
    assert!(warnings.iter().any(|w| w.contains("Lines")), "{warnings:?}");
    // Every triangle faces +Z (counter-clockwise seen from +Z).
    for s in &d.shapes {
        for t in &s.mesh.indices {
            let [a, b, c] = t.map(|i| s.mesh.positions[i as usize]);
            assert!((b - a).cross(c - a).z > 0.0, "{t:?}");
        }
    }
}

#[test]
fn metallic_roughness_maps_onto_principled() {
    let members = r#""scenes": [{"nodes": [0]}],
        "extensionsUsed": ["KHR_materials_ior", "KHR_materials_emissive_strength"],
        "nodes": [{"mesh": 0}],
        "materials": [{
            "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.4, 0.2, 1], "metallicFactor": 0.25, "roughnessFactor": 0.6},
            "doubleSided": true,
            "emissiveFactor": [1, 0.5, 0],
            "extensions": {"KHR_materials_ior": {"ior": 1.33}, "KHR_materials_emissive_strength": {"emissiveStrength": 4}}
        }, {}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0},
                                   {"attributes": {"POSITION": 0}, "indices": 1, "material": 1}]}]"#;
    let (d, warnings) = load("material", members);
    let BsdfDesc::Principled(p) = &d.shapes[0].material.front else { panic!("{:?}", d.shapes[0].material) };
    assert_eq!(p.base_color, Texture::Constant(Rgb::new(0.8, 0.4, 0.2)));
    assert_eq!((p.metallic.clone(), p.roughness.clone()), (Texture::value(0.25), Texture::value(0.6)));
    assert_eq!(p.eta, 1.33);
    assert!(d.shapes[0].material.back.is_some(), "doubleSided is two-sided");
    assert_eq!(d.shapes[0].emission, Some(Texture::Constant(Rgb::new(4.0, 2.0, 0.0))));
    // glTF's defaults: white, fully metallic and rough, η 1.5, one-sided, no emission.
    let BsdfDesc::Principled(q) = &d.shapes[1].material.front else { panic!() };
    assert_eq!(
        (q.base_color.clone(), q.metallic.clone(), q.roughness.clone()),
        (Texture::value(1.0), Texture::value(1.0), Texture::value(1.0))
    );
    assert_eq!((q.eta, q.spec_trans.clone()), (1.5, Texture::value(0.0)));
    assert!(d.shapes[1].material.back.is_none() && d.shapes[1].emission.is_none());
    // The emissive primitive is the scene's light: no fallback environment, but a hint.
    assert!(d.lights.is_empty(), "{:?}", d.lights);
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].contains("only lights are its emissive surfaces"), "{warnings:?}");
}

#[test]
fn punctual_lights_are_converted_from_photometric_units() {
    // A point light of 683 cd (1 W/sr), a directional light of 1366 lux rotated to shine
    // along −Y (node rotation −90° about X maps −Z to −Y), and a spot.
    let s = std::f32::consts::FRAC_1_SQRT_2;
    let members = format!(
        r#""scenes": [{{"nodes": [0, 1, 2, 3]}}],
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": {{"KHR_lights_punctual": {{"lights": [
            {{"type": "point", "intensity": 683, "color": [1, 0.5, 0.25]}},
            {{"type": "directional", "intensity": 1366}},
            {{"type": "spot", "intensity": 68.3, "spot": {{"innerConeAngle": 0.2, "outerConeAngle": 0.5}}}}
        ]}}}},
        "nodes": [
            {{"translation": [1, 2, 3], "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
            {{"rotation": [-{s}, 0, 0, {s}], "extensions": {{"KHR_lights_punctual": {{"light": 1}}}}}},
            {{"translation": [0, 5, 0], "rotation": [-{s}, 0, 0, {s}], "extensions": {{"KHR_lights_punctual": {{"light": 2}}}}}},
            {{"mesh": 0}}
        ],
        "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}]"#
    );
    let (d, _) = load("lights", &members);
    assert_eq!(d.lights.len(), 3);
    let LightDesc::Point { position, intensity } = &d.lights[0] else { panic!("{:?}", d.lights[0]) };
    assert!((*position - Vec3::new(1.0, 2.0, 3.0)).length() < 1e-6);
    assert!((intensity.r - 1.0).abs() < 1e-6 && (intensity.g - 0.5).abs() < 1e-6 && (intensity.b - 0.25).abs() < 1e-6);
    let LightDesc::Directional { direction, irradiance } = &d.lights[1] else { panic!() };
    assert!((*direction - Vec3::new(0.0, -1.0, 0.0)).length() < 1e-5, "{direction:?}");
    assert!((irradiance.g - 2.0).abs() < 1e-5);
    let LightDesc::Spot { to_world, intensity, cutoff_angle, beam_width, .. } = &d.lights[2] else { panic!() };
    assert!((to_world.transform_vector3(Vec3::Z) - Vec3::new(0.0, -1.0, 0.0)).length() < 1e-5, "spot along −Y");
    assert!((to_world.w_axis.xyz() - Vec3::new(0.0, 5.0, 0.0)).length() < 1e-6);
    assert!((intensity.r - 0.1).abs() < 1e-6);
    assert!((cutoff_angle - 0.5f32.to_degrees()).abs() < 1e-4 && (beam_width - 0.2f32.to_degrees()).abs() < 1e-4);
}

#[test]
fn cameras_look_along_their_nodes_minus_z() {
    // Camera 1 (perspective, yfov 0.5, aspect 2) sits at (0, 0, 5), unrotated: it looks along
    // −Z. Camera 0 is orthographic and only used with --camera 0.
    let members = r#""scenes": [{"nodes": [0, 1, 2]}],
        "cameras": [{"type": "orthographic", "orthographic": {"xmag": 2, "ymag": 1, "znear": 0.1, "zfar": 100}},
                    {"type": "perspective", "perspective": {"yfov": 0.5, "aspectRatio": 2, "znear": 0.01, "zfar": 50}}],
        "nodes": [{"camera": 1, "translation": [0, 0, 5]}, {"camera": 0, "translation": [0, 3, 0]}, {"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}]"#;
    let path = write("cameras", members);
    let d = load_scene(&path, &[]).unwrap().desc;
    let c = &d.camera;
    assert!((c.fov_degrees - 0.5f32.to_degrees()).abs() < 1e-4 && c.fov_axis == FovAxis::Y);
    assert_eq!(d.film.width, 2 * d.film.height);
    assert!((c.to_world.transform_vector3(Vec3::Z) - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6, "forward is −Z");
    // Mitsuba's camera +X is the image's left: glTF's −X.
    assert!((c.to_world.transform_vector3(Vec3::X) - Vec3::new(-1.0, 0.0, 0.0)).length() < 1e-6);
    assert!((c.to_world.transform_point3(Vec3::ZERO) - Vec3::new(0.0, 0.0, 5.0)).length() < 1e-6);
    assert_eq!((c.near_clip, c.far_clip), (0.01, 50.0));

    let ortho = load_scene_with(&path, &LoadOptions { camera: Some(0), ..LoadOptions::default() }).unwrap().desc;
    assert_eq!(ortho.camera.projection, lightpath::scene::Projection::Orthographic);
    assert_eq!(ortho.film.width, 2 * ortho.film.height);
    let e = load_scene_with(&path, &LoadOptions { camera: Some(7), ..LoadOptions::default() }).unwrap_err();
    assert!(e.to_string().contains("--camera 7"), "{e}");
}

#[test]
fn without_camera_or_lights_the_bounds_are_framed_and_lit_by_a_white_sky() {
    let members = r#""scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}]"#;
    let (d, warnings) = load("framing", members);
    let eye = d.camera.to_world.transform_point3(Vec3::ZERO);
    assert!(eye.z > 1.0 && (eye.x - 0.5).abs() < 1e-5 && (eye.y - 0.5).abs() < 1e-5, "{eye:?}");
    let forward = d.camera.to_world.transform_vector3(Vec3::Z);
    assert!((forward - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-5);
    assert_eq!(d.lights, vec![LightDesc::Constant { radiance: Rgb::WHITE }]);
    assert!(warnings.iter().any(|w| w.contains("no lamps")), "{warnings:?}");
}

#[test]
fn extensions_warn_or_fail() {
    let base = r#""scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}]"#;
    let (_, warnings) = load("ext-used", &format!(r#"{base}, "extensionsUsed": ["EXT_example_unknown"]"#));
    assert_eq!(warnings.iter().filter(|w| w.contains("EXT_example_unknown")).count(), 1, "{warnings:?}");
    // Metadata (licences, authors) changes nothing in an image: no warning.
    let (_, warnings) = load("ext-metadata", &format!(r#"{base}, "extensionsUsed": ["KHR_xmp_json_ld", "KHR_xmp"]"#));
    assert!(!warnings.iter().any(|w| w.contains("KHR_xmp")), "{warnings:?}");
    let path = write(
        "ext-required",
        &format!(r#"{base}, "extensionsUsed": ["EXT_unknown"], "extensionsRequired": ["EXT_unknown"]"#),
    );
    let e = load_scene(&path, &[]).unwrap_err();
    assert!(e.to_string().contains("EXT_unknown") && e.to_string().contains("scene.gltf"), "{e}");
}

#[test]
fn broken_files_name_the_file() {
    let dir = temp_dir("gltf-broken");
    let missing_buffer = dir.join("nobuf.gltf");
    std::fs::write(
        &missing_buffer,
        r#"{"asset": {"version": "2.0"}, "buffers": [{"uri": "absent.bin", "byteLength": 4}], "scenes": [{"nodes": []}]}"#,
    )
    .unwrap();
    let e = load_scene(&missing_buffer, &[]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io, "{e}");
    assert!(e.to_string().contains("nobuf.gltf"), "{e}");
    let garbage = dir.join("garbage.glb");
    std::fs::write(&garbage, b"not a glb file").unwrap();
    let e = load_scene(&garbage, &[]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Parse, "{e}");
    // An index past the vertices.
    let members = r#""scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}]"#;
    let path = write("bad-index", members);
    let mut buf = buffer();
    buf[48..50].copy_from_slice(&9u16.to_le_bytes());
    std::fs::write(path.with_file_name("buf.bin"), buf).unwrap();
    let e = load_scene(&path, &[]).unwrap_err();
    assert!(e.to_string().contains("vertex index 9"), "{e}");
}

#[test]
fn normal_textures_wrap_the_material_with_their_scale() {
    let dir = temp_dir("gltf-normal");
    // One texel (r, g, b) = (255, 128, 255): a normal tilted along +X.
    image::RgbImage::from_pixel(1, 1, image::Rgb([255, 128, 255])).save(dir.join("n.png")).unwrap();
    std::fs::write(dir.join("buf.bin"), buffer()).unwrap();
    let members = r#""scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "images": [{"uri": "n.png"}], "textures": [{"source": 0}],
        "materials": [{"normalTexture": {"index": 0, "scale": 0.5}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}]"#;
    let path = dir.join("scene.gltf");
    std::fs::write(&path, format!("{{\"asset\": {{\"version\": \"2.0\"}}, {members}, {ACCESSORS}}}")).unwrap();
    let d = load_scene(&path, &[]).unwrap().desc;
    let BsdfDesc::NormalMap { normalmap, bsdf } = &d.shapes[0].material.front else {
        panic!("{:?}", d.shapes[0].material)
    };
    assert!(matches!(**bsdf, BsdfDesc::Principled(_)));
    // Decoded n = 2c − 1 = (1, 0.0039, 1); scaled in x and y by 0.5 and re-encoded.
    let c = normalmap.eval(&lightpath::texture::TextureContext::at_uv(glam::Vec2::splat(0.5)));
    let expect = |v: f32, s: f32| ((2.0 * v - 1.0) * s + 1.0) * 0.5;
    assert!((c.r - expect(1.0, 0.5)).abs() < 1e-6 && (c.g - expect(128.0 / 255.0, 0.5)).abs() < 1e-6, "{c:?}");
    assert!((c.b - 1.0).abs() < 1e-6);
}

/// A texture whose only image is `KHR_texture_basisu`'s KTX2 (the extension required, no
/// fallback) shows that image's texels: at each texel's centre, the base colour is the sRGB
/// decoding of what Basis Universal's own tool decodes the file to
/// (`tests/data/ktx2/grad_etc1s_decoded.png`).
#[test]
fn basis_universal_textures_show_their_texels() {
    let dir = temp_dir("gltf-ktx2");
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/ktx2");
    std::fs::copy(data.join("grad_etc1s.ktx2"), dir.join("grad.ktx2")).unwrap();
    std::fs::write(dir.join("buf.bin"), buffer()).unwrap();
    let members = r#""scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "extensionsUsed": ["KHR_texture_basisu"], "extensionsRequired": ["KHR_texture_basisu"],
        "images": [{"uri": "grad.ktx2", "mimeType": "image/ktx2"}],
        "textures": [{"extensions": {"KHR_texture_basisu": {"source": 0}}}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}]"#;
    let path = dir.join("scene.gltf");
    std::fs::write(&path, format!("{{\"asset\": {{\"version\": \"2.0\"}}, {members}, {ACCESSORS}}}")).unwrap();
    let d = load_scene(&path, &[]).unwrap_or_else(|e| panic!("{e}")).desc;
    let BsdfDesc::Principled(p) = &d.shapes[0].material.front else { panic!("{:?}", d.shapes[0].material) };
    let reference = image::open(data.join("grad_etc1s_decoded.png")).unwrap().to_rgb8();
    let linear = |c: u8| {
        let v = c as f32 / 255.0;
        if v <= 0.04045 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    for (x, y, texel) in reference.enumerate_pixels() {
        let uv = glam::Vec2::new((x as f32 + 0.5) / 16.0, (y as f32 + 0.5) / 16.0);
        let c = p.base_color.eval(&lightpath::texture::TextureContext::at_uv(uv));
        for (got, want) in [c.r, c.g, c.b].into_iter().zip(texel.0.map(linear)) {
            assert!((got - want).abs() < 1e-4, "texel ({x}, {y}): {c:?}, not {:?}", texel.0.map(linear));
        }
    }
}
