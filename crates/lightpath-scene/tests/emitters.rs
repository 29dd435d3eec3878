//! Emitters not attached to shapes: envmap, point, spot, directional, with Mitsuba 3's
//! parameter names and defaults.

mod common;
use common::*;
use glam::{Mat4, Vec3};
use lightpath::color::Rgb;
use lightpath::scene::{LightDesc, Scene, SceneDesc};
use lightpath::texture::Texture;
use lightpath_scene::{load_mitsuba_str, ErrorKind, LoadError};
use std::path::Path;

fn load_in(dir: &Path, body: &str) -> SceneDesc {
    load_mitsuba_str(&scene(body), dir, &[]).unwrap_or_else(|e| panic!("{e}")).desc
}

fn err_in(dir: &Path, body: &str) -> LoadError {
    load_mitsuba_str(&scene(body), dir, &[]).expect_err("the scene should not load")
}

fn close3(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

/// A W × H EXR whose pixel (x, y) is (x, y, 1) · 0.5.
fn write_exr(dir: &Path, name: &str, w: usize, h: usize) -> std::path::PathBuf {
    let path = dir.join(name);
    exr::prelude::write_rgb_file(&path, w, h, |x, y| (x as f32 * 0.5, y as f32 * 0.5, 0.5f32)).unwrap();
    path
}

#[test]
fn envmap_from_exr() {
    let dir = temp_dir("envmap");
    write_exr(&dir, "sky.exr", 4, 3);
    let d = load_in(
        &dir,
        r#"<emitter type="envmap"><string name="filename" value="sky.exr"/><float name="scale" value="2"/>
           <transform name="to_world"><rotate y="1" angle="90"/></transform></emitter>"#,
    );
    let [LightDesc::Envmap { image, scale, to_world }] = &d.lights[..] else { panic!("{:?}", d.lights) };
    assert_eq!((image.width(), image.height(), *scale), (4, 3, 2.0));
    assert_eq!(image.pixel(3, 1), [1.5, 0.5, 0.5]);
    assert_eq!(image.pixel(0, 2), [0.0, 1.0, 0.5]);
    assert!(to_world.abs_diff_eq(Mat4::from_rotation_y(std::f32::consts::FRAC_PI_2), 1e-6));
    // Defaults: scale 1, identity; the scene builds and the light is an environment.
    let d = load_in(&dir, r#"<emitter type="envmap"><string name="filename" value="sky.exr"/></emitter>"#);
    let LightDesc::Envmap { scale, to_world, .. } = &d.lights[0] else { panic!() };
    assert_eq!((*scale, *to_world), (1.0, Mat4::IDENTITY));
    let s = Scene::new(d).unwrap();
    assert!(s.environment().is_some());
}

#[test]
fn envmap_errors_name_the_file() {
    let dir = temp_dir("envmap-errors");
    let e = err_in(&dir, r#"<emitter type="envmap"><string name="filename" value="missing.exr"/></emitter>"#);
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(e.to_string().contains("missing.exr"), "{e}");
    std::fs::write(dir.join("corrupt.exr"), b"this is not an EXR file").unwrap();
    let e = err_in(&dir, r#"<emitter type="envmap"><string name="filename" value="corrupt.exr"/></emitter>"#);
    assert_eq!(e.kind, ErrorKind::Parse);
    assert!(e.to_string().contains("corrupt.exr"), "{e}");
    std::fs::write(dir.join("corrupt.hdr"), b"#?RADIANCE\ngarbage").unwrap();
    let e = err_in(&dir, r#"<emitter type="envmap"><string name="filename" value="corrupt.hdr"/></emitter>"#);
    assert!(e.kind == ErrorKind::Parse && e.to_string().contains("corrupt.hdr"), "{e}");
    write_exr(&dir, "tiny.exr", 2, 2);
    let e = err_in(&dir, r#"<emitter type="envmap"><string name="filename" value="tiny.exr"/></emitter>"#);
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("tiny.exr") && e.to_string().contains("2×3"), "{e}");
    let e = err_in(&dir, r#"<emitter type="envmap"/>"#);
    assert!(e.to_string().contains("filename"), "{e}");
    write_exr(&dir, "ok.exr", 4, 3);
    let e = err_in(
        &dir,
        r#"<emitter type="envmap"><string name="filename" value="ok.exr"/><transform name="to_world"><scale value="2"/></transform></emitter>"#,
    );
    assert_eq!(e.kind, ErrorKind::Unsupported, "{e}");
}

/// Radiance HDR files are read as linear values.
#[test]
fn envmap_from_hdr() {
    let dir = temp_dir("envmap-hdr");
    let img = image::Rgb32FImage::from_fn(6, 3, |x, y| image::Rgb([x as f32, y as f32 * 2.0, 4.0]));
    image::DynamicImage::ImageRgb32F(img).save_with_format(dir.join("m.hdr"), image::ImageFormat::Hdr).unwrap();
    let d = load_in(&dir, r#"<emitter type="envmap"><string name="filename" value="m.hdr"/></emitter>"#);
    let LightDesc::Envmap { image, .. } = &d.lights[0] else { panic!() };
    assert_eq!((image.width(), image.height()), (6, 3));
    let p = image.pixel(5, 2);
    assert!((p[0] - 5.0).abs() < 0.05 && (p[1] - 4.0).abs() < 0.05 && (p[2] - 4.0).abs() < 0.05, "{p:?}");
}

#[test]
fn point_light() {
    let d = load_in(
        Path::new("."),
        r#"<emitter type="point"><point name="position" value="1, 2, 3"/><rgb name="intensity" value="4, 5, 6"/></emitter>"#,
    );
    assert_eq!(
        d.lights,
        vec![LightDesc::Point { position: Vec3::new(1.0, 2.0, 3.0), intensity: Rgb::new(4.0, 5.0, 6.0) }]
    );
    let d = load_in(
        Path::new("."),
        r#"<emitter type="point"><transform name="to_world"><translate value="0, 1, 0"/></transform><float name="intensity" value="3"/></emitter>"#,
    );
    assert_eq!(d.lights, vec![LightDesc::Point { position: Vec3::Y, intensity: Rgb::splat(3.0) }]);
    let d = load_in(Path::new("."), r#"<emitter type="point"/>"#);
    assert_eq!(d.lights, vec![LightDesc::Point { position: Vec3::ZERO, intensity: Rgb::splat(1.0) }]);
    let e = err_in(
        Path::new("."),
        r#"<emitter type="point"><point name="position" value="1, 2, 3"/><transform name="to_world"><translate value="0, 1, 0"/></transform></emitter>"#,
    );
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("only one"), "{e}");
    let e = err_in(Path::new("."), r#"<emitter type="point"><float name="radiance" value="1"/></emitter>"#);
    assert!(e.to_string().contains("unknown parameter \"radiance\""), "{e}");
}

#[test]
fn spot_light() {
    let d = load_in(
        Path::new("."),
        r#"<emitter type="spot"><transform name="to_world"><lookat origin="2.5, 4, 2" target="0, 0, 0"/></transform>
           <rgb name="intensity" value="60, 55, 50"/></emitter>"#,
    );
    let [LightDesc::Spot { to_world, intensity, cutoff_angle, beam_width, falloff, ref texture }] = d.lights[..] else {
        panic!("{:?}", d.lights)
    };
    assert_eq!((intensity, cutoff_angle, beam_width), (Rgb::new(60.0, 55.0, 50.0), 20.0, 15.0));
    assert_eq!(falloff, lightpath::light::SpotFalloff::Linear, "Mitsuba's falloff is linear in the angle");
    assert!(texture.is_none());
    // The spot points along the lookat's local +Z, from its origin.
    assert!(close3(to_world.w_axis.truncate(), Vec3::new(2.5, 4.0, 2.0)));
    assert!(close3(to_world.transform_vector3(Vec3::Z), -Vec3::new(2.5, 4.0, 2.0).normalize()));
    let d = load_in(
        Path::new("."),
        r#"<emitter type="spot"><float name="cutoff_angle" value="40"/><float name="beam_width" value="10"/></emitter>"#,
    );
    let [LightDesc::Spot { cutoff_angle, beam_width, .. }] = d.lights[..] else { panic!() };
    assert_eq!((cutoff_angle, beam_width), (40.0, 10.0));
    let d = load_in(Path::new("."), r#"<emitter type="spot"><float name="cutoff_angle" value="40"/></emitter>"#);
    let [LightDesc::Spot { beam_width, .. }] = d.lights[..] else { panic!() };
    assert_eq!(beam_width, 30.0);
    // A projected texture must vary, as in Mitsuba; no other texture is taken.
    let d = load_in(Path::new("."), r#"<emitter type="spot"><texture type="checkerboard" name="texture"/></emitter>"#);
    let [LightDesc::Spot { texture: Some(Texture::Checkerboard(_)), .. }] = &d.lights[..] else {
        panic!("{:?}", d.lights)
    };
    let e = err_in(
        Path::new("."),
        r#"<emitter type="spot"><texture type="rawconstant" name="texture"><float name="value" value="2"/></texture></emitter>"#,
    );
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("must be spatially varying"), "{e}");
    let e = err_in(Path::new("."), r#"<emitter type="spot"><texture type="checkerboard" name="intensity"/></emitter>"#);
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("takes no texture"), "{e}");
    let e = err_in(Path::new("."), r#"<emitter type="spot"><float name="cutoff_angle" value="-5"/></emitter>"#);
    assert_eq!(e.kind, ErrorKind::Invalid);
}

#[test]
fn directional_light() {
    let d = load_in(
        Path::new("."),
        r#"<emitter type="directional"><vector name="direction" value="0, -2, 0"/><rgb name="irradiance" value="1, 2, 3"/></emitter>"#,
    );
    assert_eq!(d.lights, vec![LightDesc::Directional { direction: -Vec3::Y, irradiance: Rgb::new(1.0, 2.0, 3.0) }]);
    // Default: travelling along +Z (Mitsuba's local +Z); to_world rotates it.
    let d = load_in(Path::new("."), r#"<emitter type="directional"/>"#);
    assert_eq!(d.lights, vec![LightDesc::Directional { direction: Vec3::Z, irradiance: Rgb::splat(1.0) }]);
    let d = load_in(
        Path::new("."),
        r#"<emitter type="directional"><transform name="to_world"><lookat origin="0, 0, 0" target="1, 0, 0" up="0, 1, 0"/></transform></emitter>"#,
    );
    let [LightDesc::Directional { direction, .. }] = d.lights[..] else { panic!() };
    assert!(close3(direction, Vec3::X), "{direction}");
    let e = err_in(
        Path::new("."),
        r#"<emitter type="directional"><vector name="direction" value="0, -1, 0"/><transform name="to_world"><rotate x="1" angle="3"/></transform></emitter>"#,
    );
    assert_eq!(e.kind, ErrorKind::Invalid);
}

#[test]
fn unsupported_emitter_lists_the_supported_ones() {
    let e = err_in(Path::new("."), r#"<emitter type="sunsky"/>"#);
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert!(e.to_string().contains("area, constant, envmap, point, spot, projector, directional"), "{e}");
}

/// Two environments are one too many; delta lights can be mixed with anything.
#[test]
fn scene_with_several_emitters() {
    let dir = temp_dir("envmap-two");
    write_exr(&dir, "a.exr", 4, 3);
    let d = load_in(
        &dir,
        r#"<emitter type="envmap"><string name="filename" value="a.exr"/></emitter><emitter type="point"/><emitter type="spot"/><emitter type="directional"/>"#,
    );
    assert_eq!(Scene::new(d).unwrap().lights().len(), 4);
    let d = load_in(
        &dir,
        r#"<emitter type="envmap"><string name="filename" value="a.exr"/></emitter><emitter type="constant"/>"#,
    );
    assert!(Scene::new(d).is_err());
}

/// A textured area radiance reads the same texel where a ray hits the light as at the point
/// `sample_li` picks there, for the three ways shapes get uvs (a rectangle's vertex uvs, the
/// barycentric fallback of the tessellated disk, the sphere's analytic map), and `pdf_li` at
/// the hit is the pdf of the sample: the two halves of MIS see one emitter. The checkerboard
/// is stretched along u so that a swapped or mirrored uv shows. A sample within float
/// rounding of a square's or a triangle's edge may be hit on the other side of it, hence the
/// 1% allowance.
#[test]
fn textured_area_radiance_agrees_between_hits_and_samples() {
    use lightpath::light::Light;
    use lightpath::math::{Ray, Vec2};
    let checker = r#"<texture type="checkerboard" name="radiance"><rgb name="color0" value="1, 2, 3"/>
        <rgb name="color1" value="0.5"/><transform name="to_uv"><scale x="3" y="1"/></transform></texture>"#;
    let d = load_in(
        Path::new("."),
        &format!(
            r#"<shape type="rectangle"><transform name="to_world"><translate z="-2"/></transform>
                   <emitter type="area">{checker}</emitter></shape>
               <shape type="disk"><transform name="to_world"><rotate x="1" angle="180"/><translate z="2"/></transform>
                   <emitter type="area">{checker}</emitter></shape>
               <shape type="sphere"><point name="center" x="3" y="0" z="0"/><float name="radius" value="0.5"/>
                   <emitter type="area">{checker}</emitter></shape>"#
        ),
    );
    let scene = Scene::new(d).unwrap();
    assert_eq!(scene.lights().len(), 3);
    let n = 4000;
    for (id, light) in scene.lights().iter().enumerate() {
        let Light::Area(light) = light else { panic!("{light:?}") };
        let (mut sampled, mut disagreements) = (0, 0);
        for i in 0..n {
            let u = Vec2::new((i as f32 + 0.5) / n as f32, (i as f32 * 0.618_034).fract());
            // The sphere's far side faces away from the origin and is not sampled.
            let Some(ls) = light.sample_li(Vec3::ZERO, u) else { continue };
            sampled += 1;
            let hit = scene.intersect(&Ray::new(Vec3::ZERO, ls.wi), f32::INFINITY).unwrap();
            assert_eq!(scene.area_light(&hit).map(|(i, _)| i as usize), Some(id));
            let le = light.l(&scene.texture_context(&hit), hit.n_geometric, -ls.wi);
            let pdf = light.pdf_li(Vec3::ZERO, hit.p, hit.n_geometric);
            disagreements += usize::from(le != ls.radiance || (pdf - ls.pdf).abs() > 1e-3 * ls.pdf);
        }
        assert!(sampled >= n / 3, "light {id}: only {sampled} of {n} samples");
        assert!(
            disagreements * 100 <= sampled,
            "light {id}: {disagreements} of {sampled} samples disagree with the hit"
        );
    }
}

/// A light sample has no mesh attributes to read, so a `mesh_attribute` radiance (even nested
/// in a checkerboard), or projected texture, is refused rather than rendered black.
#[test]
fn mesh_attribute_radiance_is_refused() {
    let d = load_in(
        Path::new("."),
        r#"<shape type="rectangle"><emitter type="area"><texture type="checkerboard" name="radiance">
               <texture type="mesh_attribute" name="color0"><string name="name" value="vertex_color"/></texture>
           </texture></emitter></shape>"#,
    );
    let e = Scene::new(d).unwrap_err();
    assert!(e.to_string().contains("mesh_attribute texture in an emitter is not supported"), "{e}");
    let d = load_in(
        Path::new("."),
        r#"<emitter type="projector"><texture type="mesh_attribute" name="irradiance"><string name="name" value="face_color"/></texture></emitter>"#,
    );
    assert!(Scene::new(d).is_err());
}

/// `projector`: Mitsuba's field-of-view rules on the irradiance image's aspect (1 × 1 for a
/// texture that is not a bitmap), `scale`, and unknown parameters refused.
#[test]
fn projector_light() {
    let d = load_in(
        Path::new("."),
        r#"<emitter type="projector"><float name="fov" value="60"/><float name="scale" value="3"/>
           <texture type="checkerboard" name="irradiance"/></emitter>"#,
    );
    let [LightDesc::Projector { scale, tan_half_fov, image: Texture::Checkerboard(_), .. }] = &d.lights[..] else {
        panic!("{:?}", d.lights)
    };
    let t = 30f32.to_radians().tan();
    assert!(*scale == 3.0 && (tan_half_fov.x - t).abs() < 1e-6 && (tan_half_fov.y - t).abs() < 1e-6);
    // Mitsuba's default: a 50 mm lens as a diagonal fov, so 34.02° along x of a square image.
    let d = load_in(Path::new("."), r#"<emitter type="projector"/>"#);
    let [LightDesc::Projector { tan_half_fov, image: irradiance, .. }] = &d.lights[..] else { panic!() };
    assert_eq!(irradiance.constant(), Some(Rgb::splat(1.0)));
    assert!((tan_half_fov.x - (0.5 * 34.0221f32.to_radians()).tan()).abs() < 1e-4, "{tan_half_fov}");
    let e = err_in(Path::new("."), r#"<emitter type="projector"><float name="cutoff_angle" value="5"/></emitter>"#);
    assert!(e.to_string().contains("unknown parameter \"cutoff_angle\""), "{e}");
}

/// `<spectrum type="…">` plugins as Mitsuba 3.9.1's RGB variants load them (rendering a
/// constant emitter of each with `scalar_rgb`): `uniform` and `d65` grey, `srgb` its colour.
/// `regular`, `irregular` and `blackbody`, which those variants refuse, are converted as inline
/// lists are: `irregular` exactly as the same list inline, `regular` as its evenly spaced one,
/// and a black body within 0.5% of what `scalar_rgb` makes of Planck's law listed every 5 nm
/// (733.096, 349.574, 112.734 at 3000 K; 43918.7, 41406.5, 43580.5 at 6500 K; Mitsuba's
/// `scalar_spectral` renders its `blackbody` plugin at 733.9, 349.9, 112.0 and 43920, 41459,
/// 43412, the same within its noise). Unknown types and parameters are errors.
#[test]
fn spectrum_plugins() {
    let dir = temp_dir("spectrum-plugins");
    let radiance = |spectrum: &str| {
        let d = load_in(&dir, &format!(r#"<emitter type="constant">{spectrum}</emitter>"#));
        let [LightDesc::Constant { radiance }] = d.lights.as_slice() else { panic!("{:?}", d.lights) };
        *radiance
    };
    assert_eq!(
        radiance(r#"<spectrum type="uniform" name="radiance"><float name="value" value="2"/></spectrum>"#),
        Rgb::splat(2.0)
    );
    assert_eq!(radiance(r#"<spectrum type="d65" name="radiance"/>"#), Rgb::splat(1.0));
    assert_eq!(
        radiance(r#"<spectrum type="d65" name="radiance"><float name="scale" value="3"/></spectrum>"#),
        Rgb::splat(3.0)
    );
    assert_eq!(
        radiance(r#"<spectrum type="srgb" name="radiance"><rgb name="color" value="0.5, 0.2, 0.1"/></spectrum>"#),
        Rgb::new(0.5, 0.2, 0.1)
    );
    let inline = radiance(r#"<spectrum name="radiance" value="400:1, 550:2, 700:3"/>"#);
    assert_eq!(
        radiance(
            r#"<spectrum type="irregular" name="radiance"><string name="wavelengths" value="400, 550, 700"/><string name="values" value="1, 2, 3"/></spectrum>"#
        ),
        inline
    );
    assert_eq!(
        radiance(
            r#"<spectrum type="regular" name="radiance"><float name="wavelength_min" value="400"/><float name="wavelength_max" value="700"/><string name="values" value="1, 2, 3"/></spectrum>"#
        ),
        inline
    );
    for (t, want) in [(3000, [733.096, 349.574, 112.734]), (6500, [43918.7, 41406.5, 43580.5])] {
        let c = radiance(&format!(
            r#"<spectrum type="blackbody" name="radiance"><float name="temperature" value="{t}"/></spectrum>"#
        ));
        for (i, w) in want.into_iter().enumerate() {
            assert!((c[i] as f64 - w).abs() < 5e-3 * w, "{t} K channel {i}: {c:?} vs {want:?}");
        }
    }
    for (spectrum, needle) in [
        (r#"<spectrum type="cie1931" name="radiance"/>"#, "spectrum type \"cie1931\""),
        (r#"<spectrum type="blackbody" name="radiance"/>"#, "needs \"temperature\""),
        (r#"<spectrum type="d65" name="radiance"><float name="gain" value="2"/></spectrum>"#, "no parameter \"gain\""),
    ] {
        let e = err_in(&dir, &format!(r#"<emitter type="constant">{spectrum}</emitter>"#)).to_string();
        assert!(e.contains(needle) && e.contains("<string>:3:"), "{spectrum}: {e}");
    }
}

/// Mitsuba's `directionalarea` emits along its surface's normal alone, which no camera or
/// surface ray meets: its shape renders as a black surface (Mitsuba's default BSDF for an
/// emitter) and lights nothing, with a warning saying why; a BSDF given to it still reflects.
/// Under `ptracer`, which Mitsuba renders by light tracing, it would light the scene, so that
/// pair is refused.
#[test]
fn directional_area_emits_nothing_that_camera_paths_meet() {
    let dir = temp_dir("directionalarea");
    let quad = |inner: &str| {
        format!(
            r#"<emitter type="constant"><rgb name="radiance" value="0.5"/></emitter>
            <shape type="rectangle"><transform name="to_world"><translate z="5"/></transform>
            <emitter type="directionalarea"><rgb name="radiance" value="10"/></emitter>{inner}</shape>"#
        )
    };
    let loaded = load_mitsuba_str(&scene(&quad("")), &dir, &[]).unwrap();
    assert!(loaded.warnings.iter().any(|w| w.contains("directionalarea") && w.contains("adds nothing")));
    let shape = &loaded.desc.shapes[0];
    assert!(shape.emission.is_none());
    assert_eq!(
        shape.material.front,
        lightpath::scene::BsdfDesc::Diffuse { reflectance: Texture::value(0.0) },
        "black, as Mitsuba makes an emitter's default BSDF"
    );
    assert_eq!(loaded.desc.lights.len(), 1, "only the sky is a light");
    let d = load_in(&dir, &quad(r#"<bsdf type="diffuse"><rgb name="reflectance" value="0.3"/></bsdf>"#));
    assert_eq!(d.shapes[0].material.front, lightpath::scene::BsdfDesc::Diffuse { reflectance: Texture::value(0.3) });

    let e = err_in(&dir, &format!(r#"<integrator type="ptracer"/>{}"#, quad("")));
    assert!(e.to_string().contains("ptracer") && e.to_string().contains(":5:13"), "{e}");
    let e = err_in(&dir, r#"<emitter type="directionalarea"/>"#);
    assert!(e.to_string().contains("nested in a <shape>"), "{e}");
}
