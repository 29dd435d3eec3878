//! Participating media in the Mitsuba and pbrt-v4 loaders: parameters and defaults,
//! references, the camera's medium, which integrators render them, and errors.

mod common;

use common::{fail_pbrt, load_pbrt, scene, temp_dir};
use glam::{Mat4, Vec3};
use lightpath::color::Rgb;
use lightpath::medium::cloud::Cloud;
use lightpath::medium::{BlendPhase, Medium, MediumBoundary, Phase, TabulatedPhase};
use lightpath_scene::{load_mitsuba_str, ErrorKind};
use std::path::Path;
use std::sync::Arc;

fn close(a: Rgb, b: Rgb) -> bool {
    (a.r - b.r).abs() < 1e-5 && (a.g - b.g).abs() < 1e-5 && (a.b - b.b).abs() < 1e-5
}

fn mitsuba(body: &str) -> (lightpath::scene::SceneDesc, Vec<String>) {
    let l = load_mitsuba_str(&scene(body), Path::new("."), &[]).unwrap_or_else(|e| panic!("{e}"));
    // Spheres are instances of one shared sphere: flattened, each is a shape of its own.
    (l.desc.flattened(), l.warnings)
}

/// Mitsuba's `homogeneous`: σ_t = `sigma_t`·`scale`, σ_s = `albedo`·σ_t; `hg`'s g, isotropic
/// by default; a shape's interior and exterior, a `<ref>` to a top-level medium, the
/// sensor's medium. `volpath` is volumetric and keeps them; `path` drops them, as Mitsuba's
/// path tracer ignores media, with a warning.
#[test]
fn mitsuba_homogeneous_media() {
    let body = |integrator: &str| {
        format!(
            r#"<integrator type="{integrator}"/>
<medium type="homogeneous" id="fog"><float name="sigma_t" value="0.5"/></medium>
<shape type="sphere">
    <bsdf type="null"/>
    <medium name="interior" type="homogeneous">
        <rgb name="sigma_t" value="1, 0.5, 0.25"/><float name="scale" value="4"/><rgb name="albedo" value="0.5, 1, 0"/>
        <phase type="hg"><float name="g" value="0.3"/></phase>
    </medium>
    <ref name="exterior" id="fog"/>
</shape>"#
        )
    };
    let (d, warnings) = mitsuba(&body("volpath"));
    assert!(d.integrator.volumetric && warnings.is_empty(), "{warnings:?}");
    let MediumBoundary::Interface { inside: Some(inside), outside: Some(outside) } = &d.shapes[0].media else {
        panic!("{:?}", d.shapes[0].media)
    };
    assert!(close(inside.sigma_s, Rgb::new(2.0, 2.0, 0.0)) && close(inside.sigma_a, Rgb::new(2.0, 0.0, 1.0)));
    assert_eq!(inside.phase, Phase::HenyeyGreenstein { g: 0.3 });
    // Mitsuba's defaults: albedo 0.75, isotropic.
    assert_eq!(*outside, Medium::homogeneous(Rgb::splat(0.125), Rgb::splat(0.375), Phase::default()));
    assert_eq!(d.camera.medium, None);

    let (d, warnings) = mitsuba(&body("path"));
    assert!(!d.integrator.volumetric && d.shapes[0].media == MediumBoundary::None);
    assert!(warnings.iter().any(|w| w.contains("media are ignored")), "{warnings:?}");

    let xml = r#"<scene version="3.0.0">
    <integrator type="volpathmis"/>
    <medium type="homogeneous" id="fog">
        <float name="sigma_t" value="0.5"/><float name="albedo" value="1"/><phase type="rayleigh"/>
    </medium>
    <sensor type="perspective"><ref id="fog"/></sensor>
</scene>"#;
    let d = load_mitsuba_str(xml, Path::new("."), &[]).unwrap().desc;
    assert_eq!(d.camera.medium, Some(Medium { sigma_s: Rgb::splat(0.5), phase: Phase::Rayleigh, ..Medium::default() }));
}

/// Media Mitsuba refuses or lightpath does not render are errors naming the line.
#[test]
fn mitsuba_media_errors() {
    let fails = |body: &str, kind: ErrorKind, words: &str| {
        let e = load_mitsuba_str(&scene(body), Path::new("."), &[]).expect_err(body);
        assert_eq!(e.kind, kind, "{e}");
        assert!(e.to_string().contains(words) && e.to_string().contains(":4"), "{e}");
    };
    fails(
        r#"<shape type="sphere"><medium name="interior" type="heterogeneous"><volume name="sigma_t" type="gridvolume">
<string name="filename" value="x.vol"/><string name="wrap_mode" value="wrap"/></volume></medium></shape>"#,
        ErrorKind::Invalid,
        "invalid wrap_mode \"wrap\"",
    );
    fails(
        r#"<shape type="sphere">
<medium name="inside" type="homogeneous"/></shape>"#,
        ErrorKind::Invalid,
        "interior",
    );
    fails(
        r#"<shape type="sphere"><medium name="interior" type="homogeneous">
<phase type="hg"><float name="g" value="1"/></phase></medium></shape>"#,
        ErrorKind::Invalid,
        "g must lie",
    );
    fails(
        r#"<shape type="sphere"><medium name="interior" type="homogeneous">
<phase type="sggx"/></medium></shape>"#,
        ErrorKind::Unsupported,
        "sggx",
    );
}

const TRIANGLE: &str = r#"Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]"#;

/// pbrt-v4's `homogeneous`: σ_a and σ_s (1 by default) times `scale`, `g`; `MediumInterface`
/// with one name for both sides makes no boundary, two different ones an interface; the
/// camera is in the outside medium current at `Camera`. The default integrator renders media;
/// `path` drops them with a warning.
#[test]
fn pbrt_homogeneous_media() {
    let text = |integrator: &str| {
        format!(
            r#"MakeNamedMedium "smoke" "string type" "homogeneous" "rgb sigma_a" [0.1 0.2 0.3] "rgb sigma_s" [1 2 3] "float scale" 2 "float g" -0.4
MakeNamedMedium "air" "string type" "homogeneous" "float scale" 0.5
MediumInterface "" "air"
{integrator}
Camera "perspective"
WorldBegin
LightSource "point"
AttributeBegin
MediumInterface "smoke" "air"
Material "interface"
{TRIANGLE}
AttributeEnd
MediumInterface "air"
{TRIANGLE}"#
        )
    };
    let (d, warnings) = load_pbrt("media", &text(""));
    let air = Medium::homogeneous(Rgb::splat(0.5), Rgb::splat(0.5), Phase::default());
    assert!(d.integrator.volumetric && warnings.is_empty(), "{warnings:?}");
    assert_eq!(d.camera.medium, Some(air.clone()));
    let MediumBoundary::Interface { inside: Some(smoke), outside: Some(outside) } = &d.shapes[0].media else {
        panic!("{:?}", d.shapes[0].media)
    };
    assert!(close(smoke.sigma_a, Rgb::new(0.2, 0.4, 0.6)) && close(smoke.sigma_s, Rgb::new(2.0, 4.0, 6.0)));
    assert_eq!((&smoke.phase, outside), (&Phase::HenyeyGreenstein { g: -0.4 }, &air));
    assert_eq!(d.shapes[1].media, MediumBoundary::None, "the same medium on both sides is no boundary");

    let (d, warnings) = load_pbrt("media-path", &text(r#"Integrator "path""#));
    assert!(d.camera.medium.is_none() && d.shapes[0].media == MediumBoundary::None);
    assert!(warnings.iter().any(|w| w.contains("ignores the scene's media")), "{warnings:?}");
}

#[test]
fn pbrt_media_errors() {
    let e = fail_pbrt("media-unknown", &format!("WorldBegin\nMediumInterface \"fog\" \"\"\n{TRIANGLE}"));
    assert!(e.to_string().contains("no medium named \"fog\"") && e.to_string().contains(":3"), "{e}");
    let e = fail_pbrt("media-grid", r#"MakeNamedMedium "c" "string type" "nanovdb""#);
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("needs \"string filename\""), "{e}");
    let e = fail_pbrt("media-preset", r#"MakeNamedMedium "m" "string type" "homogeneous" "string preset" "Wholemilk""#);
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("Wholemilk"), "{e}");
    let e = fail_pbrt("media-g", r#"MakeNamedMedium "m" "string type" "homogeneous" "float g" 1"#);
    assert!(e.to_string().contains("g 1"), "{e}");
}

/// A Mitsuba `.vol` file: header, box, values (x fastest, channels interleaved).
fn vol(res: [i32; 3], channels: i32, bbox: [f32; 6], values: &[f32]) -> Vec<u8> {
    let mut b = b"VOL\x03".to_vec();
    for v in [1, res[0], res[1], res[2], channels] {
        b.extend(v.to_le_bytes());
    }
    for v in bbox.iter().chain(values) {
        b.extend(v.to_le_bytes());
    }
    b
}

/// Loads the Mitsuba scene `body` from a folder that also holds `files`.
fn mitsuba_with_files(
    tag: &str,
    body: &str,
    files: &[(&str, Vec<u8>)],
) -> lightpath_scene::Result<lightpath_scene::LoadedScene> {
    let dir = temp_dir(tag);
    for (name, bytes) in files {
        std::fs::write(dir.join(name), bytes).unwrap();
    }
    std::fs::write(dir.join("scene.xml"), scene(body)).unwrap();
    lightpath_scene::load_scene(&dir.join("scene.xml"), &[])
}

/// The interior medium of the first shape.
fn interior(d: &lightpath::scene::SceneDesc) -> Medium {
    match &d.shapes[0].media {
        MediumBoundary::Interface { inside: Some(m), .. } => m.clone(),
        other => panic!("{other:?}"),
    }
}

/// (σ_a, σ_s) of a heterogeneous medium at `p`.
fn at(m: &Medium, p: Vec3) -> (Rgb, Rgb) {
    m.density.as_ref().expect("heterogeneous").coefficients(m.sigma_a, m.sigma_s, p)
}

/// Mitsuba's `heterogeneous`: σ_t = `scale`·(the `sigma_t` grid), σ_s = albedo·σ_t, the
/// albedo constant or a grid; each grid fills the unit cube its `to_world` places (or, with
/// `use_grid_bbox`, the file's box), samples at cell centres, clamped at the borders or, with
/// `repeat`, blended with the opposite face's.
#[test]
fn mitsuba_grid_media() {
    let density = vol([2, 1, 1], 1, [0.0, 0.0, 0.0, 1.0, 1.0, 1.0], &[1.0, 3.0]);
    let albedo = vol([1, 1, 2], 3, [-1.0, 0.0, 0.0, 1.0, 1.0, 2.0], &[0.2, 0.4, 0.6, 1.0, 0.0, 0.5]);
    let body = r#"<integrator type="volpath"/><shape type="sphere"><bsdf type="null"/>
<medium name="interior" type="heterogeneous">
    <volume name="sigma_t" type="gridvolume"><string name="filename" value="density.vol"/>
        <transform name="to_world"><scale x="4" y="1" z="1"/><translate x="10"/></transform></volume>
    <float name="scale" value="2"/><float name="albedo" value="0.25"/>
    <phase type="hg"><float name="g" value="0.5"/></phase>
</medium></shape>
<shape type="sphere"><bsdf type="null"/>
<medium name="interior" type="heterogeneous">
    <volume name="sigma_t" type="gridvolume"><string name="filename" value="density.vol"/>
        <string name="filter_type" value="nearest"/></volume>
    <volume name="albedo" type="gridvolume"><string name="filename" value="albedo.vol"/>
        <boolean name="use_grid_bbox" value="true"/></volume>
</medium></shape>
<shape type="sphere"><bsdf type="null"/>
<medium name="interior" type="heterogeneous">
    <volume name="sigma_t" type="gridvolume"><string name="filename" value="density.vol"/>
        <string name="wrap_mode" value="repeat"/></volume>
</medium></shape>"#;
    let l = mitsuba_with_files("mi-grid", body, &[("density.vol", density), ("albedo.vol", albedo)]).unwrap();
    assert!(l.warnings.is_empty(), "{:?}", l.warnings);
    let desc = l.desc.flattened(); // each sphere a shape
    let m = interior(&desc);
    assert_eq!(m.phase, Phase::HenyeyGreenstein { g: 0.5 });
    // Samples at x = 11 and 13 (cell centres of [10, 14]); clamped beyond; zero outside.
    let (y, z) = (0.5, 0.5);
    let (a, s) = at(&m, Vec3::new(13.0, y, z));
    assert!(close(a, Rgb::splat(0.75 * 2.0 * 3.0)) && close(s, Rgb::splat(0.25 * 2.0 * 3.0)), "{a:?} {s:?}");
    let (a, _) = at(&m, Vec3::new(12.0, y, z));
    assert!(close(a, Rgb::splat(0.75 * 2.0 * 2.0)), "halfway: {a:?}");
    let (a, _) = at(&m, Vec3::new(10.2, 0.05, z));
    assert!(close(a, Rgb::splat(0.75 * 2.0)), "clamped at the border: {a:?}");
    assert_eq!(at(&m, Vec3::new(9.9, y, z)), (Rgb::BLACK, Rgb::BLACK));
    // The albedo grid over the file's box x ∈ [−1, 1], z ∈ [0, 2] (two samples along z);
    // the extinction grid nearest-filtered over the unit cube, σ_t = 1 (scale 1) at x < ½.
    let m = match &desc.shapes[1].media {
        MediumBoundary::Interface { inside: Some(m), .. } => m.clone(),
        other => panic!("{other:?}"),
    };
    let (a, s) = at(&m, Vec3::new(0.3, 0.5, 0.5));
    assert!(close(s, Rgb::new(0.2, 0.4, 0.6)) && close(a, Rgb::new(0.8, 0.6, 0.4)), "{a:?} {s:?}");
    let (a, s) = at(&m, Vec3::new(0.7, 0.5, 1.0));
    let albedo = Rgb::new(0.6, 0.2, 0.55); // halfway between the two albedo samples
    assert!(close(s, albedo * 3.0) && close(a, (Rgb::WHITE - albedo) * 3.0), "{a:?} {s:?}");
    // `repeat`: a tenth of a cell from the face at x = 0, 0.4 of the far sample (3) and 0.6
    // of the near one (1); clamped, it would be 1.
    let m = match &desc.shapes[2].media {
        MediumBoundary::Interface { inside: Some(m), .. } => m.clone(),
        other => panic!("{other:?}"),
    };
    let (a, s) = at(&m, Vec3::new(0.05, 0.5, 0.5));
    assert!(close(a + s, Rgb::splat(1.8)), "{a:?} {s:?}");
}

/// Grid media Mitsuba refuses, lightpath does not render, or whose files are bad: errors
/// naming the file and line.
#[test]
fn mitsuba_grid_media_errors() {
    let grid = |file: &str, extra: &str| {
        format!(
            r#"<shape type="sphere"><bsdf type="null"/><medium name="interior" type="heterogeneous">{extra}
<volume name="sigma_t" type="gridvolume"><string name="filename" value="{file}"/></volume></medium></shape>"#
        )
    };
    let ok = vol([1, 1, 1], 1, [0.0, 0.0, 0.0, 1.0, 1.0, 1.0], &[1.0]);
    let fails = |body: &str, kind: ErrorKind, words: &[&str]| {
        let e =
            mitsuba_with_files("mi-grid-err", body, &[("ok.vol", ok.clone()), ("bad.vol", b"VOL\x03short".to_vec())])
                .expect_err(body);
        let text = e.to_string();
        assert!(e.kind == kind && words.iter().all(|w| text.contains(w)), "{e}");
    };
    fails(&grid("missing.vol", ""), ErrorKind::Io, &["missing.vol", "not found", ":4"]);
    fails(&grid("bad.vol", ""), ErrorKind::Parse, &["bad.vol", "48-byte header", ":4"]);
    let homogeneous = r#"<shape type="sphere"><bsdf type="null"/><medium name="interior" type="homogeneous">
<volume name="sigma_t" type="gridvolume"><string name="filename" value="ok.vol"/></volume></medium></shape>"#;
    fails(homogeneous, ErrorKind::Invalid, &["needs a heterogeneous medium", ":4"]);
    let constant_sigma = r#"<shape type="sphere"><bsdf type="null"/>
<medium name="interior" type="heterogeneous"><volume name="albedo" type="gridvolume"><string name="filename" value="ok.vol"/></volume></medium></shape>"#;
    fails(constant_sigma, ErrorKind::Unsupported, &["constant sigma_t", ":4"]);
    let bright = vol([1, 1, 1], 1, [0.0, 0.0, 0.0, 1.0, 1.0, 1.0], &[1.5]);
    let body = r#"<shape type="sphere"><bsdf type="null"/>
<medium name="interior" type="heterogeneous"><volume name="sigma_t" type="gridvolume"><string name="filename" value="bright.vol"/></volume>
<volume name="albedo" type="gridvolume"><string name="filename" value="bright.vol"/></volume></medium></shape>"#;
    let e = mitsuba_with_files("mi-grid-albedo", body, &[("bright.vol", bright)]).unwrap_err();
    assert!(e.to_string().contains("albedo values must lie in [0, 1]") && e.to_string().contains(":4"), "{e}");
}

/// pbrt-v4's `uniformgrid` (σ_a, σ_s times `scale` times the `density` grid over `p0`–`p1`
/// in the coordinate system at `MakeNamedMedium`, fading to zero over the outer half cells)
/// and `rgbgrid` (RGB coefficient grids; a missing one is 1).
#[test]
fn pbrt_grid_media() {
    let text = r#"Translate 10 0 0
MakeNamedMedium "smoke" "string type" "uniformgrid" "rgb sigma_a" [0.1 0.2 0.3] "rgb sigma_s" [1 2 3] "float scale" 2
    "integer nx" 2 "integer ny" 1 "integer nz" 1 "float density" [1 3] "point3 p0" [0 0 0] "point3 p1" [4 1 1]
Identity
MakeNamedMedium "dye" "string type" "rgbgrid" "integer nx" 1 "integer ny" 1 "integer nz" 2 "rgb sigma_s" [0.5 1 1.5 2.5 3 3.5]
WorldBegin
LightSource "point"
AttributeBegin
MediumInterface "smoke" ""
Material "interface"
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]
AttributeEnd
MediumInterface "dye" ""
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]"#;
    let (d, warnings) = load_pbrt("pbrt-grid", text);
    assert!(warnings.is_empty(), "{warnings:?}");
    let m = interior(&d);
    let (a, s) = at(&m, Vec3::new(13.0, 0.5, 0.5));
    assert!(close(a, Rgb::new(0.2, 0.4, 0.6) * 3.0) && close(s, Rgb::new(2.0, 4.0, 6.0) * 3.0), "{a:?} {s:?}");
    // Halfway to zero at the box's face x = 10, and at y = 0 too (a quarter there).
    let (a, _) = at(&m, Vec3::new(10.0, 0.5, 0.5));
    assert!(close(a, Rgb::new(0.2, 0.4, 0.6) * 0.5), "{a:?}");
    let (a, _) = at(&m, Vec3::new(10.0, 0.0, 0.5));
    assert!(close(a, Rgb::new(0.2, 0.4, 0.6) * 0.25), "{a:?}");
    let m = match &d.shapes[1].media {
        MediumBoundary::Interface { inside: Some(m), .. } => m.clone(),
        other => panic!("{other:?}"),
    };
    let (a, s) = at(&m, Vec3::new(0.5, 0.5, 0.75));
    assert!(close(a, Rgb::WHITE) && close(s, Rgb::new(2.5, 3.0, 3.5)), "{a:?} {s:?}");
}

/// pbrt-v4's emission: σ_a·`Le`·`Lescale`, an `rgb` Le being that colour (pbrt divides a
/// light spectrum by its luminance, which for rgb is the colour space's white's).
#[test]
fn pbrt_media_emission() {
    let (d, warnings) = load_pbrt(
        "media-le",
        r#"MakeNamedMedium "glow" "string type" "homogeneous" "rgb Le" [2 1 0.5] "float Lescale" 3
MakeNamedMedium "dark" "string type" "uniformgrid" "float density" [1]
MediumInterface "" "glow"
Camera "perspective"
WorldBegin
LightSource "point"
MediumInterface "dark" "glow"
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]"#,
    );
    assert!(warnings.is_empty(), "{warnings:?}");
    assert!(close(d.camera.medium.as_ref().unwrap().emission, Rgb::new(6.0, 3.0, 1.5)));
    assert_eq!(interior(&d).emission, Rgb::BLACK);
    let e = fail_pbrt(
        "media-lescale",
        r#"MakeNamedMedium "g" "string type" "uniformgrid" "float density" [1 1] "integer nx" 2 "rgb Le" [1 1 1] "float Lescale" [1 2]"#,
    );
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("Lescale"), "{e}");
}

#[test]
fn pbrt_grid_media_errors() {
    let e = fail_pbrt(
        "grid-count",
        "MakeNamedMedium \"g\" \"string type\" \"uniformgrid\"\n  \"integer nx\" 2 \"float density\" [1]",
    );
    assert!(e.to_string().contains("needs 2 values, not 1") && e.to_string().contains(":2"), "{e}");
    let e = fail_pbrt("grid-none", r#"MakeNamedMedium "g" "string type" "uniformgrid""#);
    assert!(e.to_string().contains("needs \"density\""), "{e}");
    let e = fail_pbrt("grid-neg", r#"MakeNamedMedium "g" "string type" "uniformgrid" "float density" [-1]"#);
    assert!(e.to_string().contains("not finite and ≥ 0"), "{e}");
    let e = fail_pbrt("grid-cloud", r#"MakeNamedMedium "c" "string type" "cloud" "float g" 1.5"#);
    assert!(e.to_string().contains("g 1.5"), "{e}");
    let e = fail_pbrt(
        "grid-temp",
        r#"MakeNamedMedium "g" "string type" "uniformgrid" "float density" [1] "float temperature" [900]"#,
    );
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("temperature"), "{e}");
}

/// pbrt-v4's `cloud`: σ_a and σ_s (1 by default) times the procedural density over the box
/// `p0`–`p1`, both in the coordinate system at `MakeNamedMedium`: wholly dense at and below
/// its y = 0, zero outside the box, and the field's value between (`Cloud::density` with the
/// file's parameters); pbrt reads no `scale` for it, so one draws a warning.
#[test]
fn pbrt_cloud_media() {
    let text = r#"Translate 0 2 0
MakeNamedMedium "c" "string type" "cloud" "rgb sigma_a" [0.1 0.2 0.3] "rgb sigma_s" [4 5 6] "float density" 3
    "float wispiness" 0.5 "float frequency" 4 "float g" 0.6 "point3 p0" [0 -1 0] "point3 p1" [1 1 1] "float scale" 2
WorldBegin
LightSource "point"
MediumInterface "c" ""
Material "interface"
Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]"#;
    let (d, warnings) = load_pbrt("pbrt-cloud", text);
    assert!(warnings.len() == 1 && warnings[0].contains("scale"), "{warnings:?}");
    let m = interior(&d);
    assert_eq!(m.phase, Phase::HenyeyGreenstein { g: 0.6 });
    let (sa, ss) = (Rgb::new(0.1, 0.2, 0.3), Rgb::new(4.0, 5.0, 6.0));
    let (a, s) = at(&m, Vec3::new(0.5, 1.5, 0.5));
    assert!(close(a, sa) && close(s, ss), "below the cloud's y = 0: {a:?} {s:?}");
    let (a, s) = at(&m, Vec3::new(0.5, 3.5, 0.5));
    assert!(a.is_black() && s.is_black(), "above the box: {a:?} {s:?}");
    let field = Cloud::new(Mat4::from_translation(Vec3::new(0.0, 2.0, 0.0)), 3.0, 0.5, 4.0).unwrap();
    for i in 0..20 {
        let p = Vec3::new(0.05 * i as f32, 2.3 + 0.03 * i as f32, 0.4);
        let (a, s) = at(&m, p);
        let want = field.density(p);
        assert!(close(a, sa * want) && close(s, ss * want), "{p}: {a:?} {s:?}, density {want}");
    }
}

/// The phase function of the first shape's interior in a volumetric Mitsuba scene whose
/// medium holds `phase`.
fn mitsuba_phase(phase: &str) -> Result<Phase, lightpath_scene::LoadError> {
    let body = format!(
        r#"<integrator type="volpath"/>
<shape type="sphere"><bsdf type="null"/>
    <medium name="interior" type="homogeneous"><float name="sigma_t" value="1"/>{phase}</medium>
</shape>"#
    );
    let l = load_mitsuba_str(&scene(&body), Path::new("."), &[])?;
    Ok(interior(&l.desc.flattened()).phase)
}

/// Mitsuba's `tabphase` (`values` over the scattering cosine from −1 to 1, separated by
/// commas or spaces) and `blendphase` (two nested phase functions in document order, as
/// Mitsuba 3.9.1 takes them whatever their names; `weight` 0.5 by default, clamped to [0, 1]);
/// malformed ones are errors naming the line.
#[test]
fn mitsuba_tabulated_and_blended_phases() {
    let table = mitsuba_phase(r#"<phase type="tabphase"><string name="values" value="1, 2 5"/></phase>"#).unwrap();
    assert_eq!(table, Phase::Tabulated(Arc::new(TabulatedPhase::new(&[1.0, 2.0, 5.0]).unwrap())));
    let blend = mitsuba_phase(
        r#"<phase type="blendphase"><float name="weight" value="1.5"/>
            <phase type="hg" name="b"><float name="g" value="0.4"/></phase><phase type="rayleigh" name="a"/>
        </phase>"#,
    )
    .unwrap();
    let want = BlendPhase { weight: 1.0, first: Phase::HenyeyGreenstein { g: 0.4 }, second: Phase::Rayleigh };
    assert_eq!(blend, Phase::Blend(Arc::new(want)));
    let Phase::Blend(b) =
        mitsuba_phase(r#"<phase type="blendphase"><phase type="isotropic"/><phase type="rayleigh"/></phase>"#).unwrap()
    else {
        panic!()
    };
    assert_eq!(b.weight, 0.5);
    for (phase, needle) in [
        (r#"<phase type="tabphase"><string name="values" value="1, x"/></phase>"#, "\"x\""),
        (r#"<phase type="tabphase"><string name="values" value="1"/></phase>"#, "at least 2"),
        (r#"<phase type="tabphase"/>"#, "values"),
        (r#"<phase type="blendphase"><phase type="isotropic"/></phase>"#, "two nested"),
        (
            r#"<phase type="blendphase"><volume type="constvolume" name="weight"/><phase type="isotropic"/><phase type="isotropic"/></phase>"#,
            "spatially varying",
        ),
    ] {
        let e = mitsuba_phase(phase).unwrap_err();
        assert!(e.to_string().contains(needle) && e.to_string().contains("<string>:5:"), "{phase}: {e}");
    }
}
