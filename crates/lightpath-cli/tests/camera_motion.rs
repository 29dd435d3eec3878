//! A moving camera (pbrt-v4's animated camera transform) against a closed form: an
//! orthographic camera sliding along x past the edge of an emitting half-plane sees it, at
//! each pixel, for the fraction of the shutter interval before the edge passes, a linear
//! ramp across the image.

mod common;

use common::*;

/// The camera moves from x = 0 to x = 2 over the shutter; its view spans camera x ∈ [−1, 1]
/// (pbrt's image +x is camera +x, which `LookAt` down +z makes world +x), the light covers
/// world x < 0. The pixel column at camera x = u sees it while u + 2t < 0: a fraction
/// clamp(−u/2, 0, 1) of the shutter, from 1/2 at the left edge to 0 at the centre, none on the
/// right half. Each sample sees the light or not, so a column's 32 pixels × N samples have the
/// binomial standard error √(f(1 − f)/(32N)): every column within 4.5σ (α ≈ 2·10⁻⁴ over the
/// image), the dark ones exactly 0. A camera standing still at either end, or moving the other
/// way, fails.
#[test]
fn a_sliding_camera_blurs_an_edge_into_a_ramp() {
    let dir = std::env::temp_dir().join(format!("lightpath-camera-motion-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let render = |motion: &str| {
        let text = format!(
            r#"LookAt 0 0 -5  0 0 0  0 1 0
{motion}
Camera "orthographic" "float screenwindow" [-1 1 -1 1]
Film "rgb" "integer xresolution" 32 "integer yresolution" 32 "string filename" "x.exr"
PixelFilter "box"
Sampler "independent" "integer pixelsamples" 512
WorldBegin
AttributeBegin
AreaLightSource "diffuse" "rgb L" [1 1 1] "bool twosided" true
Shape "trianglemesh" "point3 P" [-100 -100 0  0 -100 0  0 100 0  -100 100 0] "integer indices" [0 1 2 0 2 3]
AttributeEnd
"#
        );
        let path = dir.join("scene.pbrt");
        std::fs::write(&path, text).unwrap();
        render_desc(load(&path, &[])).0
    };
    let check = |film: &lightpath::film::Film| -> Result<(), String> {
        let (w, n) = (film.width as usize, film.pixels[0].count as f64);
        for x in 0..w {
            let u = -1.0 + (x as f64 + 0.5) * 2.0 / w as f64;
            let f = (-u / 2.0).clamp(0.0, 1.0);
            let mean = (0..film.height as usize).map(|y| film.pixels[y * w + x].mean()[1]).sum::<f64>() / 32.0;
            let se = (f * (1.0 - f) / (32.0 * n)).sqrt();
            let ok = if se == 0.0 { mean == f } else { ((mean - f) / se).abs() < 4.5 };
            if !ok {
                return Err(format!("column {x}: {mean}, expected {f} ± {se}"));
            }
        }
        Ok(())
    };
    // Camera-from-world is the transform at `Camera`: at the end time, moved by −2 along x,
    // so that world-from-camera moves the camera by +2.
    let moving = render("ActiveTransform EndTime\nTranslate -2 0 0\nActiveTransform All");
    check(&moving).unwrap();
    for (what, motion) in [
        ("still at the start", ""),
        ("still at the end", "Translate -2 0 0"),
        ("moving the other way", "ActiveTransform EndTime\nTranslate 2 0 0\nActiveTransform All"),
    ] {
        assert!(check(&render(motion)).is_err(), "{what} passed");
    }
}
