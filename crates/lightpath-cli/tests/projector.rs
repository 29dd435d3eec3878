//! A projector lighting a diffuse plane at its image plane (local z = 1): Mitsuba's scaling
//! makes the irradiance there π · scale · E wherever the image lands, so with direct lighting
//! only the plane's radiance is ρ · scale · E inside the image's rectangle and 0 outside,
//! exactly (a delta light leaves no noise where a pixel sees only lit or only unlit plane).

mod common;

use common::*;

#[test]
fn projected_constant_image_lights_its_plane_uniformly() {
    // The projector at the origin looks along −z with fov 60° along x of a square image: on
    // the plane z = −1 it covers |x|, |y| ≤ tan 30° ≈ 0.577. The camera at z = 1, fov 90°,
    // sees |x|, |y| ≤ 2 of that plane, 0.1 per pixel.
    let xml = r#"<scene version="3.0.0">
        <integrator type="path"><integer name="max_depth" value="2"/></integrator>
        <sensor type="perspective"><float name="fov" value="90"/>
            <transform name="to_world"><lookat origin="0, 0, 1" target="0, 0, -1" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
            <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="40"/><rfilter type="box"/></film>
        </sensor>
        <shape type="rectangle"><transform name="to_world"><scale value="3"/><translate z="-1"/></transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.25, 0.8"/></bsdf></shape>
        <emitter type="projector"><float name="fov" value="60"/><float name="scale" value="2"/>
            <rgb name="irradiance" value="1, 2, 0.5"/>
            <transform name="to_world"><lookat origin="0, 0, 0" target="0, 0, -1" up="0, 1, 0"/></transform></emitter>
    </scene>"#;
    let (film, _) = render_desc(load_str(xml));
    let want = [0.5 * 2.0 * 1.0, 0.25 * 2.0 * 2.0, 0.8 * 2.0 * 0.5];
    let half = 30f64.to_radians().tan();
    let (mut lit, mut dark) = (0, 0);
    for y in 0..40 {
        for x in 0..40 {
            // Pixel (x, y) covers [x0, x0 + 0.1] on the plane (the camera sees [−2, 2]).
            let (x0, y0) = (-2.0 + 0.1 * x as f64, -2.0 + 0.1 * y as f64);
            let inside = |a: f64| a >= -half && a + 0.1 <= half;
            let outside = |a: f64| a + 0.1 <= -half || a >= half;
            let m = film.pixels[y * 40 + x].mean();
            if inside(x0) && inside(y0) {
                lit += 1;
                for c in 0..3 {
                    assert!(
                        (m[c] - want[c]).abs() < 1e-4 * want[c],
                        "pixel ({x}, {y}) channel {c}: {} vs {}",
                        m[c],
                        want[c]
                    );
                }
            } else if outside(x0) || outside(y0) {
                dark += 1;
                assert_eq!(m, [0.0; 3], "pixel ({x}, {y}) lies outside the projected image");
            }
        }
    }
    assert!(lit >= 100 && dark >= 800, "{lit} lit, {dark} dark pixels checked");
}
