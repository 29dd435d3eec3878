//! Error kinds, locations and messages.

mod common;
use common::*;
use lightpath_scene::{load_mitsuba_str, load_scene, ErrorKind, LoadError};
use std::path::Path;

fn err(xml: &str) -> LoadError {
    load_mitsuba_str(xml, Path::new("."), &[]).map(|_| ()).unwrap_err()
}

fn line_col(e: &LoadError) -> (u32, u32) {
    let l = e.location.as_ref().expect("location");
    (l.line, l.column)
}

#[test]
fn malformed_xml() {
    let e = err("<scene version=\"3.0.0\">\n  <shape type=\"obj\">\n</scene>");
    assert_eq!(e.kind, ErrorKind::Parse);
    assert_eq!(line_col(&e).0, 3, "{e}");
    assert!(e.to_string().starts_with("<string>:3:"), "{e}");
}

#[test]
fn unknown_plugin_type_lists_supported() {
    let e = err(&scene("<shape type=\"rectangle\">\n    <bsdf type=\"polarizer\"/></shape>"));
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert_eq!(
        e.to_string(),
        "<string>:4:11: unsupported bsdf type \"polarizer\" (supported: diffuse, measured, twosided, conductor, roughconductor, dielectric, roughdielectric, thindielectric, plastic, roughplastic, pplastic, principled, principledthin, hair, blendbsdf, mask, null, normalmap, bumpmap)"
    );
    let e = err(&scene("<shape type=\"hair\"/>"));
    assert!(
        e.to_string()
            .contains("supported: obj, ply, serialized, rectangle, cube, sphere, disk, cylinder, bsplinecurve, linearcurve, shapegroup, instance"),
        "{e}"
    );
    let e = err("<scene version=\"3.0.0\"><integrator type=\"stokes\"/></scene>");
    assert!(
        e.to_string().contains(
            "unsupported integrator type \"stokes\" (supported: path, volpath, volpathmis, direct, ptracer, moment, aov, prb, prb_basic, prb_projective, prbvolpath, direct_projective, depth)"
        ),
        "{e}"
    );
    let e = err("<scene version=\"3.0.0\"><sensor type=\"perspective\"><film type=\"hdrfilm\"><rfilter type=\"bspline\"/></film></sensor></scene>");
    assert!(e.to_string().contains("supported: box, tent, gaussian, mitchell, catmullrom, lanczos"), "{e}");
}

#[test]
fn unsupported_textures() {
    let e = err(&scene(
        "<shape type=\"rectangle\"><bsdf type=\"diffuse\">\n<texture name=\"reflectance\" type=\"volume\"/></bsdf></shape>",
    ));
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert_eq!(line_col(&e).0, 4);
    assert!(
        e.to_string().contains(
            "unsupported texture type \"volume\" (supported: bitmap, checkerboard, mesh_attribute, rawconstant)"
        ),
        "{e}"
    );
    // A constant environment's radiance takes no texture, nor does an area light anything but
    // its radiance.
    let e = err(&scene("<emitter type=\"constant\"><texture name=\"radiance\" type=\"checkerboard\"/></emitter>"));
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert!(e.to_string().contains("takes no texture"), "{e}");
    let e = err(&scene(
        "<shape type=\"rectangle\"><emitter type=\"area\">\n<texture name=\"intensity\" type=\"checkerboard\"/></emitter></shape>",
    ));
    assert_eq!((e.kind, line_col(&e).0), (ErrorKind::Unsupported, 4));
    assert!(e.to_string().contains("for \"intensity\": this parameter takes no texture"), "{e}");
}

#[test]
fn unknown_parameter_and_tag() {
    let e = err(&scene(
        "<shape type=\"rectangle\"><bsdf type=\"diffuse\">\n  <float name=\"roughness\" value=\"0.1\"/></bsdf></shape>",
    ));
    assert_eq!(e.kind, ErrorKind::Invalid);
    assert_eq!(
        e.to_string(),
        "<string>:4:3: unknown parameter \"roughness\" for bsdf \"diffuse\" (accepted: reflectance)"
    );
    let e = err(&scene("<shape type=\"rectangle\">\n<colour name=\"x\" value=\"1\"/></shape>"));
    assert!(e.to_string().starts_with("<string>:4:1: unknown element <colour>"), "{e}");
    let e = err(&scene("<bogus/>"));
    assert!(e.to_string().contains("unknown element <bogus>"), "{e}");
    // wrong type
    let e = err("<scene version=\"3.0.0\"><sensor type=\"perspective\"><film type=\"hdrfilm\"><float name=\"width\" value=\"3\"/></film></sensor></scene>");
    assert!(e.to_string().contains("expected <integer>"), "{e}");
    // given twice
    let e = err(&scene(
        "<shape type=\"sphere\"><float name=\"radius\" value=\"1\"/><float name=\"radius\" value=\"2\"/></shape>",
    ));
    assert!(e.to_string().contains("given twice"), "{e}");
}

#[test]
fn undefined_variable_and_bad_numbers() {
    let e = err(
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"$fov\"/></sensor></scene>",
    );
    assert_eq!(e.kind, ErrorKind::Invalid);
    assert!(e.to_string().starts_with("<string>:2:") && e.to_string().contains("\"$fov\""), "{e}");
    let e = err(
        "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><float name=\"fov\" value=\"4o\"/></sensor></scene>",
    );
    assert!(e.to_string().contains("invalid number \"4o\"") && e.to_string().contains("fov"), "{e}");
    assert_eq!(line_col(&e).0, 2);
    let e = err(&scene(
        "<shape type=\"rectangle\"><transform name=\"to_world\"><translate value=\"1, 2\"/></transform></shape>",
    ));
    assert!(e.to_string().contains("expected 3 number(s), found 2"), "{e}");
    let e = err("<scene version=\"3.0.0\"><sensor type=\"perspective\"><sampler type=\"independent\"><integer name=\"sample_count\" value=\"1.5\"/></sampler></sensor></scene>");
    assert!(e.to_string().contains("invalid integer \"1.5\""), "{e}");
    let e = err(&scene("<shape type=\"rectangle\"><bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1.5, 0, 0\"/></bsdf></shape>"));
    assert!(e.to_string().contains("must be in [0, 1]"), "{e}");
    let e = err(&scene("<shape type=\"rectangle\"><boolean name=\"flip_normals\" value=\"yes\"/></shape>"));
    assert!(e.to_string().contains("invalid boolean \"yes\""), "{e}");
}

#[test]
fn semantic_errors() {
    let e = err("<scene version=\"3.0.0\"><integrator type=\"stokes\"/><sensor type=\"perspective\"/></scene>");
    assert_eq!(e.kind, ErrorKind::Unsupported);
    let e = err("<scene version=\"3.0.0\"><integrator type=\"path\"><integer name=\"max_depth\" value=\"-2\"/></integrator><sensor type=\"perspective\"/></scene>");
    assert!(e.to_string().contains("max_depth"), "{e}");
    let e = err("<scene version=\"3.0.0\"><sensor type=\"perspective\"><film type=\"hdrfilm\"><integer name=\"crop_width\" value=\"1000\"/></film></sensor></scene>");
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("does not fit"), "{e}");
    let e = err("<scene version=\"3.0.0\"><shape type=\"rectangle\"/></scene>");
    assert!(e.to_string().contains("no <sensor>"), "{e}");
    let e = err("<scene version=\"3.0.0\"><sensor type=\"thinlens\"/></scene>");
    assert!(e.to_string().contains("aperture_radius"), "{e}");
    let e = err(&scene("<emitter type=\"area\"/>"));
    assert!(e.to_string().contains("nested in a <shape>"), "{e}");
    let e = err(&scene("<emitter type=\"sunsky\"/>"));
    assert!(e.to_string().contains("supported: area, constant, envmap"), "{e}");
    let e = err(&scene("<bsdf type=\"diffuse\" id=\"a\"/><bsdf type=\"diffuse\" id=\"a\"/>"));
    assert!(e.to_string().contains("duplicate id"), "{e}");
    let e = err("<scene><sensor type=\"perspective\"/></scene>");
    assert!(e.to_string().contains("version"), "{e}");
    let e = err("<scene version=\"3.0.0\"><sensor type=\"perspective\"><transform name=\"to_world\"><scale value=\"2\"/></transform></sensor></scene>");
    assert!(e.to_string().contains("rigid"), "{e}");
}

#[test]
fn io_errors_and_extensions() {
    let e = load_scene(Path::new("/nonexistent/dir/scene.xml"), &[]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(e.to_string().contains("/nonexistent/dir/scene.xml"), "{e}");
    let e = load_scene(Path::new("scene.blend"), &[]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert!(e.to_string().contains("\".blend\"") && e.to_string().contains(".pbrt"), "{e}");
}
