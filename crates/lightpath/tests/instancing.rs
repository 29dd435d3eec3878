//! The two-level BVH against the one-level BVH over the same scene flattened into world-space
//! copies ([`SceneDesc::flattened`]): the same hits with the same shading data, the same
//! occlusion, the same rendered image, for instances that rotate, scale non-uniformly, mirror
//! and translate a group of shapes with normals, uvs, tangents and an analytic sphere; and the
//! group's geometry is stored once.

use glam::{Mat4, Quat, Vec4};
use lightpath::color::Rgb;
use lightpath::geometry::{SurfaceHit, TriangleMesh};
use lightpath::math::{Ray, Vec2, Vec3};
use lightpath::sampler::Pcg32;
use lightpath::scene::{
    cornell_box, BsdfDesc, InstanceDesc, InstanceSurface, MaterialDesc, Parameterization, SamplerKind, Scene,
    SceneDesc, ShapeDesc, ShapeGroupDesc,
};
use lightpath::texture::Texture;
use std::sync::atomic::AtomicBool;

/// A latitude–longitude sphere of radius `radius` with `bumps` radial relief, vertex normals
/// of the smooth sphere, uvs and tangents along the parallels.
fn bumpy_sphere(radius: f32, bumps: f32) -> TriangleMesh {
    let (n_phi, n_theta) = (32u32, 16u32);
    let mut mesh = TriangleMesh::default();
    let (mut normals, mut uvs, mut tangents) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..=n_theta {
        for i in 0..=n_phi {
            let (u, v) = (i as f32 / n_phi as f32, j as f32 / n_theta as f32);
            let (phi, theta) = (u * std::f32::consts::TAU, v * std::f32::consts::PI);
            let n = Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
            let r = radius * (1.0 + bumps * (5.0 * phi).sin() * (3.0 * theta).sin());
            mesh.positions.push(n * r);
            normals.push(n);
            uvs.push(Vec2::new(u, v));
            tangents.push(Vec4::new(-phi.sin(), phi.cos(), 0.0, if i % 2 == 0 { 1.0 } else { -1.0 }));
        }
    }
    for j in 0..n_theta {
        for i in 0..n_phi {
            let a = j * (n_phi + 1) + i;
            let (b, c, d) = (a + 1, a + n_phi + 1, a + n_phi + 2);
            mesh.indices.extend([[a, c, b], [b, c, d]]);
        }
    }
    mesh.normals = Some(normals);
    mesh.uvs = Some(uvs);
    mesh.tangents = Some(tangents);
    mesh
}

fn shape(name: &str, mesh: TriangleMesh, parameterization: Parameterization, reflectance: f32) -> ShapeDesc {
    ShapeDesc {
        parameterization,
        name: name.into(),
        mesh,
        material: MaterialDesc::two_sided(BsdfDesc::Diffuse { reflectance: Texture::value(reflectance) }),
        emission: None,
        two_sided_emission: false,
        media: lightpath::medium::MediumBoundary::None,
    }
}

/// The group: a bumpy sphere, and a small analytic sphere (Mitsuba's parameterisation) beside
/// it, placed in object space by its own `to_world`, without normals or uvs.
fn group() -> ShapeGroupDesc {
    let ball_to_world =
        Mat4::from_scale_rotation_translation(Vec3::splat(0.4), Quat::IDENTITY, Vec3::new(1.4, 0.0, 0.3));
    let mut ball = bumpy_sphere(1.0, 0.0);
    ball.normals = None;
    ball.uvs = None;
    ball.tangents = None;
    ball.transform(&ball_to_world);
    ShapeGroupDesc {
        name: "group".into(),
        shapes: vec![
            shape("bumpy", bumpy_sphere(1.0, 0.15), Parameterization::Mesh, 0.7),
            shape("ball", ball, Parameterization::Sphere { to_world: ball_to_world }, 0.4),
        ],
    }
}

/// `count` random placements in the box `[lo, hi]` of objects about `size` across: random
/// rotations, non-uniform scales, every third one mirrored.
fn instances(count: usize, lo: Vec3, hi: Vec3, size: f32, seed: u64) -> Vec<InstanceDesc> {
    let mut rng = Pcg32::new(seed, 5);
    let mut u = || rng.next_f32();
    (0..count)
        .map(|k| {
            let axis = Vec3::new(u() - 0.5, u() - 0.5, u() - 0.5).normalize_or(Vec3::Y);
            let rotation = Quat::from_axis_angle(axis, u() * std::f32::consts::TAU);
            let mirror = if k % 3 == 0 { Vec3::new(-1.0, 1.0, 1.0) } else { Vec3::ONE };
            let scale = size * mirror * Vec3::new(0.6 + 0.8 * u(), 0.6 + 0.8 * u(), 0.6 + 0.8 * u());
            let translation = lo + (hi - lo) * Vec3::new(u(), u(), u());
            let to_world = Mat4::from_scale_rotation_translation(scale, rotation, translation)
                * Mat4::from_rotation_x(0.3 * k as f32);
            InstanceDesc { name: format!("instance {k}"), group: 0, to_world, surface: None, motion: None }
        })
        .collect()
}

/// A scene of `count` instances scattered over [−10, 10]³ around a ground plane.
fn scattered(count: usize) -> SceneDesc {
    let mut desc = cornell_box();
    let ground = TriangleMesh {
        positions: vec![Vec3::new(-20.0, -12.0, -20.0), Vec3::new(20.0, -12.0, -20.0), Vec3::new(0.0, -12.0, 30.0)],
        indices: vec![[0, 2, 1]],
        ..Default::default()
    };
    desc.shapes = vec![shape("ground", ground, Parameterization::Mesh, 0.5)];
    desc.groups = vec![group()];
    desc.instances = instances(count, Vec3::splat(-10.0), Vec3::splat(10.0), 1.5, 11);
    desc
}

/// The flattened scene's shape index for a hit on the two-level one: the world's shapes come
/// first in both, then the flattened copies, instance by instance, group member by member.
fn flattened_shape(hit: &SurfaceHit, world_shapes: u32, members: u32) -> u32 {
    if hit.instance == lightpath::geometry::NOT_INSTANCED {
        hit.shape
    } else {
        world_shapes + hit.instance * members + (hit.shape - world_shapes)
    }
}

fn close(a: Vec3, b: Vec3, tol: f32) -> bool {
    (a - b).abs().max_element() <= tol * (1.0 + a.abs().max_element())
}

/// Random rays from inside and around the scattered instances: every hit on the two-level
/// BVH is the flattened BVH's hit, the same triangle of the same copy at the same distance,
/// with the same point, normals, uv, tangents and barycentrics (to rounding: the two-level
/// test runs in object space), barring rays through a shared edge, where either neighbour
/// may win, and rays grazing a silhouette. Shadow rays agree likewise.
#[test]
fn instanced_hits_match_the_flattened_scene() {
    let desc = scattered(40);
    let flat = Scene::new(desc.clone().flattened()).unwrap();
    let two_level = Scene::new(desc).unwrap();
    assert_eq!(two_level.instance_count(), 40);
    assert_eq!(flat.instance_count(), 0);
    assert_eq!(two_level.triangle_count(), flat.triangle_count());
    // An instance's bounds are its group's box transformed (as in pbrt and Mitsuba), which
    // holds the flattened copy's.
    let (outer, inner) = (two_level.bounds(), flat.bounds());
    assert!(outer.min.cmple(inner.min).all() && outer.max.cmpge(inner.max).all(), "{outer:?} vs {inner:?}");

    let mut rng = Pcg32::new(3, 9);
    let mut u = || rng.next_f32();
    let rays = 100_000;
    let (mut hits, mut disagree, mut occluded, mut occlusion_disagree) = (0, 0, 0, 0);
    for _ in 0..rays {
        let o = Vec3::new(u(), u(), u()) * 30.0 - 15.0;
        let d = Vec3::new(u() - 0.5, u() - 0.5, u() - 0.5).normalize_or(Vec3::X);
        let ray = Ray::new(o, d);
        let (a, b) = (two_level.intersect(&ray, f32::INFINITY), flat.intersect(&ray, f32::INFINITY));
        match (&a, &b) {
            (Some(a), Some(b)) if flattened_shape(a, 1, 2) == b.shape && a.triangle == b.triangle => {
                hits += 1;
                // Relative, plus the absolute part of moving an origin of |o| ≤ 26 into
                // object space: a few ulps of 26 (2·10⁻⁶ each).
                assert!((a.t - b.t).abs() <= 1e-4 * b.t + 1e-5, "t {} vs {}", a.t, b.t);
                assert!(close(a.p, b.p, 1e-4), "p {} vs {}", a.p, b.p);
                assert!(a.n_geometric.dot(b.n_geometric) > 0.99999, "{} vs {}", a.n_geometric, b.n_geometric);
                assert!(a.n_shading.dot(b.n_shading) > 0.9999, "{} vs {}", a.n_shading, b.n_shading);
                assert!((a.uv - b.uv).abs().max_element() < 1e-4, "uv {} vs {}", a.uv, b.uv);
                assert!((a.barycentrics - b.barycentrics).abs().max_element() < 1e-3);
                assert!(
                    close(a.dpdu, b.dpdu, 1e-3) && close(a.dpdv, b.dpdv, 1e-3),
                    "{} {} vs {} {}",
                    a.dpdu,
                    a.dpdv,
                    b.dpdu,
                    b.dpdv
                );
                let (ta, tb) = (two_level.texture_context(a).tangent, flat.texture_context(b).tangent);
                assert_eq!(ta.is_some(), tb.is_some());
                if let (Some(ta), Some(tb)) = (ta, tb) {
                    // w is interpolated between ±1 across the triangle: twice as sensitive as uv.
                    assert!((ta - tb).abs().max_element() < 1e-3, "tangent {ta} vs {tb}");
                }
                assert!(a.p_error.cmpge(b.p_error).all(), "the placement adds to the error bound");
            }
            (None, None) => {}
            _ => disagree += 1,
        }
        // A segment of random length along the same ray.
        let t_max = 40.0 * u();
        let (sa, sb) = (two_level.unoccluded(&ray, t_max), flat.unoccluded(&ray, t_max));
        occluded += usize::from(!sb);
        occlusion_disagree += usize::from(sa != sb);
    }
    // Edge ties and silhouettes are a measure-zero set: at f32 rounding a few in 10⁵.
    assert!(hits > rays / 4, "{hits} hits");
    assert!(disagree <= rays / 5000, "{disagree} of {rays} rays hit differently");
    assert!(occluded > rays / 10 && occlusion_disagree <= rays / 5000, "{occlusion_disagree} of {occluded}");
}

/// Instanced geometry costs memory once: 200 instances of the group hold one copy of its
/// triangles and BVH plus a transform each, against 200 copies when flattened.
#[test]
fn instanced_geometry_is_stored_once() {
    let desc = scattered(200);
    let flat = Scene::new(desc.clone().flattened()).unwrap();
    let two_level = Scene::new(desc).unwrap();
    let (a, b) = (two_level.accel_memory_bytes(), flat.accel_memory_bytes());
    assert!(a * 20 < b, "two-level {a} bytes vs flattened {b}");
}

/// The Cornell box with instances inside renders as its flattened form: the same seed gives
/// the same paths, so pixels agree to rounding (a path whose hit moves by an ulp can take
/// another roulette or edge decision, so a few pixels may differ by noise); and the images'
/// means agree within 4σ of a difference of independent renders (a bound that a wrongly
/// transformed normal or point would exceed many times over).
#[test]
fn instanced_cornell_box_renders_as_flattened() {
    let mut desc = small_cornell_box();
    desc.groups = vec![group()];
    desc.instances = instances(14, Vec3::new(80.0, 60.0, 80.0), Vec3::new(470.0, 480.0, 470.0), 45.0, 4);
    assert_renders_as_flattened(desc);
}

/// Instances with surfaces of their own (how loaders share one sphere among spheres of
/// different materials) render as flattened copies in those materials: a copy shaded in the
/// group member's material instead would darken or brighten the image far beyond 4σ.
#[test]
fn instances_with_their_own_surfaces_render_as_flattened() {
    let mut desc = small_cornell_box();
    let ball = group().shapes.swap_remove(1);
    desc.groups = vec![ShapeGroupDesc { name: "ball".into(), shapes: vec![ball] }];
    desc.instances = instances(14, Vec3::new(80.0, 60.0, 80.0), Vec3::new(470.0, 480.0, 470.0), 110.0, 4);
    for (k, inst) in desc.instances.iter_mut().enumerate() {
        let reflectance = Texture::Constant(Rgb::new(0.9, 0.1 + 0.05 * k as f32, 0.2));
        let material = if k % 4 == 0 {
            MaterialDesc::one_sided(BsdfDesc::Conductor(lightpath::bsdf::ConductorDesc {
                eta: Texture::Constant(Rgb::new(0.2, 0.9, 1.1)),
                k: Texture::Constant(Rgb::new(3.9, 2.4, 2.2)),
                specular_reflectance: Texture::value(1.0),
            }))
        } else {
            MaterialDesc::two_sided(BsdfDesc::Diffuse { reflectance })
        };
        inst.surface = Some(InstanceSurface { material, media: lightpath::medium::MediumBoundary::None });
    }
    assert_renders_as_flattened(desc.clone());
    // One surface for a group of two shapes is refused.
    desc.groups[0].shapes.push(group().shapes.swap_remove(0));
    let e = Scene::new(desc).unwrap_err().to_string();
    assert!(e.contains("instance 0") && e.contains("one shape"), "{e}");
}

fn small_cornell_box() -> SceneDesc {
    let mut desc = cornell_box();
    desc.film.width = 48;
    desc.film.height = 48;
    desc.sampler.kind = SamplerKind::Independent;
    desc.sampler.spp = 16;
    desc
}

fn assert_renders_as_flattened(desc: SceneDesc) {
    let spp = desc.sampler.spp as f64;
    let render = |d: SceneDesc| {
        let scene = Scene::new(d).unwrap();
        let (film, _) = lightpath::render::render(&scene, &|| {}, &AtomicBool::new(false)).unwrap();
        (film.develop(), film.variance())
    };
    let (a, _) = render(desc.clone());
    let (b, var) = render(desc.flattened());
    let n = (a.width * a.height) as usize;
    let lum = |c: [f32; 3]| Rgb::new(c[0], c[1], c[2]).luminance() as f64;
    let mut same = 0;
    let (mut diff_sum, mut var_sum) = (0.0, 0.0);
    for y in 0..a.height {
        for x in 0..a.width {
            let (pa, pb) = (lum(a.get(x, y)), lum(b.get(x, y)));
            same += usize::from((pa - pb).abs() <= 1e-4 * pa.max(pb).max(1e-3));
            diff_sum += pa - pb;
            var_sum += lum(var.get(x, y));
        }
    }
    assert!(same * 100 >= n * 98, "{same} of {n} pixels agree");
    // Independent renders' mean difference has variance 2·Σσ²/(spp·n²).
    let sigma = (2.0 * var_sum / (spp * (n * n) as f64)).sqrt();
    assert!((diff_sum / n as f64).abs() <= 4.0 * sigma, "mean difference {} vs σ {sigma}", diff_sum / n as f64);
}

/// A group's member cannot emit, and an instance needs an existing group and an invertible
/// transform: clear errors, naming the shape or instance.
#[test]
fn instancing_errors() {
    let mut desc = scattered(1);
    desc.groups[0].shapes[1].emission = Some(Texture::Constant(Rgb::WHITE));
    let e = Scene::new(desc).unwrap_err().to_string();
    assert!(e.contains("ball") && e.contains("emit"), "{e}");
    let mut desc = scattered(2);
    desc.instances[1].group = 3;
    let e = Scene::new(desc).unwrap_err().to_string();
    assert!(e.contains("instance 1") && e.contains("group 3"), "{e}");
    let mut desc = scattered(2);
    desc.instances[0].to_world = Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0));
    let e = Scene::new(desc).unwrap_err().to_string();
    assert!(e.contains("instance 0") && e.contains("invertible"), "{e}");
}
