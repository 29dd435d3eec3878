//! A piecewise-constant density on the unit square from a grid of weights, sampled by a
//! marginal distribution over rows and one conditional distribution per row (pbrt-v3 §13.6.7,
//! "2D sampling with multidimensional transformations").

use super::Distribution1D;
use glam::Vec2;

/// A piecewise-constant density on `[0, 1)²` with `width × height` equal cells, cell `(x, y)`
/// (column `x`, row `y`) having density proportional to `weights[y · width + x]`.
///
/// A point is sampled by choosing its row `y` from the marginal density (proportional to the
/// row sums), then its column from that row's conditional density. Cells of weight 0 are never
/// sampled, and rows of weight 0 have no conditional at all.
#[derive(Clone, Debug)]
pub struct Distribution2D {
    width: usize,
    height: usize,
    /// Per-row densities along x; `None` for rows whose weights are all 0.
    conditional: Vec<Option<Distribution1D>>,
    /// Density along y, proportional to the rows' mean weights.
    marginal: Distribution1D,
}

impl Distribution2D {
    /// Builds the distribution from `width × height` weights in row-major order (row `y` is
    /// `weights[y · width .. (y + 1) · width]`, rows along the second coordinate). Returns `None`
    /// when a side is 0, the length does not match, a weight is negative or not finite, or all
    /// weights are 0.
    pub fn new(weights: &[f32], width: usize, height: usize) -> Option<Distribution2D> {
        if width == 0 || height == 0 || weights.len() != width.checked_mul(height)? {
            return None;
        }
        if weights.iter().any(|w| !w.is_finite() || *w < 0.0) {
            return None;
        }
        let conditional: Vec<Option<Distribution1D>> = weights.chunks_exact(width).map(Distribution1D::new).collect();
        // Row means (not sums), accumulated in f64: they stay finite wherever the weights are.
        let row_means: Vec<f32> = weights
            .chunks_exact(width)
            .map(|row| (row.iter().map(|&w| w as f64).sum::<f64>() / width as f64) as f32)
            .collect();
        let marginal = Distribution1D::new(&row_means)?;
        Some(Distribution2D { width, height, conditional, marginal })
    }

    /// Number of cells along x (columns).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of cells along y (rows).
    pub fn height(&self) -> usize {
        self.height
    }

    /// Samples a point of `[0, 1)²` with density proportional to the cell weights; returns the
    /// point and its density [`pdf`](Self::pdf) (per unit area). `u` is clamped into `[0, 1)²`.
    pub fn sample_continuous(&self, u: Vec2) -> (Vec2, f32) {
        let (y, pdf_y, row) = self.marginal.sample_continuous(u.y);
        // The marginal never returns a row of zero weight, and a row of positive weight has a
        // conditional (its largest weight has probability ≥ 1/width).
        let cond = self.conditional[row].as_ref().expect("a sampled row has positive weight");
        let (x, pdf_x, _) = cond.sample_continuous(u.x);
        (Vec2::new(x, y), pdf_x * pdf_y)
    }

    /// Density of [`sample_continuous`](Self::sample_continuous) at `p`: the cell's weight
    /// divided by the mean weight, 0 outside `[0, 1]²` (the upper edges belong to the last
    /// column and row).
    pub fn pdf(&self, p: Vec2) -> f32 {
        if !(0.0..=1.0).contains(&p.x) || !(0.0..=1.0).contains(&p.y) {
            return 0.0;
        }
        let row = ((p.y as f64 * self.height as f64) as usize).min(self.height - 1);
        match &self.conditional[row] {
            Some(c) => self.marginal.pdf(p.y) * c.pdf(p.x),
            None => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::testing::Chi2Test;

    /// χ² tests in this module (Šidák family size).
    const FAMILY: usize = 2;

    fn check(name: &str, d: &Distribution2D, nx: usize, ny: usize) {
        Chi2Test::planar(name, Vec2::ZERO, Vec2::ONE)
            .resolution(nx, ny)
            .test_count(FAMILY)
            .zero_cell_tolerance(0)
            .run(|u| Some(d.sample_continuous(u).0), |p: Vec2| d.pdf(p))
            .assert_passed();
    }

    /// A 7 × 5 grid with a zero row, a zero column and weights spanning two decades; the χ²
    /// grid (21 × 15) resolves every cell into 3 × 3 bins, so a wrong conditional shows.
    #[test]
    fn chi2_irregular_grid() {
        let (w, h) = (7, 5);
        let weights: Vec<f32> = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                if y == 2 || x == 4 {
                    0.0
                } else {
                    (1 + (x * 3 + y * 5) % 11) as f32 * if x == 0 { 10.0 } else { 1.0 }
                }
            })
            .collect();
        let d = Distribution2D::new(&weights, w, h).unwrap();
        check("distribution2d_irregular", &d, 21, 15);
    }

    /// A non-square grid whose cells do not align with the χ² bins (pdf steps inside bins).
    #[test]
    fn chi2_unaligned_gradient() {
        let (w, h) = (13, 4);
        let weights: Vec<f32> = (0..w * h).map(|i| ((i % w) as f32 + 0.5) * ((i / w) as f32 + 1.0).powi(2)).collect();
        let d = Distribution2D::new(&weights, w, h).unwrap();
        check("distribution2d_gradient", &d, 31, 17);
    }

    #[test]
    fn rejects_invalid_grids() {
        assert!(Distribution2D::new(&[], 0, 0).is_none());
        assert!(Distribution2D::new(&[1.0, 2.0], 3, 1).is_none());
        assert!(Distribution2D::new(&[0.0; 6], 3, 2).is_none());
        assert!(Distribution2D::new(&[1.0, -1.0], 2, 1).is_none());
        assert!(Distribution2D::new(&[1.0, f32::NAN], 1, 2).is_none());
    }

    /// One hot cell: every sample lands in it, with density = number of cells; its pdf is 0
    /// everywhere else, including the other cells of its row and column.
    #[test]
    fn single_hot_cell() {
        let (w, h) = (6, 4);
        let mut weights = vec![0.0f32; w * h];
        weights[2 * w + 3] = 5.0;
        let d = Distribution2D::new(&weights, w, h).unwrap();
        let mut rng = Pcg32::new(3, 7);
        for _ in 0..10_000 {
            let (p, pdf) = d.sample_continuous(Vec2::new(rng.next_f32(), rng.next_f32()));
            assert!((3.0 / 6.0..4.0 / 6.0).contains(&p.x) && (0.5..0.75).contains(&p.y), "{p}");
            assert_eq!(pdf, 24.0);
            assert_eq!(d.pdf(p), pdf);
        }
        for u in [0.0, 1.0 - f32::EPSILON / 2.0] {
            let (p, _) = d.sample_continuous(Vec2::splat(u));
            assert!((3.0 / 6.0..4.0 / 6.0).contains(&p.x) && (0.5..0.75).contains(&p.y), "{p}");
        }
        assert_eq!(d.pdf(Vec2::new(0.1, 0.6)), 0.0);
        assert_eq!(d.pdf(Vec2::new(0.55, 0.1)), 0.0);
        assert_eq!(d.pdf(Vec2::new(0.55, 1.1)), 0.0);
        assert_eq!(d.pdf(Vec2::new(-0.1, 0.6)), 0.0);
    }

    /// The pdf integrates to 1 and zero rows are never sampled.
    #[test]
    fn normalised_and_zero_rows_skipped() {
        let weights = [1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.5, 4.0];
        let d = Distribution2D::new(&weights, 3, 3).unwrap();
        let n = 300;
        let int: f64 = (0..n * n)
            .map(|k| d.pdf(Vec2::new(((k % n) as f32 + 0.5) / n as f32, ((k / n) as f32 + 0.5) / n as f32)) as f64)
            .sum::<f64>()
            / (n * n) as f64;
        assert!((int - 1.0).abs() < 1e-5, "{int}");
        let mut rng = Pcg32::new(9, 1);
        for _ in 0..10_000 {
            let (p, pdf) = d.sample_continuous(Vec2::new(rng.next_f32(), rng.next_f32()));
            assert!(!(1.0 / 3.0..2.0 / 3.0).contains(&p.y), "sampled the zero row: {p}");
            assert!(pdf > 0.0 && (pdf - d.pdf(p)).abs() <= 1e-6 * pdf);
        }
    }
}
