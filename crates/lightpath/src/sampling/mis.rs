//! Multiple importance sampling weights (Veach and Guibas 1995, "Optimally Combining Sampling
//! Techniques for Monte Carlo Rendering"), for two techniques taking one sample each.
//!
//! `f_pdf` is the density of the technique that produced the sample, `g_pdf` the density with
//! which the other technique would have produced the same point, both in the same measure. The
//! weights of the two techniques for one point sum to 1 (when either density is non-zero).

/// The power heuristic with exponent 2: `f² / (f² + g²)`.
///
/// Guards: returns 1 when `f²` overflows to infinity (the other technique is negligible, or a
/// delta distribution) and 0 when both densities are 0.
pub fn power_heuristic(f_pdf: f32, g_pdf: f32) -> f32 {
    let f2 = f_pdf * f_pdf;
    if f2.is_infinite() {
        return 1.0;
    }
    let sum = f2 + g_pdf * g_pdf;
    if sum == 0.0 {
        return 0.0;
    }
    // An infinite g² gives f² / ∞ = 0, as it should.
    f2 / sum
}

/// The balance heuristic: `f / (f + g)`, with the same guards as [`power_heuristic`] (1 when `f`
/// is infinite, 0 when both are 0).
pub fn balance_heuristic(f_pdf: f32, g_pdf: f32) -> f32 {
    if f_pdf.is_infinite() {
        return 1.0;
    }
    let sum = f_pdf + g_pdf;
    if sum == 0.0 {
        return 0.0;
    }
    f_pdf / sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_heuristic_values() {
        assert_eq!(power_heuristic(1.0, 1.0), 0.5);
        assert!((power_heuristic(3.0, 1.0) - 0.9).abs() < 1e-7);
        assert!((power_heuristic(1.0, 3.0) - 0.1).abs() < 1e-7);
        assert_eq!(power_heuristic(0.0, 0.0), 0.0);
        assert_eq!(power_heuristic(0.0, 2.0), 0.0);
        assert_eq!(power_heuristic(2.0, 0.0), 1.0);
        assert_eq!(power_heuristic(f32::INFINITY, 5.0), 1.0);
        assert_eq!(power_heuristic(1e30, 1e30), 1.0); // f² overflows
        assert_eq!(power_heuristic(5.0, f32::INFINITY), 0.0);
    }

    #[test]
    fn weights_sum_to_one() {
        for &(f, g) in &[(0.3f32, 7.0f32), (1e-20, 3e-20), (12.0, 0.01), (1e15, 3e15)] {
            assert!((power_heuristic(f, g) + power_heuristic(g, f) - 1.0).abs() < 1e-6);
            assert!((balance_heuristic(f, g) + balance_heuristic(g, f) - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn balance_heuristic_values() {
        assert_eq!(balance_heuristic(1.0, 3.0), 0.25);
        assert_eq!(balance_heuristic(0.0, 0.0), 0.0);
        assert_eq!(balance_heuristic(f32::INFINITY, 1.0), 1.0);
        assert_eq!(balance_heuristic(1.0, f32::INFINITY), 0.0);
    }
}
