//! The log-gamma function and the regularized incomplete gamma functions, enough for χ²
//! p-values in `f64`.
//!
//! `P(a, x) = γ(a, x) / Γ(a)` is evaluated by its power series for `x < a + 1` and
//! `Q(a, x) = 1 − P(a, x)` by its continued fraction (modified Lentz) otherwise; whichever is
//! computed directly, the other is its complement, so small tail probabilities keep their
//! relative precision. (The method is the classical one described in Numerical Recipes §6.2.)

/// Lanczos approximation (g = 7, 9 coefficients), relative error around 1e-15.
const LANCZOS_G: f64 = 7.0;
const LANCZOS: [f64; 9] = [
    0.999_999_999_999_809_9,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_1,
    -176.615_029_162_140_6,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_572e-6,
    1.505_632_735_149_311_6e-7,
];

/// `ln Γ(x)` for `x > 0` (and `ln |Γ(x)|` for negative non-integers, by reflection).
pub fn ln_gamma(x: f64) -> f64 {
    if x < 0.5 {
        // Γ(x) Γ(1 − x) = π / sin(πx)
        let s = (std::f64::consts::PI * x).sin().abs();
        return (std::f64::consts::PI / s).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = LANCZOS[0];
    for (i, &c) in LANCZOS.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    let t = x + LANCZOS_G + 0.5;
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

const EPS: f64 = 1e-15;
const MAX_ITER: usize = 100_000;

/// `ln(x^a e^{-x} / Γ(a))`, the common prefactor.
fn ln_prefactor(a: f64, x: f64) -> f64 {
    a * x.ln() - x - ln_gamma(a)
}

/// `P(a, x)` by the series `e^{-x} x^a / Γ(a+1) · Σ xⁿ / ((a+1)…(a+n))`.
fn p_series(a: f64, x: f64) -> f64 {
    let mut ap = a;
    let mut term = 1.0 / a;
    let mut sum = term;
    for _ in 0..MAX_ITER {
        ap += 1.0;
        term *= x / ap;
        sum += term;
        if term.abs() < sum.abs() * EPS {
            break;
        }
    }
    (sum.ln() + ln_prefactor(a, x)).exp()
}

/// `Q(a, x)` by the continued fraction `1 / (x + 1 − a − 1·(1−a) / (x + 3 − a − …))`.
fn q_continued_fraction(a: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / TINY;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..MAX_ITER {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < TINY {
            d = TINY;
        }
        c = b + an / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() < EPS {
            break;
        }
    }
    (h.ln() + ln_prefactor(a, x)).exp()
}

/// The regularized lower incomplete gamma function `P(a, x) = γ(a, x) / Γ(a)` for `a > 0`,
/// `x ≥ 0` (NaN for invalid arguments).
pub fn regularized_gamma_p(a: f64, x: f64) -> f64 {
    if a.is_nan() || a <= 0.0 || x.is_nan() || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 {
        0.0
    } else if x.is_infinite() {
        1.0
    } else if x < a + 1.0 {
        p_series(a, x).min(1.0)
    } else {
        (1.0 - q_continued_fraction(a, x)).max(0.0)
    }
}

/// The regularized upper incomplete gamma function `Q(a, x) = 1 − P(a, x)`, computed directly
/// in the upper tail so that tiny values are accurate.
pub fn regularized_gamma_q(a: f64, x: f64) -> f64 {
    if a.is_nan() || a <= 0.0 || x.is_nan() || x < 0.0 {
        return f64::NAN;
    }
    if x == 0.0 {
        1.0
    } else if x.is_infinite() {
        0.0
    } else if x < a + 1.0 {
        (1.0 - p_series(a, x)).max(0.0)
    } else {
        q_continued_fraction(a, x).min(1.0)
    }
}

/// CDF of the χ² distribution with `dof` degrees of freedom: `P(dof/2, x/2)`.
pub fn chi2_cdf(x: f64, dof: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    regularized_gamma_p(0.5 * dof, 0.5 * x)
}

/// Upper tail (survival function, the p-value of a χ² statistic `x`): `Q(dof/2, x/2)`.
pub fn chi2_sf(x: f64, dof: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    regularized_gamma_q(0.5 * dof, 0.5 * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    #[test]
    fn ln_gamma_known_values() {
        let mut fact = 1.0f64;
        for n in 1..30 {
            // Γ(n) = (n-1)!
            assert!(close(ln_gamma(n as f64), fact.ln(), 1e-13) || fact == 1.0, "n={n}");
            if fact == 1.0 {
                assert!(ln_gamma(n as f64).abs() < 1e-13);
            }
            fact *= n as f64;
        }
        let sqrt_pi_ln = 0.5 * std::f64::consts::PI.ln();
        assert!(close(ln_gamma(0.5), sqrt_pi_ln, 1e-14));
        assert!(close(ln_gamma(1.5), sqrt_pi_ln - 2f64.ln(), 1e-13));
        // Γ(-0.5) = -2√π
        assert!(close(ln_gamma(-0.5), (2.0 * std::f64::consts::PI.sqrt()).ln(), 1e-13));
        // Stirling regime: ln Γ(1000.5)
        assert!(close(ln_gamma(1000.5), 5_908.674_175_848_677, 1e-13));
    }

    #[test]
    fn chi2_quantiles() {
        // Tabulated 95% quantiles of χ²(k).
        for &(k, x) in &[
            (1.0, 3.841_458_820_694_124),
            (2.0, 5.991_464_547_107_979),
            (10.0, 18.307_038_053_275_146),
            (100.0, 124.342_113_404_070_8),
            (1000.0, 1_074.679_448_803_441),
        ] {
            let c = chi2_cdf(x, k);
            assert!((c - 0.95).abs() < 1e-9, "k={k}: {c}");
            assert!((chi2_sf(x, k) - 0.05).abs() < 1e-9);
        }
        // The rounded values quoted in tables.
        assert!((chi2_cdf(18.307, 10.0) - 0.95).abs() < 1e-4);
        assert!((chi2_cdf(3.841, 1.0) - 0.95).abs() < 1e-4);
        assert!((chi2_cdf(124.342, 100.0) - 0.95).abs() < 1e-4);
        // 1% quantile of χ²(5) and 99% of χ²(5000).
        assert!((chi2_cdf(0.554_298_076_728_276, 5.0) - 0.01).abs() < 1e-9);
        assert!((chi2_cdf(5_235.571_838_130_11, 5000.0) - 0.99).abs() < 1e-7);
    }

    #[test]
    fn closed_forms() {
        // k = 2: CDF = 1 − e^{−x/2}; P(1, x) = 1 − e^{−x}.
        for &x in &[1e-6f64, 0.1, 1.0, 3.0, 10.0, 50.0, 200.0] {
            let sf = (-0.5 * x).exp();
            assert!(close(chi2_sf(x, 2.0), sf, 1e-12), "x={x}");
            assert!(close(chi2_cdf(x, 2.0), 1.0 - sf, 1e-10) || x < 1e-3);
        }
        // Small upper tails stay relatively accurate: Q(1, 700) = e^{-700}.
        assert!(close(regularized_gamma_q(1.0, 700.0), (-700.0f64).exp(), 1e-10));
        assert_eq!(regularized_gamma_p(2.0, 0.0), 0.0);
        assert_eq!(regularized_gamma_q(2.0, f64::INFINITY), 0.0);
        assert!(regularized_gamma_p(0.0, 1.0).is_nan());
        assert!(regularized_gamma_p(1.0, -1.0).is_nan());
        // P + Q = 1 across the series/continued-fraction switch.
        for &a in &[0.5, 3.0, 40.0, 2575.5] {
            for &f in &[0.5, 0.99, 1.0, 1.01, 1.5] {
                let x = f * (a + 1.0);
                let s = regularized_gamma_p(a, x) + regularized_gamma_q(a, x);
                assert!((s - 1.0).abs() < 1e-12, "a={a} x={x}: {s}");
            }
        }
    }
}
