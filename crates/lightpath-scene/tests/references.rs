//! The shared reference scenes (skipped when `../shared` is absent).

mod common;
use common::*;
use lightpath::color::Rgb;
use lightpath::scene::{FilterDesc, FovAxis};
use lightpath::texture::Texture;
use lightpath_scene::load_scene;

macro_rules! refs_or_skip {
    () => {
        match references() {
            Some(r) => r,
            None => {
                eprintln!(
                    "SKIPPED: shared reference scenes not found (../shared/references or /work/shared/references)"
                );
                return;
            }
        }
    };
}

#[test]
fn cornell_box() {
    let r = refs_or_skip!();
    let s = load_scene(&r.join("cornell/scene.xml"), &[]).unwrap();
    let d = &s.desc;
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert_eq!((d.film.width, d.film.height), (128, 128));
    assert_eq!(d.film.filter, FilterDesc::Box);
    assert_eq!(d.sampler.spp, 64);
    assert_eq!(d.sampler.seed, 0);
    assert_eq!(d.integrator.max_depth, Some(16));
    assert_eq!(d.integrator.rr_depth, 5);
    assert_eq!(d.camera.fov_axis, FovAxis::Y);
    assert!((d.camera.fov_degrees - 39.307_648).abs() < 1e-5);
    assert!((d.camera.near_clip - 0.001).abs() < 1e-9);
    assert_eq!(d.camera.far_clip, 100000.0);
    assert_eq!(d.camera.aperture_radius, 0.0);
    // lookat origin (278, 273, -800) → target +Z: translation is the origin, +Z the view axis.
    let m = d.camera.to_world;
    assert!((m.w_axis.truncate() - glam::Vec3::new(278.0, 273.0, -800.0)).length() < 1e-3);
    assert!((m.z_axis.truncate() - glam::Vec3::Z).length() < 1e-6);
    assert!((m.x_axis.truncate() - glam::Vec3::X).length() < 1e-6, "left = up × dir = +X");
    assert_eq!(d.shapes.len(), 4);
    let tris: Vec<usize> = d.shapes.iter().map(|s| s.mesh.triangle_count()).collect();
    assert_eq!(tris, vec![26, 2, 2, 2]);
    assert!(d.shapes.iter().all(|s| s.mesh.normals.is_none()), "face_normals=true drops normals");
    let light = &d.shapes[3];
    assert_eq!(light.emission.as_ref().and_then(Texture::constant), Some(Rgb::new(18.387, 13.9873, 6.75357)));
    assert!(light.name.contains("scene.xml:") && light.name.contains("light.obj"), "{}", light.name);
    assert!(d.shapes[..3].iter().all(|s| s.emission.is_none()));
    // twosided diffuse
    let white = &d.shapes[0].material;
    assert_eq!(white.back.as_ref(), Some(&white.front));
    assert_eq!(
        white.front,
        lightpath::scene::BsdfDesc::Diffuse {
            reflectance: lightpath::texture::Texture::Constant(Rgb::new(0.885809, 0.698859, 0.666422))
        }
    );
    assert!(d.lights.is_empty());
    // light faces down: its geometric normal is -Y.
    let [a, b, c] = light.mesh.triangle(0);
    let n = (b - a).cross(c - a).normalize();
    assert!((n - glam::Vec3::NEG_Y).length() < 1e-5, "{n}");
}

#[test]
fn cornell_box_defines_override_defaults() {
    let r = refs_or_skip!();
    let s = load_scene(&r.join("cornell/scene.xml"), &defs(&[("spp", "8"), ("resx", "32")])).unwrap();
    assert_eq!(s.desc.sampler.spp, 8);
    assert_eq!((s.desc.film.width, s.desc.film.height), (32, 128));
}

#[test]
fn furnace_inside() {
    let r = refs_or_skip!();
    let s = load_scene(&r.join("furnace_inside/scene.xml"), &[]).unwrap();
    let d = &s.desc;
    assert_eq!((d.film.width, d.film.height), (64, 64));
    assert_eq!(d.sampler.spp, 64);
    assert_eq!(d.integrator.max_depth, None, "max_depth -1 is unbounded");
    assert_eq!(d.camera.fov_axis, FovAxis::Y);
    assert_eq!(d.camera.fov_degrees, 60.0);
    assert!((d.camera.near_clip - 1e-2).abs() < 1e-9, "Mitsuba default near_clip");
    assert_eq!(d.camera.far_clip, 1e4, "Mitsuba default far_clip");
    assert_eq!(d.shapes.len(), 1);
    let sh = &d.shapes[0];
    assert_eq!(sh.mesh.triangle_count(), 20480);
    assert_eq!(sh.emission.as_ref().and_then(Texture::constant), Some(Rgb::splat(0.5)));
    assert_eq!(sh.material.back, None, "diffuse without twosided is one-sided");
    assert_eq!(
        sh.material.front,
        lightpath::scene::BsdfDesc::Diffuse { reflectance: lightpath::texture::Texture::value(0.5) }
    );
    // inward winding: the geometric normal of every face points to the centre
    for i in (0..sh.mesh.triangle_count()).step_by(97) {
        let [a, b, c] = sh.mesh.triangle(i);
        let n = (b - a).cross(c - a);
        assert!(n.dot(a + b + c) < 0.0);
    }
}

/// Loads a reference scene, or `None` (with a message) where `shared/` is absent.
fn load_reference(case: &str) -> Option<lightpath::scene::SceneDesc> {
    let Some(r) = references() else {
        eprintln!("SKIPPED: shared reference scenes not found");
        return None;
    };
    let path = r.join(case).join("scene.xml");
    if !path.exists() {
        eprintln!("SKIPPED: {} not found", path.display());
        return None;
    }
    Some(load_scene(&path, &[]).unwrap_or_else(|e| panic!("{e}")).desc)
}

#[test]
fn veach_mis_loads_its_rough_plates() {
    let Some(r) = references() else {
        eprintln!("SKIPPED: shared reference scenes not found");
        return;
    };
    let path = r.join("veach_mis").join("scene.xml");
    if !path.exists() {
        eprintln!("SKIPPED: {} not found", path.display());
        return;
    }
    let d = load_scene(&path, &[]).unwrap_or_else(|e| panic!("{e}")).desc;
    let mut alphas: Vec<f32> = d
        .shapes
        .iter()
        .filter_map(|s| match &s.material.front {
            lightpath::scene::BsdfDesc::RoughConductor(c) => {
                assert_eq!(c.distribution, lightpath::bsdf::microfacet::MicrofacetKind::Ggx);
                assert_eq!(c.eta, lightpath::texture::Texture::value(0.2));
                assert_eq!(c.k, lightpath::texture::Texture::value(3.9));
                assert!(s.material.back.is_some(), "twosided");
                c.alpha_u.constant().map(|a| a.r)
            }
            _ => None,
        })
        .collect();
    alphas.sort_by(f32::total_cmp);
    assert_eq!(alphas, [0.005, 0.02, 0.05, 0.1]);
}

#[test]
fn envmap_scene_loads_with_its_sky_and_glass() {
    let Some(d) = load_reference("envmap") else { return };
    use lightpath::scene::{BsdfDesc, LightDesc};
    assert!(matches!(d.lights.as_slice(), [LightDesc::Envmap { .. }]), "{:?}", d.lights.len());
    let has = |f: &dyn Fn(&BsdfDesc) -> bool| d.shapes.iter().any(|s| f(&s.material.front));
    assert!(has(&|b| matches!(b, BsdfDesc::Dielectric(_))));
    assert!(has(&|b| matches!(b, BsdfDesc::RoughConductor(_))));
}

#[test]
fn material_spheres_scene_loads_every_material() {
    let Some(d) = load_reference("material_spheres") else { return };
    let d = d.flattened(); // the spheres are instances of one shared sphere
    use lightpath::scene::BsdfDesc;
    let kinds: Vec<&str> = d
        .shapes
        .iter()
        .map(|s| match &s.material.front {
            BsdfDesc::Diffuse { .. } => "diffuse",
            BsdfDesc::Conductor(_) => "conductor",
            BsdfDesc::RoughConductor(_) => "roughconductor",
            BsdfDesc::Dielectric(_) => "dielectric",
            BsdfDesc::RoughDielectric(_) => "roughdielectric",
            BsdfDesc::Plastic(_) => "plastic",
            BsdfDesc::RoughPlastic(_) => "roughplastic",
            BsdfDesc::Principled(_) => "principled",
            _ => "other",
        })
        .collect();
    for k in ["conductor", "roughconductor", "dielectric", "roughdielectric", "plastic", "roughplastic", "principled"] {
        assert!(kinds.contains(&k), "{k} missing from {kinds:?}");
    }
}
