//! The depth estimate (Mitsuba's `depth` integrator): the distance along each camera ray from
//! its start on the near plane to the first surface, 0 where there is none, against the
//! ray–plane distance computed here.

use glam::{Mat4, Vec2};
use lightpath::camera::CameraSample;
use lightpath::color::Rgb;
use lightpath::geometry::TriangleMesh;
use lightpath::integrator::PathIntegrator;
use lightpath::math::Vec3;
use lightpath::sampler::Sampler;
use lightpath::scene::{cornell_box, BsdfDesc, Estimate, MaterialDesc, Parameterization, Scene, ShapeDesc};
use lightpath::texture::Texture;

#[test]
fn depth_is_the_distance_from_the_near_plane() {
    let mut desc = cornell_box();
    desc.camera.to_world = Mat4::IDENTITY; // looking along +z
    desc.camera.near_clip = 2.0;
    desc.integrator.estimate = Estimate::Depth;
    // A square at z = 10 spanning x, y in [−3, 3]: the image's corners miss it.
    let quad = TriangleMesh {
        positions: vec![
            Vec3::new(-3.0, -3.0, 10.0),
            Vec3::new(3.0, -3.0, 10.0),
            Vec3::new(3.0, 3.0, 10.0),
            Vec3::new(-3.0, 3.0, 10.0),
        ],
        indices: vec![[0, 2, 1], [0, 3, 2]],
        ..Default::default()
    };
    desc.shapes = vec![ShapeDesc {
        parameterization: Parameterization::Mesh,
        name: "quad".into(),
        mesh: quad,
        material: MaterialDesc::one_sided(BsdfDesc::Diffuse { reflectance: Texture::value(0.5) }),
        emission: None,
        two_sided_emission: false,
        media: lightpath::medium::MediumBoundary::None,
    }];
    let scene = Scene::new(desc).unwrap();
    let integrator = PathIntegrator::new(&scene.integrator);
    let sampler = Sampler::new(&scene.sampler, glam::UVec2::new(128, 128));
    let mut stream = sampler.stream(glam::UVec2::ZERO, 0);
    let (mut hits, mut misses) = (0, 0);
    for (x, y) in [(64.0, 64.0), (10.5, 70.25), (100.0, 30.0), (0.5, 0.5), (127.5, 127.0)] {
        let lightpath::camera::CameraRay { ray, t_max, .. } =
            scene.camera.generate_ray(&CameraSample { p_film: Vec2::new(x, y), p_lens: Vec2::splat(0.5), time: 0.0 });
        assert!((ray.o.z - 2.0).abs() < 1e-5, "camera rays start on the near plane: {:?}", ray.o);
        let at_plane = ray.o + ray.d * ((10.0 - ray.o.z) / ray.d.z);
        let want = if at_plane.x.abs() < 3.0 && at_plane.y.abs() < 3.0 {
            hits += 1;
            (10.0 - ray.o.z) / ray.d.z
        } else {
            misses += 1;
            0.0
        };
        let got = integrator.camera_sample(&scene, ray, t_max, &mut stream, &mut Default::default());
        assert!(
            (got - Rgb::splat(want)).max_component().abs() < 1e-4 * want.max(1.0),
            "at ({x}, {y}): {got:?} vs {want}"
        );
    }
    assert!(hits >= 3 && misses >= 1, "{hits} hits, {misses} misses");
}
