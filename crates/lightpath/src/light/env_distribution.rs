//! The two cell distributions of an image environment: one over all of its radiance, and the
//! MIS-compensated one (Karlík et al. 2019, see [`Coverage`]) for light samples that BSDF
//! samples complement.

use super::Coverage;
use crate::sampling::Distribution2D;

/// An environment's complete and compensated distributions over its `width × height` cells.
#[derive(Clone, Debug)]
pub(super) struct EnvDistribution {
    complete: Distribution2D,
    /// Each cell's radiance less the solid-angle mean, clamped at 0, times its solid angle;
    /// `None` when no cell is above the mean (a constant map), where it would be empty.
    compensated: Option<Distribution2D>,
}

impl EnvDistribution {
    /// From `weights` (row-major, `width` per row) that are each cell's radiance times its
    /// solid angle, which is the same, `row_measure(y)`, along a row. `None` for a black map.
    pub fn new(
        weights: &[f32],
        width: usize,
        height: usize,
        row_measure: impl Fn(usize) -> f32,
    ) -> Option<EnvDistribution> {
        let complete = Distribution2D::new(weights, width, height)?;
        let measure_sum: f64 = (0..height).map(|y| row_measure(y) as f64 * width as f64).sum();
        let mean = (weights.iter().map(|&w| w as f64).sum::<f64>() / measure_sum) as f32;
        let compensated: Vec<f32> = weights
            .chunks_exact(width)
            .enumerate()
            .flat_map(|(y, row)| {
                let m = mean * row_measure(y);
                row.iter().map(move |&w| (w - m).max(0.0))
            })
            .collect();
        Some(EnvDistribution { complete, compensated: Distribution2D::new(&compensated, width, height) })
    }

    /// The distribution light samples with `coverage` draw from.
    pub fn get(&self, coverage: Coverage) -> &Distribution2D {
        match (coverage, &self.compensated) {
            (Coverage::MisCompensated, Some(c)) => c,
            _ => &self.complete,
        }
    }
}
