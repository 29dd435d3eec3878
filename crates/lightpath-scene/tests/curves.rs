//! Round curves from Mitsuba 3 (`bsplinecurve`, `linearcurve`) and pbrt-v4 (`curve`) files: the
//! segments, radii and ends the loaders make, and their errors. Their images against Mitsuba's
//! are checked by `scripts/scenes_vs_mitsuba.py` (the `surfaces` and `pbrt` sets).

mod common;
use common::*;
use glam::Vec3;
use lightpath::geometry::curve::CurveSegment;
use lightpath::scene::{BsdfDesc, CurvesDesc};
use lightpath_scene::{load_mitsuba_str, ErrorKind, LoadError};
use std::path::Path;

fn load_curves(dir: &Path, body: &str) -> Result<Vec<CurvesDesc>, LoadError> {
    load_mitsuba_str(&scene(body), dir, &[]).map(|s| s.desc.curves)
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

/// A B-spline file of two curves (5 and 4 points) makes 2 + 1 segments, placed by `to_world`
/// with their radii as given, open at the curves' ends and joined within a curve; a linear one
/// makes a segment per pair of points, capped everywhere.
#[test]
fn mitsuba_curve_files() {
    let dir = temp_dir("mitsuba-curves");
    std::fs::write(
        dir.join("s.txt"),
        "0 0 0 0.1\n0 1 0 0.1\n0 2 0 0.2\n0 3 0 0.2\n0 4 0 0.1\n\n1 0 0 0.3\n1 1 0 0.3\n1 2 0 0.3\n1 3 0 0.3\n",
    )
    .unwrap();
    let c = load_curves(
        &dir,
        r#"<shape type="bsplinecurve"><string name="filename" value="s.txt"/>
             <transform name="to_world"><scale value="2"/><translate x="5"/></transform>
             <bsdf type="conductor"/></shape>"#,
    )
    .unwrap();
    assert_eq!(c.len(), 1);
    let c = &c[0];
    assert_eq!(c.segments.len(), 3);
    assert_eq!(c.joined, vec![false, true, false]);
    assert_eq!(
        c.segments.iter().map(|s| s.caps).collect::<Vec<_>>(),
        vec![[false, true], [true, false], [false, false]]
    );
    assert!(matches!(c.material.front, BsdfDesc::Conductor(_)));
    // The first span of points (0, 0..3, 0) scaled by 2 and moved to x = 5: its centre line
    // starts at (p0 + 4p1 + p2)/6 = (5, 2, 0), its radius (r0 + 4r1 + r2)/6 unscaled.
    let s = c.segments[0];
    assert!(close(s.at(0.0).c, Vec3::new(5.0, 2.0, 0.0)) && close(s.at(1.0).c, Vec3::new(5.0, 4.0, 0.0)), "{s:?}");
    assert!((s.at(0.0).r - (0.1 + 0.4 + 0.2) / 6.0).abs() < 1e-6);
    assert_eq!((s.u, c.segments[1].u), ([0.0, 0.5], [0.5, 1.0]));

    std::fs::write(dir.join("w.txt"), "0 0 0 0.1\n1 0 0 0.2\n1 1 0 0.3\n").unwrap();
    let c = load_curves(&dir, r#"<shape type="linearcurve"><string name="filename" value="w.txt"/></shape>"#).unwrap();
    let c = &c[0];
    assert_eq!(c.segments.len(), 2);
    assert_eq!(c.joined, vec![false, true]);
    assert!(c.segments.iter().all(|s| s.caps == [true, true]));
    let s = c.segments[1];
    assert!(close(s.at(0.5).c, Vec3::new(1.0, 0.5, 0.0)) && (s.at(0.5).r - 0.25).abs() < 1e-6);
    assert_eq!(c.material.front, BsdfDesc::Diffuse { reflectance: lightpath::texture::Texture::value(0.5) });
}

/// Bad curve input is refused where it is: too few points (the file's line), a missing file,
/// an emitter on a curve, curves in a shapegroup.
#[test]
fn mitsuba_curve_errors() {
    let dir = temp_dir("mitsuba-curve-errors");
    std::fs::write(dir.join("short.txt"), "0 0 0 0.1\n0 1 0 0.1\n0 2 0 0.1\n").unwrap();
    let e = load_curves(&dir, r#"<shape type="bsplinecurve"><string name="filename" value="short.txt"/></shape>"#)
        .unwrap_err();
    assert!(e.kind == ErrorKind::Parse && e.to_string().contains("short.txt:1"), "{e}");
    let e = load_curves(&dir, r#"<shape type="linearcurve"><string name="filename" value="none.txt"/></shape>"#)
        .unwrap_err();
    assert!(e.kind == ErrorKind::Io && e.to_string().contains("none.txt"), "{e}");
    std::fs::write(dir.join("ok.txt"), "0 0 0 0.1\n0 1 0 0.1\n").unwrap();
    let e = load_curves(
        &dir,
        r#"<shape type="linearcurve"><string name="filename" value="ok.txt"/><emitter type="area"/></shape>"#,
    )
    .unwrap_err();
    assert_eq!(e.kind, ErrorKind::Unsupported, "{e}");
    let e = load_curves(
        &dir,
        r#"<shape type="shapegroup" id="g"><shape type="linearcurve"><string name="filename" value="ok.txt"/></shape></shape>"#,
    )
    .unwrap_err();
    assert_eq!(e.kind, ErrorKind::Invalid, "{e}");
}

const PBRT_HEAD: &str = "Camera \"perspective\"\nWorldBegin\n";

/// pbrt's curves: cubic B-spline and Bézier segments and quadratic ones (elevated to cubics
/// that trace them), widths interpolated along the whole curve and scaled with the transform,
/// open at the curve's ends; flat curves warn once that they render as tubes.
#[test]
fn pbrt_curves() {
    let (d, w) = load_pbrt(
        "pbrt-curves",
        &format!(
            r#"{PBRT_HEAD}Scale 2 2 2
Shape "curve" "string basis" "bezier" "float width0" 0.2 "float width1" 0.1 "string type" "cylinder"
  "point3 P" [0 0 0  1 0 0  2 0 0  3 0 0  4 1 0  5 1 0  6 1 0]
Shape "curve" "string basis" "bspline" "integer degree" 2 "point3 P" [0 0 0  0 1 0  0 2 0  0 3 0]
Shape "curve" "point3 P" [0 0 0  1 2 0  2 0 0] "integer degree" 2 "float width" 0.5
"#
        ),
    );
    assert_eq!(d.curves.len(), 3);
    assert_eq!(w.iter().filter(|w| w.contains("round")).count(), 1, "{w:?}");
    let bezier = &d.curves[0];
    assert_eq!(bezier.segments.len(), 2);
    assert_eq!(bezier.joined, vec![false, true]);
    assert_eq!(bezier.segments[0].caps, [false, true]);
    let (a, b) = (bezier.segments[0], bezier.segments[1]);
    // Radii: half the width, scaled by 2, from 0.2 at u = 0 to 0.1 at u = 1.
    assert!((a.at(0.0).r - 0.2).abs() < 1e-6 && (a.at(1.0).r - 0.15).abs() < 1e-6 && (b.at(1.0).r - 0.1).abs() < 1e-6);
    assert!(close(b.at(1.0).c, Vec3::new(12.0, 2.0, 0.0)) && close(b.at(0.0).c, Vec3::new(6.0, 0.0, 0.0)));
    // The quadratic B-spline's spans run between the midpoints of its control polygon's legs.
    let q = &d.curves[1];
    assert_eq!(q.segments.len(), 2);
    assert!(
        close(q.segments[0].at(0.0).c, Vec3::new(0.0, 1.0, 0.0))
            && close(q.segments[1].at(1.0).c, Vec3::new(0.0, 5.0, 0.0))
    );
    // The quadratic Bézier through its ends, at its midpoint (p0 + 2p1 + p2)/4.
    let s: CurveSegment = d.curves[2].segments[0];
    assert!(close(s.at(0.5).c, Vec3::new(2.0, 2.0, 0.0)), "{:?}", s.at(0.5).c);
    assert!((s.at(0.5).r - 0.5).abs() < 1e-6);
}

#[test]
fn pbrt_curve_errors() {
    let e = fail_pbrt(
        "pbrt-curve-count",
        &format!("{PBRT_HEAD}Shape \"curve\" \"point3 P\" [0 0 0  1 0 0  2 0 0  3 0 0  4 0 0]\n"),
    );
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("scene.pbrt:3"), "{e}");
    let e = fail_pbrt(
        "pbrt-curve-degree",
        &format!("{PBRT_HEAD}Shape \"curve\" \"integer degree\" 4 \"point3 P\" [0 0 0  1 0 0]\n"),
    );
    assert!(e.to_string().contains("degree"), "{e}");
    let e = fail_pbrt(
        "pbrt-curve-light",
        &format!("{PBRT_HEAD}AreaLightSource \"diffuse\"\nShape \"curve\" \"point3 P\" [0 0 0  1 0 0  2 0 0  3 0 0]\n"),
    );
    assert_eq!(e.kind, ErrorKind::Unsupported, "{e}");
}

/// Mitsuba's `hair` BSDF: its defaults (eumelanin 1.3, pheomelanin 0.2, roughness 0.3 each,
/// scale tilt 2°, amber in air), sigma_a scaled by `scale`, and its errors: sigma_a together
/// with a pigment, roughness outside [0, 1], equal indices.
#[test]
fn mitsuba_hair_bsdf() {
    use lightpath::bsdf::{HairAbsorption, HairDesc, HairFibre};
    use lightpath::color::Rgb;
    use lightpath::texture::Texture;
    let dir = temp_dir("mitsuba-hair");
    std::fs::write(dir.join("h.txt"), "0 0 0 0.1\n0 1 0 0.1\n0 2 0 0.1\n0 3 0 0.1\n").unwrap();
    let hair = |bsdf: &str| -> Result<HairDesc, LoadError> {
        let c = load_curves(
            &dir,
            &format!(r#"<shape type="bsplinecurve"><string name="filename" value="h.txt"/>{bsdf}</shape>"#),
        )?;
        match &c[0].material.front {
            BsdfDesc::Hair(h) => Ok(h.clone()),
            other => panic!("{other:?}"),
        }
    };
    let h = hair(r#"<bsdf type="hair"/>"#).unwrap();
    assert_eq!(
        h,
        HairDesc {
            fibre: HairFibre::Tangent,
            absorption: HairAbsorption::Melanin { eumelanin: Texture::value(1.3), pheomelanin: Texture::value(0.2) },
            eta: Texture::value(1.55 / 1.000277),
            beta_m: Texture::value(0.3),
            beta_n: Texture::value(0.3),
            alpha: Texture::value(2.0),
        }
    );
    let h = hair(
        r#"<bsdf type="hair"><rgb name="sigma_a" value="0.2, 0.25, 0.7"/><float name="scale" value="2"/>
           <float name="longitudinal_roughness" value="0.1"/><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>"#,
    )
    .unwrap();
    assert_eq!(h.absorption, HairAbsorption::Coefficient(Texture::Constant(Rgb::new(0.4, 0.5, 1.4))));
    assert_eq!((h.beta_m, h.eta), (Texture::value(0.1), Texture::value(1.5)));
    // Off its B-splines, Mitsuba's fibre runs along its frame's second axis, across ∂p/∂u.
    let on_sphere = load_mitsuba_str(&scene(r#"<shape type="sphere"><bsdf type="hair"/></shape>"#), &dir, &[]).unwrap();
    let material = &on_sphere.desc.shapes[0].material;
    assert!(matches!(&material.front, BsdfDesc::Hair(h) if h.fibre == HairFibre::Bitangent), "{material:?}");
    for (bad, says) in [
        (r#"<rgb name="sigma_a" value="1"/><float name="eumelanin" value="1"/>"#, "not both"),
        (r#"<float name="azimuthal_roughness" value="1.5"/>"#, "[0, 1]"),
        (r#"<float name="int_ior" value="1.2"/><float name="ext_ior" value="1.2"/>"#, "differ"),
        (r#"<float name="eta" value="1.2"/>"#, "eta"),
    ] {
        let e = hair(&format!(r#"<bsdf type="hair">{bad}</bsdf>"#)).unwrap_err();
        assert!(e.to_string().contains(says), "{bad}: {e}");
    }
}
