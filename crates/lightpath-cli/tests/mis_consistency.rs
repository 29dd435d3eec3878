//! Light-only, BSDF-only and MIS renders of one small emissive scene estimate the same image:
//! their 8×8 block means agree within 4σ of the difference's standard error (Šidák-free 4σ
//! over 16 blocks × 3 channels × 2 pairs, so a mismatched pdf between the two MIS weights, or
//! a missing pmf, shows up as a biased strategy). MIS has the smallest mean variance. Power and
//! uniform light selection agree the same way, and both again with checkerboard-textured
//! lights, and with two-sided lights under an equal-area octahedral sky; so does the light
//! BVH, whose probabilities depend on the shading point and pick single triangles.

mod common;

use common::*;
use glam::{Mat4, Vec3};
use lightpath::film::Film;
use lightpath::light::EnvImage;
use lightpath::scene::{LightDesc, LightSampler, SceneDesc, Strategy};
use lightpath::texture::{BitmapTexture, FilterType, Texture, UvTransform, WrapMode};
use std::sync::Arc;

/// A floor lit by a small, bright light high up (hard for BSDF sampling) and a large, dim one
/// close to the floor and tilted (hard for light sampling), seen from straight above so that
/// every pixel sees lit floor and each strategy finds every light often enough for its
/// variance estimate to be meaningful.
const SCENE: &str = r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world"><lookat origin="0, 4, 0" target="0, 0, 0" up="0, 0, -1"/></transform>
        <sampler type="independent"><integer name="sample_count" value="256"/></sampler>
        <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="32"/><rfilter type="box"/></film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><scale value="3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.6, 0.4"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="90"/><translate y="2"/></transform>
        <emitter type="area"><rgb name="radiance" value="20"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="60"/><scale value="1.5"/><translate x="-1" y="0.3" z="0.5"/></transform>
        <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf></bsdf>
        <emitter type="area"><rgb name="radiance" value="0.5, 1, 2"/></emitter>
    </shape>
</scene>"#;

fn render_with(strategy: Strategy) -> Film {
    render_with_sampler(SCENE, strategy, LightSampler::Uniform, 256)
}

fn render_with_sampler(scene: &str, strategy: Strategy, light_sampler: LightSampler, spp: u32) -> Film {
    render_desc_with(load_str(scene), strategy, light_sampler, spp)
}

fn render_desc_with(mut desc: SceneDesc, strategy: Strategy, light_sampler: LightSampler, spp: u32) -> Film {
    desc.sampler.spp = spp;
    desc.integrator.strategy = strategy;
    desc.integrator.light_sampler = light_sampler;
    desc.sampler.seed = 11;
    render_desc(desc).0
}

/// Mean over the image of the per-pixel variance of the mean.
fn mean_variance(f: &Film) -> f64 {
    f.pixels.iter().map(|p| p.variance().iter().sum::<f64>() / p.count as f64).sum::<f64>() / f.pixels.len() as f64
}

#[test]
fn strategies_agree_and_mis_has_least_variance() {
    assert_strategies_agree(SCENE);
}

/// The same with both lights' radiance a checkerboard (stretched 3:1 along u, so that a
/// swapped or mirrored uv changes the pattern): the radiance `sample_li` reads at a sampled
/// point and the one a BSDF ray reads where it hits the light are the same texel, or the
/// strategies disagree.
#[test]
fn strategies_agree_under_textured_lights() {
    let checker = |c0: &str, c1: &str| {
        format!(
            r#"<texture type="checkerboard" name="radiance"><rgb name="color0" value="{c0}"/><rgb name="color1" value="{c1}"/>
               <transform name="to_uv"><scale x="3" y="1"/></transform></texture>"#
        )
    };
    let scene = SCENE
        .replace(r#"<rgb name="radiance" value="20"/>"#, &checker("40", "2"))
        .replace(r#"<rgb name="radiance" value="0.5, 1, 2"/>"#, &checker("1, 2, 4", "0.05, 0.1, 0"));
    assert_eq!(scene.matches("checkerboard").count(), 2);
    assert_strategies_agree(&scene);
}

/// A light whose radiance is a texture of one colour renders as the untextured light, to
/// rounding, with the same random numbers: the texture is read at hits and at light samples,
/// and power-proportional light selection uses its average.
#[test]
fn constant_textured_lights_render_as_untextured() {
    let plain = load_str(SCENE);
    let mut textured = plain.clone();
    for s in &mut textured.shapes {
        if let Some(Texture::Constant(c)) = s.emission {
            let texels = [c.r, c.g, c.b].repeat(4);
            let b = BitmapTexture::new(2, 2, 3, texels, FilterType::Bilinear, WrapMode::Repeat, UvTransform::IDENTITY);
            s.emission = Some(Texture::Bitmap(Arc::new(b.unwrap())));
        }
    }
    assert_eq!(textured.shapes.iter().filter(|s| matches!(s.emission, Some(Texture::Bitmap(_)))).count(), 2);
    for strategy in [Strategy::Mis, Strategy::LightOnly, Strategy::BsdfOnly] {
        let a = render_desc_with(plain.clone(), strategy, LightSampler::Power, 16);
        let b = render_desc_with(textured.clone(), strategy, LightSampler::Power, 16);
        for (pa, pb) in a.pixels.iter().zip(&b.pixels) {
            for c in 0..3 {
                let (x, y) = (pa.mean()[c], pb.mean()[c]);
                assert!((x - y).abs() <= 1e-5 * x.abs().max(1e-3), "{strategy:?}: {x} vs {y}");
            }
        }
    }
}

/// Both lights emit from both faces (pbrt's `twosided`): the floor sees the front of part of
/// the tilted light and the back of the rest, and the camera its back. The scene is under an
/// equal-area octahedral sky (pbrt's `infinite` map), brighter toward +y. A back face's light
/// pdf, its emission found by BSDF rays, and the sky's pdf must enter both MIS weights alike.
#[test]
fn strategies_agree_with_two_sided_lights_and_an_equal_area_sky() {
    let mut desc = load_str(SCENE);
    for s in desc.shapes.iter_mut().filter(|s| s.emission.is_some()) {
        s.two_sided_emission = true;
    }
    let pixels = (0..64).map(|i| [0.05 + (i % 8) as f32 * 0.02, 0.1, if i / 8 < 4 { 0.3 } else { 0.02 }]).collect();
    desc.lights.push(LightDesc::EqualAreaEnvmap {
        image: Arc::new(EnvImage::new(8, 8, pixels).unwrap()),
        scale: 1.0,
        to_world: Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2),
        portal: None,
    });
    assert_desc_strategies_agree(desc, LightSampler::Uniform);
}

/// The same sky behind a pbrt-v4 portal above the floor, facing up (+y): the floor sees the
/// sky only through it, and light samples that miss it from the shading point carry nothing.
/// Light-only, BSDF-only and MIS must agree, which they would not if the masked emission
/// and the masked samples disagreed about which directions the portal lets through.
#[test]
fn strategies_agree_under_a_sky_behind_a_portal() {
    let mut desc = load_str(SCENE);
    let pixels = (0..64).map(|i| [0.05 + (i % 8) as f32 * 0.02, 0.1, if i / 8 < 4 { 0.3 } else { 0.02 }]).collect();
    let (p0, x, y) = (Vec3::new(-1.0, 1.5, 1.0), Vec3::new(3.0, 0.0, 0.0), Vec3::new(0.0, 0.0, -3.0));
    desc.lights.push(LightDesc::EqualAreaEnvmap {
        image: Arc::new(EnvImage::new(8, 8, pixels).unwrap()),
        scale: 4.0,
        to_world: Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2),
        portal: Some([p0, p0 + y, p0 + x + y, p0 + x]),
    });
    assert_desc_strategies_agree(desc, LightSampler::Uniform);
}

/// The light BVH's probabilities enter both MIS weights alike: the light it samples is a
/// triangle, picked by a bound that depends on the shading point and its normal, and the
/// weight of emission a BSDF ray finds must recompute that probability for the ray's origin.
/// Under the sky too (a light at infinity, picked beside the tree), with two-sided lights.
#[test]
fn strategies_agree_under_the_light_bvh() {
    assert_desc_strategies_agree(load_str(SCENE), LightSampler::Bvh);
    let mut desc = load_str(SCENE);
    for s in desc.shapes.iter_mut().filter(|s| s.emission.is_some()) {
        s.two_sided_emission = true;
    }
    desc.lights.push(LightDesc::Constant { radiance: lightpath::color::Rgb::new(0.05, 0.1, 0.2) });
    assert_desc_strategies_agree(desc, LightSampler::Bvh);
}

/// Light-only, BSDF-only and MIS renders of `scene` agree block by block within 4σ, and MIS
/// has the least variance.
fn assert_strategies_agree(scene: &str) {
    assert_desc_strategies_agree(load_str(scene), LightSampler::Uniform);
}

/// [`assert_strategies_agree`] for a scene description, lights picked by `light_sampler`.
fn assert_desc_strategies_agree(desc: SceneDesc, light_sampler: LightSampler) {
    let render = |strategy| render_desc_with(desc.clone(), strategy, light_sampler, 256);
    let mis = render(Strategy::Mis);
    let light = render(Strategy::LightOnly);
    let bsdf = render(Strategy::BsdfOnly);
    for (name, other) in [("light-only", &light), ("bsdf-only", &bsdf)] {
        let zs = block_z(&mis, other);
        let worst = zs.iter().fold(0f64, |m, z| m.max(z.abs()));
        assert!(worst < 4.0, "MIS vs {name}: a block differs by {worst}σ");
    }
    let (vm, vl, vb) = (mean_variance(&mis), mean_variance(&light), mean_variance(&bsdf));
    assert!(vm < vl && vm < vb, "variance: MIS {vm}, light-only {vl}, BSDF-only {vb}");
}

/// Picking lights by power instead of uniformly changes only the noise: the selection pmf
/// enters both the light-sample estimate and the MIS weight of emission found by BSDF rays,
/// so a pmf used inconsistently shows up here. The large light is dimmed tenfold, so the
/// power pmf is about 0.92 / 0.08 against the uniform 0.5 / 0.5. At 4096 spp, a MIS weight
/// that took the dim light's pmf as 0.5 instead (a pmf inconsistent with the sampling) is
/// caught.
#[test]
fn light_samplers_agree() {
    const SPP: u32 = 4096;
    let scene = SCENE.replace(r#"value="0.5, 1, 2""#, r#"value="0.05, 0.1, 0.2""#);
    assert_ne!(scene, SCENE);
    for strategy in [Strategy::Mis, Strategy::LightOnly] {
        let uniform = render_with_sampler(&scene, strategy, LightSampler::Uniform, SPP);
        let power = render_with_sampler(&scene, strategy, LightSampler::Power, SPP);
        let worst = block_z(&uniform, &power).iter().fold(0f64, |m, z| m.max(z.abs()));
        assert!(worst < 4.0, "{strategy:?}: power vs uniform light selection differ by {worst}σ in a block");
    }
}

/// The light BVH estimates the image the uniform rule does, with a point light and a spot
/// (delta lights, which only light sampling finds: a probability of zero where they do shine
/// would show as a dark block) beside the area lights, at 1024 spp, and with less variance,
/// which is what it is for; and with the tilted area light alone, one light whose two
/// triangles the tree still chooses between (so the choice needs its random number).
#[test]
fn light_bvh_agrees_with_uniform_selection() {
    let lights = r#"<emitter type="point"><point name="position" x="1" y="1.5" z="-1"/><rgb name="intensity" value="3, 2, 1"/></emitter>
        <emitter type="spot"><transform name="to_world"><lookat origin="-1, 2, -1" target="0, 0, 0" up="0, 0, 1"/></transform>
            <float name="cutoff_angle" value="25"/><rgb name="intensity" value="8"/></emitter>
    </scene>"#;
    let with_deltas = SCENE.replace("</scene>", lights);
    let one_light = SCENE.replace(r#"<emitter type="area"><rgb name="radiance" value="20"/></emitter>"#, "");
    assert!(with_deltas != SCENE && one_light != SCENE);
    for (name, scene, spp) in [("with point and spot lights", &with_deltas, 1024), ("one light", &one_light, 256)] {
        for strategy in [Strategy::Mis, Strategy::LightOnly] {
            let uniform = render_with_sampler(scene, strategy, LightSampler::Uniform, spp);
            let bvh = render_with_sampler(scene, strategy, LightSampler::Bvh, spp);
            let worst = block_z(&uniform, &bvh).iter().fold(0f64, |m, z| m.max(z.abs()));
            assert!(worst < 4.0, "{name}, {strategy:?}: BVH vs uniform light selection differ by {worst}σ in a block");
            if name != "one light" {
                let (vu, vb) = (mean_variance(&uniform), mean_variance(&bvh));
                assert!(vb < vu, "{strategy:?}: variance with the BVH {vb}, uniform {vu}");
            }
        }
    }
}

/// The comparison can fail: a 5% bias in one strategy is far outside 4σ.
#[test]
fn block_test_detects_a_bias() {
    let mis = render_with(Strategy::Mis);
    let mut biased = render_with(Strategy::LightOnly);
    for p in &mut biased.pixels {
        for c in 0..3 {
            p.sum[c] *= 1.05;
            p.sum_sq[c] *= 1.05 * 1.05;
        }
    }
    let worst = block_z(&mis, &biased).iter().fold(0f64, |m, z| m.max(z.abs()));
    assert!(worst > 4.0, "a 5% bias went unnoticed (worst block {worst}σ)");
}
