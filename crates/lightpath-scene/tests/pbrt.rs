//! The pbrt-v4 loader on small hand-written files: transforms and attributes, materials,
//! shapes, lights, the camera's handedness, includes, and errors with file:line:column.

mod common;

use common::{fail_pbrt as fail, load_pbrt as load, temp_dir};
use glam::{Mat4, Vec3};
use lightpath::color::Rgb;
use lightpath::scene::{BsdfDesc, FilterDesc, FilterProfile, FovAxis, LightDesc};
use lightpath::texture::Texture;
use lightpath_scene::{load_scene, ErrorKind};

const TRIANGLE: &str = r#"Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2]"#;

#[test]
fn camera_film_sampler_integrator() {
    let (d, warnings) = load(
        "camera",
        &format!(
            r#"LookAt 0 0 -5  0 0 0  0 1 0
Camera "perspective" "float fov" [30]
Film "rgb" "integer xresolution" [200] "integer yresolution" 100 "string filename" "x.exr"
Sampler "halton" "integer pixelsamples" 8
Integrator "bdpt" "integer maxdepth" [3]
WorldBegin
{TRIANGLE}"#
        ),
    );
    assert_eq!((d.film.width, d.film.height, d.sampler.spp), (200, 100, 8));
    assert_eq!(d.integrator.max_depth, Some(4), "pbrt's 3 bounces are 4 segments");
    assert!((d.camera.fov_degrees - 30.0).abs() < 1e-6 && d.camera.fov_axis == FovAxis::Smaller);
    let c = d.camera.to_world;
    assert!((c.transform_point3(Vec3::ZERO) - Vec3::new(0.0, 0.0, -5.0)).length() < 1e-5);
    assert!((c.transform_vector3(Vec3::Z) - Vec3::Z).length() < 1e-5, "looks along +z");
    // pbrt's image right is world +x here (left-handed camera): Mitsuba's camera +X (image
    // left) must map to world −x.
    assert!((c.transform_vector3(Vec3::X) + Vec3::X).length() < 1e-5, "{:?}", c.transform_vector3(Vec3::X));
    assert!(warnings.iter().any(|w| w.contains("bdpt")), "{warnings:?}");
}

/// pbrt-v4's imaging ratio, exposure time × ISO / 100: 1 by default, 2 for half a second at
/// ISO 400; a sensor lightpath does not model gets a warning, a white balance a matrix; a shutter
/// that never opens and a non-positive ISO are errors naming the line. A rendered image
/// scales by the ratio exactly (same seed, a power-of-two ratio).
#[test]
fn imaging_ratio_scales_the_image() {
    let scene = |camera: &str, film: &str| {
        format!(
            r#"Camera "perspective" {camera}
Film "rgb" "integer xresolution" 8 "integer yresolution" 8 {film}
Sampler "independent" "integer pixelsamples" 4
WorldBegin
LightSource "infinite" "rgb L" [0.5 0.5 0.5]
Translate 0 0 3
{TRIANGLE}"#
        )
    };
    let (plain, warnings) = load("imaging-plain", &scene("", ""));
    assert_eq!((plain.film.imaging_ratio, plain.film.white_balance), (1.0, None));
    assert!(!warnings.iter().any(|w| w.contains("sensor")), "{warnings:?}");
    let (bright, warnings) =
        load("imaging-bright", &scene(r#""float shutteropen" 0.25 "float shutterclose" 0.75"#, r#""float iso" 400"#));
    assert_eq!(bright.film.imaging_ratio, 2.0);
    assert!(warnings.is_empty(), "{warnings:?}");
    let render = |d: lightpath::scene::SceneDesc| {
        let scene = lightpath::scene::Scene::new(d).unwrap();
        let cancel = std::sync::atomic::AtomicBool::new(false);
        lightpath::render::render(&scene, &|| {}, &cancel).unwrap().0.develop()
    };
    let (a, b) = (render(plain), render(bright));
    assert!(a.data.iter().any(|p| p[0] > 0.0));
    assert!(a.data.iter().zip(&b.data).all(|(a, b)| a.map(|v| 2.0 * v) == *b), "the image doubles");
    let (_, warnings) =
        load("imaging-sensor", &scene("", r#""string sensor" "canon_eos_100d" "float whitebalance" 5000"#));
    assert!(warnings.iter().any(|w| w.contains("sensor") && w.contains("canon_eos_100d")), "{warnings:?}");
    // The CIE 1931 sensor's white balance maps every sample through its matrix: the image is
    // the plain one (same seed, same samples) through it, pixel by pixel.
    let (balanced, warnings) = load("imaging-balanced", &scene("", r#""float whitebalance" 3000"#));
    assert!(warnings.is_empty(), "{warnings:?}");
    let m = balanced.film.white_balance.expect("balanced");
    for (p, q) in a.data.iter().zip(&render(balanced).data) {
        let want = m * glam::Vec3::from(*p);
        assert!(
            (glam::Vec3::from(*q) - want).abs().max_element() < 1e-5 * want.max_element().max(1.0),
            "{q:?} against {want}"
        );
    }
    let sky = m * glam::Vec3::ONE;
    assert!(sky.z > 1.4 && sky.x < 0.8, "a 3000 K white balance cools the image: {sky}");
    let e = fail("imaging-shut", &scene(r#""float shutteropen" 1"#, ""));
    assert!(e.to_string().contains("scene.pbrt:1:8") && e.to_string().contains("shutter"), "{e}");
    let e = fail("imaging-iso", &scene("", r#""float iso" 0"#));
    assert!(e.to_string().contains("scene.pbrt:2:1") && e.to_string().contains("iso"), "{e}");
}

#[test]
fn attributes_transforms_materials_and_lights() {
    let text = format!(
        r#"WorldBegin
MakeNamedMaterial "gold" "string type" "conductor" "rgb eta" [0.2 0.4 1.1] "rgb k" [3 2.4 1.8] "float roughness" 0.04
MakeNamedMaterial "glass" "string type" "dielectric" "float eta" 1.33
AttributeBegin
  Translate 10 0 0
  Scale 2 2 2
  NamedMaterial "gold"
  {TRIANGLE}
AttributeEnd
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [1 2 3] "float scale" 2
  Rotate 90 0 0 1
  Material "diffuse" "rgb reflectance" [0.1 0.2 0.3]
  {TRIANGLE}
AttributeEnd
NamedMaterial "glass"
ReverseOrientation
{TRIANGLE}
LightSource "point" "rgb I" [5 5 5] "point3 from" [1 2 3]
LightSource "distant" "point3 from" [0 0 0] "point3 to" [0 -1 0] "rgb L" [1 1 1]
LightSource "infinite" "rgb L" [0.5 0.5 0.5]
"#
    );
    let (d, _) = load("attrs", &text);
    assert_eq!(d.shapes.len(), 3);
    // Translate then scale: (1, 0, 0) → (12, 0, 0).
    assert!((d.shapes[0].mesh.positions[1] - Vec3::new(12.0, 0.0, 0.0)).length() < 1e-6);
    let BsdfDesc::RoughConductor(g) = &d.shapes[0].material.front else { panic!("{:?}", d.shapes[0].material) };
    assert_eq!(g.alpha_u, Texture::value(0.2), "remaproughness: α = √0.04");
    assert_eq!(g.eta, Texture::Constant(Rgb::new(0.2, 0.4, 1.1)));
    // The attribute block's transform and light do not leak.
    assert!((d.shapes[1].mesh.positions[1] - Vec3::new(0.0, 1.0, 0.0)).length() < 1e-6);
    assert_eq!(d.shapes[1].emission, Some(Texture::Constant(Rgb::new(2.0, 4.0, 6.0))));
    assert_eq!(
        d.shapes[1].material.front,
        BsdfDesc::Diffuse { reflectance: Texture::Constant(Rgb::new(0.1, 0.2, 0.3)) }
    );
    assert_eq!(d.shapes[2].emission, None);
    assert!(matches!(&d.shapes[2].material.front, BsdfDesc::Dielectric(x) if x.int_ior == 1.33));
    // ReverseOrientation flips the winding (the front face) of a mesh without normals.
    assert_eq!(d.shapes[2].mesh.indices, vec![[0, 2, 1]]);
    assert!(matches!(d.lights[0], LightDesc::Point { position, .. } if position == Vec3::new(1.0, 2.0, 3.0)));
    assert!(matches!(d.lights[1], LightDesc::Directional { direction, .. } if (direction + Vec3::Y).length() < 1e-6));
    assert_eq!(d.lights[2], LightDesc::Constant { radiance: Rgb::splat(0.5) });
}

#[test]
fn front_faces_follow_vertex_normals_and_includes_resolve() {
    let dir = temp_dir("pbrt-include");
    std::fs::write(
        dir.join("geometry.pbrt"),
        r#"Shape "trianglemesh" "point3 P" [0 0 0 1 0 0 0 1 0] "integer indices" [0 1 2] "normal N" [0 0 -1 0 0 -1 0 0 -1]"#,
    )
    .unwrap();
    std::fs::write(dir.join("scene.pbrt"), "WorldBegin\nInclude \"geometry.pbrt\"\n").unwrap();
    let d = load_scene(&dir.join("scene.pbrt"), &[]).unwrap().desc;
    // Counter-clockwise winding faces +z, but the normals say −z: the winding is turned.
    assert_eq!(d.shapes[0].mesh.indices, vec![[0, 2, 1]]);
}

#[test]
fn errors_name_file_line_and_column() {
    let e = fail("unknown", "WorldBegin\n  Frobnicate 1 2 3\n");
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert!(e.to_string().contains("scene.pbrt:2:3") && e.to_string().contains("Frobnicate"), "{e}");
    let e = fail("string", "WorldBegin\nShape \"trianglemesh\n");
    assert!(e.to_string().contains("scene.pbrt:2:7") && e.to_string().contains("unterminated"), "{e}");
    let e = fail("number", "Translate 1 x 3\n");
    assert!(e.to_string().contains("scene.pbrt:1:13"), "{e}");
    let e = fail("named", "WorldBegin\nNamedMaterial \"nope\"\n");
    assert!(e.to_string().contains("scene.pbrt:2:15") && e.to_string().contains("nope"), "{e}");
    let e = fail("indices", &TRIANGLE.replace("[0 1 2]", "[0 1 7]"));
    assert!(e.to_string().contains("indices"), "{e}");
    let e = fail("include", "Include \"absent.pbrt\"\n");
    assert_eq!(e.kind, ErrorKind::Io);
    assert!(e.to_string().contains("absent.pbrt"), "{e}");
    let e = fail("attr", "AttributeEnd\n");
    assert!(e.to_string().contains("scene.pbrt:1:1"), "{e}");
}

/// `PixelFilter` with pbrt-v4's parameters and defaults (`filters.cpp`), unclipped (pbrt keeps
/// the whole filter at the border); without one, pbrt-v4's Gaussian.
#[test]
fn pixel_filters() {
    let filter = |line: &str| load("filter", &format!("{line}\nWorldBegin\n{TRIANGLE}")).0.film.filter;
    let sep = |x: FilterProfile, y: FilterProfile| FilterDesc::Separable { x, y, clip_to_image: false };
    let same = |f: FilterProfile| sep(f, f);
    let third = 1.0f32 / 3.0;
    let gauss = FilterProfile::Gaussian { stddev: 0.5, radius: 1.5 };
    assert_eq!(filter(""), same(gauss));
    assert_eq!(filter(r#"PixelFilter "gaussian""#), same(gauss));
    assert_eq!(filter(r#"PixelFilter "box""#), FilterDesc::Box);
    assert_eq!(
        filter(r#"PixelFilter "box" "float xradius" 1 "float yradius" [0.5]"#),
        sep(FilterProfile::Box { radius: 1.0 }, FilterProfile::Box { radius: 0.5 })
    );
    assert_eq!(
        filter(r#"PixelFilter "triangle" "float xradius" [1] "float yradius" [1]"#),
        same(FilterProfile::Tent { radius: 1.0 })
    );
    assert_eq!(filter(r#"PixelFilter "triangle""#), same(FilterProfile::Tent { radius: 2.0 }));
    assert_eq!(
        filter(r#"PixelFilter "gaussian" "float sigma" 0.25 "float xradius" 1"#),
        sep(
            FilterProfile::Gaussian { stddev: 0.25, radius: 1.0 },
            FilterProfile::Gaussian { stddev: 0.25, radius: 1.5 }
        )
    );
    assert_eq!(filter(r#"PixelFilter "mitchell""#), same(FilterProfile::Mitchell { b: third, c: third, radius: 2.0 }));
    assert_eq!(
        filter(r#"PixelFilter "mitchell" "float B" 0 "float C" 0.5"#),
        same(FilterProfile::Mitchell { b: 0.0, c: 0.5, radius: 2.0 })
    );
    assert_eq!(filter(r#"PixelFilter "sinc""#), same(FilterProfile::Lanczos { radius: 4.0, tau: 3.0 }));
    for (bad, what) in [
        (r#"PixelFilter "lanczos""#, "unsupported PixelFilter"),
        (r#"PixelFilter "box" "float xradius" -1"#, "xradius"),
        (r#"PixelFilter "gaussian" "float sigma" 0"#, "sigma"),
    ] {
        let e = fail("filter", &format!("{bad}\nWorldBegin\n{TRIANGLE}")).to_string();
        assert!(e.contains("scene.pbrt:1:") && e.contains(what), "{bad}: {e}");
    }
}

/// The film's window: `cropwindow` in fractions of the film, rounded up to pixels as pbrt
/// does, or `pixelbounds` in pixels; the image is the window, the camera still spans the
/// whole film; both at once, or a window outside the film, are errors.
#[test]
fn crop_windows_and_pixel_bounds() {
    let scene = |film: &str| {
        format!("Film \"rgb\" \"integer xresolution\" 100 \"integer yresolution\" 50 {film}\nWorldBegin\n{TRIANGLE}")
    };
    let (d, w) = load("crop", &scene(r#""float cropwindow" [0.25 0.755 0.1 0.5]"#));
    assert!(w.iter().all(|w| !w.contains("cropwindow")), "{w:?}");
    // x: ⌈25⌉ = 25 to ⌈75.5⌉ = 76; y: ⌈5⌉ = 5 to ⌈25⌉ = 25.
    assert_eq!((d.film.width, d.film.height), (51, 20));
    let c = d.film.crop.expect("a window");
    assert_eq!((c.full_width, c.full_height, c.x, c.y), (100, 50, 25, 5));
    let (d, _) = load("bounds", &scene(r#""integer pixelbounds" [10 30 0 50]"#));
    let c = d.film.crop.expect("a window");
    assert_eq!((d.film.width, d.film.height, c.x, c.y), (20, 50, 10, 0));
    let (d, _) = load("whole", &scene(r#""float cropwindow" [0 1 0 1]"#));
    assert!(d.film.crop.is_none() && d.film.width == 100);
    let e = fail("both", &scene(r#""float cropwindow" [0 1 0 1] "integer pixelbounds" [0 10 0 10]"#));
    assert!(e.to_string().contains("both"), "{e}");
    let e = fail("outside", &scene(r#""integer pixelbounds" [90 110 0 10]"#));
    assert!(e.to_string().contains("not a window of the 100×50 film"), "{e}");
    let e = fail("fraction", &scene(r#""float cropwindow" [0.5 1.5 0 1]"#));
    assert!(e.to_string().contains("[0, 1]"), "{e}");
}

/// An orthographic camera: parallel rays along the view axis from pbrt's screen window,
/// by default [−aspect, aspect] × [−1, 1] for a wide film, the image's right toward pbrt's
/// camera +x (pbrt's LookAt makes it cross(up, view direction)); a given symmetric
/// `screenwindow`; a lens or an off-centre window is refused.
/// pbrt's `realistic` camera: the lens file (mm, with comments) read and focused, errors for a
/// missing or malformed file naming it, the irradiance a uniform sky of radiance 1 gives the
/// film's centre (π R²/(z² + R²) through a stop of radius R at z from the film, 4 standard
/// errors), and the image the right way round (a light up and to the right of the view is up
/// and to the right in the image, as the perspective camera shows it).
#[test]
fn realistic_cameras() {
    use lightpath::scene::Projection;
    let dir = temp_dir("pbrt-realistic");
    // A biconvex singlet, f ≈ 51 mm, with a 16 mm stop behind it.
    std::fs::write(dir.join("singlet.dat"), "# radius sep n aperture\n50 6 1.5 20\n-50 2 1 20\n0 40 0 16 # the stop\n")
        .unwrap();
    let scene = |camera: &str, world: &str| {
        format!(
            "LookAt 0 0 0  0 0 1  0 1 0\n{camera}\nFilm \"rgb\" \"integer xresolution\" 9 \"integer yresolution\" 9 \"float diagonal\" 35\n\
             PixelFilter \"box\"\nSampler \"independent\" \"integer pixelsamples\" 4096\nWorldBegin\n{world}"
        )
    };
    let lens = "Camera \"realistic\" \"string lensfile\" \"singlet.dat\" \"float aperturediameter\" 16 \"float focusdistance\" 10";
    let render = |text: &str| {
        let path = dir.join("scene.pbrt");
        std::fs::write(&path, text).unwrap();
        let desc = load_scene(&path, &[]).unwrap_or_else(|e| panic!("{e}")).desc;
        let scene = lightpath::scene::Scene::new(desc.clone()).unwrap();
        let (film, _) = lightpath::render::render(&scene, &|| {}, &std::sync::atomic::AtomicBool::new(false)).unwrap();
        (desc, film)
    };
    let (desc, film) = render(&scene(lens, "LightSource \"infinite\" \"rgb L\" [1 1 1]\n"));
    let Projection::Realistic(system) = &desc.camera.projection else { panic!("{:?}", desc.camera.projection) };
    let elements = system.elements();
    assert_eq!((elements[0].curvature_radius, elements[2].aperture_radius), (0.05, 0.008));
    let z = elements[2].thickness as f64;
    assert!(z > 0.04 && z < 0.06, "focused 10 m away, the film sits {z} m behind the stop");
    let want = std::f64::consts::PI * 0.008f64.powi(2) / (z * z + 0.008f64.powi(2));
    let centre = &film.pixels[4 * 9 + 4];
    let (mean, se) = (centre.mean()[1], (centre.variance()[1] / 4096.0).sqrt());
    assert!((mean - want).abs() < 4.0 * se, "centre {mean} ± {se}, want {want}");
    // A light up and to the right: the brightest pixel is in the image's top right quarter.
    let light = "AttributeBegin\nAreaLightSource \"diffuse\" \"rgb L\" [50 50 50]\n\
                 Shape \"trianglemesh\" \"point3 P\" [0.5 0.5 10  1.5 0.5 10  1.5 1.5 10  0.5 1.5 10] \"integer indices\" [0 1 2 0 2 3]\n\
                 AttributeEnd\n";
    let brightest = |film: &lightpath::film::Film| {
        (0..81).max_by(|&a, &b| film.pixels[a].mean()[1].total_cmp(&film.pixels[b].mean()[1])).unwrap()
    };
    for camera in [lens, "Camera \"perspective\" \"float fov\" 30"] {
        let (_, film) = render(&scene(camera, light));
        let b = brightest(&film);
        assert!(b % 9 > 4 && b / 9 < 4, "{camera}: brightest pixel ({}, {})", b % 9, b / 9);
    }
    // Errors name the lens file.
    let e = fail("realistic-missing", &scene(lens, ""));
    assert!(e.to_string().contains("singlet.dat"), "{e}");
    std::fs::write(dir.join("bad.dat"), "50 6 1.5\n").unwrap();
    let e = load_scene(
        &{
            let path = dir.join("bad.pbrt");
            std::fs::write(&path, scene(&lens.replace("singlet.dat", "bad.dat"), "")).unwrap();
            path
        },
        &[],
    )
    .unwrap_err();
    assert!(e.to_string().contains("bad.dat") && e.to_string().contains("3 values"), "{e}");
    let e = fail("realistic-nofile", &scene("Camera \"realistic\"", ""));
    assert!(e.to_string().contains("lensfile"), "{e}");
}

/// A shaped stop (`aperture`) passes as much light as the round one of its radius R: the film
/// centre's irradiance under a sky of radiance 1 is ∫ A(p) cos⁴θ / z² dp over the stop's
/// square, with A the diaphragm scaled to average π/4 there. The integral is taken here by a
/// midpoint rule from the shapes' own definitions (the pentagon and star by half-planes and
/// triangles, not the renderer's drawing), and each render's centre is held to 4 standard
/// errors of it; an image of a disk (an EXR file) passes the round stop's light.
#[test]
fn realistic_aperture_shapes() {
    use lightpath::scene::Projection;
    let dir = temp_dir("pbrt-aperture");
    std::fs::write(dir.join("singlet.dat"), "50 6 1.5 20\n-50 2 1 20\n0 40 0 16\n").unwrap();
    let deg = |a: f64| a.to_radians();
    let half_planes = |p: (f64, f64), first: f64, apothem: f64| {
        (0..5).all(|k| {
            let a = deg(first + 72.0 * k as f64);
            p.0 * a.cos() + p.1 * a.sin() <= apothem
        })
    };
    let in_triangle = |p: (f64, f64), a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
        let side = |u: (f64, f64), v: (f64, f64)| (v.0 - u.0) * (p.1 - u.1) - (v.1 - u.1) * (p.0 - u.0);
        let (s0, s1, s2) = (side(a, b), side(b, c), side(c, a));
        (s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0) || (s0 <= 0.0 && s1 <= 0.0 && s2 <= 0.0)
    };
    let inner = deg(72.0).cos() / deg(36.0).cos();
    let polar = |r: f64, a: f64| (r * deg(a).cos(), r * deg(a).sin());
    let shapes: [(&str, Box<dyn Fn((f64, f64)) -> f64>); 4] = [
        ("square", Box::new(|p: (f64, f64)| (p.0.abs() < 0.5 && p.1.abs() < 0.5) as u8 as f64)),
        ("gaussian", Box::new(|p: (f64, f64)| ((-(p.0 * p.0 + p.1 * p.1)).exp() - (-1.0f64).exp()).max(0.0))),
        // Corners at 0.8 from 90° on, every 72°: edge normals at 54° − 72°k, apothem 0.8 cos 36°.
        ("pentagon", Box::new(move |p: (f64, f64)| half_planes(p, 54.0, 0.8 * deg(36.0).cos()) as u8 as f64)),
        // Inner corners at 0°, 72°, …; points of radius 1 at 36°, 108°, ….
        (
            "star",
            Box::new(move |p: (f64, f64)| {
                let tip = (0..5).any(|k| {
                    let a = 72.0 * k as f64;
                    in_triangle(p, polar(inner, a), polar(1.0, a + 36.0), polar(inner, a + 72.0))
                });
                (tip || half_planes(p, 36.0, inner * deg(36.0).cos())) as u8 as f64
            }),
        ),
    ];
    for (name, shape) in shapes {
        let text = format!(
            "LookAt 0 0 0  0 0 1  0 1 0\nCamera \"realistic\" \"string lensfile\" \"singlet.dat\" \"float aperturediameter\" 16 \
             \"float focusdistance\" 10 \"string aperture\" \"{name}\"\n\
             Film \"rgb\" \"integer xresolution\" 9 \"integer yresolution\" 9 \"float diagonal\" 35\n\
             PixelFilter \"box\"\nSampler \"independent\" \"integer pixelsamples\" 4096\nWorldBegin\n\
             LightSource \"infinite\" \"rgb L\" [1 1 1]\n"
        );
        let path = dir.join("scene.pbrt");
        std::fs::write(&path, text).unwrap();
        let desc = load_scene(&path, &[]).unwrap_or_else(|e| panic!("{e}")).desc;
        let Projection::Realistic(system) = &desc.camera.projection else { panic!() };
        let (z, r) = (system.elements()[2].thickness as f64, 0.008f64);
        let n = 600;
        let (mut sum, mut mean) = (0.0, 0.0);
        for i in 0..n {
            for j in 0..n {
                let (u, v) = (-1.0 + 2.0 * (i as f64 + 0.5) / n as f64, -1.0 + 2.0 * (j as f64 + 0.5) / n as f64);
                let s = shape((u, v));
                let rho2 = (u * u + v * v) * r * r;
                mean += s;
                sum += s * z * z / (z * z + rho2).powi(2);
            }
        }
        mean /= (n * n) as f64;
        let want = std::f64::consts::FRAC_PI_4 / mean * sum * (2.0 * r / n as f64).powi(2);
        let scene = lightpath::scene::Scene::new(desc).unwrap();
        let (film, _) = lightpath::render::render(&scene, &|| {}, &std::sync::atomic::AtomicBool::new(false)).unwrap();
        let centre = &film.pixels[4 * 9 + 4];
        let (got, se) = (centre.mean()[1], (centre.variance()[1] / 4096.0).sqrt());
        assert!((got - want).abs() < 4.0 * se, "{name}: centre {got} ± {se}, want {want}");
    }
    // An image of the round stop itself (a disk, from an EXR) passes the round stop's light,
    // π R²/(z² + R²) at the centre.
    exr::prelude::write_rgb_file(dir.join("disk.exr"), 64, 64, |x, y| {
        let (u, v) = ((x as f32 + 0.5) / 32.0 - 1.0, (y as f32 + 0.5) / 32.0 - 1.0);
        let inside = (u * u + v * v <= 1.0) as u8 as f32;
        (inside, inside, inside)
    })
    .unwrap();
    let text = "LookAt 0 0 0  0 0 1  0 1 0\nCamera \"realistic\" \"string lensfile\" \"singlet.dat\" \"float aperturediameter\" 16 \
                \"float focusdistance\" 10 \"string aperture\" \"disk.exr\"\n\
                Film \"rgb\" \"integer xresolution\" 9 \"integer yresolution\" 9 \"float diagonal\" 35\n\
                PixelFilter \"box\"\nSampler \"independent\" \"integer pixelsamples\" 4096\nWorldBegin\n\
                LightSource \"infinite\" \"rgb L\" [1 1 1]\n";
    let path = dir.join("scene.pbrt");
    std::fs::write(&path, text).unwrap();
    let desc = load_scene(&path, &[]).unwrap_or_else(|e| panic!("{e}")).desc;
    let Projection::Realistic(system) = &desc.camera.projection else { panic!() };
    let z = system.elements()[2].thickness as f64;
    let want = std::f64::consts::PI * 0.008f64.powi(2) / (z * z + 0.008f64.powi(2));
    let scene = lightpath::scene::Scene::new(desc).unwrap();
    let (film, _) = lightpath::render::render(&scene, &|| {}, &std::sync::atomic::AtomicBool::new(false)).unwrap();
    let centre = &film.pixels[4 * 9 + 4];
    let (got, se) = (centre.mean()[1], (centre.variance()[1] / 4096.0).sqrt());
    assert!((got - want).abs() < 4.0 * se, "disk image: centre {got} ± {se}, want {want}");

    // An aperture image that is not there is an error naming it.
    std::fs::write(
        &path,
        "Camera \"realistic\" \"string lensfile\" \"singlet.dat\" \"string aperture\" \"bokeh.png\"\nWorldBegin\n",
    )
    .unwrap();
    let e = load_scene(&path, &[]).unwrap_err().to_string();
    assert!(e.contains("bokeh.png"), "{e}");
}

#[test]
fn orthographic_cameras() {
    use glam::Vec2;
    use lightpath::camera::{Camera, CameraSample};
    use lightpath::scene::Projection;
    let scene = |camera: &str| {
        format!(
            "LookAt 0 0 -5  0 0 0  0 1 0\n{camera}\nFilm \"rgb\" \"integer xresolution\" 200 \"integer yresolution\" 100\nWorldBegin\n{TRIANGLE}"
        )
    };
    let corners = |d: &lightpath::scene::SceneDesc| {
        assert_eq!(d.camera.projection, Projection::Orthographic);
        let cam = Camera::new(&d.camera, 200, 100).unwrap();
        let ray = |x: f32, y: f32| {
            cam.generate_ray(&CameraSample { p_film: Vec2::new(x, y), p_lens: Vec2::ZERO, time: 0.0 }).ray
        };
        let (tl, br) = (ray(0.0, 0.0), ray(200.0, 100.0));
        assert!((tl.d - Vec3::Z).length() < 1e-6 && (br.d - Vec3::Z).length() < 1e-6, "parallel, along the view axis");
        (tl.o, br.o)
    };
    let (d, w) = load("ortho", &scene("Camera \"orthographic\""));
    assert!(w.iter().all(|w| !w.contains("Camera")), "{w:?}");
    let (tl, br) = corners(&d);
    // Camera +x = cross(+y, +z) = world +x: the image's left edge is at world x = −2, its top
    // at y = +1.
    assert!((tl.x + 2.0).abs() < 1e-4 && (tl.y - 1.0).abs() < 1e-4, "{tl}");
    assert!((br.x - 2.0).abs() < 1e-4 && (br.y + 1.0).abs() < 1e-4, "{br}");
    let (d, _) = load("ortho-window", &scene("Camera \"orthographic\" \"float screenwindow\" [-3 3 -0.5 0.5]"));
    let (tl, _) = corners(&d);
    assert!((tl.x + 3.0).abs() < 1e-4 && (tl.y - 0.5).abs() < 1e-4, "{tl}");
    let e = fail("ortho-lens", &scene("Camera \"orthographic\" \"float lensradius\" 0.1"));
    assert!(e.to_string().contains("lens"), "{e}");
    let e = fail("ortho-offcentre", &scene("Camera \"orthographic\" \"float screenwindow\" [0 1 0 1]"));
    assert!(e.to_string().contains("centred"), "{e}");
}

/// pbrt-v4's `spherical` camera: film point (u, v) looks along pbrt's direction for it, y
/// and z swapped (equirectangular: θ = πv from up, φ = 2πu from +x toward +z; equal-area:
/// the square's centre up, its corners down, the middle of its right edge +x, of its bottom
/// edge forward), placed by the camera transform (here `LookAt` down +z: pbrt camera space is
/// world space). A mapping pbrt does not have is an error.
#[test]
fn spherical_cameras() {
    use glam::Vec2;
    use lightpath::camera::{Camera, CameraSample};
    use lightpath::scene::{Projection, SphereMapping};
    let scene = |camera: &str| {
        format!("LookAt 0 0 0  0 0 1  0 1 0\n{camera}\nFilm \"rgb\" \"integer xresolution\" 64 \"integer yresolution\" 64\nWorldBegin\n{TRIANGLE}")
    };
    let cases = [
        (
            "\"string mapping\" \"equirectangular\"",
            SphereMapping::Equirectangular,
            vec![
                ([0.25, 0.5], Vec3::Z),
                ([0.0, 0.5], Vec3::X),
                ([0.5, 0.5], -Vec3::X),
                ([0.75, 0.5], -Vec3::Z),
                ([0.6, 0.0], Vec3::Y),
                ([0.1, 1.0], -Vec3::Y),
            ],
        ),
        (
            "",
            SphereMapping::EqualArea,
            vec![
                ([0.5, 0.5], Vec3::Y),
                ([0.0, 0.0], -Vec3::Y),
                ([1.0, 0.5], Vec3::X),
                ([0.0, 0.5], -Vec3::X),
                ([0.5, 1.0], Vec3::Z),
                ([0.5, 0.0], -Vec3::Z),
            ],
        ),
    ];
    for (params, mapping, points) in cases {
        let (d, w) = load("spherical", &scene(&format!("Camera \"spherical\" {params}")));
        assert!(w.iter().all(|w| !w.contains("Camera")), "{w:?}");
        assert_eq!(d.camera.projection, Projection::Spherical(mapping));
        let cam = Camera::new(&d.camera, 64, 64).unwrap();
        for ([u, v], want) in points {
            let s = CameraSample { p_film: Vec2::new(u * 64.0, v * 64.0), p_lens: Vec2::ZERO, time: 0.0 };
            let ray = cam.generate_ray(&s).ray;
            assert!(
                (ray.d - want).length() < 1e-5 && ray.o.length() < 1e-6,
                "{mapping:?} ({u}, {v}): {:?}, not {want}",
                ray.d
            );
        }
    }
    let e = fail("spherical-mapping", &scene("Camera \"spherical\" \"string mapping\" \"cubemap\""));
    assert!(e.to_string().contains("cubemap") && e.to_string().contains("scene.pbrt:2:"), "{e}");
    let (_, w) =
        load("spherical-wide", &scene("Camera \"spherical\"").replace("xresolution\" 64", "xresolution\" 128"));
    assert!(w.iter().any(|w| w.contains("equal-area")), "{w:?}");
}

/// An equal-area spherical camera at the centre of pbrt's equal-area environment map, the
/// light's transform swapping y and z as the camera does, renders the map itself: every
/// pixel of a 16 × 16 film sees its own texel (a map of 4 × 4 blocks of one colour each,
/// pixels inside a block exactly the block's colour, whatever the lookup's filter).
#[test]
fn a_spherical_camera_sees_the_environment_map_as_stored() {
    let dir = temp_dir("pbrt-spherical-env");
    let colour =
        |bx: usize, by: usize| [(bx + 1) as f32 * 0.2, (by + 1) as f32 * 0.15, ((bx * 3 + by) % 5) as f32 * 0.1 + 0.05];
    // PFM: a header, then rows bottom to top, little-endian (a negative scale).
    let mut pfm = b"PF\n16 16\n-1.0\n".to_vec();
    for y in (0..16).rev() {
        for x in 0..16 {
            for c in colour(x / 4, y / 4) {
                pfm.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    std::fs::write(dir.join("env.pfm"), pfm).unwrap();
    let text = r#"Camera "spherical"
Film "rgb" "integer xresolution" 16 "integer yresolution" 16
PixelFilter "box"
Sampler "independent" "integer pixelsamples" 16
WorldBegin
Transform [1 0 0 0  0 0 1 0  0 1 0 0  0 0 0 1]
LightSource "infinite" "string filename" "env.pfm"
"#;
    let path = dir.join("scene.pbrt");
    std::fs::write(&path, text).unwrap();
    let desc = load_scene(&path, &[]).unwrap_or_else(|e| panic!("{e}")).desc;
    let scene = lightpath::scene::Scene::new(desc).unwrap();
    let (film, _) = lightpath::render::render(&scene, &|| {}, &std::sync::atomic::AtomicBool::new(false)).unwrap();
    for y in 0..16 {
        for x in 0..16 {
            if [x % 4, y % 4].iter().any(|&i| i == 0 || i == 3) {
                continue; // a block's border pixels see the neighbouring block through a filter
            }
            let m = film.pixels[y * 16 + x].mean();
            let want = colour(x / 4, y / 4);
            for c in 0..3 {
                assert!((m[c] - want[c] as f64).abs() < 1e-4, "pixel ({x}, {y}): {m:?}, not {want:?}");
            }
        }
    }
}

/// `Attribute "target" …` gives defaults to the directives of its target: their own
/// parameters win, a later `Attribute` overrides an earlier one, attribute blocks scope them,
/// and a default a directive does not read draws no warning (pbrt-v4's `mayBeUnused`).
#[test]
fn attribute_defaults() {
    let (d, warnings) = load(
        "attribute",
        &format!(
            r#"WorldBegin
Attribute "material" "rgb reflectance" [0.1 0.2 0.3] "float roughness" 0.5
AttributeBegin
  Attribute "material" "rgb reflectance" [0.4 0.5 0.6]
  Material "diffuse"
  {TRIANGLE}
  Material "diffuse" "rgb reflectance" [0.7 0.8 0.9]
  {TRIANGLE}
AttributeEnd
Material "diffuse"
{TRIANGLE}
Attribute "light" "float scale" 2
LightSource "infinite" "rgb L" [0.5 0.5 0.5]
"#
        ),
    );
    let reflectance = |i: usize| match &d.shapes[i].material.front {
        BsdfDesc::Diffuse { reflectance: Texture::Constant(c) } => *c,
        other => panic!("{other:?}"),
    };
    assert_eq!(reflectance(0), Rgb::new(0.4, 0.5, 0.6), "the later Attribute");
    assert_eq!(reflectance(1), Rgb::new(0.7, 0.8, 0.9), "the directive's own parameter");
    assert_eq!(reflectance(2), Rgb::new(0.1, 0.2, 0.3), "the block's Attribute does not leak");
    assert_eq!(d.lights[0], LightDesc::Constant { radiance: Rgb::splat(1.0) });
    assert!(!warnings.iter().any(|w| w.contains("roughness")), "{warnings:?}");
    let e = fail("attribute-target", "WorldBegin\nAttribute \"camera\" \"float fov\" 30\n");
    assert!(e.to_string().contains("scene.pbrt:2:11") && e.to_string().contains("camera"), "{e}");
}

/// pbrt-v3's `TransformBegin`/`End` are read as pbrt-v4 reads them, as attribute blocks (the
/// material set inside does not leak), with a warning. Transforms given under `ActiveTransform
/// StartTime` or `EndTime` change only that one; a camera whose two transforms then differ
/// would move, which lightpath does not render, nor a moving area light or a moving shape in
/// an object definition (errors naming the line); a moving light is placed at its start
/// transform with a warning, as in pbrt.
#[test]
fn transform_blocks_and_active_transforms() {
    let (d, warnings) = load(
        "transform-blocks",
        &format!(
            r#"WorldBegin
TransformBegin
  Translate 10 0 0
  Material "conductor"
TransformEnd
{TRIANGLE}
ActiveTransform StartTime
Translate 0 5 0
ActiveTransform EndTime
Translate 0 5 0
ActiveTransform All
{TRIANGLE}
ActiveTransform EndTime
Translate 1 0 0
ActiveTransform All
LightSource "point" "rgb I" [1 1 1]
"#
        ),
    );
    assert!(warnings.iter().any(|w| w.contains("TransformBegin")), "{warnings:?}");
    assert!(matches!(d.shapes[0].material.front, BsdfDesc::Diffuse { .. }), "{:?}", d.shapes[0].material);
    assert!((d.shapes[0].mesh.positions[1] - Vec3::X).length() < 1e-6, "the block's translation does not leak");
    assert!((d.shapes[1].mesh.positions[1] - Vec3::new(1.0, 5.0, 0.0)).length() < 1e-6, "both transforms moved");
    assert!(matches!(d.lights[0], LightDesc::Point { position, .. } if position == Vec3::new(0.0, 5.0, 0.0)));
    assert!(warnings.iter().any(|w| w.contains("scene.pbrt:16:13") && w.contains("start transform")), "{warnings:?}");
    for (tag, text, needle) in [
        (
            "moving-light",
            format!("WorldBegin\nActiveTransform EndTime\nTranslate 1 0 0\nAreaLightSource \"diffuse\"\n{TRIANGLE}\n"),
            "area light",
        ),
        (
            "moving-in-object",
            format!("WorldBegin\nObjectBegin \"o\"\nActiveTransform EndTime\nTranslate 1 0 0\n{TRIANGLE}\nObjectEnd\n"),
            "ObjectBegin",
        ),
    ] {
        let e = fail(tag, &text);
        assert_eq!(e.kind, ErrorKind::Unsupported, "{tag}: {e}");
        assert!(e.to_string().contains(needle) && e.to_string().contains("scene.pbrt:"), "{tag}: {e}");
    }
    // A camera whose transforms differ moves: pbrt's world-from-camera at both times (the
    // inverses of the transforms at `Camera`), over the transform times, mirrored after.
    let (d, _) = load(
        "moving-camera",
        &format!("TransformTimes 0.5 2\nActiveTransform EndTime\nTranslate 1 0 0\nActiveTransform All\nCamera \"perspective\"\nWorldBegin\n{TRIANGLE}\n"),
    );
    let m = d.camera.motion.as_ref().expect("a moving camera");
    assert_eq!(m.times, [0.5, 2.0]);
    assert!(m.start.abs_diff_eq(glam::Mat4::IDENTITY, 1e-6), "{:?}", m.start);
    assert!(m.end.abs_diff_eq(glam::Mat4::from_translation(Vec3::new(-1.0, 0.0, 0.0)), 1e-6), "{:?}", m.end);
    assert!(m.local.abs_diff_eq(glam::Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)), 1e-6), "{:?}", m.local);
    assert!(d.camera.to_world.abs_diff_eq(m.start * m.local, 1e-6));
    let (d, _) = load("still-camera", &format!("Camera \"perspective\"\nWorldBegin\n{TRIANGLE}\n"));
    assert!(d.camera.motion.is_none());
    // WorldBegin resets both transforms and makes both active again.
    let (d, _) = load("world-resets", &format!("ActiveTransform EndTime\nTranslate 1 0 0\nWorldBegin\n{TRIANGLE}\n"));
    assert_eq!(d.shapes.len(), 1);
    let e = fail("active-transform", "ActiveTransform Sometimes\n");
    assert!(e.to_string().contains("scene.pbrt:1:17") && e.to_string().contains("StartTime"), "{e}");
    let e = fail("transform-times", "WorldBegin\nTransformTimes 0 1\n");
    assert!(e.to_string().contains("scene.pbrt:2:1") && e.to_string().contains("WorldBegin"), "{e}");
}

/// pbrt-v4's `Option` directive: `seed` seeds a sampler that names no seed of its own, options
/// lightpath does not implement are warned about, an unknown option or a malformed value is an
/// error naming the line. `ColorSpace "srgb"` is lightpath's own; another is refused.
#[test]
fn options_and_color_spaces() {
    let scene = |head: &str| format!("{head}\nWorldBegin\n{TRIANGLE}\n");
    let (d, _) = load("option-seed", &scene("Option \"seed\" 7\nColorSpace \"srgb\""));
    assert_eq!(d.sampler.seed, 7);
    let (d, _) = load("option-seed-sampler", &scene("Option \"seed\" 7\nSampler \"zsobol\" \"integer seed\" 3"));
    assert_eq!(d.sampler.seed, 3, "the sampler's own seed wins");
    let (_, warnings) = load("option-jitter", &scene("Option \"disablepixeljitter\" true"));
    assert!(warnings.iter().any(|w| w.contains("disablepixeljitter") && w.contains("ignored")), "{warnings:?}");
    let (_, warnings) = load("option-filtering", &scene("Option \"disable_texture_filtering\" true"));
    assert!(!warnings.iter().any(|w| w.contains("filtering")), "{warnings:?}");
    for (tag, head, needle) in [
        ("option-unknown", "Option \"frobnicate\" true", "scene.pbrt:1:8"),
        ("option-bool", "Option \"forcediffuse\" maybe", "scene.pbrt:1:23"),
        ("option-seed-bad", "Option \"seed\" 1.5", "scene.pbrt:1:15"),
    ] {
        let e = fail(tag, &scene(head));
        assert!(e.to_string().contains(needle), "{tag}: {e}");
    }
    let e = fail("colorspace", &scene("ColorSpace \"rec2020\""));
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert!(e.to_string().contains("scene.pbrt:1:12") && e.to_string().contains("rec2020"), "{e}");
}

/// pbrt-v4 reads gzip-compressed scene files and PLY meshes (names ending in `.gz`), as
/// pbrt-v4-scenes' fur curves are shipped; a corrupt archive is an error naming the file and
/// the line that included it.
#[test]
fn gzip_compressed_includes_and_meshes() {
    use std::io::Write;
    let dir = temp_dir("pbrt-gzip");
    let gzip = |name: &str, bytes: &[u8]| {
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        e.write_all(bytes).unwrap();
        std::fs::write(dir.join(name), e.finish().unwrap()).unwrap();
    };
    gzip("geometry.pbrt.gz", format!("Material \"conductor\"\n{TRIANGLE}\n").as_bytes());
    let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
               element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n2 0 0\n0 2 0\n3 0 1 2\n";
    gzip("tri.ply.gz", ply.as_bytes());
    std::fs::write(dir.join("broken.pbrt.gz"), b"not gzip at all").unwrap();
    std::fs::write(
        dir.join("scene.pbrt"),
        "WorldBegin\nInclude \"geometry.pbrt.gz\"\nShape \"plymesh\" \"string filename\" \"tri.ply.gz\"\n",
    )
    .unwrap();
    let d = load_scene(&dir.join("scene.pbrt"), &[]).unwrap().desc;
    assert_eq!(d.shapes.len(), 2);
    assert!(matches!(d.shapes[0].material.front, BsdfDesc::RoughConductor(_) | BsdfDesc::Conductor(_)));
    assert!((d.shapes[1].mesh.positions[1] - Vec3::new(2.0, 0.0, 0.0)).length() < 1e-6);
    std::fs::write(dir.join("broken.pbrt"), "WorldBegin\n  Include \"broken.pbrt.gz\"\n").unwrap();
    let e = load_scene(&dir.join("broken.pbrt"), &[]).unwrap_err();
    assert!(e.to_string().contains("broken.pbrt:2:11") && e.to_string().contains("gzip"), "{e}");
}

/// Shapes and object instances whose start and end transforms differ move: a shape becomes an
/// object of its own in its object space, placed by an instance moving from the start to the
/// end transform over `TransformTimes` (pbrt's default 0 to 1), and the camera's shutter
/// spans `shutteropen` to `shutterclose`.
#[test]
fn moving_shapes_and_instances() {
    let text = format!(
        r#"TransformTimes 0.25 0.75
Camera "perspective" "float shutteropen" 0.2 "float shutterclose" 0.8
WorldBegin
AttributeBegin
  Translate 1 0 0
  ActiveTransform EndTime
  Translate 0 2 0
  ActiveTransform All
  {TRIANGLE}
AttributeEnd
ObjectBegin "o"
  {TRIANGLE}
ObjectEnd
AttributeBegin
  ActiveTransform StartTime
  Scale 2 2 2
  ActiveTransform All
  ObjectInstance "o"
AttributeEnd
{TRIANGLE}
LightSource "infinite"
"#
    );
    let (d, warnings) = load("moving", &text);
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(d.camera.shutter, [0.2, 0.8]);
    assert_eq!(d.shapes.len(), 1, "the still triangle");
    assert_eq!((d.groups.len(), d.instances.len()), (2, 2));
    let m = d.instances.iter().map(|i| i.motion.clone().expect("both move")).collect::<Vec<_>>();
    let moved = |m: Mat4| m.transform_point3(Vec3::X);
    // The moving shape: its group holds the triangle in object space.
    let shape = &d.instances[0];
    assert!((d.groups[shape.group as usize].shapes[0].mesh.positions[1] - Vec3::X).length() < 1e-6);
    assert!((moved(shape.to_world) - Vec3::new(2.0, 0.0, 0.0)).length() < 1e-6);
    assert!((moved(m[0].end) - Vec3::new(2.0, 2.0, 0.0)).length() < 1e-6);
    assert_eq!(m[0].times, [0.25, 0.75]);
    // The instance: scaled at the start only.
    assert!((moved(d.instances[1].to_world) - Vec3::new(2.0, 0.0, 0.0)).length() < 1e-6);
    assert!((moved(m[1].end) - Vec3::X).length() < 1e-6);
    let scene = lightpath::scene::Scene::new(d).unwrap();
    assert!(scene.moves());
}

/// The integrator's `lightsampler`: pbrt-v4's `bvh` when absent, `power` and `uniform` as
/// named, `exhaustive` rendered with the BVH (with a warning), anything else an error at its
/// line.
#[test]
fn light_samplers() {
    use lightpath::scene::LightSampler;
    let with = |rule: &str| format!("Integrator \"volpath\" {rule}\nWorldBegin\nLightSource \"point\"\n{TRIANGLE}\n");
    assert_eq!(load("ls_default", &with("")).0.integrator.light_sampler, LightSampler::Bvh);
    for (name, rule) in [("bvh", LightSampler::Bvh), ("power", LightSampler::Power), ("uniform", LightSampler::Uniform)]
    {
        let (d, warnings) = load(name, &with(&format!("\"string lightsampler\" \"{name}\"")));
        assert_eq!(d.integrator.light_sampler, rule);
        assert!(warnings.is_empty(), "{warnings:?}");
    }
    let (d, warnings) = load("ls_exhaustive", &with("\"string lightsampler\" \"exhaustive\""));
    assert_eq!(d.integrator.light_sampler, LightSampler::Bvh);
    assert!(warnings.iter().any(|w| w.contains("exhaustive")), "{warnings:?}");
    let e = fail("ls_unknown", &with("\"string lightsampler\" \"nearest\""));
    assert!(e.to_string().contains("scene.pbrt:1:1") && e.to_string().contains("nearest"), "{e}");
}
