//! Tabulated distributions over `n` weights: a piecewise-constant density on `[0, 1)` with
//! inversion sampling ([`Distribution1D`], also usable as a discrete distribution), and
//! Walker's alias method for O(1) discrete sampling ([`AliasTable`]).
//!
//! Both are built from non-negative finite `f32` weights, not all zero, and never return an
//! index whose weight is 0. Sums and CDFs are accumulated in `f64`.

use super::ONE_MINUS_EPSILON;

/// Checks the weights and returns them with their sum, or `None` if they are empty, contain a
/// negative or non-finite value, or are all zero. Weights so small relative to the total that
/// their probability underflows `f32` are replaced by 0, so that no index with a zero `pmf` (or
/// `pdf`) can ever be sampled.
fn effective_weights(weights: &[f32]) -> Option<(Vec<f32>, f64)> {
    if weights.is_empty() || weights.iter().any(|w| !w.is_finite() || *w < 0.0) {
        return None;
    }
    let sum: f64 = weights.iter().map(|&w| w as f64).sum();
    if sum <= 0.0 {
        return None;
    }
    let w: Vec<f32> = weights.iter().map(|&w| if (w as f64 / sum) as f32 > 0.0 { w } else { 0.0 }).collect();
    // The largest weight has probability ≥ 1/n, so something is left.
    let sum = w.iter().map(|&w| w as f64).sum();
    Some((w, sum))
}

/// A random number as `f64` in `[0, 1 - 2^-24]` (NaN and negative values become 0).
fn clamp_u(u: f32) -> f64 {
    if u > 0.0 {
        u.min(ONE_MINUS_EPSILON) as f64
    } else {
        0.0
    }
}

/// A remapped `f64` sample value as `f32` in `[0, 1)`.
fn to_unit_f32(x: f64) -> f32 {
    if x > 0.0 {
        (x as f32).min(ONE_MINUS_EPSILON)
    } else {
        0.0
    }
}

/// Distributions of at most this many segments (a light's few triangles, a scene's few lights)
/// find a segment by scanning their CDF rather than through the guide table.
const SHORT: usize = 8;

/// The last index `i` in `lo..end` with `cdf[i] ≤ u`, given `cdf[lo] ≤ u`. With `lo = 0` and
/// `end = n` this is the segment of `u`: `cdf[0] = 0 ≤ u`, and a zero-weight segment `i` has
/// `cdf[i + 1] = cdf[i] ≤ u`, so it is never the last such index (`cdf[n] = 1 > u`).
fn search(cdf: &[f64], lo: usize, end: usize, u: f64) -> usize {
    lo + cdf[lo..end].partition_point(|&c| c <= u) - 1
}

/// A piecewise-constant density on `[0, 1)` with `n` equal segments, segment `i` having height
/// proportional to `weights[i]`; sampled by inverting its CDF.
///
/// The density of `x` in segment `i` is `weights[i] / integral()`; as a discrete distribution the
/// probability of segment `i` is `weights[i] / Σ weights`.
///
/// Only the support is stored: the segments from the first of positive weight to the last. The
/// zero runs at either end have no CDF steps to search and no density to look up, and they can
/// be most of a distribution (an environment map's MIS-compensated rows keep only the sun), so
/// a sample then reads a few cache lines instead of a row of the whole map.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    /// Segments in all, `n`.
    len: usize,
    /// The first segment of positive weight: `func[s]` is the weight of segment `first + s`.
    first: usize,
    /// The weights of the support, from `first` to the last positive one.
    func: Vec<f32>,
    /// The CDF over the support, `m + 1` values for `m` segments: `cdf[0] = 0 ≤ … ≤ cdf[m] = 1`
    /// (exactly). The whole distribution's CDF is 0 before the support and 1 after it.
    cdf: Vec<f64>,
    /// `Σ func / n`.
    func_int: f64,
    /// `Σ func`.
    sum: f64,
    /// Guide table (the "cutpoint" method of Chen & Asau 1974; Devroye 1986, §III.2.4):
    /// `guide[k]` is the support segment of `u = k / m`, for `k` in `0..=m`. The segment of any
    /// `u` in `[k/m, (k+1)/m)` lies between `guide[k]` and `guide[k + 1]`, which a short search
    /// finds instead of a binary search over the whole CDF, whose dependent loads dominated
    /// sampling an environment map.
    guide: Vec<u32>,
}

impl Distribution1D {
    /// Builds the distribution, or returns `None` if `weights` is empty, contains a negative or
    /// non-finite weight, or sums to 0. A weight whose probability `w / Σ weights` underflows
    /// `f32` is treated as 0.
    pub fn new(weights: &[f32]) -> Option<Distribution1D> {
        let (func, sum) = effective_weights(weights)?;
        let len = func.len();
        // Something is left (see `effective_weights`), so the support is not empty.
        let first = func.iter().position(|&w| w > 0.0)?;
        let last = func.iter().rposition(|&w| w > 0.0)?;
        let func = func[first..=last].to_vec();
        let m = func.len();
        let mut cdf = Vec::with_capacity(m + 1);
        let mut acc = 0.0f64;
        cdf.push(0.0);
        for &w in &func {
            acc += w as f64;
            cdf.push(acc / sum);
        }
        // The last partial sum is `sum` itself, but make the end point exact regardless.
        cdf[m] = 1.0;
        assert!(m < u32::MAX as usize, "too many segments for the guide table");
        let guide = (0..=m).map(|k| search(&cdf, 0, m, k as f64 / m as f64) as u32).collect();
        Some(Distribution1D { len, first, func, cdf, func_int: sum / len as f64, sum, guide })
    }

    /// Number of segments `n`.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false: a distribution has at least one segment (kept for API symmetry with `len`).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The integral of the (unnormalised) step function over `[0, 1)`: `Σ weights / n`, as
    /// pbrt's `funcInt`. The normalised density is `weights[i] / integral()`.
    pub fn integral(&self) -> f32 {
        self.func_int as f32
    }

    /// The segment containing `x ∈ [0, 1]` (`x = 1` belongs to the last one).
    fn segment_of(&self, x: f32) -> usize {
        ((x as f64 * self.len as f64) as usize).min(self.len - 1)
    }

    /// The support segment `s` with `cdf[s] ≤ u < cdf[s + 1]`: segment `first + s`, whose weight
    /// is positive for `u < 1`.
    fn find_segment(&self, u: f64) -> usize {
        let m = self.func.len();
        if m <= SHORT {
            // A few comparisons with no dependent loads: the same segment as `search` finds.
            return self.cdf[1..m].iter().filter(|&&c| c <= u).count();
        }
        let k = ((u * m as f64) as usize).min(m - 1);
        let (lo, hi) = (self.guide[k] as usize, self.guide[k + 1] as usize);
        // The guide's bracket holds the answer when u really lies in [k/m, (k+1)/m], which
        // the rounding of u·m could spoil at a boundary: checked, the full search otherwise.
        let s = if self.cdf[lo] <= u && u < self.cdf[hi + 1] {
            search(&self.cdf, lo, hi + 1, u)
        } else {
            search(&self.cdf, 0, m, u)
        };
        debug_assert!(self.func[s] > 0.0, "segment {} of zero weight chosen for u = {u}", self.first + s);
        s
    }

    /// Samples a point `x ∈ [0, 1)` with density proportional to the weights: returns `x`, its
    /// density [`pdf(x)`](Self::pdf) (`weights[i] / integral()`) and its segment `i` (never one of
    /// zero weight). `u` is clamped into `[0, 1)`.
    pub fn sample_continuous(&self, u: f32) -> (f32, f32, usize) {
        let u = clamp_u(u);
        let s = self.find_segment(u);
        let du = (u - self.cdf[s]) / (self.cdf[s + 1] - self.cdf[s]);
        let i = self.first + s;
        let mut x = to_unit_f32((i as f64 + du) / self.len as f64);
        // Rounding to f32 may push x across a segment boundary: bring it back so that
        // `pdf(x)` and the returned segment agree.
        while self.segment_of(x) > i {
            x = f32::from_bits(x.to_bits() - 1);
        }
        while self.segment_of(x) < i {
            x = f32::from_bits(x.to_bits() + 1);
        }
        (x, (self.func[s] as f64 / self.func_int) as f32, i)
    }

    /// The weight of segment `i`, 0 outside the support.
    fn weight(&self, i: usize) -> f32 {
        i.checked_sub(self.first).and_then(|s| self.func.get(s)).map_or(0.0, |&w| w)
    }

    /// Density of [`sample_continuous`](Self::sample_continuous) at `x`: `weights[i] /
    /// integral()` for `x` in segment `i`, and 0 outside `[0, 1]`.
    pub fn pdf(&self, x: f32) -> f32 {
        if !(0.0..=1.0).contains(&x) {
            return 0.0;
        }
        (self.weight(self.segment_of(x)) as f64 / self.func_int) as f32
    }

    /// Samples a segment index `i` with probability `weights[i] / Σ weights`: returns `i` (never
    /// one of zero weight), its probability [`pmf(i)`](Self::pmf) and `u` remapped to `[0, 1)`
    /// within the segment's CDF interval, which is uniform and independent of `i` and so can be
    /// reused as a fresh random number.
    #[inline] // in the path loop's light sampling: a second caller (tabulated phase functions) outlined it
    pub fn sample_discrete(&self, u: f32) -> (usize, f32, f32) {
        let u = clamp_u(u);
        let s = self.find_segment(u);
        let du = (u - self.cdf[s]) / (self.cdf[s + 1] - self.cdf[s]);
        let i = self.first + s;
        (i, self.pmf(i), to_unit_f32(du))
    }

    /// Probability of index `i` under [`sample_discrete`](Self::sample_discrete): `weights[i] /
    /// Σ weights` (0 for `i ≥ len()`).
    pub fn pmf(&self, i: usize) -> f32 {
        (self.weight(i) as f64 / self.sum) as f32
    }
}

/// Walker's alias method (Walker 1977; construction after Vose 1991): samples one of `n`
/// indices with probability proportional to its weight in O(1), from one random number.
///
/// Each of the `n` equal-probability bins holds a threshold `q` and an alias: the bin's own index
/// is returned when the fractional part of `u·n` is below `q`, the alias otherwise. Zero-weight
/// indices have `q = 0` and are never anyone's alias, so they are never returned.
#[derive(Clone, Debug)]
pub struct AliasTable {
    /// Per-bin threshold in `[0, 1]`.
    q: Vec<f64>,
    /// Per-bin alias index (always of positive weight).
    alias: Vec<usize>,
    /// `weights[i] / Σ weights`.
    pmf: Vec<f32>,
}

impl AliasTable {
    /// Builds the table, or returns `None` if `weights` is empty, contains a negative or
    /// non-finite weight, or sums to 0. A weight whose probability `w / Σ weights` underflows
    /// `f32` is treated as 0.
    pub fn new(weights: &[f32]) -> Option<AliasTable> {
        let (weights, sum) = effective_weights(weights)?;
        let weights = &weights[..];
        let n = weights.len();
        let pmf = weights.iter().map(|&w| (w as f64 / sum) as f32).collect();
        // Scaled probabilities: mean 1. Bins below 1 are filled up from bins above 1.
        let mut p: Vec<f64> = weights.iter().map(|&w| w as f64 / sum * n as f64).collect();
        let mut q = vec![1.0f64; n];
        let mut alias: Vec<usize> = (0..n).collect();
        let (mut small, mut large): (Vec<usize>, Vec<usize>) = (0..n).partition(|&i| p[i] < 1.0);
        while let (Some(&s), Some(&l)) = (small.last(), large.last()) {
            small.pop();
            q[s] = p[s];
            alias[s] = l;
            p[l] -= 1.0 - p[s];
            if p[l] < 1.0 {
                large.pop();
                small.push(l);
            }
        }
        // What is left has probability 1 up to rounding. A left-over zero-weight bin (possible
        // only through accumulated rounding) must still never be returned: send it to a
        // positive-weight index.
        let fallback = (0..n).find(|&i| weights[i] > 0.0).expect("weight sum is positive");
        for i in small.into_iter().chain(large) {
            if weights[i] > 0.0 {
                q[i] = 1.0;
            } else {
                q[i] = 0.0;
                alias[i] = fallback;
            }
        }
        Some(AliasTable { q, alias, pmf })
    }

    /// Number of indices `n`.
    pub fn len(&self) -> usize {
        self.pmf.len()
    }

    /// Always false: a table has at least one entry (kept for API symmetry with `len`).
    pub fn is_empty(&self) -> bool {
        self.pmf.is_empty()
    }

    /// Samples an index `i` with probability `weights[i] / Σ weights`: returns `i` (never one of
    /// zero weight), its probability [`pmf(i)`](Self::pmf) and `u` remapped to `[0, 1)`
    /// (uniform and independent of `i`, with about `24 − log₂ n` bits left). `u` is clamped
    /// into `[0, 1)`.
    pub fn sample(&self, u: f32) -> (usize, f32, f32) {
        let n = self.pmf.len();
        let x = clamp_u(u) * n as f64;
        let bin = (x as usize).min(n - 1);
        let frac = x - bin as f64;
        let q = self.q[bin];
        let (i, remapped) = if frac < q { (bin, frac / q) } else { (self.alias[bin], (frac - q) / (1.0 - q)) };
        debug_assert!(self.pmf[i] > 0.0);
        (i, self.pmf[i], to_unit_f32(remapped))
    }

    /// Probability of index `i`: `weights[i] / Σ weights` (0 for `i ≥ len()`).
    pub fn pmf(&self, i: usize) -> f32 {
        self.pmf.get(i).copied().unwrap_or(0.0)
    }

    /// The exact probability with which [`sample`](Self::sample) returns each index given a
    /// continuous uniform `u` (for tests: it equals `pmf` up to rounding).
    #[cfg(test)]
    fn realized_probabilities(&self) -> Vec<f64> {
        let n = self.len();
        let mut p = vec![0.0; n];
        for b in 0..n {
            p[b] += self.q[b] / n as f64;
            p[self.alias[b]] += (1.0 - self.q[b]) / n as f64;
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;

    const WEIGHTS: [f32; 9] = [0.0, 3.0, 0.5, 0.0, 0.0, 7.25, 1e-3, 2.0, 0.0];

    impl Distribution1D {
        /// The CDF over all `n` segments, zero runs at the ends included.
        fn full_cdf(&self) -> Vec<f64> {
            let mut cdf = vec![0.0; self.first];
            cdf.extend(&self.cdf);
            cdf.resize(self.len + 1, 1.0);
            cdf
        }
    }

    /// u values that probe edges: 0, the largest value below 1, the CDF breakpoints and their
    /// neighbours, and a fine grid.
    fn probe_us(breaks: &[f64]) -> Vec<f32> {
        let mut us = vec![0.0, ONE_MINUS_EPSILON, 1.0, -0.5, 2.0, f32::NAN];
        for &b in breaks {
            let f = b as f32;
            us.push(f);
            if f > 0.0 {
                us.push(f32::from_bits(f.to_bits() - 1));
            }
            us.push(f32::from_bits(f.to_bits() + 1));
        }
        us.extend((0..10_000).map(|i| i as f32 / 10_000.0));
        us
    }

    /// The guide table's bracketed search over the support, and the scan of short supports,
    /// return exactly the segment of a binary search over the whole CDF, at and around every CDF
    /// break and every guide point `k / m`, for distributions with runs of zero weights (inside
    /// and at both ends, long and short), one dominant weight and equal weights.
    #[test]
    fn guided_search_matches_full_search() {
        let mut rng = crate::sampler::Pcg32::new(5, 0);
        let skewed: Vec<f32> = (0..1000).map(|i| if i % 7 < 3 { 0.0 } else { rng.next_f32().powi(8) }).collect();
        let mut spike = vec![1e-6f32; 257];
        spike[100] = 1e6;
        let short = [vec![2.0, 2.0], vec![0.0, 0.0, 3.0, 0.0], vec![1.0, 0.0, 2.0, 0.0, 0.0, 5.0, 1e-6, 0.0]];
        // A sun in a compensated map row: a short support far from both ends.
        let mut sun = vec![0.0f32; 1024];
        sun[600..670].iter_mut().enumerate().for_each(|(i, w)| *w = 1.0 + (i % 5) as f32);
        let mut short_support = vec![0.0f32; 500];
        short_support[497] = 1.0;
        short_support[499] = 2.0;
        let guided =
            [skewed, spike, vec![1.0; 64], vec![0.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 4.0, 3.0], sun, short_support];
        for weights in short.into_iter().chain(guided) {
            let d = Distribution1D::new(&weights).unwrap();
            let (n, m, full) = (d.len(), d.func.len(), d.full_cdf());
            assert_eq!(n, weights.len());
            let guide_points: Vec<f64> = (0..=m).map(|k| k as f64 / m as f64).collect();
            let mut us: Vec<f64> = probe_us(&full).into_iter().chain(probe_us(&guide_points)).map(clamp_u).collect();
            us.extend(
                guide_points.iter().flat_map(|&x| [x, x.next_down(), x.next_up()]).filter(|x| (0.0..1.0).contains(x)),
            );
            for u in us {
                assert_eq!(d.first + d.find_segment(u), search(&full, 0, n, u), "u = {u}");
            }
        }
    }

    #[test]
    fn rejects_invalid_weights() {
        assert!(Distribution1D::new(&[]).is_none());
        assert!(Distribution1D::new(&[0.0, 0.0]).is_none());
        assert!(Distribution1D::new(&[1.0, -1.0]).is_none());
        assert!(Distribution1D::new(&[1.0, f32::NAN]).is_none());
        assert!(Distribution1D::new(&[1.0, f32::INFINITY]).is_none());
        assert!(AliasTable::new(&[]).is_none());
        assert!(AliasTable::new(&[0.0]).is_none());
        assert!(AliasTable::new(&[2.0, -0.0, -1e-30]).is_none());
        assert!(AliasTable::new(&[f32::NAN]).is_none());
        assert!(Distribution1D::new(&[-0.0, 1.0]).is_some());
    }

    #[test]
    fn distribution_basics() {
        let d = Distribution1D::new(&WEIGHTS).unwrap();
        assert_eq!(d.len(), 9);
        let sum: f32 = WEIGHTS.iter().sum();
        assert!((d.integral() - sum / 9.0).abs() < 1e-6);
        for (i, &w) in WEIGHTS.iter().enumerate() {
            assert!((d.pmf(i) - w / sum).abs() < 1e-7);
            let x = (i as f32 + 0.5) / 9.0;
            assert!((d.pdf(x) - w / d.integral()).abs() < 1e-5);
        }
        assert_eq!(d.pmf(9), 0.0);
        assert_eq!(d.pdf(-0.1), 0.0);
        assert_eq!(d.pdf(1.5), 0.0);
        assert_eq!(d.pdf(f32::NAN), 0.0);
        // pdf integrates to 1 and pmf sums to 1.
        let n = 9000;
        let int: f64 = (0..n).map(|k| d.pdf((k as f32 + 0.5) / n as f32) as f64 / n as f64).sum();
        assert!((int - 1.0).abs() < 1e-5, "{int}");
        let total: f32 = (0..9).map(|i| d.pmf(i)).sum();
        assert!((total - 1.0).abs() < 1e-6);
    }

    #[test]
    fn distribution_never_returns_zero_weight_and_stays_in_range() {
        let d = Distribution1D::new(&WEIGHTS).unwrap();
        for u in probe_us(&d.full_cdf()) {
            let (x, pdf, i) = d.sample_continuous(u);
            assert!((0.0..1.0).contains(&x), "u={u} x={x}");
            assert!(WEIGHTS[i] > 0.0, "u={u} gave zero-weight segment {i}");
            assert_eq!(d.pdf(x), pdf, "u={u} x={x} i={i}");
            assert_eq!(d.segment_of(x), i);
            let (j, pmf, ur) = d.sample_discrete(u);
            assert_eq!(i, j);
            assert!(WEIGHTS[j] > 0.0);
            assert_eq!(pmf, d.pmf(j));
            assert!((0.0..1.0).contains(&ur), "u={u} remapped={ur}");
        }
        // The last positive segment is chosen for u → 1, the first for u = 0.
        assert_eq!(d.sample_discrete(ONE_MINUS_EPSILON).0, 7);
        assert_eq!(d.sample_discrete(0.0).0, 1);
        assert_eq!(d.sample_continuous(0.0).0, 1.0 / 9.0);
    }

    #[test]
    fn continuous_sample_inverts_cdf() {
        // x is monotone in u and CDF(x) = u.
        let d = Distribution1D::new(&[1.0, 2.0, 0.0, 1.0]).unwrap();
        let cdf = |x: f32| -> f32 {
            let x = x * 4.0;
            let w = [1.0, 2.0, 0.0, 1.0];
            let mut acc = 0.0;
            for (k, &wk) in w.iter().enumerate() {
                acc += wk * (x - k as f32).clamp(0.0, 1.0);
            }
            acc / 4.0
        };
        let mut last = -1.0;
        for k in 0..1000 {
            let u = k as f32 / 1000.0;
            let (x, _, _) = d.sample_continuous(u);
            assert!(x >= last);
            last = x;
            assert!((cdf(x) - u).abs() < 1e-5, "u={u} x={x}");
        }
    }

    #[test]
    fn single_and_tiny_weights() {
        let d = Distribution1D::new(&[5.0]).unwrap();
        assert_eq!(d.sample_continuous(0.25), (0.25, 1.0, 0));
        assert_eq!(d.sample_discrete(ONE_MINUS_EPSILON).0, 0);
        // Weights spanning many orders of magnitude (f32 sum would lose the small ones).
        let w = [1e-30f32, 1e30, 0.0, 1e-30];
        let d = Distribution1D::new(&w).unwrap();
        for u in probe_us(&d.full_cdf()) {
            let (i, pmf, ur) = d.sample_discrete(u);
            assert!(w[i] > 0.0 && pmf > 0.0 && ur < 1.0);
            let (_, pdf, _) = d.sample_continuous(u);
            assert!(pdf > 0.0);
        }
        // 1e-30 / 1e30 underflows f32: those entries are treated as zero weights.
        assert_eq!(d.pmf(0), 0.0);
        assert_eq!(d.sample_discrete(0.0).0, 1);
        let a = AliasTable::new(&w).unwrap();
        for u in probe_us(&[0.25, 0.5, 0.75]) {
            let (i, pmf, ur) = a.sample(u);
            assert!(w[i] > 0.0 && pmf > 0.0 && ur < 1.0);
        }
        // Tiny but representable probabilities are kept.
        let w = [1e-20f32, 1.0, 1e-20];
        let d = Distribution1D::new(&w).unwrap();
        assert_eq!(d.sample_discrete(0.0).0, 0);
        assert!(d.pmf(0) > 0.0);
    }

    #[test]
    fn alias_table_exact_probabilities() {
        let mut rng = Pcg32::new(11, 2);
        let mut sets: Vec<Vec<f32>> = vec![WEIGHTS.to_vec(), vec![1.0], vec![0.0, 1.0], vec![1.0; 7]];
        for _ in 0..50 {
            let n = 1 + (rng.next_u32() % 200) as usize;
            let w = (0..n)
                .map(|_| if rng.next_f32() < 0.3 { 0.0 } else { rng.next_f32().powi(3) * 100.0 })
                .collect::<Vec<_>>();
            if w.iter().any(|&x| x > 0.0) {
                sets.push(w);
            }
        }
        for w in &sets {
            let t = AliasTable::new(w).unwrap();
            assert_eq!(t.len(), w.len());
            let sum: f64 = w.iter().map(|&x| x as f64).sum();
            let p = t.realized_probabilities();
            for (i, &wi) in w.iter().enumerate() {
                let expect = wi as f64 / sum;
                assert!((p[i] - expect).abs() < 1e-12, "{i}: {} vs {expect}", p[i]);
                assert!((t.pmf(i) as f64 - expect).abs() < 1e-7);
                if wi == 0.0 {
                    assert_eq!(p[i], 0.0);
                    assert!(t.alias.iter().all(|&a| a != i));
                }
            }
            for u in probe_us(&[]) {
                let (i, pmf, ur) = t.sample(u);
                assert!(w[i] > 0.0, "zero-weight index {i} for u={u}");
                assert_eq!(pmf, t.pmf(i));
                assert!((0.0..1.0).contains(&ur));
            }
        }
        assert_eq!(AliasTable::new(&[1.0]).unwrap().pmf(1), 0.0);
    }

    #[test]
    fn remapped_u_is_uniform() {
        // The remapped value must be uniform within each outcome: its mean is 1/2.
        let w = [1.0f32, 0.0, 3.0, 0.5];
        let d = Distribution1D::new(&w).unwrap();
        let a = AliasTable::new(&w).unwrap();
        let mut rng = Pcg32::new(5, 5);
        let (mut md, mut ma) = ([0.0f64; 4], [0.0f64; 4]);
        let (mut cd, mut ca) = ([0usize; 4], [0usize; 4]);
        for _ in 0..200_000 {
            let u = rng.next_f32();
            let (i, _, r) = d.sample_discrete(u);
            md[i] += r as f64;
            cd[i] += 1;
            let (j, _, r) = a.sample(u);
            ma[j] += r as f64;
            ca[j] += 1;
        }
        for i in [0, 2, 3] {
            assert!((md[i] / cd[i] as f64 - 0.5).abs() < 0.01);
            assert!((ma[i] / ca[i] as f64 - 0.5).abs() < 0.01);
        }
        assert_eq!(cd[1] + ca[1], 0);
    }
}
