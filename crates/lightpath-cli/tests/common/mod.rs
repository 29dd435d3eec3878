//! Shared helpers of the integration tests: rendering in-process, reading EXR references, and
//! per-pixel tests against analytic answers (the z-tests of `shared/references/README.md` are
//! `lightpath::stats`).
#![allow(dead_code)] // each test file uses a different subset

use lightpath::film::{Film, Image};
use lightpath::render::{render, RenderStats};
use lightpath::scene::{SamplerKind, Scene, SceneDesc};
pub use lightpath::stats::{p_value, sidak_alpha as sidak};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// Every sampler, for tests that must hold whichever one renders.
pub const SAMPLERS: [SamplerKind; 4] =
    [SamplerKind::Independent, SamplerKind::Stratified { jitter: true }, SamplerKind::Sobol, SamplerKind::ZSobol];

/// `shared/` beside the repository, or `None` (the caller skips with a message).
pub fn shared_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared");
    dir.join("references").is_dir().then(|| dir.canonicalize().unwrap())
}

/// Loads a scene file with `-D` style parameters.
pub fn load(path: &Path, defines: &[(&str, &str)]) -> SceneDesc {
    let defines: Vec<(String, String)> = defines.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    lightpath_scene::load_scene(path, &defines).unwrap_or_else(|e| panic!("{e}")).desc
}

/// Loads a Mitsuba scene given as a string.
pub fn load_str(xml: &str) -> SceneDesc {
    lightpath_scene::load_mitsuba_str(xml, Path::new("."), &[]).unwrap_or_else(|e| panic!("{e}")).desc
}

/// Renders on the global rayon pool.
pub fn render_desc(desc: SceneDesc) -> (Film, RenderStats) {
    let scene = Scene::new(desc).expect("valid scene");
    render(&scene, &|| {}, &AtomicBool::new(false)).expect("not cancelled")
}

/// Reads the R, G, B channels of an EXR file.
pub fn read_exr_rgb(path: &Path) -> Image {
    let image = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |res, _| Image { width: res.width() as u32, height: res.height() as u32, data: vec![[0.0; 3]; res.area()] },
        |img: &mut Image, pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            img.data[pos.y() * img.width as usize + pos.x()] = [r, g, b];
        },
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    image.layer_data.channel_data.pixels
}

/// Which standard error a pixel is tested against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StdError {
    /// Each pixel's own sample variance.
    PerPixel,
    /// The per-sample variance pooled over all pixels, for scenes where every pixel estimates
    /// the same integral: with Russian roulette a pixel's rare surviving paths carry most of
    /// its variance, and at tens of samples a pixel that drew none has a near-zero sample
    /// variance, so its own estimate would call an unbiased estimator biased.
    Pooled,
}

/// Every pixel within the Šidák-corrected two-sided bound (α = 0.01 over all pixel-channels)
/// of its standard error, and the mean over all pixels within 4σ of the expectation.
pub fn assert_pixels_equal(film: &Film, expected: impl Fn(usize) -> f64, std_error: StdError) {
    let n_pix = film.pixels.len();
    let alpha = sidak(0.01, 3 * n_pix);
    let pooled: [f64; 3] =
        std::array::from_fn(|c| film.pixels.iter().map(|p| p.variance()[c]).sum::<f64>() / n_pix as f64);
    let (mut d_sum, mut v_sum) = ([0.0; 3], [0.0; 3]);
    for (i, p) in film.pixels.iter().enumerate() {
        let (m, n) = (p.mean(), p.count as f64);
        let v = match std_error {
            StdError::PerPixel => p.variance(),
            StdError::Pooled => pooled,
        };
        for c in 0..3 {
            let e = expected(i);
            let se = (v[c] / n).sqrt();
            d_sum[c] += m[c] - e;
            v_sum[c] += p.variance()[c] / n;
            if se == 0.0 {
                assert!((m[c] - e).abs() < 1e-5, "pixel {i} channel {c}: {} with zero variance, expected {e}", m[c]);
            } else {
                let z = (m[c] - e) / se;
                assert!(p_value(z) > alpha, "pixel {i} channel {c}: {} ± {se}, expected {e} (z = {z})", m[c]);
            }
        }
    }
    for c in 0..3 {
        let z = d_sum[c] / v_sum[c].sqrt().max(1e-12);
        assert!(z.abs() < 4.0, "image mean off by {} (z = {z})", d_sum[c] / n_pix as f64);
    }
}

/// z-scores of the differences of two films' 8×8 block means (per channel), each against the
/// standard error both films' own variance estimates give the difference.
pub fn block_z(a: &Film, b: &Film) -> Vec<f64> {
    let (w, block) = (a.width as usize, 8);
    let mut zs = Vec::new();
    for by in 0..a.height as usize / block {
        for bx in 0..w / block {
            for c in 0..3 {
                let (mut d, mut v) = (0.0, 0.0);
                for y in by * block..(by + 1) * block {
                    for x in bx * block..(bx + 1) * block {
                        let (pa, pb) = (&a.pixels[y * w + x], &b.pixels[y * w + x]);
                        d += pa.mean()[c] - pb.mean()[c];
                        v += pa.variance()[c] / pa.count as f64 + pb.variance()[c] / pb.count as f64;
                    }
                }
                zs.push(d / v.sqrt());
            }
        }
    }
    zs
}
