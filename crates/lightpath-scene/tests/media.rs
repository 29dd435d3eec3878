//! Participating media in the Mitsuba and pbrt-v4 loaders: parameters and defaults,
//! references, the camera's medium, which integrators render them, and errors.

mod common;

use common::{fail_pbrt, load_pbrt, scene};
use lightpath::color::Rgb;
use lightpath::medium::{Medium, MediumBoundary, Phase};
use lightpath_scene::{load_mitsuba_str, ErrorKind};
use std::path::Path;

fn close(a: Rgb, b: Rgb) -> bool {
    (a.r - b.r).abs() < 1e-5 && (a.g - b.g).abs() < 1e-5 && (a.b - b.b).abs() < 1e-5
}

fn mitsuba(body: &str) -> (lightpath::scene::SceneDesc, Vec<String>) {
    let l = load_mitsuba_str(&scene(body), Path::new("."), &[]).unwrap_or_else(|e| panic!("{e}"));
    (l.desc, l.warnings)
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
    let MediumBoundary::Interface { inside: Some(inside), outside: Some(outside) } = d.shapes[0].media else {
        panic!("{:?}", d.shapes[0].media)
    };
    assert!(close(inside.sigma_s, Rgb::new(2.0, 2.0, 0.0)) && close(inside.sigma_a, Rgb::new(2.0, 0.0, 1.0)));
    assert_eq!(inside.phase, Phase::HenyeyGreenstein { g: 0.3 });
    // Mitsuba's defaults: albedo 0.75, isotropic.
    assert_eq!(outside, Medium { sigma_s: Rgb::splat(0.375), sigma_a: Rgb::splat(0.125), phase: Phase::default() });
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
        r#"<shape type="sphere">
<medium name="interior" type="heterogeneous"/></shape>"#,
        ErrorKind::Unsupported,
        "heterogeneous",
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
    let air = Medium { sigma_a: Rgb::splat(0.5), sigma_s: Rgb::splat(0.5), phase: Phase::default() };
    assert!(d.integrator.volumetric && warnings.is_empty(), "{warnings:?}");
    assert_eq!(d.camera.medium, Some(air));
    let MediumBoundary::Interface { inside: Some(smoke), outside: Some(outside) } = d.shapes[0].media else {
        panic!("{:?}", d.shapes[0].media)
    };
    assert!(close(smoke.sigma_a, Rgb::new(0.2, 0.4, 0.6)) && close(smoke.sigma_s, Rgb::new(2.0, 4.0, 6.0)));
    assert_eq!((smoke.phase, outside), (Phase::HenyeyGreenstein { g: -0.4 }, air));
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
    assert_eq!(e.kind, ErrorKind::Unsupported, "{e}");
    let e = fail_pbrt("media-preset", r#"MakeNamedMedium "m" "string type" "homogeneous" "string preset" "Wholemilk""#);
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("Wholemilk"), "{e}");
    let e = fail_pbrt("media-g", r#"MakeNamedMedium "m" "string type" "homogeneous" "float g" 1"#);
    assert!(e.to_string().contains("g 1"), "{e}");
}
