//! Pixel reconstruction filters, applied by filter importance sampling: each sample is placed
//! at an offset drawn in proportion to the filter and stays in its own pixel, which keeps
//! pixels independent (lock-free parallel rendering, exact per-pixel variance). The sample
//! weight `f/(pdf·∫f)` makes the pixel mean an unbiased estimate of the filtered image even
//! though the filter is sampled from a tabulated approximation.

use crate::math::Vec2;
use crate::sampling::Distribution1D;
use crate::scene::FilterDesc;

/// Cells per filter axis for the Gaussian's sampling table.
const TABLE_SIZE: usize = 64;

/// A separable pixel filter.
#[derive(Clone, Debug)]
pub enum Filter {
    /// The one-pixel box: offsets uniform in [-½, ½)², weight 1.
    Box,
    /// Mitsuba's truncated Gaussian `max(0, exp(-x²/2σ²) - exp(-r²/2σ²))`, r = 4σ.
    Gaussian(GaussianFilter),
}

/// Sampling table and normalisation of a truncated Gaussian.
#[derive(Clone, Debug)]
pub struct GaussianFilter {
    alpha: f32,
    bias: f32,
    radius: f32,
    /// ∫ of the 1D filter over [-r, r].
    integral: f32,
    table: Distribution1D,
}

impl GaussianFilter {
    fn new(stddev: f32) -> GaussianFilter {
        let radius = 4.0 * stddev;
        let alpha = -1.0 / (2.0 * stddev * stddev);
        let bias = (alpha * radius * radius).exp();
        let eval = |x: f32| ((alpha * x * x).exp() - bias).max(0.0);
        // Each cell's weight is its filter integral by the midpoint rule on a finer grid.
        let sub = 16;
        let cell = 2.0 * radius / TABLE_SIZE as f32;
        let weights: Vec<f32> = (0..TABLE_SIZE)
            .map(|i| {
                let x0 = -radius + i as f32 * cell;
                (0..sub).map(|j| eval(x0 + (j as f32 + 0.5) * cell / sub as f32)).sum::<f32>() / sub as f32
            })
            .collect();
        let integral = weights.iter().sum::<f32>() * cell;
        let table = Distribution1D::new(&weights).expect("a Gaussian has positive weight near 0");
        GaussianFilter { alpha, bias, radius, integral, table }
    }

    fn eval(&self, x: f32) -> f32 {
        ((self.alpha * x * x).exp() - self.bias).max(0.0)
    }

    /// Offset along one axis and its weight `f(x) / (pdf(x) · ∫f)`.
    fn sample_1d(&self, u: f32) -> (f32, f32) {
        let (t, pdf01, _) = self.table.sample_continuous(u);
        let x = (2.0 * t - 1.0) * self.radius;
        let pdf = pdf01 / (2.0 * self.radius);
        (x, self.eval(x) / (pdf * self.integral))
    }
}

impl Filter {
    /// The filter `desc` names; `None` for a Gaussian whose deviation is not positive and finite.
    pub fn new(desc: FilterDesc) -> Option<Filter> {
        match desc {
            FilterDesc::Box => Some(Filter::Box),
            FilterDesc::Gaussian { stddev } if stddev.is_finite() && stddev > 0.0 => {
                Some(Filter::Gaussian(GaussianFilter::new(stddev)))
            }
            FilterDesc::Gaussian { .. } => None,
        }
    }

    /// A film offset from the pixel centre and the sample's weight.
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        match self {
            Filter::Box => (u - Vec2::splat(0.5), 1.0),
            Filter::Gaussian(g) => {
                let (x, wx) = g.sample_1d(u.x);
                let (y, wy) = g.sample_1d(u.y);
                (Vec2::new(x, y), wx * wy)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    /// The weighted offsets must reproduce the exact filter's moments: E[w] = 1 and
    /// E[w·x²] = ∫x² f / ∫f, within 4 standard errors of the estimate.
    #[test]
    fn gaussian_weights_are_unbiased() {
        let g = GaussianFilter::new(0.5);
        let mut rng = Pcg32::new(5, 0);
        let n = 400_000;
        let (mut s, mut s2, mut m, mut m2) = (0f64, 0f64, 0f64, 0f64);
        for _ in 0..n {
            let (x, w) = g.sample_1d(rng.next_f32());
            let (w, wx2) = (w as f64, (w * x * x) as f64);
            s += w;
            s2 += w * w;
            m += wx2;
            m2 += wx2 * wx2;
        }
        let nf = n as f64;
        let (mean_w, se_w) = (s / nf, ((s2 / nf - (s / nf).powi(2)) / nf).sqrt());
        assert!((mean_w - 1.0).abs() < 4.0 * se_w + 1e-6, "E[w] = {mean_w} ± {se_w}");
        // Reference second moment by fine quadrature of the exact filter.
        let steps = 200_000;
        let h = 2.0 * g.radius as f64 / steps as f64;
        let (mut num, mut den) = (0f64, 0f64);
        for i in 0..steps {
            let x = -g.radius as f64 + (i as f64 + 0.5) * h;
            let f = g.eval(x as f32) as f64;
            num += x * x * f;
            den += f;
        }
        let expected = num / den;
        let (mean_m, se_m) = (m / nf, ((m2 / nf - (m / nf).powi(2)) / nf).sqrt());
        assert!((mean_m - expected).abs() < 4.0 * se_m, "E[w x²] = {mean_m} ± {se_m}, exact {expected}");
    }

    #[test]
    fn box_offsets_stay_in_pixel() {
        let (o, w) = Filter::Box.sample(Vec2::new(0.0, 0.999_999));
        assert_eq!(w, 1.0);
        assert!(o.x >= -0.5 && o.y < 0.5);
    }
}
