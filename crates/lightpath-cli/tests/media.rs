//! Participating media in renders, against closed forms and against each other: a lossless
//! medium in a white furnace renders 1, Beer–Lambert around the camera, the three estimator
//! strategies agree inside a medium, and the volumetric integrator passes masks as
//! index-matched boundaries (where the path tracer does not); the same for heterogeneous
//! (grid) media, which also render identically at any thread count. Their agreement with Mitsuba
//! 3's `volpath` is checked by `scripts/scenes_vs_mitsuba.py`.

mod common;

use common::*;
use lightpath::color::Rgb;
use lightpath::film::Film;
use lightpath::math::{Mat4, Vec3};
use lightpath::medium::grid::{Density, GridBorder, GridDensity, GridFilter, VolumeGrid};
use lightpath::medium::{Medium, MediumBoundary, Phase};
use lightpath::scene::{SamplerKind, SceneDesc, Strategy};
use std::sync::Arc;

/// A 16×16 view of a unit sphere in a constant environment of radiance 1, volumetric path
/// tracing with roulette from the first bounce; `shape` is the sphere's BSDF and medium.
fn furnace(shape: &str) -> String {
    format!(
        r#"<scene version="3.0.0">
    <integrator type="volpath"><integer name="max_depth" value="-1"/><integer name="rr_depth" value="1"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, -4" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/><rfilter type="box"/></film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
    <shape type="sphere"><float name="radius" value="1"/>{shape}</shape>
</scene>"#
    )
}

/// A medium that scatters all it stops (albedo 1), with chromatic extinction.
const LOSSLESS: &str = r#"<medium name="interior" type="homogeneous">
    <rgb name="sigma_t" value="1, 0.4, 0.1"/><float name="scale" value="3"/><float name="albedo" value="1"/>
    <phase type="hg"><float name="g" value="0.5"/></phase>
</medium>"#;

/// Light is neither made nor lost inside a lossless medium, behind an index-matched boundary, a
/// glass one, or a half-opaque white (two-sided) mask that shadow rays pass: every pixel is 1, with
/// the independent and the default sampler. (Free flights that divided by the picked
/// channel's density alone, or shadow rays that skipped a boundary's transmittance, would
/// not be 1.)
#[test]
fn lossless_media_in_a_white_furnace_render_one() {
    let boundaries = [
        r#"<bsdf type="null"/>"#,
        r#"<bsdf type="dielectric"><float name="int_ior" value="1.5"/></bsdf>"#,
        r#"<bsdf type="mask"><float name="opacity" value="0.5"/>
            <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="1"/></bsdf></bsdf>
        </bsdf>"#,
    ];
    for boundary in boundaries {
        for kind in [SamplerKind::Independent, SamplerKind::ZSobol] {
            let mut desc = load_str(&furnace(&format!("{boundary}{LOSSLESS}")));
            (desc.sampler.kind, desc.sampler.spp) = (kind, 256);
            let (film, stats) = render_desc(desc);
            assert_eq!(stats.nan_samples, 0, "{boundary} {kind:?}");
            assert_blocks_are_one(&film);
        }
    }
}

/// Each 4×4 block's mean within the Šidák-corrected two-sided bound (α = 0.01 over all
/// block-channels) of 1, by the standard error its pixels' own variances give. Blocks, not
/// pixels: a pixel's 256 samples of a skewed estimator (rare large weights of the most
/// extinct channel) leave its sample variance too unreliable for a per-pixel z-test, and a
/// variance pooled over the image would take the background's exact pixels for the sphere's.
fn assert_blocks_are_one(film: &Film) {
    let (w, b) = (film.width as usize, 4);
    let blocks = (w / b) * (film.height as usize / b);
    let alpha = sidak(0.01, 3 * blocks);
    for by in 0..film.height as usize / b {
        for bx in 0..w / b {
            for c in 0..3 {
                let (mut sum, mut var) = (0.0, 0.0);
                for y in by * b..(by + 1) * b {
                    for x in bx * b..(bx + 1) * b {
                        let p = &film.pixels[y * w + x];
                        sum += p.mean()[c];
                        var += p.variance()[c] / p.count as f64;
                    }
                }
                let n = (b * b) as f64;
                let (mean, se) = (sum / n, var.sqrt() / n);
                // A zero-variance estimator (a smooth dielectric's paths each carry exactly 1)
                // differs from its value only by rounding.
                if se < 1e-6 {
                    assert!((mean - 1.0).abs() < 1e-5, "block ({bx}, {by}) channel {c}: {mean} exactly");
                } else {
                    let z = (mean - 1.0) / se;
                    assert!(p_value(z) > alpha, "block ({bx}, {by}) channel {c}: {mean} ± {se} (z = {z})");
                }
            }
        }
    }
}

/// The furnace test can fail: a medium that absorbs a tenth of what it stops is darker,
/// most in red, the channel that scatters most often (optical depth 3 per unit).
#[test]
fn a_lossy_medium_fails_the_furnace() {
    let lossy = LOSSLESS.replace(r#"name="albedo" value="1""#, r#"name="albedo" value="0.9""#);
    let (film, _) = render_desc(load_str(&furnace(&format!(r#"<bsdf type="null"/>{lossy}"#))));
    let result = std::panic::catch_unwind(|| assert_blocks_are_one(&film));
    assert!(result.is_err(), "a lossy medium passed the furnace test");
}

/// An orthographic camera inside a medium looks along z at an emitter of radiance 2 whose
/// plane is 2.99 from its near plane, where its rays start. With albedo 0 the image is exactly
/// L·exp(−σ_t·2.99) per channel; with albedo 0.6 and paths of one segment (emitters only) the
/// scattered light is cut, and the free-flight estimator must average to the same value.
#[test]
fn beer_lambert_around_the_camera() {
    let scene = |albedo: f32| {
        format!(
            r#"<scene version="3.0.0">
    <integrator type="volpath"><integer name="max_depth" value="1"/></integrator>
    <medium type="homogeneous" id="fog">
        <rgb name="sigma_t" value="0.2, 0.5, 1"/><float name="albedo" value="{albedo}"/>
    </medium>
    <sensor type="orthographic">
        <float name="near_clip" value="0.01"/>
        <transform name="to_world"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="256"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film>
        <ref id="fog"/>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><scale value="10"/></transform>
        <emitter type="area"><rgb name="radiance" value="2"/></emitter>
    </shape>
</scene>"#
        )
    };
    let expected = |c: usize| 2.0 * (-[0.2f64, 0.5, 1.0][c] * 2.99).exp();
    let (film, _) = render_desc(load_str(&scene(0.0)));
    for p in &film.pixels {
        for c in 0..3 {
            assert!((p.mean()[c] - expected(c)).abs() < 1e-4 * expected(c), "{:?}", p.mean());
        }
    }
    let (film, _) = render_desc(load_str(&scene(0.6)));
    assert!(film.pixels.iter().any(|p| p.variance()[0] > 0.0), "free flights were sampled");
    let film = Film { pixels: film.pixels, ..film };
    for c in 0..3 {
        let mean = film.pixels.iter().map(|p| p.mean()[c]).sum::<f64>() / film.pixels.len() as f64;
        let var = film.pixels.iter().map(|p| p.variance()[c] / p.count as f64).sum::<f64>()
            / (film.pixels.len() as f64).powi(2);
        let z = (mean - expected(c)) / var.sqrt();
        assert!(z.abs() < 4.0, "channel {c}: {mean} against {} (z = {z})", expected(c));
    }
}

/// A lit floor under a fog ball, with a camera looking through the fog: light sampling
/// only, phase and BSDF sampling only, and their MIS combination estimate the same image.
const FOG: &str = r#"<scene version="3.0.0">
    <integrator type="volpath"><integer name="max_depth" value="6"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="35"/>
        <transform name="to_world"><lookat origin="0, 1.2, 5" target="0, 0.7, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="32"/><rfilter type="box"/></film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.5"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="1.5"/><rotate x="1" angle="90"/><translate y="3"/></transform>
        <emitter type="area"><rgb name="radiance" value="3"/></emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.9" z="0"/><float name="radius" value="0.8"/>
        <bsdf type="null"/>
        <medium name="interior" type="homogeneous">
            <rgb name="sigma_t" value="1, 0.5, 0.25"/><float name="scale" value="2"/>
            <rgb name="albedo" value="0.9, 0.7, 0.5"/>
            <phase type="hg"><float name="g" value="0.4"/></phase>
        </medium>
    </shape>
</scene>"#;

fn render_with(desc: &SceneDesc, strategy: Strategy, spp: u32) -> Film {
    let mut desc = desc.clone();
    desc.integrator.strategy = strategy;
    desc.sampler.spp = spp;
    render_desc(desc).0
}

/// The largest |z| over the 8×8 blocks of two renders' difference.
fn worst_block(a: &Film, b: &Film) -> f64 {
    block_z(a, b).iter().fold(0f64, |m, z| m.max(z.abs()))
}

/// Next-event estimation from medium vertices (shadow rays through the boundary and the
/// medium) and phase sampling are each unbiased, and MIS weights that sum to one over them.
#[test]
fn strategies_agree_inside_a_medium() {
    let desc = load_str(FOG);
    let mis = render_with(&desc, Strategy::Mis, 256);
    for strategy in [Strategy::LightOnly, Strategy::BsdfOnly] {
        let other = render_with(&desc, strategy, 256);
        let worst = worst_block(&mis, &other);
        assert!(worst < 4.0, "MIS vs {strategy:?}: a block differs by {worst}σ");
    }
}

/// A null plane between the floor and the light: the volumetric integrator passes it as an
/// index-matched boundary (no depth, shadow rays through), so with direct light only
/// (`max_depth` 2) the image is the one without the plane; Mitsuba's `path`, which counts it
/// as a bounce and whose shadow rays it blocks, leaves the floor under it unlit.
#[test]
fn volumetric_integrator_passes_masks_as_boundaries() {
    let scene = |integrator: &str, plane: bool| {
        let plane = if plane {
            r#"<shape type="rectangle">
                <transform name="to_world"><scale value="4"/><rotate x="1" angle="90"/><translate y="1.5"/></transform>
                <bsdf type="null"/>
            </shape>"#
        } else {
            ""
        };
        load_str(&format!(
            r#"<scene version="3.0.0">
    <integrator type="{integrator}"><integer name="max_depth" value="2"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="60"/>
        <transform name="to_world"><lookat origin="0, 4, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/><rfilter type="box"/></film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/><translate y="3"/></transform>
        <emitter type="area"><rgb name="radiance" value="10"/></emitter>
    </shape>
    {plane}
</scene>"#
        ))
    };
    let render = |d: SceneDesc| render_with(&d, Strategy::Mis, 256);
    let bare = render(scene("volpath", false));
    let through = render(scene("volpath", true));
    let worst = worst_block(&bare, &through);
    assert!(worst < 4.0, "volpath: the null plane changed a block by {worst}σ");
    let blocked = render(scene("path", true));
    let floor = |f: &Film| f.pixels.iter().map(|p| p.mean()[1]).sum::<f64>();
    assert!(floor(&blocked) < 0.5 * floor(&bare), "path: {} against {}", floor(&blocked), floor(&bare));
}

/// A half-opaque diffuse mask (reflectance 0.8) in front of nothing, lit along its normal by a
/// directional light of irradiance 2: each camera sample's light sample at the mask adds
/// 0.5·0.8/π·2 = 0.25465 whatever lobe the path samples next. Mitsuba's `volpath` keeps that
/// light (Mitsuba 3.9.1 renders 0.25465); its `path` discards it for the paths that pass the
/// mask and escape (`valid_ray`), half of them (Mitsuba: 0.12670).
#[test]
fn volumetric_integrator_keeps_the_light_of_paths_through_masks() {
    let scene = |integrator: &str| {
        load_str(&format!(
            r#"<scene version="3.0.0">
    <integrator type="{integrator}"/>
    <sensor type="orthographic">
        <transform name="to_world"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/><rfilter type="box"/></film>
        <sampler type="independent"><integer name="sample_count" value="256"/></sampler>
    </sensor>
    <emitter type="directional"><vector name="direction" value="0, 0, -1"/><rgb name="irradiance" value="2"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="5"/></transform>
        <bsdf type="mask"><float name="opacity" value="0.5"/><bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf></bsdf>
    </shape>
</scene>"#
        ))
    };
    let lit = 0.4 / std::f64::consts::PI * 2.0;
    let (film, _) = render_desc(scene("volpath"));
    for p in &film.pixels {
        assert!((p.mean()[0] - lit).abs() < 1e-5 * lit, "volpath: {:?}", p.mean());
    }
    let (film, _) = render_desc(scene("path"));
    assert_pixels_equal(&film, |_| lit / 2.0, StdError::Pooled);
}

/// A grid of `n`³ samples over the box `lo`–`lo + size`, `channels` per sample, varying
/// smoothly over [0, 1.5] and fading to 0 at the faces, or `value` everywhere in the box
/// (its samples clamped to the faces) if given.
fn grid(n: usize, channels: usize, lo: Vec3, size: f32, value: Option<f32>) -> VolumeGrid {
    let data = (0..n * n * n * channels)
        .map(|i| {
            let (c, v) = ((i % channels) as f32, i / channels);
            let (x, y, z) = ((v % n) as f32, (v / n % n) as f32, (v / (n * n)) as f32);
            value.unwrap_or((0.75 + 0.75 * (1.3 * x + c).sin() * (0.7 * y).cos() * (0.9 * (z + c)).sin()).max(0.0))
        })
        .collect();
    let to_world = Mat4::from_translation(lo) * Mat4::from_scale(Vec3::splat(size));
    let border = if value.is_some() { GridBorder::Clamp } else { GridBorder::Zero };
    VolumeGrid::new([n; 3], channels, data, to_world, GridFilter::Trilinear, border).unwrap()
}

/// The scene with the medium of its (first) medium-bounding shape replaced by `medium`.
fn with_interior(mut desc: SceneDesc, medium: Medium) -> SceneDesc {
    let shape = desc.shapes.iter_mut().find(|s| s.media != MediumBoundary::None).expect("a shape bounds a medium");
    shape.media = MediumBoundary::Interface { inside: Some(medium), outside: None };
    desc
}

fn heterogeneous(sigma_a: Rgb, sigma_s: Rgb, density: Density) -> Medium {
    Medium {
        density: Some(Arc::new(GridDensity::new(density).unwrap())),
        ..Medium::homogeneous(sigma_a, sigma_s, Phase::HenyeyGreenstein { g: 0.5 })
    }
}

/// Lossless heterogeneous media (chromatic density grids, an albedo grid of 1, coefficient
/// grids without absorption) in the white furnace: every block is 1, with both samplers;
/// delta tracking's null collisions and ratio tracking's shadow rays lose nothing. A grid
/// medium that absorbs a tenth of what it stops fails.
#[test]
fn lossless_grid_media_in_a_white_furnace_render_one() {
    let (lo, sigma_s) = (Vec3::splat(-1.0), Rgb::new(3.0, 1.2, 0.3));
    let media = [
        heterogeneous(Rgb::BLACK, sigma_s, Density::Scaled(grid(6, 3, lo, 2.0, None))),
        heterogeneous(
            Rgb::splat(3.0),
            Rgb::splat(3.0),
            Density::Albedo { extinction: grid(5, 1, lo, 2.0, None), albedo: grid(2, 1, lo, 2.0, Some(1.0)) },
        ),
        heterogeneous(
            Rgb::splat(2.0),
            Rgb::splat(2.0),
            Density::Coefficients { absorption: grid(2, 1, lo, 2.0, Some(0.0)), scattering: grid(4, 3, lo, 2.0, None) },
        ),
    ];
    let boundary = load_str(&furnace(&format!(r#"<bsdf type="null"/>{LOSSLESS}"#)));
    for (i, medium) in media.into_iter().enumerate() {
        for kind in [SamplerKind::Independent, SamplerKind::ZSobol] {
            let mut desc = with_interior(boundary.clone(), medium.clone());
            (desc.sampler.kind, desc.sampler.spp) = (kind, 256);
            let (film, stats) = render_desc(desc);
            assert_eq!(stats.nan_samples, 0, "medium {i} {kind:?}");
            assert_blocks_are_one(&film);
        }
    }
    let lossy = heterogeneous(sigma_s * 0.1, sigma_s, Density::Scaled(grid(6, 3, lo, 2.0, None)));
    let (film, _) = render_desc(with_interior(boundary, lossy));
    assert!(std::panic::catch_unwind(|| assert_blocks_are_one(&film)).is_err(), "a lossy grid medium passed");
}

/// The fog ball of `strategies_agree_inside_a_medium` made heterogeneous (a chromatic
/// density grid over the ball's cube).
fn grid_fog() -> SceneDesc {
    let fog = heterogeneous(
        Rgb::new(0.2, 0.3, 0.25),
        Rgb::new(1.8, 0.7, 0.25),
        Density::Scaled(grid(8, 3, Vec3::new(-0.8, 0.1, -0.8), 1.6, None)),
    );
    with_interior(load_str(FOG), fog)
}

/// Next-event estimation with ratio-tracked shadow rays and phase sampling from delta-
/// tracked scattering points are each unbiased in a heterogeneous medium, and MIS combines
/// them: the three strategies' images agree by 8×8 blocks.
#[test]
fn strategies_agree_inside_a_grid_medium() {
    let desc = grid_fog();
    let mis = render_with(&desc, Strategy::Mis, 256);
    for strategy in [Strategy::LightOnly, Strategy::BsdfOnly] {
        let worst = worst_block(&mis, &render_with(&desc, strategy, 256));
        assert!(worst < 4.0, "MIS vs {strategy:?}: a block differs by {worst}σ");
    }
}

/// Tracking draws from each pixel sample's own generator: the image is bit-identical with
/// one, two and three threads.
#[test]
fn grid_media_render_identically_at_any_thread_count() {
    let mut desc = grid_fog();
    (desc.film.width, desc.film.height, desc.sampler.spp) = (20, 16, 8);
    let scene = lightpath::scene::Scene::new(desc).unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let (film, _) = pool
            .install(|| lightpath::render::render(&scene, &|| {}, &std::sync::atomic::AtomicBool::new(false)))
            .unwrap();
        film.pixels.iter().map(|p| (p.sum, p.sum_sq, p.count)).collect::<Vec<_>>()
    };
    let one = run(1);
    assert!(one == run(2) && one == run(3));
}

/// Kirchhoff's law in the white furnace: a medium that absorbs (albedo < 1) but emits
/// Le = 1, the environment's radiance, per unit absorption leaves every pixel at 1
/// (σ_a·Le replaces what absorption takes), homogeneous (its emission integrated exactly)
/// or heterogeneous (gathered at tracking's tentative collisions). Without the emission the
/// image is darker.
#[test]
fn emitting_media_in_equilibrium_render_one() {
    let (sigma_a, sigma_s) = (Rgb::new(1.2, 0.3, 0.6), Rgb::new(1.5, 0.9, 0.1));
    let boundary = load_str(&furnace(&format!(r#"<bsdf type="null"/>{LOSSLESS}"#)));
    let media = [
        Medium::homogeneous(sigma_a, sigma_s, Phase::HenyeyGreenstein { g: 0.3 }),
        heterogeneous(sigma_a, sigma_s, Density::Scaled(grid(6, 3, Vec3::splat(-1.0), 2.0, None))),
    ];
    for medium in media {
        let glowing = Medium { emission: Rgb::WHITE, ..medium.clone() };
        for kind in [SamplerKind::Independent, SamplerKind::ZSobol] {
            let mut desc = with_interior(boundary.clone(), glowing.clone());
            (desc.sampler.kind, desc.sampler.spp) = (kind, 256);
            assert_blocks_are_one(&render_desc(desc).0);
        }
        let (film, _) = render_desc(with_interior(boundary.clone(), medium));
        assert!(std::panic::catch_unwind(|| assert_blocks_are_one(&film)).is_err(), "no emission, yet 1");
    }
}

/// pbrt's dielectrics and its `subsurface` material (the volumetric path tracer walking
/// through the medium behind a dielectric boundary) in a white furnace: smooth glass, and a
/// lossless (σ_a = 0) subsurface medium behind it, render 1 (rough interfaces lose the light
/// that single-scattering microfacets do); an absorbing medium does not. (Glass mirrored onto the back, as pbrt's reflection models are, rendered 0.23: light
/// leaving refracted as if entering again.)
#[test]
fn pbrt_glass_and_subsurface_in_a_white_furnace() {
    let dir = std::env::temp_dir().join(format!("lightpath-sss-furnace-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = |material: &str| {
        let path = dir.join("furnace.pbrt");
        std::fs::write(
            &path,
            format!(
                r#"LookAt 0 0 -4  0 0 0  0 1 0
Camera "perspective" "float fov" 40
Sampler "independent" "integer pixelsamples" 256
Film "rgb" "integer xresolution" 16 "integer yresolution" 16
PixelFilter "box"
Integrator "volpath" "integer maxdepth" 100000
WorldBegin
LightSource "infinite" "rgb L" [1 1 1]
Material {material}
Shape "sphere" "float radius" 1
"#
            ),
        )
        .unwrap();
        load(&path, &[])
    };
    let lossless = r#""subsurface" "rgb sigma_a" [0 0 0] "rgb sigma_s" [1 0.4 0.1] "float scale" 3 "float g" 0.5"#;
    for material in [
        r#""dielectric""#.to_string(),
        r#""dielectric" "float eta" 1.2"#.to_string(),
        lossless.to_string(),
        format!(r#"{lossless} "float eta" 1.5"#),
    ] {
        let (film, stats) = render_desc(scene(&material));
        assert_eq!(stats.nan_samples, 0, "{material}");
        assert_blocks_are_one(&film);
    }
    let (film, _) =
        render_desc(scene(r#""subsurface" "rgb sigma_a" [0.1 0.1 0.1] "rgb sigma_s" [1 0.4 0.1] "float scale" 3"#));
    assert!(std::panic::catch_unwind(|| assert_blocks_are_one(&film)).is_err(), "an absorbing medium rendered 1");
}

fn nanovdb_data(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../lightpath-scene/tests/data/nanovdb").join(name)
}

/// A lossless sparse (NanoVDB) medium in the white furnace renders 1: the density grid of the
/// reader's fixture (leaves, a dense tile of density 2, a large tile of 0.25, under a rotated
/// map) shrunk into the sphere, with chromatic scattering, so that tracking runs against the
/// majorant cells built from its bricks and tiles. Half absorbed instead fails.
#[test]
fn lossless_sparse_media_in_a_white_furnace_render_one() {
    let path = nanovdb_data("sparse_zip.nvdb");
    let place = glam::DMat4::from_scale(glam::DVec3::splat(0.12))
        * glam::DMat4::from_translation(glam::DVec3::new(-7.0, 0.5, -0.2));
    let loc = lightpath_scene::Location::file(&path);
    let nano = lightpath_scene::nanovdb::read_grids(&path, &["density"], place, &loc).unwrap().pop().flatten().unwrap();
    let (lo, hi) = nano.world_box;
    let box_to_world = (place * glam::DMat4::from_translation(lo) * glam::DMat4::from_scale(hi - lo)).as_mat4();
    let density = || Density::sparse(nano.grid.clone(), box_to_world).unwrap();
    let sigma_s = Rgb::new(12.0, 4.8, 1.2);
    let boundary = load_str(&furnace(&format!(r#"<bsdf type="null"/>{LOSSLESS}"#)));
    for kind in [SamplerKind::Independent, SamplerKind::ZSobol] {
        let mut desc = with_interior(boundary.clone(), heterogeneous(Rgb::BLACK, sigma_s, density()));
        (desc.sampler.kind, desc.sampler.spp) = (kind, 256);
        let (film, stats) = render_desc(desc);
        assert_eq!(stats.nan_samples, 0, "{kind:?}");
        assert_blocks_are_one(&film);
    }
    let lossy = heterogeneous(sigma_s, sigma_s, density());
    let (film, _) = render_desc(with_interior(boundary, lossy));
    assert!(std::panic::catch_unwind(|| assert_blocks_are_one(&film)).is_err(), "a lossy sparse medium passed");
}

/// pbrt's `nanovdb` medium and its `uniformgrid` with the same samples (the fixture's 6 × 5 × 4
/// voxels, zero on the outside, at the uniformgrid's cell centres; the generator wrote both)
/// render alike, 8×8 block by block within 4σ: the two grids' lookups, boxes and majorants
/// are independent code.
#[test]
fn nanovdb_and_uniformgrid_media_render_alike() {
    let uniform = std::fs::read_to_string(nanovdb_data("small_uniformgrid.txt")).unwrap();
    let dir = std::env::temp_dir().join(format!("lightpath-nvdb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = |medium: &str| {
        format!(
            r#"Integrator "volpath" "integer maxdepth" 8
LookAt 0.95 0.75 -1.2  0.95 0.75 0.25  0 1 0
Camera "perspective" "float fov" 22
Sampler "independent" "integer pixelsamples" 256
Film "rgb" "integer xresolution" 32 "integer yresolution" 32 "string filename" "x.exr"
Identity
MakeNamedMedium "smoke" "rgb sigma_a" [0.5 1 2] "rgb sigma_s" [4 3 2] "float g" 0.3 {medium}
WorldBegin
LightSource "infinite" "rgb L" [1 1 1]
LightSource "distant" "point3 from" [1 2 -1] "point3 to" [0 0 0] "rgb L" [3 3 3]
AttributeBegin
MediumInterface "smoke" ""
Material "interface"
Translate 0.95 0.75 0.3
Shape "sphere" "float radius" 1
AttributeEnd"#
        )
    };
    let nano = format!(r#""string type" "nanovdb" "string filename" "{}""#, nanovdb_data("small.nvdb").display());
    let grid = format!(r#""string type" "uniformgrid" {uniform}"#);
    let render = |name: &str, medium: &str| {
        let path = dir.join(name);
        std::fs::write(&path, scene(medium)).unwrap();
        render_desc(load(&path, &[])).0
    };
    let (a, b) = (render("nano.pbrt", &nano), render("grid.pbrt", &grid));
    let zs = block_z(&a, &b);
    let worst = zs.iter().fold(0f64, |m, z| m.max(z.abs()));
    assert!(worst < 4.0, "a block differs by {worst}σ");
    // The medium is there: darker than the sky behind it at the image's centre.
    let centre = &a.pixels[16 * 32 + 16];
    assert!(centre.mean()[0] < 0.9, "{:?}", centre.mean());
}

/// Kirchhoff's law for emission by temperature: an absorbing sparse medium whose temperature
/// grid makes it emit Le = 1 per unit absorption (a table of white, the grid hot everywhere
/// it is dense) in the white furnace renders 1; with the grid cold (below pbrt's 100 K
/// cut-off) it is darker.
#[test]
fn emission_by_temperature_in_equilibrium_renders_one() {
    use lightpath::medium::sparse::{SparseGrid, Tile};
    // Density 1.5 over the cube [−0.5, 0.5]³ (a tile of 128³ voxels of 1/128) inside the
    // unit sphere; the temperature's tile is twice as wide, so that it is hot wherever the
    // density, fading over its last voxel, is not zero.
    let to_world = Mat4::from_translation(Vec3::splat(-0.5)) * Mat4::from_scale(Vec3::splat(1.0 / 128.0));
    let sparse = |value: f32, log2_size: u32| {
        SparseGrid::new(to_world, 0.0, vec![], &[Tile { origin: [0; 3], log2_size, value }]).unwrap()
    };
    let (sigma_a, sigma_s) = (Rgb::new(1.2, 0.6, 2.0), Rgb::new(0.5, 0.9, 0.1));
    let boundary = load_str(&furnace(&format!(r#"<bsdf type="null"/>{LOSSLESS}"#)));
    let medium = |kelvin: f32| {
        let box_to_world = to_world * Mat4::from_scale(Vec3::splat(128.0));
        let density = GridDensity::new(Density::sparse(sparse(1.5, 7), box_to_world).unwrap())
            .unwrap()
            .with_temperature(lightpath::medium::grid::Temperature {
                grid: sparse(kelvin, 8),
                offset: 0.0,
                scale: 1.0,
                table: vec![Rgb::WHITE; 4],
                first: 100.0,
                step: 1000.0,
            });
        Medium {
            density: Some(Arc::new(density)),
            ..Medium::homogeneous(sigma_a, sigma_s, Phase::HenyeyGreenstein { g: 0.3 })
        }
    };
    for kind in [SamplerKind::Independent, SamplerKind::ZSobol] {
        let mut desc = with_interior(boundary.clone(), medium(2000.0));
        (desc.sampler.kind, desc.sampler.spp) = (kind, 256);
        assert_blocks_are_one(&render_desc(desc).0);
    }
    let (film, _) = render_desc(with_interior(boundary, medium(90.0)));
    assert!(std::panic::catch_unwind(|| assert_blocks_are_one(&film)).is_err(), "no emission, yet 1");
}
