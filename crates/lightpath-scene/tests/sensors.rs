//! Mitsuba's measuring sensors (`radiancemeter`, `distant`, `irradiancemeter`), loaded and
//! rendered, against answers known in closed form. Statistical checks use fixed seeds and 4σ
//! from the render's own per-sample variance.

mod common;
use common::temp_dir;
use lightpath::film::Pixel;
use lightpath_scene::load_mitsuba_str;

/// A one-pixel box-filtered film.
const FILM: &str = r#"<film type="hdrfilm"><integer name="width" value="1"/><integer name="height" value="1"/>
    <rfilter type="box"/></film>"#;

/// A 2×2 emitter of radiance (1, 2, 3) in the plane z = 0, facing +z, under a uniform sky of
/// radiance 0.25.
const WORLD: &str = r#"<emitter type="constant"><rgb name="radiance" value="0.25"/></emitter>
    <shape type="rectangle"><emitter type="area"><rgb name="radiance" value="1, 2, 3"/></emitter></shape>"#;

/// The one pixel of Mitsuba scene `body` rendered at `spp`, with its warnings.
fn measure(body: &str, spp: u32) -> (Pixel, Vec<String>) {
    let xml = format!(
        r#"<scene version="3.0.0"><integrator type="path"><integer name="max_depth" value="4"/></integrator>{body}</scene>"#
    );
    let loaded = load_mitsuba_str(&xml, &temp_dir("sensors"), &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut desc = loaded.desc;
    desc.sampler.spp = spp;
    let scene = lightpath::scene::Scene::new(desc).unwrap();
    let (film, _) = lightpath::render::render(&scene, &|| {}, &std::sync::atomic::AtomicBool::new(false)).unwrap();
    assert_eq!((film.width, film.height), (1, 1));
    (film.pixels[0], loaded.warnings)
}

/// The error of loading Mitsuba scene `body`.
fn refuse(body: &str) -> String {
    let xml = format!(r#"<scene version="3.0.0">{body}</scene>"#);
    load_mitsuba_str(&xml, &temp_dir("sensors"), &[]).map(|_| ()).expect_err("should not load").to_string()
}

/// Asserts each channel's mean is within 4σ of `expected` (σ from the samples' variance;
/// exact agreement to 1e-5 where every sample is the same).
fn assert_mean(p: &Pixel, expected: [f64; 3], what: &str) {
    let (m, v) = (p.mean(), p.variance());
    for c in 0..3 {
        let se = (v[c] / p.count as f64).sqrt();
        assert!(
            (m[c] - expected[c]).abs() <= 4.0 * se + 1e-5 * expected[c].abs().max(1.0),
            "{what}: channel {c}: {} against {} (σ of the mean {se})",
            m[c],
            expected[c]
        );
    }
}

/// A radiance meter sees exactly the radiance along its ray: the emitter it looks at (from
/// `origin` and `direction`, or from a `to_world`, which wins over them), or the sky past it.
#[test]
fn radiancemeter_measures_along_its_ray() {
    let meter = |placement: &str| {
        format!(r#"<sensor type="radiancemeter">{placement}<sampler type="independent"/>{FILM}</sensor>{WORLD}"#)
    };
    let (p, _) = measure(
        &meter(r#"<point name="origin" value="0.5, 0.2, 3"/><vector name="direction" value="-0.1, 0, -1"/>"#),
        16,
    );
    assert_mean(&p, [1.0, 2.0, 3.0], "onto the emitter");
    assert_eq!(p.variance(), [0.0; 3], "one ray, one value");
    let (p, _) =
        measure(&meter(r#"<point name="origin" value="0.5, 0.2, 3"/><vector name="direction" value="0, 0, 1"/>"#), 16);
    assert_mean(&p, [0.25; 3], "away from it");
    let looking_away = r#"<transform name="to_world"><lookat origin="0, 0, 2" target="0, 0, 5"/></transform>
        <point name="origin" value="0, 0, 2"/><vector name="direction" value="0, 0, -1"/>"#;
    assert_mean(&measure(&meter(looking_away), 16).0, [0.25; 3], "to_world wins");
    // The default: from the origin along +z, which leaves the emitter's plane upward.
    assert_mean(&measure(&meter(""), 16).0, [0.25; 3], "default placement");
    // The emitter is one-sided: from below it is black (and hides the sky).
    let below = r#"<point name="origin" value="0, 0, -2"/><vector name="direction" value="0, 0, 1"/>"#;
    assert_mean(&measure(&meter(below), 16).0, [0.0; 3], "its back");
}

/// A distant sensor without a target averages over the cross-section of the scene's bounding
/// sphere: for the 2×2 emitter alone (sphere radius √2, disk area 2π) seen face-on, a ray hits
/// it with probability 4 / 2π, and otherwise sees the sky. A target point sees only what lies
/// on its line; a target shape averages over its points (here half on the emitter, half off).
#[test]
fn distant_sensor_targets() {
    let sensor = |inner: &str| {
        format!(
            r#"<sensor type="distant"><vector name="direction" value="0, 0, -1"/>{inner}<sampler type="independent"/>{FILM}</sensor>{WORLD}"#
        )
    };
    let (p, _) = measure(&sensor(""), 1 << 16);
    let hit = 4.0 / (2.0 * std::f64::consts::PI);
    assert_mean(&p, [1.0, 2.0, 3.0].map(|l| hit * l + (1.0 - hit) * 0.25), "the scene's cross-section");
    assert!(p.variance()[0] > 0.0);

    let (p, _) = measure(&sensor(r#"<point name="target" value="0.9, -0.9, 5"/>"#), 16);
    assert_mean(&p, [1.0, 2.0, 3.0], "a point over the emitter");
    let (p, _) = measure(&sensor(r#"<point name="target" value="1.1, 0, 0"/>"#), 16);
    assert_mean(&p, [0.25; 3], "a point beside it");

    // A 1×2 target from x = 0.5 to 1.5: half of it over the emitter. It does not occlude.
    let target = r#"<shape type="rectangle" name="target"><transform name="to_world">
        <scale x="0.5"/><translate x="1" z="0.5"/></transform></shape>"#;
    let (p, _) = measure(&sensor(target), 1 << 16);
    assert_mean(&p, [1.0, 2.0, 3.0].map(|l| 0.5 * l + 0.5 * 0.25), "a target shape");

    // `to_world` looks along its +z: from below, the one-sided emitter is black.
    let from_below = r#"<sensor type="distant"><transform name="to_world"><lookat origin="0, 0, 0" target="0, 0, 1" up="0, 1, 0"/></transform>
        <point name="target" value="0, 0, 0"/><sampler type="independent"/>"#;
    assert_mean(&measure(&format!("{from_below}{FILM}</sensor>{WORLD}"), 16).0, [0.0; 3], "from below");
}

/// Under a uniform sky of radiance L and nothing else, the irradiance over any surface open to
/// it is π·L, whatever the point and direction drawn: every sample is π·L (a rectangle, a
/// sphere, a tilted disk). A small meter facing a disk emitter measures the disk's view factor.
#[test]
fn irradiancemeter_measures_over_its_shape() {
    let sky = r#"<emitter type="constant"><rgb name="radiance" value="0.5, 1, 2"/></emitter>"#;
    let meter = format!(r#"<sensor type="irradiancemeter"><sampler type="independent"/>{FILM}</sensor>"#);
    let pi = std::f64::consts::PI;
    for shape in [
        r#"<shape type="rectangle"><transform name="to_world"><scale value="0.3"/><translate z="1"/></transform>"#,
        r#"<shape type="sphere"><point name="center" value="1, 2, 3"/><float name="radius" value="0.5"/>"#,
        r#"<shape type="disk"><transform name="to_world"><rotate x="1" angle="70"/></transform>"#,
    ] {
        let (p, _) = measure(&format!("{sky}{shape}{meter}</shape>"), 64);
        assert_mean(&p, [0.5 * pi, pi, 2.0 * pi], shape);
        assert!(p.variance().iter().all(|&v| v < 1e-9), "{shape}: every sample is π·L");
    }

    // A small meter 1 above the centre of a disk emitter of radius r = 0.5 and radiance (1, 2, 3),
    // facing it, with a black sky: E = π·L·r² / (r² + h²) (the disk's view factor).
    let disk_below = r#"<shape type="disk"><transform name="to_world"><scale value="0.5"/></transform>
        <emitter type="area"><rgb name="radiance" value="1, 2, 3"/></emitter></shape>"#;
    let small_meter = format!(
        r#"<shape type="rectangle" ><transform name="to_world"><scale value="0.01"/><rotate x="1" angle="180"/><translate z="1"/></transform>{meter}</shape>"#
    );
    let (p, warnings) = measure(&format!("{disk_below}{small_meter}"), 1 << 16);
    let view = 0.25 / (0.25 + 1.0);
    assert_mean(&p, [1.0, 2.0, 3.0].map(|l| pi * l * view), "facing a disk");
    assert!(warnings.is_empty(), "{warnings:?}");
}

/// The meters measure one value: a larger film is refused, and so are an irradiancemeter
/// outside a shape or with a `to_world` of its own, a radiancemeter with only half of its
/// origin and direction, and a distant sensor with both `direction` and `to_world`.
/// A filter other than the box is replaced by it for the irradiancemeter, with a warning.
#[test]
fn meters_refuse_what_they_cannot_measure() {
    let big = r#"<sensor type="radiancemeter"><film type="hdrfilm"><integer name="width" value="2"/><integer name="height" value="1"/></film></sensor>"#;
    let e = refuse(big);
    assert!(e.contains("1×1") && e.contains(":1"), "{e}");
    assert!(refuse(r#"<sensor type="radiancemeter"/>"#).contains("found 768×576"));
    let e = refuse(&format!(r#"<sensor type="irradiancemeter">{FILM}</sensor>"#));
    assert!(e.contains("nested in a shape"), "{e}");
    let e = refuse(&format!(
        r#"<shape type="rectangle"><sensor type="irradiancemeter"><transform name="to_world"><translate x="1"/></transform>{FILM}</sensor></shape>"#
    ));
    assert!(e.contains("no to_world"), "{e}");
    let e = refuse(&format!(r#"<sensor type="radiancemeter"><point name="origin" value="0, 0, 1"/>{FILM}</sensor>"#));
    assert!(e.contains("both origin and direction"), "{e}");
    let e = refuse(&format!(
        r#"<sensor type="distant"><vector name="direction" value="0, 0, -1"/><transform name="to_world"><translate x="1"/></transform>{FILM}</sensor>"#
    ));
    assert!(e.contains("not both"), "{e}");
    let e = refuse(&format!(r#"<shape type="rectangle"><sensor type="perspective">{FILM}</sensor></shape>"#));
    assert!(e.contains("irradiancemeter"), "{e}");

    let gaussian = r#"<film type="hdrfilm"><integer name="width" value="1"/><integer name="height" value="1"/></film>"#;
    let (p, warnings) = measure(
        &format!(
            r#"<emitter type="constant"/><shape type="rectangle"><sensor type="irradiancemeter">{gaussian}</sensor></shape>"#
        ),
        4,
    );
    assert_mean(&p, [std::f64::consts::PI; 3], "box filter put in");
    assert!(warnings.iter().any(|w| w.contains("box filter")), "{warnings:?}");
}

/// The first sensor in the file is the one rendered, whether a shape holds it or not (Mitsuba
/// lists them in that order and renders the first).
#[test]
fn the_first_sensor_in_the_file_is_used() {
    let sky = r#"<emitter type="constant"><rgb name="radiance" value="0.5"/></emitter>"#;
    let meter_shape = format!(r#"<shape type="rectangle"><sensor type="irradiancemeter">{FILM}</sensor></shape>"#);
    let radiance = format!(r#"<sensor type="radiancemeter">{FILM}</sensor>"#);
    let (p, warnings) = measure(&format!("{sky}{meter_shape}{radiance}"), 4);
    assert_mean(&p, [0.5 * std::f64::consts::PI; 3], "the irradiancemeter first");
    assert!(warnings.iter().any(|w| w.contains("extra")), "{warnings:?}");
    let (p, _) = measure(&format!("{sky}{radiance}{meter_shape}"), 4);
    assert_mean(&p, [0.5; 3], "the radiancemeter first");
}

/// A `batch` renders its sensors side by side, each on its slice of the film, in order: two
/// radiance meters on a 2×1 film give the emitter's radiance and the sky's. The film's width
/// must split evenly, and the batch needs a sensor.
#[test]
fn batch_renders_its_sensors_side_by_side() {
    let meter = |origin: &str, direction: &str| {
        format!(
            r#"<sensor type="radiancemeter"><point name="origin" value="{origin}"/><vector name="direction" value="{direction}"/>{FILM}</sensor>"#
        )
    };
    let (onto, away) = (meter("0.3, 0.2, 2", "0, 0, -1"), meter("0, 0, 2", "0, 1, 0"));
    let film = |w: u32| {
        format!(
            r#"<film type="hdrfilm"><integer name="width" value="{w}"/><integer name="height" value="1"/><rfilter type="box"/></film>"#
        )
    };
    let xml = format!(
        r#"<scene version="3.0.0"><sensor type="batch">{onto}{away}<sampler type="independent"><integer name="sample_count" value="8"/></sampler>{}</sensor>{WORLD}</scene>"#,
        film(2)
    );
    let loaded = load_mitsuba_str(&xml, &temp_dir("sensors"), &[]).unwrap_or_else(|e| panic!("{e}"));
    let scene = lightpath::scene::Scene::new(loaded.desc).unwrap();
    let (f, _) = lightpath::render::render(&scene, &|| {}, &std::sync::atomic::AtomicBool::new(false)).unwrap();
    assert_mean(&f.pixels[0], [1.0, 2.0, 3.0], "the first slice");
    assert_mean(&f.pixels[1], [0.25; 3], "the second");

    let e = refuse(&format!(r#"<sensor type="batch">{onto}{away}{}</sensor>"#, film(3)));
    assert!(e.contains("divide evenly"), "{e}");
    let e = refuse(&format!(r#"<sensor type="batch">{}</sensor>"#, film(2)));
    assert!(e.contains("at least one nested <sensor>"), "{e}");
}
