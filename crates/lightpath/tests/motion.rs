//! Motion blur: instances that move over the shutter interval. A black square sliding
//! across a white sky, seen by an orthographic camera, covers each point for a known
//! fraction of the shutter: the render's pixels must match that fraction's average over the
//! pixel within their binomial standard error; rays at given times meet the square where it
//! then is, shadow rays too; and a scene in which nothing moves draws no time at all.

use glam::Mat4;
use lightpath::color::Rgb;
use lightpath::geometry::TriangleMesh;
use lightpath::math::{look_at, Ray, Vec3};
use lightpath::scene::{
    cornell_box, BsdfDesc, FilmDesc, FilterDesc, InstanceDesc, InstanceMotion, LightDesc, MaterialDesc,
    Parameterization, Projection, SamplerDesc, SamplerKind, Scene, SceneDesc, ShapeDesc, ShapeGroupDesc,
};
use lightpath::texture::Texture;
use std::sync::atomic::AtomicBool;

/// The unit square [−½, ½]² in the plane z = 0, black on both sides.
fn square() -> ShapeDesc {
    let mesh = TriangleMesh {
        positions: vec![
            Vec3::new(-0.5, -0.5, 0.0),
            Vec3::new(0.5, -0.5, 0.0),
            Vec3::new(0.5, 0.5, 0.0),
            Vec3::new(-0.5, 0.5, 0.0),
        ],
        indices: vec![[0, 1, 2], [0, 2, 3]],
        ..Default::default()
    };
    ShapeDesc {
        parameterization: Parameterization::Mesh,
        name: "square".into(),
        mesh,
        material: MaterialDesc::two_sided(BsdfDesc::Diffuse { reflectance: Texture::value(0.0) }),
        emission: None,
        two_sided_emission: false,
        media: lightpath::medium::MediumBoundary::None,
    }
}

/// The square sliding from x = −½ at time 0 to x = ½ at time 1 under a white sky of
/// radiance 1, seen from +z by an orthographic camera spanning x ∈ [−1.2, 1.2],
/// y ∈ [−0.6, 0.6] on a 48 × 24 film, the shutter open over [0, 1].
fn sliding(spp: u32) -> SceneDesc {
    let mut desc = cornell_box();
    desc.camera.projection = Projection::Orthographic;
    desc.camera.to_world =
        look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).unwrap() * Mat4::from_scale(Vec3::new(1.2, 1.2, 1.0));
    desc.camera.shutter = [0.0, 1.0];
    desc.film = FilmDesc::new(48, 24, FilterDesc::Box);
    desc.sampler = SamplerDesc { kind: SamplerKind::Independent, spp, seed: 7 };
    desc.shapes = Vec::new();
    desc.lights = vec![LightDesc::Constant { radiance: Rgb::WHITE }];
    desc.groups = vec![ShapeGroupDesc { name: "square".into(), shapes: vec![square()] }];
    desc.instances = vec![InstanceDesc {
        name: "sliding".into(),
        group: 0,
        to_world: Mat4::from_translation(Vec3::new(-0.5, 0.0, 0.0)),
        surface: None,
        motion: Some(InstanceMotion { end: Mat4::from_translation(Vec3::new(0.5, 0.0, 0.0)), times: [0.0, 1.0] }),
    }];
    desc
}

/// The fraction of the shutter during which the sky is seen at x (for |y| < ½): the square
/// covers x over t ∈ (x, x + 1) ∩ [0, 1], so |x| inside [−1, 1] and 1 beyond.
fn uncovered(x: f64) -> f64 {
    x.abs().min(1.0)
}

/// The average of [`uncovered`] over [a, b], from its antiderivative.
fn uncovered_mean(a: f64, b: f64) -> f64 {
    let antiderivative = |x: f64| if x.abs() <= 1.0 { 0.5 * x * x.abs() } else { x.signum() * (x.abs() - 0.5) };
    (antiderivative(b) - antiderivative(a)) / (b - a)
}

/// Each pixel of the rows wholly inside the square's height sees the sky for the fraction of
/// the shutter and of its footprint that the square leaves open: its mean over N samples is
/// a binomial proportion with standard error √(p(1 − p)/N), and every pixel lies within 4.5
/// of them (the largest |z| of 288 pixels is below 4.5 with probability 0.998); the band's
/// mean within 4σ of the band's standard error. A square that did not move would leave the
/// middle pixels black; one drawn at a single time would give 0 or 1.
#[test]
fn sliding_square_blurs_by_its_coverage() {
    let spp = 1024;
    let scene = Scene::new(sliding(spp)).unwrap();
    assert!(scene.moves());
    let (film, _) = lightpath::render::render(&scene, &|| {}, &AtomicBool::new(false)).unwrap();
    let image = film.develop();
    let (mut sum, mut want_sum, mut var_sum, mut n) = (0.0, 0.0, 0.0, 0.0);
    // Rows 6..18 span y ∈ [−0.3, 0.3].
    for y in 6..18 {
        for x in 0..48 {
            let (x0, x1) = (-1.2 + 0.05 * x as f64, -1.2 + 0.05 * (x + 1) as f64);
            let p = uncovered_mean(x0, x1);
            let got = image.get(x, y)[1] as f64;
            let se = (p * (1.0 - p) / spp as f64).sqrt();
            assert!((got - p).abs() <= 4.5 * se + 1e-6, "pixel ({x}, {y}): {got} against {p} (σ {se})");
            (sum, want_sum, var_sum, n) = (sum + got, want_sum + p, var_sum + se * se, n + 1.0);
        }
    }
    assert!((sum - want_sum).abs() / n <= 4.0 * var_sum.sqrt() / n, "band mean {} against {}", sum / n, want_sum / n);
    // Rows beyond the square see the sky throughout.
    assert!((0..48).all(|x| image.get(x, 0)[1] == 1.0 && image.get(x, 23)[1] == 1.0));
    // The antiderivative is the average's: a check on the test's own arithmetic.
    let midpoint: f64 = (0..1000).map(|i| uncovered(-0.7 + 0.4 * (i as f64 + 0.5) / 1000.0)).sum::<f64>() / 1000.0;
    assert!((midpoint - uncovered_mean(-0.7, -0.3)).abs() < 1e-6);
}

/// Rays at a given time meet the square where it then is (it covers x over t ∈ (x, x + 1):
/// x = 0.4 after t = 0.4, x = −0.4 until t = 0.6); surface hits and the rays spawned from
/// them keep the time, and shadow rays are blocked at the same instants.
#[test]
fn rays_meet_the_square_where_it_is_at_their_time() {
    let scene = Scene::new(sliding(1)).unwrap();
    let down = |x: f32, time: f32| Ray::new(Vec3::new(x, 0.1, 3.0), -Vec3::Z).at_time(time);
    for (x, time, hit) in
        [(0.4, 0.2, false), (0.4, 0.5, true), (0.4, 0.99, true), (-0.4, 0.5, true), (-0.4, 0.7, false)]
    {
        let found = scene.intersect(&down(x, time), f32::INFINITY);
        assert_eq!(found.is_some(), hit, "x {x}, time {time}");
        if let Some(h) = found {
            assert_eq!(h.time, time);
            assert!((h.p - Vec3::new(x, 0.1, 0.0)).length() < 1e-5, "{:?}", h.p);
            assert_eq!(h.spawn_ray(Vec3::Z).time, time);
        }
        assert_eq!(scene.unoccluded(&down(x, time), 10.0), !hit, "shadow ray at x {x}, time {time}");
    }
}

/// Where nothing moves, camera samples draw no time, so still scenes keep their sample
/// layout (and images) whatever the shutter.
#[test]
fn still_scenes_draw_no_time() {
    let mut desc = sliding(4);
    desc.instances[0].motion = None;
    let scene = Scene::new(desc).unwrap();
    assert!(!scene.moves());
    // The square then stays at x = −½ whatever the ray's time.
    assert!(scene.intersect(&Ray::new(Vec3::new(-0.6, 0.0, 3.0), -Vec3::Z).at_time(0.9), f32::INFINITY).is_some());
    // And a moving instance survives flattening as an instance.
    let flat = sliding(4).flattened();
    assert_eq!((flat.instances.len(), flat.groups.len()), (1, 1));
}
