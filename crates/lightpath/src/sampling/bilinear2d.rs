//! A density on the unit square that is bilinear on each cell of a regular grid, blended
//! linearly across slices indexed by up to three continuous parameters. This is the warp of
//! Dupuy & Jakob 2018 ("An Adaptive Parameterization for Efficient Material Acquisition and
//! Rendering", §5), with which the measured BSDFs of pbrt-v4 and Mitsuba 3 map between their
//! tables and directions; a measured file's tables only mean what they mean under this exact
//! mapping, so `sample` and `invert` follow it step by step: the marginal in y first, then
//! the conditional in x, each inverted exactly (a density linear across a cell has a
//! quadratic CDF there).
//!
//! Between slices the density and both CDF tables are interpolated with the same weights.
//! Each slice's tables being normalized, that samples exactly the blend of the slices'
//! densities, and `eval` returns that blend's density.

use crate::math::Vec2;

/// The smallest sample value `sample` uses, and 1 minus it the largest: the ends of the
/// square would put a sample on a cell boundary with a zero-width search interval.
const EDGE: f32 = f32::EPSILON / 2.0;

/// A bilinear density or interpolant on `[0, 1]²` (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Bilinear2D {
    /// Grid points along x and along y (each at least 2): (w−1)×(h−1) cells.
    w: usize,
    h: usize,
    /// The parameters' grids, each ascending; a slice is one combination of their points,
    /// the last parameter varying fastest.
    params: Vec<Vec<f32>>,
    /// Each slice's values at the grid points, x fastest.
    data: Vec<f32>,
    /// Per slice, for sampling: per grid row y, the integral of the density over
    /// `[0, x_{i+1}]` for each cell i, h·(w−1) values (normalized with the slice).
    cond_cdf: Vec<f32>,
    /// Per slice, for sampling: the integral over `[0, 1] × [0, y_{j+1}]` for each row of
    /// cells j, h−1 values ending at 1.
    marg_cdf: Vec<f32>,
}

/// The slices that parameters fall between and their blend weights: up to 2³ of them.
struct Corners {
    slice: [usize; 8],
    weight: [f32; 8],
    n: usize,
}

impl Corners {
    /// The blend of `table` at entry `i` of each slice (slices `len` entries apart).
    #[inline]
    fn lookup(&self, table: &[f32], len: usize, i: usize) -> f32 {
        (0..self.n).map(|k| self.weight[k] * table[self.slice[k] * len + i]).sum()
    }
}

fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

/// The smallest index in `[0, last]` whose `below` is false, or `last` if none is.
fn first_not(last: usize, below: impl Fn(usize) -> bool) -> usize {
    let (mut lo, mut hi) = (0, last);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if below(mid) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

/// Within one cell of width `1/inv_width` whose density runs linearly from `v0` to `v1`: the
/// fraction of the cell at which the integral from its start reaches `mass`.
fn sample_segment(mass: f32, inv_width: f32, v0: f32, v1: f32) -> f32 {
    let s = 2.0 * inv_width * mass;
    if (v0 - v1).abs() > 1e-4 * (v0 + v1) {
        // (v1 − v0)/2·t² + v0·t = mass·inv_width, solved for t in [0, 1].
        (v0 - (v0 * v0 + s * (v1 - v0)).max(0.0).sqrt()) / (v0 - v1)
    } else if v0 + v1 != 0.0 {
        s / (v0 + v1)
    } else {
        s
    }
}

/// The inverse of [`sample_segment`]: the integral over the first `t` of the cell.
fn invert_segment(t: f32, width: f32, v0: f32, v1: f32) -> f32 {
    t * lerp(v0, v1, 0.5 * t) * width
}

impl Bilinear2D {
    /// A table of `w × h` grid points per slice, slices ordered by `params` (the last one
    /// fastest). With `sampling`, each slice is normalized to a density on the square and
    /// gets the tables `sample` and `invert` need; without, `eval` interpolates the values as
    /// given. Errors name what is wrong: sizes, unsorted or non-finite grids, values that are
    /// not finite, or (for a density) negative.
    pub fn new(
        data: Vec<f32>,
        w: usize,
        h: usize,
        params: Vec<Vec<f32>>,
        sampling: bool,
    ) -> Result<Bilinear2D, String> {
        if w < 2 || h < 2 {
            return Err(format!("a {w}×{h} grid: each side needs at least 2 points"));
        }
        if params.len() > 3 {
            return Err(format!("{} parameters: at most 3", params.len()));
        }
        for (d, g) in params.iter().enumerate() {
            if g.is_empty() || g.iter().any(|v| !v.is_finite()) || g.windows(2).any(|p| p[0] >= p[1]) {
                return Err(format!("parameter {d}: its grid {g:?} is not finite and strictly ascending"));
            }
        }
        let slices: usize = params.iter().map(Vec::len).product();
        if Some(data.len()) != w.checked_mul(h).and_then(|n| n.checked_mul(slices)) {
            return Err(format!("{} values for {slices} slices of {w}×{h}", data.len()));
        }
        if let Some(v) = data.iter().find(|v| !v.is_finite() || (sampling && **v < 0.0)) {
            return Err(format!(
                "a value of {v} in a table that must be finite{}",
                if sampling { " and non-negative" } else { "" }
            ));
        }
        let mut table = Bilinear2D { w, h, params, data, cond_cdf: Vec::new(), marg_cdf: Vec::new() };
        if sampling {
            table.build_cdfs(slices);
        }
        Ok(table)
    }

    /// Normalizes each slice and tabulates its CDFs (in f64, then rounded).
    fn build_cdfs(&mut self, slices: usize) {
        let (w, h) = (self.w, self.h);
        let (half_dx, half_dy) = (0.5 / (w - 1) as f64, 0.5 / (h - 1) as f64);
        self.cond_cdf = vec![0.0; slices * h * (w - 1)];
        self.marg_cdf = vec![0.0; slices * (h - 1)];
        let mut rows = vec![0.0f64; h];
        let mut cond = vec![0.0f64; h * (w - 1)];
        let mut marg = vec![0.0f64; h - 1];
        for s in 0..slices {
            let d = &mut self.data[s * w * h..(s + 1) * w * h];
            for (y, row) in rows.iter_mut().enumerate() {
                let mut acc = 0.0;
                for x in 0..w - 1 {
                    acc += half_dx * (d[y * w + x] as f64 + d[y * w + x + 1] as f64);
                    cond[y * (w - 1) + x] = acc;
                }
                *row = acc;
            }
            let mut acc = 0.0;
            for y in 0..h - 1 {
                acc += half_dy * (rows[y] + rows[y + 1]);
                marg[y] = acc;
            }
            // A slice with no mass stays zero: its samples get pdf 0 and are discarded.
            let norm = if acc > 0.0 { 1.0 / acc } else { 0.0 };
            for (o, c) in self.cond_cdf[s * h * (w - 1)..].iter_mut().zip(&cond) {
                *o = (c * norm) as f32;
            }
            for (o, m) in self.marg_cdf[s * (h - 1)..].iter_mut().zip(&marg) {
                *o = (m * norm) as f32;
            }
            for v in d.iter_mut() {
                *v = (*v as f64 * norm) as f32;
            }
        }
    }

    /// The slices around `params` (one value per parameter) and their weights; values outside
    /// a grid take its end slice.
    fn corners(&self, params: &[f32]) -> Corners {
        debug_assert_eq!(params.len(), self.params.len());
        let mut c = Corners { slice: [0; 8], weight: [0.0; 8], n: 1 };
        c.weight[0] = 1.0;
        let mut stride = 1;
        for (g, &p) in self.params.iter().zip(params).rev() {
            if g.len() > 1 {
                // The cell [g[i], g[i+1]] holding p, i in [0, n−2].
                let i = g[1..g.len() - 1].partition_point(|&v| v < p);
                let t = ((p - g[i]) / (g[i + 1] - g[i])).clamp(0.0, 1.0);
                let t = if t.is_nan() { 0.0 } else { t };
                for k in 0..c.n {
                    c.slice[c.n + k] = c.slice[k] + (i + 1) * stride;
                    c.weight[c.n + k] = c.weight[k] * t;
                    c.slice[k] += i * stride;
                    c.weight[k] *= 1.0 - t;
                }
                c.n *= 2;
            }
            stride *= g.len();
        }
        c
    }

    /// The cell holding `p` (clamped to the square) and the position within it.
    fn cell(&self, p: Vec2) -> (usize, usize, Vec2) {
        let q = p.clamp(Vec2::ZERO, Vec2::ONE) * Vec2::new((self.w - 1) as f32, (self.h - 1) as f32);
        let col = (q.x as usize).min(self.w - 2);
        let row = (q.y as usize).min(self.h - 2);
        (col, row, q - Vec2::new(col as f32, row as f32))
    }

    /// The four corner values of cell (`col`, `row`): (x₀y₀, x₁y₀, x₀y₁, x₁y₁).
    fn cell_values(&self, c: &Corners, col: usize, row: usize) -> [f32; 4] {
        let (w, n) = (self.w, self.w * self.h);
        let k = row * w + col;
        [k, k + 1, k + w, k + w + 1].map(|i| c.lookup(&self.data, n, i))
    }

    /// The interpolated value at `p` for `params`: the density, for a table built for
    /// sampling.
    pub fn eval(&self, p: Vec2, params: &[f32]) -> f32 {
        let c = self.corners(params);
        let (col, row, f) = self.cell(p);
        let [v00, v10, v01, v11] = self.cell_values(&c, col, row);
        lerp(lerp(v00, v10, f.x), lerp(v01, v11, f.x), f.y)
    }

    /// Maps uniform `u` to a point of the square distributed by the density for `params`;
    /// returns it with its density. Needs a table built for sampling.
    pub fn sample(&self, u: Vec2, params: &[f32]) -> (Vec2, f32) {
        debug_assert!(!self.marg_cdf.is_empty(), "a table built without sampling");
        let c = self.corners(params);
        let (w, h) = (self.w, self.h);
        let (n_cond, n_marg) = (h * (w - 1), h - 1);
        let mut u = u.clamp(Vec2::splat(EDGE), Vec2::splat(1.0 - EDGE));
        // The row of cells, from the marginal CDF.
        let marg = |i: usize| c.lookup(&self.marg_cdf, n_marg, i);
        let row = first_not(n_marg - 1, |i| marg(i) < u.y);
        if row > 0 {
            u.y -= marg(row - 1);
        }
        // Within the row: the x-integral of the density is linear in y, from r0 to r1.
        let cond = |i: usize| c.lookup(&self.cond_cdf, n_cond, i);
        let base = row * (w - 1);
        let (r0, r1) = (cond(base + w - 2), cond(base + 2 * (w - 1) - 1));
        let fy = sample_segment(u.y, (h - 1) as f32, r0, r1);
        // The column, from the conditional CDF at that height.
        u.x *= lerp(r0, r1, fy);
        let cond_at = |i: usize| lerp(cond(base + i), cond(base + w - 1 + i), fy);
        let col = first_not(w - 2, |i| cond_at(i) < u.x);
        if col > 0 {
            u.x -= cond_at(col - 1);
        }
        let [v00, v10, v01, v11] = self.cell_values(&c, col, row);
        let (c0, c1) = (lerp(v00, v01, fy), lerp(v10, v11, fy));
        let fx = sample_segment(u.x, (w - 1) as f32, c0, c1);
        let p = Vec2::new((col as f32 + fx) / (w - 1) as f32, (row as f32 + fy) / (h - 1) as f32);
        (p, lerp(c0, c1, fx))
    }

    /// The inverse of [`sample`](Self::sample): the `u` that maps to `p`, and the density at
    /// `p`.
    pub fn invert(&self, p: Vec2, params: &[f32]) -> (Vec2, f32) {
        debug_assert!(!self.marg_cdf.is_empty(), "a table built without sampling");
        let c = self.corners(params);
        let (w, h) = (self.w, self.h);
        let (n_cond, n_marg) = (h * (w - 1), h - 1);
        let (col, row, f) = self.cell(p);
        let [v00, v10, v01, v11] = self.cell_values(&c, col, row);
        let (c0, c1) = (lerp(v00, v01, f.y), lerp(v10, v11, f.y));
        let pdf = lerp(c0, c1, f.x);
        let cond = |i: usize| c.lookup(&self.cond_cdf, n_cond, i);
        let base = row * (w - 1);
        let mut ux = invert_segment(f.x, 1.0 / (w - 1) as f32, c0, c1);
        if col > 0 {
            ux += lerp(cond(base + col - 1), cond(base + w - 1 + col - 1), f.y);
        }
        let (r0, r1) = (cond(base + w - 2), cond(base + 2 * (w - 1) - 1));
        ux /= lerp(r0, r1, f.y);
        let mut uy = invert_segment(f.y, 1.0 / (h - 1) as f32, r0, r1);
        if row > 0 {
            uy += c.lookup(&self.marg_cdf, n_marg, row - 1);
        }
        (Vec2::new(ux, uy), pdf)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::testing::Chi2Test;

    /// A lumpy positive table: `slices` slices of `w × h`.
    fn lumpy(w: usize, h: usize, slices: usize, seed: u64) -> Vec<f32> {
        let mut rng = Pcg32::new(seed, 1);
        (0..w * h * slices).map(|_| 0.05 + rng.next_f32() * rng.next_f32() * 4.0).collect()
    }

    /// The warp's points follow its density, for a single slice and for parameters between
    /// slices of a three-parameter table (Šidák family of three).
    #[test]
    fn sample_chi2_against_eval() {
        let single = Bilinear2D::new(lumpy(7, 5, 1, 3), 7, 5, vec![], true).unwrap();
        let params = vec![vec![0.0, 1.0], vec![-1.0, 0.5, 2.0], vec![3.0, 4.0]];
        let blended = Bilinear2D::new(lumpy(6, 9, 12, 4), 6, 9, params, true).unwrap();
        let cases: [(&str, &Bilinear2D, [f32; 3]); 3] = [
            ("bilinear2d_single", &single, [0.0; 3]),
            ("bilinear2d_blend", &blended, [0.3, 1.1, 3.75]),
            ("bilinear2d_clamped", &blended, [-2.0, 0.5, 9.0]),
        ];
        for (name, t, p) in cases {
            let p = &p[..t.params.len()];
            Chi2Test::planar(name, Vec2::ZERO, Vec2::ONE)
                .resolution(40, 40)
                .test_count(3)
                .run(|u| Some(t.sample(u, p).0), |x: Vec2| t.eval(x, p))
                .assert_passed();
        }
    }

    /// `sample` returns `eval`'s density, and `invert` undoes it.
    #[test]
    fn invert_undoes_sample() {
        let params = vec![vec![0.0, 1.0, 2.0], vec![5.0, 6.0]];
        let t = Bilinear2D::new(lumpy(8, 6, 6, 9), 8, 6, params, true).unwrap();
        let mut rng = Pcg32::new(11, 2);
        for _ in 0..20_000 {
            let p = [rng.next_f32() * 2.4 - 0.2, 4.9 + rng.next_f32() * 1.2];
            let u = Vec2::new(rng.next_f32(), rng.next_f32());
            let (x, pdf) = t.sample(u, &p);
            assert!((pdf - t.eval(x, &p)).abs() <= 1e-4 * pdf, "pdf {pdf} vs eval {}", t.eval(x, &p));
            let (back, pdf2) = t.invert(x, &p);
            assert!(
                (back - u.clamp(Vec2::splat(EDGE), Vec2::splat(1.0 - EDGE))).abs().max_element() < 2e-4,
                "{u} → {x} → {back}"
            );
            assert!((pdf2 - pdf).abs() <= 1e-4 * pdf);
        }
    }

    /// Without sampling the values are interpolated as given: exact at grid points and
    /// bilinear between them, blended linearly across a parameter.
    #[test]
    fn interpolates_unnormalized_values() {
        // Two slices of 2×2: the second is the first plus 10.
        let data = vec![1.0, 2.0, 3.0, 5.0, 11.0, 12.0, 13.0, 15.0];
        let t = Bilinear2D::new(data, 2, 2, vec![vec![0.0, 2.0]], false).unwrap();
        assert_eq!(t.eval(Vec2::new(1.0, 0.0), &[0.0]), 2.0);
        assert_eq!(t.eval(Vec2::new(0.0, 1.0), &[2.0]), 13.0);
        // Centre: the mean of the corners, 2.75, plus 10·(0.5/2).
        assert!((t.eval(Vec2::splat(0.5), &[0.5]) - 5.25).abs() < 1e-6);
    }

    /// Bad tables are refused with a reason.
    #[test]
    fn rejects_bad_tables() {
        assert!(Bilinear2D::new(vec![1.0; 4], 1, 4, vec![], false).unwrap_err().contains("at least 2"));
        assert!(Bilinear2D::new(vec![1.0; 5], 2, 2, vec![], false).unwrap_err().contains("5 values"));
        assert!(Bilinear2D::new(vec![1.0; 8], 2, 2, vec![vec![1.0, 1.0]], false).unwrap_err().contains("ascending"));
        assert!(Bilinear2D::new(vec![1.0, -1.0, 1.0, 1.0], 2, 2, vec![], true).unwrap_err().contains("non-negative"));
        assert!(Bilinear2D::new(vec![1.0, f32::NAN, 1.0, 1.0], 2, 2, vec![], false).unwrap_err().contains("finite"));
    }
}
