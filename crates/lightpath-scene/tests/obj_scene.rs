//! OBJ files as scenes: groups per material and the MTL → BSDF mapping of `obj_scene.rs`.

mod common;

use common::temp_dir;
use lightpath::color::Rgb;
use lightpath::scene::{BsdfDesc, LightDesc};
use lightpath::texture::Texture;
use lightpath_scene::{load_scene, ErrorKind};

const MTL: &str = "newmtl lamp\nKd 0.5 0.5 0.5\nKe 10 8 6\n\
newmtl glass\nKs 0.04 0.04 0.04\nNs 2000\nNi 1.33\nTf 1 1 1\n\
newmtl rough_glass\nKd 0.2 0.2 0.2\nd 0.5\nNs 48\n\
newmtl mirror\nKd 0.01 0.01 0.01\nKs 0.9 0.9 0.9\nNs 1000\nillum 5\n\
newmtl glossy\nKd 0.6 0.5 0.4\nKs 0.3 0.3 0.3\nNs 48\nTf 1 1 1\n\
newmtl matte\nKd 0.7 0.2 0.1\n";

fn obj() -> String {
    let mut s = String::from("mtllib scene.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n");
    for m in ["lamp", "glass", "rough_glass", "mirror", "glossy", "matte"] {
        s += &format!("o {m}\nusemtl {m}\nf 1/1 2/2 3/3 4/4\n");
    }
    s
}

#[test]
fn mtl_materials_map_onto_bsdfs() {
    let dir = temp_dir("objscene");
    std::fs::write(dir.join("scene.mtl"), MTL).unwrap();
    std::fs::write(dir.join("scene.obj"), obj()).unwrap();
    let loaded = load_scene(&dir.join("scene.obj"), &[]).unwrap_or_else(|e| panic!("{e}"));
    let shapes = &loaded.desc.shapes;
    assert_eq!(shapes.len(), 6);
    // The quad is triangulated; uvs are flipped to Mitsuba's convention.
    assert_eq!(shapes[5].mesh.indices.len(), 2);
    assert_eq!(shapes[5].mesh.uvs.as_ref().unwrap()[0], glam::Vec2::new(0.0, 1.0));
    assert_eq!(shapes[0].emission, Some(Texture::Constant(Rgb::new(10.0, 8.0, 6.0))));
    assert!(matches!(&shapes[1].material.front, BsdfDesc::Dielectric(d) if d.int_ior == 1.33));
    let BsdfDesc::RoughDielectric(r) = &shapes[2].material.front else { panic!("{:?}", shapes[2].material) };
    assert_eq!(r.alpha_u, Texture::value(0.2), "α = sqrt(2 / (48 + 2))");
    assert!(
        matches!(&shapes[3].material.front, BsdfDesc::Conductor(c) if c.specular_reflectance == Texture::Constant(Rgb::splat(0.9)))
    );
    assert!(matches!(&shapes[4].material.front, BsdfDesc::RoughPlastic(_)), "Tf on a diffuse surface is not glass");
    assert_eq!(shapes[5].material.front, BsdfDesc::Diffuse { reflectance: Texture::Constant(Rgb::new(0.7, 0.2, 0.1)) });
    // OBJ surfaces act on both sides: reflection models mirrored onto the back, glass by
    // itself, as it refracts by the side light arrives on.
    for (i, s) in shapes.iter().enumerate() {
        assert_eq!(s.material.back.is_some(), ![1, 2].contains(&i), "{}", s.name);
    }
    // An emitter is present: no fallback environment.
    assert!(loaded.desc.lights.is_empty());
}

#[test]
fn missing_files_are_named() {
    let dir = temp_dir("objscene-missing");
    let e = load_scene(&dir.join("absent.obj"), &[]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(e.to_string().contains("absent.obj"), "{e}");
    // A missing MTL library is a warning; the surfaces are grey and the scene gets a sky.
    std::fs::write(dir.join("lonely.obj"), "mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\n")
        .unwrap();
    let loaded = load_scene(&dir.join("lonely.obj"), &[]).unwrap();
    assert!(loaded.warnings.iter().any(|w| w.contains("material library")), "{:?}", loaded.warnings);
    assert_eq!(loaded.desc.lights, vec![LightDesc::Constant { radiance: Rgb::WHITE }]);
}

/// MTL texture statements: `map_Kd` with `-s` and `-o` (u' = s·u + o in OBJ's uv, v up) and
/// a file name holding a space; `map_d` as the cut-out's opacity, read linearly from a grey
/// image (its alpha where it has one).
#[test]
fn mtl_texture_options_and_cut_outs() {
    use lightpath::texture::TextureContext;
    let dir = temp_dir("objscene-maps");
    // 2 × 2 colour texture: top row red, green; bottom row blue, white (image rows from the top).
    let tex = image::RgbImage::from_fn(2, 2, |x, y| {
        image::Rgb(match (x, y) {
            (0, 0) => [255, 0, 0],
            (1, 0) => [0, 255, 0],
            (0, 1) => [0, 0, 255],
            _ => [255, 255, 255],
        })
    });
    tex.save(dir.join("my tex.png")).unwrap();
    // Mask: left column 0.2 (51/255), right column 1, linear.
    image::GrayImage::from_fn(2, 1, |x, _| image::Luma([if x == 0 { 51 } else { 255 }]))
        .save(dir.join("mask.png"))
        .unwrap();
    std::fs::write(
        dir.join("scene.mtl"),
        "newmtl leaf\nKd 1 1 1\nmap_Kd -s 0.5 0.5 1 -o 0.5 0 0 my tex.png\nmap_d -imfchan m mask.png\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("scene.obj"),
        "mtllib scene.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\no leaf\nusemtl leaf\nf 1/1 2/2 3/3 4/4\n",
    )
    .unwrap();
    let loaded = load_scene(&dir.join("scene.obj"), &[]).unwrap_or_else(|e| panic!("{e}"));
    let BsdfDesc::Mask { opacity, material } = &loaded.desc.shapes[0].material.front else {
        panic!("{:?}", loaded.desc.shapes[0].material)
    };
    let BsdfDesc::Diffuse { reflectance } = &material.front else { panic!("{material:?}") };
    // At OBJ uv (u, v), stored as (u, 1 − v).
    let at = |t: &Texture, u: f32, v: f32| t.eval(&TextureContext::at_uv(glam::Vec2::new(u, 1.0 - v)));
    // u' = 0.5u + 0.5, v' = 0.5v (v up): OBJ (0.5, 0.5) is (0.75, 0.25), the centre of the
    // bottom-right texel (white); (0.5, 1.5) is (0.75, 0.75), the top-right one (green).
    // Bilinear lookups at texel centres give the texels themselves.
    let close = |c: Rgb, e: Rgb| (0..3).all(|i| (c[i] - e[i]).abs() < 1e-5);
    assert!(close(at(reflectance, 0.5, 0.5), Rgb::WHITE), "{:?}", at(reflectance, 0.5, 0.5));
    assert!(close(at(reflectance, 0.5, 1.5), Rgb::new(0.0, 1.0, 0.0)), "{:?}", at(reflectance, 0.5, 1.5));
    // The mask at its texel centres: 0.2 on the left, 1 on the right.
    assert!((opacity.eval_f32(&TextureContext::at_uv(glam::Vec2::new(0.25, 0.5))) - 0.2).abs() < 1e-6);
    assert!((opacity.eval_f32(&TextureContext::at_uv(glam::Vec2::new(0.75, 0.5))) - 1.0).abs() < 1e-6);
    assert!(!loaded.warnings.iter().any(|w| w.contains("material")), "{:?}", loaded.warnings);
}

/// A one-quad OBJ scene in `dir` with material `m` of `mtl`, loaded.
fn load_quad(dir: &std::path::Path, mtl: &str) -> lightpath_scene::LoadedScene {
    std::fs::write(dir.join("scene.mtl"), mtl).unwrap();
    std::fs::write(
        dir.join("scene.obj"),
        "mtllib scene.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\no q\nusemtl m\nf 1/1 2/2 3/3 4/4\n",
    )
    .unwrap();
    load_scene(&dir.join("scene.obj"), &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// `bump` / `map_bump`: a height field scaled by `-bm`, read linearly from the grey value (or
/// the `-imfchan` channel); `norm`, and a `map_Bump` image of unit vectors (what Blender
/// exports), are tangent-space normal maps; `map_Ks` textures the specular layer.
#[test]
fn mtl_bump_normal_and_specular_maps() {
    use lightpath::texture::TextureContext;
    let dir = temp_dir("objscene-relief");
    // Height: a horizontal ramp of grey values 0, 0.4, 0.8 (linear) in red, 0 in green and blue
    // (RGB average 0, 0.4/3, 0.8/3).
    image::RgbImage::from_fn(3, 1, |x, _| image::Rgb([(x * 102) as u8, 0, 0])).save(dir.join("h.png")).unwrap();
    // Normals: a flat map with one tilted texel, all unit length once decoded.
    image::RgbImage::from_fn(2, 2, |x, y| image::Rgb(if (x, y) == (1, 1) { [218, 128, 218] } else { [128, 128, 255] }))
        .save(dir.join("n.png"))
        .unwrap();
    image::RgbImage::from_fn(1, 1, |_, _| image::Rgb([255, 128, 0])).save(dir.join("ks.png")).unwrap();
    let at = |t: &Texture, u: f32| t.eval_f32(&TextureContext::at_uv(glam::Vec2::new(u, 0.5)));

    let bump = |statement: &str| {
        let loaded = load_quad(&dir, &format!("newmtl m\nKd 0.5 0.5 0.5\n{statement}\n"));
        match loaded.desc.shapes[0].material.front.clone() {
            BsdfDesc::BumpMap { texture, scale, bsdf } => {
                assert!(matches!(*bsdf, BsdfDesc::Diffuse { .. }), "{bsdf:?}");
                assert!(!loaded.warnings.iter().any(|w| w.contains("material")), "{:?}", loaded.warnings);
                (texture, scale)
            }
            other => panic!("{statement}: {other:?}"),
        }
    };
    let (texture, scale) = bump("bump h.png");
    assert_eq!(scale, 1.0, "MTL's default bump multiplier");
    // Texel centres u = 1/6, 1/2, 5/6; values are linear (not sRGB-decoded).
    for (u, v) in [(1.0 / 6.0, 0.0), (0.5, 0.4 / 3.0), (5.0 / 6.0, 0.8 / 3.0)] {
        assert!((at(&texture, u) - v).abs() < 1e-6, "grey at u = {u}: {}", at(&texture, u));
    }
    let (texture, scale) = bump("map_bump -bm 0.25 -imfchan r h.png");
    assert_eq!(scale, 0.25);
    assert!((at(&texture, 0.5) - 0.4).abs() < 1e-6, "the red channel: {}", at(&texture, 0.5));

    for statement in ["map_Bump n.png", "norm n.png"] {
        let loaded = load_quad(&dir, &format!("newmtl m\nKd 0.5 0.5 0.5\n{statement}\n"));
        let BsdfDesc::NormalMap { normalmap, .. } = &loaded.desc.shapes[0].material.front else {
            panic!("{statement}: {:?}", loaded.desc.shapes[0].material)
        };
        // Raw values at the tilted texel (OBJ v = 0.25 is stored as 0.75): not sRGB-decoded.
        let c = normalmap.eval(&TextureContext::at_uv(glam::Vec2::new(0.75, 0.75)));
        assert!((c.r - 218.0 / 255.0).abs() < 1e-6 && (c.b - 218.0 / 255.0).abs() < 1e-6, "{statement}: {c:?}");
        let warned = loaded.warnings.iter().any(|w| w.contains("read as a tangent-space normal map"));
        assert_eq!(warned, statement.starts_with("map_Bump"), "{:?}", loaded.warnings);
    }
    // A grey image whose texels decode to unit length (2·202/255 − 1 = 0.584 per channel, ×√3 =
    // 1.01) is still a height field: `bump` panics unless it gives a bump map.
    image::RgbImage::from_fn(2, 2, |_, _| image::Rgb([202, 202, 202])).save(dir.join("g.png")).unwrap();
    bump("bump g.png");

    let loaded = load_quad(&dir, "newmtl m\nKd 0.5 0.5 0.5\nKs 0 0 0\nNs 100\nmap_Ks ks.png\n");
    let BsdfDesc::RoughPlastic(p) = &loaded.desc.shapes[0].material.front else {
        panic!("{:?}", loaded.desc.shapes[0].material)
    };
    let c = p.specular_reflectance.eval(&TextureContext::at_uv(glam::Vec2::new(0.5, 0.5)));
    let srgb = lightpath::texture::srgb_to_linear(128.0 / 255.0);
    assert!((c.r - 1.0).abs() < 1e-6 && (c.g - srgb).abs() < 1e-6 && c.b == 0.0, "sRGB-decoded: {c:?}");
}
