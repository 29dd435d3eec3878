//! Normal-distribution statistics and the reference z-test that decides whether a render
//! agrees with a reference mean and per-sample variance (`shared/references/README.md`).
//!
//! The z-test is two tests. The per-pixel one is Mitsuba 3's render-test criterion
//! (`src/render/tests/test_renders.py`): per pixel-channel `z = |mean − ref| · √(N / max(var, 10⁻⁴))`,
//! two-sided p-values, a Šidák-corrected α = 0.01 over the pixels, and at least 99.75 % of
//! pixel-channels passing. It cannot see a small bias spread over many pixels, so the mean
//! differences over 8×8 tiles (Šidák-corrected over tiles and channels, every tile must pass)
//! and over the whole image (per channel at α = 0.01/3) are tested as well. The numbers are
//! those of `shared/tools/imgcompare.py ztest`.

use crate::film::Image;

/// Complementary error function, fractional error < 1.2·10⁻⁷ everywhere (the Chebyshev fit of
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

/// Two-sided p-value of a standard normal deviate: P(|Z| ≥ |z|).
pub fn p_value(z: f64) -> f64 {
    erfc(z.abs() / std::f64::consts::SQRT_2)
}

/// The |z| whose two-sided p-value is `p` (the inverse of [`p_value`]), by bisection: the
/// half-width in standard errors of a `1 − p` confidence interval (2.5758 for 99 %).
pub fn z_for_p_value(p: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 40.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if p_value(mid) > p {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

/// The per-test significance level that makes a family of `test_count` independent tests
/// fail spuriously with probability `significance` (Šidák correction):
/// `1 − (1 − significance)^(1 / test_count)`.
pub fn sidak_alpha(significance: f64, test_count: usize) -> f64 {
    let n = test_count.max(1) as f64;
    -((-significance).ln_1p() / n).exp_m1()
}

/// Overall significance of each family of the reference z-test.
pub const Z_TEST_SIGNIFICANCE: f64 = 0.01;
/// Fraction of pixel-channels that must pass Mitsuba's per-pixel test.
pub const Z_TEST_PIXEL_PASS_FRACTION: f64 = 0.9975;
/// Floor on the reference variance (Mitsuba's), so that noiseless pixels do not demand exactness.
pub const Z_TEST_VARIANCE_FLOOR: f64 = 1e-4;
/// Side of the tiles whose mean differences are tested.
pub const Z_TEST_TILE: usize = 8;

/// Outcome of the reference z-test.
#[derive(Clone, Debug, PartialEq)]
pub struct ZTest {
    /// Fraction of pixel-channels passing Mitsuba's per-pixel test (needs ≥ 0.9975).
    pub pixel_pass_fraction: f64,
    /// Tile-channels (8×8 tiles) failing the Šidák-corrected tile-mean test (needs 0).
    pub failed_tiles: usize,
    /// Tile-channels tested.
    pub tiles: usize,
    /// |z| of the whole-image mean difference per channel (each needs p > 0.01/3).
    pub image_z: [f64; 3],
}

impl ZTest {
    /// Both criteria.
    pub fn passed(&self) -> bool {
        self.pixel_pass_fraction >= Z_TEST_PIXEL_PASS_FRACTION
            && self.failed_tiles == 0
            && self.image_z.iter().all(|&z| p_value(z) > Z_TEST_SIGNIFICANCE / 3.0)
    }
}

/// Compares `image`, a mean of `spp` samples per pixel, against a reference mean and its
/// per-sample variance by the per-pixel criterion and the tile and image-mean tests. The
/// three images must have the same size.
pub fn z_test(image: &Image, reference: &Image, ref_var: &Image, spp: u32) -> ZTest {
    z_test_with_counts(image, reference, ref_var, &vec![spp; image.data.len()])
}

/// [`z_test`] for an image whose pixels are means of different sample counts (adaptive
/// sampling): pixel `i` is a mean of `counts[i]` samples, so its variance is the reference's
/// per-sample variance over `counts[i]`.
pub fn z_test_with_counts(image: &Image, reference: &Image, ref_var: &Image, counts: &[u32]) -> ZTest {
    assert!(
        (image.width, image.height) == (reference.width, reference.height)
            && (image.width, image.height) == (ref_var.width, ref_var.height)
            && counts.len() == image.data.len(),
        "z-test images differ in size"
    );
    let (width, height) = (image.width as usize, image.height as usize);
    let diff = |i: usize, c: usize| image.data[i][c] as f64 - reference.data[i][c] as f64;
    // The variance of pixel i's mean.
    let var = |i: usize, c: usize| (ref_var.data[i][c] as f64).max(Z_TEST_VARIANCE_FLOOR) / counts[i].max(1) as f64;

    // Mitsuba's per-pixel criterion.
    let alpha = sidak_alpha(Z_TEST_SIGNIFICANCE, width * height);
    let pass = (0..width * height)
        .flat_map(|i| (0..3).map(move |c| (i, c)))
        .filter(|&(i, c)| p_value(diff(i, c).abs() / var(i, c).sqrt()) > alpha)
        .count();

    // Tile means: a sum of independent pixel errors has the summed variance.
    let block = Z_TEST_TILE;
    let (bw, bh) = (width / block, height / block);
    let tiles = bw * bh * 3;
    let tile_alpha = sidak_alpha(Z_TEST_SIGNIFICANCE, tiles);
    let mut failed_tiles = 0;
    for by in 0..bh {
        for bx in 0..bw {
            for c in 0..3 {
                let (mut d, mut v) = (0.0, 0.0);
                for y in by * block..(by + 1) * block {
                    for x in bx * block..(bx + 1) * block {
                        d += diff(y * width + x, c);
                        v += var(y * width + x, c);
                    }
                }
                if p_value(d.abs() / v.sqrt()) <= tile_alpha {
                    failed_tiles += 1;
                }
            }
        }
    }

    let image_z = std::array::from_fn(|c| {
        let d: f64 = (0..width * height).map(|i| diff(i, c)).sum();
        let v: f64 = (0..width * height).map(|i| var(i, c)).sum();
        d.abs() / v.sqrt()
    });
    ZTest { pixel_pass_fraction: pass as f64 / (3 * width * height) as f64, failed_tiles, tiles, image_z }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erfc_matches_known_values() {
        // erfc(1) = 0.157299207050285, erfc(3) = 2.20904969985854e-5, erfc(5) = 1.53745979442803e-12
        for (x, v) in [
            (0.0, 1.0),
            (1.0, 0.157299207050285),
            (3.0, 2.20904969985854e-5),
            (5.0, 1.53745979442803e-12),
            (-1.0, 1.842700792949715),
        ] {
            assert!((erfc(x) - v).abs() <= 2e-7 * v, "erfc({x}) = {} vs {v}", erfc(x));
        }
    }

    #[test]
    fn quantiles_invert_p_values() {
        // Two-sided 99 % and 95 % points of the standard normal.
        assert!((z_for_p_value(0.01) - 2.5758293035489).abs() < 1e-6);
        assert!((z_for_p_value(0.05) - 1.9599639845401).abs() < 1e-6);
        for z in [0.1, 1.0, 3.0, 6.0] {
            assert!((z_for_p_value(p_value(z)) - z).abs() < 1e-6 * z.max(1.0));
        }
    }

    #[test]
    fn sidak() {
        assert!((sidak_alpha(0.01, 1) - 0.01).abs() < 1e-15);
        let a = sidak_alpha(0.01, 10);
        assert!(((1.0 - a).powi(10) - 0.99).abs() < 1e-12);
    }

    fn image(w: u32, h: u32, f: impl FnMut(usize) -> [f32; 3]) -> Image {
        Image { width: w, height: h, data: (0..(w * h) as usize).map(f).collect() }
    }

    /// Draws an image of `spp`-sample means around `reference` with per-sample variance `var`
    /// (normal deviates by Box–Muller from a fixed PCG stream), plus `bias`.
    fn noisy(reference: &Image, var: f32, spp: u32, bias: f32) -> Image {
        let mut rng = crate::sampler::Pcg32::new(7, 1);
        let se = (var / spp as f32).sqrt();
        let mut normal = move || {
            let (u1, u2) = (1.0 - rng.next_f32(), rng.next_f32());
            (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos()
        };
        image(reference.width, reference.height, |i| reference.data[i].map(|r| r + bias + se * normal()))
    }

    #[test]
    fn z_test_accepts_its_own_distribution_and_rejects_a_bias() {
        let reference = image(64, 64, |i| [0.2 + (i % 64) as f32 / 64.0, 0.5, 1.0]);
        let var = image(64, 64, |_| [0.5; 3]);
        let spp = 64;
        let fair = z_test(&noisy(&reference, 0.5, spp, 0.0), &reference, &var, spp);
        assert!(fair.passed(), "{fair:?}");
        assert_eq!(fair.tiles, 8 * 8 * 3);
        // A bias of a quarter of a pixel's standard error passes every pixel but not the mean.
        let se = (0.5f32 / spp as f32).sqrt();
        let biased = z_test(&noisy(&reference, 0.5, spp, 0.25 * se), &reference, &var, spp);
        assert!(biased.pixel_pass_fraction >= Z_TEST_PIXEL_PASS_FRACTION, "{biased:?}");
        assert!(!biased.passed(), "{biased:?}");
    }
}
