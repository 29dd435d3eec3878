//! Inline XML scenes: parameters, includes, references, transforms, spectra, shapes.

mod common;
use common::*;
use glam::{Mat4, Vec3, Vec4};
use lightpath::color::Rgb;
use lightpath::scene::{
    BsdfDesc, CropWindow, FilterDesc, FilterProfile, FovAxis, IntegratorDesc, LightDesc, LightSampler, SceneDesc,
    Strategy,
};
use lightpath::texture::Texture;
use lightpath_scene::mesh::primitives;
use lightpath_scene::{load_mitsuba, load_mitsuba_str, ErrorKind};
use std::path::Path;

fn load(xml: &str) -> SceneDesc {
    load_mitsuba_str(xml, Path::new("."), &[]).unwrap_or_else(|e| panic!("{e}")).desc
}

fn refl(d: &SceneDesc, i: usize) -> Rgb {
    let BsdfDesc::Diffuse { reflectance } = d.shapes[i].material.front.clone() else {
        panic!("shape {i} is not diffuse")
    };
    reflectance.constant().expect("a constant reflectance")
}

fn close(a: Rgb, b: [f32; 3], tol: f32) -> bool {
    (a.r - b[0]).abs() <= tol && (a.g - b[1]).abs() <= tol && (a.b - b[2]).abs() <= tol
}

fn mat_close(a: Mat4, b: Mat4) -> bool {
    a.to_cols_array().iter().zip(b.to_cols_array()).all(|(x, y)| (x - y).abs() < 1e-5)
}

#[test]
fn defaults_when_absent() {
    let d = load(r#"<scene version="3.0.0"><sensor type="perspective"/></scene>"#);
    assert_eq!((d.film.width, d.film.height), (768, 576));
    assert_eq!(d.film.filter, FilterDesc::MITSUBA_DEFAULT);
    assert_eq!((d.sampler.spp, d.sampler.seed), (4, 0));
    assert_eq!(d.integrator.max_depth, None);
    assert_eq!(d.integrator.rr_depth, 5);
    // Mitsuba picks emitters uniformly (sampling_weight 1), with or without an <integrator>.
    assert_eq!(d.integrator.light_sampler, LightSampler::Uniform);
    let with_path = load(r#"<scene version="3.0.0"><integrator type="path"/><sensor type="perspective"/></scene>"#);
    assert_eq!(with_path.integrator.light_sampler, LightSampler::Uniform);
    // default focal length 50 mm on 35 mm film → diagonal fov 2·atan(43.27/100) = 46.79°
    assert_eq!(d.camera.fov_axis, FovAxis::Diagonal);
    assert!((d.camera.fov_degrees - 46.7930).abs() < 1e-3, "{}", d.camera.fov_degrees);
    assert_eq!(d.camera.focus_distance, 1e4, "focus_distance defaults to far_clip");
    assert!(d.shapes.is_empty());
}

#[test]
fn default_substitution_and_defines() {
    let xml = r#"<scene version="3.0.0">
        <default name="spp" value="12"/>
        <default name="w" value="40"/>
        <sensor type="perspective">
            <float name="fov" value="30"/>
            <string name="fov_axis" value="smaller"/>
            <sampler type="independent"><integer name="sample_count" value="$spp"/><integer name="seed" value="7"/></sampler>
            <film type="hdrfilm"><integer name="width" value="$w"/><integer name="height" value="2$w"/>
              <string name="pixel_format" value="rgb"/><rfilter type="gaussian"><float name="stddev" value="0.25"/></rfilter></film>
        </sensor>
        <integrator type="moment"><integrator type="path"><integer name="max_depth" value="3"/></integrator></integrator>
    </scene>"#;
    let d = load_mitsuba_str(xml, Path::new("."), &[]).unwrap().desc;
    assert_eq!(d.sampler.spp, 12);
    assert_eq!(d.sampler.seed, 7);
    assert_eq!((d.film.width, d.film.height), (40, 240));
    let g = FilterProfile::Gaussian { stddev: 0.25, radius: 1.0 };
    assert_eq!(d.film.filter, FilterDesc::Separable { x: g, y: g, clip_to_image: true });
    assert_eq!(d.camera.fov_axis, FovAxis::Smaller);
    assert_eq!(d.integrator.max_depth, Some(3));
    let s = load_mitsuba_str(xml, Path::new("."), &defs(&[("spp", "3"), ("w", "5"), ("unused", "1")])).unwrap();
    assert_eq!(s.desc.sampler.spp, 3);
    assert_eq!((s.desc.film.width, s.desc.film.height), (5, 25));
    assert!(s.warnings.iter().any(|w| w.contains("\"unused\"")), "{:?}", s.warnings);
}

#[test]
fn include_and_path() {
    let dir = temp_dir("include");
    std::fs::create_dir_all(dir.join("parts/meshes")).unwrap();
    std::fs::write(dir.join("parts/meshes/tri.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    std::fs::write(
        dir.join("parts/mats.xml"),
        r#"<scene version="3.0.0"><default name="r" value="0.25"/>
           <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="$r"/></bsdf></scene>"#,
    )
    .unwrap();
    std::fs::write(
        dir.join("main.xml"),
        r#"<scene version="3.0.0">
           <path value="parts/meshes"/>
           <include filename="parts/mats.xml"/>
           <sensor type="perspective"><float name="fov" value="45"/></sensor>
           <shape type="obj"><string name="filename" value="tri.obj"/><ref name="bsdf" id="grey"/></shape>
           </scene>"#,
    )
    .unwrap();
    let d = load_mitsuba(&dir.join("main.xml"), &[]).unwrap().desc;
    assert_eq!(d.shapes.len(), 1);
    assert_eq!(refl(&d, 0), Rgb::splat(0.25));
    let d = load_mitsuba(&dir.join("main.xml"), &defs(&[("r", "0.75")])).unwrap().desc;
    assert_eq!(refl(&d, 0), Rgb::splat(0.75));

    // recursion is caught
    std::fs::write(dir.join("a.xml"), r#"<scene version="3.0.0"><include filename="b.xml"/></scene>"#).unwrap();
    std::fs::write(
        dir.join("b.xml"),
        r#"<scene version="3.0.0">
<include filename="a.xml"/></scene>"#,
    )
    .unwrap();
    let e = load_mitsuba(&dir.join("a.xml"), &[]).unwrap_err();
    assert!(e.to_string().contains("recursive <include>"), "{e}");
    assert!(e.to_string().contains("b.xml:2:"), "{e}");
    // missing include
    let e =
        load_mitsuba_str(r#"<scene version="3.0.0"><include filename="nope.xml"/></scene>"#, &dir, &[]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(e.to_string().starts_with("<string>:1:") && e.to_string().contains("nope.xml"), "{e}");
}

#[test]
fn refs_and_ids() {
    let d = load(&scene(
        r#"<bsdf type="diffuse" id="a"><rgb name="reflectance" value="0.1, 0.2, 0.3"/></bsdf>
           <bsdf type="twosided" id="b"><ref id="a"/><bsdf type="diffuse"><float name="reflectance" value="0.9"/></bsdf></bsdf>
           <shape type="rectangle"><ref id="a"/></shape>
           <shape type="rectangle"><ref name="bsdf" id="b"/></shape>
           <shape type="rectangle"/>"#,
    ));
    assert_eq!(d.shapes[0].material.back, None);
    assert_eq!(refl(&d, 0), Rgb::new(0.1, 0.2, 0.3));
    assert_eq!(
        d.shapes[1].material.front,
        BsdfDesc::Diffuse { reflectance: Texture::Constant(Rgb::new(0.1, 0.2, 0.3)) }
    );
    assert_eq!(d.shapes[1].material.back, Some(BsdfDesc::Diffuse { reflectance: Texture::value(0.9) }));
    // default BSDF: one-sided diffuse 0.5
    assert_eq!(d.shapes[2].material.back, None);
    assert_eq!(refl(&d, 2), Rgb::splat(0.5));

    let e =
        load_mitsuba_str(&scene("<shape type=\"rectangle\">\n  <ref id=\"missing\"/></shape>"), Path::new("."), &[])
            .unwrap_err();
    assert_eq!(e.kind, ErrorKind::Invalid);
    assert!(e.to_string().starts_with("<string>:4:"), "{e}");
    assert!(e.to_string().contains("unknown id \"missing\""), "{e}");
}

#[test]
fn environment_and_area_emitters() {
    let d = load(&scene(
        r#"<emitter type="constant"><rgb name="radiance" value="0.5, 1, 2"/></emitter>
           <emitter type="constant"><float name="radiance" value="1"/></emitter>
           <shape type="disk"><emitter type="area"/></shape>"#,
    ));
    // Both are kept; the renderable scene rejects a second environment, as Mitsuba does.
    assert_eq!(
        d.lights,
        vec![
            LightDesc::Constant { radiance: Rgb::new(0.5, 1.0, 2.0) },
            LightDesc::Constant { radiance: Rgb::splat(1.0) }
        ]
    );
    assert!(lightpath::scene::Scene::new(d.clone()).is_err());
    assert_eq!(
        d.shapes[0].emission.as_ref().and_then(Texture::constant),
        Some(Rgb::WHITE),
        "area radiance defaults to 1"
    );
}

fn to_world_of(ops: &str) -> Mat4 {
    let d = load(&scene(&format!(r#"<shape type="rectangle"><transform name="to_world">{ops}</transform></shape>"#)));
    // The rectangle's corners (-1,-1,0), (1,-1,0), (-1,1,0) and the origin give the affine map.
    let m = &d.shapes[0].mesh;
    let p0 = m.positions[0];
    let p1 = m.positions[1];
    let p3 = m.positions[3];
    let o = (p1 + p3) * 0.5;
    let ex = (p1 - p0) * 0.5;
    let ey = (p3 - p0) * 0.5;
    Mat4::from_cols(ex.extend(0.0), ey.extend(0.0), Vec4::ZERO, o.extend(1.0))
}

fn apply(ops: &str, p: Vec3) -> Vec3 {
    // Transform a point through a 'matrix'-less pipeline: a sphere's center parameter is the
    // image of the origin; use a rectangle and read the mapped corners instead.
    let d = load(&scene(&format!(
        r#"<shape type="rectangle"><transform name="to_world"><translate value="{}, {}, {}"/>{ops}</transform></shape>"#,
        p.x, p.y, p.z
    )));
    let m = &d.shapes[0].mesh;
    (m.positions[1] + m.positions[3]) * 0.5
}

#[test]
fn transform_composition_order() {
    // translate then rotate 90° about z: (1,0,0)+(0,0,0) → rotated → (0, 1, 0) + ...
    // Point (2, 0, 0): translate by (1,0,0) → (3,0,0); rotate 90° about z → (0,3,0); scale 2 → (0,6,0).
    let q = apply(r#"<translate x="1"/><rotate z="1" angle="90"/><scale value="2"/>"#, Vec3::new(2.0, 0.0, 0.0));
    assert!((q - Vec3::new(0.0, 6.0, 0.0)).length() < 1e-4, "{q}");
    // The other order: scale first, then rotate, then translate.
    let q = apply(
        r#"<scale value="2"/><rotate value="0, 0, 1" angle="90"/><translate value="1 0 0"/>"#,
        Vec3::new(2.0, 0.0, 0.0),
    );
    assert!((q - Vec3::new(1.0, 4.0, 0.0)).length() < 1e-4, "{q}");
    // Non-uniform scale and rotation about x, attribute forms.
    let q = apply(r#"<scale x="2" y="3"/><rotate axis="1, 0, 0" angle="90"/>"#, Vec3::new(1.0, 1.0, 1.0));
    // (1,1,1) → scale (2,3,1) → rot x 90°: (x, y, z) → (x, -z, y) = (2, -1, 3)
    assert!((q - Vec3::new(2.0, -1.0, 3.0)).length() < 1e-4, "{q}");
    // matrix is row-major: a translation by (5, 6, 7) in the last column.
    let q = apply(r#"<matrix value="1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1"/>"#, Vec3::ZERO);
    assert!((q - Vec3::new(5.0, 6.0, 7.0)).length() < 1e-5, "{q}");
    // matrix composed after scale: M · S
    let q =
        apply(r#"<scale value="2"/><matrix value="0,-1,0,0, 1,0,0,0, 0,0,1,0, 0,0,0,1"/>"#, Vec3::new(1.0, 0.0, 0.0));
    assert!((q - Vec3::new(0.0, 2.0, 0.0)).length() < 1e-5, "{q}");
    let m = to_world_of(r#"<scale value="3"/>"#);
    assert!((m.x_axis.truncate() - Vec3::new(3.0, 0.0, 0.0)).length() < 1e-5);
    // Right-handed rotation about +Y by 90° maps +X to −Z.
    let m = to_world_of(r#"<rotate y="1" angle="90"/>"#);
    assert!((m.x_axis.truncate() - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-5, "{m}");
    // Mitsuba 3 does not normalise the axis: `rotate([1, 1, 0], 35)` there (printed by
    // `mi.ScalarTransform4f().rotate([1, 1, 0], 35).matrix`, rows) is not a rotation. (The
    // rectangle shows the first two columns.)
    let m = to_world_of(r#"<rotate x="1" y="1" angle="35"/>"#);
    let mitsuba = [[1.0, 0.180848, 0.573576], [0.180848, 1.0, -0.573576], [-0.573576, 0.573576, 0.819152]];
    for (i, row) in mitsuba.iter().enumerate() {
        for (j, &v) in row.iter().enumerate().take(2) {
            assert!((m.col(j)[i] - v).abs() < 1e-5, "({i}, {j}): {m}");
        }
    }
}

#[test]
fn lookat_matches_lightpath_convention() {
    let d = load(
        r#"<scene version="3.0.0"><sensor type="thinlens"><float name="fov" value="40"/>
           <float name="aperture_radius" value="0.1"/><float name="focus_distance" value="5"/>
           <transform name="to_world"><lookat origin="1, 2, 3" target="1, 2, 4" up="0, 1, 0"/><translate x="10"/></transform>
           </sensor></scene>"#,
    );
    let expected = Mat4::from_translation(Vec3::new(10.0, 0.0, 0.0))
        * lightpath::math::look_at(Vec3::new(1.0, 2.0, 3.0), Vec3::new(1.0, 2.0, 4.0), Vec3::Y).unwrap();
    assert!(mat_close(d.camera.to_world, expected), "{}", d.camera.to_world);
    assert_eq!(d.camera.aperture_radius, 0.1);
    assert_eq!(d.camera.focus_distance, 5.0);
    assert_eq!(d.camera.fov_axis, FovAxis::X);
}

#[test]
fn spectra() {
    let d = load(&scene(
        r#"<shape type="rectangle"><bsdf type="diffuse"><spectrum name="reflectance" value="360:0.5, 830:0.5"/></bsdf>
             <emitter type="area"><spectrum name="radiance" value="360:1, 830:1"/></emitter></shape>
           <shape type="rectangle"><bsdf type="diffuse"><spectrum name="reflectance" value="0.3"/></bsdf>
             <emitter type="area"><spectrum name="radiance" value="2"/></emitter></shape>
           <shape type="rectangle"><bsdf type="diffuse"><spectrum name="reflectance" value="500:0.5, 600:0.5"/></bsdf></shape>"#,
    ));
    // A constant reflectance under D65 (sRGB's white point) is grey: 0.5 within ~1 %.
    assert!(close(refl(&d, 0), [0.5, 0.5, 0.5], 0.01), "{:?}", refl(&d, 0));
    // The equal-energy spectrum E has XYZ ≈ (1, 1, 1) after the ∫ȳ normalization, so its sRGB is
    // the first row sums of the XYZ→sRGB matrix: (1.2048, 0.9483, 0.9089), a touch low because
    // Mitsuba's 1000-sample sum covers 470·999/1000 nm.
    assert!(
        close(d.shapes[0].emission.as_ref().and_then(Texture::constant).unwrap(), [1.2048, 0.9483, 0.9089], 0.01),
        "{:?}",
        d.shapes[0].emission.as_ref().and_then(Texture::constant)
    );
    // Uniform spectra: grey for reflectances, E white (value × row sums) for emitters.
    assert_eq!(refl(&d, 1), Rgb::splat(0.3));
    assert!(close(
        d.shapes[1].emission.as_ref().and_then(Texture::constant).unwrap(),
        [2.0 * 1.204794, 2.0 * 0.948291, 2.0 * 0.908916],
        1e-5
    ));
    // Mitsuba integrates only over the listed range: 500–600 nm of a 0.5 reflectance is a dim green,
    // not grey. Luminance ≈ 0.5 · ∫₅₀₀⁶⁰⁰ ȳ / ∫ ȳ ≈ 0.5 · 80.9 / 106.75 ≈ 0.379 (trapezoid over the
    // 5 nm ȳ table; D65 is nearly flat there).
    let c = refl(&d, 2);
    assert!(c.g > c.r && c.g > c.b, "{c:?}");
    let y = c.luminance();
    assert!((0.36..0.40).contains(&y), "luminance {y}");
}

#[test]
fn spectrum_xyz_against_cie_table() {
    use lightpath_scene::spectrum::*;
    // Emitter 550–560 nm at 1: X, Y ≈ trapezoid integrals of x̄, ȳ over the 5 nm table / 106.75.
    let xyz = spectrum_to_xyz(&[550.0, 560.0], &[CIE_Y_NORMALIZATION, CIE_Y_NORMALIZATION], false);
    let y = 5.0 * (0.995 / 2.0 + 1.0 + 0.995 / 2.0) / 106.7502593994;
    let x = 5.0 * (0.4334499 / 2.0 + 0.5120501 + 0.5945 / 2.0) / 106.7502593994;
    // Mitsuba's fixed 1000-sample grid (0.47 nm) puts 21 or 22 samples in a 10 nm band: ±5 %.
    assert!((xyz[1] / y - 1.0).abs() < 0.06, "{} vs {y}", xyz[1]);
    assert!((xyz[0] / x - 1.0).abs() < 0.06, "{} vs {x}", xyz[0]);
    assert!((xyz[0] / xyz[1] - x / y).abs() < 0.01, "chromaticity is not affected by the grid");
    // The full-range unit spectrum has luminance ∫ȳ / 106.75 ≈ 1 (Riemann sum: 0.999).
    let xyz = spectrum_to_xyz(&[360.0, 830.0], &[CIE_Y_NORMALIZATION; 2], false);
    assert!((xyz[1] - 0.999).abs() < 0.002, "{xyz:?}");
    // D65 normalized to the luminance of E, with D65's chromaticity (0.3127, 0.3290).
    let xyz = spectrum_to_xyz(&[360.0, 830.0], &[CIE_Y_NORMALIZATION; 2], true);
    let s = xyz[0] + xyz[1] + xyz[2];
    assert!((xyz[0] / s - 0.3127).abs() < 0.001 && (xyz[1] / s - 0.3290).abs() < 0.001, "{xyz:?}");
    assert!((xyz[1] - 1.0).abs() < 0.01, "{xyz:?}");
}

#[test]
fn spd_file() {
    let dir = temp_dir("spd");
    std::fs::write(dir.join("flat.spd"), "# flat\n360 0.25\n830 0.25\n").unwrap();
    let d = load_mitsuba_str(
        &scene(r#"<shape type="rectangle"><bsdf type="diffuse"><spectrum name="reflectance" filename="flat.spd"/></bsdf></shape>"#),
        &dir,
        &[],
    )
    .unwrap()
    .desc;
    assert!(close(refl(&d, 0), [0.25; 3], 0.005), "{:?}", refl(&d, 0));
}

fn face_normal(m: &lightpath::geometry::TriangleMesh, i: usize) -> Vec3 {
    let [a, b, c] = m.triangle(i);
    (b - a).cross(c - a).normalize()
}

#[test]
fn primitive_areas_and_normals() {
    let r = primitives::rectangle();
    assert!((primitives::mesh_area(&r) - 4.0).abs() < 1e-9);
    assert!((0..2).all(|i| face_normal(&r, i) == Vec3::Z));

    let c = primitives::cube();
    assert_eq!(c.triangle_count(), 12);
    assert!((primitives::mesh_area(&c) - 24.0).abs() < 1e-9);
    for i in 0..12 {
        let [a, b, cc] = c.triangle(i);
        let centroid = (a + b + cc) / 3.0;
        let n = face_normal(&c, i);
        assert!((n.dot(centroid) - 1.0).abs() < 1e-6, "outward unit normal at distance 1");
    }

    let d = primitives::disk();
    assert!(d.triangle_count() >= 256);
    assert!((primitives::mesh_area(&d) - std::f64::consts::PI).abs() < 1e-5);
    assert!((0..d.triangle_count()).all(|i| (face_normal(&d, i) - Vec3::Z).length() < 1e-5));
    // Mitsuba's disk uv = (r, φ/2π): 1 on the rim, 0 at the centre, φ from +x counter-clockwise.
    for (p, uv) in d.positions.iter().zip(d.uvs.as_ref().unwrap()) {
        let phi = p.y.atan2(p.x).rem_euclid(std::f32::consts::TAU) / std::f32::consts::TAU;
        let on_seam = uv.y == 1.0 && phi < 1e-6;
        assert!(*p == Vec3::ZERO && uv.x == 0.0 || uv.x == 1.0 && ((uv.y - phi).abs() < 1e-5 || on_seam), "{p} {uv}");
    }

    let raw = primitives::unit_icosphere(primitives::SPHERE_SUBDIVISIONS);
    let four_pi = 4.0 * std::f64::consts::PI;
    assert!((1.0 - primitives::mesh_area(&raw) / four_pi) < 1e-3, "inscribed area error < 0.1 %");
    let s = primitives::sphere();
    assert!(s.triangle_count() >= 32_000);
    assert!((primitives::mesh_area(&s) / four_pi - 1.0).abs() < 1e-5);
    let ns = s.normals.as_ref().unwrap();
    for i in (0..s.triangle_count()).step_by(101) {
        let [a, b, cc] = s.triangle(i);
        assert!(face_normal(&s, i).dot(a + b + cc) > 0.0, "outward winding");
        let v = s.indices[i][0] as usize;
        assert!((ns[v] - s.positions[v].normalize()).length() < 1e-5);
    }
}

#[test]
fn shapes_in_scene_transforms_and_flip() {
    let d = load(&scene(
        r#"<shape type="sphere"><point name="center" x="1" y="2" z="3"/><float name="radius" value="2"/></shape>
           <shape type="sphere"><transform name="to_world"><scale value="2"/><translate x="1" y="2" z="3"/></transform>
             <boolean name="flip_normals" value="true"/></shape>
           <shape type="rectangle"><boolean name="flip_normals" value="true"/></shape>
           <shape type="cube"><transform name="to_world"><scale x="-1"/></transform></shape>"#,
    ))
    .flattened();
    // Spheres are instances of one unit sphere; flattened, they follow the world's shapes.
    let area = |i: usize| primitives::mesh_area(&d.shapes[i].mesh);
    assert!((area(2) / (16.0 * std::f64::consts::PI) - 1.0).abs() < 1e-4);
    assert!((area(3) / (16.0 * std::f64::consts::PI) - 1.0).abs() < 1e-4);
    let c = Vec3::new(1.0, 2.0, 3.0);
    for (shape, sign) in [(2usize, 1.0f32), (3, -1.0)] {
        let m = &d.shapes[shape].mesh;
        for i in (0..m.triangle_count()).step_by(211) {
            let [a, b, cc] = m.triangle(i);
            let out = (a + b + cc) / 3.0 - c;
            assert!(face_normal(m, i).dot(out) * sign > 0.0);
            let v = m.indices[i][0] as usize;
            let n = m.normals.as_ref().unwrap()[v];
            assert!((n - sign * (m.positions[v] - c).normalize()).length() < 1e-3);
        }
    }
    assert!((0..2).all(|i| face_normal(&d.shapes[0].mesh, i) == -Vec3::Z), "flip_normals reverses the rectangle");
    // A mirroring transform keeps the cube's normals outward.
    let m = &d.shapes[1].mesh;
    for i in 0..12 {
        let [a, b, cc] = m.triangle(i);
        assert!(face_normal(m, i).dot(a + b + cc) > 0.0);
    }
    assert!(d.shapes[2].name.starts_with("<string>:3 sphere"), "{}", d.shapes[2].name);
}

/// Many spheres are instances of one shared unit sphere, each with its own material and
/// media, so that their triangles and BVH are stored once; a few (up to 16), and any that
/// emit, are world-space meshes. Flattened, the instances are the meshes the few would be.
#[test]
fn many_spheres_share_one_mesh() {
    let spheres = |n: usize| {
        let mut body = String::from(r#"<shape type="sphere"><emitter type="area"/></shape>"#);
        for k in 0..n {
            body += &format!(
                r#"<shape type="sphere"><point name="center" x="{k}" y="1" z="0"/><float name="radius" value="0.25"/>
                   <bsdf type="diffuse"><rgb name="reflectance" value="0.{k:02}"/></bsdf>{}</shape>"#,
                if k == 3 { r#"<boolean name="flip_normals" value="true"/>"# } else { "" }
            );
        }
        load(&scene(&body))
    };
    let few = spheres(16);
    assert_eq!((few.shapes.len(), few.instances.len()), (17, 0), "16 spheres stay meshes");
    let many = spheres(17);
    assert_eq!(many.shapes.len(), 1, "only the emitting sphere is a mesh");
    assert_eq!(many.instances.len(), 17);
    let groups: std::collections::BTreeSet<u32> = many.instances.iter().map(|i| i.group).collect();
    assert_eq!(groups.len(), 2, "one shared sphere, and its flipped twin");
    assert!(groups.iter().all(|&g| many.groups[g as usize].shapes.len() == 1));
    let flat = many.flattened();
    for (k, (a, b)) in flat.shapes[1..].iter().zip(&few.shapes[1..]).enumerate() {
        assert_eq!(a.mesh.positions, b.mesh.positions, "sphere {k}");
        assert_eq!(a.mesh.indices, b.mesh.indices, "sphere {k}: winding (flip_normals)");
        assert_eq!(a.mesh.normals, b.mesh.normals, "sphere {k}");
        assert_eq!(a.material, b.material, "sphere {k}");
        assert_eq!(a.parameterization, b.parameterization, "sphere {k}");
        let BsdfDesc::Diffuse { reflectance } = &a.material.front else { panic!("{:?}", a.material) };
        assert_eq!(reflectance.constant(), Some(Rgb::splat(k as f32 / 100.0)));
    }
}

#[test]
fn orthographic_sensor_and_other_integrators() {
    let xml = |integrator: &str, sensor: &str| {
        format!(
            r#"<scene version="3.0.0">{integrator}
            <sensor type="{sensor}"><transform name="to_world"><scale value="3"/></transform></sensor></scene>"#
        )
    };
    let d = load(&xml("", "orthographic"));
    assert_eq!(d.camera.projection, lightpath::scene::Projection::Orthographic);
    assert!((d.camera.to_world.x_axis.length() - 3.0).abs() < 1e-6, "the scale is the view's extent");
    // A perspective sensor must stay rigid.
    assert!(load_mitsuba_str(&xml("", "perspective"), Path::new("."), &[]).is_err());
    // An orthographic sensor has no field of view.
    let e = load_mitsuba_str(
        r#"<scene version="3.0.0"><sensor type="orthographic"><float name="fov" value="30"/></sensor></scene>"#,
        Path::new("."),
        &[],
    )
    .unwrap_err();
    assert!(e.to_string().contains("fov"), "{e}");

    let ortho = "orthographic";
    let d = load(&xml(r#"<integrator type="direct"><integer name="emitter_samples" value="4"/></integrator>"#, ortho));
    assert_eq!(d.integrator.max_depth, Some(2), "direct lighting is the path tracer cut at two segments");
    let r = load_mitsuba_str(
        &xml(r#"<integrator type="ptracer"><integer name="max_depth" value="6"/></integrator>"#, ortho),
        Path::new("."),
        &[],
    )
    .unwrap();
    assert_eq!(r.desc.integrator.max_depth, Some(6));
    assert!(r.warnings.iter().any(|w| w.contains("ptracer")), "{:?}", r.warnings);
    let d = load(&xml(r#"<integrator type="path"><boolean name="hide_emitters" value="true"/></integrator>"#, ortho));
    assert!(d.integrator.hide_emitters);
    let d = load(&xml(r#"<integrator type="depth"/>"#, ortho));
    assert_eq!(d.integrator.estimate, lightpath::scene::Estimate::Depth);
}

/// Mitsuba's differentiable integrators (`mitsuba.ad`) load as the path tracers whose primal
/// image they render, with their default of 6 segments, and accept their gradient-only
/// parameters; every sampling integrator's `block_size` and `timeout` are accepted too.
#[test]
fn differentiable_integrators_render_as_their_path_tracers() {
    let xml = |integrator: &str| {
        format!(
            r#"<scene version="3.0.0">{integrator}<sensor type="perspective"/>
            <medium type="homogeneous" id="fog"><rgb name="sigma_t" value="0.5"/></medium>
            <shape type="sphere"><ref name="interior" id="fog"/><bsdf type="null"/></shape></scene>"#
        )
    };
    let cases = [
        (r#"<integrator type="prb"/>"#, Some(6), 5, Strategy::Mis, false),
        (
            r#"<integrator type="prb_projective"><integer name="sppi" value="64"/><string name="guiding" value="grid"/></integrator>"#,
            Some(6),
            5,
            Strategy::Mis,
            false,
        ),
        (
            r#"<integrator type="prb_basic"><integer name="max_depth" value="-1"/><integer name="rr_depth" value="3"/></integrator>"#,
            None,
            3,
            Strategy::BsdfOnly,
            false,
        ),
        (
            r#"<integrator type="prbvolpath"><integer name="max_depth" value="12"/></integrator>"#,
            Some(12),
            5,
            Strategy::Mis,
            true,
        ),
        (
            r#"<integrator type="direct_projective"><integer name="max_depth" value="9"/><string name="project_seed" value="bsdf"/></integrator>"#,
            Some(2),
            u32::MAX,
            Strategy::Mis,
            false,
        ),
        (
            r#"<integrator type="path"><integer name="block_size" value="16"/></integrator>"#,
            None,
            5,
            Strategy::Mis,
            false,
        ),
    ];
    for (integrator, max_depth, rr_depth, strategy, media) in cases {
        let d = load(&xml(integrator)).flattened();
        assert_eq!(d.integrator.max_depth, max_depth, "{integrator}");
        assert_eq!(d.integrator.rr_depth, rr_depth, "{integrator}");
        assert_eq!(d.integrator.strategy, strategy, "{integrator}");
        assert_eq!(d.integrator.volumetric, media, "{integrator}");
        let has_media = d.shapes.iter().any(|s| s.media != lightpath::medium::MediumBoundary::None);
        assert_eq!(has_media, media, "{integrator}: media kept only by volumetric integrators");
    }
    let r = load_mitsuba_str(
        &xml(r#"<integrator type="path"><float name="timeout" value="30"/></integrator>"#),
        Path::new("."),
        &[],
    )
    .unwrap();
    assert!(r.warnings.iter().any(|w| w.contains("timeout")), "{:?}", r.warnings);
    // Unknown parameters are still errors, and the depth is checked as for `path`.
    for bad in [
        r#"<integrator type="prb"><integer name="spp" value="4"/></integrator>"#,
        r#"<integrator type="prb_basic"><integer name="max_depth" value="-2"/></integrator>"#,
    ] {
        assert!(load_mitsuba_str(&xml(bad), Path::new("."), &[]).is_err(), "{bad}");
    }
}

/// The cube's faces carry Mitsuba's texture coordinates: on the +z face, uv (0, 1) sits at
/// the corner (1, −1, 1) and (0, 0) at (−1, −1, 1).
#[test]
fn cube_texture_coordinates_follow_mitsuba() {
    let m = primitives::cube();
    let uvs = m.uvs.as_ref().unwrap();
    let find = |p: Vec3, n_axis: usize, n_sign: f32| {
        (0..m.positions.len())
            .find(|&i| {
                let face = i / 4;
                let t = m.indices[face * 2];
                let n = (m.positions[t[1] as usize] - m.positions[t[0] as usize])
                    .cross(m.positions[t[2] as usize] - m.positions[t[0] as usize]);
                m.positions[i] == p && (n[n_axis] * n_sign) > 0.0
            })
            .unwrap()
    };
    assert_eq!(uvs[find(Vec3::new(1.0, -1.0, 1.0), 2, 1.0)], glam::Vec2::new(0.0, 1.0));
    assert_eq!(uvs[find(Vec3::new(-1.0, -1.0, 1.0), 2, 1.0)], glam::Vec2::new(0.0, 0.0));
    assert_eq!(uvs[find(Vec3::new(1.0, 1.0, 1.0), 2, 1.0)], glam::Vec2::new(1.0, 1.0));
    // All faces wind outward.
    for t in &m.indices {
        let [a, b, c] = t.map(|i| m.positions[i as usize]);
        assert!((b - a).cross(c - a).dot(a + b + c) > 0.0);
    }
}

#[test]
fn cylinders_and_instances() {
    let d = load(
        r#"<scene version="3.0.0"><sensor type="perspective"/>
        <shape type="cylinder"><point name="p0" x="1" y="0" z="0"/><point name="p1" x="1" y="3" z="0"/><float name="radius" value="0.5"/></shape>
        <shape type="shapegroup" id="g">
            <shape type="rectangle"/>
            <shape type="cube"><transform name="to_world"><scale value="0.1"/></transform></shape>
        </shape>
        <shape type="instance"><ref id="g"/><transform name="to_world"><translate x="5"/></transform></shape>
        <shape type="instance"><ref id="g"/><transform name="to_world"><scale value="2"/></transform></shape>
        </scene>"#,
    );
    // The cylinder, and the group's two shapes stored once for the two instances that place it.
    assert_eq!(d.shapes.len(), 1);
    assert_eq!(d.groups.len(), 1);
    assert_eq!(d.groups[0].shapes.len(), 2);
    assert_eq!(d.instances.iter().map(|i| i.group).collect::<Vec<_>>(), [0, 0]);
    assert!(d.instances[0].name.ends_with(":7"), "{}", d.instances[0].name);
    // Flattened: the cylinder, then a copy of both shapes per instance.
    let d = d.flattened();
    assert_eq!(d.shapes.len(), 5);
    let area = primitives::mesh_area(&d.shapes[0].mesh);
    assert!((area - 2.0 * std::f64::consts::PI * 0.5 * 3.0).abs() < 1e-3 * area, "{area}");
    let b = lightpath::math::Aabb::from_points(&d.shapes[0].mesh.positions);
    assert!((b.min.y - 0.0).abs() < 1e-5 && (b.max.y - 3.0).abs() < 1e-5 && (b.center().x - 1.0).abs() < 1e-3);
    // Texture coordinates (φ/2π, z) about Mitsuba's frame around the axis d = +y (Duff et al.:
    // s = +x, t = −z), so u = 0 faces +x and u = 1/4 faces −z.
    let c = &d.shapes[0].mesh;
    for (uv, expect) in
        [(glam::Vec2::new(0.0, 0.0), Vec3::new(1.5, 0.0, 0.0)), (glam::Vec2::new(0.25, 1.0), Vec3::new(1.0, 3.0, -0.5))]
    {
        let i = c.uvs.as_ref().unwrap().iter().position(|&t| (t - uv).length() < 1e-6).expect("a vertex at that uv");
        assert!((c.positions[i] - expect).length() < 1e-3, "uv {uv}: {} against {expect}", c.positions[i]);
    }
    let r1 = lightpath::math::Aabb::from_points(&d.shapes[1].mesh.positions);
    assert!((r1.center().x - 5.0).abs() < 1e-6);
    let c2 = lightpath::math::Aabb::from_points(&d.shapes[4].mesh.positions);
    assert!((c2.max.x - 0.2).abs() < 1e-6, "the member's own transform, then the instance's");

    let e = load_mitsuba_str(
        r#"<scene version="3.0.0"><sensor type="perspective"/>
        <shape type="shapegroup" id="g"><shape type="rectangle"><emitter type="area"/></shape></shape></scene>"#,
        Path::new("."),
        &[],
    )
    .unwrap_err();
    assert!(e.to_string().contains("shapegroup"), "{e}");
    let e = load_mitsuba_str(
        r#"<scene version="3.0.0"><sensor type="perspective"/><shape type="instance"><ref id="nothing"/></shape></scene>"#,
        Path::new("."),
        &[],
    )
    .unwrap_err();
    assert!(e.to_string().contains("nothing"), "{e}");
}

/// Mitsuba's `pplastic`: its defaults (diffuse 0.5, Beckmann α 0.1, polypropylene in air) and
/// its parameters, anisotropic roughness included; equal indices are refused as by Mitsuba.
#[test]
fn polarized_plastic() {
    use lightpath::bsdf::microfacet::MicrofacetKind;
    let d = load(&scene(
        r#"<shape type="rectangle"><bsdf type="pplastic"/></shape>
           <shape type="rectangle"><bsdf type="pplastic"><rgb name="diffuse_reflectance" value="0.05, 0.03, 0.1"/>
               <rgb name="specular_reflectance" value="0.5, 0.8, 1"/><string name="distribution" value="ggx"/>
               <float name="alpha_u" value="0.05"/><float name="alpha_v" value="0.3"/><float name="int_ior" value="1.7"/></bsdf></shape>"#,
    ));
    let BsdfDesc::PolarizedPlastic(p) = d.shapes[0].material.front.clone() else {
        panic!("{:?}", d.shapes[0].material)
    };
    assert_eq!((p.diffuse_reflectance, p.specular_reflectance), (Texture::value(0.5), Texture::value(1.0)));
    assert_eq!(
        (p.distribution, p.alpha_u, p.alpha_v),
        (MicrofacetKind::Beckmann, Texture::value(0.1), Texture::value(0.1))
    );
    assert!((p.eta - 1.49 / 1.000277).abs() < 1e-6);
    let BsdfDesc::PolarizedPlastic(p) = d.shapes[1].material.front.clone() else { panic!() };
    assert_eq!(p.diffuse_reflectance, Texture::Constant(Rgb::new(0.05, 0.03, 0.1)));
    assert_eq!(p.specular_reflectance, Texture::Constant(Rgb::new(0.5, 0.8, 1.0)));
    assert_eq!(
        (p.distribution, p.alpha_u, p.alpha_v),
        (MicrofacetKind::Ggx, Texture::value(0.05), Texture::value(0.3))
    );
    assert!((p.eta - 1.7 / 1.000277).abs() < 1e-6);
    let e = load_mitsuba_str(
        &scene(r#"<shape type="rectangle"><bsdf type="pplastic"><float name="int_ior" value="1"/><float name="ext_ior" value="1"/></bsdf></shape>"#),
        Path::new("."),
        &[],
    )
    .unwrap_err();
    assert!(e.to_string().contains("differ"), "{e}");
}

#[test]
fn plastic_family() {
    use lightpath::bsdf::microfacet::MicrofacetKind;
    let d = load(&scene(
        r#"<shape type="rectangle"><bsdf type="plastic"/></shape>
           <shape type="rectangle"><bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.7, 0.2, 0.1"/>
               <string name="int_ior" value="BK7"/><float name="ext_ior" value="1.333"/><boolean name="nonlinear" value="true"/></bsdf></shape>
           <shape type="rectangle"><bsdf type="roughplastic"/></shape>
           <shape type="rectangle"><bsdf type="roughplastic"><string name="distribution" value="ggx"/>
               <float name="alpha" value="0.15"/><string name="int_ior" value="water"/></bsdf></shape>
           <shape type="rectangle"><bsdf type="principled"/></shape>
           <shape type="rectangle"><bsdf type="principled"><rgb name="base_color" value="0.8, 0.6, 0.2"/>
               <float name="metallic" value="0.4"/><float name="specular" value="0.3"/><float name="clearcoat" value="0.6"/>
               <float name="spec_trans" value="0"/></bsdf></shape>
           <shape type="rectangle"><bsdf type="principled"><float name="eta" value="1.33"/></bsdf></shape>
           <shape type="rectangle"><bsdf type="principled"><float name="spec_trans" value="0.7"/><float name="eta" value="1"/></bsdf></shape>
           <shape type="rectangle"><bsdf type="principled"><float name="spec_trans" value="0.7"/><float name="specular" value="0"/></bsdf></shape>"#,
    ));
    let bsdf = |i: usize| d.shapes[i].material.front.clone();
    let BsdfDesc::Plastic(p) = bsdf(0) else { panic!("{:?}", bsdf(0)) };
    assert_eq!(
        (p.diffuse_reflectance, p.specular_reflectance, p.nonlinear),
        (Texture::value(0.5), Texture::value(1.0), false)
    );
    assert!((p.eta - 1.49 / 1.000277).abs() < 1e-6);
    let BsdfDesc::Plastic(p) = bsdf(1) else { panic!() };
    assert!((p.eta - 1.5046 / 1.333).abs() < 1e-6 && p.nonlinear);
    assert_eq!(p.diffuse_reflectance, Texture::Constant(Rgb::new(0.7, 0.2, 0.1)));
    let BsdfDesc::RoughPlastic(r) = bsdf(2) else { panic!() };
    assert_eq!(r.distribution().kind, MicrofacetKind::Beckmann);
    assert!((r.distribution().alpha_x - 0.1).abs() < 1e-7 && !r.nonlinear);
    let BsdfDesc::RoughPlastic(r) = bsdf(3) else { panic!() };
    assert_eq!(r.distribution().kind, MicrofacetKind::Ggx);
    assert!((r.distribution().alpha_x - 0.15).abs() < 1e-7 && (r.eta() - 1.333 / 1.000277).abs() < 1e-6);
    let BsdfDesc::Principled(q) = bsdf(4) else { panic!() };
    assert_eq!(q, lightpath::bsdf::PrincipledDesc::mitsuba_default());
    let BsdfDesc::Principled(q) = bsdf(5) else { panic!() };
    assert_eq!(q.metallic, Texture::value(0.4));
    assert!((q.eta - lightpath::bsdf::principled::eta_from_specular(0.3)).abs() < 1e-6);
    let BsdfDesc::Principled(q) = bsdf(6) else { panic!() };
    assert_eq!(q.eta, 1.33);
    // With transmission, Mitsuba moves η = 1 to 1.001 and specular = 0 to 10⁻³.
    let BsdfDesc::Principled(q) = bsdf(7) else { panic!() };
    assert_eq!((q.spec_trans, q.eta), (Texture::value(0.7), 1.001));
    let BsdfDesc::Principled(q) = bsdf(8) else { panic!() };
    assert_eq!(q.eta, lightpath::bsdf::principled::eta_from_specular(1e-3));

    for (xml, kind, msg) in [
        (r#"<bsdf type="principled"><float name="spec_trans" value="1.5"/></bsdf>"#, ErrorKind::Invalid, "spec_trans"),
        (
            r#"<bsdf type="principled"><float name="eta" value="1.5"/><float name="specular" value="0.5"/></bsdf>"#,
            ErrorKind::Invalid,
            "either eta or specular",
        ),
        (
            r#"<bsdf type="plastic"><string name="int_ior" value="unobtainium"/></bsdf>"#,
            ErrorKind::Invalid,
            "unknown index of refraction",
        ),
        (
            r#"<bsdf type="roughplastic"><float name="int_ior" value="1.3"/><float name="ext_ior" value="1.3"/></bsdf>"#,
            ErrorKind::Invalid,
            "differ",
        ),
        (
            r#"<bsdf type="roughplastic"><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/></bsdf>"#,
            ErrorKind::Unsupported,
            "anisotropic",
        ),
        (
            r#"<bsdf type="roughplastic"><string name="distribution" value="phong"/></bsdf>"#,
            ErrorKind::Invalid,
            "beckmann",
        ),
    ] {
        let e = load_mitsuba_str(&scene(&format!("<shape type=\"rectangle\">{xml}</shape>")), Path::new("."), &[])
            .unwrap_err();
        assert_eq!(e.kind, kind, "{e}");
        assert!(e.to_string().contains(msg), "{e}");
    }
}

fn bsdf_of(inner: &str) -> BsdfDesc {
    let d = load(&format!(
        r#"<scene version="3.0.0"><sensor type="perspective"/><shape type="rectangle">{inner}</shape></scene>"#
    ));
    d.shapes[0].material.front.clone()
}

fn load_err(inner: &str) -> String {
    let xml = format!(
        r#"<scene version="3.0.0"><sensor type="perspective"/><shape type="rectangle">{inner}</shape></scene>"#
    );
    load_mitsuba_str(&xml, Path::new("."), &[]).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn conductor_parameters_and_defaults() {
    use lightpath::bsdf::microfacet::MicrofacetKind;
    // Mitsuba's default material is "none": η = 0, k = 1.
    let BsdfDesc::Conductor(c) = bsdf_of(r#"<bsdf type="conductor"/>"#) else { panic!() };
    assert_eq!((c.eta, c.k), (Texture::value(0.0), Texture::value(1.0)));
    assert_eq!(c.specular_reflectance, Texture::value(1.0));
    // A preset, with the values Mitsuba 3.9.1's scalar_rgb conductor ends up with.
    let BsdfDesc::Conductor(c) = bsdf_of(
        r#"<bsdf type="conductor"><string name="material" value="Au"/><rgb name="specular_reflectance" value="0.5, 0.6, 0.7"/></bsdf>"#,
    ) else {
        panic!()
    };
    assert!(
        close(c.eta.constant().unwrap(), [0.143036, 0.375307, 1.44205], 1e-5)
            && close(c.k.constant().unwrap(), [3.983, 2.38556, 1.60336], 1e-4),
        "{c:?}"
    );
    assert_eq!(c.specular_reflectance, Texture::Constant(Rgb::new(0.5, 0.6, 0.7)));
    // roughconductor: Beckmann, α = 0.1 by default.
    let BsdfDesc::RoughConductor(r) = bsdf_of(r#"<bsdf type="roughconductor"/>"#) else { panic!() };
    assert_eq!(r.distribution, MicrofacetKind::Beckmann);
    assert_eq!((r.alpha_u.clone(), r.alpha_v.clone()), (Texture::value(0.1), Texture::value(0.1)));
    assert_eq!((r.eta, r.k), (Texture::value(0.0), Texture::value(1.0)));
    let BsdfDesc::RoughConductor(r) = bsdf_of(
        r#"<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.6"/><boolean name="sample_visible" value="false"/><string name="material" value="Cu"/></bsdf>"#,
    ) else {
        panic!()
    };
    assert_eq!(r.distribution, MicrofacetKind::Ggx);
    assert_eq!((r.alpha_u.clone(), r.alpha_v.clone()), (Texture::value(0.1), Texture::value(0.6)));
    assert!(close(r.eta.constant().unwrap(), [0.201005, 0.92375, 1.10222], 1e-5), "{r:?}");
    // Inline eta/k: floats are grey, sampled spectra are weighted by D65 but not clamped to 1
    // (values from Mitsuba 3.9.1 scalar_rgb for the same XML).
    let BsdfDesc::Conductor(c) = bsdf_of(
        r#"<bsdf type="conductor"><spectrum name="eta" value="400:1.5, 700:2.5"/><spectrum name="k" value="2.0"/></bsdf>"#,
    ) else {
        panic!()
    };
    assert!(close(c.eta.constant().unwrap(), [2.29716, 1.97609, 1.62841], 2e-4), "{c:?}");
    assert_eq!(c.k, Texture::value(2.0));
}

#[test]
fn conductor_errors() {
    let e = load_err(r#"<bsdf type="conductor"><string name="material" value="Unobtainium"/></bsdf>"#);
    assert!(e.starts_with("<string>:1:") && e.contains("unknown conductor material \"Unobtainium\""), "{e}");
    assert!(e.contains("valid: none, Ag, Al,") && e.contains("Au") && e.contains("W, a-C"), "{e}");
    let e = load_err(
        r#"<bsdf type="conductor"><string name="material" value="Au"/><float name="eta" value="1.5"/></bsdf>"#,
    );
    assert!(e.contains("give one or the other"), "{e}");
    let e =
        load_err(r#"<bsdf type="conductor"><string name="material" value="Au"/><float name="k" value="1.5"/></bsdf>"#);
    assert!(e.contains("unknown parameter \"k\""), "{e}");
    let e = load_err(
        r#"<bsdf type="roughconductor"><float name="alpha" value="0.3"/><float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.2"/></bsdf>"#,
    );
    assert!(e.contains("either alpha or alpha_u/alpha_v"), "{e}");
    let e = load_err(r#"<bsdf type="roughconductor"><float name="alpha_u" value="0.2"/></bsdf>"#);
    assert!(e.contains("needs both"), "{e}");
    let e = load_err(r#"<bsdf type="roughconductor"><string name="distribution" value="phong"/></bsdf>"#);
    assert!(e.contains("unknown distribution \"phong\"") && e.contains("beckmann, ggx"), "{e}");
}

/// Mitsuba gives a shape without a BSDF a diffuse one of reflectance 0.5, but a black one when
/// the shape emits.
#[test]
fn default_bsdf_of_emitters_is_black() {
    let d = load(&scene(r#"<shape type="rectangle"><emitter type="area"/></shape><shape type="rectangle"/>"#));
    assert_eq!(refl(&d, 0), Rgb::splat(0.0));
    assert_eq!(refl(&d, 1), Rgb::splat(0.5));
}

/// Colour parameters of the layered models take textures, and so do principled's scalar
/// ones where Mitsuba takes them (not `eta`, a plain float in Mitsuba's `principled`).
#[test]
fn layered_models_take_textures() {
    let d = load(&scene(
        r#"<shape type="rectangle"><bsdf type="plastic"><texture name="diffuse_reflectance" type="checkerboard"/></bsdf></shape>
           <shape type="rectangle"><bsdf type="principled"><texture name="base_color" type="checkerboard"/>
               <texture name="roughness" type="checkerboard"/><texture name="spec_trans" type="checkerboard"/></bsdf></shape>"#,
    ));
    let BsdfDesc::Plastic(p) = &d.shapes[0].material.front else { panic!() };
    assert!(matches!(p.diffuse_reflectance, Texture::Checkerboard(_)));
    let BsdfDesc::Principled(q) = &d.shapes[1].material.front else { panic!() };
    assert!(matches!(q.base_color, Texture::Checkerboard(_)));
    assert!(matches!((&q.roughness, &q.spec_trans), (Texture::Checkerboard(_), Texture::Checkerboard(_))));
    for (xml, kind) in [
        (r#"<bsdf type="principled"><texture name="eta" type="checkerboard"/></bsdf>"#, ErrorKind::Unsupported),
        (
            r#"<bsdf type="principled"><texture name="roughness" type="checkerboard"><float name="color0" value="2"/></texture></bsdf>"#,
            ErrorKind::Invalid,
        ),
        (
            r#"<bsdf type="principled"><float name="roughness" value="0.5"/><texture name="roughness" type="checkerboard"/></bsdf>"#,
            ErrorKind::Invalid,
        ),
    ] {
        let e = load_mitsuba_str(&scene(&format!(r#"<shape type="rectangle">{xml}</shape>"#)), Path::new("."), &[])
            .unwrap_err();
        assert_eq!(e.kind, kind, "{e}");
    }
}

#[test]
fn principledthin_parameters() {
    use lightpath::bsdf::PrincipledThinDesc;
    let d = load(&scene(
        r#"<shape type="rectangle"><bsdf type="principledthin"/></shape>
           <shape type="rectangle"><bsdf type="principledthin"><rgb name="base_color" value="0.7, 0.1, 0.1"/>
               <float name="roughness" value="0.15"/><float name="spec_tint" value="0.1"/><float name="anisotropic" value="0.5"/>
               <float name="spec_trans" value="0.8"/><float name="diff_trans" value="1.3"/><float name="eta" value="1.33"/>
               <float name="sheen" value="0.2"/><float name="sheen_tint" value="0.3"/><float name="flatness" value="0.4"/>
               <float name="specular_reflectance_sampling_rate" value="2"/><float name="diffuse_transmittance_sampling_rate" value="3"/></bsdf></shape>
           <shape type="rectangle"><bsdf type="principledthin"><texture name="eta" type="checkerboard">
               <float name="color0" value="1.2"/><float name="color1" value="1.6"/></texture>
               <texture name="diff_trans" type="checkerboard"/></bsdf></shape>"#,
    ));
    let bsdf = |i: usize| d.shapes[i].material.front.clone();
    assert_eq!(bsdf(0), BsdfDesc::PrincipledThin(PrincipledThinDesc::default()));
    let BsdfDesc::PrincipledThin(q) = bsdf(1) else { panic!() };
    assert_eq!(
        q,
        PrincipledThinDesc {
            base_color: Texture::Constant(Rgb::new(0.7, 0.1, 0.1)),
            roughness: Texture::value(0.15),
            spec_tint: Texture::value(0.1),
            anisotropic: Texture::value(0.5),
            spec_trans: Texture::value(0.8),
            diff_trans: Texture::value(1.3),
            eta: Texture::value(1.33),
            sheen: Texture::value(0.2),
            sheen_tint: Texture::value(0.3),
            flatness: Texture::value(0.4),
            sampling_rates: [2.0, 1.0, 1.0, 3.0],
        }
    );
    let BsdfDesc::PrincipledThin(q) = bsdf(2) else { panic!() };
    assert!(matches!((&q.eta, &q.diff_trans), (Texture::Checkerboard(_), Texture::Checkerboard(_))));
    for (xml, kind, msg) in [
        (r#"<float name="diff_trans" value="2.5"/>"#, ErrorKind::Invalid, "diff_trans"),
        (r#"<float name="spec_trans" value="-0.1"/>"#, ErrorKind::Invalid, "spec_trans"),
        (r#"<float name="clearcoat" value="0.5"/>"#, ErrorKind::Invalid, "clearcoat"),
        (r#"<float name="eta" value="0"/>"#, ErrorKind::Invalid, "eta"),
    ] {
        let xml = format!(r#"<shape type="rectangle"><bsdf type="principledthin">{xml}</bsdf></shape>"#);
        let e = load_mitsuba_str(&scene(&xml), Path::new("."), &[]).unwrap_err();
        assert!(e.kind == kind && e.to_string().contains(msg), "{e}");
    }
}

#[test]
fn blendbsdf_and_mask() {
    use lightpath::scene::MaterialDesc;
    let diffuse = |c: f32| BsdfDesc::Diffuse { reflectance: Texture::value(c) };
    let d = load(&scene(
        r#"<shape type="rectangle"><bsdf type="blendbsdf"><float name="weight" value="0.3"/>
               <bsdf type="diffuse"><float name="reflectance" value="0.2"/></bsdf>
               <bsdf type="twosided"><bsdf type="diffuse"><float name="reflectance" value="0.7"/></bsdf></bsdf></bsdf></shape>
           <shape type="rectangle"><bsdf type="mask"><texture name="opacity" type="checkerboard"/>
               <bsdf type="twosided"><bsdf type="diffuse"/></bsdf></bsdf></shape>
           <shape type="rectangle"><bsdf type="mask"><bsdf type="diffuse"/></bsdf></shape>"#,
    ));
    assert_eq!(
        d.shapes[0].material.front,
        BsdfDesc::Blend {
            weight: Texture::value(0.3),
            bsdfs: Box::new([MaterialDesc::one_sided(diffuse(0.2)), MaterialDesc::two_sided(diffuse(0.7))]),
        }
    );
    let BsdfDesc::Mask { opacity, material } = &d.shapes[1].material.front else { panic!() };
    assert!(matches!(opacity, Texture::Checkerboard(_)));
    assert_eq!(**material, MaterialDesc::two_sided(diffuse(0.5)));
    // Mitsuba's default opacity.
    let BsdfDesc::Mask { opacity, .. } = &d.shapes[2].material.front else { panic!() };
    assert_eq!(*opacity, Texture::value(0.5));

    let one = r#"<bsdf type="diffuse"/>"#;
    for (xml, kind, msg) in [
        (format!(r#"<bsdf type="blendbsdf">{one}{one}</bsdf>"#), ErrorKind::Invalid, "needs a weight"),
        (
            format!(r#"<bsdf type="blendbsdf"><float name="weight" value="0.5"/>{one}</bsdf>"#),
            ErrorKind::Invalid,
            "two",
        ),
        (
            format!(r#"<bsdf type="blendbsdf"><float name="weight" value="1.5"/>{one}{one}</bsdf>"#),
            ErrorKind::Invalid,
            "weight",
        ),
        (format!(r#"<bsdf type="mask">{one}{one}</bsdf>"#), ErrorKind::Invalid, "exactly one"),
        (format!(r#"<bsdf type="mask"><float name="alpha" value="0.5"/>{one}</bsdf>"#), ErrorKind::Invalid, "alpha"),
        (format!(r#"<bsdf type="twosided"><bsdf type="mask">{one}</bsdf></bsdf>"#), ErrorKind::Invalid, "transmits"),
        (r#"<bsdf type="twosided"><bsdf type="dielectric"/></bsdf>"#.into(), ErrorKind::Invalid, "transmits"),
        (
            r#"<bsdf type="twosided"><bsdf type="principled"><float name="spec_trans" value="0.2"/></bsdf></bsdf>"#
                .into(),
            ErrorKind::Invalid,
            "transmits",
        ),
        (
            format!(
                r#"<bsdf type="twosided"><bsdf type="blendbsdf"><float name="weight" value="0.5"/>{one}<bsdf type="principledthin"/></bsdf></bsdf>"#
            ),
            ErrorKind::Invalid,
            "transmits",
        ),
        (
            format!(r#"<bsdf type="mask"><bsdf type="bumpmap"><texture type="checkerboard"/>{one}</bsdf></bsdf>"#),
            ErrorKind::Unsupported,
            "bump maps inside",
        ),
        (
            format!(r#"<bsdf type="bumpmap"><texture type="checkerboard"/><bsdf type="mask">{one}</bsdf></bsdf>"#),
            ErrorKind::Unsupported,
            "mask",
        ),
        (
            format!(r#"<bsdf type="mask"><texture name="weight" type="checkerboard"/>{one}</bsdf>"#),
            ErrorKind::Unsupported,
            "weight",
        ),
    ] {
        let xml = format!(r#"<shape type="rectangle">{xml}</shape>"#);
        let e = load_mitsuba_str(&scene(&xml), Path::new("."), &[]).unwrap_err();
        assert!(e.kind == kind && e.to_string().contains(msg), "{xml}: {e}");
    }
}

/// Roughness of roughconductor and roughdielectric, and η and k of the conductors, take
/// textures where Mitsuba does (roughplastic's alpha does not, as in Mitsuba).
#[test]
fn textured_roughness_and_conductor_index() {
    let d = load(&scene(
        r#"<shape type="rectangle"><bsdf type="roughconductor"><texture name="alpha" type="checkerboard"/>
               <texture name="eta" type="checkerboard"/><rgb name="k" value="3, 2, 1"/></bsdf></shape>
           <shape type="rectangle"><bsdf type="roughdielectric"><texture name="alpha_u" type="checkerboard"/>
               <float name="alpha_v" value="0.3"/></bsdf></shape>
           <shape type="rectangle"><bsdf type="conductor"><texture name="k" type="checkerboard"/></bsdf></shape>"#,
    ));
    let chk = |t: &Texture| matches!(t, Texture::Checkerboard(_));
    let BsdfDesc::RoughConductor(r) = &d.shapes[0].material.front else { panic!() };
    assert!(chk(&r.alpha_u) && chk(&r.alpha_v) && chk(&r.eta) && r.k == Texture::Constant(Rgb::new(3.0, 2.0, 1.0)));
    let BsdfDesc::RoughDielectric(r) = &d.shapes[1].material.front else { panic!() };
    assert!(chk(&r.alpha_u) && r.alpha_v == Texture::value(0.3));
    let BsdfDesc::Conductor(c) = &d.shapes[2].material.front else { panic!() };
    assert!(chk(&c.k) && c.eta == Texture::value(0.0));
    for (xml, kind, msg) in [
        (
            r#"<bsdf type="roughplastic"><texture name="alpha" type="checkerboard"/></bsdf>"#,
            ErrorKind::Unsupported,
            "alpha",
        ),
        (
            r#"<bsdf type="dielectric"><texture name="alpha" type="checkerboard"/></bsdf>"#,
            ErrorKind::Unsupported,
            "alpha",
        ),
        (
            r#"<bsdf type="conductor"><texture name="alpha" type="checkerboard"/></bsdf>"#,
            ErrorKind::Unsupported,
            "alpha",
        ),
        (
            r#"<bsdf type="roughconductor"><texture name="alpha_u" type="checkerboard"/></bsdf>"#,
            ErrorKind::Invalid,
            "needs both",
        ),
        (
            r#"<bsdf type="roughconductor"><float name="alpha" value="0.2"/><texture name="alpha_u" type="checkerboard"/><float name="alpha_v" value="0.2"/></bsdf>"#,
            ErrorKind::Invalid,
            "either alpha",
        ),
        (
            r#"<bsdf type="conductor"><string name="material" value="Au"/><texture name="k" type="checkerboard"/></bsdf>"#,
            ErrorKind::Invalid,
            "give one or the other",
        ),
        (r#"<bsdf type="roughdielectric"><float name="alpha" value="-0.1"/></bsdf>"#, ErrorKind::Invalid, "alpha"),
    ] {
        let e = load_mitsuba_str(&scene(&format!(r#"<shape type="rectangle">{xml}</shape>"#)), Path::new("."), &[])
            .unwrap_err();
        assert!(e.kind == kind && e.to_string().contains(msg), "{xml}: {e}");
    }
}

/// Every Mitsuba 3 reconstruction filter with its parameters and defaults
/// (`src/rfilters/*.cpp`); unknown parameters and bad values are errors with a location.
#[test]
fn reconstruction_filters() {
    let load = |rfilter: &str| {
        let xml = format!(
            r#"<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm">{rfilter}</film></sensor></scene>"#
        );
        load_mitsuba_str(&xml, Path::new("."), &[]).map(|s| s.desc.film.filter)
    };
    let sep = |f: FilterProfile| FilterDesc::Separable { x: f, y: f, clip_to_image: true };
    let third = 1.0f32 / 3.0;
    let cases = [
        (r#"<rfilter type="box"/>"#, FilterDesc::Box),
        (r#"<rfilter type="tent"/>"#, sep(FilterProfile::Tent { radius: 1.0 })),
        (
            r#"<rfilter type="tent"><float name="radius" value="2.5"/></rfilter>"#,
            sep(FilterProfile::Tent { radius: 2.5 }),
        ),
        (r#"<rfilter type="gaussian"/>"#, FilterDesc::MITSUBA_DEFAULT),
        (r#"<rfilter type="mitchell"/>"#, sep(FilterProfile::Mitchell { b: third, c: third, radius: 2.0 })),
        (
            r#"<rfilter type="mitchell"><float name="B" value="0.5"/><float name="C" value="0.25"/></rfilter>"#,
            sep(FilterProfile::Mitchell { b: 0.5, c: 0.25, radius: 2.0 }),
        ),
        (r#"<rfilter type="catmullrom"/>"#, sep(FilterProfile::Mitchell { b: 0.0, c: 0.5, radius: 2.0 })),
        (r#"<rfilter type="lanczos"/>"#, sep(FilterProfile::Lanczos { radius: 3.0, tau: 3.0 })),
        (
            r#"<rfilter type="lanczos"><integer name="lobes" value="2"/></rfilter>"#,
            sep(FilterProfile::Lanczos { radius: 2.0, tau: 2.0 }),
        ),
        ("", FilterDesc::MITSUBA_DEFAULT),
        // `sample_border` samples beyond the image too: the whole filter at the border.
        (
            r#"<boolean name="sample_border" value="true"/>"#,
            FilterDesc::Separable {
                x: FilterProfile::Gaussian { stddev: 0.5, radius: 2.0 },
                y: FilterProfile::Gaussian { stddev: 0.5, radius: 2.0 },
                clip_to_image: false,
            },
        ),
        (r#"<boolean name="sample_border" value="true"/><rfilter type="box"/>"#, FilterDesc::Box),
    ];
    for (rfilter, want) in cases {
        assert_eq!(load(rfilter).unwrap(), want, "{rfilter}");
    }
    for bad in [
        r#"<rfilter type="box"><float name="radius" value="1"/></rfilter>"#,
        r#"<rfilter type="gaussian"><float name="radius" value="1"/></rfilter>"#,
        r#"<rfilter type="gaussian"><float name="stddev" value="-1"/></rfilter>"#,
        r#"<rfilter type="tent"><float name="radius" value="0"/></rfilter>"#,
        r#"<rfilter type="lanczos"><integer name="lobes" value="0"/></rfilter>"#,
        r#"<rfilter type="sinc"/>"#,
    ] {
        let e = load(bad).unwrap_err().to_string();
        assert!(e.contains(":1:"), "{bad}: {e}");
    }
}

/// A crop window is the image's size and where it lies on the film; the whole film is no
/// window; one that does not fit is an error naming its line.
#[test]
fn crop_windows() {
    let load = |film: &str| {
        let xml = format!(
            r#"<scene version="3.0.0"><sensor type="perspective"><film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="32"/>
{film}</film></sensor></scene>"#
        );
        load_mitsuba_str(&xml, Path::new("."), &[]).map(|s| s.desc.film)
    };
    let f = load(r#"<integer name="crop_offset_x" value="10"/><integer name="crop_offset_y" value="4"/><integer name="crop_width" value="20"/><integer name="crop_height" value="8"/>"#).unwrap();
    assert_eq!((f.width, f.height), (20, 8));
    assert_eq!(f.crop, Some(CropWindow { full_width: 64, full_height: 32, x: 10, y: 4 }));
    let f = load(r#"<integer name="crop_width" value="64"/>"#).unwrap();
    assert_eq!((f.width, f.height, f.crop), (64, 32, None));
    for bad in [
        r#"<integer name="crop_offset_x" value="50"/><integer name="crop_width" value="20"/>"#,
        r#"<integer name="crop_height" value="0"/>"#,
    ] {
        let e = load(bad).unwrap_err().to_string();
        assert!(e.contains(":2:") && e.contains("does not fit"), "{bad}: {e}");
    }
}

/// Mitsuba's `null` BSDF is a mask of opacity 0: light passes on unchanged (Mitsuba 3.9.1's
/// `path` renders a null and an opacity-0 mask occluder the same: 0.916 and 0.916 image means
/// at 1024 spp); it takes no parameters.
#[test]
fn null_bsdf_is_a_pass_through() {
    let load = |bsdf: &str| {
        let xml = format!(
            r#"<scene version="3.0.0"><sensor type="perspective"/><shape type="sphere">{bsdf}</shape></scene>"#
        );
        load_mitsuba_str(&xml, Path::new("."), &[])
    };
    let d = load(r#"<bsdf type="null"/>"#).unwrap().desc.flattened();
    let BsdfDesc::Mask { opacity, .. } = &d.shapes[0].material.front else { panic!("{:?}", d.shapes[0].material) };
    assert_eq!(*opacity, lightpath::texture::Texture::value(0.0));
    let e = load(r#"<bsdf type="null"><float name="opacity" value="1"/></bsdf>"#).unwrap_err().to_string();
    assert!(e.contains("opacity") && e.contains(":1:"), "{e}");
}

/// `volpath` and `volpathmis` without media are the path tracer with the same parameters;
/// `aov` renders its nested integrator's image (its AOV layers are not rendered, with a
/// warning saying so).
#[test]
fn volumetric_and_aov_integrators() {
    let load = |integrator: &str| {
        let xml = format!(r#"<scene version="3.0.0"><sensor type="perspective"/>{integrator}</scene>"#);
        load_mitsuba_str(&xml, Path::new("."), &[])
    };
    let path = load(r#"<integrator type="path"><integer name="max_depth" value="7"/><integer name="rr_depth" value="3"/><boolean name="hide_emitters" value="true"/></integrator>"#).unwrap();
    for ty in ["volpath", "volpathmis"] {
        let s = load(&format!(r#"<integrator type="{ty}"><integer name="max_depth" value="7"/><integer name="rr_depth" value="3"/><boolean name="hide_emitters" value="true"/></integrator>"#)).unwrap();
        // The same parameters; volumetric path tracing renders media and passes masks as
        // index-matched boundaries.
        assert!(s.desc.integrator.volumetric && !path.desc.integrator.volumetric, "{ty}");
        let as_path = IntegratorDesc { volumetric: false, ..s.desc.integrator };
        assert_eq!(format!("{as_path:?}"), format!("{:?}", path.desc.integrator), "{ty}");
        assert!(s.warnings.is_empty(), "{ty}: {:?}", s.warnings);
    }
    let aov = load(r#"<integrator type="aov"><string name="aovs" value="nn:sh_normal"/><integrator type="path"><integer name="max_depth" value="7"/><integer name="rr_depth" value="3"/><boolean name="hide_emitters" value="true"/></integrator></integrator>"#).unwrap();
    assert_eq!(format!("{:?}", aov.desc.integrator), format!("{:?}", path.desc.integrator));
    assert!(aov.warnings.iter().any(|w| w.contains("nn:sh_normal")), "{:?}", aov.warnings);
    let e = load(r#"<integrator type="aov"><string name="aovs" value="dd:depth"/></integrator>"#).unwrap_err();
    assert!(e.to_string().contains("exactly one nested integrator"), "{e}");
}

/// The perspective sensor's principal point offset is read; the other sensors have none, as
/// in Mitsuba (which refuses the parameter there).
#[test]
fn principal_point_offset() {
    let sensor = |ty: &str| {
        let lens = if ty == "thinlens" { r#"<float name="aperture_radius" value="0.1"/>"# } else { "" };
        format!(
            r#"<scene version="3.0.0"><sensor type="{ty}">{lens}<float name="principal_point_offset_x" value="0.25"/>
            <float name="principal_point_offset_y" value="-0.5"/></sensor></scene>"#
        )
    };
    let d = load(&sensor("perspective"));
    assert_eq!(d.camera.principal_point_offset, glam::Vec2::new(0.25, -0.5));
    for ty in ["thinlens", "orthographic"] {
        let e = load_mitsuba_str(&sensor(ty), Path::new("."), &[]).unwrap_err().to_string();
        assert!(e.contains("principal_point_offset_x") && e.contains("no principal point"), "{ty}: {e}");
    }
}

/// Mitsuba's `merge` renders its children: they load as the same shapes, materials and
/// emitters as when listed outside it; a merge holding an instance is an error.
#[test]
fn merge_holds_its_children() {
    let children = r#"<shape type="rectangle"><bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.2, 0.3"/></bsdf></shape>
        <shape type="cube"><transform name="to_world"><scale value="0.1"/></transform><emitter type="area"/></shape>
        <shape type="sphere"><point name="center" x="3" y="0" z="0"/></shape>"#;
    let scene = |body: &str| format!(r#"<scene version="3.0.0"><sensor type="perspective"/>{body}</scene>"#);
    let merged = load(&scene(&format!(r#"<shape type="merge">{children}</shape>"#)));
    let plain = load(&scene(children));
    assert_eq!(merged.shapes.len(), 3);
    for (m, p) in merged.shapes.iter().zip(&plain.shapes) {
        assert_eq!((&m.mesh.positions, &m.material, &m.emission), (&p.mesh.positions, &p.material, &p.emission));
    }
    assert!(close(refl(&merged, 0), [0.1, 0.2, 0.3], 0.0));
    let e = load_mitsuba_str(
        &scene(
            r#"<shape type="shapegroup" id="g"><shape type="cube"/></shape>
        <shape type="merge"><shape type="instance"><ref id="g"/></shape></shape>"#,
        ),
        Path::new("."),
        &[],
    )
    .unwrap_err();
    assert!(e.to_string().contains("a merge can only hold plain shapes"), "{e}");
}
