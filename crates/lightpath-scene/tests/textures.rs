//! Bitmap and checkerboard textures, normal and bump maps, as the loader reads them.

mod common;
use common::*;
use lightpath::color::Rgb;
use lightpath::math::Vec2;
use lightpath::scene::{BsdfDesc, SceneDesc};
use lightpath::texture::{FilterType, Texture, TextureContext, WrapMode};
use lightpath_scene::{load_mitsuba_str, ErrorKind, LoadError};
use std::path::Path;

fn load(xml: &str, dir: &Path) -> SceneDesc {
    load_mitsuba_str(xml, dir, &[]).unwrap_or_else(|e| panic!("{e}")).desc
}

fn load_err(xml: &str, dir: &Path) -> LoadError {
    load_mitsuba_str(xml, dir, &[]).map(|_| ()).unwrap_err()
}

fn reflectance(d: &SceneDesc, i: usize) -> Texture {
    match d.shapes[i].material.front.clone() {
        BsdfDesc::Diffuse { reflectance } => reflectance,
        other => panic!("not diffuse: {other:?}"),
    }
}

fn at(t: &Texture, u: f32, v: f32) -> Rgb {
    t.eval(&TextureContext::at_uv(Vec2::new(u, v)))
}

/// A 2×2 8-bit PNG: top row (128, 0, 0), (0, 255, 0); bottom row (0, 0, 64), (255, 255, 255).
fn write_png(dir: &Path) {
    let px: [u8; 12] = [128, 0, 0, 0, 255, 0, 0, 0, 64, 255, 255, 255];
    image::save_buffer(dir.join("t.png"), &px, 2, 2, image::ExtendedColorType::Rgb8).unwrap();
}

fn diffuse_with(tex: &str) -> String {
    scene(&format!(r#"<shape type="rectangle"><bsdf type="diffuse">{tex}</bsdf></shape>"#))
}

#[test]
fn png_is_srgb_decoded_unless_raw_and_first_row_is_v_zero() {
    let dir = temp_dir("png");
    write_png(&dir);
    let d = load(
        &diffuse_with(
            r#"<texture name="reflectance" type="bitmap"><string name="filename" value="t.png"/>
        <string name="filter_type" value="nearest"/></texture>"#,
        ),
        &dir,
    );
    let t = reflectance(&d, 0);
    let Texture::Bitmap(b) = &t else { panic!() };
    assert_eq!((b.width(), b.height(), b.channels()), (2, 2, 3));
    assert_eq!((b.filter(), b.wrap()), (FilterType::Nearest, WrapMode::Repeat));
    // 128/255 decodes to 0.21586 (Mitsuba 3 returns the same); the top-left texel is at v < ½.
    let c = at(&t, 0.25, 0.25);
    assert!((c.r - 0.215861).abs() < 1e-5 && c.g == 0.0 && c.b == 0.0, "{c:?}");
    assert_eq!(at(&t, 0.75, 0.25), Rgb::new(0.0, 1.0, 0.0));
    assert!((at(&t, 0.25, 0.75).b - 0.0512695).abs() < 1e-5);
    let d = load(
        &diffuse_with(
            r#"<texture name="reflectance" type="bitmap"><string name="filename" value="t.png"/>
        <boolean name="raw" value="true"/><string name="filter_type" value="nearest"/></texture>"#,
        ),
        &dir,
    );
    assert!((at(&reflectance(&d, 0), 0.25, 0.25).r - 128.0 / 255.0).abs() < 1e-6);
}

#[test]
fn exr_is_linear_and_options_are_read() {
    let dir = temp_dir("exr");
    use exr::prelude::*;
    let vals = [[0.1f32, 0.2, 0.3], [0.4, 0.5, 0.6], [0.7, 0.8, 0.9], [0.05, 0.15, 0.25]];
    write_rgb_file(dir.join("t.exr"), 2, 2, |x, y| {
        let v = vals[y * 2 + x];
        (v[0], v[1], v[2])
    })
    .unwrap();
    let d = load(
        &diffuse_with(
            r#"<texture name="reflectance" type="bitmap"><string name="filename" value="t.exr"/>
        <string name="wrap_mode" value="clamp"/>
        <transform name="to_uv"><scale x="2" y="2"/><translate x="0.5" y="0"/></transform></texture>"#,
        ),
        &dir,
    );
    let t = reflectance(&d, 0);
    let Texture::Bitmap(b) = &t else { panic!() };
    assert_eq!((b.filter(), b.wrap()), (FilterType::Bilinear, WrapMode::Clamp));
    // u′ = 2u + ½, v′ = 2v: (0, 0.125) → (0.5, 0.25), midway between the first row's texels.
    let c = at(&t, 0.0, 0.125);
    assert!((c.r - 0.25).abs() < 1e-6 && (c.g - 0.35).abs() < 1e-6, "{c:?}");
    // Clamped beyond the edge: the last row.
    let c = at(&t, -0.2, 0.9);
    assert!((c.r - 0.7).abs() < 1e-6, "{c:?}");
}

#[test]
fn checkerboard_and_referenced_textures() {
    let dir = temp_dir("checker");
    write_png(&dir);
    let xml = scene(
        r#"
        <texture type="checkerboard" id="chk">
            <rgb name="color0" value="0.8, 0.1, 0.1"/><rgb name="color1" value="0.9"/>
            <transform name="to_uv"><scale x="4" y="4"/></transform>
        </texture>
        <texture type="bitmap" id="img"><string name="filename" value="t.png"/></texture>
        <shape type="rectangle"><bsdf type="diffuse"><ref name="reflectance" id="chk"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="diffuse"><ref name="reflectance" id="img"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="diffuse"><texture name="reflectance" type="checkerboard"/></bsdf></shape>"#,
    );
    let d = load(&xml, &dir);
    let t = reflectance(&d, 0);
    assert_eq!(at(&t, 0.05, 0.05), Rgb::new(0.8, 0.1, 0.1));
    assert_eq!(at(&t, 0.15, 0.05), Rgb::splat(0.9));
    assert!(matches!(reflectance(&d, 1), Texture::Bitmap(_)));
    // Mitsuba's defaults 0.4 and 0.2.
    let t = reflectance(&d, 2);
    assert_eq!((at(&t, 0.25, 0.25).r, at(&t, 0.75, 0.25).r), (0.4, 0.2));
}

#[test]
fn normalmap_and_bumpmap_plugins() {
    let dir = temp_dir("nmap");
    write_png(&dir);
    let xml = scene(
        r#"
        <shape type="rectangle"><bsdf type="normalmap">
            <texture name="normalmap" type="bitmap"><boolean name="raw" value="true"/><string name="filename" value="t.png"/></texture>
            <bsdf type="diffuse"/></bsdf></shape>
        <shape type="rectangle"><bsdf type="bumpmap">
            <texture type="bitmap"><boolean name="raw" value="true"/><string name="filename" value="t.png"/></texture>
            <float name="scale" value="0.5"/>
            <bsdf type="twosided"><bsdf type="diffuse"/></bsdf></bsdf></shape>"#,
    );
    let d = load(&xml, &dir);
    let m = &d.shapes[0].material;
    assert!(m.back.is_none());
    let BsdfDesc::NormalMap { normalmap, bsdf } = &m.front else { panic!("{m:?}") };
    assert!(matches!(normalmap, Texture::Bitmap(_)));
    assert!(matches!(**bsdf, BsdfDesc::Diffuse { .. }));
    let m = &d.shapes[1].material;
    for side in [Some(&m.front), m.back.as_ref()] {
        let Some(BsdfDesc::BumpMap { scale, bsdf, .. }) = side else { panic!("{m:?}") };
        assert_eq!(*scale, 0.5);
        assert!(matches!(**bsdf, BsdfDesc::Diffuse { .. }));
    }
    // A normalmap needs its texture and a nested BSDF.
    let e = load_err(
        &scene(r#"<shape type="rectangle"><bsdf type="normalmap"><bsdf type="diffuse"/></bsdf></shape>"#),
        &dir,
    );
    assert!(e.to_string().contains("needs a <texture name=\"normalmap\">"), "{e}");
    let e = load_err(
        &scene(r#"<shape type="rectangle"><bsdf type="bumpmap"><texture type="checkerboard"/></bsdf></shape>"#),
        &dir,
    );
    assert!(e.to_string().contains("needs a nested bsdf"), "{e}");
}

#[test]
fn image_errors_name_the_file() {
    let dir = temp_dir("imgerr");
    let e = load_err(
        &diffuse_with(
            r#"<texture name="reflectance" type="bitmap"><string name="filename" value="missing.png"/></texture>"#,
        ),
        &dir,
    );
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(e.to_string().contains("missing.png"), "{e}");
    std::fs::write(dir.join("bad.png"), b"\x89PNG\r\n\x1a\nnot really").unwrap();
    let e = load_err(
        &diffuse_with(
            r#"<texture name="reflectance" type="bitmap"><string name="filename" value="bad.png"/></texture>"#,
        ),
        &dir,
    );
    assert_eq!(e.kind, ErrorKind::Parse, "a corrupt file is malformed input, not an I/O fault");
    assert!(e.to_string().contains("bad.png"), "{e}");
    // A valid header announcing 2^15 × 2^15 texels is refused before decoding.
    let mut png = Vec::new();
    png.extend_from_slice(b"\x89PNG\r\n\x1a\n");
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&(1u32 << 15).to_be_bytes());
    ihdr.extend_from_slice(&(1u32 << 15).to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
    for (tag, data) in [(&b"IHDR"[..], &ihdr[..]), (b"IDAT", &[0x78, 0x9c][..]), (b"IEND", &[][..])] {
        png.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let chunk = [tag, data].concat();
        png.extend_from_slice(&chunk);
        png.extend_from_slice(&crc32(&chunk).to_be_bytes());
    }
    std::fs::write(dir.join("huge.png"), &png).unwrap();
    let e = load_err(
        &diffuse_with(
            r#"<texture name="reflectance" type="bitmap"><string name="filename" value="huge.png"/></texture>"#,
        ),
        &dir,
    );
    assert!(e.to_string().contains("huge.png") && e.to_string().contains("more than the supported"), "{e}");
    // Bad options.
    write_png(&dir);
    let e = load_err(
        &diffuse_with(
            r#"<texture name="reflectance" type="bitmap"><string name="filename" value="t.png"/><string name="wrap_mode" value="tile"/></texture>"#,
        ),
        &dir,
    );
    assert!(e.to_string().contains("invalid wrap_mode \"tile\""), "{e}");
    // A reflectance texture above 1 is used as given, with a warning (Mitsuba 3.9.1 renders a
    // float colour of 2 as an albedo of 2, and a bitmap's HDR values unclamped); below 0 it is
    // an error.
    let xml =
        diffuse_with(r#"<texture name="reflectance" type="checkerboard"><float name="color0" value="2"/></texture>"#);
    let loaded = load_mitsuba_str(&xml, &dir, &[]).unwrap_or_else(|e| panic!("{e}"));
    assert!(loaded.warnings.iter().any(|w| w.contains("reaches 2, above 1")), "{:?}", loaded.warnings);
    assert!(lightpath::scene::Scene::new(loaded.desc).is_ok(), "the scene accepts the diffuse albedo above 1");
    let e = load_err(
        &diffuse_with(r#"<texture name="reflectance" type="checkerboard"><float name="color0" value="-1"/></texture>"#),
        &dir,
    );
    assert!(e.to_string().contains("must be non-negative"), "{e}");
}

fn crc32(data: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in data {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// A PLY triangle whose vertices are red, green and blue (float colours) and whose face is
/// (0.1, 0.2, 0.3).
const RGB_TRIANGLE_PLY: &str = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
    property float red\nproperty float green\nproperty float blue\n\
    element face 1\nproperty list uchar int vertex_indices\nproperty float red\nproperty float green\nproperty float blue\n\
    end_header\n0 0 0 1 0 0\n1 0 0 0 1 0\n0 1 0 0 0 1\n3 0 1 2 0.1 0.2 0.3\n";

/// `mesh_attribute` reads the hit's interpolated vertex colour (its barycentrics weigh the
/// three corners) or its face colour, times `scale`.
#[test]
fn mesh_attribute_reads_vertex_and_face_colors_at_hits() {
    use lightpath::math::{Ray, Vec3};
    use lightpath::scene::Scene;
    let dir = temp_dir("meshattr");
    std::fs::write(dir.join("t.ply"), RGB_TRIANGLE_PLY).unwrap();
    for (name, scale) in [("vertex_color", 0.5), ("face_color", 0.8)] {
        let d = load(
            &scene(&format!(
                r#"<shape type="ply"><string name="filename" value="t.ply"/><bsdf type="diffuse">
                   <texture type="mesh_attribute" name="reflectance"><string name="name" value="{name}"/>
                   <float name="scale" value="{scale}"/></texture></bsdf></shape>"#
            )),
            &dir,
        );
        let tex = reflectance(&d, 0);
        let scene = Scene::new(d).unwrap();
        for (b1, b2) in [(0.2f32, 0.3f32), (0.6, 0.1), (0.05, 0.9)] {
            let ray = Ray::new(Vec3::new(b1, b2, 1.0), -Vec3::Z);
            let hit = scene.intersect(&ray, f32::INFINITY).unwrap();
            let got = tex.eval(&scene.texture_context(&hit));
            let want = if name == "vertex_color" { Rgb::new(1.0 - b1 - b2, b1, b2) } else { Rgb::new(0.1, 0.2, 0.3) };
            let want = want * scale;
            assert!(
                (got - want).max_component().abs() < 1e-5 && (want - got).max_component() < 1e-5,
                "{name}: {got:?} vs {want:?}"
            );
        }
    }
    // A mesh without the attribute reads black, as a constant would not.
    let d = load(
        &scene(
            r#"<shape type="rectangle"><bsdf type="diffuse"><texture type="mesh_attribute" name="reflectance">
                  <string name="name" value="vertex_color"/></texture></bsdf></shape>"#,
        ),
        &dir,
    );
    let tex = reflectance(&d, 0);
    let scene = Scene::new(d).unwrap();
    let hit = scene.intersect(&Ray::new(Vec3::new(0.1, 0.2, 1.0), -Vec3::Z), f32::INFINITY).unwrap();
    assert!(tex.eval(&scene.texture_context(&hit)).is_black());
}

/// Mitsuba's parameter rules for `mesh_attribute` and `rawconstant`.
#[test]
fn mesh_attribute_and_rawconstant_parameters() {
    let dir = Path::new(".");
    let with = |tex: &str| diffuse_with(tex);
    let e = load_err(
        &with(r#"<texture type="mesh_attribute" name="reflectance"><string name="name" value="color"/></texture>"#),
        dir,
    );
    assert_eq!(e.kind, ErrorKind::Invalid);
    assert!(e.to_string().contains("must start with \"vertex_\" or \"face_\""), "{e}");
    let e = load_err(
        &with(
            r#"<texture type="mesh_attribute" name="reflectance"><string name="name" value="vertex_weight"/></texture>"#,
        ),
        dir,
    );
    assert_eq!(e.kind, ErrorKind::Unsupported);
    let e = load_err(&with(r#"<texture type="mesh_attribute" name="reflectance"/>"#), dir);
    assert!(e.to_string().contains("needs a \"name\""), "{e}");
    // rawconstant: a float or a 3D vector, nothing else, and required.
    let d = load(
        &with(
            r#"<texture type="rawconstant" name="reflectance"><vector name="value" x="0.1" y="0.2" z="0.3"/></texture>"#,
        ),
        dir,
    );
    assert_eq!(reflectance(&d, 0), Texture::Constant(Rgb::new(0.1, 0.2, 0.3)));
    let d = load(
        &with(r#"<texture type="rawconstant" name="reflectance"><float name="value" value="0.7"/></texture>"#),
        dir,
    );
    assert_eq!(reflectance(&d, 0), Texture::Constant(Rgb::splat(0.7)));
    let e = load_err(&with(r#"<texture type="rawconstant" name="reflectance"/>"#), dir);
    assert!(e.to_string().contains("needs a \"value\""), "{e}");
    let e = load_err(
        &with(r#"<texture type="rawconstant" name="reflectance"><rgb name="value" value="0.5"/></texture>"#),
        dir,
    );
    assert_eq!(e.kind, ErrorKind::Invalid, "{e}");
}
