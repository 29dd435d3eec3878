//! The pbrt-v4 loader's materials, textures and spectra on small hand-written files: the BSDF
//! descriptions and textures it builds, spectra converted to linear sRGB (checked against values
//! computed here independently: Planck's law with the analytic CIE fits, the sRGB matrix of
//! IEC 61966-2-1, published glass indices), texture lookups checked against pbrt's lookup rules
//! written out in the test, and errors and warnings with file:line:column.

mod common;

use common::temp_dir;
use lightpath::bsdf::conductor_presets::conductor_preset;
use lightpath::bsdf::fresnel::fresnel_conductor;
use lightpath::bsdf::microfacet::Masking;
use lightpath::bsdf::{CoatedBase, CoatedDesc};
use lightpath::color::Rgb;
use lightpath::math::{Vec2, Vec3};
use lightpath::medium::{MediumBoundary, Phase};
use lightpath::scene::{BsdfDesc, LightDesc, MaterialDesc, SceneDesc};
use lightpath::texture::{FilterType, Texture, TextureContext, WrapMode};
use lightpath_scene::{load_scene, ErrorKind, LoadError};
use std::path::{Path, PathBuf};

const TRIANGLE: &str =
    r#"Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2] "point2 uv" [0 0 1 0 0 1]"#;

fn write(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("scene.pbrt");
    std::fs::write(&path, text).unwrap();
    path
}

/// Loads `WorldBegin`, `body` and a triangle (which gets the current material) from a fresh
/// folder prepared by `files`; the warnings, but for the one about the scene having no light.
fn load_in(tag: &str, body: &str, files: impl FnOnce(&Path)) -> (SceneDesc, Vec<String>) {
    let dir = temp_dir(tag);
    files(&dir);
    let path = write(&dir, &format!("WorldBegin\n{body}\n{TRIANGLE}\n"));
    let loaded = load_scene(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    (loaded.desc, loaded.warnings.into_iter().filter(|w| !w.contains("no lights")).collect())
}

fn load(tag: &str, body: &str) -> (SceneDesc, Vec<String>) {
    load_in(tag, body, |_| {})
}

/// The BSDF the triangle after `body` gets.
fn material(tag: &str, body: &str) -> (BsdfDesc, Vec<String>) {
    let (d, w) = load(tag, body);
    (d.shapes.last().unwrap().material.front.clone(), w)
}

fn fail_in(tag: &str, body: &str, files: impl FnOnce(&Path)) -> LoadError {
    let dir = temp_dir(tag);
    files(&dir);
    load_scene(&write(&dir, &format!("WorldBegin\n{body}\n{TRIANGLE}\n")), &[]).unwrap_err()
}

fn fail(tag: &str, body: &str) -> LoadError {
    fail_in(tag, body, |_| {})
}

fn close(a: Rgb, b: Rgb, tol: f32) -> bool {
    (0..3).all(|c| (a[c] - b[c]).abs() <= tol * b[c].abs().max(1.0))
}

/// XYZ → linear sRGB with the rounded matrix of IEC 61966-2-1 (independent of the loader's).
fn srgb(xyz: [f64; 3]) -> Rgb {
    let m = [[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415], [0.0557, -0.2040, 1.0570]];
    let c = m.map(|r| r[0] * xyz[0] + r[1] * xyz[1] + r[2] * xyz[2]);
    Rgb::new(c[0] as f32, c[1] as f32, c[2] as f32)
}

/// The CIE 1931 colour matching functions by Wyman, Sloan and Shirley's multi-lobe fit (JCGT
/// 2(2), 2013, eq. 2–4).
fn cie_fit(w: f64) -> [f64; 3] {
    let g = |mu: f64, s1: f64, s2: f64| {
        let s = if w < mu { s1 } else { s2 };
        (-0.5 * ((w - mu) / s).powi(2)).exp()
    };
    [
        1.056 * g(599.8, 37.9, 31.0) + 0.362 * g(442.0, 16.0, 26.7) - 0.065 * g(501.1, 20.4, 26.2),
        0.821 * g(568.8, 46.9, 40.5) + 0.286 * g(530.9, 16.3, 31.1),
        1.217 * g(437.0, 11.8, 36.0) + 0.681 * g(459.0, 26.0, 13.8),
    ]
}

/// The linear sRGB of a black body at luminance 1: Planck's law times the fitted matching
/// functions, summed every nanometre from 360 to 830 nm.
fn blackbody_rgb(t: f64) -> Rgb {
    let (h, c, k) = (6.62607015e-34, 2.99792458e8, 1.380649e-23);
    let mut xyz = [0.0; 3];
    for w in 360..=830 {
        let l = w as f64 * 1e-9;
        let b = 2.0 * h * c * c / (l.powi(5) * ((h * c / (l * k * t)).exp() - 1.0));
        let f = cie_fit(w as f64);
        for i in 0..3 {
            xyz[i] += b * f[i];
        }
    }
    srgb(xyz.map(|v| v / xyz[1]))
}

#[test]
fn light_spectra_are_chromaticities_at_unit_luminance() {
    let dir = temp_dir("light-spd");
    std::fs::write(dir.join("flat.spd"), "# equal energy\n300 5\n  900 5\n").unwrap();
    let path = write(
        &dir,
        &format!(
            r#"WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "blackbody L" [6500] "float scale" 2
  {TRIANGLE}
AttributeEnd
LightSource "point" "spectrum I" "stdillum-D65" "float scale" 3
LightSource "infinite" "spectrum L" [300 5 900 5]
LightSource "distant" "spectrum L" "flat.spd" "blackbody L" [2700]
LightSource "point" "rgb I" [0.5 0.25 2]
"#
        ),
    );
    let loaded = load_scene(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
    let d = loaded.desc;
    // pbrt divides a light's spectrum by its luminance: a blackbody keeps only its colour.
    let Some(Texture::Constant(l)) = d.shapes[0].emission.clone() else { panic!("{:?}", d.shapes[0].emission) };
    let expect = blackbody_rgb(6500.0) * 2.0;
    assert!(close(l, expect, 0.01), "6500 K: {l:?} vs {expect:?}");
    assert!((l.luminance() - 2.0).abs() < 0.01, "luminance {}", l.luminance());
    // D65 at luminance 1 is the sRGB white point.
    let LightDesc::Point { intensity, .. } = d.lights[0] else { panic!() };
    assert!(close(intensity, Rgb::splat(3.0), 2e-3), "{intensity:?}");
    // The equal-energy spectrum has X = Y = Z.
    let LightDesc::Constant { radiance } = d.lights[1] else { panic!() };
    assert!(close(radiance, srgb([1.0, 1.0, 1.0]), 2e-3), "{radiance:?}");
    // The same spectrum from a file; the first of two "L" parameters is read and the second
    // reported unused.
    let LightDesc::Directional { irradiance, .. } = d.lights[2] else { panic!() };
    assert!(close(irradiance, radiance, 1e-4), "{irradiance:?}");
    assert!(
        loaded.warnings.iter().any(|w| w.contains("scene.pbrt:8:") && w.contains("blackbody L")),
        "{:?}",
        loaded.warnings
    );
    // rgb lights keep their rgb (pbrt normalises by the colour space's illuminant only).
    let LightDesc::Point { intensity, .. } = d.lights[3] else { panic!() };
    assert_eq!(intensity, Rgb::new(0.5, 0.25, 2.0));
}

#[test]
fn reflectance_and_index_spectra() {
    let (b, w) = material("refl", r#"Material "diffuse" "spectrum reflectance" [300 0.5 800 0.5]"#);
    let BsdfDesc::Diffuse { reflectance: Texture::Constant(c) } = b else { panic!("{b:?}") };
    // A flat reflectance is grey under the D65 white point.
    assert!(close(c, Rgb::splat(0.5), 2e-3) && w.is_empty(), "{c:?} {w:?}");
    // A saturated spectrum beyond the sRGB gamut is clamped, with a warning.
    let (b, w) = material("gamut", r#"Material "diffuse" "spectrum reflectance" [500 0 510 1 520 0]"#);
    let BsdfDesc::Diffuse { reflectance: Texture::Constant(c) } = b else { panic!("{b:?}") };
    assert!(c.r == 0.0 && w.iter().any(|w| w.contains("scene.pbrt:2:") && w.contains("clamping")), "{c:?} {w:?}");
    // pbrt's named metals are Mitsuba's conductor table; copper is the default.
    let (b, _) = material("gold", r#"Material "conductor" "spectrum eta" "metal-Au-eta" "spectrum k" "metal-Au-k""#);
    let BsdfDesc::Conductor(g) = b else { panic!("{b:?}") };
    let (eta, k) = conductor_preset("Au").unwrap();
    assert_eq!((g.eta, g.k), (Texture::Constant(Rgb::from(eta)), Texture::Constant(Rgb::from(k))));
    let (b, _) = material("copper", r#"Material "conductor""#);
    let BsdfDesc::Conductor(c) = b else { panic!("{b:?}") };
    assert_eq!(c.eta, Texture::Constant(Rgb::from(conductor_preset("Cu").unwrap().0)));
    // A named glass disperses: its nominal index is the one at 550 nm (BK7: 1.51852 by the
    // Sellmeier formula), and by wavelength it follows the catalogue (BK7's n_F at 486.13 nm
    // is 1.52238, n_C at 656.27 nm 1.51432). A flat spectrum is simply its value.
    let (b, w) = material("bk7", r#"Material "dielectric" "spectrum eta" "glass-BK7""#);
    let BsdfDesc::Dielectric(g) = b else { panic!("{b:?}") };
    assert!((g.int_ior - 1.51852).abs() < 1e-4 && w.is_empty(), "{} {w:?}", g.int_ior);
    let d = g.dispersion.expect("BK7 disperses");
    assert!((d.eta(486.13) - 1.52238).abs() < 1e-4 && (d.eta(656.27) - 1.51432).abs() < 1e-4);
    let (b, w) = material("thin-bk7", r#"Material "thindielectric" "spectrum eta" "glass-BK7""#);
    let BsdfDesc::ThinDielectric(g) = b else { panic!("{b:?}") };
    assert!(g.dispersion.is_some() && w.is_empty(), "{w:?}");
    // An inline spectrum is the index at its own wavelengths; on a rough dielectric too.
    let (b, _) = material(
        "inline-eta",
        r#"Material "dielectric" "spectrum eta" [400 1.6 550 1.5 700 1.45] "float roughness" 0.01"#,
    );
    let BsdfDesc::RoughDielectric(g) = b else { panic!("{b:?}") };
    let d = g.dispersion.expect("varies");
    assert_eq!((g.int_ior, d.eta(400.0), d.eta(475.0), d.eta(800.0)), (1.5, 1.6, 1.55, 1.45));
    // The coated materials' interfaces disperse too.
    let (b, w) = material("coated-bk7", r#"Material "coateddiffuse" "spectrum eta" "glass-BK7""#);
    let BsdfDesc::Coated(c) = b else { panic!("{b:?}") };
    assert!((c.eta - 1.51852).abs() < 1e-4 && c.dispersion.is_some() && w.is_empty(), "{w:?}");
    // An rgb index does not disperse: its luminance, with a warning.
    let (b, w) = material("rgb-eta", r#"Material "dielectric" "rgb eta" [1.5 1.6 1.7]"#);
    let BsdfDesc::Dielectric(g) = b else { panic!("{b:?}") };
    assert!(g.dispersion.is_none() && w.iter().any(|w| w.contains("does not disperse")), "{w:?}");
    let (b, w) =
        material("flat-eta", r#"Material "dielectric" "spectrum eta" [400 1.33 700 1.33] "float roughness" 0.01"#);
    let BsdfDesc::RoughDielectric(g) = b else { panic!("{b:?}") };
    assert!((g.int_ior - 1.33).abs() < 1e-6 && g.dispersion.is_none() && w.is_empty(), "{w:?}");
    assert_eq!(g.alpha_u, Texture::value(0.1), "remaproughness: α = √0.01");
    assert_eq!(g.masking, Masking::HeightCorrelated, "pbrt's masking");
}

#[test]
fn spectrum_errors_name_their_location() {
    let e = fail("decreasing", r#"Material "diffuse" "spectrum reflectance" [400 0.5 300 0.2]"#);
    assert!(
        e.kind == ErrorKind::Invalid
            && e.to_string().contains("scene.pbrt:2:20")
            && e.to_string().contains("increasing"),
        "{e}"
    );
    let e = fail("odd", r#"Material "diffuse" "spectrum reflectance" [400 0.5 500]"#);
    assert!(e.to_string().contains("scene.pbrt:2:20") && e.to_string().contains("pairs"), "{e}");
    let e = fail("bb2", r#"AreaLightSource "diffuse" "blackbody L" [6500 1]"#);
    assert!(e.to_string().contains("scene.pbrt:2:27") && e.to_string().contains("temperature"), "{e}");
    let e = fail("nofile", r#"Material "diffuse" "spectrum reflectance" "nosuch.spd""#);
    assert!(
        e.kind == ErrorKind::Io && e.to_string().contains("nosuch.spd") && e.to_string().contains("scene.pbrt:2:20"),
        "{e}"
    );
    let e = fail_in("badspd", r#"Material "diffuse" "spectrum reflectance" "r.spd""#, |d| {
        std::fs::write(d.join("r.spd"), "400 0.5\n500  x\n").unwrap()
    });
    assert!(e.kind == ErrorKind::Parse && e.to_string().contains("r.spd:2:6"), "{e}");
    let e = fail("metal-light", r#"AreaLightSource "diffuse" "spectrum L" "metal-Au-eta""#);
    assert!(e.to_string().contains("scene.pbrt:2:27") && e.to_string().contains("index of refraction"), "{e}");
    let e = fail("brass", r#"Material "conductor" "spectrum eta" "metal-CuZn-eta""#);
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("CuZn"), "{e}");
    let e = fail("bright", r#"Material "diffuse" "rgb reflectance" [1.2 0 0]"#);
    assert!(e.to_string().contains("scene.pbrt:2:20") && e.to_string().contains("exceed 1"), "{e}");
    let e = fail("uncovered", r#"Material "dielectric" "spectrum eta" [600 1.5 700 1.6]"#);
    assert!(e.to_string().contains("550 nm"), "{e}");
}

#[test]
fn coateddiffuse_and_diffusetransmission_parameters() {
    let (b, w) = material(
        "coated",
        r#"Material "coateddiffuse" "rgb reflectance" [0.2 0.3 0.4] "float uroughness" 0.04 "float vroughness" 0.09
           "float thickness" 0.2 "rgb albedo" [0.5 0.6 0.7] "float g" 0.3 "integer maxdepth" 20 "integer nsamples" 4 "float eta" 1.4"#,
    );
    assert!(w.is_empty(), "{w:?}");
    assert_eq!(
        b,
        BsdfDesc::Coated(CoatedDesc {
            base: CoatedBase::Diffuse { reflectance: Texture::Constant(Rgb::new(0.2, 0.3, 0.4)) },
            alpha_u: Texture::value(0.2),
            alpha_v: Texture::value(0.3),
            thickness: Texture::value(0.2),
            eta: 1.4,
            dispersion: None,
            albedo: Texture::Constant(Rgb::new(0.5, 0.6, 0.7)),
            g: Texture::value(0.3),
            max_depth: 20,
            samples: 4,
        })
    );
    // pbrt's defaults.
    let (b, _) = material("coated-defaults", r#"Material "coateddiffuse""#);
    assert_eq!(
        b,
        BsdfDesc::Coated(CoatedDesc {
            base: CoatedBase::Diffuse { reflectance: Texture::value(0.5) },
            alpha_u: Texture::value(0.0),
            alpha_v: Texture::value(0.0),
            thickness: Texture::value(0.01),
            eta: 1.5,
            dispersion: None,
            albedo: Texture::value(0.0),
            g: Texture::value(0.0),
            max_depth: 10,
            samples: 1,
        })
    );
    let e = fail("coated-depth", r#"Material "coateddiffuse" "integer maxdepth" 0"#);
    assert!(e.to_string().contains("scene.pbrt:2:26") && e.to_string().contains("maxdepth"), "{e}");
    let (b, _) =
        material("difftrans", r#"Material "diffusetransmission" "rgb reflectance" [0.1 0.2 0.3] "float scale" 2"#);
    assert_eq!(
        b,
        BsdfDesc::DiffuseTransmission {
            reflectance: Texture::Constant(Rgb::new(0.2, 0.4, 0.6)),
            transmittance: Texture::value(0.5),
        }
    );
}

/// pbrt-v4's `coatedconductor`: the coat's parameters named `interface.*`, the metal's
/// `conductor.*` (or `reflectance`), the medium's as for `coateddiffuse`; pbrt's defaults
/// (a smooth coat of index 1.5 over smooth copper); the reflectance form; both forms at once
/// is an error naming the line.
#[test]
fn coatedconductor_parameters() {
    let (b, w) = material(
        "coated-metal",
        r#"Material "coatedconductor" "float interface.uroughness" 0.04 "float interface.vroughness" 0.09
           "float interface.eta" 1.4 "rgb conductor.eta" [0.2 0.9 1.1] "rgb conductor.k" [3.9 2.4 2.1]
           "float conductor.roughness" 0.16 "float thickness" 0.2 "rgb albedo" [0.5 0.6 0.7] "float g" 0.3
           "integer maxdepth" 20 "integer nsamples" 4"#,
    );
    assert!(w.is_empty(), "{w:?}");
    assert_eq!(
        b,
        BsdfDesc::Coated(CoatedDesc {
            base: CoatedBase::Conductor {
                eta: Texture::Constant(Rgb::new(0.2, 0.9, 1.1)),
                k: Texture::Constant(Rgb::new(3.9, 2.4, 2.1)),
                alpha_u: Texture::value(0.4),
                alpha_v: Texture::value(0.4),
            },
            alpha_u: Texture::value(0.2),
            alpha_v: Texture::value(0.3),
            thickness: Texture::value(0.2),
            eta: 1.4,
            dispersion: None,
            albedo: Texture::Constant(Rgb::new(0.5, 0.6, 0.7)),
            g: Texture::value(0.3),
            max_depth: 20,
            samples: 4,
        })
    );
    let (b, w) = material("coated-metal-defaults", r#"Material "coatedconductor""#);
    assert!(w.is_empty(), "{w:?}");
    let (cu_eta, cu_k) = conductor_preset("Cu").unwrap();
    assert_eq!(
        b,
        BsdfDesc::Coated(CoatedDesc {
            base: CoatedBase::Conductor {
                eta: Texture::Constant(Rgb::from(cu_eta)),
                k: Texture::Constant(Rgb::from(cu_k)),
                alpha_u: Texture::value(0.0),
                alpha_v: Texture::value(0.0),
            },
            alpha_u: Texture::value(0.0),
            alpha_v: Texture::value(0.0),
            thickness: Texture::value(0.01),
            eta: 1.5,
            dispersion: None,
            albedo: Texture::value(0.0),
            g: Texture::value(0.0),
            max_depth: 10,
            samples: 1,
        })
    );
    // The un-prefixed names are the coateddiffuse ones: unused here, and reported.
    let (_, w) = material("coated-metal-plain", r#"Material "coatedconductor" "float roughness" 0.3"#);
    assert!(w.iter().any(|w| w.contains("float roughness")), "{w:?}");
    let (b, _) = material("coated-metal-refl", r#"Material "coatedconductor" "rgb reflectance" [0.9 0.5 0.1]"#);
    let BsdfDesc::Coated(CoatedDesc {
        base: CoatedBase::Conductor { eta: Texture::Constant(eta), k: Texture::Constant(k), .. },
        ..
    }) = b
    else {
        panic!("{b:?}")
    };
    assert!(close(fresnel_conductor(1.0, eta, k), Rgb::new(0.9, 0.5, 0.1), 1e-4), "{eta:?} {k:?}");
    let e = fail(
        "coated-metal-both",
        r#"Material "coatedconductor" "rgb reflectance" [0.9 0.5 0.1] "rgb conductor.k" [1 1 1]"#,
    );
    assert!(e.to_string().contains("scene.pbrt:2:10") && e.to_string().contains("conductor.k"), "{e}");
}

#[test]
fn conductor_reflectance_is_the_normal_incidence_fresnel() {
    let (b, _) = material("cond-refl", r#"Material "conductor" "rgb reflectance" [0.9 0.5 0.1] "float roughness" 0.3"#);
    let BsdfDesc::RoughConductor(c) = b else { panic!("{b:?}") };
    assert_eq!(c.masking, Masking::HeightCorrelated, "pbrt's masking");
    let (Texture::Constant(eta), Texture::Constant(k)) = (&c.eta, &c.k) else { panic!("{c:?}") };
    let f = fresnel_conductor(1.0, *eta, *k);
    assert!(close(f, Rgb::new(0.9, 0.5, 0.1), 1e-4), "F(0°) = {f:?}");
    assert_eq!(c.alpha_u, Texture::value(0.3f32.sqrt()));
    let e = fail("cond-both", r#"Material "conductor" "rgb reflectance" [0.9 0.5 0.1] "rgb eta" [1 1 1]"#);
    assert!(e.to_string().contains("scene.pbrt:2:10") && e.to_string().contains("not both"), "{e}");
}

#[test]
fn mix_interface_and_unsupported_materials() {
    let (b, w) = material(
        "mix",
        r#"MakeNamedMaterial "red" "string type" "diffuse" "rgb reflectance" [0.8 0.1 0.1]
MakeNamedMaterial "metal" "string type" "conductor" "float roughness" 0.1
Material "mix" "string materials" ["red" "metal"] "float amount" 0.3"#,
    );
    let BsdfDesc::Blend { weight, bsdfs } = &b else { panic!("{b:?}") };
    assert_eq!(*weight, Texture::value(0.3));
    assert_eq!(
        bsdfs[0],
        MaterialDesc::two_sided(BsdfDesc::Diffuse { reflectance: Texture::Constant(Rgb::new(0.8, 0.1, 0.1)) })
    );
    assert!(matches!(bsdfs[1].front, BsdfDesc::RoughConductor(_)) && bsdfs[1].back.is_some() && w.is_empty());
    let e = fail("mix-missing", r#"Material "mix" "string materials" ["a" "b"]"#);
    assert!(e.to_string().contains("scene.pbrt:2:16") && e.to_string().contains("\"a\""), "{e}");
    let (b, w) = material("interface", r#"Material "interface""#);
    assert!(matches!(&b, BsdfDesc::Mask { opacity, .. } if *opacity == Texture::value(0.0)), "{b:?}");
    // A boundary between media, which lightpath renders: nothing to warn about.
    assert!(w.is_empty(), "{w:?}");
    // pbrt-v3's `fourier` is not a pbrt-v4 material.
    let e = fail("fourier", r#"Material "fourier""#);
    assert!(
        e.kind == ErrorKind::Unsupported
            && e.to_string().contains("scene.pbrt:2:10")
            && e.to_string().contains("coateddiffuse"),
        "{e}"
    );
    let e = fail("measured", r#"Material "measured""#);
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("needs \"string filename\""), "{e}");
}

#[test]
fn unused_parameters_are_reported_where_they_are() {
    let (_, w) = material("unused", "Material \"coateddiffuse\" \"float bogus\" 1\nTexture \"t\" \"float\" \"constant\" \"float value\" 0.5 \"float frob\" 2");
    assert!(w.iter().any(|w| w.contains("scene.pbrt:2:26") && w.contains("bogus")), "{w:?}");
    assert!(w.iter().any(|w| w.contains("scene.pbrt:3:50") && w.contains("frob")), "{w:?}");
    // Both "uroughness" and "vroughness" given: "roughness" is not read (pbrt's rule).
    let (_, w) = material(
        "unused-rough",
        r#"Material "conductor" "float uroughness" 0.1 "float vroughness" 0.2 "float roughness" 0.3"#,
    );
    assert!(w.iter().any(|w| w.contains("float roughness")), "{w:?}");
}

/// A 2×3 PFM (little-endian) whose texel (x, y), y from the top, holds (x + 10y, 100 + x, 7),
/// written bottom row first as the format wants.
fn write_pfm(dir: &Path, name: &str) {
    let (w, h) = (2usize, 3usize);
    let mut bytes = format!("PF\n{w} {h}\n-1.0\n").into_bytes();
    for y in (0..h).rev() {
        for x in 0..w {
            for v in [(x + 10 * y) as f32, (100 + x) as f32, 7.0] {
                bytes.extend(v.to_le_bytes());
            }
        }
    }
    std::fs::write(dir.join(name), bytes).unwrap();
}

/// One triangle per named material, in order (the last gets the triangle `load_in` adds).
fn one_shape_each(names: &[&str]) -> String {
    let shape = r#"Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0]"#;
    let lines: Vec<String> = names.iter().map(|n| format!("NamedMaterial \"{n}\"")).collect();
    lines.join(&format!("\n{shape}\n"))
}

fn eval_at(t: &Texture, u: f32, v: f32) -> Rgb {
    t.eval(&TextureContext::at_uv(Vec2::new(u, v)))
}

/// pbrt's point lookup of the PFM above at (u, v) with its uv mapping and wrap mode, written
/// out from pbrt-v4's rules: (s, t) = (su·u + du, sv·v + dv), texel ⌊s·w⌋, ⌊(1 − t)·h⌋ from the
/// top; `None` where wrap "black" is outside.
fn pbrt_point(u: f32, v: f32, m: [f32; 4], wrap: WrapMode) -> Option<Rgb> {
    let (s, t) = (m[0] * u + m[2], m[1] * v + m[3]);
    let (x, y) = ((s * 2.0).floor() as i64, ((1.0 - t) * 3.0).floor() as i64);
    let fix = |i: i64, n: i64| match wrap {
        WrapMode::Repeat => Some(i.rem_euclid(n)),
        WrapMode::Clamp => Some(i.clamp(0, n - 1)),
        WrapMode::Black => (0..n).contains(&i).then_some(i),
        WrapMode::Mirror => unreachable!(),
    };
    let (x, y) = (fix(x, 2)?, fix(y, 3)?);
    Some(Rgb::new((x + 10 * y) as f32, (100 + x) as f32, 7.0))
}

#[test]
fn imagemaps_follow_pbrts_lookup_rules() {
    for (wrap, name) in [(WrapMode::Repeat, "repeat"), (WrapMode::Clamp, "clamp"), (WrapMode::Black, "black")] {
        let map = [2.0f32, 1.5, 0.25, 0.1];
        let (b, w) = load_in(
            "imagemap",
            &format!(
                r#"Texture "img" "spectrum" "imagemap" "string filename" "t.pfm" "string filter" "point" "string wrap" "{name}"
  "float uscale" {} "float vscale" {} "float udelta" {} "float vdelta" {}
Material "conductor" "texture eta" "img""#,
                map[0], map[1], map[2], map[3]
            ),
            |d| write_pfm(d, "t.pfm"),
        );
        assert!(w.iter().all(|w| !w.contains("unused")), "{w:?}");
        // As a conductor's η the texture is used as it is (a reflectance would be clamped).
        let BsdfDesc::Conductor(c) = &b.shapes[0].material.front else { panic!() };
        let reflectance = &c.eta;
        let Texture::Bitmap(bm) = reflectance else { panic!("{reflectance:?}") };
        assert_eq!((bm.filter(), bm.wrap()), (FilterType::Nearest, wrap));
        // A grid of pbrt (u, v) points off the texel boundaries; lightpath stores v flipped.
        for i in 0..17 {
            for j in 0..17 {
                let (u, v) = (-0.31 + 0.097 * i as f32, -0.23 + 0.093 * j as f32);
                let expect = pbrt_point(u, v, map, wrap).unwrap_or(Rgb::BLACK);
                assert_eq!(eval_at(reflectance, u, 1.0 - v), expect, "{name} at pbrt ({u}, {v})");
            }
        }
    }
}

#[test]
fn imagemap_encodings_scale_invert_and_float_channels() {
    let (d, w) = load_in(
        "encodings",
        &format!(
            r#"Texture "png" "spectrum" "imagemap" "string filename" "t.png" "string filter" "point"
Texture "tga" "spectrum" "imagemap" "string filename" "t.tga" "string filter" "point"
Texture "gamma" "spectrum" "imagemap" "string filename" "t.png" "string filter" "point" "string encoding" "gamma 2.2"
Texture "inv" "spectrum" "imagemap" "string filename" "t.tga" "string filter" "point" "float scale" 2 "bool invert" true
Texture "avg" "float" "imagemap" "string filename" "t.tga"
Texture "first" "float" "imagemap" "string filename" "t.tga" "string filter" "point"
Texture "ewa" "spectrum" "imagemap" "string filename" "t.tga" "string filter" "ewa" "float maxanisotropy" 16
MakeNamedMaterial "a" "string type" "diffuse" "texture reflectance" "png"
MakeNamedMaterial "b" "string type" "diffuse" "texture reflectance" "tga"
MakeNamedMaterial "c" "string type" "diffuse" "texture reflectance" "gamma"
MakeNamedMaterial "d" "string type" "diffuse" "texture reflectance" "inv"
MakeNamedMaterial "e" "string type" "conductor" "texture roughness" "avg" "bool remaproughness" false
MakeNamedMaterial "f" "string type" "conductor" "texture roughness" "first" "bool remaproughness" false
MakeNamedMaterial "g" "string type" "diffuse" "texture reflectance" "ewa"
{}"#,
            one_shape_each(&["a", "b", "c", "d", "e", "f", "g"])
        ),
        |d| {
            // One texel (128, 64, 32).
            let px = [128u8, 64, 32];
            image::save_buffer(d.join("t.png"), &px, 1, 1, image::ExtendedColorType::Rgb8).unwrap();
            image::save_buffer(d.join("t.tga"), &px, 1, 1, image::ExtendedColorType::Rgb8).unwrap();
        },
    );
    let texel = |i: usize| -> Texture {
        match &d.shapes[i].material.front {
            BsdfDesc::Diffuse { reflectance } => reflectance.clone(),
            BsdfDesc::RoughConductor(c) => c.alpha_u.clone(),
            other => panic!("{other:?}"),
        }
    };
    let at = |i: usize| eval_at(&texel(i), 0.5, 0.5);
    let (r, g, b) = (128.0f32 / 255.0, 64.0f32 / 255.0, 32.0f32 / 255.0);
    let srgb_decode = |v: f32| if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) };
    // PNG defaults to sRGB, everything else to linear (pbrt's rule).
    assert!(close(at(0), Rgb::new(srgb_decode(r), srgb_decode(g), srgb_decode(b)), 1e-5), "{:?}", at(0));
    assert!(close(at(1), Rgb::new(r, g, b), 1e-6), "{:?}", at(1));
    assert!(close(at(2), Rgb::new(r.powf(2.2), g.powf(2.2), b.powf(2.2)), 1e-5), "{:?}", at(2));
    // invert: max(0, 1 − scale·v).
    assert!(close(at(3), Rgb::new(0.0, 1.0 - 2.0 * g, 1.0 - 2.0 * b), 1e-5), "{:?}", at(3));
    // Float textures: the channel average for bilinear lookups, the first channel for point ones.
    assert!((texel(4).eval_f32(&TextureContext::default()) - (r + g + b) / 3.0).abs() < 1e-6);
    assert!((texel(5).eval_f32(&TextureContext::default()) - r).abs() < 1e-6);
    assert!(w.iter().any(|w| w.contains("scene.pbrt:8:26") && w.contains("ewa")), "{w:?}");
    assert!(w.iter().all(|w| !w.contains("maxanisotropy")), "{w:?}");
}

#[test]
fn checkerboards_scale_and_mix_textures() {
    let (d, w) = load(
        "procedural",
        &format!(
            r#"Texture "check" "spectrum" "checkerboard" "rgb tex1" [1 0 0] "rgb tex2" [0 0 1] "float uscale" 4 "float vscale" 3 "float vdelta" 0.1
Texture "fcheck" "float" "checkerboard" "float tex1" 0.2 "float tex2" 0.7 "float uscale" 4 "float vscale" 3 "float vdelta" 0.1
Texture "scaled" "spectrum" "scale" "texture tex" "check" "texture scale" "fcheck"
Texture "mixed" "spectrum" "mix" "rgb tex1" [0 1 0] "texture tex2" "check" "texture amount" "fcheck"
Texture "const" "spectrum" "scale" "rgb tex" [0.2 0.4 0.6] "float scale" 0.5
MakeNamedMaterial "a" "string type" "diffuse" "texture reflectance" "check"
MakeNamedMaterial "b" "string type" "diffuse" "texture reflectance" "scaled"
MakeNamedMaterial "c" "string type" "diffuse" "texture reflectance" "mixed"
MakeNamedMaterial "d" "string type" "coateddiffuse" "texture reflectance" "const" "texture g" "fcheck"
{}"#,
            one_shape_each(&["a", "b", "c", "d"])
        ),
    );
    assert!(w.is_empty(), "{w:?}");
    let refl = |i: usize| match &d.shapes[i].material.front {
        BsdfDesc::Diffuse { reflectance } => reflectance.clone(),
        BsdfDesc::Coated(CoatedDesc { base: CoatedBase::Diffuse { reflectance }, .. }) => reflectance.clone(),
        other => panic!("{other:?}"),
    };
    let BsdfDesc::Coated(coat) = &d.shapes[3].material.front else { panic!() };
    // Constants fold.
    assert_eq!(refl(3), Texture::Constant(Rgb::new(0.1, 0.2, 0.3)));
    for i in 0..19 {
        for j in 0..19 {
            // pbrt's (u, v), off the square boundaries.
            let (u, v) = (0.013 + 0.0517 * i as f32, 0.021 + 0.0523 * j as f32);
            let (s, t) = (4.0 * u, 3.0 * v + 0.1);
            let even = (s.floor() as i64 + t.floor() as i64) % 2 == 0;
            let (c, f) = if even { (Rgb::new(1.0, 0.0, 0.0), 0.2) } else { (Rgb::new(0.0, 0.0, 1.0), 0.7) };
            let ctx = TextureContext::at_uv(Vec2::new(u, 1.0 - v));
            assert_eq!(refl(0).eval(&ctx), c, "spectrum checkerboard at ({u}, {v})");
            assert_eq!(coat.g.eval_f32(&ctx), f, "float checkerboard at ({u}, {v})");
            assert!(close(refl(1).eval(&ctx), c * f, 1e-6), "scale at ({u}, {v})");
            let mix = Rgb::new(0.0, 1.0, 0.0) * (1.0 - f) + c * f;
            assert!(close(refl(2).eval(&ctx), mix, 1e-6), "mix at ({u}, {v})");
        }
    }
}

/// Three textures defined by `textures`, as materials see them: a spectrum texture as a
/// diffuse reflectance, a float one as a coated diffuse's `g`, a spectrum one again.
fn three_textures(tag: &str, textures: &str, [a, b, c]: [&str; 3]) -> (Texture, Texture, Texture) {
    let (d, w) = load(
        tag,
        &format!(
            r#"{textures}
MakeNamedMaterial "a" "string type" "diffuse" "texture reflectance" "{a}"
MakeNamedMaterial "b" "string type" "coateddiffuse" "texture g" "{b}"
MakeNamedMaterial "c" "string type" "diffuse" "texture reflectance" "{c}"
{}"#,
            one_shape_each(&["a", "b", "c"])
        ),
    );
    assert!(w.is_empty(), "{w:?}");
    let reflectance = |i: usize| match &d.shapes[i].material.front {
        BsdfDesc::Diffuse { reflectance } => reflectance.clone(),
        other => panic!("{other:?}"),
    };
    let BsdfDesc::Coated(coat) = &d.shapes[1].material.front else { panic!("{:?}", d.shapes[1].material) };
    (reflectance(0), coat.g.clone(), reflectance(2))
}

/// `bilerp` (its corner values over pbrt's (s, t), through the uv mapping) and `directionmix`
/// (its direction in the coordinate system of the `Texture` directive, against the normal).
#[test]
fn bilerp_and_directionmix_textures() {
    let (b, fb, dm) = three_textures(
        "bilerp",
        r#"Texture "b" "spectrum" "bilerp" "rgb v00" [1 0 0] "rgb v10" [0 1 0] "rgb v01" [0 0 1] "rgb v11" [1 1 1] "float uscale" 2
Texture "fb" "float" "bilerp"
AttributeBegin
Rotate 90 0 0 1
Texture "dm" "spectrum" "directionmix" "rgb tex1" [1 0 0] "rgb tex2" [0 0 1]
AttributeEnd"#,
        ["b", "fb", "dm"],
    );
    for (u, v) in [(0.0, 0.0), (0.5, 0.0), (0.0, 1.0), (0.25, 0.5), (0.1, 0.7)] {
        // pbrt's (s, t) = (2u, v); lightpath stores v flipped.
        let (s, t) = (2.0 * u, v);
        let ctx = TextureContext::at_uv(Vec2::new(u, 1.0 - v));
        let want = Rgb::new(1.0, 0.0, 0.0) * ((1.0 - s) * (1.0 - t))
            + Rgb::new(0.0, 1.0, 0.0) * (s * (1.0 - t))
            + Rgb::new(0.0, 0.0, 1.0) * ((1.0 - s) * t)
            + Rgb::splat(1.0) * (s * t);
        assert!(close(b.eval(&ctx), want, 1e-6), "bilerp at ({u}, {v}): {:?} vs {want:?}", b.eval(&ctx));
        // The float one's defaults: v00 = v10 = 0, v01 = v11 = 1, so t itself (s = u).
        assert!((fb.eval_f32(&ctx) - v).abs() < 1e-6, "float bilerp at ({u}, {v})");
    }
    // +y rotated 90° about z is −x: tex1 where the normal is ±x, tex2 where it is ±y.
    let along = |n: Vec3| dm.eval(&TextureContext { n_geometric: n, ..TextureContext::default() });
    assert!(
        close(along(Vec3::X), Rgb::new(1.0, 0.0, 0.0), 1e-6) && close(along(-Vec3::X), Rgb::new(1.0, 0.0, 0.0), 1e-6)
    );
    assert!(close(along(Vec3::Y), Rgb::new(0.0, 0.0, 1.0), 1e-6), "{:?}", along(Vec3::Y));
    let e = fail(
        "bilerp-tex",
        "Texture \"c\" \"float\" \"checkerboard\"\nTexture \"t\" \"float\" \"bilerp\" \"texture v00\" \"c\"",
    );
    assert!(e.to_string().contains("v00") && e.to_string().contains("value"), "{e}");
}

/// The spherical, cylindrical and planar mappings look textures up at (s, t) of the surface
/// point taken into the coordinate system of the `Texture` directive.
#[test]
fn point_mappings_of_textures() {
    let (sph, cyl, pla) = three_textures(
        "mappings",
        r#"AttributeBegin
Translate 0 0 5
Texture "sph" "spectrum" "bilerp" "string mapping" "spherical" "rgb v00" [0 0 0] "rgb v10" [1 0 0] "rgb v01" [0 1 0] "rgb v11" [1 1 0]
Texture "cyl" "float" "bilerp" "string mapping" "cylindrical" "float v00" 0 "float v10" 1 "float v01" 0 "float v11" 1
Texture "pla" "spectrum" "checkerboard" "string mapping" "planar" "vector3 v1" [2 0 0] "vector3 v2" [0 0 1] "float udelta" 0.5 "rgb tex1" [1 0 0] "rgb tex2" [0 0 1]
AttributeEnd"#,
        ["sph", "cyl", "pla"],
    );
    let at = |p: Vec3| TextureContext { p, ..TextureContext::default() };
    // Spherical about (0, 0, 5): +y from there is θ = π/2, φ = π/2: (s, t) = (0.5, 0.25).
    assert!(close(sph.eval(&at(Vec3::new(0.0, 3.0, 5.0))), Rgb::new(0.5, 0.25, 0.0), 1e-6));
    // Cylindrical: s = (π + atan2(y, x))/2π, so −y is s = 1/4 (the float bilerp is s here).
    assert!((cyl.eval_f32(&at(Vec3::new(0.0, -1.0, 7.0))) - 0.25).abs() < 1e-6);
    // Planar: s = 0.5 + 2x, t = z − 5, and pbrt's checkerboard shows tex1 where ⌊s⌋ + ⌊t⌋ is
    // even: (s, t) = (1.2, 0.3) and (0.3, 1.3) are odd squares, (0.7, 0.5) an even one.
    for (p, even) in
        [(Vec3::new(0.35, 9.0, 5.3), false), (Vec3::new(-0.1, 0.0, 6.3), false), (Vec3::new(0.1, 0.0, 5.5), true)]
    {
        let (s, t) = (0.5 + 2.0 * p.x, p.z - 5.0);
        assert_eq!((s.floor() as i32 + t.floor() as i32).rem_euclid(2) == 0, even, "the case's own arithmetic");
        let want = if even { Rgb::new(1.0, 0.0, 0.0) } else { Rgb::new(0.0, 0.0, 1.0) };
        assert_eq!(pla.eval(&at(p)), want, "planar at {p}");
    }
}

/// A 3D checkerboard alternates over the unit cubes of the texture's coordinate system.
#[test]
fn checkerboard_in_3d() {
    let (bsdf, w) = material(
        "check3d",
        r#"AttributeBegin
Scale 0.5 0.5 0.5
Texture "c" "spectrum" "checkerboard" "integer dimension" 3 "rgb tex1" [1 0 0] "rgb tex2" [0 0 1]
AttributeEnd
Material "diffuse" "texture reflectance" "c""#,
    );
    assert!(w.is_empty(), "{w:?}");
    let BsdfDesc::Diffuse { reflectance } = bsdf else { panic!("{bsdf:?}") };
    // Cubes of half a unit: (0.2, 0.2, 0.2) is in cube (0, 0, 0), (0.7, 0.2, 0.2) in (1, 0, 0).
    let at = |x: f32, y: f32, z: f32| reflectance.eval(&TextureContext { p: Vec3::new(x, y, z), ..Default::default() });
    assert_eq!(at(0.2, 0.2, 0.2), Rgb::new(1.0, 0.0, 0.0));
    assert_eq!(at(0.7, 0.2, 0.2), Rgb::new(0.0, 0.0, 1.0));
    assert_eq!(at(0.7, -0.2, 0.2), Rgb::new(1.0, 0.0, 0.0));
}

/// pbrt-v4's marble control points (`textures.cpp`).
const MARBLE: [[f32; 3]; 9] = [
    [0.58, 0.58, 0.6],
    [0.58, 0.58, 0.6],
    [0.58, 0.58, 0.6],
    [0.5, 0.5, 0.5],
    [0.6, 0.59, 0.58],
    [0.58, 0.58, 0.6],
    [0.58, 0.58, 0.6],
    [0.2, 0.2, 0.33],
    [0.58, 0.58, 0.6],
];

/// The noise textures: values at points of the `Texture` directive's coordinate system (here
/// scaled by 2) are pbrt's sums of its noise there, with their parameters and pbrt's defaults
/// (8 octaves, roughness 0.5; marble's scale 1 and variation 0.2); `dots` shows `inside` in
/// pbrt's dots over (s, t) and `outside` elsewhere; the namespaces and octave counts are
/// checked.
#[test]
fn noise_textures_and_dots() {
    use lightpath::texture::inside_polka_dot;
    use lightpath::texture::noise::{fbm, turbulence};
    // `three_textures` reads spectrum, float, spectrum textures.
    let (d, f, _) = three_textures(
        "noise",
        r#"AttributeBegin
Scale 2 2 2
Texture "f" "float" "fbm" "integer octaves" 5 "float roughness" 0.3
AttributeEnd
Texture "d" "spectrum" "dots" "float uscale" 10 "float vscale" 10 "rgb inside" [1 0 0] "rgb outside" [0 0 1]"#,
        ["d", "f", "d"],
    );
    let (m, w, _) = three_textures(
        "noise2",
        r#"AttributeBegin
Scale 2 2 2
Texture "w" "float" "wrinkled"
AttributeEnd
Texture "m" "spectrum" "marble" "float scale" 3 "float variation" 0.5"#,
        ["m", "w", "m"],
    );
    let (_, windy, _) = three_textures(
        "noise3",
        r#"Texture "wi" "float" "windy"
Texture "m" "spectrum" "marble""#,
        ["m", "wi", "m"],
    );
    let at = |p: Vec3| TextureContext { p, ..TextureContext::default() };
    for p in [Vec3::new(0.3, -1.7, 2.9), Vec3::new(5.1, 0.2, -0.6), Vec3::new(-3.3, 4.4, 0.01)] {
        let q = p * 0.5;
        assert_eq!(f.eval_f32(&at(p)), fbm(q, 0.3, 5), "fbm at {p}");
        assert_eq!(w.eval_f32(&at(p)), turbulence(q, 0.5, 8), "wrinkled at {p}");
        assert_eq!(windy.eval_f32(&at(p)), fbm(0.1 * p, 0.5, 3).abs() * fbm(p, 0.5, 6), "windy at {p}");
        // Marble: 1.5 × pbrt's cubic Bézier spline of six segments, in Bernstein form here, at
        // t = ½ + ½·sin(q.y + 0.5·fbm(q)), q = 3p.
        let q = 3.0 * p;
        let t = 0.5 + 0.5 * (q.y + 0.5 * fbm(q, 0.5, 8)).sin();
        let first = ((t * 6.0).floor() as usize).min(5);
        let x = t * 6.0 - first as f32;
        let bernstein = [(1.0 - x).powi(3), 3.0 * (1.0 - x).powi(2) * x, 3.0 * (1.0 - x) * x * x, x.powi(3)];
        let want = (0..4).fold(Rgb::BLACK, |acc, i| acc + Rgb::from(MARBLE[first + i]) * (1.5 * bernstein[i]));
        assert!(close(m.eval(&at(p)), want, 1e-5), "marble at {p}: {:?} vs {want:?}", m.eval(&at(p)));
    }
    assert_ne!(f.eval_f32(&at(Vec3::new(0.3, 0.4, 0.5))), 0.0);
    // Dots over (s, t) = (10u, 10v), lightpath's v flipped.
    let (mut inside, mut outside) = (0, 0);
    for i in 0..200 {
        let (u, v) = (i as f32 * 0.0137 % 1.0, i as f32 * 0.0291 % 1.0);
        let want = if inside_polka_dot(Vec2::new(10.0 * u, 10.0 * v)) {
            inside += 1;
            Rgb::new(1.0, 0.0, 0.0)
        } else {
            outside += 1;
            Rgb::new(0.0, 0.0, 1.0)
        };
        assert_eq!(d.eval(&TextureContext::at_uv(Vec2::new(u, 1.0 - v))), want, "dots at ({u}, {v})");
    }
    assert!(inside > 5 && outside > 5, "{inside} {outside}");
    let e = fail("marble-float", r#"Texture "t" "float" "marble""#);
    assert!(e.to_string().contains("scene.pbrt:2:21") && e.to_string().contains("spectrum texture"), "{e}");
    let e = fail("fbm-spectrum", r#"Texture "t" "spectrum" "fbm""#);
    assert!(e.to_string().contains("\"fbm\" is a float texture"), "{e}");
    let e = fail("fbm-octaves", r#"Texture "t" "float" "fbm" "float octaves" 2.5"#);
    assert!(e.to_string().contains("octaves") && e.to_string().contains("2.5"), "{e}");
}

/// `displacement` bump-maps the material with the float texture at scale 1 (pbrt's BumpMap),
/// not where it is constant; under a normal map it is ignored with a warning, as pbrt does.
#[test]
fn displacement_is_a_bump_map() {
    let (bsdf, w) =
        material("bump", "Texture \"w\" \"float\" \"wrinkled\"\nMaterial \"diffuse\" \"texture displacement\" \"w\"");
    assert!(w.is_empty(), "{w:?}");
    let BsdfDesc::BumpMap { texture, scale, bsdf } = bsdf else { panic!("{bsdf:?}") };
    assert_eq!(scale, 1.0);
    assert!(matches!(texture, Texture::Procedural(_)) && matches!(*bsdf, BsdfDesc::Diffuse { .. }));
    let (bsdf, _) = material("bump-const", "Material \"diffuse\" \"float displacement\" 0.5");
    assert!(matches!(bsdf, BsdfDesc::Diffuse { .. }), "{bsdf:?}");
    let (bsdf, w) = load_in(
        "bump-normal",
        "Texture \"w\" \"float\" \"fbm\"\nMaterial \"diffuse\" \"texture displacement\" \"w\" \"string normalmap\" \"n.png\"",
        |dir| image::RgbImage::from_pixel(1, 1, image::Rgb([128, 128, 255])).save(dir.join("n.png")).unwrap(),
    );
    assert!(matches!(bsdf.shapes[0].material.front, BsdfDesc::NormalMap { .. }));
    assert!(w.iter().any(|w| w.contains("\"displacement\" is ignored under its \"normalmap\"")), "{w:?}");
}

#[test]
fn texture_errors_name_their_location() {
    let e = fail("tex-missing", r#"Material "diffuse" "texture reflectance" "nope""#);
    assert!(e.to_string().contains("scene.pbrt:2:20") && e.to_string().contains("nope"), "{e}");
    let e = fail("tex-type", r#"Texture "t" "color" "imagemap" "string filename" "x.png""#);
    assert!(e.to_string().contains("scene.pbrt:2:13") && e.to_string().contains("float"), "{e}");
    let e = fail("tex-class", r#"Texture "t" "float" "ptex""#);
    assert!(
        e.kind == ErrorKind::Unsupported
            && e.to_string().contains("scene.pbrt:2:21")
            && e.to_string().contains("imagemap"),
        "{e}"
    );
    let e = fail("tex-nofile", r#"Texture "t" "float" "imagemap""#);
    assert!(e.to_string().contains("scene.pbrt:2:21") && e.to_string().contains("filename"), "{e}");
    let e = fail("tex-twice", "Texture \"t\" \"float\" \"constant\"\nTexture \"t\" \"float\" \"constant\"");
    assert!(e.to_string().contains("scene.pbrt:3:9") && e.to_string().contains("twice"), "{e}");
    let e = fail("tex-mapping", r#"Texture "t" "float" "checkerboard" "string mapping" "conical""#);
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("conical"), "{e}");
    let e = fail("tex-4d", r#"Texture "t" "float" "checkerboard" "integer dimension" 4"#);
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("4-dimensional"), "{e}");
    let e = fail("tex-encoding", r#"Texture "t" "float" "imagemap" "string filename" "t.png" "string encoding" "log""#);
    assert!(e.to_string().contains("scene.pbrt:2:58") && e.to_string().contains("encoding"), "{e}");
    let e = fail("tex-image", r#"Texture "t" "float" "imagemap" "string filename" "absent.png""#);
    assert!(e.kind == ErrorKind::Io && e.to_string().contains("absent.png"), "{e}");
    let e = fail_in("tex-pfm", r#"Texture "t" "float" "imagemap" "string filename" "short.pfm""#, |d| {
        std::fs::write(d.join("short.pfm"), b"PF\n2 2\n-1\n\0\0\0\0").unwrap()
    });
    assert!(
        e.kind == ErrorKind::Parse && e.to_string().contains("truncated") && e.to_string().contains("scene.pbrt:2:32"),
        "{e}"
    );
    let e = fail_in("tex-pfm-header", r#"Texture "t" "float" "imagemap" "string filename" "bad.pfm""#, |d| {
        std::fs::write(d.join("bad.pfm"), b"P6\n2 2\n255\n").unwrap()
    });
    assert!(e.kind == ErrorKind::Parse && e.to_string().contains("not a PFM"), "{e}");
}

#[test]
fn textured_roughness_and_normal_maps() {
    let (d, _) = load_in(
        "normalmap",
        r#"Texture "r" "float" "imagemap" "string filename" "r.pfm" "string filter" "point"
Material "dielectric" "texture roughness" "r" "string normalmap" "n.pfm""#,
        |d| {
            write_pfm(d, "n.pfm");
            // A grey float map: 0.25 everywhere.
            let mut bytes = b"Pf\n1 1\n-1\n".to_vec();
            bytes.extend(0.25f32.to_le_bytes());
            std::fs::write(d.join("r.pfm"), bytes).unwrap();
        },
    );
    let BsdfDesc::NormalMap { normalmap, bsdf } = &d.shapes[0].material.front else {
        panic!("{:?}", d.shapes[0].material)
    };
    let Texture::Bitmap(n) = normalmap else { panic!() };
    assert_eq!((n.filter(), n.wrap(), n.channels()), (FilterType::Bilinear, WrapMode::Repeat, 3));
    let BsdfDesc::RoughDielectric(g) = &**bsdf else { panic!("{bsdf:?}") };
    // α = √0.25, texel by texel.
    assert_eq!(g.alpha_u.eval_f32(&TextureContext::default()), 0.5);
    let e = fail("normalmap-missing", r#"Material "diffuse" "string normalmap" "absent.png""#);
    assert!(e.kind == ErrorKind::Io && e.to_string().contains("scene.pbrt:2:20"), "{e}");
}

/// The medium a shape encloses, and the one around it, when it bounds media.
fn media(d: &SceneDesc) -> &MediumBoundary {
    &d.shapes.last().unwrap().media
}

/// `subsurface` is a dielectric boundary around a homogeneous medium: `sigma_a` and `sigma_s`
/// times `scale`, Henyey–Greenstein `g`, `eta` and roughness on the boundary; pbrt's defaults
/// without coefficients; inside a `MediumInterface`'s outside medium where there is one.
#[test]
fn subsurface_is_a_dielectric_around_a_medium() {
    let (d, w) = load(
        "sss",
        r#"Material "subsurface" "rgb sigma_a" [0.1 0.2 0.3] "rgb sigma_s" [1 2 3] "float scale" 2
    "float eta" 1.4 "float g" 0.25 "float roughness" 0.09"#,
    );
    assert!(w.is_empty(), "{w:?}");
    let MediumBoundary::Interior(m) = media(&d) else { panic!("{:?}", media(&d)) };
    assert!(close(m.sigma_a, Rgb::new(0.2, 0.4, 0.6), 1e-6) && close(m.sigma_s, Rgb::new(2.0, 4.0, 6.0), 1e-6));
    assert_eq!(m.phase, Phase::HenyeyGreenstein { g: 0.25 });
    assert!(m.density.is_none() && m.emission == Rgb::BLACK);
    let front = &d.shapes.last().unwrap().material.front;
    // remaproughness: α = √0.09.
    let BsdfDesc::RoughDielectric(r) = front else { panic!("{front:?}") };
    assert!(r.int_ior == 1.4 && r.ext_ior == 1.0 && r.alpha_u == Texture::value(0.3), "{r:?}");

    let (d, _) = load("sss-default", r#"Material "subsurface""#);
    let MediumBoundary::Interior(m) = media(&d) else { panic!("{:?}", media(&d)) };
    assert!(
        close(m.sigma_a, Rgb::new(0.0011, 0.0024, 0.014), 1e-7) && close(m.sigma_s, Rgb::new(2.55, 3.21, 3.77), 1e-6)
    );
    let front = &d.shapes.last().unwrap().material.front;
    assert!(matches!(front, BsdfDesc::Dielectric(x) if x.int_ior == 1.33), "{front:?}");

    let (d, _) = load(
        "sss-interface",
        r#"MakeNamedMedium "fog" "string type" "homogeneous" "rgb sigma_a" [0.5 0.5 0.5]
MakeNamedMaterial "wax" "string type" "subsurface" "rgb sigma_a" [1 1 1] "rgb sigma_s" [3 3 3]
NamedMaterial "wax"
MediumInterface "" "fog""#,
    );
    let MediumBoundary::Interface { inside: Some(inside), outside: Some(outside) } = media(&d) else {
        panic!("{:?}", media(&d))
    };
    assert!(inside.sigma_s == Rgb::splat(3.0) && outside.sigma_a == Rgb::splat(0.5) && outside.sigma_s == Rgb::WHITE);
}

/// The `reflectance` form gives the medium a mean free path of `mfp` × `scale` in every
/// channel and an albedo that rises with the reflectance asked for, reaching 1 (no
/// absorption) at reflectance 1 and 0 at 0.
#[test]
fn subsurface_from_reflectance_and_mean_free_path() {
    let (d, _) =
        load("sss-refl", r#"Material "subsurface" "rgb reflectance" [0 0.5 1] "rgb mfp" [0.5 1 2] "float scale" 2"#);
    let MediumBoundary::Interior(m) = media(&d) else { panic!("{:?}", media(&d)) };
    let sigma_t = m.sigma_a + m.sigma_s;
    assert!(close(sigma_t, Rgb::new(1.0, 0.5, 0.25), 1e-5), "{sigma_t:?}");
    let albedo = [m.sigma_s.r / sigma_t.r, m.sigma_s.g / sigma_t.g, m.sigma_s.b / sigma_t.b];
    assert!(albedo[0] < 1e-6 && albedo[1] > 0.5 && albedo[1] < 1.0 && albedo[2] > 1.0 - 1e-6, "{albedo:?}");
    let (lighter, _) = load("sss-refl2", r#"Material "subsurface" "rgb reflectance" [0.6 0.6 0.6]"#);
    let MediumBoundary::Interior(l) = media(&lighter) else { panic!() };
    assert!(l.sigma_s.g / (l.sigma_a.g + l.sigma_s.g) > albedo[1]);
}

/// What `subsurface` cannot render is refused where it is written: one coefficient without
/// the other, textured coefficients, measured media by name, a subsurface material in `mix`.
#[test]
fn subsurface_errors() {
    let e = fail("sss-half", r#"Material "subsurface" "rgb sigma_a" [1 1 1]"#);
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("scene.pbrt:2:10"), "{e}");
    let e = fail(
        "sss-tex",
        r#"Texture "t" "spectrum" "constant" "rgb value" [1 1 1]
Material "subsurface" "texture sigma_a" "t" "rgb sigma_s" [1 1 1]"#,
    );
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("scene.pbrt:3:23"), "{e}");
    let e = fail("sss-name", r#"Material "subsurface" "string name" "Skin1""#);
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("Skin1"), "{e}");
    let e = fail(
        "sss-mix",
        r#"MakeNamedMaterial "wax" "string type" "subsurface"
MakeNamedMaterial "red" "string type" "diffuse"
Material "mix" "string materials" ["wax" "red"]"#,
    );
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("\"wax\""), "{e}");
}

/// pbrt-v4's `hair`: the first absorption parameter given wins (sigma_a, then reflectance or
/// pbrt-v3's color, then the melanin concentrations, the missing one 0), the rest are ignored
/// with a warning; without any, eumelanin 1.3; eta 1.55, beta_m and beta_n 0.3, alpha 2.
#[test]
fn hair_parameters_and_defaults() {
    use lightpath::bsdf::{HairAbsorption, HairDesc, HairFibre};
    let hair = |tag: &str, body: &str| match material(tag, body) {
        (BsdfDesc::Hair(h), w) => (h, w),
        other => panic!("{other:?}"),
    };
    let (h, w) = hair("hair-default", r#"Material "hair""#);
    let melanin =
        |e: f32, p: f32| HairAbsorption::Melanin { eumelanin: Texture::value(e), pheomelanin: Texture::value(p) };
    assert_eq!(
        h,
        HairDesc {
            fibre: HairFibre::Tangent,
            absorption: melanin(1.3, 0.0),
            eta: Texture::value(1.55),
            beta_m: Texture::value(0.3),
            beta_n: Texture::value(0.3),
            alpha: Texture::value(2.0),
        }
    );
    assert!(w.is_empty(), "{w:?}");
    let (h, _) = hair("hair-pheo", r#"Material "hair" "float pheomelanin" 0.7 "float beta_m" 0.25 "float alpha" 3"#);
    assert_eq!((h.absorption, h.beta_m, h.alpha), (melanin(0.0, 0.7), Texture::value(0.25), Texture::value(3.0)));
    let (h, w) = hair(
        "hair-sigma",
        r#"Material "hair" "rgb sigma_a" [0.2 0.3 0.4] "float eumelanin" 2 "rgb reflectance" [0.5 0.5 0.5]"#,
    );
    assert_eq!(h.absorption, HairAbsorption::Coefficient(Texture::Constant(Rgb::new(0.2, 0.3, 0.4))));
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w.iter().all(|w| w.contains("scene.pbrt:2:10") && w.contains("since \"sigma_a\"")), "{w:?}");
    let (h, w) = hair("hair-color", r#"Material "hair" "rgb color" [0.6 0.4 0.2] "float pheomelanin" 1"#);
    assert_eq!(h.absorption, HairAbsorption::Reflectance(Texture::Constant(Rgb::new(0.6, 0.4, 0.2))));
    assert!(w.len() == 1 && w[0].contains("\"pheomelanin\""), "{w:?}");
    // Hair is met only from outside: one-sided, as dielectrics are.
    let (d, _) = load("hair-sides", r#"Material "hair""#);
    assert!(d.shapes.last().unwrap().material.back.is_none());
}
