//! The dielectric BSDFs of Mitsuba 3: `dielectric`, `roughdielectric`, `thindielectric`, with
//! their parameter names, defaults and named indices of refraction.

mod common;
use common::*;
use lightpath::bsdf::microfacet::MicrofacetKind;
use lightpath::bsdf::{DielectricDesc, RoughDielectricDesc, ThinDielectricDesc};
use lightpath::scene::BsdfDesc;
use lightpath::texture::Texture;
use lightpath_scene::{load_mitsuba_str, LoadError};
use std::path::Path;

fn bsdf(inner: &str) -> BsdfDesc {
    let xml = scene(&format!("<shape type=\"rectangle\">{inner}</shape>"));
    let d = load_mitsuba_str(&xml, Path::new("."), &[]).unwrap_or_else(|e| panic!("{e}")).desc;
    d.shapes[0].material.front.clone()
}

fn err(inner: &str) -> LoadError {
    let xml = scene(&format!("<shape type=\"rectangle\">{inner}</shape>"));
    load_mitsuba_str(&xml, Path::new("."), &[]).map(|_| ()).unwrap_err()
}

#[test]
fn defaults_are_mitsubas() {
    assert_eq!(bsdf(r#"<bsdf type="dielectric"/>"#), BsdfDesc::Dielectric(DielectricDesc::default()));
    let BsdfDesc::Dielectric(d) = bsdf(r#"<bsdf type="dielectric"/>"#) else { panic!() };
    assert_eq!((d.int_ior, d.ext_ior), (1.5046, 1.000277));
    assert_eq!(bsdf(r#"<bsdf type="thindielectric"/>"#), BsdfDesc::ThinDielectric(ThinDielectricDesc::default()));
    let r = RoughDielectricDesc::default();
    assert_eq!(r.distribution, MicrofacetKind::Beckmann);
    assert_eq!(r.alpha_u, Texture::value(0.1));
    assert_eq!(bsdf(r#"<bsdf type="roughdielectric"/>"#), BsdfDesc::RoughDielectric(r));
}

#[test]
fn parameters_and_named_media() {
    let b = bsdf(
        r#"<bsdf type="dielectric"><string name="int_ior" value="Water"/><float name="ext_ior" value="1.1"/>
           <rgb name="specular_transmittance" value="0.5, 0.6, 0.7"/></bsdf>"#,
    );
    let BsdfDesc::Dielectric(d) = b else { panic!("{b:?}") };
    assert_eq!((d.int_ior, d.ext_ior), (1.333, 1.1));
    assert_eq!(d.specular_reflectance, Texture::value(1.0));
    assert_eq!(d.specular_transmittance.constant().unwrap().g, 0.6);

    let b = bsdf(
        r#"<bsdf type="roughdielectric"><string name="distribution" value="GGX"/>
           <float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.4"/>
           <string name="int_ior" value="diamond"/><string name="ext_ior" value="vacuum"/>
           <boolean name="sample_visible" value="false"/></bsdf>"#,
    );
    let BsdfDesc::RoughDielectric(r) = b else { panic!("{b:?}") };
    assert_eq!(r.distribution, MicrofacetKind::Ggx);
    assert_eq!((r.alpha_u.clone(), r.alpha_v.clone()), (Texture::value(0.2), Texture::value(0.4)));
    assert_eq!((r.int_ior, r.ext_ior), (2.419, 1.0));

    let b = bsdf(r#"<bsdf type="roughdielectric"><float name="alpha" value="0.3"/></bsdf>"#);
    let BsdfDesc::RoughDielectric(r) = b else { panic!("{b:?}") };
    assert_eq!((r.alpha_u, r.alpha_v), (Texture::value(0.3), Texture::value(0.3)));

    let b = bsdf(r#"<bsdf type="thindielectric"><string name="int_ior" value="pet"/></bsdf>"#);
    let BsdfDesc::ThinDielectric(t) = b else { panic!("{b:?}") };
    assert_eq!(t.int_ior, 1.575);
}

#[test]
fn errors() {
    let e = err(r#"<bsdf type="dielectric"><string name="int_ior" value="glass"/></bsdf>"#).to_string();
    assert!(
        e.contains("unknown medium \"glass\"") && e.contains("vacuum, helium") && e.contains("pet, diamond"),
        "{e}"
    );
    let e = err(r#"<bsdf type="roughdielectric"><float name="alpha_u" value="0.2"/></bsdf>"#).to_string();
    assert!(e.contains("both alpha_u and alpha_v"), "{e}");
    let e = err(r#"<bsdf type="roughdielectric"><float name="alpha" value="0.2"/><float name="alpha_u" value="0.2"/><float name="alpha_v" value="0.2"/></bsdf>"#).to_string();
    assert!(e.contains("either alpha or alpha_u/alpha_v"), "{e}");
    let e = err(r#"<bsdf type="roughdielectric"><string name="distribution" value="phong"/></bsdf>"#).to_string();
    assert!(e.contains("unknown distribution \"phong\"") && e.contains("beckmann, ggx"), "{e}");
    let e = err(
        r#"<bsdf type="roughdielectric"><float name="int_ior" value="1.2"/><float name="ext_ior" value="1.2"/></bsdf>"#,
    )
    .to_string();
    assert!(e.contains("must be positive and differ"), "{e}");
    let e = err(r#"<bsdf type="dielectric"><float name="int_ior" value="-1"/></bsdf>"#).to_string();
    assert!(e.contains("must be positive"), "{e}");
    let e = err(r#"<bsdf type="dielectric"><float name="alpha" value="0.1"/></bsdf>"#).to_string();
    assert!(e.contains("unknown parameter \"alpha\""), "{e}");
    // Tints may be textures; the indices of refraction may not.
    let e = err(r#"<bsdf type="thindielectric"><texture name="int_ior" type="checkerboard"/></bsdf>"#).to_string();
    assert!(e.contains("int_ior") && e.contains("texture"), "{e}");
    let d = lightpath_scene::load_mitsuba_str(
        r#"<scene version="3.0.0"><sensor type="perspective"/><shape type="rectangle"><bsdf type="dielectric">
           <texture name="specular_transmittance" type="checkerboard"/></bsdf></shape></scene>"#,
        std::path::Path::new("."),
        &[],
    )
    .unwrap_or_else(|e| panic!("{e}"))
    .desc;
    let lightpath::scene::BsdfDesc::Dielectric(g) = &d.shapes[0].material.front else { panic!() };
    assert!(matches!(g.specular_transmittance, lightpath::texture::Texture::Checkerboard(_)));
}
