//! The film: per-pixel sums in f64 from which the mean image and a per-pixel variance
//! estimate are developed.

mod filter;

pub use filter::{AxisFilter, Filter, MAX_RADIUS};

use crate::color::Rgb;

/// Running sums of one pixel's (weighted) samples.
#[derive(Clone, Copy, Debug, Default)]
pub struct Pixel {
    /// Σ w·L per channel.
    pub sum: [f64; 3],
    /// Σ (w·L)² per channel.
    pub sum_sq: [f64; 3],
    /// Number of finite samples added.
    pub count: u32,
    /// The sample of largest luminance, for outlier rejection.
    pub brightest: Rgb,
}

impl Pixel {
    /// Adds one sample value (already multiplied by its filter weight).
    pub fn add(&mut self, v: Rgb) {
        for (c, x) in v.to_array().into_iter().enumerate() {
            let x = x as f64;
            self.sum[c] += x;
            self.sum_sq[c] += x * x;
        }
        if self.count == 0 || v.luminance() > self.brightest.luminance() {
            self.brightest = v;
        }
        self.count += 1;
    }

    /// Outlier rejection: removes the pixel's brightest sample if, in some channel, it lies
    /// more than `k` standard deviations of the pixel's other samples above their mean (it
    /// needs at least 4 samples, so that 3 others give a spread). Returns whether it did.
    /// This is a biased estimator (a rare bright path is real light), opt-in.
    pub fn reject_outlier(&mut self, k: f64) -> bool {
        if self.count < 4 {
            return false;
        }
        let b = self.brightest.to_array().map(|x| x as f64);
        let mut others = *self;
        for (c, b) in b.iter().enumerate() {
            others.sum[c] -= b;
            others.sum_sq[c] -= b * b;
        }
        others.count -= 1;
        let (mean, var) = (others.mean(), others.variance());
        if (0..3).any(|c| b[c] - mean[c] > k * var[c].sqrt()) {
            *self = others;
            return true;
        }
        false
    }
    /// The sample mean (0 without samples).
    pub fn mean(&self) -> [f64; 3] {
        let n = self.count.max(1) as f64;
        self.sum.map(|s| s / n)
    }
    /// Unbiased per-sample variance; the variance of the pixel's mean is this over `count`.
    pub fn variance(&self) -> [f64; 3] {
        if self.count < 2 {
            return [0.0; 3];
        }
        let n = self.count as f64;
        std::array::from_fn(|c| ((self.sum_sq[c] - self.sum[c] * self.sum[c] / n) / (n - 1.0)).max(0.0))
    }
    /// The standard error of the pixel's mean relative to the mean, averaged over channels:
    /// σ/(√n·max(|mean|, 10⁻³)), σ the per-sample standard deviation and n the sample count
    /// (the floor keeps black pixels finite; fewer than 2 samples give 0).
    pub fn relative_std_error(&self) -> f64 {
        let (m, v, n) = (self.mean(), self.variance(), self.count.max(1) as f64);
        (0..3).map(|c| (v[c] / n).sqrt() / m[c].abs().max(1e-3)).sum::<f64>() / 3.0
    }
}

/// A linear RGB float image, rows from top to bottom.
#[derive(Clone, Debug)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height` RGB triples.
    pub data: Vec<[f32; 3]>,
}

impl Image {
    /// Pixel (x, y).
    pub fn get(&self, x: u32, y: u32) -> [f32; 3] {
        self.data[(y * self.width + x) as usize]
    }
}

/// The accumulated samples of a render.
#[derive(Clone, Debug)]
pub struct Film {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major pixel sums.
    pub pixels: Vec<Pixel>,
}

impl Film {
    /// An empty film.
    pub fn new(width: u32, height: u32) -> Film {
        Film { width, height, pixels: vec![Pixel::default(); width as usize * height as usize] }
    }
    fn develop_with(&self, f: impl Fn(&Pixel) -> [f64; 3]) -> Image {
        let data = self.pixels.iter().map(|p| f(p).map(|v| v as f32)).collect();
        Image { width: self.width, height: self.height, data }
    }
    /// The mean image.
    pub fn develop(&self) -> Image {
        self.develop_with(Pixel::mean)
    }
    /// Per-pixel, per-sample variance (the same quantity as Mitsuba references' `ref_var`).
    pub fn variance(&self) -> Image {
        self.develop_with(Pixel::variance)
    }
    /// [`Pixel::reject_outlier`] on every pixel; returns the number of samples removed.
    pub fn reject_outliers(&mut self, k: f64) -> u64 {
        self.pixels.iter_mut().map(|p| p.reject_outlier(k) as u64).sum()
    }
    /// The mean relative standard error of the image: the mean over pixels of
    /// [`Pixel::relative_std_error`]. It estimates the noise left in the image from the
    /// render's own samples, without a reference, and falls as 1/√spp.
    pub fn mean_relative_std_error(&self) -> f64 {
        self.pixels.iter().map(Pixel::relative_std_error).sum::<f64>() / self.pixels.len().max(1) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_relative_std_error_of_known_samples() {
        // Samples 1 and 3: mean 2, per-sample variance 2, standard error √(2/2) = 1, relative
        // 0.5; the other pixel has one sample and counts 0.
        let mut film = Film::new(2, 1);
        film.pixels[0].add(Rgb::splat(1.0));
        film.pixels[0].add(Rgb::splat(3.0));
        film.pixels[1].add(Rgb::splat(5.0));
        assert_eq!(film.mean_relative_std_error(), 0.25);
    }

    #[test]
    fn only_an_extreme_brightest_sample_is_rejected() {
        // Others 1, 2, 3 (mean 2, standard deviation 1): 9 is 7σ above, 4.5 is 2.5σ.
        let pixel = |last: f32| {
            let mut p = Pixel::default();
            for v in [1.0, last, 2.0, 3.0] {
                p.add(Rgb::splat(v));
            }
            p
        };
        let mut p = pixel(9.0);
        assert!(!p.clone().reject_outlier(8.0));
        assert!(p.reject_outlier(6.0));
        assert_eq!((p.count, p.mean(), p.variance()), (3, [2.0; 3], [1.0; 3]));
        assert!(!pixel(4.5).reject_outlier(3.0) && pixel(4.5).reject_outlier(2.0));
        // Three samples give no spread to judge by.
        let mut few = Pixel::default();
        for v in [1.0, 1.0, 100.0] {
            few.add(Rgb::splat(v));
        }
        assert!(!few.reject_outlier(1.0));
    }
}
