//! A piecewise-constant density on the unit square that can be sampled restricted to any
//! axis-aligned window, as pbrt-v4's `WindowedPiecewiseConstant2D` is for its portal light:
//! the window is the part of the portal's parameterization that a shading point sees, so it
//! changes with every point, and no per-window table can be built.
//!
//! A summed-area table (Crow 1984) holds the integral over `[0, x] × [0, y]` at the grid's
//! vertices; between them it is bilinear, exactly, for a function constant per cell, so the
//! integral over any box, cells cut by its edges included, is four lookups. Sampling inverts
//! the window's marginal in x and then the conditional in y; both are piecewise linear with
//! breaks at the cell boundaries, and are found by bisection over the cells they cross.

use crate::math::Vec2;

/// A non-negative function constant on each cell of an `nx × ny` grid over `[0, 1]²`.
#[derive(Clone, Debug)]
pub struct WindowedDistribution2D {
    nx: usize,
    ny: usize,
    /// The cells' values, row-major (y outer).
    f: Vec<f32>,
    /// `(ny + 1) × (nx + 1)`: at vertex (x, y), the sum of the cells below and left of it.
    sat: Vec<f64>,
}

/// A window in cell units: `[x0, x1] × [y0, y1]`.
#[derive(Clone, Copy, Debug)]
struct Cells {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

/// For `g` non-decreasing and linear between consecutive integers on `[a, b]`: the point where
/// it reaches `target`, and the index of the unit cell it lies in.
fn invert_piecewise_linear(a: f64, b: f64, target: f64, g: impl Fn(f64) -> f64) -> (f64, usize) {
    let first = a.floor() as usize;
    let last = (b.ceil() as usize).saturating_sub(1).max(first);
    let end = |i: usize| ((i + 1) as f64).min(b);
    // The first cell whose right end reaches the target.
    let (mut lo, mut hi) = (first, last);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if g(end(mid)) < target {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    let (s0, s1) = ((lo as f64).max(a), end(lo));
    let (g0, g1) = (g(s0), g(s1));
    let t = if g1 > g0 { ((target - g0) / (g1 - g0)).clamp(0.0, 1.0) } else { 0.0 };
    (s0 + t * (s1 - s0), lo)
}

impl WindowedDistribution2D {
    /// The function with values `f` (row-major, `ny` rows of `nx`; negative or non-finite
    /// values count as 0).
    pub fn new(f: Vec<f32>, nx: usize, ny: usize) -> WindowedDistribution2D {
        assert!(nx > 0 && ny > 0 && f.len() == nx * ny, "a {nx}×{ny} grid with {} values", f.len());
        let f: Vec<f32> = f.into_iter().map(|v| if v.is_finite() && v > 0.0 { v } else { 0.0 }).collect();
        let mut sat = vec![0.0f64; (nx + 1) * (ny + 1)];
        for y in 0..ny {
            let mut row = 0.0;
            for x in 0..nx {
                row += f[y * nx + x] as f64;
                sat[(y + 1) * (nx + 1) + x + 1] = sat[y * (nx + 1) + x + 1] + row;
            }
        }
        WindowedDistribution2D { nx, ny, f, sat }
    }

    /// The integral over `[0, x] × [0, y]`, in cell units (x ∈ [0, nx], y ∈ [0, ny]).
    fn cumulative(&self, x: f64, y: f64) -> f64 {
        let (xi, yi) = ((x.floor() as usize).min(self.nx - 1), (y.floor() as usize).min(self.ny - 1));
        let (tx, ty) = (x - xi as f64, y - yi as f64);
        let at = |i: usize, j: usize| self.sat[j * (self.nx + 1) + i];
        let lower = at(xi, yi) * (1.0 - tx) + at(xi + 1, yi) * tx;
        let upper = at(xi, yi + 1) * (1.0 - tx) + at(xi + 1, yi + 1) * tx;
        lower * (1.0 - ty) + upper * ty
    }

    /// The integral over the window `c`, in cell units.
    fn integral(&self, c: Cells) -> f64 {
        self.cumulative(c.x1, c.y1) - self.cumulative(c.x0, c.y1) - self.cumulative(c.x1, c.y0)
            + self.cumulative(c.x0, c.y0)
    }

    /// The window `[lo, hi]` (unit-square coordinates, either corner order) in cell units,
    /// clamped to the square; `None` if it has no area.
    fn cells(&self, a: Vec2, b: Vec2) -> Option<Cells> {
        let (lo, hi) = (a.min(b).clamp(Vec2::ZERO, Vec2::ONE), a.max(b).clamp(Vec2::ZERO, Vec2::ONE));
        let c = Cells {
            x0: lo.x as f64 * self.nx as f64,
            x1: hi.x as f64 * self.nx as f64,
            y0: lo.y as f64 * self.ny as f64,
            y1: hi.y as f64 * self.ny as f64,
        };
        (c.x1 > c.x0 && c.y1 > c.y0).then_some(c)
    }

    /// A point of the window spanned by `a` and `b` drawn in proportion to the function, and
    /// its density on the unit square; `None` where the function is zero over the window.
    pub fn sample(&self, u: Vec2, a: Vec2, b: Vec2) -> Option<(Vec2, f32)> {
        let c = self.cells(a, b)?;
        let total = self.integral(c);
        if !(total > 0.0) {
            return None;
        }
        // x from the window's marginal, then y from the column it falls in. The marginal's
        // terms at x0 are the same for every x: two lookups per step of the bisection.
        let at_x0 = self.cumulative(c.x0, c.y1) - self.cumulative(c.x0, c.y0);
        let marginal = |x: f64| self.cumulative(x, c.y1) - self.cumulative(x, c.y0) - at_x0;
        let (x, col) = invert_piecewise_linear(c.x0, c.x1, u.x as f64 * total, marginal);
        let strip = |y: f64| self.cumulative((col + 1) as f64, y) - self.cumulative(col as f64, y);
        let at_y0 = strip(c.y0);
        let column = |y: f64| strip(y) - at_y0;
        let (y, row) = invert_piecewise_linear(c.y0, c.y1, u.y as f64 * column(c.y1), column);
        let value = self.f[row * self.nx + col] as f64;
        let pdf = (value * (self.nx * self.ny) as f64 / total) as f32;
        let p = Vec2::new((x / self.nx as f64) as f32, (y / self.ny as f64) as f32);
        (pdf > 0.0).then_some((p, pdf))
    }

    /// The density with which [`sample`](Self::sample) draws `p` from the window spanned by
    /// `a` and `b`: 0 outside it.
    pub fn pdf(&self, p: Vec2, a: Vec2, b: Vec2) -> f32 {
        let Some(c) = self.cells(a, b) else { return 0.0 };
        let (x, y) = (p.x as f64 * self.nx as f64, p.y as f64 * self.ny as f64);
        if !(c.x0 <= x && x <= c.x1 && c.y0 <= y && y <= c.y1) {
            return 0.0;
        }
        let total = self.integral(c);
        if !(total > 0.0) {
            return 0.0;
        }
        let (i, j) = ((x as usize).min(self.nx - 1), (y as usize).min(self.ny - 1));
        (self.f[j * self.nx + i] as f64 * (self.nx * self.ny) as f64 / total) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Pcg32;
    use crate::testing::Chi2Test;

    fn lumpy(nx: usize, ny: usize) -> WindowedDistribution2D {
        let mut rng = Pcg32::new(17, 3);
        let f = (0..nx * ny).map(|i| if i % 7 == 3 { 0.0 } else { rng.next_f32() * rng.next_f32() * 5.0 }).collect();
        WindowedDistribution2D::new(f, nx, ny)
    }

    /// Samples follow the density over windows that cut cells, cover the whole square, or
    /// lie inside one cell (Šidák family of three).
    #[test]
    fn sample_chi2_in_windows() {
        let d = lumpy(9, 7);
        let windows = [
            (Vec2::new(0.13, 0.71), Vec2::new(0.82, 0.05)),
            (Vec2::ZERO, Vec2::ONE),
            (Vec2::new(0.42, 0.44), Vec2::new(0.52, 0.56)),
        ];
        for (k, (a, b)) in windows.into_iter().enumerate() {
            Chi2Test::planar(format!("windowed2d_{k}"), a.min(b), a.max(b))
                .resolution(30, 30)
                .test_count(windows.len())
                .run(|u| d.sample(u, a, b).map(|s| s.0), |p: Vec2| d.pdf(p, a, b))
                .assert_passed();
        }
    }

    /// The sampled density is `pdf`'s, samples stay in the window, and a window over zero
    /// cells only has no samples.
    #[test]
    fn sample_pdf_and_empty_windows() {
        let d = lumpy(9, 7);
        let mut rng = Pcg32::new(3, 9);
        for _ in 0..20_000 {
            let (a, b) = (Vec2::new(rng.next_f32(), rng.next_f32()), Vec2::new(rng.next_f32(), rng.next_f32()));
            let u = Vec2::new(rng.next_f32(), rng.next_f32());
            if let Some((p, pdf)) = d.sample(u, a, b) {
                assert!(p.cmpge(a.min(b) - 1e-6).all() && p.cmple(a.max(b) + 1e-6).all(), "{p} outside {a} {b}");
                let expect = d.pdf(p, a, b);
                // A point on a cell boundary may be counted in either neighbour.
                let on_edge = [p.x * 9.0, p.y * 7.0].iter().any(|v| (v - v.round()).abs() < 1e-4);
                assert!(on_edge || (pdf - expect).abs() <= 1e-3 * pdf, "{pdf} vs {expect}");
            }
        }
        let zero = WindowedDistribution2D::new(vec![1.0, 0.0, 1.0, 0.0], 2, 2);
        assert!(zero.sample(Vec2::splat(0.5), Vec2::new(0.6, 0.0), Vec2::new(0.9, 1.0)).is_none());
        assert_eq!(zero.pdf(Vec2::new(0.7, 0.5), Vec2::new(0.6, 0.0), Vec2::new(0.9, 1.0)), 0.0);
    }
}
