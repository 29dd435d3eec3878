//! White furnace: a convex diffuse sphere inside a constant environment of radiance 1.
//! With albedo 1 every pixel is 1; with albedo 0.5 the sphere is 0.5 (a convex surface: one
//! bounce and the path escapes) and the background 1. Roulette is on from the first bounce.
//! The tests run with every sampler (the costly lossless ones with the independent sampler and
//! the default, zsobol): a sampler whose draws were correlated would bias them.

mod common;

use common::*;
use lightpath::scene::{SamplerKind, SceneDesc};

/// The scene with each of `samplers` in turn.
fn with_each<'a>(
    samplers: &'a [SamplerKind],
    xml: &'a str,
    spp: u32,
) -> impl Iterator<Item = (SamplerKind, SceneDesc)> + 'a {
    samplers.iter().map(move |&kind| {
        let mut desc = load_str(xml);
        (desc.sampler.kind, desc.sampler.spp) = (kind, spp);
        (kind, desc)
    })
}

/// The samplers of the costly tests: Mitsuba's and the default.
const COSTLY: [SamplerKind; 2] = [SamplerKind::Independent, SamplerKind::ZSobol];

fn furnace(albedo: f32) -> String {
    furnace_with(&format!(r#"<bsdf type="diffuse"><rgb name="reflectance" value="{albedo}"/></bsdf>"#))
}

/// A unit sphere with the given BSDF inside a constant environment of radiance 1.
fn furnace_with(bsdf: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="-1"/><integer name="rr_depth" value="1"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, -4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="24"/><rfilter type="box"/></film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
    <shape type="sphere"><float name="radius" value="1"/>
        {bsdf}
    </shape>
</scene>"#
    )
}

#[test]
fn white_sphere_renders_one_everywhere() {
    for (kind, desc) in with_each(&SAMPLERS, &furnace(1.0), 64) {
        let (film, stats) = render_desc(desc);
        assert_eq!(stats.nan_samples, 0, "{kind:?}");
        assert_pixels_equal(&film, |_| 1.0, StdError::PerPixel);
    }
}

#[test]
fn half_albedo_sphere_renders_half_on_the_sphere() {
    for (kind, desc) in with_each(&SAMPLERS, &furnace(0.5), 64) {
        let (film, _) = render_desc(desc);
        half_albedo_sphere_is_half(&film, kind);
    }
}

fn half_albedo_sphere_is_half(film: &lightpath::film::Film, kind: SamplerKind) {
    // Pixels that see only the environment have zero variance and are exactly 1; the sphere's
    // pixels are all-or-nothing mixtures at its silhouette, so test only pixels whose every
    // sample hit the sphere (pure 0.5 in expectation) or none did.
    let w = film.width as usize;
    let on_sphere = |i: usize| {
        let (x, y) = ((i % w) as f64 + 0.5, (i / w) as f64 + 0.5);
        // The sphere's silhouette: radius tan(asin(1/4))/tan(20°) of the half-width, in pixels.
        let r_pix = (1.0f64 / 15f64.sqrt()) / 20f64.to_radians().tan() * (w as f64 / 2.0);
        let d = ((x - w as f64 / 2.0).powi(2) + (y - w as f64 / 2.0).powi(2)).sqrt();
        (d < r_pix - 1.0, d > r_pix + 1.0)
    };
    let mut interior = 0;
    for (i, p) in film.pixels.iter().enumerate() {
        let (inside, outside) = on_sphere(i);
        let m = p.mean();
        if outside {
            assert!(m.iter().all(|&v| (v - 1.0).abs() < 1e-6), "{kind:?}: background pixel {i} = {m:?}");
        }
        if inside {
            interior += 1;
        }
    }
    assert!(interior > 100);
    // The interior pixels, each tested against its own standard error.
    let interior_film = lightpath::film::Film {
        width: film.width,
        height: film.height,
        pixels: film.pixels.iter().enumerate().filter(|(i, _)| on_sphere(*i).0).map(|(_, p)| *p).collect(),
    };
    assert_pixels_equal(&interior_film, |_| 0.5, StdError::PerPixel);
}

/// Lossless BSDFs in the furnace: every pixel is 1. A smooth glass sphere exercises Fresnel
/// lobe selection, the 1/η² radiance scaling in and out of the glass and η² in roulette; a
/// thin dielectric shell and a perfect mirror (conductor preset "none", F = 1) likewise.
#[test]
fn lossless_bsdfs_render_one_everywhere() {
    for bsdf in [
        r#"<bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf>"#,
        r#"<bsdf type="thindielectric"/>"#,
        r#"<bsdf type="conductor"><string name="material" value="none"/></bsdf>"#,
    ] {
        // Long paths inside the glass make single pixels heavy-tailed: enough samples that each
        // pixel's own variance estimate is trustworthy.
        for (kind, desc) in with_each(&COSTLY, &furnace_with(bsdf), 1024) {
            let (film, stats) = render_desc(desc);
            assert_eq!(stats.nan_samples, 0, "{kind:?}: {bsdf}");
            assert_pixels_equal(&film, |_| 1.0, StdError::PerPixel);
        }
    }
}

/// Mixtures of lossless BSDFs are lossless: a mask over a white two-sided diffuse (its null
/// lobe passes light on unchanged, counted as a bounce; shadow rays stop at the surface) and
/// a blend of a two-sided perfect mirror (a one-sided one would be black from inside the
/// glass) and smooth glass render 1 everywhere.
#[test]
fn lossless_mixtures_render_one_everywhere() {
    for bsdf in [
        r#"<bsdf type="mask"><float name="opacity" value="0.4"/>
               <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="1"/></bsdf></bsdf></bsdf>"#,
        r#"<bsdf type="blendbsdf"><float name="weight" value="0.3"/>
               <bsdf type="twosided"><bsdf type="conductor"><string name="material" value="none"/></bsdf></bsdf>
               <bsdf type="dielectric"><float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/></bsdf></bsdf>"#,
    ] {
        for (kind, desc) in with_each(&COSTLY, &furnace_with(bsdf), 256) {
            let (film, stats) = render_desc(desc);
            assert_eq!(stats.nan_samples, 0, "{kind:?}: {bsdf}");
            assert_pixels_equal(&film, |_| 1.0, StdError::PerPixel);
        }
    }
}

/// pbrt-v4's lossless layered and diffuse-transmitting BSDFs in the furnace, through the path
/// tracer: a white base under a smooth coat with nothing between them (its stochastic `eval`
/// and `pdf` feed next-event estimation and MIS; the walks are cut after 100 events, which
/// loses far less than the noise), the same coat over a white scattering medium, the coat
/// over a lossless metal (η = 0: total reflection) with a white scattering medium between,
/// a blend of the coat with white diffuse (the one-sample estimator), and Lambertian
/// reflection plus transmission with R + T = 1. Every pixel is 1.
#[test]
fn pbrt_layered_and_diffuse_transmission_render_one_everywhere() {
    use lightpath::bsdf::{CoatedBase, CoatedDesc};
    use lightpath::scene::{BsdfDesc, MaterialDesc};
    use lightpath::texture::Texture;
    let coat_on = |base: CoatedBase, thickness: f32, albedo: f32| {
        BsdfDesc::Coated(CoatedDesc {
            base,
            alpha_u: Texture::value(0.0),
            alpha_v: Texture::value(0.0),
            thickness: Texture::value(thickness),
            eta: 1.5,
            dispersion: None,
            albedo: Texture::value(albedo),
            g: Texture::value(0.3),
            max_depth: 100,
            samples: 1,
        })
    };
    let coat = |thickness: f32, albedo: f32| {
        coat_on(CoatedBase::Diffuse { reflectance: Texture::value(1.0) }, thickness, albedo)
    };
    let mirror = CoatedBase::Conductor {
        eta: Texture::value(0.0),
        k: Texture::value(1.0),
        alpha_u: Texture::value(0.0),
        alpha_v: Texture::value(0.0),
    };
    let white = BsdfDesc::Diffuse { reflectance: Texture::value(1.0) };
    for bsdf in [
        coat(0.0, 0.0),
        coat(0.5, 1.0),
        coat_on(mirror, 0.5, 1.0),
        BsdfDesc::Blend {
            weight: Texture::value(0.4),
            bsdfs: Box::new([MaterialDesc::one_sided(coat(0.0, 0.0)), MaterialDesc::one_sided(white)]),
        },
        BsdfDesc::DiffuseTransmission { reflectance: Texture::value(0.3), transmittance: Texture::value(0.7) },
    ] {
        let mut desc = load_str(&furnace(1.0));
        desc.shapes[0].material = MaterialDesc::two_sided(bsdf.clone());
        desc.sampler.spp = 256;
        let (film, stats) = render_desc(desc);
        assert_eq!(stats.nan_samples, 0, "{bsdf:?}");
        assert_pixels_equal(&film, |_| 1.0, StdError::PerPixel);
    }
}

/// Round curves of a white diffuse BSDF in the furnace, seen side-on and along their bends:
/// every pixel is 1 (a shadow ray stopped by the tube it leaves, or one passed through
/// another tube, would make them darker or brighter); grey ones (albedo 0.8) are darker. So
/// are B-splines of clear hair (σ_a = 0), whose light goes through the fibres: a ray leaving a
/// fibre from inside must pass out of it.
#[test]
fn white_curves_render_one_everywhere() {
    let dir = std::env::temp_dir().join(format!("lightpath-curve-furnace-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let strands: String = (0..6)
        .map(|k| {
            let points: String = (0..6)
                .map(|i| {
                    let t = i as f32 / 5.0;
                    let (x, y, z) = (
                        -1.0 + 0.4 * k as f32 + 0.3 * (4.0 * t).sin(),
                        -1.0 + 2.0 * t,
                        0.4 * (3.0 * t + k as f32).cos(),
                    );
                    format!("{x} {y} {z} {}\n", 0.08 + 0.05 * (5.0 * t).sin().abs())
                })
                .collect();
            points + "\n"
        })
        .collect();
    std::fs::write(dir.join("strands.txt"), strands).unwrap();
    std::fs::write(dir.join("wire.txt"), "-1 -0.8 0.5 0.1\n0 0.6 0.6 0.15\n1 -0.7 0.4 0.1\n").unwrap();
    let scene = |albedo: f32, strands: &str| {
        let xml = furnace_with("").replace(
            r#"<shape type="sphere"><float name="radius" value="1"/>"#,
            &format!(
                r#"<shape type="bsplinecurve"><string name="filename" value="strands.txt"/>{strands}</shape>
                   <shape type="linearcurve"><string name="filename" value="wire.txt"/>
                     <bsdf type="diffuse"><rgb name="reflectance" value="{albedo}"/></bsdf>"#
            ),
        );
        let mut desc = lightpath_scene::load_mitsuba_str(&xml, &dir, &[]).unwrap_or_else(|e| panic!("{e}")).desc;
        desc.sampler.spp = 256;
        desc
    };
    let white = r#"<bsdf type="diffuse"><rgb name="reflectance" value="1"/></bsdf>"#;
    for kind in COSTLY {
        let mut desc = scene(1.0, white);
        desc.sampler.kind = kind;
        let (film, stats) = render_desc(desc);
        assert_eq!(stats.nan_samples, 0, "{kind:?}");
        assert_pixels_equal(&film, |_| 1.0, StdError::PerPixel);
    }
    let clear_hair =
        r#"<bsdf type="hair"><rgb name="sigma_a" value="0"/><float name="longitudinal_roughness" value="0.2"/></bsdf>"#;
    let (film, stats) = render_desc(scene(1.0, clear_hair));
    assert_eq!(stats.nan_samples, 0);
    assert_pixels_equal(&film, |_| 1.0, StdError::PerPixel);
    let (film, _) = render_desc(scene(0.8, &white.replace("value=\"1\"", "value=\"0.8\"")));
    let grey = std::panic::catch_unwind(|| assert_pixels_equal(&film, |_| 1.0, StdError::PerPixel));
    assert!(grey.is_err(), "grey curves rendered 1");
}
