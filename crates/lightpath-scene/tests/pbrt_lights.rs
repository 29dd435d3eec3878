//! The pbrt-v4 loader's lights on hand-written files: two-sided area lights, `scale` and
//! `power`, image area lights, the point/spot/distant normalisations, the equal-area
//! octahedral `infinite` light on synthetic images written to a temp dir, and the errors.

mod common;

use common::{fail_pbrt as fail, load_pbrt as load, temp_dir};
use glam::{Vec2, Vec3};
use lightpath::color::Rgb;
use lightpath::light::{Coverage, SpotFalloff};
use lightpath::scene::{LightDesc, Scene, SceneDesc};
use lightpath::texture::{Texture, TextureContext};
use lightpath_scene::{load_scene, ErrorKind};
use std::f32::consts::PI;
use std::path::Path;

/// A right triangle of area 0.5 in z = 0.
const TRIANGLE: &str = r#"Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]"#;

fn near(a: Rgb, b: Rgb) -> bool {
    [a.r - b.r, a.g - b.g, a.b - b.b].iter().all(|d| d.abs() <= 1e-5 * b.max_component().max(1.0))
}

fn load_in(dir: &Path, text: &str) -> (SceneDesc, Vec<String>) {
    std::fs::write(dir.join("scene.pbrt"), text).unwrap();
    let loaded = load_scene(&dir.join("scene.pbrt"), &[]).unwrap_or_else(|e| panic!("{e}"));
    (loaded.desc, loaded.warnings)
}

fn fail_in(dir: &Path, text: &str) -> lightpath_scene::LoadError {
    std::fs::write(dir.join("scene.pbrt"), text).unwrap();
    load_scene(&dir.join("scene.pbrt"), &[]).unwrap_err()
}

fn write_exr(dir: &Path, name: &str, w: usize, h: usize, f: impl Fn(usize, usize) -> (f32, f32, f32) + Sync) {
    exr::prelude::write_rgb_file(dir.join(name), w, h, f).unwrap();
}

#[test]
fn area_lights_two_sided_scale_and_power() {
    let text = format!(
        r#"WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [1 2 3] "float scale" 2 "bool twosided" true
  {TRIANGLE}
AttributeEnd
AttributeBegin
  AreaLightSource "diffuse" "float power" 10
  Scale 2 2 2
  {TRIANGLE}
AttributeEnd
AttributeBegin
  AreaLightSource "diffuse" "float power" 10 "bool twosided" true "rgb L" [0.5 1 1.5] "float scale" 3
  {TRIANGLE}
AttributeEnd
{TRIANGLE}
"#
    );
    let (d, warnings) = load("area-power", &text);
    assert!(warnings.is_empty(), "{warnings:?}");
    let emitted = |i: usize| d.shapes[i].emission.as_ref().and_then(Texture::constant).unwrap();
    assert!(near(emitted(0), Rgb::new(2.0, 4.0, 6.0)) && d.shapes[0].two_sided_emission);
    // power Φ over π · area (2 here, the scaled triangle): white L emits exactly Φ.
    assert!(near(emitted(1), Rgb::splat(10.0 / (PI * 2.0))) && !d.shapes[1].two_sided_emission);
    // Two-sided halves it; L is a tint and scale still multiplies (pbrt's normalisation).
    assert!(near(emitted(2), Rgb::new(0.5, 1.0, 1.5) * (3.0 * 10.0 / (2.0 * PI * 0.5))));
    assert!(d.shapes[3].emission.is_none() && !d.shapes[3].two_sided_emission);
    // The scene's lights emit that power: 2·π·A·avg(L) for the two-sided ones.
    let scene = Scene::new(d).unwrap();
    let powers: Vec<f32> = scene.lights().iter().map(|l| l.power()).collect();
    let want = [2.0 * PI * 0.5 * 4.0, 10.0, 30.0];
    for (p, w) in powers.iter().zip(want) {
        assert!((p - w).abs() < 1e-4 * w, "{powers:?} vs {want:?}");
    }
}

#[test]
fn image_area_lights_read_pbrts_uv() {
    let dir = temp_dir("pbrt-area-image");
    // Pixel (x, y) of the 2 × 2 image, row 0 at the top.
    write_exr(&dir, "glow.exr", 2, 2, |x, y| (1.0 + x as f32, 10.0 * (1.0 + y as f32), 0.5));
    let mesh = r#"Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "point2 uv" [0 0 1 0 0 1]"#;
    let (d, _) = load_in(
        &dir,
        &format!(
            "WorldBegin\nAreaLightSource \"diffuse\" \"string filename\" \"glow.exr\" \"float scale\" 2\n{mesh}\n"
        ),
    );
    let Some(Texture::Bitmap(b)) = &d.shapes[0].emission else { panic!("{:?}", d.shapes[0].emission) };
    let radiance = Texture::Bitmap(b.clone());
    // pbrt looks the image up at (u, 1 − v): its uv (0.75, 0.75) is the top row's right pixel,
    // (0.25, 0.25) the bottom row's left one. The loader's uv are lightpath's (v flipped).
    let at = |u: f32, v: f32| radiance.eval(&TextureContext::at_uv(Vec2::new(u, 1.0 - v)));
    assert!(near(at(0.75, 0.75), Rgb::new(4.0, 20.0, 1.0)), "{:?}", at(0.75, 0.75));
    assert!(near(at(0.25, 0.25), Rgb::new(2.0, 40.0, 1.0)), "{:?}", at(0.25, 0.25));
    // With power Φ: the image's mean luminance k takes the place of L's 1, Φ/(π·A·k).
    let (d, _) = load_in(
        &dir,
        &format!(
            "WorldBegin\nAreaLightSource \"diffuse\" \"string filename\" \"glow.exr\" \"float power\" 3\n{mesh}\n"
        ),
    );
    let mean_lum = [(1.0, 10.0), (2.0, 10.0), (1.0, 20.0), (2.0, 20.0)]
        .iter()
        .map(|&(r, g)| Rgb::new(r, g, 0.5).luminance())
        .sum::<f32>()
        / 4.0;
    let Some(t) = &d.shapes[0].emission else { panic!() };
    let got = t.eval(&TextureContext::at_uv(Vec2::new(0.75, 0.25)));
    assert!(near(got, Rgb::new(2.0, 10.0, 0.5) * (3.0 / (PI * 0.5 * mean_lum))), "{got:?}");
    let e =
        fail_in(&dir, "WorldBegin\nAreaLightSource \"diffuse\" \"string filename\" \"glow.exr\" \"rgb L\" [1 1 1]\n");
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("scene.pbrt:2:17"), "{e}");
    let e = fail_in(&dir, "WorldBegin\nAreaLightSource \"diffuse\" \"string filename\" \"absent.exr\"\n");
    assert!(e.kind == ErrorKind::Io && e.to_string().contains("absent.exr"), "{e}");
    let e = fail("area-type", "WorldBegin\nAreaLightSource \"blackbody\"\n");
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("diffuse"), "{e}");
}

#[test]
fn point_spot_and_distant_lights() {
    let text = r#"Translate 0 0 1
WorldBegin
Translate 1 2 3
LightSource "point" "rgb I" [1 2 3] "float power" 20 "point3 from" [0 0 1]
LightSource "point" "rgb I" [1 2 3] "float scale" 2
LightSource "spot" "point3 from" [0 0 0] "point3 to" [0 0 -2] "float coneangle" 40 "float conedeltaangle" 10 "float power" 7
LightSource "spot"
LightSource "distant" "rgb L" [1 1 2] "float illuminance" 3 "point3 from" [0 0 0] "point3 to" [1 0 0]
"#;
    let (d, warnings) = load("punctual", text);
    assert!(warnings.is_empty(), "{warnings:?}");
    let LightDesc::Point { position, intensity } = &d.lights[0] else { panic!() };
    assert!((*position - Vec3::new(1.0, 2.0, 4.0)).length() < 1e-6, "WorldBegin resets the transform");
    assert!(near(*intensity, Rgb::new(1.0, 2.0, 3.0) * (20.0 / (4.0 * PI))));
    assert!(matches!(d.lights[1], LightDesc::Point { intensity, .. } if near(intensity, Rgb::new(2.0, 4.0, 6.0))));
    let LightDesc::Spot { to_world, cutoff_angle, beam_width, falloff, .. } = &d.lights[2] else { panic!() };
    assert_eq!((*cutoff_angle, *beam_width, *falloff), (40.0, 30.0, SpotFalloff::SmoothStep));
    assert!((to_world.transform_point3(Vec3::ZERO) - Vec3::new(1.0, 2.0, 3.0)).length() < 1e-6);
    assert!((to_world.transform_vector3(Vec3::Z) + Vec3::Z).length() < 1e-6, "points from `from` to `to`");
    // pbrt's defaults: along +z, cone 30°, delta 5°.
    let LightDesc::Spot { to_world, cutoff_angle, beam_width, .. } = &d.lights[3] else { panic!() };
    assert_eq!((*cutoff_angle, *beam_width), (30.0, 25.0));
    assert!((to_world.transform_vector3(Vec3::Z) - Vec3::Z).length() < 1e-6);
    let LightDesc::Directional { direction, irradiance } = &d.lights[4] else { panic!() };
    assert!((*direction - Vec3::X).length() < 1e-6 && near(*irradiance, Rgb::new(3.0, 3.0, 6.0)));
    // The spot with `power` 7 emits 7 W (its intensity is white), by the smoothstep's solid
    // angle; the point light with power 20 and I (1, 2, 3) emits 20 · avg(1, 2, 3).
    let scene = Scene::new(d).unwrap();
    assert!((scene.lights()[2].power() - 7.0).abs() < 1e-4, "{}", scene.lights()[2].power());
    assert!((scene.lights()[0].power() - 40.0).abs() < 1e-3, "{}", scene.lights()[0].power());

    let e = fail("spot-bad", "WorldBegin\nLightSource \"spot\" \"float coneangle\" 10 \"float conedeltaangle\" 20\n");
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("scene.pbrt:2:13"), "{e}");
    let e = fail("unsupported-light", "WorldBegin\nLightSource \"sky\"\n");
    assert!(e.kind == ErrorKind::Unsupported && e.to_string().contains("sky"), "{e}");
    // The image lights need their image.
    for ty in ["goniometric", "projection"] {
        let e = fail("imageless-light", &format!("WorldBegin\nLightSource \"{ty}\"\n"));
        assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("filename"), "{e}");
    }
}

#[test]
fn constant_infinite_lights() {
    let (d, _) = load("infinite-l", "WorldBegin\nLightSource \"infinite\" \"rgb L\" [1 2 3] \"float illuminance\" 2\n");
    assert!(
        matches!(d.lights[0], LightDesc::Constant { radiance } if near(radiance, Rgb::new(1.0, 2.0, 3.0) * (2.0 / PI)))
    );
    let (d, _) = load("infinite-default", "WorldBegin\nLightSource \"infinite\" \"float scale\" 0.5\n");
    assert!(matches!(d.lights[0], LightDesc::Constant { radiance } if near(radiance, Rgb::splat(0.5))));
}

/// The environment light a scene builds.
fn environment(d: SceneDesc) -> Scene {
    let scene = Scene::new(d).unwrap();
    assert!(scene.environment().is_some());
    scene
}

#[test]
fn equal_area_infinite_lights_look_up_the_octahedral_map() {
    let dir = temp_dir("pbrt-infinite");
    // Pixel (x, y) holds (x, y, 1): which pixel a direction reads is visible in its radiance.
    write_exr(&dir, "sky.exr", 8, 8, |x, y| (x as f32, y as f32, 1.0));
    let (d, warnings) = load_in(
        &dir,
        "WorldBegin\nRotate 90 0 0 1\nLightSource \"infinite\" \"string filename\" \"sky.exr\" \"float scale\" 2\n",
    );
    assert!(warnings.is_empty(), "{warnings:?}");
    let LightDesc::EqualAreaEnvmap { image, scale, .. } = &d.lights[0] else { panic!("{:?}", d.lights[0]) };
    assert_eq!((image.width(), image.height(), *scale), (8, 8, 2.0));
    let scene = environment(d);
    let (_, env) = scene.environment().unwrap();
    let pixel = |d: Vec3| {
        let l = env.le(Vec3::ZERO, d.normalize()) * 0.5;
        (l.r as usize, l.g as usize)
    };
    // The map's +z (image centre) is world +z; its +x (middle of the right side, the last
    // column) is world +y after the quarter turn; its corners (−z) are world −z.
    assert_eq!(pixel(Vec3::new(-1e-3, 1e-3, 1.0)), (4, 4), "local (1e-3, 1e-3, 1)");
    assert_eq!(pixel(Vec3::new(1e-3, 1.0, 1e-3)), (7, 3), "local (1, −1e-3, 1e-3)");
    assert_eq!(pixel(Vec3::new(-1.0, -1e-3, 1e-3)), (3, 7), "local +y: the bottom row's middle");
    assert_eq!(pixel(Vec3::new(-1e-3, 1e-3, -1.0)), (7, 7));
    // Each pixel's centre direction reads the pixel itself, through the sampling routine too.
    let (_, light) = scene.environment().unwrap();
    for coverage in [Coverage::Complete, Coverage::MisCompensated] {
        let s = light.sample_li(Vec3::ZERO, Vec2::new(0.3, 0.7), coverage).unwrap();
        assert_eq!(s.radiance, light.le(Vec3::ZERO, s.wi));
        assert!((s.pdf - light.pdf_le(Vec3::ZERO, s.wi, coverage)).abs() <= 1e-6 * s.pdf);
    }
}

/// pbrt-v4's portal: the map is seen only along rays that cross the rectangle toward its +z
/// (`(p3 − p0) × (p1 − p0)`), from origins on its other side; the points are world space,
/// whatever the CTM. Checked on lookups, on light samples, and on a render whose camera rays
/// escape straight to the sky: black outside the portal, the map inside, where without the
/// portal every pixel sees the map.
#[test]
fn portals_show_the_map_only_through_them() {
    let dir = temp_dir("pbrt-portal");
    write_exr(&dir, "sky.exr", 8, 8, |_, _| (1.0, 0.5, 0.25));
    let corners = "[-1 -1 2  -1 1 2  1 1 2  1 -1 2]";
    let scene = |portal: &str| {
        format!(
            "LookAt 0 0 0  0 0 1  0 1 0\nCamera \"perspective\" \"float fov\" 90\n\
             Film \"rgb\" \"integer xresolution\" 16 \"integer yresolution\" 16\nPixelFilter \"box\"\n\
             Sampler \"independent\" \"integer pixelsamples\" 16\nWorldBegin\nRotate 30 1 0 0\n\
             LightSource \"infinite\" \"string filename\" \"sky.exr\" {portal}\n"
        )
    };
    let (d, warnings) = load_in(&dir, &scene(&format!("\"point3 portal\" {corners}")));
    assert!(warnings.is_empty(), "{warnings:?}");
    let LightDesc::EqualAreaEnvmap { portal: Some(p), .. } = &d.lights[0] else { panic!("{:?}", d.lights[0]) };
    assert_eq!(p[0], Vec3::new(-1.0, -1.0, 2.0), "world space: the CTM's rotation does not move the portal");
    let render = |d: SceneDesc| {
        let scene = environment(d);
        let (_, env) = scene.environment().unwrap();
        let sky = env.le(Vec3::ZERO, Vec3::Z);
        // Through the portal, beside it, away from it, from its far side, and the reverse.
        assert!(sky.r > 0.0);
        assert_eq!(env.le(Vec3::ZERO, Vec3::new(1.0, 0.0, 0.3).normalize()), Rgb::BLACK);
        assert_eq!(env.le(Vec3::ZERO, -Vec3::Z), Rgb::BLACK);
        assert_eq!(env.le(Vec3::new(0.0, 0.0, 3.0), Vec3::Z), Rgb::BLACK);
        assert_eq!(env.le(Vec3::new(0.5, -0.5, 1.0), Vec3::new(0.1, 0.2, 1.0).normalize()), sky);
        // Light samples: directions through the portal, with their `le` and `pdf_le`.
        let mut through = 0;
        for i in 0..4096 {
            let u = Vec2::new((i % 64) as f32 / 64.0 + 0.005, (i / 64) as f32 / 64.0 + 0.005);
            if let Some(s) = env.sample_li(Vec3::ZERO, u, Coverage::Complete) {
                through += 1;
                assert!(s.wi.z > 0.0 && (s.wi.x / s.wi.z).abs() <= 0.5 && (s.wi.y / s.wi.z).abs() <= 0.5, "{:?}", s.wi);
                assert_eq!(s.radiance, env.le(Vec3::ZERO, s.wi));
                // The sample's own density, which `pdf_le` recomputes from the direction.
                let pdf = env.pdf_le(Vec3::ZERO, s.wi, Coverage::Complete);
                assert!((s.pdf - pdf).abs() <= 1e-3 * pdf, "{} vs {pdf}", s.pdf);
            }
        }
        // Sampled within the window the origin sees, every sample crosses the portal.
        assert_eq!(through, 4096, "{through} of 4096 samples through the portal");
        let (film, _) = lightpath::render::render(&scene, &|| {}, &std::sync::atomic::AtomicBool::new(false)).unwrap();
        (sky, film)
    };
    let (sky, film) = render(d);
    let at = |x: usize, y: usize| film.pixels[y * 16 + x].mean();
    // A 90° view of a portal 2 away that spans ±1: the middle half of the image sees it.
    for (x, y) in [(7, 7), (8, 8), (5, 10), (10, 5)] {
        let m = at(x, y);
        assert!((m[0] - sky.r as f64).abs() < 1e-6 && (m[2] - sky.b as f64).abs() < 1e-6, "({x}, {y}): {m:?}");
    }
    for (x, y) in [(0, 0), (15, 15), (0, 8), (8, 15), (2, 13)] {
        assert_eq!(at(x, y), [0.0; 3], "({x}, {y})");
    }
    // The reverse order faces the other way: nothing through it from here.
    let (d, _) = load_in(&dir, &scene("\"point3 portal\" [-1 -1 2  1 -1 2  1 1 2  -1 1 2]"));
    let reversed = environment(d);
    assert_eq!(reversed.environment().unwrap().1.le(Vec3::ZERO, Vec3::Z), Rgb::BLACK);
    // Not a rectangle, the wrong count, or with a constant L: errors at the parameter.
    for (portal, needle) in [
        ("\"point3 portal\" [-1 -1 2  -1 1 2  2 1 2  1 -1 2]", "not a rectangle"),
        ("\"point3 portal\" [-1 -1 2  -1 1 2  1 1 2]", "four points"),
    ] {
        let e = fail_in(&dir, &scene(portal));
        assert!(e.to_string().contains("scene.pbrt:8:") && e.to_string().contains(needle), "{e}");
    }
    let e = fail_in(
        &dir,
        "WorldBegin\nLightSource \"infinite\" \"rgb L\" [1 1 1] \"point3 portal\" [-1 -1 2  -1 1 2  1 1 2  1 -1 2]\n",
    );
    assert!(e.to_string().contains("needs an image"), "{e}");
}

#[test]
fn equal_area_illuminance_and_errors() {
    let dir = temp_dir("pbrt-infinite-errors");
    write_exr(&dir, "white.exr", 64, 64, |_, _| (1.0, 1.0, 1.0));
    // A constant map of radiance 1 gives an upward patch the illuminance π, which pbrt-v4's
    // sum (2π/N² per pixel, half a pixel's solid angle) measures as π/2: E = 3 scales it by
    // 6/π, as in pbrt (the sum converges from below: 1 − 4/N² of it, 0.1 % short at 64²).
    let (d, _) = load_in(
        &dir,
        "WorldBegin\nLightSource \"infinite\" \"string filename\" \"white.exr\" \"float illuminance\" 3\n",
    );
    let LightDesc::EqualAreaEnvmap { scale, .. } = &d.lights[0] else { panic!() };
    assert!((scale - 6.0 / PI).abs() < 2e-3 * 6.0 / PI, "{scale}");
    // Only the lower hemisphere (the corner triangles) lit: no illuminance to scale.
    write_exr(&dir, "below.exr", 8, 8, |x, y| {
        let (u, v) = ((x as f32 + 0.5) / 4.0 - 1.0, (y as f32 + 0.5) / 4.0 - 1.0);
        if u.abs() + v.abs() > 1.0 {
            (1.0, 1.0, 1.0)
        } else {
            (0.0, 0.0, 0.0)
        }
    });
    let e = fail_in(
        &dir,
        "WorldBegin\nLightSource \"infinite\" \"string filename\" \"below.exr\" \"float illuminance\" 3\n",
    );
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("upper hemisphere"), "{e}");
    // pbrt-v4 refuses non-square images: an equirectangular map is not its format.
    write_exr(&dir, "latlong.exr", 16, 8, |_, _| (1.0, 1.0, 1.0));
    let e = fail_in(&dir, "WorldBegin\nLightSource \"infinite\" \"string filename\" \"latlong.exr\"\n");
    assert!(e.kind == ErrorKind::Invalid && e.to_string().contains("scene.pbrt:2:24"), "{e}");
    assert!(e.to_string().contains("16×8") && e.to_string().contains("square"), "{e}");
    let e = fail_in(&dir, "WorldBegin\nLightSource \"infinite\" \"string filename\" \"white.exr\" \"rgb L\" [1 1 1]\n");
    assert!(e.to_string().contains("both") && e.to_string().contains("scene.pbrt:2:13"), "{e}");
    let e = fail_in(&dir, "WorldBegin\nScale 1 2 1\nLightSource \"infinite\" \"string filename\" \"white.exr\"\n");
    assert!(e.to_string().contains("rotation") && e.to_string().contains("scene.pbrt:3:13"), "{e}");
    // A uniform scale is harmless (directions are normalised); a portal on the default light
    // is ignored, as pbrt ignores it, with a warning.
    let (d, warnings) =
        load_in(&dir, "WorldBegin\nScale 2 2 2\nLightSource \"infinite\" \"string filename\" \"white.exr\"\n");
    assert!(warnings.is_empty(), "{warnings:?}");
    environment(d);
    let (_, warnings) =
        load_in(&dir, "WorldBegin\nLightSource \"infinite\" \"point3 portal\" [0 0 0 1 0 0 1 1 0 0 1 0]\n");
    assert!(warnings.iter().any(|w| w.contains("portal") && w.contains("scene.pbrt:2:")), "{warnings:?}");
}

/// pbrt-v4 makes one light per triangle and normalises `power` by each triangle's own area, so
/// a mesh with `power` Φ emits Φ from every triangle: a quad of triangles of areas 0.5 and 1.5
/// becomes two emitting shapes of radiance Φ/(π·A) each, 2Φ in all, with one warning line.
/// A zero-area triangle is dropped. `L` (no `power`) keeps the mesh whole.
#[test]
fn power_on_a_mesh_is_per_triangle() {
    let quad =
        r#"Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 2 1 0 0 1 0 3 0 0] "integer indices" [0 1 3 1 2 3 0 1 4]"#;
    let (d, warnings) =
        load("area-power-mesh", &format!("WorldBegin\nAreaLightSource \"diffuse\" \"float power\" 10\n{quad}\n"));
    assert_eq!(d.shapes.len(), 2, "one shape per triangle of positive area");
    let emitted = |i: usize| d.shapes[i].emission.as_ref().and_then(Texture::constant).unwrap();
    assert!(near(emitted(0), Rgb::splat(10.0 / (PI * 0.5))), "{:?}", emitted(0));
    assert!(near(emitted(1), Rgb::splat(10.0 / (PI * 1.0))), "{:?}", emitted(1));
    assert_eq!(warnings.iter().filter(|w| w.contains("each triangle emits it")).count(), 1, "{warnings:?}");
    let scene = Scene::new(d).unwrap();
    let total: f32 = scene.lights().iter().map(|l| l.power()).sum();
    assert!((total - 20.0).abs() < 1e-3, "{total}");
    let (d, _) = load("area-l-mesh", &format!("WorldBegin\nAreaLightSource \"diffuse\" \"rgb L\" [1 1 1]\n{quad}\n"));
    assert_eq!(d.shapes.len(), 1);
}

/// pbrt-v4's `projection`: intensity scale × the image, which a direction reads by its
/// place on the image plane (pbrt's frame: the image's right toward +x, its top toward +y;
/// `fov` over the shorter side), falling off as 1/d² only; `power` normalises ∫ Y dω.
#[test]
fn projection_lights_project_their_image() {
    let dir = temp_dir("pbrt-projection");
    // 2 × 1: left pixel red, right pixel blue.
    write_exr(&dir, "slide.exr", 2, 1, |x, _| if x == 0 { (1.0, 0.0, 0.0) } else { (0.0, 0.0, 1.0) });
    let (d, warnings) = load_in(
        &dir,
        "WorldBegin\nTranslate 0 0 1\nLightSource \"projection\" \"string filename\" \"slide.exr\" \"float fov\" 60 \"float scale\" 3\n",
    );
    assert!(warnings.is_empty(), "{warnings:?}");
    let t = 30f32.to_radians().tan();
    let LightDesc::Projector { tan_half_fov, scale, .. } = &d.lights[0] else { panic!("{:?}", d.lights[0]) };
    assert!((tan_half_fov.x - 2.0 * t).abs() < 1e-6 && (tan_half_fov.y - t).abs() < 1e-6 && *scale == 3.0);
    let scene = Scene::new(d).unwrap();
    let light = &scene.lights()[0];
    let at = |p: Vec3| light.sample_li(p, Vec2::ZERO, Coverage::Complete).map(|s| (s.radiance, s.wi));
    // Straight ahead at distance 2, slightly right (+x) and left: blue and red, 3/d².
    let (l, wi) = at(Vec3::new(0.1, 0.0, 3.0)).expect("lit");
    let d2 = 0.01 + 4.0;
    assert!(near(l, Rgb::new(0.0, 0.0, 3.0 / d2)), "{l:?}");
    assert!((wi - Vec3::new(-0.1, 0.0, -2.0).normalize()).length() < 1e-5);
    let (l, _) = at(Vec3::new(-1.5, 0.5, 3.0)).expect("lit");
    assert!(near(l, Rgb::new(3.0 / (2.25 + 0.25 + 4.0), 0.0, 0.0)), "{l:?}");
    // Outside the image (beyond tan 30° vertically) and behind the light: dark.
    assert!(at(Vec3::new(0.0, 1.3, 3.0)).is_none() && at(Vec3::new(0.0, 0.0, -1.0)).is_none());
    // power: a constant white image of fov 90 on a square emits Φ: 4·atan(1/√3) sr of it.
    write_exr(&dir, "white.exr", 4, 4, |_, _| (1.0, 1.0, 1.0));
    let (d, _) =
        load_in(&dir, "WorldBegin\nLightSource \"projection\" \"string filename\" \"white.exr\" \"float power\" 10\n");
    let LightDesc::Projector { scale, .. } = &d.lights[0] else { panic!() };
    let solid_angle = 4.0 * (1.0f32 / 3f32.sqrt()).atan();
    // pbrt's sum over the 4 × 4 pixel centres, not the integral: within a few per cent.
    assert!((scale * solid_angle - 10.0).abs() < 0.05 * 10.0, "{scale}");
    let e = fail_in(&dir, "WorldBegin\nLightSource \"projection\" \"float fov\" 30\n");
    assert!(e.to_string().contains("filename"), "{e}");
}

/// pbrt-v4's `goniometric`: the intensity I × scale × the diagram's pixel (RGB averaged)
/// toward the direction of emission, the diagram's frame the light's with y and z swapped;
/// `power` divides by 4π × the diagram's mean; a diagram must be square.
#[test]
fn goniometric_lights_shape_their_intensity() {
    use lightpath::sampling::equal_area_sphere_to_square;
    let dir = temp_dir("pbrt-goniometric");
    // Pixel (x, y) of the 2 × 2 map: grey 1 + x + 2y (RGB (g, g, g) except one tinted pixel
    // whose average is its grey).
    write_exr(&dir, "diagram.exr", 2, 2, |x, y| {
        let g = 1.0 + x as f32 + 2.0 * y as f32;
        if (x, y) == (1, 1) {
            (g - 1.0, g, g + 1.0)
        } else {
            (g, g, g)
        }
    });
    let (d, warnings) = load_in(
        &dir,
        "WorldBegin\nTranslate 0 0 5\nLightSource \"goniometric\" \"string filename\" \"diagram.exr\" \"rgb I\" [1 0.5 0.25] \"float scale\" 2\n",
    );
    assert!(warnings.is_empty(), "{warnings:?}");
    let scene = Scene::new(d).unwrap();
    let light = &scene.lights()[0];
    for world in
        [Vec3::new(1.0, 0.5, 1.0), Vec3::new(-1.0, -0.2, 0.3), Vec3::new(0.4, -1.0, -0.7), Vec3::new(-0.3, 0.9, -0.8)]
    {
        let p = Vec3::new(0.0, 0.0, 5.0) + world.normalize() * 2.0;
        let s = light.sample_li(p, Vec2::ZERO, Coverage::Complete).expect("lit");
        // The direction of emission in the diagram's frame: (x, z, y).
        let uv = equal_area_sphere_to_square(Vec3::new(world.x, world.z, world.y).normalize());
        let (x, y) = ((uv.x * 2.0) as usize, (uv.y * 2.0) as usize);
        let g = 1.0 + x as f32 + 2.0 * y as f32;
        assert!(near(s.radiance, Rgb::new(1.0, 0.5, 0.25) * (2.0 * g / 4.0)), "{world}: {:?} vs grey {g}", s.radiance);
    }
    // power Φ: 4π · I · scale · mean = Φ.
    let (d, _) = load_in(
        &dir,
        "WorldBegin\nLightSource \"goniometric\" \"string filename\" \"diagram.exr\" \"float power\" 30\n",
    );
    let LightDesc::Goniometric { intensity, diagram, .. } = &d.lights[0] else { panic!("{:?}", d.lights[0]) };
    let mean = diagram.values.iter().sum::<f32>() / 4.0;
    assert!((4.0 * PI * intensity.g * mean - 30.0).abs() < 1e-3, "{intensity:?}");
    write_exr(&dir, "wide.exr", 4, 2, |_, _| (1.0, 1.0, 1.0));
    let e = fail_in(&dir, "WorldBegin\nLightSource \"goniometric\" \"string filename\" \"wide.exr\"\n");
    assert!(e.to_string().contains("square equal-area map"), "{e}");
}
