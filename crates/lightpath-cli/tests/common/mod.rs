//! Shared helpers of the integration tests: rendering in-process, reading EXR references, and
//! the z-tests of `shared/references/README.md`.
#![allow(dead_code)] // each test file uses a different subset

use lightpath::film::Film;
use lightpath::render::{render, RenderStats};
use lightpath::scene::{SamplerKind, Scene, SceneDesc};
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

/// Reads the R, G, B channels of an EXR file as f64 rows.
pub fn read_exr_rgb(path: &Path) -> (usize, usize, Vec<[f64; 3]>) {
    use exr::prelude::*;
    let image = read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![[0f64; 3]; res.width() * res.height()]),
        |(w, px): &mut (usize, Vec<[f64; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * *w + pos.x()] = [r as f64, g as f64, b as f64];
        },
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let size = image.layer_data.size;
    let (_, px) = image.layer_data.channel_data.pixels;
    (size.width(), size.height(), px)
}

/// Complementary error function, fractional error < 1.2e-7 everywhere (the Chebyshev fit of
/// Numerical Recipes, 3rd ed., §6.2.2), good enough for the p-values of Šidák-corrected tests.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 2.0 / (2.0 + z);
    let ty = 4.0 * t - 2.0;
    const COF: [f64; 28] = [
        -1.3026537197817094,
        6.4196979235649026e-1,
        1.9476473204185836e-2,
        -9.561514786808631e-3,
        -9.46595344482036e-4,
        3.66839497852761e-4,
        4.2523324806907e-5,
        -2.0278578112534e-5,
        -1.624290004647e-6,
        1.303655835580e-6,
        1.5626441722e-8,
        -8.5238095915e-8,
        6.529054439e-9,
        5.059343495e-9,
        -9.91364156e-10,
        -2.27365122e-10,
        9.6467911e-11,
        2.394038e-12,
        -6.886027e-12,
        8.94487e-13,
        3.13092e-13,
        -1.12708e-13,
        3.81e-16,
        7.106e-15,
        -1.523e-15,
        -9.4e-17,
        1.21e-16,
        -2.8e-17,
    ];
    let (mut d, mut dd) = (0.0, 0.0);
    for &c in COF[1..].iter().rev() {
        let tmp = d;
        d = ty * d - dd + c;
        dd = tmp;
    }
    let r = t * (-z * z + 0.5 * (COF[0] + ty * d) - dd).exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// Two-sided p-value of a standard normal deviate.
pub fn p_value(z: f64) -> f64 {
    erfc(z.abs() / std::f64::consts::SQRT_2)
}

/// Šidák-corrected per-test significance for a family of `n` tests at overall `alpha`.
pub fn sidak(alpha: f64, n: usize) -> f64 {
    1.0 - (1.0 - alpha).powf(1.0 / n as f64)
}

/// Outcome of the reference comparison of `shared/references/README.md`.
#[derive(Debug)]
pub struct ZTest {
    /// Fraction of pixel-channels passing Mitsuba's per-pixel test (needs ≥ 0.9975).
    pub pixel_pass_fraction: f64,
    /// Tiles (8×8, per channel) failing the Šidák-corrected tile-mean test (needs 0).
    pub failed_tiles: usize,
    /// |z| of the whole-image mean difference per channel (each needs p > 0.01/3).
    pub image_z: [f64; 3],
}

impl ZTest {
    /// Both criteria of the README.
    pub fn passed(&self) -> bool {
        self.pixel_pass_fraction >= 0.9975
            && self.failed_tiles == 0
            && self.image_z.iter().all(|&z| p_value(z) > 0.01 / 3.0)
    }
}

/// Mitsuba's render-test criterion plus the tile and image-mean tests, comparing an image of
/// `spp` samples per pixel against a reference mean and per-sample variance.
pub fn ztest(
    img: &[[f64; 3]],
    width: usize,
    height: usize,
    spp: u32,
    reference: &[[f64; 3]],
    ref_var: &[[f64; 3]],
) -> ZTest {
    let n = spp as f64;
    let var = |i: usize, c: usize| ref_var[i][c].max(1e-4);
    let alpha = sidak(0.01, width * height);
    let mut pass = 0usize;
    for i in 0..width * height {
        for c in 0..3 {
            let z = (img[i][c] - reference[i][c]).abs() * (n / var(i, c)).sqrt();
            if p_value(z) > alpha {
                pass += 1;
            }
        }
    }
    let block = 8;
    let (bw, bh) = (width / block, height / block);
    let tile_alpha = sidak(0.01, bw * bh * 3);
    let mut failed_tiles = 0;
    for by in 0..bh {
        for bx in 0..bw {
            for c in 0..3 {
                let (mut d, mut v) = (0.0, 0.0);
                for y in by * block..(by + 1) * block {
                    for x in bx * block..(bx + 1) * block {
                        let i = y * width + x;
                        d += img[i][c] - reference[i][c];
                        v += var(i, c);
                    }
                }
                if p_value(d.abs() / (v / n).sqrt()) <= tile_alpha {
                    failed_tiles += 1;
                }
            }
        }
    }
    let image_z = std::array::from_fn(|c| {
        let d: f64 = (0..width * height).map(|i| img[i][c] - reference[i][c]).sum();
        let v: f64 = (0..width * height).map(|i| var(i, c)).sum();
        d.abs() / (v / n).sqrt()
    });
    ZTest { pixel_pass_fraction: pass as f64 / (3 * width * height) as f64, failed_tiles, image_z }
}

/// The film's mean image as f64 rows.
pub fn means(film: &Film) -> Vec<[f64; 3]> {
    film.pixels.iter().map(|p| p.mean()).collect()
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
