//! Beer–Lambert absorption inside a shape's interior, against closed forms. The interfaces
//! are index-matched dielectrics (η = 1: no reflection, no bending), so every path is
//! deterministic and the path tracer's estimate must equal the analytic radiance to rounding.

use lightpath::bsdf::DielectricDesc;
use lightpath::color::Rgb;
use lightpath::geometry::TriangleMesh;
use lightpath::integrator::PathIntegrator;
use lightpath::math::{Ray, Vec3};
use lightpath::medium::{Medium, MediumBoundary};
use lightpath::sampler::Sampler;
use lightpath::scene::{
    cornell_box, BsdfDesc, LightDesc, MaterialDesc, Parameterization, SamplerDesc, SamplerKind, Scene, ShapeDesc,
};
use lightpath::texture::Texture;

/// The box `[lo, hi]` with outward-facing (counter-clockwise from outside) triangles.
fn cuboid(lo: Vec3, hi: Vec3) -> TriangleMesh {
    let corner = |i: u32| {
        Vec3::new([lo.x, hi.x][i as usize & 1], [lo.y, hi.y][(i as usize >> 1) & 1], [lo.z, hi.z][i as usize >> 2])
    };
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let indices = quads.iter().flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]]).collect();
    let mesh = TriangleMesh { positions: (0..8).map(corner).collect(), indices, ..Default::default() };
    let center = (lo + hi) * 0.5;
    for t in 0..mesh.triangle_count() {
        let [a, b, c] = mesh.triangle(t);
        assert!((b - a).cross(c - a).dot(a - center) > 0.0, "triangle {t} faces inward");
    }
    mesh
}

fn shape(name: &str, mesh: TriangleMesh, bsdf: BsdfDesc, interior: Option<Medium>) -> ShapeDesc {
    ShapeDesc {
        parameterization: Parameterization::Mesh,
        name: name.into(),
        mesh,
        material: MaterialDesc::one_sided(bsdf),
        emission: None,
        two_sided_emission: false,
        media: interior.map_or(MediumBoundary::None, MediumBoundary::Interior),
    }
}

fn index_matched() -> BsdfDesc {
    BsdfDesc::Dielectric(DielectricDesc { int_ior: 1.0, ext_ior: 1.0, ..Default::default() })
}

/// The radiance the path tracer finds along `ray`.
fn li(scene: &Scene, ray: Ray) -> Rgb {
    let integrator = PathIntegrator::new(&scene.integrator);
    let desc = SamplerDesc { kind: SamplerKind::Independent, spp: 1, seed: 7 };
    let mut stream = Sampler::new(&desc, glam::UVec2::ONE).stream(glam::UVec2::ZERO, 0);
    integrator.li(scene, ray, f32::INFINITY, &mut stream, &mut Default::default())
}

fn assert_close(got: Rgb, expect: Rgb) {
    for (g, e) in [(got.r, expect.r), (got.g, expect.g), (got.b, expect.b)] {
        assert!((g - e).abs() <= 1e-4 * e.max(1e-6), "{got:?} vs {expect:?}");
    }
}

/// A slab of thickness 1 whose interior turns white light `color` after distance 2, in front
/// of a white sky: looking straight through, the sky is attenuated by exp(−σ_a·1) =
/// color^(1/2); without the interior it is white.
#[test]
fn a_slab_attenuates_the_sky_behind_it() {
    let color = Rgb::new(0.5, 0.9, 0.1);
    let slab = cuboid(Vec3::new(-10.0, -10.0, -0.5), Vec3::new(10.0, 10.0, 0.5));
    let ray = Ray::new(Vec3::new(0.3, -0.2, 5.0), Vec3::new(0.0, 0.0, -1.0));
    let mut desc = cornell_box();
    desc.lights = vec![LightDesc::Constant { radiance: Rgb::WHITE }];
    desc.shapes = vec![shape("slab", slab, index_matched(), Some(Medium::from_attenuation(color, 2.0)))];
    let expect = Rgb::new(color.r.sqrt(), color.g.sqrt(), color.b.sqrt());
    assert_close(li(&Scene::new(desc.clone()).unwrap(), ray), expect);
    desc.shapes[0].media = MediumBoundary::None;
    assert_close(li(&Scene::new(desc).unwrap(), ray), Rgb::WHITE);
}

/// A diffuse floor and a point light inside a large absorbing box: the camera segment inside
/// and the shadow ray are both attenuated, L = T(d_camera)·(ρ/π)·I·cos θ/r²·T(r).
#[test]
fn camera_and_shadow_segments_inside_are_attenuated() {
    let sigma = Rgb::new(0.05, 0.2, 0.0);
    let walls = cuboid(Vec3::splat(-5.0), Vec3::splat(5.0));
    let floor = TriangleMesh {
        positions: vec![
            Vec3::new(-2.0, -1.0, -2.0),
            Vec3::new(-2.0, -1.0, 2.0),
            Vec3::new(2.0, -1.0, 2.0),
            Vec3::new(2.0, -1.0, -2.0),
        ],
        indices: vec![[0, 1, 2], [0, 2, 3]],
        ..Default::default()
    };
    let (light, intensity, rho) = (Vec3::new(0.0, 1.0, 0.0), 10.0, 0.5);
    let mut desc = cornell_box();
    desc.lights = vec![LightDesc::Point { position: light, intensity: Rgb::splat(intensity) }];
    desc.shapes = vec![
        shape("walls", walls, index_matched(), Some(Medium::absorbing(sigma))),
        shape("floor", floor, BsdfDesc::Diffuse { reflectance: Texture::value(rho) }, None),
    ];
    let (origin, p) = (Vec3::new(0.0, 1.5, 10.0), Vec3::new(0.5, -1.0, 0.0));
    // The ray enters the box at z = 5, halfway to p.
    let inside = (p - origin).length() * 0.5;
    let to_light = light - p;
    let r = to_light.length();
    let direct = rho / std::f32::consts::PI * intensity * (to_light.y / r) / (r * r);
    let t = |d: f32| Medium::absorbing(sigma).transmittance(d);
    let expect = t(inside) * t(r) * direct;
    assert_close(li(&Scene::new(desc).unwrap(), Ray::new(origin, (p - origin).normalize())), expect);
}

/// A liquid cube inside a glass cube (index-matched boundaries): a ray through both centres
/// crosses 1 of glass, 2 of liquid and 1 of glass again, so the sky behind arrives as
/// T_glass(2)·T_liquid(2). Without nesting the last glass segment, after the liquid is left,
/// would be taken as vacuum: T_glass(1)·T_liquid(2).
#[test]
fn interiors_nest() {
    let (glass, liquid) = (Medium::absorbing(Rgb::new(0.3, 0.1, 0.0)), Medium::absorbing(Rgb::new(0.0, 0.2, 0.5)));
    let outer = cuboid(Vec3::splat(-2.0), Vec3::splat(2.0));
    let inner = cuboid(Vec3::splat(-1.0), Vec3::splat(1.0));
    let mut desc = cornell_box();
    desc.lights = vec![LightDesc::Constant { radiance: Rgb::WHITE }];
    desc.shapes = vec![
        shape("glass", outer, index_matched(), Some(glass.clone())),
        shape("liquid", inner, index_matched(), Some(liquid.clone())),
    ];
    let ray = Ray::new(Vec3::new(0.2, 0.1, 5.0), Vec3::new(0.0, 0.0, -1.0));
    let expect = glass.transmittance(2.0) * liquid.transmittance(2.0);
    assert_close(li(&Scene::new(desc).unwrap(), ray), expect);
}

/// Two instances of one absorbing cube that overlap along the ray: each instance's copy
/// bounds its own interior, so leaving the first cube while inside the second keeps the path
/// in the second's medium. The sky arrives through 1.5 of the first cube alone, 0.5 of both
/// (one medium counts: the innermost) and 1.5 of the second alone, T(3.5), as through the
/// flattened copies. Were the instances one boundary, leaving the first would leave both and
/// the last 1.5 would be taken as vacuum: T(2).
#[test]
fn each_instance_bounds_its_own_interior() {
    use lightpath::scene::{InstanceDesc, ShapeGroupDesc};
    let medium = Medium::absorbing(Rgb::new(0.3, 0.1, 0.6));
    let mut desc = cornell_box();
    desc.lights = vec![LightDesc::Constant { radiance: Rgb::WHITE }];
    desc.shapes = Vec::new();
    let cube = cuboid(Vec3::splat(-1.0), Vec3::splat(1.0));
    desc.groups = vec![ShapeGroupDesc {
        name: "cube".into(),
        shapes: vec![shape("cube", cube, index_matched(), Some(medium.clone()))],
    }];
    let at = |z: f32| glam::Mat4::from_translation(Vec3::new(0.0, 0.0, z));
    desc.instances = vec![
        InstanceDesc { name: "first".into(), group: 0, to_world: at(0.0), surface: None, motion: None },
        InstanceDesc { name: "second".into(), group: 0, to_world: at(-1.5), surface: None, motion: None },
    ];
    let ray = Ray::new(Vec3::new(0.2, 0.1, 5.0), Vec3::new(0.0, 0.0, -1.0));
    let expect = medium.transmittance(3.5);
    assert_close(li(&Scene::new(desc.clone()).unwrap(), ray), expect);
    assert_close(li(&Scene::new(desc.flattened()).unwrap(), ray), expect);
}
